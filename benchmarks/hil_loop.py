"""Cost of the hil loop per 10 ms control step, and the share of the period it uses.

Runs a Table II case (default 3A: two QCars deciding) on the hil stage and times every control
step of every car (read, estimate, decide, PI, write: the whole tick), plus the decision alone as
the paper reports it, after the first 2 s. Prints median, p95 and max, and the share of the 10 ms
period each uses.

    python benchmarks/hil_loop.py [--case 3A] [--runs 5]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

import hil_bridge.loop as loop
from gt_plugin.scenario import load_cases
from hil_bridge.cases import run_case_on_hil_full

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    ap = argparse.ArgumentParser(description="hil control-step cost")
    ap.add_argument("--case", default="3A")
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    case = next(c for c in load_cases(ROOT / "scenarios" / "paper_hardware.toml")
                if c.id == args.case)
    ticks: list[tuple[float, float]] = []
    original = loop._tick

    def timed_tick(car, t, *rest):  # benchmark-only instrumentation of one control step
        t0 = time.perf_counter_ns()
        original(car, t, *rest)
        ticks.append((t, (time.perf_counter_ns() - t0) / 1000.0))

    loop._tick = timed_tick
    decisions: list[float] = []
    wall = []
    try:
        with tempfile.TemporaryDirectory() as work:
            run_case_on_hil_full(case, Path(work) / "warm", seed=99)  # load kernels, warm caches
            ticks.clear()
            for k in range(args.runs):
                t0 = time.perf_counter()
                _, run = run_case_on_hil_full(case, Path(work) / str(k), seed=k,
                                              latency_skip_s=2.0)
                wall.append(time.perf_counter() - t0)
                for car in run.cars:
                    decisions.append(car.latency.mean_us)
    finally:
        loop._tick = original
    step = np.array([us for t, us in ticks if t >= 2.0])
    period_us = 1e6 / loop.HilParams().control_hz
    print(f"case {case.id}, {args.runs} runs of {case.duration_s:.0f} s, {len(step)} control steps "
          "after the first 2 s (all cars)")
    for name, a in (("whole control step", step),):
        print(f"{name:20s} median {np.median(a):7.1f} us  p95 {np.percentile(a, 95):7.1f} us  "
              f"max {a.max():8.1f} us  | share of the {period_us / 1000:.0f} ms period: median "
              f"{100 * np.median(a) / period_us:.2f}%, p95 {100 * np.percentile(a, 95) / period_us:.2f}%"
              f", max {100 * a.max() / period_us:.1f}%")
    print(f"decision alone, mean per car and run: {np.mean(decisions):.1f} us "
          f"(paper on the Jetson: 37-287 us mean, 0.76 ms WCET)")
    print(f"wall time per {case.duration_s:.0f} s run: median {np.median(wall):.2f} s "
          f"({case.duration_s / np.median(wall):.0f}x faster than real time)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
