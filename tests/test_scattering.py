"""Tests of the boundary, sensor and support relations (wavenb.scattering, eqs. 16–23, 32–36)
and of the whole free-end model fit (wavenb.fit, eqs. 37–38)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import wavenb as wn
from wavenb import (
    BeamParameters,
    MultiSpanBeam,
    PowerLaw,
    SupportParameters,
    element_waves,
    force_boundary,
    free_end_relations,
    junction_two_port,
    sensor_relation,
    support_transfer_matrix,
    transfer_matrix,
)
from wavenb import reference as cont
from wavenb.control import ENTRY_NAMES, fit_coefficient, fit_free_end_model
from wavenb.conventions import Q_TILDE
from wavenb.io import complex_columns, read_csv, read_json, write_csv, write_json
from wavenb.model import fe_dynamic_stiffness, impedance
from wavenb.paper import BEAM as PAPER_BEAM
from wavenb.paper import SUPPORT as PAPER_SUPPORT
from wavenb.scattering import (
    SHEAR,
    clamped_left_end,
    clamped_right_end,
    free_left_end,
    free_right_end,
    propagating_band,
    support_propagating_coefficients,
    to_complex_waves,
)
from wavenb.waves import departure_frequency, dispersion_error

UNDAMPED = BeamParameters(PAPER_BEAM.EI, PAPER_BEAM.rhoA, PAPER_BEAM.length, 0.0)


def omega_for_kl(kl, beam: BeamParameters = PAPER_BEAM) -> np.ndarray:
    """Angular frequency at which the continuous wavenumber times the element length is kl."""
    return (np.asarray(kl, dtype=float) / beam.length) ** 2 * np.sqrt(beam.EI / beam.rhoA)


def element_stop_band_kl() -> tuple[float, float]:
    """First stop band of the undamped element in k·l, from the eigenvalues of T (bisection)."""
    kl = np.linspace(2.5, 4.0, 30001)
    lam = np.linalg.eigvals(transfer_matrix(omega_for_kl(kl, UNDAMPED), UNDAMPED))
    stop = ~np.any(np.abs(np.abs(lam) - 1) < 1e-8, axis=-1)
    idx = np.flatnonzero(stop)
    return float(kl[idx[0]]), float(kl[idx[-1]])


# Pass-band frequencies of the undamped element (below and above its first stop band).
PASS_KL = np.array([0.05, 0.3, 1.0, 2.0, 2.8, 4.0, 5.5])


def power(omega, state):
    return wn.conventions.time_averaged_power(omega, state)


# ---------------------------------------------------------------------------------------------
# Lossless boundaries conserve the power of propagating waves
# ---------------------------------------------------------------------------------------------


def _left_end_power(beam: BeamParameters, omega: np.ndarray, reflection) -> tuple:
    """Incident (left-going, propagating) and reflected power at a left end."""
    dec = element_waves(omega, beam)
    S = reflection(dec.Y_tilde)
    a = np.zeros(omega.shape + (2,), dtype=complex)
    a[..., 0] = 1.0  # unit propagating wave λ1⁻¹, no evanescent part (complex basis)
    a_t = np.linalg.solve(Q_TILDE, a[..., None])[..., 0]
    b_t = (S @ a_t[..., None])[..., 0]
    yt = dec.Y_tilde
    incident = (yt[..., :, 2:] @ a_t[..., None])[..., 0]
    reflected = (yt[..., :, :2] @ b_t[..., None])[..., 0]
    return power(omega, incident), power(omega, reflected), b_t


def _right_end_power(beam: BeamParameters, omega: np.ndarray, reflection) -> tuple:
    dec = element_waves(omega, beam)
    R = reflection(dec.Y_tilde)
    b = np.zeros(omega.shape + (2,), dtype=complex)
    b[..., 0] = 1.0
    b_t = np.linalg.solve(Q_TILDE, b[..., None])[..., 0]
    a_t = (R @ b_t[..., None])[..., 0]
    yt = dec.Y_tilde
    incident = (yt[..., :, :2] @ b_t[..., None])[..., 0]
    reflected = (yt[..., :, 2:] @ a_t[..., None])[..., 0]
    return power(omega, incident), power(omega, reflected)


@pytest.mark.parametrize("reflection", [free_left_end, clamped_left_end])
def test_lossless_left_end_conserves_propagating_power(reflection) -> None:
    omega = omega_for_kl(PASS_KL, UNDAMPED)
    p_in, p_out, _ = _left_end_power(UNDAMPED, omega, reflection)
    assert np.all(p_in < 0) and np.all(p_out > 0)  # left-going in, right-going out
    np.testing.assert_allclose(p_out, -p_in, rtol=1e-10)


@pytest.mark.parametrize("reflection", [free_right_end, clamped_right_end])
def test_lossless_right_end_conserves_propagating_power(reflection) -> None:
    omega = omega_for_kl(PASS_KL, UNDAMPED)
    p_in, p_out = _right_end_power(UNDAMPED, omega, reflection)
    assert np.all(p_in > 0) and np.all(p_out < 0)
    np.testing.assert_allclose(-p_out, p_in, rtol=1e-10)


# Strategies shared by the lossless (eps = 0) property tests: beam data and the product kl.
LOSSLESS_BEAM = dict(
    EI=st.floats(1e3, 1e8),
    rhoA=st.floats(1.0, 1e3),
    length=st.floats(0.05, 2.0),
    kl=st.sampled_from([0.1, 0.6, 1.5, 2.5, 4.5, 6.0]),
)


@settings(max_examples=25)
@given(**LOSSLESS_BEAM, which=st.sampled_from(["free", "clamped"]))
def test_property_lossless_ends_conserve_power(EI, rhoA, length, kl, which) -> None:
    beam = BeamParameters(EI, rhoA, length, 0.0)
    omega = omega_for_kl(np.array([kl]), beam)
    refl = free_left_end if which == "free" else clamped_left_end
    p_in, p_out, _ = _left_end_power(beam, omega, refl)
    np.testing.assert_allclose(p_out, -p_in, rtol=1e-8)


@settings(max_examples=25)
@given(**LOSSLESS_BEAM, k1=st.floats(0.0, 1e7), k2=st.floats(0.0, 1e7))
def test_property_lossless_support_conserves_power(EI, rhoA, length, kl, k1, k2) -> None:
    """Power left of a support (incident + reflected, full states) equals power right of it."""
    beam = BeamParameters(EI, rhoA, length, 0.0)
    omega = omega_for_kl(np.array([kl]), beam)
    dec = element_waves(omega, beam)
    F = support_transfer_matrix(SupportParameters(k1, k2))
    sc = junction_two_port(dec.Y_tilde, F)
    b_t = np.linalg.solve(Q_TILDE, np.array([1.0, 0.0]))[None, :]
    a_left = (sc.r_l @ b_t[..., None])[..., 0]
    b_right = (sc.t_lr @ b_t[..., None])[..., 0]
    left = (dec.Y_tilde @ np.concatenate([b_t, a_left], -1)[..., None])[..., 0]
    right = (dec.Y_tilde @ np.concatenate([b_right, 0 * b_right], -1)[..., None])[..., 0]
    # the states satisfy the support's jump condition
    np.testing.assert_allclose((F @ left[..., None])[..., 0], right,
                               atol=1e-9 * np.abs(right).max())
    p_inc = power(omega, (dec.Y_tilde[..., :, :2] @ b_t[..., None])[..., 0])
    np.testing.assert_allclose(power(omega, left), power(omega, right), rtol=1e-8,
                               atol=1e-10 * abs(p_inc[0]))
    r, t = support_propagating_coefficients(dec.Y_tilde, F)
    np.testing.assert_allclose(np.abs(r) ** 2 + np.abs(t) ** 2, 1.0, atol=1e-9)
    np.testing.assert_allclose(power(omega, right), np.abs(t) ** 2 * p_inc, rtol=1e-8)


def test_support_without_springs_is_transparent() -> None:
    omega = omega_for_kl(PASS_KL, PAPER_BEAM)
    dec = element_waves(omega, PAPER_BEAM)
    r, t = support_propagating_coefficients(dec.Y_tilde, support_transfer_matrix(
        SupportParameters(0.0, 0.0)))
    np.testing.assert_allclose(r, 0.0, atol=1e-12)
    np.testing.assert_allclose(t, 1.0, atol=1e-12)


# ---------------------------------------------------------------------------------------------
# Sensor relation s > n against a global FE solve
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("cells", [0, 1, 3, 7])
@pytest.mark.parametrize("eps", [1e-7, 0.02])
def test_sensor_relation_matches_fe_solve(cells: int, eps: float) -> None:
    """y_s = J ã_s + G u and b̃_0 = S̃ ã_s + V u (eqs. 21–23) for the state of an FE solve.

    A uniform chain (no springs) free at node 0, clamped at node N, with a unit force at node
    0.  The FE solve gives q at every node; f_s follows from the impedance of element s
    (eq. 1), the waves at node s from Ỹ⁻¹ [q_s; f_s].  Then J, G of the sensor relation must
    map ã_s and u to the displacement found by the FE solve.
    """
    beam = BeamParameters(PAPER_BEAM.EI, PAPER_BEAM.rhoA, PAPER_BEAM.length, eps)
    structure = MultiSpanBeam(12, beam, SupportParameters(0.0, 0.0))
    omega = 2 * np.pi * np.array([3.0, 47.0, 333.0, 1210.0, 2500.0])
    K = fe_dynamic_stiffness(structure, omega)
    rhs = np.zeros(omega.shape + (K.shape[-1], 1), dtype=complex)
    rhs[..., 0, 0] = 1.0
    q = np.linalg.solve(K, rhs)[..., 0]
    q_s, q_next = q[..., 2 * cells: 2 * cells + 2], q[..., 2 * cells + 2: 2 * cells + 4]
    Z = impedance(omega, beam)
    f_s = (Z[..., :2, :2] @ q_s[..., None] + Z[..., :2, 2:] @ q_next[..., None])[..., 0]
    dec = element_waves(omega, beam)
    w_s = np.linalg.solve(dec.Y_tilde, np.concatenate([q_s, f_s], -1)[..., None])[..., 0]
    a_s = w_s[..., 2:]
    end = force_boundary(dec.Y_tilde, SHEAR)
    rel = sensor_relation(dec.Y_tilde, dec.E_tilde, end, cells)  # C = I: y and θ
    y_pred = (rel.J @ a_s[..., None])[..., 0] + rel.G[..., 0]
    np.testing.assert_allclose(y_pred, q_s, rtol=1e-8, atol=1e-9 * np.abs(q_s).max())
    # eq. (23): the wave leaving the actuator from ã_s
    f0 = np.zeros_like(q_s)
    f0[..., 0] = 1.0
    w_0 = np.linalg.solve(dec.Y_tilde, np.concatenate([q[..., :2], f0], -1)[..., None])[..., 0]
    b_pred = (rel.S_tilde @ a_s[..., None])[..., 0] + rel.V[..., 0]
    np.testing.assert_allclose(b_pred, w_0[..., :2], rtol=1e-8,
                               atol=1e-9 * np.abs(w_0[..., :2]).max())


def test_sensor_relation_rejects_negative_cells() -> None:
    dec = element_waves(np.array([10.0]), PAPER_BEAM)
    end = force_boundary(dec.Y_tilde, SHEAR)
    with pytest.raises(ValueError, match=r"^cells must be a non-negative integer, got -1"):
        sensor_relation(dec.Y_tilde, dec.E_tilde, end, -1)


# ---------------------------------------------------------------------------------------------
# The free end against the continuous Euler–Bernoulli beam
# ---------------------------------------------------------------------------------------------


def test_free_end_relations_tend_to_the_continuous_beam() -> None:
    omega = 2 * np.pi * np.array([1.0, 2.0, 5.0])
    rel = free_end_relations(omega, PAPER_BEAM)
    ref = cont.free_end_scattering(omega, PAPER_BEAM.complex_rigidity, PAPER_BEAM.rhoA)
    np.testing.assert_allclose(rel.S, np.broadcast_to([[1, 2], [0, -1]], rel.S.shape),
                               atol=1e-8)
    np.testing.assert_allclose(rel.J, 4.0, rtol=1e-8)
    np.testing.assert_allclose(rel.G, ref.G, rtol=2e-6)
    np.testing.assert_allclose(rel.V, ref.V, rtol=2e-6, atol=2e-6 * np.abs(ref.V).max())
    # the discretisation error of G falls like (k l)⁴ ∝ ω² towards low frequency
    err = np.abs(rel.G / ref.G - 1)
    assert err[1] / err[0] == pytest.approx(4.0, rel=0.01)
    # G independently of the wave split: LAPACK's eigenvectors of T for the two right-going
    # eigenvalues, combined so that the free end carries V = 1 and M = 0; G is then y.
    dec = element_waves(omega, PAPER_BEAM)
    lam, vec = np.linalg.eig(transfer_matrix(omega, PAPER_BEAM))
    for i in range(omega.size):
        right = [int(np.argmin(np.abs(lam[i] - x))) for x in (dec.lam1[i], dec.lam2[i])]
        assert len(set(right)) == 2
        y_r = vec[i][:, right]
        amplitude = np.linalg.solve(y_r[2:], np.array([1.0, 0.0]))
        np.testing.assert_allclose(rel.G[i], (y_r @ amplitude)[0], rtol=1e-9, atol=0)


def test_free_end_relations_columns_and_shape() -> None:
    rel = free_end_relations(2 * np.pi * np.logspace(0, 4, 7), PAPER_BEAM)
    cols = rel.columns()
    assert tuple(cols) == ENTRY_NAMES
    assert all(v.shape == (7,) for v in cols.values())
    with pytest.raises(ValueError, match=r"omega must be one-dimensional"):
        free_end_relations(np.ones((2, 2)), PAPER_BEAM)


def test_to_complex_waves_diagonalises_e_tilde() -> None:
    dec = element_waves(omega_for_kl(PASS_KL), PAPER_BEAM)
    e = to_complex_waves(dec.E_tilde)
    np.testing.assert_allclose(e[..., 0, 0], dec.lam1, rtol=1e-12)
    np.testing.assert_allclose(e[..., 1, 1], dec.lam2, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(e[..., 0, 1], 0.0, atol=1e-13)


def test_propagating_band_matches_the_stop_band_of_t() -> None:
    lo, hi = element_stop_band_kl()
    assert 3.0 < lo < hi < 3.5  # the element's first stop band lies near k l = π
    kl = np.array([0.5, 2.9, (lo + hi) / 2, 4.0])
    band = propagating_band(omega_for_kl(kl), PAPER_BEAM)
    assert band.tolist() == [True, True, False, True]


def test_propagating_departure_frequency() -> None:
    # The fit band of notebook 05b ends where λ1's phase is 1 % off the continuous beam.
    f1 = departure_frequency(PAPER_BEAM, 0.01, "propagating")
    assert abs(abs(dispersion_error(2 * np.pi * f1, PAPER_BEAM)[0]) - 0.01) < 1e-9
    f_lower = np.linspace(1.0, f1, 50)[:-1]
    assert np.all(np.abs(dispersion_error(2 * np.pi * f_lower, PAPER_BEAM)[0]) < 0.01)
    # the same phase error read directly off the damped element's λ1
    lam1 = element_waves(2 * np.pi * f_lower, PAPER_BEAM, warn=False).lam1
    kl = PAPER_BEAM.wavenumber(2 * np.pi * f_lower) * PAPER_BEAM.length
    np.testing.assert_allclose(-np.angle(lam1) / kl - 1.0,
                               dispersion_error(2 * np.pi * f_lower, PAPER_BEAM)[0],
                               rtol=1e-4, atol=1e-12)
    # dimensional analysis: the limit depends on k·l only, so f ∝ √(EI/ρA) / l²
    other = BeamParameters(4 * PAPER_BEAM.EI, PAPER_BEAM.rhoA, 2 * PAPER_BEAM.length, 1e-7)
    assert departure_frequency(other, 0.01, "propagating") == pytest.approx(f1 * 2 / 4,
                                                                             rel=1e-8)
    with pytest.raises(ValueError, match=r"tolerance must lie in"):
        departure_frequency(PAPER_BEAM, 1.5, "propagating")


# ---------------------------------------------------------------------------------------------
# Whole free-end model fit, reproduction table, data round trips
# ---------------------------------------------------------------------------------------------

SYNTH = {"S11": PowerLaw(1.0, 0.0), "S12": PowerLaw(2.0, 0.0), "S21": PowerLaw(-1.3e-13, 3.0),
         "S22": PowerLaw(-1.0, 0.0), "V1": PowerLaw(6.5e-4, -1.5),
         "V2": PowerLaw(-4.2e-17, 1.5), "J1": PowerLaw(4.0, 0.0), "J2": PowerLaw(4.0, 0.0),
         "G": PowerLaw(1.3e-3, -1.5)}
W = 2 * np.pi * np.logspace(0, 4, 801)


def test_whole_model_fit_recovers_synthetic_power_laws(tmp_path) -> None:
    data = {k: law(1j * W) for k, law in SYNTH.items()}
    model = fit_free_end_model(W, data, (1.0, 900.0))
    for name, law in SYNTH.items():
        fit = model.fits[name]
        assert fit.power_law.exponent == pytest.approx(law.exponent, abs=1e-9)
        assert fit.power_law.coefficient == pytest.approx(law.coefficient, rel=1e-9)
        assert model.nearest_half[name] == PowerLaw(pytest.approx(law.coefficient, rel=1e-9),
                                                    law.exponent)
    js = model.to_json({"note": "x"})
    assert js["note"] == "x" and js["band_hz"] == [1.0, 900.0]
    path = write_json(tmp_path / "model.json", {"fit": js, "controller": {"gain": 1.0}})
    back = wn.FittedModel.from_json(read_json(path)["fit"])
    assert back == model.model()
    assert json.loads(path.read_text())["controller"] == {"gain": 1.0}
    with pytest.raises(ValueError, match="entries lack"):
        fit_free_end_model(W, {"S11": data["S11"]}, (1.0, 900.0))


def test_fit_coefficient_with_given_exponent() -> None:
    h = 3.0e-3 * (1j * W) ** -1.5
    assert fit_coefficient(W, h, -1.5, (1.0, 1e3)) == pytest.approx(3.0e-3, rel=1e-12)


def test_fig5_csv_round_trip(tmp_path) -> None:
    rel = free_end_relations(2 * np.pi * np.logspace(0, 4, 1001), PAPER_BEAM)
    cols = {"freq_hz": rel.omega / (2 * np.pi)}
    for name, z in rel.columns().items():
        cols.update(complex_columns(name, z))
    back = read_csv(write_csv(tmp_path / "fig5.csv", cols))
    assert list(back) == list(cols)
    for k, v in cols.items():
        assert np.array_equal(back[k], v)


def test_support_coefficients_independent_of_side() -> None:
    """The support is mirror symmetric: waves from the right see the same |r|, |t|."""
    dec = element_waves(omega_for_kl(PASS_KL), PAPER_BEAM)
    sc = junction_two_port(dec.Y_tilde, support_transfer_matrix(PAPER_SUPPORT))
    r_l = to_complex_waves(sc.r_l)[..., 0, 0]
    r_r = to_complex_waves(sc.r_r)[..., 0, 0]
    t_lr = to_complex_waves(sc.t_lr)[..., 0, 0]
    t_rl = to_complex_waves(sc.t_rl)[..., 0, 0]
    np.testing.assert_allclose(np.abs(r_l), np.abs(r_r), rtol=1e-9)
    np.testing.assert_allclose(np.abs(t_lr), np.abs(t_rl), rtol=1e-9)
