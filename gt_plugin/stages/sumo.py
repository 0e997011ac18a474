"""The sumo stage: a scenario case run on a SUMO network through the plugin loop.

The case is placed on the network once (:func:`gt_plugin.sumo.casefiles.layout_case`), written out
as SUMO files in a work folder, run through :func:`gt_plugin.sumo.loop.run_loop`, and measured
by the shared pair recorder from each step's snapshot, the same way as the other stages.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, ClassVar

from gt_plugin.geometry import Body, PathError
from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.measure.recorder import PAIR_NAMES, PairRecorder, PairResult
from gt_plugin.scenario import CaseSpec
from gt_plugin.sumo.casefiles import CaseLayout, SumoCaseSetup, layout_case, write_case_files
from gt_plugin.sumo.loop import LoopOptions, run_loop
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env

__all__ = ["SumoStage", "PairListener", "run_case_in_sumo"]

SUMO_CASE_ARGS = ("--collision.check-junctions", "true", "--no-warnings", "true")


class PairListener:
    """A step listener that feeds the pair recorder from the loop's snapshots (SUMO units in,
    controller units out). Distances are along each vehicle's path from its first lane, to the
    conflict point of the case's layout."""

    def __init__(self, layout: CaseLayout, body: Body) -> None:
        self.layout = layout
        self.scale = layout.setup.scale
        self.recorder = PairRecorder(body, body, self.scale)

    def step(self, snap: StepSnapshot) -> bool:
        k = self.scale
        decided = {d.vehicle_id: d for d in snap.decisions}
        for vid in PAIR_NAMES:
            v = snap.vehicles.get(vid)
            if v is None:
                continue
            off = self.layout.paths[vid].offset_of(v.lane_id)
            if off is None:
                raise PathError(f"vehicle {vid!r} left its path (lane {v.lane_id!r})")
            d = (self.layout.conflict_s[vid] - (off + v.lane_pos_m - v.length_m / 2)) / k
            dec = decided.get(vid)
            if dec is None:
                self.recorder.vehicle(snap.time_s, vid, False, d, v.speed_mps / k)
            else:
                self.recorder.vehicle(snap.time_s, vid, True, d, v.speed_mps / k,
                                      dec.accel_mps2 / k, dec.decision_us)
        e, b = snap.vehicles.get("ego"), snap.vehicles.get("obstacle")
        if e is not None and b is not None:
            self.recorder.poses(snap.time_s, e.pose, b.pose, bool(snap.collisions))
        return True

    def cleanup(self, time_s: float) -> None:
        pass


def run_case_in_sumo(case: CaseSpec, folder: Path, seed: int = 0,
                     setup: SumoCaseSetup | None = None, latency_skip_s: float = 0.0,
                     clock_ns: Callable[[], int] = time.perf_counter_ns,
                     policy: str = "paper") -> PairResult:
    """Run one case through SUMO and the plugin loop; trace and metrics in controller units.

    The trace has one row per vehicle per step while it is in the simulation, named ``ego`` and
    ``obstacle``; ``distance_m`` is to the pair's conflict point along each path.
    """
    layout = layout_case(case, setup or SumoCaseSetup())
    cfg = write_case_files(case, folder, layout)
    k = layout.setup.scale
    listener = PairListener(layout, Body(layout.setup.body_length_m * k,
                                         layout.setup.body_width_m * k))
    sumo_binary_env()
    world = SumoWorld(cfg, ["--seed", str(seed), *SUMO_CASE_ARGS])
    try:
        run_loop(world, LoopOptions(scale=k, end_s=case.duration_s,
                                    policy=policy), [listener], clock_ns=clock_ns)
    finally:
        world.close()
    return listener.recorder.result(latency_skip_s)


@dataclass(frozen=True)
class SumoStage:
    """The sumo stage of the batch.

    Attributes
    ----------
    setup
        Network, routes and scale (default: the shipped intersection at 1/10 scale).
    policy
        The control policy of the game vehicles.
    """

    setup: SumoCaseSetup = field(default_factory=SumoCaseSetup)
    policy: str = "paper"
    name: ClassVar[str] = "sumo"

    def run_case(self, case: CaseSpec, seed: int, latency_skip_s: float = 0.0) -> PairResult:
        """One trial of ``case`` in a temporary work folder, SUMO seeded with ``seed``."""
        with tempfile.TemporaryDirectory(prefix="gt_sumo_case_") as work:
            return run_case_in_sumo(case, Path(work), seed, self.setup, latency_skip_s,
                                    policy=self.policy)
