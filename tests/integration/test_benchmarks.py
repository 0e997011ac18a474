"""The benchmarks still run (they print figures, never checked against a time: only that they
complete and print a row per run; a benchmark that breaks silently measures nothing)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _bench(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True,
                          cwd=ROOT, timeout=600)


def test_the_grid_scaling_benchmark_prints_a_row_per_demand_and_its_figure(tmp_path):
    fig = tmp_path / "g.png"
    r = _bench("benchmarks.grid_scaling", "--factors", "1,2", "--duration", "10", "--size", "3",
               "--figure", str(fig))
    assert r.returncode == 0, r.stderr[-2000:]
    rows = [ln for ln in r.stdout.splitlines() if ln.split("|")[1:2] != []
            and ln.split("|")[1].strip()[:1].isdigit()]
    assert [ln.split("|")[1].strip() for ln in rows] == ["1x", "2x"]
    assert all(len(ln.split("|")[8].split("/")) == 7 for ln in rows)  # the phases
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_traffic_scale_benchmark_prints_a_row_with_its_phases():
    r = _bench("benchmarks.traffic_scale", "--networks", "cologne1", "--shares", "1",
               "--duration", "5")
    assert r.returncode == 0, r.stderr[-2000:]
    rows = [ln for ln in r.stdout.splitlines() if ln.startswith("| cologne1 |")]
    assert len(rows) == 1
    split = rows[0].split("|")[6].split("/")
    assert len(split) == 7  # read, index, views, decisions, commands, listeners, SUMO's step


def test_the_revision_benchmark_runs_both_sides_and_names_a_bad_revision():
    r = _bench("benchmarks.revision_ab", "HEAD", "--networks", "cologne1", "--shares", "1",
               "--duration", "20", "--reps", "1")
    assert r.returncode == 0, r.stderr[-2000:]
    rows = [ln for ln in r.stdout.splitlines() if ln.startswith("| cologne1 |")]
    assert len(rows) == 1
    cells = rows[0].split("|")
    assert float(cells[3]) > 0 and float(cells[4]) > 0  # both sides stepped
    assert len(cells[6].split("/")) == len(cells[7].split("/")) == 7  # both sides' phases
    bad = _bench("benchmarks.revision_ab", "no-such-revision", "--duration", "5")
    assert bad.returncode != 0 and "no-such-revision" in bad.stderr
    assert "Traceback" not in bad.stderr


def test_the_chain_benchmark_prints_both_chains_and_their_ratio():
    r = _bench("benchmarks.chain_latency", "--views", "300", "--rounds", "2")
    assert r.returncode == 0, r.stderr[-2000:]
    rows = {tuple(c.strip() for c in ln.split("|")[1:3]): ln for ln in r.stdout.splitlines()
            if ln.startswith("| ") and not ln.startswith("| views")}
    assert set(rows) == {(k, c) for k in ("cruising", "accelerating")
                         for c in ("shipped", "computed")}
    assert all(float(ln.split("|")[3]) > 0 for ln in rows.values())
    for kind in ("cruising", "accelerating"):
        assert f"{kind}: shipped / computed, medians:" in r.stdout


def test_the_command_floor_replays_the_plugins_traffic():
    """The replay of the plugin's writes drives the same traffic (vehicles present and arrived
    at every step): else its time would be no floor of the plugin's run."""
    r = _bench("benchmarks.command_floor", "--networks", "cologne1", "--shares", "1",
               "--duration", "30")
    assert r.returncode == 0, r.stderr[-2000:]
    rows = [ln for ln in r.stdout.splitlines() if ln.startswith("| cologne1 |")]
    assert len(rows) == 1
    cells = [c.strip() for c in rows[0].split("|")]
    plugin_steps, replay_steps = cells[9].split(" / ")
    assert plugin_steps == replay_steps and int(plugin_steps) > 0
    assert cells[10] == "yes" and float(cells[11]) > 0  # the same traffic, writes sent
