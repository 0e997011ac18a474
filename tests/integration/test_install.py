"""A plain wheel install: nothing but gt_plugin and hil_bridge at the top of site-packages, the
console command, the shipped data, and every command working from an empty folder.

Builds the project's wheel, installs it (without its dependencies, which this environment has)
into a folder of its own, and runs the commands from an empty folder with only that install on
the path before the environment's packages, and a numba cache of its own: its first run compiles
the kernels, and says so.
"""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path
from typing import NamedTuple

import pytest

ROOT = Path(__file__).resolve().parents[2]
NOTICE = "gt-sumo: compiling the decision kernels"


class Install(NamedTuple):
    site: Path
    numba_cache: Path
    first: subprocess.CompletedProcess  # the first command run with this install


def _run(inst: Path | Install, cwd: Path, *args: str, script: bool = False
         ) -> subprocess.CompletedProcess:
    site = inst.site if isinstance(inst, Install) else inst
    cache = inst.numba_cache if isinstance(inst, Install) else site.parent / "numba"
    env = dict(os.environ, PYTHONPATH=str(site), NUMBA_CACHE_DIR=str(cache))
    cmd = [str(site / "bin" / "gt-sumo"), *args] if script else [sys.executable, *args]
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Install:
    work = tmp_path_factory.mktemp("wheel")
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q",
                            "--disable-pip-version-check", "-w", str(work / "dist"), str(ROOT)],
                           capture_output=True, text=True, timeout=600)
    assert build.returncode == 0, build.stderr
    (wheel,) = (work / "dist").glob("gt_sumo-*.whl")
    site = work / "site"
    inst = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q",
                           "--disable-pip-version-check", "--target", str(site), str(wheel)],
                          capture_output=True, text=True, timeout=600)
    assert inst.returncode == 0, inst.stderr
    empty = work / "empty"
    empty.mkdir()
    first = _run(site, empty, "-m", "gt_plugin.run", "--end", "2")
    return Install(site, site.parent / "numba", first)


def test_site_packages_holds_only_the_projects_own_packages(installed):
    top = {p.name for p in installed.site.iterdir()
           if not p.name.endswith(".dist-info") and p.name not in ("bin", "__pycache__")}
    assert top == {"gt_plugin", "hil_bridge"}
    inside = {p.name for p in (installed.site / "gt_plugin").iterdir() if p.is_dir()}
    assert {"analysis", "sumo_net", "scenarios", "paramsets"} <= inside
    assert (installed.site / "bin" / "gt-sumo").exists()


def test_the_installed_package_is_the_one_that_runs(installed, tmp_path):
    r = _run(installed, tmp_path, "-c", "import gt_plugin, gt_plugin.sumo_net, "
             "gt_plugin.scenarios, gt_plugin.analysis.report as r; print(gt_plugin.__file__); "
             "print(gt_plugin.sumo_net.__file__); print(gt_plugin.scenarios.__file__); "
             "print(r.__file__)")
    assert r.returncode == 0, r.stderr
    assert all(line.startswith(str(installed.site)) for line in r.stdout.split())


def test_the_first_run_says_it_compiles_and_the_next_does_not(installed, tmp_path):
    assert installed.first.returncode == 0, installed.first.stderr
    assert installed.first.stderr.count(NOTICE) == 1, installed.first.stderr
    again = _run(installed, tmp_path, "-m", "gt_plugin.run", "--end", "2")
    assert again.returncode == 0 and NOTICE not in again.stderr


def test_run_with_no_configuration_runs_the_shipped_demo(installed, tmp_path):
    r = _run(installed, tmp_path, "run", "--end", "5", script=True)
    assert r.returncode == 0, r.stderr
    demo = installed.site / "gt_plugin" / "sumo_net" / "net.sumocfg"
    assert f"{demo}: 5.0 s simulated (t = 0.0 to 5.0 s), 2 game" in r.stdout
    assert list(tmp_path.iterdir()) == []  # nothing written where it ran


@pytest.mark.parametrize("matrix, stage, case", [("paper_hardware", "sumo", "2A"),
                                                 ("paper_simulation", "ideal", "1B"),
                                                 ("paper_hardware", "hil", "4A")])
def test_the_batch_finds_the_shipped_matrices_by_name(installed, tmp_path, matrix, stage, case):
    out = tmp_path / "r.csv"
    r = _run(installed, tmp_path, "-m", "gt_plugin.batch", matrix, "--stage", stage, "--only",
             case, "--workers", "1", "--output", str(out))
    assert r.returncode == 0, r.stderr
    (row,) = list(csv.DictReader(out.open()))
    assert row["scenario"] == case and row["error"] == "" and row["matches_paper"] == "1"
    assert row["matrix"] == matrix


def test_every_command_works_from_an_empty_folder(installed, tmp_path):
    traces = tmp_path / "traces"
    r = _run(installed, tmp_path, "batch", "paper_simulation", "--stage", "ideal", "--only",
             "1A", "--workers", "1", "--output", "t1.csv", "--traces", str(traces), script=True)
    assert r.returncode == 0, r.stderr
    r = _run(installed, tmp_path, "report", "t1.csv", "--out", "report", "--traces",
             str(traces), script=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "report" / "tables.md").exists()
    assert (tmp_path / "report" / "tableI_ideal_1A.png").exists()
    r = _run(installed, tmp_path, "-m", "gt_plugin.analysis.report", "--help")
    assert r.returncode == 0 and "--overwrite" in r.stdout
    r = _run(installed, tmp_path, "hil", "--end", "2", "--output", "hil.csv", script=True)
    assert r.returncode == 0, r.stderr
    demo = installed.site / "gt_plugin" / "sumo_net" / "net.sumocfg"
    r = _run(installed, tmp_path, "traffic", str(demo), "--share", "1", "--duration", "3",
             "--params", "paper", "--scale", "10", "--workers", "1", "--output", "tr.csv",
             script=True)
    assert r.returncode == 0, r.stderr
    assert "traffic: 2 run(s) of net" in r.stdout
    for task in ("networks", "qlabs"):
        h = _run(installed, tmp_path, task, "--help", script=True)
        assert h.returncode == 0 and h.stdout.startswith("usage: "), (task, h.stderr)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hil.csv", "report", "t1.csv",
                                                          "tr.csv", "traces"]
