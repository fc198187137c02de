"""Compiled kernel of :meth:`bogiesim.models.physics.multibody_contact.WheelsetRailForces.generalized_forces`.

The multibody model's flexible wheelsets call their wheel-rail force once per wheelset per
residual (about 6 000 times per simulated second for the full vehicle's four wheelsets); in
plain Python one call costs some 8-10 us, almost all interpreter overhead on a few hundred float
operations. :func:`wheelset_forces_kernel` is the same computation, step by step the same
formulas as ``WheelsetRailForces.generalized_forces_python``, on floats, compiled by numba:

- the pose: ``e_axle = Rx Ry Rz e_y`` from the node's Rxyz angles, roll ``asin(e_z)`` and yaw
  ``atan2(-e_x, e_y)`` (:func:`bogiesim.contact_user.normal_contact.axle_pose`), the angular velocity
  ``G(theta) dtheta/dt + Omega e_axle``;
- both wheels' gaps as :func:`bogiesim.contact_user.normal_contact.wheel_gap` (tangency, lateral and
  vertical rail conditions, contact point and normal);
- Hertz's normal force with the linear damping
  (:func:`bogiesim.contact_user.normal_contact.hertz_normal_force`), the creepages, the Hertz semi-axes
  ``a, b = c_a N^(1/3), c_b N^(1/3)`` (:meth:`bogiesim.contact_user.hertz.HertzShape.semi_axes`, the
  same inlined form as :mod:`bogiesim.models.physics.fast_wheel_rail`), Kalker's linear forces
  (:func:`bogiesim.contact_user.creep.kalker_linear_forces`) and the Johnson-Vermeulen saturation with
  the spin moment scaled (:func:`bogiesim.contact_user.creep.johnson_vermeulen` with
  ``scale_spin_moment=True``, as the plain path calls it);
- the gyroscopic moment of the prescribed spin ``-I_y Omega (omega x e_axle)`` when
  ``spin_momentum`` is not zero, and the generalized forces ``[F, G^T tau]``.

About 0.5 us per call. It never raises: a non-finite state, a yaw outside the contact model's
range, a missing cone-line tangency, a contact point off the tread or a non-finite result comes
back as a status, and :class:`~bogiesim.models.physics.multibody_contact.WheelsetRailForces` (and the multibody
model's force function) then run the plain Python path, which raises the documented exception
(or returns the same non-finite numbers). Tests check both paths agree to 1e-10 relative over a
grid of states (``tests/unit/models/test_fast_multibody_contact.py``).

Traction (models/physics/traction.py): with ``P[P_TORQUE_ON]`` the spin offset that balances
``P[P_TORQUE]`` is solved first (:func:`_spin_offset`, by
:mod:`bogiesim.models.physics.fast_traction`; the damped normal forces follow the trial spin
through the penetration rate), a torque beyond the adhesion limit is a status.

Parameter vector ``P`` (:func:`parameters`): see the ``P_*`` indices below.
"""

from __future__ import annotations

import math

import numpy as np

from bogiesim.contact_user.fast_geometry import (
    ERR_RANGE,
    ERR_TANGENCY,
    ERR_TREAD,
    HAVE_NUMBA,
    OK,
    jit,
)
from bogiesim.contact_user.geometry import MAX_ABS_YAW
from bogiesim.models.physics import fast_traction as ft
from bogiesim.models.physics.fast_wheel_rail import patch_forces

__all__ = [
    "HAVE_NUMBA",
    "parameters",
    "wheelset_forces_kernel",
    "wheelset_track_forces_kernel",
    "OK",
    "ERR_RANGE",
    "ERR_TANGENCY",
    "ERR_TREAD",
    "ERR_NONFINITE",
    "ERR_STATE",
    "N_PARAMETERS",
    "T_OMEGA",
    "T_LATERAL",
    "T_LATERAL_RATE",
    "T_VERTICAL",
    "T_VERTICAL_RATE",
    "T_ROLL",
    "T_ROLL_RATE",
    "N_TRACK",
    "NO_TRACK",
]

#: status: the forces are not finite (the value of :data:`bogiesim.models.physics.fast_wheel_rail.ERR_NONFINITE`)
ERR_NONFINITE = 10
#: status: the state (q, q_t) is not finite; nothing was computed
ERR_STATE = 11

#: the track under the wheelset (:func:`wheelset_track_forces_kernel`'s ``T``): the yaw rate of
#: its track frame ``Omega = v kappa`` [rad/s]; the rails' lateral and vertical offset (alignment,
#: level) [m] and their rates [m/s]; the rails' roll (cross level, positive raising the left
#: rail: a rotation about +x) [rad] and its rate [rad/s]
(T_OMEGA, T_LATERAL, T_LATERAL_RATE, T_VERTICAL, T_VERTICAL_RATE, T_ROLL, T_ROLL_RATE) = range(7)
N_TRACK = 7
#: straight perfect track: every entry zero (the kernel's operations then reduce to the
#: straight-track ones exactly: x + 0, x - 0 and rotations by cos 0 = 1, sin 0 = 0)
NO_TRACK = np.zeros(N_TRACK)

(
    P_SPEED,
    P_SPIN,
    P_R0,
    P_HALF_GAUGE,
    P_CONE_SLOPE,
    P_TREAD,
    P_G,
    P_C11,
    P_C22,
    P_C23,
    P_C33,
    P_CA,
    P_CB,
    P_STIFFNESS,
    P_DAMPING,
    P_FRICTION,
    P_LAW,
    P_SPIN_MOMENTUM,
    P_MAX_ABS_YAW,
    P_N_LAW,
    P_TORQUE_ON,
    P_TORQUE,
    P_SPIN_WARM,
) = range(23)
#: then the creep law's parameters (``P[P_N_LAW]`` of them); ``P_TORQUE_ON`` 1: a traction
#: torque ``P_TORQUE`` [N m] on the axle, the spin from the pitch balance (models/physics/
#: traction.py) with its last spin offset in ``P_SPIN_WARM`` (written by the kernel; NaN: none)
N_PARAMETERS = 23


def parameters(forces) -> np.ndarray:
    """The kernel's parameter vector of a :class:`bogiesim.models.physics.multibody_contact.WheelsetRailForces`."""
    g = forces.geometry
    C11, C22, C23, C33 = forces.kalker
    law = np.asarray(forces.law_params, dtype=float)
    P = np.empty(N_PARAMETERS + law.size)
    P[N_PARAMETERS:] = law
    P[P_N_LAW] = law.size
    P[P_TORQUE_ON] = 0.0
    P[P_TORQUE] = 0.0
    P[P_SPIN_WARM] = math.nan
    P[P_SPEED] = forces.speed
    P[P_SPIN] = forces.spin
    P[P_R0] = forces.r0
    P[P_HALF_GAUGE] = g.half_gauge
    P[P_CONE_SLOPE] = g.cone_slope
    P[P_TREAD] = g.tread_half_width
    P[P_G] = forces.G
    P[P_C11], P[P_C22], P[P_C23], P[P_C33] = C11, C22, C23, C33
    P[P_CA] = forces.hertz.ca
    P[P_CB] = forces.hertz.cb
    P[P_STIFFNESS] = forces.normal_stiffness
    P[P_DAMPING] = forces.normal_damping
    P[P_FRICTION] = forces.friction
    P[P_LAW] = forces.law.law_id
    P[P_SPIN_MOMENTUM] = forces.spin_momentum
    P[P_MAX_ABS_YAW] = MAX_ABS_YAW
    return P


@jit(
    "Tuple((float64, int64))(float64[:, ::1], float64[::1], float64[::1], float64, float64, "
    "float64, float64, float64, float64, float64, float64, float64, float64, float64, float64, "
    "float64, float64)"
)
def _spin_offset(
    geo, P, LP, y, cz_, vcx, vcy, vcz, wx, wy, wz, ex, ey, ez, rail_dy, rail_dz, rail_droll
):
    """``(dOmega [rad/s], status)`` of the wheelset: the patch rows of
    :mod:`bogiesim.models.physics.fast_traction` from the two wheels' geometry ``geo`` (the
    twin of the torque branch of ``WheelsetRailForces.generalized_forces_python``): the damped
    Hertz normal force sees the spin offset through the penetration rate. ``w``, ``e``: the
    angular velocity at the nominal spin and the axle, both in the rails' frame."""
    v = P[P_SPEED]
    l = P[P_HALF_GAUGE]
    rows = np.empty((2, ft.N_ROW))
    for k in range(2):
        side = geo[k, 0]
        ny = geo[k, 2]
        nz = geo[k, 3]
        delta = geo[k, 4]
        rx_ = geo[k, 1]
        ry_ = side * l - y
        rz_ = -cz_
        sxv = vcx + wy * rz_ - wz * ry_
        syv = vcy + wz * rx_ - wx * rz_
        szv = vcz + wx * ry_ - wy * rx_
        qx = ey * rz_ - ez * ry_
        qy = ez * rx_ - ex * rz_
        qz = ex * ry_ - ey * rx_
        rows[k, ft.R_G1] = sxv / v
        rows[k, ft.R_G2] = (syv * nz - szv * ny) / v
        rows[k, ft.R_G6] = (wy * ny + wz * nz) / v
        rows[k, ft.R_D1] = qx / v
        rows[k, ft.R_D2] = (qy * nz - qz * ny) / v
        rows[k, ft.R_D6] = (ey * ny + ez * nz) / v
        if delta > 0.0:  # N = cH delta^1.5 + dN delta_rate, the rate linear in dOmega
            rows[k, ft.R_NS] = P[P_STIFFNESS] * delta * math.sqrt(delta)
            rows[k, ft.R_DN] = P[P_DAMPING]
        else:
            rows[k, ft.R_NS] = 0.0
            rows[k, ft.R_DN] = 0.0
        rows[k, ft.R_RATE0] = -((syv - rail_dy) * ny + (szv - rail_dz - side * l * rail_droll) * nz)
        rows[k, ft.R_DRATE] = -(qy * ny + qz * nz)
        rows[k, ft.R_CA] = P[P_CA]
        rows[k, ft.R_CB] = P[P_CB]
        rows[k, ft.R_QN] = qy * ny + qz * nz
        rows[k, ft.R_C11] = P[P_C11]
        rows[k, ft.R_C22] = P[P_C22]
        rows[k, ft.R_C23] = P[P_C23]
        rows[k, ft.R_C33] = P[P_C33]
    return ft.solve_spin_kernel(
        P[P_TORQUE],
        P[P_SPIN_WARM],
        P[P_SPIN],
        rows,
        2,
        int(P[P_LAW]),
        P[P_G],
        P[P_FRICTION],
        v,
        LP,
        0.0,
    )


@jit(
    "Tuple((UniTuple(float64, 6), int64))(float64, float64, float64, float64, float64, "
    "float64, float64, float64, float64, float64, float64, float64, float64[::1], "
    "float64[::1])"
)
def wheelset_track_forces_kernel(x, y, z, rx, ry, rz, dx, dy, dz, drx, dry, drz, P, T):
    """``((Fx, Fy, Fz, Q_rx, Q_ry, Q_rz), status)`` of both wheels on one wheelset node.

    On a curved or irregular track (docs/track.md eq. M1-M3), ``T`` (:data:`T_OMEGA` ...): the
    node's coordinates are relative to the track frame at the wheelset, which turns at
    ``Omega``: the absolute angular velocity gains ``Omega e_z``, the centre's velocity
    ``-Omega y e_x``; the contact is solved relative to the rails, which the irregularities shift
    by ``(T_LATERAL, T_VERTICAL)`` and roll by ``T_ROLL`` about the track's centre line at rail
    level: the centre's position, the pose and the velocities are turned into the rails' frame
    (``Rx(-roll)``), the forces and moments back; the normal damping sees the penetration rate
    relative to the rails' surface (their rates). :data:`NO_TRACK`: the straight-track
    operations exactly.

    Parameters
    ----------
    x, y, z, rx, ry, rz : float
        The node's coordinates ``q`` (displacements from ``[x_ws, 0, r0]`` [m], Rxyz angles
        [rad]).
    dx, dy, dz, drx, dry, drz : float
        Their rates ``q_t`` [m/s, rad/s].
    P : numpy.ndarray
        :func:`parameters`.

    Returns
    -------
    Q : tuple of 6 floats
        [N, N, N, N m, N m, N m]; zeros unless ``status == OK``.
    status : int
        :data:`OK`; :data:`ERR_STATE` (a non-finite coordinate or rate), :data:`ERR_RANGE` (yaw
        outside ``|yaw| < MAX_ABS_YAW``), :data:`ERR_TANGENCY`, :data:`ERR_TREAD` (``|u1|``
        beyond the tread) or :data:`ERR_NONFINITE` (a non-finite force).
    """
    zero = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if not math.isfinite(x + y + z + rx + ry + rz + dx + dy + dz + drx + dry + drz):
        return zero, ERR_STATE
    v = P[P_SPEED]
    spin = P[P_SPIN]
    r0 = P[P_R0]
    l = P[P_HALF_GAUGE]
    t = P[P_CONE_SLOPE]
    width = P[P_TREAD]
    G = P[P_G]
    C11 = P[P_C11]
    C22 = P[P_C22]
    C23 = P[P_C23]
    C33 = P[P_C33]
    ca = P[P_CA]
    cb = P[P_CB]
    cH = P[P_STIFFNESS]
    dN = P[P_DAMPING]
    friction = P[P_FRICTION]
    law = int(P[P_LAW])
    LP = P[N_PARAMETERS : N_PARAMETERS + int(P[P_N_LAW])]
    h = P[P_SPIN_MOMENTUM]
    Omega = T[T_OMEGA]
    rail_y = T[T_LATERAL]
    rail_dy = T[T_LATERAL_RATE]
    rail_z = T[T_VERTICAL]
    rail_dz = T[T_VERTICAL_RATE]
    rail_roll = T[T_ROLL]
    rail_droll = T[T_ROLL_RATE]
    ca_r = math.cos(rail_roll)
    sa_r = math.sin(rail_roll)
    # pose: e_axle = Rx Ry Rz e_y (second column of A)
    cx = math.cos(rx)
    sx = math.sin(rx)
    cy = math.cos(ry)
    sy = math.sin(ry)
    cz = math.cos(rz)
    sz = math.sin(rz)
    ax = -cy * sz
    ay = cx * cz - sx * sy * sz
    az = sx * cz + cx * sy * sz
    roll = math.asin(max(-1.0, min(1.0, az))) - rail_roll  # relative to the rails
    yaw = math.atan2(-ax, ay)
    if not abs(yaw) < P[P_MAX_ABS_YAW]:
        return zero, ERR_RANGE
    # omega = G dtheta: columns e_x, Rx e_y, Rx Ry e_z; plus the prescribed spin; plus the
    # track frame's yaw rate (absolute)
    wx = drx + sy * drz + spin * ax
    wy = cx * dry - sx * cy * drz + spin * ay
    wz = sx * dry + cx * cy * drz + spin * az + Omega
    vcx = v + dx - Omega * y
    vcy = dy
    vcz = dz
    wxd = wx  # design-frame omega, for the gyroscopic moment
    wyd = wy
    wzd = wz
    # into the rails' frame (rolled by rail_roll about x, shifted by rail_y, rail_z)
    wy, wz = ca_r * wyd + sa_r * wzd, ca_r * wzd - sa_r * wyd
    vcy, vcz = ca_r * vcy + sa_r * vcz, ca_r * vcz - sa_r * vcy
    # the centre relative to the rails: shifted, then turned about the track's centre line at
    # rail level (the centre is r0 + z above it); written so that no track is y and z exactly
    dyr = y - rail_y
    dzr = z - rail_z
    y = ca_r * dyr + sa_r * (r0 + dzr)
    z = ca_r * dzr - sa_r * dyr + (ca_r - 1.0) * r0
    cz_ = r0 + z  # centre height above rail top
    # wheel gaps (bogiesim.contact_user.normal_contact.wheel_gap); the tangency is shared by both wheels
    cp = math.cos(yaw)
    sp = math.sin(yaw)
    cf = math.cos(roll)
    sf = math.sin(roll)
    q = sp * sf
    rm = math.sqrt(cp * cp + q * q)
    a = -t * sp * cf / rm
    b2 = 1.0 - a * a
    if not b2 > 0.0:
        return zero, ERR_TANGENCY
    b = math.sqrt(b2)
    cg = cp / rm
    sg = q / rm
    cc = cp * cf
    cpsf = cp * sf
    spcf = sp * cf
    spsf = sp * sf
    # the two wheels' contact geometry: side, px, ny, nz, penetration
    geo = np.empty((2, 5))
    for k in range(2):
        if k == 0:  # left wheel, rail at y = +l
            side = 1.0
            c = b * sg - a * cg
            s = b * cg + a * sg
        else:  # right wheel, rail at y = -l
            side = -1.0
            c = -b * sg - a * cg
            s = b * cg - a * sg
        aa = sp * c + side * cpsf * s
        dd = cc - t * aa
        u1 = (l * (1.0 - cc) - side * y - r0 * aa) / dd
        if abs(u1) > width:
            return zero, ERR_TREAD
        rho = r0 - t * u1
        lu = l + u1
        z_req = cf * rho * s - r0 - side * sf * lu
        if k == 0:
            px = cp * rho * c - spcf * lu - spsf * rho * s
        else:
            px = -cp * rho * c + spcf * lu - spsf * rho * s
        lat = sp * c + t * cc + side * cpsf * s
        ver = cf * s - side * t * sf
        hyp = math.sqrt(lat * lat + ver * ver)
        geo[k, 0] = side
        geo[k, 1] = px
        geo[k, 2] = -side * lat / hyp
        geo[k, 3] = ver / hyp
        geo[k, 4] = -(z - z_req) * (ver / hyp)
    if P[P_TORQUE_ON] > 0.0:  # the spin from the pitch balance (models/physics/traction.py)
        d_spin, st = _spin_offset(
            geo,
            P,
            LP,
            y,
            cz_,
            vcx,
            vcy,
            vcz,
            wx,
            wy,
            wz,
            ax,
            ca_r * ay + sa_r * az,
            ca_r * az - sa_r * ay,
            rail_dy,
            rail_dz,
            rail_droll,
        )
        if st != OK:
            return zero, st
        P[P_SPIN_WARM] = d_spin
        wx += d_spin * ax
        wy += d_spin * (ca_r * ay + sa_r * az)
        wz += d_spin * (ca_r * az - sa_r * ay)
        wxd += d_spin * ax
        wyd += d_spin * ay
        wzd += d_spin * az
    Fx = 0.0
    Fy = 0.0
    Fz = 0.0
    Mx = 0.0
    My = 0.0
    Mz_ = 0.0
    for k in range(2):
        side = geo[k, 0]
        px = geo[k, 1]
        ny = geo[k, 2]
        nz = geo[k, 3]
        # lever p - c from the centre to the contact point (on the rail line, z = 0)
        rx_ = px
        ry_ = side * l - y
        rz_ = -cz_
        # slip velocity of the wheel's material point v_c + omega x r
        sxv = vcx + wy * rz_ - wz * ry_
        syv = vcy + wz * rx_ - wx * rz_
        szv = vcz + wx * ry_ - wy * rx_
        delta = geo[k, 4]
        # penetration rate relative to the rails' surface, which moves at (0, rail_dy,
        # rail_dz + side l rail_droll) in the rails' frame
        delta_rate = -((syv - rail_dy) * ny + (szv - rail_dz - side * l * rail_droll) * nz)
        # Hertz with damping, never pulling
        N = 0.0
        if delta > 0.0:
            N = cH * delta * math.sqrt(delta) + dN * delta_rate
            if not N > 0.0:
                N = 0.0
        g1 = sxv / v
        g2 = (syv * nz - szv * ny) / v  # t2 = n x t1 = [0, nz, -ny]
        g6 = (wy * ny + wz * nz) / v
        Tx = 0.0
        Ty = 0.0
        Mz = 0.0
        if N > 0.0:
            s3 = N ** (1.0 / 3.0)
            Tx, Ty, Mz = patch_forces(
                law, g1, g2, g6, N, ca * s3, cb * s3, G, C11, C22, C23, C33, friction, v, LP
            )
        fx = Tx
        fy = nz * Ty + ny * N
        fz = -ny * Ty + nz * N
        Fx += fx
        Fy += fy
        Fz += fz
        # moment about the centre: r x f + n Mz
        Mx += ry_ * fz - rz_ * fy
        My += rz_ * fx - rx_ * fz + ny * Mz
        Mz_ += rx_ * fy - ry_ * fx + nz * Mz
    # back from the rails' frame
    Fy, Fz = ca_r * Fy - sa_r * Fz, sa_r * Fy + ca_r * Fz
    My, Mz_ = ca_r * My - sa_r * Mz_, sa_r * My + ca_r * Mz_
    if h != 0.0:
        # gyroscopic moment -I_y Omega (omega_n x e_axle); omega_n x e_axle = omega x e_axle
        Mx -= h * (wyd * az - wzd * ay)
        My -= h * (wzd * ax - wxd * az)
        Mz_ -= h * (wxd * ay - wyd * ax)
    # rotation coordinates: G^T tau
    Qrx = Mx
    Qry = cx * My + sx * Mz_
    Qrz = sy * Mx - sx * cy * My + cx * cy * Mz_
    if not math.isfinite(Fx + Fy + Fz + Qrx + Qry + Qrz):
        return zero, ERR_NONFINITE
    return (Fx, Fy, Fz, Qrx, Qry, Qrz), OK


@jit(
    "Tuple((UniTuple(float64, 6), int64))(float64, float64, float64, float64, float64, "
    "float64, float64, float64, float64, float64, float64, float64, float64[::1])"
)
def wheelset_forces_kernel(x, y, z, rx, ry, rz, dx, dy, dz, drx, dry, drz, P):
    """``((Fx, Fy, Fz, Q_rx, Q_ry, Q_rz), status)`` of both wheels on one wheelset node.

    Straight perfect track: :func:`wheelset_track_forces_kernel` with :data:`NO_TRACK`.

    Parameters
    ----------
    x, y, z, rx, ry, rz : float
        The node's coordinates ``q`` (displacements from ``[x_ws, 0, r0]`` [m], Rxyz angles
        [rad]).
    dx, dy, dz, drx, dry, drz : float
        Their rates ``q_t`` [m/s, rad/s].
    P : numpy.ndarray
        :func:`parameters`.

    Returns
    -------
    Q : tuple of 6 floats
        [N, N, N, N m, N m, N m]; zeros unless ``status == OK``.
    status : int
        :data:`OK`; :data:`ERR_STATE` (a non-finite coordinate or rate), :data:`ERR_RANGE` (yaw
        outside ``|yaw| < MAX_ABS_YAW``), :data:`ERR_TANGENCY`, :data:`ERR_TREAD` (``|u1|``
        beyond the tread) or :data:`ERR_NONFINITE` (a non-finite force).
    """
    return wheelset_track_forces_kernel(
        x, y, z, rx, ry, rz, dx, dy, dz, drx, dry, drz, P, np.zeros(N_TRACK)
    )
