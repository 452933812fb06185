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
