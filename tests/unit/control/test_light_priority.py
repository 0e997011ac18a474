"""A light's right of way between two game vehicles of the ``safe`` policy (``safe.py``, "A
light's right of way among game vehicles"): the one on a permissive green (``g``) gives way to
the one on a green with priority (``G``), the one on ``G`` counts on it only while the other,
in the junction or not yet, can still stop comfortably and is not in its zone yet, and the one on
``g`` guards while it can so give way; after that the pair's usual one-guard rule settles it
(world units: 4 m x 2 m cars, 10 world metres per QCar metre)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.policy import PARTNER, Candidate, Draft
from gt_plugin.control.safe import (COMFORT_DECEL_MPS2, HEADWAY_S, WORLD_YIELDS, GiveWay,
                                    _ego_gives_way,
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


_band = st.one_of(st.none(), st.tuples(st.floats(0.0, 12.0), st.floats(0.0, 12.0)))


@settings(max_examples=400, deadline=None)
@given(d_g=st.floats(0.5, 60.0), d_p=st.floats(0.5, 60.0), v_g=st.floats(0.0, 15.0),
       v_p=st.floats(0.0, 15.0), inside=st.booleans(),
       role=st.sampled_from(["-", "leader", "follower", "auto"]),
       band_p=_band, band_g=_band, angle=st.floats(0.2, 2.9),
       l_g=st.floats(3.0, 6.0), w_g=st.floats(1.5, 2.2), l_p=st.floats(3.0, 6.0),
       w_p=st.floats(1.5, 2.2))
def test_one_of_the_pair_always_guards(d_g: float, d_p: float, v_g: float, v_p: float,
                                       inside: bool, role: str,
                                       band_p: tuple[float, float] | None,
                                       band_g: tuple[float, float] | None, angle: float,
                                       l_g: float, w_g: float, l_p: float, w_p: float) -> None:
    """Whatever their states, roles, footprints, angle and bands (each car's view of the pair
    mirrors the other's): the turner's own test of whether it can still give way is the green
    car's test of it; while it can, the light settles it (the turner guards, the green car does
    not); once it cannot, each filter decides as it would for a pair without a light; one of
    the two always guards the other, and one that is not guarded knows it is counted on."""
    other_role = {"leader": "follower", "follower": "leader"}.get(role, role)

    def pair(sig_g: str, sig_p: str) -> tuple[EgoView, Encounter, EgoView, Encounter]:
        green_sees = Encounter("p", d_g, d_p, v_p, angle, l_p, w_p, other_is_game=True,
                               other_policy=SAFE, ego_signal=sig_g, other_signal=sig_p,
                               other_inside=inside, other_role=other_role, ego_band_m=band_g,
                               other_band_m=band_p)
        turner_sees = Encounter("g", d_p, d_g, v_g, angle, l_g, w_g, other_is_game=True,
                                other_policy=SAFE, ego_signal=sig_p, other_signal=sig_g,
                                ego_inside=inside, other_role=role, ego_band_m=band_p,
                                other_band_m=band_g)
        green = EgoView("g", v_g, l_g, w_g, K, 10.0, 8.0, (green_sees,), time_s=0.0)
        turner = EgoView("p", v_p, l_p, w_p, K, 10.0, 8.0, (turner_sees,), time_s=0.0)
        return green, green_sees, turner, turner_sees

    green, green_sees, turner, turner_sees = pair("G", "g")
    a, b = 10.0, 8.0
    assert not yields_to_me(turner, turner_sees, SAFE)  # the green car never gives way
    turner_can = yields_to_me(green, green_sees, SAFE)
    assert _ego_gives_way(turner, turner_sees) == turner_can  # the same test on both sides
    green_defers = SafetyFilter(P, role, SAFE)._defers_to_me(green, green_sees, a, b)
    turner_defers = SafetyFilter(P, other_role, SAFE)._defers_to_me(turner, turner_sees, a, b)
    green_guards = not turner_can and not green_defers
    turner_guards = not turner_defers
    assert green_guards or turner_guards
    if turner_can:
        assert turner_guards and not green_guards
    else:  # as between two cars the light does not settle (both on `G`)
        g2, g2_sees, t2, t2_sees = pair("G", "G")
        assert green_defers == SafetyFilter(P, role, SAFE)._defers_to_me(g2, g2_sees, a, b)
        assert turner_defers == SafetyFilter(P, other_role, SAFE)._defers_to_me(
            t2, t2_sees, a, b)
    # where one does not guard the other, the other knows it is counted on (its fallback
    # keeps out of the first one's way; counting on it is the wider of the two tests)
    if not green_guards:
        assert SafetyFilter(P, other_role, SAFE)._counts_on_me(turner, turner_sees)
    if not turner_guards:
        assert SafetyFilter(P, role, SAFE)._counts_on_me(green, green_sees)


def test_a_turner_within_the_green_cars_band_no_longer_gives_way():
    """At rest 10 m from the point, the turner's give-way room by the footprints alone is
    positive; with the lanes' band 12 m long before the point it is already in the green car's
    zone (as the filter measures it): it cannot give way, so the green car does not count on it."""
    e = _enc(20.0, 10.0, 0.0, "G", "g")
    assert yields_to_me(_view(10.0, e), e, SAFE)
    banded = e._replace(other_band_m=(12.0, 3.0))
    assert not yields_to_me(_view(10.0, banded), banded, SAFE)


def test_a_turner_already_in_the_green_cars_way_is_guarded_by_it_and_stays():
    """cologne3 at 100%, seed 0, t = 187.8 s (full scale, 5 m x 1.8 m cars, 160 degrees, the
    lanes' bands as measured there): the turner on ``g`` stands inside the junction 4.6 m from
    its point with a car on ``G`` (its band 5.75 m before the point: the turner is in its way)
    coming at 5.3 m/s from 38.9 m. It cannot give way any more, so the green car guards it
    (it can still stop comfortably) and the turner, clearly first, does not guard the green car:
    at rest it keeps its braking. Before, the green car guarded it too (its footprint room was
    gone already), but the turner, by the light, guarded the green car in every case, found
    nothing safe and left soonest into the path of another car of that stream."""
    from gt_plugin.paramsets import load_params

    base = load_params("full-scale").base
    lo, wo = 5.0, 1.8
    turner_sees = Encounter("green", 4.6, 38.9, 5.26, math.radians(160), lo, wo,
                            other_is_game=True, other_policy=SAFE, ego_signal="g",
                            other_signal="G", ego_inside=True, other_inside=False,
                            ego_band_m=(5.75, 3.0), other_band_m=(3.0, 5.75))
    green_sees = Encounter("turner", 38.9, 4.6, 0.2, math.radians(160), lo, wo,
                           other_is_game=True, other_policy=SAFE, ego_signal="G",
                           other_signal="g", ego_inside=False, other_inside=True,
                           ego_band_m=(3.0, 5.75), other_band_m=(5.75, 3.0))
    turner = EgoView("turner", 0.2, lo, wo, 1.0, 2.6, 4.5, (turner_sees,), time_s=0.0)
    green = EgoView("green", 5.26, lo, wo, 1.0, 2.6, 4.5, (green_sees,), time_s=0.0)
    a, b = 2.6, 4.5
    assert not yields_to_me(green, green_sees, SAFE)  # too late to give way: in its way
    assert not SafetyFilter(base, "", SAFE)._defers_to_me(green, green_sees, a, b)  # it guards
    assert SafetyFilter(base, "", SAFE)._defers_to_me(turner, turner_sees, a, b)
    d = _draft(-1.0, turner_sees)
    SafetyFilter(base, "", SAFE).apply(turner, d)
    assert d.accel_mps2 == -1.0 and d.note == ""  # it stays at rest
