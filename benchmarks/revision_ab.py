"""The plugin's stepping time at another revision against the working tree's, in one process.

This machine's speed drifts by +/-30% over minutes, more than most changes to the loop move it,
so two runs of ``benchmarks.traffic_scale`` a few minutes apart cannot tell a 10% gain from
noise. Here the other revision's ``gt_plugin`` (``git archive REV``, renamed ``gt_plugin_ref``
so both import side by side) and the working tree's run the same configuration alternately in
one process (ABBA order), ``--reps`` times each; printed per network and share: the median
stepping time of each, the median and range of the paired ratios (this tree / the other), and
each one's median phases (read, index, views, decisions, commands, listeners, SUMO's step [s]).
Start-up is left out as in ``benchmarks.traffic_scale`` (``gt_plugin.run``'s listeners, ``--share
S --params full-scale --scale 1 --seed 0``).

    python -m benchmarks.revision_ab REV [--networks cologne3] [--shares 0.1,1]
        [--duration 300] [--reps 4] [--policy safe]
"""

from __future__ import annotations

import argparse
import importlib
import io
import re
import statistics
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

from benchmarks.traffic_scale import Package, package, plugin

ROOT = Path(__file__).resolve().parents[1]
REF = "gt_plugin_ref"


def extract(rev: str, dest: Path) -> None:
    """``gt_plugin`` at ``rev`` into ``dest / REF``, every import of it renamed to ``REF``.

    Raises
    ------
    SystemExit
        ``rev`` is not a revision of this repository.
    """
    got = subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", rev, "gt_plugin"],
                         capture_output=True)
    if got.returncode != 0:
        raise SystemExit(f"error: revision {rev!r}: {got.stderr.decode().strip()}")
    with tarfile.open(fileobj=io.BytesIO(got.stdout)) as tar:
        if hasattr(tarfile, "data_filter"):  # Python 3.11.4 on
            tar.extractall(dest, filter="data")
        else:
            tar.extractall(dest)  # our own repository's archive
    (dest / "gt_plugin").rename(dest / REF)
    word = re.compile(r"\bgt_plugin\b")
    for py in (dest / REF).rglob("*.py"):
        py.write_text(word.sub(REF, py.read_text()))


def load(name: str) -> Package:
    """The package ``name``'s modules, its kernels compiled and warmed."""
    pkg = package(name)
    importlib.import_module(f"{name}.game").warm_up(pkg.params.load_params("full-scale").base)
    importlib.import_module(f"{name}.geometry.kernels").warm_up_geometry()
    return pkg


def phases_s(runs: list[dict[str, int]]) -> str:
    """The median of each phase over the runs [s], in the loop's order."""
    return " / ".join(f"{statistics.median(r[k] for r in runs) / 1e9:.3f}" for k in runs[0])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", help="the revision to compare against (e.g. HEAD~1, a commit)")
    ap.add_argument("--networks", default="cologne3",
                    help="RESCO nets, comma-separated; '_unsig' for the version without signals")
    ap.add_argument("--shares", default="0.1,1", help="shares of game vehicles")
    ap.add_argument("--policy", default="safe", help="control policy (default safe)")
    ap.add_argument("--duration", type=float, default=300.0, help="simulated seconds (300)")
    ap.add_argument("--reps", type=int, default=4, help="runs of each side (4)")
    args = ap.parse_args()
    from gt_plugin.sumo.networks import default_dest, fetch_resco

    names = [n.strip() for n in args.networks.split(",")]
    with tempfile.TemporaryDirectory(prefix="gt_ab_") as tmp:
        extract(args.rev, Path(tmp))
        cfgs = fetch_resco(default_dest(), tuple({n.removesuffix("_unsig") for n in names}))
        sys.path.insert(0, tmp)
        sides = {"ref": load(REF), "this": load("gt_plugin")}
        sides["this"].world.sumo_binary_env()
        print(f"{args.rev} (ref) against the working tree (this), alternately in one process, "
              f"{args.reps} runs each; {args.duration:g} s, --share S --params full-scale "
              f"--scale 1 --policy {args.policy}; stepping time, start-up left out")
        print("| network | share | ref [s] | this [s] | this / ref, median (range) | ref phases "
              "[s] | this phases [s] |")
        print("|---|---|---|---|---|---|---|")
        for name in names:
            cfg = str(cfgs[name])
            for share in (float(s) for s in args.shares.split(",")):
                times: dict[str, list[float]] = {"ref": [], "this": []}
                phases: dict[str, list[dict[str, int]]] = {"ref": [], "this": []}
                for k in range(args.reps):
                    for side in (("ref", "this") if k % 2 == 0 else ("this", "ref")):
                        t, ph, _ = plugin(cfg, args.duration, share, args.policy, sides[side])
                        times[side].append(t)
                        phases[side].append(ph.ns)
                ratios = sorted(b / a for a, b in zip(times["ref"], times["this"]))
                print(f"| {name} | {share:g} | {statistics.median(times['ref']):.3f} | "
                      f"{statistics.median(times['this']):.3f} | "
                      f"{statistics.median(ratios):.3f} ({ratios[0]:.2f}-{ratios[-1]:.2f}) | "
                      f"{phases_s(phases['ref'])} | {phases_s(phases['this'])} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
