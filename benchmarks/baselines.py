"""Baselines for the free-end receptance of the N-span beam (issue 7 benchmarks).

Each function returns ``y_0/f`` (m/N) of :class:`wavenb.structures.MultiSpanBeam` at the
angular frequencies ``omega``, open loop or with the compensator ``u = P(jω) y_0`` in
closed loop (``u = P y_0 + f``, Figure 6).  They are what a user would otherwise reach for:

- :func:`fe_sparse` — the global FE model assembled as a ``scipy.sparse`` matrix and solved
  at every frequency with SuperLU (``scipy.sparse.linalg.spsolve``);
- :func:`fe_banded` — the same global matrix in LAPACK band storage, solved at every
  frequency with ``scipy.linalg.solve_banded`` (partial pivoting; the accuracy reference);
- :func:`tmm_product` — the plain transfer-matrix product ``T (F T)^{N−1}`` and the
  boundary conditions, batched over frequency (no scaling: it overflows and loses accuracy
  at high frequency and large ``N``);
- :func:`condensation` — Gaussian elimination of the block-tridiagonal global matrix node by
  node from the clamped end (``S_i = D_i − B S_{i+1}⁻¹ Bᵀ``), batched over frequency, with
  explicit ``2 × 2`` formulas: the strongest simple baseline.

All are built from :func:`wavenb.element.impedance` (eq. 2) and the springs, independently of
the wave machinery.  Dofs ``[y_0, θ_0, …, y_{N−1}, θ_{N−1}]``; node ``N`` is clamped.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg
from numpy.typing import NDArray

from wavenb import MultiSpanBeam, support_transfer_matrix, transfer_matrix
from wavenb.model import impedance

Compensator = Callable[[NDArray[np.complex128]], NDArray[np.complex128]]

__all__ = ["fe_sparse", "fe_banded", "tmm_product", "condensation"]


def _boundary_term(omega: NDArray[np.float64], compensator: Compensator | None
                   ) -> NDArray[np.complex128]:
    """``P(jω)``, zero in open loop."""
    if compensator is None:
        return np.zeros(omega.shape, dtype=complex)
    return np.asarray(compensator(1j * omega), dtype=complex) * np.ones(omega.shape)


def _assembly(structure: MultiSpanBeam):
    """Pattern of the global matrix: ``K = Σ_ab Z_ab A_ab + springs``, as COO index arrays.

    Returns ``rows, cols, entry`` (which of the 16 element entries each triplet carries) and the
    spring triplets, all restricted to the free dofs.
    """
    n = structure.n_spans
    e = np.arange(n)
    a, b = np.meshgrid(np.arange(4), np.arange(4), indexing="ij")
    rows = (2 * e[:, None, None] + a[None]).ravel()
    cols = (2 * e[:, None, None] + b[None]).ravel()
    entry = np.broadcast_to((4 * a + b)[None], (n, 4, 4)).ravel()
    keep = (rows < 2 * n) & (cols < 2 * n)
    nodes = np.arange(1, n)
    s_idx = np.concatenate([2 * nodes, 2 * nodes + 1])
    s_val = np.concatenate([np.full(n - 1, structure.support.k1),
                            np.full(n - 1, structure.support.k2)])
    return rows[keep], cols[keep], entry[keep], s_idx, s_val


def fe_sparse(structure: MultiSpanBeam, omega: NDArray[np.float64],
              compensator: Compensator | None = None) -> NDArray[np.complex128]:
    """Per-frequency sparse global FE solve (``scipy.sparse.linalg.spsolve``, SuperLU)."""
    omega = np.asarray(omega, dtype=float)
    n = structure.n_spans
    rows, cols, entry, s_idx, s_val = _assembly(structure)
    all_rows = np.concatenate([rows, s_idx, [0]])
    all_cols = np.concatenate([cols, s_idx, [0]])
    z = impedance(omega, structure.beam).reshape(omega.shape + (16,))
    p = _boundary_term(omega, compensator)
    rhs = np.zeros(2 * n, dtype=complex)
    rhs[0] = 1.0
    out = np.empty(omega.shape, dtype=complex)
    for k in range(omega.size):
        data = np.concatenate([z[k, entry], s_val, [-p[k]]])
        mat = scipy.sparse.csc_matrix((data, (all_rows, all_cols)), shape=(2 * n, 2 * n))
        out[k] = scipy.sparse.linalg.spsolve(mat, rhs)[0]
    return out


def fe_banded(structure: MultiSpanBeam, omega: NDArray[np.float64],
              compensator: Compensator | None = None) -> NDArray[np.complex128]:
    """Per-frequency banded global FE solve (``scipy.linalg.solve_banded``, LAPACK ``gbsv``).

    The half-bandwidth is 3 (dof ``2i`` couples to ``2i + 3``).
    """
    omega = np.asarray(omega, dtype=float)
    n = structure.n_spans
    rows, cols, entry, s_idx, s_val = _assembly(structure)
    u = 3
    # ab[u + i − j, j] = K[i, j]; every (i, j) of the pattern appears at most twice (overlap).
    band_flat = (u + rows - cols) * (2 * n) + cols
    assemble = scipy.sparse.csr_matrix(
        (np.ones(rows.size), (band_flat, entry)), shape=((2 * u + 1) * 2 * n, 16))
    springs = np.zeros((2 * u + 1) * 2 * n)
    springs[u * 2 * n + s_idx] = s_val
    z = impedance(omega, structure.beam).reshape(omega.shape + (16,))
    p = _boundary_term(omega, compensator)
    rhs = np.zeros(2 * n, dtype=complex)
    rhs[0] = 1.0
    out = np.empty(omega.shape, dtype=complex)
    for k in range(omega.size):
        ab = (assemble @ z[k] + springs).reshape(2 * u + 1, 2 * n)
        ab[u, 0] -= p[k]
        out[k] = scipy.linalg.solve_banded((u, u), ab, rhs, overwrite_ab=True,
                                           check_finite=False)[0]
    return out


def tmm_product(structure: MultiSpanBeam, omega: NDArray[np.float64],
                compensator: Compensator | None = None) -> NDArray[np.complex128]:
    """Plain transfer-matrix product, batched over frequency.

    ``[q; f]_N = Φ [q; f]_0`` with ``Φ = T (F T)^{N−1}`` (eqs. 3, 30).  At node 0
    ``f_0 = [P y_0 + 1, 0]`` (unit disturbance); the clamped end ``q_N = 0`` gives
    ``(Φ_qq + Φ_qV P e_1ᵀ) q_0 = −Φ_qV``, a 2 × 2 solve.  No rescaling of the product, so
    ``Φ`` grows like ``|λ|^{−N}`` of the evanescent wave and overflows at high frequency.
    """
    omega = np.asarray(omega, dtype=float)
    t = transfer_matrix(omega, structure.beam)
    ft = support_transfer_matrix(structure.support) @ t
    phi = t.copy()
    with np.errstate(all="ignore"):
        for _ in range(structure.n_spans - 1):
            phi = phi @ ft
        p = _boundary_term(omega, compensator)
        a = phi[..., :2, :2].copy()
        a[..., :, 0] += phi[..., :2, 2] * p[..., None]
        rhs = -phi[..., :2, 2]
        det = a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
        return (a[..., 1, 1] * rhs[..., 0] - a[..., 0, 1] * rhs[..., 1]) / det


def condensation(structure: MultiSpanBeam, omega: NDArray[np.float64],
                 compensator: Compensator | None = None, dtype: type = np.complex128
                 ) -> NDArray[np.complex128]:
    """Block Gaussian elimination of the global FE matrix from the clamped end, batched.

    With the 2 × 2 node blocks ``D_0 = Z_11``, ``D_i = Z_22 + Z_11 + diag(k1, k2)`` and the
    coupling ``B = Z_12`` (``Z_21 = Bᵀ``), the dynamic stiffness seen at node ``i`` with
    everything to its right condensed out is ``S_{N−1} = D``, ``S_i = D_i − B S_{i+1}⁻¹ Bᵀ``;
    ``y_0/f = (S_0 − P e_1 e_1ᵀ)⁻¹_{11}``.  Cost linear in ``N``; no pivoting across blocks.
    With ``dtype=np.clongdouble`` the elimination runs in extended precision (x86: 64-bit
    mantissa), which the benchmark uses as its accuracy reference.
    """
    omega = np.asarray(omega, dtype=float)
    z = np.moveaxis(impedance(omega, structure.beam), (-2, -1), (0, 1)).astype(dtype)
    springs = np.array([structure.support.k1, structure.support.k2])
    d = z[2:, 2:] + z[:2, :2]
    d[0, 0] += springs[0]
    d[1, 1] += springs[1]
    b00, b01, b10, b11 = z[0, 2], z[0, 3], z[1, 2], z[1, 3]
    s00, s01, s10, s11 = d[0, 0].copy(), d[0, 1].copy(), d[1, 0].copy(), d[1, 1].copy()
    for node in range(structure.n_spans - 2, -1, -1):
        inv_det = 1.0 / (s00 * s11 - s01 * s10)
        i00, i01, i10, i11 = s11 * inv_det, -s01 * inv_det, -s10 * inv_det, s00 * inv_det
        # W = B S⁻¹, then S = D − W Bᵀ
        w00 = b00 * i00 + b01 * i10
        w01 = b00 * i01 + b01 * i11
        w10 = b10 * i00 + b11 * i10
        w11 = b10 * i01 + b11 * i11
        dd = z[:2, :2] if node == 0 else d
        s00 = dd[0, 0] - (w00 * b00 + w01 * b01)
        s01 = dd[0, 1] - (w00 * b10 + w01 * b11)
        s10 = dd[1, 0] - (w10 * b00 + w11 * b01)
        s11 = dd[1, 1] - (w10 * b10 + w11 * b11)
    if structure.n_spans == 1:
        s00, s01, s10, s11 = z[0, 0], z[0, 1], z[1, 0], z[1, 1]
    s00 = s00 - _boundary_term(omega, compensator).astype(dtype)
    return (s11 / (s00 * s11 - s01 * s10)).astype(np.complex128)
