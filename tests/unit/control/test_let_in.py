"""``LetIn``: of two cars before a junction that block each other's lane change, the one behind
drops back, braking at most comfortably, until it could stop ``LET_IN_GAP_M`` behind the
other's rear (world units, full scale: 5 m x 1.8 m cars, 0.1 s steps)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import EgoView
from gt_plugin.control.kinematics import stopping_distance_m
from gt_plugin.control.policy import Draft
from gt_plugin.control.safe import LET_IN_GAP_M, LetIn
from gt_plugin.control.safety import COMFORT_DECEL_MPS2

DT = 0.1


def _view(speed: float, room: float) -> EgoView:
    return EgoView("ego", speed, 5.0, 1.8, 1.0, 2.6, 9.0, time_s=0.0, swap_room_m=room)


def _apply(view: EgoView, accel: float) -> Draft:
    d = Draft()
    d.accel_mps2 = accel
    LetIn(DT).apply(view, d)
    return d


def test_without_such_a_pair_the_command_is_kept():
    d = _apply(_view(12.0, math.inf), 2.6)
    assert d.accel_mps2 == 2.6 and d.note == ""


def test_side_by_side_at_speed_it_drops_back_braking_comfortably():
    """Overlapping (the room negative) at 13 m/s: no stop fits, so it brakes at the comfortable
    rate, not at its full 9 m/s^2."""
    d = _apply(_view(13.0, -3.0), 0.0)
    assert d.accel_mps2 == pytest.approx(-COMFORT_DECEL_MPS2) and d.note == "let in"


def test_far_enough_behind_it_keeps_its_command():
    """With room to stop comfortably LET_IN_GAP_M short of the other's rear after a step of its
    command (a metre to spare), nothing changes."""
    v, a = 8.0, 1.0
    v1 = v + a * DT
    room = LET_IN_GAP_M + v1 * DT + stopping_distance_m(v1, COMFORT_DECEL_MPS2, DT) + 0.01
    d = _apply(_view(v, room), a)
    assert d.accel_mps2 == a and d.note == ""
    d = _apply(_view(v, room - 0.5), a)
    assert d.accel_mps2 < a and d.note == "let in"


def test_at_rest_within_the_gap_it_stays_and_beyond_it_it_may_close_up():
    assert _apply(_view(0.0, LET_IN_GAP_M - 0.5), 2.6).accel_mps2 == pytest.approx(0.0)
    assert _apply(_view(0.0, LET_IN_GAP_M + 5.0), 2.6).accel_mps2 == 2.6


def test_the_safe_chain_has_it_after_keep_clear_and_before_the_filter_and_paper_not_at_all():
    from gt_plugin.control import NashController, make_policy
    from gt_plugin.paramsets import load_params

    p = load_params("full-scale").base
    names = [r.name for r in make_policy("safe", NashController(p)).rules]
    assert names.index("keep clear") < names.index("let in") < names.index("safety filter")
    assert "let in" not in [r.name for r in make_policy("paper", NashController(p)).rules]
