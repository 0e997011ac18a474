"""``python -m gt_plugin.run [CONFIG.sumocfg]``: SUMO with game-theoretic vehicles in the loop.

With no configuration it runs the shipped demonstration (the paper's case 2A pair and two
background cars on the shipped intersection). Exit codes: 0 done (collisions are results, reported,
not errors), 2 bad input, 130 interrupted. User errors print one line on stderr and no traceback;
rows already written are kept. ``--output`` and ``--trace`` follow :mod:`gt_plugin.outputs`: an
existing file is refused unless ``--overwrite``, each is renamed into place when the run ends, and
every ``--output`` row records what made it.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Sequence

from gt_plugin.cli import (UserError, add_overwrite, add_params_and_policy, add_viewer,
                           compile_kernels_if_cold, fail, split_sumo_args, start_world)
from gt_plugin.control import GAME_CONTROLLER_NAMES, ROLE_NAMES, controller_kind
from gt_plugin.data import shipped_demo
from gt_plugin.geometry import PathError
from gt_plugin.outputs import (RunOutputs, SimProgress, print_summary, run_provenance,
                               say_interrupted)
from gt_plugin.paramsets import ParamSetError, load_params
from gt_plugin.resultfile import claim, params_provenance
from gt_plugin.specs import ShareAssignment, SpecError, scan_route_files
from gt_plugin.sumo.config import SumoConfigError, read_config
from gt_plugin.sumo.display import ShowStates
from gt_plugin.sumo.loop import LoopOptions, run_loop

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m gt_plugin.run",
        description="Run a SUMO configuration with game-theoretic (Nash / Stackelberg) vehicles. "
                    "Vehicles carrying <param key=\"gt.controller\" .../> are game-controlled.",
        epilog="Options after '--' go to SUMO unchanged, e.g. -- --fcd-output fcd.xml")
    ap.add_argument("config", nargs="?", type=Path,
                    help="the .sumocfg file (default: the shipped demonstration)")
    ap.add_argument("--output", type=Path,
                    help="write one row per game vehicle to this CSV, with what made it (an "
                         "existing file is refused unless --overwrite)")
    ap.add_argument("--trace", type=Path,
                    help="write one row per game vehicle per decision to this CSV")
    add_overwrite(ap, "--output and --trace")
    ap.add_argument("--seed", type=int,
                    help="SUMO's random seed, and the draw of --share (default: the "
                         "configuration's seed for SUMO, 0 for the draw)")
    ap.add_argument("--end", type=float, metavar="TIME_S",
                    help="stop at this simulation time [s]: a time on SUMO's clock, not a "
                         "duration (a configuration that begins at 25200 s runs 300 s with "
                         "--end 25500); default: the configuration's end")
    ap.add_argument("--scale", type=float, default=10.0,
                    help="SUMO metres per controller metre (default 10: the QCar's 1/10 scale; "
                         "1 for real networks with --params full-scale)")
    add_params_and_policy(ap)
    ap.add_argument("--share", type=float, metavar="S",
                    help="make this share (0 < S <= 1) of the configuration's vehicles "
                         "game-controlled (those whose files mark no gt.controller), drawn as "
                         "python -m gt_plugin.traffic draws them: a hash of --seed and each id")
    ap.add_argument("--controller", choices=GAME_CONTROLLER_NAMES,
                    help="the --share vehicles' controller (default nash)")
    ap.add_argument("--role", choices=ROLE_NAMES,
                    help="the --share vehicles' role, for --controller stackelberg (default auto: "
                         "from SUMO's right of way, per pair)")
    add_viewer(ap)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    args_in, extra = split_sumo_args(argv)
    args = _parser().parse_args(args_in)
    try:
        return _run(args, extra)
    except UserError as exc:
        return fail(exc)
    except KeyboardInterrupt:
        say_interrupted(args.output, args.trace)
        return 130


def _run(args: argparse.Namespace, extra: list[str]) -> int:
    if not (args.scale > 0 and math.isfinite(args.scale)):
        raise UserError(f"--scale {args.scale}: must be a finite number > 0")
    if args.end is not None and not (args.end > 0 and math.isfinite(args.end)):
        raise UserError(f"--end {args.end}: must be a finite number > 0")
    for flag, path in (("--output", args.output), ("--trace", args.trace)):
        claim(path, flag, args.overwrite)
    if args.output and args.trace and args.output.resolve() == args.trace.resolve():
        raise UserError(f"--output and --trace name the same file, {args.output}")
    assign = _assignment(args)
    try:
        pset = load_params(args.params)
        cfg = read_config(args.config if args.config is not None else shipped_demo())
        scan_route_files(cfg.route_files, pset)
    except (SumoConfigError, SpecError, ParamSetError) as exc:
        raise UserError(str(exc)) from None
    base = pset.base

    sumo_args = ["--collision.check-junctions", "true"]
    if args.seed is not None:
        sumo_args += ["--seed", str(args.seed)]
    if args.end is not None:
        sumo_args += ["--end", str(args.end)]
    world = start_world(cfg.path, sumo_args + extra, args.traci, args.gui)
    outputs: RunOutputs | None = None
    keep = True
    try:
        step = world.step_length_s()
        if abs(step - base.dt_s) > 1e-9:
            raise UserError(f"{cfg.path}: step length {step} s, but the controllers decide every "
                            f"dt_s = {base.dt_s} s; set <step-length value=\"{base.dt_s}\"/>")
        outputs = RunOutputs(cfg.path, args.output, args.trace, run_provenance(
            "sumo", args.policy, *params_provenance(args.params), args.scale, args.seed, extra,
            share=args.share, end_s=args.end))
        begin_t = world.time_s()
        end = args.end if args.end is not None else world.end_time_s()
        compile_kernels_if_cold(base)
        progress = SimProgress(begin_t, end if end and end > 0 else None, sys.stderr, "gt-sumo")
        try:
            end_t = run_loop(world, LoopOptions(scale=args.scale, params=pset, end_s=args.end,
                                                policy=args.policy, assign=assign),
                             [*outputs.listeners, progress, ShowStates(world)])
        except (SpecError, PathError) as exc:
            raise UserError(str(exc)) from None
    except BaseException as exc:
        # bad input found mid-run: the rows finished so far are kept, whole; interrupted: the
        # previous files stay as they were
        keep = isinstance(exc, Exception)
        raise
    finally:
        if outputs is not None:
            outputs.close(keep)
        world.close()
    print_summary("gt-sumo", cfg.path, begin_t, end_t, outputs.fleet.summaries, args.scale,
                  "--scale", "" if assign else " (--share S makes a share of the configuration's "
                  "vehicles game vehicles)")
    return 0


def _assignment(args: argparse.Namespace) -> ShareAssignment | None:
    """``--share`` (with ``--controller`` and ``--role``) as the vehicles it marks."""
    if args.share is None:
        for flag, v in (("--controller", args.controller), ("--role", args.role)):
            if v is not None:
                raise UserError(f"{flag}: only with --share (vehicles whose files mark "
                                "gt.controller keep their own)")
        return None
    if not (math.isfinite(args.share) and 0.0 < args.share <= 1.0):
        raise UserError(f"--share {args.share:g}: must be in (0, 1]")
    controller = args.controller or "nash"
    takes_role = bool(controller_kind(controller).roles)
    if args.role is not None and not takes_role:
        raise UserError(f"--role: only for a controller that takes a role, not {controller}")
    role = (args.role or "auto") if takes_role else None
    return ShareAssignment(0 if args.seed is None else args.seed, args.share, controller, role)


if __name__ == "__main__":
    raise SystemExit(main())
