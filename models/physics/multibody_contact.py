"""Wheel-rail forces on a free wheelset body: Hertzian normal contact and the paper's creep laws.

The 2-DOF model (:class:`bogiesim.models.physics.wheel_rail.BogieWheelRail`) puts each wheelset where the contact
conditions want it (z, roll from eq. 8-10) and takes the normal forces from the wheelset's static
equilibrium under the paper's load (eq. 18-21). Here the wheelset is an Exudyn rigid body with its
own lateral, vertical, roll and yaw coordinates; for its pose the two wheels' gaps come from
:func:`bogiesim.contact_user.normal_contact.wheel_gap`, and each wheel's normal force from Hertz's law on
the penetration with a small linear damping,

    N = max(0, c_H delta^(3/2) + d_N d(delta)/dt),     delta = max(0, -(z - z_j) n_z),

so that the normal forces (and the load transfer between the wheels) follow from the dynamics.
The creepages (eq. 25), Kalker's linear forces (eq. 23-24), the Hertz ellipse from ``N``
(A9: constant radii) and the Johnson-Vermeulen saturation (A8) are the same :mod:`contact_user`
functions the 2-DOF model calls.

Kinematics of the wheelset body (Exudyn ``Rxyz`` node, coordinates ``[x, y, z, rx, ry, rz]``,
rotation ``A = Rx(rx) Ry(ry) Rz(rz)``, reference position ``[x_ws, 0, r0]``): the axle is the body
y axis, ``e_axle = A e_y``; the wheelset's roll and yaw in the contact geometry's convention
``Rz(psi) Rx(phi)`` follow from ``e_axle`` (:func:`bogiesim.contact_user.normal_contact.axle_pose`). The
angular velocity is the node's ``omega = G(theta) dtheta/dt`` plus the prescribed spin
``Omega e_axle``, ``Omega = v / r`` with ``r`` the rolling radius of the centred wheelset
(ASSUMPTION A6 kept, with the loaded radius; the node's pitch coordinate is locked, so the spin is
not a coordinate). The centre moves at ``[v + dx, dy, dz]`` relative to the rails.

The generalized forces on the node are the resultant force and ``G^T tau`` for the resultant
moment ``tau`` about the centre (virtual work of ``omega = G dtheta/dt``).

Gyroscopic moment of the spin (optional, ``spin_inertia``): the node's rigid-body equations carry
the angular momentum of its own rotation ``omega_n = G dtheta/dt`` only. The prescribed spin adds
``H_s = I_y Omega e_axle`` (``I_y`` the spin inertia; the wheelset is axisymmetric, so its inertia
tensor is the same in the node's non-spinning frame). With ``Omega`` constant and ``e_axle``
turning with ``omega_n``, ``dH_s/dt = I_y Omega omega_n x e_axle``, which enters as the applied
moment ``tau_g = -I_y Omega (omega_n x e_axle)`` (the Resal-frame form of Euler's equations, e.g.
Garg & Dukkipati, Dynamics of Railway Vehicle Systems, 1984, ch. 7: a yaw rate ``dpsi`` gives the
roll moment ``+I_y Omega dpsi``, a roll rate ``dphi`` the yaw moment ``-I_y Omega dphi``). It does
no work (``tau_g . omega_n = 0``). The paper neglects it (section 2, A6).

Curved and irregular track (docs/track.md eq. M1-M3): the calls take the track under the
wheelset, ``track = [Omega, y_rail, dy_rail, z_rail, dz_rail, roll_rail, droll_rail]``
(:data:`bogiesim.models.physics.fast_multibody_contact.T_OMEGA` ...): the node's coordinates are
relative to the track frame at the wheelset, which turns at ``Omega = v kappa`` (the absolute
angular velocity gains ``Omega e_z``, the centre's velocity ``-Omega y e_x``); the contact is
solved relative to the rails, shifted by the irregularities' alignment and level and rolled by
their cross level (the pose and velocities turned into the rails' frame, the forces back); the
normal damping takes the penetration rate relative to the rails' surface. None (the default):
straight perfect track, the same operations as before exactly.

Speed (docs/performance.md): with numba installed, :meth:`WheelsetRailForces.generalized_forces`
runs the compiled kernel of :mod:`bogiesim.models.physics.fast_multibody_contact` (the same formulas, about 0.5 us
per call instead of 8-10 us); :meth:`WheelsetRailForces.generalized_forces_python` is the plain
path it is tested against and falls back to, and :meth:`WheelsetRailForces.evaluate` (the
per-sample outputs) stays on it.
"""

from __future__ import annotations

import math

import numpy as np

from bogiesim.contact_user import creep_laws
from bogiesim.contact_user.geometry import MAX_ABS_YAW, ConeWheelsetGeometry, ContactSolverError
from bogiesim.contact_user.normal_contact import (
    hertz_normal_force,
    hertz_normal_stiffness,
    wheel_gap,
)
from bogiesim.models.io.parameters import ParameterSet
from bogiesim.models.physics.traction import solve_spin_offset
from bogiesim.models.physics.wheel_rail import check_speed, creep_constants, numba_available

__all__ = ["WheelsetRailForces", "WHEEL_OUTPUTS"]

#: per-wheel quantities of :meth:`WheelsetRailForces.evaluate` (name, unit)
WHEEL_OUTPUTS = (
    ("N", "[N]"),
    ("penetration", "[m]"),
    ("Tx", "[N]"),
    ("Ty", "[N]"),
    ("Mz", "[N m]"),
    ("gamma1", "[-]"),
    ("gamma2", "[-]"),
    ("gamma6", "[1/m]"),
    ("contact_angle", "[rad]"),
    ("rolling_radius", "[m]"),
)


class WheelsetRailForces:
    """Contact forces of both wheels on one free wheelset body.

    Parameters
    ----------
    pset : ParameterSet
    speed : float
        Forward velocity v [m/s], > 0.
    creep_law : str
        A name of the creep-law registry (:mod:`bogiesim.contact_user.creep_laws`).
    normal_damping : float
        Linear damping ``d_N`` of each wheel's normal contact on the penetration rate [N s/m].
    spin_radius : float, optional
        Radius [m] of the prescribed spin ``Omega = v / spin_radius``; default ``r0``. The
        multibody model passes the loaded radius ``r0 + z0`` (the centre height of the centred
        wheelset at its static sink ``z0 < 0``), so that the centred wheelset rolls without
        longitudinal creepage: with ``r0`` both wheels would roll with a braking creepage
        ``-z0 / r0`` (1.7e-4 for the paper's loads), whose creep force changes with the normal
        force and couples the vertical motion to the yaw.
    spin_inertia : float, optional
        Spin (axle) moment of inertia ``I_y`` [kg m^2] for the gyroscopic moment of the
        prescribed spin (module docstring); 0 (default) leaves it out, as the paper does.
    fast : bool, optional
        Evaluate :meth:`generalized_forces` with the compiled kernel of
        :mod:`bogiesim.models.physics.fast_multibody_contact` (default: whenever numba is installed and
        ``BOGIESIM_NO_NUMBA`` is not set, as :class:`bogiesim.models.physics.wheel_rail.BogieWheelRail`).
        :meth:`generalized_forces_python` is the plain path; both give the same results to
        round-off (tests: 1e-10 relative), and every failure of the kernel is handed to the plain
        path, so exceptions and their messages are the same.
    """

    def __init__(
        self,
        pset: ParameterSet,
        speed: float,
        creep_law: str,
        normal_damping: float,
        spin_radius: float | None = None,
        spin_inertia: float = 0.0,
        *,
        fast: bool | None = None,
    ):
        check_speed(speed)
        self.law = creep_laws.get(creep_law)
        self.law_params = self.law.params()
        if not normal_damping >= 0.0:
            raise ValueError(f"normal damping must be >= 0, got {normal_damping!r} N s/m")
        wr = pset.wheel_rail
        self.speed = float(speed)
        self.friction = wr.friction_coefficient
        self.geometry = ConeWheelsetGeometry(
            half_gauge=wr.half_gauge,
            cone_slope=wr.cone_slope,
            nominal_rolling_radius=wr.nominal_rolling_radius,
        )
        self.r0 = wr.nominal_rolling_radius
        if spin_radius is None:
            spin_radius = self.r0
        if not 0.0 < spin_radius < math.inf:
            raise ValueError(f"spin radius must be positive, got {spin_radius!r} m")
        self.spin_radius = float(spin_radius)
        self.spin = self.speed / self.spin_radius  # ASSUMPTION A6: prescribed spin
        if not 0.0 <= spin_inertia < math.inf:
            raise ValueError(f"spin inertia must be >= 0 and finite, got {spin_inertia!r} kg m^2")
        self.spin_momentum = float(spin_inertia) * self.spin  # I_y Omega [kg m^2/s]
        self.hertz, self.G, self.kalker = creep_constants(wr)
        self.normal_stiffness = hertz_normal_stiffness(self.hertz)
        self.normal_damping = float(normal_damping)
        self.evaluations = 0
        #: the last spin offset dOmega [rad/s] of a call with a torque (its warm start)
        self.spin_offset = 0.0
        self.fast = numba_available() if fast is None else bool(fast)
        if self.fast:
            from bogiesim.models.physics import (
                fast_multibody_contact as _fast,  # imports numba: only when used
            )

            self._kernel = _fast.wheelset_forces_kernel
            self._track_kernel = _fast.wheelset_track_forces_kernel
            self._kernel_parameters = _fast.parameters(self)
            self._slots = (_fast.P_TORQUE_ON, _fast.P_TORQUE, _fast.P_SPIN_WARM)

    def reset_spin(self) -> None:
        """Forget the traction spin's warm start (plain path and kernel): a run's cold start."""
        self.spin_offset = 0.0
        if self.fast:
            self._kernel_parameters[self._slots[2]] = math.nan

    @property
    def kernel_spin_offset(self) -> float:
        """The kernel's last spin offset [rad/s] (NaN before a call with a torque, or without
        the kernel)."""
        return float(self._kernel_parameters[self._slots[2]]) if self.fast else math.nan

    # -- the hot path ---------------------------------------------------------------------------
    def fast_forces(self, q, q_t, track=None, torque=None):
        """The kernel's generalized forces (a tuple of 6 floats), or None.

        None: ``fast`` is off, or the kernel reported a status (a non-finite state, a contact
        failure, a torque beyond the adhesion limit or a non-finite force); the caller then runs
        :meth:`generalized_forces_python`, which raises or returns as documented there. A tuple
        is always finite. ``track``: the track under the wheelset (module docstring), a float64
        array of 7; ``torque``: as :meth:`generalized_forces_python`.
        """
        if self.fast:
            P = self._kernel_parameters
            if torque is None:
                P[self._slots[0]] = 0.0
            else:
                P[self._slots[0]] = 1.0
                P[self._slots[1]] = torque
            if track is None:
                Q, status = self._kernel(*q, *q_t, P)
            else:
                Q, status = self._track_kernel(*q, *q_t, P, np.asarray(track, dtype=float))
            if status == 0:
                self.evaluations += 1
                return Q
        return None

    def generalized_forces(self, q, q_t, details: bool = False, track=None, torque=None):
        """Generalized forces ``[Fx, Fy, Fz, Q_rx, Q_ry, Q_rz]`` of both wheels on the node.

        With ``fast`` (the default when numba is installed) and without ``details``, the
        compiled kernel of :mod:`bogiesim.models.physics.fast_multibody_contact` (:meth:`fast_forces`); every
        failure of the kernel is handed to :meth:`generalized_forces_python`, the plain path,
        whose parameters, results and exceptions these are.
        """
        if not details:
            Q = self.fast_forces(q, q_t, track, torque)
            if Q is not None:
                return list(Q)
        return self.generalized_forces_python(q, q_t, details, track, torque)

    def generalized_forces_python(
        self, q, q_t, details: bool = False, track=None, torque: float | None = None
    ):
        """Generalized forces ``[Fx, Fy, Fz, Q_rx, Q_ry, Q_rz]``: the plain Python path.

        Parameters
        ----------
        q, q_t : sequence of 6 floats
            The wheelset node's coordinates ``[x, y, z, rx, ry, rz]`` (displacements from the
            reference ``[x_ws, 0, r0]`` and Rxyz angles) [m, rad] and their rates.
        details : bool
            Also return the per-wheel quantities (:data:`WHEEL_OUTPUTS`, left then right).
        track : sequence of 7 floats, optional
            The track under the wheelset (module docstring); None: straight perfect track.
        torque : float, optional
            A torque on the axle [N m] (positive: traction): the spin is then ``v / r + dOmega``
            with the spin offset of the pitch balance (models/physics/traction.py, eq. TR1),
            solved from :attr:`spin_offset`; None: the prescribed spin.

        Raises
        ------
        ContactSolverError
            The wheelset's yaw is outside the contact model's range, the cone-line tangency does
            not exist or a contact point leaves the tread (ASSUMPTION A13).
        AdhesionLimitError
            The torque exceeds the adhesion limit (a ContactSolverError).
        """
        self.evaluations += 1
        y, z, rx, ry, rz = q[1], q[2], q[3], q[4], q[5]
        drx, dry, drz = q_t[3], q_t[4], q_t[5]
        (Omega, rail_y, rail_dy, rail_z, rail_dz, rail_roll, rail_droll) = (
            (0.0,) * 7 if track is None else (float(v) for v in track)
        )
        ca_r, sa_r = math.cos(rail_roll), math.sin(rail_roll)
        cx, sx = math.cos(rx), math.sin(rx)
        cy, sy = math.cos(ry), math.sin(ry)
        cz, sz = math.cos(rz), math.sin(rz)
        # e_axle = Rx Ry Rz e_y (second column of A)
        ax = -cy * sz
        ay = cx * cz - sx * sy * sz
        az = sx * cz + cx * sy * sz
        roll = math.asin(max(-1.0, min(1.0, az))) - rail_roll  # relative to the rails
        yaw = math.atan2(-ax, ay)
        if not abs(yaw) < MAX_ABS_YAW:
            raise ContactSolverError(
                f"wheelset yaw {yaw:.6g} rad outside the model range |yaw| < {MAX_ABS_YAW} rad"
            )
        # omega = G dtheta: columns e_x, Rx e_y, Rx Ry e_z; plus the prescribed spin; plus the
        # track frame's yaw rate (docs/track.md eq. M1)
        spin = self.spin
        wx = drx + sy * drz + spin * ax
        wy = cx * dry - sx * cy * drz + spin * ay
        wz = sx * dry + cx * cy * drz + spin * az + Omega
        v = self.speed
        vcx, vcy, vcz = v + q_t[0] - Omega * y, q_t[1], q_t[2]
        wxd, wyd, wzd = wx, wy, wz  # design-frame omega (gyroscopic moment)
        # into the rails' frame (eq. M2): rolled by rail_roll, shifted by rail_y, rail_z
        wy, wz = ca_r * wyd + sa_r * wzd, ca_r * wzd - sa_r * wyd
        vcy, vcz = ca_r * vcy + sa_r * vcz, ca_r * vcz - sa_r * vcy
        # the centre relative to the rails: shifted, then turned about the track's centre line
        # at rail level (no track: y and z exactly)
        dyr, dzr = y - rail_y, z - rail_z
        y = ca_r * dyr + sa_r * (self.r0 + dzr)
        z = ca_r * dzr - sa_r * dyr + (ca_r - 1.0) * self.r0
        cz_ = self.r0 + z  # centre height above rail top
        geometry = self.geometry
        width = geometry.tread_half_width
        G = self.G
        C11, C22, C23, C33 = self.kalker
        cH, dN = self.normal_stiffness, self.normal_damping
        Fx = Fy = Fz = 0.0
        Mx = My = Mz_ = 0.0
        out: list = []
        sides = []
        for side in (1, -1):
            try:
                w = wheel_gap(y, z, roll, yaw, geometry, side)
            except ValueError as exc:
                raise ContactSolverError(f"wheelset contact: {exc}") from None
            if abs(w.u1) > width:
                raise ContactSolverError(
                    f"wheelset contact: contact leaves the tread (u1 = {w.u1:.4g} m, limit "
                    f"{width:g} m; y={y:.6g} m, roll={roll:.6g} rad, yaw={yaw:.6g} rad)"
                )
            sides.append((side, w))
        # the axle in the rails' frame (the spin's direction there)
        ex, ey, ez = ax, ca_r * ay + sa_r * az, ca_r * az - sa_r * ay

        def wheel(side, w, d):
            """One wheel's (N, delta, Tx, Ty, Mz, g1, g2, g6, lever, n) at the spin offset d."""
            ny, nz = w.ny, w.nz
            # lever p - c from the centre to the contact point (on the rail line, z = 0)
            rx_, ry_, rz_ = w.px, w.py - y, -cz_
            ox, oy, oz = wx + d * ex, wy + d * ey, wz + d * ez
            # slip velocity of the wheel's material point v_c + omega x r
            sxv = vcx + oy * rz_ - oz * ry_
            syv = vcy + oz * rx_ - ox * rz_
            szv = vcz + ox * ry_ - oy * rx_
            delta = -w.normal_gap
            # relative to the rails' surface (eq. M3)
            delta_rate = -(
                (syv - rail_dy) * ny
                + (szv - rail_dz - side * geometry.half_gauge * rail_droll) * nz
            )
            N = hertz_normal_force(delta, cH, dN, delta_rate)
            g1 = sxv / v
            g2 = (syv * nz - szv * ny) / v  # t2 = n x t1 = [0, nz, -ny]
            g6 = (oy * ny + oz * nz) / v
            if N > 0.0:
                a, b = self.hertz.semi_axes(N)
                Tx, Ty, Mz = self.law.forces(
                    g1, g2, g6, N, a, b, G, C11, C22, C23, C33, self.friction, v, self.law_params
                )
            else:  # the wheel has lifted: no contact patch, no creep force
                Tx = Ty = Mz = 0.0
            return N, delta, Tx, Ty, Mz, g1, g2, g6, (rx_, ry_, rz_), (ny, nz)

        d_spin = 0.0
        if torque is not None:  # the spin from the pitch balance (traction.py, eq. TR1)

            def moment(d):
                m = 0.0
                for side, w in sides:
                    N, _, Tx, Ty, Mz, *_, (rx_, ry_, rz_), (ny, nz) = wheel(side, w, d)
                    fx, fy, fz = Tx, nz * Ty + ny * N, -ny * Ty + nz * N
                    m += (
                        ex * (ry_ * fz - rz_ * fy)
                        + ey * (rz_ * fx - rx_ * fz)
                        + ez * (rx_ * fy - ry_ * fx)
                        + (ey * ny + ez * nz) * Mz
                    )
                return m

            d_spin = solve_spin_offset(moment, float(torque), self.spin, self.spin_offset)
            self.spin_offset = d_spin
            # the design-frame omega of the gyroscopic moment includes the spin offset
            wxd, wyd, wzd = wxd + d_spin * ax, wyd + d_spin * ay, wzd + d_spin * az
        for side, w in sides:
            N, delta, Tx, Ty, Mz, g1, g2, g6, (rx_, ry_, rz_), (ny, nz) = wheel(side, w, d_spin)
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
            if details:
                out.append(
                    (N, max(delta, 0.0), Tx, Ty, Mz, g1, g2, g6, w.contact_angle, w.rolling_radius)
                )
        # back from the rails' frame
        Fy, Fz = ca_r * Fy - sa_r * Fz, sa_r * Fy + ca_r * Fz
        My, Mz_ = ca_r * My - sa_r * Mz_, sa_r * My + ca_r * Mz_
        h = self.spin_momentum
        if h:
            # gyroscopic moment -I_y Omega (omega_n x e_axle); omega_n x e_axle = omega x e_axle
            Mx -= h * (wyd * az - wzd * ay)
            My -= h * (wzd * ax - wxd * az)
            Mz_ -= h * (wxd * ay - wyd * ax)
        # rotation coordinates: G^T tau
        Qrx = Mx
        Qry = cx * My + sx * Mz_
        Qrz = sy * Mx - sx * cy * My + cx * cy * Mz_
        Q = [Fx, Fy, Fz, Qrx, Qry, Qrz]
        if details:
            return Q, out, (roll, yaw)
        return Q

    def evaluate(self, q, q_t, track=None, torque=None):
        """Per-wheel quantities at one state: ``(Q, [left, right], (roll, yaw))``.

        Each wheel is a tuple in the order of :data:`WHEEL_OUTPUTS`: normal force [N],
        penetration [m], Tx, Ty [N], Mz [N m], gamma1, gamma2 [-], gamma6 [1/m], contact angle
        [rad], rolling radius [m].
        """
        return self.generalized_forces_python(q, q_t, details=True, track=track, torque=torque)
