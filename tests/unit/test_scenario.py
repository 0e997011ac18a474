from pathlib import Path

import pytest

from gt_plugin.scenario import ScenarioError, load_cases

ROOT = Path(__file__).resolve().parents[2]

GOOD = """
[defaults]
duration_s = 5.0
[[case]]
id = "X"
expected_outcome = "deadlock"
ego = { controller = "nash", distance_m = 1.0 }
obstacle = { controller = "stackelberg", role = "leader", distance_m = 1.0, params = { beta = 20.0 } }
"""


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "s.toml"
    p.write_text(text)
    return p


def test_shipped_files_load():
    cases = load_cases(ROOT / "scenarios" / "paper_simulation.toml")
    assert [c.id for c in cases] == ["1A", "1B", "2A", "2B", "3", "4A", "4B", "4C", "4D"]


def test_good_file_with_overrides(tmp_path):
    (case,) = load_cases(write(tmp_path, GOOD))
    assert case.duration_s == 5.0 and case.obstacle.params == (("beta", 20.0),)


@pytest.mark.parametrize("old, new, needle", [
    ('controller = "nash"', 'controller = "nashh"', "case 'X': ego: key 'controller'"),
    ('role = "leader"', 'role = "boss"', "obstacle: key 'role'"),
    ('beta = 20.0', 'beta = -1.0', "obstacle: key 'params': beta must be"),
    ('beta = 20.0', 'gamma = 1.0', "unknown parameter(s) gamma"),
    ('distance_m = 1.0 }', 'distance_m = "far" }', "key 'distance_m'"),
    ('expected_outcome = "deadlock"', 'expected_outcome = "win"', "key 'expected_outcome'"),
    ('id = "X"', 'id = "X"\ncolour = "red"', "unknown key(s) 'colour'"),
    ('duration_s = 5.0', 'duration_s = 0', "key 'duration_s'"),
])
def test_errors_name_file_case_and_key(tmp_path, old, new, needle):
    path = write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(ScenarioError) as err:
        load_cases(path)
    assert str(path) in str(err.value) and needle in str(err.value)


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(ScenarioError, match="no such scenario file"):
        load_cases(tmp_path / "absent.toml")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_cases(write(tmp_path, "[[case]\n"))
