"""What each game vehicle is doing, shown in SUMO: its colour in sumo-gui and a vehicle parameter.

A step listener (:mod:`gt_plugin.measure.listener`) of either loop: each game vehicle's decisions
become one of the states of :mod:`gt_plugin.measure.states` (free, going, yielding, stalled,
deadlock-breaking), and when a vehicle's state changes, and only then, it is painted in that
state's colour (:data:`STATE_COLOURS`) and its parameter :data:`STATE_PARAMETER` (``gt.state``) is
set, so SUMO's own outputs carry it (``--fcd-output.params gt.state``). Neither moves a vehicle:
the rows of a run are the same with it or without it.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Final, Mapping

from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.measure.states import (DEADLOCK_BREAKING, FREE, GOING, STALLED, YIELDING,
                                      DecisionStates)
from gt_plugin.sumo.world import SumoWorld

__all__ = ["STATE_PARAMETER", "STATE_COLOURS", "ShowStates"]

STATE_PARAMETER: Final = "gt.state"

# RGBA; the legend is in docs/sumo.md. Saturated colours apart from each other, from sumo-gui's
# grey network and white background, and from SUMO's default vehicle yellow (the world's drivers)
STATE_COLOURS: Final[Mapping[str, tuple[int, int, int, int]]] = MappingProxyType({
    FREE: (30, 110, 255, 255),  # blue
    GOING: (0, 190, 0, 255),  # green
    YIELDING: (255, 128, 0, 255),  # orange
    STALLED: (220, 0, 0, 255),  # red
    DEADLOCK_BREAKING: (190, 0, 220, 255),  # violet
})

_PRUNE_EVERY: Final = 256  # snapshots between forgetting the vehicles that left


class ShowStates:
    """A step listener that shows each game vehicle's state in SUMO (module docstring).

    Parameters
    ----------
    world
        The running simulation the loop steps.
    """

    def __init__(self, world: SumoWorld) -> None:
        self._world = world
        self._states = DecisionStates()
        self._snapshots = 0

    def step(self, snapshot: StepSnapshot) -> bool:
        """Write the states that changed with this snapshot's decisions."""
        states = self._states
        for d in snapshot.decisions:
            state = states.update(d.vehicle_id, d.time_s, d.decision, d.view.speed_mps)
            if state is not None:
                self._world.set_colour(d.vehicle_id, STATE_COLOURS[state])
                self._world.set_parameter(d.vehicle_id, STATE_PARAMETER, state)
        self._snapshots += 1
        if self._snapshots % _PRUNE_EVERY == 0:
            states.keep_only(snapshot.vehicles)
        return True

    def state(self, vehicle_id: str) -> str | None:
        """A vehicle's state as last shown (None: not shown)."""
        return self._states.state(vehicle_id)

    def cleanup(self, time_s: float) -> None:
        """Nothing to do: what SUMO shows ends with the simulation."""
