"""One convention for every output of every command (docs/batch.md, "Output files"): a location
that cannot be written is one line before any work; an existing file is refused unless asked; a
file appears whole, only when complete; an interrupted run leaves the previous file as it was."""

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

from gt_plugin.outputs import RUN_FILE_COLUMNS
from gt_plugin.traffic import TRAFFIC_FILE_COLUMNS
from tests.integration.helpers import ROOT, SHIPPED_CFG, SHIPPED_NET, game_vehicle, write_case


def _cli(module: str, *args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    # this checkout's code wherever it runs (an editable install elsewhere must not answer)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", module, *args], capture_output=True, text=True,
                          cwd=cwd, env=env, timeout=300)


def _one_line(r: subprocess.CompletedProcess, *needles: str) -> str:
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    for n in needles:
        assert n in lines[0], lines[0]
    return lines[0]


def _tiny_config(tmp_path: Path) -> Path:
    return write_case(tmp_path, SHIPPED_NET, [game_vehicle("v1", "W2C C2E", 93.6, "nash")],
                      end=5.0)


# every output option of every command: (module, the arguments before it, the option)
OUTPUTS = [
    ("gt_plugin.run", ["--end", "2"], "--output"),
    ("gt_plugin.run", ["--end", "2"], "--trace"),
    ("hil_bridge.run", ["--end", "2"], "--output"),
    ("hil_bridge.run", ["--end", "2"], "--trace"),
    ("hil_bridge.run", ["--end", "2"], "--faults"),
    ("gt_plugin.batch", ["paper_hardware", "--stage", "ideal", "--only", "1A"], "--output"),
    ("gt_plugin.batch", ["paper_hardware", "--stage", "ideal", "--only", "1A"], "--traces"),
    ("gt_plugin.traffic", ["CFG", "--share", "1", "--duration", "2"], "--output"),
    ("gt_plugin.run_qlabs", ["--case", "3A"], "--trace"),
    ("analysis.report", ["RESULTS"], "--out"),
    ("gt_plugin.networks", [], "--dest"),
]
FILE_OUTPUTS = [o for o in OUTPUTS if o[2] not in ("--traces", "--out", "--dest")]


def _args(tmp_path: Path, before: list[str]) -> list[str]:
    subs = {"CFG": str(_tiny_config(tmp_path)), "RESULTS": str(tmp_path / "results.csv")}
    return [subs.get(a, a) for a in before]


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs /proc")
@pytest.mark.parametrize("module, before, flag", OUTPUTS, ids=[f"{m}{f}" for m, _, f in OUTPUTS])
def test_a_location_that_exists_but_cannot_be_written_is_one_line(tmp_path, module, before,
                                                                  flag):
    target = "/proc/nope" if flag in ("--traces", "--out", "--dest") else "/proc/nope.csv"
    r = _cli(module, *_args(tmp_path, before), flag, target, cwd=tmp_path)
    line = _one_line(r, flag, "/proc")
    assert "cannot write" in line
    assert r.stdout == ""  # nothing ran
    assert {p.name for p in tmp_path.iterdir()} <= {"case.rou.xml", "case.sumocfg"}


@pytest.mark.parametrize("module, before, flag", FILE_OUTPUTS,
                         ids=[f"{m}{f}" for m, _, f in FILE_OUTPUTS])
def test_an_existing_file_is_refused_and_kept(tmp_path, module, before, flag):
    target = tmp_path / "mine.csv"
    target.write_text("someone's rows\n")
    r = _cli(module, *_args(tmp_path, before), flag, str(target), cwd=tmp_path)
    line = _one_line(r, flag, str(target), "--overwrite")
    if module == "gt_plugin.batch":
        assert "--resume" in line
    assert target.read_text() == "someone's rows\n"
    assert not (tmp_path / "mine.csv.partial").exists()


def _csv(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        return list(r.fieldnames or ()), list(r)


def test_overwrite_replaces_every_output_of_a_run_once_it_is_complete(tmp_path):
    files = {flag: tmp_path / f"{flag[2:]}.csv" for flag in ("--output", "--trace", "--faults")}
    for f in files.values():
        f.write_text("old\n")
    r = _cli("hil_bridge.run", "--end", "3", "--seed", "2", "--overwrite",
             *(a for flag, f in files.items() for a in (flag, str(f))))
    assert r.returncode == 0, r.stderr
    head, rows = _csv(files["--output"])
    assert head == list(RUN_FILE_COLUMNS) and len(rows) == 2
    assert {(r["stage"], r["seed"], r["end_s"], r["noise"]) for r in rows} == {("hil", "2", "3",
                                                                                 "1")}
    assert _csv(files["--trace"])[0][:2] == ["time_s", "vehicle"]
    assert _csv(files["--faults"])[0] == ["time_s", "vehicle", "kind", "acted", "detail"]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(f.name for f in files.values())


def test_run_output_records_the_run(tmp_path):
    out = tmp_path / "o.csv"
    r = _cli("gt_plugin.run", str(_tiny_config(tmp_path)), "--end", "4", "--seed", "9",
             "--policy", "safe", "--output", str(out), "--", "--time-to-teleport", "-1")
    assert r.returncode == 0, r.stderr
    (row,) = _csv(out)[1]
    assert (row["stage"], row["default_policy"], row["params"], row["scale"], row["seed"],
            row["end_s"], row["share"], row["noise"]) == ("sumo", "safe", "paper", "10", "9", "4",
                                                          "", "")
    assert row["sumo_args"] == "--time-to-teleport -1"
    import pandas as pd

    assert list(pd.read_csv(out).columns) == list(RUN_FILE_COLUMNS)


def test_traffic_output_records_the_command(tmp_path):
    cfg = _tiny_config(tmp_path)
    out = tmp_path / "t.csv"
    r = _cli("gt_plugin.traffic", cfg.name, "--share", "0.5,1", "--duration", "4",
             "--workers", "1", "--output", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    head, rows = _csv(out)
    assert head == list(TRAFFIC_FILE_COLUMNS) and [r["model"] for r in rows] == ["sumo", "game",
                                                                                  "game"]
    import hashlib

    assert {(r["config_sha256"], r["shares"], r["seeds"], r["duration_s"], r["scale"])
            for r in rows} == {(hashlib.sha256(cfg.read_bytes()).hexdigest()[:16], "0.5,1", "1",
                                "4", "1")}
    # the summary: one line per model and share
    table = r.stdout.splitlines()
    assert table[0].startswith(f"traffic: 3 run(s) of case, 1 seed(s), in {out}")
    assert [ln.split()[:2] for ln in table[2:5]] == [["sumo", "-"], ["game", "0.5"],
                                                     ["game", "1"]]


def test_an_interrupted_run_leaves_the_previous_file_as_it_was(tmp_path):
    out = tmp_path / "o.csv"
    out.write_text("the previous rows\n")
    partial = tmp_path / "o.csv.partial"
    # real time: 20 simulated seconds take 20 s, so the interrupt comes in the middle
    # a suite started in the background (`cmd &` in a script) inherits SIGINT ignored, and
    # Python then never turns it into KeyboardInterrupt: give the run the default, as a terminal
    p = subprocess.Popen([sys.executable, "-m", "hil_bridge.run", "--realtime", "--end", "20",
                          "--overwrite", "--output", str(out)], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not partial.exists():
        time.sleep(0.05)
    # the file is opened before SUMO starts, and SUMO's own handler takes a SIGINT that comes
    # while it loads (the run then ends as if complete): interrupt once it surely steps
    time.sleep(5.0)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert "Traceback" not in err and f"interrupted: the rows so far are in {partial}" in err
    assert out.read_text() == "the previous rows\n"
    assert _csv(partial)[0] == list(RUN_FILE_COLUMNS)  # whole rows so far, never in out's place


def test_a_run_shows_how_far_it_is_on_a_terminal(monkeypatch, capsys):
    from gt_plugin.run import main

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    tty = Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    assert main([str(SHIPPED_CFG), "--end", "4"]) == 0
    shown = tty.getvalue()
    assert "4/4 s simulated" in shown and "\r" in shown and shown.endswith("\n")
    assert "4.0 s simulated" in capsys.readouterr().out


def test_the_console_command_runs_each_task(capsys):
    from gt_plugin.commands import main as gt_sumo

    r = _cli("gt_plugin")
    assert r.returncode == 2 and "usage: gt-sumo TASK" in r.stdout
    for task in ("run", "batch", "traffic", "hil", "qlabs", "report", "networks"):
        with pytest.raises(SystemExit) as done:
            gt_sumo([task, "--help"])
        assert done.value.code == 0 and capsys.readouterr().out.startswith("usage: python -m ")
    assert gt_sumo(["bogus"]) == 2 and "no task 'bogus'" in capsys.readouterr().err
    args = ["paper_simulation", "--stage", "ideal", "--only", "1A", "--workers", "1",
            "--no-timing"]
    assert gt_sumo(["batch", *args]) == 0
    via_task = capsys.readouterr().out
    from gt_plugin.batch import main as batch

    assert batch(args) == 0
    assert capsys.readouterr().out == via_task and via_task.startswith("scenario,stage,")


def test_the_kernel_notice_is_read_from_numbas_cache(tmp_path):
    """Cold in an empty cache folder (nothing compiled), warm in the one this test run uses."""
    code = "from gt_plugin.cli import kernels_cold; print(kernels_cold())"
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    cold = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                          env=env, timeout=120)
    assert cold.stdout.strip() == "True", cold.stderr
    warm = subprocess.run([sys.executable, "-c", "from gt_plugin.game import GameParams, warm_up;"
                           " from gt_plugin.geometry.kernels import warm_up_geometry;"
                           " warm_up(GameParams()); warm_up_geometry(); " + code],
                          capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert warm.stdout.strip() == "False", warm.stderr


def test_a_run_without_game_vehicles_says_how_to_have_some(tmp_path):
    plain = '<vehicle id="p" depart="0"><route edges="W2C C2E"/></vehicle>'
    cfg = write_case(tmp_path, SHIPPED_NET, [plain], end=3.0)
    r = _cli("gt_plugin.run", str(cfg))
    assert r.returncode == 0, r.stderr
    assert "0 game-controlled vehicle(s)" in r.stdout and "--share S" in r.stdout
    r = _cli("gt_plugin.run", str(cfg), "--share", "1")
    assert "1 game-controlled vehicle(s)" in r.stdout and "--share S" not in r.stdout
