"""The wave-based H∞ compensator (eqs. 23–27, 39) and the closed-loop analysis of Figure 6.

Plant in the real-Jordan wave basis (eqs. 23 and 21)::

    b̃ = S̃ ã + V u,        y = J ã + G u,

with ``ã`` the incident (left-going) waves at the sensor, ``b̃`` the reflected (right-going)
waves at the actuator, ``u`` the actuator force and ``y`` the sensor output.  The controlled
output of eq. (24) is ``v = [W1 b̃; W2 u]``; with ``u = P y`` (``y = (I − G P)⁻¹ J ã``)::

    D = [W1 S̃; O] + [W1 V; W2] P (I − G P)⁻¹ J                                    (26)

Eq. (26) as printed omits the ``P`` between ``[W1 V; W2]`` and ``(I − G P)⁻¹``: without it
the product ``V (I − G P)⁻¹ J`` has the units of ``V J`` (m/N, not a reflection
coefficient) and ``P = 0`` would not give the open-loop scattering.  This module uses the
corrected form.

With the fitted power laws of eqs. (37)–(38) (``S̃``, ``J`` constant, ``V₁ = v s^{−3/2}``,
``G = γ s^{−3/2}``, the small terms dropped) the compensator ``P = g s^{3/2}`` makes
``G P = γ g`` and ``V P = [v g, 0]ᵀ`` constant, so ``D`` is independent of frequency and the
H∞ problem becomes a minimisation over the real number ``g``: with
``μ = g / (1 − γ g)`` (a Möbius map of ``g``)::

    D(μ) = [W1 S̃; O] + μ [W1 v; w] J,          W2 = w s^{−3/2}

is affine in ``μ``, so every norm of ``D`` is a convex function of ``μ``
(:func:`analytic_design`).

The second half of the module analyses closed-loop frequency responses: peak location on
very sharp resonances (:func:`refine_peaks`, :func:`resonance_grid`), modal damping from a
local rational fit of the FRF (:func:`fit_mode`), peak reductions
(:func:`peak_reductions`), and the reproduction report of the paper's printed numbers
(:func:`reproduction_report`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import check_finite, check_finite_array
from .fit import PowerLaw

__all__ = [
    "FittedModel",
    "ConstantLoopModel",
    "DroppedTerm",
    "power_weight",
    "evaluate_compensator",
    "closed_loop_map",
    "GeneralizedPlant",
    "sigma_max",
    "hinf_norm_on_grid",
    "CRITERIA",
    "Design",
    "analytic_design",
    "constant_closed_loop",
    "propagating_reflection",
    "actuator_power",
    "symbolic_closed_loop",
    "refine_peaks",
    "grid_local_maxima",
    "resonance_grid",
    "ModeFit",
    "fit_mode",
    "identify_modes",
    "scan_gain",
    "weight_for_gain",
    "paper_model",
    "half_power_damping",
    "PeakReduction",
    "peak_reductions",
    "ReportRow",
    "PAPER_VALUES",
    "reproduction_report",
    "format_report",
    "markdown_report",
]

Weight = ArrayLike | Callable[[NDArray[np.complex128]], ArrayLike] | None
Compensator = ArrayLike | Callable[[NDArray[np.complex128]], ArrayLike]


PAPER_VALUES: dict[str, Any] = {
    "S11": (1.0, 0.0), "S12": (2.0, 0.0), "S21": (1.0e-13, 3.0), "S22": (-1.0, 0.0),
    "V1": (5.0e-4, -1.5), "V2": (-4.0e-17, 1.5),
    "G": (1.0e-3, -1.5), "J1": (0.4, 0.0), "J2": (0.4, 0.0),
    "P": (-2.3e3, 1.5),
    "small_terms_db": 40.0,
    "modes_below_1khz": 8,
    "first_frequency_deviation_percent": 16.0,
    "damping": "good damping improvement",
}
"""The numbers the paper prints (eqs. 37–39 as ``(coefficient, exponent)``, section 4).

These are the only typed-in numbers of the reproduction; everything beside them is computed.
"""


# ----------------------------------------------------------------------------------------------
# The fitted model of eqs. (37)–(38)
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class DroppedTerm:
    """A fitted entry that is not of the form needed for a frequency-independent loop.

    ``level_db`` is ``20 log10(|term| / |reference|)`` at ``f_ref_hz``, the reference being
    the largest kept entry of the same block row (the paper's "about 40 dB at 10³ Hz").
    """

    name: str
    term: PowerLaw
    f_ref_hz: float
    level_db: float


@dataclass(frozen=True)
class ConstantLoopModel:
    """The fitted model reduced to the terms that ``P = g s^a`` turns into constants.

    ``S̃ = S0``, ``V = v s^{−a}``, ``J = j0``, ``G = γ s^{−a}`` (eqs. 37–38 with the small terms
    set to zero).

    Attributes
    ----------
    S0 : ndarray, shape (2, 2)
    v : ndarray, shape (2,)
    j0 : ndarray, shape (2,)
    gamma : float
    exponent : float
        ``a`` (3/2 for the beam): the compensator is ``g s^a``.
    dropped : tuple of DroppedTerm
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
    """The fitted scattering model ``b̃ = S ã + V u``, ``y = J ã + G u`` (eqs. 37–38).

    Every entry is a :class:`wavenb.fit.PowerLaw` ``c s^α``.  Layout as in ``data/model.json``
    (CONVENTIONS.md): ``S`` 2×2, ``V`` 2, ``J`` 2, ``G`` scalar.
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
        """Build from the dict of :func:`wavenb.continuous.free_end_power_laws` (same layout)."""
        return cls.from_json(laws)

    def to_json(self) -> dict[str, Any]:
        """The ``data/model.json`` layout."""
        return {"S": [[t.to_json() for t in row] for row in self.S],
                "V": [t.to_json() for t in self.V],
                "J": [t.to_json() for t in self.J],
                "G": self.G.to_json()}

    def evaluate(self, s: ArrayLike) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """``S̃ (..., 2, 2)``, ``V (..., 2, 1)``, ``J (..., 1, 2)``, ``G (..., 1, 1)`` at ``s``."""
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


# ----------------------------------------------------------------------------------------------
# Generalized plant and closed-loop map (eqs. 24–27)
# ----------------------------------------------------------------------------------------------


def power_weight(w: float, exponent: float) -> Callable[[NDArray[np.complex128]], NDArray]:
    """A scalar weight ``W(s) = w s^exponent`` (e.g. ``W2 = w s^{−3/2}``), principal branch."""
    w = check_finite("w", w)
    exponent = check_finite("exponent", exponent)

    def W(s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        return w * np.power(np.asarray(s, dtype=complex), exponent)

    return W


def _as_matrix_response(name: str, value: Any, s: NDArray, rows: int | None, cols: int | None
                        ) -> NDArray[np.complex128]:
    """Evaluate a weight/compensator (callable of s, scalar, matrix or per-frequency array)."""
    if callable(value):
        value = value(s)
    arr = np.asarray(check_finite_array(name, value), dtype=complex)
    nf = s.shape[0]
    if arr.ndim == 0:
        arr = arr * np.ones((nf, 1, 1))
    elif arr.ndim == 1:
        if arr.shape[0] != nf:
            raise ValueError(f"{name}: a 1-D response must have one value per frequency "
                             f"({nf}), got {arr.shape[0]}")
        arr = arr[:, None, None]
    elif arr.ndim == 2:
        arr = np.broadcast_to(arr, (nf,) + arr.shape)
    elif arr.ndim != 3 or arr.shape[0] != nf:
        raise ValueError(f"{name} must be a scalar, a matrix, or (n_freq, r, c); got {arr.shape}")
    if rows is not None and arr.shape[1] != rows:
        if arr.shape[1:] == (1, 1) and cols is not None and rows == cols:
            arr = arr * np.eye(rows)
        else:
            raise ValueError(f"{name} must have {rows} rows, got shape {arr.shape[1:]}")
    if cols is not None and arr.shape[2] != cols:
        raise ValueError(f"{name} must have {cols} columns, got shape {arr.shape[1:]}")
    return arr


def evaluate_compensator(P: Compensator, s: ArrayLike, inputs: int = 1, outputs: int = 1
                         ) -> NDArray[np.complex128]:
    """Frequency response ``P(s)``, shape ``(n_freq, inputs, outputs)`` (``u = P y``).

    ``P`` is a callable of ``s`` (e.g. :func:`wavenb.structures.fractional_compensator`),
    a scalar or matrix gain, or frequency-response data (``(n_freq,)`` or
    ``(n_freq, m, r)``).
    """
    s = np.atleast_1d(np.asarray(s, dtype=complex))
    if s.ndim != 1:
        raise ValueError("s must be one-dimensional")
    return _as_matrix_response("P", P, s, inputs, outputs)


def closed_loop_map(S_tilde: ArrayLike, V: ArrayLike, J: ArrayLike, G: ArrayLike,
                    P: ArrayLike, W1: ArrayLike | None = None, W2: ArrayLike | None = None
                    ) -> NDArray[np.complex128]:
    """``D = [W1 S̃; O] + [W1 V; W2] P (I − G P)⁻¹ J`` of eq. (26) (``P`` restored), batched.

    Parameters
    ----------
    S_tilde : array, (n_freq, p, p)
    V : array, (n_freq, p, m)
    J : array, (n_freq, r, p)
    G : array, (n_freq, r, m)
    P : array, (n_freq, m, r)
        Compensator response, ``u = P y``.
    W1 : array, (n_freq, k1, p) or (k1, p), optional
        Default the identity.
    W2 : array, (n_freq, k2, m) or (k2, m), optional
        Default ``O`` (m × m zeros).

    Returns
    -------
    ndarray, (n_freq, k1 + k2, p)
    """
    S_t = np.asarray(check_finite_array("S_tilde", S_tilde), dtype=complex)
    V = np.asarray(check_finite_array("V", V), dtype=complex)
    J = np.asarray(check_finite_array("J", J), dtype=complex)
    G = np.asarray(check_finite_array("G", G), dtype=complex)
    P = np.asarray(check_finite_array("P", P), dtype=complex)
    p, m, r = S_t.shape[-1], V.shape[-1], J.shape[-2]
    if (S_t.shape[-2:] != (p, p) or V.shape[-2] != p or J.shape[-1] != p
            or G.shape[-2:] != (r, m) or P.shape[-2:] != (m, r)):
        raise ValueError("inconsistent shapes: need S̃ (p,p), V (p,m), J (r,p), G (r,m), P (m,r); "
                         f"got {S_t.shape}, {V.shape}, {J.shape}, {G.shape}, {P.shape}")
    W1 = np.eye(p) if W1 is None else np.asarray(check_finite_array("W1", W1), dtype=complex)
    W2 = np.zeros((m, m)) if W2 is None else np.asarray(check_finite_array("W2", W2), dtype=complex)
    if W1.shape[-1] != p or W2.shape[-1] != m:
        raise ValueError(f"W1 must have {p} columns and W2 {m}; got {W1.shape}, {W2.shape}")
    loop = np.linalg.solve(np.eye(r) - G @ P, J)  # y per unit ã
    u = P @ loop  # u per unit ã
    top = W1 @ (S_t + V @ u)
    bottom = W2 @ u
    lead = np.broadcast_shapes(top.shape[:-2], bottom.shape[:-2])
    return np.concatenate([np.broadcast_to(top, lead + top.shape[-2:]),
                           np.broadcast_to(bottom, lead + bottom.shape[-2:])], axis=-2)


@dataclass(frozen=True)
class GeneralizedPlant:
    """The generalized plant of eq. (27) on a frequency grid, with explicit weights.

    ``[v; y] = [[W1 S̃, W1 V], [O, W2], [J, G]] [ã; u]``.  Construct from frequency-response
    data (``S̃, V, J, G`` of eqs. 23, 21) or from a :class:`FittedModel`.

    Attributes
    ----------
    s : ndarray, (n_freq,)
        Laplace variable ``jω``.
    S_tilde, V, J, G : ndarray
        Shapes ``(n_freq, p, p)``, ``(n_freq, p, m)``, ``(n_freq, r, p)``, ``(n_freq, r, m)``.
    W1, W2 : ndarray
        ``(n_freq, k1, p)`` and ``(n_freq, k2, m)``.
    """

    s: NDArray[np.complex128]
    S_tilde: NDArray[np.complex128]
    V: NDArray[np.complex128]
    J: NDArray[np.complex128]
    G: NDArray[np.complex128]
    W1: NDArray[np.complex128] = field(default=None)  # type: ignore[assignment]
    W2: NDArray[np.complex128] = field(default=None)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        s = np.atleast_1d(np.asarray(check_finite_array("s", self.s), dtype=complex))
        if s.ndim != 1:
            raise ValueError("s must be one-dimensional")
        nf = s.shape[0]
        arrays = {}
        for name in ("S_tilde", "V", "J", "G"):
            arr = np.asarray(check_finite_array(name, getattr(self, name)), dtype=complex)
            if arr.ndim == 2:
                arr = np.broadcast_to(arr, (nf,) + arr.shape)
            if arr.ndim != 3 or arr.shape[0] != nf:
                raise ValueError(f"{name} must be (n_freq, ., .) with n_freq = {nf}, "
                                 f"got {arr.shape}")
            arrays[name] = arr
        p, m, r = arrays["S_tilde"].shape[-1], arrays["V"].shape[-1], arrays["J"].shape[-2]
        w1 = np.eye(p) if self.W1 is None else self.W1
        w2 = np.zeros((m, m)) if self.W2 is None else self.W2
        W1 = _as_matrix_response("W1", w1, s, None, p)
        W2 = _as_matrix_response("W2", w2, s, None, m)
        object.__setattr__(self, "s", s)
        for name, arr in arrays.items():
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "W1", W1)
        object.__setattr__(self, "W2", W2)
        closed_loop_map(arrays["S_tilde"][:1], arrays["V"][:1], arrays["J"][:1],
                        arrays["G"][:1], np.zeros((1, m, r)), W1[:1], W2[:1])  # shape check

    @classmethod
    def from_model(cls, model: FittedModel, s: ArrayLike, W1: Weight = None,
                   W2: Weight = None) -> GeneralizedPlant:
        """The plant of the fitted power laws (eqs. 37–38) at ``s``."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        S, V, J, G = model.evaluate(s)
        return cls(s, S, V, J, G, W1, W2)  # type: ignore[arg-type]

    def matrix(self) -> NDArray[np.complex128]:
        """The block matrix of eq. (27), ``(n_freq, k1 + k2 + r, p + m)``."""
        nf, p = self.S_tilde.shape[0], self.S_tilde.shape[-1]
        k2 = self.W2.shape[-2]
        top = np.concatenate([self.W1 @ self.S_tilde, self.W1 @ self.V], -1)
        mid = np.concatenate([np.zeros((nf, k2, p)), self.W2], -1)
        bot = np.concatenate([self.J, self.G], -1)
        return np.concatenate([top, mid, bot], -2)

    def closed_loop(self, P: Compensator) -> NDArray[np.complex128]:
        """``D`` of eq. (26) for ``u = P y``; ``P`` a callable of ``s`` or response data."""
        m, r = self.V.shape[-1], self.J.shape[-2]
        Pm = evaluate_compensator(P, self.s, m, r)
        return closed_loop_map(self.S_tilde, self.V, self.J, self.G, Pm, self.W1, self.W2)


def sigma_max(D: ArrayLike) -> NDArray[np.float64]:
    """Largest singular value ``σ̄(D(jω))`` per frequency, shape ``(n_freq,)``."""
    D = np.asarray(check_finite_array("D", D))
    return np.linalg.svd(D, compute_uv=False)[..., 0]


def hinf_norm_on_grid(D: ArrayLike) -> float:
    """``‖D‖∞ ≈ max_ω σ̄(D(jω))`` over the sampled frequencies (eq. A1)."""
    return float(np.max(sigma_max(D)))


# ----------------------------------------------------------------------------------------------
# Analytic design for the frequency-independent loop
# ----------------------------------------------------------------------------------------------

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
    """Result of :func:`analytic_design`.

    Attributes
    ----------
    gain : float
        ``g`` of ``P = g s^a`` (``±inf`` if the infimum is only approached as ``|g| → ∞``).
    exponent : float
        ``a``.
    mu : float
        ``μ = g / (1 − γ g)`` at the optimum.
    value : float
        The criterion's optimal value (a norm, or ``|r11|²`` for ``"propagating"``).
    attained : bool
        ``False`` when no finite ``g`` attains the infimum.
    criterion : str
    W1 : ndarray
    w2 : float
        ``W2 = w2 s^{−a}``.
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
        """The ``data/model.json["controller"]`` entry."""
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

    ``D = [W1 (S0 + μ v j0ᵀ); w2 μ j0ᵀ]`` with ``μ = g / (1 − γ g)``.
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


def propagating_reflection(S_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Reflection of the propagating wave into itself, ``r11`` of ``r = Q̃ S̃ Q̃⁻¹``.

    Batched over leading axes.  ``|r11|²`` is the fraction of the power of an incident
    propagating wave that is reflected as a propagating wave.
    """
    from .waves import Q_TILDE, Q_TILDE_INV

    S = np.asarray(check_finite_array("S_tilde", S_tilde), dtype=complex)
    return (Q_TILDE @ S @ Q_TILDE_INV)[..., 0, 0]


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
        One of :data:`CRITERIA`.
    W1 : array (2, 2), optional
        Constant weight on ``b̃`` (default ``I``).
    w2 : float
        ``W2 = w2 s^{−a}`` (only ``"hinf"`` uses it; default 0).

    Raises
    ------
    ValueError
        Unknown criterion, non-finite weights, or a model in which the compensator cannot act
        (``v j0ᵀ = 0``).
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


def actuator_power(P: Compensator, omega: ArrayLike) -> NDArray[np.float64]:
    """Time-averaged power the actuator delivers to the beam per unit ``|y|²``.

    With ``u = P y`` the external force along ``+y`` and the velocity ``jω y``:
    ``Π = ½ Re(u · conj(jω y)) = ½ |y|² Re(P(jω) · (−jω))``.  For ``P = g s^{3/2}``,
    ``Π / |y|² = g ω^{5/2} / (2√2)``: ``g < 0`` extracts power from the beam.
    """
    omega = np.asarray(check_finite_array("omega", omega), dtype=float)
    s = 1j * omega.ravel()
    p = evaluate_compensator(P, s)[:, 0, 0].reshape(omega.shape)
    return 0.5 * np.real(p * np.conj(1j * omega))


def scan_gain(plant: GeneralizedPlant, gains: ArrayLike, exponent: float = 1.5,
              rows: slice | Sequence[int] | None = None) -> NDArray[np.float64]:
    """``‖D‖∞`` on the plant's grid for ``P = g s^exponent``, for each ``g`` in ``gains``.

    ``rows`` selects rows of ``D`` (e.g. ``[0]`` for the reflected ``b̃₁`` only, the same as
    ``W1 = diag(1, 0)``).  Batched over gains and frequencies.
    """
    g = np.atleast_1d(np.asarray(check_finite_array("gains", gains), dtype=float))
    exponent = check_finite("exponent", exponent)
    base = np.power(plant.s, exponent)
    P = g[:, None, None, None] * base[None, :, None, None]
    D = closed_loop_map(plant.S_tilde[None], plant.V[None], plant.J[None], plant.G[None], P,
                        plant.W1[None], plant.W2[None])
    if rows is not None:
        D = D[..., rows, :] if isinstance(rows, slice) else D[..., list(rows), :]
    return np.max(np.linalg.svd(D, compute_uv=False)[..., 0], axis=-1)


def weight_for_gain(model: FittedModel | ConstantLoopModel, target_gain: float,
                    bracket: tuple[float, float] = (1e-12, 1.0)) -> float:
    """The ``w`` of ``W2 = w s^{−a}`` (``W1 = I``) for which the H∞ design gives ``target_gain``.

    Diagnostic only (which control-effort weight the paper would have needed); found with
    Brent's method on ``log w``.

    Raises
    ------
    ValueError
        If no ``w`` in the bracket gives the target.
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


def paper_model(j_coefficient: float | None = None,
                paper: Mapping[str, Any] = PAPER_VALUES) -> FittedModel:
    """The model of eqs. (37)–(38) with the paper's printed (rounded) coefficients.

    ``j_coefficient`` replaces the printed ``J = [0.4, 0.4]`` (e.g. by 4, the value implied by
    ``J = [1 0](M_b S + M_a)`` for displacement-normalised waves).
    """
    def law(name: str, override: float | None = None) -> dict[str, float]:
        c, e = paper[name]
        return {"coefficient": float(c if override is None else override), "exponent": float(e)}

    return FittedModel.from_json({
        "S": [[law("S11"), law("S12")], [law("S21"), law("S22")]],
        "V": [law("V1"), law("V2")],
        "J": [law("J1", j_coefficient), law("J2", j_coefficient)],
        "G": law("G")})


def symbolic_closed_loop() -> dict[str, Any]:
    """Sympy derivation of the frequency-independent closed loop and its optimal gains.

    Symbols: ``s``, gain ``g``, power-law coefficients ``v`` (``V₁ = v s^{−3/2}``), ``γ``
    (``G = γ s^{−3/2}``), ``J = [j1, j2]``, ``S̃ = [[s11, s12], [0, s22]]`` (``V₂``, ``S̃₂₁``
    dropped as in eq. 37).

    Returns
    -------
    dict
        ``"symbols"``; ``"D"`` (2×2 ``S̃_cl`` from eq. 26 with ``W1 = I``, ``W2 = 0``);
        ``"D_s_free"`` (``True`` if ``∂D/∂s = 0``); ``"mu"`` (``g/(1 − γ g)``);
        ``"gain_cancel_s11"``, ``"gain_frobenius"``, ``"gain_propagating"`` (closed forms of
        ``g``); ``"beam"`` (these for ``s11 = 1, s12 = 2, s22 = −1, j1 = j2 = 4, γ = 2v``);
        ``"r11"`` (the propagating reflection), ``"sigma_lower_bound"`` (``|s22|``).
    """
    import sympy as sp

    s = sp.symbols("s", positive=True)
    g = sp.symbols("g", real=True)
    v, gam = sp.symbols("v gamma", positive=True)
    j1, j2, s11, s12, s22 = sp.symbols("j1 j2 s11 s12 s22", real=True)
    a = sp.Rational(3, 2)
    S = sp.Matrix([[s11, s12], [0, s22]])
    V = sp.Matrix([v * s**-a, 0])
    J = sp.Matrix([[j1, j2]])
    G = gam * s**-a
    P = g * s**a
    D = sp.simplify(S + V * P * (1 - G * P) ** -1 * J)  # eq. (26), W1 = I, W2 = 0, P restored
    s_free = all(sp.simplify(sp.diff(e, s)) == 0 for e in D)
    mu = sp.symbols("mu", real=True)
    D_mu = S + mu * sp.Matrix([v, 0]) * J
    g_of_mu = sp.solve(sp.Eq(mu, g / (1 - gam * g)), g)[0]
    mu_cancel = sp.solve(D_mu[0, 0], mu)[0]
    frob = sum(e**2 for e in D_mu)
    mu_frob = sp.solve(sp.diff(frob, mu), mu)[0]
    Q = sp.Matrix([[1, sp.I], [1, -sp.I]])
    r = sp.simplify(Q * D_mu * Q.inv())
    r11 = sp.expand(r[0, 0])
    power = sp.expand(r11 * sp.conjugate(r11))
    mu_prop = sp.solve(sp.diff(power, mu), mu)[0]
    out = {
        "symbols": {"s": s, "g": g, "v": v, "gamma": gam, "j1": j1, "j2": j2,
                    "s11": s11, "s12": s12, "s22": s22, "mu": mu},
        "D": D,
        "D_s_free": bool(s_free),
        "mu": g / (1 - gam * g),
        "g_of_mu": g_of_mu,
        "gain_cancel_s11": sp.simplify(g_of_mu.subs(mu, mu_cancel)),
        "gain_frobenius": sp.simplify(g_of_mu.subs(mu, mu_frob)),
        "gain_propagating": sp.simplify(g_of_mu.subs(mu, mu_prop)),
        "r11": r11,
        "sigma_lower_bound": sp.Abs(s22),
    }
    beam = {s11: 1, s12: 2, s22: -1, j1: 4, j2: 4, gam: 2 * v}
    out["beam"] = {k: sp.simplify(out[k].subs(beam))
                   for k in ("gain_cancel_s11", "gain_frobenius", "gain_propagating")}
    out["beam"]["D"] = sp.simplify(D.subs(beam))
    out["beam"]["D_at_g_infinity"] = D.subs(beam).applyfunc(lambda e: sp.limit(e, g, -sp.oo))
    return out


# ----------------------------------------------------------------------------------------------
# Frequency-response analysis: peaks, grids, damping
# ----------------------------------------------------------------------------------------------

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


# ----------------------------------------------------------------------------------------------
# Reproduction report
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ReportRow:
    """One line of the reproduction report."""

    item: str
    paper: str
    ours: str
    ratio: str
    verdict: str


def _ratio_verdict(ours: float, paper: float, rel: float) -> tuple[str, str]:
    if paper == 0:
        return "—", "agrees" if ours == 0 else "differs"
    r = ours / paper
    if abs(r - 1) <= rel:
        return f"{r:.3f}", "agrees"
    if abs(r - 1) <= 0.5 and r > 0:
        return f"{r:.3f}", "same order, differs"
    return f"{r:.3g}", "differs"


def reproduction_report(fit: FittedModel, gain: float, exponent: float,
                        small_term_db: Mapping[str, float], modes_below_1khz: int,
                        deviations_percent: Mapping[str, float],
                        reductions_db: Sequence[float], zetas: Sequence[float],
                        zeta_open: float, rel: float = 0.05,
                        paper: Mapping[str, Any] = PAPER_VALUES) -> list[ReportRow]:
    """Rows comparing every number the paper prints with ours (eqs. 37–39, section 4).

    Parameters
    ----------
    fit : FittedModel
        Our fitted model (``data/model.json["fit"]``).
    gain, exponent : float
        Our compensator (``data/model.json["controller"]``).
    small_term_db : mapping
        Level of each dropped term relative to the kept ones at 1 kHz (dB, negative).
    modes_below_1khz : int
        Our count of natural frequencies below 1 kHz.
    deviations_percent : mapping
        First natural frequency relative to various "uniform beams", ``100 (f/f_ref − 1)``.
    reductions_db, zetas : sequences
        Peak reductions (dB) and closed-loop damping ratios of the resonances below 1 kHz.
    zeta_open : float
        Open-loop damping ratio (for the "damping improvement" factor).
    rel : float
        Relative tolerance for "agrees" on coefficients.

    Returns
    -------
    list of ReportRow
    """
    rows: list[ReportRow] = []
    terms = {"S11": fit.S[0][0], "S12": fit.S[0][1], "S21": fit.S[1][0], "S22": fit.S[1][1],
             "V1": fit.V[0], "V2": fit.V[1], "G": fit.G, "J1": fit.J[0], "J2": fit.J[1]}
    for name, term in terms.items():
        c_p, e_p = paper[name]
        ratio, verdict = _ratio_verdict(term.coefficient, c_p, rel)
        if abs(term.exponent - e_p) > 0.05:
            verdict = "exponent differs"
        eq = "38" if name in ("G", "J1", "J2") else "37"
        rows.append(ReportRow(f"eq. ({eq}) {name}", f"{c_p:.2g} s^{e_p:g}",
                              f"{term.coefficient:.4g} s^{term.exponent:.4g}", ratio, verdict))
    c_p, e_p = paper["P"]
    ratio, verdict = _ratio_verdict(gain, c_p, rel)
    rows.append(ReportRow("eq. (39) P", f"{c_p:.2g} s^{e_p:g}",
                          f"{gain:.5g} s^{exponent:g}", ratio, verdict))
    worst = max(small_term_db.values())
    best = min(small_term_db.values())
    claim = float(paper["small_terms_db"])
    rows.append(ReportRow(
        "dropped terms below the kept ones at 1 kHz", f"about {claim:.0f} dB",
        ", ".join(f"{k} {-v:.1f} dB" for k, v in small_term_db.items()), "—",
        "agrees" if abs(-worst - claim) <= 6 and abs(-best - claim) <= 6 else
        "smaller margin than claimed" if -worst < claim else "larger margin than claimed"))
    n_p = int(paper["modes_below_1khz"])
    rows.append(ReportRow("natural frequencies below 1 kHz", f"{n_p}", f"{modes_below_1khz}",
                          "—", "agrees" if modes_below_1khz == n_p else "differs"))
    dev_p = float(paper["first_frequency_deviation_percent"])
    for name, dev in deviations_percent.items():
        rows.append(ReportRow(f"1st frequency vs {name}", f"{dev_p:.0f} %", f"{dev:+.3g} %",
                              "—", "agrees" if abs(abs(dev) - dev_p) <= 2 else "differs"))
    red = np.asarray(reductions_db, dtype=float)
    z = np.asarray(zetas, dtype=float)
    rows.append(ReportRow("peak reduction below 1 kHz", str(paper["damping"]),
                          f"{red.min():.0f}–{red.max():.0f} dB", "—",
                          "confirmed" if red.min() > 20 else "weak"))
    rows.append(ReportRow("closed-loop damping ratios below 1 kHz", str(paper["damping"]),
                          f"ζ = {z.min():.3g}–{z.max():.3g} (open loop {zeta_open:.1g})", "—",
                          "confirmed" if z.min() > 100 * zeta_open else "weak"))
    return rows


def format_report(rows: Sequence[ReportRow]) -> str:
    """The report as a fixed-width text table."""
    head = ReportRow("item", "paper", "ours", "ratio", "verdict")
    allrows = [head, *rows]
    widths = [max(len(getattr(r, k)) for r in allrows)
              for k in ("item", "paper", "ours", "ratio", "verdict")]

    def line(r: ReportRow) -> str:
        return "  ".join(getattr(r, k).ljust(w) for k, w in
                         zip(("item", "paper", "ours", "ratio", "verdict"), widths, strict=True)
                         ).rstrip()

    sep = "  ".join("-" * w for w in widths)
    return "\n".join([line(head), sep, *(line(r) for r in rows)])


def markdown_report(rows: Sequence[ReportRow]) -> str:
    """The report as a Markdown table (for the README)."""
    out = ["| item | paper | ours | ratio | verdict |", "|---|---|---|---|---|"]
    out += [f"| {r.item} | {r.paper} | {r.ours} | {r.ratio} | {r.verdict} |" for r in rows]
    return "\n".join(out)
