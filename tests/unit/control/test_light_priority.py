"""A light's right of way between two game vehicles of the ``safe`` policy (``safe.py``, "A
light's right of way among game vehicles"): the one on a permissive green (``g``) gives way to
the one on a green with priority (``G``), the one on ``G`` counts on it only while the other,
in the junction or not yet, can still stop comfortably, and the one on ``g`` always guards (world
units: 4 m x 2 m cars, 10 world metres per QCar metre)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.policy import PARTNER, Candidate, Draft
from gt_plugin.control.safe import (COMFORT_DECEL_MPS2, HEADWAY_S, WORLD_YIELDS, GiveWay,
                                    SafetyFilter, WorldYields, signal_priority, yields_to_me)
from gt_plugin.game import GameParams

P = GameParams()
K = 10.0
L, W = 4.0, 2.0
SAFE = "safe"


def _enc(d_me: float, d_other: float, v_other: float, ego_signal: str, other_signal: str,
         **kw) -> Encounter:
    base = dict(other_is_game=True, other_policy=SAFE, other_keeps_rules=False,
                ego_signal=ego_signal, other_signal=other_signal)
    base.update(kw)
    return Encounter("o", d_me, d_other, v_other, math.pi / 2, L, W, **base)


def _view(speed: float, *encounters: Encounter) -> EgoView:
    return EgoView("a", speed, L, W, K, 10.0, 8.0, tuple(encounters), time_s=0.0)


def _draft(accel: float, *encounters: Encounter) -> Draft:
    d = Draft()
    d.candidates.extend(Candidate(e, None) for e in encounters)
    d.accel_mps2 = accel
    return d


def test_the_light_settles_only_a_green_against_a_permissive_green_of_the_same_policy():
    assert signal_priority(_enc(10, 10, 5, "G", "g"), SAFE) is True
    assert signal_priority(_enc(10, 10, 5, "g", "G"), SAFE) is False
    for ego, other in (("G", "G"), ("g", "g"), ("", ""), ("G", ""), ("y", "g"), ("G", "y"),
                       ("G", "r"), ("o", "g")):
        assert signal_priority(_enc(10, 10, 5, ego, other), SAFE) is None, (ego, other)
    # one of SUMO's drivers keeps SUMO's rules (world_yields, GiveWay), one of another policy
    # keeps neither the game's nor this rule
    assert signal_priority(_enc(10, 10, 5, "G", "g", other_is_game=False), SAFE) is None
    assert signal_priority(_enc(10, 10, 5, "G", "g", other_policy="paper"), SAFE) is None


def test_the_green_counts_on_a_permissive_turner_that_can_still_stop_comfortably():
    v = 8.0
    # where the turner's own give-way stops it: its centre (L + W) / 2 before the point, less
    # its half length and half a metre; it needs v^2 / (2 * 4.5) to stop, plus half a metre
    edge = (L + W) / 2 + L / 2 + 0.5 + v * v / (2 * COMFORT_DECEL_MPS2) + 0.5
    view = _view(10.0)
    # inside the junction too: its give-way stops it there as outside (a left turner waiting
    # inside for a gap in the oncoming stream)
    for inside in (False, True):
        room = _enc(20, edge + 0.01, v, "G", "g")._replace(other_inside=inside)
        no_room = _enc(20, edge - 0.01, v, "G", "g")._replace(other_inside=inside)
        assert yields_to_me(view, room, SAFE), inside
        assert not yields_to_me(view, no_room, SAFE), inside
    for kw in ({"other_signal": "G"}, {"ego_signal": "g"}, {"other_policy": "paper"}):
        e = _enc(20, edge + 5.0, v, "G", "g")._replace(**kw)
        assert not yields_to_me(view, e, SAFE), kw
    draft = _draft(0.0, _enc(20, edge + 0.01, v, "G", "g"), _enc(20, edge - 0.01, v, "G", "g"))
    WorldYields(SAFE).apply(view, draft)
    assert [c.status for c in draft.candidates] == [WORLD_YIELDS, PARTNER]


def test_the_permissive_turner_gives_way_to_the_green_inside_the_junction_too():
    v, d_me = 5.0, 20.0
    clear = (L + W) / 2
    a_max = 10.0
    t_me = (-v + math.sqrt(v * v + 2 * a_max * (d_me + clear))) / a_max
    v_o = 10.0
    gap = clear + v_o * (t_me + HEADWAY_S)
    stop = -v * v / (2 * (d_me - clear - L / 2 - 0.5))
    for inside in (False, True):
        e = _enc(d_me, gap - 1.0, v_o, "g", "G", ego_inside=inside)
        d = _draft(2.0, e)
        GiveWay(SAFE).apply(_view(v, e), d)
        assert d.accel_mps2 == pytest.approx(stop) and d.note == "give way", inside
    for kept in (_enc(d_me, gap + 1.0, v_o, "g", "G"),  # a gap it takes
                 _enc(d_me, gap - 1.0, v_o, "G", "g"),  # it has the priority itself
                 _enc(d_me, gap - 1.0, v_o, "g", "g"),  # the light leaves it to the game
                 _enc(d_me, gap - 1.0, v_o, "g", "G", other_policy="paper")):
        d = _draft(2.0, kept)
        GiveWay(SAFE).apply(_view(v, kept), d)
        assert d.accel_mps2 == 2.0 and d.note == "", kept


@settings(max_examples=300, deadline=None)
@given(d_g=st.floats(0.5, 60.0), d_p=st.floats(0.5, 60.0), v_g=st.floats(0.0, 15.0),
       v_p=st.floats(0.0, 15.0), inside=st.booleans(),
       role=st.sampled_from(["-", "leader", "follower", "auto"]))
def test_one_of_the_pair_always_guards(d_g: float, d_p: float, v_g: float, v_p: float,
                                       inside: bool, role: str) -> None:
    """Whatever their states and roles, the turner on ``g`` guards the one on ``G``; where the
    one on ``G`` does not guard the turner, the turner is one that can still stop comfortably."""
    other_role = {"leader": "follower", "follower": "leader"}.get(role, role)
    green_sees = _enc(d_g, d_p, v_p, "G", "g", other_inside=inside, other_role=other_role)
    turner_sees = _enc(d_p, d_g, v_g, "g", "G", ego_inside=inside, other_role=role)
    green, turner = _view(v_g, green_sees), _view(v_p, turner_sees)
    f_green = SafetyFilter(P, role, SAFE)
    f_turner = SafetyFilter(P, other_role, SAFE)
    a, b = 10.0, 8.0
    assert not f_turner._defers_to_me(turner, turner_sees, a, b)
    assert not yields_to_me(turner, turner_sees, SAFE)
    if yields_to_me(green, green_sees, SAFE):
        assert d_p - (L + W) / 2 - L / 2 - 0.5 > v_p * v_p / (2 * COMFORT_DECEL_MPS2)
