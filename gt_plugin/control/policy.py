"""The control policy: what a game vehicle knows -> its acceleration. One module for every stage.

Pure (no simulator, no QCar). The SUMO loop and the hil loop both describe what a game vehicle
knows as an :class:`EgoView` (in the world's units, with the scale to the controller's) and call
``policy.decide(view)``; neither re-implements any of the rules below.

The paper policy (``paper``), the default:

- **Partners.** Every vehicle whose path crosses the ego's ahead (an :class:`Encounter`), unless
  - either has *cleared* that conflict point (its centre past it by half its own length plus half
    the other's width);
  - it is out of reach: one of the two cannot come within the collision term's range of the point
    over the horizon (``d - R > d_safe + 23/beta``, ``R`` the farthest the model lets it advance
    with the largest candidate action), so every joint action costs the same: no game;
  - a signal settles it: the other has red at its light and has not entered the junction, or the
    ego has (SUMO stops it there; it plays no game across its own red light).
- **Hold.** A vehicle in conflict whose state is not known yet (the hil stage: before its first
  message arrives) caps the acceleration at 0: the most cautious choice.
- **One game.** The controller gets every partner, and the conflicts among the partners, in one
  call (:mod:`gt_plugin.control.controllers`): with one partner the paper's two-player game, with
  more one game of them all.
- **Free driving.** No partner: the controller drives alone (the games' own-cost optimum).
- **Lanes.** SUMO's safe speed keeps a game vehicle behind the vehicle ahead on its lane; one that
  has just left the same approach lane on another link is followed here, until the two links have
  separated (``EgoView.diverging_gap_m``): the vehicle stops short of its rear if it can.
- **Limits.** The command is clipped to the vehicle's accel / decel (its vType's).
- **Units.** States enter the controller divided by the scale and rounded to 1 nm (1 nm/s): lane
  arithmetic leaves residues of ~1e-14 m (95.8 + 5.8 - 91.6 != 10 exactly) that are not physical
  but would break the model's exact ties, such as the symmetric deadlock of the paper's case 1A.
  Crossing angles are kept inside GameParams' open range (merges are near-parallel) and rounded to
  a microradian, so one parameter set serves every step of a pair (the controller's cache).

Options of a vehicle's policy (:class:`PolicyOptions`, from its parameter set): the safety distance
of each pair from both footprints, and the desired speed from the world (``EgoView.v_desired_mps``).

The ``safe`` policy (:mod:`gt_plugin.control.safe`) adds deadlock breaking on top.
"""

from __future__ import annotations

import math
import dataclasses
from dataclasses import dataclass
from typing import NamedTuple, Protocol

from gt_plugin.control.controllers import Controller, Mutual, Partner
from gt_plugin.game import GameParams, VehicleState

__all__ = ["Encounter", "MutualEncounter", "Uncertainty", "EXACT", "EgoView", "Decision", "PolicyOptions",
           "VehiclePolicy", "PaperPolicy", "cleared", "reach_m", "RESOLUTION_DIGITS",
           "RED_STATES", "REST_SPEED_MPS", "follow_m"]

RESOLUTION_DIGITS = 9  # states enter the controller rounded to 1e-9 (see the module docstring)
MIN_ANGLE_RAD = 0.01
_ANGLE_DIGITS = 6
RED_STATES = frozenset("ru")  # SUMO link states that stop a vehicle at its light (red, red-yellow)
REST_SPEED_MPS = 0.1  # world units: below this a vehicle stands still (SUMO's "halting" speed)


class Encounter(NamedTuple):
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
    ego_major, other_major
        Whether each one's link through the junction has priority in SUMO (None: not known).
    ego_signal, other_signal
        Each one's link state at a traffic light ('' where no light controls it).
    ego_inside, other_inside
        Each one has entered the junction.
    other_is_game
        The other decides with a game controller too (False: the world drives it, e.g. one of
        SUMO's own vehicles or a scripted obstacle).
    other_keeps_rules
        The world drives it and it gives way by the world's right of way (SUMO's own drivers do;
        a vehicle told to ignore its foes does not).
    other_role, other_policy
        A game vehicle's Stackelberg role (``leader``, ``follower``, ``auto``; '' for none or not
        known) and its policy's name ('' if not known): declared once, as a QCar 2 would send it
        over the link with its first message.
    ego_band_m, other_band_m
        (before, after) the conflict point along each path over which the two lanes' centrelines
        are close (the network's own shapes; None: straight lines, as on the ideal stage).
    """

    other_id: str
    ego_distance_m: float
    other_distance_m: float
    other_speed_mps: float
    crossing_angle_rad: float
    other_length_m: float
    other_width_m: float
    known: bool = True
    ego_major: bool | None = None
    other_major: bool | None = None
    ego_signal: str = ""
    other_signal: str = ""
    other_inside: bool = False
    other_is_game: bool = True
    ego_inside: bool = False
    other_keeps_rules: bool = False
    other_role: str = ""
    other_policy: str = ""
    ego_band_m: tuple[float, float] | None = None
    other_band_m: tuple[float, float] | None = None


class MutualEncounter(NamedTuple):
    """A conflict between two of the ego's encounters (world units): where two others meet."""

    a_id: str
    b_id: str
    a_distance_m: float
    b_distance_m: float
    crossing_angle_rad: float


class Uncertainty(NamedTuple):
    """What a vehicle does not know of the states in its view, as bounds (world units).

    Attributes
    ----------
    own_position_m, own_speed_mps
        Bounds on the error of its own position along its path and of its speed.
    other_position_m, other_speed_mps
        Bounds on the error of the other vehicles' reported positions and speeds.
    latency_s
        Age of the other vehicles' reports.
    """

    own_position_m: float = 0.0
    own_speed_mps: float = 0.0
    other_position_m: float = 0.0
    other_speed_mps: float = 0.0
    latency_s: float = 0.0


EXACT = Uncertainty()  # the SUMO and ideal stages: every state is known exactly


class EgoView(NamedTuple):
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
    mutual
        Conflicts between two of those vehicles.
    time_s
        When it decides [s] (NaN where nobody needs it).
    v_desired_mps
        Its desired speed from the world [m/s] (the lane's limit times its speed factor), for a
        vehicle whose parameter set asks for it; None: the game's own.
    junction_ahead_m
        Its centre's distance to the start of the next junction it has not entered [m] (inf: none
        within reach).
    exit_room_m
        The free length beyond that junction's exit before the vehicle ahead [m] (inf: no vehicle
        ahead within sight).
    diverging_gap_m
        The gap from its front to the rear of a vehicle that left its approach lane ahead of it on
        another link and is still in its way (the two links have not separated yet) [m]; inf if
        none. SUMO's car-following does not see such a vehicle under speed mode 55.
    uncertainty
        Bounds on what it does not know (the hil stage's sensing); exact elsewhere. The paper
        policy ignores it; ``safe`` accounts for it.
    brake_delay_s, brake_decel_mps2
        How its drivetrain carries out full braking: it stops within ``v * brake_delay_s +
        v**2 / (2 * brake_decel_mps2)`` (the hil stage measures its QCar's); 0 and inf where the
        command is carried out as given (SUMO). The paper policy ignores them.
    """

    vehicle_id: str
    speed_mps: float
    length_m: float
    width_m: float
    scale: float
    max_accel_mps2: float = math.inf
    max_decel_mps2: float = math.inf
    encounters: tuple[Encounter, ...] = ()
    mutual: tuple[MutualEncounter, ...] = ()
    time_s: float = math.nan
    v_desired_mps: float | None = None
    junction_ahead_m: float = math.inf
    exit_room_m: float = math.inf
    diverging_gap_m: float = math.inf
    uncertainty: Uncertainty = EXACT
    brake_delay_s: float = 0.0
    brake_decel_mps2: float = math.inf


class Decision(NamedTuple):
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
    note
        What a policy beyond the paper's did ('' for nothing), e.g. ``priority``.
    """

    accel_mps2: float
    partners: tuple[str, ...]
    held: bool
    nearest_m: float
    note: str = ""


@dataclass(frozen=True)
class PolicyOptions:
    """A vehicle's policy options (from its parameter set).

    Attributes
    ----------
    d_safe_margin_m
        None: every pair uses the game's ``d_safe_m``. A number [controller m]: each pair's safety
        distance is this margin plus the centre distance at which the two footprints touch when
        they cross at right angles, ``hypot((L_ego + W_other) / 2, (L_other + W_ego) / 2)``.
    """

    d_safe_margin_m: float | None = None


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


def signal_separates(e: Encounter) -> bool:
    """Whether a red (or red-yellow) light keeps the pair apart: either one faces it and has not
    entered the junction yet."""
    return (e.other_signal in RED_STATES and not e.other_inside) or \
        (e.ego_signal in RED_STATES and not e.ego_inside)


def reach_m(speed_mps: float, params: GameParams) -> float:
    """The farthest the model lets a vehicle advance over the horizon [m, controller units]: every
    step ``v <- v + a_max dt`` with the largest candidate action, ``d <- d - v dt``."""
    t, dt = params.horizon_steps, params.dt_s
    a = max(params.actions_mps2[-1], 0.0)
    return speed_mps * t * dt + a * dt * dt * t * (t + 1) / 2


def follow_m(view: EgoView, gap_m: float) -> float:
    """The acceleration that stops the ego within ``gap_m`` less a metre [world m/s^2] (its full
    deceleration if it cannot any more)."""
    room = gap_m - 1.0
    v = view.speed_mps
    if room <= 0:
        return 0.0 if v <= 0 else -view.max_decel_mps2
    return max(-v * v / (2 * room), -view.max_decel_mps2)


def _to_controller(x: float, scale: float) -> float:
    return round(x / scale, RESOLUTION_DIGITS)


def _angle(angle_rad: float) -> float:
    return round(min(max(angle_rad, MIN_ANGLE_RAD), math.pi - MIN_ANGLE_RAD), _ANGLE_DIGITS)


def _ego_leads(view: EgoView, e: Encounter) -> bool | None:
    if e.ego_major is None or e.other_major is None:
        return None
    if e.ego_major != e.other_major:
        return e.ego_major
    return view.vehicle_id < e.other_id


class PaperPolicy:
    """The paper's rules, as the module docstring lists them."""

    name = "paper"

    def __init__(self, controller: Controller, options: PolicyOptions = PolicyOptions()) -> None:
        self.controller = controller
        self.options = options
        self._params: GameParams | None = getattr(controller, "params", None)
        self._by_speed: dict[float, Controller] = {}
        # free driving depends on the (rounded) speed and desired speed only: remembered, as a
        # cruising vehicle asks the same question step after step
        self._free_memo: dict[tuple[float, float | None], float] = {}

    def _controller_for(self, v_desired: float | None) -> Controller:
        """The controller at the world's desired speed (one per value seen)."""
        if v_desired is None or self._params is None:
            return self.controller
        c = self._by_speed.get(v_desired)
        if c is None:
            c = dataclasses.replace(self.controller,  # type: ignore[type-var]
                                    params=self._params.with_overrides(v_desired_mps=v_desired))
            self._by_speed[v_desired] = c
        return c

    def _d_safe(self, view: EgoView, e: Encounter) -> float | None:
        margin = self.options.d_safe_margin_m
        if margin is None:
            return None
        k = view.scale
        return round(margin + math.hypot((view.length_m + e.other_width_m) / 2,
                                         (e.other_length_m + view.width_m) / 2) / k,
                     RESOLUTION_DIGITS)

    def ignores(self, view: EgoView, e: Encounter) -> bool:
        """Whether an encounter is left out of the game beyond the paper's rules (none here)."""
        return False

    def game_encounter(self, view: EgoView, e: Encounter) -> Encounter:
        """The encounter as the game is given it (the paper: as observed)."""
        return e

    def partners(self, view: EgoView,
                 skip: frozenset[str] = frozenset()) -> tuple[list[Partner], bool, float]:
        """The ego's partners this step (controller units), whether it must hold, and its distance
        to the nearest conflict point it plays for [world m] (inf if none)."""
        k = view.scale
        p = self._params
        partners: list[Partner] = []
        held = False
        nearest = math.inf
        reach_me = reach_m(view.speed_mps / k, p) if p is not None else math.inf
        for e in view.encounters:
            if e.other_id in skip:
                continue
            if not e.known:
                held = True
                continue
            if cleared(view, e):
                continue
            if signal_separates(e):
                continue
            if self.ignores(view, e):
                continue
            e = self.game_encounter(view, e)
            d_safe = self._d_safe(view, e)
            d_me = _to_controller(e.ego_distance_m, k)
            d_other = _to_controller(e.other_distance_m, k)
            v_other = _to_controller(e.other_speed_mps, k)
            if p is not None:
                far = (p.d_safe_m if d_safe is None else d_safe) + 23.0 / p.beta
                if d_me - reach_me > far or d_other - reach_m(v_other, p) > far:
                    continue  # out of reach: the collision term is exactly 0 for every action
            partners.append(Partner(d_me, VehicleState(d_other, v_other),
                                    _angle(e.crossing_angle_rad), e.other_id, d_safe,
                                    _ego_leads(view, e)))
            nearest = min(nearest, e.ego_distance_m)
        return partners, held, nearest

    def play(self, view: EgoView, partners: list[Partner], held: bool,
             nearest: float, note: str = "") -> Decision:
        """Solve the game with these partners and command the result."""
        k = view.scale
        speed = _to_controller(view.speed_mps, k)
        v_des = None if view.v_desired_mps is None else _to_controller(view.v_desired_mps, k)
        ctrl = self._controller_for(v_des)
        if partners:
            accel = ctrl.decide(VehicleState(_to_controller(nearest, k), speed), partners,
                                self._mutual(view, partners), view.vehicle_id)
        elif held:
            accel = 0.0
        else:
            accel = ctrl.decide(VehicleState(0.0, speed), ())
        if held:
            accel = min(accel, 0.0)
        command = min(max(accel * k, -view.max_decel_mps2), view.max_accel_mps2)
        if view.diverging_gap_m < math.inf:
            command = min(command, follow_m(view, view.diverging_gap_m))
        return Decision(command, tuple(q.vehicle_id for q in partners), held,
                        nearest if partners else math.nan, note)

    def _mutual(self, view: EgoView, partners: list[Partner]) -> tuple[Mutual, ...]:
        if len(partners) < 2 or not view.mutual:
            return ()
        index = {q.vehicle_id: n for n, q in enumerate(partners)}
        out = []
        k = view.scale
        for m in view.mutual:
            a, b = index.get(m.a_id), index.get(m.b_id)
            if a is None or b is None:
                continue
            out.append(Mutual(a, b, _to_controller(m.a_distance_m, k),
                              _to_controller(m.b_distance_m, k), _angle(m.crossing_angle_rad),
                              partners[a].d_safe_m))
        return tuple(out)

    def decide(self, view: EgoView) -> Decision:
        if not view.encounters and view.diverging_gap_m == math.inf:
            return self.free(view)
        partners, held, nearest = self.partners(view)
        return self.play(view, partners, held, nearest)

    def free(self, view: EgoView, note: str = "") -> Decision:
        """Driving alone: what :meth:`play` returns with no partner, remembered by speed."""
        k = view.scale
        speed = _to_controller(view.speed_mps, k)
        v_des = None if view.v_desired_mps is None else _to_controller(view.v_desired_mps, k)
        key = (speed, v_des)
        accel = self._free_memo.get(key)
        if accel is None:
            if len(self._free_memo) > 4096:
                self._free_memo.clear()
            accel = self._controller_for(v_des).decide(VehicleState(0.0, speed), ())
            self._free_memo[key] = accel
        command = min(max(accel * k, -view.max_decel_mps2), view.max_accel_mps2)
        return Decision(command, (), False, math.nan, note)
