"""Scattering at an elastic support in the real-Jordan wave basis (eq. 32).

``R = Ỹ⁻¹ F Ỹ`` maps the waves just left of a support to those just right of it; it is not
diagonal, so a support reflects and transmits.  :func:`wavenb.scattering.junction_two_port`
rearranges it into the reflections and transmissions seen from either side (the two-port
that :mod:`wavenb.scattering.twoport` cascades).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies
from ..conventions import Q_TILDE, Q_TILDE_INV
from ..model.element import transfer_matrix
from ..model.parameters import BeamParameters
from .twoport import junction_two_port, wave_transfer

__all__ = [
    "support_in_waves",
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
    return wave_transfer(Y_tilde, F, ("Y_tilde", "F"))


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
    ``(0, 0)`` entries of :func:`to_complex_waves` applied to ``r_l`` and ``t_lr`` of
    :func:`wavenb.scattering.junction_two_port`.  The support is symmetric, so waves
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
    port = junction_two_port(Y_tilde, F)
    return to_complex_waves(port.r_l)[..., 0, 0], to_complex_waves(port.t_lr)[..., 0, 0]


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
