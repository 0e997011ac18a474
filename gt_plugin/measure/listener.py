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


class VehicleSample(NamedTuple):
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
    """

    vehicle_id: str
    controlled: bool
    pose: tuple[float, float, float]
    length_m: float
    width_m: float
    speed_mps: float
    accel_mps2: float
    path: Path | None
    s_m: float
    lane_id: str = ""
    lane_pos_m: float = float("nan")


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
    """

    time_s: float
    scale: float
    vehicles: Mapping[str, VehicleSample]
    decisions: tuple[DecisionSample, ...]
    collisions: tuple[tuple[str, str, str], ...] = ()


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
