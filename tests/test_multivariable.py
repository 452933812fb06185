"""Control at a general boundary: p actuators, q sensors, a diagonal fractional P."""

from __future__ import annotations

import numpy as np
import pytest

import wavenb as wn
from wavenb.analysis.stability import nyquist_count
from wavenb.structures.fe import (
    fe_face_receptance,
    fe_poles,
    fe_return_difference,
)

SUPPORT = np.diag([1.0e6, 1.0e5, 1.0e5])
ANGLE = np.deg2rad(20.0)
FRAME = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2, eps=1e-3)
CHAIN = wn.FECellChain(wn.zigzag_cell(FRAME, ANGLE, support=SUPPORT), 10)
OMEGA = 2 * np.pi * np.geomspace(10, 2000, 60)


@pytest.fixture(scope="module")
def waves():
    return CHAIN.waves(OMEGA)


def test_boundary_relations_reproduce_the_face_state(waves):
    rng = np.random.default_rng(1)
    B = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])     # force X and moment
    C = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])       # displacement Y and rotation
    for basis in (None, wn.real_jordan_pairs(3, [(1, 2)])):
        rel = waves.boundary(B, C, basis)
        a = rng.normal(size=3) + 1j * rng.normal(size=3)
        u = rng.normal(size=2)
        b = rel.S_tilde @ a + rel.V @ u
        Y = waves.decomposition.Y if basis is None else waves.decomposition.Y @ basis
        state = Y @ np.concatenate([b, np.broadcast_to(a, b.shape)], axis=-1)[..., None]
        f = state[..., 3:, 0]
        # f = N_b b + N_a a cancels to B u: the error scales with the terms, ‖N‖ |w|
        scale = np.abs(Y[..., 3:, :]).max() * max(np.abs(a).max(), np.abs(b).max())
        assert np.allclose(f, (B @ u)[None], rtol=0, atol=1e-12 * scale)
        y = rel.J @ a + rel.G @ u
        assert np.allclose(y, state[..., :3, 0] @ C.T, rtol=1e-8, atol=0)


def test_lossless_free_end_reflects_all_propagating_power():
    frame = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2)
    w = wn.FECellChain(wn.zigzag_cell(frame, ANGLE, support=SUPPORT), 10).waves(OMEGA)
    rel = w.boundary(np.eye(3), np.eye(3))
    W_out, W_in = w.power_weights()
    r = W_out @ rel.S_tilde @ W_in
    prop = np.diagonal(W_out, axis1=1, axis2=2) > 0
    assert np.all(prop.sum(axis=1) == 2)
    for k in range(OMEGA.size):
        idx = np.flatnonzero(prop[k])
        block = r[k][np.ix_(idx, idx)]
        assert np.allclose(block.conj().T @ block, np.eye(idx.size), rtol=0, atol=1e-8)


def test_closed_loop_face_receptance_matches_the_global_fe(waves):
    P = wn.control.diagonal_fractional([-2.0e6, -8.7e3, -4.4e4], [0.77, 1.26, 0.72])
    H = waves.face_receptance()
    H_cl = wn.control.closed_loop_face_receptance(H, P(1j * OMEGA))
    H_fe = fe_face_receptance(CHAIN, OMEGA, P)
    assert np.allclose(H_cl, H_fe, rtol=0, atol=1e-8 * np.abs(H_fe).max())
    # and eq. (26) with P = 0 is the open-loop scattering, for any shapes
    rel = waves.boundary(np.eye(3), np.eye(3))
    zero = np.zeros((OMEGA.size, 3, 3))
    D = wn.closed_loop_map(rel.S_tilde, rel.V, rel.J, rel.G, zero)
    assert np.array_equal(D[:, :3], rel.S_tilde)


def test_numeric_hinf_design_is_absorbing_and_stable(waves):
    rel = waves.boundary(np.eye(3), np.eye(3))
    W_out, W_in = waves.power_weights()
    design = wn.control.design_diagonal_hinf(1j * OMEGA, rel.S_tilde, rel.V, rel.J, rel.G,
                                     [-4.6e5, -2.3e3, -1.6e5], [1.0, 1.5, 0.5], W_out, W_in)
    assert design.open_loop == pytest.approx(1.0, abs=2e-3)
    assert design.hinf < 0.6
    assert np.all(design.gains < 0) and np.all((design.exponents > 0) & (design.exponents < 2))
    assert np.all(wn.control.channel_power_sign(design.gains, design.exponents) < 0)
    norms = wn.control.reflection_norm(rel.S_tilde, rel.V, rel.J, rel.G,
                               design.compensator(1j * OMEGA), W_out, W_in)
    assert norms.max() == pytest.approx(design.hinf, rel=1e-12)
    # stability of the closed loop on a viscously damped twin (hysteresis has no s-domain)
    frame0 = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2)
    c0 = wn.zigzag_cell(frame0, ANGLE, support=SUPPORT)
    beta = 1e-3 / (2 * np.pi * 500.0)
    viscous = wn.FECellChain(wn.FECell(c0.K, c0.M, c0.left, c0.right, C=beta * c0.K.real,
                                       support=SUPPORT), 10)
    poles = fe_poles(viscous)
    assert poles.real.max() < 0
    stable = nyquist_count(fe_return_difference(viscous, design.compensator),
                           1e-2, 1e9, poles=poles)
    assert stable.valid and stable.count == 0
    flipped = wn.control.diagonal_fractional(-design.gains, design.exponents)
    unstable = nyquist_count(fe_return_difference(viscous, flipped), 1e-2, 1e9,
                             poles=poles)
    assert unstable.valid and unstable.count > 0


def test_return_difference_needs_a_laplace_model():
    with pytest.raises(ValueError, match="needs real K, M, C"):
        fe_return_difference(CHAIN, wn.control.diagonal_fractional([-1.0] * 3, [1.0] * 3))


@pytest.mark.parametrize("gains, exponents, match", [
    ([1.0, np.nan], [1.0, 1.0], "gains"),
    ([1.0, 2.0], [1.0], "equal length"),
])
def test_diagonal_fractional_validates(gains, exponents, match):
    with pytest.raises(ValueError, match=match):
        wn.control.diagonal_fractional(gains, exponents)


def test_design_rejects_non_absorbing_starts(waves):
    rel = waves.boundary(np.eye(3), np.eye(3))
    args = (1j * OMEGA, rel.S_tilde, rel.V, rel.J, rel.G)
    with pytest.raises(ValueError, match="gains0 must be negative"):
        wn.control.design_diagonal_hinf(*args, [1.0, -1.0, -1.0], [1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"exponents0 must lie in \(0, 2\)"):
        wn.control.design_diagonal_hinf(*args, [-1.0, -1.0, -1.0], [1.0, 2.0, 1.0])


@pytest.mark.parametrize("shape", [(1, 2), (2, 1), (1, 1), (2, 2), (3, 3), (2, 3), (5, 2),
                                   (3, 4)])
@pytest.mark.parametrize("scale", [1.0, 1e-200, 1e200])
def test_sigma_max_is_the_svd_to_a_few_ulps(shape, scale):
    # sigma_max has closed forms for a row, a column and two rows or columns, LAPACK's SVD
    # beyond
    rng = np.random.default_rng(sum(shape))
    D = scale * (rng.standard_normal((500, *shape)) + 1j * rng.standard_normal((500, *shape)))
    D[0] = 0.0
    got = wn.control.sigma_max(D)
    want = np.linalg.svd(D, compute_uv=False)[..., 0]
    assert got[0] == 0.0
    np.testing.assert_allclose(got[1:], want[1:], rtol=8 * np.finfo(float).eps, atol=0)


def test_sigma_max_where_the_singular_values_meet():
    # equal singular values (a unitary matrix, the lossless free end) lose nothing
    U = np.array([[1.0, 1.0j], [1.0j, 1.0]]) / np.sqrt(2.0)
    rot = np.array([[np.cos(0.3), -np.sin(0.3)], [np.sin(0.3), np.cos(0.3)]])
    batch = np.stack([U, rot, 3.0 * rot, np.eye(2)])
    np.testing.assert_allclose(wn.control.sigma_max(batch), [1.0, 1.0, 3.0, 1.0],
                               rtol=4 * np.finfo(float).eps, atol=0)


def test_reflection_norm_names_a_non_finite_weight():
    one = np.ones((2, 1, 1), complex)
    for name in ("W_out", "W_in"):
        bad = {name: np.full((2, 1, 1), np.nan)}
        with pytest.raises(ValueError, match=name):
            wn.control.reflection_norm(one, one, one, 0 * one, 0 * one, **bad)


def test_the_design_search_runs_reflection_norms_arithmetic():
    # the search evaluates D without re-checking its arrays; its reported norm must be what the
    # public, checking reflection_norm gives for the design found, to the last bit
    rng = np.random.default_rng(5)
    s = 1j * np.geomspace(1.0, 100.0, 12)
    S, V, J = (rng.standard_normal((12, 2, 2)) + 0j for _ in range(3))
    G = 0.1 * rng.standard_normal((12, 2, 2)) + 0j
    W = rng.standard_normal((12, 2, 2)) + 0j
    for W2 in (None, 0.1 * np.eye(2)):
        d = wn.control.design_diagonal_hinf(s, S, V, J, G, [-1.0, -2.0], [0.5, 1.5], W, W,
                                            maxiter=200, W2=W2)
        P = wn.control.diagonal_fractional(d.gains, d.exponents)(s)
        assert d.hinf == wn.control.reflection_norm(S, V, J, G, P, W, W, W2).max()
