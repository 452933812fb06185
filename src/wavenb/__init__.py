"""wavenb — a reproducible workbook for *A wave-based controller design for general flexible
structures*.

Modules follow the paper:

- :mod:`wavenb.symbolic` — sympy derivation of the element and support matrices (eqs. 1–4, 28–30)
- :mod:`wavenb.element` — their numeric, frequency-batched evaluation
- :mod:`wavenb.waves` — travelling waves and the real-Jordan form (eqs. 5–15)
- :mod:`wavenb.scattering` — scattering and sensor relations (eqs. 16–22, 32–36)
- :mod:`wavenb.structures` — the multispan beam, wave model and global FE model
- :mod:`wavenb.fit` — power-law models of the scattering data (eqs. 37–38)
- :mod:`wavenb.compensator` — the H∞ problem and the analytic design (eqs. 23–27, 39)
- :mod:`wavenb.rational` — Oustaloup's rational approximation of ``s^α`` (beyond the paper)
- :mod:`wavenb.continuous` — the continuous Euler–Bernoulli beam, for validation
- :mod:`wavenb.figures`, :mod:`wavenb.io` — figures and data files

State ordering throughout: ``[y, θ, V, M]`` (displacement, slope, shear force, bending
moment), with the internal-force sign of eq. (1).
"""

__version__ = "0.1.0"
