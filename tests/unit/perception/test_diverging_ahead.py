"""A vehicle that left the ego's approach lane on another link and is still in its way: the room
to its rear and its speed, in the look and in the view (hand-made lanes, no SUMO): W_in leads
straight on to E_out and, turning left, to N_out."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from gt_plugin.geometry import build_path
from gt_plugin.geometry.junctions import JunctionIndex, LinkTable
from gt_plugin.perception import view_of
from gt_plugin.perception.knowledge import SUMO_KNOWS, EgoKnowledge, Sighting
from gt_plugin.perception.scene import LinkScene
from tests.unit.geometry.lanes import HandMadeLanes
from tests.unit.perception.reads import MovingReads

L, W = 5.0, 1.8


class Fork(HandMadeLanes):
    def __init__(self) -> None:
        self.shape = {
            "W_in": [(-60.0, -1.6), (-8.0, -1.6)], ":j_0_0": [(-8.0, -1.6), (8.0, -1.6)],
            "E_out": [(8.0, -1.6), (60.0, -1.6)],
            ":j_1_0": [(-8.0, -1.6), (-4.0, -1.6), (0.0, 0.0), (1.6, 4.0), (1.6, 8.0)],
            "N_out": [(1.6, 8.0), (1.6, 60.0)],
        }
        self.links = {"W_in": [("E_out", ":j_0_0"), ("N_out", ":j_1_0")],
                      ":j_0_0": [("E_out", "")], ":j_1_0": [("N_out", "")]}

    def link_info(self, from_lane, to_lane):
        return True, False

    def link_foes(self, from_lane, to_lane):
        return ()

    def internal_foes(self, internal_lane):
        return ()


def _scene(other_past_start_m: float, other_mps: float):
    src = Fork()
    table = LinkTable(src)
    paths = {"ego": build_path(src, "W_in", ["W_in", "E_out"]),
             "d": build_path(src, "W_in", ["W_in", "N_out"])}
    passages = {v: table.passages(p) for v, p in paths.items()}
    index = JunctionIndex()
    pas = passages["d"][0]
    index.add("d", pas, -other_past_start_m)
    seen = {"d": Sighting("d", True, pas.s_start_m + other_past_start_m, other_mps, L, W,
                          ":j_1_0", True, False)}
    scene = LinkScene(replace(SUMO_KNOWS, poses=False), table, index, passages, seen.get,
                      MovingReads())
    return scene, passages["ego"][0]


@pytest.mark.parametrize("other_mps", [0.0, 4.0])
def test_the_room_to_a_diverging_vehicle_and_its_speed(other_mps: float):
    scene, mine = _scene(3.0, other_mps)
    ego = EgoKnowledge("ego", 30.0, 8.0, L, W, lane_id="W_in")
    look = scene.look(ego)
    my_front = mine.s_start_m - (30.0 + L / 2)
    rear_past = 3.0 - L / 2
    assert look.diverging_gap_m == pytest.approx(my_front + rear_past)
    assert look.diverging_speed_mps == other_mps
    view = view_of(scene, ego, 1.0, 0.0)
    assert view.diverging_gap_m == look.diverging_gap_m
    assert view.diverging_speed_mps == other_mps


def test_none_once_it_has_parted_from_the_egos_way():
    scene, _ = _scene(15.0, 4.0)  # well along its turn, away from the straight link
    look = scene.look(EgoKnowledge("ego", 30.0, 8.0, L, W, lane_id="W_in"))
    assert look.diverging_gap_m == math.inf and math.isnan(look.diverging_speed_mps)


@pytest.mark.parametrize("near_first", [True, False])
def test_of_two_diverging_vehicles_the_nearer_ones_room_and_speed(near_first: bool):
    """The gap is to the nearer rear, and the speed is that vehicle's, whichever the index lists
    first (the nearer one stands, the farther one drives on)."""
    src = Fork()
    table = LinkTable(src)
    paths = {"ego": build_path(src, "W_in", ["W_in", "E_out"]),
             "near": build_path(src, "W_in", ["W_in", "N_out"]),
             "far": build_path(src, "W_in", ["W_in", "N_out"])}
    passages = {v: table.passages(p) for v, p in paths.items()}
    past = {"near": 3.0, "far": 6.0}
    speed = {"near": 0.0, "far": 4.0}
    index = JunctionIndex()
    for vid in (("near", "far") if near_first else ("far", "near")):
        index.add(vid, passages[vid][0], -past[vid])
    seen = {v: Sighting(v, True, passages[v][0].s_start_m + past[v], speed[v], L, W, ":j_1_0",
                        True, False) for v in past}
    scene = LinkScene(replace(SUMO_KNOWS, poses=False), table, index, passages, seen.get,
                      MovingReads())
    look = scene.look(EgoKnowledge("ego", 30.0, 8.0, L, W, lane_id="W_in"))
    my_front = passages["ego"][0].s_start_m - (30.0 + L / 2)
    assert look.diverging_gap_m == pytest.approx(my_front + past["near"] - L / 2)
    assert look.diverging_speed_mps == 0.0


class MergeThenFork(Fork):
    """A_in and B_in merge into W_in (junction m) before the fork at j."""

    def __init__(self) -> None:
        super().__init__()
        self.shape.update({
            "A_in": [(-200.0, -1.6), (-100.0, -1.6)],
            ":m_0_0": [(-100.0, -1.6), (-60.0, -1.6)],
            "B_in": [(-200.0, -40.0), (-100.0, -20.0)],
            ":m_1_0": [(-100.0, -20.0), (-80.0, -5.0), (-60.0, -1.6)],
        })
        self.links.update({"A_in": [("W_in", ":m_0_0")], ":m_0_0": [("W_in", "")],
                           "B_in": [("W_in", ":m_1_0")], ":m_1_0": [("W_in", "")]})


class ShortFork(MergeThenFork):
    """The turn through the fork 1 m long: a car's front is on its exit lane while its centre is
    still before the chain's start."""

    def __init__(self) -> None:
        super().__init__()
        self.shape[":j_1_0"] = [(-8.0, -1.6), (-7.0, -1.6)]
        self.shape["N_out"] = [(-7.0, -1.6), (-7.0, 60.0)]


@pytest.mark.parametrize("net, other_lane, other_s, in_the_way", [
    (MergeThenFork, "B_in", 95.0, False),  # upstream on the merging lane
    (MergeThenFork, ":m_1_0", 110.0, False),  # in the merge junction
    (MergeThenFork, "W_in", None, True),  # on the approach lane
    (MergeThenFork, ":j_1_0", None, True),  # its front in the fork, its centre before it
    (ShortFork, "N_out", None, True),  # its front past the short turn, its centre before it
])
def test_only_one_on_the_approach_lane_or_with_its_front_past_the_start_is_ahead_on_it(
        net: type, other_lane: str, other_s: float | None, in_the_way: bool):
    """The ego on A_in, 142 m before the fork along its way; the other, standing, nearer the
    fork along its own. Upstream on B_in, before the merge into W_in, or in the merge junction,
    it meets the ego first where their ways merge and is no vehicle ahead on W_in
    (cologne3_unsig 30%, seed 3: a car waited 1.2 m behind one that waited behind it); on W_in,
    or with its front past the fork's start (on the turn, or already on its exit lane), it is."""
    src = net()
    table = LinkTable(src)
    paths = {"ego": build_path(src, "A_in", ["A_in", "W_in", "E_out"]),
             "d": build_path(src, "B_in", ["B_in", "W_in", "N_out"])}
    passages = {v: table.passages(p) for v, p in paths.items()}
    fork_ego = next(p for p in passages["ego"] if p.link.junction == "j")
    fork_other = next(p for p in passages["d"] if p.link.junction == "j")
    s_ego = 50.0  # its centre on A_in
    assert fork_ego.s_start_m - s_ego == pytest.approx(142.0)
    if other_s is None:  # 20 m before the fork on W_in, else its front just past the start
        other_s = fork_other.s_start_m - (20.0 if other_lane == "W_in" else 1.0)
    assert paths["d"].lane_at(other_s + L / 2)[0] == other_lane  # its front is where we say
    other_to_start = fork_other.s_start_m - other_s
    index = JunctionIndex()
    index.add("d", fork_other, other_to_start)
    seen = {"d": Sighting("d", True, other_s, 0.0, L, W, other_lane, True, False)}
    scene = LinkScene(replace(SUMO_KNOWS, poses=False), table, index, passages, seen.get,
                      MovingReads())
    look = scene.look(EgoKnowledge("ego", s_ego, 8.0, L, W, lane_id="A_in", reach_m=200.0))
    assert (look.diverging_gap_m < math.inf) is in_the_way
