"""A driver of the world whose way merges into the ego's behind it, the ego inside the junction,
follows the ego (``safe.follows_at_merge``; world units: 4 m x 2 m ego, 5 m x 1.8 m other, the
game's default actions at 10 world metres per controller metre)."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.kinematics import stopping_distance_m
from gt_plugin.control.policy import PARTNER, Candidate, Draft
from gt_plugin.control.safe import (FOLLOW_SPARE_M, SafetyFilter, follows_at_merge,
                                    world_yields)
from gt_plugin.control.safety import COMFORT_DECEL_MPS2, SafetyOptions
from gt_plugin.control.views import Uncertainty
from gt_plugin.game import GameParams

P = GameParams()
K = 10.0
L, W = 4.0, 2.0
LO, WO = 5.0, 1.8
ACCEL, DECEL = 2.6, 4.5  # the ego's own limits [m/s^2] (full-scale's car)
MERGE = math.radians(11.0)


def _enc(d_me: float, d_other: float, v_other: float, **kw: object) -> Encounter:
    base: dict[str, object] = dict(other_is_game=False, other_keeps_rules=True,
                                   ego_major=False, other_major=False, merges=True,
                                   ego_inside=True, other_inside=True,
                                   ego_band_m=(8.0, 0.0), other_band_m=(8.0, 0.0))
    base.update(kw)
    return Encounter("o", d_me, d_other, v_other, MERGE, LO, WO, **base)


def _view(speed: float, *enc: Encounter, unc: Uncertainty = Uncertainty()) -> EgoView:
    return EgoView("e", speed, L, W, K, ACCEL, DECEL, tuple(enc), uncertainty=unc)


def _filtered(view: EgoView, accel: float) -> Draft:
    d = Draft()
    d.candidates.extend(Candidate(e, None, PARTNER) for e in view.encounters)
    d.accel_mps2 = accel
    SafetyFilter(P, "", "safe", SafetyOptions()).apply(view, d)
    return d


# the game car and the driver it guarded, t = 93.5-96 s (cologne3_unsig 10%, seed 5), every 0.5 s:
# (ego speed, ego to the merge point, driver to the merge point, driver's speed)
TRACED = [(6.25, 16.4, 37.1, 10.71), (4.22, 14.0, 32.4, 8.46), (2.2, 12.5, 28.9, 6.21),
          (0.51, 12.0, 25.8, 5.63), (0.0, 11.9, 23.4, 4.3)]


def test_the_traced_states_the_ego_goes_on_ahead_of_the_driver_that_follows_it():
    """cologne3_unsig 10%, seed 5: inside the cluster a game car braked to a stop 11.8 m before
    an 11-degree merge for a driver coming behind it, which then stood behind it with the game
    car as its leader (``getLeader``); both stood for 16 s and the cluster locked up behind them
    (61 vehicles stalled at the end; SUMO's own run: 5)."""
    for v_me, d_me, d_other, v_other in TRACED:
        e = _enc(d_me, d_other, v_other)
        view = _view(v_me, e)
        assert follows_at_merge(view, e) and world_yields(view, e)
        kept = _filtered(view, ACCEL)
        assert kept.note == "" and kept.accel_mps2 == ACCEL
        # the same states at a crossing: the filter brakes the ego, as it did at the merge
        crossing = e._replace(merges=False)
        held = _filtered(_view(v_me, crossing), ACCEL)
        assert held.note == "filter" and held.accel_mps2 < 0.0


def test_not_before_the_junction_not_ahead_of_the_ego_and_not_for_game_cars():
    e = _enc(11.8, 40.0, 0.0)
    assert follows_at_merge(_view(0.0, e), e)
    assert not follows_at_merge(_view(0.0, e), e._replace(ego_inside=False))
    assert not follows_at_merge(_view(0.0, e), e._replace(merges=False))
    assert not follows_at_merge(_view(0.0, e), e._replace(other_keeps_rules=False))
    assert not follows_at_merge(_view(0.0, e), e._replace(known=False))
    assert not follows_at_merge(_view(0.0, e), e._replace(other_distance_m=11.0))  # level
    assert not follows_at_merge(_view(0.0, e), e._replace(other_distance_m=5.0))  # ahead
    game = e._replace(other_is_game=True, other_keeps_rules=False, other_policy="safe")
    assert not follows_at_merge(_view(0.0, game), game)


@settings(max_examples=300, deadline=None)
@given(d_me=st.floats(-5.0, 40.0), behind=st.floats(0.0, 80.0), v=st.floats(0.0, 20.0),
       pos=st.floats(0.0, 1.0), spd=st.floats(0.0, 1.0))
def test_only_one_that_can_stop_comfortably_behind_the_ego_where_it_stands(
        d_me: float, behind: float, v: float, pos: float, spd: float) -> None:
    """The definition: its room behind the ego's rear, both footprints and both position bounds
    off, exceeds its comfortable stop at its fastest plus the spare."""
    unc = Uncertainty(own_position_m=pos, other_position_m=pos, other_speed_mps=spd)
    e = _enc(d_me, d_me + behind, v)
    room = behind - (L + LO) / 2 - 2 * pos
    want = room > stopping_distance_m(v + spd, COMFORT_DECEL_MPS2) + FOLLOW_SPARE_M
    assert follows_at_merge(_view(0.0, e, unc=unc), e) is want


def test_a_fast_driver_close_behind_stays_guarded():
    """13 m/s, 22.9 m behind the ego (cologne3_unsig's driver when the game car began to brake):
    it could not stop behind a standing ego comfortably, so the filter still keeps the ego able
    to stop before its zone or clear of it."""
    e = _enc(20.0, 42.9, 13.0)
    assert not follows_at_merge(_view(8.3, e), e)
