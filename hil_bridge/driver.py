"""One car's side of the 100 Hz control loop: sensing and odometry, the speed loop, the watchdog.

Whatever decides the car's acceleration (the game, in ``gt_plugin``), this is how a QCar 2 carries
it out, tick by tick:

1. :meth:`QCarDriver.sense`: ``read()`` the sensors; a NaN/inf reading is a watchdog fault (zero
   throttle); otherwise its own progress and speed by odometry: encoder counts times the nominal
   metres per count (so the car's scale error stays in the estimate), and the tach;
2. :meth:`QCarDriver.drive`: the acceleration becomes a speed reference (see
   ``HilParams.speed_reference``), which the PI loop tracks; ``write()`` the throttle;
3. :meth:`QCarDriver.stop`: on any fault, zero throttle and steering for this tick, the speed loop
   reset, the fault recorded.
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache
from typing import NamedTuple

from hil_bridge.constants import METRES_PER_ENCODER_COUNT
from hil_bridge.params import HilParams
from hil_bridge.plant import SensorParams, SimulatedQCar2
from hil_bridge.protocol import QCar2, stop_and_terminate
from hil_bridge.speed_control import SpeedPI
from hil_bridge.watchdog import Fault, check_sensors

__all__ = ["QCarDriver", "BrakingResponse", "braking_response"]


class QCarDriver:
    """The car-side state of one QCar 2 in the loop (mutable: it is a running controller)."""

    def __init__(self, vehicle_id: str, qcar: QCar2, params: HilParams) -> None:
        self.vehicle_id = vehicle_id
        self.qcar = qcar
        self.params = params
        self.pi = SpeedPI(params.pi)
        self.ref_mps = 0.0
        self.faults: list[Fault] = []
        self._counts0: int | None = None
        self._speed_mps = 0.0  # the last estimate, the reference a fault resets to

    def start(self) -> None:
        """First read: fixes the encoder's zero."""
        self.qcar.read()
        self.estimate()

    def estimate(self) -> tuple[float, float]:
        """(progress [m] from the start, speed [m/s]) from the last read."""
        counts = int(self.qcar.motorEncoder)
        if self._counts0 is None:
            self._counts0 = counts
        return ((counts - self._counts0) * METRES_PER_ENCODER_COUNT,
                max(float(self.qcar.motorTach), 0.0))

    def sense(self) -> tuple[str | None, float, float]:
        """Read the sensors: (fault reason or None, progress [m], speed [m/s]).

        On a bad reading the progress and speed are 0 and must not be used.
        """
        self.qcar.read()
        fault = check_sensors((float(self.qcar.motorTach), float(self.qcar.motorEncoder)))
        if fault:
            self._speed_mps = 0.0
            return fault, 0.0, 0.0
        pos, v = self.estimate()
        self._speed_mps = v
        return None, pos, v

    def drive(self, accel_mps2: float, model_dt_s: float) -> None:
        """Track ``accel_mps2`` [QCar m/s^2] for one control period: speed reference, PI, write.

        ``model_dt_s`` is the decision model's step (the game's dt), which the ``one_step``
        reference uses.
        """
        p = self.params
        v = self._speed_mps
        if p.speed_reference == "one_step":
            # the model's next speed, v(t+1) = max(v + u dt, 0) with the game's dt, from the estimate
            ref = min(max(v + accel_mps2 * model_dt_s, 0.0), p.v_max_mps)
        else:  # integrated: the acceleration accumulated into a speed profile every control period
            self.ref_mps = min(max(self.ref_mps + accel_mps2 * p.period_s, 0.0), p.v_max_mps)
            ref = self.ref_mps
        self.qcar.write(self.pi.step(ref, v, p.period_s), 0.0)

    def stop(self, time_s: float, kind: str, detail: str) -> None:
        """A watchdog fault: zero throttle for this tick, the speed loop reset, the fault kept."""
        self.faults.append(Fault(time_s, self.vehicle_id, kind, detail))
        self.pi.reset()
        self.ref_mps = self._speed_mps
        self.qcar.write(0.0, 0.0)

    def note(self, time_s: float, kind: str, detail: str) -> None:
        """A fault recorded but not acted on (an overrun while the deadline is not enforced)."""
        self.faults.append(Fault(time_s, self.vehicle_id, kind, detail, acted=False))

    def advance_to(self, time_s: float) -> None:
        """Move a simulated car's plant to ``time_s`` (a real car moves by itself)."""
        if isinstance(self.qcar, SimulatedQCar2):
            self.qcar.advance(max(time_s - self.qcar.time_s, 0.0))

    def progress_true_m(self) -> float:
        """True progress [m]: the plant's for a simulated car; a real car's own odometry."""
        if isinstance(self.qcar, SimulatedQCar2):
            return self.qcar.true_position_m
        return self.estimate()[0]

    def speed_true_mps(self) -> float:
        """True speed [m/s], likewise."""
        if isinstance(self.qcar, SimulatedQCar2):
            return self.qcar.true_speed_mps
        return self.estimate()[1]

    def close(self) -> None:
        """Zero the commands and terminate the car."""
        stop_and_terminate(self.qcar)


class BrakingResponse(NamedTuple):
    """How a car carries out a held braking command: it stops within
    ``v * delay_s + v**2 / (2 * decel_mps2)`` from any speed ``v`` up to the loop's top speed
    [s, m/s^2, QCar units]."""

    delay_s: float
    decel_mps2: float


@lru_cache(maxsize=64)  # a pure function of frozen parameters, costly (~40 ms): once per process
def braking_response(params: HilParams, accel_mps2: float, brake_mps2: float,
                     model_dt_s: float) -> BrakingResponse:
    """Measure the simulated QCar 2's braking under this loop (drivetrain lag, PI, speed
    reference), exact sensing: the stopping distance of ``brake_mps2`` (< 0) held from several
    speeds, each reached by holding ``accel_mps2`` (the largest command the controller gives:
    the throttle it leaves behind lengthens the stop), as a delay and a deceleration that bound
    every one of them.

    The fit is by least squares over speeds from a tenth of ``v_max_mps`` to all of it; the delay
    is then raised until the bound covers each measured distance. A controller that assumes the
    commanded deceleration acts at once would overestimate the QCar's braking about threefold
    (``docs/robustness.md``).
    """
    p = replace(params, sensors=SensorParams.ideal(params.sensors.tach_period_s))
    speeds = [params.v_max_mps * k / 10 for k in range(1, 11)]
    dist = []
    for v0 in speeds:
        car = SimulatedQCar2(seed=0, drivetrain=p.drivetrain, sensors=p.sensors,
                             pwm_limit=p.pi.limit)
        drv = QCarDriver("braking", car, p)
        drv.start()
        t, pos, v = 0.0, 0.0, 0.0
        while v < v0 and t < 60.0:  # up to speed at the top of the reference
            _, pos, v = drv.sense()
            drv.drive(accel_mps2, model_dt_s)
            car.advance(p.period_s)
            t += p.period_s
        x0, t0 = pos, t
        while t - t0 < 60.0:
            _, pos, v = drv.sense()
            if v <= 0.0 and t > t0:
                break
            drv.drive(brake_mps2, model_dt_s)
            car.advance(p.period_s)
            t += p.period_s
        dist.append(pos - x0)
    # d = v tau + v^2 c, c = 1 / (2 b): least squares in (tau, c)
    s11 = sum(v * v for v in speeds)
    s12 = sum(v ** 3 for v in speeds)
    s22 = sum(v ** 4 for v in speeds)
    r1 = sum(v * d for v, d in zip(speeds, dist))
    r2 = sum(v * v * d for v, d in zip(speeds, dist))
    det = s11 * s22 - s12 * s12
    c = max((s11 * r2 - s12 * r1) / det, 1e-9)
    tau = max([0.0] + [(d - v * v * c) / v for v, d in zip(speeds, dist)])
    return BrakingResponse(tau, 1.0 / (2.0 * c))
