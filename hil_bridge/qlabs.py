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
  ``qvl.real_time.QLabsRealTime().start_real_time_model(model, actorNumber, uriPort=...,
  additionalArguments="-uri_hil tcpip://localhost:PORT ...")``, the model
  ``$RTMODELS_DIR/QCar2/QCar2_Workspace_studio`` for a 0.1-scale car; each car gets a block of ten
  ports for its HIL card, cameras, lidar, GPS and LEDs, as ``qvl.multi_agent`` assigns them (from
  18800, ten per car; its model's URI port from 17011), and ``pal``'s QCar connects to its HIL
  port (``hilPort``, 18960 for a single car by default).

Neither ``qvl`` nor ``pal`` is on PyPI (they come with Quanser's installers and repositories):
they are imported here, lazily, and their absence is one clear :class:`QLabsUnavailableError`.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
from dataclasses import dataclass
from typing import Any

__all__ = ["QLabsUnavailableError", "QLabsScene", "CarPorts", "car_ports", "require_quanser",
           "QLABS_PORT", "WORLD_UNITS_PER_QCAR_M"]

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

    def start_model(self, actor_number: int, index: int) -> CarPorts:
        """Start the real-time model that gives spawned car ``actor_number`` its HIL card, on the
        ports of car ``index``; returns them (its HIL port is what ``pal`` connects to)."""
        root = os.environ.get("RTMODELS_DIR")
        if not root:
            raise QLabsUnavailableError("RTMODELS_DIR is not set: it names the folder of "
                                        "Quanser's real-time models (Quanser's installer sets it)")
        if self._rt is None:
            self._rt = _import("qvl.real_time").QLabsRealTime()
        ports = car_ports(index)
        model = os.path.join(root, *_RT_MODEL)
        self._rt.start_real_time_model(model, actorNumber=actor_number, uriPort=ports.uri,
                                       additionalArguments=ports.model_arguments())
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
        """Stop the models, remove the actors, disconnect (whatever happened before)."""
        try:
            if self._rt is not None:
                for model in self._models:
                    self._rt.terminate_real_time_model(model)
            if self._qlabs is not None:
                self._qlabs.destroy_all_spawned_actors()
        finally:
            if self._qlabs is not None:
                self._qlabs.close()
            self._qlabs = None
            self._cars.clear()
            self._models.clear()

