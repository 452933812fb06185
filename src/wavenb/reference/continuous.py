"""Exact (continuous) Euler–Bernoulli beam relations used as the reference for the FE wave model.

The paper compares the travelling-wave relations obtained from the finite-element transfer
matrix with "a uniform flexible beam modelled as an Euler–Bernoulli beam" (section 4). This
module provides that continuous reference in the package conventions:

* time dependence ``e^{jωt}``, ``s = jω``, principal branch for fractional powers;
* state vector at a cross-section ``[y, θ, V, M]`` with ``q = [y, θ]`` (``θ = dy/dx``) and the
  internal force vector ``f = [V, M]`` work-conjugate to ``q``, fixed by eq. (1),
  ``Z_i [q_i; q_{i+1}] = [f_i; −f_{i+1}]``. For the beam ``EI y'''' − ω² ρA y = 0`` this gives at
  any section ``V = EI y'''`` and ``M = −EI y''``: ``f`` is the generalised force that the part
  of the beam on the left of the section applies to the part on its right. At a free left end
  loaded by a force ``u`` along ``+y``, ``f_0 = [u, 0]``;
* waves (eq. 8): with ``k = (ω² ρA / EI)^{1/4}`` the right-going waves ``b`` are ``e^{−jkx}``
  (propagating, ``λ1 = e^{−jkl}``) and ``e^{−kx}`` (evanescent, ``λ2 = e^{−kl}``); the left-going
  waves ``a`` are ``e^{+jkx}`` and ``e^{+kx}`` in the same order. Every eigenvector is scaled so
  that its displacement component equals 1 (displacement amplitudes, as in Mace 1984);
* real-Jordan basis (eqs. 10–13): ``Q̃ = [[1, j], [1, −j]]``, ``b = Q̃ b̃``, ``a = Q̃ ã``,
  ``Ẽ = Q̃⁻¹ E Q̃ = [[α, −β], [β, α]]``, ``Ỹ = Y diag(Q̃, Q̃)``.

Hysteretic damping is obtained by passing a complex rigidity ``EI (1 + jε)`` wherever ``EI`` is
accepted (valid for ``ω > 0``). All functions are vectorised over a leading frequency axis:
``omega`` may have any shape ``(...)`` and matrix outputs have shape ``(..., n, n)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import factorial
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from .._validation import check_positive_int
from ..conventions import Q_TILDE, Q_TILDE_INV, state_balance

__all__ = [
    "FreeEndScattering",
    "clamped_clamped_count",
    "clamped_end_reflection",
    "clamped_free_natural_frequencies",
    "free_end_power_laws",
    "free_end_scattering",
    "krylov_functions",
    "multispan_condensed_stiffness",
    "multispan_free_end_receptance",
    "multispan_natural_frequencies",
    "multispan_wittrick_williams_count",
    "real_jordan_alpha_beta",
    "real_jordan_basis",
    "real_jordan_eigenvalues",
    "real_jordan_propagation",
    "span_dynamic_stiffness",
    "span_transfer_matrix",
    "wave_basis",
    "wave_eigenvalues",
    "wavenumber",
    "winkler_clamped_free_natural_frequencies",
]

ArrayLike = npt.ArrayLike
Basis = Literal["complex", "real_jordan"]

# Dimensionless eigenvector matrix: Y = diag(1, k, EI k³, EI k²) · _Y0 (columns e^{−jkx},
# e^{−kx}, e^{jkx}, e^{kx}; rows y, θ, V = EI y''', M = −EI y'').
_Y0: np.ndarray = np.array(
    [
        [1.0, 1.0, 1.0, 1.0],
        [-1.0j, -1.0, 1.0j, 1.0],
        [1.0j, -1.0, -1.0j, 1.0],
        [1.0, -1.0, 1.0, -1.0],
    ]
)
_Y0_INV: np.ndarray = np.linalg.inv(_Y0)

# Below |z| = |k l|⁴ <= _Z_SMALL the regularised Krylov series are used (no cancellation),
# above it the exponentially scaled trigonometric/hyperbolic forms.
_Z_SMALL = 4.0
_N_SERIES = 14
_SERIES_COEFFS: tuple[np.ndarray, ...] = tuple(
    np.array([1.0 / factorial(4 * n + m) for n in range(_N_SERIES)]) for m in range(4)
)


# ----------------------------------------------------------------------------------------------
# Wavenumber, eigenvalues and real-Jordan form
# ----------------------------------------------------------------------------------------------


def wavenumber(omega: ArrayLike, EI: complex, rhoA: float) -> np.ndarray:
    """Flexural wavenumber ``k = (ω² ρA / EI)^{1/4}`` of the continuous beam (principal branch).

    The free waves of ``EI y'''' − ω² ρA y = 0`` are ``e^{∓jkx}`` and ``e^{∓kx}``; ``k`` sets
    the continuous counterparts of the element eigenvalues of eqs. (7)–(8),
    ``λ1 = e^{−jkl}`` and ``λ2 = e^{−kl}`` (:func:`wave_eigenvalues`).

    Parameters
    ----------
    omega : array_like
        Angular frequency ω [rad/s], any shape.
    EI : float or complex
        Bending rigidity [N m²]; ``EI (1 + jε)`` for hysteretic damping.
    rhoA : float
        Mass per unit length [kg/m].

    Returns
    -------
    numpy.ndarray
        Complex wavenumber ``k`` [1/m], same shape as ``omega``. With ``EI (1 + jε)``, ε > 0,
        ``Re k > 0`` and ``Im k < 0`` so that ``e^{−jkx}`` and ``e^{−kx}`` decay to the right.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA = 1.0e4, 10.0
    >>> omega = 2 * np.pi * 50.0
    >>> k = cont.wavenumber(omega, EI, rhoA)
    >>> bool(np.isclose(k**4, omega**2 * rhoA / EI))
    True

    With hysteretic damping the propagating wave decays to the right:

    >>> kd = cont.wavenumber(omega, EI * (1 + 0.01j), rhoA)
    >>> bool(kd.real > 0 and kd.imag < 0)
    True
    """
    omega = np.asarray(omega, dtype=float)
    return np.power((omega**2 * rhoA / EI).astype(complex), 0.25)


def wave_eigenvalues(
    omega: ArrayLike, EI: complex, rhoA: float, length: float
) -> tuple[np.ndarray, np.ndarray]:
    """Right-going eigenvalues of the continuous span transfer matrix (the continuous eq. 8).

    Over a span of length ``l`` the right-going waves ``b`` of eq. (8) are multiplied by
    ``E = diag(λ1, λ2)`` with ``λ1 = e^{−jkl}`` (propagating, ``|λ1| = 1`` without damping)
    and ``λ2 = e^{−kl}`` (evanescent, real and below 1), ``k`` from :func:`wavenumber`.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape.
    EI : float or complex
        Bending rigidity [N m²]; ``EI (1 + jε)`` for hysteretic damping.
    rhoA : float
        Mass per unit length [kg/m].
    length : float
        Span length ``l`` [m].

    Returns
    -------
    lambda1, lambda2 : numpy.ndarray
        ``λ1 = e^{−jkl}`` (propagating wave) and ``λ2 = e^{−kl}`` (evanescent wave), complex,
        shape of ``omega``. The left-going partners are ``1/λ1`` and ``1/λ2``.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> lam1, lam2 = cont.wave_eigenvalues(2 * np.pi * 50.0, 1.0e4, 10.0, 0.5)
    >>> print(f"|λ1| = {abs(lam1):.6f}, |λ2| = {abs(lam2):.6f}")
    |λ1| = 1.000000, |λ2| = 0.206809
    """
    kl = wavenumber(omega, EI, rhoA) * length
    return np.exp(-1j * kl), np.exp(-kl)


def _sigma(s: ArrayLike, EI: complex, rhoA: float, length: float) -> np.ndarray:
    s = np.asarray(s, dtype=complex)
    return (length / np.sqrt(2.0)) * (rhoA / EI) ** 0.25 * np.sqrt(s)


def real_jordan_eigenvalues(
    s: ArrayLike, EI: float, rhoA: float, length: float
) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues ``λ1(s)``, ``λ2(s)`` continued analytically off the imaginary axis.

    With ``σ = (l/√2) (ρA/EI)^{1/4} s^{1/2}`` (principal branch),
    ``λ1(s) = exp(−σ (1 + j))`` and ``λ2(s) = exp(−σ (1 − j))``. On ``s = jω``, ω > 0,
    ``σ = kl (1 + j)/2`` and these reduce to ``e^{−jkl}`` and ``e^{−kl}``.

    They do *not* satisfy the reality condition eq. (9): ``conj λ1(jω) = λ2(−jω) ≠ λ1(−jω)``,
    which is why the paper moves to the real-Jordan form (eqs. 10–11).

    Parameters
    ----------
    s : array_like
        Complex Laplace variable [rad/s], any shape (not on the negative real axis).
    EI : float
        Real bending rigidity [N m²].
    rhoA : float
        Mass per unit length [kg/m].
    length : float
        Span length ``l`` [m].

    Returns
    -------
    lambda1, lambda2 : numpy.ndarray
        Complex, shape of ``s``.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l, omega = 1.0e4, 10.0, 0.5, 2 * np.pi * 50.0
    >>> l1, l2 = cont.real_jordan_eigenvalues(1j * omega, EI, rhoA, l)
    >>> bool(np.allclose([l1, l2], cont.wave_eigenvalues(omega, EI, rhoA, l)))
    True

    Eq. (9) fails: ``conj λ1(jω)`` is ``λ2(−jω)``, not ``λ1(−jω)``:

    >>> m1, m2 = cont.real_jordan_eigenvalues(-1j * omega, EI, rhoA, l)
    >>> bool(np.isclose(np.conj(l1), m1)), bool(np.isclose(np.conj(l1), m2))
    (False, True)
    """
    sigma = _sigma(s, EI, rhoA, length)
    return np.exp(-sigma * (1 + 1j)), np.exp(-sigma * (1 - 1j))


def real_jordan_alpha_beta(
    s: ArrayLike, EI: float, rhoA: float, length: float
) -> tuple[np.ndarray, np.ndarray]:
    r"""Real-Jordan entries ``α(s)``, ``β(s)`` of eqs. (10)–(11) for the continuous beam.

    ``λ1 = α + jβ`` and ``λ2 = α − jβ`` (eq. 11), i.e. ``α = (λ1 + λ2)/2`` and
    ``β = (λ1 − λ2)/(2j)``. With ``σ = (l/√2)(ρA/EI)^{1/4} s^{1/2}`` (principal branch)

    .. math:: α(s) = e^{−σ} \cos σ, \qquad β(s) = −e^{−σ} \sin σ,

    which are real for real ``s > 0`` and satisfy eq. (9): ``α(s̄) = conj α(s)``.

    Parameters
    ----------
    s : array_like
        Complex Laplace variable [rad/s], any shape.
    EI : float
        Real bending rigidity [N m²].
    rhoA : float
        Mass per unit length [kg/m].
    length : float
        Span length ``l`` [m].

    Returns
    -------
    alpha, beta : numpy.ndarray
        Complex, shape of ``s``.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l = 1.0e4, 10.0, 0.5
    >>> s = np.array([2.0, 1.0 + 3.0j])
    >>> alpha, beta = cont.real_jordan_alpha_beta(s, EI, rhoA, l)
    >>> lam1, lam2 = cont.real_jordan_eigenvalues(s, EI, rhoA, l)
    >>> bool(np.allclose(lam1, alpha + 1j * beta) and np.allclose(lam2, alpha - 1j * beta))
    True

    Unlike ``λ1`` and ``λ2``, ``α`` and ``β`` satisfy the reality condition eq. (9):

    >>> ac, bc = cont.real_jordan_alpha_beta(np.conj(s), EI, rhoA, l)
    >>> bool(np.allclose([ac, bc], np.conj([alpha, beta])))
    True
    """
    sigma = _sigma(s, EI, rhoA, length)
    decay = np.exp(-sigma)
    return decay * np.cos(sigma), -decay * np.sin(sigma)


def real_jordan_propagation(
    omega: ArrayLike, EI: complex, rhoA: float, length: float
) -> np.ndarray:
    """Real-Jordan propagation matrix ``Ẽ = Q̃⁻¹ diag(λ1, λ2) Q̃`` of one span (eq. 10).

    With ``λ1 = α + jβ`` and ``λ2 = α − jβ`` (eq. 11, ``λ1 = e^{−jkl}``, ``λ2 = e^{−kl}``),
    ``Ẽ = [[α, −β], [β, α]]``: the right-going real-Jordan waves obey ``b̃_{i+1} = Ẽ b̃_i``
    (eq. 14).

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape.
    EI : float or complex
        Bending rigidity [N m²]; ``EI (1 + jε)`` for hysteretic damping.
    rhoA : float
        Mass per unit length [kg/m].
    length : float
        Span length ``l`` [m].

    Returns
    -------
    numpy.ndarray
        ``Ẽ``, complex, shape ``(..., 2, 2)``.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> from wavenb.conventions import Q_TILDE, Q_TILDE_INV
    >>> EI, rhoA, l, omega = 1.0e4, 10.0, 0.5, 2 * np.pi * 50.0
    >>> E = cont.real_jordan_propagation(omega, EI, rhoA, l)
    >>> lam1, lam2 = cont.wave_eigenvalues(omega, EI, rhoA, l)
    >>> bool(np.allclose(Q_TILDE @ E @ Q_TILDE_INV, np.diag([lam1, lam2])))
    True
    >>> cont.real_jordan_propagation(2 * np.pi * np.array([10.0, 50.0, 100.0]), EI, rhoA, l).shape
    (3, 2, 2)
    """
    lam1, lam2 = wave_eigenvalues(omega, EI, rhoA, length)
    alpha = 0.5 * (lam1 + lam2)
    beta = (lam1 - lam2) / 2j
    return np.stack([np.stack([alpha, -beta], -1), np.stack([beta, alpha], -1)], -2)


# ----------------------------------------------------------------------------------------------
# Wave basis
# ----------------------------------------------------------------------------------------------


def wave_basis(omega: ArrayLike, EI: complex, rhoA: float) -> np.ndarray:
    """Eigenvector matrix ``Y`` of the continuous beam (eqs. 5–7) for the state ``[y, θ, V, M]``.

    Columns are the waves ``e^{−jkx}``, ``e^{−kx}`` (right-going, ``b``) and ``e^{jkx}``,
    ``e^{kx}`` (left-going, ``a``), each with displacement component 1::

        Y = [[1,        1,       1,         1      ],
             [−jk,     −k,       jk,        k      ],
             [jEIk³,   −EIk³,   −jEIk³,     EIk³   ],
             [EIk²,    −EIk²,    EIk²,     −EIk²   ]]

    They are the eigenvectors of the span transfer matrix (:func:`span_transfer_matrix`) for
    the eigenvalues ``λ1, λ2, 1/λ1, 1/λ2`` of eq. (8).

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape.
    EI : float or complex
        Bending rigidity [N m²]; ``EI (1 + jε)`` for hysteretic damping.
    rhoA : float
        Mass per unit length [kg/m].

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 4, 4)``, ``[q; f] = Y [b; a]`` with amplitudes referred to the section.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l, omega = 1.0e4, 10.0, 0.5, 2 * np.pi * 50.0
    >>> Y = cont.wave_basis(omega, EI, rhoA)
    >>> T = cont.span_transfer_matrix(omega, EI, rhoA, l)
    >>> lam1, lam2 = cont.wave_eigenvalues(omega, EI, rhoA, l)
    >>> bool(np.allclose(Y[0], 1.0))
    True
    >>> bool(np.allclose(T @ Y[:, 0], lam1 * Y[:, 0]) and np.allclose(T @ Y[:, 1], lam2 * Y[:, 1]))
    True
    """
    k = wavenumber(omega, EI, rhoA)
    return state_balance(k, EI)[..., :, None] * _Y0


def real_jordan_basis(omega: ArrayLike, EI: complex, rhoA: float) -> np.ndarray:
    """Real-Jordan eigenvector matrix ``Ỹ = Y diag(Q̃, Q̃)`` of eq. (13).

    ``[q; f] = Ỹ [b̃; ã]`` with the real-Jordan waves of eq. (12), ``b = Q̃ b̃`` and
    ``a = Q̃ ã``, ``Q̃ = [[1, j], [1, −j]]``. In this basis the span transfer matrix becomes
    ``diag(Ẽ, Ẽ⁻¹)`` with ``Ẽ`` of :func:`real_jordan_propagation`.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape.
    EI : float or complex
        Bending rigidity [N m²]; ``EI (1 + jε)`` for hysteretic damping.
    rhoA : float
        Mass per unit length [kg/m].

    Returns
    -------
    numpy.ndarray
        ``Ỹ``, complex, shape ``(..., 4, 4)``.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l, omega = 1.0e4, 10.0, 0.5, 2 * np.pi * 50.0
    >>> Yt = cont.real_jordan_basis(omega, EI, rhoA)
    >>> T = cont.span_transfer_matrix(omega, EI, rhoA, l)
    >>> L = np.linalg.solve(Yt, T @ Yt)
    >>> E = cont.real_jordan_propagation(omega, EI, rhoA, l)
    >>> bool(np.allclose(L[:2, :2], E) and np.allclose(L[:2, 2:], 0.0))
    True
    """
    Q = np.zeros((4, 4), dtype=complex)
    Q[:2, :2] = Q_TILDE
    Q[2:, 2:] = Q_TILDE
    return wave_basis(omega, EI, rhoA) @ Q


# ----------------------------------------------------------------------------------------------
# Krylov functions, span transfer matrix and dynamic stiffness
# ----------------------------------------------------------------------------------------------


def krylov_functions(z: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Regularised Krylov functions of ``z = (kl)⁴``.

    With ``x = z^{1/4}`` (any root) they are

    * ``K0 = (cosh x + cos x)/2      = Σ zⁿ/(4n)!``
    * ``K1 = (sinh x + sin x)/(2x)   = Σ zⁿ/(4n+1)!``
    * ``K2 = (cosh x − cos x)/(2x²)  = Σ zⁿ/(4n+2)!``
    * ``K3 = (sinh x − sin x)/(2x³)  = Σ zⁿ/(4n+3)!``

    entire functions of ``z``, evaluated by their series for ``|z| <= 4`` (no cancellation at
    small ``kl``) and by the closed forms otherwise. They are the building blocks of the exact
    span transfer matrix (:func:`span_transfer_matrix`, the continuous eq. 3).

    Parameters
    ----------
    z : array_like
        Complex argument ``(kl)⁴`` (dimensionless), any shape.

    Returns
    -------
    K0, K1, K2, K3 : numpy.ndarray
        Complex, shape of ``z``.

    Examples
    --------
    At ``z = 0`` the series give ``1/m!``:

    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> [round(float(K.real), 12) for K in cont.krylov_functions(0.0)]
    [1.0, 1.0, 0.5, 0.166666666667]

    Both evaluation paths match the closed forms (``x = 1.2``: series; ``x = 2``: closed form):

    >>> def closed(x):
    ...     return [(np.cosh(x) + np.cos(x)) / 2, (np.sinh(x) + np.sin(x)) / (2 * x),
    ...             (np.cosh(x) - np.cos(x)) / (2 * x**2), (np.sinh(x) - np.sin(x)) / (2 * x**3)]
    >>> [bool(np.allclose(cont.krylov_functions(x**4), closed(x))) for x in (1.2, 2.0)]
    [True, True]
    """
    z = np.asarray(z, dtype=complex)
    out = [np.empty(z.shape, dtype=complex) for _ in range(4)]
    small = np.abs(z) <= _Z_SMALL
    zs = z[small]
    for m in range(4):
        out[m][small] = np.polynomial.polynomial.polyval(zs, _SERIES_COEFFS[m])
    zl = z[~small]
    x = np.power(zl, 0.25)
    ch, c, sh, sn = np.cosh(x), np.cos(x), np.sinh(x), np.sin(x)
    out[0][~small] = 0.5 * (ch + c)
    out[1][~small] = 0.5 * (sh + sn) / x
    out[2][~small] = 0.5 * (ch - c) / x**2
    out[3][~small] = 0.5 * (sh - sn) / x**3
    return out[0], out[1], out[2], out[3]


def _z_param(omega: ArrayLike, EI: complex, rhoA: float, length: float) -> np.ndarray:
    """``z = (kl)⁴ = ω² ρA l⁴ / EI`` (complex)."""
    omega = np.asarray(omega, dtype=float)
    return (omega**2 * rhoA * length**4 / EI) * np.ones((), dtype=complex)


def span_transfer_matrix(omega: ArrayLike, EI: complex, rhoA: float, length: float) -> np.ndarray:
    """Exact transfer matrix of a uniform span, ``[y, θ, V, M](l) = T [y, θ, V, M](0)`` (eq. 3).

    Closed form from ``y(x) = y₀ S + (θ₀/k) T + (y₀''/k²) U + (y₀'''/k³) V`` with the Krylov
    functions ``S, T, U, V`` of ``kx`` and ``y'' = −M/EI``, ``y''' = V/EI``. Written with the
    regularised functions ``K0..K3`` of ``z = (kl)⁴`` (see :func:`krylov_functions`)::

        T = [[ K0,          l K1,         l³K3/EI,  −l²K2/EI],
             [ z K3/l,      K0,           l²K2/EI,  −l K1/EI],
             [ EI z K1/l³,  EI z K2/l²,   K0,       −z K3/l ],
             [−EI z K2/l², −EI z K3/l,   −l K1,      K0     ]]

    It depends on ``ω`` only through ``z = ω² ρA l⁴ / EI`` (no branch choice), is exact at
    ``ω = 0`` (static transfer matrix), has ``det T = 1`` and is symplectic,
    ``Tᵀ 𝒥 T = 𝒥`` with ``𝒥 = [[0, I], [−I, 0]]``. Entries grow like ``e^{kl}``, so products of
    many span matrices are ill-conditioned; use :func:`span_dynamic_stiffness` or the wave
    recursion for chains of spans.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape.
    EI : float or complex
        Bending rigidity [N m²]; ``EI (1 + jε)`` for hysteretic damping.
    rhoA : float
        Mass per unit length [kg/m].
    length : float
        Span length ``l`` [m].

    Returns
    -------
    numpy.ndarray
        Complex, shape ``(..., 4, 4)``.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l = 1.0e4, 10.0, 0.5
    >>> T = cont.span_transfer_matrix(2 * np.pi * 50.0, EI, rhoA, l)
    >>> J = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.eye(2), np.zeros((2, 2))]])
    >>> bool(np.allclose(T.T @ J @ T, J)), round(float(np.linalg.det(T).real), 9)
    (True, 1.0)

    At ``ω = 0`` it is the static relation, e.g. ``y(l) = … + l³ V₀ / (6 EI)``:

    >>> T0 = cont.span_transfer_matrix(0.0, EI, rhoA, l)
    >>> bool(np.isclose(T0[0, 2], l**3 / (6 * EI)))
    True
    """
    z = _z_param(omega, EI, rhoA, length)
    K0, K1, K2, K3 = krylov_functions(z)
    L = length
    rows = [
        [K0, L * K1, L**3 * K3 / EI, -(L**2) * K2 / EI],
        [z * K3 / L, K0, L**2 * K2 / EI, -L * K1 / EI],
        [EI * z * K1 / L**3, EI * z * K2 / L**2, K0, -z * K3 / L],
        [-EI * z * K2 / L**2, -EI * z * K3 / L, -L * K1, K0],
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def _span_stiffness_entries(z: np.ndarray, EI: complex, length: float) -> tuple[np.ndarray, ...]:
    """Independent entries (Z11, Z12, Z13, Z14, Z22, Z24) of the span dynamic stiffness."""
    L = length
    small = np.abs(z) <= _Z_SMALL
    out = [np.empty(z.shape, dtype=complex) for _ in range(6)]

    # Small |kl|: regularised Krylov functions, Δ = 1 − cos x cosh x = 2 z (K2² − K1 K3).
    K0, K1, K2, K3 = krylov_functions(z[small])
    zs = z[small]
    D = K2**2 - K1 * K3
    out[0][small] = EI / L**3 * (K0 * K1 - zs * K2 * K3) / D
    out[1][small] = EI / L**2 * (K1**2 - zs * K3**2) / (2 * D)
    out[2][small] = -EI / L**3 * K1 / D
    out[3][small] = EI / L**2 * K2 / D
    out[4][small] = EI / L * (K1 * K2 - K0 * K3) / D
    out[5][small] = EI / L * K3 / D

    # Large |kl|: trigonometric/hyperbolic forms, numerator and Δ multiplied by 2 e^{−x}.
    x = np.power(z[~small], 0.25)
    k = x / L
    e = np.exp(-x)
    c, sn = np.cos(x), np.sin(x)
    chs, shs = 1 + e**2, 1 - e**2  # 2 e^{−x} cosh x, 2 e^{−x} sinh x
    delta = 2 * e - c * chs  # 2 e^{−x} (1 − cos x cosh x)
    out[0][~small] = EI * k**3 * (c * shs + sn * chs) / delta
    out[1][~small] = EI * k**2 * (sn * shs) / delta
    out[2][~small] = -EI * k**3 * (2 * e * sn + shs) / delta
    out[3][~small] = EI * k**2 * (chs - 2 * e * c) / delta
    out[4][~small] = EI * k * (sn * chs - c * shs) / delta
    out[5][~small] = EI * k * (shs - 2 * e * sn) / delta
    return tuple(out)


def span_dynamic_stiffness(omega: ArrayLike, EI: complex, rhoA: float, length: float) -> np.ndarray:
    """Exact dynamic stiffness (impedance) matrix of a span — the continuous analogue of eq. (2).

    ``Z [y₀, θ₀, y_l, θ_l] = [V₀, M₀, −V_l, −M_l]`` (eq. 1). With ``x = kl``,
    ``Δ = 1 − cos x cosh x`` and ``c, s, ch, sh`` the cosine/sine/cosh/sinh of ``x``::

        Z = EI/Δ · [[ k³(c sh + s ch),   k² s sh,          −k³(s + sh),       k²(ch − c)   ],
                    [ k² s sh,           k (s ch − c sh),  −k²(ch − c),       k (sh − s)   ],
                    [−k³(s + sh),       −k²(ch − c),        k³(c sh + s ch),  −k² s sh     ],
                    [ k²(ch − c),        k (sh − s),       −k² s sh,          k (s ch − c sh)]]

    symmetric, and ``Z → K − ω² M`` (Hermite stiffness and consistent mass, eqs. 28–29) as
    ``kl → 0``. For ``|kl| <= √2`` the entries are evaluated through the regularised Krylov
    functions (cancellation-free, exact static limit); above that the numerators and ``Δ`` are
    multiplied by ``2e^{−kl}`` so nothing overflows at high ``kl``. Poles at the clamped–clamped
    natural frequencies of the span (``Δ = 0``).

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape.
    EI : float or complex
        Bending rigidity [N m²]; ``EI (1 + jε)`` for hysteretic damping.
    rhoA : float
        Mass per unit length [kg/m].
    length : float
        Span length ``l`` [m].

    Returns
    -------
    numpy.ndarray
        Complex, shape ``(..., 4, 4)``.

    Examples
    --------
    At ``ω = 0``: the Hermite stiffness ``12 EI/l³`` of eq. (29), and, with node 0 clamped,
    the cantilever's static tip compliance ``l³/(3 EI)``:

    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l = 1.0e4, 10.0, 0.5
    >>> Z0 = cont.span_dynamic_stiffness(0.0, EI, rhoA, l)
    >>> bool(np.isclose(Z0[0, 0], 12 * EI / l**3))
    True
    >>> bool(np.isclose(np.linalg.inv(Z0[2:, 2:])[0, 0], l**3 / (3 * EI)))
    True
    >>> Z = cont.span_dynamic_stiffness(2 * np.pi * 50.0, EI, rhoA, l)
    >>> bool(np.allclose(Z, Z.T))
    True
    """
    z = _z_param(omega, EI, rhoA, length)
    z11, z12, z13, z14, z22, z24 = _span_stiffness_entries(z, EI, length)
    rows = [
        [z11, z12, z13, z14],
        [z12, z22, -z14, z24],
        [z13, -z14, z11, -z12],
        [z14, z24, -z12, z22],
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def clamped_clamped_count(omega: ArrayLike, EI: float, rhoA: float, length: float) -> np.ndarray:
    """Number of clamped–clamped natural frequencies of an undamped span strictly below ``ω``.

    This is the member term ``J₀`` of the Wittrick–Williams algorithm:
    ``J₀ = i − ½(1 − (−1)^i sgn Δ)`` with ``i = ⌊kl/π⌋``, ``Δ = 1 − cos kl cosh kl``.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s] (real, ≥ 0), any shape.
    EI : float
        Real bending rigidity [N m²].
    rhoA : float
        Mass per unit length [kg/m].
    length : float
        Span length ``l`` [m].

    Returns
    -------
    numpy.ndarray
        Integer array, shape of ``omega``.

    Examples
    --------
    The first clamped–clamped root ``kl`` of ``cos kl cosh kl = 1``, and the count on
    either side of it:

    >>> import numpy as np
    >>> from scipy.optimize import brentq
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l = 1.0e4, 10.0, 0.5
    >>> x1 = brentq(lambda x: 1 - np.cos(x) * np.cosh(x), 4.0, 5.0)
    >>> omega1 = (x1 / l) ** 2 * np.sqrt(EI / rhoA)
    >>> cont.clamped_clamped_count([0.99 * omega1, 1.01 * omega1], EI, rhoA, l).tolist()
    [0, 1]
    """
    z = _z_param(omega, EI, rhoA, length).real
    x = np.power(z, 0.25)
    small = z <= _Z_SMALL
    sgn = np.empty(z.shape)
    if np.any(small):
        _, K1, K2, K3 = krylov_functions(z[small])
        sgn[small] = np.sign((K2**2 - K1 * K3).real)
    xl = x[~small]
    e = np.exp(-xl)
    sgn[~small] = np.sign(2 * e - np.cos(xl) * (1 + e**2))
    i = np.floor(x / np.pi).astype(int)
    return (i - 0.5 * (1 - (-1.0) ** i * sgn)).astype(int)


# ----------------------------------------------------------------------------------------------
# Power flow
# ----------------------------------------------------------------------------------------------


# ----------------------------------------------------------------------------------------------
# Boundary scattering
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FreeEndScattering:
    """Scattering and input–output relations at a free left end (eqs. 33–36).

    ``b = S a + V u`` (eq. 33) and ``y₀ = J a + G u`` (eq. 35), ``u`` a force along ``+y``.
    Built by :func:`free_end_scattering`.

    Parameters
    ----------
    S : numpy.ndarray
        Reflection matrix (dimensionless), shape ``(..., 2, 2)``.
    V : numpy.ndarray
        Force-to-wave vector [m/N], shape ``(..., 2)``.
    J : numpy.ndarray
        Incident-wave-to-displacement row (dimensionless, the waves being displacement
        amplitudes), shape ``(..., 2)``.
    G : numpy.ndarray
        End receptance ``y₀/u`` of the semi-infinite beam [m/N], shape ``(...)``.
    basis : {"complex", "real_jordan"}
        ``"complex"`` (``a``, ``b``) or ``"real_jordan"`` (``ã``, ``b̃``, eq. 12).

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> sc = cont.free_end_scattering(2 * np.pi * np.array([10.0, 100.0]), 1.0e4, 10.0)
    >>> sc.basis, sc.S.shape, sc.V.shape, sc.J.shape, sc.G.shape
    ('real_jordan', (2, 2, 2), (2, 2), (2, 2), (2,))
    """

    S: np.ndarray
    V: np.ndarray
    J: np.ndarray
    G: np.ndarray
    basis: Basis


def _check_basis(basis: str) -> None:
    if basis not in ("complex", "real_jordan"):
        raise ValueError(f"basis must be 'complex' or 'real_jordan', got {basis!r}")


def free_end_scattering(
    omega: ArrayLike, EI: complex, rhoA: float, basis: Basis = "real_jordan"
) -> FreeEndScattering:
    """Free-end scattering of a semi-infinite beam driven by an end force ``u`` (eqs. 16–18, 33–36).

    From ``[q₀; f₀] = Y [b; a]`` (blocks ``M_b, M_a; N_b, N_a``) and ``f₀ = [u, 0]``:
    ``b = S a + V u`` with ``S = −N_b⁻¹ N_a``, ``V = N_b⁻¹ [1, 0]ᵀ`` (eq. 18; the paper's
    ``[0 1]ᵀ`` of eq. 34 is for its ``[m, f]`` ordering), and
    ``y₀ = J a + G u`` with ``J = [1, 0](M_b S + M_a)``, ``G = [1, 0] M_b V`` (eq. 36).

    Closed forms (complex basis, ``k`` from :func:`wavenumber`)::

        S = [[−j, 1+j], [1−j, j]]                 (Mace's free-end reflection matrix)
        V = −(1+j)/(2 EI k³) · [1, 1]ᵀ,  J = [2−2j, 2+2j],
        G = −(1+j)/(EI k³) = 2/(EI k³ (−1+j))

    and in the real-Jordan basis (``S̃ = Q̃⁻¹ S Q̃``, ``Ṽ = Q̃⁻¹ V``, ``J̃ = J Q̃``)::

        S̃ = [[1, 2], [0, −1]],  Ṽ = [−(1+j)/(2 EI k³), 0]ᵀ,  J̃ = [4, 4].

    ``S̃`` and ``J̃`` are frequency independent; since ``k³ = (ρA/EI)^{3/4} ω^{3/2}`` and
    ``(jω)^{−3/2} = −(1+j) ω^{−3/2}/√2``, ``Ṽ₁ = v s^{−3/2}`` and ``G = γ s^{−3/2}`` with
    ``v = 1/(√2 EI^{1/4} ρA^{3/4})`` and ``γ = √2/(EI^{1/4} ρA^{3/4}) = 2v``
    (see :func:`free_end_power_laws`). ``|G| = √2/(EI k³)``: the classical semi-infinite beam
    end receptance, four times the infinite-beam point receptance.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape (``ω > 0``).
    EI : float or complex
        Bending rigidity [N m²] (``EI (1 + jε)`` for damping: ``S̃``, ``J̃`` unchanged, ``k``
        complex).
    rhoA : float
        Mass per unit length [kg/m].
    basis : {"real_jordan", "complex"}
        Wave basis of ``S, V, J``. ``G`` is basis independent.

    Returns
    -------
    FreeEndScattering
        ``S (..., 2, 2)``, ``V (..., 2)``, ``J (..., 2)``, ``G (...)`` and the ``basis``.

    Raises
    ------
    ValueError
        If ``basis`` is neither ``"real_jordan"`` nor ``"complex"``.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, omega = 1.0e4, 10.0, 2 * np.pi * 50.0
    >>> sc = cont.free_end_scattering(omega, EI, rhoA)
    >>> bool(np.allclose(sc.S, [[1, 2], [0, -1]]) and np.allclose(sc.J, [4, 4]))
    True
    >>> k = cont.wavenumber(omega, EI, rhoA)
    >>> bool(np.isclose(abs(sc.G), np.sqrt(2) / (EI * abs(k) ** 3)))
    True
    >>> sc_c = cont.free_end_scattering(omega, EI, rhoA, basis="complex")
    >>> bool(np.allclose(sc_c.S, [[-1j, 1 + 1j], [1 - 1j, 1j]]))
    True
    """
    _check_basis(basis)
    Y = wave_basis(omega, EI, rhoA)
    Mb, Ma, Nb, Na = Y[..., :2, :2], Y[..., :2, 2:], Y[..., 2:, :2], Y[..., 2:, 2:]
    S = -np.linalg.solve(Nb, Na)
    unit = np.zeros(Nb.shape[:-1] + (1,), dtype=complex)
    unit[..., 0, 0] = 1.0
    V = np.linalg.solve(Nb, unit)  # (..., 2, 1)
    J = (Mb @ S + Ma)[..., 0, :]
    G = (Mb @ V)[..., 0, 0]
    V = V[..., 0]
    if basis == "real_jordan":
        S = Q_TILDE_INV @ S @ Q_TILDE
        V = V @ Q_TILDE_INV.T
        J = J @ Q_TILDE
    return FreeEndScattering(S=S, V=V, J=J, G=G, basis=basis)


def clamped_end_reflection(
    omega: ArrayLike,
    EI: complex,
    rhoA: float,
    end: Literal["left", "right"] = "left",
    basis: Basis = "real_jordan",
) -> np.ndarray:
    """Reflection matrix of a clamped end (``q = 0``).

    Left end: incident left-going ``a``, reflected right-going ``b = R a`` with
    ``R = −M_b⁻¹ M_a``. Right end: incident ``b``, reflected ``a = R b`` with ``R = −M_a⁻¹ M_b``
    (``M_b``, ``M_a`` the displacement rows of the wave basis, as in eq. 16).
    Both are, with amplitudes referred to the end section,::

        R = [[−j, −(1+j)], [−(1−j), j]]   (complex),    R̃ = Q̃⁻¹ R Q̃ = [[−1, 0], [−2, 1]]

    independent of frequency.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape.
    EI : float or complex
        Bending rigidity [N m²]; ``EI (1 + jε)`` for hysteretic damping.
    rhoA : float
        Mass per unit length [kg/m].
    end : {"left", "right"}
        Which end of the beam is clamped.
    basis : {"real_jordan", "complex"}
        Wave basis of ``R``: the real-Jordan waves of eq. (12) or the complex waves.

    Returns
    -------
    numpy.ndarray
        Complex, shape ``(..., 2, 2)``.

    Raises
    ------
    ValueError
        If ``end`` or ``basis`` is not one of the values above.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> R = cont.clamped_end_reflection(2 * np.pi * 50.0, 1.0e4, 10.0)
    >>> bool(np.allclose(R, [[-1, 0], [-2, 1]]))
    True
    >>> Rc = cont.clamped_end_reflection(2 * np.pi * 50.0, 1.0e4, 10.0, end="right",
    ...                                  basis="complex")
    >>> bool(np.allclose(Rc, [[-1j, -(1 + 1j)], [-(1 - 1j), 1j]]))
    True
    """
    _check_basis(basis)
    if end not in ("left", "right"):
        raise ValueError(f"end must be 'left' or 'right', got {end!r}")
    Y = wave_basis(omega, EI, rhoA)
    Mb, Ma = Y[..., :2, :2], Y[..., :2, 2:]
    R = -np.linalg.solve(Mb, Ma) if end == "left" else -np.linalg.solve(Ma, Mb)
    if basis == "real_jordan":
        R = Q_TILDE_INV @ R @ Q_TILDE
    return R


def free_end_power_laws(EI: float, rhoA: float) -> dict[str, Any]:
    """Exact power laws ``coefficient · s^exponent`` of the real-Jordan free-end relations.

    The continuous counterpart of the fitted model eqs. (37)–(38)::

        S̃ = [[1, 2], [0, −1]]              (s⁰)
        Ṽ = [v s^{−3/2}, 0],     v = 1/(√2 EI^{1/4} ρA^{3/4})
        J̃ = [4, 4]                          (s⁰)
        G = γ s^{−3/2},          γ = √2/(EI^{1/4} ρA^{3/4}) = 2v

    Undamped beam (real ``EI``); hysteretic damping is not a power law in ``s``.

    Parameters
    ----------
    EI : float
        Real bending rigidity [N m²].
    rhoA : float
        Mass per unit length [kg/m].

    Returns
    -------
    dict
        ``{"S": [[e, e], [e, e]], "V": [e, e], "J": [e, e], "G": e}`` with every ``e`` a
        ``{"coefficient": c, "exponent": α}`` mapping — the layout of ``data/model.json``
        (read it with :meth:`wavenb.control.FittedModel.from_power_laws`).

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA = 1.0e4, 10.0
    >>> laws = cont.free_end_power_laws(EI, rhoA)
    >>> laws["S"][0][1]
    {'coefficient': 2.0, 'exponent': 0.0}
    >>> G = laws["G"]
    >>> print(f"G = {G['coefficient']:.4g} s^{G['exponent']:g}")
    G = 0.02515 s^-1.5

    The power law is exact on the imaginary axis:

    >>> omega = 2 * np.pi * 50.0
    >>> sc = cont.free_end_scattering(omega, EI, rhoA)
    >>> bool(np.isclose(G["coefficient"] * (1j * omega) ** G["exponent"], sc.G))
    True
    """
    EI = float(EI)
    rhoA = float(rhoA)
    v = 1.0 / (np.sqrt(2.0) * EI**0.25 * rhoA**0.75)

    def law(c: float, e: float) -> dict[str, float]:
        return {"coefficient": float(c), "exponent": float(e)}

    p0 = law(0.0, 0.0)
    return {
        "S": [[law(1.0, 0.0), law(2.0, 0.0)], [p0, law(-1.0, 0.0)]],
        "V": [law(v, -1.5), p0],
        "J": [law(4.0, 0.0), law(4.0, 0.0)],
        "G": law(2.0 * v, -1.5),
    }


# ----------------------------------------------------------------------------------------------
# Multispan beam: free at node 0, elastic supports at nodes 1..N−1, clamped at node N
# ----------------------------------------------------------------------------------------------


def _check_multispan(n_spans: int, span_length: float) -> None:
    check_positive_int("n_spans", n_spans)
    if not span_length > 0:
        raise ValueError(f"span_length must be positive, got {span_length!r}")


def _inv2(A: np.ndarray) -> np.ndarray:
    """Closed-form inverse of a batch of 2×2 matrices."""
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    out = np.empty_like(A)
    out[..., 0, 0] = A[..., 1, 1]
    out[..., 1, 1] = A[..., 0, 0]
    out[..., 0, 1] = -A[..., 0, 1]
    out[..., 1, 0] = -A[..., 1, 0]
    return out / det[..., None, None]


def _condense(
    omega: np.ndarray,
    EI: complex,
    rhoA: float,
    span_length: float,
    n_spans: int,
    k1: float,
    k2: float,
) -> tuple[np.ndarray, list[np.ndarray]]:
    """Condense the multispan dynamic stiffness from the clamped end to node 0.

    Returns the free-end stiffness ``K₀`` (``f₀ = K₀ q₀``) and the block pivots ``P_i``
    (``i = N−1 … 0``; ``P₀ = K₀``) of the block Gaussian elimination of the global matrix.
    """
    Z = span_dynamic_stiffness(omega, EI, rhoA, span_length)
    z11, z12, z21, z22 = Z[..., :2, :2], Z[..., :2, 2:], Z[..., 2:, :2], Z[..., 2:, 2:]
    Ks = np.diag([k1, k2]).astype(complex)
    K = z11  # looking right from node N−1 (node N clamped)
    pivots: list[np.ndarray] = []
    for _ in range(n_spans - 1):
        P = z22 + Ks + K  # global diagonal block at the node after eliminating nodes to the right
        pivots.append(P)
        K = z11 - z12 @ _inv2(P) @ z21
    pivots.append(K)
    return K, pivots


def multispan_condensed_stiffness(
    omega: ArrayLike,
    EI: float,
    rhoA: float,
    span_length: float,
    n_spans: int,
    k1: float,
    k2: float,
    eps: float = 0.0,
) -> np.ndarray:
    """Free-end dynamic stiffness ``K₀`` of the multispan beam, ``[V₀, M₀] = K₀ [y₀, θ₀]``.

    Obtained by recursive condensation (block Gaussian elimination) from the clamped node
    ``N`` towards node 0: starting from ``K = z₁₁`` for the last span, each support node adds
    ``diag(k1, k2)`` (eq. 30: going rightwards across the node, ``V`` changes by ``−k1 y`` and
    ``M`` by ``−k2 θ``, so ``f⁻ = f⁺ + diag(k1, k2) q``) and each span maps
    ``K ↦ z₁₁ − z₁₂ (z₂₂ + K)⁻¹ z₂₁`` (blocks of eq. 2 from :func:`span_dynamic_stiffness`).
    Only bounded dynamic stiffnesses are combined, so it is stable for any ``kl`` and any ``N``.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape.
    EI : float
        Real bending rigidity [N m²] (the damping enters through ``eps``).
    rhoA : float
        Mass per unit length [kg/m].
    span_length : float
        Span length [m].
    n_spans : int
        Number of spans ``N`` (node 0 free, nodes 1…N−1 supported, node N clamped).
    k1 : float
        Deflection stiffness of each support [N/m].
    k2 : float
        Rotational stiffness of each support [N m/rad].
    eps : float
        Hysteretic loss factor ε (dimensionless), ``EI → EI (1 + jε)``.

    Returns
    -------
    numpy.ndarray
        ``K₀`` [N/m, N/rad; N, N m/rad], complex, shape ``(..., 2, 2)``.

    Raises
    ------
    ValueError
        If ``n_spans`` is not a positive integer or ``span_length`` is not positive.

    Examples
    --------
    One span, statically: the inverse of ``K₀`` holds the cantilever compliance
    ``l³/(3 EI)``:

    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l = 1.0e4, 10.0, 0.5
    >>> K0 = cont.multispan_condensed_stiffness(0.0, EI, rhoA, l, 1, 0.0, 0.0)
    >>> bool(np.isclose(np.linalg.inv(K0)[0, 0], l**3 / (3 * EI)))
    True
    >>> omega = 2 * np.pi * np.array([10.0, 50.0, 100.0])
    >>> cont.multispan_condensed_stiffness(omega, EI, rhoA, l, 4, 1e5, 1e3, eps=0.01).shape
    (3, 2, 2)
    """
    _check_multispan(n_spans, span_length)
    om = np.asarray(omega, dtype=float)
    K0, _ = _condense(om, EI * (1 + 1j * eps), rhoA, span_length, int(n_spans), k1, k2)
    return K0


def _wave_reflection_node0(
    omega: np.ndarray,
    EI: complex,
    rhoA: float,
    span_length: float,
    n_spans: int,
    k1: float,
    k2: float,
) -> np.ndarray:
    """Reflection matrix ``a₀ = r b₀`` of the supported spans seen from node 0 (complex basis).

    Recursion from the clamped node ``N``: ``r ↦ E r E`` across a span and, at a support with
    the wave-basis junction transfer ``R = Y⁻¹ F Y`` (``F = [[I, 0], [−diag(k1, k2), I]]``),
    ``r⁻ = (R₂₂ − r⁺ R₁₂)⁻¹ (r⁺ R₁₁ − R₂₁)``. Every quantity is bounded for any ``kl``.
    """
    k = wavenumber(omega, EI, rhoA)
    lam1, lam2 = wave_eigenvalues(omega, EI, rhoA, span_length)
    E = np.zeros(k.shape + (2, 2), dtype=complex)
    E[..., 0, 0], E[..., 1, 1] = lam1, lam2
    # D⁻¹ F D has the dimensionless spring entries k1/(EI k³) and k2/(EI k).
    Fd = np.zeros(k.shape + (4, 4), dtype=complex)
    Fd[..., range(4), range(4)] = 1.0
    Fd[..., 2, 0] = -k1 / (EI * k**3)
    Fd[..., 3, 1] = -k2 / (EI * k)
    R = _Y0_INV @ Fd @ _Y0
    R11, R12, R21, R22 = R[..., :2, :2], R[..., :2, 2:], R[..., 2:, :2], R[..., 2:, 2:]
    r = np.broadcast_to(
        clamped_end_reflection(1.0, 1.0, 1.0, end="right", basis="complex"), E.shape
    )
    for _ in range(n_spans - 1):
        r = E @ r @ E  # looking right from just right of the support node
        r = np.linalg.solve(R22 - r @ R12, r @ R11 - R21)  # just left of the node
    return E @ r @ E


def _wave_receptance(
    omega: np.ndarray,
    EI: complex,
    rhoA: float,
    span_length: float,
    n_spans: int,
    k1: float,
    k2: float,
) -> np.ndarray:
    """Free-end receptance ``[1, 1](I + r)(I − S r)⁻¹ V`` by the wave recursion."""
    r = _wave_reflection_node0(omega, EI, rhoA, span_length, n_spans, k1, k2)
    sc = free_end_scattering(omega, EI, rhoA, basis="complex")
    eye = np.eye(2)
    b = np.linalg.solve(eye - sc.S @ r, sc.V[..., None])
    return np.sum(((eye + r) @ b)[..., 0], axis=-1)


def _wave_characteristic(
    omega: np.ndarray,
    EI: float,
    rhoA: float,
    span_length: float,
    n_spans: int,
    k1: float,
    k2: float,
) -> np.ndarray:
    """``det(I − S r(ω))``: bounded, pole-free, zero exactly at the natural frequencies."""
    r = _wave_reflection_node0(omega, EI, rhoA, span_length, n_spans, k1, k2)
    S = free_end_scattering(1.0, 1.0, 1.0, basis="complex").S
    A = np.eye(2) - S @ r
    return A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]


def multispan_free_end_receptance(
    omega: ArrayLike,
    EI: float,
    rhoA: float,
    span_length: float,
    n_spans: int,
    k1: float,
    k2: float,
    eps: float = 0.0,
    method: Literal["stiffness", "wave"] = "stiffness",
) -> np.ndarray:
    """Exact free-end receptance ``y₀/u`` of the continuous multispan beam (Figure 3).

    Uniform Euler–Bernoulli beam of ``N`` spans, free at node 0 with the force ``u`` (along
    ``+y``), elastic supports ``k1`` (deflection) and ``k2`` (rotation) at nodes ``1…N−1``,
    clamped at node ``N``; hysteretic damping ``EI → EI (1 + jε)``. It is the continuous
    reference for the open-loop receptance of Figure 6.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape.
    EI : float
        Real bending rigidity [N m²] (the damping enters through ``eps``).
    rhoA : float
        Mass per unit length [kg/m].
    span_length : float
        Length of each span [m].
    n_spans : int
        Number of spans ``N ≥ 1``.
    k1 : float
        Deflection stiffness of each support [N/m].
    k2 : float
        Rotational stiffness of each support [N m/rad].
    eps : float, optional
        Hysteretic loss factor ε (default 0).
    method : {"stiffness", "wave"}
        ``"stiffness"`` (default): ``y₀/u = (K₀⁻¹)₁₁`` with the condensed free-end stiffness of
        :func:`multispan_condensed_stiffness`, exact including the static limit. ``"wave"``:
        reflection-matrix recursion ``r ↦ E r E`` over the spans and the support scattering
        ``Y⁻¹ F Y`` at the nodes, then ``y₀/u = [1, 1](I + r)(I − S r)⁻¹ V`` with the free-end
        relations of :func:`free_end_scattering`; all quantities are bounded and there are
        no removable poles, but it degrades as ``kl → 0`` (the eigenvectors merge; it is
        undefined at ``ω = 0``). For the paper's beam on 1 Hz–10 kHz the two agree to
        ~1e−9 (at the sharp resonance peaks) and ~1e−12 elsewhere.

    Returns
    -------
    numpy.ndarray
        Complex receptance [m/N], shape of ``omega``.

    Raises
    ------
    ValueError
        If ``method`` is unknown, ``n_spans`` is not a positive integer or ``span_length`` is
        not positive.

    Examples
    --------
    Without supports the static receptance is that of a cantilever of length ``N l``,
    ``(N l)³/(3 EI)``:

    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l = 1.0e4, 10.0, 0.5
    >>> h0 = cont.multispan_free_end_receptance(0.0, EI, rhoA, l, 3, 0.0, 0.0)
    >>> bool(np.isclose(h0, (3 * l) ** 3 / (3 * EI)))
    True

    The wave recursion agrees with the condensation on supported spans:

    >>> omega = 2 * np.pi * np.array([5.0, 50.0, 500.0])
    >>> args = (omega, EI, rhoA, l, 4, 1e5, 1e3)
    >>> h = cont.multispan_free_end_receptance(*args, eps=0.01)
    >>> h_wave = cont.multispan_free_end_receptance(*args, eps=0.01, method="wave")
    >>> bool(np.allclose(h_wave, h, rtol=1e-9, atol=0))
    True
    """
    _check_multispan(n_spans, span_length)
    om = np.asarray(omega, dtype=float)
    EIc = EI * (1 + 1j * eps)
    if method == "stiffness":
        K0, _ = _condense(om, EIc, rhoA, span_length, int(n_spans), k1, k2)
        return K0[..., 1, 1] / (K0[..., 0, 0] * K0[..., 1, 1] - K0[..., 0, 1] * K0[..., 1, 0])
    if method == "wave":
        return _wave_receptance(om, EIc, rhoA, span_length, int(n_spans), k1, k2)
    raise ValueError(f"method must be 'stiffness' or 'wave', got {method!r}")


def multispan_wittrick_williams_count(
    omega: ArrayLike,
    EI: float,
    rhoA: float,
    span_length: float,
    n_spans: int,
    k1: float,
    k2: float,
) -> np.ndarray:
    """Number of natural frequencies of the undamped multispan beam strictly below ``ω``.

    Wittrick–Williams algorithm: ``J(ω) = N J₀(ω) + s{K(ω)}``, ``J₀`` the clamped–clamped
    count of one span (:func:`clamped_clamped_count`) and ``s{K}`` the number of negative
    eigenvalues of the global dynamic stiffness, i.e. the sum of those of the block pivots of
    the condensation (Sylvester's law of inertia).

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape.
    EI : float
        Real bending rigidity [N m²].
    rhoA : float
        Mass per unit length [kg/m].
    span_length : float
        Span length [m].
    n_spans : int
        Number of spans.
    k1 : float
        Deflection stiffness of each support (≥ 0) [N/m].
    k2 : float
        Rotational stiffness of each support (≥ 0) [N m/rad].

    Returns
    -------
    numpy.ndarray
        Integer counts, shape of ``omega``.

    Raises
    ------
    ValueError
        If ``n_spans`` is not a positive integer or ``span_length`` is not positive.

    Examples
    --------
    One span without supports is a cantilever; between its natural frequencies the count
    steps by one:

    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l = 1.0e4, 10.0, 0.5
    >>> f = cont.clamped_free_natural_frequencies(EI, rhoA, l, 3)
    >>> omega = 2 * np.pi * np.array([0.5 * f[0], (f[0] + f[1]) / 2, (f[1] + f[2]) / 2])
    >>> cont.multispan_wittrick_williams_count(omega, EI, rhoA, l, 1, 0.0, 0.0).tolist()
    [0, 1, 2]
    """
    _check_multispan(n_spans, span_length)
    om = np.asarray(omega, dtype=float)
    _, pivots = _condense(om, float(EI), rhoA, span_length, int(n_spans), k1, k2)
    count = int(n_spans) * clamped_clamped_count(om, EI, rhoA, span_length)
    for P in pivots:
        Pr = np.real(P)
        Pr = 0.5 * (Pr + np.swapaxes(Pr, -1, -2))
        count = count + np.sum(np.linalg.eigvalsh(Pr) < 0, axis=-1)
    return count


def multispan_natural_frequencies(
    EI: float,
    rhoA: float,
    span_length: float,
    n_spans: int,
    k1: float,
    k2: float,
    n: int,
) -> np.ndarray:
    """First ``n`` natural frequencies [Hz] of the undamped continuous multispan beam.

    Bisection (vectorised over the modes) on the Wittrick–Williams count
    :func:`multispan_wittrick_williams_count`, which never misses a root, unlike sign changes
    of a determinant (which also change sign at its poles); each root is then polished with
    Brent's method on the pole-free wave characteristic function ``det(I − S r(ω))``
    (free-end scattering ``S`` and the reflection matrix ``r`` of the rest of the beam), which
    restores machine precision where a zero of the end stiffness lies within ``~e^{−kL}`` of
    one of its poles (high modes of long unsupported beams).

    Parameters
    ----------
    EI : float
        Real bending rigidity [N m²].
    rhoA : float
        Mass per unit length [kg/m].
    span_length : float
        Span length [m].
    n_spans : int
        Number of spans.
    k1 : float
        Deflection stiffness of each support [N/m].
    k2 : float
        Rotational stiffness of each support [N m/rad].
    n : int
        Number of natural frequencies.

    Returns
    -------
    numpy.ndarray
        Shape ``(n,)``, ascending, in Hz.

    Raises
    ------
    ValueError
        If ``n`` or ``n_spans`` is not a positive integer or ``span_length`` is not positive.

    Examples
    --------
    Two unsupported spans make one cantilever of twice the length:

    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, l = 1.0e4, 10.0, 0.5
    >>> f = cont.multispan_natural_frequencies(EI, rhoA, l, 2, 0.0, 0.0, 3)
    >>> f_cf = cont.clamped_free_natural_frequencies(EI, rhoA, 2 * l, 3)
    >>> bool(np.allclose(f, f_cf, rtol=1e-12, atol=0))
    True
    """
    _check_multispan(n_spans, span_length)
    n = check_positive_int("n", n)

    def count(w: np.ndarray) -> np.ndarray:
        return multispan_wittrick_williams_count(w, EI, rhoA, span_length, n_spans, k1, k2)

    modes = np.arange(1, int(n) + 1)
    # Upper bracket: clamped-clamped spans bound the count from below, start from a guess.
    hi = np.full(modes.shape, np.sqrt(EI / rhoA) / span_length**2)
    for _ in range(200):
        short = count(hi) < modes
        if not np.any(short):
            break
        hi = np.where(short, 2.0 * hi, hi)
    else:  # pragma: no cover - defensive
        raise RuntimeError("failed to bracket the natural frequencies")
    lo = np.zeros(modes.shape)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if np.all((hi - lo) <= 4 * np.finfo(float).eps * hi):
            break
        above = count(mid) >= modes
        hi = np.where(above, mid, hi)
        lo = np.where(above, lo, mid)
    omega_n = 0.5 * (lo + hi)
    return _polish_natural_frequencies(omega_n, EI, rhoA, span_length, int(n_spans), k1, k2) / (
        2 * np.pi
    )


def _polish_natural_frequencies(
    omega_n: np.ndarray,
    EI: float,
    rhoA: float,
    span_length: float,
    n_spans: int,
    k1: float,
    k2: float,
    rel_bracket: float = 1e-7,
) -> np.ndarray:
    """Refine Wittrick–Williams roots on the pole-free wave characteristic function.

    Near a simple real root ``ω*``, ``D(ω) = det(I − S r(ω)) ≈ D'(ω*)(ω − ω*)``, so
    ``g(ω) = Re(D(ω)/D')`` (``D'`` the secant slope over a bracket of relative half-width
    ``rel_bracket``) changes sign at ``ω*`` and is solved with Brent's method. The determinant
    of the dynamic stiffness used for the count has poles that can lie within ``~e^{−kL}`` of
    the zeros, which limits the bisection to ~1e−10 relative at high ``kL``; ``D`` has none.
    Roots whose bracket shows no sign change (or that are not separated from their
    neighbours by the bracket) are returned unchanged.
    """
    out = omega_n.copy()
    sep = np.diff(omega_n) / omega_n[:-1]

    def D(w: np.ndarray | float) -> np.ndarray:
        return _wave_characteristic(
            np.asarray(w, dtype=float), EI, rhoA, span_length, n_spans, k1, k2
        )

    for i, w0 in enumerate(omega_n):
        if (i > 0 and sep[i - 1] < 4 * rel_bracket) or (i < sep.size and sep[i] < 4 * rel_bracket):
            continue
        a, b = w0 * (1 - rel_bracket), w0 * (1 + rel_bracket)
        Da, Db = D(np.array([a, b]))
        slope = (Db - Da) / (b - a)
        if not np.isfinite(slope) or slope == 0:
            continue

        def g(w: float, slope: complex = slope) -> float:
            return float(np.real(D(w) / slope))

        ga, gb = g(a), g(b)
        if not (np.isfinite(ga) and np.isfinite(gb)) or ga * gb > 0:
            continue
        from scipy.optimize import brentq  # 0.25 s to import: only where a root is sought

        out[i] = brentq(g, a, b, xtol=1e-300, rtol=4 * np.finfo(float).eps)
    return out


# ----------------------------------------------------------------------------------------------
# Uniform beams
# ----------------------------------------------------------------------------------------------


def _clamped_free_roots(n: int) -> np.ndarray:
    """First ``n`` roots ``βL`` of ``1 + cos βL cosh βL = 0``, via ``cos x + 1/cosh x = 0``."""
    from scipy.optimize import brentq

    n = check_positive_int("n", n)

    def f(x: float) -> float:
        return float(np.cos(x) + 1.0 / np.cosh(x))

    return np.array(
        [
            brentq(f, (m - 1) * np.pi, m * np.pi, xtol=1e-15, rtol=4 * np.finfo(float).eps)
            for m in range(1, int(n) + 1)
        ]
    )


def clamped_free_natural_frequencies(EI: float, rhoA: float, L: float, n: int) -> np.ndarray:
    """Natural frequencies [Hz] of a uniform clamped–free Euler–Bernoulli beam.

    Roots ``βL`` of ``1 + cos βL cosh βL = 0`` (1.8751, 4.6941, 7.8548, …) solved as
    ``cos x + sech x = 0`` (well scaled for large ``x``), ``ω = β² √(EI/ρA)``. Section 4
    compares the first frequency of the multispan beam with such uniform beams.

    Parameters
    ----------
    EI : float
        Bending rigidity [N m²].
    rhoA : float
        Mass per unit length [kg/m].
    L : float
        Beam length [m].
    n : int
        Number of frequencies.

    Returns
    -------
    numpy.ndarray
        Shape ``(n,)``, ascending, in Hz.

    Raises
    ------
    ValueError
        If ``n`` is not a positive integer.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, L = 1.0e4, 10.0, 0.5
    >>> f = cont.clamped_free_natural_frequencies(EI, rhoA, L, 3)
    >>> beta_L = L * np.sqrt(2 * np.pi * f * np.sqrt(rhoA / EI))
    >>> beta_L.round(4).tolist()
    [1.8751, 4.6941, 7.8548]
    """
    beta = _clamped_free_roots(n) / L
    return beta**2 * np.sqrt(EI / rhoA) / (2 * np.pi)


def winkler_clamped_free_natural_frequencies(
    EI: float, rhoA: float, L: float, kf: float, n: int
) -> np.ndarray:
    """Natural frequencies [Hz] of a clamped–free beam on a uniform Winkler foundation.

    ``ω² = EI β⁴/ρA + kf/ρA`` with ``β`` the clamped–free roots (the foundation shifts every
    ``ω²`` by ``kf/ρA`` without changing the mode shapes). ``kf = k1 / span_length`` smears
    the deflection supports of the multispan beam (rotational springs are not represented).

    Parameters
    ----------
    EI : float
        Bending rigidity [N m²].
    rhoA : float
        Mass per unit length [kg/m].
    L : float
        Beam length [m].
    kf : float
        Foundation modulus [N/m²].
    n : int
        Number of frequencies.

    Returns
    -------
    numpy.ndarray
        Shape ``(n,)``, ascending, in Hz.

    Raises
    ------
    ValueError
        If ``n`` is not a positive integer.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import reference as cont
    >>> EI, rhoA, L, kf = 1.0e4, 10.0, 0.5, 2.0e5
    >>> f0 = cont.clamped_free_natural_frequencies(EI, rhoA, L, 3)
    >>> f = cont.winkler_clamped_free_natural_frequencies(EI, rhoA, L, kf, 3)
    >>> bool(np.allclose((2 * np.pi * f) ** 2 - (2 * np.pi * f0) ** 2, kf / rhoA))
    True
    """
    beta = _clamped_free_roots(n) / L
    return np.sqrt(EI * beta**4 / rhoA + kf / rhoA) / (2 * np.pi)
