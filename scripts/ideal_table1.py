"""Print Table I as the ideal stage gives it, beside the paper's figures (markdown).

    python scripts/ideal_table1.py [scenarios/paper_simulation.toml]
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

from gt_plugin.ideal import simulate_pair
from gt_plugin.scenario import build_controller, load_cases

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "analysis" / "paper" / "table1_simulation.csv"


def main(argv: list[str]) -> int:
    path = argv[0] if argv else ROOT / "scenarios" / "paper_simulation.toml"
    with open(PAPER, newline="") as f:
        paper = {r["case"]: r for r in csv.DictReader(f)}
    print("| case | min distance m (paper) | ego avg speed m/s (paper) | p95 latency us (paper) "
          "| outcome | paper's behaviour (our reading) | match |")
    print("|---|---|---|---|---|---|---|")
    for c in load_cases(path):
        r = simulate_pair(build_controller(c.ego, c.params), build_controller(c.obstacle, c.params),
                          c.ego.initial_state, c.obstacle.initial_state, c.duration_s,
                          c.params.dt_s, c.params.crossing_angle_rad)
        m = r.metrics
        p = paper.get(c.id, {})
        print(f"| {c.id} | {m.min_distance_m:.3f} ({p.get('min_distance_m', '-')}) "
              f"| {m.ego_avg_speed_mps:.3f} ({p.get('ego_avg_speed_mps', '-')}) "
              f"| {m.ego_latency.p95_us:.1f} ({p.get('latency_p95_us', '-')}) "
              f"| {m.outcome} | {p.get('observed_behaviour', '')} ({c.expected_outcome}) "
              f"| {'yes' if m.outcome == c.expected_outcome else 'NO'} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
