"""The control rules at the edges of their cases: equalities, signs, who decides a role, the pair's
own parameters, the messages of the tables. Numbers are worked out by hand from the formulas the
docstrings state (world units: 4 m x 2 m cars, 10 world metres per QCar metre); the mutants that
made these tests necessary are listed in docs/mutation.md."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import (EgoView, Encounter, FastThenBrake, Mutual, NashController,
                               Partner, StackelbergController, Uncertainty, make_policy)
from gt_plugin.control.kinematics import stop_accel_mps2, time_to_cover_s
from gt_plugin.control.policy import (PARTNER, CLEARED, RESOLUTION_DIGITS, Candidate, Draft,
                                      footprint_d_safe_m)
from gt_plugin.control.registry import (CONTROLLER_NAMES, GAME_CONTROLLER_NAMES,
                                        UnknownControllerError, UnknownPolicyError,
                                        controller_kind)
from gt_plugin.control.safe import (GiveWay, KeepClear, LivenessOptions, _ego_leads_auto,
                                    _stop_within)
from gt_plugin.control.safety import (SafetyOptions, footprint_half_m, in_the_others_way,
                                      standing_in_the_way, zone_clear_times)
from gt_plugin.game import (GameParams, PairConflict, VehicleState, free_action, solve_nash,
                            solve_nash_n, solve_stackelberg, solve_stackelberg_n)

K = 10.0
L, W = 4.0, 2.0


def _enc(oid: str = "b", d_me: float = 10.0, d_other: float = 10.0, v_other: float = 0.0,
         **kw) -> Encounter:
    return Encounter(oid, d_me, d_other, v_other, math.pi / 2, L, W, **kw)


def _view(speed: float, *encounters: Encounter, vid: str = "a", decel: float = 8.0,
          **kw) -> EgoView:
    return EgoView(vid, speed, L, W, K, 10.0, decel, tuple(encounters), time_s=0.0, **kw)


# --- kinematics ------------------------------------------------------------------------------

@pytest.mark.parametrize("speed", [1e-9, 0.5, 1.0, 3.0])
@pytest.mark.parametrize("room", [0.0, -2.0])
def test_no_room_and_moving_is_an_infinite_deceleration(speed, room):
    assert stop_accel_mps2(speed, room) == -math.inf
    assert stop_accel_mps2(0.0, room) == 0.0  # standing: nothing to do


# --- stopping within a distance (the safe rules' "stop before") -------------------------------

def test_stopping_within_no_room_is_refused_when_moving_faster_than_a_creep():
    # room = front - 0.5: none left at a front of 0.5 m or less
    for front in (0.5, 0.2, -1.0):
        assert _stop_within(_view(0.51), front) is None  # faster than 0.5 m/s: it cannot
        assert _stop_within(_view(0.5), front) == -8.0  # a creep brakes fully, no better option
        assert _stop_within(_view(0.3), front) == -8.0
        assert _stop_within(_view(0.0), front) == 0.0  # standing: stay


def test_stopping_within_some_room_is_the_constant_deceleration_that_does_it():
    # room 0.8 m at 0.6 m/s: -0.36 / 1.6
    assert _stop_within(_view(0.6), 1.3) == pytest.approx(-0.225)
    assert _stop_within(_view(1.0), 1.0) == pytest.approx(-1.0)  # room 0.5
    # exactly the vehicle's deceleration still does (4 m/s within 1 m: -8)
    assert _stop_within(_view(4.0), 1.5) == -8.0
    assert _stop_within(_view(4.0 + 1e-6), 1.5) is None  # a hair more than it has


# --- the auto role's rule for one pair ---------------------------------------------------------

@pytest.mark.parametrize("ego_major, other_major, ego_first_by_id, leads", [
    (True, False, False, True),    # right of way decides, whatever the ids
    (False, True, True, False),
    (True, True, True, True),      # same priority: the id decides
    (True, True, False, False),
    (False, False, True, True),
    (None, True, True, True),      # a priority not known: the id decides
    (None, False, False, False),
    (True, None, False, False),
    (False, None, True, True),
    (None, None, True, True),
    (None, None, False, False),
])
def test_the_auto_role_is_right_of_way_where_both_are_known_else_the_id(
        ego_major, other_major, ego_first_by_id, leads):
    ego, other = ("a", "b") if ego_first_by_id else ("b", "a")
    e = _enc(other, ego_major=ego_major, other_major=other_major)
    assert _ego_leads_auto(_view(1.0, e, vid=ego), e) is leads


# --- a partner standing in the way, the ego in the other's way ---------------------------------

def test_a_partner_stands_in_the_way_up_to_its_footprint_nearer_by_its_position_bound():
    reach = footprint_half_m(L, W, W, math.pi / 2)  # 2 + 1 = 3 m
    assert reach == 3.0
    for bound in (0.0, 0.75):
        unc = Uncertainty(other_position_m=bound)
        at = _enc(d_other=reach + bound)  # nearest within the bound: exactly at the edge
        assert standing_in_the_way(_view(0.0, at, uncertainty=unc), at)
        beyond = _enc(d_other=reach + bound + 1e-9)
        assert not standing_in_the_way(_view(0.0, beyond, uncertainty=unc), beyond)


def test_a_partner_in_a_measured_band_stands_in_the_way_as_far_as_the_band_reaches():
    band = (5.0, 1.0)  # before the point the lanes overlap 5 m: further than the 3 m footprint
    at = _enc(d_other=5.0 + L / 2, other_band_m=band)
    assert standing_in_the_way(_view(0.0, at), at)
    beyond = _enc(d_other=5.0 + L / 2 + 1e-9, other_band_m=band)
    assert not standing_in_the_way(_view(0.0, beyond), beyond)


def test_the_ego_is_in_the_others_way_up_to_its_footprint_nearer_by_the_bound():
    reach = footprint_half_m(L, W, W, math.pi / 2)
    for bound in (0.0, 0.75):
        unc = Uncertainty(other_position_m=bound)
        at = _enc(d_me=reach + bound)
        assert in_the_others_way(_view(0.0, at, uncertainty=unc), at)
        beyond = _enc(d_me=reach + bound + 1e-9)
        assert not in_the_others_way(_view(0.0, beyond, uncertainty=unc), beyond)


# --- the footprint safety distance --------------------------------------------------------------

def test_the_footprint_safety_distance_is_where_the_two_footprints_touch_crossing_square():
    """Ego 4 x 2, other 5 x 1.8 crossing at a right angle: the other's centre on the diagonal of
    the rectangle of half sides (4 + 1.8) / 2 and (5 + 2) / 2 touches the ego's corner."""
    e = Encounter("b", 10.0, 10.0, 0.0, math.pi / 2, 5.0, 1.8)
    touch = math.sqrt(2.9 ** 2 + 3.5 ** 2)  # world metres
    got = footprint_d_safe_m(_view(0.0, e), e, 0.05)
    assert got == round(0.05 + touch / K, RESOLUTION_DIGITS)
    assert got == pytest.approx(0.05 + 0.454532726, abs=1e-9)
    # at the QCar's own scale (1:1), in its metres
    view1 = EgoView("a", 0.0, 0.4, 0.2, 1.0, 1.0, 1.0, (e,))
    e1 = Encounter("b", 1.0, 1.0, 0.0, math.pi / 2, 0.5, 0.18)
    assert footprint_d_safe_m(view1, e1, 0.0) == pytest.approx(math.hypot(0.29, 0.35),
                                                              abs=1e-9)


def test_the_footprint_safety_distance_enters_the_game_rounded_like_every_state():
    e = Encounter("b", 10.0, 10.0, 0.0, math.pi / 2, 4.0, 2.0)
    exact = 0.1 + math.hypot(3.0, 3.0) / 3.0  # 0.1 + sqrt(2): not a 9-digit number
    got = footprint_d_safe_m(EgoView("a", 0.0, L, W, 3.0), e, 0.1)
    assert got != exact and got == round(exact, RESOLUTION_DIGITS)


# --- drafts --------------------------------------------------------------------------------------

def test_a_drafts_partners_are_its_candidates_still_in_the_game():
    d = Draft()
    a, b, c = Candidate(_enc("a"), None), Candidate(_enc("b"), None, CLEARED), \
        Candidate(_enc("c"), 0.5)
    d.candidates.extend([a, b, c])
    assert a.status == PARTNER and d.partners() == [a, c]


# --- options and the tables' messages ---------------------------------------------------------

@pytest.mark.parametrize("wait", [0.0, -1.0, math.inf, math.nan])
def test_the_deadlock_wait_must_be_a_finite_positive_time(wait):
    with pytest.raises(ValueError) as err:
        LivenessOptions(wait_s=wait)
    assert str(err.value) == f"wait_s must be a finite number > 0, got {wait!r}"
    assert LivenessOptions(wait_s=1e-3).wait_s == 1e-3


def test_unknown_names_are_messages_listing_the_known_ones():
    with pytest.raises(UnknownControllerError) as err:
        controller_kind("constant_speed", game_only=True)  # a controller, but not a game's
    assert str(err.value) == f"'constant_speed' is not one of {', '.join(GAME_CONTROLLER_NAMES)}"
    assert set(GAME_CONTROLLER_NAMES) < set(CONTROLLER_NAMES)
    with pytest.raises(UnknownControllerError) as err:
        controller_kind("nashh")
    assert str(err.value) == f"'nashh' is not one of {', '.join(CONTROLLER_NAMES)}"
    assert controller_kind("constant_speed").name == "constant_speed"
    # an error without a message prints as nothing (KeyError's own str would print "''")
    assert str(UnknownControllerError()) == "" and str(UnknownPolicyError()) == ""


# --- scripted obstacles at their switch --------------------------------------------------------

def test_fast_then_brake_brakes_from_its_brake_distance_on_until_its_final_speed():
    c = FastThenBrake(1.0, 2.0, 0.2, 0.1)
    assert c.decide(VehicleState(1.0 + 1e-9, 0.5), ()) == 0.0  # not yet within
    assert c.decide(VehicleState(1.0, 0.5), ()) < 0.0  # at the distance: braking
    assert c.decide(VehicleState(0.5, 0.2), ()) == 0.0  # at its final speed: holds it
    assert c.decide(VehicleState(0.5, 0.2 + 1e-6), ()) < 0.0


# --- the game controllers play each pair's own safety distance ---------------------------------

ME = VehicleState(0.7, 0.4)
OTHER = VehicleState(0.6, 0.4)


@pytest.mark.parametrize("d_safe", [0.25, 0.9])
def test_a_pair_is_played_at_its_own_safety_distance(d_safe):
    p = GameParams()
    partner = Partner(0.7, OTHER, 1.2, "b", d_safe)
    own = p.with_overrides(crossing_angle_rad=1.2, d_safe_m=d_safe)
    assert NashController(p).decide(ME, [partner], ego_id="a") == \
        solve_nash(ME, OTHER, own).ego_accel_mps2
    for leads in (True, False):
        assert StackelbergController(p, is_leader=leads).decide(ME, [partner], ego_id="a") == \
            solve_stackelberg(ME, OTHER, own, leads).ego_accel_mps2


def test_the_pairs_safety_distance_changes_the_answer_there():
    """The premise of the test above."""
    p = GameParams()
    answers = {NashController(p).decide(ME, [Partner(0.7, OTHER, 1.2, "b", d)], ego_id="a")
               for d in (0.25, None, 0.9)}
    assert len(answers) == 3


def test_many_partners_are_played_at_their_own_safety_distances():
    p = GameParams()
    partners = [Partner(0.7, OTHER, math.pi / 2, "c", 0.9),
                Partner(0.5, VehicleState(0.5, 0.3), 1.0, "b", 0.25)]
    mutual = [Mutual(0, 1, 0.4, 0.6, 1.5, 0.7)]
    # players ordered by id: b, then c
    conflicts = [PairConflict(0, 1, 0.5, 0.5, 1.0, 0.25), PairConflict(0, 2, 0.7, 0.6,
                                                                        math.pi / 2, 0.9),
                 PairConflict(2, 1, 0.4, 0.6, 1.5, 0.7)]
    speeds = [0.4, 0.3, 0.4]
    assert NashController(p).decide(ME, partners, mutual, "a") == \
        solve_nash_n(speeds, conflicts, p).ego_accel_mps2
    for leads in (True, False):
        assert StackelbergController(p, is_leader=leads).decide(ME, partners, mutual, "a") == \
            solve_stackelberg_n(speeds, conflicts, p, leads).ego_accel_mps2
    plain = [pp._replace(d_safe_m=None) for pp in partners]
    assert NashController(p).decide(ME, plain, mutual, "a") != \
        NashController(p).decide(ME, partners, mutual, "a")  # the premise: they matter here


# --- giving way to a driver with right of way, at its boundaries --------------------------------

def _major(d_other: float, v_other: float, d_me: float = 1.0, oid: str = "m", **kw) -> Encounter:
    """A SUMO driver on the major link, the ego on the minor one (both 4 x 2: each clears the
    other's path 3 m past its point)."""
    base = dict(other_major=True, ego_major=False, other_is_game=False, other_keeps_rules=True)
    base.update(kw)
    return Encounter(oid, d_me, d_other, v_other, math.pi / 2, L, W, **base)


def _give_way(scale: float, *enc: Encounter, accel: float = 1.0, speed: float = 0.0) -> Draft:
    d = Draft()
    d.accel_mps2 = accel
    GiveWay().apply(EgoView("a", speed, L, W, scale, math.inf, 8.0, tuple(enc), time_s=0.0), d)
    return d


def test_a_gap_of_exactly_the_headway_is_accepted():
    """From rest at 10 * scale = 2 m/s^2 the ego covers 1 + 3 m in 2 s; the driver, 9 - 3 m
    away at 2 m/s, arrives in 3 s = 2 s + HEADWAY_S."""
    assert _give_way(0.2, _major(9.0, 2.0)).note == ""
    d = _give_way(0.2, _major(9.0 - 1e-6, 2.0))
    assert d.note == "give way" and d.accel_mps2 == 0.0  # standing: it stays


def test_the_ego_is_taken_to_accelerate_at_most_ten_times_its_scale():
    # 2.95 s against 2 s + 1 s: refused at 2 m/s^2 (it would be accepted at 2.2)
    assert _give_way(0.2, _major(8.9, 2.0)).note == "give way"


def test_a_driver_already_at_its_clearance_arrives_now():
    # the ego needs 1 s to cover 1 m (from -2 m, at 2 m/s^2), plus the headway: 2 s; the driver,
    # at its clearance (3 m), is there at once however slowly it drives
    assert _give_way(0.2, _major(3.0, 0.5, d_me=-2.0)).note == "give way"


def test_a_slow_driver_is_timed_at_its_own_speed_down_to_a_tenth():
    # from 1 m at 0.5 m/s^2 the ego takes 4 s, plus 1 s headway; the driver takes 3 / 0.5 = 6 s
    assert _give_way(0.05, _major(6.0, 0.5)).note == ""
    assert _give_way(0.05, _major(6.0, 0.05)).note == ""  # slower still: at least as long
    assert _give_way(0.05, _major(5.0, 1.0)).note == "give way"  # 2 s: too close


def test_every_driver_is_looked_at_whatever_comes_before_it():
    near = _major(8.0, 2.0, oid="z")  # refuses the gap
    for first in (_major(8.0, 2.0, oid="k", other_keeps_rules=False),  # skipped: not a rule-keeper
                  _major(8.0, 2.0, oid="k", other_major=False),  # skipped: no right of way
                  _major(40.0, 2.0, oid="k")):  # a gap it accepts
        assert _give_way(0.2, first, near).note == "give way"


def test_a_cap_equal_to_the_command_changes_nothing():
    d = _give_way(0.2, _major(8.0, 2.0), accel=0.0)
    assert d.note == "" and d.accel_mps2 == 0.0


# --- the safety filter's zones, from the formula its docstring states ---------------------------

def test_a_zone_is_the_footprints_reach_grown_by_clearance_and_bounds_and_the_bands():
    opt = SafetyOptions()
    unc = Uncertainty(own_position_m=0.3, other_position_m=0.4)
    e = Encounter("b", 20.0, 30.0, 0.0, math.pi / 2, L, W, ego_band_m=(5.0, 1.0),
                  other_band_m=(1.0, 6.0))
    view = EgoView("a", 5.0, L, W, K, 10.0, 8.0, (e,), time_s=0.0)
    fp = footprint_half_m(L, W, W, math.pi / 2)  # 3 m: beyond it the bands decide if longer
    me_in, me_out = max(fp, 5.0 + L / 2), max(fp, 1.0 + L / 2)  # 7 and 3
    o_out = max(fp, 6.0 + L / 2)  # 8
    entry, leave, t_in, o_leave = zone_clear_times(view, e, 2.0, opt, unc, static=True)
    assert entry == pytest.approx(20.0 - me_in - (opt.clearance_m + 0.3))
    assert leave == pytest.approx(20.0 + me_out + opt.clearance_m + 0.3)
    assert t_in == math.inf  # 30 m off: standing there it is in nobody's way
    assert o_leave == pytest.approx(30.0 - 0.4 + o_out + opt.clearance_m + 0.4)
    near = e._replace(other_distance_m=2.0)  # standing across the ego's band already
    assert zone_clear_times(view, near, 2.0, opt, unc, static=True)[2] == 0.0


def test_a_moving_others_entry_is_timed_from_where_it_may_be_now():
    opt = SafetyOptions()
    unc = Uncertainty(other_position_m=0.4, other_speed_mps=0.5, latency_s=0.2)
    e = Encounter("b", 20.0, 30.0, 6.0, math.pi / 2, L, W)
    view = EgoView("a", 5.0, L, W, K, 10.0, 8.0, (e,), time_s=0.0)
    a_o = 2.0
    v = 6.5
    d_now = 30.0 - 0.4 - (v * 0.2 + a_o * 0.04 / 2)
    fp = footprint_half_m(L, W, W, math.pi / 2)
    _, _, t_in, o_leave = zone_clear_times(view, e, a_o, opt, unc)
    assert t_in == pytest.approx(time_to_cover_s(d_now - fp - (opt.clearance_m + 0.4),
                                                 v + a_o * 0.2, a_o))
    assert o_leave == pytest.approx(d_now + fp + opt.clearance_m + 0.4)
    # standing, with its speed known exactly: it starts no sooner than the start delay
    still = e._replace(other_speed_mps=0.0)
    _, _, t_still, _ = zone_clear_times(view, still, a_o, opt, Uncertainty())
    assert t_still == pytest.approx(opt.start_delay_s + time_to_cover_s(
        30.0 - fp - opt.clearance_m, 0.0, a_o))


# --- keep clear at its boundaries ---------------------------------------------------------------

def _keep_clear(speed: float, ahead: float, accel: float = 1.0) -> Draft:
    d = Draft()
    d.accel_mps2 = accel
    KeepClear().apply(EgoView("a", speed, L, W, K, 10.0, 8.0, (), time_s=0.0,
                              junction_ahead_m=ahead, exit_room_m=0.0), d)
    return d


def test_keep_clear_stops_before_a_blocked_junction_while_it_can():
    # front = ahead - L/2; it stops within front - 0.5
    d = _keep_clear(4.0, 3.5)  # 1 m of room at 4 m/s: exactly its 8 m/s^2 still does
    assert d.note == "keep clear" and d.accel_mps2 == -8.0
    assert _keep_clear(4.0 + 1e-6, 3.5).note == ""  # a hair faster: too late, it goes through
    d = _keep_clear(5.0, 2.5)  # the front at 0.5 m: no room; not more than 0.5 m off: it brakes
    assert d.note == "keep clear" and d.accel_mps2 == -8.0
    d = _keep_clear(3.0, 0.8)  # its front past the junction's start already: it brakes
    assert d.note == "keep clear" and d.accel_mps2 == -8.0
    assert _keep_clear(3.0, 0.8, accel=-8.0).note == ""  # already braking as hard: unchanged


def test_a_vehicle_out_of_reach_is_no_partner():
    p = GameParams()
    pol = make_policy("paper", NashController(p))
    near = _enc("near", 10.0, 12.0, 3.0)
    far = _enc("far", 10.0, 400.0, 3.0)
    d = pol.decide(EgoView("me", 2.0, L, W, K, math.inf, math.inf, (near, far)))
    assert d.partners == ("near",)


def test_free_driving_answers_each_speed_for_itself():
    p = GameParams()
    pol = make_policy("paper", NashController(p))
    for speed in (0.0, 2.0, 5.0, 2.0, 0.0):
        d = pol.decide(EgoView("me", speed, L, W, K, math.inf, math.inf, ()))
        assert d.accel_mps2 == free_action(VehicleState(0.0, speed / K), p) * K
