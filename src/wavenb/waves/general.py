"""Waves of a general FE cell: ``n`` pairs, balancing, and the real-Jordan form of any pair.

The split itself is :func:`wavenb.waves.decompose`, which is general in the number of pairs
``p = n`` (sorting by ``|λ|``, power flow where ``|λ| ≈ 1``, pairing ``λ`` with ``1/λ`` by
the best assignment, eigenvector condition number).  This module adds what a cell from an FE
code needs (eqs. 5–13 for ``n`` DOFs per face):

- a unit-free state balance read off the cell's own matrices (:func:`fe_cell_balance`);
- :func:`fe_cell_waves`, the decomposition of :meth:`wavenb.model.FECell.transfer_matrix`;
- the real-Jordan form for every complex-conjugate pair, detected
  (:func:`conjugate_partners`) or chosen (:func:`real_jordan_pairs`,
  :func:`real_jordan_pair_blocks`), the other waves kept as ``1 × 1`` blocks.

Scaling conventions for ``n > 2`` (also in ``docs/general-cells.md``): the right-going
eigenvalues are ordered by decreasing modulus (ties: negative imaginary part first), the
left-going ones follow in the partner order (``1/λ_k`` in position ``n + k``); each
eigenvector's displacement part has unit 2-norm and its largest-modulus component is real
and positive.  ``n = 2`` keeps the beam's rule ``y = 1``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _doubledouble as _dd
from .._memory import frequency_chunks, map_chunks
from .._validation import as_frequencies
from ..conventions import Q_TILDE, state_balance
from ..model.cells import transfer_from_impedance
from ..model.fe_cell import SMALL_CELL, FECell
from .decomposition import (
    WaveDecomposition,
    _decompose,
    _element_waves,
    _normalise,
    _warn_ill_conditioned,
    decompose,
)
from .pencil import pencil_waves

__all__ = ["fe_cell_balance", "fe_cell_waves", "SMALL_CELL",
           "conjugate_partners", "CONJUGATE_RTOL",
           "real_jordan_pairs", "real_jordan_pair_blocks"]


def fe_cell_balance(cell: FECell, omega: ArrayLike) -> NDArray[np.float64]:
    """State balance ``D`` of a cell's face state ``[q; f]``, from its own matrices.

    For a beam span (:func:`wavenb.model.beam_cell`) it is the beam's own balance
    ``diag(1, k, EI k³, EI k²)``.  Otherwise, with ``d_k = |K_kk| + ω²|M_kk|`` (``k`` a
    left-face DOF, always positive), the balanced state is ``[q_k √d_k; f_k / √d_k]``: every
    component has the units of ``√energy``, so no unit of the FE model (m, rad, N, N·m)
    dominates the eigenvectors.  Passed as ``scale = [1/√d, √d]`` to :func:`decompose`; it
    changes only rounding.

    Parameters
    ----------
    cell : FECell
        The cell.
    omega : array_like
        Angular frequencies in rad/s, any shape.

    Returns
    -------
    ndarray, shape (*omega.shape, 2n)
        Positive scale factors.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> cell = wn.FECell(np.array([[4.0, -4.0], [-4.0, 4.0]]), np.eye(2), [0], [1])
    >>> print(np.round(wn.waves.fe_cell_balance(cell, np.array([0.0, 2.0])), 6).tolist())
    [[0.5, 2.0], [0.353553, 2.828427]]
    """
    if cell.beam is not None:
        # A beam span: the wavelength-aware balance of the beam's state [y, θ, V, M]
        # (:func:`wavenb.conventions.state_balance`), which keeps the four components of a
        # wave comparable down to kl → 0, where |K_kk| would weigh θ against y by 1/l.
        beam = cell.beam
        return state_balance(beam.wavenumber(np.asarray(omega, dtype=float)), beam.EI)
    om = np.asarray(omega, dtype=float)[..., None]
    d = np.abs(np.diag(cell.K))[cell.left] + om**2 * np.abs(np.diag(cell.M))[cell.left]
    d = np.where(d > 0, d, 1.0)
    return np.concatenate([1 / np.sqrt(d), np.sqrt(d)], axis=-1)


def fe_cell_waves(cell: FECell, omega: ArrayLike, warn: bool = True, refine: bool = True,
                  executor=None) -> WaveDecomposition:
    """The ``n`` wave pairs of a general FE cell (eqs. 5–8), batched over frequency.

    Right-going waves (``|λ| < 1``; where ``|λ| ≈ 1``, positive power flow for a symmetric
    cell, causality for any cell) come first by decreasing modulus, their partners ``1/λ``
    next, paired by a linear assignment.  Two routes, both balanced by
    :func:`fe_cell_balance`:

    - a symmetric cell with at most :data:`SMALL_CELL` DOFs per face: ``T(ω)`` of
      :meth:`FECell.transfer_matrix` split by :func:`decompose` (``method="eig"``), then its
      eigenpairs recomputed from the pencil of eq. (1) and refined by a Newton step
      (``refine=True``);
    - every other cell: one eigen-solve of the pencil, never forming ``T`` or ``Z_lr⁻¹``
      (:func:`wavenb.waves.pencil.pencil_waves`; ``refine`` has no effect).

    Frequencies are taken in chunks whose working memory stays near the budget of
    :mod:`wavenb._memory` (512 MiB, or ``WAVENB_MEMORY``).  Repeated eigenvalues are split
    like any other; a defective pencil (a coalescing pair) shows as a large ``condition``
    and a :class:`~wavenb.waves.WaveConditioningWarning`.

    Parameters
    ----------
    cell : FECell
        The cell.
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω > 0``.
    warn : bool, optional
        Warn where the split is ill-conditioned (default).
    refine : bool, optional
        For a small symmetric cell, recompute the eigenpairs from the pencil (default).
    executor : concurrent.futures.Executor, optional
        Where the frequency chunks are split (anything with ``submit``, a
        ``dask.distributed.Client`` among them); default in this process.  The numbers do
        not depend on it.

    Returns
    -------
    WaveDecomposition
        ``eigenvalues`` ``(..., 2n)``, ``Y`` ``(..., 2n, 2n)`` and the ``condition`` number
        of the balanced eigenvector matrix (the conditioning measure).

    Raises
    ------
    ValueError
        If ``omega`` is not positive and finite, the faces are not coupled through every
        DOF, or (small symmetric cells) the refined split is not symplectic (eigenvectors of
        different pairs not ``J``-orthogonal within :data:`PAIR_ORTHOGONALITY`).
    MemoryError
        If one frequency of the split needs more memory than the process can have; the
        message says how large the cell is and what would fit.

    Examples
    --------
    A uniform rod cell (one DOF per face) carries one wave pair ``e^{∓jkL}``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> EA, rhoA, L = 2.0e8, 8.0, 0.5
    >>> K = EA / L * np.array([[1.0, -1.0], [-1.0, 1.0]])
    >>> M = rhoA * L / 6 * np.array([[2.0, 1.0], [1.0, 2.0]])
    >>> waves = wn.fe_cell_waves(wn.FECell(K, M, [0], [1]), 2 * np.pi * np.array([50.0]))
    >>> kL = 2 * np.pi * 50.0 * np.sqrt(rhoA / EA) * L
    >>> print(f"{-np.angle(waves.eigenvalues[0, 0]):.4f} {kL:.4f}")
    0.0314 0.0314
    """
    omega = as_frequencies(omega)
    flat = omega.reshape(-1)
    plan = frequency_plan(cell, flat.size)
    parts = map_chunks(split_waves, [(cell, flat[part], refine) for part in plan], executor)
    result = WaveDecomposition(
        eigenvalues=np.concatenate([w.eigenvalues for w in parts]).reshape(
            omega.shape + (2 * cell.n,)),
        Y=np.concatenate([w.Y for w in parts]).reshape(omega.shape + (2 * cell.n,) * 2),
        condition=np.concatenate([w.condition for w in parts]).reshape(omega.shape),
        omega=omega,
        undecided=np.concatenate([w.undecided for w in parts]).reshape(omega.shape))
    if warn:
        _warn_ill_conditioned(result, stacklevel=3)
    return result


def frequency_plan(cell: FECell, count: int) -> list[slice]:
    """The chunks of ``count`` frequencies whose wave split stays within the memory budget.

    Parameters
    ----------
    cell : FECell
        The cell.
    count : int
        Number of frequencies.

    Returns
    -------
    list of slice
        Consecutive chunks covering ``0 … count − 1`` (:func:`wavenb._memory.frequency_chunks`).

    Raises
    ------
    MemoryError
        If one frequency does not fit; the message says how large the cell is and what fits.
    """
    n, size = cell.n, cell.K.shape[0]

    def fits(free: int) -> str:
        per_face = int(np.sqrt(free / (16 * 10 * 4)))
        return (f"a cell without interior DOFs fits up to about {per_face} DOFs per face "
                f"(set WAVENB_MEMORY, or free memory, for more)")

    what = f"the wave split of a cell with {size} DOFs ({n} per face)"
    return list(frequency_chunks(count, cell.bytes_per_frequency(), what, fits))


def cell_wave_chunks(cell: FECell, omega: NDArray[np.float64], refine: bool = True):
    """``(slice, WaveDecomposition)`` for the chunks of the 1-D ``omega`` of
    :func:`frequency_plan`, in order; no warnings are issued.

    Parameters
    ----------
    cell : FECell
        The cell.
    omega : ndarray, shape (F,)
        Validated angular frequencies.
    refine : bool, optional
        As for :func:`fe_cell_waves`.

    Yields
    ------
    slice, WaveDecomposition
        The chunk and its waves.
    """
    for part in frequency_plan(cell, omega.size):
        yield part, split_waves(cell, omega[part], refine)


def split_waves(cell: FECell, omega: NDArray[np.float64], refine: bool = True
                ) -> WaveDecomposition:
    """The waves of one chunk of validated 1-D ``omega``, without chunking or warnings (the
    body of :func:`fe_cell_waves`)."""
    if cell.beam is not None and cell.elements == 1:
        # One Hermite element: the closed-form split of the element's own quadratic
        # eigenproblem (eqs. 5–8), which keeps λ accurate where T's eig cancels near λ = 1.
        return _element_waves(omega, cell.beam, warn=False)
    # Only the small route refines its eigenpairs to the accuracy of an exact Z.
    Z = cell.impedance(omega, exact=cell.small)
    scale = fe_cell_balance(cell, omega)
    if not cell.small:
        return pencil_waves(Z, omega, scale, cell.symmetric, warn=False,
                            derivative=lambda hit: cell.impedance_derivative(omega[hit]))
    T = transfer_from_impedance(Z)
    if not refine:
        return decompose(T, omega=omega, scale=scale, warn=False, method="eig")
    if not np.all(np.isfinite(T)):
        raise ValueError("the cell's transfer matrix is not finite (Z_lr singular: the faces "
                         "are not coupled through every DOF)")
    # T only classifies and orders the waves here; the eigenpairs used come from the pencil
    # (_refine), and it is their symplectic orthogonality that is checked, not T's.
    waves = _refine(_decompose(T, omega, scale, False, "eig"), Z, scale)
    _check_pairs_orthogonal(waves.Y, waves.eigenvalues, omega, scale)
    return waves


PAIR_ORTHOGONALITY = 1e-6
"""Largest ``|y_iᵀ J y_k| / (|y_i|ᵀ |J| |y_k|)`` accepted between waves ``i, k`` with
``λ_i λ_k ≠ 1`` (for a reciprocal cell ``(λ_i λ_k − 1) y_iᵀ J y_k = 0``, since ``TᵀJT = J``;
repeated eigenvalues may mix within their eigenspace, so every ``k`` with ``λ_i λ_k ≈ 1``
is exempt, not only the designated partner)."""


_OVERLAP_FLOOR = 1e-10
"""Floor of the orthogonality check's bound, as a share of ``‖ỹ_i‖ ‖ỹ_k‖`` (balanced
vectors): a violation larger than :data:`PAIR_ORTHOGONALITY` normwise is still caught, but two
waves whose overlap is round-off are not held to a round-off-sized bound."""


def _check_pairs_orthogonal(Y: NDArray, eigenvalues: NDArray, omega: NDArray,
                            scale: NDArray | None = None) -> None:
    """Raise unless the split's eigenvectors are ``J``-orthogonal across pairs (``scale``: the
    state balance of :func:`fe_cell_balance`, for the normwise floor of the bound)."""
    n = Y.shape[-1] // 2
    jy = np.concatenate([Y[..., n:, :], -Y[..., :n, :]], axis=-2)
    gram = np.abs(np.swapaxes(Y, -1, -2) @ jy)
    a = np.abs(Y)
    bound = np.swapaxes(a, -1, -2) @ np.concatenate([a[..., n:, :], a[..., :n, :]], axis=-2)
    if scale is not None:
        # Waves of decoupled types (a straight frame's rod and beam) overlap only in
        # round-off: such a bound is itself round-off.  Floor it by the normwise product of
        # the balanced vectors (y_iᵀ J y_k is the same in balanced coordinates).
        size = np.linalg.norm(Y / np.asarray(scale)[..., :, None], axis=-2)
        bound = np.maximum(bound, _OVERLAP_FLOOR * size[..., :, None] * size[..., None, :])
    lam = np.asarray(eigenvalues)
    partner = np.abs(lam[..., :, None] * lam[..., None, :] - 1.0) <= 1e-6
    ratio = np.where(partner, 0.0, gram / np.where(bound > 0, bound, 1.0))
    worst = np.max(ratio, axis=(-2, -1))
    if np.any(worst > PAIR_ORTHOGONALITY):
        bad = np.flatnonzero(np.ravel(worst > PAIR_ORTHOGONALITY))
        f_hz = np.ravel(np.broadcast_to(omega, worst.shape))[bad[0]] / (2 * np.pi)
        raise ValueError(f"the wave split is not symplectic (eigenvectors of different pairs "
                         f"not J-orthogonal: {np.ravel(worst)[bad[0]]:.3g} > "
                         f"{PAIR_ORTHOGONALITY:g}) at {bad.size} frequencies, first "
                         f"f = {f_hz:.6g} Hz; is the cell reciprocal and the partition right?")


_SHIFTS = np.array([-1.0, 1.0, 1j, -1j])
"""Candidate shifts ``σ`` of the Cayley transform, on the unit circle (see :func:`_refine`)."""


def _refine(waves: WaveDecomposition, Z: NDArray, scale: NDArray) -> WaveDecomposition:
    """Recompute the eigenpairs from the pencil of eq. (1), without ``Z_lr⁻¹``.

    ``T = A⁻¹ B`` with ``A = [[Z_lr, 0], [Z_rr, I]]``, ``B = [[−Z_ll, I], [−Z_rl, 0]]``.  Where
    ``Z_lr`` is nearly singular (a strongly evanescent wave, ``|λ| ≪ 1``, and its partner
    ``1/λ ≫ 1``) ``T`` is huge and the eigenvectors of its other waves lose accuracy.  The
    Cayley transform ``C = (B − σA)⁻¹ (B + σA)`` has the same eigenvectors and the
    eigenvalues ``c = (λ + σ)/(λ − σ)``, all of moderate size for ``|σ| = 1`` away from the
    spectrum; ``σ`` is the candidate of :data:`_SHIFTS` farthest from every eigenvalue.  The
    refined eigenpairs replace the first ones wherever each is matched one to one to the
    nearest first eigenvalue (a repeated eigenvalue keeps the first split).
    """
    n = Z.shape[-1] // 2
    z_ll, z_lr, z_rl, z_rr = Z[..., :n, :n], Z[..., :n, n:], Z[..., n:, :n], Z[..., n:, n:]
    eye = np.broadcast_to(np.eye(n), z_ll.shape)
    zero = np.zeros_like(z_ll)
    A = np.concatenate([np.concatenate([z_lr, zero], -1), np.concatenate([z_rr, eye], -1)], -2)
    B = np.concatenate([np.concatenate([-z_ll, eye], -1), np.concatenate([-z_rl, zero], -1)],
                       -2)
    A, B = A * scale[..., None, :], B * scale[..., None, :]      # acting on D⁻¹ [q; f]
    lam0 = waves.eigenvalues
    dist = np.min(np.abs(lam0[..., None, :] - _SHIFTS[:, None]), axis=-1)
    sigma = _SHIFTS[np.argmax(dist, axis=-1)][..., None, None]
    c, vec = np.linalg.eig(np.linalg.solve(B - sigma * A, B + sigma * A))
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = sigma[..., 0] * (c + 1) / (c - 1)
    match = np.argmin(np.abs(lam0[..., :, None] - lam[..., None, :]), axis=-1)
    one_to_one = np.all(np.sort(match, axis=-1) == np.arange(2 * n), axis=-1)
    close = np.all(np.abs(np.take_along_axis(lam, match, -1) - lam0)
                   <= 1e-6 * np.maximum(np.abs(lam0), 1.0), axis=-1)
    ok = one_to_one & close & np.all(np.isfinite(lam), axis=-1)
    Y = np.take_along_axis(vec, match[..., None, :], axis=-1) * scale[..., :, None]
    Y = _normalise(Y)
    Y = np.where(ok[..., None, None], Y, waves.Y)
    eigenvalues = np.where(ok[..., None], np.take_along_axis(lam, match, -1), lam0)
    eigenvalues, Y = _newton(Z, eigenvalues, Y, scale)
    return dataclasses.replace(waves, Y=_normalise(Y), eigenvalues=eigenvalues)


_NEWTON_STEP = 1e-8
"""Largest relative Newton correction of an eigenpair accepted by :func:`_newton` (a
larger one means the eigenvalue is not simple, and the pair is kept)."""


def _newton(Z: NDArray, lam: NDArray, Y: NDArray, scale: NDArray) -> tuple[NDArray, NDArray]:
    """One Newton step on each eigenpair of the pencil ``B y = λ A y``, residual exact.

    The eigensolver's pairs carry a backward error of order ``u`` in the Cayley matrix,
    which near a lightly damped resonance of a long chain is amplified into the receptance
    (2e-9 at notebook 12's first zigzag resonance).  With ``G = B − λA`` and its residual
    ``r = G y`` computed in double-double from the exact pencil (entries of ``Z``), the
    bordered system ``G D δz − δλ A y = −r``, ``δz_p = 0`` (``p`` the largest balanced
    component, ``D`` the balance) gives ``y + D δz``, ``λ + δλ``: the exact eigenpair of
    the double ``Z``, rounded.  A step larger than :data:`_NEWTON_STEP` (a repeated
    eigenvalue: the bordered system is singular) is not taken.
    """
    n = Z.shape[-1] // 2
    z_ll, z_lr, z_rl, z_rr = Z[..., :n, :n], Z[..., :n, n:], Z[..., n:, :n], Z[..., n:, n:]
    eye = np.broadcast_to(np.eye(n, dtype=complex), z_ll.shape)
    zero = np.zeros_like(z_ll)
    A = np.concatenate([np.concatenate([z_lr, zero], -1), np.concatenate([z_rr, eye], -1)], -2)
    B = np.concatenate([np.concatenate([-z_ll, eye], -1), np.concatenate([-z_rl, zero], -1)],
                       -2)
    # G y = B y − λ (A y) for all waves at once: A Y and B Y in double-double, then the
    # products by λ error-free
    zero = (np.zeros_like(Y), np.zeros_like(Y))
    ay = _dd.residual(zero, (-A, np.zeros_like(A)), (Y, np.zeros_like(Y)))     # A Y
    by = _dd.residual(zero, (-B, np.zeros_like(B)), (Y, np.zeros_like(Y)))     # B Y
    lr, li = lam.real[..., None, :], lam.imag[..., None, :]
    u, u_lo = ay
    p1, e1 = _dd.two_prod(lr, u.real)
    p2, e2 = _dd.two_prod(li, u.imag)
    p3, e3 = _dd.two_prod(lr, u.imag)
    p4, e4 = _dd.two_prod(li, u.real)
    re, re_err = _dd.two_sum(p1, -p2)
    im, im_err = _dd.two_sum(p3, p4)
    lam_ay = _dd._complex((re, re_err + e1 - e2 + (lr * u_lo.real - li * u_lo.imag)),
                          (im, im_err + e3 + e4 + (lr * u_lo.imag + li * u_lo.real)))
    gy = _dd.add_pair(by, (-lam_ay[0], -lam_ay[1]))
    minus_r = -np.swapaxes(gy[0] + gy[1], -1, -2)               # (..., wave, 2n)
    y = np.swapaxes(Y, -1, -2)[..., None]                      # (..., wave, 2n, 1)
    G = B[..., None, :, :] - lam[..., :, None, None] * A[..., None, :, :]
    d = scale[..., None, :]
    pivot = np.argmax(np.abs(y[..., 0] / d), axis=-1)
    size = 2 * n
    J = np.zeros(G.shape[:-2] + (size + 1, size + 1), complex)
    J[..., :size, :size] = G * d[..., None, :]
    J[..., :size, size] = -np.swapaxes(ay[0], -1, -2)
    np.put_along_axis(J[..., size, :], pivot[..., None], 1.0, axis=-1)
    rhs = np.concatenate([minus_r, np.zeros(minus_r.shape[:-1] + (1,), complex)], -1)
    with np.errstate(all="ignore"):
        step = np.linalg.solve(J, rhs[..., None])[..., 0]
    dy, dlam = step[..., :size] * d, step[..., size]
    small = (np.abs(dlam) <= _NEWTON_STEP * np.abs(lam)) & (
        np.linalg.norm(dy / d, axis=-1) <= _NEWTON_STEP * np.linalg.norm(y[..., 0] / d, axis=-1))
    small &= np.isfinite(dlam) & np.all(np.isfinite(dy), axis=-1)
    lam_new = np.where(small, lam + dlam, lam)
    Y_new = np.where(small[..., None, :], Y + np.swapaxes(dy, -1, -2), Y)
    return lam_new, Y_new


def _check_pairs(p: int, pairs: Sequence[tuple[int, int]]) -> list[tuple[int, int]]:
    out, seen = [], set()
    if isinstance(pairs, (str, bytes)) or not hasattr(pairs, "__iter__"):
        raise ValueError(f"pairs must be a sequence of index pairs (i, j), got {pairs!r}")
    for pair in pairs:
        try:
            i, j = (int(v) for v in pair)
        except (TypeError, ValueError):
            raise ValueError(f"pairs must be index pairs (i, j), got {pair!r}") from None
        if not (0 <= i < p and 0 <= j < p) or i == j or {i, j} & seen:
            raise ValueError(f"pairs must be disjoint pairs of distinct wave indices in "
                             f"0 … {p - 1}, got {list(pairs)!r}")
        seen |= {i, j}
        out.append((i, j))
    return out


CONJUGATE_RTOL = 1e-8
"""Default relative tolerance of :func:`conjugate_partners`: ``λ_j`` and ``λ_k`` are
partners where ``|λ_j − conj(λ_k)| ≤ rtol · max(|λ_j|, |λ_k|)``, and ``λ`` is real where
``|Im λ| ≤ rtol · |λ|``."""


def conjugate_partners(right_eigenvalues: ArrayLike, rtol: float = CONJUGATE_RTOL
                       ) -> NDArray[np.intp]:
    """Detect the complex-conjugate pairs among right-going eigenvalues (eqs. 10–11).

    The real-Jordan form makes a pair's block ``[[α, −β], [β, α]]`` real exactly when
    ``λ_j = conj(λ_k)``.  Waves ``j ≠ k`` are partners where
    ``|λ_j − conj(λ_k)| ≤ rtol · max(|λ_j|, |λ_k|)``; real eigenvalues
    (``|Im λ| ≤ rtol |λ|``) have no partner and stay ``1 × 1``, as does a complex one whose
    conjugate is not among the waves.  Each wave is used once: the closest candidate pairs
    are taken first, so near-degenerate eigenvalues pair with their own conjugates.
    Batched; the pairing may differ from one frequency to the next.

    Parameters
    ----------
    right_eigenvalues : array_like, shape (..., p)
        ``[λ1, …, λp]``.
    rtol : float, optional
        Relative tolerance (default :data:`CONJUGATE_RTOL`), ``0 ≤ rtol < 1``.

    Returns
    -------
    ndarray of int, shape (..., p)
        ``partner[k]``: the index of wave ``k``'s conjugate partner, ``k`` itself if none.

    Raises
    ------
    ValueError
        If ``right_eigenvalues`` is empty or not finite, or ``rtol`` is outside ``[0, 1)``.

    Examples
    --------
    Two conjugate pairs and a real wave, in any order:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> lam = np.array([0.9 + 0.1j, 0.25, 0.5 - 0.3j, 0.9 - 0.1j, 0.5 + 0.3j])
    >>> wn.waves.conjugate_partners(lam).tolist()
    [3, 1, 4, 0, 2]
    """
    lam = np.asarray(right_eigenvalues, dtype=complex)
    if lam.ndim < 1 or lam.shape[-1] == 0 or not np.all(np.isfinite(lam)):
        raise ValueError("right_eigenvalues must be a non-empty finite array (..., p)")
    rtol = float(rtol)
    if not 0.0 <= rtol < 1.0:
        raise ValueError(f"rtol must be in [0, 1), got {rtol!r}")
    p = lam.shape[-1]
    size = np.abs(lam)
    real = np.abs(lam.imag) <= rtol * size
    dist = np.abs(lam[..., :, None] - np.conj(lam[..., None, :]))
    scale = np.maximum(size[..., :, None], size[..., None, :])
    candidate = ((dist <= rtol * scale) & ~np.eye(p, dtype=bool)
                 & ~real[..., :, None] & ~real[..., None, :])
    dist = np.where(candidate, dist / np.where(scale > 0, scale, 1.0), np.inf)
    partner = np.broadcast_to(np.arange(p), lam.shape).copy()
    flat = dist.reshape(lam.shape[:-1] + (p * p,))
    batch = np.indices(lam.shape[:-1])
    for _ in range(p // 2):           # closest pair first, each wave once (p is small)
        best = np.argmin(flat, axis=-1)
        found = np.isfinite(np.take_along_axis(flat, best[..., None], -1)[..., 0])
        j, k = np.divmod(best, p)
        idx = tuple(b[found] for b in batch)
        partner[idx + (j[found],)] = k[found]
        partner[idx + (k[found],)] = j[found]
        used = np.zeros(lam.shape, dtype=bool)
        used[idx + (j[found],)] = True
        used[idx + (k[found],)] = True
        taken = used[..., :, None] | used[..., None, :]
        flat = np.where(taken.reshape(flat.shape), np.inf, flat)
    return partner


def _partners(p: int, pairs: Sequence[tuple[int, int]] | None,
              right_eigenvalues: ArrayLike | None, rtol: float
              ) -> tuple[NDArray[np.intp], NDArray[np.bool_]]:
    """Partner array and "first of its pair" mask: of explicit ``pairs`` (validated, each
    pair in the order given), or detected from the eigenvalues (the smaller index first)."""
    if pairs is not None:
        partner, first = np.arange(p), np.zeros(p, dtype=bool)
        for i, j in _check_pairs(p, pairs):
            partner[i], partner[j], first[i] = j, i, True
        return partner, first
    if right_eigenvalues is None:
        raise ValueError("give pairs, or right_eigenvalues to detect the conjugate pairs from")
    lam = np.asarray(right_eigenvalues)
    if lam.ndim < 1 or lam.shape[-1] != p:
        raise ValueError(f"right_eigenvalues must have p = {p} entries on its last axis, "
                         f"got shape {lam.shape}")
    partner = conjugate_partners(lam, rtol)
    return partner, np.arange(p) < partner


def real_jordan_pairs(p: int, pairs: Sequence[tuple[int, int]] | None = None,
                      right_eigenvalues: ArrayLike | None = None,
                      rtol: float = CONJUGATE_RTOL) -> NDArray[np.complex128]:
    """``Q`` of eq. (12) for ``p`` wave pairs, with a ``Q̃`` block on each complex pair
    (eqs. 10–13).

    For each pair ``(i, j)`` of right-going waves (in the order given; detected pairs have
    ``i < j``) the ``2 × 2`` block ``Q̃`` acts on the amplitudes ``(b_i, b_j)`` and on their
    partners ``(a_i, a_j)``; every other wave keeps a ``1 × 1`` block ``1``.
    ``[q; f] = Y Q w̃`` (eq. 13); with ``pairs = [(0, 1), (2, 3), …]`` it is the paper's
    ``diag(Q̃, Q̃, …)`` (:func:`wavenb.conventions.real_jordan_matrix`).  Without ``pairs`` the
    complex-conjugate pairs are detected from ``right_eigenvalues``
    (:func:`conjugate_partners`), per frequency.

    Parameters
    ----------
    p : int
        Number of wave pairs.
    pairs : sequence of (int, int), optional
        Disjoint pairs of right-going wave indices (``0 … p − 1``), taken as given (a pair
        need not be conjugate at ``s = jω``: the paper pairs waves that are conjugate on the
        real ``s`` axis).
    right_eigenvalues : array_like, shape (..., p), optional
        ``[λ1, …, λp]``, to detect the pairs from when ``pairs`` is not given.
    rtol : float, optional
        Tolerance of the detection (:data:`CONJUGATE_RTOL`).

    Returns
    -------
    ndarray, shape (2p, 2p) or (..., 2p, 2p)
        The basis change ``Q`` (``w = Q w̃``); batched when detected from a batch.

    Raises
    ------
    ValueError
        If ``pairs`` are not disjoint pairs of valid indices, or neither ``pairs`` nor
        ``right_eigenvalues`` (with ``p`` entries) is given.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> Q = wn.real_jordan_pairs(3, [(1, 2)])
    >>> print(Q[:3, :3].real.astype(int).tolist(), Q[:3, :3].imag.astype(int).tolist())
    [[1, 0, 0], [0, 1, 0], [0, 1, 0]] [[0, 0, 0], [0, 0, 1], [0, 0, -1]]
    >>> lam = np.array([0.25, 0.6 - 0.3j, 0.6 + 0.3j])
    >>> bool(np.array_equal(wn.real_jordan_pairs(3, right_eigenvalues=lam), Q))
    True
    """
    partner, first = _partners(p, pairs, right_eigenvalues, rtol)
    k = np.arange(p)
    paired = partner != k
    eye = np.eye(p, dtype=bool)
    # Q̃ on (first, second): Q[k, k] = Q̃[0, 0] or Q̃[1, 1], Q[k, partner] = Q̃[0, 1] or Q̃[1, 0]
    diag = np.where(paired, np.where(first, Q_TILDE[0, 0], Q_TILDE[1, 1]), 1.0)
    off = np.where(first, Q_TILDE[0, 1], Q_TILDE[1, 0]) * paired
    block = (eye * diag[..., None, :]
             + ((partner[..., :, None] == k) & ~eye) * off[..., :, None])
    q = np.zeros(partner.shape[:-1] + (2 * p, 2 * p), complex)
    q[..., :p, :p] = block
    q[..., p:, p:] = block
    return q


def real_jordan_pair_blocks(right_eigenvalues: ArrayLike,
                            pairs: Sequence[tuple[int, int]] | None = None,
                            rtol: float = CONJUGATE_RTOL) -> NDArray[np.complex128]:
    """``Ẽ = Q̃⁻¹ E Q̃`` on each pair (eq. 10), ``1 × 1`` blocks ``λ`` elsewhere.

    Each pair ``(i, j)`` (in the order given; detected pairs have ``i < j``) gives
    ``[[α, −β], [β, α]]`` with
    ``α = (λ_i + λ_j)/2``, ``β = (λ_i − λ_j)/(2j)`` (eq. 11) in rows and columns ``i, j``;
    real for a conjugate pair.  Without ``pairs`` the conjugate pairs are detected per
    frequency (:func:`conjugate_partners`).

    Parameters
    ----------
    right_eigenvalues : array_like, shape (..., p)
        ``[λ1, …, λp]``.
    pairs : sequence of (int, int), optional
        Disjoint pairs of wave indices, taken as given; default: detected.
    rtol : float, optional
        Tolerance of the detection (:data:`CONJUGATE_RTOL`).

    Returns
    -------
    ndarray, shape (..., p, p)
        ``Ẽ``, the same similarity as :func:`real_jordan_pairs` applied to ``diag(λ)``.

    Raises
    ------
    ValueError
        If ``pairs`` are not disjoint pairs of valid indices, or the eigenvalues are not a
        finite array.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> lam = np.array([0.9 + 0.1j, 0.6 - 0.8j, 0.25])
    >>> E = wn.waves.real_jordan_pair_blocks(lam, [(1, 2)])
    >>> Q = wn.real_jordan_pairs(3, [(1, 2)])[:3, :3]
    >>> bool(np.allclose(Q @ E @ np.linalg.inv(Q), np.diag(lam), rtol=0, atol=1e-15))
    True

    Detected, a conjugate pair gives a real block:

    >>> lam = np.array([0.25, 0.6 - 0.3j, 0.6 + 0.3j])
    >>> print(wn.waves.real_jordan_pair_blocks(lam).real.tolist())
    [[0.25, 0.0, 0.0], [0.0, 0.6, 0.3], [0.0, -0.3, 0.6]]
    """
    lam = np.asarray(right_eigenvalues, dtype=complex)
    if lam.ndim < 1 or lam.shape[-1] == 0 or not np.all(np.isfinite(lam)):
        raise ValueError("right_eigenvalues must be a non-empty finite array (..., p)")
    p = lam.shape[-1]
    partner = np.broadcast_to(_partners(p, pairs, lam, rtol)[0], lam.shape)
    other = np.take_along_axis(lam, partner, -1)
    paired = partner != np.arange(p)
    out = np.where(paired, (lam + other) / 2, lam)[..., :, None] * np.eye(p)
    # Ẽ[k, partner k] = (λ_partner − λ_k)/(2j) for either member of the pair (eq. 11)
    hit = (partner[..., :, None] == np.arange(p)) & paired[..., :, None]
    return out + hit * ((other - lam) / 2j)[..., :, None]
