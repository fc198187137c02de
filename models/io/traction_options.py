"""The scenario's ``traction:`` block: a tractive or braking torque on each wheelset's axle.

The block (keys exactly; units in brackets)::

    traction:
      torque [N m]: [12000, 12000]        # per wheelset, front to rear: + traction, - braking
      time [s]: [0, 2, 20]                # optional: a table of the torque factor ...
      torque factor [-]: [0, 1, 1]        # ... linear between rows, held outside them

Without ``time [s]`` the torque is constant. Each wheelset's spin is then solved from its pitch
balance instead of the prescribed ``v / r0`` (:mod:`bogiesim.models.physics.traction`,
docs/creep.md), the longitudinal creepages and forces follow, and the CSV's ``Tx/N [-]`` columns
give the adhesion coefficient each wheel uses. A torque beyond the adhesion limit ends the run
with the status ``adhesion_limit``. Every model variant takes the block (one torque per wheelset
of its vehicle); the linear analyses, which linearise about pure rolling, refuse it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

from bogiesim.models.io.config import InputError, spec

__all__ = ["TractionOptions", "MAX_TORQUE", "refuse_traction"]

#: the largest torque magnitude accepted [N m]: ten times a large locomotive's axle torque
#: (a 300 kN m check against typing errors, not a physical limit; ASSUMPTION, docs/scenarios.md)
MAX_TORQUE = 3.0e5


def _torques(value) -> str | None:
    for k, x in enumerate(value):
        if not math.isfinite(x) or abs(x) > MAX_TORQUE:
            return (
                f"entry {k + 1}: must be a finite torque of at most {MAX_TORQUE:g} N m in "
                f"magnitude, got {x!r}"
            )
    return None


def _times(value) -> str | None:
    for k, x in enumerate(value):
        if not (math.isfinite(x) and x >= 0.0):
            return f"entry {k + 1}: must be a finite time >= 0 s, got {x!r}"
        if k and not x > value[k - 1]:
            return f"entry {k + 1}: times must increase, got {value[k - 1]!r} then {x!r}"
    return None


def _factors(value) -> str | None:
    for k, x in enumerate(value):
        if not (math.isfinite(x) and abs(x) <= 10.0):
            return f"entry {k + 1}: must be a finite factor of at most 10 in magnitude, got {x!r}"
    return None


@dataclass(frozen=True)
class TractionOptions:
    """The ``traction:`` block (module docstring)."""

    torque: tuple[float, ...] = spec(
        "torque [N m]",
        _torques,
        "torque on each wheelset's axle, front to rear: positive traction, negative braking",
    )
    time: Optional[tuple[float, ...]] = spec(
        "time [s]", _times, "times of the torque factor table (optional)", default=None
    )
    factor: Optional[tuple[float, ...]] = spec(
        "torque factor [-]",
        _factors,
        "the torque's factor at those times, linear between them (optional)",
        default=None,
    )

    def validate(self):
        if (self.time is None) != (self.factor is None):
            given, missing = (
                ("time [s]", "torque factor [-]")
                if self.factor is None
                else ("torque factor [-]", "time [s]")
            )
            return missing, f"missing key: a torque table needs both keys ({given} is given)"
        if self.time is not None and self.factor is not None and len(self.time) != len(self.factor):
            return (
                "torque factor [-]",
                f"must have as many entries as time [s] ({len(self.time)}), got {len(self.factor)}",
            )
        return None

    def check_wheelsets(self, n: int) -> tuple[str, str] | None:
        """``(key, problem)`` if the block does not give one torque per wheelset of a model with
        ``n`` wheelsets."""
        if len(self.torque) != n:
            return (
                "torque [N m]",
                f"must give one torque per wheelset ({n}, front to rear), got {len(self.torque)}",
            )
        return None


def refuse_traction(scenario, what: str) -> None:
    """InputError (the scenario's file, key ``traction``) if the scenario has a ``traction:``
    block: ``what`` (e.g. "the linear stability analysis") works about pure rolling at the
    prescribed spin and has no torque (docs/creep.md)."""
    if getattr(scenario, "traction", None) is not None:
        raise InputError(
            getattr(scenario, "file", ""),
            "traction",
            f"{what} works about pure rolling at the prescribed spin and takes no torque; "
            "remove the block, or use 'bogiesim run' for the traction run",
        )
