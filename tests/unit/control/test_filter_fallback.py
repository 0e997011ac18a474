"""The filter's last resort: of two committed vehicles, one brakes (they no longer both drive on
into one zone, the case a merge met late after one of SUMO's lane changes showed)."""

from __future__ import annotations

import math

from hypothesis import assume, given, settings
from hypothesis import strategies as st

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.kinematics import stopping_distance_m
from gt_plugin.control.safety import SafetyOptions, filter_command, zone_clear_times

A_MAX, B_MAX, DT = 2.6, 4.5, 0.1
ACTIONS = [A_MAX * a for a in (-1.0, -0.5, 0.0, 0.5, 1.0)]


def _pair(d_a: float, v_a: float, d_b: float, v_b: float, angle: float
          ) -> tuple[tuple[EgoView, Encounter], tuple[EgoView, Encounter]]:
    """Two 5 m x 2 m cars meeting at a point; each one's view of the other (exact states)."""
    e_ab = Encounter("b", d_a, d_b, v_b, angle, 5.0, 2.0, known=True, other_is_game=True,
                     other_policy="safe")
    e_ba = Encounter("a", d_b, d_a, v_a, angle, 5.0, 2.0, known=True, other_is_game=True,
                     other_policy="safe")
    view_a = EgoView("a", v_a, 5.0, 2.0, 1.0, A_MAX, B_MAX, (e_ab,))
    view_b = EgoView("b", v_b, 5.0, 2.0, 1.0, A_MAX, B_MAX, (e_ba,))
    return (view_a, e_ab), (view_b, e_ba)


def _command(view: EgoView, e: Encounter, accel: float) -> float:
    return filter_command(view, accel, ACTIONS, DT, [e], A_MAX, B_MAX, SafetyOptions())[0]


def _committed_outside(view: EgoView, e: Encounter) -> bool:
    """Not yet in its zone, and unable to stop before it even braking fully from now on."""
    entry = zone_clear_times(view, e, A_MAX, SafetyOptions(), view.uncertainty)[0]
    v1 = max(view.speed_mps - B_MAX * DT, 0.0)
    return entry > 0 and entry - stopping_distance_m(v1, B_MAX, DT) < 0


@settings(max_examples=400, deadline=None)
@given(v_a=st.floats(8.0, 22.0), v_b=st.floats(8.0, 22.0), angle=st.floats(0.15, math.pi / 2),
       f_a=st.floats(0.0, 1.0), f_b=st.floats(0.0, 1.0), accel=st.sampled_from(ACTIONS))
def test_of_two_committed_cars_at_least_one_brakes(v_a, v_b, angle, f_a, f_b, accel):
    # each somewhere within its stopping distance of the point, both committed, neither inside
    d_a = f_a * v_a ** 2 / (2 * B_MAX) + 12.0
    d_b = f_b * v_b ** 2 / (2 * B_MAX) + 12.0
    (va, ea), (vb, eb) = _pair(d_a, v_a, d_b, v_b, angle)
    assume(_committed_outside(va, ea) and _committed_outside(vb, eb))
    ua, ub = _command(va, ea, accel), _command(vb, eb, accel)
    # the one that would arrive second yields; a command safe by the filter's rule (b) can be
    # only one car's, and then the other finds itself second
    assert ua == -B_MAX or ub == -B_MAX, (ua, ub)


def test_a_committed_car_that_arrives_first_drives_on():
    # a: 12 m/s, 14 m from the point at a right angle (about 17 m to stop): committed, first;
    # b: 12 m/s, 40 m out, can still stop (its filter keeps it so): a drives on
    (va, ea), (vb, eb) = _pair(14.0, 12.0, 40.0, 12.0, math.pi / 2)
    assert _committed_outside(va, ea) and not _committed_outside(vb, eb)
    assert _command(va, ea, 0.0) > -B_MAX



def _inside_each_others_zones(a_speed: float, b_across_a: bool | None) -> tuple[EgoView, list]:
    """b's view: b stands 3.3 m from the point it shares with a, a (moving at ``a_speed``) 3.0 m
    from it, at a right angle: each inside the other's zone (5 m x 2 m cars reach 3.5 m from
    the point); a stands across b's path, and b, measured where it stands, is (or is not) across
    a's. A third car c stands 3.2 m from another point of b's path, b across its path, c not
    across b's."""
    a = Encounter("a", 3.3, 3.0, a_speed, math.pi / 2, 5.0, 2.0, known=True, other_is_game=True,
                  other_policy="safe", other_across_path=True if a_speed == 0 else None,
                  ego_across_path=b_across_a)
    c = Encounter("c", 3.0, 3.2, 0.0, math.pi / 2, 5.0, 2.0, known=True, other_is_game=True,
                  other_policy="safe", other_across_path=False, ego_across_path=True)
    return EgoView("b", 0.0, 5.0, 2.0, 1.0, A_MAX, B_MAX, (a, c)), [a, c]


def _all(view: EgoView, es: list, accel: float) -> float:
    return filter_command(view, accel, ACTIONS, DT, es, A_MAX, B_MAX, SafetyOptions())[0]


def test_inside_each_others_zones_the_one_clear_of_the_others_path_stays_while_it_goes():
    # a starts (it stands across b's path, b not across a's): b, clear of the moving car's path,
    # stays, though it stands across c's (c stands too, and would find b in its way); going as
    # well would meet a in the zone (two game cars did so on cologne3_unsig at 30%)
    view, es = _inside_each_others_zones(0.3, b_across_a=False)
    assert _all(view, es, A_MAX) == -B_MAX
    # while a stands in b's way, b cannot go through it either
    view, es = _inside_each_others_zones(0.0, b_across_a=False)
    assert _all(view, es, A_MAX) == -B_MAX
    # but standing across the moving car's path, b leaves soonest: a cannot pass it
    view, es = _inside_each_others_zones(0.3, b_across_a=True)
    assert _all(view, es, A_MAX) > -B_MAX
