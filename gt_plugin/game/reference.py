"""Literal Algorithms 1 and 2 of the paper: plain loops, trajectories predicted in the inner loop.

Slow on purpose (hundreds of microseconds a decision): this is the test oracle that the compiled
solvers in :mod:`gt_plugin.game.solvers` must agree with. Do not optimise it.

Tie-breaking, as in the compiled path: the first minimiser in the order of ``actions_mps2`` wins,
the ego (Nash) or the leader (Stackelberg) in the outer loop. Among a follower's equal best
responses the one with the lower leader cost is taken (strong Stackelberg), then the first.
"""

from __future__ import annotations

import math

from gt_plugin.game.model import collision_cost, own_cost, predict
from gt_plugin.game.nplayer import MAX_PASSES, PairConflict
from gt_plugin.game.params import GameParams, VehicleState
from gt_plugin.game.solution import JointDecision

__all__ = ["reference_nash", "reference_stackelberg", "reference_player_cost_n",
           "reference_potential_n", "reference_nash_n", "reference_stackelberg_n"]


def reference_nash(ego: VehicleState, other: VehicleState, params: GameParams) -> JointDecision:
    """Algorithm 1: minimise the exact potential over the joint action set."""
    acts = params.actions_mps2
    f_min = math.inf
    best = (0, 0)
    for i, u_ego in enumerate(acts):
        for j, u_obs in enumerate(acts):
            t_ego = predict(ego, u_ego, params)          # predict trajectories over T
            t_obs = predict(other, u_obs, params)
            f = (own_cost(t_ego, u_ego, params) + own_cost(t_obs, u_obs, params)
                 + params.theta_collision * collision_cost(t_ego, t_obs, params))
            if f < f_min:
                f_min = f
                best = (i, j)
    return JointDecision(acts[best[0]], acts[best[1]], best[0], best[1], f_min)


def reference_stackelberg(ego: VehicleState, other: VehicleState, params: GameParams,
                          ego_is_leader: bool) -> JointDecision:
    """Algorithm 2: strong Stackelberg equilibrium for two players."""
    acts = params.actions_mps2
    leader, follower = (ego, other) if ego_is_leader else (other, ego)
    j_l_min = math.inf
    best_l, best_f = 0, 0
    for il, u_l in enumerate(acts):
        j_f_min = math.inf
        j_l_at_f = math.inf
        br = 0
        for jf, u_f in enumerate(acts):
            t_l = predict(leader, u_l, params)
            t_f = predict(follower, u_f, params)
            coll = params.theta_collision * collision_cost(t_l, t_f, params)
            j_f = own_cost(t_f, u_f, params) + coll
            j_l = own_cost(t_l, u_l, params) + coll
            # strict: first minimiser; on an exact tie, the lower leader cost (strong SE)
            if j_f < j_f_min or (j_f == j_f_min and j_l < j_l_at_f):
                j_f_min = j_f
                j_l_at_f = j_l
                br = jf
        t_l = predict(leader, u_l, params)               # trajectories for (u_L, u_F*)
        t_f = predict(follower, acts[br], params)
        j_l = own_cost(t_l, u_l, params) + params.theta_collision * collision_cost(t_l, t_f, params)
        if j_l < j_l_min:
            j_l_min = j_l
            best_l, best_f = il, br
    if ego_is_leader:
        return JointDecision(acts[best_l], acts[best_f], best_l, best_f, j_l_min)
    return JointDecision(acts[best_f], acts[best_l], best_f, best_l, j_l_min)


def _pair_params(c: PairConflict, params: GameParams) -> GameParams:
    over = {"crossing_angle_rad": c.crossing_angle_rad}
    if c.d_safe_m is not None:
        over["d_safe_m"] = c.d_safe_m
    return params.with_overrides(**over)


def reference_player_cost_n(i: int, speeds: list[float], conflicts: list[PairConflict],
                            params: GameParams, profile: list[int]) -> float:
    """Eq. (3) for player ``i`` of a many-player game: its own costs plus its collision terms,
    each at its pair's own conflict point."""
    acts = params.actions_mps2
    u = [acts[k] for k in profile]
    total = own_cost(predict(VehicleState(0.0, speeds[i]), u[i], params), u[i], params)
    for c in conflicts:
        if i not in (c.i, c.j):
            continue
        pp = _pair_params(c, params)
        t_i = predict(VehicleState(c.d_i_m, speeds[c.i]), u[c.i], pp)
        t_j = predict(VehicleState(c.d_j_m, speeds[c.j]), u[c.j], pp)
        total += params.theta_collision * collision_cost(t_i, t_j, pp)
    return total


def reference_potential_n(speeds: list[float], conflicts: list[PairConflict],
                          params: GameParams, profile: list[int]) -> float:
    """The exact potential of a many-player game at a profile, summed literally: every player's
    own costs, then every conflicting pair's collision term once."""
    acts = params.actions_mps2
    u = [acts[k] for k in profile]
    f = 0.0
    for i, v in enumerate(speeds):
        f += own_cost(predict(VehicleState(0.0, v), u[i], params), u[i], params)
    c_sum = 0.0
    for c in conflicts:
        pp = _pair_params(c, params)
        t_i = predict(VehicleState(c.d_i_m, speeds[c.i]), u[c.i], pp)
        t_j = predict(VehicleState(c.d_j_m, speeds[c.j]), u[c.j], pp)
        c_sum += collision_cost(t_i, t_j, pp)
    return f + params.theta_collision * c_sum


class _NGame:
    """A many-player game as the literal model sees it: each player's own cost per action and
    each pair's collision term per joint action, from :func:`predict` and :func:`collision_cost`
    (not cached across calls; the tests build one per game)."""

    def __init__(self, speeds: list[float], conflicts: list[PairConflict],
                 params: GameParams) -> None:
        self.n_players = len(speeds)
        self.acts = params.actions_mps2
        self.th_c = params.theta_collision
        self.conflicts = conflicts
        self.own = [[own_cost(predict(VehicleState(0.0, v), u, params), u, params)
                     for u in self.acts] for v in speeds]
        self.pair: list[list[list[float]]] = []
        for c in conflicts:
            pp = _pair_params(c, params)
            t_i = [predict(VehicleState(c.d_i_m, speeds[c.i]), u, pp) for u in self.acts]
            t_j = [predict(VehicleState(c.d_j_m, speeds[c.j]), u, pp) for u in self.acts]
            self.pair.append([[collision_cost(a, b, pp) for b in t_j] for a in t_i])

    def coll(self, i: int, a: int, u: list[int]) -> float:
        """Player i's collision terms with action a against the others' actions in u, summed in
        the order of the conflict list."""
        total = 0.0
        for q, c in enumerate(self.conflicts):
            if c.i == i:
                total += self.pair[q][a][u[c.j]]
            elif c.j == i:
                total += self.pair[q][u[c.i]][a]
        return total

    def cost(self, i: int, a: int, u: list[int]) -> float:
        return self.own[i][a] + self.th_c * self.coll(i, a, u)

    def with_other(self, i: int, k: int, a: int, u: list[int]) -> float:
        """The collision term between player i (action a) and player k (its action in u)."""
        for q, c in enumerate(self.conflicts):
            if (c.i, c.j) == (i, k):
                return self.pair[q][a][u[k]]
            if (c.i, c.j) == (k, i):
                return self.pair[q][u[k]][a]
        return 0.0

    def potential(self, u: list[int]) -> float:
        f = sum(self.own[i][u[i]] for i in range(self.n_players))
        c = 0.0
        for q, cf in enumerate(self.conflicts):
            c += self.pair[q][u[cf.i]][u[cf.j]]
        return f + self.th_c * c

    def free(self) -> list[int]:
        """Every player's own-cost optimum (the first on ties)."""
        return [min(range(len(self.acts)), key=lambda a: (row[a], a)) for row in self.own]

    def best_response_dynamics(self, u: list[int], movers: list[int], tie_player: int,
                               max_passes: int) -> tuple[list[int], bool]:
        """Players in ``movers`` switch in turn to a strictly better action (among equal best,
        the lower collision with ``tie_player`` if >= 0, then the lower index) until a pass
        changes nothing; at the cap, the visited profile of lowest potential."""
        u = list(u)
        best_f, best_u = self.potential(u), list(u)
        for _ in range(max_passes):
            changed = False
            for i in movers:
                cur = u[i]
                cur_cost = self.cost(i, cur, u)
                pick, pick_cost, pick_tie = cur, cur_cost, math.inf
                for a in range(len(self.acts)):
                    if a == cur:
                        continue
                    c = self.cost(i, a, u)
                    if c >= cur_cost:
                        continue
                    tie = self.with_other(i, tie_player, a, u) if tie_player >= 0 else 0.0
                    if c < pick_cost or (c == pick_cost and (tie, a) < (pick_tie, pick)):
                        pick, pick_cost, pick_tie = a, c, tie
                if pick != cur:
                    u[i] = pick
                    changed = True
            f = self.potential(u)
            if f < best_f:
                best_f, best_u = f, list(u)
            if not changed:
                return u, True
        return best_u, False

    def ego_reply(self, u: list[int]) -> int:
        """A follower ego's best response: ties towards the lower collision cost of the others,
        then the lower index."""
        return min(range(len(self.acts)),
                   key=lambda a: (self.cost(0, a, u), self.coll(0, a, u), a))


def reference_nash_n(speeds: list[float], conflicts: list[PairConflict], params: GameParams,
                     max_passes: int = MAX_PASSES) -> tuple[tuple[int, ...], float, bool]:
    """Best-response dynamics on the N-player potential, literally: from every player's free
    action, players 0, 1, ... in turn. Returns (profile, potential, converged)."""
    g = _NGame(speeds, conflicts, params)
    u, ok = g.best_response_dynamics(g.free(), list(range(g.n_players)), -1, max_passes)
    return tuple(u), g.potential(u), ok


def reference_stackelberg_n(speeds: list[float], conflicts: list[PairConflict],
                            params: GameParams, ego_is_leader: bool,
                            max_passes: int = MAX_PASSES
                            ) -> tuple[tuple[int, ...], float, bool, list[float]]:
    """The many-player hierarchy of :mod:`gt_plugin.game.nplayer`, literally.

    A leader ego tries every one of its actions (exhaustively), lets the followers reach their
    equilibrium by best-response dynamics (ties towards its own lower collision cost), and keeps
    the first action of lowest cost. A follower ego's leaders best-respond in turn, each
    anticipating the ego's reply. Returns (profile, ego cost, converged, and for a leader ego its
    cost under each of its actions: the exhaustive search; [] for a follower ego).
    """
    g = _NGame(speeds, conflicts, params)
    others = list(range(1, g.n_players))
    free = g.free()
    if ego_is_leader:
        best_cost, best_u, ok_best = math.inf, list(free), True
        costs = []
        for a in range(len(g.acts)):
            u = list(free)
            u[0] = a
            u, ok = g.best_response_dynamics(u, others, 0, max_passes)
            c = g.cost(0, a, u)
            costs.append(c)
            if c < best_cost:
                best_cost, best_u, ok_best = c, u, ok
        return tuple(best_u), best_cost, ok_best, costs
    u = list(free)
    u[0] = g.ego_reply(u)
    ok = False
    for _ in range(max_passes):
        changed = False
        for i in others:
            cur = u[i]
            cur_cost = g.cost(i, cur, u)
            pick, pick_cost, pick_reply = cur, cur_cost, u[0]
            for a in range(len(g.acts)):
                if a == cur:
                    continue
                trial = list(u)
                trial[i] = a
                trial[0] = g.ego_reply(trial)
                c = g.cost(i, a, trial)
                if c < pick_cost:
                    pick, pick_cost, pick_reply = a, c, trial[0]
            if pick != cur:
                u[i], u[0] = pick, pick_reply
                changed = True
        if not changed:
            ok = True
            break
    u[0] = g.ego_reply(u)
    return tuple(u), g.cost(0, u[0], u), ok, []
