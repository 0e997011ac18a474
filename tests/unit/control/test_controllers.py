"""The controllers themselves: scripted obstacles, the game controllers' partners beyond
``MAX_PLAYERS``, their roles and their parameters per pair."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.control import (MAX_PLAYERS, ConstantSpeed, ControllerConfig, FastThenBrake, Mutual,
                               NashController, Partner, StackelbergController, build_controller)
from gt_plugin.game import (GameParams, PairConflict, VehicleState, nash_action, solve_nash_n,
                            solve_stackelberg_n, stackelberg_action)

P = GameParams()


def test_constant_speed_holds_its_speed_whatever_happens():
    c = ConstantSpeed()
    near = Partner(0.1, VehicleState(0.1, 0.5), math.pi / 2)
    assert c.decide(VehicleState(0.2, 0.4), [near]) == 0.0
    assert c.with_params(P) is c and c.params is None and c.role == "" and not c.is_game


@settings(max_examples=200)
@given(v0=st.floats(0.05, 1.0), final=st.floats(0.0, 1.0), decel=st.floats(0.1, 3.0),
       brake_at=st.floats(0.2, 2.0), dt=st.sampled_from([0.01, 0.05, 0.1]))
def test_fast_then_brake_cruises_then_lands_on_its_final_speed(v0, final, decel, brake_at, dt):
    """Driven by its own commands (``v <- v + a dt``, ``d <- d - v dt``): 0 until within
    ``brake_distance_m``, then never harder than ``decel_mps2``, down to ``final_speed_mps``
    exactly, where it stays."""
    c = FastThenBrake(brake_at, decel, final, dt)
    d, v = brake_at + 0.5, v0
    while d > brake_at:  # cruising
        assert c.decide(VehicleState(d, v), ()) == 0.0
        d -= v * dt
    for _ in range(int(math.ceil(max(v0 - final, 0.0) / (decel * dt))) + 5):
        a = c.decide(VehicleState(d, v), ())
        assert -decel - 1e-12 <= a <= 0.0
        v += a * dt
        d -= v * dt
    assert math.isclose(v, min(v0, final) if v0 <= final else final, abs_tol=1e-9)


def test_fast_then_brake_refuses_what_it_cannot_do():
    with pytest.raises(ValueError, match="decel_mps2 must be > 0, got 0.0"):
        FastThenBrake(1.0, 0.0)
    with pytest.raises(ValueError, match=r"final_speed_mps must be >= 0, got -0.1"):
        FastThenBrake(1.0, 1.0, -0.1)


def test_the_registry_builds_fast_then_brake_at_the_games_step():
    p = P.with_overrides(dt_s=0.05)
    c = build_controller("fast_then_brake", ControllerConfig(
        p, None, (("brake_distance_m", 1.5), ("decel_mps2", 2.0))))
    assert c == FastThenBrake(1.5, 2.0, 0.0, 0.05)
    c = build_controller("fast_then_brake", ControllerConfig(
        p, None, (("brake_distance_m", 1.5), ("decel_mps2", 2.0), ("final_speed_mps", 0.2))))
    assert c.final_speed_mps == 0.2


def test_the_pair_parameters_are_one_copy_per_geometry():
    c = NashController(P)
    assert c.params_at(P.crossing_angle_rad) is P and c.params_at(P.crossing_angle_rad, None) is P
    assert c.params_at(P.crossing_angle_rad, P.d_safe_m) is P
    q = c.params_at(1.0, 0.6)
    assert (q.crossing_angle_rad, q.d_safe_m) == (1.0, 0.6) and c.params_at(1.0, 0.6) is q
    r = c.params_at(1.0)
    assert (r.crossing_angle_rad, r.d_safe_m) == (1.0, P.d_safe_m) and r is not q
    s = c.params_at(P.crossing_angle_rad, 0.6)
    assert (s.crossing_angle_rad, s.d_safe_m) == (P.crossing_angle_rad, 0.6)
    assert c.with_params(q).params is q and c.with_params(q).name == "nash"


def _partners(n: int) -> list[Partner]:
    """n partners at distinct distances from the ego's conflict points, ids not in that order."""
    out = []
    for k in range(n):
        d_me = 0.5 + 0.13 * ((7 * k) % n)  # distinct distances, ids in another order
        out.append(Partner(d_me, VehicleState(0.6 + 0.05 * k, 0.1 + 0.02 * k),
                           math.pi / 2 - 0.05 * k, f"v{(7 * (n - 1 - k)) % n:02d}"))
    return out


def _expected(follower: bool, me: VehicleState, partners: list[Partner],
              mutual: list[Mutual]) -> float:
    """The module docstring's rule, literally: the ego and its ``MAX_PLAYERS - 1`` nearest
    partners play one game (players by vehicle id, with the mutual conflicts among them); each
    further partner plays the paper's pair game with the ego; the most cautious action wins."""
    nearest = sorted(range(len(partners)), key=lambda k: partners[k].ego_distance_m)
    kept, rest = nearest[:MAX_PLAYERS - 1], nearest[MAX_PLAYERS - 1:]
    order = sorted(kept, key=lambda k: partners[k].vehicle_id)
    slot = {k: n + 1 for n, k in enumerate(order)}
    conflicts = [PairConflict(0, slot[k], partners[k].ego_distance_m, partners[k].state.distance_m,
                              partners[k].crossing_angle_rad) for k in order]
    conflicts += [PairConflict(slot[m.a], slot[m.b], m.d_a_m, m.d_b_m, m.crossing_angle_rad)
                  for m in mutual if m.a in slot and m.b in slot]
    speeds = [me.speed_mps] + [partners[k].state.speed_mps for k in order]
    if follower:
        accel = solve_stackelberg_n(speeds, conflicts, P, False).ego_accel_mps2
    else:
        accel = solve_nash_n(speeds, conflicts, P).ego_accel_mps2
    for k in rest:
        q = partners[k]
        at = P.with_overrides(crossing_angle_rad=q.crossing_angle_rad)
        ego = VehicleState(q.ego_distance_m, me.speed_mps)
        pair = stackelberg_action(ego, q.state, at, False) if follower else \
            nash_action(ego, q.state, at)
        accel = min(accel, pair)
    return accel


def test_beyond_max_players_the_nearest_play_one_game_and_the_rest_pairwise():
    me = VehicleState(0.7, 0.3)
    # (a) a mutual conflict among the players decides; another one, with a partner left out of
    # the game, does not count
    partners = _partners(MAX_PLAYERS + 2)
    mutual = [Mutual(0, 3, 0.4, 0.5, 1.2), Mutual(0, 1, 0.3, 0.3, 1.0)]
    assert _expected(False, me, partners, mutual) != _expected(False, me, partners, [])
    # (b) the nearest partners are harmless, the three further ones are not
    harmless = [Partner(0.30 + 0.02 * k, VehicleState(3.0, 0.0), math.pi / 2, f"h{k}")
                for k in range(MAX_PLAYERS - 1)]
    danger = [Partner(0.45 + 0.05 * k, VehicleState(0.6, 0.4), math.pi / 2, f"d{k}")
              for k in range(3)]
    for group, muts in ((partners, mutual), (danger + harmless, [])):
        for ctrl, follower in ((NashController(P), False),
                               (StackelbergController(P, is_leader=False), True)):
            assert ctrl.decide(me, group, muts, "ego") == _expected(follower, me, group, muts)
    assert _expected(False, me, danger + harmless, []) < NashController(P).decide(me, harmless)


def test_several_partners_play_one_game_in_vehicle_id_order():
    me = VehicleState(0.7, 0.25)
    partners = _partners(3)
    ids = [p.vehicle_id for p in partners]
    assert ids != sorted(ids)
    order = sorted(range(3), key=lambda k: ids[k])
    slot = {k: n + 1 for n, k in enumerate(order)}
    conflicts = [PairConflict(0, slot[k], partners[k].ego_distance_m, partners[k].state.distance_m,
                              partners[k].crossing_angle_rad) for k in order]
    conflicts.append(PairConflict(slot[2], slot[0], 0.2, 0.6, 0.9, 0.5))
    speeds = [me.speed_mps] + [partners[k].state.speed_mps for k in order]
    got = NashController(P).decide(me, partners, [Mutual(2, 0, 0.2, 0.6, 0.9, 0.5)])
    assert got == solve_nash_n(speeds, conflicts, P).ego_accel_mps2


def test_stackelberg_roles_and_who_leads():
    assert StackelbergController(P).role == "leader"
    assert StackelbergController(P, is_leader=False).role == "follower"
    auto = StackelbergController(P, auto=True)
    assert auto.role == "auto"
    me = VehicleState(0.6, 0.2)
    q = Partner(0.6, VehicleState(0.6, 0.2), math.pi / 2, "b")
    lead = stackelberg_action(me, q.state, P, True)
    follow = stackelberg_action(me, q.state, P, False)
    assert lead != follow
    assert auto.decide(me, [q], ego_id="a") == lead  # no right of way known: the lower id leads
    assert auto.decide(me, [q], ego_id="c") == follow
    assert auto.decide(me, [q._replace(ego_leads=False)], ego_id="a") == follow  # right of way
    assert auto.decide(me, [q._replace(ego_leads=True)], ego_id="c") == lead
    # with several partners it leads only if it leads each of them
    qs = [q, q._replace(vehicle_id="d", ego_distance_m=0.8)]
    speeds = [0.2, 0.2, 0.2]
    conflicts = [PairConflict(0, 1, 0.6, 0.6, math.pi / 2),
                 PairConflict(0, 2, 0.8, 0.6, math.pi / 2)]
    for ego_id, leads in (("a", True), ("c", False)):
        assert auto.decide(me, qs, ego_id=ego_id) == \
            solve_stackelberg_n(speeds, conflicts, P, leads).ego_accel_mps2
