"""Closed-form numeric element, support and shape functions (GENERATED — do not edit).

Written by :mod:`wavenb.symbolic.codegen` from the sympy derivation in
:mod:`wavenb.symbolic.derivation`; regenerate with ``make generate``.  A test checks that this
file is byte-identical to a fresh generation.  Every function is batched: its arguments are
NumPy arrays (or scalars) that broadcast together, and a matrix result has shape
``(*broadcast_shape, rows, cols)``.

State ordering ``[y, θ, V, M]``; dimensionless forms as described in
:mod:`wavenb.symbolic.derivation` (``M = ρA l D M̂ D``, ``K = EI(1 + jε)/l³ D K̂ D``,
``T = S T̂(μ) S⁻¹``).
"""

import numpy as np

__all__ = [
    "dimensionless_mass_matrix",
    "dimensionless_stiffness_matrix",
    "mass_matrix",
    "stiffness_matrix",
    "dimensionless_transfer_entries",
    "element_split_quadratics",
    "element_split_eigenvectors",
    "support_transfer_matrix",
    "transfer_from_impedance",
    "shape_functions",
    "frame_stiffness_matrix",
    "frame_mass_matrix",
]


def dimensionless_mass_matrix():
    """``M̂ = ∫₀¹ N Nᵀ dξ`` (eq. 28 without ``ρA l`` and ``D``), (4, 4)."""
    out = np.zeros(() + (4, 4), dtype=float)
    out[..., 0, 0] = 13/35
    out[..., 0, 1] = 11/210
    out[..., 0, 2] = 9/70
    out[..., 0, 3] = -13/420
    out[..., 1, 0] = 11/210
    out[..., 1, 1] = 1/105
    out[..., 1, 2] = 13/420
    out[..., 1, 3] = -1/140
    out[..., 2, 0] = 9/70
    out[..., 2, 1] = 13/420
    out[..., 2, 2] = 13/35
    out[..., 2, 3] = -11/210
    out[..., 3, 0] = -13/420
    out[..., 3, 1] = -1/140
    out[..., 3, 2] = -11/210
    out[..., 3, 3] = 1/105
    return out


def dimensionless_stiffness_matrix():
    """``K̂ = ∫₀¹ N'' N''ᵀ dξ`` (eq. 29 without ``EI'/l³`` and ``D``), (4, 4)."""
    out = np.zeros(() + (4, 4), dtype=float)
    out[..., 0, 0] = 12
    out[..., 0, 1] = 6
    out[..., 0, 2] = -12
    out[..., 0, 3] = 6
    out[..., 1, 0] = 6
    out[..., 1, 1] = 4
    out[..., 1, 2] = -6
    out[..., 1, 3] = 2
    out[..., 2, 0] = -12
    out[..., 2, 1] = -6
    out[..., 2, 2] = 12
    out[..., 2, 3] = -6
    out[..., 3, 0] = 6
    out[..., 3, 1] = 2
    out[..., 3, 2] = -6
    out[..., 3, 3] = 4
    return out


def mass_matrix(l, rhoA):
    """Consistent mass matrix of one element, eq. (28), (..., 4, 4)."""
    l = np.asarray(l)
    rhoA = np.asarray(rhoA)
    out = np.zeros(np.broadcast_shapes(np.shape(l), np.shape(rhoA)) + (4, 4), dtype=float)
    _x0 = l*rhoA
    _x1 = (13/35)*_x0
    _x2 = l**2*rhoA
    _x3 = (11/210)*_x2
    _x4 = (9/70)*_x0
    _x5 = (13/420)*_x2
    _x6 = -_x5
    _x7 = l**3*rhoA
    _x8 = (1/105)*_x7
    _x9 = -1/140*_x7
    _x10 = -_x3
    out[..., 0, 0] = _x1
    out[..., 0, 1] = _x3
    out[..., 0, 2] = _x4
    out[..., 0, 3] = _x6
    out[..., 1, 0] = _x3
    out[..., 1, 1] = _x8
    out[..., 1, 2] = _x5
    out[..., 1, 3] = _x9
    out[..., 2, 0] = _x4
    out[..., 2, 1] = _x5
    out[..., 2, 2] = _x1
    out[..., 2, 3] = _x10
    out[..., 3, 0] = _x6
    out[..., 3, 1] = _x9
    out[..., 3, 2] = _x10
    out[..., 3, 3] = _x8
    return out


def stiffness_matrix(l, EI, epsilon):
    """Hysteretic stiffness ``K (1 + jε)`` of one element, eq. (29), (..., 4, 4)."""
    l = np.asarray(l)
    EI = np.asarray(EI)
    epsilon = np.asarray(epsilon)
    out = np.zeros(np.broadcast_shapes(np.shape(l), np.shape(EI), np.shape(epsilon)) + (4, 4), dtype=complex)
    _x0 = 1j*EI*(epsilon - 1j)
    _x1 = 12*_x0/l**3
    _x2 = 6*_x0/l**2
    _x3 = -_x1
    _x4 = _x0/l
    _x5 = 4*_x4
    _x6 = -_x2
    _x7 = 2*_x4
    out[..., 0, 0] = _x1
    out[..., 0, 1] = _x2
    out[..., 0, 2] = _x3
    out[..., 0, 3] = _x2
    out[..., 1, 0] = _x2
    out[..., 1, 1] = _x5
    out[..., 1, 2] = _x6
    out[..., 1, 3] = _x7
    out[..., 2, 0] = _x3
    out[..., 2, 1] = _x6
    out[..., 2, 2] = _x1
    out[..., 2, 3] = _x6
    out[..., 3, 0] = _x2
    out[..., 3, 1] = _x7
    out[..., 3, 2] = _x6
    out[..., 3, 3] = _x5
    return out


def dimensionless_transfer_entries(mu):
    """``T̂(μ)`` as rows of entries: ``out[i][j]`` of the shape of ``μ`` (eqs. 3–4)."""
    mu = np.asarray(mu)
    _x0 = mu**2
    _x1 = (_x0 + 720*mu + 302400)**(-1.0)
    _x2 = 2*_x1
    _x3 = _x2*(13*_x0 + 6660*mu + 151200)
    _x4 = _x2*(_x0 + 1620*mu + 151200)
    _x5 = 60*_x1*(13*mu + 2520)
    _x6 = _x1*mu
    _x7 = 120*_x6*(mu + 420)
    _x8 = 10*_x1*(_x0 + 1332*mu + 30240)
    _x9 = (1/4)*_x6*(_x0 + 2280*mu + 604800)
    return [
        [_x3, _x4, 180*_x1*(mu + 280), -_x5],
        [_x7, _x8, _x5, -1080*_x1*(3*mu + 280)],
        [(1/2)*_x6*(7*_x0 + 5640*mu + 604800), _x9, _x3, -_x7],
        [-_x9, -1/60*_x6*(_x0 + 4680*mu + 3024000), -_x4, _x8],
    ]


def element_split_quadratics(m):
    """``(a, tau_b, tau_c, rho_b, rho_c)`` of the element's dispersion relation ``a τ² − tau_b τ − tau_c = 0 = a ρ² − rho_b ρ + rho_c`` in ``m = μ/420`` (:func:`wavenb.symbolic.derivation.element_split_quadratics`)."""
    return (
        m*(7*m + 12) + 12,  # a
        28*m*(17*m + 30),  # tau_b
        -840*m*(m - 6),  # tau_c
        4*(m*(133*m + 234) + 24),  # rho_b
        24*(7*m - 2)*(17*m - 4),  # rho_c
    )


def element_split_eigenvectors(m):
    """``(d0, d1, e0, e1, theta, shear, q, moment_tau, moment_rho)`` of the split's eigenvectors in ``m = μ/420`` (:func:`wavenb.symbolic.derivation.element_split_eigenvectors`)."""
    return (
        -2*(m - 6),  # den_tau[0]
        3*m + 2,  # den_tau[1]
        -2*(7*m - 2),  # den_rho[0]
        3*m + 2,  # den_rho[1]
        13*m + 6,  # theta
        42*m*(3*m + 10),  # shear
        4*(m*(7*m + 27) + 6),  # q
        -140*m*(m - 6),  # moment_tau
        12*(3*m - 4)*(7*m - 2),  # moment_rho
    )


def support_transfer_matrix(k1, k2):
    """Transfer matrix across an elastic support, eq. (30) in the ordering ``[y, θ, V, M]``, (..., 4, 4)."""
    k1 = np.asarray(k1)
    k2 = np.asarray(k2)
    out = np.zeros(np.broadcast_shapes(np.shape(k1), np.shape(k2)) + (4, 4), dtype=float)
    out[..., 0, 0] = 1
    out[..., 1, 1] = 1
    out[..., 2, 0] = -k1
    out[..., 2, 2] = 1
    out[..., 3, 1] = -k2
    out[..., 3, 3] = 1
    return out


def transfer_from_impedance(z00, z01, z02, z03, z11, z12, z13, z22, z23, z33):
    """``T`` of eq. (3) from a symmetric 4×4 impedance ``Z`` (eq. 1), given by its upper triangle ``z00, z01, …, z33``, (..., 4, 4)."""
    z00 = np.asarray(z00)
    z01 = np.asarray(z01)
    z02 = np.asarray(z02)
    z03 = np.asarray(z03)
    z11 = np.asarray(z11)
    z12 = np.asarray(z12)
    z13 = np.asarray(z13)
    z22 = np.asarray(z22)
    z23 = np.asarray(z23)
    z33 = np.asarray(z33)
    out = np.zeros(np.broadcast_shapes(np.shape(z00), np.shape(z01), np.shape(z02), np.shape(z03), np.shape(z11), np.shape(z12), np.shape(z13), np.shape(z22), np.shape(z23), np.shape(z33)) + (4, 4), dtype=complex)
    _x0 = z02**(-1.0)
    _x1 = _x0*z12
    _x2 = _x1*z03
    _x3 = (-_x2 + z13)**(-1.0)
    _x4 = _x3*(_x1*z00 - z01)
    _x5 = _x3*(_x1*z01 - z11)
    _x6 = _x0*z22
    _x7 = -_x6*z03 + z23
    _x8 = _x3*_x7
    _x9 = _x0*z23
    _x10 = -_x9*z03 + z33
    _x11 = _x10*_x3
    out[..., 0, 0] = _x0*(-_x4*z03 - z00)
    out[..., 0, 1] = _x0*(-_x5*z03 - z01)
    out[..., 0, 2] = _x0*(_x2*_x3 + 1)
    out[..., 0, 3] = -_x0*_x3*z03
    out[..., 1, 0] = _x4
    out[..., 1, 1] = _x5
    out[..., 1, 2] = -_x1*_x3
    out[..., 1, 3] = _x3
    out[..., 2, 0] = _x0*z00*z22 - _x4*_x7 - z02
    out[..., 2, 1] = _x0*z01*z22 - _x5*_x7 - z12
    out[..., 2, 2] = _x1*_x8 - _x6
    out[..., 2, 3] = -_x8
    out[..., 3, 0] = _x0*z00*z23 - _x10*_x4 - z03
    out[..., 3, 1] = _x0*z01*z23 - _x10*_x5 - z13
    out[..., 3, 2] = _x1*_x11 - _x9
    out[..., 3, 3] = -_x11
    return out


def shape_functions(xi):
    """Dimensionless Hermite shape functions at ``ξ = x/l``, shape ``(4, *xi.shape)`` (rotations scaled by ``l``)."""
    xi = np.asarray(xi, dtype=float)
    out = np.zeros((4,) + xi.shape)
    out[0] = 2*xi**3 - 3*xi**2 + 1
    out[1] = xi**3 - 2*xi**2 + xi
    out[2] = -2*xi**3 + 3*xi**2
    out[3] = xi**3 - xi**2
    return out


def frame_stiffness_matrix(l, EA, EI, epsilon, c, s):
    """Stiffness of a planar frame element (rod + bending, ``(1 + jε)``) in global axes ``[X, Y, θ]`` per node, direction cosines ``c, s``, (..., 6, 6)."""
    l = np.asarray(l)
    EA = np.asarray(EA)
    EI = np.asarray(EI)
    epsilon = np.asarray(epsilon)
    c = np.asarray(c)
    s = np.asarray(s)
    out = np.zeros(np.broadcast_shapes(np.shape(l), np.shape(EA), np.shape(EI), np.shape(epsilon), np.shape(c), np.shape(s)) + (6, 6), dtype=complex)
    _x0 = c**2
    _x1 = l**(-1.0)
    _x2 = EA*_x1
    _x3 = _x0*_x2
    _x4 = s**2
    _x5 = 12*EI/l**3
    _x6 = _x4*_x5
    _x7 = 1j*epsilon
    _x8 = _x3*_x7 + _x3 + _x6*_x7 + _x6
    _x9 = c*s
    _x10 = _x2*_x9
    _x11 = _x5*_x9
    _x12 = _x10*_x7 + _x10 - _x11*_x7 - _x11
    _x13 = 6*EI/l**2
    _x14 = _x13*s
    _x15 = _x14*_x7 + _x14
    _x16 = -_x15
    _x17 = -_x8
    _x18 = -_x12
    _x19 = _x2*_x4
    _x20 = _x0*_x5
    _x21 = _x19*_x7 + _x19 + _x20*_x7 + _x20
    _x22 = _x13*c
    _x23 = _x22*_x7 + _x22
    _x24 = -_x21
    _x25 = EI*_x1
    _x26 = 4*_x25
    _x27 = _x26*_x7 + _x26
    _x28 = -_x23
    _x29 = 2*_x25
    _x30 = _x29*_x7 + _x29
    out[..., 0, 0] = _x8
    out[..., 0, 1] = _x12
    out[..., 0, 2] = _x16
    out[..., 0, 3] = _x17
    out[..., 0, 4] = _x18
    out[..., 0, 5] = _x16
    out[..., 1, 0] = _x12
    out[..., 1, 1] = _x21
    out[..., 1, 2] = _x23
    out[..., 1, 3] = _x18
    out[..., 1, 4] = _x24
    out[..., 1, 5] = _x23
    out[..., 2, 0] = _x16
    out[..., 2, 1] = _x23
    out[..., 2, 2] = _x27
    out[..., 2, 3] = _x15
    out[..., 2, 4] = _x28
    out[..., 2, 5] = _x30
    out[..., 3, 0] = _x17
    out[..., 3, 1] = _x18
    out[..., 3, 2] = _x15
    out[..., 3, 3] = _x8
    out[..., 3, 4] = _x12
    out[..., 3, 5] = _x15
    out[..., 4, 0] = _x18
    out[..., 4, 1] = _x24
    out[..., 4, 2] = _x28
    out[..., 4, 3] = _x12
    out[..., 4, 4] = _x21
    out[..., 4, 5] = _x28
    out[..., 5, 0] = _x16
    out[..., 5, 1] = _x23
    out[..., 5, 2] = _x30
    out[..., 5, 3] = _x15
    out[..., 5, 4] = _x28
    out[..., 5, 5] = _x27
    return out


def frame_mass_matrix(l, rhoA, c, s):
    """Consistent mass of a planar frame element in global axes, (..., 6, 6)."""
    l = np.asarray(l)
    rhoA = np.asarray(rhoA)
    c = np.asarray(c)
    s = np.asarray(s)
    out = np.zeros(np.broadcast_shapes(np.shape(l), np.shape(rhoA), np.shape(c), np.shape(s)) + (6, 6), dtype=float)
    _x0 = l*rhoA
    _x1 = _x0*c**2
    _x2 = _x0*s**2
    _x3 = (1/3)*_x1 + (13/35)*_x2
    _x4 = (4/105)*_x0*c*s
    _x5 = -_x4
    _x6 = l**2*rhoA
    _x7 = _x6*s
    _x8 = (11/210)*_x7
    _x9 = -_x8
    _x10 = (1/6)*_x1 + (9/70)*_x2
    _x11 = (13/420)*_x7
    _x12 = (13/35)*_x1 + (1/3)*_x2
    _x13 = _x6*c
    _x14 = (11/210)*_x13
    _x15 = (9/70)*_x1 + (1/6)*_x2
    _x16 = (13/420)*_x13
    _x17 = -_x16
    _x18 = l**3*rhoA
    _x19 = (1/105)*_x18
    _x20 = -_x11
    _x21 = -1/140*_x18
    _x22 = -_x14
    out[..., 0, 0] = _x3
    out[..., 0, 1] = _x5
    out[..., 0, 2] = _x9
    out[..., 0, 3] = _x10
    out[..., 0, 4] = _x4
    out[..., 0, 5] = _x11
    out[..., 1, 0] = _x5
    out[..., 1, 1] = _x12
    out[..., 1, 2] = _x14
    out[..., 1, 3] = _x4
    out[..., 1, 4] = _x15
    out[..., 1, 5] = _x17
    out[..., 2, 0] = _x9
    out[..., 2, 1] = _x14
    out[..., 2, 2] = _x19
    out[..., 2, 3] = _x20
    out[..., 2, 4] = _x16
    out[..., 2, 5] = _x21
    out[..., 3, 0] = _x10
    out[..., 3, 1] = _x4
    out[..., 3, 2] = _x20
    out[..., 3, 3] = _x3
    out[..., 3, 4] = _x5
    out[..., 3, 5] = _x8
    out[..., 4, 0] = _x4
    out[..., 4, 1] = _x15
    out[..., 4, 2] = _x16
    out[..., 4, 3] = _x5
    out[..., 4, 4] = _x12
    out[..., 4, 5] = _x22
    out[..., 5, 0] = _x11
    out[..., 5, 1] = _x17
    out[..., 5, 2] = _x21
    out[..., 5, 3] = _x8
    out[..., 5, 4] = _x22
    out[..., 5, 5] = _x19
    return out
