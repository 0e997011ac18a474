"""``python -m gt_plugin.run_qlabs [SCENARIOS] --case ID``: one case on virtual QCar 2s in QLabs.

The paper's second stage (Quanser Interactive Labs, through Quanser's ``qvl`` and ``pal``; see
:mod:`gt_plugin.stages.qlabs` and docs/qlabs.md). Start QLabs and open a world first; the case
runs in real time. Exit codes: 0 done; 2 bad input, Quanser's software missing, or a car that does
not respond (its model not started, its HIL card not opened, no motion under its commands), after
the cars are stopped: one line on stderr naming what, for a car its name and HIL port. Quanser's
own lines (pal's, qvl's) go to stdout before the result line.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Sequence

from gt_plugin.cli import UserError, add_overwrite, fail
from gt_plugin.control import POLICY_NAMES
from gt_plugin.data import ShippedDataError, scenario_path
from gt_plugin.measure.trace import write_trace
from gt_plugin.resultfile import claim
from gt_plugin.scenario import ScenarioError, load_cases

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m gt_plugin.run_qlabs",
        description="Run one case of a scenario matrix on two virtual QCar 2s in Quanser "
                    "Interactive Labs (needs Quanser's qvl and pal; real time).")
    ap.add_argument("scenarios", nargs="?", default="paper_hardware",
                    help="a scenario TOML file or a shipped matrix (default paper_hardware)")
    ap.add_argument("--case", required=True, metavar="ID", help="the case id, e.g. 3A")
    ap.add_argument("--policy", default="paper", choices=POLICY_NAMES,
                    help="control policy of the game cars (default paper)")
    ap.add_argument("--seed", type=int, default=0, help="seeds the link's noise (default 0)")
    ap.add_argument("--host", default="localhost", help="where QLabs runs (default localhost)")
    ap.add_argument("--origin", default="0,0", metavar="X,Y",
                    help="the conflict point in the QLabs world [QCar metres] (default 0,0)")
    ap.add_argument("--trace", type=Path,
                    help="write the per-tick trace to this CSV (an existing one is refused "
                         "unless --overwrite)")
    add_overwrite(ap, "--trace")
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    args = _parser().parse_args(argv)
    from hil_bridge import QCarUnavailableError
    from hil_bridge.qlabs import QLabsUnavailableError

    try:
        return _run(args)
    except (UserError, ScenarioError, ShippedDataError, QLabsUnavailableError,
            QCarUnavailableError) as exc:
        return fail(exc)


def _run(args: argparse.Namespace) -> int:
    from gt_plugin.stages.qlabs import QLabsStage
    from hil_bridge.qlabs import require_quanser

    claim(args.trace, "--trace", args.overwrite)
    try:
        origin = tuple(float(v) for v in args.origin.split(","))
    except ValueError:
        origin = ()
    if len(origin) != 2 or not all(math.isfinite(v) for v in origin):
        raise UserError(f"--origin {args.origin!r}: give two numbers, X,Y")
    cases = {c.id: c for c in load_cases(scenario_path(args.scenarios))}
    if args.case not in cases:
        raise UserError(f"--case {args.case}: no such case (there are {', '.join(cases)})")
    require_quanser()
    stage = QLabsStage(policy=args.policy, host=args.host, origin_m=origin)  # type: ignore[arg-type]
    result = stage.run_case(cases[args.case], args.seed, latency_skip_s=2.0)
    m = result.metrics
    print(f"qlabs: case {args.case}, policy {args.policy}: {m.outcome} (paper: "
          f"{cases[args.case].expected_outcome}); min distance {m.min_distance_m:.3f} m; "
          f"ego clears at {m.ego_clear_time_s:.2f} s, obstacle at {m.obstacle_clear_time_s:.2f} s")
    if args.trace:
        write_trace(args.trace, result.trace)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
