"""Scenario files: which parameter set, model variant and suspension, at which speeds, for how long.

A scenario never repeats parameter values: it names a parameter set and may override single
parameters by key path (``overrides:``). Loading checks every key and value and raises
:class:`bogiesim.models.io.config.InputError` (one line: file, key path, problem).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from bogiesim.contact_user import creep_laws
from bogiesim.models.io.config import (
    InputError,
    build,
    finite,
    in_interval,
    load_yaml,
    one_of,
    positive,
    positive_up_to,
    spec,
)
from bogiesim.models.io.creep_options import FRICTION_KEY, CreepLawSettings
from bogiesim.models.io.multibody_options import MultibodyOptions
from bogiesim.models.io.output_folder import check_plain_name
from bogiesim.models.io.parameters import ParameterSet, load_parameter_set
from bogiesim.models.io.ranges import MAX_SPEED_KMH
from bogiesim.models.io.tables import csv_name
from bogiesim.models.io.track_options import TrackOptions
from bogiesim.models.io.traction_options import TractionOptions
from bogiesim.models.io.wheel_rail_options import WheelRailOptions

__all__ = [
    "Scenario",
    "InitialValues",
    "Integrator",
    "Outputs",
    "load_scenario",
    "MODELS",
    "SPEED_RANGE",
    "END_TIME_RANGE",
    "SAMPLE_PERIOD_RANGE",
    "STEP_RANGE",
    "SUSPENSIONS",
]

MODELS = ("exudyn_2dof", "reduced", "multibody")
SUSPENSIONS = ("free", "suspended")


#: plausible ranges (documented in docs/scenarios.md): speeds [km/h], end time [s],
#: sample period [s], integrator step [s]
SPEED_RANGE = (0.0, MAX_SPEED_KMH)
END_TIME_RANGE = (0.0, 86400.0)  # a day of simulated time
SAMPLE_PERIOD_RANGE = (1e-5, 3600.0)
STEP_RANGE = (1e-6, 1.0)


def _speeds(values):
    if not values:
        return "must not be empty"
    for v in values:
        if not (SPEED_RANGE[0] < v <= SPEED_RANGE[1]):
            return f"speeds must be positive and at most {SPEED_RANGE[1]:g} km/h, got {v:g}"
    names = [csv_name(v) for v in values]
    if len(set(names)) != len(names):
        return "speeds must not repeat"
    return None


def _plain_name(value):
    return check_plain_name(value, "the scenario name")


@dataclass(frozen=True)
class InitialValues:
    """Initial state of the bogie mass centre relative to the centred running position."""

    y: float = spec("y [m]", finite, "lateral displacement")
    psi: float = spec("psi [rad]", finite, "yaw angle")
    dy: float = spec("dy [m/s]", finite, "lateral velocity")
    dpsi: float = spec("dpsi [rad/s]", finite, "yaw rate")


@dataclass(frozen=True)
class Integrator:
    """Time integration settings."""

    step_size: float = spec(
        "step size [s]",
        positive_up_to(STEP_RANGE[1], STEP_RANGE[0]),
        "exudyn_2dof: fixed step of the implicit generalized-alpha solver "
        "(the reduced model's adaptive solver is limited by its tolerances)",
    )
    spectral_radius: float = spec(
        "spectral radius [-]",
        in_interval(0.0, 1.0, low_open=False),
        "exudyn_2dof: numerical damping of generalized-alpha (1 = none)",
    )
    relative_tolerance: float = spec(
        "relative tolerance [-]", in_interval(0.0, 1e-2), "reduced: scipy solve_ivp rtol"
    )
    absolute_tolerance: float = spec(
        "absolute tolerance [-]", positive, "reduced: scipy solve_ivp atol (state in SI units)"
    )
    accuracy: Optional[float] = spec(
        "accuracy [% of y0]",
        positive_up_to(100.0),
        "exudyn_2dof and multibody: the error of y(t) the run must keep; the step size is then "
        "the first step tried and halved until the step-doubling estimate holds "
        "(models/workflows/accuracy.py, docs/performance.md); absent: the fixed step. The reduced "
        "model ignores it, as it ignores the step: its tolerances control its error",
        default=None,
    )


@dataclass(frozen=True)
class Outputs:
    """What a run writes."""

    sample_period: float = spec(
        "sample period [s]",
        positive_up_to(SAMPLE_PERIOD_RANGE[1], SAMPLE_PERIOD_RANGE[0]),
        "time step of the CSV rows",
    )
    detail_speed: Optional[float] = spec(
        "detail speed [km/h]",
        positive_up_to(SPEED_RANGE[1]),
        "speed whose creep quantities are plotted (the paper: 50 km/h)",
        default=None,
    )
    figures: bool = spec("figures", doc="write the PNG figures", default=True)


@dataclass(frozen=True)
class Scenario:
    """One scenario file."""

    name: str = spec(
        "scenario",
        _plain_name,
        "name (a plain name); also the default output folder results/<name>/",
    )
    description: str = spec("description", doc="what the scenario shows")
    parameter_set: str = spec("parameter set", doc="shipped set name or path to a YAML file")
    model: str = spec("model", one_of(MODELS, "model"), "model variant")
    suspension: str = spec(
        "suspension", one_of(SUSPENSIONS, "suspension"), "free (K = 0, B = 0) or suspended"
    )
    creep_law: str = spec(
        "creep law",
        one_of(creep_laws.NAMES, "creep law"),
        "a creep law of the registry: " + ", ".join(creep_laws.NAMES),
    )
    speeds: tuple[float, ...] = spec("speeds [km/h]", _speeds, "forward velocities")
    end_time: float = spec(
        "end time [s]", positive_up_to(END_TIME_RANGE[1]), "simulated time per speed"
    )
    initial: InitialValues = spec("initial values", doc="initial state")
    integrator: Integrator = spec("integrator", doc="time integration")
    outputs: Outputs = spec("outputs", doc="what to write")
    overrides: Optional[dict] = spec("overrides", doc="parameter key path -> value", default=None)
    creep_law_settings: Optional[CreepLawSettings] = spec(
        "creep law settings",
        doc="the creep law's own settings (FASTSIM's grid, Polach's parameter set; docs/creep.md)",
        default=None,
    )
    multibody: Optional[MultibodyOptions] = spec(
        "multibody", doc="multibody model: what is free (docs/multibody.md)", default=None
    )
    wheel_rail: Optional[WheelRailOptions] = spec(
        "wheel rail",
        doc="real wheel and rail profiles instead of the paper's cones (docs/profiles.md)",
        default=None,
    )
    track: Optional[TrackOptions] = spec(
        "track",
        doc="the track's layout (straights, clothoid transitions, curves with cant) "
        "and irregularities (docs/track.md); none: straight perfect track",
        default=None,
    )
    traction: Optional[TractionOptions] = spec(
        "traction",
        doc="a tractive or braking torque on each wheelset's axle, constant or as a table of "
        "time (docs/creep.md); none: free rolling at the prescribed spin",
        default=None,
    )
    file: str = dataclasses.field(
        default="", compare=False, metadata={"key": "_file", "internal": True}
    )

    def validate(self):
        if self.creep_law_settings is not None:
            problem = self.creep_law_settings.check_law(self.creep_law)
            if problem:
                return f"creep law settings.{problem[0]}", problem[1]
        if self.integrator.step_size >= self.end_time:
            return "integrator.step size [s]", "must be smaller than the end time"
        if self.outputs.sample_period > self.end_time:
            return "outputs.sample period [s]", "must not exceed the end time"
        if self.multibody is not None:
            return self.multibody.check_suspension(self.suspension)
        return None

    def with_changes(self, **changes) -> "Scenario":
        """A copy with some fields replaced (command-line options); re-validated. Another
        creep law than the scenario's runs with its default settings (the scenario's
        ``creep law settings:`` belong to its own law)."""
        law = changes.get("creep_law")
        if law is not None and law != self.creep_law:
            changes.setdefault("creep_law_settings", None)
        elif law is not None:
            changes["creep_law"] = self.creep_law  # keep its settings
        new = dataclasses.replace(self, **changes)
        problem = new.validate()
        if problem:
            raise InputError(self.file, problem[0], problem[1])
        if law is not None and law != self.creep_law:
            _select_creep_law(new)
        return new

    @property
    def friction_override(self) -> float | None:
        """The friction coefficient a Polach parameter set of ``creep law settings:`` brings
        (its ``mu0``), unless the scenario overrides the friction itself; else None."""
        if self.creep_law_settings is None or FRICTION_KEY in (self.overrides or {}):
            return None
        return _creep_settings(self)[1]

    def load_parameters(self) -> ParameterSet:
        """The named parameter set with this scenario's overrides applied."""
        base = Path(self.parameter_set)
        if not base.is_absolute() and base.suffix in (".yaml", ".yml") and self.file:
            base = Path(self.file).parent / base
        overrides = dict(self.overrides or {})
        if self.friction_override is not None:
            overrides[FRICTION_KEY] = self.friction_override
        try:
            pset = load_parameter_set(
                base if base.suffix else self.parameter_set, overrides or None, self.file
            )
        except InputError as exc:
            if exc.key_path in (self.overrides or {}):
                raise InputError(self.file, f"overrides.{exc.key_path}", exc.problem) from None
            if not exc.key_path and exc.file in (str(base), str(self.parameter_set)):
                # the parameter set itself: not found, unreadable, not YAML (a file it names,
                # a damper table, reports itself)
                raise InputError(
                    self.file, "parameter set", f"{self.parameter_set!r}: {exc.problem}"
                ) from None
            raise
        clearance = pset.wheel_rail.flange_clearance
        # with profiles, the contact table's range is checked by the variant (it needs the table)
        if self.wheel_rail is None and abs(self.initial.y) >= clearance:
            raise InputError(
                self.file,
                "initial values.y [m]",
                f"{self.initial.y:g} m is beyond the flange clearance "
                f"{clearance:g} m, which the model neglects",
            )
        return pset


def load_scenario(path: str | Path) -> Scenario:
    """Read and check a scenario file; the parameter set is loaded too, to check overrides."""
    data = load_yaml(path)
    if (
        "overrides" in data
        and data["overrides"] is not None
        and not isinstance(data["overrides"], dict)
    ):
        raise InputError(path, "overrides", "must be a mapping of parameter key paths to values")
    scenario = build(Scenario, data, path)
    object.__setattr__(scenario, "file", str(path))
    _select_creep_law(scenario)
    scenario.load_parameters()  # unknown parameter set or override: fail now, before any run
    return scenario


def _creep_settings(scenario: Scenario) -> tuple:
    """``(params, mu0)`` of the scenario's ``creep law settings:`` for its law."""
    settings = scenario.creep_law_settings
    assert settings is not None
    try:
        return settings.params(str(scenario.creep_law))
    except ValueError as exc:  # e.g. kS > kA
        raise InputError(scenario.file, "creep law settings", str(exc)) from None


def _select_creep_law(scenario: Scenario) -> None:
    """Give the scenario's ``creep_law`` its settings
    (:class:`bogiesim.contact_user.creep_laws.Selection`); a plain name without settings."""
    name = str(scenario.creep_law)
    params = None
    if scenario.creep_law_settings is not None:
        params = _creep_settings(scenario)[0]
    law = name if params is None else creep_laws.Selection(name, params)
    object.__setattr__(scenario, "creep_law", law)
