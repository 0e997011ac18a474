"""Compiled (numba) geometry for the SUMO loop's hot path: a point's distance to a stretch of a
path, whether a standing footprint is across a stretch of a path
(:func:`gt_plugin.perception.scene.across_path`: the quick bound, then the samples measured),
and every vehicle's place on its path and the junctions within its reach, in one call a step
(:class:`gt_plugin.geometry.passage_table.PassageTable` holds its columns).

Pure (numpy and numba). ``Path.pose_at``'s interpolation, with a square root for ``hypot``
(rounding the bound it feeds allows for).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["span_distance", "across_span", "footprint_within", "footprint_distance",
           "place_and_reach", "warm_up_geometry", "ROUNDING_M"]

ROUNDING_M = 1e-6  # [m] allowance for rounding where a bound decides instead of a distance

# compiled on first call, cached on disk next to this file (as the game's kernels)
_compile = njit(cache=True, nogil=True)


@_compile
def _pose_xy(xs: np.ndarray, ys: np.ndarray, ss: np.ndarray, s_m: float) -> tuple[float, float]:
    """``Path.pose_at``'s point (extrapolated past the ends)."""
    last = len(ss) - 2
    k = min(max(np.searchsorted(ss, s_m, side="right") - 1, 0), last)
    span = ss[k + 1] - ss[k]
    f = (s_m - ss[k]) / span if span > 0 else 0.0
    return xs[k] + f * (xs[k + 1] - xs[k]), ys[k] + f * (ys[k + 1] - ys[k])


@_compile
def _to_segment(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    dx, dy = bx - ax, by - ay
    span = dx * dx + dy * dy
    f = 0.0 if span == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / span))
    ex, ey = px - (ax + f * dx), py - (ay + f * dy)
    return math.sqrt(ex * ex + ey * ey)


@_compile
def span_distance(xs: np.ndarray, ys: np.ndarray, ss: np.ndarray, s_from_m: float,
                  s_to_m: float, px: float, py: float) -> tuple[float, float]:
    """:meth:`gt_plugin.geometry.Path.distance_in_span` from the path's vertices ``xs, ys`` at
    arc lengths ``ss``."""
    last = len(ss) - 2
    lo = min(max(np.searchsorted(ss, s_from_m, side="right") - 1, 0), last)
    hi = min(max(np.searchsorted(ss, s_to_m, side="right") - 1, 0), last)
    ax, ay = _pose_xy(xs, ys, ss, s_from_m)
    best = math.inf
    for k in range(lo + 1, hi + 1):
        best = min(best, _to_segment(px, py, ax, ay, xs[k], ys[k]))
        ax, ay = xs[k], ys[k]
    bx, by = _pose_xy(xs, ys, ss, s_to_m)
    best = min(best, _to_segment(px, py, ax, ay, bx, by))
    stretch = 0.0
    for k in range(lo, hi + 1):
        dx, dy = xs[k + 1] - xs[k], ys[k + 1] - ys[k]
        length = math.sqrt(dx * dx + dy * dy)
        span = ss[k + 1] - ss[k]
        if span > 0:
            stretch = max(stretch, length / span)
        elif length > 0:
            return best, math.inf
    return best, stretch


def warm_up_geometry() -> None:
    """Load (or compile, the first time) the kernels, so no timed step pays for it."""
    a = np.array([0.0, 1.0])
    span_distance(a, a, a, 0.0, 1.0, 0.5, 0.5)
    across_span(a, a, a, 0.0, 1.0, 0.5, 0.5, 0.0, 1.0, 1.0, 0.5, 0.5)
    footprint_within(a, a, 0.5, 0.5, 0.0, 1.0, 1.0, 0.5)
    footprint_distance(a, a, 0.5, 0.5, 0.0, 1.0, 1.0)
    rows, grid = np.zeros(1, np.int64), np.zeros((1, 1))
    place_and_reach(rows, a[:1], a[:1], a[:1], 1.0, 1.0, a[:1], rows, rows, grid, grid,
                    np.zeros((1, 1), np.int64), np.zeros((1, 1), np.int64),
                    np.zeros(1, np.bool_), 1, 1)


@_compile
def _seg_seg(px: float, py: float, qx: float, qy: float, ax: float, ay: float, bx: float,
             by: float) -> float:
    """Shortest distance between segments pq and ab (0 where they cross)."""
    d1 = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
    d2 = (bx - ax) * (qy - ay) - (by - ay) * (qx - ax)
    d3 = (qx - px) * (ay - py) - (qy - py) * (ax - px)
    d4 = (qx - px) * (by - py) - (qy - py) * (bx - px)
    if ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0)):
        return 0.0
    return min(_pt_seg(px, py, ax, ay, bx, by), _pt_seg(qx, qy, ax, ay, bx, by),
               _pt_seg(ax, ay, px, py, qx, qy), _pt_seg(bx, by, px, py, qx, qy))


@_compile
def _pt_seg(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    """A point's distance to segment ab (``hypot``: libm's; before it was compiled, CPython's,
    which may differ in the last bit)."""
    dx, dy = bx - ax, by - ay
    span = dx * dx + dy * dy
    f = 0.0 if span == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / span))
    return math.hypot(px - (ax + f * dx), py - (ay + f * dy))


@_compile
def _footprint_to_segment(x: float, y: float, h: float, half_l: float, half_w: float,
                          ax: float, ay: float, bx: float, by: float) -> float:
    """The footprint's distance to one segment: 0 if an end is inside it, else the nearest of its
    four edges (corners in ``footprint._corners``' order)."""
    c, s = math.cos(h), math.sin(h)
    for px, py in ((ax, ay), (bx, by)):
        u, v = (px - x) * c + (py - y) * s, -(px - x) * s + (py - y) * c
        if abs(u) <= half_l and abs(v) <= half_w:
            return 0.0
    cx = np.empty(5)
    cy = np.empty(5)
    k = 0
    for a, b in ((half_l, half_w), (half_l, -half_w), (-half_l, -half_w), (-half_l, half_w)):
        cx[k] = x + c * a - s * b
        cy[k] = y + s * a + c * b
        k += 1
    cx[4], cy[4] = cx[0], cy[0]
    best = math.inf
    for e in range(4):
        best = min(best, _seg_seg(cx[e], cy[e], cx[e + 1], cy[e + 1], ax, ay, bx, by))
        if best == 0.0:
            return 0.0
    return best


@_compile
def footprint_distance(px: np.ndarray, py: np.ndarray, x: float, y: float, heading: float,
                       length_m: float, width_m: float) -> float:
    """:func:`gt_plugin.geometry.footprint.footprint_to_polyline_m` of the polyline ``px, py``:
    0 if a vertex is inside the footprint, else the nearest segment's distance (inf for none)."""
    c, s = math.cos(heading), math.sin(heading)
    half_l, half_w = length_m / 2, width_m / 2
    for k in range(len(px)):  # a stretch of the path inside the footprint
        u, v = (px[k] - x) * c + (py[k] - y) * s, -(px[k] - x) * s + (py[k] - y) * c
        if abs(u) <= half_l and abs(v) <= half_w:
            return 0.0
    best = math.inf
    for k in range(len(px) - 1):
        best = min(best, _footprint_to_segment(x, y, heading, half_l, half_w, px[k], py[k],
                                               px[k + 1], py[k + 1]))
        if best == 0.0:
            return 0.0
    return best


@_compile
def across_span(xs: np.ndarray, ys: np.ndarray, ss: np.ndarray, s_from_m: float,
                s_to_m: float, x: float, y: float, heading: float, length_m: float,
                width_m: float, limit_m: float, step_m: float) -> int:
    """Whether a footprint at (x, y, heading) is within ``limit_m`` of a path's samples every
    ``step_m`` or less from ``s_from_m`` to ``s_to_m`` (``Path.pose_at`` points; the path's
    vertices ``xs, ys`` at arc lengths ``ss``), and how it was decided: 1 / 0 (across / not) by
    the bound on the centre's distance to the span, 3 / 2 measured against the samples.

    :func:`gt_plugin.perception.scene.across_path`'s whole computation, compiled: the bound, then
    ``footprint_within_m`` over the samples, the same operations in the same order."""
    n = max(int((s_to_m - s_from_m) / step_m), 1)
    # the last sample may land an ulp past s_to (past a vertex where the poses jump): the bound
    # covers every sample
    s_last = s_from_m + n * (s_to_m - s_from_m) / n
    centre, stretch = span_distance(xs, ys, ss, s_from_m, max(s_to_m, s_last), x, y)
    # a chord between samples is within half its length of the path, and the footprint within
    # half its diagonal of its centre; the slack absorbs rounding of the samples' positions
    half_chord = 0.5 * stretch * (s_to_m - s_from_m) / n
    if centre + half_chord + ROUNDING_M < limit_m:
        return 1  # every point of the path is within a half chord of the samples' polyline
    half_l, half_w = length_m / 2, width_m / 2
    diagonal = math.hypot(half_l, half_w)
    if centre - half_chord - diagonal - ROUNDING_M >= limit_m:
        return 0
    px = np.empty(n + 1)
    py = np.empty(n + 1)
    for k in range(n + 1):
        px[k], py[k] = _pose_xy(xs, ys, ss, s_from_m + k * (s_to_m - s_from_m) / n)
    return 3 if footprint_within(px, py, x, y, heading, length_m, width_m, limit_m) else 2


@_compile
def footprint_within(px: np.ndarray, py: np.ndarray, x: float, y: float, heading: float,
                     length_m: float, width_m: float, limit_m: float) -> bool:
    """:func:`gt_plugin.geometry.footprint.footprint_within_m` of the polyline ``px, py`` (two
    points or more), the same operations in the same order: each segment's distance to the
    centre first, the footprint's edges measured only where that leaves it open."""
    n = len(px) - 1
    half_l, half_w = length_m / 2, width_m / 2
    to_centre = np.empty(n)
    nearest = math.inf
    for k in range(n):
        ax, ay = px[k], py[k]
        dx, dy = px[k + 1] - ax, py[k + 1] - ay
        span = dx * dx + dy * dy
        f = ((x - ax) * dx + (y - ay) * dy) / span if span > 0 else 0.0
        f = min(max(f, 0.0), 1.0)
        ex, ey = (ax + f * dx) - x, (ay + f * dy) - y
        to_centre[k] = math.sqrt(ex * ex + ey * ey)
        nearest = min(nearest, to_centre[k])
    if nearest < limit_m:
        return True
    diagonal = math.hypot(half_l, half_w)
    if nearest - diagonal >= limit_m:
        return False
    # a segment whose centre distance less the half diagonal is beyond the limit (with a margin
    # for rounding) is beyond it from every edge too: only the others can decide
    for k in range(n):
        if to_centre[k] - diagonal < limit_m + ROUNDING_M and _footprint_to_segment(
                x, y, heading, half_l, half_w, px[k], py[k], px[k + 1], py[k + 1]) < limit_m:
            return True
    return False


@_compile
def place_and_reach(rows: np.ndarray, lane_pos_m: np.ndarray, length_m: np.ndarray,
                    speed_mps: np.ndarray, horizon_s: float, fixed_m: float,
                    offset_m: np.ndarray, first: np.ndarray, count: np.ndarray,
                    start_m: np.ndarray, chain_m: np.ndarray, junction: np.ndarray,
                    approach: np.ndarray, game: np.ndarray, n_junctions: int, n_approaches: int
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                               np.ndarray]:
    """Every vehicle's place and reach, and what the junction index gets.

    Parameters
    ----------
    rows
        Each vehicle's row in the table (``n`` vehicles, in the world's order).
    lane_pos_m, length_m, speed_mps
        Each vehicle's front on its lane [m], length [m] and speed [m/s].
    horizon_s, fixed_m
        The widest game model's horizon [s] and the reach added to every vehicle's (its
        interaction range in world metres) [m].
    offset_m, first, count, start_m, chain_m, junction, approach, game
        The table's columns (by row): the vehicle's lane's offset on its path (NaN: no path),
        the first passage not left (updated here), the number of passages, each passage's
        chain start on the path [m], chain length [m], junction number and approach number (its
        junction and approach lane together), and whether the vehicle is a game vehicle.
    n_junctions, n_approaches
        How many junction and approach numbers the table has given.

    Returns
    -------
    tuple
        ``s`` (each vehicle's centre along its path [m], NaN without a path), ``reach`` [m],
        ``moved`` (its first passage not left changed), and the index's entries in order:
        vehicle (position in ``rows``), passage (position in its row) and distance to the
        chain's start [m]. Only the junctions some game vehicle reaches are indexed, and of
        the vehicles approaching one on a lane only those nearest its start (all of them if
        they tie), at the place of the lane's first approacher: what
        :meth:`~gt_plugin.geometry.junctions.JunctionIndex.add` keeps of the whole sequence,
        in the order it keeps it.
    """
    n = len(rows)
    s_out = np.empty(n)
    reach_out = np.empty(n)
    moved = np.zeros(n, np.bool_)
    reaching = np.zeros(n, np.bool_)
    wanted = np.zeros(n_junctions, np.bool_)
    any_wanted = False
    total = 0
    for i in range(n):
        r = rows[i]
        off = offset_m[r]
        if off != off:  # no path: SUMO drives it, nobody's partner
            s_out[i] = np.nan
            reach_out[i] = np.nan
            continue
        length = length_m[i]
        s = off + lane_pos_m[i] - length / 2
        reach = speed_mps[i] * horizon_s + fixed_m + length
        s_out[i] = s
        reach_out[i] = reach
        # passages left behind (rear past the chain's end) are a prefix: skip it, kept from
        # the step before (moved back should the vehicle ever be behind one again)
        k = first[r]
        c = count[r]
        while k > 0 and start_m[r, k - 1] + chain_m[r, k - 1] + length >= s:
            k -= 1
        while k < c and start_m[r, k] + chain_m[r, k] + length < s:
            k += 1
        if k != first[r]:
            first[r] = k
            moved[i] = True
        if k == c or start_m[r, k] - s > reach:
            continue  # no junction within reach
        reaching[i] = True
        total += c - k
        if game[r]:
            for m in range(k, c):
                if start_m[r, m] - s > reach:
                    break
                wanted[junction[r, m]] = True
                any_wanted = True
    if not any_wanted:
        total = 0
    # the whole sequence the index would be given, then what it keeps of it
    seq_vehicle = np.empty(total, np.int64)
    seq_passage = np.empty(total, np.int64)
    seq_to_start = np.empty(total)
    seq_approach = np.empty(total, np.int64)  # -1: inside (every one kept)
    nearest = np.full(n_approaches, np.inf)
    e = 0
    if any_wanted:
        for i in range(n):
            if not reaching[i]:
                continue
            r = rows[i]
            s = s_out[i]
            reach = reach_out[i]
            for m in range(first[r], count[r]):
                to_start = start_m[r, m] - s
                if to_start > reach:
                    break
                if wanted[junction[r, m]]:
                    seq_vehicle[e] = i
                    seq_passage[e] = m
                    seq_to_start[e] = to_start
                    if to_start <= 0:
                        seq_approach[e] = -1
                    else:
                        a = approach[r, m]
                        seq_approach[e] = a
                        nearest[a] = min(nearest[a], to_start)
                    e += 1
    out_vehicle = np.empty(e, np.int64)
    out_passage = np.empty(e, np.int64)
    out_to_start = np.empty(e)
    done = np.zeros(n_approaches, np.bool_)
    kept = 0
    for q in range(e):
        a = seq_approach[q]
        if a >= 0:
            if done[a]:
                continue
            done[a] = True
            for q2 in range(q, e):  # this lane's nearest, in order, where its first stood
                if seq_approach[q2] == a and seq_to_start[q2] == nearest[a]:
                    out_vehicle[kept] = seq_vehicle[q2]
                    out_passage[kept] = seq_passage[q2]
                    out_to_start[kept] = seq_to_start[q2]
                    kept += 1
        else:
            out_vehicle[kept] = seq_vehicle[q]
            out_passage[kept] = seq_passage[q]
            out_to_start[kept] = seq_to_start[q]
            kept += 1
    return s_out, reach_out, moved, out_vehicle[:kept], out_passage[:kept], out_to_start[:kept]
