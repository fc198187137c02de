"""The columns and file names of the results: the CSV schema every writer and reader shares.

Per speed, ``bogiesim run`` writes ``v<speed>kmh.csv`` with the bogie state (:data:`STATE_COLUMNS`)
and the four wheels' contact quantities (:func:`wheel_columns`: ``ws<i>_<side>_<quantity> [unit]``,
wheelsets numbered front to rear), and the multibody variant a second file
``v<speed>kmh_bodies.csv`` with every body and wheel. Numbers are written with 10 significant
digits.
"""

from __future__ import annotations

import math

import numpy as np

from bogiesim.errors import InputError

__all__ = [
    "WHEELS",
    "WHEEL_QUANTITIES",
    "STATE_COLUMNS",
    "wheel_columns",
    "wheel_quantity",
    "csv_name",
    "bodies_csv_name",
    "csv_text",
    "speed_label",
    "check_speed_names",
]

#: output order of the four wheels of the 2-DOF bogie: (wheelset 1 = front, 2 = rear; side)
WHEELS = ((1, "left"), (1, "right"), (2, "left"), (2, "right"))

#: per-wheel quantities of the main CSV: (name, unit): creepages and creep forces (contact frame
#: of the wheel's first patch; forces summed over its patches), normal force, the wheel's
#: lateral and vertical forces on the rail in the track frame (EN 14363: Y positive to the
#: track's left, Q the load, positive downwards), the normal force of its flange patches and the
#: adhesion coefficient it uses, ``Tx/N`` (0 where the wheel is unloaded)
WHEEL_QUANTITIES = (
    ("gamma1", "[-]"),
    ("gamma2", "[-]"),
    ("gamma6", "[1/m]"),
    ("Tx", "[N]"),
    ("Ty", "[N]"),
    ("Mz", "[N m]"),
    ("N", "[N]"),
    ("Y", "[N]"),
    ("Q", "[N]"),
    ("flange_N", "[N]"),
    ("Tx/N", "[-]"),
)

#: the bogie state columns of the main CSV
STATE_COLUMNS = ("t [s]", "y [m]", "psi [rad]", "dy [m/s]", "dpsi [rad/s]")


def wheel_quantity(wheel, name: str) -> float:
    """The quantity ``name`` of :data:`WHEEL_QUANTITIES` of a wheel record (an attribute of it;
    ``Tx/N``: its longitudinal creep force over its normal force, 0 where ``N <= 0``)."""
    if name == "Tx/N":
        N = float(wheel.N)
        return float(wheel.Tx) / N if N > 0.0 else 0.0
    return getattr(wheel, name)


def wheel_columns() -> list[str]:
    """CSV column names of the per-wheel quantities: wheelset, side, quantity, unit."""
    return [f"ws{i}_{side}_{q} {u}" for i, side in WHEELS for q, u in WHEEL_QUANTITIES]


def speed_label(speed_kmh: float) -> str:
    """The speed as written in file names: the shortest text that gives the float back
    (``50`` for 50.0, ``123.4561``), so that distinct speeds never share a file."""
    if not math.isfinite(speed_kmh):
        raise ValueError(f"speed must be finite, got {speed_kmh!r}")
    text = repr(float(speed_kmh))
    return text[:-2] if text.endswith(".0") else text


def csv_name(speed_kmh: float) -> str:
    return f"v{speed_label(speed_kmh)}kmh.csv"


def bodies_csv_name(speed_kmh: float) -> str:
    """The multibody model's second CSV per speed: per-body states and all wheels."""
    return f"v{speed_label(speed_kmh)}kmh_bodies.csv"


def check_speed_names(speeds_kmh, what: str) -> None:
    """InputError if two speeds would write the same file (or repeat)."""
    seen: dict[str, float] = {}
    for v in speeds_kmh:
        name = csv_name(v)
        if name in seen:
            raise InputError(
                what, "", f"speeds {seen[name]!r} and {v!r} km/h repeat (one file {name})"
            )
        seen[name] = v


def csv_text(header, rows: np.ndarray) -> str:
    """A CSV with a header row; numbers with 10 significant digits."""
    lines = [",".join(header)]
    lines += [",".join(f"{v:.10g}" for v in row) for row in rows]
    return "\n".join(lines) + "\n"
