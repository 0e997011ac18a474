"""The ``safe`` policy: the paper's game, made safe under estimation error and live in traffic.

Every vehicle applies it alone, from what it observes; nothing is exchanged but the states the
paper policy already uses. It is the paper's rules (:func:`gt_plugin.control.policy.paper_rules`)
with these inserted (:func:`safe_rules`), in this order:

**Uncertainty-aware game.** The other vehicle's reported state is predicted forward by its latency
(``EgoView.uncertainty.latency_s``), and each pair's safety distance is inflated by both position
error bounds, so the game plays against where the other may be now, not where it was.

**Deadlock breaking.** The paper's games can end in mutual yielding that lasts for ever: the
symmetric Nash arrival (case 1A), two followers (3B), four cars arriving together:

1. **Deadlock.** A vehicle remembers since when it stands still (speed below ``REST_SPEED_MPS``,
   world units) and since when it has seen each partner stand still. A partner with which it has
   stood still for ``wait_s`` at once joins its *deadlock group*: the game's outcome has been
   mutual yielding that long.
2. **Order.** The group is served in a fixed order: vehicles already inside the junction, or
   standing in the other's way (the safety filter's test, below), first (they must clear it, as in
   SUMO), then game vehicles before vehicles the world drives (SUMO's
   own keep to SUMO's rules, not to ours: one that has waited this long with us is waiting for
   us), then right of way (SUMO's major link over a minor one, where the world tells it), then
   the lower vehicle id. Every game member sees the same standstills, kinds and ids, so
   every game member finds the same order, with nothing exchanged.
3. **Going in turn.** A member that some higher member of its group has not yet cleared keeps
   yielding (its command is at most 0); the highest member still there goes: it plays on without
   the members that still stand (its decision says ``note = "priority"``; its filter guards them
   as standing still; one that moves after all is a partner again) until it has cleared them. The next one goes as soon as every higher
   member has cleared its conflict point, without a new wait. A higher member that has not moved
   for another ``wait_s`` while the ego yielded to it is held up by something the ego cannot see
   (a vehicle in its way, a full exit): the ego stops waiting for it and goes as the highest.
   One that goes but still stands takes into its group every partner it has stood with for
   ``wait_s`` (below it, the partner stands by the rule; above it, the ego yields to it), so
   several members, each going with a group of its own, no longer stand for partners none of
   their groups holds. Two inexactnesses found in review and kept: a going member that moved
   and stopped again counts its standstill from when it first stood, and one that has waited
   out a higher member once passes a higher one that joins later without a new wait (making
   both exact gave 7 game collisions in 5 runs of the survey against 3 in 2: docs/traffic.md).

A vehicle that moves off ends its standstill and its group; one that never stood still in a
deadlock plays the paper's game throughout.

**Keep the junction clear.** SUMO's own drivers do not enter a junction they cannot leave; speed
mode 55 lets the game's vehicles do it, and one standing inside blocks every crossing stream. So a
``safe`` vehicle whose exit has no room for it (``EgoView.exit_room_m`` below its length) stops
before the junction if it still can (``note = "keep clear"``).

**Let the other in** (:class:`LetIn`). Two cars before a junction, each on the approach lane
the other's way takes (a lane change each still has to make), block each other's change; SUMO's
lane-change model would slow one of them, the game's command does not. The one behind (side by
side: the one with the larger id; toward game cars only, on lanes side by side) drops back,
braking at most comfortably, until it could stop ``LET_IN_GAP_M``
behind the other's rear (``EgoView.swap_room_m``, ``note = "let in"``): the one ahead changes
first, then the one behind. Without it two such cars drove side by side to their lanes' end and
stood there to the end (random at 100%, seed 1: 15 stalled).

**Follow the one merged ahead** (:class:`FollowMerged`). Where two ways end on one lane, a
vehicle whose centre is past the merge point and further along than the ego's is ahead of it:
the ego follows it (its filter keeps it able to stop behind the disc around the other's
footprint, 1 m to spare) instead of playing with it, giving way to it or staying out of its zone,
which on an oblique merge begins many metres before the point. Side by side (no room behind it),
it is a conflict as any other.

**The world's right of way toward the world's drivers.** SUMO's own vehicles give way by SUMO's
rules, not by the game; a ``safe`` vehicle uses what that lets it predict:

- one that must give way to it (its link minor, the ego's major, not yet in the junction) and can
  still stop before the conflict at a comfortable ``COMFORT_DECEL_MPS2`` will stop: it is not a
  partner, unless its link's internal junction lies in the ego's way (SUMO lets it in and holds
  it there, not before the conflict). So is one already inside on such a link that can still
  stop at its link's internal junction (a turn that waits inside, as SUMO's left turners do for
  the oncoming stream), where it stands clear of the ego's way: SUMO holds it there while the
  ego comes (one that stops there across the ego's way, or is past that point, stays a partner);
- one whose way merges with the ego's behind the ego and that can still stop comfortably
  behind the ego's rear were the ego to stop where it is (:func:`follows_at_merge`), while
  the ego is inside the junction, or before it where the driver's link has no internal
  junction: SUMO's drivers take a vehicle on a merging internal lane nearer the merge point as
  their leader and follow it, whatever the links' right of way, and before the junction
  SUMO's junction model lets the ego in only on SUMO's own merge gap; so it is no partner and
  the filter does not guard it. Guarded, it held the ego standing inside the junction while it
  stood behind the ego with the ego as its leader (cologne3_unsig 10%, seed 5: 16 s, and the
  cluster locked up behind them: 61 vehicles stalled at the end), and kept a car merging into
  a stream at its line to the end (cologne3 30%, seed 3);
- one that has right of way over it (its link major and the ego's minor, or inside the junction
  while the ego is not) will not stop for it: while that one would reach the conflict before the
  ego could have cleared it (plus ``HEADWAY_S``), the ego stops before the conflict if it still can
  (``note = "give way"``). Not for one inside on a minor link that SUMO holds at its internal
  junction clear of the ego's way (above: it yields), nor for one that follows the ego into a
  merge (above), nor for one that, moving, at its speed
  leaves the ego's way, plus ``HEADWAY_S``, before the ego could enter the other's, while the ego
  can still stop comfortably after one more step should it stop there (it passes first, as
  SUMO's drivers let it; never at a merge). A
  driver told to ignore its foes (``jmIgnoreFoeProb``) keeps no rule: it stays a player of the
  game, as the paper's obstacles are;
- where SUMO's junction model would let the ego in and hold it at its own link's internal
  junction, and that place lies in another way's zone (inside some clusters it does: SUMO's own
  drivers are hit there), the ego waits at its stop line instead while a foe that would hold it
  is in its view (:class:`WaitOutside`, ``note = "wait outside"``). Which drivers hold it there
  is SUMO's own answer where the links' letters give none (``Encounter.ego_waits_for_other``,
  the internal junction's foes, link by link: a minor link may wait inside for another minor
  one). A holder it does not see yet (SUMO's index shows a slow approacher only once it can
  reach the junction within the horizon) can still hold it there, and so can a leader SUMO holds
  there, behind which the ego queues inside.

**A light's right of way among game vehicles.** Where two game vehicles of this policy meet at a
light, one on a green with priority (``G``) and the other on a permissive green (``g``, a turn
across the oncoming stream), the light has settled who goes (:func:`signal_priority`): the one on
``g`` gives way as to one of the world's drivers (:class:`GiveWay`, inside the junction too), and
the one on ``G`` counts on that while the other, in the junction or not yet, can still stop
comfortably where its give-way stops it and is not in the ``G`` car's way already (its zone as
the filter measures it, the lanes' own band where measured): then it is no partner and the
``G`` car's filter does not guard it, while the one on ``g`` guards (its filter does not count on
the other deferring), so one filter still keeps them apart. Once the turner cannot give way any
more, both know it from the same states, and the pair's usual one-guard rule (a hierarchy, else
the one clearly first) settles which of the two keeps out of the other's way: before that rule
a turner standing inside the junction in a green stream's zone (cologne3, 100%, seed 0) still
guarded, by the light, a car of that stream that guarded it too (it could no longer give way),
found nothing safe and left soonest into the path of another. (The same test of giving way
serves the road's right of way, :func:`waits_at_its_line`: a minor car already within the
major car's zone is a partner of its game.) Before this rule the pair played the game like any
two, and the game gave the turner a share of the green the light gives the stream: on
ingolstadt1 at 100% the through stream entered the junction at 1.3-3.2 m/s instead of SUMO's
7-8.6 (docs/traffic.md).

**The road's right of way among game vehicles.** Where neither link has a light and the network
gives one right of way (a major link against a minor one, :func:`road_priority`), the car on the
minor link, not yet in the junction, gives way to a game car of this policy that comes on the
major one (:class:`GiveWay`'s gap test, without its exceptions for SUMO's drivers), stopping at
its stop line, not just short of the conflict, and only where it can braking comfortably; one
that cannot is a partner as before. While the major car moves, its game leaves out a minor car
not yet in the junction that sees it and stands, or can still stop comfortably before its way
(:func:`waits_at_its_line`). The filters are
untouched: whichever of the two guarded the other before still does, so only the games change.
Without this rule the symmetric game served a major road no faster than a minor one, and a
minor car that the filter stopped just inside the junction stood nose-in across the major
stream's turns (cologne1_unsig and ingolstadt1_unsig at 100%: 0.80 and 0.83 of SUMO's arrivals
over the survey's seeds; docs/traffic.md). The two-sided versions tried before, where the major
car's filter also counted on the minor one, collided (docs/traffic.md, "tried"); the minor car
has no impatience, so a dense major stream of game cars can keep it waiting, as SUMO's own
drivers (whose impatience is 0 by default) would be.

**Safety filter** (:mod:`gt_plugin.control.safety`), last, at the control rate: the command is
kept only if the ego can still stop before every conflict zone, or clears it before the other
could possibly enter, under the uncertainty bounds; otherwise the nearest safe command replaces it
(``note = "filter"``). Between two cars that both run it, one filter is enough to keep them
apart, so of such a pair only the second guards against the first, by a rule both apply to the
same states: a Stackelberg leader is first against a follower, two ``auto`` cars go by the
``auto`` rule, and any other pair (two Nash cars, two leaders, two followers) puts first the car
clearly nearer its conflict point (by more than their estimates can differ) while the other can
still stop before its zone (the filter's own zone, longer where the paths meet obliquely);
neither is first when they are about level, and both guard. A car the other cannot see (SUMO's
loop shows each vehicle only every lane's front approacher) is never first, and guards the
other without counting on a start delay of it. A
consistent hierarchy, or a clear arrival order, then costs no time; two cars level with each
other never enter together (the filter) and never wait for ever (deadlock breaking). Exchanged
over the link: the states the paper's cars send, and, once, each car's role and policy.

**Circular waits, and where the guarantee ends.** Every rule above is applied by each vehicle
alone from what it observes; the waits they can create, and what resolves each:

- *game vehicle for game vehicle*, at one junction: deadlock breaking. The order is total and
  every member computes it from the same observed states, so a wait cycle among game vehicles
  that see each other ends: after ``wait_s`` the highest goes, the others follow as it clears.
- *game vehicle for one of SUMO's drivers, and back*: in SUMO the vehicles of this policy drive
  inside SUMO's junction model (:mod:`gt_plugin.sumo.junction_model`), which settles right of way
  between them and SUMO's drivers exactly as between two of SUMO's own, and a game vehicle that
  waits for a driver of the world waits at its stop line, where SUMO's drivers see it stand and
  drop their wait for it. The waits between the two kinds are then SUMO's own relation, resolved
  where SUMO resolves it for its own drivers (its priorities, its blockage timeouts); the game
  adds none toward a driver that keeps the rules (a driver that will give way is no partner,
  nor one that follows the ego into a merge: the ego does not stand, inside the junction or at
  its line, for a driver that would stay behind it as its follower).
- *game vehicle for game vehicle at a light* (``G`` against ``g``): the turner waits for the one
  on ``G``, never the other way while the turner can still stop where its give-way stops it
  (inside the junction too), and its give-way takes any gap before a vehicle on ``G`` that
  stands; a turner that can no longer stop is a partner, settled as any two game vehicles.
- *game vehicle for game vehicle by the road's right of way* (no light, major against minor):
  the minor car waits at its line only for a major one that moves, and takes a gap it accepts;
  the major car's game, while it moves, leaves out a minor one that sees it and stands at its
  line or can still stop comfortably (only its filter may slow it); once both stand they are
  partners and deadlock breaking settles them; a minor car that can no longer stop comfortably,
  or is inside already, is a partner, settled as any two game vehicles.
- *across junctions*, through queues: no game vehicle enters a junction whose exit has no room
  (keep clear), as SUMO's drivers do not, so none stands inside one waiting for a queue beyond it.

The guarantee ends (a) where the members of a group do not observe the same states (errors beyond
their bounds, a vehicle outside another's reach); (b) in a mixed cycle where the game's order
among game vehicles runs against SUMO's priorities through a driver of SUMO's (A waits for B by
the game, B for C and C for A by SUMO's rules): deadlock breaking serves only its game members,
so such a cycle ends only when SUMO's blockage timeout moves C; (c) at gridlock of queues around a
block, which SUMO alone shows at the same demand. docs/robustness.md measures what remains.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

from gt_plugin.control.controllers import Controller
from gt_plugin.control.kinematics import stop_accel_mps2, stopping_distance_m, time_to_cover_s
from gt_plugin.control.policy import (PARTNER, RESOLUTION_DIGITS, Draft, FollowDiverging,
                                      PlayGame, PolicyOptions, Rule, SelectPartners,
                                      WithinReach, cruises_alone, follow_accel, paper_rules)
from gt_plugin.control.safety import (COMFORT_DECEL_MPS2, SafetyOptions, filter_command,
                                      in_the_others_way, standing_in_the_way, zone_cleared,
                                      zone_reach_m)
from gt_plugin.control.views import (REST_SPEED_MPS, EgoView, Encounter, cleared,
                                     signal_separates)
from gt_plugin.game import GameParams

__all__ = ["LivenessOptions", "SafeOptions", "safe_rules", "world_yields", "waits_in_the_way",
           "WorldYields", "PredictReports", "InflateSafety", "BreakDeadlocks", "DeadlockMemory",
           "KeepClear", "GiveWay", "SafetyFilter", "FirstMemory", "COMFORT_DECEL_MPS2", "HEADWAY_S",
           "WORLD_YIELDS", "STANDING", "WAITS_AT_LINE", "road_priority",
           "waits_at_its_line", "CruiseAtDesired", "signal_priority", "yields_to_me",
           "FollowDivergingWithin", "within_room", "WaitOutside", "held_in_the_way_m",
           "held_for_me"]

HEADWAY_S = 1.0  # the gap in time a give-way leaves before a vehicle with right of way
WAIT_SLACK_M = 0.1  # SUMO stops a vehicle POSITION_EPS (0.1 m) short of a lane's end

WORLD_YIELDS = "world yields"  # a candidate's status: a driver of the world that will give way
STANDING = "standing"  # ... a deadlock member that stands and yields by the shared rule
WAITS_AT_LINE = "waits at its line"  # ... a minor game car held at its line by its give-way
MERGED_AHEAD = "merged ahead"  # ... one ahead of the ego on the lane their ways merge into


def merged_gap_m(view: EgoView, e: Encounter) -> float | None:
    """For a vehicle whose way merges with the ego's and whose centre is past the merge point and
    further along than the ego's (the ego before the point or past it too): the room from the
    ego's front to the disc around the other's footprint, along the merged way, less both
    position bounds [m]. None for any other encounter, and where that room is not positive (side
    by side: a conflict as any other).

    Past the point the two ways are one, so the other's centre is on the ego's way ahead of it:
    the ego follows it, and stopping within this room keeps their footprints apart."""
    if not (e.merges and e.known and e.other_distance_m < 0.0
            and e.other_distance_m < e.ego_distance_m):
        return None
    unc = view.uncertainty
    gap = (e.ego_distance_m - e.other_distance_m - view.length_m / 2
           - math.hypot(e.other_length_m, e.other_width_m) / 2
           - unc.own_position_m - unc.other_position_m)
    return gap if gap > 0.0 else None


@dataclass(frozen=True)
class FollowMerged:
    """A vehicle ahead of the ego past the point where their ways merge is followed, not played
    with (:func:`merged_gap_m`): the game leaves it out (:data:`MERGED_AHEAD`); the filter keeps
    the ego able to stop behind it instead of before its zone, which on an oblique merge begins
    many metres before the point (a 6-degree merge's 21 m: a queue through a merge would then
    move one car per zone)."""

    name: str = "follow merged"
    acts_alone: ClassVar[bool] = False

    def apply(self, view: EgoView, draft: Draft) -> None:
        for c in draft.candidates:
            if c.status == PARTNER and merged_gap_m(view, c.seen) is not None:
                c.status = MERGED_AHEAD


@dataclass(frozen=True)
class CruiseAtDesired:
    """With nothing to meet ahead (no encounter at all, no partner, nothing held) and a desired
    speed the world gives (``EgoView.v_desired_mps``: SUMO's lane limit times the car's speed
    factor), the ego tracks it as SUMO's car-following does: the acceleration that reaches it in
    one step, within the car's own accel and decel (``note`` unchanged: the paper's free driving,
    only exact).

    Why: the game's answer for a car alone holds one of its few actions over the whole horizon,
    so it stops accelerating well short of the desired speed (full scale, SUMO's default car:
    0 from 13.0 of 13.9 m/s, 0.65 m/s^2 from 12): every game car cruised up to 7% slower than
    the same car driven by SUMO (arterial4x4 at 100%: 44 of SUMO's 60 arrivals over three seeds,
    57 with this rule; ``docs/traffic.md``). With any encounter in view the game's answer stays
    (tracking there too brought cars into junctions faster and knotted more of them: 166 cars
    stalled against 116 on seven networks). Where the desired speed is the controller's own (the
    paper's cases: ``v_desired_mps`` None) nothing changes."""

    dt_s: float
    name: str = "cruise at the desired speed"
    acts_alone: ClassVar[bool] = True

    def apply(self, view: EgoView, draft: Draft) -> None:
        v_des = view.v_desired_mps
        if v_des is None or not cruises_alone(view, draft):
            return
        a = (v_des - view.speed_mps) / self.dt_s
        draft.accel_mps2 = min(max(a, -view.max_decel_mps2), view.max_accel_mps2)


@dataclass(frozen=True)
class LivenessOptions:
    """The deadlock rule's settings.

    Attributes
    ----------
    wait_s
        Mutual standstill that makes a deadlock [s]. 1.0: in the paper's cases that resolve by
        themselves no pair stands still together for 1 s once the game has started (the ideal
        stage's traces; ``docs/robustness.md``), and a symmetric arrival then costs about a
        second, not minutes.
    """

    wait_s: float = 1.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.wait_s) and self.wait_s > 0):
            raise ValueError(f"wait_s must be a finite number > 0, got {self.wait_s!r}")


@dataclass(frozen=True)
class SafeOptions(PolicyOptions):
    """The safe policy's options: the paper's, the deadlock rule's and the safety filter's."""

    liveness: LivenessOptions = LivenessOptions()
    safety: SafetyOptions = SafetyOptions()


def world_yields(view: EgoView, e: Encounter) -> bool:
    """A driver of the world that must give way to the ego (its link minor, the ego's major; or
    its link one that the world's own foes make give way to the ego's, ``other_gives_way``:
    finer than the letters, which leave two minor links open) and can still stop comfortably
    where the world holds it: it will. So does one that follows the ego into a merge, whatever
    its link (:func:`follows_at_merge`): it stays behind the ego; and one SUMO holds inside for
    the ego clear of its way (:func:`held_for_me`).

    Not yet in the junction, it stops before the conflict, unless its link has an internal
    junction: then the world lets it in and holds it there (``other_wait_m``), which must be
    clear of the ego's way. Inside, it stops only at that internal junction (a turn that waits
    inside, as SUMO's left turners do), and only for a conflict beyond it; one past that point
    drives on, whatever its link."""
    if not e.other_keeps_rules:
        return False
    if follows_at_merge(view, e) or held_for_me(view, e):
        return True
    if not (e.ego_major and not e.other_major) and not e.other_gives_way:
        return False
    stop = stopping_distance_m(e.other_speed_mps, COMFORT_DECEL_MPS2)
    if not e.other_inside:
        front = e.other_distance_m - (e.other_length_m + view.width_m) / 2
        return front > stop + 1.0 and not _waits_at_in_the_way(view, e)
    wait = _front_to_wait_m(e)
    return wait >= -WAIT_SLACK_M and wait + WAIT_SLACK_M > stop and not waits_in_the_way(view, e)


FOLLOW_SPARE_M = 1.0  # [m] room a follower at a merge keeps beyond its comfortable stop


def follows_at_merge(view: EgoView, e: Encounter) -> bool:
    """A driver of the world whose way merges with the ego's behind the ego, and that can still
    stop comfortably behind the ego's rear were the ego to stop where it is (both position
    bounds, its motion over its report's age and ``FOLLOW_SPARE_M`` to spare, about what a
    driver at 10 m/s covers in SUMO's step before it brakes): it follows the ego. Inside the
    junction, toward any such driver; before it, only toward one whose link has no internal
    junction (``other_wait_m`` NaN).

    Inside, SUMO's drivers take a vehicle on a merging internal lane that is nearer the merge
    point as their leader and follow it (its car-following, not its right of way; measured: one
    stood behind a game car 12 m before their merge point, ``getLeader`` naming the game car).
    Guarded as a partner, such a driver held the ego standing inside the junction while it stood
    behind the ego (cologne3_unsig 10%, seed 5: 16 s, and the cluster locked up behind them).
    Before the junction, SUMO's junction model, which the ego drives under (its command an upper
    bound SUMO may lower), holds the ego at its line for the driver as between two of SUMO's own
    and lets it in only on SUMO's own merge gap (``MSLink::blockedByFoe``: the driver arriving
    at least ``jmTimegapMinor`` after the ego has left); the game's stricter wait starved a car
    merging into a stream (cologne3 30%, seed 3: from t = 28 s to the end). Before the junction
    not toward a driver SUMO may hold at its link's internal junction once the ego is in: there
    it could stand beside the ego's way while the ego, inside, no longer finds it far enough
    behind (cologne1_unsig 30%, seed 1, tried: the knot the held leader of ``scene`` avoids).
    Nor (but for the follower below), inside or before, toward one that SUMO would hold at its
    link's internal junction within the ego's way, or that stands across it: it would stand
    there, not behind the ego (the same test as :func:`world_yields`'s; found in review, none of
    the traced cases).

    Inside, a driver the world names as following the ego (``other_follows_ego``: its leader is
    the ego, or a vehicle that follows the ego in turn) follows it whatever the gap, and also
    where it waits at its internal junction measured across the ego's way: SUMO decides who
    leads on two merging internal lanes by its own measure, and a driver it has queued behind
    the ego stands there while the ego stands (cologne3 30%, seed 5: a game car inside the
    cluster guarded a driver standing behind it, 0.1 m from its rear by SUMO's measure but 1.3 m
    nearer the merge point by the lanes', held at its internal junction for the car's link, its
    footprint 0-0.05 m clear of the car's swept width, inside the across measure's 0.25 m
    margin, and the driver behind that one; the approach behind them stood for the last 70 s,
    14 stalled). Where the guarantee ends: such a driver is taken to stand clear of the ego's
    way beside it, and one whose footprint reaches into that way is not guarded either."""
    if not (e.merges and e.other_keeps_rules and e.known
            and (e.ego_inside or math.isnan(e.other_wait_m))):
        return False
    if e.other_follows_ego and e.ego_inside:
        return True
    if waits_in_the_way(view, e) if e.other_inside else _waits_at_in_the_way(view, e):
        return False
    unc = view.uncertainty
    v = e.other_speed_mps + unc.other_speed_mps
    gap = (e.other_distance_m - e.ego_distance_m - (view.length_m + e.other_length_m) / 2
           - unc.own_position_m - unc.other_position_m - v * unc.latency_s)
    return gap > stopping_distance_m(v, COMFORT_DECEL_MPS2) + FOLLOW_SPARE_M


def signal_priority(e: Encounter, policy_name: str) -> bool | None:
    """Between two game vehicles of one policy at a light: True where the ego's link is green
    with priority (``G``) and the other's green without (``g``, a permissive turn), False the
    other way round, None where the light leaves it open (both ``G``, both ``g``, no light, one
    of the world's drivers, a vehicle of another policy).

    A light's permissive green gives right of way to the streams it conflicts with by law; the
    game then has nothing to settle. Both vehicles read the two states of the same step (SUMO's
    loop: one snapshot) for the meeting each finds nearest; where two junctions lie in a row the
    two may read different meetings (docs/robustness.md, where the guarantee ends)."""
    if not (e.other_is_game and e.other_policy == policy_name):
        return None
    pair = (e.ego_signal, e.other_signal)
    if pair == ("G", "g"):
        return True
    if pair == ("g", "G"):
        return False
    return None


def road_priority(e: Encounter, policy_name: str) -> bool | None:
    """Between two game vehicles of one policy where no light controls either link: True where
    the ego's link is major and the other's minor (the network's right of way), False the other
    way round, None where it leaves the pair open (both major, both minor, a right of way the
    stage does not know, a light on either link, one of the world's drivers, a vehicle of another
    policy).

    SUMO's junction model looks away between two game vehicles, so without this the pair settles
    a priority junction by the symmetric game alone, which serves a major road no faster than a
    minor one (docs/traffic.md)."""
    if not (e.other_is_game and e.other_policy == policy_name) or e.other_keeps_rules \
            or e.ego_signal or e.other_signal:
        return None
    if e.ego_major is True and e.other_major is False:
        return True
    if e.ego_major is False and e.other_major is True:
        return False
    return None


def waits_at_its_line(view: EgoView, e: Encounter, policy_name: str) -> bool:
    """A game vehicle of this policy on a minor link against the ego's major one
    (:func:`road_priority`), not yet in the junction, that sees the ego and stands, or can still
    stop comfortably before the ego's way (as :func:`yields_to_me` asks of a turner on a
    permissive green), while the ego moves: its :class:`GiveWay` stops it at its line while the
    ego comes, so the ego's game leaves it out. The filters are untouched (whichever of the two
    guarded the other before still does). Not once the ego stands too: its give-way no longer
    holds the other (it waits only for a major car that moves), so both are partners again and
    deadlock breaking settles them; nor for one that does not see the ego, whose give-way knows
    nothing of it. (Counting only on one that stands kept the major cars' games playing with a
    minor car creeping to its line, and four cars arriving together on the shipped
    intersection stood for a second inside it.)"""
    if not (road_priority(e, policy_name) is True and not e.other_inside and not e.merges
            and e.ego_seen and view.speed_mps >= REST_SPEED_MPS):
        return False
    return e.other_speed_mps < REST_SPEED_MPS or _stops_where_it_gives_way(view, e)


def _give_way_room_m(distance_m: float, length_m: float, other_width_m: float) -> float:
    """Where :class:`GiveWay` stops a car: its centre's distance to the conflict point less the
    clearance of the two footprints ((its length + the other's width) / 2) and its half length
    [m]; :func:`_stop_within` keeps half a metre more."""
    return distance_m - (length_m + other_width_m) / 2 - length_m / 2


def yields_to_me(view: EgoView, e: Encounter, policy_name: str) -> bool:
    """One that will give way to the ego: a driver of the world by the world's rules
    (:func:`world_yields`), or a game vehicle of this policy on a permissive green against the
    ego's green (:func:`signal_priority`) that can still stop comfortably where its own
    :class:`GiveWay` stops it, before the ego's way (half a metre to spare), and is not in that
    way already (:func:`_stops_where_it_gives_way`). It does not ask
    whether the turner sees the ego (``ego_seen``): where it does not, neither guards the other
    (docs/robustness.md, where the guarantee ends)."""
    if not e.other_is_game:
        return world_yields(view, e)
    return signal_priority(e, policy_name) is True and _stops_where_it_gives_way(view, e)


def _stops_where_it_gives_way(view: EgoView, e: Encounter) -> bool:
    """The other can still stop comfortably (``COMFORT_DECEL_MPS2``) where its own
    :class:`GiveWay` stops it before the ego's way, half a metre to spare, and is not in the
    ego's way already (its centre within the reach of its zone, the lanes' own band where
    measured, as the safety filter measures it)."""
    reach, _ = zone_reach_m(e.other_length_m, e.other_width_m, view.width_m,
                            e.crossing_angle_rad, e.other_band_m)
    return _gives_way_before(e.other_speed_mps, e.other_distance_m, e.other_length_m,
                             view.width_m, reach)


def _ego_gives_way(view: EgoView, e: Encounter) -> bool:
    """:func:`_stops_where_it_gives_way` of the ego, as the other computes it from the same
    states."""
    reach, _ = zone_reach_m(view.length_m, view.width_m, e.other_width_m,
                            e.crossing_angle_rad, e.ego_band_m)
    return _gives_way_before(view.speed_mps, e.ego_distance_m, view.length_m, e.other_width_m,
                             reach)


def _gives_way_before(speed_mps: float, distance_m: float, length_m: float,
                      other_width_m: float, reach_m: float) -> bool:
    """A car ``distance_m`` (its centre) from the conflict point can still stop comfortably
    where :class:`GiveWay` stops it, and is not within ``reach_m`` of the point (its zone)."""
    if distance_m < reach_m:
        return False  # in the way already: too late to give way (cologne3 100%, seed 0)
    stop = stopping_distance_m(speed_mps, COMFORT_DECEL_MPS2)
    # its own give-way room, less _stop_within's half metre
    room = _give_way_room_m(distance_m, length_m, other_width_m) - 0.5
    return room > stop + 0.5


def _front_to_wait_m(e: Encounter) -> float:
    """The other's front to its link's internal junction [m] (NaN: its link has none)."""
    return e.other_wait_m - e.other_length_m / 2


def _waits_at_in_the_way(view: EgoView, e: Encounter) -> bool:
    """Its link's internal junction is ahead of it and holds it inside the ego's band (the
    lanes' own band where measured)."""
    wait = _front_to_wait_m(e)
    if not wait >= -WAIT_SLACK_M:
        return False
    reach, _ = zone_reach_m(e.other_length_m, e.other_width_m, view.width_m,
                            e.crossing_angle_rad, e.other_band_m)
    return e.other_distance_m - wait <= reach + WAIT_SLACK_M


def waits_in_the_way(view: EgoView, e: Encounter) -> bool:
    """A driver of the world inside the junction that stands across the ego's way (measured where
    the stage knows poses), or would stand in the ego's band were it to stop at its link's
    internal junction ahead (``other_wait_m``; the lanes' own band where measured): the ego
    cannot pass it there. Not one held there for the ego (:func:`held_for_me`): measured where
    it stands, it is clear of the ego's way, and SUMO holds it there while the ego comes."""
    if not (e.other_keeps_rules and e.other_inside):
        return False
    if e.other_across_path and e.other_speed_mps < REST_SPEED_MPS:
        return True
    return _waits_at_in_the_way(view, e) and not held_for_me(view, e)


# [m] a front this close before its internal junction stands there: SUMO moves a held driver on
# at most this far, within the ACROSS_MARGIN_M (0.25 m) its measured clearance keeps
HELD_AT_WAIT_M = 0.15


def held_for_me(view: EgoView, e: Encounter) -> bool:
    """A driver of the world standing inside the junction at its link's internal junction
    (``HELD_AT_WAIT_M``), which SUMO's junction model makes wait for vehicles approaching on the
    ego's link (``other_waits_for_ego``, a property of the two links), its footprint where it
    stands measured clear of the ego's way (``other_across_path`` False: from the poses,
    ``ACROSS_MARGIN_M`` to spare, from the ego to a car length past their first conflict), while
    the ego moves: SUMO holds such a driver there while the ego approaches, as it holds it for
    its own drivers, so it stays out of the ego's way. Not while the ego stands (a car standing
    before the junction drops its request, and SUMO may let the driver go). SUMO may also let
    it go once the ego's approach no longer conflicts in time (far off or slow): the ego sees it
    move one step late, as a partner again.

    Why: the bands' reach takes such a driver for one in the ego's way wherever its wait point
    lies within the zone's reach, so the ego stopped at its line for it while SUMO held it for
    the ego, each waiting for the other until something else moved (the mixed cycle of
    docs/robustness.md, case b); where the poses show it clear, SUMO's own drivers pass it.
    Traced from ingolstadt21 30%, seed 2 (a car on ``G`` gave way to two left turners standing
    inside until its light turned red, 64 s), where it does not apply: the first turner is
    measured across the car's way (``ACROSS_MARGIN_M``), the second queues behind it, short of
    its wait point. The moment it moves it is no longer this (a partner again, guarded by the
    filter)."""
    if not (e.other_keeps_rules and e.other_inside and e.other_waits_for_ego
            and e.other_speed_mps < REST_SPEED_MPS and e.other_across_path is False
            and view.speed_mps >= REST_SPEED_MPS):
        return False
    wait = _front_to_wait_m(e)
    return -WAIT_SLACK_M <= wait <= HELD_AT_WAIT_M


@dataclass(frozen=True)
class WorldYields:
    """One that will give way to the ego (:func:`yields_to_me`: a driver of the world by its
    rules, a game vehicle on a permissive green by the light's) is no partner; nor is a game
    vehicle on a minor link that stands at its line for the ego on the major one
    (:func:`waits_at_its_line`; the filter still guards it)."""

    policy_name: str = "safe"
    name: str = "the world yields"
    acts_alone: ClassVar[bool] = False

    def apply(self, view: EgoView, draft: Draft) -> None:
        for c in draft.candidates:
            if c.status != PARTNER:
                continue
            if yields_to_me(view, c.seen, self.policy_name):
                c.status = WORLD_YIELDS
            elif waits_at_its_line(view, c.seen, self.policy_name):
                c.status = WAITS_AT_LINE


@dataclass(frozen=True)
class PredictReports:
    """The game plays against where the other may be now: its report moved on by its age."""

    name: str = "predict reports"
    acts_alone: ClassVar[bool] = False

    def apply(self, view: EgoView, draft: Draft) -> None:
        lat = view.uncertainty.latency_s
        if lat <= 0:
            return
        for c in draft.candidates:
            if c.status == PARTNER:
                e = c.seen
                c.game = e._replace(other_distance_m=e.other_distance_m - e.other_speed_mps * lat)


@dataclass(frozen=True)
class InflateSafety:
    """Each pair's safety distance grows by both position error bounds."""

    params: GameParams
    name: str = "inflate safety"
    acts_alone: ClassVar[bool] = False

    def apply(self, view: EgoView, draft: Draft) -> None:
        unc = view.uncertainty
        grow = (unc.own_position_m + unc.other_position_m) / view.scale
        if grow <= 0:
            return
        for c in draft.candidates:
            if c.status == PARTNER:
                base = self.params.d_safe_m if c.d_safe_m is None else c.d_safe_m
                c.d_safe_m = round(base + grow, RESOLUTION_DIGITS)


@dataclass
class DeadlockMemory:
    """What the deadlock rule remembers between decisions.

    Attributes
    ----------
    me_still_since
        Since when the ego stands still in a game [s] (NaN: it moves).
    still_since
        Since when each partner stands still [s].
    group
        The deadlock group: member -> its place in the order (module docstring).
    me_key
        The ego's own place in that order.
    going
        It goes in turn (until it has cleared the group).
    yield_since
        Since when it yields to a higher member that has not moved [s].
    """

    me_still_since: float = math.nan
    still_since: dict[str, float] = field(default_factory=dict)
    group: dict[str, tuple[bool, bool, bool, str]] = field(default_factory=dict)
    me_key: tuple[bool, bool, bool, str] | None = None
    going: bool = False
    yield_since: float = math.nan

    def reset(self) -> None:
        """The group is over (the standstills of the partners are kept)."""
        self.me_still_since = math.nan
        self.group.clear()
        self.me_key = None
        self.going = False
        self.yield_since = math.nan


def _gone(view: EgoView, e: Encounter | None) -> bool:
    """A group member the ego no longer has to wait for: out of its view, or cleared."""
    return e is None or (e.known and cleared(view, e))


@dataclass(frozen=True)
class BreakDeadlocks:
    """Mutual yielding that lasts ``wait_s`` makes a deadlock group, served in a fixed order
    (module docstring): a member below a higher one still there yields (``note = "yield"``); the
    highest goes without the members that stand (``note = "priority"``; they become
    :data:`STANDING`, which the safety filter guards as standing still)."""

    options: LivenessOptions = LivenessOptions()
    memory: DeadlockMemory = field(default_factory=DeadlockMemory)
    name: str = "break deadlocks"
    acts_alone: ClassVar[bool] = True

    def apply(self, view: EgoView, draft: Draft) -> None:
        t = view.time_s
        if not math.isfinite(t):
            return  # no clock: nothing to time a standstill by
        mem = self.memory
        if not view.encounters and not mem.group and view.diverging_gap_m == math.inf:
            mem.reset()
            mem.still_since.clear()
            return
        by_id = {c.seen.other_id: c.seen for c in draft.candidates if c.status == PARTNER}
        self._observe(view, t, by_id)
        if not mem.group:
            return
        assert mem.me_key is not None
        waiting = {i for i, key in mem.group.items()
                   if key < mem.me_key and not _gone(view, by_id.get(i))}
        if waiting:
            moving = any(by_id[i].known and by_id[i].other_speed_mps >= REST_SPEED_MPS
                         for i in waiting if i in by_id)
            if moving or not math.isfinite(mem.yield_since):
                mem.yield_since = t  # it is on its way: keep waiting for it
            if t - mem.yield_since < self.options.wait_s - 1e-9:
                draft.held = True
                draft.note = "yield"
                return
            # they have not moved while it waited: held up by something it cannot see
        mem.going = True
        below = {i for i in mem.group if i in by_id and by_id[i].known
                 and by_id[i].other_speed_mps < REST_SPEED_MPS}
        for c in draft.candidates:
            if c.status == PARTNER and c.seen.other_id in below:
                c.status = STANDING  # it stands and yields by the shared rule
        draft.note = "priority"

    def _observe(self, view: EgoView, t: float, by_id: dict[str, Encounter]) -> None:
        """Standstills in a game: the ego's while it has partners, each partner's while it plays.

        Waiting at a red light, or behind a vehicle no game is about, is not a deadlock."""
        mem = self.memory
        wait = self.options.wait_s - 1e-9
        still = view.speed_mps < REST_SPEED_MPS and bool(by_id)
        if still and not math.isfinite(mem.me_still_since):
            mem.me_still_since = t
        for i, e in by_id.items():
            if e.known and e.other_speed_mps < REST_SPEED_MPS:
                mem.still_since.setdefault(i, t)
            else:
                mem.still_since.pop(i, None)
        for i in [i for i in mem.still_since if i not in by_id]:
            del mem.still_since[i]  # out of the game: its standstill must be seen anew
        if mem.going:
            # it goes in turn: its group lasts until it has cleared them all
            if all(_gone(view, by_id.get(i)) for i in mem.group):
                mem.reset()
                return
            if not still:
                return
            # it goes but still stands: partners it stands with for wait_s join the group (a
            # knot of members each going with its own group, each standing for partners that
            # joined none, stood for minutes: docs/traffic.md)
        if not still:
            if view.speed_mps >= REST_SPEED_MPS or not mem.group:
                mem.reset()
            return
        if t - mem.me_still_since < wait:
            return
        for i, since in mem.still_since.items():
            if i not in mem.group and t - since >= wait:
                e = by_id[i]
                # "inside": in the junction, or standing in the other's way (its footprint may
                # be across the other's band): it must clear first, as in SUMO
                # (the filter's own test, and its mirror for the ego)
                other_in = e.other_inside or standing_in_the_way(view, e)
                me_in = e.ego_inside or in_the_others_way(view, e)
                mem.group[i] = (not other_in, not e.other_is_game, not bool(e.other_major), i)
                mine = (not me_in, False, not bool(e.ego_major), view.vehicle_id)
                if mem.me_key is None or mine < mem.me_key:
                    mem.me_key = mine


def within_room(view: EgoView, accel_mps2: float, room_m: float, dt_s: float,
                b_mps2: float) -> float:
    """``accel_mps2`` if the ego can still stop within ``room_m`` (1 m to spare, as
    car-following's) after one step of it, braking at ``b_mps2`` (or the view's braking, if less)
    after its brake delay; else the lesser of it and the braking that stops it there
    (:func:`~gt_plugin.control.policy.follow_accel`) [world m/s^2]."""
    v1 = max(view.speed_mps + accel_mps2 * dt_s, 0.0)
    b = min(b_mps2, view.brake_decel_mps2)
    if v1 * dt_s + stopping_distance_m(v1, b, dt_s + view.brake_delay_s) > room_m - 1.0:
        return min(accel_mps2, follow_accel(view, room_m))
    return accel_mps2


@dataclass(frozen=True)
class FollowDivergingWithin:
    """The paper chain's :class:`~gt_plugin.control.policy.FollowDiverging`, and car-following
    behind a diverging vehicle that moves: behind a vehicle that left the ego's approach lane on
    another link and is still in its way, the command is kept while the other moves
    (``EgoView.diverging_speed_mps`` at least ``REST_SPEED_MPS``) and the ego can still stop
    within the gap after this step (:func:`within_room`); else, as the paper chain's, at most the
    braking that stops it within the gap.

    Why: the paper chain's cap alone never starts a vehicle at rest (the braking that stops it
    within any gap is 0), so one that stopped behind a diverging vehicle stayed until the other
    had parted from its path altogether, however far it had driven on (cologne3 at 100%, seed
    0: a game car stood 3.2 m before a junction for 100 s behind one 30 m ahead; 24 cars behind
    it stalled). It does not close in on one that stands: measured along the two paths the gap
    is exact only while the bodies lie along them, and SUMO places the rear of a car that
    changed lanes on leaving a junction on the lane it left (cologne3 without signals: a car
    following up to a standing one hit it with 7.7 m of gap reported). Limits: one that crawls
    (``REST_SPEED_MPS`` or faster) counts as moving, so the ego may close in on it as on any car
    ahead, to a metre of the reported gap; and the safety filter keeps only the room behind it
    (see :class:`SafetyFilter`)."""

    params: GameParams
    name: str = "follow diverging"
    acts_alone: ClassVar[bool] = True

    def apply(self, view: EgoView, draft: Draft) -> None:
        gap = view.diverging_gap_m
        if gap == math.inf:
            return
        b_max = min(view.max_decel_mps2, max(-self.params.actions_mps2[0], 0.0) * view.scale)
        if view.diverging_speed_mps >= REST_SPEED_MPS and b_max > 0:
            draft.accel_mps2 = within_room(view, draft.accel_mps2, gap, self.params.dt_s, b_max)
        else:
            draft.accel_mps2 = min(draft.accel_mps2, follow_accel(view, gap))


@dataclass(frozen=True)
class KeepClear:
    """SUMO's own drivers do not enter a junction they cannot leave: stop before a junction whose
    exit has no room for the vehicle, while it still can (``note = "keep clear"``)."""

    name: str = "keep clear"
    acts_alone: ClassVar[bool] = True

    def apply(self, view: EgoView, draft: Draft) -> None:
        if not (view.exit_room_m < view.length_m and 0 < view.junction_ahead_m < math.inf):
            return
        front = view.junction_ahead_m - view.length_m / 2  # its front to the junction's start
        stop = stop_accel_mps2(view.speed_mps, front - 0.5)
        if stop < -view.max_decel_mps2 and front > 0.5:
            return  # too late to stop before it: go through
        cap = max(stop, -view.max_decel_mps2)
        if cap >= draft.accel_mps2:
            return
        draft.accel_mps2 = cap
        draft.note = "keep clear"


LET_IN_GAP_M = 3.0  # [m] room left before the rear of a car changing in (SUMO's minGap 2.5, + 0.5)


@dataclass(frozen=True)
class LetIn:
    """Two game cars before a junction, on lanes side by side, each on the approach lane the
    other's way takes, block each other's lane change: the one behind (side by side, the one
    with the larger id; ``EgoView.swap_room_m``) drops back, braking at most comfortably
    (``COMFORT_DECEL_MPS2``), until it could stop ``LET_IN_GAP_M`` behind the other's rear,
    and so leaves the other room to change in ahead of it (``note = "let in"``).

    Why: SUMO's lane-change model makes room for such a change by slowing one of the two; the
    game's command leaves its speed to the game, and the two drove side by side at one speed to
    their lanes' end, where each stood beside the other's gap to the end (random at 100%, seed 1:
    15 stalled behind them, SUMO's own run none). The one ahead changes, then the one behind
    (its target lane is free once the other has left it)."""

    dt_s: float
    name: str = "let in"
    acts_alone: ClassVar[bool] = True

    def apply(self, view: EgoView, draft: Draft) -> None:
        room = view.swap_room_m
        if room == math.inf:
            return
        b = min(COMFORT_DECEL_MPS2, view.max_decel_mps2)
        # within_room keeps a metre of its own
        cap = max(within_room(view, draft.accel_mps2, room - LET_IN_GAP_M + 1.0, self.dt_s, b),
                  -b)
        if cap < draft.accel_mps2:
            draft.accel_mps2 = cap
            draft.note = "let in"


def _stop_within(view: EgoView, front_m: float) -> float | None:
    """The acceleration that stops the ego within ``front_m`` of its front (less half a metre), or
    None if it cannot any more (it would need more than its decel)."""
    room = front_m - 0.5
    a = stop_accel_mps2(view.speed_mps, room)
    if room <= 0:
        return None if view.speed_mps > 0.5 else max(a, -view.max_decel_mps2)
    return None if a < -view.max_decel_mps2 else a


# [world m/s] slower than this, a car that waits at its line for a driver waiting for it stands
CREEP_MPS = 2.0


def _clears_first(view: EgoView, e: Encounter, a_max_mps2: float, room_m: float,
                  accel_mps2: float, dt_s: float) -> bool:
    """The other, moving, at its present speed leaves the ego's way (its zone's reach past the
    point, plus ``HEADWAY_S``) before the ego could enter the other's way (at ``a_max_mps2``,
    no top speed counted: the soonest it could), and after one step of ``accel_mps2`` the ego
    can still stop within ``room_m`` (less half a metre, as :func:`_stop_within`) braking
    comfortably (``COMFORT_DECEL_MPS2``, or its own braking if less) after its brake delay,
    should the other stop in its way: no need to stop for it now (it passes first, as SUMO's
    drivers let it). Not for a merge, where the other stays ahead on the ego's way."""
    if e.merges or e.other_speed_mps < REST_SPEED_MPS:
        return False
    b = min(COMFORT_DECEL_MPS2, view.max_decel_mps2, view.brake_decel_mps2)
    v1 = max(view.speed_mps + accel_mps2 * dt_s, 0.0)
    if not b > 0 or v1 * dt_s + stopping_distance_m(v1, b, view.brake_delay_s) > room_m - 0.5:
        return False
    _, other_after = zone_reach_m(e.other_length_m, e.other_width_m, view.width_m,
                                  e.crossing_angle_rad, e.other_band_m)
    me_before, _ = zone_reach_m(view.length_m, view.width_m, e.other_width_m,
                                e.crossing_angle_rad, e.ego_band_m)
    t_other_out = (e.other_distance_m + other_after) / e.other_speed_mps
    t_me_in = time_to_cover_s(e.ego_distance_m - me_before, view.speed_mps, a_max_mps2)
    return t_other_out + HEADWAY_S <= t_me_in


def _accepts_gap(view: EgoView, e: Encounter, a_max_mps2: float) -> bool:
    """The other, at its present speed (0.1 m/s at least), reaches the conflict (its footprint
    touching the ego's way) no sooner than ``HEADWAY_S`` after the ego, at ``a_max_mps2`` up to
    its top speed, could have cleared it: a gap the ego accepts."""
    clear_me = (view.length_m + e.other_width_m) / 2
    clear_other = (e.other_length_m + view.width_m) / 2
    t_other = max(e.other_distance_m - clear_other, 0.0) / max(e.other_speed_mps, 0.1)
    t_me = time_to_cover_s(e.ego_distance_m + clear_me, view.speed_mps, a_max_mps2,
                           view.v_max_mps)
    return t_other >= t_me + HEADWAY_S


def _wait_at_line_m(view: EgoView, e: Encounter, a_max_mps2: float) -> float | None:
    """Toward a game vehicle of this policy with right of way by the road (:func:`road_priority`
    False), the command that stops the ego at its stop line (before the conflict where it has
    none ahead), or None: it is inside already, the other stands or is merged ahead, the gap is
    one it accepts (:func:`_accepts_gap`), or it cannot stop there braking comfortably
    (``COMFORT_DECEL_MPS2``: then the game and the filter settle the pair, as before). Within
    half a metre of the line (where :func:`_stop_within` keeps no room) the line itself is the
    room.

    At the line, not before the conflict: a minor car that the game and the filter stop inside
    the junction, just short of the zone, stands nose-in across the swept width of the major
    stream's turns, and every major car then slows to pass it (cologne1_unsig at 100%, seed 2:
    two stood there 135 s, docs/traffic.md)."""
    if e.ego_inside or e.other_speed_mps < REST_SPEED_MPS or merged_gap_m(view, e) is not None:
        return None
    if _accepts_gap(view, e, a_max_mps2):
        return None
    entry = e.ego_entry_m - view.length_m / 2 if e.ego_entry_m is not None else -1.0
    room = entry if entry > 0 else _give_way_room_m(e.ego_distance_m, view.length_m,
                                                     e.other_width_m)
    stop = _stop_within(view, room)
    if entry > 0 and (stop is None or room - 0.5 <= 0):
        # its front within half a metre of the line: the line itself, not full braking
        stop = stop_accel_mps2(view.speed_mps, entry)
    return stop if stop is not None and stop >= -COMFORT_DECEL_MPS2 else None


@dataclass(frozen=True)
class GiveWay:
    """A world driver with right of way (its link major and the ego's minor, or inside the
    junction while the ego is not), or a game vehicle of this policy whose green has priority
    over the ego's permissive one (:func:`signal_priority`; inside the junction too), will not
    stop for the ego: while it would reach the conflict before the ego could have cleared it
    (plus ``HEADWAY_S``), the ego stops before the conflict if it still can
    (``note = "give way"``). Not for a driver of the world inside on a minor link that will stop
    at its internal junction clear of the ego's way, nor for one that follows the ego into a
    merge (:func:`world_yields`), nor for one that leaves the ego's way first
    (:func:`_clears_first`). Where it waits at its stop line for a driver of the world waiting
    inside across its way (:func:`waits_in_the_way`) that SUMO holds there for the ego's link
    (``other_waits_for_ego``), an ego slower than ``CREEP_MPS`` stands at once (at most its own
    braking; also where it could no longer stop short of its line) rather than creep to its
    line: moving, it keeps its request at the junction and SUMO keeps the driver waiting for
    it; standing, it drops the request and the driver goes (cologne1_unsig 10%, seed 1: a car
    crept at 0.15 m/s for 100 s, 11 m before its line, while four U-turners waited inside for
    it; 127 -> 148 arrivals). Not while it is inside a junction itself (it would stand in that
    junction's ways).

    And a game vehicle of this policy with right of way by the road where no light controls
    either link (:func:`road_priority`): while it comes and the gap is not one the ego accepts,
    the ego, not yet in the junction, stops at its stop line if it can braking comfortably
    (:func:`_wait_at_line_m`); the other's game leaves it out while it can still stop
    (:func:`waits_at_its_line`); the filters are untouched."""

    policy_name: str = "safe"
    dt_s: float = GameParams.dt_s  # the control step [s] (the game's)
    name: str = "give way"
    acts_alone: ClassVar[bool] = False

    def apply(self, view: EgoView, draft: Draft) -> None:
        cap = math.inf
        a_max = min(view.max_accel_mps2, 10.0 * view.scale)
        for e in view.encounters:
            if not e.known or cleared(view, e):
                continue
            if road_priority(e, self.policy_name) is False:
                stop = _wait_at_line_m(view, e, a_max)
                if stop is not None:
                    cap = min(cap, stop)
                continue
            # a game vehicle on a permissive green gives way to one on a green, inside the
            # junction too (a left turner waits inside for a gap in the oncoming stream)
            by_light = signal_priority(e, self.policy_name) is False
            if not (e.other_keeps_rules or by_light):
                continue
            if merged_gap_m(view, e) is not None:
                continue  # past the merge already: the ego follows it (the filter)
            if not by_light:
                entry = e.ego_entry_m - view.length_m / 2 if e.ego_entry_m is not None else -1.0
                if entry > 0 and waits_in_the_way(view, e):
                    # SUMO's drivers wait inside only for their foes, the ego perhaps: it cannot
                    # pass one there, and on its foe lane would keep it waiting; at its stop
                    # line it drops its request
                    stop = _stop_within(view, entry)
                    if e.other_waits_for_ego and view.speed_mps < CREEP_MPS and not any(
                            x.ego_inside for x in view.encounters):
                        # SUMO holds it there for the ego, which keeps its request while it
                        # moves: standing, it drops it, and the driver goes
                        stop = max(-view.speed_mps / self.dt_s, -view.max_decel_mps2)
                    if stop is not None:
                        cap = min(cap, stop)
                    continue
                if e.ego_inside:
                    continue
                if not ((e.other_major and not e.ego_major)
                        or (e.other_inside and not e.ego_inside)):
                    continue
                if world_yields(view, e):
                    # inside on a minor link, it stops at its internal junction clear of the
                    # ego's way (a left turner waiting for the oncoming stream): SUMO's drivers
                    # on the major link do not brake for it either
                    continue
            if _accepts_gap(view, e, a_max):
                continue
            room = _give_way_room_m(e.ego_distance_m, view.length_m, e.other_width_m)
            if _clears_first(view, e, a_max, room, draft.accel_mps2, self.dt_s):
                continue
            stop = _stop_within(view, room)
            if stop is not None:
                cap = min(cap, stop)
        if cap >= draft.accel_mps2:
            return
        draft.accel_mps2 = max(cap, -view.max_decel_mps2)
        draft.note = "give way"


def held_in_the_way_m(view: EgoView) -> float | None:
    """Where the ego, not yet in a junction, must stop instead of driving in: its front to that
    junction's stop line [m], or None.

    SUMO's junction model (which the ``safe`` cars drive inside) lets a car of a minor link into
    the junction and holds it at its link's internal junction (``ego_wait_m``) while a foe with
    right of way comes (one whose conflict lies beyond that point, on a major link and moving, a
    driver of SUMO's on a link that internal junction waits for by SUMO's own foes, moving or
    standing, or already inside). SUMO's model does so for its own drivers only (it ignores the
    game's cars for a game car); toward a game car the ego's own give-way, game or filter may
    stop it at the same place, so such a car holds it too (measured: counting SUMO's drivers
    only gave up the rule's gains at 100% game vehicles, docs/traffic.md).
    On most links that place is clear of every other way; inside some clusters it lies in
    another way's zone (the lanes' own band), and a driver on that way hits the car held there
    (SUMO's own drivers collide so, docs/traffic.md). So while such a foe is in its view and some
    other vehicle's zone (a red light's stream included: it may turn green) holds that place,
    the ego waits at its stop line, where it stands in nobody's way. It does not ask how soon the
    foe comes: SUMO's gap acceptance holds cars for foes that the ego's own estimate (present
    speeds) would let it pass. The wait has no time limit of its own: it ends when no such foe
    is in view (a light that stops the stream, a gap the view's reach shows)."""
    length = view.length_m
    holders: set[float] = set()
    in_way: dict[float, float] = {}
    for e in view.encounters:
        wait = e.ego_wait_m  # NaN where its link has no internal junction
        if not (wait - length / 2 >= -WAIT_SLACK_M) or e.ego_inside or e.ego_entry_m is None \
                or not e.known or cleared(view, e):
            continue
        entry = e.ego_entry_m - length / 2  # its front to the stop line
        if entry <= 0:
            continue
        # one with right of way that comes (on a major link against the ego's minor one, one
        # standing before the junction requests nothing of SUMO's model, nor takes its turn),
        # a driver of SUMO's on a link the ego's internal junction waits for by SUMO's own foes
        # (moving or standing: SUMO held the ego inside for one standing at its line, where
        # both links are minor; not a game car, which SUMO's model ignores for the ego), or one
        # already inside: SUMO holds the ego there for its own drivers; for a game car (SUMO's
        # model ignores those for a game car) the ego's own give-way, game or filter may stop it
        # at the same place
        if e.ego_distance_m > wait and not signal_separates(e) and (
                e.other_inside or (e.ego_waits_for_other and not e.other_is_game)
                or (e.other_major is True and e.ego_major is False
                    and e.other_speed_mps >= REST_SPEED_MPS)):
            holders.add(wait)
        held = e.ego_distance_m - (wait - length / 2)  # its centre, held there, to the point
        before, after = zone_reach_m(length, view.width_m, e.other_width_m,
                                     e.crossing_angle_rad, e.ego_band_m)
        if -after - WAIT_SLACK_M <= held <= before + WAIT_SLACK_M:
            in_way[wait] = entry
    # the nearest junction where it would be so held (two may lie within reach)
    return min((in_way[w] for w in holders if w in in_way), default=None)


@dataclass(frozen=True)
class WaitOutside:
    """A car that SUMO would hold inside the junction in another way's zone waits at its stop
    line instead, if it still can stop there (:func:`held_in_the_way_m`; ``note = "wait
    outside"``)."""

    name: str = "wait outside"
    acts_alone: ClassVar[bool] = False

    def apply(self, view: EgoView, draft: Draft) -> None:
        entry = held_in_the_way_m(view)
        if entry is None:
            return
        stop = _stop_within(view, entry)
        if stop is None or stop >= draft.accel_mps2:
            return
        draft.accel_mps2 = max(stop, -view.max_decel_mps2)
        draft.note = "wait outside"


def _ego_leads_auto(view: EgoView, e: Encounter) -> bool:
    """The ``auto`` role's rule for one pair (as the Stackelberg controller applies it)."""
    if e.ego_major is not None and e.other_major is not None and e.ego_major != e.other_major:
        return e.ego_major
    return view.vehicle_id < e.other_id


def _clearly_first(view: EgoView, e: Encounter, a_mps2: float, b_mps2: float, dt_s: float,
                   options: SafetyOptions) -> bool:
    """Whether the ego is nearer its conflict point than the other by more than both can
    misjudge, and the other, at its fastest and nearest, can still stop before its zone.

    Both of a pair apply this to the same states; the margin (twice every position error bound,
    the other's motion over its report's age, plus the zone clearance) exceeds what their two
    estimates can differ by, so they never both find themselves first."""
    unc = view.uncertainty
    v_o = e.other_speed_mps + unc.other_speed_mps
    drift = v_o * unc.latency_s
    margin = options.clearance_m + 2 * (unc.own_position_m + unc.other_position_m) + 2 * drift
    if e.ego_distance_m >= e.other_distance_m - margin:
        return False
    # the other's zone is the filter's own: longer than the footprints where the paths meet
    # obliquely (an 8-degree crossing's begins 15 m before the point, arterial4x4_unsig)
    o_in, _ = zone_reach_m(e.other_length_m, e.other_width_m, view.width_m,
                           e.crossing_angle_rad, e.other_band_m)
    clear_o = o_in + options.clearance_m + 2 * unc.other_position_m
    to_entry = e.other_distance_m - unc.other_position_m - drift - clear_o
    v1 = v_o + a_mps2 * (unc.latency_s + dt_s)  # the fastest it may be after this step
    b = min(b_mps2, view.brake_decel_mps2)  # a partner of the same kind brakes as the ego does
    stop = stopping_distance_m(v1, b, dt_s + view.brake_delay_s)
    return to_entry - stop >= options.clearance_m


@dataclass
class FirstMemory:
    """The safety filter's memory: partners that keep out of the ego's way by the one-guard rule
    (once first, the ego stays first while it is the nearer of the two)."""

    first_over: set[str] = field(default_factory=set)


@dataclass(frozen=True)
class SafetyFilter:
    """The safety filter (:mod:`gt_plugin.control.safety`) against every vehicle still in its
    way, but for those that keep out of its way by the shared one-guard rule (module docstring);
    ``note = "filter"`` where it changes the command.

    The vehicles it guards against are its own set, wider than the game's partners: every known
    encounter whose zone is not cleared (out of the game's reach included), but for one that
    will give way (:func:`yields_to_me`: a world driver by the world's rules, a game car on a
    permissive green by the light's), a pair a red light keeps apart, and a
    partner that defers to the ego; deadlock members standing by the shared rule
    (:data:`STANDING`) are guarded as standing still. A vehicle merged ahead
    (:func:`merged_gap_m`) is followed instead, and so is one diverging ahead of it
    (``EgoView.diverging_gap_m``): the command is kept only if the ego can still stop within the
    room behind them after this step (1 m to spare), else the braking that stops it there. Where
    the filter raises the command to keep the ego out of another's zone, it may so close in on a
    diverging vehicle that stands, within that room (:class:`FollowDivergingWithin` alone does
    not). Where nothing is safe, a moving ego keeps out of the way of the partners that count on
    it by the one-guard rule (:meth:`_counts_on_me`) before the last resort."""

    params: GameParams
    role: str
    policy_name: str
    options: SafetyOptions = SafetyOptions()
    memory: FirstMemory = field(default_factory=FirstMemory)
    name: str = "safety filter"
    acts_alone: ClassVar[bool] = True

    def apply(self, view: EgoView, draft: Draft) -> None:
        first = self.memory.first_over
        if first:  # a partner out of sight, or cleared, starts anew
            seen = {e.other_id for e in view.encounters if e.known and not cleared(view, e)}
            first &= seen
        p = self.params
        if not view.encounters:
            return
        k = view.scale
        acts = p.actions_mps2
        a_max = min(view.max_accel_mps2, max(acts[-1], 0.0) * k)
        b_max = min(view.max_decel_mps2, max(-acts[0], 0.0) * k)
        if a_max <= 0 or b_max <= 0:
            return
        static = frozenset(c.seen.other_id for c in draft.candidates if c.status == STANDING)
        guard = []
        # behind every vehicle merged ahead of the ego and one diverging ahead (it follows them)
        room = view.diverging_gap_m
        for e in view.encounters:
            if not e.known:
                continue
            # asked before the zone: one that has left it is still ahead on the merged lane, and
            # SUMO's car-following sees it only once both are on one lane
            gap = merged_gap_m(view, e)
            if gap is not None:
                room = min(room, gap)
                continue
            if zone_cleared(view, e):
                continue
            if e.other_id not in static and (yields_to_me(view, e, self.policy_name)
                                             or signal_separates(e)
                                             or self._defers_to_me(view, e, a_max, b_max)):
                continue
            guard.append(e)
        accel, changed = draft.accel_mps2, False
        if guard:
            # at rest, one that cannot see the ego does not guard it either: it may start at once
            prompt = frozenset(e.other_id for e in guard if not e.ego_seen)
            relying = frozenset(e.other_id for e in guard
                                if e.other_id not in static and self._counts_on_me(view, e))
            accel, changed = filter_command(view, accel, [a * k for a in acts], p.dt_s, guard,
                                            a_max, b_max, self.options, static, prompt, relying)
        if room < math.inf:
            behind = within_room(view, accel, room, p.dt_s, b_max)
            if behind != accel:
                accel, changed = behind, True
        if changed:
            draft.accel_mps2 = accel
            draft.note = "filter"

    def _counts_on_me(self, view: EgoView, e: Encounter) -> bool:
        """A partner the ego guards that, by the same shared rule, may take itself for the first
        of the pair and so not guard the ego: one that runs this policy and sees the ego, and
        has the light's right of way over it while the ego can still give way
        (``signal_priority``, :func:`_ego_gives_way`: then it does not guard the ego; where the
        ego has it and the other can still give way, the other guards), or else leads the pair's
        hierarchy, or (without one) is the nearer of the two to its point (the one-guard rule
        keeps a first car first while it is the nearer; its memory is its own, so the ego counts
        every nearer one)."""
        if not (e.other_is_game and e.other_policy == self.policy_name and e.ego_seen):
            return False
        light = signal_priority(e, self.policy_name)
        # the light settles who guards while the turner can still give way: the turner; once it
        # is in the way or cannot stop before it, the pair's usual rule below
        if light is True and _stops_where_it_gives_way(view, e):
            return False
        if light is False and _ego_gives_way(view, e):
            return True
        mine, theirs = self.role, e.other_role
        if {mine, theirs} == {"leader", "follower"}:
            return theirs == "leader"
        if mine == theirs == "auto":
            return not _ego_leads_auto(view, e)
        return e.other_distance_m < e.ego_distance_m

    def _defers_to_me(self, view: EgoView, e: Encounter, a_mps2: float, b_mps2: float) -> bool:
        """A partner that keeps out of the ego's way by its own filter: one that runs this
        policy and, by a rule both apply to the same reported states, comes second.

        The rule: at a light, while the ego on a permissive green can still give way to the
        other on a green with priority, the ego guards (never this); else a hierarchy if the
        pair has one (a leader and a follower; two ``auto`` vehicles, by the ``auto`` rule),
        else the one clearly nearer its conflict point, while the other can still stop before
        its zone; once first, the ego stays first while it is the nearer of the two (module
        docstring)."""
        if not (e.other_is_game and e.other_policy == self.policy_name and e.ego_seen):
            return False  # no such filter, or it cannot see the ego
        if signal_priority(e, self.policy_name) is False and _ego_gives_way(view, e):
            # the light gives the other right of way: the ego guards, not it, while the ego can
            # still give way (the other's yields_to_me); once the ego is in its way or cannot
            # stop before it, the other guards it too, and the pair's usual rule below settles
            # which of the two keeps out (cologne3 100%, seed 0: a turner standing inside a
            # green stream's zone guarded it, found nothing safe and left into another's)
            return False
        mine, theirs = self.role, e.other_role
        if {mine, theirs} == {"leader", "follower"}:
            return mine == "leader"
        if mine == theirs == "auto":
            return _ego_leads_auto(view, e)
        first = self.memory.first_over
        i = e.other_id
        if i in first:  # once first, it stays first while it is the nearer
            if e.ego_distance_m < e.other_distance_m:
                return True
            first.discard(i)
        if _clearly_first(view, e, a_mps2, b_mps2, self.params.dt_s, self.options):
            first.add(i)
            return True
        return False


def _insert(rules: list[Rule], after: type, *new: Rule) -> None:
    """Put ``new`` right after the rule of class ``after`` in the chain."""
    k = next(n for n, r in enumerate(rules) if isinstance(r, after))
    rules[k + 1:k + 1] = new


def safe_rules(controller: Controller, options: SafeOptions, name: str = "safe") -> list[Rule]:
    """The paper's rules with the safe policy's inserted (module docstring), for one vehicle."""
    rules = paper_rules(controller, options)
    params = controller.params
    assert params is not None  # paper_rules checked it
    _insert(rules, SelectPartners, WorldYields(name), FollowMerged(), PredictReports(),
            InflateSafety(params))
    _insert(rules, WithinReach, BreakDeadlocks(options.liveness))
    k, play = next((n, r) for n, r in enumerate(rules) if isinstance(r, PlayGame))
    rules[k] = PlayGame(play.controller, play.memory, cruise_follows=True)  # CruiseAtDesired's
    _insert(rules, PlayGame, CruiseAtDesired(params.dt_s))
    k = next(n for n, r in enumerate(rules) if isinstance(r, FollowDiverging))
    rules[k] = FollowDivergingWithin(params)
    rules += [KeepClear(), LetIn(params.dt_s), GiveWay(name, params.dt_s), WaitOutside(),
              SafetyFilter(params, controller.role, name, options.safety)]
    return rules
