"""Game parameters and vehicle state: the one place where the controller's numbers live.

Units are SI in the paper's QCar scale (metres, seconds, m/s, m/s^2). The SUMO plugin and the
HIL bridge convert to and from this scale at their own boundary; nothing in here knows about them.

The paper (Section II) publishes dt = 0.1 s and T = 15 steps only. Every other default below is
our documented choice: it was picked with ``scripts/sweep_defaults.py`` so that the ideal stage
reproduces the behaviour column of Table I (see ``docs/parameters.md`` for the sweep and what it
found). Only ratios of the theta weights matter, so ``theta_speed`` is fixed at 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np

__all__ = ["GameParams", "VehicleState", "PARAM_FIELDS", "TANH_SATURATION"]

# tanh(-x) rounds to exactly -1.0 in double precision for x >= 23 (tanh(-23) = -1 + 2e-20), so a
# collision term whose tanh argument is below -23 is exactly 0: beyond d_safe + 23 / beta apart,
# two vehicles' predicted positions cost nothing. The kernels skip those terms; the policy drops
# partners that cannot come that close.
TANH_SATURATION = 23.0


class VehicleState(NamedTuple):
    """One vehicle as the controller sees it.

    Attributes
    ----------
    distance_m
        Remaining distance along the vehicle's path to the conflict point [m]; negative once past it.
    speed_mps
        Longitudinal speed [m/s], >= 0.
    """

    distance_m: float
    speed_mps: float


@dataclass(frozen=True)
class GameParams:
    """Every parameter of the decision model (paper, Section II).

    Attributes
    ----------
    dt_s
        Prediction and decision period [s] (paper: 0.1).
    horizon_steps
        Prediction horizon T [steps] (paper: 15, i.e. 1.5 s).
    theta_speed
        Weight theta_1 of the speed-tracking term [-]. Fixed at 1: only ratios matter.
    theta_effort
        Weight theta_2 of the control-effort term [s^4/m^2].
    theta_collision
        Weight theta_3 of the collision term [-].
    beta
        Steepness of the tanh collision penalty [1/m].
    d_safe_m
        Safety distance where the penalty is half its maximum [m].
    v_desired_mps
        Desired speed of both players in the ego's model [m/s].
    actions_mps2
        Finite candidate acceleration set U, sorted ascending [m/s^2]. Its order is the tie-break
        order: the first minimiser wins.
    crossing_angle_rad
        Angle between the two straight paths at the conflict point [rad]; pi/2 for a 4-way
        intersection.
    """

    dt_s: float = 0.1
    horizon_steps: int = 15
    theta_speed: float = 1.0
    # Chosen so that one parameter set serves both tables (docs/parameters.md):
    # scripts/sweep_defaults.py finds the 130 of 1,152 grid points that keep every reproducible
    # Table I behaviour on the ideal stage; scripts/sweep_hil.py runs the hil stage on them, keeps
    # those whose leader-leader case 3A collides with sensing errors and never without them (the
    # paper's explanation of its hardware collision), and this point matches the paper in the most
    # Table II trials; 5 of its 11 grid neighbours keep Table I as well.
    theta_effort: float = 1.0
    theta_collision: float = 5.0
    beta: float = 20.0
    d_safe_m: float = 0.4
    # 0.3 m/s: the sweep's choice; at 0.4 m/s (the paper's obstacle speed) no point kept both the
    # Table I behaviours and a 3A collision caused by estimation error on the hil stage.
    v_desired_mps: float = 0.3
    # Nine actions, -1 to 1 m/s^2 in steps of 0.25.
    actions_mps2: tuple[float, ...] = (-1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 1.0)
    crossing_angle_rad: float = math.pi / 2

    def __post_init__(self) -> None:
        # Normalise the action set to a tuple of floats so that equal sets hash equally.
        object.__setattr__(self, "actions_mps2", tuple(float(a) for a in self.actions_mps2))
        _check_positive(self, "dt_s", "theta_speed", "theta_effort", "theta_collision", "beta",
                        "d_safe_m", "v_desired_mps")
        if isinstance(self.horizon_steps, bool) or not isinstance(self.horizon_steps, int) \
                or self.horizon_steps < 1:
            raise ValueError(f"horizon_steps must be an integer >= 1, got {self.horizon_steps!r}")
        acts = self.actions_mps2
        if len(acts) == 0:
            raise ValueError("actions_mps2 must hold at least one action")
        if not all(math.isfinite(a) for a in acts):
            raise ValueError(f"actions_mps2 must be finite, got {acts!r}")
        if any(b <= a for a, b in zip(acts, acts[1:])):
            raise ValueError(f"actions_mps2 must be strictly ascending, got {acts!r}")
        if not (0.0 < self.crossing_angle_rad < math.pi):
            raise ValueError(
                f"crossing_angle_rad must be in (0, pi), got {self.crossing_angle_rad!r}")

    def with_overrides(self, **overrides: Any) -> "GameParams":
        """Return a copy with some fields replaced (validated like the constructor).

        Raises
        ------
        KeyError
            If a key is not a field of GameParams.
        """
        unknown = sorted(set(overrides) - set(PARAM_FIELDS))
        if unknown:
            raise KeyError(f"unknown GameParams field(s): {', '.join(unknown)}")
        return replace(self, **overrides)

    def reach_m(self, speed_mps: float) -> float:
        """The farthest the model lets a vehicle advance over the horizon [m]: every step
        ``v <- v + a_max dt`` with the largest candidate action, ``d <- d - v dt``."""
        t, dt = self.horizon_steps, self.dt_s
        a = max(self.actions_mps2[-1], 0.0)
        return speed_mps * t * dt + a * dt * dt * t * (t + 1) / 2

    def collision_range_m(self, d_safe_m: float | None = None) -> float:
        """The separation beyond which the collision term is exactly 0 [m]: ``d_safe +
        TANH_SATURATION / beta`` (the pair's own ``d_safe_m`` if given)."""
        return (self.d_safe_m if d_safe_m is None else d_safe_m) + TANH_SATURATION / self.beta

    def interaction_range_m(self) -> float:
        """How far from a conflict point a vehicle at rest can still be in a game [m]: its reach
        over the horizon plus the collision term's range (a moving one adds ``v * T * dt``)."""
        return self.reach_m(0.0) + self.d_safe_m + TANH_SATURATION / self.beta

    # Derived arrays for the compiled kernels. cached_property writes the instance __dict__
    # directly, so it works on a frozen dataclass and can never go stale (fields are frozen).
    @cached_property
    def kernel_scalars(self) -> np.ndarray:
        """Float64 vector the compiled kernels read: dt, th_s, th_e, th_c, beta, d_safe, v_des, cos,
        and the squared separation beyond which the tanh argument is below -23 (``far_sq``)."""
        far_m = self.collision_range_m()
        return np.array([self.dt_s, self.theta_speed, self.theta_effort, self.theta_collision,
                         self.beta, self.d_safe_m, self.v_desired_mps,
                         math.cos(self.crossing_angle_rad), far_m * far_m], dtype=np.float64)

    @cached_property
    def actions_array(self) -> np.ndarray:
        """The action set as a float64 array [m/s^2]."""
        return np.array(self.actions_mps2, dtype=np.float64)


def _check_positive(params: GameParams, *names: str) -> None:
    for name in names:
        value = getattr(params, name)
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or value <= 0:
            raise ValueError(f"{name} must be a finite number > 0, got {value!r}")


PARAM_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(GameParams))
