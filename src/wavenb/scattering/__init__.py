"""Scattering of waves at boundaries, supports and actuators (eqs. 16–22, 32–36).

- :mod:`~wavenb.scattering.boundaries` — the partition of ``Ỹ`` (eq. 16), ends driven by
  forces, the scattering and sensor relations (eqs. 17–22) and the free end of section 4
  (eqs. 33–36);
- :mod:`~wavenb.scattering.supports` — an elastic support in waves (eq. 32);
- :mod:`~wavenb.scattering.twoport` — two-ports and the Redheffer star product;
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
from .general import (
    GeneralTwoPort,
    cell_two_port,
    clamped_load,
    junction_two_port,
    star_general,
    star_power_general,
    terminate_general,
)
from .supports import (
    SupportScattering,
    propagating_band,
    support_in_waves,
    support_propagating_coefficients,
    support_scattering,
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
from .twoport import TwoPort, star, star_power

__all__ = [
    "SHEAR", "MOMENT", "WaveBlocks", "blocks", "BoundaryScattering", "force_boundary",
    "free_left_end", "clamped_left_end", "free_right_end", "clamped_right_end",
    "SensorRelation", "sensor_relation", "FreeEndRelations", "free_end_relations",
    "support_in_waves", "SupportScattering", "support_scattering", "to_complex_waves",
    "support_propagating_coefficients", "propagating_band",
    "chain_product", "product_growth", "wave_transfer", "transfer_to_scattering",
    "clamped_free_receptance_product", "clamped_free_receptance_waves",
    "TwoPort", "star", "star_power",
    "GeneralTwoPort", "cell_two_port", "junction_two_port", "star_general",
    "star_power_general", "clamped_load", "terminate_general",
]
