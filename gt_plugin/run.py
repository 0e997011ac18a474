"""``python -m gt_plugin.run [CONFIG.sumocfg]``: SUMO with game-theoretic vehicles in the loop.

With no configuration it runs the shipped demonstration (the paper's case 2A pair and two
background cars on the shipped intersection). Exit codes: 0 done (collisions are results, reported,
not errors), 2 bad input. User errors print one line on stderr and no traceback; rows already
written are kept.
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path
from typing import IO, Sequence

from gt_plugin.cli import (UserError, add_params_and_policy, check_output_path, fail,
                           split_sumo_args)
from gt_plugin.data import shipped_demo
from gt_plugin.geometry import PathError
from gt_plugin.measure.fleet import FleetRecorder, TraceRecorder, VehicleSummary
from gt_plugin.measure.listener import StepListener
from gt_plugin.measure.trace import SUMMARY_COLUMNS, TRACE_COLUMNS, TraceRow
from gt_plugin.paramsets import ParamSetError, load_params
from gt_plugin.specs import SpecError, scan_route_files
from gt_plugin.sumo.config import SumoConfigError, read_config
from gt_plugin.sumo.loop import LoopOptions, run_loop

__all__ = ["main"]


def _fmt(x: object) -> str:
    if isinstance(x, bool):
        return "1" if x else "0"
    if isinstance(x, float):
        return "nan" if math.isnan(x) else format(x, ".10g")
    return str(x)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m gt_plugin.run",
        description="Run a SUMO configuration with game-theoretic (Nash / Stackelberg) vehicles. "
                    "Vehicles carrying <param key=\"gt.controller\" .../> are game-controlled.",
        epilog="Options after '--' go to SUMO unchanged, e.g. -- --fcd-output fcd.xml")
    ap.add_argument("config", nargs="?", type=Path,
                    help="the .sumocfg file (default: the shipped demonstration)")
    ap.add_argument("--output", type=Path, help="append one row per game vehicle to this CSV")
    ap.add_argument("--trace", type=Path, help="write one row per vehicle per step to this CSV")
    ap.add_argument("--seed", type=int, help="SUMO's random seed")
    ap.add_argument("--end", type=float, help="stop at this simulation time [s]")
    ap.add_argument("--scale", type=float, default=10.0,
                    help="SUMO metres per controller metre (default 10: the QCar's 1/10 scale; "
                         "1 for real networks with --params full-scale)")
    add_params_and_policy(ap)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    args_in, extra = split_sumo_args(argv)
    args = _parser().parse_args(args_in)
    try:
        return _run(args, extra)
    except UserError as exc:
        return fail(exc)


def _run(args: argparse.Namespace, extra: list[str]) -> int:
    if not (args.scale > 0 and math.isfinite(args.scale)):
        raise UserError(f"--scale {args.scale}: must be a finite number > 0")
    if args.end is not None and not (args.end > 0 and math.isfinite(args.end)):
        raise UserError(f"--end {args.end}: must be a finite number > 0")
    check_output_path(args.output, "--output")
    check_output_path(args.trace, "--trace")
    try:
        pset = load_params(args.params)
        cfg = read_config(args.config if args.config is not None else shipped_demo())
        scan_route_files(cfg.route_files, pset)
    except (SumoConfigError, SpecError, ParamSetError) as exc:
        raise UserError(str(exc)) from None
    base = pset.base

    from gt_plugin.sumo.world import SumoStartError, SumoWorld, sumo_binary_env

    sumo_binary_env()
    sumo_args = ["--collision.check-junctions", "true"]
    if args.seed is not None:
        sumo_args += ["--seed", str(args.seed)]
    if args.end is not None:
        sumo_args += ["--end", str(args.end)]
    try:
        world = SumoWorld(cfg.path, sumo_args + extra)
    except SumoStartError as exc:
        raise UserError(f"{cfg.path}: SUMO refused to start: {exc}") from None
    trace_f: IO[str] | None = None
    out_f: IO[str] | None = None
    fleet: FleetRecorder | None = None
    try:
        step = world.step_length_s()
        if abs(step - base.dt_s) > 1e-9:
            raise UserError(f"{cfg.path}: step length {step} s, but the controllers decide every "
                            f"dt_s = {base.dt_s} s; set <step-length value=\"{base.dt_s}\"/>")
        listeners: list[StepListener] = []
        if args.trace:
            trace_f = open(args.trace, "w", newline="", encoding="utf-8")
            trace_w = csv.writer(trace_f)
            trace_w.writerow(TRACE_COLUMNS)

            def on_row(r: TraceRow) -> None:
                trace_w.writerow([_fmt(r.time_s), r.vehicle, _fmt(r.controlled),
                                  _fmt(r.distance_m), _fmt(r.speed_mps), _fmt(r.accel_mps2),
                                  _fmt(r.decision_us)])

            listeners.append(TraceRecorder(on_row))
        out_w = None
        if args.output:
            new = not args.output.exists() or args.output.stat().st_size == 0
            out_f = open(args.output, "a", newline="", encoding="utf-8")
            out_w = csv.writer(out_f)
            if new:
                out_w.writerow(SUMMARY_COLUMNS)

        def on_done(s: VehicleSummary) -> None:
            if out_w is not None and out_f is not None:
                out_w.writerow([str(cfg.path)] + [_fmt(getattr(s, c)) for c in SUMMARY_COLUMNS[1:]])
                out_f.flush()  # a failure later loses nothing already finished

        fleet = FleetRecorder(on_done)
        listeners.append(fleet)
        try:
            end_t = run_loop(world, LoopOptions(scale=args.scale, params=pset, end_s=args.end,
                                                policy=args.policy), listeners)
        except (SpecError, PathError) as exc:
            raise UserError(str(exc)) from None
    finally:
        for f in (trace_f, out_f):
            if f is not None:
                f.close()
        world.close()
    _print_summary(cfg.path, end_t, fleet.summaries)
    return 0


def _print_summary(config: Path, end_s: float, rows: list[VehicleSummary]) -> None:
    print(f"gt-sumo: {config}: {end_s:.1f} s simulated, {len(rows)} game-controlled vehicle(s)")
    if not rows:
        print("  no vehicle carries gt.controller: nothing was game-controlled")
        return
    head = (f"  {'vehicle':14s} {'controller':11s} {'role':8s} {'min_dist_m':>10s} "
            f"{'avg_mps':>8s} {'decisions':>9s} {'p95_us':>7s} {'collision':>9s} "
            f"{'stuck_s':>7s}  crossed_first")
    print(head)
    shown = rows if len(rows) <= 40 else sorted(
        rows, key=lambda s: (not s.collision, -s.max_standstill_s, s.vehicle))[:40]
    for s in shown:
        print(f"  {s.vehicle:14s} {s.controller:11s} {s.role:8s} {s.min_distance_m:10.3f} "
              f"{s.avg_speed_mps:8.3f} {s.decisions:9d} {s.decision_p95_us:7.1f} "
              f"{'YES' if s.collision else 'no':>9s} {s.max_standstill_s:7.1f}  "
              f"{s.crossed_first}")
    if len(rows) > len(shown):
        print(f"  ... {len(rows) - len(shown)} more (collisions and the longest standing shown; "
              "all in --output)")
    n_coll = sum(s.collision for s in rows)
    stuck = max((s.max_standstill_s for s in rows), default=0.0)
    print(f"  {n_coll} game vehicle(s) in a collision; longest standstill in a game {stuck:.1f} s")
    print("  (distances and speeds in controller units: SUMO metres / --scale; stuck_s: the "
          "longest it stood still while in a game)")


if __name__ == "__main__":
    raise SystemExit(main())
