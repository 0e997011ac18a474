"""Encoder, tach, noise, latency and seeding of the simulated QCar 2."""

import math

import numpy as np
import pytest

from hil_bridge import SensorParams, SimulatedQCar2
from hil_bridge.constants import METRES_PER_ENCODER_COUNT as M_PER_COUNT
from tests.unit.hil_bridge.helpers import run, step_position_m

K, TAU = 5.0, 0.2


def sensors(**overrides) -> SensorParams:
    """Ideal sensors with some fields replaced."""
    base = SensorParams.ideal()
    fields = {f: getattr(base, f) for f in base.__dataclass_fields__}
    return SensorParams(**{**fields, **overrides})


def readings(car: SimulatedQCar2) -> np.ndarray:
    car.read()
    return np.concatenate([[car.motorTach, float(car.motorEncoder)], car.gyroscope,
                           car.accelerometer])


def drive(car: SimulatedQCar2, n_steps: int = 300, dt_s: float = 0.01) -> np.ndarray:
    """A throttle schedule (accelerate, hold, brake) with one reading per step."""
    out = []
    for k in range(n_steps):
        car.write(0.2 if k < n_steps // 2 else -0.05, 0.0)
        car.advance(dt_s)
        out.append(readings(car))
    return np.array(out)


def test_ideal_has_every_error_off():
    s = SensorParams.ideal()
    assert (s.tach_noise_std_mps, s.tach_bias_mps, s.odometry_scale_error, s.latency_s,
            s.gyro_noise_std_radps, s.accel_noise_std_mps2) == (0, 0, 0, 0, 0, 0)


def test_encoder_counts_match_the_distance_travelled():
    car = SimulatedQCar2(seed=0, sensors=SensorParams.ideal())
    for k in range(400):
        car.write(0.3 if k < 200 else -0.05, 0.0)
        car.advance(0.0137)
        car.read()
        assert isinstance(car.motorEncoder, int)
        assert abs(car.motorEncoder * M_PER_COUNT - car.true_position_m) <= M_PER_COUNT
    assert car.true_position_m > 1.0  # the loop really went somewhere


def test_scale_error_scales_the_counts_and_the_tach():
    car = SimulatedQCar2(seed=0, sensors=sensors(odometry_scale_error=0.03))
    run(car, 0.2, 3.0)
    car.read()
    assert abs(car.motorEncoder * M_PER_COUNT - 1.03 * car.true_position_m) <= M_PER_COUNT
    q = M_PER_COUNT / 0.002
    assert car.motorTach == pytest.approx(1.03 * car.true_speed_mps, abs=q)
    assert car.odometry_scale_error == 0.03


def test_scale_error_is_drawn_per_car_within_its_bound():
    errors = [SimulatedQCar2(seed=s).odometry_scale_error for s in range(50)]
    assert all(abs(e) <= 0.03 for e in errors)
    assert max(errors) - min(errors) > 0.03  # really spread over the range, not one value
    assert SimulatedQCar2(seed=7).odometry_scale_error == SimulatedQCar2(seed=7).odometry_scale_error
    bounded = SimulatedQCar2(seed=7, sensors=SensorParams(odometry_scale_error_max=0.001))
    assert abs(bounded.odometry_scale_error) <= 0.001


@pytest.mark.parametrize("period_s", [0.002, 0.01])
def test_tach_is_quantised_by_metres_per_count_over_the_period(period_s):
    car = SimulatedQCar2(seed=0, sensors=SensorParams.ideal(tach_period_s=period_s))
    q = M_PER_COUNT / period_s
    seen = set()
    for k in range(200):
        car.write(0.12, 0.0)
        car.advance(0.01)
        car.read()
        steps = car.motorTach / q
        assert steps == pytest.approx(round(steps), abs=1e-6)  # an integer number of quanta
        seen.add(round(steps))
        if k >= 150:  # steady state: the tach is within a quantum of the true speed
            assert car.motorTach == pytest.approx(car.true_speed_mps, abs=q * (1 + 1e-9))
    assert len(seen) > 10


def test_tach_is_the_mean_speed_over_the_last_period_while_accelerating():
    car = SimulatedQCar2(seed=0, sensors=SensorParams.ideal(tach_period_s=0.01))
    run(car, 0.3, 0.1)
    car.read()
    mean = (step_position_m(K, 0.3, TAU, 0.1) - step_position_m(K, 0.3, TAU, 0.09)) / 0.01
    assert car.motorTach == pytest.approx(mean, abs=2 * M_PER_COUNT / 0.01)


def test_tach_noise_statistics_match_the_configuration():
    # Twin cars, same seed, so the same normal draws; they differ only in the tach's noise and
    # bias, so their reading difference is exactly bias + std * z.
    std, bias = 0.02, 0.005
    noisy = SimulatedQCar2(seed=11, sensors=sensors(tach_noise_std_mps=std, tach_bias_mps=bias))
    clean = SimulatedQCar2(seed=11, sensors=SensorParams.ideal())
    diffs = []
    for car in (noisy, clean):
        run(car, 0.1, 1.0)
    for _ in range(4000):
        for car in (noisy, clean):
            car.advance(0.01)
            car.read()
        diffs.append(noisy.motorTach - clean.motorTach)
    d = np.array(diffs)
    assert d.std() == pytest.approx(std, rel=0.05)
    assert d.mean() == pytest.approx(bias, abs=4 * std / math.sqrt(d.size))
    assert abs(np.corrcoef(d[:-1], d[1:])[0, 1]) < 0.1  # white


def test_noisy_tach_reads_exactly_zero_at_rest_before_and_after_moving():
    car = SimulatedQCar2(seed=5, sensors=sensors(tach_noise_std_mps=0.05, tach_bias_mps=0.02))
    for _ in range(100):
        car.advance(0.01)
        car.read()
        assert car.motorTach == 0.0
    run(car, 0.2, 1.0)
    car.read()
    assert car.motorTach != 0.0
    run(car, -0.3, 2.0)  # brake to an exact stop, then stay there
    assert car.true_speed_mps == 0.0
    for _ in range(100):
        car.advance(0.01)
        car.read()
        assert car.motorTach == 0.0


def test_imu_noise_statistics():
    car = SimulatedQCar2(seed=2, sensors=sensors(gyro_noise_std_radps=0.01,
                                                 accel_noise_std_mps2=0.05))
    gyro, acc = [], []
    for _ in range(3000):
        car.advance(0.01)
        car.read()
        gyro.append(car.gyroscope)
        acc.append(car.accelerometer)
    assert np.std(gyro, axis=0) == pytest.approx([0.01] * 3, rel=0.08)
    assert np.std(acc, axis=0) == pytest.approx([0.05] * 3, rel=0.08)


def test_latency_readings_are_the_no_latency_readings_of_latency_ago():
    # Binary-exact steps, so that "t - latency" is exactly an earlier step time.
    dt = 2.0 ** -7
    lag_steps = 5
    late = SimulatedQCar2(seed=0, sensors=sensors(latency_s=lag_steps * dt))
    now = SimulatedQCar2(seed=0, sensors=SensorParams.ideal())
    late_r, now_r = drive(late, dt_s=dt), drive(now, dt_s=dt)
    np.testing.assert_array_equal(late_r[lag_steps:], now_r[:-lag_steps])
    # before the car had moved for latency_s, it reads the car at rest
    assert (late_r[:lag_steps] == 0.0).all()


@pytest.mark.parametrize("steps", [[0.01] * 60, [0.1] * 6, [0.003, 0.2, 0.017, 0.33, 0.05]])
def test_latency_works_with_any_step_size(steps):
    latency = 0.05
    car = SimulatedQCar2(seed=0, sensors=sensors(latency_s=latency))
    car.write(0.3, 0.0)
    for dt in steps:
        car.advance(dt)
    car.read()
    t = car.time_s
    lagged = step_position_m(K, 0.3, TAU, t - latency)
    assert abs(car.motorEncoder * M_PER_COUNT - lagged) <= M_PER_COUNT
    # and it really lags: the truth now is thousands of counts ahead
    assert car.true_position_m - lagged > 1000 * M_PER_COUNT
    accel_then = K * 0.3 * math.exp(-(t - latency) / TAU) / TAU
    assert car.accelerometer[0] == pytest.approx(accel_then, rel=1e-9)


def test_same_seed_same_readings_byte_for_byte():
    a, b = (drive(SimulatedQCar2(seed=42)) for _ in range(2))
    assert a.tobytes() == b.tobytes()
    c = drive(SimulatedQCar2(seed=43))
    assert a.tobytes() != c.tobytes()
    assert not np.array_equal(a[:, 0], c[:, 0])  # the tach itself differs, not just the IMU


@pytest.mark.parametrize("kwargs, key", [
    ({"tach_noise_std_mps": -0.1}, "tach_noise_std_mps"),
    ({"tach_period_s": 0.0}, "tach_period_s"),
    ({"latency_s": -0.01}, "latency_s"),
    ({"odometry_scale_error": 1.0}, "odometry_scale_error"),
    ({"odometry_scale_error_max": math.inf}, "odometry_scale_error_max"),
    ({"tach_bias_mps": math.nan}, "tach_bias_mps"),
])
def test_bad_sensor_values_name_the_field(kwargs, key):
    with pytest.raises(ValueError, match=key):
        SensorParams(**kwargs)
