"""Design space of P = g s^{3/2}: absorption, root locus, effort, realisable controller, waves."""

from __future__ import annotations

import numpy as np
import pytest

import wavenb as wn
from wavenb import paper
from wavenb import reference as cont
from wavenb.analysis import design_space as ds
from wavenb.control.realisable import realisable_controller

EXPONENT = paper.COMPENSATOR_EXPONENT  # the library takes no default

EI, RHOA = paper.BEAM.EI, paper.BEAM.rhoA
LOSSLESS = wn.BeamParameters(EI=EI, rhoA=RHOA, length=paper.BEAM.length, eps=0.0)
GAMMA_CONT = cont.free_end_power_laws(EI, RHOA)["G"]["coefficient"]
G_HINF = -3.0 / GAMMA_CONT  # the H∞ gain −3/(2v) of the continuous beam (γ = 2v)


@pytest.fixture(scope="module")
def fe():
    return wn.fe_matrices(paper.beam())


@pytest.fixture(scope="module")
def damping(fe):
    return wn.viscous_damping(fe, 2 * np.pi * 100.0)


# -- absorption ---------------------------------------------------------------------------------


def test_lossless_end_balances_power_over_gains_and_band():
    omega = 2 * np.pi * np.geomspace(1.0, 1.0e4, 200)
    res = ds.end_absorption(omega, LOSSLESS, -np.geomspace(1.0, 1.0e5, 40), exponent=EXPONENT)
    assert res.propagating.sum() > 150
    assert np.max(np.abs(res.balance[:, res.propagating])) < 1e-9
    assert np.all(np.isnan(res.absorbed[:, ~res.propagating]))


def test_free_end_reflects_everything():
    res = ds.end_absorption(2 * np.pi * np.array([3.0, 300.0]), LOSSLESS, [0.0], exponent=EXPONENT)
    np.testing.assert_allclose(res.reflected, 1.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(res.absorbed, 0.0, rtol=0, atol=1e-12)


def test_absorption_agrees_with_continuous_semi_infinite_beam():
    """Independent: the exact beam's free-end scattering closed by the same P (complex basis)."""
    omega = 2 * np.pi * np.array([2.0, 5.0, 10.0])
    gains = np.array([-200.0, -770.0, -2300.0])
    sc = cont.free_end_scattering(omega, EI, RHOA, basis="complex")
    P = gains[:, None] * (1j * omega[None, :]) ** 1.5
    r11 = sc.S[:, 0, 0] + sc.V[:, 0] * P * sc.J[:, 0] / (1 - sc.G * P)
    res = ds.end_absorption(omega, LOSSLESS, gains, exponent=EXPONENT)
    np.testing.assert_allclose(res.reflected, np.abs(r11) ** 2, rtol=0, atol=1e-3)


def test_matched_gain_maximises_power_law_absorption():
    g = ds.matched_gain(GAMMA_CONT)
    assert float(ds.power_law_absorption(GAMMA_CONT, g)) == pytest.approx(0.5, abs=1e-15)
    near = ds.power_law_absorption(GAMMA_CONT, g * np.array([0.99, 1.01]))
    assert np.all(near < 0.5)
    assert float(ds.power_law_absorption(GAMMA_CONT, G_HINF)) == pytest.approx(0.375, abs=1e-15)
    res = ds.end_absorption(2 * np.pi * np.array([5.0]), LOSSLESS, [g], exponent=EXPONENT)
    assert res.absorbed[0, 0] == pytest.approx(0.5, abs=1e-3)


def test_matched_gain_rejects_nonpositive_gamma():
    with pytest.raises(ValueError, match="gamma"):
        ds.matched_gain(0.0)


def test_end_absorption_rejects_bad_gains():
    with pytest.raises(ValueError, match="gains"):
        ds.end_absorption(2 * np.pi * np.array([10.0]), LOSSLESS, [[1.0, 2.0]], exponent=EXPONENT)


# -- root locus ---------------------------------------------------------------------------------


def test_root_locus_matches_fractional_roots_gain_by_gain(fe, damping):
    gains = [-100.0, -768.0, -2305.0, 500.0]
    loc = ds.fractional_root_locus(fe, damping, gains, modes=8, exponent=EXPONENT)
    for k, g in enumerate(gains):
        one = wn.fractional_roots(fe, damping, g, exponent=EXPONENT)
        s = one.s[one.s.imag > 0]
        s = s[np.argsort(np.abs(s))][:8]
        np.testing.assert_allclose(loc.s[k], s, rtol=1e-8, atol=0)
        assert loc.unstable[k] == one.unstable
    assert loc.unstable[-1] > 0 and np.all(loc.unstable[:-1] == 0)


def test_root_locus_rejects_exponent_above_two(fe, damping):
    with pytest.raises(ValueError, match="exponent"):
        ds.fractional_root_locus(fe, damping, [-1.0], exponent=2.5)


def test_best_damping_gain_is_a_local_maximum(fe, damping):
    g, zeta = ds.best_damping_gain(fe, damping, (-100.0, -1.0e4), points=61, exponent=EXPONENT)
    near = ds.fractional_root_locus(fe, damping, [0.95 * g, 1.05 * g], exponent=EXPONENT)
    assert np.all(near.damping_ratio[:, 1:8].min(axis=1) < zeta)
    assert -900.0 < g < -650.0  # near the matched gain −1/γ ≈ −770


def test_best_damping_gain_rejects_mixed_signs(fe, damping):
    with pytest.raises(ValueError, match="bounds"):
        ds.best_damping_gain(fe, damping, (-10.0, 10.0), exponent=EXPONENT)


# -- control effort ------------------------------------------------------------------------------


def test_actuator_force_never_exceeds_root_two_of_the_disturbance():
    beam = paper.beam()
    f = np.geomspace(1.0, 1.0e4, 3000)
    H = beam.receptance(2 * np.pi * f)
    for g in (-50.0, -770.0, -2305.0, -1.0e5):
        e = ds.control_effort(H, g * (2j * np.pi * f) ** 1.5)
        assert np.max(np.abs(e.u_per_f)) <= np.sqrt(2) * (1 + 1e-9)
        np.testing.assert_allclose(e.u_per_f + 1, e.y_per_f / H, rtol=1e-9, atol=0)


def test_closed_loop_receptance_of_effort_agrees_with_global_fe():
    beam = paper.beam()
    omega = 2 * np.pi * np.array([7.0, 70.0, 700.0])
    P = wn.fractional_compensator(-2305.0, 1.5)
    e = ds.control_effort(beam.receptance(omega), P(1j * omega))
    np.testing.assert_allclose(e.y_per_f, wn.fe_receptance(beam, omega, P), rtol=1e-8, atol=0)


# -- realisable controller -----------------------------------------------------------------------


@pytest.mark.parametrize("order", [1, 2])
def test_velocity_realization_is_the_controller_over_s(order):
    P = realisable_controller(-2305.0, 2 * np.pi * 2.0e3, rolloff_order=order)
    A, B, C, D = P.velocity_realization()
    assert A.shape == (P.order, P.order) and D[0, 0] == 0.0
    s = 2j * np.pi * np.array([0.5, 30.0, 2.0e3, 4.0e4])
    K = (C @ np.linalg.solve(s[:, None, None] * np.eye(P.order) - A, B))[:, 0, 0]
    np.testing.assert_allclose(K * s, P(s), rtol=1e-9, atol=0)


def test_realisable_controller_follows_the_ideal_below_its_bandwidth():
    P = realisable_controller(-2305.0, 2 * np.pi * 5.0e3, rolloff_order=1)
    s = 2j * np.pi * np.geomspace(16.0, 1.6e3, 40)  # 1.5 decades inside R's band (0.5 Hz–50 kHz)
    ratio = P(s) / (-2305.0 * s**1.5 * P.actuator(s))
    assert np.max(np.abs(ratio - 1)) < 0.03
    np.testing.assert_allclose(P.actuator(s), 1 / (1 + s / (2 * np.pi * 5.0e3)), rtol=1e-14,
                               atol=0)


def test_first_order_rolloff_is_passive_second_order_is_not():
    s = 1j * np.geomspace(1e-1, 1e7, 4000)
    for order, passive in ((1, True), (2, False)):
        P = realisable_controller(-1000.0, 2 * np.pi * 2.0e3, rolloff_order=order)
        assert bool(np.all((-P(s) / s).real > 0)) is passive


def test_rational_closed_loop_matches_python_control(fe, damping):
    """Independent: the same controller interconnected by python-control (statespace module)."""
    ss = pytest.importorskip("wavenb.control.statespace")
    comp = ss.fractional_compensator_state_space(-2305.0, 1.5)  # velocity input, output u
    A = ds.rational_closed_loop(fe, damping, (np.asarray(comp.A), np.asarray(comp.B),
                                              np.asarray(comp.C), np.asarray(comp.D)))
    ref = ss.eigenvalues(ss.closed_loop(wn.beam_state_space(fe, damping), comp))
    mine = np.linalg.eigvals(A)
    assert mine.size == ref.size
    np.testing.assert_allclose(np.sort_complex(mine), np.sort_complex(ref), rtol=1e-6, atol=1e-6)


def test_rolloff_order_decides_stability_at_the_paper_gain(fe, damping):
    for order, stable in ((1, True), (2, False)):
        P = realisable_controller(-2305.0, 2 * np.pi * 2.0e3, rolloff_order=order)
        lam = np.linalg.eigvals(ds.rational_closed_loop(fe, damping, P.velocity_realization()))
        assert bool(np.max(lam.real) < 0) is stable


def test_critical_modal_damping_brackets_the_stability_boundary(fe, damping):
    P = realisable_controller(-768.0, 2 * np.pi * 1.0e3)
    r = P.velocity_realization()
    z = ds.critical_modal_damping(fe, damping, r, tol=1e-7)

    def growth(zeta):
        c = damping + ds.modal_damping_matrix(fe, zeta)
        return np.max(np.linalg.eigvals(ds.rational_closed_loop(fe, c, r)).real)

    assert 1e-4 < z < 0.1
    assert growth(z * 1.001) < 0 < growth(z * 0.99)


def test_realisable_controller_rejects_bad_input():
    with pytest.raises(ValueError, match="bandwidth"):
        realisable_controller(-1.0, -5.0)
    with pytest.raises(ValueError, match="rolloff_order"):
        realisable_controller(-1.0, 10.0, rolloff_order=3)
    with pytest.raises(ValueError, match="gain"):
        realisable_controller(np.nan, 10.0)


# -- margins -------------------------------------------------------------------------------------


def test_loop_margins_of_a_known_loop():
    w = np.geomspace(1e-3, 1e3, 200001)
    m = ds.loop_margins(w, 2.0 / (1j * w + 1) ** 3)
    assert m.gain_margin == pytest.approx(4.0, rel=1e-6)
    assert 2 * np.pi * m.gain_margin_hz == pytest.approx(np.sqrt(3.0), rel=1e-5)
    wc = np.sqrt(2 ** (2 / 3) - 1)
    assert m.phase_margin == pytest.approx(np.pi - 3 * np.arctan(wc), rel=1e-6)
    assert 2 * np.pi * m.phase_margin_hz == pytest.approx(wc, rel=1e-5)


def test_ideal_controller_has_the_passivity_phase_margin(fe, damping):
    fn = wn.analysis.undamped_frequencies(fe) / (2 * np.pi)
    f = np.unique(np.concatenate([np.geomspace(0.1, 1e5, 3000)]
                                 + [x * (1 + 2e-6 * np.tan(np.linspace(-1.5, 1.5, 41)))
                                    for x in fn]))
    w = 2 * np.pi * f
    L = 2305.0 * (1j * w) ** 1.5 * wn.receptance(fe, damping, 1j * w)
    m = ds.loop_margins(w, L)
    assert m.phase_margin >= np.pi / 4 * (1 - 1e-6)
    assert m.modulus_margin >= np.sin(np.pi / 4) * (1 - 1e-6)


def test_loop_margins_rejects_unsorted_frequencies():
    with pytest.raises(ValueError, match="ascending"):
        ds.loop_margins([2.0, 1.0], [0.5, 0.5])


def test_match_poles_rejects_ambiguous_matches():
    with pytest.raises(ValueError, match="same candidate"):
        ds.match_poles([-1 + 10j, -1 + 10.1j], [-1 + 10.05j, -100.0])


# -- waves at node 0 -----------------------------------------------------------------------------


def test_node0_waves_rebuild_the_state_and_agree_with_global_fe():
    beam = paper.beam()
    omega = 2 * np.pi * np.array([4.0, 40.0, 400.0])
    P = wn.fractional_compensator(-2305.0, 1.5)
    nw = ds.node0_waves(beam, omega, P)
    np.testing.assert_allclose(nw.y0, wn.fe_receptance(beam, omega, P), rtol=1e-8, atol=0)
    dec = beam.waves(omega).decomposition
    state = dec.to_state(np.concatenate([nw.outgoing, nw.incident], -1), real_jordan=False)
    np.testing.assert_allclose(state[:, 2], 1 + P(1j * omega) * nw.y0, rtol=1e-8, atol=0)
    np.testing.assert_allclose(state[:, 3], 0.0, rtol=0, atol=1e-8)


def test_pulse_waves_energy_is_parseval_and_y0_matches_state_space(fe, damping):
    ss = pytest.importorskip("wavenb.control.statespace")
    beam = paper.beam()
    dt = 5e-5
    t = np.arange(2**14) * dt
    force = ss.raised_cosine_pulse(t, 1e-3, 1e3)
    P = wn.fractional_compensator(-2305.0, 1.5)
    pw = ds.pulse_waves(beam, force, dt, P)
    fw = 2 * np.pi * np.fft.rfftfreq(t.size, dt)[1:]
    amp = np.abs(pw.waves.incident[:, 0] * pw.spectrum * dt) ** 2 * np.abs(pw.waves.power[:, 2])
    assert pw.energy_in[-1] == pytest.approx(2 / np.pi * np.sum(amp) * (fw[1] - fw[0]), rel=1e-9)
    lossless = (pw.energy_out[-1] - pw.energy_in[-1]) / pw.energy_in[-1]
    assert abs(lossless) < 1e-4  # the beam is (nearly) lossless: what enters it returns
    k = t <= 0.05
    comp = ss.fractional_compensator_state_space(-2305.0, 1.5)
    x, _ = ss.simulate(ss.closed_loop(wn.beam_state_space(fe, damping, full_output=True), comp),
                       t[k], force[k])
    assert np.max(np.abs(pw.y0[k] - x[:, 0])) < 2e-3 * np.max(np.abs(x[:, 0]))


def test_pulse_waves_rejects_short_force():
    with pytest.raises(ValueError, match="force"):
        ds.pulse_waves(paper.beam(), [1.0, 0.0], 1e-4)


# --- the half-power bound has a scope: real loop gains only ---------------------------------

def test_conjugate_matched_law_absorbs_everything_where_g_s32_absorbs_half() -> None:
    from wavenb import reference as cont
    from wavenb.analysis.design_space import (
        conjugate_matched_law,
        law_absorption,
        loop_gain_absorption,
        power_law_absorption,
    )

    EI, rhoA = 2.0e6, 89.0
    w = 2 * np.pi * np.array([100.0])
    ref = cont.free_end_scattering(w, EI, rhoA)
    P = conjugate_matched_law(w, EI, rhoA)
    S_cl = ref.S[0] + np.outer(ref.V[0], ref.J[0]) * P[0] / (1 - ref.G[0] * P[0])
    r11 = (wn.conventions.Q_TILDE @ S_cl @ wn.conventions.Q_TILDE_INV)[0, 0]
    assert abs(r11) < 1e-12
    assert loop_gain_absorption(1j) == pytest.approx(1.0, abs=1e-15)
    x = np.linspace(-10.0, 0.0, 201)
    assert np.max(loop_gain_absorption(x)) == pytest.approx(0.5, abs=1e-15)
    np.testing.assert_allclose(loop_gain_absorption(x), power_law_absorption(1.0, x),
                               rtol=0, atol=1e-15)
    beam0 = wn.BeamParameters(EI=EI, rhoA=rhoA, length=0.4, eps=0.0)
    f = np.geomspace(1.0, 300.0, 40)
    res = law_absorption(2 * np.pi * f, beam0, conjugate_matched_law(2 * np.pi * f, EI, rhoA))
    assert np.min(res.absorbed) > 0.99 and np.max(np.abs(res.balance)) < 1e-9
    with pytest.raises(ValueError, match="law must have shape"):
        law_absorption(2 * np.pi * f, beam0, np.ones(3))
    with pytest.raises(ValueError, match="x must be finite and not equal to 1"):
        loop_gain_absorption(1.0)
