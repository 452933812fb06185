"""State-space model, causal damping, Oustaloup approximation and time simulation."""

import dataclasses

import numpy as np
import pytest

import wavenb as wn
from wavenb import SupportParameters, paper
from wavenb.control import statespace as ss


@pytest.fixture(scope="module")
def beam():
    return paper.beam()


@pytest.fixture(scope="module")
def fe(beam):
    return wn.fe_matrices(beam)


def test_fe_matrices_reproduce_global_dynamic_stiffness(beam, fe):
    """−ω²M + K(1+jε on the elements) equals the independent global assembly."""
    omega = np.array([0.0, 37.0, 2.0e3, 4.0e4])
    z = wn.model.fe_dynamic_stiffness(beam, omega)
    mine = (-(omega**2)[:, None, None] * fe.mass + fe.stiffness
            + 1j * fe.eps * fe.element_stiffness)
    assert np.max(np.abs(mine - z)) <= 1e-12 * np.max(np.abs(z))
    assert np.allclose(fe.mass, fe.mass.T) and np.allclose(fe.stiffness, fe.stiffness.T)
    assert np.all(np.linalg.eigvalsh(fe.stiffness) > 0)


def test_state_space_frf_equals_fe_frf(fe):
    c = wn.viscous_damping(fe, 2 * np.pi * 100.0)
    plant = wn.beam_state_space(fe, c)
    omega = 2 * np.pi * np.geomspace(1.0, 1e4, 400)
    h_ss = ss.frequency_response(plant, omega)[:, 0, 0]
    h_fe = wn.receptance(fe, c, 1j * omega)
    assert np.max(np.abs(h_ss / h_fe - 1)) < 1e-7
    full = wn.beam_state_space(fe, c, full_output=True)
    h_nodes = ss.frequency_response(full, omega[:50])[:, : fe.n_dofs : 2, 0]
    for node in (0, 3, 9):
        ref = wn.receptance(fe, c, 1j * omega[:50], node=node)
        assert np.max(np.abs(h_nodes[:, node] / ref - 1)) < 1e-7


def test_stiffness_proportional_damping_is_exact_at_omega_ref(beam, fe):
    """At ω_ref the causal model and the hysteretic one have the same dynamic stiffness."""
    w_ref = 2 * np.pi * 123.0
    c = wn.viscous_damping(fe, w_ref)
    h_visc = wn.receptance(fe, c, 1j * np.array([w_ref]))
    h_hyst = wn.fe_receptance(beam, np.array([w_ref]))
    assert abs(h_visc[0] / h_hyst[0] - 1) < 1e-9
    # away from ω_ref they differ, so the test above can fail
    w = 2 * np.pi * np.array([35.527])
    assert abs(wn.receptance(fe, c, 1j * w)[0] / wn.fe_receptance(beam, w)[0] - 1) > 1e-9


def test_rayleigh_damping_matches_loss_factor_at_two_modes():
    eps = 2e-2
    beam = wn.MultiSpanBeam(4, dataclasses.replace(paper.BEAM, eps=eps), paper.SUPPORT)
    fe = wn.fe_matrices(beam)
    fn = wn.natural_frequencies(beam)
    w1, w2 = 2 * np.pi * fn[0], 2 * np.pi * fn[3]
    c = wn.viscous_damping(fe, (w1, w2), kind="rayleigh")
    md = ss.modal_damping(ss.eigenvalues(wn.beam_state_space(fe, c)))
    # ζ = ε/2 where matched (the small support springs are not multiplied by ε)
    for k in (0, 3):
        assert md.damping_ratio[k] == pytest.approx(eps / 2, rel=2e-2)
    assert md.damping_ratio[1] < eps / 2  # Rayleigh dips between the matched modes


def test_modal_damping_of_single_dof():
    m, c, k = 2.0, 3.0, 5.0e3
    a = np.array([[0.0, 1.0], [-k / m, -c / m]])
    md = ss.modal_damping(np.linalg.eigvals(a))
    assert md.damping_ratio.size == 1
    assert md.damping_ratio[0] == pytest.approx(c / (2 * np.sqrt(k * m)), rel=1e-12)
    assert md.natural_frequency_hz[0] == pytest.approx(np.sqrt(k / m) / (2 * np.pi), rel=1e-12)


@pytest.mark.parametrize("nu", [0.5, -0.5, 0.3])
def test_oustaloup_matches_power_inside_band(nu):
    lo, hi = 2 * np.pi * 1e-2, 2 * np.pi * 1e6
    approx = wn.control.normalized_oustaloup(nu, (lo, hi), 16)
    omega = 2 * np.pi * np.geomspace(1.0, 1e4, 500)  # two decades inside each edge
    ratio = approx(1j * omega) / (1j * omega) ** nu
    assert np.max(np.abs(np.abs(ratio) - 1)) < 2e-3
    assert np.max(np.abs(np.angle(ratio))) < np.deg2rad(0.5)
    # proper, stable, minimum phase, interlaced; the realisation agrees with the formula
    assert approx.is_interlaced()
    sys = approx.state_space()
    assert np.all(np.linalg.eigvals(sys.A).real < 0)
    assert np.all(approx.zeros > 0) and np.all(approx.poles > 0)
    assert np.isfinite(sys.D[0, 0]) and sys.D[0, 0] != 0
    h = ss.frequency_response(sys, omega)[:, 0, 0]
    assert np.max(np.abs(h / approx(1j * omega) - 1)) < 1e-10


def test_oustaloup_fails_outside_band():
    approx = wn.control.normalized_oustaloup(0.5, (2 * np.pi * 1.0, 2 * np.pi * 1e3), 6)
    omega = np.array([2 * np.pi * 1e5])
    assert abs(approx(1j * omega)[0] / np.sqrt(1j * omega[0]) - 1) > 0.5


def test_compensator_approximation(fe):
    g = -2.3e3
    approx = ss.fractional_approximation(g, 1.5)
    omega = 2 * np.pi * np.geomspace(1.0, 1e4, 500)
    exact = wn.fractional_compensator(g, 1.5)(1j * omega)
    ratio = approx(1j * omega) / exact
    assert np.max(np.abs(np.abs(ratio) - 1)) < 1e-3
    assert np.max(np.abs(np.angle(ratio))) < np.deg2rad(1.0)
    vel = approx.state_space("velocity")
    disp = approx.state_space("displacement")
    for sys, factor, tol in ((vel, 1j * omega, 1e-10), (disp, 1.0, 1e-5)):
        h = ss.frequency_response(sys, omega)[:, 0, 0] * factor
        assert np.max(np.abs(h / approx(1j * omega) - 1)) < tol
    assert np.all(np.linalg.eigvals(disp.A).real < 0)
    # closed loop FRF against the direct formula H/(1 − P̂ H)
    c = wn.viscous_damping(fe, 2 * np.pi * 100.0)
    plant = wn.beam_state_space(fe, c)
    h = wn.receptance(fe, c, 1j * omega)
    direct = h / (1 - approx(1j * omega) * h)
    for comp in (vel, disp):
        cl = ss.closed_loop(plant, comp)
        assert np.max(np.abs(ss.frequency_response(cl, omega)[:, 0, 0] / direct - 1)) < 1e-5


def test_simulate_single_dof_step():
    m, c, k = 1.0, 0.4, 400.0
    import control

    sys = control.ss([[0, 1], [-k / m, -c / m]], [[0], [1 / m]], [[1, 0]], [[0]])
    t = np.linspace(0, 2.0, 801)
    _, y = ss.simulate(sys, t, np.ones_like(t))
    wn = np.sqrt(k / m)
    z = c / (2 * np.sqrt(k * m))
    wd = wn * np.sqrt(1 - z**2)
    exact = (1 - np.exp(-z * wn * t) * (np.cos(wd * t) + z / np.sqrt(1 - z**2)
                                         * np.sin(wd * t))) / k
    assert np.max(np.abs(y[:, 0] - exact)) < 1e-10 / k


def test_energy_balance_undamped(fe):
    """Energy after the pulse equals the work of the force, and then stays constant."""
    plant = wn.beam_state_space(fe, np.zeros_like(fe.mass), full_output=True)
    t = np.linspace(0.0, 0.02, 4001)
    f = ss.raised_cosine_pulse(t, 2e-3)
    x, _ = ss.simulate(plant, t, f)
    n = fe.n_dofs
    energy = wn.analysis.mechanical_energy(fe, x[:, :n], x[:, n:])
    v0 = x[:, n]
    work = np.sum(0.5 * (f[1:] * v0[1:] + f[:-1] * v0[:-1]) * np.diff(t))
    after = energy[t > 2.5e-3]
    assert np.max(np.abs(after / after[0] - 1)) < 1e-9
    assert energy[-1] == pytest.approx(work, rel=1e-3)


def test_displacement_field_exact_for_cantilever():
    """Hermite interpolation of the FE static tip-load solution is the exact cubic."""
    beam = wn.MultiSpanBeam(5, paper.BEAM, SupportParameters(0.0, 0.0))
    fe = wn.fe_matrices(beam)
    rhs = np.zeros(fe.n_dofs)
    rhs[0] = 1.0
    q = np.linalg.solve(fe.stiffness, rhs)
    x, y = wn.analysis.displacement_field(beam, q, 7)
    ei, length = beam.beam.EI, beam.length
    exact = (2 * length**3 - 3 * length**2 * x + x**3) / (6 * ei)
    assert np.max(np.abs(y - exact)) < 1e-12 * np.max(np.abs(exact))
    assert x[0] == 0.0 and x[-1] == pytest.approx(length)


def test_input_validation(fe):
    with pytest.raises(ValueError, match=r"nu must be in"):
        wn.control.normalized_oustaloup(1.5, (1.0, 10.0), 3)
    with pytest.raises(ValueError, match=r"omega_ref must be positive"):
        wn.viscous_damping(fe, -1.0)
    with pytest.raises(ValueError, match=r"need 0 < omega_1 < omega_2"):
        wn.viscous_damping(fe, (10.0, 1.0), kind="rayleigh")
    with pytest.raises(ValueError, match=r"t must be a uniform grid"):
        ss.simulate(wn.beam_state_space(fe, np.zeros_like(fe.mass)), np.array([0, 1, 3.0]),
                    np.zeros(3))
