"""Sweep the unpublished game parameters over a grid and count which Table I behaviours hold.

Runs every case of a scenario file (default: scenarios/paper_simulation.toml) on the ideal stage
for each grid point and prints how many points keep every behaviour, the per-case pass rates, and
the defaults' own result. The summary in docs/parameters.md was produced by:

    python -m scripts.sweep_defaults --workers 2 > docs/sweep_table1.txt

Case 3 cannot pass as the paper prints it (see docs/parameters.md); it is scored separately.
"""

from __future__ import annotations

import argparse
import itertools
from collections import Counter

from gt_plugin.jobs import map_local
from gt_plugin.game import GameParams
from gt_plugin.data import scenario_path
from gt_plugin.measure.metrics import REST_SPEED_MPS
from gt_plugin.stages.ideal import simulate_pair
from gt_plugin.scenario import CaseSpec, build_controller, load_cases

GRID = {
    "v_desired_mps": (0.3, 0.4, 0.5),
    "theta_effort": (0.25, 0.5, 1.0, 2.0),
    "theta_collision": (2.0, 5.0, 10.0, 20.0),
    "beta": (5.0, 10.0, 20.0),
    "d_safe_m": (0.2, 0.3, 0.4, 0.5),
    "actions_mps2": ((-1.0, -0.5, 0.0, 0.5, 1.0), tuple(k / 4 for k in range(-4, 5))),
}
IMPOSSIBLE = {"3"}  # identical solves on identical states: see docs/parameters.md


def outcomes(point: dict, cases: list[CaseSpec]) -> dict[str, str]:
    """Outcome of each case with the game parameters of one grid point.

    A deadlock counts only if it lasts: both cars at rest over the last quarter of the run;
    otherwise it is reported as ``creeping``.
    """
    p = GameParams().with_overrides(**point)
    out = {}
    for c in cases:
        r = simulate_pair(build_controller(c.ego, p), build_controller(c.obstacle, p),
                          c.ego.initial_state, c.obstacle.initial_state, c.duration_s, p.dt_s,
                          p.crossing_angle_rad)
        outcome = r.metrics.outcome
        if outcome == "deadlock":
            tail = r.trace[-len(r.trace) // 4:]
            if any(row.speed_mps > REST_SPEED_MPS for row in tail):
                outcome = "creeping"
        out[c.id] = outcome
    return out


def neighbours(point: dict, passing: set[tuple]) -> int:
    """How many grid neighbours (one step along one axis) also keep every behaviour."""
    count = 0
    for k, values in GRID.items():
        i = values.index(point[k])
        for j in (i - 1, i + 1):
            if 0 <= j < len(values):
                q = dict(point)
                q[k] = values[j]
                count += point_key(q) in passing
    return count


def point_key(point: dict) -> tuple:
    """A grid point as a hashable key (its values in GRID order)."""
    return tuple(point[k] for k in GRID)


def run_point(args: tuple[dict, str]) -> tuple[dict, dict[str, str]]:
    """(point, its outcome per case) for a (point, scenario file) job: a worker's unit of work."""
    point, path = args
    return point, outcomes(point, load_cases(path))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenarios", nargs="?", default="paper_simulation",
                    help="scenario file or shipped matrix (default: paper_simulation)")
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args(argv)
    args.scenarios = str(scenario_path(args.scenarios))
    cases = load_cases(args.scenarios)
    expected = {c.id: c.expected_outcome for c in cases}
    keys = list(GRID)
    points = [dict(zip(keys, vals)) for vals in itertools.product(*GRID.values())]
    jobs = [(pt, args.scenarios) for pt in points]
    if args.workers > 1:
        results = map_local(run_point, jobs, args.workers, 8)
    else:
        results = [run_point(j) for j in jobs]
    possible = [cid for cid in expected if cid not in IMPOSSIBLE]
    pass_count = Counter()
    full = []
    best_score = -1
    third = Counter()
    for point, out in results:
        score = 0
        for cid in possible:
            if out[cid] == expected[cid]:
                pass_count[cid] += 1
                score += 1
        for cid in IMPOSSIBLE & set(out):
            third[out[cid]] += 1
        best_score = max(best_score, score)
        if score == len(possible):
            full.append((point, out))
    n = len(points)
    print(f"grid: {n} points ({' x '.join(str(len(v)) for v in GRID.values())}: {', '.join(keys)})")
    print(f"cases scored: {', '.join(possible)}; best score {best_score}/{len(possible)}")
    print(f"points keeping every scored behaviour: {len(full)} ({100 * len(full) / n:.2f}%)")
    print("pass rate per case:")
    for cid in possible:
        print(f"  {cid:3s} {100 * pass_count[cid] / n:5.1f}%  (expected {expected[cid]})")
    for cid in sorted(IMPOSSIBLE & set(expected)):
        print(f"case {cid} outcomes over the grid (paper: {expected[cid]}): "
              + ", ".join(f"{k} {v}" for k, v in third.most_common()))
    passing = {point_key(pt) for pt, _ in full}
    ranked = sorted(full, key=lambda po: -neighbours(po[0], passing))
    print("points keeping every scored behaviour, most passing grid neighbours first "
          "(of at most 11):")
    for point, out in ranked:
        acts = len(point["actions_mps2"])
        desc = ", ".join(f"{k}={v}" for k, v in point.items() if k != "actions_mps2")
        print(f"  {neighbours(point, passing):2d} | {desc}, actions={acts}: "
              f"case3={out.get('3', '-')}")
    d = GameParams()
    default_point = {k: getattr(d, k) for k in keys}
    print("defaults:", ", ".join(f"{k}={v}" for k, v in default_point.items()))
    print("defaults' outcomes:", ", ".join(f"{k}={v}" for k, v in
                                          outcomes(default_point, cases).items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
