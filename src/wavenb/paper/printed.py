"""The numbers the paper prints, and its model of eqs. (37)–(38) built from them.

These are the only typed-in numbers of the reproduction; everything compared with them is
computed. Numbers are kept as the paper prints them (strings), because the printed precision
decides what "agrees" means (:func:`wavenb.paper.report.half_unit`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..control.powerlaw import FittedModel, PowerLaw

__all__ = ["PAPER_VALUES", "paper_model", "printed_law"]

PAPER_VALUES: dict[str, Any] = {
    "S11": ("1.0", 0.0), "S12": ("2.0", 0.0), "S21": ("1e-13", 3.0), "S22": ("-1.0", 0.0),
    "V1": ("5.0e-4", -1.5), "V2": ("-4.0e-17", 1.5),
    "G": ("1.0e-3", -1.5), "J1": ("0.4", 0.0), "J2": ("0.4", 0.0),
    "P": ("-2.3e3", 1.5),
    "small_terms_db": "40",
    "modes_below_1khz": "8",
    "first_frequency_deviation_percent": "16",
    "damping": "good damping improvement",
}
"""The numbers the paper prints: eqs. (37)–(39) as ``(coefficient as printed, exponent)``,
and the claims of section 4 as printed."""


def printed_law(name: str, paper: Mapping[str, Any] = PAPER_VALUES) -> PowerLaw:
    """One printed entry of eqs. (37)–(39) as a power law ``c s^α``.

    Parameters
    ----------
    name : str
        ``"S11"`` … ``"G"``, ``"J1"``, ``"J2"`` or ``"P"``.
    paper : mapping
        The printed values (:data:`PAPER_VALUES`).

    Returns
    -------
    PowerLaw

    Examples
    --------
    >>> printed_law("P")
    PowerLaw(coefficient=-2300.0, exponent=1.5)
    """
    if name not in paper or not isinstance(paper[name], tuple):
        raise ValueError(f"name must be a printed coefficient of eqs. (37)–(39), got {name!r}")
    text, exponent = paper[name]
    return PowerLaw(float(text), float(exponent))


def paper_model(j_coefficient: float | None = None,
                paper: Mapping[str, Any] = PAPER_VALUES) -> FittedModel:
    """The model of eqs. (37)–(38) with the paper's printed (rounded) coefficients.

    Parameters
    ----------
    j_coefficient : float, optional
        Replaces the printed ``J = [0.4, 0.4]`` (e.g. by 4, the value implied by
        ``J = [1 0](M_b S + M_a)`` for displacement-normalised waves).
    paper : mapping
        The printed values (:data:`PAPER_VALUES`).

    Returns
    -------
    FittedModel

    Examples
    --------
    >>> paper_model(4.0).J[0].coefficient
    4.0
    """
    def law(name: str, override: float | None = None) -> dict[str, float]:
        p = printed_law(name, paper)
        return {"coefficient": float(p.coefficient if override is None else override),
                "exponent": p.exponent}

    return FittedModel.from_json({
        "S": [[law("S11"), law("S12")], [law("S21"), law("S22")]],
        "V": [law("V1"), law("V2")],
        "J": [law("J1", j_coefficient), law("J2", j_coefficient)],
        "G": law("G")})
