"""A meeting's "inside" is about the junction where the two meet: on a path through two junctions
in a row, a car on the first one's internal lane has not entered the second (hand-made lanes, no
SUMO). Before, any internal lane counted, and the rules that hold a car at its stop line (the
filter's, GiveWay's) took it for inside the second junction while it was still in the first
(ingolstadt21 at 10%)."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from gt_plugin.geometry import build_path
from gt_plugin.geometry.junctions import JunctionIndex, LinkTable
from gt_plugin.perception.knowledge import SUMO_KNOWS, EgoKnowledge, Sighting
from gt_plugin.perception.scene import LinkScene
from tests.unit.geometry.lanes import HandMadeLanes
from tests.unit.perception.reads import MovingReads

L, W = 5.0, 1.8


class TwoJunctions(HandMadeLanes):
    """W->E through junction ``a`` (6 m), a 4 m edge ``M``, then junction ``b`` (8.4 m), crossed
    by S->N there."""

    def __init__(self) -> None:
        self.shape = {
            "W_in": [(-60.0, -1.6), (-14.2, -1.6)], ":a_0_0": [(-14.2, -1.6), (-8.2, -1.6)],
            "M": [(-8.2, -1.6), (-4.2, -1.6)], ":b_0_0": [(-4.2, -1.6), (4.2, -1.6)],
            "E_out": [(4.2, -1.6), (50.0, -1.6)],
            "S_in": [(1.6, -50.0), (1.6, -4.2)], ":b_1_0": [(1.6, -4.2), (1.6, 4.2)],
            "N_out": [(1.6, 4.2), (1.6, 50.0)],
        }
        self.links = {"W_in": [("M", ":a_0_0")], ":a_0_0": [("M", "")],
                      "M": [("E_out", ":b_0_0")], ":b_0_0": [("E_out", "")],
                      "S_in": [("N_out", ":b_1_0")], ":b_1_0": [("N_out", "")]}

    def link_info(self, from_lane, to_lane):
        return (from_lane, to_lane) in {("W_in", "M"), ("M", "E_out")}, False

    def link_foes(self, from_lane, to_lane):
        return ()

    def internal_foes(self, internal_lane):
        return ()


def _meeting(ego_front_on: str, ego_front_m: float, other_lane: str, other_to_start_m: float):
    """The ego's one meeting, at ``b``, with a car on S->N, the ego's front ``ego_front_m`` into
    lane ``ego_front_on``."""
    src = TwoJunctions()
    table = LinkTable(src)
    ego_path = build_path(src, "W_in", ["W_in", "M", "E_out"])
    other_path = build_path(src, "S_in", ["S_in", "N_out"])
    mine, other = table.passages(ego_path), table.passages(other_path)
    assert [p.link.junction for p in mine] == ["a", "b"]
    offset = {"W_in": 0.0, ":a_0_0": 45.8, "M": 51.8, ":b_0_0": 55.8}[ego_front_on]
    s_ego = offset + ego_front_m - L / 2
    index = JunctionIndex()
    index.add("o", other[0], other_to_start_m)
    seen = {"o": Sighting("o", True, other[0].s_start_m - other_to_start_m, 8.0, L, W,
                          other_lane, True)}
    scene = LinkScene(replace(SUMO_KNOWS, poses=False), table, index,
                      {"ego": mine, "o": other}, seen.get, MovingReads())
    look = scene.look(EgoKnowledge("ego", s_ego, 8.0, L, W, lane_id=ego_front_on))
    (m,) = look.meetings
    assert math.isclose(m.ego_entry_m, mine[1].s_start_m - s_ego)
    return m


def test_a_car_inside_the_first_junction_has_not_entered_the_second():
    # centre and front on :a_0_0, 9.9 m before b: inside a, not b (the old test said inside)
    assert not _meeting(":a_0_0", 5.0, "S_in", 10.0).ego_inside


@pytest.mark.parametrize("front_on, front_m, inside", [
    ("M", 3.9, False),        # its front 0.1 m before b
    (":b_0_0", 0.5, True),    # its front on b's internal lane, its centre still on M
    (":b_0_0", 3.0, True),    # its centre past b's start
])
def test_a_car_is_inside_the_junction_its_front_has_entered(front_on, front_m, inside):
    assert _meeting(front_on, front_m, "S_in", 10.0).ego_inside is inside


def test_the_other_is_inside_once_its_front_is_on_that_junctions_internal_lane():
    assert not _meeting("W_in", 30.0, "S_in", 2.6).other_inside
    assert _meeting("W_in", 30.0, ":b_1_0", 2.0).other_inside  # front in, centre 2 m out
    assert _meeting("W_in", 30.0, ":b_1_0", -1.0).other_inside
    # on another junction's internal lane, 2 m before this one's start: not inside this one (the
    # lane here is only a label; before, any internal lane made it inside)
    assert not _meeting("W_in", 30.0, ":a_0_0", 2.0).other_inside


def _ego_seen(ego_to_b_m: float, ahead_to_b_m: float | None) -> bool:
    """Whether the car on S->N finds the ego at ``b``, the ego's centre ``ego_to_b_m`` before b's
    start on M (negative: past it), with another car on M ``ahead_to_b_m`` before it (None:
    none)."""
    src = TwoJunctions()
    table = LinkTable(src)
    mine = table.passages(build_path(src, "W_in", ["W_in", "M", "E_out"]))
    other = table.passages(build_path(src, "S_in", ["S_in", "N_out"]))
    index = JunctionIndex()
    index.add("o", other[0], 10.0)
    index.add("ego", mine[1], ego_to_b_m)  # as the loop indexes every vehicle, the ego too
    if ahead_to_b_m is not None:
        index.add("ahead", mine[1], ahead_to_b_m)
    s_ego = mine[1].s_start_m - ego_to_b_m
    seen = {"o": Sighting("o", True, other[0].s_start_m - 10.0, 8.0, L, W, "S_in", True)}
    scene = LinkScene(replace(SUMO_KNOWS, poses=False), table, index,
                      {"ego": mine, "o": other, "ahead": mine}, seen.get, MovingReads())
    lane = "M" if ego_to_b_m > 0 else ":b_0_0"
    look = scene.look(EgoKnowledge("ego", s_ego, 8.0, L, W, lane_id=lane))
    (m,) = [m for m in look.meetings if m.other_id == "o"]
    found = [occ.vehicle_id for occ in index.at("b")]
    assert m.ego_seen is ("ego" in found)  # what the meeting says is what the other's look finds
    return m.ego_seen


def test_the_ego_is_seen_at_a_junction_as_its_lanes_front_approacher_or_inside():
    assert _ego_seen(3.0, None)
    assert not _ego_seen(3.0, 1.0)  # behind another car on its lane: in nobody's look
    assert _ego_seen(3.0, 5.0)  # the other car is behind it
    assert _ego_seen(-1.0, 1.0)  # inside: every occupant inside is kept
