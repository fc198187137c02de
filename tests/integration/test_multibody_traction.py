"""The multibody model with traction torques (issue 14): rigid wheelsets against the Exudyn 2-DOF
model, and the flexible wheelsets' pitch balance and axle-load transfer on the full vehicle."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import yaml

from bogiesim.models.io.scenario import load_scenario
from bogiesim.models.io.tables import wheel_columns
from bogiesim.models.variants import registry

ROOT = Path(__file__).resolve().parents[2]
V = 100 / 3.6


def _scenario(tmp_path, name, torque, **changes):
    data = yaml.safe_load((ROOT / "scenarios" / f"{name}.yaml").read_text())
    data.update({"speeds [km/h]": [100], "end time [s]": 2.0, **changes})
    data["traction"] = {"torque [N m]": torque, "time [s]": [0, 1], "torque factor [-]": [0, 1]}
    data["outputs"]["figures"] = False
    data["outputs"].pop("detail speed [km/h]", None)
    path = tmp_path / f"{name}_{len(list(tmp_path.iterdir()))}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return load_scenario(path)


def _run(scenario):
    pset = scenario.load_parameters()
    return registry.get(scenario.model).run(scenario, pset, V, scenario.end_time)


def test_rigid_wheelsets_agree_with_the_exudyn_2dof_model(tmp_path):
    # the same bodies, constraints and wheel-rail forces (docs/multibody.md, step a): the same
    # y(t) and adhesion coefficients under the same torques
    mb = _run(_scenario(tmp_path, "multibody_rigid_wheelsets", [20000, 10000]))
    two = _scenario(tmp_path, "multibody_rigid_wheelsets", [20000, 10000], model="exudyn_2dof")
    two = _run(_drop_multibody(two))
    assert mb.trajectory.status == two.trajectory.status == "ok"
    # 1e-7 m: the same generalized-alpha steps on the same equations (8e-9 m measured)
    assert np.max(np.abs(mb.trajectory.y - two.trajectory.y)) < 1e-7
    names = wheel_columns()
    k = [names.index(n) for n in names if n.endswith("Tx/N [-]")]
    assert np.max(np.abs(mb.wheels[:, k] - two.wheels[:, k])) < 1e-6


def _drop_multibody(scenario):
    return dataclasses.replace(scenario, multibody=None)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_full_vehicle_wheelsets_balance_their_torques_and_the_leading_axles_unload(tmp_path, sign):
    T = sign * 20000.0
    run = _run(_scenario(tmp_path, "multibody_full_vehicle", [T] * 4))
    assert run.trajectory.status == "ok"
    bodies = run.bodies
    last = {h: bodies.data[-1, j] for j, h in enumerate(bodies.header)}
    for i in range(1, 5):
        moment = sum(
            last[f"ws{i}_{s}_Tx [N]"] * last[f"ws{i}_{s}_rolling_radius [m]"]
            for s in ("left", "right")
        )
        # 10 N m: the terms sum(Tx r) leaves out (tests/unit/models/physics/test_traction.py);
        # measured 2.3 N m
        assert moment == pytest.approx(T, abs=10.0)
    # the tractive force at rail level pitches each bogie: its leading axle (ws1, ws3) unloads
    # in traction and loads in braking, against its trailing one
    for lead, trail in ((1, 2), (3, 4)):
        q_lead = sum(last[f"ws{lead}_{s}_N [N]"] for s in ("left", "right"))
        q_trail = sum(last[f"ws{trail}_{s}_N [N]"] for s in ("left", "right"))
        assert sign * (q_trail - q_lead) > 10e3  # 27 kN measured at 20 kN m
