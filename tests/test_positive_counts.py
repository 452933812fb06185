"""Counts that must be positive integers go through one validator, which refuses 3.0 and True.

``_validation.check_positive_int`` is the one rule: a Python or NumPy integer ≥ 1.  The checks
it replaced (``int(n) != n``) accepted the float 3.0.
"""

from __future__ import annotations

import numpy as np
import pytest

from wavenb.control.powerlaw import round_exponent
from wavenb.control.rational import oustaloup
from wavenb.paper.explorer import ExplorerSettings
from wavenb.reference import continuous as cont

EI, RHOA, L = 2.0e6, 89.0, 0.4
OMEGA = 2 * np.pi * np.array([10.0, 50.0])

CALLS = {
    "n_spans": lambda v: cont.multispan_free_end_receptance(OMEGA, EI, RHOA, L, v, 1e5, 1e3),
    "n": lambda v: cont.multispan_natural_frequencies(EI, RHOA, L, 3, 1e5, 1e3, v),
    "denominator": lambda v: round_exponent(1.49, v),
    "order": lambda v: oustaloup(0.5, (1.0, 1e3), v),
    "n_spans ": lambda v: ExplorerSettings(gain=-1.0, k1=1e5, k2=1e3, n_spans=v),
}


@pytest.mark.parametrize("name", list(CALLS))
@pytest.mark.parametrize("bad", [3.0, True, 0, -2, "3"])
def test_positive_count_refused_naming_the_parameter(name, bad):
    with pytest.raises(ValueError, match=rf"^{name.strip()} must be a positive integer, got "):
        CALLS[name](bad)


@pytest.mark.parametrize("name", list(CALLS))
def test_positive_count_accepts_numpy_integers(name):
    CALLS[name](np.int64(3))


# Counts with another lower bound, or that must be even, go through the same rule
# (_validation.check_int): they refused 2.5 before, but accepted 3.0 (and p accepted True).
def _sdof(f):
    s = 2j * np.pi * f
    w = 2 * np.pi * 10.0
    return 1.0 / (s**2 + 0.02 * w * s + w**2)


_F = np.linspace(5.0, 15.0, 41)
BOUNDED = {
    "points": (lambda v: __import__("wavenb.cli", fromlist=["x"]).frequency_grid(1.0, 10.0, v),
               "an integer ≥ 2", [3.0, True, 1, "3"]),
    "n_log": (lambda v: __import__("wavenb.analysis", fromlist=["x"]).resonance_grid(
        1.0, 100.0, v, [10.0], 1e-3), "an integer ≥ 2", [3.0, True, 1, "3"]),
    "order": (lambda v: __import__("wavenb.analysis.frf", fromlist=["x"]).fit_mode(
        _F, _sdof(_F), (8.0, 12.0), 10.0, order=v), "an even integer ≥ 2", [2.0, 3, 0, True]),
    "p": (lambda v: __import__("wavenb.conventions", fromlist=["x"]).real_jordan_matrix(v),
          "a positive even integer", [2.0, 3, 0, True]),
}


@pytest.mark.parametrize("name", list(BOUNDED))
def test_bounded_and_even_counts_are_refused_naming_the_parameter(name):
    call, want, bads = BOUNDED[name]
    for bad in bads:
        with pytest.raises(ValueError, match=rf"^{name} must be {want}, got {bad!r}"):
            call(bad)
    call(np.int64(4))  # a NumPy integer is a count
