"""The safety filter's terms one by one (``gt_plugin.control.safety``), each against its
docstring worked out independently: the footprint's reach at any angle by projecting its corners,
the bands that measured lanes give, when a zone is cleared or left, the start delay of a vehicle
at rest, the step's speed bounds and brake delay in the safe-command rule, and the choice made
when no command is safe (world units: 4 m x 2 m cars)."""

from __future__ import annotations

import math
import random

import pytest

from gt_plugin.control import EgoView, Encounter, Uncertainty
from gt_plugin.control.kinematics import stopping_distance_m, time_to_cover_s
from gt_plugin.control.safety import (SafetyOptions, _comes_second, _safe, filter_command,
                                      footprint_half_m, standing_in_the_way, zone_clear_times,
                                      zone_cleared)
from tests.unit.control.test_filter_core import _margin, assert_the_rule

L, W = 4.0, 2.0
OPT = SafetyOptions()
DT = 0.1
ACTS = [-8.0, -4.0, 0.0, 4.0, 8.0]


def _view(speed: float, *enc: Encounter, lag: float = 0.0,
          unc: Uncertainty = Uncertainty()) -> EgoView:
    return EgoView("a", speed, L, W, 10.0, 10.0, 8.0, tuple(enc), time_s=0.0, uncertainty=unc,
                   brake_delay_s=lag)


def _crossing(d_me: float, d_other: float, v_other: float, angle: float = math.pi / 2,
              **kw) -> Encounter:
    return Encounter("b", d_me, d_other, v_other, angle, L, W, **kw)


# --- the footprint's reach -----------------------------------------------------------------------

def _overlaps_band(s: float, length: float, width: float, other_width: float,
                   angle: float) -> bool:
    """Whether a length x width rectangle centred ``s`` along its path (the x axis) overlaps the
    band of ``other_width`` around a line through the origin at ``angle``: its corners projected
    on the band's normal."""
    nx, ny = -math.sin(angle), math.cos(angle)
    offsets = [(s + dx * length / 2) * nx + dy * width / 2 * ny
               for dx in (-1, 1) for dy in (-1, 1)]
    return min(offsets) <= other_width / 2 and max(offsets) >= -other_width / 2


@pytest.mark.parametrize("seed", range(5))
def test_the_footprints_reach_is_where_its_corners_leave_the_others_band(seed):
    rng = random.Random(seed)
    for _ in range(40):
        length, width, other_w = rng.uniform(1, 6), rng.uniform(0.5, 3), rng.uniform(0.5, 3)
        angle = rng.uniform(0.2, math.pi - 0.2)
        reach = footprint_half_m(length, width, other_w, angle)
        assert _overlaps_band(reach * (1 - 1e-9), length, width, other_w, angle)
        assert not _overlaps_band(reach * (1 + 1e-9), length, width, other_w, angle)


# --- cleared zones -------------------------------------------------------------------------------

def test_a_zone_is_cleared_once_either_footprint_has_left_the_others_band():
    reach = footprint_half_m(L, W, W, math.pi / 2)  # 3 m
    approaching = 5.0
    assert not zone_cleared(_view(5.0), _crossing(-reach + 0.01, approaching, 5.0))
    assert zone_cleared(_view(5.0), _crossing(-reach - 0.01, approaching, 5.0))  # the ego left
    assert zone_cleared(_view(5.0), _crossing(approaching, -reach - 0.01, 5.0))  # the other left
    assert not zone_cleared(_view(5.0), _crossing(approaching, -reach + 0.01, 5.0))


def test_measured_bands_longer_than_the_straight_figure_hold_the_zone_longer():
    """A band measured on the lanes (where the other's path stays close after the point) holds
    each footprint in its zone until its rear has left the band: band's end plus half its
    length."""
    band = (1.0, 6.0)  # the ego's path stays within the other's band to 6 m past the point
    out = band[1] + L / 2  # 8 m, beyond the straight figure's 3 m
    assert not zone_cleared(_view(5.0), _crossing(-out + 0.01, 5.0, 5.0, ego_band_m=band))
    assert zone_cleared(_view(5.0), _crossing(-out - 0.01, 5.0, 5.0, ego_band_m=band))
    assert not zone_cleared(_view(5.0), _crossing(5.0, -out + 0.01, 5.0, other_band_m=band))
    assert zone_cleared(_view(5.0), _crossing(5.0, -out - 0.01, 5.0, other_band_m=band))


def test_once_the_ego_has_left_the_others_band_the_others_arrival_changes_nothing():
    """Just past its footprint's reach (its zone's clearance still ahead of it), with the other
    arriving at its zone now: nothing is left to keep clear of."""
    reach = footprint_half_m(L, W, W, math.pi / 2)
    left = _crossing(-reach - 0.1, 3.5, 10.0)
    assert filter_command(_view(8.0, left), 8.0, ACTS, DT, [left], 10.0, 8.0, OPT) == (8.0, False)
    # the premise: a hair before, the same arrival makes the filter act
    inside = _crossing(-reach + 0.1, 3.5, 10.0)
    assert filter_command(_view(8.0, inside), 8.0, ACTS, DT, [inside], 10.0, 8.0, OPT)[1]


def test_a_zone_counts_until_the_other_has_left_it_whole():
    """The other 0.5 m before its zone's exit (clearance included): the ego, 1 m before its own
    entry at 8 m/s, cannot be sure of it and is filtered; once the other has left, it is not."""
    reach = footprint_half_m(L, W, W, math.pi / 2)
    d_other = -(reach + OPT.clearance_m) + 0.5
    e = _crossing(reach + OPT.clearance_m + 1.0, d_other, 0.5)
    assert zone_clear_times(_view(8.0, e), e, 10.0, OPT, Uncertainty())[3] == \
        pytest.approx(0.5)
    assert filter_command(_view(8.0, e), 8.0, ACTS, DT, [e], 10.0, 8.0, OPT)[1]
    gone = e._replace(other_distance_m=d_other - 0.6)
    assert filter_command(_view(8.0, gone), 8.0, ACTS, DT, [gone], 10.0, 8.0, OPT) == \
        (8.0, False)


# --- the other's earliest entry -----------------------------------------------------------------

@pytest.mark.parametrize("v_other, unc_speed, delayed", [
    (0.0, 0.0, True),     # at rest, known to be: the start delay
    (0.5, 0.0, False),    # moving, however slowly: no delay
    (1.0, 0.0, False),
    (0.0, 0.3, False),    # reported at rest, but it may be moving: no delay
])
def test_only_a_vehicle_known_to_be_at_rest_gets_the_start_delay(v_other, unc_speed, delayed):
    unc = Uncertainty(other_speed_mps=unc_speed)
    e = _crossing(20.0, 15.0, v_other)
    _, _, t_in, _ = zone_clear_times(_view(5.0, e), e, 3.0, OPT, unc)
    reach = footprint_half_m(L, W, W, math.pi / 2)
    run = time_to_cover_s(15.0 - reach - OPT.clearance_m, v_other + unc_speed, 3.0)
    assert t_in == pytest.approx(run + (OPT.start_delay_s if delayed else 0.0), rel=1e-12)


# --- the safe-command rule: the step's speed bounds and the brake delay -------------------------

CASES = [  # speed, command, zone (entry, exit, other's entry time, its exit), brake, lag, bound
    (8.0, 0.0, (5.0, 12.0, 9.0, 5.0), 8.0, 0.3, 0.0),    # (a) only with the brake delay unheld
    (6.0, 0.0, (2.9, 12.0, 9.0, 5.0), 8.0, 0.0, 0.5),    # (a) fails from the fastest speed
    (0.5, 0.0, (0.1, 3.0, 9.0, 5.0), 8.0, 0.0, 0.0),     # slow: a short stop, (a) holds
    (2.0, 2.0, (-1.0, 0.8, 0.9, 5.0), 8.0, 0.0, 0.0),    # under a metre to its exit: covered
    (0.0, -8.0, (-1.0, 0.0, 5.0, 5.0), 8.0, 0.0, 0.0),   # standing at its exit: never leaves
]


@pytest.mark.parametrize("v, u, zone, b, lag, s", CASES)
def test_the_rule_at_the_bounds_of_its_terms(v, u, zone, b, lag, s):
    """The rule of ``test_filter_core``, at states where the fastest speed, the brake delay,
    the floor of the speed at 0 and the last stretch before the exit each decide."""
    assert_the_rule(v, u, zone, b, lag, s)


def test_the_cases_above_decide_by_their_term():
    """The premise of each case: with the term changed, the rule's answer changes."""
    v, u, zone, b, lag, s = CASES[0]
    assert _margin(v, u, zone, b, lag, s) is not None  # the delay makes (a) fail...
    assert _margin(v, u, zone, b, 0.0, s) is None  # ... which holds without it
    v, u, zone, b, lag, s = CASES[1]
    assert _margin(v, u, zone, b, lag, s) is not None and _margin(v, u, zone, b, lag, -s) is None
    v, u, zone, b, lag, s = CASES[2]
    assert _margin(v, u, zone, b, lag, s) is None and \
        zone[0] < stopping_distance_m(1.0, b, DT + lag)


# --- nothing safe: brake, or leave soonest ------------------------------------------------------

def _reasons_to_brake(view: EgoView, encounters: list[Encounter], b: float,
                      static: frozenset[str]) -> dict[str, bool]:
    """The module docstring's reasons to brake fully when no command is safe: braking still
    stops the ego's footprint short of the other's path (from its fastest speed, its brake delay
    counted), a vehicle standing (in ``static`` or below 0.1 m/s at its fastest) is in its way,
    it stands across nobody's path, or across none of the moving ones' (some moving), or it
    comes second."""
    unc = view.uncertainty
    zone_of = {e.other_id: zone_clear_times(view, e, 10.0, OPT, unc, e.other_id in static)
               for e in encounters if e.known and not zone_cleared(view, e)}
    zone_of = {k: z for k, z in zone_of.items() if z[3] > 0}
    zones = list(zone_of.values())
    v = max(view.speed_mps + unc.own_speed_mps, 0.0)
    stop = v * view.brake_delay_s + v * v / (2 * b)
    # where it could stand again once out of every zone it is inside, going at the bound (10)
    out = max([z[1] for z in zones if z[0] <= 0], default=None)
    if out is not None:
        v_out = math.sqrt(v * v + 2 * 10.0 * max(out, 0.0))
        again = max(out, 0.0) + v_out * view.brake_delay_s + v_out * v_out / (2 * b)
    standing = [e for e in encounters if e.known and (
        e.other_id in static or e.other_speed_mps + unc.other_speed_mps < 0.1)]
    moving = [e for e in encounters if e.known and e not in standing]
    return {"short": all(to_entry + OPT.clearance_m + unc.own_position_m > stop
                         for to_entry, *_ in zones),
            "blocked": any(standing_in_the_way(view, e) and not (
                out is not None and e.other_id in zone_of and zone_of[e.other_id][0] >= again)
                for e in standing),
            "clear": all(e.ego_across_path is False for e in encounters if e.known),
            "clear of the moving": bool(moving) and all(e.ego_across_path is False
                                                        for e in moving),
            "second": _comes_second(v, zones, stop)}


def _random_unsafe(rng: random.Random) -> tuple[EgoView, list[Encounter], frozenset[str]]:
    unc = Uncertainty(own_position_m=rng.choice([0.0, 0.3]),
                      own_speed_mps=rng.choice([0.0, 0.4, 1.5]),
                      other_position_m=rng.choice([0.0, 0.2]),
                      other_speed_mps=rng.choice([0.0, 0.05, 0.4]))
    encounters = [Encounter(f"o{k}", rng.uniform(-4.0, 10.0), rng.uniform(-2.0, 8.0),
                            rng.choice([0.0, 0.04, 0.1, rng.uniform(0.0, 12.0)]),
                            rng.uniform(0.5, math.pi - 0.5), L, W,
                            ego_across_path=rng.choice([None, None, False, True]))
                  for k in range(rng.randint(1, 2))]
    static = frozenset(e.other_id for e in encounters if rng.random() < 0.3)
    view = EgoView("a", rng.choice([0.0, 0.5, rng.uniform(0.0, 12.0)]), L, W, 10.0, 10.0, 8.0,
                   tuple(encounters), time_s=0.0, uncertainty=unc,
                   brake_delay_s=rng.choice([0.0, 0.3]))
    return view, encounters, static


def test_with_nothing_safe_it_brakes_exactly_where_the_rule_says():
    """Random states where no candidate is safe: the filter brakes fully exactly where the
    docstring's rule does, else takes another command; both outcomes, and each of the rule's
    reasons to brake, occur among the cases (else this could not tell a wrong rule)."""
    rng = random.Random(16)
    seen = {"brakes": 0, "goes on": 0, "short only": 0, "blocked only": 0, "moving only": 0}
    cases = 0
    while cases < 400:
        view, encounters, static = _random_unsafe(rng)
        zones = [zone_clear_times(view, e, 10.0, OPT, view.uncertainty, e.other_id in static)
                 for e in encounters if e.known and not zone_cleared(view, e)]
        zones = [z for z in zones if z[3] > 0]
        if not zones or any(_safe(view, c, zones, DT, 8.0, OPT, view.uncertainty)[0]
                            for c in ACTS):
            continue
        cases += 1
        got, changed = filter_command(view, 8.0, ACTS, DT, encounters, 10.0, 8.0, OPT, static)
        why = _reasons_to_brake(view, encounters, 8.0, static)
        brakes = any(why.values())
        assert changed and (got == -8.0) is brakes, (view, static)
        seen["brakes" if brakes else "goes on"] += 1
        seen["short only"] += [k for k, v in why.items() if v] == ["short"]
        seen["blocked only"] += [k for k, v in why.items() if v] == ["blocked"]
        seen["moving only"] += [k for k, v in why.items() if v] == ["clear of the moving"]
    assert all(n > 0 for n in seen.values()), seen


def test_a_vehicle_at_a_tenth_of_a_metre_a_second_is_not_standing():
    """"Standing" is below 0.1 m/s at its fastest. Committed, the other across its path: at
    0.09 m/s the other stands in its way and the ego brakes; at 0.1 m/s it moves, and the ego,
    with no other reason to brake, leaves soonest."""
    for v_other, brakes in ((0.09, True), (0.1, False)):
        e = _crossing(-1.0, 2.0, v_other)
        view = _view(10.0, e)
        why = _reasons_to_brake(view, [e], 8.0, frozenset())
        assert why["blocked"] is brakes and not (why["short"] or why["clear"] or why["second"])
        got, changed = filter_command(view, 8.0, ACTS, DT, [e], 10.0, 8.0, OPT)
        assert changed and (got == -8.0) is brakes


def test_a_car_at_rest_short_of_the_others_path_stays_there():
    """At rest with its footprint's front 0.05 m short of the other's band (0.45 m into its
    zone's clearance), the other arriving now: nothing is safe, and it stays where it is (its
    stopping distance is 0), rather than drive on across the other's path."""
    reach = footprint_half_m(L, W, W, math.pi / 2)
    e = _crossing(reach + OPT.clearance_m - 0.45, reach + OPT.clearance_m + 0.1, 10.0)
    view = _view(0.0, e)
    zones = [zone_clear_times(view, e, 10.0, OPT, view.uncertainty)]
    assert zones[0][0] == pytest.approx(-0.45)
    assert not any(_safe(view, c, zones, DT, 8.0, OPT, Uncertainty())[0] for c in ACTS)
    assert filter_command(view, 8.0, ACTS, DT, [e], 10.0, 8.0, OPT) == (-8.0, True)
