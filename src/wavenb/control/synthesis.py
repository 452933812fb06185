"""State-space H∞ synthesis on a rational approximation of the scattering plant (beyond the paper).

The paper poses the compensator design as the H∞ problem of eqs. (24)–(27) but solves it
analytically for the power-law model of eqs. (37)–(38), obtaining ``P = g s^{3/2}`` (eq. 39).
This module solves the same problem with a standard state-space solver:

1. :func:`oustaloup` — Oustaloup's recursive rational approximation of ``s^α`` over a band
   (biproper, real, stable and minimum phase: poles and zeros on the negative real axis;
   implemented in :mod:`wavenb.control.rational`);
2. :class:`~wavenb.control.FittedModel` — the fitted model
   ``[b̃; y] = [[S̃, V], [J, G]] [ã; u]`` of eqs. (33)–(38), every entry ``c s^α``;
3. :class:`RationalPlant` — that model with every fractional power replaced by its
   Oustaloup approximation (one shared block per exponent, driven by ``u``), and the
   generalized plant of eq. (27) with weights ``W1`` (constant) and ``W2 = ρ G(s)``;
4. :func:`synthesize` — ``control.hinfsyn`` (SLICOT ``sb10ad``, γ-iteration) on it;
5. :func:`analytic_controller` — the analytic design realised on the same rational plant, to
   compare γ and frequency responses (eq. 26 is :func:`wavenb.control.closed_loop_map`).

Conventions: ``s = jω``, principal branch for ``s^α``; state ordering ``[y, θ, V, M]`` and the
shear actuator :data:`wavenb.scattering.SHEAR` (the paper's ``[0 1]ᵀ`` of eq. 34).  Note that
the paper's eq. (26) lacks the compensator: the closed loop of eq. (27) with ``u = P y`` is
``D = [W1 S̃; 0] + [W1 V; W2] P (I − G P)⁻¹ J``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._optional import needs
from .._validation import as_frequencies, check_nonnegative
from ..model.parameters import BeamParameters
from ..scattering import SHEAR, force_boundary, sensor_relation
from ..waves import element_waves
from .powerlaw import FittedModel, PowerLaw
from .rational import RationalApproximation, oustaloup

__all__ = [
    "RationalApproximation",
    "oustaloup",
    "evaluate_state_space",
    "PlantData",
    "plant_data",
    "RationalPlant",
    "rational_plant",
    "analytic_controller",
    "SynthesisResult",
    "synthesize",
    "hinf_norm",
    "lft_closed_loop",
    "least_squares_compensator",
]


def evaluate_state_space(A: ArrayLike, B: ArrayLike, C: ArrayLike, D: ArrayLike,
                         s: ArrayLike) -> NDArray[np.complex128]:
    """``C (sI − A)⁻¹ B + D`` at every ``s`` (batched solve).

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix.
    B : array_like, shape (n, m)
        Input matrix.
    C : array_like, shape (p, n)
        Output matrix.
    D : array_like, shape (p, m)
        Feedthrough.
    s : array_like
        Laplace variable, any shape.

    Returns
    -------
    ndarray, shape (*s.shape, p, m)
        Complex transfer matrix (``D`` alone when ``n = 0``).

    Examples
    --------
    ``2/(s + 1) + 0.5`` at ``s = 0`` and ``s = j``:

    >>> from wavenb.control.synthesis import evaluate_state_space
    >>> H = evaluate_state_space([[-1.0]], [[1.0]], [[2.0]], [[0.5]], np.array([0.0, 1j]))
    >>> H.shape, H[:, 0, 0].tolist()
    ((2, 1, 1), [(2.5+0j), (1.5-1j)])
    """
    A, B, C, D = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (A, B, C, D))
    s = np.asarray(s, dtype=complex)
    n = A.shape[0]
    if n == 0:
        return np.broadcast_to(D, s.shape + D.shape).astype(complex)
    lhs = s[..., None, None] * np.eye(n) - A
    x = np.linalg.solve(lhs, np.broadcast_to(B, s.shape + B.shape))
    return C @ x + D


def _controller_response(K: Any, s: ArrayLike) -> NDArray[np.complex128]:
    """SISO frequency response of a ``control.StateSpace`` (or anything with A, B, C, D)."""
    return evaluate_state_space(K.A, K.B, K.C, K.D, s)[..., 0, 0]


# ----------------------------------------------------------------------------------------------
# Plant data and models
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PlantData:
    """Frequency-response data of ``b̃ = S̃ ã_s + V u``, ``y = J ã_s + G u`` (eqs. 21–23).

    Parameters
    ----------
    omega : ndarray, shape (nf,)
        Angular frequencies [rad/s].
    S : ndarray, shape (nf, 2, 2)
        ``S̃`` of eq. (23), real-Jordan basis.
    V : ndarray, shape (nf, 2)
        ``V`` of eq. (23) [1/N].
    J : ndarray, shape (nf, 2)
        ``J`` of eq. (21) [m].
    G : ndarray, shape (nf,)
        ``G`` of eq. (21) [m/N].

    Examples
    --------
    >>> from wavenb import paper
    >>> from wavenb.control import synthesis as sy
    >>> data = sy.plant_data(2 * np.pi * np.array([1.0, 10.0, 100.0]), paper.BEAM)
    >>> data.S.shape, data.V.shape, data.J.shape, data.G.shape
    ((3, 2, 2), (3, 2), (3, 2), (3,))
    """

    omega: NDArray[np.float64]
    S: NDArray[np.complex128]
    V: NDArray[np.complex128]
    J: NDArray[np.complex128]
    G: NDArray[np.complex128]


def plant_data(omega: ArrayLike, beam: BeamParameters, cells: int = 0
               ) -> PlantData:
    """Plant data from the wave model of one element: free end, shear actuator at node 0.

    ``cells = s − n`` is the distance of the displacement sensor from the actuated end in
    elements (eqs. 19–23; ``cells = 0`` is the collocated eqs. 33–36).  The sensor must lie
    in a stretch of identical elements (for the paper's beam: ``cells ≤ 1``, node 1 being
    the first support; the waves ``ã_s`` are those just left of node ``s``).

    Parameters
    ----------
    omega : array_like, shape (nf,)
        Angular frequencies [rad/s], positive.
    beam : BeamParameters
        The element.
    cells : int
        Sensor distance ``s − n`` in elements (default 0, collocated).

    Returns
    -------
    PlantData

    Examples
    --------
    Collocated, the data are the free-end relations of eqs. (33)–(36):

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import synthesis as sy
    >>> omega = 2 * np.pi * np.logspace(0, 2, 5)
    >>> data = sy.plant_data(omega, paper.BEAM)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> np.allclose(data.G, rel.G, rtol=1e-12, atol=0), np.allclose(data.J, rel.J, rtol=1e-12)
    (True, True)
    """
    omega = as_frequencies(omega)
    dec = element_waves(omega, beam)
    end = force_boundary(dec.Y_tilde, SHEAR)
    rel = sensor_relation(dec.Y_tilde, dec.E_tilde, end, cells, np.array([[1.0, 0.0]]))
    return PlantData(omega, rel.S_tilde, end.V[..., 0], rel.J[..., 0, :], rel.G[..., 0, 0])


def _group_exponents(terms: Sequence[PowerLaw]) -> list[float]:
    alphas: list[float] = []
    for t in terms:
        if t.coefficient != 0.0 and t.exponent != 0.0:
            if not any(abs(t.exponent - a) < 1e-9 for a in alphas):
                alphas.append(t.exponent)
    return alphas


@dataclass(frozen=True)
class RationalPlant:
    """Finite-dimensional real approximation of a :class:`~wavenb.control.FittedModel`.

    The ``ã`` columns (``S̃``, ``J``) must be constants (exponent 0, as eqs. 37–38 after the
    structural zeros are dropped); each distinct exponent ``α`` of the ``u`` column
    (``V``, ``G``) is one Oustaloup block ``R_α(s) ≈ s^α`` driven by ``u``, shared by the
    entries with that exponent and by the weight ``W2 = ρ G``.  Built by
    :func:`rational_plant`; beyond the paper, it lets a state-space solver attack the H∞
    problem of eqs. (24)–(27).

    Parameters
    ----------
    model : FittedModel
        The power-law model of eqs. (37)–(38).
    blocks : dict of float to RationalApproximation
        One Oustaloup approximation per exponent of the ``u`` column.
    band_hz : tuple of float
        The band [Hz] the approximation is meant for.

    Attributes
    ----------
    order : int
        Number of states of the plant.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import synthesis as sy
    >>> omega = 2 * np.pi * np.logspace(0, 2, 41)
    >>> data = sy.plant_data(omega, paper.BEAM)
    >>> model = wn.FittedModel.fit(data.omega, data.S, data.V, data.J, data.G, (1.0, 100.0))
    >>> model = model.without(paper.structural_zeros())  # eq. (37) without its small terms
    >>> plant = sy.rational_plant(model)  # 1 Hz – 1 kHz
    >>> plant.order, list(plant.blocks)
    (8, [-1.5])
    >>> s = 2j * np.pi * np.logspace(0, 3, 31)
    >>> G = plant.evaluate(s)[3]
    >>> print(f"{np.abs(G / model.evaluate(s)[3] - 1).max():.3f}")  # within 5 % of s^(-3/2)
    0.048
    """

    model: FittedModel
    blocks: dict[float, RationalApproximation]
    band_hz: tuple[float, float]

    @property
    def order(self) -> int:
        """Number of states of the plant."""
        return sum(b.order for b in self.blocks.values())

    def _term(self, term: PowerLaw, s: NDArray) -> NDArray:
        if term.coefficient == 0.0:
            return np.zeros(s.shape, dtype=complex)
        if term.exponent == 0.0:
            return np.full(s.shape, term.coefficient, dtype=complex)
        return term.coefficient * self._block(term.exponent)(s)

    def _block(self, alpha: float) -> RationalApproximation:
        for a, blk in self.blocks.items():
            if abs(a - alpha) < 1e-9:
                return blk
        raise KeyError(alpha)

    def evaluate(self, s: ArrayLike) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """The rational plant's matrices, shaped as by :meth:`wavenb.control.FittedModel.evaluate`.

        Parameters
        ----------
        s : array_like
            Laplace variable, any shape ``(…)``.

        Returns
        -------
        S, V, J, G : ndarray
            ``S̃ (…, 2, 2)``, ``V (…, 2, 1)``, ``J (…, 1, 2)``, ``G (…, 1, 1)``, complex.
        """
        s = np.asarray(s, dtype=complex)
        m = self.model
        S = np.stack([np.stack([self._term(e, s) for e in row], -1) for row in m.S], -2)
        V = np.stack([self._term(e, s) for e in m.V], -1)[..., :, None]
        J = np.stack([self._term(e, s) for e in m.J], -1)[..., None, :]
        return S, V, J, self._term(m.G, s)[..., None, None]

    def generalized_plant(self, W1: ArrayLike, rho: float) -> Any:
        """Generalized plant of eq. (27) as a ``control.StateSpace``.

        Inputs ``[ã_1, ã_2, u]``, outputs ``[W1 b̃ (r rows), W2 u, y]`` with ``W2 = ρ G(s)``:
        the control effort is measured by the displacement it alone would produce at the
        end, times ``ρ`` (with ``G ∝ s^{−3/2}`` this is ``W2 = w·R_{−3/2}(s)``).

        Parameters
        ----------
        W1 : array_like, shape (r, 2)
            Constant weight on ``b̃``.
        rho : float
            ``ρ ≥ 0`` of ``W2 = ρ G``.

        Returns
        -------
        control.StateSpace
            ``order`` states, inputs ``a1, a2, u``, outputs ``z1 … zr, W2u, y``.

        Raises
        ------
        ValueError
            If ``W1`` does not have two columns, ``rho`` is negative, or an entry of ``S̃`` or
            ``J`` is not constant.
        """
        with needs("H∞ synthesis", "python-control", "control"):
            import control

        W1 = np.atleast_2d(np.asarray(W1, dtype=float))
        if W1.shape[1] != 2:
            raise ValueError(f"W1 must have two columns, got shape {W1.shape}")
        check_nonnegative("rho", rho)
        m = self.model
        for t in [e for row in m.S for e in row] + list(m.J):
            if t.coefficient != 0.0 and t.exponent != 0.0:
                raise ValueError("the ã columns (S̃, J) must be constant for this realization")
        S0 = np.array([[e.coefficient for e in row] for row in m.S])
        J0 = np.array([[e.coefficient for e in m.J]])
        # Output map of the u column: rows [b̃1, b̃2, W2 u, y] as combinations of blocks.
        u_terms = [m.V[0], m.V[1], PowerLaw(rho * m.G.coefficient, m.G.exponent), m.G]
        As, Bs, Cs, Ds = [], [], [], np.zeros((4, 1))
        for alpha, blk in self.blocks.items():
            a, b, c, d = blk.realization()
            coeff = np.array([[t.coefficient if (t.coefficient != 0.0
                                                 and abs(t.exponent - alpha) < 1e-9) else 0.0]
                              for t in u_terms])
            As.append(a)
            Bs.append(b)
            Cs.append(coeff @ c)
            Ds = Ds + coeff @ d
        for row, t in enumerate(u_terms):  # constant terms of the u column
            if t.coefficient != 0.0 and t.exponent == 0.0:
                Ds[row, 0] += t.coefficient
        from scipy.linalg import block_diag

        A = block_diag(*As)
        Bu = np.vstack(Bs)
        Cu = np.hstack(Cs)  # (4, n)
        n = A.shape[0]
        r = W1.shape[0]
        # Outputs z = [W1 b̃; W2 u], y.
        Ob = np.vstack([W1 @ Cu[:2], Cu[2:3], Cu[3:4]])
        D_a = np.vstack([W1 @ S0, np.zeros((1, 2)), J0])
        D_u = np.vstack([W1 @ Ds[:2], Ds[2:3], Ds[3:4]])
        B = np.hstack([np.zeros((n, 2)), Bu])
        D = np.hstack([D_a, D_u])
        names_z = [f"z{i + 1}" for i in range(r)] + ["W2u"]
        return control.ss(A, B, Ob, D, inputs=["a1", "a2", "u"], outputs=names_z + ["y"])


def rational_plant(model: FittedModel, band_hz: tuple[float, float] = (1.0, 1e3),
                   order_per_decade: float = 1.2, margin_decades: float = 1.5
                   ) -> RationalPlant:
    """Replace every fractional power of ``model`` by an Oustaloup approximation.

    Each block approximates ``s^α`` on ``band_hz`` widened by ``margin_decades`` on both
    sides (so that the edge effects of the recursion fall outside ``band_hz``), with
    ``ceil(order_per_decade × decades)`` sections.  The result makes the plant of eq. (27)
    finite-dimensional (beyond the paper).

    Parameters
    ----------
    model : FittedModel
        Power-law model (eqs. 37–38) with constant ``S̃`` and ``J``.
    band_hz : tuple of float
        ``(f_low, f_high)`` [Hz] where the approximation must hold (default 1 Hz – 1 kHz).
    order_per_decade : float
        Sections per decade of the widened band (default 1.2).
    margin_decades : float
        Widening on each side, in decades (default 1.5).

    Returns
    -------
    RationalPlant

    Raises
    ------
    ValueError
        If ``band_hz`` is not ``0 < low < high``.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import synthesis as sy
    >>> omega = 2 * np.pi * np.logspace(0, 2, 41)
    >>> data = sy.plant_data(omega, paper.BEAM)
    >>> model = wn.FittedModel.fit(data.omega, data.S, data.V, data.J, data.G, (1.0, 100.0))
    >>> model = model.without(paper.structural_zeros())  # eq. (37) without its small terms
    >>> sy.rational_plant(model).order  # 1 Hz – 1 kHz widened to six decades
    8
    >>> sy.rational_plant(model, (1.0, 10.0), margin_decades=0.5).order
    3
    """
    lo, hi = band_hz
    if not 0 < lo < hi:
        raise ValueError(f"band_hz must satisfy 0 < low < high, got {band_hz!r}")
    w_lo = 2 * np.pi * lo / 10**margin_decades
    w_hi = 2 * np.pi * hi * 10**margin_decades
    order = int(np.ceil(order_per_decade * np.log10(w_hi / w_lo) - 1e-9))
    terms = list(model.V) + [model.G]
    blocks = {alpha: oustaloup(alpha, (w_lo, w_hi), order) for alpha in _group_exponents(terms)}
    return RationalPlant(model=model, blocks=blocks, band_hz=(float(lo), float(hi)))


# ----------------------------------------------------------------------------------------------
# Closed loop, analytic design, synthesis
# ----------------------------------------------------------------------------------------------


def analytic_controller(gain: float, plant: RationalPlant) -> Any:
    """The analytic design ``g s^{−α_G}`` realised as ``g / R_{α_G}(s)`` (``control.StateSpace``).

    On the rational plant ``G R⁻¹`` and ``V R⁻¹`` are then constants, so the closed loop is
    exactly the frequency-independent ``D(g)`` of the analytic criterion (eq. 39), and the
    cancelled poles/zeros of ``R`` are stable: this proper, stable controller is admissible
    for the H∞ problem and its ``‖D‖∞`` bounds the optimum from above.

    Parameters
    ----------
    gain : float
        ``g`` of the analytic design (e.g. :func:`~wavenb.control.analytic_gain_optimum`).
    plant : RationalPlant
        The rational plant whose ``G`` block is inverted.

    Returns
    -------
    control.StateSpace
        Input ``y``, output ``u``, ``plant``'s ``G``-block order.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import synthesis as sy
    >>> omega = 2 * np.pi * np.logspace(0, 2, 41)
    >>> data = sy.plant_data(omega, paper.BEAM)
    >>> model = wn.FittedModel.fit(data.omega, data.S, data.V, data.J, data.G, (1.0, 100.0))
    >>> model = model.without(paper.structural_zeros())  # eq. (37) without its small terms
    >>> plant = sy.rational_plant(model, (1.0, 10.0), margin_decades=0.5)  # a small plant
    >>> from wavenb.control import analytic_gain_optimum
    >>> W1 = np.array([[1.0, 0.0]])
    >>> g, sigma = analytic_gain_optimum(model, W1, 0.0)
    >>> K = sy.analytic_controller(g, plant)
    >>> closed = sy.lft_closed_loop(plant.generalized_plant(W1, 0.0), K)
    >>> print(f"{sigma:.6f} {sy.hinf_norm(closed, 2 * np.pi * 3.0):.6f}")
    0.707107 0.707107
    """
    with needs("H∞ synthesis", "python-control", "control"):
        import control

    inv = plant._block(plant.model.G.exponent).inverse()
    A, B, C, D = inv.realization()
    return control.ss(A, B * gain, C, D * gain, inputs=["y"], outputs=["u"])


def hinf_norm(sys: Any, frequency_scale: float = 1.0) -> float:
    """H∞ norm of a stable ``control.StateSpace`` (SLICOT ``ab13dd`` via python-control).

    The norm of eq. (25) for a state-space closed loop.  ``frequency_scale`` ``ω_c`` rescales
    time (``A/ω_c``, ``B/ω_c``) before the computation, which leaves the norm unchanged but
    conditions systems with widely spread poles.

    Parameters
    ----------
    sys : control.StateSpace
        A stable system.
    frequency_scale : float
        ``ω_c`` [rad/s] (default 1).

    Returns
    -------
    float
        ``sup_ω σ̄(H(jω))``.

    Examples
    --------
    ``1/(s + 1)`` peaks at ``ω = 0`` with gain 1, whatever the time scale:

    >>> import control
    >>> from wavenb.control.synthesis import hinf_norm
    >>> H = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])
    >>> print(f"{hinf_norm(H):.6f} {hinf_norm(H, frequency_scale=100.0):.6f}")
    1.000000 1.000000
    """
    with needs("H∞ synthesis", "python-control", "control"):
        import control

    scaled = control.ss(sys.A / frequency_scale, sys.B / frequency_scale, sys.C, sys.D)
    return float(control.norm(scaled, p="inf", tol=1e-10))


@dataclass(frozen=True)
class SynthesisResult:
    """Output of :func:`synthesize`.

    Parameters
    ----------
    controller : control.StateSpace
        ``K(s)`` with ``u = K y`` in physical units (N/m).
    gamma : float
        Achieved ``‖D‖∞`` of the closed loop on the rational plant, *verified*
        independently (:func:`lft_closed_loop`, :func:`hinf_norm`), not the solver's claim.
    gamma_bracket : tuple of float
        ``(γ_infeasible, γ_feasible)`` at the end of the bisection.
    closed_loop : control.StateSpace
        ``ã → [W1 b̃; W2 u]`` with the controller (on the rational plant).
    plant : control.StateSpace
        The generalized plant of eq. (27).
    attempts : int
        Number of solver calls.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import synthesis as sy
    >>> omega = 2 * np.pi * np.logspace(0, 2, 41)
    >>> data = sy.plant_data(omega, paper.BEAM)
    >>> model = wn.FittedModel.fit(data.omega, data.S, data.V, data.J, data.G, (1.0, 100.0))
    >>> model = model.without(paper.structural_zeros())  # eq. (37) without its small terms
    >>> plant = sy.rational_plant(model, (1.0, 10.0), margin_decades=0.5)  # a small plant
    >>> res = sy.synthesize(plant, [[1.0, 0.0]], 0.0, rtol=1e-2)
    >>> lo, hi = res.gamma_bracket
    >>> bool(lo <= res.gamma <= hi * (1 + 1e-6)), res.controller.input_labels
    (True, ['y'])
    """

    controller: Any
    gamma: float
    gamma_bracket: tuple[float, float]
    closed_loop: Any
    plant: Any
    attempts: int

    def compensator(self, s: ArrayLike) -> NDArray[np.complex128]:
        """``K(s)`` at complex ``s`` (for :meth:`wavenb.structures.MultiSpanBeam.receptance`).

        Parameters
        ----------
        s : array_like
            Laplace variable, any shape.

        Returns
        -------
        ndarray
            Complex ``K(s)`` [N/m], the shape of ``s``.
        """
        return _controller_response(self.controller, s)


def synthesize(plant: RationalPlant, W1: ArrayLike, rho: float, rtol: float = 1e-4,
               gamma_start: float = 10.0) -> SynthesisResult:
    """H∞ synthesis on the plant of eq. (27) by a verified γ-bisection.

    Each step asks SLICOT ``sb10ad`` (the routine behind ``control.hinfsyn``, via slycot) for
    a suboptimal controller at a fixed ``γ`` (``job=4``) and accepts it only if the closed
    loop, rebuilt independently, is stable with ``‖D‖∞ ≤ γ (1 + 10⁻⁶)``; the bisection stops
    when the bracket is narrower than ``rtol``.  (``control.hinfsyn`` itself runs the
    routine's own γ-iteration from ``γ = 10¹⁰⁰``, which on this plant — gains spread over many
    decades by ``s^{−3/2}`` — returned controllers far from optimal with a misreported γ.)
    Before the solver, time is scaled by the band centre ``ω_c``, the control input by
    ``κ = 1/|G(jω_c)|``, and the plant is balanced (``control.balred`` keeping every
    state); the returned controller is in physical units.

    Parameters
    ----------
    plant : RationalPlant
        The rational plant (:func:`rational_plant`).
    W1 : array_like, shape (r, 2)
        Constant weight on ``b̃`` (eq. 24).
    rho : float
        ``W2 = ρ G`` (eq. 24).
    rtol : float
        Relative width of the final γ bracket (default 1e-4).
    gamma_start : float
        First ``γ`` tried; doubled until a controller is found (default 10).

    Returns
    -------
    SynthesisResult

    Raises
    ------
    RuntimeError
        If no stabilizing controller is found below ``γ = 10⁸``.

    Examples
    --------
    The state-space optimum equals the analytic one, ``σ̄ = 1/√2`` for ``W1 = [1 0]``: the
    compensator of eq. (39) is H∞-optimal on this plant.

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import synthesis as sy
    >>> omega = 2 * np.pi * np.logspace(0, 2, 41)
    >>> data = sy.plant_data(omega, paper.BEAM)
    >>> model = wn.FittedModel.fit(data.omega, data.S, data.V, data.J, data.G, (1.0, 100.0))
    >>> model = model.without(paper.structural_zeros())  # eq. (37) without its small terms
    >>> plant = sy.rational_plant(model, (1.0, 10.0), margin_decades=0.5)  # a small plant
    >>> res = sy.synthesize(plant, [[1.0, 0.0]], 0.0, rtol=1e-2)
    >>> print(f"gamma = {res.gamma:.4f}, 1/sqrt(2) = {1 / np.sqrt(2):.4f}")
    gamma = 0.7071, 1/sqrt(2) = 0.7071
    """
    with needs("H∞ synthesis", "python-control and slycot", "control"):
        import control
        from slycot import sb10ad

    P = plant.generalized_plant(W1, rho)
    wc = 2 * np.pi * np.sqrt(plant.band_hz[0] * plant.band_hz[1])
    kappa = 1.0 / abs(plant.evaluate(np.array([1j * wc]))[3][0, 0, 0])
    scale_in = np.diag([1.0, 1.0, kappa])
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=FutureWarning, module="control")
        Ps = control.ss(P.A / wc, P.B @ scale_in / wc, P.C, P.D @ scale_in)
        Pb = control.balred(Ps, Ps.nstates, method="truncate")
    n, m, p = Pb.nstates, Pb.ninputs, Pb.noutputs
    attempts = 0

    def attempt(gam: float):
        nonlocal attempts
        attempts += 1
        try:
            out = sb10ad(n, m, p, 1, 1, gam, Pb.A, Pb.B, Pb.C, Pb.D, job=4)
        except Exception:  # noqa: BLE001 - slycot raises several types for "no controller"
            return None
        K = control.ss(out[1] * wc, out[2] * wc, kappa * out[3], kappa * out[4],
                       inputs=["y"], outputs=["u"])
        try:
            CL = lft_closed_loop(P, K)
        except ValueError:
            return None
        if np.max(np.linalg.eigvals(CL.A / wc).real) >= 0:
            return None
        norm = hinf_norm(CL, wc)
        if not norm <= gam * (1 + 1e-6):
            return None
        return K, CL, norm

    hi = float(gamma_start)
    best = attempt(hi)
    while best is None:
        hi *= 2.0
        if hi > 1e8:
            raise RuntimeError("no stabilizing H∞ controller found")
        best = attempt(hi)
    hi = min(hi, best[2])
    lo = 0.0
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi) if lo > 0 else 0.5 * hi
        res = attempt(mid)
        if res is None:
            lo = mid
        else:
            best = res
            hi = min(mid, res[2])
    K, CL, norm = best
    return SynthesisResult(controller=K, gamma=float(norm), gamma_bracket=(lo, hi),
                           closed_loop=CL, plant=P, attempts=attempts)


def lft_closed_loop(plant: Any, controller: Any) -> Any:
    """``ã → z`` of the generalized plant closed by ``u = K y`` (lower LFT, one u, one y).

    The state-space form of eq. (26).  Assembled directly (python-control's ``lft`` rejects
    this well-posed loop by a rank test that is not scale invariant: ``D22 ≈ 10⁻¹³`` against
    ``D_K ≈ 10¹³``).

    Parameters
    ----------
    plant : control.StateSpace
        Generalized plant with the control input last and the measurement last
        (:meth:`RationalPlant.generalized_plant`).
    controller : control.StateSpace
        SISO ``K``, ``u = K y``.

    Returns
    -------
    control.StateSpace
        States ``[x_plant, x_controller]``, inputs ``ã``, outputs ``z``.

    Raises
    ------
    ValueError
        If the loop is not well posed (``1 − D_K D22 = 0``).

    Examples
    --------
    A static gain ``K = 0`` leaves the open-loop map ``W1 S̃``:

    >>> import control
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import synthesis as sy
    >>> omega = 2 * np.pi * np.logspace(0, 2, 41)
    >>> data = sy.plant_data(omega, paper.BEAM)
    >>> model = wn.FittedModel.fit(data.omega, data.S, data.V, data.J, data.G, (1.0, 100.0))
    >>> model = model.without(paper.structural_zeros())  # eq. (37) without its small terms
    >>> plant = sy.rational_plant(model, (1.0, 10.0), margin_decades=0.5)  # a small plant
    >>> P = plant.generalized_plant([[1.0, 0.0]], 0.0)
    >>> open_loop = sy.lft_closed_loop(P, control.ss([], [], [], [[0.0]]))
    >>> np.asarray(open_loop.D)[0].round(4).tolist()  # first row of S̃ = [[1, 2], [0, −1]]
    [1.0, 2.0]
    """
    with needs("H∞ synthesis", "python-control", "control"):
        import control

    A, B, C, D = plant.A, plant.B, plant.C, plant.D
    Ak, Bk, Ck, Dk = controller.A, controller.B, controller.C, controller.D
    B1, B2 = B[:, :-1], B[:, -1:]
    C1, C2 = C[:-1], C[-1:]
    D11, D12, D21, D22 = D[:-1, :-1], D[:-1, -1:], D[-1:, :-1], D[-1:, -1:]
    # u = Ck xk + Dk y, y = C2 x + D21 w + D22 u  =>  (1 − Dk D22) u = Ck xk + Dk (C2 x + D21 w)
    e = 1.0 - float((Dk @ D22)[0, 0])
    if abs(e) < 1e-12:
        raise ValueError("the loop is not well posed (1 − D_K D22 = 0)")
    u_x, u_xk, u_w = Dk @ C2 / e, Ck / e, Dk @ D21 / e
    y_x, y_xk, y_w = C2 + D22 @ u_x, D22 @ u_xk, D21 + D22 @ u_w
    Acl = np.block([[A + B2 @ u_x, B2 @ u_xk], [Bk @ y_x, Ak + Bk @ y_xk]])
    Bcl = np.vstack([B1 + B2 @ u_w, Bk @ y_w])
    Ccl = np.hstack([C1 + D12 @ u_x, D12 @ u_xk])
    Dcl = D11 + D12 @ u_w
    return control.ss(Acl, Bcl, Ccl, Dcl)


def least_squares_compensator(data: PlantData, W1: ArrayLike) -> NDArray[np.complex128]:
    """Pointwise best complex compensator ``P(jω)`` for ``W2 = 0`` and a one-row ``W1``.

    Then ``D = W1 S̃ + (W1 V) Q J`` (eq. 26) is a row and ``σ̄(D) = ‖D‖₂``, minimised over
    complex ``Q`` by least squares: ``Q* = −(W1 S̃) J^H / ((W1 V) J J^H)``,
    ``P* = Q*/(1 + G Q*)``.  This is the unconstrained (in general non-causal) ideal; with
    ``cells = 0`` and the power-law plant it is ``g s^{3/2}`` exactly (eq. 39).

    Parameters
    ----------
    data : PlantData
        Frequency-response data of the plant.
    W1 : array_like, shape (1, 2)
        One-row weight on ``b̃``.

    Returns
    -------
    ndarray, shape (nf,)
        Complex ``P*(jω)`` [N/m].

    Raises
    ------
    ValueError
        If ``W1`` has more than one row.

    Examples
    --------
    On the wave data of the paper's element the ideal compensator is ``g s^{3/2}`` with
    ``g`` close to the paper's ``−2.3e3``:

    >>> from wavenb import paper
    >>> from wavenb.control import synthesis as sy
    >>> omega = 2 * np.pi * np.logspace(0, 2, 5)
    >>> P = sy.least_squares_compensator(sy.plant_data(omega, paper.BEAM), [[1.0, 0.0]])
    >>> g = P / (1j * omega) ** 1.5
    >>> print(f"{g.real.min():.0f} to {g.real.max():.0f}")
    -2312 to -2310
    >>> bool(np.all(np.abs(g.imag) < 1e-3 * np.abs(g.real)))
    True
    """
    W1 = np.atleast_2d(np.asarray(W1, dtype=float))
    if W1.shape[0] != 1:
        raise ValueError("least_squares_compensator needs a one-row W1")
    a = (W1 @ data.S)[..., 0, :]
    b = (data.V @ W1[0])
    jj = np.sum(np.abs(data.J) ** 2, axis=-1)
    q = -np.sum(a * np.conj(data.J), axis=-1) / (b * jj)
    return q / (1.0 + data.G * q)
