"""The compiled multibody wheel-rail kernel (bogiesim.models.physics.fast_multibody_contact) against the plain path.

``WheelsetRailForces.generalized_forces`` runs the kernel when ``fast`` (default with numba);
``generalized_forces_python`` is the plain (reference) path. Same equations, so the same forces
to round-off (1e-10 relative) over a grid of wheelset states (in contact, one wheel lifted, both
lifted; saturated and unsaturated creep), both creep laws, with and without normal damping and
the spin's gyroscopic moment; every failure of the kernel ends in the plain path's exception,
and the multibody model's force function still records a non-finite state as before.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bogiesim.contact_user.geometry import ContactSolverError
from bogiesim.models.io.parameters import load_parameter_set
from bogiesim.models.physics import fast_multibody_contact as fmc
from bogiesim.models.physics.multibody_contact import WheelsetRailForces
from bogiesim.models.physics.wheel_rail import numba_available

PSET = load_parameter_set("paper_locomotive_bogie")
V = 150.0 / 3.6
LAWS = ("johnson_vermeulen", "linear")
SPIN_RADIUS = 0.625 - 1.05e-4  # r0 + the static sink of the multibody model [m]
I_SPIN = 112.0  # a wheelset's spin inertia [kg m^2]
SUNK = -1.05e-4  # about the static sink: both wheels in contact [m]
# q = [x, y, z, rx, ry, rz], q_t: beyond the 9 mm flange clearance; z from 0.3 mm into the rails
# to 0.3 mm above them; roll up to 1 mrad (lifts one wheel by ~0.75 mm); rates of hunting and of
# the ~200 Hz vertical bounce
Q_LOW = [-1.0, -0.012, -3.0e-4, -1.0e-3, -0.01, -0.01]
Q_HIGH = [1.0, 0.012, 3.0e-4, 1.0e-3, 0.01, 0.01]
QT_LOW = [-0.5, -0.3, -0.05, -0.2, -0.2, -0.15]
QT_HIGH = [0.5, 0.3, 0.05, 0.2, 0.2, 0.15]
# 1e-10 relative: the same float operations in the same order; only libm's last bit (hypot: 0.7 %
# of arguments) differs, which is 1e-16 relative, so 1e-10 leaves a margin of 1e6
RTOL = 1e-10
# 1e-6 N (N m) absolute: Fy and Q_rz cancel between the wheels near the centre; 1e-6 N is 1e-11
# of a wheel load (~1e5 N), and the relative bound holds wherever a component does not cancel
ATOL = 1e-6


def grid(n=400, seed=3):
    rng = np.random.default_rng(seed)
    states = [
        (list(q), list(qt))
        for q, qt in zip(rng.uniform(Q_LOW, Q_HIGH, (n, 6)), rng.uniform(QT_LOW, QT_HIGH, (n, 6)))
    ]
    zero = [0.0] * 6
    states += [
        ([0.0, 0.0, SUNK, 0.0, 0.0, 0.0], zero),  # centred, at rest
        ([0.0, 0.005, SUNK, 0.0, 0.0, 0.0], zero),  # pure displacements
        ([0.0, 0.0, SUNK, 0.0, 0.0, 0.004], zero),
        ([0.0, 0.0, SUNK, 0.0, 0.0, 0.0], [0.0, 0.01, 0.0, 0.0, 0.0, 0.0]),  # pure rates
        ([0.0, 0.0, SUNK, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 0.01]),
        ([0.0, 0.0, SUNK, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.05, 0.0, 0.0]),
        ([0.0, 0.0, SUNK, 2e-3, 0.0, 0.0], [0.0, 0.0, 0.01, 0.0, 0.0, 0.0]),  # right wheel only
        ([0.0, 0.0, SUNK, -2e-3, 0.0, 0.0], [0.0, 0.0, 0.01, 0.0, 0.0, 0.0]),  # left wheel only
        ([0.0, 0.0, 1e-3, 0.0, 0.0, 0.0], [0.0, 0.1, 0.0, 0.1, 0.0, 0.1]),  # both lifted
        ([0.0, 0.0, SUNK, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0, 0.0, 0.0]),  # saturated
    ]
    return states


def _forces(law, damping, inertia, fast):
    return WheelsetRailForces(PSET, V, law, damping, SPIN_RADIUS, spin_inertia=inertia, fast=fast)


CASES = [(law, d, i) for law in LAWS for d in (0.0, 1e5) for i in (0.0, I_SPIN)]


@pytest.fixture(params=CASES, ids=[f"{law}-d{d:g}-I{i:g}" for law, d, i in CASES])
def pair(request):
    law, damping, inertia = request.param
    # fast=True: the kernel, compiled when numba is installed, else the same code interpreted
    return _forces(law, damping, inertia, True), _forces(law, damping, inertia, False)


def test_fast_forces_equal_the_python_forces_over_a_grid(pair):
    fast, plain = pair
    assert fast.fast and not plain.fast and not hasattr(plain, "_kernel")
    contacts = set()
    saturated = 0
    for q, q_t in grid():
        Q = fast.fast_forces(q, q_t)
        assert Q is not None, (q, q_t)  # the kernel itself, no fallback
        ref = plain.generalized_forces(q, q_t)
        np.testing.assert_allclose(Q, ref, rtol=RTOL, atol=ATOL)
        np.testing.assert_allclose(fast.generalized_forces(q, q_t), ref, rtol=RTOL, atol=ATOL)
        # the plain path of the fast object is the plain object's: the same code, equal
        np.testing.assert_allclose(fast.generalized_forces_python(q, q_t), ref, rtol=0, atol=0)
        _, wheels, _ = plain.evaluate(q, q_t)
        contacts.add(tuple(w[0] > 0.0 for w in wheels))
        if plain.law.name == "johnson_vermeulen":
            saturated += any(
                w[0] > 0.0 and math.hypot(w[2], w[3]) > 0.99 * 0.4 * w[0] for w in wheels
            )
    # the grid covers both wheels in contact, either one lifted, both lifted
    assert contacts == {(True, True), (True, False), (False, True), (False, False)}
    assert saturated > 0 or plain.law.name != "johnson_vermeulen"


def test_lifted_wheelset_has_no_force():
    """Both wheels above the rails: no force; only the gyroscopic moment (exactly as plain)."""
    q, q_t = [0.0, 0.001, 1e-3, 0.0, 0.0, 0.002], [0.1, 0.1, 0.0, 0.1, 0.0, 0.1]
    for law in LAWS:
        assert _forces(law, 1e5, 0.0, True).generalized_forces(q, q_t) == [0.0] * 6
        fast = _forces(law, 1e5, I_SPIN, True).generalized_forces(q, q_t)
        assert fast[:3] == [0.0] * 3 and any(fast[3:])
        # the same products in the same order: equal to the last bit
        assert fast == _forces(law, 1e5, I_SPIN, False).generalized_forces(q, q_t)


def test_results_are_lists_of_floats_and_accept_ints_and_numpy():
    fast = _forces("johnson_vermeulen", 1e5, 0.0, True)
    ref = fast.generalized_forces_python([0.0, 0.001, SUNK, 0.0, 0.0, 0.0], [0.0] * 6)
    for q, q_t in (
        ([0, 0.001, SUNK, 0, 0, 0], [0] * 6),
        (np.array([0.0, 0.001, SUNK, 0.0, 0.0, 0.0]), np.zeros(6)),
    ):
        Q = fast.generalized_forces(q, q_t)
        assert isinstance(Q, list) and all(isinstance(v, float) for v in Q)
        np.testing.assert_allclose(Q, ref, rtol=RTOL, atol=ATOL)
    assert isinstance(fast.fast_forces([0.0] * 6, [0.0] * 6), tuple)


def test_details_and_evaluate_stay_on_the_plain_path():
    fast = _forces("johnson_vermeulen", 1e5, I_SPIN, True)
    plain = _forces("johnson_vermeulen", 1e5, I_SPIN, False)
    q, q_t = [0.0, 0.003, SUNK, 2e-4, 0.0, 0.002], [0.0, 0.05, 0.001, 0.01, 0.0, 0.02]
    # equal: both run the plain path
    assert fast.evaluate(q, q_t) == plain.evaluate(q, q_t)
    assert fast.generalized_forces(q, q_t, details=True) == plain.evaluate(q, q_t)


@pytest.mark.parametrize(
    "q, status",
    [
        ([0.0, 0.0, SUNK, 0.0, 0.0, 0.25], fmc.ERR_RANGE),  # yaw beyond MAX_ABS_YAW = 0.2 rad
        ([0.0, 0.0, SUNK, 0.0, 0.0, -0.21], fmc.ERR_RANGE),  # and to the other side
        ([0.0, 0.08, SUNK, 0.0, 0.0, 0.0], fmc.ERR_TREAD),  # contact off the 60 mm tread
        ([0.0, -0.07, SUNK, 0.0, 0.0, 0.0], fmc.ERR_TREAD),
    ],
)
def test_contact_failure_raises_the_python_paths_exception(q, status):
    fast = _forces("johnson_vermeulen", 1e5, 0.0, True)
    plain = _forces("johnson_vermeulen", 1e5, 0.0, False)
    Q, got = fast._kernel(*q, *[0.0] * 6, fast._kernel_parameters)
    assert got == status and Q == (0.0,) * 6
    assert fast.fast_forces(q, [0.0] * 6) is None
    with pytest.raises(ContactSolverError) as a:
        fast.generalized_forces(q, [0.0] * 6)
    with pytest.raises(ContactSolverError) as b:
        plain.generalized_forces(q, [0.0] * 6)
    assert str(a.value) == str(b.value)
    # and the kernel goes on after a failure
    ok = [0.0, 0.002, SUNK, 0.0, 0.0, 0.0]
    np.testing.assert_allclose(
        fast.fast_forces(ok, [0.0] * 6),
        plain.generalized_forces(ok, [0.0] * 6),
        rtol=RTOL,
        atol=ATOL,
    )


def test_no_tangency_is_a_status():
    """A cone so steep that the rail line cannot touch it at this yaw and roll (|a| >= 1)."""
    fast = _forces("linear", 0.0, 0.0, True)
    P = fast._kernel_parameters.copy()
    P[fmc.P_CONE_SLOPE] = 20.0
    _, status = fast._kernel(0.0, 0.0, SUNK, 0.1, 0.0, 0.15, *[0.0] * 6, P)
    assert status == fmc.ERR_TANGENCY


def test_non_finite_state_and_forces_give_the_python_paths_result():
    for law in LAWS:
        fast = _forces(law, 1e5, 0.0, True)
        plain = _forces(law, 1e5, 0.0, False)
        P = fast._kernel_parameters
        for k in range(12):  # every coordinate and rate is checked
            x = [0.0, 0.001, SUNK, 0.0, 0.0, 0.0] + [0.0] * 6
            x[k] = math.nan
            assert fast._kernel(*x, P)[1] == fmc.ERR_STATE
            x[k] = -math.inf
            assert fast._kernel(*x, P)[1] == fmc.ERR_STATE
        # a NaN rate: both paths return the same non-finite numbers (NaN where NaN)
        q, q_t = [0.0, 0.001, SUNK, 0.0, 0.0, 0.0], [0.0, math.nan, 0.0, 0.0, 0.0, 0.0]
        np.testing.assert_array_equal(
            fast.generalized_forces(q, q_t), plain.generalized_forces(q, q_t)
        )
        # a finite but absurd rate overflows the creep force: ERR_NONFINITE, plain's result
        q_t = [1e306, 0.0, 0.0, 0.0, 0.0, 0.0]
        assert fast._kernel(*q, *q_t, P)[1] == fmc.ERR_NONFINITE
        a, b = fast.generalized_forces(q, q_t), plain.generalized_forces(q, q_t)
        assert not all(map(math.isfinite, b))
        np.testing.assert_array_equal(a, b)


def test_interpreted_kernel_equals_the_compiled_one():
    """The kernel as plain Python (numba's py_func; what runs without numba) gives the same."""
    fast = _forces("johnson_vermeulen", 1e5, I_SPIN, True)
    kernel = getattr(fmc.wheelset_forces_kernel, "py_func", fmc.wheelset_forces_kernel)
    for q, q_t in grid(50, seed=9):
        a, sa = kernel(*q, *q_t, fast._kernel_parameters)
        b, sb = fmc.wheelset_forces_kernel(*q, *q_t, fast._kernel_parameters)
        assert sa == sb == fmc.OK
        # the same float operations; only libm's last bit (pow, trigonometry) may differ
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-9)


def test_default_is_the_kernel_when_numba_is_installed():
    forces = WheelsetRailForces(PSET, V, "linear", 0.0)
    assert forces.fast == numba_available()
    assert fmc.HAVE_NUMBA == numba_available()


@pytest.mark.slow  # over 0.8 s: the inner loop (pytest -m "not slow") stays under 60 s
def test_bogiesim_no_numba_switches_the_kernel_off():
    root = Path(__file__).resolve().parents[3]
    code = """if True:
        import json
        from bogiesim.models.physics import fast_multibody_contact as fmc
        from bogiesim.models.physics.multibody_contact import WheelsetRailForces
        from bogiesim.models.io.parameters import load_parameter_set
        pset = load_parameter_set("paper_locomotive_bogie")
        default = WheelsetRailForces(pset, 41.0, "johnson_vermeulen", 1e5)
        forced = WheelsetRailForces(pset, 41.0, "johnson_vermeulen", 1e5, fast=True)
        q, q_t = [0.0, 0.002, -1e-4, 1e-4, 0.0, 0.001], [0.1, 0.02, 0.001, 0.01, 0.0, 0.01]
        print(json.dumps({"have_numba": fmc.HAVE_NUMBA, "fast": default.fast,
                          "kernel": hasattr(default, "_kernel"),
                          "plain": default.generalized_forces(q, q_t),
                          "interpreted": forced.generalized_forces(q, q_t),
                          "via_kernel": forced.fast_forces(q, q_t) is not None}))
    """
    env = dict(os.environ, BOGIESIM_NO_NUMBA="1")
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        check=True,
        timeout=120,
    )
    r = json.loads(out.stdout.strip().splitlines()[-1])
    assert r["have_numba"] is False and r["fast"] is False and r["kernel"] is False
    assert r["via_kernel"] is True
    np.testing.assert_allclose(r["interpreted"], r["plain"], rtol=RTOL, atol=ATOL)


# -- the multibody model's force function ----------------------------------------------------
@pytest.fixture(scope="module")
def vehicle():
    from bogiesim.models.io.multibody_options import MultibodyOptions
    from bogiesim.models.variants.multibody import MultibodyVehicle

    return MultibodyVehicle(
        PSET, V, "suspended", "johnson_vermeulen", MultibodyOptions("flexible", "fixed", 1, 1e5)
    )


def test_model_force_function_uses_the_kernel(vehicle):
    forces = vehicle._ws_forces[0]
    assert forces.fast == numba_available()
    q, q_t = [0.0, 0.002, vehicle._sink, 0.0, 0.0, 0.001], [0.0, 0.01, 0.0, 0.0, 0.0, 0.0]
    Q = vehicle._wheelset_forces(0, q, q_t)
    np.testing.assert_allclose(Q, forces.generalized_forces_python(q, q_t), rtol=RTOL, atol=ATOL)


def test_model_records_a_non_finite_state_as_before(vehicle):
    from bogiesim.models.io.results import STATUS_CONTACT, STATUS_NONFINITE
    from bogiesim.models.variants.exudyn_common import NonFiniteError as _NonFiniteError

    ok = [0.0, 0.002, vehicle._sink, 0.0, 0.0, 0.0]
    for k in range(12):  # x and pitch too, which the forces ignore
        x = ok + [0.0] * 6
        x[k] = math.nan
        vehicle._failure = None
        with pytest.raises(_NonFiniteError, match="non-finite state"):
            vehicle._wheelset_forces(0, x[:6], x[6:])
        assert vehicle._failure == (STATUS_NONFINITE, "state became NaN or infinite")
    # a contact failure: the plain path's exception and STATUS_CONTACT
    vehicle._failure = None
    with pytest.raises(ContactSolverError, match="tread"):
        vehicle._wheelset_forces(0, [0.0, 0.08, vehicle._sink, 0.0, 0.0, 0.0], [0.0] * 6)
    assert vehicle._failure[0] == STATUS_CONTACT and "tread" in vehicle._failure[1]
    # non-finite forces from a finite state
    vehicle._failure = None
    with pytest.raises(_NonFiniteError, match="non-finite wheel-rail forces"):
        vehicle._wheelset_forces(0, ok, [1e306, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert vehicle._failure == (STATUS_NONFINITE, "wheel-rail forces became NaN or infinite")
    # the cheap check: a finite state whose sum overflows is no failure
    vehicle._failure = None
    vehicle._check_finite([1e308, 1e308, 0.0], "state")
    assert vehicle._failure is None
    vehicle._failure = None


def test_a_run_with_non_finite_forces_stops_with_the_nonfinite_status(monkeypatch):
    from bogiesim.models.io.multibody_options import MultibodyOptions
    from bogiesim.models.io.results import STATUS_NONFINITE
    from bogiesim.models.io.scenario import InitialValues
    from bogiesim.models.variants.multibody import MultibodyVehicle

    model = MultibodyVehicle(
        PSET, V, "suspended", "johnson_vermeulen", MultibodyOptions("flexible", "fixed", 1, 1e5)
    )
    forces = model._ws_forces[0]
    calls = {"n": 0}
    fast_forces, plain_forces = forces.fast_forces, forces.generalized_forces_python

    def kernel_fails_later(q, q_t):  # after 200 calls the kernel (if any) hands over to the
        calls["n"] += 1  # plain path, which then returns NaN
        return fast_forces(q, q_t) if calls["n"] < 200 else None

    def plain_nan_later(q, q_t):
        return plain_forces(q, q_t) if calls["n"] < 200 else [math.nan] * 6

    monkeypatch.setattr(forces, "fast_forces", kernel_fails_later)
    monkeypatch.setattr(forces, "generalized_forces_python", plain_nan_later)
    run = model.simulate(InitialValues(0.005, 0.0, 0.0, 0.0), 0.5, 0.01)
    assert calls["n"] >= 200
    assert run.status == STATUS_NONFINITE
    assert run.message == "wheel-rail forces became NaN or infinite"
    assert run.stop_time is not None and run.stop_time < 0.5
    assert len(run.t) > 1 and np.all(np.isfinite(run.y))


# -- traction torques (models/physics/traction.py, fast_traction.py) ------------------------------


@pytest.mark.parametrize("law", ["johnson_vermeulen", "polach"])
@pytest.mark.parametrize("damping", [0.0, 1e5])
def test_kernel_with_a_torque_equals_the_plain_path(law, damping):
    fast = _forces(law, damping, I_SPIN, True)
    plain = _forces(law, damping, I_SPIN, False)
    solved = 0
    for k, (q, q_t) in enumerate(grid(60, seed=5)):
        torque = (-1.0) ** k * 1.5e4
        try:
            ref = plain.generalized_forces(q, q_t, torque=torque)
        except ContactSolverError:  # off the tread, or the adhesion limit (a lifted wheel)
            assert fast.fast_forces(q, q_t, torque=torque) is None  # the kernel's status
            continue
        Q = fast.fast_forces(q, q_t, torque=torque)
        assert Q is not None, (q, q_t)
        # 1e-9: both solve the pitch balance to 1e-14 of the spin with the same Brent's method,
        # from different warm starts (the straight-track kernels' bound, test_traction.py)
        np.testing.assert_allclose(Q, ref, rtol=1e-9, atol=1e-5)
        assert fast.kernel_spin_offset == pytest.approx(plain.spin_offset, rel=1e-9, abs=1e-12)
        solved += 1
    assert solved > 30
    # without a torque the kernel is the prescribed spin's again
    q, q_t = grid()[-10]
    np.testing.assert_allclose(
        fast.fast_forces(q, q_t), plain.generalized_forces(q, q_t), rtol=RTOL, atol=ATOL
    )
