"""Closed-loop stability of ``u = P y_0 + f`` with the fractional compensator ``P = g s^{3/2}``.

The paper leaves stability open (end of section 3).  Three independent checks live here; all
take the open-loop plant ``H(s) = y_0/u`` of a causal (viscously damped) model, see
:mod:`wavenb.analysis.beam_model`:

1. **Nyquist** (:func:`nyquist_count`).  From ``y = H u`` and ``u = P y + f``:
   ``y = H/(1 − P H) f``, so the return difference is ``F(s) = 1 − P(s) H(s) = 1 + L(s)`` with
   loop gain ``L = −P H`` in the usual negative-feedback form.  ``F`` is analytic in the open
   right half plane (``H`` has no poles there, ``s^{3/2}`` on the principal branch has its cut
   on the negative real axis), ``F → 1`` at the branch point ``s → 0`` and for ``|s| → ∞``.
   The number of closed-loop roots in the right half plane is then
   ``Z = −[arg F(j∞) − arg F(j0⁺)]/π`` (the contour up the imaginary axis and back through the
   right half plane, with conjugate symmetry ``F(−jω) = F(jω)*``).
2. **Exact fractional roots** (:func:`fractional_roots`).  With ``w = s^{1/q}`` the
   characteristic equation ``det(s² M + s C + K − g s^{p/q} e_0 e_0ᵀ) = 0`` is a polynomial
   eigenvalue problem in ``w``; by Matignon's theorem the loop is stable iff every root has
   ``|arg w| > π/(2q)``.  No rational approximation is involved.
3. **Passivity / phase bound** (:func:`passivity_check`).  ``L = Z_c Y`` with the controller's
   velocity impedance ``Z_c = −P/s`` and the structure's velocity admittance ``Y = s H``.  A
   passive structure has ``|arg Y| ≤ π/2`` in the closed right half plane; for ``g < 0``,
   ``Z_c = |g| s^{1/2}`` has ``|arg Z_c| ≤ π/4``.  So ``|arg L| ≤ 3π/4 < π`` and ``F ≠ 0``
   for every ``g < 0``: a phase margin of at least ``π/4``, whatever the gain.

Two helpers turn a structural model into a verdict that depends on the structure alone, not on
a plotted band: :func:`structure_passivity` checks the premises of check 3 (symmetric ``K``,
``M``, ``C`` and loss, ``M`` and ``K`` positive definite, ``C`` and the loss positive
semi-definite) instead of assuming them, and :func:`loss_bracketed_roots` runs check 2 with the
hysteretic loss replaced by the viscous damping that equals it at every undamped mode's own
frequency (:func:`modal_loss_damping`), and again with half and twice that damping, so that a
verdict that hangs on the damping model is reported as not decided.

The fourth check, eigenvalues of the state-space closed loop with an Oustaloup controller, is
:func:`wavenb.control.statespace.closed_loop` + :func:`wavenb.control.statespace.eigenvalues`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import eigvals

from .._validation import check_finite, check_finite_array
from ..model.global_fe import FEMatrices
from .beam_model import receptance

__all__ = [
    "return_difference",
    "NyquistResult",
    "nyquist_count",
    "FractionalRoots",
    "fractional_roots",
    "RootScan",
    "fractional_root_scan",
    "PassivityResult",
    "passivity_check",
    "phase_bound",
    "modal_loss_damping",
    "StructurePassivity",
    "structure_passivity",
    "LossBracketedRoots",
    "loss_bracketed_roots",
]


def _sensor_dof(fe: FEMatrices, sensor_node: int) -> int:
    """Index of the displacement ``y`` of ``sensor_node`` among the free dofs, validated."""
    nodes = (fe.n_dofs + 1) // 2
    if (isinstance(sensor_node, bool) or not isinstance(sensor_node, (int, np.integer))
            or not 0 <= sensor_node < nodes):
        raise ValueError(f"sensor_node must be an integer node index in [0, {nodes - 1}], "
                         f"got {sensor_node!r}")
    return 2 * int(sensor_node)


def return_difference(fe: FEMatrices, damping: NDArray[np.float64],
                      compensator: Callable[[NDArray[np.complex128]], NDArray[np.complex128]],
                      sensor_node: int = 0
                      ) -> Callable[[NDArray[np.complex128]], NDArray[np.complex128]]:
    """``F(s) = 1 − P(s) H_s0(s)`` for the FE plant with viscous damping (batched in ``s``).

    The actuator is the force ``u`` at node 0 and the sensor the displacement ``y_s`` of node
    ``sensor_node``.  The closed loop ``u = P y_s + f`` (collocated, ``s = 0``: eqs. 21–22 and
    Figure 6; one element away: the sensor of eqs. 19–23) has the characteristic function
    ``F``; its zeros in the right half plane are the unstable closed-loop poles
    (:func:`nyquist_count`).

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness of the beam.
    damping : ndarray, shape (2N, 2N)
        Causal viscous damping (:func:`~wavenb.analysis.viscous_damping`).
    compensator : callable
        ``P(s)``, vectorised (e.g. :func:`wavenb.control.fractional_compensator`).
    sensor_node : int, optional
        Node whose displacement ``y_s`` is fed back (default 0, collocated with the actuator).

    Returns
    -------
    callable
        ``F(s)`` for complex ``s`` of any shape.

    Raises
    ------
    ValueError
        If ``sensor_node`` is not a node of ``fe``.

    Examples
    --------
    ``F → 1`` at both ends of the frequency axis, as the Nyquist count needs:

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import undamped_frequencies, viscous_damping
    >>> from wavenb.control import fractional_compensator
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = viscous_damping(fe, undamped_frequencies(fe)[0])
    >>> P = fractional_compensator(-2.3e3, 1.5)  # eq. (39)
    >>> from wavenb.analysis import return_difference
    >>> F = return_difference(fe, C, P)
    >>> print(np.round(np.abs(F(np.array([1e-2j, 1e7j])) - 1), 4))
    [0.     0.2829]

    A two-dof toy with the sensor on the second dof, ``F = 1 + 2 s H_10``, by hand:

    >>> toy = wn.FEMatrices(np.eye(2), np.diag([4.0, 9.0]), np.diag([4.0, 9.0]), 0.0)
    >>> f = return_difference(toy, np.zeros((2, 2)), lambda s: -2.0 * s)
    >>> complex(f(np.array([1.0 + 0j]))[0])  # 1 + 2 s /(s² + 4) at s = 1
    (1.4+0j)
    """
    dof = _sensor_dof(fe, sensor_node)

    def f(s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        s = np.asarray(s, dtype=complex)
        return 1.0 - np.asarray(compensator(s)) * receptance(fe, damping, s, node=dof // 2)

    return f


@dataclass(frozen=True)
class NyquistResult:
    """Outcome of :func:`nyquist_count`.

    Parameters
    ----------
    omega : ndarray
        The (adaptively refined) frequency grid, rad/s, ascending.
    value : ndarray
        ``F(jω)`` on it.
    phase : ndarray
        Continuous ``arg F(jω)`` (starts at the principal value at ``ω_min``).
    count : int
        ``Z``, the number of closed-loop roots in the closed right half plane.
    resolved : bool
        Every step of the phase is below the requested ``max_step``.
    end_distance : (float, float)
        ``|F − 1| = |L|`` at ``ω_min`` and ``ω_max``; both below 1 makes the count unambiguous
        (the truncated parts of the contour cannot circle the origin).
    min_distance : float
        ``min |F(jω)| = min |1 + L(jω)|``, the distance of the loop gain from ``−1``.

    Attributes
    ----------
    valid : bool
        The count is trustworthy: phase resolved and both ends inside ``|F − 1| < 1``.

    Examples
    --------
    >>> from wavenb.analysis import nyquist_count
    >>> res = nyquist_count(lambda s: (s + 2.0) / (s + 1.0), 1e-3, 1e4)  # no RHP zero
    >>> res.count, res.valid, bool(res.omega.size >= 2000)
    (0, True, True)
    """

    omega: NDArray[np.float64]
    value: NDArray[np.complex128]
    phase: NDArray[np.float64]
    count: int
    resolved: bool
    end_distance: tuple[float, float]
    min_distance: float

    @property
    def valid(self) -> bool:
        """The count is trustworthy: phase resolved and both ends inside ``|F − 1| < 1``."""
        return self.resolved and max(self.end_distance) < 1.0


def nyquist_count(f: Callable[[NDArray[np.complex128]], NDArray[np.complex128]],
                  omega_min: float, omega_max: float,
                  poles: ArrayLike | None = None, points: int = 2000,
                  max_step: float = 0.2, max_rounds: int = 40) -> NyquistResult:
    """Closed-loop right-half-plane roots from the winding of ``F(jω)``, ``ω ∈ [ω_min, ω_max]``.

    Beyond the paper, which leaves closed-loop stability open: the phase of ``F = 1 + L`` is
    followed along the positive imaginary axis (conjugate symmetry supplies the other half),
    the grid refined until every phase step is small.

    Parameters
    ----------
    f : callable
        Return difference ``F(s) = 1 + L(s)``, analytic in the open right half plane and real
        on the real axis; vectorised in ``s``.
    omega_min, omega_max : float
        Ends of the half axis (rad/s): small enough / large enough that ``|L| < 1`` there.
    poles : array_like, optional
        Open-loop poles near the axis (e.g. the plant's eigenvalues).  Around each pole with
        ``Im λ > 0`` the grid gets ``Im λ + |Re λ| tan θ`` on a uniform ``θ`` grid, which
        resolves the half turn of phase of a lightly damped resonance.
    points : int
        Size of the initial logarithmic grid.
    max_step : float
        Largest accepted change of ``arg F`` between neighbouring points (rad).  Intervals with
        a larger step are bisected (geometric midpoint), at most ``max_rounds`` times.
    max_rounds : int
        Largest number of refinement rounds (default 40).

    Returns
    -------
    NyquistResult
        ``count = −round(Δarg/(2π))·2`` with ``Δarg`` the continuous phase change.

    Raises
    ------
    ValueError
        Unless ``0 < omega_min < omega_max``.

    Examples
    --------
    The paper's beam with ``P = −2.3e3 s^{3/2}`` is stable; with the opposite sign all 40
    poles cross over:

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import undamped_frequencies, viscous_damping
    >>> from wavenb.control import fractional_compensator
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = viscous_damping(fe, undamped_frequencies(fe)[0])
    >>> P = fractional_compensator(-2.3e3, 1.5)  # eq. (39)
    >>> from wavenb.analysis import fractional_roots, nyquist_count, return_difference
    >>> poles = fractional_roots(fe, C, 0.0, 1.5).s  # the open-loop poles
    >>> res = nyquist_count(return_difference(fe, C, P), 1e-2, 1e7, poles=poles, points=200)
    >>> res.count, res.valid
    (0, True)
    >>> wrong = return_difference(fe, C, fractional_compensator(2.3e3, 1.5))
    >>> nyquist_count(wrong, 1e-2, 1e7, poles=poles, points=200).count  # as fractional_roots
    40
    """
    if not 0 < omega_min < omega_max:
        raise ValueError("need 0 < omega_min < omega_max")
    grid = [np.geomspace(omega_min, omega_max, int(points))]
    if poles is not None:
        lam = np.asarray(poles, dtype=complex).ravel()
        lam = lam[(lam.imag > 0) & (lam.imag > omega_min) & (lam.imag < omega_max)]
        theta = np.linspace(-1.55, 1.55, 63)
        for p in lam:
            width = max(abs(p.real), 1e-12 * abs(p))
            grid.append(p.imag + width * np.tan(theta))
    omega = np.unique(np.concatenate(grid))
    omega = omega[(omega >= omega_min) & (omega <= omega_max)]
    value = np.asarray(f(1j * omega), dtype=complex)
    resolved = False
    for _ in range(max_rounds):
        step = np.angle(value[1:] / value[:-1])
        bad = np.abs(step) > max_step
        if not np.any(bad):
            resolved = True
            break
        mid = np.sqrt(omega[:-1][bad] * omega[1:][bad])
        new = np.asarray(f(1j * mid), dtype=complex)
        omega = np.concatenate([omega, mid])
        value = np.concatenate([value, new])
        order = np.argsort(omega)
        omega, value = omega[order], value[order]
    step = np.angle(value[1:] / value[:-1])
    phase = np.angle(value[0]) + np.concatenate([[0.0], np.cumsum(step)])
    turns = int(np.round((phase[-1] - phase[0]) / (2 * np.pi)))
    ends = (float(abs(value[0] - 1)), float(abs(value[-1] - 1)))
    return NyquistResult(omega, value, phase, -2 * turns, resolved, ends,
                         float(np.min(np.abs(value))))


@dataclass(frozen=True)
class FractionalRoots:
    """Roots of the fractional characteristic equation (:func:`fractional_roots`).

    Parameters
    ----------
    w : ndarray
        All finite roots in ``w = s^{1/q}``.
    q : int
        Commensurate order denominator (``α = p/q``).
    s : ndarray
        Roots on the principal sheet (``|arg w| < π/q``), mapped to ``s = w^q``: the closed-loop
        poles of the fractional system.
    margin : float
        ``min |arg w| − π/(2q)``: positive iff stable (Matignon).
    unstable : int
        Number of roots with ``|arg w| ≤ π/(2q)`` (in the closed right half plane of ``s``).

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import undamped_frequencies, viscous_damping
    >>> from wavenb.control import fractional_compensator
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = viscous_damping(fe, undamped_frequencies(fe)[0])
    >>> P = fractional_compensator(-2.3e3, 1.5)  # eq. (39)
    >>> from wavenb.analysis import fractional_roots
    >>> roots = fractional_roots(fe, C, -2.3e3, 1.5)
    >>> roots.q, roots.s.size, roots.unstable, bool(roots.margin > 0)
    (2, 40, 0, True)
    """

    w: NDArray[np.complex128]
    q: int
    s: NDArray[np.complex128]
    margin: float
    unstable: int


def _exponent_fraction(exponent: float, max_denominator: int) -> tuple[int, int]:
    frac = Fraction(float(exponent)).limit_denominator(max_denominator)
    if abs(float(frac) - exponent) > 1e-12 or frac < 0:
        raise ValueError(f"exponent must be a non-negative fraction p/q with q ≤ "
                         f"{max_denominator}, got {exponent!r}")
    return frac.numerator, frac.denominator


def _pencil(fe: FEMatrices, damping: NDArray[np.float64], gains: NDArray[np.float64],
            p: int, q: int, dof: int, numerator: NDArray[np.float64] | None = None,
            denominator: NDArray[np.float64] | None = None
            ) -> tuple[list[NDArray[np.float64]], float]:
    """Balanced coefficients ``C_k`` (each ``(G, n, n)``) of ``Σ C_k ŵ^k`` and ``ω0^{1/q}``.

    ``D(w^q)(w^{2q} M + w^q C + K) − g w^p N(w^q) e_0 e_sᵀ`` for ``P = g s^{p/q} N(s)/D(s)``
    (``N = D = 1`` by default; coefficients in ascending powers of ``s``), with ``s = ω0 ŝ``
    (``ω0² = ‖K‖/‖M‖``), a diagonal dof scaling and a common normalisation per gain (none of
    which moves the roots ``ŵ``).
    """
    n = fe.n_dofs
    num = np.ones(1) if numerator is None else numerator
    den = np.ones(1) if denominator is None else denominator
    degree = max(2 * q + q * (den.size - 1), p + q * (num.size - 1))
    coeff = [np.zeros((gains.size, n, n)) for _ in range(degree + 1)]
    for j, dj in enumerate(den):
        coeff[q * j + 2 * q] += dj * fe.mass
        coeff[q * j + q] += dj * damping
        coeff[q * j] += dj * fe.stiffness
    for i, ni in enumerate(num):
        coeff[p + q * i][:, 0, dof] -= ni * gains
    omega0 = np.sqrt(np.linalg.norm(fe.stiffness, 2) / np.linalg.norm(fe.mass, 2))
    dscale = 1.0 / np.sqrt(np.abs(np.diag(fe.stiffness)))
    coeff = [omega0 ** (k / q) * (dscale[:, None] * c * dscale[None, :])
             for k, c in enumerate(coeff)]
    norm = np.max([np.linalg.norm(c, 2, axis=(-2, -1)) for c in coeff], axis=0)
    return [c / norm[:, None, None] for c in coeff], float(omega0 ** (1.0 / q))


def fractional_roots(fe: FEMatrices, damping: NDArray[np.float64], gain: float,
                     exponent: float, max_denominator: int = 8,
                     sensor_node: int = 0) -> FractionalRoots:
    """Exact closed-loop poles of ``(s² M + s C + K) q = e_0 (g s^α y_s + f)``.

    ``α = p/q`` (rational, ``q ≤ max_denominator``); with ``w = s^{1/q}`` the matrix polynomial
    ``w^{2q} M + w^q C + K − g w^p e_0 e_sᵀ`` is linearised to a generalised eigenproblem of
    size ``d · n``, ``d = max(2q, p)``.  By Matignon's theorem the fractional loop is stable
    iff every root has ``|arg w| > π/(2q)``; no rational approximation is involved.  The
    compensator is eq. (39) for ``α = 3/2``; ``e_s`` selects the sensed displacement
    (``sensor_node = 0``: collocated, section 4; otherwise the sensor of eqs. 19–23).

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness.
    damping : ndarray, (n, n)
        Causal viscous damping.
    gain : float
        ``g`` of ``P = g s^α``.
    exponent : float
        ``α``, a non-negative fraction.
    max_denominator : int, optional
        Largest ``q`` accepted for ``α = p/q``.
    sensor_node : int, optional
        Node whose displacement is fed back (default 0, collocated).

    Returns
    -------
    FractionalRoots
        All roots in ``w``, the poles ``s`` on the principal sheet, the Matignon margin and
        the number of unstable roots.

    Raises
    ------
    ValueError
        If ``exponent`` is negative or not a fraction with ``q ≤ max_denominator``, or
        ``sensor_node`` is not a node of ``fe``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> fe = wn.FEMatrices(np.eye(1), np.array([[100.0]]), np.array([[100.0]]), 0.0)
    >>> r = fractional_roots(fe, np.array([[0.05]]), -2.0, 1.5)  # s² + 0.05 s + 100 + 2 s^{3/2}
    >>> print(r.unstable, r.s.size)
    0 2
    >>> fractional_roots(fe, np.array([[0.05]]), 2.0, 1.5).unstable  # positive g excites
    2

    On the paper's beam, with ``g < 0`` every pole is in the left half plane; with ``g > 0``
    every one of them crosses over (margin ``−π/4``); with the sensor at node 1 the designed
    gain is unstable:

    >>> from wavenb import paper
    >>> from wavenb.analysis import undamped_frequencies, viscous_damping
    >>> beam = wn.fe_matrices(paper.beam())
    >>> C = viscous_damping(beam, undamped_frequencies(beam)[0])
    >>> stable = fractional_roots(beam, C, -2.3e3, 1.5)
    >>> print(stable.unstable, f"{stable.s.real.max():.2f} rad/s")  # the least damped pole
    0 -8.64 rad/s
    >>> unstable = fractional_roots(beam, C, 2.3e3, 1.5)
    >>> print(unstable.unstable, f"{unstable.margin / np.pi:.4f} pi")
    40 -0.2500 pi
    >>> fractional_roots(beam, C, -2.3e3, 1.5, sensor_node=1).unstable > 0
    True
    """
    p, q = _exponent_fraction(exponent, max_denominator)
    dof = _sensor_dof(fe, sensor_node)
    g = check_finite("gain", gain)
    coeff, wscale = _pencil(fe, damping, np.array([g]), p, q, dof)
    coeff = [c[0] for c in coeff]
    n = fe.n_dofs
    degree = len(coeff) - 1
    big_a = np.zeros((degree * n, degree * n))
    big_b = np.eye(degree * n)
    for k in range(degree - 1):
        big_a[k * n:(k + 1) * n, (k + 1) * n:(k + 2) * n] = np.eye(n)
    for k in range(degree):
        big_a[(degree - 1) * n:, k * n:(k + 1) * n] = -coeff[k]
    big_b[(degree - 1) * n:, (degree - 1) * n:] = coeff[degree]
    w = eigvals(big_a, big_b)
    w = w[np.isfinite(w)] * wscale
    arg = np.abs(np.angle(w))
    principal = w[arg < np.pi / q]
    s = principal**q
    s = s[np.lexsort((s.imag, np.abs(s)))]
    return FractionalRoots(w, q, s, float(np.min(arg) - np.pi / (2 * q)),
                           int(np.sum(arg <= np.pi / (2 * q))))


@dataclass(frozen=True)
class RootScan:
    """Exact closed-loop roots over a range of gains (:func:`fractional_root_scan`).

    Parameters
    ----------
    gains : ndarray, (G,)
        The gains ``g`` scanned.
    exponent : float
        ``α`` of ``P = g s^α``.
    sensor_node : int
        Node whose displacement is fed back.
    q : int
        Denominator of ``α = p/q``; the roots are in ``w = s^{1/q}``.
    w : ndarray, (G, d n)
        All roots in ``w`` for each gain.
    margin : ndarray, (G,)
        Matignon margin ``min |arg w| − π/(2q)``: positive iff that gain is stable.
    unstable : ndarray of int, (G,)
        Number of roots with ``|arg w| ≤ π/(2q)``.
    min_damping : ndarray, (G,)
        Smallest damping ratio ``−Re s/|s|`` of the closed-loop poles on the principal
        sheet (negative where the loop is unstable).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> fe = wn.FEMatrices(np.eye(1), np.array([[100.0]]), np.array([[100.0]]), 0.0)
    >>> scan = wn.fractional_root_scan(fe, np.array([[0.05]]), [-2.0, 2.0], 1.5)
    >>> print(type(scan).__name__, scan.q, scan.w.shape)
    RootScan 2 (2, 4)
    """

    gains: NDArray[np.float64]
    exponent: float
    sensor_node: int
    q: int
    w: NDArray[np.complex128]
    margin: NDArray[np.float64]
    unstable: NDArray[np.int64]
    min_damping: NDArray[np.float64]

    @property
    def stable(self) -> NDArray[np.bool_]:
        """Per gain: every root strictly inside Matignon's stable sector."""
        return self.margin > 0

    def poles(self, index: int) -> NDArray[np.complex128]:
        """Closed-loop poles ``s = w^q`` on the principal sheet for the gain ``gains[index]``.

        Parameters
        ----------
        index : int
            Position in :attr:`gains`.

        Returns
        -------
        ndarray
            The poles, sorted by modulus.

        Examples
        --------
        >>> import numpy as np
        >>> import wavenb as wn
        >>> fe = wn.FEMatrices(np.eye(1), np.array([[100.0]]), np.array([[100.0]]), 0.0)
        >>> scan = fractional_root_scan(fe, np.array([[0.05]]), [-2.0], 1.5)
        >>> scan.poles(0).size
        2
        """
        w = self.w[int(index)]
        principal = w[np.abs(np.angle(w)) < np.pi / self.q]
        s = principal**self.q
        return s[np.lexsort((s.imag, np.abs(s)))]


def fractional_root_scan(fe: FEMatrices, damping: NDArray[np.float64], gains: ArrayLike,
                         exponent: float, sensor_node: int = 0,
                         max_denominator: int = 8, numerator: ArrayLike | None = None,
                         denominator: ArrayLike | None = None) -> RootScan:
    """Exact closed-loop roots of ``P = g s^α`` for many gains at once (batched eigenvalues).

    The characteristic equation of :func:`fractional_roots` is
    ``(w^{2q} M + w^q C + K − g w^p e_0 e_sᵀ) q = 0`` with ``w = s^{1/q}``.  For ``α ≤ 2``
    its leading coefficient (``M``, or ``M − g e_0 e_sᵀ`` at ``α = 2``) is invertible, so the
    companion linearisation becomes a standard eigenproblem and all gains are solved by one
    batched :func:`numpy.linalg.eigvals` (``d n × d n`` per gain, ``d = 2q``).  This decides the
    stability of eq. (39)'s compensator, and of other exponents, over a whole gain range.

    Parameters
    ----------
    fe : FEMatrices
        Mass and stiffness.
    damping : ndarray, (n, n)
        Causal viscous damping.
    gains : array_like, (G,)
        Gains ``g`` to scan (any sign, finite).
    exponent : float
        ``α = p/q ≤ 2``.
    sensor_node : int, optional
        Node whose displacement is fed back (default 0, collocated).
    max_denominator : int, optional
        Largest ``q`` accepted.
    numerator, denominator : array_like, optional
        Polynomials ``N(s)``, ``D(s)`` (coefficients in ascending powers of ``s``) of a
        rational factor, ``P = g s^α N(s)/D(s)``, with ``deg N ≤ deg D``; default 1.  The
        characteristic equation is then multiplied by ``D``, so roots of ``D`` (the
        compensator's own poles) are closed-loop roots too.

    Returns
    -------
    RootScan
        Roots, Matignon margins, unstable counts and least damping ratios per gain.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> fe = wn.FEMatrices(np.eye(1), np.array([[100.0]]), np.array([[100.0]]), 0.0)
    >>> scan = fractional_root_scan(fe, np.array([[0.05]]), [-2.0, 2.0], 1.5)
    >>> print(scan.unstable.tolist(), scan.stable.tolist())
    [0, 2] [True, False]
    """
    g = check_finite_array("gains", np.atleast_1d(np.asarray(gains, dtype=float)))
    if g.ndim != 1 or g.size == 0:
        raise ValueError(f"gains must be a non-empty 1-D array, got shape {g.shape}")
    p, q = _exponent_fraction(exponent, max_denominator)
    if p > 2 * q:
        raise ValueError(f"exponent must be at most 2 for the batched scan, got {exponent!r}")
    polys = []
    for name, poly in (("numerator", numerator), ("denominator", denominator)):
        c = np.ones(1) if poly is None else check_finite_array(
            name, np.atleast_1d(np.asarray(poly, dtype=float)))
        if c.ndim != 1 or c.size == 0 or c[-1] == 0:
            raise ValueError(f"{name} must be 1-D coefficients with a non-zero last one")
        polys.append(c)
    if polys[0].size > polys[1].size:
        raise ValueError("numerator must not have a higher degree than denominator")
    dof = _sensor_dof(fe, sensor_node)
    coeff, wscale = _pencil(fe, damping, g, p, q, dof, *polys)
    n = fe.n_dofs
    degree = len(coeff) - 1
    lead = coeff[degree]
    tail = np.linalg.solve(lead, -np.concatenate(coeff[:degree], axis=-1))  # (G, n, d n)
    comp = np.zeros((g.size, degree * n, degree * n))
    comp[:, :(degree - 1) * n, n:] = np.eye((degree - 1) * n)
    comp[:, (degree - 1) * n:, :] = tail
    w = np.linalg.eigvals(comp) * wscale
    arg = np.abs(np.angle(w))
    margin = np.min(arg, axis=-1) - np.pi / (2 * q)
    unstable = np.sum(arg <= np.pi / (2 * q), axis=-1)
    s = np.where(arg < np.pi / q, w**q, np.nan)
    zeta = np.nanmin(-s.real / np.abs(s), axis=-1)
    return RootScan(g, float(exponent), int(sensor_node), q, w, margin, unstable, zeta)


def phase_bound(values: ArrayLike) -> float:
    """``max |arg z|`` over the samples (rad); ``≤ π/2`` on the axis is positive realness.

    Parameters
    ----------
    values : array_like
        Complex samples (e.g. an impedance on ``s = jω``).

    Returns
    -------
    float
        The largest ``|arg z|`` [rad].

    Examples
    --------
    >>> from wavenb.analysis import phase_bound
    >>> print(f"{phase_bound([1 + 1j, 2.0, 1j]) / np.pi:.2f} pi")
    0.50 pi
    """
    return float(np.max(np.abs(np.angle(np.asarray(values, dtype=complex)))))


@dataclass(frozen=True)
class PassivityResult:
    """Phase bounds on the imaginary axis (:func:`passivity_check`), all in rad.

    Parameters
    ----------
    admittance_phase : float
        ``max |arg Y(jω)|`` of the structure's velocity admittance ``Y = jω H``.
    impedance_phase : float
        ``max |arg Z_c(jω)|`` of the controller's velocity impedance ``Z_c = −P/(jω)``.
    loop_phase : float
        ``max |arg L(jω)|``, ``L = Z_c Y = −P H``.
    min_real_impedance : float
        ``min Re Z_c(jω)/|Z_c(jω)|`` (cosine of the phase; ≥ 0 means passive controller).

    Attributes
    ----------
    phase_margin : float
        ``π − max |arg L|``: positive means ``L`` never reaches ``−1``.
    passive : bool
        Both sides positive real on the samples and ``|arg L| < π``.

    Examples
    --------
    >>> from wavenb.analysis import PassivityResult
    >>> r = PassivityResult(np.pi / 2, np.pi / 4, 3 * np.pi / 4, np.sqrt(0.5))
    >>> r.passive, f"{r.phase_margin / np.pi:.2f} pi"
    (True, '0.25 pi')
    """

    admittance_phase: float
    impedance_phase: float
    loop_phase: float
    min_real_impedance: float

    @property
    def phase_margin(self) -> float:
        """``π − max |arg L|``: positive means ``L`` never reaches ``−1``."""
        return float(np.pi - self.loop_phase)

    @property
    def passive(self) -> bool:
        """Both sides positive real on the samples and ``|arg L| < π``."""
        return (self.admittance_phase <= np.pi / 2 + 1e-9
                and self.impedance_phase <= np.pi / 2 + 1e-9 and self.phase_margin > 0)


def passivity_check(plant_receptance: ArrayLike, compensator_values: ArrayLike,
                    omega: ArrayLike) -> PassivityResult:
    """Phase bounds of ``Y = jω H``, ``Z_c = −P/(jω)`` and ``L = −P H`` on ``s = jω``.

    A passive structure (``|arg Y| ≤ π/2``) closed by a passive controller with
    ``|arg Z_c| ≤ π/4`` (``P = g s^{3/2}``, ``g < 0``, eq. 39) has ``|arg L| ≤ 3π/4``: a phase
    margin of at least ``π/4`` whatever the gain.

    Parameters
    ----------
    plant_receptance : array_like
        ``H(jω)`` [m/N] on ``omega``.
    compensator_values : array_like
        ``P(jω)`` [N/m] on ``omega``.
    omega : array_like
        Angular frequencies [rad/s].

    Returns
    -------
    PassivityResult

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import undamped_frequencies, viscous_damping
    >>> from wavenb.control import fractional_compensator
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = viscous_damping(fe, undamped_frequencies(fe)[0])
    >>> P = fractional_compensator(-2.3e3, 1.5)  # eq. (39)
    >>> from wavenb.analysis import passivity_check, receptance
    >>> omega = np.geomspace(1.0, 1e5, 200)
    >>> r = passivity_check(receptance(fe, C, 1j * omega), P(1j * omega), omega)
    >>> r.passive, f"{r.impedance_phase / np.pi:.4f} pi", f"{r.phase_margin / np.pi:.4f} pi"
    (True, '0.2500 pi', '0.2500 pi')
    """
    omega = np.asarray(omega, dtype=float)
    h = np.asarray(plant_receptance, dtype=complex)
    p = np.asarray(compensator_values, dtype=complex)
    y = 1j * omega * h
    z = -p / (1j * omega)
    return PassivityResult(phase_bound(y), phase_bound(z), phase_bound(z * y),
                           float(np.min(z.real / np.abs(z))))


def modal_loss_damping(mass: ArrayLike, stiffness: ArrayLike,
                       loss: ArrayLike) -> NDArray[np.float64]:
    """Viscous ``C`` equal to the hysteretic loss ``j L`` at every undamped mode's frequency.

    With the mass-normalised modes ``Φ`` of ``(K, M)`` and their frequencies ``ω_r``,
    ``C = M Φ W^{-1/2} (Φᵀ L Φ) W^{-1/2} Φᵀ M`` with ``W = diag(ω_r)``: in modal coordinates
    ``jω_r C_rr = j (Φᵀ L Φ)_rr``, so each mode keeps, at its own resonance, the loss the
    hysteretic model gives it.  The choice depends on the structure only (never on a plotted
    band); for ``L = 2ζ K`` it is :func:`wavenb.analysis.modal_damping_matrix` with ``ζ``.
    ``C`` is positive semi-definite whenever ``L`` is.

    Parameters
    ----------
    mass : array_like, (n, n)
        Symmetric positive definite ``M``.
    stiffness : array_like, (n, n)
        Symmetric positive definite ``K``.
    loss : array_like, (n, n)
        Symmetric hysteretic part ``L`` (the imaginary part of the complex stiffness).

    Returns
    -------
    ndarray, (n, n)
        Symmetric ``C``.

    Raises
    ------
    ValueError
        If ``M`` or ``K`` is not positive definite (no modal frequencies).

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import modal_loss_damping
    >>> fe = wn.fe_matrices(paper.beam())
    >>> C = modal_loss_damping(fe.mass, fe.stiffness, fe.eps * fe.element_stiffness)
    >>> from scipy.linalg import eigh
    >>> w2, phi = eigh(fe.stiffness, fe.mass)
    >>> r = 0                                   # the first mode: ω_r C_rr = (Φᵀ L Φ)_rr
    >>> hysteretic = phi[:, r] @ (fe.eps * fe.element_stiffness) @ phi[:, r]
    >>> bool(abs(np.sqrt(w2[r]) * (phi[:, r] @ C @ phi[:, r]) / hysteretic - 1) < 1e-10)
    True
    """
    from scipy.linalg import LinAlgError, eigh

    m = np.asarray(mass, dtype=float)
    k = np.asarray(stiffness, dtype=float)
    ell = np.asarray(loss, dtype=float)
    try:
        lam, phi = eigh(k, m)
    except LinAlgError:
        raise ValueError("mass must be positive definite for modal damping") from None
    if not lam[0] > 0:
        raise ValueError(f"stiffness must be positive definite for modal damping, its "
                         f"smallest modal eigenvalue is {lam[0]:.3g}")
    root = 1.0 / np.sqrt(np.sqrt(lam))
    modal = root[:, None] * (phi.T @ ell @ phi) * root[None, :]
    mp = m @ phi
    c = mp @ modal @ mp.T
    return 0.5 * (c + c.T)


@dataclass(frozen=True)
class StructurePassivity:
    """Outcome of :func:`structure_passivity`.

    Parameters
    ----------
    passive : bool or None
        ``True``: symmetric, ``M`` and ``K`` positive definite, ``C`` and the loss positive
        semi-definite.  ``False``: symmetric, and one of these fails.  ``None``: ``K``, ``M``,
        ``C`` or the loss is not symmetric (or ``M``, ``C`` complex), where this test does not
        apply.
    reason : str
        What holds, or the first premise that fails, for a message.

    Examples
    --------
    >>> from wavenb.analysis import StructurePassivity
    >>> StructurePassivity(True, "ok").passive
    True
    """

    passive: bool | None
    reason: str


def _symmetric(a: NDArray, rtol: float) -> bool:
    return bool(np.max(np.abs(a - a.T), initial=0.0) <= rtol * max(np.max(np.abs(a),
                                                                         initial=0.0), 1e-300))


def structure_passivity(mass: ArrayLike, stiffness: ArrayLike, damping: ArrayLike | None = None,
                        loss: ArrayLike | None = None, rtol: float = 1e-12,
                        definite_stiffness: bool = True) -> StructurePassivity:
    """Check the premises of the passivity bound instead of assuming them.

    The model is ``(s² M + s C + K + j L) q = f`` (``L``: the hysteretic part of the
    stiffness).  It is passive with every mode restrained when ``K``, ``M``, ``C`` and ``L``
    are real symmetric, ``M`` and ``K`` positive definite (Cholesky) and ``C`` and ``L``
    positive semi-definite (smallest eigenvalue ``≥ −rtol·‖·‖``).  Only then does a collocated
    ``P = g s^{3/2}`` with ``g ≤ 0`` keep the loop stable (module docstring, check 3).  A
    non-symmetric ``K`` or ``M`` (a fluid–structure u–p cell, say) is outside the test: the
    result is ``None``, not decided.

    Parameters
    ----------
    mass, stiffness : array_like, (n, n)
        ``M`` and ``K`` (complex arrays are allowed; a non-zero imaginary part of ``M`` is
        outside the test, that of ``K`` belongs in ``loss``).
    damping : array_like, (n, n), optional
        Viscous ``C`` (default none).
    loss : array_like, (n, n), optional
        Hysteretic ``L`` (default none).
    rtol : float, optional
        Relative tolerance of the symmetry and semi-definiteness tests.
    definite_stiffness : bool, optional
        Ask ``K`` to be positive definite (default; every mode restrained), or only positive
        semi-definite (a free cell, a part of a structure).

    Returns
    -------
    StructurePassivity
        The verdict and its reason.

    Examples
    --------
    >>> from wavenb.analysis import structure_passivity
    >>> K = np.array([[2.0, -1.0], [-1.0, 1.0]])
    >>> structure_passivity(np.eye(2), K, loss=1e-3 * K).passive
    True
    >>> r = structure_passivity(np.eye(2), K, loss=-1e-3 * K)
    >>> r.passive
    False
    >>> print(r.reason)
    the loss (imaginary stiffness) is not positive semi-definite (smallest eigenvalue -0.00262)
    >>> structure_passivity(np.eye(2), np.array([[2.0, -1.0], [0.0, 1.0]])).passive is None
    True
    """
    named = {"M": mass, "K": stiffness, "C": damping, "the loss (imaginary stiffness)": loss}
    arrays = {}
    for name, value in named.items():
        if value is None:
            continue
        a = np.asarray(value)
        if not np.all(np.isfinite(a)):
            return StructurePassivity(False, f"{name} is not finite")
        if np.iscomplexobj(a) and np.any(a.imag):
            return StructurePassivity(None, f"{name} is complex: the passivity test does not "
                                            "apply")
        a = np.asarray(a.real, dtype=float)
        if not _symmetric(a, rtol):
            return StructurePassivity(None, f"{name} is not symmetric: the passivity test "
                                            "does not apply")
        arrays[name] = 0.5 * (a + a.T)
    for name in ("M", "K") if definite_stiffness else ("M",):
        try:
            np.linalg.cholesky(arrays[name])
        except np.linalg.LinAlgError:
            low = float(np.linalg.eigvalsh(arrays[name])[0])
            what = "a mode with no restoring stiffness" if name == "K" and low >= 0 else ""
            return StructurePassivity(False, f"{name} is not positive definite (smallest "
                                             f"eigenvalue {low:.3g}{'; ' + what if what else ''})")
    semi = ("C", "the loss (imaginary stiffness)") + (() if definite_stiffness else ("K",))
    for name in semi:
        if name not in arrays or not np.any(arrays[name]):
            continue
        a = arrays[name]
        low = float(np.linalg.eigvalsh(a)[0])
        if low < -rtol * np.linalg.norm(a, 2):
            return StructurePassivity(False, f"{name} is not positive semi-definite (smallest "
                                             f"eigenvalue {low:.3g})")
    if not definite_stiffness:
        return StructurePassivity(True, "M symmetric positive definite, K, C and the loss "
                                        "positive semi-definite")
    return StructurePassivity(True, "K and M symmetric positive definite, C and the loss "
                                    "positive semi-definite")


LOSS_FACTORS = (0.5, 1.0, 2.0)
"""Multiples of the modal-loss damping that :func:`loss_bracketed_roots` tries."""


@dataclass(frozen=True)
class LossBracketedRoots:
    """Outcome of :func:`loss_bracketed_roots`.

    Parameters
    ----------
    stable : bool or None
        The common verdict of every damping tried, or ``None`` if they disagree.
    unstable_roots : int
        Closed-loop roots in the closed right half plane with the modal-loss damping itself.
    counts : tuple of (float, int)
        ``(factor, unstable roots)`` for every multiple of the modal-loss damping tried (one
        entry, factor 1, when there is no loss).
    method : str
        How it was decided, or why not, for a message.

    Examples
    --------
    >>> from wavenb.analysis import LossBracketedRoots
    >>> LossBracketedRoots(True, 0, ((1.0, 0),), "no loss").stable
    True
    """

    stable: bool | None
    unstable_roots: int
    counts: tuple[tuple[float, int], ...]
    method: str


def loss_bracketed_roots(fe: FEMatrices, damping: ArrayLike, loss: ArrayLike, gain: float,
                         exponent: float) -> LossBracketedRoots:
    """Exact fractional roots with the hysteretic loss as modal viscous damping, bracketed.

    The hysteretic loss ``j L`` has no causal (Laplace-domain) model; the root test of
    :func:`fractional_roots` needs one.  The substitute is :func:`modal_loss_damping`, chosen
    from the structure alone: every mode keeps its hysteretic loss at its own frequency.  The
    test runs with the viscous ``damping`` plus ``κ`` times that substitute for ``κ`` in
    :data:`LOSS_FACTORS` (½, 1, 2); the verdict stands only if every ``κ`` gives it, otherwise
    it depends on the damping model and is ``None`` (not decided).  With no loss there is no
    substitute and one test.

    Parameters
    ----------
    fe : FEMatrices
        Mass and (real) stiffness; ``fe.element_stiffness`` and ``fe.eps`` are not used.
    damping : array_like, (n, n)
        The structure's own viscous ``C``.
    loss : array_like, (n, n)
        Hysteretic ``L`` (e.g. ``ε K_e``, or ``Im K`` of a cell).
    gain : float
        ``g`` of ``P = g s^α``.
    exponent : float
        ``α``.

    Returns
    -------
    LossBracketedRoots
        The verdict, the roots with ``κ = 1``, every count, and the method.

    Raises
    ------
    ValueError
        If ``M`` or ``K`` is not positive definite while there is a loss to substitute.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.analysis import loss_bracketed_roots
    >>> fe = wn.fe_matrices(paper.beam())
    >>> loss = fe.eps * fe.element_stiffness
    >>> r = loss_bracketed_roots(fe, np.zeros_like(fe.mass), loss, 1e-6, 1.5)
    >>> r.stable, r.counts
    (True, ((0.5, 0), (1.0, 0), (2.0, 0)))
    >>> loss_bracketed_roots(fe, np.zeros_like(fe.mass), loss, 1.0, 1.5).unstable_roots
    40
    """
    c = np.asarray(damping, dtype=float)
    ell = np.asarray(loss, dtype=float)
    if not np.any(ell):
        roots = fractional_roots(fe, c, gain, exponent)
        return LossBracketedRoots(roots.unstable == 0, roots.unstable, ((1.0, roots.unstable),),
                                  "exact fractional roots, Matignon (no hysteretic loss)")
    substitute = modal_loss_damping(fe.mass, fe.stiffness, ell)
    counts = tuple((kappa, fractional_roots(fe, c + kappa * substitute, gain,
                                            exponent).unstable) for kappa in LOSS_FACTORS)
    main = dict(counts)[1.0]
    verdicts = {n == 0 for _, n in counts}
    listed = ", ".join(f"×{kappa:g}: {n}" for kappa, n in counts)
    model = ("exact fractional roots, Matignon, the hysteretic loss as viscous damping equal "
             "to it at every undamped mode's frequency")
    if len(verdicts) == 1:
        return LossBracketedRoots(main == 0, main, counts,
                                  f"{model}; the same verdict with that damping ×0.5 and ×2 "
                                  f"(unstable roots {listed})")
    return LossBracketedRoots(None, main, counts,
                              f"{model}: the verdict depends on the damping model (unstable "
                              f"roots with that damping {listed})")
