"""Where two paths first meet, on hand-worked geometries: internal lanes with several segments,
lanes that diverge and cross again, crossings at a lane's first point, a path that passes one
point twice, and crossings at angles near 0 and pi (no SUMO)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.geometry import build_path, find_conflict, lane_path
from tests.unit.geometry.lanes import HandMadeLanes
from tests.unit.geometry.test_footprint_properties import Crossing


class Lanes(HandMadeLanes):
    def __init__(self, shape: dict[str, list[tuple[float, float]]]) -> None:
        self.shape, self.links = shape, {}


def _angle(u: tuple[float, float], v: tuple[float, float]) -> float:
    """The angle between two directions, by atan2 of each (not a dot product)."""
    d = abs(math.atan2(u[1], u[0]) - math.atan2(v[1], v[0])) % (2 * math.pi)
    return min(d, 2 * math.pi - d)


def test_an_overpass_is_no_conflict_only_internal_lanes_meet():
    """A plain lane drawn across another path's junction (a bridge over it) does not meet it:
    conflicts are between internal lanes, whichever path is asked about first."""
    src = Lanes({"bridge": [(-10.0, 0.0), (10.0, 0.0)],
                 "S_in": [(0.0, -10.0), (0.0, -2.0)], ":b": [(0.0, -2.0), (0.0, 2.0)],
                 "N_out": [(0.0, 2.0), (0.0, 10.0)]})
    over = lane_path(src, ["bridge"])
    through = lane_path(src, ["S_in", ":b", "N_out"])
    assert find_conflict(over, through) is None
    assert find_conflict(through, over) is None


def _exits_turning() -> dict[str, list[tuple[float, float]]]:
    """a: A_in, then ``:a`` east from (0, 0) to (10, 0), then north. b: B_in north to (2, -6), then
    ``:b`` of three segments of which only the last, (6, -2) -> (8, 2), crosses ``:a`` (at (7, 0)),
    then north."""
    return {"A_in": [(-10.0, 0.0), (0.0, 0.0)], ":a": [(0.0, 0.0), (10.0, 0.0)],
            "A_out": [(10.0, 0.0), (10.0, 10.0)],
            "B_in": [(2.0, -10.0), (2.0, -6.0)],
            ":b": [(2.0, -6.0), (4.0, -4.0), (6.0, -2.0), (8.0, 2.0)],
            "B_out": [(8.0, 2.0), (8.0, 12.0)]}


def test_a_crossing_on_a_later_segment_of_the_other_lane_is_found_with_its_own_angle():
    """The crossing is on ``:b``'s third segment; the angle is the one between the two crossing
    segments (not between either and the lane after it)."""
    src = Lanes(_exits_turning())
    a = lane_path(src, ["A_in", ":a", "A_out"])
    b = lane_path(src, ["B_in", ":b", "B_out"])
    for first, second, s_first, s_second in ((a, b, 17.0, 4 + 4 * math.sqrt(2) + math.sqrt(5)),
                                             (b, a, 4 + 4 * math.sqrt(2) + math.sqrt(5), 17.0)):
        c = find_conflict(first, second)
        assert c is not None
        assert c.point == pytest.approx((7.0, 0.0))
        assert c.s_a == pytest.approx(s_first) and c.s_b == pytest.approx(s_second)
        assert c.angle_rad == pytest.approx(_angle((1.0, 0.0), (2.0, 4.0)))


def test_lanes_that_leave_one_lane_and_cross_soon_after_are_in_conflict():
    """From one approach lane, ``:a`` straight north and ``:b`` first right then back left across
    it 0.4 m after their common start: they touch at the start (not a conflict) and cross there
    (a conflict), whichever is asked about first."""
    src = Lanes({"S_in": [(0.0, -10.0), (0.0, 0.0)], ":a": [(0.0, 0.0), (0.0, 10.0)],
                 "N_out": [(0.0, 10.0), (0.0, 20.0)],
                 ":b": [(0.0, 0.0), (0.5, 0.2), (-1.0, 0.8)],
                 "W_out": [(-1.0, 0.8), (-11.0, 0.8)]})
    a = lane_path(src, ["S_in", ":a", "N_out"])
    b = lane_path(src, ["S_in", ":b", "W_out"])
    s_b = 10.0 + math.hypot(0.5, 0.2) + math.hypot(0.5, 0.2)  # (0, 0.4): a third of (1.5, 0.6)
    for first, second, s_first, s_second in ((a, b, 10.4, s_b), (b, a, s_b, 10.4)):
        c = find_conflict(first, second)
        assert c is not None
        assert c.point == pytest.approx((0.0, 0.4))
        assert c.s_a == pytest.approx(s_first) and c.s_b == pytest.approx(s_second)
        assert c.angle_rad == pytest.approx(_angle((0.0, 1.0), (-1.5, 0.6)))


def test_diverging_lanes_that_cross_a_micrometre_after_their_start_are_in_conflict():
    """Only the common start point itself (within 1e-6 m, exclusive) is taken for the touch of
    diverging lanes; a crossing exactly 1e-6 m along is a crossing (an absurd shape: ``:b`` steps
    1 m aside within that micrometre)."""
    src = Lanes({"S_in": [(-10.0, 0.0), (0.0, 0.0)], ":a": [(0.0, 0.0), (1.0, 0.0)],
                 "E_out": [(1.0, 0.0), (11.0, 0.0)],
                 ":b": [(0.0, 0.0), (1e-6, -1.0), (1e-6, 1.0), (-5.0, 5.0)],
                 "W_out": [(-5.0, 5.0), (-15.0, 5.0)]})
    a = lane_path(src, ["S_in", ":a", "E_out"])
    b = lane_path(src, ["S_in", ":b", "W_out"])
    c = find_conflict(a, b)
    assert c is not None and c.point == pytest.approx((1e-6, 0.0), abs=1e-15)
    assert c.angle_rad == pytest.approx(math.pi / 2)


def test_a_path_crossing_another_where_its_junction_lane_starts_is_in_conflict():
    """b's internal lane passes through the very point where a's internal lane starts (a's
    approach ends on it): the paths come from different lanes, so this is a crossing."""
    src = Lanes({"A_in": [(-10.0, 0.0), (0.0, 0.0)], ":a": [(0.0, 0.0), (5.0, 0.0)],
                 "A_out": [(5.0, 0.0), (15.0, 0.0)],
                 "B_in": [(0.0, -10.0), (0.0, -3.0)], ":b": [(0.0, -3.0), (0.0, 3.0)],
                 "B_out": [(0.0, 3.0), (0.0, 10.0)]})
    a = lane_path(src, ["A_in", ":a", "A_out"])
    b = lane_path(src, ["B_in", ":b", "B_out"])
    for first, second in ((a, b), (b, a)):
        c = find_conflict(first, second)
        assert c is not None
        assert c.point == pytest.approx((0.0, 0.0)) and c.s_a == pytest.approx(10.0)
        assert c.s_b == pytest.approx(10.0) and c.angle_rad == pytest.approx(math.pi / 2)


def test_a_path_from_inside_a_junction_is_met_by_a_loop_back_through_its_start():
    """a starts inside the junction (on ``:a``, no approach on its path) and drives onto X; b
    drives X, and its internal lane comes round through the point where ``:a`` starts. That b's
    approach is a's exit does not make the two diverge from one lane: a crossing at a's start."""
    src = Lanes({":a": [(0.0, 0.0), (10.0, 0.0)], "X": [(10.0, 0.0), (20.0, 0.0)],
                 ":b": [(20.0, 0.0), (20.0, 5.0), (0.0, 5.0), (0.0, -5.0)],
                 "Y": [(0.0, -5.0), (0.0, -20.0)]})
    a = lane_path(src, [":a", "X"])
    b = lane_path(src, ["X", ":b", "Y"])
    c = find_conflict(a, b)
    assert c is not None
    assert c.point == pytest.approx((0.0, 0.0)) and c.s_a == pytest.approx(0.0)
    assert c.s_b == pytest.approx(10.0 + 5.0 + 20.0 + 5.0)
    assert c.angle_rad == pytest.approx(math.pi / 2)


def _snake(b_inner: list[tuple[float, float]]) -> tuple:
    """a: 10 m approach, ``:a`` east from (3, 0) to (11, 0), exit; b: 10 m approach north to the
    first point of ``b_inner``, ``:b`` along it, then 10 m north."""
    start, end = b_inner[0], b_inner[-1]
    src = Lanes({"A_in": [(-7.0, 0.0), (3.0, 0.0)], ":a": [(3.0, 0.0), (11.0, 0.0)],
                 "A_out": [(11.0, 0.0), (21.0, 0.0)],
                 "B_in": [(start[0], start[1] - 10.0), start], ":b": b_inner,
                 "B_out": [end, (end[0], end[1] + 10.0)]})
    return lane_path(src, ["A_in", ":a", "A_out"]), lane_path(src, ["B_in", ":b", "B_out"])


def test_the_first_point_along_a_path_is_found_where_the_other_crosses_it_three_times():
    """b zigzags across ``:a`` at x = 8, 8.5, then 7.5: the first along a is the last of b's."""
    a, b = _snake([(8.0, -1.0), (8.0, 1.0), (9.0, -1.0), (6.0, 1.0)])
    c = find_conflict(a, b)
    assert c is not None
    assert c.point == pytest.approx((7.5, 0.0)) and c.s_a == pytest.approx(14.5)
    assert c.s_b == pytest.approx(10.0 + 2.0 + math.sqrt(5) + math.sqrt(13) / 2)
    assert c.angle_rad == pytest.approx(_angle((1.0, 0.0), (-3.0, 2.0)))


def test_a_point_the_other_path_passes_twice_is_met_at_its_first_passage():
    """b crosses ``:a`` at (5, 0) northwards, loops and crosses it at (5, 0) again diagonally: the
    conflict is one point of a, where b first gets there, the same as asked from b's side."""
    a, b = _snake([(5.0, -2.0), (5.0, 2.0), (2.0, 2.0), (2.0, -2.0), (8.0, 2.0)])
    ab, ba = find_conflict(a, b), find_conflict(b, a)
    assert ab is not None and ba is not None
    assert ab.point == pytest.approx((5.0, 0.0)) and ba.point == pytest.approx((5.0, 0.0))
    assert ab.s_a == pytest.approx(12.0) and ab.s_b == pytest.approx(12.0)  # b's first passage
    assert (ba.s_a, ba.s_b) == pytest.approx((ab.s_b, ab.s_a))
    assert ab.angle_rad == pytest.approx(math.pi / 2) and ba.angle_rad == ab.angle_rad


@pytest.mark.parametrize("angle", [1e-9, math.pi - 1e-9])
def test_crossings_at_almost_no_angle_and_almost_head_on_are_found(angle):
    """Nearly overtaking or nearly head-on crossings (turned every way, so that the directions'
    rounded dot product may fall just outside [-1, 1]): found, at their angle, without error."""
    for k in range(100):
        lanes = Crossing(angle, 2.5, -math.pi + k * 2 * math.pi / 100)
        a = build_path(lanes, "a_in", ["a_in", "a_out"])
        b = build_path(lanes, "b_in", ["b_in", "b_out"])
        c = find_conflict(a, b)
        assert c is not None, k
        assert c.angle_rad == pytest.approx(angle, abs=1e-6), k
