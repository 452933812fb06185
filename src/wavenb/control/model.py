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
