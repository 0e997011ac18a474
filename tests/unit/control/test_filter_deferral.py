"""Whom the safety filter guards against, and who keeps out of its way: the one-guard rule of
``safe.py`` (``SafetyFilter._defers_to_me``, ``_clearly_first``) case by case, its margins at
their boundaries worked out from the docstring's formula (world units: 4 m x 2 m cars)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import EgoView, Encounter, Uncertainty
from gt_plugin.control.kinematics import stopping_distance_m
from gt_plugin.control.policy import PARTNER, Candidate, Draft
from gt_plugin.control.safe import STANDING, SafetyFilter, _clearly_first
from gt_plugin.control.safety import SafetyOptions, zone_reach_m
from gt_plugin.game import GameParams

P = GameParams()
K = 10.0
L, W = 4.0, 2.0
OPT = SafetyOptions()
A, B = 10.0, 8.0  # the ego's limits [m/s^2]
DT = P.dt_s


def _enc(d_me: float, d_other: float, v_other: float, oid: str = "b", **kw) -> Encounter:
    base = dict(other_is_game=True, other_policy="safe")
    base.update(kw)
    return Encounter(oid, d_me, d_other, v_other, math.pi / 2, L, W, **base)


def _view(speed: float, *enc: Encounter, vid: str = "a", **kw) -> EgoView:
    return EgoView(vid, speed, L, W, K, A, B, tuple(enc), time_s=0.0, **kw)


# --- _clearly_first at its two boundaries -------------------------------------------------------

UNC = Uncertainty(own_position_m=0.3, own_speed_mps=0.2, other_position_m=0.4,
                  other_speed_mps=0.6, latency_s=0.15)


def _margin(v_other: float, unc: Uncertainty) -> float:
    drift = (v_other + unc.other_speed_mps) * unc.latency_s
    return OPT.clearance_m + 2 * (unc.own_position_m + unc.other_position_m) + 2 * drift


def _entry_needed(v_other: float, unc: Uncertainty, a: float, b: float, delay: float) -> float:
    """The other's distance at which it can just stop before its zone (the docstring's rule)."""
    v_o = v_other + unc.other_speed_mps
    drift = v_o * unc.latency_s
    clear_o = (L + W) / 2 + OPT.clearance_m + 2 * unc.other_position_m
    v1 = v_o + a * (unc.latency_s + DT)
    stop = stopping_distance_m(v1, b, DT + delay)
    return OPT.clearance_m + stop + unc.other_position_m + drift + clear_o


@pytest.mark.parametrize("unc", [Uncertainty(), UNC])
@pytest.mark.parametrize("v_other", [0.0, 3.0])
def test_the_ego_is_first_only_nearer_by_more_than_both_can_misjudge(unc, v_other):
    d_other = 200.0  # far: it can stop before its zone whatever
    edge = d_other - _margin(v_other, unc)
    view = _view(5.0, uncertainty=unc)
    near = _enc(edge - 1e-6, d_other, v_other)
    at = _enc(edge, d_other, v_other)
    assert _clearly_first(view, near, A, B, DT, OPT)
    assert not _clearly_first(view, at, A, B, DT, OPT)


@pytest.mark.parametrize("unc", [Uncertainty(), UNC])
@pytest.mark.parametrize("v_other, a, b, delay", [(0.0, 10.0, 8.0, 0.0), (6.0, 10.0, 8.0, 0.2),
                                                   (6.0, 3.0, 5.0, 0.1)])
def test_the_ego_is_first_only_while_the_other_can_still_stop_before_its_zone(
        unc, v_other, a, b, delay):
    need = _entry_needed(v_other, unc, a, b, delay)
    view = _view(5.0, uncertainty=unc, brake_delay_s=delay)
    ego_d = -50.0  # nearer by far: only the other's stop decides
    assert _clearly_first(view, _enc(ego_d, need + 1e-6, v_other), a, b, DT, OPT)
    assert not _clearly_first(view, _enc(ego_d, need - 1e-6, v_other), a, b, DT, OPT)


def test_the_other_brakes_as_the_ego_does_when_the_ego_brakes_softer():
    """A partner of the same kind brakes at most as hard as the ego's own measured deceleration."""
    v_other, a = 6.0, 10.0
    soft = 4.0
    need = _entry_needed(v_other, Uncertainty(), a, soft, 0.0)
    view = _view(5.0, brake_decel_mps2=soft)
    assert _clearly_first(view, _enc(-50.0, need + 1e-6, v_other), a, 8.0, DT, OPT)
    assert not _clearly_first(view, _enc(-50.0, need - 1e-6, v_other), a, 8.0, DT, OPT)


# --- who defers ----------------------------------------------------------------------------------

def _filter(role: str) -> SafetyFilter:
    return SafetyFilter(P, role, "safe", OPT)


# both well before the point, the other a little nearer: the ego is not clearly first
CLOSE = dict(d_me=8.0, d_other=7.0, v_other=8.0)


@pytest.mark.parametrize("mine, theirs, defers", [
    ("leader", "follower", True), ("follower", "leader", False),
    ("leader", "leader", False), ("follower", "follower", False), ("", "", False),
    ("leader", "", False), ("", "follower", False), ("auto", "leader", False),
])
def test_a_hierarchy_decides_who_defers_else_nobody_when_nobody_is_clearly_first(
        mine, theirs, defers):
    e = _enc(CLOSE["d_me"], CLOSE["d_other"], CLOSE["v_other"], other_role=theirs)
    assert _filter(mine)._defers_to_me(_view(8.0, e), e, A, B) is defers


@pytest.mark.parametrize("ego_id, other_id, defers", [("a", "b", True), ("b", "a", False)])
def test_two_auto_vehicles_defer_by_the_auto_rule(ego_id, other_id, defers):
    e = _enc(CLOSE["d_me"], CLOSE["d_other"], CLOSE["v_other"], oid=other_id, other_role="auto")
    assert _filter("auto")._defers_to_me(_view(8.0, e, vid=ego_id), e, A, B) is defers
    # with right of way known and different, right of way decides
    e2 = e._replace(ego_major=not defers, other_major=defers)
    assert _filter("auto")._defers_to_me(_view(8.0, e2, vid=ego_id), e2, A, B) is (not defers)


@pytest.mark.parametrize("kw", [dict(other_is_game=False), dict(other_policy="paper"),
                                dict(other_is_game=False, other_policy="")])
def test_only_a_game_vehicle_of_the_same_policy_defers(kw):
    """A world driver, or a game vehicle of another policy, runs no such filter: never trusted,
    whatever roles or distances say."""
    far_first = _enc(-20.0, 200.0, 0.0, other_role="follower", **kw)  # clearly first, too
    assert not _filter("leader")._defers_to_me(_view(8.0, far_first), far_first, A, B)
    same = _enc(-20.0, 200.0, 0.0, other_role="follower")
    assert _filter("leader")._defers_to_me(_view(8.0, same), same, A, B)


def test_once_first_the_ego_stays_first_while_it_is_the_nearer():
    f = _filter("")
    first = _enc(-20.0, 200.0, 0.0)
    assert f._defers_to_me(_view(8.0, first), first, A, B)
    assert f.memory.first_over == {"b"}
    close = _enc(30.0, 30.4, 8.0)  # no longer clearly first (by 0.4 < 0.5 m), still the nearer
    assert f._defers_to_me(_view(8.0, close), close, A, B)
    behind = _enc(31.0, 30.5, 8.0)  # the other is the nearer now: it is over
    assert not f._defers_to_me(_view(8.0, behind), behind, A, B)
    assert f.memory.first_over == set()
    assert not f._defers_to_me(_view(8.0, close), close, A, B)  # and does not come back


# --- the filter guards against whoever does not defer ------------------------------------------

def _apply(role: str, e: Encounter, accel: float = 10.0, status: str = PARTNER,
           speed: float = 8.0) -> Draft:
    d = Draft()
    d.candidates.append(Candidate(e, None, status))
    d.accel_mps2 = accel
    _filter(role).apply(_view(speed, e), d)
    return d


@pytest.mark.parametrize("kw", [dict(other_role="leader"), dict(other_role="follower",
                                                                   other_is_game=False),
                                dict(other_role="follower", other_policy="paper")])
def test_the_filter_brakes_for_a_partner_that_does_not_defer(kw):
    e = _enc(CLOSE["d_me"], CLOSE["d_other"], CLOSE["v_other"], **kw)
    d = _apply("leader" if kw.get("other_role") == "follower" else "follower", e)
    assert d.note == "filter" and d.accel_mps2 < 0.0


def test_the_filter_lets_a_deferring_partner_keep_out_of_its_way():
    e = _enc(CLOSE["d_me"], CLOSE["d_other"], CLOSE["v_other"], other_role="follower")
    d = _apply("leader", e)
    assert d.note == "" and d.accel_mps2 == 10.0


def test_a_standing_deadlock_member_is_guarded_as_standing_even_if_it_would_defer():
    """It stands in the ego's way (3 m before its point: its footprint across the ego's path)."""
    e = _enc(8.0, 2.0, 0.0, other_role="follower")
    assert _apply("leader", e, status=PARTNER, speed=8.0).note == ""  # defers: not guarded
    d = _apply("leader", e, status=STANDING, speed=8.0)
    assert d.note == "filter" and d.accel_mps2 < 0.0


def test_the_others_zone_is_the_filters_own_where_paths_meet_obliquely():
    """At 20 degrees the other's zone begins ``footprint_half_m`` before the point, far beyond
    the footprints at a right angle: it must be able to stop before that."""
    angle = math.radians(20)
    v_other = 6.0
    reach, _ = zone_reach_m(L, W, W, angle, None)
    assert reach > (L + W) / 2 + 3.0
    v1 = v_other + A * DT
    need = reach + 2 * OPT.clearance_m + stopping_distance_m(v1, B, DT)
    view = _view(5.0)
    ok = Encounter("b", -50.0, need + 1e-6, v_other, angle, L, W, other_is_game=True,
                   other_policy="safe")
    late = ok._replace(other_distance_m=need - 1e-6)
    assert _clearly_first(view, ok, A, B, DT, OPT)
    assert not _clearly_first(view, late, A, B, DT, OPT)


def test_a_vehicle_the_other_cannot_see_never_counts_on_it():
    """SUMO's loop shows each vehicle only the front approacher of every lane: one behind
    another on its lane is in nobody's look, so nobody guards against it."""
    e = _enc(-20.0, 200.0, 0.0, other_role="follower")
    assert _filter("leader")._defers_to_me(_view(8.0, e), e, A, B)
    hidden = e._replace(ego_seen=False)
    assert not _filter("leader")._defers_to_me(_view(8.0, hidden), hidden, A, B)
    assert not _filter("")._defers_to_me(_view(8.0, hidden), hidden._replace(other_role=""), A, B)


def test_a_vehicle_the_other_cannot_see_counts_on_no_start_delay_of_it():
    """A partner at rest is assumed to start no sooner than ``start_delay_s``, because it guards
    the ego; one that cannot see the ego does not, and may start at once. Somewhere between 6 and
    20 m before the point at 6 m/s, the ego can slip through ahead of a delayed start (the
    partner stands 6 m before the point) but not ahead of a prompt one."""
    found = []
    for d_me in [x / 10 for x in range(60, 200)]:
        seen = _enc(d_me, 6.0, 0.0)
        unseen = seen._replace(ego_seen=False)
        delayed, prompt = _apply("", seen, accel=A, speed=6.0), _apply("", unseen, accel=A,
                                                                        speed=6.0)
        if delayed.note == "" and prompt.note == "filter":
            found.append(d_me)
        # never the other way round: not being seen only takes commands away
        assert not (prompt.note == "" and delayed.note == "filter"), d_me
    assert found, "no distance where the start delay decides"
