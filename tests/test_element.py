"""Tests of the numeric element and support matrices (wavenb.element, eqs. 2–4, 28–30).

The numeric matrices are lambdified from :mod:`wavenb.symbolic`; they are checked here against
exact sympy arithmetic, beam statics, rigid-body kinematics, the symplectic structure and an
independent two-element finite-element assembly.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

import wavenb as wn
from wavenb import _validation as _v
from wavenb import paper
from wavenb.symbolic import derivation as sym

J4 = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.eye(2), np.zeros((2, 2))]])

beams = st.builds(
    wn.BeamParameters,
    EI=st.floats(1.0e2, 1.0e8),
    rhoA=st.floats(1.0e-1, 1.0e4),
    length=st.floats(1.0e-2, 1.0e1),
    eps=st.floats(0.0, 0.2),
)
supports = st.builds(wn.SupportParameters, k1=st.floats(0.0, 1.0e9), k2=st.floats(0.0, 1.0e9))


def omega_for_mu(mu: float, beam: wn.BeamParameters) -> float:
    """Angular frequency at which the (undamped) frequency parameter ω² ρA l⁴/EI equals mu."""
    return math.sqrt(mu * beam.EI / (beam.rhoA * beam.length**4))


def symplectic_residual_ok(t: np.ndarray, rtol: float) -> bool:
    """|Tᵀ𝒥T − 𝒥| ≤ rtol·(|T|ᵀ|𝒥||T|) entrywise: the rounding bound of the product itself."""
    residual = np.swapaxes(t, -1, -2) @ J4 @ t - J4
    scale = np.swapaxes(np.abs(t), -1, -2) @ np.abs(J4) @ np.abs(t)
    return bool(np.all(np.abs(residual) <= rtol * scale))


# ---------------------------------------------------------------------------------------------
# Mass and stiffness: statics and rigid-body facts
# ---------------------------------------------------------------------------------------------


@given(beams)
def test_cantilever_tip_stiffness(beam: wn.BeamParameters) -> None:
    """Element clamped at node 0, tip moment free: tip force / tip deflection = 3EI'/l³."""
    k = wn.stiffness_matrix(beam)
    k_tip = k[2:, 2:]
    stiffness = 1.0 / np.linalg.inv(k_tip)[0, 0]
    expected = 3.0 * beam.EI * (1 + 1j * beam.eps) / beam.length**3
    assert stiffness == pytest.approx(expected, rel=1e-10)


def test_cantilever_tip_stiffness_paper_beam() -> None:
    k = wn.stiffness_matrix(paper.BEAM, eps=0.0)
    # static condensation of the tip rotation: k_yy − k_yθ k_θθ⁻¹ k_θy
    condensed = k[2, 2] - k[2, 3] * k[3, 2] / k[3, 3]
    assert condensed.real == pytest.approx(3 * 2.0e6 / 0.4**3, rel=1e-13)
    assert condensed.imag == 0.0


@given(beams)
def test_total_mass_and_rotary_inertia(beam: wn.BeamParameters) -> None:
    m = wn.mass_matrix(beam)
    translation = np.array([1.0, 0.0, 1.0, 0.0])
    rotation = np.array([0.0, 1.0, beam.length, 1.0])  # y = x about node 0
    assert translation @ m @ translation == pytest.approx(beam.rhoA * beam.length, rel=1e-12)
    assert rotation @ m @ rotation == pytest.approx(beam.rhoA * beam.length**3 / 3, rel=1e-12)
    assert np.allclose(m, m.T, rtol=0, atol=0)


@given(beams)
def test_rigid_motions_cost_no_strain_energy(beam: wn.BeamParameters) -> None:
    k = wn.stiffness_matrix(beam)
    for r in (np.array([1.0, 0.0, 1.0, 0.0]), np.array([0.0, 1.0, beam.length, 1.0])):
        assert np.all(np.abs(k @ r) <= 1e-12 * (np.abs(k) @ np.abs(r)))


def test_impedance_is_eq2_and_batched() -> None:
    beam = paper.BEAM
    omega = np.array([[0.0, 10.0], [100.0, 1000.0]])
    z = wn.model.impedance(omega, beam)
    assert z.shape == (2, 2, 4, 4)
    expected = -(omega**2)[..., None, None] * wn.mass_matrix(beam) + wn.stiffness_matrix(beam)
    np.testing.assert_allclose(z, expected, rtol=1e-15)
    np.testing.assert_array_equal(z[0, 0], wn.stiffness_matrix(beam))


# ---------------------------------------------------------------------------------------------
# Transfer matrix against exact sympy arithmetic
# ---------------------------------------------------------------------------------------------


def exact_transfer_matrix(omega: float, beam: wn.BeamParameters, printed: bool) -> np.ndarray:
    """T at the exact binary values of the float inputs: eq. (1) solved (or eq. (4)) in sympy.

    The impedance is evaluated to 60 digits at those values and the symbolic formula applied
    to it in 60-digit arithmetic: within 1e-51 of the formula on the exact entries at 1 Hz,
    the most cancelling case (measured), and half the cost."""
    values = {sym.EI: sp.Rational(beam.EI), sym.rhoA: sp.Rational(beam.rhoA),
              sym.l: sp.Rational(beam.length), sym.eps: sp.Rational(beam.eps),
              sym.omega: sp.Rational(omega)}
    z = sym.impedance_matrix().subs(values).evalf(60)
    t = sym.paper_transfer_matrix(z) if printed else sym.transfer_matrix_from_impedance(z)
    return np.array(t.evalf(30).tolist(), dtype=complex)


@pytest.mark.parametrize("freq_hz", [1.0, 37.0, 1.0e3, 1.0e4])
@pytest.mark.parametrize("printed", [False, True])
def test_transfer_matrix_matches_exact_symbolic(freq_hz: float, printed: bool) -> None:
    beam = paper.BEAM
    omega = 2 * math.pi * freq_hz
    numeric = wn.transfer_matrix(np.array([omega]), beam)[0]
    exact = exact_transfer_matrix(omega, beam, printed)
    np.testing.assert_allclose(numeric, exact, rtol=1e-12, atol=0)


def test_transfer_matrix_matches_exact_symbolic_other_beam() -> None:
    beam = wn.BeamParameters(EI=3.7e3, rhoA=2.3, length=1.7, eps=0.03)
    omega = 2 * math.pi * 5.0
    numeric = wn.transfer_matrix(omega, beam)
    np.testing.assert_allclose(numeric, exact_transfer_matrix(omega, beam, False),
                               rtol=1e-12, atol=0)


def test_transfer_matrix_solves_eq1_numerically() -> None:
    beam = paper.BEAM
    omega = 2 * math.pi * np.array([3.0, 300.0, 3000.0])
    t = wn.transfer_matrix(omega, beam)
    z = wn.model.impedance(omega, beam)
    rng = np.random.default_rng(1)
    left = rng.standard_normal(4) * wn.model.state_scaling(beam)  # a state of physical magnitude
    right = t @ left
    lhs = z @ np.concatenate([np.broadcast_to(left[:2], (3, 2)), right[:, :2]], axis=-1)[..., None]
    rhs = np.concatenate([np.broadcast_to(left[2:], (3, 2)), -right[:, 2:]], axis=-1)
    scale = np.abs(z) @ np.abs(np.concatenate(
        [np.broadcast_to(left[:2], (3, 2)), right[:, :2]], axis=-1))[..., None]
    assert np.all(np.abs(lhs[..., 0] - rhs) <= 1e-11 * scale[..., 0])


def test_transfer_matrix_laplace_on_imaginary_axis() -> None:
    beam = paper.BEAM
    omega = np.array([1.0, 50.0, 5000.0])
    np.testing.assert_allclose(wn.model.transfer_matrix_laplace(1j * omega, beam),
                               wn.transfer_matrix(omega, beam), rtol=1e-13)


# ---------------------------------------------------------------------------------------------
# Symplectic structure, determinant, reciprocal eigenvalues
# ---------------------------------------------------------------------------------------------


@given(st.floats(1e-3, 1e4), st.floats(-0.2, 0.2))
def test_dimensionless_transfer_matrix_symplectic(mu_abs: float, phase: float) -> None:
    mu = mu_abs * np.exp(1j * phase)
    t_hat = wn.model.dimensionless_transfer_matrix(mu)
    assert symplectic_residual_ok(t_hat, 1e-12)
    assert abs(np.linalg.det(t_hat) - 1.0) <= 1e-14 * np.linalg.cond(t_hat)


@given(beams, st.floats(1e-3, 1e3))
def test_transfer_matrix_symplectic_and_unimodular(beam: wn.BeamParameters, mu: float) -> None:
    t = wn.transfer_matrix(omega_for_mu(mu, beam), beam)
    assert symplectic_residual_ok(t, 1e-12)
    # det is invariant under the diagonal state scaling; judge round-off on the balanced matrix
    s = wn.model.state_scaling(beam)
    balanced = t * s[None, :] / s[:, None]
    assert abs(np.linalg.det(t) - 1.0) <= 1e-14 * np.linalg.cond(balanced)


@given(supports)
def test_support_matrix_symplectic_and_unimodular(support: wn.SupportParameters) -> None:
    f = wn.support_transfer_matrix(support)
    assert symplectic_residual_ok(f, 1e-15)
    # unit lower triangular, so det F = 1 exactly ...
    assert np.all(np.triu(f, 1) == 0.0) and np.all(np.diag(f) == 1.0)
    # ... and LU agrees on the balanced matrix S⁻¹ F S (springs made dimensionless by a beam)
    s = wn.model.state_scaling(paper.BEAM)
    balanced = f * s[None, :] / s[:, None]
    assert abs(np.linalg.det(balanced) - 1.0) <= 1e-15 * np.linalg.cond(balanced)


def reciprocal_partner(eigenvalues: np.ndarray) -> np.ndarray:
    """Index of the eigenvalue closest to 1/λ for each λ."""
    mismatch = np.abs(eigenvalues[:, None] * eigenvalues[None, :] - 1.0)
    return np.argmin(mismatch, axis=1), mismatch


@given(beams.filter(lambda b: b.eps >= 1e-3), st.floats(1e-2, 1e3))
def test_eigenvalues_in_reciprocal_pairs(beam: wn.BeamParameters, mu: float) -> None:
    t = wn.transfer_matrix(omega_for_mu(mu, beam), beam)
    lam = np.linalg.eigvals(t)
    partner, mismatch = reciprocal_partner(lam)
    assert np.all(partner != np.arange(4))  # no eigenvalue is its own partner (damped, |λ| ≠ 1)
    assert np.all(partner[partner] == np.arange(4))  # a perfect pairing
    assert np.all(mismatch[np.arange(4), partner] < 1e-8)
    assert np.prod(lam) == pytest.approx(1.0, abs=1e-8)


def test_eigenvalues_reciprocal_at_paper_beam() -> None:
    omega = 2 * math.pi * np.logspace(0, 4, 41)
    lam = np.linalg.eigvals(wn.transfer_matrix(omega, paper.BEAM))
    for row in lam:
        partner, mismatch = reciprocal_partner(row)
        assert np.all(partner[partner] == np.arange(4))
        assert np.all(mismatch[np.arange(4), partner] < 1e-7)


# ---------------------------------------------------------------------------------------------
# Support matrix: physics of the node
# ---------------------------------------------------------------------------------------------


def test_support_matrix_spring_jumps() -> None:
    support = wn.SupportParameters(k1=3.0e5, k2=7.0e4)
    f = wn.support_transfer_matrix(support)
    y, theta, shear, moment = 2.0e-3, -5.0e-4, 11.0, -13.0
    out = f @ np.array([y, theta, shear, moment])
    np.testing.assert_allclose(out, [y, theta, shear - 3.0e5 * y, moment - 7.0e4 * theta],
                               rtol=1e-15)


@pytest.mark.parametrize("omega", [0.0, 200.0])
def test_support_matrix_from_two_element_assembly(omega: float) -> None:
    """Two elements, spring node between them, clamped at node 0, loaded at node 2.

    The global FE solve (springs added to the diagonal) gives the nodal displacements; the
    internal forces on either side of node 1 follow from eq. (1) applied to each element.
    The jump across node 1 must be ``F`` applied to the left state: shear −k1 y, moment −k2 θ.
    """
    beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-3)
    support = wn.SupportParameters(k1=4.0e7, k2=3.0e6)
    z = wn.model.impedance(np.array(omega), beam)
    glob = np.zeros((6, 6), dtype=complex)
    glob[0:4, 0:4] += z
    glob[2:6, 2:6] += z
    glob[2, 2] += support.k1
    glob[3, 3] += support.k2
    load = np.array([0, 0, 0, 0, 1.0e3, -2.0e2], dtype=complex)
    q = np.zeros(6, dtype=complex)
    q[2:] = np.linalg.solve(glob[2:, 2:], load[2:])  # node 0 clamped
    f_left_of_node1 = -(z @ q[0:4])[2:]  # eq. (1), element 0: −f_1 in the second block
    f_right_of_node1 = (z @ q[2:6])[:2]  # eq. (1), element 1: f_1 in the first block
    state_left = np.concatenate([q[2:4], f_left_of_node1])
    state_right = np.concatenate([q[2:4], f_right_of_node1])
    np.testing.assert_allclose(wn.support_transfer_matrix(support) @ state_left, state_right,
                               rtol=1e-9, atol=1e-9 * np.max(np.abs(state_right)))
    assert f_right_of_node1[0] - f_left_of_node1[0] == pytest.approx(-support.k1 * q[2],
                                                                     rel=1e-9)


# ---------------------------------------------------------------------------------------------
# Validation
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["EI", "rhoA", "length"])
@pytest.mark.parametrize(
    "value", [0.0, -1.0, math.nan, math.inf, -math.inf, "abc", "1e5", True, None]
)
def test_beam_parameters_reject_bad_positive(name: str, value: object) -> None:
    with pytest.raises(ValueError, match=name):
        dataclasses.replace(paper.BEAM, **{name: value})


@pytest.mark.parametrize("value", [-1e-9, math.nan, math.inf, "abc", "0.1", True, None])
def test_beam_parameters_reject_bad_eps(value: object) -> None:
    with pytest.raises(ValueError, match="eps"):
        dataclasses.replace(paper.BEAM, eps=value)


def test_beam_parameters_accept_zero_eps_and_convert() -> None:
    beam = wn.BeamParameters(EI=1, rhoA=2, length=3, eps=0)
    assert (beam.EI, beam.rhoA, beam.length, beam.eps) == (1.0, 2.0, 3.0, 0.0)
    assert isinstance(beam.EI, float)


@pytest.mark.parametrize("name", ["k1", "k2"])
@pytest.mark.parametrize("value", [-1.0, math.nan, math.inf, "abc", "1e5", False, None])
def test_support_parameters_reject(name: str, value: object) -> None:
    with pytest.raises(ValueError, match=name):
        dataclasses.replace(paper.SUPPORT, **{name: value})


def test_support_parameters_accept_zero() -> None:
    f = wn.support_transfer_matrix(wn.SupportParameters(k1=0.0, k2=0.0))
    np.testing.assert_array_equal(f, np.eye(4))


@pytest.mark.parametrize("value", [[], [1.0, math.nan], [math.inf], [0.0], [-3.0], "abc"])
def test_as_frequencies_rejects(value: object) -> None:
    with pytest.raises(ValueError, match="omega"):
        _v.as_frequencies(value)


def test_as_frequencies_zero_allowed_only_on_request() -> None:
    np.testing.assert_array_equal(_v.as_frequencies([0.0, 1.0], allow_zero=True), [0.0, 1.0])
    with pytest.raises(ValueError, match="omega"):
        _v.as_frequencies([-1.0], allow_zero=True)


def test_transfer_matrix_rejects_bad_frequencies() -> None:
    with pytest.raises(ValueError, match="omega"):
        wn.transfer_matrix([math.nan], paper.BEAM)
    with pytest.raises(ValueError, match="omega"):
        wn.transfer_matrix([], paper.BEAM)


# ---------------------------------------------------------------------------------------------
# Issue 13: the element length range where the closed forms are representable
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("EI, rhoA, eps", [(2.0e6, 89.0, 1e-7), (2.0e6, 89.0, 0.0),
                                           (1e-3, 1e5, 0.3), (1e12, 1e-4, 0.0)])
def test_length_range_edges_are_representable_and_tight(EI, rhoA, eps):
    tiny, huge = np.finfo(float).tiny, np.finfo(float).max
    low, high = wn.BeamParameters(EI=EI, rhoA=rhoA, length=1.0, eps=eps).length_range()
    assert 0 < low < 1.0 < high < np.inf
    for length in (low * (1 + 1e-9), high * (1 - 1e-9)):
        beam = wn.BeamParameters(EI=EI, rhoA=rhoA, length=length, eps=eps)
        with np.errstate(over="raise", invalid="raise", divide="raise"):  # no overflow
            parts = [wn.mass_matrix(beam), wn.stiffness_matrix(beam), wn.model.state_scaling(beam),
                     np.array([beam.length**4, wn.model.frequency_parameter(1.0, beam)])]
        for part in parts:
            for value in part.real.ravel():  # real parts normal: no underflow either
                assert value == 0.0 or tiny <= abs(value) <= huge, (length, value)
            assert np.all(np.abs(part.imag) <= huge)  # loss parts: finite (may underflow)
    # just outside, refused by name: the bound is where a closed form leaves the normal range
    for length in (low * 0.999, high * 1.001):
        refused = r"^(length = .* m is outside|eps = .* is out of range)"
        with pytest.raises(ValueError, match=refused):
            wn.BeamParameters(EI=EI, rhoA=rhoA, length=length, eps=eps)


def test_extreme_lengths_of_issue_13_are_refused_by_name():
    for length in (1e-160, 1e80):  # ZeroDivisionError / OverflowError in element.py before
        with pytest.raises(ValueError, match=r"^length = 1e[-+]\d+ m is outside"):
            wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=length, eps=1e-7)


def test_out_of_range_loss_factor_and_rigidity_are_named():
    with pytest.raises(ValueError, match=r"^eps = 1e\+300 is out of range: ε enters"):
        wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e300)
    with pytest.raises(ValueError, match=r"^EI = 1e\+308 N m², rhoA = 89.0 kg/m and eps = 0.0 "
                                         r"leave no element length"):
        wn.BeamParameters(EI=1e308, rhoA=89.0, length=0.4)
    for bad, name in ((np.nan, "EI"), (-1.0, "EI"), (True, "EI")):
        with pytest.raises(ValueError, match=rf"^{name} must be"):
            wn.BeamParameters(EI=bad, rhoA=89.0, length=0.4)
