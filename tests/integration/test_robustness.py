"""The ``safe`` policy on the hil stage (simulated QCar 2s in real libsumo) and its batch flags."""

from __future__ import annotations

import csv
import subprocess
import sys

import pytest

from gt_plugin.batch import main as batch_main
from tests.integration.helpers import ROOT


def _batch(tmp_path, *args: str) -> list[dict[str, str]]:
    out = tmp_path / "r.csv"
    assert batch_main(["paper_hardware", "--workers", "2", "--no-timing", "--output", str(out),
                       *args]) == 0
    with open(out, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("stress", [(), ("--noise", "2", "--latency-ms", "100")],
                         ids=["default sensing", "stress"])
def test_the_leader_leader_case_neither_collides_nor_deadlocks(tmp_path, stress):
    rows = _batch(tmp_path, "--stage", "hil", "--only", "3A,1A", "--trials", "4",
                  "--policy", "safe", *stress)
    assert {r["policy"] for r in rows} == {"safe"} and len(rows) == 8
    assert all(r["outcome"] in ("ego_first", "obstacle_first") for r in rows), rows


def test_the_paper_policy_still_collides_in_3a_on_the_same_seeds(tmp_path):
    rows = _batch(tmp_path, "--stage", "hil", "--only", "3A", "--trials", "8")
    assert {r["policy"] for r in rows} == {"paper"}
    assert {r["outcome"] for r in rows} <= {"collision", "deadlock"}
    assert any(r["outcome"] == "collision" for r in rows)


@pytest.mark.parametrize("args, needle", [
    (["--stage", "ideal", "--noise", "2"], "--noise: the ideal stage has no sensing model"),
    (["--stage", "sumo", "--latency-ms", "50"], "--latency-ms: the sumo stage has no sensing"),
    (["--stage", "hil", "--noise", "-1"], "--noise -1.0: must be a finite number >= 0"),
    (["--stage", "ideal", "--params", "full-scale"], "derives values from each SUMO vehicle"),
    (["--stage", "ideal", "--policy", "bold"], "invalid choice: 'bold'"),
])
def test_a_flag_the_stage_cannot_use_is_one_line(args, needle):
    r = subprocess.run([sys.executable, "-m", "gt_plugin.batch", "paper_hardware", *args],
                       capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert r.returncode == 2 and needle in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
