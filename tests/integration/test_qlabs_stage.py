"""The qlabs stage against stand-ins of Quanser's qvl and pal that record every call.

No QLabs was run: the stand-ins (tests/quanser_standins, the ``quanser`` fixture of
tests/conftest.py) follow the signatures of Quanser's own code and move the cars with simulated
QCar 2 plants on a clock the test advances.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from gt_plugin.data import scenario_path
from gt_plugin.scenario import load_cases
from hil_bridge import HilParams
from tests.integration.helpers import ROOT

STANDINS = ROOT / "tests" / "quanser_standins"
CASES = {c.id: c for c in load_cases(scenario_path("paper_hardware"))}


def _run(world, case_id: str, policy: str = "paper", seed: int = 0):
    from gt_plugin.stages.qlabs import run_case_on_qlabs
    from hil_bridge.qlabs import QLabsScene

    return run_case_on_qlabs(CASES[case_id], seed, HilParams(), policy, QLabsScene(),
                             clock=lambda: world.NOW[0], sleep=world.advance)


def test_the_scene_is_built_through_qvl_and_the_cars_driven_through_pal(quanser):
    world, root = quanser
    r = _run(world, "2A")
    calls = world.CALLS
    names = [c[0] for c in calls]
    assert ("open", "localhost", 10.0) in calls and names.count("destroy_all_spawned_actors") == 2
    spawns = [c for c in calls if c[0] == "spawn_id"]
    case = CASES["2A"]
    # a physical QCar's size, on the x axis and at 90 degrees, in physical metres (the units test)
    assert spawns[0][1:] == (0, [-case.ego.distance_m, 0.0, 0.0], [0.0, 0.0, 0.0],
                             [0.1, 0.1, 0.1], 0, True)
    assert spawns[1][1] == 1 and spawns[1][2][0] == pytest.approx(0.0, abs=1e-9)
    assert spawns[1][2][1] == pytest.approx(-case.obstacle.distance_m)
    models = [c for c in calls if c[0] == "start_real_time_model"]
    assert [m[2] for m in models] == [0, 1]  # one model per game car, each its own ports
    assert "-uri_hil tcpip://localhost:18800" in models[0][4]
    assert "-uri_hil tcpip://localhost:18810" in models[1][4]
    assert models[0][1] == str(Path(world_rt(root)) / "QCar2" / "QCar2_Workspace_studio")
    assert [c[5] for c in calls if c[0] == "QCar"] == [18800, 18810]
    # pal's config was written before pal's qcar module was first imported, and its question on
    # stdin answered "2" (pytest's stdin raises if read)
    assert calls[names.index("QCar_check")][2] == "2"
    assert names.index("QCar_check") < names.index("import pal.products.qcar")
    assert ("import pal.products.qcar", True) in calls
    assert (root / "pal" / "products" / "qcar_config.json").exists()
    assert names.count("write") > 1000  # 100 Hz for the case's 20 s, both cars
    # at the end: each car zeroed and closed, the models stopped, the actors removed, disconnected
    tail = [n for n in names if n not in ("write",)][-6:]
    assert tail == ["terminate", "terminate", "terminate_real_time_model",
                    "terminate_real_time_model", "destroy_all_spawned_actors", "close"]
    assert ("write", 0.0, 0.0, None) in calls[-12:]
    m = r.metrics
    assert m.outcome == "ego_first" and not m.collision  # 2A: the leader proceeds, as on the car
    assert m.ego_latency.decisions > 1000


def world_rt(root: Path) -> Path:
    return root.parent / "rt_models"


def test_the_cars_are_placed_and_read_back_in_physical_metres(quanser):
    # Quanser's own 0.1-scale example places a 0.1-scale QCar 2 in physical metres
    # (Quanser_Interactive_Labs_Resources tutorials/multiagent_tutorial.py:65-75): the case's
    # 1.0 m approach is 1.0 in QLabs, not the 10.0 of qcar2.py's "multiply by 10"
    world, _ = quanser
    case = CASES["2A"]
    r = _run(world, "2A")
    spawns = {c[1]: c[2] for c in world.CALLS if c[0] == "spawn_id"}
    assert case.ego.distance_m == case.obstacle.distance_m == 1.0
    assert spawns[0] == [-1.0, 0.0, 0.0] and spawns[1] == pytest.approx([0.0, -1.0, 0.0])
    # read back: the distances the trace records from QLabs' poses are each car's true motion
    for name, port in (("ego", 18800), ("obstacle", 18810)):
        plant = world.SERVERS[port].model.plant
        last = [row for row in r.trace if row.vehicle == name][-1]
        assert last.distance_m == pytest.approx(1.0 - plant.true_position_m, abs=1e-9)
    assert world.SERVERS[18800].model.plant.true_position_m > 1.0  # 2A: the ego went through


def test_a_scripted_obstacle_is_driven_by_speed_commands(quanser):
    world, _ = quanser
    r = _run(world, "4A")
    models = [c for c in world.CALLS if c[0] == "start_real_time_model"]
    assert [m[2] for m in models] == [0]  # only the game car has a model
    speeds = [c[2] for c in world.CALLS if c[0] == "set_velocity_and_request_state"]
    obstacle = CASES["4A"].obstacle
    assert speeds and speeds[0] == pytest.approx(obstacle.speed_mps)  # physical m/s
    assert r.metrics.outcome == "obstacle_first" and not r.metrics.collision


def test_the_safe_policy_resolves_the_leader_leader_case(quanser):
    world, _ = quanser
    m = _run(world, "3A", policy="safe").metrics
    assert m.outcome in ("ego_first", "obstacle_first") and not m.collision


def test_without_quanser_the_batch_says_what_to_install():
    r = subprocess.run([sys.executable, "-m", "gt_plugin.batch", "paper_hardware", "--stage",
                        "qlabs", "--only", "2A"], capture_output=True, text=True, cwd=ROOT,
                       timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines() == [
        "error: the qlabs stage needs qvl.qlabs, which is not installed: Quanser's qvl comes "
        "with Quanser Interactive Labs (not on PyPI): "
        "https://github.com/quanser/Quanser_Interactive_Labs_Resources, python/qvl"]


def test_no_qlabs_listening_is_one_clear_error(quanser):
    from gt_plugin.stages.qlabs import run_case_on_qlabs
    from hil_bridge.qlabs import QLabsScene, QLabsUnavailableError

    world, _ = quanser
    with pytest.raises(QLabsUnavailableError, match="QLabs is not listening on elsewhere:18000"):
        run_case_on_qlabs(CASES["2A"], 0, HilParams(), "paper", QLabsScene("elsewhere"),
                          clock=lambda: world.NOW[0], sleep=world.advance)


def test_the_run_command_with_the_standins_in_real_time(tmp_path):
    root = tmp_path / "quanser"
    shutil.copytree(STANDINS, root)
    trace = tmp_path / "trace.csv"
    env = {**__import__("os").environ, "PYTHONPATH": f"{root}:{ROOT}",
           "RTMODELS_DIR": str(tmp_path / "rt")}
    r = subprocess.run([sys.executable, "-m", "gt_plugin.run_qlabs", "--case", "4A", "--trace",
                        str(trace)], capture_output=True, text=True, cwd=ROOT, timeout=300,
                       env=env, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stderr
    # the result is the last line (pal prints its own lines before it, as Quanser's does)
    assert r.stdout.splitlines()[-1].startswith("qlabs: case 4A, policy paper: obstacle_first ")
    assert trace.read_text().splitlines()[0] == ",".join(__import__(
        "gt_plugin.measure.trace", fromlist=["TRACE_COLUMNS"]).TRACE_COLUMNS)
