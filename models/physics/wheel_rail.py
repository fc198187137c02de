"""Wheel-rail force effects on the 2-DOF bogie: contact geometry, normal reactions, creep.

One object, :class:`BogieWheelRail`, turns the bogie state ``(y, psi, dy, dpsi)`` at a forward
speed into the generalized forces ``(Q_y, Q_psi)`` of all four wheels (paper eq. 11, 22, 26),
calling only the pure functions of :mod:`contact_user`. The Exudyn model and the reduced model
both use it, so that they differ only in how they integrate.

Kinematics (paper section 4.3, 5.1): the bogie mass centre is at ``[0, y, h]`` in the track frame
RWa, yawed by ``psi``. Wheelset ``i`` is rigidly attached at ``[x_i, 0, z_ws]`` in the bogie frame,
so its centre's lateral track position is ``y + x_i sin(psi)`` and its yaw is ``psi``; its vertical
displacement ``z_i`` and roll ``phi_i`` follow from contact (eq. 8-10). Its angular velocity is
``dpsi e_z + dphi_i e_x' + Omega e_axle`` with the spin ``Omega = v / r0``.

ASSUMPTIONS (docs/model.md):
- spin ``Omega = v / r0`` (the wheelsets' pitch freedom is not modelled, paper 5.1);
- normal forces from the static equilibrium of each wheelset under its share of the load,
  ``(m_B + 0.5 m_CASE) g / 2`` (eq. 19-21), keeping only the normal reactions: vertical force
  and roll moment about the wheelset's longitudinal axis (the paper's eq. 20 with all six
  reaction components is rank-deficient for a biconic wheelset, see docs/model.md);
- the contact frame's rolling direction is the rail tangent.

Seams: the wheel-rail geometry is a contact model of :mod:`bogiesim.contact_user.wheelset_contact`
(today the paper's cone on a line, :func:`contact_model`), and the creep law an entry of the
registry :mod:`bogiesim.contact_user.creep_laws`; both have compiled twins that the kernel
calls.

Curved and irregular track (docs/track.md): with a ``track`` the bogie state is relative to the
track frame at the bogie centre's distance ``s`` along the track, which the force calls then
take; every wheelset meets the track at ``s + x_i`` (its rails' offset, heading change and
alignment), its creepages carry the frame's yaw rate ``Omega = v kappa`` and its wheels' Q the
quasi-static load transfer of the unbalanced lateral acceleration. A track without curves, cant
or irregularities (:func:`bogiesim.models.physics.track.is_straight_and_perfect`) runs today's
straight-track code, bit for bit.

Speed (docs/performance.md): with numba installed, :meth:`BogieWheelRail.generalized_forces` and
:meth:`BogieWheelRail.evaluate` run the compiled kernel of
:mod:`bogiesim.models.physics.fast_wheel_rail` (the same formulas, about 1 us and 12 us per call
instead of 30 us and 300 us); ``generalized_forces_python`` and ``evaluate_python`` are the plain
paths they are tested against.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from bogiesim.contact_user import creep_laws
from bogiesim.contact_user.contact_table import build_contact_table
from bogiesim.contact_user.creep import creepages, slip_velocity
from bogiesim.contact_user.geometry import ConeWheelsetGeometry
from bogiesim.contact_user.hertz import hertz_shape
from bogiesim.contact_user.kalker import (
    combined_elastic_constants,
    kalker_coefficients,
    shear_modulus,
)
from bogiesim.contact_user.normal_contact import hertz_normal_stiffness
from bogiesim.contact_user.profile_contact import WheelsetTrackLayout
from bogiesim.contact_user.profiles import get_profile
from bogiesim.contact_user.table_contact import ProfileTableContact
from bogiesim.contact_user.transform import contact_wrench
from bogiesim.contact_user.wheelset_contact import FLANGE_ANGLE, ConeOnLineContact, PatchShape
from bogiesim.models.io.parameters import ParameterSet
from bogiesim.models.io.tables import WHEELS
from bogiesim.models.physics import track as tk
from bogiesim.models.physics.traction import solve_spin_offset

__all__ = [
    "BogieWheelRail",
    "WheelForces",
    "ContactEvaluation",
    "WHEELS",
    "numba_available",
    "check_speed",
    "creep_constants",
    "contact_model",
    "load_transfer_coefficient",
]


def numba_available() -> bool:
    """True if numba can be imported (without importing it; ``BOGIESIM_NO_NUMBA`` set: False)."""
    global _NUMBA
    if _NUMBA is None:
        import importlib.util
        import os

        _NUMBA = (
            not os.environ.get("BOGIESIM_NO_NUMBA")
            and importlib.util.find_spec("numba") is not None
        )
    return _NUMBA


_NUMBA: bool | None = None


@dataclass(frozen=True)
class WheelForces:
    """Contact quantities of one wheel (forces on the wheel, contact frame).

    With two-point contact the creepages, rolling radius and contact angle are those of the
    wheel's first patch (the rigid contact point) and the forces and moment are summed over its
    patches (``force``: the resultant in RWa).
    """

    wheelset: int
    side: str
    gamma1: float  # longitudinal creepage [-]
    gamma2: float  # lateral creepage [-]
    gamma6: float  # spin creepage [1/m]
    Tx: float  # longitudinal creep force [N]
    Ty: float  # lateral creep force [N]
    Mz: float  # spin creep moment [N m]
    N: float  # normal force [N]
    rolling_radius: float  # [m]
    contact_angle: float  # [rad]
    force: np.ndarray  # total contact force (creep + normal) in RWa [N]
    flange_N: float = 0.0  # normal force of the wheel's flange patches [N] (FLANGE_ANGLE)
    #: quasi-static wheel-load transfer of the unbalanced lateral acceleration [N] (curved track;
    #: added to Q, not to the contact's normal force: docs/track.md)
    load_transfer: float = 0.0

    @property
    def Y(self) -> float:
        """Lateral force of the wheel on the rail [N], track frame, positive to the left
        (EN 14363): minus the lateral component of the contact force on the wheel (on a curved
        track in the track frame at the wheelset: perpendicular to its rails)."""
        return -float(self.force[1])

    @property
    def Q(self) -> float:
        """Vertical force of the wheel on the rail [N] (its load, positive downwards): the
        contact's vertical force plus the quasi-static load transfer."""
        return float(self.force[2]) + float(self.load_transfer)


@dataclass(frozen=True)
class ContactEvaluation:
    """All wheels at one state."""

    Qy: float  # lateral generalized force on the bogie [N]
    Qpsi: float  # yaw generalized moment on the bogie [N m]
    wheels: tuple  # 4 x WheelForces in WHEELS order
    wheelset_lateral: tuple  # lateral track positions of the wheelset centres [m]
    wheelset_roll: tuple  # [rad]
    wheelset_z: tuple  # [m]
    #: yaw of each wheelset relative to its rails [rad] (on a curved track the angle of attack)
    wheelset_yaw: tuple = ()


def _add_patch(wheels: list, w: WheelForces) -> None:
    """Record patch ``w``: a new wheel, or a second patch of a wheel already recorded (the
    flange), whose forces then add to the wheel's."""
    for k, o in enumerate(wheels):
        if o.wheelset == w.wheelset and o.side == w.side:
            wheels[k] = dataclasses.replace(
                o,
                Tx=o.Tx + w.Tx,
                Ty=o.Ty + w.Ty,
                Mz=o.Mz + w.Mz,
                N=o.N + w.N,
                force=o.force + w.force,
                flange_N=o.flange_N + w.flange_N,
            )
            return
    wheels.append(w)


def check_speed(speed: float) -> None:
    """ValueError unless ``speed`` [m/s] is positive and finite."""
    if not (speed > 0 and math.isfinite(speed)):
        raise ValueError(f"forward speed must be positive and finite, got {speed!r} m/s")


def creep_constants(wr):
    """``(HertzShape, G [Pa], (C11, C22, C23, C33))`` of a parameter set's wheel and rail.

    The Hertz shape and Kalker's coefficients depend only on the constant principal radii
    (paper 4.2.1, 4.3.1, 6.5; assumption A9), so they are computed once per model.
    """
    shape = hertz_shape(
        (wr.wheel.radius_longitudinal, wr.wheel.radius_lateral),
        (wr.rail.radius_longitudinal, wr.rail.radius_lateral),
        wr.wheel.youngs_modulus,
        wr.wheel.poissons_ratio,
        wr.rail.youngs_modulus,
        wr.rail.poissons_ratio,
    )
    G, nu = combined_elastic_constants(
        shear_modulus(wr.wheel.youngs_modulus, wr.wheel.poissons_ratio),
        wr.wheel.poissons_ratio,
        shear_modulus(wr.rail.youngs_modulus, wr.rail.poissons_ratio),
        wr.rail.poissons_ratio,
    )
    if abs(nu - 0.25) > 1e-12:
        raise ValueError(f"Kalker's table is for nu = 0.25; the parameter set gives {nu:g}")
    return shape, G, kalker_coefficients(shape.a_over_b)


def contact_model(
    pset: ParameterSet, options=None, load: float | None = None, file: str | None = None
):
    """The wheel-rail contact model of a parameter set and a scenario's ``wheel rail:`` block.

    Without ``options``: the paper's cone on a line
    (:class:`~bogiesim.contact_user.wheelset_contact.ConeOnLineContact`) with the Hertz shape and
    Kalker coefficients of its constant principal radii (A9). With
    :class:`~bogiesim.models.io.wheel_rail_options.WheelRailOptions`: the profile pair's contact
    table (:class:`~bogiesim.contact_user.table_contact.ProfileTableContact`), built once per
    process for its inputs (and its geometric table cached on disk), with normal-force shares for
    the wheelset ``load`` [N] (default: half the bogie load, paper eq. 19); ``file`` resolves
    relative profile paths (the scenario file).
    """
    wr = pset.wheel_rail
    shape, _, kalker = creep_constants(wr)
    cone_shape = PatchShape(shape.ca, shape.cb, *kalker)
    if options is None:
        geometry = ConeWheelsetGeometry(
            half_gauge=wr.half_gauge,
            cone_slope=wr.cone_slope,
            nominal_rolling_radius=wr.nominal_rolling_radius,
        )
        return ConeOnLineContact(geometry, cone_shape, wr.flange_clearance)
    load = 0.5 * pset.bogie_load if load is None else float(load)
    r0 = options.nominal_rolling_radius or wr.nominal_rolling_radius
    key = (options, file, r0, load, wr.half_gauge, wr.wheel, wr.rail, cone_shape)
    if key not in _PROFILE_CONTACTS:
        wheel = get_profile(
            options.wheel_profile, "wheel", file=file, key="wheel rail.wheel profile"
        )
        rail = get_profile(options.rail_profile, "rail", file=file, key="wheel rail.rail profile")
        layout = WheelsetTrackLayout(
            wheel,
            rail,
            r0,
            rail_inclination=options.inclination,
            gauge=options.gauge,
            flange_back_distance=options.flange_back,
            half_gauge=wr.half_gauge if (rail.knife_edge or wheel.flange_back is None) else None,
        )
        table = build_contact_table(
            layout,
            wheel_load=0.5 * load,
            youngs_modulus=wr.wheel.youngs_modulus,
            poisson_ratio=wr.wheel.poissons_ratio,
        )
        fallback = (cone_shape, hertz_normal_stiffness(shape))
        _PROFILE_CONTACTS[key] = ProfileTableContact(
            table,
            load,
            wr.wheel.youngs_modulus,
            wr.wheel.poissons_ratio,
            wr.rail.youngs_modulus,
            wr.rail.poissons_ratio,
            fallback_shape=fallback,
            rail_lateral_stiffness=options.rail_lateral_stiffness,
            flange_clearance=wr.flange_clearance,
        )
    return _PROFILE_CONTACTS[key]


#: profile contact models built in this process, by their inputs
_PROFILE_CONTACTS: dict = {}


def load_transfer_coefficient(
    pset: ParameterSet, rail_centre_distance: float = tk.STANDARD_RAIL_CENTRE_DISTANCE
) -> float:
    """``m h / (2 b0)`` [kg]: the quasi-static wheel-load transfer per wheelset is this times
    the unbalanced lateral acceleration ``a_q`` [N] (moment balance about the rails of the
    lateral inertial force ``m a_q`` acting at height ``h``, EN 14363 / Knothe & Stichel 2017,
    ch. 9: ``dQ = m a_q h / (2 b0)``).

    ASSUMPTION (the 2-DOF models have no roll): ``m`` is the wheelset's share of the load the
    bogie's wheels carry, ``(m_B + 0.5 m_CASE) / 2`` (paper eq. 18-19), ``h`` the height of the
    common mass centre of the bogie (``mass centre height``) and half the car body (its ``mass
    centre`` z) above rail top, ``b0 = e / 2`` half the rail centre distance. The car body's
    roll on its springs, which moves its mass centre outwards and raises the transfer by some
    10 to 30 % (the flexibility coefficient), is left out.
    """
    b = pset.bogie
    m_b = float(b.mass)
    m_c = 0.5 * float(pset.car_body.mass)
    h = (m_b * float(b.mass_centre_height) + m_c * float(pset.car_body.mass_centre[2])) / (
        m_b + m_c
    )
    return 0.5 * (m_b + m_c) * h / rail_centre_distance


class BogieWheelRail:
    """Contact and creep forces of the four wheels of the paper's bogie at a forward speed.

    Parameters
    ----------
    pset : ParameterSet
    speed : float
        Forward velocity v [m/s], > 0.
    creep_law : str
        A name of the creep-law registry (:data:`bogiesim.contact_user.creep_laws.NAMES`):
        ``"johnson_vermeulen"`` (saturated, paper 6.5.1), ``"linear"`` (Kalker's linear law only,
        for linear stability analysis), ...
    fast : bool, optional
        Evaluate :meth:`generalized_forces` and :meth:`evaluate` with the compiled kernel of
        :mod:`bogiesim.models.physics.fast_wheel_rail` (default: whenever numba is installed).
        :meth:`generalized_forces_python` and :meth:`evaluate_python` are the plain paths; both
        give the same results to round-off (tests: 1e-10 relative), and every failure of the
        kernel is handed to the plain path, so exceptions and their messages are the same.
    contact : WheelsetContactModel, optional
        The wheel-rail geometry (default :func:`contact_model` of the parameter set).
    traction : TractionTorque, optional
        A torque on each wheelset's axle (:mod:`bogiesim.models.physics.traction`): each
        wheelset's spin is then solved from its pitch balance (eq. TR1) at every force call (in
        the compiled kernels too, :mod:`bogiesim.models.physics.fast_traction`), and the force
        calls take the time ``t`` [s] of the torque table. None (default): the prescribed spin
        ``v / r0``.
    track : StraightTrack or SectionTrack, optional
        The track (:func:`bogiesim.models.physics.track.build_track`); None or a straight
        perfect one: today's straight-track paths. Otherwise the force calls take the bogie
        centre's distance ``s`` [m] along it (module docstring) and :attr:`curved` is True.
    load_transfer : float, optional
        ``m h / (2 b0)`` [kg] of the wheel-load transfer on a curved track (default
        :func:`load_transfer_coefficient` of the parameter set and the track's rail centre
        distance).
    """

    def __init__(
        self,
        pset: ParameterSet,
        speed: float,
        creep_law: str,
        *,
        fast: bool | None = None,
        contact=None,
        track=None,
        load_transfer: float | None = None,
        traction=None,
    ):
        check_speed(speed)
        self.law = creep_laws.get(creep_law)
        self.law_params = self.law.params()
        wr = pset.wheel_rail
        self.speed = float(speed)
        self.friction = wr.friction_coefficient
        self.contact = contact if contact is not None else contact_model(pset)
        self.r0 = self.contact.nominal_rolling_radius
        self.spin = self.speed / self.r0  # ASSUMPTION: Omega = v / r0
        self.h = pset.bogie.mass_centre_height
        self.wheelset_x = tuple(pset.bogie.wheelset_x)
        self.wheelset_z = pset.bogie.wheelset_z
        self.wheelset_load = 0.5 * pset.bogie_load  # eq. 19
        _, self.G, _ = creep_constants(wr)
        self.gravity = float(pset.gravity)
        self.track = track
        #: True on a track with curves, cant or irregularities (the force calls need ``s``)
        self.curved = not tk.is_straight_and_perfect(track)
        if self.curved:
            self.track_tables = track.arrays()
            self.load_transfer = (
                load_transfer_coefficient(pset, track.rail_centre_distance)
                if load_transfer is None
                else float(load_transfer)
            )
            self._geom = np.zeros(tk.N_GEOM * len(self.wheelset_x))
            self._frame = np.zeros(tk.N_OUT)
            self._scratch = np.zeros(tk.N_OUT)
        #: the torques on the axles (None: the prescribed spin)
        self.traction = traction
        if traction is not None and traction.n_wheelsets != len(self.wheelset_x):
            raise ValueError(
                f"traction: {traction.n_wheelsets} torques for {len(self.wheelset_x)} wheelsets"
            )
        #: the plain paths' last spin offsets dOmega [rad/s] per wheelset (their warm start;
        #: zeros without traction; the ``_warm`` reset below resets them too)
        self.spin_offsets = [0.0] * len(self.wheelset_x)
        self.fast = numba_available() if fast is None else bool(fast)
        if self.fast:
            from bogiesim.models.physics import fast_wheel_rail as _fast  # imports numba

            self._kernel = (
                _fast.bogie_track_forces_kernel if self.curved else _fast.bogie_forces_kernel
            )
            self._kernel_parameters = _fast.parameters(self)
            self._kernel_x = np.array(self.wheelset_x, dtype=float)
            # the last roll of each wheelset, then (with traction) its last spin offset
            self._kernel_warm = np.full(2 * len(self.wheelset_x), np.nan)
            self._torque_slots = _fast.torque_slots(self._kernel_parameters)
            if traction is not None:  # a constant torque stays in P (the fused kernels read it)
                self._kernel_parameters[self._torque_slots] = traction.at(0.0)
            #: a torque table: the kernel's torques are written at every call's time
            self._torque_table = traction is not None and traction.time is not None
            self._kernel_scratch = _fast.new_scratch()
            self._kernel_no_details = _fast.NO_DETAILS
            self._kernel_details = _fast.new_details(len(self.wheelset_x))
            self._detail_slots = (_fast.WHEELSET_SLOTS, _fast.WHEEL_SLOTS)
            self._block_s = _fast.K_S
            #: the kernel's track block (empty on straight track; the reduced model's fused
            #: right-hand side shares it)
            self.track_block = (
                _fast.track_block(
                    self.track_tables,
                    self.speed,
                    self.wheelset_x,
                    gravity=self.gravity,
                    transfer=self.load_transfer,
                )
                if self.curved
                else _fast.NO_TRACK
            )
        self._warm = [None] * len(self.wheelset_x)

    @property
    def kernel_spin_offsets(self) -> list:
        """The compiled kernel's last spin offsets dOmega [rad/s] per wheelset (NaN before its
        first call with a traction torque; the plain paths keep theirs in ``spin_offsets``)."""
        if not self.fast:
            return [math.nan] * len(self.wheelset_x)
        return self._kernel_warm[len(self.wheelset_x) :].tolist()

    @property
    def creep_law(self) -> str:
        """The creep law's registry name."""
        return self.law.name

    @property
    def kalker(self) -> tuple:
        """``(C11, C22, C23, C33)`` of the cone-on-line model's one patch shape (A9)."""
        s = self.contact.shape
        return s.C11, s.C22, s.C23, s.C33

    @property
    def geometry(self):
        """The contact model's geometry (the cone-on-line model's
        :class:`~bogiesim.contact_user.geometry.ConeWheelsetGeometry`)."""
        return self.contact.geometry

    # warm starts of the contact solver: the plain paths keep the last solution of each
    # wheelset, the kernel the last roll angle; assigning ``_warm`` (a reset) resets both
    @property
    def _warm(self):
        return self._warm_solutions

    @_warm.setter
    def _warm(self, value):
        self._warm_solutions = value
        self.spin_offsets = [0.0] * len(self.wheelset_x)  # the traction spins' warm start too
        if self.fast:
            self._kernel_warm[:] = np.nan

    # -- the hot path ---------------------------------------------------------------------------
    def _track_args(self, s):
        """The kernel's extra argument on a curved track (``s`` into the block), else none."""
        if not self.curved:
            return ()
        if s is None:
            raise ValueError(
                "on a curved or irregular track the forces need the bogie centre's distance s [m]"
            )
        self.track_block[self._block_s] = s
        return (self.track_block,)

    def generalized_forces(
        self,
        y: float,
        psi: float,
        dy: float,
        dpsi: float,
        s: float | None = None,
        t: float = 0.0,
    ):
        """``(Q_y [N], Q_psi [N m])`` of all wheels on the bogie (paper eq. 22 + 26).

        With ``fast`` (the default when numba is installed) the compiled kernel of
        :mod:`bogiesim.models.physics.fast_wheel_rail` (about 1 us); it hands every failure
        (contact off the tread, yaw out of range, no convergence, a non-finite force) to
        :meth:`generalized_forces_python`, which raises or returns as documented there.
        ``s`` [m]: the bogie centre's distance along a curved track (required there, else
        ignored); ``t`` [s]: the time of the ``traction`` torque table (else ignored).
        """
        if self.fast:
            if self._torque_table:
                self._kernel_parameters[self._torque_slots] = self.traction.at(t)
            Qy, Qpsi, status = self._kernel(
                y,
                psi,
                dy,
                dpsi,
                self._kernel_parameters,
                self._kernel_x,
                self._kernel_warm,
                self._kernel_scratch,
                self._kernel_no_details,
                *self._track_args(s),
            )
            if status == 0:
                return Qy, Qpsi
        return self.generalized_forces_python(y, psi, dy, dpsi, s, t)

    def generalized_forces_python(
        self,
        y: float,
        psi: float,
        dy: float,
        dpsi: float,
        s: float | None = None,
        t: float = 0.0,
    ):
        """``(Q_y [N], Q_psi [N m])``: the plain Python path of :meth:`generalized_forces`.

        The same equations as :meth:`evaluate_python`, without its per-wheel records: the contact
        model's patches (:meth:`WheelsetContactModel.state`), the slip velocity and creepages
        (eq. 25) written out with Python floats because this runs inside the solvers' force
        loops, the registry's creep law per patch (eq. 23-24 and its saturation), and the
        generalized forces (eq. 22 + 26). Tests check both paths agree to 1e-10.
        """
        if self.curved:
            Qy, Qpsi = self._wheels_track(y, psi, dy, dpsi, s, t)
        else:
            Qy, Qpsi = self._wheels(y, psi, dy, dpsi, t)
        return float(Qy), float(Qpsi)

    def track_geometry(self, s: float | None):
        """``(frame, geometry)``: the track at the bogie centre ``s`` [m] (slots
        :data:`bogiesim.models.physics.track.THETA` ...) and under each wheelset (rows of
        :data:`~bogiesim.models.physics.track.G_DTHETA` ...), by the plain twins of the kernel's
        track functions on the same tables.

        Raises
        ------
        ValueError
            Not a curved track, ``s`` missing, or a wheelset off the track.
        """
        if not self.curved:
            raise ValueError("the track is straight and perfect: no track geometry")
        if s is None:
            raise ValueError(
                "on a curved or irregular track the forces need the bogie centre's distance s [m]"
            )
        T = self.track_tables
        s = float(s)
        if tk.track_state_python(tk.clamp_to_track(s, T.params), *T, self._frame) != tk.OK:
            raise ValueError(
                f"the bogie centre s = {s:g} m is off the track "
                f"{T.params[0]:g} ... {T.params[1]:g} m"
            )
        theta_s, kappa_s = self._frame[tk.THETA], self._frame[tk.KAPPA]
        for i, x_i in enumerate(self.wheelset_x):
            if (
                tk.wheelset_geometry_python(
                    s, float(x_i), theta_s, kappa_s, *T, self._scratch, self._geom, i
                )
                != tk.OK
            ):
                raise ValueError(
                    f"wheelset {i + 1} at s = {s + x_i:g} m is off the track "
                    f"{T.params[0]:g} ... {T.params[1]:g} m"
                )
        return self._frame.copy(), self._geom.reshape(-1, tk.N_GEOM).copy()

    def wheelset_lateral_on_track(self, y: float, psi: float, s: float | None = None):
        """Lateral positions of the wheelset centres relative to their rails [m]: ``y + x_i
        sin(psi)`` on straight track, minus the design line's offset and the rails' alignment
        under each wheelset on a curved one."""
        sp = math.sin(psi)
        lateral = [y + x_i * sp for x_i in self.wheelset_x]
        if not self.curved:
            return lateral
        _, geom = self.track_geometry(s)
        return [v - g[tk.G_D] - g[tk.G_ALIGN] for v, g in zip(lateral, geom)]

    def _wheelset_on_track(self, i, y, psi, dy, dpsi, cpsi, spsi, kappa_s, geom):
        """The wheelset ``i`` relative to its rails (docs/track.md, eq. T2-T4):
        ``(y_r, psi_r, dy_r, dpsi_r, xc, yc, vxs, vys, dth)``, as the kernel forms them."""
        v = self.speed
        x_i = self.wheelset_x[i]
        g = geom[i]
        dth = float(g[tk.G_DTHETA])
        xc = x_i * cpsi
        yc = y + x_i * spsi
        y_r = yc - float(g[tk.G_D]) - float(g[tk.G_ALIGN])
        psi_r = psi - dth
        dy_r = dy + x_i * cpsi * dpsi - v * (float(g[tk.G_DD]) + float(g[tk.G_DALIGN]))
        dpsi_r = dpsi - v * (float(g[tk.G_KAPPA]) - kappa_s)
        Omega = v * kappa_s
        vxs = v - Omega * yc - x_i * spsi * dpsi
        vys = Omega * xc + dy + x_i * cpsi * dpsi
        return y_r, psi_r, dy_r, dpsi_r, xc, yc, vxs, vys, dth

    def _spin_offset(self, i, torque, t, patches, cy, cz, vc, w_rest, e_axle) -> float:
        """The spin offset dOmega [rad/s] of wheelset ``i`` that balances ``torque`` [N m]
        (:mod:`bogiesim.models.physics.traction`, eq. TR1), by
        :func:`~bogiesim.models.physics.traction.solve_spin_offset` from the last solution.

        ``t`` [s]: the time (for the message of an adhesion limit); ``patches``: the contact
        model's patches; ``cy, cz``: the wheelset centre's lateral and
        vertical position (the patches' points are relative to its ``x``); ``vc``: its velocity;
        ``w_rest``: its angular velocity without the spin; ``e_axle``: the axle's direction. The
        creepages are ``gamma_0 + dOmega dgamma`` (traction.py).
        """
        v = self.speed
        spin = self.spin
        ex, ey, ez = e_axle
        wx = w_rest[0] + spin * ex
        wy = w_rest[1] + spin * ey
        wz = w_rest[2] + spin * ez
        vcx, vcy, vcz = vc
        rows = []
        normal_moment = 0.0
        for p in patches:
            N = p.normal_force
            if not N > 0.0:
                continue
            px, py, pz = p.point.tolist()
            rx, ry, rz = px, py - cy, pz - cz
            (t1x, t2x, nx), (t1y, t2y, ny), (t1z, t2z, nz) = p.frame.tolist()
            sx = vcx + wy * rz - wz * ry
            sy = vcy + wz * rx - wx * rz
            sz = vcz + wx * ry - wy * rx
            # e x r: the slip velocity per unit spin offset
            qx, qy, qz = ey * rz - ez * ry, ez * rx - ex * rz, ex * ry - ey * rx
            d1 = (qx * t1x + qy * t1y + qz * t1z) / v
            d2 = (qx * t2x + qy * t2y + qz * t2z) / v
            d6 = (ex * nx + ey * ny + ez * nz) / v
            g1 = (sx * t1x + sy * t1y + sz * t1z) / v
            g2 = (sx * t2x + sy * t2y + sz * t2z) / v
            g6 = (wx * nx + wy * ny + wz * nz) / v
            normal_moment += N * (qx * nx + qy * ny + qz * nz)
            a, b = p.shape.semi_axes(N)
            rows.append((g1, g2, g6, d1, d2, d6, N, a, b, p.shape))
        law, params = self.law.forces, self.law_params
        G, mu = self.G, self.friction

        def moment(d):
            m = normal_moment
            for g1, g2, g6, d1, d2, d6, N, a, b, sh in rows:
                Tx, Ty, Mz = law(
                    g1 + d * d1,
                    g2 + d * d2,
                    g6 + d * d6,
                    N,
                    a,
                    b,
                    G,
                    sh.C11,
                    sh.C22,
                    sh.C23,
                    sh.C33,
                    mu,
                    v,
                    params,
                )
                m += v * (d1 * Tx + d2 * Ty + d6 * Mz)
            return m

        d = solve_spin_offset(moment, torque, spin, self.spin_offsets[i], wheelset=i + 1, t=t)
        self.spin_offsets[i] = d
        return d

    def _wheels_track(self, y, psi, dy, dpsi, s, t=0.0):
        """``(Q_y, Q_psi)`` on a curved track: the formulas of
        :func:`bogiesim.models.physics.fast_wheel_rail.bogie_track_forces_kernel`."""
        torques = None if self.traction is None else self.traction.at(t)
        frame, geom = self.track_geometry(s)
        kappa_s = float(frame[tk.KAPPA])
        cpsi, spsi = math.cos(psi), math.sin(psi)
        v = self.speed
        spin = self.spin
        Omega = v * kappa_s
        G = self.G
        mu = self.friction
        law, params = self.law.forces, self.law_params
        W = self.wheelset_load
        Qy = 0.0
        Qpsi = 0.0
        for i in range(len(self.wheelset_x)):
            (y_r, psi_r, dy_r, dpsi_r, xc, yc, vxs, vys, dth) = self._wheelset_on_track(
                i, y, psi, dy, dpsi, cpsi, spsi, kappa_s, geom
            )
            cth, sth = math.cos(dth), math.sin(dth)
            st = self.contact.state(y_r, psi_r, W, self._warm[i])
            self._warm[i] = st.warm
            (dz_dy, dz_dpsi), (dphi_dy, dphi_dpsi) = st.d_zroll_d_ypsi.tolist()
            dz = dz_dy * dy_r + dz_dpsi * dpsi_r
            dphi = dphi_dy * dy_r + dphi_dpsi * dpsi_r
            cphi, sphi = math.cos(st.roll), math.sin(st.roll)
            cpr, spr = math.cos(psi_r), math.sin(psi_r)
            cy, cz = y_r, self.r0 + st.z
            vcx = cth * vxs + sth * vys
            vcy = -sth * vxs + cth * vys
            vcz = dz
            spin_i = spin
            if torques is not None:  # the spin from the pitch balance (traction.py, TR1)
                spin_i += self._spin_offset(
                    i,
                    torques[i],
                    t,
                    st.patches,
                    cy,
                    cz,
                    (vcx, vcy, vcz),
                    (dphi * cpr, dphi * spr, dpsi + Omega),
                    (-spr * cphi, cpr * cphi, sphi),
                )
            wx = dphi * cpr - spin_i * spr * cphi
            wy = dphi * spr + spin_i * cpr * cphi
            wz = dpsi + Omega + spin_i * sphi
            for p in st.patches:
                px, py, pz = p.point.tolist()
                (t1x, t2x, nx), (t1y, t2y, ny), (t1z, t2z, nz) = p.frame.tolist()
                rx, ry, rz = px, py - cy, pz - cz
                N = p.normal_force
                sx = vcx + wy * rz - wz * ry
                sy = vcy + wz * rx - wx * rz
                sz = vcz + wx * ry - wy * rx
                g1 = (sx * t1x + sy * t1y + sz * t1z) / v
                g2 = (sx * t2x + sy * t2y + sz * t2z) / v
                g6 = (wx * nx + wy * ny + wz * nz) / v
                if N > 0.0:
                    sh = p.shape
                    a, b = sh.semi_axes(N)
                    Tx, Ty, Mz = law(
                        g1, g2, g6, N, a, b, G, sh.C11, sh.C22, sh.C23, sh.C33, mu, v, params
                    )
                else:
                    Tx = Ty = Mz = 0.0
                fx = t1x * Tx + t2x * Ty + nx * N
                fy = t1y * Tx + t2y * Ty + ny * N
                fxs = cth * fx - sth * fy
                fys = sth * fx + cth * fy
                Qy += fys
                Qpsi += xc * fys - (yc - y) * fxs + (rx * fy - ry * fx) + nz * Mz
        return Qy, Qpsi

    def _wheels(self, y, psi, dy, dpsi, t=0.0):
        """``(Q_y, Q_psi)`` of :meth:`generalized_forces_python`."""
        torques = None if self.traction is None else self.traction.at(t)
        cpsi, spsi = math.cos(psi), math.sin(psi)
        v = self.speed
        spin = self.spin
        G = self.G
        mu = self.friction
        law, params = self.law.forces, self.law_params
        W = self.wheelset_load
        Qy = 0.0
        Qpsi = 0.0
        for i, x_i in enumerate(self.wheelset_x):
            y_i = y + x_i * spsi
            dy_i = dy + x_i * cpsi * dpsi
            st = self.contact.state(y_i, psi, W, self._warm[i])
            self._warm[i] = st.warm
            (dz_dy, dz_dpsi), (dphi_dy, dphi_dpsi) = st.d_zroll_d_ypsi.tolist()
            dz = dz_dy * dy_i + dz_dpsi * dpsi
            dphi = dphi_dy * dy_i + dphi_dpsi * dpsi
            cphi, sphi = math.cos(st.roll), math.sin(st.roll)
            cx, cy, cz = x_i * cpsi, y_i, self.r0 + st.z
            vcx, vcy, vcz = v - x_i * spsi * dpsi, dy_i, dz
            spin_i = spin
            if torques is not None:  # the spin from the pitch balance (traction.py, TR1)
                spin_i += self._spin_offset(
                    i,
                    torques[i],
                    t,
                    st.patches,
                    cy,
                    cz,
                    (vcx, vcy, vcz),
                    (dphi * cpsi, dphi * spsi, dpsi),
                    (-spsi * cphi, cpsi * cphi, sphi),
                )
            # omega = dpsi e_z + dphi e_x' + Omega e_axle, e_axle = Rz(psi) Rx(phi) e_y
            wx = dphi * cpsi - spin_i * spsi * cphi
            wy = dphi * spsi + spin_i * cpsi * cphi
            wz = dpsi + spin_i * sphi
            for p in st.patches:
                px, py, pz = p.point.tolist()
                px += cx
                (t1x, t2x, nx), (t1y, t2y, ny), (t1z, t2z, nz) = p.frame.tolist()
                rx, ry, rz = px - cx, py - cy, pz - cz
                N = p.normal_force
                # slip velocity v_c + omega x (p - c), creepages eq. 25
                sx = vcx + wy * rz - wz * ry
                sy = vcy + wz * rx - wx * rz
                sz = vcz + wx * ry - wy * rx
                g1 = (sx * t1x + sy * t1y + sz * t1z) / v
                g2 = (sx * t2x + sy * t2y + sz * t2z) / v
                g6 = (wx * nx + wy * ny + wz * nz) / v
                if N > 0.0:
                    s = p.shape
                    a, b = s.semi_axes(N)
                    Tx, Ty, Mz = law(
                        g1, g2, g6, N, a, b, G, s.C11, s.C22, s.C23, s.C33, mu, v, params
                    )
                else:  # unloaded patch
                    Tx = Ty = Mz = 0.0
                fx = t1x * Tx + t2x * Ty + nx * N
                fy = t1y * Tx + t2y * Ty + ny * N
                # moment about the bogie mass centre [0, y, h]: lever p - c_B
                Qy += fy
                Qpsi += px * fy - (py - y) * fx + nz * Mz
        return Qy, Qpsi

    def evaluate(
        self,
        y: float,
        psi: float,
        dy: float,
        dpsi: float,
        s: float | None = None,
        t: float = 0.0,
    ) -> ContactEvaluation:
        """All contact quantities at one bogie state.

        With ``fast``, the compiled kernel of :mod:`bogiesim.models.physics.fast_wheel_rail`
        fills them in (about 12 us instead of 300 us, for the per-sample post-processing of the
        runs); every failure of the kernel is handed to :meth:`evaluate_python`, the plain
        (reference) path. ``s`` [m], ``t`` [s]: as :meth:`generalized_forces`.
        """
        if self.fast:
            d = self._kernel_details
            if self._torque_table:
                self._kernel_parameters[self._torque_slots] = self.traction.at(t)
            Qy, Qpsi, status = self._kernel(
                y,
                psi,
                dy,
                dpsi,
                self._kernel_parameters,
                self._kernel_x,
                self._kernel_warm,
                self._kernel_scratch,
                d,
                *self._track_args(s),
            )
            if status == 0:
                return self._evaluation_from_details(Qy, Qpsi, d.tolist())
        return self.evaluate_python(y, psi, dy, dpsi, s, t)

    def _evaluation_from_details(self, Qy, Qpsi, d) -> ContactEvaluation:
        n_ws = len(self.wheelset_x)
        per_ws = len(d) // n_ws
        wheels, lat, rolls, zs, yaws = [], [], [], [], []
        n_slots, n_wheel = self._detail_slots
        for i in range(n_ws):
            base = i * per_ws
            lat.append(d[base])
            rolls.append(d[base + 1])
            zs.append(d[base + 2])
            yaws.append(d[base + 3])
            for k, side in enumerate(("left", "right")):
                j = base + n_slots + n_wheel * k
                (g1, g2, g6, Tx, Ty, Mz, N, rho, delta, fx, fy, fz, flange, transfer) = d[
                    j : j + n_wheel
                ]
                wheels.append(
                    WheelForces(
                        i + 1,
                        side,
                        g1,
                        g2,
                        g6,
                        Tx,
                        Ty,
                        Mz,
                        N,
                        rho,
                        delta,
                        np.array((fx, fy, fz)),
                        flange,
                        transfer,
                    )
                )
        return ContactEvaluation(
            Qy, Qpsi, tuple(wheels), tuple(lat), tuple(rolls), tuple(zs), tuple(yaws)
        )

    def evaluate_python(
        self,
        y: float,
        psi: float,
        dy: float,
        dpsi: float,
        s: float | None = None,
        t: float = 0.0,
    ) -> ContactEvaluation:
        """All contact quantities at one bogie state: the plain (numpy) reference path.

        Calls the vector functions of :mod:`bogiesim.contact_user` one by one
        (``slip_velocity``, ``creepages``, ``contact_wrench``) on the contact model's patches;
        :meth:`generalized_forces_python` writes the same algebra out with floats.
        """
        if self.curved:
            return self._evaluate_track(y, psi, dy, dpsi, s, t)
        torques = None if self.traction is None else self.traction.at(t)
        cpsi, spsi = math.cos(psi), math.sin(psi)
        centre_B = np.array([0.0, y, self.h])
        Qy = 0.0
        Qpsi = 0.0
        wheels: list = []
        lat: list = []
        rolls: list = []
        zs: list = []
        for i, x_i in enumerate(self.wheelset_x):
            y_i = y + x_i * spsi
            dy_i = dy + x_i * cpsi * dpsi
            st = self.contact.state(y_i, psi, self.wheelset_load, self._warm[i])
            self._warm[i] = st.warm
            (dz_dy, dz_dpsi), (dphi_dy, dphi_dpsi) = st.d_zroll_d_ypsi
            dz = dz_dy * dy_i + dz_dpsi * dpsi
            dphi = dphi_dy * dy_i + dphi_dpsi * dpsi
            phi = st.roll
            x_c = x_i * cpsi
            centre = np.array([x_c, y_i, self.r0 + st.z])
            v_centre = np.array([self.speed - x_i * spsi * dpsi, dy_i, dz])
            cphi, sphi = math.cos(phi), math.sin(phi)
            e_roll = np.array([cpsi, spsi, 0.0])
            e_axle = np.array([-spsi * cphi, cpsi * cphi, sphi])  # Rz(psi) Rx(phi) e_y
            spin_i = self.spin
            if torques is not None:  # the spin from the pitch balance (traction.py, TR1)
                spin_i += self._spin_offset(
                    i,
                    torques[i],
                    t,
                    st.patches,
                    y_i,
                    self.r0 + st.z,
                    tuple(v_centre.tolist()),
                    tuple((dpsi * np.array([0.0, 0.0, 1.0]) + dphi * e_roll).tolist()),
                    tuple(e_axle.tolist()),
                )
            omega = dpsi * np.array([0.0, 0.0, 1.0]) + dphi * e_roll + spin_i * e_axle
            for p in st.patches:
                point = np.array([x_c + p.point[0], p.point[1], p.point[2]])
                N = float(p.normal_force)
                v_slip, w_slip = slip_velocity(centre, v_centre, omega, point)
                g1, g2, g6 = creepages(v_slip, w_slip, p.frame, self.speed)
                if N > 0.0:
                    shape: PatchShape = p.shape
                    a, b = shape.semi_axes(N)
                    Tx, Ty, Mz = self.law.forces(
                        g1,
                        g2,
                        g6,
                        N,
                        a,
                        b,
                        self.G,
                        shape.C11,
                        shape.C22,
                        shape.C23,
                        shape.C33,
                        self.friction,
                        self.speed,
                        self.law_params,
                    )
                else:  # the patch is unloaded: no creep force
                    Tx = Ty = Mz = 0.0
                force, moment = contact_wrench(point, p.frame, Tx, Ty, N, Mz, centre_B)
                Qy += force[1]
                Qpsi += moment[2]
                w = WheelForces(
                    i + 1,
                    p.side,
                    float(g1),
                    float(g2),
                    float(g6),
                    float(Tx),
                    float(Ty),
                    float(Mz),
                    N,
                    p.rolling_radius,
                    p.contact_angle,
                    force,
                    N if p.contact_angle > FLANGE_ANGLE else 0.0,
                )
                _add_patch(wheels, w)  # a second patch (flange) adds to its wheel
            lat.append(y_i)
            rolls.append(phi)
            zs.append(st.z)
        return ContactEvaluation(
            float(Qy),
            float(Qpsi),
            tuple(wheels),
            tuple(lat),
            tuple(rolls),
            tuple(zs),
            (float(psi),) * len(self.wheelset_x),
        )

    def _evaluate_track(self, y, psi, dy, dpsi, s, t=0.0) -> ContactEvaluation:
        """:meth:`evaluate_python` on a curved track: the vector functions in each wheelset's
        track frame (the kinematics of :meth:`_wheels_track`), forces turned into the frame at
        the bogie centre for ``Q_y, Q_psi``; the wheels' records keep their own track frame."""
        torques = None if self.traction is None else self.traction.at(t)
        frame, geom = self.track_geometry(s)
        kappa_s = float(frame[tk.KAPPA])
        cpsi, spsi = math.cos(psi), math.sin(psi)
        v = self.speed
        Qy = 0.0
        Qpsi = 0.0
        wheels: list[WheelForces] = []
        lat, rolls, zs, yaws = [], [], [], []
        for i in range(len(self.wheelset_x)):
            (y_r, psi_r, dy_r, dpsi_r, xc, yc, vxs, vys, dth) = self._wheelset_on_track(
                i, y, psi, dy, dpsi, cpsi, spsi, kappa_s, geom
            )
            cth, sth = math.cos(dth), math.sin(dth)
            g = geom[i]
            a_q = float(tk.unbalanced_acceleration_at(g[tk.G_KAPPA], g[tk.G_PHI], v, self.gravity))
            st = self.contact.state(y_r, psi_r, self.wheelset_load, self._warm[i])
            self._warm[i] = st.warm
            (dz_dy, dz_dpsi), (dphi_dy, dphi_dpsi) = st.d_zroll_d_ypsi
            dz = dz_dy * dy_r + dz_dpsi * dpsi_r
            dphi = dphi_dy * dy_r + dphi_dpsi * dpsi_r
            phi = st.roll
            centre = np.array([0.0, y_r, self.r0 + st.z])
            v_centre = np.array([cth * vxs + sth * vys, -sth * vxs + cth * vys, dz])
            cphi, sphi = math.cos(phi), math.sin(phi)
            cpr, spr = math.cos(psi_r), math.sin(psi_r)
            e_roll = np.array([cpr, spr, 0.0])
            e_axle = np.array([-spr * cphi, cpr * cphi, sphi])
            spin_i = self.spin
            if torques is not None:  # the spin from the pitch balance (traction.py, TR1)
                spin_i += self._spin_offset(
                    i,
                    torques[i],
                    t,
                    st.patches,
                    y_r,
                    self.r0 + st.z,
                    tuple(v_centre.tolist()),
                    (dphi * cpr, dphi * spr, dpsi + v * kappa_s),
                    tuple(e_axle.tolist()),
                )
            omega = (
                (dpsi + v * kappa_s) * np.array([0.0, 0.0, 1.0]) + dphi * e_roll + spin_i * e_axle
            )
            rot = np.array([[cth, -sth, 0.0], [sth, cth, 0.0], [0.0, 0.0, 1.0]])
            for p in st.patches:
                point = np.array(p.point, dtype=float)
                N = float(p.normal_force)
                v_slip, w_slip = slip_velocity(centre, v_centre, omega, point)
                g1, g2, g6 = creepages(v_slip, w_slip, p.frame, self.speed)
                if N > 0.0:
                    sh = p.shape
                    a, b = sh.semi_axes(N)
                    Tx, Ty, Mz = self.law.forces(
                        g1,
                        g2,
                        g6,
                        N,
                        a,
                        b,
                        self.G,
                        sh.C11,
                        sh.C22,
                        sh.C23,
                        sh.C33,
                        self.friction,
                        self.speed,
                        self.law_params,
                    )
                else:
                    Tx = Ty = Mz = 0.0
                force, moment = contact_wrench(point, p.frame, Tx, Ty, N, Mz, centre)
                force_s = rot @ force
                Qy += force_s[1]
                Qpsi += xc * force_s[1] - (yc - y) * force_s[0] + moment[2]
                transfer = self.load_transfer * a_q * (1.0 if p.side == "right" else -1.0)
                w = WheelForces(
                    i + 1,
                    p.side,
                    float(g1),
                    float(g2),
                    float(g6),
                    float(Tx),
                    float(Ty),
                    float(Mz),
                    N,
                    p.rolling_radius,
                    p.contact_angle,
                    force,
                    N if p.contact_angle > FLANGE_ANGLE else 0.0,
                    transfer,
                )
                _add_patch(wheels, w)  # a second patch (flange) adds to its wheel
            lat.append(y_r)
            rolls.append(phi)
            zs.append(st.z)
            yaws.append(psi_r)
        return ContactEvaluation(
            float(Qy), float(Qpsi), tuple(wheels), tuple(lat), tuple(rolls), tuple(zs), tuple(yaws)
        )
