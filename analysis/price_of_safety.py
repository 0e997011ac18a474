"""Two batches of the same cases and seeds, one per policy, side by side: outcome shares and the
mean time at which the first car clears the conflict point (the price of safety).

    python -m gt_plugin.batch paper_hardware --stage hil --trials 100 --output paper.csv
    python -m gt_plugin.batch paper_hardware --stage hil --trials 100 --policy safe --output safe.csv
    python -m analysis.price_of_safety paper.csv safe.csv
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd


def _shares(g: pd.DataFrame) -> str:
    vc = g["outcome"].value_counts(normalize=True)
    return ", ".join(f"{k} {100 * v:.0f}%" for k, v in vc.items())


def table(paper: pd.DataFrame, safe: pd.DataFrame) -> str:
    """The markdown table of both batches, case by case (in the paper batch's order)."""
    lines = ["| case | paper: outcomes | paper: first clear [s] | safe: outcomes | "
             "safe: first clear [s] | safe / paper |", "|---|---|---|---|---|---|"]
    for cid in paper["scenario"].unique():
        a, b = paper[paper["scenario"] == cid], safe[safe["scenario"] == cid]
        fa = a[["ego_clear_time_s", "obstacle_clear_time_s"]].min(axis=1)
        fb = b[["ego_clear_time_s", "obstacle_clear_time_s"]].min(axis=1)
        both = fa.notna().all() and fb.notna().all() and len(b) > 0
        ratio = f"{fb.mean() / fa.mean():.2f}" if both else "-"
        ma = f"{fa.mean():.2f}" if fa.notna().all() else "-"
        mb = f"{fb.mean():.2f}" if len(b) and fb.notna().all() else "-"
        lines.append(f"| {cid} | {_shares(a)} | {ma} | {_shares(b) if len(b) else '-'} | {mb} "
                     f"| {ratio} |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paper", type=Path, help="results CSV of the paper policy")
    ap.add_argument("safe", type=Path, help="results CSV of the safe policy, same cases and seeds")
    args = ap.parse_args()
    frames = []
    for p in (args.paper, args.safe):
        try:
            frames.append(pd.read_csv(p, dtype={"scenario": str}))
        except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
            print(f"error: {p}: {exc}", file=sys.stderr)
            return 2
    print("'-': a first clearing is missing in some trial (a deadlock or a collision)")
    print(table(*frames))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
