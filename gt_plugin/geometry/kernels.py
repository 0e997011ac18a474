"""Compiled (numba) geometry for the SUMO loop's hot path: a point's distance to a stretch of a
path, and whether a standing footprint is across a stretch of a path
(:func:`gt_plugin.perception.scene.across_path`: the quick bound, then the samples measured).

Pure (numpy and numba). ``Path.pose_at``'s interpolation, with a square root for ``hypot``
(rounding the bound it feeds allows for).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["span_distance", "across_span", "footprint_within", "footprint_distance",
           "warm_up_geometry", "ROUNDING_M"]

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
