"""The one control policy, without SUMO: views in, decisions out."""

from __future__ import annotations

import math

import pytest

from gt_plugin.control import (ConstantSpeed, EgoView, Encounter, NashController, PaperPolicy,
                               Partner, StackelbergController, UnknownPolicyError, make_policy)
from gt_plugin.control.policy import cleared
from gt_plugin.game import GameParams, VehicleState, free_action, nash_action, stackelberg_action

P = GameParams()
K = 10.0  # world metres per controller metre, as on the shipped network


def enc(oid: str, d_me: float, d_other: float, v_other: float = 0.0,
        angle: float = math.pi / 2, known: bool = True) -> Encounter:
    return Encounter(oid, d_me, d_other, v_other, angle, 4.0, 2.0, known)


def view(*encounters: Encounter, speed: float = 0.0, acc: float = math.inf,
         dec: float = math.inf) -> EgoView:
    return EgoView("me", speed, 4.0, 2.0, K, acc, dec, tuple(encounters))


def test_one_partner_is_the_paper_pair_game_in_controller_units():
    d = PaperPolicy(NashController(P)).decide(view(enc("o", 10.0, 12.0, 3.0), speed=2.0))
    angle = round(math.pi / 2, 6)  # the policy's cache key: a microradian
    expected = nash_action(VehicleState(1.0, 0.2), VehicleState(1.2, 0.3),
                           P.with_overrides(crossing_angle_rad=angle))
    assert d.accel_mps2 == expected * K and d.partners == ("o",) and not d.held
    assert d.nearest_m == 10.0


def test_cleared_conflicts_are_not_played():
    # the ego's centre 3.1 m past the point: more than half its length plus half the other's width
    v = view(enc("o", -3.1, 10.0))
    assert cleared(v, v.encounters[0])
    d = PaperPolicy(NashController(P)).decide(v)
    assert d.partners == () and math.isnan(d.nearest_m)
    assert d.accel_mps2 == free_action(VehicleState(0.0, 0.0), P) * K
    # the other past by more than half its length plus half the ego's width: cleared too
    assert cleared(v, enc("o", 5.0, -3.01))
    assert not cleared(v, enc("o", -2.9, -2.9))


def test_several_partners_give_the_most_cautious_pairwise_action():
    ctrl = StackelbergController(P, is_leader=False)
    encounters = (enc("a", 10.0, 14.0, 2.0), enc("b", 8.0, 9.0, 4.0), enc("c", 12.0, 30.0, 1.0))
    d = PaperPolicy(ctrl).decide(view(*encounters, speed=3.0))
    p = ctrl.params_at(round(math.pi / 2, 6))
    pairwise = [stackelberg_action(VehicleState(e.ego_distance_m / K, 0.3),
                                   VehicleState(e.other_distance_m / K, e.other_speed_mps / K),
                                   p, False) for e in encounters]
    assert d.accel_mps2 == min(pairwise) * K
    assert d.partners == ("a", "b", "c") and d.nearest_m == 8.0


def test_unknown_state_holds_at_most_zero():
    pol = PaperPolicy(NashController(P))
    alone = pol.decide(view(enc("o", 10.0, math.nan, math.nan, known=False)))
    assert alone.held and alone.accel_mps2 == 0.0 and alone.partners == ()
    free = free_action(VehicleState(0.0, 0.0), P)
    assert free > 0  # the hold matters: alone, the car would speed up from rest
    both = pol.decide(view(enc("o", 10.0, math.nan, math.nan, known=False),
                           enc("far", 30.0, 60.0, 0.0)))
    assert both.held and both.accel_mps2 <= 0.0 and both.partners == ("far",)


def test_command_is_clipped_to_the_vehicle_limits():
    pol = PaperPolicy(NashController(P))
    free = pol.decide(view())
    assert free.accel_mps2 == free_action(VehicleState(0.0, 0.0), P) * K > 2.0
    assert pol.decide(view(acc=2.0)).accel_mps2 == 2.0
    brake = PaperPolicy(ConstantSpeed()).decide(view(speed=1.0))
    assert brake.accel_mps2 == 0.0
    hard = PaperPolicy(NashController(P.with_overrides(v_desired_mps=0.05))).decide(
        view(speed=8.0, dec=3.0))
    assert hard.accel_mps2 == -3.0


def test_states_are_rounded_to_a_nanometre_so_exact_ties_survive_lane_arithmetic():
    # a state of the symmetric case 1A (both 0.5275 m out at 0.175 m/s, t = 3 s), with a residue
    # of SUMO's lane arithmetic (~1e-14 m) on one car's distance
    d, v, residue = 0.5275000000000011, 0.175, 1e-14
    at = P.with_overrides(crossing_angle_rad=round(math.pi / 2, 6))
    me, other = VehicleState(d, v), VehicleState(d + residue, v)
    assert nash_action(other, me, at) != nash_action(me, other, at)  # unrounded, the tie breaks
    a = PaperPolicy(NashController(P)).decide(view(enc("b", d * K, (d + residue) * K, v * K),
                                                   speed=v * K))
    b = PaperPolicy(NashController(P)).decide(view(enc("a", (d + residue) * K, d * K, v * K),
                                                   speed=v * K))
    assert a.accel_mps2 == b.accel_mps2 < 0  # both yield: the paper's symmetric deadlock


def test_controllers_take_every_partner_at_once():
    ctrl = NashController(P)
    me = VehicleState(1.0, 0.2)
    one = Partner(1.0, VehicleState(1.1, 0.3), math.pi / 2)
    two = Partner(0.7, VehicleState(0.6, 0.4), math.pi / 3)
    assert ctrl.decide(me, (one,)) == nash_action(me, one.state, P)
    assert ctrl.decide(me, (one, two)) == min(
        ctrl.decide(me, (one,)),
        nash_action(VehicleState(0.7, 0.2), two.state, P.with_overrides(crossing_angle_rad=math.pi / 3)))
    assert ctrl.decide(me, ()) == free_action(me, P)


def test_policies_by_name():
    pol = make_policy("paper", NashController(P))
    assert pol.name == "paper" and isinstance(pol, PaperPolicy)
    with pytest.raises(UnknownPolicyError, match="'bold' is not one of paper"):
        make_policy("bold", NashController(P))
