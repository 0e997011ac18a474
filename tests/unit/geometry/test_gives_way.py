"""Who gives way to whom between two links, from each link's foes as SUMO states them
(``LinkTable.gives_way``; the hand-made crossing of ``test_junctions``, no SUMO)."""

from __future__ import annotations

from gt_plugin.geometry.junctions import LinkTable
from tests.unit.geometry.test_junctions import Junction, _link


CROSSING = {":c_0_0": (":c_1_0", ":c_2_0"), ":c_1_0": (":c_0_0",), ":c_2_0": (":c_0_0",)}


class WithFoes(Junction):
    """The crossing with right of way between links given as ``foes``: (from, to) -> the lanes
    whose vehicles have right of way over that link (what SUMO's ``lane.getFoes`` answers), and
    the links' conflicts as ``crossing``: internal lane -> the internal lanes of the links it
    conflicts with (``lane.getInternalFoes``; by default W -> E crosses S -> N and S -> W)."""

    def __init__(self, foes: dict[tuple[str, str], tuple[str, ...]],
                 lit: frozenset[tuple[str, str]] = frozenset(),
                 crossing: dict[str, tuple[str, ...]] | None = None) -> None:
        super().__init__()
        self.major = set()  # every link minor: the letters leave each pair open
        self.foes, self.lit = foes, lit
        self.crossing = CROSSING if crossing is None else crossing

    def internal_foes(self, internal_lane):
        return self.crossing.get(internal_lane, ())

    def link_info(self, from_lane, to_lane):
        return False, (from_lane, to_lane) in self.lit

    def link_foes(self, from_lane, to_lane):
        return self.foes.get((from_lane, to_lane), ())


def _pair(src: WithFoes):
    table = LinkTable(src)
    return table, _link(table, src, "W_in", "E_out").link, _link(table, src, "S_in", "N_out").link


def test_the_link_whose_foes_hold_the_others_approach_lane_gives_way():
    """S -> N yields to vehicles approaching on W_in (two minor links, as a side road against a
    major road's left turn): S -> N gives way to W -> E, not the other way round."""
    table, we, sn = _pair(WithFoes({("S_in", "N_out"): ("W_in",)}))
    assert sn.foes == frozenset({"W_in"}) and we.foes == frozenset()
    assert table.gives_way(sn, we) and not table.gives_way(we, sn)


def test_a_foe_named_by_its_internal_lane_counts_too():
    """SUMO names the internal lanes of the links an internal junction waits for."""
    table, we, sn = _pair(WithFoes({("S_in", "N_out"): (":c_0_0",)}))
    assert table.gives_way(sn, we) and not table.gives_way(we, sn)


def test_foes_both_ways_or_neither_leave_the_pair_open():
    both = WithFoes({("S_in", "N_out"): ("W_in",), ("W_in", "E_out"): ("S_in",)})
    table, we, sn = _pair(both)
    assert not table.gives_way(sn, we) and not table.gives_way(we, sn)
    table, we, sn = _pair(WithFoes({}))
    assert not table.gives_way(sn, we) and not table.gives_way(we, sn)
    # a lane that is neither's approach nor on its chain says nothing of the pair
    table, we, sn = _pair(WithFoes({("S_in", "N_out"): ("E_out", ":c_2_0")}))
    assert not table.gives_way(sn, we)


def test_under_a_light_the_foes_say_nothing():
    """A light's junction states its foes for the case that both links are green: the signal
    states decide there, not this."""
    for lit in (("W_in", "E_out"), ("S_in", "N_out")):
        table, we, sn = _pair(WithFoes({("S_in", "N_out"): ("W_in",)}, frozenset({lit})))
        assert not table.gives_way(sn, we), lit


def test_a_lane_named_for_another_of_its_links_says_nothing_of_a_link_sumo_does_not_cross():
    """SUMO names foes lane by lane: S -> N yields to a link from W_in, but where SUMO's junction
    logic has no conflict between S -> N and W -> E (neither's internal lanes among the other's
    internal foes), the pair is no right of way of SUMO's (cologne1's cluster: a straight
    yielding to the major straight beside a U-turn from the same lane)."""
    foes = {("S_in", "N_out"): ("W_in",)}
    table, we, sn = _pair(WithFoes(foes, crossing={}))
    assert sn.crossing == frozenset() and not table.gives_way(sn, we)
    # either link naming the other's internal lane as its foe makes it a conflict
    for crossing in ({":c_1_0": (":c_0_0",)}, {":c_0_0": (":c_1_0",)}):
        table, we, sn = _pair(WithFoes(foes, crossing=crossing))
        assert table.gives_way(sn, we), crossing
