"""The wave eigenvalues of a large FE cell without its eigenvectors: the path of ``wavenb waves``.

``wavenb waves --cell`` writes only the ``n`` right-going eigenvalues.  Their eigenvectors
(the library's :func:`wavenb.fe_cell_waves`, one ``eig`` with vectors of the Cayley transform
and an inverse of the eigenvector matrix per frequency) cost two to three times the
eigenvalues alone, so for a cell that takes the pencil route (more than
:data:`~wavenb.model.fe_cell.SMALL_CELL` DOFs per face, or unsymmetric) this module computes
the eigenvalues only, per frequency:

1. the impedance ``Z̃ = S Z S`` balanced by :func:`wavenb.waves.fe_cell_balance`
   (``S = diag(1/√d, 1/√d)``, the same balance as the pencil's);
2. where the coupling block is well conditioned, ``κ₁(Z̃_lr) ≤`` :data:`TRANSFER_CONDITION_LIMIT`,
   the balanced transfer matrix
   ``T̃ = [[−Z̃_lr⁻¹ Z̃_ll, Z̃_lr⁻¹], [Z̃_rr Z̃_lr⁻¹ Z̃_ll − Z̃_rl, −Z̃_rr Z̃_lr⁻¹]]`` (``κ₁`` is
   exact: ``Z̃_lr⁻¹`` is a block of ``T̃``) and ``T̃`` shows no coalescing quartet (no radial
   eigenvalue within :data:`QUARTET_RADIUS` of ``±1``, where ``T̃`` loses digits: the bending
   waves of a solid at low frequency, found by bisection from the lowest frequency), the
   standard eigenvalues of ``T̃``; elsewhere the pencil, never forming ``Z̃_lr⁻¹``: the
   eigenvalues of the Cayley transform of :func:`wavenb.waves.pencil.cayley`;
3. directions as the library's: ``|λ| < 1`` is right-going where ``|log|λ||`` exceeds
   :data:`~wavenb.waves.UNIT_TOLERANCE`; an undamped wave (within it) by its power flow
   (symmetric cell) or causality (any cell), read off the eigenvector of that wave alone,
   found by inverse iteration on the ``n × n`` quadratic
   ``P(λ) q = (λ² Z̃_lr + λ (Z̃_ll + Z̃_rr) + Z̃_rl) q = 0`` (a cluster of equal eigenvalues
   as one invariant subspace).  A frequency where that is not clear-cut (the power flow or
   the causal rate within a factor :data:`CLEAR_MARGIN` of the library's tolerance, a cluster
   too close to other eigenvalues, an inverse iteration that did not converge) is split by
   :func:`wavenb.waves.pencil.pencil_waves` itself, and its eigenvalues are the library's;
4. order and pairing by :func:`wavenb.waves.decomposition.order_waves`, which also checks
   that the eigenvalues are reciprocal pairs.

Every eigenvalue with ``|λ| ≥ 1e-2`` agrees with an independent QZ solve within ``1e-8``
(``tests/test_wave_spectrum.py``, on the scikit-fem bar and the u–p pipe).

**The flag is not the library's.**  :attr:`WaveDecomposition.ill_conditioned` is about the
eigenvector matrix (condition above :data:`~wavenb.waves.CONDITION_WARNING`), which is not
computed here.  :attr:`CellSpectrum.flagged` marks a frequency where the eigenvalues
themselves are in doubt: a computed pair with ``|λ| ≥`` :data:`PAIR_ERROR_FLOOR` misses
``λ λ' = 1`` by more than :data:`PAIR_ERROR_LIMIT`, or an undamped pair had no measurable
power flow or causal rate (``undecided``, as in the library).  The pair test sees the errors
that ``λ`` and ``λ'`` do not share and is blind to those a coalescing group shares: on the
bar's ``T̃`` at 2.4 Hz it read ``1.4e-10`` against an error of ``4e-9`` (which is why such
frequencies are solved on the pencil, step 2).  It is a check of the eigenvalues written, not
of the eigenvector basis: the library's flag on the same cell may differ (the u–p pipe's
eigenvector matrix has a condition of ``2e7`` at every frequency, its eigenvalues pass).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .decomposition import (
    POWER_TOLERANCE,
    UNIT_TOLERANCE,
    order_waves,
)
from .pencil import (
    CAUSALITY_TOLERANCE,
    PAIR_CHECK_FLOOR,
    _blocks,
    cayley,
    cayley_eigenvalues,
    pencil_waves,
)

__all__ = ["CellSpectrum", "cell_spectrum", "warn_inaccurate", "TRANSFER_CONDITION_LIMIT",
           "PAIR_ERROR_LIMIT", "PAIR_ERROR_FLOOR", "QUARTET_RADIUS", "CLEAR_MARGIN",
           "CLUSTER_RTOL", "CLUSTER_GAP"]

TRANSFER_CONDITION_LIMIT = 1e6
"""``κ₁(Z̃_lr)`` above which the eigenvalues come from the pencil (the Cayley transform)
instead of ``T̃``: forming ``T̃`` costs up to ``κ₁`` times the rounding of ``Z̃``, and this
keeps that below ``1e-10`` relative, two decades under the ``1e-8`` asked of the eigenvalues."""

QUARTET_RADIUS = 0.03
"""Distance from ``λ = ±1`` within which a radial eigenvalue (a near field ``e^{±kL}``) sends
the frequency from ``T̃`` to the pencil.  Where a beam-like cell's bending quartet
``e^{±kL}, e^{±jkL}`` coalesces at ``λ = 1`` (low frequency), the standard eigenvalues of
``T̃`` lose about ``(1/kL)²`` of their digits while the pencil's do not: measured against QZ
on the scikit-fem bar with 363 DOFs per face, ``1.6e-8`` at ``kL = 5.3e-3`` (3.3 Hz; the
pencil ``8.9e-10``), ``5.1e-9`` at ``7.7e-3``, ``5.7e-10`` at ``1.6e-2``, ``0.4e-10`` to
``1.1e-10`` at ``0.027`` to ``0.035`` (90 Hz to 150 Hz), a hundred times inside the ``1e-8``
asked.  A coalescing pair ``e^{±jkL}`` (a rod's
waves, the pipe's fluid) costs no such digits (measured ``≤ 1.5e-9`` down to 0.5 Hz)."""

PAIR_ERROR_LIMIT = 1e-8
"""``|λ λ' − 1|`` of a computed pair above which :attr:`CellSpectrum.flagged` is set."""

PAIR_ERROR_FLOOR = 1e-2
"""``|λ|`` below which a pair is not held to :data:`PAIR_ERROR_LIMIT` (the accuracy asked of
the waves is stated for ``|λ| ≥ 1e-2``)."""

CLEAR_MARGIN = 1e3
"""Factor by which an undamped wave's normalised power flow (or causal rate) must clear the
library's tolerance (:data:`~wavenb.waves.POWER_TOLERANCE`,
:data:`~wavenb.waves.pencil.CAUSALITY_TOLERANCE`) for its direction to be read here;
otherwise the frequency is split by the library's path."""

CLUSTER_RTOL = 1e-8
"""Relative distance within which undamped eigenvalues form one cluster (a repeated wave, as
the two bending waves of a square bar), whose invariant subspace is taken whole."""

CLUSTER_GAP = 1e-5
"""Smallest relative distance from a cluster to every other eigenvalue for its inverse
iteration to be trusted (three steps: the others are damped by ``(CLUSTER_RTOL/CLUSTER_GAP)³``
at worst)."""

_RESIDUAL_LIMIT = 1e-6
"""Largest ``‖P(μ) Q‖_F / ‖P(μ)‖_F`` of the converged subspace ``Q`` (orthonormal columns)."""

_STEPS = 3
"""Inverse-iteration steps per cluster."""


@dataclass(frozen=True)
class CellSpectrum:
    """The ``2n`` wave eigenvalues of a cell at each frequency, in the library's order.

    Parameters
    ----------
    eigenvalues : ndarray, shape (F, 2n)
        ``[λ1, …, λn, 1/λ1, …, 1/λn]`` as :func:`wavenb.fe_cell_waves` orders them
        (right-going by decreasing modulus, then their partners).
    flagged : ndarray of bool, shape (F,)
        Where the eigenvalues are in doubt (module docstring: a pair error above
        :data:`PAIR_ERROR_LIMIT`, or an undecided undamped pair).
    pair_error : ndarray, shape (F,)
        Largest ``|λ_k λ_{n+k} − 1|`` over the pairs with ``|λ_k| ≥`` :data:`PAIR_ERROR_FLOOR`.
    route : ndarray of str, shape (F,)
        ``"transfer"`` (standard eigenvalues of ``T̃``), ``"pencil"`` (of the Cayley
        transform) or ``"full"`` (the library's split, eigenvectors and all).
    """

    eigenvalues: NDArray[np.complex128]
    flagged: NDArray[np.bool_]
    pair_error: NDArray[np.float64]
    route: NDArray[np.str_]

    @property
    def right_eigenvalues(self) -> NDArray[np.complex128]:
        """``[λ1, …, λn]``, shape ``(F, n)``."""
        return self.eigenvalues[..., : self.eigenvalues.shape[-1] // 2]


def cell_spectrum(cell, omega: NDArray[np.float64]) -> CellSpectrum:
    """The wave eigenvalues of ``cell`` at the validated 1-D ``omega``, without eigenvectors.

    For a cell that the library splits on its pencil (not ``cell.small``, not one beam
    element); any other cell is split by the library's path
    (:func:`wavenb.waves.general.split_waves`) and only its eigenvalues are kept.

    Parameters
    ----------
    cell : FECell
        The cell.
    omega : ndarray, shape (F,)
        Angular frequencies, validated (positive, finite).

    Returns
    -------
    CellSpectrum
        Eigenvalues, flags and the route taken at each frequency.

    Raises
    ------
    ValueError
        If the faces are not coupled through every DOF (an infinite eigenvalue), or the
        eigenvalues are not reciprocal pairs.

    Examples
    --------
    A lattice strip with 12 DOFs per face and light loss (the pencil route):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb.waves.spectrum import cell_spectrum
    >>> n = 12
    >>> k = 1e6 * (np.eye(2 * n) - np.eye(2 * n, k=n) - np.eye(2 * n, k=-n))
    >>> k[:n, :n] = k[n:, n:] = 1e6 * (np.eye(n) + 0.3 * (2 * np.eye(n) - np.eye(n, k=1)
    ...                                                  - np.eye(n, k=-1)))
    >>> cell = wn.FECell(k * (1 + 1e-3j), np.eye(2 * n), np.arange(n), np.arange(n, 2 * n))
    >>> omega = 2 * np.pi * np.array([10.0, 100.0])
    >>> fast = cell_spectrum(cell, omega)
    >>> full = wn.fe_cell_waves(cell, omega, warn=False)
    >>> bool(np.allclose(fast.eigenvalues, full.eigenvalues, rtol=1e-9, atol=0))
    True
    >>> fast.route.tolist()
    ['transfer', 'transfer']
    """
    from .general import fe_cell_balance, split_waves

    F = omega.size
    n = cell.n
    if cell.small or (cell.beam is not None and cell.elements == 1):
        waves = split_waves(cell, omega)
        return _finish(waves.eigenvalues, waves.undecided, np.full(F, "full"))
    Z = _impedance(cell, omega)
    scale = fe_cell_balance(cell, omega)
    s = np.concatenate([scale[:, :n], scale[:, :n]], axis=-1)
    Zb = Z * s[:, :, None]                                      # S Z S
    Zb *= s[:, None, :]
    lam = np.empty((F, 2 * n), complex)
    route = np.full(F, "pencil", dtype="<U8")
    T, good = _transfer(Zb)
    if np.any(good):
        # T̃'s eigenvalues lose digits in a group of more than two coalescing at λ = ±1 (the
        # bending quartet at low frequency): those frequencies go to the pencil.  The
        # quartet's near field moves away from 1 as ω grows, so the lowest frequencies are
        # probed first (bisection) and left to the pencil without solving T̃ there; every
        # T̃ solved is then checked, whatever the order.
        done = np.zeros(F, bool)
        at = np.flatnonzero(good)[np.argsort(omega[good], kind="stable")]

        def quartet(i, T=T):
            k = at[i]
            lam[k] = np.linalg.eigvals(T[k])
            done[k] = True
            return bool(_quartet(lam[k][None])[0])

        low, high = 0, at.size          # the quartet below ``low``; none from ``high`` on
        if quartet(0):
            low = 1
            while low < high:
                middle = (low + high) // 2
                if quartet(middle):
                    low = middle + 1
                else:
                    high = middle
        good[at[:low]] = False
        rest = good & ~done
        if np.any(rest):
            lam[rest] = np.linalg.eigvals(T[rest])
        route[good] = "transfer"
        good[good] = ~_quartet(lam[good])
    del T
    bad = ~good
    if np.any(bad):
        A, B = _blocks(Zb[bad], True)             # the balanced pencil: S Z S, same I
        C, sigma = cayley(A, B)
        del A, B
        lam[bad] = cayley_eigenvalues(np.linalg.eigvals(C), sigma, omega[bad])
        route[bad] = "pencil"
    right, decided, full = _directions(lam, Zb, s, omega, cell)
    undecided = np.zeros(F, bool)
    if np.any(full):
        waves = pencil_waves(Z[full], omega[full], scale[full], cell.symmetric, warn=False,
                             derivative=lambda hit: cell.impedance_derivative(
                                 omega[full][hit]))
        route[full] = "full"
    keep = ~full
    order, _ = order_waves(lam[keep], right[keep], decided[keep], omega[keep],
                           PAIR_CHECK_FLOOR)
    ordered = np.empty_like(lam)
    ordered[keep] = np.take_along_axis(lam[keep], order, axis=-1)
    if np.any(full):
        ordered[full] = waves.eigenvalues
        undecided[full] = waves.undecided
    return _finish(ordered, undecided, route)


def _impedance(cell, omega: NDArray) -> NDArray:
    """``Z`` in double: condensed (:meth:`FECell.impedance`, ``exact=False``), or, for a cell
    without interior DOFs, ``K − ω²M + jωC`` on the faces alone (``impedance`` would round
    it from double-double, which this path's eigenvalues do not need)."""
    if cell.interior.size:
        return cell.impedance(omega, exact=False)
    b = np.r_[cell.left, cell.right]
    om = omega[:, None, None]
    Z = np.empty(omega.shape + (b.size, b.size), complex)
    np.multiply(-(om**2), cell.M[np.ix_(b, b)], out=Z)
    Z += cell.K[np.ix_(b, b)]
    if cell.C is not None:
        Z += 1j * om * cell.C[np.ix_(b, b)]
    return Z


def _finish(eigenvalues: NDArray, undecided: NDArray, route: NDArray) -> CellSpectrum:
    n = eigenvalues.shape[-1] // 2
    right, left = eigenvalues[:, :n], eigenvalues[:, n:]
    error = np.where(np.abs(right) >= PAIR_ERROR_FLOOR, np.abs(right * left - 1.0), 0.0)
    pair_error = np.max(error, axis=-1)
    return CellSpectrum(eigenvalues=eigenvalues, flagged=(pair_error > PAIR_ERROR_LIMIT)
                        | undecided, pair_error=pair_error, route=route)


def _quartet(lam: NDArray) -> NDArray[np.bool_]:
    """Where some eigenvalue lies within :data:`QUARTET_RADIUS` of ``λ = ±1`` in the radial
    direction (``|log|λ|| ≥ ½ |λ ∓ 1|``: a near field ``e^{±kL}``, one of a coalescing group of
    four), rather than along the unit circle (``e^{±jkL}``, a pair)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        radial = np.abs(np.log(np.abs(lam)))
        near = np.zeros(lam.shape, bool)
        for point in (1.0, -1.0):
            distance = np.abs(lam - point)
            near |= (distance <= QUARTET_RADIUS) & (radial >= 0.5 * distance)
    return np.any(near, axis=-1)


def _transfer(Zb: NDArray) -> tuple[NDArray, NDArray]:
    """``T̃`` from the balanced impedance, and where ``κ₁(Z̃_lr) ≤`` the limit."""
    F, m = Zb.shape[0], Zb.shape[-1]
    n = m // 2
    z_ll, z_lr, z_rl, z_rr = Zb[:, :n, :n], Zb[:, :n, n:], Zb[:, n:, :n], Zb[:, n:, n:]
    rhs = np.concatenate([z_ll, np.broadcast_to(np.eye(n), z_ll.shape)], axis=-1)
    try:
        with np.errstate(all="ignore"):
            x = np.linalg.solve(z_lr, rhs)
    except np.linalg.LinAlgError:       # an exactly singular Z_lr somewhere: the pencil
        return np.empty((F, m, m), complex), np.zeros(F, bool)
    h = x[..., n:]                      # Z̃_lr⁻¹ (x = [G, H], G = Z̃_lr⁻¹ Z̃_ll)
    with np.errstate(all="ignore"):
        kappa = (np.max(np.sum(np.abs(z_lr), axis=-2), axis=-1)
                 * np.max(np.sum(np.abs(h), axis=-2), axis=-1))
    good = np.isfinite(kappa) & (kappa <= TRANSFER_CONDITION_LIMIT)
    T = np.empty((F, m, m), complex)
    T[:, :n, :] = x
    np.negative(T[:, :n, :n], out=T[:, :n, :n])                 # [−G, H]
    np.matmul(z_rr, x, out=T[:, n:, :])                         # [Z̃_rr G, Z̃_rr H]
    T[:, n:, :n] -= z_rl
    np.negative(T[:, n:, n:], out=T[:, n:, n:])
    return T, good


def _directions(lam: NDArray, Zb: NDArray, s: NDArray, omega: NDArray, cell):
    """``right``, ``decided`` and the frequencies to leave to the library's split."""
    log_mod = np.log(np.abs(lam))
    undamped = np.abs(log_mod) <= UNIT_TOLERANCE
    right = log_mod < 0
    decided = ~undamped
    full = np.zeros(lam.shape[0], bool)
    hit = np.flatnonzero(np.any(undamped, axis=-1))
    if hit.size == 0:
        return right, decided, full
    position = np.full(lam.shape[0], -1)
    position[hit] = np.arange(hit.size)
    dZ = None
    if not cell.symmetric:
        dZ = cell.impedance_derivative(omega[hit])
        dZ *= s[hit][:, :, None]
        dZ *= s[hit][:, None, :]
    # the undamped eigenvalues of each frequency in clusters, each clear of every other
    # eigenvalue by CLUSTER_GAP; a frequency with a cluster that is not goes to the library
    lam_h, und = lam[hit], undamped[hit]
    rows, cols = np.nonzero(und)               # every undamped eigenvalue, by its row in hit
    values = lam_h[rows, cols]
    with np.errstate(all="ignore"):
        rel = np.abs(lam_h[rows] - values[:, None]) / np.abs(values)[:, None]
    rel[np.arange(values.size), cols] = np.inf
    alone = np.zeros_like(und)
    alone[rows, cols] = ~np.any((rel <= CLUSTER_RTOL) & und[rows], axis=-1)
    crowded = alone[rows, cols] & ~(np.min(rel, axis=-1) >= CLUSTER_GAP)
    full[hit[np.unique(rows[crowded])]] = True
    rows, cols = np.nonzero(alone & ~full[hit][:, None])
    clusters = [(hit[r], np.array([c]), lam[hit[r], c]) for r, c in zip(rows, cols, strict=True)]
    for r in np.flatnonzero(np.any(und & ~alone, axis=-1) & ~full[hit]):
        k = hit[r]
        members = np.flatnonzero(und[r] & ~alone[r])
        for cluster in _clusters(lam[k, members]):
            idx = members[cluster]
            mu = np.mean(lam[k, idx])
            others = np.delete(lam[k], idx)
            if np.min(np.abs(others - mu)) < CLUSTER_GAP * abs(mu):
                full[k] = True
                break
            clusters.append((k, idx, mu))
    rng = np.random.default_rng(0)
    single = [c for c in clusters if c[1].size == 1]
    if single:
        at = np.array([c[0] for c in single])
        where = np.array([c[1][0] for c in single])
        clear, verdict = _single_directions(np.array([c[2] for c in single]), Zb[at],
                                            None if dZ is None else dZ[position[at]], rng)
        full[at[~clear]] = True
        right[at, where] = verdict
    for k, idx, mu in clusters:
        if idx.size > 1 and not full[k]:
            verdict = _cluster_direction(mu, idx.size, Zb[k],
                                         None if dZ is None else dZ[position[k]], rng)
            if verdict is None:
                full[k] = True
            else:
                right[k, idx] = verdict
    decided[hit] = True
    return right, decided, full


def _quadratic(mu, Zb, derivative: bool = False):
    """``P(μ) = μ² Z̃_lr + μ (Z̃_ll + Z̃_rr) + Z̃_rl`` (batched; ``derivative``: of ``Z̃'``),
    and ``∂P/∂λ = 2μ Z̃_lr + Z̃_ll + Z̃_rr``."""
    n = Zb.shape[-1] // 2
    m = np.asarray(mu)[..., None, None]
    z_ll, z_lr, z_rl, z_rr = Zb[..., :n, :n], Zb[..., :n, n:], Zb[..., n:, :n], Zb[..., n:, n:]
    return m * m * z_lr + m * (z_ll + z_rr) + z_rl, 2 * m * z_lr + z_ll + z_rr


def _single_directions(mu, Zb, dZ, rng):
    """``clear`` and ``right`` for single undamped eigenvalues ``mu`` (batched: one wave
    each), by three steps of inverse iteration on ``P(μ)``."""
    n = Zb.shape[-1] // 2
    P, p_lam = _quadratic(mu, Zb)

    def null(matrix):
        q = rng.standard_normal(matrix.shape[:-1] + (1,)) + 0j
        try:
            with np.errstate(all="ignore"):
                for _ in range(_STEPS):
                    q = np.linalg.solve(matrix, q)
                    q /= np.linalg.norm(q, axis=-2, keepdims=True)
        except np.linalg.LinAlgError:       # exactly singular somewhere: leave them all
            return None, np.zeros(matrix.shape[0], bool)
        with np.errstate(all="ignore"):
            residual = (np.linalg.norm(matrix @ q, axis=(-2, -1))
                        / np.linalg.norm(matrix, axis=(-2, -1)))
        return q, np.isfinite(residual) & (residual <= _RESIDUAL_LIMIT)

    q, ok = null(P)
    if q is None:
        return ok, ok
    if dZ is None:
        f = Zb[:, :n, :n] @ q + mu[:, None, None] * (Zb[:, :n, n:] @ q)
        with np.errstate(all="ignore"):
            flow = (np.sum(np.conj(q) * f, axis=(-2, -1)).imag
                    / np.sum(np.abs(f) * np.abs(q), axis=(-2, -1)))
        clear = ok & (np.abs(flow) > CLEAR_MARGIN * POWER_TOLERANCE)
        return clear, flow > 0
    w, ok_w = null(np.conj(np.swapaxes(P, -1, -2)))
    if w is None:
        return ok_w, ok_w
    p_omega, _ = _quadratic(mu, dZ)
    wh = np.conj(np.swapaxes(w, -1, -2))
    with np.errstate(all="ignore"):
        rate = -(wh @ p_omega @ q)[:, 0, 0] / (wh @ p_lam @ q)[:, 0, 0] / mu
    sure = np.abs(rate.imag) > CLEAR_MARGIN * CAUSALITY_TOLERANCE * np.abs(rate)
    return ok & ok_w & sure, rate.imag < 0


def _cluster_direction(mu, k, Zb, dZ, rng):
    """The direction of a cluster of ``k`` equal undamped eigenvalues ``≈ mu`` at one
    frequency (``True``: right-going), from its invariant subspace, or ``None`` where that
    is not clear-cut (the waves of the cluster not all of one direction)."""
    n = Zb.shape[-1] // 2
    P, p_lam = _quadratic(mu, Zb)
    lu = _factor(P)
    q = None if lu is None else _subspace(P, lu, k, rng)
    if q is None:
        return None
    if dZ is None:
        # power flow ½ ω Im(qᴴ f), f = (Z̃_ll + μ Z̃_lr) q, as a Hermitian form on the
        # subspace, against its Cauchy–Schwarz bound ½ ω Σ|f_i||q_i| (balance-free)
        f = Zb[:n, :n] @ q + mu * (Zb[:n, n:] @ q)
        gram = q.conj().T @ f
        flow = np.linalg.eigvalsh((gram - gram.conj().T) / 2j) / np.max(
            np.sum(np.abs(f) * np.abs(q), axis=0))
        if np.all(flow > CLEAR_MARGIN * POWER_TOLERANCE):
            return True
        if np.all(flow < -CLEAR_MARGIN * POWER_TOLERANCE):
            return False
        return None
    w = _subspace(P, lu, k, rng, adjoint=True)
    if w is None:
        return None
    p_omega, _ = _quadratic(mu, dZ)
    try:
        rate = np.linalg.eigvals(-np.linalg.solve(w.conj().T @ p_lam @ q,
                                                  w.conj().T @ p_omega @ q)) / mu
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.abs(rate.imag) > CLEAR_MARGIN * CAUSALITY_TOLERANCE * np.abs(rate)):
        return None
    if np.all(rate.imag < 0):
        return True
    if np.all(rate.imag > 0):
        return False
    return None


def _clusters(values: NDArray) -> list[NDArray]:
    """Groups of ``values`` linked by relative distances within :data:`CLUSTER_RTOL`."""
    count = values.size
    label = np.arange(count)
    close = np.abs(values[:, None] - values[None, :]) <= CLUSTER_RTOL * np.abs(values)[:, None]
    for i in range(count):
        for j in np.flatnonzero(close[i]):
            a, b = label[i], label[j]
            if a != b:
                label[label == b] = a
    return [np.flatnonzero(label == g) for g in np.unique(label)]


def _factor(P: NDArray):
    """The LU factors of ``P`` (:func:`scipy.linalg.lu_factor`), or ``None``."""
    import scipy.linalg as sl

    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", sl.LinAlgWarning)      # nearly singular: wanted
            lu = sl.lu_factor(P, check_finite=False)
    except (ValueError, np.linalg.LinAlgError):
        return None
    return lu if np.all(np.isfinite(lu[0])) else None


def _subspace(P: NDArray, lu, k: int, rng, adjoint: bool = False) -> NDArray | None:
    """Orthonormal basis of the near-null space of dimension ``k`` of ``P`` (of ``Pᴴ`` with
    ``adjoint``) by inverse iteration on its LU factors ``lu``, or ``None`` where it did not
    converge."""
    import scipy.linalg as sl

    n = P.shape[0]
    q = rng.standard_normal((n, k)) + 1j * rng.standard_normal((n, k))
    for _ in range(_STEPS):
        with np.errstate(all="ignore"):
            q = sl.lu_solve(lu, q, trans=2 if adjoint else 0, check_finite=False)
        if not np.all(np.isfinite(q)):
            return None
        q = np.linalg.qr(q)[0]
    residual = np.linalg.norm((P.conj().T if adjoint else P) @ q) / np.linalg.norm(P)
    return q if residual <= _RESIDUAL_LIMIT else None


def warn_inaccurate(flagged: NDArray[np.bool_], omega: NDArray, stacklevel: int = 2) -> None:
    """Issue one :class:`~wavenb.waves.WaveConditioningWarning` naming the first frequencies
    where :attr:`CellSpectrum.flagged` is set (``stacklevel`` counted from this function).

    Parameters
    ----------
    flagged : ndarray of bool, shape (F,)
        :attr:`CellSpectrum.flagged`.
    omega : ndarray, shape (F,)
        The frequencies, rad/s.
    stacklevel : int, optional
        As for :func:`warnings.warn`.
    """
    if np.any(flagged):
        from .decomposition import WaveConditioningWarning, first_frequencies

        warnings.warn(
            f"wave eigenvalues in doubt (a computed pair λ, λ' with |λ| ≥ {PAIR_ERROR_FLOOR:g} "
            f"misses λλ' = 1 by more than {PAIR_ERROR_LIMIT:g}, or an undamped pair without "
            f"measurable power flow: a pair coalescing, as at a stop-band edge) at "
            + first_frequencies(flagged, omega)
            + f" ({np.count_nonzero(flagged)} frequencies)",
            WaveConditioningWarning, stacklevel=stacklevel + 1)
