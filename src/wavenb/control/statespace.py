"""State-space tools on python-control: the rational compensator, closed loops, modal damping
and exact time simulation (beyond the paper).

* :func:`oustaloup` is Oustaloup's recursive approximation of ``s^ν`` (``|ν| < 1``) on a band
  ``[ω_b, ω_h]``: interlaced real zeros and poles, hence proper, stable and minimum phase
  (:func:`wavenb.control.rational.oustaloup`, the one implementation).
* :func:`fractional_compensator_state_space` approximates ``P(s) = g s^α`` (eq. 39,
  ``α = 3/2``) by ``g · R(s) · (s ω_f/(s + ω_f))^m`` with ``m = ⌊α⌋`` and ``R ≈ s^{α−m}``;
  the first-order roll-off at ``ω_f`` makes the integer part proper.
* :func:`closed_loop` closes ``u = P y_0 + f`` (Figure 6), :func:`modal_damping` gives
  ``ζ = −Re λ/|λ|``, and :func:`simulate` integrates the state equations exactly for a
  piecewise-linear input (first-order hold).

Models are :class:`control.StateSpace` objects so that they plug into python-control; this
module imports python-control, so import it only where that is wanted.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import control
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_nonnegative, check_positive
from .rational import RationalApproximation, cascade
from .rational import oustaloup as _oustaloup

__all__ = [
    "oustaloup",
    "FractionalApproximation",
    "fractional_approximation",
    "fractional_compensator_state_space",
    "closed_loop",
    "frequency_response",
    "eigenvalues",
    "ModalDamping",
    "modal_damping",
    "raised_cosine_pulse",
    "simulate",
]


# --------------------------------------------------------------------------------------------
# Oustaloup approximation of s^ν and of the compensator g s^α
# --------------------------------------------------------------------------------------------


def oustaloup(nu: float, omega_low: float, omega_high: float, n_pairs: int
              ) -> RationalApproximation:
    """Oustaloup's approximation of ``s^ν``, ``0 < |ν| < 1``, on ``[ω_b, ω_h]`` (rad/s).

    :func:`wavenb.rational.oustaloup` with ``n_pairs`` zero/pole pairs, restricted to
    ``|ν| < 1``, where the corners interlace (:meth:`RationalApproximation.is_interlaced`).
    For ``k = 0 … n−1``: ``z_k = ω_b r^{(k + ½ − ν/2)/n}``, ``p_k = ω_b r^{(k + ½ + ν/2)/n}``
    with ``r = ω_h/ω_b``.  The phase ripples around ``νπ/2`` inside the band and goes to 0
    outside it (``R`` is biproper: it rolls off to constants ``R(0)`` and ``R(∞)``).  The
    approximation is accurate only well inside the band; use a band a decade or more wider
    than the frequencies that matter.
    """
    nu = float(nu)
    if not -1.0 < nu < 1.0:
        raise ValueError(f"nu must be in (-1, 1), got {nu!r}")
    # Gain normalised numerically at the centre (equal to ω_h^ν up to round-off); this
    # evaluation is the one the stored stability results were computed with.
    return _oustaloup(nu, (omega_low, omega_high), n_pairs).normalized_at(
        np.sqrt(float(omega_low) * float(omega_high)))


@dataclass(frozen=True)
class FractionalApproximation:
    """Proper rational approximation ``P̂(s) = g R(s) (s ω_f/(s+ω_f))^m`` of ``g s^α``.

    Attributes
    ----------
    gain : float
        ``g``.
    exponent : float
        ``α = m + ν``, ``m = ⌊α⌋ ≥ 0``.
    fractional : RationalApproximation or None
        ``R ≈ s^ν`` (``None`` when ``ν = 0``).
    rolloff : float
        ``ω_f`` (rad/s) of the first-order roll-off applied to each integer power of ``s``.
    """

    gain: float
    exponent: float
    fractional: RationalApproximation | None
    rolloff: float

    @property
    def integer_part(self) -> int:
        """``m = ⌊α⌋``."""
        return int(np.floor(self.exponent))

    def __call__(self, s: ArrayLike) -> NDArray[np.complex128]:
        """Evaluate ``P̂(s)``."""
        s = np.asarray(s, dtype=complex)
        out = self.gain * (s * self.rolloff / (s + self.rolloff)) ** self.integer_part
        if self.fractional is not None:
            out = out * self.fractional(s)
        return out

    def velocity_impedance(self, s: ArrayLike) -> NDArray[np.complex128]:
        """``Ẑ(s) = −P̂(s)/s``: with ``u = P̂ y_0 = −Ẑ v_0`` the controller is a damper ``Ẑ``."""
        s = np.asarray(s, dtype=complex)
        return -self(s) / s

    def state_space(self, feedback: Literal["velocity", "displacement"] = "velocity"
                    ) -> control.StateSpace:
        """Realisation as a cascade of first-order sections, output ``u``.

        ``feedback="displacement"``: input ``y0``, ``P̂(s)`` itself (biproper when ``m ≥ 1``).
        ``feedback="velocity"``: input ``v0 = ẏ_0``, the transfer ``P̂(s)/s``, in which one
        roll-off factor becomes the low-pass ``ω_f/(s+ω_f)``: the same loop, without the
        cancellation ``ω_f − ω_f²/(s+ω_f)`` of a realised differentiator, so its frequency
        response is accurate to round-off.  :func:`closed_loop` accepts either (by input name).
        """
        wf = self.rolloff
        m = self.integer_part
        high_pass = (-wf, 1.0, -wf * wf, wf)  # s ω_f/(s + ω_f)
        low_pass = (-wf, 1.0, wf, 0.0)  # ω_f/(s + ω_f)
        if feedback == "displacement":
            sections = [high_pass] * m
            name = "y0"
        elif feedback == "velocity":
            if m < 1:
                raise ValueError("velocity feedback needs an exponent of at least 1")
            sections = [low_pass] + [high_pass] * (m - 1)
            name = "v0"
        else:
            raise ValueError(f"feedback must be 'velocity' or 'displacement', got {feedback!r}")
        g = self.gain
        if self.fractional is not None:
            f = self.fractional
            sections += f.sections()
            g = g * f.gain
        if not sections:
            a, b, c, d = np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
        else:
            a, b, c, d = cascade(sections)
        return control.ss(a, b, g * c, g * d, inputs=[name], outputs=["u"], name="compensator")


def fractional_approximation(gain: float, exponent: float = 1.5,
                             band: tuple[float, float] = (2 * np.pi * 1e-2, 2 * np.pi * 1e6),
                             n_pairs: int = 16, rolloff: float | None = None
                             ) -> FractionalApproximation:
    """Proper rational approximation of ``g s^α`` (``α ≥ 0``), see :class:`FractionalApproximation`.

    The defaults (band 0.01 Hz – 1 MHz, two pairs per decade, roll-off at the band's upper
    edge) keep ``P̂`` within a fraction of a percent and a fraction of a degree of
    ``g s^{3/2}`` over 1 Hz – 10 kHz (checked in ``tests/test_statespace.py``).
    """
    exponent = check_nonnegative("exponent", exponent)
    m = int(np.floor(exponent))
    nu = exponent - m
    frac = oustaloup(nu, band[0], band[1], n_pairs) if nu > 0 else None
    wf = check_positive("rolloff", band[1] if rolloff is None else rolloff)
    return FractionalApproximation(float(gain), exponent, frac, wf)


def fractional_compensator_state_space(gain: float, exponent: float = 1.5,
                                       band: tuple[float, float] = (2 * np.pi * 1e-2,
                                                                    2 * np.pi * 1e6),
                                       n_pairs: int = 16, rolloff: float | None = None,
                                       feedback: Literal["velocity", "displacement"] = "velocity"
                                       ) -> control.StateSpace:
    """Realisation of :func:`fractional_approximation` (input ``v0`` or ``y0``, output ``u``)."""
    approx = fractional_approximation(gain, exponent, band, n_pairs, rolloff)
    return approx.state_space(feedback)


# --------------------------------------------------------------------------------------------
# Interconnection, frequency response, eigenvalues
# --------------------------------------------------------------------------------------------


def closed_loop(plant: control.StateSpace, compensator: control.StateSpace | None = None
                ) -> control.StateSpace:
    """Close ``u = P y_0 + f`` (positive feedback as in Figure 6).

    ``plant``: input ``u``, first output ``y_0`` (strictly proper); ``compensator``: input
    ``y0`` (or ``v0``, the velocity ``ẏ_0``), output ``u_c`` (proper).  The result has input
    ``f`` and the plant's outputs, and states ``[x_plant, x_compensator]``.  ``None`` gives the
    open loop with input ``f``.
    """
    ap, bp, cp, dp = (np.asarray(x, dtype=float) for x in (plant.A, plant.B, plant.C, plant.D))
    if np.any(dp != 0):
        raise ValueError("the plant must be strictly proper")
    names = list(plant.output_labels)
    if compensator is None:
        return control.ss(ap, bp, cp, dp, inputs=["f"], outputs=names, name="open_loop")
    ac, bc, cc, dc = (np.asarray(x, dtype=float) for x in
                      (compensator.A, compensator.B, compensator.C, compensator.D))
    c0 = cp[:1, :]
    if list(compensator.input_labels) == ["v0"]:
        # v0 = d/dt y_0 = C_0 A x, valid because C_0 B = 0 (relative degree two).
        if np.any(np.abs(c0 @ bp) > 0):
            raise ValueError("velocity feedback needs a plant with C_0 B = 0")
        c0 = c0 @ ap
    a = np.block([[ap + bp @ dc @ c0, bp @ cc], [bc @ c0, ac]])
    b = np.vstack([bp, np.zeros((ac.shape[0], 1))])
    c = np.hstack([cp, np.zeros((cp.shape[0], ac.shape[0]))])
    return control.ss(a, b, c, np.zeros((cp.shape[0], 1)), inputs=["f"], outputs=names,
                      name="closed_loop")


def frequency_response(system: control.StateSpace, omega: ArrayLike) -> NDArray[np.complex128]:
    """``C (jωI − A)⁻¹ B + D`` batched over ``omega`` (rad/s), shape ``(nf, n_out, n_in)``."""
    omega = np.asarray(omega, dtype=float)
    a, b, c, d = (np.asarray(x, dtype=float) for x in (system.A, system.B, system.C, system.D))
    n = a.shape[0]
    z = 1j * omega[..., None, None] * np.eye(n) - a
    x = np.linalg.solve(z, np.broadcast_to(b, omega.shape + b.shape).astype(complex))
    return c @ x + d


def eigenvalues(system: control.StateSpace) -> NDArray[np.complex128]:
    """Eigenvalues of ``A``, sorted by modulus then imaginary part."""
    lam = np.linalg.eigvals(np.asarray(system.A, dtype=float))
    return lam[np.lexsort((lam.imag, np.abs(lam)))]


@dataclass(frozen=True)
class ModalDamping:
    """Oscillatory eigenvalues ``λ`` (``Im λ > 0``) with ``f_n = |λ|/2π`` and ``ζ = −Re λ/|λ|``."""

    eigenvalues: NDArray[np.complex128]
    natural_frequency_hz: NDArray[np.float64]
    damping_ratio: NDArray[np.float64]


def modal_damping(lam: ArrayLike, fmax_hz: float | None = None) -> ModalDamping:
    """Damping ratios ``ζ = −Re λ/|λ|`` of the complex eigenvalues (one per conjugate pair).

    Real eigenvalues (overdamped or controller states) are left out; the result is sorted by
    ``|λ|`` and limited to ``|λ|/2π ≤ fmax_hz`` if given.
    """
    lam = np.asarray(lam, dtype=complex).ravel()
    scale = np.maximum(np.abs(lam), 1e-300)
    osc = lam[lam.imag > 1e-9 * scale]
    osc = osc[np.argsort(np.abs(osc))]
    fn = np.abs(osc) / (2 * np.pi)
    if fmax_hz is not None:
        keep = fn <= fmax_hz
        osc, fn = osc[keep], fn[keep]
    return ModalDamping(osc, fn, -osc.real / np.abs(osc))


# --------------------------------------------------------------------------------------------
# Time domain
# --------------------------------------------------------------------------------------------


def raised_cosine_pulse(t: ArrayLike, duration: float, amplitude: float = 1.0
                        ) -> NDArray[np.float64]:
    """``A (1 − cos(2πt/T))/2`` for ``0 ≤ t ≤ T``, zero elsewhere (spectrum's first zero at 2/T)."""
    t = np.asarray(t, dtype=float)
    inside = (t >= 0) & (t <= duration)
    return np.where(inside, 0.5 * amplitude * (1 - np.cos(2 * np.pi * t / duration)), 0.0)


def simulate(system: control.StateSpace, t: ArrayLike, force: ArrayLike
             ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Response from rest to ``force(t)`` on a uniform grid, exact for piecewise-linear input.

    Discretises ``ẋ = A x + B f`` with the matrix exponential of the augmented matrix
    (first-order hold), so the step size only limits how the input is sampled, not stability
    or accuracy of the modes.  Returns ``(x, y)`` of shapes ``(nt, n_states)``,
    ``(nt, n_outputs)``.
    """
    from scipy.linalg import expm

    t = np.asarray(t, dtype=float)
    f = np.asarray(force, dtype=float)
    dt = np.diff(t)
    if t.ndim != 1 or t.size < 2 or not np.allclose(dt, dt[0], rtol=1e-9, atol=0):
        raise ValueError("t must be a uniform grid of at least two points")
    h = dt[0]
    a, b, c, d = (np.asarray(x, dtype=float) for x in (system.A, system.B, system.C, system.D))
    n = a.shape[0]
    # expm([[A h, B h, 0], [0, 0, I], [0, 0, 0]]) holds Φ, Γ0, Γ1 (first-order hold).
    big = np.zeros((n + 2, n + 2))
    big[:n, :n] = a * h
    big[:n, n] = b[:, 0] * h
    big[n, n + 1] = 1.0
    e = expm(big)
    phi, g1, g2 = e[:n, :n], e[:n, n], e[:n, n + 1]
    gam0 = g1 - g2  # weight of f_k
    gam1 = g2       # weight of f_{k+1}
    x = np.zeros((t.size, n))
    drive = np.outer(f[:-1], gam0) + np.outer(f[1:], gam1)
    for k in range(t.size - 1):
        x[k + 1] = phi @ x[k] + drive[k]
    y = x @ c.T + np.outer(f, d[:, 0])
    return x, y
