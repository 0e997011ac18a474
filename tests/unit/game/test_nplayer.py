"""Many-player games against exhaustive search on the literal potential (hypothesis)."""

from __future__ import annotations

import itertools
import math

from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.game import (GameParams, PairConflict, VehicleState, reference_nash_n,
                            reference_player_cost_n, reference_potential_n,
                            reference_stackelberg_n, solve_nash, solve_nash_n, solve_stackelberg,
                            solve_stackelberg_n)

SMALL = GameParams(actions_mps2=(-1.0, 0.0, 1.0))
TOL = 1e-9  # the literal cost adds the weighted pair terms one by one: an ulp apart at most


@st.composite
def games(draw, n_min: int = 3, n_max: int = 4):
    n = draw(st.integers(n_min, n_max))
    speeds = [draw(st.floats(0.0, 0.6)) for _ in range(n)]
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    chosen = draw(st.lists(st.sampled_from(pairs), min_size=1, unique=True))
    conflicts = [PairConflict(i, j, draw(st.floats(-0.3, 1.5)), draw(st.floats(-0.3, 1.5)),
                              draw(st.floats(0.3, math.pi - 0.3)),
                              draw(st.one_of(st.none(), st.floats(0.2, 0.6))))
                 for i, j in sorted(chosen)]
    return speeds, conflicts


def _cost(i, speeds, conflicts, profile):
    return reference_player_cost_n(i, speeds, conflicts, SMALL, list(profile))


def _is_equilibrium(speeds, conflicts, profile, players) -> bool:
    for i in players:
        here = _cost(i, speeds, conflicts, profile)
        for a in range(len(SMALL.actions_mps2)):
            dev = list(profile)
            dev[i] = a
            if _cost(i, speeds, conflicts, dev) < here - TOL * max(1.0, abs(here)):
                return False
    return True


@settings(max_examples=150)
@given(games())
def test_nash_n_returns_a_pure_equilibrium_found_by_exhaustive_search(game):
    speeds, conflicts = game
    sol = solve_nash_n(speeds, conflicts, SMALL)
    assert sol.converged
    # the potential it reports is the literal potential at its profile, exactly
    assert sol.value == reference_potential_n(speeds, conflicts, SMALL, list(sol.indices))
    # every pure equilibrium, by exhaustive search over all n^N profiles
    n_act = len(SMALL.actions_mps2)
    equilibria = [prof for prof in itertools.product(range(n_act), repeat=len(speeds))
                  if _is_equilibrium(speeds, conflicts, prof, range(len(speeds)))]
    assert equilibria  # a finite potential game has one (its global minimiser)
    assert sol.indices in equilibria
    # no equilibrium has a lower potential than the global minimum, which is one of them
    best = min(itertools.product(range(n_act), repeat=len(speeds)),
               key=lambda prof: reference_potential_n(speeds, conflicts, SMALL, list(prof)))
    assert best in equilibria


@st.composite
def small_params(draw) -> GameParams:
    """Random but valid games with 2-4 actions (exhaustive search over 4 players stays cheap)."""
    n = draw(st.integers(2, 4))
    lo = draw(st.floats(-2.0, -0.25))
    hi = draw(st.floats(0.25, 2.0))
    return GameParams(theta_effort=draw(st.floats(0.05, 5.0)),
                      theta_collision=draw(st.floats(0.5, 50.0)),
                      beta=draw(st.floats(2.0, 40.0)), d_safe_m=draw(st.floats(0.1, 0.8)),
                      v_desired_mps=draw(st.floats(0.2, 0.8)),
                      actions_mps2=tuple(lo + (hi - lo) * k / (n - 1) for k in range(n)))


def _profiles(n_act: int, n_players: int):
    return itertools.product(range(n_act), repeat=n_players)


def _no_better_deviation(i, speeds, conflicts, params, profile) -> bool:
    """Player i cannot lower its literal cost by any other action (others fixed)."""
    here = reference_player_cost_n(i, speeds, conflicts, params, list(profile))
    for a in range(len(params.actions_mps2)):
        dev = list(profile)
        dev[i] = a
        if reference_player_cost_n(i, speeds, conflicts, params, dev) < here - TOL * max(
                1.0, abs(here)):
            return False
    return True


@settings(max_examples=120)
@given(games(), small_params())
def test_nash_n_on_random_parameters_is_the_literal_dynamics_and_an_equilibrium(game, p):
    speeds, conflicts = game
    sol = solve_nash_n(speeds, conflicts, p)
    ref, value, ok = reference_nash_n(speeds, conflicts, p)
    assert sol.indices == ref and sol.converged == ok and sol.value == value
    if ok:  # exhaustive: no player of the whole game gains by deviating alone
        assert all(_no_better_deviation(i, speeds, conflicts, p, sol.indices)
                   for i in range(len(speeds)))


@settings(max_examples=120)
@given(games(), small_params())
def test_stackelberg_n_leader_ego_takes_its_best_action_of_all(game, p):
    """The leader's choice against exhaustive search over its actions, the followers' reply to
    each one reaching their equilibrium."""
    speeds, conflicts = game
    sol = solve_stackelberg_n(speeds, conflicts, p, True)
    ref, cost, ok, costs = reference_stackelberg_n(speeds, conflicts, p, True)
    assert sol.indices == ref and math.isclose(sol.value, cost, rel_tol=TOL, abs_tol=TOL)
    # exhaustive over the leader's actions: none costs it less, with the followers' reply to it
    assert sol.value <= min(costs) + TOL * max(1.0, abs(min(costs)))
    assert sol.indices[0] == costs.index(min(costs))  # the first of the cheapest
    if ok:  # given the leader's action the followers stand at an equilibrium of their game
        assert all(_no_better_deviation(i, speeds, conflicts, p, sol.indices)
                   for i in range(1, len(speeds)))


@settings(max_examples=120)
@given(games(), small_params())
def test_stackelberg_n_follower_ego_replies_best_to_leaders_who_anticipate_it(game, p):
    speeds, conflicts = game
    sol = solve_stackelberg_n(speeds, conflicts, p, False)
    ref, cost, ok, _ = reference_stackelberg_n(speeds, conflicts, p, False)
    assert sol.indices == ref and math.isclose(sol.value, cost, rel_tol=TOL, abs_tol=TOL)
    assert _no_better_deviation(0, speeds, conflicts, p, sol.indices)
    if not ok:
        return
    n_act = len(p.actions_mps2)
    # exhaustive over each leader's deviations, the ego replying best to each
    for i in range(1, len(speeds)):
        here = reference_player_cost_n(i, speeds, conflicts, p, list(sol.indices))
        for a in range(n_act):
            if a == sol.indices[i]:
                continue
            dev = list(sol.indices)
            dev[i] = a
            dev[0] = min(range(n_act), key=lambda b: (
                reference_player_cost_n(0, speeds, conflicts, p, [b] + dev[1:]), b))
            assert reference_player_cost_n(i, speeds, conflicts, p, dev) >= here - 1e-6 * max(
                1.0, abs(here))


@settings(max_examples=300)
@given(st.floats(-0.5, 2.5), st.floats(0.0, 0.8), st.floats(-0.5, 2.5), st.floats(0.0, 0.8),
       st.floats(0.3, math.pi - 0.3), st.booleans(), st.booleans())
def test_two_players_are_algorithms_1_and_2_bit_for_bit(d1, v1, d2, v2, angle, leader, swap):
    p = GameParams()
    pp = p.with_overrides(crossing_angle_rad=angle)
    ego, other = VehicleState(d1, v1), VehicleState(d2, v2)
    # the pair may be given either way round
    c = PairConflict(1, 0, d2, d1, angle) if swap else PairConflict(0, 1, d1, d2, angle)
    n = solve_nash_n([v1, v2], [c], p)
    ref = solve_nash(ego, other, pp)
    assert n.indices == (ref.ego_index, ref.other_index) and n.value == ref.value
    s = solve_stackelberg_n([v1, v2], [c], p, leader)
    ref_s = solve_stackelberg(ego, other, pp, leader)
    assert s.indices == (ref_s.ego_index, ref_s.other_index) and s.value == ref_s.value


def test_players_without_a_conflict_drive_alone():
    speeds = [0.2, 0.2, 0.0]
    alone = solve_nash_n([0.2], [], GameParams())
    sol = solve_nash_n(speeds, [PairConflict(0, 1, 5.0, 5.0, math.pi / 2)], GameParams())
    assert sol.indices[2] == solve_nash_n([0.0], [], GameParams()).indices[0]
    assert sol.indices[0] == alone.indices[0]  # 5 m apart: nothing to negotiate


def test_the_pass_cap_falls_back_to_the_lowest_potential_visited():
    speeds = [0.3, 0.3, 0.3, 0.3]
    conflicts = [PairConflict(i, j, 0.6, 0.6, math.pi / 2) for i in range(4)
                 for j in range(i + 1, 4)]
    full = solve_nash_n(speeds, conflicts, GameParams())
    capped = solve_nash_n(speeds, conflicts, GameParams(), max_passes=1)
    assert full.converged and not capped.converged  # four cars at once take more than a pass
    assert capped.value == reference_potential_n(speeds, conflicts, GameParams(),
                                                 list(capped.indices))
    free = solve_nash_n(speeds, [], GameParams())  # everybody's own-cost optimum: the start
    assert capped.value <= reference_potential_n(speeds, conflicts, GameParams(),
                                                 list(free.indices))


@settings(max_examples=150)
@given(games(), small_params(), st.integers(1, 2), st.booleans())
def test_stackelberg_n_under_a_pass_cap_is_the_literal_hierarchy(game, p, cap, leader):
    """With one or two passes allowed (often too few), the same profile, cost and convergence
    flag as the literal hierarchy under the same cap."""
    speeds, conflicts = game
    sol = solve_stackelberg_n(speeds, conflicts, p, leader, max_passes=cap)
    ref, cost, ok, _ = reference_stackelberg_n(speeds, conflicts, p, leader, max_passes=cap)
    assert sol.indices == ref and sol.converged == ok
    assert math.isclose(sol.value, cost, rel_tol=TOL, abs_tol=TOL)


def test_some_games_need_more_than_a_pass():
    """The premise of the test above: the cap binds in some of its games, for either role."""
    speeds = [0.3, 0.3, 0.3, 0.3]
    conflicts = [PairConflict(i, j, 0.6, 0.6, math.pi / 2) for i in range(4)
                 for j in range(i + 1, 4)]
    for leader in (True, False):
        assert solve_stackelberg_n(speeds, conflicts, GameParams(), leader).converged
        capped = solve_stackelberg_n(speeds, conflicts, GameParams(), leader, max_passes=1)
        assert not capped.converged
        assert not reference_stackelberg_n(speeds, conflicts, GameParams(), leader, 1)[2]
