"""The many-player tie rules on games given as cost tables, so that ties are the rule, not luck.

Games built from states almost never tie exactly (``test_ties.py`` finds none where the strong
Stackelberg rule decides: equal costs must also split differently between partners). Here each
game is its own costs and collision terms, small dyadic numbers, handed both to the compiled
kernels of ``nplayer.py`` (the collision table filled in: nothing left to compute from
trajectories) and to the literal algorithms of ``reference.py`` (its game built from the same
tables): best-response dynamics with and without a tie player and at the pass cap, the follower
ego's reply, and the collision term between two given players must agree, case after case. The
cases are checked to be ones where each rule decides (its result differs from a rule without
it), else the comparison could not tell."""

from __future__ import annotations

import math
import random

import numpy as np

from gt_plugin.game import (MAX_PASSES, GameParams, PairConflict, reference_nash_n, solve_nash_n)
from gt_plugin.game.nplayer import _br_dynamics, _ego_best, _pair_of
from gt_plugin.game.reference import _NGame

COSTS = (0.0, 0.25, 0.5, 1.0, 1.5, 2.0)
TERMS = (0.0, 0.0, 0.5, 1.0, 2.0)


class TableGame:
    """One game as tables: own[i][a], and per conflicting pair (i, j) its terms [a_i][a_j]."""

    def __init__(self, rng: random.Random) -> None:
        self.n_players = rng.randint(3, 4)
        self.n_acts = rng.randint(2, 4)
        self.th_c = rng.choice([0.5, 1.0, 2.0])
        self.own = [[rng.choice(COSTS) for _ in range(self.n_acts)]
                    for _ in range(self.n_players)]
        pairs = [(i, j) for i in range(self.n_players) for j in range(i + 1, self.n_players)]
        chosen = rng.sample(pairs, rng.randint(2, len(pairs)))
        # either way round: a pair (j, i) is the same conflict written from the other side
        self.pairs = [(j, i) if rng.random() < 0.5 else (i, j) for i, j in chosen]
        self.terms = [[[rng.choice(TERMS) for _ in range(self.n_acts)]
                       for _ in range(self.n_acts)] for _ in self.pairs]

    def reference(self) -> _NGame:
        """``reference.py``'s game with these tables (its constructor would compute them)."""
        g = _NGame.__new__(_NGame)
        g.n_players = self.n_players
        g.acts = tuple(float(a) for a in range(self.n_acts))
        g.th_c = self.th_c
        # only the players of each conflict are read: its distances and angle make the terms,
        # which the tables give here
        g.conflicts = [PairConflict(i, j, 0.0, 0.0, math.pi / 2) for i, j in self.pairs]
        g.own = [list(row) for row in self.own]
        g.pair = [[list(r) for r in t] for t in self.terms]
        return g

    def kernel_args(self) -> tuple:
        """(own, pi, pj, table, tr_i, tr_j, cosv, dsafe): the kernels' arrays; the table full,
        so the trajectories (zeros here) are never read."""
        n_pairs = len(self.pairs)
        own = np.array(self.own, dtype=np.float64)
        pi = np.array([i for i, _ in self.pairs], dtype=np.int64)
        pj = np.array([j for _, j in self.pairs], dtype=np.int64)
        table = np.array(self.terms, dtype=np.float64)
        tr = np.zeros((n_pairs, self.n_acts, 1))
        return own, pi, pj, table, tr, tr.copy(), np.zeros(n_pairs), np.zeros(n_pairs)

    def profile(self, rng: random.Random) -> list[int]:
        return [rng.randrange(self.n_acts) for _ in range(self.n_players)]


def _kernel_dynamics(game: TableGame, u: list[int], movers: list[int], tie_player: int,
                     max_passes: int) -> tuple[list[int], bool]:
    own, pi, pj, table, tr_i, tr_j, cosv, dsafe = game.kernel_args()
    arr = np.array(u, dtype=np.int64)
    ok = _br_dynamics(arr, np.array(movers, dtype=np.int64), own, pi, pj, table, tr_i, tr_j,
                      cosv, dsafe, 1, 1.0, game.th_c, tie_player, max_passes)
    return [int(x) for x in arr], bool(ok)


def _cases(seed: int, count: int):
    rng = random.Random(seed)
    for _ in range(count):
        game = TableGame(rng)
        yield rng, game


def test_the_collision_term_between_two_given_players_is_theirs_either_way_round():
    for rng, game in _cases(1, 300):
        own, pi, pj, table, tr_i, tr_j, cosv, dsafe = game.kernel_args()
        ref = game.reference()
        u = game.profile(rng)
        arr = np.array(u, dtype=np.int64)
        for i in range(game.n_players):
            for k in range(game.n_players):
                for a in range(game.n_acts):
                    got = _pair_of(i, k, a, arr, pi, pj, table, tr_i, tr_j, cosv, dsafe, 1, 1.0)
                    assert got == ref.with_other(i, k, a, u)


def test_best_response_dynamics_break_ties_as_the_literal_algorithm_does():
    """Equal best costs: the lower collision term with the tie player (if any), then the lower
    index; at the cap, the visited profile of lowest potential (the last visited: every switch
    lowers the potential by exactly the switching player's gain)."""
    decided = {"tie player": 0, "the cap": 0}
    for rng, game in _cases(2, 1500):
        ref = game.reference()
        u = game.profile(rng)
        movers = list(range(1, game.n_players)) if rng.random() < 0.5 else \
            list(range(game.n_players))
        tie_player = rng.choice([-1, 0, 1, 2])
        cap = rng.choice([1, 2, 50])
        want = ref.best_response_dynamics(u, movers, tie_player, cap)
        assert _kernel_dynamics(game, u, movers, tie_player, cap) == (list(want[0]), want[1])
        if tie_player >= 0 and ref.best_response_dynamics(u, movers, -1, cap) != want:
            decided["tie player"] += 1
        decided["the cap"] += not want[1]
    assert all(n > 0 for n in decided.values()), decided


def test_a_follower_egos_equal_replies_go_to_the_lower_collision_cost_then_the_lower_index():
    decided = 0
    for rng, game in _cases(3, 1500):
        own, pi, pj, table, tr_i, tr_j, cosv, dsafe = game.kernel_args()
        ref = game.reference()
        u = game.profile(rng)
        got = _ego_best(np.array(u, dtype=np.int64), own, pi, pj, table, tr_i, tr_j, cosv,
                        dsafe, 1, 1.0, game.th_c)
        want = ref.ego_reply(u)
        assert got == want
        by_index = min(range(game.n_acts), key=lambda a: (ref.cost(0, a, u), a))
        decided += by_index != want
    assert decided > 0


def test_the_tables_are_what_both_sides_read():
    """The premise of the comparisons: the kernels read the tables as given (no trajectory is
    read, no entry recomputed or written), so a disagreement is one of rules, not of inputs."""
    for rng, game in _cases(4, 50):
        own, pi, pj, table, tr_i, tr_j, cosv, dsafe = game.kernel_args()
        before = table.copy()
        u = np.array(game.profile(rng), dtype=np.int64)
        _br_dynamics(u, np.arange(game.n_players), own, pi, pj, table, tr_i, tr_j, cosv, dsafe,
                     1, 1.0, game.th_c, 0, 50)
        _ego_best(u, own, pi, pj, table, tr_i, tr_j, cosv, dsafe, 1, 1.0, game.th_c)
        assert np.array_equal(table, before)


def test_a_nash_game_from_states_whose_equal_best_replies_split_differently_takes_the_first():
    """Nash has no tie player: among a mover's equal best costs the lower index wins, whatever
    the split between its partners. A game from states where that decides (found by a search
    that chose the collision weight to make two of a player's replies cost exactly the same;
    collision terms saturated, every number dyadic): the compiled solver plays the literal
    algorithm's profile, and a tie player would have changed it."""
    speeds = [1.5, 0.5, 1.0]
    conflicts = [PairConflict(0, 1, 1.0, 0.5, math.pi / 2),
                 PairConflict(1, 2, 0.0, 0.5, math.pi / 2)]
    p = GameParams(dt_s=1.0, horizon_steps=2, theta_effort=0.5, theta_collision=3.0, beta=64.0,
                   d_safe_m=1.0, v_desired_mps=1.0, actions_mps2=(-0.5, 0.0, 0.5, 1.0),
                   crossing_angle_rad=math.pi / 2)
    profile, potential, converged = reference_nash_n(speeds, conflicts, p)
    got = solve_nash_n(speeds, conflicts, p)
    assert got.indices == profile and got.value == potential and converged and got.converged
    g = _NGame(speeds, conflicts, p)
    with_tie, _ = g.best_response_dynamics(g.free(), [0, 1, 2], 1, MAX_PASSES)
    assert tuple(with_tie) != profile  # the premise: a tie player would decide here
