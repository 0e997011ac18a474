"""The weighted potential is exact; the printed (unweighted) one is not; its minimiser is a PNE."""

import itertools

from hypothesis import given, settings

from gt_plugin.game import GameParams, VehicleState, reference_nash, solve_nash
from gt_plugin.game.model import collision_cost, own_cost, player_cost, potential, predict
from tests.unit.strategies import params, states


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-9 * max(1.0, abs(a), abs(b))


@settings(max_examples=200)
@given(params(), states, states)
def test_weighted_potential_is_exact_for_every_unilateral_deviation(p, s1, s2):
    acts = p.actions_mps2
    for u1, u2, w in itertools.product(acts, acts, acts):
        df = potential(s1, w, s2, u2, p) - potential(s1, u1, s2, u2, p)
        dj = player_cost(s1, w, s2, u2, p) - player_cost(s1, u1, s2, u2, p)
        assert _close(df, dj)
        df2 = potential(s1, u1, s2, w, p) - potential(s1, u1, s2, u2, p)
        dj2 = player_cost(s2, w, s1, u1, p) - player_cost(s2, u2, s1, u1, p)
        assert _close(df2, dj2)


def test_printed_unweighted_potential_is_not_exact_when_weights_differ():
    p = GameParams(theta_effort=0.5, theta_collision=5.0)
    s1, s2 = VehicleState(0.8, 0.3), VehicleState(0.7, 0.2)

    def printed(u1: float, u2: float) -> float:
        t1, t2 = predict(s1, u1, p), predict(s2, u2, p)
        q = GameParams(theta_speed=1.0, theta_effort=1.0, theta_collision=1.0)
        return own_cost(t1, u1, q) + own_cost(t2, u2, q) + collision_cost(t1, t2, p)

    acts = p.actions_mps2
    mismatches = sum(
        not _close(printed(w, u2) - printed(u1, u2),
                   player_cost(s1, w, s2, u2, p) - player_cost(s1, u1, s2, u2, p))
        for u1, u2, w in itertools.product(acts, acts, acts) if w != u1)
    assert mismatches > 0


@settings(max_examples=300)
@given(params(), states, states)
def test_potential_minimiser_is_a_pure_nash_equilibrium(p, s1, s2):
    sol = solve_nash(s1, s2, p)
    u1, u2 = sol.ego_accel_mps2, sol.other_accel_mps2
    j1 = player_cost(s1, u1, s2, u2, p)
    j2 = player_cost(s2, u2, s1, u1, p)
    for w in p.actions_mps2:
        assert player_cost(s1, w, s2, u2, p) >= j1 - 1e-9 * max(1.0, abs(j1))
        assert player_cost(s2, w, s1, u1, p) >= j2 - 1e-9 * max(1.0, abs(j2))


def test_in_symmetric_states_the_ego_always_takes_the_yielding_side():
    # The paper's 1A deadlock: where F(go, yield) == F(yield, go), the first minimiser in
    # (ego outer, other inner) order gives the ego the lower acceleration, and so it does for both
    # cars when each solves with itself as ego.
    p = GameParams()
    asymmetric = 0
    for d10 in range(0, 21):
        for v10 in range(0, 9):
            s = VehicleState(d10 / 10, v10 / 10)
            sol = solve_nash(s, s, p)
            ref = reference_nash(s, s, p)
            assert (sol.ego_index, sol.other_index) == (ref.ego_index, ref.other_index)
            if sol.ego_index != sol.other_index:
                asymmetric += 1
                assert sol.ego_accel_mps2 < sol.other_accel_mps2
                assert potential(s, sol.ego_accel_mps2, s, sol.other_accel_mps2, p) == \
                    potential(s, sol.other_accel_mps2, s, sol.ego_accel_mps2, p)
    assert asymmetric > 0
