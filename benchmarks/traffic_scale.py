"""The plugin's stepping time in real traffic against SUMO's own run of the same configuration.

For each network (RESCO nets from ``python -m gt_plugin.networks``) and share of game vehicles,
in one process: SUMO's own model stepped through the span (bare libsumo, the options
``gt_plugin.run`` gives SUMO), then ``gt_plugin.run``'s loop with its own listeners (the
per-vehicle summaries) and that share game-controlled (``--share S --params full-scale --scale 1
--policy P``, drawn as ``--seed 0`` draws). Start-up is left out on both sides (loading the
network, imports, compiling: the clocks start after the world has started and the kernels are
loaded). Prints each run's stepping time, their ratio, where the plugin's time goes (read, index,
views, decisions, commands, listeners, SUMO's step) and the decision time per game vehicle and
step (median, p95, max). Wall times vary by about +/-20% on a shared 2-core machine; run it idle.

    python -m benchmarks.traffic_scale [--networks cologne3,ingolstadt21] [--shares 0.1,0.3,1]
        [--policy safe] [--duration 300]
"""

from __future__ import annotations

import argparse
import importlib
import time
from pathlib import Path
from types import ModuleType
from typing import Callable, NamedTuple

import numpy as np

from gt_plugin.game import warm_up
from gt_plugin.geometry.kernels import warm_up_geometry
from gt_plugin.measure.listener import StepSnapshot
from gt_plugin.paramsets import load_params
from gt_plugin.sumo.loop import PhaseTimes
from gt_plugin.sumo.networks import default_dest, fetch_resco
from gt_plugin.sumo.world import SumoWorld, sumo_binary_env

ARGS = ["--collision.check-junctions", "true", "--seed", "0", "--no-warnings", "true"]


class DecisionTimes:
    """A step listener keeping every decision's time."""

    def __init__(self) -> None:
        self.us: list[float] = []

    def step(self, snap: StepSnapshot) -> bool:
        self.us.extend(d.decision_us for d in snap.decisions)
        return True

    def cleanup(self, time_s: float) -> None:
        pass


def bare(cfg: str, duration: float) -> float:
    """SUMO's own stepping time over the span [s]."""
    w = SumoWorld(cfg, ARGS)
    try:
        end = w.time_s() + duration
        t0 = time.perf_counter()
        while w.time_s() < end - 1e-9:
            w.step()
        return time.perf_counter() - t0
    finally:
        w.close()


class Package(NamedTuple):
    """The modules of one ``gt_plugin`` a plugin run needs (``benchmarks.revision_ab`` runs
    another revision's beside this one)."""

    loop: ModuleType
    world: ModuleType
    outputs: ModuleType
    trace: ModuleType
    specs: ModuleType
    params: ModuleType


def package(name: str = "gt_plugin") -> Package:
    """The package ``name``'s modules (imported on first use)."""
    def m(sub: str) -> ModuleType:
        return importlib.import_module(f"{name}.{sub}")

    return Package(m("sumo.loop"), m("sumo.world"), m("outputs"), m("measure.trace"),
                   m("specs"), m("paramsets"))


def plugin(cfg: str, duration: float, share: float, policy: str, pkg: Package | None = None,
           world: Callable[[str, list[str]], SumoWorld] | None = None
           ) -> tuple[float, PhaseTimes, DecisionTimes]:
    """``gt_plugin.run``'s loop over the span (of ``pkg``, else this tree's; in a world made by
    ``world``, else ``pkg``'s ``SumoWorld``): its stepping time [s], phases, decision times."""
    pkg = pkg or package()
    times = DecisionTimes()
    phases = pkg.loop.PhaseTimes()
    w = (world or pkg.world.SumoWorld)(cfg, ARGS)
    try:
        end = w.time_s() + duration
        # what the run command always keeps (no file: the provenance columns stay empty)
        outputs = pkg.outputs.RunOutputs(cfg, None, None,
                                         dict.fromkeys(pkg.trace.RUN_PROVENANCE, ""))
        options = pkg.loop.LoopOptions(scale=1.0, params=pkg.params.load_params("full-scale"),
                                       end_s=end, policy=policy,
                                       assign=pkg.specs.ShareAssignment(0, share))
        t0 = time.perf_counter()
        pkg.loop.run_loop(w, options, [*outputs.listeners, times], phases=phases)
        return time.perf_counter() - t0, phases, times
    finally:
        w.close()


def phase_split(ph: PhaseTimes) -> str:
    """Each phase's share of the loop's time [%], in ``PhaseTimes.PHASES`` order."""
    total = sum(ph.ns.values()) or 1
    return " / ".join(f"{100 * ph.ns[k] / total:.0f}" for k in PhaseTimes.PHASES)


def decision_spread(us: list[float]) -> str:
    """Median / p95 / max of the decision times [us]."""
    a = np.array(us) if us else np.array([np.nan])
    return f"{np.median(a):.1f} / {np.percentile(a, 95):.1f} / {a.max():.0f}"


def network_runs(description: str, networks: str, shares: str
                 ) -> tuple[argparse.Namespace, list[str], dict[str, Path]]:
    """The command line of a benchmark over RESCO nets and shares (``--networks``, ``--shares``,
    ``--policy``, ``--duration``), the nets fetched and the kernels loaded: its arguments, the
    network names and their configurations."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--networks", default=networks,
                    help="RESCO nets, comma-separated; '_unsig' for the version without signals")
    ap.add_argument("--shares", default=shares, help="shares of game vehicles")
    ap.add_argument("--policy", default="safe", help="control policy (default safe)")
    ap.add_argument("--duration", type=float, default=300.0, help="simulated seconds (300)")
    args = ap.parse_args()
    names = [n.strip() for n in args.networks.split(",")]
    cfgs = fetch_resco(default_dest(), tuple({n.removesuffix("_unsig") for n in names}))
    sumo_binary_env()
    warm_up(load_params("full-scale").base)
    warm_up_geometry()
    return args, names, cfgs


def main() -> int:
    args, names, cfgs = network_runs(__doc__.splitlines()[0],
                                     "cologne3,ingolstadt21,cologne1,cologne1_unsig", "0.1,0.3,1")
    print(f"{args.duration:g} s of each network from its begin; game vehicles: --share S "
          f"--params full-scale --scale 1 --policy {args.policy}; stepping time, start-up left "
          "out")
    print("| network | share | SUMO own [s] | plugin [s] | ratio | plugin's time: read / index "
          "/ views / decisions / commands / listeners / SUMO step [%] | extra us per "
          "vehicle-step | decision us median / p95 / max | vehicles per step |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in names:
        cfg = str(cfgs[name])
        bare(cfg, 5.0)  # warm the file cache and libsumo once
        for share in (float(s) for s in args.shares.split(",")):
            t_bare = bare(cfg, args.duration)
            t_plug, ph, times = plugin(cfg, args.duration, share, args.policy)
            extra_us = (t_plug - t_bare) * 1e6 / max(ph.vehicle_steps, 1)
            print(f"| {name} | {share:g} | {t_bare:.2f} | {t_plug:.2f} | "
                  f"{t_plug / t_bare:.1f}x | {phase_split(ph)} | {extra_us:.1f} | "
                  f"{decision_spread(times.us)} | "
                  f"{ph.vehicle_steps / max(ph.steps, 1):.0f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
