"""The :class:`~hil_bridge.protocol.QCar2` protocol over Quanser's ``pal.products.qcar.QCar``.

Quanser's ``pal`` is not on PyPI (it ships with Quanser's installers), so it is imported lazily,
in the constructor only: importing ``hil_bridge`` never imports it. Clipping stays Quanser's job:
the adapter passes throttle and steering through unchanged, refusing only non-finite values, which
pal's ``np.clip`` would pass on to the motor as NaN.

pal's ``read()`` leaves numpy values in its attributes (scalars for the tach, current and voltage,
a one-element array for the encoder, views into its read buffers for the IMU; before the first
read, one-element arrays); the adapter mirrors them as plain floats, an int and copied arrays.

pal never raises when its car is missing: ``QCar()`` catches the ``HILError`` of opening the HIL
card, prints it and carries on with a card that is not valid, and ``read()``/``write()`` do the
same on every call (``pal/products/qcar.py:91-94, :344-345, :419-420`` in Quanser's academic
resources). The adapter asks pal's card (``card.is_valid()``, which pal itself checks before
configuring it) and raises :class:`CardNotOpenError` instead of driving a car that is not there.

``import pal.products.qcar`` itself runs Quanser's configuration check, which on a machine that is
not the car asks on stdin whether the virtual car is a QCar 1 or 2 (at every import in Quanser's
current code; only when ``qcar_config.json`` is missing in older copies). With
``virtual_qcar2=True`` the adapter writes that file first (with pal's own check) and answers "2".
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
import io
import os
import sys
from types import ModuleType
from typing import Any, Iterator

import numpy as np
import numpy.typing as npt

from hil_bridge import _checks
from hil_bridge.constants import DEFAULT_FREQUENCY_HZ, DEFAULT_HIL_PORT, DEFAULT_PWM_LIMIT
from hil_bridge.protocol import CarTerminatedError, ZeroOnExit

__all__ = ["PalQCar2", "QCarUnavailableError", "CardNotOpenError"]

_PAL_QCAR_MODULE = "pal.products.qcar"


class QCarUnavailableError(RuntimeError):
    """Quanser's ``pal`` cannot be imported, or it found no QCar."""


class CardNotOpenError(QCarUnavailableError):
    """pal could not open the car's HIL card (for a virtual car: nothing serves its HIL port yet).

    Attributes
    ----------
    hil_port
        The port pal tried (None for the physical car's own card).
    """

    def __init__(self, message: str, hil_port: int | None) -> None:
        super().__init__(message)
        self.hil_port = hil_port


@contextlib.contextmanager
def _stdin_answering(text: str) -> Iterator[None]:
    """``input()`` reads ``text`` instead of waiting on the terminal; its prompts are kept off
    stdout (anything else printed meanwhile is passed on)."""
    saved = sys.stdin
    sys.stdin = io.StringIO(text)
    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out):
            yield
    finally:
        sys.stdin = saved
        rest = out.getvalue().replace(_PROMPT, "")
        if rest.strip():
            sys.stdout.write(rest)


def _virtual_qcar2_config() -> None:
    """Write pal's ``qcar_config.json`` for a virtual QCar 2 if it is missing, with pal's own
    ``QCar_check`` (answered "2", the virtual QCar 2), so that importing ``pal.products.qcar``
    finds it. The file lives beside pal's ``qcar.py``."""
    spec = importlib.util.find_spec("pal.products")
    folder = next(iter(spec.submodule_search_locations or ()), None) if spec else None
    if folder is None or os.path.exists(os.path.join(folder, "qcar_config.json")):
        return
    with _stdin_answering(_VIRTUAL_QCAR2):
        importlib.import_module("pal.products.qcar_config").QCar_check(False)


_VIRTUAL_QCAR2 = "2\n" * 4  # the answer to pal's question:
_PROMPT = "Would you like to use virtual QCar1 or QCar2? (enter 1 or 2)"


def _import_pal_qcar(virtual_qcar2: bool = False) -> ModuleType:
    try:
        if virtual_qcar2:
            _virtual_qcar2_config()
            # Quanser's current pal asks at every import on a machine that is not a car, file or
            # not: the answer is given on stdin, so a headless run never waits on it
            with _stdin_answering(_VIRTUAL_QCAR2):
                return importlib.import_module(_PAL_QCAR_MODULE)
        return importlib.import_module(_PAL_QCAR_MODULE)
    except ImportError as err:
        raise QCarUnavailableError(
            f"Quanser's pal package is not installed: {err}. It comes with Quanser's installers "
            "(it is not on PyPI; https://github.com/quanser/Quanser_Academic_Resources, "
            "0_libraries/python); without it, use hil_bridge.SimulatedQCar2.") from err
    except OSError as err:
        # pal's module body calls os.getlogin(), which needs a login terminal
        raise QCarUnavailableError(
            f"Quanser's pal failed to import ({err}): its qcar module calls os.getlogin(), which "
            "needs a login terminal; run from one") from err
    except Exception as err:
        # pal's module body does hardware and config checks (HILError on a bad config): the car
        # is unavailable, not a bug.
        raise QCarUnavailableError(
            f"Quanser's pal package is installed but failed to import: {err!r}") from err


def _first_float(value: Any) -> float:
    return float(np.asarray(value, dtype=np.float64).reshape(-1)[0])


def _vector3(value: Any) -> npt.NDArray[np.float64]:
    # A copy: pal's attributes are views into buffers it overwrites on the next read.
    return np.array(value, dtype=np.float64).reshape(3)


class PalQCar2(ZeroOnExit):
    """Quanser's real (or virtual) QCar 2 through ``pal``, as a :class:`~hil_bridge.protocol.QCar2`.

    Parameters
    ----------
    read_mode
        pal's ``readMode``: 0 immediate I/O, 1 task-based I/O.
    frequency_hz
        pal's ``frequency``: sample rate of task-based I/O [Hz].
    pwm_limit
        pal's ``pwmLimit``: throttle clip [-].
    steering_bias_rad
        pal's ``steeringBias``: offset added to the steering command [rad].
    hil_port
        pal's ``hilPort``: TCP port of the virtual car's HIL card.
    virtual_qcar2
        A virtual QCar 2 (in QLabs): pal's ``qcar_config.json`` is written first if missing, and
        pal's question on stdin (QCar 1 or 2) is answered "2", so a headless run never waits.

    Raises
    ------
    QCarUnavailableError
        If ``pal.products.qcar`` cannot be imported, or pal reports that it found no QCar.
    CardNotOpenError
        If pal could not open the car's HIL card (it prints why and would carry on).
    """

    def __init__(self, *, read_mode: int = 0, frequency_hz: float = DEFAULT_FREQUENCY_HZ,
                 pwm_limit: float = DEFAULT_PWM_LIMIT, steering_bias_rad: float = 0.0,
                 hil_port: int = DEFAULT_HIL_PORT, virtual_qcar2: bool = False) -> None:
        if read_mode not in (0, 1):
            raise ValueError(f"read_mode must be 0 or 1, got {read_mode!r}")
        qcar_module = _import_pal_qcar(virtual_qcar2)
        self._car: Any = qcar_module.QCar(
            readMode=read_mode, frequency=frequency_hz, pwmLimit=pwm_limit,
            steeringBias=steering_bias_rad, hilPort=hil_port)
        # pal prints "No QCar found!" and returns a half-built object when its config says
        # carType 0; fail here rather than with an AttributeError on the first write.
        if getattr(self._car, "carType", None) == 0:
            raise QCarUnavailableError("Quanser's pal found no QCar (carType 0 in qcar_config.json)")
        card = getattr(self._car, "card", None)
        if card is not None and not card.is_valid():
            physical = bool(getattr(self._car, "hardware", False))
            where = "the car's own HIL card" if physical else f"HIL port {hil_port}"
            raise CardNotOpenError(
                f"Quanser's pal could not open {where} (pal printed why"
                + ("" if physical else "; no real-time model serves that port") + ")",
                None if physical else hil_port)
        self._pwm_limit = float(pwm_limit)
        self._terminated = False
        self.motorTach: float = 0.0
        self.motorEncoder: int = 0
        self.gyroscope: npt.NDArray[np.float64] = np.zeros(3)
        self.accelerometer: npt.NDArray[np.float64] = np.zeros(3)
        self.motorCurrent: float = 0.0
        self.batteryVoltage: float = 0.0

    @property
    def pwmLimit(self) -> float:
        """The throttle clip the car was opened with [-] (pal sets it on the card at start)."""
        return self._pwm_limit

    @property
    def is_terminated(self) -> bool:
        """Whether ``terminate()`` has been called."""
        return self._terminated

    def read(self) -> None:
        """Forward to pal's ``read()`` and mirror its readings.

        Raises
        ------
        CarTerminatedError
            After ``terminate()`` (pal's card is closed).
        """
        if self._terminated:
            raise CarTerminatedError("PalQCar2.read() after terminate(): the card is closed")
        car = self._car
        car.read()
        self.motorTach = _first_float(car.motorTach)
        self.motorEncoder = int(np.asarray(car.motorEncoder).reshape(-1)[0])
        self.gyroscope = _vector3(car.gyroscope)
        self.accelerometer = _vector3(car.accelerometer)
        self.motorCurrent = _first_float(car.motorCurrent)
        self.batteryVoltage = _first_float(car.batteryVoltage)

    def write(self, throttle: float, steering: float,
              LEDs: npt.ArrayLike | None = None) -> None:  # noqa: N803 (Quanser's name)
        """Forward a command to pal's ``write()`` unchanged (pal clips it).

        Parameters
        ----------
        throttle
            PWM duty fraction [-].
        steering
            Steering angle [rad].
        LEDs
            LED values as pal takes them, or None.

        Raises
        ------
        CarTerminatedError
            After ``terminate()``.
        ValueError
            If throttle or steering is not finite (nothing is sent).
        """
        if self._terminated:
            raise CarTerminatedError("PalQCar2.write() after terminate(): the card is closed")
        u = _checks.finite("throttle", throttle)
        delta = _checks.finite("steering", steering)
        self._car.write(u, delta, LEDs)

    def terminate(self) -> None:
        """Forward to pal's ``terminate()`` (zero command, close the card) once. Idempotent."""
        if self._terminated:
            return
        try:
            self._car.terminate()
        finally:
            # Even if pal raised: its card is in an unknown state and must not be written again.
            self._terminated = True
