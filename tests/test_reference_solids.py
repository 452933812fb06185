"""The closed forms of wavenb.reference.solids against tabulated values and their own limits."""

from __future__ import annotations

import numpy as np
import pytest

from wavenb.reference.solids import korteweg_speeds, rectangle_torsion_constant


@pytest.mark.parametrize(("ratio", "beta"), [(1.0, 0.141), (1.5, 0.196), (2.0, 0.229),
                                             (3.0, 0.263), (4.0, 0.281), (5.0, 0.291),
                                             (10.0, 0.312)])
def test_torsion_constant_matches_the_tabulated_coefficients(ratio, beta):
    """``J = β a b³``: Timoshenko & Goodier's table (three digits)."""
    assert rectangle_torsion_constant(ratio, 1.0) == pytest.approx(beta * ratio, abs=5e-4 * ratio)
    assert rectangle_torsion_constant(1.0, ratio) == rectangle_torsion_constant(ratio, 1.0)


def test_torsion_constant_of_a_thin_strip_tends_to_ab3_over_3():
    """``J/(a b³/3) = 1 − 0.630 b/a + …`` for ``b ≪ a``."""
    a, b = 1.0, 1e-3
    assert rectangle_torsion_constant(a, b) / (a * b**3 / 3) == pytest.approx(1 - 0.630 * b / a,
                                                                              abs=1e-6)


def test_torsion_constant_scales_as_length_to_the_fourth():
    assert rectangle_torsion_constant(0.2, 0.1) == pytest.approx(
        1e-8 * rectangle_torsion_constant(20.0, 10.0), rel=1e-13)


def test_korteweg_forms_agree_for_a_thin_wall_and_vanish_for_a_rigid_one():
    a = 0.2
    for e in (1e-3, 1e-4):
        c = korteweg_speeds(a, a + e, 2e11, 0.3, 2.1e9, 1000.0)
        spread = max(c.thin_inner, c.thin_mean, c.thick) / min(c.thin_inner, c.thin_mean, c.thick)
        assert spread - 1 < 2 * e / a          # the forms differ at O(e/a)
    rigid = korteweg_speeds(a, 0.21, 1e30, 0.3, 2.1e9, 1000.0)
    assert rigid.thick == pytest.approx(np.sqrt(2.1e9 / 1000.0), rel=1e-15)
    c = korteweg_speeds(a, 0.21, 19.2e10, 0.3, 2.1e9, 1000.0)
    assert c.thick < c.thin_mean < c.thin_inner < c.fluid


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"inner_radius": 0.3}, "outer_radius must exceed inner_radius"),
    ({"E": -1.0}, "E must be a positive"),
    ({"nu": 0.5}, "nu must be a number in"),
    ({"fluid_density": float("nan")}, "fluid_density must be a positive"),
])
def test_korteweg_refuses_bad_input_by_name(kwargs, message):
    args = {"inner_radius": 0.2, "outer_radius": 0.21, "E": 2e11, "nu": 0.3,
            "bulk_modulus": 2.1e9, "fluid_density": 1000.0, **kwargs}
    with pytest.raises(ValueError, match=message):
        korteweg_speeds(**args)


@pytest.mark.parametrize(("args", "message"), [((0.0, 1.0), "width must be a positive"),
                                               ((1.0, 1.0, 0), "terms must be a positive")])
def test_torsion_constant_refuses_bad_input_by_name(args, message):
    with pytest.raises(ValueError, match=message):
        rectangle_torsion_constant(*args)
