"""Hypothesis strategies for game states and parameters (the benchmark's state distribution)."""

from __future__ import annotations

import math

from hypothesis import strategies as st

from gt_plugin.game import GameParams, VehicleState

distances = st.floats(min_value=-0.5, max_value=2.5, allow_nan=False)
speeds = st.floats(min_value=0.0, max_value=0.8, allow_nan=False)
states = st.builds(VehicleState, distances, speeds)


@st.composite
def params(draw: st.DrawFn) -> GameParams:
    """Random but valid games: action-set size 2-9, weights and geometry over wide ranges."""
    n = draw(st.integers(min_value=2, max_value=9))
    lo = draw(st.floats(min_value=-2.0, max_value=-0.25))
    hi = draw(st.floats(min_value=0.25, max_value=2.0))
    acts = tuple(lo + (hi - lo) * k / (n - 1) for k in range(n))
    return GameParams(
        theta_effort=draw(st.floats(min_value=0.05, max_value=5.0)),
        theta_collision=draw(st.floats(min_value=0.5, max_value=50.0)),
        beta=draw(st.floats(min_value=2.0, max_value=40.0)),
        d_safe_m=draw(st.floats(min_value=0.1, max_value=0.8)),
        v_desired_mps=draw(st.floats(min_value=0.2, max_value=0.8)),
        actions_mps2=acts,
        crossing_angle_rad=draw(st.floats(min_value=math.pi / 6, max_value=5 * math.pi / 6)),
    )
