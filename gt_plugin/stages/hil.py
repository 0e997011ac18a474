"""The hil stage: a scenario case in the SUMO world with its game cars as simulated QCar 2s.

The case is placed and written as SUMO files exactly as for the sumo stage (scripted obstacles are
SUMO's, in pure XML) and driven by :func:`gt_plugin.stages.hil_loop.run_hil`. Metrics come from the
shared pair recorder on the world's 100 Hz grid, from the cars' true motion; timing is per control
step after ``latency_skip_s``.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import ClassVar

from gt_plugin.geometry import Body
from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.measure.metrics import summarise_latency
from gt_plugin.measure.recorder import PAIR_NAMES, PairRecorder, PairResult
from gt_plugin.scenario import CaseSpec
from gt_plugin.stages.hil_loop import HilRun, run_hil
from gt_plugin.stages.sumo import SUMO_CASE_ARGS
from gt_plugin.sumo.casefiles import CaseLayout, SumoCaseSetup, layout_case, write_case_files
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env
from hil_bridge import HilParams

__all__ = ["HilStage", "run_case_on_hil"]


class _GridListener:
    """Feeds the pair recorder on the 100 Hz grid from true states (SUMO units in)."""

    def __init__(self, layout: CaseLayout, body: Body) -> None:
        self.layout = layout
        self.k = layout.setup.scale
        self.recorder = PairRecorder(body, body, self.k)

    def step(self, snap: StepSnapshot) -> bool:
        t = round(snap.time_s, 9)
        for vid in PAIR_NAMES:
            v = snap.vehicles.get(vid)
            if v is not None:
                self.recorder.vehicle(t, vid, v.controlled,
                                      (self.layout.conflict_s[vid] - v.s_m) / self.k,
                                      v.speed_mps / self.k)
        e, b = snap.vehicles.get("ego"), snap.vehicles.get("obstacle")
        if e is not None and b is not None:
            self.recorder.poses(snap.time_s, e.pose, b.pose)
        return True

    def cleanup(self, time_s: float) -> None:
        pass


def run_case_on_hil(case: CaseSpec, folder: Path, seed: int = 0,
                    params: HilParams = HilParams(), latency_skip_s: float = 0.0,
                    setup: SumoCaseSetup | None = None,
                    policy: str = "paper") -> tuple[PairResult, HilRun]:
    """Run one case on the hil stage; returns the pair result and the loop's report."""
    k = params.scale.sumo_m_per_qcar_m
    layout = layout_case(case, replace(setup or SumoCaseSetup(), scale=k))
    cfg = write_case_files(case, folder, layout)
    listener = _GridListener(layout, Body(layout.setup.body_length_m * k,
                                          layout.setup.body_width_m * k))
    sumo_binary_env()
    world = SumoWorld(cfg, ["--seed", str(seed), *SUMO_CASE_ARGS])
    try:
        run = run_hil(world, params, seed, case.duration_s, latency_skip_s,
                      listeners=[listener], policy=policy)
    finally:
        world.close()
    result = listener.recorder.result(latency_skip_s)
    lat = {c.vehicle: c.latency for c in run.cars}
    none = summarise_latency([])
    metrics = replace(result.metrics, ego_latency=lat.get("ego", none),
                      obstacle_latency=lat.get("obstacle", none))
    return PairResult(result.trace, metrics), run


@dataclass(frozen=True)
class HilStage:
    """The hil stage of the batch.

    Attributes
    ----------
    params
        Plant, sensing, link and loop (see :class:`hil_bridge.HilParams`).
    setup
        Network, routes (the scale is the params').
    policy
        The control policy of the game cars.
    """

    params: HilParams = field(default_factory=HilParams)
    setup: SumoCaseSetup = field(default_factory=SumoCaseSetup)
    policy: str = "paper"
    name: ClassVar[str] = "hil"

    def run_case(self, case: CaseSpec, seed: int, latency_skip_s: float = 0.0) -> PairResult:
        """One trial of ``case`` in a temporary work folder; plants and noise seeded by ``seed``."""
        with tempfile.TemporaryDirectory(prefix="gt_hil_case_") as work:
            return run_case_on_hil(case, Path(work), seed, self.params, latency_skip_s,
                                   self.setup, self.policy)[0]
