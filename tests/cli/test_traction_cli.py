"""A scenario's ``traction:`` block from the command line (issue 14): a run with the adhesion
coefficients, the run that reaches the adhesion limit, and the commands that refuse the block."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
import yaml

from bogiesim.models.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "traction_wet_rail.yaml"


def _scenario(tmp_path, **changes) -> Path:
    data = yaml.safe_load(SCENARIO.read_text())
    data.update(changes)
    data["outputs"]["figures"] = False
    path = tmp_path / f"s{len(list(tmp_path.iterdir()))}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _run(path, out, *extra):
    return main(["run", str(path), "--out", str(out), *extra])


@pytest.mark.slow  # two 4 s runs of the plain force path
def test_run_writes_the_adhesion_coefficients_and_stops_at_the_adhesion_limit(tmp_path, capsys):
    # 12 kN m held from 1 s: each wheel carries T / (2 r0) of the wheelset's torque, so that
    # Tx/N = T / (2 r0 N) once the hunting has decayed (r0 = 0.625 m, N from the CSV)
    path = _scenario(
        tmp_path,
        model="reduced",
        traction={"torque [N m]": [12000, 6000], "time [s]": [0, 1], "torque factor [-]": [0, 1]},
    )
    out = tmp_path / "ok"
    assert _run(path, out, "--speeds", "100", "--t-end", "4") == 0
    run = json.loads((out / "summary.json").read_text())["runs"][0]
    assert run["status"] == "ok"
    with open(out / "v100kmh.csv") as f:
        last = list(csv.DictReader(f))[-1]
    for ws, T in ((1, 12000.0), (2, 6000.0)):
        for side in ("left", "right"):
            N = float(last[f"ws{ws}_{side}_N [N]"])
            # 1 %: the hunting's decaying lateral creep and the terms the sum T = 2 Tx r0 leaves
            # out (tests/unit/models/physics/test_traction.py)
            assert float(last[f"ws{ws}_{side}_Tx/N [-]"]) == pytest.approx(
                T / (2 * 0.625 * N), rel=1e-2
            )
            entry = run["traction"]["wheels"][f"ws{ws}_{side}"]
            assert entry["Tx_over_N_at_end"] == pytest.approx(
                float(last[f"ws{ws}_{side}_Tx/N [-]"])
            )
    assert run["traction"]["largest_torque_Nm"] == 12000.0
    # a torque ramp beyond the wet rail's peak adhesion (about 0.22): the run stops there
    path = _scenario(
        tmp_path,
        model="reduced",
        traction={"torque [N m]": [40000, 40000], "time [s]": [0, 4], "torque factor [-]": [0, 1]},
    )
    out = tmp_path / "limit"
    assert _run(path, out, "--speeds", "100", "--t-end", "4") == 3
    run = json.loads((out / "summary.json").read_text())["runs"][0]
    assert run["status"] == "adhesion_limit"
    assert "exceeds the adhesion limit" in run["message"] and "spin up" in run["message"]
    # the torque at the stop against the peak the message reports
    stop = run["stop_time_s"]
    assert 0.0 < stop < 4.0
    limit = float(run["message"].split("balance at most ")[1].split(" N m")[0])
    # the torque at the stop is past the limit, by at most what one integrator step adds (the
    # force calls come at the steps' stage times: 0.14 % here)
    assert limit < 40000 * stop / 4.0 < 1.005 * limit


@pytest.mark.parametrize(
    "command",
    [
        ["stability"],
        ["bifurcation", "--amplitudes", "1,2"],
        ["sweep", "--param", "bogie.mass [kg]", "--values", "1000,2000"],
        ["curving", "--radii", "600"],
    ],
)
def test_commands_about_pure_rolling_refuse_the_block(tmp_path, capsys, command):
    path = _scenario(tmp_path)
    rc = main([command[0], str(path), *command[1:], "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert err.startswith(f"error: {path}: traction:") or f"{path}: traction:" in err
    assert "pure rolling" in err and "\n" not in err
    assert not (tmp_path / "o").exists()


def test_multibody_wants_one_torque_per_wheelset_of_its_vehicle(tmp_path, capsys):
    data = yaml.safe_load((ROOT / "scenarios" / "multibody_full_vehicle.yaml").read_text())
    data["traction"] = {"torque [N m]": [1000, 1000]}  # the full vehicle has four wheelsets
    path = tmp_path / "full.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    assert _run(path, tmp_path / "o") == 2
    err = capsys.readouterr().err
    assert "traction.torque [N m]" in err and "one torque per wheelset (4" in err
    assert not (tmp_path / "o").exists()


def test_wheelset_count_is_checked_before_the_run(tmp_path, capsys):
    path = _scenario(tmp_path, traction={"torque [N m]": [1000, 1000, 1000]})
    assert _run(path, tmp_path / "o") == 2
    err = capsys.readouterr().err
    assert "traction.torque [N m]" in err and "one torque per wheelset (2" in err
