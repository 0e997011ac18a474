"""Two cars before a junction, each on the lane the other's way leaves from: the room from the
one behind to the rear of the one ahead (hand-made lanes, no SUMO). Edge ``A`` has two lanes:
``A_0`` turns right (to ``R``), ``A_1`` turns left (to ``L``). A path built for a lane change
still to make starts on the lane the car is on, through the chain of the lane it must change to
(as the loop builds it); random at 100%, seed 1: two such cars drove side by side to the lanes'
end and stood there, each beside the other's gap.
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from gt_plugin.geometry import build_path
from gt_plugin.geometry.junctions import JunctionIndex, LinkTable, Passage
from gt_plugin.perception import view_of
from gt_plugin.perception.knowledge import SUMO_KNOWS, EgoKnowledge, Sighting
from gt_plugin.perception.scene import LinkScene
from tests.unit.geometry.lanes import HandMadeLanes
from tests.unit.perception.reads import MovingReads

L, W = 5.0, 1.8


class TwoLanes(HandMadeLanes):
    def __init__(self) -> None:
        self.shape = {
            "A_0": [(-100.0, -4.8), (-8.0, -4.8)], "A_1": [(-100.0, -1.6), (-8.0, -1.6)],
            ":j_0_0": [(-8.0, -4.8), (-4.8, -8.0)], "R_0": [(-4.8, -8.0), (-4.8, -60.0)],
            ":j_1_0": [(-8.0, -1.6), (0.0, 0.0), (1.6, 8.0)], "L_0": [(1.6, 8.0), (1.6, 60.0)],
        }
        self.links = {"A_0": [("R_0", ":j_0_0")], "A_1": [("L_0", ":j_1_0")],
                      ":j_0_0": [("R_0", "")], ":j_1_0": [("L_0", "")]}

    def lane_edge(self, lane: str) -> str:
        return lane.rsplit("_", 1)[0] if not lane.startswith(":") else lane

    def edge_lanes(self, edge: str) -> list[str]:
        return [ln for ln in self.shape if ln.rsplit("_", 1)[0] == edge]

    def link_info(self, from_lane, to_lane):
        return True, False


def _swapped(src: TwoLanes, table: LinkTable, on: str, via: str, to: str) -> tuple[Passage, ...]:
    """The passages of a car on ``on`` whose way runs through ``via`` (another lane's chain)."""
    path = build_path(src, on, [on.rsplit("_", 1)[0], to.rsplit("_", 1)[0]])
    (own,) = table.passages(path)
    link = table.link(on, (via,), to)
    return (Passage(link, own.s_start_m),)


def _scene(ego_front_to_line_m: float, other_front_to_line_m: float, other_needs: bool = True,
           other_lane: str = "A_1", other_is_game: bool = True):
    """The ego on A_0 wants to turn left (A_1's chain); the other, on ``other_lane``, wants to
    turn right (A_0's chain) if ``other_needs``, else left (its own lane's)."""
    src = TwoLanes()
    table = LinkTable(src)
    passages = {"ego": _swapped(src, table, "A_0", ":j_1_0", "L_0")}
    if other_needs:
        passages["o"] = _swapped(src, table, other_lane, ":j_0_0", "R_0")
    else:
        passages["o"] = table.passages(build_path(src, other_lane, ["A", "L"]))
    start = passages["ego"][0].s_start_m
    ego = EgoKnowledge("ego", start - ego_front_to_line_m - L / 2, 8.0, L, W, lane_id="A_0")
    o_start = passages["o"][0].s_start_m
    o_centre_to_line = other_front_to_line_m + L / 2
    index = JunctionIndex()
    for vid, to_start in (("ego", ego_front_to_line_m + L / 2), ("o", o_centre_to_line)):
        index.add(vid, passages[vid][0], to_start)
    seen = {"o": Sighting("o", True, o_start - o_centre_to_line, 8.0, L, W, other_lane,
                          other_is_game, not other_is_game),
            "ego": Sighting("ego", True, ego.s_m, 8.0, L, W, "A_0", True, False)}
    scene = LinkScene(replace(SUMO_KNOWS, poses=False), table, index, passages, seen.get,
                      MovingReads())
    scene.other = EgoKnowledge("o", seen["o"].s_m, 8.0, L, W, lane_id=other_lane)
    return scene, ego


def test_the_link_knows_the_lane_sumo_enters_its_chain_from():
    src = TwoLanes()
    table = LinkTable(src)
    assert table.link("A_0", (":j_1_0",), "L_0").approach_lane == "A_1"
    assert table.link("A_1", (":j_1_0",), "L_0").approach_lane == "A_1"
    assert table.link("A_1", (":j_0_0",), "R_0").approach_lane == "A_0"


@pytest.mark.parametrize("ahead_m", [0.0, 3.0, 12.0])
def test_the_one_behind_sees_the_room_to_the_rear_of_the_one_ahead(ahead_m: float):
    """The other's front ``ahead_m`` nearer the line than the ego's: the room is from the ego's
    front to the other's rear (negative while they overlap); a tie goes to the smaller id
    ("ego" < "o": the ego is ahead, so it sees none)."""
    scene, ego = _scene(20.0, 20.0 - ahead_m)
    look = scene.look(ego)
    if ahead_m == 0.0:
        assert look.swap_room_m == math.inf
    else:
        assert look.swap_room_m == pytest.approx(ahead_m - L)
    view = view_of(scene, ego, 1.0, 0.0)
    assert view.swap_room_m == look.swap_room_m


def test_the_one_ahead_sees_none():
    scene, ego = _scene(10.0, 20.0)
    assert scene.look(ego).swap_room_m == math.inf


@pytest.mark.parametrize("ahead_m", [0.0, 1e-9, 3.0, -3.0])
def test_of_the_two_exactly_one_drops_back(ahead_m: float):
    """Each asks the same question of the same two cars: exactly one finds the other ahead,
    fronts within a micrometre (the two compute them by different roundings) being a tie that
    the larger id ("o") loses."""
    scene, ego = _scene(20.0, 20.0 - ahead_m)
    mine, theirs = scene.look(ego).swap_room_m, scene.look(scene.other).swap_room_m
    assert (mine < math.inf) != (theirs < math.inf)
    assert (theirs < math.inf) == (ahead_m < 1.0)  # the ego ahead, or a tie it wins


def test_an_ego_hidden_from_the_others_is_the_one_behind():
    """A third car nearer the junction on the ego's lane, on the same way, takes the ego's place
    in the index: the other cannot see the ego as the one ahead, so the ego drops back."""
    scene, ego = _scene(20.0, 25.0)
    assert scene.look(ego).swap_room_m == math.inf  # the ego ahead
    front = scene._passages["ego"][0]
    scene._index.add("x", front, 20.0 + L / 2 - 4.0)  # 4 m nearer, on the ego's link
    assert scene.look(ego).swap_room_m == pytest.approx(20.0 - (25.0 + L))


@pytest.mark.parametrize("kw", [{"other_needs": False}, {"other_lane": "A_0"},
                                {"other_is_game": False}])
def test_none_without_a_game_car_on_the_target_lane_that_must_change_onto_the_egos(kw):
    """The other keeps its own lane's way (no change to make), or it is on the ego's own lane
    (then it is the ego's leader or follower, car-following's business), or it is one of SUMO's
    drivers (its own lane-change model slows it to make the room)."""
    scene, ego = _scene(20.0, 15.0, **kw)
    assert scene.look(ego).swap_room_m == math.inf


def test_only_lanes_side_by_side_block_each_other():
    from gt_plugin.perception.scene import _beside

    assert _beside("A_0", "A_1") and _beside("A_2", "A_1")
    assert not _beside("A_0", "A_2") and not _beside("A_0", "B_1") and not _beside("A_0", "A_0")


def test_a_path_built_from_a_sibling_lane_does_not_merge_with_its_own_connection():
    """The way of a car with a lane change still to make runs from its lane through the chain
    of the lane it must change to: that lane's own link through the same chain is the car's
    way, not one merging into it (``LinkTable.merging``)."""
    src = TwoLanes()
    table = LinkTable(src)
    borrowed = table.link("A_0", (":j_1_0",), "L_0")
    assert borrowed.approach_lane == "A_1"
    assert table.merging(borrowed) == ()
    assert table.merging(table.link("A_1", (":j_1_0",), "L_0")) == ()  # nothing else into L_0
