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
