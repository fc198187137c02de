"""Tests of bogiesim.models.workflows.creep (``bogiesim creep``'s evaluation and sweep)."""

import csv
import json
import math

import numpy as np
import pytest

from bogiesim.contact_user import creep_curves, creep_laws
from bogiesim.contact_user.kalker import C33_ASSUMPTION, kalker_coefficients
from bogiesim.errors import InputError
from bogiesim.models.workflows import creep as wf

# a/b = 1 and nu = 0.25: Kalker's coefficients are a node of the table (Kalker 1990, Table E.3,
# row a/b = 1.0): C11 = 4.12, C22 = 3.67, C23 = 1.47, C33 = 1.19
ROUND = wf.CreepContact(
    a=6e-3, b=6e-3, N=90e3, G=80e9, poisson=0.25, mu=0.35, v=25.0, xi=2e-4, eta=-3e-4, phi=0.4
)


def test_linear_law_is_kalkers_closed_form():
    out = wf.evaluate_contact("linear", ROUND)
    G, ab = 80e9, 36e-6
    f11, f22, f23, f33 = G * ab * 4.12, G * ab * 3.67, G * ab**1.5 * 1.47, G * ab**2 * 1.19
    # hand: Tx = -f11 xi, Ty = -f22 eta - f23 phi, Mz = f23 eta - f33 phi (the paper's eq.
    # 23-24, Kalker 1967); tolerance: the spline reproduces the node to 1e-12
    assert out["Tx"] == pytest.approx(-f11 * 2e-4, rel=1e-11)
    assert out["Ty"] == pytest.approx(-f22 * -3e-4 - f23 * 0.4, rel=1e-11)
    assert out["Mz"] == pytest.approx(f23 * -3e-4 - f33 * 0.4, rel=1e-11)
    assert out["kalker"]["f11 [N]"] == pytest.approx(f11, rel=1e-11)
    assert out["kalker"]["f33 [N m^2]"] == pytest.approx(f33, rel=1e-11)
    assert list(out)[:3] == ["Tx", "Ty", "Mz"]
    assert all(type(out[k]) is float for k in ("Tx", "Ty", "Mz"))


@pytest.mark.parametrize("law", creep_laws.NAMES)
def test_every_law_matches_calling_it_directly(law):
    c = wf.CreepContact(
        a=8e-3,
        b=4e-3,
        N=82e3,
        G=82e9,
        poisson=0.28,
        mu=0.3,
        v=20.0,
        xi=1e-4,
        eta=-6.25e-4,
        phi=0.625,
    )
    out = wf.evaluate_contact(law, c)
    C = kalker_coefficients(2.0, 0.28)
    entry = creep_laws.get(law)
    want = entry.forces(
        1e-4, -6.25e-4, 0.625, 82e3, 8e-3, 4e-3, 82e9, *C, 0.3, 20.0, entry.params()
    )
    # the same law with the same inputs: equal to round-off
    np.testing.assert_allclose([out["Tx"], out["Ty"], out["Mz"]], want, rtol=1e-12, atol=1e-9)
    assert C33_ASSUMPTION in out["notes"]  # nu != 0.25
    assert out["Tx/(mu N) [-]"] == pytest.approx(out["Tx"] / (0.3 * 82e3), rel=1e-14)


def test_settings_reach_the_law():
    params, mu0 = wf.law_settings("fastsim", grid=(8, 6))
    assert wf.settings_description("fastsim", params)["grid [-]"] == [8, 6]
    assert mu0 is None
    c = wf.CreepContact(a=8e-3, b=4e-3, N=82e3, G=82e9, poisson=0.25, mu=0.3, eta=1e-3)
    coarse = wf.evaluate_contact("fastsim", c, params)
    fine = wf.evaluate_contact("fastsim", c)
    assert coarse["Ty"] != fine["Ty"]  # the grid is used
    # Polach 2005, Table 2 (contact_user/data/polach_parameters.csv): dry kA 1.0, kS 0.4,
    # mu0 0.55, A 0.4, B 0.6 s/m
    params, mu0 = wf.law_settings("polach", polach_set="dry")
    assert mu0 == 0.55
    assert wf.settings_description("polach", params) == {
        "kA [-]": 1.0,
        "kS [-]": 0.4,
        "A [-]": 0.4,
        "B [s/m]": 0.6,
        "spin moment": "scaled",
    }
    with pytest.raises(ValueError, match="Best matches"):
        wf.law_settings("fastsin")


def test_polach_speed_note_only_when_defaulted():
    c = wf.CreepContact(a=8e-3, b=4e-3, N=82e3, G=82e9, poisson=0.25, mu=0.3, xi=1e-3)
    assert any(
        "give --speed" in n for n in wf.evaluate_contact("polach", c, speed_given=False)["notes"]
    )
    assert not any("speed" in n for n in wf.evaluate_contact("polach", c)["notes"])
    assert wf.DEFAULT_SPEED == pytest.approx(50 / 3.6, rel=1e-15)  # 50 km/h


def test_creep_curves_table_columns_are_the_laws_curves():
    s = wf.sweep_creepages(0.01, 21)
    header, table, curves = wf.creep_curves_table(wf.PAPER_CONTACT, s)
    assert header[0] == "creepage [-]" and table.shape == (21, 1 + 3 * len(creep_laws.NAMES))
    assert set(curves) == set(creep_laws.NAMES)
    C11 = kalker_coefficients(wf.PAPER_CONTACT.a_over_b)[0]
    c = wf.PAPER_CONTACT
    lin = table[:, header.index("linear longitudinal Tx/(mu N) [-]")]
    # Kalker's closed form over mu N; round-off only
    np.testing.assert_allclose(lin, -c.G * c.a * c.b * C11 * s / (c.mu * c.N), rtol=1e-13)
    for law in ("johnson_vermeulen", "fastsim", "polach"):
        for what in ("longitudinal Tx/(mu N) [-]", "lateral Ty/(mu N) [-]"):
            col = table[:, header.index(f"{law} {what}")]
            assert np.all(np.abs(col) <= 1.0 + 1e-12)  # |T| <= mu N (round-off)
            assert np.all(col[1:] < 0)  # opposing the creepage
    direct = creep_curves.creep_curve(
        "fastsim",
        s,
        "lateral",
        N=c.N,
        a=c.a,
        b=c.b,
        G=c.G,
        C11=C11,
        C22=kalker_coefficients(c.a_over_b)[1],
        C23=kalker_coefficients(c.a_over_b)[2],
        C33=kalker_coefficients(c.a_over_b)[3],
        mu=c.mu,
        v=c.v,
    )
    np.testing.assert_array_equal(
        table[:, header.index("fastsim lateral Ty/(mu N) [-]")], direct.fy
    )


def test_creep_curves_reads_the_registry():
    assert tuple(creep_curves.LAWS) == creep_laws.NAMES
    assert len(creep_curves.LAWS) == len(creep_laws.NAMES) >= 4
    for name in creep_laws.NAMES:
        assert creep_curves.LAWS[name] is creep_laws.get(name).forces
        np.testing.assert_array_equal(
            creep_curves.default_params(name), creep_laws.get(name).params()
        )
    with pytest.raises(KeyError):
        creep_curves.LAWS["fastsin"]


def test_sweep_writes_the_files(tmp_path):
    out = tmp_path / "sweep"
    s = wf.sweep_creepages(0.01, 11)
    data = wf.run_creep_sweep(
        wf.PAPER_CONTACT, out, creepages=s, point={"Tx": 1.0}, notes=["a note"]
    )
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        "creep_curves.csv",
        "creep_curves.json",
        "creep_curves.png",
        "fastsim_patch.png",
        "manifest.json",
    ]
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["complete"] and set(manifest["files"]) == set(wf.SWEEP_FILES)
    rows = list(csv.reader((out / "creep_curves.csv").open()))
    assert len(rows) == 12 and rows[0][0] == "creepage [-]"
    assert float(rows[-1][0]) == pytest.approx(0.01)
    assert not any(cell.startswith("-0") and float(cell) == 0 for cell in rows[1])  # no -0
    saved = json.loads((out / "creep_curves.json").read_text())
    assert saved["point"] == {"Tx": 1.0} and "a note" in saved["notes"]
    assert saved["laws"] == list(creep_laws.NAMES) == data["laws"]
    # every saturating law reaches at least 0.9 mu N at 1 % creepage (12 to 16 x its
    # saturation creepage mu N / f11 = 0.24 %; JV is 1 - (1 - u/3)^3 -> 1 at u = 3)
    for law in ("johnson_vermeulen", "fastsim", "polach"):
        assert saved["maxima"][law]["longitudinal"]["max -Tx/(mu N) [-]"] > 0.9


def test_sweep_refuses_a_foreign_folder_without_force(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    with pytest.raises(InputError, match="not empty"):
        wf.run_creep_sweep(wf.PAPER_CONTACT, out, creepages=[0.0, 1e-3], figures=False)
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
    wf.run_creep_sweep(wf.PAPER_CONTACT, out, creepages=[0.0, 1e-3], figures=False, force=True)
    assert (out / "notes.txt").read_text() == "keep me"  # --force keeps the user's file
    assert (out / "creep_curves.csv").exists() and not (out / "creep_curves.png").exists()


def test_paper_contact_is_the_documented_one():
    # docs/creep.md, "Hertz contact ellipse": the normal load row, G = 210 GPa / 2.5
    c = wf.PAPER_CONTACT
    assert (c.a, c.b, c.N, c.G, c.poisson, c.mu) == (
        8.5780e-3,
        5.2546e-3,
        106_873.5,
        84e9,
        0.25,
        0.4,
    )
    assert math.isclose(c.a_over_b, 1.632482, rel_tol=1e-5)  # docs: 1.632482 (the Hertz value)
