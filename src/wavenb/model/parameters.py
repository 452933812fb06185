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
    eps : float, optional
        Hysteretic loss factor ``ε`` (dimensionless; the stiffness of eq. 29 is multiplied by
        ``1 + jε``), finite and non-negative.  Default 0 (undamped).

    Attributes
    ----------
    complex_rigidity : complex
        ``EI (1 + jε)`` in N m², the rigidity for ``ω > 0``.

    Raises
    ------
    ValueError
        If a parameter is not a finite number, or ``EI``, ``rhoA``, ``length`` is not
        positive, or ``eps`` is negative; the message names the parameter.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> ei = beam.complex_rigidity                   # EI (1 + jε)
    >>> print(f"{ei.real:.6g} + {ei.imag:.6g}j N m²")
    2e+06 + 0.2j N m²
    >>> k = beam.wavenumber(2 * np.pi * 100.0)      # continuous wavenumber at 100 Hz
    >>> print(f"k = {k:.6f} 1/m, k l = {k * beam.length:.6f}")
    k = 2.047293 1/m, k l = 0.818917
    >>> wn.BeamParameters(EI=-1.0, rhoA=89.0, length=0.4)
    Traceback (most recent call last):
    ...
    ValueError: EI must be positive, got -1.0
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
        """Continuous Euler–Bernoulli wavenumber ``k = (ω² ρA / EI)^{1/4}`` (undamped).

        Used to balance the state before the wave split and to compare the element with the
        continuous beam; the loss factor is ignored.

        Parameters
        ----------
        omega : array_like
            Angular frequency in rad/s, any shape real (the sign is ignored).

        Returns
        -------
        ndarray
            Wavenumber ``k`` in 1/m, the shape of ``omega``.
        """
        omega = check_real_array("omega", omega)
        return np.sqrt(np.abs(omega)) * (self.rhoA / self.EI) ** 0.25


@dataclass(frozen=True)
class SupportParameters:
    """Elastic support: a deflection spring and a rotational spring at one node (eq. 30).

    In the state ordering ``[y, θ, V, M]`` the support changes the shear force by ``−k1 y``
    and the bending moment by ``−k2 θ``
    (:func:`wavenb.model.support_transfer_matrix`).

    Parameters
    ----------
    k1 : float
        Deflection (translational) spring constant in N/m, finite and non-negative.
    k2 : float
        Rotational spring constant in N m/rad, finite and non-negative.

    Raises
    ------
    ValueError
        If ``k1`` or ``k2`` is negative or not a finite number; the message names it.

    Examples
    --------
    >>> import wavenb as wn
    >>> support = wn.SupportParameters(k1=1.0e5, k2=1.0e5)
    >>> support.k1, support.k2
    (100000.0, 100000.0)
    >>> wn.SupportParameters(k1=1.0e5, k2=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: k2 must be non-negative, got -1.0
    """

    k1: float
    k2: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "k1", check_nonnegative("k1", self.k1))
        object.__setattr__(self, "k2", check_nonnegative("k2", self.k2))
