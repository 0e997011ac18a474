"""Strong Stackelberg in games from states: a leader ego's followers break exact ties towards the
lower leader cost, and here that decides the game.

Such games need two of a follower's replies to cost exactly the same while splitting that cost
differently between the leader and another player. These were found by a search that drew
dyadic states with saturated collision terms (``test_ties.saturating_params``: each step within
0.7 m adds exactly 2) and chose the collision weight that makes two replies tie exactly; the
states below are its inputs, the expected profiles come from ``reference.py``'s literal
algorithm, and a tie towards another player than the leader is checked to change the answer."""

from __future__ import annotations

import math

import pytest

from gt_plugin.game import (MAX_PASSES, GameParams, PairConflict, reference_stackelberg_n,
                            solve_stackelberg_n)
from gt_plugin.game.reference import _NGame

R = math.pi / 2

GAMES = [  # speeds, conflicts (i, j, d_i, d_j), theta_collision, theta_effort
    ([0.5, 0.5, 1.5, 1.0], [(1, 2, 2.5, 1.5), (0, 3, 0.5, 0.5), (0, 1, -1.0, 1.0),
                            (0, 2, -0.5, 0.5), (2, 3, 1.5, 0.0)], 4.5, 0.5),
    ([1.0, 1.5, 1.0, 0.5], [(0, 2, 0.5, 0.5), (2, 3, 1.0, 1.5), (1, 3, 0.5, 1.5),
                            (1, 2, 0.0, -0.5)], 2.0625, 0.25),
]


def _game(speeds, pairs, th_c, th_e):
    conflicts = [PairConflict(i, j, di, dj, R) for i, j, di, dj in pairs]
    p = GameParams(dt_s=1.0, horizon_steps=2, theta_effort=th_e, theta_collision=th_c,
                   beta=64.0, d_safe_m=1.0, v_desired_mps=1.0, actions_mps2=(-0.5, 0.0, 0.5, 1.0),
                   crossing_angle_rad=R)
    return speeds, conflicts, p


def _leader_with_tie_player(speeds, conflicts, p, tie_player: int) -> tuple[int, ...]:
    """The leader's exhaustive search of ``reference.py`` with the followers' ties broken
    towards ``tie_player`` (0: the leader, the rule)."""
    g = _NGame(speeds, conflicts, p)
    others = list(range(1, g.n_players))
    best_cost, best_u = math.inf, None
    for a in range(len(g.acts)):
        u = list(g.free())
        u[0] = a
        u, _ = g.best_response_dynamics(u, others, tie_player, MAX_PASSES)
        if g.cost(0, a, u) < best_cost:
            best_cost, best_u = g.cost(0, a, u), u
    return tuple(best_u)


@pytest.mark.parametrize("game", GAMES)
def test_a_leader_egos_followers_break_exact_ties_towards_the_leader(game):
    speeds, conflicts, p = _game(*game)
    profile, cost, converged, _ = reference_stackelberg_n(speeds, conflicts, p, True)
    got = solve_stackelberg_n(speeds, conflicts, p, True)
    assert got.indices == profile and got.value == cost and got.converged and converged
    assert _leader_with_tie_player(speeds, conflicts, p, 0) == profile
    assert _leader_with_tie_player(speeds, conflicts, p, 1) != profile  # the premise
