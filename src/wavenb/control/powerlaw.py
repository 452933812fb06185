"""Power laws ``c s^α``, their fits to frequency-response data, and the fitted model of
eqs. (37)–(38) built from them (one module: the fit makes the model, the model refits its laws).

The paper fits every entry of the real-Jordan scattering relations (eqs. 33–36, Figure 5) with a
single term ``c s^α`` — e.g. ``V₁ = 5.0e−4 s^{−3/2}``, ``G = 1.0e−3 s^{−3/2}`` — and designs the
compensator of eq. (39) from those terms. :func:`fit_power_law` identifies ``α`` from the data
(log–log regression of ``|H|`` on ``ω`` within a frequency band) and then ``c`` by least squares
of ``H ≈ c (jω)^α`` (principal branch, ``(jω)^α = ω^α e^{jαπ/2}``).

:class:`FittedModel` holds ``b̃ = S̃ ã + V u``, ``y = J ã + G u`` with every entry a
:class:`PowerLaw`.  It is read from and written to the ``"fit"`` entry of ``data/model.json``,
fitted to frequency-response data, evaluated as matrices, and reduced to the
frequency-independent loop that ``P = g s^a`` makes of it
(:meth:`FittedModel.frequency_independent`).

Frequencies are passed as angular frequencies ``omega`` [rad/s]; the fit band is given in Hz
(``band_hz``), as in the data files and the paper's figures.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite, check_nonnegative, check_positive_int

__all__ = [
    "PowerLaw",
    "PowerLawFit",
    "fit_power_law",
    "fit_power_law_array",
    "round_exponent",
    "ENTRY_NAMES",
    "fit_coefficient",
    "model_relative_error",
    "FreeEndModelFit",
    "fit_free_end_model",
    "FittedModel",
    "ConstantLoopModel",
    "DroppedTerm",
    "ENTRY_LAYOUT",
]


@dataclass(frozen=True)
class PowerLaw:
    """A single power-law term ``coefficient · s^exponent``.

    Every entry of the fitted scattering model of eqs. (37)–(38) is one such term, e.g.
    ``G = 1.0e−3 s^{−3/2}``.  Calling the term evaluates it with the principal branch,
    ``(jω)^α = ω^α e^{jαπ/2}``; a zero coefficient gives exact zeros.

    Parameters
    ----------
    coefficient : float
        Real coefficient ``c`` (its unit is that of the entry times ``s^{−α}``).
    exponent : float
        Exponent ``α``.

    Examples
    --------
    >>> from wavenb.control import PowerLaw
    >>> G = PowerLaw(1.0e-3, -1.5)
    >>> h = G(1j * 100.0)  # at ω = 100 rad/s: |G| = 1e-3 · 100^-1.5, phase −3π/4
    >>> print(f"{abs(h):.3e} {np.degrees(np.angle(h)):.1f}")
    1.000e-06 -135.0
    >>> G.to_json()
    {'coefficient': 0.001, 'exponent': -1.5}
    """

    coefficient: float
    exponent: float

    def __call__(self, s: npt.ArrayLike) -> np.ndarray:
        """Evaluate ``c s^α`` with the principal branch (``(jω)^α = ω^α e^{jαπ/2}``).

        Parameters
        ----------
        s : array_like
            Complex Laplace variable (e.g. ``1j * omega``), any shape.

        Returns
        -------
        numpy.ndarray
            Complex values, shape of ``s``. A zero coefficient gives exact zeros.
        """
        s = np.asarray(s, dtype=complex)
        if self.coefficient == 0.0:
            return np.zeros(s.shape, dtype=complex)
        return self.coefficient * np.power(s, self.exponent)

    def to_json(self) -> dict[str, float]:
        """The term as ``{"coefficient": c, "exponent": α}``, an entry of ``data/model.json``.

        Returns
        -------
        dict of str to float
            Plain floats, ready for :func:`json.dump`.
        """
        return {"coefficient": float(self.coefficient), "exponent": float(self.exponent)}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> PowerLaw:
        """Inverse of :meth:`to_json`; extra keys are ignored.

        Parameters
        ----------
        data : dict
            A mapping with the keys ``"coefficient"`` and ``"exponent"``.

        Returns
        -------
        PowerLaw

        Raises
        ------
        ValueError
            If a key is missing or a value is not a number.
        """
        try:
            return cls(float(data["coefficient"]), float(data["exponent"]))
        except (KeyError, TypeError) as exc:
            raise ValueError(f"not a power-law entry: {data!r}") from exc


@dataclass(frozen=True)
class PowerLawFit:
    """Result of :func:`fit_power_law`: one fitted term of eqs. (37)–(38) and its diagnostics.

    Parameters
    ----------
    power_law : PowerLaw
        Fitted model ``Re(c) s^α``.
    complex_coefficient : complex
        Least-squares complex coefficient ``c`` of ``H ≈ c (jω)^α``.
    phase_error : float
        Angle [rad] between ``c`` and the real axis, in ``(−π/2, π/2]``: how far the data are
        from a *real* power law (0 for a physical real transfer function ``c s^α``).
    residual_rms : float
        ``‖H − Re(c)(jω)^α‖₂ / ‖H‖₂`` over the band (0 for a zero entry).
    residual_max : float
        ``max |H − Re(c)(jω)^α| / |H|`` over the band.
    exponent_stderr : float
        Standard error of the regression slope ``α`` (0 for an exact power law).
    band_hz : tuple of float
        The fit band [Hz].
    n_points : int
        Number of samples in the band.
    is_zero : bool, optional
        ``True`` when ``H`` is identically zero in the band; then ``power_law`` is
        ``PowerLaw(0.0, 0.0)``.  Default ``False``.

    Examples
    --------
    >>> from wavenb.control import fit_power_law
    >>> omega = 2 * np.pi * np.logspace(0, 3, 31)
    >>> fit = fit_power_law(omega, 5.0e-4 * (1j * omega) ** -1.5, (1.0, 1.0e3))
    >>> print(f"{fit.power_law.exponent:.4f} {fit.power_law.coefficient:.2e}")
    -1.5000 5.00e-04
    >>> fit.n_points, fit.is_zero, fit.residual_rms < 1e-12
    (31, False, True)
    """

    power_law: PowerLaw
    complex_coefficient: complex
    phase_error: float
    residual_rms: float
    residual_max: float
    exponent_stderr: float
    band_hz: tuple[float, float]
    n_points: int
    is_zero: bool = False

    def to_json(self) -> dict[str, Any]:
        """JSON-serialisable summary: the power law plus the fit diagnostics.

        Returns
        -------
        dict
            ``coefficient`` and ``exponent`` (:meth:`PowerLaw.to_json`) and every other field
            (``complex_coefficient`` as ``[re, im]``, ``band_hz`` as a list).
        """
        out: dict[str, Any] = self.power_law.to_json()
        out.update(
            {
                "complex_coefficient": [
                    float(self.complex_coefficient.real),
                    float(self.complex_coefficient.imag),
                ],
                "phase_error": float(self.phase_error),
                "residual_rms": float(self.residual_rms),
                "residual_max": float(self.residual_max),
                "exponent_stderr": float(self.exponent_stderr),
                "band_hz": [float(self.band_hz[0]), float(self.band_hz[1])],
                "n_points": int(self.n_points),
                "is_zero": bool(self.is_zero),
            }
        )
        return out


def _validate(
    omega: npt.ArrayLike, H: npt.ArrayLike, band_hz: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray, tuple[float, float], np.ndarray]:
    omega = np.asarray(omega, dtype=float)
    H = np.asarray(H, dtype=complex)
    if omega.ndim != 1 or omega.size == 0:
        raise ValueError("omega must be a non-empty 1-D array")
    if H.shape[0] != omega.shape[0]:
        raise ValueError(f"H has {H.shape[0]} rows, omega has {omega.shape[0]} samples")
    if not np.all(np.isfinite(omega)):
        raise ValueError("omega contains non-finite values")
    if not np.all(np.isfinite(H)):
        raise ValueError("H contains non-finite values")
    if np.any(omega <= 0):
        raise ValueError("omega must be positive")
    try:
        lo, hi = (float(b) for b in band_hz)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"band_hz must be a pair of numbers, got {band_hz!r}") from exc
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"band_hz must satisfy 0 < low < high, got {band_hz!r}")
    f = omega / (2 * np.pi)
    tol = 1e-12
    if lo < f.min() * (1 - tol) or hi > f.max() * (1 + tol):
        raise ValueError(
            f"band_hz {band_hz!r} is outside the data range [{f.min():g}, {f.max():g}] Hz"
        )
    mask = (f >= lo * (1 - tol)) & (f <= hi * (1 + tol))
    if np.count_nonzero(mask) < 3:
        raise ValueError(f"band_hz {band_hz!r} holds {np.count_nonzero(mask)} samples, need 3")
    return omega, H, (lo, hi), mask


def _check_options(weighting: str, zero_atol: float) -> None:
    if weighting not in ("relative", "absolute"):
        raise ValueError(f"weighting must be 'relative' or 'absolute', got {weighting!r}")
    check_nonnegative("zero_atol", zero_atol)


def _fit_one(
    w: np.ndarray,
    h: np.ndarray,
    band: tuple[float, float],
    weighting: Literal["relative", "absolute"],
    zero_atol: float,
) -> PowerLawFit:
    n = w.size
    mag = np.abs(h)
    if np.max(mag) <= zero_atol:
        return PowerLawFit(
            power_law=PowerLaw(0.0, 0.0),
            complex_coefficient=0j,
            phase_error=0.0,
            residual_rms=0.0,
            residual_max=0.0,
            exponent_stderr=0.0,
            band_hz=band,
            n_points=n,
            is_zero=True,
        )
    nz = mag > 0
    if np.count_nonzero(nz) < 3:
        raise ValueError("H has fewer than 3 non-zero samples in the band")
    x = np.log(w[nz])
    y = np.log(mag[nz])
    xm = x.mean()
    sxx = np.sum((x - xm) ** 2)
    alpha = float(np.sum((x - xm) * (y - y.mean())) / sxx)
    resid = y - y.mean() - alpha * (x - xm)
    dof = x.size - 2
    stderr = float(np.sqrt(np.sum(resid**2) / dof / sxx)) if dof > 0 else float("nan")

    p = np.power(1j * w[nz], alpha)
    wts = 1.0 / mag[nz] ** 2 if weighting == "relative" else np.ones(x.size)
    c = complex(np.sum(wts * np.conj(p) * h[nz]) / np.sum(wts * np.abs(p) ** 2))
    creal = float(c.real)
    phase = float(np.angle(c * np.sign(creal))) if creal != 0 else float(np.pi / 2)
    err = np.abs(h - creal * np.power(1j * w, alpha))
    return PowerLawFit(
        power_law=PowerLaw(creal, alpha),
        complex_coefficient=c,
        phase_error=phase,
        residual_rms=float(np.linalg.norm(err) / np.linalg.norm(h)),
        residual_max=float(np.max(err[nz] / mag[nz])),
        exponent_stderr=stderr,
        band_hz=band,
        n_points=n,
    )


def fit_power_law(
    omega: npt.ArrayLike,
    H: npt.ArrayLike,
    band_hz: tuple[float, float],
    weighting: Literal["relative", "absolute"] = "relative",
    zero_atol: float = 0.0,
) -> PowerLawFit:
    """Fit ``H(jω) ≈ c (jω)^α`` inside a frequency band (the fits of eqs. 37–38).

    1. ``α``: least-squares slope of ``log|H|`` against ``log ω`` over the band, with its
       standard error.
    2. ``c``: linear least squares of ``H ≈ c (jω)^α`` (complex ``c``); with
       ``weighting="relative"`` (default) each sample is weighted by ``1/|H|²`` so that all
       decades of a steep power law count equally, ``"absolute"`` is the plain least squares.
    3. The model keeps ``Re(c)`` (a real transfer function has a real coefficient); the angle
       of ``c`` from the real axis is reported as ``phase_error``.

    If ``max |H| <= zero_atol`` in the band (default: ``H`` identically zero),
    ``PowerLaw(0, 0)`` is returned with ``is_zero=True``. Isolated exact zeros are left out of
    the regression and of the relative weights (they still count in ``residual_rms``).

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], 1-D, positive.
    H : array_like
        Complex frequency response at ``omega``, same length.
    band_hz : tuple of float
        ``(f_low, f_high)`` in Hz, inside the data range and holding at least 3 samples.
    weighting : {"relative", "absolute"}
        Weighting of the coefficient least squares.
    zero_atol : float
        Absolute threshold below which the entry is reported as zero (e.g. the ``~1e−20``
        rounding residue of an entry that vanishes analytically). Default 0.

    Returns
    -------
    PowerLawFit
        The term ``Re(c) s^α`` with its diagnostics.

    Raises
    ------
    ValueError
        Empty or mismatched arrays, non-finite values, non-positive ``omega``, a band outside
        the data or with fewer than 3 samples, or fewer than 3 non-zero samples of ``H``.

    Examples
    --------
    The end receptance ``G`` of the paper's element (eq. 36) is close to ``γ s^{−3/2}`` below
    10³ Hz (eq. 38):

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import fit_power_law
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> G = wn.free_end_relations(omega, paper.BEAM).G
    >>> fit = fit_power_law(omega, G, (1.0, 1.0e3))
    >>> print(f"alpha = {fit.power_law.exponent:.3f}, c = {fit.power_law.coefficient:.2e}")
    alpha = -1.497, c = 1.28e-03
    >>> print(f"{fit.phase_error:.3f} rad")
    -0.006 rad
    """
    _check_options(weighting, zero_atol)
    omega, H, band, mask = _validate(omega, H, band_hz)
    if H.ndim != 1:
        raise ValueError("H must be 1-D; use fit_power_law_array for matrix-valued data")
    return _fit_one(omega[mask], H[mask], band, weighting, float(zero_atol))


def fit_power_law_array(
    omega: npt.ArrayLike,
    H: npt.ArrayLike,
    band_hz: tuple[float, float],
    weighting: Literal["relative", "absolute"] = "relative",
    zero_atol: float = 0.0,
) -> Any:
    """Entry-wise :func:`fit_power_law` of array-valued data ``H`` of shape ``(n_freq, ...)``.

    Used for the matrix blocks of eqs. (33)–(36), e.g. the 2×2 ``S̃`` of eq. (37).

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], shape ``(n_freq,)``.
    H : array_like
        Shape ``(n_freq, ...)``, e.g. ``S`` ``(n_freq, 2, 2)``, ``V`` ``(n_freq, 2)``.
    band_hz : tuple of float
        Fit band [Hz].
    weighting : {"relative", "absolute"}
        See :func:`fit_power_law`.
    zero_atol : float
        See :func:`fit_power_law`.

    Returns
    -------
    PowerLawFit or nested list of PowerLawFit
        Nested lists mirroring ``H.shape[1:]`` (a single fit for 1-D ``H``).

    Raises
    ------
    ValueError
        As :func:`fit_power_law`.

    Examples
    --------
    The scattering matrix of the paper's free end (eq. 37): three constant entries and the
    small ``S21 ≈ −10⁻¹³ s³`` that section 4 drops:

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import fit_power_law_array
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> S = wn.free_end_relations(omega, paper.BEAM).S
    >>> fits = fit_power_law_array(omega, S, (1.0, 1.0e3))
    >>> [[round(2 * f.power_law.exponent) / 2 for f in row] for row in fits]
    [[0.0, 0.0], [3.0, 0.0]]
    >>> print(f"{fits[0][0].power_law.coefficient:.3f} {fits[0][1].power_law.coefficient:.3f}")
    1.000 2.000
    >>> print(f"{fits[1][0].power_law.coefficient:.0e}")
    -1e-13
    """
    _check_options(weighting, zero_atol)
    omega, H, band, mask = _validate(omega, H, band_hz)
    w = omega[mask]
    Hb = H[mask]

    def build(idx: tuple[int, ...]) -> Any:
        depth = len(idx)
        if depth == Hb.ndim - 1:
            return _fit_one(w, Hb[(slice(None), *idx)], band, weighting, float(zero_atol))
        return [build((*idx, i)) for i in range(Hb.shape[depth + 1])]

    return build(())


def round_exponent(alpha: float, denominator: int = 2) -> tuple[float, float]:
    """Nearest multiple of ``1/denominator`` to an identified exponent, and the distance.

    The fitted exponents of eqs. (37)–(38) are restated as half-integers (``s^{±3/2}``) before
    the compensator of eq. (39) is designed.

    Parameters
    ----------
    alpha : float
        Identified exponent, e.g. ``-1.4998``.
    denominator : int
        Grid ``1/denominator`` (2: half-integers, as the ``s^{±3/2}`` terms of eqs. 37–38).

    Returns
    -------
    nearest, distance : float
        The nearest grid value and ``|alpha − nearest|``.

    Raises
    ------
    ValueError
        If ``denominator`` is not a positive integer or ``alpha`` is not finite.

    Examples
    --------
    >>> from wavenb.control import round_exponent
    >>> nearest, distance = round_exponent(-1.4971)
    >>> print(nearest, f"{distance:.4f}")
    -1.5 0.0029
    >>> round_exponent(0.34, denominator=3)[0] == 1 / 3
    True
    """
    denominator = check_positive_int("denominator", denominator)
    check_finite("alpha", alpha)
    nearest = round(float(alpha) * denominator) / denominator
    return float(nearest), float(abs(float(alpha) - nearest))


# --------------------------------------------------------------------------------------
# The whole free-end model of eqs. (37)–(38)
# --------------------------------------------------------------------------------------

#: Entry names of the free-end model, in the column order of ``data/fig5_scattering.csv``.
ENTRY_NAMES: tuple[str, ...] = ("S11", "S12", "S21", "S22", "V1", "V2", "J1", "J2", "G")


def fit_coefficient(
    omega: npt.ArrayLike,
    H: npt.ArrayLike,
    exponent: float,
    band_hz: tuple[float, float],
    weighting: Literal["relative", "absolute"] = "relative",
) -> complex:
    """Least-squares complex ``c`` of ``H ≈ c (jω)^exponent`` in a band, the exponent given.

    Used to restate an identified power law of eqs. (37)–(38) with its exponent rounded (e.g.
    to the nearest half). Same weighting as step 2 of :func:`fit_power_law`.

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], 1-D, positive.
    H : array_like
        Complex frequency response at ``omega``, same length.
    exponent : float
        The fixed exponent ``α``.
    band_hz : tuple of float
        ``(f_low, f_high)`` in Hz, inside the data range.
    weighting : {"relative", "absolute"}
        ``"relative"`` weights each sample by ``1/|H|²``; ``"absolute"`` is plain least squares.

    Returns
    -------
    complex
        The coefficient ``c`` (0 if ``H`` vanishes in the band).  Its real part is the model's
        coefficient; its imaginary part shows how far the data are from a real power law.

    Raises
    ------
    ValueError
        Bad arrays or band (see :func:`fit_power_law`), or a non-finite ``exponent``.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import fit_coefficient
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> G = wn.free_end_relations(omega, paper.BEAM).G
    >>> c = fit_coefficient(omega, G, -1.5, (1.0, 1.0e3))
    >>> exact = 2**0.5 / (paper.BEAM.EI**0.25 * paper.BEAM.rhoA**0.75)  # continuous beam
    >>> print(f"{c.real:.3e} (continuous beam {exact:.3e})")
    1.303e-03 (continuous beam 1.298e-03)
    """
    _check_options(weighting, 0.0)
    check_finite("exponent", exponent)
    omega, H, _, mask = _validate(omega, H, band_hz)
    w, h = omega[mask], H[mask]
    nz = np.abs(h) > 0
    if np.count_nonzero(nz) == 0:
        return 0j
    p = np.power(1j * w[nz], float(exponent))
    wts = 1.0 / np.abs(h[nz]) ** 2 if weighting == "relative" else np.ones(p.size)
    return complex(np.sum(wts * np.conj(p) * h[nz]) / np.sum(wts * np.abs(p) ** 2))


def model_relative_error(law: PowerLaw, omega: npt.ArrayLike, H: npt.ArrayLike) -> np.ndarray:
    """``|H − c (jω)^α| / |H|`` pointwise: how far a fitted term departs from the data.

    Parameters
    ----------
    law : PowerLaw
        The fitted term ``c s^α``.
    omega : array_like
        Angular frequencies [rad/s].
    H : array_like
        Complex frequency response at ``omega``, same shape.

    Returns
    -------
    numpy.ndarray
        Relative error, shape of ``omega`` (``inf`` or ``nan`` where ``H = 0``).

    Examples
    --------
    >>> from wavenb.control import PowerLaw, model_relative_error
    >>> omega = np.array([1.0, 10.0, 100.0])
    >>> H = 2.0 * (1j * omega) ** 0.5
    >>> model_relative_error(PowerLaw(2.2, 0.5), omega, H).round(6).tolist()
    [0.1, 0.1, 0.1]
    """
    omega = np.asarray(omega, dtype=float)
    H = np.asarray(H, dtype=complex)
    return np.abs(H - law(1j * omega)) / np.abs(H)


@dataclass(frozen=True)
class FreeEndModelFit:
    """Power-law fits of all nine free-end entries (eqs. 37–38), see :func:`fit_free_end_model`.

    Parameters
    ----------
    fits : dict of str to PowerLawFit
        One fit per entry of :data:`ENTRY_NAMES`.
    nearest_half : dict of str to PowerLaw
        The same entries restated with the exponent rounded to the nearest half and the
        coefficient refitted for that exponent (:func:`fit_coefficient`, real part).
    band_hz : tuple of float
        The fit band [Hz].
    weighting : str
        Weighting of the coefficient least squares.

    Attributes
    ----------
    power_laws : dict of str to PowerLaw
        The identified terms ``c s^α`` by entry name.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import fit_free_end_model
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> fit = fit_free_end_model(omega, rel.columns(), (1.0, 1.0e3))
    >>> print(f"{fit.power_laws['V1'].exponent:.3f}", fit.nearest_half["V1"].exponent)
    -1.497 -1.5
    >>> model = fit.model(rounded=True)
    >>> print(f"{model.G.coefficient:.3e} s^{model.G.exponent}")
    1.303e-03 s^-1.5
    """

    fits: dict[str, PowerLawFit]
    nearest_half: dict[str, PowerLaw]
    band_hz: tuple[float, float]
    weighting: str

    @property
    def power_laws(self) -> dict[str, PowerLaw]:
        """The identified terms ``c s^α`` by entry name."""
        return {name: fit.power_law for name, fit in self.fits.items()}

    def model(self, rounded: bool = False) -> FittedModel:
        """The fitted model as a :class:`~wavenb.control.FittedModel`.

        Parameters
        ----------
        rounded : bool
            ``False`` (default): the identified exponents, with :attr:`nearest_half` attached as
            the model's refits.  ``True``: the exponents are the nearest halves and the
            coefficients refitted for them (:attr:`nearest_half`).

        Returns
        -------
        FittedModel
            The model of eqs. (37)–(38).
        """
        laws = self.nearest_half if rounded else self.power_laws
        return FittedModel.from_entries(laws, nearest_half=None if rounded else self.nearest_half)

    def layout(self, laws: dict[str, PowerLaw] | None = None) -> dict[str, Any]:
        """The terms arranged as ``{"S": [[…], […]], "V": […], "J": […], "G": …}``.

        Parameters
        ----------
        laws : dict of str to PowerLaw, optional
            Terms by entry name (default: the identified :attr:`power_laws`).

        Returns
        -------
        dict
            ``S`` 2×2, ``V`` 2, ``J`` 2 lists and ``G`` of :class:`PowerLaw`, the layout of
            ``data/model.json``.
        """
        p = self.power_laws if laws is None else laws
        return {"S": [[p["S11"], p["S12"]], [p["S21"], p["S22"]]], "V": [p["V1"], p["V2"]],
                "J": [p["J1"], p["J2"]], "G": p["G"]}

    def to_json(self, extra: dict[str, Any] | None = None) -> dict[str, Any]:
        """The ``"fit"`` entry of ``data/model.json`` (the layout the README describes).

        Every entry holds ``coefficient`` and ``exponent`` as identified (full precision),
        plus its diagnostics (:meth:`PowerLawFit.to_json`), ``exponent_nearest_half`` and
        ``coefficient_at_nearest_half``.

        Parameters
        ----------
        extra : dict, optional
            Keys added at the top level (e.g. the frequency grid used).

        Returns
        -------
        dict
            JSON-serialisable mapping.
        """

        def entry(name: str) -> dict[str, Any]:
            out = self.fits[name].to_json()
            out["exponent_nearest_half"] = self.nearest_half[name].exponent
            out["coefficient_at_nearest_half"] = self.nearest_half[name].coefficient
            return out

        out: dict[str, Any] = {
            "S": [[entry("S11"), entry("S12")], [entry("S21"), entry("S22")]],
            "V": [entry("V1"), entry("V2")],
            "J": [entry("J1"), entry("J2")],
            "G": entry("G"),
            "band_hz": [float(self.band_hz[0]), float(self.band_hz[1])],
            "weighting": self.weighting,
            "entry_meaning": "coefficient * s**exponent, s = j*omega (rad/s), principal branch",
        }
        if extra:
            out.update(extra)
        return out


def fit_free_end_model(
    omega: npt.ArrayLike,
    entries: dict[str, npt.ArrayLike],
    band_hz: tuple[float, float],
    weighting: Literal["relative", "absolute"] = "relative",
) -> FreeEndModelFit:
    """Fit every entry of the free-end relations with ``c s^α`` (the model of eqs. 37–38).

    Each of the nine entries of eqs. (33)–(36) is fitted by :func:`fit_power_law`; each
    exponent is also rounded to the nearest half and its coefficient refitted
    (:func:`round_exponent`, :func:`fit_coefficient`).

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], 1-D.
    entries : dict
        Complex frequency responses by name, all of :data:`ENTRY_NAMES` (e.g.
        ``wavenb.scattering.FreeEndRelations.columns()``).
    band_hz : tuple of float
        Fit band [Hz].
    weighting : {"relative", "absolute"}
        See :func:`fit_power_law`.

    Returns
    -------
    FreeEndModelFit
        The nine fits and their nearest-half restatements.

    Raises
    ------
    ValueError
        If an entry of :data:`ENTRY_NAMES` is missing, or as :func:`fit_power_law`.

    Examples
    --------
    The paper's element: ``V₁`` and ``G`` fall as ``s^{−3/2}`` and ``G ≈ 2 V₁`` (eqs. 37–38):

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import fit_free_end_model
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> fit = fit_free_end_model(omega, rel.columns(), (1.0, 1.0e3))
    >>> half = fit.nearest_half
    >>> print(half["V1"].exponent, half["G"].exponent)
    -1.5 -1.5
    >>> print(f"{half['G'].coefficient / half['V1'].coefficient:.3f}")
    2.000
    """
    missing = [name for name in ENTRY_NAMES if name not in entries]
    if missing:
        raise ValueError(f"entries lack {missing}")
    fits = {name: fit_power_law(omega, entries[name], band_hz, weighting)
            for name in ENTRY_NAMES}
    halves = {}
    for name, fit in fits.items():
        alpha = round_exponent(fit.power_law.exponent)[0]
        c = fit_coefficient(omega, entries[name], alpha, band_hz, weighting)
        halves[name] = PowerLaw(float(c.real), alpha)
    return FreeEndModelFit(fits=fits, nearest_half=halves, band_hz=fits["G"].band_hz,
                           weighting=weighting)


# --- the fitted model of eqs. (37)–(38) -----------------------------------------------------

ENTRY_LAYOUT: dict[str, tuple[str, tuple[int, ...]]] = {
    "S11": ("S", (0, 0)), "S12": ("S", (0, 1)), "S21": ("S", (1, 0)), "S22": ("S", (1, 1)),
    "V1": ("V", (0,)), "V2": ("V", (1,)), "J1": ("J", (0,)), "J2": ("J", (1,)), "G": ("G", ()),
}
"""Where each named entry sits in the model (block, index)."""


@dataclass(frozen=True)
class DroppedTerm:
    """A fitted entry that is not of the form needed for a frequency-independent loop.

    Section 4 sets such "small terms" of eq. (37) to zero; :meth:`FittedModel.frequency_independent`
    reports each one with its level relative to the kept entries.

    Parameters
    ----------
    name : str
        Entry name (``"S21"``, ``"V2"``, …, see :data:`ENTRY_LAYOUT`).
    term : PowerLaw
        The dropped term ``c s^α``.
    f_ref_hz : float
        Frequency [Hz] at which the level is measured.
    level_db : float
        ``20 log10(|term| / |reference|)`` at ``f_ref_hz``, the reference being the largest kept
        entry of the same block row (the paper's "about 40 dB at 10³ Hz").

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> for d in model.frequency_independent().dropped:
    ...     print(d.name, d.term.exponent, f"{d.level_db:.1f} dB")
    S21 3.0 -30.1 dB
    V2 1.5 -36.1 dB
    """

    name: str
    term: PowerLaw
    f_ref_hz: float
    level_db: float


@dataclass(frozen=True)
class ConstantLoopModel:
    """The fitted model reduced to the terms that ``P = g s^a`` turns into constants.

    ``S̃ = S0``, ``V = v s^{−a}``, ``J = j0``, ``G = γ s^{−a}`` (eqs. 37–38 with the small terms
    set to zero): with ``P = g s^a`` (eq. 39) the closed loop ``D`` of eq. (26) is then
    frequency independent (:func:`~wavenb.control.constant_closed_loop`).

    Parameters
    ----------
    S0 : ndarray, shape (2, 2)
        Constant scattering matrix ``S̃``.
    v : ndarray, shape (2,)
        Coefficients of ``V = v s^{−a}`` [1/N · s^a].
    j0 : ndarray, shape (2,)
        Constant ``J`` [m].
    gamma : float
        Coefficient ``γ`` of ``G = γ s^{−a}`` [m/N · s^a].
    exponent : float
        ``a`` (3/2 for the beam): the compensator is ``g s^a``.
    dropped : tuple of DroppedTerm, optional
        The entries left out, with their levels.  Default: none.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> cm = model.frequency_independent()
    >>> cm.exponent, cm.S0.round(3).tolist()
    (1.5, [[1.0, 2.0], [0.0, -1.0]])
    >>> print(f"gamma = {cm.gamma:.3e}, gamma / v1 = {cm.gamma / cm.v[0]:.3f}")
    gamma = 1.303e-03, gamma / v1 = 2.000
    """

    S0: NDArray[np.float64]
    v: NDArray[np.float64]
    j0: NDArray[np.float64]
    gamma: float
    exponent: float
    dropped: tuple[DroppedTerm, ...] = ()


def _power_law_from(data: Any, name: str) -> PowerLaw:
    if isinstance(data, PowerLaw):
        term = data
    elif isinstance(data, Mapping):
        term = PowerLaw.from_json(dict(data))
    else:
        raise ValueError(f"{name}: expected a {{'coefficient', 'exponent'}} entry, got {data!r}")
    check_finite(f"{name}.coefficient", term.coefficient)
    check_finite(f"{name}.exponent", term.exponent)
    return term


@dataclass(frozen=True)
class FittedModel:
    """The fitted scattering model ``b̃ = S̃ ã + V u``, ``y = J ã + G u`` (eqs. 37–38).

    Every entry is a :class:`~wavenb.control.PowerLaw` ``c s^α``, the model of eqs. (33)–(36)
    identified from frequency-response data (:meth:`fit`) or read from the ``"fit"`` entry of
    ``data/model.json`` (:meth:`from_json`).  Layout as in ``data/model.json`` (see the README):
    ``S`` 2×2, ``V`` 2, ``J`` 2, ``G`` scalar.  :meth:`evaluate` gives the matrices of
    eqs. (21) and (23) with the shapes that :func:`~wavenb.control.closed_loop_map` takes, and
    :meth:`frequency_independent` the reduction used by the design of eq. (39).

    Parameters
    ----------
    S : tuple of tuple of PowerLaw
        ``S̃`` (eq. 37), 2×2, dimensionless.
    V : tuple of PowerLaw
        ``V`` (eq. 37), two entries [1/N].
    J : tuple of PowerLaw
        ``J`` (eq. 38), two entries [m].
    G : PowerLaw
        ``G`` (eq. 38) [m/N].
    nearest_half : mapping of str to PowerLaw, optional
        Refits with the exponent fixed at the nearest half-integer, by entry name.

    Examples
    --------
    The paper's element, fitted over 1 Hz – 1 kHz: ``G ≈ 1.3e−3 s^{−3/2}`` (the paper prints
    1.0e−3) and ``V₁ = G/2``:

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> print(f"G = {model.G.coefficient:.2e} s^{model.G.exponent}")
    G = 1.30e-03 s^-1.5
    >>> S, V, J, G = model.evaluate(1j * omega)
    >>> S.shape, V.shape, J.shape, G.shape
    ((61, 2, 2), (61, 2, 1), (61, 1, 2), (61, 1, 1))
    >>> FittedModel.from_json(model.to_json()) == model
    True
    """

    S: tuple[tuple[PowerLaw, PowerLaw], tuple[PowerLaw, PowerLaw]]
    V: tuple[PowerLaw, PowerLaw]
    J: tuple[PowerLaw, PowerLaw]
    G: PowerLaw
    nearest_half: Mapping[str, PowerLaw] = field(default_factory=dict)
    """Optional refits with the exponent fixed at the nearest half-integer, by entry name
    (``"S11"``, …, ``"V1"``, ``"J2"``, ``"G"``), read from the ``exponent_nearest_half`` /
    ``coefficient_at_nearest_half`` keys of ``data/model.json`` when present."""

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> FittedModel:
        """Build from the ``"fit"`` entry of ``data/model.json`` (extra keys are ignored).

        Parameters
        ----------
        data : mapping
            ``{"S": [[e, e], [e, e]], "V": [e, e], "J": [e, e], "G": e}`` with every ``e`` a
            ``{"coefficient", "exponent"}`` mapping or a :class:`PowerLaw`; the optional keys
            ``coefficient_at_nearest_half`` and ``exponent_nearest_half`` of an entry fill
            :attr:`nearest_half`.

        Returns
        -------
        FittedModel

        Raises
        ------
        ValueError
            Missing keys, wrong layout or non-finite numbers.
        """
        if not isinstance(data, Mapping):
            raise ValueError(f"the fit must be a mapping, got {type(data).__name__}")
        try:
            S, V, J, G = data["S"], data["V"], data["J"], data["G"]
        except KeyError as exc:
            raise ValueError(f"the fit has no entry {exc.args[0]!r}") from None
        if len(S) != 2 or any(len(row) != 2 for row in S) or len(V) != 2 or len(J) != 2:
            raise ValueError("the fit must have S 2×2, V 2 and J 2 entries")
        s_terms = tuple(tuple(_power_law_from(S[i][k], f"S{i + 1}{k + 1}") for k in range(2))
                        for i in range(2))
        entries = {f"S{i + 1}{k + 1}": S[i][k] for i in range(2) for k in range(2)}
        entries.update({f"V{i + 1}": V[i] for i in range(2)})
        entries.update({f"J{i + 1}": J[i] for i in range(2)})
        entries["G"] = G
        nearest = {}
        for name, entry in entries.items():
            if isinstance(entry, Mapping) and "coefficient_at_nearest_half" in entry:
                nearest[name] = _power_law_from(
                    {"coefficient": entry["coefficient_at_nearest_half"],
                     "exponent": entry["exponent_nearest_half"]}, f"{name} (nearest half)")
        return cls(S=s_terms,  # type: ignore[arg-type]
                   V=tuple(_power_law_from(V[i], f"V{i + 1}") for i in range(2)),  # type: ignore[arg-type]
                   J=tuple(_power_law_from(J[i], f"J{i + 1}") for i in range(2)),  # type: ignore[arg-type]
                   G=_power_law_from(G, "G"), nearest_half=nearest)

    @classmethod
    def from_power_laws(cls, laws: Mapping[str, Any]) -> FittedModel:
        """Build from a ``{"S": [[…], […]], "V": […], "J": […], "G": …}`` mapping.

        Parameters
        ----------
        laws : mapping
            ``{"coefficient", "exponent"}`` entries or :class:`PowerLaw` in the ``model.json``
            layout, e.g. :func:`wavenb.reference.free_end_power_laws`.

        Returns
        -------
        FittedModel

        Raises
        ------
        ValueError
            As :meth:`from_json`.
        """
        return cls.from_json(laws)

    @classmethod
    def from_entries(cls, laws: Mapping[str, PowerLaw],
                     nearest_half: Mapping[str, PowerLaw] | None = None) -> FittedModel:
        """Build from terms by entry name (``"S11"`` … ``"G"``, see :data:`ENTRY_LAYOUT`).

        Parameters
        ----------
        laws : mapping of str to PowerLaw
            All nine entries by name (extra names are ignored).
        nearest_half : mapping of str to PowerLaw, optional
            Nearest-half refits by entry name (default: none).

        Returns
        -------
        FittedModel

        Raises
        ------
        ValueError
            If an entry is missing or not finite.
        """
        missing = [name for name in ENTRY_LAYOUT if name not in laws]
        if missing:
            raise ValueError(f"laws lacks the entries {missing}")
        t = {name: _power_law_from(laws[name], name) for name in ENTRY_LAYOUT}
        return cls(S=((t["S11"], t["S12"]), (t["S21"], t["S22"])), V=(t["V1"], t["V2"]),
                   J=(t["J1"], t["J2"]), G=t["G"], nearest_half=dict(nearest_half or {}))

    @classmethod
    def fit(cls, omega: ArrayLike, S: ArrayLike, V: ArrayLike, J: ArrayLike, G: ArrayLike,
            band_hz: tuple[float, float]) -> FittedModel:
        """Fit every entry with ``c s^α``, exponent rounded to the nearest half (eqs. 37–38).

        :func:`~wavenb.control.fit_free_end_model` identifies each exponent in ``band_hz``; it
        is rounded to the nearest half and the coefficient refitted for it (relative least
        squares, real part).

        Parameters
        ----------
        omega : array_like, shape (nf,)
            Angular frequencies [rad/s], positive.
        S : array_like, shape (nf, 2, 2)
            ``S̃`` of eq. (34).
        V : array_like, shape (nf, 2)
            ``V`` of eq. (34) [1/N].
        J : array_like, shape (nf, 2)
            ``J`` of eq. (36) [m].
        G : array_like, shape (nf,)
            ``G`` of eq. (36) [m/N].
        band_hz : tuple of float
            Fit band ``(f_low, f_high)`` [Hz].

        Returns
        -------
        FittedModel
            With half-integer exponents.
        """
        S, V, J = np.asarray(S), np.asarray(V), np.asarray(J)
        data = {"S11": S[:, 0, 0], "S12": S[:, 0, 1], "S21": S[:, 1, 0], "S22": S[:, 1, 1],
                "V1": V[:, 0], "V2": V[:, 1], "J1": J[:, 0], "J2": J[:, 1], "G": np.asarray(G)}
        return fit_free_end_model(omega, data, band_hz).model(rounded=True)

    def entries(self) -> dict[str, PowerLaw]:
        """The nine terms by entry name.

        Returns
        -------
        dict of str to PowerLaw
            Keys ``"S11"`` … ``"G"`` in the order of :data:`ENTRY_LAYOUT`.
        """
        return {"S11": self.S[0][0], "S12": self.S[0][1], "S21": self.S[1][0],
                "S22": self.S[1][1], "V1": self.V[0], "V2": self.V[1], "J1": self.J[0],
                "J2": self.J[1], "G": self.G}

    def rounded(self) -> FittedModel:
        """The model with each entry's nearest-half refit (:attr:`nearest_half`) where present.

        Returns
        -------
        FittedModel
            Without refits of its own.
        """
        laws = {name: self.nearest_half.get(name, term) for name, term in self.entries().items()}
        return FittedModel.from_entries(laws)

    def without(self, zero: Mapping[str, bool]) -> FittedModel:
        """The model with the entries named ``True`` in ``zero`` set to ``0 s^0``.

        Section 4 drops the terms that vanish for a uniform continuous beam; the mask comes
        from the reference (``wavenb.reference.free_end_scattering``) in the paper layer
        (:func:`wavenb.paper.structural_zeros`).

        Parameters
        ----------
        zero : mapping of str to bool
            Entry names to set to zero; names absent or ``False`` are kept.

        Returns
        -------
        FittedModel
        """
        laws = {name: PowerLaw(0.0, 0.0) if zero.get(name, False) else term
                for name, term in self.entries().items()}
        return FittedModel.from_entries(laws)

    def to_json(self) -> dict[str, Any]:
        """The ``data/model.json`` layout.

        Returns
        -------
        dict
            ``{"S": [[e, e], [e, e]], "V": [e, e], "J": [e, e], "G": e}``, every ``e`` a
            ``{"coefficient", "exponent"}`` mapping (without the nearest-half refits).
        """
        return {"S": [[t.to_json() for t in row] for row in self.S],
                "V": [t.to_json() for t in self.V],
                "J": [t.to_json() for t in self.J],
                "G": self.G.to_json()}

    def evaluate(self, s: ArrayLike) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """The model's matrices of eqs. (21) and (23) at ``s``.

        Parameters
        ----------
        s : array_like
            Laplace variable, e.g. ``1j * omega``; any shape ``(...)``.

        Returns
        -------
        S, V, J, G : ndarray
            ``S̃ (..., 2, 2)``, ``V (..., 2, 1)``, ``J (..., 1, 2)``, ``G (..., 1, 1)``, complex.
        """
        s = np.asarray(s, dtype=complex)
        S = np.stack([np.stack([t(s) for t in row], -1) for row in self.S], -2)
        V = np.stack([t(s) for t in self.V], -1)[..., :, None]
        J = np.stack([t(s) for t in self.J], -1)[..., None, :]
        G = self.G(s)[..., None, None]
        return S, V, J, G

    def frequency_independent(self, exponent: float | None = None, f_ref_hz: float = 1e3,
                              tol: float = 0.05) -> ConstantLoopModel:
        """Reduce to the terms that ``P = g s^a`` turns into constants (eqs. 37–39).

        With ``a = −α_G`` rounded to a half-integer (``exponent`` overrides it), the kept
        terms are those with exponent (within ``tol``) ``0`` in ``S``, ``−a`` in ``V``, ``0``
        in ``J``, ``−a`` in ``G``; their exponents are snapped to these values.  The others
        are dropped (the paper's "small terms ... set to zero") and reported with their level
        relative to the kept entries of the same block row at ``f_ref_hz``.  When the fit
        carries a refit at the snapped exponent (:attr:`nearest_half`), that coefficient is
        used, so that ``c s^a`` is the least-squares fit with the exponent the loop needs.

        Parameters
        ----------
        exponent : float, optional
            ``a``; default ``−α_G`` rounded to the nearest half.
        f_ref_hz : float
            Frequency [Hz] at which the levels of the dropped terms are reported (default 10³).
        tol : float
            Tolerance on the exponents (default 0.05).

        Returns
        -------
        ConstantLoopModel

        Raises
        ------
        ValueError
            If ``G`` or the first entry of ``V`` is zero or not of the form ``c s^{−a}``.
        """
        if exponent is None:
            exponent = round(-2.0 * self.G.exponent) / 2.0
        a = check_finite("exponent", exponent)
        tol = check_finite("tol", tol)
        f_ref = check_finite("f_ref_hz", f_ref_hz)
        s_ref = 2j * np.pi * f_ref
        dropped: list[DroppedTerm] = []

        def keep(term: PowerLaw, want: float) -> bool:
            return term.coefficient != 0.0 and abs(term.exponent - want) <= tol

        def mag(term: PowerLaw) -> float:
            return float(abs(term(s_ref)))

        def coef(name: str, term: PowerLaw, want: float) -> float:
            alt = self.nearest_half.get(name)
            if alt is not None and alt.exponent == want:
                return float(alt.coefficient)
            return float(term.coefficient)

        if not keep(self.G, -a):
            raise ValueError(f"G = {self.G} is not of the form γ s^{-a:g}")
        S0 = np.zeros((2, 2))
        for i in range(2):
            kept = [mag(t) for t in self.S[i] if keep(t, 0.0)]
            ref = max(kept) if kept else 1.0
            for k, t in enumerate(self.S[i]):
                if keep(t, 0.0):
                    S0[i, k] = coef(f"S{i + 1}{k + 1}", t, 0.0)
                elif t.coefficient != 0.0:
                    dropped.append(DroppedTerm(f"S{i + 1}{k + 1}", t, f_ref,
                                               float(20 * np.log10(mag(t) / ref))))
        v = np.zeros(2)
        kept_v = [mag(t) for t in self.V if keep(t, -a)]
        if not keep(self.V[0], -a):
            raise ValueError(f"V1 = {self.V[0]} is not of the form v s^{-a:g}")
        for i, t in enumerate(self.V):
            if keep(t, -a):
                v[i] = coef(f"V{i + 1}", t, -a)
            elif t.coefficient != 0.0:
                dropped.append(DroppedTerm(f"V{i + 1}", t, f_ref,
                                           float(20 * np.log10(mag(t) / max(kept_v)))))
        j0 = np.zeros(2)
        kept_j = [mag(t) for t in self.J if keep(t, 0.0)]
        for i, t in enumerate(self.J):
            if keep(t, 0.0):
                j0[i] = coef(f"J{i + 1}", t, 0.0)
            elif t.coefficient != 0.0:
                ref = max(kept_j) if kept_j else 1.0
                dropped.append(DroppedTerm(f"J{i + 1}", t, f_ref,
                                           float(20 * np.log10(mag(t) / ref))))
        return ConstantLoopModel(S0=S0, v=v, j0=j0, gamma=coef("G", self.G, -a),
                                 exponent=a, dropped=tuple(dropped))
