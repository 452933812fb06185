"""The wave engine at real sizes and for unsymmetric (u–p) cells.

Independent checks: QZ (``scipy.linalg.eig(B, A)``) on the balanced pencil of eq. (1), the
global FE of the chain with every DOF kept, brute-force assignment, and the direction of each
wave read off a second solve at a complex frequency ``ω(1 − jδ)`` (causality), none of which
goes through :mod:`wavenb.waves`.
"""

from __future__ import annotations

import itertools
import tracemalloc
import warnings

import numpy as np
import pytest
import scipy.linalg

import wavenb as wn
from wavenb import _memory
from wavenb.structures.fe import fe_receptance
from wavenb.waves.decomposition import _assign
from wavenb.waves.general import cell_wave_chunks, frequency_plan


def lattice_cell(n: int, loss: float = 1e-3) -> wn.FECell:
    """A strip of ``3 × n`` masses and springs, ``n`` DOFs per face, one interior layer."""
    size = 3 * n
    K = np.zeros((size, size))
    M = np.diag([0.5] * n + [1.0] * n + [0.5] * n)

    def spring(i, j, k):
        K[i, i] += k
        K[j, j] += k
        K[i, j] -= k
        K[j, i] -= k

    for layer in range(2):
        for a in range(n):
            spring(layer * n + a, (layer + 1) * n + a, 1e6 * (1 + 0.01 * a))
    for layer in range(3):
        for a in range(n - 1):
            spring(layer * n + a, layer * n + a + 1, 5e5)
    return wn.FECell(K * (1 + 1j * loss), M, np.arange(n), np.arange(2 * n, 3 * n))


def up_cell(loss: float = 0.0) -> wn.FECell:
    """A rod beside a water column, coupled at the nodes through pistons (u–p form).

    Two linear elements per cell (nodes 0, 1, 2), DOFs ``[u0, p0, u1, p1, u2, p2]``.  The
    fluid's matrices carry ``1/ρ_f`` (``∫∇p·∇q/ρ_f`` and ``∫pq/(ρ_f c²)``), so its
    equation gets the wall's normal acceleration as ``−ω² C_cᵀ u``; the structure sees the
    pressure as ``−C_c p``.  The coupling stands in ``K`` above the diagonal and in ``M``
    below it, so neither is symmetric.
    """
    L = 0.1
    EA, rhoA = 2e11 * 1e-3 * (1 + 1j * loss), 7850 * 1e-3
    rho_f, c_f, S, S_c = 1000.0, 1500.0, 1e-3, 2e-4
    ks = EA / L * np.array([[1, -1], [-1, 1]])
    ms = rhoA * L / 6 * np.array([[2, 1], [1, 2]])
    h = S / (rho_f * L) * np.array([[1, -1], [-1, 1]])
    q = S * L / (6 * rho_f * c_f**2) * np.array([[2, 1], [1, 2]])
    cc = S_c / 2 * np.eye(2)
    K = np.zeros((6, 6), complex)
    M = np.zeros((6, 6), complex)
    for e in range(2):
        u, p = [2 * e, 2 * e + 2], [2 * e + 1, 2 * e + 3]
        K[np.ix_(u, u)] += ks
        K[np.ix_(p, p)] += h
        K[np.ix_(u, p)] -= cc
        M[np.ix_(u, u)] += ms
        M[np.ix_(p, p)] += q
        M[np.ix_(p, u)] += cc.T
    return wn.FECell(K, M, [0, 1], [4, 5])


def pencil(Z):
    """``A``, ``B`` of ``B y = λ A y`` from ``Z`` (written out here, not imported)."""
    n = Z.shape[-1] // 2
    eye, zero = np.eye(n), np.zeros((n, n))
    A = np.block([[Z[:n, n:], zero], [Z[n:, n:], eye]])
    B = np.block([[-Z[:n, :n], eye], [-Z[n:, :n], zero]])
    return A, B


def condensed(cell: wn.FECell, omega: complex):
    """``Z`` at a (possibly complex) frequency by plain numpy condensation."""
    D = cell.K - omega**2 * cell.M + (0 if cell.C is None else 1j * omega * cell.C)
    b, i = np.r_[cell.left, cell.right], cell.interior
    if not i.size:
        return D[np.ix_(b, b)]
    return D[np.ix_(b, b)] - D[np.ix_(b, i)] @ np.linalg.solve(D[np.ix_(i, i)], D[np.ix_(i, b)])


def balanced_qz(cell: wn.FECell, omega: float):
    A, B = pencil(condensed(cell, omega))
    d = np.abs(np.diag(cell.K))[cell.left] + omega**2 * np.abs(np.diag(cell.M))[cell.left]
    col = np.r_[1 / np.sqrt(d), np.sqrt(d)]
    row = np.r_[1 / np.sqrt(d), 1 / np.sqrt(d)]
    return scipy.linalg.eig(row[:, None] * B * col, row[:, None] * A * col, right=False)


def relative_gap(ours, reference, floor=1e-2):
    ours = ours[np.abs(ours) >= floor]
    return max(np.min(np.abs(reference - lam)) / abs(lam) for lam in ours)


# --- pairing --------------------------------------------------------------------------------

def test_assignment_is_the_brute_force_optimum_for_five_pairs():
    rng = np.random.default_rng(1)
    cost = rng.random((60, 5, 5))
    cost[:, :, 0] *= 0.01          # every row's nearest column is 0: not a permutation
    best = _assign(cost)
    perms = np.array(list(itertools.permutations(range(5))))
    totals = cost[:, np.arange(5), perms].sum(-1)             # (60, 120)
    ours = np.take_along_axis(cost, best[..., None], -1)[..., 0].sum(-1)
    assert np.all(np.sort(best, -1) == np.arange(5))
    np.testing.assert_allclose(ours, totals.min(-1), rtol=1e-15, atol=0)


def test_a_47_dof_per_face_cell_splits_and_agrees_with_qz():
    cell = lattice_cell(47)
    omega = 2 * np.pi * np.array([3.0, 60.0, 900.0])
    waves = wn.fe_cell_waves(cell, omega)
    lam = waves.eigenvalues
    np.testing.assert_allclose(np.abs(lam[:, :47]) <= 1, True)
    for k, om in enumerate(omega):
        assert relative_gap(lam[k], balanced_qz(cell, om)) <= 1e-8


# --- memory ---------------------------------------------------------------------------------

def _peak_bytes(cell, count):
    omega = 2 * np.pi * np.logspace(0, 3, count)
    tracemalloc.start()
    for _, waves in cell_wave_chunks(cell, omega):
        waves.right_eigenvalues.copy()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


def test_peak_memory_does_not_grow_with_the_number_of_frequencies(monkeypatch):
    monkeypatch.setenv("WAVENB_MEMORY", "4M")
    cell = lattice_cell(12)
    small, large = _peak_bytes(cell, 40), _peak_bytes(cell, 800)
    assert large <= 1.5 * small, (small, large)


def test_a_cell_too_large_for_the_memory_says_its_size_and_what_fits(monkeypatch):
    monkeypatch.setattr(_memory, "available_memory", lambda: 10**5)
    with pytest.raises(MemoryError, match=r"cell with 36 DOFs \(12 per face\) needs about .* "
                                          r"GiB for one frequency.* fits up to about \d+ DOFs"):
        wn.fe_cell_waves(lattice_cell(12), np.array([10.0]))


def test_wavenb_memory_must_be_a_size(monkeypatch):
    monkeypatch.setenv("WAVENB_MEMORY", "lots")
    with pytest.raises(ValueError, match="WAVENB_MEMORY must be a positive size"):
        _memory.memory_budget()


# --- unsymmetric u–p cells ------------------------------------------------------------------

def test_a_u_p_cell_is_accepted_and_flagged_unsymmetric():
    cell = up_cell()
    assert not cell.symmetric
    assert lattice_cell(3).symmetric


@pytest.mark.parametrize("loss", [0.0, 1e-3])
def test_u_p_waves_are_reciprocal_pairs_and_agree_with_qz(loss):
    cell = up_cell(loss)
    omega = 2 * np.pi * np.array([50.0, 700.0, 4000.0])
    lam = wn.fe_cell_waves(cell, omega).eigenvalues
    np.testing.assert_allclose(lam[:, :2] * lam[:, 2:], 1.0, rtol=0, atol=1e-9)
    for k, om in enumerate(omega):
        assert relative_gap(lam[k], balanced_qz(cell, om)) <= 1e-9


def mp_eigenvalues(cell: wn.FECell, omega: complex, digits: int = 40):
    """Eigenvalues of the cell's pencil at a complex frequency, in ``digits``-digit mpmath."""
    import mpmath

    with mpmath.workdps(digits):
        w = mpmath.mpc(omega.real, omega.imag)
        D = mpmath.matrix(cell.K.tolist()) - w**2 * mpmath.matrix(cell.M.tolist())
        b, i = list(np.r_[cell.left, cell.right]), list(cell.interior)

        def sub(rows, cols):
            return mpmath.matrix([[D[r, c] for c in cols] for r in rows])

        Z = sub(b, b) - sub(b, i) * mpmath.inverse(sub(i, i)) * sub(i, b)
        n = len(b) // 2
        A, B = mpmath.zeros(2 * n), mpmath.zeros(2 * n)
        for r in range(n):
            for c in range(n):
                A[r, c], A[n + r, c] = Z[r, n + c], Z[n + r, n + c]
                B[r, c], B[n + r, c] = -Z[r, c], -Z[n + r, c]
            A[n + r, n + r] = B[r, n + r] = 1
        values = mpmath.eig(mpmath.inverse(A) * B, left=False, right=False)
        return np.array([complex(v) for v in values])


def test_undamped_u_p_waves_are_directed_by_causality():
    """Right-going waves are the ones that decay at ``ω(1 − jδ)`` (``s = jω + δω``)."""
    cell = up_cell(0.0)
    omega = 2 * np.pi * np.array([700.0, 4000.0])
    lam = wn.fe_cell_waves(cell, omega).eigenvalues
    assert np.all(np.abs(np.abs(lam) - 1) < 1e-9)           # all propagating, undamped
    for k, om in enumerate(omega):
        shifted = mp_eigenvalues(cell, om * (1 - 1e-4j))
        nearest = shifted[np.argmin(np.abs(shifted[:, None] - lam[k]), axis=0)]
        assert np.all(np.abs(nearest[:2]) < 1) and np.all(np.abs(nearest[2:]) > 1)
        assert relative_gap(lam[k], mp_eigenvalues(cell, om)) <= 1e-10


def test_u_p_chain_receptance_agrees_with_the_global_fe():
    chain = wn.FECellChain(up_cell(1e-3), 10)
    omega = 2 * np.pi * np.logspace(1, 3.5, 12)
    h = chain.receptance(omega)
    h_fe = fe_receptance(chain, omega)
    np.testing.assert_allclose(h, h_fe, rtol=1e-8, atol=0)


def test_power_weights_are_refused_for_a_u_p_cell():
    waves = wn.FECellChain(up_cell(1e-3), 3).waves(2 * np.pi * np.array([100.0]))
    with pytest.raises(ValueError, match="power weights need a symmetric cell"):
        waves.power_weights()


def test_a_non_reciprocal_cell_is_refused():
    cell = wn.FECell(np.array([[1.0, 2.0], [0.0, 1.0]]), np.eye(2), [0], [1])
    with pytest.raises(ValueError, match="not reciprocal pairs"):
        wn.fe_cell_waves(cell, 2 * np.pi * np.array([1.0]))


def test_the_chain_refuses_a_compensator_of_another_shape():
    chain = wn.FECellChain(lattice_cell(3), 2)
    omega = 2 * np.pi * np.array([10.0, 20.0])

    def wrong(s):
        return np.ones(s.shape + (1, 1))

    with pytest.raises(ValueError, match=r"one value per frequency.*got shape \(2, 1, 1\)"):
        chain.receptance(omega, wrong)


# --- inputs ---------------------------------------------------------------------------------

def test_a_small_npz_that_declares_huge_arrays_is_refused_before_reading(tmp_path, monkeypatch):
    path = tmp_path / "bomb.npz"
    np.savez_compressed(path, K=np.zeros((3000, 3000)), M=np.eye(2), left=[0], right=[1])
    assert path.stat().st_size < 1e6                        # 144 MB of zeros, compressed
    monkeypatch.setattr(_memory, "available_memory", lambda: 2**27)
    with pytest.raises(MemoryError, match=r"declares arrays of: 0.134 GiB .* can have 0.125"):
        wn.FECell.from_npz(path)


def test_a_matrix_market_file_declaring_a_huge_matrix_is_refused(tmp_path):
    big = tmp_path / "K.mtx"
    big.write_text("%%MatrixMarket matrix coordinate real general\n100000 100000 0\n")
    small = tmp_path / "M.mtx"
    small.write_text("%%MatrixMarket matrix coordinate real general\n2 2 0\n")
    with pytest.raises(MemoryError, match=r"K \(.*K.mtx'\) declares 100000 × 100000: 149 GiB"):
        wn.FECell.from_matrix_market(big, small, [0], [1])


def test_an_fe_export_without_faces_has_them_found_from_coordinates(tmp_path):
    """``coords`` (and ``fields``) in place of ``left``/``right``, as FE exports come."""
    x = np.array([0.0, 0.0, 1.0, 1.0, 2.0, 2.0])               # a 2-element rod, 2 fields
    fields = np.array(["u", "v"] * 3)
    K = np.zeros((6, 6))
    for e in range(2):
        for f in range(2):
            i, j = 2 * e + f, 2 * e + 2 + f
            K[np.ix_([i, j], [i, j])] += 1e6 * (1 + f) * np.array([[1, -1], [-1, 1]])
    path = tmp_path / "export.npz"
    order = np.array([4, 1, 0, 5, 3, 2])                        # DOFs in any order
    np.savez(path, K=K[np.ix_(order, order)], M=np.eye(6), coords=x[order][None, :],
             fields=fields[order])
    cell = wn.FECell.from_npz(path)
    assert cell.left.tolist() == [1, 2] and cell.right.tolist() == [3, 0]   # v, u at x = 0, 2
    np.testing.assert_array_equal(cell.interior, [4, 5])


# --- executors ------------------------------------------------------------------------------

@pytest.mark.parametrize("pool", ["thread", "process"])
def test_a_sweep_on_an_executor_gives_the_same_numbers(pool, monkeypatch):
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

    monkeypatch.setenv("WAVENB_MEMORY", "1M")                 # several chunks
    chain = wn.FECellChain(up_cell(1e-3), 6)
    omega = 2 * np.pi * np.geomspace(5.0, 5e3, 300)
    assert len(frequency_plan(chain.cell, omega.size)) > 1
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wn.waves.WaveConditioningWarning)
        here = chain.receptance(omega)
        waves_here = wn.fe_cell_waves(chain.cell, omega).eigenvalues
        kind = ThreadPoolExecutor if pool == "thread" else ProcessPoolExecutor
        with kind(2) as executor:
            there = chain.receptance(omega, executor=executor)
            waves_there = wn.fe_cell_waves(chain.cell, omega, executor=executor).eigenvalues
    np.testing.assert_array_equal(there, here)
    np.testing.assert_array_equal(waves_there, waves_here)


def test_an_executor_needs_a_submit_method():
    with pytest.raises(ValueError, match="executor must have a submit method"):
        wn.FECellChain(lattice_cell(3), 2).receptance(np.array([10.0]), executor=object())
