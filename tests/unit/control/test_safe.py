"""The ``safe`` policy without SUMO: deadlocks resolve, in a fixed order; junctions stay clear;
the world's drivers are given way by the world's rules."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.control import (EgoView, Encounter, LivenessOptions, NashController, SafeOptions,
                               StackelbergController, Uncertainty, cleared, make_policy)
from gt_plugin.control.safe import _clearly_first
from gt_plugin.control.safety import SafetyOptions
from gt_plugin.data import scenario_path
from gt_plugin.game import GameParams
from gt_plugin.scenario import load_cases
from gt_plugin.stages.ideal import IdealStage
from tests.mutation import examples

P = GameParams()
HW = {c.id: c for c in load_cases(scenario_path("paper_hardware"))}
SIM = {c.id: c for c in load_cases(scenario_path("paper_simulation"))}


@pytest.mark.parametrize("case", [HW["1A"], HW["3A"], HW["3B"], SIM["3"], HW["2B"]],
                         ids=lambda c: c.id)
def test_the_papers_deadlocks_resolve_without_collision(case):
    paper = IdealStage().run_case(case, 0).metrics
    safe = IdealStage("safe").run_case(case, 0).metrics
    assert paper.outcome == "deadlock"
    assert safe.outcome in ("ego_first", "obstacle_first") and not safe.collision
    assert math.isfinite(safe.ego_clear_time_s) and math.isfinite(safe.obstacle_clear_time_s)


@pytest.mark.parametrize("cid", ["1B", "2A", "4A", "4B"])
def test_games_that_resolve_by_themselves_keep_their_order_and_are_not_slower(cid):
    for table in (HW, SIM):
        paper = IdealStage().run_case(table[cid], 0).metrics
        safe = IdealStage("safe").run_case(table[cid], 0).metrics
        assert safe.outcome == paper.outcome and not safe.collision
        first = min(paper.ego_clear_time_s, paper.obstacle_clear_time_s)
        assert min(safe.ego_clear_time_s, safe.obstacle_clear_time_s) <= first + 1e-9


def _enc(oid, d_me, d_other, v_other=0.0, **kw):
    return Encounter(oid, d_me, d_other, v_other, math.pi / 2, 4.0, 2.0, **kw)


def _view(vid, t, speed, *encounters, **kw):
    # SUMO units on the shipped network: 4 m x 2 m cars, 10 world metres per QCar metre
    return EgoView(vid, speed, 4.0, 2.0, 10.0, 10.0, 10.0, tuple(encounters), time_s=t, **kw)


def test_the_order_is_inside_first_then_game_vehicles_then_right_of_way_then_id():
    def first_to_go(me: str, others: dict[str, dict]) -> bool:
        pol = make_policy("safe", NashController(P), SafeOptions(liveness=LivenessOptions(wait_s=1.0)))
        for k in range(30):
            encs = [_enc(o, 6.0, 6.0, **kw) for o, kw in others.items()]
            note = pol.decide(_view(me, k * 0.1, 0.0, *encs)).note
            if note:  # the first rule to act, once the standstill has lasted a second
                return note == "priority"
        raise AssertionError("no deadlock found")

    assert first_to_go("a", {"b": {}})  # ids
    assert not first_to_go("b", {"a": {}})
    assert first_to_go("b", {"a": {"other_major": False}, "c": {}}) is False  # a still sorts first
    assert first_to_go("z", {"a": {"other_is_game": False}})  # game vehicles before the world's
    assert not first_to_go("a", {"b": {"other_inside": True}})  # one inside clears first
    assert first_to_go("z", {"a": {"ego_major": True, "other_major": False}})  # right of way


def test_a_higher_member_that_never_moves_is_not_waited_for_for_ever():
    pol = make_policy("safe", NashController(P), SafeOptions(liveness=LivenessOptions(wait_s=1.0)))
    notes = []
    for k in range(60):
        notes.append(pol.decide(_view("b", k * 0.1, 0.0, _enc("a", 6.0, 6.0))).note)
    assert "yield" in notes and notes[-1] == "priority"


def test_keep_clear_stops_short_of_a_junction_without_room_beyond_it():
    pol = make_policy("safe", NashController(P))
    free = pol.decide(_view("a", 0.0, 2.0))
    blocked = pol.decide(_view("a", 0.1, 2.0, junction_ahead_m=12.0, exit_room_m=1.0))
    room = pol.decide(_view("a", 0.2, 2.0, junction_ahead_m=12.0, exit_room_m=10.0))
    assert blocked.note == "keep clear" and blocked.accel_mps2 < 0 <= free.accel_mps2
    assert room.note == "" and room.accel_mps2 == free.accel_mps2
    too_late = pol.decide(_view("a", 0.3, 8.0, junction_ahead_m=3.0, exit_room_m=1.0))
    assert too_late.note != "keep clear"  # it can no longer stop before the junction


def test_the_worlds_drivers_are_given_way_by_the_worlds_rules():
    pol = make_policy("safe", NashController(P))
    paper = make_policy("paper", NashController(P))
    # a SUMO driver with right of way, arriving before the ego could clear: the ego stops short
    major = _enc("m", 10.0, 12.0, 4.0, other_major=True, ego_major=False, other_is_game=False,
                 other_keeps_rules=True)
    d = pol.decide(_view("a", 0.0, 2.0, major))
    assert d.note == "give way" and d.accel_mps2 < paper.decide(_view("a", 0.0, 2.0, major)
                                                                ).accel_mps2
    # one told to ignore its foes keeps no rule: it stays a player of the game only
    reckless = major._replace(other_keeps_rules=False)
    assert pol.decide(_view("a", 0.0, 2.0, reckless)).note == ""
    # a SUMO driver that must give way to the ego and can still stop: it will, no game with it
    minor = _enc("m", 10.0, 12.0, 2.0, other_major=False, ego_major=True, other_is_game=False,
                 other_keeps_rules=True)
    assert pol.decide(_view("a", 0.0, 2.0, minor)).partners == ()
    late = minor._replace(other_distance_m=4.0, other_speed_mps=8.0)  # too close to stop
    assert pol.decide(_view("a", 0.0, 2.0, late)).partners == ("m",)


def test_cleared_is_symmetric_in_the_footprints():
    v = _view("a", 0.0, 0.0)
    assert cleared(v, _enc("b", -3.01, 5.0)) and not cleared(v, _enc("b", -2.99, 5.0))


def test_stackelberg_followers_in_deadlock_resolve_too():
    pol_a = make_policy("safe", StackelbergController(P, is_leader=False))
    pol_b = make_policy("safe", StackelbergController(P, is_leader=False))
    d_a = d_b = None
    for k in range(15):  # a deadlock after wait_s = 1 s; b's patience with a lasts another 1 s
        t = k * 0.1
        d_a = pol_a.decide(_view("a", t, 0.0, _enc("b", 6.0, 6.0)))
        d_b = pol_b.decide(_view("b", t, 0.0, _enc("a", 6.0, 6.0)))
    assert d_a.note == "priority" and d_b.note == "yield"


@settings(max_examples=300, deadline=None)
@given(d_a=st.floats(2.0, 40.0), d_b=st.floats(2.0, 40.0), v_a=st.floats(0.0, 12.0),
       v_b=st.floats(0.0, 12.0), pos=st.floats(0.0, 1.0), spd=st.floats(0.0, 1.0),
       lat=st.floats(0.0, 0.2), errs=st.lists(st.floats(-1.0, 1.0), min_size=8, max_size=8))
def test_two_cars_never_both_find_themselves_first(d_a, d_b, v_a, v_b, pos, spd, lat, errs):
    """Whatever each one's errors within the bounds, at most one of a pair is first."""
    unc = Uncertainty(pos, spd, pos, spd, lat)

    def view(me, d_me, v_me, other, d_o, v_o, e):
        # its own state within its bounds; the other's report within its bounds and up to lat old
        enc = Encounter(other, d_me + e[0] * pos, d_o + e[1] * pos + abs(e[2]) * v_o * lat,
                        max(v_o + e[3] * spd, 0.0), math.pi / 2, 4.0, 2.0, other_policy="safe")
        return _view(me, 0.0, max(v_me + e[3] * spd, 0.0), enc, uncertainty=unc), enc

    va, ea = view("a", d_a, v_a, "b", d_b, v_b, errs[:4])
    vb, eb = view("b", d_b, v_b, "a", d_a, v_a, errs[4:])
    first_a = _clearly_first(va, ea, 2.6, 4.5, 0.1, SafetyOptions())
    first_b = _clearly_first(vb, eb, 2.6, 4.5, 0.1, SafetyOptions())
    assert not (first_a and first_b)


_CTRL = {"nash": lambda: NashController(P),
         "leader": lambda: StackelbergController(P, is_leader=True),
         "follower": lambda: StackelbergController(P, is_leader=False)}


# a quarter under mutation testing (docs/mutation.md): the full count costs a surviving mutant 16 s
@settings(max_examples=examples(150, 38), deadline=None)
@given(kinds=st.tuples(st.sampled_from(sorted(_CTRL)), st.sampled_from(sorted(_CTRL))),
       d=st.tuples(st.floats(0.6, 2.0), st.floats(0.6, 2.0)),
       v=st.tuples(st.floats(0.0, 0.5), st.floats(0.0, 0.5)))
def test_any_pair_of_safe_cars_crosses_without_collision_or_deadlock(kinds, d, v):
    """Any roles, any start (QCar units: 0.6-2 m out, 0-0.5 m/s): both clear, never touching."""
    from gt_plugin.game import VehicleState
    from gt_plugin.stages.ideal import simulate_pair

    m = simulate_pair(_CTRL[kinds[0]](), _CTRL[kinds[1]](), VehicleState(d[0], v[0]),
                      VehicleState(d[1], v[1]), 25.0, policy="safe").metrics
    assert not m.collision and m.outcome in ("ego_first", "obstacle_first")


def test_zones_are_the_footprints_at_a_right_angle_and_longer_when_oblique():
    from gt_plugin.control.safety import footprint_half_m

    assert math.isclose(footprint_half_m(4.0, 2.0, 2.0, math.pi / 2), 3.0)  # L/2 + W/2
    halves = [footprint_half_m(4.0, 2.0, 2.0, math.radians(a)) for a in (90, 60, 30, 10, 3, 1)]
    assert halves == sorted(halves) and math.isclose(halves[-1], halves[-2], rel_tol=1e-3)
    # (a merge: floored at 3 degrees)
    assert math.isclose(footprint_half_m(4.0, 2.0, 2.0, math.radians(150)),
                        footprint_half_m(4.0, 2.0, 2.0, math.radians(30)))


def test_a_car_standing_in_the_way_is_never_driven_into():
    """The ego goes by the deadlock rule past a car standing short of its path, never into one
    standing across it."""
    from gt_plugin.control.safety import SafetyOptions, filter_command, standing_in_the_way

    clear, across = _enc("b", 10.0, 3.5), _enc("b", 10.0, 2.5)
    v = _view("a", 0.0, 3.0)
    assert not standing_in_the_way(v, clear) and standing_in_the_way(v, across)
    cands = [-10.0, 0.0, 2.5, 10.0]
    go, _ = filter_command(v, 2.5, cands, 0.1, [clear], 10.0, 10.0, SafetyOptions(),
                           frozenset({"b"}))
    assert go == 2.5
    near = _view("a", 0.0, 3.0)._replace(speed_mps=6.0)
    stop, changed = filter_command(near, 2.5, cands, 0.1, [across._replace(ego_distance_m=6.0)],
                                   10.0, 10.0, SafetyOptions(), frozenset({"b"}))
    assert changed and stop <= 0  # it keeps the choice of stopping short of the zone
