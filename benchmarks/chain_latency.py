"""The ``safe`` chain's decision for a car with nothing ahead, with and without the free answer.

A game car with no encounter and a desired speed from the world (SUMO's lane limit times its
speed factor) is driven by ``CruiseAtDesired``; since the free-driving answer of the game that
rule replaces is no longer computed (``PlayGame(cruise_follows=True)``), such a decision is
cheaper. This times ``Policy.decide`` on such views (speeds uniform in [0, 15] m/s or, for a share
``--cruising``, the desired speed itself, drawn from five lane limits times 0.9-1.1; ``--params full-scale``, scale 1) for the chain as shipped and
for the same chain computing the free answer first, alternately, in one process; prints the
median, p95 and max of each [us] and the ratio of medians. Both give the same decisions (checked
on every view).

    python -m benchmarks.chain_latency [--views 20000] [--rounds 5]
"""

from __future__ import annotations

import argparse
import dataclasses
import random
import time

import numpy as np

from gt_plugin.control import EgoView, NashController, make_policy
from gt_plugin.control.policy import PlayGame, Policy
from gt_plugin.game import warm_up
from gt_plugin.paramsets import load_params

LANE_LIMITS_MPS = (8.33, 11.11, 13.89, 16.67, 22.22)  # 30, 40, 50, 60, 80 km/h


def views(n: int, cruising: float, seed: int = 0) -> list[EgoView]:
    """``n`` lone-car views, full-scale car (4.3 m x 1.8 m, 2.6 / 4.5 m/s^2), a share
    ``cruising`` of them already at their desired speed (the free answer's memo then hits: a
    cruising car asks the same question step after step)."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        v_des = rng.choice(LANE_LIMITS_MPS) * round(rng.uniform(0.9, 1.1), 2)
        speed = v_des if rng.random() < cruising else rng.uniform(0.0, 15.0)
        out.append(EgoView("a", speed, 4.3, 1.8, 1.0, 2.6, 4.5, (), time_s=0.0,
                           v_desired_mps=v_des))
    return out


def time_us(policy: Policy, vs: list[EgoView]) -> np.ndarray:
    """Each decision's wall time [us]."""
    out = np.empty(len(vs))
    clock = time.perf_counter_ns
    for k, v in enumerate(vs):
        t0 = clock()
        policy.decide(v)
        out[k] = (clock() - t0) / 1000.0
    return out


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--views", type=int, default=20000)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--cruising", type=float, default=0.5,
                    help="share of views already at their desired speed (default 0.5)")
    args = ap.parse_args(argv)
    params = load_params("full-scale").base
    warm_up(params)
    shipped = make_policy("safe", NashController(params))
    computed = Policy("safe", tuple(dataclasses.replace(r, cruise_follows=False)
                                    if isinstance(r, PlayGame) else r for r in shipped.rules))
    vs = views(args.views, args.cruising)
    for v in vs:
        if shipped.decide(v) != computed.decide(v):
            raise SystemExit(f"the two chains decide differently at {v}")
    times: dict[str, list[np.ndarray]] = {"shipped": [], "computed": []}
    for r in range(args.rounds):
        order = (("shipped", shipped), ("computed", computed))
        for name, pol in (order if r % 2 == 0 else order[::-1]):
            times[name].append(time_us(pol, vs))
    print(f"safe chain, lone car with the world's desired speed, {args.views} views "
          f"({args.cruising:.0%} at it already) x {args.rounds} rounds (alternating); "
          f"decision time [us]")
    print("| chain | median | p95 | max |")
    print("|---|---|---|---|")
    med = {}
    for name, ts in times.items():
        a = np.concatenate(ts)
        med[name] = float(np.median(a))
        print(f"| {name} | {med[name]:.2f} | {np.percentile(a, 95):.2f} | {a.max():.0f} |")
    print(f"shipped / computed, medians: {med['shipped'] / med['computed']:.2f}")


if __name__ == "__main__":
    main()
