"""The batch runner on the ideal stage: matches, determinism, what a file records, resume and
its refusals, existing files, interruption, errors, progress, the summary, Dask."""

from __future__ import annotations

import csv
import hashlib
import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import gt_plugin
from gt_plugin.batch import BATCH_COLUMNS, RESULT_COLUMNS, main, trial_seed
from gt_plugin.jobs import Progress
from gt_plugin.measure.trace import BATCH_PROVENANCE

ROOT = Path(__file__).resolve().parents[2]
SIM = ROOT / "scenarios" / "paper_simulation.toml"
HW = ROOT / "scenarios" / "paper_hardware.toml"


def rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_every_table1_case_matches_on_the_ideal_stage_but_the_documented_case_3(tmp_path):
    out = tmp_path / "r.csv"
    assert main([str(SIM), "--stage", "ideal", "--trials", "2", "--workers", "1",
                 "--output", str(out)]) == 0
    got = rows(out)
    assert list(got[0]) == list(RESULT_COLUMNS) + list(BATCH_PROVENANCE) and len(got) == 9 * 2
    for r in got:
        if r["scenario"] == "3":
            assert r["outcome"] == "deadlock" and r["matches_paper"] == "0"  # docs/parameters.md
        else:
            assert r["matches_paper"] == "1", r
        assert r["error"] == "" and float(r["decision_p95_us"]) > 0


def test_every_row_records_what_made_the_file(tmp_path):
    out = tmp_path / "r.csv"
    assert main(["paper_hardware", "--stage", "hil", "--only", "2A", "--trials", "1",
                 "--workers", "1", "--seed", "4", "--noise", "0.5", "--latency-ms", "30",
                 "--no-timing", "--output", str(out)]) == 0
    (r,) = rows(out)
    assert r["matrix"] == "paper_hardware" and r["stage"] == "hil" and r["policy"] == "paper"
    assert r["matrix_sha256"] == hashlib.sha256(HW.read_bytes()).hexdigest()[:16]
    assert r["params"] == "paper" and len(r["params_sha256"]) == 16
    assert (r["noise"], r["latency_ms"]) == ("0.5", "30")
    assert (r["batch_seed"], r["trials"], r["only"], r["no_timing"]) == ("4", "1", "2A", "1")
    assert r["version"] == gt_plugin.__version__
    import pandas as pd

    df = pd.read_csv(out)  # no options: the provenance is plain columns
    assert list(df.columns) == list(BATCH_COLUMNS) and df["batch_seed"].iloc[0] == 4


def test_same_inputs_same_csv_byte_for_byte(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    for out, workers in ((a, "1"), (b, "2")):
        assert main([str(HW), "--stage", "ideal", "--trials", "2", "--workers", workers,
                     "--seed", "5", "--no-timing", "--output", str(out)]) == 0
    assert a.read_bytes() == b.read_bytes()
    assert {r["seed"] for r in rows(a)} == {str(trial_seed(5, 0)), str(trial_seed(5, 1))}


def test_resume_completes_a_truncated_file_into_the_uninterrupted_one(tmp_path):
    full = tmp_path / "full.csv"
    args = [str(HW), "--stage", "ideal", "--trials", "3", "--workers", "1", "--no-timing"]
    assert main(args + ["--output", str(full)]) == 0
    data = full.read_bytes()
    for cut in (len(data) // 3, len(data) // 2 + 7):  # mid-line cuts: a killed writer
        part = tmp_path / f"part{cut}.csv"
        part.write_bytes(data[:cut])
        assert main(args + ["--output", str(part), "--resume"]) == 0
        assert part.read_bytes() == data
        assert not (tmp_path / f"part{cut}.csv.partial").exists()


def test_a_killed_batch_leaves_the_previous_file_and_resume_finishes_it(tmp_path):
    full, part = tmp_path / "full.csv", tmp_path / "part.csv"
    partial = tmp_path / "part.csv.partial"
    args = [sys.executable, "-m", "gt_plugin.batch", str(SIM), "--stage", "ideal", "--trials",
            "12", "--workers", "1", "--no-timing", "--output"]
    subprocess.run(args + [str(full)], check=True, cwd=ROOT, capture_output=True)
    part.write_text("an earlier file\n")
    p = subprocess.Popen(args + [str(part), "--overwrite"], cwd=ROOT,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not partial.exists()
                                           or partial.stat().st_size < 3000):
        time.sleep(0.02)
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    assert part.read_text() == "an earlier file\n"  # the target is untouched until complete
    assert 0 < partial.stat().st_size < full.stat().st_size, "the kill came too late to test"
    r = subprocess.run(args[:-1] + ["--output", str(part)], cwd=ROOT, capture_output=True,
                       text=True)
    assert r.returncode == 2 and "--resume" in r.stderr and "--overwrite" in r.stderr
    subprocess.run(args + [str(part), "--resume"], check=True, cwd=ROOT, capture_output=True)
    assert part.read_bytes() == full.read_bytes() and not partial.exists()


@pytest.mark.parametrize("change, needle", [
    (["--seed", "2"], "--seed 2"),
    (["--policy", "safe"], "--policy safe"),
    (["--trials", "3"], "--trials 3"),
    (["--only", "1A,2A"], "--only 1A,2A"),
    (["--params", "paper.toml"], "--params"),
    (["--timing"], "--no-timing"),
])
def test_resume_refuses_a_file_made_by_another_batch(tmp_path, capsys, change, needle):
    out = tmp_path / "r.csv"
    args = [str(SIM), "--stage", "ideal", "--only", "1A", "--trials", "2", "--workers", "1",
            "--seed", "1", "--no-timing", "--output", str(out)]
    assert main(args) == 0
    before = out.read_bytes()
    capsys.readouterr()
    if change == ["--timing"]:
        args.remove("--no-timing")
        change = []
    if change[:1] == ["--params"]:
        # the same values as the shipped set, from a file: another source, named as such
        own = tmp_path / "paper.toml"
        own.write_text((ROOT / "gt_plugin" / "paramsets" / "paper.toml").read_text())
        change = ["--params", str(own)]
    if change[:1] == ["--seed"]:
        args[args.index("--seed") + 1] = change[1]
        change = []
    assert main(args + change + ["--resume"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and needle in err and "cannot --resume" in err
    assert out.read_bytes() == before
    assert not (tmp_path / "r.csv.partial").exists()


def test_resume_refuses_another_matrix_and_another_stage(tmp_path, capsys):
    """The issue's case: a Table I file resumed as Table II would keep Table I's rows."""
    out = tmp_path / "r.csv"
    assert main(["paper_simulation", "--stage", "ideal", "--workers", "1", "--no-timing",
                 "--output", str(out)]) == 0
    before = out.read_bytes()
    capsys.readouterr()
    assert main(["paper_hardware", "--stage", "ideal", "--workers", "1", "--no-timing",
                 "--output", str(out), "--resume"]) == 2
    assert "the scenario matrix paper_hardware" in capsys.readouterr().err
    assert main(["paper_simulation", "--stage", "sumo", "--workers", "1", "--no-timing",
                 "--output", str(out), "--resume"]) == 2
    assert "--stage sumo" in capsys.readouterr().err
    edited = tmp_path / "paper_simulation.toml"  # same name, other contents
    edited.write_text(SIM.read_text().replace("duration_s = 20.0", "duration_s = 19.0", 1))
    assert edited.read_text() != SIM.read_text()
    assert main([str(edited), "--stage", "ideal", "--workers", "1", "--no-timing",
                 "--output", str(out), "--resume"]) == 2
    assert "the scenario file's contents" in capsys.readouterr().err
    assert out.read_bytes() == before


def test_an_existing_file_is_refused_unless_asked(tmp_path, capsys):
    out = tmp_path / "r.csv"
    out.write_text("someone's results\n")
    args = [str(SIM), "--stage", "ideal", "--only", "1A", "--workers", "1", "--output", str(out)]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "exists" in err and "--resume" in err and "--overwrite" in err
    assert out.read_text() == "someone's results\n"
    assert main(args + ["--resume", "--overwrite"]) == 2
    assert out.read_text() == "someone's results\n"
    assert main(args + ["--overwrite"]) == 0
    assert [r["scenario"] for r in rows(out)] == ["1A"]


def test_an_interrupted_runs_partial_file_is_not_started_over(tmp_path, capsys):
    out = tmp_path / "r.csv"
    args = [str(SIM), "--stage", "ideal", "--only", "1A", "--trials", "2", "--workers", "1",
            "--no-timing", "--output", str(out)]
    assert main(args) == 0
    full = out.read_bytes()
    out.unlink()
    partial = tmp_path / "r.csv.partial"
    partial.write_bytes(full[:full.index(b"\n") + 1 + 40])  # the header and part of a row
    assert main(args) == 2
    assert "r.csv.partial" in capsys.readouterr().err and partial.exists()
    assert main(args + ["--resume"]) == 0
    assert out.read_bytes() == full and not partial.exists()


def test_bad_arguments_are_one_line_errors(tmp_path, capsys):
    assert main([str(SIM), "--stage", "ideal", "--only", "9Z"]) == 2
    assert "no case 9Z" in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text('[[case]]\nid = "X"\nexpected_outcome = "deadlock"\nduration_s = 5\n'
                   'ego = { controller = "nash" }\nobstacle = { controller = "nash", distance_m = 1 }\n')
    assert main([str(bad), "--stage", "ideal"]) == 2
    assert "case 'X': ego: key 'distance_m'" in capsys.readouterr().err
    other = tmp_path / "other.csv"
    other.write_text("a,b\n1,2\n")
    assert main([str(SIM), "--stage", "ideal", "--output", str(other), "--resume"]) == 2
    assert "not a results file" in capsys.readouterr().err
    assert other.read_text() == "a,b\n1,2\n"
    for flag in ("--resume", "--overwrite"):
        assert main([str(SIM), "--stage", "ideal", flag]) == 2
        assert f"{flag} needs --output" in capsys.readouterr().err


def test_existing_traces_are_refused_unless_asked(tmp_path, capsys):
    traces = tmp_path / "traces"
    args = [str(SIM), "--stage", "ideal", "--only", "1A", "--workers", "1", "--traces",
            str(traces)]
    assert main(args + ["--output", str(tmp_path / "a.csv")]) == 0
    trace = traces / "paper_simulation" / "1A_ideal_0000.csv"
    before = trace.read_bytes()
    capsys.readouterr()
    assert main(args + ["--output", str(tmp_path / "b.csv")]) == 2
    assert "1A_ideal_0000.csv" in capsys.readouterr().err
    assert not (tmp_path / "b.csv").exists() and trace.read_bytes() == before
    assert main(args + ["--output", str(tmp_path / "b.csv"), "--overwrite"]) == 0


class Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_is_a_bar_on_a_terminal_and_a_line_now_and_then_in_a_pipe(tmp_path):
    tty, pipe = Tty(), io.StringIO()
    for k, stream in enumerate((tty, pipe)):
        assert main([str(SIM), "--stage", "ideal", "--only", "1A,2A", "--workers", "1",
                     "--output", str(tmp_path / f"r{k}.csv")], progress_stream=stream) == 0
    assert "2/2 trials of 2 cases" in tty.getvalue() and "remaining" in tty.getvalue()
    assert "last done: 2A trial 0" in tty.getvalue()
    assert pipe.getvalue() == ""  # a run shorter than the interval: nothing in a pipe

    now = [0.0]
    log = io.StringIO()
    p = Progress(10, "trials of 5 cases", log, "batch", every_s=30.0, clock=lambda: now[0])
    for k in range(10):
        now[0] += 7.5  # a trial every 7.5 s: a line once 30 s have passed since the last
        p.advance(f"case {k}")
    p.close()
    lines = log.getvalue().splitlines()
    assert lines == ["batch: 4/10 trials of 5 cases, last done: case 3, elapsed 0:30, "
                     "remaining 0:45",
                     "batch: 8/10 trials of 5 cases, last done: case 7, elapsed 1:00, "
                     "remaining 0:15"]  # none at the end: the summary says it is done
    assert "\r" not in log.getvalue()


def test_the_batch_ends_with_a_summary_of_its_file(tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert main([str(SIM), "--stage", "ideal", "--only", "1A,3", "--trials", "2",
                 "--workers", "1", "--output", str(out)]) == 0
    text = capsys.readouterr().out
    assert f"batch: 4 trial(s) of 2 case(s) on the ideal stage in {out} (0 failed)" in text
    line_3 = next(ln for ln in text.splitlines() if ln.strip().startswith("3 "))
    assert line_3.split()[:4] == ["3", "2", "0%", "0"] and "deadlock 100%" in line_3
    # onto standard output, the summary goes to stderr: the CSV stays clean
    assert main([str(SIM), "--stage", "ideal", "--only", "1A", "--workers", "1"]) == 0
    got = capsys.readouterr()
    assert got.out.splitlines()[0] == ",".join(BATCH_COLUMNS) and "batch: 1 trial" in got.err


def test_dask_cluster_gives_the_same_rows_as_local_workers(tmp_path):
    distributed = pytest.importorskip("distributed")
    local, remote = tmp_path / "local.csv", tmp_path / "dask.csv"
    args = [str(HW), "--stage", "ideal", "--trials", "2", "--no-timing", "--seed", "3"]
    assert main(args + ["--workers", "2", "--output", str(local)]) == 0
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        assert main(args + ["--scheduler", cluster.scheduler_address,
                            "--output", str(remote)]) == 0
    assert remote.read_bytes() == local.read_bytes()


def test_an_unreachable_scheduler_leaves_no_file(tmp_path, capsys):
    pytest.importorskip("distributed")
    out = tmp_path / "r.csv"
    # an address Dask refuses at once (an unreachable one fails the same way, after 10 s)
    assert main([str(SIM), "--stage", "ideal", "--only", "1A", "--scheduler",
                 "nope://127.0.0.1:9", "--output", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--scheduler nope://127.0.0.1:9: cannot connect" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []
