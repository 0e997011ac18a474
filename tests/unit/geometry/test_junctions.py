"""Links through a junction, where they meet, and the per-step index (hand-made lanes, no SUMO)."""

from __future__ import annotations

import math

from gt_plugin.geometry import build_path
from gt_plugin.geometry.junctions import JunctionIndex, LinkTable, junction_of
from tests.unit.geometry.lanes import HandMadeLanes


class Junction(HandMadeLanes):
    """A crossing ``c`` at full scale (lanes 3.2 m apart): W->E straight (the major link), and from
    S: straight to N, left to W, right to E (merging into W->E's exit lane)."""

    def __init__(self) -> None:
        self.shape = {
            "W_in": [(-50.0, -1.6), (-4.2, -1.6)], ":c_0_0": [(-4.2, -1.6), (4.2, -1.6)],
            "E_out": [(4.2, -1.6), (50.0, -1.6)],
            "S_in": [(1.6, -50.0), (1.6, -4.2)], ":c_1_0": [(1.6, -4.2), (1.6, 4.2)],
            "N_out": [(1.6, 4.2), (1.6, 50.0)],
            ":c_2_0": [(1.6, -4.2), (1.0, -1.0), (-1.0, 1.0), (-4.2, 1.6)],
            "W_out": [(-4.2, 1.6), (-50.0, 1.6)],
            ":c_3_0": [(1.6, -4.2), (2.6, -2.2), (4.2, -1.6)],  # S -> E, merges into E_out
        }
        self.links = {"W_in": [("E_out", ":c_0_0")],
                      "S_in": [("N_out", ":c_1_0"), ("W_out", ":c_2_0"), ("E_out", ":c_3_0")],
                      ":c_0_0": [("E_out", "")], ":c_1_0": [("N_out", "")],
                      ":c_2_0": [("W_out", "")], ":c_3_0": [("E_out", "")]}
        self.major = {("W_in", "E_out")}


    def link_info(self, from_lane, to_lane):
        return (from_lane, to_lane) in self.major, False

    def link_foes(self, from_lane, to_lane):
        return ()

    def internal_foes(self, internal_lane):
        return ()


def _link(table: LinkTable, src: Junction, start: str, end: str):
    (p,) = table.passages(build_path(src, start, [start, end]))
    return p


def test_junction_ids_may_hold_underscores():
    assert junction_of(":c_3_0") == "c"
    assert junction_of(":cluster_12_34_5_1") == "cluster_12_34"


def test_passages_carry_the_link_its_offset_and_right_of_way():
    src = Junction()
    table = LinkTable(src)
    p = _link(table, src, "W_in", "E_out")
    assert p.link.chain == (":c_0_0",) and p.link.junction == "c" and p.link.major
    assert p.s_start_m == src.lane_length("W_in")
    assert p.s_end_m == p.s_start_m + 8.4
    # one object per link: another path through it gets the same one
    assert _link(table, src, "W_in", "E_out").link is p.link


def test_crossing_links_meet_once_at_the_crossing_point():
    src = Junction()
    table = LinkTable(src)
    we, sn = _link(table, src, "W_in", "E_out").link, _link(table, src, "S_in", "N_out").link
    c = table.conflict(we, sn)
    assert c is not None
    assert math.isclose(c.s_a, 5.8) and math.isclose(c.s_b, 2.6)  # from each chain's start
    assert math.isclose(c.angle_rad, math.pi / 2)
    back = table.conflict(sn, we)
    assert math.isclose(back.s_a, c.s_b) and math.isclose(back.s_b, c.s_a)


def test_links_leaving_one_lane_diverge_and_part_after_a_while():
    src = Junction()
    table = LinkTable(src)
    straight = _link(table, src, "S_in", "N_out").link
    left = _link(table, src, "S_in", "W_out").link
    assert table.conflict(straight, left) is None  # they share their start: no crossing there
    apart = table.apart_after(left, straight)
    assert 0.0 < apart < left.length_m  # a car ahead on the other one is in the way until then


def test_links_into_one_lane_merge():
    src = Junction()
    table = LinkTable(src)
    we, right = _link(table, src, "W_in", "E_out").link, _link(table, src, "S_in", "E_out").link
    c = table.conflict(right, we)
    assert c is not None and math.isclose(c.s_a, right.length_m, rel_tol=1e-9)


def test_the_index_keeps_every_vehicle_inside_and_the_front_one_per_approach():
    src = Junction()
    table = LinkTable(src)
    p_we = _link(table, src, "W_in", "E_out")
    p_sn = _link(table, src, "S_in", "N_out")
    idx = JunctionIndex()
    idx.add("we_far", p_we, 30.0)
    idx.add("we_near", p_we, 8.0)   # in front of we_far on the same approach lane
    idx.add("sn_in", p_sn, -2.0)    # already inside
    idx.add("sn_in2", p_sn, -0.5)
    idx.add("sn_back", p_sn, 12.0)
    ids = {o.vehicle_id for o in idx.at("c")}
    assert ids == {"we_near", "sn_in", "sn_in2", "sn_back"}
    assert list(idx.at("elsewhere")) == []
