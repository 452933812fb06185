"""A cell from any FE matrices, its n wave pairs, chains of it, and the frame cell."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.io
import sympy as sp

import wavenb as wn
from wavenb.structures.fe import (
    fe_chain_matrices,
    fe_face_receptance,
    fe_receptance,
)
from wavenb.symbolic import frame as sym_frame

FRAME = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2, eps=1e-3)
SUPPORT = np.diag([1.0e6, 1.0e5, 1.0e5])
ANGLE = np.deg2rad(20.0)
BEAM = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)


def beam_cell(support=None):
    return wn.FECell(wn.stiffness_matrix(BEAM), wn.mass_matrix(BEAM), [0, 1], [2, 3],
                     support=support)


# -- item 1: the cell and its validation ------------------------------------------------------

def test_condensation_gives_the_element_product():
    half = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.2, eps=1e-7)
    K = np.zeros((6, 6), complex)
    M = np.zeros((6, 6))
    for e in (0, 2):
        K[e:e + 4, e:e + 4] += wn.stiffness_matrix(half)
        M[e:e + 4, e:e + 4] += wn.mass_matrix(half)
    # interior DOFs in the middle of the index range, faces permuted: the partition is general
    cell = wn.FECell(K, M, left=[0, 1], right=[4, 5])
    omega = 2 * np.pi * np.geomspace(1, 1e4, 50)
    T2 = np.linalg.matrix_power(wn.transfer_matrix(omega, half), 2)
    T = cell.transfer_matrix(omega)
    assert T.shape == (50, 4, 4)
    assert np.allclose(T, T2, rtol=1e-7, atol=1e-9 * np.abs(T2).max())
    # the block formula for any n equals the generated 4x4 closed form used for n = 2
    from wavenb.model.cells import _block_transfer

    Z = wn.model.impedance(omega, BEAM)
    assert np.allclose(_block_transfer(Z), wn.model.transfer_from_impedance(Z), rtol=1e-9, atol=0)
    with pytest.raises(ValueError, match=r"Z must have shape \(\.\.\., 2n, 2n\)"):
        wn.model.transfer_from_impedance(np.ones((3, 3)))


def test_viscous_damping_adds_j_omega_c():
    K = np.array([[2.0, -1.0], [-1.0, 2.0]]) * 1e4
    C = np.array([[3.0, 0.0], [0.0, 1.0]])
    cell = wn.FECell(K, np.eye(2), [0], [1], C=C)
    om = np.array([0.0, 7.0])
    D = cell.dynamic_stiffness(om)
    assert np.allclose(D[1], K - 49 * np.eye(2) + 7j * C, rtol=0, atol=1e-12)


@pytest.mark.parametrize("kwargs, match", [
    (dict(K=np.ones((2, 3))), "K must be a non-empty square"),
    (dict(M=np.eye(3)), r"M must have the size of K"),
    (dict(K=np.array([[1.0, np.nan], [np.nan, 1.0]])), "K must be finite"),
    (dict(left=[0], right=[0]), "disjoint"),
    (dict(left=[0, 1], right=[1]), "left must index DOFs|equal length|disjoint"),
    (dict(left=[2], right=[1]), "left must index DOFs 0"),
    (dict(left=[0.5], right=[1]), "left must hold integer"),
    (dict(right=[[1]]), "right must be a non-empty 1-D"),
    (dict(support=np.eye(2)), r"support must be 1 × 1"),
    (dict(K=np.array([["a", "b"], ["c", "d"]])), "K must be a square numeric"),
])
def test_validation_names_the_argument(kwargs, match):
    base = dict(K=np.array([[1.0, -1.0], [-1.0, 1.0]]), M=np.eye(2), left=[0], right=[1])
    base.update(kwargs)
    with pytest.raises(ValueError, match=match):
        wn.FECell(**base)


def test_unequal_faces_are_rejected():
    with pytest.raises(ValueError, match="equal length"):
        wn.FECell(np.eye(3), np.eye(3), [0, 1], [2])


def test_npz_and_matrix_market_round_trip(tmp_path):
    cell = wn.zigzag_cell(FRAME, ANGLE, support=SUPPORT)
    path = tmp_path / "cell.npz"
    cell.save_npz(path)
    back = wn.FECell.from_npz(path)
    assert np.array_equal(back.K, cell.K) and np.array_equal(back.support, cell.support)
    np.savez(tmp_path / "bad.npz", K=cell.K, M=cell.M, left=cell.left)
    with pytest.raises(ValueError, match="lacks the key.*right"):
        wn.FECell.from_npz(tmp_path / "bad.npz")
    np.savez(tmp_path / "extra.npz", K=cell.K, M=cell.M, left=cell.left, right=cell.right,
             stiffness=cell.K)
    with pytest.raises(ValueError, match="unknown key.*stiffness"):
        wn.FECell.from_npz(tmp_path / "extra.npz")
    with pytest.raises(ValueError, match="does not exist"):
        wn.FECell.from_npz(tmp_path / "none.npz")
    (tmp_path / "junk.npz").write_text("not a zip")
    with pytest.raises(ValueError, match="not a readable .npz"):
        wn.FECell.from_npz(tmp_path / "junk.npz")
    scipy.io.mmwrite(str(tmp_path / "K.mtx"), cell.K)
    scipy.io.mmwrite(str(tmp_path / "M.mtx"), cell.M)
    mm = wn.FECell.from_matrix_market(tmp_path / "K.mtx", tmp_path / "M.mtx", cell.left,
                                      cell.right, support=SUPPORT)
    om = 2 * np.pi * np.array([30.0, 3000.0])
    assert np.allclose(mm.impedance(om), cell.impedance(om), rtol=1e-14, atol=0)
    with pytest.raises(ValueError, match="K: cannot read Matrix Market"):
        wn.FECell.from_matrix_market(tmp_path / "junk.npz", tmp_path / "M.mtx", [0], [1])


# -- item 2: the general split -------------------------------------------------------------

def test_straight_frame_dispersion_matches_continuous_theory():
    frame = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2)
    cell = wn.zigzag_cell(frame, 0.0)
    om = 2 * np.pi * np.array([5.0, 20.0, 50.0])
    w = wn.fe_cell_waves(cell, om)
    L = 2 * frame.length
    k_rod = om * np.sqrt(frame.rhoA / frame.EA)
    k_bend = (om**2 * frame.rhoA / frame.EI) ** 0.25
    lam = w.right_eigenvalues
    # decreasing modulus: the two propagating waves (|λ| = 1) first, then the evanescent one
    assert np.allclose(np.abs(lam[:, :2]), 1.0, rtol=0, atol=1e-9)
    phases = np.sort(-np.angle(lam[:, :2]), axis=-1)
    assert np.allclose(phases[:, 0], k_rod * L, rtol=1e-5, atol=0)
    assert np.allclose(phases[:, 1], k_bend * L, rtol=1e-4, atol=0)
    assert np.allclose(np.abs(lam[:, 2]), np.exp(-k_bend * L), rtol=1e-4, atol=0)
    # partners are 1/λ, eigenvectors right, scaling: unit displacement norm, max entry real > 0
    assert np.allclose(w.eigenvalues[:, :3] * w.eigenvalues[:, 3:], 1, rtol=0, atol=1e-9)
    T = cell.transfer_matrix(om)
    assert np.allclose(T @ w.Y, w.Y * w.eigenvalues[:, None, :], rtol=0,
                       atol=1e-8 * np.abs(T @ w.Y).max())
    q = w.Y[:, :3, :]
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, rtol=0, atol=1e-12)
    big = np.take_along_axis(q, np.argmax(np.abs(q), axis=1)[:, None, :], axis=1)
    assert np.allclose(big.imag, 0, atol=1e-12) and np.all(big.real > 0)


def test_repeated_eigenvalues_split_into_pairs():
    # two identical, uncoupled beam cells side by side: every eigenvalue is double
    Kb, Mb = wn.stiffness_matrix(BEAM), wn.mass_matrix(BEAM)
    K = np.zeros((8, 8), complex)
    M = np.zeros((8, 8))
    K[:4, :4], K[4:, 4:] = Kb, Kb
    M[:4, :4], M[4:, 4:] = Mb, Mb
    cell = wn.FECell(K, M, left=[0, 1, 4, 5], right=[2, 3, 6, 7])
    om = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    w = wn.fe_cell_waves(cell, om)
    single = wn.element_waves(om, BEAM).right_eigenvalues
    lam = w.right_eigenvalues
    assert np.allclose(lam[:, [0, 1]], single[:, [0]], rtol=1e-8, atol=0)
    assert np.allclose(lam[:, [2, 3]], single[:, [1]], rtol=1e-8, atol=0)
    assert np.allclose(w.eigenvalues[:, :4] * w.eigenvalues[:, 4:], 1, rtol=0, atol=1e-9)
    assert np.all(np.isfinite(w.condition)) and np.all(w.condition < 1e4)
    assert np.linalg.cond(w.Y).max() < 1e12      # a basis despite the double eigenvalues


def test_split_is_checked_for_symplectic_orthogonality():
    from wavenb.waves.general import PAIR_ORTHOGONALITY, _check_pairs_orthogonal

    cell = wn.zigzag_cell(FRAME, ANGLE)
    om = 2 * np.pi * np.geomspace(1.0, 1e4, 200)
    w = wn.fe_cell_waves(cell, om)
    _check_pairs_orthogonal(w.Y, w.eigenvalues, om)      # the refined split passes
    bad = w.Y.copy()
    bad[7, :, 1] += 1e-4 * np.abs(bad[7]).max() * bad[7, :, 2] / np.abs(bad[7, :, 2]).max()
    with pytest.raises(ValueError, match=r"not symplectic .* at 1 frequencies, first f = "):
        _check_pairs_orthogonal(bad, w.eigenvalues, om)
    assert PAIR_ORTHOGONALITY == 1e-6
    # without refinement the split of T itself is checked (decompose), and fails at low kL
    with pytest.raises(ValueError, match="T is not symplectic"):
        wn.fe_cell_waves(cell, 2 * np.pi * np.array([1.0]), refine=False)


def test_real_jordan_form_for_a_chosen_pair():
    cell = wn.zigzag_cell(FRAME, ANGLE)
    om = 2 * np.pi * np.array([100.0, 400.0])
    w = wn.fe_cell_waves(cell, om)
    pairs = [(1, 2)]
    Q = wn.real_jordan_pairs(3, pairs)
    Yt = w.Y @ Q
    L = np.linalg.solve(Yt, cell.transfer_matrix(om) @ Yt)
    Et = wn.waves.real_jordan_pair_blocks(w.right_eigenvalues, pairs)
    assert np.allclose(L[:, :3, :3], Et, rtol=0, atol=1e-8)
    assert np.allclose(L[:, :3, 3:], 0, atol=1e-8)
    assert np.allclose(wn.real_jordan_pairs(2, [(0, 1)]), wn.conventions.real_jordan_matrix(2),
                       atol=0)
    with pytest.raises(ValueError, match="pairs must be disjoint"):
        wn.real_jordan_pairs(3, [(0, 1), (1, 2)])


def test_conjugate_pairs_are_detected_two_pairs_and_a_real_wave():
    rng = np.random.default_rng(3)
    a, b = 0.8 * np.exp(-0.4j), 0.3 * np.exp(1.1j)
    lam = np.array([a, 0.45, b, np.conj(a), np.conj(b)])
    perm = rng.permutation(5)
    partner = wn.waves.conjugate_partners(lam[perm])
    got = {frozenset((int(perm[k]), int(perm[partner[k]]))) for k in range(5)}
    assert got == {frozenset((0, 3)), frozenset((2, 4)), frozenset((1,))}
    # the detected blocks are real, and the similarity Q⁻¹ diag(λ) Q gives them exactly
    E = wn.waves.real_jordan_pair_blocks(lam)
    assert np.allclose(E.imag, 0, atol=1e-15)
    Q = wn.real_jordan_pairs(5, right_eigenvalues=lam)[:5, :5]
    assert np.allclose(np.linalg.solve(Q, np.diag(lam) @ Q), E, rtol=0, atol=1e-15)
    # explicit pairs give the same matrices; their order is kept ((3, 0): wave 3 first)
    assert np.array_equal(wn.real_jordan_pairs(5, [(0, 3), (2, 4)])[:5, :5], Q)
    Q30 = wn.real_jordan_pairs(5, [(3, 0)])
    assert Q30[3, 3] == 1 and Q30[3, 0] == 1j and Q30[0, 3] == 1 and Q30[0, 0] == -1j
    E30 = wn.waves.real_jordan_pair_blocks(lam, [(3, 0)])
    assert np.allclose(np.linalg.solve(Q30[:5, :5], np.diag(lam) @ Q30[:5, :5]), E30,
                       rtol=0, atol=1e-15)
    # batched: the pairing may change from one frequency to the next
    batch = np.array([lam, [a, np.conj(a), 0.45, b, 0.2]])
    assert wn.waves.conjugate_partners(batch).tolist() == [[3, 1, 4, 0, 2], [1, 0, 2, 3, 4]]
    assert wn.real_jordan_pairs(5, right_eigenvalues=batch).shape == (2, 10, 10)


def test_conjugate_detection_near_degenerate_and_at_the_tolerance():
    a = 0.7 * np.exp(-0.5j)
    d = 1e-11
    # two nearly equal conjugate pairs: each wave takes its own conjugate, not the neighbour's
    lam = np.array([a, a * (1 + d), np.conj(a) * (1 + d), np.conj(a)])
    assert wn.waves.conjugate_partners(lam).tolist() == [3, 2, 1, 0]
    # a partner off by 1e-10 relative pairs at the default tolerance, one off by 1e-6 does not
    assert wn.waves.conjugate_partners(np.array([a, np.conj(a) * (1 + 1e-10)])).tolist() == [1, 0]
    assert wn.waves.conjugate_partners(np.array([a, np.conj(a) * (1 + 1e-6)])).tolist() == [0, 1]
    assert wn.waves.conjugate_partners(np.array([a, np.conj(a) * (1 + 1e-6)]), rtol=1e-5).tolist() \
        == [1, 0]
    # equal real eigenvalues are their own conjugates but stay 1 × 1
    assert wn.waves.conjugate_partners(np.array([0.5, 0.5, 0.5 + 1e-12j])).tolist() == [0, 1, 2]
    # a complex wave without its conjugate stays 1 × 1 (its block stays complex)
    E = wn.waves.real_jordan_pair_blocks(np.array([a, 0.3]))
    assert np.array_equal(E, np.diag([a, 0.3]))


@pytest.mark.parametrize("call, match", [
    (lambda: wn.real_jordan_pairs(3), "give pairs, or right_eigenvalues"),
    (lambda: wn.real_jordan_pairs(3, right_eigenvalues=np.ones(2)),
     r"right_eigenvalues must have p = 3 entries"),
    (lambda: wn.real_jordan_pairs(3, [(0, 3)]), "pairs must be disjoint pairs"),
    (lambda: wn.real_jordan_pairs(3, (0, 1)), "pairs must be index pairs"),
    (lambda: wn.real_jordan_pairs(3, 5), "pairs must be a sequence of index pairs"),
    (lambda: wn.waves.real_jordan_pair_blocks(np.ones(3), [(1, 1)]),
     "pairs must be disjoint pairs"),
    (lambda: wn.waves.real_jordan_pair_blocks(np.array([np.nan, 1.0])),
     "right_eigenvalues must be"),
    (lambda: wn.waves.conjugate_partners(np.ones(3), rtol=1.5), r"rtol must be in \[0, 1\)"),
    (lambda: wn.waves.conjugate_partners(np.array([])), "right_eigenvalues must be a non-empty"),
])
def test_pair_arguments_are_validated(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# -- item 3: the frame, chains, the global FE ------------------------------------------------

def test_frame_matrices_from_sympy_are_the_generated_ones():
    phi = 0.37
    subs = {sym_frame.d.l: FRAME.length, sym_frame.EA: FRAME.EA, sym_frame.d.EI: FRAME.EI,
            sym_frame.d.eps: FRAME.eps, sym_frame.d.rhoA: FRAME.rhoA,
            sym_frame.c: np.cos(phi), sym_frame.s: np.sin(phi)}
    K_sym = np.array(sym_frame.global_stiffness_matrix().subs(subs).evalf(), dtype=complex)
    M_sym = np.array(sym_frame.global_mass_matrix().subs(subs).evalf(), dtype=float)
    K, M = wn.model.frame_element_matrices(FRAME, phi)
    assert np.allclose(K, K_sym, rtol=1e-12, atol=1e-12 * np.abs(K).max())
    assert np.allclose(M, M_sym, rtol=1e-12, atol=1e-12 * np.abs(M).max())
    # rigid rotation about node 1 costs no force, at any angle
    c, s = np.cos(phi), np.sin(phi)
    l_ = FRAME.length
    rot = np.array([0, 0, 1, -l_ * s, l_ * c, 1])
    assert np.allclose(K @ rot, 0, atol=1e-9 * np.abs(K).max())
    assert sp.simplify(sym_frame.local_stiffness_matrix()[0, 0]
                       - (1 + sp.I * sym_frame.d.eps) * sym_frame.EA / sym_frame.d.l) == 0


def _away_from_zeros(h):
    """Mask of frequencies where |h| is within a factor 100 of its local (±10 point) peak."""
    a = np.abs(h)
    pad = np.pad(a, 10, mode="edge")
    local = np.max(np.lib.stride_tricks.sliding_window_view(pad, 21), axis=-1)
    return a >= 1e-2 * local


def _resonances(chain, f_max=1e4):
    """Undamped natural frequencies of the chain below ``f_max`` (rad/s): the peaks."""
    import scipy.linalg

    K, M, _ = fe_chain_matrices(chain)
    w = np.sort(np.sqrt(scipy.linalg.eigvals(K.real, M.real).real))
    return w[w < 2 * np.pi * f_max]


def test_zigzag_chain_by_waves_matches_the_global_fe():
    cell = wn.zigzag_cell(FRAME, ANGLE, support=SUPPORT)
    chain = wn.FECellChain(cell, 10)
    om = 2 * np.pi * np.geomspace(1, 1e4, 400)
    h = chain.receptance(om)
    h_fe = fe_receptance(chain, om)          # refined: exact for the double data
    ok = _away_from_zeros(h_fe)
    assert ok.mean() > 0.9
    assert np.max(np.abs(h - h_fe)[ok] / np.abs(h_fe[ok])) <= 1e-9
    assert np.median(np.abs(h - h_fe)[ok] / np.abs(h_fe[ok])) <= 1e-12
    assert np.max(np.abs(h - h_fe)) <= 1e-9 * np.max(np.abs(h_fe))
    # and on every resonance peak, where the loss factor amplifies every rounding
    peaks = _resonances(chain)
    assert peaks.size > 30
    h_pk, h_pk_fe = chain.receptance(peaks), fe_receptance(chain, peaks)
    assert np.max(np.abs(h_pk - h_pk_fe) / np.abs(h_pk_fe)) <= 1e-9
    # the whole face receptance matrix is symmetric (reciprocity)
    H = chain.waves(om[::40]).face_receptance()
    assert np.allclose(H, H.swapaxes(-1, -2), rtol=0, atol=1e-8 * np.abs(H).max())


def test_refined_global_fe_is_the_30_digit_solution_at_the_resonances():
    cell = wn.zigzag_cell(FRAME, ANGLE, support=SUPPORT)
    chain = wn.FECellChain(cell, 10)
    peaks = _resonances(chain)[[0, 1, 4, 20]]
    h = fe_receptance(chain, peaks)
    exact = np.array([_mp_receptance(chain, w) for w in peaks])
    # the refined solve is the exact solution rounded: within one rounding of each part
    assert np.all(np.abs(h - exact) <= 2.3e-16 * np.abs(exact))
    # a single double LU is not, at the first (least damped) resonance
    plain = fe_receptance(chain, peaks[:1], refine=False)
    assert abs(plain[0] - exact[0]) > 1e3 * abs(h[0] - exact[0])
    # the closed loop (a compensator in D) and several right-hand sides, the same way
    P = wn.control.diagonal_fractional([-2.0e5, -3.0e5, -1.5e4], [1.0, 1.0, 1.0])
    H = fe_face_receptance(chain, peaks[:2], P)
    H_plain = fe_face_receptance(chain, peaks[:2], P, refine=False)
    assert np.allclose(H, H_plain, rtol=0, atol=1e-9 * np.abs(H).max())
    assert np.allclose(H, H.swapaxes(-1, -2), rtol=0, atol=1e-15 * np.abs(H).max())


def test_refinement_that_cannot_converge_warns():
    cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(2), [0], [1])
    chain = wn.FECellChain(cell, 2)
    K, M, _ = fe_chain_matrices(chain)
    import scipy.linalg

    w0 = np.sqrt(np.sort(scipy.linalg.eigvalsh(K.real, M.real))[0])   # D singular to round-off
    with pytest.warns(RuntimeWarning, match="refinement of the global FE did not converge"):
        fe_receptance(chain, np.array([w0]))


def _mp_receptance(chain, omega):
    """Receptance of DOF 0 by the global FE in 30-digit arithmetic (mpmath)."""
    import mpmath as mp

    from wavenb.reference.extended import mp_dynamic_stiffness, mp_solve

    K, M, _ = fe_chain_matrices(chain)
    with mp.workdps(30):
        D = mp_dynamic_stiffness(K, M, omega)
        return complex(mp_solve(D, [1] + [0] * (K.shape[0] - 1))[0])


def test_waves_stay_accurate_where_the_face_coupling_is_nearly_singular():
    # At this frequency Z_lr of the cell has condition ~5e7: T = A⁻¹B is huge, and the
    # eigenvectors of T alone give the receptance to ~1e-9 only; the pencil (Cayley) refinement
    # restores it.  Reference: the global FE in 30-digit arithmetic.
    cell = wn.zigzag_cell(FRAME, ANGLE, support=SUPPORT)
    chain = wn.FECellChain(cell, 10)
    om = np.array([2 * np.pi * 6789.4068])
    Z = cell.impedance(om)[0]
    assert np.linalg.cond(Z[:3, 3:]) > 1e7
    exact = _mp_receptance(chain, om[0])
    assert abs(chain.receptance(om)[0] - exact) <= 1e-11 * abs(exact)
    assert abs(fe_receptance(chain, om)[0] - exact) <= 1e-12 * abs(exact)


def test_beam_as_general_cell_reproduces_the_multispan_beam():
    support = wn.SupportParameters(k1=1.0e5, k2=1.0e5)
    om = 2 * np.pi * np.geomspace(1, 1e4, 300)
    h = wn.FECellChain(beam_cell(np.diag([1e5, 1e5])), 10).receptance(om)
    h_beam = wn.MultiSpanBeam(10, BEAM, support).receptance(om)
    assert np.allclose(h, h_beam, rtol=1e-8, atol=0)
    P = lambda s: -2.3e3 * s**1.5  # noqa: E731
    chain = wn.FECellChain(beam_cell(np.diag([1e5, 1e5])), 10)
    assert np.allclose(chain.receptance(om, P), wn.MultiSpanBeam(10, BEAM, support)
                       .receptance(om, P), rtol=1e-8, atol=0)
    assert np.allclose(chain.receptance(om, P), fe_receptance(chain, om, P),
                       rtol=1e-8, atol=0)


def test_global_fe_assembly_shares_faces_and_clamps_the_last():
    cell = wn.zigzag_cell(FRAME, ANGLE, support=SUPPORT)
    K, M, C = fe_chain_matrices(wn.FECellChain(cell, 3))
    assert K.shape == (3 * 3 + 3 * 3, 3 * 3 + 3 * 3)
    # face 1 gets the right face of cell 1, the left face of cell 2 and the support
    expect = cell.K[6:, 6:] + cell.K[:3, :3] + SUPPORT
    assert np.allclose(K[3:6, 3:6], expect, rtol=0, atol=1e-9 * np.abs(K).max())
    assert np.allclose(K, K.T, atol=0) and not np.any(C)


def test_long_chains_by_repeated_squaring_match_the_global_fe():
    cell = wn.zigzag_cell(FRAME, ANGLE, support=SUPPORT)
    om = 2 * np.pi * np.geomspace(1, 1e4, 30)
    for n in (37, 64):                       # odd and power-of-two chains
        chain = wn.FECellChain(cell, n)
        h, h_fe = chain.receptance(om), fe_receptance(chain, om)
        ok = _away_from_zeros(h_fe)
        assert np.max(np.abs(h - h_fe)[ok] / np.abs(h_fe[ok])) <= 1e-9
    assert np.all(np.isfinite(wn.FECellChain(cell, 100_000).receptance(om)))


def _independent_receptance(chain, omega, digits=30):
    """``(K − ω²M + jωC)⁻¹₀₀`` of the chain's global FE, built and solved in mpmath here.

    The reference shares nothing with the code it checks beyond the assembled matrices (plain
    additions of the cell's entries): not the double-double dynamic stiffness of
    :mod:`wavenb._doubledouble`, not the refined solve, not :mod:`wavenb.reference`
    (issue 28, item 12).
    """
    import mpmath as mp

    K, M, C = fe_chain_matrices(chain)
    n = K.shape[0]
    with mp.workdps(digits):
        w = mp.mpf(float(omega))
        D = mp.matrix(n, n)
        for i in range(n):
            for j in range(n):
                k, m, c = complex(K[i, j]), complex(M[i, j]), complex(C[i, j])
                D[i, j] = (mp.mpc(k.real, k.imag) - w**2 * mp.mpc(m.real, m.imag)
                           + mp.mpc(0, 1) * w * mp.mpc(c.real, c.imag))
        rhs = mp.matrix([1] + [0] * (n - 1))
        return complex(mp.lu_solve(D, rhs)[0])


def test_viscous_c_reaches_the_wave_model_and_the_fe_reference():
    """A cell with viscous ``C``: the waves and the refined global FE against a reference that
    does not use the double-double helper both of them use."""
    base = wn.zigzag_cell(FRAME, ANGLE, support=SUPPORT)
    C = 2e-5 * base.K.real + 0.3 * base.M
    cell = wn.FECell(base.K, base.M, base.left, base.right, C=C, support=SUPPORT)
    chain = wn.FECellChain(cell, 4)
    om = np.concatenate([2 * np.pi * np.array([3.0, 170.0, 2500.0]), _resonances(chain)[:2]])
    exact = np.array([_independent_receptance(chain, w) for w in om])
    undamped = fe_receptance(wn.FECellChain(base, 4), om)
    assert np.all(np.abs(undamped - exact) > 1e-4 * np.abs(exact))  # C matters here
    assert np.all(np.abs(chain.receptance(om) - exact) <= 1e-9 * np.abs(exact))
    assert np.all(np.abs(fe_receptance(chain, om) - exact) <= 1e-12 * np.abs(exact))
