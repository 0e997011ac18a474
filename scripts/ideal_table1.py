"""Print Table I as the ideal stage gives it, beside the paper's figures (markdown).

    python -m scripts.ideal_table1 [paper_simulation | FILE.toml]
"""

from __future__ import annotations

import csv
import sys

from analysis.report import PAPER
from gt_plugin.data import scenario_path
from gt_plugin.scenario import build_controller, load_cases
from gt_plugin.stages.ideal import simulate_pair


def main(argv: list[str]) -> int:
    path = scenario_path(argv[0] if argv else "paper_simulation")
    with open(PAPER / "table1_simulation.csv", newline="") as f:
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
