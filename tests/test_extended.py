"""The extended-precision sparse solve of the references agrees with mpmath's dense LU."""

from __future__ import annotations

from fractions import Fraction

import mpmath
import numpy as np
import pytest

from wavenb.reference.extended import mp_dynamic_stiffness, mp_solve


def _banded(rng: np.random.Generator, n: int, band: int) -> np.ndarray:
    a = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    rows, cols = np.indices((n, n))
    return np.where(np.abs(rows - cols) <= band, a, 0)


@pytest.mark.parametrize(("n", "band"), [(2, 1), (5, 4), (24, 3), (40, 6)])
def test_solution_is_mpmaths_dense_lu_to_the_working_precision(n: int, band: int) -> None:
    rng = np.random.default_rng(n)
    a = _banded(rng, n, band)
    a[0, 0] = 0.0  # the first step must pivot
    b = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    with mpmath.workdps(40):
        dense = mpmath.matrix([[mpmath.mpc(complex(v)) for v in row] for row in a.tolist()])
        x = mp_solve(dense, b.tolist())
        reference = mpmath.lu_solve(dense, mpmath.matrix(b.tolist()))
        assert x.rows == n and x.cols == 1
        assert mpmath.norm(x - reference) <= mpmath.mpf(10) ** -36 * mpmath.norm(reference)
        # and it solves the system: residual at the working precision
        assert mpmath.norm(dense * x - mpmath.matrix(b.tolist())) <= mpmath.mpf(10) ** -36


def test_solution_is_exact_where_the_arithmetic_is() -> None:
    # integer data with an exact rational solution: at 50 digits it is met to the last digits
    a = [[0, 2, 0], [4, 1, 0], [0, 3, 5]]
    b = [2, 9, 13]
    x_exact = [Fraction(2), Fraction(1), Fraction(2)]
    with mpmath.workdps(50):
        x = mp_solve(a, b)
        for got, want in zip(x, x_exact, strict=True):
            assert abs(got - mpmath.mpf(want.numerator) / want.denominator) <= mpmath.mpf(10) ** -48


def test_a_singular_matrix_is_refused() -> None:
    with pytest.raises(ZeroDivisionError, match=r"A is singular \(no pivot in column 1\)"):
        mp_solve([[1, 2], [2, 4]], [1, 1])   # after elimination column 1 is zero


def test_shapes_are_checked() -> None:
    with pytest.raises(ValueError, match=r"A must be square and b as long as A"):
        mp_solve([[1, 2]], [1])
    with pytest.raises(ValueError, match=r"A must be square and b as long as A"):
        mp_solve([[1, 0], [0, 1]], [1, 2, 3])


def test_dynamic_stiffness_takes_the_doubles_exactly() -> None:
    K = np.array([[2.0 + 0.1j, -1.0], [-1.0, 3.0]])
    M = np.array([[1.0, 0.25], [0.25, 2.0]])
    with mpmath.workdps(60):
        D = mp_dynamic_stiffness(K, M, 0.3)
        w2 = mpmath.mpf(0.3) ** 2   # the double 0.3, squared at 60 digits
        for r in range(2):
            for c in range(2):
                want = mpmath.mpc(K[r, c].real, K[r, c].imag) - w2 * mpmath.mpf(M[r, c])
                assert D[r][c] == want
        assert D[0][0].imag == mpmath.mpf(0.1)   # the double 0.1, not the decimal 0.1
    with pytest.raises(ValueError, match=r"K and M must be square and of one shape"):
        mp_dynamic_stiffness(np.eye(2), np.eye(3), 1.0)
    with pytest.raises(ValueError, match=r"M must be real"):
        mp_dynamic_stiffness(np.eye(2), 1j * np.eye(2), 1.0)
