"""The analysis report builds from a small batch: tables beside the paper's, figures, comparison."""

from __future__ import annotations

import io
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


def test_a_file_that_names_its_matrix_is_compared_with_that_matrixs_table(tmp_path):
    """--only 1A,2A of the hardware matrix holds no hardware-only case and no hil rows; its
    matrix column still says Table II."""
    hw = tmp_path / "hw.csv"
    assert batch(["paper_hardware", "--stage", "ideal", "--only", "1A,2A", "--workers", "1",
                  "--output", str(hw)]) == 0
    out = tmp_path / "report"
    assert report([str(hw), "--out", str(out)]) == 0
    md = (out / "tables.md").read_text()
    assert "### Table II, ideal stage" in md and "### Table I," not in md


def test_what_the_report_would_replace_is_refused_unless_asked(tmp_path, capsys):
    sim = tmp_path / "sim.csv"
    traces = tmp_path / "traces"
    assert batch(["paper_simulation", "--stage", "ideal", "--only", "1A", "--workers", "1",
                  "--output", str(sim), "--traces", str(traces)]) == 0
    out = tmp_path / "a" / "b" / "report"  # made, parents and all
    assert report([str(sim), "--out", str(out), "--traces", str(traces)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert sorted(before) == ["tableI_ideal_1A.png", "tables.md"]
    capsys.readouterr()
    assert report([str(sim), "--out", str(out), "--traces", str(traces)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "tables.md" in err and "--overwrite" in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert report([str(sim), "--out", str(out), "--traces", str(traces), "--overwrite"]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(before)  # no temporary left


def test_drawing_says_how_far_it_is(tmp_path):
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    sim, traces = tmp_path / "sim.csv", tmp_path / "traces"
    assert batch(["paper_simulation", "--stage", "ideal", "--only", "1A,4D", "--workers", "1",
                  "--output", str(sim), "--traces", str(traces)]) == 0
    tty = Tty()
    assert report([str(sim), "--out", str(tmp_path / "r"), "--traces", str(traces),
                   "--animate", "--figures", "1A"], progress_stream=tty) == 0
    text = tty.getvalue()
    assert "1/1 figures" in text and "1/1 animations" in text  # --figures: 1A's alone
    assert "last done: tableI_ideal_1A.gif" in text
