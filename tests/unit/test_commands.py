"""The command lines as a new user meets them: every default said in the help, the console
command's tasks, the package list of the wheel, the output conventions' pieces."""

from __future__ import annotations

import argparse
import importlib
import tomllib
from pathlib import Path

import pytest

from gt_plugin.cli import UserError, absolute_sumo_args, check_output_path
from gt_plugin.commands import COMMANDS
from gt_plugin.resultfile import PartialFile, Provenance, claim, partial_path

ROOT = Path(__file__).resolve().parents[2]
PARSERS = ["gt_plugin.run", "gt_plugin.batch", "gt_plugin.traffic", "gt_plugin.run_hil",
           "gt_plugin.run_qlabs", "gt_plugin.networks", "analysis.report"]


@pytest.mark.parametrize("module", PARSERS)
def test_every_option_with_a_default_says_it(module):
    ap: argparse.ArgumentParser = importlib.import_module(module)._parser()
    for action in ap._actions:
        if isinstance(action, (argparse._HelpAction, argparse._StoreTrueAction)):
            continue
        if action.default in (None, [], argparse.SUPPRESS):
            continue
        assert "default" in (action.help or ""), f"{module} {action.option_strings or action.dest}"


def test_the_console_commands_tasks_are_the_commands():
    assert list(COMMANDS) == ["run", "batch", "traffic", "hil", "qlabs", "report", "networks"]
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"gt-sumo": "gt_plugin.commands:main"}
    for name, (module, _) in COMMANDS.items():
        # the report is gt_plugin.analysis.report once installed, analysis.report in a checkout
        where = module if name != "report" else "analysis.report"
        assert callable(importlib.import_module(where).main), name


def test_the_wheel_lists_every_package_and_maps_the_top_level_folders_into_gt_plugin():
    tool = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    mapped = tool["package-dir"]
    assert mapped == {"gt_plugin.analysis": "analysis", "gt_plugin.sumo_net": "sumo_net",
                      "gt_plugin.scenarios": "scenarios"}
    on_disk = {".".join(p.parent.relative_to(ROOT).parts)
               for top in ("gt_plugin", "hil_bridge") for p in (ROOT / top).rglob("__init__.py")}
    on_disk |= set(mapped)
    assert sorted(tool["packages"]) == sorted(on_disk)
    assert all((ROOT / folder / "__init__.py").exists() for folder in mapped.values())


def test_sumo_file_options_are_made_absolute_and_nothing_else(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    got = absolute_sumo_args(["--fcd-output", "fcd.xml", "--seed", "3", "-a", "a.xml,b.xml",
                              "--error-log=e.txt", "--output-prefix", "run1_", "--no-step-log",
                              "true", "--route-files", "/abs/r.xml", "--step-length", "0.1"])
    assert got == ["--fcd-output", str(tmp_path / "fcd.xml"), "--seed", "3", "-a",
                   f"{tmp_path / 'a.xml'},{tmp_path / 'b.xml'}",
                   f"--error-log={tmp_path / 'e.txt'}",
                   "--output-prefix", "run1_", "--no-step-log", "true", "--route-files",
                   "/abs/r.xml", "--step-length", "0.1"]


def test_a_partial_file_takes_the_targets_place_only_when_committed(tmp_path):
    target = tmp_path / "r.csv"
    target.write_text("old\n")
    f = PartialFile(target)
    f.file.write("new\n")
    f.file.flush()
    assert target.read_text() == "old\n" and partial_path(target).read_text() == "new\n"
    f.commit()
    assert target.read_text() == "new\n" and not partial_path(target).exists()
    g = PartialFile(target)  # abandoned before writing anything: nothing is left behind
    g.abandon()
    assert not partial_path(target).exists() and target.read_text() == "new\n"
    partial_path(target).write_text("a,b\n1,2\n3,")  # an interrupted writer's half row
    h = PartialFile(target, keep=(partial_path(target), len("a,b\n1,2\n")))
    h.file.write("3,4\n")
    h.commit()
    assert target.read_text() == "a,b\n1,2\n3,4\n"


def test_claim_refuses_what_exists_and_names_what_to_give(tmp_path):
    target = tmp_path / "r.csv"
    claim(target, "--output", overwrite=False)  # nothing there: fine, and nothing made
    assert list(tmp_path.iterdir()) == []
    target.write_text("x")
    with pytest.raises(UserError, match="--output .*r.csv: exists; give --overwrite"):
        claim(target, "--output", overwrite=False)
    with pytest.raises(UserError, match="--resume continues it, --overwrite replaces it"):
        claim(target, "--output", overwrite=False, resume=False)
    claim(target, "--output", overwrite=True)
    claim(target, "--output", overwrite=False, resume=True)
    with pytest.raises(UserError, match="give one"):
        claim(target, "--output", overwrite=True, resume=True)
    target.unlink()
    partial_path(target).write_text("x")
    with pytest.raises(UserError, match="r.csv.partial; --resume continues it"):
        claim(target, "--output", overwrite=False, resume=False)
    claim(target, "--output", overwrite=False)  # a command without --resume starts again


def test_a_folder_to_make_is_checked_at_its_nearest_existing_parent(tmp_path):
    check_output_path(tmp_path / "a" / "b", "--out", folder=True, parents=True)
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "file").write_text("x")
    with pytest.raises(UserError, match="is not a folder"):
        check_output_path(tmp_path / "file" / "b", "--out", folder=True, parents=True)
    with pytest.raises(UserError, match="does not exist"):
        check_output_path(tmp_path / "a" / "b", "--traces", folder=True)


def test_provenance_names_the_first_difference():
    p = Provenance((("stage", "hil", "--stage"), ("batch_seed", "2", "--seed")))
    assert p.difference({"stage": "hil", "batch_seed": "2", "other": "x"}) is None
    assert p.difference({"stage": "ideal", "batch_seed": "1"}) == \
        "made with --stage ideal, not --stage hil (column stage)"
    assert p.difference({"stage": "hil"}) == \
        "made with --seed (none), not --seed 2 (column batch_seed)"
    assert p.difference({"stage": "hil", "batch_seed": ""}) == \
        "made with --seed '', not --seed 2 (column batch_seed)"
    assert p.row() == {"stage": "hil", "batch_seed": "2"} and p.columns == ("stage", "batch_seed")
