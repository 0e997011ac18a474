"""The link table's links and answers (signals, passages at a path's ends, asking again, mixing
conflicts with ``apart_after``) and the junction index's front approachers (no SUMO)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.geometry import lane_path
from gt_plugin.geometry.junctions import JunctionIndex, LinkTable
from tests.unit.geometry.test_junctions import Junction, _link


class Signalled(Junction):
    """The crossing with a traffic light on the W -> E link only."""

    def link_info(self, from_lane, to_lane):
        return (from_lane, to_lane) in self.major, (from_lane, to_lane) == ("W_in", "E_out")

    def link_foes(self, from_lane, to_lane):
        return ()

    def internal_foes(self, internal_lane):
        return ()


def test_a_link_knows_whether_a_traffic_light_controls_it():
    src = Signalled()
    table = LinkTable(src)
    assert _link(table, src, "W_in", "E_out").link.signalised is True
    assert _link(table, src, "S_in", "N_out").link.signalised is False


def test_a_junction_at_either_end_of_a_path_counts_only_with_its_approach_and_exit():
    """A path that starts inside a junction (no approach) or ends inside it (no exit) takes no
    link through it; one with both takes exactly one."""
    src = Junction()
    table = LinkTable(src)
    assert table.passages(lane_path(src, [":c_0_0", "E_out"])) == ()
    assert table.passages(lane_path(src, ["W_in", ":c_0_0"])) == ()
    assert table.passages(lane_path(src, [":c_0_0"])) == ()
    (p,) = table.passages(lane_path(src, ["W_in", ":c_0_0", "E_out"]))
    assert (p.link.from_lane, p.link.chain, p.link.to_lane) == ("W_in", (":c_0_0",), "E_out")


def test_a_crossing_is_at_the_point_where_the_chains_cross_and_asked_again_the_same():
    """W -> E along y = -1.6 and S -> N along x = 1.6 cross at (1.6, -1.6); the second answer for
    the pair is the first one (not lost)."""
    src = Junction()
    table = LinkTable(src)
    we, sn = _link(table, src, "W_in", "E_out").link, _link(table, src, "S_in", "N_out").link
    c = table.conflict(we, sn)
    assert c is not None and c.point == pytest.approx((1.6, -1.6))
    assert table.conflict(we, sn) == c
    assert table.conflict(sn, we).point == pytest.approx((1.6, -1.6))


def _links(table: LinkTable, src: Junction) -> dict[str, object]:
    return {"we": _link(table, src, "W_in", "E_out").link,
            "sn": _link(table, src, "S_in", "N_out").link,
            "sw": _link(table, src, "S_in", "W_out").link,
            "se": _link(table, src, "S_in", "E_out").link}


@pytest.mark.parametrize("apart_first", [False, True])
def test_conflicts_and_apart_after_mixed_in_one_table_answer_as_fresh_tables(apart_first):
    """Every ordered pair of links, asked for its conflict and for ``apart_after`` in either
    order, gets what a table that has only ever been asked that one question answers."""
    src = Junction()
    shared = LinkTable(src)
    links = _links(shared, src)
    names = list(links)

    def fresh(kind: str, a: str, b: str):
        t = LinkTable(src)
        ls = _links(t, src)
        return t.conflict(ls[a], ls[b]) if kind == "conflict" else t.apart_after(ls[a], ls[b])

    asks = [(kind, a, b) for a in names for b in names
            for kind in (("apart", "conflict") if apart_first else ("conflict", "apart"))]
    assert any(fresh("conflict", a, b) is not None for _, a, b in asks)  # some do meet
    for kind, a, b in asks + asks[::-1]:
        got = (shared.conflict(links[a], links[b]) if kind == "conflict"
               else shared.apart_after(links[a], links[b]))
        assert got == fresh(kind, a, b), (kind, a, b)


def test_an_occupant_carries_the_passage_it_was_added_with():
    src = Junction()
    table = LinkTable(src)
    p_we, p_sn = _link(table, src, "W_in", "E_out"), _link(table, src, "S_in", "N_out")
    idx = JunctionIndex()
    idx.add("in", p_sn, -1.0)
    idx.add("near", p_we, 3.0)
    assert {o.vehicle_id: o.passage for o in idx.at("c")} == {"in": p_sn, "near": p_we}


@pytest.mark.parametrize("near, far", [(0.5, 0.8), (0.01, 1.0), (1e-9, 0.5), (1.0, 1.5)])
def test_approachers_less_than_a_metre_from_the_junction_are_still_one_per_lane(near, far):
    """Only a centre at or past the chain's start is inside; any vehicle before it is an
    approacher, of which the front one of each lane is kept, however close it is."""
    src = Junction()
    table = LinkTable(src)
    p = _link(table, src, "W_in", "E_out")
    idx = JunctionIndex()
    idx.add("behind", p, far)
    idx.add("front", p, near)
    assert [o.vehicle_id for o in idx.at("c")] == ["front"]
    assert math.isclose(idx.at("c")[0].to_start_m, near)


class Merges(Junction):
    """The crossing, plus a W_in -> N_out left turn and an S_in -> N_out through a split chain
    (two internal lanes, as SUMO's ``via``), and a lane that leads elsewhere."""

    def __init__(self) -> None:
        super().__init__()
        self.shape.update({
            ":c_8_0": [(-4.2, -1.6), (-1.0, -1.0)], ":c_8_1": [(-1.0, -1.0), (1.6, 4.2)],
            "X_in": [(-60.0, 30.0), (-30.0, 30.0)], ":x_0_0": [(-30.0, 30.0), (-20.0, 30.0)],
            "X_out": [(-20.0, 30.0), (10.0, 30.0)],
        })
        self.links = {k: list(v) for k, v in self.links.items()}
        self.links["W_in"] = self.links.get("W_in", []) + [("N_out", ":c_8_0")]
        self.links[":c_8_0"] = [("N_out", ":c_8_1")]
        self.links[":c_8_1"] = [("N_out", "")]
        self.links["X_in"] = [("X_out", ":x_0_0")]
        self.links[":x_0_0"] = [("X_out", "")]


def test_the_links_merging_into_a_links_exit_come_from_the_other_approach_lanes_only():
    """Into N_out: S_in's through link and W_in's left turn (its chain of two lanes); from
    S_in's point of view only W_in's turn merges (its own lane's links are not merging, nor
    are links to other exits or of other junctions); asked again, the same links."""
    src = Merges()
    table = LinkTable(src)
    sn = _link(table, src, "S_in", "N_out").link
    got = table.merging(sn)
    assert [(m.from_lane, m.chain, m.to_lane) for m in got] == [
        ("W_in", (":c_8_0", ":c_8_1"), "N_out")]
    assert got[0].wait_m == pytest.approx(math.dist((-4.2, -1.6), (-1.0, -1.0)))
    assert table.merging(sn) is got
    turn = got[0]
    assert [(m.from_lane, m.to_lane) for m in table.merging(turn)] == [("S_in", "N_out")]
    assert table.merging(turn)[0] is sn  # interned: the link the paths use

