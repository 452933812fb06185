"""Structures built from cells: the wave-model chain and the independent global FE.

- :mod:`~wavenb.structures.chain` — :class:`MultiSpanBeam` and :class:`CellChain` solved by
  waves alone (transitional relation, support scattering, end reflections);
- :mod:`~wavenb.structures.fe` — the global FE model with every node kept, used only to
  validate the wave model.
"""

from .cell_chain import FECellChain, FECellChainWaves
from .chain import CellChain, CellWaveModel, Compensator, MultiSpanBeam, WaveModel
from .fe import FEMatrices, fe_dynamic_stiffness, fe_matrices, fe_receptance, natural_frequencies

__all__ = ["Compensator", "MultiSpanBeam", "WaveModel", "CellChain", "CellWaveModel",
           "fe_dynamic_stiffness", "fe_receptance", "natural_frequencies", "FEMatrices",
           "fe_matrices", "FECellChain", "FECellChainWaves"]
