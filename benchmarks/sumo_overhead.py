"""Cost of the plugin loop per SUMO step against bare libsumo stepping of the same scenario.

Runs the shipped configuration (two game vehicles, two background vehicles), in one process:
1. bare: libsumo start, ``simulationStep`` to the end, close;
2. plugin: the same with :func:`gt_plugin.sumo.loop.run_loop` (decisions, commands, checks).
Each is repeated; prints per-step median / p95 / max of each, the ratio of medians, and the whole
run (start to close) of each. Start-up (imports, kernel cache load) is paid once before timing.

    python -m benchmarks.sumo_overhead [--repeats 10] [--config CONFIG.sumocfg]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from gt_plugin.data import shipped_demo
from gt_plugin.game import GameParams, warm_up
from gt_plugin.geometry.kernels import warm_up_geometry
from gt_plugin.measure.fleet import FleetRecorder
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env

ARGS = ["--collision.check-junctions", "true"]


class TimedWorld(SumoWorld):
    """SumoWorld that records the wall time between consecutive steps (one loop iteration)."""

    def __init__(self, *a, **kw) -> None:
        super().__init__(*a, **kw)
        self.marks: list[int] = []

    def step(self) -> None:
        self.marks.append(time.perf_counter_ns())
        super().step()


def bare(config: Path) -> tuple[np.ndarray, float]:
    t0 = time.perf_counter_ns()
    w = TimedWorld(config, ARGS)
    end = w.end_time_s()
    while w.time_s() < end - 1e-9:
        w.step()
    w.marks.append(time.perf_counter_ns())
    w.close()
    total = (time.perf_counter_ns() - t0) / 1e6
    return np.diff(w.marks) / 1000.0, total


def plugin(config: Path) -> tuple[np.ndarray, float, int]:
    t0 = time.perf_counter_ns()
    w = TimedWorld(config, ARGS)
    fleet = FleetRecorder()
    run_loop(w, LoopOptions(), [fleet])
    w.marks.append(time.perf_counter_ns())
    w.close()
    total = (time.perf_counter_ns() - t0) / 1e6
    return np.diff(w.marks) / 1000.0, total, len(fleet.summaries)


def stats(a: np.ndarray) -> str:
    return f"median {np.median(a):8.1f}  p95 {np.percentile(a, 95):8.1f}  max {a.max():9.1f}"


def main() -> int:
    ap = argparse.ArgumentParser(description="plugin loop overhead per SUMO step")
    ap.add_argument("--config", type=Path, default=shipped_demo(),
                    help="the configuration (default: the shipped demonstration)")
    ap.add_argument("--repeats", type=int, default=10, help="runs of each (default 10)")
    args = ap.parse_args()
    sumo_binary_env()
    t = time.perf_counter()
    warm_up(GameParams())
    warm_up_geometry()
    print(f"start-up (kernel cache load), paid once: {1000 * (time.perf_counter() - t):.0f} ms")
    bare(args.config)
    plugin(args.config)  # warm both paths once
    b_steps, p_steps, b_tot, p_tot = [], [], [], []
    for _ in range(args.repeats):
        s, tot = bare(args.config)
        b_steps.append(s)
        b_tot.append(tot)
        s, tot, n_game = plugin(args.config)
        p_steps.append(s)
        p_tot.append(tot)
    b, p = np.concatenate(b_steps), np.concatenate(p_steps)
    print(f"{args.config}: {len(b) // args.repeats} steps per run, {n_game} game vehicles, "
          f"{args.repeats} runs each")
    print(f"per step [us]  bare   {stats(b)}")
    print(f"per step [us]  plugin {stats(p)}")
    print(f"ratio of medians plugin/bare: {np.median(p) / np.median(b):.2f}x")
    print(f"whole run, start to close [ms]: bare median {np.median(b_tot):.1f}, "
          f"plugin median {np.median(p_tot):.1f} (max {max(p_tot):.1f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
