"""The reduced model: the paper's 2-DOF bogie written directly with numpy, integrated by scipy.

Equations of motion (paper eq. 11-13 restricted to q = [y, psi]):

    m_B  d2y/dt2   = Q_y,S + Q_y,D + Q_y,C+R
    I_zz d2psi/dt2 = Q_psi,S + Q_psi,D + Q_psi,C+R

with the suspension terms of :mod:`bogiesim.models.physics.suspension` (eq. 14-17, exact rigid-body kinematics)
and the creep and normal-reaction terms of :class:`bogiesim.models.physics.wheel_rail.BogieWheelRail`
(eq. 18-26). The mass matrix is diagonal: for a rotation about z only, the products of inertia
of the bogie's tensor do not enter. This model does not import Exudyn; it is the reference the
Exudyn model is compared against, and the base of the linear stability analysis
(:meth:`ReducedBogieModel.linearize`).

Speed (docs/performance.md): with numba installed (``fast``, the default) the right-hand side is
one compiled call, :func:`bogiesim.models.variants.fast_reduced.reduced_rhs_kernel` (wheel-rail kernel, suspension
kernel, ``M^-1 Q``: about 2 us instead of 12 us), with the same floating-point operations as
the plain path (:meth:`ReducedBogieModel.rhs_python`); and scipy's Radau solves its linear
systems by LAPACK's ``getrf``/``getrs`` directly (:class:`~bogiesim.models.variants.radau.FastRadau`: the same routines
``lu_factor``/``lu_solve`` call, without their wrappers). ``fast=False`` runs the plain Python
forces (wheel-rail and suspension), the reference of the tests.

Curved and irregular track (docs/track.md): the bogie runs at ``s(t) = s0 + v t`` along the
track, its coordinates relative to the track frame at ``s`` (x along the design line's tangent,
y to the left in the track plane). The equations of motion gain the frame's inertial loads
(Knothe & Stichel 2017, ch. 9; eq. T1 of docs/track.md)

    m_B  d2y/dt2   = ... - (m_B + m_CB,share) a_q(s),   a_q = v^2 kappa cos(phi_t) - g sin(phi_t)
    I_zz d2psi/dt2 = ... - I_zz v^2 dkappa/ds

where ``m_CB,share = 0.5 m_CASE`` is the car body's share (paper eq. 18): ASSUMPTION of the
2-DOF model, whose car body has no degrees of freedom and follows the track frame at the bogie,
so that its own lateral inertial force reaches the bogie through the secondary suspension. The
wheel-rail forces see the track under every wheelset
(:class:`~bogiesim.models.physics.wheel_rail.BogieWheelRail` with a track). Dropped (first order
in ``y kappa``, below 2e-5 of the kept terms for |y| < 10 mm, R > 300 m): the change of the
centripetal acceleration across the bogie's lateral offset ``v^2 kappa^2 y``, the Coriolis force
of the frame's yaw rate (the bogie has no longitudinal motion), the frame's roll acceleration
(zero on the linear cant ramps, impulses at the joints) and the car body's own yaw inertia in
transitions (up to some 15 % of its lateral share there, zero in the constant curve).
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import brentq

from bogiesim.contact_user.geometry import ContactSolverError
from bogiesim.models.io.parameters import ParameterSet
from bogiesim.models.io.results import (
    STATUS_CONTACT,
    STATUS_NONFINITE,
    STATUS_OK,
    STATUS_SOLVER,
    Trajectory,
)
from bogiesim.models.physics import track as tk
from bogiesim.models.physics.maxwell import with_maxwell, yaw_plane_maxwell_columns
from bogiesim.models.physics.suspension import (
    maxwell_indices,
    secondary_elements,
    suspension_forces,
    suspension_forces_maxwell,
)
from bogiesim.models.physics.wheel_rail import BogieWheelRail
from bogiesim.models.variants.base import (
    RunResult,
    check_initial_position,
    check_track,
    check_traction,
    end_of_track_message,
    scenario_contact,
    scenario_track,
    scenario_traction,
    track_window,
    two_dof_tables,
)
from bogiesim.models.variants.radau import FastRadau

__all__ = ["ReducedBogieModel", "ReducedVariant"]


class _NonFinite(ArithmeticError):
    """The right-hand side became NaN or infinite at time ``t``."""

    def __init__(self, t):
        super().__init__(t)
        self.t = float(t)


def _fast_reduced():
    """:mod:`bogiesim.models.variants.fast_reduced` (imported on first use: it imports numba)."""
    from bogiesim.models.variants import fast_reduced

    return fast_reduced


class ReducedBogieModel:
    """2-DOF bogie (lateral y, yaw psi) at a constant forward speed.

    Parameters
    ----------
    pset : ParameterSet
    speed : float
        Forward velocity [m/s].
    suspension : {"suspended", "free"}
        "free" leaves the secondary suspension out (K = 0, B = 0; paper 7.1); the bogie is still
        loaded by half the car body.
    creep_law : {"johnson_vermeulen", "linear"}
    fast : bool, optional
        Compiled right-hand side (:mod:`bogiesim.models.variants.fast_reduced`) and wheel-rail kernel; ``None``
        (default): whenever numba is installed and ``BOGIESIM_NO_NUMBA`` is not set, as
        :class:`~bogiesim.models.physics.wheel_rail.BogieWheelRail`; ``False``: the plain Python forces.
    track : StraightTrack or SectionTrack, optional
        The track (module docstring); None or straight and perfect: today's model.
    start : float, optional
        The bogie centre's distance along the track at t = 0 [m] (default: the rear wheelset at
        the track's start, :func:`~bogiesim.models.variants.base.track_window`).
    traction : TractionTorque, optional
        Torques on the axles (:mod:`bogiesim.models.physics.traction`); the plain Python forces
        then run (``fast`` False), at the right-hand side's time.
    """

    def __init__(
        self,
        pset: ParameterSet,
        speed: float,
        suspension: str,
        creep_law: str,
        *,
        fast: bool | None = None,
        contact=None,
        track=None,
        start: float | None = None,
        traction=None,
    ):
        if suspension not in ("suspended", "free"):
            raise ValueError(f"unknown suspension {suspension!r}")
        self.pset = pset
        self.speed = speed
        #: torques on the axles (models/physics/traction.py); None: the prescribed spin
        self.traction = traction
        self.wheel_rail = BogieWheelRail(
            pset, speed, creep_law, fast=fast, contact=contact, track=track, traction=traction
        )
        self.contact = self.wheel_rail.contact
        self.elements = secondary_elements(pset) if suspension == "suspended" else []
        #: the Maxwell dampers' element indices: one internal coordinate ``w`` each, states
        #: ``4 ...`` of the first-order state (models/physics/maxwell.py, eq. M2)
        self.maxwell = maxwell_indices(self.elements)
        self.mass = pset.bogie.mass
        self.inertia_zz = pset.bogie.inertia_tensor[2][2]
        self.M = np.diag([self.mass, self.inertia_zz])
        self.h = pset.bogie.mass_centre_height
        self.clearance = self.contact.lateral_limit
        self.n_rhs = 0
        self.fast = self.wheel_rail.fast
        self.track = track
        #: True on a track with curves, cant or irregularities
        self.curved = self.wheel_rail.curved
        #: the mass whose lateral inertial load in the curve the bogie carries [kg]: the bogie
        #: and the car body's share (module docstring, ASSUMPTION of the 2-DOF model)
        self.lateral_mass = self.mass + 0.5 * pset.car_body.mass
        self.gravity = float(pset.gravity)
        if self.curved:
            self.s0 = (
                track_window(track, pset.bogie.wheelset_x, speed, math.inf)[0]
                if start is None
                else float(start)
            )
        else:
            self.s0 = 0.0 if start is None else float(start)
        self._kernel_key = None
        self._suspension_args = None
        self._rhs_args = None

    def _kernels(self):
        """``(suspension kernel arguments, right-hand-side kernel arguments)`` or Nones.

        Built for the model's current ``fast``, ``wheel_rail``, ``elements``, mass, inertia and
        height (rebuilt when one of them is assigned anew, as the tests' variants do). The
        suspension kernel runs when ``fast`` and every element is representable; the fused
        right-hand side in addition only when the wheel-rail forces are
        :class:`~bogiesim.models.physics.wheel_rail.BogieWheelRail`'s own compiled path and neither ``rhs`` nor
        ``generalized_forces`` nor ``suspension_forces`` is overridden (else those run).
        """
        key = (self.fast, self.wheel_rail, self.mass, self.inertia_zz, self.h, tuple(self.elements))
        if key != self._kernel_key:
            self._suspension_args = self._rhs_args = None
            if self.fast:
                fast_reduced = _fast_reduced()  # imports numba: only when used
                self._suspension_kernel = fast_reduced.suspension_forces_kernel
                self._rhs_kernel = fast_reduced.reduced_rhs_kernel
                arrays = fast_reduced.suspension_arrays(self.elements, self.h)
                if arrays is not None:
                    self._suspension_args = arrays.args()
                    wr = self.wheel_rail
                    cls = type(self)
                    if (
                        getattr(wr, "fast", False)
                        # a torque table needs t, which the fused kernel does not have (a
                        # constant torque sits in the wheel-rail kernel's parameters)
                        and getattr(getattr(wr, "traction", None), "time", None) is None
                        and hasattr(wr, "_kernel_parameters")
                        and type(wr).generalized_forces is _WHEEL_RAIL_FORCES
                        and all(
                            getattr(cls, name) is function
                            for name, function in _OWN_METHODS.items()
                        )
                    ):
                        self._rhs_args = (
                            (
                                wr._kernel_parameters,
                                wr._kernel_x,
                                wr._kernel_warm,
                                wr._kernel_scratch,
                                wr._kernel_no_details,
                                float(self.mass),
                                float(self.inertia_zz),
                            )
                            + self._suspension_args
                            + (self._track_block(),)
                        )
            self._kernel_key = key
        return self._suspension_args, self._rhs_args

    def _track_block(self):
        """The wheel-rail model's track block with this model's run data (start, masses,
        clearance), or the empty block on straight track."""
        fr = _fast_reduced()
        block = getattr(self.wheel_rail, "track_block", fr.NO_TRACK)
        if block.shape[0]:
            from bogiesim.models.physics import fast_wheel_rail as fw

            block[fw.K_S0] = self.s0
            block[fw.K_MASS] = self.lateral_mass
            block[fw.K_INERTIA] = self.inertia_zz
            block[fw.K_CLEAR] = self.clearance
            block[fw.K_G] = self.gravity
        return block

    def track_max_step(self) -> float:
        """Largest time step [s] on a curved track: a quarter of the time to pass its shortest
        section (or, with irregularities, its shortest wavelength).

        ASSUMPTION (measured): on a straight and perfect start the centred bogie is at rest, the
        error estimate is zero and the adaptive step grows tenfold per step, so that it would
        jump over a whole transition into the curve, where Newton's method then fails; a quarter
        of a section keeps at least four steps in every feature.
        """
        lengths = [sec.length for sec in self.track.sections]
        irr = self.track.irregularities
        if irr is not None:
            lengths.append(10.0 * irr.table_spacing)  # the shortest wavelength
        return 0.25 * min(lengths) / self.speed

    def distance(self, t):
        """The bogie centre's distance along the track [m] at time ``t`` [s]: ``s0 + v t``."""
        return self.s0 + self.speed * t

    def track_loads(self, s) -> tuple[float, float]:
        """``(F_y [N], M_z [N m])``: the frame's inertial loads on the bogie at ``s`` [m]
        (module docstring; docs/track.md eq. T1), by the plain twin of the kernel's track
        evaluation; zero on straight track."""
        if not self.curved:
            return 0.0, 0.0
        frame, _ = self.wheel_rail.track_geometry(s)
        v = self.speed
        a_q = float(tk.unbalanced_acceleration_at(frame[tk.KAPPA], frame[tk.PHI], v, self.gravity))
        return -self.lateral_mass * a_q, -self.inertia_zz * v * v * float(frame[tk.DKAPPA])

    def suspension_forces(self, y, psi, dy, dpsi) -> tuple[float, float]:
        """``(Q_y, Q_psi)`` of the secondary suspension (zero for the free bogie).

        With ``fast`` the compiled :func:`bogiesim.models.variants.fast_reduced.suspension_forces_kernel`, else
        (and where the kernel reports a status) :func:`bogiesim.models.physics.suspension.suspension_forces`.
        """
        if not self.elements:
            return 0.0, 0.0
        args = self._kernels()[0]
        if args is not None:
            Sy, Spsi, status = self._suspension_kernel(y, psi, dy, dpsi, *args)
            if status == 0:
                return Sy, Spsi
        return suspension_forces(self.elements, self.h, y, psi, dy, dpsi)

    def generalized_forces(self, q, dq, s: float | None = None, t: float = 0.0) -> np.ndarray:
        """[Q_y, Q_psi] of suspension, creep and normal reactions at (q, dq); on a curved track
        at the bogie centre's distance ``s`` [m], with the frame's inertial loads; ``t`` [s]:
        the time of a traction torque table."""
        y, psi = q
        dy, dpsi = dq
        if self.traction is not None:  # the time of the torque table
            Qy, Qpsi = self.wheel_rail.generalized_forces(y, psi, dy, dpsi, s, t)
        elif self.curved:
            Qy, Qpsi = self.wheel_rail.generalized_forces(y, psi, dy, dpsi, s)
        else:  # (a replaced wheel-rail model may take the state alone)
            Qy, Qpsi = self.wheel_rail.generalized_forces(y, psi, dy, dpsi)
        if self.curved:
            Fy, Mz = self.track_loads(s)
            Qy += Fy
            Qpsi += Mz
        if self.elements:
            Sy, Spsi = self.suspension_forces(y, psi, dy, dpsi)
            Qy += Sy
            Qpsi += Spsi
        return np.array([Qy, Qpsi])

    def generalized_forces_python(
        self, q, dq, s: float | None = None, t: float = 0.0
    ) -> np.ndarray:
        """:meth:`generalized_forces` by the plain Python paths (wheel-rail and suspension)."""
        y, psi = q
        dy, dpsi = dq
        if self.traction is not None:  # the time of the torque table
            Qy, Qpsi = self.wheel_rail.generalized_forces_python(y, psi, dy, dpsi, s, t)
        elif self.curved:
            Qy, Qpsi = self.wheel_rail.generalized_forces_python(y, psi, dy, dpsi, s)
        else:  # (a replaced wheel-rail model may take the state alone)
            Qy, Qpsi = self.wheel_rail.generalized_forces_python(y, psi, dy, dpsi)
        if self.curved:
            Fy, Mz = self.track_loads(s)
            Qy += Fy
            Qpsi += Mz
        if self.elements:
            Sy, Spsi = suspension_forces(self.elements, self.h, y, psi, dy, dpsi)
            Qy += Sy
            Qpsi += Spsi
        return np.array([Qy, Qpsi])

    def rhs(self, t, x):
        """First-order form d/dt [y, psi, dy, dpsi].

        With ``fast``: one call of :func:`bogiesim.models.variants.fast_reduced.reduced_rhs_kernel`; any status
        other than OK goes on as the plain path does (exceptions, or a non-finite result).
        """
        self.n_rhs += 1
        if self.maxwell:
            if len(x) != 4 + len(self.maxwell):
                raise ValueError(
                    f"the state has {len(x)} entries; with {len(self.maxwell)} Maxwell dampers "
                    f"the reduced model's state is [y, psi, dy, dpsi, w_1 ... w_m] "
                    f"({4 + len(self.maxwell)} entries)"
                )
            args = self._maxwell_args()
            if args is not None:
                # the fused compiled right-hand side with the internal coordinates
                x = np.asarray(x, dtype=float)
                dx = np.empty(x.shape[0])
                if self.curved:
                    args[15][_fast_reduced().K_T] = t
                status = _fast_reduced().reduced_maxwell_rhs_kernel(x, *args, dx)
                if status == 0 or status == _fast_reduced().ERR_NONFINITE_RHS:
                    return dx
            return self.rhs_maxwell(t, x)  # plain (or where the kernel reported a status)
        args = self._kernels()[1]
        if args is not None:
            x = np.asarray(x, dtype=float)
            dx = np.empty(4)
            if self.curved:
                status = self._time_kernel(t, x, *args, dx)
            else:
                status = self._rhs_kernel(x, *args, dx)
            if status == 0:
                return dx
            return self._rhs_after_status(x, dx, status, t)
        if self.traction is not None:  # the time of the torque table
            s = self.distance(t) if self.curved else None
            Q = self.generalized_forces(x[:2], x[2:], s, t)
        elif self.curved:
            Q = self.generalized_forces(x[:2], x[2:], self.distance(t))
        else:
            Q = self.generalized_forces(x[:2], x[2:])
        return np.array([x[2], x[3], Q[0] / self.mass, Q[1] / self.inertia_zz])

    def _maxwell_args(self):
        """The fused Maxwell kernel's arguments (:func:`bogiesim.models.variants.fast_reduced.
        reduced_maxwell_rhs_kernel` between ``x`` and ``dx``): the fused right-hand side's and
        the series stiffness per element; None where the fused right-hand side is not
        available (the plain path then runs)."""
        args = self._kernels()[1]
        if args is None:
            return None
        ks = _fast_reduced().maxwell_stiffness_array(self.elements)
        return args + (ks,)

    def rhs_maxwell(self, t, x, python: bool = False):
        """d/dt [y, psi, dy, dpsi, w_1 ... w_m] with Maxwell dampers (``m = len(maxwell)``).

        The wheel-rail forces as :meth:`generalized_forces` (compiled kernel with ``fast``;
        ``python``: the plain path), the secondary suspension by
        :func:`~bogiesim.models.physics.suspension.suspension_forces_maxwell`: each Maxwell
        damper transmits ``f(w)`` and ``dw/dt = (v - w) / tau(w)`` (eq. M2).
        """
        y, psi, dy, dpsi = (float(v) for v in x[:4])
        s = self.distance(t) if self.curved else None
        if python:
            wr = self.wheel_rail.generalized_forces_python
        else:
            wr = self.wheel_rail.generalized_forces
        if self.traction is not None:  # the time of the torque table
            Qy, Qpsi = wr(y, psi, dy, dpsi, s, t)
            if self.curved:
                Fy, Mz = self.track_loads(s)
                Qy += Fy
                Qpsi += Mz
        elif self.curved:
            Qy, Qpsi = wr(y, psi, dy, dpsi, s)
            Fy, Mz = self.track_loads(s)
            Qy += Fy
            Qpsi += Mz
        else:
            Qy, Qpsi = wr(y, psi, dy, dpsi)
        Sy, Spsi, rates = suspension_forces_maxwell(self.elements, self.h, y, psi, dy, dpsi, x[4:])
        dx = np.empty(4 + len(rates))
        dx[0], dx[1] = dy, dpsi
        dx[2] = (Qy + Sy) / self.mass
        dx[3] = (Qpsi + Spsi) / self.inertia_zz
        dx[4:] = rates
        return dx

    @property
    def _time_kernel(self):
        return _fast_reduced().reduced_rhs_time_kernel

    def _rhs_after_status(self, x, dx, status, t=0.0):
        """The right-hand side where the compiled kernel returned ``status`` (not OK)."""
        y, psi, dy, dpsi = x
        fr = _fast_reduced()
        s = self.distance(t) if self.curved else None
        if status == fr.ERR_SUSPENSION:
            # the wheel-rail kernel succeeded (its forces, with the frame's inertial loads on a
            # curved track, are in dx[2:], its warm start is updated, as in the plain path): add
            # the plain suspension forces
            Qy, Qpsi = float(dx[2]), float(dx[3])
            Sy, Spsi = suspension_forces(self.elements, self.h, y, psi, dy, dpsi)
            Qy += Sy
            Qpsi += Spsi
        elif status != fr.ERR_NONFINITE_RHS:
            # a wheel-rail kernel failure: BogieWheelRail's own fallback (raises or returns
            # the plain numbers)
            if self.curved:
                Qy, Qpsi = self.wheel_rail.generalized_forces_python(y, psi, dy, dpsi, s)
                Fy, Mz = self.track_loads(s)
                Qy += Fy
                Qpsi += Mz
            else:
                Qy, Qpsi = self.wheel_rail.generalized_forces_python(y, psi, dy, dpsi)
            if self.elements:
                Sy, Spsi = self.suspension_forces(y, psi, dy, dpsi)
                Qy += Sy
                Qpsi += Spsi
        else:  # a non-finite right-hand side, the same numbers as the plain path's
            return dx
        return np.array([x[2], x[3], Qy / self.mass, Qpsi / self.inertia_zz])

    def rhs_python(self, t, x):
        """:meth:`rhs` by the plain Python paths (the reference of the compiled kernel)."""
        self.n_rhs += 1
        if self.maxwell:
            return self.rhs_maxwell(t, x, python=True)
        if self.traction is not None:  # the time of the torque table
            s = self.distance(t) if self.curved else None
            Q = self.generalized_forces_python(x[:2], x[2:], s, t)
        elif self.curved:
            Q = self.generalized_forces_python(x[:2], x[2:], self.distance(t))
        else:
            Q = self.generalized_forces_python(x[:2], x[2:])
        return np.array([x[2], x[3], Q[0] / self.mass, Q[1] / self.inertia_zz])

    def wheelset_lateral(self, y, psi, s=None):
        """Lateral positions of the wheelset centres relative to their rails [m]: ``y + x_i
        sin(psi)`` (arrays allowed) on straight track; on a curved track at the bogie centre's
        distance ``s`` [m] (floats), less the design line's offset and the rails' alignment
        under each wheelset."""
        if self.curved:
            return self.wheel_rail.wheelset_lateral_on_track(float(y), float(psi), s)
        return [y + x_i * np.sin(psi) for x_i in self.pset.bogie.wheelset_x]

    def simulate(
        self,
        initial,
        end_time: float,
        sample_period: float,
        rtol: float,
        atol: float,
        max_step: float,
        integrator: str = "compiled",
    ) -> Trajectory:
        """Integrate from ``initial`` (an InitialValues) with the Radau IIA method of order 5.

        ``integrator``: ``"compiled"`` (default) runs the whole integration in compiled code
        (:mod:`bogiesim.models.variants.fast_integrator`, the same method and step control as
        scipy's, 14x faster, docs/performance.md) when the fused compiled right-hand side is
        available; ``"scipy"`` (and every case the compiled path cannot take: Python force
        elements, a contact-kernel failure) runs scipy's Radau, the reference.

        ``max_step`` [s] may be ``math.inf``: the adaptive step is then set by ``rtol``/``atol``
        alone (measured: 100x fewer force evaluations than a 2 ms cap at the same accuracy).

        Stops early, with the status saying why, when a wheelset passes the flange clearance
        (the model neglects flange contact), the contact solver fails or the state is not finite.
        """
        x0 = np.array([initial.y, initial.psi, initial.dy, initial.dpsi], dtype=float)
        m = len(self.maxwell)
        if m:
            # Maxwell dampers: their internal coordinates w start relaxed (w = 0, no spring
            # deflection: F = 0, models/physics/maxwell.py); w is a velocity [m/s] whose force
            # is f(w) ~ c_0 w, as a rigid damper's is c_0 times the rates dy, dpsi: the same
            # absolute tolerance as the rates gives the same force error
            x0 = np.concatenate([x0, np.zeros(m)])
            atol_states = np.full(4 + m, float(atol))
        if self.curved:
            max_step = min(max_step, self.track_max_step())
        n = int(round(end_time / sample_period))
        t_eval = np.linspace(0.0, n * sample_period, n + 1)
        t_eval = t_eval[t_eval <= end_time + 1e-12]
        clearance = self.clearance
        x_ws = self.pset.bogie.wheelset_x
        curved = self.curved

        def margin(x, t):  # flange clearance minus the largest wheelset lateral position [m]
            if curved:
                return clearance - max(
                    abs(v) for v in self.wheelset_lateral(x[0], x[1], self.distance(t))
                )
            return clearance - max(abs(x[0] + xi * math.sin(x[1])) for xi in x_ws)

        args = self._kernels()[1]
        if integrator not in ("compiled", "scipy"):
            raise ValueError(f"integrator must be 'compiled' or 'scipy', got {integrator!r}")
        if args is not None and integrator == "compiled":
            compiled = self._simulate_compiled(
                self._maxwell_args() if m else args,
                x0,
                end_time,
                t_eval,
                rtol,
                atol_states if m else atol,
                max_step,
                clearance,
                x_ws,
            )
            if compiled is not None:
                return compiled
        if m:
            args = None  # Maxwell dampers: scipy's Radau on rhs() (the fused Maxwell kernel)
        if args is not None:
            kernel, after_status = self._time_kernel, self._rhs_after_status

            def fun(t, x):  # rhs() without its checks, the finiteness test in the kernel
                self.n_rhs += 1
                dx = np.empty(4)
                status = kernel(t, x, *args, dx)
                if status != 0:
                    dx = after_status(x, dx, status, t)
                    if not np.all(np.isfinite(dx)):
                        raise _NonFinite(t)
                return dx
        else:

            def fun(t, x):
                dx = self.rhs(t, x)
                if not np.all(np.isfinite(dx)):
                    raise _NonFinite(t)
                return dx

        # every run starts from the wheel-rail solver's cold start, so that a run does not
        # depend on what the model computed before (the contact Newton's warm start changes
        # the forces at round-off, which the adaptive steps carry into the trajectory)
        self.wheel_rail._warm = [None, None]
        self.n_rhs = 0
        start = time.perf_counter()
        status, message, stop_time = STATUS_OK, "", None
        samples = [x0[:4].copy()]
        k = 1  # next sample index
        steps = 0
        try:
            solver = FastRadau(
                fun,
                0.0,
                x0,
                end_time,
                rtol=rtol,
                atol=atol_states if m else atol,
                max_step=max_step,
            )
            while solver.status == "running":
                t_old = solver.t
                message_step = solver.step()
                steps += 1
                if solver.status == "failed":
                    status, message, stop_time = STATUS_SOLVER, str(message_step), t_old
                    break
                dense = solver.dense_output()
                if margin(solver.y, solver.t) < 0.0:
                    # first passage of the flange clearance within the step (paper: no flange
                    # contact in the model, so the run ends there)
                    stop_time = brentq(
                        lambda tt, dense=dense: margin(dense(tt), tt), t_old, solver.t, xtol=1e-9
                    )
                    status = self.contact.limit_status
                    message = self.contact.limit_message(stop_time)
                t_end_step = solver.t if stop_time is None else stop_time
                # the samples in this step, in one call of the dense output
                k_end = int(np.searchsorted(t_eval, t_end_step + 1e-12, side="right"))
                if k_end > k:
                    samples.extend(dense(t_eval[k:k_end])[:4].T)  # the bogie's states
                    k = k_end
                if status != STATUS_OK:
                    break
        except _NonFinite as exc:
            status, message, stop_time = (
                STATUS_NONFINITE,
                (f"the forces became NaN or infinite at t = {exc.t:.4f} s"),
                exc.t,
            )
        except ContactSolverError as exc:
            # a contact failure, or a traction torque beyond the adhesion limit (its own status
            # and time: models/physics/traction.py)
            status = getattr(exc, "status", STATUS_CONTACT)
            message = str(exc)
            stop_time = float(getattr(exc, "time", t_eval[k - 1]))
        wall = time.perf_counter() - start
        X = np.array(samples).T
        t = t_eval[: X.shape[1]]
        return Trajectory(
            t,
            X[0],
            X[1],
            X[2],
            X[3],
            status,
            message,
            stop_time,
            {
                "rhs_evaluations": self.n_rhs,
                "steps": steps,
                "wall_time_s": wall,
                "integrator": "scipy Radau",
            },
        )

    def _simulate_compiled(
        self, args, x0, end_time, t_eval, rtol, atol, max_step, clearance, x_ws
    ) -> Trajectory | None:
        """:meth:`simulate` in compiled code; None where a force kernel reported a failure
        (the scipy path then runs, and says what failed)."""
        from bogiesim.models.variants import fast_integrator as fi  # numba: on first use

        self.wheel_rail._warm = [None, None]
        start = time.perf_counter()
        integrate = fi.integrate_reduced_maxwell if len(args) == 17 else fi.integrate_reduced
        res = integrate(
            args, x0, end_time, t_eval, rtol, atol, max_step, clearance=clearance, wheelset_x=x_ws
        )
        wall = time.perf_counter() - start
        if res.status == fi.RHS_FAILED:
            return None
        self.n_rhs = res.rhs_evaluations
        if res.status == fi.OK:
            status, message, stop_time = STATUS_OK, "", None
        elif res.status == fi.EVENT:
            status, stop_time = self.contact.limit_status, float(res.t_stop)
            message = self.contact.limit_message(stop_time)
        elif res.status == fi.NONFINITE:
            status, stop_time = STATUS_NONFINITE, float(res.t_stop)
            message = f"the forces became NaN or infinite at t = {stop_time:.4f} s"
        else:
            status, message, stop_time = STATUS_SOLVER, res.message, float(res.t_stop)
        X = res.x.T  # with Maxwell dampers: [y, psi, dy, dpsi, w...]; the first four kept
        return Trajectory(
            res.t,
            X[0],
            X[1],
            X[2],
            X[3],
            status,
            message,
            stop_time,
            {
                "rhs_evaluations": res.rhs_evaluations,
                "steps": res.steps,
                "rejected_steps": res.rejected_steps,
                "lu_factorizations": res.lu_factorizations,
                "jacobian_evaluations": res.jacobian_evaluations,
                "wall_time_s": wall,
                "integrator": "compiled Radau IIA",
            },
        )

    def steady_state(self, s: float, guess=(0.0, 0.0), tol: float = 1e-3, starts=((0.0, 0.0),)):
        """Quasi-static (steady) curving: ``(y, psi)`` with ``Q(y, psi, 0, 0; s) = 0``.

        A root of the generalized forces (:meth:`generalized_forces` with the rates zero, the
        frame's inertial loads included: a constant curve at ``s``), solved directly, not by
        time integration: MINPACK's hybrid Powell method (``scipy.optimize.root``, method
        "hybr": Newton steps with a finite-difference Jacobian inside a trust region, J.J. More,
        B.S. Garbow, K.E. Hillstrom, User guide for MINPACK-1, ANL-80-74, 1980) on the forces
        scaled by the wheelset load ``W`` (``Q_y / W``, ``Q_psi / (W b)``, ``b`` the half
        wheelbase). The profiles' contact jumps make the force field steep along lines in
        ``(y, psi)``, where a local minimum of the residual can trap a start: the solver is
        started from ``guess`` and then from each of ``starts`` until one converges.

        Parameters
        ----------
        s : float
            Distance [m] in the constant curve (both wheelsets on it).
        guess : (float, float)
            First start ``(y [m], psi [rad])`` (e.g. the previous radius's equilibrium).
        tol : float
            Residual tolerance [N] on ``Q_y`` and [N m] on ``Q_psi``.
        starts : sequence of (float, float)
            Further starts.

        Returns
        -------
        (numpy.ndarray, float, int, bool)
            ``[y, psi]``, the residual norm [N], the force evaluations, and whether it converged.
        """
        from scipy.optimize import root

        zero = np.zeros(2)
        W = float(self.wheel_rail.wheelset_load)
        b = max(abs(float(x)) for x in self.pset.bogie.wheelset_x) or 1.0
        evaluations = 0

        def scaled(qq):
            nonlocal evaluations
            evaluations += 1
            try:
                Q = self.generalized_forces(np.asarray(qq, dtype=float), zero, s)
            except (ContactSolverError, ValueError):
                return np.array([1e3, 1e3])
            return np.array([Q[0] / W, Q[1] / (W * b)])

        best = None
        for start in (tuple(guess),) + tuple(tuple(v) for v in starts):
            sol = root(
                scaled, np.asarray(start, dtype=float), method="hybr", options={"xtol": 1e-13}
            )
            r = scaled(sol.x) * np.array([W, W * b])
            norm = float(np.linalg.norm(r))
            if best is None or norm < best[1]:
                best = (np.asarray(sol.x, dtype=float), norm)
            if abs(r[0]) < tol and abs(r[1]) < tol:
                return np.asarray(sol.x, dtype=float), norm, evaluations, True
        assert best is not None  # at least one start
        return best[0], best[1], evaluations, False

    def linearize(self, delta_q=(1e-7, 1e-7), delta_dq=(1e-9, 1e-9)):
        """Linearized M, C, K about the centred running position (y = psi = 0, at rest).

        ``M q'' + C q' + K q = 0`` with ``K = -dQ/dq`` and ``C = -dQ/dq'`` by central differences
        with steps ``delta_q`` [m, rad] and ``delta_dq`` [m/s, rad/s]. The velocity step is small
        (1e-9) because the yaw damper's PCHIP characteristic has a v|v| term at zero velocity:
        a 1e-7 step overestimates its slope by about 4e-6 relative.

        With ``creep_law="linear"`` this is Kalker's linear law. With "johnson_vermeulen" it is
        the tangent of the saturated law at the centre, which is NOT Kalker's: each centred coned
        wheel carries a spin-creep lateral force (about 4 kN), at which the saturation lowers the
        tangent creep coefficients by 3-7 % (docs/stability.md).
        """
        dq_steps = np.asarray(delta_q, dtype=float)
        dv_steps = np.asarray(delta_dq, dtype=float)
        zero = np.zeros(2)
        K = np.zeros((2, 2))
        C = np.zeros((2, 2))
        for k in range(2):
            e = np.zeros(2)
            e[k] = dq_steps[k]
            K[:, k] = -(self.generalized_forces(e, zero) - self.generalized_forces(-e, zero)) / (
                2 * dq_steps[k]
            )
            e = np.zeros(2)
            e[k] = dv_steps[k]
            C[:, k] = -(self.generalized_forces(zero, e) - self.generalized_forces(zero, -e)) / (
                2 * dv_steps[k]
            )
        return self.M.copy(), C, K


# the methods the fused right-hand side stands for, as defined here: a subclass that overrides
# one, or a test that patches one on the class, gets its own method called instead
_OWN_METHODS = {
    name: ReducedBogieModel.__dict__[name]
    for name in ("rhs", "generalized_forces", "suspension_forces")
}
_WHEEL_RAIL_FORCES = BogieWheelRail.generalized_forces


class ReducedVariant:
    """The ``reduced`` model variant (:class:`~bogiesim.models.variants.base.ModelVariant`)."""

    name = "reduced"
    summary = "the paper's two equations of motion in numpy, integrated by Radau"

    def check(self, scenario, pset):
        if scenario.multibody is not None:
            return (
                "multibody",
                "is a block of the multibody model; the reduced model would "
                "ignore it (run with model: multibody, or remove the block)",
            )
        return (
            check_traction(scenario, len(pset.bogie.wheelset_x))
            or check_track(scenario, pset.bogie.wheelset_x)
            or check_initial_position(scenario, pset)
        )

    def model(self, scenario, pset, speed: float, creep_law: str | None = None):
        return ReducedBogieModel(
            pset,
            speed,
            scenario.suspension,
            creep_law or scenario.creep_law,
            contact=scenario_contact(scenario, pset),
            track=scenario_track(scenario),
            traction=scenario_traction(scenario),
        )

    def run(self, scenario, pset, speed: float, end_time: float):
        integ = scenario.integrator
        model = self.model(scenario, pset, speed)
        track = model.track if model.curved else None
        s0, run_time, ends = (
            track_window(
                track, pset.bogie.wheelset_x, speed, end_time, scenario.outputs.sample_period
            )
            if track is not None
            else (0.0, end_time, False)
        )
        traj = model.simulate(
            scenario.initial,
            run_time,
            scenario.outputs.sample_period,
            integ.relative_tolerance,
            integ.absolute_tolerance,
            math.inf,
        )
        if ends and traj.status == "ok":
            traj = end_of_track_message(traj, track, s0, speed)
        wheels, table = two_dof_tables(
            traj,
            pset,
            speed,
            scenario.creep_law,
            scenario_contact(scenario, pset),
            track,
            s0,
            scenario_traction(scenario),
        )
        return RunResult(traj, wheels, track=table)

    def linear_system(self, pset, speed: float, suspension: str, creep_law: str, scenario=None):
        """Central differences about the centre (:meth:`ReducedBogieModel.linearize`)."""
        model = ReducedBogieModel(
            pset, speed, suspension, creep_law, contact=scenario_contact(scenario, pset)
        )
        M, C, K = model.linearize()
        # Maxwell yaw dampers: one first-order state each (models/physics/maxwell.py, M2)
        return with_maxwell(M, C, K, *yaw_plane_maxwell_columns(model.elements))

    def critical_mode_details(
        self, pset, speed: float, suspension: str, creep_law: str, scenario=None
    ):
        return None
