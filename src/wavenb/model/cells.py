"""General cells: a span of ``m`` beam elements condensed to one 4×4 cell (beyond the paper).

The paper's method needs only the impedance of one *cell* between two boundary nodes
(eq. 1): any substructure whose interior nodes carry no external force can be reduced to
such a cell by dynamic condensation.  Here a span of length ``L`` is built from ``m``
Hermite elements of length ``L/m``; its global impedance

.. math:: Z_{\\text{chain}} = \\begin{bmatrix} Z_{bb} & Z_{bi} \\\\ Z_{ib} & Z_{ii} \\end{bmatrix}

(``b``: the two end nodes, ``i``: the ``m − 1`` interior nodes) is condensed to

.. math:: Z_{\\text{cell}} = Z_{bb} - Z_{bi} Z_{ii}^{-1} Z_{ib},

exactly the relation eq. (1) between the end displacements and end forces when the interior
nodes are force free.  The cell's transfer matrix (eqs. 3–4) then comes from the symbolic
solution of eq. (1) for a generic symmetric 4×4 matrix, printed into
:mod:`wavenb.model._generated`, so there is a single source of truth for the
impedance → transfer step, and the wave decomposition, scattering and multispan wave model
are reused unchanged (:class:`wavenb.structures.CellChain`).

With ``m = 1`` the cell is the paper's element; as ``m`` grows the cell converges to the
continuous Euler–Bernoulli span (:mod:`wavenb.reference`).

State ordering ``[y, θ, V, M]`` throughout (see :mod:`wavenb.conventions`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies, check_instance, check_positive_int
from . import _generated as gen
from .assembly import assemble_chain
from .element import impedance
from .parameters import BeamParameters

__all__ = [
    "transfer_from_impedance",
    "chain_impedance",
    "condensed_impedance",
    "CondensedCell",
]


def transfer_from_impedance(Z: ArrayLike) -> NDArray[np.complex128]:
    """Transfer matrix ``T`` of a cell from its symmetric impedance ``Z`` (eqs. 1, 3).

    ``[q_{i+1}; f_{i+1}] = T [q_i; f_i]`` where ``Z [q_i; q_{i+1}] = [f_i; −f_{i+1}]``.
    Evaluates the closed-form solution of eq. (1) for a generic symmetric matrix, derived
    by :func:`wavenb.symbolic.derivation.transfer_matrix_from_impedance` and printed into
    :mod:`wavenb.model._generated`; only the upper triangle of ``Z`` is read.

    Parameters
    ----------
    Z : array_like, shape (..., 4, 4)
        Symmetric (reciprocal) cell impedance, ``z12`` invertible.

    Returns
    -------
    ndarray, shape (..., 4, 4)
    """
    z = np.asarray(Z, dtype=complex)
    if z.ndim < 2 or z.shape[-2:] != (4, 4):
        raise ValueError(f"Z must have shape (..., 4, 4), got {z.shape}")
    args = [z[..., i, j] for i in range(4) for j in range(i, 4)]
    return gen.transfer_from_impedance(*args)


def _check_elements(m: object) -> int:
    return check_positive_int("the number of elements per cell", m)


def _sub_element(span: BeamParameters, m: int) -> BeamParameters:
    return BeamParameters(span.EI, span.rhoA, span.length / m, span.eps)


def chain_impedance(omega: ArrayLike, span: BeamParameters, elements: int
                    ) -> NDArray[np.complex128]:
    """Assembled impedance of ``elements`` equal elements spanning ``span.length``.

    Dofs ``[y_0, θ_0, y_1, θ_1, …, y_m, θ_m]``; shape ``(..., 2m + 2, 2m + 2)``.  Every
    element is eq. (2) with length ``span.length / elements``.
    """
    m = _check_elements(elements)
    omega = as_frequencies(omega, allow_zero=True)
    return assemble_chain(impedance(omega, _sub_element(span, m)), m, clamp_end=False)


def condensed_impedance(omega: ArrayLike, span: BeamParameters, elements: int
                        ) -> NDArray[np.complex128]:
    """Cell impedance of a span of ``elements`` elements by dynamic condensation.

    ``Z_cell = Z_bb − Z_bi Z_ii⁻¹ Z_ib`` (interior nodes force free), batched over the
    frequency axes; shape ``(..., 4, 4)`` with dofs ``[y_0, θ_0, y_m, θ_m]``, i.e. eq. (1)
    for the whole span.  Singular only at the natural frequencies of the span with both
    ends clamped (the poles of a dynamic stiffness).
    """
    m = _check_elements(elements)
    z = chain_impedance(omega, span, m)
    if m == 1:
        return z
    n = 2 * m + 2
    b = np.r_[0, 1, n - 2, n - 1]
    i = np.arange(2, n - 2)
    z_bb = z[..., b[:, None], b]
    z_bi = z[..., b[:, None], i]
    z_ib = z[..., i[:, None], b]
    z_ii = z[..., i[:, None], i]
    return z_bb - z_bi @ np.linalg.solve(z_ii, z_ib)


@dataclass(frozen=True)
class CondensedCell:
    """A span of length ``span.length`` discretised by ``elements`` Hermite elements.

    Parameters
    ----------
    span : BeamParameters
        Material and length of the whole cell (span).
    elements : int
        Number of elements ``m ≥ 1``; ``m = 1`` is the paper's element.
    """

    span: BeamParameters
    elements: int = 1

    def __post_init__(self) -> None:
        check_instance("span", self.span, BeamParameters)
        object.__setattr__(self, "elements", _check_elements(self.elements))

    @property
    def element(self) -> BeamParameters:
        """One of the ``m`` elements (length ``span.length / m``)."""
        return _sub_element(self.span, self.elements)

    def impedance(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """Condensed cell impedance (eq. 1 for the span), ``(..., 4, 4)``."""
        return condensed_impedance(omega, self.span, self.elements)

    def transfer_matrix(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """Cell transfer matrix (eqs. 3–4) from the condensed impedance, ``(..., 4, 4)``."""
        return transfer_from_impedance(self.impedance(omega))
