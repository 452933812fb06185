"""The design space of ``P = g s^{3/2}`` beyond the paper's H∞ criterion (eqs. 23–27, 39).

The paper picks ``g`` by one criterion.  This module measures what a gain does:

- :func:`end_absorption` — the share of an incident propagating wave's power that the
  controlled end absorbs and the share it reflects (wave model, eqs. 33–36), against ``g`` and
  frequency, with an energy balance;
- :func:`matched_gain` — the closed-form gain of the largest absorption for the power-law end
  of eqs. (37)–(38), and :func:`power_law_absorption` its absorption curve;
- :func:`fractional_root_locus` — exact closed-loop poles (``w = s^{1/2}``, as
  :func:`~wavenb.analysis.fractional_roots`) batched over gains, with damping ratios;
- :func:`best_damping_gain` — the gain that maximises the smallest damping ratio of chosen modes;
- :func:`control_effort` — ``u/f`` and ``u/y`` of the closed loop;
- :func:`rational_closed_loop` and :func:`loop_margins` — eigenvalues of the FE beam with a
  state-space controller, and the margins of a loop; :func:`critical_modal_damping` — the
  structural damping a non-passive controller needs;
- :func:`node0_waves` and :func:`pulse_waves` — incident and reflected waves at the actuator,
  in frequency and, by inverse FFT, in time.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._memory import map_chunks
from .._validation import (
    as_frequencies,
    check_finite,
    check_finite_array,
    check_positive,
    check_positive_int,
)
from ..conventions import Q_TILDE, Q_TILDE_INV, time_averaged_power
from ..model import BeamParameters
from ..model.global_fe import FEMatrices, fe_matrices
from ..scattering import SHEAR, force_boundary, propagating_band, sensor_relation
from ..structures.chain import MultiSpanBeam
from ..waves import element_waves
from .stability import fractional_root_scan

__all__ = [
    "EndAbsorption", "end_absorption", "law_absorption", "conjugate_matched_law",
    "loop_gain_absorption", "matched_gain", "power_law_absorption",
    "RootLocus", "fractional_root_locus", "best_damping_gain",
    "ControlEffort", "control_effort",
    "rational_closed_loop", "match_poles", "modal_damping_matrix", "critical_modal_damping",
    "LoopMargins", "loop_margins",
    "Node0Waves", "node0_waves", "PulseWaves", "pulse_waves",
]


def _gains(gains: ArrayLike) -> NDArray[np.float64]:
    g = np.atleast_1d(np.asarray(check_finite_array("gains", gains), dtype=float))
    if g.ndim != 1:
        raise ValueError(f"gains must be one-dimensional, got shape {g.shape}")
    return g


# ------------------------------------------------------------------------------------------
# Absorbed and reflected power at the controlled end
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class EndAbsorption:
    """Power balance of an incident propagating wave at the controlled end (:func:`end_absorption`).

    Parameters
    ----------
    omega : ndarray, shape (nf,)
        Angular frequencies [rad/s].
    gains : ndarray, shape (ng,)
        Gains ``g`` of ``P = g s^α`` (NaN for laws given by their values,
        :func:`law_absorption`).
    reflection : ndarray, shape (ng, nf)
        Complex ``r11``: reflected propagating amplitude per unit incident one (complex
        wave basis, eigenvectors scaled to ``y = 1``).
    reflected : ndarray, shape (ng, nf)
        Reflected propagating power over incident power, ``|r11|² p_b1/|p_a1|``.
    absorbed : ndarray, shape (ng, nf)
        Power the actuator takes out, ``−½ Re(u · conj(jω y_0))``, over incident power.
    propagating : ndarray of bool, shape (nf,)
        Where the element carries a propagating wave (outside, the fractions mean nothing
        and are NaN).

    Attributes
    ----------
    balance : ndarray, shape (ng, nf)
        ``absorbed + reflected − 1``: zero for a lossless element.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb.analysis.design_space import end_absorption
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=0.0)
    >>> res = end_absorption(2 * np.pi * np.array([10.0, 100.0]), beam, [0.0, -770.0], 1.5)
    >>> print(np.round(res.absorbed, 3))  # free end: nothing; matched gain: one half
    [[0.  0. ]
     [0.5 0.5]]
    >>> bool(np.max(np.abs(res.balance)) < 1e-9)
    True
    """

    omega: NDArray[np.float64]
    gains: NDArray[np.float64]
    reflection: NDArray[np.complex128]
    reflected: NDArray[np.float64]
    absorbed: NDArray[np.float64]
    propagating: NDArray[np.bool_]

    @property
    def balance(self) -> NDArray[np.float64]:
        """``absorbed + reflected − 1`` (zero for a lossless element)."""
        return self.absorbed + self.reflected - 1.0


def end_absorption(omega: ArrayLike, beam: BeamParameters, gains: ArrayLike,
                   exponent: float) -> EndAbsorption:
    """Absorbed and reflected shares of an incident propagating wave's power, batched over ``g``, ω.

    The free end of the element chain (eqs. 33–36: ``b̃ = S̃ ã + V u``, ``y_0 = J ã + G u``)
    is closed by ``u = g s^α y_0``.  A unit propagating wave ``a = [1, 0]`` (complex basis)
    arrives; the reflected amplitudes are ``b = Q̃ S̃_cl Q̃⁻¹ a``.  Each wave's power per unit
    amplitude is :func:`~wavenb.conventions.time_averaged_power` of its eigenvector, so the
    reflected share is ``|r11|² p_b1/|p_a1|`` (an evanescent wave alone carries none).  The
    absorbed share is computed independently from the actuator, ``−½ Re(u conj(jω y_0))``,
    so ``absorbed + reflected = 1`` checks the whole chain for a lossless element.

    Parameters
    ----------
    omega : array_like, shape (nf,)
        Angular frequencies [rad/s], positive.
    beam : BeamParameters
        The element (use ``eps = 0`` for the exact balance).
    gains : array_like, shape (ng,)
        Gains ``g`` [N/m · s^{−α}].
    exponent : float
        ``α`` of ``P = g s^α`` (the paper's is ``wavenb.paper.COMPENSATOR_EXPONENT``).

    Returns
    -------
    EndAbsorption

    Raises
    ------
    ValueError
        Bad frequencies, gains or exponent, naming the parameter.

    Examples
    --------
    The paper's criterion (``g ≈ −2305``, loop gain ``γ g ≈ −3``) reflects about five
    eighths of the power:

    >>> import wavenb as wn
    >>> from wavenb.analysis.design_space import end_absorption
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=0.0)
    >>> res = end_absorption(2 * np.pi * np.array([20.0]), beam, [-2305.0], 1.5)
    >>> print(f"{res.reflected[0, 0]:.3f} reflected, {res.absorbed[0, 0]:.3f} absorbed")
    0.624 reflected, 0.376 absorbed
    """
    omega = as_frequencies(omega)
    if omega.ndim != 1:
        raise ValueError(f"omega must be one-dimensional, got shape {omega.shape}")
    g = _gains(gains)
    alpha = check_finite("exponent", exponent)
    return _absorption(omega, beam, g[:, None] * (1j * omega[None, :]) ** alpha, g)


def law_absorption(omega: ArrayLike, beam: BeamParameters, law: ArrayLike) -> EndAbsorption:
    """:func:`end_absorption` for any law ``u = P(jω) y_0`` given by its values.

    The law need not be a real power law, nor causal: it is evaluated frequency by
    frequency, as a steady state. :func:`conjugate_matched_law` is the example: it absorbs
    all of an incident propagating wave, where every real ``g s^{3/2}`` absorbs at most half.

    Parameters
    ----------
    omega : array_like, shape (nf,)
        Angular frequencies [rad/s], positive.
    beam : BeamParameters
        The element (use ``eps = 0`` for the exact balance).
    law : array_like, shape (nf,) or (nl, nf)
        ``P(jω)`` [N/m] at ``omega``, one row per law.

    Returns
    -------
    EndAbsorption
        With ``gains`` NaN (the laws are not a gain family).

    Raises
    ------
    ValueError
        Bad frequencies, or a law of the wrong shape or not finite, naming the parameter.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb.analysis.design_space import conjugate_matched_law, law_absorption
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=0.0)
    >>> w = 2 * np.pi * np.array([10.0, 100.0])
    >>> res = law_absorption(w, beam, conjugate_matched_law(w, beam.EI, beam.rhoA))
    >>> print(np.round(res.absorbed, 4))
    [[1. 1.]]
    """
    omega = as_frequencies(omega)
    if omega.ndim != 1:
        raise ValueError(f"omega must be one-dimensional, got shape {omega.shape}")
    P = np.atleast_2d(np.asarray(law, dtype=complex))
    if P.ndim != 2 or P.shape[1] != omega.size:
        raise ValueError(f"law must have shape ({omega.size},) or (nl, {omega.size}), "
                         f"got {np.shape(law)}")
    if not np.all(np.isfinite(P)):
        raise ValueError("law must be finite")
    return _absorption(omega, beam, P, np.full(P.shape[0], np.nan))


def conjugate_matched_law(omega: ArrayLike, EI: float, rhoA: float) -> NDArray[np.complex128]:
    """The law that absorbs a propagating wave completely at the continuous beam's free end.

    ``P(jω) = −EI k³ (1 + j)/2``, ``k = (ω² ρA/EI)^{1/4}``: with the continuous beam's
    ``G = 2/(EI k³ (−1 + j))`` the loop gain is ``G P = j`` and the reflected propagating
    amplitude ``r11 = (x − j)/(1 − x)`` of the power-law end vanishes (see
    :func:`loop_gain_absorption`). On ``ω > 0`` it is ``j (EI/√2)(ρA/EI)^{3/4} s^{3/2}``; the
    factor ``j`` for every positive frequency (``−j`` for negative ones, as a real system
    needs) is a Hilbert transformer, so the law is not causal: a real causal law equals it
    at isolated frequencies only.

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], positive.
    EI : float
        Bending stiffness [N m²], positive.
    rhoA : float
        Mass per length [kg/m], positive.

    Returns
    -------
    ndarray of complex
        ``P(jω)`` [N/m], the shape of ``omega``.

    Examples
    --------
    >>> from wavenb.analysis.design_space import conjugate_matched_law
    >>> from wavenb import reference as cont
    >>> w = 2 * np.pi * np.array([100.0])
    >>> G = cont.free_end_scattering(w, 2.0e6, 89.0).G
    >>> x = (G * conjugate_matched_law(w, 2.0e6, 89.0))[0]
    >>> bool(abs(x - 1j) < 1e-12)  # G P = j
    True
    """
    omega = as_frequencies(omega)
    EI, rhoA = check_positive("EI", EI), check_positive("rhoA", rhoA)
    k3 = (omega**2 * rhoA / EI) ** 0.75
    return -EI * k3 * (1.0 + 1.0j) / 2.0


def loop_gain_absorption(x: ArrayLike) -> NDArray[np.float64]:
    """Absorbed share ``1 − |x − j|²/|1 − x|²`` of the power-law free end, loop gain ``x = G P``.

    With ``S̃ = [[1, 2], [0, −1]]`` and ``J̃ = [4, 4]`` (eqs. 37–38 and the continuous beam)
    the reflected propagating amplitude is ``r11 = (x − j)/(1 − x)``. For a real ``x`` — every
    law ``g s^{3/2}`` — the share is ``−2x/(1 − x)² ≤ 1/2`` (:func:`power_law_absorption`);
    the bound is one of that family: ``x = j`` absorbs everything
    (:func:`conjugate_matched_law`).

    Parameters
    ----------
    x : array_like of complex
        Loop gain ``G(jω) P(jω)``, not equal to 1.

    Returns
    -------
    ndarray
        Absorbed share, the shape of ``x``.

    Examples
    --------
    >>> from wavenb.analysis.design_space import loop_gain_absorption
    >>> print(loop_gain_absorption([-1.0, 1j, -3.0]))
    [0.5   1.    0.375]
    """
    x = np.asarray(x, dtype=complex)
    if not np.all(np.isfinite(x)) or np.any(x == 1):
        raise ValueError("x must be finite and not equal to 1")
    return 1.0 - np.abs(x - 1j) ** 2 / np.abs(1.0 - x) ** 2 + 0.0


def _absorption(omega: NDArray[np.float64], beam: BeamParameters, P: NDArray[np.complex128],
                g: NDArray[np.float64]) -> EndAbsorption:
    dec = element_waves(omega, beam, warn=False)
    end = force_boundary(dec.Y_tilde, SHEAR)
    rel = sensor_relation(dec.Y_tilde, dec.E_tilde, end, 0, np.array([[1.0, 0.0]]))
    a_t = Q_TILDE_INV @ np.array([1.0, 0.0])  # real-Jordan amplitudes of a = [1, 0]
    J = rel.J[..., 0, :] @ a_t  # y_0 per unit incident wave, open loop (nf,)
    G = rel.G[..., 0, 0]
    y = J[None, :] / (1.0 - G[None, :] * P)
    u = P * y
    b_t = (end.S @ a_t)[None, :, :] + end.V[None, :, :, 0] * u[..., None]
    b = b_t @ Q_TILDE.T  # complex-basis reflected amplitudes (ng, nf, 2)
    power = time_averaged_power(omega[:, None], dec.Y, axis=-2)  # (nf, 4): b1, b2, a1, a2
    p_in = np.abs(power[:, 2])
    p_in = np.where(p_in > 0, p_in, np.nan)  # no power carried: a stop band
    reflected = np.abs(b[..., 0]) ** 2 * power[None, :, 0] / p_in[None, :]
    absorbed = -0.5 * np.real(u * np.conj(1j * omega[None, :] * y)) / p_in[None, :] + 0.0
    prop = propagating_band(omega, beam) & np.isfinite(p_in)
    reflected = np.where(prop[None, :], reflected, np.nan)
    absorbed = np.where(prop[None, :], absorbed, np.nan)
    return EndAbsorption(omega, g, b[..., 0], reflected, absorbed, prop)


def matched_gain(gamma: float) -> float:
    """Closed-form gain of the largest absorption for the power-law end, ``g = −1/γ``.

    With ``G = γ s^{−3/2}`` (eq. 38) the loop gain is the real constant ``x = γ g``, and the
    free end of eqs. (37)–(38) (``S̃ = [[1, 2], [0, −1]]``, ``J̃ = [4, 4]``) reflects
    ``|r11|² = (1 + x²)/(1 − x)²`` of an incident propagating wave's power: the absorbed share
    ``−2x/(1 − x)²`` is largest, ``1/2``, at ``x = −1``.  It is impedance matching in
    magnitude: the controller's velocity impedance ``−g s^{1/2}`` then equals the end
    impedance ``s^{1/2}/γ`` of the semi-infinite beam in modulus; the phases (both ``+π/4``)
    cannot be conjugate, so half the power is the most a law ``g s^{3/2}`` absorbs. The bound
    holds for a real loop gain only: a complex one (:func:`loop_gain_absorption`,
    :func:`conjugate_matched_law`, not causal) can absorb everything.

    Parameters
    ----------
    gamma : float
        ``γ`` of ``G = γ s^{−3/2}`` [m/N · s^{3/2}], positive (continuous beam:
        ``√2/(EI^{1/4} ρA^{3/4})``).

    Returns
    -------
    float
        ``g = −1/γ``.

    Raises
    ------
    ValueError
        If ``gamma`` is not positive.

    Examples
    --------
    >>> from wavenb.analysis.design_space import matched_gain
    >>> gamma = np.sqrt(2.0) / (2.0e6 ** 0.25 * 89.0 ** 0.75)  # continuous beam
    >>> print(f"{matched_gain(gamma):.1f}")
    -770.5
    """
    return -1.0 / check_positive("gamma", gamma)


def power_law_absorption(gamma: float, gains: ArrayLike) -> NDArray[np.float64]:
    """Absorbed share ``−2x/(1 − x)²``, ``x = γ g``, of the power-law free end (eqs. 37–38).

    The real case of :func:`loop_gain_absorption`; see :func:`matched_gain`. The reflected share
    is one minus it.

    Parameters
    ----------
    gamma : float
        ``γ`` of ``G = γ s^{−3/2}``, positive.
    gains : array_like
        Gains ``g``.

    Returns
    -------
    ndarray
        Absorbed share, the shape of ``gains``.

    Examples
    --------
    >>> from wavenb.analysis.design_space import power_law_absorption
    >>> print(power_law_absorption(1.0, [0.0, -1.0, -3.0]))
    [0.    0.5   0.375]
    """
    gamma = check_positive("gamma", gamma)
    x = gamma * np.asarray(check_finite_array("gains", gains), dtype=float)
    return loop_gain_absorption(x)  # the real case: −2x/(1 − x)²


# ------------------------------------------------------------------------------------------
# Fractional root locus
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RootLocus:
    """Exact closed-loop poles against the gain (:func:`fractional_root_locus`).

    Parameters
    ----------
    gains : ndarray, shape (ng,)
        The gains.
    s : ndarray, shape (ng, nm)
        The ``nm`` oscillatory poles (``Im s > 0``) of smallest modulus on the principal
        sheet, ascending in ``|s|`` (mode ``k`` is column ``k − 1``).
    unstable : ndarray of int, shape (ng,)
        Roots with ``|arg w| ≤ π/(2q)`` (Matignon): 0 means stable.

    Attributes
    ----------
    natural_frequency_hz : ndarray, shape (ng, nm)
        ``|s|/(2π)``.
    damping_ratio : ndarray, shape (ng, nm)
        ``−Re s/|s|``.

    Examples
    --------
    >>> from wavenb.analysis.design_space import RootLocus
    >>> loc = RootLocus(np.array([0.0]), np.array([[-1.0 + 10.0j]]), np.array([0]))
    >>> print(f"{loc.damping_ratio[0, 0]:.4f}")
    0.0995
    """

    gains: NDArray[np.float64]
    s: NDArray[np.complex128]
    unstable: NDArray[np.int64]

    @property
    def natural_frequency_hz(self) -> NDArray[np.float64]:
        """``|s|/(2π)`` [Hz]."""
        return np.abs(self.s) / (2.0 * np.pi)

    @property
    def damping_ratio(self) -> NDArray[np.float64]:
        """``−Re s / |s|``."""
        return -self.s.real / np.abs(self.s)


def fractional_root_locus(fe: FEMatrices, damping: NDArray[np.float64], gains: ArrayLike,
                          exponent: float, modes: int = 8,
                          max_denominator: int = 8, executor=None,
                          chunk: int = 16) -> RootLocus:
    """Exact poles of ``(s² M + s C + K) q = e_0 g s^α y_0`` for many gains in one batched call.

    The batched companion linearisation of :func:`~wavenb.analysis.fractional_root_scan`
    (``w = s^{1/q}``, one standard eigenproblem per gain, all gains at once), reduced to the
    ``modes`` oscillatory poles of smallest modulus.  No rational approximation of eq. (39) is
    involved.

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness of the beam.
    damping : ndarray, shape (2N, 2N)
        Causal viscous damping (:func:`~wavenb.analysis.viscous_damping`).
    gains : array_like, shape (ng,)
        Gains ``g``.
    exponent : float
        ``α = p/q`` with ``2q > p`` (the mass term leads).
    modes : int, optional
        Number of oscillatory poles kept per gain (default 8).
    max_denominator : int, optional
        Largest ``q`` accepted (default 8).
    executor : concurrent.futures.Executor, optional
        Where the gains are solved, ``chunk`` gains a task (anything with ``submit``
        returning futures, a ``dask.distributed.Client`` among them); default in this
        process, all gains in one batch.  Every gain's eigenproblem is its own LAPACK call,
        so the poles do not depend on the chunks or on where they run (with one BLAS thread
        per worker).
    chunk : int, optional
        Gains per task with an ``executor`` (default 16).

    Returns
    -------
    RootLocus

    Raises
    ------
    ValueError
        A bad exponent, or fewer than ``modes`` oscillatory poles at some gain.

    Examples
    --------
    The same poles as :func:`~wavenb.analysis.fractional_roots`, gain by gain:

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import fractional_roots, undamped_frequencies, viscous_damping
    >>> from wavenb.analysis.design_space import fractional_root_locus
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = viscous_damping(fe, undamped_frequencies(fe)[0])
    >>> loc = fractional_root_locus(fe, C, [-500.0, -2.3e3], 1.5, modes=3)
    >>> one = fractional_roots(fe, C, -2.3e3, 1.5).s
    >>> one = one[one.imag > 0][:3]
    >>> bool(np.allclose(loc.s[1], one, rtol=1e-8, atol=0)), loc.unstable.tolist()
    (True, [0, 0])
    """
    g = _gains(gains)
    frac = Fraction(float(exponent)).limit_denominator(max_denominator)
    if abs(float(frac) - exponent) > 1e-12 or frac < 0 or frac.numerator >= 2 * frac.denominator:
        raise ValueError(f"exponent must be a fraction p/q with 0 ≤ p < 2q, q ≤ "
                         f"{max_denominator}, got {exponent!r}")
    chunk = check_positive_int("chunk", chunk)
    parts = [g] if executor is None else [g[i:i + chunk] for i in range(0, g.size, chunk)]
    done = map_chunks(_locus_chunk, [(fe, damping, part, float(frac), modes, max_denominator)
                                     for part in parts], executor)
    s = np.concatenate([part[0] for part in done])
    if np.any(np.isnan(s)):
        raise ValueError(f"fewer than {modes} oscillatory poles at some gain")
    return RootLocus(g, s, np.concatenate([part[1] for part in done]).astype(np.int64))


def _locus_chunk(fe: FEMatrices, damping: NDArray[np.float64], gains: NDArray[np.float64],
                 exponent: float, modes: int, max_denominator: int
                 ) -> tuple[NDArray[np.complex128], NDArray[np.int64]]:
    """The ``modes`` oscillatory poles and the unstable count of each of ``gains`` (module
    level, so that an executor can pickle it)."""
    scan = fractional_root_scan(fe, damping, gains, exponent, max_denominator=max_denominator)
    q = scan.q
    arg = np.abs(np.angle(scan.w))
    s = np.where(arg < np.pi / q, scan.w, np.nan) ** q
    s = np.where(s.imag > 0, s, np.nan)
    order = np.argsort(np.where(np.isnan(s), np.inf, np.abs(s)), axis=-1)
    return np.take_along_axis(s, order, axis=-1)[:, :modes], scan.unstable


def best_damping_gain(fe: FEMatrices, damping: NDArray[np.float64],
                      bounds: tuple[float, float], modes: slice = slice(1, 8), *,
                      exponent: float, points: int = 121,
                      executor=None) -> tuple[float, float]:
    """The gain in ``bounds`` that maximises the smallest damping ratio of ``modes``.

    A batched scan of :func:`fractional_root_locus` over a logarithmic grid of ``|g|``,
    followed by a parabola through the best point and its neighbours (in ``log|g|``).

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness.
    damping : ndarray, shape (2N, 2N)
        Causal viscous damping.
    bounds : tuple of float
        ``(g_a, g_b)`` of one sign, the searched interval.
    modes : slice, optional
        Columns of :attr:`RootLocus.s` (default ``slice(1, 8)``: modes 2 to 8).
    exponent : float
        ``α`` of ``P = g s^α`` (the paper's is ``wavenb.paper.COMPENSATOR_EXPONENT``).
    points : int, optional
        Grid size (default 121).
    executor : concurrent.futures.Executor, optional
        Where the grid's gains are solved (:func:`fractional_root_locus`); default in
        this process.

    Returns
    -------
    tuple of float
        ``(g, ζ_min)``: the gain and the smallest damping ratio of ``modes`` there.

    Raises
    ------
    ValueError
        If the bounds are zero or of opposite signs.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import undamped_frequencies, viscous_damping
    >>> from wavenb.analysis.design_space import best_damping_gain
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = viscous_damping(fe, undamped_frequencies(fe)[0])
    >>> g, zeta = best_damping_gain(fe, C, (-1e2, -1e4), exponent=1.5, points=41)
    >>> bool(-1e4 < g < -1e2), bool(0 < zeta < 1)
    (True, True)
    """
    a, b = (check_finite("bounds", x) for x in bounds)
    if a * b <= 0:
        raise ValueError(f"bounds must be non-zero and of one sign, got {bounds!r}")
    sign = np.sign(a)
    x = np.linspace(np.log(abs(a)), np.log(abs(b)), int(points))
    stop = modes.stop if modes.stop is not None else 8
    loc = fractional_root_locus(fe, damping, sign * np.exp(x), exponent, modes=stop,
                                executor=executor)
    z = np.min(loc.damping_ratio[:, modes], axis=-1)
    k = int(np.clip(np.argmax(z), 1, x.size - 2))
    c2, c1, _ = np.polyfit(x[k - 1:k + 2], z[k - 1:k + 2], 2)
    xs = -c1 / (2 * c2) if c2 < 0 else x[k]
    xs = float(np.clip(xs, x[k - 1], x[k + 1]))
    best = fractional_root_locus(fe, damping, [sign * np.exp(xs)], exponent, modes=stop)
    return float(sign * np.exp(xs)), float(np.min(best.damping_ratio[0, modes]))


# ------------------------------------------------------------------------------------------
# Control effort
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ControlEffort:
    """Actuator force per disturbance and per displacement (:func:`control_effort`).

    Parameters
    ----------
    u_per_f : ndarray
        ``u/f = P H/(1 − P H)``: actuator force per unit disturbance force (dimensionless).
    u_per_y : ndarray
        ``u/y_0 = P`` [N/m].
    y_per_f : ndarray
        Closed-loop receptance ``y_0/f = H/(1 − P H)`` [m/N].

    Examples
    --------
    >>> from wavenb.analysis.design_space import ControlEffort
    >>> e = ControlEffort(np.array([0.5]), np.array([2.0]), np.array([0.25]))
    >>> float(e.u_per_f[0] / e.u_per_y[0])  # = y/f
    0.25
    """

    u_per_f: NDArray[np.complex128]
    u_per_y: NDArray[np.complex128]
    y_per_f: NDArray[np.complex128]


def control_effort(H: ArrayLike, P: ArrayLike) -> ControlEffort:
    """Closed-loop effort of ``u = P y_0`` with the disturbance ``f`` added (Figure 6), batched.

    From ``y_0 = H (u + f)`` and ``u = P y_0``: ``y_0/f = H/(1 − P H)`` and
    ``u/f = P H/(1 − P H)``.

    Parameters
    ----------
    H : array_like
        Open-loop receptance ``y_0/f`` [m/N], any shape.
    P : array_like
        Compensator response on the same frequencies [N/m], broadcast against ``H``.

    Returns
    -------
    ControlEffort

    Examples
    --------
    At high frequency ``H → γ s^{−3/2}``, so ``u/f → γ g/(1 − γ g)``: ``−3/4`` for the
    paper's criterion (``γ g = −3``):

    >>> from wavenb.analysis.design_space import control_effort
    >>> s = 1j * np.array([1e3, 1e4])
    >>> e = control_effort(1e-3 * s**-1.5, -3e3 * s**1.5)
    >>> print(np.round(e.u_per_f.real, 6))
    [-0.75 -0.75]
    """
    H = np.asarray(check_finite_array("H", H), dtype=complex)
    P = np.asarray(check_finite_array("P", P), dtype=complex)
    den = 1.0 - P * H
    return ControlEffort(P * H / den, np.broadcast_to(P, den.shape).copy(), H / den)


# ------------------------------------------------------------------------------------------
# The FE beam with a state-space controller; loop margins
# ------------------------------------------------------------------------------------------


def rational_closed_loop(fe: FEMatrices, damping: NDArray[np.float64],
                         realization: tuple[ArrayLike, ArrayLike, ArrayLike, ArrayLike]
                         ) -> NDArray[np.float64]:
    """State matrix of the FE beam closed by ``u = K_v(s) v_0`` (velocity feedback at node 0).

    ``M q̈ + C q̇ + K q = e_0 u``, ``ẋ_c = A_c x_c + B_c v_0``, ``u = C_c x_c + D_c v_0``,
    ``v_0 = q̇_0``; state ``[q, q̇, x_c]``.  Its eigenvalues decide the stability of the
    realisable loop (no python-control needed).

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness.
    damping : ndarray, shape (2N, 2N)
        Causal viscous damping.
    realization : tuple of array_like
        ``(A_c, B_c, C_c, D_c)`` of ``K_v`` (e.g.
        :meth:`~wavenb.control.realisable.RealisableController.velocity_realization`).

    Returns
    -------
    ndarray, shape (4N + n_c, 4N + n_c)
        The closed-loop state matrix.

    Examples
    --------
    A pure damper ``u = −c v_0`` (no controller states) keeps the beam stable:

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis.design_space import rational_closed_loop
    >>> fe = wn.fe_matrices(paper.beam())
    >>> A = rational_closed_loop(fe, np.zeros_like(fe.mass),
    ...                          (np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)),
    ...                           np.array([[-100.0]])))
    >>> A.shape, bool(np.max(np.linalg.eigvals(A).real) < 0)
    ((40, 40), True)
    """
    Ac, Bc, Cc, Dc = (np.atleast_2d(np.asarray(check_finite_array("realization", m),
                                               dtype=float)) for m in realization)
    Ac = Ac.reshape(Bc.shape[0], Bc.shape[0]) if Ac.size == 0 else Ac
    n, nc = fe.n_dofs, Ac.shape[0]
    minv = np.linalg.inv(fe.mass)
    e0 = minv[:, 0:1]  # M⁻¹ e_0
    sel = np.zeros((1, n))
    sel[0, 0] = 1.0  # v_0 = q̇_0
    top = np.hstack([np.zeros((n, n)), np.eye(n), np.zeros((n, nc))])
    mid = np.hstack([-minv @ fe.stiffness, -minv @ damping + e0 @ Dc @ sel, e0 @ Cc])
    bot = np.hstack([np.zeros((nc, n)), Bc @ sel, Ac])
    return np.vstack([top, mid, bot])


def match_poles(reference: ArrayLike, candidates: ArrayLike) -> NDArray[np.complex128]:
    """For each reference pole, the candidate nearest to it in relative distance ``|λ − s|/|s|``.

    Pairs the structural poles of a rational loop (:func:`rational_closed_loop`, which also has
    controller poles) with the exact fractional ones, mode by mode.  Batched: one distance
    matrix.

    Parameters
    ----------
    reference : array_like, shape (m,)
        Poles to match (non-zero).
    candidates : array_like, shape (k,)
        Poles to choose from.

    Returns
    -------
    ndarray, shape (m,)
        The chosen candidates.

    Raises
    ------
    ValueError
        If two reference poles pick the same candidate (the match is ambiguous).

    Examples
    --------
    >>> from wavenb.analysis.design_space import match_poles
    >>> match_poles([-1 + 10j, -2 + 50j], [-3.0, -2.1 + 49j, -0.9 + 10.2j]).tolist()
    [(-0.9+10.2j), (-2.1+49j)]
    """
    ref = np.atleast_1d(np.asarray(check_finite_array("reference", reference), dtype=complex))
    cand = np.atleast_1d(np.asarray(check_finite_array("candidates", candidates), dtype=complex))
    dist = np.abs(cand[None, :] - ref[:, None]) / np.abs(ref[:, None])
    pick = np.argmin(dist, axis=1)
    if np.unique(pick).size != pick.size:
        raise ValueError("two reference poles match the same candidate")
    return cand[pick]


def modal_damping_matrix(fe: FEMatrices, zeta: float) -> NDArray[np.float64]:
    """Viscous ``C = M Φ diag(2 ζ ω_k) Φᵀ M`` giving every undamped mode the damping ratio ``ζ``.

    ``Φ`` are the mass-normalised modes of ``(K, M)``; a stand-in for a real structure's
    damping, uniform over frequency (beyond the paper, whose ``ε = 1e-7`` is tiny).

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness.
    zeta : float
        Modal damping ratio, ``≥ 0``.

    Returns
    -------
    ndarray, shape (2N, 2N)
        Symmetric ``C``.

    Raises
    ------
    ValueError
        If ``zeta`` is negative or not finite.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis.design_space import modal_damping_matrix
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = modal_damping_matrix(fe, 0.02)
    >>> n = fe.n_dofs
    >>> A = np.block([[np.zeros((n, n)), np.eye(n)],
    ...               [-np.linalg.solve(fe.mass, fe.stiffness), -np.linalg.solve(fe.mass, C)]])
    >>> lam = np.linalg.eigvals(A)
    >>> bool(np.allclose(-lam.real / np.abs(lam), 0.02, rtol=1e-10, atol=0))  # every mode
    True
    """
    z = check_finite("zeta", zeta)
    if z < 0:
        raise ValueError(f"zeta must be non-negative, got {zeta!r}")
    from scipy.linalg import eigh

    lam, phi = eigh(fe.stiffness, fe.mass)
    mp = fe.mass @ phi
    return (mp * (2.0 * z * np.sqrt(lam))[None, :]) @ mp.T


def critical_modal_damping(fe: FEMatrices, damping: NDArray[np.float64],
                           realization: tuple[ArrayLike, ArrayLike, ArrayLike, ArrayLike],
                           zeta_max: float = 1.0, tol: float = 1e-6) -> float:
    """Smallest uniform modal damping ratio (added to ``damping``) that makes the loop stable.

    Bisection on ``ζ`` of :func:`modal_damping_matrix` with the sign of the largest real part
    of the eigenvalues of :func:`rational_closed_loop`.  Returns 0 when the loop is already
    stable.

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness.
    damping : ndarray, shape (2N, 2N)
        The damping already present.
    realization : tuple of array_like
        ``(A_c, B_c, C_c, D_c)`` of the velocity-feedback controller.
    zeta_max : float, optional
        Upper end of the search (default 1).
    tol : float, optional
        Absolute tolerance on ``ζ`` (default 1e-6).

    Returns
    -------
    float
        The critical ``ζ`` (stable just above it).

    Raises
    ------
    ValueError
        If the loop is unstable even at ``zeta_max``.

    Examples
    --------
    A damper ``u = −100 v_0`` needs no added damping:

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis.design_space import critical_modal_damping
    >>> fe = wn.fe_matrices(paper.beam())
    >>> damper = (np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[-100.0]]))
    >>> critical_modal_damping(fe, np.zeros_like(fe.mass), damper)
    0.0
    """

    def growth(z: float) -> float:
        c = damping + modal_damping_matrix(fe, z) if z > 0 else damping
        return float(np.max(np.linalg.eigvals(rational_closed_loop(fe, c, realization)).real))

    if growth(0.0) < 0:
        return 0.0
    lo, hi = 0.0, check_positive("zeta_max", zeta_max)
    if growth(hi) >= 0:
        raise ValueError(f"the loop is unstable even with zeta = {zeta_max!r}")
    while hi - lo > check_positive("tol", tol):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if growth(mid) >= 0 else (lo, mid)
    return float(hi)


@dataclass(frozen=True)
class LoopMargins:
    """Classical margins of the loop ``L = −P H`` (:func:`loop_margins`).

    Parameters
    ----------
    gain_margin : float
        ``1/|L|`` at the worst crossing of the negative real axis (``inf`` if none).
    gain_margin_hz : float
        Where it occurs (NaN if none).
    phase_margin : float
        ``π − |arg L|`` at the worst crossing of ``|L| = 1`` [rad] (``inf`` if none).
    phase_margin_hz : float
        Where it occurs (NaN if none).
    modulus_margin : float
        ``min |1 + L|``, the distance of ``L`` from ``−1``.
    modulus_margin_hz : float
        Where it occurs.

    Examples
    --------
    >>> from wavenb.analysis.design_space import LoopMargins
    >>> m = LoopMargins(2.0, 10.0, np.pi / 4, 5.0, 0.5, 8.0)
    >>> print(f"{np.degrees(m.phase_margin):.0f} deg")
    45 deg
    """

    gain_margin: float
    gain_margin_hz: float
    phase_margin: float
    phase_margin_hz: float
    modulus_margin: float
    modulus_margin_hz: float


def loop_margins(omega: ArrayLike, loop: ArrayLike) -> LoopMargins:
    """Gain, phase and modulus margins of ``L(jω)`` sampled on ``omega`` (ascending).

    Crossings are located between grid points by linear interpolation (of ``Im L`` for the
    real axis, of ``log |L|`` for the unit circle); use a grid that resolves the resonances.

    Parameters
    ----------
    omega : array_like, shape (nf,)
        Angular frequencies [rad/s], ascending.
    loop : array_like, shape (nf,)
        ``L(jω) = −P(jω) H(jω)``.

    Returns
    -------
    LoopMargins

    Raises
    ------
    ValueError
        If the shapes differ or ``omega`` is not ascending.

    Examples
    --------
    ``L = 2/(s + 1)³`` has gain margin 4 at ``ω = √3``:

    >>> from wavenb.analysis.design_space import loop_margins
    >>> w = np.geomspace(0.01, 100.0, 20001)
    >>> m = loop_margins(w, 2.0 / (1j * w + 1) ** 3)
    >>> print(f"{m.gain_margin:.3f} at {2 * np.pi * m.gain_margin_hz:.3f} rad/s")
    4.000 at 1.732 rad/s
    """
    w = as_frequencies(omega)
    L = np.asarray(check_finite_array("loop", loop), dtype=complex)
    if L.shape != w.shape or w.ndim != 1:
        raise ValueError(f"loop must have the shape of omega, got {L.shape} and {w.shape}")
    if np.any(np.diff(w) <= 0):
        raise ValueError("omega must be strictly ascending")
    im, re = L.imag, L.real
    k = np.nonzero(np.sign(im[:-1]) != np.sign(im[1:]))[0]
    t = im[k] / (im[k] - im[k + 1])
    re_x = re[k] + t * (re[k + 1] - re[k])
    neg = re_x < 0
    if np.any(neg):
        dist = np.abs(np.log(-re_x[neg]))
        j = int(np.argmin(dist))
        gm = float(1.0 / -re_x[neg][j])
        gm_hz = float((w[k][neg][j] + t[neg][j] * (w[k + 1][neg][j] - w[k][neg][j])) / (2 * np.pi))
    else:
        gm, gm_hz = float("inf"), float("nan")
    lm = np.log(np.abs(L))
    c = np.nonzero(np.sign(lm[:-1]) != np.sign(lm[1:]))[0]
    if c.size:
        tc = lm[c] / (lm[c] - lm[c + 1])
        ph = np.angle(L[c]) + tc * np.angle(L[c + 1] / L[c])
        pm_all = np.pi - np.abs(np.angle(np.exp(1j * ph)))
        j = int(np.argmin(pm_all))
        pm = float(pm_all[j])
        pm_hz = float((w[c][j] + tc[j] * (w[c + 1][j] - w[c][j])) / (2 * np.pi))
    else:
        pm, pm_hz = float("inf"), float("nan")
    d = np.abs(1.0 + L)
    i = int(np.argmin(d))
    return LoopMargins(gm, gm_hz, pm, pm_hz, float(d[i]), float(w[i] / (2 * np.pi)))


# ------------------------------------------------------------------------------------------
# Incident and reflected waves at the actuator
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Node0Waves:
    """Complex wave amplitudes at node 0 per unit disturbance force (:func:`node0_waves`).

    Parameters
    ----------
    omega : ndarray, shape (nf,)
        Angular frequencies [rad/s].
    outgoing : ndarray, shape (nf, 2)
        ``b = [b1, b2]`` leaving the end into the beam (propagating, evanescent) [m/N].
    incident : ndarray, shape (nf, 2)
        ``a = [a1, a2]`` arriving at the end [m/N].
    power : ndarray, shape (nf, 4)
        Time-averaged power per unit amplitude of ``b1, b2, a1, a2`` [W/m²].
    y0 : ndarray, shape (nf,)
        ``y_0/f`` [m/N]; equals the sum of the four amplitudes (eigenvectors scaled ``y = 1``).

    Examples
    --------
    >>> from wavenb.analysis.design_space import Node0Waves
    >>> nw = Node0Waves(np.ones(1), np.ones((1, 2)), np.ones((1, 2)), np.ones((1, 4)),
    ...                 np.array([4.0 + 0j]))
    >>> nw.outgoing.shape
    (1, 2)
    """

    omega: NDArray[np.float64]
    outgoing: NDArray[np.complex128]
    incident: NDArray[np.complex128]
    power: NDArray[np.float64]
    y0: NDArray[np.complex128]


def node0_waves(beam: MultiSpanBeam, omega: ArrayLike,
                compensator: Callable[[NDArray[np.complex128]], NDArray[np.complex128]] | None
                = None) -> Node0Waves:
    """Split the state at the actuated node 0 into outgoing and incident waves, batched over ω.

    The wave model gives ``[y_0, θ_0]`` per unit disturbance ``f``; at the free end the shear
    force is the applied force ``u + f = 1 + P y_0`` and the moment is zero, so the whole state
    ``[y, θ, V, M]`` is known and the element's wave basis (eq. 5, complex form, ``y = 1``
    scaling) splits it into ``b`` (right-going, leaving the end) and ``a`` (left-going,
    arriving).

    Parameters
    ----------
    beam : MultiSpanBeam
        The structure (e.g. ``paper.beam()``).
    omega : array_like, shape (nf,)
        Angular frequencies [rad/s].
    compensator : callable, optional
        ``P(s)``; ``None`` for the open loop.

    Returns
    -------
    Node0Waves

    Examples
    --------
    The four wave displacements add up to ``y_0``:

    >>> from wavenb import paper
    >>> from wavenb.analysis.design_space import node0_waves
    >>> nw = node0_waves(paper.beam(), 2 * np.pi * np.array([30.0, 300.0]))
    >>> total = nw.outgoing.sum(-1) + nw.incident.sum(-1)
    >>> bool(np.allclose(total, nw.y0, rtol=1e-9, atol=0))
    True
    """
    omega = as_frequencies(omega)
    model = beam.waves(omega)
    q0 = model.node_displacements([0], compensator)[..., 0, :]
    s = 1j * omega
    P = np.zeros_like(s) if compensator is None else np.asarray(compensator(s), dtype=complex)
    state = np.stack([q0[..., 0], q0[..., 1], 1.0 + P * q0[..., 0], np.zeros_like(s)], -1)
    dec = model.decomposition
    waves = dec.to_waves(state, real_jordan=False)
    power = time_averaged_power(omega[:, None], dec.Y, axis=-2)
    return Node0Waves(omega, waves[..., :2], waves[..., 2:], power, q0[..., 0])


@dataclass(frozen=True)
class PulseWaves:
    """Time histories at node 0 for a force pulse, split into waves (:func:`pulse_waves`).

    Parameters
    ----------
    t : ndarray, shape (nt,)
        Time [s].
    force : ndarray, shape (nt,)
        Disturbance force [N].
    y0 : ndarray, shape (nt,)
        Displacement at node 0 [m] (its mean from the static compliance ``y_0/f`` at ω = 0).
    v0 : ndarray, shape (nt,)
        Velocity at node 0 [m/s].
    u : ndarray, shape (nt,)
        Actuator force ``P y_0`` [N].
    outgoing : ndarray, shape (nt, 2)
        Displacement of the outgoing propagating and evanescent waves [m].
    incident : ndarray, shape (nt, 2)
        Displacement of the incident propagating and evanescent waves [m].
    power_out : ndarray, shape (nt,)
        Square of the power-normalised outgoing propagating wave [W]: its time integral is the
        energy that wave carries away (Parseval); a local, not an instantaneous, power.
    power_in : ndarray, shape (nt,)
        The same for the incident propagating wave [W].
    energy_out : ndarray, shape (nt,)
        Energy carried away from the end by the outgoing propagating wave since ``t = 0`` [J].
    energy_in : ndarray, shape (nt,)
        Energy brought to the end by the incident propagating wave since ``t = 0`` [J].
    waves : Node0Waves
        The wave amplitudes per unit force on the positive FFT frequencies.
    spectrum : ndarray, shape (nt // 2,)
        The force's FFT on those frequencies (``numpy.fft.rfft`` without the zero bin) [N·s/dt].

    Examples
    --------
    >>> from wavenb.analysis.design_space import PulseWaves
    >>> z = np.zeros(3)
    >>> nw = Node0Waves(z, np.zeros((3, 2)), np.zeros((3, 2)), np.zeros((3, 4)), z)
    >>> two = np.zeros((3, 2))
    >>> PulseWaves(z, z, z, z, z, two, two, z, z, z, z, nw, z).outgoing.shape
    (3, 2)
    """

    t: NDArray[np.float64]
    force: NDArray[np.float64]
    y0: NDArray[np.float64]
    v0: NDArray[np.float64]
    u: NDArray[np.float64]
    outgoing: NDArray[np.float64]
    incident: NDArray[np.float64]
    power_out: NDArray[np.float64]
    power_in: NDArray[np.float64]
    energy_out: NDArray[np.float64]
    energy_in: NDArray[np.float64]
    waves: Node0Waves
    spectrum: NDArray[np.complex128]


def pulse_waves(beam: MultiSpanBeam, force: ArrayLike, dt: float,
                compensator: Callable[[NDArray[np.complex128]], NDArray[np.complex128]] | None
                = None) -> PulseWaves:
    """Incident and outgoing waves at node 0 for a sampled force, by FFT of :func:`node0_waves`.

    The force record (zero-padded by the caller to a length over which the response decays;
    the FFT makes it periodic) is transformed, multiplied by the per-unit-force wave
    amplitudes and transformed back.  A propagating wave of amplitude ``X(ω)`` and power
    ``p(ω)`` per unit amplitude carries ``(2/π)∫ p |X|² dω`` in total; the energies are
    accumulated in time from the power-normalised signals ``x̂ ↔ X √(2|p|)``, whose squares
    integrate to it (Parseval).  At ω = 0 there are no waves: the wave signals have zero mean,
    while ``y_0`` gets the static term (``f`` has a mean over the record).  A closed loop
    decays, so the periodic wrap-around is negligible; the undamped open loop does not.

    Parameters
    ----------
    beam : MultiSpanBeam
        The structure.
    force : array_like, shape (nt,)
        Disturbance force at node 0 sampled every ``dt`` from ``t = 0`` [N].
    dt : float
        Sampling interval [s].
    compensator : callable, optional
        ``P(s)``; ``None`` for the open loop.

    Returns
    -------
    PulseWaves

    Examples
    --------
    >>> from wavenb import paper
    >>> from wavenb.analysis.design_space import pulse_waves
    >>> dt = 1e-4
    >>> t = np.arange(2**12) * dt
    >>> f = np.where(t < 1e-3, np.sin(np.pi * t / 1e-3) ** 2, 0.0)
    >>> pw = pulse_waves(paper.beam(), f, dt, lambda s: -2.3e3 * s**1.5)
    >>> offset = pw.y0 - pw.outgoing.sum(-1) - pw.incident.sum(-1)  # the static mean only
    >>> bool(np.ptp(offset) < 1e-9 * np.abs(pw.y0).max())
    True
    """
    f = np.asarray(check_finite_array("force", force), dtype=float)
    if f.ndim != 1 or f.size < 4:
        raise ValueError(f"force must be one-dimensional with at least 4 samples, got {f.shape}")
    dt = check_positive("dt", dt)
    nt = f.size
    spec = np.fft.rfft(f)
    freq = np.fft.rfftfreq(nt, dt)
    omega = 2 * np.pi * freq[1:]
    nw = node0_waves(beam, omega, compensator)
    P = (np.zeros_like(omega, dtype=complex) if compensator is None
         else np.asarray(compensator(1j * omega), dtype=complex))
    fe = fe_matrices(beam)
    e0 = np.zeros(fe.n_dofs)
    e0[0] = 1.0
    static = float(np.linalg.solve(fe.stiffness.real, e0)[0])  # y_0/f at ω = 0 (P(0) = 0)

    def back(h: NDArray[np.complex128], dc: float = 0.0) -> NDArray[np.float64]:
        zero = np.full((1,) + h.shape[1:], dc, dtype=complex)
        full = np.concatenate([zero, h], 0)
        return np.fft.irfft(full * spec.reshape((-1,) + (1,) * (h.ndim - 1)), nt, axis=0)

    y0 = back(nw.y0, static)
    v0 = back(1j * omega * nw.y0)
    u = back(P * nw.y0)
    out = back(nw.outgoing)
    inc = back(nw.incident)
    e_out = back(nw.outgoing[:, 0] * np.sqrt(2 * np.abs(nw.power[:, 0])))
    e_in = back(nw.incident[:, 0] * np.sqrt(2 * np.abs(nw.power[:, 2])))
    t = np.arange(nt) * dt
    p_out, p_in = e_out**2, e_in**2
    return PulseWaves(t, f, y0, v0, u, out, inc, p_out, p_in, np.cumsum(p_out) * dt,
                      np.cumsum(p_in) * dt, nw, spec[1:])
