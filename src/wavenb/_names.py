"""The names of ``import wavenb as wn``: the pipeline's verbs and value types, each mapped to
the subpackage that defines it (loaded on first use by :mod:`wavenb._lazy`).

At most 80 public names in ``dir(wn)``, subpackages included (``tests/test_public_face.py``
counts them and checks that each has a docstring and an example).  Every other public name
stays in its subpackage's ``__all__``: ``wn.waves.stop_bands``, ``wn.control.scan_gain``.
"""

NAMES: dict[str, str] = {
    # model: parameters, the element, the cells
    "BeamParameters": "model",
    "SupportParameters": "model",
    "FrameParameters": "model",
    "FECell": "model",
    "beam_cell": "model",
    "mass_matrix": "model",
    "stiffness_matrix": "model",
    "transfer_matrix": "model",
    "support_transfer_matrix": "model",
    "zigzag_cell": "model",
    # waves: the wave split of a cell and its transition
    "WaveDecomposition": "waves",
    "decompose": "waves",
    "element_waves": "waves",
    "fe_cell_waves": "waves",
    "real_jordan_pairs": "waves",
    "transition": "waves",
    # scattering: the boundaries, supports and two-ports
    "force_boundary": "scattering",
    "sensor_relation": "scattering",
    "free_end_relations": "scattering",
    "FreeEndRelations": "scattering",
    "BoundaryScattering": "scattering",
    "TwoPort": "scattering",
    "star": "scattering",
    "star_power": "scattering",
    "cell_two_port": "scattering",
    "junction_two_port": "scattering",
    # structures: chains of cells and the global FE that validates them
    "MultiSpanBeam": "structures",
    "FECellChain": "structures",
    "fe_receptance": "structures",
    "fe_face_receptance": "structures",
    "fe_matrices": "model",
    "FEMatrices": "model",
    "natural_frequencies": "structures",
    # control: compensators, the power-law model, the designs
    "Compensator": "control",
    "fractional_compensator": "control",
    "evaluate_compensator": "control",
    "PowerLaw": "control",
    "fit_power_law": "control",
    "FittedModel": "control",
    "analytic_design": "control",
    "Design": "control",
    "GeneralizedPlant": "control",
    "closed_loop_map": "control",
    "RationalApproximation": "control",
    "oustaloup": "control",
    "realisable_controller": "control",
    "RealisableController": "control",
    # analysis: the closed loop: responses, stability, damping
    "receptance": "analysis",
    "beam_state_space": "analysis",
    "viscous_damping": "analysis",
    "nyquist_count": "analysis",
    "NyquistResult": "analysis",
    "return_difference": "analysis",
    "fractional_roots": "analysis",
    "FractionalRoots": "analysis",
    "fractional_root_scan": "analysis",
    "RootScan": "analysis",
    "passivity_check": "analysis",
    "PassivityResult": "analysis",
    "refine_peaks": "analysis",
}
