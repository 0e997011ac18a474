"""The shared state of the stand-ins: the calls made, the clock, QLabs' actors, the HIL servers.

A started real-time model serves its car's HIL card on a TCP port (``serve``); the stand-in
``quanser.hardware.HIL`` that pal opens finds it there, or fails as Quanser's does. A test can
serve a model of its own on a port (anything with ``read`` and ``write`` as :class:`PlantModel`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from hil_bridge import SimulatedQCar2

# How the stand-in QLabs places a 0.1-scale QCar 2, stated here on its own (not taken from the
# project's hil_bridge.qlabs, so that a test fails if either side changes): one world unit is a
# metre of the physical car, as in Quanser's 0.1-scale example (Quanser_Interactive_Labs_Resources,
# tutorials/multiagent_tutorial.py:65-75). A speed command moves an actor that many units a second.
WORLD_UNITS_PER_M = 1.0

WALL = [True]  # move with the wall clock (a command-line run); a test that drives the clock: False
_LAST = [time.perf_counter()]
CALLS: list[tuple] = []
ACTORS: dict[int, dict] = {}  # actor number -> spawn pose, scripted speed and progress
NOW = [0.0]


@dataclass
class _Server:
    model: object
    up_s: float  # serving from this time on [world s]


SERVERS: dict[int, _Server] = {}  # hil port -> what serves it


def reset() -> None:
    WALL[0] = False
    CALLS.clear()
    ACTORS.clear()
    SERVERS.clear()
    NOW[0] = 0.0


def serve(port: int, model: object, after_s: float = 0.0) -> None:
    """Serve a HIL card on ``port`` from ``after_s`` [world s] after now on."""
    SERVERS[port] = _Server(model, NOW[0] + after_s)


def server(port: int) -> object | None:
    """What serves ``port`` now, if anything."""
    sync()
    s = SERVERS.get(port)
    return s.model if s is not None and NOW[0] >= s.up_s else None


class PlantModel:
    """A QCar 2 workspace model: the car's HIL card on its port, a simulated QCar 2 moving its
    actor. Readings go out on pal's channels: current and voltage (analog), the encoder, and
    gyroscope, accelerometer and tach in counts/s (other)."""

    def __init__(self, actor: int, port: int) -> None:
        self.actor = actor
        self.plant = SimulatedQCar2(seed=port, pwm_limit=1.0)  # pal clips to its own pwmLimit

    def read(self, analog, encoder, other) -> None:
        p = self.plant
        p.read()
        analog[:] = (p.motorCurrent, p.batteryVoltage)
        encoder[0] = p.motorEncoder
        other[0:3] = p.gyroscope
        other[3:6] = p.accelerometer
        other[6] = p.motorTach / _CPS_TO_MPS

    def write(self, throttle: float, steering: float) -> None:
        self.plant.write(throttle, steering)

    def advance(self, dt: float) -> None:
        self.plant.advance(dt)


# The QCar 2's encoder distance per count (Quanser's figures: 720 lines, 4x quadrature, the gear
# ratio and wheel radius of qcar_config.py): the tach channel's counts/s -> m/s.
_CPS_TO_MPS = 2.0 * math.pi * 0.033 * (13.0 * 19.0) / (70.0 * 37.0) / (720 * 4)


def advance(dt: float) -> None:
    """Move time on: every served model, and every scripted actor at its commanded speed."""
    steps = max(1, int(round(dt / 0.001)))
    h = dt / steps
    for _ in range(steps):
        for s in SERVERS.values():
            if NOW[0] >= s.up_s and hasattr(s.model, "advance"):
                s.model.advance(h)
        for a in ACTORS.values():
            if a.get("hil") is None:
                a["progress"] += a["speed"] * h
        NOW[0] += h


def sync() -> None:
    """In a wall-clock run, move time on to now."""
    if WALL[0]:
        now = time.perf_counter()
        if now > _LAST[0]:
            advance(now - _LAST[0])
        _LAST[0] = now


def pose(number: int) -> tuple[list[float], list[float]]:
    sync()
    a = ACTORS[number]
    progress = a["progress"]
    model = server(a["hil"]) if a.get("hil") is not None else None
    if isinstance(model, PlantModel):
        progress = model.plant.true_position_m * WORLD_UNITS_PER_M
    x0, y0, _ = a["location"]
    yaw = a["rotation"][2]
    return [x0 + progress * math.cos(yaw), y0 + progress * math.sin(yaw), 0.0], list(a["rotation"])
