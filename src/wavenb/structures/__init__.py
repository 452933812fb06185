"""Structures built from cells: the wave-model chain and the independent global FE.

- :mod:`~wavenb.structures.cell_chain` — :class:`FECellChain`, ``N`` FE cells solved by
  waves (junction scattering, star products, end reflections), condensed where the waves are
  not trusted;
- :mod:`~wavenb.structures.chain` — :class:`MultiSpanBeam`, the paper's beam as a chain of
  beam cells;
- :mod:`~wavenb.structures.fe` and :mod:`~wavenb.structures.fe` — the global FE model
  with every DOF kept, used only to validate the wave model.
"""

from .cell_chain import (
    KL_SWITCH,
    FECellChain,
    FECellChainWaves,
    low_frequency_mask,
)
from .chain import MultiSpanBeam
from .fe import (
    fe_chain_matrices,
    fe_face_receptance,
    fe_poles,
    fe_receptance,
    fe_return_difference,
    natural_frequencies,
)

__all__ = ["MultiSpanBeam", "KL_SWITCH", "low_frequency_mask",
           "fe_receptance", "natural_frequencies", "fe_chain_matrices", "fe_face_receptance",
           "fe_poles", "fe_return_difference", "FECellChain", "FECellChainWaves"]
