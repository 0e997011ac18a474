"""Game vehicles inside SUMO's junction model: right of way toward SUMO's own drivers, the game
among themselves (the ``safe`` policy in traffic).

Pure speed commands under speed mode 55 leave SUMO's right of way out entirely, and two models
that each wait for the other's vehicles stall mixed traffic (docs/traffic.md). A game vehicle of
a policy that asks for it (``PolicyKind.junction_model``) instead drives under speed mode
``JUNCTION_MODE`` (SUMO's car-following, accel and decel, right of way, red lights and foes
inside the junction), so SUMO's junction model makes it give way to SUMO's drivers, and them to
it, exactly as between two of SUMO's own; its command is an upper bound SUMO may lower. Toward
every vehicle the game settles (the other game vehicles, and drivers of the world that ignore the
rules, such as the paper's scripted obstacles), SUMO's junction model is told to look away:
each game vehicle gets a copy of its vType (``<type>@gt``, its speed factor kept), and every game
vehicle's ``junctionModel.ignoreTypes`` names the game copies and the rule-ignoring types seen.

Inside a junction a member changes no lanes (lane-change mode ``INSIDE_LANE_CHANGE_MODE`` from
the step it is on an internal lane until it leaves it; its own mode again after, unless it is
committed to the next junction's link, below): SUMO's
lane-change model moves a car sideways by a lane width in one step on an internal edge of
several lanes, checking gaps on the target lane only, not on the other internal edges that
overlap it, and no view can foresee the jump (two game-vehicle collisions on cologne3 at 100%).
Nor does it change lanes just before a junction, once it could no longer stop
``APPROACH_HOLD_M`` short of the stop line (:func:`committed_to_link`; slower than
``APPROACH_FREE_MPS`` it may): SUMO makes a change that was blocked until then at the very end of
the approach, and the car enters the junction on another link than the one its view showed.
Limits: a change SUMO needs to follow the route waits until the car is slow (the path is built
on the lane SUMO will move it to, so its view shows that lane's link meanwhile); on a lane
shorter than the window (28 m at 8 m/s) a car at speed changes none; a lane-change mode set by
another client while a car is held is replaced by the car's own when the hold ends.
"""

from __future__ import annotations

from gt_plugin.sumo.world import SumoWorld

__all__ = ["JUNCTION_MODE", "GAME_TYPE_SUFFIX", "INSIDE_LANE_CHANGE_MODE", "JunctionModelShare",
           "committed_to_link", "APPROACH_HOLD_M", "APPROACH_FREE_MPS"]

# 0b0011111: safe speed, max accel, max decel, right of way, brake for red; bit 5 off: respect
# foes already inside the junction (SUMO's default mode)
JUNCTION_MODE = 31
GAME_TYPE_SUFFIX = "@gt"
INSIDE_LANE_CHANGE_MODE = 0  # no lane change of its own (strategic, cooperative, speed, right)
# before a junction: no lane change while the car could no longer stop this far short of the
# stop line (a zone of a shallow merge begins up to ~20 m before its point), unless it is slow
APPROACH_HOLD_M = 20.0  # [world m]
APPROACH_FREE_MPS = 2.0  # [world m/s] slower, it may change (it stops within 0.7 m: a step, braking)


def committed_to_link(to_stop_m: float, speed_mps: float, decel_mps2: float, dt_s: float
                      ) -> bool:
    """Whether a car whose front is ``to_stop_m`` before the next junction's stop line keeps
    the lane (and so the link) it is on: it could no longer stop ``APPROACH_HOLD_M`` short of
    the line, and it is not slow.

    Why: SUMO changes a car's lane at the end of an approach (a strategic change blocked
    until then), and the car enters the junction on another link than the one its view
    showed, inside a merge's zone (cologne3 at 100%, seeds 0 and 5: two collisions); a change
    made earlier leaves it room to stop for what the new link meets."""
    if speed_mps < APPROACH_FREE_MPS:
        return False
    reach = speed_mps * dt_s + speed_mps * speed_mps / (2.0 * decel_mps2)
    return to_stop_m < reach + APPROACH_HOLD_M


class JunctionModelShare:
    """The vehicles that share SUMO's junction model, and the types they ignore in it."""

    def __init__(self, world: SumoWorld) -> None:
        self._world = world
        self._members: set[str] = set()
        self._ignore: set[str] = set()
        self._dirty = False
        # members held (inside a junction, or committed to the link ahead) -> their own mode
        self._held: dict[str, int] = {}

    def join(self, vehicle_id: str) -> None:
        """A game vehicle joins: its own game type, the junction model's speed mode."""
        w = self._world
        tid = w.type_of(vehicle_id)
        game = tid if tid.endswith(GAME_TYPE_SUFFIX) else tid + GAME_TYPE_SUFFIX
        if game != tid:
            w.retype(vehicle_id, game, tid)
        if game not in self._ignore:
            self._ignore.add(game)
            self._dirty = True
        self._members.add(vehicle_id)
        self._apply(vehicle_id)
        w.take_control(vehicle_id, JUNCTION_MODE)

    def seen(self, vehicle_id: str, keeps_rules: bool) -> None:
        """A world driver departed: a type that ignores the rules is one the game settles."""
        if keeps_rules:
            return
        tid = self._world.type_of(vehicle_id)
        if tid not in self._ignore:
            self._ignore.add(tid)
            self._dirty = True

    def left(self, vehicle_id: str) -> None:
        self._members.discard(vehicle_id)
        self._held.pop(vehicle_id, None)

    def on_lane(self, vehicle_id: str, lane_id: str, committed: bool = False) -> None:
        """A member on ``lane_id`` this step: no lane changes while it is inside a junction, or
        ``committed`` to the link ahead (see :func:`committed_to_link`)."""
        inside = lane_id.startswith(":") or committed
        held = vehicle_id in self._held
        if inside == held or vehicle_id not in self._members:
            return
        w = self._world
        if inside:
            self._held[vehicle_id] = w.lane_change_mode(vehicle_id)
            w.set_lane_change_mode(vehicle_id, INSIDE_LANE_CHANGE_MODE)
        else:
            w.set_lane_change_mode(vehicle_id, self._held.pop(vehicle_id))

    def refresh(self) -> None:
        """Tell every member the types to ignore, if they changed."""
        if not self._dirty:
            return
        self._dirty = False
        for vid in self._members:
            self._apply(vid)

    def _apply(self, vehicle_id: str) -> None:
        self._world.set_parameter(vehicle_id, "junctionModel.ignoreTypes",
                                  " ".join(sorted(self._ignore)))
