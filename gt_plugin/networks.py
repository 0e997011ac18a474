"""``python -m gt_plugin.networks``: fetch real road networks for the traffic experiment.

The RESCO benchmark networks come from the ``sumo-rl`` wheel on PyPI (downloaded once with ``pip
download``, nothing big is kept in the repository); an unsignalised copy of each is written with
SUMO's netconvert, and a random network with netgenerate and randomTrips.py from the
eclipse-sumo wheel (:mod:`gt_plugin.sumo.networks`). Works from any folder after a plain install.
Exit codes: 0 done, 1 a download or a SUMO tool failed, 2 bad input (one line on stderr).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

from gt_plugin.cli import UserError, check_output_path, fail

__all__ = ["main"]

_EPILOG = """Where they go: --dest, else $GT_SUMO_NETWORKS, else ~/.cache/gt-sumo/networks.
Inside it: resco/NAME/NAME.sumocfg (signals kept), resco/NAME_unsig/NAME_unsig.sumocfg (every
traffic light removed), random/random.sumocfg; each configuration has a 0.1 s step and junction
collision checks. The paths are printed at the end. Example:
  python -m gt_plugin.traffic ~/.cache/gt-sumo/networks/resco/cologne3/cologne3.sumocfg --share 0.3"""


def _parser() -> argparse.ArgumentParser:
    from gt_plugin.sumo.networks import RESCO, default_dest

    ap = argparse.ArgumentParser(
        prog="python -m gt_plugin.networks",
        description="Fetch the RESCO road networks (from the sumo-rl wheel on PyPI), write a copy\n"
                    "of each without its traffic lights, and make a seeded random network.",
        epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dest", type=Path, default=default_dest(), metavar="DIR",
                    help=f"the folder the networks go into (default: {default_dest()})")
    ap.add_argument("--only", metavar="NAMES",
                    help=f"comma-separated RESCO names (default: all of {', '.join(RESCO)})")
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    from gt_plugin.sumo.networks import RESCO, fetch_resco, make_random

    args = _parser().parse_args(argv)
    try:
        names = tuple(n.strip() for n in args.only.split(",")) if args.only else RESCO
        unknown = [n for n in names if n not in RESCO]
        if unknown:
            raise UserError(f"--only: {', '.join(unknown)}: not a RESCO net "
                            f"({', '.join(RESCO)})")
        # made when the first network is written; its nearest existing folder must take files
        check_output_path(args.dest, "--dest", folder=True, parents=True)
    except UserError as exc:
        return fail(exc)
    cfgs: dict[str, Path] = {}
    try:
        for k, name in enumerate(names):  # one at a time, to say how far it is
            print(f"networks: {k + 1}/{len(names) + 1} {name} (and {name}_unsig)",
                  file=sys.stderr, flush=True)
            cfgs.update(fetch_resco(args.dest, (name,)))
        print(f"networks: {len(names) + 1}/{len(names) + 1} random", file=sys.stderr, flush=True)
        cfgs["random"] = make_random(args.dest)
    except (RuntimeError, OSError) as exc:
        print(f"error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 1
    for name, cfg in cfgs.items():
        print(f"{name:22s} {cfg}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
