"""The scene's ``Meeting.other_waits_for_ego`` and ``ego_waits_for_other`` (read by
``safe.held_for_me``, ``safe.WaitOutside`` and ``GiveWay``), on a hand-made crossing: the other
(south to north) turns through an internal junction (``:j_1_0`` then ``:j_1_1``) that waits for
the ego's link (``W_in`` through ``:j_0_0``), and the ego's link has none. The view carries the
field on for a driver of the world inside the junction."""

from __future__ import annotations

from dataclasses import replace

from gt_plugin.geometry import build_path
from gt_plugin.geometry.junctions import JunctionIndex, LinkTable
from gt_plugin.perception.knowledge import SUMO_KNOWS, EgoKnowledge, Sighting
from gt_plugin.perception.scene import LinkScene
from gt_plugin.perception.views import view_of
from tests.unit.geometry.lanes import HandMadeLanes
from tests.unit.perception.reads import MovingReads

L, W = 5.0, 1.8


class _Cross(HandMadeLanes):
    def __init__(self) -> None:
        self.shape = {
            "W_in": [(-60.0, 0.0), (-8.0, 0.0)], ":j_0_0": [(-8.0, 0.0), (8.0, 0.0)],
            "E_out": [(8.0, 0.0), (60.0, 0.0)],
            "S_in": [(0.0, -60.0), (0.0, -8.0)], ":j_1_0": [(0.0, -8.0), (0.0, -4.0)],
            ":j_1_1": [(0.0, -4.0), (0.0, 8.0)], "N_out": [(0.0, 8.0), (0.0, 60.0)],
        }
        self.links = {"W_in": [("E_out", ":j_0_0")], ":j_0_0": [("E_out", "")],
                      "S_in": [("N_out", ":j_1_0")], ":j_1_0": [("N_out", ":j_1_1")],
                      ":j_1_1": [("N_out", "")]}

    def link_info(self, from_lane: str, to_lane: str) -> tuple[bool, bool]:
        return from_lane == "W_in", False

    def link_foes(self, from_lane: str, to_lane: str) -> list[str]:
        return ["W_in"] if from_lane == "S_in" else []

    def internal_foes(self, lane: str) -> list[str]:
        return [":j_0_0"] if lane == ":j_1_1" else []


def _scene(holds: bool = True):
    src = _Cross()
    if not holds:
        src.internal_foes = lambda lane: []  # type: ignore[method-assign]
    table = LinkTable(src)
    mine = table.passages(build_path(src, "W_in", ["W_in", "E_out"]))
    other = table.passages(build_path(src, "S_in", ["S_in", "N_out"]))
    index = JunctionIndex()
    index.add("o", other[0], -2.0)  # inside, short of its internal junction
    # one of the world's drivers that keeps the rules (not a game vehicle)
    seen = {"o": Sighting("o", True, other[0].s_start_m + 2.0, 0.0, L, W, ":j_1_0", False, True)}
    scene = LinkScene(replace(SUMO_KNOWS, poses=False), table, index, {"ego": mine, "o": other},
                      seen.get, MovingReads())
    ego = EgoKnowledge("ego", mine[0].s_start_m - 20.0, 5.0, L, W, lane_id="W_in")
    return scene, ego


def test_the_others_internal_junction_waits_for_the_egos_link_and_not_the_other_way_round():
    scene, ego = _scene()
    (m,) = scene.look(ego).meetings
    assert m.other_inside and m.other_wait_m == m.other_wait_m  # inside, with a wait point
    assert m.other_waits_for_ego and not m.ego_waits_for_other
    (e,) = view_of(scene, ego, 1.0, 0.0).encounters
    assert e.other_keeps_rules and e.other_waits_for_ego


def test_without_the_egos_lane_among_the_junctions_foes_it_does_not_wait_for_the_ego():
    scene, ego = _scene(holds=False)
    (m,) = scene.look(ego).meetings
    assert not m.other_waits_for_ego and not m.ego_waits_for_other
