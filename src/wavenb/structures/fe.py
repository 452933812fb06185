"""The independent global finite-element model of a chain, every node kept (validation).

The structure is assembled directly from the element matrices of eqs. (28)–(29) and the
support springs, and solved as one linear system: no transfer matrix, wave, condensation or
scattering relation is involved.  It is the reference the wave model is checked against, and
the wave model never imports it.

Works for any structure that names its mesh: ``n_spans``, ``support``, ``mesh_element``
(:class:`~wavenb.model.BeamParameters` of one mesh element) and ``elements_per_span`` —
:class:`~wavenb.structures.MultiSpanBeam` (one element per span) and
:class:`~wavenb.structures.CellChain` (``m`` per span).  Node 0 is free, springs sit at the
span nodes ``1 … N−1``, the last node is clamped and removed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies, check_nonnegative_int
from ..model.assembly import assemble_chain
from ..model.element import impedance, mass_matrix, stiffness_matrix
from ..model.parameters import BeamParameters, SupportParameters
from .chain import Compensator, _compensator_values

__all__ = ["Meshed", "fe_dynamic_stiffness", "fe_receptance", "natural_frequencies",
           "FEMatrices", "fe_matrices"]


class Meshed(Protocol):
    """What the global FE model needs to know of a structure."""

    n_spans: int
    support: SupportParameters

    @property
    def mesh_element(self) -> BeamParameters: ...  # noqa: D102

    @property
    def elements_per_span(self) -> int: ...  # noqa: D102


def _springs(structure: Meshed) -> tuple[float, float]:
    return (structure.support.k1, structure.support.k2)


def fe_dynamic_stiffness(structure: Meshed, omega: ArrayLike) -> NDArray[np.complex128]:
    """Assembled dynamic stiffness of the free dofs, ``(..., 2Nm, 2Nm)`` (dense), eq. (2).

    Dofs ``[y_0, θ_0, …, y_{Nm−1}, θ_{Nm−1}]`` of the mesh (``m`` elements per span, node
    ``Nm`` clamped and removed); the springs add ``diag(k1, k2)`` at mesh nodes ``m, 2m, …``.

    Parameters
    ----------
    structure : MultiSpanBeam or CellChain
        Any structure that names its mesh (``n_spans``, ``support``, ``mesh_element``,
        ``elements_per_span``).
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω ≥ 0``.

    Returns
    -------
    ndarray, shape (*omega.shape, 2Nm, 2Nm)
        Complex symmetric dynamic stiffness of the free dofs.

    Raises
    ------
    ValueError
        If ``omega`` is empty, complex, not finite or negative.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> K = wn.structures.fe_dynamic_stiffness(paper.beam(), 2 * np.pi * np.array([0.0, 50.0]))
    >>> K.shape
    (2, 20, 20)
    >>> bool(np.allclose(K, np.swapaxes(K, -1, -2), rtol=0, atol=0))
    True
    """
    omega = as_frequencies(omega, allow_zero=True)
    m = structure.elements_per_span
    return assemble_chain(impedance(omega, structure.mesh_element), structure.n_spans * m,
                          _springs(structure), spring_stride=m)


def fe_receptance(structure: Meshed, omega: ArrayLike, compensator: Compensator | None = None,
                  node: int = 0, sensor_node: int = 0) -> NDArray[np.complex128]:
    """Receptance ``y_node/f`` (unit force at node 0) of the global FE model, for validation.

    ``node`` and ``sensor_node`` are span nodes (``0 … N``).  The feedback ``u = P y_sensor``
    acts at node 0: ``−P(jω)`` enters the dynamic stiffness in row ``y_0``, column
    ``y_sensor`` (off the diagonal when the sensor is not collocated).  Dense batched solve,
    memory ``nf · (2Nm)²``: meant for up to a few hundred elements.

    Parameters
    ----------
    structure : MultiSpanBeam or CellChain
        Any structure that names its mesh.
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω ≥ 0``.
    compensator : Compensator, optional
        ``P(s)``, called with ``s = jω``, closing ``u = P y_sensor`` at node 0; ``None``
        (default) for the open loop.
    node : int, optional
        Span node ``0 … N`` whose displacement is returned (default 0).
    sensor_node : int, optional
        Span node ``0 … N`` of the feedback sensor (default 0, collocated).

    Returns
    -------
    ndarray
        Complex receptance in m/N, the shape of ``omega`` (zero at the clamped node ``N``).

    Raises
    ------
    ValueError
        If ``node`` or ``sensor_node`` is not an integer in ``0 … N``, or ``omega`` is invalid.

    Examples
    --------
    At ``ω = 0`` the receptance is the static compliance, a column of ``K⁻¹``; by
    reciprocity ``y_3`` per unit force at node 0 equals ``y_0`` per unit force at node 3:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> structure = paper.beam()
    >>> h0 = wn.fe_receptance(structure, 0.0)
    >>> print(f"{h0.real:.6e} m/N")
    2.952849e-06 m/N
    >>> compliance = np.linalg.inv(wn.structures.fe_dynamic_stiffness(structure, 0.0))
    >>> h3 = wn.fe_receptance(structure, 0.0, node=3)
    >>> bool(np.isclose(h3, compliance[6, 0], rtol=1e-12, atol=0))
    True
    >>> bool(np.isclose(compliance[6, 0], compliance[0, 6], rtol=1e-12, atol=0))
    True
    >>> wn.fe_receptance(structure, 1.0, node=11)
    Traceback (most recent call last):
    ...
    ValueError: node 11 is outside the structure (0 … 10)
    """
    n, m = structure.n_spans, structure.elements_per_span
    node = check_nonnegative_int("node", node)
    sensor_node = check_nonnegative_int("sensor_node", sensor_node)
    for name, k in (("node", node), ("sensor_node", sensor_node)):
        if k > n:
            raise ValueError(f"{name} {k} is outside the structure (0 … {n})")
    omega = as_frequencies(omega, allow_zero=True)
    if node == n:
        return np.zeros(omega.shape, dtype=complex)
    kglob = fe_dynamic_stiffness(structure, omega)
    if compensator is not None and sensor_node < n:
        kglob[..., 0, 2 * m * sensor_node] -= _compensator_values(compensator, omega)
    rhs = np.zeros(omega.shape + (kglob.shape[-1], 1), dtype=complex)
    rhs[..., 0, 0] = 1.0
    return np.linalg.solve(kglob, rhs)[..., 2 * m * node, 0]


@dataclass(frozen=True)
class FEMatrices:
    """Global matrices of the free dofs ``[y_0, θ_0, …]`` of a meshed structure.

    Returned by :func:`fe_matrices`; the dynamic stiffness is
    ``−ω² M + K + jε K_e`` (eq. 2 assembled, hysteretic damping on the elements only).

    Parameters
    ----------
    mass : ndarray, (n, n)
        Consistent mass (eq. 28 assembled).
    stiffness : ndarray, (n, n)
        Element stiffness (eq. 29 with ``ε = 0``) plus the support springs.
    element_stiffness : ndarray, (n, n)
        The element part only, the part the loss factor ``ε`` multiplies.
    eps : float
        The element loss factor ``ε``.

    Attributes
    ----------
    n_dofs : int
        Number of free dofs.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> structure = paper.beam()
    >>> fe = wn.fe_matrices(structure)
    >>> fe.n_dofs, fe.mass.shape
    (20, (20, 20))
    >>> omega = 2 * np.pi * 50.0
    >>> Z = -omega**2 * fe.mass + fe.stiffness + 1j * fe.eps * fe.element_stiffness
    >>> bool(np.allclose(Z, wn.structures.fe_dynamic_stiffness(structure, omega), rtol=1e-12,
    ...                  atol=0))
    True
    """

    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    element_stiffness: NDArray[np.float64]
    eps: float

    @property
    def n_dofs(self) -> int:
        """Number of free dofs."""
        return self.mass.shape[0]


def fe_matrices(structure: Meshed) -> FEMatrices:
    """Assemble ``M``, ``K`` and the element part ``K_e`` of a meshed structure.

    The same assembly as :func:`fe_dynamic_stiffness`, with ``K`` and ``M`` kept apart (not
    as a difference of dynamic stiffnesses, which would lose precision on the mass of short
    elements).

    Parameters
    ----------
    structure : MultiSpanBeam or CellChain
        Any structure that names its mesh.

    Returns
    -------
    FEMatrices
        Real ``(2Nm, 2Nm)`` mass, stiffness (with springs) and element stiffness, and ``ε``.

    Examples
    --------
    The springs sit at the interior nodes 1 … N−1, outside the element stiffness:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> fe = wn.fe_matrices(paper.beam())
    >>> springs = np.diag(fe.stiffness - fe.element_stiffness)       # [y_0, θ_0, y_1, …]
    >>> print(np.round(springs[:6], 3).tolist(), bool(np.allclose(springs[2:], 1.0e5, rtol=1e-9)))
    [0.0, 0.0, 100000.0, 100000.0, 100000.0, 100000.0] True
    >>> bool(np.all(np.linalg.eigvalsh(fe.mass) > 0))                 # positive definite
    True
    """
    m = structure.elements_per_span
    n_el = structure.n_spans * m
    el = structure.mesh_element
    ke = stiffness_matrix(el, eps=0.0).real
    k_el = assemble_chain(ke, n_el)
    k = assemble_chain(ke, n_el, _springs(structure), spring_stride=m)
    mass = assemble_chain(mass_matrix(el), n_el)
    return FEMatrices(mass, k, k_el, el.eps)


def natural_frequencies(structure: Meshed, count: int | None = None) -> NDArray[np.float64]:
    """Undamped natural frequencies (Hz) of the global FE model, ascending.

    Generalised eigenproblem ``K φ = ω² M φ`` of the assembled model (``ε`` ignored).

    Parameters
    ----------
    structure : MultiSpanBeam or CellChain
        The structure.
    count : int, optional
        Return only the lowest ``count`` (``count ≥ 1``); default all of them.

    Returns
    -------
    ndarray, shape (count,) or (2Nm,)
        Natural frequencies in Hz, ascending.

    Raises
    ------
    ValueError
        If ``count`` is not an integer in ``1 … 2Nm``.

    Examples
    --------
    The receptance peaks at the natural frequencies (here ``|y_0/f|`` at the first one
    against 1 % below it):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> structure = paper.beam()
    >>> f = wn.natural_frequencies(structure, count=3)
    >>> print([f"{x:.4f}" for x in f])
    ['10.1900', '35.5271', '93.9002']
    >>> h = wn.fe_receptance(structure, 2 * np.pi * np.array([f[0], 0.99 * f[0]]))
    >>> bool(abs(h[0]) > 1e3 * abs(h[1]))
    True
    """
    from scipy.linalg import eigh

    fe = fe_matrices(structure)
    if count is not None:
        count = check_nonnegative_int("count", count)
        if count < 1 or count > fe.n_dofs:
            raise ValueError(f"count must lie in 1 … {fe.n_dofs}, got {count}")
    w2 = eigh(0.5 * (fe.stiffness + fe.stiffness.T), 0.5 * (fe.mass + fe.mass.T),
              eigvals_only=True)
    f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    return f if count is None else f[:count]
