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
from gt_plugin.game.nplayer import PairConflict
from gt_plugin.game.params import GameParams, VehicleState
from gt_plugin.game.solution import JointDecision

__all__ = ["reference_nash", "reference_stackelberg", "reference_player_cost_n",
           "reference_potential_n"]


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
