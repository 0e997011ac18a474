"""The bands of a conflict (where the two centrelines are closer than ``BAND_M``) at the edges of
their window (the last 30 m of the approach lane, the chain), on hand-worked geometry, checked
against the definition with distances by dense sampling (no SUMO)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.geometry import lane_path
from gt_plugin.geometry.junctions import BAND_M, LinkTable, _distance_to
from tests.unit.geometry.lanes import HandMadeLanes
from tests.unit.geometry.test_junction_measures import _sampled_distance

STEP = 0.25  # [m] the bands' sample spacing
LOOKBACK = 30.0  # [m] how far before the chain the window starts


class Net(HandMadeLanes):
    """Lanes by shape; links from consecutive lanes of the given paths; no right of way."""

    def __init__(self, shape, paths) -> None:
        self.shape = shape
        self.links: dict[str, list[tuple[str, str]]] = {}
        for lanes in paths:
            self.links.setdefault(lanes[0], []).append((lanes[2], lanes[1]))
            self.links.setdefault(lanes[1], []).append((lanes[2], ""))

    def link_info(self, from_lane, to_lane):
        return False, False

    def link_foes(self, from_lane, to_lane):
        return ()

    def internal_foes(self, internal_lane):
        return ()


def _conflict(src: Net, a: tuple[str, str, str], b: tuple[str, str, str]):
    """The table's conflict of link a with link b, and each link's path and chain length."""
    table = LinkTable(src)
    la, lb = table.link(a[0], (a[1],), a[2]), table.link(b[0], (b[1],), b[2])
    c = table.conflict(la, lb)
    assert c is not None
    return c, lane_path(src, a), la.length_m, lane_path(src, b), lb.length_m


def _check_band(path, other, s_point: float, chain_m: float, band) -> None:
    """The band's definition: whole samples, inside the window, every sample in it closer than
    ``BAND_M`` to the other path, the next sample out of it either outside the window or not."""
    start = max(path.lengths[0] - LOOKBACK, 0.0)
    end = path.lengths[0] + chain_m
    before, after = band
    for side in band:
        assert side >= 0 and abs(side / STEP - round(side / STEP)) < 1e-9
    assert s_point - before >= start - 1e-9 and s_point + after <= end + 1e-9

    def dist(s: float) -> float:
        return _sampled_distance(other.points, path.pose_at(s)[:2], per_m=20)

    inside = [s_point - k * STEP for k in range(1, round(before / STEP) + 1)] + \
        [s_point + k * STEP for k in range(1, round(after / STEP) + 1)]
    assert all(dist(s) < BAND_M + 0.05 for s in inside)
    out_before, out_after = s_point - before - STEP, s_point + after + STEP
    assert out_before < start - 1e-9 or dist(out_before) >= BAND_M - 0.05
    assert out_after > end + 1e-9 or dist(out_after) >= BAND_M - 0.05


def _right_angle() -> Net:
    """a: 40 m west approach, chain east (0, 0) -> (8, 0); b: 36 m south approach, chain north
    along x = 7 from (7, -4) to (7, 4): they cross at (7, 0), 7 m into a's chain, 4 m into b's."""
    return Net({"A_in": [(-40.0, 0.0), (0.0, 0.0)], ":c_0_0": [(0.0, 0.0), (8.0, 0.0)],
                "A_out": [(8.0, 0.0), (48.0, 0.0)],
                "B_in": [(7.0, -40.0), (7.0, -4.0)], ":c_1_0": [(7.0, -4.0), (7.0, 4.0)],
                "B_out": [(7.0, 4.0), (7.0, 44.0)]},
               [("A_in", ":c_0_0", "A_out"), ("B_in", ":c_1_0", "B_out")])


def test_a_right_angle_crossings_bands_end_at_band_m_or_at_the_chains_end():
    """At right angles a point d along one path from the crossing is d from the other: the band
    holds the samples d = 0.25 .. 1.75 (2.0 is not closer than BAND_M), except that a's chain ends
    1 m after the crossing (its band stops there: after the chain car-following takes over)."""
    c, pa, chain_a, pb, chain_b = _conflict(_right_angle(), ("A_in", ":c_0_0", "A_out"),
                                            ("B_in", ":c_1_0", "B_out"))
    assert (c.s_a, c.s_b) == pytest.approx((7.0, 4.0))
    assert c.band_a == pytest.approx((1.75, 1.0))
    assert c.band_b == pytest.approx((1.75, 1.75))
    _check_band(pa, pb, 40.0 + c.s_a, chain_a, c.band_a)
    _check_band(pb, pa, 36.0 + c.s_b, chain_b, c.band_b)


def _side_by_side(approach_m: float) -> Net:
    """Two approach lanes 1.5 m apart (closer than BAND_M) of the given length; a's chain straight
    on, b's chain slanting into it: they merge at (8, 0), the end of both chains, onto one exit."""
    return Net({"A_in": [(-approach_m, 0.0), (0.0, 0.0)], ":c_0_0": [(0.0, 0.0), (8.0, 0.0)],
                "B_in": [(-approach_m, 1.5), (0.0, 1.5)], ":c_1_0": [(0.0, 1.5), (8.0, 0.0)],
                "E_out": [(8.0, 0.0), (48.0, 0.0)]},
               [("A_in", ":c_0_0", "E_out"), ("B_in", ":c_1_0", "E_out")])


@pytest.mark.parametrize("approach_m", [40.0, 30.5, 6.0])
def test_side_by_side_approaches_are_close_back_to_the_windows_start(approach_m):
    """Close all along: each band before the merge reaches back to the first sample in the
    window (the approach lane's last 30 m, or all of a shorter one; its first point included) and
    not beyond; after the merge (the chains' end) there is none."""
    c, pa, chain_a, pb, chain_b = _conflict(_side_by_side(approach_m),
                                            ("A_in", ":c_0_0", "E_out"),
                                            ("B_in", ":c_1_0", "E_out"))
    assert c.s_a == pytest.approx(8.0) and c.s_b == pytest.approx(chain_b)
    start = max(approach_m - LOOKBACK, 0.0)
    s_a = approach_m + c.s_a
    assert c.band_a == pytest.approx((s_a - start, 0.0))  # a whole number of samples here
    s_b = approach_m + c.s_b
    assert c.band_b[0] == pytest.approx(math.floor((s_b - start) / STEP + 1e-9) * STEP)
    assert c.band_b[1] == 0.0
    _check_band(pa, pb, s_a, chain_a, c.band_a)
    _check_band(pb, pa, s_b, chain_b, c.band_b)


class Polyline(HandMadeLanes):
    def __init__(self, pts) -> None:
        self.shape, self.links = {"l": pts}, {}


@pytest.mark.parametrize("pts", [
    [(0.0, 0.0), (0.0, 0.0), (3.0, 4.0)],      # a repeated vertex
    [(0.0, 0.0), (1e-200, 0.0)],               # a segment whose squared length underflows to 0
    [(1.0, 1.0), (1.0, 1.0)],                  # a single point, twice
])
def test_a_paths_own_vertices_are_at_distance_zero_from_it(pts):
    """Degenerate segments (no length, or too short for their squared length) still hold their
    own first point."""
    path = lane_path(Polyline(pts), ["l"])
    for p in pts[:-1]:
        assert _distance_to(path, p) == 0.0, p
