"""The creep-curve figure: every creep law's force / (mu N) over creepage, side by side
(``bogiesim creep --sweep``, docs/creep.md)."""

from __future__ import annotations

import math

from bogiesim.models.figures.common import Saver, emit, pyplot

__all__ = ["creep_curve_figure", "fastsim_patch_figure"]

_STYLE = {
    "linear": dict(color="0.5", ls="--", lw=1.0),
    "johnson_vermeulen": dict(color="k", ls="-", lw=1.4),
    "fastsim": dict(color="tab:blue", ls="-", lw=1.4),
    "polach": dict(color="tab:red", ls="-", lw=1.4),
}


def creep_curve_figure(
    save: Saver, name: str, curves: dict, contact, y_max: float = 1.15, labels: dict | None = None
):
    """Left: ``-Tx / (mu N)`` over the longitudinal creepage; right: ``-Ty / (mu N)`` over the
    lateral creepage (the spin held); one line per law.

    Parameters
    ----------
    save : callable
        ``save(name, fig) -> Path`` (:mod:`bogiesim.models.figures.common`).
    name : str
        The file name.
    curves : dict
        law -> ``(longitudinal, lateral)`` creep curves
        (:func:`bogiesim.models.workflows.creep.creep_curves_table`).
    contact : CreepContact
        The contact (for the title).
    y_max : float
        Upper limit of the force axes [-]; Kalker's unsaturated linear law leaves the axes
        there.
    labels : dict, optional
        law -> legend label (default the law's name).
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.0), sharey=True)
    for law, (lon, lat) in curves.items():
        style = _STYLE.get(law, dict(lw=1.2))
        label = (labels or {}).get(law, law)
        axes[0].plot(lon.creepage * 100.0, -lon.fx, label=label, **style)
        axes[1].plot(lat.creepage * 100.0, -lat.fy, label=label, **style)
    axes[0].set_xlabel("longitudinal creepage xi [%]")
    axes[1].set_xlabel("lateral creepage eta [%]")
    axes[0].set_ylabel("creep force / (mu N) [-]  (-Tx, -Ty)")
    for ax in axes:
        ax.set_ylim(0.0, y_max)
        ax.axhline(1.0, color="0.8", lw=0.8, zorder=0)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="lower right")
    spin = next(iter(curves.values()))[1].spin if curves else 0.0
    fig.suptitle(
        f"a = {contact.a * 1e3:.4g} mm, b = {contact.b * 1e3:.4g} mm, "
        f"N = {contact.N / 1e3:.4g} kN, G = {contact.G / 1e9:.4g} GPa, "
        f"nu = {contact.poisson:g}, mu = {contact.mu:g}, v = {contact.v:.4g} m/s, "
        f"spin {spin:g} 1/m (sqrt(ab) = {math.sqrt(contact.a * contact.b) * 1e3:.3g} "
        "mm)",
        fontsize=8,
    )
    fig.tight_layout()
    return emit(save, name, fig)


def fastsim_patch_figure(save: Saver, name: str, patch, contact):
    """FASTSIM's contact patch at one set of creepages: the adhesion and slip areas (node
    colours), the tangential traction on the wheel (arrows) and, right, the traction's
    magnitude against its bound ``mu p_n`` along the centre strip.

    Parameters
    ----------
    save : callable
        ``save(name, fig) -> Path``.
    name : str
        The file name.
    patch : FastsimTraction
        :func:`bogiesim.contact_user.fastsim.fastsim_traction`.
    contact : CreepContact
        The contact and its creepages (for the title).
    """
    import numpy as np

    plt = pyplot()
    fig, (ax, ax2) = plt.subplots(
        1, 2, figsize=(10.5, 4.2), gridspec_kw={"width_ratios": [1.25, 1.0]}
    )
    x_mm, y_mm = patch.x * 1e3, np.broadcast_to(patch.y[:, None] * 1e3, patch.x.shape)
    slip = patch.slip
    ax.scatter(x_mm[~slip], y_mm[~slip], s=6, color="tab:blue", label="adhesion area")
    ax.scatter(x_mm[slip], y_mm[slip], s=6, color="tab:red", label="slip area")
    step = max(1, patch.x.shape[1] // 8)
    px, py = patch.px[:, ::step], patch.py[:, ::step]
    if np.any(px) or np.any(py):  # (no creepage: no arrows to scale)
        ax.quiver(x_mm[:, ::step], y_mm[:, ::step], px, py, color="k", width=0.003, alpha=0.7)
    t = np.linspace(0.0, 2.0 * math.pi, 200)
    ax.plot(contact.a * 1e3 * np.cos(t), contact.b * 1e3 * np.sin(t), color="0.4", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm] (rolling direction, leading edge right)")
    ax.set_ylabel("y [mm]")
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    j = patch.y.size // 2
    mag = np.hypot(patch.px[j], patch.py[j])
    ax2.plot(patch.x[j] * 1e3, mag * 1e-6, color="k", lw=1.2, label="|traction|")
    ax2.plot(
        patch.x[j] * 1e3,
        patch.bound[j] * 1e-6,
        color="tab:red",
        ls="--",
        lw=1.0,
        label="bound mu p_n",
    )
    ax2.set_xlabel("x [mm] along the centre strip")
    ax2.set_ylabel("traction [MPa]")
    ax2.invert_xaxis()  # the leading edge left, as the material enters
    ax2.legend(fontsize=7)
    ax2.grid(alpha=0.3)
    Tx, Ty, Mz = patch.forces
    fig.suptitle(
        f"FASTSIM contact patch: xi = {contact.xi:g}, eta = {contact.eta:g}, "
        f"phi = {contact.phi:g} 1/m; a = {contact.a * 1e3:.3g} mm, b = {contact.b * 1e3:.3g} mm, "
        f"N = {contact.N:.6g} N, mu = {contact.mu:g}\n"
        f"Tx = {Tx:.1f} N, Ty = {Ty:.1f} N, Mz = {Mz:.2f} N m; "
        f"slip area {100.0 * float(np.mean(slip)):.0f} % of the nodes",
        fontsize=9,
    )
    fig.tight_layout()
    return emit(save, name, fig)
