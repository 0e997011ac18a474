"""A simulated QCar 2: longitudinal drivetrain and sensors, pure and clock-free.

The plant never reads a clock: :meth:`SimulatedQCar2.advance` moves it forward by the step it is
given, so a run is a pure function of (seed, parameters, command and step sequence).

Drivetrain (:class:`DrivetrainParams`). The effective throttle ``u`` (zero inside the dead band,
else the clipped command) sets a target speed ``K u``; the speed follows it through a first-order
lag, ``dv/dt = (K u - v) / tau``. Each step is integrated in closed form, so the result does not
depend on how a time span is cut into steps. The study is forward-only: the speed never goes below
0. Negative throttle brakes: the lag pulls the speed towards a negative target, which it reaches
0 on the way, in finite time; there the car stops exactly and stays stopped. A car with zero
(dead-band) throttle coasts down through the same lag and stops exactly once it falls below
``coast_stop_speed_mps`` (a stand-in for static friction: without it a coasting car would creep for
ever at vanishing speed). A car at rest with zero throttle therefore stays exactly at rest.

Sensors (:class:`SensorParams`). The encoder counts ``floor(x (1 + e) / m_per_count)``, with
``e`` the car's odometry scale error. The tach is the encoder count difference over one tach period,
times the nominal metres per count, over the period: quantised by ``m_per_count / period``; while
the car moves it gets a bias and seeded white noise on top (a car at rest reads exactly 0). Every
reading (encoder, tach, IMU) shows the state ``latency_s`` ago: the plant keeps the closed-form
segments of the recent past and evaluates them at any earlier instant, whatever the step size.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from numbers import Integral

import numpy as np
import numpy.typing as npt

from hil_bridge import _checks
from hil_bridge.constants import (DEFAULT_PWM_LIMIT, METRES_PER_ENCODER_COUNT,
                                  STEERING_LIMIT_RAD)
from hil_bridge.protocol import CarTerminatedError, ZeroOnExit

__all__ = ["DrivetrainParams", "SensorParams", "SimulatedQCar2"]

_LED_COUNT = 8  # pal's write() takes 8 LED values (indicators, brake, reverse, headlamps)


@dataclass(frozen=True)
class DrivetrainParams:
    """Throttle -> speed model of the QCar 2 drivetrain.

    Attributes
    ----------
    gain_mps_per_throttle
        Steady-state speed per unit throttle [m/s]. 5.0: the value the feasibility study's
        sensing/actuation model used (docs notes, "Table II (hil stage)"); with pwmLimit 0.3 the
        top speed is 1.5 m/s, above the paper's < 1 m/s experiments.
    time_constant_s
        Time constant tau of the first-order lag [s]. 0.2: same source. The study found actuation
        lag necessary to reproduce the hardware collision of case 3A.
    dead_band
        Throttle magnitude below which the motor produces nothing [-]. 0.01 ("small dead band" in
        the same source; its exact value is not published). At ``|u| == dead_band`` it drives.
    coast_stop_speed_mps
        With throttle <= 0 (coasting or braking), the speed below which the car stops exactly [m/s].
        0.005 (~1% of the 0.4 m/s typical speed): our choice, a stand-in for static friction. 0
        turns it off: coasting then decays exponentially and never quite stops.
    """

    gain_mps_per_throttle: float = 5.0
    time_constant_s: float = 0.2
    dead_band: float = 0.01
    coast_stop_speed_mps: float = 0.005

    def __post_init__(self) -> None:
        _checks.positive("gain_mps_per_throttle", self.gain_mps_per_throttle)
        _checks.positive("time_constant_s", self.time_constant_s)
        _checks.non_negative("dead_band", self.dead_band)
        _checks.non_negative("coast_stop_speed_mps", self.coast_stop_speed_mps)


@dataclass(frozen=True)
class SensorParams:
    """Sensor model of the simulated QCar 2. ``SensorParams.ideal()`` turns every error off.

    Attributes
    ----------
    tach_noise_std_mps
        Standard deviation of the tach's white noise, added only while the car moves [m/s]. 0.01
        (2.5% of the 0.4 m/s typical speed): our choice; the feasibility study's default noise level
        is not recorded in the notes.
    tach_bias_mps
        Constant tach offset, added only while the car moves [m/s]. 0: no evidence for one.
    tach_period_s
        Period over which the tach differences encoder counts [s]. 0.002: pal's default 500 Hz
        sample rate; the tach is then quantised in steps of ~3.4 mm/s.
    odometry_scale_error
        Relative error ``e`` of the encoder's distance (counts are ``(1 + e)`` times the truth)
        [-]. None: drawn per car, uniformly in +/- ``odometry_scale_error_max``, from its seed.
    odometry_scale_error_max
        Bound of the drawn scale error [-]. 0.03: the feasibility study's "3% odometry scale error
        per car" (read here as a bound, not an exact magnitude).
    latency_s
        Age of the state every reading shows [s]. 0: the study's 50 ms delay is on the *other*
        car's state, which the HIL loop delays, not on the car's own sensors.
    gyro_noise_std_radps
        White noise on each gyroscope axis [rad/s]. 0.01: our placeholder (nothing reads it yet).
    accel_noise_std_mps2
        White noise on each accelerometer axis [m/s^2]. 0.05: our placeholder (nothing reads it
        yet).
    battery_voltage_v
        Constant battery reading [V]. 12.0: a charged 3-cell pack, near its 11.1 V nominal.
    """

    tach_noise_std_mps: float = 0.01
    tach_bias_mps: float = 0.0
    tach_period_s: float = 0.002
    odometry_scale_error: float | None = None
    odometry_scale_error_max: float = 0.03
    latency_s: float = 0.0
    gyro_noise_std_radps: float = 0.01
    accel_noise_std_mps2: float = 0.05
    battery_voltage_v: float = 12.0

    def __post_init__(self) -> None:
        _checks.non_negative("tach_noise_std_mps", self.tach_noise_std_mps)
        _checks.finite("tach_bias_mps", self.tach_bias_mps)
        _checks.positive("tach_period_s", self.tach_period_s)
        if self.odometry_scale_error is not None:
            e = _checks.finite("odometry_scale_error", self.odometry_scale_error)
            if not -1.0 < e < 1.0:
                raise ValueError(f"odometry_scale_error must be in (-1, 1), got {e!r}")
        e_max = _checks.non_negative("odometry_scale_error_max", self.odometry_scale_error_max)
        if e_max >= 1.0:
            raise ValueError(f"odometry_scale_error_max must be < 1, got {e_max!r}")
        _checks.non_negative("latency_s", self.latency_s)
        _checks.non_negative("gyro_noise_std_radps", self.gyro_noise_std_radps)
        _checks.non_negative("accel_noise_std_mps2", self.accel_noise_std_mps2)
        _checks.positive("battery_voltage_v", self.battery_voltage_v)

    @classmethod
    def ideal(cls, tach_period_s: float = 0.002) -> "SensorParams":
        """Sensors with no noise, bias, scale error or latency.

        Readings are then exact but for the encoder's count quantisation (and the tach being the
        mean speed over one ``tach_period_s``).
        """
        return cls(tach_noise_std_mps=0.0, tach_bias_mps=0.0, tach_period_s=tach_period_s,
                   odometry_scale_error=0.0, latency_s=0.0, gyro_noise_std_radps=0.0,
                   accel_noise_std_mps2=0.0)


@dataclass(frozen=True, slots=True)
class _Segment:
    """One closed-form stretch of the drivetrain with constant target speed, ``[start_s, end_s]``."""

    start_s: float
    end_s: float
    position0_m: float
    speed0_mps: float
    target_mps: float

    def at(self, t_s: float, tau_s: float) -> tuple[float, float, float]:
        """Position [m], speed [m/s] and acceleration [m/s^2] at ``t_s`` (clamped to the segment)."""
        s = min(max(t_s, self.start_s), self.end_s) - self.start_s
        gap = self.speed0_mps - self.target_mps
        decay = math.exp(-s / tau_s)
        speed = self.target_mps + gap * decay
        # x(s) = x0 + target s + gap tau (1 - e^{-s/tau}); expm1 keeps small steps accurate.
        position = self.position0_m + self.target_mps * s - gap * tau_s * math.expm1(-s / tau_s)
        # + 0.0 turns a -0.0 at rest into 0.0, so that a resting car reads plain zeros.
        accel = -gap * decay / tau_s + 0.0
        # Rounding may leave a braking segment a hair below 0 at its end; forward-only.
        return position, max(speed, 0.0), accel


class SimulatedQCar2(ZeroOnExit):
    """Simulated QCar 2 (longitudinal only) that satisfies :class:`~hil_bridge.protocol.QCar2`.

    Parameters
    ----------
    seed
        Seed of the car's ``numpy.random.default_rng``: its scale error (when drawn) and all its
        noise. Same seed and same calls give the same readings, byte for byte. Required, so that
        two cars never share a noise stream by accident.
    drivetrain
        Drivetrain model.
    sensors
        Sensor model.
    pwm_limit
        Throttle clip [-], in (0, 1]; pal's default 0.3.

    Notes
    -----
    The public reading attributes (``motorTach``, ``motorEncoder``, ...) are Quanser's names and
    hold the last ``read()``. ``motorCurrent`` is not modelled and reads 0. Steering is stored but
    has no effect: the plant is longitudinal, its position is the distance along the path.
    """

    def __init__(self, *, seed: int, drivetrain: DrivetrainParams = DrivetrainParams(),
                 sensors: SensorParams = SensorParams(),
                 pwm_limit: float = DEFAULT_PWM_LIMIT) -> None:
        if isinstance(seed, bool) or not isinstance(seed, Integral) or seed < 0:
            raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
        limit = _checks.positive("pwm_limit", pwm_limit)
        if limit > 1.0:
            raise ValueError(f"pwm_limit is a duty fraction and must be <= 1, got {pwm_limit!r}")
        self._drivetrain = drivetrain
        self._sensors = sensors
        self._rng = np.random.default_rng(int(seed))
        # Drawn even when given, so that the noise stream of a seed does not depend on it.
        drawn = float(self._rng.uniform(-sensors.odometry_scale_error_max,
                                        sensors.odometry_scale_error_max))
        self._scale_error = (drawn if sensors.odometry_scale_error is None
                             else float(sensors.odometry_scale_error))

        self.pwmLimit: float = limit
        self.motorTach: float = 0.0
        self.motorEncoder: int = 0
        self.gyroscope: npt.NDArray[np.float64] = np.zeros(3)
        self.accelerometer: npt.NDArray[np.float64] = np.zeros(3)
        self.motorCurrent: float = 0.0
        self.batteryVoltage: float = sensors.battery_voltage_v

        self._throttle = 0.0
        self._steering_rad = 0.0
        self._leds = np.zeros(_LED_COUNT)
        self._terminated = False
        self._time_s = 0.0
        self._position_m = 0.0
        self._speed_mps = 0.0
        # Recent past for latent readings. The first segment is the car at rest at its start,
        # which is also what it was doing before time 0.
        self._history: deque[_Segment] = deque([_Segment(0.0, 0.0, 0.0, 0.0, 0.0)])

    # ---- truth and command (for tests and for the HIL loop that feeds SUMO) ----
    @property
    def true_position_m(self) -> float:
        """True distance travelled along the path since the start [m]."""
        return self._position_m

    @property
    def true_speed_mps(self) -> float:
        """True speed now [m/s], >= 0."""
        return self._speed_mps

    @property
    def true_acceleration_mps2(self) -> float:
        """True longitudinal acceleration at the end of the last step [m/s^2]."""
        return self._history[-1].at(self._time_s, self._drivetrain.time_constant_s)[2]

    @property
    def time_s(self) -> float:
        """Plant time: the sum of all ``advance`` steps [s]."""
        return self._time_s

    @property
    def throttle(self) -> float:
        """The commanded throttle after clipping [-]."""
        return self._throttle

    @property
    def steering_rad(self) -> float:
        """The commanded steering after clipping [rad]."""
        return self._steering_rad

    @property
    def leds(self) -> npt.NDArray[np.float64]:
        """The last LED command (a copy), shape (8,)."""
        return self._leds.copy()

    @property
    def odometry_scale_error(self) -> float:
        """This car's relative odometry scale error [-] (drawn from the seed or given)."""
        return self._scale_error

    @property
    def is_terminated(self) -> bool:
        """Whether ``terminate()`` has been called."""
        return self._terminated

    # ---- the QCar2 protocol ----
    def write(self, throttle: float, steering: float,
              LEDs: npt.ArrayLike | None = None) -> None:  # noqa: N803 (Quanser's name)
        """Store a command; it acts from now until the next write.

        Like pal, throttle is clipped to +/- ``pwmLimit`` and steering to +/- 0.6 rad.

        Parameters
        ----------
        throttle
            PWM duty fraction [-]; negative brakes (the car never reverses).
        steering
            Steering angle [rad]; stored only.
        LEDs
            8 LED values, or None to keep the previous ones.

        Raises
        ------
        CarTerminatedError
            After ``terminate()``.
        ValueError
            If throttle or steering is not finite, or LEDs is not 8 values.
        """
        if self._terminated:
            raise CarTerminatedError("SimulatedQCar2.write() after terminate(): the car is stopped")
        u = _checks.finite("throttle", throttle)
        delta = _checks.finite("steering", steering)
        if LEDs is not None:
            leds = np.array(LEDs, dtype=np.float64).reshape(-1)
            if leds.shape != (_LED_COUNT,):
                raise ValueError(f"LEDs must hold {_LED_COUNT} values, got shape {leds.shape}")
            self._leds = leds
        self._throttle = min(max(u, -self.pwmLimit), self.pwmLimit)
        self._steering_rad = min(max(delta, -STEERING_LIMIT_RAD), STEERING_LIMIT_RAD)

    def read(self) -> None:
        """Sample every sensor, as it was ``latency_s`` ago, into the reading attributes.

        Raises
        ------
        CarTerminatedError
            After ``terminate()``.
        """
        if self._terminated:
            raise CarTerminatedError("SimulatedQCar2.read() after terminate(): the car is stopped")
        sp = self._sensors
        # The same expressions as the pruning in advance(), so that the oldest kept segment
        # always covers t_prev exactly.
        t_now = self._time_s - sp.latency_s
        t_prev = t_now - sp.tach_period_s
        x_now, v_now, a_now = self._state_at(t_now)
        x_prev = self._state_at(t_prev)[0]
        counts_now = self._counts(x_now)
        tach_mps = (counts_now - self._counts(x_prev)) * METRES_PER_ENCODER_COUNT / sp.tach_period_s
        # Always draw all seven, so that the stream does not depend on the car's motion.
        z = self._rng.standard_normal(7)
        if v_now > 0.0:
            tach_mps += sp.tach_bias_mps + sp.tach_noise_std_mps * float(z[0])
        self.motorTach = float(tach_mps)
        self.motorEncoder = counts_now
        # + 0.0: noise-free axes read 0.0, not the -0.0 of 0 * a negative draw.
        self.gyroscope = sp.gyro_noise_std_radps * z[1:4] + 0.0
        self.accelerometer = np.array([a_now, 0.0, 0.0]) + sp.accel_noise_std_mps2 * z[4:7] + 0.0
        self.motorCurrent = 0.0
        self.batteryVoltage = sp.battery_voltage_v

    def terminate(self) -> None:
        """Zero throttle and steering and end I/O: later reads and writes raise. Idempotent.

        The plant itself goes on: ``advance`` still works and the car coasts down.
        """
        self._throttle = 0.0
        self._steering_rad = 0.0
        self._leds = np.zeros(_LED_COUNT)
        self._terminated = True

    # ---- the clock-free plant ----
    def advance(self, dt_s: float) -> None:
        """Integrate the drivetrain over ``dt_s`` with the current command.

        Parameters
        ----------
        dt_s
            Step [s], >= 0; any size (the integration is exact per step).
        """
        dt = _checks.non_negative("dt_s", dt_s)
        if dt == 0.0:
            return
        dp = self._drivetrain
        tau = dp.time_constant_s
        t0, t1 = self._time_s, self._time_s + dt
        u = self._throttle if abs(self._throttle) >= dp.dead_band else 0.0
        target = dp.gain_mps_per_throttle * u
        stop_after = self._time_to_stop(self._speed_mps, target)
        if stop_after is not None and stop_after < dt:
            x_stop = self._position_m
            if stop_after > 0.0:
                moving = _Segment(t0, t0 + stop_after, self._position_m, self._speed_mps, target)
                self._history.append(moving)
                x_stop = moving.at(moving.end_s, tau)[0]
            self._history.append(_Segment(t0 + stop_after, t1, x_stop, 0.0, 0.0))
            self._position_m, self._speed_mps = x_stop, 0.0
        else:
            seg = _Segment(t0, t1, self._position_m, self._speed_mps, target)
            self._history.append(seg)
            self._position_m, self._speed_mps, _ = seg.at(t1, tau)
        self._time_s = t1
        oldest_needed = (t1 - self._sensors.latency_s) - self._sensors.tach_period_s
        while len(self._history) > 1 and self._history[0].end_s < oldest_needed:
            self._history.popleft()

    def _time_to_stop(self, speed_mps: float, target_mps: float) -> float | None:
        """Time until the car stops exactly under ``target_mps`` [s], or None if it does not."""
        if target_mps > 0.0:
            return None
        v_stop = self._drivetrain.coast_stop_speed_mps
        if speed_mps <= v_stop:
            return 0.0
        if v_stop - target_mps <= 0.0:  # coasting with no stop speed: exponential for ever
            return None
        # Solve target + (v0 - target) e^{-t/tau} = v_stop for t.
        return self._drivetrain.time_constant_s * math.log(
            (speed_mps - target_mps) / (v_stop - target_mps))

    def _state_at(self, t_s: float) -> tuple[float, float, float]:
        tau = self._drivetrain.time_constant_s
        # At a segment boundary take the older segment's end (the left limit): the same numbers
        # a reading without latency got at that instant, acceleration included.
        for seg in reversed(self._history):
            if seg.start_s < t_s:
                return seg.at(t_s, tau)
        # At or before the oldest kept segment's start: its start state. Pruning keeps every
        # segment a reading can reach, so before that is only the car at rest before t = 0.
        return self._history[0].at(t_s, tau)

    def _counts(self, position_m: float) -> int:
        return math.floor(position_m * (1.0 + self._scale_error) / METRES_PER_ENCODER_COUNT)
