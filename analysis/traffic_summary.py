"""The traffic experiment's CSVs as one table: each game run against SUMO's own on the same demand.

    for net in cologne1 cologne3 ...; do for pol in safe paper; do
        python -m gt_plugin.traffic NETS/$net/$net.sumocfg --share 0.1,0.3,1 --policy $pol \\
            --output survey/${net}_$pol.csv; done; done
    python -m analysis.traffic_summary survey/*.csv
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path


def _ratio(a: str, b: str) -> str:
    try:
        return f"{float(a) / float(b):.2f}"
    except (ValueError, ZeroDivisionError):
        return "-"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+", type=Path, help="CSVs of python -m gt_plugin.traffic")
    args = ap.parse_args()
    print("| network | policy | share | game collisions (all; SUMO alone) | arrivals vs SUMO | "
          "mean trip vs SUMO | standing last 60 s (SUMO alone) | longest game standstill [s] | "
          "decision us / vehicle-step | wall vs SUMO |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for f in args.files:
        try:
            with open(f, newline="", encoding="utf-8") as fh:
                rows = list(csv.DictReader(fh))
        except OSError as exc:
            print(f"error: {f}: {exc}", file=sys.stderr)
            return 2
        for seed in sorted({r["seed"] for r in rows}):
            base = next((r for r in rows if r["model"] == "sumo" and r["seed"] == seed), None)
            if base is None:
                continue
            for r in rows:
                if r["model"] != "game" or r["seed"] != seed:
                    continue
                if r["error"]:
                    print(f"| {r['network']} | {r['policy']} | {r['share']} | error: "
                          f"{r['error'][:80]} |||||||")
                    continue
                print(f"| {r['network']} | {r['policy']} | {r['share']} | "
                      f"{r['collisions_game']} ({r['collisions']}; {base['collisions']}) | "
                      f"{_ratio(r['arrived'], base['arrived'])} | "
                      f"{_ratio(r['mean_duration_s'], base['mean_duration_s'])} | "
                      f"{r['standing_last_60s']} ({base['standing_last_60s']}) | "
                      f"{float(r['max_game_standstill_s']):.0f} | "
                      f"{float(r['decision_us_per_vehicle_step']):.1f} | "
                      f"{_ratio(r['wall_s'], base['wall_s'])} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
