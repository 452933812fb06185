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

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._optional import needs
from .._validation import check_nonnegative, check_positive

with needs("state-space modelling", "python-control", "control"):
    import control
from .rational import RationalApproximation, cascade, normalized_oustaloup

__all__ = [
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


@dataclass(frozen=True)
class FractionalApproximation:
    """Proper rational approximation ``P̂(s) = g R(s) (s ω_f/(s+ω_f))^m`` of ``g s^α``.

    A finite-dimensional stand-in for the compensator ``P = g s^{3/2}`` of eq. (39) (beyond the
    paper), for closed-loop eigenvalues and time simulation.  Calling it evaluates ``P̂(s)``.

    Parameters
    ----------
    gain : float
        ``g`` [N/m · s^{−α}].
    exponent : float
        ``α = m + ν``, ``m = ⌊α⌋ ≥ 0``.
    fractional : RationalApproximation or None
        ``R ≈ s^ν`` (``None`` when ``ν = 0``).
    rolloff : float
        ``ω_f`` (rad/s) of the first-order roll-off applied to each integer power of ``s``.

    Attributes
    ----------
    integer_part : int
        ``m = ⌊α⌋``.

    Examples
    --------
    >>> from wavenb.control import statespace as ss
    >>> P = ss.fractional_approximation(-1.0, 1.5, band=(1e-2, 1e5), n_pairs=14)
    >>> P.integer_part, P.fractional.alpha
    (1, 0.5)
    >>> w = np.array([1.0, 10.0, 100.0])
    >>> err = P(1j * w) / (-(1j * w) ** 1.5) - 1.0
    >>> bool(np.all(np.abs(err) < 0.01))
    True
    >>> bool(np.all(P.velocity_impedance(1j * w).real > 0))  # g < 0: a passive damper
    True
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
        """``Ẑ(s) = −P̂(s)/s``: with ``u = P̂ y_0 = −Ẑ v_0`` the controller is a damper ``Ẑ``.

        Parameters
        ----------
        s : array_like
            Laplace variable, any shape.

        Returns
        -------
        ndarray
            Complex ``Ẑ(s)`` [N s/m], the shape of ``s``.
        """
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

        Parameters
        ----------
        feedback : {"velocity", "displacement"}
            Which signal the compensator reads (default ``"velocity"``).

        Returns
        -------
        control.StateSpace
            Input ``v0`` or ``y0``, output ``u``.

        Raises
        ------
        ValueError
            An unknown ``feedback``, or velocity feedback with ``α < 1``.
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


def fractional_approximation(gain: float, exponent: float,
                             band: tuple[float, float] = (2 * np.pi * 1e-2, 2 * np.pi * 1e6),
                             n_pairs: int = 16, rolloff: float | None = None
                             ) -> FractionalApproximation:
    """Proper rational approximation of ``g s^α`` (``α ≥ 0``), see :class:`FractionalApproximation`.

    The compensator of eq. (39) made finite-dimensional: ``α = m + ν`` is split into the
    integer part ``m`` (each power of ``s`` rolled off at ``ω_f``) and the fractional part
    ``ν`` (:func:`~wavenb.control.rational.normalized_oustaloup`).  The defaults (band
    0.01 Hz – 1 MHz, two pairs per decade,
    roll-off at the band's upper edge) keep ``P̂`` within a fraction of a percent and a
    fraction of a degree of ``g s^{3/2}`` over 1 Hz – 10 kHz (checked in
    ``tests/test_statespace.py``).

    Parameters
    ----------
    gain : float
        ``g`` [N/m · s^{−α}].
    exponent : float
        ``α ≥ 0``.
    band : tuple of float
        ``(ω_b, ω_h)`` [rad/s] of the Oustaloup approximation (default 0.01 Hz – 1 MHz).
    n_pairs : int
        Zero/pole pairs of the fractional part (default 16).
    rolloff : float, optional
        ``ω_f`` [rad/s]; default the band's upper edge.

    Returns
    -------
    FractionalApproximation

    Raises
    ------
    ValueError
        A negative ``exponent``, a non-positive ``rolloff``, or a bad band.

    Examples
    --------
    >>> from wavenb.control import statespace as ss
    >>> P = ss.fractional_approximation(-2.3e3, 1.5)
    >>> w = 2 * np.pi * np.logspace(0, 4, 41)  # 1 Hz – 10 kHz
    >>> ratio = P(1j * w) / (-2.3e3 * (1j * w) ** 1.5)
    >>> magnitude, phase = np.abs(ratio) - 1.0, np.degrees(np.angle(ratio))
    >>> print(f"{np.abs(magnitude).max():.1e}, {np.abs(phase).max():.2f} deg")
    3.7e-04, 0.87 deg
    """
    exponent = check_nonnegative("exponent", exponent)
    m = int(np.floor(exponent))
    nu = exponent - m
    frac = normalized_oustaloup(nu, band, n_pairs) if nu > 0 else None
    wf = check_positive("rolloff", band[1] if rolloff is None else rolloff)
    return FractionalApproximation(float(gain), exponent, frac, wf)


def fractional_compensator_state_space(gain: float, exponent: float,
                                       band: tuple[float, float] = (2 * np.pi * 1e-2,
                                                                    2 * np.pi * 1e6),
                                       n_pairs: int = 16, rolloff: float | None = None,
                                       feedback: Literal["velocity", "displacement"] = "velocity"
                                       ) -> control.StateSpace:
    """Realisation of :func:`fractional_approximation` (input ``v0`` or ``y0``, output ``u``).

    The state-space compensator ``P̂ ≈ g s^α`` of eq. (39) for :func:`closed_loop`.

    Parameters
    ----------
    gain : float
        ``g`` [N/m · s^{−α}].
    exponent : float
        ``α ≥ 0``.
    band : tuple of float
        ``(ω_b, ω_h)`` [rad/s] of the Oustaloup approximation.
    n_pairs : int
        Zero/pole pairs of the fractional part.
    rolloff : float, optional
        ``ω_f`` [rad/s]; default the band's upper edge.
    feedback : {"velocity", "displacement"}
        Input ``v0`` (default) or ``y0``, see :meth:`FractionalApproximation.state_space`.

    Returns
    -------
    control.StateSpace
        SISO, output ``u``.

    Examples
    --------
    >>> from wavenb.control import statespace as ss
    >>> K = ss.fractional_compensator_state_space(-1.0, 1.5, band=(1e-2, 1e5),
    ...                                       n_pairs=14)
    >>> K.nstates, K.input_labels, K.output_labels
    (15, ['v0'], ['u'])
    >>> w = np.array([1.0, 10.0, 100.0])
    >>> err = ss.frequency_response(K, w)[:, 0, 0] * (1j * w) / (-(1j * w) ** 1.5) - 1.0
    >>> bool(np.all(np.abs(err) < 0.01))
    True
    """
    approx = fractional_approximation(gain, exponent, band, n_pairs, rolloff)
    return approx.state_space(feedback)


# --------------------------------------------------------------------------------------------
# Interconnection, frequency response, eigenvalues
# --------------------------------------------------------------------------------------------


def closed_loop(plant: control.StateSpace, compensator: control.StateSpace | None = None
                ) -> control.StateSpace:
    """Close ``u = P y_0 + f`` (positive feedback as in Figure 6).

    The state-space counterpart of the closed loop of Figure 6 with the compensator of
    eq. (39) replaced by its rational approximation.

    Parameters
    ----------
    plant : control.StateSpace
        Input ``u``, first output ``y_0`` (strictly proper).
    compensator : control.StateSpace, optional
        Input ``y0`` (or ``v0``, the velocity ``ẏ_0``), output ``u_c`` (proper).  ``None``
        gives the open loop with input ``f``.

    Returns
    -------
    control.StateSpace
        Input ``f``, the plant's outputs, states ``[x_plant, x_compensator]``.

    Raises
    ------
    ValueError
        If the plant is not strictly proper, or velocity feedback meets ``C_0 B ≠ 0``.

    Examples
    --------
    A negative gain damps the oscillator: the closed-loop eigenvalues move into the left half
    plane.

    >>> import control
    >>> from wavenb.control import statespace as ss
    >>> plant = control.ss([[0.0, 1.0], [-100.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]],
    ...                    inputs=["u"], outputs=["y0"])  # 1 kg on 100 N/m: ω_n = 10 rad/s
    >>> K = ss.fractional_compensator_state_space(-1.0, 1.5, band=(1e-2, 1e5),
    ...                                       n_pairs=14)
    >>> lam = ss.eigenvalues(ss.closed_loop(plant))  # open loop: ±10j
    >>> lam.imag.round(9).tolist(), bool(np.all(np.abs(lam.real) < 1e-9))
    ([-10.0, 10.0], True)
    >>> cl = ss.closed_loop(plant, K)
    >>> cl.input_labels, bool(ss.eigenvalues(cl).real.max() < 0)
    (['f'], True)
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
    """``C (jωI − A)⁻¹ B + D`` batched over ``omega`` (rad/s).

    Parameters
    ----------
    system : control.StateSpace
        Any state-space model.
    omega : array_like, shape (nf,)
        Angular frequencies [rad/s].

    Returns
    -------
    ndarray, shape (nf, n_out, n_in)
        Complex frequency response.

    Examples
    --------
    >>> import control
    >>> from wavenb.control import statespace as ss
    >>> plant = control.ss([[0.0, 1.0], [-100.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]],
    ...                    inputs=["u"], outputs=["y0"])  # 1 kg on 100 N/m: ω_n = 10 rad/s
    >>> H = ss.frequency_response(plant, np.array([0.0, 5.0]))
    >>> print(np.round(H[:, 0, 0].real, 6))  # 1/(k − ω² m)
    [0.01     0.013333]
    """
    omega = np.asarray(omega, dtype=float)
    a, b, c, d = (np.asarray(x, dtype=float) for x in (system.A, system.B, system.C, system.D))
    n = a.shape[0]
    z = 1j * omega[..., None, None] * np.eye(n) - a
    x = np.linalg.solve(z, np.broadcast_to(b, omega.shape + b.shape).astype(complex))
    return c @ x + d


def eigenvalues(system: control.StateSpace) -> NDArray[np.complex128]:
    """Eigenvalues of ``A``, sorted by modulus then imaginary part.

    Parameters
    ----------
    system : control.StateSpace
        Any state-space model.

    Returns
    -------
    ndarray, shape (n_states,)
        Complex eigenvalues [rad/s].

    Examples
    --------
    >>> import control
    >>> from wavenb.control import statespace as ss
    >>> plant = control.ss([[0.0, 1.0], [-100.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]],
    ...                    inputs=["u"], outputs=["y0"])  # 1 kg on 100 N/m: ω_n = 10 rad/s
    >>> lam = ss.eigenvalues(plant)
    >>> lam.imag.round(9).tolist(), bool(np.all(np.abs(lam.real) < 1e-9))
    ([-10.0, 10.0], True)
    """
    lam = np.linalg.eigvals(np.asarray(system.A, dtype=float))
    return lam[np.lexsort((lam.imag, np.abs(lam)))]


@dataclass(frozen=True)
class ModalDamping:
    """Oscillatory eigenvalues ``λ`` (``Im λ > 0``) with ``f_n = |λ|/2π`` and ``ζ = −Re λ/|λ|``.

    Result of :func:`modal_damping`; all three arrays are sorted by ``|λ|``.

    Parameters
    ----------
    eigenvalues : ndarray, shape (n_modes,)
        The eigenvalues ``λ`` [rad/s], upper half plane.
    natural_frequency_hz : ndarray, shape (n_modes,)
        ``|λ|/2π`` [Hz].
    damping_ratio : ndarray, shape (n_modes,)
        ``ζ = −Re λ/|λ|`` (negative for an unstable mode).

    Examples
    --------
    >>> from wavenb.control import statespace as ss
    >>> md = ss.modal_damping([-1.0 + 10.0j, -1.0 - 10.0j, -5.0])
    >>> print(f"{md.natural_frequency_hz[0]:.4f} Hz, zeta = {md.damping_ratio[0]:.4f}")
    1.5995 Hz, zeta = 0.0995
    """

    eigenvalues: NDArray[np.complex128]
    natural_frequency_hz: NDArray[np.float64]
    damping_ratio: NDArray[np.float64]


def modal_damping(lam: ArrayLike, fmax_hz: float | None = None) -> ModalDamping:
    """Damping ratios ``ζ = −Re λ/|λ|`` of the complex eigenvalues (one per conjugate pair).

    Real eigenvalues (overdamped or controller states) are left out; the result is sorted by
    ``|λ|`` and limited to ``|λ|/2π ≤ fmax_hz`` if given.  Used to read the damping that the
    compensator of eq. (39) adds to each mode.

    Parameters
    ----------
    lam : array_like
        Eigenvalues [rad/s] (e.g. :func:`eigenvalues` of a closed loop).
    fmax_hz : float, optional
        Keep only modes with ``|λ|/2π ≤ fmax_hz`` [Hz].

    Returns
    -------
    ModalDamping

    Examples
    --------
    >>> import control
    >>> from wavenb.control import statespace as ss
    >>> plant = control.ss([[0.0, 1.0], [-100.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]],
    ...                    inputs=["u"], outputs=["y0"])  # 1 kg on 100 N/m: ω_n = 10 rad/s
    >>> K = ss.fractional_compensator_state_space(-1.0, 1.5, band=(1e-2, 1e5),
    ...                                       n_pairs=14)
    >>> md = ss.modal_damping(ss.eigenvalues(ss.closed_loop(plant, K)))
    >>> print(f"{md.natural_frequency_hz[0]:.3f} Hz, zeta = {md.damping_ratio[0]:.3f}")
    1.424 Hz, zeta = 0.100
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
    """``A (1 − cos(2πt/T))/2`` for ``0 ≤ t ≤ T``, zero elsewhere (spectrum's first zero at 2/T).

    A smooth force pulse for :func:`simulate`.

    Parameters
    ----------
    t : array_like
        Times [s].
    duration : float
        ``T`` [s].
    amplitude : float
        Peak value ``A`` (default 1), e.g. in N.

    Returns
    -------
    ndarray
        The pulse, the shape of ``t``.

    Examples
    --------
    >>> from wavenb.control import statespace as ss
    >>> ss.raised_cosine_pulse([0.0, 0.05, 0.1, 0.2], 0.1, amplitude=2.0).tolist()
    [0.0, 2.0, 0.0, 0.0]
    """
    t = np.asarray(t, dtype=float)
    inside = (t >= 0) & (t <= duration)
    return np.where(inside, 0.5 * amplitude * (1 - np.cos(2 * np.pi * t / duration)), 0.0)


def simulate(system: control.StateSpace, t: ArrayLike, force: ArrayLike
             ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Response from rest to ``force(t)`` on a uniform grid, exact for piecewise-linear input.

    Discretises ``ẋ = A x + B f`` with the matrix exponential of the augmented matrix
    (first-order hold), so the step size only limits how the input is sampled, not stability
    or accuracy of the modes.  Used for the time response of the closed loop of Figure 6
    with the rational compensator.

    Parameters
    ----------
    system : control.StateSpace
        Single-input model (e.g. :func:`closed_loop`).
    t : array_like, shape (nt,)
        Uniform time grid [s], at least two points.
    force : array_like, shape (nt,)
        Input samples at ``t`` (linear in between).

    Returns
    -------
    x, y : ndarray
        States ``(nt, n_states)`` and outputs ``(nt, n_outputs)``.

    Raises
    ------
    ValueError
        If ``t`` is not a uniform grid of at least two points.

    Examples
    --------
    The controlled oscillator rings down after a pulse; the undamped one does not:

    >>> import control
    >>> from wavenb.control import statespace as ss
    >>> plant = control.ss([[0.0, 1.0], [-100.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]],
    ...                    inputs=["u"], outputs=["y0"])  # 1 kg on 100 N/m: ω_n = 10 rad/s
    >>> K = ss.fractional_compensator_state_space(-1.0, 1.5, band=(1e-2, 1e5),
    ...                                       n_pairs=14)
    >>> t = np.linspace(0.0, 5.0, 1001)
    >>> f = ss.raised_cosine_pulse(t, 0.1)
    >>> _, y_open = ss.simulate(ss.closed_loop(plant), t, f)
    >>> _, y_closed = ss.simulate(ss.closed_loop(plant, K), t, f)
    >>> late = t > 4.0
    >>> bool(np.abs(y_closed[late]).max() < 0.1 * np.abs(y_open[late]).max())
    True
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
