"""Whether a footprint standing still is across another vehicle's path (``across_path``): the quick
decisions from the centre's distance to the path give the answer of the definition (the path
sampled every half metre or less, the footprint's distance to the samples' polyline against the
limit), on random paths and poses and on the corners where the samples cut the path; and the
compiled distance the bound reads against the span's polyline written out (no SUMO)."""

from __future__ import annotations

import bisect
import math
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.geometry import Body, Path, footprint_to_polyline_m
from gt_plugin.perception.scene import ACROSS_MARGIN_M, SAMPLE_STEP_M, across_path


def _by_definition(pose, length_m, width_m, path, s_from, s_to, half_width_m) -> bool:
    """The definition, written out: samples at most 0.5 m apart from ``s_from`` to ``s_to``, the
    footprint's distance to their polyline below the half width plus the margin."""
    n = max(int((s_to - s_from) / 0.5), 1)
    samples = [path.pose_at(s_from + k * (s_to - s_from) / n)[:2] for k in range(n + 1)]
    return footprint_to_polyline_m(pose, Body(length_m, width_m), samples) \
        < half_width_m + ACROSS_MARGIN_M


def _to_polyline(p: tuple[float, float], pts: list[tuple[float, float]]) -> float:
    """A point's distance to a polyline (each segment's nearest point)."""
    best = math.inf
    for (ax, ay), (bx, by) in zip(pts, pts[1:]):
        dx, dy = bx - ax, by - ay
        span = dx * dx + dy * dy
        f = 0.0 if span == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / span))
        best = min(best, math.hypot(p[0] - ax - f * dx, p[1] - ay - f * dy))
    return best


def _piece(path: Path, s_from: float, s_to: float) -> tuple[list[tuple[float, float]], float]:
    """The span's polyline (the poses at both ends, the vertices between) and its stretch (the
    largest plane length per arc length of the segments it uses; inf across a jump)."""
    s, pts = path.s, path.points
    last = len(s) - 2
    lo = min(max(bisect.bisect_right(s, s_from) - 1, 0), last)
    hi = min(max(bisect.bisect_right(s, s_to) - 1, 0), last)
    out = [path.pose_at(s_from)[:2], *pts[lo + 1:hi + 1], path.pose_at(s_to)[:2]]
    stretch = 0.0
    for k in range(lo, hi + 1):
        length, span = math.dist(pts[k], pts[k + 1]), s[k + 1] - s[k]
        if span > 0:
            stretch = max(stretch, length / span)
        elif length > 0:
            return out, math.inf
    return out, stretch


def _path(shapes: list[list[tuple[float, float]]], stretch: list[float]) -> Path:
    """A path of lanes with these shapes, each lane's length its shape's length times a factor
    (SUMO's lane lengths differ from their shapes')."""
    offsets, lengths, off = [], [], 0.0
    for k, (shape, f) in enumerate(zip(shapes, stretch)):
        length = sum(math.dist(a, b) for a, b in zip(shape, shape[1:])) * f
        offsets.append((f"l{k}", off))
        lengths.append(length)
        off += length
    return Path(tuple(o[0] for o in offsets), tuple(offsets), tuple(lengths),
                tuple(tuple(s) for s in shapes))


def _random_path(rng: random.Random) -> Path:
    """Lanes of random polylines, their lengths their shapes' times a factor; now and then a
    repeated vertex, or a lane of length 0 with a shape (the poses jump across it)."""
    x, y, h = 0.0, 0.0, rng.uniform(-math.pi, math.pi)
    shapes = []
    for _ in range(rng.randint(1, 3)):
        shape = [(x, y)]
        for _ in range(rng.randint(1, 5)):
            h += rng.choice([0.0, rng.uniform(-1.6, 1.6)])
            step = rng.choice([0.3, 1.0, 4.0, rng.uniform(0.05, 12.0)])
            if rng.random() < 0.05:
                step = 0.0
            x, y = x + step * math.cos(h), y + step * math.sin(h)
            shape.append((x, y))
        shapes.append(shape)
    factors = [rng.choice([1.0, rng.uniform(0.6, 1.6), 0.0 if rng.random() < 0.1 else 1.0])
               for _ in shapes]
    return _path(shapes, factors)


def test_the_quick_answer_is_the_definitions_on_random_paths_and_poses():
    """20,000 cases around random lane paths, most of them near the limit (a footprint put at a
    random point of the path and pushed out by about the limit, where the bounds decide least);
    the compiled kernel says how it decided (by a bound, or measured)."""
    measured = []
    rng = random.Random(5)
    for _ in range(20_000):
        path = _random_path(rng)
        end = path.offsets[-1][1] + path.lengths[-1]
        s_from = rng.uniform(-3.0, end + 1.0)
        s_to = s_from + rng.choice([0.2, 0.5, 0.7, rng.uniform(0.0, 30.0)])
        length, width = rng.choice([(4.5, 1.8), (0.4, 0.2), (12.0, 2.5)])
        half = rng.uniform(0.1, 1.5)
        px, py, ph = path.pose_at(rng.uniform(s_from, s_to))
        push = half + ACROSS_MARGIN_M + rng.choice([0.0, width / 2, length / 2,
                                                     rng.uniform(-1.0, 8.0)])
        turn = rng.uniform(-math.pi, math.pi)
        pose = (px + push * math.cos(ph + turn), py + push * math.sin(ph + turn),
                rng.uniform(-math.pi, math.pi))
        got = across_path(pose, length, width, path, s_from, s_to, half)
        assert got == _by_definition(pose, length, width, path, s_from, s_to, half), (
            pose, length, width, path, s_from, s_to, half)
        if path.footprint_near_span(pose, length, width, s_from, s_to, half + ACROSS_MARGIN_M,
                                    SAMPLE_STEP_M) >= 2:
            measured.append(1)  # decided by measuring the samples, not by a bound
    assert 2_000 < len(measured) < 18_000  # both kinds were drawn: decided by a bound, measured


def test_a_last_sample_an_ulp_past_the_span_beyond_a_jump_is_covered():
    """``s_from + n (s_to - s_from) / n`` may round past ``s_to``: with ``s_to`` an ulp before a
    lane of no length (the poses jump 5 m there), the last sample is beyond the jump, next to
    the footprint; a bound over the span alone would miss it (found in review)."""
    path = Path(("a", "b", "c"), (("a", 0.0), ("b", 10.0), ("c", 10.0)), (10.0, 0.0, 10.0),
                (((0.0, 0.0), (10.0, 0.0)), ((10.0, 0.0), (10.0, 5.0)),
                 ((10.0, 5.0), (20.0, 5.0))))
    s_from, s_to = 3.3911126234860385, math.nextafter(10.0, 0.0)
    n = max(int((s_to - s_from) / 0.5), 1)
    assert s_from + n * (s_to - s_from) / n >= 10.0  # the premise: past the jump
    pose = (10.5, 5.0, 0.0)
    assert _by_definition(pose, 1.0, 1.0, path, s_from, s_to, 0.5)
    assert across_path(pose, 1.0, 1.0, path, s_from, s_to, 0.5)


# a right-angle corner at (10, 0); samples from 0.25 every 0.5 m land at 9.75 and 10.25, whose
# chord cuts the corner 0.177 m inside it
CORNER = _path([[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)]], [1.0])
TINY = (0.01, 0.01)


@pytest.mark.parametrize("outside", [0.05, 0.2, 1.0])
def test_just_outside_a_corner_the_samples_are_farther_than_the_path(outside):
    """Outside the corner the path is nearer than the samples' polyline, by up to the chord's
    sag: a limit between the two is not reached."""
    a = outside / math.sqrt(2)
    pose = (10.0 + a, -a, 0.3)
    limit = outside + 0.09
    assert _to_polyline(pose[:2], _piece(CORNER, 0.25, 20.25)[0]) < limit  # the premise
    assert not _by_definition(pose, *TINY, CORNER, 0.25, 20.25, limit - ACROSS_MARGIN_M)
    assert not across_path(pose, *TINY, CORNER, 0.25, 20.25, limit - ACROSS_MARGIN_M)


def test_inside_a_corner_the_samples_are_nearer_than_the_path():
    """Inside the corner, on the chord: the samples' polyline passes through the footprint
    while the path is 0.125 m away."""
    pose = (10.0 - 0.125, 0.125, 0.0)
    limit = 0.06
    assert _to_polyline(pose[:2], _piece(CORNER, 0.25, 20.25)[0]) > limit  # the premise
    assert _by_definition(pose, *TINY, CORNER, 0.25, 20.25, limit - ACROSS_MARGIN_M + 1e-12)
    assert across_path(pose, *TINY, CORNER, 0.25, 20.25, limit - ACROSS_MARGIN_M + 1e-12)


@given(st.floats(-5.0, 40.0), st.floats(0.0, 30.0), st.floats(0.5, 1.5))
@settings(max_examples=300, deadline=None)
def test_every_pose_in_a_span_is_on_it_and_moves_at_most_the_stretch(s_from, span, f):
    """What the bound rests on, asked of the compiled distance itself."""
    path = _path([[(0.0, 0.0), (3.0, 4.0), (3.0, 9.0)], [(3.0, 9.0), (-2.0, 9.0), (-2.0, 14.0)]],
                 [f, 1.0 / f])
    s_to = s_from + span
    ss = [s_from + span * k / 50 for k in range(51)]
    poses = [path.pose_at(s)[:2] for s in ss]
    stretch = path.distance_in_span(poses[0], s_from, s_to)[1]
    for p in poses:
        assert path.distance_in_span(p, s_from, s_to)[0] < 1e-9
    for (p, q), (s, t) in zip(zip(poses, poses[1:]), zip(ss, ss[1:])):
        assert math.dist(p, q) <= stretch * (t - s) + 1e-9
    # a lane of length f times its shape's moves 1/f per metre of arc length
    assert min(abs(stretch - 1.0 / f), abs(stretch - f)) < 1e-9


def test_the_compiled_span_distance_is_the_spans_polyline():
    """The loop's compiled bound against the span's polyline written out, on random paths and
    spans."""
    rng = random.Random(8)
    for _ in range(3000):
        path = _random_path(rng)
        end = path.offsets[-1][1] + path.lengths[-1]
        s_from = rng.uniform(-3.0, end + 3.0)
        s_to = s_from + rng.choice([0.0, 0.5, rng.uniform(0.0, 40.0)])
        point = (rng.uniform(-30, 30), rng.uniform(-30, 30))
        piece, stretch = _piece(path, s_from, s_to)
        got, got_stretch = path.distance_in_span(point, s_from, s_to)
        assert got == pytest.approx(_to_polyline(point, piece), rel=1e-12, abs=1e-12)
        assert got_stretch == pytest.approx(stretch, rel=1e-12)


def test_a_lane_of_no_length_with_a_shape_has_no_bounded_stretch():
    """Poses jump across a segment of zero arc length: no bound, every answer measured."""
    path = Path(("a", "b"), (("a", 0.0), ("b", 5.0)), (5.0, 0.0),
                (((0.0, 0.0), (5.0, 0.0)), ((5.0, 0.0), (5.0, 3.0))))
    assert _piece(path, 1.0, 7.0)[1] == math.inf
    assert path.distance_in_span((0.0, 0.0), 1.0, 7.0)[1] == math.inf
    for y in (-2.0, 0.5, 2.0, 4.0):
        pose = (7.0, y, 0.0)
        assert across_path(pose, 1.0, 1.0, path, 1.0, 7.0, 0.5) == _by_definition(
            pose, 1.0, 1.0, path, 1.0, 7.0, 0.5)
