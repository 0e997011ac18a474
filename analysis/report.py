"""``python -m analysis.report results.csv [more.csv ...] --out report/ [--traces DIR ...]
[--animate] [--figures IDS]``.

Reads batch result files (and optionally the trace folders the batch wrote) and writes:

- ``tables.md``: Table I (ideal / sumo rows) and Table II (hil rows, and any file holding the
  hardware cases) as the paper lays them out, our trial means and spread beside the paper's figures,
  the share of trials with each outcome and whether the case matches the paper's behaviour;
- one PNG per stage and case: distance to the conflict point and speed against time for both
  vehicles, from a representative trial (the first whose outcome is the case's most common one);
- a stage comparison of the hardware cases: the outcome shares on each stage side by side.

- with ``--animate``, one GIF per stage and case: the junction from above, both footprints, the
  conflict point, each car's speed, the outcome in the title.

It reads files only (pandas, matplotlib, Pillow for the GIFs); of the project it imports the
column lists, the QCar's footprint and the output conventions of every command (``--out`` checked
before any work, files it would replace refused unless ``--overwrite``, each written whole, a
progress line while figures are drawn).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import IO, Iterator, Sequence

import numpy as np
import pandas as pd

from gt_plugin.cli import UserError, add_overwrite, check_output_path, fail
from gt_plugin.geometry import QCAR2_BODY  # the cars' footprint, for the animations
from gt_plugin.jobs import Progress
from gt_plugin.measure.trace import RESULT_COLUMNS, TRACE_COLUMNS  # column lists only
from gt_plugin.resultfile import replaced_when_written
from gt_plugin.stages import STAGE_NAMES  # names only: the registry imports no stage

__all__ = ["main", "load_results", "NotAResultsFile"]

PAPER = Path(__file__).resolve().parent / "paper"
HARDWARE_ONLY_IDS = {"3A", "3B", "4E"}  # case ids that exist in Table II only
MATRIX_TABLES = {"paper_simulation": "I", "paper_hardware": "II"}  # the shipped matrices' tables
STAGE_ORDER = STAGE_NAMES


class NotAResultsFile(Exception):
    """A file that is not a batch results CSV."""


def load_results(paths: Sequence[Path]) -> pd.DataFrame:
    """Concatenate result files, tagging each row with its ``table`` (I or II) and ``source``.

    A file that names its matrix (the batch's ``matrix`` column) of a shipped one is compared
    with that matrix's table (``paper_simulation``: I, ``paper_hardware``: II); any other is
    compared with Table II if it holds hil rows or a hardware-only case id (3A, 3B, 4E), else
    with Table I.

    Raises
    ------
    NotAResultsFile
        Naming the file and the columns it lacks.
    """
    frames = []
    for p in paths:
        try:
            df = pd.read_csv(p, dtype={"scenario": str, "error": str}, keep_default_na=False,
                             na_values=["nan", ""])
        except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
            raise NotAResultsFile(f"{p}: cannot be read as CSV: {exc}") from None
        missing = [c for c in RESULT_COLUMNS if c not in df.columns]
        if missing:
            raise NotAResultsFile(f"{p}: not a results file (missing columns: "
                                  f"{', '.join(missing)})")
        matrices = set(df["matrix"].astype(str)) if "matrix" in df.columns else set()
        if len(matrices) == 1 and next(iter(matrices)) in MATRIX_TABLES:
            df["table"] = MATRIX_TABLES[next(iter(matrices))]
        else:
            hardware = (df["stage"] == "hil").any() or \
                df["scenario"].isin(HARDWARE_ONLY_IDS).any()
            df["table"] = "II" if hardware else "I"
        # a policy other than the paper's is a stage of its own in every table: "hil/safe"
        other = df["policy"].astype(str) != "paper"
        df.loc[other, "stage"] = df.loc[other, "stage"] + "/" + df.loc[other, "policy"].astype(str)
        df["source"] = str(p)
        df["error"] = df["error"].fillna("")
        frames.append(df)
    return pd.concat(frames, ignore_index=True)


def _stage_key(stage: str) -> tuple[int, str]:
    """Stages in pipeline order, each policy after the paper's ("hil" before "hil/safe")."""
    base, _, policy = stage.partition("/")
    return (STAGE_ORDER.index(base) if base in STAGE_ORDER else len(STAGE_ORDER), policy)


def _paper(table: str) -> pd.DataFrame:
    name = "table1_simulation.csv" if table == "I" else "table2_hardware.csv"
    return pd.read_csv(PAPER / name, dtype={"case": str}).set_index("case")


def _mean_sd(s: pd.Series, scale: float = 1.0, digits: int = 3) -> str:
    s = s.dropna() * scale
    if s.empty:
        return "-"
    if len(s) == 1 or s.std() < 0.5 * 10 ** -digits:
        return f"{s.mean():.{digits}f}"
    return f"{s.mean():.{digits}f} ± {s.std():.{digits}f}"


def _shares(outcomes: pd.Series) -> str:
    counts = outcomes.value_counts()
    n = counts.sum()
    return ", ".join(f"{k} {100 * v / n:.0f}%" for k, v in counts.items())


def _case_order(ids: Sequence[str], paper: pd.DataFrame) -> list[str]:
    known = [c for c in paper.index if c in set(ids)]
    return known + sorted(set(ids) - set(known))


def table_md(df: pd.DataFrame, table: str, stage: str) -> str:
    """One paper table for one stage, our figures beside the paper's."""
    paper = _paper(table)
    ok = df[df["error"] == ""]
    lines = [f"### Table {table}, {stage} stage ({ok['trial'].nunique()} trials per case, "
             f"{len(df) - len(ok)} failed)", ""]
    if table == "I":
        lines += ["| case | configuration | min distance m (paper) | ego avg speed m/s (paper) | "
                  "p95 latency us (paper) | outcomes | paper's behaviour (expected) | matches |",
                  "|---|---|---|---|---|---|---|---|"]
    else:
        lines += ["| case | configuration | WCET ms (paper) | mean latency ms (paper) | "
                  "min distance m | outcomes | paper's behaviour (expected) | matches |",
                  "|---|---|---|---|---|---|---|---|"]
    for case in _case_order(list(df["scenario"].unique()), paper):
        rows = ok[ok["scenario"] == case]
        p = paper.loc[case] if case in paper.index else None
        conf = p["configuration"] if p is not None else ""
        behaviour = p["observed_behaviour"] if p is not None else "(not in the paper)"
        expected = df[df["scenario"] == case]["expected_outcome"].iloc[0]
        match = f"{100 * rows['matches_paper'].mean():.0f}%" if len(rows) else "-"
        outcomes = _shares(rows["outcome"]) if len(rows) else "all failed"
        if table == "I":
            def paper_val(col: str) -> str:
                return f"{p[col]:.3f}" if p is not None else "-"
            lines.append(
                f"| {case} | {conf} | {_mean_sd(rows['min_distance_m'])} "
                f"({paper_val('min_distance_m')}) | {_mean_sd(rows['ego_avg_speed_mps'])} "
                f"({paper_val('ego_avg_speed_mps')}) | {_mean_sd(rows['decision_p95_us'], 1, 2)} "
                f"({paper_val('latency_p95_us')}) | {outcomes} | {behaviour} ({expected}) "
                f"| {match} |")
        else:
            wcet = f"{p['wcet_ms']:.4f}" if p is not None else "-"
            mean = f"{p['mean_latency_ms']:.4f}" if p is not None else "-"
            lines.append(
                f"| {case} | {conf} | {_mean_sd(rows['decision_wcet_us'], 1e-3, 4)} ({wcet}) | "
                f"{_mean_sd(rows['decision_mean_us'], 1e-3, 4)} ({mean}) | "
                f"{_mean_sd(rows['min_distance_m'])} | {outcomes} | {behaviour} ({expected}) "
                f"| {match} |")
    lines.append("")
    return "\n".join(lines)


def comparison_md(df: pd.DataFrame) -> str:
    """The hardware cases' outcomes on every stage present, side by side."""
    hw = df[(df["table"] == "II") & (df["error"] == "")]
    if hw.empty:
        return ""
    stages = sorted(set(hw["stage"]), key=_stage_key)
    paper = _paper("II")
    lines = ["## Stage comparison (hardware cases)", "",
             "| case | " + " | ".join(stages) + " | paper (hardware) |",
             "|---|" + "---|" * len(stages) + "---|"]
    for case in _case_order(list(hw["scenario"].unique()), paper):
        cells = []
        for st in stages:
            r = hw[(hw["scenario"] == case) & (hw["stage"] == st)]
            cells.append(_shares(r["outcome"]) if len(r) else "-")
        exp = hw[hw["scenario"] == case]["expected_outcome"].iloc[0]
        lines.append(f"| {case} | " + " | ".join(cells) + f" | {exp} |")
    lines.append("")
    return "\n".join(lines)


def trace_folders(dirs: Sequence[Path]) -> dict[str, list[Path]]:
    """Trace folders by the paper table they belong to (the batch writes DIR/<scenario stem>/).

    A folder is Table II's if it holds hil traces or hardware-only cases (3A, 3B, 4E), the same
    rule as for result files.
    """
    out: dict[str, list[Path]] = {"I": [], "II": []}
    for d in dirs:
        for folder in [d] + sorted(p for p in d.iterdir() if p.is_dir()) if d.is_dir() else []:
            names = [p.name for p in folder.glob("*.csv")]
            if not names:
                continue
            hardware = any("_hil_" in n or "_hil-" in n or n.split("_")[0] in HARDWARE_ONLY_IDS
                           for n in names)
            out["II" if hardware else "I"].append(folder)
    return out


def _representatives(df: pd.DataFrame, trace_dirs: Sequence[Path],
                     wanted: set[str] | None) -> Iterator[tuple[str, str, str, pd.Series, Path]]:
    """(table, stage, case, row, trace file) of a representative trial of each (table, stage,
    case) with a trace found: the first trial whose outcome is the case's most common one."""
    folders = trace_folders(trace_dirs)
    ok = df[df["error"] == ""]
    for (table, stage, case), rows in ok.groupby(["table", "stage", "scenario"], sort=True):
        if wanted is not None and case not in wanted:
            continue
        modal = rows["outcome"].value_counts().index[0]
        rep = rows[rows["outcome"] == modal].sort_values("trial").iloc[0]
        name = f"{case}_{_file_stage(stage)}_{int(rep['trial']):04d}.csv"
        path = next((f / name for f in folders[table] if (f / name).exists()), None)
        if path is not None:
            yield table, stage, case, rep, path


def _file_stage(stage: str) -> str:
    """A stage label as file names carry it ("hil/safe" -> "hil-safe")."""
    return stage.replace("/", "-")


def _read_trace(path: Path) -> pd.DataFrame:
    tr = pd.read_csv(path)
    if tuple(tr.columns) != TRACE_COLUMNS:
        raise NotAResultsFile(f"{path}: not a trace file (columns {', '.join(tr.columns)})")
    return tr


def figure_name(table: str, stage: str, case: str, ext: str) -> str:
    """The file name of a figure (``.png``) or animation (``.gif``) of one table, stage and case."""
    return f"table{table}_{_file_stage(stage)}_{case}{ext}"


def plot_cases(df: pd.DataFrame, trace_dirs: Sequence[Path], out: Path,
               wanted: set[str] | None = None, progress: Progress | None = None) -> list[Path]:
    """One PNG per (table, stage, case) with a trace found (of the ``wanted`` case ids only, if
    given), each written whole; returns the files written. ``progress`` advances by one a
    figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    for table, stage, case, rep, path in _representatives(df, trace_dirs, wanted):
        tr = _read_trace(path)
        fig, (ax_d, ax_v) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
        for vehicle, g in tr.groupby("vehicle"):
            ax_d.plot(g["time_s"], g["distance_m"], label=vehicle)
            ax_v.plot(g["time_s"], g["speed_mps"], label=vehicle)
        ax_d.axhline(0.0, color="grey", lw=0.8, ls=":")
        ax_d.set_ylabel("distance to conflict [m]")
        ax_v.set_ylabel("speed [m/s]")
        ax_v.set_xlabel("time [s]")
        ax_d.legend(loc="best")
        ax_d.set_title(f"Table {table} case {case}, {stage}, trial {int(rep['trial'])}: "
                       f"{rep['outcome']} (paper: {rep['expected_outcome']})")
        fig.tight_layout()
        png = out / figure_name(table, stage, case, ".png")
        with replaced_when_written(png) as tmp:
            fig.savefig(tmp, dpi=100)
        plt.close(fig)
        written.append(png)
        if progress is not None:
            progress.advance(png.name)
    return written


MAX_FRAMES = 40  # a GIF of a 20 s case: a frame every 0.5 s, a few hundred kB at most


def animate_cases(df: pd.DataFrame, trace_dirs: Sequence[Path], out: Path,
                  wanted: set[str] | None = None, progress: Progress | None = None
                  ) -> list[Path]:
    """One GIF per (table, stage, case) with a trace found: the junction from above, both
    footprints moving toward the conflict point, each car's speed, the outcome in the title.
    Each is written whole; ``progress`` advances by one a GIF.

    The paper's cars cross at right angles (the obstacle comes from below) and are QCar 2s;
    distances in the traces are QCar metres on every stage. Returns the files written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation
    from matplotlib.patches import Rectangle

    length, width = QCAR2_BODY.length_m, QCAR2_BODY.width_m
    written = []
    for table, stage, case, rep, path in _representatives(df, trace_dirs, wanted):
        tr = _read_trace(path)
        cars = {v: (g["time_s"].to_numpy(), g["distance_m"].to_numpy(), g["speed_mps"].to_numpy())
                for v, g in (kv for kv in tr.sort_values("time_s").groupby("vehicle"))}
        times = sorted(set(tr["time_s"]))
        every = max(1, -(-len(times) // MAX_FRAMES))
        frames = times[::every]
        if times[-1] != frames[-1]:
            frames.append(times[-1])
        reach = max(float(tr["distance_m"].abs().max()), 1.0) + length
        fig, ax = plt.subplots(figsize=(4.5, 4.5))
        ax.set_xlim(-reach, 0.6 * reach)
        ax.set_ylim(-reach, 0.6 * reach)
        ax.set_aspect("equal")
        ax.add_patch(Rectangle((-reach, -width), 1.6 * reach, 2 * width, color="0.9", zorder=0))
        ax.add_patch(Rectangle((-width, -reach), 2 * width, 1.6 * reach, color="0.9", zorder=0))
        ax.plot([0.0], [0.0], "kx", ms=8, zorder=3, label="conflict point")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        colours = {"ego": "tab:blue", "obstacle": "tab:orange"}
        boxes = {}
        for v in cars:
            boxes[v] = Rectangle((0, 0), length if v == "ego" else width,
                                 width if v == "ego" else length, color=colours.get(v, "grey"),
                                 alpha=0.8, zorder=2, label=v)
            ax.add_patch(boxes[v])
        label = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", family="monospace",
                        fontsize=8)
        ax.legend(loc="lower right", fontsize=8)
        ax.set_title(f"Table {table} {case}, {stage}, trial {int(rep['trial'])}: "
                     f"{rep['outcome']}\n(paper: {rep['expected_outcome']})", fontsize=9)

        def draw(t: float) -> list:
            lines = [f"t = {t:5.2f} s"]
            for v, (ts, ds, vs) in cars.items():
                k = max(int(np.searchsorted(ts, t + 1e-9, side="right")) - 1, 0)
                d = float(ds[k]) if np.isfinite(ds[k]) else reach
                if v == "ego":  # along x, toward +x
                    boxes[v].set_xy((-d - length / 2, -width / 2))
                else:  # along y, toward +y
                    boxes[v].set_xy((-width / 2, -d - length / 2))
                lines.append(f"{v:8s} {float(vs[k]):5.2f} m/s  {d:5.2f} m to go")
            label.set_text("\n".join(lines))
            return [*boxes.values(), label]

        anim = animation.FuncAnimation(fig, draw, frames=frames, blit=False)
        gif = out / figure_name(table, stage, case, ".gif")
        with replaced_when_written(gif) as tmp:
            anim.save(tmp, writer=animation.PillowWriter(fps=max(1, round(len(frames) / 10))),
                      dpi=60)
        plt.close(fig)
        written.append(gif)
        if progress is not None:
            progress.advance(gif.name)
    return written


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m analysis.report",
        description="Tables (tables.md) and figures from batch result files, beside the paper's "
                    "Tables I and II.")
    ap.add_argument("results", nargs="+", type=Path,
                    help="result CSVs of gt_plugin.batch (any stages and policies)")
    ap.add_argument("--out", type=Path, required=True,
                    help="folder for tables.md and the figures (made if missing)")
    ap.add_argument("--traces", type=Path, nargs="*", default=[],
                    help="trace folders of the same batches (their --traces): one figure per "
                         "stage and case, of the first trial with the case's commonest outcome")
    ap.add_argument("--animate", action="store_true",
                    help="with --traces: also one GIF per stage and case, the junction from "
                         "above with both cars (Pillow's writer; a few seconds each)")
    ap.add_argument("--figures", metavar="IDS",
                    help="comma-separated case ids to draw (default: every case with a trace)")
    add_overwrite(ap, "tables.md and the figures in --out")
    return ap


def main(argv: Sequence[str] | None = None, progress_stream: IO[str] | None = None) -> int:
    """Entry point; returns the exit code (2 for a file that is not a results file, an output
    folder that cannot be written, or files it would replace without --overwrite)."""
    args = _parser().parse_args(argv)
    stream = progress_stream or sys.stderr
    try:
        check_output_path(args.out, "--out", folder=True, parents=True)
        df = load_results(args.results)
        wanted = {c.strip() for c in args.figures.split(",")} if args.figures else None
        reps = list(_representatives(df, args.traces, wanted)) if args.traces else []
        planned = [args.out / "tables.md"] + [
            args.out / figure_name(t, st, c, ext) for t, st, c, _, _ in reps
            for ext in ((".png", ".gif") if args.animate else (".png",))]
        there = [p for p in planned if p.exists()]
        if there and not args.overwrite:
            raise UserError(f"--out {args.out}: already holds {there[0].name}"
                            f"{f' and {len(there) - 1} more' if len(there) > 1 else ''} of what "
                            "this report writes; give --overwrite to replace them")
        args.out.mkdir(parents=True, exist_ok=True)
        parts = ["# Results beside the paper", "",
                 "Ours: trial mean ± standard deviation; the paper's figure in brackets. "
                 "Outcomes: share of trials. Matches: share of trials whose outcome is the "
                 "paper's behaviour as we read it (scenarios/*.toml).", ""]
        for (table, stage), g in sorted(df.groupby(["table", "stage"]),
                                        key=lambda kv: (kv[0][0], _stage_key(kv[0][1]))):
            parts.append(table_md(g, table, stage))
        parts.append(comparison_md(df))
        pngs: list[Path] = []
        gifs: list[Path] = []
        if reps:
            progress = Progress(len(reps), "figures", stream, "report")
            try:
                pngs = plot_cases(df, args.traces, args.out, wanted, progress)
            finally:
                progress.close()
            if args.animate:
                progress = Progress(len(reps), "animations", stream, "report", every_s=15.0)
                try:
                    gifs = animate_cases(df, args.traces, args.out, wanted, progress)
                finally:
                    progress.close()
        if pngs:  # only what this run wrote: every link in tables.md resolves
            parts += ["## Figures", ""] + [f"![{p.stem}]({p.name})" for p in pngs] + [""]
        if gifs:
            parts += ["## Animations", ""] + [f"![{p.stem}]({p.name})" for p in gifs] + [""]
        with replaced_when_written(args.out / "tables.md") as tmp:
            tmp.write_text("\n".join(parts), encoding="utf-8")
    except (NotAResultsFile, UserError) as exc:
        return fail(exc)
    print(f"wrote {args.out / 'tables.md'}, {len(pngs)} figure(s) and {len(gifs)} animation(s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
