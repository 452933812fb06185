"""Accuracy from the static limit to far above the band (issue 13), against extended precision.

The reference is the global FE model of the N-span beam built here from the exact rational
Hermite element matrices (eqs. 28–29) and the support springs, and solved by Gaussian
elimination with partial pivoting at 30 significant digits (mpmath, on the nonzero entries:
:func:`wavenb.reference.extended.mp_solve`): it shares nothing with the wave model or with
the condensation that :meth:`wavenb.structures.FECellChain.receptance` switches to where the
wave basis degenerates (:func:`wavenb.structures.low_frequency_mask`).
"""

from __future__ import annotations

import warnings

import mpmath
import numpy as np
import pytest

import wavenb as wn
from wavenb import paper
from wavenb.reference.extended import mp_solve
from wavenb.structures import low_frequency_mask
from wavenb.structures.cell_chain import _wave_receptance
from wavenb.waves import WaveConditioningWarning

M_HAT = [[156, 22, 54, -13], [22, 4, 13, -3], [54, 13, 156, -22], [-13, -3, -22, 4]]  # ×1/420
K_HAT = [[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]]
DPS = 30


def mp_fe_receptance(structure: wn.MultiSpanBeam, omega: np.ndarray) -> np.ndarray:
    """``y_0/f`` of the global FE model in ``DPS``-digit arithmetic (``Z = −ω²M + K(1 + jε)``)."""
    with mpmath.workdps(DPS):
        beam, support, n = structure.beam, structure.support, structure.n_spans
        length = mpmath.mpf(beam.length)
        rigidity = mpmath.mpf(beam.EI) * (1 + 1j * mpmath.mpf(beam.eps))
        d = [1, length, 1, length]
        out = []
        for w in np.atleast_1d(omega):
            w2 = mpmath.mpf(float(w)) ** 2
            z = [[(rigidity / length**3 * K_HAT[a][b]
                   - w2 * mpmath.mpf(beam.rhoA) * length / 420 * M_HAT[a][b]) * d[a] * d[b]
                  for b in range(4)] for a in range(4)]
            size = 2 * n
            k = mpmath.zeros(size, size)
            for e in range(n):
                for a in range(4):
                    for b in range(4):
                        if 2 * e + a < size and 2 * e + b < size:
                            k[2 * e + a, 2 * e + b] += z[a][b]
            for node in range(1, n):
                k[2 * node, 2 * node] += mpmath.mpf(support.k1)
                k[2 * node + 1, 2 * node + 1] += mpmath.mpf(support.k2)
            rhs = mpmath.zeros(size, 1)
            rhs[0] = 1
            out.append(complex(mp_solve(k, rhs)[0]))
        return np.array(out)


def _structure(length: float, support: wn.SupportParameters, n: int) -> wn.MultiSpanBeam:
    beam = wn.BeamParameters(paper.BEAM.EI, paper.BEAM.rhoA, length, paper.BEAM.eps)
    return wn.MultiSpanBeam(n, beam, support)


def _rel(h: np.ndarray, ref: np.ndarray) -> np.ndarray:
    return np.abs(h - ref) / np.abs(ref)


F_HZ = np.array([0.0, 1e-8, 1e-5, 1e-2, 1.0, 1e2, 1e5])
SUPPORTS = {"paper": paper.SUPPORT, "none": wn.SupportParameters(0.0, 0.0),
            "stiff": wn.SupportParameters(1e9, 1e9)}


@pytest.mark.parametrize("length", [1e-4, 1e-2, 0.4, 10.0, 1e3])
@pytest.mark.parametrize("support", list(SUPPORTS))
def test_receptance_within_1e8_from_static_to_far_above_the_band(length, support):
    """Issue 13: relative error ≤ 1e-8 for 0 ≤ f ≤ 1e5 Hz and spans of 1e-4 m … 1e3 m."""
    structure = _structure(length, SUPPORTS[support], 10 if support == "paper" else 4)
    omega = 2 * np.pi * F_HZ
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WaveConditioningWarning)
        h = structure.receptance(omega)
    assert np.max(_rel(h, mp_fe_receptance(structure, omega))) <= 1e-8


def test_issue_example_quasi_static_frequencies():
    """``wavenb frf --fmin 1e-5 --fmax 1e-3``: was 4.35e-6 − 3.78e-6j m/N at 1e-5 Hz."""
    structure = paper.beam(10)
    omega = 2 * np.pi * np.geomspace(1e-5, 1e-3, 5)
    h = structure.receptance(omega)
    assert np.max(_rel(h, mp_fe_receptance(structure, omega))) <= 1e-10
    assert np.all(h.imag <= 0)  # passive: the response lags the force


def test_static_compliance_of_a_cantilever():
    """``ω = 0`` without supports: the tip compliance ``L³ / (3 EI (1 + jε))`` (exact for
    Hermite elements), also for the issue's 1e-5 m spans (was off by a factor 2)."""
    for length in (1e-5, 0.4, 1e3):
        structure = _structure(length, SUPPORTS["none"], 10)
        exact = structure.length**3 / (3 * structure.beam.complex_rigidity)
        # 1.5e-13 at 1e-5 m and 0.4 m; 2.6e-12 at 1e3 m, where the condensation by faces of
        # the one engine (pivoted n × n solves) keeps a digit less than the beam's former
        # 2 × 2 closed forms did (below 1e-12)
        np.testing.assert_allclose(structure.receptance(0.0), exact,
                                   rtol=5e-12 if length > 1 else 1e-12, atol=0)
    # the paper's spans at 1e-5 m and 1 Hz: quasi-static; the rotational springs (k2 against
    # EI/L) shift it by about 2e-5 from the bare cantilever, which was off by a factor 2
    structure = _structure(1e-5, paper.SUPPORT, 10)
    h = structure.receptance(2 * np.pi * 1.0)
    assert _rel(h, mp_fe_receptance(structure, 2 * np.pi * 1.0)[0]) <= 1e-10
    exact = structure.length**3 / (3 * structure.beam.complex_rigidity)
    assert abs(h - exact) <= 1e-4 * abs(exact)


def test_wave_basis_alone_fails_where_the_switch_acts():
    """Without the switch (waves at every frequency) the error at 1e-5 Hz is of order 1."""
    structure = paper.beam(10)
    omega = 2 * np.pi * np.array([1e-5, 1e-3])
    assert np.all(low_frequency_mask(omega, structure.beam, structure.cell.support_matrix()))
    ref = mp_fe_receptance(structure, omega)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WaveConditioningWarning)
        waves_only = _wave_receptance(structure.chain, omega)
    assert _rel(waves_only, ref)[0] > 1e-2
    assert np.max(_rel(structure.receptance(omega), ref)) <= 1e-10


def test_method_is_exposed_and_the_band_uses_waves():
    """The paper's band (1 Hz … 10 kHz) is computed from the waves; below it, condensation."""
    structure = paper.beam(10)
    f = np.array([0.0, 1e-3, 0.1, 1.0, 1e2, 1e4])
    model = structure.waves(2 * np.pi * f)
    assert model.method.tolist() == ["condensation"] * 3 + ["waves"] * 3
    # stiffer supports move the switch up (the criterion's κ terms)
    stiff = _structure(0.4, wn.SupportParameters(1e12, 0.0), 10)
    assert stiff.waves(2 * np.pi * np.array([10.0, 1e3])).method.tolist() == [
        "condensation", "waves"]


@pytest.mark.parametrize("n", [1, 2, 7])
def test_node_displacements_and_closed_loop_at_low_frequency(n):
    structure = paper.beam(n)
    omega = 2 * np.pi * np.array([0.0, 1e-6, 0.1, 5.0])
    comp = wn.fractional_compensator(-2300.0, 1.5)
    model = structure.waves(omega)
    for c in (None, comp):
        q = model.node_displacements(list(range(n + 1)), c)[..., 0]
        ref = wn.fe_receptance(structure, omega, c, node=range(n + 1))
        scale = np.abs(ref).max(axis=-1, keepdims=True)
        assert np.all(np.abs(q - ref) <= 1e-10 * scale)
        h = model.receptance(c)
        np.testing.assert_allclose(h, ref[:, 0], rtol=1e-10, atol=0)


def test_cell_chain_at_low_frequency():
    chain = wn.MultiSpanBeam(5, paper.BEAM, paper.SUPPORT, elements=3)
    omega = 2 * np.pi * np.array([0.0, 1e-7, 1e-3, 2.0])
    assert chain.waves(omega).method[:3].tolist() == ["condensation"] * 3
    np.testing.assert_allclose(chain.receptance(omega), wn.fe_receptance(chain, omega),
                               rtol=1e-10, atol=0)


def test_scalar_frequency_works():
    structure = paper.beam(10)
    h = structure.receptance(2 * np.pi * 10.0)
    assert np.shape(h) == ()
    assert h == structure.receptance(np.array([2 * np.pi * 10.0]))[0]
    assert np.shape(structure.receptance(0.0)) == ()


def test_decomposition_refuses_the_static_limit():
    model = paper.beam(3).waves(np.array([0.0, 1.0]))
    with pytest.raises(ValueError, match="omega: the wave decomposition needs ω > 0"):
        _ = model.decomposition


@pytest.mark.parametrize(("length", "k1", "k2", "f_hz"), [
    (0.4, 1e12, 0.0, 6.0),     # κ1 = k1 l³/EI = 3.2e4, kl = 0.2
    (0.4, 0.0, 1e12, 5.0),     # κ2 = k2 l/EI = 2e5, kl = 0.18
    (1e3, 1e12, 0.0, 0.06),    # κ1 = 5e14, kl = 50
])
def test_stiff_supports_move_the_switch(length, k1, k2, f_hz):
    """With supports much stiffer than the span the wave basis fails far above kl = 0.05;
    the criterion's κ terms keep those frequencies on the condensation."""
    structure = _structure(length, wn.SupportParameters(k1, k2), 4)
    omega = 2 * np.pi * np.array([f_hz])
    ref = mp_fe_receptance(structure, omega)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WaveConditioningWarning)
        waves_only = _wave_receptance(structure.chain, omega)
    # the waves alone miss the 1e-10 that the switched receptance meets (by 1e-8 and more
    # with the support scattering by a 4 × 4 solve; by 3e-10 … 1e-8 with the entry-wise
    # two-port, whose R = I − X K [M_b, M_a] keeps the identity exact)
    assert _rel(waves_only, ref)[0] > 1e-10
    assert structure.waves(omega).method.tolist() == ["condensation"]
    assert _rel(structure.receptance(omega), ref)[0] <= 1e-10
