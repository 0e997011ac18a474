"""A vehicle ahead of the ego past the point where their ways merge is followed, not waited for
(``safe.merged_gap_m``, ``safe.FollowMerged``; world units: 4 m x 2 m ego, 5 m x 1.8 m other,
the game's default actions at 10 world metres per controller metre)."""

from __future__ import annotations

import math

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.policy import PARTNER, Candidate, Draft
from gt_plugin.control.safe import (MERGED_AHEAD, FollowMerged, GiveWay, SafetyFilter,
                                    merged_gap_m)
from gt_plugin.control.safety import SafetyOptions
from gt_plugin.game import GameParams

P = GameParams()
K = 10.0
L, W = 4.0, 2.0
LO, WO = 5.0, 1.8
OPT = SafetyOptions()
ACCEL, DECEL = 2.6, 4.5  # the ego's own limits [m/s^2] (full-scale's car)
MERGE = math.radians(6.0)


def _enc(d_me: float, d_other: float, v_other: float, merges: bool = True,
         **kw: object) -> Encounter:
    base: dict[str, object] = dict(other_is_game=False, other_keeps_rules=True,
                                   ego_major=False, other_major=True, merges=merges)
    base.update(kw)
    return Encounter("o", d_me, d_other, v_other, MERGE, LO, WO, **base)


def _view(speed: float, *enc: Encounter) -> EgoView:
    return EgoView("e", speed, L, W, K, ACCEL, DECEL, tuple(enc))


def _filtered(view: EgoView, accel: float, status: str = PARTNER) -> Draft:
    d = Draft()
    d.candidates.extend(Candidate(e, None, status) for e in view.encounters)
    d.accel_mps2 = accel
    SafetyFilter(P, "", "safe", OPT).apply(view, d)
    return d


def _room(d_me: float, d_other: float) -> float:
    return d_me - d_other - L / 2 - math.hypot(LO, WO) / 2


def test_the_room_behind_one_merged_ahead():
    view = _view(0.0)
    assert merged_gap_m(view, _enc(24.4, -0.8, 0.0)) == pytest.approx(_room(24.4, -0.8))
    # both past the point, the other further along
    assert merged_gap_m(view, _enc(-2.0, -9.0, 0.0)) == pytest.approx(_room(-2.0, -9.0))
    # not a merge, the other not yet past the point, behind the ego, or side by side
    assert merged_gap_m(view, _enc(24.4, -0.8, 0.0, merges=False)) is None
    assert merged_gap_m(view, _enc(24.4, 0.5, 0.0)) is None
    assert merged_gap_m(view, _enc(-5.0, -3.0, 0.0)) is None
    assert merged_gap_m(view, _enc(-0.5, -3.0, 0.0)) is None
    assert merged_gap_m(view, _enc(2.0, -1.0, 0.0)) is None
    assert merged_gap_m(view, _enc(24.4, -0.8, 0.0, known=False)) is None


def test_a_queue_through_an_oblique_merge_moves_up_behind_the_one_past_the_point():
    """cologne3, 10%, seed 1: a game car stood 24.4 m before a 6-degree merge for 160 s while a
    driver stood 0.8 m past the point, inside the merge's zone (the lanes within a band of each
    other for 22.5 m before it); the 24 cars behind it stalled."""
    band = dict(ego_band_m=(22.5, 20.0), other_band_m=(22.5, 20.0))  # the lanes close that long
    view = _view(0.0, _enc(24.4, -0.8, 0.0, **band))
    held = _filtered(_view(0.0, _enc(24.4, -0.8, 0.0, merges=False, **band)), ACCEL)
    assert held.note == "filter" and held.accel_mps2 <= 0.0  # as a crossing: wait
    kept = _filtered(view, ACCEL)
    assert kept.note == "" and kept.accel_mps2 == ACCEL  # as a merge: move up behind it


def test_the_game_leaves_out_one_merged_ahead_and_the_ego_does_not_give_way_to_it():
    view = _view(5.0, _enc(20.0, -1.0, 3.0))
    d = Draft()
    d.candidates.append(Candidate(view.encounters[0], None))
    FollowMerged().apply(view, d)
    assert d.candidates[0].status == MERGED_AHEAD
    approaching = _view(5.0, _enc(10.0, 8.0, 10.0))  # before the point: the ego gives way
    for v, note in ((view, ""), (approaching, "give way")):
        g = Draft()
        g.accel_mps2 = ACCEL
        GiveWay().apply(v, g)
        assert g.note == note


def test_one_that_has_left_its_zone_is_still_followed():
    """Past its 6-degree zone (20.6 m beyond the point) the other is still ahead on the merged
    lane; SUMO's car-following sees it only once both are on one lane."""
    view = _view(14.0, _enc(3.0, -22.0, 0.0))
    d = _filtered(view, ACCEL)
    assert d.note == "filter" and d.accel_mps2 < 0.0


@settings(max_examples=200, deadline=None)
@given(d_me=st.floats(-10.0, 60.0), d_other=st.floats(-40.0, -0.01), v=st.floats(0.0, 14.0))
def test_under_the_filter_the_ego_stops_behind_one_standing_past_the_merge(d_me, d_other, v):
    """Stepped with the filter's command (SUMO's update: the position moves by the new speed),
    the ego's front never reaches the disc around the other's footprint, wherever it starts with
    room enough to stop (its full braking, 1 m to spare)."""
    room = _room(d_me, d_other)
    # room enough to stop (else a conflict as any other, or already too late)
    assume(room > 0 and v * v / (2 * DECEL) <= room - 1.0 - v * P.dt_s)
    for _ in range(600):
        view = _view(v, _enc(d_me, d_other, 0.0))
        a = _filtered(view, ACCEL).accel_mps2
        v = max(v + a * P.dt_s, 0.0)
        d_me -= v * P.dt_s
        assert _room(d_me, d_other) > 0.0
        if v == 0.0 and a <= 0.0:
            break
