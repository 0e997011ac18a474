"""How fast can any loop that commands these vehicles be? SUMO's step with the plugin's own
commands replayed, no decision made.

For each network and share, in one process: SUMO's own run of the span (bare libsumo), then
``gt_plugin.run``'s loop (as ``benchmarks.traffic_scale`` runs it) with every write it sends to
SUMO recorded step by step (speeds, speed and lane-change modes, types, parameters), then a bare
loop that sends the recorded writes at the same steps and steps SUMO, reading nothing. The
replay drives the same traffic (SUMO is deterministic and the plugin's reads change nothing in
it; checked: the vehicles present at every step and the arrivals of the two runs must agree,
the "same traffic" column), so its time is the
floor of any loop that gives the same commands, however fast its own reads and decisions: SUMO's
step under the commands plus the calls that send them. Printed: SUMO's own stepping time, the
plugin's, its SUMO-step phase, the replay's step alone and with the writes, and the ratios of
the last two to SUMO's own (the best a loop sending these commands could show against the
issue's mark). Wall times vary by about +/-20% on a shared 2-core machine; run it idle.

    python -m benchmarks.command_floor [--networks cologne3,ingolstadt21] [--shares 0.1,1]
        [--policy safe] [--duration 300]
"""

from __future__ import annotations

import math
import time
from typing import Callable

from benchmarks.traffic_scale import ARGS, bare, network_runs, plugin
from gt_plugin.sumo.world import SumoWorld

# the SumoWorld methods that change SUMO's state (every other one only reads)
WRITES = ("set_speed", "take_control", "set_lane_change_mode", "retype", "set_parameter")

Write = tuple[str, tuple]


class RecordingWorld(SumoWorld):
    """A SumoWorld that keeps, for every step, the writes sent before it (in order), and the
    vehicles present and arrived after it."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.steps: list[list[Write]] = [[]]
        self.traffic: list[tuple[int, int, float]] = []
        self.check_s = 0.0  # the time reading the traffic took (inside the loop's step phase)
        for name in WRITES:
            setattr(self, name, self._recording(name, getattr(self, name)))

    def _recording(self, name: str, send: Callable[..., None]) -> Callable[..., None]:
        def write(*args: object) -> None:
            self.steps[-1].append((name, args))
            send(*args)
        return write

    def step(self) -> None:
        super().step()
        t0 = time.perf_counter()
        self.steps.append([])
        self.traffic.append(traffic_after_step(self))
        self.check_s += time.perf_counter() - t0


def traffic_after_step(w: SumoWorld) -> tuple[int, int, float]:
    """The vehicles present, those arrived in the step just made, and the sum of the present
    ones' speeds (exact floats: a command not sent moves it)."""
    return len(w.vehicle_ids()), len(w.arrived_ids()), math.fsum(w.speeds().values())


def record(cfg: str, duration: float, share: float, policy: str
           ) -> tuple[float, float, int, list[list[Write]], list[tuple[int, int, float]]]:
    """The plugin's run over the span (``benchmarks.traffic_scale.plugin``): stepping time [s],
    its SUMO-step phase [s], its vehicle-steps, the writes of each step and the traffic after
    each step (the time reading it took left out of both times)."""
    made: list[RecordingWorld] = []

    def world(config: str, args: list[str]) -> RecordingWorld:
        made.append(RecordingWorld(config, args))
        return made[0]

    t, phases, _ = plugin(cfg, duration, share, policy, world=world)
    w = made[0]
    return (t - w.check_s, phases.ns["sumo"] / 1e9 - w.check_s, phases.vehicle_steps, w.steps,
            w.traffic)


def replay(cfg: str, steps: list[list[Write]]
           ) -> tuple[float, float, int, list[tuple[int, int, float]]]:
    """The recorded writes sent at their steps: the whole time [s], SUMO's steps alone [s], the
    vehicle-steps (vehicles present at each step, summed) and the traffic after each step (read
    after the clocks stop)."""
    w = SumoWorld(cfg, ARGS)
    try:
        calls = {name: getattr(w, name) for name in WRITES}
        ids = w.vehicle_ids
        step_s = 0.0
        vehicle_steps = 0
        traffic: list[tuple[int, int]] = []
        total_s = 0.0
        for writes in steps[:-1]:  # the last list: writes after the last step (none are sent)
            t0 = time.perf_counter()
            vehicle_steps += len(ids())
            for name, args in writes:
                calls[name](*args)
            t1 = time.perf_counter()
            w.step()
            t2 = time.perf_counter()
            step_s += t2 - t1
            total_s += t2 - t0
            traffic.append(traffic_after_step(w))
        return total_s, step_s, vehicle_steps, traffic
    finally:
        w.close()


def main() -> int:
    args, names, cfgs = network_runs(__doc__.splitlines()[0], "cologne3,ingolstadt21", "0.1,1")
    print(f"{args.duration:g} s of each network from its begin; game vehicles: --share S "
          f"--params full-scale --scale 1 --policy {args.policy}; stepping time, start-up left "
          "out; replay: the plugin's writes sent at their steps, nothing read")
    print("| network | share | SUMO own [s] | plugin [s] (ratio) | plugin's SUMO step [s] | "
          "replay's SUMO step [s] | replay with its writes [s] | floor: replay / SUMO own | "
          "vehicle-steps, plugin / replay | same traffic | writes per step |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in names:
        cfg = str(cfgs[name])
        bare(cfg, 5.0)  # warm the file cache and libsumo once
        for share in (float(s) for s in args.shares.split(",")):
            t_bare = bare(cfg, args.duration)
            t_plug, t_plug_step, vs_plug, steps, seen = record(cfg, args.duration, share,
                                                              args.policy)
            t_rep, t_rep_step, vs_rep, again = replay(cfg, steps)
            same = "yes" if seen == again else "NO"
            writes = sum(len(s) for s in steps) / max(len(steps) - 1, 1)
            print(f"| {name} | {share:g} | {t_bare:.2f} | {t_plug:.2f} ({t_plug / t_bare:.1f}x)"
                  f" | {t_plug_step:.2f} | {t_rep_step:.2f} | {t_rep:.2f} | "
                  f"{t_rep / t_bare:.2f}x | {vs_plug} / {vs_rep} | {same} | {writes:.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
