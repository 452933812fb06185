"""Tests of the chain relations: plain product Tⁿ against the causal wave form (eqs. 14–15)."""

import numpy as np
import pytest

from wavenb import (
    MultiSpanBeam,
    SupportParameters,
    element_waves,
    fe_receptance,
    paper,
    transfer_matrix,
)
from wavenb.scattering import (
    chain_product,
    clamped_free_receptance_product,
    clamped_free_receptance_waves,
    product_growth,
    transfer_to_scattering,
    wave_transfer,
)
from wavenb.waves import chain_relation

BEAM = paper.BEAM
FREE = SupportParameters(0.0, 0.0)


def test_chain_product_is_repeated_multiplication():
    T = transfer_matrix(2 * np.pi * np.array([3.0, 300.0]), BEAM)
    # entries span y/V ~ l³/EI ≈ 3e-8 to V/y ~ EI/l³ ≈ 3e7: relative, entry by entry
    np.testing.assert_allclose(chain_product(T, 3), T @ T @ T, rtol=1e-12, atol=0)
    np.testing.assert_array_equal(chain_product(T, 0), np.broadcast_to(np.eye(4), T.shape))
    with pytest.raises(ValueError, match=r"^n must be a non-negative integer, got 1.5"):
        chain_product(T, 1.5)


@pytest.mark.parametrize("n", [1, 3, 6])
def test_transitional_relation_equals_product_where_accurate(n):
    om = 2 * np.pi * np.geomspace(1.0, 300.0, 25)  # u |λ2|^-n stays < 1e-9 here
    w = element_waves(om, BEAM)
    assert np.all(product_growth(w, n) < 7)
    W = wave_transfer(chain_product(transfer_matrix(om, BEAM), n), w)
    # wave transfer matrix of Tⁿ is block diagonal ...
    assert np.abs(W[..., :2, 2:]).max() < 1e-8 and np.abs(W[..., 2:, :2]).max() < 1e-8
    causal = transfer_to_scattering(W)
    expect = chain_relation(w.E_tilde, n)
    assert np.allclose(causal, expect, rtol=0, atol=1e-8)


@pytest.mark.parametrize("n", [1, 4, 10])
def test_wave_form_matches_global_fe(n):
    om = 2 * np.pi * np.geomspace(1.0, 1e4, 61)
    ref = fe_receptance(MultiSpanBeam(n, BEAM, FREE), om)
    hw = clamped_free_receptance_waves(element_waves(om, BEAM), n)
    assert np.all(np.abs(hw - ref) <= 1e-8 * np.abs(ref))


def test_single_element_product_matches_fe():
    om = 2 * np.pi * np.geomspace(1.0, 1e4, 61)
    ref = fe_receptance(MultiSpanBeam(1, BEAM, FREE), om)
    hp = clamped_free_receptance_product(transfer_matrix(om, BEAM), 1)
    assert np.all(np.abs(hp - ref) <= 1e-10 * np.abs(ref))


def test_product_fails_where_growth_exceeds_precision_and_waves_do_not():
    om = 2 * np.pi * np.array([1e3, 5e3])
    n = 20
    w = element_waves(om, BEAM)
    assert np.all(product_growth(w, n) > 16)  # |λ2|^-n beyond 1/u
    ref = fe_receptance(MultiSpanBeam(n, BEAM, FREE), om)
    hp = clamped_free_receptance_product(transfer_matrix(om, BEAM), n)
    hw = clamped_free_receptance_waves(w, n)
    err_p = np.abs(hp - ref) / np.abs(ref)
    assert np.all(~np.isfinite(err_p) | (err_p > 1e-2))
    assert np.all(np.abs(hw - ref) <= 1e-8 * np.abs(ref))


def test_product_error_tracks_growth():
    # relative error of the product ≈ u |λ2|^-n once it exceeds round-off: never more than
    # two decades above the prediction, and typically within one.  A single error can fall
    # far below it by a lucky cancellation (seen: 10^-2.8 on one CPU), so the lower side is
    # a statement about the median, not about every frequency.
    om = 2 * np.pi * np.geomspace(100.0, 3000.0, 15)
    w = element_waves(om, BEAM)
    T = transfer_matrix(om, BEAM)
    for n in (6, 10):
        ref = fe_receptance(MultiSpanBeam(n, BEAM, FREE), om)
        err = np.abs(clamped_free_receptance_product(T, n) - ref) / np.abs(ref)
        pred = 1.1e-16 * 10 ** product_growth(w, n)
        sel = (pred > 1e-12) & (pred < 1e-3)
        assert sel.sum() >= 3
        ratio = np.log10(err[sel] / pred[sel])
        assert np.all(ratio < 2)
        assert abs(np.median(ratio)) < 1


def test_validation():
    w = element_waves(2 * np.pi * np.array([10.0]), BEAM)
    with pytest.raises(ValueError, match=r"the clamped–free chain needs at least one cell"):
        clamped_free_receptance_waves(w, 0)
    with pytest.raises(ValueError, match=r"^n must be a non-negative integer, got -2"):
        clamped_free_receptance_product(transfer_matrix(2 * np.pi * 10.0, BEAM), -2)
