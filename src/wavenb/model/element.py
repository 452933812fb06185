"""Numeric beam element and support matrices (eqs. 2–4, 28–30).

Every matrix here is evaluated by :mod:`wavenb.model._generated`, the closed-form code that
:mod:`wavenb.symbolic.codegen` prints from the sympy derivation; there is no hand-typed copy
and no sympy at run time.  Functions take an array ``omega`` of any shape (rad/s) and return
arrays of shape ``(*omega.shape, 4, 4)``.

The state ordering is ``[y, θ, V, M]`` (see :mod:`wavenb.conventions`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as _v
from . import _generated as gen
from .parameters import BeamParameters, SupportParameters

__all__ = [
    "mass_matrix",
    "stiffness_matrix",
    "impedance",
    "frequency_parameter",
    "state_scaling",
    "dimensionless_transfer_matrix",
    "transfer_matrix",
    "transfer_matrix_laplace",
    "support_transfer_matrix",
]


def mass_matrix(beam: BeamParameters) -> NDArray[np.float64]:
    """Consistent mass matrix of one element, eq. (28), shape ``(4, 4)``."""
    return gen.mass_matrix(beam.length, beam.rhoA)


def stiffness_matrix(beam: BeamParameters, eps: float | None = None) -> NDArray[np.complex128]:
    """Hysteretic stiffness ``K (1 + jε)`` of one element, eq. (29), shape ``(4, 4)``."""
    eps = beam.eps if eps is None else _v.check_nonnegative("eps", eps)
    return gen.stiffness_matrix(beam.length, beam.EI, eps)


def impedance(omega: ArrayLike, beam: BeamParameters) -> NDArray[np.complex128]:
    """Impedance ``Z(ω) = −ω² M + K (1 + jε)`` of eq. (2), shape ``(..., 4, 4)``.

    ``ω ≥ 0``; ``ω = 0`` gives the static stiffness.
    """
    omega = _v.as_frequencies(omega, allow_zero=True)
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
    return gen.dimensionless_transfer_matrix(np.asarray(mu, dtype=complex))


def transfer_matrix(omega: ArrayLike, beam: BeamParameters) -> NDArray[np.complex128]:
    """Element transfer matrix ``T(ω)`` of eqs. (3)–(4), shape ``(..., 4, 4)``.

    ``[y, θ, V, M]_{i+1} = T [y, θ, V, M]_i``.  Evaluated as ``S T̂(μ) S⁻¹``.
    """
    return _transfer_matrix(_v.as_frequencies(omega, allow_zero=True), beam)


def _transfer_matrix(omega: NDArray, beam: BeamParameters) -> NDArray[np.complex128]:
    """``S T̂(μ) S⁻¹`` at ``omega`` already validated by the caller (real, or complex ``−js``)."""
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
    return _transfer_matrix(-1j * s, beam)


def support_transfer_matrix(support: SupportParameters) -> NDArray[np.float64]:
    """Transfer matrix ``F`` across an elastic support (eq. 30, ordering ``[y, θ, V, M]``)."""
    return gen.support_transfer_matrix(support.k1, support.k2)
