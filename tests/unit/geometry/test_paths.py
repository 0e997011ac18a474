"""Path building and conflict finding on hand-made lane data (no SUMO)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.geometry import PathError, build_path, find_conflict
from tests.unit.geometry.lanes import HandMadeLanes


class Lanes(HandMadeLanes):
    """A 4-way crossing like the shipped one: approach lanes, straight internal lanes, exits."""

    def __init__(self) -> None:
        self.shape = {
            "W_in": [(-50.0, -1.6), (-4.2, -1.6)], ":c_we": [(-4.2, -1.6), (4.2, -1.6)],
            "E_out": [(4.2, -1.6), (50.0, -1.6)],
            "S_in": [(1.6, -50.0), (1.6, -4.2)], ":c_sn": [(1.6, -4.2), (1.6, 4.2)],
            "N_out": [(1.6, 4.2), (1.6, 50.0)],
            ":c_sw": [(1.6, -4.2), (1.0, -2.0), (-4.2, 1.6)], "W_out": [(-4.2, 1.6), (-50.0, 1.6)],
        }
        self.links = {"W_in": [("E_out", ":c_we")], "S_in": [("N_out", ":c_sn"), ("W_out", ":c_sw")],
                      ":c_we": [("E_out", "")], ":c_sn": [("N_out", "")], ":c_sw": [("W_out", "")]}


def test_path_follows_links_through_internal_lanes():
    p = build_path(Lanes(), "W_in", ["W_in", "E_out"])
    assert p.lanes == ("W_in", ":c_we", "E_out")
    assert p.offset_of(":c_we") == pytest.approx(45.8)
    assert p.pose_at(45.8 + 5.8)[:2] == pytest.approx((1.6, -1.6))
    assert p.pose_at(10.0)[2] == pytest.approx(0.0)


def test_crossing_conflict_arc_lengths_and_angle():
    lanes = Lanes()
    a = build_path(lanes, "W_in", ["W_in", "E_out"])
    b = build_path(lanes, "S_in", ["S_in", "N_out"])
    c = find_conflict(a, b)
    assert c is not None
    assert c.point == pytest.approx((1.6, -1.6))
    assert c.s_a == pytest.approx(45.8 + 5.8) and c.s_b == pytest.approx(45.8 + 2.6)
    assert c.angle_rad == pytest.approx(math.pi / 2)


def test_diverging_paths_from_one_lane_are_not_a_conflict():
    lanes = Lanes()
    straight = build_path(lanes, "S_in", ["S_in", "N_out"])
    turn = build_path(lanes, "S_in", ["S_in", "W_out"])
    assert find_conflict(straight, turn) is None


def test_unconnected_route_is_a_path_error():
    with pytest.raises(PathError, match="no connection"):
        build_path(Lanes(), "W_in", ["W_in", "N_out"])


def test_conflict_cache_recomputes_when_a_vehicle_gets_another_path():
    from gt_plugin.geometry import ConflictCache

    lanes = Lanes()
    we = build_path(lanes, "W_in", ["W_in", "E_out"])
    sn = build_path(lanes, "S_in", ["S_in", "N_out"])
    sw = build_path(lanes, "S_in", ["S_in", "W_out"])
    cache = ConflictCache()
    first = cache.get("a", we, "b", sn)
    assert first is not None
    # 'b' is now another vehicle (or rebuilt) with a path that never meets a's: no stale answer
    assert cache.get("a", we, "b", sw) == find_conflict(we, sw)
    assert cache.get("a", we, "b", sn) == first
    cache.forget("b")
    assert cache._entries == {}


def test_a_lane_without_the_link_continues_from_a_sibling_lane():
    class TwoLane(Lanes):
        def __init__(self) -> None:
            super().__init__()
            self.shape["S_in_1"] = [(4.8, -50.0), (4.8, -4.2)]
            self.links["S_in"] = [("N_out", ":c_sn")]          # lane 0: straight only
            self.links["S_in_1"] = [("W_out", ":c_sw")]        # lane 1: the left turn

        def lane_edge(self, lane):
            return "S_in" if lane in ("S_in", "S_in_1") else lane

        def edge_lanes(self, edge):
            return ["S_in", "S_in_1"] if edge == "S_in" else [edge]

    p = build_path(TwoLane(), "S_in", ["S_in", "W_out"])
    assert p.lanes == ("S_in", ":c_sw", "W_out")
