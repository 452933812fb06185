"""The finite-element model of one cell: parameters, the element from generated code, and
condensed cells (eqs. 1–4, 28–30).

- :mod:`~wavenb.model.parameters` — :class:`BeamParameters`, :class:`SupportParameters`;
- :mod:`~wavenb.model.element` — mass, stiffness, impedance and transfer matrices;
- :mod:`~wavenb.model.cells` — a span of several elements condensed to one cell;
- :mod:`~wavenb.model.fe_cell` — a cell from any FE matrices, ``n`` DOFs per face;
- :mod:`~wavenb.model._generated` — the closed-form code printed by
  :mod:`wavenb.symbolic.codegen` (no sympy at run time).
"""

from .cells import chain_impedance, condensed_impedance, transfer_from_impedance
from .element import (
    dimensionless_transfer_matrix,
    frequency_parameter,
    impedance,
    mass_matrix,
    state_scaling,
    stiffness_matrix,
    support_transfer_matrix,
    transfer_matrix,
    transfer_matrix_laplace,
)
from .fe_cell import FECell, beam_cell
from .frame import FrameParameters, frame_element_matrices, zigzag_cell
from .global_fe import FEMatrices, Meshed, fe_dynamic_stiffness, fe_matrices
from .parameters import BeamParameters, SupportParameters

__all__ = [
    "BeamParameters", "SupportParameters",
    "mass_matrix", "stiffness_matrix", "impedance", "frequency_parameter", "state_scaling",
    "dimensionless_transfer_matrix", "transfer_matrix", "transfer_matrix_laplace",
    "support_transfer_matrix",
    "transfer_from_impedance", "chain_impedance", "condensed_impedance",
    "FECell", "beam_cell", "Meshed", "FEMatrices", "fe_matrices",
    "fe_dynamic_stiffness", "FrameParameters", "frame_element_matrices", "zigzag_cell",
]
