"""Tests of the exact continuous Euler–Bernoulli reference (wavenb.continuous)."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

import wavenb as wn
from wavenb import PowerLaw
from wavenb import reference as cont
from wavenb.control import fit_power_law_array

EI = 2.0e6
RHOA = 89.0
L = 0.4
EPS = 1.0e-7
K1 = 1.0e5
K2 = 1.0e5
J4 = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.eye(2), np.zeros((2, 2))]])


def omega_for_kl(kl: np.ndarray | float, length: float = L) -> np.ndarray:
    """Angular frequency giving wavenumber·length = kl for the paper's beam."""
    return (np.asarray(kl, dtype=float) / length) ** 2 * np.sqrt(EI / RHOA)


def rel_err(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


# ---------------------------------------------------------------------------------------------
# Wavenumber and eigenvalues
# ---------------------------------------------------------------------------------------------


def test_wavenumber_dispersion_and_damping_sign() -> None:
    w = np.logspace(0, 5, 11)
    k = cont.wavenumber(w, EI, RHOA)
    assert k.shape == w.shape
    np.testing.assert_allclose(EI * k**4, w**2 * RHOA, rtol=1e-13)
    np.testing.assert_allclose(k.imag, 0, atol=0)
    kd = cont.wavenumber(w, EI * (1 + 1j * 0.01), RHOA)
    assert np.all(kd.real > 0) and np.all(kd.imag < 0)
    lam1, lam2 = cont.wave_eigenvalues(w, EI * (1 + 1j * 0.01), RHOA, L)
    assert np.all(np.abs(lam1) < 1) and np.all(np.abs(lam2) < 1)
    assert np.all(np.abs(lam1) > np.abs(lam2))  # λ1 is the larger one (the README's wave order)


def test_wave_eigenvalues_values_and_shape() -> None:
    w = np.array([[10.0, 100.0], [1e3, 1e4]])
    lam1, lam2 = cont.wave_eigenvalues(w, EI, RHOA, L)
    k = cont.wavenumber(w, EI, RHOA)
    assert lam1.shape == w.shape
    np.testing.assert_allclose(lam1, np.exp(-1j * k * L), rtol=1e-14)
    np.testing.assert_allclose(lam2, np.exp(-k * L), rtol=1e-14)
    np.testing.assert_allclose(np.abs(lam1), 1.0, rtol=1e-14)


def test_real_jordan_on_imaginary_axis() -> None:
    w = np.logspace(0, 5, 17)
    lam1, lam2 = cont.wave_eigenvalues(w, EI, RHOA, L)
    l1s, l2s = cont.real_jordan_eigenvalues(1j * w, EI, RHOA, L)
    np.testing.assert_allclose(l1s, lam1, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(l2s, lam2, rtol=1e-12, atol=1e-300)
    alpha, beta = cont.real_jordan_alpha_beta(1j * w, EI, RHOA, L)
    np.testing.assert_allclose(alpha + 1j * beta, lam1, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(alpha - 1j * beta, lam2, rtol=1e-12, atol=1e-14)
    E = cont.real_jordan_propagation(w, EI, RHOA, L)
    np.testing.assert_allclose(E[..., 0, 0], alpha, atol=1e-14)
    np.testing.assert_allclose(E[..., 1, 0], beta, atol=1e-14)
    np.testing.assert_allclose(E[..., 0, 1], -beta, atol=1e-14)
    diag = np.zeros(w.shape + (2, 2), dtype=complex)
    diag[..., 0, 0], diag[..., 1, 1] = lam1, lam2
    Q, Q_inv = wn.conventions.Q_TILDE, wn.conventions.Q_TILDE_INV
    np.testing.assert_allclose(E, Q_inv @ diag @ Q, atol=1e-14)


@settings(max_examples=60, deadline=None)
@given(
    st.floats(min_value=-1e5, max_value=1e5, allow_nan=False),
    st.floats(min_value=1.0, max_value=1e5),
)
def test_reality_condition_eq9(sigma_re: float, w: float) -> None:
    s = sigma_re + 1j * w
    alpha, beta = cont.real_jordan_alpha_beta(s, EI, RHOA, L)
    alpha_c, beta_c = cont.real_jordan_alpha_beta(np.conj(s), EI, RHOA, L)
    scale = max(abs(alpha), abs(beta), 1e-300)
    assert abs(alpha_c - np.conj(alpha)) <= 1e-12 * scale
    assert abs(beta_c - np.conj(beta)) <= 1e-12 * scale
    lam1, lam2 = cont.real_jordan_eigenvalues(s, EI, RHOA, L)
    lam1_c, lam2_c = cont.real_jordan_eigenvalues(np.conj(s), EI, RHOA, L)
    # eq. (9) fails for λ1: its conjugate is λ2 at the conjugate point
    assert abs(np.conj(lam1) - lam2_c) <= 1e-12 * max(abs(lam1), 1e-300)
    assert abs(np.conj(lam2) - lam1_c) <= 1e-12 * max(abs(lam2), 1e-300)


def test_eq9_fails_for_lambda1_on_axis() -> None:
    w = np.array([10.0, 1e3, 3e4])
    lam1_p, _ = cont.real_jordan_eigenvalues(1j * w, EI, RHOA, L)
    lam1_m, lam2_m = cont.real_jordan_eigenvalues(-1j * w, EI, RHOA, L)
    assert np.all(np.abs(np.conj(lam1_p) - lam1_m) > 1e-3)
    np.testing.assert_allclose(np.conj(lam1_p), lam2_m, rtol=1e-12)


def test_alpha_beta_real_for_real_s() -> None:
    s = np.logspace(-2, 5, 9)
    alpha, beta = cont.real_jordan_alpha_beta(s, EI, RHOA, L)
    np.testing.assert_allclose(alpha.imag, 0, atol=1e-300)
    np.testing.assert_allclose(beta.imag, 0, atol=1e-300)


# ---------------------------------------------------------------------------------------------
# Wave basis and transfer matrix
# ---------------------------------------------------------------------------------------------


def test_wave_basis_structure() -> None:
    w = np.array([5.0, 500.0, 5e4])
    Y = cont.wave_basis(w, EI, RHOA)
    k = cont.wavenumber(w, EI, RHOA)
    assert Y.shape == (3, 4, 4)
    np.testing.assert_array_equal(Y[:, 0, :], 1.0)
    ikx = np.array([-1j, -1, 1j, 1])  # d/dx of each column divided by k
    for col in range(4):
        d = ikx[col] * k
        np.testing.assert_allclose(Y[:, 1, col], d, rtol=1e-14)
        np.testing.assert_allclose(Y[:, 2, col], EI * d**3, rtol=1e-14)  # V = EI y'''
        np.testing.assert_allclose(Y[:, 3, col], -EI * d**2, rtol=1e-14)  # M = −EI y''


@pytest.mark.parametrize("eps", [0.0, EPS, 0.05])
def test_wave_basis_diagonalises_transfer_matrix(eps: float) -> None:
    w = omega_for_kl(np.array([0.05, 0.5, 1.0, 2.0, 3.0]))
    EIc = EI * (1 + 1j * eps)
    T = cont.span_transfer_matrix(w, EIc, RHOA, L)
    Y = cont.wave_basis(w, EIc, RHOA)
    lam1, lam2 = cont.wave_eigenvalues(w, EIc, RHOA, L)
    lam = np.stack([lam1, lam2, 1 / lam1, 1 / lam2], -1)
    np.testing.assert_allclose(T @ Y, Y * lam[..., None, :], rtol=1e-12, atol=1e-9 * EI)
    T2 = Y @ (lam[..., :, None] * np.linalg.inv(Y))
    for a, b in zip(T, T2, strict=True):
        assert rel_err(a, b) < 1e-10


def test_real_jordan_basis_block_diagonalises() -> None:
    w = omega_for_kl(np.array([0.3, 1.0, 2.5]))
    T = cont.span_transfer_matrix(w, EI, RHOA, L)
    Yt = cont.real_jordan_basis(w, EI, RHOA)
    Lt = np.linalg.solve(Yt, T @ Yt)
    E = cont.real_jordan_propagation(w, EI, RHOA, L)
    np.testing.assert_allclose(Lt[..., :2, :2], E, atol=1e-9)
    np.testing.assert_allclose(Lt[..., 2:, 2:], np.linalg.inv(E), atol=1e-8)
    np.testing.assert_allclose(Lt[..., :2, 2:], 0, atol=1e-9)
    np.testing.assert_allclose(Lt[..., 2:, :2], 0, atol=1e-9)
    Q = np.zeros((4, 4), dtype=complex)
    Q[:2, :2] = Q[2:, 2:] = wn.conventions.Q_TILDE
    np.testing.assert_allclose(Yt, cont.wave_basis(w, EI, RHOA) @ Q)


@pytest.mark.parametrize("eps", [0.0, EPS, 0.1])
def test_transfer_matrix_det_and_symplectic(eps: float) -> None:
    kl = np.array([0.0, 1e-3, 0.5, 1.4, 1.42, 3.0, 6.0, 10.0])
    w = omega_for_kl(kl)
    T = cont.span_transfer_matrix(w, EI * (1 + 1j * eps), RHOA, L)
    norms = np.max(np.abs(T), axis=(-1, -2))
    # inherent cancellation grows like ‖T‖²·eps
    det = np.linalg.det(T)
    assert np.all(np.abs(det - 1) <= 1e-13 * norms**2)
    sym = np.swapaxes(T, -1, -2) @ J4 @ T - J4
    assert np.all(np.max(np.abs(sym), axis=(-1, -2)) <= 1e-13 * norms**2)


def test_transfer_matrix_static_limit() -> None:
    T = cont.span_transfer_matrix(0.0, EI, RHOA, L)
    expected = np.array(
        [
            [1, L, L**3 / (6 * EI), -(L**2) / (2 * EI)],
            [0, 1, L**2 / (2 * EI), -L / EI],
            [0, 0, 1, 0],
            [0, 0, -L, 1],
        ]
    )
    np.testing.assert_allclose(T, expected, rtol=1e-15, atol=0)


def test_transfer_matrix_semigroup() -> None:
    w = omega_for_kl(np.array([0.7, 2.0, 4.0]))
    T1 = cont.span_transfer_matrix(w, EI, RHOA, 0.15)
    T2 = cont.span_transfer_matrix(w, EI, RHOA, 0.25)
    T = cont.span_transfer_matrix(w, EI, RHOA, 0.4)
    for a, b in zip(T2 @ T1, T, strict=True):
        assert rel_err(a, b) < 1e-13


@pytest.mark.parametrize("z", [1e-6, 0.5, 3.99, 4.01, 30.0, 1e3, -2.0, 5.0 + 5.0j])
def test_krylov_functions_against_mpmath(z: complex) -> None:
    mpmath.mp.dps = 40
    K = cont.krylov_functions(np.array([z]))
    zz = mpmath.mpc(z)
    for m in range(4):
        ref = mpmath.nsum(lambda n, m=m: zz**n / mpmath.factorial(4 * n + m), [0, mpmath.inf])
        assert abs(complex(ref) - K[m][0]) <= 1e-14 * abs(complex(ref))


# ---------------------------------------------------------------------------------------------
# Dynamic stiffness
# ---------------------------------------------------------------------------------------------


def fe_matrices(EIc: complex, rhoA: float, length: float) -> tuple[np.ndarray, np.ndarray]:
    l_ = length
    M = (
        rhoA
        * l_
        / 420
        * np.array(
            [
                [156, 22 * l_, 54, -13 * l_],
                [22 * l_, 4 * l_**2, 13 * l_, -3 * l_**2],
                [54, 13 * l_, 156, -22 * l_],
                [-13 * l_, -3 * l_**2, -22 * l_, 4 * l_**2],
            ]
        )
    )
    K = (
        2
        * EIc
        / l_**3
        * np.array(
            [
                [6, 3 * l_, -6, 3 * l_],
                [3 * l_, 2 * l_**2, -3 * l_, l_**2],
                [-6, -3 * l_, 6, -3 * l_],
                [3 * l_, l_**2, -3 * l_, 2 * l_**2],
            ]
        )
    )
    return M, K


def stiffness_from_transfer(T: np.ndarray) -> np.ndarray:
    A, B, C, D = T[..., :2, :2], T[..., :2, 2:], T[..., 2:, :2], T[..., 2:, 2:]
    Bi = np.linalg.inv(B)
    top = np.concatenate([-Bi @ A, Bi], -1)
    bot = np.concatenate([-(C - D @ Bi @ A), -D @ Bi], -1)
    return np.concatenate([top, bot], -2)


def mp_dynamic_stiffness(kl: mpmath.mpf, EIc: float, length: float) -> np.ndarray:
    """High-precision reference from the trigonometric closed form."""
    mpmath.mp.dps = 50
    x = mpmath.mpf(kl)
    k = x / length
    c, s, ch, sh = mpmath.cos(x), mpmath.sin(x), mpmath.cosh(x), mpmath.sinh(x)
    d = 1 - c * ch
    z11 = k**3 * (c * sh + s * ch) / d
    z12 = k**2 * s * sh / d
    z13 = -(k**3) * (s + sh) / d
    z14 = k**2 * (ch - c) / d
    z22 = k * (s * ch - c * sh) / d
    z24 = k * (sh - s) / d
    Z = [
        [z11, z12, z13, z14],
        [z12, z22, -z14, z24],
        [z13, -z14, z11, -z12],
        [z14, z24, -z12, z22],
    ]
    return EIc * np.array([[float(v) for v in row] for row in Z])


@pytest.mark.parametrize("kl", [1e-3, 0.3, 1.0, 1.41, 1.42, 2.0, 4.0, 6.0, 20.0, 301.0])
def test_dynamic_stiffness_against_mpmath(kl: float) -> None:
    w = omega_for_kl(kl)
    Z = cont.span_dynamic_stiffness(w, EI, RHOA, L)
    # reference at the kl actually represented by the float ω (the entries are oscillatory)
    kl_exact = mpmath.sqrt(mpmath.mpf(float(w))) * (mpmath.mpf(RHOA) / EI) ** 0.25 * L
    ref = mp_dynamic_stiffness(kl_exact, EI, L)
    assert rel_err(Z, ref) < 2e-13
    np.testing.assert_allclose(Z.imag, 0, atol=0)


def test_dynamic_stiffness_symmetric_and_from_transfer() -> None:
    w = omega_for_kl(np.array([0.2, 1.0, 2.0, 3.5]))
    for eps in (0.0, 0.02):
        EIc = EI * (1 + 1j * eps)
        Z = cont.span_dynamic_stiffness(w, EIc, RHOA, L)
        np.testing.assert_allclose(Z, np.swapaxes(Z, -1, -2), rtol=0, atol=0)
        Zt = stiffness_from_transfer(cont.span_transfer_matrix(w, EIc, RHOA, L))
        for a, b in zip(Z, Zt, strict=True):
            assert rel_err(a, b) < 1e-11


def test_dynamic_stiffness_low_frequency_limit_is_fe() -> None:
    M, K = fe_matrices(EI * (1 + 1j * EPS), RHOA, L)
    Z0 = cont.span_dynamic_stiffness(0.0, EI * (1 + 1j * EPS), RHOA, L)
    np.testing.assert_allclose(Z0, K, rtol=1e-14, atol=1e-14 * abs(K).max())
    # Z = K − ω² M + O(ω⁴): the consistent mass matrix is the first-order term
    for w in (1.0, 10.0, 100.0):
        Z = cont.span_dynamic_stiffness(w, EI, RHOA, L)
        M_est = (K.real - Z.real) / w**2
        np.testing.assert_allclose(M_est, M, rtol=0, atol=5e-5 * w**2 * abs(M).max())


def test_dynamic_stiffness_high_kl_finite() -> None:
    w = omega_for_kl(np.array([50.0, 500.0, 5000.0]))
    Z = cont.span_dynamic_stiffness(w, EI * (1 + 1j * EPS), RHOA, L)
    assert np.all(np.isfinite(Z))


def test_clamped_clamped_count_matches_roots() -> None:
    roots = [
        brentq(lambda x: np.cos(x) - 1 / np.cosh(x), (n + 0.1) * np.pi, (n + 0.9) * np.pi)
        for n in range(1, 12)
    ]
    kl = np.linspace(0.01, 37.0, 20001)
    count = cont.clamped_clamped_count(omega_for_kl(kl), EI, RHOA, L)
    expected = np.searchsorted(np.array(roots), kl)
    np.testing.assert_array_equal(count, expected)


# ---------------------------------------------------------------------------------------------
# Power flow
# ---------------------------------------------------------------------------------------------


def test_time_averaged_power_of_waves() -> None:
    w = np.array([10.0, 1e3, 1e4])
    Y = cont.wave_basis(w, EI, RHOA)
    k = cont.wavenumber(w, EI, RHOA).real
    P = wn.conventions.time_averaged_power(w, Y, axis=-2)
    assert P.shape == (3, 4)
    np.testing.assert_allclose(P[:, 0], w * EI * k**3, rtol=1e-13)
    np.testing.assert_allclose(P[:, 2], -w * EI * k**3, rtol=1e-13)
    np.testing.assert_allclose(P[:, [1, 3]] / P[:, [0]], 0, atol=1e-12)
    # one state per frequency, shape (..., 4)
    P0 = wn.conventions.time_averaged_power(w, Y[..., :, 0])
    np.testing.assert_allclose(P0, P[:, 0])
    # superposition of a right- and a left-going propagating wave
    b, a = 0.7 - 0.2j, 0.3j
    Pm = wn.conventions.time_averaged_power(w, b * Y[..., 0] + a * Y[..., 2])
    np.testing.assert_allclose(Pm, (abs(b) ** 2 - abs(a) ** 2) * w * EI * k**3, rtol=1e-12)


def test_time_averaged_power_evanescent_pair_and_errors() -> None:
    w = np.array([100.0])
    Y = cont.wave_basis(w, EI, RHOA)
    k = cont.wavenumber(w, EI, RHOA).real
    # a decaying/growing evanescent pair carries power (Mace 1984): P = 2 ω EI k³ Im(b conj a)
    b, a = 1.0, 1j
    P = wn.conventions.time_averaged_power(w, b * Y[..., 1] + a * Y[..., 3])
    np.testing.assert_allclose(abs(P), 2 * w * EI * k**3, rtol=1e-12)
    with pytest.raises(ValueError, match=r"state must have an even length"):
        wn.conventions.time_averaged_power(w, np.ones((1, 3)))


# ---------------------------------------------------------------------------------------------
# Boundary scattering
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("eps", [0.0, EPS, 0.05])
def test_free_end_scattering_closed_forms(eps: float) -> None:
    w = np.logspace(0, 5, 13)
    EIc = EI * (1 + 1j * eps)
    k = cont.wavenumber(w, EIc, RHOA)
    c = cont.free_end_scattering(w, EIc, RHOA, basis="complex")
    S_mace = np.array([[-1j, 1 + 1j], [1 - 1j, 1j]])
    np.testing.assert_allclose(c.S, np.broadcast_to(S_mace, c.S.shape), atol=1e-14)
    v = -(1 + 1j) / (2 * EIc * k**3)
    np.testing.assert_allclose(c.V, np.stack([v, v], -1), rtol=1e-13)
    np.testing.assert_allclose(c.J, np.broadcast_to([2 - 2j, 2 + 2j], c.J.shape), atol=1e-13)
    np.testing.assert_allclose(c.G, -(1 + 1j) / (EIc * k**3), rtol=1e-13)
    np.testing.assert_allclose(c.G, 2 / (EIc * k**3 * (-1 + 1j)), rtol=1e-13)

    r = cont.free_end_scattering(w, EIc, RHOA, basis="real_jordan")
    assert r.basis == "real_jordan" and c.basis == "complex"
    np.testing.assert_allclose(r.S, np.broadcast_to([[1, 2], [0, -1]], r.S.shape), atol=1e-14)
    np.testing.assert_allclose(r.V[..., 0], v, rtol=1e-13)
    np.testing.assert_allclose(r.V[..., 1], 0, atol=1e-13 * abs(v).max())
    np.testing.assert_allclose(r.J, np.broadcast_to([4, 4], r.J.shape), atol=1e-13)
    np.testing.assert_allclose(r.G, c.G, rtol=1e-14)


def test_free_end_scattering_satisfies_boundary_condition() -> None:
    rng = np.random.default_rng(1)
    w = np.array([3.0, 300.0, 3e4])
    a = rng.normal(size=(3, 2)) + 1j * rng.normal(size=(3, 2))
    # force of the same order as the wave forces EI k³·|a|, so the check is not cancellation
    u = (rng.normal(size=3) + 1j * rng.normal(size=3)) * EI * cont.wavenumber(w, EI, RHOA) ** 3
    for basis, Ymat in (
        ("complex", cont.wave_basis(w, EI, RHOA)),
        ("real_jordan", cont.real_jordan_basis(w, EI, RHOA)),
    ):
        sc = cont.free_end_scattering(w, EI, RHOA, basis=basis)
        b = (sc.S @ a[..., None])[..., 0] + sc.V * u[:, None]
        state = (Ymat @ np.concatenate([b, a], -1)[..., None])[..., 0]
        np.testing.assert_allclose(
            state[:, 2:] / u[:, None], np.broadcast_to([1, 0], (3, 2)), atol=1e-12
        )
        y0 = np.sum(sc.J * a, -1) + sc.G * u
        np.testing.assert_allclose(state[:, 0], y0, rtol=1e-12)


def test_free_end_energy_conservation() -> None:
    """Undamped, u = 0: the reflected propagating power equals the incident one."""
    w = np.array([50.0, 5e3])
    sc = cont.free_end_scattering(w, EI, RHOA, basis="complex")
    a = np.array([1.0, 0.0])  # unit incident propagating wave
    b = sc.S @ a
    np.testing.assert_allclose(np.abs(b[..., 0]), 1.0, rtol=1e-14)


def test_free_end_power_laws_match_frequency_response() -> None:
    w = np.logspace(0, 5, 9)
    sc = cont.free_end_scattering(w, EI, RHOA, basis="real_jordan")
    raw = cont.free_end_power_laws(EI, RHOA)
    laws = wn.FittedModel.from_power_laws(raw)
    s = 1j * w
    for i in range(2):
        np.testing.assert_allclose(
            sc.V[:, i] / np.abs(sc.V[:, 0]), laws.V[i](s) / np.abs(sc.V[:, 0]), atol=1e-12
        )
        np.testing.assert_allclose(sc.J[:, i], laws.J[i](s), rtol=1e-12)
        for j in range(2):
            np.testing.assert_allclose(sc.S[:, i, j], laws.S[i][j](s), atol=1e-13)
    np.testing.assert_allclose(sc.G, laws.G(s), rtol=1e-12)
    v = 1 / (np.sqrt(2) * EI**0.25 * RHOA**0.75)
    assert laws.V[0] == PowerLaw(v, -1.5)
    assert raw["V"][0] == {"coefficient": v, "exponent": -1.5}
    assert laws.G.coefficient == pytest.approx(2 * v, rel=1e-15)
    assert laws.V[0].coefficient == pytest.approx(6.48911e-4, rel=1e-5)
    assert laws.G.coefficient == pytest.approx(1.297822e-3, rel=1e-5)


def test_fit_recovers_exact_continuous_power_laws() -> None:
    w = 2 * np.pi * np.logspace(0, 4, 400)
    sc = cont.free_end_scattering(w, EI, RHOA, basis="real_jordan")
    raw = cont.free_end_power_laws(EI, RHOA)
    laws = wn.FittedModel.from_power_laws(raw)
    fv = fit_power_law_array(w, sc.V, (1.0, 1e3), zero_atol=1e-15)
    assert fv[1].is_zero
    fg = fit_power_law_array(w, sc.G, (1.0, 1e3))
    fs = fit_power_law_array(w, sc.S, (1.0, 1e3))
    assert fv[0].power_law.exponent == pytest.approx(-1.5, abs=1e-10)
    assert fv[0].power_law.coefficient == pytest.approx(laws.V[0].coefficient, rel=1e-10)
    assert fg.power_law.coefficient == pytest.approx(laws.G.coefficient, rel=1e-10)
    assert fs[0][1].power_law.coefficient == pytest.approx(2.0, rel=1e-10)
    assert fs[1][1].power_law.coefficient == pytest.approx(-1.0, rel=1e-10)


@pytest.mark.parametrize("end", ["left", "right"])
def test_clamped_end_reflection(end: str) -> None:
    w = np.array([1.0, 1e3, 1e5])
    Y = cont.wave_basis(w, EI * (1 + 1j * EPS), RHOA)
    R = cont.clamped_end_reflection(w, EI * (1 + 1j * EPS), RHOA, end=end, basis="complex")
    np.testing.assert_allclose(
        R, np.broadcast_to([[-1j, -1 - 1j], [-1 + 1j, 1j]], R.shape), atol=1e-13
    )
    inc = np.array([0.3 + 0.1j, -0.5j])
    ref = R @ inc
    waves = np.concatenate([ref, np.broadcast_to(inc, ref.shape)], -1)
    if end == "right":
        waves = np.concatenate([np.broadcast_to(inc, ref.shape), ref], -1)
    q = (Y @ waves[..., None])[..., :2, 0]
    np.testing.assert_allclose(q, 0, atol=1e-14)
    Rt = cont.clamped_end_reflection(w, EI, RHOA, end=end)
    np.testing.assert_allclose(Rt, np.broadcast_to([[-1, 0], [-2, 1]], Rt.shape), atol=1e-13)


def test_basis_and_end_validation() -> None:
    with pytest.raises(ValueError, match=r"basis must be"):
        cont.free_end_scattering(1.0, EI, RHOA, basis="jordan")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"end must be"):
        cont.clamped_end_reflection(1.0, EI, RHOA, end="middle")  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------------
# Natural frequencies of uniform beams
# ---------------------------------------------------------------------------------------------


def test_clamped_free_roots() -> None:
    f = cont.clamped_free_natural_frequencies(EI, RHOA, 1.0, 30)
    beta = np.sqrt(2 * np.pi * f / np.sqrt(EI / RHOA))
    known = [1.8751040687119611, 4.6940911329741746, 7.8547574382376126, 10.995540734875467]
    np.testing.assert_allclose(beta[:4], known, rtol=1e-14)
    np.testing.assert_allclose((np.cos(beta) + 1 / np.cosh(beta)) / beta, 0, atol=1e-15)
    np.testing.assert_allclose(beta[10:], (2 * np.arange(11, 31) - 1) * np.pi / 2, rtol=1e-12)
    assert np.all(np.diff(f) > 0)
    with pytest.raises(ValueError, match=r"n must be a positive integer"):
        cont.clamped_free_natural_frequencies(EI, RHOA, 1.0, 0)


def test_winkler_frequencies() -> None:
    f0 = cont.clamped_free_natural_frequencies(EI, RHOA, 4.0, 6)
    np.testing.assert_allclose(
        cont.winkler_clamped_free_natural_frequencies(EI, RHOA, 4.0, 0, 6), f0)
    kf = K1 / L
    fw = cont.winkler_clamped_free_natural_frequencies(EI, RHOA, 4.0, kf, 6)
    np.testing.assert_allclose((2 * np.pi * fw) ** 2, (2 * np.pi * f0) ** 2 + kf / RHOA)


# ---------------------------------------------------------------------------------------------
# Multispan beam
# ---------------------------------------------------------------------------------------------


def global_receptance(w: float, EIc: complex, n_spans: int, k1: float, k2: float) -> complex:
    """Brute force: assemble the exact global dynamic stiffness, clamp node N, solve."""
    ndof = 2 * (n_spans + 1)
    Kg = np.zeros((ndof, ndof), dtype=complex)
    Z = cont.span_dynamic_stiffness(w, EIc, RHOA, L)
    for e in range(n_spans):
        Kg[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += Z
    for node in range(1, n_spans):
        Kg[2 * node, 2 * node] += k1
        Kg[2 * node + 1, 2 * node + 1] += k2
    Kr = Kg[:-2, :-2]
    rhs = np.zeros(ndof - 2, dtype=complex)
    rhs[0] = 1.0
    return complex(np.linalg.solve(Kr, rhs)[0])


def global_dense_stiffness(w: float, n_spans: int, k1: float, k2: float) -> np.ndarray:
    ndof = 2 * (n_spans + 1)
    Kg = np.zeros((ndof, ndof))
    Z = cont.span_dynamic_stiffness(w, EI, RHOA, L).real
    for e in range(n_spans):
        Kg[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += Z
    for node in range(1, n_spans):
        Kg[2 * node, 2 * node] += k1
        Kg[2 * node + 1, 2 * node + 1] += k2
    return Kg[:-2, :-2]


@pytest.mark.parametrize("n_spans", [1, 2, 3, 5])
def test_multispan_receptance_against_global_solve(n_spans: int) -> None:
    w = 2 * np.pi * np.array([3.0, 47.0, 333.0, 1234.0, 4321.0])
    EIc = EI * (1 + 1j * 1e-3)
    H = cont.multispan_free_end_receptance(w, EI, RHOA, L, n_spans, K1, K2, eps=1e-3)
    Hw = cont.multispan_free_end_receptance(w, EI, RHOA, L, n_spans, K1, K2, eps=1e-3,
                                            method="wave")
    ref = np.array([global_receptance(wi, EIc, n_spans, K1, K2) for wi in w])
    np.testing.assert_allclose(H, ref, rtol=1e-10, atol=0)
    np.testing.assert_allclose(Hw, ref, rtol=1e-9, atol=0)


def test_multispan_static_limit_cantilever() -> None:
    for n_spans, span in ((1, 4.0), (10, 0.4)):
        H = cont.multispan_free_end_receptance(1e-6, EI, RHOA, span, n_spans, 0.0, 0.0)
        assert H.real == pytest.approx((n_spans * span) ** 3 / (3 * EI), rel=1e-12)
        assert abs(H.imag) < 1e-12 * H.real
    # damping: static compliance / (1 + jε)
    H = cont.multispan_free_end_receptance(0.0, EI, RHOA, 4.0, 1, 0.0, 0.0, eps=0.01)
    assert H == pytest.approx(4.0**3 / (3 * EI * (1 + 0.01j)), rel=1e-13)


def test_multispan_static_with_deflection_spring() -> None:
    """Two spans, spring k1 at the middle node: static tip compliance by hand."""
    a, EIv, k = 0.4, EI, 3e6
    H = cont.multispan_free_end_receptance(0.0, EIv, RHOA, a, 2, k, 0.0)
    # propped cantilever: tip load P at x = 0, spring at x = a, clamp at x = 2a.
    # Superposition: unit load at tip and spring force R at x = a on the cantilever of 2a.
    Lb = 2 * a
    d_tt = Lb**3 / (3 * EIv)  # tip deflection per tip load
    d_aa = a**3 / (3 * EIv)  # deflection at x = a per load at a (distance a from the clamp)
    d_ta = a**3 / (3 * EIv) + a**2 / (2 * EIv) * a  # tip deflection per load at a
    R = -d_ta / (d_aa + 1 / k)  # spring force on the beam per unit tip load
    assert H.real == pytest.approx(d_tt + R * d_ta, rel=1e-12)


def test_multispan_long_damped_beam_tends_to_semi_infinite() -> None:
    w = 2 * np.pi * np.array([2e3, 5e3, 1e4])
    eps = 0.2
    H = cont.multispan_free_end_receptance(w, EI, RHOA, L, 60, 0.0, 0.0, eps=eps)
    G = cont.free_end_scattering(w, EI * (1 + 1j * eps), RHOA).G
    np.testing.assert_allclose(H, G, rtol=1e-8, atol=0)


def test_multispan_stable_for_many_spans_and_high_kl() -> None:
    w = 2 * np.pi * np.logspace(0, 5, 301)
    H = cont.multispan_free_end_receptance(w, EI, RHOA, L, 400, K1, K2, eps=EPS)
    Hw = cont.multispan_free_end_receptance(w, EI, RHOA, L, 400, K1, K2, eps=EPS, method="wave")
    assert np.all(np.isfinite(H))
    hi = w > 2 * np.pi * 20
    np.testing.assert_allclose(Hw[hi], H[hi], rtol=1e-6, atol=0)
    # passivity of a damped structure: the receptance has a negative imaginary part
    assert np.all(H.imag < 0)


def test_multispan_receptance_shapes_and_validation() -> None:
    w = np.full((2, 3), 100.0)
    H = cont.multispan_free_end_receptance(w, EI, RHOA, L, 3, K1, K2)
    assert H.shape == (2, 3)
    K0 = cont.multispan_condensed_stiffness(w, EI, RHOA, L, 3, K1, K2)
    assert K0.shape == (2, 3, 2, 2)
    np.testing.assert_allclose(K0, np.swapaxes(K0, -1, -2), rtol=1e-12)
    with pytest.raises(ValueError, match=r"n_spans must be a positive integer"):
        cont.multispan_free_end_receptance(w, EI, RHOA, L, 0, K1, K2)
    with pytest.raises(ValueError, match=r"span_length must be positive"):
        cont.multispan_free_end_receptance(w, EI, RHOA, -L, 2, K1, K2)
    with pytest.raises(ValueError, match=r"method must be"):
        cont.multispan_free_end_receptance(w, EI, RHOA, L, 2, K1, K2, method="x")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"n must be a positive integer"):
        cont.multispan_natural_frequencies(EI, RHOA, L, 2, K1, K2, 0)


def test_multispan_single_span_is_clamped_free() -> None:
    f = cont.multispan_natural_frequencies(EI, RHOA, 4.0, 1, 0.0, 0.0, 8)
    np.testing.assert_allclose(f, cont.clamped_free_natural_frequencies(EI, RHOA, 4.0, 8),
                               rtol=5e-15)
    # an unsupported beam cut into spans is still the uniform clamped-free beam; up to kL ≈ 120,
    # where the zeros and poles of the end stiffness are within e^{−kL} (the wave polish is
    # needed for machine precision)
    f10 = cont.multispan_natural_frequencies(EI, RHOA, L, 10, 0.0, 0.0, 40)
    np.testing.assert_allclose(
        f10, cont.clamped_free_natural_frequencies(EI, RHOA, 10 * L, 40), rtol=5e-15
    )


@pytest.mark.parametrize("n_spans", [2, 4, 10])
def test_multispan_natural_frequencies_are_global_singularities(n_spans: int) -> None:
    f = cont.multispan_natural_frequencies(EI, RHOA, L, n_spans, K1, K2, 10)
    assert np.all(np.diff(f) > 0)
    for fi in f:
        s = np.linalg.svd(global_dense_stiffness(2 * np.pi * fi, n_spans, K1, K2), compute_uv=False)
        s_off = np.linalg.svd(
            global_dense_stiffness(2 * np.pi * fi * (1 + 1e-4), n_spans, K1, K2), compute_uv=False
        )
        # σ_min vanishes linearly at the root: 1e-4 away it is >= 1e5 times larger
        assert s[-1] < 1e-5 * s_off[-1]


def test_wittrick_williams_count_matches_eigen_count() -> None:
    """Below the first clamped–clamped span frequency J₀ = 0: the count is the inertia."""
    f = cont.multispan_natural_frequencies(EI, RHOA, L, 10, K1, K2, 12)
    w = 2 * np.pi * np.concatenate([f * (1 - 1e-6), f * (1 + 1e-6)])
    cnt = cont.multispan_wittrick_williams_count(w, EI, RHOA, L, 10, K1, K2)
    np.testing.assert_array_equal(cnt, np.concatenate([np.arange(12), np.arange(1, 13)]))


def test_multispan_receptance_peaks_at_natural_frequencies() -> None:
    f = cont.multispan_natural_frequencies(EI, RHOA, L, 10, K1, K2, 4)
    for fi in f:
        w = 2 * np.pi * fi * np.array([1 - 1e-3, 1.0, 1 + 1e-3])
        H = np.abs(cont.multispan_free_end_receptance(w, EI, RHOA, L, 10, K1, K2, eps=EPS))
        assert H[1] > 100 * max(H[0], H[2])


def test_paper_multispan_first_frequencies() -> None:
    f = cont.multispan_natural_frequencies(EI, RHOA, L, 10, K1, K2, 3)
    np.testing.assert_allclose(f, [10.18997, 35.52575, 93.87529], rtol=1e-6)
