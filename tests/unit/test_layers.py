"""Dependencies run one way: game core, control, geometry and specs, measurement, stages, commands.

Read from the source (every import statement, lazy and type-checking ones included), so a wrong
import fails here before it shows anywhere else.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

def readme_layers() -> dict[str, int]:
    """Module prefix -> layer, in the README's order ("Where things live"): each line of its list
    that starts at the margin names one layer's modules before its description; ``gt_plugin/*.py``
    is every top-level module of gt_plugin not named on an earlier line, and analysis, which
    reads result files, comes last."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("Layers, each importing only those above it in this list")
    block = text[text.index("```", start) + 3:]
    block = block[:block.index("```")]
    layers: dict[str, int] = {}
    n = 0
    for line in block.splitlines():
        if not line or line[0].isspace():
            continue
        head = re.split(r"\s{2,}", line.strip())[0]
        paths = [p.strip() for p in head.split(",") if p.strip().startswith("gt_plugin/")]
        if not paths:
            continue
        for p in paths:
            if p == "gt_plugin/*.py":
                for f in sorted((ROOT / "gt_plugin").glob("*.py")):
                    name = f"gt_plugin.{f.stem}"
                    if f.stem != "__init__" and name not in layers:
                        layers[name] = n
            else:
                layers[p.removesuffix("/").removesuffix(".py").replace("/", ".")] = n
        n += 1
    layers["gt_plugin"] = 0  # the package itself: it imports nothing
    layers["analysis"] = n
    return layers


# module prefix -> layer; the longest matching prefix wins
LAYERS = readme_layers()
# the README's order, as this test holds it (a change to one is a change to the other)
ORDER = ["gt_plugin.game", "gt_plugin.control", "gt_plugin.geometry", "gt_plugin.specs",
         "gt_plugin.perception", "gt_plugin.measure", "gt_plugin.sumo", "gt_plugin.stages",
         "gt_plugin.run", "analysis"]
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
                                          if _layer(m) is not None
                                          and _layer(m) <= LAYERS["gt_plugin.perception"]))
def test_the_pure_layers_import_no_simulator_no_qcar_and_no_pandas(module):
    for name in _imports(MODULES[module], module):
        top = name.split(".")[0]
        assert top not in SIMULATOR + ("hil_bridge", "pandas", "matplotlib"), \
            f"{module} imports {name}"


def test_the_layers_are_the_readmes_in_its_order():
    assert [LAYERS[m] for m in ORDER] == list(range(len(ORDER)))
    assert LAYERS["gt_plugin.scenario"] == LAYERS["gt_plugin.paramsets"] == \
        LAYERS["gt_plugin.specs"] == LAYERS["gt_plugin.data"]
    assert LAYERS["gt_plugin.batch"] == LAYERS["gt_plugin.cli"] == LAYERS["gt_plugin.run"]


def test_a_wrong_way_import_of_neighbouring_layers_fails():
    """The coarser table let these through: a port-to-SUMO module importing a stage, geometry
    importing the vehicle specs."""
    for low, high in (("gt_plugin.sumo.loop", "gt_plugin.stages.ideal"),
                      ("gt_plugin.geometry.paths", "gt_plugin.specs"),
                      ("gt_plugin.measure.fleet", "gt_plugin.sumo.world"),
                      ("gt_plugin.perception.views", "gt_plugin.measure.listener")):
        assert _layer(high) > _layer(low), (low, high)


def test_only_the_view_builder_builds_views_and_encounters():
    """One perception: every EgoView and Encounter of the code base comes from
    gt_plugin.perception.views (tests aside)."""
    for module, path in MODULES.items():
        if module == "gt_plugin.perception.views":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call):
                f = node.func
                name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(
                    f, ast.Attribute) else ""
                assert name not in ("EgoView", "Encounter"), \
                    f"{module}:{node.lineno} builds an {name}"
