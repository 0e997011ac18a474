"""The one scaling map between SUMO (full scale) and the QCar 2 (1/10 scale).

Lengths scale by ``sumo_m_per_qcar_m``; time is not scaled, so speeds (m/s) and accelerations
(m/s^2) scale by the same factor as lengths. This is also Quanser's own convention for QLabs,
which works in full-scale units ("multiply physical QCar speeds and locations by 10").
"""

from __future__ import annotations

from dataclasses import dataclass

from hil_bridge import _checks

__all__ = ["ScaleMap"]


@dataclass(frozen=True)
class ScaleMap:
    """Length, speed and acceleration map between SUMO and the QCar.

    Attributes
    ----------
    sumo_m_per_qcar_m
        SUMO metres per QCar metre [-], finite and > 0. 10.0: the QCar 2 is a 1/10-scale car.
    """

    sumo_m_per_qcar_m: float = 10.0

    def __post_init__(self) -> None:
        _checks.positive("sumo_m_per_qcar_m", self.sumo_m_per_qcar_m)

    def to_qcar_m(self, sumo_m: float) -> float:
        """SUMO length [m] -> QCar length [m]."""
        return sumo_m / self.sumo_m_per_qcar_m

    def to_sumo_m(self, qcar_m: float) -> float:
        """QCar length [m] -> SUMO length [m]."""
        return qcar_m * self.sumo_m_per_qcar_m

    def to_qcar_mps(self, sumo_mps: float) -> float:
        """SUMO speed [m/s] -> QCar speed [m/s] (time is unscaled, so like a length)."""
        return sumo_mps / self.sumo_m_per_qcar_m

    def to_sumo_mps(self, qcar_mps: float) -> float:
        """QCar speed [m/s] -> SUMO speed [m/s]."""
        return qcar_mps * self.sumo_m_per_qcar_m

    def to_qcar_mps2(self, sumo_mps2: float) -> float:
        """SUMO acceleration [m/s^2] -> QCar acceleration [m/s^2] (like a length)."""
        return sumo_mps2 / self.sumo_m_per_qcar_m

    def to_sumo_mps2(self, qcar_mps2: float) -> float:
        """QCar acceleration [m/s^2] -> SUMO acceleration [m/s^2]."""
        return qcar_mps2 * self.sumo_m_per_qcar_m
