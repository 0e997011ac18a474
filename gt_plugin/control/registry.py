"""Controllers and policies by name: the tables every stage, scenario file and ``gt.*`` key uses.

Pure. A new controller is one class (answering :class:`~gt_plugin.control.controllers.Controller`)
and one entry in :data:`CONTROLLERS`; a new policy one class (answering
:class:`~gt_plugin.control.policy.VehiclePolicy`) and one entry in :data:`POLICIES`. The tables
are read-only mappings built here, so nothing registers itself at import and nothing can change
them at run time.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from types import MappingProxyType
from typing import Callable, Mapping

from gt_plugin.control.controllers import (ConstantSpeed, Controller, FastThenBrake,
                                           NashController, StackelbergController)
from gt_plugin.control.policy import Policy, PolicyOptions, Rule, paper_rules
from gt_plugin.control.safe import SafeOptions, safe_rules
from gt_plugin.game import GameParams

__all__ = ["ControllerConfig", "ControllerKind", "CONTROLLERS", "CONTROLLER_NAMES",
           "GAME_CONTROLLER_NAMES", "ROLE_NAMES", "UnknownControllerError", "controller_kind",
           "build_controller", "PolicyKind", "POLICIES", "POLICY_NAMES", "UnknownPolicyError",
           "policy_kind", "make_policy"]

ROLE_NAMES = ("leader", "follower", "auto")


class UnknownControllerError(KeyError):
    """A controller name that is not in the table; the message lists the known ones."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


@dataclass(frozen=True)
class ControllerConfig:
    """What building one vehicle's controller takes.

    Attributes
    ----------
    params
        The game parameters (with the vehicle's own overrides applied).
    role
        ``leader`` / ``follower`` / ``auto`` for a controller that takes a role, else None.
    options
        A scripted obstacle's settings, as (name, value) pairs (see ``ControllerKind.options``).
    """

    params: GameParams
    role: str | None = None
    options: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class ControllerKind:
    """One entry of the table.

    Attributes
    ----------
    name
        The name in scenario files and ``gt.controller``.
    is_game
        A game player (decides from the others' states) rather than a scripted obstacle.
    roles
        The roles it must be given one of; () if it takes none.
    options
        Settings it requires (scripted obstacles), and ``defaults`` those that may be left out.
    build
        Makes the controller from a :class:`ControllerConfig`.
    summary
        One line for help texts.
    """

    name: str
    is_game: bool
    roles: tuple[str, ...]
    options: tuple[str, ...]
    defaults: tuple[tuple[str, float], ...]
    build: Callable[[ControllerConfig], Controller]
    summary: str


def _fast_then_brake(c: ControllerConfig) -> Controller:
    o = dict(c.options)
    return FastThenBrake(o["brake_distance_m"], o["decel_mps2"], o.get("final_speed_mps", 0.0),
                         c.params.dt_s)


CONTROLLERS: Mapping[str, ControllerKind] = MappingProxyType({k.name: k for k in (
    ControllerKind("nash", True, (), (), (), lambda c: NashController(c.params),
                   "Algorithm 1: minimise the exact potential, itself as ego"),
    ControllerKind("stackelberg", True, ROLE_NAMES, (), (),
                   lambda c: StackelbergController(c.params, is_leader=c.role == "leader",
                                                   auto=c.role == "auto"),
                   "Algorithm 2: strong Stackelberg equilibrium in its role (auto: from the "
                   "right of way)"),
    ControllerKind("constant_speed", False, (), (), (), lambda c: ConstantSpeed(),
                   "scripted obstacle: holds its initial speed"),
    ControllerKind("fast_then_brake", False, (), ("brake_distance_m", "decel_mps2"),
                   (("final_speed_mps", 0.0),), _fast_then_brake,
                   "scripted obstacle: cruises, then brakes to a final speed"),
)})

CONTROLLER_NAMES: tuple[str, ...] = tuple(CONTROLLERS)
GAME_CONTROLLER_NAMES: tuple[str, ...] = tuple(n for n, k in CONTROLLERS.items() if k.is_game)


def controller_kind(name: str, game_only: bool = False) -> ControllerKind:
    """The table entry for ``name``.

    Raises
    ------
    UnknownControllerError
        Naming the known controllers (only the game ones with ``game_only``).
    """
    kind = CONTROLLERS.get(name)
    if kind is None or (game_only and not kind.is_game):
        known = GAME_CONTROLLER_NAMES if game_only else CONTROLLER_NAMES
        raise UnknownControllerError(f"{name!r} is not one of {', '.join(known)}")
    return kind


def build_controller(name: str, config: ControllerConfig) -> Controller:
    """The controller called ``name``, built from ``config``."""
    return controller_kind(name).build(config)


class UnknownPolicyError(KeyError):
    """A policy name that is not in the table; the message lists the known ones."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


@dataclass(frozen=True)
class PolicyKind:
    """One policy of the table.

    Attributes
    ----------
    name
        Its name (``--policy``, ``gt.policy``).
    options
        Its options type (a frozen dataclass; every caller may pass one, the defaults otherwise).
    rules
        Its chain of rules for one vehicle: ``(controller, options, name) -> rules``.
    uses_estimates
        It reads the view's uncertainty and the drivetrain's braking response (a stage measures
        them only for a policy that does).
    summary
        One line for help texts.
    junction_model
        Its vehicles share SUMO's junction model toward SUMO's own drivers (right of way, foes
        inside the junction), the game among themselves (:mod:`gt_plugin.sumo.junction_model`);
        False: SUMO gives way nowhere for them, the game does it all (the paper's).
    """

    name: str
    options: type[PolicyOptions]
    rules: Callable[[Controller, PolicyOptions, str], list[Rule]]
    uses_estimates: bool
    summary: str
    junction_model: bool = False


POLICIES: Mapping[str, PolicyKind] = MappingProxyType({k.name: k for k in (
    PolicyKind("paper", PolicyOptions, lambda c, o, n: paper_rules(c, o), False,
               "the paper's algorithm (the default)"),
    PolicyKind("safe", SafeOptions, lambda c, o, n: safe_rules(c, o, n), True,  # type: ignore
               "robust to estimation error, deadlock breaking, SUMO's right of way toward its "
               "drivers, a safety filter", junction_model=True),
)})
POLICY_NAMES: tuple[str, ...] = tuple(POLICIES)


def policy_kind(name: str) -> PolicyKind:
    """The table entry for ``name``.

    Raises
    ------
    UnknownPolicyError
        Naming the known policies.
    """
    kind = POLICIES.get(name)
    if kind is None:
        raise UnknownPolicyError(f"policy {name!r} is not one of {', '.join(POLICY_NAMES)}")
    return kind


def make_policy(name: str, controller: Controller,
                options: PolicyOptions | None = None) -> Policy:
    """A fresh policy ``name`` for one vehicle driving with ``controller``.

    ``options``: the policy's own options type (:attr:`PolicyKind.options`), or a plain
    :class:`PolicyOptions` whose fields it takes over; None: the policy's defaults.

    Raises
    ------
    UnknownPolicyError
        Naming the known policies.
    TypeError
        Options of another policy's type.
    """
    kind = policy_kind(name)
    if options is None:
        options = kind.options()
    elif not isinstance(options, kind.options):
        if type(options) is not PolicyOptions:
            raise TypeError(f"policy {name!r} takes {kind.options.__name__}, not "
                            f"{type(options).__name__}")
        options = kind.options(**{f.name: getattr(options, f.name)
                                  for f in fields(PolicyOptions)})
    return Policy(name, tuple(kind.rules(controller, options, name)))
