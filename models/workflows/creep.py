"""``bogiesim creep``: one creep law at one contact patch, and the creep curves of every law.

:func:`evaluate_contact` gives the forces of a law of the registry
(:mod:`bogiesim.contact_user.creep_laws`) at one Hertz contact and one set of creepages, with
Kalker's coefficients at the contact's ``a/b`` and Poisson's ratio
(:func:`bogiesim.contact_user.kalker.kalker_coefficients`) and the law's settings;
:func:`run_creep_sweep` writes the creep curves (force / ``mu N`` over creepage, pure
longitudinal and pure lateral creepage, the spin held) of every registered law side by side to a
folder: ``creep_curves.csv``, ``creep_curves.json`` and the figure ``creep_curves.png``.

Conventions: those of the registry (forces on the wheel in the contact frame, opposing the
creepages: ``Tx < 0`` for ``xi > 0``); SI units.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

import numpy as np

from bogiesim.contact_user import creep_laws
from bogiesim.contact_user.creep_curves import creep_curve
from bogiesim.contact_user.kalker import kalker_coefficients, kalker_notes
from bogiesim.models.io.creep_options import CreepLawSettings
from bogiesim.models.io.output_folder import OutputFolder
from bogiesim.models.io.results import versions
from bogiesim.models.io.tables import csv_text
from bogiesim.models.io.units import KMH

__all__ = [
    "CreepContact",
    "PAPER_CONTACT",
    "DEFAULT_FRICTION",
    "DEFAULT_SPEED",
    "SWEEP_MAX_CREEPAGE",
    "SWEEP_POINTS",
    "SWEEP_FILES",
    "law_settings",
    "settings_description",
    "evaluate_contact",
    "sweep_creepages",
    "creep_curves_table",
    "run_creep_sweep",
]

#: the friction coefficient when none is given: the paper's f_RW (sec. 4.3.1) [-]
DEFAULT_FRICTION = 0.4
#: the rolling speed when none is given [m/s]: 50 km/h, the paper's speed for its creep
#: figures (Fig. 8-11, the scenarios' ``detail speed``); only Polach's law uses it (its slip
#: velocity ``w = |v| s_C``, which lowers the friction when ``B > 0``)
DEFAULT_SPEED = 50.0 * KMH
#: the sweep's largest creepage [-]: 2 %, beyond the adhesion maximum of every law at the
#: paper's contact (about 0.3 to 0.7 %) so that the saturated part and Polach's fall show
SWEEP_MAX_CREEPAGE = 0.02
#: creepages in the sweep (uniform from 0)
SWEEP_POINTS = 201
#: the files :func:`run_creep_sweep` writes (the figure only with ``figures=True``)
SWEEP_FILES = ("creep_curves.csv", "creep_curves.json", "creep_curves.png", "fastsim_patch.png")


@dataclass(frozen=True)
class CreepContact:
    """One contact patch and its creepages.

    Attributes
    ----------
    a, b : float
        Hertz semi-axes along and across the rolling direction [m].
    N : float
        Normal force [N].
    G : float
        Combined shear modulus [Pa].
    poisson : float
        Combined Poisson's ratio [-] (for Kalker's coefficients).
    mu : float
        Friction coefficient [-] (Polach: at zero slip velocity, ``mu0``).
    v : float
        Rolling speed [m/s] (Polach's slip velocity).
    xi, eta : float
        Longitudinal and lateral creepage [-].
    phi : float
        Spin creepage [1/m].
    """

    a: float
    b: float
    N: float
    G: float
    poisson: float
    mu: float
    v: float = DEFAULT_SPEED
    xi: float = 0.0
    eta: float = 0.0
    phi: float = 0.0

    @property
    def a_over_b(self) -> float:
        return self.a / self.b

    def coefficients(self) -> tuple[float, float, float, float]:
        """Kalker's ``C11, C22, C23, C33`` [-] at ``a/b`` and ``poisson``."""
        return kalker_coefficients(self.a_over_b, self.poisson)


#: the paper's wheel on rail at the static normal load (docs/creep.md, "Hertz contact
#: ellipse": N = 106 873.5 N, a = 8.5780 mm, b = 5.2546 mm; G = 84 GPa, nu = 0.25 for E =
#: 210 GPa; f_RW = 0.4), at the default speed and zero creepage
PAPER_CONTACT = CreepContact(
    a=8.5780e-3, b=5.2546e-3, N=106_873.5, G=84e9, poisson=0.25, mu=DEFAULT_FRICTION
)


def law_settings(law: str, grid=None, polach_set: str | None = None):
    """The settings vector of ``law`` and the friction coefficient its settings bring.

    Parameters
    ----------
    law : str
        A registered creep law.
    grid : (int, int), optional
        FASTSIM's elements per strip and strips (default the registry's 16 x 16).
    polach_set : str, optional
        A Polach parameter set (``"dry"``, ``"wet"``: Polach 2005, Table 2); default Polach
        1999's model (``kA = kS = A = 1``, ``B = 0``).

    Returns
    -------
    params : numpy.ndarray
        What the law takes as ``params`` (:meth:`bogiesim.contact_user.creep_laws.CreepLaw.
        params`).
    mu0 : float or None
        The Polach set's friction coefficient at zero slip velocity (None otherwise).

    Notes
    -----
    Built by the scenario's ``creep law settings:`` block
    (:class:`bogiesim.models.io.creep_options.CreepLawSettings`), so that the command and the
    scenarios agree on every setting; settings of other laws are ignored here.
    """
    entry = creep_laws.get(law)
    settings = CreepLawSettings(grid=None if grid is None else list(grid), parameter_set=polach_set)
    params, mu0 = settings.params(law)
    return (entry.params() if params is None else entry.params(params)), mu0


def settings_description(law: str, params) -> dict:
    """The law's settings in words and numbers, for output files."""
    p = np.asarray(params, dtype=float)
    if law == "fastsim":
        from bogiesim.contact_user import fastsim as fs  # compiled at import

        bound = {fs.BOUND_PARABOLIC: "parabolic", fs.BOUND_ELLIPTIC: "elliptic"}
        flex = {fs.FLEX_THREE: "three", fs.FLEX_WEIGHTED: "weighted"}
        return {
            "grid [-]": [int(p[fs.P_NX]), int(p[fs.P_NY])],
            "traction bound": bound.get(int(p[fs.P_BOUND]), "?"),
            "flexibility": flex.get(int(p[fs.P_FLEX]), "?"),
        }
    if law == "polach":
        from bogiesim.contact_user import polach as po  # compiled at import

        spin = {po.SPIN_MOMENT_SCALED: "scaled", po.SPIN_MOMENT_ZERO: "zero"}
        return {
            "kA [-]": float(p[po.P_KA]),
            "kS [-]": float(p[po.P_KS]),
            "A [-]": float(p[po.P_A]),
            "B [s/m]": float(p[po.P_B]),
            "spin moment": spin.get(int(p[po.P_SPIN_MOMENT]), "?"),
        }
    return {}


def _law_notes(law: str, speed_given: bool) -> list[str]:
    """What the law assumes (the assumptions live in the laws' modules; named here)."""
    notes = []
    if law == "johnson_vermeulen":
        notes.append(
            "ASSUMPTION: the spin moment is scaled like the force (the project's A8; "
            "Johnson-Vermeulen saturate the force only)"
        )
    if law == "fastsim":
        notes.append(
            "Mz is FASTSIM's own spin moment (not Kalker's f23, f33: 74 % and 84 % "
            "of them at a/b = 1, bogiesim.contact_user.fastsim)"
        )
    if law == "polach":
        notes.append(
            "ASSUMPTION: Polach's method has no spin moment; Mz is Kalker's linear "
            "moment scaled by the law's reduction (bogiesim.contact_user.polach)"
        )
        if not speed_given:
            notes.append(
                f"speed {DEFAULT_SPEED:.4g} m/s (50 km/h, the paper's speed for its "
                "creep figures) for Polach's slip velocity w = |v| s_C: give --speed"
            )
    return notes


def _number(x) -> float:
    """A plain float without a negative zero (JSON)."""
    return float(x) + 0.0


def _kalker_block(contact: CreepContact) -> dict:
    C11, C22, C23, C33 = contact.coefficients()
    ab = contact.a * contact.b
    G = contact.G
    # the creep coefficients of Kalker's linear theory (the paper's eq. 23-24)
    return {
        "a/b [-]": contact.a_over_b,
        "C11 [-]": C11,
        "C22 [-]": C22,
        "C23 [-]": C23,
        "C33 [-]": C33,
        "f11 [N]": G * ab * C11,
        "f22 [N]": G * ab * C22,
        "f23 [N m]": G * ab**1.5 * C23,
        "f33 [N m^2]": G * ab * ab * C33,
    }


def evaluate_contact(
    law: str,
    contact: CreepContact,
    params=None,
    *,
    speed_given: bool = True,
    settings_note: str | None = None,
) -> dict:
    """The forces of one creep law at one contact: what ``bogiesim creep`` prints.

    Parameters
    ----------
    law : str
        A registered creep law.
    contact : CreepContact
        The patch and its creepages.
    params : numpy.ndarray, optional
        The law's settings (:func:`law_settings`; default the registry's).
    speed_given : bool
        False when ``contact.v`` is :data:`DEFAULT_SPEED` by default (a note says so for the
        laws that use the speed).
    settings_note : str, optional
        A line on where the settings came from (e.g. the Polach parameter set).

    Returns
    -------
    dict
        ``{"Tx": [N], "Ty": [N], "Mz": [N m], "law", "contact", "creepage", "kalker",
        "settings", "notes"}``; ``Tx, Ty, Mz`` first, as plain numbers.

    Raises
    ------
    ValueError
        For an unknown law or invalid arguments (the law's own checks).
    """
    entry = creep_laws.get(law)
    p = entry.params(params) if params is not None else entry.params()
    C11, C22, C23, C33 = contact.coefficients()
    Tx, Ty, Mz = entry.forces(
        contact.xi,
        contact.eta,
        contact.phi,
        contact.N,
        contact.a,
        contact.b,
        contact.G,
        C11,
        C22,
        C23,
        C33,
        contact.mu,
        contact.v,
        p,
    )
    cap = contact.mu * contact.N
    notes = list(kalker_notes(contact.poisson)) + _law_notes(law, speed_given)
    if settings_note:
        notes.append(settings_note)
    return {
        "Tx": _number(Tx),
        "Ty": _number(Ty),
        "Mz": _number(Mz),
        "law": law,
        "units": {"Tx": "N", "Ty": "N", "Mz": "N m"},
        "Tx/(mu N) [-]": _number(Tx / cap),
        "Ty/(mu N) [-]": _number(Ty / cap),
        "contact": {
            "a [m]": contact.a,
            "b [m]": contact.b,
            "normal force [N]": contact.N,
            "shear modulus [Pa]": contact.G,
            "poisson [-]": contact.poisson,
            "friction [-]": contact.mu,
            "speed [m/s]": contact.v,
        },
        "creepage": {"xi [-]": contact.xi, "eta [-]": contact.eta, "spin [1/m]": contact.phi},
        "kalker": _kalker_block(contact),
        "settings": settings_description(law, p),
        "reference": entry.reference,
        "notes": notes,
    }


def sweep_creepages(
    max_creepage: float = SWEEP_MAX_CREEPAGE, points: int = SWEEP_POINTS
) -> np.ndarray:
    """The sweep's creepages: ``points`` values uniform from 0 to ``max_creepage`` [-]."""
    return np.linspace(0.0, float(max_creepage), int(points))


def _column(law: str, what: str) -> str:
    return f"{law} {what}"


def creep_curves_table(contact: CreepContact, creepages, params_by_law: dict | None = None):
    """The creep curves of every registered law at ``contact`` (its spin held, the other
    creepage zero).

    Parameters
    ----------
    contact : CreepContact
        The patch; its ``xi, eta`` are not used, ``phi`` is held.
    creepages : array_like
        The swept creepage [-] (``xi`` for the longitudinal curve, ``eta`` for the lateral).
    params_by_law : dict, optional
        law -> settings vector (default the registry's).

    Returns
    -------
    header : list of str
        ``creepage [-]`` and per law ``<law> longitudinal Tx/(mu N) [-]``, ``<law> lateral
        Ty/(mu N) [-]``, ``<law> lateral Mz/(mu N sqrt(ab)) [-]`` (signed: the forces oppose
        the creepage).
    table : numpy.ndarray, shape (len(creepages), len(header))
    curves : dict
        law -> ``(longitudinal, lateral)`` :class:`~bogiesim.contact_user.creep_curves.
        CreepCurve`.
    """
    s = np.asarray(creepages, dtype=float)
    C11, C22, C23, C33 = contact.coefficients()
    kw = dict(
        N=contact.N,
        a=contact.a,
        b=contact.b,
        G=contact.G,
        C11=C11,
        C22=C22,
        C23=C23,
        C33=C33,
        mu=contact.mu,
        v=contact.v,
        spin=contact.phi,
    )
    header = ["creepage [-]"]
    columns = [s]
    curves = {}
    for law in creep_laws.NAMES:
        params = (params_by_law or {}).get(law)
        lon = creep_curve(law, s, "longitudinal", params=params, **kw)
        lat = creep_curve(law, s, "lateral", params=params, **kw)
        curves[law] = (lon, lat)
        header += [
            _column(law, "longitudinal Tx/(mu N) [-]"),
            _column(law, "lateral Ty/(mu N) [-]"),
            _column(law, "lateral Mz/(mu N sqrt(ab)) [-]"),
        ]
        columns += [lon.fx, lat.fy, lat.mz]
    return header, np.column_stack(columns), curves


def _label(law: str, settings: dict) -> str:
    """A legend label: the law and its settings in short."""
    if law == "fastsim" and settings:
        nx, ny = settings["grid [-]"]
        return f"fastsim ({nx} x {ny}, {settings['traction bound']})"
    if law == "polach" and settings:
        return (
            f"polach (kA {settings['kA [-]']:g}, kS {settings['kS [-]']:g}, "
            f"A {settings['A [-]']:g}, B {settings['B [s/m]']:g} s/m)"
        )
    return law


def run_creep_sweep(
    contact: CreepContact,
    out_dir,
    params_by_law: dict | None = None,
    creepages=None,
    *,
    point: dict | None = None,
    force: bool = False,
    figures: bool = True,
    option: str = "output folder",
    notes=(),
) -> dict:
    """Write the creep curves of every law at ``contact``: ``creep_curves.csv`` (the columns of
    :func:`creep_curves_table`), ``creep_curves.json`` (the contact, Kalker's coefficients,
    each law's settings, the maximum of each curve and ``point``, the command's single
    evaluation), ``creep_curves.png`` and ``fastsim_patch.png`` (FASTSIM's traction
    distribution with its adhesion and slip areas at the contact's own creepages); returns the
    JSON content.

    Raises
    ------
    bogiesim.errors.InputError
        The folder cannot be used (not empty without ``force``, ...), before anything is
        computed.
    """
    s = sweep_creepages() if creepages is None else np.asarray(creepages, dtype=float)
    names = list(SWEEP_FILES if figures else SWEEP_FILES[:2])
    with OutputFolder(out_dir, "creep", force, option) as folder:
        folder.check_names(names)
        header, table, curves = creep_curves_table(contact, s, params_by_law)
        maxima = {}
        for law, (lon, lat) in curves.items():
            k, j = int(np.argmax(-lon.fx)), int(np.argmax(-lat.fy))
            maxima[law] = {
                "longitudinal": {"max -Tx/(mu N) [-]": float(-lon.fx[k]), "at xi [-]": float(s[k])},
                "lateral": {"max -Ty/(mu N) [-]": float(-lat.fy[j]), "at eta [-]": float(s[j])},
            }
        params = {
            law: settings_description(
                law, creep_laws.get(law).params((params_by_law or {}).get(law))
            )
            for law in creep_laws.NAMES
        }
        data = {
            "contact": {
                k: v
                for k, v in asdict(replace(contact, xi=0.0, eta=0.0)).items()
                if k not in ("xi", "eta")
            },
            "kalker": _kalker_block(contact),
            "creepage [-]": {"from": float(s[0]), "to": float(s[-1]), "points": int(s.size)},
            "laws": list(creep_laws.NAMES),
            "settings": params,
            "maxima": maxima,
            "notes": list(kalker_notes(contact.poisson)) + list(notes),
        }
        if point is not None:
            data["point"] = point
        folder.write_text("creep_curves.csv", csv_text(header, table + 0.0))  # no "-0"
        folder.write_json("creep_curves.json", {**data, "versions": versions()})
        if figures:
            from bogiesim.contact_user.fastsim import fastsim_traction
            from bogiesim.models.figures.creep import creep_curve_figure, fastsim_patch_figure

            creep_curve_figure(
                folder.save_figure,
                "creep_curves.png",
                curves,
                contact,
                labels={law: _label(law, params[law]) for law in curves},
            )
            C11, C22, C23, C33 = contact.coefficients()
            patch = fastsim_traction(
                contact.xi,
                contact.eta,
                contact.phi,
                contact.N,
                contact.a,
                contact.b,
                contact.G,
                C11,
                C22,
                C23,
                C33,
                contact.mu,
                contact.v,
                creep_laws.get("fastsim").params((params_by_law or {}).get("fastsim")),
            )
            fastsim_patch_figure(folder.save_figure, "fastsim_patch.png", patch, contact)
        folder.finish()
    return data
