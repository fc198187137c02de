"""The model-variant protocol: what every variant answers, and the result type they share.

A *variant* (``exudyn_2dof``, ``reduced``, ``multibody``, ...) is one way of building the vehicle
from a scenario and a parameter set. Every variant answers the same calls, so that the runner, the
stability analysis, the sweeps and the public API never dispatch on its name:

- :meth:`ModelVariant.check` -- before anything is computed or written: does the scenario fit
  this variant (a scenario block the variant would ignore, a parameter it lacks)?
- :meth:`ModelVariant.run` -- one time integration at one speed, returning a :class:`RunResult`
  (the front bogie's states, every wheel's contact quantities, every body's states);
- :meth:`ModelVariant.linear_system` -- ``(M, C, K)`` about the centred running position, with the
  front bogie frame's lateral displacement and yaw as the first two coordinates;
- :meth:`ModelVariant.critical_mode_details` -- extra facts about a critical mode for
  ``stability.json`` (for example every body's share), or ``None``.

The registry (:mod:`bogiesim.models.variants.registry`) lists the variants.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from bogiesim.models.io.parameters import ParameterSet
from bogiesim.models.io.results import Trajectory
from bogiesim.models.io.tables import WHEEL_QUANTITIES, wheel_quantity
from bogiesim.models.physics import track as tk
from bogiesim.models.physics.traction import TractionTorque
from bogiesim.models.physics.wheel_rail import WHEELS, BogieWheelRail, contact_model

__all__ = [
    "Table",
    "RunResult",
    "ModelVariant",
    "two_dof_wheel_table",
    "two_dof_tables",
    "scenario_contact",
    "scenario_track",
    "check_initial_position",
    "check_track",
    "track_window",
    "end_of_track_message",
    "track_result",
    "track_table_header",
]


@dataclass(frozen=True)
class Table:
    """Named columns of samples: ``header`` (column names with units) and ``data`` (n, k)."""

    header: tuple
    data: np.ndarray

    def column(self, name: str) -> np.ndarray:
        return self.data[:, self.header.index(name)]


@dataclass(frozen=True)
class RunResult:
    """One run of any variant at one speed.

    Attributes
    ----------
    trajectory : Trajectory
        The front bogie's ``y, psi`` and rates at the sample times, and how the run ended.
    wheels : numpy.ndarray
        (n, 4 x len(WHEEL_QUANTITIES)) the front bogie's four wheels' quantities in the columns of
        :func:`bogiesim.models.io.tables.wheel_columns` (the main CSV's).
    bodies : Table or None
        Every body's state and every wheel's contact quantities (the multibody variant's second
        CSV); ``None`` when the front bogie is the only body.
    extra : dict
        Variant-specific measures for ``summary.json`` (``None`` values allowed).
    track : Table or None
        On a curved or irregular track: per sample the columns of :func:`track_table_header`
        (distance, curvature, cant, cant deficiency, unbalanced lateral acceleration, each
        wheelset's lateral position and yaw relative to its rails); None on straight track.
    """

    trajectory: Trajectory
    wheels: np.ndarray
    bodies: Table | None = None
    extra: dict = field(default_factory=dict)
    track: Table | None = None


class ModelVariant(Protocol):
    """The calls every model variant answers (module docstring)."""

    #: the registry name
    name: str
    #: one line for help texts
    summary: str

    def check(self, scenario, pset: ParameterSet) -> tuple[str, str] | None:
        """``(key path, problem)`` if the scenario does not fit this variant, else None."""

    def run(self, scenario, pset: ParameterSet, speed: float, end_time: float) -> RunResult:
        """One time integration of ``scenario`` at ``speed`` [m/s] over ``end_time`` [s]."""

    def linear_system(
        self, pset: ParameterSet, speed: float, suspension: str, creep_law: str, scenario=None
    ) -> tuple:
        """``(M, C, K)`` about the centred running position at ``speed`` [m/s] (``scenario``:
        for the variant's own scenario blocks, None for their defaults)."""

    def critical_mode_details(
        self, pset: ParameterSet, speed: float, suspension: str, creep_law: str, scenario=None
    ) -> dict | None:
        """Extra facts about the least-damped mode at ``speed`` [m/s] for stability.json."""


def scenario_contact(scenario, pset: ParameterSet):
    """The wheel-rail contact model of a scenario (its ``wheel rail:`` block, or the parameter
    set's cones: :func:`bogiesim.models.physics.wheel_rail.contact_model`); ``scenario`` may be
    None (the cones)."""
    options = getattr(scenario, "wheel_rail", None) if scenario is not None else None
    return contact_model(pset, options, file=getattr(scenario, "file", None) or None)


#: built tracks, by the scenario's ``track:`` block and file (a synthesised spectrum is costly)
_TRACKS: dict = {}


def scenario_track(scenario):
    """The track of a scenario (its ``track:`` block, :func:`bogiesim.models.physics.track.
    build_track`; a :class:`~bogiesim.models.physics.track.StraightTrack` without one), built
    once per process for its block and file; ``scenario`` may be None."""
    options = getattr(scenario, "track", None) if scenario is not None else None
    if options is None:
        return tk.StraightTrack()
    file = getattr(scenario, "file", None) or None
    key = (options, file)
    if key not in _TRACKS:
        _TRACKS[key] = tk.build_track(options, file)
    return _TRACKS[key]


def scenario_traction(scenario) -> TractionTorque | None:
    """The torques of the scenario's ``traction:`` block
    (:class:`~bogiesim.models.physics.traction.TractionTorque`), or None without one."""
    options = getattr(scenario, "traction", None)
    if options is None:
        return None
    return TractionTorque(options.torque, options.time, options.factor)


def check_traction(scenario, n_wheelsets: int) -> tuple[str, str] | None:
    """``(key, problem)`` if the scenario's ``traction:`` block does not give one torque per
    wheelset of a model with ``n_wheelsets``, else None."""
    options = getattr(scenario, "traction", None)
    if options is None:
        return None
    problem = options.check_wheelsets(n_wheelsets)
    return None if problem is None else (f"traction.{problem[0]}", problem[1])


def check_track(scenario, wheelset_x) -> tuple[str, str] | None:
    """Build the scenario's track (:func:`scenario_track`) before anything is computed:
    ``(key, problem)`` if the vehicle with its wheelsets at ``wheelset_x`` [m] from the
    reference point does not fit on it, else None.

    Raises
    ------
    InputError
        A measured-geometry file that is bad or does not cover the track (naming the file).
    """
    if getattr(scenario, "track", None) is None:
        return None
    track = scenario_track(scenario)
    try:
        track_window(track, wheelset_x, 1.0, 1.0)
    except ValueError as exc:
        return ("track.sections", str(exc))
    return None


def track_window(
    track, wheelset_x, speed: float, end_time: float, sample_period: float | None = None
):
    """``(s0 [m], run time [s], ends)``: where a vehicle starts on ``track`` and how long it runs.

    ASSUMPTION: the vehicle starts with its rearmost wheelset at the track's start, ``s0 =
    s_start + max(0, -min(x_i))`` for the reference point (the front bogie centre) with the
    wheelsets at ``x_i`` [m] from it, and moves at ``speed`` [m/s] (``s = s0 + v t``); the run
    ends when the front wheelset reaches the track's end or at ``end_time`` [s], whichever comes
    first (``ends``: the track's end comes first). With ``sample_period`` [s] the track's end
    time is rounded down to a whole number of samples (the fixed-step solvers and the EN 14363
    filters need uniform samples: the run stops within one sample period of the end).

    Raises
    ------
    ValueError
        The track is shorter than the vehicle.
    """
    xs = [float(x) for x in wheelset_x]
    s0 = track.s_start + max(0.0, -min(xs))
    s_last = track.s_end - max(0.0, max(xs))
    if not s_last > s0:
        raise ValueError(
            f"the track ({track.length:g} m) is shorter than the vehicle's "
            f"wheelbase {max(xs) - min(xs):g} m"
        )
    t_track = (s_last - s0) / speed
    if sample_period is not None and sample_period > 0:
        t_track = math.floor(t_track / sample_period + 1e-9) * sample_period
    if t_track < end_time:
        return s0, t_track, True
    return s0, float(end_time), False


def end_of_track_message(traj: Trajectory, track, s0: float, speed: float) -> Trajectory:
    """The trajectory with the message that the run ended at the track's end (status ok)."""
    t_end = float(traj.t[-1]) if traj.t.size else 0.0
    return dataclasses.replace(
        traj,
        message=f"reached the track's end at t = {t_end:.3f} s (the front wheelset at "
        f"s = {track.s_end:g} m; the bogie centre started at s0 = {s0:g} m)",
    )


def track_table_header(n_wheelsets: int = 2) -> tuple:
    """Columns of :attr:`RunResult.track`: the track at the reference point's distance
    (:data:`bogiesim.models.physics.track.TRACK_COLUMNS`), then per wheelset (front first) its
    lateral position and yaw relative to its rails."""
    per_ws = tuple(
        c
        for i in range(1, n_wheelsets + 1)
        for c in (f"ws{i}_y_track [m]", f"ws{i}_yaw_track [rad]")
    )
    return tuple(tk.TRACK_COLUMNS) + per_ws


def check_initial_position(scenario, pset: ParameterSet):
    """``(key, problem)`` if the scenario starts its bogie beyond its contact model's lateral
    limit (the flange clearance of the cones, the flange-climbing limit of profiles)."""
    contact = scenario_contact(scenario, pset)
    limit = contact.lateral_limit
    x = max(abs(float(v)) for v in pset.bogie.wheelset_x)
    y = abs(scenario.initial.y) + x * abs(scenario.initial.psi)
    if y >= limit:
        return (
            "initial values.y [m]",
            f"the wheelsets start {y:g} m off centre, beyond the contact model's limit {limit:g} m",
        )
    return None


def two_dof_tables(
    traj: Trajectory,
    pset: ParameterSet,
    speed: float,
    creep_law: str,
    contact=None,
    track=None,
    s0: float = 0.0,
    traction=None,
):
    """``(wheels, track table)`` of the paper's 2-DOF bogie at the trajectory's samples.

    ``wheels``: (n, 4 x len(WHEEL_QUANTITIES)) per-wheel quantities (post-processing with
    :class:`~bogiesim.models.physics.wheel_rail.BogieWheelRail` on the run's contact model,
    default the cones; with the run's ``traction`` torques at the sample times). ``track
    table``: on a curved or irregular ``track`` (the bogie centre at ``s0 + v t``) the
    :class:`Table` of :attr:`RunResult.track`, else None.
    """
    wr = BogieWheelRail(pset, speed, creep_law, contact=contact, track=track, traction=traction)
    rows = np.empty((traj.t.size, len(WHEELS) * len(WHEEL_QUANTITIES)))
    curved = wr.curved
    n_ws = len(wr.wheelset_x)
    ws = np.empty((traj.t.size, 2 * n_ws))
    for k in range(traj.t.size):
        s = s0 + speed * float(traj.t[k]) if curved else None
        ev = wr.evaluate(traj.y[k], traj.psi[k], traj.dy[k], traj.dpsi[k], s, float(traj.t[k]))
        rows[k] = [wheel_quantity(w, q) for w in ev.wheels for q, _ in WHEEL_QUANTITIES]
        ws[k, 0::2] = ev.wheelset_lateral
        ws[k, 1::2] = ev.wheelset_yaw
    if not curved:
        return rows, None
    cols = tk.track_columns(track, s0 + speed * traj.t, speed, pset.gravity)
    return rows, Table(track_table_header(n_ws), np.column_stack([cols, ws]))


def two_dof_wheel_table(
    traj: Trajectory,
    pset: ParameterSet,
    speed: float,
    creep_law: str,
    contact=None,
    track=None,
    s0: float = 0.0,
) -> np.ndarray:
    """(n, 4 x len(WHEEL_QUANTITIES)) per-wheel quantities of the paper's 2-DOF bogie at the
    trajectory's samples (:func:`two_dof_tables`)."""
    return two_dof_tables(traj, pset, speed, creep_law, contact, track, s0)[0]


def track_result(
    traj: Trajectory,
    pset: ParameterSet,
    speed: float,
    creep_law: str,
    contact=None,
    track=None,
    s0: float = 0.0,
):
    """The :attr:`RunResult.track` table of a 2-DOF run (:func:`two_dof_tables`), None on
    straight track or without samples."""
    if track is None or tk.is_straight_and_perfect(track) or not traj.t.size:
        return None
    return two_dof_tables(traj, pset, speed, creep_law, contact, track, s0)[1]
