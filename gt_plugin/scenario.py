"""Test cases as data: the TOML format of ``scenarios/*.toml`` and its loader.

Pure (standard library + the game core). The format is documented in ``scenarios/README.md``.
Every error names the file, the case and the key.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from gt_plugin.control import CONTROLLERS, Controller, ControllerConfig, controller_kind
from gt_plugin.game import PARAM_FIELDS, GameParams, VehicleState

__all__ = ["OUTCOMES", "ScenarioError", "VehicleSpec", "CaseSpec", "load_cases", "build_controller"]

OUTCOMES = ("deadlock", "ego_first", "obstacle_first", "collision", "simultaneous")

# every scripted obstacle's options, from the controller registry
_OPTION_KEYS = {o for k in CONTROLLERS.values() for o in (*k.options, *(n for n, _ in k.defaults))}
_VEHICLE_KEYS = {"controller", "role", "distance_m", "speed_mps", "params"} | _OPTION_KEYS
_CASE_KEYS = {"id", "description", "ego", "obstacle", "duration_s", "expected_outcome", "note"}
_TOP_KEYS = {"defaults", "params", "case"}


class ScenarioError(ValueError):
    """A scenario file that cannot be used; the message names file, case and key."""


@dataclass(frozen=True)
class VehicleSpec:
    """One vehicle of a case: its controller and initial state (QCar scale)."""

    controller: str
    distance_m: float
    speed_mps: float
    role: str | None = None
    options: tuple[tuple[str, float], ...] = ()
    params: tuple[tuple[str, Any], ...] = ()

    @property
    def initial_state(self) -> VehicleState:
        return VehicleState(self.distance_m, self.speed_mps)

    def option(self, name: str) -> float:
        """A scripted obstacle's setting (its registry default when the file leaves it out).

        Raises
        ------
        KeyError
            If the controller has no such option.
        """
        opts = dict(self.options)
        if name in opts:
            return opts[name]
        return dict(controller_kind(self.controller).defaults)[name]


@dataclass(frozen=True)
class CaseSpec:
    """One test case (one row of the paper's tables)."""

    id: str
    description: str
    ego: VehicleSpec
    obstacle: VehicleSpec
    duration_s: float
    expected_outcome: str
    note: str = ""
    params: GameParams = field(default_factory=GameParams)


def build_controller(spec: VehicleSpec, params: GameParams) -> Controller:
    """The controller a vehicle spec describes (from the registry), its overrides applied."""
    p = params.with_overrides(**dict(spec.params)) if spec.params else params
    return controller_kind(spec.controller).build(ControllerConfig(p, spec.role, spec.options))


def load_cases(path: str | Path, params: GameParams | None = None) -> list[CaseSpec]:
    """Read every case of a scenario file.

    Parameters
    ----------
    path
        The TOML file.
    params
        Base game parameters (default: ``GameParams()``); the file's ``[params]`` table and each
        vehicle's ``params`` override them.

    Raises
    ------
    ScenarioError
        On a missing or malformed file, an unknown key or a bad value.
    """
    path = Path(path)
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such scenario file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{path}: cannot read: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path}: not valid TOML: {exc}") from None
    where = str(path)
    _no_unknown(raw, _TOP_KEYS, where)
    base = params or GameParams()
    file_params = raw.get("params", {})
    try:
        base = base.with_overrides(**_param_table(file_params, f"{where}: [params]"))
    except (KeyError, ValueError, TypeError) as exc:
        raise ScenarioError(f"{where}: [params]: {_msg(exc)}") from None
    defaults = raw.get("defaults", {})
    _no_unknown(defaults, {"duration_s"}, f"{where}: [defaults]")
    cases = raw.get("case")
    if not isinstance(cases, list) or not cases:
        raise ScenarioError(f"{where}: no [[case]] tables")
    out: list[CaseSpec] = []
    seen: set[str] = set()
    for k, c in enumerate(cases):
        cid = c.get("id") if isinstance(c, dict) else None
        label = f"{where}: case {cid!r}" if isinstance(cid, str) else f"{where}: case #{k + 1}"
        if not isinstance(cid, str) or not cid:
            raise ScenarioError(f"{label}: key 'id': a non-empty string is required")
        if cid in seen:
            raise ScenarioError(f"{label}: key 'id': duplicate case id")
        seen.add(cid)
        out.append(_case(c, defaults, base, label))
    return out


def _case(c: dict[str, Any], defaults: dict[str, Any], base: GameParams, label: str) -> CaseSpec:
    _no_unknown(c, _CASE_KEYS, label)
    outcome = c.get("expected_outcome")
    if outcome not in OUTCOMES:
        raise ScenarioError(f"{label}: key 'expected_outcome': {outcome!r} is not one of "
                            f"{', '.join(OUTCOMES)}")
    duration = _number(c.get("duration_s", defaults.get("duration_s")), f"{label}: key 'duration_s'",
                       positive=True)
    vehicles = []
    for who in ("ego", "obstacle"):
        v = c.get(who)
        if not isinstance(v, dict):
            raise ScenarioError(f"{label}: key '{who}': a table is required")
        vehicles.append(_vehicle(v, base, f"{label}: {who}"))
    return CaseSpec(id=c["id"], description=str(c.get("description", "")), ego=vehicles[0],
                    obstacle=vehicles[1], duration_s=duration, expected_outcome=outcome,
                    note=str(c.get("note", "")), params=base)


def _vehicle(v: dict[str, Any], base: GameParams, label: str) -> VehicleSpec:
    _no_unknown(v, _VEHICLE_KEYS, label)
    ctrl = v.get("controller")
    if not isinstance(ctrl, str) or ctrl not in CONTROLLERS:
        raise ScenarioError(f"{label}: key 'controller': {ctrl!r} is not one of "
                            f"{', '.join(CONTROLLERS)}")
    kind = CONTROLLERS[ctrl]
    role = v.get("role")
    if kind.roles and role not in kind.roles:
        raise ScenarioError(f"{label}: key 'role': {role!r} is not one of {', '.join(kind.roles)}")
    if not kind.roles and role is not None:
        raise ScenarioError(f"{label}: key 'role': a {ctrl} vehicle has no role")
    dist = _number(v.get("distance_m"), f"{label}: key 'distance_m'")
    speed = _number(v.get("speed_mps", 0.0), f"{label}: key 'speed_mps'", nonneg=True)
    mine = set(kind.options) | {n for n, _ in kind.defaults}
    for key in sorted(_OPTION_KEYS & set(v) - mine):
        raise ScenarioError(f"{label}: key '{key}': a {ctrl} vehicle does not take it")
    options = []
    for key in kind.options:
        options.append((key, _number(v.get(key), f"{label}: key '{key}'")))
    for key, _ in kind.defaults:
        if key in v:
            options.append((key, _number(v[key], f"{label}: key '{key}'")))
    overrides = _param_table(v.get("params", {}), f"{label}: key 'params'")
    try:
        base.with_overrides(**overrides)
    except (KeyError, ValueError, TypeError) as exc:
        raise ScenarioError(f"{label}: key 'params': {_msg(exc)}") from None
    try:
        kind.build(ControllerConfig(base, role, tuple(options)))
    except ValueError as exc:  # the controller's own checks name the option
        raise ScenarioError(f"{label}: key {_msg(exc)}") from None
    return VehicleSpec(controller=ctrl, distance_m=dist, speed_mps=speed, role=role,
                       options=tuple(options), params=tuple(sorted(overrides.items())))


def _param_table(table: Any, label: str) -> dict[str, Any]:
    if not isinstance(table, dict):
        raise ScenarioError(f"{label}: a table is required")
    unknown = sorted(set(table) - set(PARAM_FIELDS))
    if unknown:
        raise ScenarioError(f"{label}: unknown parameter(s) {', '.join(unknown)}")
    return {k: (tuple(v) if isinstance(v, list) else v) for k, v in table.items()}


def _number(value: Any, label: str, positive: bool = False, nonneg: bool = False) -> float:
    if value is None:
        raise ScenarioError(f"{label}: required")
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScenarioError(f"{label}: {value!r} is not a finite number")
    if positive and value <= 0:
        raise ScenarioError(f"{label}: {value!r} must be > 0")
    if nonneg and value < 0:
        raise ScenarioError(f"{label}: {value!r} must be >= 0")
    return float(value)


def _no_unknown(table: dict[str, Any], allowed: set[str], label: str) -> None:
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ScenarioError(f"{label}: unknown key(s) {', '.join(repr(k) for k in unknown)}")


def _msg(exc: Exception) -> str:
    return str(exc.args[0]) if exc.args else str(exc)
