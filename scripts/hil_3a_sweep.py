"""How the hil stage's 3A (leader-leader) collision share depends on sensing noise and latency.

Noise: every sensing error (tach noise, odometry scale error, link noise) times a factor, at the
default latency. Latency: the other car's state delay, at the default noise. Default actuation
(first-order drivetrain, PI) throughout. Also 1A, whose deadlock the same errors can break.

    python -m scripts.hil_3a_sweep --trials 40 --workers 2 > docs/results/sweep_3a.txt
"""

from __future__ import annotations

import argparse
import collections
import tempfile
from pathlib import Path

from gt_plugin.jobs import map_local
from gt_plugin.data import scenario_path
from gt_plugin.scenario import load_cases
from gt_plugin.stages.hil import run_case_on_hil
from hil_bridge import HilParams
NOISE = (0.0, 0.5, 1.0, 2.0, 4.0)
LATENCY_MS = (0.0, 25.0, 50.0, 100.0)


def _params(noise: float, latency_ms: float | None) -> HilParams:
    p = HilParams().with_noise(noise)
    return p if latency_ms is None else p.with_latency(latency_ms / 1000)


def _one(args: tuple) -> tuple:
    label, case, seed, noise, latency_ms = args
    with tempfile.TemporaryDirectory() as work:
        r, _ = run_case_on_hil(case, Path(work), seed=seed, params=_params(noise, latency_ms))
    return label, case.id, r.metrics.outcome


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=40)
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args()
    cases = [c for c in load_cases(scenario_path("paper_hardware"))
             if c.id in ("3A", "1A")]
    default_ms = HilParams().link.latency_s * 1000
    settings = [(f"noise x{n:g}, latency {default_ms:g} ms", n, None) for n in NOISE]
    settings += [(f"noise x1, latency {ms:g} ms", 1.0, ms) for ms in LATENCY_MS
                 if ms != default_ms]  # the default setting is already in the noise sweep
    jobs = [(label, c, s, n, ms) for label, n, ms in settings for c in cases
            for s in range(args.trials)]
    res = map_local(_one, jobs, args.workers, 4)
    print(f"{args.trials} seeded trials per setting (seeds 0..{args.trials - 1})")
    print("| setting | 3A collision | 3A outcomes | 1A deadlock | 1A outcomes |")
    print("|---|---|---|---|---|")
    for label, _, _ in settings:
        out = {cid: collections.Counter(o for lb, c, o in res if lb == label and c == cid)
               for cid in ("3A", "1A")}
        print(f"| {label} | {100 * out['3A']['collision'] / args.trials:.0f}% | "
              f"{dict(out['3A'])} | {100 * out['1A']['deadlock'] / args.trials:.0f}% | "
              f"{dict(out['1A'])} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
