"""Compiled (numba) geometry for the SUMO loop's hot path: a point's distance to a stretch of a
path, the quick bound of :func:`gt_plugin.perception.scene.across_path`.

Pure (numpy and numba). ``Path.pose_at``'s interpolation, with a square root for ``hypot``
(rounding the bound it feeds allows for).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["span_distance", "warm_up_geometry"]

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
