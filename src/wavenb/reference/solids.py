"""Closed forms for solid bars and fluid-filled pipes, the references of the real-size FE cells.

Independent of the FE and of the wave code (numpy only): the Saint-Venant torsion constant of
a rectangle, and the low-frequency speed of the fluid wave in an elastic pipe (Korteweg's
water-hammer speed) in its thin-wall and thick-wall forms.  Notebook 15 and
``tests/test_skfem_cells.py`` compare :mod:`wavenb.model.skfem_cells` with them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["rectangle_torsion_constant", "KortewegSpeeds", "korteweg_speeds"]


def _positive(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return float(value)


def rectangle_torsion_constant(width: float, height: float, terms: int = 200) -> float:
    """Saint-Venant torsion constant ``J`` of a solid ``width × height`` rectangle.

    With ``a ≥ b`` the longer and the shorter side, the series of the warping solution
    (Timoshenko & Goodier),

    .. math:: J = \\frac{a b^3}{3}\\Bigl(1 - \\frac{192}{\\pi^5}\\frac{b}{a}
              \\sum_{n\\ \\mathrm{odd}} \\frac{\\tanh(n\\pi a/2b)}{n^5}\\Bigr),

    summed over the first ``terms`` odd ``n`` (the terms fall as ``n⁻⁵``: 200 leave about
    ``1e-12`` relative).  The torsional wave speed of a bar is ``√(G J / (ρ I_p))``.

    Parameters
    ----------
    width, height : float
        The sides (m), in either order.
    terms : int, optional
        Odd terms of the series (default 200).

    Returns
    -------
    float
        ``J`` (m⁴).

    Raises
    ------
    ValueError
        If a side is not a positive finite number or ``terms`` is not a positive integer.

    Examples
    --------
    A square has ``J ≈ 0.1406 a⁴``; a thin strip tends to ``a b³ / 3``:

    >>> from wavenb.reference.solids import rectangle_torsion_constant
    >>> print(f"{rectangle_torsion_constant(1.0, 1.0):.5f}")
    0.14058
    >>> print(f"{rectangle_torsion_constant(0.01, 1.0) / (1.0 * 0.01**3 / 3):.4f}")
    0.9937
    """
    a, b = _positive("width", width), _positive("height", height)
    if isinstance(terms, bool) or not isinstance(terms, (int, np.integer)) or terms < 1:
        raise ValueError(f"terms must be a positive integer, got {terms!r}")
    a, b = max(a, b), min(a, b)
    n = np.arange(1, 2 * int(terms), 2)
    series = np.sum(np.tanh(n * np.pi * a / (2 * b)) / n**5)
    return float(a * b**3 / 3 * (1 - 192 / np.pi**5 * (b / a) * series))


@dataclass(frozen=True)
class KortewegSpeeds:
    """Low-frequency speeds of the fluid wave in an elastic pipe (:func:`korteweg_speeds`).

    Parameters
    ----------
    fluid : float
        ``c_f = √(K_f/ρ_f)``, the fluid's own sound speed in a rigid pipe (m/s).
    thin_inner : float
        Thin wall with the inner radius, ``c_f / √(1 + 2 a K_f / (E e))`` (m/s).
    thin_mean : float
        Thin wall with the mean radius ``(a + b)/2`` (m/s).
    thick : float
        Thick wall, free ends (Lamé), ``c_f / √(1 + (2 K_f / E)((b² + a²)/(b² − a²) + ν))``
        (m/s).

    Examples
    --------
    >>> from wavenb.reference.solids import KortewegSpeeds
    >>> KortewegSpeeds(1449.0, 1208.0, 1204.0, 1201.0).thick
    1201.0
    """

    fluid: float
    thin_inner: float
    thin_mean: float
    thick: float


def korteweg_speeds(inner_radius: float, outer_radius: float, E: float, nu: float,
                    bulk_modulus: float, fluid_density: float) -> KortewegSpeeds:
    """The water-hammer (Korteweg) speed of a fluid-filled elastic pipe, in three forms.

    The wall's radial compliance under an internal pressure adds to the fluid's
    compressibility, ``1/c² = ρ_f (1/K_f + D)`` with ``D`` the relative change of the bore's
    area per unit pressure.  Thin wall (thickness ``e = b − a``): ``D = 2R/(E e)``, where the
    radius ``R`` is left open to ``O(e/a)`` (the inner and the mean radius are both in use).
    Thick wall, a tube with free ends (Lamé): ``D = (2/E)((b² + a²)/(b² − a²) + ν)``.  None
    contains the wall's inertia or its axial coupling, nor the fluid's radial inertia: they
    are the limits as ``ω → 0``.

    Parameters
    ----------
    inner_radius, outer_radius : float
        ``a`` and ``b`` (m), ``0 < a < b``.
    E, nu : float
        The wall's Young's modulus (Pa) and Poisson's ratio.
    bulk_modulus, fluid_density : float
        The fluid's ``K_f`` (Pa) and ``ρ_f`` (kg/m³).

    Returns
    -------
    KortewegSpeeds

    Raises
    ------
    ValueError
        If a quantity is not positive and finite, ``outer_radius`` is not larger than
        ``inner_radius``, or ``nu`` is not in (-1, 0.5).

    Examples
    --------
    Water in pywfe's steel pipe (``a = 0.2`` m, ``b = 0.21`` m, ``E = 192`` GPa):

    >>> from wavenb.reference.solids import korteweg_speeds
    >>> c = korteweg_speeds(0.2, 0.21, 19.2e10, 0.3, 2.1e9, 1000.0)
    >>> print(f"{c.fluid:.2f} {c.thin_inner:.2f} {c.thin_mean:.2f} {c.thick:.2f}")
    1449.14 1208.66 1204.09 1201.26
    """
    a, b = _positive("inner_radius", inner_radius), _positive("outer_radius", outer_radius)
    if b <= a:
        raise ValueError(f"outer_radius must exceed inner_radius, got {b!r} ≤ {a!r}")
    E = _positive("E", E)
    if isinstance(nu, bool) or not (isinstance(nu, (int, float, np.floating)) and -1 < nu < 0.5):
        raise ValueError(f"nu must be a number in (-1, 0.5), got {nu!r}")
    K_f = _positive("bulk_modulus", bulk_modulus)
    rho_f = _positive("fluid_density", fluid_density)
    c_f = math.sqrt(K_f / rho_f)
    e = b - a

    def speed(compliance: float) -> float:
        return c_f / math.sqrt(1 + K_f * compliance)

    return KortewegSpeeds(
        fluid=c_f,
        thin_inner=speed(2 * a / (E * e)),
        thin_mean=speed((a + b) / (E * e)),
        thick=speed(2 / E * ((b * b + a * a) / (b * b - a * a) + nu)),
    )
