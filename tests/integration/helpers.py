"""Build real SUMO inputs in a temporary folder and run the plugin's CLI on them."""

from __future__ import annotations

import csv
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SHIPPED_NET = ROOT / "sumo_net" / "cross.net.xml"
SHIPPED_CFG = ROOT / "sumo_net" / "net.sumocfg"

GAME_TYPE = ('<vType id="game" length="4" width="2" minGap="1" accel="10" decel="10" '
             'emergencyDecel="10" maxSpeed="8" sigma="0"/>')
CONSTANT_TYPE = ('<vType id="constant" length="4" width="2" minGap="1" accel="2.6" decel="4.5" '
                 'maxSpeed="4" speedFactor="1" sigma="0" jmIgnoreFoeProb="1" '
                 'jmIgnoreFoeSpeed="100" jmIgnoreJunctionFoeProb="1"/>')


@dataclass
class Result:
    code: int
    stdout: str
    stderr: str
    rows: list[dict[str, str]]


def game_vehicle(vid: str, edges: str, pos: float, controller: str, role: str | None = None,
                 extra: str = "", speed: float = 0.0) -> str:
    params = f'<param key="gt.controller" value="{controller}"/>'
    if role:
        params += f'<param key="gt.role" value="{role}"/>'
    return (f'<vehicle id="{vid}" type="game" depart="0" departPos="{pos:.3f}" '
            f'departSpeed="{speed}" insertionChecks="none"><route edges="{edges}"/>'
            f'{params}{extra}</vehicle>')


def write_case(folder: Path, net: Path, vehicles: list[str], types: tuple[str, ...] = (GAME_TYPE,),
               step: float = 0.1, end: float = 30.0, name: str = "case") -> Path:
    """A route file and a .sumocfg (teleports off, junction collisions on) in ``folder``."""
    routes = folder / f"{name}.rou.xml"
    body = "\n    ".join(list(types) + vehicles)
    routes.write_text(f'<?xml version="1.0"?>\n<routes>\n    {body}\n</routes>\n')
    cfg = folder / f"{name}.sumocfg"
    cfg.write_text(f"""<?xml version="1.0"?>
<configuration>
    <input><net-file value="{net}"/><route-files value="{routes.name}"/></input>
    <time><begin value="0"/><end value="{end}"/><step-length value="{step}"/></time>
    <processing><time-to-teleport value="-1"/><collision.check-junctions value="true"/>
        <collision.action value="warn"/></processing>
</configuration>
""")
    return cfg


def run_cli(cfg: Path | str, *args: str, output: Path | None = None) -> Result:
    cmd = [sys.executable, "-m", "gt_plugin.run", str(cfg), *args]
    if output is not None:
        cmd[4:4] = ["--output", str(output)]
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=300)
    rows: list[dict[str, str]] = []
    if output is not None and output.exists():
        with open(output, newline="") as f:
            rows = list(csv.DictReader(f))
    return Result(p.returncode, p.stdout, p.stderr, rows)


def by_vehicle(rows: list[dict[str, str]]) -> dict[str, dict[str, str]]:
    return {r["vehicle"]: r for r in rows}
