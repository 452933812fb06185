"""Travelling waves of a transfer matrix: eigen-decomposition, pairing, real-Jordan form.

Implements eqs. (5)–(15) of the paper, batched over a leading frequency axis.

Conventions (binding, see the README):

- right-going waves have ``|λ| < 1``; when ``|λ|`` is within :data:`UNIT_TOLERANCE` of 1
  (no damping) the sign of the time-averaged power flow decides (positive = right-going);
- right-going waves are the ``b`` amplitudes, left-going the ``a`` amplitudes (eqs. 14–17);
- ``λ1`` is the right-going eigenvalue of larger modulus (the propagating wave below the first
  stop band) and ``λ2`` the smaller; the left-going partners follow in the same order
  (``1/λ1``, ``1/λ2``);
- each eigenvector is scaled so that its displacement component ``y`` equals 1;
- real-Jordan form: ``Q̃ = [[1, j], [1, −j]]``, ``[q; f] = Y Q w̃`` (eqs. 11–13).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from itertools import permutations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies, check_finite_array, check_nonnegative_int
from ..conventions import real_jordan_matrix, state_balance, time_averaged_power
from ..model.element import validated_transfer_matrix
from ..model.parameters import BeamParameters
from ._element_split import element_split
from ._symplectic4 import FAST_CONDITION_LIMIT, FAST_RESIDUAL_LIMIT, eigen_split

__all__ = [
    "UNIT_TOLERANCE",
    "CONDITION_WARNING",
    "POWER_TOLERANCE",
    "PAIR_TOLERANCE",
    "SYMPLECTIC_TOLERANCE",
    "WaveConditioningWarning",
    "WavePairs",
    "WaveDecomposition",
    "decompose",
    "power_directions",
    "order_waves",
    "element_waves",
    "real_jordan_propagation",
    "alpha_beta",
    "transition",
    "chain_relation",
]

UNIT_TOLERANCE = 1e-6
"""``|log|λ||`` below which a wave counts as undamped and power flow decides its direction."""

CONDITION_WARNING = 1e6
"""Condition number of the (scaled) eigenvector matrix above which a warning is issued.

At a stop-band edge of an undamped element ``T`` is defective (double eigenvalue ``±1``);
in floating point the double eigenvalue is split by about ``√u ≈ 1e-8``, so the computed
condition number there is only ``1e7``–``1e8``.  The threshold sits well below that and far
above what a damped element reaches (``ε = 1e-7`` caps it near ``4e3``, even exactly at an
edge).
"""

POWER_TOLERANCE = 1e-6
"""Normalised power flow ``|P| / (½ ω Σ|f_i||q_i|)`` below which the sign of an undamped
wave's power flow is treated as undetermined (coalescing pair at a stop-band edge)."""

PAIR_TOLERANCE = 1e-3
"""Largest ``|λ_i λ_{i+p} − 1|`` accepted for a computed reciprocal pair (eq. 8).

Measured: at most ``1e-8`` for the element and ``3e-5`` for condensed cells of up to 20
elements (1e-8 Hz … 1e4 Hz, spans 1e-4 m … 1e3 m); a pair beyond it means the split failed
or ``T`` is not a transfer matrix, and :func:`decompose` raises.
"""

SYMPLECTIC_TOLERANCE = 1e-6
"""Largest componentwise ``|TᵀJT − J| / (|T|ᵀ|J||T|)`` accepted, ``J = [[0, I], [−I, 0]]``.

A ratio scaled entry by entry, so that it does not depend on the units of ``q`` and ``f``.
Measured: the element's transfer matrix (eqs. 3–4) stays below ``1e-15`` from 1e-8 Hz to
1e5 Hz for spans of 1e-4 m … 1e3 m; a condensed cell's, formed through the inverse of the
coupling block of its impedance, stays below ``1e-9`` for ``kl ≥ 0.05`` but reaches ``0.4``
as ``kl → 0``, where its rounding errors are no longer symplectic and its split cannot be
trusted; ``2T`` gives about 0.6, one entry of ``T`` changed by half about ``4e-4``.
"""


def _check_symplectic(T: NDArray[np.complex128]) -> None:
    """Raise unless ``TᵀJT = J`` within :data:`SYMPLECTIC_TOLERANCE` (scaled entry by entry)."""
    p = T.shape[-1] // 2
    # J T = [T_f; −T_q] and |J| |T| = [|T_f|; |T_q|] (rows swapped): no product with J
    jt = np.concatenate([T[..., p:, :], -T[..., :p, :]], axis=-2)
    residual = np.swapaxes(T, -1, -2) @ jt
    residual[..., :p, p:] -= np.eye(p)
    residual[..., p:, :p] += np.eye(p)
    residual = np.abs(residual)
    a = np.abs(T)
    bound = np.swapaxes(a, -1, -2) @ np.concatenate([a[..., p:, :], a[..., :p, :]], axis=-2)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(bound > 0, residual / bound, np.where(residual > 0, np.inf, 0.0))
    worst = np.max(ratio, axis=(-2, -1))
    if np.any(worst > SYMPLECTIC_TOLERANCE):
        bad = np.flatnonzero(np.ravel(worst > SYMPLECTIC_TOLERANCE))
        raise ValueError(
            f"T is not symplectic (TᵀJT ≠ J: scaled residual {np.ravel(worst)[bad[0]]:.3g} > "
            f"{SYMPLECTIC_TOLERANCE:g}) at {bad.size} of {worst.size} matrices (first index "
            f"{bad[0]}); a transfer matrix of a reciprocal cell is symplectic (eq. 8)")


class WaveConditioningWarning(RuntimeWarning):
    """The wave decomposition is ill-conditioned (coalescing eigenvalues, stop-band edge)."""


class WavePairs:
    """``λ1``, ``λ2``, ``α``, ``β`` and ``Ỹ`` read off ``eigenvalues`` and ``Y`` (eqs. 8–13).

    Shared by :class:`WaveDecomposition` (at ``s = jω``) and
    :class:`~wavenb.waves.EigenvalueContinuation` (along paths in ``s``), which store the
    eigenvalues as ``[λ1, …, λp, 1/λ1, …, 1/λp]`` and the eigenvectors in the same order.
    """

    eigenvalues: NDArray[np.complex128]
    Y: NDArray[np.complex128]

    @property
    def lam1(self) -> NDArray[np.complex128]:
        """``λ1``: right-going, larger modulus (propagating below the first stop band)."""
        return self.eigenvalues[..., 0]

    @property
    def lam2(self) -> NDArray[np.complex128]:
        """``λ2``: right-going, smaller modulus (evanescent)."""
        return self.eigenvalues[..., 1]

    @property
    def alpha(self) -> NDArray[np.complex128]:
        """``α = (λ1 + λ2)/2`` (eq. 11)."""
        return alpha_beta(self.lam1, self.lam2)[0]

    @property
    def beta(self) -> NDArray[np.complex128]:
        """``β = (λ1 − λ2)/(2j)`` (eq. 11)."""
        return alpha_beta(self.lam1, self.lam2)[1]

    @property
    def Y_tilde(self) -> NDArray[np.complex128]:
        """``Ỹ = Y Q`` of eq. (13): ``[q; f] = Ỹ [b̃; ã]``."""
        return real_jordan_columns(self.Y)


def real_jordan_columns(Y: NDArray[np.complex128], stacked: bool = False
                        ) -> NDArray[np.complex128]:
    """``Ỹ = Y Q`` of eq. (13) from the eigenvectors ``Y``, without the matrix product.

    ``Q = diag(Q̃, …)``, ``Q̃ = [[1, j], [1, −j]]``: the columns of a pair ``v, v'`` become
    ``v + v'`` and ``j (v − v')`` (the products of ``Y @ Q`` with its zeros and units left
    out, the same numbers; adding 0 makes a zero +0, as the sum of the matrix product does).

    Parameters
    ----------
    Y : ndarray, shape (..., 2p, 2p)
        Eigenvectors as columns, complex.
    stacked : bool, optional
        ``False`` (default): ``Ỹ`` of shape ``(..., 2p, 2p)``; ``True``: ``Ỹ`` written
        straight into a contiguous ``(2p, 2p, ...)`` stack
        (:func:`wavenb.scattering.twoport.stack`), the same numbers, with no second copy.

    Returns
    -------
    ndarray
        ``Ỹ``, complex.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.conventions import real_jordan_matrix
    >>> from wavenb.waves.decomposition import real_jordan_columns
    >>> Y = np.arange(32.0).reshape(2, 4, 4) * (1 + 0.5j)
    >>> bool(np.allclose(real_jordan_columns(Y), Y @ real_jordan_matrix(2)))
    True
    >>> bool(np.array_equal(real_jordan_columns(Y, stacked=True),
    ...                     np.moveaxis(real_jordan_columns(Y), 0, -1)))
    True
    """
    if stacked:  # columns on axis 1 of the (2p, 2p, ...) view
        Y = np.moveaxis(Y, (-2, -1), (0, 1))
        even, odd = (slice(None), slice(0, None, 2)), (slice(None), slice(1, None, 2))
    else:
        even, odd = (Ellipsis, slice(0, None, 2)), (Ellipsis, slice(1, None, 2))
    out = np.empty(Y.shape, dtype=complex)
    np.add(Y[even], Y[odd], out=out[even])
    np.subtract(Y[even], Y[odd], out=out[odd])
    out[odd] *= 1j
    out += 0.0
    return out


@dataclass(frozen=True)
class WaveDecomposition(WavePairs):
    """Waves of a transfer matrix ``T`` at each frequency (eqs. 5–13).

    The result of :func:`decompose`, :func:`element_waves` and :func:`wavenb.waves.fe_cell_waves`:
    ``[q; f] = Y w`` (eq. 5) with ``w = [b; a]`` the right- and left-going amplitudes
    (eq. 8), and ``[q; f] = Ỹ w̃`` in the real-Jordan basis (eqs. 12–13).

    Parameters
    ----------
    eigenvalues : ndarray, shape (..., 2p)
        ``[λ1, …, λp, 1/λ1, …, 1/λp]`` as computed (the partners are the computed
        left-going eigenvalues, equal to ``1/λ`` to round-off).
    Y : ndarray, shape (..., 2p, 2p)
        Eigenvectors as columns in the same order, displacement component ``y`` equal to 1
        (``p = 2``; for other ``p`` see the scaling rule of :func:`decompose`).
    condition : ndarray, shape (...)
        2-norm condition number of the eigenvector matrix in balanced (scaled) coordinates,
        each eigenvector normalised to unit 2-norm (``σ_max/σ_min``; by the SVD where the
        split was made by LAPACK, from the Gram matrix's extreme eigenvalues where it was
        made in closed form, see :func:`decompose`; the two agree to about ``u·cond²``).
    omega : ndarray or None
        Frequencies the decomposition was made at, if given.
    undecided : ndarray of bool, shape (...), or None
        ``True`` where an undamped reciprocal pair had no measurable power flow (it coalesces
        at ``λ = ±1``, a stop-band edge): the split of that pair is then a convention (smaller
        modulus, then smaller phase, taken as right-going) and a
        :class:`WaveConditioningWarning` is issued.

    Attributes
    ----------
    p : int
        Number of wave pairs (half the state dimension).
    lam1, lam2 : ndarray, shape (...)
        ``λ1`` (right-going, larger modulus) and ``λ2`` (right-going, smaller modulus).
    right_eigenvalues : ndarray, shape (..., p)
        ``[λ1, …, λp]``.
    alpha, beta : ndarray, shape (...)
        ``α = (λ1 + λ2)/2`` and ``β = (λ1 − λ2)/(2j)`` of eq. (11).
    E : ndarray, shape (..., p, p)
        ``diag(λ1, …, λp)`` of eq. (8).
    Q : ndarray, shape (2p, 2p)
        ``diag(Q̃, Q̃, …)`` of eq. (12).
    E_tilde : ndarray, shape (..., p, p)
        ``Ẽ = Q̃⁻¹ E Q̃`` of eq. (10), blocks ``[[α, −β], [β, α]]``.
    Y_tilde : ndarray, shape (..., 2p, 2p)
        ``Ỹ = Y Q`` of eq. (13).
    ill_conditioned : ndarray of bool, shape (...)
        Where ``condition`` exceeds :data:`CONDITION_WARNING` or ``undecided`` is set.

    Examples
    --------
    In the real-Jordan wave basis the element transfer matrix is ``diag(Ẽ, Ẽ⁻¹)``
    (eq. 31), and the right-going eigenvalues have ``|λ| ≤ 1``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> waves.p, waves.E_tilde.shape, waves.Y_tilde.shape
    (2, (3, 2, 2), (3, 4, 4))
    >>> print(np.round(np.abs(waves.lam1), 6), np.round(np.abs(waves.lam2), 6))
    [1. 1. 1.] [0.771851 0.440966 0.078559]
    >>> T = wn.transfer_matrix(omega, beam)
    >>> L = np.linalg.solve(waves.Y_tilde, T @ waves.Y_tilde)
    >>> bool(np.allclose(L[:, :2, :2], waves.E_tilde, rtol=0, atol=1e-12))
    True
    >>> bool(np.allclose(L[:, :2, 2:], 0, atol=1e-12))
    True
    >>> state = np.array([1e-3, 2e-3, 50.0, 10.0])          # [y, θ, V, M] at a node
    >>> w_tilde = waves.to_waves(state)                      # [b̃; ã] per frequency
    >>> bool(np.allclose(waves.to_state(w_tilde), state, rtol=1e-10, atol=0))
    True
    """

    eigenvalues: NDArray[np.complex128]
    Y: NDArray[np.complex128]
    condition: NDArray[np.float64]
    omega: NDArray[np.float64] | None = None
    undecided: NDArray[np.bool_] | None = None

    @property
    def p(self) -> int:
        """Number of wave pairs (half the state dimension)."""
        return self.Y.shape[-1] // 2

    @property
    def right_eigenvalues(self) -> NDArray[np.complex128]:
        """``[λ1, …, λp]``, shape ``(..., p)``."""
        return self.eigenvalues[..., : self.p]

    @property
    def E(self) -> NDArray[np.complex128]:
        """``E = diag(λ1, …, λp)`` of eq. (8), shape ``(..., p, p)``."""
        lam = self.right_eigenvalues
        return lam[..., :, None] * np.eye(self.p)

    @property
    def Q(self) -> NDArray[np.complex128]:
        """``Q = diag(Q̃, Q̃, …)`` of eq. (12), shape ``(2p, 2p)``."""
        return real_jordan_matrix(self.p)

    @property
    def E_tilde(self) -> NDArray[np.complex128]:
        """``Ẽ = Q̃⁻¹ E Q̃`` of eq. (10): blocks ``[[α, −β], [β, α]]``."""
        return real_jordan_propagation(self.right_eigenvalues)

    @property
    def ill_conditioned(self) -> NDArray[np.bool_]:
        """Frequencies where ``condition`` exceeds :data:`CONDITION_WARNING` or the split of a
        coalescing undamped pair was undecided."""
        flag = self.condition > CONDITION_WARNING
        return flag if self.undecided is None else flag | self.undecided

    def to_waves(self, state: ArrayLike, real_jordan: bool = True) -> NDArray[np.complex128]:
        """Wave vector ``w̃ = Ỹ⁻¹ [q; f]`` (eq. 13), or ``w = Y⁻¹ [q; f]`` (eq. 5).

        Parameters
        ----------
        state : array_like, shape (..., 2p)
            State ``[q; f]`` (ordering ``[y, θ, V, M]`` for the beam), broadcast against the
            frequency axes.
        real_jordan : bool, optional
            ``True`` (default): amplitudes ``[b̃; ã]`` in the real-Jordan basis; ``False``:
            the complex amplitudes ``[b; a]``.

        Returns
        -------
        ndarray, shape (..., 2p)
            Wave amplitudes, right-going first.
        """
        basis = self.Y_tilde if real_jordan else self.Y
        return np.linalg.solve(basis, np.asarray(state, dtype=complex)[..., None])[..., 0]

    def to_state(self, waves: ArrayLike, real_jordan: bool = True) -> NDArray[np.complex128]:
        """State ``[q; f] = Ỹ w̃`` (eq. 13), or ``Y w`` (eq. 5): the inverse of :meth:`to_waves`.

        Parameters
        ----------
        waves : array_like, shape (..., 2p)
            Wave amplitudes, right-going first.
        real_jordan : bool, optional
            ``True`` (default): ``waves`` are ``[b̃; ã]``; ``False``: ``[b; a]``.

        Returns
        -------
        ndarray, shape (..., 2p)
            State ``[q; f]``.
        """
        basis = self.Y_tilde if real_jordan else self.Y
        return (basis @ np.asarray(waves, dtype=complex)[..., None])[..., 0]


def alpha_beta(lam1: ArrayLike, lam2: ArrayLike) -> tuple[NDArray, NDArray]:
    """``α = (λ1 + λ2)/2`` and ``β = (λ1 − λ2)/(2j)``, so that ``λ1,2 = α ± jβ`` (eq. 11).

    ``α`` and ``β`` are the entries of the real-Jordan block ``[[α, −β], [β, α]]`` of eq. (10);
    unlike ``λ1`` and ``λ2`` each satisfies eq. (9) (see :mod:`wavenb.waves.continuation`).

    Parameters
    ----------
    lam1, lam2 : array_like
        The two right-going eigenvalues of a pair, broadcastable shapes.

    Returns
    -------
    alpha, beta : ndarray
        Complex ``α`` and ``β``, the broadcast shape.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> lam1, lam2 = 0.5 + 0.1j, 0.2 - 0.3j
    >>> alpha, beta = wn.waves.alpha_beta(lam1, lam2)
    >>> bool(np.isclose(alpha + 1j * beta, lam1) and np.isclose(alpha - 1j * beta, lam2))
    True
    """
    lam1, lam2 = np.asarray(lam1), np.asarray(lam2)
    return (lam1 + lam2) / 2, (lam1 - lam2) / 2j


def real_jordan_propagation(right_eigenvalues: ArrayLike) -> NDArray[np.complex128]:
    """``Ẽ = Q̃⁻¹ diag(λ1, λ2) Q̃ = [[α, −β], [β, α]]`` per pair (eq. 10).

    Parameters
    ----------
    right_eigenvalues : array_like, shape (..., p)
        ``[λ1, …, λp]``, ``p`` even; consecutive entries form the pairs ``(λ1, λ2)``, ….

    Returns
    -------
    ndarray, shape (..., p, p)
        Block-diagonal ``Ẽ``, complex.

    Raises
    ------
    ValueError
        If ``p`` is odd.

    Examples
    --------
    ``Ẽ`` is similar to ``diag(λ1, λ2)`` through ``Q̃`` of :mod:`wavenb.conventions`:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> lam = np.array([0.6 - 0.8j, 0.25])
    >>> E_tilde = wn.waves.real_jordan_propagation(lam)
    >>> Q, Q_inv = wn.conventions.Q_TILDE, wn.conventions.Q_TILDE_INV
    >>> bool(np.allclose(Q @ E_tilde @ Q_inv, np.diag(lam), rtol=0, atol=1e-15))
    True
    """
    lam = np.asarray(right_eigenvalues, dtype=complex)
    p = lam.shape[-1]
    if p % 2:
        raise ValueError("the real-Jordan form pairs right-going waves; p must be even")
    out = np.zeros(lam.shape + (p,), dtype=complex)
    for k in range(0, p, 2):
        a, b = alpha_beta(lam[..., k], lam[..., k + 1])
        out[..., k, k], out[..., k, k + 1] = a, -b
        out[..., k + 1, k], out[..., k + 1, k + 1] = b, a
    return out


def _balance(T: NDArray, scale: ArrayLike | None) -> NDArray:
    if scale is None:
        return np.ones(T.shape[:-1])
    scale = check_finite_array("scale", scale)
    if scale.dtype.kind == "c" or np.any(scale <= 0):
        raise ValueError("scale must be positive real numbers")
    try:
        return np.broadcast_to(scale.astype(float), T.shape[:-1])
    except ValueError:
        raise ValueError(f"scale must broadcast to {T.shape[:-1]}, got shape {scale.shape}"
                         ) from None


def decompose(T: ArrayLike, omega: ArrayLike | None = None, scale: ArrayLike | None = None,
              warn: bool = True, method: str = "auto") -> WaveDecomposition:
    """Split a transfer matrix into right- and left-going waves (eqs. 5–8).

    Parameters
    ----------
    T : array_like, shape (..., 2p, 2p)
        Transfer matrix of one cell in the state ordering ``[q; f]``.
    omega : array_like, shape (...), optional
        Angular frequencies; needed to classify undamped waves (``|λ| = 1``) by their power
        flow.  Without it, such a wave raises ``ValueError``.
    scale : array_like, shape (..., 2p), optional
        Positive state scaling ``D`` (``T`` is decomposed as ``D⁻¹ T D``) to balance units
        before the eigen-solve.  It changes nothing but rounding.
    warn : bool
        Issue :class:`WaveConditioningWarning` naming the frequencies where the eigenvector
        matrix is ill-conditioned.
    method : {"auto", "eig"}
        Eigen-solver.  ``"eig"``: ``numpy.linalg.eig`` (LAPACK) at every frequency.
        ``"auto"`` (default): for ``4 × 4`` ``T`` (``p = 2``) a closed-form split that uses
        the symplectic structure (palindromic characteristic polynomial, one Newton step,
        eigenvectors from the adjugate of ``T − λI``), about four times faster; every
        frequency where its backward error exceeds :data:`FAST_RESIDUAL_LIMIT` or its
        eigenvector condition number exceeds :data:`FAST_CONDITION_LIMIT` (near a
        coalescing pair) is redone with ``"eig"``.  Both agree to round-off; for other
        ``p`` ``"auto"`` is ``"eig"``.

    Returns
    -------
    WaveDecomposition
        Eigenvalues ``[λ1, …, λp, 1/λ1, …, 1/λp]``, eigenvectors ``Y`` scaled (``p = 2``:
        ``y = 1``; other ``p``: displacement part of unit 2-norm, its largest-modulus
        component real and positive — ``y`` may vanish for ``p > 2``), the
        condition number and the undecided flags, over the leading axes of ``T``.

    Raises
    ------
    ValueError
        If ``T`` is not ``(..., 2p, 2p)`` or not finite, ``method`` is unknown, an undamped
        wave is met without ``omega``, or the waves cannot be split ``p`` and ``p``; if ``T``
        is not symplectic (``TᵀJT = J`` within :data:`SYMPLECTIC_TOLERANCE`, entry by
        entry) or its computed eigenvalues are not reciprocal pairs (``|λ_i λ_{i+p} − 1|``
        above :data:`PAIR_TOLERANCE`), so that the split could not be trusted.

    Warns
    -----
    WaveConditioningWarning
        Where the eigenvector matrix is ill-conditioned (with ``warn=True``).

    Examples
    --------
    Any symplectic transfer matrix splits into reciprocal pairs; for the beam element the
    state is balanced first (as :func:`element_waves` does), otherwise the eigenvectors of
    ``T`` in N, m and rad are too badly scaled and a warning is issued:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> T = wn.transfer_matrix(omega, beam)
    >>> scale = wn.conventions.state_balance(beam.wavenumber(omega), beam.EI)
    >>> waves = wn.decompose(T, omega=omega, scale=scale)
    >>> lam = waves.eigenvalues
    >>> bool(np.allclose(lam[:, :2] * lam[:, 2:], 1.0, rtol=0, atol=1e-10))   # λ · 1/λ
    True
    >>> bool(np.all(np.abs(lam[:, :2]) <= 1.0))                              # right-going
    True
    >>> bool(np.allclose(T @ waves.Y, waves.Y * lam[:, None, :], rtol=1e-9, atol=0))
    True
    """
    T = np.asarray(T, dtype=complex)
    if T.ndim < 2 or T.shape[-1] != T.shape[-2] or T.shape[-1] % 2:
        raise ValueError(f"T must have shape (..., 2p, 2p), got {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError("T must be finite (no NaN or inf entries)")
    if method not in ("auto", "eig"):
        raise ValueError(f"method must be 'auto' or 'eig', got {method!r}")
    if omega is not None:
        omega = as_frequencies(omega)
    _check_symplectic(T)
    return _decompose(T, omega, scale, warn, method)


def _decompose(T: NDArray[np.complex128], omega: NDArray | None, scale: ArrayLike | None,
               warn: bool, method: str, mirror: NDArray | None = None) -> WaveDecomposition:
    """:func:`decompose` for a ``T`` and ``omega`` already validated by the caller.

    ``mirror``: the signs ``P`` of a mirror symmetry ``P T P = T⁻¹`` of the cell, which the
    closed-form split then uses (:func:`wavenb.waves._symplectic4.eigen_split`).
    """
    d = _balance(T, scale)
    t_bal = T * d[..., None, :] / d[..., :, None]
    lam, vec_bal, condition, _ = eigen_split(t_bal, method, mirror)
    vec = vec_bal * d[..., :, None]

    right, decided = power_directions(lam, vec, omega)
    order, undecided_any = order_waves(lam, right, decided, omega)

    eigenvalues = np.take_along_axis(lam, order, axis=-1)
    Y = _normalise(np.take_along_axis(vec, order[..., None, :], axis=-1))

    result = WaveDecomposition(eigenvalues=eigenvalues, Y=Y, condition=condition,
                               omega=None if omega is None else np.asarray(omega, dtype=float),
                               undecided=undecided_any)
    if warn:
        _warn_ill_conditioned(result, stacklevel=3)
    return result


def power_directions(lam: NDArray[np.complex128], vec: NDArray[np.complex128],
                     omega: NDArray | None) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Direction of each wave: ``|λ| < 1`` where the modulus decides, else power flow.

    A wave within :data:`UNIT_TOLERANCE` of ``|λ| = 1`` is right-going where its
    time-averaged power flow (:func:`wavenb.conventions.time_averaged_power` of its eigenvector,
    ``vec`` in ``[q; f]`` units) is positive, and undecided where that power is below
    :data:`POWER_TOLERANCE` of its Cauchy–Schwarz bound (a pair coalescing at a stop-band
    edge).  Returns ``right`` and ``decided``, shaped like ``lam``.
    """
    p = lam.shape[-1] // 2
    log_mod = np.log(np.abs(lam))
    undamped = np.abs(log_mod) <= UNIT_TOLERANCE
    right = log_mod < 0
    decided = ~undamped
    if np.any(undamped):
        if omega is None:
            raise ValueError("undamped waves (|λ| = 1) need omega to be classified by power flow")
        om = np.asarray(omega, dtype=float)
        om_b = om[..., None] if om.ndim else om
        power = time_averaged_power(om_b, vec, axis=-2)
        # Power relative to its Cauchy–Schwarz bound ½ ω Σ|f_i||q_i|: a number in [0, 1]
        # whose sign is trustworthy only well above round-off (it vanishes where a pair
        # coalesces at λ = ±1, i.e. at a stop-band edge).
        bound = 0.5 * np.abs(om_b) * np.sum(np.abs(vec[..., :p, :]) * np.abs(vec[..., p:, :]),
                                            axis=-2)
        flow = np.abs(power) / np.where(bound > 0, bound, 1.0)
        by_power = undamped & (flow > POWER_TOLERANCE)
        right = np.where(by_power, power > 0, right)
        decided = decided | by_power
    return right, decided


PAIR_CHECK_FLOOR = 0.0
"""Default ``|λ|`` below which :func:`order_waves` does not hold a pair to
:data:`PAIR_TOLERANCE` (``0``: every pair is checked)."""


def order_waves(lam: NDArray[np.complex128], right: NDArray[np.bool_],
                decided: NDArray[np.bool_], omega: NDArray | None = None,
                check_floor: float = PAIR_CHECK_FLOOR) -> tuple[NDArray[np.intp], NDArray]:
    """Order ``2p`` eigenvalues as ``[λ1 … λp, 1/λ1 … 1/λp]`` from their directions.

    ``right`` marks the right-going waves where ``decided``; undecided waves (a coalescing
    undamped pair) take the smaller modulus (then the smaller phase) as right-going, so that
    the count balances.  Right-going waves come first by decreasing modulus (ties: negative
    imaginary part first); each is paired with the left-going eigenvalue ``λ'`` that makes
    ``Σ |log(λ λ')|`` least (a linear assignment, :func:`_assign`), and every pair with
    ``|λ| ≥ check_floor`` must satisfy ``|λ λ' − 1| ≤`` :data:`PAIR_TOLERANCE`; a pair below
    it, ``|log|λλ'|| ≤ ½ |log|λ||`` (its digits are lost, its order of magnitude is not).

    Returns the order (indices into the last axis of ``lam``) and a flag per frequency
    where some direction was undecided.
    """
    p = lam.shape[-1] // 2
    log_mod = np.log(np.abs(lam))
    n_right = (right & decided).sum(axis=-1)
    n_left = (~right & decided).sum(axis=-1)
    if np.any(n_right > p) or np.any(n_left > p):
        bad = np.flatnonzero(((n_right > p) | (n_left > p)).ravel())
        raise ValueError(f"T: could not split the waves into {p} right- and {p} left-going "
                         f"ones at {bad.size} frequencies (first index {bad[0]}"
                         + _where_hz(omega, bad[0]) + ")")
    undecided = ~decided
    if np.any(undecided):
        # Coalescing undamped pair (stop-band edge): no direction can be read off; take the
        # smaller modulus (then the smaller phase) as right-going so that the count balances,
        # and flag the frequency (a warning is issued below).
        key = np.where(decided, np.where(right, -np.inf, np.inf), log_mod)
        tie = np.lexsort((np.angle(lam), key), axis=-1)
        rank = np.argsort(tie, axis=-1)
        right = np.where(decided, right, rank < p)
    undecided_any = np.any(undecided, axis=-1)
    # Right-going first, ordered by decreasing modulus (ties: negative imaginary part first).
    key_mod = np.where(right, -np.abs(lam), np.inf)
    order_right = np.lexsort((lam.imag, np.round(key_mod, 12)), axis=-1)[..., :p]
    lam_r = np.take_along_axis(lam, order_right, axis=-1)
    # Left-going: pair each right-going λ with the left-going eigenvalue closest to 1/λ.
    if np.all(right.sum(axis=-1) == p):  # p of each (always, after the checks above)
        # the left-going indices row by row, in increasing order (argsort's stable order)
        left_idx = np.nonzero(~right.reshape(-1, 2 * p))[1].reshape(right.shape[:-1] + (p,))
    else:
        left_idx = np.argsort(right, axis=-1, kind="stable")[..., :p]
    lam_l = np.take_along_axis(lam, left_idx, axis=-1)
    product = lam_r[..., :, None] * lam_l[..., None, :]
    mismatch = np.abs(product - 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        partner = _assign(np.abs(np.log(product)))
    pair_error = np.take_along_axis(mismatch, partner[..., :, None], axis=-1)[..., 0]
    # Below check_floor only the orders of magnitude are held to reciprocity: the pair must
    # decay and grow by the same factor within a square root.
    checked = np.abs(lam_r) >= check_floor
    with np.errstate(divide="ignore", invalid="ignore"):
        paired = np.take_along_axis(product, partner[..., :, None], axis=-1)[..., 0]
        deep = np.abs(np.log(np.abs(paired))) / np.abs(np.log(np.abs(lam_r)))
    failed = np.where(checked, pair_error > PAIR_TOLERANCE, ~(deep <= 0.5))
    failed |= ~np.isfinite(pair_error) & checked
    if np.any(failed):
        bad = np.flatnonzero(np.any(failed, axis=-1).ravel())
        worst = np.max(np.where(failed, pair_error, 0.0), axis=-1).ravel()[bad[0]]
        raise ValueError(
            f"the computed eigenvalues are not reciprocal pairs λ, λ' = 1/λ (|λ·λ' − 1| = "
            f"{worst:.3g}, tolerance {PAIR_TOLERANCE:g}) at {bad.size} frequencies (first "
            f"index {bad[0]}" + _where_hz(omega, bad[0])
            + "): the wave split cannot be trusted there; is the cell reciprocal?")
    order_left = np.take_along_axis(left_idx, partner, axis=-1)
    order = np.concatenate([order_right, order_left], axis=-1)

    return order, undecided_any


def _warn_ill_conditioned(result: WaveDecomposition, stacklevel: int) -> None:
    """Issue :class:`WaveConditioningWarning` where ``result`` is ill-conditioned or
    undecided (``stacklevel`` counted from this function)."""
    omega = None if result.omega is None else np.broadcast_to(result.omega,
                                                              result.condition.shape)
    warn_ill_conditioned(result.ill_conditioned, omega, stacklevel + 1)


def warn_ill_conditioned(flagged: NDArray[np.bool_], omega: NDArray | None,
                         stacklevel: int = 2) -> None:
    """Issue one :class:`WaveConditioningWarning` naming the first flagged frequencies.

    ``flagged`` marks ill-conditioned or undecided splits (``WaveDecomposition
    .ill_conditioned``), ``omega`` their frequencies (same shape, or ``None``: indices are
    named); ``stacklevel`` is counted from this function.
    """
    if np.any(flagged):
        where = np.flatnonzero(np.ravel(flagged))
        msg = (f"wave decomposition ill-conditioned (eigenvector condition > "
               f"{CONDITION_WARNING:.0e}, or an undamped pair without measurable power flow: "
               f"a reciprocal pair λ, 1/λ coalesces, as at a stop-band edge) at ")
        if omega is not None:
            msg += first_frequencies(flagged, omega)
        else:
            msg += f"indices {where[:5].tolist()}"
        warnings.warn(msg, WaveConditioningWarning, stacklevel=stacklevel + 1)


def first_frequencies(flagged: NDArray[np.bool_], omega: NDArray) -> str:
    """``"f = f1, …, f5 Hz"``: the first five frequencies (rad/s in ``omega``) where
    ``flagged`` is set, as a warning names them."""
    f_hz = np.ravel(omega)[np.flatnonzero(np.ravel(flagged))] / (2 * np.pi)
    return "f = " + ", ".join(f"{f:.6g}" for f in f_hz[:5]) + " Hz"


def _normalise(Y: NDArray) -> NDArray:
    """Scale each eigenvector (column): ``y = 1`` for ``p = 2``; for other ``p`` the
    displacement part ``q`` gets unit 2-norm and its largest-modulus component is made real
    and positive (the first such component on ties), see ``docs/general-cells.md``."""
    p = Y.shape[-1] // 2
    if p == 2:
        return Y / Y[..., :1, :]
    q = Y[..., :p, :]
    norm = np.linalg.norm(q, axis=-2, keepdims=True)
    big = np.take_along_axis(q, np.argmax(np.abs(q), axis=-2)[..., None, :], axis=-2)
    return Y * (np.abs(big) / (big * norm))


def _where_hz(omega: NDArray | None, index: int) -> str:
    """``", f = … Hz"`` for the flat ``index`` of ``omega``, or nothing without ``omega``."""
    if omega is None:
        return ""
    flat = np.ravel(omega)
    return f", f = {flat[index] / (2 * np.pi):.6g} Hz" if index < flat.size else ""


_BRUTE_FORCE_PAIRS = 3
"""Up to this many pairs :func:`_assign` compares all ``p!`` permutations (vectorised over
frequency); above it each frequency is a linear assignment (``O(p³)``)."""


def _assign(cost: NDArray) -> NDArray:
    """Best one-to-one assignment rows → columns minimising the summed ``cost (..., p, p)``.

    Up to :data:`_BRUTE_FORCE_PAIRS` pairs by enumeration; above, the nearest column of each
    row where those already form a permutation (the usual case: reciprocal pairs lie far
    apart), and :func:`scipy.optimize.linear_sum_assignment` (Jonker–Volgenant, ``O(p³)``)
    at the other frequencies.
    """
    p = cost.shape[-1]
    cost = np.where(np.isfinite(cost), cost, np.finfo(float).max / (4 * p))
    if p <= _BRUTE_FORCE_PAIRS:
        perms = np.array(list(permutations(range(p))))
        total = np.stack([cost[..., np.arange(p), perm].sum(axis=-1) for perm in perms],
                         axis=-1)
        return perms[np.argmin(total, axis=-1)]
    flat = cost.reshape((-1, p, p))
    best = np.argmin(flat, axis=-1)
    # Where each row's nearest columns form a permutation, that is the optimum: its total is
    # the sum of the row minima, a lower bound on every assignment.
    clear = np.all(np.sort(best, axis=-1) == np.arange(p), axis=-1)
    if not np.all(clear):
        from scipy.optimize import linear_sum_assignment  # 0.3 s to import: only when needed

        for k in np.flatnonzero(~clear):
            best[k] = linear_sum_assignment(flat[k])[1]
    return best.reshape(cost.shape[:-1])


def element_waves(omega: ArrayLike, beam: BeamParameters, warn: bool = True,
                  method: str = "auto") -> WaveDecomposition:
    """Waves of one beam element's transfer matrix ``T(ω)`` (eqs. 5–13, section 4).

    The state is balanced with ``D = diag(1, k, EI k³, EI k²)`` (``k`` the continuous
    wavenumber, :func:`wavenb.conventions.state_balance`) before the eigen-solve, so that
    all four components of an eigenvector are of comparable size.

    With ``method="auto"`` the split is made in closed form from the element's ``2 × 2``
    quadratic eigenproblem in ``σ = λ + 1/λ`` (eqs. 5–8, :mod:`wavenb.waves._element_split`)
    and the two reciprocal pairs are classified and ordered pair by pair; a frequency where
    that is not clear-cut, or where the closed form's backward error or condition number is
    above the limits of :func:`decompose`'s fast split, is split as :func:`decompose` does
    it.  The result is the same convention either way (order, ``y = 1``, flags).

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω > 0`` (the split has no static limit).
    beam : BeamParameters
        The element.
    warn : bool, optional
        Issue :class:`WaveConditioningWarning` where the split is ill-conditioned (default).
    method : {"auto", "eig"}, optional
        Eigen-solver, as in :func:`decompose`.

    Returns
    -------
    WaveDecomposition
        The waves of ``T(ω)``, over the shape of ``omega``.

    Raises
    ------
    ValueError
        If ``omega`` is empty, complex, not finite or not positive.

    Examples
    --------
    Below the first stop band ``λ1`` is the propagating wave (``|λ1| = 1`` without
    damping) and ``λ2`` the evanescent one; at low frequency both follow the continuous beam,
    ``λ1 ≈ e^{−jkl}`` and ``λ2 ≈ e^{−kl}``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> kl = beam.wavenumber(omega) * beam.length
    >>> print(np.round(np.abs(waves.lam1), 9), np.round(np.angle(waves.lam1), 4), np.round(-kl, 4))
    [1. 1.] [-0.259  -0.8188] [-0.259  -0.8189]
    >>> print(np.round(np.abs(waves.lam2), 4), np.round(np.exp(-kl), 4))
    [0.7719 0.441 ] [0.7719 0.4409]
    """
    return _element_waves(as_frequencies(omega), beam, warn, method)


def _element_waves(omega: NDArray[np.float64], beam: BeamParameters, warn: bool = True,
                   method: str = "auto") -> WaveDecomposition:
    """:func:`element_waves` for ``omega`` already validated by the caller."""
    if method == "auto":
        fast = _element_fast(omega, beam, warn)
        if fast is not None:
            return fast
    return _element_general(omega, beam, warn, method)


def _element_general(omega: NDArray[np.float64], beam: BeamParameters, warn: bool,
                     method: str) -> WaveDecomposition:
    """:func:`_element_waves` through :func:`_decompose` (any ``method``)."""
    # Where ω overflows the element in float64 the ValueError below says so; numpy's
    # RuntimeWarnings from the intermediate infinities would only be noise before it.
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        scale = state_balance(beam.wavenumber(omega), beam.EI)
        # the element's T (eqs. 3–4) is symplectic by construction (below 1e-15, measured):
        # no TᵀJT check; the reciprocal pairing is still checked by the split
        T = validated_transfer_matrix(omega, beam)
    finite = np.all(np.isfinite(T), axis=(-2, -1)) & np.all(np.isfinite(scale), axis=-1)
    if not np.all(finite):
        w_bad = np.ravel(np.broadcast_to(omega, finite.shape)[~finite])
        with np.errstate(over="ignore"):
            mu = w_bad[0] ** 2 * beam.rhoA * beam.length**4 / beam.EI
        raise ValueError(
            f"omega, beam: the element's transfer matrix is not finite in float64 at "
            f"f = {w_bad[0] / (2 * np.pi):.6g} Hz ({w_bad.size} frequencies; there "
            f"μ = ω² ρA l⁴/EI = {mu:.3g})")
    return _decompose(T, omega, scale, warn, method, _ELEMENT_MIRROR)


_LOG_MARGIN = 1e-9
"""Distance of ``|log|λ||`` from :data:`UNIT_TOLERANCE` within which the fast element path
leaves a frequency to :func:`_decompose` (the two splits' ``|λ|`` differ by ~1e-12)."""

_FLOW_MARGIN = 1e-3
"""Relative distance of the normalised power flow from :data:`POWER_TOLERANCE` within which
the fast element path leaves a frequency to :func:`_decompose`."""

_MODULUS_MARGIN = 1e-10
"""Smallest ``||λ1| − |λ2||`` the fast element path orders by itself (the general order rounds
the moduli to 12 decimals and breaks ties by the imaginary part)."""

_CROSS_MARGIN = 1e-8
"""Smallest cross-pair mismatch ``|λ1/λ2' − 1| + |λ2/λ1' − 1|`` the fast element path pairs
by itself; below it the assignment of :func:`_assign` decides."""


def _element_fast(omega: NDArray, beam: BeamParameters, warn: bool
                  ) -> WaveDecomposition | None:
    """:func:`_element_waves` by the closed-form element split (eqs. 5–8).

    Direction, order and pairing follow :func:`_decompose`, decided pair by pair: each
    reciprocal pair ``λ, 1/λ`` has one wave of each direction, the big root's by its modulus
    or, undamped, by its power flow (the partner ``P v`` carries the opposite power).  Every
    frequency where that is not clear-cut (``|log|λ||`` or the power flow near its
    tolerance, an undecided pair, near-equal moduli, near-coalescing pairs) or where the
    split's own checks fail (backward error above ``FAST_RESIDUAL_LIMIT``, condition above
    ``FAST_CONDITION_LIMIT``, not finite) is redone by :func:`_decompose`, whose result it
    then is.  ``None`` if the general path must handle the whole call (``T`` not finite).
    """
    shape = np.shape(omega)
    om = np.reshape(np.asarray(omega, dtype=float), -1)
    split = element_split(om, beam)
    if split is None:
        return None
    big, small, (theta, shear, moment), condition, backward = split
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        mod_big = np.abs(big)
        log_mod = np.log(mod_big)  # (2, n), ≥ 0 up to round-off
        undamped = np.abs(log_mod) <= UNIT_TOLERANCE
        clear = ((backward <= FAST_RESIDUAL_LIMIT) & (condition <= FAST_CONDITION_LIMIT)
                 & np.all(np.abs(np.abs(log_mod) - UNIT_TOLERANCE) > _LOG_MARGIN, axis=0)
                 & np.all(np.isfinite(theta + shear + moment), axis=0))
        big_right = log_mod < 0
        del log_mod
        if np.any(undamped):
            # power flow of the big root's wave (y = 1): ½ ω Im(V + M conj θ), against its
            # bound ½ ω (|V| + |M| |θ|); the partner P v carries the opposite power
            power = (moment * np.conj(theta)).imag
            power += shear.imag
            bound = np.abs(moment)
            bound *= np.abs(theta)
            bound += np.abs(shear)
            bound *= POWER_TOLERANCE * (1.0 + _FLOW_MARGIN)
            clear &= np.all(~undamped | (np.abs(power) > bound), axis=0)
            big_right = np.where(undamped, power > 0, big_right)
            del power, bound
        del undamped
        right = np.where(big_right, big, small)  # (2, n)
        left = np.where(big_right, small, big)
        del small
        mod = np.where(big_right, mod_big, 1.0 / mod_big)  # |right|, ≤ 1 up to round-off
        clear &= np.abs(mod[0] - mod[1]) > _MODULUS_MARGIN
        clear &= (np.abs(right[0] * left[1] - 1.0) + np.abs(right[1] * left[0] - 1.0)
                  > _CROSS_MARGIN)
    # λ1 is the right-going root of larger modulus; the right-going wave of a pair is the big
    # root's (sign +1) or its partner's P v (sign −1), the left-going one the other
    swap = mod[1] > mod[0]
    sign = np.where(big_right, 1.0, -1.0)
    del mod, big_right
    n = om.size
    eigenvalues = np.empty((n, 4), dtype=complex)
    Y = np.empty((n, 4, 4), dtype=complex)
    Y[:, 0, :] = 1.0
    first = [np.where(swap, x[1], x[0]) for x in (right, left, sign, theta, shear, moment)]
    second = [np.where(swap, x[0], x[1]) for x in (right, left, sign, theta, shear, moment)]
    for j, (r, lft, sg, th, v, mo) in enumerate((first, second)):
        eigenvalues[:, j] = r
        eigenvalues[:, j + 2] = lft
        sth, sv = sg * th, sg * v
        Y[:, 1, j], Y[:, 2, j], Y[:, 3, j] = sth, sv, mo
        Y[:, 1, j + 2], Y[:, 2, j + 2], Y[:, 3, j + 2] = -sth, -sv, mo
    undecided = np.zeros(n, dtype=bool)
    if not np.all(clear):
        redo = ~clear
        try:
            general = _element_general(om[redo], beam, False, "auto")
        except ValueError:  # raised again by the caller, with the indices of the whole call
            return None
        eigenvalues[redo] = general.eigenvalues
        Y[redo] = general.Y
        condition[redo] = general.condition
        undecided[redo] = general.undecided
    result = WaveDecomposition(eigenvalues=eigenvalues.reshape(shape + (4,)),
                               Y=Y.reshape(shape + (4, 4)), condition=condition.reshape(shape),
                               omega=np.asarray(omega, dtype=float),
                               undecided=undecided.reshape(shape))
    if warn:
        _warn_ill_conditioned(result, stacklevel=3)
    return result


_ELEMENT_MIRROR = np.array([1.0, -1.0, -1.0, 1.0])
"""Signs ``P`` with ``P T P = T⁻¹`` for the beam element: reversing the element (``x → l − x``)
flips the slope ``θ`` and the shear force ``V`` of ``[y, θ, V, M]`` and keeps ``y`` and ``M``
(and commutes with the diagonal balance)."""


def transition(E_tilde: ArrayLike, n: int) -> NDArray[np.complex128]:
    """``Ẽⁿ`` by repeated squaring, batched (eq. 15).  Never forms ``Ẽ⁻¹``.

    Parameters
    ----------
    E_tilde : array_like, shape (..., p, p)
        Real-Jordan propagation matrix of one cell (eq. 10).
    n : int
        Number of cells ``n ≥ 0``; ``n = 0`` gives the identity.

    Returns
    -------
    ndarray, shape (..., p, p)
        ``Ẽⁿ``, complex; bounded by ``|λ1|ⁿ ≤ 1``.

    Raises
    ------
    ValueError
        If ``n`` is not a non-negative integer.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> E = wn.element_waves(2 * np.pi * np.array([100.0, 1000.0]), beam).E_tilde
    >>> bool(np.allclose(wn.transition(E, 3), E @ E @ E, rtol=1e-12, atol=0))
    True
    >>> print(np.round(wn.transition(E, 0)[0].real, 6).tolist())
    [[1.0, 0.0], [0.0, 1.0]]
    """
    return np.linalg.matrix_power(np.asarray(E_tilde, dtype=complex),
                                  check_nonnegative_int("n", n))


def chain_relation(E_tilde: ArrayLike, n: int) -> NDArray[np.complex128]:
    """Causal relation across ``n`` identical cells, eq. (15).

    ``[b̃_{m+1}; ã_n] = diag(Ẽᴺ, Ẽᴺ) [b̃_n; ã_{m+1}]`` for a chain of ``N = m − n + 1`` cells
    (the argument ``n`` of this function is that ``N``): the waves leaving the chain are
    expressed through the waves entering it, with powers of ``Ẽ`` only (eq. 14 repeated).

    Parameters
    ----------
    E_tilde : array_like, shape (..., p, p)
        Real-Jordan propagation matrix of one cell (eq. 10).
    n : int
        Number of cells ``N ≥ 0``.

    Returns
    -------
    ndarray, shape (..., 2p, 2p)
        ``diag(Ẽᴺ, Ẽᴺ)``.

    Raises
    ------
    ValueError
        If ``n`` is not a non-negative integer.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> E = wn.element_waves(2 * np.pi * np.array([100.0, 1000.0]), beam).E_tilde
    >>> X = wn.waves.chain_relation(E, 5)
    >>> X.shape
    (2, 4, 4)
    >>> E5 = wn.transition(E, 5)
    >>> bool(np.array_equal(X[:, :2, :2], E5) and np.array_equal(X[:, 2:, 2:], E5))
    True
    >>> bool(np.all(X[:, :2, 2:] == 0))
    True
    """
    en = transition(E_tilde, n)
    p = en.shape[-1]
    out = np.zeros(en.shape[:-2] + (2 * p, 2 * p), dtype=complex)
    out[..., :p, :p] = en
    out[..., p:, p:] = en
    return out


