"""``python -m gt_plugin.traffic CFG --share S``: game vehicles in real traffic against SUMO's own.

For every seed, SUMO's own model runs the configuration's demand (model ``sumo``), and then, for
every share, the same demand runs with that share of the vehicles game-controlled (model
``game``): each departing vehicle is drawn with probability ``share`` from a hash of (seed, its
id), so the same vehicles play at one share whatever else runs. One CSV row per (share, seed,
model): collisions (unique pairs, by SUMO's type, and how many involve a game vehicle), arrivals,
mean trip duration and time loss (SUMO's tripinfo), vehicles that stood still through the last
60 s (gridlock), the longest standstill of a game vehicle in a game, decision time and wall time.

Every row also carries what made the file (``TRAFFIC_PROVENANCE``: the configuration's digest,
the parameters', the shares, seeds, span, scale, SUMO's options, the version). ``--output FILE``
is written as ``FILE.partial`` and renamed when every run is in; an existing ``FILE`` is refused
unless ``--overwrite``. Every path a run carries is absolute, so workers in another folder (or on
another machine with the files at the same paths) find the same files.

Exit codes: 0 done, 1 a run failed (its row has ``error``), 2 bad input (one line, no traceback),
130 interrupted (the rows so far in ``FILE.partial``).
"""

from __future__ import annotations

import argparse
import math
import os
import shlex
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Sequence

from gt_plugin.cli import (UserError, absolute_sumo_args, add_overwrite, compile_kernels_if_cold,
                           fail, split_sumo_args)
from gt_plugin.control import GAME_CONTROLLER_NAMES, POLICY_NAMES, ROLE_NAMES, controller_kind
from gt_plugin.jobs import Progress, Row
from gt_plugin.jobs import error_row as jobs_error_row
from gt_plugin.jobs import fmt, run_table
from gt_plugin.measure.trace import TRAFFIC_PROVENANCE
from gt_plugin.measure.traffic import TrafficMeasure
from gt_plugin.paramsets import SHIPPED_SETS, ParamSetError, load_params
from gt_plugin.resultfile import (PartialFile, Provenance, claim, digest, params_provenance,
                                  version)
from gt_plugin.specs import ShareAssignment, SpecError, selected
from gt_plugin.sumo.config import SumoConfigError, read_config

__all__ = ["TRAFFIC_COLUMNS", "TRAFFIC_FILE_COLUMNS", "TrafficTask", "selected", "run_task",
           "main"]

TRAFFIC_COLUMNS = ("network", "share", "seed", "model", "controller", "role", "policy", "params",
                   "sim_s", "departed", "arrived", "mean_duration_s", "mean_time_loss_s",
                   "collisions", "collisions_junction", "collisions_lane", "collisions_game",
                   "standing_last_60s", "stalled_last_60s", "game_vehicles",
                   "max_game_standstill_s",
                   "decision_us_per_vehicle_step", "wall_s", "error")
TRAFFIC_FILE_COLUMNS = TRAFFIC_COLUMNS + TRAFFIC_PROVENANCE  # a traffic file's header


@dataclass(frozen=True)
class TrafficTask:
    """One run: a configuration, a seed, SUMO's own model (share None) or a share of game cars."""

    config: str
    seed: int
    share: float | None
    duration_s: float
    controller: str = "nash"
    role: str = "auto"
    policy: str = "paper"
    params: str = "full-scale"
    scale: float = 1.0
    extra: tuple[str, ...] = ()


def _tripinfo(path: Path) -> tuple[int, float, float]:
    if not path.exists() or path.stat().st_size == 0:
        return 0, math.nan, math.nan
    root = ET.parse(path).getroot()
    trips = root.findall("tripinfo")
    if not trips:
        return 0, math.nan, math.nan
    dur = [float(t.get("duration", "nan")) for t in trips]
    loss = [float(t.get("timeLoss", "nan")) for t in trips]
    return len(trips), sum(dur) / len(dur), sum(loss) / len(loss)


def _fmt(x: object) -> str:
    return fmt(x, 6)


def run_task(task: TrafficTask) -> Row:
    """Run one task; its CSV row (a failure becomes the ``error`` field)."""
    try:
        return _run(task)
    except Exception as exc:  # one failing run must not stop the others
        return error_row(task, exc)


def error_row(task: TrafficTask, exc: BaseException) -> Row:
    """The row of a run that raised (in its worker, or by killing the worker)."""
    return jobs_error_row(TRAFFIC_COLUMNS, _ids(task), exc)


def _ids(task: TrafficTask) -> Row:
    game = task.share is not None
    return {"network": Path(task.config).stem, "share": _fmt(task.share) if game else "",
            "seed": str(task.seed), "model": "game" if game else "sumo",
            "controller": task.controller if game else "", "role":
            task.role if game and controller_kind(task.controller).roles else "",
            "policy": task.policy if game else "", "params": task.params if game else ""}


def _run(task: TrafficTask) -> Row:
    from gt_plugin.sumo.loop import LoopOptions, run_loop
    from gt_plugin.sumo.world import SumoWorld, sumo_binary_env

    sumo_binary_env()
    pset = load_params(task.params)
    t_wall = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="gt_traffic_") as tmp:
        trips = Path(tmp) / "tripinfo.xml"
        args = ["--seed", str(task.seed), "--step-length", str(pset.base.dt_s),
                "--collision.check-junctions", "true", "--collision.action", "warn",
                "--tripinfo-output", str(trips), "--no-warnings", "true", *task.extra]
        world = SumoWorld(Path(task.config), args)
        try:
            begin = world.time_s()
            end = begin + task.duration_s
            m = TrafficMeasure(end)
            if task.share is None:
                window = end - m.window_s - 1e-9
                while world.time_s() < end - 1e-9:
                    world.step()
                    t = world.time_s()
                    m.collisions(world.collisions())
                    # speeds matter only in the last window; before it, who is present
                    m.speeds(t, world.speeds() if t >= window else
                             dict.fromkeys(world.vehicle_ids(), 0.0))
            else:
                assign = ShareAssignment(task.seed, task.share, task.controller,
                                         task.role if controller_kind(task.controller).roles
                                         else None)
                run_loop(world, LoopOptions(scale=task.scale, params=pset, end_s=end,
                                            policy=task.policy, assign=assign), [m])
            sim = world.time_s() - begin
        finally:
            world.close()
        arrived, mean_dur, mean_loss = _tripinfo(trips)
    wall = time.perf_counter() - t_wall
    kinds = list(m.pairs.values())
    row = _ids(task)
    row.update({
        "sim_s": _fmt(sim), "departed": str(len(m.seen)),
        "arrived": str(arrived), "mean_duration_s": _fmt(mean_dur),
        "mean_time_loss_s": _fmt(mean_loss), "collisions": str(len(m.pairs)),
        "collisions_junction": str(sum(k == "junction" for k in kinds)),
        "collisions_lane": str(sum(k != "junction" for k in kinds)),
        "collisions_game": str(sum(a in m.game or b in m.game for a, b in m.pairs)),
        "standing_last_60s": str(m.standing()), "stalled_last_60s": str(m.stalled()),
        "game_vehicles": str(len(m.game)),
        "max_game_standstill_s": _fmt(m.max_standstill_s) if task.share is not None else "",
        "decision_us_per_vehicle_step": _fmt(m.decision_us / m.decisions) if m.decisions
        else "", "wall_s": _fmt(wall), "error": ""})
    return row


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m gt_plugin.traffic",
        description="SUMO's own model and a fleet of game vehicles on the same demand; one CSV "
                    "row per (share, seed, model).",
        epilog="Options after '--' go to SUMO unchanged (both models).")
    ap.add_argument("config", type=Path, help="the .sumocfg (its step length is overridden to "
                                              "the game's dt, 0.1 s)")
    ap.add_argument("--share", required=True,
                    help="share(s) of game vehicles, comma-separated, each in (0, 1]")
    ap.add_argument("--controller", choices=GAME_CONTROLLER_NAMES, default="nash",
                    help="the game vehicles' controller (default nash)")
    ap.add_argument("--role", choices=ROLE_NAMES, default="auto",
                    help="a stackelberg fleet's role: auto (from SUMO's right of way, per pair; "
                         "the default), leader or follower")
    ap.add_argument("--policy", choices=POLICY_NAMES, default="paper",
                    help="control policy: paper (the default) or safe (plus deadlock breaking)")
    ap.add_argument("--params", default="full-scale", metavar="NAME|FILE.toml",
                    help=f"parameter set: {', '.join(SHIPPED_SETS)} or a TOML file "
                         "(default full-scale)")
    ap.add_argument("--scale", type=float, default=1.0,
                    help="SUMO metres per controller metre (default 1: full scale)")
    ap.add_argument("--duration", type=float, default=300.0,
                    help="simulated span from the configuration's begin [s] (default 300)")
    ap.add_argument("--seeds", type=int, default=1,
                    help="seeds 0..N-1, or K..K+N-1 with --first-seed K (default 1)")
    ap.add_argument("--first-seed", type=int, default=0, metavar="K",
                    help="the first seed (default 0): more seeds for a survey already run")
    ap.add_argument("--workers", type=int, default=max(1, (os.cpu_count() or 1)),
                    help="local worker processes (default: the number of cores)")
    ap.add_argument("--scheduler", metavar="ADDRESS",
                    help="run on a running Dask distributed scheduler instead")
    ap.add_argument("--output", type=Path,
                    help="results CSV (default: standard output), written as OUTPUT.partial and "
                         "renamed when every run is in; an existing one is refused unless "
                         "--overwrite")
    add_overwrite(ap, "--output")
    return ap


def main(argv: Sequence[str] | None = None, progress_stream: IO[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    args_in, extra = split_sumo_args(argv)
    args = _parser().parse_args(args_in)
    try:
        return _main(args, extra, progress_stream or sys.stderr)
    except (UserError, SumoConfigError, SpecError, ParamSetError) as exc:
        return fail(exc)
    except KeyboardInterrupt:
        return 130


def _shares(text: str) -> list[float]:
    out = []
    for part in text.split(","):
        try:
            v = float(part)
        except ValueError:
            raise UserError(f"--share {text}: {part!r} is not a number") from None
        if not (0.0 < v <= 1.0):
            raise UserError(f"--share {text}: {v:g} is not in (0, 1]")
        out.append(v)
    return out


def _main(args: argparse.Namespace, extra: list[str], stream: IO[str]) -> int:
    shares = _shares(args.share)
    for name, value, low in (("--seeds", args.seeds, 1), ("--workers", args.workers, 1),
                             ("--first-seed", args.first_seed, 0)):
        if value < low:
            raise UserError(f"{name} {value}: must be >= {low}")
    if not (math.isfinite(args.duration) and args.duration > 0):
        raise UserError(f"--duration {args.duration}: must be a finite number > 0")
    if not (math.isfinite(args.scale) and args.scale > 0):
        raise UserError(f"--scale {args.scale}: must be a finite number > 0")
    if args.overwrite and not args.output:
        raise UserError("--overwrite needs --output")
    claim(args.output, "--output", args.overwrite)
    pset = load_params(args.params)
    cfg = read_config(args.config)
    # every path a task carries is absolute: a worker may run in another folder
    params, params_sha = params_provenance(args.params)
    sumo_args = tuple(absolute_sumo_args(extra))
    config = os.path.abspath(cfg.path)  # as named (a symlink keeps its name: the network column)
    tasks: list[TrafficTask] = []
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    for seed in seeds:
        common = dict(config=config, seed=seed, duration_s=args.duration,
                      controller=args.controller, role=args.role, policy=args.policy,
                      params=params, scale=args.scale, extra=sumo_args)
        tasks.append(TrafficTask(share=None, **common))  # type: ignore[arg-type]
        tasks += [TrafficTask(share=s, **common) for s in shares]  # type: ignore[arg-type]
    prov = Provenance((
        ("config_sha256", digest(Path(config).read_bytes()), "the configuration's contents"),
        ("params_sha256", params_sha, "the parameter set's values"),
        ("shares", ",".join(_fmt(v) for v in shares), "--share"),
        # N for seeds 0..N-1 (as before --first-seed), else the range
        ("seeds", str(args.seeds) if seeds.start == 0 else f"{seeds.start}..{seeds.stop - 1}",
         "--seeds"),
        ("duration_s", _fmt(args.duration), "--duration"),
        ("scale", _fmt(args.scale), "--scale"),
        ("sumo_args", shlex.join(sumo_args), "SUMO's options"),
        ("version", version(), "gt-sumo"),
    ))
    if not args.scheduler:  # one compile here, not one in every local worker
        compile_kernels_if_cold(pset.base, stream)
    progress = Progress(len(tasks), "runs", stream, "traffic")
    out = PartialFile(args.output) if args.output else None
    try:
        rows = run_table(run_task, tasks, TRAFFIC_FILE_COLUMNS, out.file if out else sys.stdout,
                         error_row, True, prov.row(), args.workers, args.scheduler, progress,
                         _label)
    except BaseException as exc:
        if out is not None:
            out.abandon()
            if isinstance(exc, KeyboardInterrupt):
                print(f"interrupted: the rows so far are in {out.partial}; {args.output} is "
                      "as it was", file=sys.stderr)
        raise
    if out is not None:
        out.commit()
    _print_summary(rows, Path(config).stem, args.output, sys.stdout if out else sys.stderr)
    failed = sum(bool(r["error"]) for r in rows)
    if failed:
        print(f"{failed} run(s) failed (see the error column)", file=sys.stderr)
        return 1
    return 0


def _label(row: Row) -> str:
    model = "sumo" if row["model"] == "sumo" else f"game {row['share']}"
    return f"{model} seed {row['seed']}"


def _print_summary(rows: list[Row], network: str, output: Path | None, stream: IO[str]) -> None:
    """A short table of the runs: each model and share, its figures averaged over the seeds."""
    where = f"in {output}" if output else "on standard output"
    failed = sum(bool(r["error"]) for r in rows)
    seeds = len({r["seed"] for r in rows})
    print(f"traffic: {len(rows)} run(s) of {network}, {seeds} seed(s), {where} ({failed} failed)",
          file=stream)
    cols = (("collisions_game", "game_coll", 9, 1), ("collisions", "all_coll", 8, 1),
            ("arrived", "arrived", 7, 0), ("mean_duration_s", "trip_s", 7, 1),
            ("mean_time_loss_s", "loss_s", 7, 1), ("standing_last_60s", "standing", 8, 1),
            ("max_game_standstill_s", "stand_s", 7, 1), ("wall_s", "wall_s", 7, 1))
    print(f"  {'model':6s} {'share':>5s} {'runs':>4s} "
          + " ".join(f"{h:>{w}s}" for _, h, w, _ in cols), file=stream)
    for key in dict.fromkeys((r["model"], r["share"]) for r in rows):
        mine = [r for r in rows if (r["model"], r["share"]) == key]
        ok = [r for r in mine if not r["error"]]
        cells = []
        for col, _, w, digits in cols:
            vals = [float(r[col]) for r in ok if r[col] not in ("", "nan")]
            cells.append(f"{sum(vals) / len(vals):{w}.{digits}f}" if vals else f"{'-':>{w}s}")
        fails = f"  ({len(mine) - len(ok)} failed)" if len(ok) < len(mine) else ""
        print(f"  {key[0]:6s} {key[1] or '-':>5s} {len(mine):4d} " + " ".join(cells) + fails,
              file=stream)
    print("  (means over the seeds; game_coll: collisions with a game vehicle; standing: "
          "vehicles standing through the last 60 s; stand_s: a game vehicle's longest standstill "
          "in a game)", file=stream)


if __name__ == "__main__":
    raise SystemExit(main())
