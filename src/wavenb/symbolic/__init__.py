"""Symbolic derivation of the beam element and support matrices (eqs. 1–4, 28–30), with sympy.

This subpackage is the only part of :mod:`wavenb` that imports sympy:

- :mod:`wavenb.symbolic.derivation` derives the element and support matrices;
- :mod:`wavenb.symbolic.codegen` prints them into :mod:`wavenb.model._generated`, the
  closed-form numeric module the runtime uses;
- :mod:`wavenb.symbolic.design` derives the analytic compensator design of eq. (39).

Install the ``derive`` extra (``pip install wavenb[derive]``) to use it.
"""
