"""Extended-precision linear solves of global FE systems (mpmath), for validation only.

Where a double-precision solve is itself in doubt (a lightly damped resonance, where the
dynamic stiffness ``D = K − ω²M`` is singular to within round-off), the references solve the
global FE equations in 30 or more significant digits.  mpmath's dense LU costs ``n³/3``
operations on Python objects; a global FE matrix is banded, so elimination that visits only
the nonzero entries does the same work in about ``n b²`` (bandwidth ``b``): 60 times less for
the 63-DOF zigzag chain.  Nothing here knows about beams, cells or waves.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["mp_dynamic_stiffness", "mp_solve"]


def mp_dynamic_stiffness(K: ArrayLike, M: ArrayLike, omega: float) -> list[list]:
    """``D = K − ω² M`` in mpmath numbers at the working precision, from double-precision input.

    Every double of ``K``, ``M`` and ``ω`` is taken exactly; only the products and sums are
    rounded, at the working precision (set it with ``mpmath.workdps``).

    Parameters
    ----------
    K : array_like, shape (n, n)
        Stiffness, complex where it carries the loss factor.
    M : array_like, shape (n, n)
        Mass (real).
    omega : float
        Angular frequency [rad/s].

    Returns
    -------
    list of list
        The ``n × n`` entries of ``D`` (``mpmath.mpc``), row by row.

    Examples
    --------
    >>> import mpmath
    >>> from wavenb.reference.extended import mp_dynamic_stiffness
    >>> with mpmath.workdps(30):
    ...     D = mp_dynamic_stiffness([[2.0 + 0.1j]], [[1.0]], 0.5)
    ...     print(D[0][0])
    (1.75 + 0.100000000000000005551115123126j)
    """
    import mpmath as mp

    K = np.asarray(K, dtype=complex)
    M = np.asarray(M)
    if K.ndim != 2 or K.shape[0] != K.shape[1] or M.shape != K.shape:
        raise ValueError(f"K and M must be square and of one shape, got {K.shape} and {M.shape}")
    if np.iscomplexobj(M) and np.any(M.imag != 0):
        raise ValueError("M must be real")
    w2 = mp.mpf(float(omega)) ** 2
    return [[mp.mpc(k.real, k.imag) - w2 * mp.mpf(m.real)
             for k, m in zip(kr, mr, strict=True)]
            for kr, mr in zip(K.tolist(), np.asarray(M, dtype=complex).tolist(), strict=True)]


def mp_solve(A: Sequence, b: Sequence):
    """Solve ``A x = b`` by Gaussian elimination with partial pivoting, on the nonzeros only.

    The arithmetic is mpmath's at the working precision (``mpmath.workdps``).  At each step the
    pivot is the entry of largest modulus in the column, among the rows left; an entry that is
    zero is never visited, so the fill of a banded matrix stays inside the band (widened by the
    row swaps) and the cost is that of a banded solve.

    Parameters
    ----------
    A : mpmath.matrix or sequence of sequences, shape (n, n)
        The matrix (numbers mpmath accepts: its own, Python's or NumPy's scalars).
    b : mpmath.matrix or sequence, length n
        The right-hand side.

    Returns
    -------
    mpmath.matrix, shape (n, 1)
        The solution.

    Raises
    ------
    ZeroDivisionError
        If a column has no nonzero entry left to pivot on (``A`` is singular in the working
        precision).

    Examples
    --------
    >>> import mpmath
    >>> from wavenb.reference.extended import mp_solve
    >>> with mpmath.workdps(30):
    ...     x = mp_solve([[0, 2], [4, 1]], [2, 9])
    >>> print(x.T)
    [2.0  1.0]
    """
    import mpmath as mp

    A = A.tolist() if isinstance(A, mp.matrix) else [list(row) for row in A]
    b = b.tolist() if isinstance(b, mp.matrix) else list(b)
    b = [v[0] if isinstance(v, list) else v for v in b]  # a column matrix's rows
    n = len(A)
    if any(len(row) != n for row in A) or len(b) != n:
        raise ValueError(f"A must be square and b as long as A, got {n} rows of lengths "
                         f"{sorted({len(row) for row in A})} and b of length {len(b)}")
    rows = [{j: mp.mpmathify(v) for j, v in enumerate(row) if v != 0} for row in A]
    rhs = [mp.mpmathify(v) for v in b]
    for k in range(n):
        below = [i for i in range(k, n) if rows[i].get(k, 0) != 0]
        if not below:
            raise ZeroDivisionError(f"mp_solve: A is singular (no pivot in column {k})")
        p = max(below, key=lambda i: abs(rows[i][k]))
        rows[k], rows[p] = rows[p], rows[k]
        rhs[k], rhs[p] = rhs[p], rhs[k]
        pivot_row, pivot = rows[k], rows[k][k]
        for i in range(k + 1, n):
            row = rows[i]
            if k not in row:
                continue
            factor = row.pop(k) / pivot
            for j, v in pivot_row.items():
                if j != k:
                    row[j] = row.get(j, 0) - factor * v
            rhs[i] -= factor * rhs[k]
    x = [mp.mpf(0)] * n
    for k in reversed(range(n)):
        row = rows[k]
        x[k] = (rhs[k] - mp.fsum(v * x[j] for j, v in row.items() if j > k)) / row[k]
    return mp.matrix(x)
