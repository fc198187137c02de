"""``bogiesim sweep``: one analysis over a range of one parameter, as a one-parameter campaign.

The sweep is a campaign of one varied parameter (:func:`bogiesim.models.io.campaign.
one_parameter_campaign`, computing the linear or the nonlinear critical speed) run through the
campaign's engine (:func:`bogiesim.models.workflows.campaign.run_points`: the local process pool
of :mod:`bogiesim.models.workflows.executors`, spawn start method, with its retries and its
recovery from a worker that dies; one worker runs in this process). Its task function,
:func:`sweep_task`, computes each point with :func:`bogiesim.models.analysis.sweep.compute_point`,
which keeps the sweep's own, fuller per-point result. The main process writes every file through
the folder contract (:mod:`bogiesim.models.io.output_folder`): ``point_NNN.json`` per point as it
finishes, then the combined table ``sweep.csv`` / ``sweep.json``, the metadata and the figure
``sweep.png`` (the critical speed over the parameter). A point whose computation raises (twice:
the executor retries it once) or whose worker keeps dying is recorded with status ``error: ...``
or ``lost: ...`` and the others go on.
"""

from __future__ import annotations

import time
from typing import Callable, Sequence

import numpy as np

from bogiesim.errors import InputError, suggest
from bogiesim.models.analysis import stability
from bogiesim.models.analysis.sweep import (
    ANALYSES,
    TABLE_COLUMNS,
    compute_point,
    parameter_set_for,
    sweep_table,
)
from bogiesim.models.io.campaign import QUANTITIES, Compute, one_parameter_campaign
from bogiesim.models.io.output_folder import OutputFolder
from bogiesim.models.io.ranges import parse_speed_range
from bogiesim.models.io.results import versions
from bogiesim.models.io.traction_options import refuse_traction
from bogiesim.models.variants import registry
from bogiesim.models.workflows.campaign import run_points

__all__ = ["run_sweep", "point_name", "sweep_campaign", "sweep_task"]


def point_name(index: int) -> str:
    """The file of point ``index``."""
    return f"point_{index:03d}.json"


_COMPUTES = {"linear": "linear critical speed", "nonlinear": "nonlinear critical speed"}


def sweep_campaign(
    scenario,
    parameter: str,
    values: Sequence[float],
    analysis: str,
    model: str,
    speeds_kmh: Sequence[float],
    creep_law: str,
    amplitudes_m: Sequence[float],
):
    """The sweep as a campaign: ``parameter`` over ``values``, the critical speed computed.

    Returns
    -------
    bogiesim.models.io.campaign.Campaign
        One varied parameter (its key as given); the compute ``linear critical speed`` (with
        the model, the creep law and the speed grid [km/h]) or ``nonlinear critical speed``
        (the speed grid and the amplitudes [m]).
    """
    name = _COMPUTES[analysis]
    compute = Compute(
        name,
        model=model,
        creep_law=creep_law if analysis == "linear" else None,
        speeds_kmh=tuple(float(v) for v in speeds_kmh),
        amplitudes_m=None if analysis == "linear" else tuple(float(a) for a in amplitudes_m),
        quantities=tuple(QUANTITIES[name]),
    )
    return one_parameter_campaign(scenario, parameter, values, compute)


def _job(campaign, index: int, point: dict) -> dict:
    """The sweep's job of one campaign point (:func:`bogiesim.models.analysis.sweep.
    compute_point`'s argument)."""
    c = campaign.compute
    (p,) = campaign.parameters
    return {
        "index": index,
        "scenario": campaign.base,
        "parameter": p.key,
        "value": float(point[p.key]),
        "analysis": "linear" if c.name == "linear critical speed" else "nonlinear",
        "model": c.model,
        "speeds_kmh": list(c.speeds_kmh),
        "creep_law": c.creep_law,
        "amplitudes_m": list(c.amplitudes_m or ()),
    }


def sweep_task(payload: dict) -> list:
    """The sweep's task function (run in the workers): ``[{"row": ..., "data": ...}]`` per point
    of the task (:func:`bogiesim.models.analysis.sweep.compute_point`'s table row and full
    result)."""
    campaign = payload["campaign"]
    out = []
    for index, point in payload["points"]:
        row, data = compute_point(_job(campaign, index, point))
        out.append({"row": row, "data": data})
    return out


def run_sweep(
    scenario,
    parameter: str,
    values: Sequence[float],
    out_dir,
    analysis: str = "linear",
    model: str | None = None,
    speeds_kmh: Sequence[float] | None = None,
    creep_law: str = "linear",
    amplitudes_m: Sequence[float] | None = None,
    workers: int = 2,
    figures: bool = True,
    progress: Callable[[str], None] | None = None,
    force: bool = True,
    option: str = "output folder",
) -> dict:
    """Run ``analysis`` for every value of ``parameter``; write the per-point files and the table.

    Parameters
    ----------
    scenario : bogiesim.models.io.scenario.Scenario
    parameter : str
        A scalar key path, an alias ("conicity", "friction") or a derived scale
        (:data:`bogiesim.models.analysis.sweep.DERIVED`).
    values : sequence of float
    out_dir : path-like or None
        ``point_NNN.json``, ``sweep.csv``, ``sweep.json``, ``sweep.png``; None writes nothing.
    analysis : {"linear", "nonlinear"}
    model : str, optional
        For the linear analysis (the nonlinear one uses the reduced model).
    speeds_kmh : sequence of float, optional
        Speed grid [km/h] (default :data:`bogiesim.models.analysis.stability.DEFAULT_SPEEDS_KMH`).
    creep_law : str
        Linear analysis: the law to linearize.
    amplitudes_m : sequence of float, optional
        Nonlinear analysis: amplitudes of y [m] (default 0.1 to 9 mm).
    workers : int
        Processes (1: run in this process, the campaign engine's ``inline`` executor).
    force : bool
        False: refuse a non-empty ``out_dir`` (InputError) before computing, as ``bogiesim run``.

    Returns
    -------
    dict
        The content of ``sweep.json``.
    """
    refuse_traction(scenario, "a parameter sweep of critical speeds")
    progress = progress or (lambda s: None)
    if analysis not in ANALYSES:
        raise InputError(
            "analysis",
            "",
            f"unknown analysis {analysis!r}; {suggest(analysis, ANALYSES, 'choices')}",
        )
    if analysis == "nonlinear":
        model = "reduced"
    pset = scenario.load_parameters()
    variant = registry.check_scenario(scenario, pset, model)
    model = variant.name
    creep_law = stability.check_creep_law(creep_law, scenario)
    grid = list(
        speeds_kmh
        if speeds_kmh is not None
        else parse_speed_range(stability.DEFAULT_SPEEDS_KMH, "speeds")
    )
    amplitudes = list(
        amplitudes_m
        if amplitudes_m is not None
        else np.array([0.1, 0.25, 0.5, 1, 1.5, 2, 3, 4, 5, 6, 7, 8, 9]) * 1e-3
    )
    for v in values:  # fail on a bad name or value before starting any process
        parameter_set_for(scenario, parameter, v)
    campaign = sweep_campaign(
        scenario, parameter, values, analysis, model, grid, creep_law, amplitudes
    )
    if out_dir is None:
        return _sweep(
            None,
            campaign,
            scenario,
            parameter,
            analysis,
            model,
            creep_law,
            grid,
            workers,
            figures,
            progress,
        )
    with OutputFolder(out_dir, "sweep", force, option) as folder:
        folder.check_names(
            [point_name(k) for k in range(len(campaign.points))]
            + ["sweep.json", "sweep.csv", "sweep_metadata.json"]
            + (["sweep.png"] if figures else [])
        )
        try:
            result = _sweep(
                folder,
                campaign,
                scenario,
                parameter,
                analysis,
                model,
                creep_law,
                grid,
                workers,
                figures,
                progress,
            )
        except KeyboardInterrupt:
            folder.finish(complete=False)
            raise
        folder.finish()
    return result


def _failed_row(campaign, p) -> dict:
    """The table row of a point whose task raised on every attempt or lost its worker."""
    (param,) = campaign.parameters
    analysis = "linear" if campaign.compute.name == "linear critical speed" else "nonlinear"
    return {
        "index": p.index,
        "parameter": param.key,
        "value": float(p.values[param.key]),
        "analysis": analysis,
        "status": f"{p.status}: {p.error}",
        "wall_time_s": round(p.wall_time, 3),
    }


def _sweep(
    folder,
    campaign,
    scenario,
    parameter,
    analysis,
    model,
    creep_law,
    grid,
    workers,
    figures,
    progress,
) -> dict:
    start = time.perf_counter()
    rows: list = []
    n = len(campaign.points)
    executor = "local" if workers > 1 and n > 1 else "inline"
    progress(
        f"sweep of {parameter} over {n} values, {analysis} analysis, {model}, "
        f"{workers if executor == 'local' else 1} process(es)"
    )

    def report(points, outcome):
        for p in points:
            if p.status == "ok":
                row, data = p.result["row"], p.result["data"]
            else:
                row, data = _failed_row(campaign, p), {"error": p.error}
            if folder is not None:
                folder.write_json(
                    point_name(row["index"]),
                    {
                        "parameter": row["parameter"],
                        "value": row["value"],
                        "analysis": row["analysis"],
                        "result": data,
                    },
                )
                row["file"] = point_name(row["index"])
            rows.append(row)
            crit = row.get("critical_speed_kmh")
            extra = (
                f", lowest limit cycle {row.get('lowest_limit_cycle_speed_kmh')} km/h "
                f"({row.get('hopf_character')})"
                if analysis == "nonlinear"
                else ""
            )
            failed = "" if p.status == "ok" else f" ({row['status']})"
            progress(
                f"[{len(rows)}/{n}] {parameter} = {row['value']:g}: critical speed "
                f"{'none in range' if crit is None else f'{crit:g} km/h'}{extra} "
                f"({row['wall_time_s']:.1f} s){failed}"
            )

    run = run_points(
        campaign, range(n), report, task_function=sweep_task, executor=executor, workers=workers
    )
    rows.sort(key=lambda r: r["index"])
    wall = time.perf_counter() - start
    result = {
        "scenario": scenario.name,
        "parameter": parameter,
        "analysis": analysis,
        "model": model,
        "creep_law": creep_law if analysis == "linear" else "johnson_vermeulen",
        "speeds_kmh": {"from": grid[0], "to": grid[-1], "count": len(grid)},
        "rows": [{c: r.get(c) for c in TABLE_COLUMNS} for r in rows],
    }
    if folder is not None:
        folder.write_json("sweep.json", result)
        folder.write_text("sweep.csv", sweep_table(rows))
        folder.write_json(
            "sweep_metadata.json",
            {
                "wall_time_s": round(wall, 3),
                "workers": workers,
                "executor": executor,
                "pool_restarts": run.pool_restarts,
                "point_wall_times_s": [r["wall_time_s"] for r in rows],
                "versions": versions(),
            },
        )
        if figures:
            from bogiesim.models.figures import stability as stability_figures

            quantities = (
                ("critical_speed_kmh",)
                if analysis == "linear"
                else ("critical_speed_kmh", "lowest_limit_cycle_speed_kmh")
            )
            stability_figures.sweep_figure(
                folder.save_figure,
                "sweep.png",
                result["rows"],
                parameter,
                quantities,
                f"{scenario.name} ({model}, {scenario.suspension}): {analysis} analysis",
            )
    progress(f"sweep done in {wall:.1f} s")
    return result
