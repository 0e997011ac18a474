"""Shared test settings."""

from hypothesis import HealthCheck, settings

# Deterministic property runs in CI; the "ci" profile is loaded by default.
settings.register_profile("ci", derandomize=True, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci")
