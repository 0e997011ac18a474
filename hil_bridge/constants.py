"""Quanser QCar 2 constants: the one place where the car's numbers live.

Sources: Quanser's ``pal.products.qcar`` (QCar 2 configuration: wheel radius, pinion-to-spur ratio,
encoder resolution, wheel base and track, ``pwmLimit`` and steering clip) as summarised in the
project's notes on the QCar 2 interface. Quanser publishes no body size; the 0.4 m x 0.2 m below is
the approximate size used for collision footprints (``gt_plugin.geometry.QCAR2_BODY``).
"""

from __future__ import annotations

import math

__all__ = [
    "ENCODER_COUNTS_PER_REV",
    "QUADRATURE_FACTOR",
    "ENCODER_COUNTS_PER_MOTOR_REV",
    "WHEEL_RADIUS_M",
    "PINION_TO_SPUR_RATIO",
    "METRES_PER_ENCODER_COUNT",
    "DEFAULT_PWM_LIMIT",
    "STEERING_LIMIT_RAD",
    "WHEEL_BASE_M",
    "WHEEL_TRACK_M",
    "BODY_LENGTH_M",
    "BODY_WIDTH_M",
    "DEFAULT_FREQUENCY_HZ",
    "DEFAULT_HIL_PORT",
]

ENCODER_COUNTS_PER_REV: int = 720  # [counts/motor rev] encoder lines (pal: ENCODER_COUNTS_PER_REV)
QUADRATURE_FACTOR: int = 4  # pal sets the encoder channel to 4x quadrature decoding
ENCODER_COUNTS_PER_MOTOR_REV: int = ENCODER_COUNTS_PER_REV * QUADRATURE_FACTOR  # 2880 [counts/rev]

WHEEL_RADIUS_M: float = 0.033  # [m] QCar 2 (the QCar 1 value in older pal releases is 0.0342)
# (differential pinion * pinion) / (spur * differential spur) [-], motor revs -> wheel revs
PINION_TO_SPUR_RATIO: float = (13.0 * 19.0) / (70.0 * 37.0)  # ~0.0954

# Distance the car travels per encoder count [m/count], ~6.87e-6 m. This is pal's CPS_TO_MPS: it
# turns the encoder's counts/s into m/s.
METRES_PER_ENCODER_COUNT: float = (
    2.0 * math.pi * WHEEL_RADIUS_M * PINION_TO_SPUR_RATIO / ENCODER_COUNTS_PER_MOTOR_REV)

DEFAULT_PWM_LIMIT: float = 0.3  # [-] pal's default |throttle| clip (a PWM duty fraction)
STEERING_LIMIT_RAD: float = 0.6  # [rad] pal clips steering to +/- this

WHEEL_BASE_M: float = 0.256  # [m] front to rear axle
WHEEL_TRACK_M: float = 0.172  # [m] left to right wheel
BODY_LENGTH_M: float = 0.4  # [m] approximate: not published by Quanser
BODY_WIDTH_M: float = 0.2  # [m] approximate: not published by Quanser

DEFAULT_FREQUENCY_HZ: float = 500.0  # [Hz] pal's default sample rate for task-based I/O
DEFAULT_HIL_PORT: int = 18960  # pal's default TCP port of the virtual car's HIL card
