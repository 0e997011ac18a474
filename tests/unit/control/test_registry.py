"""Controllers by name: one table for scenario files, ``gt.*`` keys and every stage."""

from __future__ import annotations

import pytest

from gt_plugin.control import (CONTROLLER_NAMES, CONTROLLERS, GAME_CONTROLLER_NAMES,
                               ControllerConfig, UnknownControllerError, build_controller,
                               controller_kind)
from gt_plugin.game import GameParams
from gt_plugin.scenario import ScenarioError, load_cases
from gt_plugin.specs import SpecError, parse_spec

P = GameParams()


def _config(name: str) -> ControllerConfig:
    kind = CONTROLLERS[name]
    role = kind.roles[0] if kind.roles else None
    return ControllerConfig(P, role, tuple((o, 1.0) for o in kind.options))


@pytest.mark.parametrize("name", CONTROLLER_NAMES)
def test_every_entry_builds_a_controller_with_its_name(name):
    ctrl = build_controller(name, _config(name))
    assert ctrl.name == name and ctrl.is_game == CONTROLLERS[name].is_game


def test_the_table_cannot_be_changed_at_run_time():
    with pytest.raises(TypeError):
        CONTROLLERS["mine"] = CONTROLLERS["nash"]  # type: ignore[index]


def test_unknown_names_list_the_known_ones():
    with pytest.raises(UnknownControllerError, match="'nashh' is not one of nash, stackelberg"):
        controller_kind("nashh")
    with pytest.raises(UnknownControllerError, match="is not one of nash, stackelberg$"):
        controller_kind("constant_speed", game_only=True)


@pytest.mark.parametrize("name", CONTROLLER_NAMES)
def test_scenario_files_accept_exactly_the_table(tmp_path, name):
    kind = CONTROLLERS[name]
    fields = [f'controller = "{name}"', "distance_m = 1.0"]
    if kind.roles:
        fields.append(f'role = "{kind.roles[0]}"')
    fields += [f"{o} = 0.5" for o in kind.options]
    path = tmp_path / "s.toml"
    path.write_text(f"""[[case]]
id = "X"
expected_outcome = "deadlock"
duration_s = 1.0
ego = {{ {", ".join(fields)} }}
obstacle = {{ controller = "nash", distance_m = 1.0 }}
""")
    (case,) = load_cases(path)
    assert case.ego.controller == name
    path.write_text(path.read_text().replace(f'"{name}"', '"unheard_of"', 1))
    with pytest.raises(ScenarioError, match="key 'controller'"):
        load_cases(path)


@pytest.mark.parametrize("name", GAME_CONTROLLER_NAMES)
def test_gt_keys_accept_the_game_controllers_of_the_table(name):
    kind = CONTROLLERS[name]
    values = {"gt.controller": name, "gt.role": kind.roles[0] if kind.roles else ""}
    spec = parse_spec(lambda k: values.get(k, ""), "vehicle 'v'", P)
    assert spec is not None and spec.build().name == name
    values["gt.controller"] = "constant_speed"  # scripted: not a game vehicle's controller
    with pytest.raises(SpecError, match="vehicle 'v': gt.controller 'constant_speed'"):
        parse_spec(lambda k: values.get(k, ""), "vehicle 'v'", P)
