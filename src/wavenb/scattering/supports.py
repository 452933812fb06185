"""Scattering at an elastic support in the real-Jordan wave basis (eq. 32).

``R = Ỹ⁻¹ F Ỹ`` maps the waves just left of a support to those just right of it; it is not
diagonal, so a support reflects and transmits.  :func:`support_scattering` rearranges ``R``
into the reflection and transmission matrices seen from either side, the two-port form that
:mod:`wavenb.scattering.twoport` cascades.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies, check_finite_array
from ..conventions import Q_TILDE, Q_TILDE_INV
from ..model.element import transfer_matrix
from ..model.parameters import BeamParameters

__all__ = [
    "support_in_waves",
    "SupportScattering",
    "support_scattering",
    "to_complex_waves",
    "support_propagating_coefficients",
    "propagating_band",
]


def support_in_waves(Y_tilde: ArrayLike, F: ArrayLike) -> NDArray[np.complex128]:
    """``R = Ỹ⁻¹ F Ỹ`` of eq. (32): ``[b̃⁺; ã⁺] = R [b̃⁻; ã⁻]`` across a support."""
    y = check_finite_array("Y_tilde", Y_tilde).astype(complex)
    f = check_finite_array("F", F).astype(complex)
    if y.ndim < 2 or y.shape[-1] != y.shape[-2] or f.shape[-2:] != y.shape[-2:]:
        raise ValueError(f"Y_tilde and F must be square matrices of one size, got shapes "
                         f"{y.shape} and {f.shape}")
    return np.linalg.solve(y, f @ y)


@dataclass(frozen=True)
class SupportScattering:
    """Reflection and transmission of a support for waves arriving from either side.

    ``ã⁻ = r_left b̃⁻ + t_right_to_left ã⁺`` and ``b̃⁺ = t_left_to_right b̃⁻ + r_right ã⁺``:
    ``r_left`` reflects waves arriving from the left, ``r_right`` those from the right.
    """

    r_left: NDArray[np.complex128]
    t_left_to_right: NDArray[np.complex128]
    r_right: NDArray[np.complex128]
    t_right_to_left: NDArray[np.complex128]

    def reflection_seen_from_left(self, r_beyond: ArrayLike) -> NDArray[np.complex128]:
        """Reflection ``ã⁻ = R b̃⁻`` of the support backed by ``ã⁺ = r_beyond b̃⁺``.

        Redheffer star product: ``R = r_left + t_rl r_beyond (I − r_right r_beyond)⁻¹ t_lr``.
        """
        r_b = np.asarray(r_beyond, dtype=complex)
        p = r_b.shape[-1]
        inner = np.linalg.solve(np.eye(p) - self.r_right @ r_b, self.t_left_to_right)
        return self.r_left + self.t_right_to_left @ r_b @ inner

    def transmitted(self, r_beyond: ArrayLike) -> NDArray[np.complex128]:
        """``b̃⁺ = X b̃⁻`` for the support backed by ``r_beyond``: ``X = (I − r_r r_b)⁻¹ t_lr``."""
        r_b = np.asarray(r_beyond, dtype=complex)
        p = r_b.shape[-1]
        return np.linalg.solve(np.eye(p) - self.r_right @ r_b, self.t_left_to_right)


def support_scattering(Y_tilde: ArrayLike, F: ArrayLike) -> SupportScattering:
    """Reflection and transmission matrices of one support from ``R`` (eq. 32)."""
    R = support_in_waves(Y_tilde, F)
    p = R.shape[-1] // 2
    r11, r12, r21, r22 = R[..., :p, :p], R[..., :p, p:], R[..., p:, :p], R[..., p:, p:]
    t_rl = np.linalg.inv(r22)
    r_left = -t_rl @ r21
    return SupportScattering(r_left=r_left, t_left_to_right=r11 + r12 @ r_left,
                             r_right=r12 @ t_rl, t_right_to_left=t_rl)


def to_complex_waves(M_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Move a ``(..., 2, 2)`` wave relation from the real-Jordan to the complex basis.

    ``b = Q̃ b̃`` (eq. 12), so a relation ``b̃_out = M̃ b̃_in`` becomes ``M = Q̃ M̃ Q̃⁻¹``; index
    0 is then the propagating wave (``λ1``), index 1 the evanescent one (``λ2``).
    """
    return Q_TILDE @ np.asarray(M_tilde, dtype=complex) @ Q_TILDE_INV


def support_propagating_coefficients(Y_tilde: ArrayLike, F: ArrayLike
                                     ) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Reflection ``r`` and transmission ``t`` of the propagating wave at a support (eq. 32).

    A unit propagating wave ``b_1 = 1`` arriving from the left (no evanescent part) leaves
    the support as ``a_1 = r`` (reflected, propagating) and ``b_1⁺ = t`` (transmitted,
    propagating); the evanescent waves it also excites carry no power.  Both are the
    ``(0, 0)`` entries of :func:`to_complex_waves` applied to ``r_left`` and
    ``t_left_to_right`` of :func:`support_scattering`.  The support is symmetric, so waves
    arriving from the right see the same coefficients.

    Returns
    -------
    r, t : ndarray, shape (...)
    """
    sc = support_scattering(Y_tilde, F)
    return to_complex_waves(sc.r_left)[..., 0, 0], to_complex_waves(sc.t_left_to_right)[..., 0, 0]


def propagating_band(omega: ArrayLike, beam: BeamParameters, tolerance: float = 1e-6
                     ) -> NDArray[np.bool_]:
    """``True`` where the undamped element carries a propagating wave (``|λ1| = 1``).

    Evaluated on the element with ``ε = 0``: outside this band (the element's stop bands,
    where ``λ1`` and ``λ2`` are both evanescent) a "propagating-wave" reflection or
    transmission coefficient has no meaning.
    """
    omega = as_frequencies(omega)
    undamped = BeamParameters(beam.EI, beam.rhoA, beam.length, 0.0)
    lam = np.linalg.eigvals(transfer_matrix(omega, undamped))
    return np.any(np.abs(np.abs(lam) - 1.0) < tolerance, axis=-1)
