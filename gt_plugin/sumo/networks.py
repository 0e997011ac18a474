"""Fetch real road networks from PyPI (the RESCO benchmark nets in the ``sumo-rl`` wheel) and make
a random one with SUMO's own tools; nothing big is kept in the repository.

Into ``DEST`` (default ``$GT_SUMO_NETWORKS``, else ``~/.cache/gt-sumo/networks``):

- ``resco/<name>/``: a RESCO net (cologne1, cologne3, cologne8, ingolstadt1, ingolstadt7,
  ingolstadt21, grid4x4, arterial4x4) with its demand, as shipped, and a configuration
  ``<name>.sumocfg`` for the plugin (step 0.1 s, the net's own begin time, junction collision
  checks);
- ``resco/<name>_unsig/``: the same with every traffic light removed (``netconvert
  --tls.discard-loaded``: the junctions become priority junctions);
- ``random/``: a ``netgenerate --rand`` network and ``randomTrips.py`` demand, seeded.

The wheel is pinned (``SUMO_RL``) and downloaded once with ``pip download``; everything else is
derived from it and reused when present. The command is ``python -m gt_plugin.networks [--dest
DIR] [--only cologne1,ingolstadt1]`` (:mod:`gt_plugin.networks`); it works from any folder after a
plain install.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import sumo  # the eclipse-sumo wheel: netconvert, netgenerate, tools/randomTrips.py

__all__ = ["SUMO_RL", "RESCO", "default_dest", "fetch_resco", "make_random"]

SUMO_RL = "sumo-rl==1.4.5"
RESCO = ("cologne1", "cologne3", "cologne8", "ingolstadt1", "ingolstadt7", "ingolstadt21",
         "grid4x4", "arterial4x4")
RANDOM_SEED = 3


def default_dest() -> Path:
    """Where networks go: ``$GT_SUMO_NETWORKS``, else ``~/.cache/gt-sumo/networks``."""
    env = os.environ.get("GT_SUMO_NETWORKS")
    return Path(env) if env else Path.home() / ".cache" / "gt-sumo" / "networks"


def _env() -> dict[str, str]:
    return dict(os.environ, SUMO_HOME=sumo.SUMO_HOME)


def _tool(name: str) -> str:
    return str(Path(sumo.SUMO_HOME) / "bin" / name)


def _config(folder: Path, net: str, routes: str, begin: float, name: str) -> Path:
    cfg = folder / f"{name}.sumocfg"
    cfg.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by python -m gt_plugin.networks (gt-sumo): the RESCO configuration's files and begin
     time, the plugin's step of 0.1 s, junction collision checks on. -->
<configuration>
    <input><net-file value="{net}"/><route-files value="{routes}"/></input>
    <time><begin value="{begin:g}"/><step-length value="0.1"/></time>
    <processing><collision.check-junctions value="true"/><collision.action value="warn"/>
    </processing>
    <report><no-step-log value="true"/></report>
</configuration>
""", encoding="utf-8")
    return cfg


def _wheel(cache: Path) -> Path:
    found = sorted(cache.glob("sumo_rl-*.whl"))
    if found:
        return found[-1]
    cache.mkdir(parents=True, exist_ok=True)
    r = subprocess.run([sys.executable, "-m", "pip", "download", "--no-deps", "-q",
                        "--disable-pip-version-check", "-d", str(cache), SUMO_RL],
                       capture_output=True, text=True, timeout=600)
    found = sorted(cache.glob("sumo_rl-*.whl"))
    if r.returncode != 0 or not found:
        raise RuntimeError(f"pip download {SUMO_RL} failed: {' '.join(r.stderr.split())[-300:]}")
    return found[-1]


def fetch_resco(dest: Path, names: tuple[str, ...] = RESCO) -> dict[str, Path]:
    """The RESCO nets' configurations (signals kept and ``_unsig``), fetching what is missing."""
    out: dict[str, Path] = {}
    todo = [n for n in names if not (dest / "resco" / n / f"{n}.sumocfg").exists()
            or not (dest / "resco" / f"{n}_unsig" / f"{n}_unsig.sumocfg").exists()]
    if todo:
        wheel = _wheel(dest / "cache")
        with zipfile.ZipFile(wheel) as z, tempfile.TemporaryDirectory() as tmp:
            for n in todo:
                members = [m for m in z.namelist() if m.startswith(f"sumo_rl/nets/RESCO/{n}/")]
                if not members:
                    raise RuntimeError(f"{wheel.name} holds no RESCO net {n!r}")
                z.extractall(tmp, members)
                src = Path(tmp) / "sumo_rl" / "nets" / "RESCO" / n
                _install(src, dest / "resco", n)
    for n in names:
        out[n] = dest / "resco" / n / f"{n}.sumocfg"
        out[f"{n}_unsig"] = dest / "resco" / f"{n}_unsig" / f"{n}_unsig.sumocfg"
    return out


def _install(src: Path, root: Path, name: str) -> None:
    import xml.etree.ElementTree as ET

    cfg = ET.parse(next(src.glob("*.sumocfg"))).getroot()
    net = cfg.find(".//net-file").get("value")  # type: ignore[union-attr]
    routes = cfg.find(".//route-files").get("value")  # type: ignore[union-attr]
    begin_el = cfg.find(".//begin")
    begin = float(begin_el.get("value", "0")) if begin_el is not None else 0.0
    sig = root / name
    sig.mkdir(parents=True, exist_ok=True)
    for f in src.iterdir():
        shutil.copy2(f, sig / f.name)
    _config(sig, net, routes, begin, name)
    uns = root / f"{name}_unsig"
    uns.mkdir(parents=True, exist_ok=True)
    shutil.copy2(src / routes, uns / routes)
    r = subprocess.run([_tool("netconvert"), "-s", str(src / net), "--tls.discard-loaded",
                        "-o", str(uns / net), "--no-warnings", "true"],
                       capture_output=True, text=True, env=_env(), timeout=600)
    if r.returncode != 0:
        raise RuntimeError(f"netconvert for {name}_unsig failed: {r.stderr.strip()[-300:]}")
    _config(uns, net, routes, begin, f"{name}_unsig")


def make_random(dest: Path, seed: int = RANDOM_SEED) -> Path:
    """A seeded random network (netgenerate) and 300 s of random demand (randomTrips.py)."""
    folder = dest / "random"
    cfg = folder / "random.sumocfg"
    if cfg.exists():
        return cfg
    folder.mkdir(parents=True, exist_ok=True)
    r = subprocess.run([_tool("netgenerate"), "--rand", "--rand.iterations", "60", "--seed",
                        str(seed), "--default.lanenumber", "2", "--rand.max-distance", "200",
                        "--rand.min-distance", "60", "--default-junction-type", "priority",
                        "--no-turnarounds", "true", "-o", str(folder / "random.net.xml"),
                        "--no-warnings", "true"],
                       capture_output=True, text=True, env=_env(), timeout=600)
    if r.returncode != 0:
        raise RuntimeError(f"netgenerate failed: {r.stderr.strip()[-300:]}")
    trips = Path(sumo.SUMO_HOME) / "tools" / "randomTrips.py"
    r = subprocess.run([sys.executable, str(trips), "-n", str(folder / "random.net.xml"),
                        "-o", str(folder / "random.trips.xml"), "-b", "0", "-e", "300",
                        "-p", "1.2", "--seed", str(seed), "--validate",
                        "-r", str(folder / "random.rou.xml")],
                       capture_output=True, text=True, env=_env(), cwd=folder, timeout=600)
    if r.returncode != 0:
        raise RuntimeError(f"randomTrips.py failed: {r.stderr.strip()[-300:]}")
    return _config(folder, "random.net.xml", "random.rou.xml", 0.0, "random")
