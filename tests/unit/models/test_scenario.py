"""Scenario files: the shipped ones load; bad ones give the one-line error."""

from pathlib import Path

import pytest
import yaml

from bogiesim.models.io.config import InputError
from bogiesim.models.io.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[3]
SHIPPED = sorted((ROOT / "scenarios").glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_scenarios_load(path):
    s = load_scenario(path)
    assert s.speeds and s.end_time > 0
    assert s.load_parameters().name


def _bad(tmp_path, mutate, key, problem):
    data = yaml.safe_load((ROOT / "scenarios" / "paper_suspended_bogie.yaml").read_text())
    mutate(data)
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    with pytest.raises(InputError) as err:
        load_scenario(p)
    msg = str(err.value)
    assert msg.startswith(str(p)) and key in msg and problem in msg and "\n" not in msg


def test_unknown_key(tmp_path):
    _bad(
        tmp_path,
        lambda d: d.update({"speed [km/h]": [1]}),
        "speed [km/h]",
        "Best matches are 'speeds [km/h]'",
    )


def test_unknown_model(tmp_path):
    _bad(
        tmp_path,
        lambda d: d.update({"model": "exudyn2dof"}),
        "model",
        "Best matches are 'exudyn_2dof'",
    )


def test_empty_speeds(tmp_path):
    _bad(tmp_path, lambda d: d.update({"speeds [km/h]": []}), "speeds [km/h]", "must not be empty")


def test_negative_speed(tmp_path):
    _bad(
        tmp_path,
        lambda d: d.update({"speeds [km/h]": [50, -5]}),
        "speeds [km/h]",
        "must be positive",
    )


def test_step_larger_than_end_time(tmp_path):
    def mutate(d):
        d["end time [s]"] = 0.001

    _bad(tmp_path, mutate, "integrator.step size [s]", "smaller than the end time")


def test_initial_beyond_flange_clearance(tmp_path):
    _bad(
        tmp_path,
        lambda d: d["initial values"].update({"y [m]": 0.02}),
        "initial values.y [m]",
        "flange clearance",
    )


def test_override_of_unknown_parameter(tmp_path):
    _bad(
        tmp_path,
        lambda d: d.update({"overrides": {"bogie.mass [k]": 1.0}}),
        "overrides.bogie.mass [k]",
        "names no parameter",
    )


def test_override_value_is_checked(tmp_path):
    _bad(
        tmp_path,
        lambda d: d.update({"overrides": {"bogie.mass [kg]": -1.0}}),
        "bogie.mass [kg]",
        "must be positive",
    )


def test_unknown_parameter_set(tmp_path):
    _bad(
        tmp_path,
        lambda d: d.update({"parameter set": "paper_bogie"}),
        "paper_bogie",
        "no such parameter set",
    )


# -- the traction: block (issue 14) -------------------------------------------------------------


def _with_traction(block):
    return lambda d: d.update({"traction": block})


def test_traction_block_loads(tmp_path):
    data = yaml.safe_load((ROOT / "scenarios" / "paper_suspended_bogie.yaml").read_text())
    data["traction"] = {
        "torque [N m]": [12000, -5000],
        "time [s]": [0, 2],
        "torque factor [-]": [0, 1],
    }
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    s = load_scenario(p)
    assert s.traction.torque == (12000.0, -5000.0)
    assert s.traction.time == (0.0, 2.0) and s.traction.factor == (0.0, 1.0)


@pytest.mark.parametrize(
    "block, key, problem",
    [
        ({"torque [N m]": []}, "traction.torque [N m]", "must not be empty"),
        ({"torque [N m]": [1e9, 0]}, "traction.torque [N m]", "at most 300000 N m"),
        ({"torque [N m]": [float("nan"), 0]}, "traction.torque [N m]", "finite"),
        ({"torque [N m]": [1, 1], "time [s]": [0, 1]}, "traction.torque factor [-]", "missing"),
        (
            {"torque [N m]": [1, 1], "time [s]": [0, 1], "torque factor [-]": [1]},
            "traction.torque factor [-]",
            "as many entries as time [s] (2)",
        ),
        (
            {"torque [N m]": [1, 1], "time [s]": [1, 0], "torque factor [-]": [1, 1]},
            "traction.time [s]",
            "times must increase",
        ),
        ({"torque": [1, 1]}, "traction.torque", "Best matches are 'torque [N m]'"),
    ],
)
def test_bad_traction_blocks(tmp_path, block, key, problem):
    _bad(tmp_path, _with_traction(block), key, problem)
