"""What a run writes and prints, the same for ``gt_plugin.run`` and ``hil_bridge.run``.

``--output``: one row per game vehicle (``SUMMARY_COLUMNS``, then what made the file,
``RUN_PROVENANCE``), flushed as each vehicle finishes. ``--trace``: one row per game vehicle per
decision (``TRACE_COLUMNS``). Both are written as ``FILE.partial`` and renamed onto ``FILE`` at the
end of the run, also when it stops on bad input (its finished rows are kept, whole); an
interrupted run (Ctrl-C, a kill) leaves ``FILE`` as it was. An existing ``FILE`` is refused before
any work unless ``--overwrite``. The summary on stdout: the simulated span, one line per game
vehicle (who crossed first, collisions, standstills) and the totals; a progress line on stderr
while it runs.
"""

from __future__ import annotations

import csv
import shlex
import sys
from pathlib import Path
from typing import IO, Sequence

from gt_plugin.jobs import Progress
from gt_plugin.measure.fleet import (STALL_DISTANCE_M, STALL_WINDOW_S, FleetRecorder,
                                     TraceRecorder, VehicleSummary)
from gt_plugin.measure.listener import StepListener, StepSnapshot
from gt_plugin.measure.trace import RUN_PROVENANCE, SUMMARY_COLUMNS, TraceWriter, fmt
from gt_plugin.resultfile import PartialFile, partial_path, version

__all__ = ["RUN_FILE_COLUMNS", "RunOutputs", "SimProgress", "run_provenance", "print_summary",
           "say_interrupted"]

RUN_FILE_COLUMNS = SUMMARY_COLUMNS + RUN_PROVENANCE  # the header of --output


def run_provenance(stage: str, policy: str, params: str, params_sha256: str, scale: float,
                   seed: int | None, sumo_args: Sequence[str], share: float | None = None,
                   end_s: float | None = None, noise: float | None = None,
                   latency_ms: float | None = None, jitter_ms: float | None = None,
                   realtime: bool | None = None) -> dict[str, str]:
    """The ``RUN_PROVENANCE`` columns of a run (None: not an option of the stage, or not given:
    an empty cell)."""

    def cell(v: float | bool | None, digits: int = 10) -> str:
        if v is None:
            return ""
        return fmt(v) if isinstance(v, bool) else fmt(float(v), digits)

    row = {"stage": stage, "default_policy": policy, "params": params,
           "params_sha256": params_sha256, "scale": cell(scale),
           "seed": "" if seed is None else str(seed), "share": cell(share),
           "end_s": cell(end_s), "noise": cell(noise), "latency_ms": cell(latency_ms, 6),
           "jitter_ms": cell(jitter_ms), "realtime": cell(realtime),
           "sumo_args": shlex.join(sumo_args), "version": version()}
    assert tuple(row) == RUN_PROVENANCE
    return row


class RunOutputs:
    """The listeners that write ``--output`` and ``--trace`` (either may be None); close it.

    Parameters
    ----------
    config
        The configuration run (the first column of ``--output``).
    output, trace
        The files to write, or None.
    provenance
        The ``RUN_PROVENANCE`` columns (:func:`run_provenance`), added to every ``--output`` row.
    """

    def __init__(self, config: Path, output: Path | None, trace: Path | None,
                 provenance: dict[str, str]) -> None:
        self._files: list[PartialFile] = []
        self.listeners: list[StepListener] = []
        if trace:
            self.listeners.append(TraceRecorder(TraceWriter(self._open(trace)).row))
        out_w = None
        out_f: IO[str] | None = None
        if output:
            out_f = self._open(output)
            out_w = csv.writer(out_f)
            out_w.writerow(RUN_FILE_COLUMNS)
        tail = [provenance[c] for c in RUN_PROVENANCE]

        def on_done(s: VehicleSummary) -> None:
            if out_w is not None and out_f is not None:
                out_w.writerow([str(config)] + [fmt(getattr(s, c)) for c in SUMMARY_COLUMNS[1:]]
                               + tail)
                out_f.flush()  # a failure later loses nothing already finished

        self.fleet = FleetRecorder(on_done)
        self.listeners.append(self.fleet)

    def _open(self, path: Path) -> IO[str]:
        f = PartialFile(path)
        self._files.append(f)
        return f.file

    def close(self, keep: bool = True) -> None:
        """Put every file in place (``keep``), or leave them as ``FILE.partial`` (an interrupted
        run: the previous files stay as they were)."""
        for f in self._files:
            f.commit() if keep else f.abandon()
        self._files.clear()


def say_interrupted(*outputs: Path | None) -> None:
    """Say on stderr where an interrupted run's rows are (its outputs were never put in place)."""
    partial = [str(partial_path(p)) for p in outputs if p is not None and partial_path(p).exists()]
    if partial:
        print(f"interrupted: the rows so far are in {', '.join(partial)}; the files they were "
              "to replace are as they were", file=sys.stderr)


class SimProgress:
    """A step listener showing how far the simulation is, on ``stream`` (a status line on a
    terminal, a plain line now and then otherwise)."""

    wants_poses = False  # it reads the time only

    def __init__(self, begin_s: float, end_s: float | None, stream: IO[str], name: str) -> None:
        total = end_s - begin_s if end_s is not None and end_s > begin_s else None
        self.begin_s = begin_s
        self.progress = Progress(total, "s simulated", stream, name)

    def step(self, snapshot: StepSnapshot) -> bool:
        self.progress.reach(round(snapshot.time_s - self.begin_s, 1))
        return True

    def cleanup(self, time_s: float) -> None:
        self.progress.reach(round(time_s - self.begin_s, 1))
        self.progress.close()


def print_summary(tool: str, config: Path, begin_s: float, end_s: float,
                  rows: list[VehicleSummary], scale: float, scale_source: str,
                  none_hint: str = "") -> None:
    """The run's summary on stdout. Distances and speeds are shown in SUMO's metres (the world's,
    what sumo-gui and SUMO's own outputs show); ``--output`` holds the controller's units, SUMO's
    over ``scale``, whose source ``scale_source`` names (``--scale``, ``the QCar's``);
    ``none_hint`` follows the line that says no vehicle was game-controlled."""
    print(f"{tool}: {config}: {end_s - begin_s:.1f} s simulated (t = {begin_s:.1f} to "
          f"{end_s:.1f} s), {len(rows)} game-controlled vehicle(s)")
    if not rows:
        print(f"  no vehicle carries gt.controller: nothing was game-controlled{none_hint}")
        return
    head = (f"  {'vehicle':14s} {'controller':11s} {'role':8s} {'min_dist_m':>10s} "
            f"{'avg_mps':>8s} {'decisions':>9s} {'p95_us':>7s} {'collision':>9s} "
            f"{'stuck_s':>7s} {'stall_s':>7s}  crossed_first")
    print(head)
    shown = rows if len(rows) <= 40 else sorted(
        rows, key=lambda s: (not s.collision, -s.stalled_s, -s.max_standstill_s,
                             s.vehicle))[:40]
    for s in shown:
        print(f"  {s.vehicle:14s} {s.controller:11s} {s.role:8s} "
              f"{s.min_distance_m * scale:10.3f} {s.avg_speed_mps * scale:8.3f} {s.decisions:9d} "
              f"{s.decision_p95_us:7.1f} {'YES' if s.collision else 'no':>9s} "
              f"{s.max_standstill_s:7.1f} {s.stalled_s:7.1f}  {s.crossed_first}")
    if len(rows) > len(shown):
        print(f"  ... {len(rows) - len(shown)} more (collisions and the longest stalled shown; "
              "all in --output)")
    n_coll = sum(s.collision for s in rows)
    stuck = max((s.max_standstill_s for s in rows), default=0.0)
    stalled = sum(s.stalled_at_end for s in rows)
    print(f"  {n_coll} game vehicle(s) in a collision; longest standstill in a game {stuck:.1f} s; "
          f"{stalled} stalled at the end (covered less than {STALL_DISTANCE_M:g} m in the last "
          f"{STALL_WINDOW_S:g} s)")
    if scale == 1.0:
        units = "distances and speeds in metres, SUMO's and the controller's alike (scale 1)"
    else:
        units = (f"distances and speeds in SUMO's metres; --output holds the controller's "
                 f"units, these / {scale:g} ({scale_source})")
    print(f"  ({units}; stuck_s: the longest it stood still while in a game; stall_s: the "
          f"longest it covered less than {STALL_DISTANCE_M:g} m in {STALL_WINDOW_S:g} s, whatever "
          "its speed)")
