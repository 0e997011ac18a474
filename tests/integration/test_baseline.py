"""The stored regression baseline (``tests/baseline/data``, its provenance in PROVENANCE.md):
the code still gives the documented figures, and the documents still show the baseline's.

A change that moves a figure fails here until the baseline and the documents are regenerated
together: ``python -m tests.baseline.regenerate`` (its docstring), then ``python -m
analysis.report`` into docs/results (docs/results/README.md). By default the first trials of
every case and short traffic windows are compared; ``pytest --slow`` compares all of it.
"""

from __future__ import annotations

import pytest

from tests.baseline.compare import run_differences, table_differences, traffic_differences
from tests.baseline.regenerate import (DURATION_S, POLICIES, SHARES, SHORT, SHORT_DURATION_S,
                                       SHORT_SHARES, SURVEY, TABLES, TRIALS, network_configs)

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
                                   workers=2) == []
