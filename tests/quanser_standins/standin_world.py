"""The shared state of the stand-ins: the calls made, the actors, the clock, the plants."""

from __future__ import annotations

import math
import time

WALL = [True]  # move with the wall clock (a command-line run); a test that drives the clock: False
_LAST = [time.perf_counter()]
CALLS: list[tuple] = []
ACTORS: dict[int, dict] = {}  # actor number -> pose, speed, its hil port if it has a model
PORTS: dict[int, int] = {}  # hil port -> actor number
CARS: dict[int, object] = {}  # hil port -> stand-in pal QCar
NOW = [0.0]


def reset() -> None:
    WALL[0] = False
    CALLS.clear()
    ACTORS.clear()
    PORTS.clear()
    CARS.clear()
    NOW[0] = 0.0


def advance(dt: float) -> None:
    """Move time on: every plant, and every scripted actor at its commanded speed."""
    steps = max(1, int(round(dt / 0.001)))
    h = dt / steps
    for _ in range(steps):
        for car in CARS.values():
            car.plant.advance(h)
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
    if a.get("hil") is not None and a["hil"] in CARS:
        progress = CARS[a["hil"]].plant.true_position_m * 10.0  # QLabs units: QCar m x 10
    x0, y0, _ = a["location"]
    yaw = a["rotation"][2]
    return [x0 + progress * math.cos(yaw), y0 + progress * math.sin(yaw), 0.0], list(a["rotation"])
