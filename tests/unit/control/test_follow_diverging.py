"""The ``safe`` policy's following of a vehicle that left the ego's approach lane on another link
(``FollowDivergingWithin``): car-following behind it while it moves, where the paper chain's rule
only brakes; the paper chain's braking while it stands.

Driven step by step as SUMO moves a vehicle (``v' = v + a dt``, then ``x += v' dt``), with the
rule's command the largest the vehicle may take (world units, 4 m x 2 m cars)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.control import EgoView, Encounter, NashController, make_policy
from gt_plugin.control.policy import PARTNER, Candidate, Draft, FollowDiverging
from gt_plugin.control.safe import FollowDivergingWithin, SafetyFilter, within_room
from gt_plugin.game import GameParams

P = GameParams(dt_s=0.1)
A_MAX, B_MAX = 2.6, 4.5  # a car's, world units (scale 1)


def _view(speed: float, gap_m: float, other_speed: float) -> EgoView:
    return EgoView("a", speed, 4.0, 2.0, 1.0, A_MAX, B_MAX, (), time_s=0.0,
                   diverging_gap_m=gap_m, diverging_speed_mps=other_speed)


def _drive(rule: object, v0: float, gap0: float, other_mps: float, moves_s: float,
           seconds: float) -> tuple[float, float, float]:
    """(the least gap ever left, the gap at the end, the way the ego made) behind a vehicle
    ``gap0`` ahead that drives off at ``other_mps`` for ``moves_s`` and then stands (at once:
    the worst case for the follower)."""
    v, gap, least, way = v0, gap0, gap0, 0.0
    for n in range(round(seconds / P.dt_s)):
        vo = other_mps if n * P.dt_s < moves_s else 0.0
        draft = Draft()
        draft.accel_mps2 = A_MAX
        rule.apply(_view(v, gap, vo), draft)  # type: ignore[attr-defined]
        a = min(max(draft.accel_mps2, -B_MAX), A_MAX)
        v = max(v + a * P.dt_s, 0.0)
        gap += (vo - v) * P.dt_s
        way += v * P.dt_s
        least = min(least, gap)
    return least, gap, way


def test_a_car_at_rest_follows_a_diverging_vehicle_that_drives_on():
    """cologne3 at 100%, seed 0: a game car stood 3.2 m before a junction for 100 s behind a
    diverging car 30 m ahead, which drove on in a queue; the 24 cars behind it stalled."""
    least, end, way = _drive(FollowDivergingWithin(P), 0.0, 5.0, 3.0, 20.0, 40.0)
    assert way > 50.0 and least > 0.0 and end < 3.0  # it followed, and stopped behind it
    # the paper chain's rule never starts it: the braking that stops it within any gap is 0
    _, _, paper_way = _drive(FollowDiverging(), 0.0, 5.0, 3.0, 20.0, 40.0)
    assert paper_way == 0.0


def test_it_does_not_close_in_on_a_diverging_vehicle_that_stands():
    for rule in (FollowDiverging(), FollowDivergingWithin(P)):
        _, _, way = _drive(rule, 0.0, 30.0, 0.0, 0.0, 30.0)
        assert way == 0.0  # at rest it stays, as the paper chain's
        least, end, _ = _drive(rule, 10.0, 40.0, 0.0, 0.0, 60.0)
        assert least == end == pytest.approx(1.0)  # moving, it brakes evenly to a metre short


@settings(max_examples=300, deadline=None)
@given(v0=st.floats(0.0, 15.0), extra=st.floats(0.0, 60.0), other=st.floats(0.1, 15.0),
       moves=st.floats(0.0, 30.0))
def test_behind_a_diverging_vehicle_it_never_reaches_its_rear(v0: float, extra: float,
                                                              other: float, moves: float):
    """From any speed with room to stop (at its full braking, 1 m to spare and two steps of
    travel), behind one that drives off at any speed and then stands at once, the car never
    reaches the other's rear."""
    gap0 = v0 * P.dt_s * 2 + v0 * v0 / (2 * B_MAX) + 1.0 + extra
    least, _, _ = _drive(FollowDivergingWithin(P), v0, gap0, other, moves, moves + 30.0)
    assert least > 0.0


def test_within_room_keeps_a_command_that_leaves_room_and_brakes_one_that_does_not():
    view = _view(10.0, math.inf, math.nan)
    assert within_room(view, 2.0, 60.0, 0.1, B_MAX) == 2.0
    # 14.5 m: 10 m/s needs 11.1 m to stop and 2 m over two steps: within 13.5 m, kept
    assert within_room(view, 0.0, 14.5, 0.1, B_MAX) == 0.0
    # 13 m: not within 12 m: the braking that stops it within 12 m
    assert within_room(view, 0.0, 13.0, 0.1, B_MAX) == pytest.approx(-100.0 / 24.0)
    assert within_room(view, -5.0, 13.0, 0.1, B_MAX) == -5.0  # it brakes harder already


def test_the_filter_keeps_the_room_behind_a_diverging_vehicle_whatever_it_chose():
    """cologne3, 30%, seed 2 (with an earlier version of the rule): the filter replaced the
    braking behind a diverging car standing 10 m ahead by the game's 0.65 m/s^2 (its choice
    against a partner), and the ego ran into it at 3 m/s. The filter keeps the room behind it as
    behind one merged ahead."""
    far = Encounter("o", 60.0, 80.0, 0.0, math.pi / 2, 4.0, 2.0, other_is_game=False,
                    other_keeps_rules=True)

    def filtered(gap: float) -> Draft:
        draft = Draft()
        draft.candidates.append(Candidate(far, None, PARTNER))
        draft.accel_mps2 = 0.65
        view = EgoView("a", 8.5, 4.0, 2.0, 1.0, A_MAX, B_MAX, (far,), time_s=0.0,
                       diverging_gap_m=gap, diverging_speed_mps=0.0)
        SafetyFilter(P, "", "safe").apply(view, draft)
        return draft

    near = filtered(10.0)
    assert near.note == "filter"
    assert near.accel_mps2 == pytest.approx(-8.5 * 8.5 / (2 * 9.0))  # stops within 9 m
    free = filtered(math.inf)
    assert free.accel_mps2 == 0.65 and free.note == ""


def test_the_safe_chain_follows_diverging_vehicles_as_cars_and_the_paper_chain_does_not():
    safe = make_policy("safe", NashController(P))
    paper = make_policy("paper", NashController(P))
    assert any(isinstance(r, FollowDivergingWithin) for r in safe.rules)
    assert not any(isinstance(r, FollowDiverging) for r in safe.rules)
    assert any(isinstance(r, FollowDiverging) for r in paper.rules)
