"""Tests of the symbolic derivation (wavenb.symbolic, eqs. 1–4 and 28–30).

Each test checks the derivation against a fact that does not come from the derivation itself:
elementary beam statics, rigid-body kinematics, the matrices as the paper prints them, or an
algebraic identity that the wave decomposition needs.
"""

from __future__ import annotations

import sympy as sp

from wavenb.symbolic import derivation as sym

L, EI, RHOA, EPS, OMEGA, MU = sym.l, sym.EI, sym.rhoA, sym.eps, sym.omega, sym.mu
K1, K2 = sym.k1, sym.k2
X, XI = sym.x, sym.xi


def is_zero_matrix(m: sp.Matrix) -> bool:
    return m.applyfunc(lambda e: sp.expand(sp.cancel(e))) == sp.zeros(*m.shape)


# ---------------------------------------------------------------------------------------------
# Shape functions
# ---------------------------------------------------------------------------------------------


def test_hermite_shape_functions_interpolate_nodal_values() -> None:
    n = sym.hermite_shape_functions()
    dn = n.diff(X)
    for dof in range(4):
        values = [n[dof].subs(X, 0), dn[dof].subs(X, 0), n[dof].subs(X, L), dn[dof].subs(X, L)]
        assert [sp.simplify(v) for v in values] == [int(i == dof) for i in range(4)]
        assert sp.degree(n[dof], X) <= 3


def test_hermite_shape_functions_reproduce_rigid_motions() -> None:
    """A cubic interpolation must reproduce y = 1 (translation) and y = x (rotation) exactly."""
    n = sym.hermite_shape_functions()
    assert sp.expand(n.dot(sp.Matrix([1, 0, 1, 0])) - 1) == 0
    assert sp.expand(n.dot(sp.Matrix([0, 1, L, 1])) - X) == 0


def test_dimensionless_matrices_scale_to_dimensional() -> None:
    d = sp.diag(1, L, 1, L)
    assert is_zero_matrix(sym.mass_matrix() - RHOA * L * d * sym.dimensionless_mass_matrix() * d)
    k = EI * (1 + sp.I * EPS) / L**3 * d * sym.dimensionless_stiffness_matrix() * d
    assert is_zero_matrix(sym.stiffness_matrix() - k)


# ---------------------------------------------------------------------------------------------
# Mass and stiffness against independent facts
# ---------------------------------------------------------------------------------------------


def test_mass_matrix_equals_printed_eq28() -> None:
    assert is_zero_matrix(sym.mass_matrix() - sym.paper_mass_matrix())


def test_stiffness_matrix_equals_printed_eq29() -> None:
    assert is_zero_matrix(sym.stiffness_matrix() - sym.paper_stiffness_matrix())


def test_total_mass_from_rigid_translation() -> None:
    r = sp.Matrix([1, 0, 1, 0])
    assert sp.simplify((r.T * sym.mass_matrix() * r)[0, 0] - RHOA * L) == 0


def test_rotary_inertia_about_left_end() -> None:
    """Rigid rotation y = x about node 0: kinetic-energy form gives ∫ ρA x² dx = ρA l³/3."""
    r = sp.Matrix([0, 1, L, 1])
    assert sp.simplify((r.T * sym.mass_matrix() * r)[0, 0] - RHOA * L**3 / 3) == 0


def test_rigid_motions_are_stress_free() -> None:
    k = sym.stiffness_matrix()
    for r in (sp.Matrix([1, 0, 1, 0]), sp.Matrix([0, 1, L, 1])):
        assert is_zero_matrix(k * r)


def test_cantilever_tip_stiffness_is_3EI_over_l3() -> None:
    """Clamp node 0, condense K onto the tip deflection (tip moment free): 3EI(1+jε)/l³."""
    k = sym.stiffness_matrix()
    k_tip = k[2:, 2:]
    tip_stiffness = 1 / k_tip.inv()[0, 0]
    assert sp.simplify(tip_stiffness - 3 * EI * (1 + sp.I * EPS) / L**3) == 0


def test_cantilever_tip_rotation_under_end_moment() -> None:
    """Tip moment M on a clamped element: θ = M l/EI (beam theory, ε = 0)."""
    k = sym.stiffness_matrix().subs(EPS, 0)
    flexibility = k[2:, 2:].inv()
    assert sp.simplify(flexibility[1, 1] - L / EI) == 0
    # and the tip deflection under that moment: y = M l²/(2EI)
    assert sp.simplify(flexibility[0, 1] - L**2 / (2 * EI)) == 0


# ---------------------------------------------------------------------------------------------
# Impedance and transfer matrix
# ---------------------------------------------------------------------------------------------


def test_impedance_is_eq2() -> None:
    z = sym.impedance_matrix()
    assert is_zero_matrix(z - (-OMEGA**2 * sym.paper_mass_matrix() + sym.paper_stiffness_matrix()))
    assert is_zero_matrix(z - z.T)


def test_transfer_matrix_solves_eq1() -> None:
    """T̂ from the LU solve satisfies eq. (1) for an arbitrary left state."""
    z_hat = sym.dimensionless_stiffness_matrix() - MU * sym.dimensionless_mass_matrix()
    t_hat = sym.dimensionless_transfer_matrix()
    state = sp.Matrix(sp.symbols("y0 th0 V0 M0"))
    right = t_hat * state
    lhs = z_hat * sp.Matrix([state[0], state[1], right[0], right[1]])
    rhs = sp.Matrix([state[2], state[3], -right[2], -right[3]])
    assert is_zero_matrix(lhs - rhs)


def test_transfer_matrix_equals_printed_eq4_dimensionless() -> None:
    z_hat = sym.dimensionless_stiffness_matrix() - MU * sym.dimensionless_mass_matrix()
    assert is_zero_matrix(sym.paper_transfer_matrix(z_hat) - sym.dimensionless_transfer_matrix())


def test_transfer_matrix_dimensional_at_rational_point() -> None:
    """LU solve of eq. (1), eq. (4) as printed and S T̂(μ) S⁻¹ agree exactly at a rational point."""
    values = {EI: sp.Rational(7, 3), RHOA: sp.Rational(5, 2), L: sp.Rational(3, 4),
              EPS: sp.Rational(1, 20), OMEGA: sp.Rational(9, 2)}
    z = sym.impedance_matrix().subs(values)
    t_lu = sym.transfer_matrix_from_impedance(z).applyfunc(sp.expand_complex)
    t_paper = sym.paper_transfer_matrix(z).applyfunc(sp.expand_complex)
    s = sym.state_scaling()
    t_scaled = (s * sym.dimensionless_transfer_matrix().subs(MU, sym.frequency_parameter())
                * s.inv()).subs(values).applyfunc(sp.expand_complex)
    assert t_lu == t_paper
    assert t_lu == t_scaled
    assert t_lu.free_symbols == set()


def test_static_transfer_matrix_is_beam_statics() -> None:
    """At μ = 0, T = S T̂ S⁻¹ is the transfer of the static beam field (Euler–Bernoulli)."""
    t0 = sym.dimensionless_transfer_matrix().subs(MU, 0)
    s = sym.state_scaling().subs(EPS, 0)
    t = s * t0 * s.inv()
    y0, th0, v0, m0 = sp.symbols("y0 th0 V0 M0")
    y1, th1, v1, m1 = t * sp.Matrix([y0, th0, v0, m0])
    # Statics with V = EI y''' and M = −EI y'': V' = 0 and M' = −V, so M(x) = M0 − V0 x
    # and y'' = −M/EI = (V0 x − M0)/EI, integrated twice over [0, l].
    assert sp.expand(v1 - v0) == 0
    assert sp.expand(m1 - (m0 - v0 * L)) == 0
    assert sp.expand(th1 - (th0 + (v0 * L**2 / 2 - m0 * L) / EI)) == 0
    assert sp.expand(y1 - (y0 + th0 * L + (v0 * L**3 / 6 - m0 * L**2 / 2) / EI)) == 0


def test_state_scaling_preserves_symplectic_form_up_to_factor() -> None:
    s = sym.state_scaling()
    j = sym.symplectic_form()
    ei = EI * (1 + sp.I * EPS)
    assert is_zero_matrix(s.T * j * s - ei / L**3 * j)


def _in_its_field(matrix: sp.Matrix):
    """``matrix`` over sympy's field of rational functions of its symbols (exact, and 40 times
    faster for a determinant than cancelling sympy expressions)."""
    from sympy.polys.matrices import DomainMatrix

    return DomainMatrix.from_Matrix(matrix)


def test_transfer_matrix_symplectic_and_unimodular() -> None:
    t_hat = sym.dimensionless_transfer_matrix()
    assert sym.is_symplectic(t_hat)
    assert _in_its_field(t_hat).det() == 1


def test_characteristic_polynomial_is_palindromic() -> None:
    coeffs = _in_its_field(sym.dimensionless_transfer_matrix()).charpoly()   # monic, in λ
    assert len(coeffs) == 5
    assert all(a == b for a, b in zip(coeffs, coeffs[::-1], strict=True))
    assert coeffs[1] != coeffs[0]  # not trivially (λ − 1)⁴-like


def test_is_zero_matrix_knows_the_imaginary_unit() -> None:
    # sympy's polynomial domains take I as one more symbol: (1 + I a)² − 1 − 2 I a + a² is
    # not zero there, and is zero; a small nonzero entry is not.
    a = sp.Symbol("a")
    zero = (1 + sp.I * a) ** 2 - 1 - 2 * sp.I * a + a**2
    assert sym.is_zero_matrix(sp.Matrix([[zero, 0], [a - a, 0]]))
    assert not sym.is_zero_matrix(sp.Matrix([[zero + a / 10**30]]))
    # and so does is_symplectic: diag(I, −I) is symplectic because I·(−I) = 1
    assert sym.is_symplectic(sp.diag(sp.I, -sp.I))


def test_is_symplectic_rejects_non_symplectic() -> None:
    assert not sym.is_symplectic(sp.diag(2, 1, 1, 1))
    # A shear-moment swap of the spring rows (eq. 30 read in the wrong ordering) is not
    # symplectic unless k1 = k2.
    wrong = sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, -K2, 1, 0], [-K1, 0, 0, 1]])
    assert not sym.is_symplectic(wrong)


# ---------------------------------------------------------------------------------------------
# Support matrix
# ---------------------------------------------------------------------------------------------


def test_support_matrix_physical_jumps() -> None:
    f = sym.support_transfer_matrix()
    y, th, v, m = sp.symbols("y theta V M")
    out = f * sp.Matrix([y, th, v, m])
    assert list(out) == [y, th, v - K1 * y, m - K2 * th]


def test_support_matrix_is_paper_eq30_permuted() -> None:
    p = sym.paper_to_package_permutation()
    assert p * p.T == sp.eye(4)
    assert sym.support_transfer_matrix() == p * sym.paper_support_matrix() * p.T


def test_support_matrix_symplectic_and_unimodular() -> None:
    f = sym.support_transfer_matrix()
    assert sym.is_symplectic(f)
    assert f.det() == 1
    # the paper's matrix is symplectic in its own ordering, with the permuted form
    p = sym.paper_to_package_permutation()
    j_paper = p.T * sym.symplectic_form() * p
    f_paper = sym.paper_support_matrix()
    assert is_zero_matrix(f_paper.T * j_paper * f_paper - j_paper)


# ---------------------------------------------------------------------------------------------
# The closed-form wave split of the element (wavenb.waves._element_split)
# ---------------------------------------------------------------------------------------------


def _split_polynomials():
    """The split's polynomials in m, as the package evaluates them, with exact constants."""
    from wavenb.waves._element_split import coefficients

    m = sp.Symbol("m")
    exact = lambda e: sp.nsimplify(e, rational=True)  # noqa: E731  (12.0 → 12: integers)
    coef = {k: tuple(map(exact, v)) if isinstance(v, tuple) else exact(v)
            for k, v in coefficients(m).items()}
    t_hat = sym.dimensionless_transfer_matrix().subs(MU, 420 * m)
    return m, coef, t_hat


def test_element_split_quadratics_are_the_characteristic_polynomial() -> None:
    # det(λI − T̂)/λ² = σ² − tr T̂ σ + c₂ − 2 (palindromic, eq. 8); in τ = σ − 2 and ρ = σ + 2
    # it must be the split's two quadratics divided by a, identically in m.
    m, c, t_hat = _split_polynomials()
    sigma, tau, rho = sp.symbols("sigma tau rho")
    c1 = t_hat.trace()
    c2 = sum(t_hat[i, i] * t_hat[j, j] - t_hat[i, j] * t_hat[j, i]
             for i in range(4) for j in range(i + 1, 4))
    char = sigma**2 - c1 * sigma + c2 - 2
    quad_tau = c["a"] * tau**2 - c["tau_b"] * tau - c["tau_c"]
    quad_rho = c["a"] * rho**2 - c["rho_b"] * rho + c["rho_c"]
    assert sp.expand(sp.cancel(c["a"] * char.subs(sigma, tau + 2) - quad_tau)) == 0
    assert sp.expand(sp.cancel(c["a"] * char.subs(sigma, rho - 2) - quad_rho)) == 0
    # and the stop-band edges the factored constants vanish at: λ = 1 (τ = 0), λ = −1 (ρ = 0)
    assert set(sp.solve(c["tau_c"], m)) == {0, 6}
    assert set(sp.solve(c["rho_c"], m)) == {sp.Rational(4, 17), sp.Rational(2, 7)}


def test_element_split_eigenvectors_are_exact() -> None:
    # With λ = 1 + τ/2 ± w, w² = τ(τ + 4)/4 (so λ + 1/λ = τ + 2), δ = λ − 1/λ = ±2w and τ a
    # root of its quadratic, v̂ = [D, θ̂ D, V̂ D, M̂ D] solves T̂ v̂ = λ v̂ for both signs (the
    # partner P v̂ of 1/λ is the other sign), in the τ form and in the ρ = τ + 4 form.
    m, c, t_hat = _split_polynomials()
    tau, w = sp.symbols("tau w")
    field = sp.QQ.frac_field(m)
    relations = [w**2 - tau * (tau + 4) / 4, c["a"] * tau**2 - c["tau_b"] * tau - c["tau_c"]]
    rho = tau + 4
    for sign in (1, -1):
        lam, delta = 1 + tau / 2 + sign * w, 2 * sign * w
        for den, moment in (
                (c["den_tau"][0] + c["den_tau"][1] * tau, -(c["q"] * tau + c["moment_tau"]) / 2),
                (c["den_rho"][0] + c["den_rho"][1] * rho, -(c["q"] * rho - c["moment_rho"]) / 2)):
            v = sp.Matrix([den, c["theta"] * delta, delta * (c["a"] * tau - c["shear"]) / 2,
                           moment])
            residual = (t_hat * v - lam * v).applyfunc(sp.cancel)
            for entry in residual:
                numerator = sp.numer(sp.together(entry))
                _, remainder = sp.reduced(sp.expand(numerator), relations, w, tau, domain=field)
                assert remainder == 0
