"""Traction and braking torques (models/physics/traction.py): the spin offset against closed
forms (Kalker's linear law at the centred state; analytic moment curves with and without a
peak), the adhesion limit, free rolling, and the torque table."""

import dataclasses
import math

import numpy as np
import pytest

from bogiesim.contact_user import creep_laws
from bogiesim.contact_user.polach import polach_parameter_set
from bogiesim.models.io.parameters import load_parameter_set
from bogiesim.models.io.results import STATUS_ADHESION
from bogiesim.models.io.scenario import InitialValues
from bogiesim.models.physics import track as tk
from bogiesim.models.physics.traction import (
    AdhesionLimitError,
    TractionTorque,
    solve_spin_offset,
)
from bogiesim.models.physics.wheel_rail import BogieWheelRail
from bogiesim.models.variants.reduced import ReducedBogieModel

PSET = load_parameter_set("paper_locomotive_bogie")
V = 200 / 3.6
SPIN = 100.0  # a nominal spin v / r0 for the analytic curves [rad/s]


def _wheels(wr, y=0.0, psi=0.0, t=0.0):
    return wr.evaluate_python(y, psi, 0.0, 0.0, None, t)


# -- the solver on analytic moment curves ---------------------------------------------------------


@pytest.mark.parametrize("torque", [1.0e3, 2.0e4, 4.5e4, -3.0e4])
def test_saturating_curve_has_the_closed_form_root(torque):
    # M(d) = -(2 Mmax / pi) atan(k d): the balance T = (2 Mmax / pi) atan(k d) in closed form
    m_max, k = 5.0e4, 30.0
    d = solve_spin_offset(lambda d: -2.0 * m_max / math.pi * math.atan(k * d), torque, SPIN)
    expected = math.tan(math.pi * torque / (2.0 * m_max)) / k
    assert d == pytest.approx(expected, rel=1e-11)  # Brent's tolerance is 1e-14 of the spin


def _peaked(m_peak, k):
    # M(d) = -2 Mp x / (1 + x^2), x = k d: largest magnitude Mp at x = 1, falling beyond
    return lambda d: -2.0 * m_peak * (k * d) / (1.0 + (k * d) ** 2)


@pytest.mark.parametrize("fraction", [0.1, 0.5, 0.9, 0.999])
def test_falling_curve_gives_the_balance_nearer_to_pure_rolling(fraction):
    m_peak, k = 3.0e4, 50.0
    T = fraction * m_peak
    small = (m_peak - math.sqrt(m_peak**2 - T**2)) / T / k  # the two roots: x = (Mp -+ ...)/T
    large = (m_peak + math.sqrt(m_peak**2 - T**2)) / T / k
    d = solve_spin_offset(_peaked(m_peak, k), T, SPIN)
    assert d == pytest.approx(small, rel=1e-9)
    # a warm start on the falling branch is not taken: the adhesion branch's root again
    d = solve_spin_offset(_peaked(m_peak, k), T, SPIN, guess=large)
    assert d == pytest.approx(small, rel=1e-9)
    # braking: the mirror image
    mirrored = solve_spin_offset(lambda d: -_peaked(m_peak, k)(-d), -T, SPIN)
    assert mirrored == pytest.approx(-small, rel=1e-9)


def test_falling_curve_beyond_its_peak_is_the_adhesion_limit():
    m_peak, k = 3.0e4, 50.0
    with pytest.raises(AdhesionLimitError) as err:
        solve_spin_offset(_peaked(m_peak, k), 1.001 * m_peak, SPIN, wheelset=2, t=1.5)
    assert err.value.status == STATUS_ADHESION and err.value.time == 1.5
    msg = str(err.value)
    assert msg.startswith("at t = 1.5000 s, wheelset 2:") and "spin up" in msg
    # the largest balanced moment it reports is the peak, found by the golden section
    assert "at most 30000" in msg


def test_no_grip_is_the_adhesion_limit():
    with pytest.raises(AdhesionLimitError, match="lock"):
        solve_spin_offset(lambda d: 0.0, -1.0e3, SPIN)


# -- the wheelsets of the paper's bogie -----------------------------------------------------------


def _linear_closed_form(wr, T):
    """The spin offset [rad/s] of Kalker's linear law at the centred state (traction.py): per
    wheel the axle moment is ``-(f11 r0^2 dOmega + f33 s^2 (Omega + dOmega)) / v``, with ``s =
    e_axle . n`` the sine of the tread's contact angle (the spin moment about the tilted normal
    has a component about the axle: a small rolling resistance), so that two wheels balance
    ``T`` at ``dOmega = (T v / 2 - f33 s^2 Omega) / (f11 r0^2 + f33 s^2)``."""
    ev = _wheels(wr)
    w = ev.wheels[0]
    shape = wr.contact.shape
    a, b = shape.semi_axes(w.N)
    f11 = wr.G * a * b * shape.C11
    f33 = wr.G * (a * b) ** 2 * shape.C33
    s2 = math.sin(w.contact_angle) ** 2
    return (T * V / 2.0 - f33 * s2 * wr.spin) / (f11 * wr.r0**2 + f33 * s2), ev


@pytest.mark.parametrize("T", [0.0, 12.0e3, -30.0e3])
def test_linear_law_at_the_centred_state_has_the_closed_form_spin_offset(T):
    wr = BogieWheelRail(PSET, V, "linear", traction=TractionTorque([T, T]))
    expected, ev = _linear_closed_form(wr, T)
    # 1e-9 (of the spin offset at 12 kN m): the solver's tolerance is 1e-14 of the spin
    assert wr.spin_offsets[0] == pytest.approx(expected, abs=1e-9 * 0.05)
    assert wr.spin_offsets[1] == pytest.approx(expected, abs=1e-9 * 0.05)
    # the wheels' longitudinal forces carry the torque less the spin's rolling resistance:
    # 2 Tx r0 = T - 2 f33 s^2 (Omega + dOmega) / v (the closed form's own terms, 1.2 N m here)
    w = ev.wheels[0]
    a, b = wr.contact.shape.semi_axes(w.N)
    f33 = wr.G * (a * b) ** 2 * wr.contact.shape.C33
    resistance = 2.0 * f33 * math.sin(w.contact_angle) ** 2 * (wr.spin + expected) / V
    assert (ev.wheels[0].Tx + ev.wheels[1].Tx) * wr.r0 == pytest.approx(T - resistance, abs=1e-6)
    if T == 0.0:
        assert -1e-4 < wr.spin_offsets[0] < 0.0  # free rolling: the spin's small braking


@pytest.mark.parametrize("law", creep_laws.NAMES)
@pytest.mark.parametrize("T", [12.0e3, -25.0e3])
def test_every_law_carries_the_torque_by_its_longitudinal_forces(law, T):
    # sum over a wheelset's wheels of Tx r = T (the pitch balance TR1 read off the wheels'
    # forces); to 10 N m, the terms this sum leaves out: the normal forces' lever about the
    # axle in yaw (N psi r0 tan(delta), about 2 N m per wheel at 0.5 mrad) and the spin
    # moment's share about the axle (1.2 N m for the linear law, less for the others)
    wr = BogieWheelRail(PSET, V, law, traction=TractionTorque([T, 0.5 * T]))
    ev = _wheels(wr, y=0.002, psi=0.0005)
    for i, share in ((0, 1.0), (2, 0.5)):
        left, right = ev.wheels[i], ev.wheels[i + 1]
        moment = left.Tx * left.rolling_radius + right.Tx * right.rolling_radius
        assert moment == pytest.approx(share * T, abs=10.0)


def test_zero_torque_is_free_rolling():
    # at the centred state the free-rolling spin is the prescribed one to 2e-7 (the linear
    # closed form above: the spin's rolling resistance), so the forces are the plain ones
    plain = BogieWheelRail(PSET, V, "johnson_vermeulen", fast=False)
    free = BogieWheelRail(PSET, V, "johnson_vermeulen", traction=TractionTorque([0.0, 0.0]))
    Q0 = plain.generalized_forces(0.0, 0.0, 0.0, 0.0)
    assert free.generalized_forces(0.0, 0.0, 0.0, 0.0) == pytest.approx(Q0, abs=1e-6)
    assert all(abs(d) < 2e-7 * free.spin for d in free.spin_offsets)
    # displaced, the free-rolling wheelset's longitudinal forces cancel about its axle, to the
    # 10 N m of the terms the sum leaves out (previous test)
    ev = _wheels(free, y=0.003, psi=0.0005)
    for i in (0, 2):
        left, right = ev.wheels[i], ev.wheels[i + 1]
        assert abs(left.Tx) * free.r0 > 1e3  # a real longitudinal creep force on each wheel
        assert abs(left.Tx * left.rolling_radius + right.Tx * right.rolling_radius) < 10.0


def test_the_two_plain_paths_agree():
    wr = BogieWheelRail(PSET, V, "johnson_vermeulen", traction=TractionTorque([2.0e4, 1.0e4]))
    Q = wr.generalized_forces_python(0.002, 0.0005, 0.01, -0.002)
    ev = wr.evaluate_python(0.002, 0.0005, 0.01, -0.002)
    assert (ev.Qy, ev.Qpsi) == pytest.approx(Q, rel=1e-10)  # the two plain paths' algebra


def test_jv_adhesion_limit_is_twice_mu_n_r0():
    # Johnson-Vermeulen saturates at mu N: the limit torque is 2 mu N r0 (the wheelset's two
    # wheels, no lateral creep at the centred state)
    wr = BogieWheelRail(PSET, V, "johnson_vermeulen", traction=TractionTorque([1.0, 1.0]))
    N = _wheels(wr).wheels[0].N
    limit = 2.0 * PSET.wheel_rail.friction_coefficient * N * wr.r0
    ok = BogieWheelRail(PSET, V, "johnson_vermeulen", traction=TractionTorque([0.999 * limit] * 2))
    ev = _wheels(ok)
    # 1e-4: the tread's spin creepage takes a small share of the saturated force
    assert ev.wheels[0].Tx / N == pytest.approx(0.999 * PSET.wheel_rail.friction_coefficient, 1e-4)
    over = BogieWheelRail(
        PSET, V, "johnson_vermeulen", traction=TractionTorque([1.001 * limit] * 2)
    )
    with pytest.raises(AdhesionLimitError, match="wheelset 1"):
        _wheels(over)


def test_polach_wet_adhesion_limit_is_the_peak_of_its_creep_curve():
    # the limit torque the solver finds against the peak of Polach's own creep curve Tx(xi)
    # at the same contact (a scan of the law, independent of the solver)
    mu0, params = polach_parameter_set("wet")
    wr_pset = dataclasses.replace(
        PSET, wheel_rail=dataclasses.replace(PSET.wheel_rail, friction_coefficient=mu0)
    )
    law = creep_laws.Selection("polach", params)
    probe = BogieWheelRail(wr_pset, V, law, traction=TractionTorque([1.0, 1.0]))
    w = _wheels(probe).wheels[0]
    shape = probe.contact.shape
    a, b = shape.semi_axes(w.N)
    xi = np.geomspace(1e-4, 0.5, 4000)
    fx = [
        creep_laws.get(law).forces(
            -x,
            0.0,
            0.0,
            w.N,
            a,
            b,
            probe.G,
            shape.C11,
            shape.C22,
            shape.C23,
            shape.C33,
            mu0,
            V,
            creep_laws.get(law).params(),
        )[0]
        for x in xi
    ]
    k = int(np.argmax(fx))
    assert 0 < k < xi.size - 1  # a peak inside the scan: the friction falls beyond it
    peak = 2.0 * fx[k] * probe.r0
    below = BogieWheelRail(wr_pset, V, law, traction=TractionTorque([0.995 * peak] * 2))
    _wheels(below)
    assert below.spin_offsets[0] * probe.r0 / V < xi[k]  # the adhesion branch
    above = BogieWheelRail(wr_pset, V, law, traction=TractionTorque([1.005 * peak] * 2))
    # 0.5 %: the scan's resolution near the flat peak and the cone's small spin creepage
    with pytest.raises(AdhesionLimitError):
        _wheels(above)


# -- the torque table -----------------------------------------------------------------------------


def test_torque_table_is_linear_between_rows_and_held_outside():
    tt = TractionTorque([1000.0, -500.0], time=[1.0, 3.0], factor=[0.0, 2.0])
    assert tt.at(0.0) == (0.0, -0.0)
    assert tt.at(2.0) == pytest.approx((1000.0, -500.0))
    assert tt.at(10.0) == pytest.approx((2000.0, -1000.0))
    assert tt.largest() == 2000.0
    assert TractionTorque([7.0]).at(123.0) == (7.0,)


@pytest.mark.parametrize(
    "kwargs, problem",
    [
        ({"torque": [math.nan]}, "finite"),
        ({"torque": [1.0], "time": [0.0, 1.0]}, "together"),
        ({"torque": [1.0], "time": [1.0, 0.0], "factor": [0.0, 1.0]}, "increase"),
        ({"torque": [1.0], "time": [0.0, 1.0], "factor": [0.0]}, "same length"),
    ],
)
def test_bad_tables_are_refused(kwargs, problem):
    with pytest.raises(ValueError, match=problem):
        TractionTorque(**kwargs)


def test_wheelset_count_must_match():
    with pytest.raises(ValueError, match="3 torques for 2 wheelsets"):
        BogieWheelRail(PSET, V, "linear", traction=TractionTorque([1.0, 2.0, 3.0]))


# -- the compiled kernel (models/physics/fast_traction.py) ---------------------------------------

STATES = [(0.0, 0.0, 0.0, 0.0), (0.002, 0.0005, 0.01, -0.002), (-0.004, -0.001, -0.02, 0.003)]


@pytest.mark.parametrize("law", creep_laws.NAMES)
@pytest.mark.parametrize("torques", [(2.0e4, 1.0e4), (-3.0e4, 0.0)])
def test_kernel_agrees_with_the_plain_path(law, torques):
    fast = BogieWheelRail(PSET, V, law, traction=TractionTorque(torques))
    plain = BogieWheelRail(PSET, V, law, fast=False, traction=TractionTorque(torques))
    assert fast.fast
    for state in STATES:
        Qf = fast.generalized_forces(*state)
        Qp = plain.generalized_forces(*state)
        # 1e-9: both solve TR1 to 1e-14 of the spin with the same Brent's method, from
        # different warm starts; the kernels' own agreement without traction is 1e-10
        assert Qf == pytest.approx(Qp, rel=1e-9, abs=1e-6)
        assert fast.kernel_spin_offsets == pytest.approx(plain.spin_offsets, rel=1e-9, abs=1e-12)
        ev_f = fast.evaluate(*state)
        ev_p = plain.evaluate(*state)
        for wf, wp in zip(ev_f.wheels, ev_p.wheels):
            assert (wf.Tx, wf.Ty, wf.Mz) == pytest.approx((wp.Tx, wp.Ty, wp.Mz), rel=1e-9, abs=1e-6)


def test_kernel_hands_the_adhesion_limit_to_the_plain_path():
    # the kernel reports a status; the plain path then raises with its message
    wr = BogieWheelRail(PSET, V, "johnson_vermeulen", traction=TractionTorque([6.0e4, 0.0]))
    assert wr.fast
    with pytest.raises(AdhesionLimitError, match="wheelset 1"):
        wr.generalized_forces(0.0, 0.0, 0.0, 0.0)


def test_kernel_reads_the_torque_table_at_the_call_time():
    tt = TractionTorque([1.0e4, 1.0e4], time=[0.0, 1.0], factor=[0.0, 2.0])
    fast = BogieWheelRail(PSET, V, "polach", traction=tt)
    const = BogieWheelRail(PSET, V, "polach", traction=TractionTorque([1.0e4, 1.0e4]))
    ev = fast.evaluate(0.001, 0.0, 0.0, 0.0, None, 0.5)  # factor 1: the constant torque's
    ev_c = const.evaluate(0.001, 0.0, 0.0, 0.0)
    assert ev.wheels[0].Tx == pytest.approx(ev_c.wheels[0].Tx, rel=1e-9)


@pytest.mark.slow  # two 2 s runs, about 1 s
def test_reduced_model_with_a_constant_torque_keeps_its_compiled_integrator():
    # a constant torque sits in the kernel's parameters, so the fused right-hand side and the
    # compiled Radau run; against scipy's Radau on the plain forces
    x0 = InitialValues(0.005, 0.0, 0.0, 0.0)
    runs = {}
    for fast in (None, False):
        model = ReducedBogieModel(
            PSET,
            100 / 3.6,
            "suspended",
            "polach",
            fast=fast,
            traction=TractionTorque([2.0e4, 1.0e4]),
        )
        runs[fast] = model.simulate(x0, 2.0, 0.01, 1e-8, 1e-10, math.inf)
    assert runs[None].stats["integrator"] == "compiled Radau IIA"
    assert runs[False].stats["integrator"] == "scipy Radau"
    # 1e-8 m: two Radau integrators at rtol 1e-8, atol 1e-10 on the same forces
    assert np.max(np.abs(runs[None].y - runs[False].y)) < 1e-8


def test_curved_track_traction_kernel_and_plain_paths_agree():
    # the curved-track kernel solves the spin too; against the two plain paths (floats and
    # vectors), and the wheelsets' Tx r against the torque
    track = tk.SectionTrack(
        [
            tk.straight(50.0),
            tk.transition(60.0),
            tk.curve(200.0, 600.0, 0.1, "left"),
            tk.transition(60.0),
            tk.straight(50.0),
        ]
    )
    torque = TractionTorque([1.5e4, -1.0e4])
    wr = BogieWheelRail(PSET, V, "johnson_vermeulen", track=track, fast=False, traction=torque)
    fast = BogieWheelRail(PSET, V, "johnson_vermeulen", track=track, traction=torque)
    assert fast.fast
    s = 200.0  # in the curve
    Q = wr.generalized_forces(0.004, 0.002, 0.0, 0.0, s)
    ev = wr.evaluate_python(0.004, 0.002, 0.0, 0.0, s)
    assert (ev.Qy, ev.Qpsi) == pytest.approx(Q, rel=1e-9)  # the two algebras, one solve each
    # the kernel: the same solve (1e-9 as on straight track)
    assert fast.generalized_forces(0.004, 0.002, 0.0, 0.0, s) == pytest.approx(Q, rel=1e-9)
    assert fast.kernel_spin_offsets == pytest.approx(wr.spin_offsets, rel=1e-9)
    for i, T in ((0, 1.5e4), (2, -1.0e4)):
        left, right = ev.wheels[i], ev.wheels[i + 1]
        moment = left.Tx * left.rolling_radius + right.Tx * right.rolling_radius
        # besides the 10 N m above: a wheelset yawed by psi_r against its rails turns its axle,
        # so that the curving's lateral creep forces Ty get the lever r0 sin(psi_r) about it
        # (1.1: the estimate leaves out the contact angle's cosine and the rolling radii)
        lateral = (abs(left.Ty) + abs(right.Ty)) * wr.r0 * abs(math.sin(ev.wheelset_yaw[i // 2]))
        assert moment == pytest.approx(T, abs=10.0 + 1.1 * lateral)
