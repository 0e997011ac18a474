"""The physical-style loop: each game car runs its own 100 Hz control loop inside a SUMO world.

SUMO provides the world at its 0.1 s step. Between two SUMO steps every game car ticks at
``control_hz`` on its own phase (optional jitter). A tick:

1. ``read()`` the car's sensors (encoder counts, tach); estimate its own progress and speed
   (odometry: counts times the nominal metres per count, so the car's scale error stays in the
   estimate);
2. receive the other vehicles' states through :class:`~hil_bridge.link.DelayedLink` (another game
   car sends its own estimate; SUMO's background vehicles are sensed through the same link model);
3. decide with the game controller, itself as ego, the most cautious of the pairwise decisions, as
   in the SUMO plugin (:mod:`gt_plugin.sumo.loop`);
4. turn the acceleration into the model's next speed, ``max(v + u dt, 0)`` from the estimated speed
   with the game's ``dt`` (what the controller's own model says the car should do), and track it
   with the PI loop; ``write()`` the throttle.

The watchdog zeroes the throttle on a NaN/inf reading, peer data older than its limit, an exception
in the controller, and (when enforced) a missed deadline; every fault is recorded.

After the ticks of a SUMO step the cars' realised motion (the plant's true displacement, or the
estimate for a real car) is fed back into SUMO as the speed that moves each car exactly that far.
Scaling between SUMO and the car goes through one :class:`~hil_bridge.scaling.ScaleMap`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Callable, Mapping

import numpy as np

from gt_plugin.controllers import Controller
from gt_plugin.game import GameParams, VehicleState, free_action, warm_up
from gt_plugin.metrics import LatencySummary, summarise_latency
from gt_plugin.sumo.paths import ConflictCache, Path, PathError, build_path
from gt_plugin.sumo.specs import GameSpec, SpecError, parse_spec
from gt_plugin.sumo.world import SumoWorld, VehicleObservation
from hil_bridge.constants import METRES_PER_ENCODER_COUNT
from hil_bridge.link import DelayedLink, LinkParams, StateMessage
from hil_bridge.plant import DrivetrainParams, SensorParams, SimulatedQCar2
from hil_bridge.protocol import QCar2, stop_and_terminate
from hil_bridge.scaling import ScaleMap
from hil_bridge.speed_control import PIGains, SpeedPI
from hil_bridge.watchdog import (Fault, WatchdogParams, check_age, check_deadline,
                                 check_sensors)

__all__ = ["HilParams", "CarSummary", "HilRun", "run_hil"]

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
        if self.speed_reference not in ("one_step", "integrated"):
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


@dataclass(frozen=True)
class CarSummary:
    """One game car's run: timing per control step after ``latency_skip_s``, and its faults."""

    vehicle: str
    controller: str
    role: str
    control_steps: int
    latency: LatencySummary
    faults: tuple[Fault, ...]


@dataclass(frozen=True)
class HilRun:
    """What a run returns."""

    cars: tuple[CarSummary, ...]
    jitter_us: LatencySummary  # realtime only: tick wake-up lateness


class _Car:
    """Mutable state of one game car's control loop."""

    def __init__(self, vid: str, spec: GameSpec, qcar: QCar2, path: Path, s0_sumo: float,
                 length_m: float, width_m: float, params: HilParams, rng: np.random.Generator,
                 phase_s: float) -> None:
        self.vid, self.spec, self.qcar, self.path = vid, spec, qcar, path
        self.s0_sumo, self.length_m, self.width_m = s0_sumo, length_m, width_m
        self.params = params
        self.next_tick_s = phase_s
        self.pi = SpeedPI(params.pi)
        self.ref_mps = 0.0
        self.link = DelayedLink(params.link, np.random.default_rng(rng.integers(2 ** 63)))
        self.controllers: dict[float, Controller] = {}
        self.counts0: int | None = None
        self.latency: list[tuple[float, float]] = []
        self.faults: list[Fault] = []
        self.truth_at_step: float = 0.0  # true progress [QCar m] at the last SUMO step

    def progress_true_m(self) -> float:
        if isinstance(self.qcar, SimulatedQCar2):
            return self.qcar.true_position_m
        return self.estimate()[0]  # a real car: its own odometry is all we have

    def speed_true_mps(self) -> float:
        if isinstance(self.qcar, SimulatedQCar2):
            return self.qcar.true_speed_mps
        return self.estimate()[1]

    def estimate(self) -> tuple[float, float]:
        """(progress [m] from the start, speed [m/s]) from the last read."""
        counts = int(self.qcar.motorEncoder)
        if self.counts0 is None:
            self.counts0 = counts
        return (counts - self.counts0) * METRES_PER_ENCODER_COUNT, max(float(self.qcar.motorTach), 0.0)


@dataclass
class _Background:
    """A SUMO-driven vehicle as the cars sense it (``path`` None: a route we cannot follow)."""

    path: Path | None
    s0_sumo: float
    length_m: float
    width_m: float
    link: DelayedLink
    s_sumo: float = 0.0
    v_sumo: float = 0.0
    t_obs: float = 0.0


def run_hil(world: SumoWorld, params: HilParams, seed: int, end_s: float,
            latency_skip_s: float = 0.0,
            make_car: Callable[[str, int], QCar2] | None = None,
            on_sample: Callable[[float, Mapping[str, tuple[Path, float, float, bool]]], None]
            | None = None,
            clock_ns: Callable[[], int] = time.perf_counter_ns,
            base: GameParams = GameParams()) -> HilRun:
    """Run the SUMO world with every ``gt.controller`` vehicle driven as a (simulated) QCar 2.

    Parameters
    ----------
    world
        A started simulation (step length: the game's ``dt_s``).
    params
        Loop, plant and sensing parameters.
    seed
        Seeds every car's plant, link noise, phase and jitter (same seed, same run).
    end_s
        Simulation end [s].
    latency_skip_s
        Control steps before this time are left out of the timing figures.
    make_car
        ``(vehicle id, seed) -> QCar2``; default: a :class:`SimulatedQCar2` with ``params``.
    on_sample
        Called on the world's 100 Hz grid with every vehicle's (path, position along it [SUMO m],
        speed [SUMO m/s], game-controlled) at that instant.
    clock_ns
        Times the decisions (and paces ``realtime`` runs).

    Raises
    ------
    SpecError
        A bad ``gt.*`` parameter, or a game car that does not start from rest.
    """
    scale = params.scale
    dt = world.step_length_s()
    period = params.period_s
    ticks_per_step = int(round(dt / period))
    if abs(ticks_per_step * period - dt) > 1e-9:
        raise SpecError(f"control period {period} s does not divide SUMO's step {dt} s")
    seeds = np.random.SeedSequence(seed)
    rng_master = np.random.default_rng(seeds)
    cars: dict[str, _Car] = {}
    background: dict[str, _Background] = {}
    conflicts = ConflictCache()
    jitter: list[float] = []
    finished: list[CarSummary] = []
    warm_up(base)
    wall0 = time.perf_counter()

    def make(vid: str, car_seed: int) -> QCar2:
        if make_car is not None:
            return make_car(vid, car_seed)
        return SimulatedQCar2(seed=car_seed, drivetrain=params.drivetrain, sensors=params.sensors,
                              pwm_limit=params.pi.limit)

    def close_car(vid: str) -> None:
        car = cars.pop(vid)
        stop_and_terminate(car.qcar)
        finished.append(_summary(car, latency_skip_s))

    try:
        while True:
            t_step = world.time_s()
            if t_step >= end_s - 1e-9:
                break
            present = world.vehicle_ids()
            if not present and world.min_expected() == 0:
                break
            obs = world.observe_all(present)
            for vid in [v for v in cars if v not in obs]:
                close_car(vid)
                conflicts.forget(vid)
            for vid in [v for v in background if v not in obs]:
                del background[vid]
                conflicts.forget(vid)
            for vid in present:
                if vid not in cars and vid not in background:
                    _register(world, vid, obs[vid], base, params, rng_master, make, cars,
                              background)
            for vid, b in background.items():
                o = obs[vid]
                if b.path is None or b.path.offset_of(o.lane_id) is None:
                    _rebuild_background(world, vid, o, b)  # e.g. after a lane change
                if b.path is not None:
                    b.s_sumo = _centre_s(b.path, o)
                b.v_sumo = o.speed_mps
                b.t_obs = t_step
            for car in cars.values():
                car.truth_at_step = car.progress_true_m()
            events: list[tuple[float, int, str]] = []
            for j in range(ticks_per_step):
                events.append((t_step + j * period, 0, ""))  # the world's grid: sample, sense
            for vid, car in cars.items():
                while car.next_tick_s < t_step + dt - 1e-12:
                    events.append((max(car.next_tick_s, t_step), 1, vid))
                    jit = rng_master.normal(0.0, params.jitter_s) if params.jitter_s else 0.0
                    car.next_tick_s += period + jit
            events.sort()
            for t, kind, vid in events:
                for car in cars.values():
                    if isinstance(car.qcar, SimulatedQCar2):
                        car.qcar.advance(max(t - car.qcar.time_s, 0.0))
                if kind == 0:
                    _sense_background(background, t, scale)
                    if on_sample:
                        on_sample(t, _sample(cars, background, t, scale))
                    continue
                if params.realtime:
                    target = wall0 + t
                    while (now := time.perf_counter()) < target:
                        time.sleep(min(target - now, 0.002))
                    jitter.append((time.perf_counter() - target) * 1e6)
                _tick(cars[vid], t, cars, background, conflicts, params, clock_ns, base)
            t_end = t_step + dt
            for car in cars.values():
                if isinstance(car.qcar, SimulatedQCar2):
                    car.qcar.advance(max(t_end - car.qcar.time_s, 0.0))
                moved_sumo = scale.to_sumo_m(car.progress_true_m() - car.truth_at_step)
                world.set_speed(car.vid, max(moved_sumo / dt, 0.0))
            world.step()
    finally:
        for vid in list(cars):
            close_car(vid)
    return HilRun(tuple(finished), summarise_latency(jitter))


def _rebuild_background(world: SumoWorld, vid: str, o: VehicleObservation,
                        b: _Background) -> None:
    """A new path for a background vehicle, its progress carried over (None if unfollowable)."""
    progress = b.s_sumo - b.s0_sumo
    try:
        b.path = build_path(world, o.lane_id, world.route_ahead(vid))
    except PathError:
        b.path = None
        return
    b.s0_sumo = _centre_s(b.path, o) - progress


def _register(world: SumoWorld, vid: str, o: VehicleObservation, base: GameParams,
              params: HilParams, rng: np.random.Generator, make: Callable[[str, int], QCar2],
              cars: dict[str, _Car], background: dict[str, _Background]) -> None:
    spec = parse_spec(lambda k: world.parameter(vid, k), f"vehicle {vid!r}", base)
    try:
        path: Path | None = build_path(world, o.lane_id, world.route_ahead(vid))
    except PathError:
        if spec is not None:
            raise  # a game car must be able to follow its route
        path = None
    s0 = _centre_s(path, o) if path is not None else 0.0
    if spec is None:
        background[vid] = _Background(path, s0, o.length_m, o.width_m,
                                      DelayedLink(params.link,
                                                  np.random.default_rng(rng.integers(2 ** 63))),
                                      s0, o.speed_mps, world.time_s())
        return
    if o.speed_mps > 1e-9:
        raise SpecError(f"vehicle {vid!r}: a QCar starts from rest in the hil stage "
                        f"(it departs at {o.speed_mps} m/s)")
    world.take_control(vid)
    car_seed = int(rng.integers(2 ** 31))
    phase = float(rng.uniform(0.0, params.period_s))
    car = _Car(vid, spec, make(vid, car_seed), path, s0, o.length_m, o.width_m, params,
               np.random.default_rng(car_seed + 1), world.time_s() + phase)
    car.qcar.read()
    car.estimate()  # fixes the encoder's zero
    cars[vid] = car


def _centre_s(path: Path, o: VehicleObservation) -> float:
    off = path.offset_of(o.lane_id)
    if off is None:
        raise SpecError(f"vehicle {o.vehicle_id!r} is off its path (lane {o.lane_id!r})")
    return off + o.lane_pos_m - o.length_m / 2


def _sense_background(background: dict[str, _Background], t: float, scale: ScaleMap) -> None:
    for b in background.values():
        s_now = b.s_sumo + b.v_sumo * (t - b.t_obs)  # between SUMO steps: constant speed
        b.link.send(t, scale.to_qcar_m(s_now - b.s0_sumo), scale.to_qcar_mps(b.v_sumo))


def _sample(cars: dict[str, _Car], background: dict[str, _Background], t: float,
            scale: ScaleMap) -> dict[str, tuple[Path, float, float, bool]]:
    out: dict[str, tuple[Path, float, float, bool]] = {}
    for vid, c in cars.items():
        out[vid] = (c.path, c.s0_sumo + scale.to_sumo_m(c.progress_true_m()),
                    scale.to_sumo_mps(c.speed_true_mps()), True)
    for vid, b in background.items():
        if b.path is not None:
            out[vid] = (b.path, b.s_sumo + b.v_sumo * (t - b.t_obs), b.v_sumo, False)
    return out


def _tick(car: _Car, t: float, cars: dict[str, _Car], background: dict[str, _Background],
          conflicts: ConflictCache, params: HilParams,
          clock_ns: Callable[[], int], base: GameParams) -> None:
    scale = params.scale
    wd = params.watchdog
    qcar = car.qcar
    qcar.read()
    fault = check_sensors((float(qcar.motorTach), float(qcar.motorEncoder)))
    kind = "sensor_invalid" if fault else ""
    pos_m, v_m = (0.0, 0.0) if fault else car.estimate()
    if not fault:
        car.link.send(t, pos_m, v_m)  # what the others will know of this car, after the latency
    me_s = car.s0_sumo + scale.to_sumo_m(pos_m)
    accel = math.inf
    compute_ns = 0
    waiting = False
    if not fault:
        others: list[tuple[str, Path, float, StateMessage | None, float, float]] = []
        for oid, other in cars.items():
            if oid != car.vid:
                others.append((oid, other.path, other.s0_sumo, other.link.receive(t),
                               other.length_m, other.width_m))
        for oid, b in background.items():
            if b.path is not None:
                others.append((oid, b.path, b.s0_sumo, b.link.receive(t), b.length_m, b.width_m))
        t0 = clock_ns()
        try:
            for oid, path, s0, msg, length, width in others:
                c = conflicts.get(car.vid, car.path, oid, path)
                if c is None:
                    continue
                if msg is None:
                    waiting = True  # no word from it yet: do not speed up (most cautious: hold)
                    continue
                age_reason = check_age(t - msg.sent_s, wd)
                if age_reason:
                    fault, kind = age_reason, "stale_data"
                    break
                d_me = c.s_a - me_s
                d_other = c.s_b - (s0 + scale.to_sumo_m(msg.position_m))
                if d_me < -(car.length_m + width) / 2 or d_other < -(length + car.width_m) / 2:
                    continue
                a = car.spec.controller_at(c.angle_rad, car.controllers).decide(
                    VehicleState(scale.to_qcar_m(d_me), v_m),
                    VehicleState(scale.to_qcar_m(d_other), msg.speed_mps))
                accel = min(accel, a)
            if not fault and waiting:
                accel = min(accel, 0.0)
            if not fault and accel == math.inf:
                accel = free_action(VehicleState(0.0, v_m), car.spec.params)
        except Exception as exc:  # the watchdog's job: a controller failure stops the car
            fault, kind = f"{type(exc).__name__}: {exc}", "controller_exception"
        compute_ns = clock_ns() - t0
        car.latency.append((t, compute_ns / 1000.0))
        late = check_deadline(compute_ns / 1e9, wd)
        if late and not fault:
            if wd.enforce_deadline:
                fault, kind = late, "missed_deadline"
            else:
                car.faults.append(Fault(t, car.vid, "missed_deadline", late, acted=False))
    if fault:
        car.faults.append(Fault(t, car.vid, kind, fault))
        car.pi.reset()
        car.ref_mps = v_m
        qcar.write(0.0, 0.0)
        return
    if params.speed_reference == "one_step":
        # the model's next speed, v(t+1) = max(v + u dt, 0) with the game's dt, from the estimate
        ref = min(max(v_m + accel * car.spec.params.dt_s, 0.0), params.v_max_mps)
    else:  # integrated: the acceleration accumulated into a speed profile every control period
        car.ref_mps = min(max(car.ref_mps + accel * params.period_s, 0.0), params.v_max_mps)
        ref = car.ref_mps
    qcar.write(car.pi.step(ref, v_m, params.period_s), 0.0)


def _summary(car: _Car, skip_s: float) -> CarSummary:
    lat = summarise_latency([us for t, us in car.latency if t >= skip_s - 1e-9])
    return CarSummary(car.vid, car.spec.controller, car.spec.role, len(car.latency), lat,
                      tuple(car.faults))
