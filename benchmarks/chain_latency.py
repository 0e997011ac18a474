"""The ``safe`` chain's decision for a car with nothing ahead, with and without the free answer.

A game car with no encounter and a desired speed from the world (SUMO's lane limit times its
speed factor) is driven by ``CruiseAtDesired``; since the free-driving answer of the game that
rule replaces is no longer computed (``PlayGame(cruise_follows=True)``), such a decision is
cheaper. This times ``Policy.decide`` on such views for the chain as shipped and for the same
chain computing the free answer first (the ``full-scale`` parameter set, scale 1): views
*cruising* at their desired speed (drawn from five lane limits times 0.9-1.1: 105 values, so the
free answer's memo hits, as it does for a car that cruises step after step) and views
*accelerating* at a speed uniform in [0, 15] m/s (every one a new question). Each round builds
both chains afresh (their memories empty) and times them alternately; prints the median, mean,
p95 and max of each kind of view [us] and the ratio of the medians (the means carry the
rare pauses of the garbage collector and the OS, up to 10 ms). Both chains give the same
decisions (checked on every view, on chains of their own).

    python -m benchmarks.chain_latency [--views 20000] [--rounds 5]
"""

from __future__ import annotations

import argparse
import random
import time

import numpy as np

from gt_plugin.control import EgoView, NashController, make_policy
from gt_plugin.control.policy import PlayGame, Policy
from gt_plugin.game import GameParams, warm_up
from gt_plugin.paramsets import load_params

LANE_LIMITS_MPS = (8.33, 11.11, 13.89, 16.67, 22.22)  # 30, 40, 50, 60, 80 km/h


def views(n: int, cruising: bool, seed: int = 0) -> list[EgoView]:
    """``n`` lone-car views, full-scale car (4.3 m x 1.8 m, 2.6 / 4.5 m/s^2), each at its
    desired speed (``cruising``) or at a random one."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        v_des = rng.choice(LANE_LIMITS_MPS) * round(rng.uniform(0.9, 1.1), 2)
        speed = v_des if cruising else rng.uniform(0.0, 15.0)
        out.append(EgoView("a", speed, 4.3, 1.8, 1.0, 2.6, 4.5, (), time_s=0.0,
                           v_desired_mps=v_des))
    return out


def chains(params: GameParams) -> tuple[Policy, Policy]:
    """The ``safe`` chain as shipped, and one computing the free answer first (its own
    memories)."""
    shipped = make_policy("safe", NashController(params))
    other = make_policy("safe", NashController(params))
    computed = Policy("safe", tuple(PlayGame(r.controller, cruise_follows=False)
                                    if isinstance(r, PlayGame) else r for r in other.rules))
    return shipped, computed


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
    ap.add_argument("--views", type=int, default=20000, help="views of each kind (20000)")
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args(argv)
    params = load_params("full-scale").base
    warm_up(params)
    kinds = {"cruising": views(args.views, True), "accelerating": views(args.views, False, 1)}
    a, b = chains(params)
    for vs in kinds.values():
        for v in vs:
            if a.decide(v) != b.decide(v):
                raise SystemExit(f"the two chains decide differently at {v}")
    print(f"safe chain, lone car with the world's desired speed, {args.views} views of each "
          f"kind x {args.rounds} rounds (fresh chains each round, alternating); decision time "
          f"[us]")
    print("| views | chain | median | mean | p95 | max |")
    print("|---|---|---|---|---|---|")
    for kind, vs in kinds.items():
        times: dict[str, list[np.ndarray]] = {"shipped": [], "computed": []}
        for r in range(args.rounds):
            shipped, computed = chains(params)
            order = (("shipped", shipped), ("computed", computed))
            for name, pol in (order if r % 2 == 0 else order[::-1]):
                times[name].append(time_us(pol, vs))
        med = {}
        for name, ts in times.items():
            t = np.concatenate(ts)
            med[name] = float(np.median(t))
            print(f"| {kind} | {name} | {med[name]:.2f} | {t.mean():.2f} | "
                  f"{np.percentile(t, 95):.2f} | {t.max():.0f} |")
        print(f"{kind}: shipped / computed, medians: {med['shipped'] / med['computed']:.2f}")


if __name__ == "__main__":
    main()
