"""The qlabs stage against stand-ins of Quanser's qvl and pal that record every call.

No QLabs was run: the stand-ins (tests/quanser_standins, the ``quanser`` fixture of
tests/conftest.py) follow the signatures of Quanser's own code, fail as it does (quietly), and
move the cars with simulated QCar 2 plants on a clock the test advances.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from gt_plugin.data import scenario_path
from gt_plugin.scenario import build_controller, load_cases
from hil_bridge import HilParams
from tests.conftest import stand_in_rt_models
from tests.integration.helpers import ROOT

STANDINS = ROOT / "tests" / "quanser_standins"
CASES = {c.id: c for c in load_cases(scenario_path("paper_hardware"))}


def _run(world, case_id: str, policy: str = "paper", seed: int = 0, host: str = "localhost"):
    from gt_plugin.stages.qlabs import run_case_on_qlabs
    from hil_bridge.qlabs import QLabsScene

    return run_case_on_qlabs(CASES[case_id], seed, HilParams(), policy, QLabsScene(host),
                             clock=lambda: world.NOW[0], sleep=world.advance)


def _names(world) -> list[str]:
    return [c[0] for c in world.CALLS]


def _model_of(world, port: int):
    """The model that served ``port`` last (it has stopped by the end of the run)."""
    return [m for m in world.STARTED if m.port == port][-1]


def test_the_scene_is_built_through_qvl_and_the_cars_driven_through_pal(quanser):
    world, root, _ = quanser
    r = _run(world, "2A")
    calls = world.CALLS
    names = _names(world)
    assert ("open", "localhost", 10.0) in calls and names.count("destroy_all_spawned_actors") == 2
    spawns = [c for c in calls if c[0] == "spawn_id"]
    case = CASES["2A"]
    # a physical QCar's size, on the x axis and at 90 degrees, in physical metres (the units test)
    assert spawns[0][1:] == (0, [-case.ego.distance_m, 0.0, 0.0], [0.0, 0.0, 0.0],
                             [0.1, 0.1, 0.1], 0, True)
    assert spawns[1][1] == 1 and spawns[1][2][0] == pytest.approx(0.0, abs=1e-9)
    assert spawns[1][2][1] == pytest.approx(-case.obstacle.distance_m)
    starts = [c for c in calls if c[0] == "start_real_time_model"]
    assert [m[2] for m in starts] == [0, 1]  # one model per game car, each its own ports
    assert [m[4] for m in starts] == [17011, 17012]
    assert "-uri_hil tcpip://localhost:18800" in starts[0][5]
    assert "-uri_hil tcpip://localhost:18810" in starts[1][5]
    # pal opened on each car's port; the first try too early (the stand-in model serves 0.5 s
    # after its start), the second a second later
    assert [c[5] for c in calls if c[0] == "QCar"] == [18800, 18800, 18810]
    # pal's config was written before pal's qcar module was first imported, and its question on
    # stdin answered "2" (pytest's stdin raises if read)
    assert calls[names.index("QCar_check")][2] == "2"
    assert names.index("QCar_check") < names.index("import pal.products.qcar")
    assert ("import pal.products.qcar", True) in calls
    assert (root / "pal" / "products" / "qcar_config.json").exists()
    assert names.count("write") > 1000  # 100 Hz for the case's 20 s, both cars
    # at the end: each car zeroed (ours, then pal's own) and closed, then the models stopped, the
    # actors removed, disconnected
    tail = [c[:3] if c[0] == "write" else c[:1] for c in calls][-10:]
    assert tail == [("write", 0.0, 0.0), ("write", 0, 0), ("terminate",)] * 2 + [
        ("terminate_real_time_model",), ("terminate_real_time_model",),
        ("destroy_all_spawned_actors",), ("close",)]
    m = r.metrics
    assert m.outcome == "ego_first" and not m.collision  # 2A: the leader proceeds, as on the car
    assert m.ego_latency.decisions > 1000


def test_each_car_runs_its_own_copy_of_the_model_removed_at_the_end(quanser):
    # Quanser's MultiAgent copies the model per car, named by its actor number
    # (python/qvl/multi_agent.py:420-430), and terminate_real_time_model stops a model by name
    world, _, rt_models = quanser
    _run(world, "2A")
    names = [c[1] for c in world.CALLS if c[0] == "start_real_time_model"]
    folder = Path(names[0]).parent
    assert [Path(n).name for n in names] == ["QCar2_Workspace_studio0", "QCar2_Workspace_studio1"]
    assert Path(names[1]).parent == folder and folder != rt_models / "QCar2"
    # both ran (the stand-in's quarc_run finds the copied file) and were stopped by their names
    assert [m.name for m in world.STARTED] == names
    assert [c[1] for c in world.CALLS if c[0] == "terminate_real_time_model"] == names
    assert not world.RUNNING
    assert not folder.exists()  # the copies removed; Quanser's own files kept
    assert sorted(p.name for p in (rt_models / "QCar2").iterdir()) == [
        "QCar2_Workspace_studio.rt-linux_x86_64", "QCar2_Workspace_studio.rt-win64"]


def test_the_cars_are_placed_and_read_back_in_physical_metres(quanser):
    # Quanser's own 0.1-scale example places a 0.1-scale QCar 2 in physical metres
    # (Quanser_Interactive_Labs_Resources tutorials/multiagent_tutorial.py:65-75): the case's
    # 1.0 m approach is 1.0 in QLabs, not the 10.0 of qcar2.py's "multiply by 10"
    world, _, _ = quanser
    case = CASES["2A"]
    r = _run(world, "2A")
    spawns = {c[1]: c[2] for c in world.CALLS if c[0] == "spawn_id"}
    assert case.ego.distance_m == case.obstacle.distance_m == 1.0
    assert spawns[0] == [-1.0, 0.0, 0.0] and spawns[1] == pytest.approx([0.0, -1.0, 0.0])
    # read back: the distances the trace records from QLabs' poses are each car's true motion
    for name, port in (("ego", 18800), ("obstacle", 18810)):
        plant = _model_of(world, port).plant
        last = [row for row in r.trace if row.vehicle == name][-1]
        assert last.distance_m == pytest.approx(1.0 - plant.true_position_m, abs=1e-9)
    assert _model_of(world, 18800).plant.true_position_m > 1.0  # 2A: the ego went through


def test_the_models_look_for_qlabs_on_the_scenes_host(quanser):
    # a model finds QLabs at its QLabsHostName: without it, a remote QLabs drives nothing
    world, _, _ = quanser
    world.QLABS_HOST = "qlabs-pc"
    r = _run(world, "2A", host="qlabs-pc")
    assert [c[3] for c in world.CALLS if c[0] == "start_real_time_model"] == ["qlabs-pc"] * 2
    assert r.metrics.outcome == "ego_first"


def test_a_scripted_obstacle_is_driven_by_speed_commands(quanser):
    world, _, _ = quanser
    r = _run(world, "4A")
    starts = [c for c in world.CALLS if c[0] == "start_real_time_model"]
    assert [m[2] for m in starts] == [0]  # only the game car has a model
    speeds = [c[2] for c in world.CALLS if c[0] == "set_velocity_and_request_state"]
    obstacle = CASES["4A"].obstacle
    assert speeds and speeds[0] == pytest.approx(obstacle.speed_mps)  # physical m/s
    assert r.metrics.outcome == "obstacle_first" and not r.metrics.collision


def test_the_safe_policy_resolves_the_leader_leader_case(quanser):
    world, _, _ = quanser
    m = _run(world, "3A", policy="safe").metrics
    assert m.outcome in ("ego_first", "obstacle_first") and not m.collision


# ---- a car that does not respond: Quanser's code prints and carries on, the stage stops ----

def _shutdown_tail(world) -> list[str]:
    """The calls from the first zero command of the shutdown on."""
    names = _names(world)
    return names[max(i for i, c in enumerate(world.CALLS)
                     if c[0] == "write" and c[1:3] != (0.0, 0.0) and c[1:3] != (0, 0)) + 1:]


def test_a_model_start_that_returns_none_is_one_line_and_exit_2(quanser, capsys):
    # qvl prints a line and returns None on a platform it cannot run models on
    from gt_plugin import run_qlabs

    world, _, _ = quanser
    world.RT_SUPPORTED = False
    assert run_qlabs.main(["--case", "2A"]) == 2
    out, err = capsys.readouterr()
    assert err.splitlines() == [
        "error: ego (QCar 2 actor 0, HIL port 18800) does not respond: qvl's "
        "start_real_time_model returned None for its model (qvl printed why: it cannot run "
        "QLabs' real-time models on this platform)"]
    assert "not supported" in out  # qvl's own line
    names = _names(world)
    assert "QCar" not in names  # no pal car opened on a model that never started
    assert names[-2:] == ["destroy_all_spawned_actors", "close"]


def test_a_model_that_starts_late_is_waited_for_and_one_that_never_serves_is_an_error(quanser):
    from hil_bridge.qlabs import CarNotRespondingError

    world, _, _ = quanser
    world.MODEL_START_S = 2.5  # as a model started on Windows: qvl returns before it runs
    assert _run(world, "2A").metrics.outcome == "ego_first"
    opens = [c for c in world.CALLS if c[0] == "QCar"]
    assert [c[5] for c in opens] == [18800] * 4 + [18810]  # tried at 0, 1, 2 s; open at 3 s

    world.reset()
    world.MODEL_START_S = math.inf  # quarc_run never ran it
    with pytest.raises(CarNotRespondingError) as e:
        _run(world, "2A")
    assert str(e.value) == (
        "ego (QCar 2 actor 0, HIL port 18800) does not respond: pal could not open its HIL card "
        "in 10 s after its model's start (pal printed why; did quarc_run start the model?)")
    assert 10.0 <= world.NOW[0] <= 11.0 + 1e-9
    names = _names(world)
    assert "write" not in names  # no car was opened, none is driven
    assert names[-4:] == ["terminate_real_time_model", "terminate_real_time_model",
                          "destroy_all_spawned_actors", "close"]


def test_a_car_that_does_not_move_under_throttle_stops_within_the_bound(quanser):
    from hil_bridge.qlabs import CarNotRespondingError

    world, _, _ = quanser
    world.UNREACHED_ACTORS.add(0)  # its model serves pal, but moves nothing in QLabs
    with pytest.raises(CarNotRespondingError, match=r"^ego \(QCar 2 actor 0, HIL port 18800\) "
                       r"does not respond: its odometry moved less than 1 mm in 2 s of "
                       r"throttle >= 0.01 "):
        _run(world, "2A")
    # stopped after 2 s of throttle >= 0.01 at 100 Hz: 200 such commands, not one more
    ego = [c[1] for c in world.CALLS if c[0] == "write"][0::2]  # the cars write in turn
    assert sum(u >= 0.01 for u in ego) == 200
    # then the trial's shutdown: both cars zeroed and closed, the models stopped, the actors gone
    assert _shutdown_tail(world) == ["write", "write", "terminate"] * 2 + [
        "terminate_real_time_model", "terminate_real_time_model", "destroy_all_spawned_actors",
        "close"]


def test_a_healthy_car_is_not_stopped_by_the_check(quanser):
    # the simulated QCar 2 answers at once: the bound is far from what a responding car shows
    from gt_plugin.stages.qlabs import run_case_on_qlabs
    from hil_bridge.qlabs import QLabsScene, ResponseChecks

    world, _, _ = quanser
    tight = ResponseChecks(bound_s=0.1)
    r = run_case_on_qlabs(CASES["2A"], 0, HilParams(), "paper", QLabsScene(),
                          clock=lambda: world.NOW[0], sleep=world.advance, checks=tight)
    assert r.metrics.outcome == "ego_first"


def test_a_scripted_obstacle_qlabs_does_not_move_stops_the_run(quanser):
    from hil_bridge.qlabs import CarNotRespondingError

    world, _, _ = quanser
    world.UNREACHED_ACTORS.add(1)
    with pytest.raises(CarNotRespondingError, match=r"^obstacle \(QCar 2 actor 1, no model, "
                       r"speed commands\) does not respond: QLabs moved it less than 1 mm in "
                       r"0.5 s of speed commands >= 0.01 m/s$"):
        _run(world, "4A")
    # 0.4 m/s sent at 100 Hz: 50 commands before the stop
    assert [c[2] for c in world.CALLS if c[0] == "set_velocity_and_request_state"].count(
        pytest.approx(0.4)) == 50
    names = _names(world)
    assert names[-3:] == ["terminate_real_time_model", "destroy_all_spawned_actors", "close"]
    assert world.CALLS[-4][:3] == ("set_velocity_and_request_state", 1, 0.0)  # stopped first


def test_a_car_that_does_not_move_is_one_line_and_exit_2_from_the_command(quanser, capsys):
    from gt_plugin import run_qlabs

    world, _, _ = quanser
    world.WALL[0] = True  # the command runs in real time: the stand-ins follow the wall clock
    world.UNREACHED_ACTORS.add(0)
    assert run_qlabs.main(["--case", "2A"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith(
        "error: ego (QCar 2 actor 0, HIL port 18800) does not respond: its odometry moved less "
        "than 1 mm in 2 s of throttle")
    assert _shutdown_tail(world)[-4:] == ["terminate_real_time_model",
                                          "terminate_real_time_model",
                                          "destroy_all_spawned_actors", "close"]


@pytest.mark.parametrize("case_id,actor", [(c, 0) for c in CASES] + [
    (c, 1) for c, case in CASES.items()
    if not build_controller(case.obstacle, case.params).is_game])
def test_in_every_case_of_the_matrix_a_car_qlabs_does_not_move_is_found(quanser, case_id, actor):
    # the bounds fit every case: the ego (a game car in all of them), and each scripted obstacle,
    # the fast-then-brake ones of 4C-4E moving for about 1 s in all
    from hil_bridge.qlabs import CarNotRespondingError

    world, _, _ = quanser
    world.UNREACHED_ACTORS.add(actor)
    with pytest.raises(CarNotRespondingError, match=f"actor {actor},"):
        _run(world, case_id)


# ---- Quanser's software missing or not listening ----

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

    world, _, _ = quanser
    with pytest.raises(QLabsUnavailableError, match="QLabs is not listening on elsewhere:18000"):
        run_case_on_qlabs(CASES["2A"], 0, HilParams(), "paper", QLabsScene("elsewhere"),
                          clock=lambda: world.NOW[0], sleep=world.advance)


def test_without_the_model_in_rtmodels_dir_is_one_clear_error(quanser):
    from hil_bridge.qlabs import QLabsUnavailableError

    world, _, rt_models = quanser
    for f in (rt_models / "QCar2").iterdir():
        f.unlink()
    with pytest.raises(QLabsUnavailableError, match=r"there is no .*QCar2_Workspace_studio\.rt-\*"):
        _run(world, "2A")
    assert _names(world)[-2:] == ["destroy_all_spawned_actors", "close"]


def test_the_run_command_with_the_standins_in_real_time(tmp_path):
    root = tmp_path / "quanser"
    shutil.copytree(STANDINS, root)
    trace = tmp_path / "trace.csv"
    env = {**os.environ, "PYTHONPATH": f"{root}:{ROOT}",
           "RTMODELS_DIR": str(stand_in_rt_models(tmp_path / "rt"))}
    r = subprocess.run([sys.executable, "-m", "gt_plugin.run_qlabs", "--case", "4A", "--trace",
                        str(trace)], capture_output=True, text=True, cwd=ROOT, timeout=300,
                       env=env, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stderr
    # the result is the last line (pal prints its own lines before it, as Quanser's does)
    assert r.stdout.splitlines()[-1].startswith("qlabs: case 4A, policy paper: obstacle_first ")
    assert trace.read_text().splitlines()[0] == ",".join(__import__(
        "gt_plugin.measure.trace", fromlist=["TRACE_COLUMNS"]).TRACE_COLUMNS)
