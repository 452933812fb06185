"""Dispersion of one element: pair invariants, stop bands and the departure from the
continuous beam (eqs. 8 and 28–29).

The reciprocal pairs of a ``4 × 4`` symplectic ``T`` are summarised by their pair cosines
``c = (λ + 1/λ)/2``; stop bands are where no pair propagates.  The comparison with the
continuous Euler–Bernoulli beam uses only its wavenumber ``k = (ω² ρA/EI)^{1/4}``, carried by
:class:`wavenb.model.BeamParameters`, so that this module does not depend on the reference.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies
from ..model.element import dimensionless_transfer_matrix
from ..model.parameters import BeamParameters

__all__ = [
    "pair_cosines",
    "stop_band_edges",
    "stop_bands",
    "fe_wavenumbers",
    "dispersion_error",
    "departure_frequency",
]

def pair_cosines(T: ArrayLike) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """``c = (λ + 1/λ)/2`` of the two reciprocal pairs of a ``4 × 4`` symplectic ``T``.

    ``det T = 1`` and the reciprocal pairing make the characteristic polynomial palindromic,
    ``λ⁴ − t₁λ³ + t₂λ² − t₁λ + 1`` with ``t₁ = tr T`` and ``t₂ = ½(t₁² − tr T²)``; dividing by
    ``λ²`` gives ``4c² − 2t₁c + t₂ − 2 = 0`` (eq. 8: each pair ``λ, 1/λ`` is one root ``c``).
    A pair propagates without decay iff its ``c`` is real with ``|c| ≤ 1`` (``c = cos kl``);
    it coalesces (``λ = 1/λ = ±1``, a stop-band edge) iff ``c = ±1``.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Transfer matrices with ``det T = 1`` and reciprocal eigenvalue pairs (any cell of
        eqs. 3–4, or the dimensionless ``T̂``; ``c`` is similarity invariant).

    Returns
    -------
    c_large, c_small : ndarray, shape (...)
        The root of larger and of smaller modulus (the evanescent and, below the first stop
        band, the propagating pair).

    Raises
    ------
    ValueError
        If ``T`` is not ``4 × 4``.

    Examples
    --------
    The cosines agree with the eigenvalues of the wave split, ``c = cos(arg λ1)`` for the
    propagating pair and ``c = cosh(log |λ2|)`` for the evanescent one:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> c_large, c_small = wn.waves.pair_cosines(wn.transfer_matrix(omega, beam))
    >>> print(np.round(c_small.real, 6), np.round(c_large.real, 6))
    [ 0.966656  0.683104 -0.834744] [1.033719 1.354357 6.403914]
    >>> waves = wn.element_waves(omega, beam)
    >>> bool(np.allclose(c_small, np.cos(np.angle(waves.lam1)), rtol=1e-9, atol=0))
    True
    >>> bool(np.allclose(c_large, np.cosh(np.log(np.abs(waves.lam2))), rtol=1e-9, atol=0))
    True
    """
    T = np.asarray(T, dtype=complex)
    if T.shape[-2:] != (4, 4):
        raise ValueError(f"pair_cosines needs 4 × 4 transfer matrices, got {T.shape}")
    t1 = np.trace(T, axis1=-2, axis2=-1)
    t2 = 0.5 * (t1**2 - np.trace(T @ T, axis1=-2, axis2=-1))
    root = np.sqrt(t1**2 - 4.0 * t2 + 8.0)
    sign = np.where(np.real(np.conj(t1) * root) >= 0, 1.0, -1.0)
    c_large = (t1 + sign * root) / 4.0
    c_small = (t2 - 2.0) / (4.0 * c_large)  # Vieta: c_large c_small = (t₂ − 2)/4
    return c_large, c_small


def _undamped_mu(omega: NDArray, beam: BeamParameters) -> NDArray:
    return omega**2 * beam.rhoA * beam.length**4 / beam.EI


def _omega_of_mu(mu: ArrayLike, beam: BeamParameters) -> NDArray:
    return np.sqrt(np.asarray(mu, dtype=float) * beam.EI / (beam.rhoA * beam.length**4))


def _edge_function(mu: float, sign: float) -> float:
    """``det(T̂(μ) − sign·I)`` of the undamped element (real for real ``μ``)."""
    t_hat = dimensionless_transfer_matrix(np.array(mu, dtype=complex))
    return float(np.real(np.linalg.det(t_hat - sign * np.eye(4))))


def stop_band_edges(beam: BeamParameters, f_max: float = 1e4, f_min: float = 1e-2,
                    points: int = 400) -> NDArray[np.float64]:
    """Frequencies (Hz) in ``(f_min, f_max)`` where an undamped reciprocal pair coalesces.

    The edges are the roots of ``det(T − I) = 0`` (``λ = 1``) and ``det(T + I) = 0``
    (``λ = −1``), i.e. of ``c = ±1`` in :func:`pair_cosines`; ``det`` is similarity
    invariant, so the dimensionless ``T̂(μ)`` with ``ε = 0`` is used, bracketed on a
    logarithmic grid and refined with Brent's method to full precision.  (A complex band,
    where the two ``c`` coalesce, does not occur for the Hermite element; :func:`stop_bands`
    checks the discriminant.)  ``μ = ω² ρA l⁴ / EI`` at the edges is the same for every
    Hermite element.  ``ω → 0`` is excluded: there all four eigenvalues tend to 1.

    Parameters
    ----------
    beam : BeamParameters
        The element (its ``eps`` is ignored).
    f_max : float, optional
        Upper end of the search band in Hz (default 1e4), finite.
    f_min : float, optional
        Lower end of the search band in Hz (default 1e-2), ``0 < f_min < f_max``.
    points : int, optional
        Points of the logarithmic bracketing grid (default 400); an edge pair closer than
        the grid spacing could be missed.

    Returns
    -------
    ndarray, shape (n_edges,)
        Edge frequencies in Hz, ascending.

    Raises
    ------
    ValueError
        If the band is not ``0 < f_min < f_max < ∞``.

    Examples
    --------
    At every edge a reciprocal pair coalesces, ``λ = ±1``, so ``det(T ∓ I)`` vanishes:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> edges = wn.waves.stop_band_edges(beam, f_max=1e4)
    >>> print([f"{f:.6g}" for f in edges])
    ['1482.35', '1633.47', '7485.49']
    >>> T = wn.transfer_matrix(2 * np.pi * edges, beam)
    >>> c_large, c_small = wn.waves.pair_cosines(T)
    >>> residual = np.minimum.reduce([abs(abs(c) - 1) for c in (c_large, c_small)])
    >>> bool(np.all(residual < 1e-9))
    True
    """
    from scipy.optimize import brentq

    if not (0 < f_min < f_max) or not np.isfinite(f_max):
        raise ValueError(f"need 0 < f_min < f_max < inf, got f_min={f_min!r}, f_max={f_max!r}")
    mu = _undamped_mu(2 * np.pi * np.geomspace(f_min, f_max, int(points)), beam)
    t_hat = dimensionless_transfer_matrix(mu.astype(complex))
    edges = []
    for sign in (1.0, -1.0):
        d = np.real(np.linalg.det(t_hat - sign * np.eye(4)))
        for i in np.flatnonzero(np.sign(d[1:]) * np.sign(d[:-1]) < 0):
            root = brentq(_edge_function, mu[i], mu[i + 1], args=(sign,),
                          xtol=1e-13 * mu[i], rtol=4 * np.finfo(float).eps, maxiter=200)
            edges.append(root)
    return np.sort(_omega_of_mu(np.array(edges, dtype=float), beam) / (2 * np.pi))


def stop_bands(beam: BeamParameters, f_max: float = 1e4, f_min: float = 1e-2
               ) -> list[tuple[float, float]]:
    """Stop bands (Hz) of the undamped element inside ``[f_min, f_max]``.

    Between consecutive :func:`stop_band_edges` the band type is constant; a band is a stop
    band when no pair has a real ``c`` with ``|c| ≤ 1`` (no undamped propagating wave).  A band
    reaching ``f_max`` is returned with upper limit ``f_max``.

    Parameters
    ----------
    beam : BeamParameters
        The element (its ``eps`` is ignored).
    f_max : float, optional
        Upper end of the band in Hz (default 1e4).
    f_min : float, optional
        Lower end of the band in Hz (default 1e-2), ``0 < f_min < f_max``.

    Returns
    -------
    list of (float, float)
        ``(lower, upper)`` limits of each stop band in Hz, ascending.

    Raises
    ------
    ValueError
        If the band is invalid, or a complex band (coalescing pair cosines) is found.

    Examples
    --------
    Inside a stop band even ``λ1`` decays:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> bands = wn.waves.stop_bands(beam, f_max=1e4)
    >>> print([(f"{lo:.6g}", f"{hi:.6g}") for lo, hi in bands])
    [('1482.35', '1633.47'), ('7485.49', '10000')]
    >>> inside = 2 * np.pi * np.sqrt(bands[0][0] * bands[0][1])
    >>> bool(abs(wn.element_waves(inside, beam).lam1) < 1.0 - 1e-3)
    True
    """
    edges = stop_band_edges(beam, f_max=f_max, f_min=f_min)
    limits = np.concatenate([[f_min], edges, [f_max]])
    mids = np.sqrt(limits[1:] * limits[:-1])
    c1, c2 = pair_cosines(dimensionless_transfer_matrix(
        _undamped_mu(2 * np.pi * mids, beam).astype(complex)))
    disc_ok = (np.abs(c1.imag) < 1e-9) & (np.abs(c2.imag) < 1e-9)
    if not np.all(disc_ok):
        raise ValueError("complex band (coalescing pair cosines) found; not handled")
    propagating = (np.abs(c1.real) <= 1) | (np.abs(c2.real) <= 1)
    bands = zip(limits[:-1], limits[1:], propagating, strict=True)
    return [(float(lo), float(hi)) for lo, hi, prop in bands if not prop]


@functools.lru_cache(maxsize=1)
def _first_edge_mu() -> float:
    """``μ = ω² ρA l⁴/EI`` at the first stop-band edge, the same for every Hermite element."""
    from scipy.optimize import brentq

    mu = np.geomspace(1e-2, 1e6, 600)
    t_hat = dimensionless_transfer_matrix(mu.astype(complex))
    roots = []
    for sign in (1.0, -1.0):
        d = np.real(np.linalg.det(t_hat - sign * np.eye(4)))
        i = np.flatnonzero(np.sign(d[1:]) * np.sign(d[:-1]) < 0)
        if i.size:
            roots.append(brentq(_edge_function, mu[i[0]], mu[i[0] + 1], args=(sign,),
                                xtol=1e-13 * mu[i[0]], rtol=4 * np.finfo(float).eps))
    return float(min(roots))


def fe_wavenumbers(omega: ArrayLike, beam: BeamParameters
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Wavenumbers (1/m) of the undamped element's propagating and evanescent waves.

    ``k_p l = arccos c_small`` and ``k_e l = arccosh c_large`` (:func:`pair_cosines`), so that
    ``λ1 = e^{−j k_p l}`` and ``λ2 = e^{−k_e l}``; the continuous beam has ``k_p = k_e = k``.
    Defined in the first pass band only (below the first stop-band edge, ``k_p l < π``).

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω > 0``, below the first stop-band edge.
    beam : BeamParameters
        The element (its ``eps`` is ignored).

    Returns
    -------
    k_p, k_e : ndarray
        Propagating and evanescent wavenumbers in 1/m, the shape of ``omega``.

    Raises
    ------
    ValueError
        For frequencies at or above the first stop-band edge, or ``ω ≤ 0``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0])
    >>> k_p, k_e = wn.waves.fe_wavenumbers(omega, beam)
    >>> print(np.round(k_p, 5), np.round(k_e, 5), np.round(beam.wavenumber(omega), 5))
    [0.64741 2.04698] [0.64741 2.04697] [0.64741 2.04729]
    >>> lam1 = wn.element_waves(omega, beam).lam1
    >>> bool(np.allclose(lam1, np.exp(-1j * k_p * beam.length), rtol=1e-9, atol=0))
    True
    """
    omega = as_frequencies(omega)
    mu = _undamped_mu(omega, beam)
    c_large, c_small = pair_cosines(dimensionless_transfer_matrix(mu.astype(complex)))
    c_small, c_large = c_small.real, c_large.real
    # The pair cosines alone cannot tell the first pass band from a later one (there they
    # give aliased wavenumbers), so the first edge is checked on μ itself.
    if (np.any(mu >= _first_edge_mu()) or np.any(c_small <= -1.0) or np.any(c_small > 1.0)
            or np.any(c_large < 1.0)):
        f_edge = float(_omega_of_mu(_first_edge_mu(), beam)) / (2 * np.pi)
        raise ValueError("omega: fe_wavenumbers is defined in the first pass band only, "
                         f"below the first stop-band edge at {f_edge:.6g} Hz")
    return np.arccos(c_small) / beam.length, np.arccosh(c_large) / beam.length


def dispersion_error(omega: ArrayLike, beam: BeamParameters
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Relative wavenumber errors ``k_p/k − 1`` and ``k_e/k − 1`` of the element (first band).

    ``k_p/k − 1`` is also the relative phase error of ``λ1`` against the continuous
    ``e^{−jkl}``.  For the Hermite cubic element both are ``O((kl)⁴)``.

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω > 0``, below the first stop-band edge.
    beam : BeamParameters
        The element (its ``eps`` is ignored).

    Returns
    -------
    propagating, evanescent : ndarray
        ``k_p/k − 1`` and ``k_e/k − 1`` (dimensionless), the shape of ``omega``.

    Raises
    ------
    ValueError
        As :func:`fe_wavenumbers`.

    Examples
    --------
    Ten times the frequency is ``√10`` times ``kl``, so about a hundred times the error:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> e_p, e_e = wn.waves.dispersion_error(2 * np.pi * np.array([10.0, 100.0]), beam)
    >>> print([f"{e:.3g}" for e in e_p], [f"{e:.3g}" for e in e_e])
    ['-1.56e-06', '-0.000153'] ['-1.56e-06', '-0.000159']
    >>> print(f"{e_p[1] / e_p[0]:.1f}")
    98.2
    """
    omega = as_frequencies(omega)
    k = beam.wavenumber(omega)
    k_p, k_e = fe_wavenumbers(omega, beam)
    return k_p / k - 1.0, k_e / k - 1.0


def departure_frequency(beam: BeamParameters, tolerance: float = 0.01,
                        wave: str = "either", points: int = 400) -> float:
    """Lowest frequency (Hz) where the element stops resembling the continuous beam.

    Criterion: the relative wavenumber error of :func:`dispersion_error` first reaches
    ``tolerance`` — for ``wave="propagating"`` the phase of ``λ1`` against ``e^{−jkl}``, for
    ``"evanescent"`` ``log λ2`` against ``−kl``, for ``"either"`` the larger of the two.  The
    first crossing is bracketed on a logarithmic grid below the first stop-band edge and
    refined by Brent's method.

    Parameters
    ----------
    beam : BeamParameters
        The element (its ``eps`` is ignored).
    tolerance : float, optional
        Relative wavenumber error in ``(0, 1)`` (default 0.01, one per cent).
    wave : {"either", "propagating", "evanescent"}, optional
        Which wave's error is compared with ``tolerance`` (default ``"either"``).
    points : int, optional
        Points of the logarithmic bracketing grid (default 400).

    Returns
    -------
    float
        Frequency in Hz.

    Raises
    ------
    ValueError
        If ``tolerance`` or ``wave`` is invalid, or the error stays below ``tolerance`` in the
        whole first pass band.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> f = wn.waves.departure_frequency(beam, tolerance=0.01)
    >>> print(f"{f:.2f} Hz")
    758.94 Hz
    >>> e_p, e_e = wn.waves.dispersion_error(2 * np.pi * f, beam)
    >>> print(f"{max(abs(e_p), abs(e_e)):.6f}")
    0.010000
    """
    from scipy.optimize import brentq

    if not (0 < tolerance < 1):
        raise ValueError(f"tolerance must lie in (0, 1), got {tolerance!r}")
    if wave not in ("either", "propagating", "evanescent"):
        raise ValueError(f"wave must be 'either', 'propagating' or 'evanescent', got {wave!r}")
    edge = stop_band_edges(beam)
    f_hi = edge[0] * (1 - 1e-9) if edge.size else 1e4
    f_lo = float(_omega_of_mu(1e-4, beam)) / (2 * np.pi)

    def excess(f_hz: ArrayLike) -> NDArray:
        e_p, e_e = dispersion_error(2 * np.pi * np.asarray(f_hz, dtype=float), beam)
        err = {"propagating": np.abs(e_p), "evanescent": np.abs(e_e),
               "either": np.maximum(np.abs(e_p), np.abs(e_e))}[wave]
        return err - tolerance

    grid = np.geomspace(f_lo, f_hi, int(points))
    above = np.flatnonzero(excess(grid) >= 0)
    if above.size == 0:
        raise ValueError(f"the {wave} wavenumber error stays below {tolerance} "
                         "in the first pass band")
    i = above[0]
    return float(brentq(lambda f: float(excess(np.array([f]))[0]), grid[i - 1], grid[i],
                        xtol=1e-12, rtol=1e-13))


