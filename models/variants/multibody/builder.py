# mypy: disable-error-code="attr-defined"
# (a mixin of MultibodyVehicle: its attributes are set in vehicle.py's __init__)
"""Building the multibody vehicle in Exudyn: bodies, constraints, primary and secondary
suspension, wheel-rail objects and sensors; the static preloads (a mixin of
:class:`~bogiesim.models.variants.multibody.vehicle.MultibodyVehicle`)."""

from __future__ import annotations

import dataclasses
import math

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    LoadForceVector,
    LoadTorqueVector,
    MarkerBodyPosition,
    MarkerBodyRigid,
    ObjectConnectorCartesianSpringDamper,
    ObjectConnectorLinearSpringDamper,
    ObjectGenericODE2,
    ObjectGround,
    SensorNode,
)
from exudyn.rigidBodyUtilities import RigidBodyInertia

from bogiesim.contact_user.normal_contact import hertz_penetration
from bogiesim.models.physics.multibody_contact import WheelsetRailForces
from bogiesim.models.physics.traction import TractionTorque
from bogiesim.models.physics.wheel_rail import BogieWheelRail
from bogiesim.models.variants.exudyn_common import (
    PSI_INDEX,
    Y_INDEX,
    add_maxwell_damper,
    table_damper_force_function,
)
from bogiesim.models.variants.multibody.common import (
    MIRROR_X,
    BogieLayout,
    StaticLoads,
)

_Y, _PSI = Y_INDEX, PSI_INDEX


class MultibodyBuilder:
    """Builds the Exudyn system of a :class:`MultibodyVehicle` (its attributes are set there)."""

    # -- model ----------------------------------------------------------------------------------
    def _build(self):
        pset = self.pset
        b = pset.bogie
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        self.system_container = SC
        self.mbs = mbs
        self.ground = mbs.AddObject(ObjectGround())
        gravity = [0.0, 0.0, -self.g]
        rxyz = exu.NodeType.RotationRxyz
        self.constraints = {"frames": [], "wheelsets": [], "car body": []}
        self.frame_nodes, self.frame_bodies = [], []
        self.wheelset_nodes, self.wheelset_bodies, self.wheelset_x = [], [], []
        self.wheelset_bogie = []  # index of the bogie of each wheelset (0-based)
        self.wheel_rail_objects = []
        self.connectors = []
        # Maxwell dampers (finite series stiffness): (element, car node, frame node or None,
        # car-body marker position, frame marker position [m] in the bodies' frames)
        self.maxwell_dampers = []
        self.maxwell_nodes = []  # their ODE1 nodes (time domain: maxwell_states)
        self._rigid_wheel_rail = []  # per bogie (rigid): BogieWheelRail
        self._rigid_psets = []  # ... and its parameter set (mirrored for the rear)
        self._ws_forces = []  # per wheelset (flexible): WheelsetRailForces
        self.static = self._static_loads() if self.flexible else None
        sink = self.static.sink if self.flexible else 0.0
        self._sink = sink

        # car body: node at its mass centre RWa q_CASE0 (paper 4.4)
        cb = pset.car_body
        self.car_centre = np.asarray(cb.mass_centre, dtype=float)
        car = mbs.CreateRigidBody(
            name="car body",
            referencePosition=list(self.car_centre),
            inertia=RigidBodyInertia(
                mass=cb.mass, inertiaTensor=np.diag(cb.principal_inertia), inertiaTensorAtCOM=True
            ),
            gravity=gravity if self.car_moves else [0.0, 0.0, 0.0],
            nodeType=rxyz,
            returnDict=True,
        )
        self.car_body = car["bodyNumber"]
        self.car_body_node = car["nodeNumber"]
        locked = {"fixed": range(6), "lateral_yaw_roll": (0, 2, 4), "free": ()}[
            self.options.car_body
        ]
        self.car_locked = tuple(locked)
        self.car_sink = sink if (self.car_moves and 2 not in self.car_locked) else 0.0
        for k in locked:
            self.constraints["car body"].append(
                mbs.CreateCoordinateConstraint(
                    name=f"car body lock {k}",
                    itemNumbers=[None, self.car_body_node],
                    coordinates=[None, k],
                    show=False,
                )
            )

        fm = self.frame_mass
        for layout in self.layouts:
            P = MIRROR_X if layout.mirrored else np.eye(3)
            frame = mbs.CreateRigidBody(
                name=f"bogie frame {layout.index}",
                referencePosition=[layout.x, 0.0, self.h],
                inertia=RigidBodyInertia(
                    mass=fm.mass,
                    inertiaTensor=P @ fm.inertia @ P,
                    com=list(P @ fm.centre),
                    inertiaTensorAtCOM=True,
                ),
                gravity=gravity if self.flexible else [0.0, 0.0, 0.0],
                nodeType=rxyz,
                returnDict=True,
            )
            self.frame_bodies.append(frame["bodyNumber"])
            self.frame_nodes.append(frame["nodeNumber"])
            # x locked (constant speed); the paper's 2-DOF frame (eq. 1) also z, roll, pitch,
            # its z held at the static sink
            frame_locks = (0,) if self.options.frame == "free" else (0, 2, 3, 4)
            self.constraints["frames"] += [
                mbs.CreateCoordinateConstraint(
                    name=f"frame {layout.index} lock {k}",
                    itemNumbers=[None, frame["nodeNumber"]],
                    coordinates=[None, k],
                    offset=sink if k == 2 else 0.0,
                    show=False,
                )
                for k in frame_locks
            ]
            xs = sorted(
                (layout.x + (-x if layout.mirrored else x) for x in b.wheelset_x), reverse=True
            )
            for x_ws in xs:
                self._add_wheelset(layout, frame, x_ws, gravity)
            if not self.flexible:
                self._add_rigid_wheel_rail(layout, frame["nodeNumber"])

        if self.traction is not None:
            self._add_motor_reactions()

        # secondary suspension: car body to each frame; with one bogie and a moving car body the
        # rear bogie's (mirrored) elements hold the car body's rear end to the track
        for layout, frame_body in zip(self.layouts, self.frame_bodies):
            for e in self._elements_of(layout):
                self._add_secondary_element(e, layout, frame_body)
        if self.car_moves and len(self.layouts) == 1:
            rear = BogieLayout(2, 2.0 * float(self.car_centre[0]), True)
            for e in self._elements_of(rear):
                self._add_secondary_element(e, rear, None)
        if self.flexible and not self.car_moves and not self.elements:
            # free bogie with the car body fixed: half the car body as forces at the spring seats
            for layout, frame_body in zip(self.layouts, self.frame_bodies):
                for s in pset.secondary_suspension.springs:
                    p = self._mirror_point(np.asarray(s.position, dtype=float), layout)
                    m = mbs.AddMarker(
                        MarkerBodyPosition(
                            bodyNumber=frame_body,
                            localPosition=list(p - np.array([layout.x, 0.0, self.h])),
                        )
                    )
                    mbs.AddLoad(
                        LoadForceVector(
                            markerNumber=m, loadVector=[0.0, 0.0, -self.static.secondary_spring]
                        )
                    )

        if self.curved:
            self._add_track_loads()

        self.sensors = {}
        for name, node in self.node_names().items():
            self.sensors[name] = (
                mbs.AddSensor(
                    SensorNode(
                        nodeNumber=node,
                        storeInternal=True,
                        writeToFile=False,
                        outputVariableType=exu.OutputVariableType.Coordinates,
                    )
                ),
                mbs.AddSensor(
                    SensorNode(
                        nodeNumber=node,
                        storeInternal=True,
                        writeToFile=False,
                        outputVariableType=exu.OutputVariableType.Coordinates_t,
                    )
                ),
            )
        mbs.SetPostStepUserFunction(self._post_step)
        mbs.Assemble()
        ltg = mbs.systemData.GetNodeLTGODE2(self.frame_nodes[0])
        self.frame_y_index = int(ltg[_Y])
        self.frame_psi_index = int(ltg[_PSI])
        # global ODE2 indices for the post-step check: wheelsets' y, or frames' (y, rz) with the
        # wheelsets' offsets x_ws - x_frame (rigid attachment)
        sd = mbs.systemData
        self._ws_y_index = [int(sd.GetNodeLTGODE2(n)[_Y]) for n in self.wheelset_nodes]
        self._frame_lateral = [
            (
                (int(sd.GetNodeLTGODE2(n)[_Y]), int(sd.GetNodeLTGODE2(n)[_PSI])),
                [
                    x_ws - layout.x
                    for x_ws, k in zip(self.wheelset_x, self.wheelset_bogie)
                    if k == layout.index - 1
                ],
            )
            for n, layout in zip(self.frame_nodes, self.layouts)
        ]
        self.set_initial_values(None)

    def _add_track_loads(self):
        """The frames' and the moving car body's inertial loads on a curved track (docs/track.md
        eq. T1 per body, :class:`~bogiesim.models.variants.multibody.track_frames.VehicleTrack`):
        a force ``-m a_q`` at the mass centre and a yaw moment ``-I_zz v^2 dkappa/ds``, from load
        user functions. The wheelsets' own loads are in their wheel-rail forces, a rigid bogie's
        (the frame with its wheelsets) in its frame's. A car body without degrees of freedom
        hands its share ``m_CASE / 2`` per bogie to the frames (as in the 2-DOF models)."""
        fm = self.frame_mass
        share = 0.0 if self.car_moves else 0.5 * float(self.pset.car_body.mass)
        if self.flexible:
            for layout, body in zip(self.layouts, self.frame_bodies):
                P = np.diag([-1.0, 1.0, 1.0]) if layout.mirrored else np.eye(3)
                com = P @ fm.centre
                self._add_body_loads(
                    body, list(com), layout.x, fm.mass + share, float(fm.inertia[2][2])
                )
        if self.car_moves:
            cb = self.pset.car_body
            self._add_body_loads(
                self.car_body,
                [0.0, 0.0, 0.0],
                float(self.car_centre[0]),
                float(cb.mass),
                float(cb.principal_inertia[2]),
            )

    def _add_body_loads(self, body, com, x_ref, mass, yaw_inertia):
        mbs = self.mbs
        marker = mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localPosition=list(com)))
        vt = self.vehicle_track

        def force(mbs, t, load):
            Fy, _ = vt.inertial_loads(t, x_ref, mass, yaw_inertia)
            return [0.0, Fy, 0.0]

        def torque(mbs, t, load):
            _, Mz = vt.inertial_loads(t, x_ref, mass, yaw_inertia)
            return [0.0, 0.0, Mz]

        self._track_load_functions += [force, torque]
        mbs.AddLoad(
            LoadForceVector(
                markerNumber=marker, loadVector=[0.0, 0.0, 0.0], loadVectorUserFunction=force
            )
        )
        mbs.AddLoad(
            LoadTorqueVector(
                markerNumber=marker, loadVector=[0.0, 0.0, 0.0], loadVectorUserFunction=torque
            )
        )

    def node_names(self) -> dict:
        """``{name: node number}``: frame1, frame2, ws1..ws4, car_body."""
        names = {f"frame{k + 1}": n for k, n in enumerate(self.frame_nodes)}
        names.update({f"ws{k + 1}": n for k, n in enumerate(self.wheelset_nodes)})
        names["car_body"] = self.car_body_node
        return names

    def _mirror_point(self, p, layout):
        """An element point of the front bogie moved to ``layout`` (mirrored for the rear)."""
        p = np.array(p, dtype=float)
        if layout.mirrored:
            p[0] = 2.0 * float(self.car_centre[0]) - p[0]
        return p

    def _elements_of(self, layout):
        """The secondary elements at ``layout``: positions mirrored, damper axes mirrored."""
        out = []
        for e in self.elements:
            if layout.mirrored:
                axis = (-e.axis[0], e.axis[1], e.axis[2])
                e = dataclasses.replace(
                    e, position=tuple(self._mirror_point(e.position, layout)), axis=axis
                )
            out.append(e)
        return out

    def _add_wheelset(self, layout, frame, x_ws, gravity):
        mbs = self.mbs
        b = self.pset.bogie
        k = len(self.wheelset_nodes) + 1
        J_ws = np.diag(np.asarray(b.wheelset_inertia, dtype=float))
        z_ws = self.h + b.wheelset_z
        ws = mbs.CreateRigidBody(
            name=f"wheelset {k}",
            referencePosition=[x_ws, 0.0, z_ws],
            inertia=RigidBodyInertia(
                mass=b.wheelset_mass, inertiaTensor=J_ws, inertiaTensorAtCOM=True
            ),
            gravity=gravity if self.flexible else [0.0, 0.0, 0.0],
            nodeType=exu.NodeType.RotationRxyz,
            returnDict=True,
        )
        node, body = ws["nodeNumber"], ws["bodyNumber"]
        self.wheelset_nodes.append(node)
        self.wheelset_bodies.append(body)
        self.wheelset_x.append(float(x_ws))
        self.wheelset_bogie.append(layout.index - 1)
        if not self.flexible:
            # rigidly attached (paper 4.3, 5.1), as in bogiesim.models.variants.exudyn_2dof
            self.constraints["wheelsets"].append(
                mbs.CreateGenericJoint(
                    name=f"wheelset {k} to frame",
                    itemNumbers=[frame["bodyNumber"], body],
                    position=[x_ws, 0.0, z_ws],
                    constrainedAxes=[1, 1, 1, 1, 1, 1],
                    useGlobalFrame=True,
                    show=False,
                )
            )
            return
        # constant speed (x locked) and prescribed spin (pitch locked, Omega = v / (r0 + z0))
        for c in (0, 4):
            self.constraints["wheelsets"].append(
                mbs.CreateCoordinateConstraint(
                    name=f"wheelset {k} lock {c}",
                    itemNumbers=[None, node],
                    coordinates=[None, c],
                    show=False,
                )
            )
        # primary suspension: one Cartesian spring-damper per axle box (frame -> wheelset)
        ps = self.pset.primary_suspension
        stiffness = np.asarray(ps.stiffness, dtype=float)
        P_p = self.static.axle_box
        if not stiffness[2] > 0.0:
            raise ValueError(
                "the primary vertical stiffness must be positive (it carries the frame)"
            )
        for side, sgn in (("left", 1.0), ("right", -1.0)):
            box = np.array([x_ws, sgn * ps.lateral_semi_spacing, z_ws])
            m_frame = mbs.AddMarker(
                MarkerBodyRigid(
                    bodyNumber=frame["bodyNumber"],
                    localPosition=list(box - np.array([layout.x, 0.0, self.h])),
                )
            )
            m_ws = mbs.AddMarker(
                MarkerBodyRigid(
                    bodyNumber=body, localPosition=[0.0, sgn * ps.lateral_semi_spacing, 0.0]
                )
            )
            # f = k (p_ws - p_frame - offset) acts as -f on the wheelset: preload P_p downward
            # at the equilibrium, where both sank equally (p_ws - p_frame = 0)
            offset = [0.0, 0.0, -P_p / stiffness[2]]
            obj = mbs.AddObject(
                ObjectConnectorCartesianSpringDamper(
                    name=f"axle box {k} {side}",
                    markerNumbers=[m_frame, m_ws],
                    stiffness=list(stiffness),
                    damping=list(ps.damping),
                    offset=offset,
                )
            )
            self.connectors.append((f"axle box {k} {side}", obj, "primary"))
        # wheel-rail forces of this wheelset's two wheels on its node
        spin_inertia = (
            self.pset.bogie.wheelset_inertia[1] if self.options.gyroscopic_moments else 0.0
        )
        forces = WheelsetRailForces(
            self.pset,
            self.speed,
            self.creep_law,
            self.options.normal_contact_damping,
            self.pset.wheel_rail.nominal_rolling_radius + self._sink,
            spin_inertia=spin_inertia,
            fast=self.fast,
        )
        self._ws_forces.append(forces)
        i = len(self._ws_forces) - 1
        self.wheel_rail_objects.append(
            mbs.AddObject(
                ObjectGenericODE2(
                    name=f"wheel-rail forces ws{k}",
                    nodeNumbers=[node],
                    massMatrix=np.zeros((6, 6)),
                    forceUserFunction=self._wheelset_force_function(i),
                    jacobianUserFunction=self._wheelset_jacobian_function(i),
                )
            )
        )

    def _add_motor_reactions(self):
        """The motors' reaction on each bogie frame: minus the torques of its wheelsets about the
        axle direction (the frame's y; models/physics/traction.py). The wheelsets' own pitch is
        locked; their spin follows from the pitch balance in the contact forces."""
        self._motor_functions = []
        for b, frame_body in enumerate(self.frame_bodies):
            members = [i for i, k in enumerate(self.wheelset_bogie) if k == b]
            marker = self.mbs.AddMarker(
                MarkerBodyRigid(bodyNumber=frame_body, localPosition=[0.0, 0.0, 0.0])
            )

            def reaction(mbs, t, load, members=members):
                torques = self.traction.at(t)
                return [0.0, -sum(torques[i] for i in members), 0.0]

            self._motor_functions.append(reaction)  # alive with mbs
            self.mbs.AddLoad(
                LoadTorqueVector(
                    markerNumber=marker,
                    loadVector=[0.0, 0.0, 0.0],
                    bodyFixed=True,
                    loadVectorUserFunction=reaction,
                )
            )

    def _new_bogie_wheel_rail(self, pset, bogie: int):
        """The paper's wheel-rail forces of one rigid bogie (fresh warm start), on the track
        when it is curved (the bogie's s from :meth:`bogie_distance`); with the vehicle's
        traction torques, those of the bogie's two wheelsets (``bogie``: 0-based), in the order
        of the parameter set's ``wheelset_x`` (mirrored for the rear bogie)."""
        traction = None
        if self.traction is not None:
            xs = pset.bogie.wheelset_x
            rank = sorted(range(len(xs)), key=lambda i: -xs[i])  # front to rear
            torque = [0.0] * len(xs)
            for r, i in enumerate(rank):
                torque[i] = self.traction.torque[2 * bogie + r]
            traction = TractionTorque(torque, self.traction.time, self.traction.factor)
        return BogieWheelRail(
            pset,
            self.speed,
            self.creep_law,
            fast=self.fast,
            contact=self.contact,
            track=self.track if self.curved else None,
            traction=traction,
        )

    def _add_rigid_wheel_rail(self, layout, frame_node):
        """The paper's wheel-rail forces (BogieWheelRail) on a 2-DOF frame (bogiesim.models.variants.exudyn_2dof)."""
        pset = self.pset
        if layout.mirrored:
            bogie = dataclasses.replace(
                pset.bogie, wheelset_x=tuple(-x for x in pset.bogie.wheelset_x)
            )
            pset = dataclasses.replace(pset, bogie=bogie)
        wr = self._new_bogie_wheel_rail(pset, layout.index - 1)
        self._rigid_wheel_rail.append(wr)
        self._rigid_psets.append(pset)
        i = len(self._rigid_wheel_rail) - 1
        self.wheel_rail_objects.append(
            self.mbs.AddObject(
                ObjectGenericODE2(
                    name=f"wheel-rail forces bogie {layout.index}",
                    nodeNumbers=[frame_node],
                    massMatrix=np.zeros((6, 6)),
                    forceUserFunction=self._rigid_force_function(i),
                    jacobianUserFunction=self._rigid_jacobian_function(i),
                )
            )
        )

    def _add_secondary_element(self, e, layout, frame_body):
        """A secondary spring or damper between the car body and a frame (or the track)."""
        mbs = self.mbs
        p0 = np.asarray(e.position, dtype=float)
        m_car = mbs.AddMarker(
            MarkerBodyRigid(bodyNumber=self.car_body, localPosition=list(p0 - self.car_centre))
        )
        if frame_body is None:
            m_bogie = mbs.AddMarker(MarkerBodyRigid(bodyNumber=self.ground, localPosition=list(p0)))
            frame_sink = 0.0
            name = f"{e.name} (rear support)"
        else:
            m_bogie = mbs.AddMarker(
                MarkerBodyRigid(
                    bodyNumber=frame_body,
                    localPosition=list(p0 - np.array([layout.x, 0.0, self.h])),
                )
            )
            frame_sink = self._sink
            name = e.name if layout.index == 1 else f"{e.name} (bogie {layout.index})"
        if e.kind == "spring":
            k = np.asarray(e.stiffness, dtype=float)
            offset = [0.0, 0.0, 0.0]
            if self.flexible or self.car_moves:
                # preload: the spring pushes the frame down and the car body up by P_s at the
                # equilibrium: f = k (p_frame - p_car - offset) = [0, 0, P_s]
                P_s = self._secondary_preload()
                if not k[2] > 0.0:
                    raise ValueError(
                        f"{e.name}: vertical stiffness must be positive to carry the car body"
                    )
                offset = [0.0, 0.0, (frame_sink - self.car_sink) - P_s / k[2]]
            obj = mbs.AddObject(
                ObjectConnectorCartesianSpringDamper(
                    name=name,
                    markerNumbers=[m_car, m_bogie],
                    stiffness=list(k),
                    damping=[0.0, 0.0, 0.0],
                    offset=offset,
                )
            )
        elif self.maxwell_states and math.isfinite(e.series_stiffness):
            # a Maxwell damper: its internal coordinate w as an ODE1 node (maxwell.py, eq. M2)
            obj, node = add_maxwell_damper(mbs, name, (m_car, m_bogie), e, self._symbolic_functions)
            self.maxwell_nodes.append(node)
        elif e.kind == "linear damper":
            obj = mbs.AddObject(
                ObjectConnectorLinearSpringDamper(
                    name=name,
                    markerNumbers=[m_car, m_bogie],
                    axisMarker0=list(e.axis),
                    stiffness=0.0,
                    damping=e.damping,
                )
            )
        else:
            obj = mbs.AddObject(
                ObjectConnectorLinearSpringDamper(
                    name=name,
                    markerNumbers=[m_car, m_bogie],
                    axisMarker0=list(e.axis),
                    stiffness=0.0,
                    damping=0.0,
                    springForceUserFunction=table_damper_force_function(
                        mbs, e.characteristic, self.fast is not False, self._symbolic_functions
                    ),
                )
            )
        self.connectors.append((name, obj, e.kind))
        if e.kind != "spring" and math.isfinite(e.series_stiffness):
            frame_node = None if frame_body is None else self.frame_nodes[layout.index - 1]
            r_frame = None if frame_body is None else p0 - np.array([layout.x, 0.0, self.h])
            self.maxwell_dampers.append(
                (
                    dataclasses.replace(e, name=name),
                    self.car_body_node,
                    frame_node,
                    p0 - self.car_centre,
                    r_frame,
                )
            )

    # -- static equilibrium ---------------------------------------------------------------------
    def _secondary_preload(self) -> float:
        """Vertical force of each secondary spring, ``m_CASE g / (2 n_springs)`` [N].

        The car body's mass centre lies midway between the front bogie and the mirrored rear
        position, so each of the two spring groups carries half of it (paper eq. 18: half the car
        body per bogie), shared equally by the springs of a group (they have equal vertical
        stiffness and lie symmetrically about the bogie centre: checked).
        """
        springs = self.pset.secondary_suspension.springs
        kz = {float(s.stiffness[2]) for s in springs}
        centroid = np.mean([s.position[:2] for s in springs], axis=0)
        if len(kz) != 1 or np.max(np.abs(centroid)) > 1e-9:
            raise ValueError(
                "the static preload assumes secondary springs of equal vertical "
                "stiffness placed symmetrically about the bogie centre"
            )
        return self.pset.car_body.mass * self.g / (2 * len(springs))

    def _static_loads(self) -> StaticLoads:
        """Preloads and the wheelsets' sink for the centred vehicle at rest relative to the track.

        Each axle box carries ``(m_F g + n_s P_s) / 4`` (frame mass centre above the bogie centre,
        secondary loads symmetric), each wheelset ``m_WS g + 2 P_p`` on its two contacts; its sink
        solves the vertical equilibrium of the centred wheelset rolling at ``v`` (Hertz normal
        forces plus the vertical components of the spin-creep forces) by Newton's method.
        """
        pset = self.pset
        g = self.g
        n_s = len(pset.secondary_suspension.springs)
        P_s = self._secondary_preload()
        P_p = (self.frame_mass.mass * g + n_s * P_s) / 4.0
        W = pset.bogie.wheelset_mass * g + 2.0 * P_p
        r0 = pset.wheel_rail.nominal_rolling_radius
        nz = 1.0 / math.sqrt(1.0 + pset.wheel_rail.cone_slope**2)
        forces = WheelsetRailForces(
            pset, self.speed, self.creep_law, self.options.normal_contact_damping or 0.0
        )
        z = -hertz_penetration(0.5 * W / nz, forces.normal_stiffness) / nz
        zero = [0.0] * 6

        def vertical(z_):
            return forces.generalized_forces([0.0, 0.0, z_, 0.0, 0.0, 0.0], zero)[2]

        for _ in range(3):  # the spin follows the loaded radius r0 + z
            forces = WheelsetRailForces(
                pset, self.speed, self.creep_law, self.options.normal_contact_damping or 0.0, r0 + z
            )
            for _ in range(30):
                dz = 1e-9
                step = (vertical(z) - W) / ((vertical(z + dz) - vertical(z - dz)) / (2 * dz))
                z -= step
                if abs(step) < 1e-15:
                    break
        _, wheels, _ = forces.evaluate([0.0, 0.0, z, 0.0, 0.0, 0.0], zero)
        return StaticLoads(P_s, P_p, W, float(wheels[0][0]), float(z))
