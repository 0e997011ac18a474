"""Quanser Interactive Labs (QLabs) through Quanser's ``qvl``: the scene of the paper's second stage.

The facts used here come from Quanser's own sources (``quanser/Quanser_Interactive_Labs_Resources``
and ``quanser/Quanser_Academic_Resources``, ``python/qvl``):

- ``qvl.qlabs.QuanserInteractiveLabs().open(host, timeout)`` connects to QLabs on TCP port 18000
  (fixed in qvl) and returns whether it did; ``destroy_all_spawned_actors()``; ``close()``;
- ``qvl.qcar2.QLabsQCar2(qlabs)`` is the QCar 2 actor (class 161):
  ``spawn_id(actorNumber, location, rotation, scale, configuration, waitForConfirmation)`` returns
  0 on success, a scale of 0.1 being a physical QCar's size; ``get_world_transform()`` returns
  ``(status, location, rotation, scale)``;
  ``set_velocity_and_request_state(forward, turn, headlights, left, right, brake, reverse)`` drives
  an actor with no real-time model; ``possess(camera)`` puts QLabs' view on it;
- units (:data:`WORLD_UNITS_PER_QCAR_M`, the one place): a 0.1-scale QCar 2 is placed, read back
  and driven in physical metres, as Quanser's own 0.1-scale example places one
  (``tutorials/multiagent_tutorial.py:65-75``: a 0.1-scale QCar 2 at ``[-.5, 0, 0]`` beside a
  scale-1 QBot Platform at ``[.15, -.3, 0]``) and as its Studio is measured (15 m x 14 m, QCars
  at scale 0.1); the "multiply physical QCar locations by 10" of ``qcar2.py``'s docstrings is for
  a scale-1 car, a full-size automobile (``qcar2_library.rst``). See docs/qlabs.md, "Units";
- a QCar 2 driven through ``pal`` needs its real-time model:
  ``qvl.real_time.QLabsRealTime().start_real_time_model(model, actorNumber, QLabsHostName=...,
  uriPort=..., additionalArguments="-uri_hil tcpip://localhost:PORT ...")``, the model
  ``$RTMODELS_DIR/QCar2/QCar2_Workspace_studio`` for a 0.1-scale car. As ``qvl.multi_agent``
  does, each car gets its own copy of that model, named by its actor number
  (``QCar2_Workspace_studio0``, ...), because ``terminate_real_time_model`` stops a model by name,
  and a block of ten ports for its HIL card, cameras, lidar, GPS and LEDs (from 18800, ten per car;
  its model's URI port from 17011); ``pal``'s QCar connects to its HIL port (``hilPort``, 18960
  for a single car by default). The model runs on this machine and finds QLabs at
  ``QLabsHostName`` (the scene's host);
- Quanser's code fails quietly: ``start_real_time_model`` returns None (after printing a line) on a
  platform it does not support, and its command's exit status is never read; pal prints its HIL
  errors and carries on. :class:`ResponseWatch` and ``PalQCar2``'s card check turn that into one
  :class:`CarNotRespondingError` (the limits in :class:`ResponseChecks`).

Neither ``qvl`` nor ``pal`` is on PyPI (they come with Quanser's installers and repositories):
they are imported here, lazily, and their absence is one clear :class:`QLabsUnavailableError`.
"""

from __future__ import annotations

import glob
import importlib
import importlib.util
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from hil_bridge import _checks
from hil_bridge.protocol import QCar2, ZeroOnExit

__all__ = ["QLabsUnavailableError", "CarNotRespondingError", "QLabsScene", "CarPorts", "car_ports",
           "require_quanser", "ResponseChecks", "ResponseWatch", "CommandedQCar", "QLABS_PORT",
           "WORLD_UNITS_PER_QCAR_M"]

QLABS_PORT = 18000  # fixed in qvl's QuanserInteractiveLabs.open
# QLabs world units per metre of the physical QCar, for a car spawned at scale 0.1: 1, as in
# Quanser's 0.1-scale example (tutorials/multiagent_tutorial.py:65-75; docs/qlabs.md, "Units").
# Speeds sent to an actor with no model use it too (an inference: no Quanser example drives a
# 0.1-scale actor by speed).
WORLD_UNITS_PER_QCAR_M = 1.0
_FIRST_PORT = 18800  # qvl.multi_agent: a counter from 18799, incremented before each use
_FIRST_URI_PORT = 17011  # qvl.multi_agent: 17010 + 1 per car
_PORTS_PER_CAR = 10  # hil, video0..3, video3d, lidar, gps, lidar ideal, led
_RT_MODEL = ("QCar2", "QCar2_Workspace_studio")  # the 0.1-scale QCar 2 (qvl.multi_agent)
_WHERE = ("Quanser's qvl comes with Quanser Interactive Labs (not on PyPI): "
          "https://github.com/quanser/Quanser_Interactive_Labs_Resources, python/qvl")


class QLabsUnavailableError(RuntimeError):
    """QLabs, qvl or a part of the virtual car cannot be reached; the message is one line."""


class CarNotRespondingError(QLabsUnavailableError):
    """A virtual car that does not answer: its model did not start, pal could not open its HIL
    card, or it did not move under its commands. The message names the car and its port.

    Parameters
    ----------
    car
        The car's name (``ego``, ``obstacle``).
    actor
        Its QLabs actor number.
    port
        Its model's HIL port; None for a car with no model (driven by speed commands).
    why
        What was seen.
    """

    def __init__(self, car: str, actor: int, port: int | None, why: str) -> None:
        where = f"HIL port {port}" if port is not None else "no model, speed commands"
        super().__init__(f"{car} (QCar 2 actor {actor}, {where}) does not respond: {why}")
        self.car = car
        self.port = port


@dataclass(frozen=True)
class ResponseChecks:
    """When a virtual car counts as not responding.

    Attributes
    ----------
    open_s
        How long a started model has to serve its HIL port, pal's attempts to open the card
        repeated meanwhile [s]. 10: ``start_real_time_model`` on Windows returns before the model
        runs (``start "..." quarc_run``), and Quanser's examples open the car by hand afterwards.
    retry_s
        Between two of those attempts [s] (pal prints a line for each that fails).
    bound_s
        Commanded time a car may stand still: its odometry must move ``min_motion_m`` before its
        commands have asked it to move for this long in all [s]. 2: the simulated QCar 2 moves
        1 mm within 0.1 s of the first such command; in the paper's cases the speed loop winds a
        standing car's throttle up by about 0.025 a second, so 2 s still lets through a car that
        starts only at 0.05 throttle, a sixth of pwmLimit, and fires 2.3 s into a 20 s case.
    scripted_bound_s
        Likewise for a car with no model, driven by speed commands [s]. 0.5: no drivetrain and no
        speed loop of ours stands between the command and QLabs moving the actor, and it must be
        shorter than the shortest scripted motion of the paper's cases (the fast-then-brake
        obstacle of 4C-4E moves for about 1 s).
    min_throttle
        The throttle [-] that counts as a command to move: 0.01, the simulated drivetrain's dead
        band (below it the simulated car does not move either).
    min_speed_mps
        Likewise for a car with no model: a commanded speed [QCar m/s].
    min_motion_m
        The motion that counts as a response [QCar m]: 1 mm, about 146 encoder counts, well above
        a settling car's jitter and far below a commanded car's first tenth of a second.
    """

    open_s: float = 10.0
    retry_s: float = 1.0
    bound_s: float = 2.0
    scripted_bound_s: float = 0.5
    min_throttle: float = 0.01
    min_speed_mps: float = 0.01
    min_motion_m: float = 0.001

    def __post_init__(self) -> None:
        for name in ("open_s", "retry_s", "bound_s", "scripted_bound_s", "min_throttle",
                     "min_speed_mps", "min_motion_m"):
            _checks.positive(f"ResponseChecks.{name}", getattr(self, name))


class ResponseWatch:
    """Whether one car answers its commands, from the start until it first moves.

    Only the start is watched: a car that moved once and is later held (by the other car, after a
    collision) is not a missing model.

    Parameters
    ----------
    car, actor, port
        As :class:`CarNotRespondingError` names them.
    checks
        The limits.
    """

    def __init__(self, car: str, actor: int, port: int | None,
                 checks: ResponseChecks = ResponseChecks()) -> None:
        self.car, self.actor, self.port = car, actor, port
        self.checks = checks
        self.moved = False
        self.pushed_s = 0.0  # commanded time without motion so far
        self._last_t: float | None = None

    def update(self, time_s: float, command: float, progress_m: float) -> None:
        """One sample: the command in force since the last sample (the last throttle written [-]
        for a car with a model, the last speed sent [QCar m/s] without), and the car's progress
        since the start [QCar m].

        Raises
        ------
        CarNotRespondingError
            Once the car has been commanded for ``bound_s`` without moving ``min_motion_m``.
        """
        if self.moved:
            return
        c = self.checks
        if abs(progress_m) >= c.min_motion_m:
            self.moved = True
            return
        model = self.port is not None
        threshold = c.min_throttle if model else c.min_speed_mps
        bound = c.bound_s if model else c.scripted_bound_s
        if self._last_t is not None and command >= threshold:
            self.pushed_s += time_s - self._last_t
        self._last_t = time_s
        if self.pushed_s >= bound - 1e-9:
            if model:
                why = (f"its odometry moved less than {c.min_motion_m * 1000:g} mm in "
                       f"{bound:g} s of throttle >= {threshold:g} (does its real-time model reach "
                       "QLabs and this actor?)")
            else:
                why = (f"QLabs moved it less than {c.min_motion_m * 1000:g} mm in {bound:g} s "
                       f"of speed commands >= {threshold:g} m/s")
            raise CarNotRespondingError(self.car, self.actor, self.port, why)


class CommandedQCar(ZeroOnExit):
    """A :class:`~hil_bridge.protocol.QCar2` that remembers the last throttle written to it (what
    :class:`ResponseWatch` asks of a car with a model); everything else passes through."""

    def __init__(self, car: QCar2) -> None:
        self.car = car
        self.last_throttle = 0.0

    @property
    def motorTach(self) -> float:
        """The car's, from its last read [m/s]."""
        return self.car.motorTach

    @property
    def motorEncoder(self) -> int:
        """The car's, from its last read [counts]."""
        return self.car.motorEncoder

    @property
    def gyroscope(self) -> npt.NDArray[np.float64]:
        """The car's, from its last read [rad/s]."""
        return self.car.gyroscope

    @property
    def accelerometer(self) -> npt.NDArray[np.float64]:
        """The car's, from its last read [m/s^2]."""
        return self.car.accelerometer

    @property
    def motorCurrent(self) -> float:
        """The car's, from its last read [A]."""
        return self.car.motorCurrent

    @property
    def batteryVoltage(self) -> float:
        """The car's, from its last read [V]."""
        return self.car.batteryVoltage

    @property
    def pwmLimit(self) -> float:
        """The car's throttle clip [-]."""
        return self.car.pwmLimit

    def read(self) -> None:
        """The car's ``read()``."""
        self.car.read()

    def write(self, throttle: float, steering: float,
              LEDs: npt.ArrayLike | None = None) -> None:  # noqa: N803 (Quanser's name)
        """The car's ``write()``; the throttle is kept once written."""
        self.car.write(throttle, steering, LEDs)
        self.last_throttle = float(throttle)

    def terminate(self) -> None:
        """The car's ``terminate()``."""
        self.car.terminate()


@dataclass(frozen=True)
class CarPorts:
    """The ports of one virtual QCar 2's real-time model."""

    hil: int
    video: tuple[int, int, int, int]
    video3d: int
    lidar: int
    gps: int
    lidar_ideal: int
    led: int
    uri: int

    def model_arguments(self) -> str:
        """The ``-uri_*`` arguments that give the model these ports."""
        v = self.video
        return (f"-uri_hil tcpip://localhost:{self.hil} "
                f"-uri_video0 tcpip://localhost:{v[0]} -uri_video1 tcpip://localhost:{v[1]} "
                f"-uri_video2 tcpip://localhost:{v[2]} -uri_video3 tcpip://localhost:{v[3]} "
                f"-uri_video3d tcpip://localhost:{self.video3d} "
                f"-uri_lidar tcpip://localhost:{self.lidar} -uri_gps tcpip://localhost:{self.gps} "
                f"-uri_lidar_ideal tcpip://localhost:{self.lidar_ideal} "
                f"-uri_led tcpip://localhost:{self.led}")


def car_ports(index: int) -> CarPorts:
    """The ports of the ``index``-th car (0, 1, ...), in ``qvl.multi_agent``'s order."""
    b = _FIRST_PORT + _PORTS_PER_CAR * index
    return CarPorts(b, (b + 1, b + 2, b + 3, b + 4), b + 5, b + 6, b + 7, b + 8, b + 9,
                    _FIRST_URI_PORT + index)


_PAL_WHERE = ("Quanser's pal comes with Quanser's installers and "
              "https://github.com/quanser/Quanser_Academic_Resources (0_libraries/python), not "
              "PyPI")


def require_quanser() -> None:
    """Check that ``qvl`` and ``pal`` can be imported, without importing them (pal's qcar module
    asks questions when imported).

    Raises
    ------
    QLabsUnavailableError
        Naming what is missing, and where it comes from.
    """
    for name, where in (("qvl.qlabs", _WHERE), ("qvl.qcar2", _WHERE), ("qvl.real_time", _WHERE),
                        ("pal.products.qcar", _PAL_WHERE)):
        try:
            found = importlib.util.find_spec(name) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            raise QLabsUnavailableError(f"the qlabs stage needs {name}, which is not installed: "
                                        f"{where}")


def _import(name: str) -> Any:
    try:
        return importlib.import_module(name)
    except ImportError as err:
        raise QLabsUnavailableError(f"cannot import {name} ({err}): {_WHERE}") from None


class QLabsScene:
    """The crossing in QLabs: QCar 2 actors at given poses, their real-time models, their poses.

    Parameters
    ----------
    host
        Where QLabs runs.
    timeout_s
        How long to wait for the connection.
    origin_m
        Where the conflict point lies in the QLabs world [QCar metres] (an open area of the
        world loaded in QLabs, e.g. its plane).
    """

    def __init__(self, host: str = "localhost", timeout_s: float = 10.0,
                 origin_m: tuple[float, float] = (0.0, 0.0)) -> None:
        self.host = host
        self.timeout_s = timeout_s
        self.origin_m = origin_m
        self._qlabs: Any = None
        self._qcar2: Any = None  # qvl.qcar2, once open
        self._cars: dict[int, Any] = {}
        self._models: list[str] = []
        self._copies: str | None = None  # the folder of the per-car model copies
        self._rt: Any = None

    def open(self) -> None:
        """Connect and clear the world of spawned actors.

        Raises
        ------
        QLabsUnavailableError
            Without qvl, or with no QLabs listening.
        """
        qlabs_mod = _import("qvl.qlabs")
        self._qcar2 = _import("qvl.qcar2")
        q = qlabs_mod.QuanserInteractiveLabs()
        if not q.open(self.host, timeout=self.timeout_s):
            raise QLabsUnavailableError(
                f"QLabs is not listening on {self.host}:{QLABS_PORT}: start Quanser Interactive "
                "Labs and open a world (its plane is free of obstacles)")
        self._qlabs = q
        q.destroy_all_spawned_actors()

    def spawn(self, actor_number: int, x_m: float, y_m: float, heading_rad: float) -> None:
        """Spawn a 0.1-scale QCar 2 at (x, y) [QCar metres from the origin], heading [rad]."""
        car = self._qcar2.QLabsQCar2(self._qlabs)
        ox, oy = self.origin_m
        k = WORLD_UNITS_PER_QCAR_M
        status = car.spawn_id(actor_number, [(ox + x_m) * k, (oy + y_m) * k, 0.0],
                              [0.0, 0.0, heading_rad], [0.1, 0.1, 0.1], 0, True)
        if status != 0:
            raise QLabsUnavailableError(f"QLabs refused to spawn QCar 2 number {actor_number} "
                                        f"(spawn_id status {status})")
        self._cars[actor_number] = car

    def start_model(self, actor_number: int, index: int, car: str = "") -> CarPorts:
        """Start the real-time model that gives spawned car ``actor_number`` its HIL card, on the
        ports of car ``index``; returns them (its HIL port is what ``pal`` connects to).

        The model is a copy of ``$RTMODELS_DIR/QCar2/QCar2_Workspace_studio`` (each of its
        platform builds) named for this car, ``QCar2_Workspace_studio<actor>``, as Quanser's
        ``MultiAgent`` copies it, in a folder of this scene's own that :meth:`close` removes; it
        finds QLabs at this scene's host.

        Raises
        ------
        QLabsUnavailableError
            Without ``RTMODELS_DIR`` or the model in it.
        CarNotRespondingError
            If qvl returns None for the start (it prints why: a platform it cannot run models on).
        """
        root = os.environ.get("RTMODELS_DIR")
        if not root:
            raise QLabsUnavailableError("RTMODELS_DIR is not set: it names the folder of "
                                        "Quanser's real-time models (Quanser's installer sets it)")
        base = os.path.join(root, *_RT_MODEL)
        builds = sorted(glob.glob(glob.escape(base) + ".rt-*"))
        if not builds:
            raise QLabsUnavailableError(f"there is no {base}.rt-* (the 0.1-scale QCar 2's "
                                        "real-time model, in Quanser's RTMODELS_DIR)")
        if self._rt is None:
            self._rt = _import("qvl.real_time").QLabsRealTime()
        if self._copies is None:
            self._copies = tempfile.mkdtemp(prefix="gt_sumo_qlabs_models_")
        model = os.path.join(self._copies, f"{_RT_MODEL[1]}{actor_number}")
        for build in builds:
            shutil.copyfile(build, model + build[len(base):])
        ports = car_ports(index)
        command = self._rt.start_real_time_model(model, actorNumber=actor_number,
                                                 QLabsHostName=self.host, uriPort=ports.uri,
                                                 additionalArguments=ports.model_arguments())
        if command is None:
            raise CarNotRespondingError(
                car or f"car {index}", actor_number, ports.hil,
                "qvl's start_real_time_model returned None for its model (qvl printed why: it "
                "cannot run QLabs' real-time models on this platform)")
        self._models.append(model)
        return ports

    def drive(self, actor_number: int, speed_mps: float) -> None:
        """Drive a car that has no model straight at ``speed_mps`` [QCar m/s]."""
        self._cars[actor_number].set_velocity_and_request_state(
            speed_mps * WORLD_UNITS_PER_QCAR_M, 0.0, False, False, False, speed_mps <= 0.0, False)

    def pose(self, actor_number: int) -> tuple[float, float, float]:
        """A car's (x, y) [QCar metres from the origin] and heading [rad], as QLabs has it."""
        status, loc, rot, _ = self._cars[actor_number].get_world_transform()
        if not status:
            raise QLabsUnavailableError(f"QLabs did not report QCar 2 number {actor_number}")
        ox, oy = self.origin_m
        k = WORLD_UNITS_PER_QCAR_M
        return loc[0] / k - ox, loc[1] / k - oy, float(rot[2])

    def watch(self, actor_number: int) -> None:
        """Put QLabs' view on a car (its trailing camera)."""
        self._cars[actor_number].possess(7)  # QLabsQCar2.CAMERA_TRAILING

    def close(self) -> None:
        """Stop the models by name, remove their copies and the actors, disconnect (whatever
        happened before). A model qvl could not stop is named on stderr."""
        unstopped: list[str] = []
        try:
            if self._rt is not None:
                for model in self._models:
                    if self._rt.terminate_real_time_model(model) is None:
                        unstopped.append(model)
            if self._qlabs is not None:
                self._qlabs.destroy_all_spawned_actors()
        finally:
            if self._qlabs is not None:
                self._qlabs.close()
            self._qlabs = None
            self._cars.clear()
            self._models.clear()
            if self._copies is not None:
                shutil.rmtree(self._copies, ignore_errors=True)
                self._copies = None
            for model in unstopped:
                print(f"warning: qvl could not stop the real-time model {os.path.basename(model)} "
                      "(terminate_real_time_model returned None): stop it with quarc_run -q",
                      file=sys.stderr)
