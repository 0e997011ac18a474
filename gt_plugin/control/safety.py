"""The ``safe`` policy's safety filter: never enter a conflict the ego cannot be sure to clear.

Pure; world units (what :class:`~gt_plugin.control.policy.EgoView` holds). For every vehicle the
ego plays with, the conflict *zone* is the stretch of the ego's path within ``clear_me`` of the
conflict point (where its footprint can overlap the band the other's sweeps, at the crossing's own
angle: half its length and half the other's width at a right angle, longer for an oblique crossing
or a merge, see :func:`footprint_half_m`; plus ``clearance_m``) and the other's stretch within
``clear_other``. A command ``u`` (held for one step) is *safe* against the
other if either

(a) **the ego can still stop before its zone** after that step, braking at its full deceleration
    ``b``: it keeps the choice of yielding; or
(b) **the ego clears its zone first**: going on at ``max(u, 0)``, no faster than the world lets
    it (``EgoView.v_max_mps``: in SUMO the lanes' limits times its speed factor, often far below
    the approach's on a turn), it leaves the zone at least ``headway_s`` before the earliest
    moment the other could enter its own, accelerating at the bound ``a_other`` from the largest
    speed and nearest position its uncertainty allows (one at rest no sooner than
    ``start_delay_s``, unless it does not guard the ego).

Against several, (b) binds beyond its own zone: going on through a zone it can no longer stop
before, the ego cannot stop in between either, so every other zone that begins before it could
stand again once past those must pass (b) too (zones on one path overlap where two streams lie
close; stopping before the second, inside the first, is no way out). A zone whose other stands
and stays asks nothing.

The filter keeps the game's command when it is safe against every other vehicle; otherwise it
takes, of the candidate commands (the game's actions, at the vehicle's limits), the safe one
closest to the game's; if none is safe, full braking while that still stops the ego's footprint
short of the other's path, or while it stands where it is across nobody's path (or across only
the paths of others that stand too, while one moves), or while a vehicle that stands is in its
way (not one whose zone begins past where the ego, leaving the zones it is inside, could stand
again: that one does not bar the way out), or while, not yet
in its zones, it is the second to arrive at each it cannot stop before, or while, moving, it can
still stop short of the lanes' own band of every zone it is inside by the straight-line figure
(and before every other zone: a shallow merge's straight-line zone begins long before the lanes
come near); else the safe command closest to the game's against every zone but those of SUMO's
drivers that can still stop comfortably before theirs (SUMO's drivers brake for a car in the
junction ahead: inside one's zone, with another's car coming sooner, leaving soonest met the
sooner; moving only: at rest it leaves soonest, as before); else the command that leaves the
zones soonest (it is committed: going through is safer than stopping across the path).
Decisions it changes carry ``note = "filter"``.

**What it guarantees, and under which assumptions.** Two vehicles that both run it never occupy
their zones at once, because (b) cannot hold for both at the same time and (a) keeps a vehicle out
of its zone: if A clears before B could enter, B's earliest entry comes before A's clearing ends,
so B's own (b) fails and B stops. The start delay is used only for a vehicle at rest, which, if it
runs the filter too, enters only under its own (b) against the moving ego (no delay assumed),
so it leaves before the ego can arrive; two vehicles both at rest cannot both pass (b) as long as
``start_delay_s - headway_s`` is below half the shortest time to cross a zone from rest (0.2 s
against about 0.6 s for a QCar zone at 1 m/s^2, 1.2 s for a car's at 2.6 m/s^2). This holds if
(1) no vehicle accelerates above ``a_other`` (the game's largest action, at the vehicle's scale),
(2) every vehicle can brake at its ``b`` (its vType's decel; the QCar's drivetrain must realise
it), (3) each one's state is known within the inflation given to the filter (position and speed
bounds, the latency predicted forward at the worst), and (4) the geometry of the one-point
crossing holds (straight paths near the point, the zone long enough for the footprints). A
vehicle that does not run the filter (SUMO's own driver, a scripted obstacle) is covered while it
keeps (1), and, if it stands, does not start sooner than ``start_delay_s``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

from gt_plugin.control.kinematics import stopping_distance_m, time_to_cover_s
from gt_plugin.control.views import BAND_M, EgoView, Encounter, Uncertainty

__all__ = ["SafetyOptions", "filter_command", "zone_clear_times", "zone_cleared", "zone_reach_m",
           "footprint_half_m", "standing_in_the_way", "in_the_others_way", "MIN_SIN"]


@dataclass(frozen=True)
class SafetyOptions:
    """The filter's settings (world units).

    Attributes
    ----------
    clearance_m
        Extra length of each zone beyond the footprints [m].
    headway_s
        Time the ego must have left its zone before the other can possibly enter its own [s].
    start_delay_s
        A vehicle reported at rest starts accelerating no sooner than this [s] (a driver's or a
        controller's reaction; the hil stage's cars decide every 10 ms but their drivetrain lags).
    """

    clearance_m: float = 0.5
    headway_s: float = 0.3
    start_delay_s: float = 0.5


COMFORT_DECEL_MPS2 = 4.5  # world units: SUMO's default vType decel, what its drivers brake with
MIN_SIN = math.sin(math.radians(3.0))  # paths meeting at under 3 degrees: treated as at 3


def footprint_half_m(length_m: float, width_m: float, other_width_m: float,
                     angle_rad: float) -> float:
    """How far along its path a vehicle's centre can be from the conflict point while its
    footprint still overlaps the band the other's footprint sweeps along its path [m].

    ``length / 2 + (other_width / 2 + width / 2 * |cos a|) / sin a``: half the sum of the
    footprints at a right angle, longer as the paths meet more obliquely (``sin a`` floored at
    ``MIN_SIN``)."""
    sin = max(abs(math.sin(angle_rad)), MIN_SIN)
    return length_m / 2 + (other_width_m / 2 + width_m / 2 * abs(math.cos(angle_rad))) / sin


def zone_reach_m(length_m: float, width_m: float, other_width_m: float, angle_rad: float,
           band: tuple[float, float] | None) -> tuple[float, float]:
    """(before, after) the conflict point: how far a centre can be while its footprint can still
    overlap the other's band: the straight-line figure, or the lanes' own where measured (the
    band, plus half its length), whichever is longer."""
    fp = footprint_half_m(length_m, width_m, other_width_m, angle_rad)
    if band is None:
        return fp, fp
    return max(fp, band[0] + length_m / 2), max(fp, band[1] + length_m / 2)


def zone_cleared(view: EgoView, e: Encounter) -> bool:
    """Whether either footprint has left the other's band (at the crossing's own angle)."""
    if e.ego_distance_m >= 0 and e.other_distance_m >= 0:
        return False  # neither is past the point, and both reaches are at least 0 (quick path)
    a = e.crossing_angle_rad
    _, me_out = zone_reach_m(view.length_m, view.width_m, e.other_width_m, a, e.ego_band_m)
    _, o_out = zone_reach_m(e.other_length_m, e.other_width_m, view.width_m, a, e.other_band_m)
    return e.ego_distance_m < -me_out or e.other_distance_m < -o_out


def standing_in_the_way(view: EgoView, e: Encounter) -> bool:
    """Whether the other, standing where it is reported (nearest within its position bound),
    may have its footprint across the band the ego's sweeps: then the ego cannot pass it (the
    band measured from the lanes where the loop gives it, so curved lanes inside a junction count
    as they are; measured from its pose against the ego's path where the stage knows poses)."""
    if e.other_across_path is not None:
        return e.other_across_path
    d_o = e.other_distance_m - view.uncertainty.other_position_m
    reach, _ = zone_reach_m(e.other_length_m, e.other_width_m, view.width_m,
                            e.crossing_angle_rad, e.other_band_m)
    return d_o <= reach


def in_the_others_way(view: EgoView, e: Encounter) -> bool:
    """The mirror of :func:`standing_in_the_way`: whether the ego, standing where it is (nearest
    within the other's view of it, the same bound), may have its footprint across the band the
    other's sweeps (straight-line geometry: the other's view of the ego's lane is not measured,
    but where the stage knows poses its pose against the other's path)."""
    if e.ego_across_path is not None:
        return e.ego_across_path
    d_me = e.ego_distance_m - view.uncertainty.other_position_m
    return d_me <= footprint_half_m(view.length_m, view.width_m, e.other_width_m,
                                    e.crossing_angle_rad)


def zone_clear_times(view: EgoView, e: Encounter, a_other: float, options: SafetyOptions,
                     unc: Uncertainty, static: bool = False,
                     prompt: bool = False) -> tuple[float, float, float, float]:
    """(ego's distance to its zone entry, to its zone exit, the other's earliest entry time, the
    other's distance to its zone exit) for one encounter, uncertainty included (world units).

    ``static``: the other stands and stays (it yields by the deadlock rule): it never enters, or
    it stands in the way already (:func:`standing_in_the_way`). ``prompt``: the other, at rest,
    may start at once (it does not guard the ego: no ``start_delay_s``)."""
    a = e.crossing_angle_rad
    grow_me = options.clearance_m + unc.own_position_m
    grow_o = options.clearance_m + unc.other_position_m
    me_in, me_out = zone_reach_m(view.length_m, view.width_m, e.other_width_m, a, e.ego_band_m)
    o_in, o_out = zone_reach_m(e.other_length_m, e.other_width_m, view.width_m, a, e.other_band_m)
    entry, leave = e.ego_distance_m - me_in - grow_me, e.ego_distance_m + me_out + grow_me
    if e.other_keeps_rules and not e.ego_inside and e.ego_entry_m is not None:
        # toward a driver of the world: wait at the stop line, not inside the junction, where
        # SUMO's drivers take it for a vehicle that goes first and wait for it in turn
        entry = min(entry, e.ego_entry_m - view.length_m / 2 - grow_me)
    if static:
        t_in = 0.0 if standing_in_the_way(view, e) else math.inf
        return entry, leave, t_in, e.other_distance_m - unc.other_position_m + o_out + grow_o
    a_o = a_other
    v_o = e.other_speed_mps + unc.other_speed_mps
    # where the other may be now: its report, moved on by the latency at its fastest
    d_o = e.other_distance_m - unc.other_position_m - (
        v_o * unc.latency_s + a_o * unc.latency_s ** 2 / 2)
    v_o = v_o + a_o * unc.latency_s
    delay = options.start_delay_s if e.other_speed_mps <= 0.0 and unc.other_speed_mps == 0.0 \
        and not prompt else 0.0
    t_in = delay + time_to_cover_s(d_o - o_in - grow_o, v_o, a_o)
    return entry, leave, t_in, d_o + o_out + grow_o


def _stop_m(view: EgoView, v: float, dt: float, b: float) -> float:
    """Distance to stand still from speed ``v`` after one more step, braking as it can."""
    return stopping_distance_m(v, b, dt + view.brake_delay_s)


def _safe(view: EgoView, u: float, zones: Sequence[tuple[float, float, float, float]],
          dt: float, b: float, options: SafetyOptions, unc: Uncertainty) -> tuple[bool, float]:
    """Whether command ``u`` is safe against every zone, and its worst margin [s] under (b).

    A zone it can no longer stop before, it must clear first (b), driving on through it; so must
    it clear any other zone that begins before it could stop again once past those (zones on one
    path overlap where two streams lie close: stopping before the second, inside the first, is
    no way out)."""
    v1 = max(view.speed_mps + unc.own_speed_mps + u * dt, 0.0)  # the fastest it may then be
    v1_low = max(view.speed_mps - unc.own_speed_mps + u * dt, 0.0)  # ... and the slowest
    cap = view.v_max_mps  # the world holds it to this however it is commanded (SUMO's limits)
    lag = view.brake_delay_s  # its drivetrain answers a throttle no sooner than a brake
    stop = _stop_m(view, v1, dt, b)
    # (a): after this step, full braking still stops it before the zone; a zone the other
    # never enters (it stands and stays) asks nothing
    late = [z for z in zones if z[0] - stop < 0 and z[2] < math.inf]
    if not late:
        return True, math.inf
    early = [z for z in zones if z[0] - stop >= 0]
    past = max(z[1] for z in late)
    while early:
        # the fastest it may be where it has left them, going on at max(u, 0), and where it
        # could stand again from there
        again = _stand_again_m(v1, max(u, 0.0), past, b, lag)
        more = [z for z in early if z[0] < again]
        if not more:
            break
        late += more
        early = [z for z in early if z[0] >= again]
        past = max(past, max(z[1] for z in more))
    worst = math.inf
    ok = True
    for _, to_exit, t_in, _ in late:
        # (b): going on at max(u, 0) from its slowest speed, no faster than the world lets it, it
        # leaves before the other comes in
        v_lo = min(v1_low, cap)
        rest = to_exit - v_lo * (dt + lag)
        t_out = dt + lag + time_to_cover_s(rest, v_lo, max(u, 0.0), cap) if rest > 0 else \
            (to_exit / v_lo if v_lo > 0 else math.inf)
        margin = t_in - t_out - options.headway_s
        worst = min(worst, margin)
        if margin < 0:
            ok = False
    return ok, worst


def filter_command(view: EgoView, accel_mps2: float, candidates: Iterable[float], dt: float,
                   encounters: Sequence[Encounter], a_max: float, b_max: float,
                   options: SafetyOptions = SafetyOptions(),
                   static: frozenset[str] = frozenset(),
                   prompt: frozenset[str] = frozenset(),
                   relying: frozenset[str] = frozenset()) -> tuple[float, bool]:
    """The command to apply instead of ``accel_mps2`` (world units), and whether it changed.

    Parameters
    ----------
    view
        What the ego knows (its ``uncertainty`` inflates the zones and predicts the others on).
    accel_mps2
        The game's command (already within the vehicle's limits).
    candidates
        The commands it may take instead (the game's actions at the vehicle's scale).
    dt
        The control step [s] (the game's dt).
    encounters
        The vehicles to keep clear of (the ego's partners).
    a_max, b_max
        The bound on every vehicle's acceleration, and the ego's full deceleration [m/s^2, > 0].
    options
        Clearance, headway, start delay.
    static
        Vehicles that stand and stay (see :func:`zone_clear_times`).
    prompt
        Vehicles that may start at once from rest (see :func:`zone_clear_times`).
    relying
        Vehicles that count on the ego to keep out of their way (they take themselves for the
        first of the pair and do not guard it): where nothing is safe, a moving ego takes the
        command nearest the game's that is safe against these before the last resort.
    """
    unc = view.uncertainty
    kept = [(zone_clear_times(view, e, a_max, options, unc, e.other_id in static,
                              e.other_id in prompt), e)
            for e in encounters if e.known and not zone_cleared(view, e)]
    kept = [(z, e) for z, e in kept if z[3] > 0]  # the other has left its zone: nothing to keep
    zones = [z for z, _ in kept]
    if not zones:
        return accel_mps2, False
    b = min(b_max, view.brake_decel_mps2)  # what its drivetrain realises of a full brake
    ok, _ = _safe(view, accel_mps2, zones, dt, b, options, unc)
    if ok:
        return accel_mps2, False
    lo, hi = -b_max, a_max
    cands = sorted({min(max(c, lo), hi) for c in candidates} | {lo},
                   key=lambda c: (abs(c - accel_mps2), c))
    best, best_margin = lo, -math.inf
    for c in cands:
        safe, margin = _safe(view, c, zones, dt, b, options, unc)
        if safe:
            return c, True
        if margin > best_margin:
            best, best_margin = c, margin
    # nothing is safe: brake, unless braking would leave its footprint across the other's path
    # (then leave soonest: going through is safer than stopping there); between two filtered
    # cars both braking is the outcome that ends slowest and soonest
    v = max(view.speed_mps + unc.own_speed_mps, 0.0)
    stop = _stop_m(view, v, 0.0, b) if v > 0 else 0.0
    # going through a car that stands in the way is no way out; but one whose zone begins past
    # where the ego, leaving the zones it is inside, could stand again is not in that way out
    # (ingolstadt21_unsig 100%, seed 5: a car stood with its rear in a standing game car's zone,
    # for a car standing 11 m ahead, and each waited for the other)
    beyond = _beyond_leaving(view, kept, b, a_max)
    blocked = any((e.other_id in static or e.other_speed_mps + unc.other_speed_mps < 0.1)
                  and standing_in_the_way(view, e) and e.other_id not in beyond
                  for e in encounters if e.known)
    # standing where, measured, it is across nobody's path: staying is no danger, driving on
    # toward the crossing is (the others see it stand and keep out of its way). Across the path
    # only of others that stand too is the same: each of those, should it start, finds the ego
    # standing in its way and waits (``blocked`` above); the one that moves is what to keep out
    # of (two cars inside each other's zones, the one across the other's path going first: the
    # other must not go too)
    moving = [e for e in encounters if e.known and e.other_id not in static
              and e.other_speed_mps + unc.other_speed_mps >= 0.1]
    clear_of_all = (all(e.ego_across_path is False for e in encounters if e.known)
                    or bool(moving) and all(e.ego_across_path is False for e in moving))
    if blocked or clear_of_all or all(to_entry + options.clearance_m + unc.own_position_m - stop
                                      > 0 for to_entry, _, _, _ in zones):
        return lo, True
    if _comes_second(v, zones, stop):
        return lo, True
    # moving, where the lanes' own band is measured: the straight-line figure may start a
    # shallow crossing's zone long before the two ways come near (an 8-degree merge's 15.7 m
    # against its band's 7.5, arterial4x4_unsig); inside such zones already, braking that stops
    # it before their bands (and before every other zone) keeps it out of the others' way, where
    # leaving soonest would drive it into the merge. A zone not yet entered keeps the pair rule
    # above (of two cars that cannot stop before it, the second brakes)
    if v >= 0.1 and all(_band_entry_m(view, e, options, unc) - stop > 0 if z[0] <= 0 else
                        z[0] + options.clearance_m + unc.own_position_m - stop > 0
                        for z, e in kept):
        return lo, True
    # moving, safe against the others but drivers of SUMO's that come late: such a driver can stop
    # comfortably before its zone, and SUMO's drivers brake for a car in the junction ahead of
    # them (the ego inside one's zone, another's coming sooner: leaving soonest met the sooner)
    if v >= 0.1:
        soonest = [z for z, e in kept if not _can_wait_for_me(view, e, dt, options, unc)]
        if 0 < len(soonest) < len(zones):
            for c in cands:
                if _safe(view, c, soonest, dt, b, options, unc)[0]:
                    return c, True
    # nothing is safe against all: moving, keep the promise to those that count on it (they do
    # not guard it and come on), and leave the others, which guard it, to keep out of its way
    # (cologne3_unsig: a car braking for the one first over it found a third car's zone around
    # it, left soonest and met the first); at rest, as above, the old last resort
    if relying and v >= 0.1:
        theirs = [z for z, e in kept if e.other_id in relying]
        if theirs and len(theirs) < len(zones):
            for c in cands:
                if _safe(view, c, theirs, dt, b, options, unc)[0]:
                    return c, True
    return best, True


def _beyond_leaving(view: EgoView, kept: Sequence[tuple[tuple[float, float, float, float],
                                                         Encounter]],
                    b: float, a_max: float) -> frozenset[str]:
    """The vehicles whose zones begin past where the ego, leaving every zone it is inside
    (accelerating at ``a_max`` from its fastest speed), could stand again (braking at ``b``):
    none while it is inside no zone."""
    inside = [z[1] for z, _ in kept if z[0] <= 0]
    if not inside:
        return frozenset()
    v = max(view.speed_mps + view.uncertainty.own_speed_mps, 0.0)
    again_m = _stand_again_m(v, a_max, max(max(inside), 0.0), b, view.brake_delay_s)
    return frozenset(e.other_id for z, e in kept if z[0] >= again_m)


def _stand_again_m(v_mps: float, accel_mps2: float, past_m: float, b: float,
                   lag_s: float) -> float:
    """Where the ego could stand again [m from now] once ``past_m`` on: going on from
    ``v_mps`` at ``accel_mps2`` (>= 0) to there, then braking at ``b`` after ``lag_s``."""
    v_out = math.sqrt(v_mps * v_mps + 2 * accel_mps2 * max(past_m, 0.0))
    return past_m + stopping_distance_m(v_out, b, lag_s)


def _band_entry_m(view: EgoView, e: Encounter, options: SafetyOptions,
                  unc: Uncertainty) -> float:
    """The ego's distance to where its footprint may first overlap the other's way: the lanes'
    own band where measured (its start, less half the ego's length; the band holds centrelines
    within ``BAND_M``, so two footprints wider than that together reach farther, by the excess
    over the crossing's sine), else the zone's entry; inflated as the zone is, and no farther
    than the stop line toward a driver of the world (as the zone's entry)."""
    if e.ego_band_m is None:
        me_in, _ = zone_reach_m(view.length_m, view.width_m, e.other_width_m,
                                e.crossing_angle_rad, None)
    else:
        excess = max((view.width_m + e.other_width_m) / 2 - BAND_M, 0.0)
        me_in = e.ego_band_m[0] + view.length_m / 2 + excess / max(
            abs(math.sin(e.crossing_angle_rad)), MIN_SIN)
    grow = options.clearance_m + unc.own_position_m
    entry = e.ego_distance_m - me_in - grow
    if e.other_keeps_rules and not e.ego_inside and e.ego_entry_m is not None:
        entry = min(entry, e.ego_entry_m - view.length_m / 2 - grow)
    return entry


def _can_wait_for_me(view: EgoView, e: Encounter, dt: float, options: SafetyOptions,
                     unc: Uncertainty) -> bool:
    """One of SUMO's drivers (it keeps the rules) that can still stop before its zone (inflated
    as the filter's), braking at the comfortable ``COMFORT_DECEL_MPS2`` after a step of ``dt``."""
    if not e.other_keeps_rules:
        return False
    o_in, _ = zone_reach_m(e.other_length_m, e.other_width_m, view.width_m,
                           e.crossing_angle_rad, e.other_band_m)
    v = e.other_speed_mps + unc.other_speed_mps
    to_zone = e.other_distance_m - unc.other_position_m - v * unc.latency_s - o_in \
        - options.clearance_m
    return to_zone - stopping_distance_m(v, COMFORT_DECEL_MPS2, dt) > 0


def _comes_second(v_mps: float, zones: Sequence[tuple[float, float, float, float]],
                  stop_m: float) -> bool:
    """Committed (it cannot stop before a zone) but not yet in it, it is the second to arrive:
    for every zone it cannot stop before, the other can enter before the ego would at its speed.
    Then braking lets the first one through, and going on would meet it there.

    Of two vehicles that both run the filter, on the same reported states, at least one finds
    itself second (the other's earliest entry is never later than its arrival at its speed:
    were both first, each would arrive before the other's earliest entry, a contradiction), so
    two committed vehicles no longer both drive on into one zone (a merge met late, after a lane
    change of SUMO's, was the case that showed it)."""
    if v_mps <= 0:
        return False
    late = [(to_entry, t_in) for to_entry, _, t_in, _ in zones if to_entry - stop_m < 0]
    return bool(late) and all(to_entry > 0 and t_in <= to_entry / v_mps for to_entry, t_in in late)
