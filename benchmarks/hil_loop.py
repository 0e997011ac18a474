"""Cost of the hil loop per 10 ms control step, and the share of the period it uses.

Runs a Table II case (default 3A: two QCars deciding) on the hil stage and times every control
step of every car (read, estimate, decide, PI, write: the whole tick), plus the decision alone as
the paper reports it, after the first 2 s. Prints median, p95 and max, and the share of the 10 ms
period each uses. The times come from the loop's own step listener hook (each decision's
``step_us``), not from patching the loop.

    python -m benchmarks.hil_loop [--case 3A] [--runs 5]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from gt_plugin.data import scenario_path
from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.scenario import load_cases
from gt_plugin.stages.hil_loop import run_hil
from gt_plugin.sumo.casefiles import SumoCaseSetup, layout_case, write_case_files
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from hil_bridge import HilParams


class StepTimes:
    """A step listener collecting (time, whole control step [us]) of every decision."""

    def __init__(self) -> None:
        self.ticks: list[tuple[float, float]] = []

    def step(self, snap: StepSnapshot) -> bool:
        self.ticks.extend((d.time_s, d.step_us) for d in snap.decisions)
        return True

    def cleanup(self, time_s: float) -> None:
        pass


def main() -> int:
    ap = argparse.ArgumentParser(description="hil control-step cost")
    ap.add_argument("--case", default="3A", help="a case of the hardware matrix (default 3A)")
    ap.add_argument("--runs", type=int, default=5, help="runs of the case (default 5)")
    args = ap.parse_args()
    case = next(c for c in load_cases(scenario_path("paper_hardware")) if c.id == args.case)
    params = HilParams()
    sumo_binary_env()
    times = StepTimes()
    decisions: list[float] = []
    wall = []
    with tempfile.TemporaryDirectory() as work:
        cfg = write_case_files(case, Path(work), layout_case(case, SumoCaseSetup()))
        for k in range(-1, args.runs):  # run -1 loads kernels and warms caches, untimed
            world = SumoWorld(cfg, ["--no-warnings", "true", "--seed", str(k)])
            t0 = time.perf_counter()
            try:
                run = run_hil(world, params, max(k, 0), case.duration_s, latency_skip_s=2.0,
                              listeners=[times] if k >= 0 else [])
            finally:
                world.close()
            if k >= 0:
                wall.append(time.perf_counter() - t0)
                decisions.extend(car.latency.mean_us for car in run.cars)
    step = np.array([us for t, us in times.ticks if t >= 2.0])
    period_us = 1e6 / params.control_hz
    print(f"case {case.id}, {args.runs} runs of {case.duration_s:.0f} s, {len(step)} control steps "
          "after the first 2 s (all cars)")
    print(f"{'whole control step':20s} median {np.median(step):7.1f} us  "
          f"p95 {np.percentile(step, 95):7.1f} us  max {step.max():8.1f} us  | share of the "
          f"{period_us / 1000:.0f} ms period: median {100 * np.median(step) / period_us:.2f}%, "
          f"p95 {100 * np.percentile(step, 95) / period_us:.2f}%, "
          f"max {100 * step.max() / period_us:.1f}%")
    print(f"decision alone, mean per car and run: {np.mean(decisions):.1f} us "
          f"(paper on the Jetson: 37-287 us mean, 0.76 ms WCET)")
    print(f"wall time per {case.duration_s:.0f} s run: median {np.median(wall):.2f} s "
          f"({case.duration_s / np.median(wall):.0f}x faster than real time)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
