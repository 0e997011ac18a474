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


def test_each_policy_is_a_stage_of_its_own_and_animations_show_the_cars(tmp_path):
    traces = tmp_path / "traces"
    runs = []
    for policy in ("paper", "safe"):
        out = tmp_path / f"{policy}.csv"
        assert batch([str(ROOT / "scenarios" / "paper_hardware.toml"), "--stage", "ideal",
                      "--only", "1A,3A", "--workers", "1", "--policy", policy, "--output",
                      str(out), "--traces", str(traces)]) == 0
        runs.append(str(out))
    assert (traces / "paper_hardware" / "1A_ideal-safe_0000.csv").exists()
    assert (traces / "paper_hardware" / "1A_ideal_0000.csv").exists()
    out = tmp_path / "report"
    assert report([*runs, "--out", str(out), "--traces", str(traces), "--animate",
                   "--figures", "1A"]) == 0
    md = (out / "tables.md").read_text()
    assert "### Table II, ideal/safe stage" in md and "### Table II, ideal stage" in md
    gifs = sorted(p.name for p in out.glob("*.gif"))
    assert gifs == ["tableII_ideal-safe_1A.gif", "tableII_ideal_1A.gif"]  # --figures: 1A only
    from PIL import Image

    with Image.open(out / "tableII_ideal-safe_1A.gif") as im:
        assert im.n_frames >= 10
    for link in [ln.split("(")[1].rstrip(")") for ln in md.splitlines() if ln.startswith("![")]:
        assert (out / link).exists()  # every figure tables.md shows is there
