"""Tests of the wave decomposition (eqs. 5–13), stop bands and analytic continuation."""

import dataclasses
import warnings

import numpy as np
import pytest
from scipy.linalg import eigh

import wavenb as wn
from wavenb import (
    BeamParameters,
    element_waves,
    mass_matrix,
    paper,
    stiffness_matrix,
    transfer_matrix,
    transition,
)
from wavenb import reference as cont
from wavenb.waves import (
    WaveConditioningWarning,
    chain_relation,
    continue_eigenvalues,
    departure_frequency,
    dispersion_error,
    half_circle_path,
    pair_cosines,
    stop_band_edges,
    stop_bands,
)

BEAM = paper.BEAM
UNDAMPED = dataclasses.replace(paper.BEAM, eps=0.0)
OMEGA = 2 * np.pi * np.geomspace(1.0, 1e4, 301)


def _bloch_edges(beam: BeamParameters) -> np.ndarray:
    """Stop-band edges from the Bloch condition q_{i+1} = ±q_i on M and K (not via T)."""
    m, k = mass_matrix(beam), stiffness_matrix(beam, eps=0.0).real
    out = []
    for lam in (1.0, -1.0):
        kr = k[2:, :2] / lam + k[2:, 2:] + k[:2, :2] + k[:2, 2:] * lam
        mr = m[2:, :2] / lam + m[2:, 2:] + m[:2, :2] + m[:2, 2:] * lam
        w2 = eigh(kr, mr, eigvals_only=True)
        out.extend(np.sqrt(w2[w2 > 1e-6 * w2.max()]) / (2 * np.pi))
    return np.sort(out)


@pytest.fixture(scope="module")
def waves():
    return element_waves(OMEGA, BEAM)


def test_eigen_relation_to_roundoff(waves):
    T = transfer_matrix(OMEGA, BEAM)
    k = BEAM.wavenumber(OMEGA)
    d = np.stack([np.ones_like(k), k, BEAM.EI * k**3, BEAM.EI * k**2], -1)
    lhs = T @ waves.Y
    rhs = waves.Y * waves.eigenvalues[..., None, :]
    # compare in balanced coordinates, column by column
    err = np.abs((lhs - rhs) / d[..., :, None]).max(axis=-2)
    size = np.abs(waves.Y / d[..., :, None]).max(axis=-2)
    assert np.all(err <= 1e-12 * size * np.abs(T / d[..., :, None] * d[..., None, :]).max())


def _lapack(omega, beam=BEAM):
    """Eigenvalues and eigenvectors of T by LAPACK (numpy.linalg.eig), in balanced coordinates.

    An independent reference for the wave split: no pairing, ordering or scaling of ours.
    """
    k = beam.wavenumber(omega)
    d = np.stack([np.ones_like(k), k, beam.EI * k**3, beam.EI * k**2], -1)
    t_bal = transfer_matrix(omega, beam) * d[..., None, :] / d[..., :, None]
    lam, vec = np.linalg.eig(t_bal)
    return lam, vec, d


def _nearest(lam, ref):
    """For each entry of ``lam`` (..., n), the relative distance to the nearest of ``ref``."""
    return (np.abs(lam[..., :, None] - ref[..., None, :]).min(axis=-1) / np.abs(lam))


def test_eigenvalues_are_lapacks_and_pair_reciprocally(waves):
    lam = waves.eigenvalues
    ref, _, _ = _lapack(OMEGA)
    assert np.all(_nearest(lam, ref) < 1e-9)  # each one is an eigenvalue of T …
    assert np.all(_nearest(ref, lam) < 1e-9)  # … and none is missing or repeated
    assert np.allclose(lam[..., 0] * lam[..., 2], 1.0, rtol=0, atol=1e-11)
    assert np.allclose(lam[..., 1] * lam[..., 3], 1.0, rtol=0, atol=1e-11)
    assert np.all(np.abs(lam[..., :2]) < 1.0)


def test_y_scaling_and_order(waves):
    assert np.allclose(waves.Y[..., 0, :], 1.0)
    assert np.all(np.abs(waves.lam1) >= np.abs(waves.lam2))


@pytest.mark.parametrize("eps", [0.0, 1e-7, 1e-3])
def test_classification_agrees_with_power_flow(eps):
    beam = dataclasses.replace(paper.BEAM, eps=eps)
    w = element_waves(OMEGA, beam)
    power = wn.conventions.time_averaged_power(OMEGA[:, None], w.Y, axis=-2)
    f = OMEGA / (2 * np.pi)
    propagating = np.ones(f.shape, bool)  # pass bands, away from the edges
    for lo, hi in stop_bands(BEAM):
        propagating &= (f < 0.999 * lo) | (f > 1.001 * hi)
    assert propagating.sum() > 200
    assert np.all(power[propagating, 0] > 0)  # right-going propagating wave carries power right
    assert np.all(power[propagating, 2] < 0)


def test_batched_equals_single(waves):
    for i in (0, 77, 150, 300):
        one = element_waves(OMEGA[i], BEAM)
        assert np.allclose(one.eigenvalues, waves.eigenvalues[i], rtol=0, atol=1e-13)
        assert np.allclose(one.Y, waves.Y[i], rtol=1e-10, atol=0)


def test_real_jordan_blocks(waves):
    e = waves.E_tilde
    a, b = waves.alpha, waves.beta
    # the Jordan-like form [[a, −b], [b, a]] (real without loss) …
    np.testing.assert_array_equal(e[..., 0, 0], e[..., 1, 1])
    np.testing.assert_array_equal(e[..., 0, 1], -e[..., 1, 0])
    # … whose eigenvalues a ± jb are eigenvalues of T by LAPACK (independent of the split)
    ref, _, _ = _lapack(OMEGA)
    block = np.linalg.eigvals(e)
    assert np.all(_nearest(block, ref) < 1e-9)
    assert np.all(_nearest((a + 1j * b)[:, None], ref) < 1e-9)
    assert np.all(_nearest((a - 1j * b)[:, None], ref) < 1e-9)


def test_real_jordan_similarity(waves):
    T = transfer_matrix(OMEGA, BEAM)
    yt = waves.Y_tilde
    L = np.linalg.solve(yt, T @ yt)
    e = waves.E_tilde
    e_inv = np.linalg.inv(e)  # only in the test
    expect = np.zeros_like(L)
    expect[..., :2, :2], expect[..., 2:, 2:] = e, e_inv
    scale = np.abs(expect).max(axis=(-2, -1))[..., None, None]
    assert np.all(np.abs(L - expect) <= 1e-9 * scale)
    # Y_tilde's right-going columns span LAPACK's eigenvectors of lam1, lam2 (balanced), and
    # its left-going columns those of 1/lam1, 1/lam2: an independent check of the basis.
    ref, vec, d = _lapack(OMEGA)
    yt_bal = yt / d[..., :, None]
    for cols, targets in ((slice(0, 2), (waves.lam1, waves.lam2)),
                          (slice(2, 4), (1 / waves.lam1, 1 / waves.lam2))):
        basis = yt_bal[..., cols]
        for target in targets:
            j = np.abs(ref - target[..., None]).argmin(axis=-1)
            v = np.take_along_axis(vec, j[..., None, None], axis=-1)
            coef = np.linalg.lstsq(basis[0], v[0], rcond=None)[0]  # shape check at one ω
            assert coef.shape == (2, 1)
            q, _ = np.linalg.qr(basis)
            resid = v - q @ (np.conj(np.swapaxes(q, -1, -2)) @ v)
            assert np.all(np.linalg.norm(resid, axis=(-2, -1)) < 1e-7)


def test_low_frequency_dispersion_fourth_order():
    # Independent fact: the Hermite cubic element's wavenumber error is O((kl)^4).
    om = 2 * np.pi * np.geomspace(2.0, 200.0, 41)  # kl from 0.12 to 1.2: one decade
    kl = BEAM.wavenumber(om) * BEAM.length
    w = element_waves(om, UNDAMPED)
    err_p = np.abs(-np.angle(w.lam1) / kl - 1)
    err_e = np.abs(-np.log(np.abs(w.lam2)) / kl - 1)
    for err in (err_p, err_e):
        slope = np.polyfit(np.log(kl[:20]), np.log(err[:20]), 1)[0]
        assert abs(slope - 4.0) < 0.05
    # continuous eigenvalues overlay: error shrinks as (kl)^5 in λ1
    lam1_c, _ = cont.wave_eigenvalues(om, UNDAMPED.EI, UNDAMPED.rhoA, UNDAMPED.length)
    d = np.abs(w.lam1 - lam1_c)
    assert np.polyfit(np.log(kl[:20]), np.log(d[:20]), 1)[0] == pytest.approx(5.0, abs=0.05)
    # the library's dispersion_error gives the same numbers from the pair cosines
    e_p, e_e = dispersion_error(om, BEAM)
    assert np.allclose(np.abs(e_p), err_p, rtol=1e-6) and np.allclose(np.abs(e_e), err_e, rtol=1e-6)


def test_stop_band_edges_match_bloch_condition():
    edges = stop_band_edges(BEAM, f_max=1e4)
    bloch = _bloch_edges(BEAM)
    bloch = bloch[bloch < 1e4]
    assert edges.shape == bloch.shape
    assert np.allclose(edges, bloch, rtol=1e-12)
    bands = stop_bands(BEAM, f_max=1e4)
    assert len(bands) == 2 and bands[0] == pytest.approx((edges[0], edges[1]))
    # inside a stop band the undamped propagating eigenvalue leaves the unit circle
    mid = 2 * np.pi * np.array([np.sqrt(edges[0] * edges[1]), 9e3, 1e3])
    w = element_waves(mid, UNDAMPED)
    assert np.abs(w.lam1[0]) < 0.99 and np.abs(w.lam1[1]) < 0.99
    assert np.abs(w.lam1[2]) == pytest.approx(1.0, abs=1e-12)
    c_l, c_s = pair_cosines(transfer_matrix(mid, UNDAMPED))
    assert np.all(np.abs(c_s.real[:2]) > 1) and abs(c_s[2].real) < 1


def test_eps_zero_equals_vanishing_damping_away_from_edges():
    om = OMEGA[np.all(np.abs(OMEGA[:, None] / (2 * np.pi) / stop_band_edges(BEAM) - 1) > 1e-3,
                      axis=1)]
    with warnings.catch_warnings():
        warnings.simplefilter("error", WaveConditioningWarning)
        w0 = element_waves(om, UNDAMPED)
        w1 = element_waves(om, dataclasses.replace(paper.BEAM, eps=1e-12))
    assert np.allclose(w0.eigenvalues, w1.eigenvalues, rtol=0, atol=1e-9)
    assert np.allclose(w0.Y, w1.Y, rtol=1e-8, atol=0)


def test_exact_edges_undamped_warn_and_stay_finite():
    edges = stop_band_edges(BEAM)
    om = 2 * np.pi * np.concatenate([edges, [100.0]])
    with pytest.warns(WaveConditioningWarning) as record:
        w = element_waves(om, UNDAMPED)
    msg = str(record[0].message)
    for f in edges:
        assert f"{f:.6g}" in msg
    assert "100 Hz" not in msg
    assert np.all(np.isfinite(w.eigenvalues)) and np.all(np.isfinite(w.Y))
    assert np.array_equal(w.ill_conditioned, [True, True, True, False])
    # the eigenvalues themselves are right: the coalescing pair sits at ±1
    target = np.array([-1.0, -1.0, 1.0])
    assert np.allclose(w.lam1[:3], target, atol=1e-6)
    assert np.allclose(w.eigenvalues[:3, 2], target, atol=1e-6)


def test_exact_edges_damped_are_correct_without_warning():
    edges = stop_band_edges(BEAM)
    om = 2 * np.pi * edges
    with warnings.catch_warnings():
        warnings.simplefilter("error", WaveConditioningWarning)
        w = element_waves(om, BEAM)
    assert np.all(np.isfinite(w.Y))
    assert np.all(np.abs(w.eigenvalues[:, :2]) < 1) and np.all(np.abs(w.eigenvalues[:, 2:]) > 1)
    T = transfer_matrix(om, BEAM)
    res = np.linalg.solve(w.Y, T @ w.Y)
    assert np.allclose(res, w.eigenvalues[..., None] * np.eye(4), atol=1e-8)
    assert not np.any(w.ill_conditioned)


def test_zero_frequency_raises():
    with pytest.raises(ValueError, match="positive"):
        element_waves(np.array([0.0, 1.0]), BEAM)


def test_departure_frequency_is_first_crossing():
    f1 = departure_frequency(BEAM, 0.01)
    e_p, e_e = dispersion_error(2 * np.pi * np.array([0.999 * f1, 1.001 * f1]), BEAM)
    worst = np.maximum(np.abs(e_p), np.abs(e_e))
    assert worst[0] < 0.01 < worst[1]
    assert f1 < stop_band_edges(BEAM)[0]


def test_transition_and_chain_relation(waves):
    e = waves.E_tilde
    assert np.allclose(transition(e, 3), e @ e @ e)
    assert np.allclose(transition(e, 0), np.eye(2))
    c = chain_relation(e, 4)
    assert np.allclose(c[..., :2, :2], transition(e, 4)) and np.allclose(c[..., :2, 2:], 0)
    with pytest.raises(ValueError, match=r"^n must be a non-negative integer, got -1"):
        transition(e, -1)


def test_continuation_swaps_lambda_keeps_alpha_beta():
    om = 2 * np.pi * np.array([5.0, 50.0, 500.0])
    c = continue_eigenvalues(half_circle_path(om, 401), UNDAMPED)
    lam1_start, lam2_start = c.lam1[:, 0], c.lam2[:, 0]
    lam1_end = c.lam1[:, -1]
    assert np.allclose(lam1_end, np.conj(lam2_start), atol=1e-12)
    assert np.all(np.abs(lam1_end - np.conj(lam1_start)) > 1e-2)
    assert np.allclose(c.alpha[:, -1], np.conj(c.alpha[:, 0]), atol=1e-12)
    assert np.allclose(c.beta[:, -1], np.conj(c.beta[:, 0]), atol=1e-12)
    assert np.allclose(c.Y_tilde[:, -1], np.conj(c.Y_tilde[:, 0]), rtol=1e-9)
    # continuous closed form along the same path; FE agrees within its (kl)^4 error
    l1, l2 = cont.real_jordan_eigenvalues(c.s, UNDAMPED.EI, UNDAMPED.rhoA, UNDAMPED.length)
    assert np.allclose(l1[:, -1], np.conj(l2[:, 0]))
    assert np.abs(c.lam1[0] - l1[0]).max() < 1e-5
    # on the positive real axis (middle of the half circle) alpha, beta are real
    mid = c.s.shape[-1] // 2
    assert np.allclose(c.s[:, mid].imag, 0, atol=1e-9 * om)
    assert np.all(np.abs(c.alpha[:, mid].imag) < 1e-12)
    assert np.all(np.abs(c.beta[:, mid].imag) < 1e-12)


def test_continuation_validates():
    path = half_circle_path(2 * np.pi * np.array([10.0]), 11)
    with pytest.raises(ValueError, match="eps"):
        continue_eigenvalues(path, BEAM)
    with pytest.raises(ValueError, match="imaginary axis"):
        continue_eigenvalues(path[..., ::-1] * 1j, UNDAMPED)
    with pytest.raises(ValueError, match="coarse"):
        continue_eigenvalues(half_circle_path(2 * np.pi * np.array([900.0]), 3), UNDAMPED)
