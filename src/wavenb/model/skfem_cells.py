"""FE cells of real size from scikit-fem: a solid bar slice and a water-filled pipe slice.

The meshes, elements, quadrature and assembly are scikit-fem's; the project writes only
the weak forms the library lacks (the axisymmetric ones).  Each builder returns an
:class:`~wavenb.model.faces.ExportCell` whose faces are found from the library's DOF
coordinates by :func:`~wavenb.model.faces.cell_from_export`.

Convention: time dependence ``e^{jωt}``; the cell's dynamic stiffness is
``D(ω) = K + jωC − ω²M`` acting on the DOF vector, and a loss factor ``η`` enters as
``K(1 + jη)``.  A wave ``e^{j(ωt − kx)}`` has ``λ = e^{−jkL}`` over one cell of length ``L``.

scikit-fem is imported when a builder is called; without it the call raises
``ImportError`` (``pip install wavenb[fe]``).
"""

from __future__ import annotations

import math

import numpy as np

from .._optional import needs
from .faces import ExportCell, cell_from_export

__all__ = ["solid_bar_cell", "water_pipe_cell"]


def _skfem():
    with needs("a scikit-fem cell", "scikit-fem", "fe"):
        import skfem
    return skfem


def _positive(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return float(value)


def _count(name: str, value: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name} must be a positive integer (elements), got {value!r}")
    return int(value)


def _material(E: float, nu: float, rho: float, eta: float) -> tuple[float, float, float, float]:
    E = _positive("E", E)
    rho = _positive("rho", rho)
    if isinstance(nu, bool) or not (isinstance(nu, (int, float, np.floating))
                                    and -1.0 < nu < 0.5):
        raise ValueError(f"nu must be a number in (-1, 0.5), got {nu!r}")
    if isinstance(eta, bool) or not (isinstance(eta, (int, float, np.floating))
                                     and math.isfinite(eta) and eta >= 0):
        raise ValueError(f"eta must be a finite number ≥ 0 (a loss factor), got {eta!r}")
    return E, float(nu), rho, float(eta)


def _components(basis, names: tuple[str, ...]) -> np.ndarray:
    """The field name of each DOF of a vector basis, from the library's component split."""
    fields = np.empty(basis.N, dtype=f"<U{max(map(len, names))}")
    for name, dofs in zip(names, basis.split_indices(), strict=True):
        fields[dofs] = name
    return fields


def solid_bar_cell(width: float, height: float, length: float, nx: int, ny: int, E: float,
                   nu: float, rho: float, eta: float = 0.0) -> ExportCell:
    """A slice of a solid rectangular bar: trilinear hexahedra, one element along the axis.

    The mesh is ``skfem.MeshHex`` over ``[0, length] × [0, width] × [0, height]`` with
    ``nx × ny`` elements over the cross-section; the element is
    ``ElementVector(ElementHex1())`` and the forms are scikit-fem's
    ``skfem.models.elasticity.linear_elasticity`` (isotropic, Lamé parameters from
    ``lame_parameters``) and ``skfem.models.poisson.mass`` (scaled by ``rho``, one block per
    displacement component).  The axis is ``x`` (coordinate 0).

    Parameters
    ----------
    width, height : float
        Cross-section sides along ``y`` and ``z`` (m).
    length : float
        Cell length along ``x`` (m).
    nx, ny : int
        Elements along ``y`` and ``z``.
    E, nu, rho : float
        Young's modulus (Pa), Poisson's ratio, density (kg/m³).
    eta : float, optional
        Loss factor: ``K(1 + jη)``.  Default 0 (``K`` is still returned complex).

    Returns
    -------
    ExportCell
        ``K`` (complex), ``M``, ``left``, ``right`` (``3 (nx+1)(ny+1)`` DOFs each, fields
        ``'u'``, ``'v'``, ``'w'`` for the ``x``, ``y``, ``z`` displacements), ``length``.

    Raises
    ------
    ImportError
        If scikit-fem is not installed.
    ValueError
        If a dimension or material constant is not positive (or ``nu`` not in (-1, 0.5)).

    Examples
    --------
    >>> import numpy as np
    >>> cell = solid_bar_cell(0.05, 0.05, 0.01, 5, 5, E=2.1e11, nu=0.3, rho=7850.0)
    >>> cell.K.shape, cell.left.size, sorted(set(cell.fields.tolist()))
    ((216, 216), 108, ['u', 'v', 'w'])
    >>> bool(np.isclose(cell.M.sum() / 3, 7850.0 * 0.05 * 0.05 * 0.01, rtol=1e-12))
    True
    """
    width, height, length = (_positive(n, v) for n, v in
                             (("width", width), ("height", height), ("length", length)))
    nx, ny = _count("nx", nx), _count("ny", ny)
    E, nu, rho, eta = _material(E, nu, rho, eta)
    skfem = _skfem()
    from skfem.models.elasticity import lame_parameters, linear_elasticity
    from skfem.models.poisson import mass

    mesh = skfem.MeshHex.init_tensor(np.array([0.0, length]), np.linspace(0.0, width, nx + 1),
                                     np.linspace(0.0, height, ny + 1))
    vector = skfem.Basis(mesh, skfem.ElementVector(skfem.ElementHex1()))
    scalar = skfem.Basis(mesh, skfem.ElementHex1())
    K = skfem.asm(linear_elasticity(*lame_parameters(E, nu)), vector).toarray()
    m = rho * skfem.asm(mass, scalar).toarray()
    M = np.zeros_like(K)
    for dofs in vector.split_indices():  # the component's DOFs, in scalar node order
        M[np.ix_(dofs, dofs)] = m
    fields = _components(vector, ("u", "v", "w"))
    return cell_from_export(K * (1.0 + 1j * eta), M, vector.doflocs, fields, axis=0)


def water_pipe_cell(inner_radius: float, outer_radius: float, length: float, n_fluid: int,
                    n_wall: int, E: float, nu: float, rho: float, bulk_modulus: float,
                    fluid_density: float, eta: float = 0.0) -> ExportCell:
    """A slice of a fluid-filled elastic pipe, axisymmetric, in u–p form.

    The ``(z, r)`` half-section is one ``skfem.MeshQuad`` with one element along the axis
    ``z`` (coordinate 0) and ``n_fluid`` (fluid, ``0 ≤ r ≤ a``) plus ``n_wall`` (wall,
    ``a ≤ r ≤ b``) elements across.  Fluid: pressure ``p`` on 9-node Lagrange quadrilaterals
    (``ElementQuad2``); wall: displacements ``u_z``, ``u_r`` on 8-node serendipity ones
    (``ElementVector(ElementQuadS2())``).  Every integral carries ``2πr dr dz`` (a whole ring,
    no circumferential variation, no torsion):

    - wall: ``K_s = ∫ [λ tr ε(u) tr ε(v) + 2μ ε(u):ε(v)] 2πr`` with ``ε_zz = ∂u_z/∂z``,
      ``ε_rr = ∂u_r/∂r``, ``ε_θθ = u_r/r``, ``2ε_rz = ∂u_r/∂z + ∂u_z/∂r``;
      ``M_s = ρ ∫ u·v 2πr``;
    - fluid: ``H = ∫ ∇p·∇q 2πr``, ``Q = ∫ p q 2πr / c_f²`` with ``c_f² = K_f/ρ_f``;
    - wet interface ``r = a``: ``C = ∫ v_r p 2πa dz`` (wall test function, fluid trial).

    The wall feels the pressure as the traction ``+p e_r`` and the fluid the wall's
    acceleration through ``∂p/∂r = −ρ_f ü_r``, so with ``D(ω) = K − ω²M`` on ``[u; p]``:

    .. math:: K = \\begin{bmatrix} K_s(1 + jη) & −C \\\\ 0 & H \\end{bmatrix}, \\qquad
              M = \\begin{bmatrix} M_s & 0 \\\\ ρ_f C^T & Q \\end{bmatrix}.

    Neither matrix is symmetric.  (Dividing the pressure rows by ``−ω²ρ_f`` makes ``D``
    symmetric; pywfe's exported pipe instead divides them by ``ρ_f``.  Either is a row
    scaling and leaves the wavenumbers alone.)

    Parameters
    ----------
    inner_radius, outer_radius : float
        ``a`` and ``b`` (m), ``0 < a < b``.
    length : float
        Cell length along ``z`` (m).
    n_fluid, n_wall : int
        Elements across the fluid and across the wall.
    E, nu, rho : float
        The wall's Young's modulus (Pa), Poisson's ratio and density (kg/m³).
    bulk_modulus, fluid_density : float
        The fluid's ``K_f`` (Pa) and ``ρ_f`` (kg/m³).
    eta : float, optional
        The wall's loss factor: ``K_s(1 + jη)``.  Default 0.

    Returns
    -------
    ExportCell
        ``K``, ``M`` (complex, wall DOFs first, then pressures), ``left``, ``right`` (fields
        ``'u_z'``, ``'u_r'``, ``'p'``), ``length``.  ``wavenb.FECell`` takes it once it
        accepts unsymmetric matrices.

    Raises
    ------
    ImportError
        If scikit-fem is not installed.
    ValueError
        If a dimension or material constant is not positive, ``outer_radius`` is not larger
        than ``inner_radius``, or ``nu`` is not in (-1, 0.5).

    Examples
    --------
    The layout of pywfe's published pipe (a = 0.2 m, b = 0.21 m, 1 cm elements):

    >>> import numpy as np
    >>> cell = water_pipe_cell(0.2, 0.21, 0.01, 20, 1, E=19.2e10, nu=0.3, rho=7850.0,
    ...                        bulk_modulus=2.1e9, fluid_density=1000.0, eta=0.001)
    >>> fields, counts = np.unique(cell.fields, return_counts=True)
    >>> cell.K.shape, dict(zip(fields.tolist(), counts.tolist()))
    ((139, 139), {'p': 41, 'u_r': 3, 'u_z': 3})
    >>> bool(np.allclose(cell.M, cell.M.T))
    False
    """
    a, b, length = (_positive(n, v) for n, v in (("inner_radius", inner_radius),
                                                  ("outer_radius", outer_radius),
                                                  ("length", length)))
    if b <= a:
        raise ValueError(f"outer_radius must exceed inner_radius, got {b!r} ≤ {a!r}")
    n_fluid, n_wall = _count("n_fluid", n_fluid), _count("n_wall", n_wall)
    E, nu, rho, eta = _material(E, nu, rho, eta)
    K_f = _positive("bulk_modulus", bulk_modulus)
    rho_f = _positive("fluid_density", fluid_density)
    skfem = _skfem()
    from skfem.helpers import dot, grad

    radii = np.concatenate([np.linspace(0.0, a, n_fluid + 1), np.linspace(a, b, n_wall + 1)[1:]])
    mesh = skfem.MeshQuad.init_tensor(np.array([0.0, length]), radii)
    centre_r = mesh.p[1, mesh.t].mean(axis=0)
    wall_element = skfem.ElementVector(skfem.ElementQuadS2())
    fluid_element = skfem.ElementQuad2()
    # 3-point Gauss (skfem's order 4) per direction: exact for every polynomial integrand here
    # (degree ≤ 5 in r with the weight r); the terms in u_r/r are rational and approximate
    order = 4
    wall = skfem.Basis(mesh, wall_element, elements=np.flatnonzero(centre_r > a),
                       intorder=order)
    fluid = skfem.Basis(mesh, fluid_element, elements=np.flatnonzero(centre_r < a),
                        intorder=order)
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))

    def strains(u, r):
        g = u.grad  # g[i, j] = ∂u_i/∂x_j with x = (z, r), u = (u_z, u_r)
        return g[0, 0], g[1, 1], u[1] / r, g[0, 1] + g[1, 0]

    @skfem.BilinearForm
    def wall_stiffness(u, v, w):
        zz, rr, tt, rz = strains(u, w.x[1])
        zz_, rr_, tt_, rz_ = strains(v, w.x[1])
        return 2 * np.pi * w.x[1] * (lam * (zz + rr + tt) * (zz_ + rr_ + tt_)
                                     + 2 * mu * (zz * zz_ + rr * rr_ + tt * tt_) + mu * rz * rz_)

    @skfem.BilinearForm
    def wall_mass(u, v, w):
        return 2 * np.pi * w.x[1] * rho * dot(u, v)

    @skfem.BilinearForm
    def fluid_stiffness(p, q, w):
        return 2 * np.pi * w.x[1] * dot(grad(p), grad(q))

    @skfem.BilinearForm
    def fluid_mass(p, q, w):
        return 2 * np.pi * w.x[1] * p * q * (rho_f / K_f)

    @skfem.BilinearForm
    def coupling(p, v, w):
        return 2 * np.pi * w.x[1] * p * v[1]

    interface = mesh.facets_satisfying(lambda x: np.isclose(x[1], a))
    C = skfem.asm(coupling, skfem.FacetBasis(mesh, fluid_element, facets=interface,
                                             intorder=order),
                  skfem.FacetBasis(mesh, wall_element, facets=interface, intorder=order))
    # each basis numbers the DOFs of the whole mesh: keep those of its own region
    tol = 1e-9 * b
    u_dofs = np.flatnonzero(wall.doflocs[1] >= a - tol)
    p_dofs = np.flatnonzero(fluid.doflocs[1] <= a + tol)
    C = C.toarray()[np.ix_(u_dofs, p_dofs)]
    nu_, N = u_dofs.size, u_dofs.size + p_dofs.size
    U, P = slice(0, nu_), slice(nu_, N)
    K = np.zeros((N, N), dtype=complex)
    M = np.zeros((N, N), dtype=complex)
    K[U, U] = skfem.asm(wall_stiffness, wall).toarray()[np.ix_(u_dofs, u_dofs)] * (1 + 1j * eta)
    M[U, U] = skfem.asm(wall_mass, wall).toarray()[np.ix_(u_dofs, u_dofs)]
    K[P, P] = skfem.asm(fluid_stiffness, fluid).toarray()[np.ix_(p_dofs, p_dofs)]
    M[P, P] = skfem.asm(fluid_mass, fluid).toarray()[np.ix_(p_dofs, p_dofs)]
    K[U, P] = -C
    M[P, U] = rho_f * C.T
    coords = np.concatenate([wall.doflocs[:, u_dofs], fluid.doflocs[:, p_dofs]], axis=1)
    fields = np.concatenate([_components(wall, ("u_z", "u_r"))[u_dofs],
                             np.full(p_dofs.size, "p")])
    return cell_from_export(K, M, coords, fields, axis=0)
