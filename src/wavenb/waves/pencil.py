"""The wave split of a cell of any size, from the pencil of eq. (1), with one eigen-solve.

For a cell with ``n`` DOFs per face, ``[q; f]_{i+1} = λ [q; f]_i`` is the generalised
eigenproblem ``B y = λ A y`` with

.. math:: A = \\begin{bmatrix} Z_{lr} & 0 \\\\ Z_{rr} & I \\end{bmatrix}, \\qquad
          B = \\begin{bmatrix} -Z_{ll} & I \\\\ -Z_{rl} & 0 \\end{bmatrix},

so ``T = A⁻¹ B`` (eq. 4) is never formed: for a solid cell ``Z_lr`` is nearly singular
(evanescent waves with ``|λ|`` of ``1e-30``) and ``T`` would be useless.  The pencil is
balanced (rows and columns, :func:`wavenb.waves.fe_cell_balance`) and solved through the Cayley
transform ``C = (B − σA)⁻¹ (B + σA)``, whose eigenvalues ``c = (λ + σ)/(λ − σ)`` are all of
moderate size for ``|σ| = 1`` away from the spectrum: one LAPACK ``eig`` per frequency.
Of two shifts, the one with the smaller ``max |C|`` is kept.

Nothing here assumes symmetric matrices.  The direction of a wave with ``|λ| = 1`` comes
from causality: it travels right when it decays for ``s = jω + δ``, ``δ → 0⁺``, that is when
``Im(λ'/λ) < 0`` with ``λ' = dλ/dω`` from the left and right eigenvectors
(``λ' = w^H (B' − λA') y / w^H A y``).  For a symmetric cell this is the sign of the power
flow (group velocity and energy velocity agree), which :func:`power_directions` reads more
cheaply; a non-symmetric cell (u–p fluid–structure form) has no such power on its DOFs.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .decomposition import (
    UNIT_TOLERANCE,
    WaveDecomposition,
    _normalise,
    _warn_ill_conditioned,
    order_waves,
    power_directions,
)

__all__ = ["pencil_waves", "cayley", "cayley_eigenvalues", "PAIR_CHECK_FLOOR",
           "CAUSALITY_TOLERANCE"]

_SHIFTS = (np.exp(1.1j), np.exp(2.3j))
"""The Cayley shifts tried, on the unit circle and away from ``±1``, ``±j`` and each other's
conjugates (a conjugate-symmetric spectrum hits ``σ`` and ``σ̄`` together)."""

_SECOND_SHIFT = 1e3
"""``max |C|`` above which the second shift is tried (an eigenvalue is within about
``2/1e3`` of the first)."""

PAIR_CHECK_FLOOR = 1e-6
"""``|λ|`` below which a computed pair is not held to ``|λλ' − 1| ≤ PAIR_TOLERANCE``: from the
Cayley eigenvalue ``c ≈ −1`` a wave that decays by more than ``1e6`` over one cell keeps only
about ``u/|λ|`` of relative accuracy (its partner likewise), while its eigenvector, in the
invariant subspace of such waves, stays accurate."""

CAUSALITY_TOLERANCE = 1e-6
"""``|Im(λ'/λ)| / |λ'/λ|`` below which the causal direction of an undamped wave is taken as
undecided (a pair coalescing at a stop-band edge)."""


def _blocks(Z: NDArray, identity: bool) -> tuple[NDArray, NDArray]:
    """``A`` and ``B`` of the pencil from ``Z`` (or their ``ω``-derivatives from ``Z'``,
    ``identity=False``: the identity blocks are constant)."""
    n = Z.shape[-1] // 2
    z_ll, z_lr, z_rl, z_rr = Z[..., :n, :n], Z[..., :n, n:], Z[..., n:, :n], Z[..., n:, n:]
    eye = np.broadcast_to(np.eye(n) if identity else np.zeros((n, n)), z_ll.shape)
    zero = np.zeros_like(z_ll)
    A = np.concatenate([np.concatenate([z_lr, zero], -1), np.concatenate([z_rr, eye], -1)], -2)
    B = np.concatenate([np.concatenate([-z_ll, eye], -1), np.concatenate([-z_rl, zero], -1)],
                       -2)
    return A, B


def _balanced(M: NDArray, scale: NDArray) -> NDArray:
    """``R M D`` with ``D = diag(scale)`` on the state and ``R`` the force rows' ``1/√d``."""
    n = M.shape[-1] // 2
    rows = np.concatenate([scale[..., :n], scale[..., :n]], axis=-1)
    return rows[..., :, None] * M * scale[..., None, :]


def cayley(A: NDArray, B: NDArray) -> tuple[NDArray, NDArray]:
    """The Cayley transform ``C = (B − σA)⁻¹ (B + σA)`` of the balanced pencil, and its shift.

    ``σ`` is the first of :data:`_SHIFTS`, or the second where that gives the smaller
    ``max |C|`` after the first exceeded :data:`_SECOND_SHIFT`.

    Parameters
    ----------
    A, B : ndarray, shape (..., 2n, 2n)
        The balanced pencil ``B y = λ A y``.

    Returns
    -------
    C : ndarray, shape (..., 2n, 2n)
        The transform, whose eigenvalues are ``c = (λ + σ)/(λ − σ)``.
    sigma : ndarray, shape (...)
        The shift used at each frequency.
    """
    sigma = np.full(A.shape[:-2], _SHIFTS[0])
    C = np.linalg.solve(B - _SHIFTS[0] * A, B + _SHIFTS[0] * A)
    size = np.max(np.abs(C), axis=(-2, -1))
    retry = ~(size <= _SECOND_SHIFT)
    if np.any(retry):
        a, b = A[retry], B[retry]
        with np.errstate(all="ignore"):
            c2 = np.linalg.solve(b - _SHIFTS[1] * a, b + _SHIFTS[1] * a)
        better = np.max(np.abs(c2), axis=(-2, -1)) < size[retry]
        where = np.flatnonzero(retry.ravel())[better]
        C.reshape((-1,) + C.shape[-2:])[where] = c2[better]
        sigma.reshape(-1)[where] = _SHIFTS[1]
    return C, sigma


def cayley_eigenvalues(c: NDArray, sigma: NDArray, omega: NDArray) -> NDArray:
    """``λ = σ (c + 1)/(c − 1)`` from the eigenvalues ``c`` of :func:`cayley`; raises where one
    is infinite (the faces are not coupled through every DOF), naming the frequency."""
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = sigma[..., None] * (c + 1) / (c - 1)
    if not np.all(np.isfinite(lam)):
        bad = np.flatnonzero(~np.all(np.isfinite(lam), axis=-1).ravel())
        f_hz = np.ravel(np.broadcast_to(omega, lam.shape[:-1]))[bad[0]] / (2 * np.pi)
        raise ValueError(f"the cell's wave split failed (an infinite eigenvalue: Z_lr and Z_rr "
                         f"share a null vector, so the faces are not coupled through every "
                         f"DOF) at {bad.size} frequencies, first f = {f_hz:.6g} Hz")
    return lam


def pencil_waves(Z: NDArray[np.complex128], omega: NDArray[np.float64],
                 scale: NDArray[np.float64], symmetric: bool, derivative=None,
                 warn: bool = True) -> WaveDecomposition:
    """Split the pencil of ``Z`` into ``n`` right- and ``n`` left-going waves.

    Parameters
    ----------
    Z : ndarray, shape (..., 2n, 2n)
        The cell's impedance on ``[left; right]`` (eq. 1).
    omega : ndarray, shape (...)
        Angular frequencies, ``ω > 0``.
    scale : ndarray, shape (..., 2n)
        State balance ``[1/√d, √d]`` (:func:`wavenb.waves.fe_cell_balance`).
    symmetric : bool
        Whether the cell is symmetric: undamped waves are then directed by power flow,
        otherwise by causality.
    derivative : callable, optional
        ``derivative(index)`` returns ``dZ/dω`` at ``omega[index]`` (a boolean mask); needed
        for a non-symmetric cell with undamped waves.
    warn : bool, optional
        Warn where the split is ill-conditioned.

    Returns
    -------
    WaveDecomposition
        Ordered as :func:`wavenb.decompose` orders (right-going by decreasing modulus, then
        the partners); ``condition`` is ``‖V‖₁ ‖V⁻¹‖₁`` of the balanced unit eigenvectors.
    """
    A, B = (_balanced(m, scale) for m in _blocks(Z, True))
    C, sigma = cayley(A, B)
    c, V = np.linalg.eig(C)
    lam = cayley_eigenvalues(c, sigma, omega)
    V_inv = np.linalg.inv(V)
    condition = np.max(np.sum(np.abs(V), axis=-2), axis=-1) * np.max(
        np.sum(np.abs(V_inv), axis=-2), axis=-1)
    Y = V * scale[..., :, None]
    if symmetric:
        right, decided = power_directions(lam, Y, omega)
    else:
        right, decided = _causal_directions(lam, V, V_inv, A, B, sigma, scale, omega,
                                            derivative)
    order, undecided = order_waves(lam, right, decided, omega, PAIR_CHECK_FLOOR)
    result = WaveDecomposition(
        eigenvalues=np.take_along_axis(lam, order, axis=-1),
        Y=_normalise(np.take_along_axis(Y, order[..., None, :], axis=-1)),
        condition=condition, omega=omega, undecided=undecided)
    if warn:
        _warn_ill_conditioned(result, stacklevel=4)
    return result


def _causal_directions(lam, V, V_inv, A, B, sigma, scale, omega, derivative):
    """``right`` and ``decided`` with undamped waves directed by causality (module doc)."""
    log_mod = np.log(np.abs(lam))
    undamped = np.abs(log_mod) <= UNIT_TOLERANCE
    right = log_mod < 0
    decided = ~undamped
    hit = np.any(undamped, axis=-1)
    if not np.any(hit):
        return right, decided
    if derivative is None:
        raise ValueError("undamped waves of a non-symmetric cell need dZ/dω to be directed")
    dA, dB = (_balanced(m, scale[hit]) for m in _blocks(derivative(hit), False))
    v, lam_h = V[hit], lam[hit]
    rhs = np.concatenate([dB @ v - (dA @ v) * lam_h[..., None, :], A[hit] @ v], axis=-1)
    g = np.linalg.solve(B[hit] - sigma[hit][..., None, None] * A[hit], rhs)
    m = v.shape[-1]
    w = V_inv[hit]                                    # left eigenvectors: W^H = V⁻¹ (B − σA)⁻¹
    num = np.einsum("...ki,...ik->...k", w, g[..., :m])
    den = np.einsum("...ki,...ik->...k", w, g[..., m:])
    with np.errstate(divide="ignore", invalid="ignore"):
        rate = num / den / lam_h                      # λ'/λ
    sure = np.abs(rate.imag) > CAUSALITY_TOLERANCE * np.abs(rate)
    und = undamped[hit]
    right_h, decided_h = right[hit], decided[hit]
    right_h = np.where(und & sure, rate.imag < 0, right_h)
    decided_h = decided_h | (und & sure)
    right[hit], decided[hit] = right_h, decided_h
    return right, decided
