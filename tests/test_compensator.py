"""Tests of the wave-based compensator and the closed-loop analysis (wavenb.compensator)."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import wavenb as wn
from wavenb import PowerLaw, element_waves, paper
from wavenb import reference as cont
from wavenb.paper import BEAM as PAPER_BEAM
from wavenb.symbolic import design as symd

EI, RHOA = PAPER_BEAM.EI, PAPER_BEAM.rhoA


@pytest.fixture(scope="module")
def continuous_model() -> wn.FittedModel:
    """The exact power laws of the continuous beam's free end (independent of the FE model)."""
    return wn.FittedModel.from_power_laws(cont.free_end_power_laws(EI, RHOA))


@pytest.fixture(scope="module")
def fe_plant() -> wn.GeneralizedPlant:
    """Frequency-response data S̃, V, J, G of the FE element's free end, 1–100 Hz."""
    f = np.logspace(0, 2, 121)
    w = 2 * np.pi * f
    dec = element_waves(w, PAPER_BEAM)
    end = wn.force_boundary(dec.Y_tilde, wn.scattering.SHEAR)
    sr = wn.sensor_relation(dec.Y_tilde, dec.E_tilde, end, 0, np.array([[1.0, 0.0]]))
    return wn.GeneralizedPlant(1j * w, sr.S_tilde, sr.V, sr.J, sr.G)


# --- closed-loop FRF --------------------------------------------------------------------------


def test_closed_loop_receptance_wave_model_equals_fe_assembly() -> None:
    beam = paper.beam()
    fn = wn.natural_frequencies(beam, 12)
    f = np.concatenate([np.logspace(0, 4, 37), fn, fn * (1 + 1e-7)])
    w = 2 * np.pi * f
    for g in (-2300.0, -770.0, 500.0):
        P = wn.fractional_compensator(g, 1.5)
        wave = beam.receptance(w, P)
        fe = wn.fe_receptance(beam, w, P)
        assert np.max(np.abs(wave - fe) / np.abs(fe)) < 1e-8


def test_closed_loop_receptance_formula_against_fe_open_loop() -> None:
    """y/f = H/(1 − H P) with H the open-loop FE receptance (independent of the wave model)."""
    beam = paper.beam()
    w = 2 * np.pi * np.logspace(0, 3, 25)
    P = wn.fractional_compensator(-2300.0, 1.5)
    h = wn.fe_receptance(beam, w)
    closed = wn.fe_receptance(beam, w, P)
    np.testing.assert_allclose(closed, h / (1 - h * P(1j * w)), rtol=1e-9, atol=0)


# --- closed-loop map D ------------------------------------------------------------------------


def test_zero_compensator_gives_weighted_open_loop_scattering(fe_plant) -> None:
    rng = np.random.default_rng(1)
    W1 = rng.normal(size=(2, 2))
    W2 = wn.control.power_weight(3.0e-4, -1.5)
    plant = wn.GeneralizedPlant(fe_plant.s, fe_plant.S_tilde, fe_plant.V, fe_plant.J,
                               fe_plant.G, W1, W2)
    D = plant.closed_loop(lambda s: np.zeros_like(s))
    np.testing.assert_array_equal(D[:, :2, :], W1 @ fe_plant.S_tilde)
    np.testing.assert_array_equal(D[:, 2:, :], 0.0)


def test_closed_loop_map_solves_the_loop_equations() -> None:
    """D from eq. (26) equals a direct solve of b̃ = S̃ã + Vu, y = Jã + Gu, u = Py."""
    rng = np.random.default_rng(2)
    nf, p, m, r = 5, 2, 2, 3

    def cplx(*shape):
        return rng.normal(size=shape) + 1j * rng.normal(size=shape)

    S, V, J, G, P = cplx(nf, p, p), cplx(nf, p, m), cplx(nf, r, p), cplx(nf, r, m), cplx(nf, m, r)
    W1, W2 = cplx(nf, 2, p), cplx(nf, m, m)
    D = wn.closed_loop_map(S, V, J, G, P, W1, W2)
    for k in range(nf):
        a = cplx(p)
        # unknowns [u, y]: u − P y = 0, y − G u = J a
        M = np.block([[np.eye(m), -P[k]], [-G[k], np.eye(r)]])
        u = np.linalg.solve(M, np.concatenate([np.zeros(m), J[k] @ a]))[:m]
        v = np.concatenate([W1[k] @ (S[k] @ a + V[k] @ u), W2[k] @ u])
        np.testing.assert_allclose(D[k] @ a, v, rtol=1e-10, atol=1e-12)


def test_fractional_compensator_makes_model_loop_frequency_independent(continuous_model) -> None:
    s = 2j * np.pi * np.logspace(0, 4, 9)
    g = -2000.0
    plant = wn.GeneralizedPlant.from_model(continuous_model, s,
                                           W2=wn.control.power_weight(1e-4, -1.5))
    D = plant.closed_loop(wn.fractional_compensator(g, 1.5))
    cm = continuous_model.frequency_independent()
    expected = wn.control.constant_closed_loop(cm, g, w2=1e-4)
    np.testing.assert_allclose(D, np.broadcast_to(expected, D.shape), rtol=1e-10, atol=1e-14)


def test_generalized_plant_matrix_blocks(continuous_model) -> None:
    s = np.array([2j * np.pi * 10.0])
    plant = wn.GeneralizedPlant.from_model(continuous_model, s, W1=2 * np.eye(2))
    M = plant.matrix()[0]
    assert M.shape == (2 + 1 + 1, 3)
    # against the fitted power laws evaluated here, not the plant's own stored blocks
    S, V, J, G = continuous_model.evaluate(s)
    np.testing.assert_allclose(M[:2, :2], 2 * S[0], rtol=1e-14, atol=0)
    np.testing.assert_allclose(M[:2, 2], 2 * V[0, :, 0], rtol=1e-14, atol=0)
    np.testing.assert_array_equal(M[2, :2], 0.0)
    np.testing.assert_allclose(M[3, :2], J[0, 0], rtol=1e-14, atol=0)
    np.testing.assert_allclose(M[3, 2], G[0, 0, 0], rtol=1e-14, atol=0)
    # and by hand from the power laws c s^α of the model (eqs. 37–38)
    law = continuous_model.G
    np.testing.assert_allclose(M[3, 2], law.coefficient * s[0] ** law.exponent, rtol=1e-12,
                               atol=0)


# --- analytic design --------------------------------------------------------------------------


def test_continuous_beam_designs_match_hand_derivation(continuous_model) -> None:
    """S̃ = [[1,2],[0,−1]], J = [4,4], γ = 2v: S̃_cl row 1 = [1 + 4κ, 2 + 4κ], κ = vg/(1 − 2vg)."""
    v = cont.free_end_power_laws(EI, RHOA)["V"][0]["coefficient"]
    frob = wn.analytic_design(continuous_model, "frobenius")
    assert frob.gain == pytest.approx(-1.5 / v, rel=1e-12)  # κ = −3/8
    np.testing.assert_allclose(wn.control.constant_closed_loop(continuous_model.frequency_independent(),
                                                      frob.gain)[:2],
                               [[-0.5, 0.5], [0.0, -1.0]], atol=1e-12)
    assert wn.analytic_design(continuous_model, "cancel_s11").gain == pytest.approx(-0.5 / v)
    prop = wn.analytic_design(continuous_model, "propagating")
    assert prop.gain == pytest.approx(-0.5 / v, rel=1e-12)
    assert prop.value == pytest.approx(0.5, rel=1e-12)
    row = wn.analytic_design(continuous_model, "hinf", W1=np.diag([1.0, 0.0]))
    assert row.gain == pytest.approx(frob.gain, rel=1e-6)
    assert row.value == pytest.approx(np.sqrt(0.5), rel=1e-9)
    full = wn.analytic_design(continuous_model, "hinf")
    assert not full.attained and full.value == pytest.approx(1.0, abs=1e-6)


def test_symbolic_derivation_agrees() -> None:
    out = symd.symbolic_closed_loop()
    v = out["symbols"]["v"]
    assert out["D_s_free"]
    assert sp.simplify(out["beam"]["gain_frobenius"] + sp.Rational(3, 2) / v) == 0
    assert sp.simplify(out["beam"]["gain_cancel_s11"] + sp.Rational(1, 2) / v) == 0
    assert out["beam"]["D_at_g_infinity"] == sp.Matrix([[-1, 0], [0, -1]])


@pytest.mark.parametrize(("criterion", "W1", "w2", "rows"), [
    ("hinf", np.diag([1.0, 0.0]), 0.0, [0]),
    ("hinf", np.eye(2), 6.5e-4, None),
])
def test_analytic_optimum_minimises_numerical_hinf_norm(fe_plant, continuous_model, criterion,
                                                        W1, w2, rows) -> None:
    """‖D‖∞ from the FE frequency-response data is larger on both sides of the optimum."""
    design = wn.analytic_design(continuous_model, criterion, W1=W1, w2=w2)
    assert design.attained
    plant = wn.GeneralizedPlant(fe_plant.s, fe_plant.S_tilde, fe_plant.V, fe_plant.J,
                               fe_plant.G, W1, wn.control.power_weight(w2, -1.5))
    norms = wn.control.scan_gain(plant, design.gain * np.array([0.97, 1.0, 1.03]), 1.5, rows)
    assert norms[1] < norms[0] and norms[1] < norms[2]
    assert norms[1] == pytest.approx(design.value, rel=1e-3)


def test_actuator_power_sign() -> None:
    w = np.array([3.0, 100.0])
    for g in (-5.0, 2.0):
        p = wn.control.actuator_power(wn.fractional_compensator(g, 1.5), w)
        np.testing.assert_allclose(p, g * w**2.5 / (2 * np.sqrt(2)), rtol=1e-12)


def test_propagating_reflection_of_free_end_is_lossless() -> None:
    w = 2 * np.pi * np.array([1.0, 50.0])
    S = cont.free_end_scattering(w, EI, RHOA).S
    np.testing.assert_allclose(np.abs(wn.control.propagating_reflection(S)), 1.0, rtol=1e-12)


def test_fitted_model_json_round_trip_and_reduction(continuous_model) -> None:
    again = wn.FittedModel.from_json(continuous_model.to_json())
    assert again == continuous_model
    data = continuous_model.to_json()
    data["S"][1][0] = {"coefficient": 1e-13, "exponent": 3.0}
    cm = wn.FittedModel.from_json(data).frequency_independent()
    assert [d.name for d in cm.dropped] == ["S21"]
    expected = 20 * np.log10(1e-13 * (2 * np.pi * 1e3) ** 3)
    assert cm.dropped[0].level_db == pytest.approx(expected, rel=1e-12)
    data["V"][0]["coefficient_at_nearest_half"] = 7e-4
    data["V"][0]["exponent_nearest_half"] = -1.5
    assert wn.FittedModel.from_json(data).frequency_independent().v[0] == 7e-4


# --- FRF analysis -----------------------------------------------------------------------------


def sdof(f, fn=37.0, zeta=0.0, eta=0.0, a=1.0, b=0.0):
    w, wn = 2 * np.pi * np.asarray(f), 2 * np.pi * fn
    return a / (wn**2 - w**2 + 2j * zeta * wn * w + 1j * eta * wn**2) + b


def test_peak_finder_finds_exact_peak_of_sharp_mode() -> None:
    fp, hp = wn.refine_peaks(lambda f: sdof(f, eta=1e-7), [37.0 * (1 + 3e-5)], 1e-4)
    assert fp[0] == pytest.approx(37.0, rel=1e-12)  # hysteretic: peak exactly at f_n
    assert hp[0] == pytest.approx(1 / (1e-7 * (2 * np.pi * 37.0) ** 2), rel=1e-9)
    fp, _ = wn.refine_peaks(lambda f: sdof(f, zeta=0.05), [36.0], 0.1)
    # a broad maximum is flat to round-off over ~√eps: relative accuracy ~1e-8
    assert fp[0] == pytest.approx(37.0 * np.sqrt(1 - 2 * 0.05**2), rel=1e-7)


def test_resonance_grid_properties() -> None:
    f = wn.analysis.resonance_grid(1.0, 1e4, 1000, [10.19, 35.5], 1e-7)
    assert f[0] == 1.0 and f[-1] == 1e4 and f.size >= 1000
    assert np.all(np.diff(f) > 0)
    assert 10.19 in f and 35.5 in f
    assert np.any(np.abs(f / 10.19 - 1 - 1e-7) < 1e-12)


@pytest.mark.parametrize("zeta", [0.002, 0.05, 0.3])
def test_damping_estimator_recovers_synthetic_mode(zeta) -> None:
    f = np.linspace(30.0, 44.0, 301)
    fit = wn.analysis.fit_mode(f, sdof(f, zeta=zeta, b=3e-6), (30.0, 44.0), 37.0, order=2)
    assert fit.zeta == pytest.approx(zeta, rel=1e-8)
    assert fit.f_n == pytest.approx(37.0, rel=1e-10)
    # three modes, the higher-order model isolates the middle one
    f = np.linspace(25.0, 50.0, 801)
    H = sdof(f, 20.0, 0.1) + sdof(f, 37.0, zeta, a=-2.0) + sdof(f, 60.0, 0.02)
    fit = wn.analysis.fit_mode(f, H, (25.0, 50.0), 37.0, order=6)
    assert fit.zeta == pytest.approx(zeta, rel=1e-6)
    assert fit.residual < 1e-8


def test_half_power_damping_of_light_mode() -> None:
    f = np.linspace(36.0, 38.0, 20001)
    h = sdof(f, zeta=0.005)
    fp, hp = wn.refine_peaks(lambda x: sdof(x, zeta=0.005), [37.0], 0.01)
    assert wn.analysis.half_power_damping(f, h, fp[0], hp[0]) == pytest.approx(0.005, rel=1e-3)


def test_peak_reductions_synthetic() -> None:
    f = np.unique(np.concatenate([np.linspace(20, 60, 401), [37.0]]))
    red = wn.analysis.peak_reductions(f, sdof(f, eta=1e-3), sdof(f, zeta=0.1), [37.0])[0]
    expected = 20 * np.log10(abs(sdof(37.0, eta=1e-3)) / abs(sdof(37.0, zeta=0.1)))
    assert red.at_peak_db == pytest.approx(expected, rel=1e-12)
    assert red.peak_to_peak_db <= red.at_peak_db


# --- validation -------------------------------------------------------------------------------


def test_validation_errors(continuous_model, fe_plant) -> None:
    with pytest.raises(ValueError, match=r"gain must be finite"):
        wn.fractional_compensator(np.nan, 1.5)
    with pytest.raises(ValueError, match=r"criterion must be one of \["):
        wn.analytic_design(continuous_model, "nonsense")
    with pytest.raises(ValueError, match=r"W1 must be 2×2"):
        wn.analytic_design(continuous_model, "hinf", W1=np.eye(3))
    with pytest.raises(ValueError, match=r"w2 must be finite"):
        wn.analytic_design(continuous_model, "hinf", w2=np.inf)
    with pytest.raises(ValueError, match=r"w must be finite"):
        wn.control.power_weight(np.nan, -1.5)
    with pytest.raises(ValueError, match=r"the fit has no entry"):
        wn.FittedModel.from_json({"S": [], "V": [], "J": []})
    bad = continuous_model.to_json()
    bad["G"] = {"coefficient": np.inf, "exponent": -1.5}
    with pytest.raises(ValueError, match=r"G\.coefficient must be finite"):
        wn.FittedModel.from_json(bad)
    with pytest.raises(ValueError, match=r"inconsistent shapes: need S̃"):
        wn.closed_loop_map(np.eye(2)[None], np.ones((1, 3, 1)), np.ones((1, 1, 2)),
                          np.ones((1, 1, 1)), np.ones((1, 1, 1)))
    with pytest.raises(ValueError, match=r"P must be finite"):
        fe_plant.closed_loop(np.full(fe_plant.s.shape, np.nan))
    with pytest.raises(ValueError, match=r"1 − γ g"):
        wn.control.constant_closed_loop(continuous_model.frequency_independent(),
                               1.0 / continuous_model.G.coefficient)
    with pytest.raises(ValueError, match=r"band \(0\.0, 4\.0\) holds 5 samples, need 14"):
        wn.analysis.fit_mode(np.arange(5.0), np.ones(5), (0.0, 4.0), 2.0)
    with pytest.raises(ValueError, match=r"need f_guess >"):
        wn.refine_peaks(lambda f: f, [10.0], 1.5)
    with pytest.raises(ValueError, match=r"V1 = PowerLaw"):
        wn.FittedModel(continuous_model.S, continuous_model.V, continuous_model.J,
                      PowerLaw(1.0, 0.0)).frequency_independent()
