"""Shared test settings: hypothesis's profile, and ``--slow`` for the long comparisons."""

import pytest
from hypothesis import HealthCheck, settings

# Deterministic property runs in CI; the "ci" profile is loaded by default.
settings.register_profile("ci", derandomize=True, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--slow", action="store_true",
                     help="also run the long comparisons with the stored baseline (every trial "
                          "of Tables I and II, the whole traffic survey: about an hour)")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: a long comparison, run with --slow")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--slow"):
        return
    skip = pytest.mark.skip(reason="long: run with --slow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)
