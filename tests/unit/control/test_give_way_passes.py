"""When :class:`~gt_plugin.control.safe.GiveWay` lets a driver with right of way pass without
stopping for it: one inside the junction on a minor link that waits at its internal junction clear
of the ego's way (``world_yields``), and one that leaves the ego's way before the ego could enter
it while the ego can still stop comfortably (``_clears_first``). World units, scale 1: 5 m x
1.8 m cars crossing at right angles (each clears the other's path 3.4 m past its point)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.kinematics import time_to_cover_s
from gt_plugin.control.policy import Draft
from gt_plugin.control.safe import COMFORT_DECEL_MPS2, HEADWAY_S, GiveWay
from gt_plugin.control.safety import footprint_half_m

L, W = 5.0, 1.8
CLEAR = (L + W) / 2  # 3.4 m
A_MAX = 2.0  # the ego's acceleration [m/s^2]


def _view(speed: float, *encounters: Encounter, decel: float = 8.0) -> EgoView:
    return EgoView("a", speed, L, W, 1.0, A_MAX, decel, tuple(encounters), time_s=0.0)


def _give_way(view: EgoView, accel: float = 1.0) -> Draft:
    d = Draft()
    d.accel_mps2 = accel
    GiveWay().apply(view, d)
    return d


def _inside_minor(d_other: float, v_other: float, wait_m: float, d_me: float = 20.0,
                  **kw) -> Encounter:
    """One of SUMO's drivers inside the junction on a minor link, the ego on the major one."""
    base = dict(other_major=False, ego_major=True, other_inside=True, other_is_game=False,
                other_keeps_rules=True, other_wait_m=wait_m)
    base.update(kw)
    return Encounter("m", d_me, d_other, v_other, math.pi / 2, L, W, **base)


def _major(d_other: float, v_other: float, d_me: float, **kw) -> Encounter:
    """One of SUMO's drivers on the major link, the ego on the minor one."""
    base = dict(other_major=True, ego_major=False, other_is_game=False, other_keeps_rules=True)
    base.update(kw)
    return Encounter("m", d_me, d_other, v_other, math.pi / 2, L, W, **base)


def test_the_premise_a_footprint_clears_a_right_angle_crossing_at_the_clearance():
    assert footprint_half_m(L, W, W, math.pi / 2) == pytest.approx(CLEAR)


def test_a_turner_inside_that_can_stop_at_its_internal_junction_is_not_given_way_to():
    # it needs 6^2 / (2 * 4.5) = 4 m to stop; its front is wait_m - 2.5 m from where SUMO holds
    # it, its centre there 10 - (wait_m - 2.5) m from the point: beyond the ego's way (3.4 m)
    stop = 6.0 ** 2 / (2 * COMFORT_DECEL_MPS2)
    can = _inside_minor(10.0, 6.0, wait_m=L / 2 + stop + 0.5)
    cannot = _inside_minor(10.0, 6.0, wait_m=L / 2 + stop - 0.5)
    assert _give_way(_view(10.0, can)).note == ""
    d = _give_way(_view(10.0, cannot))
    assert d.note == "give way" and d.accel_mps2 < 0
    # held in the ego's way at that point (its centre within 3.4 m of it): the ego stops for it
    held_at = stop + 0.5  # its front's way to the internal junction
    in_the_way = _inside_minor(held_at + 3.0, 6.0, wait_m=L / 2 + held_at)
    assert _give_way(_view(10.0, in_the_way)).note == "give way"


def _t_out_in(d_other: float, v_other: float, d_me: float, v_me: float) -> tuple[float, float]:
    """When the other leaves the ego's way, and the soonest the ego could enter the other's."""
    return (d_other + CLEAR) / v_other, time_to_cover_s(d_me - CLEAR, v_me, A_MAX)


def test_a_driver_that_leaves_the_way_first_is_let_pass_without_stopping():
    v_me, v_o, d_o = 10.0, 8.0, 2.0
    t_out, _ = _t_out_in(d_o, v_o, 0.0, v_me)
    # the ego's distance at which it enters exactly HEADWAY_S after the other has left
    d_edge = CLEAR + v_me * (t_out + HEADWAY_S) + A_MAX * (t_out + HEADWAY_S) ** 2 / 2
    assert _t_out_in(d_o, v_o, d_edge, v_me)[1] == pytest.approx(t_out + HEADWAY_S)
    assert _give_way(_view(v_me, _major(d_o, v_o, d_edge + 0.01))).note == ""
    d = _give_way(_view(v_me, _major(d_o, v_o, d_edge - 0.01)))
    assert d.note == "give way" and d.accel_mps2 < 0


def _v_edge(room: float, b: float, accel: float = 1.0, dt: float = 0.1) -> float:
    """The speed above which, after one step of ``accel``, the ego can no longer stop within
    ``room`` less half a metre braking at ``b``: v1 dt + v1^2 / (2 b) = room - 0.5."""
    c = room - 0.5
    v1 = (-dt + math.sqrt(dt * dt + 4 * c / (2 * b))) / (2 / (2 * b))
    return v1 - accel * dt


@pytest.mark.parametrize("decel", [8.0, 4.5, 4.0])
def test_it_still_stops_where_it_could_not_stop_comfortably_should_the_driver_stop(decel):
    """Comfortably: at 4.5 m/s^2, or at its own braking if less (a bus's 4.0), after one more
    step of the draft's command (+1 m/s^2 here)."""
    v_o, d_o = 8.0, 2.0
    d_me = 40.0
    room = d_me - CLEAR - L / 2  # where give-way stops it
    b = min(COMFORT_DECEL_MPS2, decel)
    v_edge = _v_edge(room, b)
    assert _give_way(_view(v_edge - 0.01, _major(d_o, v_o, d_me), decel=decel)).note == ""
    d = _give_way(_view(v_edge + 0.01, _major(d_o, v_o, d_me), decel=decel))
    # faster: it gives way, braking for the conflict while it still can
    assert d.note == "give way" and d.accel_mps2 < 0


def test_the_soonest_entry_counts_no_top_speed():
    """A car held to a lower top speed still enters as soon as its present speed takes it: the
    driver that leaves after that is not let pass (SUMO slows it only gradually)."""
    v_me, v_o, d_o = 12.0, 2.5, 2.0
    e = _major(d_o, v_o, 32.0)
    assert _give_way(_view(v_me, e)).note == "give way"
    assert _give_way(_view(v_me, e)._replace(v_max_mps=6.0)).note == "give way"


@pytest.mark.parametrize("case", ["merge", "at rest"])
def test_a_merge_or_a_driver_at_rest_is_not_let_pass(case: str) -> None:
    e = _major(2.0, 0.0 if case == "at rest" else 8.0, 40.0, merges=case == "merge")
    d = _give_way(_view(10.0, e))
    assert d.note == "give way", case
