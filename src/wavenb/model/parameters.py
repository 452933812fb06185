"""Physical parameters of a beam element and an elastic support, validated on construction.

No parameter has a default taken from the paper: the paper's example supplies its numbers in
:mod:`wavenb.paper`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_nonnegative, check_positive, check_real_array

__all__ = ["BeamParameters", "SupportParameters"]


@dataclass(frozen=True)
class BeamParameters:
    """Euler–Bernoulli beam element, validated on construction.

    Parameters
    ----------
    EI : float
        Bending rigidity in N m², positive.
    rhoA : float
        Mass per unit length in kg/m, positive.
    length : float
        Element length ``l`` in m, positive.
    eps : float
        Hysteretic loss factor ``ε`` (stiffness times ``1 + jε``), finite and non-negative.
    """

    EI: float
    rhoA: float
    length: float
    eps: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "EI", check_positive("EI", self.EI))
        object.__setattr__(self, "rhoA", check_positive("rhoA", self.rhoA))
        object.__setattr__(self, "length", check_positive("length", self.length))
        object.__setattr__(self, "eps", check_nonnegative("eps", self.eps))

    @property
    def complex_rigidity(self) -> complex:
        """``EI (1 + jε)``, the rigidity for ``ω > 0``."""
        return self.EI * (1.0 + 1j * self.eps)

    def wavenumber(self, omega: ArrayLike) -> NDArray[np.float64]:
        """Continuous Euler–Bernoulli wavenumber ``k = (ω² ρA / EI)^{1/4}`` (undamped)."""
        omega = check_real_array("omega", omega)
        return np.sqrt(np.abs(omega)) * (self.rhoA / self.EI) ** 0.25


@dataclass(frozen=True)
class SupportParameters:
    """Elastic support: deflection spring ``k1`` (N/m) and rotational spring ``k2`` (N m/rad)."""

    k1: float
    k2: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "k1", check_nonnegative("k1", self.k1))
        object.__setattr__(self, "k2", check_nonnegative("k2", self.k2))
