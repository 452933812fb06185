"""Tests of wavenb.cells: condensed cells against the element, the FE mesh and the continuum."""

import numpy as np
import pytest

from wavenb import (
    MultiSpanBeam,
    fe_receptance,
    fractional_compensator,
    natural_frequencies,
    paper,
    transfer_matrix,
)
from wavenb import reference as cont
from wavenb.analysis import lambda1_error, peak_attenuation_study
from wavenb.model import chain_impedance, condensed_impedance, impedance, transfer_from_impedance
from wavenb.paper import BEAM as PAPER_BEAM
from wavenb.paper import SUPPORT as PAPER_SUPPORT

W = 2 * np.pi * np.logspace(0, 4, 60)


def test_transfer_from_impedance_equals_element_transfer_matrix():
    t = transfer_from_impedance(impedance(W, PAPER_BEAM))
    ref = transfer_matrix(W, PAPER_BEAM)
    scale = np.max(np.abs(ref), axis=(-2, -1), keepdims=True)
    assert np.max(np.abs(t - ref) / scale) < 1e-9


def test_one_element_cell_is_the_element():
    assert np.array_equal(condensed_impedance(W, PAPER_BEAM, 1), impedance(W, PAPER_BEAM))


def test_condensation_reproduces_static_end_stiffness_of_the_continuum():
    # At ω = 0 cubic Hermite elements are exact for a uniform beam: any m gives the same cell.
    z1 = condensed_impedance(0.0, PAPER_BEAM, 1).real
    for m in (2, 3, 5):
        zm = condensed_impedance(0.0, PAPER_BEAM, m).real
        assert np.allclose(zm, z1, rtol=1e-9, atol=1e-9 * np.abs(z1).max())


def test_condensed_cell_equals_direct_solve_of_the_chain():
    # Force-free interior: the condensed impedance maps end displacements to end forces.
    m = 3
    z = chain_impedance(W[:5], PAPER_BEAM, m)
    zc = condensed_impedance(W[:5], PAPER_BEAM, m)
    n = z.shape[-1]
    q_end = np.array([1.0, 0.3, -0.2, 0.7])
    b = np.r_[0, 1, n - 2, n - 1]
    i = np.arange(2, n - 2)
    q_int = -np.linalg.solve(z[:, i[:, None], i], (z[:, i[:, None], b] @ q_end)[..., None])[..., 0]
    f_end = z[:, b[:, None], b] @ q_end + (z[:, b[:, None], i] @ q_int[..., None])[..., 0]
    assert np.allclose(zc @ q_end, f_end, rtol=1e-9)


@pytest.mark.parametrize("m", [1, 2, 3])
def test_cell_chain_wave_model_equals_assembled_mesh(m):
    chain = MultiSpanBeam(6, PAPER_BEAM, PAPER_SUPPORT, elements=m)
    h_wave = chain.receptance(W)
    h_fe = fe_receptance(chain, W)
    assert np.max(np.abs(h_wave - h_fe) / np.abs(h_fe)) < 1e-6


def test_m1_chain_equals_structures_fe():
    chain = MultiSpanBeam(10, paper.BEAM, paper.SUPPORT, elements=1)
    P = fractional_compensator(-2000.0, 1.5)
    # receptances of 1e-9 … 1e-6 m/N: relative tolerance only (the default atol=1e-8 would
    # accept a zero result)
    np.testing.assert_allclose(fe_receptance(chain, W, P), fe_receptance(paper.beam(), W, P),
                               rtol=1e-12, atol=0)


def test_lambda1_converges_like_m_to_the_minus_four():
    errs = np.array([lambda1_error(2 * np.pi * np.array([300.0, 1000.0]), PAPER_BEAM, m)[0]
                     for m in (2, 4, 8)])
    slopes = np.log(errs[1:] / errs[:-1]) / np.log(2.0)
    assert np.all(slopes < -3.7) and np.all(slopes > -4.3)


def test_natural_frequencies_converge_to_continuous_beam():
    ref = cont.multispan_natural_frequencies(PAPER_BEAM.EI, PAPER_BEAM.rhoA,
                                                   PAPER_BEAM.length, 10, PAPER_SUPPORT.k1,
                                                   PAPER_SUPPORT.k2, 10)
    errs = [np.max(np.abs(natural_frequencies(
        MultiSpanBeam(10, PAPER_BEAM, PAPER_SUPPORT, elements=m), 10)
                          / ref - 1)) for m in (1, 2, 4)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 1e-3
    # Rayleigh–Ritz: the FE frequencies bound the exact ones from above.
    f2 = natural_frequencies(MultiSpanBeam(10, PAPER_BEAM, PAPER_SUPPORT, elements=2), 10)
    assert np.all(f2 >= ref * (1 - 1e-9))


def test_noncollocated_fe_feedback_with_sensor_at_node_zero_is_collocated():
    P = fractional_compensator(-2300.0, 1.5)
    chain = MultiSpanBeam(10, paper.BEAM, paper.SUPPORT, elements=1)
    h = fe_receptance(chain, W, P, sensor_node=0)
    np.testing.assert_allclose(h, fe_receptance(paper.beam(), W, P), rtol=1e-12, atol=0)


def test_attenuation_study_shapes_and_sign():
    st = peak_attenuation_study([1e5], [2, 4], fractional_compensator(-2300.0, 1.5), (1.0, 1e3),
                                beam=PAPER_BEAM, grid_points=50)
    assert st.attenuation_db.shape == (1, 2)
    assert np.all(st.attenuation_db > 0)
    assert np.all(st.modes >= 1)


def test_invalid_element_count():
    with pytest.raises(ValueError, match=r"elements must be a positive integer"):
        MultiSpanBeam(3, PAPER_BEAM, PAPER_SUPPORT, elements=0)


def test_attenuation_study_open_peaks_do_not_depend_on_round_off_in_the_natural_frequencies():
    """The open-loop peak is taken at the top of the resonance, not at the FE natural frequency.

    A resonance of the eps = 1e-7 beam is about 1e-8 wide (relative), the width of the
    round-off in a long chain's natural frequencies: |H| at a natural frequency shifted by
    1e-8 is several per cent lower, the refined peak the same to 1e-6, and equal to the
    largest |H| of a dense scan across the resonance.
    """
    from wavenb.analysis.studies import _refined_peaks
    from wavenb.structures import MultiSpanBeam

    structure = MultiSpanBeam(5, PAPER_BEAM, PAPER_SUPPORT)
    w_n = 2 * np.pi * natural_frequencies(structure)[:3]
    shifted = w_n * (1 + 1e-8)
    plain = np.abs(structure.waves(w_n).receptance())
    plain_shifted = np.abs(structure.waves(shifted).receptance())
    assert np.max(np.abs(plain_shifted / plain - 1)) > 1e-2  # the problem is real
    top = _refined_peaks(structure, w_n, PAPER_BEAM.eps)
    np.testing.assert_allclose(_refined_peaks(structure, shifted, PAPER_BEAM.eps), top,
                               rtol=1e-6, atol=0)
    x = np.linspace(-1.0, 1.0, 2001) * PAPER_BEAM.eps / 2
    scan = np.abs(structure.waves((w_n[:, None] * (1 + x)).ravel()).receptance())
    np.testing.assert_allclose(top, scan.reshape(3, -1).max(axis=1), rtol=1e-6, atol=0)
