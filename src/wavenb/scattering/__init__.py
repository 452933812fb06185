"""Scattering of waves at boundaries, supports and actuators (eqs. 16–22, 32–36).

- :mod:`~wavenb.scattering.boundaries` — the partition of ``Ỹ`` (eq. 16), ends driven by
  forces, the scattering and sensor relations (eqs. 17–22) and the free end of section 4
  (eqs. 33–36);
- :mod:`~wavenb.scattering.supports` — an elastic support in waves (eq. 32);
- :mod:`~wavenb.scattering.twoport` — two-ports for ``n`` wave pairs (cells, junctions) and
  the Redheffer star product;
- :mod:`~wavenb.scattering.transfer` — the plain product ``Tⁿ`` against the causal
  transitional relation (eq. 15).
"""

from .boundaries import (
    MOMENT,
    SHEAR,
    BoundaryScattering,
    FreeEndRelations,
    SensorRelation,
    WaveBlocks,
    blocks,
    clamped_left_end,
    clamped_right_end,
    force_boundary,
    free_end_relations,
    free_left_end,
    free_right_end,
    sensor_relation,
)
from .supports import (
    propagating_band,
    support_in_waves,
    support_propagating_coefficients,
    to_complex_waves,
)
from .transfer import (
    chain_product,
    clamped_free_receptance_product,
    clamped_free_receptance_waves,
    product_growth,
    transfer_to_scattering,
    wave_transfer,
)
from .twoport import TwoPort, cell_two_port, junction_two_port, star, star_power, terminate

__all__ = [
    "SHEAR", "MOMENT", "WaveBlocks", "blocks", "BoundaryScattering", "force_boundary",
    "free_left_end", "clamped_left_end", "free_right_end", "clamped_right_end",
    "SensorRelation", "sensor_relation", "FreeEndRelations", "free_end_relations",
    "support_in_waves", "to_complex_waves",
    "support_propagating_coefficients", "propagating_band",
    "chain_product", "product_growth", "wave_transfer", "transfer_to_scattering",
    "clamped_free_receptance_product", "clamped_free_receptance_waves",
    "TwoPort", "cell_two_port", "junction_two_port", "star", "star_power", "terminate",
]
