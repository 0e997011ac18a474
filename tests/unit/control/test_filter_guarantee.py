"""The safety filter's guarantee as a property: cars that run the ``safe`` policy never overlap.

The ideal stage's kinematics (``v <- max(v + u dt, 0)``, ``d <- d - v dt``) with two or three
cars on straight lines through one point, at random crossing angles (near-parallel merges
included), each deciding from what it knows: its own state and the others' reports, off by
errors drawn within bounds (a constant bias per pair and a jitter per step, never beyond the
bound), the reports up to 0.2 s old. The view carries the bounds and the reports' age, as the hil
stage gives them. Claim: no two footprints ever overlap. And the claim rests on the bounds: with
the errors still drawn but the view told they are zero, a collision is found.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from hypothesis import assume, find, given, settings
from hypothesis import strategies as st

from gt_plugin.control import SafetyOptions
from gt_plugin.control.safety import footprint_half_m
from gt_plugin.game import GameParams
from gt_plugin.geometry import QCAR2_BODY, footprints_overlap
from gt_plugin.perception import (PAIR_KNOWS, EgoKnowledge, PairScene, Sighting,
                                  register_game_vehicle, view_of)
from gt_plugin.specs import GameSpec
from tests.mutation import examples

K = 10.0  # world metres per QCar metre, as every stage gives the policy
DT = 0.1
P = GameParams()
BODY = QCAR2_BODY


@dataclass(frozen=True)
class Car:
    """One car of a crossing (QCar units)."""

    heading_rad: float
    distance_m: float
    speed_mps: float
    controller: str
    role: str


@dataclass(frozen=True)
class Crossing:
    """Cars, their errors' bounds (QCar units), the reports' age, and the seed of the draws."""

    cars: tuple[Car, ...]
    pos_bound_m: float
    speed_bound_mps: float
    lag_steps: int
    bias: tuple[float, ...]  # in [-1, 1]: each ordered pair's (and each car's own) constant bias
    seed: int


KINDS = [("nash", "-"), ("stackelberg", "leader"), ("stackelberg", "follower"),
         ("stackelberg", "auto")]


def _angle(a: float, b: float) -> float:
    diff = abs(a - b) % (2 * math.pi)
    return 2 * math.pi - diff if diff > math.pi else diff


def can_start(c: Crossing) -> bool:
    """The filter's precondition: every car can still stop before every zone it has with another
    (the zone at the crossing's angle, its clearance and the position bound), braking at the
    game's full deceleration after one more step."""
    clearance = SafetyOptions().clearance_m / K
    b = -P.actions_mps2[0]
    for i, a in enumerate(c.cars):
        for j, o in enumerate(c.cars):
            if i == j:
                continue
            zone = footprint_half_m(BODY.length_m, BODY.width_m, BODY.width_m,
                                    _angle(a.heading_rad, o.heading_rad))
            stop = a.speed_mps * DT + a.speed_mps ** 2 / (2 * b)
            if a.distance_m - zone - clearance - 2 * c.pos_bound_m < stop:
                return False
    return True


@st.composite
def crossings(draw, n_min: int = 2, n_max: int = 3) -> Crossing:
    n = draw(st.integers(n_min, n_max))
    cars = []
    heading = 0.0
    for k in range(n):
        if k:  # each next path at a random angle to the previous: crossings and merges
            merge = draw(st.booleans())
            step = draw(st.floats(math.radians(4), math.radians(12)) if merge else
                        st.floats(math.radians(25), math.radians(155)))
            heading = (heading + step) % (2 * math.pi)
        kind = draw(st.sampled_from(KINDS))
        cars.append(Car(heading, draw(st.floats(0.6, 4.0)), draw(st.floats(0.0, 0.5)), *kind))
    c = Crossing(tuple(cars), draw(st.floats(0.0, 0.15)), draw(st.floats(0.0, 0.1)),
                 draw(st.integers(0, 3)),
                 tuple(draw(st.floats(-1.0, 1.0)) for _ in range(2 * n * n)),
                 draw(st.integers(0, 2 ** 31 - 1)))
    assume(can_start(c))
    return c


def _pose(car: Car, d: float) -> tuple[float, float, float]:  # noqa: D103
    """The centre at distance d before the point along the car's heading, heading it."""
    return (-d * math.cos(car.heading_rad), -d * math.sin(car.heading_rad), car.heading_rad)


def collides(c: Crossing, honest: bool = True, duration_s: float = 20.0) -> bool:
    """Run the crossing; whether two footprints ever overlapped. ``honest``: the views carry the
    bounds the errors are drawn within; else they say zero."""
    rng = np.random.default_rng(c.seed)
    n = len(c.cars)
    ids = [f"c{i}" for i in range(n)]
    games = [register_game_vehicle(ids[i], GameSpec(car.controller, car.role, P, "safe"), DT, K)
             for i, car in enumerate(c.cars)]
    d = [car.distance_m for car in c.cars]
    v = [car.speed_mps for car in c.cars]
    history: list[tuple[list[float], list[float]]] = [(list(d), list(v))]
    headings = {ids[i]: car.heading_rad for i, car in enumerate(c.cars)}
    B, S = c.pos_bound_m, c.speed_bound_mps
    claim = (B, S) if honest else (0.0, 0.0)

    def err(bound: float, pair: int) -> float:
        # a constant bias and a jitter, never beyond the bound
        return float(np.clip(c.bias[pair] * bound + rng.uniform(-0.5, 0.5) * bound, -bound,
                             bound))

    for k in range(int(round(duration_s / DT))):
        t = round(k * DT, 9)
        for i in range(n):
            for j in range(i + 1, n):
                if footprints_overlap(_pose(c.cars[i], d[i]), BODY, _pose(c.cars[j], d[j]),
                                      BODY):
                    return True
        lagged_d, lagged_v = history[max(0, len(history) - 1 - c.lag_steps)]
        age = (len(history) - 1 - max(0, len(history) - 1 - c.lag_steps)) * DT
        accels = []
        for i in range(n):
            own_d = d[i] + err(B, i * n + i)
            own_v = max(v[i] + err(S, n * n + i * n + i), 0.0)
            dist = {ids[i]: own_d * K}
            seen = {}
            for j in range(n):
                if j == i:
                    continue
                rep_d = lagged_d[j] + err(B, i * n + j)
                rep_v = max(lagged_v[j] + err(S, n * n + i * n + j), 0.0)
                dist[ids[j]] = rep_d * K
                role, pol = games[j].declared
                seen[ids[j]] = Sighting(ids[j], True, math.nan, rep_v * K, BODY.length_m * K,
                                        BODY.width_m * K, "", True, False, role, pol, age,
                                        claim[0] * K, claim[1] * K)
            ego = EgoKnowledge(ids[i], math.nan, own_v * K, BODY.length_m * K, BODY.width_m * K,
                               position_bound_m=claim[0] * K, speed_bound_mps=claim[1] * K)
            view = view_of(PairScene(PAIR_KNOWS, headings, dist, seen), ego, K, t)
            accels.append(games[i].policy.decide(view).accel_mps2 / K)
        for i in range(n):
            v[i] = max(v[i] + accels[i] * DT, 0.0)
            d[i] = d[i] - v[i] * DT
        history.append((list(d), list(v)))
    return False


# a quarter under mutation testing (docs/mutation.md): the full count costs a surviving mutant 30 s
@settings(max_examples=examples(120, 30), deadline=None)
@given(crossings())
def test_cars_that_run_the_filter_never_overlap(c):
    assert not collides(c)


def test_the_guarantee_rests_on_the_bounds():
    """The same draws with the view told its errors are zero: some crossing collides."""
    bad = find(crossings(2, 2).filter(lambda c: c.pos_bound_m > 0.08),
               lambda c: collides(c, honest=False),
               settings=settings(max_examples=300, database=None, deadline=None))
    assert collides(bad, honest=False) and not collides(bad)
