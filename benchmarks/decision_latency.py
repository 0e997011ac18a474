"""Decision latency of the compiled solvers against the literal reference, in one run.

Prints, for Nash and Stackelberg (leader) and action sets of 5, 9, 21 and 41 candidates, the median,
p95 and max time of one public call (``nash_action`` / ``stackelberg_action``) over random states
(both vehicles: distance uniform in [-0.5, 2.5] m, speed uniform in [0, 0.8] m/s), the same for the
literal Algorithms 1-2 on fewer states, and the ratio of medians. Then the p95 over the decisions
actually taken in the Table I runs (ideal stage, as the paper reports it), and the one-off compile
cost, cold (empty cache) and warm (cache on disk), each in a fresh process.

    python -m benchmarks.decision_latency [--states 10000] [--reference-states 300]
"""

from __future__ import annotations

import argparse
import os
import random
import subprocess
import sys
import tempfile
import time

import numpy as np

from gt_plugin.data import scenario_path
from gt_plugin.game import (GameParams, VehicleState, nash_action, reference_nash,
                            reference_stackelberg, stackelberg_action)




def random_states(n: int, seed: int) -> list[tuple[VehicleState, VehicleState]]:
    rng = random.Random(seed)
    return [(VehicleState(rng.uniform(-0.5, 2.5), rng.uniform(0.0, 0.8)),
             VehicleState(rng.uniform(-0.5, 2.5), rng.uniform(0.0, 0.8))) for _ in range(n)]


def time_calls(fn, pairs) -> np.ndarray:
    out = np.empty(len(pairs))
    clock = time.perf_counter_ns
    for k, (e, o) in enumerate(pairs):
        t0 = clock()
        fn(e, o)
        out[k] = (clock() - t0) / 1000.0
    return out


def fmt(a: np.ndarray) -> str:
    return f"{np.median(a):9.2f} {np.percentile(a, 95):9.2f} {a.max():10.2f}"


def compile_cost() -> tuple[float, float]:
    """Seconds for import + first Nash and Stackelberg call: cold cache, then warm cache."""
    code = ("import time; t=time.perf_counter();"
            "from gt_plugin.game import *; s=VehicleState(1.0,0.0); p=GameParams();"
            "nash_action(s,s,p); stackelberg_action(s,s,p,True);"
            "print(time.perf_counter()-t)")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        run = lambda: float(subprocess.run([sys.executable, "-c", code], env=env, check=True,
                                           capture_output=True, text=True).stdout)
        return run(), run()


def table1_p95() -> list[tuple[str, float, int]]:
    from gt_plugin.stages.ideal import simulate_pair
    from gt_plugin.scenario import build_controller, load_cases

    out = []
    for c in load_cases(scenario_path("paper_simulation")):
        r = simulate_pair(build_controller(c.ego, c.params), build_controller(c.obstacle, c.params),
                          c.ego.initial_state, c.obstacle.initial_state, c.duration_s)
        out.append((c.id, r.metrics.ego_latency.p95_us, r.metrics.ego_latency.decisions))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description="decision latency benchmark")
    ap.add_argument("--states", type=int, default=10_000)
    ap.add_argument("--reference-states", type=int, default=300)
    args = ap.parse_args()
    cold, warm = compile_cost()
    print(f"compile: cold cache {cold:.2f} s, warm cache {warm:.2f} s "
          "(import + first call of both games, fresh process)")
    pairs = random_states(args.states, seed=1)
    ref_pairs = pairs[: args.reference_states]
    print(f"\n{args.states} random states (reference: {len(ref_pairs)}); times in us per decision")
    print(f"{'game':12s} {'n':>3s} | {'median':>9s} {'p95':>9s} {'max':>10s} | "
          f"{'ref median':>10s} {'ref p95':>9s} | {'ratio':>7s}")
    for n in (5, 9, 21, 41):
        p = GameParams(actions_mps2=tuple(float(x) for x in np.linspace(-1.0, 1.0, n)))
        games = (
            ("nash", lambda e, o: nash_action(e, o, p), lambda e, o: reference_nash(e, o, p)),
            ("stackelberg", lambda e, o: stackelberg_action(e, o, p, True),
             lambda e, o: reference_stackelberg(e, o, p, True)),
        )
        for name, fast, ref in games:
            fast(*pairs[0])
            tf = time_calls(fast, pairs)
            k = max(20, len(ref_pairs) * 5 // n) if n > 9 else len(ref_pairs)
            tr = time_calls(ref, ref_pairs[:k])
            print(f"{name:12s} {n:3d} | {fmt(tf)} | {np.median(tr):10.1f} "
                  f"{np.percentile(tr, 95):9.1f} | {np.median(tr) / np.median(tf):6.0f}x")
    print("\nTable I runs (ideal stage, default parameters): ego decision p95 [us]")
    for cid, p95, n in table1_p95():
        print(f"  {cid:3s} p95 {p95:6.2f} us over {n} decisions")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
