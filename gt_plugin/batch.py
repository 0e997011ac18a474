"""``python -m gt_plugin.batch SCENARIOS.toml --stage ideal|sumo|hil``: the paper's matrix, N trials.

One CSV row per trial, written in (case, trial) order and flushed as soon as the rows before it are
done, so an interrupted batch loses nothing already written and ``--resume`` continues it into the
same file it would have written uninterrupted. A trial that raises becomes a row with ``error``
filled; the exit code is then 1. Bad arguments or a bad scenario file: one line, exit code 2.

Trial ``k`` of a batch with ``--seed S`` uses the seed ``trial_seed(S, k)`` (numpy SeedSequence of
``[S, k]``), whatever else the batch holds: ``--only ID --seed S --trials N`` reproduces that case's
first N rows exactly (byte for byte with ``--no-timing``; otherwise but for the wall-clock latency
columns).
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Sequence

import numpy as np

from gt_plugin.cli import (UserError, add_params_and_policy, check_output_path, fail,
                           fixed_params)
from gt_plugin.data import ShippedDataError, scenario_path
from gt_plugin.game import warm_up
from gt_plugin.jobs import error_row as jobs_error_row
from gt_plugin.jobs import fmt as _fmt
from gt_plugin.jobs import run_table
from gt_plugin.measure.recorder import PairResult
from gt_plugin.measure.trace import RESULT_COLUMNS, write_trace
from gt_plugin.scenario import CaseSpec, ScenarioError, load_cases
from gt_plugin.stages import LATENCY_SKIP_S, STAGE_NAMES, Stage, StageError, make_stage

__all__ = ["RESULT_COLUMNS", "TrialTask", "trial_seed", "run_trial", "main"]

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


def _existing(path: Path, batch_seed: int) -> tuple[set[tuple[str, str, str]], int]:
    """Keys of the rows already in a results file, and how many are errors.

    Drops a half-written last line. Refuses a file written with another ``--seed``: appending to
    it would mix two seed sequences in one file.
    """
    if not path.exists() or path.stat().st_size == 0:
        return set(), 0
    data = path.read_bytes()
    if not data.endswith(b"\n"):
        cut = data.rfind(b"\n") + 1
        with open(path, "r+b") as f:
            f.truncate(cut)
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        if tuple(reader.fieldnames or ()) != RESULT_COLUMNS:
            raise UsageError(f"{path}: not a results file of this tool (its header differs); "
                             "cannot --resume into it")
        keys: set[tuple[str, str, str]] = set()
        errors = 0
        for r in reader:
            if r["seed"] != str(trial_seed(batch_seed, int(r["trial"]))):
                raise UsageError(f"{path}: its row {r['scenario']}/{r['trial']} has seed "
                                 f"{r['seed']}, not that of --seed {batch_seed}; resume with the "
                                 "batch's own --seed")
            keys.add((r["scenario"], r["stage"], r["trial"]))
            errors += bool(r["error"])
        return keys, errors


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
    ap.add_argument("--trials", type=int, default=1, help="trials per case (the paper: 100)")
    ap.add_argument("--only", help="comma-separated case ids to run (default: every case)")
    ap.add_argument("--seed", type=int, default=0,
                    help="batch seed; trial k uses SeedSequence([seed, k]) (default 0)")
    ap.add_argument("--workers", type=int, default=max(1, (os.cpu_count() or 1)),
                    help="local worker processes (default: the number of cores)")
    ap.add_argument("--output", type=Path, help="results CSV (default: standard output)")
    ap.add_argument("--traces", type=Path,
                    help="folder for each trial's per-step trace, in TRACES/<scenario>/")
    ap.add_argument("--resume", action="store_true",
                    help="keep the rows already in --output and run only the missing trials")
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


def _run(args: argparse.Namespace, progress_stream: IO[str]) -> int:
    if args.trials < 1:
        raise UsageError(f"--trials {args.trials}: must be >= 1")
    if args.workers < 1:
        raise UsageError(f"--workers {args.workers}: must be >= 1")
    if args.resume and not args.output:
        raise UsageError("--resume needs --output")
    check_output_path(args.output, "--output")
    check_output_path(args.traces, "--traces", folder=True)
    scenarios = scenario_path(args.scenarios)
    stage = _stage(args)
    cases = load_cases(scenarios, fixed_params(args.params, "the batch's pair cases"))
    if args.only:
        wanted = [x.strip() for x in args.only.split(",") if x.strip()]
        known = {c.id for c in cases}
        unknown = [w for w in wanted if w not in known]
        if unknown:
            raise UsageError(f"--only: no case {', '.join(unknown)} in {scenarios} "
                             f"(it has {', '.join(sorted(known))})")
        cases = [c for c in cases if c.id in wanted]
    done, failed_before = _existing(args.output, args.seed) if args.resume else (set(), 0)
    tasks = [TrialTask(c, stage, k, trial_seed(args.seed, k),
                       str(args.traces) if args.traces else None, not args.no_timing,
                       scenarios.stem)
             for c in cases for k in range(args.trials)
             if (c.id, args.stage, str(k)) not in done]
    out: IO[str]
    if args.output:
        new = not args.output.exists() or args.output.stat().st_size == 0
        if not args.resume and not new:
            args.output.unlink()
            new = True
        out = open(args.output, "a", newline="", encoding="utf-8")
    else:
        new, out = True, sys.stdout
    # one QLabs world: its trials run one at a time
    workers = 1 if args.stage == "qlabs" else args.workers
    try:  # error rows kept from before a resume still make the batch fail
        failed = failed_before + run_table(
            run_trial, tasks, RESULT_COLUMNS, out, new, error_row, workers, args.scheduler,
            f"trials of {len(cases)} cases", lambda row: row["scenario"], progress_stream)
    finally:
        if out is not sys.stdout:
            out.close()
    if failed:
        print(f"{failed} trial(s) failed (see the error column)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
