"""Footprints against an independent test of rectangle overlap, and paths' crossing angles on
segments of any length (hypothesis; no SUMO)."""

from __future__ import annotations

import cmath
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.geometry import Body, build_path, centre_s, find_conflict, footprints_overlap, \
    lane_path
from gt_plugin.geometry import PathError
from tests.unit.geometry.lanes import HandMadeLanes


def _corners(pose: tuple[float, float, float], body: Body) -> list[complex]:
    """The rectangle's corners, counter-clockwise, by complex rotation (not the module's sums)."""
    centre, turn = complex(pose[0], pose[1]), cmath.exp(1j * pose[2])
    half = [complex(body.length_m, body.width_m) / 2, complex(-body.length_m, body.width_m) / 2]
    return [centre + turn * h for h in (half[0], half[1], -half[0], -half[1])]


def _cross(a: complex, b: complex) -> float:
    return (a.conjugate() * b).imag


def _inside(p: complex, poly: list[complex]) -> bool:
    """In a convex counter-clockwise polygon, its boundary included."""
    return all(_cross(poly[(k + 1) % 4] - poly[k], p - poly[k]) >= 0 for k in range(4))


def _edges_cross(p1: complex, p2: complex, q1: complex, q2: complex) -> bool:
    d1, d2 = _cross(p2 - p1, q1 - p1), _cross(p2 - p1, q2 - p1)
    d3, d4 = _cross(q2 - q1, p1 - q1), _cross(q2 - q1, p2 - q1)
    return d1 * d2 < 0 and d3 * d4 < 0


def _overlap(pose_1, body_1, pose_2, body_2) -> bool:
    r1, r2 = _corners(pose_1, body_1), _corners(pose_2, body_2)
    if any(_inside(p, r2) for p in r1) or any(_inside(p, r1) for p in r2):
        return True
    return any(_edges_cross(r1[k], r1[(k + 1) % 4], r2[m], r2[(m + 1) % 4])
               for k in range(4) for m in range(4))


bodies = st.builds(Body, st.floats(0.2, 6.0), st.floats(0.1, 3.0))
poses = st.tuples(st.floats(-6.0, 6.0), st.floats(-6.0, 6.0), st.floats(-math.pi, math.pi))


def _margin(pose_1, body_1, pose_2, body_2) -> float:
    """How far from touching: the smallest gap between corners and the other's edges (a proxy
    that keeps near-touching cases, where rounding decides, out of the comparison)."""
    r1, r2 = _corners(pose_1, body_1), _corners(pose_2, body_2)

    def dist(p: complex, a: complex, b: complex) -> float:
        t = max(0.0, min(1.0, ((p - a) * (b - a).conjugate()).real / abs(b - a) ** 2))
        return abs(p - (a + t * (b - a)))

    return min(min(dist(p, r2[m], r2[(m + 1) % 4]) for p in r1 for m in range(4)),
               min(dist(p, r1[m], r1[(m + 1) % 4]) for p in r2 for m in range(4)))


@settings(max_examples=800)
@given(poses, bodies, poses, bodies)
def test_overlap_is_what_an_independent_polygon_test_finds(pose_1, body_1, pose_2, body_2):
    if _margin(pose_1, body_1, pose_2, body_2) < 1e-9:
        return  # touching to within rounding: either answer is the same rectangle, rounded
    expected = _overlap(pose_1, body_1, pose_2, body_2)
    assert footprints_overlap(pose_1, body_1, pose_2, body_2) is expected
    assert footprints_overlap(pose_2, body_2, pose_1, body_1) is expected


@pytest.mark.parametrize("angle", [0.0, 0.3, math.pi / 4, 1.0, math.pi / 2, 2.5, -0.7])
def test_long_thin_bodies_side_by_side_and_end_to_end(angle):
    """Far beyond the circle test's reach in one direction, touching in another."""
    b = Body(6.0, 0.5)
    along, across = cmath.exp(1j * angle), cmath.exp(1j * (angle + math.pi / 2))
    for offset, overlaps in ((across * 0.49, True), (across * 0.51, False),
                             (along * 5.99, True), (along * 6.01, False),
                             (along * 3.0 + across * 0.3, True)):
        other = (offset.real, offset.imag, angle)
        assert footprints_overlap((0.0, 0.0, angle), b, other, b) is overlaps, offset


def test_touching_counts_as_overlap():
    """The docstring: touching edges (exactly, axis-aligned) overlap; a hair apart they do not."""
    b = Body(2.0, 1.0)
    for other, overlaps in (((2.0, 0.0, 0.0), True), ((-2.0, 0.0, 0.0), True),
                            ((0.0, 1.0, 0.0), True), ((0.0, -1.0, 0.0), True),
                            ((2.0 + 1e-9, 0.0, 0.0), False), ((0.0, -1.0 - 1e-9, 0.0), False)):
        assert footprints_overlap((0.0, 0.0, 0.0), b, other, b) is overlaps, other
        assert footprints_overlap(other, b, (0.0, 0.0, 0.0), b) is overlaps, other


class Crossing(HandMadeLanes):
    """Two straight approaches through one junction at a given angle, internal lanes of a given
    length (shorter than a metre too)."""

    def __init__(self, angle: float, inner_m: float, turn: float = 0.0) -> None:
        h = inner_m / 2
        d = cmath.exp(1j * angle)
        r = cmath.exp(1j * turn)  # the whole crossing turned: neither path along an axis

        def pt(z: complex) -> tuple[float, float]:
            return ((r * z).real, (r * z).imag)

        self.shape = {"a_in": [pt(-50), pt(-h)], ":a": [pt(-h), pt(h)], "a_out": [pt(h), pt(50)],
                      "b_in": [pt(-50 * d), pt(-h * d)], ":b": [pt(-h * d), pt(h * d)],
                      "b_out": [pt(h * d), pt(50 * d)]}
        self.links = {"a_in": [("a_out", ":a")], "b_in": [("b_out", ":b")],
                      ":a": [("a_out", "")], ":b": [("b_out", "")]}


@settings(max_examples=200)
@given(st.floats(0.2, math.pi - 0.2), st.sampled_from([0.3, 0.8, 1.0, 2.5, 9.0]),
       st.floats(-math.pi, math.pi))
def test_a_crossing_is_found_at_its_angle_whatever_the_internal_lanes_length(angle, inner, turn):
    lanes = Crossing(angle, inner, turn)
    a = build_path(lanes, "a_in", ["a_in", "a_out"])
    b = build_path(lanes, "b_in", ["b_in", "b_out"])
    c = find_conflict(a, b)
    assert c is not None
    assert c.angle_rad == pytest.approx(angle, abs=1e-9)
    assert c.point == pytest.approx((0.0, 0.0), abs=1e-7)
    approach = 50.0 - inner / 2
    assert c.s_a == pytest.approx(approach + inner / 2) and c.s_b == pytest.approx(c.s_a)


def test_a_vehicles_centre_is_half_its_length_behind_its_front_on_its_path():
    lanes = Crossing(math.pi / 2, 2.0)
    a = build_path(lanes, "a_in", ["a_in", "a_out"])
    # front 3 m into the internal lane (which starts 49 m along): centre 1.5 m behind it
    assert centre_s(a, "v", ":a", 3.0, 3.0) == pytest.approx(49.0 + 3.0 - 1.5)
    assert centre_s(a, "v", "a_in", 10.0, 4.0) == pytest.approx(8.0)
    with pytest.raises(PathError) as err:
        centre_s(a, "v", "b_in", 1.0, 4.0)
    assert str(err.value) == "vehicle 'v' is on lane 'b_in', off its path"


class Bent(HandMadeLanes):
    """Two lanes, the first a bent polyline of short and long segments, the second straight."""

    def __init__(self) -> None:
        self.shape = {"p": [(0.0, 0.0), (0.3, 0.4), (0.6, 0.8), (3.6, 4.8)],
                      "q": [(3.6, 4.8), (3.6, 10.8)]}
        self.links = {"p": [("q", "")]}


def _walk(points, s):
    """The point at arc length s along the polyline, walked segment by segment (extrapolated
    along the first and the last segment beyond the ends)."""
    segs = list(zip(points, points[1:]))
    for k, (a, b) in enumerate(segs):
        length = math.dist(a, b)
        if s <= length or k == len(segs) - 1:
            if s < 0 and k > 0:
                continue
            t = s / length
            return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]),
                    math.atan2(b[1] - a[1], b[0] - a[0]))
        s -= length
    raise AssertionError


def test_poses_and_lanes_along_a_bent_path():
    path = lane_path(Bent(), ["p", "q"])
    pts = [(0.0, 0.0), (0.3, 0.4), (0.6, 0.8), (3.6, 4.8), (3.6, 10.8)]
    for s in (-1.0, 0.0, 0.2, 0.5, 0.75, 1.0, 2.5, 4.99, 5.0, 5.5, 11.0, 13.0):
        assert path.pose_at(s) == pytest.approx(_walk(pts, s), abs=1e-12), s
    # the lane and the position along it: p is 0.5 + 0.5 + 5 = 6 m long, q starts there
    assert path.lane_at(0.0) == ("p", 0.0) and path.lane_at(5.5) == ("p", 5.5)
    assert path.lane_at(6.0) == ("q", 0.0) and path.lane_at(8.0) == ("q", 2.0)
    assert path.lane_at(-1.0) == ("p", -1.0)  # before the start: the first lane, extrapolated
