"""The closed-form split of a 4 × 4 symplectic transfer matrix against ``numpy.linalg.eig``.

``decompose(method="auto")`` (the default) splits ``4 × 4`` transfer matrices with the
palindromic characteristic polynomial and adjugate eigenvectors and falls back to LAPACK
where its own accuracy checks fail; ``method="eig"`` is LAPACK throughout.  Both are backward
stable, so they must agree within first-order perturbation bounds built from the backward
error (a few ``u``), the eigenvector condition number and the eigenvalue separation.
"""

import dataclasses
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import wavenb.waves.general as general_module
from wavenb import BeamParameters, decompose, element_waves, paper, transfer_matrix
from wavenb.waves import WaveConditioningWarning, stop_band_edges
from wavenb.waves._symplectic4 import (
    FAST_CONDITION_LIMIT,
    FAST_RESIDUAL_LIMIT,
    _condition_unit_columns,
    _symplectic4_split,
    eigen_split,
)

EPS = np.finfo(float).eps
OMEGA = 2 * np.pi * np.geomspace(1.0, 1e4, 2000)
EDGES = stop_band_edges(paper.BEAM)


def _balanced(omega, beam):
    k = beam.wavenumber(omega)
    d = np.stack([np.ones_like(k), k, beam.EI * k**3, beam.EI * k**2], axis=-1)
    t = transfer_matrix(omega, beam)
    return t, d, t * d[..., None, :] / d[..., :, None]


def _both(omega, beam):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WaveConditioningWarning)
        fast = element_waves(omega, beam)
        ref = element_waves(omega, beam, method="eig")
    return fast, ref


def _assert_within_perturbation_bounds(fast, ref, omega, beam, cond, factor):
    """The same wave in each column of two backward-stable splits, decisions identical:
    eigenvalues by Bauer–Fike, ``|Δλ| ≲ cond u ‖T‖``, eigenvectors in balanced coordinates,
    ``‖Δv‖/‖v‖ ≲ cond u / sep`` with ``sep`` the smallest gap over ``‖T‖`` (a swapped pair or
    direction would be off by O(1))."""
    assert np.array_equal(fast.undecided, ref.undecided)
    assert np.array_equal(fast.ill_conditioned, ref.ill_conditioned)
    _, d, t_bal = _balanced(omega, beam)
    norm = np.linalg.norm(t_bal, 2, axis=(-2, -1))
    dlam = np.abs(fast.eigenvalues - ref.eigenvalues)
    assert np.all(dlam <= factor * EPS * (cond * norm)[..., None])
    yf, yr = fast.Y / d[..., :, None], ref.Y / d[..., :, None]
    dy = np.linalg.norm(yf - yr, axis=-2) / np.linalg.norm(yr, axis=-2)
    lam = ref.eigenvalues
    gap = np.abs(lam[..., :, None] - lam[..., None, :]) + np.diag(np.full(4, np.inf))
    sep = gap.min(axis=-1) / norm[..., None]
    assert np.all(dy * sep <= factor * EPS * cond[..., None])


def _assert_agree(omega, beam, factor=128.0):
    """Fast and LAPACK splits agree within perturbation bounds, decisions identical."""
    fast, ref = _both(omega, beam)
    _assert_within_perturbation_bounds(fast, ref, omega, beam, ref.condition, factor)
    # the condition number itself (exact to about u cond² on the fast path)
    assert np.allclose(fast.condition, ref.condition, rtol=1e-8, atol=0)
    return fast, ref


@pytest.mark.parametrize("eps", [1e-7, 0.0, 1e-3])
def test_fast_split_is_used_and_agrees_on_the_workbook_grid(eps):
    beam = dataclasses.replace(paper.BEAM, eps=eps)
    _, _, t_bal = _balanced(OMEGA, beam)
    kept = eigen_split(t_bal, "auto")[3]
    assert kept.mean() > 0.99  # the comparison below really exercises the closed form
    fast, ref = _assert_agree(OMEGA, beam)
    # the split is to round-off: relative eigenvalue and eigenvector differences are tiny
    assert np.abs(fast.eigenvalues - ref.eigenvalues).max() < 1e-11
    assert np.allclose(fast.Y[:, 0], 1.0, rtol=0, atol=4 * EPS)  # y = 1 scaling
    # and, independently of the LAPACK reference: the eigen-equation T v = λ v itself holds for
    # the fast split's own pairs, to round-off of the balanced T
    _, d, t_bal = _balanced(OMEGA, beam)
    v = fast.Y / d[..., :, None]
    resid = np.linalg.norm(t_bal @ v - v * fast.eigenvalues[..., None, :], axis=-2)
    scale = np.linalg.norm(t_bal, 2, axis=(-2, -1))[..., None] * np.linalg.norm(v, axis=-2)
    assert np.all(resid <= 1e3 * EPS * scale * fast.condition[..., None])


def test_fast_split_residual_is_round_off():
    # independent of LAPACK: T Y = Y Λ with the computed eigenvalues, backward error ~ u
    beam = paper.BEAM
    t, d, t_bal = _balanced(OMEGA, beam)
    lam, vec, _, backward = _symplectic4_split(t_bal)
    r = t_bal @ vec - vec * lam[..., None, :]
    ratio = np.linalg.norm(r, axis=-2).max(axis=-1) / np.linalg.norm(t_bal, axis=(-2, -1))
    assert np.abs(backward - ratio).max() < 2 * EPS  # both are residuals up to rounding
    # a few u almost everywhere; slightly more within ~0.3 % of a stop-band edge, where the
    # single Newton step has not fully converged (those frequencies are redone with LAPACK)
    assert np.median(ratio) < 1e-15 and (ratio <= FAST_RESIDUAL_LIMIT).mean() > 0.99
    assert np.all(ratio < 1e-13)
    # reciprocal pairs λ1 λ3 = λ2 λ4 = 1, to the normwise accuracy u ‖T‖ of the (Newton
    # polished) eigenvalues
    w = element_waves(OMEGA, beam)
    norm = np.linalg.norm(t_bal, 2, axis=(-2, -1))
    for i, j in ((0, 2), (1, 3)):
        prod = np.abs(w.eigenvalues[:, i] * w.eigenvalues[:, j] - 1)
        assert np.all(prod <= 64 * EPS * norm**2)


@pytest.mark.parametrize("eps", [0.0, 1e-7])
def test_at_and_near_stop_band_edges(eps):
    beam = dataclasses.replace(paper.BEAM, eps=eps)
    offsets = np.array([-1e-4, -1e-6, -1e-8, 0.0, 1e-8, 1e-6, 1e-4])
    om = 2 * np.pi * (EDGES[:, None] * (1 + offsets)).ravel()
    fast, ref = _assert_agree(om, beam)
    # exactly at the edges the pair coalesces: LAPACK's numbers, bit for bit
    at = 2 * np.pi * EDGES
    f_at, r_at = _both(at, beam)
    assert np.array_equal(f_at.eigenvalues, r_at.eigenvalues)
    assert np.array_equal(f_at.Y, r_at.Y)
    assert np.array_equal(f_at.condition, r_at.condition)
    _, _, t_bal = _balanced(at, beam)
    assert not np.any(eigen_split(t_bal, "auto")[3])
    assert np.all(r_at.condition > FAST_CONDITION_LIMIT)


def test_undamped_edges_still_warn_on_the_default_path():
    with pytest.warns(WaveConditioningWarning):
        w = element_waves(2 * np.pi * EDGES, dataclasses.replace(paper.BEAM, eps=0.0))
    assert np.all(w.ill_conditioned)


def test_low_frequencies():
    om = 2 * np.pi * np.geomspace(1e-3, 1.0, 200)
    _assert_agree(om, paper.BEAM)
    _assert_agree(om, dataclasses.replace(paper.BEAM, eps=0.0))


def test_receptance_fast_equals_eig(monkeypatch):

    structure = paper.beam(10)
    fast = structure.receptance(OMEGA)
    original = general_module._element_waves

    def lapack(omega, beam, warn=True):
        return original(omega, beam, warn=warn, method="eig")

    monkeypatch.setattr(general_module, "_element_waves", lapack)
    ref = structure.receptance(OMEGA)
    assert np.abs(fast - ref).max() <= 1e-9 * np.abs(ref).max()
    assert np.all(np.abs(fast - ref) <= 1e-8 * np.abs(ref))


def test_non_symplectic_matrix_falls_back_or_agrees():
    # no palindromic polynomial: the closed form's checks must catch it (or Newton lands on
    # the true eigenvalues); either way the result is LAPACK's to round-off
    rng = np.random.default_rng(3)
    s = rng.standard_normal((50, 4, 4)) + 1j * rng.standard_normal((50, 4, 4))
    lam = np.array([0.5, 0.3j, 2.5, -4.0])
    t = s @ (lam[:, None] * np.linalg.inv(s))
    fast_lam = eigen_split(t, "auto")[0]
    ref_lam = eigen_split(t, "eig")[0]
    assert np.allclose(np.sort_complex(fast_lam), np.sort_complex(ref_lam), rtol=0, atol=1e-10)
    assert np.allclose(np.sort_complex(fast_lam), np.sort_complex(lam), atol=1e-10)
    # and decompose refuses such a T: its eigenvalues are not reciprocal pairs (eq. 8)
    with pytest.raises(ValueError, match="^T( is not symplectic|: the computed eigenvalues)"):
        decompose(t, warn=False)


def test_other_sizes_use_lapack_and_method_is_validated():
    t2 = np.array([[2.0, 1.0], [1.0, 1.0]])  # symplectic 2 × 2 (det 1), p = 1
    fast, ref = decompose(t2), decompose(t2, method="eig")
    assert np.array_equal(fast.eigenvalues, ref.eigenvalues) and np.array_equal(fast.Y, ref.Y)
    with pytest.raises(ValueError, match="method"):
        decompose(t2, method="qr")


def test_condition_from_gram_matrix_matches_svd():
    rng = np.random.default_rng(7)
    v = rng.standard_normal((400, 4, 4)) + 1j * rng.standard_normal((400, 4, 4))
    # spread the conditioning from 1 to ~1e3 by mixing with a unitary matrix
    q = np.linalg.qr(v)[0]
    t = np.geomspace(1e-3, 1.0, 400)[:, None, None]
    v = q * (1 - t) + v * t * np.geomspace(1e-3, 1, 4)
    v = v / np.linalg.norm(v, axis=-2, keepdims=True)
    ref = np.linalg.cond(v)
    got = _condition_unit_columns([[v[:, i, j] for j in range(4)] for i in range(4)])
    ok = ref < 1e3
    assert ok.sum() > 200 and ref.min() < 1.01 and ref[ok].max() > 1e2
    assert np.allclose(got[ok], ref[ok], rtol=1e-9, atol=0)
    unitary = _condition_unit_columns([[q[:, i, j] for j in range(4)] for i in range(4)])
    assert np.allclose(unitary, 1.0, rtol=1e-14, atol=0)
    eye = _condition_unit_columns([[np.full(3, float(i == j), dtype=complex) for j in range(4)]
                                   for i in range(4)])
    assert np.allclose(eye, 1.0, rtol=1e-15)


@settings(max_examples=40, deadline=None)
@given(EI=st.floats(1e2, 1e9), rhoA=st.floats(1e-1, 1e4), length=st.floats(1e-2, 10.0),
       eps=st.one_of(st.just(0.0), st.floats(1e-9, 1e-1)), kl_max=st.floats(0.5, 12.0))
def test_random_beams_fast_equals_eig(EI, rhoA, length, eps, kl_max):
    beam = BeamParameters(EI=EI, rhoA=rhoA, length=length, eps=eps)
    kl = np.geomspace(0.02, kl_max, 97)
    omega = (kl / length) ** 2 * np.sqrt(EI / rhoA)
    _assert_agree(omega, beam)


@pytest.mark.parametrize("eps", [1e-7, 0.0, 1e-3])
def test_mirrored_split_of_the_element(eps):
    """The element is mirror-symmetric, P T P = T⁻¹ with P = diag(1, −1, −1, 1) (checked here
    entry by entry, scaled), which element_waves' general path uses: three eigenvectors are
    computed, the fourth is P v.  Its results agree with the general closed-form split to
    round-off, it keeps the closed form as often, and its closed-form condition number is
    LAPACK's of the same vectors."""
    from wavenb.waves.decomposition import _ELEMENT_MIRROR

    beam = dataclasses.replace(paper.BEAM, eps=eps)
    t, _, t_bal = _balanced(OMEGA, beam)
    p = np.diag(_ELEMENT_MIRROR)
    residual = np.abs(p @ t_bal @ p @ t_bal - np.eye(4))
    assert np.all(residual <= 64 * EPS * (np.abs(t_bal) @ np.abs(t_bal)))
    mirrored = eigen_split(t_bal, "auto", _ELEMENT_MIRROR)
    general = eigen_split(t_bal, "auto")
    assert mirrored[3].mean() > 0.99 and mirrored[3].mean() >= general[3].mean() - 1e-3
    both = mirrored[3] & general[3]
    assert np.abs(mirrored[0] - general[0])[both].max() < 1e-11
    np.testing.assert_allclose(mirrored[2], np.linalg.cond(mirrored[1]), rtol=1e-10, atol=0)
    # every kept column, mirrored or not, is an eigenvector to the backward-error limit
    lam, vec, tk = mirrored[0][both], mirrored[1][both], t_bal[both]
    resid = np.linalg.norm(tk @ vec - vec * lam[:, None, :], axis=-2)
    assert np.all(resid <= FAST_RESIDUAL_LIMIT * np.linalg.norm(tk, axis=(-2, -1))[:, None])


# --- the closed-form element path of element_waves against the general path --------------

def _general(omega, beam):
    """element_waves as before the closed-form element path: _decompose on T (eig_split)."""
    from wavenb.waves.decomposition import _element_general

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WaveConditioningWarning)
        return _element_general(omega, beam, True, "auto")


def _fast(omega, beam):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WaveConditioningWarning)
        return element_waves(omega, beam)


def _edge_grid(beam, offsets=(-1e-3, -1e-4, -1e-6, -1e-8, 0.0, 1e-8, 1e-6, 1e-4, 1e-3)):
    edges = stop_band_edges(beam)
    return 2 * np.pi * (edges[:, None] * (1 + np.array(offsets))).ravel()


def _assert_fast_equals_general(omega, beam, factor=128.0):
    """Same order, flags and (to first-order perturbation bounds) numbers as the general path;
    bit for bit wherever the fast path handed the frequency to the general one."""
    fast, ref = _fast(omega, beam), _general(omega, beam)
    assert fast.eigenvalues.shape == ref.eigenvalues.shape and fast.Y.shape == ref.Y.shape
    _assert_within_perturbation_bounds(fast, ref, omega, beam,
                                       np.maximum(ref.condition, fast.condition), factor)
    assert np.allclose(fast.condition, ref.condition, rtol=1e-6, atol=0)
    assert np.allclose(fast.Y[..., 0, :], 1.0, rtol=0, atol=4 * EPS)  # y = 1
    # what the closed form did not keep is the general path's own result
    general_only = ref.condition > FAST_CONDITION_LIMIT
    assert np.array_equal(fast.eigenvalues[general_only], ref.eigenvalues[general_only])
    assert np.array_equal(fast.Y[general_only], ref.Y[general_only])
    return fast, ref


@pytest.mark.parametrize("eps", [1e-7, 0.0, 1e-3])
def test_element_fast_path_equals_general_path(eps):
    beam = dataclasses.replace(paper.BEAM, eps=eps)
    for omega in (OMEGA, 2 * np.pi * np.geomspace(0.01, 3e4, 1500), _edge_grid(beam)):
        fast, ref = _assert_fast_equals_general(omega, beam)
    # on the workbook grid both splits are to round-off, and in the same order
    fast, ref = _fast(OMEGA, beam), _general(OMEGA, beam)
    assert np.max(np.abs(fast.eigenvalues / ref.eigenvalues - 1)) < 1e-11
    assert np.max(np.abs(fast.Y - ref.Y) / np.abs(ref.Y).max(axis=-2, keepdims=True)) < 1e-10


def test_element_fast_path_keeps_the_closed_form_and_falls_back_where_it_must(monkeypatch):
    import wavenb.waves.decomposition as dec

    calls = []
    original = dec._decompose

    def spy(T, *args, **kwargs):
        calls.append(T.shape[0])
        return original(T, *args, **kwargs)

    monkeypatch.setattr(dec, "_decompose", spy)
    _fast(OMEGA, paper.BEAM)
    assert calls == []  # the whole workbook grid in closed form
    _fast(2 * np.pi * stop_band_edges(paper.BEAM), dataclasses.replace(paper.BEAM, eps=0.0))
    assert calls == [3]  # exactly at the undamped edges (condition ~1e8): LAPACK's numbers
    # everything handed over: the general path's numbers bit for bit
    monkeypatch.setattr(dec, "FAST_CONDITION_LIMIT", 0.0)
    beam = dataclasses.replace(paper.BEAM, eps=0.0)
    fast, ref = _fast(OMEGA[::50], beam), _general(OMEGA[::50], beam)
    for name in ("eigenvalues", "Y", "condition", "undecided"):
        assert np.array_equal(getattr(fast, name), getattr(ref, name))


def test_element_fast_path_shapes_warnings_and_errors():
    beam = paper.BEAM
    grid = OMEGA[:600].reshape(20, 30)
    fast, ref = _fast(grid, beam), _general(grid, beam)
    assert fast.Y.shape == (20, 30, 4, 4) and fast.condition.shape == (20, 30)
    assert np.allclose(fast.eigenvalues, ref.eigenvalues, rtol=1e-11, atol=0)
    single = _fast(OMEGA[1234], beam)
    assert single.eigenvalues.shape == (4,) and single.undecided.shape == ()
    assert np.array_equal(single.eigenvalues, _fast(OMEGA, beam).eigenvalues[1234])
    undamped = dataclasses.replace(beam, eps=0.0)
    with pytest.warns(WaveConditioningWarning, match="f = 1482.35"):
        element_waves(2 * np.pi * EDGES, undamped)
    with warnings.catch_warnings():
        warnings.simplefilter("error", WaveConditioningWarning)
        element_waves(OMEGA, beam)  # nothing to warn about on the workbook grid
    with pytest.raises(ValueError, match="transfer matrix is not finite in float64"):
        element_waves(np.array([10.0, 1e160]), beam)


def test_element_fast_path_is_accurate_against_40_digits():
    """Against the eigen-split of T̂(μ) in 40-digit arithmetic (sympy's T̂, mpmath's eig) the
    closed form is as accurate as the problem allows: eigenvalues to a few u·cond, Y to
    u·cond/sep, including within 1e-4 of the stop-band edges (the general path is 10–100×
    less accurate there, ~1e-12 and ~1e-9)."""
    import mpmath as mp
    import sympy as sp

    from wavenb.model.element import frequency_parameter, state_scaling
    from wavenb.symbolic.derivation import dimensionless_transfer_matrix

    beam = paper.BEAM
    omega = np.concatenate([OMEGA[[0, 500, 1000, 1500, 1999]],
                            _edge_grid(beam, offsets=(-1e-4, 1e-4))])
    fast = _fast(omega, beam)
    t_hat = dimensionless_transfer_matrix()
    entries = sp.lambdify(sorted(t_hat.free_symbols, key=str), t_hat, "mpmath")
    scale = state_scaling(beam)
    mp.mp.dps = 40
    for i, mu in enumerate(frequency_parameter(omega, beam)):
        values, vectors = mp.eig(mp.matrix(entries(mp.mpc(mu.real, mu.imag))))
        for k in range(4):
            j = min(range(4), key=lambda j: abs(values[j] - complex(fast.eigenvalues[i, k])))
            v = np.array([complex(vectors[r, j] / vectors[0, j]) for r in range(4)]) * scale
            assert abs(complex(values[j]) - fast.eigenvalues[i, k]) <= (
                16 * EPS * fast.condition[i] * abs(fast.eigenvalues[i, k]))
            assert np.linalg.norm(fast.Y[i, :, k] - v) <= 1e-10 * np.linalg.norm(v)
