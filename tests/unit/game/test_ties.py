"""Games where costs tie exactly, and games the strategies of the other tests do not pose.

Dyadic games (dt, speeds, distances and actions multiples of 1/2, v_desired = 1, few steps):
every prediction is exact in binary floating point, so own costs tie exactly (an own cost is a
quadratic in the action, symmetric about its minimum) and collision terms are exactly 0 (far
apart) or exactly 1 (tanh(0) + 1, at the safety distance). There the tie-breaking rules decide,
and the compiled solvers must break every tie as the literal algorithms do (``reference.py``,
the module docstrings: the first action in ``actions_mps2`` among equal costs, the ego or the
leader in the outer loop; a follower's equal replies towards the lower leader cost).
"""

from __future__ import annotations

import inspect
import math

from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.game import (MAX_PASSES, GameParams, PairConflict, VehicleState, free_action,
                            reference_nash, reference_nash_n, reference_stackelberg,
                            reference_stackelberg_n, solve_nash, solve_nash_n, solve_stackelberg,
                            solve_stackelberg_n)
from gt_plugin.game.model import own_cost, predict

halves = st.integers(-2, 6).map(lambda k: k / 2)
half_speeds = st.integers(0, 3).map(lambda k: k / 2)
ANGLES = (math.pi / 2, math.pi / 3, 2 * math.pi / 3)


@st.composite
def dyadic_params(draw: st.DrawFn) -> GameParams:
    return GameParams(
        dt_s=draw(st.sampled_from([0.5, 1.0])), horizon_steps=draw(st.integers(1, 3)),
        theta_effort=draw(st.sampled_from([0.25, 0.5, 1.0])),
        theta_collision=draw(st.sampled_from([0.5, 1.0, 2.0])),
        beta=draw(st.sampled_from([1.0, 2.0, 4.0])), d_safe_m=draw(st.sampled_from([0.5, 1.0])),
        v_desired_mps=1.0,
        actions_mps2=draw(st.sampled_from([(-1.0, -0.5, 0.0, 0.5, 1.0), (-0.5, 0.0, 0.5, 1.0),
                                           (-1.0, 0.0, 1.0), (-0.5, 0.5)])),
        crossing_angle_rad=draw(st.sampled_from(ANGLES)))


@st.composite
def dyadic_games(draw: st.DrawFn, angles: tuple[float, ...] = ANGLES,
                 d_safes: tuple[float | None, ...] = (None, 0.5, 1.0),
                 min_pairs: int = 1) -> tuple[list[float], list[PairConflict]]:
    """3-4 players; each conflict written either way round (``PairConflict(i, j, ...)`` or
    ``(j, i, ...)``, the same conflict)."""
    n = draw(st.integers(3, 4))
    speeds = [draw(half_speeds) for _ in range(n)]
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    chosen = draw(st.lists(st.sampled_from(pairs), min_size=min_pairs, unique=True))
    conflicts = []
    for i, j in sorted(chosen):
        c = PairConflict(i, j, draw(halves), draw(halves), draw(st.sampled_from(angles)),
                         draw(st.sampled_from(d_safes)))
        conflicts.append(_flipped(c) if draw(st.booleans()) else c)
    return speeds, conflicts


def _flipped(c: PairConflict) -> PairConflict:
    return PairConflict(c.j, c.i, c.d_j_m, c.d_i_m, c.crossing_angle_rad, c.d_safe_m)


def test_dyadic_games_do_tie():
    """The premise: in such a game two actions' own costs are exactly equal."""
    p = GameParams(dt_s=1.0, horizon_steps=1, v_desired_mps=1.0,
                   actions_mps2=(-0.5, 0.0, 0.5, 1.0))
    own = [own_cost(predict(VehicleState(0.0, 0.5), u, p), u, p) for u in p.actions_mps2]
    assert own == [1.25, 0.25, 0.25, 1.25]
    # the free action is the first of the two cheapest
    assert free_action(VehicleState(0.0, 0.5), p) == 0.0
    # both players far apart, each with the same tie: the first joint minimiser, (0.0, 0.0)
    sol = solve_nash(VehicleState(9.0, 0.5), VehicleState(9.0, 0.5), p)
    assert (sol.ego_index, sol.other_index) == (1, 1)


@settings(max_examples=500)
@given(dyadic_params(), halves, half_speeds)
def test_the_free_action_is_the_first_of_the_cheapest(p, d, v):
    own = [own_cost(predict(VehicleState(d, v), u, p), u, p) for u in p.actions_mps2]
    assert free_action(VehicleState(d, v), p) == p.actions_mps2[own.index(min(own))]


@settings(max_examples=500)
@given(dyadic_params(), halves, half_speeds, halves, half_speeds, st.booleans())
def test_two_player_ties_are_broken_as_the_literal_algorithms_break_them(p, d1, v1, d2, v2, lead):
    _assert_two_players_literal(p, d1, v1, d2, v2, lead)


def _assert_two_players_literal(p: GameParams, d1: float, v1: float, d2: float, v2: float,
                                lead: bool) -> None:
    ego, other = VehicleState(d1, v1), VehicleState(d2, v2)
    assert solve_nash(ego, other, p) == reference_nash(ego, other, p)
    assert solve_stackelberg(ego, other, p, lead) == reference_stackelberg(ego, other, p, lead)


@settings(max_examples=300)
@given(dyadic_games(), dyadic_params(), st.sampled_from([1, 2, MAX_PASSES]))
def test_many_player_ties_are_broken_as_the_literal_dynamics_break_them(game, p, cap):
    """Under a pass cap too: its fallback (the visited profile of lowest potential) ties."""
    _assert_many_players_literal(*game, p, cap)


def _assert_many_players_literal(speeds: list[float], conflicts: list[PairConflict],
                                 p: GameParams, cap: int) -> None:
    """Nash and both Stackelberg roles: the literal dynamics' profile, value and convergence
    (the ego's Stackelberg cost summed in another order: equal to 1e-12)."""
    sol = solve_nash_n(speeds, conflicts, p, cap)
    assert (sol.indices, sol.value, sol.converged) == reference_nash_n(speeds, conflicts, p, cap)
    for leader in (True, False):
        sol = solve_stackelberg_n(speeds, conflicts, p, leader, cap)
        ref, cost, ok, _ = reference_stackelberg_n(speeds, conflicts, p, leader, cap)
        assert (sol.indices, sol.converged) == (ref, ok)
        assert math.isclose(sol.value, cost, rel_tol=1e-12, abs_tol=1e-12)


@settings(max_examples=200)
@given(dyadic_games(), dyadic_params())
def test_a_conflict_is_the_same_written_either_way_round(game, p):
    speeds, conflicts = game
    turned = [_flipped(c) for c in conflicts]
    assert solve_nash_n(speeds, turned, p) == solve_nash_n(speeds, conflicts, p)
    for leader in (True, False):
        assert solve_stackelberg_n(speeds, turned, p, leader) == \
            solve_stackelberg_n(speeds, conflicts, p, leader)


FAST = GameParams(dt_s=0.25, horizon_steps=2, theta_effort=0.01, v_desired_mps=0.5,
                  actions_mps2=(-4.0, -3.0, -2.0, -1.0, 0.0, 1.0))


def test_a_fast_vehicles_own_cost_may_rise_and_fall_again_and_every_action_is_searched():
    """At 1.5 m/s (three times the desired speed) braking hardest stops the car within the
    horizon: the own cost over the actions falls, rises, falls again. Alone (every other player
    out of reach) each player takes its cheapest action, wherever it lies."""
    own = [own_cost(predict(VehicleState(0.0, 1.5), u, FAST), u, FAST) for u in FAST.actions_mps2]
    best = own.index(min(own))
    assert best == 2 and own[0] < own[1]  # not unimodal: a search that stops at a rise misses it
    speeds = [1.5, 1.5, 0.2]
    far = [PairConflict(0, 1, 40.0, 40.0, math.pi / 2), PairConflict(0, 2, 40.0, -40.0, 1.0)]
    alone = [min(range(len(own)), key=lambda a, v=v: (own_cost(predict(VehicleState(0.0, v),
             FAST.actions_mps2[a], FAST), FAST.actions_mps2[a], FAST), a)) for v in speeds]
    assert solve_nash_n(speeds, far, FAST).indices == tuple(alone)
    for leader in (True, False):
        sol = solve_stackelberg_n(speeds, far, FAST, leader)
        assert sol.indices == tuple(alone) and sol.converged
        assert sol.indices == reference_stackelberg_n(speeds, far, FAST, leader)[0]


def test_the_literal_dynamics_stop_where_the_solvers_do():
    """The oracle's pass cap is the solvers' (a game that needs more passes is otherwise told
    apart only after 50 of them)."""
    for f in (reference_nash_n, reference_stackelberg_n):
        assert inspect.signature(f).parameters["max_passes"].default == MAX_PASSES


@st.composite
def saturating_params(draw: st.DrawFn) -> GameParams:
    """Dyadic games whose collision terms are exact integers too: beta * d_safe = 64, so a
    pair nearer than 0.7 m (tanh saturated to 1.0) adds exactly 2 a step and one farther than
    1.36 m exactly 0. Then a player's equal costs can split differently between its partners
    (2 + 0 against 0 + 2), and the strong Stackelberg tie-breaks decide between them."""
    return GameParams(
        dt_s=1.0, horizon_steps=draw(st.integers(1, 3)),
        theta_effort=draw(st.sampled_from([0.25, 0.5, 1.0])),
        theta_collision=draw(st.sampled_from([0.125, 0.25, 0.5])), beta=64.0, d_safe_m=1.0,
        v_desired_mps=1.0,
        actions_mps2=draw(st.sampled_from([(-0.5, 0.0, 0.5, 1.0), (-1.0, -0.5, 0.0, 0.5, 1.0),
                                           (-0.5, 0.5)])),
        crossing_angle_rad=math.pi / 2)


@settings(max_examples=400)
@given(dyadic_games(angles=(math.pi / 2,), d_safes=(None,), min_pairs=2), saturating_params(),
       st.sampled_from([1, 2, MAX_PASSES]))
def test_ties_split_between_partners_are_broken_as_the_literal_dynamics_break_them(game, p, cap):
    _assert_many_players_literal(*game, p, cap)


def test_saturated_terms_are_exact():
    """The premise: 0.5 m apart the term is exactly 2, 1.5 m apart exactly 0."""
    p = GameParams(dt_s=1.0, horizon_steps=1, beta=64.0, d_safe_m=1.0, v_desired_mps=1.0)
    assert math.tanh(p.beta * (p.d_safe_m - 0.5)) + 1.0 == 2.0
    assert p.collision_range_m() < 1.5


@settings(max_examples=600)
@given(saturating_params(), halves, half_speeds, halves, half_speeds, st.booleans())
def test_two_player_ties_with_exact_collision_terms_are_broken_as_the_literal_algorithms_do(
        p, d1, v1, d2, v2, lead):
    """A follower's equal costs may now split differently between own cost and collision, so
    its equal replies differ in the leader's cost: the strong Stackelberg tie-break decides."""
    _assert_two_players_literal(p, d1, v1, d2, v2, lead)
