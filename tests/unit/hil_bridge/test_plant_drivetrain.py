"""The simulated drivetrain against the analytic first-order lag it is documented to be."""

import math

import pytest

from hil_bridge import DrivetrainParams, SensorParams, SimulatedQCar2
from tests.unit.hil_bridge.helpers import run, step_position_m, step_speed_mps

K, TAU = 5.0, 0.2  # the documented defaults, restated so that a changed default fails here


def ideal_car(**kwargs) -> SimulatedQCar2:
    return SimulatedQCar2(seed=0, sensors=SensorParams.ideal(), **kwargs)


def test_documented_defaults():
    d = DrivetrainParams()
    assert (d.gain_mps_per_throttle, d.time_constant_s, d.dead_band) == (K, TAU, 0.01)
    assert SimulatedQCar2(seed=0).pwmLimit == 0.3


def test_step_response_is_first_order():
    car = ideal_car()
    run(car, 0.2, TAU)  # target K u = 1.0 m/s
    assert car.true_speed_mps == pytest.approx(1.0 * (1 - math.exp(-1)), rel=1e-9)  # ~63%
    assert car.true_position_m == pytest.approx(step_position_m(K, 0.2, TAU, TAU), rel=1e-9)
    run(car, 0.2, 3.0 - TAU)
    assert car.true_speed_mps == pytest.approx(1.0, abs=1e-6)  # steady state K u
    assert car.true_position_m == pytest.approx(step_position_m(K, 0.2, TAU, 3.0), rel=1e-9)


@pytest.mark.parametrize("t_s", [0.05, 0.1, 0.4, 1.0])
def test_step_response_matches_at_many_times(t_s):
    car = ideal_car()
    run(car, 0.1, t_s)
    assert car.true_speed_mps == pytest.approx(step_speed_mps(K, 0.1, TAU, t_s), rel=1e-9)


def test_result_does_not_depend_on_step_size():
    cars = [ideal_car() for _ in range(3)]
    schedules = [[0.01] * 100, [1.0], [0.003, 0.25, 0.047, 0.5, 0.2]]
    for car, steps in zip(cars, schedules):
        car.write(0.25, 0.0)
        for dt in steps:
            car.advance(dt)
    x0 = cars[0].true_position_m
    for car in cars[1:]:
        assert car.true_position_m == pytest.approx(x0, rel=1e-12)
        assert car.true_speed_mps == pytest.approx(cars[0].true_speed_mps, rel=1e-12)
        assert car.time_s == pytest.approx(1.0, rel=1e-12)


def test_rest_with_zero_throttle_stays_exactly_at_rest():
    car = SimulatedQCar2(seed=3)  # default noise on
    for dt in (0.01, 0.5, 3.0):
        car.advance(dt)
        car.read()
        assert car.true_position_m == 0.0 and car.true_speed_mps == 0.0
        assert car.motorEncoder == 0 and car.motorTach == 0.0


def test_dead_band():
    still = ideal_car()
    run(still, 0.009, 2.0)
    assert still.true_position_m == 0.0 and still.true_speed_mps == 0.0
    run(still, -0.009, 1.0)
    assert still.true_position_m == 0.0
    moving = ideal_car()
    run(moving, 0.011, 2.0)
    assert moving.true_speed_mps == pytest.approx(K * 0.011, rel=1e-3)


def test_throttle_and_steering_are_clipped_like_pal():
    car = ideal_car()
    car.write(1.0, 1.0)
    assert (car.throttle, car.steering_rad) == (0.3, 0.6)
    car.write(-2.0, -5.0)
    assert (car.throttle, car.steering_rad) == (-0.3, -0.6)
    car.write(0.15, 0.2)
    assert (car.throttle, car.steering_rad) == (0.15, 0.2)
    run(car, 1.0, 4.0)
    assert car.true_speed_mps == pytest.approx(K * 0.3, rel=1e-6)  # not K * 1.0


def test_custom_pwm_limit():
    car = ideal_car(pwm_limit=0.2)
    run(car, 0.9, 4.0)
    assert car.true_speed_mps == pytest.approx(K * 0.2, rel=1e-6)


def test_negative_throttle_brakes_to_an_exact_stop_and_never_reverses():
    car = ideal_car()
    run(car, 0.2, 4.0)
    v0, x_before = car.true_speed_mps, car.true_position_m
    target = K * -0.1
    v_stop = DrivetrainParams().coast_stop_speed_mps
    # time for target + (v0 - target) e^{-t/tau} to fall to v_stop, where the car stops exactly
    t_stop = TAU * math.log((v0 - target) / (v_stop - target))
    run(car, -0.1, 0.01)
    assert car.true_speed_mps == pytest.approx(target + (v0 - target) * math.exp(-0.01 / TAU))
    steps = 1
    while car.true_speed_mps > 0.0:
        car.advance(0.01)
        steps += 1
    assert t_stop <= steps * 0.01 < t_stop + 0.01
    x_stopped = car.true_position_m
    assert x_stopped > x_before
    run(car, -0.3, 2.0)  # braking harder at rest: no reverse
    assert car.true_speed_mps == 0.0 and car.true_position_m == x_stopped
    car.read()
    assert car.accelerometer[0] == 0.0


def test_braking_is_faster_than_coasting():
    brake, coast = ideal_car(), ideal_car()
    for car in (brake, coast):
        run(car, 0.2, 2.0)
    run(brake, -0.1, 0.1)
    run(coast, 0.0, 0.1)
    assert brake.true_speed_mps < coast.true_speed_mps < 1.0


def test_coasting_stops_below_the_stop_speed_or_decays_for_ever_without_it():
    stops = ideal_car()
    creeps = ideal_car(drivetrain=DrivetrainParams(coast_stop_speed_mps=0.0))
    for car in (stops, creeps):
        run(car, 0.2, 2.0)
        run(car, 0.0, 5.0)
    assert stops.true_speed_mps == 0.0
    assert 0.0 < creeps.true_speed_mps < 1e-9


def test_accelerometer_reads_the_lag_acceleration():
    car = ideal_car()
    run(car, 0.2, 0.1)
    car.read()
    # dv/dt = (K u - v) / tau
    expected = (1.0 - step_speed_mps(K, 0.2, TAU, 0.1)) / TAU
    assert car.accelerometer[0] == pytest.approx(expected, rel=1e-9)
    assert car.accelerometer[1] == 0.0 and car.gyroscope.tolist() == [0.0, 0.0, 0.0]


@pytest.mark.parametrize("kwargs, key", [
    ({"gain_mps_per_throttle": 0.0}, "gain_mps_per_throttle"),
    ({"time_constant_s": -0.2}, "time_constant_s"),
    ({"dead_band": math.nan}, "dead_band"),
    ({"coast_stop_speed_mps": -1.0}, "coast_stop_speed_mps"),
])
def test_bad_drivetrain_values_name_the_field(kwargs, key):
    with pytest.raises(ValueError, match=key):
        DrivetrainParams(**kwargs)


def test_bad_arguments():
    with pytest.raises(ValueError, match="seed"):
        SimulatedQCar2(seed=-1)
    with pytest.raises(ValueError, match="pwm_limit"):
        SimulatedQCar2(seed=0, pwm_limit=1.5)
    car = ideal_car()
    with pytest.raises(ValueError, match="dt_s"):
        car.advance(-0.01)
    with pytest.raises(ValueError, match="throttle"):
        car.write(math.nan, 0.0)
    with pytest.raises(ValueError, match="LEDs"):
        car.write(0.0, 0.0, LEDs=[1, 0])
    assert car.throttle == 0.0
