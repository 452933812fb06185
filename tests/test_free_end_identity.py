"""The actuated free end is a reflection: S0 + I = 2 V0 nᵀ, S0² = I, tr S0 = 0.

Over the Figure 5 grid (1 Hz – 10 kHz, 2001 points, stop bands included); the check must fail
as soon as V0 is perturbed, and the printed S21 of eq. (37) must contradict it.
"""

from __future__ import annotations

import numpy as np
import pytest

import wavenb as wn
from wavenb import analysis as an
from wavenb import paper

# The residuals are scaled by the size of S0 (up to ~800 in the stop bands): round-off is a
# few 1e-16 of that; 1e-13 leaves three decades of margin and is far below any perturbation
# the tests apply (1e-9 relative).
TOL = 1e-13


@pytest.fixture(scope="module")
def fig5():
    omega = 2 * np.pi * np.logspace(0.0, 4.0, 2001)      # the grid of notebook 05a
    rel = wn.free_end_relations(omega, paper.BEAM)
    n = wn.element_waves(omega, paper.BEAM).Y_tilde[:, 2, :2]
    return rel.S, rel.V, n


def test_identity_holds_on_the_figure5_grid(fig5) -> None:
    S, V, n = fig5
    res = an.free_end_identity(S, V, n)
    assert res.holds(TOL), res
    assert np.max(np.abs(np.linalg.det(S) + 1) / (1 + np.max(np.abs(S), axis=(1, 2)) ** 2)) < TOL


@pytest.mark.parametrize("factor", [1 + 1e-9, np.exp(1e-9j), -1.0])
def test_identity_fails_when_V0_is_scaled(fig5, factor) -> None:
    S, V, n = fig5
    res = an.free_end_identity(S, V * factor, n)
    assert not res.holds(TOL)
    assert res.rank_one > 1e-10


def test_identity_fails_when_V2_changes_sign(fig5) -> None:
    # the printed S21 sign would need V2 of the opposite sign, keeping S0
    S, V, n = fig5
    res = an.free_end_identity(S, V * np.array([1.0, -1.0]), n)
    assert res.rank_one > 1e-3


def test_involution_fails_when_S0_is_perturbed(fig5) -> None:
    S, V, n = fig5
    bent = S.copy()
    bent[:, 1, 0] *= 1 + 1e-6
    assert an.free_end_identity(bent, V, n).involution > 1e-12


def test_printed_coefficients_force_a_negative_s21() -> None:
    s11, v1, v2 = (paper.printed_law(k) for k in ("S11", "V1", "V2"))
    implied = an.s21_from_identity(s11.coefficient, v1.coefficient, v2.coefficient)
    assert implied == pytest.approx(-1.6e-13, rel=1e-12, abs=0)
    assert v2.exponent - v1.exponent == pytest.approx(paper.printed_law("S21").exponent, abs=0)
    assert np.sign(implied) != np.sign(paper.printed_law("S21").coefficient)


def test_bad_shapes_are_refused() -> None:
    with pytest.raises(ValueError, match="S must have shape"):
        an.free_end_identity(np.zeros((3, 2)), np.zeros((3, 2)), np.zeros((3, 2)))
    with pytest.raises(ValueError, match="V and n must have shape"):
        an.free_end_identity(np.zeros((3, 2, 2)), np.zeros((3, 3)), np.zeros((3, 2)))
    with pytest.raises(ValueError, match="v1 must be nonzero"):
        an.s21_from_identity(1.0, 0.0, 1.0)
