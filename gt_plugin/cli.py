"""What every command line shares: SUMO's pass-through options, one-line user errors, output paths,
the parameter set and the policy.

A user error is printed as one line on stderr (``error: ...``) with exit code 2 and no traceback.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

from gt_plugin.control import POLICY_NAMES
from gt_plugin.game import GameParams
from gt_plugin.paramsets import SHIPPED_SETS, ParamSetError, load_params

if TYPE_CHECKING:  # the port to SUMO is imported when a world starts, not before
    from gt_plugin.sumo.world import SumoWorld

__all__ = ["UserError", "one_line", "split_sumo_args", "check_output_path", "fail",
           "add_params_and_policy", "add_viewer", "fixed_params", "start_world"]


class UserError(Exception):
    """Bad input: printed as one line, exit code 2."""


def one_line(exc: BaseException | str) -> str:
    """The message on one line (SUMO's messages may span lines)."""
    return " ".join(str(exc).split())


def fail(exc: BaseException | str) -> int:
    """Print a user error as one line on stderr; returns the exit code 2."""
    print(f"error: {one_line(exc)}", file=sys.stderr)
    return 2


def split_sumo_args(argv: Sequence[str] | None) -> tuple[list[str], list[str]]:
    """(our arguments, SUMO's): everything after the first ``--`` goes to SUMO unchanged."""
    args = list(sys.argv[1:] if argv is None else argv)
    if "--" in args:
        k = args.index("--")
        return args[:k], args[k + 1:]
    return args, []


def _can_write_in(folder: Path) -> str | None:
    """Why a file cannot be made in ``folder`` (None: it can): tried, not guessed from
    permission bits (root passes every access test, and /proc refuses anyway)."""
    try:
        fd, name = tempfile.mkstemp(prefix=".gt_sumo_probe_", dir=folder)
    except OSError as exc:
        return exc.strerror or str(exc)
    os.close(fd)
    os.unlink(name)
    return None


def check_output_path(path: Path | None, flag: str, folder: bool = False) -> None:
    """An output the command will write must have a folder to go in that it may write; checked
    before any work, by making (and removing) a file there.

    ``folder``: the path is itself a folder the command creates (its parent must exist), or one
    that exists and that it writes into.

    Raises
    ------
    UserError
        Naming the option, the path and what is wrong.
    """
    if path is None:
        return
    if folder and path.exists() and not path.is_dir():
        raise UserError(f"{flag} {path}: exists and is not a folder")
    if not folder and path.is_dir():
        raise UserError(f"{flag} {path}: is a folder, not a file")
    if folder and path.is_dir():
        why = _can_write_in(path)
        if why:
            raise UserError(f"{flag} {path}: cannot write into it ({why})")
        return
    parent = path.resolve().parent
    if not parent.is_dir():
        raise UserError(f"{flag} {path}: the folder {parent} does not exist")
    why = _can_write_in(parent)
    if why:
        raise UserError(f"{flag} {path}: cannot write in the folder {parent} ({why})")


def add_params_and_policy(ap: argparse.ArgumentParser) -> None:
    """The two options every command line shares: the parameter set and the policy."""
    ap.add_argument("--params", default="paper", metavar="NAME|FILE.toml",
                    help=f"base game parameters of every game vehicle: a shipped set "
                         f"({', '.join(SHIPPED_SETS)}) or a TOML file; gt.* keys still override "
                         "per vehicle (default paper)")
    ap.add_argument("--policy", default="paper", choices=POLICY_NAMES,
                    help="control policy of game vehicles without gt.policy: paper (the paper's "
                         "algorithm, the default) or safe (robust to estimation error, deadlock "
                         "breaking, SUMO's right of way, a safety filter)")


def fixed_params(name: str, who: str) -> GameParams:
    """The base game parameters of ``--params NAME`` for ``who``, whose cars are not SUMO
    vehicles to derive values from (the pair cases, the QCars): a set with ``[derive]`` is a
    one-line error, as is a set that cannot be read."""
    try:
        pset = load_params(name)
    except ParamSetError as exc:
        raise UserError(str(exc)) from None
    if pset.derives:
        raise UserError(f"--params {name}: the set derives values from each SUMO vehicle "
                        f"([derive], for --scale 1 in gt_plugin.run); {who} take sets without it")
    return pset.base


def start_world(config: Path, sumo_args: list[str], traci: bool = False, gui: bool = False
                ) -> "SumoWorld":
    """Start SUMO on ``config`` for a command line: a refusal (SUMO's own reason) or ``--gui``
    without a display is a one-line :class:`UserError`."""
    from gt_plugin.sumo.world import (GuiUnavailableError, SumoStartError, SumoWorld,
                                      sumo_binary_env)

    sumo_binary_env()
    try:
        return SumoWorld(config, sumo_args, traci=traci, gui=gui)
    except GuiUnavailableError as exc:
        raise UserError(str(exc)) from None
    except SumoStartError as exc:
        raise UserError(f"{config}: SUMO refused to start: {exc}") from None


def add_viewer(ap: argparse.ArgumentParser) -> None:
    """``--gui`` and ``--traci``: the same loop through TraCI instead of libsumo."""
    ap.add_argument("--gui", action="store_true",
                    help="watch the run in sumo-gui (through TraCI; it starts at once and closes "
                         "at the end); needs a display")
    ap.add_argument("--traci", action="store_true",
                    help="run through TraCI with the headless sumo binary, the path --gui takes "
                         "(default: libsumo, in process, faster); the same rows either way")
