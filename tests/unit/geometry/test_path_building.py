"""Following a route through links: across several junctions, along chained internal lanes, from
inside a junction and on multi-lane edges (hand-made lanes, no SUMO)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.geometry import PathError, build_path
from tests.unit.geometry.lanes import HandMadeLanes


class StrictLanes(HandMadeLanes):
    """Like a real network: asking about a lane it does not have is a ``KeyError``; lanes are
    grouped into edges by ``edges`` (edge -> lanes), any other lane is its own edge."""

    edges: dict[str, list[str]]

    def lane_links(self, lane: str) -> list[tuple[str, str]]:
        if lane not in self.shape:
            raise KeyError(lane)
        return self.links.get(lane, [])

    def lane_edge(self, lane: str) -> str:
        if lane not in self.shape:
            raise KeyError(lane)
        for edge, lanes in self.edges.items():
            if lane in lanes:
                return edge
        return lane

    def edge_lanes(self, edge: str) -> list[str]:
        return list(self.edges.get(edge, [edge]))


class TwoJunctions(StrictLanes):
    """W_in -> junction c (straight) -> M -> junction d, a left turn split into two internal lanes
    (``:d_0_0`` then ``:d_0_1``) -> N_out. Lengths: 46, 8, 42, sqrt(5), sqrt(10), 46."""

    def __init__(self) -> None:
        self.shape = {
            "W_in": [(-50.0, 0.0), (-4.0, 0.0)], ":c_0_0": [(-4.0, 0.0), (4.0, 0.0)],
            "M": [(4.0, 0.0), (46.0, 0.0)],
            ":d_0_0": [(46.0, 0.0), (48.0, 1.0)], ":d_0_1": [(48.0, 1.0), (49.0, 4.0)],
            "N_out": [(49.0, 4.0), (49.0, 50.0)],
        }
        self.links = {"W_in": [("M", ":c_0_0")], ":c_0_0": [("M", "")],
                      "M": [("N_out", ":d_0_0")], ":d_0_0": [("N_out", ":d_0_1")],
                      ":d_0_1": [("N_out", "")]}
        self.edges = {}


ALL = ("W_in", ":c_0_0", "M", ":d_0_0", ":d_0_1", "N_out")


def test_a_route_over_two_junctions_takes_every_lane_including_a_chained_turn():
    """Each next edge is reached through its link, and a chain of internal lanes is followed to
    its end (each internal lane's own link to the exit names the next one)."""
    p = build_path(TwoJunctions(), "W_in", ["W_in", "M", "N_out"])
    assert p.lanes == ALL


def test_each_lane_starts_where_the_lanes_before_it_end():
    """Offsets are the running sum of the lengths (a lane starts at the sum of those before)."""
    src = TwoJunctions()
    p = build_path(src, "W_in", ["W_in", "M", "N_out"])
    want = [46.0, 8.0, 42.0, math.sqrt(5.0), math.sqrt(10.0), 46.0]
    assert p.lengths == pytest.approx(want)
    run = 0.0
    for (lane, off), length in zip(p.offsets, want):
        assert p.offset_of(lane) == pytest.approx(run), lane
        # and the path's point there is the lane's first point
        assert p.pose_at(off)[:2] == pytest.approx(src.shape[lane][0]), lane
        run += length


def test_a_path_from_inside_a_junction_continues_from_its_internal_lane():
    """A vehicle already on an internal lane (its route still names the approach edge) follows
    the internal lane's own link out and on."""
    p = build_path(TwoJunctions(), ":c_0_0", ["W_in", "M", "N_out"])
    assert p.lanes == ALL[1:]
    q = build_path(TwoJunctions(), ":d_0_0", ["M", "N_out"])
    assert q.lanes == (":d_0_0", ":d_0_1", "N_out")


def test_an_internal_lane_that_lists_no_onward_link_ends_the_chain():
    """A network may give internal lanes no links of their own: the chain is then the one via
    lane, followed by the exit lane."""
    src = TwoJunctions()
    del src.links[":c_0_0"]
    p = build_path(src, "W_in", ["W_in", "M"])
    assert p.lanes == ("W_in", ":c_0_0", "M")


class TwoLaneApproach(StrictLanes):
    """Edge S (lanes S_0, S_1) into junction c: each lane has its own straight link to its own
    lane of edge N; only S_1 turns left to W. Inside the junction, edge ``:c_1`` has two lanes:
    ``:c_1_0`` (S_0 -> N_0) and ``:c_1_1`` (S_1 -> N_1)."""

    def __init__(self) -> None:
        self.shape = {
            "S_0": [(1.6, -50.0), (1.6, -4.0)], "S_1": [(4.8, -50.0), (4.8, -4.0)],
            ":c_1_0": [(1.6, -4.0), (1.6, 4.0)], ":c_1_1": [(4.8, -4.0), (4.8, 4.0)],
            "N_0": [(1.6, 4.0), (1.6, 50.0)], "N_1": [(4.8, 4.0), (4.8, 50.0)],
            ":c_2_0": [(4.8, -4.0), (0.0, 0.0), (-4.0, 1.6)], "W_0": [(-4.0, 1.6), (-50.0, 1.6)],
        }
        self.links = {"S_0": [("N_0", ":c_1_0")], "S_1": [("N_1", ":c_1_1"), ("W_0", ":c_2_0")],
                      ":c_1_0": [("N_0", "")], ":c_1_1": [("N_1", "")], ":c_2_0": [("W_0", "")]}
        self.edges = {"S": ["S_0", "S_1"], "N": ["N_0", "N_1"], "W": ["W_0"],
                      ":c_1": [":c_1_0", ":c_1_1"], ":c_2": [":c_2_0"]}


def test_a_lane_that_connects_takes_its_own_link_not_a_siblings():
    """The sibling search is only for a lane without a link to the next edge."""
    assert build_path(TwoLaneApproach(), "S_1", ["S", "N"]).lanes == ("S_1", ":c_1_1", "N_1")
    assert build_path(TwoLaneApproach(), "S_0", ["S", "N"]).lanes == ("S_0", ":c_1_0", "N_0")
    # S_0 has no left turn: continue from S_1, which has
    assert build_path(TwoLaneApproach(), "S_0", ["S", "W"]).lanes == ("S_0", ":c_2_0", "W_0")


def test_inside_a_junction_there_is_no_lane_change_to_a_sibling_internal_lane():
    """A vehicle on ``:c_1_0`` goes to N_0; that the other internal lane of its internal edge
    leads elsewhere does not help it: a route to anywhere else is a PathError."""
    src = TwoLaneApproach()
    src.links[":c_1_1"] = [("N_1", ""), ("W_0", "")]  # (a sibling internal lane that would)
    assert build_path(src, ":c_1_0", ["S", "N"]).lanes == (":c_1_0", "N_0")
    with pytest.raises(PathError, match="no connection from lane ':c_1_0'"):
        build_path(src, ":c_1_0", ["S", "W"])
