import math

from gt_plugin.geometry import QCAR2_BODY, Body, footprints_overlap, pose


def test_pose_places_vehicles_on_their_approach():
    x, y, h = pose(1.0, math.pi / 2)
    assert (round(x, 12), y) == (0.0, 1.0)
    assert math.isclose(h, 3 * math.pi / 2)


def test_overlap_at_the_centre_and_none_far_apart():
    b = QCAR2_BODY
    assert footprints_overlap(pose(0.0, 0.0), b, pose(0.0, math.pi / 2), b)
    assert not footprints_overlap(pose(1.0, 0.0), b, pose(1.0, math.pi / 2), b)


def test_overlap_boundary_for_perpendicular_paths():
    # ego along x at the centre; other along y: overlap iff its body reaches the ego's half-width
    b = Body(0.4, 0.2)
    reach = b.width_m / 2 + b.length_m / 2
    assert footprints_overlap(pose(0.0, 0.0), b, pose(reach - 1e-6, math.pi / 2), b)
    assert not footprints_overlap(pose(0.0, 0.0), b, pose(reach + 1e-6, math.pi / 2), b)


def test_separating_axis_catches_a_rotated_miss():
    b = Body(0.4, 0.2)
    # corners close but rectangles separated along a diagonal axis
    assert not footprints_overlap((0.0, 0.0, 0.0), b, (0.42, 0.25, math.pi / 4), b)


def _brute_distance(pose_xyh, body, points, n=400):
    """Sampled distance from the rectangle's area to the polyline (an independent check)."""
    x, y, h = pose_xyh
    c, s = math.cos(h), math.sin(h)
    best = math.inf
    for a, b in zip(points, points[1:]):
        for k in range(n + 1):
            px, py = a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n
            u, v = (px - x) * c + (py - y) * s, -(px - x) * s + (py - y) * c
            du = max(abs(u) - body.length_m / 2, 0.0)
            dv = max(abs(v) - body.width_m / 2, 0.0)
            best = min(best, math.hypot(du, dv))
    return best


def test_distance_from_a_footprint_to_a_path_is_zero_across_it_and_exact_beside_it():
    from gt_plugin.geometry import footprint_to_polyline_m

    car = Body(5.0, 2.0)
    line = [(-10.0, 0.0), (10.0, 0.0)]
    assert footprint_to_polyline_m((0.0, 0.0, math.pi / 2), car, line) == 0.0  # across it
    assert footprint_to_polyline_m((0.0, 4.0, 0.0), car, line) == 4.0 - 1.0  # alongside
    assert math.isclose(footprint_to_polyline_m((0.0, 4.0, math.pi / 2), car, line), 1.5)
    # a path that passes wholly inside the footprint (no edge crossed) still counts as across
    assert footprint_to_polyline_m((0.0, 0.0, 0.0), car, [(-1.0, 0.0), (1.0, 0.2)]) == 0.0


def test_the_distance_matches_a_sampled_one_for_random_poses():
    import random

    from gt_plugin.geometry import footprint_to_polyline_m

    rng = random.Random(7)
    car = Body(4.5, 1.8)
    for _ in range(200):
        pts = [(rng.uniform(-8, 8), rng.uniform(-8, 8)) for _ in range(rng.randint(2, 4))]
        pose_ = (rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-math.pi, math.pi))
        got = footprint_to_polyline_m(pose_, car, pts)
        want = _brute_distance(pose_, car, pts)
        assert got <= want + 1e-9 and want - got < 0.05, (pose_, pts, got, want)


def test_the_quick_within_test_agrees_with_the_distance_everywhere():
    import random

    from gt_plugin.geometry import footprint_to_polyline_m, footprint_within_m

    rng = random.Random(11)
    car = Body(4.5, 1.8)
    for _ in range(3000):
        pts = [(rng.uniform(-8, 8), rng.uniform(-8, 8)) for _ in range(rng.randint(1, 6))]
        if rng.random() < 0.1:
            pts.append(pts[-1])  # a repeated point: a zero-length segment
        pose_ = (rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-math.pi, math.pi))
        limit = rng.uniform(0.0, 4.0)
        assert footprint_within_m(pose_, car, pts, limit) == (
            footprint_to_polyline_m(pose_, car, pts) < limit), (pose_, pts, limit)
