"""Analytic continuation of the element's eigenvalues off the imaginary axis (eq. 9).

Eq. (9) asks for transfer functions with ``H*(jω) = H(−jω)``.  Following ``λ1(s)`` and
``λ2(s)`` along a half circle from ``jω`` to ``−jω`` shows that ``λ1`` continues to the
conjugate of ``λ2`` (so that neither satisfies eq. 9 alone), while ``α`` and ``β`` of the
real-Jordan form (eq. 11) each continue to their own conjugates.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import permutations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies
from ..model.element import dimensionless_transfer_matrix, state_scaling
from ..model.parameters import BeamParameters
from .decomposition import WavePairs, element_waves
from .dispersion import _undamped_mu

__all__ = ["EigenvalueContinuation", "half_circle_path", "continue_eigenvalues"]

@dataclass(frozen=True)
class EigenvalueContinuation(WavePairs):
    """Eigenvalues and eigenvectors of ``T(s)`` followed continuously along paths in ``s``.

    The result of :func:`continue_eigenvalues`.

    Parameters
    ----------
    s : ndarray, shape (..., m)
        The path(s); the path parameter is the last axis.
    eigenvalues : ndarray, shape (..., m, 4)
        ``[λ1, λ2, λ3, λ4]`` along each path, labelled at the start ``s = jω`` as
        :func:`decompose` labels them (``λ3 = 1/λ1``, ``λ4 = 1/λ2``).
    Y : ndarray, shape (..., m, 4, 4)
        Eigenvectors in the same order, displacement component 1.

    Attributes
    ----------
    lam1, lam2 : ndarray, shape (..., m)
        ``λ1`` and ``λ2`` followed along each path.
    alpha, beta : ndarray, shape (..., m)
        ``α`` and ``β`` of eq. (11) along each path.
    Y_tilde : ndarray, shape (..., m, 4, 4)
        ``Ỹ = Y Q`` of eq. (13) along each path.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> path = wn.waves.half_circle_path(2 * np.pi * np.array([100.0]), points=201)
    >>> cont = wn.waves.continue_eigenvalues(path, beam)
    >>> cont.s.shape, cont.eigenvalues.shape, cont.Y.shape
    ((1, 201), (1, 201, 4), (1, 201, 4, 4))
    """

    s: NDArray[np.complex128]
    eigenvalues: NDArray[np.complex128]
    Y: NDArray[np.complex128]


def half_circle_path(omega: ArrayLike, points: int = 401) -> NDArray[np.complex128]:
    """Half circle ``s = ω e^{jφ}``, ``φ`` from ``π/2`` to ``−π/2`` (eq. 9's two ends).

    From ``jω`` to ``−jω`` through the right half plane at constant ``|s| = ω``: the path
    along which :func:`continue_eigenvalues` follows the eigenvalues.

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s (the radius), any shape, ``ω > 0``.
    points : int, optional
        Points along each path, at least 3 (default 401).

    Returns
    -------
    ndarray, shape (*omega.shape, points)
        Complex ``s`` in rad/s, the path parameter last.

    Raises
    ------
    ValueError
        If ``omega`` is invalid or ``points < 3``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> path = wn.waves.half_circle_path(np.array([2.0, 5.0]), points=5)
    >>> path.shape
    (2, 5)
    >>> print(np.round(path[1, [0, 2, 4]], 6).tolist())          # jω, ω, −jω
    [5j, (5+0j), -5j]
    >>> bool(np.allclose(np.abs(path), [[2.0], [5.0]], rtol=1e-15, atol=0))
    True
    """
    omega = as_frequencies(omega)
    if int(points) < 3:
        raise ValueError(f"points must be at least 3, got {points!r}")
    phi = np.linspace(np.pi / 2, -np.pi / 2, int(points))
    return omega[..., None] * np.exp(1j * phi)


def continue_eigenvalues(path_s: ArrayLike, beam: BeamParameters) -> EigenvalueContinuation:
    """Follow the eigenvalues of ``T(s)`` (``element.transfer_matrix_laplace``) along paths.

    Each path starts on the positive imaginary axis, ``s₀ = jω``, where the eigenvalues are
    labelled by :func:`decompose` (``λ1``, ``λ2``, ``1/λ1``, ``1/λ2``).  All points are
    eigen-solved at once (batched); between consecutive points the labels are carried by
    the assignment minimising the total eigenvalue displacement, and a step is accepted only
    if every eigenvalue moved by less than half the smallest gap between eigenvalues, so the
    assignment is unambiguous.  ``T(s)`` is analytic in ``s`` (``μ ∝ s²``), so this follows
    the analytic continuation of each ``λ_i(s)``.

    Parameters
    ----------
    path_s : array_like, shape (..., m)
        Paths in the ``s`` plane, parameter along the last axis, e.g. :func:`half_circle_path`.
    beam : BeamParameters
        Must have ``eps = 0``: the hysteretic factor ``1 + jε`` is not analytic in ``s``.

    Returns
    -------
    EigenvalueContinuation
        The path(s), the labelled eigenvalues ``(..., m, 4)`` and eigenvectors
        ``(..., m, 4, 4)``.

    Raises
    ------
    ValueError
        If ``beam.eps ≠ 0``, a path does not start at ``jω`` (``ω > 0``), or a step is too
        coarse for an unambiguous assignment (use more points).

    Examples
    --------
    Eq. (9) fails for ``λ1`` and ``λ2`` separately (``λ1`` continues to the conjugate of
    ``λ2``) but holds for ``α`` and ``β`` of the real-Jordan form:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> path = wn.waves.half_circle_path(2 * np.pi * np.array([100.0, 500.0]), points=201)
    >>> cont = wn.waves.continue_eigenvalues(path, beam)
    >>> start, end = 0, -1                                  # s = jω and s = −jω
    >>> bool(np.allclose(cont.lam1[:, end], cont.lam2[:, start].conj(), rtol=1e-9, atol=0))
    True
    >>> bool(np.allclose(cont.lam1[:, end], cont.lam1[:, start].conj(), rtol=1e-3, atol=0))
    False
    >>> bool(np.allclose(cont.alpha[:, end], cont.alpha[:, start].conj(), rtol=1e-9, atol=0))
    True
    >>> bool(np.allclose(cont.beta[:, end], cont.beta[:, start].conj(), rtol=1e-9, atol=0))
    True
    """
    if beam.eps != 0.0:
        raise ValueError("continue_eigenvalues needs beam.eps = 0 (1 + jε is not analytic in s)")
    s = np.asarray(path_s, dtype=complex)
    if s.ndim < 1 or s.shape[-1] < 2:
        raise ValueError("path_s must have at least two points along its last axis")
    if not np.all(np.isfinite(s)):
        raise ValueError("path_s must be finite")
    s0 = s[..., 0]
    if np.any(np.abs(s0.real) > 1e-12 * np.abs(s0)) or np.any(s0.imag <= 0):
        raise ValueError("every path must start on the positive imaginary axis, s = jω, ω > 0")
    # Dimensionless eigen-solve (T = S T̂ S⁻¹ with real S for ε = 0), then back to [y, θ, V, M].
    scale = state_scaling(beam).real
    t_hat = dimensionless_transfer_matrix(_undamped_mu(-1j * s, beam).astype(complex))
    lam, vec = np.linalg.eig(t_hat)
    start = element_waves(s0.imag, beam, warn=False)
    # Label the eigenvalues at s₀ like the wave decomposition does.
    d0 = np.abs(lam[..., 0, :, None] - start.eigenvalues[..., None, :])
    order = np.argmin(d0, axis=-2)  # for each label, the index of the matching eigenvalue
    m = s.shape[-1]
    perms = np.array(list(permutations(range(4))))
    # Step k → k+1: cost of assigning eigenvalue perm[i] at k+1 to eigenvalue i at k.
    prev, nxt = lam[..., :-1, :], lam[..., 1:, :]
    moves = np.abs(nxt[..., perms] - prev[..., None, :])  # (..., m-1, 24, 4)
    best = np.argmin(moves.sum(axis=-1), axis=-1)
    step_perm = perms[best]  # (..., m-1, 4): index at k+1 of the eigenvalue labelled i at k
    moved = np.take_along_axis(moves, best[..., None, None], axis=-2)[..., 0, :].max(axis=-1)
    gap = np.abs(prev[..., :, None] - prev[..., None, :]) + np.diag(np.full(4, np.inf))
    if np.any(moved >= 0.5 * gap.min(axis=(-2, -1))):
        raise ValueError("continuation step too coarse for an unambiguous eigenvalue "
                         "assignment; use more points along the path")
    labels = np.empty(s.shape + (4,), dtype=int)
    labels[..., 0, :] = order
    for k in range(m - 1):  # sequential along the path only (composition of permutations)
        labels[..., k + 1, :] = np.take_along_axis(step_perm[..., k, :], labels[..., k, :],
                                                   axis=-1)
    eigenvalues = np.take_along_axis(lam, labels, axis=-1)
    Y = np.take_along_axis(vec, labels[..., None, :], axis=-1) * scale[:, None]
    Y = Y / Y[..., :1, :]
    return EigenvalueContinuation(s=s, eigenvalues=eigenvalues, Y=Y)
