"""What a run writes and prints, the same for ``gt_plugin.run`` and ``hil_bridge.run``.

``--output``: one row per game vehicle (``SUMMARY_COLUMNS``), appended and flushed as each vehicle
finishes, so a run that fails later keeps every finished row. ``--trace``: one row per game vehicle
per decision (``TRACE_COLUMNS``). The summary on stdout: the simulated span, one line per game
vehicle (who crossed first, collisions, standstills) and the totals.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import IO

from gt_plugin.measure.fleet import FleetRecorder, TraceRecorder, VehicleSummary
from gt_plugin.measure.listener import StepListener
from gt_plugin.measure.trace import SUMMARY_COLUMNS, TraceWriter, fmt

__all__ = ["RunOutputs", "print_summary"]


class RunOutputs:
    """The listeners that write ``--output`` and ``--trace`` (either may be None); close it."""

    def __init__(self, config: Path, output: Path | None, trace: Path | None) -> None:
        self._files: list[IO[str]] = []
        self.listeners: list[StepListener] = []
        if trace:
            self.listeners.append(TraceRecorder(TraceWriter(self._open(trace, "w")).row))
        out_w = None
        out_f: IO[str] | None = None
        if output:
            new = not output.exists() or output.stat().st_size == 0
            out_f = self._open(output, "a")
            out_w = csv.writer(out_f)
            if new:
                out_w.writerow(SUMMARY_COLUMNS)

        def on_done(s: VehicleSummary) -> None:
            if out_w is not None and out_f is not None:
                out_w.writerow([str(config)] + [fmt(getattr(s, c)) for c in SUMMARY_COLUMNS[1:]])
                out_f.flush()  # a failure later loses nothing already finished

        self.fleet = FleetRecorder(on_done)
        self.listeners.append(self.fleet)

    def _open(self, path: Path, mode: str) -> IO[str]:
        f = open(path, mode, newline="", encoding="utf-8")
        self._files.append(f)
        return f

    def close(self) -> None:
        for f in self._files:
            f.close()
        self._files.clear()


def print_summary(tool: str, config: Path, begin_s: float, end_s: float,
                  rows: list[VehicleSummary], units: str) -> None:
    """The run's summary on stdout; ``units`` explains the distances and speeds."""
    print(f"{tool}: {config}: {end_s - begin_s:.1f} s simulated (t = {begin_s:.1f} to "
          f"{end_s:.1f} s), {len(rows)} game-controlled vehicle(s)")
    if not rows:
        print("  no vehicle carries gt.controller: nothing was game-controlled")
        return
    head = (f"  {'vehicle':14s} {'controller':11s} {'role':8s} {'min_dist_m':>10s} "
            f"{'avg_mps':>8s} {'decisions':>9s} {'p95_us':>7s} {'collision':>9s} "
            f"{'stuck_s':>7s}  crossed_first")
    print(head)
    shown = rows if len(rows) <= 40 else sorted(
        rows, key=lambda s: (not s.collision, -s.max_standstill_s, s.vehicle))[:40]
    for s in shown:
        print(f"  {s.vehicle:14s} {s.controller:11s} {s.role:8s} {s.min_distance_m:10.3f} "
              f"{s.avg_speed_mps:8.3f} {s.decisions:9d} {s.decision_p95_us:7.1f} "
              f"{'YES' if s.collision else 'no':>9s} {s.max_standstill_s:7.1f}  "
              f"{s.crossed_first}")
    if len(rows) > len(shown):
        print(f"  ... {len(rows) - len(shown)} more (collisions and the longest standing shown; "
              "all in --output)")
    n_coll = sum(s.collision for s in rows)
    stuck = max((s.max_standstill_s for s in rows), default=0.0)
    print(f"  {n_coll} game vehicle(s) in a collision; longest standstill in a game {stuck:.1f} s")
    print(f"  ({units}; stuck_s: the longest it stood still while in a game)")
