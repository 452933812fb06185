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
from .twoport import TwoPort, inv2, mm2

__all__ = [
    "support_in_waves",
    "SupportScattering",
    "support_scattering",
    "to_complex_waves",
    "support_propagating_coefficients",
    "propagating_band",
]


def support_in_waves(Y_tilde: ArrayLike, F: ArrayLike) -> NDArray[np.complex128]:
    """``R = Ỹ⁻¹ F Ỹ`` of eq. (32): ``[b̃⁺; ã⁺] = R [b̃⁻; ã⁻]`` across a support.

    Parameters
    ----------
    Y_tilde : array_like, shape (..., 2p, 2p)
        Real-Jordan eigenvector matrix ``Ỹ`` of the cells on both sides (eq. 13).
    F : array_like, shape (2p, 2p) or (..., 2p, 2p)
        State transfer matrix across the support (eq. 30,
        :func:`wavenb.model.support_transfer_matrix`).

    Returns
    -------
    ndarray, shape (..., 2p, 2p)
        ``R``, complex; not diagonal, so the support reflects and transmits.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> F = wn.support_transfer_matrix(wn.SupportParameters(k1=1.0e5, k2=1.0e5))
    >>> waves = wn.element_waves(2 * np.pi * np.array([10.0, 100.0, 1000.0]), beam)
    >>> R = wn.scattering.support_in_waves(waves.Y_tilde, F)
    >>> R.shape
    (3, 4, 4)
    >>> bool(np.allclose(np.linalg.det(R), 1.0, rtol=0, atol=1e-9))      # as det F = 1
    True
    >>> bool(np.allclose(wn.scattering.support_in_waves(waves.Y_tilde, np.eye(4)), np.eye(4),
    ...                  atol=1e-12))
    True
    """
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
    ``r_left`` reflects waves arriving from the left, ``r_right`` those from the right
    (the two-port convention of :mod:`wavenb.scattering.twoport`).  Returned by
    :func:`support_scattering`.

    Parameters
    ----------
    r_left : ndarray, shape (..., p, p)
        Reflection of waves arriving from the left, ``ã⁻`` per ``b̃⁻``.
    t_left_to_right : ndarray, shape (..., p, p)
        Transmission left to right, ``b̃⁺`` per ``b̃⁻``.
    r_right : ndarray, shape (..., p, p)
        Reflection of waves arriving from the right, ``b̃⁺`` per ``ã⁺``.
    t_right_to_left : ndarray, shape (..., p, p)
        Transmission right to left, ``ã⁻`` per ``ã⁺``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> F = wn.support_transfer_matrix(wn.SupportParameters(k1=1.0e5, k2=1.0e5))
    >>> waves = wn.element_waves(2 * np.pi * np.array([10.0, 100.0, 1000.0]), beam)
    >>> sc = wn.support_scattering(waves.Y_tilde, F)
    >>> sc.r_left.shape, sc.t_left_to_right.shape
    ((3, 2, 2), (3, 2, 2))
    """

    r_left: NDArray[np.complex128]
    t_left_to_right: NDArray[np.complex128]
    r_right: NDArray[np.complex128]
    t_right_to_left: NDArray[np.complex128]

    def reflection_seen_from_left(self, r_beyond: ArrayLike) -> NDArray[np.complex128]:
        """Reflection ``ã⁻ = R b̃⁻`` of the support backed by ``ã⁺ = r_beyond b̃⁺``.

        Redheffer star product: ``R = r_left + t_rl r_beyond (I − r_right r_beyond)⁻¹ t_lr``.

        Parameters
        ----------
        r_beyond : array_like, shape (..., p, p)
            Reflection of everything right of the support, seen just right of it.

        Returns
        -------
        ndarray, shape (..., p, p)
            Reflection ``R`` seen just left of the support.
        """
        r_b = np.asarray(r_beyond, dtype=complex)
        p = r_b.shape[-1]
        inner = np.linalg.solve(np.eye(p) - self.r_right @ r_b, self.t_left_to_right)
        return self.r_left + self.t_right_to_left @ r_b @ inner

    def transmitted(self, r_beyond: ArrayLike) -> NDArray[np.complex128]:
        """``b̃⁺ = X b̃⁻`` for the support backed by ``r_beyond``: ``X = (I − r_r r_b)⁻¹ t_lr``.

        Parameters
        ----------
        r_beyond : array_like, shape (..., p, p)
            Reflection of everything right of the support, seen just right of it.

        Returns
        -------
        ndarray, shape (..., p, p)
            Transmission ``X`` from the waves arriving from the left to those leaving right.
        """
        r_b = np.asarray(r_beyond, dtype=complex)
        p = r_b.shape[-1]
        return np.linalg.solve(np.eye(p) - self.r_right @ r_b, self.t_left_to_right)


def support_scattering(Y_tilde: ArrayLike, F: ArrayLike) -> SupportScattering:
    """Reflection and transmission matrices of one support from ``R`` (eq. 32).

    ``R`` maps the waves on the left to those on the right; rearranged so that the waves
    leaving the support are given by those arriving at it (the causal, two-port form).

    Parameters
    ----------
    Y_tilde : array_like, shape (..., 2p, 2p)
        Real-Jordan eigenvector matrix ``Ỹ`` of the cells on both sides (eq. 13).
    F : array_like, shape (2p, 2p) or (..., 2p, 2p)
        State transfer matrix across the support (eq. 30).

    Returns
    -------
    SupportScattering
        Reflections and transmissions from either side, each ``(..., p, p)``.

    Examples
    --------
    Backed by a clamped end, the support's reflection and transmission reproduce ``R``:
    with ``b̃⁺ = X b̃⁻``, ``ã⁺ = r_c b̃⁺`` and ``ã⁻ = R_l b̃⁻``, ``[b̃⁺; ã⁺] = R [b̃⁻; ã⁻]``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> F = wn.support_transfer_matrix(wn.SupportParameters(k1=1.0e5, k2=1.0e5))
    >>> waves = wn.element_waves(2 * np.pi * np.array([10.0, 100.0, 1000.0]), beam)
    >>> sc = wn.support_scattering(waves.Y_tilde, F)
    >>> r_c = wn.scattering.clamped_right_end(waves.Y_tilde)
    >>> b_minus = np.array([[1.0], [0.3]])
    >>> b_plus = sc.transmitted(r_c) @ b_minus
    >>> a_minus = sc.reflection_seen_from_left(r_c) @ b_minus
    >>> right = np.concatenate([b_plus, r_c @ b_plus], axis=-2)
    >>> left = np.concatenate([np.broadcast_to(b_minus, a_minus.shape), a_minus], axis=-2)
    >>> R = wn.scattering.support_in_waves(waves.Y_tilde, F)
    >>> bool(np.allclose(right, R @ left, rtol=1e-9, atol=1e-12))
    True
    """
    R = support_in_waves(Y_tilde, F)
    p = R.shape[-1] // 2
    r11, r12, r21, r22 = R[..., :p, :p], R[..., :p, p:], R[..., p:, :p], R[..., p:, p:]
    t_rl = np.linalg.inv(r22)
    r_left = -t_rl @ r21
    return SupportScattering(r_left=r_left, t_left_to_right=r11 + r12 @ r_left,
                             r_right=r12 @ t_rl, t_right_to_left=t_rl)


def _spring_two_port(y: NDArray[np.complex128], load: NDArray[np.complex128], k1: float,
                     k2: float) -> TwoPort:
    """The two-port of a spring support (eqs. 30, 32) from a stacked ``Ỹ``, ``p = 2``.

    :func:`support_scattering` for ``F = [[I, 0], [−K, I]]``, ``K = diag(k1, k2)``, entry by
    entry on ``(2, 2, nf)`` stacks (no ``4 × 4`` solve): with ``X = Ỹ⁻¹ [0; I]``,
    ``R = Ỹ⁻¹ F Ỹ = I − X K [M_b, M_a]``, and ``X`` from the blocks of eq. (16),
    ``X_a = L X_b``, ``X_b = (N_b + N_a L)⁻¹``, ``L = −M_a⁻¹ M_b`` (the clamped end's
    reflection, which the caller passes as ``load``).  The caller validates ``y``.

    Parameters
    ----------
    y : ndarray, shape (4, 4, nf)
        ``Ỹ`` stacked (:func:`wavenb.scattering.twoport.stack`).
    load : ndarray, shape (2, 2, nf)
        ``L = −M_a⁻¹ M_b``, stacked.
    k1, k2 : float
        The springs (N/m, N m/rad).

    Returns
    -------
    TwoPort
        ``(r_left, t_left_to_right, r_right, t_right_to_left)`` as ``(2, 2, nf)`` stacks.
    """
    m_b, m_a, n_b, n_a = y[:2, :2], y[:2, 2:], y[2:, :2], y[2:, 2:]
    x_b = inv2(n_b + mm2(n_a, load))
    x_a = mm2(load, x_b)
    # R = I − X K [M_b, M_a]: K scales the two rows of [M_b, M_a]
    kq_b = m_b * np.array([k1, k2])[:, None, None]
    kq_a = m_a * np.array([k1, k2])[:, None, None]
    r21 = -mm2(x_a, kq_b)
    r22 = -mm2(x_a, kq_a)
    r22[0, 0] += 1.0
    r22[1, 1] += 1.0
    r11 = -mm2(x_b, kq_b)
    r11[0, 0] += 1.0
    r11[1, 1] += 1.0
    r12 = -mm2(x_b, kq_a)
    t_rl = inv2(r22)
    r_left = -mm2(t_rl, r21)
    return TwoPort(r_left, r11 + mm2(r12, r_left), mm2(r12, t_rl), t_rl)


def to_complex_waves(M_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Move a ``(..., 2, 2)`` wave relation from the real-Jordan to the complex basis.

    ``b = Q̃ b̃`` (eq. 12), so a relation ``b̃_out = M̃ b̃_in`` becomes ``M = Q̃ M̃ Q̃⁻¹``; index
    0 is then the propagating wave (``λ1``), index 1 the evanescent one (``λ2``).

    Parameters
    ----------
    M_tilde : array_like, shape (..., 2, 2)
        A relation between real-Jordan amplitudes of one wave pair.

    Returns
    -------
    ndarray, shape (..., 2, 2)
        The same relation between the complex amplitudes.

    Examples
    --------
    ``Ẽ`` becomes ``E = diag(λ1, λ2)`` (eq. 10):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> waves = wn.element_waves(2 * np.pi * np.array([10.0, 100.0]), beam)
    >>> bool(np.allclose(wn.scattering.to_complex_waves(waves.E_tilde), waves.E, rtol=0,
    ...                  atol=1e-14))
    True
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

    Parameters
    ----------
    Y_tilde : array_like
        Real-Jordan eigenvector matrix ``Ỹ`` of the element on both sides (eq. 13), shape
        ``(..., 4, 4)`` (``p = 2``).
    F : array_like, shape (4, 4)
        State transfer matrix across the support (eq. 30).

    Returns
    -------
    r, t : ndarray, shape (...)
        Complex reflection and transmission coefficients of the propagating wave.

    Examples
    --------
    Without damping, and below the element's first stop band, the support conserves the
    propagating wave's power, ``|r|² + |t|² = 1``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> F = wn.support_transfer_matrix(wn.SupportParameters(k1=1.0e5, k2=1.0e5))
    >>> waves = wn.element_waves(2 * np.pi * np.array([10.0, 100.0, 1000.0]), beam)
    >>> r, t = wn.scattering.support_propagating_coefficients(waves.Y_tilde, F)
    >>> print(np.round(np.abs(r), 6), np.round(np.abs(t), 6))
    [0.029308 0.00461  0.001851] [0.99957  0.999989 0.999998]
    >>> bool(np.allclose(np.abs(r)**2 + np.abs(t)**2, 1.0, rtol=0, atol=1e-9))
    True
    """
    sc = support_scattering(Y_tilde, F)
    return to_complex_waves(sc.r_left)[..., 0, 0], to_complex_waves(sc.t_left_to_right)[..., 0, 0]


def propagating_band(omega: ArrayLike, beam: BeamParameters, tolerance: float = 1e-6
                     ) -> NDArray[np.bool_]:
    """``True`` where the undamped element carries a propagating wave (``|λ1| = 1``).

    Evaluated on the element with ``ε = 0``: outside this band (the element's stop bands,
    where ``λ1`` and ``λ2`` are both evanescent) a "propagating-wave" reflection or
    transmission coefficient has no meaning.

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω > 0``.
    beam : BeamParameters
        The element; its ``eps`` is replaced by 0.
    tolerance : float, optional
        ``||λ| − 1|`` below which an eigenvalue counts as unimodular (default 1e-6).

    Returns
    -------
    ndarray of bool
        The shape of ``omega``.

    Raises
    ------
    ValueError
        If ``omega`` is invalid.

    Examples
    --------
    1550 Hz lies inside the element's first stop band (:func:`wavenb.waves.stop_bands`):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> wn.scattering.propagating_band(2 * np.pi * np.array([100.0, 1550.0, 2000.0]), beam).tolist()
    [True, False, True]
    """
    omega = as_frequencies(omega)
    undamped = BeamParameters(beam.EI, beam.rhoA, beam.length, 0.0)
    lam = np.linalg.eigvals(transfer_matrix(omega, undamped))
    return np.any(np.abs(np.abs(lam) - 1.0) < tolerance, axis=-1)
