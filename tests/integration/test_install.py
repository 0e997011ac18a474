"""A non-editable install carries the shipped data: the demo and both matrices run from anywhere.

Builds the project's wheel, installs it (without its dependencies, which this environment has)
into a folder of its own, and runs the commands from an empty folder with only that install on
the path before the environment's packages.
"""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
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
    return site


def _run(site: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(site))
    return subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=600)


def test_the_installed_package_is_the_one_that_runs(installed, tmp_path):
    r = _run(installed, tmp_path, "-c", "import gt_plugin, sumo_net, scenarios; "
             "print(gt_plugin.__file__); print(sumo_net.__file__); print(scenarios.__file__)")
    assert r.returncode == 0, r.stderr
    assert all(line.startswith(str(installed)) for line in r.stdout.split())


def test_run_with_no_configuration_runs_the_shipped_demo(installed, tmp_path):
    r = _run(installed, tmp_path, "-m", "gt_plugin.run", "--end", "5")
    assert r.returncode == 0, r.stderr
    assert f"{installed}/sumo_net/net.sumocfg: 5.0 s simulated (t = 0.0 to 5.0 s), 2 game" in r.stdout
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
