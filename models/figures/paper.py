"""The paper's figures (Svigler & Siegl, section 7), drawn from a scenario's runs.

Convention of the paper: left rail green, right rail blue; front wheelset solid, rear dotted.
matplotlib is imported here only (the Agg backend: files, no screen).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bogiesim.models.figures.common import Saver, emit, pyplot
from bogiesim.models.io.tables import WHEEL_QUANTITIES, WHEELS

__all__ = ["paper_figures"]

SIDE_COLOUR = {"left": "tab:green", "right": "tab:blue"}
WHEELSET_STYLE = {1: "-", 2: ":"}


def _validity_note(ax, traj, clearance, wheelset_x):
    """Shade what lies beyond the flange clearance and mark an early stop."""
    lat = (
        max(np.max(np.abs(traj.y + x * np.sin(traj.psi))) for x in wheelset_x)
        if traj.t.size
        else 0.0
    )
    if traj.status != "ok" or lat > clearance:
        stop = (
            traj.stop_time if traj.stop_time is not None else (traj.t[-1] if traj.t.size else 0.0)
        )
        ax.text(
            0.99,
            0.95,
            f"stopped: {traj.status} at t = {stop:.2f} s"
            if traj.status != "ok"
            else "beyond flange clearance: outside the model",
            transform=ax.transAxes,
            ha="right",
            va="top",
            fontsize=8,
            color="tab:red",
        )


def paper_figures(save: Saver, scenario, pset, trajectories: dict, model: str) -> list[Path]:
    """Draw y(t) (Fig. 4/6), phase trajectories (Fig. 7) and, at the detail speed, creepages,
    creep forces and spin moments per wheel (Fig. 5, 8-11), each handed to ``save``
    (:mod:`bogiesim.models.figures.common`). Returns the files."""
    plt = pyplot()
    files = []
    speeds = sorted(trajectories)
    clearance = pset.wheel_rail.flange_clearance
    title = f"{scenario.name} ({model}, {scenario.suspension})"

    # y(t): one axes per speed, as the paper's Fig. 4 and 6
    fig, axes = plt.subplots(
        len(speeds), 1, figsize=(8, 1.8 * len(speeds) + 0.8), sharex=True, squeeze=False
    )
    for ax, v in zip(axes[:, 0], speeds):
        traj = trajectories[v][0]
        ax.plot(traj.t, traj.y * 1e3, color="k", lw=0.8)
        ax.axhline(clearance * 1e3, color="tab:red", lw=0.6, ls="--")
        ax.axhline(-clearance * 1e3, color="tab:red", lw=0.6, ls="--")
        ax.set_ylabel(f"y [mm]\n{v:g} km/h")
        _validity_note(ax, traj, clearance, pset.bogie.wheelset_x)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    axes[0, 0].set_title(
        f"Lateral displacement of the bogie mass centre: {title}\n"
        "dashed: flange clearance (flange contact is not modelled)",
        fontsize=9,
    )
    fig.tight_layout()
    files.append(emit(save, "y_t.png", fig))

    # phase trajectories dy/dt over y (Fig. 7)
    n = len(speeds)
    cols = min(n, 3)
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.2 * rows), squeeze=False)
    for k, v in enumerate(speeds):
        ax = axes[k // cols, k % cols]
        traj = trajectories[v][0]
        ax.plot(traj.y * 1e3, traj.dy * 1e3, color="k", lw=0.6)
        ax.set_title(f"{v:g} km/h", fontsize=9)
        ax.set_xlabel("y [mm]")
        ax.set_ylabel("dy/dt [mm/s]")
        ax.grid(alpha=0.3)
    for k in range(n, rows * cols):
        axes[k // cols, k % cols].axis("off")
    fig.suptitle(f"Phase trajectories, {scenario.end_time:g} s: {title}", fontsize=9)
    fig.tight_layout()
    files.append(emit(save, "phase.png", fig))

    detail = scenario.outputs.detail_speed
    if detail is not None and detail in trajectories:
        files += _detail_figures(save, trajectories[detail], detail, title, plt)
    if getattr(scenario, "traction", None) is not None:
        files.append(_adhesion_figure(save, scenario, pset, trajectories, title, plt))
    return files


def _adhesion_figure(save, scenario, pset, trajectories, title, plt) -> Path:
    """``adhesion.png``: the adhesion coefficient Tx/N each wheel uses over time, one axes per
    speed, against the friction coefficient (a run with a ``traction:`` block)."""
    speeds = sorted(trajectories)
    nq = len(WHEEL_QUANTITIES)
    k = [q for q, _ in WHEEL_QUANTITIES].index("Tx/N")
    mu = pset.wheel_rail.friction_coefficient
    torques = scenario.traction.torque
    fig, axes = plt.subplots(
        len(speeds), 1, figsize=(8, 1.9 * len(speeds) + 1.0), sharex=True, squeeze=False
    )
    for ax, v in zip(axes[:, 0], speeds):
        traj, wheels = trajectories[v]
        for w, (i, side) in enumerate(WHEELS):
            if wheels.shape[0] == traj.t.size:
                ax.plot(
                    traj.t,
                    wheels[:, w * nq + k],
                    color=SIDE_COLOUR[side],
                    ls=WHEELSET_STYLE[i],
                    lw=0.9,
                    label=f"wheelset {i}, {side} wheel ({torques[i - 1]:g} N m)",
                )
        for sign in (1.0, -1.0):
            ax.axhline(sign * mu, color="tab:red", lw=0.6, ls="--")
        if traj.status != "ok":
            ax.text(
                0.99,
                0.05,
                traj.status,
                transform=ax.transAxes,
                ha="right",
                fontsize=8,
                color="tab:red",
            )
        ax.set_ylabel(f"Tx/N [-]\n{v:g} km/h")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, ncol=2)
    axes[-1, 0].set_xlabel("t [s]")
    axes[0, 0].set_title(
        f"Adhesion used by each wheel, Tx/N: {title}\n"
        f"legend: each wheelset's torque [N m] (times the table's factor); dashed: friction coefficient {mu:g}",
        fontsize=9,
    )
    fig.tight_layout()
    return emit(save, "adhesion.png", fig)


def _detail_figures(save, run, speed_kmh, title, plt):
    traj, wheels = run
    nq = len(WHEEL_QUANTITIES)
    col = {q: i for i, (q, _) in enumerate(WHEEL_QUANTITIES)}

    def series(q, w):
        return wheels[:, w * nq + col[q]]

    def draw(ax, values_of, ylabel):
        for w, (i, side) in enumerate(WHEELS):
            ax.plot(
                traj.t,
                values_of(w),
                color=SIDE_COLOUR[side],
                ls=WHEELSET_STYLE[i],
                lw=0.9,
                label=f"wheelset {i} ({'front' if i == 1 else 'rear'}), {side} rail",
            )
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)

    files = []
    # creepages (Fig. 8)
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    draw(axes[0], lambda w: series("gamma1", w), "gamma1 [-]")
    draw(axes[1], lambda w: series("gamma2", w), "gamma2 [-]")
    draw(axes[2], lambda w: series("gamma6", w), "gamma6 [1/m]")
    axes[0].legend(fontsize=7, ncol=2)
    axes[0].set_title(f"Creepages at {speed_kmh:g} km/h: {title}", fontsize=9)
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    files.append(emit(save, f"creepages_v{speed_kmh:g}kmh.png", fig))

    # creep forces (Fig. 5, 9, 10) and resultant creep force
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    draw(axes[0], lambda w: series("Ty", w) * 1e-3, "Ty [kN]")
    draw(axes[1], lambda w: series("Tx", w) * 1e-3, "Tx [kN]")
    draw(axes[2], lambda w: np.hypot(series("Tx", w), series("Ty", w)) * 1e-3, "|T| [kN]")
    axes[0].legend(fontsize=7, ncol=2)
    axes[0].set_title(
        f"Lateral, longitudinal and resultant creep forces at {speed_kmh:g} km/h: {title}",
        fontsize=9,
    )
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    files.append(emit(save, f"creep_forces_v{speed_kmh:g}kmh.png", fig))

    # spin creep moments (Fig. 11)
    fig, ax = plt.subplots(1, 1, figsize=(8, 3.2))
    draw(ax, lambda w: series("Mz", w), "Mz [N m]")
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(f"Spin creep moments at {speed_kmh:g} km/h: {title}", fontsize=9)
    ax.set_xlabel("t [s]")
    fig.tight_layout()
    files.append(emit(save, f"spin_moments_v{speed_kmh:g}kmh.png", fig))
    return files
