"""``bogiesim stability``: the linear stability analysis of a scenario, written to a folder.

Writes ``stability.json`` (:func:`bogiesim.models.analysis.stability.stability_data`),
``stability_metadata.json`` (wall time, versions), ``root_locus.png`` and ``damping_ratio.png``
through the folder contract of :mod:`bogiesim.models.io.output_folder`.
"""

from __future__ import annotations

import time
from typing import Callable, Sequence

from bogiesim.models.analysis import stability
from bogiesim.models.io.output_folder import OutputFolder
from bogiesim.models.io.parameters import ParameterSet
from bogiesim.models.io.results import versions
from bogiesim.models.io.traction_options import refuse_traction
from bogiesim.models.variants import registry

__all__ = ["run_stability"]


def run_stability(
    scenario,
    out_dir,
    model: str | None = None,
    speeds_kmh: Sequence[float] | None = None,
    figures: bool = True,
    progress: Callable[[str], None] | None = None,
    pset: ParameterSet | None = None,
    creep_law: str = "linear",
    force: bool = True,
    option: str = "output folder",
) -> dict:
    """Linear stability analysis of a scenario; writes ``stability.json`` and the figures.

    Parameters
    ----------
    scenario : bogiesim.models.io.scenario.Scenario
        Gives the parameter set (with overrides) and the suspension.
    out_dir : path-like or None
        Folder for the results; None writes nothing.
    model : str, optional
        A variant of the registry instead of the scenario's.
    speeds_kmh : sequence of float, optional
        Increasing speed grid [km/h]; default
        :data:`bogiesim.models.analysis.stability.DEFAULT_SPEEDS_KMH`.
    pset : ParameterSet, optional
        Use this parameter set instead of the scenario's (parameter studies).
    creep_law : str
        Law to linearize (default Kalker's linear law; "scenario": the scenario's law).
    force : bool
        False: refuse a non-empty ``out_dir`` (InputError) before computing, as ``bogiesim run``.

    Returns
    -------
    dict
        The content of ``stability.json``.
    """
    refuse_traction(scenario, "the linear stability analysis")
    pset = pset if pset is not None else scenario.load_parameters()
    variant = registry.check_scenario(scenario, pset, model)
    stability.check_creep_law(creep_law, scenario)  # before the folder is touched
    if out_dir is None:
        return stability.stability_data(scenario, pset, variant, speeds_kmh, creep_law, progress)[0]
    with OutputFolder(out_dir, "stability", force, option) as folder:
        folder.check_names(
            ["stability.json", "stability_metadata.json"]
            + (["root_locus.png", "damping_ratio.png"] if figures else [])
        )
        start = time.perf_counter()
        data, result = stability.stability_data(
            scenario, pset, variant, speeds_kmh, creep_law, progress
        )
        wall = time.perf_counter() - start
        folder.write_json("stability.json", data)
        folder.write_json(
            "stability_metadata.json",
            {"scenario_file": scenario.file, "wall_time_s": round(wall, 3), "versions": versions()},
        )
        if figures:
            from bogiesim.models.figures import stability as stability_figures

            files = stability_figures.linear_figures(folder.save_figure, result, data)
            if progress:
                progress("figures: " + ", ".join(f.name for f in files))
        folder.finish()
    return data
