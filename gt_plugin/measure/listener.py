"""The per-step hook of both loops: a step listener, in the sense of SUMO's ``traci.StepListener``.

After each step (the SUMO loop: every SUMO step; the hil loop: every sample of its 100 Hz world
grid) a loop hands every listener one :class:`StepSnapshot`: every vehicle's state and every
decision taken since the last snapshot. Measurement, traces and benchmarks are listeners; the
loops themselves only observe, decide and command.
"""

from __future__ import annotations

from typing import Iterable, Mapping, NamedTuple, Protocol

from gt_plugin.control import Decision, EgoView
from gt_plugin.geometry import Path

__all__ = ["VehicleSample", "DecisionSample", "StepSnapshot", "StepListener", "notify",
           "cleanup"]


class PoseReader(Protocol):
    """Where a sample's pose and acceleration come from when they are read late (the world)."""

    def pose(self, vehicle_id: str) -> tuple[float, float, float]: ...

    def acceleration(self, vehicle_id: str) -> float: ...


class VehicleSample:
    """One vehicle at the snapshot's time (world units: m, m/s; heading in rad, math convention).

    Attributes
    ----------
    vehicle_id
        The vehicle.
    controlled
        Game-controlled by the plugin.
    pose
        Centre x, y [m] and heading [rad] of its footprint.
    length_m, width_m
        Its footprint [m].
    speed_mps, accel_mps2
        Its true speed and acceleration.
    path, s_m
        Its path and the arc length of its centre along it [m]; None / NaN if its route cannot be
        followed.
    lane_id, lane_pos_m
        Its lane and its front bumper's position on it [m] ('' / NaN where the loop does not
        place it on a lane, as the hil loop between SUMO steps).

    A loop may give ``pose`` and ``accel_mps2`` as None with a ``reader``: they are read from it
    when first asked for (the SUMO loop: only for the vehicles a listener looks at).
    """

    __slots__ = ("vehicle_id", "controlled", "_pose", "length_m", "width_m", "speed_mps",
                 "_accel", "path", "s_m", "lane_id", "lane_pos_m", "_reader")

    def __init__(self, vehicle_id: str, controlled: bool,
                 pose: tuple[float, float, float] | None, length_m: float, width_m: float,
                 speed_mps: float, accel_mps2: float | None, path: Path | None, s_m: float,
                 lane_id: str = "", lane_pos_m: float = float("nan"),
                 reader: PoseReader | None = None) -> None:
        self.vehicle_id = vehicle_id
        self.controlled = controlled
        self._pose = pose
        self.length_m = length_m
        self.width_m = width_m
        self.speed_mps = speed_mps
        self._accel = accel_mps2
        self.path = path
        self.s_m = s_m
        self.lane_id = lane_id
        self.lane_pos_m = lane_pos_m
        self._reader = reader

    @property
    def pose(self) -> tuple[float, float, float]:
        if self._pose is None:
            assert self._reader is not None
            self._pose = self._reader.pose(self.vehicle_id)
        return self._pose

    @property
    def accel_mps2(self) -> float:
        if self._accel is None:
            assert self._reader is not None
            self._accel = self._reader.acceleration(self.vehicle_id)
        return self._accel


class DecisionSample(NamedTuple):
    """One decision of a game vehicle.

    Attributes
    ----------
    vehicle_id, time_s
        Who decided, and when.
    controller, role
        Its controller's name and role ('-' for none).
    view, decision
        What the policy was given and what it chose (world units).
    accel_mps2
        The acceleration the loop then commanded [m/s^2] (world units).
    decision_us
        Wall time of the decision [us].
    step_us
        Wall time of the whole control step around it [us] (the hil loop: read, estimate, decide,
        speed loop, write); NaN where the loop has no such step.
    """

    vehicle_id: str
    time_s: float
    controller: str
    role: str
    view: EgoView
    decision: Decision
    accel_mps2: float
    decision_us: float
    step_us: float = float("nan")


class StepSnapshot(NamedTuple):
    """Everything a listener sees of one step.

    Attributes
    ----------
    time_s
        Simulation time of the states [s].
    scale
        World metres per controller metre.
    vehicles
        Every vehicle present, in the world's order.
    decisions
        The decisions taken at this step (the hil loop: since the last snapshot), in order.
    collisions
        (collider, victim, type) the simulator reported for the last step.
    speeds
        Every vehicle's speed [m/s] (a listener that needs speeds only reads them here; the
        SUMO loop builds a vehicle's sample only when a listener asks for it).
    """

    time_s: float
    scale: float
    vehicles: Mapping[str, VehicleSample]
    decisions: tuple[DecisionSample, ...]
    collisions: tuple[tuple[str, str, str], ...] = ()
    speeds: Mapping[str, float] | None = None

    def speed_of(self) -> Mapping[str, float]:
        """Every vehicle's speed [m/s]."""
        if self.speeds is not None:
            return self.speeds
        return {vid: v.speed_mps for vid, v in self.vehicles.items()}


class StepListener(Protocol):
    """What a loop calls: ``step`` after every step, ``cleanup`` once at the end."""

    def step(self, snapshot: StepSnapshot) -> bool:
        """Look at one step; return False to be removed from the loop."""
        ...

    def cleanup(self, time_s: float) -> None:
        """The run ended at ``time_s``."""
        ...


def notify(listeners: list[StepListener], snapshot: StepSnapshot) -> None:
    """Call every listener's ``step``, dropping those that return False."""
    keep = [ls for ls in listeners if ls.step(snapshot) is not False]
    listeners[:] = keep


def cleanup(listeners: Iterable[StepListener], time_s: float) -> None:
    """Call every listener's ``cleanup``."""
    for ls in listeners:
        ls.cleanup(time_s)
