"""Compiled kernel of :meth:`bogiesim.models.physics.wheel_rail.BogieWheelRail.generalized_forces` (the fast path).

The wheel-rail forces run inside every solver's force loop (the Exudyn model's user function,
the reduced model's right-hand side, the linearizations); in plain Python one evaluation of the
four wheels costs some 40 us, almost all of it interpreter overhead on a few hundred float
operations. :func:`bogie_forces_kernel` is the same computation, step by step the same formulas
as ``BogieWheelRail.generalized_forces_python`` (paper eq. 9-10 contact geometry through
:func:`bogiesim.contact_user.fast_geometry.wheelset_contact_kernel`, normal forces eq. 20-21, Hertz
semi-axes, creepages eq. 25, Kalker's linear forces eq. 23-24, Johnson-Vermeulen saturation,
generalized forces eq. 22 + 26), on floats, compiled by numba: about 1 us per call.

Seams: the contact geometry is dispatched on the contact model's kind (:func:`wheelset_patches`,
today the cone-on-line, :data:`bogiesim.contact_user.wheelset_contact.KIND_CONE`) into generic
per-patch slots, and the creep law on the registry's law id
(:func:`bogiesim.contact_user.creep_laws.compiled_patch_forces`).

It never raises: a contact failure or a non-finite result comes back as a status, and
:class:`~bogiesim.models.physics.wheel_rail.BogieWheelRail` then runs the plain Python path, which raises the
documented exception (or returns the same non-finite numbers). Tests check both paths agree to
1e-10 relative over a grid of states (``tests/unit/models/test_fast_wheel_rail.py``).

Traction (models/physics/traction.py): with torque slots in ``P`` each wheelset's spin offset
is solved from its pitch balance before its patches' forces (:func:`wheelset_spin_offset`, by
:mod:`bogiesim.models.physics.fast_traction`), its warm start in ``warm[n + i]``; the
straight- and curved-track kernels alike.

Parameter vector ``P`` (:func:`parameters`): see the ``P_*`` indices below.
"""

from __future__ import annotations

import math

import numpy as np

from bogiesim.contact_user import creep_laws
from bogiesim.contact_user import table_contact as tc
from bogiesim.contact_user.contact_table import interpolate_row
from bogiesim.contact_user.fast_geometry import (
    DPHI_DPSI,
    DPHI_DY,
    DZ_DPSI,
    DZ_DY,
    HAVE_NUMBA,
    LAT_L,
    LAT_R,
    N_OUT,
    NY_L,
    NY_R,
    NZ_L,
    NZ_R,
    OK,
    PHI,
    RHO_L,
    RHO_R,
    U_R1,
    U_R2,
    VER_L,
    VER_R,
    Z,
    jit,
    wheelset_contact_kernel,
)
from bogiesim.contact_user.geometry import NEWTON_MAX_ITER, NEWTON_TOLERANCE
from bogiesim.contact_user.wheelset_contact import FLANGE_ANGLE, KIND_CONE
from bogiesim.models.physics import fast_traction as ft
from bogiesim.models.physics import track as _track
from bogiesim.models.physics.track import (
    G_ALIGN,
    G_D,
    G_DALIGN,
    G_DD,
    G_DTHETA,
    G_KAPPA,
    G_PHI,
    N_GEOM,
    clamp_kernel,
    track_state_kernel,
    wheelset_geometry_kernel,
)

__all__ = [
    "HAVE_NUMBA",
    "parameters",
    "bogie_forces_kernel",
    "wheelset_patches",
    "new_scratch",
    "new_details",
    "ERR_NONFINITE",
    "ERR_KIND",
    "NO_DETAILS",
    "WHEELSET_SLOTS",
    "WHEEL_SLOTS",
    "WHEEL_FIELDS",
    "ERR_TRACK",
    "NO_TRACK",
    "track_block",
    "bogie_track_forces_kernel",
    "track_flange_margin",
    "frame_track_loads",
    "K_MARK",
    "K_T",
    "K_S0",
    "K_V",
    "K_S",
    "K_G",
    "K_MASS",
    "K_INERTIA",
    "K_CLEAR",
    "K_NWS",
    "K_TRANSFER",
    "K_WORK",
    "W_FRAME",
    "W_GEOM",
    "block_work",
]

#: extra statuses of :func:`bogie_forces_kernel`: the forces are not finite; an unknown contact
#: kind; a wheelset outside the contact table
ERR_NONFINITE = 10
ERR_KIND = 11
ERR_TABLE_RANGE = 12
#: a wheelset (or the bogie centre) is off the track's layout
ERR_TRACK = 13

#: the registry's compiled creep laws, dispatched on the law id
patch_forces = creep_laws.compiled_patch_forces()

# fixed slots of the parameter vector; then the contact model's parameters
# (``P[N_FIXED:N_FIXED + P[P_N_CONTACT]]``), the creep law's (``P[P_N_LAW]`` of them) and, with
# a traction torque, the torque on each wheelset [N m] (``P[P_N_TORQUE]`` of them, 0 without:
# BogieWheelRail writes them before each call, models/physics/traction.py)
(
    P_SPEED,
    P_SPIN,
    P_G,
    P_LOAD,
    P_FRICTION,
    P_LAW,
    P_TOL,
    P_MAX_ITER,
    P_KIND,
    P_N_CONTACT,
    P_R0,
    P_N_LAW,
    P_N_TORQUE,
) = range(13)
N_FIXED = 13
# the cone-on-line contact's parameters (ConeOnLineContact.kernel_parameters)
C_HALF_GAUGE, C_CONE_SLOPE, C_R0, C_TREAD, C_CA, C_CB, C_C11, C_C22, C_C23, C_C33 = range(10)

# scratch: the contact solver's output (N_OUT), the wheelset's pose, the patches, a table row
POSE = N_OUT  # z, roll, dz/dy, dz/dpsi, dphi/dy, dphi/dpsi, patches
N_POSE = 7
PATCHES = POSE + N_POSE
MAX_PATCHES = 4
# per patch: side (0 left, 1 right), point x relative to the wheelset (before the wheelset's
# longitudinal offset is added), y, z, normal n_y, n_z (n_x = 0, t1 = e_x, t2 = [0, n_z, -n_y]),
# normal force, rolling radius, the two parts of the contact angle (atan2(lat, ver)), Hertz
# ca, cb, Kalker C11, C22, C23, C33
(
    S_SIDE,
    S_X,
    S_Y,
    S_Z,
    S_NY,
    S_NZ,
    S_N,
    S_RHO,
    S_LAT,
    S_VER,
    S_CA,
    S_CB,
    S_C11,
    S_C22,
    S_C23,
    S_C33,
) = range(16)
PATCH_SLOTS = 16

#: per-wheelset detail slots: lateral track position y_i [m], roll [rad], z [m], yaw relative to
#: the track [rad] (on a curved track: relative to the rails at the wheelset, the angle of
#: attack); then per wheel (left, right) the WHEEL_FIELDS (on a curved track the forces in the
#: track frame at the wheelset; ``load_transfer`` the quasi-static wheel-load transfer [N] of the
#: unbalanced lateral acceleration, added to the wheel's Q, zero on straight track)
WHEELSET_SLOTS = 4
WHEEL_FIELDS = (
    "gamma1",
    "gamma2",
    "gamma6",
    "Tx",
    "Ty",
    "Mz",
    "N",
    "rolling_radius",
    "contact_angle",
    "fx",
    "fy",
    "fz",
    "flange_N",
    "load_transfer",
)
WHEEL_SLOTS = len(WHEEL_FIELDS)
#: sine of the contact angle above which a patch is on the flange (FLANGE_ANGLE)
FLANGE_SIN = math.sin(FLANGE_ANGLE)
#: an empty detail array: :func:`bogie_forces_kernel` then computes the forces only
NO_DETAILS = np.empty(0)


def parameters(wr) -> np.ndarray:
    """The kernel's parameter vector of a :class:`bogiesim.models.physics.wheel_rail.BogieWheelRail`."""
    contact = np.asarray(wr.contact.kernel_parameters(), dtype=float)
    law = np.asarray(wr.law_params, dtype=float)
    n_torque = len(wr.wheelset_x) if getattr(wr, "traction", None) is not None else 0
    P = np.empty(N_FIXED + contact.size + law.size + n_torque)
    P[P_SPEED] = wr.speed
    P[P_SPIN] = wr.spin
    P[P_G] = wr.G
    P[P_LOAD] = wr.wheelset_load
    P[P_FRICTION] = wr.friction
    P[P_LAW] = wr.law.law_id
    P[P_TOL] = NEWTON_TOLERANCE  # solve_wheelset_contact's defaults
    P[P_MAX_ITER] = NEWTON_MAX_ITER
    P[P_KIND] = wr.contact.kernel_kind
    P[P_N_CONTACT] = contact.size
    P[P_R0] = wr.r0
    P[P_N_LAW] = law.size
    P[P_N_TORQUE] = n_torque
    P[N_FIXED : N_FIXED + contact.size] = contact
    P[N_FIXED + contact.size : N_FIXED + contact.size + law.size] = law
    P[N_FIXED + contact.size + law.size :] = 0.0
    return P


def torque_slots(P: np.ndarray) -> slice:
    """The slots of the wheelsets' torques [N m] in the parameter vector ``P``."""
    start = N_FIXED + int(P[P_N_CONTACT]) + int(P[P_N_LAW])
    return slice(start, start + int(P[P_N_TORQUE]))


@jit(
    "Tuple((float64, int64))(float64, float64, float64, float64, int64, float64, float64, "
    "float64[::1], float64[::1], float64, float64, float64, float64, float64, float64, float64, "
    "float64, float64, float64, float64)"
)
def wheelset_spin_offset(
    torque,
    guess,
    spin,
    v,
    law,
    G,
    friction,
    LP,
    out,
    cy,
    cz,
    vcx,
    vcy,
    vcz,
    wx0,
    wy0,
    wz0,
    ex,
    ey,
    ez,
):
    """``(dOmega [rad/s], status)`` of one wheelset from the patches in ``out`` (the twin of
    ``BogieWheelRail._spin_offset``): the patch rows of :mod:`bogiesim.models.physics.
    fast_traction` in the kernel's frames (t1 = e_x, t2 = [0, n_z, -n_y], n = [0, n_y, n_z]),
    then :func:`~bogiesim.models.physics.fast_traction.solve_spin_kernel`. ``w0``: the angular
    velocity without the spin, ``e``: the axle; ``guess`` NaN: no warm start."""
    n_patch = int(out[POSE + 6])
    rows = np.empty((MAX_PATCHES, ft.N_ROW))
    wx = wx0 + spin * ex
    wy = wy0 + spin * ey
    wz = wz0 + spin * ez
    n = 0
    for k in range(n_patch):
        j = PATCHES + k * PATCH_SLOTS
        N = out[j + S_N]
        if not N > 0.0:
            continue
        rx = out[j + S_X]
        ry = out[j + S_Y] - cy
        rz = out[j + S_Z] - cz
        ny = out[j + S_NY]
        nz = out[j + S_NZ]
        sx = vcx + wy * rz - wz * ry
        sy = vcy + wz * rx - wx * rz
        sz = vcz + wx * ry - wy * rx
        qx = ey * rz - ez * ry
        qy = ez * rx - ex * rz
        qz = ex * ry - ey * rx
        rows[n, ft.R_G1] = sx / v
        rows[n, ft.R_G2] = (sy * nz - sz * ny) / v
        rows[n, ft.R_G6] = (wy * ny + wz * nz) / v
        rows[n, ft.R_D1] = qx / v
        rows[n, ft.R_D2] = (qy * nz - qz * ny) / v
        rows[n, ft.R_D6] = (ey * ny + ez * nz) / v
        rows[n, ft.R_NS] = N
        rows[n, ft.R_DN] = 0.0  # the table's or cone's normal force: fixed
        rows[n, ft.R_RATE0] = 0.0
        rows[n, ft.R_DRATE] = 0.0
        rows[n, ft.R_CA] = out[j + S_CA]
        rows[n, ft.R_CB] = out[j + S_CB]
        rows[n, ft.R_QN] = qy * ny + qz * nz
        rows[n, ft.R_C11] = out[j + S_C11]
        rows[n, ft.R_C22] = out[j + S_C22]
        rows[n, ft.R_C23] = out[j + S_C23]
        rows[n, ft.R_C33] = out[j + S_C33]
        n += 1
    return ft.solve_spin_kernel(torque, guess, spin, rows, n, law, G, friction, v, LP, 0.0)


ROW = PATCHES + MAX_PATCHES * PATCH_SLOTS  # a table contact's interpolated row
N_SCRATCH = ROW + tc.N_DYN


def new_scratch() -> np.ndarray:
    """Work array of the kernel (one contact solution, pose, patches, a table row)."""
    return np.empty(N_SCRATCH)


def new_details(n_wheelsets: int) -> np.ndarray:
    """Detail array of the kernel for ``n_wheelsets`` wheelsets (see :data:`WHEEL_FIELDS`)."""
    return np.zeros(n_wheelsets * (WHEELSET_SLOTS + 2 * WHEEL_SLOTS))


@jit("int64(float64, float64, float64, float64[::1], float64[::1])")
def _table_patches(y_i, psi, load, C, out):
    """:meth:`bogiesim.contact_user.table_contact.ProfileTableContact.state` into ``out``: the
    dynamics row interpolated at ``y_i`` (``C = [n, N_DYN, r0, nodes, rows]``), the pose (the
    sensitivities to the yaw are zero: first order) and the active patches, their points'
    longitudinal positions ``psi * yaw_x`` before the wheelset's offset is added. Returns
    :data:`ERR_TABLE_RANGE` outside the table."""
    n = int(C[0])
    m = int(C[1])
    r0 = C[2]
    nodes = C[3 : 3 + n]
    rows = C[3 + n : 3 + n + n * m].reshape((n, m))
    row = out[ROW : ROW + m]
    k = interpolate_row(y_i, nodes, rows, row)
    if k < 0:
        return ERR_TABLE_RANGE
    out[POSE] = row[tc.D_Z]
    out[POSE + 1] = row[tc.D_ROLL]
    out[POSE + 2] = row[tc.D_DZ]
    out[POSE + 3] = 0.0
    out[POSE + 4] = row[tc.D_DROLL]
    out[POSE + 5] = 0.0
    count = 0
    for s in range(tc.MAX_SLOTS):
        j = tc.D_SLOTS + s * tc.N_SLOT
        if row[j + tc.S_ACTIVE] < 0.5:
            continue
        o = PATCHES + count * PATCH_SLOTS
        delta = row[j + tc.S_DELTA]
        out[o + S_SIDE] = 0.0 if row[j + tc.S_SIDE] > 0.0 else 1.0
        out[o + S_X] = psi * row[j + tc.S_YAW_X]
        out[o + S_Y] = y_i + row[j + tc.S_LATERAL]
        out[o + S_Z] = r0 + row[tc.D_Z] + row[j + tc.S_VERTICAL]
        out[o + S_NY] = row[j + tc.S_NY]
        out[o + S_NZ] = row[j + tc.S_NZ]
        out[o + S_N] = load * row[j + tc.S_SHARE]
        out[o + S_RHO] = row[j + tc.S_RHO]
        out[o + S_LAT] = math.sin(delta)
        out[o + S_VER] = math.cos(delta)
        out[o + S_CA] = row[j + tc.S_CA]
        out[o + S_CB] = row[j + tc.S_CB]
        out[o + S_C11] = row[j + tc.S_C11]
        out[o + S_C22] = row[j + tc.S_C22]
        out[o + S_C23] = row[j + tc.S_C23]
        out[o + S_C33] = row[j + tc.S_C33]
        count += 1
    out[POSE + 6] = count
    return OK


@jit(
    "int64(int64, float64, float64, float64, float64, float64, float64[::1], float64, int64, "
    "float64[::1])"
)
def wheelset_patches(kind, y_i, psi, cx, load, phi0, C, tol, max_iter, out):
    """The compiled contact models: pose and patches of one wheelset into ``out``.

    ``kind``: the contact model's kernel kind; ``y_i`` [m], ``psi`` [rad]: the wheelset's lateral
    position and yaw; ``cx`` [m]: its longitudinal position (the points' x lever arms are formed
    as ``(x + cx) - cx``, as the force loop does); ``load`` [N]; ``phi0``: the warm-start roll
    (NaN: none); ``C``: the model's parameters. Returns 0 or an error status.

    Cone on a line (:class:`bogiesim.contact_user.wheelset_contact.ConeOnLineContact`): the
    contact of :func:`bogiesim.contact_user.fast_geometry.wheelset_contact_kernel`, one patch
    per wheel, normal forces from the wheelset's vertical and roll equilibrium by Cramer's rule
    (paper eq. 20-21; ``ConeOnLineContact.normal_forces``). Profiles
    (:class:`bogiesim.contact_user.table_contact.ProfileTableContact`): :func:`_table_patches`.
    """
    if kind == tc.KIND_TABLE:
        return _table_patches(y_i, psi, load, C, out)
    if kind != KIND_CONE:
        return ERR_KIND
    cpsi = math.cos(psi)
    spsi = math.sin(psi)
    l = C[C_HALF_GAUGE]
    r0 = C[C_R0]
    status = wheelset_contact_kernel(
        y_i, psi, l, C[C_CONE_SLOPE], r0, C[C_TREAD], phi0, tol, max_iter, out
    )
    if status != OK:
        return status
    cy = y_i
    cz = r0 + out[Z]
    # the two contacts: point [u_R + c_x, +-l, 0], frame t1 = e_x, t2 = [0, n_z, -n_y],
    # n = [0, n_y, n_z] (bogiesim.contact_user.geometry.solve_wheelset_contact)
    pxl = out[U_R1] + cx
    pxr = out[U_R2] + cx
    nyl = out[NY_L]
    nzl = out[NZ_L]
    nyr = out[NY_R]
    nzr = out[NZ_R]
    rxl = pxl - cx
    ryl = l - cy
    rzl = 0.0 - cz
    rxr = pxr - cx
    ryr = -l - cy
    rzr = 0.0 - cz
    # roll moment of a unit normal force about e_x' = [cpsi, spsi, 0]
    ml = (ryl * nzl - rzl * nyl) * cpsi + (rzl * 0.0 - rxl * nzl) * spsi
    mr = (ryr * nzr - rzr * nyr) * cpsi + (rzr * 0.0 - rxr * nzr) * spsi
    det = nzl * mr - nzr * ml
    out[POSE] = out[Z]
    out[POSE + 1] = out[PHI]
    out[POSE + 2] = out[DZ_DY]
    out[POSE + 3] = out[DZ_DPSI]
    out[POSE + 4] = out[DPHI_DY]
    out[POSE + 5] = out[DPHI_DPSI]
    out[POSE + 6] = 2.0
    for k in range(2):
        j = PATCHES + k * PATCH_SLOTS
        if k == 0:
            out[j + S_X] = out[U_R1]
            out[j + S_Y] = l
            out[j + S_NY] = nyl
            out[j + S_NZ] = nzl
            out[j + S_N] = load * mr / det
            out[j + S_RHO] = out[RHO_L]
            out[j + S_LAT] = out[LAT_L]
            out[j + S_VER] = out[VER_L]
        else:
            out[j + S_X] = out[U_R2]
            out[j + S_Y] = -l
            out[j + S_NY] = nyr
            out[j + S_NZ] = nzr
            out[j + S_N] = -load * ml / det
            out[j + S_RHO] = out[RHO_R]
            out[j + S_LAT] = out[LAT_R]
            out[j + S_VER] = out[VER_R]
        out[j + S_SIDE] = k
        out[j + S_Z] = 0.0
        out[j + S_CA] = C[C_CA]
        out[j + S_CB] = C[C_CB]
        out[j + S_C11] = C[C_C11]
        out[j + S_C22] = C[C_C22]
        out[j + S_C23] = C[C_C23]
        out[j + S_C33] = C[C_C33]
    return OK


@jit(
    "Tuple((float64, float64, int64))(float64, float64, float64, float64, float64[::1], "
    "float64[::1], float64[::1], float64[::1], float64[::1])"
)
def bogie_forces_kernel(y, psi, dy, dpsi, P, xs, warm, out, details):
    """``(Q_y, Q_psi, status)`` of all wheels on the bogie (paper eq. 22 + 26).

    Parameters
    ----------
    y, psi, dy, dpsi : float
        Bogie state [m, rad, m/s, rad/s].
    P : numpy.ndarray
        :func:`parameters`.
    xs : numpy.ndarray
        Wheelset positions x_i in the bogie frame [m].
    warm : numpy.ndarray
        Roll of each wheelset at the previous call [rad] (NaN: none), updated (warm start);
        with traction torques then each wheelset's last spin offset [rad/s] (2 n entries).
    out : numpy.ndarray
        :func:`new_scratch`.
    details : numpy.ndarray
        :data:`NO_DETAILS`, or :func:`new_details` to receive every wheel's creepages, forces,
        normal force, rolling radius, contact angle and contact force in RWa (as
        ``BogieWheelRail.evaluate`` reports them: creepages, rolling radius and contact angle of
        the wheel's first patch, forces and moment summed over its patches).

    Returns
    -------
    Qy, Qpsi : float
        [N], [N m]; meaningless unless ``status == 0``.
    status : int
        0, a :mod:`bogiesim.contact_user.fast_geometry` error code, :data:`ERR_NONFINITE` or
        :data:`ERR_KIND`.
    """
    cpsi = math.cos(psi)
    spsi = math.sin(psi)
    v = P[P_SPEED]
    spin = P[P_SPIN]
    G = P[P_G]
    W = P[P_LOAD]
    friction = P[P_FRICTION]
    law = int(P[P_LAW])
    kind = int(P[P_KIND])
    n_contact = int(P[P_N_CONTACT])
    C = P[N_FIXED : N_FIXED + n_contact]
    n_law = int(P[P_N_LAW])
    LP = P[N_FIXED + n_contact : N_FIXED + n_contact + n_law]
    n_torque = int(P[P_N_TORQUE])
    torques = N_FIXED + n_contact + n_law
    n_ws = xs.shape[0]
    tol = P[P_TOL]
    max_iter = int(P[P_MAX_ITER])
    want = details.shape[0] > 0
    Qy = 0.0
    Qpsi = 0.0
    for i in range(n_ws):
        x_i = xs[i]
        y_i = y + x_i * spsi
        dy_i = dy + x_i * cpsi * dpsi
        cx = x_i * cpsi
        status = wheelset_patches(kind, y_i, psi, cx, W, warm[i], C, tol, max_iter, out)
        if status != OK:
            return 0.0, 0.0, status
        roll = out[POSE + 1]
        warm[i] = roll
        dz = out[POSE + 2] * dy_i + out[POSE + 3] * dpsi
        dphi = out[POSE + 4] * dy_i + out[POSE + 5] * dpsi
        cphi = math.cos(roll)
        sphi = math.sin(roll)
        cy = y_i
        cz = P[P_R0] + out[POSE]
        vcx = v - x_i * spsi * dpsi
        vcy = dy_i
        vcz = dz
        spin_i = spin
        if n_torque > 0:  # the spin from the pitch balance (models/physics/traction.py, TR1)
            d_spin, st = wheelset_spin_offset(
                P[torques + i],
                warm[n_ws + i],
                spin,
                v,
                law,
                G,
                friction,
                LP,
                out,
                cy,
                cz,
                vcx,
                vcy,
                vcz,
                dphi * cpsi,
                dphi * spsi,
                dpsi,
                -spsi * cphi,
                cpsi * cphi,
                sphi,
            )
            if st != OK:
                return 0.0, 0.0, st
            warm[n_ws + i] = d_spin
            spin_i = spin + d_spin
        wx = dphi * cpsi - spin_i * spsi * cphi
        wy = dphi * spsi + spin_i * cpsi * cphi
        wz = dpsi + spin_i * sphi
        base = i * (WHEELSET_SLOTS + 2 * WHEEL_SLOTS)
        if want:
            details[base] = y_i
            details[base + 1] = roll
            details[base + 2] = out[POSE]
            details[base + 3] = psi
        first = 3  # bit 0: left wheel's first patch not yet seen, bit 1 right
        for k in range(int(out[POSE + 6])):
            j = PATCHES + k * PATCH_SLOTS
            px = out[j + S_X] + cx
            py = out[j + S_Y]
            rx = px - cx
            ry = py - cy
            rz = out[j + S_Z] - cz
            ny = out[j + S_NY]
            nz = out[j + S_NZ]
            N = out[j + S_N]
            t2y = nz
            t2z = -ny
            sx = vcx + wy * rz - wz * ry
            sy = vcy + wz * rx - wx * rz
            sz = vcz + wx * ry - wy * rx
            g1 = sx / v
            g2 = (sy * t2y + sz * t2z) / v
            g6 = (wy * ny + wz * nz) / v
            if N > 0.0:
                s3 = N ** (1.0 / 3.0)
                Tx, Ty, Mz = patch_forces(
                    law,
                    g1,
                    g2,
                    g6,
                    N,
                    out[j + S_CA] * s3,
                    out[j + S_CB] * s3,
                    G,
                    out[j + S_C11],
                    out[j + S_C22],
                    out[j + S_C23],
                    out[j + S_C33],
                    friction,
                    v,
                    LP,
                )
            else:
                Tx = 0.0
                Ty = 0.0
                Mz = 0.0
            fx = Tx
            fy = t2y * Ty + ny * N
            side = int(out[j + S_SIDE])
            if want:
                d = base + WHEELSET_SLOTS + side * WHEEL_SLOTS
                fz = t2z * Ty + nz * N
                if first & (1 << side):  # the wheel's first (rigid-contact) patch
                    first &= ~(1 << side)
                    details[d] = g1
                    details[d + 1] = g2
                    details[d + 2] = g6
                    details[d + 3] = Tx
                    details[d + 4] = Ty
                    details[d + 5] = Mz
                    details[d + 6] = N
                    details[d + 7] = out[j + S_RHO]
                    details[d + 8] = math.atan2(out[j + S_LAT], out[j + S_VER])
                    details[d + 9] = fx
                    details[d + 10] = fy
                    details[d + 11] = fz
                    details[d + 12] = N if out[j + S_LAT] > FLANGE_SIN else 0.0
                    details[d + 13] = 0.0
                else:  # a second patch (flange): forces add up
                    details[d + 3] += Tx
                    details[d + 4] += Ty
                    details[d + 5] += Mz
                    details[d + 6] += N
                    details[d + 9] += fx
                    details[d + 10] += fy
                    details[d + 11] += fz
                    if out[j + S_LAT] > FLANGE_SIN:
                        details[d + 12] += N
            Qy += fy
            Qpsi += px * fy - (py - y) * fx + nz * Mz
    if not (math.isfinite(Qy) and math.isfinite(Qpsi)):
        return Qy, Qpsi, ERR_NONFINITE
    return Qy, Qpsi, OK


# -- curved and irregular track -----------------------------------------------------------------
#
# The track block (:func:`track_block`): one float64 array with a fixed header, the track's
# :class:`~bogiesim.models.physics.track.TrackTables` flattened, and a work area that the kernels
# overwrite (the track at the bogie centre, scratch, the geometry under every wheelset). One
# array, so that the fused right-hand side of the reduced model (and the integrator around it)
# carries a single extra argument, empty on straight track (NO_TRACK).

#: an empty track block: straight perfect track, the kernels' straight-track paths
NO_TRACK = np.empty(0)
(
    K_MARK,
    K_T,
    K_S0,
    K_V,
    K_S,
    K_G,
    K_MASS,
    K_INERTIA,
    K_CLEAR,
    K_NWS,
    K_TRANSFER,
    K_XS,
    K_SEC,
    K_NSEC,
    K_SAMP,
    K_NSAMP,
    K_PAR,
    K_WORK,
) = range(18)
N_HEADER = 18
#: header mark of a block (a flange clearance is never negative: the reduced model's event tells
#: a track block from the straight-track ``[clearance, x_1, ...]`` by it)
MARK = -1.0
# the work area: the track at the bogie centre (track.N_OUT slots), scratch for a wheelset's
# track state, then N_GEOM slots per wheelset (track.G_*)
W_FRAME = 0
W_OUT = _track.N_OUT
W_GEOM = 2 * _track.N_OUT


def track_block(
    tables,
    speed: float,
    wheelset_x,
    *,
    s0: float = 0.0,
    clearance: float = 0.0,
    lateral_mass: float = 0.0,
    yaw_inertia: float = 0.0,
    gravity: float = 9.81,
    transfer: float = 0.0,
) -> np.ndarray:
    """The track block of a bogie on a curved or irregular track (module notes above).

    Parameters
    ----------
    tables : TrackTables
        :meth:`bogiesim.models.physics.track.SectionTrack.arrays`.
    speed : float
        v [m/s].
    wheelset_x : sequence of float
        Wheelset positions ahead of the bogie centre [m].
    s0 : float
        The bogie centre's distance along the track at t = 0 [m] (the reduced model's rhs:
        ``s = s0 + v t``).
    clearance : float
        The contact model's lateral limit [m] (the reduced model's flange-margin event).
    lateral_mass, yaw_inertia : float
        [kg], [kg m^2] of the frame's inertial loads ``-m a_q``, ``-I v^2 dkappa/ds`` that the
        reduced model adds (:func:`frame_track_loads`).
    gravity : float
        g [m/s^2].
    transfer : float
        Load-transfer coefficient [kg m / m]: ``dQ = transfer a_q`` per wheelset, to the right
        wheel for a positive ``a_q`` (:class:`~bogiesim.models.physics.wheel_rail.BogieWheelRail`).
    """
    xs = np.asarray(wheelset_x, dtype=float)
    sections = np.ascontiguousarray(tables.sections, dtype=float).ravel()
    samples = np.ascontiguousarray(tables.samples, dtype=float).ravel()
    params = np.ascontiguousarray(tables.params, dtype=float)
    n_work = W_GEOM + N_GEOM * xs.size
    offsets = np.cumsum([N_HEADER, xs.size, sections.size, samples.size, params.size])
    block = np.zeros(int(offsets[-1]) + n_work)
    block[K_MARK] = MARK
    block[K_S0] = s0
    block[K_V] = speed
    block[K_S] = s0
    block[K_G] = gravity
    block[K_MASS] = lateral_mass
    block[K_INERTIA] = yaw_inertia
    block[K_CLEAR] = clearance
    block[K_NWS] = xs.size
    block[K_TRANSFER] = transfer
    block[K_XS] = N_HEADER
    block[K_SEC] = offsets[1]
    block[K_NSEC] = tables.sections.shape[0]
    block[K_SAMP] = offsets[2]
    block[K_NSAMP] = tables.samples.shape[0]
    block[K_PAR] = offsets[3]
    block[K_WORK] = offsets[4]
    block[N_HEADER : offsets[1]] = xs
    block[offsets[1] : offsets[2]] = sections
    block[offsets[2] : offsets[3]] = samples
    block[offsets[3] : offsets[4]] = params
    return block


def block_work(block: np.ndarray) -> np.ndarray:
    """The work area of a track block (a view): slots :data:`W_FRAME` (the track at the bogie
    centre after the last evaluation, :data:`bogiesim.models.physics.track.THETA` ...) and
    :data:`W_GEOM` (per wheelset, :data:`bogiesim.models.physics.track.G_DTHETA` ...)."""
    return block[int(block[K_WORK]) :]


@jit("int64(float64, float64[::1])")
def _frame_state(s, block):
    """The track at the bogie centre ``s`` [m] into the block's work area (W_FRAME)."""
    ns = int(block[K_NSEC])
    nn = int(block[K_NSAMP])
    o_sec = int(block[K_SEC])
    o_samp = int(block[K_SAMP])
    o_par = int(block[K_PAR])
    o_work = int(block[K_WORK])
    sections = block[o_sec : o_sec + ns * 9].reshape((ns, 9))
    samples = block[o_samp : o_samp + nn * 16].reshape((nn, 16))
    params = block[o_par : o_par + 5]
    frame = block[o_work + W_FRAME : o_work + W_FRAME + 16]
    return track_state_kernel(clamp_kernel(s, params), sections, samples, params, frame)


@jit("int64(float64, float64[::1])")
def _wheelset_geometry(s, block):
    """The track at the bogie centre ``s`` and under every wheelset into the block's work area
    (:func:`bogiesim.models.physics.track.wheelset_geometry_kernel`); a status."""
    ns = int(block[K_NSEC])
    nn = int(block[K_NSAMP])
    o_sec = int(block[K_SEC])
    o_samp = int(block[K_SAMP])
    o_par = int(block[K_PAR])
    o_work = int(block[K_WORK])
    n_ws = int(block[K_NWS])
    o_xs = int(block[K_XS])
    sections = block[o_sec : o_sec + ns * 9].reshape((ns, 9))
    samples = block[o_samp : o_samp + nn * 16].reshape((nn, 16))
    params = block[o_par : o_par + 5]
    frame = block[o_work + W_FRAME : o_work + W_FRAME + 16]
    scratch = block[o_work + W_OUT : o_work + W_OUT + 16]
    geom = block[o_work + W_GEOM : o_work + W_GEOM + N_GEOM * n_ws]
    if track_state_kernel(clamp_kernel(s, params), sections, samples, params, frame) != 0:
        return ERR_TRACK
    theta_s = frame[_track.THETA]
    kappa_s = frame[_track.KAPPA]
    for i in range(n_ws):
        if (
            wheelset_geometry_kernel(
                s, block[o_xs + i], theta_s, kappa_s, sections, samples, params, scratch, geom, i
            )
            != 0
        ):
            return ERR_TRACK
    return OK


@jit("UniTuple(float64, 2)(float64[::1])")
def frame_track_loads(block):
    """``(F_y [N], M_z [N m])``: the inertial loads of the frame at the bogie centre on the bogie,
    from the track state the last kernel call left in the block (W_FRAME).

    ``F_y = -m a_q`` with ``a_q = v^2 kappa cos(phi_t) - g sin(phi_t)`` (the unbalanced lateral
    acceleration: centripetal acceleration and gravity resolved in the canted track plane;
    K. Knothe, S. Stichel, Rail Vehicle Dynamics, Springer 2017, ch. 9 "curving",
    doi:10.1007/978-3-319-45376-7) and ``M_z = -I v^2 dkappa/ds`` (the frame's yaw acceleration
    ``dOmega/dt = v^2 dkappa/ds`` at constant speed); ``m``, ``I``: the block's K_MASS,
    K_INERTIA.
    """
    o = int(block[K_WORK]) + W_FRAME
    v = block[K_V]
    kappa = block[o + _track.KAPPA]
    phi = block[o + _track.PHI]
    a_q = v * v * kappa * math.cos(phi) - block[K_G] * math.sin(phi)
    return -block[K_MASS] * a_q, -block[K_INERTIA] * v * v * block[o + _track.DKAPPA]


@jit("float64(float64, float64[::1], float64[::1])")
def track_flange_margin(t, x, block):
    """Flange margin [m] on a curved or irregular track: ``clearance - max_i |y_i|`` with the
    wheelsets' lateral positions relative to their rails ``y_i = y + x_i sin(psi) - d_i - a_i``
    (the design line's offset and the rails' alignment under each wheelset, as in
    :func:`bogie_track_forces_kernel`) at ``s = s0 + v t``; ``x = [y, psi, ...]``. A wheelset off
    the track gives -inf (the run stops there)."""
    s = block[K_S0] + block[K_V] * t
    # the event must not disturb the block the right-hand side reads: it evaluates into the same
    # work area, which every kernel call recomputes from scratch
    if _wheelset_geometry(s, block) != OK:
        return -math.inf
    o = int(block[K_WORK]) + W_GEOM
    o_xs = int(block[K_XS])
    sp = math.sin(x[1])
    worst = 0.0
    for i in range(int(block[K_NWS])):
        g = o + i * N_GEOM
        lateral = abs(x[0] + block[o_xs + i] * sp - block[g + G_D] - block[g + G_ALIGN])
        if lateral > worst:
            worst = lateral
    return block[K_CLEAR] - worst


@jit(
    "Tuple((float64, float64, int64))(float64, float64, float64, float64, float64[::1], "
    "float64[::1], float64[::1], float64[::1], float64[::1], float64[::1])"
)
def bogie_track_forces_kernel(y, psi, dy, dpsi, P, xs, warm, out, details, block):
    """``(Q_y, Q_psi, status)`` of all wheels on a bogie on a curved or irregular track.

    The plain path is ``BogieWheelRail.generalized_forces_python`` with a track (the same
    formulas in the same order; tests: 1e-10). The bogie state is relative to the track frame at
    the bogie centre, ``s = block[K_S]`` [m]; the generalized forces are in that frame. Per
    wheelset ``i`` (docs/track.md, eq. T1-T6):

    - the track under it at ``s + x_i`` (:func:`bogiesim.models.physics.track.
      wheelset_geometry_kernel`): heading change ``dtheta_i``, design-line offset ``d_i``, its
      rate, the rails' alignment ``a_i``;
    - its lateral position and yaw relative to its rails, ``y_r = y + x_i sin(psi) - d_i - a_i``,
      ``psi_r = psi - dtheta_i`` (the contact geometry's inputs), and their rates
      ``dy_r = dy + x_i cos(psi) dpsi - v (dd_i/ds + da_i/ds)``,
      ``dpsi_r = dpsi - v (kappa_i - kappa)``;
    - its centre's absolute velocity in the frame at ``s`` (the frame moves at ``v`` and turns at
      ``Omega = v kappa``): ``(v - Omega y_c - x_i sin(psi) dpsi, Omega x_c + dy + x_i cos(psi)
      dpsi)``, ``(x_c, y_c) = (x_i cos(psi), y + x_i sin(psi))``, turned into the wheelset's
      track frame by ``-dtheta_i``; its angular velocity ``(dpsi + Omega) e_z + droll e_x' +
      spin e_axle`` (absolute yaw rate);
    - the slip velocity, creepages and creep law as on straight track; the forces turned back
      by ``dtheta_i`` into the frame at ``s``; moments about the bogie centre.

    ``details``: as :func:`bogie_forces_kernel`, with forces in the wheelset's own track frame
    (so ``Y = -fy`` is perpendicular to its rails), ``y_r``, ``psi_r`` in the wheelset slots and
    the load transfer ``dQ = transfer a_q(s + x_i)`` (+ right wheel, - left).

    Returns
    -------
    Qy, Qpsi, status
        As :func:`bogie_forces_kernel`; :data:`ERR_TRACK` when a wheelset is off the track.
    """
    cpsi = math.cos(psi)
    spsi = math.sin(psi)
    v = P[P_SPEED]
    spin = P[P_SPIN]
    G = P[P_G]
    W = P[P_LOAD]
    friction = P[P_FRICTION]
    law = int(P[P_LAW])
    kind = int(P[P_KIND])
    n_contact = int(P[P_N_CONTACT])
    C = P[N_FIXED : N_FIXED + n_contact]
    n_law = int(P[P_N_LAW])
    LP = P[N_FIXED + n_contact : N_FIXED + n_contact + n_law]
    n_torque = int(P[P_N_TORQUE])
    torques = N_FIXED + n_contact + n_law
    n_ws = xs.shape[0]
    tol = P[P_TOL]
    max_iter = int(P[P_MAX_ITER])
    want = details.shape[0] > 0
    if _wheelset_geometry(block[K_S], block) != OK:
        return 0.0, 0.0, ERR_TRACK
    o_work = int(block[K_WORK])
    kappa_s = block[o_work + W_FRAME + _track.KAPPA]
    Omega = v * kappa_s
    g_acc = block[K_G]
    transfer = block[K_TRANSFER]
    Qy = 0.0
    Qpsi = 0.0
    for i in range(n_ws):
        x_i = xs[i]
        g = o_work + W_GEOM + i * N_GEOM
        dth = block[g + G_DTHETA]
        cth = math.cos(dth)
        sth = math.sin(dth)
        # the wheelset centre in the frame at s, and relative to its own rails
        xc = x_i * cpsi
        yc = y + x_i * spsi
        y_r = yc - block[g + G_D] - block[g + G_ALIGN]
        psi_r = psi - dth
        dy_r = dy + x_i * cpsi * dpsi - v * (block[g + G_DD] + block[g + G_DALIGN])
        dpsi_r = dpsi - v * (block[g + G_KAPPA] - kappa_s)
        status = wheelset_patches(kind, y_r, psi_r, 0.0, W, warm[i], C, tol, max_iter, out)
        if status != OK:
            return 0.0, 0.0, status
        roll = out[POSE + 1]
        warm[i] = roll
        dz = out[POSE + 2] * dy_r + out[POSE + 3] * dpsi_r
        dphi = out[POSE + 4] * dy_r + out[POSE + 5] * dpsi_r
        cphi = math.cos(roll)
        sphi = math.sin(roll)
        cpr = math.cos(psi_r)
        spr = math.sin(psi_r)
        cz = P[P_R0] + out[POSE]
        # absolute velocity of the centre: frame-s axes, then the wheelset's track axes
        vxs = v - Omega * yc - x_i * spsi * dpsi
        vys = Omega * xc + dy + x_i * cpsi * dpsi
        vcx = cth * vxs + sth * vys
        vcy = -sth * vxs + cth * vys
        vcz = dz
        spin_i = spin
        if n_torque > 0:  # the spin from the pitch balance (models/physics/traction.py, TR1)
            d_spin, st = wheelset_spin_offset(
                P[torques + i],
                warm[n_ws + i],
                spin,
                v,
                law,
                G,
                friction,
                LP,
                out,
                y_r,
                cz,
                vcx,
                vcy,
                vcz,
                dphi * cpr,
                dphi * spr,
                dpsi + Omega,
                -spr * cphi,
                cpr * cphi,
                sphi,
            )
            if st != OK:
                return 0.0, 0.0, st
            warm[n_ws + i] = d_spin
            spin_i = spin + d_spin
        wx = dphi * cpr - spin_i * spr * cphi
        wy = dphi * spr + spin_i * cpr * cphi
        wz = dpsi + Omega + spin_i * sphi
        a_q = v * v * block[g + G_KAPPA] * math.cos(block[g + G_PHI]) - g_acc * math.sin(
            block[g + G_PHI]
        )
        base = i * (WHEELSET_SLOTS + 2 * WHEEL_SLOTS)
        if want:
            details[base] = y_r
            details[base + 1] = roll
            details[base + 2] = out[POSE]
            details[base + 3] = psi_r
        first = 3
        for k in range(int(out[POSE + 6])):
            j = PATCHES + k * PATCH_SLOTS
            rx = out[j + S_X]
            ry = out[j + S_Y] - y_r
            rz = out[j + S_Z] - cz
            ny = out[j + S_NY]
            nz = out[j + S_NZ]
            N = out[j + S_N]
            t2y = nz
            t2z = -ny
            sx = vcx + wy * rz - wz * ry
            sy = vcy + wz * rx - wx * rz
            sz = vcz + wx * ry - wy * rx
            g1 = sx / v
            g2 = (sy * t2y + sz * t2z) / v
            g6 = (wy * ny + wz * nz) / v
            if N > 0.0:
                s3 = N ** (1.0 / 3.0)
                Tx, Ty, Mz = patch_forces(
                    law,
                    g1,
                    g2,
                    g6,
                    N,
                    out[j + S_CA] * s3,
                    out[j + S_CB] * s3,
                    G,
                    out[j + S_C11],
                    out[j + S_C22],
                    out[j + S_C23],
                    out[j + S_C33],
                    friction,
                    v,
                    LP,
                )
            else:
                Tx = 0.0
                Ty = 0.0
                Mz = 0.0
            fx = Tx
            fy = t2y * Ty + ny * N
            # into the frame at s
            fxs = cth * fx - sth * fy
            fys = sth * fx + cth * fy
            side = int(out[j + S_SIDE])
            if want:
                d = base + WHEELSET_SLOTS + side * WHEEL_SLOTS
                fz = t2z * Ty + nz * N
                if first & (1 << side):
                    first &= ~(1 << side)
                    details[d] = g1
                    details[d + 1] = g2
                    details[d + 2] = g6
                    details[d + 3] = Tx
                    details[d + 4] = Ty
                    details[d + 5] = Mz
                    details[d + 6] = N
                    details[d + 7] = out[j + S_RHO]
                    details[d + 8] = math.atan2(out[j + S_LAT], out[j + S_VER])
                    details[d + 9] = fx
                    details[d + 10] = fy
                    details[d + 11] = fz
                    details[d + 12] = N if out[j + S_LAT] > FLANGE_SIN else 0.0
                    details[d + 13] = transfer * a_q * (1.0 if side == 1 else -1.0)
                else:
                    details[d + 3] += Tx
                    details[d + 4] += Ty
                    details[d + 5] += Mz
                    details[d + 6] += N
                    details[d + 9] += fx
                    details[d + 10] += fy
                    details[d + 11] += fz
                    if out[j + S_LAT] > FLANGE_SIN:
                        details[d + 12] += N
            Qy += fys
            # about the bogie centre: the centre's lever (frame s) and the patch's lever about
            # the centre (turning both lever and force by dtheta leaves r x f unchanged)
            Qpsi += xc * fys - (yc - y) * fxs + (rx * fy - ry * fx) + nz * Mz
    if not (math.isfinite(Qy) and math.isfinite(Qpsi)):
        return Qy, Qpsi, ERR_NONFINITE
    return Qy, Qpsi, OK
