"""Numeric beam element and support matrices (eqs. 2–4, 28–30), from :mod:`wavenb.symbolic`.

Every matrix here is a lambdified expression of the sympy derivation, cached on first use;
there is no hand-typed copy.  Functions take an array ``omega`` of any shape (rad/s) and
return arrays of shape ``(*omega.shape, 4, 4)``.

The state ordering is ``[y, θ, V, M]`` (see :mod:`wavenb.symbolic`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

from . import symbolic as sym
from ._validation import check_nonnegative, check_positive

__all__ = [
    "BeamParameters",
    "SupportParameters",
    "PAPER_BEAM",
    "PAPER_SUPPORT",
    "as_frequencies",
    "mass_matrix",
    "stiffness_matrix",
    "impedance",
    "frequency_parameter",
    "state_scaling",
    "dimensionless_transfer_matrix",
    "transfer_matrix",
    "transfer_matrix_laplace",
    "support_transfer_matrix",
    "lambdify_matrix",
]


@dataclass(frozen=True)
class BeamParameters:
    """Euler–Bernoulli beam element, validated on construction.

    Parameters
    ----------
    EI : float
        Bending rigidity in N m², positive.
    rhoA : float
        Mass per unit length in kg/m, positive.
    length : float
        Element length ``l`` in m, positive.
    eps : float
        Hysteretic loss factor ``ε`` (stiffness times ``1 + jε``), finite and non-negative.
    """

    EI: float = 2.0e6
    rhoA: float = 89.0
    length: float = 0.4
    eps: float = 1.0e-7

    def __post_init__(self) -> None:
        object.__setattr__(self, "EI", check_positive("EI", self.EI))
        object.__setattr__(self, "rhoA", check_positive("rhoA", self.rhoA))
        object.__setattr__(self, "length", check_positive("length", self.length))
        object.__setattr__(self, "eps", check_nonnegative("eps", self.eps))

    @property
    def complex_rigidity(self) -> complex:
        """``EI (1 + jε)``, the rigidity for ``ω > 0``."""
        return self.EI * (1.0 + 1j * self.eps)

    def wavenumber(self, omega: ArrayLike) -> NDArray[np.float64]:
        """Continuous Euler–Bernoulli wavenumber ``k = (ω² ρA / EI)^{1/4}`` (undamped)."""
        omega = np.asarray(omega, dtype=float)
        return np.sqrt(np.abs(omega)) * (self.rhoA / self.EI) ** 0.25


@dataclass(frozen=True)
class SupportParameters:
    """Elastic support: deflection spring ``k1`` (N/m) and rotational spring ``k2`` (N m/rad)."""

    k1: float = 1.0e5
    k2: float = 1.0e5

    def __post_init__(self) -> None:
        object.__setattr__(self, "k1", check_nonnegative("k1", self.k1))
        object.__setattr__(self, "k2", check_nonnegative("k2", self.k2))


PAPER_BEAM = BeamParameters()
"""The element of the paper's example (section 4): 0.4 m, EI = 2e6, ρA = 89, ε = 1e-7."""

PAPER_SUPPORT = SupportParameters()
"""The supports of the paper's example: k1 = k2 = 1e5."""


def as_frequencies(omega: ArrayLike, name: str = "omega", allow_zero: bool = False
                   ) -> NDArray[np.float64]:
    """Validate angular frequencies: a non-empty, finite, real array, positive (or ≥ 0).

    Raises
    ------
    ValueError
        Naming ``name`` and the rule that failed.
    """
    try:
        arr = np.asarray(omega, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be real numbers, got {omega!r}") from None
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    if allow_zero:
        if np.any(arr < 0):
            raise ValueError(f"{name} must be non-negative")
    elif np.any(arr <= 0):
        raise ValueError(
            f"{name} must be positive (the wave decomposition has no static limit; "
            "use the global finite-element model for ω = 0)")
    return arr


def lambdify_matrix(expr: sp.Matrix, args: tuple[sp.Symbol, ...]
                    ) -> Callable[..., NDArray[np.complex128]]:
    """Numeric, batched version of a sympy matrix (how every matrix of this module is built).

    Parameters
    ----------
    expr : sympy.Matrix
        ``n × m`` matrix expression in the symbols ``args``.
    args : tuple of sympy.Symbol
        The arguments, in call order.

    Returns
    -------
    callable
        ``f(*values)`` evaluating every entry (lambdified with common-subexpression
        elimination); the values broadcast against each other and the result has shape
        ``(*broadcast_shape, n, m)``, complex.
    """
    rows, cols = expr.shape
    funcs = [[sp.lambdify(args, expr[i, j], modules="numpy", cse=True) for j in range(cols)]
             for i in range(rows)]

    def evaluate(*values):
        shape = np.broadcast_shapes(*(np.shape(v) for v in values))
        out = np.empty(shape + (rows, cols), dtype=complex)
        for i in range(rows):
            for j in range(cols):
                out[..., i, j] = funcs[i][j](*values)
        return out

    return evaluate


@cache
def _numeric():
    s = sym
    return {
        "M": lambdify_matrix(s.mass_matrix(), (s.l, s.rhoA)),
        "K": lambdify_matrix(s.stiffness_matrix(), (s.l, s.EI, s.eps)),
        "T_hat": lambdify_matrix(s.dimensionless_transfer_matrix(), (s.mu,)),
        "F": lambdify_matrix(s.support_transfer_matrix(), (s.k1, s.k2)),
    }


def mass_matrix(beam: BeamParameters) -> NDArray[np.float64]:
    """Consistent mass matrix of one element, eq. (28), shape ``(4, 4)``."""
    return _numeric()["M"](beam.length, beam.rhoA).real


def stiffness_matrix(beam: BeamParameters, eps: float | None = None) -> NDArray[np.complex128]:
    """Hysteretic stiffness ``K (1 + jε)`` of one element, eq. (29), shape ``(4, 4)``."""
    eps = beam.eps if eps is None else check_nonnegative("eps", eps)
    return _numeric()["K"](beam.length, beam.EI, eps)


def impedance(omega: ArrayLike, beam: BeamParameters) -> NDArray[np.complex128]:
    """Impedance ``Z(ω) = −ω² M + K (1 + jε)`` of eq. (2), shape ``(..., 4, 4)``.

    ``ω ≥ 0``; ``ω = 0`` gives the static stiffness.
    """
    omega = as_frequencies(omega, allow_zero=True)
    return -(omega**2)[..., None, None] * mass_matrix(beam) + stiffness_matrix(beam)


def frequency_parameter(omega: ArrayLike, beam: BeamParameters) -> NDArray[np.complex128]:
    """``μ = ω² ρA l⁴ / (EI (1 + jε))``, the only frequency dependence of ``T̂``."""
    omega = np.asarray(omega)
    return omega**2 * beam.rhoA * beam.length**4 / beam.complex_rigidity


def state_scaling(beam: BeamParameters) -> NDArray[np.complex128]:
    """Diagonal of ``S``: ``[1, 1/l, EI'/l³, EI'/l²]`` with ``EI' = EI (1 + jε)``."""
    ei, length = beam.complex_rigidity, beam.length
    return np.array([1.0, 1.0 / length, ei / length**3, ei / length**2], dtype=complex)


def dimensionless_transfer_matrix(mu: ArrayLike) -> NDArray[np.complex128]:
    """``T̂(μ)`` of :func:`wavenb.symbolic.dimensionless_transfer_matrix`, shape ``(..., 4, 4)``.

    ``μ`` may be complex; this is what the analytic continuation to complex ``s`` uses.
    """
    return _numeric()["T_hat"](np.asarray(mu, dtype=complex))


def transfer_matrix(omega: ArrayLike, beam: BeamParameters) -> NDArray[np.complex128]:
    """Element transfer matrix ``T(ω)`` of eqs. (3)–(4), shape ``(..., 4, 4)``.

    ``[y, θ, V, M]_{i+1} = T [y, θ, V, M]_i``.  Evaluated as ``S T̂(μ) S⁻¹``.
    """
    omega = as_frequencies(omega, allow_zero=True)
    scale = state_scaling(beam)
    t_hat = dimensionless_transfer_matrix(frequency_parameter(omega, beam))
    return scale[:, None] * t_hat / scale[None, :]


def transfer_matrix_laplace(s: ArrayLike, beam: BeamParameters) -> NDArray[np.complex128]:
    """Element transfer matrix at complex Laplace variable ``s`` (``ω = −js``).

    The loss factor enters as the constant factor ``1 + jε``; for an analytic continuation
    off the imaginary axis use ``eps = 0``.
    """
    s = np.asarray(s, dtype=complex)
    if s.size == 0 or not np.all(np.isfinite(s)):
        raise ValueError("s must be a non-empty array of finite numbers")
    omega = -1j * s
    scale = state_scaling(beam)
    t_hat = dimensionless_transfer_matrix(frequency_parameter(omega, beam))
    return scale[:, None] * t_hat / scale[None, :]


def support_transfer_matrix(support: SupportParameters) -> NDArray[np.float64]:
    """Transfer matrix ``F`` across an elastic support (eq. 30, ordering ``[y, θ, V, M]``)."""
    return _numeric()["F"](support.k1, support.k2).real
