"""The one control policy, without SUMO: views in, decisions out."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import (ConstantSpeed, ControllerConfig, EgoView, Encounter,
                               MutualEncounter, NashController, Partner, Policy, PolicyOptions,
                               StackelbergController, UnknownPolicyError, build_controller,
                               cleared, make_policy)
from gt_plugin.game import (TANH_SATURATION, GameParams, PairConflict, VehicleState, free_action,
                            nash_action, solve_nash_n, solve_stackelberg, solve_stackelberg_n,
                            stackelberg_action)

P = GameParams()
K = 10.0  # world metres per controller metre, as on the shipped network


def enc(oid: str, d_me: float, d_other: float, v_other: float = 0.0,
        angle: float = math.pi / 2, known: bool = True) -> Encounter:
    return Encounter(oid, d_me, d_other, v_other, angle, 4.0, 2.0, known)


def view(*encounters: Encounter, speed: float = 0.0, acc: float = math.inf,
         dec: float = math.inf) -> EgoView:
    return EgoView("me", speed, 4.0, 2.0, K, acc, dec, tuple(encounters))


def test_one_partner_is_the_paper_pair_game_in_controller_units():
    pol = make_policy("paper", NashController(P))
    d = pol.decide(view(enc("o", 10.0, 12.0, 3.0), speed=2.0))
    angle = round(math.pi / 2, 6)  # the policy's cache key: a microradian
    expected = nash_action(VehicleState(1.0, 0.2), VehicleState(1.2, 0.3),
                           P.with_overrides(crossing_angle_rad=angle))
    assert d.accel_mps2 == expected * K and d.partners == ("o",) and not d.held
    assert d.nearest_m == 10.0


def test_cleared_conflicts_are_not_played():
    # the ego's centre 3.1 m past the point: more than half its length plus half the other's width
    v = view(enc("o", -3.1, 10.0))
    assert cleared(v, v.encounters[0])
    d = make_policy("paper", NashController(P)).decide(v)
    assert d.partners == () and math.isnan(d.nearest_m)
    assert d.accel_mps2 == free_action(VehicleState(0.0, 0.0), P) * K
    # the other past by more than half its length plus half the ego's width: cleared too
    assert cleared(v, enc("o", 5.0, -3.01))
    assert not cleared(v, enc("o", -2.9, -2.9))


def test_several_partners_play_one_game_ordered_by_vehicle_id():
    ctrl = StackelbergController(P, is_leader=False)
    encounters = (enc("b", 10.0, 14.0, 2.0), enc("a", 8.0, 9.0, 4.0))
    mutual = (MutualEncounter("a", "b", 6.0, 7.0, math.pi / 3),)
    d = make_policy("paper", ctrl).decide(view(*encounters, speed=3.0)._replace(mutual=mutual))
    right = round(math.pi / 2, 6)
    # players: the ego, then its partners by id (a, b); the partners' own conflict included
    game = [PairConflict(0, 1, 0.8, 0.9, right), PairConflict(0, 2, 1.0, 1.4, right),
            PairConflict(1, 2, 0.6, 0.7, round(math.pi / 3, 6))]
    expected = solve_stackelberg_n([0.3, 0.4, 0.2], game, P, False)
    assert d.accel_mps2 == expected.ego_accel_mps2 * K
    assert d.partners == ("b", "a") and d.nearest_m == 8.0


def test_vehicles_out_of_reach_are_not_partners_and_change_nothing():
    pol = make_policy("paper", NashController(P))
    near = enc("near", 10.0, 11.0, 2.0)
    reach_far = P.reach_m(0.0)  # a car at rest 30 m (3 QCar-m) out cannot come near in 1.5 s
    far_d = (reach_far + P.d_safe_m + TANH_SATURATION / P.beta + 0.01) * K
    far = enc("far", 5.0, far_d, 0.0)
    alone = pol.decide(view(near, speed=1.0))
    with_far = pol.decide(view(near, far, speed=1.0))
    assert with_far.partners == ("near",) and with_far.accel_mps2 == alone.accel_mps2
    just_in = enc("far", 5.0, far_d - 0.2 * K, 0.0)
    assert pol.decide(view(near, just_in, speed=1.0)).partners == ("near", "far")


def test_signals_settle_conflicts_the_lights_keep_apart():
    pol = make_policy("paper", NashController(P))
    free = pol.decide(view())
    red_other = enc("o", 10.0, 9.0)._replace(other_signal="r")
    assert pol.decide(view(red_other)).partners == ()
    assert pol.decide(view(red_other._replace(other_inside=True))).partners == ("o",)
    red_me = enc("o", 10.0, 9.0)._replace(ego_signal="r", other_signal="G")
    assert pol.decide(view(red_me)).accel_mps2 == free.accel_mps2  # SUMO stops it at its light
    permissive = enc("o", 10.0, 9.0)._replace(ego_signal="g", other_signal="G")
    assert pol.decide(view(permissive)).partners == ("o",)  # a permissive green still plays


def test_safety_distance_from_both_footprints():
    pol = make_policy("paper", NashController(P), PolicyOptions(d_safe_margin_m=0.1))
    d = pol.decide(view(enc("o", 10.0, 12.0, 3.0), speed=2.0))
    touch = math.hypot((4.0 + 2.0) / 2, (4.0 + 2.0) / 2) / K  # both 4 m x 2 m: 0.424 QCar-m
    p = P.with_overrides(crossing_angle_rad=round(math.pi / 2, 6), d_safe_m=round(0.1 + touch, 9))
    assert d.accel_mps2 == nash_action(VehicleState(1.0, 0.2), VehicleState(1.2, 0.3), p) * K


def test_desired_speed_from_the_world():
    pol = make_policy("paper", NashController(P))
    d = pol.decide(view(speed=2.0)._replace(v_desired_mps=6.0))
    assert d.accel_mps2 == free_action(VehicleState(0.0, 0.2),
                                       P.with_overrides(v_desired_mps=0.6)) * K


def test_auto_roles_are_complementary():
    ctrl = build_controller("stackelberg", ControllerConfig(P, "auto"))
    for ego_major, other_major in ((True, False), (False, True), (True, True), (False, False)):
        # both 6 m (0.6 QCar-m) out at 2 m/s: a leader goes on, a follower brakes
        a = view(enc("b", 6.0, 6.0, 2.0)._replace(ego_major=ego_major, other_major=other_major),
                 speed=2.0)._replace(vehicle_id="a")
        b = view(enc("a", 6.0, 6.0, 2.0)._replace(ego_major=other_major, other_major=ego_major),
                 speed=2.0)._replace(vehicle_id="b")
        a_leads = ego_major if ego_major != other_major else True  # else the lower id: a
        at = P.with_overrides(crossing_angle_rad=round(math.pi / 2, 6))
        me = VehicleState(0.6, 0.2)
        for v, leads in ((a, a_leads), (b, not a_leads)):  # complementary roles
            got = make_policy("paper", ctrl).decide(v).accel_mps2
            assert got == stackelberg_action(me, me, at, leads) * K
        assert stackelberg_action(me, me, at, True) != stackelberg_action(me, me, at, False)


def test_unknown_state_holds_at_most_zero():
    pol = make_policy("paper", NashController(P))
    alone = pol.decide(view(enc("o", 10.0, math.nan, math.nan, known=False)))
    assert alone.held and alone.accel_mps2 == 0.0 and alone.partners == ()
    free = free_action(VehicleState(0.0, 0.0), P)
    assert free > 0  # the hold matters: alone, the car would speed up from rest
    both = pol.decide(view(enc("o", 10.0, math.nan, math.nan, known=False),
                           enc("other", 14.0, 12.0, 0.0)))
    assert both.held and both.accel_mps2 <= 0.0 and both.partners == ("other",)


def test_command_is_clipped_to_the_vehicle_limits():
    pol = make_policy("paper", NashController(P))
    free = pol.decide(view())
    assert free.accel_mps2 == free_action(VehicleState(0.0, 0.0), P) * K > 2.0
    assert pol.decide(view(acc=2.0)).accel_mps2 == 2.0
    with pytest.raises(ValueError, match="needs a game controller"):
        make_policy("paper", ConstantSpeed())
    hard = make_policy("paper", NashController(P.with_overrides(v_desired_mps=0.05))).decide(
        view(speed=8.0, dec=3.0))
    assert hard.accel_mps2 == -3.0


def test_states_are_rounded_to_a_nanometre_so_exact_ties_survive_lane_arithmetic():
    # a state of the symmetric case 1A (both 0.5275 m out at 0.175 m/s, t = 3 s), with a residue
    # of SUMO's lane arithmetic (~1e-14 m) on one car's distance
    d, v, residue = 0.5275000000000011, 0.175, 1e-14
    at = P.with_overrides(crossing_angle_rad=round(math.pi / 2, 6))
    me, other = VehicleState(d, v), VehicleState(d + residue, v)
    assert nash_action(other, me, at) != nash_action(me, other, at)  # unrounded, the tie breaks
    pol = make_policy("paper", NashController(P))
    a = pol.decide(view(enc("b", d * K, (d + residue) * K, v * K), speed=v * K))
    b = pol.decide(view(enc("a", (d + residue) * K, d * K, v * K), speed=v * K))
    assert a.accel_mps2 == b.accel_mps2 < 0  # both yield: the paper's symmetric deadlock


def test_controllers_take_every_partner_at_once():
    ctrl = NashController(P)
    me = VehicleState(1.0, 0.2)
    one = Partner(1.0, VehicleState(1.1, 0.3), math.pi / 2)
    two = Partner(0.7, VehicleState(0.6, 0.4), math.pi / 3, "two")
    assert ctrl.decide(me, (one,)) == nash_action(me, one.state, P)
    both = solve_nash_n([0.2, 0.3, 0.4], [PairConflict(0, 1, 1.0, 1.1, math.pi / 2),
                                          PairConflict(0, 2, 0.7, 0.6, math.pi / 3)], P)
    assert ctrl.decide(me, (one, two), ego_id="me") == both.ego_accel_mps2
    assert ctrl.decide(me, ()) == free_action(me, P)


def test_policies_by_name():
    pol = make_policy("paper", NashController(P))
    assert pol.name == "paper" and isinstance(pol, Policy)
    assert make_policy("safe", NashController(P)).name == "safe"
    with pytest.raises(UnknownPolicyError, match="'bold' is not one of paper, safe"):
        make_policy("bold", NashController(P))


def test_the_worked_example_of_a_new_rule_in_the_architecture_page_works():
    """docs/architecture.md: a new rule is one class and one line; run its code as printed."""
    from pathlib import Path

    from gt_plugin.control import paper_rules

    doc = (Path(__file__).resolve().parents[3] / "docs" / "architecture.md").read_text()
    code = doc.split("### A worked example: a new rule", 1)[1].split("```python", 1)[1]
    space: dict = {}
    exec(code.split("```", 1)[0], space)  # noqa: S102 - our own document's example
    rule = space["GentleNearJunctions"]()
    gentle = Policy("gentle", tuple(paper_rules(NashController(P), PolicyOptions()) + [rule]))
    paper = make_policy("paper", NashController(P))
    near, far = view()._replace(junction_ahead_m=15.0), view()._replace(junction_ahead_m=50.0)
    assert paper.decide(near).accel_mps2 > 2.0  # from rest the free game speeds up harder
    assert gentle.decide(near).accel_mps2 == 2.0 and gentle.decide(near).note == rule.name
    assert gentle.decide(far) == paper.decide(far)


@pytest.mark.parametrize("ctrl, vb, va, mb", [
    (NashController(P), 2.0, 3.0, 3.0),
    (StackelbergController(P, is_leader=False), 2.0, 2.0, 5.0),
    (StackelbergController(P, is_leader=True), 2.0, 3.0, 5.0)])
def test_the_partners_own_conflict_is_played_and_changes_the_answer(ctrl, vb, va, mb):
    """Two partners that meet each other 3 m and ``mb`` m before their own point: the policy
    plays that conflict (in controller units, at the pair's angle, as given either way round),
    and here it changes what the ego does."""
    encounters = (enc("b", 10.0, 6.0, vb), enc("a", 8.0, 6.0, va))
    base = view(*encounters, speed=3.0)
    mutual = MutualEncounter("a", "b", 3.0, mb, math.pi / 3)
    d = make_policy("paper", ctrl).decide(base._replace(mutual=(mutual,)))
    right, third = round(math.pi / 2, 6), round(math.pi / 3, 6)
    game = [PairConflict(0, 1, 0.8, 0.6, right), PairConflict(0, 2, 1.0, 0.6, right),
            PairConflict(1, 2, 0.3, mb / K, third)]
    speeds = [0.3, va / K, vb / K]
    if isinstance(ctrl, NashController):
        expected = solve_nash_n(speeds, game, P)
    else:
        expected = solve_stackelberg_n(speeds, game, P, ctrl.is_leader)
    assert d.accel_mps2 == expected.ego_accel_mps2 * K
    flipped = MutualEncounter("b", "a", mb, 3.0, math.pi / 3)
    assert make_policy("paper", ctrl).decide(base._replace(mutual=(flipped,))).accel_mps2 == \
        d.accel_mps2
    alone = make_policy("paper", ctrl).decide(base)
    assert alone.accel_mps2 != d.accel_mps2  # the premise: the partners' conflict matters here
    # a conflict with a vehicle that is no partner is not played
    stranger = MutualEncounter("a", "zz", 3.0, mb, math.pi / 3)
    assert make_policy("paper", ctrl).decide(base._replace(mutual=(stranger,))).accel_mps2 == \
        alone.accel_mps2


def test_the_footprint_safety_distance_is_played_where_it_changes_the_answer():
    """3 m from the point each (0.3 QCar-m, inside the footprint distance of 0.52 but beyond
    the game's 0.4): with the footprints' distance the game is another one."""
    e = enc("o", 3.0, 3.0, 1.0)
    margin = make_policy("paper", NashController(P), PolicyOptions(d_safe_margin_m=0.1))
    d = margin.decide(view(e, speed=1.0))
    touch = math.hypot(3.0, 3.0) / K
    p = P.with_overrides(crossing_angle_rad=round(math.pi / 2, 6), d_safe_m=round(0.1 + touch, 9))
    assert d.accel_mps2 == nash_action(VehicleState(0.3, 0.1), VehicleState(0.3, 0.1), p) * K
    assert d.accel_mps2 != make_policy("paper", NashController(P)).decide(
        view(e, speed=1.0)).accel_mps2
    # a partner beyond the game's reach at the default distance is within it at the larger one
    far = P.collision_range_m() + P.reach_m(0.0)
    just = enc("o", (far + 0.05) * K, 3.0, 0.0)
    assert make_policy("paper", NashController(P)).decide(view(just)).partners == ()
    assert margin.decide(view(just)).partners == ("o",)
