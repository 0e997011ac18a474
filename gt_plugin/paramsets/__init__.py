"""Parameter sets: the base ``GameParams`` of every game vehicle, by name or from a TOML file.

A set is a ``[game]`` table of :class:`~gt_plugin.game.GameParams` fields (the rest keep the
defaults of ``gt_plugin/game/params.py``) and an optional ``[derive]`` table of values taken from
the world for each vehicle:

- ``v_desired = "world"``: the desired speed is SUMO's for the vehicle (its lane's limit times its
  speed factor), unless the vehicle sets ``gt.v_desired_mps``;
- ``actions = "vtype"``: the candidate accelerations are ``action_fractions`` of the vehicle's
  vType limits (a negative fraction of its decel, a positive one of its accel), unless the vehicle
  sets ``gt.actions_mps2``;
- ``d_safe = "footprints"``: each pair's safety distance is ``d_safe_margin_m`` plus the centre
  distance at which the two footprints touch when crossing at right angles.

Shipped: ``paper`` (the defaults, the paper's QCar scale) and ``full-scale`` (for real networks at
``--scale 1``), in this folder with the reason for every value. Pure (standard library + the game
core); a bad file is a :class:`ParamSetError` naming the file and the key.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path
from typing import Any

from gt_plugin.game import PARAM_FIELDS, GameParams

__all__ = ["ParamSet", "ParamSetError", "PAPER", "SHIPPED_SETS", "load_params", "shipped_sets"]

_DERIVE_KEYS = {"v_desired", "actions", "action_fractions", "d_safe", "d_safe_margin_m"}


class ParamSetError(ValueError):
    """A parameter set that cannot be used; the message names the file (or name) and the key."""


@dataclass(frozen=True)
class ParamSet:
    """A named base for every game vehicle's parameters.

    Attributes
    ----------
    name
        The set's name (its file's stem).
    base
        The game parameters before any per-vehicle derivation or ``gt.*`` override.
    v_desired_from_world
        Desired speed from SUMO (lane limit times speed factor) for each vehicle.
    action_fractions
        Non-empty: candidate accelerations as fractions of each vehicle's vType decel (negative)
        and accel (positive), ascending.
    d_safe_margin_m
        None: the base ``d_safe_m`` for every pair. A number [controller m]: each pair's safety
        distance from both footprints plus this margin.
    """

    name: str
    base: GameParams = field(default_factory=GameParams)
    v_desired_from_world: bool = False
    action_fractions: tuple[float, ...] = ()
    d_safe_margin_m: float | None = None

    @property
    def derives(self) -> bool:
        """Whether the set takes values from each SUMO vehicle (its ``[derive]`` table)."""
        return self.v_desired_from_world or bool(self.action_fractions) \
            or self.d_safe_margin_m is not None

    def actions_for(self, accel_mps2: float, decel_mps2: float, scale: float
                    ) -> tuple[float, ...] | None:
        """The candidate accelerations [controller m/s^2] of a vehicle with these vType limits
        [world m/s^2], or None when the set keeps the base's."""
        if not self.action_fractions:
            return None
        return tuple((f * decel_mps2 if f < 0 else f * accel_mps2) / scale
                     for f in self.action_fractions)


PAPER = ParamSet("paper")  # what paper.toml holds: today's defaults (a test checks they agree)


def shipped_sets() -> dict[str, Path]:
    """The shipped sets by name."""
    root = files("gt_plugin.paramsets")
    return {Path(str(p)).stem: Path(str(p)) for p in sorted(root.iterdir(), key=str)
            if str(p).endswith(".toml")}


SHIPPED_SETS = ("paper", "full-scale")


def load_params(name_or_file: str | Path) -> ParamSet:
    """A shipped set by name, or a set from a TOML file.

    Raises
    ------
    ParamSetError
        An unknown name, a missing or malformed file, an unknown key or a bad value; the message
        names the file and the key.
    """
    p = Path(name_or_file)
    shipped = shipped_sets()
    if str(name_or_file) in shipped and not p.exists():
        p = shipped[str(name_or_file)]
    elif not p.exists():
        raise ParamSetError(f"--params {name_or_file}: no such file, and not a shipped set "
                            f"({', '.join(shipped)})")
    try:
        raw = tomllib.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise ParamSetError(f"{p}: cannot read: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ParamSetError(f"{p}: not valid TOML: {exc}") from None
    unknown = sorted(set(raw) - {"game", "derive"})
    if unknown:
        raise ParamSetError(f"{p}: unknown table(s) {', '.join(unknown)} (a set has [game] and "
                            "[derive])")
    game = _table(raw.get("game", {}), f"{p}: [game]")
    bad = sorted(set(game) - set(PARAM_FIELDS))
    if bad:
        raise ParamSetError(f"{p}: [game] {bad[0]}: not a GameParams field (fields: "
                            f"{', '.join(PARAM_FIELDS)})")
    game = {k: (tuple(v) if isinstance(v, list) else v) for k, v in game.items()}
    try:
        base = GameParams().with_overrides(**game)
    except (KeyError, ValueError, TypeError) as exc:
        msg = str(exc.args[0]) if exc.args else str(exc)
        key = next((k for k in game if msg.startswith(k)), next(iter(game), "?"))
        raise ParamSetError(f"{p}: [game] {key}: {msg}") from None
    derive = _table(raw.get("derive", {}), f"{p}: [derive]")
    bad = sorted(set(derive) - _DERIVE_KEYS)
    if bad:
        raise ParamSetError(f"{p}: [derive] {bad[0]}: unknown key (keys: "
                            f"{', '.join(sorted(_DERIVE_KEYS))})")
    return ParamSet(p.stem, base, _choice(derive, "v_desired", ("fixed", "world"), p) == "world",
                    _fractions(derive, p), _margin(derive, p))


def _table(value: Any, label: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ParamSetError(f"{label}: a table is required")
    return value


def _choice(derive: dict[str, Any], key: str, allowed: tuple[str, ...], p: Path) -> str:
    value = derive.get(key, allowed[0])
    if value not in allowed:
        raise ParamSetError(f"{p}: [derive] {key}: {value!r} is not one of "
                            f"{', '.join(repr(a) for a in allowed)}")
    return value


def _fractions(derive: dict[str, Any], p: Path) -> tuple[float, ...]:
    if _choice(derive, "actions", ("fixed", "vtype"), p) == "fixed":
        if "action_fractions" in derive:
            raise ParamSetError(f"{p}: [derive] action_fractions: only with actions = \"vtype\"")
        return ()
    fr = derive.get("action_fractions")
    if not isinstance(fr, list) or not fr or not all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
            and -1.0 <= x <= 1.0 for x in fr):
        raise ParamSetError(f"{p}: [derive] action_fractions: a list of numbers in [-1, 1] is "
                            f"required, got {fr!r}")
    fr = [float(x) for x in fr]
    if any(b <= a for a, b in zip(fr, fr[1:])) or 0.0 not in fr:
        raise ParamSetError(f"{p}: [derive] action_fractions: must be strictly ascending and "
                            f"hold 0 (keeping the speed), got {fr!r}")
    return tuple(fr)


def _margin(derive: dict[str, Any], p: Path) -> float | None:
    if _choice(derive, "d_safe", ("fixed", "footprints"), p) == "fixed":
        if "d_safe_margin_m" in derive:
            raise ParamSetError(f"{p}: [derive] d_safe_margin_m: only with d_safe = "
                                "\"footprints\"")
        return None
    m = derive.get("d_safe_margin_m", 0.0)
    if isinstance(m, bool) or not isinstance(m, (int, float)) or not math.isfinite(m) or m < 0:
        raise ParamSetError(f"{p}: [derive] d_safe_margin_m: a finite number >= 0 is required, "
                            f"got {m!r}")
    return float(m)
