"""Closed-form wave split of one beam element (private to :mod:`wavenb.waves`).

For the Hermite cubic element the eigenproblem ``T v = λ v`` of eqs. (5)–(8) is equivalent
to the ``2 × 2`` quadratic eigenproblem ``(Ẑ₂₁ + λ (Ẑ₁₁ + Ẑ₂₂) + λ² Ẑ₁₂) q̂ = 0`` of the
dimensionless impedance ``Ẑ = K̂ − μ M̂`` (eqs. 2, 28–29), with ``f̂ = (Ẑ₁₁ + λ Ẑ₁₂) q̂``.
The element is mirror-symmetric, so ``Ẑ₁₁ + Ẑ₂₂`` is diagonal, and the determinant of the
pencil divided by ``λ²`` is a quadratic in ``σ = λ + 1/λ`` (eq. 8: reciprocal pairs).  With
``m = μ/420`` it reads, in ``τ = σ − 2`` and in ``ρ = σ + 2``,

    ``a τ² − 28m (30 + 17m) τ − 840m (6 − m) = 0``,
    ``a ρ² − 4 (24 + 234m + 133m²) ρ + 24 (17m − 4)(7m − 2) = 0``,  ``a = 12 + 12m + 7m²``.

Each pair takes ``τ`` from the first, or ``ρ`` from the second where ``σ`` is nearer ``−2``,
so the small one is accurate; the constants that vanish at a stop-band edge (``m = 6``:
``λ = 1``; ``m = 4/17, 2/7``: ``λ = −1``) are evaluated in factored form.  Then
``λ = 1 + τ/2 ± w`` with ``w = √(τρ)/2`` and ``δ = λ − 1/λ = ±2w``, and with ``y = 1`` the
eigenvector is ``[D, (6 + 13m) δ, δ (a τ − 42m (10 + 3m))/2, −(qτ + 140m (6 − m))/2] / D``
(``q = 24 + 108m + 28m²``, ``D = 2 (6 − m) + (2 + 3m) τ``; near ``σ = −2`` the same
expressions in ``ρ``): no component is formed by cancellation, as ``V ∝ κ³`` from ``O(κ)``
terms would be at low frequency.  The partner ``1/λ`` flips the sign of ``δ``, so its
eigenvector is ``P v``, ``P = diag(1, −1, −1, 1)``.  The state is
``[y, θ l, V l³/EI', M l²/EI']`` (``T = S T̂ S⁻¹``, :func:`wavenb.model.element.state_scaling`).

These polynomials in ``m`` are derived by sympy from the derivation's ``T̂(μ)``: the two
quadratics (:func:`wavenb.symbolic.derivation.element_split_quadratics`) and the eigenvector
entries, solved in the form above, which cancels nothing
(:func:`wavenb.symbolic.derivation.element_split_eigenvectors`); the code generator prints
them into :mod:`wavenb.model._generated`, factored where they vanish and otherwise in Horner
form.  :func:`coefficients` gathers them; it takes a sympy symbol as well as an array, and
``tests/test_symbolic.py`` proves them exact against ``T̂(μ)`` again (``T̂ v̂ = λ v̂`` for both
roots of a pair, modulo the quadratic).  Every call also measures the backward error of its
eigenpairs against the generated ``T̂`` (in the balanced coordinates of
:func:`wavenb.conventions.state_balance`) and returns it with the eigenvector condition
number, for the caller to send doubtful frequencies to the general split
(``tests/test_waves_fast.py`` also checks the split against a 40-digit one).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..model.element import (
    dimensionless_transfer_entries,
    element_split_eigenvectors,
    element_split_quadratics,
    frequency_parameter,
)
from ..model.parameters import BeamParameters

__all__ = ["coefficients", "element_split"]

_PLUS, _MINUS = (0, 3), (1, 2)  # components that P = diag(1, −1, −1, 1) keeps and flips


_Split = tuple[NDArray, NDArray, tuple[NDArray, NDArray, NDArray], NDArray, NDArray]


def coefficients(m: Any) -> dict[str, Any]:
    """The polynomials in ``m = μ/420`` of the closed-form split (module docstring).

    Only ``+``, ``−`` and ``×`` of ``m`` and integer constants, so ``m`` may be an array or a
    sympy symbol (the proof in ``tests/test_symbolic.py``); each is written in the form it is
    evaluated in (the constants that vanish at a stop-band edge factored).

    Returns
    -------
    dict
        ``a`` (leading coefficient of both quadratics), ``tau_b``, ``tau_c`` (``a τ² − tau_b τ
        − tau_c = 0``), ``rho_b``, ``rho_c`` (``a ρ² − rho_b ρ + rho_c = 0``), ``den_tau``,
        ``den_rho`` (``D = c₀ + c₁ τ`` or ``c₀ + c₁ ρ``, pairs ``(c₀, c₁)``), ``theta``
        (``θ̂ D = theta δ``), ``shear`` (``V̂ D = δ (a τ − shear)/2``), ``q``, ``moment_tau``,
        ``moment_rho`` (``M̂ D = −(q τ + moment_tau)/2 = −(q ρ − moment_rho)/2``).
    """
    a, tau_b, tau_c, rho_b, rho_c = element_split_quadratics(m)
    d0, d1, e0, e1, theta, shear, q, moment_tau, moment_rho = element_split_eigenvectors(m)
    return {"a": a, "tau_b": tau_b, "tau_c": tau_c, "rho_b": rho_b, "rho_c": rho_c,
            "den_tau": (d0, d1), "den_rho": (e0, e1), "theta": theta, "shear": shear, "q": q,
            "moment_tau": moment_tau, "moment_rho": moment_rho}


def element_split(omega: NDArray, beam: BeamParameters) -> _Split | None:
    """Closed-form eigen-split of the element's transfer matrix (eqs. 5–8).

    Parameters
    ----------
    omega : ndarray, shape (n,)
        Angular frequencies in rad/s, ``ω > 0``.
    beam : BeamParameters
        The element.

    Returns
    -------
    big : ndarray, shape (2, n)
        The root of larger modulus of each reciprocal pair (``|λ| ≥ 1`` up to round-off).
    small : ndarray, shape (2, n)
        Its partner ``1/big``.
    y : tuple of three ndarrays, shape (2, n)
        ``θ``, ``V`` and ``M`` of the eigenvectors of ``big`` in physical units with
        ``y = 1``; the partners' are ``−θ``, ``−V``, ``M``.
    condition : ndarray, shape (n,)
        2-norm condition number of the eigenvector matrix in balanced coordinates, unit
        columns (as :func:`wavenb.waves._symplectic4._condition_mirrored`).
    backward : ndarray, shape (n,)
        Largest ``‖T v − λ v‖ / ‖T‖_F`` of the four balanced unit eigenpairs (``inf`` where
        not finite).

    ``None`` where ``T̂`` is not finite somewhere (the caller's general path reports it).
    """
    # Temporaries are dropped as soon as they are used: a call's peak memory is what the
    # allocator hands back to the system at its end and page-faults in again at the next
    # call, which cost as much as the arithmetic before.
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # (overflow: None below, and the general path raises the error)
        mu = frequency_parameter(omega, beam)
        m = mu / 420.0
        coef = coefficients(m)
        a2 = coef["a"]
        # τ = σ − 2 and ρ = σ + 2, constants vanishing at an edge in factored form
        c0 = coef["tau_c"]
        e0 = coef["rho_c"]
        tau_a = _big_root(coef["tau_b"], a2 * c0, a2)
        rho_a = _big_root(coef["rho_b"], -a2 * e0, a2)
        rho_b = e0 / (a2 * rho_a)
        tau = np.stack([tau_a, -c0 / (a2 * tau_a)])  # (2, n): a pair per root
        del c0, e0, tau_a
        # a pair nearer σ = −2 takes ρ from its own quadratic (the root nearest τ + 4)
        rho = tau + 4.0
        minus = (tau + 2.0).real < 0
        rho = np.where(minus, np.where(np.abs(rho - rho_a) <= np.abs(rho - rho_b),
                                       rho_a, rho_b), rho)
        del rho_a, rho_b
        tau = np.where(minus, rho - 4.0, tau)
        w = _sqrt(tau * rho)
        w *= 0.5  # λ = 1 + τ/2 ± w
        big = 0.5 * tau
        big += 1.0
        w = np.where((big.real * w.real + big.imag * w.imag) >= 0, w, -w)  # |λ| ≥ 1
        big += w
        w += w  # δ = λ − 1/λ
        # direction [D, θ̂ D, V̂ D, M̂ D] of the big root's wave (dimensionless)
        (d0_rho, d1_rho), (d0_tau, d1_tau) = coef["den_rho"], coef["den_tau"]
        den = np.where(minus, d0_rho + d1_rho * rho, d0_tau + d1_tau * tau)
        shear = a2 * tau - coef["shear"]
        shear *= w
        shear *= 0.5
        q = coef["q"]
        moment = np.where(minus, q * rho - coef["moment_rho"], q * tau + coef["moment_tau"])
        moment *= -0.5
        del tau, rho, minus, q
        w *= coef["theta"]
        del coef
        direction = [den, w, shear, moment]
        del w, shear, moment
        # balanced = G · dimensionless, G = [1, 1/κ, c/κ³, c/κ²] (c = 1 + jε, κ = k l);
        # only |G|² is needed: the condition number and the residual norms are phase-free
        g1 = 1.0 / (beam.wavenumber(omega) * beam.length)
        g1 *= g1
        g2 = (1.0 + beam.eps**2) * g1 * g1
        weight = [None, g1, g2 * g1, g2]
        del g1, g2
        power = [x.real * x.real + x.imag * x.imag for x in direction]
        for k in (1, 2, 3):
            power[k] *= weight[k]
        norm2 = power[0] + power[1] + power[2] + power[3]
        condition = _condition(direction, weight, power, norm2)
        del power
        small = 1.0 / big
        backward = _backward_error(dimensionless_transfer_entries(mu), big, small, direction,
                                   weight, norm2)
        if backward is None:
            return None
        del norm2, weight
        inv = 1.0 / den
        length = beam.length
        rig = beam.complex_rigidity
        y = (direction[1] * (inv / length), direction[2] * (inv * (rig / length**3)),
             direction[3] * (inv * (rig / length**2)))
    return big, small, y, condition, backward


def _sqrt(z: NDArray) -> NDArray:
    """Principal square root of a complex array in real arithmetic (``numpy.sqrt`` of a
    complex array is several times slower)."""
    x, y = z.real, z.imag
    t = np.sqrt(0.5 * (np.abs(z) + np.abs(x)))
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.where(t > 0, 0.5 * y / t, 0.0)
    out = np.empty(z.shape, dtype=complex)
    right = x >= 0
    out.real = np.where(right, t, np.abs(h))
    out.imag = np.where(right, h, np.copysign(t, y))
    return out


def _big_root(b: NDArray, c: NDArray, a: NDArray) -> NDArray:
    """Root of larger modulus of ``a x² − b x − c/a = 0``, ``(b ± √(b² + 4c)) / 2a`` with the
    sign that avoids cancellation."""
    root = _sqrt(b * b + 4.0 * c)
    root = np.where((b.real * root.real + b.imag * root.imag) >= 0, root, -root)
    return (b + root) / (2.0 * a)


def _condition(direction: list, weight: list, power: list, norm2: NDArray) -> NDArray:
    """2-norm condition number of ``[v_a, P v_a, v_b, P v_b]`` (balanced, unit columns).

    The closed form of :func:`wavenb.waves._symplectic4._condition_mirrored`, from the
    unnormalised directions: ``|v_k|²`` and ``conj(v_a,k) v_b,k`` carry the balancing only
    through ``|G_k|²``.
    """
    inv = 1.0 / norm2  # (2, n)
    signed = (power[0] + power[3] - power[1] - power[2]) * inv
    alpha, beta = signed[0], signed[1]
    scale = 2.0 * np.sqrt(inv[0] * inv[1])

    def inner(ks):
        total = 0.0
        for k in ks:
            term = np.conj(direction[k][0]) * direction[k][1]
            total = total + (term if weight[k] is None else term * weight[k])
        return total * scale

    z_plus, z_minus = inner(_PLUS), inner(_MINUS)
    mid, half = 0.5 * (alpha + beta), 0.5 * (alpha - beta)
    hh = half * half
    r_plus = np.sqrt(hh + z_plus.real ** 2 + z_plus.imag ** 2)
    r_minus = np.sqrt(hh + z_minus.real ** 2 + z_minus.imag ** 2)
    eta_max = np.maximum(mid + r_plus, -mid + r_minus)
    eta_min = np.minimum(mid - r_plus, -mid - r_minus)
    cond = np.sqrt((1.0 + eta_max) / (1.0 + eta_min))
    return np.where((1.0 + eta_min) > 0, cond, np.inf)


def _backward_error(t_hat: list, big: NDArray, small: NDArray, direction: list,
                    weight: list, norm2: NDArray) -> NDArray | None:
    """``max ‖T v − λ v‖ / ‖T‖_F`` over ``(big, v)`` and the mirrored ``(1/big, P v)``, in
    balanced coordinates; ``None`` if ``T̂`` is not finite somewhere.

    ``T_bal = G T̂ G⁻¹``, so the balanced residual of ``v = G v̂`` is ``G (T̂ v̂ − λ v̂)`` and
    ``‖T_bal‖_F² = Σ |T̂_ij|² |G_i|² / |G_j|²``.  Row ``i`` of ``T̂ v̂`` is split into the
    columns that ``P`` keeps (``s``) and flips (``r``): ``T̂ v̂ = s + r`` and
    ``T̂ P v̂ = s − r``, so the mirrored pairs cost no products.  The rows of ``t_hat`` are
    released as they are used (the list is emptied).
    """
    inverse = [None] + [1.0 / w for w in weight[1:]]
    worst_direct = 0.0
    worst_mirror = 0.0
    frob = 0.0
    for i in range(4):
        row = t_hat[i]
        t_hat[i] = None
        s = row[0] * direction[0] + row[3] * direction[3]
        r = row[1] * direction[1] + row[2] * direction[2]
        res_d = s + r - big * direction[i]
        s -= r
        res_m = s - small * direction[i] if i in _PLUS else s + small * direction[i]
        del s, r
        d2 = res_d.real ** 2 + res_d.imag ** 2
        m2 = res_m.real ** 2 + res_m.imag ** 2
        del res_d, res_m
        norm_row = 0.0
        for j in range(4):
            a = np.abs(row[j])
            a *= a
            norm_row = norm_row + (a if inverse[j] is None else a * inverse[j])
        del row
        if weight[i] is not None:
            d2 *= weight[i]
            m2 *= weight[i]
            norm_row = norm_row * weight[i]
        worst_direct = worst_direct + d2
        worst_mirror = worst_mirror + m2
        frob = frob + norm_row
        del d2, m2, norm_row
    if not np.all(np.isfinite(frob)):  # a sum of squares: some entry of T̂ is not finite
        return None
    worst = np.maximum(worst_direct, worst_mirror)
    worst /= norm2
    backward = np.sqrt(worst.max(axis=0) / frob)
    return np.where(np.isfinite(backward), backward, np.inf)
