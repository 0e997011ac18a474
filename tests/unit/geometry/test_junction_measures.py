"""What the link table measures, against the definitions (distances by dense sampling of the
polylines, not the module's projection), and the per-step index at its ties (no SUMO)."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.geometry import lane_path
from gt_plugin.geometry.junctions import (APART_M, BAND_M, JunctionIndex, LinkTable, Passage,
                                          _distance_to, passages_ahead)
from tests.unit.geometry.lanes import HandMadeLanes
from tests.unit.geometry.test_junctions import Junction, _link


def _sampled_distance(points, p, per_m: int = 400) -> float:
    """Shortest distance from p to the polyline, by sampling it densely (an upper bound within
    half a sample spacing of the truth)."""
    best = math.inf
    for a, b in zip(points, points[1:]):
        n = max(1, int(math.dist(a, b) * per_m))
        for k in range(n + 1):
            t = k / n
            best = min(best, math.dist(p, (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))))
    return best


class Polyline(HandMadeLanes):
    def __init__(self, pts):
        self.shape, self.links = {"l": pts}, {}


coords = st.floats(-5.0, 5.0)


@settings(max_examples=150)
@given(st.lists(st.tuples(coords, coords), min_size=2, max_size=5), st.tuples(coords, coords))
def test_distance_to_a_path_is_the_nearest_point_of_its_polyline(pts, p):
    path = lane_path(Polyline(pts), ["l"])
    got = _distance_to(path, p)
    sampled = _sampled_distance(path.points, p)
    assert got <= sampled + 1e-9  # never farther than a point of the line
    assert sampled - got <= 1.0 / 400  # and a point of the line is that near


@pytest.mark.parametrize("first, second", [("W_out", "N_out"), ("N_out", "W_out"),
                                           ("E_out", "N_out"), ("E_out", "W_out"),
                                           ("W_out", "E_out")])
def test_links_leaving_one_lane_part_where_they_are_apart_m_apart(first, second):
    """``apart_after``: the first 0.5 m sample of the chain at which the other path is at least
    ``APART_M`` away (the chain's length if none is); every earlier sample nearer than that."""
    src = Junction()
    table = LinkTable(src)
    a = _link(table, src, "S_in", first).link
    b = _link(table, src, "S_in", second).link
    apart = table.apart_after(a, b)
    pa = lane_path(src, ("S_in", *a.chain, a.to_lane))
    pb = lane_path(src, ("S_in", *b.chain, b.to_lane))
    start = pa.lengths[0]

    def dist(s):
        return _sampled_distance(pb.points, pa.pose_at(start + s)[:2])

    assert 0 < apart <= a.length_m + 1e-9
    if apart < a.length_m - 1e-9:
        assert apart % 0.5 == 0 and dist(apart) >= APART_M - 1e-3
    assert all(dist(k * 0.5) < APART_M for k in range(math.ceil(apart / 0.5)))
    assert table.apart_after(a, b) == apart  # asked again: the same (kept)


def test_a_merges_bands_cover_where_the_two_paths_are_within_band_m():
    """Each band (before, after) the conflict point: every 0.25 m sample within it is nearer
    than ``BAND_M`` to the other path, the next one out is not (or is past the chain)."""
    src = Junction()
    table = LinkTable(src)
    we, right = _link(table, src, "W_in", "E_out").link, _link(table, src, "S_in", "E_out").link
    c = table.conflict(right, we)
    pr = lane_path(src, ("S_in", *right.chain, right.to_lane))
    pw = lane_path(src, ("W_in", *we.chain, we.to_lane))
    for path, other, s_point, band, chain in ((pr, pw, pr.lengths[0] + c.s_a, c.band_a,
                                               right.length_m),
                                              (pw, pr, pw.lengths[0] + c.s_b, c.band_b,
                                               we.length_m)):
        before, after = band
        assert before % 0.25 == pytest.approx(0.0, abs=1e-9) or \
            before % 0.25 == pytest.approx(0.25, abs=1e-9)
        near = [s_point - k * 0.25 for k in range(1, round(before / 0.25) + 1)] + \
            [s_point + k * 0.25 for k in range(1, round(after / 0.25) + 1)]
        assert all(_sampled_distance(other.points, path.pose_at(s)[:2]) < BAND_M + 1e-3
                   for s in near)
        out_before, out_after = s_point - before - 0.25, s_point + after + 0.25
        end = path.lengths[0] + chain
        assert out_before < path.lengths[0] - 30.0 or \
            _sampled_distance(other.points, path.pose_at(out_before)[:2]) >= BAND_M - 1e-3
        assert out_after > end or \
            _sampled_distance(other.points, path.pose_at(out_after)[:2]) >= BAND_M - 1e-3
    assert c.band_a[0] > 0.0 and c.band_b[0] > 0.0  # the merge is close before its point


def test_a_link_meets_no_link_of_another_junction_and_not_itself():
    src = Junction()
    table = LinkTable(src)
    we = _link(table, src, "W_in", "E_out").link
    assert table.conflict(we, we) is None
    other = replace(we, key=99, junction="d")
    assert table.conflict(other, _link(table, src, "S_in", "N_out").link) is None


def test_the_index_breaks_a_tie_on_one_lane_by_the_lower_id_and_counts_zero_as_inside():
    src = Junction()
    table = LinkTable(src)
    p = _link(table, src, "W_in", "E_out")
    idx = JunctionIndex()
    idx.add("m", p, 5.0)
    idx.add("k", p, 5.0)
    idx.add("z", p, 5.0)
    assert [o.vehicle_id for o in idx.at("c")] == ["k"]
    idx.add("at_line", p, 0.0)  # its centre at the chain's start: inside
    assert [o.vehicle_id for o in idx.at("c")] == ["at_line", "k"]  # asked again: renewed
    idx.add("nearer", p, 4.0)
    assert [o.vehicle_id for o in idx.at("c")] == ["at_line", "nearer"]


def _passage(s_start, length):
    src = Junction()
    link = replace(_link(LinkTable(src), src, "W_in", "E_out").link, length_m=length)
    return Passage(link, s_start)


def test_passages_ahead_within_reach_and_not_yet_left_by_more_than_behind():
    ps = [_passage(10.0, 5.0), _passage(30.0, 5.0), _passage(60.0, 5.0)]
    assert [p.s_start_m for p in passages_ahead(ps, 0.0, 30.0, 0.0)] == [10.0, 30.0]
    assert [p.s_start_m for p in passages_ahead(ps, 0.0, 29.9, 0.0)] == [10.0]
    # left the first by exactly `behind`: still in it; by more: not
    assert [p.s_start_m for p in passages_ahead(ps, 17.0, 20.0, 2.0)] == [10.0, 30.0]
    assert [p.s_start_m for p in passages_ahead(ps, 17.1, 20.0, 2.0)] == [30.0]


def test_one_table_answers_every_pair_as_a_table_of_its_own_would():
    """What it keeps of one pair is never given for another (nor for their crossing)."""
    src = Junction()
    ends = ["N_out", "W_out", "E_out"]
    shared = LinkTable(src)
    links = {e: _link(shared, src, "S_in", e).link for e in ends}
    for a in ends:
        for b in ends:
            if a != b:
                shared.conflict(links[a], links[b])
    for a in ends:
        for b in ends:
            if a == b:
                continue
            fresh = LinkTable(src)
            want = fresh.apart_after(_link(fresh, src, "S_in", a).link,
                                     _link(fresh, src, "S_in", b).link)
            assert shared.apart_after(links[a], links[b]) == want, (a, b)
