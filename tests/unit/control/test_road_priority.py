"""The road's right of way between two ``safe`` game cars where no light controls either link:
the minor car waits at its stop line for a major one that comes (:class:`GiveWay`), and the major
car's game leaves out a minor one that stands there (:class:`WorldYields`), while its filter still
guards it. World units, scale 1: 5 m x 1.8 m cars crossing at right angles (each clears the
other's path 3.4 m past its point)."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.kinematics import stop_accel_mps2
from gt_plugin.control.policy import PARTNER, Candidate, Draft
from gt_plugin.control.safe import (COMFORT_DECEL_MPS2, STANDING, WAITS_AT_LINE, GiveWay,
                                    SafetyFilter, WorldYields, road_priority,
                                    waits_at_its_line)
from gt_plugin.game import GameParams

L, W = 5.0, 1.8
A_MAX = 2.0  # the ego's acceleration [m/s^2]


def _view(speed: float, *encounters: Encounter, decel: float = 8.0) -> EgoView:
    return EgoView("a", speed, L, W, 1.0, A_MAX, decel, tuple(encounters), time_s=0.0)


def _game(d_me: float, d_other: float, v_other: float, ego_major: bool | None,
          other_major: bool | None, entry: float | None = None, oid: str = "b",
          **kw) -> Encounter:
    """A ``safe`` game car; ``entry``: the ego's centre to its stop line [m]."""
    base = dict(ego_major=ego_major, other_major=other_major, other_is_game=True,
                other_policy="safe", other_role="", ego_entry_m=entry)
    base.update(kw)
    return Encounter(oid, d_me, d_other, v_other, math.pi / 2, L, W, **base)


def _give_way(view: EgoView, accel: float = 1.0) -> Draft:
    d = Draft()
    d.accel_mps2 = accel
    GiveWay().apply(view, d)
    return d


def test_the_road_decides_only_between_game_cars_of_the_policy_without_lights():
    assert road_priority(_game(20, 20, 8, True, False), "safe") is True
    assert road_priority(_game(20, 20, 8, False, True), "safe") is False
    for ego, other in ((True, True), (False, False), (None, True), (False, None)):
        assert road_priority(_game(20, 20, 8, ego, other), "safe") is None
    assert road_priority(_game(20, 20, 8, False, True, ego_signal="g"), "safe") is None
    assert road_priority(_game(20, 20, 8, False, True, other_signal="G"), "safe") is None
    assert road_priority(_game(20, 20, 8, False, True, other_policy="paper"), "safe") is None
    world = _game(20, 20, 8, False, True, other_is_game=False, other_keeps_rules=True)
    assert road_priority(world, "safe") is None


def test_the_minor_car_stops_at_its_line_for_a_major_car_that_comes():
    # the ego's centre 12.5 m from its line (its front 10 m), 20 m from the point
    v = 8.0
    e = _game(20.0, 15.0, 10.0, False, True, entry=12.5)
    d = _give_way(_view(v, e))
    front_to_line = 12.5 - L / 2
    assert d.note == "give way"
    assert math.isclose(d.accel_mps2, stop_accel_mps2(v, front_to_line - 0.5))
    assert v * v / (2 * -d.accel_mps2) <= front_to_line - 0.5 + 1e-9  # stops at the line
    # without the road's right of way the pair is the game's: no give-way
    assert _give_way(_view(v, _game(20.0, 15.0, 10.0, None, None, entry=12.5))).note == ""
    # the major car itself gives way to nobody
    assert _give_way(_view(v, _game(20.0, 15.0, 10.0, True, False, entry=12.5))).note == ""


def test_no_wait_inside_for_a_standing_car_for_a_gap_or_where_it_cannot_stop_comfortably():
    v = 8.0
    assert _give_way(_view(v, _game(20.0, 15.0, 10.0, False, True, entry=12.5,
                                    ego_inside=True))).note == ""
    assert _give_way(_view(v, _game(20.0, 15.0, 0.0, False, True, entry=12.5))).note == ""
    # the other 300 m away at 10 m/s: 30 s, a gap it accepts
    assert _give_way(_view(v, _game(20.0, 300.0, 10.0, False, True, entry=12.5))).note == ""
    # 15 m/s with 6 m to the line: 15^2 / (2 * 5.5) > 4.5 m/s^2, it drives on (the game, the
    # filter settle the pair)
    fast = _game(12.0, 15.0, 10.0, False, True, entry=8.5)
    assert stop_accel_mps2(15.0, 8.5 - L / 2 - 0.5) < -COMFORT_DECEL_MPS2
    assert _give_way(_view(15.0, fast)).note == ""


def test_past_its_line_it_stops_before_the_conflict_where_it_has_no_line_ahead():
    v = 3.0
    e = _game(12.0, 15.0, 10.0, False, True, entry=None)
    d = _give_way(_view(v, e))
    room = 12.0 - (L + W) / 2 - L / 2  # GiveWay's room before the conflict
    assert d.note == "give way"
    assert math.isclose(d.accel_mps2, stop_accel_mps2(v, room - 0.5))


@settings(max_examples=300, deadline=None)
@given(v=st.floats(0.0, 20.0), d_me=st.floats(-5.0, 60.0), d_o=st.floats(-5.0, 80.0),
       v_o=st.floats(0.0, 20.0), entry=st.one_of(st.none(), st.floats(-5.0, 40.0)),
       inside=st.booleans(), accel=st.floats(-8.0, 2.0))
def test_the_give_way_only_ever_lowers_the_command_within_the_cars_braking(
        v: float, d_me: float, d_o: float, v_o: float, entry: float | None, inside: bool,
        accel: float) -> None:
    e = _game(d_me, d_o, v_o, False, True, entry=entry, ego_inside=inside)
    view = _view(v, e)
    d = _give_way(view, accel)
    assert d.accel_mps2 <= accel
    assert d.accel_mps2 >= min(accel, -COMFORT_DECEL_MPS2) - 1e-9


def test_the_major_cars_game_leaves_out_a_minor_car_standing_at_its_line():
    standing = _game(15.0, 9.0, 0.0, True, False)
    moving_ego = _view(10.0, standing)
    assert waits_at_its_line(moving_ego, standing, "safe")
    # moving, it counts while it can still stop comfortably before the ego's way: at 3 m/s it
    # needs 1 m at 4.5 m/s^2; its room is its distance less 3.4 m (the footprints) less its
    # half length, less half a metre
    room = 9.0 - (L + W) / 2 - L / 2 - 0.5
    assert 3.0 ** 2 / (2 * COMFORT_DECEL_MPS2) + 0.5 < room
    assert waits_at_its_line(moving_ego, _game(15.0, 9.0, 3.0, True, False), "safe")
    for view, e in ((moving_ego, _game(15.0, 9.0, 6.0, True, False)),  # 4 m to stop: too late
                    (moving_ego, _game(15.0, 9.0, 0.0, True, False, other_inside=True)),
                    (moving_ego, _game(15.0, 9.0, 0.0, True, False, merges=True)),
                    (moving_ego, _game(15.0, 9.0, 0.0, True, False, other_signal="g")),
                    (moving_ego, _game(15.0, 9.0, 0.0, None, None)),  # no right of way known
                    (moving_ego, _game(15.0, 9.0, 0.0, True, False, ego_seen=False)),
                    (_view(0.0, standing), standing)):  # the ego stands too
        assert not waits_at_its_line(view, e, "safe")
    d = Draft()
    d.candidates.append(Candidate(standing, None))
    d.candidates.append(Candidate(_game(15.0, 9.0, 6.0, True, False, oid="c"), None))
    WorldYields("safe").apply(moving_ego, d)
    assert [c.status for c in d.candidates] == [WAITS_AT_LINE, PARTNER]


def test_within_half_a_metre_of_its_line_it_stops_at_the_line_not_braking_fully():
    # its front 0.3 m from the line at 0.6 m/s: 0.6 m/s^2 stops it there
    v, front = 0.6, 0.3
    e = _game(10.0, 15.0, 10.0, False, True, entry=front + L / 2)
    d = _give_way(_view(v, e, decel=8.0))
    assert d.note == "give way"
    assert math.isclose(d.accel_mps2, stop_accel_mps2(v, front))
    assert d.accel_mps2 >= -COMFORT_DECEL_MPS2


def _filtered(e: Encounter, v: float, accel: float, status: str) -> tuple[float, str]:
    d = Draft()
    d.accel_mps2 = accel
    d.candidates.append(Candidate(e, None, status))
    SafetyFilter(GameParams(dt_s=0.1), "", "safe").apply(_view(v, e), d)
    return d.accel_mps2, d.note


def test_the_major_cars_filter_guards_a_minor_car_at_its_line():
    # the major car 20 m from the point at 6 m/s, the minor one standing 5 m from it: the filter
    # brakes the major car (the other may start), whether or not its game left the other out
    e = _game(20.0, 5.0, 0.0, True, False)
    assert waits_at_its_line(_view(6.0, e), e, "safe")
    accel, note = _filtered(e, 6.0, 2.0, WAITS_AT_LINE)
    assert note == "filter" and accel < 2.0
    assert (accel, note) == _filtered(e, 6.0, 2.0, PARTNER)
    # a deadlock member standing by the shared rule is another matter: guarded as static
    assert _filtered(e, 6.0, 2.0, STANDING) != (accel, note)


@settings(max_examples=300, deadline=None)
@given(v=st.floats(0.0, 15.0), d_me=st.floats(0.0, 40.0), d_o=st.floats(3.5, 20.0),
       accel=st.floats(-4.0, 2.6))
def test_the_filter_treats_one_waiting_at_its_line_as_a_partner(
        v: float, d_me: float, d_o: float, accel: float) -> None:
    e = _game(d_me, d_o, 0.0, True, False)
    assert _filtered(e, v, accel, PARTNER) == _filtered(e, v, accel, WAITS_AT_LINE)
