"""The context-manager contract and terminate behaviour, for any car and for the simulated one."""

import pytest

from hil_bridge import (CarTerminatedError, QCar2, SensorParams, SimulatedQCar2, ZeroOnExit,
                        stop_and_terminate)
from tests.unit.hil_bridge.helpers import run


class RecordingCar(ZeroOnExit):
    """A minimal QCar2 whose terminate() does NOT zero anything: only the contract can."""

    def __init__(self, write_error: BaseException | None = None) -> None:
        self.calls: list[tuple] = []
        self.write_error = write_error
        self.motorTach = 0.0
        self.motorEncoder = 0
        self.gyroscope = self.accelerometer = None
        self.motorCurrent = self.batteryVoltage = 0.0
        self.pwmLimit = 0.3

    def read(self) -> None:
        self.calls.append(("read",))

    def write(self, throttle, steering, LEDs=None):
        self.calls.append(("write", throttle, steering))
        if self.write_error is not None and (throttle, steering) == (0.0, 0.0):
            raise self.write_error

    def terminate(self) -> None:
        self.calls.append(("terminate",))


def test_exit_writes_zero_then_terminates_even_on_exception():
    car = RecordingCar()
    with pytest.raises(KeyError):  # not swallowed
        with car as entered:
            assert entered is car
            car.write(0.25, 0.4)
            raise KeyError("boom")
    assert car.calls == [("write", 0.25, 0.4), ("write", 0.0, 0.0), ("terminate",)]


def test_exit_without_exception():
    car = RecordingCar()
    with car:
        car.write(0.1, 0.0)
    assert car.calls[-2:] == [("write", 0.0, 0.0), ("terminate",)]


def test_terminate_runs_even_if_the_zero_write_fails():
    car = RecordingCar(write_error=OSError("link down"))
    with pytest.raises(OSError, match="link down"):
        stop_and_terminate(car)
    assert car.calls[-1] == ("terminate",)


def test_an_already_terminated_car_is_fine():
    car = RecordingCar(write_error=CarTerminatedError("already"))
    stop_and_terminate(car)  # no error
    assert car.calls == [("write", 0.0, 0.0), ("terminate",)]


def test_simulated_car_satisfies_the_protocol():
    assert isinstance(SimulatedQCar2(seed=0), QCar2)
    assert isinstance(RecordingCar(), QCar2)
    assert not isinstance(object(), QCar2)


def test_simulated_car_with_block_leaves_it_stopped_after_an_exception():
    car = SimulatedQCar2(seed=0, sensors=SensorParams.ideal())
    with pytest.raises(RuntimeError):
        with car:
            run(car, 0.3, 2.0)
            raise RuntimeError("controller crashed")
    assert car.is_terminated and car.throttle == 0.0 and car.steering_rad == 0.0
    v = car.true_speed_mps
    assert v > 1.0
    car.advance(3.0)  # the plant still runs and, with zero throttle, coasts to a stop
    assert car.true_speed_mps == 0.0


def test_terminate_ends_io_and_is_idempotent():
    car = SimulatedQCar2(seed=0)
    car.write(0.2, 0.3, LEDs=[1] * 8)
    car.terminate()
    car.terminate()
    assert (car.throttle, car.steering_rad, car.leds.tolist()) == (0.0, 0.0, [0.0] * 8)
    with pytest.raises(CarTerminatedError, match="terminate"):
        car.write(0.1, 0.0)
    with pytest.raises(CarTerminatedError, match="terminate"):
        car.read()
    assert car.throttle == 0.0
