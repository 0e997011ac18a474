"""The physical-style loop in real libsumo with simulated QCar 2s: faults, determinism, sensing."""

from __future__ import annotations

import io
import math
import sys
from pathlib import Path


from gt_plugin.control import NashController
from gt_plugin.data import scenario_path
from gt_plugin.scenario import load_cases
from gt_plugin.stages.hil import run_case_on_hil
from gt_plugin.stages.hil_loop import run_hil
from gt_plugin.sumo.casefiles import SumoCaseSetup, layout_case, write_case_files
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from hil_bridge import HilParams, LinkParams, PalQCar2, SimulatedQCar2, WatchdogParams

HW = {c.id: c for c in load_cases(scenario_path("paper_hardware"))}


def _case_files(case_id: str, folder: Path) -> Path:
    return write_case_files(HW[case_id], folder, layout_case(HW[case_id], SumoCaseSetup()))


class RecordingCar(SimulatedQCar2):
    """A simulated QCar 2 that records its writes and can be told to read NaN."""

    def __init__(self, *a, nan_from_s: float = math.inf, **kw) -> None:
        super().__init__(*a, **kw)
        self.writes: list[tuple[float, float]] = []
        self.nan_from_s = nan_from_s

    def write(self, throttle: float, steering: float, LEDs=None) -> None:
        self.writes.append((self.time_s, throttle))
        super().write(throttle, steering, LEDs)

    def read(self) -> None:
        super().read()
        if self.time_s >= self.nan_from_s:
            self.motorTach = float("nan")


def _run(tmp_path: Path, case_id: str, params: HilParams, cars: dict, seed: int = 0,
         clock_ns=None, end_s: float = 6.0):
    cfg = _case_files(case_id, tmp_path)
    sumo_binary_env()
    world = SumoWorld(cfg, ["--no-warnings", "true"])

    def make(vid: str, s: int):
        cars[vid] = RecordingCar(seed=s, drivetrain=params.drivetrain, sensors=params.sensors,
                                 **({"nan_from_s": 3.0} if vid == "ego" and "nan" in cars else {}))
        return cars[vid]

    kw = {"clock_ns": clock_ns} if clock_ns else {}
    try:
        return run_hil(world, params, seed, end_s, make_car=make, **kw)
    finally:
        world.close()


def test_sensor_nan_zeroes_the_throttle_and_is_recorded(tmp_path):
    cars: dict = {"nan": None}
    run = _run(tmp_path, "1A", HilParams(), cars)
    ego = next(c for c in run.cars if c.vehicle == "ego")
    bad = [f for f in ego.faults if f.kind == "sensor_invalid"]
    assert bad and bad[0].time_s >= 3.0 and all(f.acted for f in bad)
    assert all(th == 0.0 for t, th in cars["ego"].writes if t >= 3.0 + 0.011)
    other = next(c for c in run.cars if c.vehicle == "obstacle")
    assert not [f for f in other.faults if f.kind == "sensor_invalid"]


def test_stale_peer_data_zeroes_the_throttle(tmp_path):
    params = HilParams(link=LinkParams(latency_s=0.4),
                       watchdog=WatchdogParams(max_age_s=0.25))
    cars: dict = {}
    run = _run(tmp_path, "2A", params, cars)
    for c in run.cars:
        stale = [f for f in c.faults if f.kind == "stale_data"]
        assert stale and all(f.acted for f in stale)
    # messages arrive 0.4 s late, always older than 0.25 s: the cars never drive
    assert max(abs(th) for _, th in cars["ego"].writes) == 0.0


def test_missed_deadline_acts_only_when_enforced(tmp_path):
    def slow_clock():  # every reading 20 ms after the last: each step "takes" 20 ms
        slow_clock.t += 20_000_000
        return slow_clock.t
    slow_clock.t = 0
    enforced = HilParams(watchdog=WatchdogParams(enforce_deadline=True))
    cars: dict = {}
    run = _run(tmp_path, "2A", enforced, cars, clock_ns=slow_clock)
    ego = next(c for c in run.cars if c.vehicle == "ego")
    assert ego.faults and {f.kind for f in ego.faults} == {"missed_deadline"}
    assert all(f.acted for f in ego.faults)
    assert max(abs(th) for _, th in cars["ego"].writes) == 0.0
    slow_clock.t = 0
    (tmp_path / "b").mkdir()
    run = _run(tmp_path / "b", "2A", HilParams(), {}, clock_ns=slow_clock)
    ego = next(c for c in run.cars if c.vehicle == "ego")
    assert ego.faults and not any(f.acted for f in ego.faults)


def test_controller_exception_stops_the_car(tmp_path, monkeypatch):
    def broken(self, me, partners, mutual=(), ego_id=""):
        raise RuntimeError("solver exploded")

    monkeypatch.setattr(NashController, "decide", broken)
    cars: dict = {}
    run = _run(tmp_path, "1A", HilParams(), cars)
    for c in run.cars:
        assert {f.kind for f in c.faults} == {"controller_exception"}
        assert "solver exploded" in c.faults[0].detail
    assert max(abs(th) for _, th in cars["ego"].writes) == 0.0


def test_same_seed_same_run_and_seeds_differ(tmp_path):
    case = HW["3A"]
    a, _ = run_case_on_hil(case, tmp_path / "a", seed=4)
    b, _ = run_case_on_hil(case, tmp_path / "b", seed=4)
    c, _ = run_case_on_hil(case, tmp_path / "c", seed=5)
    key = lambda r: [(x.time_s, x.vehicle, x.distance_m, x.speed_mps) for x in r.trace]  # noqa: E731
    assert key(a) == key(b)
    assert key(a) != key(c)


def test_3a_collides_through_estimation_error_and_not_without_it(tmp_path):
    case = HW["3A"]
    noisy = [run_case_on_hil(case, tmp_path / f"n{s}", seed=s)[0].metrics for s in range(12)]
    exact = [run_case_on_hil(case, tmp_path / f"e{s}", seed=s,
                                  params=HilParams().with_noise(0.0))[0].metrics for s in range(6)]
    # a clear share collides with the default sensing errors (a quarter or more) ...
    assert sum(m.outcome == "collision" for m in noisy) >= 3
    # ... and none with the errors off: latency, lag and asynchrony alone do not make it collide
    assert all(m.outcome == "deadlock" for m in exact)


def test_the_same_loop_drives_quanser_pal_car(tmp_path, quanser, monkeypatch):
    """The stand-in of Quanser's pal (tests/quanser_standins): the loop talks to it through
    PalQCar2, as to a real car, on a real-time model serving pal's default HIL port."""
    world = quanser.world
    world.serve(18960, world.PlantModel(0, 18960))
    monkeypatch.setattr(sys, "stdin", io.StringIO("2\n"))  # pal's question, at its import
    cfg = _case_files("4A", tmp_path)
    sumo_binary_env()
    sumo = SumoWorld(cfg, ["--no-warnings", "true"])
    try:
        run = run_hil(sumo, HilParams(), 0, 2.0, make_car=lambda vid, s: PalQCar2())
    finally:
        sumo.close()
    calls = [c for c in world.CALLS if c[0] in ("QCar", "write", "terminate")]
    writes = [c for c in calls if c[0] == "write"]
    assert calls[0] == ("QCar", 0, 500.0, 0.3, 0.0, 18960) and len(writes) > 150  # ~100 Hz, 2 s
    # the loop's zero command, then pal's own as it closes the card
    assert calls[-3:] == [("write", 0.0, 0.0, None), ("write", 0, 0, [0] * 16), ("terminate",)]
    assert run.cars[0].vehicle == "ego" and run.cars[0].control_steps > 150
