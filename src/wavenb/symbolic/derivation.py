"""Symbolic derivation of the beam element and support matrices (eqs. 1–4, 28–30).

Everything numeric in :mod:`wavenb` about one beam element or one support comes from
here; :mod:`wavenb.element` only evaluates the expressions derived below.

State ordering
--------------
The state at a node is ``[y, θ, V, M]``: the displacement vector ``q = [y, θ]`` and the
internal force vector ``f = [V, M]`` (shear first, then moment), ordered so that each force
is work-conjugate to the displacement in the same position.  Eq. (1),
``Z [q_i; q_{i+1}] = [f_i; −f_{i+1}]``, then fixes the sign: ``f_i`` is the force that the
material left of node ``i`` applies to the material right of it.  For a continuous beam this
is ``V = EI y'''`` and ``M = −EI y''``.  The paper prints ``f = [m, f]`` (moment first) in
eq. (30); under our ordering the support matrix of eq. (30) has its two spring rows swapped,
which :func:`support_transfer_matrix` derives.

Dimensionless form
------------------
With ``ξ = x/l`` the Hermite shape functions give ``M = ρA l D M̂ D`` and
``K = EI(1 + jε)/l³ D K̂ D`` with ``D = diag(1, l, 1, l)``, so the impedance of eq. (2) is
``Z = EI'/l³ D (K̂ − μ M̂) D`` with ``EI' = EI(1 + jε)`` and the single frequency parameter
``μ = ω² ρA l⁴ / EI'``.  The transfer matrix of eq. (4) is then
``T = S T̂(μ) S⁻¹`` with ``S = diag(1, 1/l, EI'/l³, EI'/l²)``; ``T̂`` is a 4×4 matrix of
rational functions of one variable, cheap to derive and well scaled to evaluate.
"""

from __future__ import annotations

from functools import cache

from .._optional import needs

with needs("the symbolic derivation", "sympy", "derive"):
    import sympy as sp

__all__ = [
    "symbols",
    "hermite_shape_functions",
    "dimensionless_mass_matrix",
    "dimensionless_stiffness_matrix",
    "mass_matrix",
    "stiffness_matrix",
    "paper_mass_matrix",
    "paper_stiffness_matrix",
    "impedance_matrix",
    "transfer_matrix_from_impedance",
    "paper_transfer_matrix",
    "dimensionless_transfer_matrix",
    "element_split_quadratics",
    "element_split_eigenvectors",
    "state_scaling",
    "frequency_parameter",
    "support_transfer_matrix",
    "paper_to_package_permutation",
    "paper_support_matrix",
    "symplectic_form",
    "is_zero_matrix",
    "is_symplectic",
]

# Symbols shared by every expression of the module.
x, xi = sp.symbols("x xi", real=True)
l, EI, rhoA, omega = sp.symbols("l EI rhoA omega", positive=True)  # noqa: E741
eps = sp.Symbol("epsilon", nonnegative=True)
mu = sp.Symbol("mu")
k1, k2 = sp.symbols("k1 k2", nonnegative=True)


def symbols() -> dict[str, sp.Symbol]:
    """Return the symbols used by the derivation, by name."""
    return {
        "x": x, "xi": xi, "l": l, "EI": EI, "rhoA": rhoA, "omega": omega,
        "epsilon": eps, "mu": mu, "k1": k1, "k2": k2,
    }


@cache
def hermite_shape_functions(dimensionless: bool = False) -> sp.Matrix:
    """Hermite cubic shape functions of a beam element, column ``N`` with ``y = Nᵀ q``.

    The nodal displacements are ``q = [y_i, θ_i, y_{i+1}, θ_{i+1}]``.  Each function is
    the cubic that takes the value 1 in its own degree of freedom and 0 in the other three;
    it is found here by solving those interpolation conditions, not typed in.

    Parameters
    ----------
    dimensionless : bool
        If true, functions of ``ξ = x/l`` for the rotations scaled by ``l`` (so that all four
        are free of ``l``); otherwise functions of ``x`` on ``[0, l]``.
    """
    c = sp.symbols("c0:4")
    var, length = (xi, 1) if dimensionless else (x, l)
    cubic = sum(ci * var**i for i, ci in enumerate(c))
    slope = sp.diff(cubic, var)
    conditions = [cubic.subs(var, 0), slope.subs(var, 0),
                  cubic.subs(var, length), slope.subs(var, length)]
    functions = []
    for dof in range(4):
        targets = [1 if i == dof else 0 for i in range(4)]
        sol = sp.solve([cond - t for cond, t in zip(conditions, targets, strict=True)], c)
        functions.append(sp.expand(cubic.subs(sol)))
    return sp.Matrix(functions)


def integrate_polynomial(integrand: sp.Matrix, var: sp.Symbol, lower: sp.Expr, upper: sp.Expr
                         ) -> sp.Matrix:
    """Exact integral of a matrix of polynomials in ``var`` (the shape-function products).

    Equivalent to ``sympy.integrate`` entry by entry, but through ``Poly`` antiderivatives,
    which is about a hundred times faster for these integrands.
    """
    def entry(expr: sp.Expr) -> sp.Expr:
        antiderivative = sp.Poly(sp.expand(expr), var).integrate()
        return sp.expand(antiderivative.eval(upper) - antiderivative.eval(lower))

    return integrand.applyfunc(entry)


@cache
def dimensionless_mass_matrix() -> sp.Matrix:
    """``M̂ = ∫₀¹ N Nᵀ dξ`` so that ``M = ρA l D M̂ D`` (eq. 28)."""
    n = hermite_shape_functions(dimensionless=True)
    return integrate_polynomial(n * n.T, xi, 0, 1)


@cache
def dimensionless_stiffness_matrix() -> sp.Matrix:
    """``K̂ = ∫₀¹ N'' N''ᵀ dξ`` so that ``K = EI(1 + jε)/l³ D K̂ D`` (eq. 29)."""
    b = hermite_shape_functions(dimensionless=True).diff(xi, 2)
    return integrate_polynomial(b * b.T, xi, 0, 1)


@cache
def mass_matrix() -> sp.Matrix:
    """Consistent mass matrix ``M = ∫ ρA N Nᵀ dx`` of one element, eq. (28)."""
    n = hermite_shape_functions()
    return (rhoA * integrate_polynomial(n * n.T, x, 0, l)).applyfunc(sp.factor)


@cache
def stiffness_matrix() -> sp.Matrix:
    """Stiffness ``K = (1 + jε) ∫ EI N'' N''ᵀ dx`` with hysteretic damping, eq. (29)."""
    b = hermite_shape_functions().diff(x, 2)
    return ((1 + sp.I * eps) * EI * integrate_polynomial(b * b.T, x, 0, l)).applyfunc(sp.factor)


def paper_mass_matrix() -> sp.Matrix:
    """Eq. (28) exactly as printed, for comparison only (never used numerically)."""
    return (rhoA * l / 420) * sp.Matrix([
        [156, 22 * l, 54, -13 * l],
        [22 * l, 4 * l**2, 13 * l, -3 * l**2],
        [54, 13 * l, 156, -22 * l],
        [-13 * l, -3 * l**2, -22 * l, 4 * l**2],
    ])


def paper_stiffness_matrix() -> sp.Matrix:
    """Eq. (29) exactly as printed, for comparison only (never used numerically)."""
    return (2 * EI * (1 + sp.I * eps) / l**3) * sp.Matrix([
        [6, 3 * l, -6, 3 * l],
        [3 * l, 2 * l**2, -3 * l, l**2],
        [-6, -3 * l, 6, -3 * l],
        [3 * l, l**2, -3 * l, 2 * l**2],
    ])


@cache
def impedance_matrix() -> sp.Matrix:
    """Impedance ``Z = −ω² M + jω C + K`` of eq. (2), with ``C = 0`` (hysteretic damping)."""
    return -omega**2 * mass_matrix() + stiffness_matrix()


def transfer_matrix_from_impedance(z: sp.Matrix) -> sp.Matrix:
    """Solve eq. (1) for the right-hand state: ``[q_{i+1}; f_{i+1}] = T [q_i; f_i]`` (eq. 3).

    Eq. (1) reads ``z11 q_i + z12 q_{i+1} = f_i`` and ``z21 q_i + z22 q_{i+1} = −f_{i+1}``.
    Collecting the unknowns ``[q_{i+1}; f_{i+1}]`` on the left gives the linear system
    ``A [q_{i+1}; f_{i+1}] = B [q_i; f_i]`` which is solved here by LU decomposition.
    """
    p = z.shape[0] // 2
    z11, z12, z21, z22 = z[:p, :p], z[:p, p:], z[p:, :p], z[p:, p:]
    zero, one = sp.zeros(p), sp.eye(p)
    a = sp.Matrix(sp.BlockMatrix([[z12, zero], [z22, one]]))
    b = sp.Matrix(sp.BlockMatrix([[-z11, one], [-z21, zero]]))
    return a.LUsolve(b)


def paper_transfer_matrix(z: sp.Matrix) -> sp.Matrix:
    """Eq. (4) as printed, built from the blocks of ``z``; for comparison only."""
    p = z.shape[0] // 2
    z11, z12, z21, z22 = z[:p, :p], z[:p, p:], z[p:, :p], z[p:, p:]
    iz12 = z12.inv()
    return sp.Matrix(sp.BlockMatrix([
        [-iz12 * z11, iz12],
        [-z21 + z22 * iz12 * z11, -z22 * iz12],
    ]))


@cache
def dimensionless_transfer_matrix() -> sp.Matrix:
    """``T̂(μ)`` from ``Ẑ = K̂ − μ M̂`` through eq. (1); ``T = S T̂ S⁻¹`` (eqs. 3–4)."""
    z_hat = dimensionless_stiffness_matrix() - mu * dimensionless_mass_matrix()
    return transfer_matrix_from_impedance(z_hat).applyfunc(sp.factor)


m_split = sp.Symbol("m")
"""``m = μ/420``, the variable of the element's closed-form split."""


@cache
def element_split_quadratics() -> dict[str, sp.Expr]:
    """The element's dispersion relation as two quadratics, in ``τ = σ − 2`` and ``ρ = σ + 2``.

    ``T̂`` is symplectic, so ``det(λI − T̂)/λ² = σ² − tr(T̂) σ + c₂ − 2`` with ``σ = λ + 1/λ``
    (eq. 8) and ``c₂`` the sum of ``T̂``'s principal ``2 × 2`` minors.  Over the common
    denominator ``a`` (in ``m = μ/420``) it reads ``a τ² − tau_b τ − tau_c`` and
    ``a ρ² − rho_b ρ + rho_c``; the constants are factored, so that where they vanish (a
    stop-band edge: ``τ = 0`` is ``λ = 1``, ``ρ = 0`` is ``λ = −1``) they are evaluated without
    cancellation.  :mod:`wavenb.waves._element_split` evaluates them as printed by the code
    generator.

    Returns
    -------
    dict
        ``a``, ``tau_b``, ``tau_c``, ``rho_b``, ``rho_c``: polynomials in :data:`m_split`.
    """
    m = m_split
    sigma, tau, rho = sp.symbols("sigma tau rho")
    t_hat = dimensionless_transfer_matrix().subs(mu, 420 * m)
    c1 = t_hat.trace()
    c2 = sum(t_hat[i, i] * t_hat[j, j] - t_hat[i, j] * t_hat[j, i]
             for i in range(4) for j in range(i + 1, 4))
    char = sigma**2 - c1 * sigma + c2 - 2
    out = {}
    for var, shift, signs in ((tau, 2, (-1, -1)), (rho, -2, (-1, 1))):
        num, den = sp.fraction(sp.cancel(sp.together(char.subs(sigma, var + shift))))
        a, b, c = sp.Poly(num, var).all_coeffs()
        scale = sp.Poly(den, m).LC() / sp.Poly(a, m).LC()   # a monic in the same sense as den
        a, b, c = (sp.expand(x * scale) for x in (a, b, c))
        name = str(var)
        out["a"] = _horner(sp.expand(a))
        out[f"{name}_b"] = _horner(sp.factor(signs[0] * b))
        out[f"{name}_c"] = _horner(sp.factor(signs[1] * c))
    return out


@cache
def element_split_eigenvectors() -> dict[str, sp.Expr]:
    """The eigenvector polynomials of the element's closed-form split, solved from ``T̂(μ)``.

    With ``λ = 1 + τ/2 ± w`` (``w² = τ(τ + 4)/4``, so ``λ + 1/λ = τ + 2``), ``δ = λ − 1/λ`` and
    ``τ`` a root of its quadratic (:func:`element_split_quadratics`), the eigenvector of ``T̂``
    is sought in the form (``y = 1`` after dividing by ``D``)

    .. math:: \\hat v = \\bigl[D,\\ θ δ,\\ δ (a τ − s)/2,\\ −(q τ + r)/2\\bigr],
              \\qquad D = d_0 + d_1 τ,

    and, near ``σ = −2``, the same with ``ρ = τ + 4``: ``D = e_0 + e_1 ρ`` and ``−(q ρ − r')/2``.
    No entry is a difference of large terms, as the adjugate's would be at low frequency.  The
    unknowns are polynomials of degree 2 in ``m = μ/420``; ``T̂ v̂ = λ v̂``, reduced modulo
    ``w²`` and the quadratic, is linear in their coefficients, and the solve is unique (the
    ``a τ`` of the third entry fixes the scale).

    Returns
    -------
    dict
        ``den_tau`` ``(d_0, d_1)``, ``den_rho`` ``(e_0, e_1)``, ``theta``, ``shear`` (``s``),
        ``q``, ``moment_tau`` (``r``), ``moment_rho`` (``r'``): polynomials in
        :data:`m_split`.
    """
    m = m_split
    tau, w = sp.symbols("tau w")
    quad = element_split_quadratics()
    a = sp.expand(quad["a"])
    t_hat = dimensionless_transfer_matrix().subs(mu, 420 * m)
    # T̂ = N / d with one polynomial d for every entry: T̂ v − λ v = 0 is N v − d λ v = 0, whose
    # entries are polynomials (no rational function to bring together at each equation)
    d = sp.lcm([sp.denom(sp.together(e)) for e in t_hat])
    n_hat = t_hat.applyfunc(lambda e: sp.cancel(e * d))
    lam, delta = 1 + tau / 2 + w, 2 * w
    relation = (a, sp.expand(quad["tau_b"]), sp.expand(quad["tau_c"]))

    def solve(names: list[str], vector) -> dict[str, sp.Expr]:
        coeffs = {n: sp.symbols(f"{n}_0:3") for n in names}
        poly = {n: sum(c * m**k for k, c in enumerate(coeffs[n])) for n in names}
        unknowns = [c for n in names for c in coeffs[n]]
        solution = _solve_reduced(n_hat, d * lam, sp.Matrix(vector(poly)), (w, tau, m),
                                  unknowns, relation)
        return {n: _horner(sp.factor(poly[n].subs(solution))) for n in names}

    first = solve(["d0", "d1", "theta", "shear", "q", "moment_tau"], lambda p: [
        p["d0"] + p["d1"] * tau, p["theta"] * delta, delta * (a * tau - p["shear"]) / 2,
        -(p["q"] * tau + p["moment_tau"]) / 2])
    rho = tau + 4
    second = solve(["e0", "e1", "moment_rho"], lambda p: [
        p["e0"] + p["e1"] * rho, first["theta"] * delta,
        delta * (a * tau - first["shear"]) / 2, -(first["q"] * rho - p["moment_rho"]) / 2])
    return {"den_tau": (first["d0"], first["d1"]), "den_rho": (second["e0"], second["e1"]),
            "theta": first["theta"], "shear": first["shear"], "q": first["q"],
            "moment_tau": first["moment_tau"], "moment_rho": second["moment_rho"]}


def _solve_reduced(n_hat: sp.Matrix, d_lam: sp.Expr, v: sp.Matrix, variables: tuple,
                   unknowns: list, relation: tuple) -> dict:
    """The unique ``unknowns`` for which ``N v − (d λ) v`` vanishes modulo ``w² = τ(τ + 4)/4``
    and ``a τ² − b τ − c = 0`` (``relation = (a, b, c)``, polynomials in ``m``), identically in
    ``m``; ``v`` is linear in ``unknowns``.

    The arithmetic runs in the sparse polynomial ring ``ℚ[w, τ, m, unknowns]``: ``w²`` is
    replaced by ``τ(τ + 4)/4`` and the degree in ``τ`` lowered by pseudo-division (each step
    multiplies by ``a``, which is not zero, so the equations keep their solutions), and each
    coefficient of ``w^i τ^j m^k`` that is left gives one linear equation, solved exactly by
    row reduction over ℚ.

    Raises
    ------
    ValueError
        If the equations do not fix every unknown, or contradict each other.
    """
    from sympy.polys.domains import QQ
    from sympy.polys.matrices import DomainMatrix
    from sympy.polys.rings import ring

    w, tau, m = variables
    R, w_, _, _, *_ = ring([w, tau, m, *unknowns], QQ)
    w_squared = R.from_expr(tau * (tau + 4) / 4)
    ra, rb, rc = (R.from_expr(x) for x in relation)
    vec = [R.from_expr(sp.expand(e)) for e in v]
    dl = R.from_expr(sp.expand(d_lam))
    rows: dict[tuple, list] = {}
    for i in range(n_hat.rows):
        e = sum((R.from_expr(n_hat[i, j]) * vec[j] for j in range(n_hat.cols)), R.zero)
        e -= dl * vec[i]
        by_tau: dict[int, object] = {}  # e = Σ_j by_tau[j] τ^j after w² → τ(τ + 4)/4
        for monom, c in e.terms():
            term = R({(0,) + monom[1:]: c}) * w_ ** (monom[0] % 2) * w_squared ** (monom[0] // 2)
            for sub, cs in term.terms():
                part = R({sub[:1] + (0,) + sub[2:]: cs})
                by_tau[sub[1]] = by_tau.get(sub[1], R.zero) + part
        by_tau = {j: p for j, p in by_tau.items() if p}
        while by_tau and max(by_tau) >= 2:  # a·e − lead τ^(k−2) (a τ² − b τ − c)
            k = max(by_tau)
            lead = by_tau.pop(k)
            by_tau = {j: ra * p for j, p in by_tau.items()}
            by_tau[k - 1] = by_tau.get(k - 1, R.zero) + lead * rb
            by_tau[k - 2] = by_tau.get(k - 2, R.zero) + lead * rc
            by_tau = {j: p for j, p in by_tau.items() if p}
        for j, p in by_tau.items():
            for monom, c in p.terms():
                u = monom[3:]
                col = u.index(1) if any(u) else len(unknowns)
                rows.setdefault((i, j, monom[:3]), [QQ(0)] * (len(unknowns) + 1))[col] += c
    reduced, pivots = DomainMatrix(list(rows.values()), (len(rows), len(unknowns) + 1),
                                   QQ).rref()
    if tuple(pivots) != tuple(range(len(unknowns))):
        raise ValueError(f"the eigenvector equations do not fix {unknowns} uniquely "
                         f"(pivots {tuple(pivots)})")
    return {u: -QQ.to_sympy(reduced[k, len(unknowns)].element) for k, u in enumerate(unknowns)}


def _horner(expr: sp.Expr) -> sp.Expr:
    """Each polynomial factor of ``expr`` in Horner form (fewest roundings when printed)."""
    if isinstance(expr, sp.Mul):
        return sp.Mul(*(_horner(f) for f in expr.args), evaluate=False)
    if isinstance(expr, sp.Pow):
        return sp.Pow(_horner(expr.base), expr.exp, evaluate=False)
    return sp.horner(expr) if expr.free_symbols else expr


def state_scaling() -> sp.Matrix:
    """``S = diag(1, 1/l, EI'/l³, EI'/l²)`` mapping the dimensionless state to ``[y, θ, V, M]``."""
    ei = EI * (1 + sp.I * eps)
    return sp.diag(1, 1 / l, ei / l**3, ei / l**2)


def frequency_parameter() -> sp.Expr:
    """``μ = ω² ρA l⁴ / (EI (1 + jε))``, the only frequency dependence of ``T̂``."""
    return omega**2 * rhoA * l**4 / (EI * (1 + sp.I * eps))


@cache
def support_transfer_matrix() -> sp.Matrix:
    """Transfer matrix across an elastic support, derived from the equilibrium of the node.

    The node carries a deflection spring ``k1`` and a rotational spring ``k2``.  Let ``f⁻``
    be the internal force just left of the node and ``f⁺`` just right of it.  The node
    receives ``+f⁻`` from the left material, ``−f⁺`` from the right material and the spring
    reactions ``−k1 y`` and ``−k2 θ``; its equilibrium fixes ``f⁺``.  The displacements are
    continuous.  In the ordering ``[y, θ, V, M]`` the result is eq. (30) with its two spring
    rows exchanged (the paper orders ``f = [m, f]``).
    """
    y, th, v_left, m_left, v_right, m_right = sp.symbols("y theta V_l M_l V_r M_r")
    equilibrium = [v_left - v_right - k1 * y, m_left - m_right - k2 * th]
    sol = sp.solve(equilibrium, [v_right, m_right], dict=True)[0]
    state_in = [y, th, v_left, m_left]
    state_out = [y, th, sol[v_right], sol[m_right]]
    return sp.Matrix([[sp.diff(out, var) for var in state_in] for out in state_out])


def paper_support_matrix() -> sp.Matrix:
    """Eq. (30) as printed, in the paper's ordering ``[y, θ, m, f]``; for comparison only."""
    return sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, -k2, 1, 0], [-k1, 0, 0, 1]])


def paper_to_package_permutation() -> sp.Matrix:
    """Permutation ``P`` with ``[y, θ, V, M] = P [y, θ, m, f]``."""
    return sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 1], [0, 0, 1, 0]])


def symplectic_form(p: int = 2) -> sp.Matrix:
    """``𝒥 = [[0, I], [−I, 0]]`` for the state ``[q; f]`` with ``p`` displacements."""
    return sp.Matrix(sp.BlockMatrix([[sp.zeros(p), sp.eye(p)], [-sp.eye(p), sp.zeros(p)]]))


def is_zero_matrix(m: sp.Matrix) -> bool:
    """Whether every entry of ``m`` is exactly zero.

    First in sympy's polynomial domains (``DomainMatrix``), tens of times faster than
    cancelling each sympy expression.  Those domains take every atom that is not a rational
    function of the symbols (``I``, a root) as one more independent symbol, so they can miss
    a zero (``I·I + 1``) but never find one that is not there; where they see no zero, every
    entry is cancelled and expanded.
    """
    from sympy.polys.matrices import DomainMatrix

    if DomainMatrix.from_Matrix(m).is_zero_matrix:
        return True
    return m.applyfunc(lambda e: sp.expand(sp.cancel(e))) == sp.zeros(*m.shape)


def is_symplectic(t: sp.Matrix) -> bool:
    """Check ``Tᵀ 𝒥 T = 𝒥`` symbolically (exactly, as :func:`is_zero_matrix` decides).

    The product is formed in sympy's polynomial domains first; where it is not zero there,
    it is formed again in sympy expressions, which know ``I² = −1``.
    """
    from sympy.polys.matrices import DomainMatrix

    j = symplectic_form(t.shape[0] // 2)
    dt, dj = DomainMatrix.from_Matrix(t).unify(DomainMatrix.from_Matrix(j))
    if (dt.transpose() * dj * dt - dj).is_zero_matrix:
        return True
    return is_zero_matrix(t.T * j * t - j)
