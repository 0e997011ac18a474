"""Which vehicles are game-controlled, and how: the ``gt.*`` generic parameters, validated.

A vehicle (or its vType) is game-controlled when it carries ``gt.controller`` = ``nash`` or
``stackelberg`` (the latter with ``gt.role`` = ``leader`` or ``follower``). Any GameParams field can
be overridden with ``gt.<field>``, except ``crossing_angle_rad``, which the plugin measures from the
network for each pair. ``gt.actions_mps2`` is a comma-separated list.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable

from gt_plugin.control import (CONTROLLERS, Controller, ControllerConfig, UnknownControllerError,
                               controller_kind)
from gt_plugin.game import PARAM_FIELDS, GameParams

__all__ = ["SpecError", "GameSpec", "parse_spec", "check_step", "scan_route_files"]

_MEASURED = {"crossing_angle_rad"}
_META = {"controller", "role"}


class SpecError(Exception):
    """A bad ``gt.*`` parameter; the message names the vehicle (or file) and the key."""


@dataclass(frozen=True)
class GameSpec:
    """A game-controlled vehicle's controller choice and parameters (controller scale)."""

    controller: str
    role: str
    params: GameParams

    def build(self) -> Controller:
        """A fresh controller for this vehicle (from the controller registry)."""
        return controller_kind(self.controller).build(
            ControllerConfig(self.params, self.role if self.role != "-" else None))


def parse_spec(get: Callable[[str], str], who: str, base: GameParams) -> GameSpec | None:
    """Read one vehicle's ``gt.*`` parameters through ``get(key) -> str`` ('' when absent).

    Returns ``None`` for a background vehicle (no ``gt.controller``).

    Raises
    ------
    SpecError
        Unknown controller or role, or a non-numeric / out-of-range override.
    """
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
    overrides = {}
    for name in PARAM_FIELDS:
        raw = get(f"gt.{name}").strip()
        if raw:
            overrides[name] = _value(name, raw, who)
    try:
        params = base.with_overrides(**overrides)
    except (KeyError, ValueError) as exc:
        raise SpecError(f"{who}: gt.{_field_of(exc, overrides)}: {exc.args[0]}") from None
    return GameSpec(ctrl, role or "-", params)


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


def scan_route_files(files: Iterable[Path], base: GameParams) -> None:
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
