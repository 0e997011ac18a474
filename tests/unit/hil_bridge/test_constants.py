import math

import pytest

from hil_bridge import constants as c


def test_encoder_resolution_and_distance_per_count():
    assert c.ENCODER_COUNTS_PER_MOTOR_REV == 720 * 4
    # one wheel revolution = 1/ratio motor revolutions = 2880/ratio counts = 2 pi r metres
    counts_per_wheel_rev = c.ENCODER_COUNTS_PER_MOTOR_REV / c.PINION_TO_SPUR_RATIO
    assert c.METRES_PER_ENCODER_COUNT * counts_per_wheel_rev == pytest.approx(2 * math.pi * 0.033)
    assert c.METRES_PER_ENCODER_COUNT == pytest.approx(6.87e-6, rel=2e-3)
    assert c.PINION_TO_SPUR_RATIO == pytest.approx(0.0954, rel=1e-3)


def test_limits_and_geometry():
    assert (c.DEFAULT_PWM_LIMIT, c.STEERING_LIMIT_RAD, c.WHEEL_BASE_M) == (0.3, 0.6, 0.256)
    assert (c.BODY_LENGTH_M, c.BODY_WIDTH_M) == (0.4, 0.2)
