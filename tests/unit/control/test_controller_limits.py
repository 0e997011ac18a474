"""The game controllers at ``MAX_PLAYERS`` partners and beyond, every input of the pair's geometry
varied: the module docstring's rule written out independently and compared on random states.

The rule: with fewer than ``MAX_PLAYERS`` partners everyone plays one game; with ``MAX_PLAYERS``
or more, the ego and its ``MAX_PLAYERS - 1`` nearest partners play one game (players by vehicle
id, the mutual conflicts among them with their own safety distances), each further partner plays
the pair game with the ego, and the most cautious action wins. An ``auto`` Stackelberg ego with
no right of way known leads a partner whose vehicle id sorts after its own."""

from __future__ import annotations

import random

from gt_plugin.control import (MAX_PLAYERS, Mutual, NashController, Partner,
                               StackelbergController)
from gt_plugin.game import (GameParams, PairConflict, VehicleState, nash_action, solve_nash_n,
                            solve_stackelberg_n, stackelberg_action)

P = GameParams()


def _random_case(rng: random.Random, n: int) -> tuple[VehicleState, list[Partner], list[Mutual]]:
    """n partners near enough to matter, own safety distances, ids in another order than their
    distances, and mutual conflicts among the nearest and with the furthest."""
    me = VehicleState(rng.uniform(0.4, 1.0), rng.uniform(0.1, 0.4))
    ids = [f"v{k:02d}" for k in range(n)]
    rng.shuffle(ids)
    partners = [Partner(rng.uniform(0.3, 1.2),
                        VehicleState(rng.uniform(0.3, 1.2), rng.uniform(0.05, 0.45)),
                        rng.uniform(0.6, 2.5), ids[k], rng.choice([None, 0.3, 0.6, 0.9]),
                        None)
                for k in range(n)]
    mutual = []
    pairs = rng.sample([(a, b) for a in range(n) for b in range(a + 1, n)], rng.randint(2, 5))
    for a, b in pairs:  # each pair at most once (a game's rule)
        mutual.append(Mutual(a, b, rng.uniform(0.2, 1.0), rng.uniform(0.2, 1.0),
                             rng.uniform(0.6, 2.5), rng.choice([None, 0.3, 0.9])))
    return me, partners, mutual


def _leads(kind: str, ego_id: str, q: Partner) -> bool:
    if kind == "auto":
        return q.ego_leads if q.ego_leads is not None else ego_id < q.vehicle_id
    return kind == "leader"


def _pair(kind: str, me: VehicleState, q: Partner, ego_id: str) -> float:
    over: dict[str, float] = {"crossing_angle_rad": q.crossing_angle_rad}
    if q.d_safe_m is not None:
        over["d_safe_m"] = q.d_safe_m
    at = P.with_overrides(**over)
    ego = VehicleState(q.ego_distance_m, me.speed_mps)
    if kind == "nash":
        return nash_action(ego, q.state, at)
    return stackelberg_action(ego, q.state, at, _leads(kind, ego_id, q))


def _one_game(kind: str, me: VehicleState, partners: list[Partner], kept: list[int],
              mutual: list[Mutual], ego_id: str) -> float:
    order = sorted(kept, key=lambda k: partners[k].vehicle_id)
    slot = {k: n + 1 for n, k in enumerate(order)}
    conflicts = [PairConflict(0, slot[k], partners[k].ego_distance_m, partners[k].state.distance_m,
                              partners[k].crossing_angle_rad, partners[k].d_safe_m)
                 for k in order]
    conflicts += [PairConflict(slot[m.a], slot[m.b], m.d_a_m, m.d_b_m, m.crossing_angle_rad,
                               m.d_safe_m) for m in mutual if m.a in slot and m.b in slot]
    speeds = [me.speed_mps] + [partners[k].state.speed_mps for k in order]
    if kind == "nash":
        return solve_nash_n(speeds, conflicts, P).ego_accel_mps2
    leads = all(_leads(kind, ego_id, partners[k]) for k in kept)
    return solve_stackelberg_n(speeds, conflicts, P, leads).ego_accel_mps2


def _expected(kind: str, me: VehicleState, partners: list[Partner], mutual: list[Mutual],
              ego_id: str) -> float:
    """The module docstring's rule, literally (see this module's docstring)."""
    if len(partners) < MAX_PLAYERS:
        return _one_game(kind, me, partners, list(range(len(partners))), mutual, ego_id)
    nearest = sorted(range(len(partners)), key=lambda k: (partners[k].ego_distance_m, k))
    accel = _one_game(kind, me, partners, nearest[:MAX_PLAYERS - 1], mutual, ego_id)
    for k in nearest[MAX_PLAYERS - 1:]:
        accel = min(accel, _pair(kind, me, partners[k], ego_id))
    return accel


def _controller(kind: str) -> NashController | StackelbergController:
    if kind == "nash":
        return NashController(P)
    return StackelbergController(P, is_leader=kind == "leader", auto=kind == "auto")


def test_at_and_beyond_max_players_the_rule_holds_on_random_states():
    """At exactly ``MAX_PLAYERS`` partners (the boundary of "one game for everyone") and one
    beyond, for the Nash, follower and ``auto`` controllers: the controller's action is the
    rule's, case after case. And the cases are ones where each part of the rule matters (everyone
    in one game, the last kept partner also in a pair game, the mutual conflicts' own safety
    distances), else the comparison could not tell a wrong rule."""
    rng = random.Random(19)
    mattered = {"everyone in one game": 0, "the last kept one also paired": 0,
                "mutual safety distances": 0}
    ego_id = "v05"  # mid-way among the ids: an auto ego leads some partners and follows others
    for kind in ("nash", "follower", "auto"):
        for n in (MAX_PLAYERS, MAX_PLAYERS + 1):
            for _ in range(100):
                me, partners, mutual = _random_case(rng, n)
                want = _expected(kind, me, partners, mutual, ego_id)
                assert _controller(kind).decide(me, partners, mutual, ego_id) == want
                nearest = sorted(range(n), key=lambda k: (partners[k].ego_distance_m, k))
                if n == MAX_PLAYERS:
                    everyone = _one_game(kind, me, partners, nearest, mutual, ego_id)
                    mattered["everyone in one game"] += everyone != want
                last_kept = partners[nearest[MAX_PLAYERS - 2]]
                mattered["the last kept one also paired"] += \
                    _pair(kind, me, last_kept, ego_id) < want
                plain = [m._replace(d_safe_m=None) for m in mutual]
                mattered["mutual safety distances"] += \
                    _expected(kind, me, partners, plain, ego_id) != want
    assert all(v > 0 for v in mattered.values()), mattered


def test_an_auto_ego_beyond_max_players_leads_by_vehicle_id_where_no_right_of_way_is_known():
    """The ego's id decides its role in the game and in the pair games beyond it."""
    rng = random.Random(7)
    differs = 0
    for _ in range(8):
        me, partners, mutual = _random_case(rng, MAX_PLAYERS + 1)
        got = {ego_id: _controller("auto").decide(me, partners, mutual, ego_id)
               for ego_id in ("a", "v04", "z")}
        for ego_id, accel in got.items():
            assert accel == _expected("auto", me, partners, mutual, ego_id)
        differs += len(set(got.values())) > 1
    assert differs > 0
