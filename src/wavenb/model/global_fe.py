"""The assembled FE matrices of a meshed beam structure, every node kept (eqs. 2, 28–30).

Model data, not a solver: the global mass, stiffness (springs included) and element stiffness
(the part the loss factor ``ε`` multiplies) of ``N`` spans of ``m`` Hermite elements each,
node 0 free, springs at the span nodes ``1 … N−1``, the last node clamped and removed.  The
validation FE (:mod:`wavenb.structures.fe`), the state-space and stability models
(:mod:`wavenb.analysis`) and the certified rows of ``wavenb frf``
(:mod:`wavenb.structures.refine`) all start from them.

A structure names its mesh by ``n_spans``, ``support``, ``mesh_element`` (the
:class:`~wavenb.model.BeamParameters` of one mesh element) and ``elements_per_span``, as
:class:`~wavenb.structures.MultiSpanBeam` does.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies
from .assembly import assemble_chain
from .element import impedance, mass_matrix, stiffness_matrix
from .parameters import BeamParameters, SupportParameters

__all__ = ["Meshed", "FEMatrices", "fe_matrices", "fe_dynamic_stiffness"]


class Meshed(Protocol):
    """What the assembled FE model needs to know of a structure: its spans, springs and mesh.

    Examples
    --------
    The paper's beam names its mesh (one element per span):

    >>> from wavenb import paper
    >>> beam = paper.beam()
    >>> beam.n_spans, beam.elements_per_span, f"{beam.mesh_element.length:.1f} m"
    (10, 1, '0.4 m')
    """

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
    structure : MultiSpanBeam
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
    >>> K = wn.model.fe_dynamic_stiffness(paper.beam(), 2 * np.pi * np.array([0.0, 50.0]))
    >>> K.shape
    (2, 20, 20)
    >>> bool(np.allclose(K, np.swapaxes(K, -1, -2), rtol=0, atol=0))
    True
    """
    omega = as_frequencies(omega, allow_zero=True)
    m = structure.elements_per_span
    return assemble_chain(impedance(omega, structure.mesh_element), structure.n_spans * m,
                          _springs(structure), spring_stride=m)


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
    >>> bool(np.allclose(Z, wn.model.fe_dynamic_stiffness(structure, omega), rtol=1e-12,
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
    structure : MultiSpanBeam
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
