"""``python -m hil_bridge.run``: the shipped world with QCar 2s, as fast as possible or real time."""

from __future__ import annotations

import subprocess
import sys
import re

from tests.integration.helpers import ROOT, SHIPPED_CFG


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hil_bridge.run", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=300)


def test_shipped_world_runs_with_qcars_and_writes_faults(tmp_path):
    faults = tmp_path / "faults.csv"
    r = _run(str(SHIPPED_CFG), "--seed", "3", "--faults", str(faults))
    assert r.returncode == 0, r.stderr
    assert "gt_leader" in r.stdout and "gt_follower" in r.stdout and "wcet_ms" in r.stdout
    assert faults.read_text().splitlines()[0] == "time_s,vehicle,kind,acted,detail"


_PACING = re.compile(r"pacing: ([0-9.]+) s simulated in ([0-9.]+) s of wall time; (\d+) ticks, "
                     r"lateness min (-?\d+) us, median (-?\d+) us, p95 (-?\d+) us, max (-?\d+)")


def test_realtime_keeps_every_tick_to_its_schedule():
    """Against the schedule itself: no tick runs before its time (a free run is early: the
    shipped 1.5 s take well under that), most run within a couple of milliseconds of it, and the
    loop's wall time is its simulated time."""
    r = _run(str(SHIPPED_CFG), "--realtime", "--end", "1.5")
    assert r.returncode == 0, r.stderr
    m = _PACING.search(r.stdout)
    assert m, r.stdout
    sim, wall = float(m[1]), float(m[2])
    ticks, low, median = int(m[3]), int(m[4]), int(m[5])
    assert sim == 1.5 and ticks >= 2 * 100 * 1.4  # two cars at 100 Hz
    assert low >= 0  # never early
    assert median <= 2000  # on schedule, not late by whole sleeps
    assert sim <= wall <= 1.25 * sim + 0.2


def test_bad_input_is_one_line(tmp_path):
    r = _run(str(tmp_path / "nope.sumocfg"))
    assert r.returncode == 2 and "no such configuration" in r.stderr and "Traceback" not in r.stderr
    r = _run(str(SHIPPED_CFG), "--pal", "gt_leader")
    assert r.returncode == 2 and "--pal drives a real car" in r.stderr
    r = _run(str(SHIPPED_CFG), "--pal", "gt_leader", "--realtime", "--end", "1")
    assert r.returncode == 2 and "pal" in r.stderr and "Traceback" not in r.stderr
    r = _run(str(SHIPPED_CFG), "--noise", "-1")
    assert r.returncode == 2 and "--noise" in r.stderr
