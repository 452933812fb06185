"""Physical parameters of a beam element and an elastic support, validated on construction.

No parameter has a default taken from the paper: the paper's example supplies its numbers in
:mod:`wavenb.paper`.
"""

from __future__ import annotations

import math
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
        Element length ``l`` in m, positive, and inside :meth:`length_range`: the range where
        every coefficient of the element's closed forms (eqs. 2–4, 28, 29) is a normal
        float64 number.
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
        positive, or ``eps`` is negative; if ``length`` lies outside :meth:`length_range`
        (or ``eps`` puts the loss parts out of range there), or ``EI``, ``rhoA`` and ``eps``
        leave no length at all.  The message names the parameter.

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
    >>> wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=1e-160)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: length = 1e-160 m is outside 1.78e-76 … 3.17e+76 m, ...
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
        low, high = self.length_range()
        if not low <= self.length <= high:
            free = _length_range(self.EI, self.rhoA, 0.0)
            if self.eps > 0 and free[0] <= self.length <= free[1]:  # the loss is to blame
                raise ValueError(
                    f"eps = {self.eps!r} is out of range: ε enters the element's closed "
                    f"forms (ε EI/l³, ε ρA l⁴/EI, …), which then overflow in "
                    f"float64 for length = {self.length!r} m (admissible lengths with this "
                    f"eps {low:.3g} … {high:.3g} m, without loss {free[0]:.3g} … "
                    f"{free[1]:.3g} m)")
            raise ValueError(
                f"length = {self.length!r} m is outside {low:.3g} … {high:.3g} m, the range "
                f"where the element's closed forms (l⁴, ρA l³, EI/l³, ρA l⁴/EI, …) neither "
                f"overflow nor underflow in float64 for EI = {self.EI!r} N m², "
                f"rhoA = {self.rhoA!r} kg/m, eps = {self.eps!r}")

    def length_range(self) -> tuple[float, float]:
        """The element lengths (m) for which the closed forms are normal float64 numbers.

        Every coefficient that the element's formulas evaluate before a frequency enters is
        a product ``c A l^k``: the powers ``l^k`` themselves (``k = 1 … 4``, in ``μ`` and
        ``S``), the mass entries ``ρA l^k`` (``k = 1, 2, 3``, eq. 28, ``c`` from ``1/140`` to
        ``13/35``), the stiffness entries ``EI' l^{-k}`` (``k = 1, 2, 3``, eq. 29, ``c`` from
        2 to 12, also the scaling ``S`` with ``c = 1``; ``EI'`` stands for ``EI`` and, if
        ``ε > 0``, ``ε EI``), ``1/l`` (in ``S``) and the frequency-parameter coefficient of
        ``μ = ω² ρA l⁴/(EI (1 + jε))``: ``ρA l⁴`` as evaluated, its real part ``ρA l⁴/EI``
        and, if ``ε > 0``, its imaginary part ``ε ρA l⁴/EI``.  The loss parts (``ε EI l^{-k}``,
        ``ε ρA l⁴/EI``) are bounded above only: their underflow costs at most the smallest
        normal number against the real part they go with.  Each must lie between the smallest normal
        float64 (``2.2e-308``) and the largest (``1.8e308``), with one binade spare for
        rounding: ``2 tiny ≤ c A l^k ≤ max/2``.  This gives ``k log l`` bounds, intersected
        here.

        Returns
        -------
        (float, float)
            The smallest and the largest admissible ``length``.

        Raises
        ------
        ValueError
            If ``EI``, ``rhoA`` and ``eps`` leave no admissible length (or make ``12 EI``
            overflow), naming them.

        Examples
        --------
        >>> low, high = BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4).length_range()
        >>> f"{low:.3g} {high:.3g}"
        '1.78e-76 3.17e+76'
        """
        return _length_range(self.EI, self.rhoA, self.eps)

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


def _length_range(EI: float, rhoA: float, eps: float) -> tuple[float, float]:
    """:meth:`BeamParameters.length_range` for validated ``EI``, ``rhoA``, ``eps``."""
    info = np.finfo(np.float64)
    log_low, log_high = math.log(2.0 * float(info.tiny)), math.log(float(info.max) / 2.0)
    log_ei, log_rhoa = math.log(EI), math.log(rhoA)
    # (smallest c, largest c, log A, k): the coefficient c A l^k, each bounded both ways
    terms = [(1.0, 1.0, 0.0, k) for k in (1, 2, 3, 4, -1)]
    terms += [(9 / 70, 13 / 35, log_rhoa, 1), (13 / 420, 11 / 210, log_rhoa, 2),
              (1 / 140, 1 / 105, log_rhoa, 3)]
    terms += [(1.0, 12.0, log_ei, -3), (1.0, 6.0, log_ei, -2), (2.0, 4.0, log_ei, -1)]
    # μ/ω² = ρA l⁴/EI' (evaluated as ρA l⁴, then divided): ρA l⁴ and its real part ρA l⁴/EI
    terms += [(1.0, 1.0, log_rhoa, 4), (1.0, 1.0, log_rhoa - log_ei, 4)]
    # The loss parts (imaginary parts ε times a real part above) must not overflow; their
    # underflow costs at most `tiny` against the real part, and is harmless.
    upper_only = []
    if eps > 0:
        log_eps = math.log(eps)
        upper_only += [(12.0, log_ei + log_eps, -3), (6.0, log_ei + log_eps, -2),
                       (4.0, log_ei + log_eps, -1), (1.0, log_rhoa + log_eps - log_ei, 4)]
    log_rigidities = [log_ei] + ([log_ei + math.log(eps)] if eps > 0 else [])
    low, high = -math.inf, math.inf
    for c_small, c_large, log_factor, k in terms:
        # log c + log A + k log l within [log_low, log_high]
        bound_small = (log_low - math.log(c_small) - log_factor) / k
        bound_large = (log_high - math.log(c_large) - log_factor) / k
        lo, hi = (bound_small, bound_large) if k > 0 else (bound_large, bound_small)
        low, high = max(low, lo), min(high, hi)
    for c_large, log_factor, k in upper_only:
        bound_large = (log_high - math.log(c_large) - log_factor) / k
        if k > 0:
            high = min(high, bound_large)
        else:
            low = max(low, bound_large)
    if max(log_rigidities) + math.log(12.0) > log_high or low > high:
        raise ValueError(
            f"EI = {EI!r} N m², rhoA = {rhoA!r} kg/m and eps = {eps!r} "
            "leave no element length for which the closed forms neither overflow nor "
            "underflow in float64")
    return math.exp(low), math.exp(high)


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
