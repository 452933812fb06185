"""The fitted scattering model of eqs. (37)–(38): one class for every power-law plant.

:class:`FittedModel` holds ``b̃ = S̃ ã + V u``, ``y = J ã + G u`` with every entry a
:class:`~wavenb.control.PowerLaw` ``c s^α``.  It is read from and written to the ``"fit"``
entry of ``data/model.json``, fitted to frequency-response data, evaluated as matrices, and
reduced to the frequency-independent loop that ``P = g s^a`` makes of it
(:meth:`FittedModel.frequency_independent`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite
from .powerlaw import PowerLaw, fit_free_end_model

__all__ = ["FittedModel", "ConstantLoopModel", "DroppedTerm", "ENTRY_LAYOUT"]

ENTRY_LAYOUT: dict[str, tuple[str, tuple[int, ...]]] = {
    "S11": ("S", (0, 0)), "S12": ("S", (0, 1)), "S21": ("S", (1, 0)), "S22": ("S", (1, 1)),
    "V1": ("V", (0,)), "V2": ("V", (1,)), "J1": ("J", (0,)), "J2": ("J", (1,)), "G": ("G", ()),
}
"""Where each named entry sits in the model (block, index)."""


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

    Every entry is a :class:`~wavenb.control.PowerLaw` ``c s^α``.  Layout as in
    ``data/model.json`` (see the README): ``S`` 2×2, ``V`` 2, ``J`` 2, ``G`` scalar.
    :meth:`evaluate` gives the matrices of eqs. (21) and (23) with the shapes that
    :func:`~wavenb.control.closed_loop_map` takes.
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
        """Build from a ``{"S": [[…], […]], "V": […], "J": […], "G": …}`` mapping of
        ``{"coefficient", "exponent"}`` entries or :class:`PowerLaw` (the ``model.json`` layout,
        e.g. :func:`wavenb.reference.free_end_power_laws`)."""
        return cls.from_json(laws)

    @classmethod
    def from_entries(cls, laws: Mapping[str, PowerLaw],
                     nearest_half: Mapping[str, PowerLaw] | None = None) -> FittedModel:
        """Build from terms by entry name (``"S11"`` … ``"G"``, see :data:`ENTRY_LAYOUT`)."""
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
        squares, real part).  Shapes ``S (nf, 2, 2)``,
        ``V (nf, 2)``, ``J (nf, 2)``, ``G (nf,)``.
        """
        S, V, J = np.asarray(S), np.asarray(V), np.asarray(J)
        data = {"S11": S[:, 0, 0], "S12": S[:, 0, 1], "S21": S[:, 1, 0], "S22": S[:, 1, 1],
                "V1": V[:, 0], "V2": V[:, 1], "J1": J[:, 0], "J2": J[:, 1], "G": np.asarray(G)}
        return fit_free_end_model(omega, data, band_hz).model(rounded=True)

    def entries(self) -> dict[str, PowerLaw]:
        """The nine terms by entry name (``"S11"`` … ``"G"``)."""
        return {"S11": self.S[0][0], "S12": self.S[0][1], "S21": self.S[1][0],
                "S22": self.S[1][1], "V1": self.V[0], "V2": self.V[1], "J1": self.J[0],
                "J2": self.J[1], "G": self.G}

    def rounded(self) -> FittedModel:
        """The model with each entry's nearest-half refit (:attr:`nearest_half`) where present."""
        laws = {name: self.nearest_half.get(name, term) for name, term in self.entries().items()}
        return FittedModel.from_entries(laws)

    def without(self, zero: Mapping[str, bool]) -> FittedModel:
        """The model with the entries named ``True`` in ``zero`` set to ``0 s^0``.

        Section 4 drops the terms that vanish for a uniform continuous beam; the mask comes
        from the reference (``wavenb.reference.free_end_scattering``) in the paper layer.
        """
        laws = {name: PowerLaw(0.0, 0.0) if zero.get(name, False) else term
                for name, term in self.entries().items()}
        return FittedModel.from_entries(laws)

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
