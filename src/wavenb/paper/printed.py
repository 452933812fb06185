"""The numbers the paper prints, and its model of eqs. (37)–(38) built from them.

These are the only typed-in numbers of the reproduction; everything compared with them is
computed.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..control.model import FittedModel

__all__ = ["PAPER_VALUES", "paper_model"]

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


def paper_model(j_coefficient: float | None = None,
                paper: Mapping[str, Any] = PAPER_VALUES) -> FittedModel:
    """The model of eqs. (37)–(38) with the paper's printed (rounded) coefficients.

    Every entry of ``b̃_0 = S̃_0 ã_0 + V_0 u`` and ``y = J ã_0 + G u`` is the printed
    ``coefficient · s^exponent`` of ``paper`` (by default :data:`PAPER_VALUES`), including the
    small terms ``S21`` and ``V2`` that section 4 later drops.

    Parameters
    ----------
    j_coefficient : float, optional
        Replaces the printed ``J = [0.4, 0.4]`` (e.g. by 4, the value implied by
        ``J = [1 0](M_b S + M_a)`` for displacement-normalised waves); ``None`` keeps 0.4.
    paper : mapping, optional
        The printed values, ``{name: (coefficient, exponent)}`` for ``"S11"`` … ``"J2"``
        (default :data:`PAPER_VALUES`).

    Returns
    -------
    wavenb.control.FittedModel
        The paper's model of eqs. (37)–(38).

    Examples
    --------
    >>> from wavenb import paper
    >>> model = paper.paper_model()
    >>> model.G, model.J[0].coefficient
    (PowerLaw(coefficient=0.001, exponent=-1.5), 0.4)
    >>> paper.paper_model(j_coefficient=4.0).J[1].coefficient
    4.0
    """
    def law(name: str, override: float | None = None) -> dict[str, float]:
        c, e = paper[name]
        return {"coefficient": float(c if override is None else override), "exponent": float(e)}

    return FittedModel.from_json({
        "S": [[law("S11"), law("S12")], [law("S21"), law("S22")]],
        "V": [law("V1"), law("V2")],
        "J": [law("J1", j_coefficient), law("J2", j_coefficient)],
        "G": law("G")})
