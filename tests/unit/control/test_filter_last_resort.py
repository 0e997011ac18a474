"""The filter's last resort when no command is safe against every zone (world units, exact
states): it keeps out of the zones whose others come soonest, and it brakes where it can still
stop before every lane's own band; and its clear-first test holds the car to the world's top
speed (``EgoView.v_max_mps``)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.kinematics import stopping_distance_m
from gt_plugin.control.safety import SafetyOptions, filter_command, zone_clear_times

A_MAX, B_MAX, DT = 2.6, 4.5, 0.1
ACTIONS = [A_MAX * a for a in (-1.0, -0.5, 0.0, 0.5, 1.0)]
OPT = SafetyOptions()


def _enc(oid: str, d_me: float, d_other: float, v_other: float, angle: float = math.pi / 2,
         **kw) -> Encounter:
    return Encounter(oid, d_me, d_other, v_other, angle, 5.0, 2.0, known=True,
                     other_is_game=True, other_policy="safe", **kw)


def _view(v: float, *es: Encounter, **kw) -> EgoView:
    return EgoView("a", v, 5.0, 2.0, 1.0, A_MAX, B_MAX, es, **kw)


def _filtered(view: EgoView, accel: float) -> float:
    return filter_command(view, accel, ACTIONS, DT, list(view.encounters), A_MAX, B_MAX, OPT)[0]


def _zone(view: EgoView, e: Encounter) -> tuple[float, float, float, float]:
    return zone_clear_times(view, e, A_MAX, OPT, view.uncertainty)


def _driver(oid: str, d_me: float, d_other: float, v_other: float) -> Encounter:
    """One of SUMO's drivers (it keeps the rules)."""
    return _enc(oid, d_me, d_other, v_other)._replace(other_is_game=False, other_policy="",
                                                       other_keeps_rules=True)


def test_with_nothing_safe_it_keeps_out_of_the_zone_of_a_car_that_cannot_wait_for_it():
    """Inside the zone of one of SUMO's drivers that can still stop comfortably before it (50 m
    out at 10 m/s), and a second zone, overlapping the first, whose car comes in under a second
    (ingolstadt21_unsig 10% seed 3: leaving soonest drove the car into the second one's path)."""
    late = _driver("late", 2.0, 50.0, 10.0)
    soon = _enc("soon", 7.3, 10.0, 8.0)
    view = _view(5.0, late, soon)
    z_late, z_soon = _zone(view, late), _zone(view, soon)
    assert z_late[0] < 0 < z_soon[0] < z_late[1]  # inside one, the next overlapping it
    assert z_soon[2] < 1.0 < z_late[2]
    # 3.3 m before the soon one's zone: after +1.3 it could no longer stop before it, after 0 it
    # can: 0 is the command nearest the game's that keeps it out of the soonest zone
    assert stopping_distance_m(5.0 + 1.3 * DT, B_MAX, DT) > z_soon[0]
    assert stopping_distance_m(5.0, B_MAX, DT) <= z_soon[0]
    assert _filtered(view, A_MAX) == 0.0
    assert _filtered(_view(5.0, soon, late), A_MAX) == 0.0  # in either order
    # at rest it leaves soonest, as before (one standing in a driver's zone waiting for others
    # while that driver waits for it would lock the junction)
    assert _filtered(_view(0.0, late, soon), A_MAX) > 0
    # alone with the late one, leaving soonest is what it does (the pinned rule); so it does
    # where the late one is a game car (it may count on the ego keeping out of its way) or a
    # driver too near to stop for it
    assert _filtered(_view(5.0, late), A_MAX) == A_MAX
    game = late._replace(other_is_game=True, other_keeps_rules=False, other_policy="safe")
    assert _filtered(_view(5.0, game, soon), A_MAX) == A_MAX
    # 50 m at 10 m/s stops in 1 + 11.1 m: a driver whose zone is nearer than that cannot wait
    near = late._replace(other_distance_m=3.5 + 0.5 + 1.0 + 100 / 9.0 - 0.1)
    assert _filtered(_view(5.0, near, soon), A_MAX) == A_MAX


def _merge(band_before_m: float | None) -> EgoView:
    """arterial4x4_unsig 100% seed 4, t = 8.3 s: the ego on a minor link 13.3 m before an
    8-degree merge at 5.4 m/s, the other (major) 35.4 m before it at 23 m/s."""
    band = None if band_before_m is None else (band_before_m, 0.0)
    e = _enc("b", 13.3, 35.4, 23.05, math.radians(8), merges=True, ego_band_m=band,
             other_band_m=None if band is None else (band_before_m + 0.5, 0.0))
    return _view(5.44, e)


def test_with_nothing_safe_it_brakes_where_it_can_stop_before_the_lanes_own_band():
    view = _merge(5.0)
    z = _zone(view, view.encounters[0])
    assert z[0] < 0  # by the straight-line figure it is in the zone already
    assert _filtered(view, A_MAX) == -B_MAX
    # the band's start 5.0 + 2.5 + 0.5 m before the point: 5.3 m ahead; stopping from now, 3.3 m
    stop = stopping_distance_m(5.44, B_MAX, 0.0)
    assert 13.3 - (5.0 + 2.5 + 0.5) - stop > 0
    # a band it can no longer stop before, or none measured: it leaves soonest, as before
    late_band = 13.3 - 2.5 - 0.5 - stop + 0.05  # its start 0.05 m short of the stop
    assert _filtered(_merge(late_band), A_MAX) > -B_MAX
    assert _filtered(_merge(None), A_MAX) > -B_MAX


def test_clearing_a_zone_first_counts_the_worlds_top_speed():
    # 12 m before a right-angle zone (reach 3.5 + 0.5) at 10 m/s: after 0 it could no longer
    # stop before it, after -1.3 it can; the other, at 12 m/s and accelerating at 2.6, is 2.5 s
    # from its zone. At +2.6 it leaves the zone (20 m on) in 1.65 s, first (0.3 s headway);
    # held to 9.5 m/s in 2.1 s, still first; held to 6 m/s in 3.3 s: it must brake
    e = _enc("b", 16.0, 3.5 + 0.5 + 12.0 * 2.5 + A_MAX * 2.5 ** 2 / 2 + 0.05, 12.0)
    free = _view(10.0, e)
    assert stopping_distance_m(10.0, B_MAX, DT) > 12.0
    assert stopping_distance_m(10.0 - 1.3 * DT, B_MAX, DT) <= 12.0
    assert _filtered(free, A_MAX) == A_MAX
    assert _filtered(free._replace(v_max_mps=9.5), A_MAX) == A_MAX
    assert _filtered(free._replace(v_max_mps=6.0), A_MAX) == -1.3


def test_two_wide_vehicles_reach_past_the_band_by_their_excess_width():
    # 12 m x 2.55 m buses at 8 degrees: centrelines within 2 m is not yet clear of each other;
    # their footprints touch (2.55 - 2.0) / sin 8 = 3.95 m before the band's start
    # 24 m before the point at 3 m/s (stopping in 1.0 m): 2.6 m short of the band's start plus
    # half its length, but 1.3 m into the band widened by the excess
    e = _enc("b", 24.0, 45.0, 12.0, math.radians(8), merges=True, ego_band_m=(14.37, 0.0),
             other_band_m=(14.37, 0.0))._replace(other_length_m=12.0, other_width_m=2.55)
    bus = EgoView("a", 3.0, 12.0, 2.55, 1.0, A_MAX, B_MAX, (e,))
    assert _zone(bus, e)[0] < 0  # in the straight-line zone: the band decides
    assert _filtered(bus, A_MAX) > -B_MAX  # counting 2 m widths it would stop in the other's way


def test_of_two_cars_on_a_shallow_merge_one_still_goes():
    # two filtered cars 22 and 21 m before an 8-degree merge at 8 m/s, bands from 7.5 m: the
    # one that comes second brakes (the filter's pair rule), the other goes on
    band = (7.5, 0.0)
    ea = _enc("b", 22.0, 21.0, 8.0, math.radians(8), merges=True, ego_band_m=band,
              other_band_m=band)
    eb = _enc("a", 21.0, 22.0, 8.0, math.radians(8), merges=True, ego_band_m=band,
              other_band_m=band)
    ua, ub = _filtered(_view(8.0, ea), 0.0), _filtered(_view(8.0, eb), 0.0)
    assert min(ua, ub) == -B_MAX and max(ua, ub) > -B_MAX, (ua, ub)


def test_the_top_speed_caps_the_time_to_cover():
    from gt_plugin.control.kinematics import time_to_cover_s

    assert time_to_cover_s(6.0, 10.0, 2.0, 6.0) == pytest.approx(1.0)  # held to 6 m/s at once
    assert time_to_cover_s(6.0, 10.0, 0.0, 6.0) == pytest.approx(1.0)
    assert time_to_cover_s(6.0, 2.0, 2.0) == pytest.approx(-1 + math.sqrt(7))


def test_give_way_counts_the_worlds_top_speed():
    from gt_plugin.control.safe import GiveWay
    from gt_plugin.control.policy import Draft

    # 16 m before the conflict at 6 m/s (clear_me 3.5 m), a SUMO driver with right of way 3.5 s
    # out: free, the ego covers 19.5 m in 2.2 s, 3.2 s with the headway: it takes the gap; held
    # to 6.35 m/s it needs 3.1 s, 4.1 s with the headway: it gives way
    e = _driver("m", 16.0, 3.5 + 3.5 * 10.0, 10.0)._replace(other_major=True, ego_major=False)
    free = _view(6.0, e)

    def cmd(view: EgoView) -> float:
        d = Draft()
        d.accel_mps2 = A_MAX
        GiveWay().apply(view, d)
        return d.accel_mps2

    assert cmd(free) == A_MAX
    assert cmd(free._replace(v_max_mps=6.35)) < 0


def test_give_way_keeps_the_stop_for_one_driver_whatever_the_others_gap():
    """The stop one driver with right of way asks for is kept when a later encounter's gap is
    accepted (603f5de reset give-way's running cap there, and let the first go unheeded)."""
    from gt_plugin.control.safe import GiveWay
    from gt_plugin.control.policy import Draft

    near = _driver("near", 16.0, 3.5 + 1.0 * 10.0, 10.0)._replace(other_major=True,
                                                                  ego_major=False)
    far = _driver("far", 16.0, 3.5 + 30.0 * 10.0, 10.0)._replace(other_major=True,
                                                                 ego_major=False)
    for order in ((near, far), (far, near)):
        d = Draft()
        d.accel_mps2 = A_MAX
        GiveWay().apply(_view(6.0, *order), d)
        assert d.accel_mps2 < 0 and d.note == "give way", [e.other_id for e in order]
