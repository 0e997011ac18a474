"""Where two segments cross, against exact rational arithmetic, and at the edges of its tolerance:
the answer does not depend on which segment is asked about first (no SUMO)."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.geometry.paths import _segment_hit

EPS = 1e-9  # the tolerance of a hit beyond a segment's end, as a fraction of the segment


def _exact_hit(p, p2, q, q2):
    """(t, u) of the crossing by exact arithmetic (ends included), None if none or parallel."""
    p, p2, q, q2 = ([Fraction(c) for c in pt] for pt in (p, p2, q, q2))
    r = (p2[0] - p[0], p2[1] - p[1])
    s = (q2[0] - q[0], q2[1] - q[1])
    den = r[0] * s[1] - r[1] * s[0]
    if den == 0:
        return None
    qp = (q[0] - p[0], q[1] - p[1])
    t = (qp[0] * s[1] - qp[1] * s[0]) / den
    u = (qp[0] * r[1] - qp[1] * r[0]) / den
    return (t, u) if 0 <= t <= 1 and 0 <= u <= 1 else None


ints = st.integers(-6, 6).map(float)
points = st.tuples(ints, ints)


@settings(max_examples=400)
@given(points, points, points, points)
def test_a_hit_on_a_small_grid_is_the_exact_crossing(p, p2, q, q2):
    """On integer coordinates rounding cannot decide: the hit is the exact one, ends included."""
    got = _segment_hit(p, p2, q, q2)
    want = _exact_hit(p, p2, q, q2)
    if want is None:
        assert got is None
    else:
        assert got is not None and got == pytest.approx((float(want[0]), float(want[1])),
                                                        abs=1e-12)


def _vertical_at(x: float):
    """A unit segment along x and a vertical one at x crossing it: t is exactly ``x`` (also for
    values at the tolerance's edges), u is 0.5."""
    p, p2, q, q2 = (0.0, 0.0), (1.0, 0.0), (x, -1.0), (x, 1.0)
    return p, p2, q, q2


@pytest.mark.parametrize("x", [-1.0, -2 * EPS, -EPS, 0.0, 0.5, 1.0, 1 + EPS, 1 + 2 * EPS, 1.5])
def test_which_segment_is_asked_first_does_not_change_the_answer(x):
    """Swapping the two segments swaps (t, u) and nothing else, at the tolerance's edges too."""
    p, p2, q, q2 = _vertical_at(x)
    one = _segment_hit(p, p2, q, q2)
    other = _segment_hit(q, q2, p, p2)
    assert (one is None) == (other is None), (one, other)
    if one is not None:
        assert one == (other[1], other[0])


@pytest.mark.parametrize("x, hit", [(0.0, True), (1.0, True), (0.5, True), (-1e-3, False),
                                    (1.001, False), (1.5, False), (-1.0, False)])
def test_touching_at_an_end_is_a_hit_missing_is_not(x, hit):
    """A segment that ends on the other (a shared vertex) hits it; one a millimetre short not."""
    p, p2, q, q2 = _vertical_at(x)
    for got in (_segment_hit(p, p2, q, q2), _segment_hit(q, q2, p, p2)):
        assert (got is not None) is hit, got
        if hit:
            assert sorted(got) == pytest.approx(sorted((x, 0.5)))


def test_a_perpendicular_crossing_counts_down_to_the_parallel_tolerance():
    """A 1e-12 m segment straight across a 1 m one (their cross product is 1e-12, the threshold
    below which segments count as parallel): crossing in the middle of both. An absurd size,
    but the two are perpendicular, not parallel."""
    assert _segment_hit((-0.5e-12, 0.0), (0.5e-12, 0.0), (0.0, -0.5), (0.0, 0.5)) == (0.5, 0.5)
    assert _segment_hit((0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)) is None  # collinear
    assert _segment_hit((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)) is None  # parallel
