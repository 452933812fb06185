"""Symbolic derivation of a planar frame element: axial rod + Euler–Bernoulli bending.

A second structure in which more than one wave type matters (beyond the paper's beam).  The
element has 3 DOFs per node, ``[u, w, θ]`` in its local axes (``u`` along the element,
``w`` across it, ``θ`` the rotation), 6 in all:

- axial: linear shape functions ``N_a = [1 − ξ, ξ]``, ``K_a = EA ∫ N_a' N_a'ᵀ dx``,
  ``M_a = ρA ∫ N_a N_aᵀ dx``;
- bending: the Hermite cubics of :mod:`wavenb.symbolic.derivation` (eqs. 28–29);
- hysteretic damping ``(1 + jε)`` on both stiffnesses.

For an element inclined at angle ``φ`` the global DOFs ``[X, Y, θ]`` follow from
``u = c X + s Y``, ``w = −s X + c Y`` (``c = cos φ``, ``s = sin φ``): ``K_g = Rᵀ K R``,
``M_g = Rᵀ M R``.  Inclined elements couple the axial and bending waves.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from . import derivation as d

__all__ = ["EA", "c", "s", "axial_shape_functions", "local_stiffness_matrix",
           "local_mass_matrix", "rotation_matrix", "global_stiffness_matrix",
           "global_mass_matrix"]

EA = sp.Symbol("EA", positive=True)
c, s = sp.symbols("c s", real=True)

_BEND = [1, 2, 4, 5]   # positions of [w1, θ1, w2, θ2] in [u1, w1, θ1, u2, w2, θ2]
_AXIAL = [0, 3]


def axial_shape_functions() -> sp.Matrix:
    """Linear shape functions ``[1 − x/l, x/l]`` of the rod part."""
    return sp.Matrix([1 - d.x / d.l, d.x / d.l])


@cache
def local_stiffness_matrix() -> sp.Matrix:
    """Stiffness of one frame element in local axes, ``(1 + jε)`` included, 6 × 6."""
    b = axial_shape_functions().diff(d.x)
    ka = ((1 + sp.I * d.eps) * EA * d.integrate_polynomial(b * b.T, d.x, 0, d.l)
          ).applyfunc(sp.factor)
    k = sp.zeros(6, 6)
    kb = d.stiffness_matrix()
    for i, gi in enumerate(_BEND):
        for j, gj in enumerate(_BEND):
            k[gi, gj] = kb[i, j]
    for i, gi in enumerate(_AXIAL):
        for j, gj in enumerate(_AXIAL):
            k[gi, gj] = ka[i, j]
    return k


@cache
def local_mass_matrix() -> sp.Matrix:
    """Consistent mass of one frame element in local axes, 6 × 6."""
    n = axial_shape_functions()
    ma = (d.rhoA * d.integrate_polynomial(n * n.T, d.x, 0, d.l)).applyfunc(sp.factor)
    m = sp.zeros(6, 6)
    mb = d.mass_matrix()
    for i, gi in enumerate(_BEND):
        for j, gj in enumerate(_BEND):
            m[gi, gj] = mb[i, j]
    for i, gi in enumerate(_AXIAL):
        for j, gj in enumerate(_AXIAL):
            m[gi, gj] = ma[i, j]
    return m


def rotation_matrix() -> sp.Matrix:
    """``R`` with ``[u, w, θ]_local = R [X, Y, θ]_global`` at both nodes, 6 × 6."""
    r = sp.Matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    return sp.diag(r, r)


@cache
def global_stiffness_matrix() -> sp.Matrix:
    """``Rᵀ K R``: the element stiffness in global axes (``c² + s² = 1`` not used)."""
    r = rotation_matrix()
    return (r.T * local_stiffness_matrix() * r).applyfunc(sp.expand)


@cache
def global_mass_matrix() -> sp.Matrix:
    """``Rᵀ M R``: the element mass in global axes."""
    r = rotation_matrix()
    return (r.T * local_mass_matrix() * r).applyfunc(sp.expand)
