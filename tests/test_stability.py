"""Stability: Nyquist count, exact fractional roots, state-space eigenvalues, passivity."""

import numpy as np
import pytest

import wavenb as wn
from wavenb import paper
from wavenb.control import statespace as ss

EXPONENT = paper.COMPENSATOR_EXPONENT  # the library takes no default

PAPER_GAIN = -2.3e3  # eq. (39); the notebooks use the gain fitted in notebook 06


@pytest.fixture(scope="module")
def model():
    fe = wn.fe_matrices(paper.beam())
    c = wn.viscous_damping(fe, 2 * np.pi * 100.0)
    plant = wn.beam_state_space(fe, c)
    return fe, c, plant, ss.eigenvalues(plant)


def test_open_loop_is_stable(model):
    lam = model[3]
    assert np.all(lam.real < 0)


def test_nyquist_on_synthetic_rational_functions():
    """Known zero counts: a mirrored pair of zeros in the RHP gives 2, a stable ratio 0."""
    def f_bad(s):
        return (s**2 - 0.2 * s + 4.0) / (s**2 + 0.2 * s + 4.0)

    def f_good(s):
        return (s**2 + 0.2 * s + 4.0) / (s**2 + 0.5 * s + 9.0)

    bad = wn.nyquist_count(f_bad, 1e-4, 1e6)
    good = wn.nyquist_count(f_good, 1e-4, 1e6, poles=[-0.25 + 2.98j])
    assert bad.count == 2 and good.count == 0
    assert bad.resolved and good.resolved


def _single_dof(m, c, k):
    return wn.FEMatrices(np.array([[m]]), np.array([[k]]), np.array([[k]]), 0.0), \
        np.array([[c]])


@pytest.mark.parametrize("g", [-50.0, -2.0, 3.0, 40.0])
def test_single_dof_fractional_loop_three_ways(g):
    """m s² + c s + k − g s^{3/2} = 0: polynomial roots in w = √s, eigen-linearisation, Nyquist."""
    m, c, k = 1.0, 0.05, 100.0
    fe, damp = _single_dof(m, c, k)
    w = np.roots([m, -g, c, 0.0, k])
    expected = int(np.sum(np.abs(np.angle(w)) <= np.pi / 4))
    roots = wn.fractional_roots(fe, damp, g, exponent=EXPONENT)
    assert roots.unstable == expected
    assert np.sort_complex(roots.w) == pytest.approx(np.sort_complex(w), rel=1e-8)
    f = wn.return_difference(fe, damp, wn.fractional_compensator(g, 1.5))
    nyq = wn.nyquist_count(f, 1e-6, 1e12, poles=np.roots([m, c, k]))
    assert nyq.valid
    assert nyq.count == expected
    assert (expected > 0) == (g > 0)  # negative g damps, positive g excites


def test_designed_gain_is_stable_by_all_arguments(model):
    fe, c, plant, lam = model
    f = wn.return_difference(fe, c, wn.fractional_compensator(PAPER_GAIN, 1.5))
    nyq = wn.nyquist_count(f, 1e-4, 1e14, poles=lam)
    assert nyq.valid and nyq.count == 0
    roots = wn.fractional_roots(fe, c, PAPER_GAIN, exponent=EXPONENT)
    assert roots.unstable == 0 and roots.margin > 0
    assert np.all(roots.s.real < 0)
    cl = ss.closed_loop(plant, ss.fractional_compensator_state_space(PAPER_GAIN, exponent=EXPONENT))
    assert np.max(ss.eigenvalues(cl).real) < 0
    # the two closed-loop pole sets agree below 1 kHz (Oustaloup accurate there)
    exact = ss.modal_damping(roots.s, 1e3)
    approx = ss.modal_damping(ss.eigenvalues(cl), 1e3)
    assert approx.eigenvalues.size == exact.eigenvalues.size
    assert np.max(np.abs(approx.eigenvalues / exact.eigenvalues - 1)) < 1e-2


@pytest.mark.parametrize("g", [-2.3e1, -2.3e4, -2.3e5])
def test_other_negative_gains_stable(model, g):
    fe, c, plant, lam = model
    assert wn.fractional_roots(fe, c, g, exponent=EXPONENT).unstable == 0
    cl = ss.closed_loop(plant, ss.fractional_compensator_state_space(g, exponent=EXPONENT))
    assert np.max(ss.eigenvalues(cl).real) < 0


def test_positive_gain_is_detected_unstable(model):
    fe, c, plant, lam = model
    g = -PAPER_GAIN
    f = wn.return_difference(fe, c, wn.fractional_compensator(g, 1.5))
    nyq = wn.nyquist_count(f, 1e-4, 1e14, poles=lam)
    assert nyq.valid and nyq.count > 0
    assert wn.fractional_roots(fe, c, g, exponent=EXPONENT).unstable == nyq.count
    cl = ss.closed_loop(plant, ss.fractional_compensator_state_space(g, exponent=EXPONENT))
    assert np.max(ss.eigenvalues(cl).real) > 0


def test_passivity_bounds(model):
    fe, c, _, _ = model
    omega = np.geomspace(1e-3, 1e12, 5000)
    h = wn.receptance(fe, c, 1j * omega)
    good = wn.passivity_check(h, wn.fractional_compensator(PAPER_GAIN, 1.5)(1j * omega), omega)
    assert good.admittance_phase <= np.pi / 2 + 1e-9  # passive structure
    assert good.impedance_phase == pytest.approx(np.pi / 4, abs=1e-12)  # |g| s^{1/2}
    assert good.loop_phase <= 3 * np.pi / 4 + 1e-9 and good.passive
    bad = wn.passivity_check(h, wn.fractional_compensator(-PAPER_GAIN, 1.5)(1j * omega), omega)
    assert bad.min_real_impedance < 0 and not bad.passive
    approx = ss.fractional_approximation(PAPER_GAIN, exponent=EXPONENT)
    rat = wn.passivity_check(h, approx(1j * omega), omega)
    assert rat.min_real_impedance >= 0 and rat.passive
    assert approx.fractional.is_interlaced()
