"""Runs with a traction torque (issue 14): the Exudyn 2-DOF model against the reduced one (two
integrators of the same equations), and braking as the mirror of traction."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from bogiesim.models.io.scenario import load_scenario
from bogiesim.models.io.tables import wheel_columns
from bogiesim.models.variants import registry
from bogiesim.models.workflows.run import summarize

ROOT = Path(__file__).resolve().parents[2]


def _scenario(tmp_path, model, torque, law="johnson_vermeulen"):
    data = yaml.safe_load((ROOT / "scenarios" / "traction_wet_rail.yaml").read_text())
    data.update({"model": model, "speeds [km/h]": [100], "end time [s]": 3.0, "creep law": law})
    data.pop("creep law settings")
    data["integrator"].pop("accuracy [% of y0]")
    data["integrator"]["step size [s]"] = 0.002
    data["traction"] = {"torque [N m]": torque, "time [s]": [0, 1], "torque factor [-]": [0, 1]}
    data["outputs"]["figures"] = False
    path = tmp_path / f"{model}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return load_scenario(path)


def _run(scenario):
    pset = scenario.load_parameters()
    variant = registry.get(scenario.model)
    return variant.run(scenario, pset, 100 / 3.6, scenario.end_time), pset


def test_exudyn_2dof_agrees_with_the_reduced_model_under_traction(tmp_path):
    torque = [20000, 10000]
    red, pset = _run(_scenario(tmp_path, "reduced", torque))
    exu, _ = _run(_scenario(tmp_path, "exudyn_2dof", torque))
    assert red.trajectory.status == exu.trajectory.status == "ok"
    n = min(red.trajectory.t.size, exu.trajectory.t.size)
    # 1 % of y0: generalized-alpha at 2 ms against Radau at rtol 1e-8 (the straight-track
    # comparison of the two variants without traction holds the same bound)
    assert np.max(np.abs(red.trajectory.y[:n] - exu.trajectory.y[:n])) < 0.01 * 0.005
    # the adhesion coefficients of the two (post-processed at the same samples)
    names = wheel_columns()
    for name in (c for c in names if c.endswith("Tx/N [-]")):
        k = names.index(name)
        # 1e-3: the same states to 1 % of y0 give the same longitudinal creep to that order
        assert np.max(np.abs(red.wheels[:n, k] - exu.wheels[:n, k])) < 1e-3
    summary = summarize(
        red.trajectory, _scenario(tmp_path, "reduced", torque), pset, 100.0, "reduced", red.wheels
    )
    assert set(summary["traction"]["wheels"]) == {"ws1_left", "ws1_right", "ws2_left", "ws2_right"}


def test_braking_is_the_mirror_of_traction(tmp_path):
    # a torque T and -T: the wheelset's mean adhesion coefficient (left + right) / 2 is opposite
    # (the hunting's longitudinal creep is opposite on the two wheels and drops out of it)
    drive, _ = _run(_scenario(tmp_path, "reduced", [15000, 15000]))
    brake, _ = _run(_scenario(tmp_path, "reduced", [-15000, -15000]))
    names = wheel_columns()
    for ws in (1, 2):
        left, right = names.index(f"ws{ws}_left_Tx/N [-]"), names.index(f"ws{ws}_right_Tx/N [-]")
        mean_drive = 0.5 * (drive.wheels[-1, left] + drive.wheels[-1, right])
        mean_brake = 0.5 * (brake.wheels[-1, left] + brake.wheels[-1, right])
        # 1e-3: the saturation's share of the hunting's creep, even in Tx, is not mirrored
        assert mean_drive == pytest.approx(-mean_brake, rel=1e-3)
        assert mean_drive > 0.1  # traction: Tx forward on the wheels
    # the lateral motion is no mirror: on a yawed bogie the longitudinal forces have a lateral
    # component F sin(psi), odd in the torque (0.5 mm apart at 3 s here)
    assert np.max(np.abs(drive.trajectory.y - brake.trajectory.y)) > 0.01 * 0.005
