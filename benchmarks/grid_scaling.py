"""Does the loop's cost per vehicle-step stay flat as the traffic grows? A generated grid with
its demand at 1x, 2x, 4x and 8x.

A ``netgenerate --grid`` network (``--size`` junctions a side, 2 lanes, 200 m blocks, priority
junctions or signals) and seeded ``randomTrips.py`` demand whose insertion period is divided by
each factor; for each, in one process: SUMO's own run of the span, then ``gt_plugin.run``'s loop
over it with ``--share S --params full-scale --scale 1 --policy P`` (start-up left out on both
sides, as in ``benchmarks.traffic_scale``). Prints vehicles per step, the plugin's extra time per
vehicle-step (its stepping time less SUMO's own run, over the vehicle-steps) and that figure's
ratio to the smallest demand's, and writes a figure of it (``--figure``). Wall times vary by
about +/-20% on a shared 2-core machine; run it idle.

    python -m benchmarks.grid_scaling [--factors 1,2,4,8] [--share 1] [--policy safe]
        [--duration 300] [--size 5] [--tls] [--figure docs/results/performance/grid_scaling.png]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

from benchmarks.traffic_scale import bare, decision_spread, phase_split, plugin
from gt_plugin.game import warm_up
from gt_plugin.geometry.kernels import warm_up_geometry
from gt_plugin.paramsets import load_params
from gt_plugin.sumo.world import sumo_binary_env

BASE_PERIOD_S = 4.0  # one trip inserted every 4 s at 1x (8x: every 0.5 s)
SEED = 42


def _sumo_home() -> Path:
    import sumo  # the eclipse-sumo wheel

    return Path(sumo.SUMO_HOME)


def make_grid(folder: Path, size: int, tls: bool) -> Path:
    """A ``size`` x ``size`` grid network, two lanes each way, 200 m blocks."""
    net = folder / "grid.net.xml"
    cmd = [str(_sumo_home() / "bin" / "netgenerate"), "--grid", "--grid.number", str(size),
           "--grid.length", "200", "--default.lanenumber", "2", "--no-turnarounds", "true",
           "--default-junction-type", "traffic_light" if tls else "priority",
           "-o", str(net), "--no-warnings", "true"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return net


def make_demand(folder: Path, net: Path, factor: float, duration_s: float) -> Path:
    """Seeded random trips at ``factor`` times the base demand, and a configuration for them."""
    name = f"x{factor:g}"
    routes = folder / f"{name}.rou.xml"
    subprocess.run([sys.executable, str(_sumo_home() / "tools" / "randomTrips.py"), "-n",
                    str(net), "-o", str(folder / f"{name}.trips.xml"), "-r", str(routes),
                    "-b", "0", "-e", repr(duration_s), "-p", repr(BASE_PERIOD_S / factor),
                    "--seed", str(SEED), "--validate", "--fringe-factor", "10"],
                   check=True, capture_output=True, text=True, cwd=folder)
    cfg = folder / f"{name}.sumocfg"
    cfg.write_text(f"""<?xml version="1.0"?>
<configuration>
    <input><net-file value="{net.name}"/><route-files value="{routes.name}"/></input>
    <time><begin value="0"/><end value="{duration_s:g}"/><step-length value="0.1"/></time>
    <processing><time-to-teleport value="-1"/><collision.check-junctions value="true"/>
        <collision.action value="warn"/></processing>
</configuration>
""")
    return cfg


def write_figure(path: Path, rows: list[tuple[float, float, float]], title: str) -> None:
    """Extra us per vehicle-step against vehicles per step, each point labelled by its factor."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 3.6), dpi=120)
    xs = [r[1] for r in rows]
    ys = [r[2] for r in rows]
    ax.plot(xs, ys, "o-")
    for f, x, y in rows:
        ax.annotate(f"{f:g}x", (x, y), textcoords="offset points", xytext=(4, 4))
    ax.axhline(ys[0] * 1.5, ls="--", color="grey", lw=0.8)
    ax.text(xs[0], ys[0] * 1.5, " 1.5x the smallest demand's", va="bottom", fontsize=8)
    ax.set_xscale("log")
    ax.set_ylim(0, max(max(ys), ys[0] * 1.5) * 1.15)
    ax.set_xlabel("vehicles per step (log)")
    ax.set_ylabel("plugin's extra us per vehicle-step")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--factors", default="1,2,4,8", help="demand factors, comma-separated")
    ap.add_argument("--share", type=float, default=1.0, help="share of game vehicles (1)")
    ap.add_argument("--policy", default="safe", help="control policy (default safe)")
    ap.add_argument("--duration", type=float, default=300.0, help="simulated seconds (300)")
    ap.add_argument("--size", type=int, default=5, help="junctions per side of the grid (5)")
    ap.add_argument("--tls", action="store_true", help="signalised junctions (default priority)")
    ap.add_argument("--figure", type=Path, default=None, help="write the figure here (PNG)")
    args = ap.parse_args()
    factors = [float(f) for f in args.factors.split(",")]
    sumo_binary_env()
    warm_up(load_params("full-scale").base)
    warm_up_geometry()
    title = (f"{args.size}x{args.size} grid, {'signals' if args.tls else 'priority'}, share "
             f"{args.share:g}, --policy {args.policy}, {args.duration:g} s")
    print(f"{title}; base demand one trip per {BASE_PERIOD_S:g} s; stepping time, start-up "
          "left out")
    print("| demand | vehicles per step | SUMO own [s] | plugin [s] | ratio | extra us per "
          "vehicle-step | vs the smallest demand | plugin's time: read / index / views / "
          "decisions / commands / listeners / SUMO step [%] | decision us median / p95 / max |")
    print("|---|---|---|---|---|---|---|---|---|")
    rows: list[tuple[float, float, float]] = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        net = make_grid(folder, args.size, args.tls)
        for factor in factors:
            cfg = str(make_demand(folder, net, factor, args.duration))
            bare(cfg, 5.0)  # warm the file cache and libsumo once
            t_bare = bare(cfg, args.duration)
            t_plug, ph, times = plugin(cfg, args.duration, args.share, args.policy)
            per_step = ph.vehicle_steps / max(ph.steps, 1)
            extra_us = (t_plug - t_bare) * 1e6 / max(ph.vehicle_steps, 1)
            rows.append((factor, per_step, extra_us))
            print(f"| {factor:g}x | {per_step:.0f} | {t_bare:.2f} | {t_plug:.2f} | "
                  f"{t_plug / t_bare:.1f}x | {extra_us:.1f} | {extra_us / rows[0][2]:.2f} | "
                  f"{phase_split(ph)} | {decision_spread(times.us)} |", flush=True)
    if args.figure is not None:
        write_figure(args.figure, rows, title)
        print(f"figure: {args.figure}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
