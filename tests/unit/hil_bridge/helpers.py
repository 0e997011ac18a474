"""Shared helpers for the HIL bridge tests."""

from __future__ import annotations

import math

from hil_bridge import SimulatedQCar2


def run(car: SimulatedQCar2, throttle: float, duration_s: float, dt_s: float = 0.01) -> None:
    """Command ``throttle`` and advance ``car`` by ``duration_s`` in steps of ``dt_s``."""
    car.write(throttle, 0.0)
    steps = round(duration_s / dt_s)
    assert math.isclose(steps * dt_s, duration_s), "duration must be a multiple of dt"
    for _ in range(steps):
        car.advance(dt_s)


def step_speed_mps(gain: float, throttle: float, tau_s: float, t_s: float) -> float:
    """Analytic first-order step response from rest: v(t) = K u (1 - e^{-t/tau})."""
    return gain * throttle * (1.0 - math.exp(-t_s / tau_s))


def step_position_m(gain: float, throttle: float, tau_s: float, t_s: float) -> float:
    """Its integral from rest: x(t) = K u (t - tau (1 - e^{-t/tau}))."""
    return gain * throttle * (t_s - tau_s * (1.0 - math.exp(-t_s / tau_s)))
