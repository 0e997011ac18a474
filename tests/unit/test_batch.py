"""The batch runner on the ideal stage: matches, determinism, resume, errors, progress, Dask."""

from __future__ import annotations

import csv
import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gt_plugin.batch import RESULT_COLUMNS, main, trial_seed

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
    assert list(got[0]) == list(RESULT_COLUMNS) and len(got) == 9 * 2
    for r in got:
        if r["scenario"] == "3":
            assert r["outcome"] == "deadlock" and r["matches_paper"] == "0"  # docs/parameters.md
        else:
            assert r["matches_paper"] == "1", r
        assert r["error"] == "" and float(r["decision_p95_us"]) > 0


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


def test_resume_after_a_real_kill(tmp_path):
    full, part = tmp_path / "full.csv", tmp_path / "part.csv"
    args = [sys.executable, "-m", "gt_plugin.batch", str(SIM), "--stage", "ideal", "--trials",
            "12", "--workers", "1", "--no-timing", "--output"]
    subprocess.run(args + [str(full)], check=True, cwd=ROOT)
    p = subprocess.Popen(args + [str(part)], cwd=ROOT)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not part.exists() or part.stat().st_size < 3000):
        time.sleep(0.02)
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    assert 0 < part.stat().st_size < full.stat().st_size, "the kill came too late to test"
    subprocess.run(args + [str(part), "--resume"], check=True, cwd=ROOT)
    assert part.read_bytes() == full.read_bytes()


def test_resume_refuses_a_file_written_with_another_seed(tmp_path, capsys):
    out = tmp_path / "r.csv"
    args = [str(SIM), "--stage", "ideal", "--only", "1A", "--trials", "2", "--workers", "1",
            "--no-timing", "--output", str(out)]
    assert main(args + ["--seed", "1"]) == 0
    before = out.read_bytes()
    assert main(args + ["--seed", "2", "--resume"]) == 2
    assert "--seed 2" in capsys.readouterr().err
    assert out.read_bytes() == before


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


def test_progress_bar_only_on_a_terminal(tmp_path):
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    tty, pipe = Tty(), io.StringIO()
    for stream in (tty, pipe):
        assert main([str(SIM), "--stage", "ideal", "--only", "1A,2A", "--workers", "1",
                     "--output", str(tmp_path / "r.csv")], progress_stream=stream) == 0
    assert "2/2 trials of 2 cases" in tty.getvalue() and "remaining" in tty.getvalue()
    assert pipe.getvalue() == ""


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
