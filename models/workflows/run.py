"""``bogiesim run``: every speed of a scenario on one model variant, results written to a folder.

Per speed a CSV with the bogie state and the four wheels' contact quantities
(:mod:`bogiesim.models.io.tables`; the multibody variant: the front bogie's, plus
``v<speed>kmh_bodies.csv`` with every body's state and every wheel's contact quantities);
``summary.json`` with the measures of each run; ``run_metadata.json`` with versions, wall times
and the scenario itself (kept apart so that the data files are the same on every rerun); the
paper's figures; and the folder's ``manifest.json`` (:mod:`bogiesim.models.io.output_folder`).

Everything that can go wrong in one speed's run -- the model, its post-processing, its
measures -- is recorded with a status and the other speeds go on. ``summary.json`` is rewritten
after every speed, so that an interrupted run leaves a summary of exactly the finished speeds
(``"complete": false``) and no file of the interrupted one.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict
from typing import Callable

import numpy as np

from bogiesim.contact_user import creep_laws
from bogiesim.models.analysis import measures
from bogiesim.models.io.output_folder import OutputError, OutputFolder
from bogiesim.models.io.parameters import ParameterSet
from bogiesim.models.io.results import STATUS_ERROR, STATUS_FLANGE, Trajectory, versions
from bogiesim.models.io.scenario import Scenario
from bogiesim.models.io.tables import (
    STATE_COLUMNS,
    WHEELS,
    bodies_csv_name,
    csv_name,
    csv_text,
    wheel_columns,
)
from bogiesim.models.io.units import KMH
from bogiesim.models.variants import registry
from bogiesim.models.variants.base import RunResult, scenario_traction
from bogiesim.models.workflows.accuracy import VARIANTS as ACCURACY_VARIANTS
from bogiesim.models.workflows.accuracy import run_to_accuracy

__all__ = [
    "run_scenario",
    "simulate_speed",
    "summarize",
    "run_one",
    "output_size_estimate",
    "track_figure_name",
]


def run_one(
    variant, scenario: Scenario, pset: ParameterSet, speed_kmh: float, end_time: float
) -> RunResult:
    """One run of ``variant`` at ``speed_kmh``; any exception of the model or of its
    post-processing becomes a run with status ``"error"`` (the message names it). With
    ``integrator: accuracy [% of y0]`` (an Exudyn variant) the step is chosen by step doubling
    (:func:`bogiesim.models.workflows.accuracy.run_to_accuracy`)."""
    try:
        return _run(variant, scenario, pset, speed_kmh, end_time)
    except Exception as exc:  # noqa: BLE001 -- recorded, and the other speeds go on
        traj = Trajectory(
            *(np.empty(0),) * 5,
            status=STATUS_ERROR,
            message=f"{type(exc).__name__}: {exc}",
            stop_time=0.0,
        )
        return RunResult(traj, np.empty((0, len(wheel_columns()))))


def _run(variant, scenario: Scenario, pset: ParameterSet, speed_kmh: float, end_time: float):
    """One run, at the scenario's step or at the step its accuracy asks for."""
    accuracy = scenario.integrator.accuracy
    if accuracy is not None and variant.name in ACCURACY_VARIANTS:
        return run_to_accuracy(
            lambda s: variant.run(s, pset, speed_kmh * KMH, end_time), scenario, accuracy
        )
    return variant.run(scenario, pset, speed_kmh * KMH, end_time)


def simulate_speed(
    scenario: Scenario,
    pset: ParameterSet,
    speed_kmh: float,
    model: str | None = None,
    end_time: float | None = None,
) -> Trajectory:
    """The front bogie's trajectory of one run of the scenario at ``speed_kmh`` (``model``
    instead of the scenario's variant)."""
    variant = registry.get(model or scenario.model)
    return _run(variant, scenario, pset, speed_kmh, end_time or scenario.end_time).trajectory


def summarize(
    traj: Trajectory,
    scenario: Scenario,
    pset: ParameterSet,
    speed_kmh: float,
    model: str,
    wheels: np.ndarray | None = None,
    track=None,
) -> dict:
    """The measures of one run for summary.json (non-finite measures become None).

    With the per-wheel table ``wheels`` (the main CSV's columns, :func:`wheel_columns`): per wheel
    its flange contact (time, largest flange force, Y/Q, Nadal's limit at the contact model's
    steepest angle and the scenario's friction, and the margin to it) and the EN 14363 / UIC 518
    statistics of the wheels' Y and Q (:func:`bogiesim.models.analysis.assessment.assess_run`).
    With the run's ``track`` table (a curved or irregular track,
    :attr:`bogiesim.models.variants.base.RunResult.track`): the ``track`` entry
    (:func:`bogiesim.models.analysis.curving.track_run_measures`: distance, the largest cant
    deficiency and unbalanced lateral acceleration, the wheelsets' largest displacements, Y,
    Y/Q and sum of guiding forces against the limits), and the assessment takes the static
    wheel force ``(m_B + 0.5 m_CASE) g / 4`` as Q0 (a curve's mean Q is not the static one).
    """
    clearance = pset.wheel_rail.flange_clearance
    max_lat = measures.max_wheelset_lateral(traj.y, traj.psi, pset.bogie.wheelset_x)
    if track is not None and traj.t.size:
        # on a curved or irregular track: relative to the rails under each wheelset
        lateral = [track.column(h) for h in track.header if h.endswith("_y_track [m]")]
        max_lat = float(np.max(np.abs(lateral)))
    ratio = measures.amplitude_ratio(traj.t, traj.y, scenario.initial.y)
    speed = speed_kmh * KMH
    wl = measures.dominant_wavelength(traj.t, traj.y, speed)
    profiles = scenario.wheel_rail is not None
    out = {
        "speed_kmh": speed_kmh,
        "model": model,
        "suspension": scenario.suspension,
        "creep_law": str(scenario.creep_law),
        # the law's settings vector (creep law settings:, or the law's defaults) and the friction
        # coefficient the run used (a Polach parameter set brings its own mu0)
        "creep_law_params": [float(x) for x in creep_laws.get(scenario.creep_law).params()],
        "friction_coefficient": pset.wheel_rail.friction_coefficient,
        "status": traj.status,
        "message": traj.message,
        "stop_time_s": traj.stop_time,
        "simulated_time_s": float(traj.t[-1]) if traj.t.size else 0.0,
        "stable": bool(traj.status == "ok" and measures.is_decaying(traj.t, traj.y)),
        "amplitude_ratio": _round(ratio),
        "wavelength_m": _round(wl),
        "max_wheelset_lateral_m": _round(max_lat),
        "flange_clearance_m": clearance,
        # the cones neglect flange contact: passing the clearance leaves the model; profiles
        # model it (the per-wheel "flange" entries say how much)
        "flange_contact": bool(
            traj.status == STATUS_FLANGE or (not profiles and max_lat > clearance)
        ),
        "csv": csv_name(speed_kmh),
    }
    if "accuracy" in traj.stats:  # the step chosen for an accuracy (workflows/accuracy.py)
        out["accuracy"] = traj.stats["accuracy"]
    cycle = measures.limit_cycle(traj.t, traj.y, speed)
    out["limit_cycle"] = {k: (_round(v) if isinstance(v, float) else v) for k, v in cycle.items()}
    if wheels is not None and wheels.size and traj.t.size >= 4:
        out.update(
            _wheel_measures(
                traj,
                scenario,
                pset,
                speed,
                wheels,
                q0=0.25 * pset.bogie_load if track is not None else None,
            )
        )
        if track is not None:
            out["track"] = _track_measures(track, scenario, pset, wheels)
    if getattr(scenario, "traction", None) is not None:
        out["traction"] = _traction_measures(traj, scenario, pset, wheels)
    return out


def _traction_measures(traj, scenario, pset, wheels) -> dict:
    """The ``traction`` entry of a run with a ``traction:`` block (:func:`summarize`): the
    torques at the run's end, and per wheel the largest adhesion coefficient ``|Tx/N|`` it
    used (with its time) against the friction coefficient (models/physics/traction.py)."""
    torque = scenario_traction(scenario)
    assert torque is not None
    t_end = float(traj.t[-1]) if traj.t.size else 0.0
    entry: dict = {
        "largest_torque_Nm": _round(torque.largest()),
        "torque_at_end_Nm": [_round(x) for x in torque.at(t_end)],
        "friction_coefficient": pset.wheel_rail.friction_coefficient,
        "wheels": {},
    }
    if wheels is None or not wheels.size:
        return entry
    names = wheel_columns()
    for i, side in WHEELS:
        a = wheels[:, names.index(f"ws{i}_{side}_Tx/N [-]")]
        k = int(np.argmax(np.abs(a)))
        entry["wheels"][f"ws{i}_{side}"] = {
            "max_abs_Tx_over_N": _round(float(abs(a[k]))),
            "at_s": _round(float(traj.t[k])),
            "Tx_over_N_at_end": _round(float(a[-1])),
        }
    return entry


def _track_measures(track, scenario, pset, wheels) -> dict:
    """The ``track`` entry of a run on a curved or irregular track (:func:`summarize`)."""
    from bogiesim.models.analysis.assessment import nadal_limit
    from bogiesim.models.analysis.curving import track_run_measures
    from bogiesim.models.variants.base import scenario_contact

    angle = scenario_contact(scenario, pset).max_contact_angle
    nadal = float(nadal_limit(angle, pset.wheel_rail.friction_coefficient))
    m = track_run_measures(
        track.header, track.data, wheel_columns(), wheels, 0.5 * pset.bogie_load, nadal
    )
    return _rounded(m)


def _rounded(obj):
    if isinstance(obj, dict):
        return {k: _rounded(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_rounded(v) for v in obj]
    return _round(obj) if isinstance(obj, float) else obj


def _wheel_measures(traj, scenario, pset, speed, wheels, q0=None) -> dict:
    """Per-wheel flange contact and the EN 14363 statistics (:func:`summarize`)."""
    from bogiesim.models.analysis.assessment import assess_run, nadal_limit
    from bogiesim.models.variants.base import scenario_contact

    names = wheel_columns()
    col = {n: wheels[:, k] for k, n in enumerate(names)}
    angle = scenario_contact(scenario, pset).max_contact_angle
    mu = pset.wheel_rail.friction_coefficient
    nadal = float(nadal_limit(angle, mu))
    flange = {}
    for i, side in WHEELS:
        w = f"ws{i}_{side}"
        f = measures.flange_contact(
            traj.t, col[f"{w}_flange_N [N]"], col[f"{w}_Y [N]"], col[f"{w}_Q [N]"]
        )
        f["nadal_limit"] = nadal
        f["nadal_margin"] = None if f["max_abs_Y_over_Q"] is None else nadal - f["max_abs_Y_over_Q"]
        flange[w] = {k: _round(v) if isinstance(v, float) else v for k, v in f.items()}
    yq = {n: v for n, v in col.items() if n.endswith("_Y [N]") or n.endswith("_Q [N]")}
    try:
        assessment = assess_run(
            traj.t, yq, speed, q0=q0, flange_angle=angle, mu=mu, source=csv_name(speed / KMH)
        )
    except Exception as exc:  # noqa: BLE001 -- a statistic that cannot be formed is reported
        assessment = {"status": f"not evaluated: {type(exc).__name__}: {exc}"}
    return {
        "flange": {"nadal_flange_angle_rad": _round(angle), "friction": mu, "wheels": flange},
        "assessment": assessment,
    }


def _bogie_measures(result: RunResult, extra: dict) -> dict:
    """The multibody variant's per-bogie entries with ``stable`` from each frame's y."""
    bodies, traj = result.bodies, result.trajectory
    for entry in extra.get("bogies", ()):
        y = bodies.column(f"frame{entry['bogie']}_y [m]")
        stable = bool(traj.status == "ok" and measures.is_decaying(bodies.column("t [s]"), y))
        entry_with = {"bogie": entry["bogie"], "stable": stable}
        entry_with.update({k: v for k, v in entry.items() if k != "bogie"})
        entry.clear()
        entry.update(entry_with)
    return extra


def _round(x, digits=9):
    """Round for JSON so that the last bits of floating-point noise do not show (None for
    None or a non-finite value)."""
    if x is None or not math.isfinite(x):
        return None
    return float(f"{x:.{digits}g}")


#: bytes per value in the CSV files (10 significant digits, exponent, sign, separator)
_BYTES_PER_VALUE = 17
#: columns of the multibody variant's second CSV per wheelset (states and both wheels)
_BODY_COLUMNS_PER_WHEELSET = 6 + 2 * 10


def output_size_estimate(scenario: Scenario, speeds=None, model: str | None = None) -> float:
    """Estimated size of a run's CSV files [bytes]: samples x columns x bytes per value, over
    the speeds (the multibody variant's second CSV included, for its largest vehicle)."""
    speeds = tuple(speeds or scenario.speeds)
    rows = math.floor(scenario.end_time / scenario.outputs.sample_period) + 1
    columns = len(STATE_COLUMNS) + len(wheel_columns())
    if getattr(scenario, "track", None) is not None:
        columns += 5 + 2 * 2  # the track columns (bogiesim.models.variants.base)
    if (model or scenario.model) == "multibody":
        columns += 1 + 2 * 7 + 8 + 4 * _BODY_COLUMNS_PER_WHEELSET
    return float(rows) * columns * _BYTES_PER_VALUE * len(speeds)


def run_scenario(
    scenario: Scenario,
    out_dir,
    model: str | None = None,
    speeds: tuple | None = None,
    end_time: float | None = None,
    progress: Callable[[str], None] | None = None,
    force: bool = False,
    option: str = "output folder",
) -> dict:
    """Run every speed of ``scenario`` and write the results into ``out_dir``.

    ``summary.json`` is rewritten after every speed, so that an interrupted sweep leaves a
    summary of exactly the finished runs (``"complete": false``). A run that raises an
    unexpected error (in the model or its post-processing) is recorded with status ``"error"``
    and the other speeds go on. Returns the summary.

    Raises
    ------
    InputError
        The scenario does not fit the model variant; ``out_dir`` cannot be used (not empty
        without ``force``, locked by another command, a user's file in the way).
    OutputError
        A result could not be written (disk full, permissions).
    """
    progress = progress or (lambda s: None)
    pset = scenario.load_parameters()
    variant = registry.check_scenario(scenario, pset, model)
    model = variant.name
    speeds = tuple(speeds or scenario.speeds)
    end_time = end_time or scenario.end_time
    names = [csv_name(v) for v in speeds] + ["summary.json", "run_metadata.json"]
    if variant.name == "multibody":
        names += [bodies_csv_name(v) for v in speeds]
    if getattr(scenario, "track", None) is not None and scenario.outputs.figures:
        names += [track_figure_name(v) for v in speeds]
    with OutputFolder(out_dir, "run", force, option) as folder:
        folder.check_names(names)
        summary = _run_speeds(folder, variant, scenario, pset, speeds, end_time, progress)
        trajectories = summary.pop("_trajectories")
        tracks = summary.pop("_tracks")
        if scenario.outputs.figures and summary["runs"]:
            problem = _figures(folder, scenario, pset, trajectories, model, progress)
            problem = (
                _track_figures(folder, scenario, pset, trajectories, tracks, progress) or problem
            )
            if problem:  # the runs are kept; the summary says what went wrong
                summary["figures_error"] = problem
                folder.write_json("summary.json", summary)
        folder.finish(complete=True)
    return summary


def _run_speeds(folder: OutputFolder, variant, scenario, pset, speeds, end_time, progress):
    model = variant.name
    result = {
        "scenario": scenario.name,
        "parameter_set": pset.name,
        "model": model,
        "end_time_s": end_time,
        "initial_y_m": scenario.initial.y,
        "complete": False,
        "runs": [],
    }
    meta = {
        "scenario_file": scenario.file,
        "scenario": _jsonable(asdict(scenario)),
        "parameter_set_file": pset.file,
        "versions": versions(),
        "runs": [],
    }
    trajectories = {}
    tracks = {}
    written: list[str] = []
    try:
        for k, v_kmh in enumerate(speeds, start=1):
            progress(
                f"[{k}/{len(speeds)}] {scenario.name}: {model}, {scenario.suspension}, "
                f"{v_kmh:g} km/h, {end_time:g} s ..."
            )
            start = time.perf_counter()
            run = run_one(variant, scenario, pset, v_kmh, end_time)
            wall = time.perf_counter() - start
            written = []
            summary, run = _summary_or_error(run, scenario, pset, v_kmh, model)
            traj = run.trajectory
            header = list(STATE_COLUMNS) + wheel_columns()
            columns = [traj.t, traj.y, traj.psi, traj.dy, traj.dpsi, run.wheels]
            if run.track is not None and traj.t.size:  # a curved or irregular track
                header += list(run.track.header)
                columns.append(run.track.data)
            data = np.column_stack(columns) if traj.t.size else np.empty((0, len(header)))
            written.append(csv_name(v_kmh))
            folder.write_text(csv_name(v_kmh), csv_text(header, data))
            if run.bodies is not None:  # multibody: per-body states and all wheels
                summary["bodies_csv"] = bodies_csv_name(v_kmh)
                summary["multibody"] = run.extra
                written.append(bodies_csv_name(v_kmh))
                folder.write_text(
                    bodies_csv_name(v_kmh), csv_text(run.bodies.header, run.bodies.data)
                )
            result["runs"].append(summary)
            trajectories[v_kmh] = (traj, run.wheels)
            if run.track is not None and traj.t.size:
                tracks[v_kmh] = run.track
            meta["runs"].append(
                {"speed_kmh": v_kmh, "wall_time_s": round(wall, 3), "solver": traj.stats}
            )
            result["complete"] = k == len(speeds)
            folder.write_json("summary.json", result)
            folder.write_json("run_metadata.json", meta)
            written = []
            progress("      " + _describe(summary, traj, wall))
    except KeyboardInterrupt:
        # the interrupted speed's files (written before its summary entry) go; the summary
        # lists exactly the finished speeds
        listed = {r["csv"] for r in result["runs"]} | {r.get("bodies_csv") for r in result["runs"]}
        for name in written:
            if name not in listed:
                folder.remove(name)
        result["complete"] = False
        folder.write_json("summary.json", result)
        folder.write_json("run_metadata.json", meta)
        folder.finish(complete=False)
        raise
    result["_trajectories"] = trajectories
    result["_tracks"] = tracks
    return result


def _summary_or_error(run: RunResult, scenario, pset, v_kmh, model):
    """The run's summary; a failure of the measures themselves makes the run an error."""
    try:
        summary = summarize(
            run.trajectory, scenario, pset, v_kmh, model, run.wheels, track=run.track
        )
        if run.bodies is not None:
            _bogie_measures(run, run.extra)
        return summary, run
    except Exception as exc:  # noqa: BLE001 -- recorded, and the other speeds go on
        traj = Trajectory(
            *(np.empty(0),) * 5,
            status=STATUS_ERROR,
            message=f"post-processing failed: {type(exc).__name__}: {exc}",
            stop_time=0.0,
        )
        run = RunResult(traj, np.empty((0, len(wheel_columns()))))
        return summarize(traj, scenario, pset, v_kmh, model), run


def _figures(folder, scenario, pset, trajectories, model, progress) -> str | None:
    """Draw the paper's figures; the problem (one line) if drawing them failed, else None."""
    from bogiesim.models.figures import paper  # matplotlib: only when figures are drawn

    try:
        files = paper.paper_figures(folder.save_figure, scenario, pset, trajectories, model)
    except OutputError:
        raise
    except Exception as exc:  # noqa: BLE001 -- the runs' results stand; the summary says it
        progress(f"figures: failed ({type(exc).__name__}: {exc})")
        return f"{type(exc).__name__}: {exc}"
    progress("figures: " + ", ".join(str(f.name) for f in files))
    return None


def track_figure_name(speed_kmh: float) -> str:
    """The track figure of a run at ``speed_kmh``: ``track_v<speed>kmh.png``."""
    return "track_" + csv_name(speed_kmh)[:-4] + ".png"


def _track_figures(folder, scenario, pset, trajectories, tracks, progress) -> str | None:
    """One track figure per run on a curved or irregular track
    (:func:`bogiesim.models.figures.track.track_run_figure`); the problem if drawing failed."""
    if not tracks:
        return None
    from bogiesim.models.analysis.assessment import nadal_limit
    from bogiesim.models.analysis.curving import guiding_force_limit
    from bogiesim.models.figures.track import track_run_figure
    from bogiesim.models.variants.base import scenario_contact

    try:
        angle = scenario_contact(scenario, pset).max_contact_angle
        nadal = float(nadal_limit(angle, pset.wheel_rail.friction_coefficient))
        limit = guiding_force_limit(0.5 * pset.bogie_load)
        files = []
        for v_kmh, table in tracks.items():
            wheels = trajectories[v_kmh][1]
            files.append(
                track_run_figure(
                    folder.save_figure,
                    track_figure_name(v_kmh),
                    table,
                    wheel_columns(),
                    wheels,
                    nadal,
                    limit,
                    f"{scenario.name}: {v_kmh:g} km/h",
                )
            )
    except OutputError:
        raise
    except Exception as exc:  # noqa: BLE001 -- the runs' results stand; the summary says it
        progress(f"track figures: failed ({type(exc).__name__}: {exc})")
        return f"{type(exc).__name__}: {exc}"
    progress("track figures: " + ", ".join(str(f.name) for f in files))
    return None


def _describe(summary: dict, traj: Trajectory, wall: float) -> str:
    ratio = summary["amplitude_ratio"]
    lateral = summary["max_wheelset_lateral_m"]
    text = (
        f"{summary['status']}: amplitude ratio {'n/a' if ratio is None else f'{ratio:.3g}'}, "
        f"{'stable' if summary['stable'] else 'not decaying'}, max wheelset lateral "
        f"{'n/a' if lateral is None else f'{lateral * 1e3:.2f} mm'}"
    )
    if summary["flange_contact"]:
        text += " (beyond flange clearance: outside the model)"
    acc = summary.get("accuracy")
    if acc:  # the accuracy-driven step (workflows/accuracy.py)
        pct = acc["estimated_error_pct_of_y0"]
        text += (
            f", error <= {pct:.2g} % of y0 at {acc['step_size_s'] * 1e3:g} ms"
            if acc["met"]
            else f", accuracy {acc['requested_pct_of_y0']:g} % of y0 NOT reached: "
            f"{acc.get('reason', '')}"
        )
    if traj.status != "ok":
        text += f"; {traj.message}"
    return text + f", {wall:.1f} s wall"


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    return obj
