"""The workbook's binding conventions as code: the real-Jordan matrix, the state balance and
the power-flow sign.

This module depends on NumPy only.  Both the model (:mod:`wavenb.waves`) and the independent
reference (:mod:`wavenb.reference`) use it, so that the two agree on conventions without the
reference importing any part of the model.

- State ordering ``[y, θ, V, M]``: displacement, slope, shear force, bending moment; the
  internal force ``f_i`` of eq. (1) is the force that the material left of node ``i`` applies
  to the material right of it.
- Time dependence ``e^{jωt}``, ``s = jω``; fractional powers on the principal branch.
- Real-Jordan form: ``b = Q̃ b̃`` with ``Q̃ = [[1, j], [1, −j]]`` for each pair of waves
  (eqs. 11–12).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import check_int, check_real_array

__all__ = ["Q_TILDE", "Q_TILDE_INV", "real_jordan_matrix", "state_balance",
           "time_averaged_power"]

Q_TILDE: NDArray[np.complex128] = np.array([[1.0, 1.0j], [1.0, -1.0j]])
"""``Q̃`` of eq. (11): ``b = Q̃ b̃`` for each pair of waves."""

Q_TILDE_INV: NDArray[np.complex128] = 0.5 * np.array([[1.0, 1.0], [-1.0j, 1.0j]])
"""``Q̃⁻¹``, exact."""


def real_jordan_matrix(p: int) -> NDArray[np.complex128]:
    """``Q = diag(Q̃, Q̃, …)`` of eq. (12) for ``p`` wave pairs' amplitudes, shape ``(2p, 2p)``.

    Parameters
    ----------
    p : int
        Number of waves in each direction (even: the real-Jordan form pairs them).

    Returns
    -------
    ndarray, shape (2p, 2p)

    Examples
    --------
    >>> from wavenb.conventions import real_jordan_matrix
    >>> real_jordan_matrix(2)[:2, :2].tolist()
    [[(1+0j), 1j], [(1+0j), -1j]]
    """
    return np.kron(np.eye(check_int("p", p, minimum=1, even=True)), Q_TILDE)


def state_balance(k: ArrayLike, EI: complex) -> NDArray:
    """Diagonal ``[1, k, EI k³, EI k²]`` that balances the beam state ``[y, θ, V, M]``.

    With ``k`` the continuous wavenumber, the four components of a bending wave are of
    comparable size after division by this diagonal; the wave split is made in these
    coordinates.

    Parameters
    ----------
    k : array_like
        Wavenumber [1/m], any shape.
    EI : complex
        Bending rigidity [N m²].

    Returns
    -------
    ndarray, shape (*k.shape, 4)

    Examples
    --------
    >>> from wavenb.conventions import state_balance
    >>> state_balance(2.0, 1.0)
    array([1., 2., 8., 4.])
    """
    k = np.asarray(k)
    return np.stack([np.ones_like(k), k, EI * k**3, EI * k**2], axis=-1)


def time_averaged_power(omega: ArrayLike, state: ArrayLike, axis: int = -1) -> NDArray:
    """Time-averaged power flowing rightwards through a section, ``P = ½ Re(f · conj(jω q))``.

    ``f`` (the second half of the state) is the force the part left of the section applies to
    the part right of it (eq. 1) and ``jω q`` the section's velocity, so ``P > 0`` is power
    delivered to the right.  For the continuous beam the right-going propagating wave
    ``y = e^{−jkx}`` carries ``ω EI k³``; an evanescent wave alone carries none.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], broadcast against the leading axes of the result.
    state : array_like
        Shape ``(..., 2p)`` (``axis=-1``) or ``(..., 2p, m)`` (``m`` column states such as the
        eigenvector matrix ``Y``, ``axis=-2``).
    axis : int, optional
        Axis of ``state`` that holds ``[q, f]``.

    Returns
    -------
    ndarray
        Power [W], the shape of ``state`` without ``axis``.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.conventions import time_averaged_power
    >>> k, EI, omega = 2.0, 1.0, 3.0
    >>> wave = np.array([1, -1j * k, 1j * EI * k**3, EI * k**2])   # y = e^{-jkx}
    >>> float(time_averaged_power(omega, wave)) == omega * EI * k**3
    True
    """
    st = np.moveaxis(np.asarray(state, dtype=complex), axis, -1)
    n = st.shape[-1]
    if n % 2:
        raise ValueError(f"state must have an even length [q, f] along axis, got {n}")
    p = n // 2
    q, f = st[..., :p], st[..., p:]
    om = check_real_array("omega", omega)
    res_ndim = st.ndim - 1
    if om.ndim > res_ndim:
        raise ValueError("omega has more dimensions than the result")
    om = om.reshape(om.shape + (1,) * (res_ndim - om.ndim))
    return 0.5 * np.real(np.sum(f * np.conj(1j * q), axis=-1)) * om
