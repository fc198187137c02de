"""Cost of a traction torque (issue 14): the force call and a 20 s run with and without the
``traction:`` block.

    python benchmarks/traction.py            # 200 force calls per case, 3 timed runs per row
    python benchmarks/traction.py --quick    # 50 calls, 1 run

The traction path solves each wheelset's spin from its pitch balance at every force call
(models/physics/traction.py), in the compiled kernel on straight track
(models/physics/fast_traction.py) and on the plain Python path. Force calls: ``BogieWheelRail.generalized_forces`` of the paper's bogie at 100 km/h near the
centred state (a slowly moving state, as in a run, so that the warm start works as it does
there). Runs: ``scenarios/traction_wet_rail.yaml`` (Polach wet, 24 kN m) at 100 km/h, 20 s, the
scenario's fixed first step (no accuracy check), by ``registry.get(model).run``, against the same
scenario without the block; and with the torque held from the start (no table: the reduced
model's compiled integrator then runs). Medians after one warm-up; the load average is printed.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import codepath  # noqa: E402

CODE = codepath.setup()

from bogiesim.models.io.parameters import load_parameter_set  # noqa: E402
from bogiesim.models.io.scenario import load_scenario  # noqa: E402
from bogiesim.models.physics.traction import TractionTorque  # noqa: E402
from bogiesim.models.physics.wheel_rail import BogieWheelRail  # noqa: E402
from bogiesim.models.variants import registry  # noqa: E402

SCENARIO = HERE.parent / "scenarios" / "traction_wet_rail.yaml"


def force_call_us(law: str, traction: bool, fast: bool, calls: int) -> float:
    """Mean wall time [us] of one force call of the four wheels."""
    pset = load_parameter_set("paper_locomotive_bogie")
    wr = BogieWheelRail(
        pset,
        100 / 3.6,
        law,
        fast=None if fast else False,
        traction=TractionTorque([20000.0, 20000.0]) if traction else None,
    )
    wr.generalized_forces(0.001, 0.0, 0.0, 0.0)  # warm-up (kernel load, warm start)
    start = time.perf_counter()
    for k in range(calls):
        wr.generalized_forces(0.001 + 1e-7 * k, 1e-7 * k, 0.0, 0.0)
    return (time.perf_counter() - start) / calls * 1e6


def run_s(model: str, traction: bool, repeats: int, constant: bool = False) -> float:
    """Median wall time [s] of the 20 s run (``constant``: the torque held from the start, no
    table)."""
    scenario = load_scenario(SCENARIO)
    integ = dataclasses.replace(scenario.integrator, accuracy=None)
    scenario = dataclasses.replace(scenario, integrator=integ, model=model)
    if not traction:
        scenario = dataclasses.replace(scenario, traction=None)
    elif constant:
        block = dataclasses.replace(scenario.traction, time=None, factor=None)
        scenario = dataclasses.replace(scenario, traction=block)
    pset = scenario.load_parameters()
    variant = registry.get(model)
    times = []
    for k in range(repeats + 1):
        start = time.perf_counter()
        result = variant.run(scenario, pset, 100 / 3.6, scenario.end_time)
        if k:
            times.append(time.perf_counter() - start)
        assert result.trajectory.status == "ok", result.trajectory.message
    return statistics.median(times)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    calls, repeats = (50, 1) if args.quick else (200, 3)
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    print("| law | compiled [us] | compiled, traction [us] | plain [us] | plain, traction [us] |")
    print("|---|---|---|---|---|")
    for law in ("johnson_vermeulen", "polach", "fastsim"):
        t = [force_call_us(law, tr, fast, calls) for fast in (True, False) for tr in (False, True)]
        print(f"| {law} | {t[0]:.1f} | {t[1]:.1f} | {t[2]:.1f} | {t[3]:.1f} |")
    print("| model | 20 s run without the block [s] | with it [s] | ratio |")
    print("|---|---|---|---|")
    for model in ("reduced", "exudyn_2dof"):
        a, b = run_s(model, False, repeats), run_s(model, True, repeats)
        print(f"| {model} | {a:.2f} | {b:.2f} | {b / a:.1f} x |")
        c = run_s(model, True, repeats, constant=True)
        print(f"| {model}, constant torque | {a:.2f} | {c:.2f} | {c / a:.1f} x |")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
