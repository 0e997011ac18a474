"""The kinematic formulas against the motion they describe (constant acceleration, the speed kept
within [0, cap]), written forwards: where a vehicle is after a time."""

from __future__ import annotations

import math

from hypothesis import assume, given, settings
from hypothesis import strategies as st

from gt_plugin.control.kinematics import stop_accel_mps2, stopping_distance_m, time_to_cover_s

speeds = st.floats(0.0, 20.0)
positive = st.floats(0.05, 10.0)


def covered_m(t: float, v: float, a: float, cap: float = math.inf) -> float:
    """Distance covered after ``t`` from speed ``v`` at acceleration ``a``, the speed held at 0
    once it stops and at ``cap`` once it reaches it."""
    if a < 0 and v + a * t < 0:
        t = v / -a  # it stands from then on
    if a > 0 and v + a * t > cap:
        t_cap = (cap - v) / a
        return v * t_cap + a * t_cap ** 2 / 2 + cap * (t - t_cap)
    return v * t + a * t ** 2 / 2


@settings(max_examples=300)
@given(speeds, positive, st.floats(0.0, 2.0))
def test_stopping_distance_is_the_reaction_then_the_braking(v, b, reaction):
    stop_t = v / b  # when it stands, braking from the end of the reaction
    expected = v * reaction + covered_m(stop_t, v, -b)
    assert math.isclose(stopping_distance_m(v, b, reaction), expected, rel_tol=1e-9,
                        abs_tol=1e-12)
    assert stopping_distance_m(v, b) == stopping_distance_m(v, b, 0.0)


@settings(max_examples=300)
@given(st.floats(0.01, 20.0), st.floats(0.01, 100.0))
def test_the_stopping_acceleration_stops_within_the_room(v, room):
    a = stop_accel_mps2(v, room)
    assert a < 0
    assert math.isclose(covered_m(v / -a, v, a), room, rel_tol=1e-9)  # it stands at the end
    assert math.isclose(stopping_distance_m(v, -a), room, rel_tol=1e-9)


def test_no_room_to_stop_in():
    assert stop_accel_mps2(3.0, 0.0) == -math.inf and stop_accel_mps2(3.0, -1.0) == -math.inf
    assert stop_accel_mps2(0.0, 0.0) == 0.0 and stop_accel_mps2(0.0, -2.0) == 0.0
    assert stop_accel_mps2(0.0, 5.0) == 0.0  # standing, with room: nothing to do


# |a| >= 1e-3: below about 1e-12 m/s^2 the closed form (-v + sqrt(v^2 + 2 a d)) / a loses every
# digit to cancellation (docs/mutation.md, "Found on the way"); no rule commands that little
accels = st.one_of(st.just(0.0), st.floats(1e-3, 5.0), st.floats(-5.0, -1e-3))
moving = st.one_of(st.just(0.0), st.floats(1e-3, 20.0))


@settings(max_examples=500)
@given(st.floats(0.01, 100.0), moving, accels, st.one_of(st.just(math.inf), st.floats(0.5, 30.0)))
def test_time_to_cover_is_the_first_time_the_distance_is_covered(d, v, a, cap):
    assume(v <= cap)
    t = time_to_cover_s(d, v, a, cap)
    if math.isinf(t):  # it never gets there: it stands short of it
        assert a <= 0 and covered_m(1e6, v, a, cap) < d * (1 + 1e-9)
        return
    assert math.isclose(covered_m(t, v, a, cap), d, rel_tol=1e-7, abs_tol=1e-9)
    assert covered_m(t * (1 - 1e-6), v, a, cap) < d  # not sooner


def test_time_to_cover_nothing_and_from_rest():
    assert time_to_cover_s(0.0, 5.0, 1.0) == 0.0 and time_to_cover_s(-1.0, 0.0, 0.0) == 0.0
    assert time_to_cover_s(10.0, 0.0, 0.0) == math.inf  # standing, no acceleration
    assert time_to_cover_s(10.0, 5.0, 0.0) == 2.0
    assert math.isclose(time_to_cover_s(8.0, 0.0, 4.0), 2.0)  # 4 * 2^2 / 2 = 8
    # at the cap from the start: a constant speed
    assert math.isclose(time_to_cover_s(10.0, 5.0, 2.0, 5.0), 2.0)
    # braking from 10 m/s at 5 m/s^2 stops in 10 m: exactly there, and no farther
    assert math.isclose(time_to_cover_s(10.0, 10.0, -5.0), 2.0)
    assert time_to_cover_s(10.0 + 1e-6, 10.0, -5.0) == math.inf
