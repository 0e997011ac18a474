"""Turning the game's acceleration into throttle: a PI loop on speed.

Quanser's own QCar examples track a desired speed with a PI controller from speed error to
throttle (``PID(Kp=0.1, Ki=1, uLimits=(-0.3, 0.3))``); the defaults are theirs.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["PIGains", "SpeedPI"]


@dataclass(frozen=True)
class PIGains:
    """PI gains and throttle limit (Quanser's example values)."""

    kp: float = 0.1       # throttle per (m/s) of speed error
    ki: float = 1.0       # throttle per (m/s * s)
    limit: float = 0.3    # |throttle| <= limit, the QCar's default pwmLimit


class SpeedPI:
    """PI speed controller with conditional integration (no wind-up while saturated)."""

    def __init__(self, gains: PIGains = PIGains()) -> None:
        self.gains = gains
        self.integral = 0.0

    def step(self, ref_mps: float, measured_mps: float, dt_s: float) -> float:
        """Throttle for one control period."""
        g = self.gains
        err = ref_mps - measured_mps
        trial = self.integral + err * dt_s
        u = g.kp * err + g.ki * trial
        if abs(u) <= g.limit or (u > g.limit and err < 0) or (u < -g.limit and err > 0):
            self.integral = trial
        u = g.kp * err + g.ki * self.integral
        return max(-g.limit, min(g.limit, u))

    def reset(self) -> None:
        self.integral = 0.0
