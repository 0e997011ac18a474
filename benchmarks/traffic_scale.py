"""The plugin's cost in real traffic, side by side with SUMO's own run of the same configuration.

For each real network (RESCO nets from ``python -m gt_plugin.networks``) and each share of game
vehicles, in one process: SUMO's own model for ``--duration`` simulated seconds (bare libsumo
stepping, the same options), then the plugin's loop with that share game-controlled (``--params
full-scale --scale 1``). Prints the whole run's wall time of each and their ratio, and the decision
time per game vehicle per step (median, p95, max; the policy's ``decide``, as ``--output`` reports
it). Wall times vary run to run by about +/-20% on this 2-core machine; run it on an idle one.

    python -m benchmarks.traffic_scale [--networks cologne3,ingolstadt21] [--policy safe]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from gt_plugin.game import warm_up
from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.paramsets import load_params
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from gt_plugin.traffic import selected
from gt_plugin.sumo.networks import default_dest, fetch_resco

ARGS = ["--step-length", "0.1", "--collision.check-junctions", "true",
        "--collision.action", "warn", "--no-warnings", "true", "--seed", "0"]


class DecisionTimes:
    """A step listener keeping every decision's time, and the vehicles per step."""

    wants_poses = False

    def __init__(self) -> None:
        self.us: list[float] = []
        self.vehicle_steps = 0

    def step(self, snap: StepSnapshot) -> bool:
        self.us.extend(d.decision_us for d in snap.decisions)
        self.vehicle_steps += len(snap.vehicles)
        return True

    def cleanup(self, time_s: float) -> None:
        pass


def bare(cfg: str, duration: float) -> float:
    t0 = time.perf_counter()
    w = SumoWorld(cfg, ARGS)
    end = w.time_s() + duration
    while w.time_s() < end - 1e-9:
        w.step()
    w.close()
    return time.perf_counter() - t0


def plugin(cfg: str, duration: float, share: float, policy: str) -> tuple[float, DecisionTimes]:
    times = DecisionTimes()
    t0 = time.perf_counter()
    w = SumoWorld(cfg, ARGS)
    end = w.time_s() + duration
    run_loop(w, LoopOptions(scale=1.0, params=load_params("full-scale"), end_s=end,
                            policy=policy,
                            assign=lambda v: {"gt.controller": "nash"}
                            if selected(0, v, share) else {}), [times])
    w.close()
    return time.perf_counter() - t0, times


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--networks", default="cologne3,ingolstadt21",
                    help="RESCO nets, comma-separated; '_unsig' for the version without signals")
    ap.add_argument("--shares", default="0.1,0.3,1.0", help="shares of game vehicles")
    ap.add_argument("--policy", default="safe", help="control policy (default safe)")
    ap.add_argument("--duration", type=float, default=300.0, help="simulated seconds (300)")
    args = ap.parse_args()
    names = [n.strip() for n in args.networks.split(",")]
    cfgs = fetch_resco(default_dest(), tuple({n.removesuffix("_unsig") for n in names}))
    sumo_binary_env()
    warm_up(load_params("full-scale").base)
    print(f"{args.duration:g} s of each network from its begin, step 0.1 s; game vehicles: nash, "
          f"--params full-scale --scale 1 --policy {args.policy}")
    print("| network | share | SUMO own [s] | plugin [s] | ratio | decision us per vehicle-step "
          "median / p95 / max | vehicles per step |")
    print("|---|---|---|---|---|---|---|")
    for name in names:
        cfg = str(cfgs[name])
        bare(cfg, 5.0)  # warm the file cache and libsumo once
        for share in (float(s) for s in args.shares.split(",")):
            t_bare = bare(cfg, args.duration)
            t_plug, times = plugin(cfg, args.duration, share, args.policy)
            us = np.array(times.us) if times.us else np.array([np.nan])
            per_step = times.vehicle_steps / (args.duration / 0.1)
            print(f"| {name} | {share:g} | {t_bare:.2f} | {t_plug:.2f} | {t_plug / t_bare:.1f}x | "
                  f"{np.median(us):.1f} / {np.percentile(us, 95):.1f} / {us.max():.0f} | "
                  f"{per_step:.0f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
