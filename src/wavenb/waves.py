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

from .continuous import time_averaged_power
from .element import (
    BeamParameters,
    as_frequencies,
    dimensionless_transfer_matrix,
    state_scaling,
    transfer_matrix,
)

__all__ = [
    "Q_TILDE",
    "Q_TILDE_INV",
    "UNIT_TOLERANCE",
    "CONDITION_WARNING",
    "FAST_CONDITION_LIMIT",
    "FAST_RESIDUAL_LIMIT",
    "POWER_TOLERANCE",
    "WaveConditioningWarning",
    "WaveDecomposition",
    "decompose",
    "element_waves",
    "real_jordan_propagation",
    "alpha_beta",
    "transition",
    "chain_relation",
    "pair_cosines",
    "stop_band_edges",
    "stop_bands",
    "fe_wavenumbers",
    "dispersion_error",
    "departure_frequency",
    "EigenvalueContinuation",
    "half_circle_path",
    "continue_eigenvalues",
]

Q_TILDE = np.array([[1.0, 1.0j], [1.0, -1.0j]])
"""``Q̃`` of eq. (11): ``b = Q̃ b̃`` for each pair of waves."""

Q_TILDE_INV = np.linalg.inv(Q_TILDE)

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


class WaveConditioningWarning(RuntimeWarning):
    """The wave decomposition is ill-conditioned (coalescing eigenvalues, stop-band edge)."""


@dataclass(frozen=True)
class WaveDecomposition:
    """Waves of a transfer matrix ``T`` at each frequency (eqs. 5–13).

    Attributes
    ----------
    eigenvalues : ndarray, shape (..., 2p)
        ``[λ1, …, λp, 1/λ1, …, 1/λp]`` as computed (the partners are the computed
        left-going eigenvalues, equal to ``1/λ`` to round-off).
    Y : ndarray, shape (..., 2p, 2p)
        Eigenvectors as columns in the same order, displacement component ``y`` equal to 1.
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
    def lam1(self) -> NDArray[np.complex128]:
        """``λ1``: right-going, larger modulus (propagating below the first stop band)."""
        return self.eigenvalues[..., 0]

    @property
    def lam2(self) -> NDArray[np.complex128]:
        """``λ2``: right-going, smaller modulus (evanescent)."""
        return self.eigenvalues[..., 1]

    @property
    def E(self) -> NDArray[np.complex128]:
        """``E = diag(λ1, …, λp)`` of eq. (8), shape ``(..., p, p)``."""
        lam = self.right_eigenvalues
        return lam[..., :, None] * np.eye(self.p)

    @property
    def Q(self) -> NDArray[np.complex128]:
        """``Q = diag(Q̃, Q̃, …)`` of eq. (12), shape ``(2p, 2p)``."""
        return np.kron(np.eye(self.p), Q_TILDE)

    @property
    def Y_tilde(self) -> NDArray[np.complex128]:
        """``Ỹ = Y Q`` of eq. (13): ``[q; f] = Ỹ [b̃; ã]``."""
        return self.Y @ self.Q

    @property
    def E_tilde(self) -> NDArray[np.complex128]:
        """``Ẽ = Q̃⁻¹ E Q̃`` of eq. (10): blocks ``[[α, −β], [β, α]]``."""
        return real_jordan_propagation(self.right_eigenvalues)

    @property
    def alpha(self) -> NDArray[np.complex128]:
        """``α = (λ1 + λ2)/2`` (eq. 11)."""
        return alpha_beta(self.lam1, self.lam2)[0]

    @property
    def beta(self) -> NDArray[np.complex128]:
        """``β = (λ1 − λ2)/(2j)`` (eq. 11)."""
        return alpha_beta(self.lam1, self.lam2)[1]

    @property
    def ill_conditioned(self) -> NDArray[np.bool_]:
        """Frequencies where ``condition`` exceeds :data:`CONDITION_WARNING` or the split of a
        coalescing undamped pair was undecided."""
        flag = self.condition > CONDITION_WARNING
        return flag if self.undecided is None else flag | self.undecided

    def to_waves(self, state: ArrayLike, real_jordan: bool = True) -> NDArray[np.complex128]:
        """Wave vector ``w̃ = Ỹ⁻¹ [q; f]`` (or ``w = Y⁻¹ [q; f]``), state shape ``(..., 2p)``."""
        basis = self.Y_tilde if real_jordan else self.Y
        return np.linalg.solve(basis, np.asarray(state, dtype=complex)[..., None])[..., 0]

    def to_state(self, waves: ArrayLike, real_jordan: bool = True) -> NDArray[np.complex128]:
        """State ``[q; f] = Ỹ w̃`` (or ``Y w``), wave vector shape ``(..., 2p)``."""
        basis = self.Y_tilde if real_jordan else self.Y
        return (basis @ np.asarray(waves, dtype=complex)[..., None])[..., 0]


def alpha_beta(lam1: ArrayLike, lam2: ArrayLike) -> tuple[NDArray, NDArray]:
    """``α = (λ1 + λ2)/2`` and ``β = (λ1 − λ2)/(2j)``, so that ``λ1,2 = α ± jβ`` (eq. 11)."""
    lam1, lam2 = np.asarray(lam1), np.asarray(lam2)
    return (lam1 + lam2) / 2, (lam1 - lam2) / 2j


def real_jordan_propagation(right_eigenvalues: ArrayLike) -> NDArray[np.complex128]:
    """``Ẽ = Q̃⁻¹ diag(λ1, λ2) Q̃ = [[α, −β], [β, α]]`` per pair (eq. 10), shape ``(..., p, p)``."""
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


# ----------------------------------------------------------------------------------------------
# Fast eigen-split of a 4 × 4 symplectic transfer matrix (p = 2)
# ----------------------------------------------------------------------------------------------

FAST_RESIDUAL_LIMIT = 1e-14
"""Largest backward error ``‖T v − λ v‖ / (‖T‖_F ‖v‖)`` (balanced coordinates, any column)
accepted from the closed-form split of a ``4 × 4`` ``T``; frequencies above it are redone
with ``numpy.linalg.eig``."""

FAST_CONDITION_LIMIT = 1e3
"""Eigenvector condition number above which a frequency is redone with ``numpy.linalg.eig``
(and its condition number with the SVD): near a coalescing pair the split is sensitive, and
there the results stay exactly those of LAPACK.  It lies well below
:data:`CONDITION_WARNING`, so a frequency flagged for its condition number is always
LAPACK's."""

_PAIRS = ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))


def _minors(m: list) -> tuple[dict, dict]:
    """2 × 2 minors of rows (0, 1) and of rows (2, 3) of a 4 × 4 ``m`` (nested lists)."""
    top = {(a, b): m[0][a] * m[1][b] - m[0][b] * m[1][a] for a, b in _PAIRS}
    bot = {(a, b): m[2][a] * m[3][b] - m[2][b] * m[3][a] for a, b in _PAIRS}
    return top, bot


def _det_from_minors(top: dict, bot: dict) -> NDArray:
    """Laplace expansion of a 4 × 4 determinant along rows (0, 1)."""
    return (top[0, 1] * bot[2, 3] - top[0, 2] * bot[1, 3] + top[0, 3] * bot[1, 2]
            + top[1, 2] * bot[0, 3] - top[1, 3] * bot[0, 2] + top[2, 3] * bot[0, 1])


def _cofactor(m: list, top: dict, bot: dict, row: int, col: int,
              out: NDArray | None = None) -> NDArray:
    """Cofactor ``(−1)^{row+col} det(m without row, col)`` from the 2 × 2 minors."""
    c0, c1, c2 = (c for c in range(4) if c != col)
    if row < 2:  # remaining rows (1 − row, 2, 3): expand along the first
        r, minor = m[1 - row], bot
    else:  # remaining rows (0, 1, 5 − row): expand along the last
        r, minor = m[5 - row], top
    # det3 = r0 M12 − r1 M02 + r2 M01 (M the complementary minors), times the cofactor sign
    out = np.multiply(r[c0], minor[c1, c2], out=out)
    if (row + col) % 2 == 0:
        out -= r[c1] * minor[c0, c2]
        out += r[c2] * minor[c0, c1]
    else:
        np.negative(out, out=out)
        out += r[c1] * minor[c0, c2]
        out -= r[c2] * minor[c0, c1]
    return out


def _shifted(a: list, lam: NDArray) -> list:
    """``a − λ I`` as nested lists (``a[i][j]`` and ``λ`` of the same shape)."""
    return [[a[i][j] - lam if i == j else a[i][j] for j in range(4)] for i in range(4)]


def _newton_step(a: list, lam: NDArray) -> tuple[NDArray, list]:
    """One Newton step on ``det(T − λI)``: ``λ + det / tr adj`` (``d det / dλ = −tr adj``).

    Also returns the diagonal of ``adj(T − λI)`` at the old ``λ``.
    """
    m = _shifted(a, lam)
    top, bot = _minors(m)
    det = _det_from_minors(top, bot)
    diag = [_cofactor(m, top, bot, i, i) for i in range(4)]
    with np.errstate(divide="ignore", invalid="ignore"):
        new = lam + det / (diag[0] + diag[1] + diag[2] + diag[3])
    return np.where(np.isfinite(new), new, lam), diag


def _adjugate_column(m: list, col: NDArray) -> list:
    """Column ``col`` (per element) of ``adj(m)`` up to its sign ``(−1)^col``.

    Column ``j`` of the adjugate holds the cofactors of row ``j``: the ``3 × 3`` minors of
    the other three rows, i.e. their generalised cross product.
    """
    top, bot = _minors(m)
    row = [np.choose(col, [m[1][c], m[0][c], m[3][c], m[2][c]]) for c in range(4)]
    low = col < 2
    minor = {key: np.where(low, bot[key], top[key]) for key in _PAIRS}
    out = []
    for i in range(4):
        c0, c1, c2 = (c for c in range(4) if c != i)
        det3 = row[c0] * minor[c1, c2] - row[c1] * minor[c0, c2] + row[c2] * minor[c0, c1]
        out.append(det3 if i % 2 == 0 else -det3)
    return out


def _palindromic_roots(a: list) -> NDArray:
    """Roots of ``λ⁴ − c₁λ³ + c₂λ² − c₁λ + 1`` (the characteristic polynomial of a
    symplectic ``4 × 4``), shape ``(4, n)``: via ``σ = λ + 1/λ``, ``σ² − c₁σ + c₂ − 2 = 0``
    and ``λ² − σλ + 1 = 0``, each quadratic solved without cancellation (the root of larger
    modulus by the sign-matched formula, the other from the product of the roots)."""
    c1 = a[0][0] + a[1][1] + a[2][2] + a[3][3]
    c2 = sum(a[i][i] * a[j][j] - a[i][j] * a[j][i] for i, j in _PAIRS)

    def big_root(b: NDArray, c: NDArray) -> NDArray:  # of x² − b x + c, larger modulus
        root = np.sqrt(b * b - 4.0 * c)
        sign = np.where(np.real(np.conj(b) * root) >= 0, 1.0, -1.0)
        return (b + sign * root) / 2.0

    with np.errstate(divide="ignore", invalid="ignore"):
        sigma_a = big_root(c1, c2 - 2.0)
        sigma_b = np.where(sigma_a != 0, (c2 - 2.0) / sigma_a, 0.0)
        lam = []
        for sigma in (sigma_a, sigma_b):
            big = big_root(sigma, np.ones_like(sigma))
            lam += [big, 1.0 / big]
    return np.stack(lam)


def _laguerre_extreme(e2: NDArray, e3: NDArray, e4: NDArray, start: NDArray,
                      iterations: int = 12) -> NDArray:
    """Root of the real-rooted ``x⁴ + e₂x² − e₃x + e₄`` nearest to ``start`` (outside the
    roots) by Laguerre's method, which converges monotonically there."""
    x = start
    for _ in range(iterations):
        p = ((x * x + e2) * x - e3) * x + e4
        dp = (4.0 * x * x + 2.0 * e2) * x - e3
        ddp = 12.0 * x * x + 2.0 * e2
        disc = np.sqrt(np.maximum(9.0 * dp * dp - 12.0 * p * ddp, 0.0))
        den = dp + np.copysign(disc, dp)
        step = np.where(den != 0, 4.0 * p / np.where(den != 0, den, 1.0), 0.0)
        x = x - step
        if np.all(np.abs(step) <= 1e-16 * (1.0 + np.abs(x))):
            break
    return x


def _condition_unit_columns(v: list) -> NDArray:
    """2-norm condition number of ``4 × 4`` matrices with unit columns (``v[i][j]`` row i,
    column j, shape ``(n,)``), from the extreme eigenvalues ``1 + η`` of the Gram matrix
    ``VᴴV = I + H``: ``η_max`` and ``η_min`` are the extreme roots of the characteristic
    polynomial of the zero-diagonal Hermitian ``H`` (so no cancellation against 1), found by
    Laguerre's method from ``±‖H‖_F``.  Relative accuracy about ``u·cond²``."""
    h = {(i, j): sum(np.conj(v[k][i]) * v[k][j] for k in range(4)) for i, j in _PAIRS}
    zero = np.zeros_like(h[0, 1])
    hm = [[zero if i == j else (h[i, j] if i < j else np.conj(h[j, i])) for j in range(4)]
          for i in range(4)]
    e2 = -sum(np.abs(x) ** 2 for x in h.values())
    e3 = 2.0 * sum(np.real(h[i, j] * h[j, k] * np.conj(h[i, k]))
                   for i, j, k in ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)))
    e4 = np.real(_det_from_minors(*_minors(hm)))
    bound = np.sqrt(-2.0 * e2) * (1.0 + 1e-12)
    eta_max = _laguerre_extreme(e2, e3, e4, bound)
    eta_min = _laguerre_extreme(e2, e3, e4, -bound)
    with np.errstate(divide="ignore", invalid="ignore"):
        cond = np.sqrt((1.0 + eta_max) / (1.0 + eta_min))
    return np.where((1.0 + eta_min) > 0, cond, np.inf)


def _symplectic4_split(t_bal: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Eigen-split of ``(n, 4, 4)`` symplectic matrices without ``numpy.linalg.eig``.

    Eigenvalues from the palindromic characteristic polynomial, polished by one Newton step
    on ``det(T − λI)``; each eigenvector is a column of ``adj(T − λI)`` (rank one at a simple
    eigenvalue; the column of its largest diagonal entry), normalised to unit 2-norm.  No
    symplecticity is assumed beyond the starting values: the caller checks the backward
    error.  Returns ``λ`` ``(n, 4)``,
    the eigenvector matrices ``(n, 4, 4)``, their 2-norm condition numbers ``(n,)`` and the
    per-frequency backward error ``max_i ‖T v_i − λ_i v_i‖ / ‖T‖_F`` ``(n,)``.
    """
    n = t_bal.shape[0]
    # Entries as contiguous (4 n,) arrays, the frequency block repeated once per eigenvalue, so
    # that the four eigenvalues are handled in one pass (index k n + f: eigenvalue k, freq f).
    tc = np.empty((4, 4, 4 * n), dtype=complex)
    tc[:, :, :n] = np.moveaxis(t_bal, 0, -1)
    for k in range(1, 4):
        tc[:, :, k * n:(k + 1) * n] = tc[:, :, :n]
    a = [[tc[i, j] for j in range(4)] for i in range(4)]
    lam = _palindromic_roots([[x[:n] for x in row] for row in a]).reshape(-1)
    lam, diag = _newton_step(a, lam)
    # adj(T − λI) = c v wᵀ (rank one): take the column j with the largest |adj_jj| = |c v_j w_j|;
    # its norm is at least 1/(4 κ_λ) of the largest column's (κ_λ the eigenvalue condition).
    best = np.argmax(np.stack([d.real**2 + d.imag**2 for d in diag]), axis=0)
    vec = np.stack(_adjugate_column(_shifted(a, lam), best))  # (4 components, 4 n)
    size = np.sqrt(np.einsum("ik,ik->k", vec.real, vec.real)
                   + np.einsum("ik,ik->k", vec.imag, vec.imag))
    with np.errstate(divide="ignore", invalid="ignore"):
        vec = vec / size
    residual = np.zeros(lam.shape)
    for i in range(4):
        r = sum(a[i][j] * vec[j] for j in range(4)) - lam * vec[i]
        residual += r.real**2 + r.imag**2
    tn = t_bal.reshape(n, 16)
    scale = np.sqrt(np.einsum("ij,ij->i", tn.real, tn.real) + np.einsum("ij,ij->i", tn.imag,
                                                                        tn.imag))
    backward = np.sqrt(residual.reshape(4, n).max(axis=0)) / scale
    backward = np.where(np.isfinite(backward), backward, np.inf)
    vec = vec.reshape(4, 4, n)  # (component, eigenvalue, frequency)
    condition = _condition_unit_columns([[vec[i, k] for k in range(4)] for i in range(4)])
    return lam.reshape(4, n).T.copy(), np.moveaxis(vec, -1, 0).copy(), condition, backward


def _eigen_split(t_bal: NDArray, method: str) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Eigenvalues, unit-norm eigenvectors and eigenvector condition numbers of ``t_bal``.

    ``method="auto"`` uses :func:`_symplectic4_split` for ``4 × 4`` matrices and redoes with
    ``numpy.linalg.eig`` (condition by the SVD) every frequency whose backward error exceeds
    :data:`FAST_RESIDUAL_LIMIT` or whose condition number exceeds
    :data:`FAST_CONDITION_LIMIT`; ``method="eig"`` (and any ``p ≠ 2``) uses LAPACK throughout.
    The fourth output is ``True`` where the closed-form split was kept.
    """
    batch = t_bal.shape[:-2]
    if method == "eig" or t_bal.shape[-1] != 4:
        lam, vec = np.linalg.eig(t_bal)
        return lam, vec, np.linalg.cond(vec), np.zeros(batch, dtype=bool)
    flat = t_bal.reshape((-1, 4, 4))
    lam, vec, condition, backward = _symplectic4_split(flat)
    kept = (backward <= FAST_RESIDUAL_LIMIT) & (condition <= FAST_CONDITION_LIMIT)
    if not np.all(kept):
        redo = ~kept
        lam[redo], vec[redo] = np.linalg.eig(flat[redo])
        condition[redo] = np.linalg.cond(vec[redo])
    return (lam.reshape(batch + (4,)), vec.reshape(batch + (4, 4)), condition.reshape(batch),
            kept.reshape(batch))


def _balance(T: NDArray, scale: ArrayLike | None) -> NDArray:
    if scale is None:
        return np.ones(T.shape[:-1])
    return np.broadcast_to(np.asarray(scale, dtype=float), T.shape[:-1])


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
    """
    T = np.asarray(T, dtype=complex)
    if T.ndim < 2 or T.shape[-1] != T.shape[-2] or T.shape[-1] % 2:
        raise ValueError(f"T must have shape (..., 2p, 2p), got {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError("T must be finite")
    if method not in ("auto", "eig"):
        raise ValueError(f"method must be 'auto' or 'eig', got {method!r}")
    p = T.shape[-1] // 2
    d = _balance(T, scale)
    t_bal = T * d[..., None, :] / d[..., :, None]
    lam, vec_bal, condition, _ = _eigen_split(t_bal, method)
    vec = vec_bal * d[..., :, None]

    # Direction of each wave: modulus where it is decisive, power flow where |λ| ≈ 1.
    log_mod = np.log(np.abs(lam))
    undamped = np.abs(log_mod) <= UNIT_TOLERANCE
    decided = ~undamped
    right = log_mod < 0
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
    n_right = (right & decided).sum(axis=-1)
    n_left = (~right & decided).sum(axis=-1)
    if np.any(n_right > p) or np.any(n_left > p):
        bad = np.flatnonzero(((n_right > p) | (n_left > p)).ravel())
        raise ValueError(f"could not split the waves into {p} right- and {p} left-going ones "
                         f"at {bad.size} frequencies (first index {bad[0]})")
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
    left_idx = np.argsort(right, axis=-1, kind="stable")[..., :p]
    lam_l = np.take_along_axis(lam, left_idx, axis=-1)
    mismatch = np.abs(lam_r[..., :, None] * lam_l[..., None, :] - 1.0)
    partner = _assign(mismatch)
    order_left = np.take_along_axis(left_idx, partner, axis=-1)
    order = np.concatenate([order_right, order_left], axis=-1)

    eigenvalues = np.take_along_axis(lam, order, axis=-1)
    Y = np.take_along_axis(vec, order[..., None, :], axis=-1)
    Y = Y / Y[..., :1, :]

    result = WaveDecomposition(eigenvalues=eigenvalues, Y=Y, condition=condition,
                               omega=None if omega is None else np.asarray(omega, dtype=float),
                               undecided=undecided_any)
    flagged = result.ill_conditioned | undecided_any
    if warn and np.any(flagged):
        where = np.flatnonzero(flagged.ravel())
        msg = (f"wave decomposition ill-conditioned (eigenvector condition > "
               f"{CONDITION_WARNING:.0e}, or an undamped pair without measurable power flow: "
               f"a reciprocal pair λ, 1/λ coalesces, as at a stop-band edge) at ")
        if omega is not None:
            om = np.broadcast_to(result.omega, result.condition.shape).ravel()
            f_hz = om[where] / (2 * np.pi)
            msg += "f = " + ", ".join(f"{f:.6g}" for f in f_hz[:5]) + " Hz"
        else:
            msg += f"indices {where[:5].tolist()}"
        warnings.warn(msg, WaveConditioningWarning, stacklevel=2)
    return result


def _assign(mismatch: NDArray) -> NDArray:
    """Best one-to-one assignment (rows → columns) minimising the total mismatch, p ≤ 3."""
    p = mismatch.shape[-1]
    perms = np.array(list(permutations(range(p))))
    cost = np.stack([mismatch[..., np.arange(p), perm].sum(axis=-1) for perm in perms], axis=-1)
    best = np.argmin(cost, axis=-1)
    return perms[best]


def element_waves(omega: ArrayLike, beam: BeamParameters, warn: bool = True,
                  method: str = "auto") -> WaveDecomposition:
    """Waves of one beam element's transfer matrix ``T(ω)`` (eqs. 5–13, section 4).

    The state is balanced with ``D = diag(1, k, EI k³, EI k²)`` (``k`` the continuous
    wavenumber) before the eigen-solve, so that all four components of an eigenvector are of
    comparable size.  ``method`` selects the eigen-solver as in :func:`decompose`.
    """
    omega = as_frequencies(omega)
    k = beam.wavenumber(omega)
    scale = np.stack([np.ones_like(k), k, beam.EI * k**3, beam.EI * k**2], axis=-1)
    return decompose(transfer_matrix(omega, beam), omega=omega, scale=scale, warn=warn,
                     method=method)


def transition(E_tilde: ArrayLike, n: int) -> NDArray[np.complex128]:
    """``Ẽⁿ`` by repeated squaring, batched (eq. 15); ``n ≥ 0``.  Never forms ``Ẽ⁻¹``."""
    if int(n) != n or n < 0:
        raise ValueError(f"number of cells must be a non-negative integer, got {n!r}")
    return np.linalg.matrix_power(np.asarray(E_tilde, dtype=complex), int(n))


def chain_relation(E_tilde: ArrayLike, n: int) -> NDArray[np.complex128]:
    """Causal relation across ``n`` identical cells, eq. (15).

    Returns the ``(..., 2p, 2p)`` matrix ``diag(Ẽⁿ, Ẽⁿ)`` with
    ``[b̃_{m+1}; ã_n] = diag(Ẽⁿ, Ẽⁿ) [b̃_n; ã_{m+1}]`` for ``n = m − n + 1`` cells: the waves
    leaving the chain are expressed through the waves entering it.
    """
    en = transition(E_tilde, n)
    p = en.shape[-1]
    out = np.zeros(en.shape[:-2] + (2 * p, 2 * p), dtype=complex)
    out[..., :p, :p] = en
    out[..., p:, p:] = en
    return out


# ----------------------------------------------------------------------------------------------
# Dispersion of one element: pair invariants, stop bands, departure from the continuous beam
# ----------------------------------------------------------------------------------------------


def pair_cosines(T: ArrayLike) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """``c = (λ + 1/λ)/2`` of the two reciprocal pairs of a ``4 × 4`` symplectic ``T``.

    ``det T = 1`` and the reciprocal pairing make the characteristic polynomial palindromic,
    ``λ⁴ − t₁λ³ + t₂λ² − t₁λ + 1`` with ``t₁ = tr T`` and ``t₂ = ½(t₁² − tr T²)``; dividing by
    ``λ²`` gives ``4c² − 2t₁c + t₂ − 2 = 0`` (eq. 8: each pair ``λ, 1/λ`` is one root ``c``).
    A pair propagates without decay iff its ``c`` is real with ``|c| ≤ 1`` (``c = cos kl``);
    it coalesces (``λ = 1/λ = ±1``, a stop-band edge) iff ``c = ±1``.

    Returns
    -------
    c_large, c_small : ndarray, shape (...)
        The root of larger and of smaller modulus (the evanescent and, below the first stop
        band, the propagating pair).
    """
    T = np.asarray(T, dtype=complex)
    if T.shape[-2:] != (4, 4):
        raise ValueError(f"pair_cosines needs 4 × 4 transfer matrices, got {T.shape}")
    t1 = np.trace(T, axis1=-2, axis2=-1)
    t2 = 0.5 * (t1**2 - np.trace(T @ T, axis1=-2, axis2=-1))
    root = np.sqrt(t1**2 - 4.0 * t2 + 8.0)
    sign = np.where(np.real(np.conj(t1) * root) >= 0, 1.0, -1.0)
    c_large = (t1 + sign * root) / 4.0
    c_small = (t2 - 2.0) / (4.0 * c_large)  # Vieta: c_large c_small = (t₂ − 2)/4
    return c_large, c_small


def _undamped_mu(omega: NDArray, beam: BeamParameters) -> NDArray:
    return omega**2 * beam.rhoA * beam.length**4 / beam.EI


def _omega_of_mu(mu: ArrayLike, beam: BeamParameters) -> NDArray:
    return np.sqrt(np.asarray(mu, dtype=float) * beam.EI / (beam.rhoA * beam.length**4))


def _edge_function(mu: float, sign: float) -> float:
    """``det(T̂(μ) − sign·I)`` of the undamped element (real for real ``μ``)."""
    t_hat = dimensionless_transfer_matrix(np.array(mu, dtype=complex))
    return float(np.real(np.linalg.det(t_hat - sign * np.eye(4))))


def stop_band_edges(beam: BeamParameters, f_max: float = 1e4, f_min: float = 1e-2,
                    points: int = 400) -> NDArray[np.float64]:
    """Frequencies (Hz) in ``(f_min, f_max)`` where an undamped reciprocal pair coalesces.

    The edges are the roots of ``det(T − I) = 0`` (``λ = 1``) and ``det(T + I) = 0``
    (``λ = −1``), i.e. of ``c = ±1`` in :func:`pair_cosines`; ``det`` is similarity
    invariant, so the dimensionless ``T̂(μ)`` with ``ε = 0`` is used, bracketed on a
    logarithmic grid and refined with Brent's method to full precision.  (A complex band,
    where the two ``c`` coalesce, does not occur for the Hermite element; :func:`stop_bands`
    checks the discriminant.)  ``μ = ω² ρA l⁴ / EI`` at the edges is the same for every
    Hermite element.  ``ω → 0`` is excluded: there all four eigenvalues tend to 1.
    """
    from scipy.optimize import brentq

    if not (0 < f_min < f_max) or not np.isfinite(f_max):
        raise ValueError(f"need 0 < f_min < f_max < inf, got f_min={f_min!r}, f_max={f_max!r}")
    mu = _undamped_mu(2 * np.pi * np.geomspace(f_min, f_max, int(points)), beam)
    t_hat = dimensionless_transfer_matrix(mu.astype(complex))
    edges = []
    for sign in (1.0, -1.0):
        d = np.real(np.linalg.det(t_hat - sign * np.eye(4)))
        for i in np.flatnonzero(np.sign(d[1:]) * np.sign(d[:-1]) < 0):
            root = brentq(_edge_function, mu[i], mu[i + 1], args=(sign,),
                          xtol=1e-13 * mu[i], rtol=4 * np.finfo(float).eps, maxiter=200)
            edges.append(root)
    return np.sort(_omega_of_mu(np.array(edges, dtype=float), beam) / (2 * np.pi))


def stop_bands(beam: BeamParameters, f_max: float = 1e4, f_min: float = 1e-2
               ) -> list[tuple[float, float]]:
    """Stop bands (Hz) of the undamped element inside ``[f_min, f_max]``.

    Between consecutive :func:`stop_band_edges` the band type is constant; a band is a stop
    band when no pair has a real ``c`` with ``|c| ≤ 1`` (no undamped propagating wave).  A band
    reaching ``f_max`` is returned with upper limit ``f_max``.
    """
    edges = stop_band_edges(beam, f_max=f_max, f_min=f_min)
    limits = np.concatenate([[f_min], edges, [f_max]])
    mids = np.sqrt(limits[1:] * limits[:-1])
    c1, c2 = pair_cosines(dimensionless_transfer_matrix(
        _undamped_mu(2 * np.pi * mids, beam).astype(complex)))
    disc_ok = (np.abs(c1.imag) < 1e-9) & (np.abs(c2.imag) < 1e-9)
    if not np.all(disc_ok):
        raise ValueError("complex band (coalescing pair cosines) found; not handled")
    propagating = (np.abs(c1.real) <= 1) | (np.abs(c2.real) <= 1)
    bands = zip(limits[:-1], limits[1:], propagating, strict=True)
    return [(float(lo), float(hi)) for lo, hi, prop in bands if not prop]


def fe_wavenumbers(omega: ArrayLike, beam: BeamParameters
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Wavenumbers (1/m) of the undamped element's propagating and evanescent waves.

    ``k_p l = arccos c_small`` and ``k_e l = arccosh c_large`` (:func:`pair_cosines`), so that
    ``λ1 = e^{−j k_p l}`` and ``λ2 = e^{−k_e l}``; the continuous beam has ``k_p = k_e = k``.
    Defined in the first pass band only (below the first stop-band edge, ``k_p l < π``).

    Raises
    ------
    ValueError
        For frequencies at or above the first stop-band edge, or ``ω ≤ 0``.
    """
    omega = as_frequencies(omega)
    c_large, c_small = pair_cosines(
        dimensionless_transfer_matrix(_undamped_mu(omega, beam).astype(complex)))
    c_small, c_large = c_small.real, c_large.real
    if np.any(c_small <= -1.0) or np.any(c_small > 1.0) or np.any(c_large < 1.0):
        raise ValueError("fe_wavenumbers is defined in the first pass band only "
                         "(below the first stop-band edge)")
    return np.arccos(c_small) / beam.length, np.arccosh(c_large) / beam.length


def dispersion_error(omega: ArrayLike, beam: BeamParameters
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Relative wavenumber errors ``k_p/k − 1`` and ``k_e/k − 1`` of the element (first band).

    ``k_p/k − 1`` is also the relative phase error of ``λ1`` against the continuous
    ``e^{−jkl}``.  For the Hermite cubic element both are ``O((kl)⁴)``.
    """
    omega = as_frequencies(omega)
    k = beam.wavenumber(omega)
    k_p, k_e = fe_wavenumbers(omega, beam)
    return k_p / k - 1.0, k_e / k - 1.0


def departure_frequency(beam: BeamParameters, tolerance: float = 0.01,
                        wave: str = "either", points: int = 400) -> float:
    """Lowest frequency (Hz) where the element stops resembling the continuous beam.

    Criterion: the relative wavenumber error of :func:`dispersion_error` first reaches
    ``tolerance`` — for ``wave="propagating"`` the phase of ``λ1`` against ``e^{−jkl}``, for
    ``"evanescent"`` ``log λ2`` against ``−kl``, for ``"either"`` the larger of the two.  The
    first crossing is bracketed on a logarithmic grid below the first stop-band edge and
    refined by Brent's method.

    Raises
    ------
    ValueError
        If the error stays below ``tolerance`` in the whole first pass band.
    """
    from scipy.optimize import brentq

    if not (0 < tolerance < 1):
        raise ValueError(f"tolerance must lie in (0, 1), got {tolerance!r}")
    if wave not in ("either", "propagating", "evanescent"):
        raise ValueError(f"wave must be 'either', 'propagating' or 'evanescent', got {wave!r}")
    edge = stop_band_edges(beam)
    f_hi = edge[0] * (1 - 1e-9) if edge.size else 1e4
    f_lo = float(_omega_of_mu(1e-4, beam)) / (2 * np.pi)

    def excess(f_hz: ArrayLike) -> NDArray:
        e_p, e_e = dispersion_error(2 * np.pi * np.asarray(f_hz, dtype=float), beam)
        err = {"propagating": np.abs(e_p), "evanescent": np.abs(e_e),
               "either": np.maximum(np.abs(e_p), np.abs(e_e))}[wave]
        return err - tolerance

    grid = np.geomspace(f_lo, f_hi, int(points))
    above = np.flatnonzero(excess(grid) >= 0)
    if above.size == 0:
        raise ValueError(f"the {wave} wavenumber error stays below {tolerance} "
                         "in the first pass band")
    i = above[0]
    return float(brentq(lambda f: float(excess(np.array([f]))[0]), grid[i - 1], grid[i],
                        xtol=1e-12, rtol=1e-13))


# ----------------------------------------------------------------------------------------------
# Analytic continuation of the eigenvalues off the imaginary axis (eq. 9)
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class EigenvalueContinuation:
    """Eigenvalues and eigenvectors of ``T(s)`` followed continuously along paths in ``s``.

    Attributes
    ----------
    s : ndarray, shape (..., m)
        The path(s); the path parameter is the last axis.
    eigenvalues : ndarray, shape (..., m, 4)
        ``[λ1, λ2, λ3, λ4]`` along each path, labelled at the start ``s = jω`` as
        :func:`decompose` labels them (``λ3 = 1/λ1``, ``λ4 = 1/λ2``).
    Y : ndarray, shape (..., m, 4, 4)
        Eigenvectors in the same order, displacement component 1.
    """

    s: NDArray[np.complex128]
    eigenvalues: NDArray[np.complex128]
    Y: NDArray[np.complex128]

    @property
    def lam1(self) -> NDArray[np.complex128]:
        """Continuation of ``λ1``."""
        return self.eigenvalues[..., 0]

    @property
    def lam2(self) -> NDArray[np.complex128]:
        """Continuation of ``λ2``."""
        return self.eigenvalues[..., 1]

    @property
    def alpha(self) -> NDArray[np.complex128]:
        """Continuation of ``α = (λ1 + λ2)/2``."""
        return alpha_beta(self.lam1, self.lam2)[0]

    @property
    def beta(self) -> NDArray[np.complex128]:
        """Continuation of ``β = (λ1 − λ2)/(2j)``."""
        return alpha_beta(self.lam1, self.lam2)[1]

    @property
    def Y_tilde(self) -> NDArray[np.complex128]:
        """Continuation of ``Ỹ = Y diag(Q̃, Q̃)`` (eq. 13)."""
        return self.Y @ np.kron(np.eye(2), Q_TILDE)


def half_circle_path(omega: ArrayLike, points: int = 401) -> NDArray[np.complex128]:
    """``s = ω e^{jφ}``, ``φ`` from ``π/2`` to ``−π/2``: from ``jω`` to ``−jω`` through the
    right half plane at constant ``|s| = ω``; shape ``(*omega.shape, points)``."""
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

    Raises
    ------
    ValueError
        If ``beam.eps ≠ 0``, a path does not start at ``jω`` (``ω > 0``), or a step is too
        coarse for an unambiguous assignment (use more points).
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
