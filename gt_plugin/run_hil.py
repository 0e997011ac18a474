"""``python -m hil_bridge.run [CONFIG.sumocfg]``: the SUMO world with its game vehicles as QCar 2s.

(The command keeps its name in ``hil_bridge``; the code lives here, with the other command lines.)

Every ``gt.controller`` vehicle becomes a simulated QCar 2 running its own 100 Hz loop (or, with
``--pal VEHICLE --realtime``, Quanser's real car through ``pal``). Default: as fast as possible and
deterministic per seed; ``--realtime`` paces the loop by the wall clock and reports the jitter.

``--output``, ``--trace`` and ``--faults`` follow :mod:`gt_plugin.outputs`: an existing file is
refused unless ``--overwrite``, each is renamed into place when complete, and every ``--output`` row
records what made it.

Exit codes: 0 done, 2 bad input (one line on stderr, no traceback), 130 interrupted.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from dataclasses import replace
from pathlib import Path
from typing import Sequence

from gt_plugin.cli import (UserError, add_overwrite, add_params_and_policy, add_viewer,
                           compile_kernels_if_cold, fail, fixed_params, split_sumo_args,
                           start_world)
from gt_plugin.data import shipped_demo
from gt_plugin.geometry import PathError
from gt_plugin.outputs import (RunOutputs, SimProgress, print_summary, run_provenance,
                               say_interrupted)
from gt_plugin.resultfile import claim, params_provenance, replaced_when_written
from gt_plugin.specs import SpecError, scan_route_files
from gt_plugin.stages.hil_loop import HilRun, run_hil
from gt_plugin.sumo.config import SumoConfigError, read_config
from gt_plugin.sumo.display import ShowStates
from hil_bridge import FAULT_KINDS, HilParams, PalQCar2, QCarUnavailableError, SimulatedQCar2
from hil_bridge.protocol import QCar2

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m hil_bridge.run",
        description="Run a SUMO configuration with its game vehicles as QCar 2s, each on its own "
                    "100 Hz loop.",
        epilog="Options after '--' go to SUMO unchanged.")
    ap.add_argument("config", nargs="?", type=Path,
                    help="the .sumocfg file (default: the shipped demonstration)")
    ap.add_argument("--seed", type=int, default=0, help="seeds plants, noise, phases (default 0)")
    ap.add_argument("--end", type=float, metavar="TIME_S",
                    help="stop at this simulation time [s]: a time on SUMO's clock, not a "
                         "duration (default: the configuration's end)")
    ap.add_argument("--realtime", action="store_true",
                    help="pace the 100 Hz loops by the wall clock, enforce deadlines, report jitter")
    ap.add_argument("--noise", type=float, default=1.0, metavar="F",
                    help="multiply every sensing error by F (0: exact sensing; default 1)")
    ap.add_argument("--latency-ms", type=float, metavar="L",
                    help=f"latency of the other vehicles' states [ms] (default "
                         f"{HilParams().link.latency_s * 1000:g}, the shipped link's)")
    ap.add_argument("--jitter-ms", type=float, default=0.0, metavar="J",
                    help="standard deviation of each tick's timing jitter [ms] (default 0)")
    ap.add_argument("--pal", metavar="VEHICLE",
                    help="drive this vehicle with Quanser's real QCar (needs pal and --realtime)")
    ap.add_argument("--faults", type=Path, help="write every watchdog fault to this CSV")
    ap.add_argument("--output", type=Path,
                    help="write one row per game car to this CSV, with what made it (the columns "
                         "of gt_plugin.run --output)")
    ap.add_argument("--trace", type=Path,
                    help="write one row per game car per decision to this CSV (the columns of "
                         "gt_plugin.run --trace)")
    add_overwrite(ap, "--output, --trace and --faults")
    add_params_and_policy(ap)
    add_viewer(ap)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    args_in, extra = split_sumo_args(argv)
    args = _parser().parse_args(args_in)
    try:
        run = _run(args, extra)
    except (UserError, SumoConfigError, SpecError, PathError, QCarUnavailableError) as exc:
        return fail(exc)
    except KeyboardInterrupt:
        say_interrupted(args.output, args.trace)
        return 130
    _print(run, args.realtime)
    return 0


def _params(args: argparse.Namespace) -> HilParams:
    for name in ("noise", "jitter_ms"):
        v = getattr(args, name)
        if not (math.isfinite(v) and v >= 0):
            raise UserError(f"--{name.replace('_', '-')} {v}: must be a finite number >= 0")
    p = HilParams(realtime=args.realtime, jitter_s=args.jitter_ms / 1000.0).with_noise(args.noise)
    if args.latency_ms is not None:
        if not (math.isfinite(args.latency_ms) and args.latency_ms >= 0):
            raise UserError(f"--latency-ms {args.latency_ms}: must be a finite number >= 0")
        p = p.with_latency(args.latency_ms / 1000.0)
    if args.realtime:
        p = replace(p, watchdog=replace(p.watchdog, enforce_deadline=True))
    return p


def _run(args: argparse.Namespace, extra: list[str]) -> HilRun:
    if args.pal and not args.realtime:
        raise UserError("--pal drives a real car: it needs --realtime")
    params = _params(args)
    outs = [(f, p) for f, p in (("--faults", args.faults), ("--output", args.output),
                                ("--trace", args.trace)) if p is not None]
    for flag, path in outs:
        claim(path, flag, args.overwrite)
    for k, (flag, path) in enumerate(outs):
        for other, p in outs[k + 1:]:
            if path.resolve() == p.resolve():
                raise UserError(f"{flag} and {other} name the same file, {path}")
    base = fixed_params(args.params, "the hil stage's QCars")
    cfg = read_config(args.config if args.config is not None else shipped_demo())
    scan_route_files(cfg.route_files, base)

    def make_car(vid: str, seed: int) -> QCar2:
        if vid == args.pal:
            return PalQCar2(pwm_limit=params.pi.limit)
        return SimulatedQCar2(seed=seed, drivetrain=params.drivetrain, sensors=params.sensors,
                              pwm_limit=params.pi.limit)

    sumo_args = ["--collision.check-junctions", "true", "--seed", str(args.seed)]
    world = start_world(cfg.path, sumo_args + extra, args.traci, args.gui)
    begin = world.time_s()
    end = args.end if args.end is not None else world.end_time_s()
    if not (end and end > 0):
        world.close()
        raise UserError(f"{cfg.path}: no end time; give --end SECONDS")
    scale = params.scale.sumo_m_per_qcar_m
    outputs = RunOutputs(cfg.path, args.output, args.trace, run_provenance(
        "hil", args.policy, *params_provenance(args.params), scale, args.seed, extra,
        end_s=args.end, noise=args.noise, latency_ms=params.link.latency_s * 1000.0,
        jitter_ms=args.jitter_ms, realtime=args.realtime))
    keep = True
    try:
        compile_kernels_if_cold(base)
        progress = SimProgress(begin, end, sys.stderr, "hil")
        run = run_hil(world, params, args.seed, end, latency_skip_s=2.0, make_car=make_car,
                      listeners=[*outputs.listeners, progress, ShowStates(world)], base=base,
                      policy=args.policy)
        end_t = world.time_s()
    except BaseException as exc:
        keep = isinstance(exc, Exception)  # bad input: finished rows kept; interrupted: not
        raise
    finally:
        outputs.close(keep)
        world.close()
    print_summary("hil", cfg.path, begin, end_t, outputs.fleet.summaries, scale,
                  "QCar metres, the QCar's scale")
    if args.faults:
        with replaced_when_written(args.faults) as tmp, \
                open(tmp, "w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(("time_s", "vehicle", "kind", "acted", "detail"))
            for car in run.cars:
                for flt in car.faults:
                    w.writerow((f"{flt.time_s:.4f}", flt.vehicle, flt.kind, int(flt.acted),
                                flt.detail))
    return run


def _print(run: HilRun, realtime: bool) -> None:
    print(f"hil: {len(run.cars)} QCar(s); timing per 10 ms control step after the first 2 s")
    print(f"  {'vehicle':14s} {'controller':11s} {'role':8s} {'steps':>6s} {'mean_ms':>8s} "
          f"{'wcet_ms':>8s}  faults")
    for c in run.cars:
        counts = {k: sum(1 for f in c.faults if f.kind == k) for k in FAULT_KINDS}
        faults = ", ".join(f"{k} {n}" for k, n in counts.items() if n) or "none"
        print(f"  {c.vehicle:14s} {c.controller:11s} {c.role:8s} {c.control_steps:6d} "
              f"{c.latency.mean_us / 1000:8.4f} {c.latency.max_us / 1000:8.4f}  {faults}")
    if realtime and run.pacing is not None:
        p = run.pacing
        print(f"  pacing: {p.simulated_s:.3f} s simulated in {p.wall_s:.3f} s of wall time; "
              f"{p.ticks} ticks, lateness min {p.lateness_min_us:.0f} us, median "
              f"{p.lateness_median_us:.0f} us, p95 {p.lateness_p95_us:.0f} us, max "
              f"{p.lateness_max_us:.0f} us")


if __name__ == "__main__":
    raise SystemExit(main())
