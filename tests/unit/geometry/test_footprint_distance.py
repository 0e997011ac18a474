"""The distance from a footprint to a path where the random cases of ``test_footprint.py`` rarely
go: a path wholly inside the footprint anywhere in it, at any heading; a distance of exactly one
metre; small segments that cross; the nearest point at either end of a segment; and the quick
within-test on paths of short segments (no SUMO)."""

from __future__ import annotations

import math
import random

import pytest

from gt_plugin.geometry import Body, footprint_to_polyline_m, footprint_within_m
from gt_plugin.geometry.kernels import _seg_seg as _seg_seg_xy

CAR = Body(4.0, 2.0)


def _seg_seg(p, q, a, b) -> float:
    return _seg_seg_xy(*p, *q, *a, *b)


def _to_world(pose: tuple[float, float, float], u: float, v: float) -> tuple[float, float]:
    x, y, h = pose
    return x + u * math.cos(h) - v * math.sin(h), y + u * math.sin(h) + v * math.cos(h)


@pytest.mark.parametrize("heading", [0.0, 0.7, math.pi / 2, 2.5, -1.1])
@pytest.mark.parametrize("u0, v0, u1, v1", [
    (1.5, 0.0, 1.9, 0.1),     # near the front, within the length's last quarter
    (-1.9, 0.3, -1.6, -0.2),  # near the rear
    (0.2, 0.8, 0.6, 0.9),     # near a side, within the width's outer third
    (1.7, -0.85, 1.95, -0.95),  # in a corner
])
def test_a_path_wholly_inside_the_footprint_is_at_distance_zero(heading, u0, v0, u1, v1):
    """No edge is crossed, but the footprint covers the path: it stands across it."""
    pose = (3.0, -2.0, heading)
    path = [_to_world(pose, u0, v0), _to_world(pose, u1, v1)]
    assert footprint_to_polyline_m(pose, CAR, path) == 0.0
    assert footprint_within_m(pose, CAR, path, 1e-9)


@pytest.mark.parametrize("gap", [1.0, 0.5, 2.0])
def test_a_distance_of_exactly_a_whole_number_is_that_distance(gap):
    """Alongside a straight path, its side ``gap`` m from it (dyadic: exact)."""
    line = [(-10.0, 0.0), (10.0, 0.0)]
    assert footprint_to_polyline_m((0.0, CAR.width_m / 2 + gap, 0.0), CAR, line) == gap


@pytest.mark.parametrize("size", [1e-3, 0.1, 0.6, 1.0, 30.0])
def test_segments_that_cross_are_at_distance_zero_whatever_their_size(size):
    p, q = (0.0, -size), (0.0, size)
    a, b = (-size, 0.3 * size), (size, -0.2 * size)
    assert _seg_seg(p, q, a, b) == 0.0
    assert _seg_seg(a, b, p, q) == 0.0


@pytest.mark.parametrize("swap", [False, True])
def test_the_nearest_points_may_be_either_end_of_either_segment(swap):
    """Segment pq pointing at the middle of ab: the nearest point is its end towards ab."""
    near, far = (0.0, 1.0), (0.0, 3.0)
    p, q = (far, near) if swap else (near, far)
    a, b = (-1.0, 0.0), (1.0, 0.0)
    assert _seg_seg(p, q, a, b) == 1.0
    assert _seg_seg(a, b, p, q) == 1.0


def test_the_quick_within_test_agrees_with_the_distance_on_paths_of_short_segments():
    """Lane shapes in junctions come in short pieces (under a metre): the within-test's centre
    bound, from each piece's nearest point, must agree with the footprint's distance."""
    rng = random.Random(23)
    for _ in range(1500):
        x0, y0, h = rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-math.pi, math.pi)
        step = rng.uniform(0.2, 0.95)
        pts = [(x0 + k * step * math.cos(h), y0 + k * step * math.sin(h)) for k in range(12)]
        pose = (rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-math.pi, math.pi))
        limit = rng.uniform(0.0, 4.0)
        exact = footprint_to_polyline_m(pose, CAR, pts)
        assert footprint_within_m(pose, CAR, pts, limit) == (exact < limit), (pose, pts, limit)


@pytest.mark.parametrize("step", [0.3, 0.5, 0.9])
def test_a_corner_near_a_path_of_short_pieces_is_within_between_two_vertices(step):
    """A footprint whose corner points at the path, 0.1 m from it, midway between two of its
    vertices: within 0.101 m. Its centre is nearer the path's piece than either vertex, by
    enough that a centre bound taken from the vertices would call it farther than that."""
    line = [(k * step, 0.0) for k in range(-6, 7)]
    diag = math.hypot(CAR.length_m / 2, CAR.width_m / 2)
    gap = 0.1
    heading = -math.pi / 2 - math.atan2(CAR.width_m / 2, CAR.length_m / 2)  # a corner down
    pose = (step / 2, diag + gap, heading)
    assert footprint_to_polyline_m(pose, CAR, line) == pytest.approx(gap, abs=1e-9)
    limit = gap + 0.001
    assert footprint_within_m(pose, CAR, line, limit)
    by_vertex = min(math.dist(pose[:2], p) for p in line)
    assert by_vertex - diag >= limit  # the premise
