"""Control at the actuated boundary (eqs. 23–27, 37–39, and beyond the paper).

- :mod:`~wavenb.control.powerlaw` — power laws ``c s^α``, their fits to data, and
  :class:`FittedModel`, the one power-law plant model;
- :mod:`~wavenb.control.compensators` — ``P(s)``, weights, frequency responses;
- :mod:`~wavenb.control.plant` — eq. (26), the generalized plant of eq. (27), ``σ̄``;
- :mod:`~wavenb.control.analytic` — the analytic design of eq. (39);
- :mod:`~wavenb.control.rational` — Oustaloup's rational approximation of ``s^α``;
- :mod:`~wavenb.control.realisable` — ``g s^{3/2}`` with a rational ``s^{1/2}`` and an actuator
  roll-off;
- :mod:`~wavenb.control.statespace` and :mod:`~wavenb.control.synthesis` — python-control
  state-space models and H∞ synthesis (imported on first use: they need python-control).
"""

from .._lazy import attach
from .analytic import (
    CRITERIA,
    Design,
    GainOptimum,
    analytic_design,
    analytic_gain_optimum,
    constant_closed_loop,
    weight_for_gain,
)
from .compensators import (
    Compensator,
    CompensatorLike,
    evaluate_compensator,
    fractional_compensator,
    power_weight,
)
from .multivariable import (
    DiagonalDesign,
    LocalOptimum,
    MatchedStart,
    MultiStartDesign,
    channel_power_sign,
    closed_loop_face_receptance,
    design_diagonal_hinf,
    design_diagonal_multistart,
    design_starts,
    diagonal_fractional,
    matched_start,
    reflection_norm,
)
from .plant import (
    GeneralizedPlant,
    actuator_power,
    closed_loop_map,
    hinf_norm_on_grid,
    propagating_reflection,
    scan_gain,
    sigma_max,
)
from .powerlaw import (
    ENTRY_LAYOUT,
    ENTRY_NAMES,
    ConstantLoopModel,
    DroppedTerm,
    FittedModel,
    FreeEndModelFit,
    PowerLaw,
    PowerLawFit,
    fit_coefficient,
    fit_free_end_model,
    fit_power_law,
    fit_power_law_array,
    model_relative_error,
    round_exponent,
)
from .rational import RationalApproximation, cascade, normalized_oustaloup, oustaloup
from .realisable import RealisableController, realisable_controller

_LAZY = {"statespace", "synthesis"}

__all__ = [
    "CRITERIA", "Design", "GainOptimum", "analytic_design", "analytic_gain_optimum",
    "constant_closed_loop", "weight_for_gain",
    "Compensator", "CompensatorLike", "evaluate_compensator", "fractional_compensator",
    "power_weight",
    "ENTRY_LAYOUT", "ConstantLoopModel", "DroppedTerm", "FittedModel",
    "GeneralizedPlant", "actuator_power", "closed_loop_map", "hinf_norm_on_grid",
    "propagating_reflection", "scan_gain", "sigma_max",
    "ENTRY_NAMES", "FreeEndModelFit", "PowerLaw", "PowerLawFit", "fit_coefficient",
    "fit_free_end_model", "fit_power_law", "fit_power_law_array", "model_relative_error",
    "round_exponent",
    "RationalApproximation", "cascade", "normalized_oustaloup", "oustaloup",
    "RealisableController", "realisable_controller",
    "diagonal_fractional", "DiagonalDesign", "design_diagonal_hinf", "reflection_norm",
    "channel_power_sign", "closed_loop_face_receptance",
    "LocalOptimum", "MultiStartDesign", "design_starts", "design_diagonal_multistart",
    "MatchedStart", "matched_start",
]


__getattr__, __dir__ = attach(__name__, {}, _LAZY)
