"""The control policy: what a game vehicle knows -> its acceleration. One module for every stage.

Pure (no simulator, no QCar). The SUMO loop and the hil loop both describe what a game vehicle
knows as an :class:`EgoView` (in the world's units, with the scale to the controller's) and call
:meth:`PaperPolicy.decide`; neither re-implements any of the rules below.

The paper policy (``paper``), the default:

- **Partners.** Every vehicle whose path crosses the ego's ahead (an :class:`Encounter`), as long as
  neither has *cleared* that conflict point: its centre past it by half its own length plus half
  the other's width.
- **Hold.** A vehicle in conflict whose state is not known yet (the hil stage: before its first
  message arrives) caps the acceleration at 0: the most cautious choice.
- **Several partners.** The controller gets them all in one call; the paper's pairwise games take
  the most cautious (lowest) of the pairwise accelerations
  (:class:`~gt_plugin.control.controllers.NashController`).
- **Free driving.** No partner: the controller drives alone (the games' own-cost optimum).
- **Limits.** The command is clipped to the vehicle's accel / decel (its vType's).
- **Units.** States enter the controller divided by the scale and rounded to 1 nm (1 nm/s): lane
  arithmetic leaves residues of ~1e-14 m (95.8 + 5.8 - 91.6 != 10 exactly) that are not physical
  but would break the model's exact ties, such as the symmetric deadlock of the paper's case 1A.
  Crossing angles are kept inside GameParams' open range (merges are near-parallel) and rounded to
  a microradian, so one parameter set serves every step of a pair (the controller's cache).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Callable, Mapping, Protocol

from gt_plugin.control.controllers import Controller, Partner
from gt_plugin.game import VehicleState

__all__ = ["Encounter", "EgoView", "Decision", "VehiclePolicy", "PaperPolicy", "POLICIES",
           "POLICY_NAMES", "UnknownPolicyError", "make_policy", "cleared", "RESOLUTION_DIGITS"]

RESOLUTION_DIGITS = 9  # states enter the controller rounded to 1e-9 (see the module docstring)
MIN_ANGLE_RAD = 0.01
_ANGLE_DIGITS = 6


@dataclass(frozen=True)
class Encounter:
    """One vehicle whose path crosses the ego's ahead, as the ego knows it (world units).

    Attributes
    ----------
    other_id
        The other vehicle.
    ego_distance_m
        The ego's centre to the conflict point along its own path [m]; negative once past it.
    other_distance_m, other_speed_mps
        The other's centre to the same point along its path [m], and its speed [m/s]; NaN while
        ``known`` is False.
    crossing_angle_rad
        Angle between the two travel directions at the conflict point [rad].
    other_length_m, other_width_m
        The other's footprint [m].
    known
        False while the ego has no state of the other yet (hil: no message has arrived).
    """

    other_id: str
    ego_distance_m: float
    other_distance_m: float
    other_speed_mps: float
    crossing_angle_rad: float
    other_length_m: float
    other_width_m: float
    known: bool = True


@dataclass(frozen=True)
class EgoView:
    """Everything a game vehicle knows when it decides (world units).

    Attributes
    ----------
    vehicle_id
        The ego.
    speed_mps
        Its speed [m/s] (measured or estimated).
    length_m, width_m
        Its footprint [m].
    scale
        World metres per controller metre (10 for the QCar's 1/10 scale in a full-scale SUMO
        network); time is not scaled.
    max_accel_mps2, max_decel_mps2
        Its acceleration limits [m/s^2, both > 0] (its vType's accel and decel).
    encounters
        The vehicles whose paths cross its own ahead.
    """

    vehicle_id: str
    speed_mps: float
    length_m: float
    width_m: float
    scale: float
    max_accel_mps2: float = math.inf
    max_decel_mps2: float = math.inf
    encounters: tuple[Encounter, ...] = ()


@dataclass(frozen=True)
class Decision:
    """What the policy chose (world units).

    Attributes
    ----------
    accel_mps2
        The commanded acceleration [m/s^2], within the vehicle's limits.
    partners
        The vehicles it played with this step.
    held
        Capped at 0 because a vehicle in conflict was not known yet.
    nearest_m
        Its distance to the nearest conflict point it played for [m]; NaN if none.
    """

    accel_mps2: float
    partners: tuple[str, ...]
    held: bool
    nearest_m: float


class VehiclePolicy(Protocol):
    """One vehicle's policy (it may keep memory between calls)."""

    name: str

    def decide(self, view: EgoView) -> Decision:
        """The acceleration for the next step from what the vehicle knows."""
        ...


def cleared(view: EgoView, e: Encounter) -> bool:
    """Whether the ego or the other has cleared their conflict point (no game left between them)."""
    return (e.ego_distance_m < -(view.length_m + e.other_width_m) / 2
            or e.other_distance_m < -(e.other_length_m + view.width_m) / 2)


def _to_controller(x: float, scale: float) -> float:
    return round(x / scale, RESOLUTION_DIGITS)


def _angle(angle_rad: float) -> float:
    return round(min(max(angle_rad, MIN_ANGLE_RAD), math.pi - MIN_ANGLE_RAD), _ANGLE_DIGITS)


class PaperPolicy:
    """The paper's rules, as the module docstring lists them."""

    name = "paper"

    def __init__(self, controller: Controller) -> None:
        self.controller = controller

    def decide(self, view: EgoView) -> Decision:
        k = view.scale
        partners: list[Partner] = []
        held = False
        nearest = math.inf
        for e in view.encounters:
            if not e.known:
                held = True
                continue
            if cleared(view, e):
                continue
            partners.append(Partner(_to_controller(e.ego_distance_m, k),
                                    VehicleState(_to_controller(e.other_distance_m, k),
                                                 _to_controller(e.other_speed_mps, k)),
                                    _angle(e.crossing_angle_rad), e.other_id))
            nearest = min(nearest, e.ego_distance_m)
        speed = _to_controller(view.speed_mps, k)
        if partners:
            accel = self.controller.decide(VehicleState(_to_controller(nearest, k), speed),
                                           partners)
        elif held:
            accel = 0.0
        else:
            accel = self.controller.decide(VehicleState(0.0, speed), ())
        if held:
            accel = min(accel, 0.0)
        command = min(max(accel * k, -view.max_decel_mps2), view.max_accel_mps2)
        return Decision(command, tuple(p.vehicle_id for p in partners), held,
                        nearest if partners else math.nan)


class UnknownPolicyError(KeyError):
    """A policy name that is not in the table; the message lists the known ones."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


POLICIES: Mapping[str, Callable[[Controller], VehiclePolicy]] = MappingProxyType({
    "paper": PaperPolicy,
})
POLICY_NAMES: tuple[str, ...] = tuple(POLICIES)


def make_policy(name: str, controller: Controller) -> VehiclePolicy:
    """A fresh policy ``name`` for one vehicle driving with ``controller``.

    Raises
    ------
    UnknownPolicyError
        Naming the known policies.
    """
    make = POLICIES.get(name)
    if make is None:
        raise UnknownPolicyError(f"policy {name!r} is not one of {', '.join(POLICY_NAMES)}")
    return make(controller)
