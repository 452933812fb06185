"""Studies beyond the paper: a parameter sweep of the closed loop and the non-collocated
sensor (the convergence of condensed cells against the reference is in
:mod:`wavenb.analysis.validation`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._memory import map_chunks
from .._validation import as_frequencies
from ..control.compensators import Compensator
from ..model.parameters import BeamParameters, SupportParameters
from ..structures import MultiSpanBeam, natural_frequencies

__all__ = ["AttenuationStudy", "peak_attenuation_study",
           "noncollocated_receptance"]


@dataclass(frozen=True)
class AttenuationStudy:
    """Result of :func:`peak_attenuation_study`, arrays indexed ``[k_index, n_index]``.

    Parameters
    ----------
    k_values : ndarray
        Support stiffnesses swept (``k1 = k2``) [N/m, N m/rad].
    n_values : ndarray
        Span counts swept.
    open_peak : ndarray
        ``max |y₀/f|`` over the band, open loop (at the natural frequencies) [m/N].
    closed_peak : ndarray
        ``max |y₀/f|`` over the band, closed loop (on a log grid plus the natural
        frequencies) [m/N].
    attenuation_db : ndarray
        ``20 log10(open_peak / closed_peak)``.
    mode_attenuation_min_db : ndarray
        Smallest per-mode attenuation ``20 log10 |H_open(f_r)| / |H_closed(f_r)|`` over the
        open-loop natural frequencies ``f_r`` in the band.
    mode_attenuation_median_db : ndarray
        The median of the same.
    modes : ndarray of int
        Number of natural frequencies in the band.

    Examples
    --------
    >>> from wavenb import paper
    >>> from wavenb.analysis import peak_attenuation_study
    >>> from wavenb.control import fractional_compensator
    >>> P = fractional_compensator(-2.3e3, 1.5)
    >>> study = peak_attenuation_study([paper.SUPPORT.k1], [2, 3], P,
    ...                                (1.0, 1.0e3), beam=paper.BEAM, grid_points=100)
    >>> study.attenuation_db.shape, study.modes.tolist()
    ((1, 2), [[2, 2]])
    >>> bool(np.all(study.attenuation_db > 100))  # ε = 1e-7: huge open-loop peaks
    True
    """

    k_values: NDArray[np.float64]
    n_values: NDArray[np.int64]
    open_peak: NDArray[np.float64]
    closed_peak: NDArray[np.float64]
    attenuation_db: NDArray[np.float64]
    mode_attenuation_min_db: NDArray[np.float64]
    mode_attenuation_median_db: NDArray[np.float64]
    modes: NDArray[np.int64]


def peak_attenuation_study(k_values: ArrayLike, n_values: ArrayLike, compensator: Compensator,
                           band_hz: tuple[float, float],
                           *, beam: BeamParameters, grid_points: int = 400, executor=None
                           ) -> AttenuationStudy:
    """Closed-loop peak attenuation of the free-end receptance over a parameter grid.

    For every support stiffness ``k1 = k2 = k`` and span count ``N`` the multispan beam of
    section 4 (:class:`~wavenb.structures.MultiSpanBeam`) is evaluated, open loop at the top
    of each resonance next to its FE natural frequencies in ``band_hz`` (the open-loop peaks of
    a lightly damped structure, located by a parabola through three points, so that their
    height does not depend on round-off in the natural frequencies) and closed loop
    (``u = P y₀ + f``) on ``grid_points`` log-spaced frequencies plus the natural
    frequencies.  Each structure is one batched wave-model evaluation over all its
    frequencies; the compensator is the same for every structure (the wave design of
    eq. 39 depends only on the actuated end cell).

    Parameters
    ----------
    k_values : array_like
        Support stiffnesses ``k`` (``k1 = k2 = k``).
    n_values : array_like of int
        Span counts ``N``.
    compensator : Compensator
        ``P(s)`` (e.g. :func:`wavenb.control.fractional_compensator`).
    band_hz : tuple of float
        ``(f_low, f_high)`` [Hz].
    beam : BeamParameters
        The span (keyword only).
    grid_points : int
        Points of the closed-loop log grid (default 400).
    executor : concurrent.futures.Executor, optional
        Where the structures are evaluated, one task per ``(k, N)`` (anything with
        ``submit`` returning futures: a ``ProcessPoolExecutor``, a
        ``dask.distributed.Client``); default in this process.  Each task is the same
        computation wherever it runs, so the numbers do not depend on it (with one BLAS
        thread per worker).  A process-based executor must be able to pickle
        ``compensator``: dask does for closures, ``ProcessPoolExecutor`` does not.

    Returns
    -------
    AttenuationStudy

    Examples
    --------
    The paper's beam with softer and stiffer supports; eight modes lie below 1 kHz either way:

    >>> from wavenb import paper
    >>> from wavenb.analysis import peak_attenuation_study
    >>> from wavenb.control import fractional_compensator
    >>> study = peak_attenuation_study([1.0e4, 1.0e5], [10], fractional_compensator(-2.3e3, 1.5),
    ...                                (1.0, 1.0e3), beam=paper.BEAM, grid_points=100)
    >>> study.modes.ravel().tolist(), bool(np.all(study.mode_attenuation_min_db > 100))
    ([8, 8], True)
    """
    ks = np.atleast_1d(np.asarray(k_values, dtype=float))
    ns = np.atleast_1d(np.asarray(n_values, dtype=int))
    lo, hi = band_hz
    grid = 2 * np.pi * np.logspace(np.log10(lo), np.log10(hi), int(grid_points))
    shape = (ks.size, ns.size)
    points = [(float(k), int(n), compensator, (lo, hi), grid, beam) for k in ks for n in ns]
    done = np.array(map_chunks(_attenuation_point, points, executor), dtype=float)
    op, cp, mmin, mmed, nm = (done[:, c].reshape(shape) for c in range(5))
    return AttenuationStudy(k_values=ks, n_values=ns, open_peak=op, closed_peak=cp,
                            attenuation_db=20 * np.log10(op / cp),
                            mode_attenuation_min_db=mmin, mode_attenuation_median_db=mmed,
                            modes=nm.astype(int))


def _attenuation_point(k: float, n: int, compensator: Compensator, band_hz: tuple[float, float],
                       grid: NDArray[np.float64], beam: BeamParameters
                       ) -> tuple[float, float, float, float, int]:
    """One structure of :func:`peak_attenuation_study`: ``(open peak, closed peak, smallest
    and median per-mode attenuation, modes in the band)`` (module level, so that an executor
    can pickle it)."""
    lo, hi = band_hz
    structure = MultiSpanBeam(n, beam, SupportParameters(k, k))
    fn = natural_frequencies(structure)
    fn = fn[(fn >= lo) & (fn <= hi)]
    w_modes = 2 * np.pi * fn
    omega = np.concatenate([w_modes, grid])
    wm = structure.waves(omega)
    h_open = np.abs(wm.receptance())
    h_closed = np.abs(wm.receptance(compensator))
    nm = fn.size
    if not nm:
        return float(np.max(h_open)), float(np.max(h_closed)), np.nan, np.nan, 0
    h_open[:nm] = _refined_peaks(structure, w_modes, beam.eps)
    per_mode = 20 * np.log10(h_open[:nm] / h_closed[:nm])
    return (float(np.max(h_open[:nm])), float(np.max(h_closed)), float(np.min(per_mode)),
            float(np.median(per_mode)), nm)


def _refined_peaks(structure: Any, w_modes: NDArray[np.float64], eps: float
                   ) -> NDArray[np.float64]:
    """Open-loop ``|y_0/f|`` at the top of each resonance next to the FE natural frequencies.

    A peak of a lightly damped mode is as narrow as its loss factor, ``η ε/2 ≤ ε/2`` relative,
    while the FE natural frequencies carry round-off of about ``1e-9`` relative for long, stiff
    chains (it differs between CPUs): evaluated at them, the peak heights of the ``ε = 1e-7``
    example differ between machines by a few per cent.  Near a peak ``1/|H|²`` is a parabola
    in ``ω`` (a Lorentzian), so one parabola through three points ``ω_n (1 + {−1, 0, 1} ε/2)``
    puts each mode at its top, where ``|H|`` is flat and its value no longer depends on
    round-off in ``ω_n``.  A vertex that falls outside the three points (a mode too close
    to another for one parabola) keeps the best of the three values.
    """
    d = max(float(eps), 1e-12) / 2
    offsets = np.array([-d, 0.0, d])
    w3 = (w_modes[:, None] * (1.0 + offsets[None, :])).ravel()
    h3 = np.abs(structure.waves(w3).receptance()).reshape(w_modes.size, 3)
    q = 1.0 / h3**2
    curv = q[:, 0] - 2 * q[:, 1] + q[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        x0 = 0.5 * d * (q[:, 0] - q[:, 2]) / curv
    inside = (curv > 0) & (np.abs(x0) <= d)
    best = h3.max(axis=1)
    if np.any(inside):
        w_top = w_modes[inside] * (1.0 + x0[inside])
        top = np.abs(structure.waves(w_top).receptance())
        best[inside] = np.maximum(top, best[inside])
    return best


def noncollocated_receptance(structure: Any, omega: ArrayLike, compensator: Any,
                             sensor_node: int) -> NDArray[np.complex128]:
    """Free-end ``y_0/f`` from the wave model with ``u = P y_s + f`` (sensor at node ``s``).

    With the open-loop receptances ``H_00 = y_0/f`` and ``H_s0 = y_s/f`` (force at node 0)
    from :meth:`wavenb.structures.FECellChainWaves.node_displacements`, ``y_s = H_s0 (P y_s + f)``
    gives ``y_0/f = H_00 / (1 − H_s0 P)``.  The paper's sensor at ``s ≠ n`` (eqs. 19–22).

    Parameters
    ----------
    structure : MultiSpanBeam
        The structure (anything with a ``waves(omega)`` wave model).
    omega : array_like
        Angular frequencies [rad/s].
    compensator : callable
        ``P(s)``.
    sensor_node : int
        Node ``s`` of the displacement sensor (0 is collocated).

    Returns
    -------
    ndarray
        Complex ``y_0/f`` [m/N], the shape of ``omega``.

    Examples
    --------
    With the sensor at node 0 it is the collocated closed loop of Figure 6:

    >>> from wavenb import paper
    >>> from wavenb.analysis import noncollocated_receptance
    >>> from wavenb.control import fractional_compensator
    >>> P = fractional_compensator(-2.3e3, 1.5)
    >>> omega = 2 * np.pi * np.logspace(0, 3, 5)
    >>> h = noncollocated_receptance(paper.beam(), omega, P, 0)
    >>> np.allclose(h, paper.beam().receptance(omega, P), rtol=1e-12, atol=0)
    True
    """
    omega = as_frequencies(omega)
    wm = structure.waves(omega)
    q = wm.node_displacements([0, int(sensor_node)])
    h00, hs0 = q[..., 0, 0], q[..., 1, 0]
    p = np.asarray(compensator(1j * omega), dtype=complex)
    return h00 / (1.0 - hs0 * p)
