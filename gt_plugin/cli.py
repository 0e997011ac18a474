"""What every command line shares: SUMO's pass-through options, one-line user errors, output paths,
the parameter set and the policy.

A user error is printed as one line on stderr (``error: ...``) with exit code 2 and no traceback.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
from pathlib import Path
from typing import IO, TYPE_CHECKING, Sequence

from gt_plugin.control import POLICY_NAMES
from gt_plugin.game import GameParams
from gt_plugin.paramsets import SHIPPED_SETS, ParamSetError, load_params

if TYPE_CHECKING:  # the port to SUMO is imported when a world starts, not before
    from gt_plugin.sumo.world import SumoWorld

__all__ = ["UserError", "one_line", "split_sumo_args", "check_output_path", "fail",
           "add_params_and_policy", "add_viewer", "fixed_params", "start_world", "kernels_cold",
           "compile_kernels_if_cold", "add_overwrite", "absolute_sumo_args"]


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


# SUMO's options that take file names: --net-file, --route-files, --fcd-output, --error-log ...
# (their short forms too); --output-prefix (a prefix) and --no-step-log (a switch) are left alone
_PATH_OPTION = re.compile(r"^(-[cnra]|--(?!no-)[\w.-]*(file|files|output|log))$")


def absolute_sumo_args(args: Sequence[str]) -> list[str]:
    """SUMO's own options with the file names they carry made absolute (against this folder), so
    that a worker running in another folder, or on another machine with the files at the same
    paths, reads and writes the same files. Values in ``--name=value`` form are handled too."""
    out: list[str] = []
    takes_path = False
    for a in args:
        if takes_path and not a.startswith("-"):
            a = _absolute_list(a)
        elif a.startswith("--") and "=" in a:
            name, value = a.split("=", 1)
            if _PATH_OPTION.match(name):
                a = f"{name}={_absolute_list(value)}"
        takes_path = bool(_PATH_OPTION.match(a))
        out.append(a)
    return out


def _absolute_list(value: str) -> str:
    return ",".join(os.path.abspath(os.path.expanduser(p)) if p else p for p in value.split(","))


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


def check_output_path(path: Path | None, flag: str, folder: bool = False,
                      parents: bool = False) -> None:
    """An output the command will write must have a folder to go in that it may write; checked
    before any work, by making (and removing) a file there. Nothing is left behind.

    ``folder``: the path is itself a folder the command creates (its parent must exist, or with
    ``parents`` its nearest existing ancestor, which the command then creates it in), or one that
    exists and that it writes into.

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
    if folder and parents:
        while not parent.exists() and parent != parent.parent:
            parent = parent.parent
        if not parent.is_dir():
            raise UserError(f"{flag} {path}: {parent} is not a folder")
    if not parent.is_dir():
        raise UserError(f"{flag} {path}: the folder {parent} does not exist")
    why = _can_write_in(parent)
    if why:
        raise UserError(f"{flag} {path}: cannot write in the folder {parent} ({why})")


def kernels_cold() -> bool:
    """Whether numba must compile the decision kernels before the first decision: a kernel of
    ``gt_plugin.game`` (or of the SUMO loop's geometry, ``gt_plugin.geometry.kernels``) without a
    fresh entry in numba's on-disk cache (none yet, or one made for another version of its
    source). Read from numba's cache index, without compiling."""
    import gt_plugin.game.kernels as kernels
    import gt_plugin.game.nplayer as nplayer
    import gt_plugin.geometry.kernels as geometry
    from numba.core.registry import CPUDispatcher

    seen: set[int] = set()
    for module in (kernels, nplayer, geometry):
        for f in vars(module).values():
            if not isinstance(f, CPUDispatcher) or id(f) in seen:
                continue
            seen.add(id(f))
            cache_file = getattr(getattr(f, "_cache", None), "_cache_file", None)
            if cache_file is None:  # not cached on disk (cache=False): nothing to look at
                continue
            try:
                # numba's own reader: empty when the index is missing, stale or another version's
                if not cache_file._load_index():
                    return True
            except Exception:  # a numba whose cache reads otherwise: say nothing, not guess
                return False
    return False


def compile_kernels_if_cold(params: GameParams, stream: IO[str] | None = None) -> bool:
    """On a cold cache (:func:`kernels_cold`), say so in one line on ``stream`` (stderr) and
    compile every kernel here, once, before any worker or timed loop starts; returns whether it
    did. A warm cache costs nothing here: each loop loads its kernels itself."""
    if not kernels_cold():
        return False
    out = stream or sys.stderr
    print("gt-sumo: compiling the decision kernels (first use of this install, about 30 s; "
          "cached for later runs)", file=out, flush=True)
    from gt_plugin.game import warm_up
    from gt_plugin.geometry.kernels import warm_up_geometry

    warm_up(params)
    warm_up_geometry()
    return True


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


def add_overwrite(ap: argparse.ArgumentParser, what: str = "the output files") -> None:
    """``--overwrite``: replace an existing output (refused without it, in one line)."""
    ap.add_argument("--overwrite", action="store_true",
                    help=f"replace {what} if they exist (without it an existing one is refused "
                         "before any work); the new file takes its place only once complete")


def add_viewer(ap: argparse.ArgumentParser) -> None:
    """``--gui`` and ``--traci``: the same loop through TraCI instead of libsumo."""
    ap.add_argument("--gui", action="store_true",
                    help="watch the run in sumo-gui (through TraCI; it starts at once and closes "
                         "at the end); needs a display")
    ap.add_argument("--traci", action="store_true",
                    help="run through TraCI with the headless sumo binary, the path --gui takes "
                         "(default: libsumo, in process, faster); the same rows either way")
