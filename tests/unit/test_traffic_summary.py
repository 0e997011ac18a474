"""analysis.traffic_summary: each run against SUMO's own, the targets counted from the rows."""

from __future__ import annotations

import csv
from pathlib import Path

from analysis.traffic_summary import main, read_runs, targets

FIELDS = ["network", "share", "seed", "model", "policy", "arrived", "mean_duration_s",
          "collisions", "collisions_game", "standing_last_60s", "stalled_last_60s",
          "max_game_standstill_s", "decision_us_per_vehicle_step", "wall_s", "error"]


def _write(path: Path, net: str, rows: list[dict[str, str]]) -> Path:
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, restval="")
        w.writeheader()
        for r in rows:
            w.writerow({"network": net, "seed": "0", "error": "", **r})
    return path


def _sumo(arrived: int, stalled: int) -> dict[str, str]:
    return {"model": "sumo", "arrived": str(arrived), "mean_duration_s": "100",
            "collisions": "2", "collisions_game": "0", "standing_last_60s": "0",
            "stalled_last_60s": str(stalled), "max_game_standstill_s": ""}


def _game(share: str, arrived: int, trip: float, coll: int, stalled: int) -> dict[str, str]:
    return {"model": "game", "policy": "safe", "share": share, "arrived": str(arrived),
            "mean_duration_s": str(trip), "collisions": str(coll + 1),
            "collisions_game": str(coll), "standing_last_60s": "0",
            "stalled_last_60s": str(stalled), "max_game_standstill_s": "3"}


def test_runs_are_ratios_to_sumos_own_and_targets_name_the_worst(tmp_path, capsys):
    a = _write(tmp_path / "a.csv", "gridA_unsig", [
        _sumo(100, 1), _game("0.1", 96, 110.0, 0, 1), _game("1", 99, 130.0, 2, 0)])
    b = _write(tmp_path / "b.csv", "netB", [_sumo(50, 0), _game("0.3", 40, 100.0, 0, 3)])
    runs, errors = read_runs([a, b])
    assert not errors
    assert [(r.network, r.share, round(r.arrivals, 2)) for r in runs] == [
        ("gridA_unsig", "0.1", 0.96), ("gridA_unsig", "1", 0.99), ("netB", "0.3", 0.8)]
    lines = targets(runs)
    got = {ln.split("|")[1].strip(): (ln.split("|")[3].strip(), ln.split("|")[4].strip())
           for ln in lines[2:]}
    assert got["no collision with a game vehicle"] == ("2 of 3", "gridA_unsig 1 seed 0: 2")
    assert got["arrivals at least 0.95x SUMO's"] == ("2 of 3", "netB 0.3 seed 0: 0.80")
    assert got["at 100% without signals, arrivals at least SUMO's"] == (
        "0 of 1", "gridA_unsig 1 seed 0: 0.99")
    assert got["mean trip at most 1.2x"] == ("2 of 3", "gridA_unsig 1 seed 0: 1.30")
    assert got["stalled at the end at most SUMO's"] == ("2 of 3", "netB 0.3 seed 0: 3 (SUMO 0)")
    assert main([str(a), str(b), "--targets", "--figure", str(tmp_path / "f.png")]) == 0
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"
    assert "| netB | safe | 0.3 | 0 | 0 (1; 2) | 0.80 | 1.00 | 3 (0) |" in capsys.readouterr().out


def test_an_unreadable_file_is_one_line_and_exit_2(tmp_path, capsys):
    assert main([str(tmp_path / "missing.csv")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "missing.csv" in err[0]


def test_several_seeds_make_one_row_of_means_with_the_worst_seed_beside_them(tmp_path, capsys):
    rows = []
    for seed, (base, got, stalled) in enumerate([(100, 90, 2), (100, 100, 0), (50, 40, 1)]):
        for r in (_sumo(base, 0), _game("0.3", got, 100.0 + 10 * seed, seed % 2, stalled)):
            rows.append({**r, "seed": str(seed)})
    path = tmp_path / "s.csv"
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, restval="")
        w.writeheader()
        for r in rows:
            w.writerow({"network": "netS", "error": "", **r})
    runs, _ = read_runs([path])
    assert len(runs) == 3  # the targets still count each seed's run
    assert main([str(path)]) == 0
    out = capsys.readouterr().out
    # arrivals 0.9, 1.0, 0.8: mean 0.90, worst 0.80; trips 1.0, 1.1, 1.2: mean 1.10, worst 1.20;
    # one collision (seed 1), each with one more of its own; stalled 2, 0, 1: mean 1
    assert "| netS | safe | 0.3 | 0-2 | 1 (4; 6) | 0.90 (0.80) | 1.10 (1.20) | 1 (0) |" in out
