"""Compiled (numba) kernels for the two games, exact and pruned.

They compute every float in the same order as :mod:`gt_plugin.game.model`, with the same libm
``tanh``, and break ties the same way, so they return the reference's actions and values bit for
bit (the tests require exact equality).

Pruning is exact. Every cost is ``own(u_i) [+ own(u_j)] + theta_collision * C`` with ``C >= 0``, and
float addition of a non-negative number never decreases a sum, so ``own`` (and any partial sum of
``C``) is a lower bound. Candidates are visited in ascending order of that bound and skipped only
when the bound is *strictly* above the best cost found, so every candidate that could tie is still
evaluated and the index tie-break decides it.

The kernels are compiled on first call and cached on disk (``cache=True``); nothing is compiled at
import. ``p`` is ``GameParams.kernel_scalars``: dt, th_s, th_e, th_c, beta, d_safe, v_des, cos, far_sq.

Each kernel is bound to its compiled form by a call (``f = _compile(f)``) rather than by decorator
syntax: the same dispatcher, but mutation testing (mutmut leaves decorated functions alone) reaches
its body; under ``NUMBA_DISABLE_JIT=1`` it is the plain function (``docs/mutation.md``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["nash_kernel", "stackelberg_kernel", "free_kernel"]

# numba compiles each kernel on its first call (cached on disk; the GIL released while it runs)
_compile = njit(cache=True, nogil=True)

_DT, _TH_S, _TH_E, _TH_C, _BETA, _DSAFE, _VDES, _COS, _FAR_SQ = range(9)


def _predict_all(d0: float, v0: float, acts: np.ndarray, horizon: int, p: np.ndarray,
                 traj_d: np.ndarray, own: np.ndarray) -> None:
    """Fill traj_d[a, k] (distance at tau = t+1+k) and own[a] (weighted speed + effort cost)."""
    dt = p[_DT]
    vd = p[_VDES]
    for a in range(acts.shape[0]):
        u = acts[a]
        d = d0
        v = v0
        js = 0.0
        je = 0.0
        for k in range(horizon):
            v = max(v + u * dt, 0.0)
            d = d - v * dt
            traj_d[a, k] = d
            e = (v - vd) / vd
            js += e * e
            je += u * u
        own[a] = p[_TH_S] * js + p[_TH_E] * je


_predict_all = _compile(_predict_all)


def _collision_bounded(d1: np.ndarray, d2: np.ndarray, horizon: int, p: np.ndarray,
                       base: float, bound: float) -> float:
    """C of eq. (6) for one pair of trajectories, or +inf once ``base + th_c*C`` must exceed ``bound``.

    Summed in the reference's order (d1 is the ego's or the leader's trajectory).
    """
    c = p[_COS]
    beta = p[_BETA]
    ds = p[_DSAFE]
    th_c = p[_TH_C]
    far_sq = p[_FAR_SQ]
    total = 0.0
    for k in range(horizon):
        x1 = d1[k]
        x2 = d2[k]
        sq = x1 * x1 + x2 * x2 - 2.0 * c * (x1 * x2)  # symmetric in (x1, x2), as the reference
        if sq > far_sq:
            # tanh(x) + 1 is exactly 0.0 below x = -22 (libm returns -1 there), and this far apart
            # x < -23: the term adds nothing, bit for bit, so its tanh is not worth computing.
            continue
        # math.tanh, as the reference: numba calls the same libm, so costs agree bit for bit.
        # (2/(1+exp(-2x)) is the same number to an ulp and 2.5x cheaper, but an ulp decides exact
        # follower ties in Stackelberg games, and the leader's cost then jumps.)
        total += math.tanh(beta * (ds - math.sqrt(max(sq, 0.0)))) + 1.0
        if base + th_c * total > bound:
            return math.inf
    return total


_collision_bounded = _compile(_collision_bounded)


def nash_kernel(d_e: float, v_e: float, d_o: float, v_o: float, p: np.ndarray,
                acts: np.ndarray, horizon: int) -> tuple[int, int, float]:
    """Minimise the exact potential; returns (ego index, other index, potential)."""
    n = acts.shape[0]
    tr_e = np.empty((n, horizon))
    tr_o = np.empty((n, horizon))
    own_e = np.empty(n)
    own_o = np.empty(n)
    _predict_all(d_e, v_e, acts, horizon, p, tr_e, own_e)
    _predict_all(d_o, v_o, acts, horizon, p, tr_o, own_o)
    order_e = np.argsort(own_e)
    order_o = np.argsort(own_o)
    min_o = own_o[order_o[0]]
    best = math.inf
    best_i = n
    best_j = n
    for ii in range(n):
        i = order_e[ii]
        if own_e[i] + min_o > best:
            break
        for jj in range(n):
            j = order_o[jj]
            base = own_e[i] + own_o[j]
            if base > best:
                break
            f = base + p[_TH_C] * _collision_bounded(tr_e[i], tr_o[j], horizon, p, base, best)
            if f < best or (f == best and (i < best_i or (i == best_i and j < best_j))):
                best = f
                best_i = i
                best_j = j
    return best_i, best_j, best


nash_kernel = _compile(nash_kernel)


def stackelberg_kernel(d_l: float, v_l: float, d_f: float, v_f: float, p: np.ndarray,
                       acts: np.ndarray, horizon: int) -> tuple[int, int, float]:
    """Strong Stackelberg equilibrium; returns (leader index, follower index, leader cost)."""
    n = acts.shape[0]
    tr_l = np.empty((n, horizon))
    tr_f = np.empty((n, horizon))
    own_l = np.empty(n)
    own_f = np.empty(n)
    _predict_all(d_l, v_l, acts, horizon, p, tr_l, own_l)
    _predict_all(d_f, v_f, acts, horizon, p, tr_f, own_f)
    order_l = np.argsort(own_l)
    order_f = np.argsort(own_f)
    th_c = p[_TH_C]
    best_jl = math.inf
    best_l = n
    best_f = n
    best_f_prev = n
    for ii in range(n):
        a = order_l[ii]
        if own_l[a] > best_jl:
            break
        # follower best response to leader action a; ties toward lower leader cost, then index
        br_jf = math.inf
        br_jl = math.inf
        br = n
        # Warm start: the previous leader action's best response is usually close to this one's,
        # so evaluating it first gives a tight bound early. Exactness is unaffected: the scan below
        # still visits every candidate whose lower bound does not exceed the best found.
        warm = best_f_prev
        if warm < n:
            coll = _collision_bounded(tr_l[a], tr_f[warm], horizon, p, own_f[warm], math.inf)
            br_jf = own_f[warm] + th_c * coll
            br_jl = own_l[a] + th_c * coll
            br = warm
        for jj in range(n):
            b = order_f[jj]
            if own_f[b] > br_jf:
                break
            if b == warm:
                continue
            coll = _collision_bounded(tr_l[a], tr_f[b], horizon, p, own_f[b], br_jf)
            if coll == math.inf:
                continue
            jf = own_f[b] + th_c * coll
            jl = own_l[a] + th_c * coll
            if jf < br_jf or (jf == br_jf and (jl < br_jl or (jl == br_jl and b < br))):
                br_jf = jf
                br_jl = jl
                br = b
        best_f_prev = br
        if br_jl < best_jl or (br_jl == best_jl and a < best_l):
            best_jl = br_jl
            best_l = a
            best_f = br
    return best_l, best_f, best_jl


stackelberg_kernel = _compile(stackelberg_kernel)


def free_kernel(d0: float, v0: float, p: np.ndarray, acts: np.ndarray, horizon: int) -> int:
    """Index of the first action minimising the own cost alone (no other player)."""
    n = acts.shape[0]
    tr = np.empty((n, horizon))
    own = np.empty(n)
    _predict_all(d0, v0, acts, horizon, p, tr, own)
    best = 0
    for a in range(1, n):
        if own[a] < own[best]:
            best = a
    return best


free_kernel = _compile(free_kernel)
