"""The traffic experiment's CSVs as one table: each game run against SUMO's own on the same demand.

    for net in cologne1 cologne3 ...; do for pol in safe paper; do
        python -m gt_plugin.traffic NETS/$net/$net.sumocfg --share 0.1,0.3,1 --policy $pol \\
            --output survey/${net}_$pol.csv; done; done
    python -m analysis.traffic_summary survey/*.csv [--figure arrivals.png] [--targets]

``--targets`` adds, per policy, how many runs meet each target of mixed traffic (no collision
with a game vehicle; arrivals at least 0.95x SUMO's own, and at least 1x at 100% on networks
without signals; mean trip at most 1.2x; no more vehicles stalled at the end than in SUMO's own
run) and the worst run of each. ``--figure`` draws arrivals against share, one panel per network.
Columns a file lacks (an older file without stalls, wall times left empty) show as ``-``.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Run:
    """One game run beside SUMO's own on the same demand."""

    network: str
    policy: str
    share: str
    seed: str
    game_collisions: int
    collisions: int
    sumo_collisions: int
    arrivals: float  # ratio to SUMO's own
    trip: float  # ratio to SUMO's own
    stalled: int | None  # at the end, covering < 1 m in the last 60 s
    sumo_stalled: int | None
    standing: int
    sumo_standing: int
    standstill_s: float
    decision_us: float
    wall: float  # ratio to SUMO's own


def _f(x: str | None) -> float:
    try:
        return float(x) if x not in (None, "") else math.nan
    except ValueError:
        return math.nan


def _i(x: str | None) -> int | None:
    return int(float(x)) if x not in (None, "") else None


def _ratio(a: str, b: str) -> float:
    fa, fb = _f(a), _f(b)
    return fa / fb if fb and not math.isnan(fa) and not math.isnan(fb) else math.nan


def read_runs(files: list[Path]) -> tuple[list[Run], list[str]]:
    """Every game run of the files with SUMO's own beside it; the error rows as lines."""
    runs: list[Run] = []
    errors: list[str] = []
    for f in files:
        with open(f, newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
        for seed in sorted({r["seed"] for r in rows}):
            base = next((r for r in rows if r["model"] == "sumo" and r["seed"] == seed), None)
            if base is None:
                continue
            for r in rows:
                if r["model"] != "game" or r["seed"] != seed:
                    continue
                if r.get("error"):
                    errors.append(f"| {r['network']} | {r['policy']} | {r['share']} | error: "
                                  f"{r['error'][:80]} |")
                    continue
                runs.append(Run(
                    r["network"], r["policy"], r["share"], seed, int(r["collisions_game"]),
                    int(r["collisions"]), int(base["collisions"]),
                    _ratio(r["arrived"], base["arrived"]),
                    _ratio(r["mean_duration_s"], base["mean_duration_s"]),
                    _i(r.get("stalled_last_60s")), _i(base.get("stalled_last_60s")),
                    int(r["standing_last_60s"]), int(base["standing_last_60s"]),
                    _f(r["max_game_standstill_s"]), _f(r.get("decision_us_per_vehicle_step")),
                    _ratio(r.get("wall_s", ""), base.get("wall_s", ""))))
    return runs, errors


def _show(x: float, digits: int = 2) -> str:
    return "-" if math.isnan(x) else f"{x:.{digits}f}"


def _opt(x: int | None) -> str:
    return "-" if x is None else str(x)


def _mean(xs: list[float]) -> float:
    xs = [x for x in xs if not math.isnan(x)]
    return sum(xs) / len(xs) if xs else math.nan


def _max(xs: list[float]) -> float:
    return max((x for x in xs if not math.isnan(x)), default=math.nan)


def _mean_opt(xs: list[int | None]) -> str:
    if any(x is None for x in xs):
        return "-"
    m = sum(xs) / len(xs)  # type: ignore[arg-type]
    return f"{m:g}" if m == int(m) else f"{m:.1f}"


def table(runs: list[Run]) -> list[str]:
    """One row per network, policy and share; a run of several seeds shows their means (the
    worst seed's ratio beside it in brackets) and their collisions summed."""
    out = ["| network | policy | share | seeds | game collisions (all; SUMO alone) | arrivals vs "
           "SUMO (worst seed) | mean trip vs SUMO (worst seed) | stalled at the end (SUMO alone) "
           "| standing last 60 s (SUMO alone) | longest game standstill [s] | decision us / "
           "vehicle-step | wall vs SUMO |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    groups: dict[tuple[str, str, str], list[Run]] = {}
    for r in runs:
        groups.setdefault((r.network, r.policy, r.share), []).append(r)
    for (net, pol, share), g in groups.items():
        seeds = g[0].seed if len(g) == 1 else f"{g[0].seed}-{g[-1].seed}"
        arr = _show(_mean([r.arrivals for r in g]))
        trip = _show(_mean([r.trip for r in g]))
        if len(g) > 1:
            arr += f" ({_show(min(r.arrivals for r in g))})"
            trip += f" ({_show(max(r.trip for r in g))})"
        out.append(f"| {net} | {pol} | {share} | {seeds} | {sum(r.game_collisions for r in g)} "
                   f"({sum(r.collisions for r in g)}; {sum(r.sumo_collisions for r in g)}) | "
                   f"{arr} | {trip} | {_mean_opt([r.stalled for r in g])} "
                   f"({_mean_opt([r.sumo_stalled for r in g])}) | "
                   f"{_mean_opt([r.standing for r in g])} "
                   f"({_mean_opt([r.sumo_standing for r in g])}) | "
                   f"{_show(_max([r.standstill_s for r in g]), 0)} | "
                   f"{_show(_mean([r.decision_us for r in g]), 1)} | "
                   f"{_show(_mean([r.wall for r in g]))} |")
    return out


def _unsignalised(r: Run) -> bool:
    return r.network.endswith("_unsig") or r.network == "random"


def _name(r: Run) -> str:
    return f"{r.network} {r.share} seed {r.seed}"


def targets(runs: list[Run]) -> list[str]:
    """Per policy: runs meeting each target, and the worst run of each."""
    out = ["| target | policy | runs meeting it | worst run |", "|---|---|---|---|"]
    for pol in sorted({r.policy for r in runs}):
        mine = [r for r in runs if r.policy == pol]
        n = len(mine)

        def line(what: str, ok: list[bool], worst: Run | None, shown: str) -> None:
            out.append(f"| {what} | {pol} | {sum(ok)} of {n} | "
                       f"{_name(worst) + ': ' + shown if worst else '-'} |")

        w = max(mine, key=lambda r: r.game_collisions)
        line("no collision with a game vehicle", [r.game_collisions == 0 for r in mine],
             w if w.game_collisions else None, f"{w.game_collisions}")
        w = min(mine, key=lambda r: r.arrivals)
        line("arrivals at least 0.95x SUMO's", [r.arrivals >= 0.95 for r in mine], w,
             _show(w.arrivals))
        full = [r for r in mine if _unsignalised(r) and float(r.share) == 1.0]
        if full:
            w = min(full, key=lambda r: r.arrivals)
            out.append(f"| at 100% without signals, arrivals at least SUMO's | {pol} | "
                       f"{sum(r.arrivals >= 1.0 for r in full)} of {len(full)} | "
                       f"{_name(w)}: {_show(w.arrivals)} |")
        w = max(mine, key=lambda r: r.trip)
        line("mean trip at most 1.2x", [r.trip <= 1.2 for r in mine], w, _show(w.trip))
        have = [r for r in mine if r.stalled is not None and r.sumo_stalled is not None]
        if have:
            w = max(have, key=lambda r: r.stalled - r.sumo_stalled)  # type: ignore[operator]
            out.append(f"| stalled at the end at most SUMO's | {pol} | "
                       f"{sum(r.stalled <= r.sumo_stalled for r in have)} of {len(have)} | "  # type: ignore[operator]
                       f"{_name(w)}: {w.stalled} (SUMO {w.sumo_stalled}) |")
    return out


def figure(runs: list[Run], path: Path) -> None:
    """Arrivals (SUMO's own = 1) against share, a panel per network, a line per policy."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    nets = sorted({r.network for r in runs})
    cols = 4
    rows = math.ceil(len(nets) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 2.4 * rows), dpi=110,
                             sharex=True, sharey=True, squeeze=False)
    for ax, net in zip(axes.flat, nets):
        for pol, style in (("paper", "s--"), ("safe", "o-")):
            pts: dict[float, list[float]] = {}
            for r in runs:
                if r.network == net and r.policy == pol:
                    pts.setdefault(float(r.share), []).append(r.arrivals)
            if pts:
                xs = sorted(pts)
                ax.plot(xs, [sum(pts[x]) / len(pts[x]) for x in xs], style, label=pol, ms=4)
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.axhline(0.95, color="grey", lw=0.6, ls=":")
        ax.set_title(net, fontsize=9)
        ax.set_xscale("log")
        ax.set_xticks([0.1, 0.3, 1.0], ["10%", "30%", "100%"])
    for ax in list(axes.flat)[len(nets):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=8)
    fig.supxlabel("share of game vehicles")
    fig.supylabel("arrivals / SUMO's own")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+", type=Path, help="CSVs of python -m gt_plugin.traffic")
    ap.add_argument("--targets", action="store_true", help="add the targets' counts")
    ap.add_argument("--figure", type=Path, help="write arrivals against share here (PNG)")
    args = ap.parse_args(argv)
    try:
        runs, errors = read_runs(args.files)
    except (OSError, KeyError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print("\n".join(table(runs) + errors))
    if args.targets:
        print()
        print("\n".join(targets(runs)))
    if args.figure:
        figure(runs, args.figure)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
