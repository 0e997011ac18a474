"""A driver of the world whose way merges into the ego's behind it follows the ego
(``safe.follows_at_merge``; world units: 4 m x 2 m ego, 5 m x 1.8 m other, the game's default
actions at 10 world metres per controller metre)."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.control import EgoView, Encounter
from gt_plugin.control.kinematics import stopping_distance_m
from gt_plugin.control.policy import PARTNER, Candidate, Draft
from gt_plugin.control.safe import (FOLLOW_SPARE_M, GiveWay, SafetyFilter,
                                    follows_at_merge, world_yields)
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


def _gave_way(view: EgoView) -> Draft:
    d = Draft()
    d.accel_mps2 = ACCEL
    GiveWay().apply(view, d)
    return d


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


def test_before_the_junction_only_where_the_drivers_link_has_no_internal_junction():
    """Before the junction SUMO's junction model holds the ego at its line for the driver and
    lets it in on SUMO's own merge gap; a driver SUMO may hold at its link's internal junction
    could stand there beside the ego's way once the ego is in (cologne1_unsig 30%, seed 1)."""
    e = _enc(11.8, 40.0, 0.0, ego_inside=False, other_inside=False)
    assert follows_at_merge(_view(0.0, e), e)
    assert not follows_at_merge(_view(0.0, e), e._replace(other_wait_m=9.0))
    # inside, its internal junction does not matter: it takes the ego for its leader
    inside = e._replace(ego_inside=True, other_wait_m=9.0)
    assert follows_at_merge(_view(0.0, inside), inside)


def test_the_merging_car_at_its_line_goes_when_the_stream_leaves_it_room():
    """cologne3 30%, seed 3: a game car stood at the end of `8197886#0_0`, 23.1 m before the
    point where it merges into `200818108#0`'s stream, giving way and held by its filter from
    t = 28 s to the end (41 stalled behind it, SUMO's own run none). A driver far enough behind
    to stop behind it no longer holds it (SUMO's junction model still does, at its line, until
    SUMO's own merge gap); one close behind still does."""
    # 8 m/s, 42 m from the point: before the rule the car gave way to it (its gap test asks
    # for the whole merge cleared before the driver comes); now SUMO's model decides at the line
    far = _enc(23.1, 42.0, 8.0, ego_inside=False, other_inside=False, ego_major=False,
               other_major=True, ego_entry_m=4.3)
    assert follows_at_merge(_view(0.0, far), far)
    assert _gave_way(_view(0.0, far)).accel_mps2 == ACCEL  # no give-way of the game's own
    near = far._replace(other_distance_m=35.0)  # 7.4 m behind the ego's rear: it cannot stop
    assert not follows_at_merge(_view(0.0, near), near)
    held = _gave_way(_view(0.0, near))
    assert held.note == "give way" and held.accel_mps2 <= 0.0
    # the same far driver on a link with an internal junction: the ego still gives way
    waits = far._replace(other_wait_m=9.0)
    assert _gave_way(_view(0.0, waits)).note == "give way"


def test_not_ahead_of_the_ego_and_not_for_game_cars():
    e = _enc(11.8, 40.0, 0.0)
    assert follows_at_merge(_view(0.0, e), e)
    assert not follows_at_merge(_view(0.0, e), e._replace(merges=False))
    assert not follows_at_merge(_view(0.0, e), e._replace(other_keeps_rules=False))
    assert not follows_at_merge(_view(0.0, e), e._replace(known=False))
    assert not follows_at_merge(_view(0.0, e), e._replace(other_distance_m=11.8))  # level
    assert not follows_at_merge(_view(0.0, e), e._replace(other_distance_m=5.0))  # ahead
    # a game car is never one that keeps SUMO's rules (the view says so): the game settles it
    game = e._replace(other_is_game=True, other_keeps_rules=False, other_policy="safe")
    assert not follows_at_merge(_view(0.0, game), game)


def test_not_one_that_sumo_would_hold_in_the_egos_way():
    """Found in review: inside the junction, a driver whose link's internal junction lies ahead
    of it within the ego's zone (SUMO would hold it there, beside the ego, not behind it), or
    that stands across the ego's way, is guarded as before."""
    e = _enc(11.8, 40.0, 0.0)
    assert follows_at_merge(_view(0.0, e), e)
    held_in_way = e._replace(other_wait_m=34.0)  # held there, its centre 8.5 m before the point
    assert not follows_at_merge(_view(0.0, held_in_way), held_in_way)
    held_behind = e._replace(other_wait_m=5.0)  # held there, its centre 37.5 m before it
    assert follows_at_merge(_view(0.0, held_behind), held_behind)
    across = e._replace(other_across_path=True)
    assert not follows_at_merge(_view(0.0, across), across)


def test_the_bounds_and_the_spare_at_the_limit():
    """Just above and just below the limit, for each term (the property below draws few cases
    there)."""
    v = 10.0
    stop = stopping_distance_m(v, COMFORT_DECEL_MPS2)
    for unc, off in ((Uncertainty(), 0.0),
                     (Uncertainty(own_position_m=0.5, other_position_m=0.5), 1.0),
                     (Uncertainty(latency_s=0.2), v * 0.2)):
        behind = (L + LO) / 2 + stop + FOLLOW_SPARE_M + off
        for eps, want in ((0.01, True), (-0.01, False)):
            e = _enc(10.0, 10.0 + behind + eps, v)
            assert follows_at_merge(_view(0.0, e, unc=unc), e) is want, (unc, eps)
    # the other's speed bound: its stop at the faster speed
    fast = stopping_distance_m(v + 0.5, COMFORT_DECEL_MPS2)
    behind = (L + LO) / 2 + fast + FOLLOW_SPARE_M
    for eps, want in ((0.01, True), (-0.01, False)):
        e = _enc(10.0, 10.0 + behind + eps, v)
        assert follows_at_merge(_view(0.0, e, unc=Uncertainty(other_speed_mps=0.5)), e) is want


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


# cologne3 30%, seed 5, t = 25450 s: the game car stood 8.65 m before an 18-degree merge inside
# the cluster; two drivers of SUMO's stood on the merging internal lane, the first 7.38 m before
# the point, held at its internal junction for the car's link and measured across its way, the
# world naming the car its leader (0.1 m gap), the second behind the first
MERGE_18 = math.radians(18.07)


def _queued(follows: bool) -> tuple[Encounter, Encounter]:
    kw: dict[str, object] = dict(ego_major=True, other_major=False, ego_signal="G",
                                 other_signal="g", ego_band_m=(6.0, 0.0),
                                 other_band_m=(6.25, 0.0), other_waits_for_ego=True,
                                 other_follows_ego=follows)
    first = _enc(8.65, 7.38, 0.0, other_wait_m=2.25, other_across_path=True,
                 **kw)._replace(crossing_angle_rad=MERGE_18, other_length_m=4.3)
    second = first._replace(other_id="o2", other_distance_m=13.18, other_wait_m=8.05,
                            other_across_path=False)
    return first, second


def _car(*enc: Encounter) -> EgoView:
    """The traced car at rest (4.3 m x 1.8 m)."""
    return EgoView("e", 0.0, 4.3, 1.8, K, ACCEL, DECEL, tuple(enc))


def test_a_driver_the_world_queues_behind_the_ego_follows_it_whatever_the_lanes_say():
    """The traced states: by the lanes the first driver is nearer the merge point than the car
    and waits across its way, so the gap test and the in-the-way test both guard it, and the
    car's filter held it at rest while both stood (the approach behind them stood for the last
    70 s, 14 stalled). The world names the car as the one they follow: they follow it."""
    guarded = _queued(follows=False)
    view = _car(*guarded)
    assert not any(follows_at_merge(view, e) for e in guarded)
    held = _filtered(view, ACCEL)
    assert held.note == "filter" and held.accel_mps2 <= 0.0
    following = _queued(follows=True)
    view = _car(*following)
    assert all(follows_at_merge(view, e) and world_yields(view, e) for e in following)
    kept = _filtered(view, ACCEL)
    assert kept.note == "" and kept.accel_mps2 == ACCEL


def test_the_worlds_leader_counts_only_inside_and_only_at_a_merge():
    """Before the junction the stop line and SUMO's own merge gap decide (the tests above), so
    the world's leader does not; nor at a crossing, nor for a driver that does not keep the
    rules."""
    first, _ = _queued(follows=True)
    outside = first._replace(ego_inside=False, other_inside=False, other_wait_m=math.nan)
    assert not follows_at_merge(_car(outside), outside)  # 1.3 m nearer: the gap test decides
    assert not follows_at_merge(_car(first), first._replace(merges=False))
    assert not follows_at_merge(_car(first), first._replace(other_keeps_rules=False))
    assert not follows_at_merge(_car(first), first._replace(known=False))
