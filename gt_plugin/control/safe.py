"""The ``safe`` policy: the paper's game, made safe under estimation error and live in traffic.

Every vehicle applies it alone, from what it observes; nothing is exchanged but the states the
paper policy already uses. On top of the paper policy, in this order:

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

A vehicle that moves off ends its standstill and its group; one that never stood still in a
deadlock plays the paper's game throughout.

**Keep the junction clear.** SUMO's own drivers do not enter a junction they cannot leave; speed
mode 55 lets the game's vehicles do it, and one standing inside blocks every crossing stream. So a
``safe`` vehicle whose exit has no room for it (``EgoView.exit_room_m`` below its length) stops
before the junction if it still can (``note = "keep clear"``).

**The world's right of way toward the world's drivers.** SUMO's own vehicles give way by SUMO's
rules, not by the game; a ``safe`` vehicle uses what that lets it predict:

- one that must give way to it (its link minor, the ego's major, not yet in the junction) and can
  still stop before the conflict at a comfortable ``COMFORT_DECEL_MPS2`` will stop: it is not a
  partner;
- one that has right of way over it (its link major and the ego's minor, or inside the junction
  while the ego is not) will not stop for it: while that one would reach the conflict before the
  ego could have cleared it (plus ``HEADWAY_S``), the ego stops before the conflict if it still can
  (``note = "give way"``). A driver told to ignore its foes (``jmIgnoreFoeProb``) keeps no rule:
  it stays a player of the game, as the paper's obstacles are.

**Safety filter** (:mod:`gt_plugin.control.safety`), last, at the control rate: the command is
kept only if the ego can still stop before every conflict zone, or clears it before the other
could possibly enter, under the uncertainty bounds; otherwise the nearest safe command replaces it
(``note = "filter"``). Between two cars that both run it, one filter is enough to keep them
apart, so of such a pair only the second guards against the first, by a rule both apply to the
same states: a Stackelberg leader is first against a follower, two ``auto`` cars go by the
``auto`` rule, and any other pair (two Nash cars, two leaders, two followers) puts first the car
clearly nearer its conflict point (by more than their estimates can differ) while the other can
still stop before its zone; neither is first when they are about level, and both guard. A
consistent hierarchy, or a clear arrival order, then costs no time; two cars level with each
other never enter together (the filter) and never wait for ever (deadlock breaking). Exchanged
over the link: the states the paper's cars send, and, once, each car's role and policy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gt_plugin.control.controllers import Controller
from gt_plugin.control.policy import (REST_SPEED_MPS, Decision, EgoView, Encounter, PaperPolicy,
                                      PolicyOptions, cleared, signal_separates)
from gt_plugin.control.safety import (SafetyOptions, filter_command, standing_in_the_way,
                                      zone_cleared)

__all__ = ["LivenessOptions", "SafePolicy", "COMFORT_DECEL_MPS2", "HEADWAY_S"]

COMFORT_DECEL_MPS2 = 4.5  # world units: SUMO's default vType decel, what its drivers brake with
HEADWAY_S = 1.0  # the gap in time a give-way leaves before a vehicle with right of way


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


class SafePolicy(PaperPolicy):
    """The paper policy with the rules of the module docstring on top."""

    name = "safe"

    def __init__(self, controller: Controller, options: PolicyOptions = PolicyOptions(),
                 liveness: LivenessOptions = LivenessOptions(),
                 safety: SafetyOptions | None = None) -> None:
        super().__init__(controller, options)
        self.liveness = liveness
        self.safety = safety if safety is not None else SafetyOptions()
        self._skipped: frozenset[str] = frozenset()
        self._me_still_since = math.nan
        self._still_since: dict[str, float] = {}
        self._group: dict[str, tuple[bool, bool, bool, str]] = {}  # member -> place in the order
        self._me_key: tuple[bool, bool, bool, str] | None = None
        self._going = False
        self._yield_since = math.nan
        self._first_over: set[str] = set()  # partners that keep out of its way, by the rule

    def decide(self, view: EgoView) -> Decision:
        self._skipped = frozenset()
        if self._first_over:  # a partner out of sight, or cleared, starts anew
            seen = {e.other_id for e in view.encounters if e.known and not cleared(view, e)}
            self._first_over &= seen
        d = _give_way(view, _keep_clear(view, self._decide(view)))
        return self._filter(view, d)

    def game_encounter(self, view: EgoView, e: Encounter) -> Encounter:
        """Where the other may be now: its report moved on by the report's age."""
        lat = view.uncertainty.latency_s
        if lat <= 0 or not e.known:
            return e
        return e._replace(other_distance_m=e.other_distance_m - e.other_speed_mps * lat)

    def _d_safe(self, view: EgoView, e: Encounter) -> float | None:
        d = super()._d_safe(view, e)
        unc = view.uncertainty
        grow = (unc.own_position_m + unc.other_position_m) / view.scale
        if grow <= 0 or self._params is None:
            return d
        return round((self._params.d_safe_m if d is None else d) + grow, 9)

    def _defers_to_me(self, view: EgoView, e: Encounter, a_mps2: float, b_mps2: float) -> bool:
        """A partner that keeps out of the ego's way by its own filter: one that runs this
        policy and, by a rule both apply to the same reported states, comes second.

        The rule: a hierarchy if the pair has one (a leader and a follower; two ``auto``
        vehicles, by the ``auto`` rule), else the one clearly nearer its conflict point, while
        the other can still stop before its zone; once first, the ego stays first while it is
        the nearer of the two (module docstring)."""
        if not (e.other_is_game and e.other_policy == self.name):
            return False
        mine, theirs = getattr(self.controller, "role", ""), e.other_role
        if {mine, theirs} == {"leader", "follower"}:
            return mine == "leader"
        if mine == theirs == "auto":
            return _ego_leads_auto(view, e)
        i = e.other_id
        if i in self._first_over:  # once first, it stays first while it is the nearer
            if e.ego_distance_m < e.other_distance_m:
                return True
            self._first_over.discard(i)
        if _clearly_first(view, e, a_mps2, b_mps2, self._params.dt_s if self._params else 0.0,
                          self.safety):
            self._first_over.add(i)
            return True
        return False

    def _filter(self, view: EgoView, d: Decision) -> Decision:
        """The safety filter against every vehicle still in the way (module docstring)."""
        p = self._params
        if p is None or not view.encounters:
            return d
        k = view.scale
        acts = p.actions_mps2
        a_max = min(view.max_accel_mps2, max(acts[-1], 0.0) * k)
        b_max = min(view.max_decel_mps2, max(-acts[0], 0.0) * k)
        if a_max <= 0 or b_max <= 0:
            return d
        # members standing by the deadlock rule are guarded as what they are: standing still
        guard = [e for e in view.encounters
                 if e.known and not zone_cleared(view, e)
                 and (e.other_id in self._skipped or (
                     not self.ignores(view, e) and not signal_separates(e)
                     and not self._defers_to_me(view, e, a_max, b_max)))]
        if not guard:
            return d
        accel, changed = filter_command(view, d.accel_mps2, [a * k for a in acts], p.dt_s, guard,
                                        a_max, b_max, self.safety, self._skipped)
        return d._replace(accel_mps2=accel, note="filter") if changed else d

    def ignores(self, view: EgoView, e: Encounter) -> bool:
        """A driver of the world that must give way to the ego and still can: it will."""
        if not e.other_keeps_rules or e.other_inside or not e.ego_major or e.other_major:
            return False
        front = e.other_distance_m - (e.other_length_m + view.width_m) / 2
        v = e.other_speed_mps
        return front > v * v / (2 * COMFORT_DECEL_MPS2) + 1.0

    def _decide(self, view: EgoView) -> Decision:
        t = view.time_s
        if not math.isfinite(t):
            return super().decide(view)
        if not view.encounters and not self._group and view.diverging_gap_m == math.inf:
            self._reset()
            self._still_since.clear()
            return self.free(view)
        partners, held, nearest = self.partners(view)
        in_game = {p.vehicle_id for p in partners}  # what the paper's rules make it play with
        by_id = {e.other_id: e for e in view.encounters if e.other_id in in_game}
        self._observe(view, t, by_id)
        if not self._group:
            return self.play(view, partners, held, nearest)
        waiting = {i for i, key in self._group.items()
                   if key < self._me_key and not _gone(view, by_id.get(i))}  # type: ignore
        if waiting:
            moving = any(by_id[i].known and by_id[i].other_speed_mps >= REST_SPEED_MPS
                         for i in waiting if i in by_id)
            if moving or not math.isfinite(self._yield_since):
                self._yield_since = t  # it is on its way: keep waiting for it
            if t - self._yield_since < self.liveness.wait_s - 1e-9:
                return self.play(view, partners, True, nearest, note="yield")
            # they have not moved while it waited: held up by something it cannot see
        self._going = True
        below = frozenset(i for i in self._group if i in by_id and by_id[i].known
                          and by_id[i].other_speed_mps < REST_SPEED_MPS)
        self._skipped = below  # they stand and yield by the shared rule: not guarded against
        partners, held, nearest = self.partners(view, skip=below)
        return self.play(view, partners, held, nearest, note="priority")

    def _observe(self, view: EgoView, t: float, by_id: dict[str, Encounter]) -> None:
        """Standstills in a game: the ego's while it has partners, each partner's while it plays.

        Waiting at a red light, or behind a vehicle no game is about, is not a deadlock."""
        wait = self.liveness.wait_s - 1e-9
        still = view.speed_mps < REST_SPEED_MPS and bool(by_id)
        if still and not math.isfinite(self._me_still_since):
            self._me_still_since = t
        for i, e in by_id.items():
            if e.known and e.other_speed_mps < REST_SPEED_MPS:
                self._still_since.setdefault(i, t)
            else:
                self._still_since.pop(i, None)
        for i in [i for i in self._still_since if i not in by_id]:
            del self._still_since[i]  # out of the game: its standstill must be seen anew
        if self._going:
            # it goes in turn: its group lasts until it has cleared them all
            if all(_gone(view, by_id.get(i)) for i in self._group):
                self._reset()
            return
        if not still:
            if view.speed_mps >= REST_SPEED_MPS or not self._group:
                self._reset()
            return
        if t - self._me_still_since < wait:
            return
        for i, since in self._still_since.items():
            if i not in self._group and t - since >= wait:
                e = by_id[i]
                # "inside": in the junction, or standing in the other's way (its footprint may
                # be across the other's band): it must clear first, as in SUMO
                # (the filter's own test, and its mirror for the ego)
                mirror = Encounter(view.vehicle_id, e.other_distance_m, e.ego_distance_m, 0.0,
                                   e.crossing_angle_rad, view.length_m, view.width_m,
                                   other_inside=e.ego_inside)
                other_in = e.other_inside or standing_in_the_way(view, e)
                me_in = e.ego_inside or standing_in_the_way(
                    view._replace(length_m=e.other_length_m, width_m=e.other_width_m), mirror)
                self._group[i] = (not other_in, not e.other_is_game, not bool(e.other_major), i)
                mine = (not me_in, False, not bool(e.ego_major), view.vehicle_id)
                if self._me_key is None or mine < self._me_key:
                    self._me_key = mine

    def _reset(self) -> None:
        self._me_still_since = math.nan
        self._group.clear()
        self._me_key = None
        self._going = False
        self._yield_since = math.nan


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
    clear_o = (e.other_length_m + view.width_m) / 2 + options.clearance_m \
        + 2 * unc.other_position_m
    to_entry = e.other_distance_m - unc.other_position_m - drift - clear_o
    v1 = v_o + a_mps2 * (unc.latency_s + dt_s)  # the fastest it may be after this step
    b = min(b_mps2, view.brake_decel_mps2)  # a partner of the same kind brakes as the ego does
    stop = v1 * (dt_s + view.brake_delay_s) + v1 * v1 / (2 * b)
    return to_entry - stop >= options.clearance_m


def _gone(view: EgoView, e: Encounter | None) -> bool:
    """A group member the ego no longer has to wait for: out of its view, or cleared."""
    return e is None or (e.known and cleared(view, e))


def _keep_clear(view: EgoView, d: Decision) -> Decision:
    """Stop before a junction whose exit has no room for the vehicle, while it still can."""
    if not (view.exit_room_m < view.length_m and 0 < view.junction_ahead_m < math.inf):
        return d
    front = view.junction_ahead_m - view.length_m / 2  # its front to the junction's start
    v = view.speed_mps
    if front <= 0.5:
        stop = 0.0 if v <= 0 else -view.max_decel_mps2
    else:
        stop = -v * v / (2 * (front - 0.5))
    if stop < -view.max_decel_mps2 and front > 0.5:
        return d  # too late to stop before it: go through
    if stop >= d.accel_mps2:
        return d
    return d._replace(accel_mps2=max(stop, -view.max_decel_mps2), note="keep clear")


def _stop_within(view: EgoView, front_m: float) -> float | None:
    """The acceleration that stops the ego within ``front_m`` of its front, or None if it cannot
    any more (it would need more than its decel)."""
    v = view.speed_mps
    if front_m <= 0.5:
        return None if v > 0.5 else (0.0 if v <= 0 else -view.max_decel_mps2)
    a = -v * v / (2 * (front_m - 0.5))
    return None if a < -view.max_decel_mps2 else a


def _time_to_cover(view: EgoView, dist_m: float) -> float:
    """How long the ego needs to cover ``dist_m`` from its speed at its full acceleration."""
    if dist_m <= 0:
        return 0.0
    v, a = view.speed_mps, min(view.max_accel_mps2, 10.0 * view.scale)
    if not math.isfinite(a) or a <= 0:
        return dist_m / max(v, 0.1)
    return (-v + math.sqrt(v * v + 2 * a * dist_m)) / a


def _give_way(view: EgoView, d: Decision) -> Decision:
    """Stop before a world driver with right of way that would reach the conflict first."""
    cap = math.inf
    for e in view.encounters:
        if not (e.known and e.other_keeps_rules) or e.ego_inside or cleared(view, e):
            continue
        if not ((e.other_major and not e.ego_major) or (e.other_inside and not e.ego_inside)):
            continue
        clear_me = (view.length_m + e.other_width_m) / 2
        clear_other = (e.other_length_m + view.width_m) / 2
        t_other = max(e.other_distance_m - clear_other, 0.0) / max(e.other_speed_mps, 0.1)
        if t_other >= _time_to_cover(view, e.ego_distance_m + clear_me) + HEADWAY_S:
            continue  # a gap it accepts
        stop = _stop_within(view, e.ego_distance_m - clear_me - view.length_m / 2)
        if stop is not None:
            cap = min(cap, stop)
    if cap >= d.accel_mps2:
        return d
    return d._replace(accel_mps2=max(cap, -view.max_decel_mps2), note="give way")
