"""``safe``'s :class:`~gt_plugin.control.safe.WaitOutside`: a car that SUMO's junction model would
hold at its link's internal junction, where another way's zone lies, waits at its stop line
instead (world units: 4 m x 2 m cars, crossings at a right angle unless told)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.policy import Draft
from gt_plugin.control.safe import WaitOutside, held_in_the_way_m

L, W = 4.0, 2.0
ENTRY = 12.0  # the ego's centre to its stop line: its front 10 m short of it
WAIT = 20.0  # ... to its internal junction, 8 m past the stop line: held, its centre is 18 m on
HELD = WAIT - L / 2  # where its centre stands when SUMO holds it
REACH = L / 2 + W / 2  # a right-angle zone: its half length plus the other's half width
SLACK = 0.1  # SUMO stops a car 0.1 m short of a lane's end


def _enc(oid: str, d_me: float, **kw) -> Encounter:
    base = dict(ego_major=False, other_major=False, other_is_game=False, other_keeps_rules=True,
                ego_entry_m=ENTRY, ego_wait_m=WAIT)
    base.update(kw)
    return Encounter(oid, d_me, 30.0, 8.0, math.pi / 2, L, W, **base)


def _holder(d_me: float = WAIT + 6.0, **kw) -> Encounter:
    """One of SUMO's drivers with right of way, moving (8 m/s), whose conflict lies beyond the
    ego's internal junction."""
    return _enc("h", d_me, **{"other_major": True, **kw})


def _view(speed: float, *encounters: Encounter) -> EgoView:
    return EgoView("a", speed, L, W, 1.0, 2.6, 7.5, tuple(encounters), time_s=0.0)


def test_a_holder_alone_lets_the_car_in_when_the_place_it_is_held_is_clear_of_its_way():
    # held, its centre 6 m short of the holder's conflict: more than the zone's 3 m
    assert held_in_the_way_m(_view(5.0, _holder())) is None


@pytest.mark.parametrize("d_me, in_way", [
    (HELD + REACH + SLACK - 0.01, True), (HELD + REACH + SLACK + 0.01, False),
    (HELD - REACH - SLACK + 0.01, True), (HELD - REACH - SLACK - 0.01, False)])
def test_it_stops_at_its_line_exactly_when_the_held_place_is_in_another_ways_zone(d_me, in_way):
    got = held_in_the_way_m(_view(5.0, _holder(), _enc("w", d_me)))
    assert got == (pytest.approx(ENTRY - L / 2) if in_way else None)


def test_the_lanes_own_band_stands_in_for_the_footprint_where_longer():
    # a way whose lanes run close from 6 m before its point: held 7 m short of the point is in
    # it (6 + L / 2 = 8), though the footprints' right-angle zone is 3 m; here the foe that holds
    # the car is the one whose way it stands in (the cologne3 cluster of docs/traffic.md)
    one = _holder(HELD + 7.0, ego_band_m=(6.0, 3.0))
    assert held_in_the_way_m(_view(5.0, one)) == pytest.approx(ENTRY - L / 2)
    assert held_in_the_way_m(_view(5.0, one._replace(ego_band_m=(4.8, 3.0)))) is None
    assert held_in_the_way_m(_view(5.0, one._replace(ego_band_m=None))) is None


@pytest.mark.parametrize("kw", [
    dict(other_major=False),  # no right of way over the ego: SUMO does not hold it for this one
    dict(ego_major=True), dict(ego_major=None), dict(other_major=None),
    dict(other_signal="r"),  # a red light keeps it out
    dict(d_me=WAIT - 0.5),  # its conflict lies before the internal junction: no hold there
    dict(ego_wait_m=math.nan),  # no internal junction on the ego's link
    dict(known=False),
    dict(other_speed_mps=0.09),  # standing before the junction: it requests nothing
])
def test_no_hold_without_a_foe_that_holds_the_car_at_that_place(kw):
    d_me = kw.pop("d_me", WAIT + 6.0)
    speed = kw.pop("other_speed_mps", None)
    holder = _holder(d_me, **{k: v for k, v in kw.items() if k != "ego_wait_m"})
    if speed is not None:
        holder = holder._replace(other_speed_mps=speed)
    way = _enc("w", HELD, **({"ego_wait_m": kw["ego_wait_m"]} if "ego_wait_m" in kw else {}))
    if "ego_wait_m" in kw:
        holder = holder._replace(ego_wait_m=kw["ego_wait_m"])
    assert held_in_the_way_m(_view(5.0, holder, way)) is None


def test_a_game_car_or_a_driver_that_ignores_its_foes_holds_it_too():
    # SUMO's model would not hold the ego for these, but its own give-way, game or filter may
    # stop it at the same place
    for kw in (dict(other_is_game=True, other_keeps_rules=False), dict(other_keeps_rules=False)):
        got = held_in_the_way_m(_view(5.0, _holder(**kw), _enc("w", HELD)))
        assert got == pytest.approx(ENTRY - L / 2), kw


def test_a_foe_already_inside_holds_it_whatever_its_links_rank_and_speed():
    inside = _enc("h", WAIT + 6.0, other_inside=True)._replace(other_speed_mps=0.0)
    assert held_in_the_way_m(_view(5.0, inside, _enc("w", HELD))) == pytest.approx(ENTRY - L / 2)
    assert held_in_the_way_m(_view(5.0, _holder()._replace(other_speed_mps=0.1),
                                   _enc("w", HELD))) == pytest.approx(ENTRY - L / 2)


def test_a_holder_past_its_point_holds_nothing():
    # its centre past the point by half its length plus half the ego's width: cleared
    gone = _holder()._replace(other_distance_m=-(L + W) / 2 - 0.01)
    assert held_in_the_way_m(_view(5.0, gone, _enc("w", HELD))) is None
    near = _holder()._replace(other_distance_m=-(L + W) / 2 + 0.01)
    assert held_in_the_way_m(_view(5.0, near, _enc("w", HELD))) == pytest.approx(ENTRY - L / 2)


def test_nothing_once_the_car_is_inside_or_its_front_past_the_line():
    for kw in (dict(ego_inside=True), dict(ego_entry_m=L / 2), dict(ego_entry_m=None)):
        assert held_in_the_way_m(_view(5.0, _holder(**kw), _enc("w", HELD, **kw))) is None, kw


def test_the_holder_and_the_way_must_be_at_one_internal_junction():
    # the way held in is another junction's (its wait point elsewhere on the path)
    other = _enc("w", HELD + 40.0, ego_wait_m=WAIT + 40.0, ego_entry_m=ENTRY + 40.0)
    assert held_in_the_way_m(_view(5.0, _holder(), other)) is None


def test_of_two_junctions_where_it_would_be_held_it_stops_at_the_nearer_line():
    far = dict(ego_wait_m=WAIT + 40.0, ego_entry_m=ENTRY + 40.0)
    pairs = [_holder(), _enc("w", HELD), _holder(WAIT + 46.0, **far), _enc("x", HELD + 40.0, **far)]
    for order in (pairs, pairs[::-1], pairs[2:] + pairs[:2]):
        assert held_in_the_way_m(_view(5.0, *order)) == pytest.approx(ENTRY - L / 2)


def test_wait_outside_caps_the_command_to_stop_half_a_metre_short_of_the_line():
    v = 5.0
    view = _view(v, _holder(), _enc("w", HELD))
    d = Draft()
    d.accel_mps2 = 2.6
    WaitOutside().apply(view, d)
    assert d.accel_mps2 == pytest.approx(-v * v / (2 * (ENTRY - L / 2 - 0.5)))
    assert d.note == "wait outside"
    d = Draft()
    d.accel_mps2 = -5.0  # already braking harder: kept
    WaitOutside().apply(view, d)
    assert d.accel_mps2 == -5.0 and d.note == ""


def test_too_late_to_stop_at_the_line_it_drives_on():
    # at 14 m/s, 10 m to the line, stopping needs 10.3 m/s^2 against its 7.5
    d = Draft()
    d.accel_mps2 = 1.0
    WaitOutside().apply(_view(14.0, _holder(), _enc("w", HELD)), d)
    assert d.accel_mps2 == 1.0 and d.note == ""


@pytest.mark.parametrize("speed", [0.0, 8.0])
def test_a_foe_whose_link_sumo_gives_right_of_way_holds_it_where_both_links_are_minor(speed):
    # cologne1_unsig (docs/traffic.md): a turnaround and a left turn onto one lane, both `m`;
    # SUMO lets the turnaround in first and holds it at its internal junction for the left
    # turner, standing at its own line, in the left turner's way: only SUMO's foes say so
    foe = _enc("h", WAIT + 6.0, ego_waits_for_other=True)._replace(other_speed_mps=speed)
    assert held_in_the_way_m(_view(5.0, foe, _enc("w", HELD))) == pytest.approx(ENTRY - L / 2)
    assert held_in_the_way_m(_view(5.0, foe._replace(ego_waits_for_other=False),
                                   _enc("w", HELD))) is None
    # a game car SUMO's model ignores for the ego: only the old rule's ranks count for it
    assert held_in_the_way_m(_view(5.0, foe._replace(other_is_game=True, other_keeps_rules=False),
                                   _enc("w", HELD))) is None
    # ... and still only where the place it is held lies in some way's zone, its conflict beyond
    assert held_in_the_way_m(_view(5.0, foe)) is None
    assert held_in_the_way_m(_view(5.0, foe._replace(ego_distance_m=WAIT - 0.5),
                                   _enc("w", HELD))) is None
