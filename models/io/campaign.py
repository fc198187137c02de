"""Campaign files: a base scenario, the parameters to vary, the design of points, what to compute.

A campaign repeats one computation over many parameter points (issue 15). The smallest file::

    base scenario: scenarios/paper_suspended_bogie.yaml
    vary:
      yaw damper scale [-]: [0.5, 1.0, 1.5]
    compute: linear critical speed

Keys (paths relative to the campaign file):

``base scenario``
    A scenario file; every point starts from it.
``vary``
    Parameter -> values. A parameter is a scalar key path of the scenario's parameter set
    (``bogie.mass [kg]``), one entry of a vector of numbers (``primary suspension.stiffness
    [N/m][0]``), an alias or derived factor of ``bogiesim sweep`` (:data:`ALIASES`,
    :data:`DERIVED_KEYS`), a scenario key (``initial values.y [m]``, ``creep law``,
    ``end time [s]``, ...) or ``speed [km/h]``. Values are a list, a range ``"FROM:TO:STEP"``
    (as ``bogiesim sweep --values``), ``{from: , to: , step: }``, ``{from: , to: , points: }``
    (evenly spaced, ends included) or, for a Latin hypercube only, an interval ``{from: , to: }``.
``design``
    ``grid`` (the default: every combination; the first parameter varies slowest) or
    ``{latin hypercube: {points: N, seed: S}}``: N space-filling points (McKay, Beckman &
    Conover 1979, doi:10.1080/00401706.1979.10489755; ``scipy.stats.qmc.LatinHypercube``), the
    unit sample ``u`` mapped to ``from + u (to - from)`` on an interval and to level
    ``floor(u n)`` of a list of ``n`` values.
``compute``
    ``time run`` (the scenario's runs and their summary quantities, one row per speed),
    ``linear critical speed`` or ``nonlinear critical speed`` (the reduced model's Hopf point and
    limit cycles), either as a name or as ``{name: {options}}`` (:data:`COMPUTE_OPTIONS`).

``time run`` varies the speed as a grid axis of its own, last, with the scenario's speeds unless
``speed [km/h]`` is varied; the critical-speed computations search their own speed grid (option
``speeds [km/h]``), so they refuse a varied speed. Everything is checked on loading; bad input
raises :class:`bogiesim.errors.InputError` (one line: file, key, problem). This module only reads
and designs; :mod:`bogiesim.models.workflows.campaign` runs the points.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import re
import types
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bogiesim.contact_user.creep_laws import NAMES as CREEP_LAWS
from bogiesim.errors import InputError, suggest
from bogiesim.models.io import ranges
from bogiesim.models.io.config import build, load_yaml
from bogiesim.models.io.parameters import ParameterSet
from bogiesim.models.io.scenario import MODELS, Scenario, load_scenario

__all__ = [
    "Campaign",
    "VariedParameter",
    "Design",
    "Compute",
    "load_campaign",
    "one_parameter_campaign",
    "parse_values",
    "grid_points",
    "latin_hypercube_points",
    "point_scenario",
    "parameter_key_paths",
    "scenario_key_paths",
    "COMPUTES",
    "COMPUTE_OPTIONS",
    "QUANTITIES",
    "DERIVED_KEYS",
    "ALIASES",
    "SPEED_KEY",
    "DESIGNS",
    "MAX_VALUES",
    "MAX_POINTS",
]

SPEED_KEY = "speed [km/h]"
DESIGNS = ("grid", "latin hypercube")
TOP_KEYS = ("base scenario", "vary", "design", "compute", "description")
MAX_VALUES = ranges.MAX_VALUES  #: values per parameter (as ``bogiesim sweep --values``)
MAX_POINTS = 100_000  #: points per design: a guard against a typing slip in a grid

#: the derived (scaling) factors of ``bogiesim sweep``. The list lives in
#: :data:`bogiesim.models.analysis.sweep.DERIVED`, a layer above this one (imports point down),
#: so it is repeated here; tests/unit/models/io/test_campaign.py checks that the two agree.
DERIVED_KEYS = (
    "yaw damper scale [-]",
    "secondary lateral stiffness scale [-]",
    "secondary longitudinal stiffness scale [-]",
    "lateral damper scale [-]",
    "yaw damper series stiffness [N/m]",
)

#: short names of ``bogiesim sweep`` (:data:`bogiesim.models.analysis.sweep.ALIASES`, repeated for
#: the same reason)
ALIASES = {
    "conicity": "wheel rail.cone slope tan(lambda) [-]",
    "friction": "wheel rail.friction coefficient [-]",
}

#: scenario keys that cannot be varied: what names the run, the speed list (vary
#: ``speed [km/h]`` instead), the overrides block (vary the parameter's key path instead)
_FIXED_SCENARIO_KEYS = ("scenario", "description", "speeds [km/h]", "overrides")

COMPUTES = ("time run", "linear critical speed", "nonlinear critical speed")

#: options of each computation (all optional; None: the library's default, see the adapter in
#: :mod:`bogiesim.models.workflows.campaign`)
COMPUTE_OPTIONS = {
    "time run": ("model", "quantities"),
    "linear critical speed": ("model", "creep law", "speeds [km/h]"),
    "nonlinear critical speed": ("speeds [km/h]", "amplitudes [mm]"),
}

#: result columns of each computation: name -> type ("float", "str", "bool")
QUANTITIES = {
    "time run": {
        "run_status": "str",  # the run's end: ok, flange, solver, ...
        "stable": "bool",  # decaying and ended ok
        "amplitude_ratio [-]": "float",  # last-10-s amplitude over the initial y
        "wavelength [m]": "float",  # dominant kinematic wavelength
        "max_wheelset_lateral [m]": "float",
        "flange_contact": "bool",
        "simulated_time [s]": "float",
    },
    "linear critical speed": {
        "critical_speed [km/h]": "float",
        "critical_mode": "str",
        "critical_frequency [Hz]": "float",
        "critical_wavelength [m]": "float",
        "unstable_at_range_start": "bool",
    },
    "nonlinear critical speed": {
        "hopf_speed [km/h]": "float",
        "hopf_character": "str",
        "lowest_limit_cycle_speed [km/h]": "float",
    },
}


@dataclass(frozen=True)
class VariedParameter:
    """One varied parameter.

    Attributes
    ----------
    key : str
        As written in the campaign file; the column name of the results table.
    kind : str
        ``"parameter set"`` (a key path, overridden), ``"derived"`` (a factor of ``bogiesim
        sweep``), ``"scenario"`` (a scenario key) or ``"speed"``.
    path : str
        The canonical key path (alias resolved, blanks around '.' removed): two keys with the same
        path are the same parameter.
    value_type : str
        ``"float"``, ``"int"``, ``"str"`` or ``"bool"``.
    levels : tuple or None
        Discrete values (a list or a stepped range); None for an interval.
    interval : tuple of float or None
        ``(from, to)`` of a continuous range (Latin hypercube only).
    implicit : bool
        True for the speed axis a time run adds from the scenario's speeds.
    """

    key: str
    kind: str
    path: str
    value_type: str
    levels: tuple | None = None
    interval: tuple | None = None
    implicit: bool = False


@dataclass(frozen=True)
class Design:
    """How the points are chosen: ``grid``, or ``latin hypercube`` with ``points`` and ``seed``."""

    kind: str
    points: int | None = None
    seed: int | None = None


@dataclass(frozen=True)
class Compute:
    """What is computed per point and its options (None: the library's default).

    Attributes
    ----------
    name : str
        One of :data:`COMPUTES`.
    model : str or None
        Model variant (default: the scenario's).
    creep_law : str or None
        Linear critical speed: the law linearized (a name of the creep-law registry
        :data:`bogiesim.contact_user.creep_laws.NAMES` or ``scenario``; default ``linear``, as
        ``bogiesim stability``).
    speeds_kmh : tuple of float or None
        Critical speeds: the increasing speed grid [km/h] searched.
    amplitudes_m : tuple of float or None
        Nonlinear critical speed: amplitudes of the bogie's y [m] of the limit-cycle branch.
    quantities : tuple of str
        The result columns (time run: a chosen subset).
    """

    name: str
    model: str | None = None
    creep_law: str | None = None
    speeds_kmh: tuple | None = None
    amplitudes_m: tuple | None = None
    quantities: tuple = ()


@dataclass(frozen=True)
class Campaign:
    """A loaded and checked campaign file with its design expanded.

    Attributes
    ----------
    file : str
        The campaign file.
    sha256 : str
        Identity of the campaign: hash of the campaign file, the base scenario file, its parameter
        set file and the expanded points (a journal of another identity is refused).
    base : Scenario
        The base scenario.
    parameters : tuple of VariedParameter
        In the file's order; a time run's implicit speed axis last.
    design : Design
    compute : Compute
    points : tuple of dict
        ``{key: value}`` per point, in the design's order.
    description : str
    """

    file: str
    sha256: str
    base: Scenario
    parameters: tuple
    design: Design
    compute: Compute
    points: tuple
    description: str = ""

    @property
    def parameter_keys(self) -> tuple:
        """The parameters' keys: the first columns of the results table."""
        return tuple(p.key for p in self.parameters)

    def group_of(self, point: dict) -> tuple:
        """Values of the non-speed parameters: points of one group share one model build."""
        return tuple(point[p.key] for p in self.parameters if p.kind != "speed")

    def speed_of(self, point: dict) -> float | None:
        """The point's speed [km/h] (time run), or None."""
        for p in self.parameters:
            if p.kind == "speed":
                return float(point[p.key])
        return None


# -- key paths -------------------------------------------------------------------------------------


def _split_path(path: str) -> list:
    """Split a key path on '.' outside brackets (``a.b [m/s^2]``), blanks stripped."""
    parts, depth, cur = [], 0, ""
    for ch in str(path):
        if ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
        if ch == "." and depth == 0:
            parts.append(cur.strip())
            cur = ""
        else:
            cur += ch
    parts.append(cur.strip())
    return parts


def _canonical(path: str) -> str:
    return ".".join(_split_path(path))


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def parameter_key_paths(data: Any, prefix: str = "") -> tuple:
    """Addressable numbers of a parameter-set mapping (its YAML data).

    Returns
    -------
    scalars : list of str
        Key paths of the scalar numbers (``210.0e9`` too, which YAML 1.1 reads as text) and of
        the entries of 1-D number lists (``key[i]``), the forms
        :func:`bogiesim.models.io.parameters.apply_overrides` accepts.
    vectors : dict
        Key path of each 1-D number list -> its length (not addressable as a whole).
    """
    scalars: list = []
    vectors: dict = {}

    def walk(node, path):
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, f"{path}.{k}" if path else str(k))
        elif isinstance(node, list) and node:
            if all(isinstance(v, dict) for v in node):
                for i, v in enumerate(node):
                    walk(v, f"{path}[{i}]")
            elif all(_number(v) is not None for v in node):
                vectors[path] = len(node)
                scalars.extend(f"{path}[{i}]" for i in range(len(node)))
        elif _number(node) is not None:
            scalars.append(path)

    walk(data, prefix)
    return scalars, vectors


def _unwrap(tp):
    """``Optional[X]`` -> ``X``."""
    if typing.get_origin(tp) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return args[0]
    return tp


def scenario_key_paths(cls=Scenario, prefix: str = "") -> dict:
    """Variable scenario keys -> value type (``"float"``, ``"int"``, ``"str"``, ``"bool"``)."""
    out: dict = {}
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        if f.metadata.get("internal"):
            continue
        key = f.metadata["key"]
        path = f"{prefix}.{key}" if prefix else key
        if path in _FIXED_SCENARIO_KEYS:
            continue
        tp = _unwrap(hints[f.name])
        if dataclasses.is_dataclass(tp):
            out.update(scenario_key_paths(tp, path))
        elif tp in (float, int, str, bool):
            out[path] = tp.__name__
    return out


# -- values ----------------------------------------------------------------------------------------

_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


def _number(v):
    """A YAML number, or text that YAML 1.1 leaves unread (``210.0e9``); else None."""
    if _is_number(v):
        return float(v)
    if isinstance(v, str) and _NUMBER.fullmatch(v.strip()):
        return float(v)
    return None


def _stepped(lo: float, hi: float, step: float) -> tuple:
    """FROM, FROM + STEP, ... <= TO, as :func:`bogiesim.models.io.ranges.parse_values` reads
    ``"FROM:TO:STEP"`` (the same rounding: the count tolerates 1e-9 of a step; each value
    rounded to 12 decimals so that 0.1 steps print as 0.3 and not 0.30000000000000004)."""
    n = int(math.floor((hi - lo) / step + 1e-9)) + 1
    return tuple(float(round(lo + k * step, 12)) for k in range(n))


def parse_values(spec: Any, file: str, key: str, value_type: str = "float"):
    """One ``vary`` entry -> ``(levels, interval)``.

    Parameters
    ----------
    spec : list, str or dict
        ``[a, b, ...]``, ``"FROM:TO:STEP"``, ``{from, to, step}``, ``{from, to, points}`` or
        ``{from, to}`` (an interval).
    file, key : str
        For error messages (key: ``vary.<parameter>``).
    value_type : str
        ``"float"``, ``"int"``, ``"str"`` or ``"bool"``: lists of text or true/false are allowed
        for text and true/false scenario keys, ranges only for numbers.

    Returns
    -------
    levels : tuple or None
    interval : tuple of float or None

    Raises
    ------
    InputError
        Not a list or range, an empty list or range, a value of the wrong type, non-finite or
        repeated values, more than :data:`MAX_VALUES` values.
    """
    numeric = value_type in ("float", "int")
    if isinstance(spec, list):
        if not spec:
            raise InputError(file, key, "empty list: give at least one value")
        if numeric:
            values = []
            for i, v in enumerate(spec):
                x = _number(v)
                if x is None or not math.isfinite(x):
                    raise InputError(file, f"{key}[{i}]", f"must be a finite number, got {v!r}")
                if value_type == "int":
                    if x != int(x):
                        raise InputError(file, f"{key}[{i}]", f"must be an integer, got {v!r}")
                    x = int(x)
                values.append(x)
        else:
            want, word = (str, "text") if value_type == "str" else (bool, "true or false")
            for i, v in enumerate(spec):
                if not isinstance(v, want):
                    raise InputError(file, f"{key}[{i}]", f"must be {word}, got {v!r}")
            values = list(spec)
        return _levels(tuple(values), file, key), None
    if not numeric:
        raise InputError(
            file, key, f"must be a list of values (a {value_type} key has no ranges), got {spec!r}"
        )
    if isinstance(spec, str):  # "FROM:TO:STEP" (or "a,b,c"), read as `bogiesim sweep --values`
        try:
            read = ranges.parse_values(spec, file)
        except InputError as exc:
            raise InputError(file, key, exc.problem) from None
        if value_type == "int":
            if any(v != int(v) for v in read):
                raise InputError(file, key, "an integer key needs integer values")
            read = tuple(int(v) for v in read)
        return read, None
    if isinstance(spec, dict):
        allowed = ("from", "to", "step", "points")
        for k in spec:
            if k not in allowed:
                raise InputError(
                    file, f"{key}.{k}", f"unknown key; {suggest(k, allowed, 'allowed keys')}"
                )
        for k in ("from", "to"):
            if k not in spec:
                raise InputError(file, f"{key}.{k}", "missing key")
        if "step" in spec and "points" in spec:
            raise InputError(file, key, "give 'step' or 'points', not both")
        given: dict = {}
        for k in spec:
            x = _number(spec[k])
            if x is None or not math.isfinite(x):
                raise InputError(file, f"{key}.{k}", f"must be a finite number, got {spec[k]!r}")
            given[k] = x
        points = given.get("points")
        if points is not None and (points != int(points) or points < 1):
            raise InputError(
                file, f"{key}.points", f"must be a positive integer, got {spec['points']!r}"
            )
        return _range(
            given["from"],
            given["to"],
            step=given.get("step"),
            points=None if points is None else int(points),
            file=file,
            key=key,
            value_type=value_type,
        )
    raise InputError(
        file,
        key,
        f"must be a list, FROM:TO:STEP or a mapping with 'from' and "
        f"'to', got {spec!r} (a single value belongs in the base scenario)",
    )


def _range(lo, hi, step, points, file, key, value_type):
    if step is None and points is None:  # an interval
        if not hi > lo:
            raise InputError(file, key, f"empty range: 'to' ({hi:g}) must be above 'from' ({lo:g})")
        return None, (float(lo), float(hi))
    if points is not None:
        if points == 1:
            values: tuple = (float(lo),) if hi == lo else ()
            if not values:
                raise InputError(file, f"{key}.points", "one point needs 'from' equal to 'to'")
        else:
            if not hi > lo:
                raise InputError(
                    file, key, f"empty range: 'to' ({hi:g}) must be above 'from' ({lo:g})"
                )
            values = tuple(
                float(round(lo + (hi - lo) * k / (points - 1), 12)) for k in range(points)
            )
    else:
        if not step > 0:
            raise InputError(file, key, f"empty range: the step must be positive, got {step:g}")
        if hi < lo:
            raise InputError(file, key, f"empty range: 'to' ({hi:g}) is below 'from' ({lo:g})")
        if (hi - lo) / step + 1 > MAX_VALUES:
            raise InputError(
                file, key, f"{int((hi - lo) / step) + 1} values are too many (at most {MAX_VALUES})"
            )
        values = _stepped(lo, hi, step)
    if value_type == "int":
        if any(v != int(v) for v in values):
            raise InputError(file, key, "an integer key needs integer values")
        values = tuple(int(v) for v in values)
    return _levels(values, file, key), None


def _levels(values: tuple, file, key) -> tuple:
    if len(values) > MAX_VALUES:
        raise InputError(file, key, f"{len(values)} values are too many (at most {MAX_VALUES})")
    if len(set(values)) != len(values):
        repeated = sorted({repr(v) for v in values if values.count(v) > 1})
        raise InputError(file, key, f"values must not repeat ({', '.join(repeated)})")
    return values


# -- designs ---------------------------------------------------------------------------------------


def grid_points(parameters) -> list:
    """Every combination of the parameters' levels; the first parameter varies slowest.

    Parameters
    ----------
    parameters : sequence of VariedParameter
        All with ``levels``.

    Returns
    -------
    list of dict
        ``{key: value}`` per point (``itertools.product`` order).
    """
    keys = [p.key for p in parameters]
    combos = itertools.product(*(p.levels for p in parameters))
    return [dict(zip(keys, combo, strict=True)) for combo in combos]


def latin_hypercube_points(parameters, points: int, seed: int) -> list:
    """``points`` Latin-hypercube points over the parameters (McKay et al. 1979).

    ``scipy.stats.qmc.LatinHypercube(d, rng=seed)`` draws ``u`` in [0, 1)^d with exactly one
    sample in each of the ``points`` equal slices of every axis. An interval maps ``u`` to
    ``from + u (to - from)`` (``qmc.scale``); a list of ``n`` levels to level ``floor(u n)``, so
    that every level gets ``points / n`` samples, give or take one.

    Returns
    -------
    list of dict
        ``{key: value}`` per point, in the order drawn.
    """
    from scipy.stats import qmc

    sample = qmc.LatinHypercube(d=len(parameters), rng=seed).random(points)
    out = []
    for row in sample:
        point = {}
        for p, u in zip(parameters, row, strict=True):
            if p.levels is None:
                lo, hi = p.interval
                point[p.key] = float(lo + float(u) * (hi - lo))
            else:
                point[p.key] = p.levels[
                    min(int(math.floor(float(u) * len(p.levels))), len(p.levels) - 1)
                ]
        out.append(point)
    return out


# -- loading ---------------------------------------------------------------------------------------


def _resolve_key(key: str, pset_data: dict, scenario_keys: dict, file: str, compute: str):
    """A ``vary`` key -> (kind, canonical path, value type)."""
    where = f"vary.{key}"
    text = str(key).strip()
    if text == SPEED_KEY:
        if compute != "time run":
            raise InputError(
                file,
                where,
                f"{compute} searches the speed itself: give its grid "
                "as the compute option 'speeds [km/h]' instead of varying it",
            )
        return "speed", SPEED_KEY, "float"
    if text in ALIASES:
        return "parameter set", ALIASES[text], "float"
    if text in DERIVED_KEYS:
        return "derived", text, "float"
    path = _canonical(text)
    scalars, vectors = parameter_key_paths(pset_data)
    if path in scalars:
        return "parameter set", path, "float"
    if path in scenario_keys:
        return "scenario", path, scenario_keys[path]
    if path == "speeds [km/h]":
        raise InputError(file, where, f"vary the speed as {SPEED_KEY!r} (one value per point)")
    if path in vectors:
        raise InputError(
            file,
            where,
            f"names a vector of {vectors[path]} numbers; vary one entry, e.g. '{path}[0]'",
        )
    if path in _FIXED_SCENARIO_KEYS:
        raise InputError(file, where, "this scenario key cannot be varied")
    options = [SPEED_KEY, *DERIVED_KEYS, *ALIASES, *scalars, *scenario_keys]
    raise InputError(file, where, f"unknown parameter; {suggest(text, options, 'parameters')}")


def _load_design(data, file) -> Design:
    if data is None or data == "grid":
        return Design("grid")
    if isinstance(data, str):
        raise InputError(
            file, "design", f"unknown design {data!r}; {suggest(data, DESIGNS, 'choices')}"
        )
    if not isinstance(data, dict) or len(data) != 1:
        raise InputError(
            file, "design", "must be 'grid' or a mapping {latin hypercube: {points: N, seed: S}}"
        )
    ((name, opts),) = data.items()
    if name == "grid" and not opts:
        return Design("grid")
    if name != "latin hypercube":
        raise InputError(
            file, "design", f"unknown design {name!r}; {suggest(name, DESIGNS, 'choices')}"
        )
    where = "design.latin hypercube"
    if not isinstance(opts, dict):
        raise InputError(file, where, "must be a mapping with 'points' and 'seed'")
    for k in opts:
        if k not in ("points", "seed"):
            raise InputError(
                file,
                f"{where}.{k}",
                f"unknown key; {suggest(k, ('points', 'seed'), 'allowed keys')}",
            )
    for k in ("points", "seed"):
        if k not in opts:
            raise InputError(
                file,
                f"{where}.{k}",
                "missing key (a Latin hypercube needs the "
                "number of points and a seed, so that it can be drawn again)",
            )
        if not isinstance(opts[k], int) or isinstance(opts[k], bool):
            raise InputError(file, f"{where}.{k}", f"must be an integer, got {opts[k]!r}")
    if opts["points"] < 1:
        raise InputError(
            file, f"{where}.points", f"a design with {opts['points']} points: give at least one"
        )
    if opts["points"] > MAX_POINTS:
        raise InputError(
            file, f"{where}.points", f"{opts['points']} points are too many (at most {MAX_POINTS})"
        )
    if opts["seed"] < 0:
        raise InputError(file, f"{where}.seed", f"must be non-negative, got {opts['seed']}")
    return Design("latin hypercube", opts["points"], opts["seed"])


def _increasing(values) -> bool:
    return all(b > a for a, b in zip(values[:-1], values[1:], strict=True))


def _load_compute(data, file) -> Compute:
    opts: Any
    if isinstance(data, str):
        name, opts = data, {}
    elif isinstance(data, dict) and len(data) == 1:
        ((name, opts),) = data.items()
        opts = {} if opts is None else opts
    else:
        raise InputError(
            file,
            "compute",
            f"must be one of {', '.join(map(repr, COMPUTES))}, or a mapping {{name: {{options}}}}",
        )
    if name not in COMPUTES:
        raise InputError(
            file, "compute", f"unknown computation {name!r}; {suggest(name, COMPUTES, 'choices')}"
        )
    where = f"compute.{name}"
    if not isinstance(opts, dict):
        raise InputError(file, where, "options must be a mapping")
    allowed = COMPUTE_OPTIONS[name]
    for k in opts:
        if k not in allowed:
            raise InputError(
                file, f"{where}.{k}", f"unknown option; {suggest(k, allowed, 'options')}"
            )
    model = opts.get("model")
    if model is not None and model not in MODELS:
        raise InputError(
            file, f"{where}.model", f"unknown model {model!r}; {suggest(model, MODELS, 'choices')}"
        )
    creep = opts.get("creep law")
    laws = CREEP_LAWS + ("scenario",)
    if creep is not None and creep not in laws:
        raise InputError(
            file,
            f"{where}.creep law",
            f"unknown creep law {creep!r}; {suggest(creep, laws, 'choices')}",
        )
    speeds = None
    if opts.get("speeds [km/h]") is not None:
        levels, interval = parse_values(opts["speeds [km/h]"], file, f"{where}.speeds [km/h]")
        if levels is None:
            raise InputError(
                file,
                f"{where}.speeds [km/h]",
                "needs a step or points: a grid of speeds, not an interval",
            )
        if (
            len(levels) < 2
            or not _increasing(levels)
            or levels[0] <= 0
            or levels[-1] > ranges.MAX_SPEED_KMH
        ):
            raise InputError(
                file,
                f"{where}.speeds [km/h]",
                f"must be at least two increasing speeds in (0, {ranges.MAX_SPEED_KMH:g}] km/h",
            )
        speeds = levels
    amplitudes = None
    if opts.get("amplitudes [mm]") is not None:
        levels, _ = parse_values(opts["amplitudes [mm]"], file, f"{where}.amplitudes [mm]")
        if levels is None or not _increasing(levels) or levels[0] <= 0:
            raise InputError(
                file, f"{where}.amplitudes [mm]", "must be positive, increasing amplitudes"
            )
        amplitudes = tuple(a * 1e-3 for a in levels)  # [mm] -> [m]
    columns = tuple(QUANTITIES[name])
    if opts.get("quantities") is not None:
        chosen = opts["quantities"]
        if not isinstance(chosen, list) or not chosen:
            raise InputError(file, f"{where}.quantities", "must be a non-empty list")
        for q in chosen:
            if q not in columns:
                raise InputError(
                    file,
                    f"{where}.quantities",
                    f"unknown quantity {q!r}; {suggest(q, columns, 'quantities')}",
                )
        columns = tuple(q for q in columns if q in chosen)
    return Compute(name, model, creep, speeds, amplitudes, columns)


def _hash(campaign_file: Path, base: Scenario, pset: ParameterSet, compute: Compute, points) -> str:
    h = hashlib.sha256()
    files = [
        ("campaign", campaign_file),
        ("scenario", Path(base.file)),
        ("parameter set", Path(pset.file)),
    ]
    files += [("damper table", Path(t.source_file)) for _, t in sorted(pset.damper_tables.items())]
    for label, path in files:
        h.update(f"\0{label}\0".encode())
        h.update(path.read_bytes())
    h.update(b"\0design\0")
    h.update(
        json.dumps(
            {"compute": dataclasses.asdict(compute), "points": list(points)}, sort_keys=True
        ).encode()
    )
    return h.hexdigest()


def load_campaign(path: str | Path) -> Campaign:
    """Read and check a campaign file; expand its design.

    Raises
    ------
    InputError
        One line (file, key, problem): an unknown key, base scenario, parameter (with "Best
        matches are ..."), design or computation; a parameter varied twice; an empty list or
        range; a value the scenario or parameter set rejects; a design with zero points or more
        than :data:`MAX_POINTS`.
    """
    path = Path(path)
    file = str(path)
    data = load_yaml(path)
    for k in data:
        if k not in TOP_KEYS:
            raise InputError(file, str(k), f"unknown key; {suggest(k, TOP_KEYS, 'allowed keys')}")
    for k in ("base scenario", "vary", "compute"):
        if k not in data or data[k] is None:
            raise InputError(file, k, "missing key")
    if not isinstance(data["base scenario"], str):
        raise InputError(file, "base scenario", "must be a path to a scenario file")
    base_path = Path(data["base scenario"])
    if not base_path.is_absolute():
        base_path = path.parent / base_path
    if not base_path.is_file():
        raise InputError(
            file,
            "base scenario",
            f"{data['base scenario']!r}: no such file (relative to the campaign file's folder)",
        )
    base = load_scenario(base_path)
    pset = base.load_parameters()
    compute = _load_compute(data["compute"], file)
    if base.traction is not None and compute.name != "time run":
        raise InputError(
            file,
            "compute",
            f"{compute.name!r} works about pure rolling at the prescribed spin, and the base "
            f"scenario {data['base scenario']!r} has a traction: block; use 'time run' or a base "
            "scenario without the block",
        )
    design = _load_design(data.get("design"), file)
    vary = data["vary"]
    if not isinstance(vary, dict):
        raise InputError(file, "vary", "must be a mapping of parameters to values")
    if not vary:
        raise InputError(file, "vary", "a design with zero points: vary at least one parameter")
    pset_data = load_yaml(pset.file)
    scenario_keys = scenario_key_paths()
    params = []
    seen: dict = {}
    for key, spec in vary.items():
        key = str(key)
        kind, canon, value_type = _resolve_key(key, pset_data, scenario_keys, file, compute.name)
        if canon in seen:
            raise InputError(
                file, f"vary.{key}", f"varied twice: {seen[canon]!r} names the same parameter"
            )
        seen[canon] = key
        levels, interval = parse_values(spec, file, f"vary.{key}", value_type)
        if interval is not None and design.kind != "latin hypercube":
            raise InputError(
                file,
                f"vary.{key}",
                "an interval (no 'step' or 'points') needs "
                "design: {latin hypercube: ...}; a grid needs discrete values",
            )
        params.append(VariedParameter(key, kind, canon, value_type, levels, interval))
    for p in params:
        _check_values(base, p, file)
    if design.kind == "grid":
        count = math.prod(len(p.levels or ()) for p in params)
        if count > MAX_POINTS:
            raise InputError(
                file,
                "vary",
                f"the grid has {count} points, too many (at most "
                f"{MAX_POINTS}); use a Latin hypercube",
            )
        drawn = grid_points(params)
    else:
        drawn = latin_hypercube_points(params, int(design.points or 0), int(design.seed or 0))
    if compute.name == "time run" and not any(p.kind == "speed" for p in params):
        speeds = tuple(base.speeds)
        params.append(
            VariedParameter(SPEED_KEY, "speed", SPEED_KEY, "float", speeds, implicit=True)
        )
        drawn = [dict(pt, **{SPEED_KEY: v}) for pt in drawn for v in speeds]
    if not drawn:  # pragma: no cover - every branch above gives at least one
        raise InputError(file, "vary", "a design with zero points")
    points = tuple(drawn)
    return Campaign(
        file,
        _hash(path, base, pset, compute, points),
        base,
        tuple(params),
        design,
        compute,
        points,
        str(data.get("description") or ""),
    )


def one_parameter_campaign(base: Scenario, key: str, values, compute: Compute) -> Campaign:
    """A campaign without a file: one parameter over given values (``bogiesim sweep``).

    The key is resolved as a campaign file's ``vary`` key (a parameter-set key path, an alias, a
    derived factor or a scenario key); the values are taken as given, in their order (the caller
    has checked them, e.g. with :func:`bogiesim.models.analysis.sweep.parameter_set_for`).

    Parameters
    ----------
    base : Scenario
    key : str
        The parameter, as the user wrote it (the column name).
    values : sequence of float
    compute : Compute
        A critical-speed computation (a time run would add a speed axis, which the sweep has
        not).

    Returns
    -------
    Campaign
        ``file`` is the scenario file; the identity hashes it, its parameter set, the
        computation and the points.

    Raises
    ------
    InputError
        An unknown key ("Best matches are ...") or a time run.
    """
    if compute.name == "time run":
        raise InputError(base.file, "compute", "a one-parameter campaign computes a critical speed")
    file = str(base.file)
    pset = base.load_parameters()
    kind, canon, value_type = _resolve_key(
        key, load_yaml(pset.file), scenario_key_paths(), file, compute.name
    )
    levels = tuple(float(v) for v in values)
    if not levels:
        raise InputError(file, key, "a design with zero points: give at least one value")
    parameter = VariedParameter(str(key), kind, canon, value_type, levels)
    points = tuple({parameter.key: v} for v in levels)
    return Campaign(
        file,
        _hash(Path(file), base, pset, compute, points),
        base,
        (parameter,),
        Design("grid"),
        compute,
        points,
    )


def _check_values(base: Scenario, p: VariedParameter, file: str) -> None:
    """Refuse a level (or an interval's end) the scenario or parameter set rejects."""
    values = p.levels if p.levels is not None else (p.interval or ())
    where = f"vary.{p.key}"
    for v in values:
        if p.kind == "speed" and not v > 0:
            raise InputError(file, where, f"speeds must be positive, got {v:g}")
        if p.kind == "derived" and not v >= 0:
            raise InputError(file, where, f"a factor must be non-negative, got {v:g}")
        if p.kind in ("parameter set", "scenario"):
            try:
                point_scenario(base, (p,), {p.key: v}).load_parameters()
            except InputError as exc:
                raise InputError(file, where, f"value {v!r}: {exc}") from None


# -- a point's scenario ----------------------------------------------------------------------------


def _set_path(data: dict, path: str, value) -> None:
    parts = _split_path(path)
    node = data
    for part in parts[:-1]:
        if not isinstance(node.get(part), dict):
            node[part] = {}  # an optional block the base scenario leaves out (multibody)
        node = node[part]
    node[parts[-1]] = value


def point_scenario(base: Scenario, parameters, values: dict) -> Scenario:
    """The base scenario with a point's scenario keys and parameter-set key paths applied.

    Scenario keys rebuild the scenario from the base file's YAML with the keys replaced (checked
    as any scenario file); parameter-set key paths become overrides (after the base scenario's
    own). Derived factors and the speed are left to the caller (the workflow layer).

    Parameters
    ----------
    base : Scenario
    parameters : sequence of VariedParameter
    values : dict
        ``{key: value}`` of the point (keys of ``parameters``).

    Raises
    ------
    InputError
        A value the scenario rejects (the base scenario file named).
    """
    scenario_keys = [p for p in parameters if p.kind == "scenario"]
    scenario = base
    if scenario_keys:
        data = load_yaml(base.file)
        for p in scenario_keys:
            _set_path(data, p.path, values[p.key])
        scenario = build(Scenario, data, base.file)
        object.__setattr__(scenario, "file", base.file)
    overrides = {p.path: float(values[p.key]) for p in parameters if p.kind == "parameter set"}
    if overrides:
        scenario = scenario.with_changes(overrides={**(scenario.overrides or {}), **overrides})
    return scenario
