"""Analysis beside the pipeline: frequency responses, the state-space beam, stability and
parameter studies.

- :mod:`~wavenb.analysis.frf` — peaks on very sharp resonances, refined grids, modal damping;
- :mod:`~wavenb.analysis.beam_model` — the FE beam as a causal state-space model;
- :mod:`~wavenb.analysis.stability` — Nyquist count, exact fractional roots, passivity;
- :mod:`~wavenb.analysis.studies` — cell convergence, parameter sweeps, non-collocation;
- :mod:`~wavenb.analysis.design_space` — absorption, fractional root locus, effort and
  realisable controllers against the gain of eq. (39).
"""

from .beam_model import (
    beam_state_space,
    displacement_field,
    mechanical_energy,
    receptance,
    undamped_frequencies,
    viscous_damping,
)
from .design_space import (
    ControlEffort,
    EndAbsorption,
    LoopMargins,
    Node0Waves,
    PulseWaves,
    RootLocus,
    best_damping_gain,
    control_effort,
    critical_modal_damping,
    end_absorption,
    fractional_root_locus,
    loop_margins,
    match_poles,
    matched_gain,
    modal_damping_matrix,
    node0_waves,
    power_law_absorption,
    pulse_waves,
    rational_closed_loop,
)
from .frf import (
    ModeFit,
    PeakReduction,
    fit_mode,
    grid_local_maxima,
    half_power_damping,
    identify_modes,
    peak_reductions,
    refine_peaks,
    resonance_grid,
)
from .stability import (
    FractionalRoots,
    NyquistResult,
    PassivityResult,
    RootScan,
    fractional_root_scan,
    fractional_roots,
    nyquist_count,
    passivity_check,
    phase_bound,
    return_difference,
)
from .studies import (
    AttenuationStudy,
    lambda1_error,
    noncollocated_receptance,
    peak_attenuation_study,
)

__all__ = [
    "refine_peaks", "grid_local_maxima", "resonance_grid", "ModeFit", "fit_mode",
    "identify_modes", "half_power_damping", "PeakReduction", "peak_reductions",
    "viscous_damping", "undamped_frequencies", "receptance", "beam_state_space",
    "mechanical_energy", "displacement_field",
    "return_difference", "NyquistResult", "nyquist_count", "FractionalRoots",
    "fractional_roots", "RootScan", "fractional_root_scan",
    "phase_bound", "PassivityResult", "passivity_check",
    "lambda1_error", "AttenuationStudy", "peak_attenuation_study", "noncollocated_receptance",
    "EndAbsorption",
    "end_absorption",
    "matched_gain",
    "power_law_absorption",
    "RootLocus",
    "fractional_root_locus",
    "best_damping_gain",
    "ControlEffort",
    "control_effort",
    "rational_closed_loop",
    "match_poles",
    "modal_damping_matrix",
    "critical_modal_damping",
    "LoopMargins",
    "loop_margins",
    "Node0Waves",
    "node0_waves",
    "PulseWaves",
    "pulse_waves",
]
