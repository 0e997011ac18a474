"""Comparing fresh runs with the stored baseline (``tests/baseline/data``): helpers for the tests.

Rows are compared on every column both sides have but the wall-clock ones, the package's
version (a release moves it, not a figure) and a batch's trial count, so a new column (a results
file that records more) does not count as a change, while any figure that moves does.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from tests.baseline.regenerate import (DATA, RUN_WALL, TRAFFIC_WALL, read_csv, run_rows,
                                       table_path, traffic_rows)

__all__ = ["TIMING", "NOT_COMPARED", "differences", "table_differences", "run_differences",
           "traffic_differences"]

TIMING = frozenset({"decision_mean_us", "decision_p95_us", "decision_wcet_us",
                    *RUN_WALL, *TRAFFIC_WALL})
# the batch's trial count is how many trials it ran, not a figure of any row (the default run
# compares the first trials of a stored 100-trial table)
NOT_COMPARED = TIMING | {"version", "trials"}


def differences(got: list[dict[str, str]], want: list[dict[str, str]],
                key: tuple[str, ...], limit: int = 5) -> list[str]:
    """What differs between two lists of rows (the first ``limit`` differences, as lines)."""
    out: list[str] = []
    if len(got) != len(want):
        out.append(f"{len(got)} rows, the baseline has {len(want)}")
    for g, w in zip(got, want):
        cols = [c for c in w if c in g and c not in NOT_COMPARED]
        diff = [f"{c}: {g[c]!r} (baseline {w[c]!r})" for c in cols if g[c] != w[c]]
        if diff:
            out.append(f"{'/'.join(w.get(k, '?') for k in key)}: " + "; ".join(diff))
        if len(out) >= limit:
            break
    return out


def table_differences(matrix: str, stage: str, policy: str, trials: int,
                      workers: int = 1) -> list[str]:
    """Run the first ``trials`` trials of every case of a stored table; what differs."""
    from gt_plugin.batch import main as batch
    from tests.baseline.regenerate import table_command

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "t.csv"
        code = batch(table_command(matrix, stage, policy, trials, out, workers))
        if code != 0:
            return [f"the batch exited {code}"]
        got = read_csv(out)
    want = [r for r in read_csv(table_path(matrix, stage, policy)) if int(r["trial"]) < trials]
    return differences(got, want, ("scenario", "trial"))


def run_differences(folder: str, name: str, cfg: Path, policy: str, share: str,
                    duration_s: float) -> list[str]:
    """``gt_plugin.run --share`` on a network against its stored rows."""
    want = read_csv(DATA / folder / "run" / f"{name}_{policy}_{share}.csv.gz")
    got = run_rows(str(cfg), policy, share, duration_s)
    return differences(got, want, ("vehicle",))


def traffic_differences(folder: str, name: str, cfg: Path, policy: str,
                        shares: tuple[str, ...], duration_s: float,
                        workers: int = 1, seeds: int = 1) -> list[str]:
    """``gt_plugin.traffic`` on a network against its stored rows."""
    want = read_csv(DATA / folder / "traffic" / f"{name}_{policy}.csv")
    got = traffic_rows(cfg, policy, shares, duration_s, workers, seeds)
    return differences(got, want, ("model", "share", "seed"))
