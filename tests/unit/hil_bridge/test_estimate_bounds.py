"""What a QCar does not know, and how it brakes: the bounds the ``safe`` policy is given."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from hil_bridge import HilParams, QCarDriver, SimulatedQCar2
from hil_bridge.constants import METRES_PER_ENCODER_COUNT
from hil_bridge.driver import braking_response
from hil_bridge.plant import SensorParams


def test_the_bounds_follow_the_sensing_parameters():
    p = HilParams()
    b = p.bounds(1.0, 0.4, 2.0, 0.3, 1.0)
    e = p.sensors.odometry_scale_error_max / (1 - p.sensors.odometry_scale_error_max)
    assert math.isclose(b.own_position_m, e * 1.0 + METRES_PER_ENCODER_COUNT)
    assert b.other_position_m > e * 2.0 + 3 * p.link.position_noise_m
    twice = p.with_noise(2.0).bounds(1.0, 0.4, 2.0, 0.3, 1.0)
    assert twice.own_position_m > b.own_position_m and twice.other_speed_mps > b.other_speed_mps
    exact = p.with_noise(0.0).bounds(1.0, 0.4, 2.0, 0.3, 1.0)
    assert exact.own_position_m == METRES_PER_ENCODER_COUNT  # one count, no scale error
    assert exact.own_speed_mps < 0.01  # the tach's quantum and one tach period of acceleration


def test_the_odometry_error_stays_within_its_bound():
    """Drive a simulated QCar 2 and compare its odometry with the truth, for several seeds."""
    p = HilParams()
    for seed in range(8):
        car = SimulatedQCar2(seed=seed, drivetrain=p.drivetrain, sensors=p.sensors,
                             pwm_limit=p.pi.limit)
        drv = QCarDriver("c", car, p)
        drv.start()
        worst_pos = worst_spd = 0.0
        for k in range(400):
            _, pos, v = drv.sense()
            b = p.bounds(pos, v, 0.0, 0.0, 1.0)
            worst_pos = max(worst_pos, abs(pos - drv.progress_true_m()) - b.own_position_m)
            worst_spd = max(worst_spd, abs(v - drv.speed_true_mps()) - b.own_speed_mps)
            drv.drive(0.5, 0.1)
            car.advance(p.period_s)
        assert worst_pos <= 1e-9 and worst_spd <= 1e-9


def _stop_distance(p: HilParams, v0: float) -> float:
    car = SimulatedQCar2(seed=0, drivetrain=p.drivetrain, sensors=p.sensors, pwm_limit=p.pi.limit)
    drv = QCarDriver("c", car, p)
    drv.start()
    pos = v = 0.0
    while v < v0:
        _, pos, v = drv.sense()
        drv.drive(1.0, 0.1)
        car.advance(p.period_s)
    x0 = drv.progress_true_m()
    while drv.speed_true_mps() > 0:
        drv.sense()
        drv.drive(-1.0, 0.1)
        car.advance(p.period_s)
    return drv.progress_true_m() - x0


def test_the_braking_bound_covers_the_qcar_and_is_far_from_the_ideal():
    p = HilParams()
    r = braking_response(p, 1.0, -1.0, 0.1)
    exact = replace(p, sensors=SensorParams.ideal())
    for v0 in np.linspace(0.15, 0.95, 5):
        d = _stop_distance(exact, float(v0))
        bound = v0 * r.delay_s + v0 * v0 / (2 * r.decel_mps2)
        assert d <= bound + 1e-3 and bound < 1.5 * d + 0.02
        assert d > 1.5 * v0 * v0 / 2  # the QCar stops far longer than v^2 / (2 * 1 m/s^2)
