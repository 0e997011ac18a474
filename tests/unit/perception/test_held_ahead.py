"""The room beyond a junction's exit when the vehicle ahead on the ego's own link may be held at
that link's internal junction (hand-made lanes, no SUMO): W_in leads through ``:j_0_0`` (10 m)
and ``:j_0_1`` (6 m, the internal junction between them) to E_out.

cologne1_unsig 30%, seed 0: SUMO held a leader at its link's internal junction, it went from
6.5 m/s to rest in 1.3 s, the ego saw it slow below ``BLOCKING_SPEED_MPS`` too late to stop at
the line, queued behind it inside the junction beside a left turn merging into its exit lane
and was hit there by a driver SUMO did not stop for it.
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from gt_plugin.geometry import build_path
from gt_plugin.geometry.junctions import JunctionIndex, LinkTable
from gt_plugin.perception.knowledge import SUMO_KNOWS, EgoKnowledge, Sighting
from gt_plugin.perception.scene import HOLD_DECEL_MPS2, LinkScene
from tests.unit.geometry.lanes import HandMadeLanes
from tests.unit.perception.reads import MovingReads

L, W = 5.0, 1.8
FIRST_M, SECOND_M = 10.0, 6.0  # the two internal lanes' lengths


class Split(HandMadeLanes):
    """``merge``: "beside", a link from S_in into E_out runs 1.5 m beside the ego's first
    internal lane (cologne1_unsig's turnaround beside a left turn into the same lane); "end",
    it joins E_out at 45 degrees at the junction's exit only; "": no other link."""

    def __init__(self, split: bool = True, merge: str = "beside") -> None:
        if split:
            self.shape = {
                "W_in": [(-60.0, 0.0), (-8.0, 0.0)], ":j_0_0": [(-8.0, 0.0), (2.0, 0.0)],
                ":j_0_1": [(2.0, 0.0), (8.0, 0.0)], "E_out": [(8.0, 0.0), (60.0, 0.0)],
            }
            self.links = {"W_in": [("E_out", ":j_0_0")], ":j_0_0": [("E_out", ":j_0_1")],
                          ":j_0_1": [("E_out", "")]}
        else:
            self.shape = {
                "W_in": [(-60.0, 0.0), (-8.0, 0.0)], ":j_0_0": [(-8.0, 0.0), (8.0, 0.0)],
                "E_out": [(8.0, 0.0), (60.0, 0.0)],
            }
            self.links = {"W_in": [("E_out", ":j_0_0")], ":j_0_0": [("E_out", "")]}
        if merge == "beside":
            self.shape["S_in"] = [(-60.0, -1.5), (-8.0, -1.5)]
            self.shape[":j_1_0"] = [(-8.0, -1.5), (4.0, -1.5), (8.0, 0.0)]
        elif merge == "end":
            self.shape["S_in"] = [(-30.0, -40.0), (-12.0, -22.0)]
            self.shape[":j_1_0"] = [(-12.0, -22.0), (8.0, 0.0)]
        if merge:
            self.links["S_in"] = [("E_out", ":j_1_0")]
            self.links[":j_1_0"] = [("E_out", "")]

    def link_info(self, from_lane, to_lane):
        return False, False  # a minor link


class LeaderReads(MovingReads):
    def __init__(self, leader: tuple[str, float]) -> None:
        self._leader = leader

    def leader(self, vehicle_id: str, range_m: float) -> tuple[str, float] | None:
        return self._leader if vehicle_id == "ego" else None


EGO_S_M = 30.0  # the ego's centre along its path


def _look(front_past_start_m: float, speed_mps: float, lane: str, split: bool = True,
          merge: str = "beside"):
    """The ego on W_in, 19.5 m before the junction (its front); the leader with its front
    ``front_past_start_m`` into the chain, driving at ``speed_mps``, on ``lane``."""
    src = Split(split, merge)
    table = LinkTable(src)
    path = build_path(src, "W_in", ["W_in", "E_out"])
    passages = {"ego": table.passages(path), "lead": table.passages(path)}
    mine = passages["ego"][0]
    index = JunctionIndex()
    centre_past = front_past_start_m - L / 2
    index.add("lead", passages["lead"][0], -centre_past)
    seen = {"lead": Sighting("lead", True, mine.s_start_m + centre_past, speed_mps, L, W, lane,
                             False, True)}
    my_front = EGO_S_M + L / 2
    gap = (mine.s_start_m + front_past_start_m - L) - my_front  # to its rear
    scene = LinkScene(replace(SUMO_KNOWS, poses=False), table, index, passages, seen.get,
                      LeaderReads(("lead", gap)))
    return scene.look(EgoKnowledge("ego", EGO_S_M, 8.0, L, W, lane_id="W_in")), mine, gap


def test_a_leader_that_can_still_stop_at_its_internal_junction_leaves_the_room_held_there():
    look, mine, _ = _look(front_past_start_m=6.0, speed_mps=4.0, lane=":j_0_0")
    assert mine.link.wait_m == pytest.approx(FIRST_M)
    # standing with its front at the internal junction, its rear is FIRST_M - L into the chain
    assert look.exit_room_m == pytest.approx((FIRST_M - L) - (FIRST_M + SECOND_M))


@pytest.mark.parametrize("merge", ["end", ""])
def test_held_where_no_way_merges_beside_the_queue_it_blocks_nothing(merge: str):
    """Behind the held leader the ego would stand on the chain's first 5 m: clear of a way that
    joins only at the exit (or of no way at all), so it may queue there as SUMO's drivers do."""
    look, _, _ = _look(front_past_start_m=6.0, speed_mps=4.0, lane=":j_0_0", merge=merge)
    assert look.exit_room_m == math.inf


def test_a_leader_too_fast_to_stop_there_blocks_nothing():
    to_wait = 2.0
    v = math.sqrt(2 * HOLD_DECEL_MPS2 * (to_wait + 0.5)) + 0.5  # it cannot stop there any more
    look, _, _ = _look(front_past_start_m=FIRST_M - to_wait, speed_mps=v, lane=":j_0_0")
    assert look.exit_room_m == math.inf


def test_a_leader_past_its_internal_junction_blocks_nothing_while_it_drives():
    look, _, _ = _look(front_past_start_m=FIRST_M + 2.0, speed_mps=2.0, lane=":j_0_1")
    assert look.exit_room_m == math.inf


def test_without_an_internal_junction_only_a_slow_leader_blocks():
    look, _, _ = _look(front_past_start_m=6.0, speed_mps=2.0, lane=":j_0_0", split=False)
    assert look.exit_room_m == math.inf
    look, _, gap = _look(front_past_start_m=6.0, speed_mps=0.5, lane=":j_0_0", split=False)
    assert look.exit_room_m == pytest.approx(6.0 - L - 16.0)


def test_a_slow_leader_blocks_where_it_is():
    """Slower than BLOCKING_SPEED_MPS it blocks where it stands now, as before."""
    look, _, _ = _look(front_past_start_m=6.0, speed_mps=0.5, lane=":j_0_0")
    assert look.exit_room_m == pytest.approx(6.0 - L - (FIRST_M + SECOND_M))
