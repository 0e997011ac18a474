"""TraCI (the path --gui takes) against libsumo, and command-line fixes found as a new user."""

from __future__ import annotations

import csv
import os
import select
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Iterator

import pytest

from gt_plugin.measure.states import (DEADLOCK_BREAKING, DECISION_STATES, FREE, GOING, STALLED,
                                      YIELDING)
from gt_plugin.measure.trace import TRACE_COLUMNS
from gt_plugin.outputs import RUN_FILE_COLUMNS
from tests.integration.helpers import (GAME_TYPE, ROOT, SHIPPED_CFG, SHIPPED_NET, game_vehicle,
                                       write_case)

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


def _silent_display() -> str:
    """A display number no X server holds on this machine (no socket, no lock file)."""
    n = 99
    while Path(f"/tmp/.X11-unix/X{n}").exists() or Path(f"/tmp/.X{n}-lock").exists():
        n += 1
    return f":{n}"


@pytest.mark.parametrize("module", ["gt_plugin.run", "hil_bridge.run"])
def test_gui_on_a_display_nobody_answers_is_one_line(module):
    display = _silent_display()
    env = {**{k: v for k, v in os.environ.items() if k != "WAYLAND_DISPLAY"}, "DISPLAY": display}
    r = _cli(module, "--gui", "--end", "5", env=env)
    assert r.returncode == 2 and r.stdout == "" and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines() == [
        f"error: --gui: sumo-gui cannot open the display DISPLAY={display} (no X server answers "
        "there); start one or set DISPLAY to one, or leave out --gui for the headless run"]


def _fcd_states(path: Path) -> dict[str, list[tuple[float, str | None]]]:
    """Each vehicle's (time, gt.state) in a SUMO FCD file."""
    out: dict[str, list[tuple[float, str | None]]] = {}
    for ts in ET.parse(path).getroot().iter("timestep"):
        for v in ts.iter("vehicle"):
            out.setdefault(v.get("id", ""), []).append((float(ts.get("time", "nan")),
                                                        v.get("gt.state")))
    return out


def _four_arms(tmp_path: Path) -> Path:
    """Four Nash cars arriving together from the four arms of the shipped net."""
    arms = [("w", "W2C C2E", 93.6), ("s", "S2C C2N", 90.4), ("e", "E2C C2W", 93.6),
            ("n", "N2C C2S", 90.4)]
    return write_case(tmp_path, SHIPPED_NET, [game_vehicle(v, e, p, "nash") for v, e, p in arms],
                      (GAME_TYPE,), end=20.0)


@pytest.mark.parametrize("policy", ["paper", "safe"])
def test_sumos_own_fcd_output_carries_each_game_vehicles_state(tmp_path, policy):
    cfg = _four_arms(tmp_path)
    fcd, trace = tmp_path / "fcd.xml", tmp_path / "trace.csv"
    r = _cli("gt_plugin.run", str(cfg), "--policy", policy, "--trace", str(trace), "--",
             "--fcd-output", str(fcd), "--fcd-output.params", "gt.state")
    assert r.returncode == 0, r.stderr
    states = _fcd_states(fcd)
    assert set(states) == {"w", "s", "e", "n"}
    with open(trace, newline="") as f:
        decided = {(row["vehicle"], round(float(row["time_s"]), 1)) for row in csv.DictReader(f)}
    for vid, seq in states.items():
        # a row carries the state of the decision --trace lists at the row's time (SUMO's row
        # shows where that decision took it); before its first decision, none
        assert all((s is not None) == ((vid, round(t, 1)) in decided) for t, s in seq)
        assert {s for _, s in seq} - {None} <= set(DECISION_STATES)
    last = {vid: seq[-1][1] for vid, seq in states.items()}
    seen = {s for seq in states.values() for _, s in seq}
    if policy == "paper":  # the paper's symmetric deadlock, four times: stalled, for good
        assert seen - {None} == {GOING, YIELDING, STALLED}
        assert set(last.values()) == {STALLED}
    else:  # the shipped cross is a priority junction: the road settles the four, nobody stalls
        assert {GOING, YIELDING} <= seen and STALLED not in seen
        assert DEADLOCK_BREAKING not in seen
        # the minor arms wait at their lines for the major ones, which never yield to them
        assert all(YIELDING in {s for _, s in states[v]} for v in ("n", "s"))
        assert all(YIELDING not in {s for _, s in states[v]} for v in ("e", "w"))


@pytest.fixture(scope="module")
def xvfb() -> Iterator[str]:
    """A display of its own: Xvfb on a display number it picks itself (``-displayfd``)."""
    exe = shutil.which("Xvfb")
    if exe is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb): the --gui test needs an X "
                    "server")
    proc = subprocess.Popen([exe, "-displayfd", "1", "-screen", "0", "1280x1024x24",
                             "-nolisten", "tcp"], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL)
    assert proc.stdout is not None
    try:
        ready, _, _ = select.select([proc.stdout], [], [], 60)
        number = proc.stdout.readline().decode().strip() if ready else ""
        if not number.isdigit():
            pytest.fail(f"Xvfb did not start (it said {number!r})")
        yield f":{number}"
    finally:
        proc.terminate()
        proc.wait(30)


def _colour_counts(png: Path) -> dict[tuple[int, int, int], int]:
    from PIL import Image

    with Image.open(png) as im:
        rgb = im.convert("RGB")
        return {c: n for n, c in rgb.getcolors(rgb.width * rgb.height)}


class _Screenshot:
    """A step listener that asks sumo-gui for a screenshot at ``at_s`` and notes what each game
    vehicle is shown as then (the ``ShowStates`` listener before it has painted them)."""

    def __init__(self, world, shows, at_s: float, path: Path) -> None:
        self.world, self.shows, self.at_s, self.path = world, shows, at_s, path
        self.shown: dict[str, str | None] = {}

    def step(self, snap) -> bool:
        if snap.time_s < self.at_s - 1e-9:
            return True
        self.world.show_area(-25.0, -15.0, 25.0, 15.0)  # the junction, whole cars
        self.world.screenshot(self.path)  # written during the next step
        self.shown = {d.vehicle_id: self.shows.state(d.vehicle_id) for d in snap.decisions}
        return False

    def cleanup(self, time_s: float) -> None:
        pass


def test_gui_shows_the_game_and_gives_libsumos_rows(tmp_path, xvfb, monkeypatch):
    from gt_plugin.sumo.display import STATE_COLOURS, ShowStates
    from gt_plugin.sumo.loop import LoopOptions, run_loop
    from gt_plugin.sumo.world import SumoWorld, sumo_binary_env

    # the command line with --gui, on a display of its own, against the headless run
    env = {**os.environ, "DISPLAY": xvfb}
    got = {}
    for how in ("libsumo", "gui"):
        out, trace = tmp_path / f"{how}.csv", tmp_path / f"{how}_trace.csv"
        r = _cli("gt_plugin.run", "--end", "12", "--seed", "3", "--output", str(out),
                 "--trace", str(trace), *(["--gui"] if how == "gui" else []), env=env)
        assert r.returncode == 0, r.stderr
        got[how] = (_rows(out), _rows(trace))
    assert len(got["libsumo"][0][1]) == 2 and got["gui"] == got["libsumo"]

    # what it shows: a screenshot through TraCI at 3 s, in a window of a known size
    monkeypatch.setenv("DISPLAY", xvfb)
    sumo_binary_env()
    shot = tmp_path / "gui.png"
    world = SumoWorld(SHIPPED_CFG, ["--end", "4", "--window-size", "800,600"], gui=True)
    try:
        shows = ShowStates(world)
        camera = _Screenshot(world, shows, 3.0, shot)
        run_loop(world, LoopOptions(end_s=4.0), [shows, camera])
    finally:
        world.close()
    counts = _colour_counts(shot)
    total = sum(counts.values())
    background = max(counts, key=counts.__getitem__)
    assert total - counts[background] > 0.05 * total  # the network: lanes across the view
    assert set(camera.shown) == {"gt_leader", "gt_follower"}
    # at 3 s the leader of the demo's pair goes and its follower yields (the stored baseline
    # holds the demo's dynamics); each is painted in its state's colour
    assert camera.shown == {"gt_leader": GOING, "gt_follower": YIELDING}
    for state in camera.shown.values():
        assert counts.get(STATE_COLOURS[state][:3], 0) >= 30, (state, sorted(counts.items()))
    assert counts.get(STATE_COLOURS[FREE][:3], 0) == 0  # nobody is free then: no stray colour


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
