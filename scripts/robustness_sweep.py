"""Collision and deadlock rates of both policies on the hil stage over sensing noise and latency.

Every sensing error (tach noise, odometry scale error, link noise) times a factor, by the other
car's state latency; the cases 3A (leader-leader, the paper's hardware collision) and 1A (the
symmetric Nash deadlock) by default. Trial k of every cell uses the batch's seed of trial k
(``gt_plugin.batch.trial_seed(0, k)``), so the cells and the batch share their seeds.

    python -m scripts.robustness_sweep --trials 20 --workers 2 \\
        --csv docs/results/robustness_sweep.csv --figure docs/results/robustness_sweep.png \\
        > docs/results/robustness_sweep.txt
"""

from __future__ import annotations

import argparse
import collections
import csv
import itertools
from pathlib import Path

from gt_plugin.jobs import map_local
from gt_plugin.batch import TrialTask, run_trial, trial_seed
from gt_plugin.data import scenario_path
from gt_plugin.scenario import CaseSpec, load_cases
from gt_plugin.stages import make_stage
from hil_bridge import HilParams

NOISE = (0.0, 0.5, 1.0, 2.0, 4.0)
LATENCY_MS = (0.0, 25.0, 50.0, 100.0, 150.0)
POLICIES = ("paper", "safe")


def _one(job: tuple[str, CaseSpec, float, float, int]) -> tuple[str, str, float, float, str]:
    policy, case, noise, latency_ms, k = job
    params = HilParams().with_noise(noise).with_latency(latency_ms / 1000.0)
    stage = make_stage("hil", params=params, policy=policy)
    row = run_trial(TrialTask(case, stage, k, trial_seed(0, k), timing=False))
    return policy, case.id, noise, latency_ms, row["outcome"] or f"error: {row['error']}"


def _figure(rates: dict, cases: list[str], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [(cid, what) for cid in cases for what in ("collision", "deadlock")]
    fig, axes = plt.subplots(len(panels), len(POLICIES), figsize=(4.6 * len(POLICIES),
                                                                    3.1 * len(panels)),
                             squeeze=False, constrained_layout=True)
    for r, (cid, what) in enumerate(panels):
        for c, policy in enumerate(POLICIES):
            ax = axes[r][c]
            grid = [[rates[(policy, cid, n, ms)][what] for n in NOISE] for ms in LATENCY_MS]
            im = ax.imshow(grid, origin="lower", vmin=0.0, vmax=1.0, cmap="Reds", aspect="auto")
            for i, j in itertools.product(range(len(LATENCY_MS)), range(len(NOISE))):
                ax.text(j, i, f"{100 * grid[i][j]:.0f}", ha="center", va="center", fontsize=8)
            ax.set_xticks(range(len(NOISE)), [f"x{n:g}" for n in NOISE])
            ax.set_yticks(range(len(LATENCY_MS)), [f"{ms:g}" for ms in LATENCY_MS])
            ax.set_xlabel("sensing noise factor")
            ax.set_ylabel("latency [ms]")
            ax.set_title(f"{cid} {what} [%], policy {policy}", fontsize=10)
    fig.colorbar(im, ax=axes, shrink=0.6, label="share of trials")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=20, help="seeded trials per cell")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--cases", default="3A,1A", help="hardware case ids")
    ap.add_argument("--csv", type=Path, help="write every cell's rates here")
    ap.add_argument("--figure", type=Path, help="write the heat maps here (PNG)")
    ap.add_argument("--from-csv", type=Path, metavar="CSV",
                    help="draw --figure from a --csv written before, running nothing")
    args = ap.parse_args()
    if args.from_csv:
        with open(args.from_csv, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
        rates = {(r["policy"], r["case"], float(r["noise_factor"]), float(r["latency_ms"])):
                 {"collision": float(r["collision_share"]), "deadlock": float(r["deadlock_share"])}
                 for r in rows}
        if args.figure:
            _figure(rates, list(dict.fromkeys(r["case"] for r in rows)), args.figure)
        return 0
    wanted = [c.strip() for c in args.cases.split(",") if c.strip()]
    by_id = {c.id: c for c in load_cases(scenario_path("paper_hardware"))}
    cases = [by_id[c] for c in wanted]
    jobs = [(p, c, n, ms, k) for p in POLICIES for c in cases for n in NOISE for ms in LATENCY_MS
            for k in range(args.trials)]
    res = map_local(_one, jobs, args.workers, 8)
    counts: dict[tuple, collections.Counter] = collections.defaultdict(collections.Counter)
    for p, cid, n, ms, outcome in res:
        counts[(p, cid, n, ms)][outcome] += 1
    rates = {key: {"collision": cnt["collision"] / args.trials,
                   "deadlock": cnt["deadlock"] / args.trials,
                   "errors": sum(v for o, v in cnt.items() if o.startswith("error"))}
             for key, cnt in counts.items()}
    print(f"{args.trials} seeded trials per cell (the batch's seeds of trials 0..{args.trials - 1}); "
          "collision / deadlock share of trials")
    for cid in wanted:
        print(f"\n{cid}")
        print("| latency \\ noise | " + " | ".join(f"x{n:g} paper | x{n:g} safe" for n in NOISE)
              + " |")
        print("|---|" + "---|" * (2 * len(NOISE)))
        for ms in LATENCY_MS:
            cells = []
            for n in NOISE:
                for p in POLICIES:
                    r = rates[(p, cid, n, ms)]
                    cells.append(f"{100 * r['collision']:.0f}% / {100 * r['deadlock']:.0f}%")
            print(f"| {ms:g} ms | " + " | ".join(cells) + " |")
    if args.csv:
        with open(args.csv, "w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(("policy", "case", "noise_factor", "latency_ms", "trials",
                        "collision_share", "deadlock_share", "errors"))
            for (p, cid, n, ms), r in sorted(rates.items()):
                w.writerow((p, cid, f"{n:g}", f"{ms:g}", args.trials, f"{r['collision']:.4f}",
                            f"{r['deadlock']:.4f}", r["errors"]))
    if args.figure:
        _figure(rates, wanted, args.figure)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
