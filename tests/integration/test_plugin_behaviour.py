"""The plugin in real libsumo, headless: the demo, the paper's orders, a second network."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

from gt_plugin.sumo.netgeom import NetLanes, place_pair
from tests.integration.helpers import (CONSTANT_TYPE, GAME_TYPE, ROOT, SHIPPED_CFG, SHIPPED_NET,
                                       by_vehicle, game_vehicle, run_cli, write_case)

SCALE = 10.0  # SUMO metres per controller metre


def test_shipped_demo_runs_and_reports(tmp_path):
    out = tmp_path / "runs.csv"
    trace = tmp_path / "trace.csv"
    r = run_cli(SHIPPED_CFG, "--trace", str(trace), output=out)
    assert r.code == 0, r.stderr
    rows = by_vehicle(r.rows)
    assert set(rows) == {"gt_leader", "gt_follower"}
    for row in rows.values():
        assert row["collision"] == "0"
        assert int(row["decisions"]) > 100
        assert float(row["decision_p95_us"]) > 0
    assert rows["gt_leader"]["crossed_first"] == "gt_leader"
    assert "gt_leader" in r.stdout and "crossed_first" in r.stdout
    lines = trace.read_text().splitlines()
    assert lines[0] == "time_s,vehicle,controlled,distance_m,speed_mps,accel_mps2,decision_us"
    assert any(",bg_constant,0," in ln for ln in lines)


def _pair(tmp_path: Path, net: Path, a_edges: str, b_edges: str, a: tuple, b: tuple,
          types: tuple[str, ...] = (GAME_TYPE,), obstacle_xml: str | None = None) -> Path:
    place = place_pair(NetLanes(net), a_edges.split(), b_edges.split(), 10.0, 10.0, 4.0, 4.0)
    vehicles = [game_vehicle("ego", a_edges, place.depart_pos_a_m, *a)]
    if obstacle_xml is None:
        vehicles.append(game_vehicle("other", b_edges, place.depart_pos_b_m, *b))
    else:
        vehicles.append(obstacle_xml.format(pos=place.depart_pos_b_m, edges=b_edges))
    return write_case(tmp_path, net, vehicles, types)


def test_leader_follower_cross_in_the_paper_order(tmp_path):
    cfg = _pair(tmp_path, SHIPPED_NET, "W2C C2E", "S2C C2N", ("stackelberg", "leader"),
                ("stackelberg", "follower"))
    r = run_cli(cfg, output=tmp_path / "o.csv")
    assert r.code == 0, r.stderr
    rows = by_vehicle(r.rows)
    assert rows["ego"]["crossed_first"] == rows["other"]["crossed_first"] == "ego"
    assert rows["ego"]["collision"] == rows["other"]["collision"] == "0"
    assert float(rows["ego"]["clear_time_s"]) < float(rows["other"]["clear_time_s"])


def test_constant_speed_background_obstacle_makes_a_nash_ego_yield(tmp_path):
    obstacle = ('<vehicle id="obstacle" type="constant" depart="0" departPos="{pos:.3f}" '
                'departSpeed="4" insertionChecks="none"><route edges="{edges}"/></vehicle>')
    cfg = _pair(tmp_path, SHIPPED_NET, "W2C C2E", "S2C C2N", ("nash",), (),
                types=(GAME_TYPE, CONSTANT_TYPE), obstacle_xml=obstacle)
    trace = tmp_path / "t.csv"
    r = run_cli(cfg, "--trace", str(trace), output=tmp_path / "o.csv")
    assert r.code == 0, r.stderr
    (row,) = r.rows
    assert row["vehicle"] == "ego" and row["crossed_first"] == "obstacle"
    assert row["collision"] == "0"
    # SUMO drove the obstacle at its constant speed through the junction (it ignored the ego)
    speeds = {float(ln.split(",")[4]) for ln in trace.read_text().splitlines()[1:]
              if ",obstacle," in ln}
    assert speeds == {0.4}


def _netconvert() -> str:
    import os

    import sumo

    return os.path.join(sumo.SUMO_HOME, "bin", "netconvert")


def netconvert(nodes: Path, edges: Path, net: Path) -> None:
    """Build a network with the wheel's netconvert, our ids and centre kept, no U-turns."""
    env = {"SUMO_HOME": str(Path(_netconvert()).parents[1])}
    subprocess.run([_netconvert(), "-n", str(nodes), "-e", str(edges), "-o", str(net),
                    "--offset.disable-normalization", "true", "--no-turnarounds", "true",
                    "--no-warnings", "true"], check=True, capture_output=True, env=env)


def build_oblique_net(folder: Path, angle_deg: float, arm_m: float) -> Path:
    """Two straight roads crossing at ``angle_deg`` with arms of ``arm_m``, not the shipped net."""
    a = math.radians(angle_deg)
    nodes = folder / "oblique.nod.xml"
    nodes.write_text(f"""<nodes>
    <node id="C" x="0" y="0" type="priority" radius="1.0"/>
    <node id="A" x="{-arm_m}" y="0" type="dead_end"/>
    <node id="B" x="{arm_m}" y="0" type="dead_end"/>
    <node id="P" x="{-arm_m * math.cos(a):.3f}" y="{-arm_m * math.sin(a):.3f}" type="dead_end"/>
    <node id="Q" x="{arm_m * math.cos(a):.3f}" y="{arm_m * math.sin(a):.3f}" type="dead_end"/>
</nodes>""")
    edges = folder / "oblique.edg.xml"
    edges.write_text("""<edges>
    <edge id="A2C" from="A" to="C" numLanes="1" speed="13.89" priority="2"/>
    <edge id="C2B" from="C" to="B" numLanes="1" speed="13.89" priority="2"/>
    <edge id="P2C" from="P" to="C" numLanes="1" speed="13.89" priority="1"/>
    <edge id="C2Q" from="C" to="Q" numLanes="1" speed="13.89" priority="1"/>
</edges>""")
    net = folder / "oblique.net.xml"
    netconvert(nodes, edges, net)
    return net


def test_second_network_at_60_degrees_behaves_like_the_first(tmp_path):
    net = build_oblique_net(tmp_path, 60.0, 60.0)
    lanes = NetLanes(net)
    place = place_pair(lanes, ["A2C", "C2B"], ["P2C", "C2Q"], 10.0, 10.0, 4.0, 4.0)
    assert place.conflict.angle_rad == pytest.approx(math.radians(60.0), abs=0.02)
    cfg = _pair(tmp_path, net, "A2C C2B", "P2C C2Q", ("stackelberg", "leader"),
                ("stackelberg", "follower"))
    r = run_cli(cfg, output=tmp_path / "o.csv")
    assert r.code == 0, r.stderr
    rows = by_vehicle(r.rows)
    assert rows["ego"]["crossed_first"] == "ego" and rows["other"]["crossed_first"] == "ego"
    assert rows["ego"]["collision"] == rows["other"]["collision"] == "0"
    # and the symmetric Nash pair deadlocks there too, as on the shipped network
    (tmp_path / "n").mkdir()
    cfg_n = _pair(tmp_path / "n", net, "A2C C2B", "P2C C2Q", ("nash",), ("nash",))
    rn = run_cli(cfg_n, output=tmp_path / "n" / "o.csv")
    assert rn.code == 0, rn.stderr
    assert {row["crossed_first"] for row in rn.rows} == {"none"}
    assert {row["collision"] for row in rn.rows} == {"0"}


@pytest.mark.parametrize("example, first", [("constant", "constant_speed"),
                                            ("obstacles", "ego")])
def test_shipped_pure_xml_obstacle_examples(tmp_path, example, first):
    """Constant speed (4A): the Nash ego yields. Fast-then-brake to a stop (4C): it goes after."""
    cfg = SHIPPED_NET.parent / "examples" / f"{example}.sumocfg"
    r = run_cli(cfg, output=tmp_path / "o.csv")
    assert r.code == 0, r.stderr
    (row,) = r.rows
    assert row["crossed_first"] == first and row["collision"] == "0"


def test_two_lane_network_with_lane_changing_background_traffic(tmp_path):
    """Background cars that must change lanes (no link from their lane) do not stop the run."""
    nodes = tmp_path / "two.nod.xml"
    nodes.write_text("""<nodes>
    <node id="C" x="0" y="0" type="priority" radius="1.0"/>
    <node id="W" x="-100" y="0" type="dead_end"/><node id="E" x="100" y="0" type="dead_end"/>
    <node id="S" x="0" y="-100" type="dead_end"/><node id="N" x="0" y="100" type="dead_end"/>
</nodes>""")
    edges = tmp_path / "two.edg.xml"
    edges.write_text("""<edges>
    <edge id="W2C" from="W" to="C" numLanes="2" speed="13.89"/>
    <edge id="C2E" from="C" to="E" numLanes="2" speed="13.89"/>
    <edge id="S2C" from="S" to="C" numLanes="2" speed="13.89"/>
    <edge id="C2N" from="C" to="N" numLanes="2" speed="13.89"/>
    <edge id="C2W" from="C" to="W" numLanes="2" speed="13.89"/>
</edges>""")
    net = tmp_path / "two.net.xml"
    netconvert(nodes, edges, net)
    place = place_pair(NetLanes(net), ["W2C", "C2E"], ["S2C", "C2N"], 10.0, 10.0, 4.0, 4.0)
    vehicles = [game_vehicle("ego", "W2C C2E", place.depart_pos_a_m, "nash"),
                game_vehicle("other", "S2C C2N", place.depart_pos_b_m, "nash")]
    # left-turners starting on the right-hand lane 0, which only leads straight on or right
    for k in range(4):
        vehicles.append(f'<vehicle id="bg{k}" depart="{k}" departLane="0" departSpeed="max">'
                        '<route edges="S2C C2W"/></vehicle>')
    cfg = write_case(tmp_path, net, vehicles, types=(GAME_TYPE,), end=25)
    r = run_cli(cfg, output=tmp_path / "o.csv")
    assert r.code == 0, r.stderr
    assert {row["vehicle"] for row in r.rows} == {"ego", "other"}
    hil = subprocess.run([sys.executable, "-m", "hil_bridge.run", str(cfg), "--end", "15"],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert hil.returncode == 0, hil.stderr
