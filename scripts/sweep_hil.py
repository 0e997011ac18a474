"""Which game parameters serve both tables? Table I on the ideal stage, Table II on the hil stage.

1. Every point of ``sweep_defaults.GRID`` runs Table I on the ideal stage; the points that keep all
   eight reproducible behaviours are the candidates.
2. Each candidate runs case 3A (leader-leader) on the hil stage for ``--trials`` seeds; the hardware
   collision is the rarest Table II behaviour, so this is a cheap first filter.
3. Candidates whose 3A collides in at least ``--min-3a`` of the trials run 3A again with every
   sensing error off (``HilParams.with_noise(0)``): the paper attributes the hardware collision to
   estimation error, so a point whose noise-free 3A still collides is dropped.
4. The rest run every Table II case for the same seeds. Score: the mean over the cases of the share
   of trials whose outcome is the paper's. The winner has the best score (ties: more Table I grid
   neighbours).

    python -m scripts.sweep_hil --workers 2 > docs/sweep_table2.txt

All with the default sensing model of ``hil_bridge.HilParams``.
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import tempfile
from pathlib import Path

from gt_plugin.jobs import map_local
from gt_plugin.data import scenario_path
from gt_plugin.scenario import load_cases
from gt_plugin.stages.hil import run_case_on_hil
from hil_bridge import HilParams
from scripts.sweep_defaults import GRID, IMPOSSIBLE, neighbours, point_key, run_point


def _hil(args: tuple) -> tuple[tuple, str, str]:
    point, case, seed, *noise = args
    c = dataclasses.replace(case, params=case.params.with_overrides(**point))
    params = HilParams().with_noise(noise[0]) if noise else HilParams()
    with tempfile.TemporaryDirectory() as work:
        outcome = run_case_on_hil(c, Path(work), seed=seed, params=params)[0].metrics.outcome
    return point_key(point), case.id, outcome


def _describe(point: dict) -> str:
    return ", ".join(f"{k}={v}" for k, v in point.items() if k != "actions_mps2") + \
        f", actions={len(point['actions_mps2'])}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--trials", type=int, default=8)
    ap.add_argument("--min-3a", type=float, default=0.25)
    args = ap.parse_args()
    sim = str(scenario_path("paper_simulation"))
    sim_cases = load_cases(sim)
    expected1 = {c.id: c.expected_outcome for c in sim_cases}
    hw_cases = load_cases(scenario_path("paper_hardware"))
    points = [dict(zip(GRID, vals)) for vals in __import__("itertools").product(*GRID.values())]
    table1 = map_local(run_point, [(p, sim) for p in points], args.workers, 8)
    cands = [p for p, out in table1
             if all(out[c] == e for c, e in expected1.items() if c not in IMPOSSIBLE)]
    passing = {point_key(p) for p in cands}
    print(f"Table I (ideal): {len(cands)} of {len(points)} grid points keep all "
          f"{len(expected1) - len(IMPOSSIBLE)} reproducible behaviours")
    c3a = next(c for c in hw_cases if c.id == "3A")
    jobs = [(p, c3a, s) for p in cands for s in range(args.trials)]
    hits = collections.Counter(k for k, _, o in map_local(_hil, jobs, args.workers, 4)
                               if o == "collision")
    shortlist = [p for p in cands if hits[point_key(p)] >= args.min_3a * args.trials]
    print(f"hil 3A, {args.trials} seeds each: collision share per candidate: "
          + ", ".join(f"{hits[point_key(p)]}/{args.trials}" for p in cands))
    print(f"3A collides in >= {args.min_3a:.0%} of the trials: {len(shortlist)}")
    jobs = [(p, c3a, s, 0.0) for p in shortlist for s in range(args.trials)]
    exact_hits = collections.Counter(k for k, _, o in map_local(_hil, jobs, args.workers, 4)
                                     if o == "collision")
    shortlist = [p for p in shortlist if exact_hits[point_key(p)] == 0]
    print(f"... of which 3A never collides with sensing errors off: {len(shortlist)}")
    jobs = [(p, c, s) for p in shortlist for c in hw_cases for s in range(args.trials)]
    results = map_local(_hil, jobs, args.workers, 4)
    rows = []
    for p in shortlist:
        k = point_key(p)
        shares = {c.id: sum(1 for kk, cid, o in results if kk == k and cid == c.id
                            and o == c.expected_outcome) / args.trials for c in hw_cases}
        outs = {c.id: dict(collections.Counter(o for kk, cid, o in results
                                               if kk == k and cid == c.id)) for c in hw_cases}
        score = sum(shares.values()) / len(shares)
        rows.append((score, neighbours(p, passing), p, shares, outs))
    rows.sort(key=lambda r: (-r[0], -r[1]))
    print("\nscore (mean share of trials matching the paper over the 11 Table II cases) | "
          "Table I neighbours | point | cases below half")
    for score, nb, p, shares, outs in rows:
        weak = {cid: outs[cid] for cid, s in shares.items() if s < 0.5}
        print(f"{score:.2f} | {nb:2d} | {_describe(p)} | {weak}")
    if rows:
        score, nb, p, shares, outs = rows[0]
        print(f"\nwinner: {_describe(p)}")
        for c in hw_cases:
            print(f"  {c.id:3s} expected {c.expected_outcome:15s} {outs[c.id]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
