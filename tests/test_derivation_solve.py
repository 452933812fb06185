"""The exact linear solve behind the element split's eigenvectors (``_solve_reduced``).

``element_split_eigenvectors`` itself is checked against ``T̂`` in ``test_symbolic.py`` and,
through the generated module, in ``test_architecture.py``; these cases pin down what the solve
does when its equations fix the unknowns, leave one free, or contradict each other.
"""

from __future__ import annotations

import pytest

sp = pytest.importorskip("sympy")

from wavenb.symbolic.derivation import _solve_reduced  # noqa: E402

w, tau, m = sp.symbols("w tau m")
u0, u1 = sp.symbols("u0 u1")
NO_RELATION = (sp.Integer(1), sp.Integer(0), sp.Integer(0))  # τ² = 0


def test_the_unique_solution_is_exact():
    # (m + 1) v = 0 with v = u0 − 2/3 + u1 m: v ≡ 0, so u0 = 2/3 and u1 = 0, as rationals
    got = _solve_reduced(sp.Matrix([[m + 1]]), 0, sp.Matrix([u0 - sp.Rational(2, 3) + u1 * m]),
                         (w, tau, m), [u0, u1], NO_RELATION)
    assert got == {u0: sp.Rational(2, 3), u1: 0}
    assert all(isinstance(v, sp.Rational) for v in got.values())


def test_the_quadratic_in_tau_reduces_the_equations():
    # τ v = 0 with v = τ + u0 and τ² = τ (a = 1, b = 1, c = 0): τ² + u0 τ = (1 + u0) τ, so
    # u0 = −1; without the reduction the τ² term would read 1 = 0
    got = _solve_reduced(sp.Matrix([[tau]]), 0, sp.Matrix([tau + u0]), (w, tau, m), [u0],
                         (sp.Integer(1), sp.Integer(1), sp.Integer(0)))
    assert got == {u0: -1}


def test_w_squared_is_replaced_before_the_quadratic():
    # w v = 0 with v = w + u0, w² = τ(τ + 4)/4 and τ² = −4τ (b = −4), so that w² = 0:
    # w² + u0 w = u0 w, hence u0 = 0; without the w² step its term would read 1 = 0
    got = _solve_reduced(sp.Matrix([[w]]), 0, sp.Matrix([w + u0]), (w, tau, m), [u0],
                         (sp.Integer(1), sp.Integer(-4), sp.Integer(0)))
    assert got == {u0: 0}


def test_a_free_unknown_is_refused():
    with pytest.raises(ValueError, match=r"do not fix \[u0, u1\] uniquely"):
        _solve_reduced(sp.Matrix([[m]]), 0, sp.Matrix([u0]), (w, tau, m), [u0, u1],
                       NO_RELATION)


def test_contradicting_equations_are_refused():
    # m (u0 + 1) = m u0 would need 1 = 0
    with pytest.raises(ValueError, match="do not fix"):
        _solve_reduced(sp.Matrix([[m]]), m, sp.Matrix([u0 + 1]), (w, tau, m), [u0],
                       NO_RELATION)
