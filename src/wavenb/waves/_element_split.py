"""Closed-form wave split of one beam element (private to :mod:`wavenb.waves`).

For the Hermite cubic element the eigenproblem ``T v = λ v`` of eqs. (5)–(8) is equivalent
to the ``2 × 2`` quadratic eigenproblem ``(Ẑ₂₁ + λ (Ẑ₁₁ + Ẑ₂₂) + λ² Ẑ₁₂) q̂ = 0`` of the
dimensionless impedance ``Ẑ = K̂ − μ M̂`` (eqs. 2, 28–29), and ``f̂ = (Ẑ₁₁ + λ Ẑ₁₂) q̂``.
The element is mirror-symmetric, so ``Ẑ₁₁ + Ẑ₂₂`` is diagonal and ``det`` of the quadratic
pencil divided by ``λ²`` is a quadratic in ``σ = λ + 1/λ``.  Written in ``τ = σ − 2`` it reads

    ``(12 + 12m + 7m²) τ² − (2μ + 476m²) τ − (12μ − 840m²) = 0``,  ``m = μ/420``,

which has no cancellation as ``μ → 0`` (``τ ≈ ±√μ``); ``λ = 1 + τ/2 ± w`` with
``w = √(τ (1 + τ/4))`` and ``λ − 1/λ = ±2w``.  With ``y = 1`` and
``D = 12 − 2m + (2 + 3m) τ`` (second row of the pencil, divided by ``λ``), the eigenvector is

    ``q̂ = [1, (6 + 13m) δ / D]``,
    ``f̂ = [δ ((12 + 12m + 7m²) τ − μ − 126m²) / (2D),
           −(2μ − 140m² + (24 + 108m + 28m²) τ) / (2D)]``,  ``δ = λ − 1/λ``,

each component free of the cancellation that forming ``V ∝ κ³`` from ``O(κ)`` terms would
cost at low frequency.  The partner ``1/λ`` flips ``δ``: its eigenvector is ``P v`` with
``P = diag(1, −1, −1, 1)``, exactly.  The state is ``[y, θ l, V l³/EI', M l²/EI']``
(``T = S T̂ S⁻¹``, :func:`wavenb.model.element.state_scaling`).

The backward error against the caller's balanced ``T`` and the eigenvector condition number
are returned, for the caller to send doubtful frequencies to the general split.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..model.element import frequency_parameter
from ..model.parameters import BeamParameters
from ._symplectic4 import _condition_mirrored

__all__ = ["element_split"]

_MIRROR = np.array([1.0, -1.0, -1.0, 1.0])


def element_split(omega: NDArray, beam: BeamParameters, t_bal: NDArray
                  ) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Closed-form eigen-split of the element's balanced transfer matrix (eqs. 5–8).

    Parameters
    ----------
    omega : ndarray, shape (n,)
        Angular frequencies in rad/s, ``ω > 0``.
    beam : BeamParameters
        The element.
    t_bal : ndarray, shape (n, 4, 4)
        ``T`` balanced with :func:`wavenb.conventions.state_balance`: only used to measure
        the backward error.

    Returns
    -------
    big : ndarray, shape (2, n)
        The root of larger modulus of each reciprocal pair (``|λ| ≥ 1`` up to round-off);
        the partners are ``1/big``.
    y : ndarray, shape (4, 2, n)
        Eigenvectors of ``big`` in physical units ``[y, θ, V, M]`` with ``y = 1``; the
        partners' are ``P y``, ``P = diag(1, −1, −1, 1)``.
    condition : ndarray, shape (n,)
        2-norm condition number of the unit-column balanced eigenvector matrix.
    backward : ndarray, shape (n,)
        Largest ``‖T v − λ v‖ / ‖T‖_F`` over the four balanced unit eigenpairs (``inf`` where
        not finite).
    """
    mu = frequency_parameter(omega, beam)
    m = mu / 420.0
    mm = m * m
    a2 = 12.0 + m * (12.0 + 7.0 * m)
    with np.errstate(divide="ignore", invalid="ignore"):
        # τ = σ − 2: a2 τ² − b1 τ − c0 = 0; ρ = σ + 2: a2 ρ² − e1 ρ + e0 = 0.  Constants that
        # vanish at a stop-band edge (m = 6: λ = 1; m = 4/17, 2/7: λ = −1) in factored form
        b1 = 28.0 * m * (30.0 + 17.0 * m)
        c0 = 840.0 * m * (6.0 - m)
        e1 = 4.0 * (24.0 + m * (234.0 + 133.0 * m))
        e0 = 24.0 * (17.0 * m - 4.0) * (7.0 * m - 2.0)
        tau_a = _big_root(b1, a2 * c0, a2)
        rho_a = _big_root(e1, -a2 * e0, a2)
        tau = np.stack([tau_a, -c0 / (a2 * tau_a)])  # (2, n): a pair per root
        rho_b = e0 / (a2 * rho_a)
        # a pair nearer σ = −2 takes ρ from its own quadratic (the root nearest τ + 4)
        near = tau + 4.0
        rho = np.where(np.abs(near - rho_a) <= np.abs(near - rho_b), rho_a, rho_b)
        minus = (tau + 2.0).real < 0
        rho = np.where(minus, rho, near)
        tau = np.where(minus, rho - 4.0, tau)
        w = 0.5 * np.sqrt(tau * rho)  # λ = 1 + τ/2 ± w, λ − 1/λ = ±2w
        half = 1.0 + 0.5 * tau
        w = np.where((np.conj(half) * w).real >= 0, w, -w)  # |1 + τ/2 + w| ≥ 1
        big = half + w
        delta = 2.0 * w
        # direction [D, θ̂ D, V̂ D, M̂ D] (dimensionless), no division yet
        den = np.where(minus, 2.0 * (2.0 - 7.0 * m) + (2.0 + 3.0 * m) * rho,
                       2.0 * (6.0 - m) + (2.0 + 3.0 * m) * tau)
        theta = (6.0 + 13.0 * m) * delta
        shear = 0.5 * delta * (a2 * tau - 42.0 * m * (10.0 + 3.0 * m))
        q = 24.0 + m * (108.0 + 28.0 * m)
        moment = -0.5 * np.where(minus, q * rho - 12.0 * (7.0 * m - 2.0) * (3.0 * m - 4.0),
                                 q * tau + 140.0 * m * (6.0 - m))
        # balanced coordinates: [y, θ/k, V/(EI k³), M/(EI k²)] = [ŷ, θ̂/κ, c V̂/κ³, c M̂/κ²]
        kl = beam.wavenumber(omega) * beam.length
        ratio = 1.0 + 1j * beam.eps
        g1 = 1.0 / kl
        g2 = g1 * g1
        g3 = (ratio * g1) * g2
        g2 = ratio * g2
        u = np.stack([den, theta * g1, shear * g3, moment * g2])  # (4, 2, n)
        norm = np.sqrt(np.einsum("ikn,ikn->kn", u.real, u.real)
                       + np.einsum("ikn,ikn->kn", u.imag, u.imag))
        u = u / norm
        # physical, y = 1
        inv = 1.0 / den
        length = beam.length
        rig = beam.complex_rigidity
        y = np.stack([np.ones_like(den), theta * (inv / length),
                      shear * (inv * (rig / length**3)), moment * (inv * (rig / length**2))])
    condition = _condition_mirrored(u[:, 0], u[:, 1], _MIRROR)
    backward = _backward_error(t_bal, big, u)
    return big, y, condition, backward


def _big_root(b: NDArray, c: NDArray, a: NDArray) -> NDArray:
    """Root of larger modulus of ``a x² − b x − c / a = 0``, i.e. ``(b ± √(b² + 4c)) / 2a``
    with the sign that avoids cancellation."""
    root = np.sqrt(b * b + 4.0 * c)
    root = np.where((np.conj(b) * root).real >= 0, root, -root)
    return (b + root) / (2.0 * a)


def _backward_error(t_bal: NDArray, big: NDArray, u: NDArray) -> NDArray:
    """``max ‖T v − λ v‖ / ‖T‖_F`` over ``(big, u)`` and the mirrored ``(1/big, P u)``.

    Row ``i`` of ``T u`` is split into the columns that ``P`` keeps (``s``) and flips
    (``r``): ``T u = s + r`` and ``T P u = s − r``, so the mirrored pairs cost no products.
    """
    n = t_bal.shape[0]
    t = np.ascontiguousarray(np.moveaxis(t_bal, 0, -1))  # (4, 4, n)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        small = 1.0 / big
        worst_direct = np.zeros(big.shape)
        worst_mirror = np.zeros(big.shape)
        for i in range(4):
            row = t[i]
            s = row[0] * u[0] + row[3] * u[3]
            r = row[1] * u[1] + row[2] * u[2]
            res = s + r - big * u[i]
            worst_direct += res.real ** 2 + res.imag ** 2
            res = s - r - _MIRROR[i] * (small * u[i])
            worst_mirror += res.real ** 2 + res.imag ** 2
        worst = np.maximum(worst_direct.max(axis=0), worst_mirror.max(axis=0))
        tn = t_bal.reshape(n, 16)
        scale = np.sqrt(np.einsum("ij,ij->i", tn.real, tn.real)
                        + np.einsum("ij,ij->i", tn.imag, tn.imag))
        backward = np.sqrt(worst) / scale
    return np.where(np.isfinite(backward), backward, np.inf)
