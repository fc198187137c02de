"""``bogiesim creep`` (issue 14): the forces as JSON, --sweep files, bad options."""

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bogiesim.contact_user import creep_laws
from bogiesim.contact_user.fastsim import fastsim_forces_python, fastsim_parameters
from bogiesim.contact_user.kalker import C33_ASSUMPTION, kalker_coefficients
from bogiesim.models.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
#: the issue's example (issue 14, "bogiesim creep")
ISSUE = [
    "creep",
    "--law",
    "fastsim",
    "--semi-axes",
    "0.008,0.004",
    "--normal-force",
    "82000",
    "--shear-modulus",
    "82e9",
    "--poisson",
    "0.28",
    "--friction",
    "0.3",
    "--creepage",
    "0,-0.000625",
    "--spin",
    "0.625",
]


def _main(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_the_issues_command_in_a_process():
    r = subprocess.run(
        [sys.executable, "-m", "bogiesim", *ISSUE], capture_output=True, text=True, cwd=ROOT
    )
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)  # stdout is the JSON and nothing else
    assert list(data)[:3] == ["Tx", "Ty", "Mz"]
    assert all(isinstance(data[k], float) for k in ("Tx", "Ty", "Mz"))
    # the law called directly with the same inputs (Kalker's coefficients at a/b = 2, nu = 0.28;
    # FASTSIM's default grid; v does not enter FASTSIM): equal to round-off
    C = kalker_coefficients(2.0, 0.28)
    want = fastsim_forces_python(
        0.0, -0.000625, 0.625, 82000.0, 0.008, 0.004, 82e9, *C, 0.3, 13.9, fastsim_parameters()
    )
    np.testing.assert_allclose([data["Tx"], data["Ty"], data["Mz"]], want, rtol=1e-12, atol=1e-9)
    assert data["Ty"] < 0 < -data["Ty"] <= 0.3 * 82000  # opposes eta + spin, saturates
    assert C33_ASSUMPTION in data["notes"]  # nu = 0.28: C33 assumed
    assert data["kalker"]["C33 [-]"] == kalker_coefficients(2.0)[3]


def test_linear_law_is_kalkers_closed_form(capsys):
    rc, out, _ = _main(
        capsys,
        "creep",
        "--law",
        "linear",
        "--semi-axes",
        "0.006,0.006",
        "--normal-force",
        "90000",
        "--shear-modulus",
        "80e9",
        "--poisson",
        "0.25",
        "--creepage",
        "2e-4,-3e-4",
        "--spin",
        "0.4",
    )
    assert rc == 0
    data = json.loads(out)
    # Kalker 1990, Table E.3, a/b = 1, nu = 0.25: C11 4.12, C22 3.67, C23 1.47, C33 1.19;
    # f11 = G a b C11, f22 = G a b C22, f23 = G (ab)^1.5 C23, f33 = G (ab)^2 C33 (eq. 23-24)
    G, ab = 80e9, 36e-6
    f11, f22, f23, f33 = G * ab * 4.12, G * ab * 3.67, G * ab**1.5 * 1.47, G * ab**2 * 1.19
    # tolerance: the spline's node value to 1e-12 and JSON's 17 digits
    assert data["Tx"] == pytest.approx(-f11 * 2e-4, rel=1e-11)
    assert data["Ty"] == pytest.approx(3e-4 * f22 - 0.4 * f23, rel=1e-11)
    assert data["Mz"] == pytest.approx(-3e-4 * f23 - 0.4 * f33, rel=1e-11)
    assert not any("ASSUMPTION: C33" in n for n in data["notes"])  # nu = 0.25: no assumption


@pytest.mark.parametrize("law", creep_laws.NAMES)
def test_every_registered_law_runs(capsys, law):
    rc, out, err = _main(capsys, "creep", "--law", law, "--creepage", "1e-3,0")
    assert rc == 0, err
    data = json.loads(out)
    assert data["law"] == law and data["Tx"] < 0  # opposes xi > 0
    entry = creep_laws.get(law)
    C = kalker_coefficients(8.578e-3 / 5.2546e-3)
    want = entry.forces(
        1e-3, 0.0, 0.0, 106873.5, 8.578e-3, 5.2546e-3, 84e9, *C, 0.4, 50 / 3.6, entry.params()
    )
    # the paper's contact by default (docs/creep.md), friction 0.4, 50 km/h; round-off only
    np.testing.assert_allclose(data["Tx"], want[0], rtol=1e-12)


def test_polach_set_brings_its_friction_unless_given(capsys):
    rc, out, _ = _main(
        capsys,
        "creep",
        "--law",
        "polach",
        "--polach-set",
        "wet",
        "--creepage",
        "0.01,0",
        "--speed",
        "20",
    )
    assert rc == 0
    data = json.loads(out)
    # Polach 2005, Table 2 (contact_user/data/polach_parameters.csv): wet mu0 = 0.30
    assert data["contact"]["friction [-]"] == 0.3
    assert data["settings"]["kA [-]"] == 0.3 and data["settings"]["kS [-]"] == 0.1
    rc, out, _ = _main(
        capsys,
        "creep",
        "--law",
        "polach",
        "--polach-set",
        "wet",
        "--friction",
        "0.25",
        "--creepage",
        "0.01,0",
        "--speed",
        "20",
    )
    assert json.loads(out)["contact"]["friction [-]"] == 0.25
    # falling friction: at 20 m/s and 1 % creepage the force is below mu0 N
    assert -json.loads(out)["Tx/(mu N) [-]"] < 1.0


def test_grid_reaches_fastsim(capsys):
    _, coarse, _ = _main(
        capsys, "creep", "--law", "fastsim", "--grid", "4,3", "--creepage", "0,1e-3"
    )
    _, fine, _ = _main(capsys, "creep", "--law", "fastsim", "--creepage", "0,1e-3")
    assert json.loads(coarse)["settings"]["grid [-]"] == [4, 3]
    assert json.loads(coarse)["Ty"] != json.loads(fine)["Ty"]


def test_negative_creepage_first(capsys):
    # a value starting with "-" after an option (main's handling of negative values)
    rc, out, _ = _main(capsys, "creep", "--law", "linear", "--creepage", "-1e-4,0")
    assert rc == 0 and json.loads(out)["Tx"] > 0


def test_sweep_writes_csv_json_and_figure(capsys, tmp_path):
    out = tmp_path / "curves"
    rc, stdout, err = _main(capsys, "creep", "--sweep", "--out", str(out), "--sweep-max", "0.01")
    assert rc == 0, err
    json.loads(stdout)  # the single evaluation, still JSON
    assert "creep_curves.csv" in err  # the message goes to stderr
    rows = list(csv.reader((out / "creep_curves.csv").open()))
    header = rows[0]
    assert header[0] == "creepage [-]"
    for law in creep_laws.NAMES:
        assert f"{law} longitudinal Tx/(mu N) [-]" in header
        assert f"{law} lateral Ty/(mu N) [-]" in header
    assert len(rows) == 1 + 201 and float(rows[-1][0]) == pytest.approx(0.01)
    assert (out / "creep_curves.png").stat().st_size > 10_000
    assert (out / "fastsim_patch.png").stat().st_size > 10_000  # FASTSIM's patch at the point
    saved = json.loads((out / "creep_curves.json").read_text())
    assert saved["point"]["law"] == "johnson_vermeulen"
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["command"] == "creep" and manifest["complete"]


def test_sweep_refuses_a_foreign_folder_without_force(capsys, tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "data.csv").write_text("the user's\n")
    rc, _, err = _main(capsys, "creep", "--sweep", "--no-figures", "--out", str(out))
    assert rc == 2 and err.count("\n") == 1 and "--force" in err and "--out" in err
    assert sorted(p.name for p in out.iterdir()) == ["data.csv"]
    rc, _, err = _main(capsys, "creep", "--sweep", "--no-figures", "--out", str(out), "--force")
    assert rc == 0, err
    assert (out / "data.csv").read_text() == "the user's\n"
    assert (out / "creep_curves.csv").exists() and not (out / "creep_curves.png").exists()


@pytest.mark.parametrize(
    "args, option, words",
    [
        (["--law", "fastsin"], "--law", "Best matches are 'fastsim'"),
        (["--semi-axes", "0.01"], "--semi-axes", "two comma-separated"),
        (["--semi-axes", "0,0.004"], "--semi-axes", "must lie in"),
        (["--semi-axes", "0.02,0.001"], "--semi-axes", "outside Kalker's table"),
        (["--semi-axes", "a,b"], "--semi-axes", "must be a number"),
        (["--normal-force", "-1"], "--normal-force", "must be > 0"),
        (["--normal-force", "nan"], "--normal-force", "finite"),
        (["--shear-modulus", "0"], "--shear-modulus", "must be > 0"),
        (["--poisson", "0.7"], "--poisson", "[0, 0.5]"),
        (["--friction", "0"], "--friction", "(0, 1]"),
        (["--friction", "1.5"], "--friction", "(0, 1]"),
        (["--creepage", "1e-3"], "--creepage", "two comma-separated"),
        (["--creepage", "2,0"], "--creepage", "[-1, 1]"),
        (["--spin", "inf"], "--spin", "finite"),
        (["--speed", "-3"], "--speed", "[0, 300]"),
        (["--grid", "0,4"], "--grid", "[1, 400]"),
        (["--grid", "4.5,4"], "--grid", "integers"),
        (["--polach-set", "moist"], "--polach-set", "choices are 'dry', 'wet'"),
        (["--sweep-max", "0"], "--sweep-max", "(0, 1]"),
        (["--out", "/tmp/x"], "--out", "is for --sweep"),
    ],
)
def test_bad_options_one_line_exit_2(capsys, args, option, words):
    rc, out, err = _main(capsys, "creep", *args)
    assert rc == 2
    assert out == ""  # nothing on stdout
    assert err.count("\n") == 1 and "Traceback" not in err
    assert option in err and words in err, err


def test_unknown_option_exit_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["creep", "--lwa", "fastsim"])
    assert exc.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1
