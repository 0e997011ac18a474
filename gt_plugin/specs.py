"""Which vehicles are game-controlled, and how: the ``gt.*`` generic parameters, validated.

A vehicle (or its vType) is game-controlled when it carries ``gt.controller`` = ``nash`` or
``stackelberg`` (the latter with ``gt.role`` = ``leader``, ``follower`` or ``auto``). Its parameters
start from the run's parameter set (:mod:`gt_plugin.paramsets`, ``--params``); any GameParams
field can be overridden with ``gt.<field>``, except ``crossing_angle_rad``, which the plugin
measures from the network for each pair. ``gt.actions_mps2`` is a comma-separated list.
``gt.policy`` picks the vehicle's control policy (default: the run's ``--policy``).
"""

from __future__ import annotations

import hashlib
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable

from gt_plugin.control import (CONTROLLERS, POLICY_NAMES, Controller, ControllerConfig,
                               PolicyOptions, UnknownControllerError, controller_kind)
from gt_plugin.game import PARAM_FIELDS, GameParams
from gt_plugin.paramsets import ParamSet

__all__ = ["SpecError", "GameSpec", "parse_spec", "check_step", "scan_route_files", "selected",
           "ShareAssignment"]

_MEASURED = {"crossing_angle_rad"}
_META = {"controller", "role", "policy"}


class SpecError(Exception):
    """A bad ``gt.*`` parameter; the message names the vehicle (or file) and the key."""


@dataclass(frozen=True)
class GameSpec:
    """A game-controlled vehicle's controller, parameters (controller scale) and policy.

    Attributes
    ----------
    controller, role
        Its controller's name and role ('-' for none).
    params
        Its game parameters: the set's base, derived actions, then its ``gt.*`` overrides.
    policy
        Its control policy's name.
    policy_options
        The policy's options from the parameter set (per-pair safety distances).
    v_desired_from_world
        Its desired speed comes from the world each step (the set asks and no ``gt.v_desired_mps``).
    """

    controller: str
    role: str
    params: GameParams
    policy: str = "paper"
    policy_options: PolicyOptions = PolicyOptions()
    v_desired_from_world: bool = False

    def build(self) -> Controller:
        """A fresh controller for this vehicle (from the controller registry)."""
        return controller_kind(self.controller).build(
            ControllerConfig(self.params, self.role if self.role != "-" else None))


def parse_spec(get: Callable[[str], str], who: str, base: GameParams | ParamSet,
               policy: str = "paper", limits: tuple[float, float] | None = None,
               scale: float = 1.0) -> GameSpec | None:
    """Read one vehicle's ``gt.*`` parameters through ``get(key) -> str`` ('' when absent).

    Parameters
    ----------
    get
        The vehicle's (or its vType's) generic parameters.
    who
        How errors name the vehicle.
    base
        The parameter set (or plain parameters) its overrides start from.
    policy
        The policy it gets without ``gt.policy``.
    limits
        Its vType's (accel, decel) [world m/s^2], for a set that derives the actions from them.
    scale
        World metres per controller metre.

    Returns ``None`` for a background vehicle (no ``gt.controller``).

    Raises
    ------
    SpecError
        Unknown controller, role or policy, or a non-numeric / out-of-range override.
    """
    pset = base if isinstance(base, ParamSet) else ParamSet("given", base)
    ctrl = get("gt.controller").strip()
    if not ctrl:
        return None
    try:
        kind = controller_kind(ctrl, game_only=True)
    except UnknownControllerError as exc:
        raise SpecError(f"{who}: gt.controller {exc}") from None
    role = get("gt.role").strip()
    if kind.roles:
        if role not in kind.roles:
            raise SpecError(f"{who}: gt.role {role!r} must be "
                            f"{' or '.join(repr(r) for r in kind.roles)} for a {ctrl} vehicle")
    elif role:
        raise SpecError(f"{who}: gt.role {role!r} is only for vehicles whose controller takes a "
                        f"role ({', '.join(_with_roles())})")
    pol = get("gt.policy").strip() or policy
    if pol not in POLICY_NAMES:
        raise SpecError(f"{who}: gt.policy {pol!r} is not one of {', '.join(POLICY_NAMES)}")
    overrides = {}
    for name in PARAM_FIELDS:
        raw = get(f"gt.{name}").strip()
        if raw:
            overrides[name] = _value(name, raw, who)
    derived: dict[str, object] = {}
    if limits is not None and "actions_mps2" not in overrides:
        acts = pset.actions_for(limits[0], limits[1], scale)
        if acts is not None:
            derived["actions_mps2"] = acts
    try:
        params = pset.base.with_overrides(**derived) if derived else pset.base
    except (KeyError, ValueError) as exc:
        raise SpecError(f"{who}: its vType's accel/decel give no usable actions_mps2: "
                        f"{exc.args[0]}") from None
    try:
        params = params.with_overrides(**overrides)
    except (KeyError, ValueError) as exc:
        raise SpecError(f"{who}: gt.{_field_of(exc, overrides)}: {exc.args[0]}") from None
    return GameSpec(ctrl, role or "-", params, pol,
                    PolicyOptions(pset.d_safe_margin_m),
                    pset.v_desired_from_world and "v_desired_mps" not in overrides)


def check_step(spec: GameSpec, step_s: float, who: str) -> None:
    """A game vehicle's model step must be the world's step: the game predicts with the same
    update the simulator applies.

    Raises
    ------
    SpecError
        Naming the vehicle, both steps and the fix.
    """
    if abs(spec.params.dt_s - step_s) > 1e-9:
        raise SpecError(f"{who}: the controller's dt_s {spec.params.dt_s} s differs from "
                        f"SUMO's step length {step_s} s; set --step-length {spec.params.dt_s} "
                        "(or gt.dt_s to the step length)")


def _with_roles() -> list[str]:
    return [n for n, k in CONTROLLERS.items() if k.roles and k.is_game]


def _value(name: str, raw: str, who: str) -> object:
    if name in _MEASURED:
        raise SpecError(f"{who}: gt.{name}: not settable, the plugin measures it from the network")
    try:
        if name == "horizon_steps":
            return int(raw)
        if name == "actions_mps2":
            return tuple(float(x) for x in raw.split(","))
        value = float(raw)
    except ValueError:
        raise SpecError(f"{who}: gt.{name}: {raw!r} is not a number") from None
    if not math.isfinite(value):
        raise SpecError(f"{who}: gt.{name}: {raw!r} is not a finite number")
    return value


def _field_of(exc: Exception, overrides: dict) -> str:
    msg = str(exc.args[0]) if exc.args else ""
    for name in overrides:
        if msg.startswith(name):
            return name
    return next(iter(overrides), "?")


def scan_route_files(files: Iterable[Path], base: GameParams | ParamSet) -> None:
    """Check every ``gt.*`` parameter written in route files before the simulation starts.

    Catches what the per-vehicle reading cannot: a misspelt key (``gt.v_desired``) is invisible to
    libsumo's getParameter. vType parameters are checked together with each vehicle's own.

    Raises
    ------
    SpecError
        Naming the file, the vehicle or vType, and the key.
    """
    allowed = {f"gt.{n}" for n in PARAM_FIELDS} | {f"gt.{m}" for m in _META}
    for f in files:
        root = ET.parse(f).getroot()
        types = {}
        for vt in root.iter("vType"):
            types[vt.get("id")] = _gt_params(vt, allowed, f"{f}: vType {vt.get('id')!r}")
        for tag in ("vehicle", "flow", "trip"):
            for el in root.iter(tag):
                who = f"{f}: {tag} {el.get('id')!r}"
                own = _gt_params(el, allowed, who)
                merged = {**types.get(el.get("type"), {}), **own}
                parse_spec(lambda k: merged.get(k, ""), who, base)


def _gt_params(el: ET.Element, allowed: set[str], who: str) -> dict[str, str]:
    out = {}
    for p in el.findall("param"):
        key = p.get("key", "")
        if key.startswith("gt."):
            if key not in allowed:
                raise SpecError(f"{who}: unknown parameter key {key!r}")
            out[key] = p.get("value", "")
    return out


def selected(seed: int, vehicle_id: str, share: float) -> bool:
    """Whether a vehicle is game-controlled at this share: a hash of (seed, its id), not an RNG
    stream, so it does not depend on the order vehicles depart in, and the same vehicles play at
    one share whatever else runs."""
    if share >= 1.0:
        return True
    h = hashlib.blake2b(f"{seed}:{vehicle_id}".encode(), digest_size=8).digest()
    return int.from_bytes(h, "big") / 2.0 ** 64 < share


@dataclass(frozen=True)
class ShareAssignment:
    """The ``gt.*`` keys of a share of a configuration's vehicles (those whose files mark none):
    ``vehicle id -> {key: value}``, by :func:`selected`.

    Attributes
    ----------
    seed
        Seeds the draw.
    share
        The share of vehicles that play, in (0, 1].
    controller
        Their controller (a game controller of the registry).
    role
        Their role, for a controller that takes one.
    """

    seed: int
    share: float
    controller: str = "nash"
    role: str | None = None

    def __post_init__(self) -> None:
        if not (0.0 < self.share <= 1.0):
            raise SpecError(f"share {self.share!r}: must be in (0, 1]")
        kind = controller_kind(self.controller, game_only=True)
        if kind.roles and self.role not in kind.roles:
            raise SpecError(f"role {self.role!r}: a {self.controller} fleet takes "
                            f"{' or '.join(kind.roles)}")
        if not kind.roles and self.role:
            raise SpecError(f"role {self.role!r}: only for a controller that takes a role")

    def __call__(self, vehicle_id: str) -> dict[str, str]:
        if not selected(self.seed, vehicle_id, self.share):
            return {}
        keys = {"gt.controller": self.controller}
        if self.role:
            keys["gt.role"] = self.role
        return keys
