"""The Exudyn model of the paper's 2-DOF bogie: bodies, constraints, connectors and a user force.

Svigler & Siegl model the bogie as one rigid body with the coordinates ``q = [0, y, 0, 0, 0, psi]``
of its mass centre (paper eq. 1), the wheelsets rigidly attached to it (paper 4.3, 5.1), the car
body without degrees of freedom (paper 4.4), secondary springs and dampers to the car body
(paper 4.3.2, eq. 14-17) and creep, spin and normal-reaction forces at the four wheels
(paper eq. 18-26). This module builds that system with Exudyn:

- the bogie *frame* (the bogie without its wheelsets, :func:`split_bogie_mass`) as a rigid body
  with an ``Rxyz`` node at the bogie mass centre, locked to ground in x, z, rx, ry (eq. 1);
- the two wheelsets as rigid bodies of their own, rigidly attached to the frame by generic
  joints with all six axes locked (paper 4.3: "rigidly connected to the bogie in every point of
  time"); their vertical displacement and roll follow from contact inside the force computation
  (eq. 8-10), as in the paper, and do not move the Exudyn bodies;
- the car body as a rigid body locked to ground in all six coordinates (paper 4.4);
- the secondary suspension (suspended case only) as native Exudyn connectors between car-body
  and frame markers: ``ObjectConnectorCartesianSpringDamper`` for the springs (eq. 16-17),
  ``ObjectConnectorLinearSpringDamper`` along the damper axis (fixed in the car body) for the
  linear dampers and, with a PCHIP force user function, for the yaw dampers (eq. 7, 14-15; the
  PCHIP is recorded as an Exudyn symbolic function and runs in C++, :mod:`bogiesim.models.physics.fast_suspension`;
  with ``fast=False`` it is the plain Python function);
- the wheel-rail forces of :class:`bogiesim.models.physics.wheel_rail.BogieWheelRail` as the force user function
  of a zero-mass ``ObjectGenericODE2`` on the frame node, with a Jacobian user function (central
  differences in y, psi, dy, dpsi only, velocity terms included), so that the implicit solver
  has the large creep damping in its Newton matrix (2 to 4 Newton iterations per step with
  modified Newton) and Exudyn's linearization (``mbs.ComputeLinearizedSystem``,
  ``mbs.ComputeODE2Eigenvalues``) sees the creep stiffness and damping; the forces come from the
  compiled kernel of :mod:`bogiesim.models.physics.fast_wheel_rail` when numba is installed (docs/performance.md).

The equations of motion are then those of :class:`bogiesim.models.variants.reduced.ReducedBogieModel`
(paper eq. 11-13 with q = [y, psi]): the composite of frame and wheelsets has the paper's mass
m_B and yaw inertia I_zz about the bogie mass centre, and the locked coordinates take the rest
(products of inertia, gyroscopic terms, vertical forces) as constraint reactions.

Gravity is not applied to the Exudyn bodies: its only effect on the lateral motion is through the
normal reactions at the wheels (paper eq. 18-22), which :class:`BogieWheelRail` includes; on the
bodies it would only load the locked coordinates.

Curved and irregular track (docs/track.md): the Exudyn coordinates are those of the track frame
at the bogie centre, which moves along the track at ``s(t) = s0 + v t``. The car body, fixed in
that frame, follows the track (the paper's car body without degrees of freedom); the wheel-rail
user function evaluates :class:`BogieWheelRail` on the track at ``s(t)`` and adds the frame's
inertial loads ``-(m_B + 0.5 m_CASE) a_q`` and ``-I_zz v^2 dkappa/ds`` on the frame node
(eq. T1; the same equations as :class:`bogiesim.models.variants.reduced.ReducedBogieModel` on a
track, with the same ASSUMPTIONS), and the post-step flange margin is taken relative to the
rails under each wheelset.
"""

from __future__ import annotations

import math

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    MarkerBodyRigid,
    ObjectConnectorCartesianSpringDamper,
    ObjectConnectorLinearSpringDamper,
    ObjectGenericODE2,
    ObjectGround,
    SensorNode,
)
from exudyn.rigidBodyUtilities import RigidBodyInertia

from bogiesim.contact_user.geometry import ContactSolverError
from bogiesim.models.io.parameters import ParameterSet
from bogiesim.models.io.results import STATUS_CONTACT, STATUS_NONFINITE, Trajectory
from bogiesim.models.physics import track as tk
from bogiesim.models.physics.maxwell import with_maxwell, yaw_plane_maxwell_columns
from bogiesim.models.physics.suspension import secondary_elements
from bogiesim.models.physics.wheel_rail import BogieWheelRail, contact_model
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
from bogiesim.models.variants.exudyn_common import (
    PSI_INDEX,
    Y_INDEX,
    ExudynRun,
    NonFiniteError,
    add_maxwell_damper,
    generalized_alpha_settings,
    rotation_z,
    split_bogie_mass,
    table_damper_force_function,
)

__all__ = ["ExudynBogie2DOF", "Exudyn2DOFVariant", "exudyn_linear_system"]

_Y, _PSI = Y_INDEX, PSI_INDEX
#: coordinates of the frame node locked to ground: x, z, rx, ry (paper eq. 1)
_LOCKED_FRAME_COORDINATES = (0, 2, 3, 4)
_COORDINATES = exu.OutputVariableType.Coordinates
_COORDINATES_T = exu.OutputVariableType.Coordinates_t


class ExudynBogie2DOF(ExudynRun):
    """The paper's 2-DOF bogie (lateral y, yaw psi) as an Exudyn multibody system.

    Parameters
    ----------
    pset : ParameterSet
    speed : float
        Forward velocity v [m/s].
    suspension : {"suspended", "free"}
        "free" leaves all secondary-suspension connectors out (K = 0, B = 0; paper 7.1); the bogie
        is still loaded by half the car body through :class:`BogieWheelRail` (eq. 18).
    creep_law : {"johnson_vermeulen", "linear"}
    step_size : float
        Fixed step of the implicit generalized-alpha solver [s].
    spectral_radius : float
        Spectral radius at infinity of generalized-alpha, in [0, 1] (1: no numerical damping).
    jacobian : {"user", "exudyn"}
        "user" (default): the wheel-rail object's Jacobian by central differences in
        (y, psi, dy, dpsi) only (8 force evaluations); "exudyn": Exudyn's own numerical
        differentiation of the object's user force in all 12 node coordinates and velocities.
    jacobian_steps : (float, float)
        Central-difference steps for the "user" Jacobian: [m or rad] for y and psi, [m/s or
        rad/s] for their rates.
    newton_relative_tolerance : float
        Exudyn's Newton ``relativeTolerance`` (residual reduction per step); 1e-6 changed y(t) by
        less than 3e-9 m against 1e-10 in all measured cases and saves 1-3 iterations per step.
    newton_contractivity : float
        Exudyn's ``modifiedNewtonContractivity``: the Jacobian is recomputed when an iteration
        reduces the residual by less than this factor (Exudyn's default 0.5 left 9 iterations
        per step at 5 km/h, where the Johnson-Vermeulen saturation makes the Jacobian drift).
    fast : bool, optional
        True (default): the fast force paths of docs/performance.md: the wheel-rail forces by
        the compiled kernel of :mod:`bogiesim.models.physics.fast_wheel_rail` (when numba is installed) and the
        yaw dampers' PCHIP as an Exudyn symbolic user function (:mod:`bogiesim.models.physics.fast_suspension`,
        evaluated in C++). False: the plain Python paths (``BogieWheelRail`` in Python, a Python
        spring-force user function). Both give the same forces to round-off.
    track : StraightTrack or SectionTrack, optional
        The track (module docstring); None or straight and perfect: today's model.
    start : float, optional
        The bogie centre's distance along the track at t = 0 [m] (default: the rear wheelset at
        the track's start, :func:`~bogiesim.models.variants.base.track_window`).

    Attributes
    ----------
    mbs, system_container : the Exudyn MainSystem and its SystemContainer
    frame_node, wheelset_nodes, car_body_node : node numbers
    frame_body, wheelset_bodies, car_body : object numbers of the rigid bodies
    wheel_rail_object : object number of the wheel-rail ``ObjectGenericODE2``
    constraints : dict of the constraint object numbers
    connectors : list of ``(element name, object number, kind)`` of the suspension connectors
    frame_y_index, frame_psi_index : global ODE2 coordinate indices of y and psi (after Assemble)
    sensors : dict of the frame node's sensors ("q": Coordinates, "q_t": Coordinates_t)
    solver, settings : the solver and settings of the last :meth:`simulate`

    For a linearization (later work): ``set_initial_values(...)`` then
    ``mbs.ComputeLinearizedSystem(model.simulation_settings(1, 1), ...)`` or
    ``mbs.ComputeODE2Eigenvalues(...)``; the wheel-rail terms enter through the Jacobian user
    function of :attr:`wheel_rail_object`, the suspension through the connectors.
    """

    def __init__(
        self,
        pset: ParameterSet,
        speed: float,
        suspension: str,
        creep_law: str,
        step_size: float = 2e-3,
        spectral_radius: float = 0.9,
        jacobian: str = "user",
        jacobian_steps=(1e-7, 1e-7),
        newton_relative_tolerance: float = 1e-6,
        newton_contractivity: float = 0.1,
        fast: bool | None = None,
        contact=None,
        track=None,
        start: float | None = None,
        maxwell_states: bool = True,
        traction=None,
    ):
        if suspension not in ("suspended", "free"):
            raise ValueError(f"unknown suspension {suspension!r}")
        #: Maxwell dampers (a finite series stiffness) with their ODE1 coordinate (the time
        #: domain); False: as pure dampers (what the linearization needs, module docstring)
        self.maxwell_states = bool(maxwell_states)
        if not (step_size > 0 and math.isfinite(step_size)):
            raise ValueError(f"step size must be positive, got {step_size!r} s")
        if not 0.0 <= spectral_radius <= 1.0:
            raise ValueError(f"spectral radius must be in [0, 1], got {spectral_radius!r}")
        if jacobian not in ("user", "exudyn"):
            raise ValueError(f"unknown jacobian option {jacobian!r}")
        self.pset = pset
        self.speed = float(speed)
        self.suspension = suspension
        self.creep_law = creep_law
        self.step_size = float(step_size)
        self.spectral_radius = float(spectral_radius)
        self.jacobian = jacobian
        self.jacobian_steps = (float(jacobian_steps[0]), float(jacobian_steps[1]))
        self.newton_relative_tolerance = float(newton_relative_tolerance)
        self.newton_contractivity = float(newton_contractivity)
        self.fast = True if fast is None else bool(fast)
        self.h = pset.bogie.mass_centre_height
        #: the wheel-rail contact model (default: the parameter set's cones on lines)
        self.contact = contact if contact is not None else contact_model(pset)
        self.clearance = self.contact.lateral_limit
        self.wheelset_x = tuple(float(x) for x in pset.bogie.wheelset_x)
        self.track = track
        self.curved = not tk.is_straight_and_perfect(track)
        #: torques on the axles (models/physics/traction.py); None: the prescribed spin
        self.traction = traction
        #: the mass whose lateral inertial load in a curve the bogie carries [kg]: the bogie and
        #: the car body's share (ASSUMPTION of the 2-DOF model, as the reduced model's)
        self.lateral_mass = float(pset.bogie.mass) + 0.5 * float(pset.car_body.mass)
        self.inertia_zz = float(pset.bogie.inertia_tensor[2][2])
        if self.curved:
            self.s0 = (
                track_window(track, self.wheelset_x, self.speed, math.inf)[0]
                if start is None
                else float(start)
            )
        else:
            self.s0 = 0.0 if start is None else float(start)
        self.wheel_rail = self._new_wheel_rail()
        self._symbolic_functions: list = []  # recorded symbolic user functions: alive with the system
        self.frame_mass = split_bogie_mass(pset)
        self.elements = secondary_elements(pset) if suspension == "suspended" else []
        self.force_evaluations = 0
        self._failure: tuple[str, str] | None = None
        self._steps = 0
        self._stop = None
        self._last_margin = (0.0, self.clearance)
        self.solver = None
        self.settings = None
        self._build()

    # -- model ----------------------------------------------------------------------------------
    def _build(self):
        pset = self.pset
        b = pset.bogie
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        self.system_container = SC
        self.mbs = mbs
        ground = mbs.AddObject(ObjectGround())
        self.ground = ground
        h = self.h
        rxyz = exu.NodeType.RotationRxyz

        # bogie frame: node at the bogie mass centre RWa q_B0 = [0, 0, h] (paper 4.3), mass centre
        # offset vertical (split_bogie_mass)
        fm = self.frame_mass
        frame = mbs.CreateRigidBody(
            name="bogie frame",
            referencePosition=[0.0, 0.0, h],
            inertia=RigidBodyInertia(
                mass=fm.mass, inertiaTensor=fm.inertia, com=fm.centre, inertiaTensorAtCOM=True
            ),
            nodeType=rxyz,
            returnDict=True,
        )
        self.frame_body = frame["bodyNumber"]
        self.frame_node = frame["nodeNumber"]
        # 2 DOF: lock x, z, roll, pitch of the bogie to ground (paper eq. 1)
        self.constraints = {
            "frame": [
                mbs.CreateCoordinateConstraint(
                    name=f"frame lock {k}",
                    itemNumbers=[None, self.frame_node],
                    coordinates=[None, k],
                    show=False,
                )
                for k in _LOCKED_FRAME_COORDINATES
            ]
        }

        # wheelsets: centres at B q_WS0i = [x_i, 0, z_ws] (paper 4.3), rigidly attached (5.1)
        J_ws = np.diag(np.asarray(b.wheelset_inertia, dtype=float))
        self.wheelset_bodies, self.wheelset_nodes, self.constraints["wheelsets"] = [], [], []
        for i, x_i in enumerate(self.wheelset_x):
            ws = mbs.CreateRigidBody(
                name=f"wheelset {i + 1}",
                referencePosition=[x_i, 0.0, h + b.wheelset_z],
                inertia=RigidBodyInertia(
                    mass=b.wheelset_mass, inertiaTensor=J_ws, inertiaTensorAtCOM=True
                ),
                nodeType=rxyz,
                returnDict=True,
            )
            self.wheelset_bodies.append(ws["bodyNumber"])
            self.wheelset_nodes.append(ws["nodeNumber"])
            self.constraints["wheelsets"].append(
                mbs.CreateGenericJoint(
                    name=f"wheelset {i + 1} to frame",
                    itemNumbers=[self.frame_body, ws["bodyNumber"]],
                    position=[x_i, 0.0, h + b.wheelset_z],
                    constrainedAxes=[1, 1, 1, 1, 1, 1],
                    useGlobalFrame=True,
                    show=False,
                )
            )

        # car body: mass centre RWa q_CASE0 (paper 4.4), no degrees of freedom
        cb = pset.car_body
        car = mbs.CreateRigidBody(
            name="car body",
            referencePosition=list(cb.mass_centre),
            inertia=RigidBodyInertia(
                mass=cb.mass, inertiaTensor=np.diag(cb.principal_inertia), inertiaTensorAtCOM=True
            ),
            nodeType=rxyz,
            returnDict=True,
        )
        self.car_body = car["bodyNumber"]
        self.car_body_node = car["nodeNumber"]
        self.constraints["car body"] = [
            mbs.CreateCoordinateConstraint(
                name=f"car body lock {k}",
                itemNumbers=[None, self.car_body_node],
                coordinates=[None, k],
                show=False,
            )
            for k in range(6)
        ]

        self.connectors = []
        self.maxwell_nodes = []  # ODE1 nodes of the Maxwell dampers' w (time domain only)
        for e in self.elements:
            self._add_suspension_element(e)

        # wheel-rail forces (paper eq. 22 + 26) on the frame node's coordinates
        kwargs = {}
        if self.jacobian == "user":
            kwargs["jacobianUserFunction"] = self._wheel_rail_jacobian
        self.wheel_rail_object = mbs.AddObject(
            ObjectGenericODE2(
                name="wheel-rail forces",
                nodeNumbers=[self.frame_node],
                massMatrix=np.zeros((6, 6)),
                forceUserFunction=self._wheel_rail_force,
                **kwargs,
            )
        )

        self.sensors = {
            name: mbs.AddSensor(
                SensorNode(
                    nodeNumber=self.frame_node,
                    storeInternal=True,
                    writeToFile=False,
                    outputVariableType=variable,
                )
            )
            for name, variable in (
                ("q", exu.OutputVariableType.Coordinates),
                ("q_t", exu.OutputVariableType.Coordinates_t),
            )
        }
        mbs.SetPostStepUserFunction(self._post_step)
        mbs.Assemble()
        ltg = mbs.systemData.GetNodeLTGODE2(self.frame_node)
        self.frame_y_index = int(ltg[_Y])
        self.frame_psi_index = int(ltg[_PSI])

    def _add_suspension_element(self, e):
        """One secondary spring or damper between a car-body and a frame marker (paper 4.3.2).

        Both markers sit at the element's attachment point ``p0`` (RWa) in the centred position:
        the car-body point is fixed, the frame point is the bogie's material point ``p``.
        """
        mbs = self.mbs
        p0 = np.asarray(e.position, dtype=float)
        car_centre = np.asarray(self.pset.car_body.mass_centre, dtype=float)
        m_car = mbs.AddMarker(
            MarkerBodyRigid(bodyNumber=self.car_body, localPosition=list(p0 - car_centre))
        )
        m_bogie = mbs.AddMarker(
            MarkerBodyRigid(
                bodyNumber=self.frame_body, localPosition=list(p0 - np.array([0.0, 0.0, self.h]))
            )
        )
        if e.kind == "spring":
            # F = -diag(k) (p - p0) in global axes (paper eq. 16-17; the spring frames are not
            # rotated): Exudyn's Cartesian spring f = k .* (p_m1 - p_m0) in global axes
            obj = mbs.AddObject(
                ObjectConnectorCartesianSpringDamper(
                    name=e.name,
                    markerNumbers=[m_car, m_bogie],
                    stiffness=list(e.stiffness),
                    damping=[0.0, 0.0, 0.0],
                )
            )
        else:
            # F = -f(e . dp/dt) e along the damper axis e, fixed in the car body (paper eq. 7,
            # 14-15): Exudyn's linear spring-damper along axisMarker0 of the car-body marker,
            # relative velocity e . (v_m1 - v_m0) = e . dp/dt (car body at rest)
            if self.maxwell_states and math.isfinite(e.series_stiffness):
                # a Maxwell damper: its internal coordinate w as an ODE1 node (eq. M2)
                obj, node = add_maxwell_damper(
                    mbs, e.name, (m_car, m_bogie), e, self._symbolic_functions
                )
                self.maxwell_nodes.append(node)
            elif e.kind == "linear damper":
                obj = mbs.AddObject(
                    ObjectConnectorLinearSpringDamper(
                        name=e.name,
                        markerNumbers=[m_car, m_bogie],
                        axisMarker0=list(e.axis),
                        stiffness=0.0,
                        damping=e.damping,
                    )
                )
            else:
                force_function = table_damper_force_function(
                    mbs, e.characteristic, self.fast, self._symbolic_functions
                )
                obj = mbs.AddObject(
                    ObjectConnectorLinearSpringDamper(
                        name=e.name,
                        markerNumbers=[m_car, m_bogie],
                        axisMarker0=list(e.axis),
                        stiffness=0.0,
                        damping=0.0,
                        springForceUserFunction=force_function,
                    )
                )
        self.connectors.append((e.name, obj, e.kind))

    def _new_wheel_rail(self):
        """The wheel-rail force object (fast kernel if ``fast`` and numba is installed)."""
        track = self.track if self.curved else None
        # with traction the kernels solve each wheelset's spin too (models/physics/traction.py)
        wr = BogieWheelRail(
            self.pset,
            self.speed,
            self.creep_law,
            fast=None if self.fast else False,
            contact=self.contact,
            track=track,
            traction=self.traction,
        )
        self._block = None
        if self.curved and wr.fast:
            from bogiesim.models.physics import fast_wheel_rail as fw  # numba: only when used

            block = wr.track_block
            block[fw.K_S0] = self.s0
            block[fw.K_MASS] = self.lateral_mass
            block[fw.K_INERTIA] = self.inertia_zz
            block[fw.K_CLEAR] = self.clearance
            block[fw.K_G] = float(self.pset.gravity)
            self._block = block
            self._frame_loads = fw.frame_track_loads
            self._block_s = fw.K_S
            self._track_margin = fw.track_flange_margin
        return wr

    def distance(self, t: float) -> float:
        """The bogie centre's distance along the track [m] at time ``t`` [s]: ``s0 + v t``."""
        return self.s0 + self.speed * t

    def _track_loads(self, s):
        """The frame's inertial loads at ``s`` after a wheel-rail evaluation there (docs/track.md
        eq. T1): from the kernel's track block (the track it just evaluated), or the plain twin
        (:meth:`bogiesim.models.variants.reduced.ReducedBogieModel.track_loads`' formulas)."""
        block = self._block
        if block is not None and block[self._block_s] == s:  # the kernel evaluated s
            return self._frame_loads(block)
        frame, _ = self.wheel_rail.track_geometry(s)
        v = self.speed
        a_q = float(
            tk.unbalanced_acceleration_at(
                frame[tk.KAPPA], frame[tk.PHI], v, float(self.pset.gravity)
            )
        )
        return -self.lateral_mass * a_q, -self.inertia_zz * v * v * float(frame[tk.DKAPPA])

    # -- user functions -------------------------------------------------------------------------
    def _forces(self, y, psi, dy, dpsi, t=0.0):
        """(Q_y, Q_psi) of the four wheels (paper eq. 22 + 26); on a curved track at time ``t``
        [s], with the frame's inertial loads.

        Remembers why it failed (a contact failure, a non-finite state or force) before the
        exception reaches Exudyn, which wraps it in ``exu.ModelError``.
        """
        self.force_evaluations += 1
        if not (
            math.isfinite(y) and math.isfinite(psi) and math.isfinite(dy) and math.isfinite(dpsi)
        ):
            self._record_failure(STATUS_NONFINITE, "state became NaN or infinite")
            raise NonFiniteError(f"non-finite state y={y}, psi={psi}, dy={dy}, dpsi={dpsi}")
        try:
            s = self.distance(t) if self.curved else None
            if self.traction is not None:  # the time of the torque table
                Qy, Qpsi = self.wheel_rail.generalized_forces(y, psi, dy, dpsi, s, t)
            elif self.curved:
                Qy, Qpsi = self.wheel_rail.generalized_forces(y, psi, dy, dpsi, s)
            else:  # (a replaced wheel-rail model may take the state alone)
                Qy, Qpsi = self.wheel_rail.generalized_forces(y, psi, dy, dpsi)
            if self.curved:
                Fy, Mz = self._track_loads(s)
                Qy += Fy
                Qpsi += Mz
        except ContactSolverError as exc:  # or a torque beyond the adhesion limit (traction.py)
            self._record_failure(getattr(exc, "status", STATUS_CONTACT), str(exc))
            raise
        except ValueError as exc:  # a wheelset off the track's layout
            self._record_failure(STATUS_CONTACT, str(exc))
            raise
        if not (math.isfinite(Qy) and math.isfinite(Qpsi)):
            self._record_failure(
                STATUS_NONFINITE,
                f"wheel-rail forces became NaN or infinite at y={y:g} m, "
                f"psi={psi:g} rad, dy={dy:g} m/s, dpsi={dpsi:g} rad/s",
            )
            raise NonFiniteError(f"non-finite wheel-rail forces Q_y={Qy}, Q_psi={Qpsi}")
        return Qy, Qpsi

    def _wheel_rail_force(self, mbs, t, itemNumber, q, q_t):
        """Generalized forces of the wheel-rail contacts on the frame node [x, y, z, rx, ry, rz].

        With rx = ry = 0 (locked), the generalized force of the rz coordinate is the yaw moment
        about the mass centre's vertical axis.
        """
        Qy, Qpsi = self._forces(q[_Y], q[_PSI], q_t[_Y], q_t[_PSI], t)
        return [0.0, Qy, 0.0, 0.0, 0.0, Qpsi]

    def _wheel_rail_jacobian(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        """Exudyn's object Jacobian -fODE2 dQ/dq - fODE2_t dQ/dq_t (Exudyn docs, ObjectGenericODE2).

        Central differences in y, psi, dy, dpsi (the only coordinates Q depends on); the other
        entries are zero.
        """
        J = np.zeros((6, 6))
        x = [q[_Y], q[_PSI], q_t[_Y], q_t[_PSI]]
        dq, dv = self.jacobian_steps
        for k, (col, factor, step) in enumerate(
            ((_Y, fODE2, dq), (_PSI, fODE2, dq), (_Y, fODE2_t, dv), (_PSI, fODE2_t, dv))
        ):
            if factor == 0.0:
                continue
            xp = list(x)
            xm = list(x)
            xp[k] += step
            xm[k] -= step
            Fp = self._forces(*xp, t)
            Fm = self._forces(*xm, t)
            J[_Y, col] -= factor * (Fp[0] - Fm[0]) / (2.0 * step)
            J[_PSI, col] -= factor * (Fp[1] - Fm[1]) / (2.0 * step)
        return J

    def _post_step(self, mbs, t):
        """After every step: stop on a flange-clearance pass or a non-finite state.

        Exudyn calls it once at the start time too (after the initial accelerations), not
        counted as a step.
        """
        if t > self._last_margin[0]:
            self._steps += 1
        # lean: this runs in Python after every step (docs/performance.md)
        q = mbs.GetNodeOutput(self.frame_node, _COORDINATES).tolist()
        q_t = mbs.GetNodeOutput(self.frame_node, _COORDINATES_T).tolist()
        if not math.isfinite(sum(q) + sum(q_t)):  # finite sum: all finite; else check each
            if not all(math.isfinite(x) for x in q + q_t):
                self._stop = (
                    STATUS_NONFINITE,
                    f"state became NaN or infinite at t = {t:.3f} s",
                    self._last_margin[0],
                )
                return False
        return self._margin_step(t, self._flange_margin(q[_Y], q[_PSI], t))

    def _flange_margin(self, y, psi, t=0.0):
        """clearance - max_i |y + x_i sin(psi)|: lateral play left at the wheelsets [m].

        ``y + x_i sin(psi)`` is wheelset i's lateral track position (paper 4.3, rigid attachment);
        the clearance is the contact model's lateral limit (the cones: the parameter set's
        ASSUMPTION A3, the paper neglects flange contact; profiles: flange climbing). On a
        curved track at time ``t`` [s], relative to the rails under each wheelset
        (:func:`bogiesim.models.physics.fast_wheel_rail.track_flange_margin`).
        """
        if self.curved:
            if self._block is not None:
                return float(self._track_margin(float(t), np.array([y, psi]), self._block))
            try:
                lateral = self.wheel_rail.wheelset_lateral_on_track(y, psi, self.distance(t))
            except ValueError:
                return -math.inf
            return self.clearance - max(abs(v) for v in lateral)
        s = math.sin(psi)
        largest = 0.0
        for x_i in self.wheelset_x:
            lateral = abs(y + x_i * s)
            if lateral > largest:
                largest = lateral
        return self.clearance - largest

    # -- initial values -------------------------------------------------------------------------
    def set_initial_values(self, initial):
        """Initial state ``InitialValues(y, psi, dy, dpsi)`` of the bogie mass centre.

        Frame node: displacement [0, y, 0], Rxyz angles [0, 0, psi], velocity [0, dy, 0], angle
        rates [0, 0, dpsi]. Wheelsets, consistent with the rigid attachment at r_i = [x_i, 0, z_ws]
        in B: displacement [0, y, 0] + (Rz(psi) - E) r_i, velocity [0, dy, 0] + dpsi e_z x
        Rz(psi) r_i (rigid-body velocity of a body point, paper eq. 7), the same angles and rates.
        Calls ``mbs.Assemble()``.
        """
        mbs = self.mbs
        y, psi, dy, dpsi = (
            float(initial.y),
            float(initial.psi),
            float(initial.dy),
            float(initial.dpsi),
        )
        mbs.SetNodeParameter(self.frame_node, "initialCoordinates", [0.0, y, 0.0, 0.0, 0.0, psi])
        mbs.SetNodeParameter(self.frame_node, "initialVelocities", [0.0, dy, 0.0, 0.0, 0.0, dpsi])
        R = rotation_z(psi)
        for x_i, node in zip(self.wheelset_x, self.wheelset_nodes):
            r_i = np.array([x_i, 0.0, self.pset.bogie.wheelset_z])
            u = np.array([0.0, y, 0.0]) + R @ r_i - r_i
            v = np.array([0.0, dy, 0.0]) + np.cross([0.0, 0.0, dpsi], R @ r_i)
            mbs.SetNodeParameter(node, "initialCoordinates", [u[0], u[1], u[2], 0.0, 0.0, psi])
            mbs.SetNodeParameter(node, "initialVelocities", [v[0], v[1], v[2], 0.0, 0.0, dpsi])
        mbs.Assemble()

    # -- simulation -----------------------------------------------------------------------------
    def simulation_settings(self, end_time: float, sample_period: float) -> exu.SimulationSettings:
        """Generalized-alpha, fixed step, solution file off, sensors every ``sample_period``."""
        return generalized_alpha_settings(
            end_time,
            sample_period,
            self.step_size,
            self.spectral_radius,
            self.newton_relative_tolerance,
            self.newton_contractivity,
        )

    def simulate(self, initial, end_time: float, sample_period: float) -> Trajectory:
        """Integrate from ``initial`` (an InitialValues) over ``end_time`` [s].

        The samples every ``sample_period`` [s] (from t = 0) come from the frame node's sensors.
        Stops early with the status saying why when a wheelset passes the flange clearance
        (STATUS_FLANGE; the model neglects flange contact; ``stop_time`` interpolated linearly
        between the two steps around the crossing), the contact solver fails (STATUS_CONTACT), the
        implicit solver fails (STATUS_SOLVER) or the state or a force is not finite
        (STATUS_NONFINITE); the samples up to then are kept. Without a flange crossing,
        ``stop_time`` is the end of the last completed step.
        """
        self.wheel_rail = self._new_wheel_rail()  # fresh warm start
        self.set_initial_values(initial)
        settings = self.simulation_settings(end_time, sample_period)
        self._start_run(settings, self._flange_margin(float(initial.y), float(initial.psi), 0.0))
        status, message, stop_time, t, samples, stats = self._solve_and_sample(
            settings, end_time, {"frame": (self.sensors["q"], self.sensors["q_t"])}
        )
        q, q_t = samples["frame"]
        return Trajectory(
            t,
            q[:, _Y].copy(),
            q[:, _PSI].copy(),
            q_t[:, _Y].copy(),
            q_t[:, _PSI].copy(),
            status,
            message,
            stop_time,
            stats,
        )


def exudyn_linear_system(
    pset: ParameterSet,
    speed: float,
    suspension: str,
    creep_law: str = "linear",
    jacobian: str = "exudyn",
    settings=None,
    contact=None,
) -> tuple:
    """``(M, C, K)`` in ``q = [y, psi]`` from Exudyn's linearization of the exudyn_2dof model.

    Builds :class:`ExudynBogie2DOF` in the centred position and calls
    ``mbs.ComputeLinearizedSystem(projectIntoConstraintNullspace=True)``, which returns
    ``M_z = N M N^T``, ``K_z = N K N^T``, ``D_z = N D N^T`` for the constraint null space basis
    ``N`` (rows; full coordinates ``x = N^T z``). With ``T`` the rows of ``N^T`` that belong to the
    frame node's y and rz coordinates, ``q = T z``, so in ``q``: ``M_q = T^-T M_z T^-1`` (same for
    K and D).

    Parameters
    ----------
    jacobian : {"exudyn", "user"}
        ``"exudyn"``: Exudyn's numerical differentiation of the wheel-rail object's force user
        function (default); ``"user"``: the model's own central-difference Jacobian function.
    settings : exudyn.SimulationSettings, optional
        Numerical differentiation settings (``staticSolver.newton.numericalDifferentiation``).
    """
    model = ExudynBogie2DOF(
        pset, speed, suspension, creep_law, jacobian=jacobian, contact=contact, maxwell_states=False
    )
    if settings is None:
        settings = exu.SimulationSettings()
    Mz, Kz, Dz, _, N = model.mbs.ComputeLinearizedSystem(
        settings, projectIntoConstraintNullspace=True, returnConstraintNullspace=True
    )
    T = np.asarray(N).T[[model.frame_y_index, model.frame_psi_index], :]
    if T.shape != (2, 2):
        raise RuntimeError(f"constraint null space has dimension {T.shape[1]}, expected 2")
    Ti = np.linalg.inv(T)
    M, K, C = (Ti.T @ np.asarray(X) @ Ti for X in (Mz, Kz, Dz))
    # Maxwell yaw dampers: one first-order state each (models/physics/maxwell.py, M2); the
    # connectors hold them as pure dampers, so C does (the same q = [y, psi] as the reduced model)
    return with_maxwell(M, C, K, *yaw_plane_maxwell_columns(model.elements))


class Exudyn2DOFVariant:
    """The ``exudyn_2dof`` model variant (:class:`~bogiesim.models.variants.base.ModelVariant`)."""

    name = "exudyn_2dof"
    summary = "the paper's 2-DOF bogie as Exudyn rigid bodies and connectors"

    def check(self, scenario, pset):
        if scenario.multibody is not None:
            return (
                "multibody",
                "is a block of the multibody model; the exudyn_2dof model would "
                "ignore it (run with model: multibody, or remove the block)",
            )
        integ, out = scenario.integrator, scenario.outputs
        if out.sample_period < integ.step_size * (1 - 1e-9):
            return (
                "outputs.sample period [s]",
                f"{out.sample_period:g} s is below the integrator's step "
                f"{integ.step_size:g} s: samples would only repeat steps",
            )
        return (
            check_traction(scenario, len(pset.bogie.wheelset_x))
            or check_track(scenario, pset.bogie.wheelset_x)
            or check_initial_position(scenario, pset)
        )

    def run(self, scenario, pset, speed: float, end_time: float):
        integ = scenario.integrator
        contact = scenario_contact(scenario, pset)
        track = scenario_track(scenario)
        traction = scenario_traction(scenario)
        if tk.is_straight_and_perfect(track):
            track, s0, run_time, ends = None, 0.0, end_time, False
        else:
            s0, run_time, ends = track_window(
                track, pset.bogie.wheelset_x, speed, end_time, scenario.outputs.sample_period
            )
        model = ExudynBogie2DOF(
            pset,
            speed,
            scenario.suspension,
            scenario.creep_law,
            integ.step_size,
            integ.spectral_radius,
            contact=contact,
            track=track,
            start=s0,
            traction=traction,
        )
        traj = model.simulate(scenario.initial, run_time, scenario.outputs.sample_period)
        if ends and traj.status == "ok":
            traj = end_of_track_message(traj, track, s0, speed)
        wheels, table = two_dof_tables(
            traj, pset, speed, scenario.creep_law, contact, track, s0, traction
        )
        return RunResult(traj, wheels, track=table)

    def linear_system(self, pset, speed: float, suspension: str, creep_law: str, scenario=None):
        """Exudyn's linearization (:func:`exudyn_linear_system`)."""
        return exudyn_linear_system(
            pset, speed, suspension, creep_law, contact=scenario_contact(scenario, pset)
        )

    def critical_mode_details(
        self, pset, speed: float, suspension: str, creep_law: str, scenario=None
    ):
        return None
