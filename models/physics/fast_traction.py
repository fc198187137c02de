"""Compiled twin of :func:`bogiesim.models.physics.traction.solve_spin_offset` for the kernel of
:mod:`bogiesim.models.physics.fast_wheel_rail` (docs/creep.md, "Traction and braking").

The same residual (eq. TR1 of :mod:`bogiesim.models.physics.traction`), the same search (warm
start, linear estimate, steps growing by 1.25, the golden section past a peak) and the same
Brent's method with the same tolerances as the plain path's ``scipy.optimize.brentq``:
:func:`brent_root` follows scipy's ``brentq.c`` (Brent 1973, ch. 4) line for line, so that both
paths find the same spin offset to round-off. It never raises: no balance comes back as
:data:`ERR_ADHESION`, and the caller then runs the plain path, which raises
:class:`~bogiesim.models.physics.traction.AdhesionLimitError` with its message.

Patch rows (:data:`N_ROW` floats each, from the kernel's patch slots): the creepages at the
nominal spin ``g1, g2, g6``, their derivatives by the spin offset ``d1, d2, d6`` (eq. TR1's
``dgamma``); the normal force ``N = N_s + d_N (rate_0 + dOmega rate')`` (the multibody model's
damped Hertz contact sees the spin through the penetration rate; ``d_N = 0``: a fixed ``N_s``),
the Hertz coefficients ``ca, cb`` (semi-axes ``ca N^(1/3)``, ``cb N^(1/3)``), the normal force's
lever ``n . (e x r)`` about the axle and Kalker's four coefficients.
"""

from __future__ import annotations

import math

import numpy as np

from bogiesim.contact_user import creep_laws
from bogiesim.contact_user.fast_geometry import jit

__all__ = ["ERR_ADHESION", "N_ROW", "solve_spin_kernel", "brent_root", "axle_moment", "new_rows"]

#: status: no balance of the torque up to 100 % slip (the adhesion limit)
ERR_ADHESION = 14
#: floats per patch row (module docstring)
N_ROW = 17
(
    R_G1,
    R_G2,
    R_G6,
    R_D1,
    R_D2,
    R_D6,
    R_NS,
    R_DN,
    R_RATE0,
    R_DRATE,
    R_CA,
    R_CB,
    R_QN,
    R_C11,
    R_C22,
    R_C23,
    R_C33,
) = range(N_ROW)

#: the same constants as the plain path (traction.py)
_MAX_CREEPAGE = 1.0
_GROWTH = 1.25
_RTOL = 1e-14

patch_forces = creep_laws.compiled_patch_forces()


@jit(
    "float64(float64, float64[:, ::1], int64, int64, float64, float64, float64, float64[::1], "
    "float64, float64)"
)
def axle_moment(d, rows, n, law, G, friction, v, LP, normal_moment, torque):
    """``torque + M(d)``: the residual of eq. TR1 at the spin offset ``d`` [rad/s]
    (``normal_moment``: a constant part of ``M`` [N m])."""
    m = normal_moment
    for k in range(n):
        N = rows[k, R_NS] + rows[k, R_DN] * (rows[k, R_RATE0] + d * rows[k, R_DRATE])
        if not N > 0.0:  # a lifted wheel: no force
            continue
        s3 = N ** (1.0 / 3.0)
        m += N * rows[k, R_QN]
        Tx, Ty, Mz = patch_forces(
            law,
            rows[k, R_G1] + d * rows[k, R_D1],
            rows[k, R_G2] + d * rows[k, R_D2],
            rows[k, R_G6] + d * rows[k, R_D6],
            N,
            rows[k, R_CA] * s3,
            rows[k, R_CB] * s3,
            G,
            rows[k, R_C11],
            rows[k, R_C22],
            rows[k, R_C23],
            rows[k, R_C33],
            friction,
            v,
            LP,
        )
        m += v * (rows[k, R_D1] * Tx + rows[k, R_D2] * Ty + rows[k, R_D6] * Mz)
    return torque + m


@jit(
    "float64(float64, float64, float64, float64, float64, float64[:, ::1], int64, int64, "
    "float64, float64, float64, float64[::1], float64, float64)"
)
def brent_root(xa, xb, fa, fb, xtol, rows, n, law, G, friction, v, LP, nm, torque):
    """The root of :func:`axle_moment` in ``[xa, xb]`` (``fa``, ``fb`` its values there, of
    opposite signs) by Brent's method: scipy's ``brentq.c`` (Brent 1973, ch. 4), with
    ``rtol`` 1e-14 and at most 100 iterations, as the plain path calls it."""
    xpre, xcur = xa, xb
    fpre, fcur = fa, fb
    xblk = 0.0
    fblk = 0.0
    spre = 0.0
    scur = 0.0
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    for _ in range(100):
        if fpre != 0.0 and fcur != 0.0 and (math.copysign(1.0, fpre) != math.copysign(1.0, fcur)):
            xblk = xpre
            fblk = fpre
            spre = xcur - xpre
            scur = spre
        if abs(fblk) < abs(fcur):
            xpre = xcur
            xcur = xblk
            xblk = xpre
            fpre = fcur
            fcur = fblk
            fblk = fpre
        delta = (xtol + _RTOL * abs(xcur)) / 2.0
        sbis = (xblk - xcur) / 2.0
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:
                stry = -fcur * (xcur - xpre) / (fcur - fpre)  # interpolate
            else:  # extrapolate
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                spre = scur  # good short step
                scur = stry
            else:  # bisect
                spre = sbis
                scur = sbis
        else:  # bisect
            spre = sbis
            scur = sbis
        xpre = xcur
        fpre = fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0.0 else -delta
        fcur = axle_moment(xcur, rows, n, law, G, friction, v, LP, nm, torque)
    return xcur


@jit(
    "UniTuple(float64, 2)(float64, float64, float64, float64, float64[:, ::1], int64, "
    "int64, float64, float64, float64, float64[::1], float64, float64)"
)
def _golden_minimum(sgn, lo, hi, tol, rows, n, law, G, friction, v, LP, nm, torque):
    """``(x, f(x))``: the smallest value of ``f(x) = sgn R(sgn x)`` on ``[lo, hi]`` by the
    golden section (traction.py's ``_golden_minimum``; Kiefer 1953), stopping early at a value
    <= 0 (a balance)."""
    g = 0.5 * (math.sqrt(5.0) - 1.0)
    x1 = hi - g * (hi - lo)
    x2 = lo + g * (hi - lo)
    f1 = sgn * axle_moment(sgn * x1, rows, n, law, G, friction, v, LP, nm, torque)
    f2 = sgn * axle_moment(sgn * x2, rows, n, law, G, friction, v, LP, nm, torque)
    while hi - lo > tol:
        if f1 <= f2:
            hi = x2
            x2 = x1
            f2 = f1
            x1 = hi - g * (hi - lo)
            f1 = sgn * axle_moment(sgn * x1, rows, n, law, G, friction, v, LP, nm, torque)
        else:
            lo = x1
            x1 = x2
            f1 = f2
            x2 = lo + g * (hi - lo)
            f2 = sgn * axle_moment(sgn * x2, rows, n, law, G, friction, v, LP, nm, torque)
        if f1 <= 0.0:
            return x1, f1
        if f2 <= 0.0:
            return x2, f2
    if f1 <= f2:
        return x1, f1
    return x2, f2


@jit(
    "Tuple((float64, int64))(float64, float64, float64, float64[:, ::1], int64, int64, "
    "float64, float64, float64, float64[::1], float64)"
)
def solve_spin_kernel(torque, guess, spin, rows, n, law, G, friction, v, LP, nm):
    """``(dOmega, status)``: :func:`bogiesim.models.physics.traction.solve_spin_offset` on the
    patch rows (``guess`` NaN: no warm start); status 0 or :data:`ERR_ADHESION`."""
    xtol = 1e-14 * spin
    if math.isfinite(guess) and guess != 0.0:
        lo = guess * 0.98
        hi = guess * 1.02
        r_lo = axle_moment(lo, rows, n, law, G, friction, v, LP, nm, torque)
        r_hi = axle_moment(hi, rows, n, law, G, friction, v, LP, nm, torque)
        if (guess > 0.0 and r_lo > 0.0 > r_hi) or (guess < 0.0 and r_lo < 0.0 < r_hi):
            return brent_root(
                lo, hi, r_lo, r_hi, xtol, rows, n, law, G, friction, v, LP, nm, torque
            ), 0
    r0 = axle_moment(0.0, rows, n, law, G, friction, v, LP, nm, torque)
    h = 1e-6 * spin
    slope = (axle_moment(h, rows, n, law, G, friction, v, LP, nm, torque) - r0) / h
    if not slope < 0.0:
        return 0.0, ERR_ADHESION
    if abs(r0) <= -slope * xtol:
        return 0.0, 0
    sgn = 1.0 if r0 > 0.0 else -1.0
    limit = _MAX_CREEPAGE * spin
    b = min(abs(r0 / slope), limit)
    r_b = axle_moment(b * sgn, rows, n, law, G, friction, v, LP, nm, torque)
    while r_b * sgn > r0 * sgn and b > 1e-12 * spin:
        b *= 0.5
        r_b = axle_moment(b * sgn, rows, n, law, G, friction, v, LP, nm, torque)
    a = 0.0
    r_a = r0
    prev = -1.0  # none yet
    rtol_moment = -slope * xtol
    while True:
        if r_b * sgn <= 0.0:
            return (
                brent_root(
                    a * sgn, b * sgn, r_a, r_b, xtol, rows, n, law, G, friction, v, LP, nm, torque
                ),
                0,
            )
        if prev >= 0.0 and r_b * sgn > r_a * sgn + rtol_moment:
            d_peak, r_peak = _golden_minimum(
                sgn, prev, b, 1e-10 * b, rows, n, law, G, friction, v, LP, nm, torque
            )
            if r_peak <= 0.0:
                r_prev = axle_moment(prev * sgn, rows, n, law, G, friction, v, LP, nm, torque)
                return (
                    brent_root(
                        prev * sgn,
                        d_peak * sgn,
                        r_prev,
                        r_peak * sgn,
                        xtol,
                        rows,
                        n,
                        law,
                        G,
                        friction,
                        v,
                        LP,
                        nm,
                        torque,
                    ),
                    0,
                )
            return 0.0, ERR_ADHESION
        if b >= limit:
            return 0.0, ERR_ADHESION
        prev = a
        a = b
        r_a = r_b
        b = min(b * _GROWTH, limit)
        r_b = axle_moment(b * sgn, rows, n, law, G, friction, v, LP, nm, torque)


def new_rows(max_patches: int) -> np.ndarray:
    """The patch-row work array of :func:`solve_spin_kernel`."""
    return np.zeros((max_patches, N_ROW))
