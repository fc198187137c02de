"""The result of one simulated run, common to all model variants."""

from __future__ import annotations

import platform
import sys
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "Trajectory",
    "STATUS_OK",
    "STATUS_FLANGE",
    "STATUS_SOLVER",
    "STATUS_CONTACT",
    "STATUS_NONFINITE",
    "STATUS_ADHESION",
    "STATUS_ERROR",
    "versions",
]

STATUS_OK = "ok"
STATUS_FLANGE = "flange_contact"  # a wheelset passed the flange clearance: run stopped
STATUS_SOLVER = "solver_failed"  # the time integrator gave up
STATUS_CONTACT = "contact_failed"  # the contact solver found no contact (off the tread)
STATUS_NONFINITE = "non_finite_state"  # NaN or infinite state
STATUS_ADHESION = "adhesion_limit"  # a traction torque exceeded the adhesion limit: run stopped
STATUS_ERROR = "error"  # an unexpected error; the message names it


@dataclass(frozen=True)
class Trajectory:
    """Bogie states sampled in time, with how the run ended.

    Attributes
    ----------
    t : ndarray
        Sample times [s].
    y, psi, dy, dpsi : ndarray
        Lateral displacement [m], yaw [rad] and their rates [m/s], [rad/s] of the bogie mass
        centre relative to the centred running position.
    status : str
        ``"ok"`` or why the run stopped early (``STATUS_*``).
    message : str
        Human-readable detail for a status other than ``"ok"``.
    stop_time : float or None
        Time [s] at which a run stopped early.
    stats : dict
        Solver statistics (steps, Newton iterations or right-hand-side evaluations, wall time).
    """

    t: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    dy: np.ndarray
    dpsi: np.ndarray
    status: str = STATUS_OK
    message: str = ""
    stop_time: float | None = None
    stats: dict = field(default_factory=dict)

    def states(self) -> np.ndarray:
        """(n, 4) array of [y, psi, dy, dpsi]."""
        return np.column_stack([self.y, self.psi, self.dy, self.dpsi])


def versions() -> dict:
    """Versions of Python, the platform and the packages a result depends on (for metadata
    files, never for the data files themselves)."""
    from importlib import metadata

    out: dict[str, object] = {"python": platform.python_version(), "platform": platform.platform()}
    for pkg in ("bogiesim", "exudyn", "numpy", "scipy", "matplotlib", "numba"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    out["argv"] = list(sys.argv)
    return out
