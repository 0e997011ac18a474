"""The safety filter's core (``safety._safe``, ``safety.filter_command``) against the rule its
docstrings state, worked out step by step (world units: 4 m x 2 m cars). The property tests
(``test_filter_guarantee.py``) show the rule keeps cars apart; these pin the rule itself, so that
a margin made smaller or larger than stated fails here even where it still keeps cars apart."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import EgoView, Encounter, Uncertainty
from gt_plugin.control.kinematics import stopping_distance_m, time_to_cover_s
from gt_plugin.control.safety import SafetyOptions, _safe, filter_command, zone_clear_times

L, W = 4.0, 2.0
OPT = SafetyOptions()
DT = 0.1


def _view(speed: float, lag: float = 0.0, unc: Uncertainty = Uncertainty(),
          enc: tuple[Encounter, ...] = ()) -> EgoView:
    return EgoView("a", speed, L, W, 10.0, 10.0, 8.0, enc, time_s=0.0, uncertainty=unc,
                   brake_delay_s=lag)


def _margin(v: float, u: float, zone, b: float, lag: float, s: float) -> float | None:
    """None where (a) holds: after this step, full braking stops it before its zone; else the
    margin of (b) [s]: the other's entry less when the ego, going on at max(u, 0) from its slowest
    speed, has left, less the headway."""
    to_entry, to_exit, t_in, _ = zone
    v1 = max(v + s + u * DT, 0.0)
    if to_entry - stopping_distance_m(v1, b, DT + lag) >= 0:
        return None
    v_low = max(v - s + u * DT, 0.0)
    rest = to_exit - v_low * (DT + lag)
    if rest > 0:
        t_out = DT + lag + time_to_cover_s(rest, v_low, max(u, 0.0))
    else:
        t_out = to_exit / v_low if v_low > 0 else math.inf
    return t_in - t_out - OPT.headway_s


CASES = [  # speed, command, zone (entry, exit, other's entry time, its exit), brake, lag, bound
    (8.0, 2.0, (3.0, 10.0, 3.0, 5.0), 8.0, 0.0, 0.0),
    (8.0, -4.0, (3.0, 10.0, 1.5, 5.0), 8.0, 0.2, 0.5),
    (6.0, 5.0, (2.0, 9.0, 2.4, 5.0), 6.0, 0.1, 0.3),
    (0.5, 1.0, (-1.0, 0.02, 0.2, 5.0), 8.0, 0.1, 0.0),   # nearly out: what is left is covered
    (0.2, -8.0, (-1.0, 0.01, 5.0, 5.0), 8.0, 0.3, 0.1),  # from its slowest speed (standing: never)
    (3.0, 0.0, (40.0, 50.0, 0.1, 5.0), 8.0, 0.0, 0.0),  # far: it can still stop, whatever the other
]


@pytest.mark.parametrize("v, u, zone, b, lag, s", CASES)
def test_a_command_is_safe_if_it_can_still_stop_or_leaves_a_headway_before_the_other(
        v, u, zone, b, lag, s):
    assert_the_rule(v, u, zone, b, lag, s)


def assert_the_rule(v: float, u: float, zone: tuple[float, float, float, float], b: float,
                    lag: float, s: float) -> None:
    """``_safe`` on one zone answers as :func:`_margin` says (safe where (a) holds or the
    margin is not negative, and that margin as its worst)."""
    want = _margin(v, u, zone, b, lag, s)
    ok, worst = _safe(_view(v, lag), u, [zone], DT, b, OPT, Uncertainty(own_speed_mps=s))
    if want is None:
        assert ok and worst == math.inf
    else:
        assert worst == pytest.approx(want, rel=1e-12, abs=1e-12)
        assert ok is (want >= 0)


def test_the_cases_above_pass_both_ways():
    """The premise: some of them are safe by the margin, some not, one by stopping."""
    got = [_margin(*c) for c in CASES]
    assert None in got and any(m is not None and m >= 0 for m in got) and \
        any(m is not None and m < 0 for m in got)


def test_a_margin_of_exactly_zero_is_safe_and_the_worst_zone_decides():
    v, u, b = 8.0, 2.0, 8.0
    base = (3.0, 10.0, 0.0, 5.0)
    m = _margin(v, u, base, b, 0.0, 0.0)
    exact = (3.0, 10.0, -m, 5.0)  # the other's entry just at the headway
    ok, worst = _safe(_view(v), u, [exact], DT, b, OPT, Uncertainty())
    assert worst == pytest.approx(0.0, abs=1e-12) and ok is (worst >= 0)
    far = (40.0, 50.0, 0.0, 5.0)
    late = (3.0, 10.0, 9.0, 5.0)
    ok2, worst2 = _safe(_view(v), u, [far, late, base], DT, b, OPT, Uncertainty())
    assert not ok2 and worst2 == pytest.approx(m)


def _crossing(d_me: float, d_other: float, v_other: float, **kw) -> Encounter:
    return Encounter("b", d_me, d_other, v_other, math.pi / 2, L, W, **kw)


ACTS = [-8.0, -4.0, 0.0, 4.0, 8.0]


def test_no_zone_left_keeps_the_command():
    gone = _crossing(-20.0, 5.0, 8.0)  # the ego left the other's band long ago
    assert filter_command(_view(8.0, enc=(gone,)), 8.0, ACTS, DT, [gone], 10.0, 8.0, OPT) == \
        (8.0, False)
    passed = _crossing(10.0, -20.0, 8.0)  # the other has left its zone
    assert filter_command(_view(8.0, enc=(passed,)), 8.0, ACTS, DT, [passed], 10.0, 8.0,
                          OPT) == (8.0, False)


def test_a_safe_command_is_kept_an_unsafe_one_replaced_by_the_nearest_safe_one():
    e = _crossing(8.0, 7.0, 8.0)
    view = _view(8.0, enc=(e,))
    got, changed = filter_command(view, 8.0, ACTS, DT, [e], 10.0, 8.0, OPT)
    assert changed and got < 8.0
    # the nearest of the safe candidates: every one nearer to 8 is unsafe
    zones = [zone_clear_times(view, e, 10.0, OPT, view.uncertainty)]
    safe = [c for c in ACTS if _safe(view, c, zones, DT, 8.0, OPT, Uncertainty())[0]]
    assert got == min(safe, key=lambda c: (abs(c - 8.0), c))
    kept, changed = filter_command(view, got, ACTS, DT, [e], 10.0, 8.0, OPT)
    assert (kept, changed) == (got, False)


def test_with_nothing_safe_it_brakes_fully_unless_braking_leaves_it_in_the_others_path():
    # the other arrives at once (in 0.05 s); the ego, 6 m before its zone at 10 m/s, cannot be
    # sure to stop after one more step (6.21 m) but stops before it braking now (6.25 m < 6.5)
    e = _crossing(9.5, 4.0, 10.0)
    view = _view(10.0, enc=(e,))
    zones = [zone_clear_times(view, e, 10.0, OPT, view.uncertainty)]
    assert not any(_safe(view, c, zones, DT, 8.0, OPT, Uncertainty())[0] for c in ACTS)
    got, changed = filter_command(view, 8.0, ACTS, DT, [e], 10.0, 8.0, OPT)
    assert changed and got == -8.0  # braking now still stops it before the zone: brake
    inside = _crossing(-1.0, 4.0, 10.0)  # it stands across the other's path if it stops now
    got, changed = filter_command(_view(10.0, enc=(inside,)), 8.0, ACTS, DT, [inside], 10.0,
                                  8.0, OPT)
    assert changed and got != -8.0  # it leaves soonest rather than stop there
    blocker = _crossing(-1.0, 2.0, 0.0)  # ... unless the other stands in its way already
    got, changed = filter_command(_view(10.0, enc=(blocker,)), 8.0, ACTS, DT, [blocker], 10.0,
                                  8.0, OPT)
    assert changed and got == -8.0


def test_a_zone_it_must_clear_first_makes_it_clear_every_zone_it_cannot_stop_between():
    """Two zones on its path: the first it can no longer stop before (it clears it well ahead of
    its other); the second it could stop before on its own, but it begins inside the first, so
    stopping there is no way out: its other, arriving in 0.5 s, must find it gone too."""
    v, u, b = 8.0, 0.0, 8.0
    stop = stopping_distance_m(v, b, DT)  # after one more step at u = 0: 4.8 m
    first = (stop - 1.0, 6.0, 5.0, 5.0)
    second = (stop + 0.2, 9.0, 0.5, 5.0)  # alone: (a) holds
    assert _safe(_view(v), u, [second], DT, b, OPT, Uncertainty())[0]
    assert _safe(_view(v), u, [first], DT, b, OPT, Uncertainty())[0]
    ok, worst = _safe(_view(v), u, [first, second], DT, b, OPT, Uncertainty())
    assert not ok and worst == pytest.approx(_margin(v, u, (0.0,) + second[1:], b, 0.0, 0.0))
    # beyond where it can stand again once past the first (its exit plus its stopping distance
    # from the speed it has there), the second asks only (a)
    again = 6.0 + stopping_distance_m(v, b)
    assert _safe(_view(v), u, [first, (again + 1e-6, again + 4, 0.5, 5.0)], DT, b, OPT,
                 Uncertainty())[0]
    assert not _safe(_view(v), u, [first, (again - 1e-6, again + 4, 0.5, 5.0)], DT, b, OPT,
                     Uncertainty())[0]
    # a zone whose other never comes (it stands and stays) asks nothing, inside it or not
    never = (stop - 1.0, 6.0, math.inf, 5.0)
    assert _safe(_view(v), u, [never, second], DT, b, OPT, Uncertainty())[0]
