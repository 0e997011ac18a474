"""What the policy's rules hand the game, each input in a case where it changes the answer:
roles by right of way only where both rights are known, the ego's id, its desired speed, the
reach at its own speed in controller units, the partners' own conflicts (every one listed, at the
partners' safety distance); and the policy tables' checks (world units: 4 m x 2 m cars, 10
world metres per controller metre)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import pytest

from gt_plugin.control import (ControllerConfig, EgoView, Encounter, MutualEncounter,
                               NashController, PolicyOptions, StackelbergController,
                               build_controller, make_policy, signal_separates)
from gt_plugin.control.policy import Draft, PlayGame
from gt_plugin.control.safe import SafeOptions, SafetyFilter
from gt_plugin.control.safety import SafetyOptions
from gt_plugin.game import (GameParams, PairConflict, VehicleState, nash_action, solve_nash_n,
                            stackelberg_action)

P = GameParams()
K = 10.0
RIGHT = round(math.pi / 2, 6)


def enc(oid: str, d_me: float, d_other: float, v_other: float = 0.0, **kw) -> Encounter:
    return Encounter(oid, d_me, d_other, v_other, math.pi / 2, 4.0, 2.0, **kw)


def view(*encounters: Encounter, speed: float = 0.0, vid: str = "me", **kw) -> EgoView:
    return EgoView(vid, speed, 4.0, 2.0, K, math.inf, math.inf, tuple(encounters), **kw)


AUTO = build_controller("stackelberg", ControllerConfig(P, "auto"))
AT = P.with_overrides(crossing_angle_rad=RIGHT)
ME = VehicleState(0.6, 0.2)


@pytest.mark.parametrize("ego_major, other_major", [(True, None), (None, True), (False, None),
                                                    (None, None)])
def test_an_auto_ego_takes_its_role_by_id_unless_both_rights_of_way_are_known(
        ego_major, other_major):
    """Right of way decides only between two known rights; else the lower id leads: ``b`` leads
    ``me``, and ``me`` follows, whatever one side's right says alone."""
    e = enc("b", 6.0, 6.0, 2.0, ego_major=ego_major, other_major=other_major)
    got = make_policy("paper", AUTO).decide(view(e, speed=2.0)).accel_mps2
    assert got == stackelberg_action(ME, ME, AT, False) * K
    e_low = enc("z", 6.0, 6.0, 2.0, ego_major=ego_major, other_major=other_major)
    got = make_policy("paper", AUTO).decide(view(e_low, speed=2.0)).accel_mps2
    assert got == stackelberg_action(ME, ME, AT, True) * K
    assert stackelberg_action(ME, ME, AT, True) != stackelberg_action(ME, ME, AT, False)


def test_the_game_is_played_at_the_worlds_desired_speed():
    e = enc("o", 10.0, 12.0, 3.0)
    d = make_policy("paper", NashController(P)).decide(
        view(e, speed=2.0)._replace(v_desired_mps=4.0))
    at = AT.with_overrides(v_desired_mps=0.4)
    assert d.accel_mps2 == nash_action(VehicleState(1.0, 0.2), VehicleState(1.2, 0.3), at) * K
    assert at.v_desired_mps != P.v_desired_mps and \
        nash_action(VehicleState(1.0, 0.2), VehicleState(1.2, 0.3), AT) * K != d.accel_mps2


def test_the_reach_is_the_egos_at_its_speed_in_controller_units():
    """A partner the ego cannot bring within the collision term's range at its own speed
    (world speed / scale) is out of reach; a little nearer, it is in."""
    speed_w = 8.0  # 0.8 controller m/s
    far = P.collision_range_m() + P.reach_m(speed_w / K)
    pol = make_policy("paper", NashController(P))
    out = enc("o", (far + 0.02) * K, 5.0)  # the other within reach: the ego's reach decides
    inside = enc("o", (far - 0.02) * K, 5.0)
    assert pol.decide(view(out, speed=speed_w)).partners == ()
    assert pol.decide(view(inside, speed=speed_w)).partners == ("o",)


def test_a_held_vehicle_with_no_partner_holds_its_speed():
    """``PlayGame`` itself sets 0 for a held vehicle that plays nobody (not the free action)."""
    d = Draft()
    d.held = True
    PlayGame(NashController(P)).apply(view(speed=2.0), d)
    assert d.accel_mps2 == 0.0


BASE = (enc("b", 10.0, 6.0, 2.0), enc("a", 8.0, 6.0, 3.0))  # the ego at 3 m/s
MUTUAL = MutualEncounter("a", "b", 3.0, 3.0, math.pi / 3)
SLOW = (enc("b", 6.0, 6.0, 1.0), enc("a", 6.0, 6.0, 2.0))  # the ego at 2 m/s
SLOW_MUTUAL = MutualEncounter("a", "b", 3.0, 7.0, math.pi / 3)


def _three_player(encounters: tuple[Encounter, Encounter], ego_speed: float,
                  mutual: MutualEncounter, mutual_d_safe: float | None,
                  margin: float = 0.0) -> float:
    """The game by hand: the ego, then ``a`` and ``b`` (by id), in controller units."""
    b, a = encounters
    touch = math.hypot(3.0, 3.0) / K
    d_safe = None if margin == 0.0 else round(margin + touch, 9)
    game = [PairConflict(0, 1, a.ego_distance_m / K, a.other_distance_m / K, RIGHT, d_safe),
            PairConflict(0, 2, b.ego_distance_m / K, b.other_distance_m / K, RIGHT, d_safe),
            PairConflict(1, 2, mutual.a_distance_m / K, mutual.b_distance_m / K,
                         round(math.pi / 3, 6), mutual_d_safe)]
    speeds = [ego_speed / K, a.other_speed_mps / K, b.other_speed_mps / K]
    return solve_nash_n(speeds, game, P).ego_accel_mps2 * K


def test_every_conflict_between_partners_is_played_whatever_is_listed_before_it():
    """A conflict with a vehicle that is no partner, listed first, does not hide the partners'
    own after it."""
    stranger = MutualEncounter("a", "zz", 3.0, 3.0, math.pi / 3)
    pol = make_policy("paper", NashController(P))
    got = pol.decide(view(*BASE, speed=3.0)._replace(mutual=(stranger, MUTUAL)))
    want = _three_player(BASE, 3.0, MUTUAL, None)
    assert got.accel_mps2 == want
    assert want != pol.decide(view(*BASE, speed=3.0)).accel_mps2  # the premise: it matters


def test_the_partners_conflict_is_played_at_their_safety_distance():
    """With the footprints' safety distance (a margin given), the partners' own conflict is
    played at it too, not at the game's default."""
    pol = make_policy("paper", NashController(P), PolicyOptions(d_safe_margin_m=0.1))
    got = pol.decide(view(*SLOW, speed=2.0)._replace(mutual=(SLOW_MUTUAL,)))
    d_safe = round(0.1 + math.hypot(3.0, 3.0) / K, 9)
    want = _three_player(SLOW, 2.0, SLOW_MUTUAL, d_safe, margin=0.1)
    assert got.accel_mps2 == want
    assert want != _three_player(SLOW, 2.0, SLOW_MUTUAL, None, margin=0.1)  # it matters


def test_a_policy_given_another_policys_options_says_which_it_takes():
    @dataclass(frozen=True)
    class OtherOptions(PolicyOptions):
        extra: float = 1.0

    with pytest.raises(TypeError, match=r"^policy 'safe' takes SafeOptions, not OtherOptions$"):
        make_policy("safe", NashController(P), OtherOptions())


def test_the_safe_policys_filter_plays_the_vehicles_role_and_the_policys_safety_options():
    safety = SafetyOptions(clearance_m=0.7, headway_s=0.4, start_delay_s=0.6)
    ctrl = StackelbergController(P, is_leader=False)
    pol = make_policy("safe", ctrl, SafeOptions(safety=safety))
    (f,) = [r for r in pol.rules if isinstance(r, SafetyFilter)]
    assert (f.role, f.options, f.policy_name) == ("follower", safety, "safe")


@pytest.mark.parametrize("kw, separates", [
    (dict(ego_signal="r"), True), (dict(ego_signal="u"), True),
    (dict(ego_signal="r", ego_inside=True), False),       # already in: the light is behind it
    (dict(other_signal="r"), True), (dict(other_signal="r", other_inside=True), False),
    (dict(ego_signal="G", other_signal="g"), False),
])
def test_a_red_light_separates_a_pair_while_the_one_facing_it_has_not_entered(kw, separates):
    assert signal_separates(enc("o", 5.0, 5.0, **kw)) is separates
