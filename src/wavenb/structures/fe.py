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

    Attributes
    ----------
    mass : ndarray, (n, n)
        Consistent mass (eq. 28 assembled).
    stiffness : ndarray, (n, n)
        Element stiffness (eq. 29 with ``ε = 0``) plus the support springs.
    element_stiffness : ndarray, (n, n)
        The element part only, the part the loss factor ``ε`` multiplies.
    eps : float
        The element loss factor ``ε``.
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
        Return only the lowest ``count`` (``count ≥ 1``).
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
