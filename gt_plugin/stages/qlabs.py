"""The qlabs stage: a case on two virtual QCar 2s in Quanser Interactive Labs (the paper's stage 2).

The scene is built through Quanser's ``qvl`` (:class:`hil_bridge.qlabs.QLabsScene`): the ego
spawned on the x axis heading +x, the obstacle on the line at the case's crossing angle, each at its
case distance from the conflict point (the world origin, or ``origin_m``). A game car is driven by
the hil stage's 100 Hz loop (:class:`hil_bridge.QCarDriver`: odometry, PI speed loop, watchdog)
through :class:`hil_bridge.PalQCar2` against QLabs' virtual QCar 2, one real-time model and one
HIL port per car; it decides through the one control policy from its own odometry and the other
car's state over the same delayed, noisy link as on the hil stage. A scripted obstacle (constant
speed, fast-then-brake) has no model: its profile is integrated here and sent to QLabs as its speed.
The truth (both poses) is what QLabs reports every tick; the metrics are the other stages'.

QLabs runs in real time, so does this loop (a trial lasts its case's duration), one trial at a
time. Without ``qvl`` or ``pal`` (neither is on PyPI) the stage fails with one line naming what is
missing and where it comes from.

Quanser's code does not raise when a car is missing (pal prints and carries on; qvl returns None
where it cannot start a model), so the stage checks that each car responds
(:class:`hil_bridge.qlabs.ResponseChecks`): a None from the model's start, a HIL card pal cannot
open within ``open_s`` of the start, or a car that does not move ``min_motion_m`` in ``bound_s``
of commands to move, and it stops with one :class:`hil_bridge.qlabs.CarNotRespondingError` naming
the car and its port, after the same shutdown as every trial (zero command, models stopped).
Tested against stand-in ``qvl`` and ``pal`` modules that record every call
(``tests/integration/test_qlabs_stage.py``); no QLabs was run.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Callable, ClassVar

import numpy as np

from gt_plugin.control import Controller, EgoView
from gt_plugin.game import VehicleState, warm_up
from gt_plugin.geometry import QCAR2_BODY
from gt_plugin.measure.metrics import summarise_latency
from gt_plugin.measure.recorder import PAIR_NAMES, PairRecorder, PairResult
from gt_plugin.scenario import CaseSpec, build_controller
from gt_plugin.perception import GameVehicle, register_game_vehicle, view_of
from gt_plugin.specs import GameSpec
from gt_plugin.stages.ideal import WORLD_SCALE, pair_knowledge
from hil_bridge import DelayedLink, HilParams, PalQCar2, QCarDriver
from hil_bridge.driver import braking_response
from hil_bridge.pal_adapter import CardNotOpenError
from hil_bridge.protocol import QCar2, stop_and_terminate
from hil_bridge.qlabs import (CarNotRespondingError, CommandedQCar, QLabsScene, ResponseChecks,
                              ResponseWatch)

__all__ = ["QLabsStage", "run_case_on_qlabs"]

@dataclass
class _Car:
    """One vehicle of the pair in QLabs."""

    name: str
    actor: int
    d0_m: float  # its distance to the conflict point at the start [QCar m]
    direction: tuple[float, float]  # its unit heading
    controller: Controller
    game: GameVehicle | None  # game cars only
    driver: QCarDriver | None  # game cars only
    link: DelayedLink
    v_mps: float = 0.0  # a scripted car's speed [QCar m/s]
    progress_m: float = 0.0  # a scripted car's distance covered [QCar m]
    latency_us: list[tuple[float, float]] = field(default_factory=list)
    last_pose: tuple[float, float, float] | None = None
    port: int | None = None  # its model's HIL port (game cars)
    watch: ResponseWatch | None = None  # until it first moves
    first_pose: tuple[float, float, float] | None = None


def _make_pal_car(hil_port: int, params: HilParams) -> QCar2:
    return PalQCar2(hil_port=hil_port, pwm_limit=params.pi.limit, virtual_qcar2=True)


def run_case_on_qlabs(case: CaseSpec, seed: int, params: HilParams, policy: str,
                      scene: QLabsScene, latency_skip_s: float = 0.0,
                      clock: Callable[[], float] = time.perf_counter,
                      sleep: Callable[[float], None] = time.sleep,
                      make_car: Callable[[int, HilParams], QCar2] = _make_pal_car,
                      clock_ns: Callable[[], int] = time.perf_counter_ns,
                      checks: ResponseChecks = ResponseChecks()) -> PairResult:
    """Run one trial of ``case`` in QLabs, in real time by ``clock`` and ``sleep``.

    Raises
    ------
    hil_bridge.qlabs.QLabsUnavailableError, hil_bridge.QCarUnavailableError
        Without qvl or pal, with QLabs not listening, or a car that cannot be spawned or opened.
    hil_bridge.qlabs.CarNotRespondingError
        A car that does not respond (``checks``), after the trial's shutdown.
    """
    p = case.params
    warm_up(p)
    angle = p.crossing_angle_rad
    rng = np.random.default_rng(seed)
    specs = (case.ego, case.obstacle)
    dirs = ((1.0, 0.0), (math.cos(angle), math.sin(angle)))
    cars: list[_Car] = []
    scene.open()
    try:
        for k, (spec, d) in enumerate(zip(specs, dirs)):
            ctrl = build_controller(spec, p)
            scene.spawn(k, -spec.distance_m * d[0], -spec.distance_m * d[1],
                        math.atan2(d[1], d[0]))
            link = DelayedLink(params.link, np.random.default_rng(rng.integers(2 ** 63)))
            car = _Car(PAIR_NAMES[k], k, spec.distance_m, d, ctrl, None, None, link,
                       v_mps=spec.speed_mps)
            if ctrl.is_game:
                car.game = _register(car.name, ctrl, policy, params, p.dt_s)
            cars.append(car)
        game = [c for c in cars if c.controller.is_game]
        for k, car in enumerate(game):  # every model started before any is waited for
            car.port = scene.start_model(car.actor, k, car.name).hil
        for car in game:
            qcar = CommandedQCar(_open_car(car, params, make_car, clock, sleep, checks))
            car.driver = QCarDriver(car.name, qcar, params)
            car.driver.start()
        for car in cars:
            car.watch = ResponseWatch(car.name, car.actor, car.port, checks)
        scene.watch(0)
        return _loop(case, cars, params, scene, latency_skip_s, clock, sleep, clock_ns)
    finally:
        try:
            for car in cars:
                if car.driver is not None:
                    stop_and_terminate(car.driver.qcar)
                elif not car.controller.is_game and car.v_mps > 0:
                    scene.drive(car.actor, 0.0)
        finally:
            scene.close()


def _open_car(car: _Car, params: HilParams, make_car: Callable[[int, HilParams], QCar2],
              clock: Callable[[], float], sleep: Callable[[float], None],
              checks: ResponseChecks) -> QCar2:
    """pal's car on ``car``'s HIL port, tried again until its model serves the port (a model
    started on Windows runs only some time after qvl returns) or ``checks.open_s`` has passed."""
    assert car.port is not None
    t0 = clock()
    while True:
        try:
            return make_car(car.port, params)
        except CardNotOpenError:
            if clock() - t0 >= checks.open_s:
                raise CarNotRespondingError(
                    car.name, car.actor, car.port,
                    f"pal could not open its HIL card in {checks.open_s:g} s after its model's "
                    "start (pal printed why; did quarc_run start the model?)") from None
            sleep(checks.retry_s)


def _loop(case: CaseSpec, cars: list[_Car], params: HilParams, scene: QLabsScene,
          latency_skip_s: float, clock: Callable[[], float], sleep: Callable[[float], None],
          clock_ns: Callable[[], int]) -> PairResult:
    p = case.params
    period = params.period_s
    ticks = int(round(case.duration_s / period))
    rec = PairRecorder(QCAR2_BODY, QCAR2_BODY)
    start = clock()
    for k in range(ticks + 1):
        t = round(k * period, 9)
        wait = start + t - clock()
        if wait > 0:
            sleep(wait)
        poses = [scene.pose(c.actor) for c in cars]
        rec.poses(t, poses[0], poses[1])
        for c, pose in zip(cars, poses):
            if c.driver is None and c.watch is not None:  # moved as QLabs reports it
                if c.first_pose is None:
                    c.first_pose = pose
                c.watch.update(t, c.v_mps, math.hypot(pose[0] - c.first_pose[0],
                                                      pose[1] - c.first_pose[1]))
        for c, pose in zip(cars, poses):
            d_true = -(pose[0] * c.direction[0] + pose[1] * c.direction[1])
            v_true = 0.0 if c.last_pose is None or k == 0 else math.hypot(
                pose[0] - c.last_pose[0], pose[1] - c.last_pose[1]) / period
            c.last_pose = pose
            rec.vehicle(t, c.name, c.controller.is_game, d_true, v_true)
        if k == ticks:
            break
        for c in cars:  # every car reports first, then decides on what it has received
            if c.driver is None:
                c.link.send(t, c.progress_m, c.v_mps)
        for i, c in enumerate(cars):
            other = cars[1 - i]
            if c.driver is None:
                _script(c, p.dt_s, period, scene)
                continue
            fault, pos, v = c.driver.sense()
            if fault:
                c.driver.stop(t, "sensor_invalid", fault)
                continue
            qcar = c.driver.qcar
            if c.watch is not None and isinstance(qcar, CommandedQCar):
                c.watch.update(t, qcar.last_throttle, pos)  # its own odometry, the last throttle
            c.link.send(t, pos, v)
            t0 = clock_ns()
            view = _view(c, other, pos, v, t, params, case)
            assert c.game is not None
            accel = c.game.policy.decide(view).accel_mps2 / WORLD_SCALE
            c.latency_us.append((t, (clock_ns() - t0) / 1000.0))
            c.driver.drive(accel, p.dt_s)
    result = rec.result(latency_skip_s)
    lat = [summarise_latency([us for t, us in c.latency_us if t >= latency_skip_s - 1e-9])
           for c in cars]
    return PairResult(result.trace, replace(result.metrics, ego_latency=lat[0],
                                            obstacle_latency=lat[1]))


def _script(c: _Car, model_dt_s: float, period_s: float, scene: QLabsScene) -> None:
    """A scripted obstacle: its profile's acceleration, integrated over one tick, as its speed."""
    d = c.d0_m - c.progress_m
    a = float(c.controller.decide(VehicleState(d, c.v_mps), ()))
    c.v_mps = max(c.v_mps + a * period_s, 0.0)
    c.progress_m += c.v_mps * period_s
    scene.drive(c.actor, c.v_mps)


def _register(name: str, ctrl: Controller, policy: str, params: HilParams,
              dt_s: float) -> GameVehicle:
    """A game car of the pair, registered as every stage registers its game vehicles."""

    def braking(spec: GameSpec) -> tuple[float, float]:
        # the hil stage's model of the QCar's braking: QLabs' car would have to be measured
        acts = spec.params.actions_mps2
        b = braking_response(params, max(acts), min(acts), spec.params.dt_s)
        return b.delay_s, b.decel_mps2 * WORLD_SCALE

    spec = GameSpec(ctrl.name, ctrl.role or "-", ctrl.params, policy)  # type: ignore[arg-type]
    return register_game_vehicle(name, spec, dt_s, WORLD_SCALE, braking=braking)


def _view(c: _Car, other: _Car, pos_m: float, v_mps: float, t: float, params: HilParams,
          case: CaseSpec) -> EgoView:
    """What car ``c`` knows: the ideal stage's view of the pair, from its own odometry and the
    other's last report (none yet: the other is not known, and the policy holds the car), with
    its uncertainty and braking.

    Those are the hil stage's models (``HilParams.bounds``, ``braking_response``): QLabs does not
    publish its virtual sensors' errors, so the bounds of the simulated QCar 2 stand in for them,
    an assumption a QLabs run would have to check."""
    msg = other.link.receive(t)
    assert c.game is not None
    acts = case.params.actions_mps2
    braking = (c.game.brake_delay_s, c.game.brake_decel_mps2)
    if msg is None:
        own = params.bounds(pos_m, v_mps, 0.0, 0.0, max(abs(a) for a in acts))
        scene, ego = pair_knowledge(c.name, other.name, VehicleState(c.d0_m - pos_m, v_mps),
                                    None, case.params.crossing_angle_rad, QCAR2_BODY,
                                    other.controller, other.game, 0.0,
                                    (own.own_position_m, own.own_speed_mps, 0.0, 0.0), braking)
        return view_of(scene, ego, WORLD_SCALE, t)
    b = params.bounds(pos_m, v_mps, msg.position_m, msg.speed_mps, max(abs(a) for a in acts))
    scene, ego = pair_knowledge(c.name, other.name, VehicleState(c.d0_m - pos_m, v_mps),
                                VehicleState(other.d0_m - msg.position_m, msg.speed_mps),
                                case.params.crossing_angle_rad, QCAR2_BODY, other.controller,
                                other.game, t - msg.sent_s,
                                (b.own_position_m, b.own_speed_mps, b.other_position_m,
                                 b.other_speed_mps), braking)
    return view_of(scene, ego, WORLD_SCALE, t)


@dataclass(frozen=True)
class QLabsStage:
    """The qlabs stage of the batch (real time, one trial at a time).

    Attributes
    ----------
    params
        The car-side loop: rate, PI, link, watchdog (the sensors are QLabs' own).
    policy
        The control policy of the game cars.
    host
        Where QLabs runs.
    origin_m
        Where the conflict point lies in the QLabs world [QCar metres].
    checks
        When a car counts as not responding.
    """

    params: HilParams = field(default_factory=HilParams)
    policy: str = "paper"
    host: str = "localhost"
    origin_m: tuple[float, float] = (0.0, 0.0)
    checks: ResponseChecks = field(default_factory=ResponseChecks)
    name: ClassVar[str] = "qlabs"

    def run_case(self, case: CaseSpec, seed: int, latency_skip_s: float = 0.0) -> PairResult:
        """One trial of ``case`` in QLabs."""
        return run_case_on_qlabs(case, seed, self.params, self.policy,
                                 QLabsScene(self.host, origin_m=self.origin_m), latency_skip_s,
                                 checks=self.checks)
