"""``bogiesim bifurcation``: limit cycles over speed (reduced model), written to a folder.

Writes ``bifurcation.json`` (:func:`bogiesim.models.analysis.bifurcation.bifurcation_data`),
``bifurcation_metadata.json`` and ``bifurcation.png`` through the folder contract of
:mod:`bogiesim.models.io.output_folder`.
"""

from __future__ import annotations

from typing import Callable, Sequence

from bogiesim.contact_user import creep_laws
from bogiesim.errors import InputError, suggest
from bogiesim.models.analysis import bifurcation
from bogiesim.models.io.output_folder import OutputFolder
from bogiesim.models.io.results import versions
from bogiesim.models.io.traction_options import refuse_traction
from bogiesim.models.variants import registry

__all__ = ["run_bifurcation"]


def run_bifurcation(
    scenario,
    out_dir,
    amplitudes_m: Sequence[float] | None = None,
    creep_law: str | None = None,
    figures: bool = True,
    progress: Callable[[str], None] | None = None,
    force: bool = True,
    option: str = "output folder",
    ramp: tuple | None = None,
    ramp_model: str = "exudyn_2dof",
) -> dict:
    """Bifurcation diagram of a scenario (reduced model); writes ``bifurcation.json`` and
    ``bifurcation.png`` into ``out_dir`` (None: nothing written).

    Parameters
    ----------
    scenario : bogiesim.models.io.scenario.Scenario
        Parameter set, suspension and (default) creep law.
    amplitudes_m : sequence of float, optional
        Amplitudes of y [m] (default :data:`bifurcation.DEFAULT_AMPLITUDES_MM`).
    creep_law : str, optional
        Instead of the scenario's.
    force : bool
        False: refuse a non-empty ``out_dir`` (InputError) before computing, as ``bogiesim run``.
    ramp : (from, to, step) [km/h], optional
        Also the ramp method (:func:`bogiesim.models.analysis.bifurcation.ramp_critical_speed`)
        on ``ramp_model``: the speed lowered from ``from`` to ``to`` in ``step`` every 10 s.
    """
    refuse_traction(scenario, "the bifurcation analysis")
    if creep_law is not None and creep_law not in creep_laws.NAMES:
        raise InputError(
            "creep law",
            "",
            f"unknown creep law {creep_law!r}; {suggest(creep_law, creep_laws.NAMES, 'choices')}",
        )
    pset = scenario.load_parameters()
    variant = registry.check_scenario(scenario, pset, ramp_model) if ramp else None

    def compute():
        data, branch = bifurcation.bifurcation_data(
            scenario, pset, amplitudes_m, creep_law, progress
        )
        if ramp:
            lo_hi = (ramp[0], ramp[1], ramp[2])
            data["ramp"] = bifurcation.ramp_critical_speed(
                scenario, pset, variant, lo_hi[0], lo_hi[1], lo_hi[2], progress=progress
            )
        return data, branch

    if out_dir is None:
        return compute()[0]
    with OutputFolder(out_dir, "bifurcation", force, option) as folder:
        folder.check_names(
            ["bifurcation.json", "bifurcation_metadata.json"]
            + (["bifurcation.png"] if figures else [])
        )
        data, branch = compute()
        folder.write_json("bifurcation.json", data)
        folder.write_json(
            "bifurcation_metadata.json",
            {
                "scenario_file": scenario.file,
                "wall_time_s": round(branch.stats["wall_time_s"], 3),
                "orbit_integrations": branch.stats["orbit_integrations"],
                "versions": versions(),
            },
        )
        if figures:
            from bogiesim.models.figures import stability as stability_figures

            stability_figures.bifurcation_figure(folder.save_figure, "bifurcation.png", data)
        folder.finish()
    return data
