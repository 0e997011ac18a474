"""The batch's sumo stage in real libsumo: Table I as on the ideal stage; failing trials."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from gt_plugin.batch import main

ROOT = Path(__file__).resolve().parents[2]


def _rows(p: Path) -> list[dict[str, str]]:
    with open(p, newline="") as f:
        return list(csv.DictReader(f))


def test_table1_on_sumo_matches_the_ideal_stage(tmp_path):
    sim = ROOT / "scenarios" / "paper_simulation.toml"
    outs = {}
    for stage in ("ideal", "sumo"):
        outs[stage] = tmp_path / f"{stage}.csv"
        assert main([str(sim), "--stage", stage, "--workers", "2", "--output",
                     str(outs[stage])]) == 0
    ideal = {r["scenario"]: r for r in _rows(outs["ideal"])}
    sumo = {r["scenario"]: r for r in _rows(outs["sumo"])}
    assert set(sumo) == set(ideal) and len(sumo) == 9
    for case, r in sumo.items():
        assert r["error"] == ""
        # same behaviour on both stages: the paper's, or the documented deviation of case 3
        assert r["outcome"] == ideal[case]["outcome"], case
        assert r["matches_paper"] == ("0" if case == "3" else "1"), case
        assert abs(float(r["min_distance_m"]) - float(ideal[case]["min_distance_m"])) < 0.03


def test_a_failing_trial_becomes_an_error_row_and_the_batch_goes_on(tmp_path):
    bad = tmp_path / "cases.toml"
    bad.write_text("""
[defaults]
duration_s = 5.0
[[case]]
id = "far"
expected_outcome = "deadlock"
ego = { controller = "nash", distance_m = 20.0 }
obstacle = { controller = "nash", distance_m = 1.0 }
[[case]]
id = "ok"
expected_outcome = "deadlock"
ego = { controller = "nash", distance_m = 1.0 }
obstacle = { controller = "nash", distance_m = 1.0 }
""")
    out = tmp_path / "r.csv"
    assert main([str(bad), "--stage", "sumo", "--trials", "2", "--workers", "1",
                 "--output", str(out)]) == 1
    rows = _rows(out)
    assert [r["scenario"] for r in rows] == ["far", "far", "ok", "ok"]
    assert all("off the first lane" in r["error"] for r in rows[:2])
    assert all(r["error"] == "" and r["outcome"] == "deadlock" for r in rows[2:])


def test_resume_keeps_failing_when_error_rows_remain(tmp_path):
    bad = tmp_path / "cases.toml"
    bad.write_text("""
[[case]]
id = "far"
duration_s = 2.0
expected_outcome = "deadlock"
ego = { controller = "nash", distance_m = 20.0 }
obstacle = { controller = "nash", distance_m = 1.0 }
""")
    out = tmp_path / "r.csv"
    args = [str(bad), "--stage", "sumo", "--workers", "1", "--output", str(out)]
    assert main(args) == 1
    assert main(args + ["--resume"]) == 1  # nothing left to run, but the file holds an error row


@pytest.mark.parametrize("stage, cases, trials", [("sumo", "1A,3", 3), ("hil", "3A,4E", 2)])
def test_resume_completes_a_cut_file_into_the_uninterrupted_one(tmp_path, stage, cases, trials):
    """Byte for byte on the simulator stages too (with --no-timing): a resumed batch is the
    batch that was never interrupted, wherever the file was cut."""
    hw = ROOT / "scenarios" / "paper_hardware.toml"
    sim = ROOT / "scenarios" / "paper_simulation.toml"
    matrix = sim if stage == "sumo" else hw
    full = tmp_path / "full.csv"
    args = [str(matrix), "--stage", stage, "--only", cases, "--trials", str(trials),
            "--workers", "2", "--no-timing", "--seed", "7"]
    assert main(args + ["--output", str(full)]) == 0
    data = full.read_bytes()
    for cut in (len(data) // 2 + 3, data.index(b"\n", len(data) // 3) + 1):
        part = tmp_path / f"part{cut}.csv"
        part.write_bytes(data[:cut])
        assert main(args + ["--output", str(part), "--resume"]) == 0
        assert part.read_bytes() == data
