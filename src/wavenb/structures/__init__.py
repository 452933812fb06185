"""Structures built from cells: the wave-model chain and the independent global FE.

- :mod:`~wavenb.structures.chain` — :class:`MultiSpanBeam` and :class:`CellChain` solved by
  waves alone (transitional relation, support scattering, end reflections);
- :mod:`~wavenb.structures.fe` — the global FE model with every node kept, used only to
  validate the wave model.
"""

from .cell_chain import FECellChain, FECellChainWaves
from .chain import (
    KL_SWITCH,
    CellChain,
    CellWaveModel,
    MultiSpanBeam,
    WaveModel,
    low_frequency_mask,
)
from .fe import FEMatrices, fe_dynamic_stiffness, fe_matrices, fe_receptance, natural_frequencies

__all__ = ["MultiSpanBeam", "WaveModel", "CellChain", "CellWaveModel",
           "KL_SWITCH", "low_frequency_mask",
           "fe_dynamic_stiffness", "fe_receptance", "natural_frequencies", "FEMatrices",
           "fe_matrices", "FECellChain", "FECellChainWaves"]
