"""Games of more than two players: the N-player potential, best-response dynamics, hierarchies.

Pure (numpy and numba). Player 0 is the ego; every player shares the game's parameters (the ego's
model, as in the two-player game). A game is the players' speeds and the list of conflicting pairs,
each with its own conflict point (both players' distances to it), crossing angle and safety
distance, so players that never meet contribute no collision term.

**Nash.** The exact potential of the weighted game is

    F(u) = sum_i own_i(u_i) + theta_collision * sum_{conflicting pairs (i, j)} C_ij(u_i, u_j),

own_i the weighted speed and effort costs of eqs. (4)-(5), C_ij eq. (6) at the pair's own point.
Exhaustive search costs n^N evaluations, so the solver runs best-response dynamics on F: starting
from every player's own-cost optimum (its free action), players in turn switch to their best
action, only when it is strictly better (lowest index among equal best), until a whole pass changes
nothing. Each switch lowers F strictly, so in a finite potential game this terminates, at a pure
Nash equilibrium (not necessarily the global minimiser). Cap: ``max_passes``; if it is reached,
the fallback is the visited profile of lowest potential (flagged ``converged = False``).

**Stackelberg.** The ego's role sets the hierarchy between it and every other player, as
``ego_is_leader`` does in Algorithm 2; the players of the other level play the Nash game above
among themselves (best-response dynamics, same order). A leader ego picks the action whose
followers' equilibrium costs it least (followers break exact ties towards the lower leader cost:
strong Stackelberg); a follower ego's leaders play their game anticipating the ego's best response
(ties towards the lower total leader cost), and the ego returns that best response. The order of
the players within a level is the order of the arrays (the caller sorts them, e.g. by vehicle id).

Two-player games never come here: :mod:`gt_plugin.game.solvers` solves them exactly (Algorithms 1
and 2), and the many-player entry points dispatch N = 2 to those kernels, bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from gt_plugin.game.kernels import _compile, nash_kernel, stackelberg_kernel
from gt_plugin.game.params import TANH_SATURATION, GameParams

__all__ = ["PairConflict", "NSolution", "solve_nash_n", "solve_stackelberg_n", "MAX_PASSES"]

MAX_PASSES = 50  # best-response passes before the fallback (each pass: every player once)

_DT, _TH_S, _TH_E, _TH_C, _BETA, _DSAFE, _VDES, _COS, _FAR_SQ = range(9)


@dataclass(frozen=True)
class PairConflict:
    """Two players whose paths cross, and where.

    Attributes
    ----------
    i, j
        Player indices (0 is the ego).
    d_i_m, d_j_m
        Each one's distance to this pair's conflict point along its own path [m].
    crossing_angle_rad
        Angle between the two paths there [rad].
    d_safe_m
        Safety distance of this pair [m]; None: the game's ``d_safe_m``.
    """

    i: int
    j: int
    d_i_m: float
    d_j_m: float
    crossing_angle_rad: float
    d_safe_m: float | None = None


@dataclass(frozen=True)
class NSolution:
    """The profile a many-player solve returns.

    Attributes
    ----------
    actions_mps2, indices
        Every player's action [m/s^2] and its index in ``GameParams.actions_mps2``.
    value
        Nash: the potential at the profile. Stackelberg with two players: the leader's cost (as
        :func:`~gt_plugin.game.solvers.solve_stackelberg`); with more: the ego's cost.
    converged
        False if the pass cap was reached and the fallback profile was returned.
    """

    actions_mps2: tuple[float, ...]
    indices: tuple[int, ...]
    value: float
    converged: bool

    @property
    def ego_accel_mps2(self) -> float:
        return self.actions_mps2[0]


def _own_costs(v: np.ndarray, acts: np.ndarray, horizon: int, p: np.ndarray) -> np.ndarray:
    """own[i, a]: weighted speed and effort cost of player i holding action a."""
    n_pl = v.shape[0]
    n = acts.shape[0]
    own = np.empty((n_pl, n))
    dt = p[_DT]
    vd = p[_VDES]
    for i in range(n_pl):
        for a in range(n):
            u = acts[a]
            vv = v[i]
            js = 0.0
            je = 0.0
            for k in range(horizon):
                vv = max(vv + u * dt, 0.0)
                e = (vv - vd) / vd
                js += e * e
                je += u * u
            own[i, a] = p[_TH_S] * js + p[_TH_E] * je
    return own


_own_costs = _compile(_own_costs)


def _trajectories(v0: float, d0: float, acts: np.ndarray, horizon: int, dt: float) -> np.ndarray:
    """traj[a, k]: distance to a conflict point at tau = t+1+k under action a (eqs. 1-2)."""
    n = acts.shape[0]
    tr = np.empty((n, horizon))
    for a in range(n):
        u = acts[a]
        d = d0
        vv = v0
        for k in range(horizon):
            vv = max(vv + u * dt, 0.0)
            d = d - vv * dt
            tr[a, k] = d
    return tr


_trajectories = _compile(_trajectories)


def _pair_term(x1: np.ndarray, x2: np.ndarray, horizon: int, cos: float, beta: float,
               ds: float) -> float:
    """C of eq. (6) for one pair of trajectories (terms exactly 0.0 far apart are skipped)."""
    far = ds + TANH_SATURATION / beta
    far_sq = far * far
    total = 0.0
    for k in range(horizon):
        a = x1[k]
        b = x2[k]
        sq = a * a + b * b - 2.0 * cos * (a * b)
        if sq > far_sq:
            continue
        total += math.tanh(beta * (ds - math.sqrt(max(sq, 0.0)))) + 1.0
    return total


_pair_term = _compile(_pair_term)


def _term(table: np.ndarray, tr_i: np.ndarray, tr_j: np.ndarray, cosv: np.ndarray,
          dsafe: np.ndarray, q: int, a: int, b: int, horizon: int, beta: float) -> float:
    c = table[q, a, b]
    if c != c:  # NaN: not computed yet
        c = _pair_term(tr_i[q, a], tr_j[q, b], horizon, cosv[q], beta, dsafe[q])
        table[q, a, b] = c
    return c


_term = _compile(_term)


def _player_coll(i: int, a: int, u: np.ndarray, pi: np.ndarray, pj: np.ndarray,
                 table: np.ndarray, tr_i: np.ndarray, tr_j: np.ndarray, cosv: np.ndarray,
                 dsafe: np.ndarray, horizon: int, beta: float) -> float:
    """Sum of player i's collision terms with action a against the others' actions in u."""
    total = 0.0
    for q in range(pi.shape[0]):
        if pi[q] == i:
            total += _term(table, tr_i, tr_j, cosv, dsafe, q, a, u[pj[q]], horizon, beta)
        elif pj[q] == i:
            total += _term(table, tr_i, tr_j, cosv, dsafe, q, u[pi[q]], a, horizon, beta)
    return total


_player_coll = _compile(_player_coll)


def _potential(u: np.ndarray, own: np.ndarray, pi: np.ndarray, pj: np.ndarray,
               table: np.ndarray, tr_i: np.ndarray, tr_j: np.ndarray, cosv: np.ndarray,
               dsafe: np.ndarray, horizon: int, beta: float, th_c: float) -> float:
    f = 0.0
    for i in range(u.shape[0]):
        f += own[i, u[i]]
    c = 0.0
    for q in range(pi.shape[0]):
        c += _term(table, tr_i, tr_j, cosv, dsafe, q, u[pi[q]], u[pj[q]], horizon, beta)
    return f + th_c * c


_potential = _compile(_potential)


def _br_dynamics(u: np.ndarray, movers: np.ndarray, own: np.ndarray, pi: np.ndarray,
                 pj: np.ndarray, table: np.ndarray, tr_i: np.ndarray, tr_j: np.ndarray,
                 cosv: np.ndarray, dsafe: np.ndarray, horizon: int, beta: float, th_c: float,
                 tie_player: int, max_passes: int) -> bool:
    """Best-response dynamics of the players in ``movers`` (in that order), in place on ``u``.

    ``tie_player`` >= 0: among a mover's equal best costs, the lower collision cost with that
    player wins (strong Stackelberg); then the lower index. Returns whether it converged; on
    the cap, ``u`` is set to the visited profile of lowest potential.
    """
    n = own.shape[1]
    best_f = _potential(u, own, pi, pj, table, tr_i, tr_j, cosv, dsafe, horizon, beta, th_c)
    best_u = u.copy()
    for _ in range(max_passes):
        changed = False
        for m in range(movers.shape[0]):
            i = movers[m]
            cur = u[i]
            cur_cost = own[i, cur] + th_c * _player_coll(i, cur, u, pi, pj, table, tr_i, tr_j,
                                                          cosv, dsafe, horizon, beta)
            pick = cur
            pick_cost = cur_cost
            pick_tie = math.inf
            for a in range(n):
                if a == cur or own[i, a] > pick_cost:
                    continue  # own cost alone already worse: the collision term is >= 0
                c = own[i, a] + th_c * _player_coll(i, a, u, pi, pj, table, tr_i, tr_j, cosv,
                                                     dsafe, horizon, beta)
                if c < cur_cost:
                    tie = 0.0
                    if tie_player >= 0:
                        tie = _pair_of(i, tie_player, a, u, pi, pj, table, tr_i, tr_j, cosv,
                                       dsafe, horizon, beta)
                    if c < pick_cost or (c == pick_cost and (tie < pick_tie or (
                            tie == pick_tie and a < pick))):
                        pick, pick_cost, pick_tie = a, c, tie
            if pick != cur:
                u[i] = pick
                changed = True
        f = _potential(u, own, pi, pj, table, tr_i, tr_j, cosv, dsafe, horizon, beta, th_c)
        if f < best_f:
            best_f = f
            best_u[:] = u
        if not changed:
            return True
    u[:] = best_u
    return False


_br_dynamics = _compile(_br_dynamics)


def _pair_of(i: int, k: int, a: int, u: np.ndarray, pi: np.ndarray, pj: np.ndarray,
             table: np.ndarray, tr_i: np.ndarray, tr_j: np.ndarray, cosv: np.ndarray,
             dsafe: np.ndarray, horizon: int, beta: float) -> float:
    """Collision term between player i (action a) and player k (its action in u); 0 if none."""
    for q in range(pi.shape[0]):
        if pi[q] == i and pj[q] == k:
            return _term(table, tr_i, tr_j, cosv, dsafe, q, a, u[k], horizon, beta)
        if pj[q] == i and pi[q] == k:
            return _term(table, tr_i, tr_j, cosv, dsafe, q, u[k], a, horizon, beta)
    return 0.0


_pair_of = _compile(_pair_of)


def _ego_best(u: np.ndarray, own: np.ndarray, pi: np.ndarray, pj: np.ndarray,
              table: np.ndarray, tr_i: np.ndarray, tr_j: np.ndarray, cosv: np.ndarray,
              dsafe: np.ndarray, horizon: int, beta: float, th_c: float) -> int:
    """A follower ego's best response to the others' actions in u: ties towards the lower total
    collision cost of the others (the leaders), then the lower index."""
    n = own.shape[1]
    best = -1
    best_c = math.inf
    for a in range(n):
        if own[0, a] > best_c:
            continue
        coll = _player_coll(0, a, u, pi, pj, table, tr_i, tr_j, cosv, dsafe, horizon, beta)
        c = own[0, a] + th_c * coll
        if c < best_c or (c == best_c and best >= 0 and coll < _player_coll(
                0, best, u, pi, pj, table, tr_i, tr_j, cosv, dsafe, horizon, beta)):
            best, best_c = a, c
    return best


_ego_best = _compile(_ego_best)


def _setup(v: np.ndarray, pi: np.ndarray, pj: np.ndarray, di: np.ndarray, dj: np.ndarray,
           acts: np.ndarray, horizon: int, p: np.ndarray):
    n = acts.shape[0]
    n_pairs = pi.shape[0]
    own = _own_costs(v, acts, horizon, p)
    tr_i = np.empty((n_pairs, n, horizon))
    tr_j = np.empty((n_pairs, n, horizon))
    for q in range(n_pairs):
        tr_i[q] = _trajectories(v[pi[q]], di[q], acts, horizon, p[_DT])
        tr_j[q] = _trajectories(v[pj[q]], dj[q], acts, horizon, p[_DT])
    table = np.full((n_pairs, n, n), np.nan)
    u = np.empty(v.shape[0], dtype=np.int64)
    for i in range(v.shape[0]):
        best = 0
        for a in range(1, n):
            if own[i, a] < own[i, best]:
                best = a
        u[i] = best  # the free action: own-cost optimum, first index
    return own, tr_i, tr_j, table, u


_setup = _compile(_setup)


def nash_n_kernel(v: np.ndarray, pi: np.ndarray, pj: np.ndarray, di: np.ndarray,
                  dj: np.ndarray, cosv: np.ndarray, dsafe: np.ndarray, p: np.ndarray,
                  acts: np.ndarray, horizon: int, max_passes: int):
    """Best-response dynamics on the N-player potential; returns (profile, potential, converged)."""
    own, tr_i, tr_j, table, u = _setup(v, pi, pj, di, dj, acts, horizon, p)
    movers = np.arange(v.shape[0])
    ok = _br_dynamics(u, movers, own, pi, pj, table, tr_i, tr_j, cosv, dsafe, horizon,
                      p[_BETA], p[_TH_C], -1, max_passes)
    f = _potential(u, own, pi, pj, table, tr_i, tr_j, cosv, dsafe, horizon, p[_BETA], p[_TH_C])
    return u, f, ok


nash_n_kernel = _compile(nash_n_kernel)


def stackelberg_n_kernel(v: np.ndarray, pi: np.ndarray, pj: np.ndarray, di: np.ndarray,
                         dj: np.ndarray, cosv: np.ndarray, dsafe: np.ndarray, p: np.ndarray,
                         acts: np.ndarray, horizon: int, ego_is_leader: bool, max_passes: int):
    """The hierarchy of the module docstring; returns (profile, ego cost, converged)."""
    own, tr_i, tr_j, table, u0 = _setup(v, pi, pj, di, dj, acts, horizon, p)
    n = acts.shape[0]
    n_pl = v.shape[0]
    beta = p[_BETA]
    th_c = p[_TH_C]
    others = np.arange(1, n_pl)
    if ego_is_leader:
        best_cost = math.inf
        best_u = u0.copy()
        ok_all = True
        for a in range(n):
            if own[0, a] > best_cost:
                continue
            u = u0.copy()
            u[0] = a
            ok = _br_dynamics(u, others, own, pi, pj, table, tr_i, tr_j, cosv, dsafe, horizon,
                              beta, th_c, 0, max_passes)
            c = own[0, a] + th_c * _player_coll(0, a, u, pi, pj, table, tr_i, tr_j, cosv,
                                                dsafe, horizon, beta)
            if c < best_cost:
                best_cost = c
                best_u[:] = u
                ok_all = ok
        return best_u, best_cost, ok_all
    # follower ego: the leaders best-respond among themselves, each anticipating the ego's reply
    u = u0.copy()
    u[0] = _ego_best(u, own, pi, pj, table, tr_i, tr_j, cosv, dsafe, horizon, beta, th_c)
    ok = False
    for _ in range(max_passes):
        changed = False
        for m in range(others.shape[0]):
            i = others[m]
            cur = u[i]
            cur_cost = own[i, cur] + th_c * _player_coll(i, cur, u, pi, pj, table, tr_i, tr_j,
                                                          cosv, dsafe, horizon, beta)
            pick = cur
            pick_cost = cur_cost
            pick_reply = u[0]
            for a in range(n):
                if a == cur or own[i, a] > pick_cost:
                    continue
                trial = u.copy()
                trial[i] = a
                trial[0] = _ego_best(trial, own, pi, pj, table, tr_i, tr_j, cosv, dsafe,
                                     horizon, beta, th_c)
                c = own[i, a] + th_c * _player_coll(i, a, trial, pi, pj, table, tr_i, tr_j,
                                                     cosv, dsafe, horizon, beta)
                if c < pick_cost:
                    pick, pick_cost, pick_reply = a, c, trial[0]
            if pick != cur:
                u[i] = pick
                u[0] = pick_reply
                changed = True
        if not changed:
            ok = True
            break
    u[0] = _ego_best(u, own, pi, pj, table, tr_i, tr_j, cosv, dsafe, horizon, beta, th_c)
    c = own[0, u[0]] + th_c * _player_coll(0, u[0], u, pi, pj, table, tr_i, tr_j, cosv, dsafe,
                                           horizon, beta)
    return u, c, ok


stackelberg_n_kernel = _compile(stackelberg_n_kernel)


def _arrays(speeds: Sequence[float], conflicts: Sequence[PairConflict], params: GameParams):
    pi = np.array([c.i for c in conflicts], dtype=np.int64)
    pj = np.array([c.j for c in conflicts], dtype=np.int64)
    di = np.array([c.d_i_m for c in conflicts], dtype=np.float64)
    dj = np.array([c.d_j_m for c in conflicts], dtype=np.float64)
    cosv = np.array([math.cos(c.crossing_angle_rad) for c in conflicts], dtype=np.float64)
    ds = np.array([params.d_safe_m if c.d_safe_m is None else c.d_safe_m for c in conflicts],
                  dtype=np.float64)
    return np.array(speeds, dtype=np.float64), pi, pj, di, dj, cosv, ds


def _two_player_params(c: PairConflict, params: GameParams) -> GameParams:
    over: dict[str, float] = {}
    if c.crossing_angle_rad != params.crossing_angle_rad:
        over["crossing_angle_rad"] = c.crossing_angle_rad
    if c.d_safe_m is not None and c.d_safe_m != params.d_safe_m:
        over["d_safe_m"] = c.d_safe_m
    return params.with_overrides(**over) if over else params


def _check(speeds: Sequence[float], conflicts: Sequence[PairConflict]) -> None:
    n = len(speeds)
    if n < 1:
        raise ValueError("a game needs at least one player")
    seen = set()
    for c in conflicts:
        if not (0 <= c.i < n and 0 <= c.j < n) or c.i == c.j:
            raise ValueError(f"conflict between players {c.i} and {c.j} of a {n}-player game")
        key = (min(c.i, c.j), max(c.i, c.j))
        if key in seen:
            raise ValueError(f"players {key} have two conflicts")
        seen.add(key)


def solve_nash_n(speeds: Sequence[float], conflicts: Sequence[PairConflict],
                 params: GameParams, max_passes: int = MAX_PASSES) -> NSolution:
    """A pure Nash equilibrium of the N-player potential (module docstring).

    Parameters
    ----------
    speeds
        Every player's speed [m/s], the ego first.
    conflicts
        The conflicting pairs (at most one per pair of players).
    params
        The game; ``crossing_angle_rad`` and ``d_safe_m`` are each pair's own.
    max_passes
        Best-response passes before the fallback.

    Returns
    -------
    NSolution
        With two players in conflict: Algorithm 1's exact joint minimiser, bit for bit.
    """
    _check(speeds, conflicts)
    acts = params.actions_mps2
    if len(speeds) == 2 and len(conflicts) == 1:
        c = conflicts[0]
        sp = _two_player_params(c, params)
        d = (c.d_i_m, c.d_j_m) if c.i == 0 else (c.d_j_m, c.d_i_m)
        i, j, f = nash_kernel(float(d[0]), float(speeds[0]), float(d[1]), float(speeds[1]),
                              sp.kernel_scalars, sp.actions_array, sp.horizon_steps)
        return NSolution((acts[i], acts[j]), (int(i), int(j)), float(f), True)
    v, pi, pj, di, dj, cosv, ds = _arrays(speeds, conflicts, params)
    u, f, ok = nash_n_kernel(v, pi, pj, di, dj, cosv, ds, params.kernel_scalars,
                             params.actions_array, params.horizon_steps, max_passes)
    return NSolution(tuple(acts[k] for k in u), tuple(int(k) for k in u), float(f), bool(ok))


def solve_stackelberg_n(speeds: Sequence[float], conflicts: Sequence[PairConflict],
                        params: GameParams, ego_is_leader: bool,
                        max_passes: int = MAX_PASSES) -> NSolution:
    """The many-player Stackelberg game of the module docstring, the ego in its role.

    With two players in conflict: Algorithm 2's strong Stackelberg equilibrium, bit for bit.
    """
    _check(speeds, conflicts)
    acts = params.actions_mps2
    if len(speeds) == 2 and len(conflicts) == 1:
        c = conflicts[0]
        sp = _two_player_params(c, params)
        d = (c.d_i_m, c.d_j_m) if c.i == 0 else (c.d_j_m, c.d_i_m)
        lead, foll = ((d[0], speeds[0]), (d[1], speeds[1])) if ego_is_leader else \
            ((d[1], speeds[1]), (d[0], speeds[0]))
        il, jf, jl = stackelberg_kernel(float(lead[0]), float(lead[1]), float(foll[0]),
                                        float(foll[1]), sp.kernel_scalars, sp.actions_array,
                                        sp.horizon_steps)
        ego, other = (il, jf) if ego_is_leader else (jf, il)
        return NSolution((acts[ego], acts[other]), (int(ego), int(other)), float(jl), True)
    v, pi, pj, di, dj, cosv, ds = _arrays(speeds, conflicts, params)
    u, f, ok = stackelberg_n_kernel(v, pi, pj, di, dj, cosv, ds, params.kernel_scalars,
                                    params.actions_array, params.horizon_steps,
                                    bool(ego_is_leader), max_passes)
    return NSolution(tuple(acts[k] for k in u), tuple(int(k) for k in u), float(f), bool(ok))
