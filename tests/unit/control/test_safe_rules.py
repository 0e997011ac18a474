"""The ``safe`` policy's rules one at a time, each on a hand-made draft: what the module
docstrings of ``policy.py`` and ``safe.py`` say each one does, with the numbers worked out from
the kinematics they state (world units: 4 m x 2 m cars, 10 world metres per QCar metre)."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import EgoView, Encounter, NashController, Uncertainty, make_policy
from gt_plugin.control.policy import (CLEARED, PARTNER, Candidate, Draft, FollowDiverging,
                                      controller_angle)
from gt_plugin.control.safe import (COMFORT_DECEL_MPS2, HEADWAY_S, WORLD_YIELDS, GiveWay,
                                    InflateSafety, KeepClear, PredictReports, WorldYields,
                                    held_for_me, world_yields)
from gt_plugin.game import GameParams

P = GameParams()
K = 10.0
L, W = 4.0, 2.0


def _enc(oid: str, d_me: float, d_other: float, v_other: float = 0.0, **kw) -> Encounter:
    return Encounter(oid, d_me, d_other, v_other, math.pi / 2, L, W, **kw)


def _view(speed: float, *encounters: Encounter, **kw) -> EgoView:
    return EgoView("a", speed, L, W, K, 10.0, 8.0, tuple(encounters), time_s=0.0, **kw)


def _draft(accel: float, *candidates: Candidate) -> Draft:
    d = Draft()
    d.candidates.extend(candidates)
    d.accel_mps2 = accel
    return d


def test_predict_reports_moves_each_partner_on_by_its_reports_age():
    view = _view(5.0, uncertainty=Uncertainty(latency_s=0.2))
    moving, gone = _enc("b", 10.0, 20.0, 8.0), _enc("c", 10.0, 20.0, 8.0)
    draft = _draft(0.0, Candidate(moving, None), Candidate(gone, None, CLEARED))
    PredictReports().apply(view, draft)
    played, left = draft.candidates
    assert played.game.other_distance_m == pytest.approx(20.0 - 8.0 * 0.2)
    assert played.seen == moving and played.game._replace(other_distance_m=20.0) == moving
    assert left.game == gone  # not a partner: nothing to predict
    fresh = _draft(0.0, Candidate(moving, None))
    PredictReports().apply(_view(5.0), fresh)  # reports of no age
    assert fresh.candidates[0].game == moving


def test_inflate_safety_grows_each_partners_safety_distance_by_both_bounds():
    unc = Uncertainty(own_position_m=0.3, other_position_m=0.5)
    own, default, gone = Candidate(_enc("b", 10, 10), 0.6), Candidate(_enc("c", 10, 10), None), \
        Candidate(_enc("d", 10, 10), 0.6, CLEARED)
    draft = _draft(0.0, own, default, gone)
    InflateSafety(P).apply(_view(5.0, uncertainty=unc), draft)
    grow = (0.3 + 0.5) / K  # world metres to the controller's
    assert own.d_safe_m == pytest.approx(0.6 + grow, abs=1e-9)
    assert default.d_safe_m == pytest.approx(P.d_safe_m + grow, abs=1e-9)
    assert gone.d_safe_m == 0.6
    exact = Candidate(_enc("b", 10, 10), None)
    InflateSafety(P).apply(_view(5.0), _draft(0.0, exact))
    assert exact.d_safe_m is None  # exact states: the game's own


def _minor_driver(d_other: float, v_other: float, **kw) -> Encounter:
    """A SUMO driver on a minor link, the ego on the major one."""
    base = dict(other_major=False, ego_major=True, other_is_game=False, other_keeps_rules=True)
    base.update(kw)
    return _enc("m", 10.0, d_other, v_other, **base)


def test_a_world_driver_that_must_give_way_and_can_stop_comfortably_will():
    v = 10.0
    # its front is (L + W) / 2 ahead of its centre; it stops in v^2 / (2 * 4.5) plus a metre
    edge = (L + W) / 2 + v * v / (2 * COMFORT_DECEL_MPS2) + 1.0
    view = _view(5.0)
    assert world_yields(view, _minor_driver(edge + 0.01, v))
    assert not world_yields(view, _minor_driver(edge - 0.01, v))
    for kw in ({"other_keeps_rules": False}, {"other_inside": True}, {"ego_major": False},
               {"ego_major": None}, {"other_major": True}):
        assert not world_yields(view, _minor_driver(edge + 5.0, v, **kw)), kw
    yields, plays = _minor_driver(edge + 0.01, v), _minor_driver(edge - 0.01, v)
    draft = _draft(0.0, Candidate(yields, None), Candidate(plays, None))
    WorldYields().apply(view, draft)
    assert [c.status for c in draft.candidates] == [WORLD_YIELDS, PARTNER]


def test_a_world_driver_whose_link_gives_way_to_the_egos_will_whatever_the_letters():
    """Both links minor (a major road's left turn, which yields to the oncoming stream, against a
    side road), SUMO's foes making the side road give way to the turn (``other_gives_way``): as
    for a minor link against a major one (arterial4x4_unsig 30%, seed 0: a game car turning left
    off the major road stopped at its line for side-road drivers waiting for it, the side roads
    starved; 61 of SUMO's 72 arrivals)."""
    v = 10.0
    edge = (L + W) / 2 + v * v / (2 * COMFORT_DECEL_MPS2) + 1.0
    view = _view(5.0)
    turn = dict(ego_major=False, other_major=False, other_gives_way=True)
    assert world_yields(view, _minor_driver(edge + 0.01, v, **turn))
    assert not world_yields(view, _minor_driver(edge - 0.01, v, **turn))  # too close to stop
    assert not world_yields(view, _minor_driver(edge + 5.0, v, ego_major=False))  # open pair
    assert not world_yields(view, _minor_driver(edge + 5.0, v, **turn, other_keeps_rules=False))
    # inside, it waits only at its internal junction, clear of the ego's way, as before
    held = _minor_driver(30.0, 0.0, other_inside=True, other_wait_m=1.0 + L / 2, **turn)
    assert world_yields(view, held)
    assert not world_yields(view, held._replace(other_wait_m=-0.11 + L / 2))  # past it
    assert not world_yields(view, held._replace(other_across_path=True))  # standing across


def test_a_world_driver_inside_gives_way_only_at_its_internal_junction_and_clear_of_the_ego():
    view = _view(5.0)
    reach = L / 2 + W / 2  # at a right angle: half its length plus half the ego's width

    def inside(front_to_wait: float, d_other: float, v: float = 0.0, **kw) -> Encounter:
        # other_wait_m is its centre's distance to the wait point: the front's plus L / 2
        return _minor_driver(d_other, v, other_inside=True, other_wait_m=front_to_wait + L / 2,
                             **kw)

    # standing at its wait point, 0.05 m short of it: its centre stays 0.05 + d short of the
    # conflict, whose band it must keep clear of by the 0.1 m slack
    assert world_yields(view, inside(0.05, 0.05 + reach + 0.11))
    assert not world_yields(view, inside(0.05, 0.05 + reach + 0.09))  # it would wait in the way
    # moving, it must still stop comfortably before the wait point (0.1 m allowed)
    v = 6.0
    stop = v * v / (2 * COMFORT_DECEL_MPS2)  # 4 m
    assert world_yields(view, inside(stop - 0.09, 30.0, v))
    assert not world_yields(view, inside(stop - 0.11, 30.0, v))
    for kw in ({"other_keeps_rules": False}, {"ego_major": False}, {"other_major": True},
               {"other_across_path": True}):
        assert not world_yields(view, inside(1.0, 30.0, **kw)), kw
    assert not world_yields(view, inside(-0.11, 30.0))  # past its wait point: it drives on
    assert not world_yields(view, _minor_driver(30.0, 0.0, other_inside=True))  # no wait point
    # the lanes' own band, where longer than the straight-line figure, is the one to keep clear of
    banded = dict(other_band_m=(6.0, 6.0))
    assert not world_yields(view, inside(0.05, 0.05 + reach + 0.11, **banded))
    assert world_yields(view, inside(0.05, 0.05 + 6.0 + L / 2 + 0.11, **banded))


def test_a_world_driver_whose_link_waits_inside_gives_way_only_where_it_waits_clear_of_the_ego():
    """Not yet in the junction, on a link with an internal junction: SUMO lets it in and holds it
    there, so it gives way only if it can stop comfortably and that point is clear of the ego's
    band (ingolstadt21 30%: a permissive left turner held 5.4 m from the conflict, hit)."""
    view = _view(5.0)
    reach = L / 2 + W / 2  # at a right angle
    v = 6.0
    d_other = 40.0  # far enough to stop before the conflict comfortably

    def approaching(front_to_wait: float, **kw) -> Encounter:
        return _minor_driver(d_other, v, other_wait_m=front_to_wait + L / 2, **kw)

    # its front held where its centre stays reach + 0.11 short of the conflict: clear
    clear = d_other - (reach + 0.11)
    assert world_yields(view, approaching(clear))
    assert not world_yields(view, approaching(clear + 0.02))  # held 0.09 short: in the way
    assert world_yields(view, _minor_driver(d_other, v))  # no wait point: it stops before
    banded = dict(other_band_m=(6.0, 6.0))  # the lanes' own band, longer than the footprints'
    assert not world_yields(view, approaching(clear, **banded))
    assert world_yields(view, approaching(d_other - (6.0 + L / 2 + 0.11), **banded))


def test_the_ego_holds_at_its_stop_line_for_a_driver_that_waits_inside_across_its_way():
    v, d_me, entry = 5.0, 20.0, 12.0  # its centre 12 m from the junction's start: its front 10 m
    at_line = -v * v / (2 * (entry - L / 2 - 0.5))  # half a metre short of the stop line
    at_conflict = -v * v / (2 * (d_me - (L + W) / 2 - L / 2 - 0.5))  # GiveWay's usual stop
    reach = L / 2 + W / 2

    def inside(d_other: float, v_other: float, **kw) -> Encounter:
        base = dict(other_major=False, ego_major=True, other_is_game=False,
                    other_keeps_rules=True, other_inside=True, ego_entry_m=entry)
        base.update(kw)
        return _enc("m", d_me, d_other, v_other, **base)

    d = _draft(2.0)
    GiveWay().apply(_view(v, inside(2.0, 0.0, other_across_path=True)), d)
    assert d.accel_mps2 == pytest.approx(at_line) and d.note == "give way"
    # moving on to its internal junction, where it would stand in the ego's band: the same
    assert reach >= 2.0  # standing there, its centre 2 m from the point: in the band
    d = _draft(2.0)
    GiveWay().apply(_view(v, inside(5.0, 6.0, other_wait_m=3.0 + L / 2)), d)  # front 3 m short
    assert d.accel_mps2 == pytest.approx(at_line) and d.note == "give way"
    # standing clear of the ego's way (measured): only the usual stop short of the conflict
    d = _draft(2.0)
    GiveWay().apply(_view(v, inside(2.0, 0.0, other_across_path=False)), d)
    assert d.accel_mps2 == pytest.approx(at_conflict)
    # none of it once the ego is past its stop line, or for a driver that ignores the rules
    for kw in ({"ego_entry_m": L / 2 - 0.1, "ego_inside": True}, {"other_keeps_rules": False}):
        d = _draft(2.0)
        GiveWay().apply(_view(v, inside(2.0, 0.0, **{"other_across_path": True, **kw})), d)
        assert d.note == "", kw


def test_a_slow_car_stands_for_a_driver_waiting_inside_across_its_way_for_it():
    """A driver of SUMO's waiting inside across the ego's way, held there for the ego's link
    (``other_waits_for_ego``): the ego, slower than 2 m/s, stands now instead of creeping to its
    line (a car that moves keeps its request, and SUMO keeps the driver waiting for it:
    cologne1_unsig 10%, seed 1, a car crept at 0.15 m/s for 100 s, four U-turners waiting for
    it); faster, or for a driver not held for it, the constant braking to its line as before."""
    entry = 11.0 + L / 2 + 0.5  # its front 11.5 m from its line

    def give_way(v: float, **kw) -> float:
        e = _enc("m", 25.0, 2.0, 0.0, other_major=False, ego_major=True, other_is_game=False,
                 other_keeps_rules=True, other_inside=True, other_across_path=True,
                 ego_entry_m=entry, **kw)
        d = _draft(2.0)
        GiveWay().apply(_view(v, e), d)
        return d.accel_mps2

    at_line = lambda v: -v * v / (2 * 11.0)  # noqa: E731
    assert give_way(0.15, other_waits_for_ego=True) == pytest.approx(-0.15 / P.dt_s)
    assert give_way(1.9, other_waits_for_ego=True) == pytest.approx(-8.0)  # its max decel
    assert give_way(0.15) == pytest.approx(at_line(0.15))
    assert give_way(2.1, other_waits_for_ego=True) == pytest.approx(at_line(2.1))
    # inside a junction itself (another encounter there), it would stand in that junction's ways
    inside = _enc("x", 3.0, 9.0, 0.0, ego_inside=True)
    d = _draft(2.0)
    e = _enc("m", 25.0, 2.0, 0.0, other_major=False, ego_major=True, other_is_game=False,
             other_keeps_rules=True, other_inside=True, other_across_path=True,
             ego_entry_m=entry, other_waits_for_ego=True)
    GiveWay().apply(_view(0.15, e, inside), d)
    assert d.accel_mps2 == pytest.approx(at_line(0.15))


def test_a_driver_held_at_its_internal_junction_for_the_ego_and_measured_clear_is_passed():
    """One of SUMO's drivers standing inside at its link's internal junction, which SUMO makes
    wait for the ego's link, its footprint measured clear of the ego's way: it yields to the ego
    whatever the letters (both links major here) and the bands (its centre within the zone's
    reach), and GiveWay leaves the ego's command alone."""
    v, d_me, entry = 5.0, 20.0, 12.0
    reach = L / 2 + W / 2  # at a right angle
    d_other = reach - 0.5  # by the bands, it waits in the ego's way

    def held(front_to_wait: float = 0.05, v_other: float = 0.0, **kw) -> Encounter:
        base = dict(other_major=True, ego_major=True, other_is_game=False,
                    other_keeps_rules=True, other_inside=True, ego_entry_m=entry,
                    other_wait_m=front_to_wait + L / 2, other_waits_for_ego=True,
                    other_across_path=False)
        base.update(kw)
        return _enc("m", d_me, d_other, v_other, **base)

    view = _view(v, held())
    assert held_for_me(view, held()) and world_yields(view, held())
    assert not held_for_me(_view(0.05, held()), held())  # standing, the ego requests nothing
    d = _draft(2.0)
    GiveWay().apply(view, d)
    assert d.accel_mps2 == 2.0 and d.note == ""
    # not held for the ego, not measured (or across its way), moving, short of or past its wait
    # point, or one that ignores the rules: the ego stops at its line as before
    at_line = -v * v / (2 * (entry - L / 2 - 0.5))
    for kw in (dict(other_waits_for_ego=False), dict(other_across_path=None),
               dict(other_across_path=True), dict(v_other=0.2), dict(front_to_wait=0.2),
               dict(front_to_wait=-0.2), dict(other_keeps_rules=False)):
        e = held(**kw)
        assert not held_for_me(_view(v, e), e), kw
        d = _draft(2.0)
        GiveWay().apply(_view(v, e), d)
        if kw == dict(front_to_wait=-0.2):  # past it, it drives on: the usual stop short of it
            assert at_line < d.accel_mps2 < 0.0 and d.note == "give way"
        elif kw != dict(other_keeps_rules=False):
            assert d.accel_mps2 == pytest.approx(at_line) and d.note == "give way", kw


def test_follow_diverging_stops_a_metre_short_of_the_vehicle_ahead():
    v, gap = 10.0, 26.0
    draft = _draft(3.0)
    FollowDiverging().apply(_view(v, diverging_gap_m=gap), draft)
    assert draft.accel_mps2 == pytest.approx(-v * v / (2 * (gap - 1.0)))  # -2 m/s^2
    slow = _draft(-3.0)
    FollowDiverging().apply(_view(v, diverging_gap_m=gap), slow)
    assert slow.accel_mps2 == -3.0  # it brakes harder already
    too_close = _draft(3.0)
    FollowDiverging().apply(_view(v, diverging_gap_m=1.0), too_close)
    assert too_close.accel_mps2 == -8.0  # no room left: its full deceleration
    free = _draft(3.0)
    FollowDiverging().apply(_view(v), free)
    assert free.accel_mps2 == 3.0 and free.note == ""


def test_keep_clear_stops_before_a_junction_whose_exit_is_full():
    v = 10.0
    junction = 27.0  # its centre 27 m out: its front 25 m, and it stops half a metre short
    draft = _draft(2.0)
    KeepClear().apply(_view(v, junction_ahead_m=junction, exit_room_m=1.0), draft)
    assert draft.accel_mps2 == pytest.approx(-v * v / (2 * (junction - L / 2 - 0.5)))
    assert draft.note == "keep clear"
    room = _draft(2.0)
    KeepClear().apply(_view(v, junction_ahead_m=junction, exit_room_m=L), room)  # room for it
    assert room.accel_mps2 == 2.0 and room.note == ""
    braking = _draft(-5.0)
    KeepClear().apply(_view(v, junction_ahead_m=junction, exit_room_m=1.0), braking)
    assert braking.accel_mps2 == -5.0 and braking.note == ""  # it stops sooner already
    # too late to stop before it at 8 m/s^2 (10 m/s needs 6.25 m): it goes through
    late = _draft(2.0)
    KeepClear().apply(_view(v, junction_ahead_m=L / 2 + 5.0, exit_room_m=1.0), late)
    assert late.accel_mps2 == 2.0 and late.note == ""
    # at the junction already (its front within half a metre): stop there, as hard as it can
    there = _draft(2.0)
    KeepClear().apply(_view(v, junction_ahead_m=L / 2 + 0.3, exit_room_m=1.0), there)
    assert there.accel_mps2 == -8.0 and there.note == "keep clear"
    for ahead in (0.0, math.inf):  # inside one, or none ahead
        d = _draft(2.0)
        KeepClear().apply(_view(v, junction_ahead_m=ahead, exit_room_m=1.0), d)
        assert d.accel_mps2 == 2.0


def _major_driver(d_me: float, d_other: float, v_other: float, **kw) -> Encounter:
    """A SUMO driver with right of way: its link major, the ego's minor."""
    base = dict(other_major=True, ego_major=False, other_is_game=False, other_keeps_rules=True)
    base.update(kw)
    return _enc("m", d_me, d_other, v_other, **base)


def test_give_way_to_a_driver_with_right_of_way_that_arrives_before_the_ego_has_cleared():
    v, d_me = 5.0, 20.0
    clear = (L + W) / 2  # either one's centre this far past the point: clear of the other
    a_max = 10.0  # the view's accel (below the game's largest action, 10 QCar-m/s^2 * K)
    # the ego, at full throttle, clears in t_me; it needs the driver HEADWAY_S later than that
    t_me = (-v + math.sqrt(v * v + 2 * a_max * (d_me + clear))) / a_max
    v_o = 10.0
    gap = clear + v_o * (t_me + HEADWAY_S)  # the driver's distance that leaves just the headway
    stop = -v * v / (2 * (d_me - clear - L / 2 - 0.5))  # short of the conflict, half a metre
    draft = _draft(2.0, Candidate(_major_driver(d_me, gap - 1.0, v_o), None))
    GiveWay().apply(_view(v, *[c.seen for c in draft.candidates]), draft)
    assert draft.accel_mps2 == pytest.approx(stop) and draft.note == "give way"
    for accepted in (_major_driver(d_me, gap + 1.0, v_o),  # a gap it takes
                     _major_driver(d_me, gap - 1.0, v_o, other_keeps_rules=False),
                     _major_driver(d_me, gap - 1.0, v_o, other_major=False),
                     _major_driver(d_me, gap - 1.0, v_o, ego_inside=True),
                     _major_driver(-4.0, gap - 1.0, v_o)):  # the ego has cleared it
        d = _draft(2.0)
        GiveWay().apply(_view(v, accepted), d)
        assert d.accel_mps2 == 2.0 and d.note == "", accepted
    # inside the junction while the ego is not: it has right of way whatever the links say
    inside = _major_driver(d_me, gap - 1.0, v_o, other_major=False, other_inside=True)
    d = _draft(2.0)
    GiveWay().apply(_view(v, inside), d)
    assert d.accel_mps2 == pytest.approx(stop)
    # too close to stop short of it at 8 m/s^2: no give-way, the filter's business
    d = _draft(2.0)
    GiveWay().apply(_view(v, _major_driver(clear + L / 2 + 1.0, 3.0, v_o)), d)
    assert d.note == ""


def test_angles_stay_inside_the_games_range_at_a_microradian():
    for angle in (-1.0, 0.0, 1e-5, 1.0, 1.23456789, math.pi - 1e-5, math.pi, 4.0):
        a = controller_angle(angle)
        GameParams(crossing_angle_rad=a)  # a valid game at that angle
        assert round(a, 6) == a and 0.0099 < a < math.pi - 0.0099
        assert abs(a - min(max(angle, 0.01), math.pi - 0.01)) <= 5e-7


def test_the_safe_policy_adds_its_rules_around_the_papers():
    names = [r.name for r in make_policy("safe", NashController(P)).rules]
    paper = [r.name for r in make_policy("paper", NashController(P)).rules]
    assert [n for n in names if n in paper] == paper  # the paper's, in their order
    assert names == ["select partners", "the world yields", "follow merged", "predict reports",
                     "inflate safety",
                     "within reach", "break deadlocks", "play the game",
                     "cruise at the desired speed", "hold", "limits",
                     "follow diverging", "keep clear", "let in", "give way", "wait outside",
                     "safety filter"]


def test_driving_alone_the_safe_car_tracks_the_worlds_desired_speed_within_its_limits():
    from gt_plugin.control.safe import CruiseAtDesired

    rule = CruiseAtDesired(0.1)
    # (speed, desired, expected): the step that reaches it, else the accel (10) or decel (8)
    cases = ((13.0, 13.9, 9.0), (13.8, 13.9, 1.0), (0.0, 13.9, 10.0), (15.0, 13.9, -8.0),
             (13.9, 13.9, 0.0))
    for speed, v_des, expected in cases:
        view = EgoView("a", speed, L, W, 1.0, 10.0, 8.0, (), time_s=0.0, v_desired_mps=v_des)
        d = _draft(0.65)
        rule.apply(view, d)
        assert d.accel_mps2 == pytest.approx(expected), (speed, v_des)
        assert d.note == ""
    # the controller's own desired speed (the paper's cases), a game played, a held car: the
    # game's answer stays
    ahead = (_enc("b", 30.0, 30.0, 5.0),)  # something to meet ahead, not a partner (yet)
    for view_kw, draft_kw in (({}, {}), ({"v_desired_mps": 13.9}, {"played": ("b",)}),
                              ({"v_desired_mps": 13.9}, {"held": True}),
                              ({"v_desired_mps": 13.9, "encounters": ahead}, {})):
        view = EgoView("a", 5.0, L, W, 1.0, 10.0, 8.0, time_s=0.0, **view_kw)
        d = _draft(0.65)
        for k, v in draft_kw.items():
            setattr(d, k, v)
        rule.apply(view, d)
        assert d.accel_mps2 == 0.65, (view_kw, draft_kw)


def test_the_safe_chain_skips_the_free_answer_only_where_cruising_replaces_it():
    """``PlayGame(cruise_follows=True)`` leaves a lone car with the world's desired speed to
    ``CruiseAtDesired``: every such decision is the one the chain took with the free-driving
    answer computed and then replaced (two chains, each with its own memories), a car with the
    controller's own desired speed (the paper's cases) still gets the game's free answer, and a
    desired speed the game cannot use is refused as before."""
    from gt_plugin.control.policy import PlayGame, Policy

    skip = make_policy("safe", NashController(P))
    plays = [r for r in skip.rules if isinstance(r, PlayGame)]
    assert len(plays) == 1 and plays[0].cruise_follows
    fresh = make_policy("safe", NashController(P))
    computed = Policy("safe", tuple(PlayGame(r.controller, cruise_follows=False)
                                    if isinstance(r, PlayGame) else r for r in fresh.rules))
    lone = [dict(), dict(diverging_gap_m=12.0), dict(junction_ahead_m=9.0, exit_room_m=1.0),
            dict(diverging_gap_m=0.5, junction_ahead_m=30.0, exit_room_m=0.0)]
    for speed in (0.0, 3.3, 12.0, 13.0, 13.9, 15.0):
        for v_des in (13.9, 8.33, 3.0, None):
            for kw in lone:
                view = EgoView("a", speed, L, W, K, 10.0, 8.0, (), time_s=0.0,
                               v_desired_mps=v_des, **kw)
                got = skip.decide(view)
                assert got == computed.decide(view), (speed, v_des, kw)
                assert math.isfinite(got.accel_mps2)
    for bad in (0.0, -1.0, 1e-11, math.inf, math.nan):
        view = EgoView("a", 5.0, L, W, K, 10.0, 8.0, (), time_s=0.0, v_desired_mps=bad)
        for chain in (skip, computed):
            with pytest.raises(ValueError):
                chain.decide(view)
    # the paper's chain keeps computing it
    paper = make_policy("paper", NashController(P))
    assert not any(getattr(r, "cruise_follows", False) for r in paper.rules)
