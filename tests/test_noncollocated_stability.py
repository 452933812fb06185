"""Exact fractional roots with a sensor away from the actuator, and batched gain scans."""

import numpy as np
import pytest

import wavenb as wn
from wavenb import paper

EXPONENT = paper.COMPENSATOR_EXPONENT  # the library takes no default

def _same_roots(a, b, rel):
    """Every root of ``a`` has a partner in ``b`` within ``rel`` (and the sizes agree)."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.size == b.size
    d = np.min(np.abs(a[:, None] - b[None, :]), axis=1) / np.abs(a)
    assert np.max(d) < rel


def _single_dof(m, c, k):
    return wn.FEMatrices(np.array([[m]]), np.array([[k]]), np.array([[k]]), 0.0), \
        np.array([[c]])


def _chain_4dof():
    """Two nodes (y, θ each) of a toy symmetric system, so that node 1 exists."""
    rng = np.random.default_rng(3)
    a = rng.normal(size=(4, 4))
    mass = np.eye(4) + 0.1 * (a @ a.T)
    kmat = np.array([[2.0, -1.0, 0.0, 0.0], [-1.0, 2.0, -1.0, 0.0],
                     [0.0, -1.0, 2.0, -1.0], [0.0, 0.0, -1.0, 2.0]]) * 100.0
    fe = wn.FEMatrices(mass, kmat, kmat, 0.0)
    return fe, 0.002 * kmat


@pytest.mark.parametrize("g", [-3.0, 4.0])
def test_scan_matches_polynomial_roots_single_dof(g):
    m, c, k = 1.0, 0.05, 100.0
    fe, damp = _single_dof(m, c, k)
    w = np.roots([m, -g, c, 0.0, k])  # w⁴ m − g w³ + w² c + k, w = √s
    scan = wn.fractional_root_scan(fe, damp, [g], exponent=EXPONENT)
    assert np.sort_complex(scan.w[0]) == pytest.approx(np.sort_complex(w), rel=1e-9)
    assert scan.unstable[0] == int(np.sum(np.abs(np.angle(w)) <= np.pi / 4))
    assert bool(scan.stable[0]) == (g < 0)


def test_scan_with_rational_factor_matches_polynomial_roots():
    """P = g s^{1/2} (a − s)/(a + s): (w⁴ m + w² c + k)(a + w²) − g w (a − w²) = 0."""
    m, c, k, a, g = 1.0, 0.05, 100.0, 3.0, -2.0
    fe, damp = _single_dof(m, c, k)
    plant = np.polynomial.polynomial.polymul([k, 0.0, c, 0.0, m], [a, 0.0, 1.0])
    ctrl = -g * np.array([0.0, a, 0.0, -1.0])
    poly = np.polynomial.polynomial.polyadd(plant, ctrl)
    expected = np.polynomial.polynomial.polyroots(poly)
    scan = wn.fractional_root_scan(fe, damp, [g], 0.5, numerator=[a, -1.0],
                                   denominator=[a, 1.0])
    assert np.sort_complex(scan.w[0]) == pytest.approx(np.sort_complex(expected), rel=1e-9)


@pytest.mark.parametrize("g", [-40.0, 25.0])
def test_noncollocated_roots_solve_the_characteristic_equation(g):
    fe, damp = _chain_4dof()
    roots = wn.fractional_roots(fe, damp, g, sensor_node=1, exponent=EXPONENT)
    e = np.zeros((4, 4))
    e[0, 2] = 1.0  # force at y_0, sensed y_1
    for s in roots.s:
        z = s**2 * fe.mass + s * damp + fe.stiffness - g * s**1.5 * e
        sv = np.linalg.svd(z, compute_uv=False)
        assert sv[-1] / sv[0] < 1e-10
    # the collocated matrix is a different equation: its smallest singular value is not 0
    z0 = roots.s[0] ** 2 * fe.mass + roots.s[0] * damp + fe.stiffness
    z0[0, 0] -= g * roots.s[0] ** 1.5
    sv0 = np.linalg.svd(z0, compute_uv=False)
    assert sv0[-1] / sv0[0] > 1e-6


def test_single_and_batched_roots_agree_and_nyquist_counts_them():
    fe, damp = _chain_4dof()
    gains = np.array([-300.0, -40.0, 25.0, 300.0])
    scan = wn.fractional_root_scan(fe, damp, gains, sensor_node=1, exponent=EXPONENT)
    lam = np.linalg.eigvals(np.block([[np.zeros((4, 4)), np.eye(4)],
                                      [-np.linalg.solve(fe.mass, fe.stiffness),
                                       -np.linalg.solve(fe.mass, damp)]]))
    for i, g in enumerate(gains):
        single = wn.fractional_roots(fe, damp, g, sensor_node=1, exponent=EXPONENT)
        _same_roots(scan.w[i], single.w, 1e-8)
        assert scan.unstable[i] == single.unstable
        _same_roots(scan.poles(i), single.s, 1e-8)
        nyq = wn.nyquist_count(
            wn.return_difference(fe, damp, wn.fractional_compensator(g, 1.5), sensor_node=1),
            1e-4, 1e8, poles=lam)
        assert nyq.valid
        assert nyq.count == single.unstable
    assert scan.unstable.tolist() != [0, 0, 0, 0]  # the toy loop is not stable for all g


def test_paper_beam_collocation_against_sensor_at_node_1():
    """Collocated: g < 0 stable; one element away, the designed gain is unstable (Nyquist too)."""
    fe = wn.fe_matrices(paper.beam())
    c = wn.viscous_damping(fe, 2 * np.pi * 100.0)
    gains = -np.logspace(1, 4, 4)
    col = wn.fractional_root_scan(fe, c, gains, sensor_node=0, exponent=EXPONENT)
    non = wn.fractional_root_scan(fe, c, gains, sensor_node=1, exponent=EXPONENT)
    assert np.all(col.stable) and np.all(col.min_damping > 0)
    assert not np.any(non.stable) and np.all(non.min_damping < 0)
    assert np.all(non.unstable > 0)


def test_min_damping_is_the_least_damped_principal_pole():
    fe, damp = _single_dof(1.0, 0.05, 100.0)
    scan = wn.fractional_root_scan(fe, damp, [-2.0], exponent=EXPONENT)
    s = scan.poles(0)
    assert scan.min_damping[0] == pytest.approx(np.min(-s.real / np.abs(s)), rel=1e-12)


def test_bad_arguments_name_the_parameter():
    fe, damp = _chain_4dof()
    with pytest.raises(ValueError, match="sensor_node"):
        wn.fractional_roots(fe, damp, -1.0, sensor_node=2, exponent=EXPONENT)
    with pytest.raises(ValueError, match="sensor_node"):
        wn.return_difference(fe, damp, wn.fractional_compensator(-1.0, 1.5), sensor_node=-1)
    with pytest.raises(ValueError, match="gains"):
        wn.fractional_root_scan(fe, damp, [np.nan], exponent=EXPONENT)
    with pytest.raises(ValueError, match="exponent must be at most 2"):
        wn.fractional_root_scan(fe, damp, [-1.0], 2.5)
    with pytest.raises(ValueError, match="numerator must not have a higher degree"):
        wn.fractional_root_scan(fe, damp, [-1.0], numerator=[1.0, 1.0], exponent=EXPONENT)
    with pytest.raises(ValueError, match="denominator"):
        wn.fractional_root_scan(fe, damp, [-1.0], denominator=[1.0, 0.0], exponent=EXPONENT)
