"""What decides a vehicle's acceleration each step: a game controller or a scripted obstacle.

Pure. Every controller answers ``decide(me, other) -> accel_mps2`` with itself as ego
(decentralised, as the paper deploys it). Scripted obstacles ignore ``other``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from gt_plugin.game import GameParams, VehicleState, nash_action, stackelberg_action

__all__ = [
    "Controller",
    "NashController",
    "StackelbergController",
    "ConstantSpeed",
    "FastThenBrake",
    "CONTROLLER_NAMES",
    "ROLE_NAMES",
]

CONTROLLER_NAMES = ("nash", "stackelberg", "constant_speed", "fast_then_brake")
ROLE_NAMES = ("leader", "follower")


class Controller(Protocol):
    """A per-vehicle decision rule."""

    name: str
    is_game: bool

    def decide(self, me: VehicleState, other: VehicleState) -> float:
        """Return this vehicle's acceleration [m/s^2] for the next step."""
        ...


@dataclass(frozen=True)
class NashController:
    """Algorithm 1 with this vehicle as ego."""

    params: GameParams
    name: str = "nash"
    is_game: bool = True

    def decide(self, me: VehicleState, other: VehicleState) -> float:
        return nash_action(me, other, self.params)


@dataclass(frozen=True)
class StackelbergController:
    """Algorithm 2 with this vehicle as ego, in its assigned role."""

    params: GameParams
    is_leader: bool
    name: str = "stackelberg"
    is_game: bool = True

    @property
    def role(self) -> str:
        return "leader" if self.is_leader else "follower"

    def decide(self, me: VehicleState, other: VehicleState) -> float:
        return stackelberg_action(me, other, self.params, self.is_leader)


@dataclass(frozen=True)
class ConstantSpeed:
    """A non-cooperative obstacle that holds its initial speed and ignores everyone."""

    name: str = "constant_speed"
    is_game: bool = False

    def decide(self, me: VehicleState, other: VehicleState) -> float:
        return 0.0


@dataclass(frozen=True)
class FastThenBrake:
    """A non-cooperative obstacle: cruise at its initial speed, then brake once close.

    Attributes
    ----------
    brake_distance_m
        It starts braking when its distance to the conflict point is at most this [m].
    decel_mps2
        Braking deceleration [m/s^2], > 0.
    final_speed_mps
        Speed it brakes down to and then holds [m/s]; 0 is a full stop that lasts.
    dt_s
        Its control period [s], so that it lands exactly on ``final_speed_mps``.
    """

    brake_distance_m: float
    decel_mps2: float
    final_speed_mps: float = 0.0
    dt_s: float = 0.1
    name: str = "fast_then_brake"
    is_game: bool = False

    def __post_init__(self) -> None:
        if not self.decel_mps2 > 0:
            raise ValueError(f"decel_mps2 must be > 0, got {self.decel_mps2!r}")
        if not self.final_speed_mps >= 0:
            raise ValueError(f"final_speed_mps must be >= 0, got {self.final_speed_mps!r}")

    def decide(self, me: VehicleState, other: VehicleState) -> float:
        if me.distance_m > self.brake_distance_m or me.speed_mps <= self.final_speed_mps:
            return 0.0
        return max(-self.decel_mps2, (self.final_speed_mps - me.speed_mps) / self.dt_s)
