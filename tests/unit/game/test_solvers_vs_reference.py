"""The compiled solvers return the literal Algorithms' actions (hypothesis, thousands of states)."""

from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.game import (GameParams, VehicleState, nash_action, reference_nash, reference_stackelberg,
                            solve_nash, solve_stackelberg, stackelberg_action)
from gt_plugin.game.model import player_cost
from tests.mutation import examples
from tests.unit.strategies import params, states

# 2,500 examples of the paper's own game; a tenth under mutation testing (docs/mutation.md), where
# the kernels run as plain Python and the full count costs a surviving mutant a quarter of an hour.
DEFAULT_GAME_EXAMPLES = examples(2500, 250)

# The kernels use the same libm tanh in the same order as the reference: actions and values must
# agree exactly, ties included.


@settings(max_examples=DEFAULT_GAME_EXAMPLES)
@given(states, states)
def test_nash_matches_reference_default_game(ego, other):
    _check_nash(ego, other, GameParams())


@settings(max_examples=1000)
@given(params(), states, states)
def test_nash_matches_reference_random_games(p, ego, other):
    _check_nash(ego, other, p)


@settings(max_examples=DEFAULT_GAME_EXAMPLES)
@given(states, states, st.booleans())
def test_stackelberg_matches_reference_default_game(ego, other, leader):
    _check_stackelberg(ego, other, GameParams(), leader)


@settings(max_examples=1000)
@given(params(), states, states, st.booleans())
def test_stackelberg_matches_reference_random_games(p, ego, other, leader):
    _check_stackelberg(ego, other, p, leader)


def _check_nash(ego, other, p):
    fast, ref = solve_nash(ego, other, p), reference_nash(ego, other, p)
    assert nash_action(ego, other, p) == fast.ego_accel_mps2
    assert fast == ref


def _check_stackelberg(ego, other, p, leader):
    fast, ref = solve_stackelberg(ego, other, p, leader), reference_stackelberg(ego, other, p, leader)
    assert stackelberg_action(ego, other, p, leader) == fast.ego_accel_mps2
    assert fast == ref


def test_follower_tie_found_in_review_goes_to_the_lower_leader_cost():
    # An exact follower tie (indices 3 and 4): the strong equilibrium takes the one with the lower
    # leader cost. A penalty evaluated 1 ulp differently once broke it.
    ego = VehicleState(0.8554671286239073, 0.5039882062527606)
    other = VehicleState(0.34920614863168087, 0.5436506108095116)
    _check_stackelberg(ego, other, GameParams(), True)


@settings(max_examples=300)
@given(params(), states, states, st.booleans())
def test_stackelberg_is_a_strong_equilibrium(p, ego, other, leader):
    """The follower best-responds; no other leader action does better against its own best reply."""
    sol = solve_stackelberg(ego, other, p, leader)
    l_state, f_state = (ego, other) if leader else (other, ego)
    u_l, u_f = ((sol.ego_accel_mps2, sol.other_accel_mps2) if leader
                else (sol.other_accel_mps2, sol.ego_accel_mps2))
    acts = p.actions_mps2

    def br_cost(ul: float) -> float:
        jf = [player_cost(f_state, w, l_state, ul, p) for w in acts]
        best = min(jf)
        return min(player_cost(l_state, ul, f_state, w, p)
                   for w, c in zip(acts, jf) if c <= best + 1e-12 * max(1.0, abs(best)))

    jf_sel = player_cost(f_state, u_f, l_state, u_l, p)
    assert all(jf_sel <= player_cost(f_state, w, l_state, u_l, p) + 1e-9 for w in acts)
    jl_sel = player_cost(l_state, u_l, f_state, u_f, p)
    assert all(jl_sel <= br_cost(w) + 1e-9 for w in acts)
