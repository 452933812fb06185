"""Tests of wavenb.synthesis: Oustaloup approximation, rational plant, H∞ synthesis."""

import numpy as np
import pytest

import wavenb as wn
from wavenb import fe_receptance, fractional_compensator, oustaloup, paper
from wavenb.analysis import noncollocated_receptance
from wavenb.control import analytic_gain_optimum
from wavenb.control.synthesis import (
    analytic_controller,
    evaluate_state_space,
    hinf_norm,
    least_squares_compensator,
    lft_closed_loop,
    plant_data,
    rational_plant,
    synthesize,
)

BAND = (1.0, 1e3)
W1 = np.array([[1.0, 0.0]])


@pytest.fixture(scope="module")
def model():
    w = 2 * np.pi * np.logspace(0, 3, 300)
    data = plant_data(w, paper.BEAM)
    return wn.FittedModel.fit(data.omega, data.S, data.V, data.J, data.G, (1.0, 100.0)).without(
        paper.structural_zeros())


@pytest.fixture(scope="module")
def rplant(model):
    return rational_plant(model, BAND)


@pytest.mark.parametrize("alpha", [-1.5, -0.5, 0.5, 1.5])
def test_oustaloup_error_in_band(alpha):
    r = oustaloup(alpha, (2 * np.pi * 10**-1.5, 2 * np.pi * 10**4.5), 8)
    w = 2 * np.pi * np.logspace(0, 3, 200)
    assert np.max(np.abs(r.relative_error(w))) < 0.05
    # Realization equals the product form.
    s = 1j * w
    A, B, C, D = r.realization()
    assert np.allclose(evaluate_state_space(A, B, C, D, s)[..., 0, 0], r(s), rtol=1e-6)
    assert np.allclose(r.inverse()(s) * r(s), 1.0)
    # Geometric placement: normalising |R| at the band centre gives the same gain ω_h^α.
    wc = np.sqrt(r.band[0] * r.band[1])
    assert r.normalized_at(wc).gain == pytest.approx(r.gain, rel=1e-12)
    assert abs(r.normalized_at(wc)(1j * wc)) == pytest.approx(wc**alpha, rel=1e-12)


def test_rational_plant_matches_wave_data_in_band(rplant):
    w = 2 * np.pi * np.logspace(0, 2, 100)
    d = plant_data(w, paper.BEAM)
    _, V, J, G = rplant.evaluate(1j * w)
    assert np.max(np.abs(G[:, 0, 0] / d.G - 1)) < 0.05
    assert np.max(np.abs(V[:, 0, 0] / d.V[:, 0] - 1)) < 0.05
    assert np.max(np.abs(J[:, 0, :] - d.J)) < 1e-3 * 4


def test_fitted_model_matches_continuous_beam(model):
    # Independent fact: the continuous free end has S̃ = [[1, 2], [0, −1]], J̃ = [4, 4], γ = 2v.
    S = np.array([[e.coefficient for e in row] for row in model.S])
    assert np.allclose(S, [[1, 2], [0, -1]], atol=1e-6)
    assert np.allclose([e.coefficient for e in model.J], [4, 4], rtol=1e-6)
    assert model.G.coefficient == pytest.approx(2 * model.V[0].coefficient, rel=1e-6)


def test_analytic_optimum_closed_form(model):
    # For W2 = 0 the b̃1 row is [1 + t, 2 + t] with t = 4 μ v, minimised at t = −3/2: γ = 1/√2.
    g, gamma = analytic_gain_optimum(model, W1, 0.0)
    assert gamma == pytest.approx(1 / np.sqrt(2), rel=1e-8)
    v, gG = model.V[0].coefficient, model.G.coefficient
    mu = -1.5 / (4 * v)
    assert g == pytest.approx(mu / (1 + gG * mu), rel=1e-6)


@pytest.mark.parametrize("rho", [0.0, 0.3])
def test_synthesis_is_stable_and_not_worse_than_analytic(model, rplant, rho):
    res = synthesize(rplant, W1, rho, rtol=1e-3)
    wc = 2 * np.pi * np.sqrt(BAND[0] * BAND[1])
    assert np.all(res.controller.poles().real < 0)
    assert np.all(np.linalg.eigvals(res.closed_loop.A / wc).real < 0)
    g, _ = analytic_gain_optimum(model, W1, rho)
    for gain in (g, -2300.0):
        cl_a = lft_closed_loop(res.plant, analytic_controller(gain, rplant))
        assert np.all(np.linalg.eigvals(cl_a.A / wc).real < 0)
        assert res.gamma <= hinf_norm(cl_a, wc) * (1 + 2e-3)
    # Independent check of the reported γ on a frequency grid.
    s = 1j * np.logspace(-3, 7, 3000)
    H = evaluate_state_space(res.closed_loop.A, res.closed_loop.B, res.closed_loop.C,
                             res.closed_loop.D, s)
    assert np.max(np.linalg.svd(H, compute_uv=False)[:, 0]) <= res.gamma * (1 + 1e-6)


def test_analytic_controller_gives_constant_closed_loop(model, rplant):
    g, gamma = analytic_gain_optimum(model, W1, 0.3)
    S, V, J, G = rplant.evaluate(1j * np.logspace(-1, 5, 50))
    K = analytic_controller(g, rplant)
    P = evaluate_state_space(K.A, K.B, K.C, K.D, 1j * np.logspace(-1, 5, 50))[..., 0, 0]
    D = wn.closed_loop_map(S, V, J, G, P[:, None, None], W1, 0.3 * G)
    sv = np.linalg.svd(D, compute_uv=False)[:, 0]
    assert np.allclose(sv, gamma, rtol=1e-6)


def test_least_squares_compensator_collocated_is_power_law(model):
    s = 1j * 2 * np.pi * np.logspace(0, 2, 20)
    S, V, J, G = model.evaluate(s)
    from wavenb.control.synthesis import PlantData

    p = least_squares_compensator(PlantData(s.imag, S, V[..., 0], J[..., 0, :], G[..., 0, 0]), W1)
    g, _ = analytic_gain_optimum(model, W1, 0.0)
    np.testing.assert_allclose(p, g * s**1.5, rtol=1e-6, atol=0)


def test_noncollocated_wave_model_matches_fe():
    w = 2 * np.pi * np.logspace(0, 4, 300)
    P = fractional_compensator(-2300.0, 1.5)
    h = noncollocated_receptance(paper.beam(), w, P, sensor_node=1)
    chain = wn.MultiSpanBeam(10, paper.BEAM, paper.SUPPORT, elements=1)
    h_fe = fe_receptance(chain, w, P, sensor_node=1)
    assert np.max(np.abs(h - h_fe) / np.abs(h_fe)) < 1e-8
    # and the collocated special case equals the wave model's closed loop
    hc = noncollocated_receptance(paper.beam(), w, P, sensor_node=0)
    np.testing.assert_allclose(hc, paper.beam().receptance(w, P), rtol=1e-10, atol=0)
