"""The scene's ``Meeting.other_follows_ego`` (read by ``safe.follows_at_merge``), on a hand-made
merge: the ego (west to east through ``:j_0_0``) and a driver of the world (from the south
through ``:j_1_0``) both end on ``E_out``. The world's leaders are given by hand: the field is
set where the world names the ego as the one the driver follows (directly or through the
vehicles between), only at a merge and only with the ego inside the junction."""

from __future__ import annotations

from dataclasses import replace

from gt_plugin.geometry import build_path
from gt_plugin.geometry.junctions import JunctionIndex, LinkTable
from gt_plugin.perception.knowledge import SUMO_KNOWS, EgoKnowledge, Sighting
from gt_plugin.perception.scene import FOLLOW_HOPS, LinkScene
from gt_plugin.perception.views import view_of
from tests.unit.geometry.lanes import HandMadeLanes
from tests.unit.perception.reads import MovingReads

L, W = 5.0, 1.8


class _Merge(HandMadeLanes):
    def __init__(self, out: str = "E_out") -> None:
        self.shape = {
            "W_in": [(-60.0, 0.0), (-8.0, 0.0)], ":j_0_0": [(-8.0, 0.0), (8.0, 0.0)],
            "E_out": [(8.0, 0.0), (60.0, 0.0)], "N_out": [(8.0, 0.0), (8.0, 60.0)],
            "S_in": [(8.0, -60.0), (8.0, -8.0)], ":j_1_0": [(8.0, -8.0), (8.0, 0.0)],
        }
        self.links = {"W_in": [("E_out", ":j_0_0")], ":j_0_0": [("E_out", "")],
                      "S_in": [(out, ":j_1_0")], ":j_1_0": [(out, "")]}

    def link_info(self, from_lane: str, to_lane: str) -> tuple[bool, bool]:
        return from_lane == "W_in", False  # major, not signalised


class _Leaders(MovingReads):
    """The world's leader of each vehicle, and every vehicle asked for."""

    def __init__(self, leaders: dict[str, str]) -> None:
        self.leaders = leaders
        self.asked: list[str] = []

    def leader(self, vehicle_id: str,  # type: ignore[override]
               range_m: float) -> tuple[str, float] | None:
        self.asked.append(vehicle_id)
        lead = self.leaders.get(vehicle_id)
        return (lead, 0.1) if lead else None


def _look(leaders: dict[str, str], ego_inside: bool = True, game: bool = False,
          out: str = "E_out"):
    src = _Merge(out)
    table = LinkTable(src)
    mine = table.passages(build_path(src, "W_in", ["W_in", "E_out"]))
    other = table.passages(build_path(src, "S_in", ["S_in", out]))
    index = JunctionIndex()
    index.add("o", other[0], -2.0)  # inside, on its internal lane
    seen = {"o": Sighting("o", True, other[0].s_start_m + 2.0, 0.0, L, W, ":j_1_0", game,
                          not game)}
    reads = _Leaders(leaders)
    scene = LinkScene(replace(SUMO_KNOWS, poses=False), table, index, {"ego": mine, "o": other},
                      seen.get, reads)
    s = mine[0].s_start_m + (3.0 if ego_inside else -20.0)
    ego = EgoKnowledge("ego", s, 5.0, L, W, lane_id=":j_0_0" if ego_inside else "W_in")
    return scene, ego, reads


def test_a_driver_whose_leader_is_the_ego_follows_it_and_the_view_says_so():
    scene, ego, _ = _look({"o": "ego"})
    (m,) = scene.look(ego).meetings
    assert m.merges and m.other_follows_ego
    (e,) = view_of(scene, ego, 1.0, 0.0).encounters
    assert e.other_keeps_rules and e.other_follows_ego


def test_through_the_vehicles_between_up_to_the_hops():
    chain = {"o": "a", "a": "b", "b": "ego"}  # three leaders: within FOLLOW_HOPS
    scene, ego, _ = _look(chain)
    assert scene.look(ego).meetings[0].other_follows_ego
    long = {"o": "a1"} | {f"a{i}": f"a{i + 1}" for i in range(1, FOLLOW_HOPS)} | {
        f"a{FOLLOW_HOPS}": "ego"}
    scene, ego, _ = _look(long)
    assert not scene.look(ego).meetings[0].other_follows_ego


def test_not_when_it_follows_another_or_nobody():
    for leaders in ({"o": "x"}, {}, {"o": "x", "x": "y"}):
        scene, ego, _ = _look(leaders)
        assert not scene.look(ego).meetings[0].other_follows_ego


def test_only_inside_at_a_merge_and_for_a_driver_of_the_world():
    scene, ego, reads = _look({"o": "ego"}, ego_inside=False)
    (m,) = scene.look(ego).meetings
    assert not m.other_follows_ego and "o" not in reads.asked  # not even asked
    scene, ego, reads = _look({"o": "ego"}, game=True)
    assert not scene.look(ego).meetings[0].other_follows_ego and "o" not in reads.asked
    scene, ego, reads = _look({"o": "ego"}, out="N_out")  # their ways cross, not merge
    ms = scene.look(ego).meetings
    assert ms and all(not m.merges and not m.other_follows_ego for m in ms)
    assert "o" not in reads.asked
