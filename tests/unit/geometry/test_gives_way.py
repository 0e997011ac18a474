"""Who gives way to whom between two links, from each link's foes as SUMO states them
(``LinkTable.gives_way``; the hand-made crossing of ``test_junctions``, no SUMO)."""

from __future__ import annotations

from gt_plugin.geometry.junctions import LinkTable
from tests.unit.geometry.test_junctions import Junction, _link


class WithFoes(Junction):
    """The crossing with right of way between links given as ``foes``: (from, to) -> the lanes
    whose vehicles have right of way over that link (what SUMO's ``lane.getFoes`` answers)."""

    def __init__(self, foes: dict[tuple[str, str], tuple[str, ...]],
                 lit: frozenset[tuple[str, str]] = frozenset()) -> None:
        super().__init__()
        self.major = set()  # every link minor: the letters leave each pair open
        self.foes, self.lit = foes, lit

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


def test_the_answer_is_kept_per_pair():
    src = WithFoes({("S_in", "N_out"): ("W_in",)})
    table, we, sn = _pair(src)
    assert table.gives_way(sn, we)
    src.foes.clear()  # the network does not change during a run: asked again, the same
    assert table.gives_way(sn, we)
