"""The shared state of the stand-ins: the calls made, the clock, QLabs' actors, the HIL servers,
the real-time models.

A started real-time model (``run_model``) serves its car's HIL card on the TCP port of its
``-uri_hil`` argument, ``MODEL_START_S`` after its start; the stand-in ``quanser.hardware.HIL``
that pal opens finds it there, or fails as Quanser's does. The model drives its actor only if it
reaches QLabs: its ``-hostname`` is where QLabs listens (``QLABS_HOST``) and its actor is spawned;
otherwise it serves its card and reads nothing. A test can serve a model of its own on a port
(``serve``: anything with ``read`` and ``write`` as :class:`PlantModel`).

Assumed where Quanser's code does not say (the docs of Quanser's ``MultiAgent``, which copies the
model per car, suggest it): a model is known by its file name, and starting a name that runs
replaces the running one, as ``terminate_real_time_model`` stops a model by that name.
"""

from __future__ import annotations

import math
import os
import re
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

# What a test may change (reset() restores them):
QLABS_HOST = "localhost"  # where the stand-in QLabs listens
RT_SUPPORTED = True  # False: qvl's start and stop print a line and return None
MODEL_EXT = ".rt-linux_x86_64"  # the build quarc_run runs here (Quanser ships one per platform)
MODEL_START_S = 0.5  # a started model serves its HIL port this long after its start [world s]
UNREACHED_ACTORS: set[int] = set()  # actors QLabs does not move: their models reach nothing


@dataclass
class _Server:
    model: object
    up_s: float  # serving from this time on [world s]


SERVERS: dict[int, _Server] = {}  # hil port -> what serves it


RUNNING: dict[str, "PlantModel"] = {}  # model name (its path without the extension) -> model
STARTED: list["PlantModel"] = []  # every model that ran, in order


def reset() -> None:
    global QLABS_HOST, RT_SUPPORTED, MODEL_EXT, MODEL_START_S
    WALL[0] = False
    CALLS.clear()
    ACTORS.clear()
    SERVERS.clear()
    RUNNING.clear()
    STARTED.clear()
    NOW[0] = 0.0
    QLABS_HOST, RT_SUPPORTED = "localhost", True
    MODEL_EXT, MODEL_START_S = ".rt-linux_x86_64", 0.5
    UNREACHED_ACTORS.clear()


def run_model(name: str, actor: int, qlabs_host: str | None, arguments: str) -> None:
    """What ``quarc_run -D -r`` does with a QCar 2 workspace model: nothing if its file is not
    there; else it replaces a model of that name, and serves the ``-uri_hil`` port."""
    if not os.path.exists(name + MODEL_EXT):
        return
    stop_model(name)
    port = int(re.search(r"-uri_hil tcpip://localhost:(\d+)", arguments).group(1))
    model = PlantModel(actor, port, qlabs_host, name)
    RUNNING[name] = model
    STARTED.append(model)
    serve(port, model, MODEL_START_S)


def stop_model(name: str) -> None:
    model = RUNNING.pop(name, None)
    if model is not None and model.port in SERVERS and SERVERS[model.port].model is model:
        del SERVERS[model.port]


def driving(actor: int) -> "PlantModel | None":
    """The running model that moves ``actor`` in QLabs, if any."""
    for model in RUNNING.values():
        if model.actor == actor and model.reaches_qlabs():
            return model
    return None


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
    gyroscope, accelerometer and tach in counts/s (other). A model that does not reach QLabs
    reads zeros and moves nothing."""

    def __init__(self, actor: int, port: int, qlabs_host: str | None = "localhost",
                 name: str = "") -> None:
        self.actor, self.port, self.qlabs_host, self.name = actor, port, qlabs_host, name
        self.plant = SimulatedQCar2(seed=port, pwm_limit=1.0)  # pal clips to its own pwmLimit

    def reaches_qlabs(self) -> bool:
        return (self.qlabs_host == QLABS_HOST and self.actor in ACTORS
                and self.actor not in UNREACHED_ACTORS)

    def read(self, analog, encoder, other) -> None:
        if not self.reaches_qlabs():
            analog[:], encoder[:], other[:] = 0.0, 0, 0.0
            return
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
        if self.reaches_qlabs():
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
        for n, a in ACTORS.items():
            if n not in UNREACHED_ACTORS:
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
    model = driving(number)
    progress = a["progress"] if model is None else model.plant.true_position_m * WORLD_UNITS_PER_M
    x0, y0, _ = a["location"]
    yaw = a["rotation"][2]
    return [x0 + progress * math.cos(yaw), y0 + progress * math.sin(yaw), 0.0], list(a["rotation"])
