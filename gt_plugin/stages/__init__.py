"""The three stages behind one interface, and their registry by name.

A stage runs one scenario case (two vehicles, controller units) and returns its trace and metrics
(:class:`~gt_plugin.measure.recorder.PairResult`): ``ideal`` (the controller's own kinematic model,
the paper's MATLAB stage), ``sumo`` (a SUMO network through libsumo) and ``hil`` (the SUMO world
with each game car as a simulated QCar 2 on its own 100 Hz loop). The registry is lazy: naming a
stage imports nothing of SUMO or the QCar until it is built.
"""

from __future__ import annotations

import dataclasses
import importlib
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Mapping, Protocol

if TYPE_CHECKING:  # light on purpose: naming the stages (analysis does) imports no stage
    from gt_plugin.measure.recorder import PairResult
    from gt_plugin.scenario import CaseSpec

__all__ = ["Stage", "STAGES", "STAGE_NAMES", "StageError", "stage_class", "make_stage",
           "LATENCY_SKIP_S"]

LATENCY_SKIP_S = 2.0  # the paper drops the first 2 s of each trace from its timing figures

STAGES: Mapping[str, str] = MappingProxyType({
    "ideal": "gt_plugin.stages.ideal:IdealStage",
    "sumo": "gt_plugin.stages.sumo:SumoStage",
    "hil": "gt_plugin.stages.hil:HilStage",
    "qlabs": "gt_plugin.stages.qlabs:QLabsStage",
})
STAGE_NAMES: tuple[str, ...] = tuple(STAGES)


class StageError(ValueError):
    """An unknown stage, or an option the stage does not take; the message is one line."""


class Stage(Protocol):
    """One stage, configured (a frozen dataclass, so it can be sent to worker processes)."""

    name: str

    def run_case(self, case: "CaseSpec", seed: int,
                 latency_skip_s: float = 0.0) -> "PairResult":
        """Run one trial of ``case`` with ``seed``.

        Latency figures leave out the decisions before ``latency_skip_s``.
        """
        ...


def stage_class(name: str) -> type:
    """The class of stage ``name`` (imported on first use).

    Raises
    ------
    StageError
        If there is no such stage.
    """
    target = STAGES.get(name)
    if target is None:
        raise StageError(f"stage {name!r} is not one of {', '.join(STAGE_NAMES)}")
    module, _, attr = target.partition(":")
    return getattr(importlib.import_module(module), attr)


def make_stage(name: str, **options: Any) -> Stage:
    """Stage ``name`` configured with ``options`` (its dataclass fields).

    Raises
    ------
    StageError
        For an unknown stage or an option it does not take (naming the options it does take).
    """
    cls = stage_class(name)
    known = {f.name for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(options) - known)
    if unknown:
        takes = ", ".join(sorted(known)) or "none"
        raise StageError(f"the {name} stage does not take {', '.join(unknown)} "
                         f"(its options: {takes})")
    return cls(**options)
