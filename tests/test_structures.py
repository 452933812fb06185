"""Tests of the multispan wave model against the global FE assembly (wavenb.structures)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import wavenb as wn
from wavenb import (
    BeamParameters,
    MultiSpanBeam,
    SupportParameters,
    fe_receptance,
    free_end_relations,
    natural_frequencies,
    paper,
    support_transfer_matrix,
    transfer_matrix,
)
from wavenb import reference as cont
from wavenb.io import read_csv, read_json
from wavenb.model import fe_dynamic_stiffness
from wavenb.paper import BEAM as PAPER_BEAM
from wavenb.paper import SUPPORT as PAPER_SUPPORT
from wavenb.paper import data_path
from wavenb.waves import WaveConditioningWarning

PAPER = paper.beam()


def stop_bands_hz(beam: BeamParameters, support: SupportParameters, f_hz: np.ndarray
                  ) -> np.ndarray:
    """Mask of the undamped periodic cell (support + element) having no propagating wave."""
    undamped = BeamParameters(beam.EI, beam.rhoA, beam.length, 0.0)
    cell = transfer_matrix(2 * np.pi * f_hz, undamped) @ support_transfer_matrix(support)
    lam = np.linalg.eigvals(cell)
    return ~np.any(np.abs(np.abs(lam) - 1) < 1e-7, axis=-1)


def stop_band_midpoints() -> list[float]:
    f = np.logspace(0, 4, 4001)
    stop = stop_bands_hz(PAPER_BEAM, PAPER_SUPPORT, f)
    edges = np.flatnonzero(np.diff(stop.astype(int))) + 1
    runs = np.split(np.arange(f.size), edges)
    return [float(np.sqrt(f[r[0]] * f[r[-1]])) for r in runs if stop[r[0]] and r.size > 2]


def rel_err(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a - b) / np.abs(b)


def test_the_paper_beam_has_stop_bands() -> None:
    mids = stop_band_midpoints()
    # the soft supports make the very low frequencies a stop band; the element adds two more
    assert len(mids) >= 3
    assert mids[0] < 10.0 and any(1400 < m < 1700 for m in mids) and mids[-1] > 7000


def test_wave_model_equals_fe_across_the_range() -> None:
    f = np.logspace(0, 4, 401)
    omega = 2 * np.pi * f
    assert np.max(rel_err(PAPER.receptance(omega), fe_receptance(PAPER, omega))) < 1e-9


def test_wave_model_equals_fe_in_the_stop_bands() -> None:
    mids = np.array(stop_band_midpoints())
    f = np.concatenate([mids, mids * 0.97, mids * 1.03])
    f = f[(f >= 1.0) & (f <= 1e4)]
    omega = 2 * np.pi * f
    assert np.all(stop_bands_hz(PAPER_BEAM, PAPER_SUPPORT, f))
    assert np.max(rel_err(PAPER.receptance(omega), fe_receptance(PAPER, omega))) < 1e-9


@pytest.mark.parametrize("f_hz", [2.0, 12.0, 150.0, 1555.0, 3000.0, 9000.0])
def test_wave_model_equals_fe_at_interior_nodes(f_hz: float) -> None:
    omega = np.array([2 * np.pi * f_hz])
    q = PAPER.waves(omega).node_displacements()
    y_fe = fe_receptance(PAPER, omega, node=range(PAPER.n_spans + 1))
    scale = np.max(np.abs(y_fe))
    np.testing.assert_allclose(q[..., 0], y_fe, rtol=0, atol=1e-9 * scale)
    assert np.all(q[..., -1, :] == 0)  # clamped end


def test_wave_model_equals_fe_at_a_resonance() -> None:
    """At the first natural frequency (ε = 1e-7) both solves are ill-conditioned.

    cond(K) ≈ 1e11 there, so each solve is only good to ~1e-5 relative; we check that they
    still agree to that level (and resolve the same peak).
    """
    f1 = natural_frequencies(PAPER, 1)
    omega = 2 * np.pi * f1
    h, h_fe = PAPER.receptance(omega), fe_receptance(PAPER, omega)
    assert np.abs(h_fe[0]) > 1e-2  # a sharp peak: far above the off-resonance 1e-5 m/N
    cond = np.linalg.cond(fe_dynamic_stiffness(PAPER, omega))
    assert np.max(rel_err(h, h_fe)) < max(1e-6, 1e-15 * float(cond[0]))


def test_wave_model_with_compensator_equals_fe() -> None:
    from wavenb import fractional_compensator

    omega = 2 * np.pi * np.logspace(0, 4, 97)
    P = fractional_compensator(-2.3e3, 1.5)
    assert np.max(rel_err(PAPER.receptance(omega, P), fe_receptance(PAPER, omega, P))) < 1e-9


def test_long_chain_stays_finite_and_matches_fe() -> None:
    chain = MultiSpanBeam(150, PAPER_BEAM, PAPER_SUPPORT)
    omega = 2 * np.pi * np.array([3.0, 400.0, 9000.0])
    h = chain.receptance(omega)
    assert np.all(np.isfinite(h))
    assert np.max(rel_err(h, fe_receptance(chain, omega))) < 1e-8


def test_natural_frequencies_are_singular_points_and_match_the_continuous_beam() -> None:
    fn = natural_frequencies(PAPER, 10)
    assert np.all(np.diff(fn) > 0)
    undamped = MultiSpanBeam(10, BeamParameters(2e6, 89.0, 0.4, 0.0), PAPER_SUPPORT)
    sv = np.linalg.svd(fe_dynamic_stiffness(undamped, 2 * np.pi * fn), compute_uv=False)
    assert np.all(sv[:, -1] / sv[:, 0] < 1e-10)
    ref = cont.multispan_natural_frequencies(2e6, 89.0, 0.4, 10, 1e5, 1e5, 4)
    np.testing.assert_allclose(fn[:4], ref, rtol=2e-3)  # FE converges from above
    assert np.all(fn[:4] >= ref * (1 - 1e-9))


# ---------------------------------------------------------------------------------------------
# Reciprocity and the wave model over random physical parameters (hypothesis)
# ---------------------------------------------------------------------------------------------


def _fe_solve(structure: MultiSpanBeam, omega: np.ndarray, node: int) -> np.ndarray:
    """Displacements y_0 … y_{N−1} for a unit force at ``node`` (global FE)."""
    K = fe_dynamic_stiffness(structure, omega)
    rhs = np.zeros(omega.shape + (K.shape[-1], 1), dtype=complex)
    rhs[..., 2 * node, 0] = 1.0
    return np.linalg.solve(K, rhs)[..., 0::2, 0]


params = dict(
    EI=st.floats(1e4, 1e8),
    rhoA=st.floats(1.0, 500.0),
    length=st.floats(0.1, 2.0),
    eps=st.floats(0.0, 0.05),
    k1=st.floats(0.0, 1e7),
    k2=st.floats(0.0, 1e7),
    n=st.integers(1, 6),
)
KL = np.array([0.0, 1e-8, 1e-3, 0.07, 0.4, 1.3, 2.6, 3.23, 4.5, 6.5])  # 3.23: in a stop band
# Down to the static limit: where the wave basis degenerates (k l → 0, stiff supports) the
# receptance and node displacements switch to the exact FE condensation
# (wavenb.structures.low_frequency_mask), so the bound is the same at every k l.
RTOL = np.full(KL.shape, 1e-8)


def _omega(beam: BeamParameters) -> np.ndarray:
    return (KL / beam.length) ** 2 * np.sqrt(beam.EI / beam.rhoA)


@settings(max_examples=30)
@given(**params, data=st.data())
def test_property_reciprocity(EI, rhoA, length, eps, k1, k2, n, data) -> None:
    beam = BeamParameters(EI, rhoA, length, eps)
    structure = MultiSpanBeam(n, beam, SupportParameters(k1, k2))
    omega = _omega(beam)
    i = data.draw(st.integers(0, n - 1))
    j = data.draw(st.integers(0, n - 1))
    y_i = _fe_solve(structure, omega, i)  # force at i
    y_j = _fe_solve(structure, omega, j)
    scale = np.maximum(np.abs(y_i[..., j]), np.abs(y_j[..., i]))
    np.testing.assert_allclose(y_i[..., j], y_j[..., i], rtol=0, atol=1e-9 * scale.max())
    # the wave model's y_j / f_0 equals the FE model's y_0 / f_j
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WaveConditioningWarning)
        q = structure.waves(omega).node_displacements([j])[..., 0, 0]
    y0_fe = _fe_solve(structure, omega, j)[..., 0]
    # Normwise error: relative to the largest nodal displacement at each frequency.  A node
    # next to a very stiff support moves orders of magnitude less than the rest of the beam, and
    # no solver (wave or FE) resolves such a component to a relative accuracy of its own.
    scale = np.abs(_fe_solve(structure, omega, 0)).max(axis=-1)
    assert np.all(np.abs(q - y0_fe) <= RTOL * scale)


@settings(max_examples=30)
@given(**params)
def test_property_wave_model_equals_fe(EI, rhoA, length, eps, k1, k2, n) -> None:
    beam = BeamParameters(EI, rhoA, length, eps)
    structure = MultiSpanBeam(n, beam, SupportParameters(k1, k2))
    omega = _omega(beam)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WaveConditioningWarning)
        h = structure.receptance(omega)
    h_fe = fe_receptance(structure, omega)
    assert np.all(rel_err(h, h_fe) <= RTOL)


# ---------------------------------------------------------------------------------------------
# The committed data files of notebooks 05a (fig5_scattering.csv) and 05b (model.json)
# ---------------------------------------------------------------------------------------------

FIG5_COLUMNS = ["freq_hz"] + [f"{n}_{p}" for n in
                              ("S11", "S12", "S21", "S22", "V1", "V2", "J1", "J2", "G")
                              for p in ("re", "im")]


def test_committed_fig5_csv_follows_conventions_and_matches_the_library() -> None:
    path = data_path("fig5_scattering.csv")
    assert path.exists(), f"{path} is missing: run notebooks/05a_scattering_figure5.ipynb"
    data = read_csv(path)
    assert list(data) == FIG5_COLUMNS
    f = data["freq_hz"]
    assert f.size >= 1000 and f[0] == 1.0 and f[-1] == 1e4 and np.all(np.diff(f) > 0)
    rel = free_end_relations(2 * np.pi * f, PAPER_BEAM)
    tol = paper.DATA_FILES["fig5_scattering.csv"].tolerances
    for name, z in rel.columns().items():
        stored = data[f"{name}_re"] + 1j * data[f"{name}_im"]
        # within the file's stated bound (relative to the modulus; S21 and V2, computed by
        # cancellation, to 3e-5 of themselves), and no looser than 1e-9 of the largest entry
        assert tol[name].rel <= (3e-5 if name in ("S21", "V2") else 1e-9), name
        assert np.all(np.abs(stored - z) <= tol[name].bound(z)), name


def test_committed_model_json_fit_reads_as_power_laws() -> None:
    path = data_path("model.json")
    assert path.exists(), f"{path} is missing: run notebooks/05b_fit_reproduction.ipynb"
    fit = read_json(path).get("fit")
    assert fit is not None, "data/model.json has no 'fit' entry"
    model = wn.FittedModel.from_json(fit)
    assert len(model.S) == 2 and all(len(r) == 2 for r in model.S)
    assert model.G.exponent == pytest.approx(-1.5, abs=0.01)
    lo, hi = fit["band_hz"]
    assert 0 < lo < hi


@pytest.mark.parametrize(("omega", "message"), [
    ([], "omega must not be empty"),
    ([10.0, np.nan], "omega must be finite"),
    ([10.0, 1j], "omega must be real"),
    ([-5.0], "omega must be non-negative"),
    (["a"], "omega must be real numbers"),
    ([True], "omega must be real numbers"),
])
def test_wave_model_refuses_bad_frequencies(omega, message) -> None:
    beam = wn.MultiSpanBeam(3, PAPER_BEAM, PAPER_SUPPORT)
    with pytest.raises(ValueError, match=message):
        beam.receptance(omega)
    with pytest.raises(ValueError, match=message):
        beam.waves(omega).receptance()


def test_committed_fig6_is_the_closed_loop_of_the_model_json_gain() -> None:
    """data/fig6_frf.csv (notebook 07) is the wave model with data/model.json's compensator.

    Independently re-evaluated here: a gain that differs from the committed one (a relative
    5e-3 is enough) or a changed model fails, and a missing file fails.
    """
    data = read_csv(data_path("fig6_frf.csv"))
    controller = read_json(data_path("model.json"))["controller"]
    P = wn.fractional_compensator(float(controller["gain"]), float(controller["exponent"]))
    f = data["freq_hz"]
    h_open = data["open_re"] + 1j * data["open_im"]
    h_closed = data["closed_re"] + 1j * data["closed_im"]
    beam = paper.beam()
    # within the bounds the file states (its values carry the digits of those bounds)
    tol = paper.DATA_FILES["fig6_frf.csv"].tolerances
    assert tol["open"].rel <= 1e-3 and tol["closed"].rel <= 1e-7
    np.testing.assert_allclose(h_open, beam.receptance(2 * np.pi * f), rtol=tol["open"].rel,
                               atol=0)
    np.testing.assert_allclose(h_closed, beam.receptance(2 * np.pi * f, P),
                               rtol=tol["closed"].rel, atol=0)
    # the closed loop really depends on the gain at this tolerance
    P_off = wn.fractional_compensator(1.005 * float(controller["gain"]),
                                      float(controller["exponent"]))
    off = beam.receptance(2 * np.pi * f, P_off)
    assert np.max(np.abs(off / h_closed - 1)) > 1e-4
