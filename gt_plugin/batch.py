"""``python -m gt_plugin.batch SCENARIOS.toml --stage ideal|sumo|hil``: the paper's matrix, N trials.

One CSV row per trial, written in (case, trial) order and flushed as soon as the rows before it are
done, into ``FILE.partial`` beside ``--output FILE``, renamed onto ``FILE`` when the batch is
complete: an interrupted batch leaves ``FILE`` as it was and its rows so far in ``FILE.partial``,
which ``--resume`` continues into the file the batch would have written uninterrupted. Every row
carries the batch's provenance (``BATCH_PROVENANCE``: matrix, parameters, sensing, seed, trials,
version); ``--resume`` refuses a file made otherwise, and an existing file is refused without
``--resume`` or ``--overwrite``. A trial that raises becomes a row with ``error`` filled; the exit
code is then 1. Bad arguments or a bad scenario file: one line, exit code 2. Interrupted (Ctrl-C):
exit code 130, the rows kept in ``FILE.partial``.

Trial ``k`` of a batch with ``--seed S`` uses the seed ``trial_seed(S, k)`` (numpy SeedSequence of
``[S, k]``), whatever else the batch holds: ``--only ID --seed S --trials N`` reproduces that case's
first N rows exactly (byte for byte with ``--no-timing``; otherwise but for the wall-clock latency
columns).
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import os
import sys
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Sequence

import numpy as np

from gt_plugin.cli import (UserError, add_overwrite, add_params_and_policy,
                           compile_kernels_if_cold, fail, fixed_params)
from gt_plugin.data import ShippedDataError, scenario_path
from gt_plugin.game import warm_up
from gt_plugin.jobs import Progress, Row
from gt_plugin.jobs import error_row as jobs_error_row
from gt_plugin.jobs import fmt as _fmt
from gt_plugin.jobs import run_table
from gt_plugin.measure.recorder import PairResult
from gt_plugin.measure.trace import BATCH_PROVENANCE, RESULT_COLUMNS, write_trace
from gt_plugin.resultfile import (PartialFile, Provenance, claim, digest, params_provenance,
                                  partial_path, version)
from gt_plugin.scenario import CaseSpec, ScenarioError, load_cases
from gt_plugin.stages import LATENCY_SKIP_S, STAGE_NAMES, Stage, StageError, make_stage

__all__ = ["RESULT_COLUMNS", "BATCH_COLUMNS", "TrialTask", "trial_seed", "run_trial", "main"]

BATCH_COLUMNS = RESULT_COLUMNS + BATCH_PROVENANCE  # a batch file's header

TIMING_COLUMNS = ("decision_mean_us", "decision_p95_us", "decision_wcet_us")


@dataclass(frozen=True)
class TrialTask:
    """One trial to run: everything a worker process needs (picklable)."""

    case: CaseSpec
    stage: Stage
    trial: int
    seed: int
    traces_dir: str | None = None
    timing: bool = True
    scenario_stem: str = "scenarios"


def trial_seed(batch_seed: int, trial: int) -> int:
    """The seed of trial ``trial`` of a batch started with ``batch_seed`` (31-bit)."""
    state = np.random.SeedSequence([batch_seed, trial]).generate_state(1)[0]
    return int(state) & 0x7FFFFFFF


def _run_stage(task: TrialTask) -> PairResult:
    warm_up(task.case.params)  # a worker's first trial must not time the kernel cache load
    return task.stage.run_case(task.case, task.seed, LATENCY_SKIP_S)


def run_trial(task: TrialTask) -> dict[str, str]:
    """Run one trial and return its CSV row (strings); an exception becomes the ``error`` field."""
    c = task.case
    row = _ids(task)
    try:
        result = _run_stage(task)
    except Exception as exc:  # a failing trial must not stop the batch
        return error_row(task, exc)
    m = result.metrics
    lat = m.ego_latency
    row.update({
        "min_distance_m": _fmt(m.min_distance_m),
        "ego_avg_speed_mps": _fmt(m.ego_avg_speed_mps),
        "decision_mean_us": _fmt(lat.mean_us) if task.timing else "",
        "decision_p95_us": _fmt(lat.p95_us) if task.timing else "",
        "decision_wcet_us": _fmt(lat.max_us) if task.timing else "",
        "collision": "1" if m.collision else "0",
        "outcome": m.outcome,
        "matches_paper": "1" if m.outcome == c.expected_outcome else "0",
        "ego_clear_time_s": _fmt(m.ego_clear_time_s),
        "obstacle_clear_time_s": _fmt(m.obstacle_clear_time_s),
        "error": "",
    })
    if task.traces_dir:
        write_trace(Path(task.traces_dir) / task.scenario_stem
                    / trace_name(c.id, task.stage.name, task.trial, _policy(task.stage)),
                    result.trace, task.timing)
    return row


def _ids(task: TrialTask) -> dict[str, str]:
    """The fields that name a trial, on its row whatever happened."""
    c = task.case
    return {
        "scenario": c.id, "stage": task.stage.name, "policy": _policy(task.stage),
        "trial": str(task.trial), "seed": str(task.seed),
        "ego_controller": c.ego.controller, "ego_role": c.ego.role or "",
        "obstacle_controller": c.obstacle.controller, "obstacle_role": c.obstacle.role or "",
        "expected_outcome": c.expected_outcome,
    }


def error_row(task: TrialTask, exc: BaseException) -> dict[str, str]:
    """The row of a trial that raised (in its worker, or by killing the worker)."""
    return jobs_error_row(RESULT_COLUMNS, _ids(task), exc)


def _policy(stage: Stage) -> str:
    return str(getattr(stage, "policy", "paper"))


def trace_name(case_id: str, stage: str, trial: int, policy: str = "paper") -> str:
    """File name of a trial's trace, in ``--traces DIR/<scenario file stem>/``; a policy other
    than the paper's is part of the stage's name (``3A_hil-safe_0000.csv``)."""
    label = stage if policy == "paper" else f"{stage}-{policy}"
    return f"{case_id}_{label}_{trial:04d}.csv"


class UsageError(UserError):
    """Bad arguments: one line, exit code 2."""


def _resume_from(path: Path, prov: Provenance) -> tuple[tuple[Path, int] | None, list[Row]]:
    """Where a resumed batch continues (``FILE.partial`` if an interrupted run left one, else the
    finished ``FILE``; None: neither exists) and how many of its bytes are whole rows, with those
    rows. Nothing is changed here.

    Raises
    ------
    UsageError
        The file is not a batch file of this version, or a row of it was made otherwise (another
        matrix, stage, policy, parameter set, sensing, seed, trial count, case selection, timing
        or version): one line naming the first difference.
    """
    partial = partial_path(path)
    src = partial if partial.exists() else path if path.exists() else None
    if src is None:
        return None, []
    data = src.read_bytes()
    whole = data[:data.rfind(b"\n") + 1]  # a killed writer's half-written last line is dropped
    if not whole:
        return (src, 0), []
    refuse = f"{src}: cannot --resume into it"
    try:
        text = whole.decode("utf-8")
    except UnicodeDecodeError:
        raise UsageError(f"{refuse}: not a results file of this tool (not UTF-8 text)") from None
    reader = csv.DictReader(io.StringIO(text, newline=""))
    head = tuple(reader.fieldnames or ())
    if head != BATCH_COLUMNS:
        k = next((i for i, (a, b) in enumerate(zip(head, BATCH_COLUMNS)) if a != b),
                 min(len(head), len(BATCH_COLUMNS)))
        what = (f"column {k + 1} is {head[k]!r}, not {BATCH_COLUMNS[k]!r}" if k < len(head)
                and k < len(BATCH_COLUMNS) else f"it has no column {BATCH_COLUMNS[k]!r}"
                if k < len(BATCH_COLUMNS) else f"it has an extra column {head[k]!r}")
        raise UsageError(f"{refuse}: not a results file of this tool and version ({what})")
    rows = list(reader)
    for r in rows:
        diff = prov.difference(r)
        if diff:
            raise UsageError(f"{refuse}: its row {r['scenario']}/{r['trial']} was {diff}; give "
                             "another --output, or --overwrite to replace it")
    return (src, len(whole)), rows


def _provenance(args: argparse.Namespace, scenarios: Path, stage: Stage) -> Provenance:
    """What makes this batch's rows what they are, as the columns of ``BATCH_PROVENANCE``."""
    hil = args.stage == "hil"
    hp = getattr(stage, "params", None)
    noise = _fmt(args.noise if args.noise is not None else 1.0) if hil else ""
    latency = _fmt(hp.link.latency_s * 1000.0, 6) if hil and hp is not None else ""
    params, params_sha = params_provenance(args.params)
    only = ",".join(x.strip() for x in args.only.split(",") if x.strip()) if args.only else ""
    return Provenance((
        ("stage", args.stage, "--stage"),
        ("policy", _policy(stage), "--policy"),
        ("matrix", scenarios.stem, "the scenario matrix"),
        ("matrix_sha256", digest(scenarios.read_bytes()), "the scenario file's contents"),
        ("params", params, "--params"),
        ("params_sha256", params_sha, "the parameter set's values"),
        ("noise", noise, "--noise"),
        ("latency_ms", latency, "--latency-ms"),
        ("batch_seed", str(args.seed), "--seed"),
        ("trials", str(args.trials), "--trials"),
        ("only", only, "--only"),
        ("no_timing", "1" if args.no_timing else "0", "--no-timing"),
        ("version", version(), "gt-sumo"),
    ))


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m gt_plugin.batch",
                                 description="Run a scenario matrix on one stage, N trials each; "
                                             "one CSV row per trial.")
    ap.add_argument("scenarios",
                    help="a scenario TOML file, or the name of a shipped matrix "
                         "(paper_simulation: Table I; paper_hardware: Table II)")
    ap.add_argument("--stage", choices=STAGE_NAMES, required=True,
                    help="ideal: the controller's kinematic model; sumo: the shipped SUMO "
                         "intersection; hil: SUMO with the game cars as simulated QCar 2s; "
                         "qlabs: virtual QCar 2s in Quanser Interactive Labs")
    ap.add_argument("--trials", type=int, default=1,
                    help="trials per case (default 1; the paper: 100)")
    ap.add_argument("--only", help="comma-separated case ids to run (default: every case)")
    ap.add_argument("--seed", type=int, default=0,
                    help="batch seed; trial k uses SeedSequence([seed, k]) (default 0)")
    ap.add_argument("--workers", type=int, default=max(1, (os.cpu_count() or 1)),
                    help="local worker processes (default: the number of cores)")
    ap.add_argument("--output", type=Path,
                    help="results CSV (default: standard output), written as OUTPUT.partial and "
                         "renamed when the batch is complete; an existing one is refused unless "
                         "--resume or --overwrite")
    ap.add_argument("--traces", type=Path,
                    help="folder for each trial's per-step trace, in TRACES/<scenario>/")
    ap.add_argument("--resume", action="store_true",
                    help="continue the batch in --output (its .partial if it was interrupted): "
                         "keep its rows and run only the missing trials; refused if it was made "
                         "by another batch (matrix, stage, policy, parameters, sensing, seed, "
                         "trials, cases, timing or version)")
    add_overwrite(ap, "--output and the trials' traces")
    ap.add_argument("--scheduler", metavar="ADDRESS",
                    help="run the trials on a running Dask distributed scheduler instead")
    ap.add_argument("--no-timing", action="store_true",
                    help="leave the wall-clock latency columns empty (byte-identical reruns)")
    add_params_and_policy(ap)
    ap.add_argument("--noise", type=float, metavar="F",
                    help="hil stage: multiply every sensing error by F (0: exact sensing; "
                         "default 1, the shipped sensing model)")
    ap.add_argument("--latency-ms", type=float, metavar="L",
                    help="hil stage: latency of the other car's states [ms] (default: the "
                         "shipped link's)")
    ap.add_argument("--qlabs-host", default="localhost", metavar="HOST",
                    help="qlabs stage: where Quanser Interactive Labs runs (default localhost; "
                         "the stage needs Quanser's qvl and pal, and runs one trial at a time, "
                         "in real time)")
    return ap


def _stage(args: argparse.Namespace) -> Stage:
    """The stage the arguments name, with the options it takes; one line for one it does not."""
    options: dict[str, object] = {"policy": args.policy}
    if args.stage == "hil":
        from hil_bridge import HilParams  # only the hil stage knows the QCar

        hp = HilParams()
        if args.noise is not None:
            if not (math.isfinite(args.noise) and args.noise >= 0):
                raise UsageError(f"--noise {args.noise}: must be a finite number >= 0")
            hp = hp.with_noise(args.noise)
        if args.latency_ms is not None:
            if not (math.isfinite(args.latency_ms) and args.latency_ms >= 0):
                raise UsageError(f"--latency-ms {args.latency_ms}: must be a finite number >= 0")
            hp = hp.with_latency(args.latency_ms / 1000.0)
        options["params"] = hp
    else:
        for flag, v in (("--noise", args.noise), ("--latency-ms", args.latency_ms)):
            if v is not None:
                raise UsageError(f"{flag}: the {args.stage} stage has no sensing model; it "
                                 "applies to --stage hil only")
    if args.stage == "qlabs":
        from hil_bridge.qlabs import QLabsUnavailableError, require_quanser

        try:
            require_quanser()
        except QLabsUnavailableError as exc:
            raise UsageError(str(exc)) from None
        options["host"] = args.qlabs_host
    elif args.qlabs_host != "localhost":
        raise UsageError("--qlabs-host: only for --stage qlabs")
    return make_stage(args.stage, **options)


def main(argv: Sequence[str] | None = None, progress_stream: IO[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    args = _parser().parse_args(argv)
    try:
        return _run(args, progress_stream or sys.stderr)
    except (UserError, ScenarioError, ShippedDataError, StageError) as exc:
        return fail(exc)
    except KeyboardInterrupt:
        return 130


def _run(args: argparse.Namespace, progress_stream: IO[str]) -> int:
    if args.trials < 1:
        raise UsageError(f"--trials {args.trials}: must be >= 1")
    if args.workers < 1:
        raise UsageError(f"--workers {args.workers}: must be >= 1")
    for flag, given in (("--resume", args.resume), ("--overwrite", args.overwrite)):
        if given and not args.output:
            raise UsageError(f"{flag} needs --output")
    claim(args.output, "--output", args.overwrite, args.resume)
    claim(args.traces, "--traces", args.overwrite, folder=True)
    scenarios = scenario_path(args.scenarios)
    stage = _stage(args)
    base = fixed_params(args.params, "the batch's pair cases")
    cases = load_cases(scenarios, base)
    if args.only:
        wanted = [x.strip() for x in args.only.split(",") if x.strip()]
        known = {c.id for c in cases}
        unknown = [w for w in wanted if w not in known]
        if unknown:
            raise UsageError(f"--only: no case {', '.join(unknown)} in {scenarios} "
                             f"(it has {', '.join(sorted(known))})")
        cases = [c for c in cases if c.id in wanted]
    prov = _provenance(args, scenarios, stage)
    keep, before = _resume_from(args.output, prov) if args.resume else (None, [])
    done = {(r["scenario"], r["trial"]) for r in before}
    traces = str(args.traces.resolve()) if args.traces else None  # the same folder on any worker
    tasks = [TrialTask(c, stage, k, trial_seed(args.seed, k), traces, not args.no_timing,
                       scenarios.stem)
             for c in cases for k in range(args.trials) if (c.id, str(k)) not in done]
    if args.traces and not (args.resume or args.overwrite):
        _refuse_existing_traces(args.traces, tasks)
    if args.resume and keep is not None and not tasks and keep[0] == args.output:
        written: list[Row] = []  # the file is complete: nothing to run, nothing to rewrite
    else:
        if not args.scheduler:  # one compile here, not one in every local worker
            compile_kernels_if_cold(base, progress_stream)
        written = _write(args, tasks, prov, keep, len(cases), progress_stream)
    rows = before + written
    _print_summary(rows, args, len(cases), sys.stdout if args.output else sys.stderr)
    failed = sum(bool(r["error"]) for r in rows)  # error rows kept by a resume count too
    if failed:
        print(f"{failed} trial(s) failed (see the error column)", file=sys.stderr)
        return 1
    return 0


def _refuse_existing_traces(folder: Path, tasks: list[TrialTask]) -> None:
    for t in tasks:
        p = folder / t.scenario_stem / trace_name(t.case.id, t.stage.name, t.trial,
                                                  _policy(t.stage))
        if p.exists():
            raise UsageError(f"--traces {folder}: already holds {p.relative_to(folder)}, a trace "
                             "this batch writes; --resume (with --output) continues that batch, "
                             "--overwrite replaces the traces")


def _write(args: argparse.Namespace, tasks: list[TrialTask], prov: Provenance,
           keep: tuple[Path, int] | None, n_cases: int, progress_stream: IO[str]) -> list[Row]:
    """Run the tasks, their rows into --output's partial file (renamed when complete) or onto
    standard output."""
    # one QLabs world: its trials run one at a time
    workers = 1 if args.stage == "qlabs" else args.workers
    progress = Progress(len(tasks), f"trials of {n_cases} cases", progress_stream, "batch")
    label = _trial_label
    if not args.output:
        return run_table(run_trial, tasks, BATCH_COLUMNS, sys.stdout, error_row, True,
                         prov.row(), workers, args.scheduler, progress, label)
    out = PartialFile(args.output, keep)
    try:
        written = run_table(run_trial, tasks, BATCH_COLUMNS, out.file, error_row,
                            keep is None or keep[1] == 0, prov.row(), workers, args.scheduler,
                            progress, label)
    except KeyboardInterrupt:
        out.abandon()
        print(f"interrupted: the rows so far are in {out.partial}; the same command with "
              "--resume continues the batch", file=sys.stderr)
        raise
    except BaseException:
        out.abandon()
        raise
    out.commit()
    return written


def _trial_label(row: Row) -> str:
    return f"{row['scenario']} trial {row['trial']}"


def _print_summary(rows: list[Row], args: argparse.Namespace, n_cases: int,
                   stream: IO[str]) -> None:
    """A short table of the file's trials, case by case: outcomes, matches, collisions."""
    where = f"in {args.output}" if args.output else "on standard output"
    failed = sum(bool(r["error"]) for r in rows)
    policy = f", policy {args.policy}" if args.policy != "paper" else ""
    print(f"batch: {len(rows)} trial(s) of {n_cases} case(s) on the {args.stage} stage{policy} "
          f"{where} ({failed} failed)", file=stream)
    if not rows:
        return
    print(f"  {'case':8s} {'trials':>6s} {'matches':>7s} {'collisions':>10s} "
          f"{'min_dist_m':>10s}  outcomes", file=stream)
    for case in dict.fromkeys(r["scenario"] for r in rows):
        mine = [r for r in rows if r["scenario"] == case]
        ok = [r for r in mine if not r["error"]]
        shares = Counter(r["outcome"] for r in ok)
        outcomes = ", ".join(f"{k} {100 * v / len(ok):.0f}%" for k, v in shares.most_common())
        if len(ok) < len(mine):
            outcomes += f"{', ' if ok else ''}{len(mine) - len(ok)} failed"
        match = f"{100 * sum(r['matches_paper'] == '1' for r in ok) / len(ok):.0f}%" if ok else "-"
        dists = [float(r["min_distance_m"]) for r in ok]
        dist = f"{sum(dists) / len(dists):.3f}" if dists else "-"
        print(f"  {case:8s} {len(mine):6d} {match:>7s} "
              f"{sum(r['collision'] == '1' for r in ok):10d} {dist:>10s}  {outcomes}",
              file=stream)


if __name__ == "__main__":
    raise SystemExit(main())
