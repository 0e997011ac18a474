"""What decides a vehicle's acceleration: a game controller or a scripted obstacle.

Pure. Every controller answers ``decide(me, partners, mutual, ego_id) -> accel_mps2`` with itself
as ego (decentralised, as the paper deploys it). ``me`` is the ego's own state (its distance to its
nearest conflict point, and its speed); each :class:`Partner` carries the other vehicle's state,
the ego's own distance to *that pair's* conflict point and the pair's geometry; ``mutual`` lists
the conflicts between two partners. Scripted obstacles ignore their partners.

One partner: the paper's two-player game (Algorithms 1 and 2, bit for bit). Several: one game with
all of them (:mod:`gt_plugin.game.nplayer`), the players ordered by vehicle id so that every
vehicle of a group sets up the same game; beyond ``MAX_PLAYERS`` the nearest partners play and each
further one is held to the paper's pairwise game, the most cautious action winning.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import NamedTuple, Protocol, Sequence

from gt_plugin.game import (GameParams, PairConflict, VehicleState, free_action, nash_action,
                            solve_nash_n, solve_stackelberg_n, stackelberg_action)

__all__ = [
    "Partner",
    "Mutual",
    "MAX_PLAYERS",
    "Controller",
    "NashController",
    "StackelbergController",
    "ConstantSpeed",
    "FastThenBrake",
]


class Partner(NamedTuple):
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
    d_safe_m
        This pair's safety distance [m]; None: the game's.
    ego_leads
        Whether the ego has right of way over it (for a Stackelberg ego of role ``auto``); None:
        not known.
    """

    ego_distance_m: float
    state: VehicleState
    crossing_angle_rad: float
    vehicle_id: str = ""
    d_safe_m: float | None = None
    ego_leads: bool | None = None


class Mutual(NamedTuple):
    """A conflict between two partners (indices into the partner list), in their own distances."""

    a: int
    b: int
    d_a_m: float
    d_b_m: float
    crossing_angle_rad: float
    d_safe_m: float | None = None


MAX_PLAYERS = 8  # the ego and its seven nearest partners play one game; further ones pairwise


class Controller(Protocol):
    """A per-vehicle decision rule.

    Attributes
    ----------
    name
        Its name in the registry.
    is_game
        A game player (decides from the others' states) rather than a scripted obstacle.
    params
        Its game parameters (None for a scripted obstacle).
    role
        Its Stackelberg role (``leader``, ``follower``, ``auto``), '' for none.
    """

    name: str
    is_game: bool

    @property
    def params(self) -> GameParams | None: ...

    @property
    def role(self) -> str: ...

    def with_params(self, params: GameParams) -> "Controller":
        """The same controller with other parameters (e.g. the world's desired speed)."""
        ...

    def decide(self, me: VehicleState, partners: Sequence[Partner],
               mutual: Sequence[Mutual] = (), ego_id: str = "") -> float:
        """This vehicle's acceleration [m/s^2] for the next step.

        With no partner a game controller drives alone (its own-cost optimum).
        """
        ...


@dataclass(frozen=True)
class _Game:
    """What the two game controllers share: parameters per pair, the two- and many-player paths."""

    params: GameParams
    # GameParams per (crossing angle, safety distance): one frozen copy per pair geometry seen,
    # so its kernel scalars are built once (compare=False: a cache, not the controller's identity)
    _by_pair: dict[tuple[float, float | None], GameParams] = field(
        default_factory=dict, init=False, compare=False, repr=False)

    @property
    def role(self) -> str:
        return ""

    def with_params(self, params: GameParams) -> "_Game":
        return replace(self, params=params)

    def params_at(self, angle_rad: float, d_safe_m: float | None = None) -> GameParams:
        """The game's parameters for a pair's crossing angle (and safety distance)."""
        p = self.params
        if angle_rad == p.crossing_angle_rad and (d_safe_m is None or d_safe_m == p.d_safe_m):
            return p
        key = (angle_rad, d_safe_m)
        q = self._by_pair.get(key)
        if q is None:
            over: dict[str, float] = {"crossing_angle_rad": angle_rad}
            if d_safe_m is not None:
                over["d_safe_m"] = d_safe_m
            q = p.with_overrides(**over)
            self._by_pair[key] = q
        return q

    def pair(self, me: VehicleState, p: Partner, ego_id: str) -> float:
        """The two-player game with one partner."""
        raise NotImplementedError

    def many(self, me: VehicleState, partners: Sequence[Partner], mutual: Sequence[Mutual],
             ego_id: str) -> float:
        """The one game with every partner."""
        raise NotImplementedError

    def decide(self, me: VehicleState, partners: Sequence[Partner],
               mutual: Sequence[Mutual] = (), ego_id: str = "") -> float:
        if not partners:
            return free_action(me, self.params)
        if len(partners) == 1:
            return self.pair(me, partners[0], ego_id)
        if len(partners) < MAX_PLAYERS:
            return self.many(me, partners, mutual, ego_id)
        near = sorted(range(len(partners)), key=lambda k: (partners[k].ego_distance_m, k))
        keep = sorted(near[:MAX_PLAYERS - 1])
        index = {old: new for new, old in enumerate(keep)}
        sub = [partners[k] for k in keep]
        sub_mutual = [Mutual(index[m.a], index[m.b], m.d_a_m, m.d_b_m, m.crossing_angle_rad,
                             m.d_safe_m) for m in mutual if m.a in index and m.b in index]
        accel = self.many(me, sub, sub_mutual, ego_id)
        for k in near[MAX_PLAYERS - 1:]:
            accel = min(accel, self.pair(me, partners[k], ego_id))
        return accel

    def _game(self, me: VehicleState, partners: Sequence[Partner], mutual: Sequence[Mutual],
              ego_id: str) -> tuple[list[float], list[PairConflict], list[int]]:
        """Speeds and conflicts of the many-player game, players ordered by vehicle id."""
        order = sorted(range(len(partners)), key=lambda k: (partners[k].vehicle_id, k))
        slot = {k: n + 1 for n, k in enumerate(order)}
        speeds = [me.speed_mps] + [partners[k].state.speed_mps for k in order]
        conflicts = [PairConflict(0, slot[k], partners[k].ego_distance_m,
                                  partners[k].state.distance_m, partners[k].crossing_angle_rad,
                                  partners[k].d_safe_m) for k in order]
        for m in mutual:
            conflicts.append(PairConflict(slot[m.a], slot[m.b], m.d_a_m, m.d_b_m,
                                          m.crossing_angle_rad, m.d_safe_m))
        return speeds, conflicts, order


@dataclass(frozen=True)
class NashController(_Game):
    """Algorithm 1 with this vehicle as ego; with several partners, the N-player potential game."""

    name: str = "nash"
    is_game: bool = True

    def pair(self, me: VehicleState, p: Partner, ego_id: str) -> float:
        return nash_action(VehicleState(p.ego_distance_m, me.speed_mps), p.state,
                           self.params_at(p.crossing_angle_rad, p.d_safe_m))

    def many(self, me: VehicleState, partners: Sequence[Partner], mutual: Sequence[Mutual],
             ego_id: str) -> float:
        speeds, conflicts, _ = self._game(me, partners, mutual, ego_id)
        return solve_nash_n(speeds, conflicts, self.params).ego_accel_mps2


@dataclass(frozen=True)
class StackelbergController(_Game):
    """Algorithm 2 with this vehicle as ego, in its role; with several partners, the hierarchy of
    :mod:`gt_plugin.game.nplayer` (the ego's level against everyone else's).

    Role ``auto`` (``auto=True``): the ego leads a partner when it has right of way over it
    (SUMO's major link against a minor one), or, with equal rights or none known, when its
    vehicle id sorts first: two ``auto`` vehicles always see complementary roles. With several
    partners it leads only if it leads each of them.
    """

    is_leader: bool = True
    auto: bool = False
    name: str = "stackelberg"
    is_game: bool = True

    @property
    def role(self) -> str:
        return "auto" if self.auto else ("leader" if self.is_leader else "follower")

    def _leads(self, p: Partner, ego_id: str) -> bool:
        if not self.auto:
            return self.is_leader
        if p.ego_leads is not None:
            return p.ego_leads
        return ego_id < p.vehicle_id

    def pair(self, me: VehicleState, p: Partner, ego_id: str) -> float:
        return stackelberg_action(VehicleState(p.ego_distance_m, me.speed_mps), p.state,
                                  self.params_at(p.crossing_angle_rad, p.d_safe_m),
                                  self._leads(p, ego_id))

    def many(self, me: VehicleState, partners: Sequence[Partner], mutual: Sequence[Mutual],
             ego_id: str) -> float:
        speeds, conflicts, _ = self._game(me, partners, mutual, ego_id)
        leads = all(self._leads(p, ego_id) for p in partners)
        return solve_stackelberg_n(speeds, conflicts, self.params, leads).ego_accel_mps2


class _Scripted:
    """What the scripted obstacles share: no game parameters, no role."""

    params: GameParams | None = None
    role: str = ""

    def with_params(self, params: GameParams) -> "_Scripted":
        return self  # it plays no game: nothing to change


@dataclass(frozen=True)
class ConstantSpeed(_Scripted):
    """A non-cooperative obstacle that holds its initial speed and ignores everyone."""

    name: str = "constant_speed"
    is_game: bool = False

    def decide(self, me: VehicleState, partners: Sequence[Partner],
               mutual: Sequence[Mutual] = (), ego_id: str = "") -> float:
        return 0.0


@dataclass(frozen=True)
class FastThenBrake(_Scripted):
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

    def decide(self, me: VehicleState, partners: Sequence[Partner],
               mutual: Sequence[Mutual] = (), ego_id: str = "") -> float:
        if me.distance_m > self.brake_distance_m or me.speed_mps <= self.final_speed_mps:
            return 0.0
        return max(-self.decel_mps2, (self.final_speed_mps - me.speed_mps) / self.dt_s)
