"""The analysis report builds from a small batch: tables beside the paper's, figures, comparison."""

from __future__ import annotations

from pathlib import Path

from analysis.report import main as report
from gt_plugin.batch import main as batch

ROOT = Path(__file__).resolve().parents[2]


def test_report_from_small_batches(tmp_path):
    traces = tmp_path / "traces"
    sim, hw = tmp_path / "sim.csv", tmp_path / "hw.csv"
    assert batch([str(ROOT / "scenarios" / "paper_simulation.toml"), "--stage", "ideal",
                  "--workers", "1", "--output", str(sim), "--traces", str(traces)]) == 0
    assert batch([str(ROOT / "scenarios" / "paper_hardware.toml"), "--stage", "ideal",
                  "--only", "1A,3A,4E", "--workers", "1", "--output", str(hw),
                  "--traces", str(traces)]) == 0
    out = tmp_path / "report"
    assert report([str(sim), str(hw), "--out", str(out), "--traces", str(traces)]) == 0
    md = (out / "tables.md").read_text()
    assert "### Table I, ideal stage" in md and "### Table II, ideal stage" in md
    # our figure beside the paper's: 1A's minimum distance (paper 2.804) and its behaviour
    line_1a = next(ln for ln in md.splitlines() if ln.startswith("| 1A | Symmetric arrival | 0."))
    assert "(2.804)" in line_1a and "deadlock 100%" in line_1a
    line_3a = next(ln for ln in md.splitlines() if ln.startswith("| 3A |") and "Leader" in ln)
    assert "(0.6996)" in line_3a and "| 0% |" in line_3a  # deadlock on ideal, collision on the car
    assert "## Stage comparison (hardware cases)" in md
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert "tableI_ideal_1A.png" in pngs and "tableII_ideal_3A.png" in pngs and len(pngs) == 12
    assert (out / "tableI_ideal_4C.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_file_that_is_not_results_is_a_clear_error(tmp_path, capsys):
    f = tmp_path / "trace.csv"
    f.write_text("time_s,vehicle\n0,ego\n")
    assert report([str(f), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "trace.csv: not a results file" in err and "min_distance_m" in err
