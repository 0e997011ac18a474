"""Stalls are measured by progress (way covered in a window), not by a speed threshold."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from gt_plugin.measure.fleet import STALL_DISTANCE_M, STALL_WINDOW_S, Progress
from gt_plugin.measure.traffic import TrafficMeasure

DT = 0.1


def _drive(speeds: list[float], t0: float = 0.0) -> tuple[Progress, list[bool]]:
    p = Progress(t0)
    flags = [p.update(t0 + (k + 1) * DT, v) for k, v in enumerate(speeds)]
    return p, flags


def test_a_speed_decaying_towards_zero_stalls_though_it_never_reaches_it():
    # the case of the issue: 0.3 m/s halving every 2 s never stands still, yet makes < 1 m
    speeds = [0.3 * 0.5 ** (k * DT / 2.0) for k in range(int(120 / DT))]
    assert min(speeds) > 0.0
    p, flags = _drive(speeds)
    way = sum(v * DT for v in speeds)
    assert way < STALL_DISTANCE_M
    assert flags[-1]
    assert math.isclose(p.longest_stall_s, 120.0, abs_tol=DT)


def test_a_creeper_faster_than_the_window_allows_does_not_stall():
    v = 1.5 * STALL_DISTANCE_M / STALL_WINDOW_S  # 1.5 m per window
    p, flags = _drive([v] * int(200 / DT))
    assert not any(flags) and p.longest_stall_s == 0.0


def test_nothing_stalls_before_a_whole_window_has_passed():
    _, flags = _drive([0.0] * int(STALL_WINDOW_S / DT))
    assert not any(flags[:-1]) and flags[-1]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from([0.0, 0.001, 0.01, 0.5, 5.0]), min_size=1, max_size=60),
       st.integers(min_value=5, max_value=40))
def test_a_vehicle_stalls_exactly_when_the_last_window_holds_less_than_a_metre(pieces, hold):
    # piecewise-constant speeds, each held for `hold` steps: compare with a brute-force sum
    speeds = [v for v in pieces for _ in range(hold)]
    _, flags = _drive(speeds)
    n = round(STALL_WINDOW_S / DT)
    for k, flag in enumerate(flags):
        t = (k + 1) * DT
        if t < STALL_WINDOW_S - 1e-9:
            assert not flag
            continue
        way = sum(speeds[max(0, k + 1 - n):k + 1]) * DT
        if abs(way - STALL_DISTANCE_M) > 1e-6:
            assert flag == (way < STALL_DISTANCE_M), (k, way)


def test_the_traffic_measure_counts_vehicles_that_crawl_through_the_last_window():
    m = TrafficMeasure(end_s=100.0)
    for k in range(1001):
        t = k * DT
        # the crawler edges forward (0.012 m/s, a nudge at 0.2 m/s): 0.74 m in the last minute
        m.speeds(t, {"crawl": 0.2 if k == 700 else 0.012, "drive": 2.0, "stand": 0.0,
                     **({"late": 0.0} if t > 50.0 else {})})
    assert m.stalled() == 2  # crawl and stand; "late" was not there through the whole window
    assert m.standing() == 1  # by its top speed the crawler moved: only progress catches it
