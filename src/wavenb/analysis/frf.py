"""Frequency-response analysis: sharp peaks, refined grids, modal damping, peak reductions.

Used on the closed-loop responses of Figure 6, where the open-loop peaks are limited only by
the hysteretic damping ``ε = 1e-7`` and a plain grid would miss them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite, check_finite_array, check_int

__all__ = ["refine_peaks", "grid_local_maxima", "resonance_grid", "ModeFit", "fit_mode",
           "identify_modes", "half_power_damping", "PeakReduction", "peak_reductions"]


_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0


def refine_peaks(response: Callable[[NDArray[np.float64]], ArrayLike], f_guess: ArrayLike,
                 rel_halfwidth: float | ArrayLike, rtol: float = 1e-14, maxiter: int = 300
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Locate maxima of ``|H(f)|`` by golden-section search, all peaks at once.

    Each peak is searched in ``[f0 (1 − δ), f0 (1 + δ)]`` (``δ = rel_halfwidth``), in which
    ``|H|`` must be unimodal (choose ``δ`` below the distance to the next antiresonance);
    the search variable is ``log f``, so the tolerance is relative.  Needed for the open-loop
    peaks of Figure 6, whose width ``≈ ε f_n`` (``ε = 10⁻⁷``) no practical grid resolves.

    Parameters
    ----------
    response : callable
        ``H(f)`` for an array of frequencies in Hz (one call per iteration, vectorised).
    f_guess : array_like
        Initial peak frequencies, Hz.
    rel_halfwidth : float or array_like
        Relative half-width ``δ`` of each bracket, ``0 < δ < 1``.
    rtol : float
        Stop when every bracket is narrower than ``rtol`` (relative).
    maxiter : int
        Largest number of golden-section steps (default 300).

    Returns
    -------
    f_peak, h_peak : ndarray
        Peak frequencies (Hz) and ``|H|`` there.

    Raises
    ------
    ValueError
        If a guess is not positive or a half-width is outside ``(0, 1)``.

    Examples
    --------
    One mode, ``f_n = 10`` Hz, ``ζ = 0.01``: the peak is at ``f_n √(1 − 2ζ²)`` with height
    ``1/(2ζ√(1 − ζ²))``:

    >>> from wavenb.analysis import refine_peaks
    >>> def sdof(fn, zeta):  # receptance of one mode, normalised to 1 at f = 0
    ...     return lambda f: 1.0 / (1.0 - (f / fn) ** 2 + 2j * zeta * f / fn)
    >>> f_peak, h_peak = refine_peaks(sdof(10.0, 0.01), [9.9], 0.05)
    >>> print(f"{f_peak[0]:.6f} Hz, {h_peak[0]:.6f}")
    9.999000 Hz, 50.002500
    """
    f0 = np.atleast_1d(np.asarray(check_finite_array("f_guess", f_guess), dtype=float))
    delta = np.broadcast_to(
        np.asarray(check_finite_array("rel_halfwidth", rel_halfwidth), dtype=float), f0.shape)
    if np.any(f0 <= 0) or np.any(delta <= 0) or np.any(delta >= 1):
        raise ValueError("need f_guess > 0 and 0 < rel_halfwidth < 1")

    def mag(x: NDArray) -> NDArray:
        return np.abs(np.asarray(response(np.exp(x)))).reshape(x.shape)

    lo, hi = np.log(f0 * (1 - delta)), np.log(f0 * (1 + delta))
    x1 = hi - _GOLDEN * (hi - lo)
    x2 = lo + _GOLDEN * (hi - lo)
    m1, m2 = mag(x1), mag(x2)
    for _ in range(int(maxiter)):
        if np.all(hi - lo <= rtol):
            break
        left = m1 >= m2  # the maximum lies in [lo, x2]: drop (x2, hi]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        xn = np.where(left, hi - _GOLDEN * (hi - lo), lo + _GOLDEN * (hi - lo))
        mn = mag(xn)
        x1, x2, m1, m2 = (np.where(left, xn, x2), np.where(left, x1, xn),
                          np.where(left, mn, m2), np.where(left, m1, mn))
    x = 0.5 * (lo + hi)
    f_peak = np.exp(x)
    return f_peak, mag(x)


def grid_local_maxima(H: ArrayLike) -> NDArray[np.intp]:
    """Indices of strict interior local maxima of ``|H|`` on a grid.

    The first guesses for :func:`refine_peaks`.

    Parameters
    ----------
    H : array_like, shape (n,)
        Samples of a frequency response on an ascending grid.

    Returns
    -------
    ndarray of int
        Indices ``i`` with ``|H[i−1]| < |H[i]| > |H[i+1]|``.

    Examples
    --------
    >>> from wavenb.analysis import grid_local_maxima
    >>> grid_local_maxima([1.0, 3.0, 2.0, 2.0, 5.0, 4.0, 6.0]).tolist()
    [1, 4]
    """
    m = np.abs(np.asarray(check_finite_array("H", H)))
    return np.flatnonzero((m[1:-1] > m[:-2]) & (m[1:-1] > m[2:])) + 1


def resonance_grid(f_min: float, f_max: float, n_log: int, peaks: ArrayLike,
                   rel_width: float | ArrayLike,
                   offsets: ArrayLike = (0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0, 30.0, 100.0,
                                         300.0, 1000.0)) -> NDArray[np.float64]:
    """Log grid ``f_min … f_max`` (``n_log`` points, both ends) plus peaks and their vicinity.

    Around each peak ``f_p`` the points ``f_p (1 ± w k)`` are added for ``k`` in ``offsets``
    (``w = rel_width``, e.g. the loss factor: the half-power bandwidth of a hysteretic mode
    is ``≈ ε f_n``).  The result is ascending and unique, restricted to ``[f_min, f_max]``.
    The grid of the data file of Figure 6.

    Parameters
    ----------
    f_min : float
        Lowest frequency [Hz], positive.
    f_max : float
        Highest frequency [Hz].
    n_log : int
        Points of the log-spaced base grid, ``≥ 2``.
    peaks : array_like
        Peak frequencies [Hz] to refine around.
    rel_width : float or array_like
        Relative width ``w`` of each peak.
    offsets : array_like
        Multiples ``k`` of ``w`` at which points are added on each side.

    Returns
    -------
    ndarray
        Ascending unique frequencies [Hz].

    Raises
    ------
    ValueError
        If ``0 < f_min < f_max`` fails or ``n_log`` is not an integer ``≥ 2``.

    Examples
    --------
    >>> from wavenb.analysis import resonance_grid
    >>> f = resonance_grid(1.0, 100.0, 5, [10.0], 1e-3, offsets=(1.0, 10.0))
    >>> f.round(4).tolist()
    [1.0, 3.1623, 9.9, 9.99, 10.0, 10.01, 10.1, 31.6228, 100.0]
    """
    f_min = check_finite("f_min", f_min)
    f_max = check_finite("f_max", f_max)
    if not 0 < f_min < f_max:
        raise ValueError(f"f_min, f_max: need 0 < f_min < f_max, got {f_min!r}, {f_max!r}")
    n_log = check_int("n_log", n_log, minimum=2)
    peaks = np.atleast_1d(np.asarray(check_finite_array("peaks", peaks), dtype=float))
    w = np.broadcast_to(np.asarray(check_finite_array("rel_width", rel_width), dtype=float),
                        peaks.shape)
    k = np.asarray(check_finite_array("offsets", offsets), dtype=float)
    base = np.logspace(np.log10(f_min), np.log10(f_max), int(n_log))
    base[0], base[-1] = f_min, f_max
    near = peaks[:, None] * (1 + np.concatenate([-k, k])[None, :] * w[:, None])
    f = np.concatenate([base, peaks, near.ravel()])
    f = np.unique(f[(f >= f_min) & (f <= f_max)])
    return f


@dataclass(frozen=True)
class ModeFit:
    """A mode identified from an FRF by :func:`fit_mode`.

    Parameters
    ----------
    f_n : float
        Undamped natural frequency ``|p| / 2π`` of the identified pole ``p`` (Hz).
    zeta : float
        Damping ratio ``−Re p / |p|``.
    pole : complex
        The pole (rad/s), upper half plane.
    residual : float
        Relative rms misfit of the rational model over the band.
    n_points : int
        Number of samples in the fit band.
    order : int
        Denominator degree of the rational model.

    Examples
    --------
    >>> from wavenb.analysis import fit_mode
    >>> def sdof(fn, zeta):  # receptance of one mode, normalised to 1 at f = 0
    ...     return lambda f: 1.0 / (1.0 - (f / fn) ** 2 + 2j * zeta * f / fn)
    >>> f = np.linspace(8.0, 12.0, 201)
    >>> m = fit_mode(f, sdof(10.0, 0.01)(f), (8.0, 12.0), 10.0, order=2)
    >>> print(f"{m.f_n:.6f} Hz, zeta = {m.zeta:.6f}, {m.n_points} points")
    10.000000 Hz, zeta = 0.010000, 201 points
    """

    f_n: float
    zeta: float
    pole: complex
    residual: float
    n_points: int
    order: int


def fit_mode(f: ArrayLike, H: ArrayLike, band: tuple[float, float], f_target: float,
             order: int = 6, iterations: int = 20) -> ModeFit:
    """Natural frequency and damping ratio of a mode from a local rational fit of an FRF.

    Fits ``H(s) ≈ N(s) / D(s)`` in the band, ``deg N = deg D = order`` (even), ``D`` monic,
    real coefficients, ``s = jω`` scaled by the band centre, by linear least squares of
    ``N − H D ≈ 0`` (Levy) reweighted by ``1/|D|`` of the previous iterate
    (Sanathanan–Koerner).  The extra pole pairs absorb the neighbouring poles and zeros of a
    driving-point FRF; ``order = 2`` is the single-mode model
    ``(n0 + n1 s + n2 s²)/(s² + 2ζω_n s + ω_n²)``.  The pole in the upper half plane nearest
    to ``2π f_target`` (in modulus) is returned.  Used to read the closed-loop damping of the
    modes of Figure 6.

    Parameters
    ----------
    f : array_like
        Frequencies (Hz), 1-D.
    H : array_like
        Complex FRF at ``f``.
    band : (float, float)
        Fit band in Hz (at least ``2 order + 2`` samples).
    f_target : float
        The resonance to identify (e.g. the closed-loop peak frequency), Hz.
    order : int
        Even denominator degree (2, 4, 6, …).
    iterations : int
        Sanathanan–Koerner iterations.

    Returns
    -------
    ModeFit

    Raises
    ------
    ValueError
        Bad arguments, too few samples, or no complex pole pair in the fit.

    Examples
    --------
    Two modes; the default order 6 absorbs the neighbour and returns the damping exactly:

    >>> from wavenb.analysis import fit_mode
    >>> def sdof(fn, zeta):  # receptance of one mode, normalised to 1 at f = 0
    ...     return lambda f: 1.0 / (1.0 - (f / fn) ** 2 + 2j * zeta * f / fn)
    >>> f = np.linspace(5.0, 20.0, 301)
    >>> H = sdof(10.0, 0.01)(f) + 0.5 * sdof(30.0, 0.02)(f)
    >>> m = fit_mode(f, H, (5.0, 20.0), 10.0)
    >>> print(f"{m.f_n:.6f} Hz, zeta = {m.zeta:.6f}")
    10.000000 Hz, zeta = 0.010000
    """
    f = np.asarray(check_finite_array("f", f), dtype=float)
    H = np.asarray(check_finite_array("H", H), dtype=complex)
    if f.shape != H.shape or f.ndim != 1:
        raise ValueError("f and H must be 1-D arrays of the same length")
    order = check_int("order", order, minimum=2, even=True)
    lo, hi = (check_finite("band", x) for x in band)
    f_target = check_finite("f_target", f_target)
    sel = (f >= lo) & (f <= hi)
    if np.count_nonzero(sel) < 2 * order + 2:
        raise ValueError(f"band {band!r} holds {np.count_nonzero(sel)} samples, "
                         f"need {2 * order + 2}")
    w0 = 2 * np.pi * np.sqrt(lo * hi)
    s = 2j * np.pi * f[sel] / w0
    h = H[sel] / np.max(np.abs(H[sel]))
    weight = np.ones(s.shape)
    powers = np.stack([s**k for k in range(order + 1)], -1)
    for _ in range(int(iterations)):
        A = np.concatenate([powers, -h[:, None] * powers[:, :order]], -1) * weight[:, None]
        rhs = h * powers[:, order] * weight
        x, *_ = np.linalg.lstsq(np.concatenate([A.real, A.imag]),
                                np.concatenate([rhs.real, rhs.imag]), rcond=None)
        den_c = np.concatenate([x[order + 1:], [1.0]])  # ascending powers
        den = powers @ den_c
        weight = 1.0 / np.abs(den)
    num = powers @ x[: order + 1]
    residual = float(np.linalg.norm(num / den - h) / np.linalg.norm(h))
    poles = np.roots(den_c[::-1]) * w0
    poles = poles[poles.imag > 0]
    if poles.size == 0:
        raise ValueError("the fit has no complex pole pair in the band")
    p = complex(poles[np.argmin(np.abs(np.abs(poles) - 2 * np.pi * f_target))])
    return ModeFit(f_n=float(abs(p) / (2 * np.pi)), zeta=float(-p.real / abs(p)), pole=p,
                   residual=residual, n_points=int(np.count_nonzero(sel)), order=order)


def identify_modes(response: Callable[[NDArray[np.float64]], ArrayLike], f_peaks: ArrayLike,
                   rel_window: float = 0.1, n_points: int = 801, order: int = 6
                   ) -> list[ModeFit]:
    """:func:`fit_mode` of each peak on a dense local sample ``f_p (1 ± rel_window)``.

    The response is evaluated once for all windows (one vectorised call).

    Parameters
    ----------
    response : callable
        ``H(f)`` for an array of frequencies in Hz.
    f_peaks : array_like
        Peak frequencies [Hz].
    rel_window : float
        Relative half-width of each window, ``0 < rel_window < 1`` (default 0.1).
    n_points : int
        Samples per window (default 801).
    order : int
        Denominator degree of each fit (default 6).

    Returns
    -------
    list of ModeFit
        One per peak, in the order of ``f_peaks``.

    Raises
    ------
    ValueError
        If ``rel_window`` is outside ``(0, 1)``, or as :func:`fit_mode`.

    Examples
    --------
    >>> from wavenb.analysis import identify_modes
    >>> def sdof(fn, zeta):  # receptance of one mode, normalised to 1 at f = 0
    ...     return lambda f: 1.0 / (1.0 - (f / fn) ** 2 + 2j * zeta * f / fn)
    >>> def H(f):
    ...     return sdof(10.0, 0.01)(f) + 0.5 * sdof(30.0, 0.02)(f)
    >>> [f"{m.zeta:.4f}" for m in identify_modes(H, [10.0, 30.0], n_points=101)]
    ['0.0100', '0.0200']
    """
    fp = np.atleast_1d(np.asarray(check_finite_array("f_peaks", f_peaks), dtype=float))
    rel_window = check_finite("rel_window", rel_window)
    if not 0 < rel_window < 1:
        raise ValueError("rel_window must lie in (0, 1)")
    x = np.linspace(-rel_window, rel_window, int(n_points))
    grid = fp[:, None] * (1 + x[None, :])
    H = np.asarray(response(grid.ravel())).reshape(grid.shape)
    return [fit_mode(grid[k], H[k], (grid[k, 0], grid[k, -1]), fp[k], order)
            for k in range(fp.size)]


def half_power_damping(f: ArrayLike, H: ArrayLike, f_peak: float, h_peak: float) -> float:
    """Damping ratio ``ζ ≈ (f2 − f1) / (2 f_peak)`` from the half-power points of ``|H|``.

    ``f1 < f_peak < f2`` are where ``|H|`` first falls to ``h_peak / √2`` on either side
    (log-linear interpolation on the grid).  Returns ``nan`` if a side never falls that low.

    Parameters
    ----------
    f : array_like
        Ascending frequencies [Hz].
    H : array_like
        Frequency response at ``f``.
    f_peak : float
        Peak frequency [Hz] (:func:`refine_peaks`).
    h_peak : float
        ``|H|`` at the peak.

    Returns
    -------
    float
        ``ζ``, or ``nan``.

    Examples
    --------
    >>> from wavenb.analysis import half_power_damping, refine_peaks
    >>> def sdof(fn, zeta):  # receptance of one mode, normalised to 1 at f = 0
    ...     return lambda f: 1.0 / (1.0 - (f / fn) ** 2 + 2j * zeta * f / fn)
    >>> H = sdof(10.0, 0.01)
    >>> f_peak, h_peak = refine_peaks(H, [9.9], 0.05)
    >>> f = np.linspace(5.0, 15.0, 1001)
    >>> print(f"{half_power_damping(f, H(f), f_peak[0], h_peak[0]):.4f}")
    0.0100
    """
    f = np.asarray(check_finite_array("f", f), dtype=float)
    m = np.abs(np.asarray(check_finite_array("H", H)))
    target = float(h_peak) / np.sqrt(2.0)
    ip = int(np.searchsorted(f, f_peak))
    below = np.flatnonzero(m[:ip] < target)
    above = np.flatnonzero(m[ip:] < target) + ip
    if below.size == 0 or above.size == 0:
        return float("nan")
    i1, i2 = below[-1], above[0]

    def cross(i: int, j: int) -> float:
        lm = np.log(m[[i, j]])
        t = (np.log(target) - lm[0]) / (lm[1] - lm[0])
        return float(np.exp(np.log(f[i]) + t * (np.log(f[j]) - np.log(f[i]))))

    f1 = cross(i1, i1 + 1)
    f2 = cross(i2 - 1, i2)
    return (f2 - f1) / (2.0 * float(f_peak))


@dataclass(frozen=True)
class PeakReduction:
    """Open-loop resonance ``f_open`` and what the closed loop does there.

    ``at_peak_db = 20 log10(|H_open(f_open)| / |H_closed(f_open)|)``;
    ``peak_to_peak_db`` compares the open peak with the largest closed-loop ``|H|`` in the
    window ``window_hz`` around it (half-way, geometrically, to the neighbouring resonances).
    The numbers behind the peak reductions of Figure 6.

    Parameters
    ----------
    f_open : float
        Open-loop peak frequency [Hz].
    h_open : float
        ``|H_open(f_open)|``.
    h_closed_at_peak : float
        ``|H_closed(f_open)|``.
    h_closed_max : float
        Largest ``|H_closed|`` in the window.
    f_closed_max : float
        Where it occurs [Hz].
    at_peak_db : float
        Reduction at ``f_open`` [dB].
    peak_to_peak_db : float
        Open peak over closed maximum in the window [dB].
    window_hz : tuple of float
        The window ``(f_low, f_high)`` [Hz].

    Examples
    --------
    >>> from wavenb.analysis import PeakReduction
    >>> r = PeakReduction(10.0, 500.0, 10.0, 12.0, 9.5, 33.98, 32.40, (1.0, 100.0))
    >>> r.at_peak_db > r.peak_to_peak_db
    True
    """

    f_open: float
    h_open: float
    h_closed_at_peak: float
    h_closed_max: float
    f_closed_max: float
    at_peak_db: float
    peak_to_peak_db: float
    window_hz: tuple[float, float]


def peak_reductions(f: ArrayLike, H_open: ArrayLike, H_closed: ArrayLike,
                    f_peaks: ArrayLike) -> list[PeakReduction]:
    """Peak reduction in dB at each open-loop resonance ``f_peaks`` (grid must contain them).

    Parameters
    ----------
    f : array_like
        Ascending frequencies [Hz], containing every ``f_peaks`` exactly.
    H_open : array_like
        Open-loop response at ``f``.
    H_closed : array_like
        Closed-loop response at ``f``.
    f_peaks : array_like
        Open-loop resonances [Hz], ascending.

    Returns
    -------
    list of PeakReduction
        One per peak.

    Raises
    ------
    ValueError
        If the grid does not contain every peak frequency.

    Examples
    --------
    Raising the damping of a mode from ``ζ = 0.001`` to ``0.05`` lowers its peak by
    ``20 log10(50) ≈ 34`` dB:

    >>> from wavenb.analysis import peak_reductions
    >>> def sdof(fn, zeta):  # receptance of one mode, normalised to 1 at f = 0
    ...     return lambda f: 1.0 / (1.0 - (f / fn) ** 2 + 2j * zeta * f / fn)
    >>> f = np.unique(np.concatenate([np.geomspace(1.0, 100.0, 201), [10.0]]))
    >>> (r,) = peak_reductions(f, sdof(10.0, 0.001)(f), sdof(10.0, 0.05)(f), [10.0])
    >>> print(f"{r.at_peak_db:.2f} dB, {r.peak_to_peak_db:.2f} dB")
    33.98 dB, 33.98 dB
    """
    f = np.asarray(check_finite_array("f", f), dtype=float)
    mo = np.abs(np.asarray(check_finite_array("H_open", H_open)))
    mc = np.abs(np.asarray(check_finite_array("H_closed", H_closed)))
    fp = np.atleast_1d(np.asarray(check_finite_array("f_peaks", f_peaks), dtype=float))
    idx = np.searchsorted(f, fp)
    if np.any(idx >= f.size) or not np.allclose(f[np.minimum(idx, f.size - 1)], fp,
                                                rtol=1e-15, atol=0):
        raise ValueError("the grid must contain every peak frequency exactly")
    edges = np.sqrt(fp[1:] * fp[:-1])
    lo = np.concatenate([[f[0]], edges])
    hi = np.concatenate([edges, [f[-1]]])
    out = []
    for k, i in enumerate(idx):
        win = (f >= lo[k]) & (f <= hi[k])
        j = np.flatnonzero(win)[np.argmax(mc[win])]
        out.append(PeakReduction(
            f_open=float(fp[k]), h_open=float(mo[i]), h_closed_at_peak=float(mc[i]),
            h_closed_max=float(mc[j]), f_closed_max=float(f[j]),
            at_peak_db=float(20 * np.log10(mo[i] / mc[i])),
            peak_to_peak_db=float(20 * np.log10(mo[i] / mc[j])),
            window_hz=(float(lo[k]), float(hi[k]))))
    return out
