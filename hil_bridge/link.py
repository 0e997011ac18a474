"""What one car knows of another: a state message delivered with latency and noise.

Pure and clock-free: ``send(t, ...)`` and ``receive(t)`` take the time. The same model serves the
other game car (which sends its own estimate) and SUMO's background vehicles (whose true state is
sensed through it), so both are seen through one sensing model.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

__all__ = ["LinkParams", "StateMessage", "DelayedLink"]


@dataclass(frozen=True)
class LinkParams:
    """Latency and noise of the other car's state.

    Attributes
    ----------
    latency_s
        Delivery delay [s]. 0.05: the feasibility study's value; it found this latency the strongest
        lever on the 3A collision share (0 ms: 19%, 50 ms: 69%, 100 ms: 100%).
    position_noise_m
        White noise on the received position [m], drawn per message while the sender moves.
    speed_noise_mps
        White noise on the received speed [m/s], while the sender moves. A car at rest is seen
        exactly at rest where it stands: its odometry does not change, so neither does its report.
    """

    latency_s: float = 0.05
    position_noise_m: float = 0.005
    speed_noise_mps: float = 0.01

    def __post_init__(self) -> None:
        for name in ("latency_s", "position_noise_m", "speed_noise_mps"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be finite and >= 0, got {v!r}")

    @classmethod
    def ideal(cls) -> "LinkParams":
        """No latency, no noise."""
        return cls(0.0, 0.0, 0.0)


@dataclass(frozen=True)
class StateMessage:
    """A sender's position along its own path from its start [m] and speed [m/s], stamped."""

    sent_s: float
    position_m: float
    speed_mps: float


class DelayedLink:
    """Messages from one sender, delivered ``latency_s`` after sending, with noise added."""

    def __init__(self, params: LinkParams, rng: np.random.Generator) -> None:
        self.params = params
        self._rng = rng
        self._queue: deque[StateMessage] = deque()
        self._latest: StateMessage | None = None

    def send(self, t_s: float, position_m: float, speed_mps: float) -> None:
        p = self.params
        pos, spd = position_m, speed_mps
        if spd > 0:
            # two draws per moving message whatever the settings: the stream does not depend on them
            e_pos, e_spd = self._rng.normal(0.0, 1.0, 2)
            pos += p.position_noise_m * e_pos
            spd = max(0.0, spd + p.speed_noise_mps * e_spd)
        self._queue.append(StateMessage(t_s, pos, spd))

    def receive(self, t_s: float) -> StateMessage | None:
        """The newest message delivered by ``t_s``, or None before the first one arrives."""
        due = t_s - self.params.latency_s + 1e-12
        while self._queue and self._queue[0].sent_s <= due:
            self._latest = self._queue.popleft()
        return self._latest
