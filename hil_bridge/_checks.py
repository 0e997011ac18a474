"""Argument checks shared by the configuration dataclasses (private)."""

from __future__ import annotations

import math
from numbers import Real


def finite(name: str, value: object) -> float:
    """Return ``value`` as a float, or raise ValueError naming ``name`` if it is not a finite real."""
    # bool is a Real subclass; a flag passed as a number is a bug, not a 0/1.
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(float(value)):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return float(value)


def positive(name: str, value: object) -> float:
    """Like :func:`finite`, and also require ``value > 0``."""
    v = finite(name, value)
    if v <= 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return v


def non_negative(name: str, value: object) -> float:
    """Like :func:`finite`, and also require ``value >= 0``."""
    v = finite(name, value)
    if v < 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return v
