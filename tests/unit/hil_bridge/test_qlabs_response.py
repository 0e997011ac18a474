"""When a virtual car counts as not responding (hil_bridge.qlabs.ResponseWatch)."""

import math

import pytest

from hil_bridge import SimulatedQCar2, stop_and_terminate
from hil_bridge.qlabs import CarNotRespondingError, CommandedQCar, ResponseChecks, ResponseWatch

CHECKS = ResponseChecks(bound_s=1.0, scripted_bound_s=0.3, min_throttle=0.05, min_speed_mps=0.1,
                        min_motion_m=0.002)


def _feed(watch: ResponseWatch, samples) -> float | None:
    """Feed (time, command, progress) samples; the time the watch raised at, or None."""
    for t, command, progress in samples:
        try:
            watch.update(t, command, progress)
        except CarNotRespondingError:
            return t
    return None


def test_it_fires_once_the_commanded_time_without_motion_reaches_the_bound():
    watch = ResponseWatch("ego", 0, 18800, CHECKS)
    # a sample's command is the one in force since the sample before: pushed 0-0.5 s, idle
    # 0.5-1 s, pushed 1-1.5 s
    samples = [(0.0, 0.0, 0.0), (0.5, 0.1, 0.0), (1.0, 0.0, 0.0), (1.5, 0.1, 0.0),
               (2.0, 0.1, 0.0)]
    assert _feed(watch, samples) == 1.5
    assert watch.pushed_s == pytest.approx(1.0)


def test_commands_below_the_threshold_do_not_count():
    watch = ResponseWatch("ego", 0, 18800, CHECKS)
    assert _feed(watch, [(0.01 * k, 0.049, 0.0) for k in range(1000)]) is None
    assert watch.pushed_s == 0.0


def test_a_car_that_moved_once_is_not_watched_any_more():
    # a car held later (by the other car, after a collision) is not a missing model
    watch = ResponseWatch("ego", 0, 18800, CHECKS)
    samples = [(0.0, 0.3, 0.0), (0.5, 0.3, 0.002)] + [(1.0 + k, 0.3, 0.002) for k in range(5)]
    assert _feed(watch, samples) is None and watch.moved


def test_motion_below_the_threshold_is_no_response():
    watch = ResponseWatch("ego", 0, 18800, CHECKS)
    assert _feed(watch, [(0.1 * k, 0.3, 0.0019) for k in range(20)]) == pytest.approx(1.0)


def test_a_car_without_a_model_is_watched_on_its_speed_commands_with_its_own_bound():
    watch = ResponseWatch("obstacle", 1, None, CHECKS)
    assert _feed(watch, [(0.1 * k, 0.09, 0.0) for k in range(30)]) is None  # below 0.1 m/s
    with pytest.raises(CarNotRespondingError, match=r"^obstacle \(QCar 2 actor 1, no model, "
                       r"speed commands\) does not respond: QLabs moved it less than 2 mm in "
                       r"0.3 s of speed commands >= 0.1 m/s$"):
        _feed_raising(watch, [(3.0 + 0.1 * k, 0.2, 0.0) for k in range(20)])
    assert watch.pushed_s == pytest.approx(0.3)


def _feed_raising(watch, samples):
    for s in samples:
        watch.update(*s)


def test_the_message_names_the_car_and_its_port():
    watch = ResponseWatch("ego", 0, 18800, CHECKS)
    with pytest.raises(CarNotRespondingError) as e:
        _feed_raising(watch, [(0.5 * k, 0.3, 0.0) for k in range(4)])
    assert str(e.value) == ("ego (QCar 2 actor 0, HIL port 18800) does not respond: its odometry "
                            "moved less than 2 mm in 1 s of throttle >= 0.05 (does its real-time "
                            "model reach QLabs and this actor?)")
    assert (e.value.car, e.value.port) == ("ego", 18800)


@pytest.mark.parametrize("field", ["open_s", "retry_s", "bound_s", "scripted_bound_s",
                                   "min_throttle", "min_speed_mps", "min_motion_m"])
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf])
def test_checks_must_be_finite_and_positive(field, value):
    with pytest.raises(ValueError, match=field):
        ResponseChecks(**{field: value})


def test_the_commanded_car_keeps_the_last_throttle_and_passes_everything_through():
    plant = SimulatedQCar2(seed=0)
    car = CommandedQCar(plant)
    car.write(0.2, 0.1)
    assert car.last_throttle == 0.2 and plant.throttle == 0.2 and plant.steering_rad == 0.1
    plant.advance(0.5)
    car.read()
    assert car.motorEncoder == plant.motorEncoder > 0 and car.motorTach == plant.motorTach
    assert car.pwmLimit == plant.pwmLimit
    stop_and_terminate(car)
    assert car.last_throttle == 0.0 and plant.is_terminated
