"""TraCI (the path --gui takes) against libsumo, and command-line fixes found as a new user."""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import pytest

from gt_plugin.measure.trace import TRACE_COLUMNS
from gt_plugin.outputs import RUN_FILE_COLUMNS
from tests.integration.helpers import ROOT, SHIPPED_NET, game_vehicle, write_case

TIMING = {"decision_us", "decision_mean_us", "decision_p95_us", "decision_max_us"}


def _cli(module: str, *args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", module, *args], capture_output=True, text=True,
                          cwd=ROOT, timeout=300, env=env)


def _rows(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        rows = [{k: v for k, v in row.items() if k not in TIMING} for row in r]
        return list(r.fieldnames or ()), rows


@pytest.mark.parametrize("module", ["gt_plugin.run", "hil_bridge.run"])
def test_traci_gives_the_same_rows_as_libsumo(tmp_path, module):
    got = {}
    for how in ("libsumo", "traci"):
        out, trace = tmp_path / f"{how}.csv", tmp_path / f"{how}_trace.csv"
        r = _cli(module, "--end", "12", "--seed", "3", "--output", str(out), "--trace",
                 str(trace), *(["--traci"] if how == "traci" else []))
        assert r.returncode == 0, r.stderr
        got[how] = (_rows(out), _rows(trace))
    (head, out_rows), (trace_head, trace_rows) = got["libsumo"]
    assert head == list(RUN_FILE_COLUMNS) and trace_head == list(TRACE_COLUMNS)
    assert len(out_rows) == 2 and len(trace_rows) > 100
    assert got["traci"] == got["libsumo"]


@pytest.mark.parametrize("module", ["gt_plugin.run", "hil_bridge.run"])
def test_gui_without_a_display_is_one_line(module):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    r = _cli(module, "--gui", "--end", "5", env=env)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().splitlines() == [
        "error: --gui: no display to open sumo-gui on (DISPLAY is not set); leave out --gui "
        "for the headless run"]


def _late_config(tmp_path: Path) -> Path:
    """The shipped net, one game car departing at 100 s, a configuration beginning there."""
    car = game_vehicle("late", "W2C C2E", 90.0, "nash").replace('depart="0"', 'depart="100"')
    cfg = write_case(tmp_path, SHIPPED_NET, [car], end=160.0)
    cfg.write_text(cfg.read_text().replace('<begin value="0"/>', '<begin value="100"/>'))
    return cfg


def test_an_end_before_the_begin_gives_sumos_reason(tmp_path):
    cfg = _late_config(tmp_path)
    r = _cli("gt_plugin.run", str(cfg), "--end", "30")
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == [
        f"error: {cfg}: SUMO refused to start: Error: The end time should be after the begin "
        "time."]


def test_the_summary_gives_the_simulated_span_and_help_says_end_is_a_time(tmp_path):
    cfg = _late_config(tmp_path)
    r = _cli("gt_plugin.run", str(cfg), "--end", "105")
    assert r.returncode == 0, r.stderr
    assert "5.0 s simulated (t = 100.0 to 105.0 s)" in r.stdout
    h = _cli("gt_plugin.run", "--help").stdout
    assert "a time on SUMO's clock, not a duration" in " ".join(h.split())


def test_the_users_error_log_is_honoured(tmp_path):
    log = tmp_path / "errors.txt"
    r = _cli("gt_plugin.run", "--end", "3", "--", "--error-log", str(log))
    assert r.returncode == 0, r.stderr
    assert log.exists()
    bad = _cli("gt_plugin.run", "--end", "3", "--", "--error-log", str(log), "--bogus-option", "1")
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
    assert "No option with the name 'bogus-option' exists" in bad.stderr


@pytest.mark.parametrize("module", ["gt_plugin.batch", "analysis.report", "hil_bridge.run",
                                    "gt_plugin.run", "gt_plugin.traffic", "gt_plugin.networks",
                                    "gt_plugin.run_qlabs"])
def test_every_argument_has_help_and_no_raw_markup(module):
    h = _cli(module, "--help").stdout
    assert "``" not in h
    assert h.startswith(f"usage: python -m {module} ")  # its own name, not a script's
    description = h.split("\n\n")[1]
    assert description.rstrip().endswith("."), description  # whole, not cut mid-sentence
    opts = [ln for ln in h.splitlines() if ln.startswith("  -")]
    assert opts
    for ln in opts:  # an option line with nothing after its name has its help on the next line
        name, _, rest = ln.strip().partition("  ")
        assert rest.strip() or h.split(ln, 1)[1].splitlines()[1].startswith(" " * 10), ln


@pytest.mark.parametrize("module, args", [
    ("gt_plugin.run", ["--output"]), ("gt_plugin.run", ["--trace"]),
    ("gt_plugin.batch", ["paper_hardware", "--stage", "ideal", "--output"]),
    ("gt_plugin.batch", ["paper_hardware", "--stage", "ideal", "--traces"]),
    ("hil_bridge.run", ["--output"]), ("hil_bridge.run", ["--trace"]),
    ("hil_bridge.run", ["--faults"]), ("gt_plugin.run_qlabs", ["--case", "3A", "--trace"]),
])
def test_an_output_into_a_missing_folder_is_one_line(tmp_path, module, args):
    target = tmp_path / "no" / "such" / "out.csv"
    r = _cli(module, *args, str(target))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "does not exist" in lines[0], r.stderr
    assert not target.parent.exists()


def test_traci_gives_libsumos_rows_on_a_signalised_network_with_the_safe_policy(tmp_path):
    """The path --gui takes, on a real network with traffic lights (the signal states the views
    read come over the socket), full-scale parameters and the safe policy."""
    from gt_plugin.sumo.networks import default_dest, fetch_resco
    from tests.baseline.regenerate import config_begin_s

    cfg = fetch_resco(default_dest(), ("cologne1",))["cologne1"]
    end = config_begin_s(cfg) + 40.0
    got = {}
    for how in ("libsumo", "traci"):
        out, trace = tmp_path / f"{how}.csv", tmp_path / f"{how}_trace.csv"
        r = _cli("gt_plugin.run", str(cfg), "--share", "0.5", "--params", "full-scale",
                 "--scale", "1", "--policy", "safe", "--seed", "0", "--end", repr(end),
                 "--output", str(out), "--trace", str(trace),
                 *(["--traci"] if how == "traci" else []))
        assert r.returncode == 0, r.stderr
        got[how] = (_rows(out), _rows(trace))
    (_, out_rows), (_, trace_rows) = got["libsumo"]
    assert len(out_rows) >= 5 and len(trace_rows) > 1000
    assert got["traci"] == got["libsumo"]
