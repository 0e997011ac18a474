"""Dependencies run one way: game core, control, geometry and specs, measurement, stages, commands.

Read from the source (every import statement, lazy and type-checking ones included), so a wrong
import fails here before it shows anywhere else.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

# module prefix -> layer; the longest matching prefix wins
LAYERS = {
    "gt_plugin": 0,
    "gt_plugin.game": 0,
    "gt_plugin.control": 1,
    "gt_plugin.geometry": 2,
    "gt_plugin.specs": 2,
    "gt_plugin.scenario": 2,
    "gt_plugin.data": 2,
    "gt_plugin.measure": 3,
    "gt_plugin.sumo": 4,
    "gt_plugin.stages": 4,
    "gt_plugin.cli": 5,
    "gt_plugin.run": 5,
    "gt_plugin.run_hil": 5,
    "gt_plugin.run_qlabs": 5,
    "gt_plugin.batch": 5,
    "gt_plugin.jobs": 5,
    "gt_plugin.outputs": 5,
    "gt_plugin.paramsets": 2,
    "gt_plugin.traffic": 5,
    "analysis": 5,
}
SIMULATOR = ("libsumo", "traci", "sumolib", "sumo")


def _modules() -> dict[str, Path]:
    out = {}
    for pkg in ("gt_plugin", "hil_bridge", "analysis"):
        for f in sorted((ROOT / pkg).rglob("*.py")):
            parts = list(f.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = f
    return out


def _imports(path: Path, module: str) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolve against the importing package
                base = module.split(".")[:-node.level] if not path.name == "__init__.py" \
                    else module.split(".")[:len(module.split(".")) - node.level + 1]
                names.add(".".join(base + ([node.module] if node.module else [])))
            elif node.module:
                names.add(node.module)
    return names


def _layer(name: str) -> int | None:
    best = None
    for prefix, layer in LAYERS.items():
        if name == prefix or name.startswith(prefix + "."):
            if best is None or len(prefix) > len(best[0]):
                best = (prefix, layer)
    return None if best is None else best[1]


MODULES = _modules()


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m.startswith(("gt_plugin",
                                                                               "analysis"))))
def test_imports_point_down_the_layers(module):
    mine = _layer(module)
    assert mine is not None, f"{module} has no layer in LAYERS"
    for name in _imports(MODULES[module], module):
        other = _layer(name)
        if other is not None:
            assert other <= mine, f"{module} (layer {mine}) imports {name} (layer {other})"


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m.startswith("hil_bridge")))
def test_hil_bridge_knows_the_qcar_and_nothing_of_the_game_or_sumo(module):
    for name in _imports(MODULES[module], module):
        if module == "hil_bridge.run":  # the command line kept at this name: a forwarder
            assert name in ("gt_plugin.run_hil", "__future__"), name
            continue
        assert not name.startswith("gt_plugin"), f"{module} imports {name}"
        assert name.split(".")[0] not in SIMULATOR, f"{module} imports {name}"


def test_only_the_port_talks_to_libsumo_and_only_the_sumo_package_reads_its_files():
    for module, path in MODULES.items():
        for name in _imports(path, module):
            top = name.split(".")[0]
            if top in ("libsumo", "traci"):
                assert module == "gt_plugin.sumo.world", f"{module} imports {name}"
            if top in ("sumolib", "sumo"):
                assert module.startswith("gt_plugin.sumo."), f"{module} imports {name}"


@pytest.mark.parametrize("module", sorted(m for m in MODULES
                                          if _layer(m) is not None and _layer(m) <= 2))
def test_the_pure_layers_import_no_simulator_no_qcar_and_no_pandas(module):
    for name in _imports(MODULES[module], module):
        top = name.split(".")[0]
        assert top not in SIMULATOR + ("hil_bridge", "pandas", "matplotlib"), \
            f"{module} imports {name}"
