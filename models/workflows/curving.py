"""``bogiesim curving``: the quasi-static curving of a scenario's bogie over radii and cant
deficiencies, written to a folder (curving.csv, curving.json, curving.png; docs/track.md).

The equilibrium in each constant curve is solved directly (Newton on the reduced model's
generalized forces with the curve's inertial terms and the rates zero,
:func:`bogiesim.models.analysis.curving.quasi_static_curving`), not by time integration. The
scenario gives the parameter set, suspension, creep law and contact model (cones or its
``wheel rail:`` profiles); a multibody scenario is solved with the 2-DOF reduced model of the
same parameter set (its ``multibody:`` block is not used, the result says so).
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from bogiesim.errors import InputError
from bogiesim.models.analysis.curving import curving_columns, quasi_static_curving
from bogiesim.models.io.output_folder import OutputFolder
from bogiesim.models.io.results import versions
from bogiesim.models.io.scenario import Scenario
from bogiesim.models.io.tables import csv_text
from bogiesim.models.io.traction_options import refuse_traction
from bogiesim.models.io.units import KMH
from bogiesim.models.variants.base import scenario_contact

__all__ = ["run_curving", "CURVING_FILES"]

#: the files ``bogiesim curving`` writes (the figure only with figures)
CURVING_FILES = ("curving.csv", "curving.json", "curving.png")


def run_curving(
    scenario: Scenario,
    radii_m,
    deficiencies_mm,
    out_dir,
    *,
    speed_kmh: float | None = None,
    direction: str = "left",
    figures: bool = True,
    force: bool = False,
    progress=None,
    option: str = "output folder",
) -> dict:
    """Solve the quasi-static curving and write it into ``out_dir``; returns the JSON content.

    Parameters
    ----------
    scenario : Scenario
    radii_m : sequence of float
        Curve radii [m] (> 0).
    deficiencies_mm : sequence of float
        Cant deficiencies [mm] (EN 13803; negative: cant excess).
    speed_kmh : float, optional
        Speed [km/h] (default: the scenario's first); where the cant for a deficiency would
        leave 0 ... 180 mm the cant is clipped and the speed follows
        (:func:`bogiesim.models.analysis.curving.curve_cant_and_speed`; each row gives both).
    direction : {"left", "right"}
    """
    refuse_traction(scenario, "the quasi-static curving")
    radii = [float(r) for r in radii_m]
    if not radii or min(radii) <= 0.0 or not all(math.isfinite(r) for r in radii):
        raise InputError("--radii", "", "radii must be positive and finite [m]")
    if direction not in ("left", "right"):
        raise InputError("--direction", "", f"must be left or right, got {direction!r}")
    pset = scenario.load_parameters()
    speed = (speed_kmh if speed_kmh is not None else scenario.speeds[0]) * KMH
    contact = scenario_contact(scenario, pset)
    header = curving_columns(2)
    # the folder first: a refused folder (not empty, locked) costs no computation
    with OutputFolder(out_dir, "curving", force, option) as folder:
        folder.check_names(list(CURVING_FILES if figures else CURVING_FILES[:2]))
        start = time.perf_counter()
        rows = quasi_static_curving(
            pset,
            radii,
            [d * 1e-3 for d in deficiencies_mm],
            speed,
            suspension=scenario.suspension,
            creep_law=scenario.creep_law,
            contact=contact,
            direction=direction,
            progress=progress,
        )
        wall = time.perf_counter() - start
        data = {
            "scenario": scenario.name,
            "parameter_set": pset.name,
            "model": "reduced",
            "suspension": scenario.suspension,
            "creep_law": str(scenario.creep_law),
            "contact": "cones"
            if scenario.wheel_rail is None
            else f"{scenario.wheel_rail.wheel_profile} on {scenario.wheel_rail.rail_profile}",
            "direction": direction,
            "speed_kmh": speed / KMH,
            "method": "root of the reduced model's generalized forces with the curve's "
            "inertial terms, rates zero (quasi-static, no time integration)",
            "multibody_block_used": False,
            "wall_time_s": round(wall, 3),
            "all_converged": all(r["converged"] for r in rows),
            "rows": [
                {
                    k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                    for k, v in r.items()
                }
                for r in rows
            ],
        }
        table = np.array([[float(r[h]) for h in header] for r in rows])
        folder.write_text("curving.csv", csv_text(header, table))
        folder.write_json("curving.json", {**data, "versions": versions()})
        if figures:
            from bogiesim.models.figures.track import curving_figure

            curving_figure(
                folder.save_figure,
                "curving.png",
                rows,
                f"{scenario.name}: quasi-static curving, {direction} curve",
            )
        folder.finish()
    return data


def default_out(scenario: Scenario) -> Path:
    """``results/<scenario>/curving``."""
    return Path("results", scenario.name, "curving")
