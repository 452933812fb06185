"""A realisable stand-in for the compensator ``P = g s^{3/2}`` of eq. (39) (beyond the paper).

The paper's compensator is irrational and its gain grows as ``ω^{3/2}`` without bound, which no
actuator follows.  :func:`realisable_controller` builds the finite-order controller::

    P̂(s) = g · s · R(s) · A(s),     R ≈ s^{1/2} (Oustaloup, :func:`~wavenb.control.oustaloup`),
                                      A(s) = ω_a / (s + ω_a)   or   ω_a² / (s² + 2 ζ_a ω_a s + ω_a²)

with ``A`` a first- or second-order actuator roll-off of bandwidth ``ω_a``.  The controller's
velocity impedance ``Z = −P̂/s = |g| R A`` (``g < 0``) has the phase of ``s^{1/2}`` (``+π/4``)
plus that of ``A``.  With the first-order roll-off it stays inside ``±π/2`` at every frequency
(about ``−π/4`` above ``ω_a`` while ``R`` follows ``s^{1/2}``, tending to ``−π/2`` above ``R``'s
band): a passive damper.  The second-order roll-off lags by up to ``π``, ``Z`` loses positive
realness above ``ω_a``, and stability then depends on the structure's own damping.  Read through
the collocated velocity ``v_0 = s y_0`` the controller is ``u = K_v(s) v_0`` with ``K_v = g R A``
strictly proper, so the state-space realisation
(:meth:`RealisableController.velocity_realization`) has no
feed-through and no realised differentiator.  The module needs NumPy only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite, check_positive, check_positive_int
from .rational import RationalApproximation, cascade, oustaloup

__all__ = ["RealisableController", "realisable_controller"]


@dataclass(frozen=True)
class RealisableController:
    """``P̂(s) = g s R(s) A(s)``: eq. (39) with a rational ``s^{1/2}`` and an actuator roll-off.

    Parameters
    ----------
    gain : float
        ``g`` of eq. (39) [N/m · s^{3/2}].
    fractional : RationalApproximation
        ``R(s) ≈ s^{1/2}`` on its band.
    bandwidth : float
        Actuator corner ``ω_a`` [rad/s]; ``inf`` means no roll-off (``A = 1``).
    damping : float
        Damping ratio ``ζ_a`` of the second-order roll-off.
    rolloff_order : int
        1 or 2.

    Attributes
    ----------
    order : int
        Number of states of :meth:`velocity_realization`.

    Examples
    --------
    >>> from wavenb.control.realisable import realisable_controller
    >>> P = realisable_controller(-1.0e3, 2 * np.pi * 2.0e3)
    >>> P.order  # 10 Oustaloup pairs over five decades, 2 roll-off states
    12
    >>> w = 2 * np.pi * np.array([10.0, 100.0])
    >>> ratio = P(1j * w) / (-1.0e3 * (1j * w) ** 1.5)
    >>> print(np.round(np.abs(ratio), 3), np.round(np.degrees(np.angle(ratio)), 1))
    [1. 1.] [-1.  -4.2]
    """

    gain: float
    fractional: RationalApproximation
    bandwidth: float
    damping: float
    rolloff_order: int = 2

    @property
    def order(self) -> int:
        """Number of states of the velocity-input realisation."""
        return self.fractional.order + (0 if np.isinf(self.bandwidth) else self.rolloff_order)

    def actuator(self, s: ArrayLike) -> NDArray[np.complex128]:
        """The roll-off ``A(s)``: ``ω_a/(s + ω_a)`` or ``ω_a²/(s² + 2ζ_a ω_a s + ω_a²)``.

        1 without a bandwidth.

        Parameters
        ----------
        s : array_like
            Laplace variable, any shape.

        Returns
        -------
        ndarray
            Complex ``A(s)``, the shape of ``s``.
        """
        s = np.asarray(s, dtype=complex)
        if np.isinf(self.bandwidth):
            return np.ones_like(s)
        wa = self.bandwidth
        if self.rolloff_order == 1:
            return wa / (s + wa)
        return wa * wa / (s * s + 2.0 * self.damping * wa * s + wa * wa)

    def __call__(self, s: ArrayLike) -> NDArray[np.complex128]:
        """Evaluate ``P̂(s) = g s R(s) A(s)`` (any shape of complex ``s``)."""
        s = np.asarray(s, dtype=complex)
        return self.gain * s * self.fractional(s) * self.actuator(s)

    def velocity_realization(self) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """Real ``(A, B, C, D)`` of ``K_v(s) = P̂(s)/s = g R(s) A(s)``, input ``v_0``, output ``u``.

        The roll-off (one state, or two in controllable form) comes first, then the first-order
        sections of ``R`` (:func:`~wavenb.control.cascade`); ``D = 0`` when there is a
        roll-off (``K_v`` strictly proper).

        Returns
        -------
        A, B, C, D : ndarray
            Shapes ``(n, n)``, ``(n, 1)``, ``(1, n)``, ``(1, 1)`` with ``n`` = :attr:`order`.
        """
        a2, b2, c2, d2 = cascade(self.fractional.sections())
        c2, d2 = c2 * self.gain * self.fractional.gain, d2 * self.gain * self.fractional.gain
        if np.isinf(self.bandwidth):
            return a2, b2, c2, d2
        wa, za = self.bandwidth, self.damping
        if self.rolloff_order == 1:
            a1, b1, c1 = np.array([[-wa]]), np.array([[1.0]]), np.array([[wa]])
        else:
            a1 = np.array([[0.0, 1.0], [-wa * wa, -2.0 * za * wa]])
            b1 = np.array([[0.0], [1.0]])
            c1 = np.array([[wa * wa, 0.0]])
        n1, n2 = a1.shape[0], a2.shape[0]
        A = np.zeros((n1 + n2, n1 + n2))
        A[:n1, :n1] = a1
        A[n1:, :n1] = b2 @ c1
        A[n1:, n1:] = a2
        B = np.vstack([b1, np.zeros((n2, 1))])
        C = np.hstack([d2 @ c1, c2])
        return A, B, C, np.zeros((1, 1))


def realisable_controller(gain: float, bandwidth: float, damping: float = 1.0 / np.sqrt(2.0),
                          band: tuple[float, float] | None = None,
                          pairs_per_decade: float = 2.0, rolloff_order: int = 2
                          ) -> RealisableController:
    """Finite-order ``P̂ = g s R(s) A(s)`` for ``P = g s^{3/2}`` of eq. (39), with a bandwidth.

    ``R ≈ s^{1/2}`` is Oustaloup's approximation (:func:`~wavenb.control.oustaloup`) on
    ``band``, normalised at its centre; ``A`` is a roll-off of order ``rolloff_order`` at
    ``bandwidth``.

    Parameters
    ----------
    gain : float
        ``g`` [N/m · s^{3/2}]; ``g < 0`` extracts power (eq. 39).
    bandwidth : float
        Actuator corner ``ω_a`` [rad/s], positive (``np.inf`` for no roll-off).
    damping : float, optional
        ``ζ_a`` of the roll-off (default ``1/√2``, a Butterworth corner).
    band : tuple of float, optional
        ``(ω_b, ω_h)`` [rad/s] of ``R``; default from ``ω_a / 10⁴`` to ``10 ω_a`` (two decades
        below 1 Hz for a kHz actuator, and past the roll-off).
    pairs_per_decade : float, optional
        Zero/pole pairs per decade of ``band`` (default 2).
    rolloff_order : int, optional
        1 (passive for ``g < 0``) or 2 (default, an actuator resonance).

    Returns
    -------
    RealisableController

    Raises
    ------
    ValueError
        A non-finite gain, a non-positive bandwidth, damping or band, naming the parameter.

    Examples
    --------
    >>> from wavenb.control.realisable import realisable_controller
    >>> P = realisable_controller(-2.0e3, 2 * np.pi * 3.0e3, band=(1.0, 1.0e5))
    >>> P.fractional.order, P.order
    (10, 12)
    >>> A, B, C, D = P.velocity_realization()
    >>> s = 2j * np.pi * 50.0
    >>> Kv = (C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B))[0, 0]
    >>> bool(np.isclose(Kv * s, P(s), rtol=1e-10, atol=0))
    True
    >>> P1 = realisable_controller(-2.0e3, 2 * np.pi * 3.0e3, band=(1.0, 1.0e5), rolloff_order=1)
    >>> Z = -P1(1j * np.geomspace(1.0, 1.0e7, 500)) / (1j * np.geomspace(1.0, 1.0e7, 500))
    >>> bool(np.all(Z.real > 0))  # first-order roll-off: a passive damper at every frequency
    True
    """
    g = check_finite("gain", gain)
    if not (np.isinf(bandwidth) and bandwidth > 0):
        check_positive("bandwidth", bandwidth)
    zeta = check_positive("damping", damping)
    if band is None:
        if np.isinf(bandwidth):
            raise ValueError("band must be given when bandwidth is infinite")
        band = (bandwidth * 1e-4, bandwidth * 10.0)
    lo, hi = (check_positive("band", b) for b in band)
    if not lo < hi:
        raise ValueError(f"band must satisfy 0 < ω_b < ω_h, got {band!r}")
    if rolloff_order not in (1, 2) or isinstance(rolloff_order, bool):
        raise ValueError(f"rolloff_order must be 1 or 2, got {rolloff_order!r}")
    ppd = check_positive("pairs_per_decade", pairs_per_decade)
    order = check_positive_int("pairs_per_decade", max(1, int(round(ppd * np.log10(hi / lo)))))
    R = oustaloup(0.5, (lo, hi), order).normalized_at(np.sqrt(lo * hi))
    return RealisableController(g, R, float(bandwidth), zeta, int(rolloff_order))
