"""Plane geometry of two straight paths through a conflict point, and rectangle footprints.

Pure (math only). Vehicle i is at ``d_i * e_i`` where ``e_i`` points from the conflict point back
along its approach; it travels along ``-e_i``. The ego's ``e`` is +x; the other's is at the crossing
angle from it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gt_plugin.geometry.kernels import footprint_distance, footprint_within

__all__ = ["Body", "QCAR2_BODY", "pose", "footprints_overlap", "footprint_to_polyline_m",
           "footprint_within_m"]


@dataclass(frozen=True)
class Body:
    """A vehicle's rectangular footprint [m]."""

    length_m: float
    width_m: float


# QCar 2: about 0.4 m x 0.2 m (docs/model.md; Quanser publishes no exact body size). A centre
# distance below ~0.2-0.45 m overlaps, depending on the crossing geometry.
QCAR2_BODY = Body(length_m=0.4, width_m=0.2)


def pose(distance_m: float, approach_angle_rad: float) -> tuple[float, float, float]:
    """Centre (x, y) [m] and heading [rad] of a vehicle ``distance_m`` before the conflict point.

    ``approach_angle_rad`` is the direction of ``e`` (from the conflict point back to the vehicle);
    the heading is opposite to it.
    """
    ex, ey = math.cos(approach_angle_rad), math.sin(approach_angle_rad)
    return distance_m * ex, distance_m * ey, approach_angle_rad + math.pi


def _corners(x: float, y: float, heading: float, body: Body) -> list[tuple[float, float]]:
    c, s = math.cos(heading), math.sin(heading)
    hl, hw = body.length_m / 2, body.width_m / 2
    return [(x + c * a - s * b, y + s * a + c * b)
            for a, b in ((hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw))]


def footprints_overlap(pose_1: tuple[float, float, float], body_1: Body,
                       pose_2: tuple[float, float, float], body_2: Body) -> bool:
    """Whether two rectangles overlap (separating-axis test; touching counts as overlap)."""
    reach = (math.hypot(body_1.length_m, body_1.width_m)
             + math.hypot(body_2.length_m, body_2.width_m)) / 2
    if math.hypot(pose_1[0] - pose_2[0], pose_1[1] - pose_2[1]) > reach:
        return False  # beyond the circumscribed circles: the common case, decided cheaply
    r1 = _corners(*pose_1, body_1)
    r2 = _corners(*pose_2, body_2)
    for heading in (pose_1[2], pose_2[2]):
        for ax, ay in ((math.cos(heading), math.sin(heading)),
                       (-math.sin(heading), math.cos(heading))):
            p1 = [ax * x + ay * y for x, y in r1]
            p2 = [ax * x + ay * y for x, y in r2]
            if max(p1) < min(p2) or max(p2) < min(p1):
                return False
    return True


def footprint_to_polyline_m(pose_xyh: tuple[float, float, float], body: Body,
                            points: list[tuple[float, float]]) -> float:
    """Shortest distance from a rectangular footprint to a polyline [m] (0 where they cross; inf
    for no segment and no point inside): whether a vehicle standing there is across a path,
    measured, not guessed from bands (compiled:
    :func:`gt_plugin.geometry.kernels.footprint_distance`)."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return float(footprint_distance(np.ascontiguousarray(p[:, 0]),
                                    np.ascontiguousarray(p[:, 1]), pose_xyh[0], pose_xyh[1],
                                    pose_xyh[2], body.length_m, body.width_m))


def footprint_within_m(pose_xyh: tuple[float, float, float], body: Body,
                       points: list[tuple[float, float]], limit_m: float) -> bool:
    """``footprint_to_polyline_m(pose_xyh, body, points) < limit_m``, decided mostly from the
    centre's distance to each segment: the footprint is no farther from a segment than its
    centre and no nearer than the centre less half its diagonal; only the segments between the
    two are measured against the footprint's edges (compiled:
    :func:`gt_plugin.geometry.kernels.footprint_within`)."""
    if len(points) < 2:
        return footprint_to_polyline_m(pose_xyh, body, points) < limit_m
    p = np.asarray(points, dtype=float)
    return bool(footprint_within(np.ascontiguousarray(p[:, 0]), np.ascontiguousarray(p[:, 1]),
                                 pose_xyh[0], pose_xyh[1], pose_xyh[2], body.length_m,
                                 body.width_m, limit_m))
