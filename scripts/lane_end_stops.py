"""Game vehicles stranded at a lane end: SUMO's "emergency stop at the end of lane" warnings.

A vehicle on a lane with no connection to its next edge that fails to change lanes stops at the
lane's end for good (the issue that brought real traffic in measured 0-8 such stops per run). For
each network and share this runs the plugin's loop (``--params full-scale --scale 1``) with
SUMO's warnings on and counts those warnings, and the ones of game vehicles.

    python -m scripts.lane_end_stops --networks cologne3,ingolstadt21 --shares 0.3,1 --policy safe
"""

from __future__ import annotations

import argparse
import re
import tempfile
from pathlib import Path

from gt_plugin.paramsets import load_params
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from gt_plugin.traffic import selected
from gt_plugin.sumo.networks import default_dest, fetch_resco

STOP = re.compile(r"Vehicle '([^']+)' performs emergency stop at the end of lane")


def count(cfg: Path, share: float, policy: str, duration_s: float) -> tuple[int, int]:
    """(lane-end stops, of which by game vehicles) in one run."""
    sumo_binary_env()
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "warnings.log"
        w = SumoWorld(cfg, ["--step-length", "0.1", "--collision.check-junctions", "true",
                            "--collision.action", "warn", "--seed", "0", "--no-warnings",
                            "false", "--error-log", str(log)])
        try:
            begin = w.time_s()
            run_loop(w, LoopOptions(scale=1.0, params=load_params("full-scale"),
                                    end_s=begin + duration_s, policy=policy,
                                    assign=lambda v: {"gt.controller": "nash"}
                                    if selected(0, v, share) else {}))
        finally:
            w.close()
        ids = STOP.findall(log.read_text(errors="replace"))
    return len(ids), sum(selected(0, v, share) for v in ids)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--networks", default="cologne1,cologne3,ingolstadt1,ingolstadt21,grid4x4,"
                                          "arterial4x4", help="RESCO nets; '_unsig' without signals")
    ap.add_argument("--shares", default="0.3,1", help="shares of game vehicles")
    ap.add_argument("--policy", default="safe", help="control policy (default safe)")
    ap.add_argument("--duration", type=float, default=300.0, help="simulated seconds (300)")
    args = ap.parse_args()
    nets = [n.strip() for n in args.networks.split(",") if n.strip()]
    cfgs = fetch_resco(default_dest(), tuple({n.removesuffix("_unsig") for n in nets}))
    print(f"lane-end emergency stops in {args.duration:g} s, --policy {args.policy}")
    print("| network | share | stops | by game vehicles |")
    print("|---|---|---|---|")
    for n in nets:
        for s in (float(x) for x in args.shares.split(",")):
            total, game = count(cfgs[n], s, args.policy, args.duration)
            print(f"| {n} | {s:g} | {total} | {game} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
