"""Double-double arithmetic on numpy arrays: error-free sums and products, refined solves.

A value is carried as an unevaluated sum ``hi + lo`` of two doubles (about 32 significant
digits).  The building blocks are the error-free transformations ``two_sum`` (Knuth) and
``two_prod`` (Dekker's split, so no fused multiply-add is needed), and Ogita, Rump & Oishi's
``Dot2`` for dot products accurate as if computed in twice the working precision
(SIAM J. Sci. Comput. 26, 2005).  Plain numpy: the result does not depend on whether the
platform's ``long double`` is wider than a double.  Complex values are ``(hi, lo)`` pairs of
complex arrays whose real and imaginary parts are each a double-double.

Used where cancellation, not the data, would limit a double-precision result: the dynamic
condensation of an FE cell (:meth:`wavenb.model.FECell.impedance`) and the refined global FE
reference (:func:`wavenb.structures.fe.refined_solve`).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

_SPLITTER = 134217729.0       # 2**27 + 1: Dekker's split of a double into two 26-bit halves

Pair = tuple[NDArray, NDArray]


def two_sum(a: NDArray, b: NDArray) -> Pair:
    """``s + e = a + b`` exactly with ``s = fl(a + b)`` (real arrays, Knuth)."""
    s = a + b
    z = s - a
    return s, (a - (s - z)) + (b - z)


def _split(a: NDArray) -> Pair:
    c = _SPLITTER * a
    hi = c - (c - a)
    return hi, a - hi


def two_prod(a: NDArray, b: NDArray) -> Pair:
    """``p + e = a · b`` exactly with ``p = fl(a b)`` (real arrays, Dekker)."""
    p = a * b
    a_hi, a_lo = _split(a)
    b_hi, b_lo = _split(b)
    return p, a_lo * b_lo - (((p - a_hi * b_hi) - a_lo * b_hi) - a_hi * b_lo)


def _complex(re: Pair, im: Pair) -> Pair:
    """Renormalise real and imaginary double-doubles into a complex ``(hi, lo)``."""
    r, r_lo = two_sum(*re)
    i, i_lo = two_sum(*im)
    return r + 1j * i, r_lo + 1j * i_lo


def add(x: Pair, y: NDArray) -> Pair:
    """``x + y`` for a complex double-double ``x`` and a complex double ``y``."""
    hi, lo = x
    y = np.asarray(y, dtype=complex)
    s, e = two_sum(hi.real, y.real)
    t, f = two_sum(hi.imag, y.imag)
    return _complex((s, e + lo.real), (t, f + lo.imag))


def add_pair(x: Pair, y: Pair) -> Pair:
    """``x + y`` for two complex double-doubles."""
    hi, lo = add(x, y[0])
    return add((hi, lo), y[1])


def dynamic_stiffness(K: NDArray, M: NDArray, C: NDArray | None, omega: NDArray) -> Pair:
    """``D = K − ω²M + jωC`` of double inputs, as a complex double-double ``(hi, lo)``.

    ``omega`` has any shape; the result is ``(*omega.shape, m, m)``.  Only the entries where
    ``K``, ``M`` or ``C`` is nonzero are computed (an assembled FE matrix is banded); the
    others are exact zeros.
    """
    K = np.asarray(K, dtype=complex)
    M = np.asarray(M, dtype=complex)
    C = None if C is None or not np.any(C) else np.asarray(C, dtype=complex)
    w = np.asarray(omega, dtype=float)
    nonzero = (K != 0) | (M != 0)
    if C is not None:
        nonzero |= C != 0
    hi, lo = _dynamic_entries(K[nonzero], M[nonzero], None if C is None else C[nonzero],
                              w[..., None])
    shape = w.shape + K.shape
    out_hi, out_lo = np.zeros(shape, complex), np.zeros(shape, complex)
    out_hi[..., nonzero], out_lo[..., nonzero] = hi, lo
    return out_hi, out_lo


def _dynamic_entries(K: NDArray, M: NDArray, C: NDArray | None, w: NDArray) -> Pair:
    """:func:`dynamic_stiffness` entry by entry: ``K, M, C`` of one shape ``(n,)``."""
    w2, w2_lo = two_prod(w, w)
    parts = []
    # Re D = Re K − ω² Re M − ω Im C,  Im D = Im K − ω² Im M + ω Re C (zero parts skipped)
    for k, m, c, sign in ((K.real, M.real, None if C is None else C.imag, -1.0),
                          (K.imag, M.imag, None if C is None else C.real, 1.0)):
        shape = np.broadcast_shapes(w.shape, k.shape)
        if np.any(m):
            p, e = two_prod(-w2, m)
            e = e - w2_lo * m
            s, e2 = two_sum(np.broadcast_to(k, shape), p)
            e = e + e2
        else:
            s, e = np.broadcast_to(k, shape).copy(), np.zeros(shape)
        if c is not None and np.any(c):
            q, e3 = two_prod(sign * w, c)
            s, e4 = two_sum(s, q)
            e = e + (e3 + e4)
        parts.append((s, e))
    return _complex(*parts)


class _Operator:
    """A complex double-double matrix ``A (..., m, k)`` prepared for repeated residuals.

    Only its nonzero pattern is kept, row by row (padded to the longest row with zeros,
    which contribute exact zeros): an FE matrix is banded, so a residual costs
    ``O(m · row length)`` instead of ``O(m k)``.
    """

    def __init__(self, A: Pair) -> None:
        self.hi, self.lo = A
        nonzero = np.any((self.hi != 0) | (self.lo != 0),
                         axis=tuple(range(self.hi.ndim - 2)))
        length = max(int(nonzero.sum(axis=-1).max()), 1)
        # column indices of each row's nonzeros first (stable), then padding
        order = np.argsort(~nonzero, axis=-1, kind="stable")[:, :length]
        self.cols = order
        rows = np.arange(nonzero.shape[0])[:, None]
        keep = nonzero[rows, order]
        self.values = np.where(keep, self.hi[..., rows, order], 0)
        self.values_lo = np.where(keep, self.lo[..., rows, order], 0)
        re, im = self.values.real, self.values.imag
        # rows of Re(A x) and Im(A x) against the gathered [Re x, Im x]
        self.real = np.concatenate([np.concatenate([re, -im], -1),
                                    np.concatenate([im, re], -1)], -2)
        self.split = _split(self.real)

    def gather(self, x: NDArray) -> NDArray:
        """``x (..., k, c)`` at each row's columns: ``(..., c, m, length)``."""
        return np.moveaxis(x[..., self.cols, :], -1, -3)


def _sum_subtract(s: NDArray, e: NDArray, a: NDArray, a_split: Pair, v: NDArray) -> Pair:
    """``(s + e) − Σ_j a_ij v_ij`` over the last axis, error-free but for the sum of the
    errors.

    Every product is split exactly (Dekker, :func:`two_prod`) and the products are summed by
    a pairwise tree of :func:`two_sum`; the rounding errors of all products and sums are
    collected in ``e`` and summed in double, so the result is as accurate as if computed in
    twice the working precision (the cascaded summation of Ogita, Rump & Oishi's ``Dot2``).
    """
    a_hi, a_lo = a_split
    v_hi, v_lo = _split(v)
    p = a * v
    pe = a_lo * v_lo - (((p - a_hi * v_hi) - a_lo * v_hi) - a_hi * v_lo)
    p = -p
    e = e - pe.sum(axis=-1)
    while p.shape[-1] > 1:
        if p.shape[-1] % 2:
            s, err = two_sum(s, p[..., -1])
            e = e + err
            p = p[..., :-1]
        p, err = two_sum(p[..., 0::2], p[..., 1::2])
        e = e + err.sum(axis=-1)
    s, err = two_sum(s, p[..., 0])
    return s, e + err


def residual(b: Pair, A: Pair | _Operator, x: Pair) -> Pair:
    """``b − A x`` for complex double-doubles ``b (..., m, c)``, ``A (..., m, k)``,
    ``x (..., k, c)``.

    ``A_hi x_hi`` is summed in double-double (:func:`_sum_subtract` over each row's
    nonzeros); the terms of order ``u`` (``A_lo x_hi``, ``A_hi x_lo``) in double.
    """
    op = A if isinstance(A, _Operator) else _Operator(A)
    (b_hi, b_lo), (x_hi, x_lo) = b, x
    g_hi, g_lo = op.gather(x_hi), op.gather(x_lo)                 # (..., c, m, length)
    small = (op.values_lo[..., None, :, :] * g_hi + op.values[..., None, :, :] * g_lo).sum(-1)
    small = np.moveaxis(b_lo, -1, -2) - small                       # (..., c, m)
    bt = np.moveaxis(b_hi, -1, -2)
    shape = np.broadcast_shapes(bt.shape, small.shape)
    vec = np.concatenate([g_hi.real, g_hi.imag], -1)              # (..., c, m, 2 length)
    vec = np.concatenate([vec, vec], -2)                          # rows of Re and of Im
    start = np.concatenate([np.broadcast_to(bt.real, shape), np.broadcast_to(bt.imag, shape)],
                           -1)
    err = np.concatenate([np.broadcast_to(small.real, shape),
                          np.broadcast_to(small.imag, shape)], -1)
    a = op.real[..., None, :, :]
    s, e = _sum_subtract(start, err, a, (op.split[0][..., None, :, :],
                                         op.split[1][..., None, :, :]), vec)
    m = shape[-1]
    s, e = np.moveaxis(s, -1, -2), np.moveaxis(e, -1, -2)
    return _complex((s[..., :m, :], e[..., :m, :]), (s[..., m:, :], e[..., m:, :]))


# From this order on, a matrix is factored once and its LU reused by every sweep; below it,
# numpy's batched solve (which factors again each time) is faster than a loop of LAPACK calls
# over the batch (measured: order 40 at 2000 frequencies 0.26 s against 0.33 s; order 1080 at
# 7 frequencies 2.3 s against 0.92 s, for three solves).
FACTOR_ONCE = 100


def _factored(a: NDArray) -> Callable[[NDArray], NDArray]:
    """``b ↦ a⁻¹ b`` for a batch of square matrices ``a``, factoring them once if large."""
    if a.shape[-1] < FACTOR_ONCE:
        return lambda rhs: np.linalg.solve(a, rhs)
    from scipy.linalg import lu_factor, lu_solve

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")     # an exact zero pivot is raised below, as numpy does
        lu = lu_factor(a, check_finite=False)
    if np.any(np.diagonal(lu[0], axis1=-2, axis2=-1) == 0):
        raise np.linalg.LinAlgError("Singular matrix")
    return lambda rhs: lu_solve(lu, rhs, check_finite=False)


def refined_solve(A: Pair, b: Pair, sweeps: int = 8, tol: float = 1e-20
                  ) -> tuple[Pair, NDArray[np.float64]]:
    """Solve ``A x = b`` (complex double-doubles, batched) by iterative refinement.

    The double LU solution of ``A_hi x = b_hi`` is corrected with residuals ``b − A x``
    computed in double-double (:func:`residual`), ``x`` kept as a double-double.  Each sweep
    divides the error by about ``1/(cond(A) u)``; the sweeps stop when every correction is
    below ``tol ‖x‖``, or after ``sweeps`` sweeps.

    Returns the solution ``(hi, lo)`` and the last ``max |Δx| / max |x|`` per batch entry
    (``≤ tol`` when converged).
    """
    a = A[0]
    shape = np.broadcast_shapes(a.shape[:-2], b[0].shape[:-2])
    a = np.broadcast_to(a, shape + a.shape[-2:])
    op = _Operator((a, np.broadcast_to(A[1], a.shape)))
    b = tuple(np.broadcast_to(v, shape + b[0].shape[-2:]) for v in b)
    solve = _factored(a)
    x_hi = solve(b[0])
    x_lo = np.zeros_like(x_hi)
    correction = np.full(shape, np.inf)
    for _ in range(sweeps):
        # every entry is swept (masking would copy the prepared operator); converged ones
        # take corrections of round-off size below their own lo part
        r = residual(b, op, (x_hi, x_lo))
        dx = solve(r[0] + r[1])
        x_hi, x_lo = add((x_hi, x_lo), dx)
        size = np.max(np.abs(x_hi), axis=(-2, -1))
        correction = np.max(np.abs(dx), axis=(-2, -1)) / np.where(size > 0, size, 1.0)
        if np.all(correction <= tol):
            break
    return (x_hi, x_lo), correction
