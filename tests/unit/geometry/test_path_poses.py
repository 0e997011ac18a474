"""Poses along paths that turn at their first vertex, repeat a vertex or have a lane of zero length
(hand-worked points, no SUMO)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.geometry import lane_path
from tests.unit.geometry.lanes import HandMadeLanes


class Lanes(HandMadeLanes):
    def __init__(self, shape: dict[str, list[tuple[float, float]]],
                 lengths: dict[str, float] | None = None) -> None:
        self.shape, self.links = shape, {}
        self._lengths = lengths or {}

    def lane_length(self, lane: str) -> float:
        if lane in self._lengths:
            return self._lengths[lane]
        return super().lane_length(lane)


def test_poses_on_the_first_segment_of_a_path_that_turns_are_on_that_segment():
    """An L: 3 m east, then 4 m north. Before the corner (and extrapolated before the start) the
    pose is on the first leg, heading east; after it on the second, heading north."""
    path = lane_path(Lanes({"l": [(0.0, 0.0), (3.0, 0.0), (3.0, 4.0)]}), ["l"])
    for s, want in ((0.0, (0.0, 0.0, 0.0)), (1.0, (1.0, 0.0, 0.0)), (2.9, (2.9, 0.0, 0.0)),
                    (-1.0, (-1.0, 0.0, 0.0)), (3.0, (3.0, 0.0, math.pi / 2)),
                    (5.0, (3.0, 2.0, math.pi / 2)), (8.0, (3.0, 5.0, math.pi / 2))):
        assert path.pose_at(s) == pytest.approx(want, abs=1e-12), s


def test_a_shape_that_repeats_its_last_vertex_ends_at_that_vertex():
    """A repeated vertex adds no length; the pose at the path's end is its last point."""
    path = lane_path(Lanes({"l": [(0.0, 0.0), (0.0, 2.0), (0.0, 2.0)]}), ["l"])
    assert path.s[-1] == 2.0
    assert path.pose_at(2.0)[:2] == pytest.approx((0.0, 2.0))
    assert path.pose_at(1.0) == pytest.approx((0.0, 1.0, math.pi / 2))


def test_a_zero_length_lane_at_the_end_adds_no_distance_and_no_jump():
    """A last lane whose length (lane-position units) is 0 while its shape is not: its arc length
    is the path's end, and the pose there is where the path got to (the end of the lane before),
    as the poses just before it approach it."""
    src = Lanes({"a": [(0.0, 0.0), (4.0, 0.0)], ":z": [(4.0, 0.0), (4.0, 3.0)]}, {":z": 0.0})
    path = lane_path(src, ["a", ":z"])
    assert path.offset_of(":z") == 4.0 and path.s[-1] == 4.0
    assert path.pose_at(4.0 - 1e-9)[:2] == pytest.approx((4.0, 0.0))
    assert path.pose_at(4.0)[:2] == pytest.approx((4.0, 0.0))
