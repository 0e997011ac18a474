"""The physical-style loop: each game car runs its own 100 Hz control loop inside a SUMO world.

SUMO provides the world at its 0.1 s step. Between two SUMO steps every game car ticks at
``control_hz`` on its own phase (optional jitter). A tick:

1. the car senses itself (:meth:`hil_bridge.QCarDriver.sense`: encoder odometry and tach);
2. it sends its estimate to the others and receives theirs through
   :class:`hil_bridge.DelayedLink`; SUMO's background vehicles are sensed through the same link
   model;
3. it decides with the one control policy (:mod:`gt_plugin.control.policy`), exactly as the SUMO
   loop does, from what it knows: an :class:`~gt_plugin.control.EgoView` built from its estimate
   and the received states;
4. the car tracks the chosen acceleration (:meth:`hil_bridge.QCarDriver.drive`).

The watchdog zeroes the throttle on a NaN/inf reading, peer data older than its limit, an exception
while deciding, and (when enforced) a missed deadline; every fault is recorded.

After the ticks of a SUMO step the cars' realised motion (the plant's true displacement, or the
estimate for a real car) is fed back into SUMO as the speed that moves each car exactly that far.
Listeners get a snapshot on the world's 100 Hz grid, with the true states.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Iterable

import numpy as np

from gt_plugin.control import Decision, EgoView
from gt_plugin.game import GameParams, warm_up
from gt_plugin.geometry import ConflictCache, Path, PathError, build_path, centre_s
from gt_plugin.measure.listener import (DecisionSample, StepListener, StepSnapshot,
                                        VehicleSample, cleanup, notify)
from gt_plugin.measure.metrics import LatencySummary, summarise_latency
from gt_plugin.perception import (QCAR_LINK_KNOWS, EgoKnowledge, GameVehicle, PathScene,
                                  Sighting, register_game_vehicle, view_of)
from gt_plugin.specs import GameSpec, SpecError, parse_spec
from gt_plugin.sumo.world import SumoWorld, VehicleObservation
from hil_bridge import DelayedLink, Fault, HilParams, QCarDriver, SimulatedQCar2
from hil_bridge.driver import braking_response
from hil_bridge.protocol import QCar2
from hil_bridge.watchdog import check_age, check_deadline

__all__ = ["CarSummary", "HilRun", "run_hil"]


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
class Pacing:
    """How a ``realtime`` run kept to its schedule: tick ``k`` of a car is due ``t_k`` seconds of
    wall time after the loop started (its simulated time); its lateness is when it woke minus
    that (never negative when the loop waits for the schedule; a free run would be early).

    Attributes
    ----------
    ticks
        Control ticks paced.
    simulated_s, wall_s
        Simulated span of the loop and the wall time it took [s].
    lateness_min_us, lateness_median_us, lateness_p95_us, lateness_max_us
        Tick lateness [us].
    """

    ticks: int
    simulated_s: float
    wall_s: float
    lateness_min_us: float
    lateness_median_us: float
    lateness_p95_us: float
    lateness_max_us: float


def _pacing(lateness_us: list[float], simulated_s: float, wall_s: float) -> Pacing:
    arr = np.asarray(lateness_us, dtype=float)
    if arr.size == 0:
        return Pacing(0, simulated_s, wall_s, math.nan, math.nan, math.nan, math.nan)
    return Pacing(int(arr.size), simulated_s, wall_s, float(arr.min()), float(np.median(arr)),
                  float(np.percentile(arr, 95)), float(arr.max()))


@dataclass(frozen=True)
class HilRun:
    """What a run returns: each car's summary, and for a ``realtime`` run its pacing."""

    cars: tuple[CarSummary, ...]
    pacing: Pacing | None = None


@dataclass
class _Car:
    """One game car in the loop: its registration, QCar driver, outgoing link and path."""

    game: GameVehicle
    driver: QCarDriver
    link: DelayedLink
    path: Path
    s0_sumo: float
    length_m: float
    width_m: float
    next_tick_s: float
    latency: list[tuple[float, float]] = field(default_factory=list)
    truth_at_step: float = 0.0  # true progress [QCar m] at the last SUMO step

    @property
    def vid(self) -> str:
        return self.game.vehicle_id

    @property
    def spec(self) -> GameSpec:
        return self.game.spec

    @property
    def accel_bound_mps2(self) -> float:
        """The largest acceleration its game commands [QCar m/s^2] (the bound on every car)."""
        return max(abs(a) for a in self.spec.params.actions_mps2)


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
            listeners: Iterable[StepListener] = (),
            clock_ns: Callable[[], int] = time.perf_counter_ns,
            base: GameParams = GameParams(), policy: str = "paper") -> HilRun:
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
        ``(vehicle id, seed) -> QCar2``; default: a :class:`hil_bridge.SimulatedQCar2` with
        ``params``.
    listeners
        Step listeners, called on the world's 100 Hz grid with the true states and the decisions
        taken since the last call.
    clock_ns
        Times the decisions (and paces ``realtime`` runs).
    base
        The game parameters every ``gt.*`` override starts from.
    policy
        The control policy's name.

    Raises
    ------
    SpecError
        A bad ``gt.*`` parameter, a controller step other than SUMO's, or a game car that does
        not start from rest.
    PathError
        A game car's route cannot be followed.
    """
    scale = params.scale
    dt = world.step_length_s()
    period = params.period_s
    ticks_per_step = int(round(dt / period))
    if abs(ticks_per_step * period - dt) > 1e-9:
        raise SpecError(f"control period {period} s does not divide SUMO's step {dt} s")
    rng_master = np.random.default_rng(np.random.SeedSequence(seed))
    cars: dict[str, _Car] = {}
    background: dict[str, _Background] = {}
    conflicts = ConflictCache()
    jitter: list[float] = []
    finished: list[CarSummary] = []
    pending: list[DecisionSample] = []
    active = list(listeners)
    warm_up(base)
    wall0 = time.perf_counter()

    def make(vid: str, car_seed: int) -> QCar2:
        if make_car is not None:
            return make_car(vid, car_seed)
        return SimulatedQCar2(seed=car_seed, drivetrain=params.drivetrain, sensors=params.sensors,
                              pwm_limit=params.pi.limit)

    def close_car(vid: str) -> None:
        car = cars.pop(vid)
        car.driver.close()
        finished.append(_summary(car, latency_skip_s))

    t_step = t_begin = world.time_s()
    try:
        while True:
            t_step = world.time_s()
            if t_step >= end_s - 1e-9:
                break
            present = world.vehicle_ids()
            if not present and world.min_expected() == 0:
                break
            obs = world.observe_all(present, False)  # lane, place, speed: all the bridge reads
            for vid in [v for v in cars if v not in obs]:
                close_car(vid)
                conflicts.forget(vid)
            for vid in [v for v in background if v not in obs]:
                del background[vid]
                conflicts.forget(vid)
            for vid in present:
                if vid not in cars and vid not in background:
                    _register(world, vid, obs[vid], base, params, dt, rng_master, make, policy,
                              cars, background)
            for vid, b in background.items():
                o = obs[vid]
                if b.path is None or b.path.offset_of(o.lane_id) is None:
                    _rebuild_background(world, vid, o, b)  # e.g. after a lane change
                if b.path is not None:
                    b.s_sumo = centre_s(b.path, vid, o.lane_id, o.lane_pos_m, o.length_m)
                b.v_sumo = o.speed_mps
                b.t_obs = t_step
            for car in cars.values():
                car.truth_at_step = car.driver.progress_true_m()
            collisions = tuple(world.collisions()) if active else ()  # only listeners read it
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
                    car.driver.advance_to(t)
                if kind == 0:
                    _sense_background(background, t, params)
                    if active:
                        notify(active, StepSnapshot(t, scale.sumo_m_per_qcar_m,
                                                    _samples(cars, background, t, params),
                                                    tuple(pending), collisions))
                        collisions = ()
                    pending.clear()
                    continue
                if params.realtime:
                    target = wall0 + (t - t_begin)
                    while (now := time.perf_counter()) < target:
                        time.sleep(min(target - now, 0.002))
                    jitter.append((time.perf_counter() - target) * 1e6)
                t_tick = clock_ns()
                sample = _tick(cars[vid], t, cars, background, conflicts, params, clock_ns)
                if sample is not None and active:
                    pending.append(sample._replace(step_us=(clock_ns() - t_tick) / 1000.0))
            t_end = t_step + dt
            for car in cars.values():
                car.driver.advance_to(t_end)
                moved_sumo = scale.to_sumo_m(car.driver.progress_true_m() - car.truth_at_step)
                world.set_speed(car.vid, max(moved_sumo / dt, 0.0))
            world.step()
    finally:
        for vid in list(cars):
            close_car(vid)
    if params.realtime:  # the span's last period lasts its time too
        while (now := time.perf_counter()) < wall0 + (t_step - t_begin):
            time.sleep(min(wall0 + (t_step - t_begin) - now, 0.002))
    wall_s = time.perf_counter() - wall0
    cleanup(active, t_step)
    pacing = _pacing(jitter, t_step - t_begin, wall_s) if params.realtime else None
    return HilRun(tuple(finished), pacing)


def _rebuild_background(world: SumoWorld, vid: str, o: VehicleObservation,
                        b: _Background) -> None:
    """A new path for a background vehicle, its progress carried over (None if unfollowable)."""
    progress = b.s_sumo - b.s0_sumo
    try:
        b.path = build_path(world, o.lane_id, world.route_ahead(vid))
    except PathError:
        b.path = None
        return
    b.s0_sumo = centre_s(b.path, vid, o.lane_id, o.lane_pos_m, o.length_m) - progress


def _register(world: SumoWorld, vid: str, o: VehicleObservation, base: GameParams,
              params: HilParams, dt: float, rng: np.random.Generator,
              make: Callable[[str, int], QCar2], policy: str, cars: dict[str, _Car],
              background: dict[str, _Background]) -> None:
    limits = world.limits(vid)
    spec = parse_spec(lambda k: world.parameter(vid, k), f"vehicle {vid!r}", base, policy,
                      limits, params.scale.sumo_m_per_qcar_m)
    try:
        path: Path | None = build_path(world, o.lane_id, world.route_ahead(vid))
    except PathError:
        if spec is not None:
            raise  # a game car must be able to follow its route
        path = None
    s0 = centre_s(path, vid, o.lane_id, o.lane_pos_m, o.length_m) if path is not None else 0.0
    if spec is None:
        background[vid] = _Background(path, s0, o.length_m, o.width_m,
                                      DelayedLink(params.link,
                                                  np.random.default_rng(rng.integers(2 ** 63))),
                                      s0, o.speed_mps, world.time_s())
        return
    assert path is not None

    def braking(spec: GameSpec) -> tuple[float, float]:
        """How its QCar carries out full braking (SUMO units)."""
        acts = spec.params.actions_mps2
        b = braking_response(params, max(acts), min(acts), spec.params.dt_s)
        return b.delay_s, params.scale.to_sumo_mps2(b.decel_mps2)

    game = register_game_vehicle(vid, spec, dt, params.scale.sumo_m_per_qcar_m, limits, braking)
    if o.speed_mps > 1e-9:
        raise SpecError(f"vehicle {vid!r}: a QCar starts from rest in the hil stage "
                        f"(it departs at {o.speed_mps} m/s)")
    world.take_control(vid)
    car_seed = int(rng.integers(2 ** 31))
    phase = float(rng.uniform(0.0, params.period_s))
    # the car's own link noise: drawn from the car's seed (the stream the seeded results rest on)
    link_rng = np.random.default_rng(np.random.default_rng(car_seed + 1).integers(2 ** 63))
    driver = QCarDriver(vid, make(vid, car_seed), params)
    car = _Car(game, driver, DelayedLink(params.link, link_rng), path, s0, o.length_m,
               o.width_m, world.time_s() + phase)
    driver.start()
    cars[vid] = car


def _sense_background(background: dict[str, _Background], t: float, params: HilParams) -> None:
    scale = params.scale
    for b in background.values():
        s_now = b.s_sumo + b.v_sumo * (t - b.t_obs)  # between SUMO steps: constant speed
        b.link.send(t, scale.to_qcar_m(s_now - b.s0_sumo), scale.to_qcar_mps(b.v_sumo))


def _samples(cars: dict[str, _Car], background: dict[str, _Background], t: float,
             params: HilParams) -> dict[str, VehicleSample]:
    """Every followable vehicle's true state at ``t`` (SUMO units)."""
    scale = params.scale
    out: dict[str, VehicleSample] = {}
    for vid, c in cars.items():
        s = c.s0_sumo + scale.to_sumo_m(c.driver.progress_true_m())
        out[vid] = VehicleSample(vid, True, c.path.pose_at(s), c.length_m, c.width_m,
                                 scale.to_sumo_mps(c.driver.speed_true_mps()), math.nan, c.path, s)
    for vid, b in background.items():
        if b.path is not None:
            s = b.s_sumo + b.v_sumo * (t - b.t_obs)
            out[vid] = VehicleSample(vid, False, b.path.pose_at(s), b.length_m, b.width_m,
                                     b.v_sumo, math.nan, b.path, s)
    return out


def _view(car: _Car, me_s: float, pos_m: float, speed_mps: float, t: float,
          cars: dict[str, _Car], background: dict[str, _Background], conflicts: ConflictCache,
          params: HilParams) -> tuple[EgoView | None, str]:
    """What the car knows (SUMO units), or (None, reason) when a peer's state it meets is stale.

    Its perception: its own estimate and its bounds (:meth:`hil_bridge.HilParams.bounds`), and
    every other car and background vehicle as the link delivers it (a car declares its role and
    policy once, with its first message), the report's age and bounds with it."""
    scale = params.scale
    a_bound = car.accel_bound_mps2
    own = params.bounds(pos_m, speed_mps, 0.0, 0.0, a_bound)
    paths: dict[str, Path] = {car.vid: car.path}
    sightings: dict[str, Sighting] = {}
    ages: dict[str, float] = {}

    def sighted(oid: str, path: Path, s0: float, link: DelayedLink, length: float, width: float,
                is_game: bool, declared: tuple[str, str]) -> None:
        paths[oid] = path
        msg = link.receive(t)
        if msg is None:  # no word from it yet
            sightings[oid] = Sighting(oid, False, math.nan, math.nan, length, width,
                                      is_game=is_game)
            return
        b = params.bounds(pos_m, speed_mps, msg.position_m, msg.speed_mps, a_bound)
        ages[oid] = t - msg.sent_s
        sightings[oid] = Sighting(oid, True, s0 + scale.to_sumo_m(msg.position_m),
                                  scale.to_sumo_mps(msg.speed_mps), length, width, "", is_game,
                                  False, *declared, ages[oid], scale.to_sumo_m(b.other_position_m),
                                  scale.to_sumo_mps(b.other_speed_mps))

    for oid, other in cars.items():
        if oid != car.vid:
            sighted(oid, other.path, other.s0_sumo, other.link, other.length_m, other.width_m,
                    True, other.game.declared)
    for oid, b in background.items():
        if b.path is not None:
            sighted(oid, b.path, b.s0_sumo, b.link, b.length_m, b.width_m, False, ("", ""))
    g = car.game
    ego = EgoKnowledge(car.vid, me_s, scale.to_sumo_mps(speed_mps), car.length_m, car.width_m,
                       g.max_accel_mps2, g.max_decel_mps2, "", scale.to_sumo_m(own.own_position_m),
                       scale.to_sumo_mps(own.own_speed_mps), g.brake_delay_s, g.brake_decel_mps2)
    scene = PathScene(QCAR_LINK_KNOWS, paths, sightings, conflicts)
    look = scene.look(ego)
    for m in look.meetings:  # the watchdog: a state it meets may not be too old
        if m.other_id in ages:
            stale = check_age(ages[m.other_id], params.watchdog)
            if stale:
                return None, stale
    return view_of(scene, ego, scale.sumo_m_per_qcar_m, t, look), ""


def _tick(car: _Car, t: float, cars: dict[str, _Car], background: dict[str, _Background],
          conflicts: ConflictCache, params: HilParams,
          clock_ns: Callable[[], int]) -> DecisionSample | None:
    scale = params.scale
    wd = params.watchdog
    driver = car.driver
    fault, pos_m, v_m = driver.sense()
    kind = "sensor_invalid" if fault else ""
    decision: Decision | None = None
    view: EgoView | None = None
    compute_ns = 0
    if not fault:
        car.link.send(t, pos_m, v_m)  # what the others will know of this car, after the latency
        me_s = car.s0_sumo + scale.to_sumo_m(pos_m)
        t0 = clock_ns()
        try:
            view, stale = _view(car, me_s, pos_m, v_m, t, cars, background, conflicts, params)
            if view is None:
                fault, kind = stale, "stale_data"
            else:
                decision = car.game.policy.decide(view)
        except Exception as exc:  # the watchdog's job: a controller failure stops the car
            fault, kind = f"{type(exc).__name__}: {exc}", "controller_exception"
        compute_ns = clock_ns() - t0
        car.latency.append((t, compute_ns / 1000.0))
        late = check_deadline(compute_ns / 1e9, wd)
        if late and not fault:
            if wd.enforce_deadline:
                fault, kind = late, "missed_deadline"
            else:
                driver.note(t, "missed_deadline", late)
    if fault or decision is None or view is None:
        driver.stop(t, kind, fault or "no decision")
        return None
    accel = scale.to_qcar_mps2(decision.accel_mps2)
    driver.drive(accel, car.spec.params.dt_s)
    return DecisionSample(car.vid, t, car.spec.controller, car.spec.role, view, decision,
                          decision.accel_mps2, compute_ns / 1000.0)


def _summary(car: _Car, skip_s: float) -> CarSummary:
    lat = summarise_latency([us for t, us in car.latency if t >= skip_s - 1e-9])
    return CarSummary(car.vid, car.spec.controller, car.spec.role, len(car.latency), lat,
                      tuple(car.driver.faults))
