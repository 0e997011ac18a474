"""A meeting knows whether the two ways end on one lane (a merge), and the view carries it to the
policy (hand-made lanes, no SUMO): W->E is joined by S turning right onto E, and crossed by
N->S."""

from __future__ import annotations

from dataclasses import replace

from gt_plugin.geometry import build_path
from gt_plugin.geometry.junctions import JunctionIndex, LinkTable
from gt_plugin.perception import view_of
from gt_plugin.perception.knowledge import SUMO_KNOWS, EgoKnowledge, Sighting
from gt_plugin.perception.scene import LinkScene
from tests.unit.geometry.lanes import HandMadeLanes
from tests.unit.perception.reads import MovingReads

L, W = 5.0, 1.8


class MergeAndCross(HandMadeLanes):
    def __init__(self) -> None:
        self.shape = {
            "W_in": [(-60.0, -1.6), (-8.0, -1.6)], ":j_0_0": [(-8.0, -1.6), (8.0, -1.6)],
            "E_out": [(8.0, -1.6), (60.0, -1.6)],
            # from the south, turning right onto E_out: meets W->E's centreline at (4, -1.6)
            "S_in": [(-1.6, -60.0), (-1.6, -8.0)],
            ":j_1_0": [(-1.6, -8.0), (-1.0, -4.0), (1.0, -2.0), (4.0, -1.6), (8.0, -1.6)],
            "N_in": [(1.6, 60.0), (1.6, 8.0)], ":j_2_0": [(1.6, 8.0), (1.6, -8.0)],
            "S_out": [(1.6, -8.0), (1.6, -60.0)],
        }
        self.links = {"W_in": [("E_out", ":j_0_0")], ":j_0_0": [("E_out", "")],
                      "S_in": [("E_out", ":j_1_0")], ":j_1_0": [("E_out", "")],
                      "N_in": [("S_out", ":j_2_0")], ":j_2_0": [("S_out", "")]}

    def link_info(self, from_lane, to_lane):
        return (from_lane, to_lane) == ("W_in", "E_out"), False

    def link_foes(self, from_lane, to_lane):
        return ()

    def internal_foes(self, internal_lane):
        return ()


def test_the_meeting_of_two_ways_onto_one_lane_is_a_merge_and_a_crossing_is_not():
    src = MergeAndCross()
    table = LinkTable(src)
    paths = {"ego": build_path(src, "W_in", ["W_in", "E_out"]),
             "m": build_path(src, "S_in", ["S_in", "E_out"]),
             "c": build_path(src, "N_in", ["N_in", "S_out"])}
    passages = {v: table.passages(p) for v, p in paths.items()}
    index = JunctionIndex()
    seen = {}
    for v in ("m", "c"):
        pas = passages[v][0]
        index.add(v, pas, 10.0)
        seen[v] = Sighting(v, True, pas.s_start_m - 10.0, 8.0, L, W, paths[v].lanes[0], False,
                           True)
    scene = LinkScene(replace(SUMO_KNOWS, poses=False), table, index, passages, seen.get,
                      MovingReads())
    ego = EgoKnowledge("ego", 30.0, 8.0, L, W, lane_id="W_in")
    merges = {m.other_id: m.merges for m in scene.look(ego).meetings}
    assert merges == {"m": True, "c": False}
    view = view_of(scene, ego, 1.0, 0.0)
    assert {e.other_id: e.merges for e in view.encounters} == merges
