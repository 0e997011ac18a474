"""Everything of the physical-style loop but the game: rates, plant, sensing, link, speed loop.

The one place where the hil stage's numbers live (the game's come from ``GameParams``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import NamedTuple

from hil_bridge.constants import METRES_PER_ENCODER_COUNT
from hil_bridge.link import LinkParams
from hil_bridge.plant import DrivetrainParams, SensorParams
from hil_bridge.scaling import ScaleMap
from hil_bridge.speed_control import PIGains
from hil_bridge.watchdog import WatchdogParams

__all__ = ["HilParams", "SPEED_REFERENCES", "EstimateBounds", "NOISE_SIGMAS"]

SPEED_REFERENCES = ("one_step", "integrated")
NOISE_SIGMAS = 3.0  # white noise has no bound: a bound of 3 standard deviations (99.7% a reading)


class EstimateBounds(NamedTuple):
    """Bounds on the errors of what one car knows [QCar m, m/s, s] (see ``HilParams.bounds``)."""

    own_position_m: float
    own_speed_mps: float
    other_position_m: float
    other_speed_mps: float


@dataclass(frozen=True)
class HilParams:
    """Everything of the physical-style loop but the game (which comes from ``gt.*``).

    Attributes
    ----------
    control_hz
        Each car's control rate (the paper's 100 Hz loop).
    jitter_s
        Standard deviation of each tick's timing jitter [s] (0: a perfectly periodic loop).
    drivetrain, sensors
        The simulated QCar 2 (see :mod:`hil_bridge.plant`).
    link
        Latency and noise of the other vehicles' states.
    pi
        Speed loop gains.
    watchdog
        Watchdog limits.
    v_max_mps
        Top of the speed reference [m/s].
    scale
        SUMO metres per QCar metre.
    realtime
        Pace ticks by the wall clock (for a real car) and enforce the deadline.
    speed_reference
        How the chosen acceleration becomes the PI loop's speed reference. ``one_step`` (default):
        the model's next speed ``max(v_est + u dt, 0)`` (dt = the game's 0.1 s), recomputed from
        the estimate every tick, what a direct port of the controller's own model does. The PI
        error is then always ``u dt``, so the throttle integrates the acceleration: a review measured
        that the car realises about 45% of a held acceleration, a lag on top of the drivetrain's.
        ``integrated``: a reference advanced by ``u`` every tick, which the PI tracks more
        tightly; with it the noise-free 3A collides through lag alone (docs/hil.md).
    """

    control_hz: float = 100.0
    jitter_s: float = 0.0
    drivetrain: DrivetrainParams = field(default_factory=DrivetrainParams)
    sensors: SensorParams = field(default_factory=SensorParams)
    link: LinkParams = field(default_factory=LinkParams)
    pi: PIGains = field(default_factory=PIGains)
    watchdog: WatchdogParams = field(default_factory=WatchdogParams)
    v_max_mps: float = 1.0
    scale: ScaleMap = field(default_factory=ScaleMap)
    realtime: bool = False
    speed_reference: str = "one_step"

    def __post_init__(self) -> None:
        if self.speed_reference not in SPEED_REFERENCES:
            raise ValueError(f"speed_reference must be 'one_step' or 'integrated', got "
                             f"{self.speed_reference!r}")
        if not (math.isfinite(self.control_hz) and self.control_hz > 0):
            raise ValueError(f"control_hz must be a finite number > 0, got {self.control_hz!r}")

    @property
    def period_s(self) -> float:
        return 1.0 / self.control_hz

    def with_noise(self, factor: float) -> "HilParams":
        """The same loop with every sensing error (tach noise, odometry scale error, link noise)
        multiplied by ``factor`` (0: exact sensing; latency and lag unchanged)."""
        s, k = self.sensors, factor
        sensors = replace(s, tach_noise_std_mps=s.tach_noise_std_mps * k,
                          tach_bias_mps=s.tach_bias_mps * k,
                          odometry_scale_error=(None if s.odometry_scale_error is None
                                                else s.odometry_scale_error * k),
                          odometry_scale_error_max=s.odometry_scale_error_max * k)
        link = replace(self.link, position_noise_m=self.link.position_noise_m * k,
                       speed_noise_mps=self.link.speed_noise_mps * k)
        return replace(self, sensors=sensors, link=link)

    def with_latency(self, latency_s: float) -> "HilParams":
        """The same loop with the other vehicles' states delayed by ``latency_s``."""
        return replace(self, link=replace(self.link, latency_s=latency_s))

    def bounds(self, own_progress_m: float, own_speed_mps: float, other_progress_m: float,
               other_speed_mps: float, accel_max_mps2: float) -> EstimateBounds:
        """Bounds on a car's estimation errors, from this loop's sensing and link parameters.

        A car's progress is its encoder count: off by its odometry scale error (at most the
        bound, or the fixed error) times the distance, plus a count, plus its motion over the
        sensors' latency. Its speed is the tach: off by the scale error times the speed, its bias,
        ``NOISE_SIGMAS`` standard deviations of its noise, a quantum of the count difference and
        the speed change within one tach period. Another car's reported state carries that car's
        own errors (its report is its estimate) plus the link's noise; the report's age is known
        from its stamp, so the latency is not a bound here.

        Parameters
        ----------
        own_progress_m, own_speed_mps
            The car's own estimate [m from its start, m/s].
        other_progress_m, other_speed_mps
            The other car's last report [m from its start, m/s].
        accel_max_mps2
            Bound on either car's acceleration [m/s^2].
        """
        sp, ln = self.sensors, self.link
        e = abs(sp.odometry_scale_error) if sp.odometry_scale_error is not None \
            else sp.odometry_scale_error_max
        e = e / max(1.0 - e, 1e-9)  # the truth from a reading that is (1 + e) times it
        quantum = METRES_PER_ENCODER_COUNT / sp.tach_period_s

        def pos(progress: float, speed: float) -> float:
            return e * abs(progress) + METRES_PER_ENCODER_COUNT + speed * sp.latency_s

        def spd(speed: float) -> float:
            return (e * abs(speed) + abs(sp.tach_bias_mps) + NOISE_SIGMAS * sp.tach_noise_std_mps
                    + quantum + accel_max_mps2 * (sp.tach_period_s + sp.latency_s))

        return EstimateBounds(
            pos(own_progress_m, own_speed_mps), spd(own_speed_mps),
            pos(other_progress_m, other_speed_mps) + NOISE_SIGMAS * ln.position_noise_m,
            spd(other_speed_mps) + NOISE_SIGMAS * ln.speed_noise_mps)
