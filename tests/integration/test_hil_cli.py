"""``python -m hil_bridge.run``: the shipped world with QCar 2s, as fast as possible or real time."""

from __future__ import annotations

import subprocess
import sys
import time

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


def test_realtime_paces_by_the_wall_clock_and_reports_jitter():
    t0 = time.monotonic()
    r = _run(str(SHIPPED_CFG), "--realtime", "--end", "1.5")
    elapsed = time.monotonic() - t0
    assert r.returncode == 0, r.stderr
    assert elapsed >= 1.4  # 1.5 s of simulated time took at least that long
    assert "wake-up jitter" in r.stdout


def test_bad_input_is_one_line(tmp_path):
    r = _run(str(tmp_path / "nope.sumocfg"))
    assert r.returncode == 2 and "no such configuration" in r.stderr and "Traceback" not in r.stderr
    r = _run(str(SHIPPED_CFG), "--pal", "gt_leader")
    assert r.returncode == 2 and "--pal drives a real car" in r.stderr
    r = _run(str(SHIPPED_CFG), "--pal", "gt_leader", "--realtime", "--end", "1")
    assert r.returncode == 2 and "pal" in r.stderr and "Traceback" not in r.stderr
    r = _run(str(SHIPPED_CFG), "--noise", "-1")
    assert r.returncode == 2 and "--noise" in r.stderr
