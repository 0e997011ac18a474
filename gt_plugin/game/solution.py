"""The result of one game solve, shared by the reference and the compiled solvers."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["JointDecision"]


@dataclass(frozen=True)
class JointDecision:
    """Both players' selected actions for one decision step.

    Attributes
    ----------
    ego_accel_mps2, other_accel_mps2
        The selected accelerations [m/s^2]; the ego executes its own, the other's is its prediction.
    ego_index, other_index
        Their indices in ``GameParams.actions_mps2``.
    value
        Nash: the potential at the selected profile. Stackelberg: the leader's cost there.
    """

    ego_accel_mps2: float
    other_accel_mps2: float
    ego_index: int
    other_index: int
    value: float
