"""Table I behaviour column on the ideal stage, one test per case, with the default parameters."""

from __future__ import annotations

import itertools
import math

import pytest

from gt_plugin.control import ConstantSpeed
from gt_plugin.game import VehicleState
from gt_plugin.measure.recorder import PairResult
from gt_plugin.stages.ideal import simulate_pair
from gt_plugin.measure.metrics import REST_SPEED_MPS
from gt_plugin.data import scenario_path
from gt_plugin.scenario import CaseSpec, build_controller, load_cases

SCENARIOS = scenario_path("paper_simulation")
CASES = {c.id: c for c in load_cases(SCENARIOS)}


def run(case_id: str) -> PairResult:
    c: CaseSpec = CASES[case_id]
    return simulate_pair(build_controller(c.ego, c.params), build_controller(c.obstacle, c.params),
                         c.ego.initial_state, c.obstacle.initial_state, c.duration_s,
                         c.params.dt_s, c.params.crossing_angle_rad)


def series(result: PairResult, vehicle: str, column: str) -> list[float]:
    return [getattr(r, column) for r in result.trace if r.vehicle == vehicle]


def test_1a_both_yield_and_stay_stopped():
    r = run("1A")
    m = r.metrics
    assert m.outcome == "deadlock" and not m.collision
    for who in ("ego", "obstacle"):
        v = series(r, who, "speed_mps")
        # at rest for the whole last half of the run, not creeping
        assert max(v[len(v) // 2:]) < REST_SPEED_MPS


def test_1b_initial_speed_difference_gives_a_passing_order():
    m = run("1B").metrics
    assert m.outcome == "ego_first" and not m.collision
    assert math.isfinite(m.obstacle_clear_time_s)  # the obstacle then goes too


def test_2a_leader_proceeds_follower_yields():
    r = run("2A")
    assert r.metrics.outcome == "ego_first" and not r.metrics.collision
    follower_accel = [a for a, t in zip(series(r, "obstacle", "accel_mps2"),
                                        series(r, "obstacle", "time_s"))
                      if t < r.metrics.ego_clear_time_s]
    assert min(follower_accel) < 0.0


def test_2b_leader_yields_to_follower_with_proceeding_advantage():
    r = run("2B")
    assert r.metrics.outcome == "obstacle_first" and not r.metrics.collision
    assert CASES["2B"].ego.role == "leader"


@pytest.mark.parametrize("case_id", ["4A", "4B"])
def test_4a_4b_ego_yields_to_constant_speed_obstacle(case_id):
    r = run(case_id)
    assert r.metrics.outcome == "obstacle_first" and not r.metrics.collision
    assert set(series(r, "obstacle", "speed_mps")) == {CASES[case_id].obstacle.speed_mps}


def test_4c_nash_ego_updates_its_decision_after_the_obstacle_brakes():
    r = run("4C")
    m = r.metrics
    assert m.outcome == "ego_first" and not m.collision
    times = series(r, "obstacle", "time_s")
    obs_v = series(r, "obstacle", "speed_mps")
    stopped_at = next(t for t, v in zip(times, obs_v) if t > 0 and v < REST_SPEED_MPS)
    ego_a = dict(zip(times, series(r, "ego", "accel_mps2")))
    # it stops accelerating while the fast obstacle approaches ...
    hold = min(t for t in times if ego_a[t] <= 0)
    assert hold < stopped_at
    # ... and speeds up again only after the obstacle has stopped, then crosses first
    go = min(t for t in times if t > hold and ego_a[t] > 0)
    assert stopped_at < go < m.ego_clear_time_s


def test_4d_follower_yields_and_stays_behind_a_braking_obstacle():
    r = run("4D")
    assert r.metrics.outcome == "deadlock" and not r.metrics.collision
    assert not math.isfinite(r.metrics.ego_clear_time_s)


def test_3_leader_leader_stays_symmetric_so_the_obstacle_cannot_yield():
    """Paper: 'the obstacle vehicle yields'. Equal starts + identical solves keep the cars identical."""
    r = run("3")
    ego = [(x.distance_m, x.speed_mps, x.accel_mps2) for x in r.trace if x.vehicle == "ego"]
    obs = [(x.distance_m, x.speed_mps, x.accel_mps2) for x in r.trace if x.vehicle == "obstacle"]
    assert ego == obs or all(math.isnan(a) for *_, a in (ego[-1], obs[-1]))
    assert [e[:2] for e in ego] == [o[:2] for o in obs]
    assert r.metrics.outcome in ("deadlock", "collision")
    if math.isfinite(r.metrics.ego_clear_time_s):
        assert r.metrics.collision  # a co-crossing is never reported as safe


def test_a_simultaneous_crossing_is_a_footprint_collision():
    s = VehicleState(1.0, 0.4)
    m = simulate_pair(ConstantSpeed(), ConstantSpeed(), s, s, 5.0).metrics
    assert m.collision and m.outcome == "collision"
    assert m.min_distance_m < 0.05


def test_same_inputs_same_trace_with_a_fixed_clock():
    c = CASES["2A"]

    def traced() -> PairResult:
        ticks = itertools.count(0, 1000)
        return simulate_pair(build_controller(c.ego, c.params), build_controller(c.obstacle, c.params),
                             c.ego.initial_state, c.obstacle.initial_state, c.duration_s,
                             clock_ns=lambda: next(ticks))

    a, b = traced(), traced()
    assert a.trace == b.trace or str(a.trace) == str(b.trace)  # NaNs compare unequal
    assert a.metrics.ego_latency.p95_us == pytest.approx(1.0)
