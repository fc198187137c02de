"""Traction and braking: a torque on each wheelset's axle, balanced by its contact forces.

A scenario's ``traction:`` block (:mod:`bogiesim.models.io.traction_options`) gives a torque
``T_i(t)`` [N m] about each wheelset's axle, positive where it drives the wheelset in its rolling
direction (traction), negative where it holds it back (braking). The wheelset's spin is then no
longer the prescribed ``Omega = v / r0`` of the paper (its ASSUMPTION A6): it is
``Omega_i = v / r0 + dOmega_i``, with the spin offset ``dOmega_i`` [rad/s] that balances the
torque against the moment of the wheelset's contact forces about its axle,

    T_i + e_axle . sum_patches (r_p x f_p + Mz_p n_p) = 0                       (TR1)

(``r_p`` from the wheelset centre to the contact point, ``f_p = Tx t1 + Ty t2 + N n`` the patch's
force on the wheel, ``Mz`` its spin moment). This is the wheelset's pitch equation of motion
without its rotational inertia: ASSUMPTION (quasi-static spin) of this module, documented in
docs/creep.md. Its time constant is ``I_y v / (2 f11 r0^2)``, 0.44 ms for the paper's wheelset
at 200 km/h (``I_y`` = 112 kg m^2, the assumed wheelset inertia A5 of docs/model.md, ``f11`` =
18.0 MN), short against a hunting period (0.3 s and more).

The creepages are linear in the spin offset: ``gamma = gamma_0 + dOmega dgamma`` with
``dgamma = ((e x r).t1, (e x r).t2, e.n) / v``, and the axle moment of a patch is
``v (dgamma1 Tx + dgamma2 Ty + dgamma6 Mz) + N n.(e x r)`` (the scalar triple product
``e.(r x t) = t.(e x r)``), so that (TR1) is one scalar equation per wheelset in ``dOmega``,
solved by :func:`solve_spin_offset`. With Kalker's linear law at the centred state it has the
closed form ``dOmega = (T v / 2 - f33 s^2 Omega) / (f11 r0^2 + f33 s^2)``, ``f11 = G a b C11``,
``f33 = G (a b)^2 C33``, ``s`` the sine of the tread's contact angle (the spin moment about the
tilted normal has a component about the axle: a small rolling resistance, 1.2 N m per wheelset
for the paper's cones at 200 km/h); without it, ``T v / (2 f11 r0^2)`` (the tests of this
module).

Falling friction (Polach 2005) gives the contact moment a largest magnitude (the adhesion
limit); beyond it the torque has no quasi-static balance: the wheelset would spin up
(traction) or lock (braking), which the model leaves. :func:`solve_spin_offset` then raises
:class:`AdhesionLimitError`, and the run ends with the status ``adhesion_limit``. Below the
limit a falling law has two balances, one on each side of the peak; the solver returns the one
nearer to pure rolling (the adhesion branch, on which the moment grows with the creepage).

The motor's reaction ``-T_i`` acts on the bogie frame about the same axle: the pair is internal
to the bogie, and only the contact forces it changes enter the 2-DOF model's ``Q_y, Q_psi``. The
forward speed stays prescribed (ASSUMPTION: the tractive or braking effort is taken by the train
at the drawbar; the vehicle's longitudinal motion is not modelled).
"""

from __future__ import annotations

import bisect
import math
from typing import Callable

import numpy as np

from bogiesim.contact_user.geometry import ContactSolverError
from bogiesim.models.io.results import STATUS_ADHESION

__all__ = [
    "TractionTorque",
    "AdhesionLimitError",
    "STATUS_ADHESION",
    "solve_spin_offset",
]

#: the largest spin offset the search goes to, as a longitudinal creepage (100 % slip) [-]
_MAX_CREEPAGE = 1.0
#: growth of the search step beyond the linear estimate [-]; below 2, so that a falling law's
#: window of balances near its peak (where the moment changes slowly) is not stepped over
_GROWTH = 1.25


class AdhesionLimitError(ContactSolverError):
    """The torque on a wheelset exceeds what its contact forces can balance (module docstring).

    ``time``: the time [s] of the force call that found it."""

    status = STATUS_ADHESION

    def __init__(self, message: str, time: float):
        super().__init__(message)
        self.time = float(time)


class TractionTorque:
    """The torque on each wheelset's axle as a function of time.

    Parameters
    ----------
    torque : sequence of float
        Torque per wheelset [N m], front to rear; positive: traction, negative: braking.
    time : sequence of float, optional
        Times [s] (increasing) of a table of ``factor``; None: a constant torque.
    factor : sequence of float, optional
        The torque factor [-] at ``time``: ``T_i(t) = torque_i * factor(t)``, linear between the
        rows and held at the first and last rows outside them.
    """

    def __init__(self, torque, time=None, factor=None):
        self.torque = tuple(float(x) for x in torque)
        if not self.torque or not all(math.isfinite(x) for x in self.torque):
            raise ValueError(f"torques must be finite numbers, got {torque!r}")
        if (time is None) != (factor is None):
            raise ValueError("time and factor come together (a table), or neither")
        self.time = None if time is None else np.asarray(time, dtype=float)
        self.factor = None if factor is None else np.asarray(factor, dtype=float)
        if self.time is not None:
            assert self.factor is not None
            if self.time.shape != self.factor.shape or self.time.ndim != 1 or not self.time.size:
                raise ValueError("time and factor must be lists of the same length")
            if np.any(np.diff(self.time) <= 0.0):
                raise ValueError("times must increase")
            self._rows = (tuple(self.time.tolist()), tuple(self.factor.tolist()))

    @property
    def n_wheelsets(self) -> int:
        return len(self.torque)

    def scale(self, t: float) -> float:
        """The factor [-] at time ``t`` [s] (1 for a constant torque): linear between the rows,
        held outside them (as ``numpy.interp``, on floats: it runs at every force call)."""
        if self.time is None:
            return 1.0
        times, factors = self._rows
        k = bisect.bisect_right(times, t)
        if k == 0:
            return factors[0]
        if k == len(times):
            return factors[-1]
        t0, t1 = times[k - 1], times[k]
        return factors[k - 1] + (factors[k] - factors[k - 1]) * (t - t0) / (t1 - t0)

    def at(self, t: float) -> tuple[float, ...]:
        """The torques [N m] on the wheelsets at time ``t`` [s]."""
        f = self.scale(t)
        return tuple(f * x for x in self.torque)

    def largest(self) -> float:
        """The largest magnitude [N m] any wheelset sees over the table."""
        f = 1.0 if self.factor is None else float(np.max(np.abs(self.factor)))
        return f * max(abs(x) for x in self.torque)


def solve_spin_offset(
    moment: Callable[[float], float],
    torque: float,
    spin: float,
    guess: float | None = None,
    wheelset: int = 1,
    t: float = 0.0,
) -> float:
    """The spin offset ``dOmega`` [rad/s] with ``torque + moment(dOmega) = 0`` (eq. TR1).

    Parameters
    ----------
    moment : callable
        ``moment(dOmega)``: the axle moment [N m] of the wheelset's contact forces at the spin
        offset ``dOmega`` [rad/s]; it falls as ``dOmega`` grows on the adhesion branch.
    torque : float
        The torque on the axle [N m] (positive: traction).
    spin : float
        The nominal spin ``v / r0`` [rad/s] (the scale: ``dOmega = spin`` is 100 % slip).
    guess : float, optional
        The last solution (a warm start), tried first.
    wheelset : int
        For the message of :class:`AdhesionLimitError`.
    t : float
        The time [s], for the same message.

    Returns
    -------
    float
        The balance nearest to pure rolling (the adhesion branch).

    Raises
    ------
    AdhesionLimitError
        No balance up to 100 % slip: the torque exceeds the adhesion limit.

    Notes
    -----
    The residual is solved by Brent's method (scipy.optimize.brentq; R. P. Brent, *Algorithms for
    Minimization without Derivatives*, 1973, ch. 4) in a bracket found from the warm start, or by
    stepping out from pure rolling with the linear estimate and steps growing by 1.25; a passed
    peak of the residual's magnitude is located by golden-section search (Brent 1973, ch. 5) to
    tell a balance near the peak from none. The tolerance is 1e-14 of the spin, so that the
    forces are smooth in the state to well below the solvers' difference quotients.
    """
    from scipy.optimize import brentq  # only where traction is used

    def R(d):
        return torque + moment(d)

    xtol = 1e-14 * spin
    if guess is not None and guess != 0.0:
        # the warm start: a balance between 0.98 and 1.02 of the last one where the residual
        # falls through zero (the adhesion branch: past a falling law's peak it rises)
        lo, hi = guess * 0.98, guess * 1.02
        r_lo, r_hi = R(lo), R(hi)
        if guess > 0.0 and r_lo > 0.0 > r_hi or guess < 0.0 and r_lo < 0.0 < r_hi:
            return brentq(R, lo, hi, xtol=xtol, rtol=1e-14)
    r0 = R(0.0)
    h = 1e-6 * spin
    slope = (R(h) - r0) / h  # dR/d(dOmega) at pure rolling, < 0 where the wheels grip
    if not slope < 0.0:  # no grip at all (the wheels unloaded): no balance
        _limit(torque, r0 - torque, 0.0, spin, wheelset, t)
    # the residual's resolution: a spin change of the solver's tolerance
    rtol = -slope * xtol
    if abs(r0) <= rtol:
        return 0.0
    sgn = 1.0 if r0 > 0.0 else -1.0  # the balance lies at sgn * dOmega > 0
    # from pure rolling: the linear estimate, then growing steps (magnitudes: dOmega = sgn * b)
    limit = _MAX_CREEPAGE * spin
    b = min(abs(r0 / slope), limit)
    r_b = R(b * sgn)
    while r_b * sgn > r0 * sgn and b > 1e-12 * spin:
        # the linear estimate passed the peak by far: come back towards pure rolling
        b *= 0.5
        r_b = R(b * sgn)
    a, r_a = 0.0, r0
    prev = None  # the point before a (the peak's bracket)
    while True:
        if r_b * sgn <= 0.0:
            return brentq(R, a * sgn, b * sgn, xtol=xtol, rtol=1e-14)
        if prev is not None and r_b * sgn > r_a * sgn + rtol:
            # the residual's magnitude grew again: its smallest value lies in (prev, b)
            d_peak, r_peak = _golden_minimum(lambda d: R(d * sgn) * sgn, prev, b, 1e-10 * b)
            if r_peak <= 0.0:
                return brentq(R, prev * sgn, d_peak * sgn, xtol=xtol, rtol=1e-14)
            _limit(torque, r_peak * sgn - torque, d_peak * sgn, spin, wheelset, t)
        if b >= limit:
            _limit(torque, r_b - torque, b * sgn, spin, wheelset, t)
        prev, a, r_a = a, b, r_b
        b = min(b * _GROWTH, limit)
        r_b = R(b * sgn)


def _golden_minimum(f, lo, hi, tol):
    """``(x, f(x))`` of the smallest value of ``f`` on ``[lo, hi]`` by golden-section search
    (Brent 1973, ch. 5; J. Kiefer, Proc. AMS 4 (1953) 502-506, doi:10.2307/2032161), for an
    ``f`` with one minimum there."""
    g = 0.5 * (math.sqrt(5.0) - 1.0)
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = f(x1), f(x2)
    while hi - lo > tol:
        if f1 <= f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - g * (hi - lo)
            f1 = f(x1)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + g * (hi - lo)
            f2 = f(x2)
        if f1 <= 0.0:  # a balance already: no need for the exact minimum
            return x1, f1
        if f2 <= 0.0:
            return x2, f2
    return (x1, f1) if f1 <= f2 else (x2, f2)


def _limit(torque, best_moment, at, spin, wheelset, t):
    raise AdhesionLimitError(
        f"at t = {t:.4f} s, wheelset {wheelset}: the torque {torque:.6g} N m exceeds the adhesion limit (the "
        f"contact forces balance at most {abs(best_moment):.7g} N m about the axle, "
        f"at a spin offset {at:.4g} rad/s, {100.0 * abs(at) / spin:.3g} % slip): the wheelset "
        f"would {'spin up' if torque > 0 else 'lock'}, which the model leaves",
        t,
    )
