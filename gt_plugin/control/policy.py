"""The control policy: what a game vehicle knows -> its acceleration, as an ordered chain of rules.

Pure (no simulator, no QCar). Every stage describes what a game vehicle knows as an
:class:`~gt_plugin.control.views.EgoView` (world units, with the scale to the controller's) and
calls ``policy.decide(view)``. A policy is an ordered tuple of small rules (:class:`Rule`); each
reads the view and passes one value along, a :class:`Draft`: the encounters on their way into
the game (each with its status), whether the vehicle is held, then the command. A rule narrows
the partners, sets the command, or caps it; none reaches into another's insides. A rule that
remembers (deadlock timers, who goes first, caches) declares its memory as a field of its own.

The paper policy (``paper``), the default, is :data:`PAPER_RULES` in this order:

- :class:`SelectPartners`: every vehicle whose path crosses the ego's ahead (an ``Encounter``),
  unless its state is not known yet (the hil stage, before its first message: the vehicle is then
  *held*, its acceleration capped at 0), either has *cleared* the conflict point (its centre past
  it by half its own length plus half the other's width), or a signal settles it (the other has
  red at its light and has not entered the junction, or the ego has: SUMO stops it there);
  each pair's safety distance from both footprints where the parameter set asks for it;
- :class:`WithinReach`: a vehicle that cannot come within the collision term's range of the
  point over the horizon (``d - reach > GameParams.collision_range_m``) is no partner: every joint
  action costs the same;
- :class:`PlayGame`: the controller gets every partner, and the conflicts among the partners, in
  one call (:mod:`gt_plugin.control.controllers`): one partner, the paper's two-player game; more,
  one game of them all; none, it drives alone (the games' own-cost optimum);
- :class:`Hold`: a held vehicle accelerates at most 0;
- :class:`Limits`: the command is clipped to the vehicle's accel / decel (its vType's);
- :class:`FollowDiverging`: SUMO's safe speed keeps a vehicle behind the one ahead on its lane; one
  that has just left the same approach lane on another link is followed here until the two links
  separate (``EgoView.diverging_gap_m``): the vehicle stops short of its rear if it can.

Units: states enter the controller divided by the scale and rounded to 1 nm (1 nm/s): lane
arithmetic leaves residues of ~1e-14 m (95.8 + 5.8 - 91.6 != 10 exactly) that are not physical but
would break the model's exact ties, such as the symmetric deadlock of the paper's case 1A.
Crossing angles are kept inside GameParams' open range (merges are near-parallel) and rounded to a
microradian, so one parameter set serves every step of a pair (the controller's cache).

The ``safe`` policy (:mod:`gt_plugin.control.safe`) is these rules with its own inserted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Protocol

from gt_plugin.control.controllers import Controller, Mutual, Partner
from gt_plugin.control.kinematics import stop_accel_mps2
from gt_plugin.control.views import (Decision, EgoView, Encounter, cleared, signal_separates)
from gt_plugin.game import GameParams, VehicleState

__all__ = ["RESOLUTION_DIGITS", "PolicyOptions", "Candidate", "Draft", "Rule", "Policy",
           "VehiclePolicy", "SelectPartners", "WithinReach", "PlayGame", "Hold", "Limits",
           "FollowDiverging", "paper_rules", "to_controller", "controller_angle", "follow_accel",
           "cruises_alone",
           "footprint_d_safe_m", "PARTNER", "UNKNOWN", "CLEARED", "SIGNAL", "OUT_OF_REACH"]

RESOLUTION_DIGITS = 9  # states enter the controller rounded to 1e-9 (see the module docstring)
MIN_ANGLE_RAD = 0.01
_ANGLE_DIGITS = 6

# a candidate's status: PARTNER until a rule takes it out of the game, saying why
PARTNER = "partner"
UNKNOWN = "unknown"  # no state of it yet: the ego is held
CLEARED = "cleared"
SIGNAL = "signal"  # a red light keeps the pair apart
OUT_OF_REACH = "out of reach"


def to_controller(x: float, scale: float) -> float:
    """A world quantity in controller units, rounded to 1e-9 (module docstring)."""
    return round(x / scale, RESOLUTION_DIGITS)


def controller_angle(angle_rad: float) -> float:
    """A crossing angle inside GameParams' open range, rounded to a microradian."""
    return round(min(max(angle_rad, MIN_ANGLE_RAD), math.pi - MIN_ANGLE_RAD), _ANGLE_DIGITS)


def footprint_d_safe_m(view: EgoView, e: Encounter, margin_m: float) -> float:
    """A pair's safety distance [controller m]: ``margin_m`` plus the centre distance at which the
    two footprints touch when crossing at right angles."""
    return round(margin_m + math.hypot((view.length_m + e.other_width_m) / 2,
                                       (e.other_length_m + view.width_m) / 2) / view.scale,
                 RESOLUTION_DIGITS)


def follow_accel(view: EgoView, gap_m: float) -> float:
    """The acceleration that stops the ego within ``gap_m`` less a metre [world m/s^2] (its full
    deceleration if it cannot any more)."""
    return max(stop_accel_mps2(view.speed_mps, gap_m - 1.0), -view.max_decel_mps2)


@dataclass(frozen=True)
class PolicyOptions:
    """The paper policy's options (from the vehicle's parameter set); ``safe`` extends them.

    Attributes
    ----------
    d_safe_margin_m
        None: every pair uses the game's ``d_safe_m``. A number [controller m]: each pair's safety
        distance is this margin plus the centre distance at which the two footprints touch when
        they cross at right angles, ``hypot((L_ego + W_other) / 2, (L_other + W_ego) / 2)``.
    """

    d_safe_margin_m: float | None = None


class Candidate:
    """One encounter on its way into the game.

    Attributes
    ----------
    seen
        The encounter as observed.
    game
        As the game is given it (the paper: as observed).
    d_safe_m
        The pair's safety distance [controller m]; None: the game's.
    status
        :data:`PARTNER`, or why a rule took it out of the game.
    partner
        The partner in controller units, once :class:`WithinReach` has kept it.
    """

    __slots__ = ("seen", "game", "d_safe_m", "status", "partner")

    def __init__(self, seen: Encounter, d_safe_m: float | None, status: str = PARTNER) -> None:
        self.seen = seen
        self.game = seen
        self.d_safe_m = d_safe_m
        self.status = status
        self.partner: Partner | None = None


class Draft:
    """The value a policy's rules pass along (one per decision; rules update it in order).

    Attributes
    ----------
    candidates
        Every encounter, in the view's order, with its status.
    held
        A vehicle in conflict is not known yet: accelerate at most 0.
    accel_mps2
        The command [world m/s^2]; NaN until :class:`PlayGame` sets it.
    played, nearest_m
        The vehicles the game was played with, and the ego's distance to the nearest of their
        conflict points [world m] (NaN if none).
    note
        What a rule beyond the paper's did ('' for nothing).
    """

    __slots__ = ("candidates", "held", "accel_mps2", "played", "nearest_m", "note")

    def __init__(self) -> None:
        self.candidates: list[Candidate] = []
        self.held = False
        self.accel_mps2 = math.nan
        self.played: tuple[str, ...] = ()
        self.nearest_m = math.nan
        self.note = ""

    def partners(self) -> list[Candidate]:
        """The candidates still in the game."""
        return [c for c in self.candidates if c.status == PARTNER]

    def decision(self) -> Decision:
        return Decision(self.accel_mps2, self.played, self.held, self.nearest_m, self.note)


class Rule(Protocol):
    """One step of a policy: reads the view, updates the draft.

    ``acts_alone``: whether the rule may change the draft (or its memory) when the view has no
    encounter; a rule that says False is skipped for such views (it would do nothing). A rule
    that does not say is always applied."""

    name: str
    acts_alone: ClassVar[bool]

    def apply(self, view: EgoView, draft: Draft) -> None:
        """Narrow the partners, set the command or cap it."""
        ...


class VehiclePolicy(Protocol):
    """One vehicle's policy (it may keep memory between calls, in its rules)."""

    name: str

    def decide(self, view: EgoView) -> Decision:
        """The acceleration for the next step from what the vehicle knows."""
        ...


@dataclass(frozen=True)
class Policy:
    """A named chain of rules, applied in order to one :class:`Draft` per decision (a view with
    no encounter only through the rules that act alone: the others would change nothing)."""

    name: str
    rules: tuple[Rule, ...]
    _alone: tuple[Rule, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_alone", tuple(r for r in self.rules
                                                 if getattr(r, "acts_alone", True)))

    def decide(self, view: EgoView) -> Decision:
        d = Draft()
        for rule in (self.rules if view.encounters else self._alone):
            rule.apply(view, d)
        return d.decision()


@dataclass(frozen=True)
class SelectPartners:
    """Every encounter is a candidate unless unknown (held), cleared or kept apart by a light."""

    options: PolicyOptions = PolicyOptions()
    name: str = "select partners"
    acts_alone: ClassVar[bool] = False

    def apply(self, view: EgoView, draft: Draft) -> None:
        margin = self.options.d_safe_margin_m
        out = draft.candidates
        for e in view.encounters:
            if not e.known:
                draft.held = True
                out.append(Candidate(e, None, UNKNOWN))
            elif cleared(view, e):
                out.append(Candidate(e, None, CLEARED))
            elif signal_separates(e):
                out.append(Candidate(e, None, SIGNAL))
            else:
                out.append(Candidate(e, None if margin is None
                                     else footprint_d_safe_m(view, e, margin)))


def _ego_leads(view: EgoView, e: Encounter) -> bool | None:
    if e.ego_major is None or e.other_major is None:
        return None
    if e.ego_major != e.other_major:
        return e.ego_major
    return view.vehicle_id < e.other_id


@dataclass(frozen=True)
class WithinReach:
    """A candidate whose conflict point neither vehicle can bring within the collision term's
    range over the horizon is no partner; the others become partners in controller units."""

    params: GameParams
    name: str = "within reach"
    acts_alone: ClassVar[bool] = False

    def apply(self, view: EgoView, draft: Draft) -> None:
        k = view.scale
        p = self.params
        reach_me = p.reach_m(view.speed_mps / k)
        for c in draft.candidates:
            if c.status != PARTNER:
                continue
            e = c.game
            d_me = to_controller(e.ego_distance_m, k)
            d_other = to_controller(e.other_distance_m, k)
            v_other = to_controller(e.other_speed_mps, k)
            far = p.collision_range_m(c.d_safe_m)
            if d_me - reach_me > far or d_other - p.reach_m(v_other) > far:
                c.status = OUT_OF_REACH  # the collision term is exactly 0 for every action
                continue
            c.partner = Partner(d_me, VehicleState(d_other, v_other),
                                controller_angle(e.crossing_angle_rad), e.other_id, c.d_safe_m,
                                _ego_leads(view, e))


@dataclass
class GameMemory:
    """What :class:`PlayGame` keeps between decisions: caches only (no behaviour depends on what
    it remembers): the controller at each desired speed seen, and the free-driving answer by
    (speed, desired speed), which a cruising vehicle asks step after step."""

    by_speed: dict[float, Controller] = field(default_factory=dict)
    free: dict[tuple[float, float | None], float] = field(default_factory=dict)


def cruises_alone(view: EgoView, draft: Draft) -> bool:
    """A vehicle with no encounter, no partner played and nothing held, whose desired speed comes
    from the world and is one the game can use (positive and finite in controller units): what
    the ``safe`` chain's ``CruiseAtDesired`` drives, and :class:`PlayGame` then leaves to it."""
    v = view.v_desired_mps
    if v is None or view.encounters or draft.played or draft.held:
        return False
    return 0.0 < to_controller(v, view.scale) < math.inf


@dataclass(frozen=True)
class PlayGame:
    """Solve the game with the partners (or drive alone), the command in world units.

    ``cruise_follows``: a later rule sets the command where :func:`cruises_alone` holds (the
    ``safe`` chain's ``CruiseAtDesired``, right after this rule, on that same test), so the
    free-driving answer it would replace is not computed (about half of such a decision's
    time)."""

    controller: Controller
    memory: GameMemory = field(default_factory=GameMemory)
    cruise_follows: bool = False
    name: str = "play the game"
    acts_alone: ClassVar[bool] = True

    def _at(self, v_desired: float | None) -> Controller:
        """The controller at the world's desired speed (one per value seen)."""
        params = self.controller.params
        if v_desired is None or params is None:
            return self.controller
        c = self.memory.by_speed.get(v_desired)
        if c is None:
            c = self.controller.with_params(params.with_overrides(v_desired_mps=v_desired))
            self.memory.by_speed[v_desired] = c
        return c

    def apply(self, view: EgoView, draft: Draft) -> None:
        k = view.scale
        speed = to_controller(view.speed_mps, k)
        v_des = None if view.v_desired_mps is None else to_controller(view.v_desired_mps, k)
        partners = [c for c in draft.candidates if c.status == PARTNER]
        if partners:
            nearest = min(c.seen.ego_distance_m for c in partners)
            game = [c.partner for c in partners]
            accel = self._at(v_des).decide(VehicleState(to_controller(nearest, k), speed),
                                           game, _mutual(view, game), view.vehicle_id)
            draft.played = tuple(q.vehicle_id for q in game)
            draft.nearest_m = nearest
        elif draft.held:
            accel = 0.0
        elif self.cruise_follows and cruises_alone(view, draft):
            return  # the next rule sets it (a desired speed it cannot use still raises below)
        else:
            accel = self._free(speed, v_des)
        draft.accel_mps2 = accel * k

    def _free(self, speed: float, v_des: float | None) -> float:
        memo = self.memory.free
        key = (speed, v_des)
        accel = memo.get(key)
        if accel is None:
            if len(memo) > 4096:
                memo.clear()
            accel = self._at(v_des).decide(VehicleState(0.0, speed), ())
            memo[key] = accel
        return accel


def _mutual(view: EgoView, partners: list[Partner]) -> tuple[Mutual, ...]:
    if len(partners) < 2 or not view.mutual:
        return ()
    index = {q.vehicle_id: n for n, q in enumerate(partners)}
    out = []
    k = view.scale
    for m in view.mutual:
        a, b = index.get(m.a_id), index.get(m.b_id)
        if a is None or b is None:
            continue
        out.append(Mutual(a, b, to_controller(m.a_distance_m, k),
                          to_controller(m.b_distance_m, k), controller_angle(m.crossing_angle_rad),
                          partners[a].d_safe_m))
    return tuple(out)


@dataclass(frozen=True)
class Hold:
    """A held vehicle (a conflicting vehicle not known yet) accelerates at most 0."""

    name: str = "hold"
    acts_alone: ClassVar[bool] = True

    def apply(self, view: EgoView, draft: Draft) -> None:
        if draft.held:
            draft.accel_mps2 = min(draft.accel_mps2, 0.0)


@dataclass(frozen=True)
class Limits:
    """The command within the vehicle's accel and decel."""

    name: str = "limits"
    acts_alone: ClassVar[bool] = True

    def apply(self, view: EgoView, draft: Draft) -> None:
        draft.accel_mps2 = min(max(draft.accel_mps2, -view.max_decel_mps2), view.max_accel_mps2)


@dataclass(frozen=True)
class FollowDiverging:
    """Stop short of a vehicle that left the ego's approach lane on another link and is still in
    its way (SUMO's car-following does not see it under speed mode 55)."""

    name: str = "follow diverging"
    acts_alone: ClassVar[bool] = True

    def apply(self, view: EgoView, draft: Draft) -> None:
        if view.diverging_gap_m < math.inf:
            draft.accel_mps2 = min(draft.accel_mps2, follow_accel(view, view.diverging_gap_m))


def paper_rules(controller: Controller, options: PolicyOptions) -> list[Rule]:
    """The paper policy's rules for one vehicle (module docstring), in order."""
    if controller.params is None:
        raise ValueError(f"a policy needs a game controller, not {controller.name!r}")
    return [SelectPartners(options), WithinReach(controller.params), PlayGame(controller),
            Hold(), Limits(), FollowDiverging()]
