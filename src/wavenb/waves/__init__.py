"""Travelling waves of a transfer matrix: the split into reciprocal pairs, the real-Jordan
form and the transitional relation (eqs. 5–15).

- :mod:`~wavenb.waves.decomposition` — :func:`decompose` any ``2p × 2p`` transfer matrix,
  :func:`element_waves` of the beam element, ``Ẽ`` and its powers (eqs. 5–15);
- :mod:`~wavenb.waves.dispersion` — pair cosines, stop bands, the departure from the
  continuous beam;
- :mod:`~wavenb.waves.continuation` — the analytic continuation behind eq. (9);
- :mod:`~wavenb.waves.jordan` — the real-Jordan form of a cell with ``n`` pairs, its pairs
  found on the real ``s`` axis (eqs. 9–13).
"""

from .continuation import EigenvalueContinuation, continue_eigenvalues, half_circle_path
from .decomposition import (
    CONDITION_WARNING,
    POWER_TOLERANCE,
    UNIT_TOLERANCE,
    WaveConditioningWarning,
    WaveDecomposition,
    alpha_beta,
    chain_relation,
    decompose,
    element_waves,
    real_jordan_propagation,
    transition,
)
from .dispersion import (
    departure_frequency,
    dispersion_error,
    fe_wavenumbers,
    pair_cosines,
    stop_band_edges,
    stop_bands,
)
from .general import (
    CONJUGATE_RTOL,
    conjugate_partners,
    fe_cell_balance,
    fe_cell_waves,
    real_jordan_pair_blocks,
    real_jordan_pairs,
)
from .jordan import TRACKING_MARGIN, RealJordanForm, cell_real_jordan

__all__ = [
    "CONDITION_WARNING", "POWER_TOLERANCE", "UNIT_TOLERANCE", "WaveConditioningWarning",
    "WaveDecomposition", "alpha_beta", "chain_relation", "decompose", "element_waves",
    "real_jordan_propagation", "transition",
    "pair_cosines", "stop_band_edges", "stop_bands", "fe_wavenumbers", "dispersion_error",
    "departure_frequency",
    "EigenvalueContinuation", "half_circle_path", "continue_eigenvalues",
    "fe_cell_balance", "fe_cell_waves", "conjugate_partners", "CONJUGATE_RTOL",
    "real_jordan_pairs", "real_jordan_pair_blocks",
    "RealJordanForm", "cell_real_jordan", "TRACKING_MARGIN",
]
