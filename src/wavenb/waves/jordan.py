"""The real-Jordan form of a cell with ``n`` wave pairs, its pairs found on the real ``s`` axis
(eqs. 9–13).

Eq. (9) asks for wave relations with real impulse responses, ``H*(jω) = H(−jω)``.  For the
beam (notebook 03) the real-Jordan form pairs the propagating wave ``λ1`` with the evanescent
``λ2``: on the positive real axis ``s = σ`` the undamped ``T(σ)`` is real and ``λ1(σ)``,
``λ2(σ)`` are a complex-conjugate pair of decaying waves, so ``α = (λ1 + λ2)/2`` and
``β = (λ1 − λ2)/(2j)`` are real there and satisfy eq. (9).  For ``n`` pairs the same rule,
generalised (:func:`cell_real_jordan`):

1. on the real axis, ``s = ω``, split the undamped cell's ``T`` (real there: ``K + sC + s²M``
   with real matrices); its right-going eigenvalues are real or come in conjugate pairs,
   detected by :func:`wavenb.waves.conjugate_partners` (``|λ_j − conj λ_k| ≤ rtol · |λ|``);
2. follow the right-going eigenvalues continuously along the quarter circle
   ``s = ω e^{jφ}``, ``φ: 0 → π/2``, and match them at ``s = jω`` to the cell's own waves
   (:func:`wavenb.fe_cell_waves`, damped), so each pair found on the axis names two waves at
   ``jω``;
3. at ``jω`` put a ``Q̃`` block on each such pair and keep the other waves ``1 × 1``
   (:func:`wavenb.real_jordan_pairs`, :func:`wavenb.waves.real_jordan_pair_blocks`):
   ``Ỹ = Y Q`` (eq. 13), ``Ẽ = Q̃⁻¹ E Q̃`` (eq. 10).

On the real axis the eigenvectors of a pair are conjugate, so ``Ỹ`` there is made of their
real and imaginary parts, ``[2 Re y, −2 Im y]``: the check that the pairing gives a real basis
(:attr:`RealJordanForm.axis_imaginary`).  The hysteretic loss ``1 + jε`` is not analytic in
``s`` and is left out of the path (only its end, the cell's own waves at ``jω``, carries it);
viscous damping ``C`` is kept.

Each step of the path must be unambiguous: every eigenvalue's move is compared with its
distance to the other eigenvalues (:data:`TRACKING_MARGIN`); a frequency that fails is
retraced with finer steps, and if it still fails the function says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies, check_positive_int
from ..model.cells import transfer_from_impedance
from ..model.fe_cell import FECell
from .decomposition import WaveDecomposition, _assign, _normalise
from .general import (
    CONJUGATE_RTOL,
    conjugate_partners,
    fe_cell_balance,
    fe_cell_waves,
    real_jordan_pair_blocks,
    real_jordan_pairs,
)

__all__ = ["RealJordanForm", "cell_real_jordan", "TRACKING_MARGIN"]

TRACKING_MARGIN = 3.0
"""Smallest accepted ratio, at every step of the path, between an eigenvalue's distance to
the nearest *other* eigenvalue of the next point and its move to its own (relative to
``|λ|``).  Below it a step could swap two waves, and the step is refined."""


@dataclass(frozen=True)
class RealJordanForm:
    """The real-Jordan form of a cell at ``s = jω``, its pairs found on the real axis.

    The result of :func:`cell_real_jordan`.  ``F`` frequencies, ``n`` wave pairs.

    Parameters
    ----------
    omega : ndarray, shape (F,)
        Angular frequencies [rad/s].
    partner : ndarray of int, shape (F, n)
        ``partner[f, k]``: the right-going wave paired with wave ``k`` at ``jω`` (indices of
        :attr:`waves`), ``k`` itself if it stays ``1 × 1``.
    Q : ndarray, shape (F, 2n, 2n)
        ``w = Q w̃`` (eq. 12), a ``Q̃`` block on each pair (the lower index first).
    Y_tilde : ndarray, shape (F, 2n, 2n)
        ``Ỹ = Y Q`` (eq. 13).
    E_tilde : ndarray, shape (F, n, n)
        ``Ẽ = Q̃⁻¹ E Q̃`` (eq. 10): ``[[α, −β], [β, α]]`` on each pair, ``λ`` elsewhere.
    waves : WaveDecomposition
        The cell's waves at ``jω`` (:func:`wavenb.fe_cell_waves`).
    axis_eigenvalues : ndarray, shape (F, n)
        The undamped cell's right-going eigenvalues at ``s = ω`` (real axis), in the order of
        :attr:`waves` they continue to.
    axis_conjugacy : ndarray, shape (F,)
        Largest ``|λ_j − conj λ_k| / max(|λ_j|, |λ_k|)`` of the pairs on the real axis
        (round-off: ``T(ω)`` is real there); 0 where no pair is found.
    axis_imaginary : ndarray, shape (F,)
        ``max |Im Ỹ(ω)| / max |Ỹ(ω)|`` on the real axis with the same pairing: round-off when
        the pairing gives a real basis (eq. 9 at real ``s``).
    tracking : ndarray, shape (F,)
        The smallest margin of any step of the path (:data:`TRACKING_MARGIN` or more).
    points : ndarray of int, shape (F,)
        Steps of the quarter circle used at each frequency.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> frame = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2, eps=1e-3)
    >>> cell = wn.zigzag_cell(frame, np.deg2rad(20.0))
    >>> rj = wn.waves.cell_real_jordan(cell, 2 * np.pi * np.array([100.0]))
    >>> rj.pairs(0)
    [(1, 2)]
    >>> print(bool(rj.axis_imaginary[0] < 1e-12), rj.Y_tilde.shape)
    True (1, 6, 6)
    """

    omega: NDArray[np.float64]
    partner: NDArray[np.intp]
    Q: NDArray[np.complex128]
    Y_tilde: NDArray[np.complex128]
    E_tilde: NDArray[np.complex128]
    waves: WaveDecomposition
    axis_eigenvalues: NDArray[np.complex128]
    axis_conjugacy: NDArray[np.float64]
    axis_imaginary: NDArray[np.float64]
    tracking: NDArray[np.float64]
    points: NDArray[np.intp]

    def pairs(self, index: int) -> list[tuple[int, int]]:
        """The pairs ``(i, j)``, ``i < j``, at frequency ``index``.

        Parameters
        ----------
        index : int
            Position in :attr:`omega`.

        Returns
        -------
        list of (int, int)
        """
        return _pair_list(self.partner[index])

    def weights(self, W_out: ArrayLike, W_in: ArrayLike
                ) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
        """Weights of the complex waves carried to the real-Jordan amplitudes.

        With ``b = Q̃ b̃`` and ``ã = Q̃⁻¹ a``, ``W_out D W_in = (W_out Q̃) D̃ (Q̃⁻¹ W_in)`` for
        ``D̃ = Q̃⁻¹ D Q̃``: the weighted reflection, and so ``σ̄``, does not depend on the basis.

        Parameters
        ----------
        W_out, W_in : array_like, shape (F, n, n)
            Weights of the reflected and the incident complex waves (e.g.
            :meth:`wavenb.structures.FECellChainWaves.power_weights`).

        Returns
        -------
        W_out_tilde, W_in_tilde : ndarray, shape (F, n, n)
        """
        n = self.partner.shape[-1]
        q = self.Q[..., :n, :n]
        return (np.asarray(W_out, dtype=complex) @ q,
                np.linalg.solve(q, np.asarray(W_in, dtype=complex)))


def _pair_list(partner: NDArray[np.intp]) -> list[tuple[int, int]]:
    return [(int(k), int(j)) for k, j in enumerate(partner) if k < j]


def _path_cell(cell: FECell, phi: float) -> FECell:
    """A cell whose ``impedance(ω)`` is the undamped cell's at ``s = ω e^{jφ}``:
    ``K + sC + s²M = K + jω C' − ω² M'`` with ``M' = −e^{2jφ} M``, ``C' = e^{j(φ − π/2)} C``."""
    C = None if cell.C is None else np.exp(1j * (phi - np.pi / 2)) * cell.C.real
    return FECell(cell.K.real, -np.exp(2j * phi) * cell.M.real, cell.left, cell.right, C=C)


def _right_going(cell: FECell, omega: NDArray, phi: float, vectors: bool = False):
    """The ``n`` right-going (smallest-modulus) eigenvalues of ``T(ω e^{jφ})``, decreasing
    modulus, and (``vectors``) their eigenvectors and the gap ``|λ_n| < 1 < |λ_{n+1}|``."""
    n = cell.n
    Z = _path_cell(cell, phi).impedance(omega, exact=False)
    d = fe_cell_balance(cell, omega)
    T = transfer_from_impedance(Z) * d[..., None, :] / d[..., :, None]
    if not vectors:
        lam = np.linalg.eigvals(T)
        lam = np.take_along_axis(lam, np.argsort(np.abs(lam), axis=-1), -1)[..., :n]
        return lam[..., ::-1]
    lam, vec = np.linalg.eig(T)
    order = np.argsort(np.abs(lam), axis=-1)
    lam = np.take_along_axis(lam, order, -1)
    vec = np.take_along_axis(vec, order[..., None, :], -1) * d[..., :, None]
    gap = np.minimum(1 - np.abs(lam[..., n - 1]), np.abs(lam[..., n]) - 1)
    # right-going by decreasing modulus, ties: negative imaginary part first
    right = lam[..., :n][..., ::-1]
    key = np.lexsort((right.imag, -np.abs(right)), axis=-1)
    return (np.take_along_axis(right, key, -1),
            np.take_along_axis(vec[..., :n][..., ::-1], key[..., None, :], -1), gap)


def _step(prev: NDArray, new: NDArray) -> tuple[NDArray, NDArray]:
    """Assign ``new`` to ``prev`` (both ``(F, n)``); the permutation and each frequency's
    margin: distance to the nearest other eigenvalue over the move, relative to ``|λ|``."""
    scale = np.maximum(np.abs(prev[..., :, None]), np.abs(new[..., None, :]))
    cost = np.abs(prev[..., :, None] - new[..., None, :]) / scale
    perm = _assign(cost)
    own = np.take_along_axis(cost, perm[..., None], -1)[..., 0]
    other = np.where(np.arange(cost.shape[-1]) == perm[..., None], np.inf, cost).min(-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        margin = np.where(own > 0, other / own, np.inf)
    return perm, margin.min(-1)


def _track(cell: FECell, omega: NDArray, start: NDArray, end: NDArray, points: int
           ) -> tuple[NDArray, NDArray]:
    """Follow ``start`` (at ``φ = 0``) to ``end`` (the waves at ``jω``) in ``points`` steps;
    ``perm[f, k]``: the index in ``end`` of the wave that starts as ``start[f, k]``."""
    lam = start
    worst = np.full(omega.shape, np.inf)
    for phi in np.linspace(0.0, np.pi / 2, points + 1)[1:-1]:
        new = _right_going(cell, omega, phi)
        perm, margin = _step(lam, new)
        lam = np.take_along_axis(new, perm, -1)
        worst = np.minimum(worst, margin)
    perm, margin = _step(lam, end)
    return perm, np.minimum(worst, margin)


def cell_real_jordan(cell: FECell, omega: ArrayLike, waves: WaveDecomposition | None = None,
                     rtol: float = CONJUGATE_RTOL, points: int = 64, refinements: int = 3
                     ) -> RealJordanForm:
    """The real-Jordan form of eqs. (10)–(13) for a cell with ``n`` wave pairs.

    The pairs are found where the paper's pairing is defined, on the real ``s`` axis, and
    carried to ``s = jω`` along the quarter circle (module docstring).

    Cost: ``points`` condensations and eigenvalue solves of ``T`` per frequency (more where a
    path is refined), on top of the wave split at ``jω``: for notebook 12's zigzag cell 0.14 s
    for 60 frequencies.  The path uses ``T`` itself (``Z_lr⁻¹``), so for a large cell with
    strongly evanescent waves (``|λ|`` near the round-off of the largest) their eigenvalues on
    the path carry ``T``'s rounding; :attr:`RealJordanForm.axis_conjugacy` and
    :attr:`RealJordanForm.axis_imaginary` show whether the pairs found are still clean.

    Parameters
    ----------
    cell : FECell
        The cell (real ``K``, ``M``, ``C`` along the path; a complex ``K``'s loss is left
        out there).
    omega : array_like, shape (F,)
        Angular frequencies [rad/s], ``ω > 0``.
    waves : WaveDecomposition, optional
        The cell's waves at ``omega`` (default: :func:`wavenb.fe_cell_waves`).
    rtol : float, optional
        Relative tolerance of the conjugate-pair detection on the real axis
        (:data:`wavenb.waves.CONJUGATE_RTOL`).
    points : int, optional
        Steps of the quarter circle (default 64); a frequency whose path is ambiguous is
        retraced with 4 times as many, up to ``refinements`` times.
    refinements : int, optional
        Largest number of refinements (default 3).

    Returns
    -------
    RealJordanForm

    Raises
    ------
    ValueError
        If ``omega`` is not a positive 1-D array, ``waves`` does not match it, ``points`` or
        ``refinements`` is not a positive integer, the real-axis split has an eigenvalue on
        the unit circle (not a passive cell), or a path stays ambiguous after the
        refinements (two waves nearly coalesce on it).

    Examples
    --------
    The beam element as an FE cell pairs its propagating and evanescent waves, as the beam
    route does (notebook 03):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> cell = wn.FECell(wn.stiffness_matrix(beam), wn.mass_matrix(beam), [0, 1], [2, 3])
    >>> rj = wn.waves.cell_real_jordan(cell, 2 * np.pi * np.array([50.0]))
    >>> rj.pairs(0), bool(rj.axis_conjugacy[0] < 1e-12)
    ([(0, 1)], True)
    >>> Yt = wn.element_waves(2 * np.pi * np.array([50.0]), beam).Y_tilde
    >>> bool(np.allclose(rj.Y_tilde, Yt, rtol=1e-8, atol=0))
    True
    """
    omega = as_frequencies(omega)
    if omega.ndim != 1:
        raise ValueError(f"omega must be 1-D, got shape {omega.shape}")
    check_positive_int("points", points)
    check_positive_int("refinements", refinements)
    n = cell.n
    if waves is None:
        waves = fe_cell_waves(cell, omega)
    elif waves.eigenvalues.shape != omega.shape + (2 * n,):
        raise ValueError(f"waves must hold {omega.size} frequencies of {n} pairs, got "
                         f"eigenvalues of shape {waves.eigenvalues.shape}")
    lam0, vec0, gap = _right_going(cell, omega, 0.0, vectors=True)
    if np.any(gap <= 1e-8):
        bad = omega[np.argmin(gap)] / (2 * np.pi)
        raise ValueError(f"the undamped cell has a wave of modulus 1 on the real s axis (at "
                         f"{bad:.6g} Hz): it is not passive, and its waves have no real-Jordan "
                         f"pairing")
    axis_partner = conjugate_partners(lam0, rtol)
    end = waves.right_eigenvalues
    perm = np.zeros(lam0.shape, np.intp)
    tracking = np.zeros(omega.shape)
    used = np.zeros(omega.shape, np.intp)
    todo, steps = np.arange(omega.size), int(points)
    for _ in range(refinements + 1):
        p, margin = _track(cell, omega[todo], lam0[todo], end[todo], steps)
        perm[todo], tracking[todo], used[todo] = p, margin, steps
        todo = todo[margin < TRACKING_MARGIN]
        if not todo.size:
            break
        steps *= 4
    if todo.size:
        raise ValueError(f"the continuation from the real s axis is ambiguous at "
                         f"{todo.size} frequencies, first {omega[todo[0]] / (2 * np.pi):.6g} Hz "
                         f"(two waves nearly coalesce on the path); raise points "
                         f"(was {points}) or refinements (was {refinements})")
    rows = np.arange(omega.size)[:, None]
    partner = np.empty_like(perm)
    partner[rows, perm] = np.take_along_axis(perm, axis_partner, -1)
    axis_in_order = np.empty_like(lam0)
    axis_in_order[rows, perm] = lam0
    # The real-axis basis with the same pairing: the pair's first member is the one with the
    # lower index at jω.
    vec = np.empty_like(vec0)
    vec[rows, :, perm] = np.swapaxes(vec0, -1, -2)[rows, np.arange(n)]
    vec = _normalise(np.concatenate([vec, vec], axis=-1))[..., :n]
    Q = np.empty(omega.shape + (2 * n, 2 * n), complex)
    E = np.empty(omega.shape + (n, n), complex)
    Yt_axis = np.empty(vec.shape, complex)
    for pattern in np.unique(partner, axis=0):
        hit = np.all(partner == pattern, axis=-1)
        pairs = _pair_list(pattern)
        Q[hit] = real_jordan_pairs(n, pairs)
        E[hit] = real_jordan_pair_blocks(end[hit], pairs)
        Yt_axis[hit] = vec[hit] @ real_jordan_pairs(n, pairs)[:n, :n]
    paired = partner != np.arange(n)
    other = np.take_along_axis(axis_in_order, partner, -1)
    conj = np.abs(axis_in_order - np.conj(other)) / np.maximum(np.abs(axis_in_order),
                                                                np.abs(other))
    conjugacy = np.where(paired, conj, 0.0).max(-1)
    imaginary = np.abs(Yt_axis.imag).max((-2, -1)) / np.abs(Yt_axis).max((-2, -1))
    return RealJordanForm(omega=omega, partner=partner, Q=Q, Y_tilde=waves.Y @ Q, E_tilde=E,
                          waves=waves, axis_eigenvalues=axis_in_order,
                          axis_conjugacy=conjugacy, axis_imaginary=imaginary,
                          tracking=tracking, points=used)
