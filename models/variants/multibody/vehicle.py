"""The multibody extension: flexible wheelset guidance, a moving car body, the full vehicle.

The ``multibody`` model variant builds, with Exudyn, a vehicle of which the scenario's
``multibody:`` block (:class:`bogiesim.models.io.multibody_options.MultibodyOptions`) chooses what is free,
so that one can walk from the paper's 2-DOF bogie to a car body on two bogies one step at a time
(docs/multibody.md):

(a) ``wheelsets: rigid``, ``car body: fixed``, ``bogies: 1``: the paper's case, the same bodies,
    constraints, connectors and wheel-rail user force as :mod:`bogiesim.models.variants.exudyn_2dof` (frame free in
    y and yaw, wheelsets rigidly attached, normal forces from the paper's static split);
(b) ``wheelsets: flexible``: each wheelset is a body of its own with lateral, vertical, roll and
    yaw freedom (longitudinal position and pitch locked: constant speed, prescribed spin
    ``Omega = v / (r0 + z0)`` with the static sink ``z0``), on a primary suspension (a
    spring-damper per axle box: longitudinal, lateral, vertical; parameter set
    ``primary suspension``, ASSUMPTION); the frame is free in y, z, roll, pitch and yaw
    (``bogie frame: lateral_yaw`` keeps the paper's y and yaw only); each wheel's normal force is
    Hertzian from its penetration (:mod:`bogiesim.models.physics.multibody_contact`), the loads come from gravity
    on the bodies;
(c) ``car body: lateral_yaw_roll`` (or ``free``: all six): the car body moves on the secondary
    suspension with the paper's mass, inertia and mass centre (4.4); with one bogie its rear end
    rests on the rear bogie's secondary suspension (mirrored) fixed to the track;
(d) ``bogies: 2``: the rear bogie is the front one mirrored in the car body's transverse plane
    through its mass centre (x = -3.2 m, so the rear bogie centre is at x = -6.4 m), with its own
    wheelsets and suspension.

Loads. Flexible wheelsets: gravity acts on every free body. When the car body moves, its weight
reaches the bogies through the secondary springs. When it is fixed, each bogie is loaded by half
the car body, as in the paper (eq. 18): through the preload of the secondary springs on the
fixed car body (``suspension: suspended``) or, without them (``free``), as vertical forces at
the spring seats on the frame. All springs are preloaded so that the centred vehicle is in static
equilibrium at the start: secondary springs ``m_CASE g / 8`` each (the car body's mass centre lies
midway between the two bogie positions), axle boxes ``(m_F g + 4 P_s) / 4``, the wheelsets
sunk by the Hertz approach under their load. Rigid wheelsets: as exudyn_2dof (no gravity on the
bogie bodies; normal forces from the paper's static split, eq. 19-21).

Curved and irregular track (docs/track.md, "The multibody variant"): with a ``track`` every
body's coordinates are relative to the track frame at its own distance ``s0 + v t + x_b``
(:mod:`~bogiesim.models.variants.multibody.track_frames`); every body carries its own inertial
loads of the curve, the wheelsets meet the track under them (the flexible ones its level and
cross level too), and the run ends where the front wheelset reaches the track's end.

Handles for Exudyn's linearization (``bogiesim stability``): :attr:`MultibodyVehicle.mbs`, the
wheel-rail objects :attr:`MultibodyVehicle.wheel_rail_objects` (``ObjectGenericODE2`` with
Jacobian user functions), :meth:`MultibodyVehicle.linear_system` (``M, C, K`` in the constraints'
null space, from ``mbs.ComputeLinearizedSystem``) and :func:`linear_critical_speed`.
"""

from __future__ import annotations

import math

import exudyn as exu
import numpy as np

from bogiesim.contact_user.geometry import solve_wheelset_contact
from bogiesim.models.io.multibody_options import DEFAULT_OPTIONS, MultibodyOptions
from bogiesim.models.io.parameters import ParameterSet
from bogiesim.models.io.results import Trajectory
from bogiesim.models.io.units import KMH
from bogiesim.models.physics import track as tk
from bogiesim.models.physics.suspension import secondary_elements
from bogiesim.models.physics.wheel_rail import contact_model
from bogiesim.models.variants.base import (
    end_of_track_message,
    scenario_contact,
    scenario_track,
    scenario_traction,
    track_window,
)
from bogiesim.models.variants.exudyn_common import (
    PSI_INDEX,
    Y_INDEX,
    ExudynRun,
    generalized_alpha_settings,
    split_bogie_mass,
)
from bogiesim.models.variants.multibody.adapters import UserFunctionAdapters
from bogiesim.models.variants.multibody.builder import MultibodyBuilder
from bogiesim.models.variants.multibody.common import (
    BogieLayout,
    multibody_options,
    rxyz_of_axle,
)
from bogiesim.models.variants.multibody.modal import ModalAnalysis
from bogiesim.models.variants.multibody.outputs import OutputTables
from bogiesim.models.variants.multibody.track_frames import VehicleTrack

_Y, _PSI = Y_INDEX, PSI_INDEX

__all__ = [
    "MultibodyVehicle",
    "simulate_multibody_speed",
    "multibody_linear_system",
    "spectral_abscissa",
    "linear_critical_speed",
]


class MultibodyVehicle(
    ExudynRun, MultibodyBuilder, UserFunctionAdapters, OutputTables, ModalAnalysis
):
    """The multibody vehicle: bogie(s), wheelsets, car body as Exudyn rigid bodies.

    Parameters
    ----------
    pset : ParameterSet
        Needs a ``primary suspension`` section for flexible wheelsets.
    speed : float
        Forward velocity v [m/s].
    suspension : {"suspended", "free"}
        Secondary suspension (paper 4.3.2) present or not; a moving car body needs it.
    creep_law : {"johnson_vermeulen", "linear"}
    options : MultibodyOptions
        What is free (default: the paper's case (a)).
    step_size, spectral_radius, newton_relative_tolerance, newton_contractivity
        As :class:`bogiesim.models.variants.exudyn_2dof.ExudynBogie2DOF`.
    jacobian_steps : (float, float)
        Central-difference steps of the wheel-rail Jacobians: coordinates [m, rad], rates.
    fast : bool, optional
        None (default): the compiled wheel-rail kernels where numba is installed (not with
        ``BOGIESIM_NO_NUMBA=1``) and the yaw dampers' PCHIP as Exudyn symbolic functions;
        False: the plain Python paths throughout (the same results to round-off, tested);
        True: the kernels (interpreted if numba is missing).
    track : StraightTrack or SectionTrack, optional
        The track (module docstring); None or straight and perfect: today's model.
    start : float, optional
        The front bogie centre's distance along the track at t = 0 [m] (default: the rearmost
        wheelset at the track's start, :func:`~bogiesim.models.variants.base.track_window`).
    contact : WheelsetContactModel, optional
        The rigid wheelsets' wheel-rail contact (a scenario's ``wheel rail:`` profiles; default
        the parameter set's cones, :func:`bogiesim.models.physics.wheel_rail.contact_model`);
        flexible wheelsets run on the cones (:mod:`bogiesim.models.physics.multibody_contact`).

    Attributes
    ----------
    mbs, system_container : the Exudyn MainSystem and its SystemContainer
    layouts : list of BogieLayout
    frame_nodes, frame_bodies : per bogie
    wheelset_nodes, wheelset_bodies, wheelset_x : per wheelset, front to rear (global numbering
        1..4: ws1, ws2 front bogie, ws3, ws4 rear bogie)
    car_body_node, car_body : the car body
    wheel_rail_objects : object numbers of the wheel-rail ``ObjectGenericODE2`` (one per frame for
        rigid wheelsets, one per wheelset for flexible ones)
    connectors : list of ``(name, object number, kind)``
    constraints : dict of constraint object numbers
    static : StaticLoads or None (rigid wheelsets)
    frame_y_index, frame_psi_index : global ODE2 indices of the front frame's y and rz
    samples : after :meth:`simulate`, ``{node name: (q, q_t)}`` arrays (n, 6) at the sample times
    """

    def __init__(
        self,
        pset: ParameterSet,
        speed: float,
        suspension: str,
        creep_law: str,
        options: MultibodyOptions = DEFAULT_OPTIONS,
        step_size: float = 2e-3,
        spectral_radius: float = 0.9,
        newton_relative_tolerance: float = 1e-6,
        newton_contractivity: float = 0.1,
        jacobian_steps=(1e-7, 1e-7),
        fast: bool | None = None,
        track=None,
        start: float | None = None,
        contact=None,
        maxwell_states: bool = True,
        traction=None,
    ):
        # the arguments, for the twin with pure dampers that the linearization of a model with
        # Maxwell dampers builds (ModalAnalysis._linearized)
        self._init_kwargs = {k: v for k, v in locals().items() if k not in ("self", "__class__")}
        if suspension not in ("suspended", "free"):
            raise ValueError(f"unknown suspension {suspension!r}")
        #: Maxwell dampers (a finite series stiffness) with their ODE1 coordinate
        #: (models/variants/exudyn_common.py: add_maxwell_damper); False: as pure dampers
        self.maxwell_states = bool(maxwell_states)
        if not (step_size > 0 and math.isfinite(step_size)):
            raise ValueError(f"step size must be positive, got {step_size!r} s")
        if not 0.0 <= spectral_radius <= 1.0:
            raise ValueError(f"spectral radius must be in [0, 1], got {spectral_radius!r}")
        problem = options.validate() or options.check_suspension(suspension)
        if problem:
            raise ValueError(f"{problem[0]}: {problem[1]}")
        self.flexible = options.wheelsets == "flexible"
        if self.flexible and pset.primary_suspension is None:
            raise ValueError(
                "flexible wheelsets need a 'primary suspension' section in the "
                f"parameter set {pset.name!r}"
            )
        self.pset = pset
        self.speed = float(speed)
        self.suspension = suspension
        self.creep_law = creep_law
        self.options = options
        #: torques on the wheelsets' axles, front to rear (models/physics/traction.py); None:
        #: the prescribed spin
        self.traction = traction
        n_ws = 2 * options.bogies
        if traction is not None and traction.n_wheelsets != n_ws:
            raise ValueError(f"traction: {traction.n_wheelsets} torques for {n_ws} wheelsets")
        self.step_size = float(step_size)
        self.spectral_radius = float(spectral_radius)
        self.newton_relative_tolerance = float(newton_relative_tolerance)
        self.newton_contractivity = float(newton_contractivity)
        self.jacobian_steps = (float(jacobian_steps[0]), float(jacobian_steps[1]))
        # None: compiled wheel-rail kernels where numba is available (BOGIESIM_NO_NUMBA=1: not)
        # and the yaw dampers' PCHIP as Exudyn symbolic functions; False: plain Python throughout
        self.fast = fast
        self._symbolic_functions: list = []  # recorded symbolic user functions: alive with the system
        self.h = pset.bogie.mass_centre_height
        self.g = pset.gravity
        #: the contact model of the rigid wheelsets (its lateral limit and the status of a
        #: run that passes it); flexible wheelsets: the parameter set's cones
        self.contact = contact if contact is not None else contact_model(pset)
        self.clearance = self.contact.lateral_limit
        self.car_moves = options.car_body != "fixed"
        x_c = float(pset.car_body.mass_centre[0])
        self.layouts = [BogieLayout(1, 0.0, False)]
        if options.bogies == 2:
            self.layouts.append(BogieLayout(2, 2.0 * x_c, True))
        self.frame_mass = split_bogie_mass(pset)
        self.elements = secondary_elements(pset) if suspension == "suspended" else []
        self.track = track
        self.curved = not tk.is_straight_and_perfect(track)
        self._track_load_functions: list = []  # the load user functions: alive with mbs
        self.vehicle_track: VehicleTrack | None = None
        if self.curved:
            xs = [
                lay.x + sgn * x
                for lay in self.layouts
                for x in pset.bogie.wheelset_x
                for sgn in ((-1.0,) if lay.mirrored else (1.0,))
            ]
            if self.car_moves:  # the car body and (one bogie) its rear support on the track
                xs.append(2.0 * x_c)
            self.s0 = (
                track_window(track, xs, self.speed, math.inf)[0] if start is None else float(start)
            )
            self.vehicle_track = VehicleTrack(
                track, self.speed, self.s0, self.g, fast=fast is not False
            )
            b = pset.bogie
            self._ws_mass = float(b.wheelset_mass)
            self._ws_yaw_inertia = float(b.wheelset_inertia[2])
            # a rigid bogie's frame carries the whole bogie (and, with the car body fixed, its
            # share m_CASE / 2, as the 2-DOF models)
            self._rigid_mass = float(b.mass) + (
                0.0 if self.car_moves else 0.5 * float(pset.car_body.mass)
            )
            self._rigid_yaw_inertia = float(b.inertia_tensor[2][2])
        else:
            self.s0 = 0.0 if start is None else float(start)
        self.force_evaluations = 0
        self._failure = None
        self._stop = None
        self._steps = 0
        self._last_margin = (0.0, self.clearance)
        self.samples: dict = {}
        self.solver = None
        self.settings = None
        self._build()

    @classmethod
    def from_scenario(
        cls, pset: ParameterSet, speed: float, scenario, track=None
    ) -> "MultibodyVehicle":
        """The model of ``scenario`` (its ``multibody:`` block and integrator) at ``speed``;
        ``track``: the scenario's track (:func:`~bogiesim.models.variants.base.scenario_track`)
        for a run, None for today's straight track."""
        integ = scenario.integrator
        contact = (
            scenario_contact(scenario, pset)
            if getattr(scenario, "wheel_rail", None) is not None
            else None
        )
        return cls(
            pset,
            speed,
            scenario.suspension,
            scenario.creep_law,
            multibody_options(scenario),
            integ.step_size,
            integ.spectral_radius,
            track=track,
            contact=contact,
            traction=scenario_traction(scenario),
        )

    def car_body_lateral_acceleration(self) -> float | None:
        """The largest lateral acceleration of the car body's mass centre in the track plane
        over the last run [m/s^2]: the rate of its sampled lateral velocity (central
        differences) plus, on a curved track, the unbalanced lateral acceleration of its frame
        ``a_q`` (the acceleration a passenger feels, EN 12299's lateral direction; the
        passenger's height above the mass centre and the roll are left out). None without
        samples."""
        t = self.sample_times
        if t.size < 3:
            return None
        _, q_t = self.samples["car_body"]
        a = np.gradient(q_t[:, _Y], t)
        vt = self.vehicle_track
        if vt is not None:
            x_c = float(self.car_centre[0])
            a = a + np.array([vt.unbalanced_acceleration(float(tk_), x_c) for tk_ in t])
        return float(np.max(np.abs(a)))

    def wheelset_positions(self) -> list[float]:
        """The wheelsets' reference positions ahead of the front bogie centre [m]."""
        return list(self.wheelset_x)

    # -- sizes ----------------------------------------------------------------------------------
    @property
    def coordinates(self) -> dict:
        """ODE2 coordinates, algebraic equations and degrees of freedom of the system."""
        n2 = int(self.mbs.systemData.ODE2Size())
        ae = int(self.mbs.systemData.AEsize())
        return {"ode2": n2, "algebraic": ae, "dof": n2 - ae}

    # -- initial values -------------------------------------------------------------------------
    def set_initial_values(self, initial, rear=None):
        """Initial state: ``initial`` (InitialValues) of the front bogie, ``rear`` of the rear one.

        ``None`` means centred at rest (the static equilibrium). Each bogie frame gets the lateral
        displacement, yaw and rates of its InitialValues (plus the static sink for flexible
        wheelsets); its wheelsets follow rigidly in y and yaw, and (flexible) take the roll and
        vertical position the contact conditions give at their lateral position and yaw
        (:func:`bogiesim.contact_user.geometry.solve_wheelset_contact`), lowered by the static sink, with
        the corresponding rates. The car body starts centred at rest. Calls ``mbs.Assemble()``.
        """
        mbs = self.mbs
        sink = self._sink
        per_bogie = [initial, rear]
        for k, (layout, node) in enumerate(zip(self.layouts, self.frame_nodes)):
            iv = per_bogie[k]
            y, psi, dy, dpsi = (
                (0.0, 0.0, 0.0, 0.0)
                if iv is None
                else (float(iv.y), float(iv.psi), float(iv.dy), float(iv.dpsi))
            )
            mbs.SetNodeParameter(node, "initialCoordinates", [0.0, y, sink, 0.0, 0.0, psi])
            mbs.SetNodeParameter(node, "initialVelocities", [0.0, dy, 0.0, 0.0, 0.0, dpsi])
            cp, sp = math.cos(psi), math.sin(psi)
            for ws_node, x_ws, bk in zip(self.wheelset_nodes, self.wheelset_x, self.wheelset_bogie):
                if bk != k:
                    continue
                a = x_ws - layout.x
                y_i = y + a * sp
                dy_i = dy + a * cp * dpsi
                if not self.flexible:
                    # rigid attachment (as bogiesim.models.variants.exudyn_2dof): displacement
                    # [0, y, 0] + (Rz(psi) - E) r_i, velocity [0, dy, 0] + dpsi e_z x Rz(psi) r_i
                    u = [a * cp - a, y_i, 0.0]
                    v = [-a * sp * dpsi, dy_i, 0.0]
                    mbs.SetNodeParameter(ws_node, "initialCoordinates", u + [0.0, 0.0, psi])
                    mbs.SetNodeParameter(ws_node, "initialVelocities", v + [0.0, 0.0, dpsi])
                    continue
                sol = solve_wheelset_contact(y_i, psi, self._ws_forces[0].geometry)
                (dz_dy, dz_dpsi), (dphi_dy, dphi_dpsi) = sol.d_zroll_d_ypsi.tolist()
                roll, z_rail, dz_rail, droll_rail = sol.roll, 0.0, 0.0, 0.0
                if self.curved:
                    # on the rails under it: their level and cross level at the start (else
                    # the first step would press the wheels mm into the rails)
                    T = self.vehicle_track.wheelset_track(0.0, x_ws)
                    roll += float(T[5])
                    z_rail, dz_rail, droll_rail = float(T[3]), float(T[4]), float(T[6])
                rx, rz = rxyz_of_axle(roll, psi)
                dz = dz_dy * dy_i + dz_dpsi * dpsi + dz_rail
                dphi = dphi_dy * dy_i + dphi_dpsi * dpsi + droll_rail
                mbs.SetNodeParameter(
                    ws_node, "initialCoordinates", [0.0, y_i, sol.z + sink + z_rail, rx, 0.0, rz]
                )
                mbs.SetNodeParameter(ws_node, "initialVelocities", [0.0, dy_i, dz, dphi, 0.0, dpsi])
        car = [0.0] * 6
        car[2] = self.car_sink
        mbs.SetNodeParameter(self.car_body_node, "initialCoordinates", car)
        mbs.SetNodeParameter(self.car_body_node, "initialVelocities", [0.0] * 6)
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

    def simulate(
        self, initial, end_time: float, sample_period: float, rear_initial=None
    ) -> Trajectory:
        """Integrate from ``initial`` (front bogie; ``rear_initial`` for the rear one).

        Returns the front bogie frame's ``y, psi`` (node coordinates y, rz) and rates as a
        :class:`Trajectory`; all nodes' coordinates and rates at the sample times are kept in
        :attr:`samples`. Early stops as :meth:`bogiesim.models.variants.exudyn_2dof.ExudynBogie2DOF.simulate`
        (flange clearance passed by any wheelset, contact, solver, non-finite state).
        """
        # fresh contact-solver warm starts, as bogiesim.models.variants.exudyn_2dof
        self._rigid_wheel_rail = [
            self._new_bogie_wheel_rail(p, b) for b, p in enumerate(self._rigid_psets)
        ]
        for forces in self._ws_forces:
            forces.reset_spin()  # the traction spins' warm start too
        self.set_initial_values(initial, rear_initial)
        settings = self.simulation_settings(end_time, sample_period)
        self._start_run(
            settings, self.clearance - max(abs(v) for v in self._wheelset_lateral(t=0.0))
        )
        status, message, stop_time, t, self.samples, stats = self._solve_and_sample(
            settings, end_time, self.sensors
        )
        self.sample_times = t
        stats.update({"multibody_variant": self.options.variant, **self.coordinates})
        fq, fqt = self.samples["frame1"]
        return Trajectory(
            self.sample_times.copy(),
            fq[:, _Y].copy(),
            fq[:, _PSI].copy(),
            fqt[:, _Y].copy(),
            fqt[:, _PSI].copy(),
            status,
            message,
            stop_time,
            stats,
        )


def multibody_linear_system(
    pset: ParameterSet,
    speed: float,
    suspension: str,
    options: MultibodyOptions,
    creep_law: str = "linear",
):
    """``(M, C, K)`` of the multibody model at ``speed`` [m/s], centred, front frame's y and yaw
    first: a ``linear_system`` for :func:`bogiesim.models.analysis.stability.analyse`, e.g.::

        analyse(lambda v: multibody_linear_system(pset, v, "suspended", options), speeds, 1.25)
    """
    return MultibodyVehicle(pset, speed, suspension, creep_law, options).linear_system()


def spectral_abscissa(model: MultibodyVehicle) -> float:
    """Largest real part of the eigenvalues about the centred running position [1/s]."""
    return float(model.eigenvalues()[0].real)


def linear_critical_speed(
    pset: ParameterSet,
    suspension: str,
    options: MultibodyOptions,
    speeds_kmh,
    tolerance_kmh: float = 0.5,
    creep_law: str = "linear",
):
    """Linear critical speed by Exudyn's eigenvalues: bracket on ``speeds_kmh``, then bisect.

    Returns ``(critical speed [km/h] or None, [(speed [km/h], spectral abscissa [1/s]), ...])``;
    None when the abscissa stays negative over the grid (or is non-negative at its first speed,
    then the first entry says so).
    """
    table = []

    def abscissa(v_kmh):
        model = MultibodyVehicle(pset, v_kmh * KMH, suspension, creep_law, options)
        return spectral_abscissa(model)

    prev = None
    for v in speeds_kmh:
        a = abscissa(v)
        table.append((float(v), a))
        if a >= 0.0:
            if prev is None:
                return None, table
            lo, hi = prev, float(v)
            while hi - lo > tolerance_kmh:
                mid = 0.5 * (lo + hi)
                am = abscissa(mid)
                table.append((mid, am))
                if am >= 0.0:
                    hi = mid
                else:
                    lo = mid
            return 0.5 * (lo + hi), sorted(table)
        prev = float(v)
    return None, table


def simulate_multibody_speed(
    scenario, pset: ParameterSet, speed: float, end_time: float | None = None
):
    """One run of the multibody model at ``speed`` [m/s] for the ``multibody`` variant.

    Returns ``(Trajectory, wheels, (header, rows), extra)``: the front bogie's trajectory and
    wheel table (the columns of the 2-DOF CSV), the per-body/per-wheel table of the second CSV
    and ``extra`` for summary.json (variant, coordinates, per bogie: largest wheelset lateral
    displacement, smallest and largest normal force).
    """
    track = scenario_track(scenario)
    model = MultibodyVehicle.from_scenario(
        pset, speed, scenario, None if tk.is_straight_and_perfect(track) else track
    )
    run_time, ends = end_time or scenario.end_time, False
    if model.curved:
        _, run_time, ends = track_window(
            track, model.wheelset_x, speed, run_time, scenario.outputs.sample_period
        )
    traj = model.simulate(scenario.initial, run_time, scenario.outputs.sample_period)
    if ends and traj.status == "ok":
        traj = end_of_track_message(traj, track, model.s0, speed)
    main, header, rows = model.output_tables()
    t = model.sample_times
    bogies = []
    for k in range(len(model.frame_nodes)):
        ws = [i for i, b in enumerate(model.wheelset_bogie) if b == k]
        cols = [header.index(f"ws{i + 1}_y [m]") for i in ws]
        n_cols = [header.index(f"ws{i + 1}_{side}_N [N]") for i in ws for side in ("left", "right")]
        bogies.append(
            {
                "bogie": k + 1,
                "max_wheelset_lateral_m": float(np.max(np.abs(rows[:, cols]))) if t.size else None,
                "min_normal_force_N": float(np.min(rows[:, n_cols])) if t.size else None,
                "max_normal_force_N": float(np.max(rows[:, n_cols])) if t.size else None,
            }
        )
    extra = {"variant": model.options.variant, "coordinates": model.coordinates, "bogies": bogies}
    if model.car_moves:
        extra["max_car_body_lateral_acceleration_m_s2"] = model.car_body_lateral_acceleration()
    if model.curved:
        extra["track_table"] = model.track_table()
    return traj, main, (header, rows), extra
