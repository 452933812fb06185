"""The library's public boundary (issue 13): bad input is refused once, naming the argument.

Complex, NaN, scalar and non-integer arguments; the symplectic pairing checked by
:func:`wavenb.decompose`; :func:`wavenb.waves.fe_wavenumbers` above the first stop band.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import wavenb as wn
from wavenb import paper
from wavenb.conventions import time_averaged_power

BEAM = paper.BEAM
OMEGA = 2 * np.pi * np.array([10.0, 100.0])


def _nan_compensator(s):
    return np.full(np.shape(s), np.nan)


@pytest.mark.parametrize("call", [
    lambda w: paper.beam(3).receptance(w),
    lambda w: paper.beam(3).waves(w),
    lambda w: wn.fe_receptance(paper.beam(3), w),
    lambda w: wn.element_waves(w, BEAM),
    lambda w: wn.transfer_matrix(w, BEAM),
    lambda w: BEAM.wavenumber(w),
    lambda w: time_averaged_power(w, np.ones((2, 4))),
    lambda w: wn.decompose(wn.transfer_matrix(OMEGA, BEAM), omega=w),
    lambda w: wn.waves.fe_wavenumbers(w, BEAM),
])
def test_complex_omega_is_refused(call):
    """A complex ω never loses its imaginary part silently (not even a zero one)."""
    with pytest.raises(ValueError, match="^omega must be real"):
        call(OMEGA + 1j)
    with pytest.raises(ValueError, match="^omega must be real"):
        call(OMEGA + 0j)


@pytest.mark.parametrize("call", [
    lambda w: paper.beam(3).receptance(w),
    lambda w: wn.fe_receptance(paper.beam(3), w),
    lambda w: BEAM.wavenumber(w),
    lambda w: wn.decompose(wn.transfer_matrix(OMEGA, BEAM), omega=w),
])
def test_nan_omega_is_refused(call):
    with pytest.raises(ValueError, match="^omega must be finite"):
        call(np.array([OMEGA[0], np.nan]))


def test_scalar_omega_works_everywhere():
    structure = paper.beam(4)
    w = float(OMEGA[0])
    ref = structure.receptance(OMEGA[:1])[0]
    assert structure.receptance(w) == ref and np.shape(structure.receptance(w)) == ()
    assert np.shape(wn.fe_receptance(structure, w)) == ()
    np.testing.assert_allclose(wn.fe_receptance(structure, w), ref, rtol=1e-10, atol=0)
    q = structure.waves(w).node_displacements([0, 2])
    assert q.shape == (2, 2)
    np.testing.assert_allclose(q[0, 0], ref, rtol=1e-12, atol=0)
    assert structure.waves(w).method == "waves"
    assert wn.element_waves(w, BEAM).eigenvalues.shape == (4,)


def test_nan_is_refused_by_the_scattering_relations():
    dec = wn.element_waves(OMEGA, BEAM)
    y = dec.Y_tilde.copy()
    y[0, 1, 2] = np.nan
    f = wn.support_transfer_matrix(paper.SUPPORT)
    with pytest.raises(ValueError, match="^Y_tilde must be finite"):
        wn.force_boundary(y, wn.scattering.SHEAR)
    with pytest.raises(ValueError, match="^input_matrix must be finite"):
        wn.force_boundary(dec.Y_tilde, np.array([[np.nan], [0.0]]))
    with pytest.raises(ValueError, match="^Y must be finite"):
        wn.junction_two_port(y, f)
    with pytest.raises(ValueError, match="^jump must be finite"):
        wn.junction_two_port(dec.Y_tilde, np.where(np.eye(4) > 0, np.nan, f))
    with pytest.raises(ValueError, match="^F must be finite"):
        wn.scattering.support_in_waves(dec.Y_tilde, np.where(np.eye(4) > 0, np.nan, f))
    with pytest.raises(ValueError, match="^T must be finite"):
        wn.decompose(np.full((4, 4), np.nan))


def test_nan_compensator_is_refused():
    structure = paper.beam(3)
    with pytest.raises(ValueError, match=r"^compensator\(s\) must be finite"):
        structure.receptance(OMEGA, _nan_compensator)
    with pytest.raises(ValueError, match=r"^compensator\(s\) must be finite"):
        structure.waves(OMEGA).node_displacements([0], _nan_compensator)
    with pytest.raises(ValueError, match=r"^compensator\(s\) must be finite"):
        wn.fe_receptance(structure, OMEGA, _nan_compensator)
    with pytest.raises(ValueError, match="^compensator must be a function of s"):
        structure.receptance(OMEGA, -2300.0)


def test_counts_and_nodes_must_be_integers():
    structure = paper.beam(3)
    with pytest.raises(ValueError, match="^count must be a non-negative integer, got -1"):
        wn.natural_frequencies(structure, count=-1)
    with pytest.raises(ValueError, match="^count must be a non-negative integer, got 2.5"):
        wn.natural_frequencies(structure, count=2.5)
    with pytest.raises(ValueError, match="^node must be a non-negative integer, got 2.5"):
        wn.fe_receptance(structure, OMEGA, node=2.5)
    with pytest.raises(ValueError, match="^nodes must be a non-negative integer, got 2.5"):
        structure.waves(OMEGA).node_displacements([2.5])
    with pytest.raises(ValueError, match="^nodes must be a non-negative integer, got True"):
        structure.waves(OMEGA).node_displacements([True])
    assert wn.natural_frequencies(structure, count=2).shape == (2,)


def test_fe_wavenumbers_refuses_every_band_above_the_first_edge():
    edges = wn.waves.stop_band_edges(BEAM)
    below = 2 * np.pi * np.array([0.5, 0.999]) * edges[0]
    k_p, k_e = wn.waves.fe_wavenumbers(below, BEAM)
    assert np.all(np.isfinite(k_p)) and np.all(k_p * BEAM.length < np.pi)
    # the second pass band (between the first stop band and the next edge) propagates again,
    # and its pair cosines alone would give aliased wavenumbers
    second = 2 * np.pi * np.array([np.sqrt(edges[1] * edges[2])])
    assert wn.scattering.propagating_band(second, BEAM)[0]
    with pytest.raises(ValueError, match="^omega: fe_wavenumbers is defined in the first pass"):
        wn.waves.fe_wavenumbers(second, BEAM)
    with pytest.raises(ValueError, match="^omega: fe_wavenumbers is defined in the first pass"):
        wn.waves.fe_wavenumbers(2 * np.pi * np.array([1.001 * edges[0]]), BEAM)


def test_decompose_checks_the_symplectic_pairing():
    t = wn.transfer_matrix(OMEGA, BEAM)
    lam = wn.element_waves(OMEGA, BEAM).eigenvalues
    assert np.max(np.abs(lam[..., :2] * lam[..., 2:] - 1)) < 1e-12
    with pytest.raises(ValueError, match=r"^T is not symplectic \(TᵀJT ≠ J"):
        wn.decompose(2.0 * t, omega=OMEGA)
    # symplectic but with one entry perturbed: still caught
    bad = t.copy()
    bad[:, 0, 2] *= 1.5
    with pytest.raises(ValueError, match=r"^T is not symplectic"):
        wn.decompose(bad, omega=OMEGA)
    # eigenvalues 0.5, 0.3j, 2.5, −4 (no reciprocal pairs), whatever TᵀJT gives
    rng = np.random.default_rng(3)
    s = rng.standard_normal((20, 4, 4)) + 1j * rng.standard_normal((20, 4, 4))
    t_bad = s @ (np.array([0.5, 0.3j, 2.5, -4.0])[:, None] * np.linalg.inv(s))
    with pytest.raises(ValueError, match=r"^T( is not symplectic|: the computed eigenvalues)"):
        wn.decompose(t_bad, warn=False)


def test_pair_check_alone_catches_non_reciprocal_eigenvalues(monkeypatch):
    """With the TᵀJT check switched off, the pair check still refuses non-reciprocal λ."""
    import wavenb.waves.decomposition as decomposition

    monkeypatch.setattr(decomposition, "_check_symplectic", lambda T: None)
    t_bad = np.diag([0.5, 0.25, 3.0, 4.0]).astype(complex)  # 0.5·3, 0.25·4 ≠ 1
    with pytest.raises(ValueError, match=r"^the computed eigenvalues are not reciprocal"):
        wn.decompose(t_bad[None])


def test_scale_is_validated():
    t = wn.transfer_matrix(OMEGA, BEAM)
    with pytest.raises(ValueError, match="^scale must be positive"):
        wn.decompose(t, omega=OMEGA, scale=-np.ones(4))
    with pytest.raises(ValueError, match="^scale must be finite"):
        wn.decompose(t, omega=OMEGA, scale=np.array([1.0, np.nan, 1.0, 1.0]))


def test_overflowing_element_is_refused_naming_the_parameters():
    """A span so long that the element's transfer matrix overflows: one clear error."""
    structure = wn.MultiSpanBeam(3, wn.BeamParameters(2e6, 89.0, 1e60, 1e-7), paper.SUPPORT)
    with pytest.raises(ValueError, match="^omega, beam: the element's transfer matrix is not"):
        structure.receptance(OMEGA)


def test_cell_counts_go_through_the_one_validator():
    """A whole float such as 3.0 is not a count: every function that takes a number of cells
    (or of star-product repetitions) refuses it with the validator's message naming the
    parameter, like ``_validation.check_nonnegative_int`` (which the chain's own counts use)."""
    from wavenb.scattering.twoport import star_power

    waves = wn.element_waves(2 * np.pi * np.array([10.0, 100.0]), paper.BEAM)
    T = wn.transfer_matrix(2 * np.pi * np.array([10.0, 100.0]), paper.BEAM)
    through = wn.cell_two_port(waves.right_eigenvalues)
    end = wn.force_boundary(waves.Y_tilde, wn.scattering.SHEAR)
    calls = {
        "n": [lambda v: wn.transition(waves.E_tilde, v),
              lambda v: wn.waves.chain_relation(waves.E_tilde, v),
              lambda v: wn.scattering.chain_product(T, v),
              lambda v: wn.scattering.product_growth(waves, v),
              lambda v: wn.scattering.clamped_free_receptance_product(T, v),
              lambda v: wn.scattering.clamped_free_receptance_waves(waves, v),
              lambda v: star_power(through, v, through)],
        "cells": [lambda v: wn.sensor_relation(waves.Y_tilde, waves.E_tilde, end, v)],
    }
    for name, fns in calls.items():
        for fn in fns:
            for bad in (3.0, True, -1, "3"):
                message = re.escape(f"{name} must be a non-negative integer, got {bad!r}")
                with pytest.raises(ValueError, match=f"^{message}$"):
                    fn(bad)
    assert wn.transition(waves.E_tilde, np.int64(3)).shape == waves.E_tilde.shape
