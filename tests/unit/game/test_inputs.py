"""What the game refuses, with which message, and what it accepts at the edges of its ranges.

The messages are the user's: a bad ``--param`` or an inconsistent game must say what is wrong in
words (``docs/mutation.md`` lists the mutants these tests were written against).
"""

from __future__ import annotations

import math

import pytest

from gt_plugin.game import GameParams, PairConflict, solve_nash, solve_nash_n, \
    solve_stackelberg, solve_stackelberg_n, VehicleState

WEIGHTS = ("dt_s", "theta_speed", "theta_effort", "theta_collision", "beta", "d_safe_m",
           "v_desired_mps")


@pytest.mark.parametrize("key", WEIGHTS)
@pytest.mark.parametrize("value", [0.0, -0.5, math.inf, math.nan, True, "1"])
def test_every_weight_must_be_a_finite_positive_number(key, value):
    with pytest.raises(ValueError, match=rf"^{key} must be a finite number > 0, got "):
        GameParams(**{key: value})


@pytest.mark.parametrize("key", WEIGHTS)
def test_small_positive_weights_and_integers_are_accepted(key):
    assert getattr(GameParams(**{key: 1e-3}), key) == 1e-3
    assert getattr(GameParams(**{key: 2}), key) == 2  # an int is a number


def test_one_step_horizon_and_one_action_are_a_game():
    p = GameParams(horizon_steps=1, actions_mps2=(0.0,))
    assert solve_nash(VehicleState(1.0, 0.3), VehicleState(1.0, 0.3), p).ego_accel_mps2 == 0.0


@pytest.mark.parametrize("kwargs, message", [
    ({"horizon_steps": 0}, "horizon_steps must be an integer >= 1, got 0"),
    ({"horizon_steps": True}, "horizon_steps must be an integer >= 1, got True"),
    ({"actions_mps2": ()}, "actions_mps2 must hold at least one action"),
    ({"actions_mps2": (0.0, math.inf)}, "actions_mps2 must be finite, got (0.0, inf)"),
    ({"actions_mps2": (0.0, math.nan)}, "actions_mps2 must be finite, got (0.0, nan)"),
    ({"actions_mps2": (1.0, 0.0)}, "actions_mps2 must be strictly ascending, got (1.0, 0.0)"),
    ({"crossing_angle_rad": 0.0}, "crossing_angle_rad must be in (0, pi), got 0.0"),
    ({"crossing_angle_rad": -0.1}, "crossing_angle_rad must be in (0, pi), got -0.1"),
])
def test_bad_values_are_refused_in_words(kwargs, message):
    with pytest.raises(ValueError) as err:
        GameParams(**kwargs)
    assert str(err.value) == message


def test_angles_just_inside_the_open_range_are_accepted():
    for angle in (1e-6, math.pi - 1e-6):
        assert GameParams(crossing_angle_rad=angle).crossing_angle_rad == angle


def test_unknown_override_keys_are_listed():
    with pytest.raises(KeyError) as err:
        GameParams().with_overrides(v_max=1.0, gain=2.0)
    assert err.value.args[0] == "unknown GameParams field(s): gain, v_max"


# --- many-player games ------------------------------------------------------------------------

SOLVERS = [
    lambda s, c: solve_nash_n(s, c, GameParams()),
    lambda s, c: solve_stackelberg_n(s, c, GameParams(), True),
    lambda s, c: solve_stackelberg_n(s, c, GameParams(), False),
]


@pytest.mark.parametrize("solve", SOLVERS)
def test_a_game_without_players_is_refused(solve):
    with pytest.raises(ValueError) as err:
        solve([], [])
    assert str(err.value) == "a game needs at least one player"


@pytest.mark.parametrize("solve", SOLVERS)
@pytest.mark.parametrize("i, j", [(0, 3), (3, 0), (-1, 1), (1, -1), (1, 1), (0, 0)])
def test_a_conflict_must_join_two_players_of_the_game(solve, i, j):
    with pytest.raises(ValueError) as err:
        solve([0.3, 0.3, 0.3], [PairConflict(i, j, 1.0, 1.0, math.pi / 2)])
    assert str(err.value) == f"conflict between players {i} and {j} of a 3-player game"


@pytest.mark.parametrize("solve", SOLVERS)
@pytest.mark.parametrize("second", [(0, 2), (2, 0)])
def test_a_pair_has_one_conflict_however_it_is_written(solve, second):
    first = PairConflict(0, 2, 1.0, 1.0, math.pi / 2)
    twice = PairConflict(*second, 2.0, 2.0, math.pi / 2)
    with pytest.raises(ValueError) as err:
        solve([0.3, 0.3, 0.3], [first, twice])
    assert str(err.value) == "players (0, 2) have two conflicts"
    # three different pairs are a game
    solve([0.3, 0.3, 0.3], [first, PairConflict(0, 1, 1.0, 1.0, 1.0),
                            PairConflict(1, 2, 1.0, 1.0, 1.0)])


GAMES = [
    ([0.3, 0.2], [PairConflict(0, 1, 0.8, 0.7, math.pi / 2)]),
    ([0.3, 0.2, 0.4], [PairConflict(0, 1, 0.8, 0.7, math.pi / 2),
                       PairConflict(1, 2, 0.6, 0.9, 1.0)]),
    ([0.3, 0.2, 0.4, 0.1], [PairConflict(0, 1, 0.8, 0.7, math.pi / 2),
                            PairConflict(0, 3, 0.5, 0.4, 2.0),
                            PairConflict(1, 2, 0.6, 0.9, 1.0)]),
]


@pytest.mark.parametrize("speeds, conflicts", GAMES)
@pytest.mark.parametrize("solve", SOLVERS)
def test_the_solution_names_its_actions_and_says_it_converged(speeds, conflicts, solve):
    sol = solve(speeds, conflicts)
    acts = GameParams().actions_mps2
    assert len(sol.indices) == len(speeds)
    assert sol.actions_mps2 == tuple(acts[k] for k in sol.indices)
    assert all(type(k) is int for k in sol.indices) and type(sol.value) is float
    assert sol.converged is True  # these games settle well within the cap
    assert sol.ego_accel_mps2 == sol.actions_mps2[0]


@pytest.mark.parametrize("d_safe", [0.25, 0.4, 0.9])
@pytest.mark.parametrize("angle", [1.0, math.pi / 2])
def test_two_players_play_their_pairs_own_safety_distance_and_angle(d_safe, angle):
    """The pair's d_safe_m and angle, not the game's, also when the game's is another value."""
    base = GameParams(d_safe_m=0.6)
    own = base.with_overrides(d_safe_m=d_safe, crossing_angle_rad=angle)
    ego, other = VehicleState(0.7, 0.4), VehicleState(0.6, 0.4)
    c = PairConflict(0, 1, 0.7, 0.6, angle, d_safe)
    nash = solve_nash(ego, other, own)
    n = solve_nash_n([0.4, 0.4], [c], base)
    assert (n.indices, n.value) == ((nash.ego_index, nash.other_index), nash.value)
    for leader in (True, False):
        s = solve_stackelberg(ego, other, own, leader)
        sn = solve_stackelberg_n([0.4, 0.4], [c], base, leader)
        assert (sn.indices, sn.value) == ((s.ego_index, s.other_index), s.value)


def test_a_pairs_safety_distance_changes_the_two_player_answer():
    """The premise of the test above: the distances chosen there make a difference."""
    speeds, base = [0.4, 0.4], GameParams(d_safe_m=0.6)
    answers = {solve_nash_n(speeds, [PairConflict(0, 1, 0.7, 0.6, math.pi / 2, d)], base).value
               for d in (0.25, 0.6, 0.9)}
    assert len(answers) == 3
