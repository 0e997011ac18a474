"""The stored regression baseline (``tests/baseline/data``, its provenance in PROVENANCE.md):
the code still gives the documented figures, and the documents still show the baseline's.

A change that moves a figure fails here until the baseline and the documents are regenerated
together: ``python -m tests.baseline.regenerate`` (its docstring), then ``python -m
analysis.report`` into docs/results (docs/results/README.md). By default the first trials of
every case and short traffic windows are compared; ``pytest --slow`` compares all of it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.baseline.compare import run_differences, table_differences, traffic_differences
from tests.baseline.regenerate import (DURATION_S, POLICIES, SHARES, SHORT, SHORT_DURATION_S,
                                       SHORT_SHARES, SURVEY, SURVEY_SEEDS, TABLES, TRIALS,
                                       network_configs)

ROOT = Path(__file__).resolve().parents[2]
FEW = {"ideal": 2, "sumo": 3, "hil": 2}  # trials per case in the default run
CASES = [(m, st, pol) for m, stages in TABLES for st in stages for pol in POLICIES]


@pytest.fixture(scope="module")
def nets():
    return network_configs()


@pytest.mark.parametrize("matrix,stage,policy", CASES, ids=["-".join(c) for c in CASES])
def test_the_first_trials_of_every_table_are_the_baselines(matrix, stage, policy):
    assert table_differences(matrix, stage, policy, FEW[stage]) == []


@pytest.mark.slow
@pytest.mark.parametrize("matrix,stage,policy", CASES, ids=["-".join(c) for c in CASES])
def test_every_trial_of_every_table_is_the_baselines(matrix, stage, policy):
    assert table_differences(matrix, stage, policy, TRIALS, workers=2) == []


SHORT_RUNS = [(n, pol, s) for n in SHORT for pol in POLICIES for s in SHORT_SHARES]


@pytest.mark.parametrize("name,policy,share", SHORT_RUNS, ids=["-".join(r) for r in SHORT_RUNS])
def test_run_output_on_real_networks_is_the_baselines(nets, name, policy, share):
    assert run_differences("short", name, nets[name], policy, share, SHORT_DURATION_S) == []


@pytest.mark.parametrize("name", ["cologne3", "random"])
def test_traffic_rows_on_real_networks_are_the_baselines(nets, name):
    for policy in POLICIES:
        assert traffic_differences("short", name, nets[name], policy, SHORT_SHARES,
                                   SHORT_DURATION_S) == []


SURVEY_RUNS = [(n, pol, s) for n in SURVEY for pol in POLICIES for s in SHARES]


@pytest.mark.slow
@pytest.mark.parametrize("name,policy,share", SURVEY_RUNS,
                         ids=["-".join(r) for r in SURVEY_RUNS])
def test_run_output_on_the_survey_is_the_baselines(nets, name, policy, share):
    assert run_differences("survey", name, nets[name], policy, share, DURATION_S) == []


@pytest.mark.slow
@pytest.mark.parametrize("name", SURVEY)
def test_traffic_rows_of_the_survey_are_the_baselines(nets, name):
    for policy in POLICIES:
        assert traffic_differences("survey", name, nets[name], policy, SHARES, DURATION_S,
                                   workers=2, seeds=SURVEY_SEEDS) == []


# ---- the documents show the baseline's figures ----------------------------------------------

DOCS = ROOT / "docs" / "results"


def _sections(md: str) -> dict[str, list[list[str]]]:
    """Every '### ...' section's table rows, as cells."""
    out: dict[str, list[list[str]]] = {}
    head = None
    for line in md.splitlines():
        if line.startswith("#"):
            head = line.lstrip("#").strip() if line.startswith("### ") else None
            if head:
                out[head] = []
        elif head and line.startswith("|"):
            out[head].append([c.strip() for c in line.strip().strip("|").split("|")])
    return out


def _without_timing(rows: list[list[str]]) -> list[list[str]]:
    """The rows without their wall-clock columns (latency, WCET: not in the baseline)."""
    keep = [k for k, h in enumerate(rows[0]) if "latency" not in h and "WCET" not in h]
    return [[r[k] for k in keep] for r in rows]


def _report(csvs: list[Path], out: Path) -> dict[str, list[list[str]]]:
    from analysis.report import main as report

    assert report([*map(str, csvs), "--out", str(out)]) == 0
    return _sections((out / "tables.md").read_text(encoding="utf-8"))


@pytest.mark.parametrize("doc, policy", [("tables.md", "paper"),
                                         ("robustness/tables.md", "both")])
def test_the_documented_tables_are_the_baselines(tmp_path, doc, policy):
    """docs/results shows, but for the wall-clock columns, what the report makes of the stored
    baseline: a parameter change that moves a figure needs both regenerated."""
    from tests.baseline.regenerate import table_path

    policies = ("paper",) if policy == "paper" else POLICIES
    csvs = [table_path(m, st, p) for m, stages in TABLES for st in stages for p in policies]
    if policy == "both":
        csvs = [table_path("paper_hardware", "hil", p) for p in POLICIES]
    got = _report(csvs, tmp_path)
    shown = _sections((DOCS / doc).read_text(encoding="utf-8"))
    assert shown
    for head, rows in shown.items():
        assert head in got, f"{doc}: {head!r} is not in the baseline's report"
        assert _without_timing(rows) == _without_timing(got[head]), f"{doc}: {head}"


@pytest.mark.parametrize("name, matrix, stage", [("hil", "paper_hardware", "hil"),
                                                 ("ideal_t1", "paper_simulation", "ideal"),
                                                 ("ideal_t2", "paper_hardware", "ideal"),
                                                 ("sumo_t2", "paper_hardware", "sumo")])
def test_the_documented_price_of_safety_is_the_baselines(name, matrix, stage):
    """The clear times of docs/results/robustness/price_*.md, from the stored batches."""
    import subprocess
    import sys

    from tests.baseline.regenerate import table_path

    r = subprocess.run([sys.executable, "-m", "analysis.price_of_safety",
                        str(table_path(matrix, stage, "paper")),
                        str(table_path(matrix, stage, "safe"))],
                       capture_output=True, text=True, cwd=ROOT, check=True)
    assert r.stdout == (DOCS / "robustness" / f"price_{name}.md").read_text(encoding="utf-8")


def test_the_documented_traffic_survey_is_the_baselines():
    """docs/results/traffic/survey.md (the table and targets docs/traffic.md shows) is what
    analysis.traffic_summary makes of the stored survey rows."""
    import subprocess
    import sys

    from tests.baseline.regenerate import DATA

    files = sorted(str(p) for p in (DATA / "survey" / "traffic").glob("*.csv"))
    r = subprocess.run([sys.executable, "-m", "analysis.traffic_summary", *files, "--targets"],
                       capture_output=True, text=True, cwd=ROOT, check=True)
    shown = (ROOT / "docs" / "results" / "traffic" / "survey.md").read_text(encoding="utf-8")
    assert r.stdout == shown
    doc = (ROOT / "docs" / "traffic.md").read_text(encoding="utf-8")
    assert all(line in doc for line in shown.strip().splitlines())
