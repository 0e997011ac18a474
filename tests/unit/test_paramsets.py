"""Parameter sets: the shipped ones, derivations, and one-line errors naming file and key."""

from __future__ import annotations

import pytest

from gt_plugin.game import GameParams
from gt_plugin.paramsets import PAPER, SHIPPED_SETS, ParamSetError, load_params, shipped_sets
from gt_plugin.specs import parse_spec


def test_shipped_sets_are_found_by_name():
    assert set(SHIPPED_SETS) <= set(shipped_sets())
    assert load_params("paper") == PAPER and PAPER.base == GameParams()


def test_full_scale_derives_from_the_world():
    fs = load_params("full-scale")
    assert fs.v_desired_from_world and fs.d_safe_margin_m is not None and fs.action_fractions
    assert fs.derives and not PAPER.derives
    assert fs.base.horizon_steps * fs.base.dt_s >= 3.0  # sees a junction at urban speed
    acts = fs.actions_for(2.6, 4.5, 1.0)
    assert acts[0] == -4.5 and acts[-1] == 2.6 and 0.0 in acts
    # through the gt.* parser: the vType's limits give the actions, gt.* still override
    spec = parse_spec(lambda k: {"gt.controller": "nash"}.get(k, ""), "v", fs, limits=(2.6, 4.5))
    assert spec.params.actions_mps2 == acts and spec.v_desired_from_world
    own = parse_spec(lambda k: {"gt.controller": "nash", "gt.v_desired_mps": "8",
                                "gt.actions_mps2": "-3,0,2"}.get(k, ""), "v", fs,
                     limits=(2.6, 4.5))
    assert own.params.actions_mps2 == (-3.0, 0.0, 2.0) and not own.v_desired_from_world


@pytest.mark.parametrize("text, needle", [
    ("[game]\nhorizon_steps = 0\n", "[game] horizon_steps: horizon_steps must be"),
    ("[game]\nbeta = -1\n", "[game] beta: beta must be"),
    ("[game]\ngamma = 1\n", "[game] gamma: not a GameParams field"),
    ("[games]\n", "unknown table(s) games"),
    ("[derive]\nv_desired = \"lane\"\n", "[derive] v_desired: 'lane' is not one of"),
    ("[derive]\nactions = \"vtype\"\naction_fractions = [0.5, -1]\n",
     "[derive] action_fractions: must be strictly ascending"),
    ("[derive]\nactions = \"vtype\"\naction_fractions = [-1, 1]\n", "hold 0"),
    ("[derive]\nd_safe_margin_m = 1\n", "only with d_safe = \"footprints\""),
    ("[derive]\nd_safe = \"footprints\"\nd_safe_margin_m = -1\n", "d_safe_margin_m: a finite"),
    ("[derive]\ncolour = 1\n", "[derive] colour: unknown key"),
    ("[game\n", "not valid TOML"),
])
def test_bad_files_name_the_file_and_the_key(tmp_path, text, needle):
    path = tmp_path / "mine.toml"
    path.write_text(text)
    with pytest.raises(ParamSetError) as err:
        load_params(path)
    assert str(path) in str(err.value) and needle in str(err.value)


def test_an_unknown_name_lists_the_shipped_sets():
    with pytest.raises(ParamSetError, match="not a shipped set .*full-scale.*paper"):
        load_params("fast")
