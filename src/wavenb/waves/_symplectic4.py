"""Closed-form eigen-split of 4 × 4 symplectic transfer matrices (private to :mod:`wavenb.waves`).

The split uses the structure eq. (8) relies on: the characteristic polynomial of a symplectic
``T`` is palindromic, so its roots come from two quadratics; one Newton step polishes them and
the eigenvectors are columns of ``adj(T − λI)``.  Frequencies where the backward error or the
eigenvector condition is too large are redone with LAPACK.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["FAST_CONDITION_LIMIT", "FAST_RESIDUAL_LIMIT", "eigen_split"]


FAST_RESIDUAL_LIMIT = 1e-14
"""Largest backward error ``‖T v − λ v‖ / (‖T‖_F ‖v‖)`` (balanced coordinates, any column)
accepted from the closed-form split of a ``4 × 4`` ``T``; frequencies above it are redone
with ``numpy.linalg.eig``."""

FAST_CONDITION_LIMIT = 1e3
"""Eigenvector condition number above which a frequency is redone with ``numpy.linalg.eig``
(and its condition number with the SVD): near a coalescing pair the split is sensitive, and
there the results stay exactly those of LAPACK.  It lies well below
:data:`wavenb.waves.CONDITION_WARNING`, so a frequency flagged for its condition number is always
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
    """``a − λ I`` as nested lists (``a[i][j]`` and ``λ`` of broadcastable shapes)."""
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
    # both extremes in one pass (the iteration is entry by entry)
    eta = _laguerre_extreme(*(np.concatenate([x, x]) for x in (e2, e3, e4)),
                            np.concatenate([bound, -bound]))
    eta_max, eta_min = eta[:bound.size], eta[bound.size:]
    with np.errstate(divide="ignore", invalid="ignore"):
        cond = np.sqrt((1.0 + eta_max) / (1.0 + eta_min))
    return np.where((1.0 + eta_min) > 0, cond, np.inf)


def _symplectic4_split(t_bal: NDArray, mirror: NDArray | None = None
                       ) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Eigen-split of ``(n, 4, 4)`` symplectic matrices without ``numpy.linalg.eig``.

    Eigenvalues from the palindromic characteristic polynomial, polished by one Newton step
    on ``det(T − λI)``; each eigenvector is a column of ``adj(T − λI)`` (rank one at a simple
    eigenvalue; the column of its largest diagonal entry), normalised to unit 2-norm.  No
    symplecticity is assumed beyond the starting values: the caller checks the backward
    error.  Returns ``λ`` ``(n, 4)``,
    the eigenvector matrices ``(n, 4, 4)``, their 2-norm condition numbers ``(n,)`` and the
    per-frequency backward error ``max_i ‖T v_i − λ_i v_i‖ / ‖T‖_F`` ``(n,)``.

    ``mirror``: the signs ``P = diag(±1)`` of a mirror-symmetric cell, ``P T P = T⁻¹`` (for the
    beam element ``[1, −1, −1, 1]``: ``x → l − x`` flips ``θ`` and ``V``).  Then ``T v = λ v``
    gives ``T (P v) = λ⁻¹ (P v)``, so only the root of larger modulus of each pair is polished
    and given an eigenvector, and its partner is ``(1/λ, P v)``: half the work.  (From the
    larger root, so that the mirrored residual ``|1/λ| ‖T⁻¹‖ ‖r‖`` is not amplified.)  The
    backward error is still measured for all four, and a cell that is not mirror-symmetric
    fails it and is redone by the caller.
    """
    if mirror is not None:
        return _mirror_split(t_bal, np.asarray(mirror, dtype=float))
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
    backward = _backward_error(a, vec, lam, t_bal)
    vec = vec.reshape(4, 4, n)  # (component, eigenvalue, frequency)
    condition = _condition_unit_columns([[vec[i, k] for k in range(4)] for i in range(4)])
    return lam.reshape(4, n).T.copy(), np.moveaxis(vec, -1, 0).copy(), condition, backward


def _mirror_split(t_bal: NDArray, mirror: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """:func:`_symplectic4_split` when ``P T P = T⁻¹`` with ``P = diag(mirror)``.

    Three roots per frequency are polished and given eigenvectors directly: the larger of
    each pair, and the smaller of the pair whose larger root is nearer the unit circle (the
    propagating one, whose mirrored partner's residual ``|1/λ| ‖T⁻¹‖ ‖r‖`` grows with ``‖T‖``
    at high ``kl``); the fourth is ``(1/λ, P v)`` of the other (evanescent) pair.
    """
    n = t_bal.shape[0]
    # entries (n,) against the three roots (3, n): broadcasting, so that products of two
    # off-diagonal entries of T − λI are formed once per frequency, not once per root
    tc = np.ascontiguousarray(np.moveaxis(t_bal, 0, -1))
    a = [[tc[i, j] for j in range(4)] for i in range(4)]
    roots = _palindromic_roots(a)  # [big, 1/big] per pair
    prop_a = np.abs(roots[0]) <= np.abs(roots[2])  # pair a propagates (or decays less)
    lam3, diag = _newton_step(a, np.stack([roots[0], roots[2],
                                           np.where(prop_a, roots[1], roots[3])]))
    best = np.argmax(np.stack([d.real**2 + d.imag**2 for d in diag]), axis=0)
    vec = np.stack(_adjugate_column(_shifted(a, lam3), best))  # (4 components, 3, n)
    size = np.sqrt(np.einsum("ikn,ikn->kn", vec.real, vec.real)
                   + np.einsum("ikn,ikn->kn", vec.imag, vec.imag))
    with np.errstate(divide="ignore", invalid="ignore"):
        vec = vec / size
        big_a, big_b, third = lam3
        # eigenvalue order [big_a, 1/big_a, big_b, 1/big_b], as _palindromic_roots gives them
        lam = np.stack([big_a, np.where(prop_a, third, 1.0 / big_a),
                        big_b, np.where(prop_a, 1.0 / big_b, third)])  # (4, n)
    va, vb, vt = vec[:, 0], vec[:, 1], vec[:, 2]
    sign = mirror[:, None]
    full = np.empty((4, 4, n), dtype=complex)  # (component, eigenvalue, frequency)
    full[:, 0], full[:, 2] = va, vb
    full[:, 1] = np.where(prop_a, vt, va * sign)
    full[:, 3] = np.where(prop_a, vb * sign, vt)
    backward = _backward_error(a, full, lam, t_bal)
    # the directly computed partner is P v of its pair up to a phase and round-off, which
    # leave the condition number unchanged (to about u·cond²)
    condition = _condition_mirrored(va, vb, mirror)
    return lam.T.copy(), np.moveaxis(full, -1, 0).copy(), condition, backward


def _condition_mirrored(va: NDArray, vb: NDArray, mirror: NDArray) -> NDArray:
    """2-norm condition number of ``[v_a, P v_a, v_b, P v_b]`` (unit columns ``(4, n)``).

    Its Gram matrix ``I + H`` commutes with swapping the columns within each pair, so ``H``
    splits into two Hermitian ``2 × 2`` blocks, on ``v ± P v``:
    ``[[±α, z_±], [z̄_±, ±β]]`` with ``α = v_aᴴ P v_a``, ``β = v_bᴴ P v_b`` (real) and
    ``z_± = 2 Σ_{P_k = ±1} conj(v_a,k) v_b,k``; their eigenvalues ``η`` are in closed form.
    Relative accuracy about ``u·cond²``, as :func:`_condition_unit_columns`."""
    plus, minus = [k for k in range(4) if mirror[k] > 0], [k for k in range(4) if mirror[k] < 0]

    def sq(x, ks):
        return sum(x[k].real ** 2 + x[k].imag ** 2 for k in ks)

    def inner(ks):
        return 2.0 * sum(np.conj(va[k]) * vb[k] for k in ks)

    alpha, beta = sq(va, plus) - sq(va, minus), sq(vb, plus) - sq(vb, minus)
    z_plus, z_minus = inner(plus), inner(minus)
    mid, half = 0.5 * (alpha + beta), 0.5 * (alpha - beta)
    r_plus = np.sqrt(half * half + z_plus.real ** 2 + z_plus.imag ** 2)
    r_minus = np.sqrt(half * half + z_minus.real ** 2 + z_minus.imag ** 2)
    eta_max = np.maximum(mid + r_plus, -mid + r_minus)
    eta_min = np.minimum(mid - r_plus, -mid - r_minus)
    with np.errstate(divide="ignore", invalid="ignore"):
        cond = np.sqrt((1.0 + eta_max) / (1.0 + eta_min))
    return np.where((1.0 + eta_min) > 0, cond, np.inf)


def eigen_split(t_bal: NDArray, method: str, mirror: NDArray | None = None
                ) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Eigenvalues, unit-norm eigenvectors and eigenvector condition numbers of ``t_bal``.

    ``method="auto"`` uses :func:`_symplectic4_split` for ``4 × 4`` matrices and redoes with
    ``numpy.linalg.eig`` (condition by the SVD) every frequency whose backward error exceeds
    :data:`FAST_RESIDUAL_LIMIT` or whose condition number exceeds
    :data:`FAST_CONDITION_LIMIT`; ``method="eig"`` (and any ``p ≠ 2``) uses LAPACK throughout.
    The fourth output is ``True`` where the closed-form split was kept.  ``mirror``: the
    signs of a mirror symmetry ``P T P = T⁻¹`` of the cell, if it has one (see
    :func:`_symplectic4_split`).
    """
    batch = t_bal.shape[:-2]
    if method == "eig" or t_bal.shape[-1] != 4:
        lam, vec = np.linalg.eig(t_bal)
        return lam, vec, np.linalg.cond(vec), np.zeros(batch, dtype=bool)
    flat = t_bal.reshape((-1, 4, 4))
    lam, vec, condition, backward = _symplectic4_split(flat, mirror)
    kept = (backward <= FAST_RESIDUAL_LIMIT) & (condition <= FAST_CONDITION_LIMIT)
    if not np.all(kept):
        redo = ~kept
        lam[redo], vec[redo] = np.linalg.eig(flat[redo])
        condition[redo] = np.linalg.cond(vec[redo])
    return (lam.reshape(batch + (4,)), vec.reshape(batch + (4, 4)), condition.reshape(batch),
            kept.reshape(batch))


def _backward_error(a, vec, lam, t_bal):
    """Largest ``‖(T − λ) v‖ / ‖T‖_F`` of each frequency's eigenpairs (inf where not finite).

    ``a`` holds the entries of the balanced ``T`` (``a[i][j]`` of shape ``(n,)`` broadcasting
    against ``lam``), ``vec`` the unit eigenvectors by component, ``lam`` the eigenvalues
    with the frequency last (any number of them per frequency), ``t_bal`` the ``(n, 4, 4)``
    matrices.
    """
    residual = np.zeros(lam.shape)
    for i in range(4):
        r = sum(a[i][j] * vec[j] for j in range(4)) - lam * vec[i]
        residual += r.real**2 + r.imag**2
    n = t_bal.shape[0]
    tn = t_bal.reshape(n, 16)
    scale = np.sqrt(np.einsum("ij,ij->i", tn.real, tn.real) + np.einsum("ij,ij->i", tn.imag,
                                                                        tn.imag))
    backward = np.sqrt(residual.reshape(-1, n).max(axis=0)) / scale
    return np.where(np.isfinite(backward), backward, np.inf)
