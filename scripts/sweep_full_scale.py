"""The sweep behind ``gt_plugin/paramsets/full-scale.toml``: each value, one at a time.

Around the shipped set, every swept value of one parameter at a time runs the traffic experiment
(``gt_plugin.traffic``, ``--policy safe``) on real networks at two shares of game vehicles, and
prints, per value: collisions that involve a game vehicle, arrivals and mean trip duration against
SUMO's own model on the same demand, vehicles standing through the last 60 s, and the decision
time per vehicle and step. The shipped value of each parameter is the one marked ``*``.

    python -m gt_plugin.networks
    python -m scripts.sweep_full_scale --workers 2 > docs/results/sweep_full_scale.txt
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import tomllib
from pathlib import Path

from gt_plugin.jobs import map_local
from gt_plugin.paramsets import shipped_sets
from gt_plugin.traffic import TrafficTask, run_task
from gt_plugin.sumo.networks import default_dest, fetch_resco

NETWORKS = ("cologne1_unsig", "cologne3")
SHARES = (0.3, 1.0)
SWEEP = {
    "horizon_steps": (20, 30, 40, 50),
    "theta_collision": (5.0, 20.0, 50.0, 200.0),
    "beta": (1.0, 2.0, 4.0),
    "theta_effort": (0.001, 0.01, 0.1),
    "d_safe_margin_m": (0.0, 1.0, 2.0),
}


def _write(base: dict, key: str, value: float, folder: Path) -> Path:
    game, derive = dict(base["game"]), dict(base["derive"])
    (derive if key == "d_safe_margin_m" else game)[key] = value
    lines = ["[game]"] + [f"{k} = {v!r}" for k, v in game.items()] + ["[derive]"]
    for k, v in derive.items():
        lines.append(f"{k} = {v!r}" if not isinstance(v, str) else f'{k} = "{v}"')
    path = folder / f"{key}_{value}.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _job(args: tuple) -> tuple:
    key, value, cfg, share, params, duration = args
    row = run_task(TrafficTask(str(cfg), 0, share, duration, policy="safe", params=str(params)))
    return key, value, Path(cfg).stem, share, row


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    ap.add_argument("--duration", type=float, default=300.0, help="simulated seconds (300)")
    args = ap.parse_args(argv)
    base = tomllib.loads(shipped_sets()["full-scale"].read_text(encoding="utf-8"))
    cfgs = fetch_resco(default_dest(), tuple({n.removesuffix("_unsig") for n in NETWORKS}))
    with tempfile.TemporaryDirectory() as tmp:
        jobs = []
        for key, values in SWEEP.items():
            for value in values:
                p = _write(base, key, value, Path(tmp))
                jobs += [(key, value, cfgs[n], s, p, args.duration) for n in NETWORKS
                         for s in SHARES]
        sumo = {(n, s): run_task(TrafficTask(str(cfgs[n]), 0, None, args.duration))
                for n in NETWORKS for s in SHARES[:1]}
        results = map_local(_job, jobs, args.workers)
    chosen = {**base["game"], **base["derive"]}
    print(f"full-scale sweep: one parameter at a time around the shipped set, --policy safe, "
          f"{args.duration:g} s, seed 0; SUMO's own model on the same demand for reference")
    for n in NETWORKS:
        r = sumo[(n, SHARES[0])]
        print(f"  SUMO's own on {n}: {r['arrived']} arrivals, mean trip {float(r['mean_duration_s']):.1f} s, "
              f"{r['collisions']} collisions among its own vehicles")
    print("| parameter | value | network | share | game collisions | arrivals vs SUMO | "
          "trip duration vs SUMO | standing last 60 s | decision us/vehicle-step |")
    print("|---|---|---|---|---|---|---|---|---|")
    for key, value, net, share, row in results:
        ref = sumo[(net, SHARES[0])]
        if row["error"]:
            print(f"| {key} | {value} | {net} | {share:g} | error: {row['error'][:80]} |||||")
            continue
        arr = int(row["arrived"]) / max(int(ref["arrived"]), 1)
        dur = float(row["mean_duration_s"]) / float(ref["mean_duration_s"])
        mark = "*" if math.isclose(float(chosen.get(key, math.nan)), float(value)) else ""
        print(f"| {key} | {value}{mark} | {net} | {share:g} | {row['collisions_game']} | "
              f"{arr:.2f} | {dur:.2f} | {row['standing_last_60s']} | "
              f"{float(row['decision_us_per_vehicle_step']):.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
