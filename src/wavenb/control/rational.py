"""Oustaloup's rational approximation of ``s^α`` and its state-space realisations.

One implementation serves both finite-dimensional models of the workbook (beyond the paper,
whose compensator ``P = g s^{3/2}`` of eq. 39 is irrational):

* :mod:`wavenb.statespace` realises ``g s^{3/2} ≈ g R_{1/2}(s) · s ω_f/(s + ω_f)`` for the
  closed-loop eigenvalues and the time simulation;
* :mod:`wavenb.synthesis` replaces each fractional power of the fitted scattering plant
  (eqs. 37–38) by ``R_α(s)`` for the state-space H∞ synthesis.

:func:`oustaloup` places the zeros and poles geometrically over the band, so ``R`` is real,
biproper, stable and minimum phase; :meth:`RationalApproximation.state_space` realises it as a
cascade of first-order sections (:func:`cascade`) and :meth:`RationalApproximation.realization`
in real diagonal (modal) form.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._optional import needs
from .._validation import as_frequencies, check_positive_int

__all__ = ["normalized_oustaloup", "RationalApproximation", "oustaloup", "cascade"]


@dataclass(frozen=True)
class RationalApproximation:
    """``R(s) = gain · Π_k (s + z_k)/(s + p_k)`` approximating ``s^α`` on a band.

    A finite-dimensional stand-in for the fractional powers of eqs. (37)–(39) (beyond the
    paper): :func:`oustaloup` builds it; calling it evaluates ``R(s)`` for any shape of complex
    ``s``.

    Parameters
    ----------
    alpha : float
        The approximated exponent.
    band : tuple of float
        ``(ω_b, ω_h)`` in rad/s, the approximation band.
    zeros : ndarray, shape (n,)
        Corner frequencies ``z_k > 0`` (the zeros are at ``−z_k``).
    poles : ndarray, shape (n,)
        Corner frequencies ``p_k > 0`` (the poles are at ``−p_k``).
    gain : float
        Real gain.

    Attributes
    ----------
    order : int
        Number of states (``n``).

    Examples
    --------
    >>> from wavenb.control import oustaloup
    >>> R = oustaloup(0.5, (1.0e-2, 1.0e6), 16)
    >>> R.order, R.is_interlaced()
    (16, True)
    >>> err = R.relative_error(np.array([1.0, 10.0, 100.0]))
    >>> bool(np.all(np.abs(err) < 1e-2))
    True
    >>> np.allclose(R(1j * 10.0) * R.inverse()(1j * 10.0), 1.0, rtol=1e-12, atol=0)
    True
    """

    alpha: float
    band: tuple[float, float]
    zeros: NDArray[np.float64]
    poles: NDArray[np.float64]
    gain: float

    @property
    def order(self) -> int:
        """Number of states."""
        return int(self.poles.size)

    def __call__(self, s: ArrayLike) -> NDArray[np.complex128]:
        """Evaluate ``R(s)`` (any shape of complex ``s``)."""
        s = np.asarray(s, dtype=complex)
        out = np.full(s.shape, self.gain, dtype=complex)
        for z, p in zip(self.zeros, self.poles, strict=True):
            out *= (s + z) / (s + p)
        return out

    def inverse(self) -> RationalApproximation:
        """``1/R(s)``, the approximation of ``s^{−α}`` (stable since ``R`` is minimum phase).

        Returns
        -------
        RationalApproximation
            Zeros and poles swapped, gain inverted, exponent ``−α``.
        """
        return RationalApproximation(-self.alpha, self.band, self.poles.copy(),
                                     self.zeros.copy(), 1.0 / self.gain)

    def relative_error(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """``R(jω) / (jω)^α − 1`` (complex: magnitude and phase error together).

        Parameters
        ----------
        omega : array_like
            Angular frequencies [rad/s], positive.

        Returns
        -------
        ndarray
            Complex relative error, the shape of ``omega``.
        """
        s = 1j * as_frequencies(omega)
        return self(s) / s**self.alpha - 1.0

    def normalized_at(self, omega: float) -> RationalApproximation:
        """The same corners with the gain set so that ``|R(jω)| = ω^α`` at ``omega`` (rad/s).

        With the geometric placement of :func:`oustaloup`, ``ω = √(ω_b ω_h)`` gives
        ``gain = ω_h^α`` in exact arithmetic; the two evaluations differ by round-off only.

        Parameters
        ----------
        omega : float
            The normalisation frequency [rad/s].

        Returns
        -------
        RationalApproximation
        """
        omega = float(omega)
        unit = np.abs(np.prod((1j * omega + self.zeros) / (1j * omega + self.poles)))
        return replace(self, gain=float(omega**self.alpha / unit))

    def is_interlaced(self) -> bool:
        """Whether the real zeros and poles strictly alternate along the negative axis.

        For ``0 < α < 1`` (zero first) the function is then an RL-type driving-point impedance,
        hence positive real; for ``−1 < α < 0`` an RC-type one.  Either way it is stable and
        minimum phase.  For ``|α| > 1`` the corners no longer alternate.

        Returns
        -------
        bool
        """
        first, second = ((self.zeros, self.poles) if self.alpha >= 0
                         else (self.poles, self.zeros))
        seq = np.empty(2 * first.size)
        seq[0::2], seq[1::2] = first, second
        return bool(np.all(seq > 0) and np.all(np.diff(seq) > 0))

    def sections(self) -> list[tuple[float, float, float, float]]:
        """First-order sections ``(s+z)/(s+p) = 1 + (z−p)/(s+p)``, without the gain.

        Returns
        -------
        list of tuple of float
            One ``(a, b, c, d) = (−p, 1, z − p, 1)`` per section, for :func:`cascade`.
        """
        return [(-p, 1.0, z - p, 1.0) for z, p in zip(self.zeros, self.poles, strict=True)]

    def state_space(self) -> Any:
        """Cascade of the first-order :meth:`sections` (well conditioned), with the gain.

        Returns
        -------
        control.StateSpace
            SISO realisation of ``R(s)`` (imports python-control).
        """
        with needs("a state-space realisation", "python-control", "control"):
            import control

        a, b, c, d = cascade(self.sections())
        return control.ss(a, b * self.gain, c, d * self.gain, name="oustaloup")

    def realization(self) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """Real diagonal (modal) state-space ``(A, B, C, D)``, symmetrically scaled.

        Partial fractions ``R(s) = gain + Σ_k r_k/(s + p_k)`` with
        ``r_k = gain Π_j (z_j − p_k) / Π_{j≠k} (p_j − p_k)`` (distinct real poles), realised
        with ``A = diag(−p_k)``, ``B_k = √|r_k|``, ``C_k = sign(r_k) √|r_k|`` so that input and
        output maps are of equal size.

        Returns
        -------
        A, B, C, D : ndarray
            Shapes ``(n, n)``, ``(n, 1)``, ``(1, n)``, ``(1, 1)``.

        Raises
        ------
        ValueError
            If two poles coincide.
        """
        p, z = self.poles, self.zeros
        if np.unique(p).size != p.size:
            raise ValueError("the modal realization needs distinct poles")
        diff = p[None, :] - p[:, None]  # p_j − p_k
        np.fill_diagonal(diff, 1.0)
        r = self.gain * np.prod(z[None, :] - p[:, None], axis=1) / np.prod(diff, axis=1)
        A = np.diag(-p)
        B = np.sqrt(np.abs(r))[:, None]
        C = (np.sign(r) * np.sqrt(np.abs(r)))[None, :]
        D = np.array([[self.gain]])
        return A, B, C, D


def oustaloup(alpha: float, band: tuple[float, float], order: int) -> RationalApproximation:
    """Oustaloup's recursive approximation of ``s^α`` on ``band = (ω_b, ω_h)`` rad/s.

    With ``n = order`` sections and ``r = ω_h/ω_b``, ``k = 1 … n``::

        z_k = ω_b r^{(2k − 1 − α)/(2n)},   p_k = ω_b r^{(2k − 1 + α)/(2n)},   gain = ω_h^α,

    i.e. the zeros and poles are spread geometrically over the band (for ``|α| > 1`` they
    no longer alternate, but the mean slope ``20 α`` dB/decade and the mean phase ``απ/2``
    are kept).  This gain makes ``|R(jω_c)| = ω_c^α`` at the band's geometric centre
    ``ω_c = √(ω_b ω_h)`` (see :meth:`RationalApproximation.normalized_at`).  The phase
    ripples around ``απ/2`` inside the band and goes to 0 outside it (``R`` rolls off to the
    constants ``R(0)`` and ``R(∞)``), so the approximation is accurate only well inside the
    band: use a band a decade or more wider than the frequencies that matter.  The result is
    real, stable and minimum phase; ``1/R`` is the approximation of ``s^{−α}`` with the same
    corners.  Accuracy inside the band improves with ``n`` per decade; see
    :meth:`RationalApproximation.relative_error`.  Beyond the paper: it makes the
    compensator of eq. (39) and the plant of eqs. (37)–(38) finite-dimensional.

    Parameters
    ----------
    alpha : float
        Exponent ``α``, finite and non-zero.
    band : tuple of float
        ``(ω_b, ω_h)`` [rad/s], ``0 < ω_b < ω_h``.
    order : int
        Number of zero/pole pairs ``n ≥ 1``.

    Returns
    -------
    RationalApproximation

    Raises
    ------
    ValueError
        A bad band, order or exponent, naming the parameter.

    Examples
    --------
    ``s^{3/2}`` (the compensator's power, eq. 39) to better than 2 % two decades inside the
    band, and the magnitude exact at its centre:

    >>> from wavenb.control import oustaloup
    >>> R = oustaloup(1.5, (1.0e-1, 1.0e5), 18)
    >>> err = R.relative_error(np.array([10.0, 100.0, 1000.0]))
    >>> bool(np.all(np.abs(err) < 0.02)), R.is_interlaced()
    (True, False)
    >>> print(f"{abs(R(1j * 100.0)) / 100.0**1.5:.6f}")
    1.000000
    """
    lo, hi = (float(b) for b in band)
    if not (0 < lo < hi and np.isfinite(hi)):
        raise ValueError(f"band must satisfy 0 < ω_b < ω_h, got {band!r}")
    order = check_positive_int("order", order)
    if not np.isfinite(alpha) or alpha == 0:
        raise ValueError(f"alpha must be finite and non-zero, got {alpha!r}")
    n = int(order)
    k = np.arange(1, n + 1)
    ratio = hi / lo
    zeros = lo * ratio ** ((2 * k - 1 - alpha) / (2 * n))
    poles = lo * ratio ** ((2 * k - 1 + alpha) / (2 * n))
    return RationalApproximation(float(alpha), (lo, hi), zeros, poles, hi**alpha)


def normalized_oustaloup(nu: float, band: tuple[float, float], n_pairs: int
                         ) -> RationalApproximation:
    """Oustaloup's approximation of ``s^ν``, ``0 < |ν| < 1``, on ``[ω_b, ω_h]`` (rad/s).

    :func:`oustaloup` with ``n_pairs`` zero/pole pairs, restricted to
    ``|ν| < 1``, where the corners interlace (:meth:`RationalApproximation.is_interlaced`),
    and its gain normalised at the band centre.  For ``k = 0 … n−1``:
    ``z_k = ω_b r^{(k + ½ − ν/2)/n}``, ``p_k = ω_b r^{(k + ½ + ν/2)/n}`` with ``r = ω_h/ω_b``.
    The phase ripples around ``νπ/2`` inside the band and goes to 0 outside it (``R`` is
    biproper: it rolls off to constants ``R(0)`` and ``R(∞)``).  The approximation is accurate
    only well inside the band; use a band a decade or more wider than the frequencies that
    matter.  It supplies the fractional part ``s^{1/2}`` of the compensator of eq. (39).

    Parameters
    ----------
    nu : float
        Exponent ``ν``, ``−1 < ν < 1``, non-zero.
    band : tuple of float
        ``(ω_b, ω_h)`` [rad/s], ``0 < ω_b < ω_h``.
    n_pairs : int
        Number of zero/pole pairs ``n ≥ 1``.

    Returns
    -------
    RationalApproximation
        Interlaced, stable and minimum phase.

    Raises
    ------
    ValueError
        If ``nu`` is outside ``(−1, 1)`` or zero, or the band or ``n_pairs`` is bad.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.control import normalized_oustaloup
    >>> R = normalized_oustaloup(0.5, (1e-2, 1e4), 12)
    >>> R.is_interlaced()
    True
    >>> err = R.relative_error(np.array([1.0, 10.0, 100.0]))
    >>> bool(np.all(np.abs(err) < 0.01))
    True
    """
    nu = float(nu)
    if not -1.0 < nu < 1.0:
        raise ValueError(f"nu must be in (-1, 1), got {nu!r}")
    # Gain normalised numerically at the centre (equal to ω_h^ν up to round-off); this
    # evaluation is the one the stored stability results were computed with.
    lo, hi = (float(b) for b in band)
    return oustaloup(nu, (lo, hi), n_pairs).normalized_at(np.sqrt(lo * hi))


def cascade(sections: Sequence[tuple[float, float, float, float]]
            ) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Series connection of SISO sections ``(a, b, c, d)`` (scalars), first section first.

    Section ``i`` is ``x_i' = a_i x_i + b_i w_{i−1}``, ``w_i = c_i x_i + d_i w_{i−1}`` with
    ``w_{−1}`` the input.  Used to realise the rational approximations of eq. (39)'s
    ``s^{3/2}`` without forming a polynomial (well conditioned).

    Parameters
    ----------
    sections : sequence of tuple of float
        ``(a, b, c, d)`` of each first-order section, in signal order.

    Returns
    -------
    A, B, C, D : ndarray
        Shapes ``(n, n)``, ``(n, 1)``, ``(1, n)``, ``(1, 1)`` of the chain, states in section
        order.

    Examples
    --------
    ``1/(s + 1)`` followed by ``2/(s + 2)`` is ``2/((s + 1)(s + 2))``, 1 at ``s = 0``:

    >>> from wavenb.control import cascade
    >>> A, B, C, D = cascade([(-1.0, 1.0, 1.0, 0.0), (-2.0, 1.0, 2.0, 0.0)])
    >>> A.tolist(), D.tolist()
    ([[-1.0, 0.0], [1.0, -2.0]], [[0.0]])
    >>> print(f"{(C @ np.linalg.solve(-A, B))[0, 0]:.6f}")
    1.000000
    """
    n = len(sections)
    a = np.zeros((n, n))
    b = np.zeros((n, 1))
    c = np.zeros((1, n))
    d_total = 1.0
    for i, (ai, bi, _ci, di) in enumerate(sections):
        # w_{i-1} = sum_j c_j (prod_{k=j+1}^{i-1} d_k) x_j + (prod_{k<i} d_k) input
        a[i, i] = ai
        for j in range(i):
            a[i, j] = bi * sections[j][2] * np.prod([sections[k][3] for k in range(j + 1, i)])
        b[i, 0] = bi * d_total
        d_total *= di
    for j in range(n):
        c[0, j] = sections[j][2] * np.prod([sections[k][3] for k in range(j + 1, n)])
    return a, b, c, np.array([[d_total]])
