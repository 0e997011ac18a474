"""Paths survive distribution (docs/batch.md, "Workers on other machines"): every path a job
carries is made absolute before it leaves the client, so a worker running in another folder
reads the same files."""

from __future__ import annotations

import csv
import os
from pathlib import Path

import pytest

from gt_plugin.traffic import main as traffic
from tests.integration.helpers import SHIPPED_NET, game_vehicle, write_case

WALL = ("wall_s", "decision_us_per_vehicle_step")


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return [{k: v for k, v in r.items() if k not in WALL} for r in csv.DictReader(f)]


def test_relative_paths_reach_workers_that_run_in_another_folder(tmp_path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    cars = [game_vehicle("w", "W2C C2E", 80.0, "nash", speed=3.0),
            '<vehicle id="x" type="extra" depart="0" departPos="80" departSpeed="3">'
            '<route edges="S2C C2N"/></vehicle>']
    write_case(tmp_path, SHIPPED_NET, cars, end=10.0)
    # a vType SUMO reads from a file named after '--', relative to where the command runs
    (tmp_path / "types.add.xml").write_text(
        '<additional><vType id="extra" length="4" width="2" maxSpeed="5"/></additional>')
    monkeypatch.chdir(tmp_path)
    args = ["case.sumocfg", "--share", "1", "--duration", "6", "--params", "paper",
            "--scale", "10"]
    sumo = ["--", "--additional-files", "types.add.xml"]
    assert traffic(args + ["--workers", "1", "--output", "local.csv"] + sumo) == 0
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        client.run(os.chdir, str(elsewhere))  # the workers are no longer where the files are
        assert set(client.run(os.getcwd).values()) == {str(elsewhere)}
        assert traffic(args + ["--scheduler", cluster.scheduler_address, "--output",
                               "dask.csv"] + sumo) == 0
    local, dask = _rows(tmp_path / "local.csv"), _rows(tmp_path / "dask.csv")
    assert [r["error"] for r in dask] == ["", ""]
    assert dask == local  # the same rows as local workers', but for the wall-clock columns
    assert local[0]["sumo_args"] == f"--additional-files {tmp_path / 'types.add.xml'}"
    assert int(local[1]["departed"]) == 2 and local[1]["game_vehicles"] == "2"
    assert list(elsewhere.iterdir()) == []
