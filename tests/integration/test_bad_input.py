"""Every kind of bad input: one line on stderr naming the file / vehicle / key, exit 2, no traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.integration.helpers import (SHIPPED_NET, game_vehicle, run_cli,
                                       write_case)


def _assert_user_error(r, *needles: str) -> None:
    assert r.code == 2, (r.stdout, r.stderr)
    assert "Traceback" not in r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    for n in needles:
        assert n in lines[0], lines[0]


def _one_vehicle(tmp_path: Path, extra: str = "", controller: str = "nash",
                 role: str | None = None, **kw) -> Path:
    v = game_vehicle("v1", "W2C C2E", 93.6, controller, role, extra=extra)
    return write_case(tmp_path, SHIPPED_NET, [v], **kw)


def test_missing_config(tmp_path):
    _assert_user_error(run_cli(tmp_path / "nope.sumocfg"), "nope.sumocfg", "no such configuration")


def test_malformed_config(tmp_path):
    cfg = tmp_path / "bad.sumocfg"
    cfg.write_text("<configuration><input>")
    _assert_user_error(run_cli(cfg), "bad.sumocfg", "malformed XML")


def test_missing_net_file(tmp_path):
    cfg = _one_vehicle(tmp_path)
    cfg.write_text(cfg.read_text().replace(str(SHIPPED_NET), str(tmp_path / "gone.net.xml")))
    _assert_user_error(run_cli(cfg), "gone.net.xml", "does not exist")


def test_missing_route_file(tmp_path):
    cfg = _one_vehicle(tmp_path)
    (tmp_path / "case.rou.xml").unlink()
    _assert_user_error(run_cli(cfg), "case.rou.xml", "does not exist")


def test_malformed_route_file(tmp_path):
    cfg = _one_vehicle(tmp_path)
    (tmp_path / "case.rou.xml").write_text("<routes><vehicle id='x'>")
    _assert_user_error(run_cli(cfg), "case.rou.xml", "malformed XML")


def test_sumo_refusal_carries_sumos_own_message(tmp_path):
    v = '<vehicle id="x" depart="0"><route edges="W2C NOPE"/></vehicle>'
    cfg = write_case(tmp_path, SHIPPED_NET, [v])
    _assert_user_error(run_cli(cfg), "SUMO refused to start", "NOPE")


@pytest.mark.parametrize("controller, role, extra, needles", [
    ("nashh", None, "", ("'v1'", "gt.controller", "nashh")),
    ("stackelberg", "boss", "", ("'v1'", "gt.role", "boss")),
    ("stackelberg", None, "", ("'v1'", "gt.role")),
    ("nash", None, '<param key="gt.v_desired_mps" value="fast"/>',
     ("'v1'", "gt.v_desired_mps", "not a number")),
    ("nash", None, '<param key="gt.beta" value="-3"/>', ("'v1'", "gt.beta", "> 0")),
    ("nash", None, '<param key="gt.actions_mps2" value="1,0,-1"/>',
     ("'v1'", "gt.actions_mps2", "ascending")),
    ("nash", None, '<param key="gt.v_desired" value="0.5"/>', ("'v1'", "gt.v_desired")),
    ("nash", None, '<param key="gt.crossing_angle_rad" value="1.0"/>',
     ("'v1'", "gt.crossing_angle_rad", "measures")),
])
def test_bad_gt_parameters_name_vehicle_and_key(tmp_path, controller, role, extra, needles):
    cfg = _one_vehicle(tmp_path, extra=extra, controller=controller, role=role)
    _assert_user_error(run_cli(cfg), *needles)


def test_step_length_the_controller_cannot_use(tmp_path):
    cfg = _one_vehicle(tmp_path, step=0.05)
    _assert_user_error(run_cli(cfg), "case.sumocfg", "step length 0.05", "dt_s")


def test_bad_scale_and_end():
    from tests.integration.helpers import SHIPPED_CFG

    _assert_user_error(run_cli(SHIPPED_CFG, "--scale", "0"), "--scale")
    _assert_user_error(run_cli(SHIPPED_CFG, "--end", "-1"), "--end")


def test_failure_mid_run_keeps_rows_already_written(tmp_path):
    # 'late' gets its vType from an additional file passed straight to SUMO after '--': the
    # up-front scan cannot see it, so the error comes when it departs, after 'early' has left.
    early = ('<vehicle id="early" type="game" depart="0" departPos="90" departSpeed="4" '
             'insertionChecks="none"><route edges="W2C C2E"/>'
             '<param key="gt.controller" value="nash"/></vehicle>')
    late = '<vehicle id="late" type="odd" depart="35"><route edges="S2C C2N"/></vehicle>'
    cfg = write_case(tmp_path, SHIPPED_NET, [early, late], end=45.0)
    add = tmp_path / "types.add.xml"
    add.write_text('<additional><vType id="odd" length="4" width="2">'
                   '<param key="gt.controller" value="bogus"/></vType></additional>')
    out = tmp_path / "o.csv"
    r = run_cli(cfg, "--", "--additional-files", str(add), output=out)
    _assert_user_error(r, "'late'", "bogus")
    assert [row["vehicle"] for row in r.rows] == ["early"]
