"""The batch's sumo stage in real libsumo: Table I as on the ideal stage; failing trials."""

from __future__ import annotations

import csv
from pathlib import Path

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
