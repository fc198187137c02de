"""The compiled wheel-rail kernel (bogiesim.models.physics.fast_wheel_rail) against the plain Python paths.

``BogieWheelRail.generalized_forces`` and ``.evaluate`` run the kernel when ``fast`` (default
with numba); ``generalized_forces_python`` and ``evaluate_python`` are the plain paths. Same
equations, so the same forces to round-off (1e-10 relative) over a grid of states, speeds and
both creep laws; every failure of the kernel ends in the plain path's exception.
"""

import math

import numpy as np
import pytest

from bogiesim.contact_user.geometry import ContactSolverError
from bogiesim.models.io.parameters import load_parameter_set
from bogiesim.models.physics.wheel_rail import BogieWheelRail, numba_available

PSET = load_parameter_set("paper_locomotive_bogie")
SPEEDS = (5 / 3.6, 50 / 3.6, 200 / 3.6)  # the benchmark cases' speeds [m/s]
LAWS = ("johnson_vermeulen", "linear")
# y, psi, dy, dpsi: beyond the 9 mm flange clearance, yaw and rates of hunting at 200 km/h
LOW, HIGH = [-0.012, -0.006, -0.3, -0.15], [0.012, 0.006, 0.3, 0.15]


def grid(n=300, seed=11):
    rng = np.random.default_rng(seed)
    states = list(rng.uniform(LOW, HIGH, size=(n, 4)))
    # the centred position, pure displacements, pure rates
    states += [
        np.zeros(4),
        np.array([0.005, 0, 0, 0]),
        np.array([0, 0.002, 0, 0]),
        np.array([0, 0, 0.01, 0]),
        np.array([0, 0, 0, 0.01]),
    ]
    return states


@pytest.fixture(
    params=[(v, law) for v in SPEEDS for law in LAWS],
    ids=[f"{v * 3.6:g}kmh-{law}" for v in SPEEDS for law in LAWS],
)
def pair(request):
    v, law = request.param
    # fast=True: the kernel, compiled when numba is installed, else the same code interpreted
    return BogieWheelRail(PSET, v, law, fast=True), BogieWheelRail(PSET, v, law, fast=False)


def test_fast_forces_equal_the_python_forces_over_a_grid(pair):
    fast, plain = pair
    assert fast.fast and not plain.fast
    for s in grid():
        a = np.array(fast.generalized_forces(*s))
        b = np.array(plain.generalized_forces(*s))
        c = np.array(fast.generalized_forces_python(*s))
        # 1e-10 relative, 1e-6 N (N m) absolute for the forces that cancel at the centre
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-6)
        np.testing.assert_allclose(a, c, rtol=1e-10, atol=1e-6)


def test_fast_evaluate_equals_the_python_evaluate_over_a_grid(pair):
    fast, _ = pair
    for s in grid(60, seed=5):
        a = fast.evaluate(*s)
        b = fast.evaluate_python(*s)
        assert a.Qy == pytest.approx(b.Qy, rel=1e-10, abs=1e-6)
        assert a.Qpsi == pytest.approx(b.Qpsi, rel=1e-10, abs=1e-6)
        for name in ("wheelset_lateral", "wheelset_roll", "wheelset_z"):
            np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-10, atol=1e-16)
        assert len(a.wheels) == len(b.wheels) == 4
        for wa, wb in zip(a.wheels, b.wheels):
            assert (wa.wheelset, wa.side) == (wb.wheelset, wb.side)
            # creepages vanish at the centre: absolute floor = round-off of v - Omega r
            for name in ("gamma1", "gamma2", "gamma6"):
                assert getattr(wa, name) == pytest.approx(getattr(wb, name), rel=1e-10, abs=1e-14)
            for name in ("Tx", "Ty", "Mz", "N"):
                assert getattr(wa, name) == pytest.approx(getattr(wb, name), rel=1e-10, abs=1e-6)
            assert wa.rolling_radius == pytest.approx(wb.rolling_radius, rel=1e-12)
            assert wa.contact_angle == pytest.approx(wb.contact_angle, rel=1e-10)
            np.testing.assert_allclose(wa.force, wb.force, rtol=1e-10, atol=1e-6)
            assert all(isinstance(getattr(wa, n), float) for n in ("gamma1", "Tx", "N"))


def test_integer_and_numpy_arguments():
    wr = BogieWheelRail(PSET, 50 / 3.6, "johnson_vermeulen", fast=True)
    ref = wr.generalized_forces_python(0.001, 0.0, 0.0, 0.0)
    for args in ((0.001, 0, 0, 0), tuple(np.array([0.001, 0.0, 0.0, 0.0]))):
        np.testing.assert_allclose(wr.generalized_forces(*args), ref, rtol=1e-10)
    assert all(isinstance(q, float) for q in wr.generalized_forces(0.001, 0, 0, 0))


def test_contact_failure_raises_the_python_paths_exception():
    fast = BogieWheelRail(PSET, 50 / 3.6, "johnson_vermeulen", fast=True)
    plain = BogieWheelRail(PSET, 50 / 3.6, "johnson_vermeulen", fast=False)
    for state in [(0.0, 0.05, 0.0, 0.0), (0.07, 0.0, 0.0, 0.0), (0.0, 0.3, 0.0, 0.0)]:
        with pytest.raises(ContactSolverError) as a:
            fast.generalized_forces(*state)
        with pytest.raises(ContactSolverError) as b:
            plain.generalized_forces(*state)
        assert str(a.value) == str(b.value)
        with pytest.raises(ContactSolverError):
            fast.evaluate(*state)
    # and the kernel goes on after a failure
    np.testing.assert_allclose(
        fast.generalized_forces(0.002, 0.0, 0.0, 0.0),
        plain.generalized_forces(0.002, 0.0, 0.0, 0.0),
        rtol=1e-10,
    )


def test_non_finite_rates_give_the_python_paths_result():
    fast = BogieWheelRail(PSET, 50 / 3.6, "linear", fast=True)
    plain = BogieWheelRail(PSET, 50 / 3.6, "linear", fast=False)
    a = fast.generalized_forces(0.001, 0.0, math.nan, 0.0)
    b = plain.generalized_forces(0.001, 0.0, math.nan, 0.0)
    assert all(math.isnan(x) for x in a) and all(math.isnan(x) for x in b)
    with pytest.raises(ContactSolverError):
        fast.generalized_forces(math.nan, 0.0, 0.0, 0.0)


def test_warm_start_reset_resets_the_kernel():
    wr = BogieWheelRail(PSET, 50 / 3.6, "johnson_vermeulen", fast=True)
    wr.generalized_forces(0.004, 0.001, 0.0, 0.0)
    assert np.all(np.isfinite(wr._kernel_warm[:2]))  # the rolls (then the traction spins)
    wr._warm = [None, None]  # as the multibody model resets it before a run
    assert np.all(np.isnan(wr._kernel_warm))


def test_default_is_the_kernel_when_numba_is_installed():
    assert BogieWheelRail(PSET, 50 / 3.6, "linear").fast == numba_available()


def test_without_fast_there_is_no_kernel():
    wr = BogieWheelRail(PSET, 50 / 3.6, "johnson_vermeulen", fast=False)
    assert not wr.fast and not hasattr(wr, "_kernel")
