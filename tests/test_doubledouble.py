"""Double-double arithmetic: error-free sums and products, exact residuals, refined solves."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from wavenb import _doubledouble as dd

RNG = np.random.default_rng(7)


def _frac(x: float) -> Fraction:
    return Fraction(float(x))


def test_two_sum_and_two_prod_are_exact():
    a = RNG.standard_normal(200) * 10.0 ** RNG.integers(-12, 12, 200)
    b = RNG.standard_normal(200) * 10.0 ** RNG.integers(-12, 12, 200)
    s, e = dd.two_sum(a, b)
    p, f = dd.two_prod(a, b)
    for k in range(a.size):
        assert _frac(s[k]) + _frac(e[k]) == _frac(a[k]) + _frac(b[k])
        assert _frac(p[k]) + _frac(f[k]) == _frac(a[k]) * _frac(b[k])
        assert s[k] == a[k] + b[k] and p[k] == a[k] * b[k]


def test_residual_is_accurate_beyond_double_despite_cancellation():
    m = 9
    A = RNG.standard_normal((3, m, m)) + 1j * RNG.standard_normal((3, m, m))
    A *= 10.0 ** RNG.integers(-6, 6, (3, m, m))
    x = RNG.standard_normal((3, m, 2)) + 1j * RNG.standard_normal((3, m, 2))
    b = A @ x                                   # b − A x is pure cancellation
    zero = np.zeros_like(b)
    r_hi, r_lo = dd.residual((b, zero), (A, np.zeros_like(A)), (x, np.zeros_like(x)))
    def c(z):
        return _frac(z.real), _frac(z.imag)

    for f in range(3):
        for i in range(m):
            for col in range(2):
                re, im = c(b[f, i, col])
                for k in range(m):
                    (ar, ai), (xr, xi) = c(A[f, i, k]), c(x[f, k, col])
                    re, im = re - (ar * xr - ai * xi), im - (ar * xi + ai * xr)
                got_re = _frac(r_hi[f, i, col].real) + _frac(r_lo[f, i, col].real)
                got_im = _frac(r_hi[f, i, col].imag) + _frac(r_lo[f, i, col].imag)
                size = sum(abs(c(A[f, i, k])[0]) + abs(c(A[f, i, k])[1]) for k in range(m)) \
                    * max(max(abs(v) for v in c(x[f, k, col])) for k in range(m))
                # double-double accuracy: 2^-100 of the terms, where double gives 2^-53
                assert abs(got_re - re) <= size / 2**100
                assert abs(got_im - im) <= size / 2**100


def test_refined_solve_reaches_full_accuracy_where_lu_does_not():
    # a Hilbert-like system of condition ~1e12: LU loses 12 digits, refinement none
    m = 8
    H = 1.0 / (np.arange(m)[:, None] + np.arange(m)[None, :] + 1.0) + 0j
    x_true = np.ones((m, 1), complex)
    b = H @ x_true          # rounded: the exact solution of H x = b is not quite ones
    (x, x_lo), corr = dd.refined_solve((H[None], np.zeros((1, m, m))),
                                       (b[None], np.zeros((1, m, 1))))
    assert corr[0] <= 1e-20
    r = dd.residual((b[None], np.zeros((1, m, 1), complex)), (H[None], np.zeros((1, m, m))),
                    (x, x_lo))
    assert np.max(np.abs(r[0] + r[1])) <= 1e-28
    plain = np.linalg.solve(H, b)
    assert np.max(np.abs(plain - x[0])) > 1e3 * np.max(np.abs(x_lo))


def test_dynamic_stiffness_is_double_double_accurate_on_every_pattern():
    # K, M and C with different sparsity patterns (an entry only in M, one only in C, ...):
    # every entry of D = K − ω²M + jωC is within double-double rounding of the exact value of
    # the double inputs, and the entries where all three vanish are exact zeros.
    m = 5
    K = np.zeros((m, m), complex)
    M = np.zeros((m, m), complex)
    C = np.zeros((m, m), complex)
    K[np.diag_indices(m)] = RNG.standard_normal(m) * 1e6 * (1 + 0.01j)
    M[0, 1] = M[1, 0] = 0.3
    M[2, 2] = 1.7 + 1e-3j
    C[3, 4] = 25.0
    C[2, 2] = 3.0 - 0.5j
    omega = np.array([0.0, 1.0, 3.7e2, 2.2e4])
    hi, lo = dd.dynamic_stiffness(K, M, C, omega)
    assert hi.shape == lo.shape == (omega.size, m, m)
    for f, w in enumerate(omega):
        wf = _frac(w)
        for r in range(m):
            for c in range(m):
                k, mm, cc = K[r, c], M[r, c], C[r, c]
                re = _frac(k.real) - wf * wf * _frac(mm.real) - wf * _frac(cc.imag)
                im = _frac(k.imag) - wf * wf * _frac(mm.imag) + wf * _frac(cc.real)
                got_re = _frac(hi[f, r, c].real) + _frac(lo[f, r, c].real)
                got_im = _frac(hi[f, r, c].imag) + _frac(lo[f, r, c].imag)
                scale = abs(re) + abs(im) + Fraction(1, 10**300)
                assert abs(got_re - re) <= Fraction(1, 10**28) * scale, (f, r, c)
                assert abs(got_im - im) <= Fraction(1, 10**28) * scale, (f, r, c)
                if k == mm == cc == 0:
                    assert hi[f, r, c] == 0 and lo[f, r, c] == 0


def test_large_matrices_are_factored_once_to_the_same_refined_solution(monkeypatch):
    # order FACTOR_ONCE and up reuses one LU over the sweeps; the refined result must be the
    # one that numpy's solve at every sweep gives (both converge to the rounded exact solution)
    rng = np.random.default_rng(3)
    m = dd.FACTOR_ONCE
    A = rng.standard_normal((2, m, m)) + 1j * rng.standard_normal((2, m, m))
    A[1] += 1e-9 * np.eye(m) - A[1] @ np.outer(np.ones(m), np.ones(m)) / m  # nearly singular
    b = rng.standard_normal((2, m, 1)) + 0j
    zero = (np.zeros_like(A), np.zeros_like(b))
    (x, _), corr = dd.refined_solve((A, zero[0]), (b, zero[1]))
    monkeypatch.setattr(dd, "FACTOR_ONCE", m + 1)
    (y, _), corr_y = dd.refined_solve((A, zero[0]), (b, zero[1]))
    assert np.all(corr <= 1e-20) and np.all(corr_y <= 1e-20)
    np.testing.assert_allclose(x, y, rtol=0, atol=4e-16 * np.max(np.abs(y)))


def test_a_singular_large_matrix_raises_as_numpy_does():
    m = dd.FACTOR_ONCE
    A = np.ones((1, m, m), complex)
    with pytest.raises(np.linalg.LinAlgError, match="Singular matrix"):
        dd.refined_solve((A, np.zeros_like(A)), (np.ones((1, m, 1), complex),
                                                 np.zeros((1, m, 1), complex)))
