"""What decides a vehicle's acceleration: a game controller or a scripted obstacle.

Pure. Every controller answers ``decide(me, partners) -> accel_mps2`` with itself as ego
(decentralised, as the paper deploys it). ``me`` is the ego's own state (its distance to its nearest
conflict point, and its speed); each :class:`Partner` carries the other vehicle's state, the ego's
own distance to *that pair's* conflict point and the pair's crossing angle, so one call can hold
several games at once. Scripted obstacles ignore their partners.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, Sequence

from gt_plugin.game import GameParams, VehicleState, free_action, nash_action, stackelberg_action

__all__ = [
    "Partner",
    "Controller",
    "NashController",
    "StackelbergController",
    "ConstantSpeed",
    "FastThenBrake",
]


@dataclass(frozen=True)
class Partner:
    """Another player as the ego's controller sees it (controller units).

    Attributes
    ----------
    ego_distance_m
        The ego's distance to this pair's conflict point along its own path [m].
    state
        The partner's distance to the same point along its path [m] and its speed [m/s].
    crossing_angle_rad
        Angle between the two paths at the conflict point [rad].
    vehicle_id
        Who it is ('' where nobody needs to know, as in the ideal stage).
    """

    ego_distance_m: float
    state: VehicleState
    crossing_angle_rad: float
    vehicle_id: str = ""


class Controller(Protocol):
    """A per-vehicle decision rule."""

    name: str
    is_game: bool

    def decide(self, me: VehicleState, partners: Sequence[Partner]) -> float:
        """This vehicle's acceleration [m/s^2] for the next step.

        With no partner a game controller drives alone (its own-cost optimum).
        """
        ...


@dataclass(frozen=True)
class _PairwiseGame:
    """A two-player game held with each partner in turn; several games give the most cautious
    (lowest) acceleration. The paper solves pairs only; a many-player controller replaces this
    combination rather than adding to it."""

    params: GameParams
    # GameParams per crossing angle: one frozen copy per angle seen, so each pair's kernel
    # scalars are built once (compare=False: a cache, not part of the controller's identity).
    _by_angle: dict[float, GameParams] = field(default_factory=dict, init=False, compare=False,
                                               repr=False)

    def params_at(self, angle_rad: float) -> GameParams:
        """The game's parameters at a pair's crossing angle."""
        if angle_rad == self.params.crossing_angle_rad:
            return self.params
        p = self._by_angle.get(angle_rad)
        if p is None:
            p = self.params.with_overrides(crossing_angle_rad=angle_rad)
            self._by_angle[angle_rad] = p
        return p

    def pair(self, me: VehicleState, other: VehicleState, params: GameParams) -> float:
        raise NotImplementedError

    def decide(self, me: VehicleState, partners: Sequence[Partner]) -> float:
        if not partners:
            return free_action(me, self.params)
        accel = math.inf
        for p in partners:
            ego = VehicleState(p.ego_distance_m, me.speed_mps)
            accel = min(accel, self.pair(ego, p.state, self.params_at(p.crossing_angle_rad)))
        return accel


@dataclass(frozen=True)
class NashController(_PairwiseGame):
    """Algorithm 1 with this vehicle as ego."""

    name: str = "nash"
    is_game: bool = True

    def pair(self, me: VehicleState, other: VehicleState, params: GameParams) -> float:
        return nash_action(me, other, params)


@dataclass(frozen=True)
class StackelbergController(_PairwiseGame):
    """Algorithm 2 with this vehicle as ego, in its assigned role."""

    is_leader: bool = True
    name: str = "stackelberg"
    is_game: bool = True

    @property
    def role(self) -> str:
        return "leader" if self.is_leader else "follower"

    def pair(self, me: VehicleState, other: VehicleState, params: GameParams) -> float:
        return stackelberg_action(me, other, params, self.is_leader)


@dataclass(frozen=True)
class ConstantSpeed:
    """A non-cooperative obstacle that holds its initial speed and ignores everyone."""

    name: str = "constant_speed"
    is_game: bool = False

    def decide(self, me: VehicleState, partners: Sequence[Partner]) -> float:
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

    def decide(self, me: VehicleState, partners: Sequence[Partner]) -> float:
        if me.distance_m > self.brake_distance_m or me.speed_mps <= self.final_speed_mps:
            return 0.0
        return max(-self.decel_mps2, (self.final_speed_mps - me.speed_mps) / self.dt_s)
