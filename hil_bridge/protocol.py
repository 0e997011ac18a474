"""The car interface the HIL bridge speaks, modelled on Quanser's ``pal.products.qcar.QCar``.

Anything with these members can be driven by the bridge: :class:`~hil_bridge.plant.SimulatedQCar2`
(the simulated plant) and :class:`~hil_bridge.pal_adapter.PalQCar2` (Quanser's real or virtual car).
The member names keep Quanser's camelCase so that code written against ``pal`` reads the same.

The context-manager contract lives here once (:func:`stop_and_terminate`, :class:`ZeroOnExit`):
leaving a ``with`` block, whatever happened inside it, commands zero throttle and zero steering
and then terminates the car, so that no exception can leave a motor running.
"""

from __future__ import annotations

from types import TracebackType
from typing import Protocol, Self, runtime_checkable

import numpy as np
import numpy.typing as npt

__all__ = ["QCar2", "CarTerminatedError", "stop_and_terminate", "ZeroOnExit"]


class CarTerminatedError(RuntimeError):
    """Raised by ``read()`` / ``write()`` on a car whose ``terminate()`` has been called."""


@runtime_checkable
class QCar2(Protocol):
    """A QCar 2 as the bridge sees it (the subset of ``pal.products.qcar.QCar`` it uses).

    The readings are declared read-only: the bridge only reads them, and a plain attribute
    satisfies a read-only protocol member. They hold the values of the last ``read()``.

    Attributes
    ----------
    motorTach
        Car speed estimated from the motor encoder [m/s].
    motorEncoder
        Motor encoder position [counts], 4x quadrature.
    gyroscope
        Angular rates about x, y, z [rad/s], shape (3,).
    accelerometer
        Specific force along x (forward), y, z [m/s^2], shape (3,).
    motorCurrent
        Motor current [A].
    batteryVoltage
        Battery voltage [V].
    pwmLimit
        Throttle clip: ``write`` saturates throttle to +/- this [-].
    """

    @property
    def motorTach(self) -> float: ...

    @property
    def motorEncoder(self) -> int: ...

    @property
    def gyroscope(self) -> npt.NDArray[np.float64]: ...

    @property
    def accelerometer(self) -> npt.NDArray[np.float64]: ...

    @property
    def motorCurrent(self) -> float: ...

    @property
    def batteryVoltage(self) -> float: ...

    @property
    def pwmLimit(self) -> float: ...

    def read(self) -> None:
        """Sample the sensors into the reading attributes."""
        ...

    def write(self, throttle: float, steering: float,
              LEDs: npt.ArrayLike | None = None) -> None:  # noqa: N803 (Quanser's name)
        """Command throttle [-] (clipped to +/- pwmLimit), steering [rad] (clipped to +/- 0.6)."""
        ...

    def terminate(self) -> None:
        """Stop the car (zero throttle and steering) and release it. Idempotent."""
        ...

    def __enter__(self) -> Self: ...

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> bool | None: ...


def stop_and_terminate(car: QCar2) -> None:
    """Command zero throttle and zero steering, then terminate ``car``, whatever happens.

    ``terminate()`` runs even if the zero write raises; the write's error then propagates (after
    the car is terminated). A car that is already terminated is terminated again (``terminate`` is
    idempotent) and its :class:`CarTerminatedError` on the zero write is ignored, because its own
    ``terminate()`` already left it at zero.

    Parameters
    ----------
    car
        Any object that satisfies :class:`QCar2`.
    """
    try:
        car.write(0.0, 0.0)
    except CarTerminatedError:
        pass
    finally:
        car.terminate()


class ZeroOnExit:
    """Mixin: the context-manager contract of :class:`QCar2` for any class with write/terminate.

    ``__enter__`` returns the car; ``__exit__`` calls :func:`stop_and_terminate` and never
    swallows the exception that ended the ``with`` block.
    """

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        stop_and_terminate(self)  # type: ignore[arg-type]  # the subclass supplies the protocol
