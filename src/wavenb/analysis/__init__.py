"""Analysis beside the pipeline: frequency responses, the state-space beam, stability and
parameter studies.

- :mod:`~wavenb.analysis.frf` — peaks on very sharp resonances, refined grids, modal damping;
- :mod:`~wavenb.analysis.beam_model` — the FE beam as a causal state-space model;
- :mod:`~wavenb.analysis.stability` — Nyquist count, exact fractional roots, passivity;
- :mod:`~wavenb.analysis.studies` — parameter sweeps, non-collocation;
- :mod:`~wavenb.analysis.validation` — cell convergence against the continuous reference;
- :mod:`~wavenb.analysis.free_end` — the exact identities of the actuated free end
  (``S0 + I = 2 V0 nᵀ``, ``S0² = I``);
- :mod:`~wavenb.analysis.design_space` — absorption, fractional root locus, effort and
  realisable controllers against the gain of eq. (39).
"""

from .._lazy import attach

# Every public name is imported from its submodule on first use: the command line's stability
# check needs two of them, and the modules that import scipy.optimize or the reference beam
# (0.4 s) are loaded only when one of their names is asked for.
_NAMES = {
    "beam_state_space": "beam_model",
    "displacement_field": "beam_model",
    "mechanical_energy": "beam_model",
    "receptance": "beam_model",
    "undamped_frequencies": "beam_model",
    "viscous_damping": "beam_model",
    "ControlEffort": "design_space",
    "EndAbsorption": "design_space",
    "LoopMargins": "design_space",
    "Node0Waves": "design_space",
    "PulseWaves": "design_space",
    "RootLocus": "design_space",
    "best_damping_gain": "design_space",
    "control_effort": "design_space",
    "critical_modal_damping": "design_space",
    "end_absorption": "design_space",
    "law_absorption": "design_space",
    "conjugate_matched_law": "design_space",
    "loop_gain_absorption": "design_space",
    "fractional_root_locus": "design_space",
    "loop_margins": "design_space",
    "match_poles": "design_space",
    "matched_gain": "design_space",
    "modal_damping_matrix": "design_space",
    "node0_waves": "design_space",
    "power_law_absorption": "design_space",
    "pulse_waves": "design_space",
    "rational_closed_loop": "design_space",
    "FreeEndIdentity": "free_end",
    "free_end_identity": "free_end",
    "s21_from_identity": "free_end",
    "ModeFit": "frf",
    "PeakReduction": "frf",
    "fit_mode": "frf",
    "grid_local_maxima": "frf",
    "half_power_damping": "frf",
    "identify_modes": "frf",
    "peak_reductions": "frf",
    "refine_peaks": "frf",
    "resonance_grid": "frf",
    "FractionalRoots": "stability",
    "NyquistResult": "stability",
    "PassivityResult": "stability",
    "RootScan": "stability",
    "fractional_root_scan": "stability",
    "fractional_roots": "stability",
    "nyquist_count": "stability",
    "passivity_check": "stability",
    "phase_bound": "stability",
    "return_difference": "stability",
    "modal_loss_damping": "stability",
    "StructurePassivity": "stability",
    "structure_passivity": "stability",
    "LossBracketedRoots": "stability",
    "loss_bracketed_roots": "stability",
    "AttenuationStudy": "studies",
    "lambda1_error": "validation",
    "noncollocated_receptance": "studies",
    "peak_attenuation_study": "studies",
}


__all__ = [
    "refine_peaks", "grid_local_maxima", "resonance_grid", "ModeFit", "fit_mode",
    "identify_modes", "half_power_damping", "PeakReduction", "peak_reductions",
    "viscous_damping", "undamped_frequencies", "receptance", "beam_state_space",
    "mechanical_energy", "displacement_field",
    "return_difference", "NyquistResult", "nyquist_count", "FractionalRoots",
    "fractional_roots", "RootScan", "fractional_root_scan",
    "phase_bound", "PassivityResult", "passivity_check",
    "modal_loss_damping", "StructurePassivity", "structure_passivity", "LossBracketedRoots",
    "loss_bracketed_roots",
    "lambda1_error", "AttenuationStudy", "peak_attenuation_study", "noncollocated_receptance",
    "EndAbsorption",
    "end_absorption",
    "law_absorption",
    "conjugate_matched_law",
    "loop_gain_absorption",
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
    "FreeEndIdentity",
    "free_end_identity",
    "s21_from_identity",
]


__getattr__, __dir__ = attach(__name__, _NAMES,
                              ("beam_model", "design_space", "free_end", "frf", "stability",
                               "studies"))
