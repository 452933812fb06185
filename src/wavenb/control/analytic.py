"""The analytic design of the fractional compensator ``P = g s^a`` (eq. 39).

With the fitted power laws of eqs. (37)–(38) (``S̃``, ``J`` constant, ``V₁ = v s^{−a}``,
``G = γ s^{−a}``, the small terms dropped) the compensator ``P = g s^a`` makes ``G P = γ g``
and ``V P = [v g, 0]ᵀ`` constant, so ``D`` of eq. (26) does not depend on frequency and the
H∞ problem becomes a minimisation over the real number ``g``.  With ``μ = g / (1 − γ g)``::

    D(μ) = [W1 S̃; O] + μ [W1 v; w] J,          W2 = w s^{−a}

is affine in ``μ``, so every norm of ``D`` is convex in ``μ`` (:func:`analytic_design`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite, check_finite_array
from .plant import closed_loop_map, propagating_reflection, sigma_max
from .powerlaw import ConstantLoopModel, FittedModel

__all__ = ["CRITERIA", "Design", "analytic_design", "constant_closed_loop", "weight_for_gain",
           "GainOptimum", "analytic_gain_optimum"]


CRITERIA: dict[str, str] = {
    "hinf": "minimise σ̄(D) = ‖D‖∞ of eq. (26), weights W1 (constant) and W2 = w s^{-a}",
    "frobenius": "minimise the Frobenius norm ‖W1 S̃_cl‖_F (sum of squared reflection "
                 "coefficients); equals the 2-norm of the controllable first row",
    "cancel_s11": "cancel the ã1 → b̃1 entry of the closed-loop scattering, S̃_cl[0, 0] = 0",
    "propagating": "minimise the reflected power of an incident propagating wave, "
                   "|r11|² with r = Q̃ S̃_cl Q̃⁻¹ (complex wave basis)",
}
"""Design criteria of :func:`analytic_design`."""


@dataclass(frozen=True)
class Design:
    """Result of :func:`analytic_design`: the gain of ``P = g s^a`` (eq. 39) and its criterion.

    Parameters
    ----------
    gain : float
        ``g`` of ``P = g s^a`` [N/m · s^{−a}] (``±inf`` if the infimum is only approached as
        ``|g| → ∞``).
    exponent : float
        ``a``.
    mu : float
        ``μ = g / (1 − γ g)`` at the optimum.
    value : float
        The criterion's optimal value (a norm, or ``|r11|²`` for ``"propagating"``).
    attained : bool
        ``False`` when no finite ``g`` attains the infimum.
    criterion : str
        The key of :data:`CRITERIA` that was optimised.
    W1 : ndarray, shape (2, 2)
        The constant weight on ``b̃``.
    w2 : float
        ``W2 = w2 s^{−a}``.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> from wavenb.control import analytic_design
    >>> design = analytic_design(model, "frobenius")
    >>> print(f"g = {design.gain:.4g}, attained: {design.attained}")
    g = -2303, attained: True
    >>> sorted(design.to_json())[:3]
    ['achieved_norm', 'criterion', 'criterion_text']
    """

    gain: float
    exponent: float
    mu: float
    value: float
    attained: bool
    criterion: str
    W1: NDArray[np.float64]
    w2: float

    def to_json(self) -> dict[str, Any]:
        """The ``data/model.json["controller"]`` entry.

        Returns
        -------
        dict
            ``gain`` (full precision), ``exponent``, ``criterion`` and its text, the weights,
            ``mu`` and ``achieved_norm``.
        """
        return {"gain": float(self.gain), "exponent": float(self.exponent),
                "criterion": self.criterion, "criterion_text": CRITERIA[self.criterion],
                "weights": {"W1": np.asarray(self.W1, dtype=float).tolist(),
                            "W2": {"coefficient": float(self.w2),
                                   "exponent": float(-self.exponent)}},
                "mu": float(self.mu), "achieved_norm": float(self.value)}


def _mu_to_gain(mu: float, gamma: float) -> float:
    den = 1.0 + gamma * mu
    return mu / den if den != 0 else float("inf")


def constant_closed_loop(model: ConstantLoopModel, gain: float, W1: ArrayLike | None = None,
                         w2: float = 0.0) -> NDArray[np.float64]:
    """Frequency-independent ``D(g)`` of the reduced model, shape ``(3, 2)`` (eq. 26).

    ``D = [W1 (S0 + μ v j0ᵀ); w2 μ j0ᵀ]`` with ``μ = g / (1 − γ g)``: eq. (26) for the
    power-law model of eqs. (37)–(38) closed by ``P = g s^a`` (eq. 39) and weighted by
    ``W2 = w2 s^{−a}``.

    Parameters
    ----------
    model : ConstantLoopModel
        The reduced model (:meth:`FittedModel.frequency_independent`).
    gain : float
        ``g`` of ``P = g s^a``.
    W1 : array_like, shape (2, 2), optional
        Constant weight on ``b̃`` (default ``I``).
    w2 : float
        Coefficient of ``W2 = w2 s^{−a}`` (default 0).

    Returns
    -------
    ndarray, shape (3, 2)
        ``D``, real.

    Raises
    ------
    ValueError
        If ``gain`` is not finite or ``1 − γ g = 0``.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> from wavenb.control import constant_closed_loop
    >>> cm = model.frequency_independent()
    >>> np.array_equal(constant_closed_loop(cm, 0.0)[:2], cm.S0)  # P = 0: open loop
    True
    >>> constant_closed_loop(cm, -2.3e3)[:2].round(3).tolist()
    [[-0.5, 0.5], [0.0, -1.0]]
    """
    g = check_finite("gain", gain)
    den = 1.0 - model.gamma * g
    if den == 0.0:
        raise ValueError("1 − γ g = 0: the loop is singular at this gain")
    return _affine_D(model, g / den, W1, w2)


def _affine_D(model: ConstantLoopModel, mu: float, W1: ArrayLike | None, w2: float
              ) -> NDArray[np.float64]:
    W1 = np.eye(2) if W1 is None else np.asarray(W1, dtype=float)
    top = W1 @ (model.S0 + mu * np.outer(model.v, model.j0))
    return np.vstack([top, w2 * mu * model.j0[None, :]])


def analytic_design(model: FittedModel | ConstantLoopModel, criterion: str = "frobenius",
                    W1: ArrayLike | None = None, w2: float = 0.0,
                    max_loop_gain: float = 1e3) -> Design:
    """Optimal ``g`` of ``P = g s^a`` for the frequency-independent loop (eqs. 26, 39).

    ``D`` is affine in ``μ = g / (1 − γ g)``: ``D(μ) = A + μ B`` with ``A = [W1 S0; 0]``,
    ``B = [W1 v; w2] j0ᵀ`` (``W2 = w2 s^{−a}``).  Hence

    - ``"frobenius"``: ``μ* = −⟨A, B⟩ / ‖B‖²_F`` (closed form);
    - ``"cancel_s11"``: ``(S0 + μ v j0ᵀ)[0, 0] = 0``, ``μ* = −S0[0,0] / (v1 j01)``;
    - ``"propagating"``: ``r11(μ) = a + μ b`` is affine, ``μ* = −Re(ā b) / |b|²``;
    - ``"hinf"``: ``σ̄(A + μ B)`` is convex in ``μ``; minimised numerically (Brent), or in
      closed form (as ``"frobenius"``) when ``D`` has a single non-zero row.

    Then ``g = μ / (1 + γ μ)``; ``μ* = −1/γ`` means ``|g| → ∞`` (not attained).  An optimum
    with loop gain ``|γ g| > max_loop_gain`` is also reported as not attained (``gain = ±inf``):
    it is the limit ``y → 0`` (a pinned end) displaced to a huge finite ``g`` only by the
    rounding of the fitted coefficients.

    Parameters
    ----------
    model : FittedModel or ConstantLoopModel
        A :class:`FittedModel` is reduced with :meth:`FittedModel.frequency_independent`.
    criterion : str
        One of :data:`CRITERIA` (default ``"frobenius"``).
    W1 : array_like, shape (2, 2), optional
        Constant weight on ``b̃`` (default ``I``).
    w2 : float
        ``W2 = w2 s^{−a}`` (only ``"hinf"`` uses it; default 0).
    max_loop_gain : float
        Largest ``|γ g|`` reported as attained (default 10³).

    Returns
    -------
    Design
        The gain, the criterion's value and whether it is attained.

    Raises
    ------
    ValueError
        Unknown criterion, non-finite weights, or a model in which the compensator cannot act
        (``v j0ᵀ = 0``).

    Examples
    --------
    The Frobenius criterion on the fitted model gives the paper's ``P = −2.3e3 s^{3/2}``
    (eq. 39); the unweighted H∞ criterion has no finite optimum (``σ̄ → 1`` as ``|g| → ∞``):

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> from wavenb.control import analytic_design
    >>> d = analytic_design(model, "frobenius")
    >>> print(f"g = {d.gain:.2e}, ||W1 S_cl||_F = {d.value:.4f}")
    g = -2.30e+03, ||W1 S_cl||_F = 1.2247
    >>> h = analytic_design(model, "hinf")
    >>> h.attained, h.gain, f"{h.value:.4f}"
    (False, -inf, '1.0000')
    """
    if criterion not in CRITERIA:
        raise ValueError(f"criterion must be one of {sorted(CRITERIA)}, got {criterion!r}")
    cm = model.frequency_independent() if isinstance(model, FittedModel) else model
    W1a = np.eye(2) if W1 is None else np.asarray(check_finite_array("W1", W1), dtype=float)
    if W1a.shape != (2, 2):
        raise ValueError(f"W1 must be 2×2, got {W1a.shape}")
    w2 = check_finite("w2", w2)
    if not np.any(np.outer(cm.v, cm.j0)):
        raise ValueError("v j0ᵀ = 0: the compensator does not act on the scattering")
    gamma = cm.gamma
    A = _affine_D(cm, 0.0, W1a, w2 if criterion == "hinf" else 0.0)
    B = _affine_D(cm, 1.0, W1a, w2 if criterion == "hinf" else 0.0) - A

    if criterion == "frobenius":
        mu = -float(np.sum(A * B) / np.sum(B * B))
        value = float(np.linalg.norm(A + mu * B))
    elif criterion == "cancel_s11":
        if cm.v[0] * cm.j0[0] == 0:
            raise ValueError("S̃_cl[0, 0] does not depend on g")
        mu = -float(cm.S0[0, 0] / (cm.v[0] * cm.j0[0]))
        value = 0.0
    elif criterion == "propagating":
        a = complex(propagating_reflection(cm.S0))
        b = complex(propagating_reflection(np.outer(cm.v, cm.j0)))
        mu = -float((np.conj(a) * b).real / abs(b) ** 2)
        value = float(abs(a + mu * b) ** 2)
    elif np.count_nonzero(np.any(A != 0, axis=1) | np.any(B != 0, axis=1)) <= 1:
        # one non-zero row (e.g. W1 = diag(1, 0), W2 = 0): σ̄ is its 2-norm, closed form
        mu = -float(np.sum(A * B) / np.sum(B * B))
        value = float(np.linalg.norm(A + mu * B, 2))
    else:
        from scipy.optimize import minimize_scalar

        scale = 1.0 / max(abs(gamma), float(np.max(np.abs(np.outer(cm.v, cm.j0)))))

        def f(x: float) -> float:
            return float(np.linalg.norm(A + (x * scale) * B, 2))

        res = minimize_scalar(f, bracket=(-1.0, 0.0), method="brent",
                              options={"xtol": 1e-12, "maxiter": 500})
        mu = float(res.x) * scale
        value = float(res.fun)
    gain = _mu_to_gain(mu, gamma)
    attained = bool(np.isfinite(gain) and abs(gamma * gain) <= max_loop_gain)
    if not attained:
        gain = float(np.copysign(np.inf, gain)) if np.isfinite(gain) else float("inf")
    return Design(gain=float(gain), exponent=cm.exponent, mu=mu, value=value,
                  attained=bool(attained), criterion=criterion, W1=W1a, w2=w2)


def weight_for_gain(model: FittedModel | ConstantLoopModel, target_gain: float,
                    bracket: tuple[float, float] = (1e-12, 1.0)) -> float:
    """The ``w`` of ``W2 = w s^{−a}`` (``W1 = I``) for which the H∞ design gives ``target_gain``.

    Diagnostic only (which control-effort weight of eq. 24 the paper would have needed for
    its eq. 39); found with Brent's method on ``log w``.

    Parameters
    ----------
    model : FittedModel or ConstantLoopModel
        The plant model (a :class:`FittedModel` is reduced first).
    target_gain : float
        The wanted ``g`` of ``P = g s^a``.
    bracket : tuple of float
        ``(w_low, w_high)`` searched (default ``(1e-12, 1)``).

    Returns
    -------
    float
        ``w``.

    Raises
    ------
    ValueError
        If no ``w`` in the bracket gives the target.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> from wavenb.control import analytic_design, weight_for_gain
    >>> w = weight_for_gain(model, -2.3e3)
    >>> print(f"w = {w:.3e}")
    w = 3.012e-04
    >>> print(f"{analytic_design(model, 'hinf', w2=w).gain:.1f}")
    -2300.0
    """
    from scipy.optimize import brentq

    target = check_finite("target_gain", target_gain)
    cm = model.frequency_independent() if isinstance(model, FittedModel) else model

    def h(logw: float) -> float:
        d = analytic_design(cm, "hinf", w2=float(np.exp(logw)))
        if not d.attained:
            return 50.0
        if d.gain == 0.0:
            return -50.0
        return float(np.log(abs(d.gain)) - np.log(abs(target)))

    lo, hi = np.log(bracket[0]), np.log(bracket[1])
    if h(lo) * h(hi) > 0:
        raise ValueError(f"no weight in {bracket} gives g = {target:g}")
    return float(np.exp(brentq(h, lo, hi, xtol=1e-14, rtol=1e-12)))


class GainOptimum(NamedTuple):
    """Result of :func:`analytic_gain_optimum`.

    Attributes
    ----------
    gain : float
        ``g`` of ``P = g s^{−α_G}``.
    gamma : float
        ``σ̄(D)`` at that gain (frequency independent).

    Examples
    --------
    >>> from wavenb.control import GainOptimum
    >>> opt = GainOptimum(gain=-2.3e3, gamma=0.71)
    >>> opt.gain
    -2300.0
    """

    gain: float
    """``g`` of ``P = g s^{−α_G}``."""
    gamma: float
    """``σ̄(D)`` at that gain (frequency independent)."""


def analytic_gain_optimum(model: FittedModel, W1: ArrayLike, rho: float,
                          bounds: tuple[float, float] = (-1e5, 1e5)) -> GainOptimum:
    """Best real gain ``g`` of ``P = g s^{−α_G}`` for a power-law model, by a scalar search.

    With ``V ∝ G ∝ s^{α_G}``, constant ``S̃``, ``J`` and ``W2 = ρ G`` the closed loop ``D`` of
    eq. (26) (:func:`~wavenb.control.closed_loop_map`) is frequency independent, so the H∞
    problem reduces to minimising ``σ̄(D(g))`` over the real ``g``: a log-spaced scan of
    ``bounds``, then a bounded refinement around the best point.  This numeric search checks
    :func:`analytic_design` on models it does not reduce (e.g. with ``W2 = ρ G``).

    Parameters
    ----------
    model : FittedModel
        Power-law model (eqs. 37–38); evaluated at ``s = j``.
    W1 : array_like, shape (k1, 2)
        Constant weight on ``b̃``.
    rho : float
        ``W2 = ρ G`` (0: no control-effort weight).
    bounds : tuple of float
        ``(g_min, g_max)``, ``g_min < 0 < g_max``, scanned on a log grid of each sign.

    Returns
    -------
    GainOptimum
        ``g`` and ``σ̄(D)`` there.

    Raises
    ------
    ValueError
        If ``rho`` or ``W1`` is not finite.

    Examples
    --------
    Weighting only the first reflected wave (``W1 = [1 0]``), the search finds the same gain
    as the Frobenius design, about the paper's ``−2.3e3``:

    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> from wavenb.control import analytic_gain_optimum
    >>> opt = analytic_gain_optimum(model.without(paper.structural_zeros()), [[1.0, 0.0]], 0.0)
    >>> print(f"g = {opt.gain:.4g}, sigma = {opt.gamma:.4f}")
    g = -2303, sigma = 0.7071
    """
    from scipy.optimize import minimize_scalar

    rho = check_finite("rho", rho)
    s = np.array([1j])
    S, V, J, G = model.evaluate(s)
    alpha = -model.G.exponent
    W1 = np.atleast_2d(np.asarray(check_finite_array("W1", W1), dtype=float))

    def gamma(g: ArrayLike) -> NDArray[np.float64]:
        P = (np.asarray(g, dtype=float)[..., None] * s**alpha)[..., None, None]
        return sigma_max(closed_loop_map(S, V, J, G, P, W1, rho * G))[..., 0]

    grid = np.concatenate([-np.logspace(-2, np.log10(-bounds[0]), 400)[::-1],
                           np.logspace(-2, np.log10(bounds[1]), 400)])
    vals = gamma(grid)
    i = int(np.argmin(vals))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    res = minimize_scalar(lambda g: float(gamma(g)), bounds=(min(lo, hi), max(lo, hi)),
                          method="bounded",
                          options={"xatol": 1e-10 * max(abs(lo), abs(hi)), "maxiter": 500})
    return GainOptimum(float(res.x), float(res.fun))
