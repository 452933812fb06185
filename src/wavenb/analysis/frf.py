"""Frequency-response analysis: sharp peaks, refined grids, modal damping, peak reductions.

Used on the closed-loop responses of Figure 6, where the open-loop peaks are limited only by
the hysteretic damping ``ε = 1e-7`` and a plain grid would miss them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite, check_finite_array

__all__ = ["refine_peaks", "grid_local_maxima", "resonance_grid", "ModeFit", "fit_mode",
           "identify_modes", "half_power_damping", "PeakReduction", "peak_reductions"]


_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0


def refine_peaks(response: Callable[[NDArray[np.float64]], ArrayLike], f_guess: ArrayLike,
                 rel_halfwidth: float | ArrayLike, rtol: float = 1e-14, maxiter: int = 300
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Locate maxima of ``|H(f)|`` by golden-section search, all peaks at once.

    Each peak is searched in ``[f0 (1 − δ), f0 (1 + δ)]`` (``δ = rel_halfwidth``), in which
    ``|H|`` must be unimodal (choose ``δ`` below the distance to the next antiresonance);
    the search variable is ``log f``, so the tolerance is relative.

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

    Returns
    -------
    f_peak, h_peak : ndarray
        Peak frequencies (Hz) and ``|H|`` there.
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
    """Indices of strict interior local maxima of ``|H|`` on a grid."""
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
    """
    f_min = check_finite("f_min", f_min)
    f_max = check_finite("f_max", f_max)
    if not 0 < f_min < f_max or int(n_log) != n_log or n_log < 2:
        raise ValueError("need 0 < f_min < f_max and an integer n_log >= 2")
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

    Attributes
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
    order : int
        Denominator degree of the rational model.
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
    to ``2π f_target`` (in modulus) is returned.

    Parameters
    ----------
    f, H : array_like
        Frequencies (Hz) and complex FRF.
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
    """
    f = np.asarray(check_finite_array("f", f), dtype=float)
    H = np.asarray(check_finite_array("H", H), dtype=complex)
    if f.shape != H.shape or f.ndim != 1:
        raise ValueError("f and H must be 1-D arrays of the same length")
    if int(order) != order or order < 2 or order % 2:
        raise ValueError(f"order must be an even integer >= 2, got {order!r}")
    order = int(order)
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
    """Peak reduction in dB at each open-loop resonance ``f_peaks`` (grid must contain them)."""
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
