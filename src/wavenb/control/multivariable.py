"""A ``p × p`` wave-based compensator ``P = diag(g_i s^{α_i})``, designed numerically (eqs. 23–27).

With ``p`` actuators ``f_0 = B u`` and ``q`` sensors ``y = C q_0`` at a boundary, the wave
relations (eqs. 16–22) are ``b̃ = S̃ ã + V u`` and ``y = J ã + G u``
(:meth:`wavenb.structures.FECellChainWaves.boundary`).  With ``u = P y`` the reflected waves
per incident wave are eq. (26), :func:`wavenb.closed_loop_map` (shape-generic), here with
``W1 = I`` and ``W2 = O``:

.. math:: D(jω) = S̃ + V P (I − G P)^{-1} J .

Criterion (stated once, used by :func:`design_diagonal_hinf`): over a frequency grid
``ω_1 … ω_K`` chosen by the user, minimise

.. math:: \\max_k \\bar σ\\big(W_{out} D(jω_k) W_{in}\\big)

with optional per-frequency weights (default ``I``); for a structure the natural choice is the
power normalisation of the propagating waves
(:meth:`wavenb.structures.FECellChainWaves.power_weights`), so that ``σ̄²`` is the largest
fraction of incident propagating power that is reflected as propagating power,
over ``g_i < 0`` and ``0 < α_i < 2`` (every channel then takes power out of the structure,
so with collocated sensors the loop is passive, see :func:`channel_power_sign`).  The grid
maximum is replaced during the search by a smooth upper bound (the ``L_r`` norm with a large
``r``, ``r = 32`` by default) and the true grid maximum of the optimum is reported.  A numeric
search, not a proof of optimality: the result is a local optimum from the given start.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite_array
from .compensators import Compensator
from .plant import _largest_singular_value, closed_loop_map

__all__ = ["diagonal_fractional", "DiagonalDesign", "design_diagonal_hinf",
           "reflection_norm", "channel_power_sign", "closed_loop_face_receptance"]


def diagonal_fractional(gains: ArrayLike, exponents: ArrayLike) -> Compensator:
    """``P(s) = diag(g_1 s^{α_1}, …, g_p s^{α_p})`` (principal branch), batched over ``s``.

    Parameters
    ----------
    gains : array_like, shape (p,)
        ``g_i``, finite.
    exponents : array_like, shape (p,)
        ``α_i``, finite.

    Returns
    -------
    Compensator
        ``P(s)`` returning ``(*s.shape, p, p)``.

    Raises
    ------
    ValueError
        If the arrays are not finite, not 1-D, or of different lengths.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> P = wn.control.diagonal_fractional([-2.0, -3.0], [1.5, 0.5])
    >>> print(np.round(np.diag(P(np.array([4j]))[0]), 6).tolist())
    [(11.313708-11.313708j), (-4.242641-4.242641j)]
    """
    g = np.asarray(check_finite_array("gains", gains), dtype=float)
    a = np.asarray(check_finite_array("exponents", exponents), dtype=float)
    if g.ndim != 1 or a.shape != g.shape or g.size == 0:
        raise ValueError(f"gains and exponents must be 1-D of equal length, got {g.shape} and "
                         f"{a.shape}")

    def P(s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        s = np.asarray(s, dtype=complex)
        return (g * s[..., None] ** a)[..., :, None] * np.eye(g.size)

    return P


def reflection_norm(S_tilde: ArrayLike, V: ArrayLike, J: ArrayLike, G: ArrayLike,
                    P: ArrayLike, W_out: ArrayLike | None = None,
                    W_in: ArrayLike | None = None) -> NDArray[np.float64]:
    """``σ̄(W_out D(jω) W_in)`` per frequency with ``D`` of eq. (26), ``W1 = I``, ``W2 = O``.

    Parameters
    ----------
    S_tilde, V, J, G : array_like
        ``(nf, n, n)``, ``(nf, n, p)``, ``(nf, q, n)``, ``(nf, q, p)``.
    P : array_like, shape (nf, p, q)
        Compensator response.
    W_out, W_in : array_like, shape (nf, n, n), optional
        Output and input weights (default the identity), e.g. the power normalisation of
        :meth:`wavenb.structures.FECellChainWaves.power_weights`.

    Returns
    -------
    ndarray, shape (nf,)
        Largest singular value of the (weighted) reflected-wave map.

    Examples
    --------
    With ``P = 0`` it is the open-loop reflection:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> S = np.array([[[0.5, 0.0], [0.0, -1.0]]]); V = np.ones((1, 2, 1))
    >>> J = np.ones((1, 1, 2)); G = np.ones((1, 1, 1))
    >>> print(wn.control.reflection_norm(S, V, J, G, np.zeros((1, 1, 1))).tolist())
    [1.0]
    """
    D = closed_loop_map(S_tilde, V, J, G, P)
    D = D[..., : D.shape[-1], :]       # the W1 rows (W2 = O adds zero rows)
    if W_out is not None:
        D = np.asarray(W_out, dtype=complex) @ D
    if W_in is not None:
        D = D @ np.asarray(W_in, dtype=complex)
    return _largest_singular_value(D)


def channel_power_sign(gains: ArrayLike, exponents: ArrayLike) -> NDArray[np.float64]:
    """Sign of the power each channel delivers, ``g_i sin(α_i π/2)`` (negative: absorbs).

    With ``u_i = g_i (jω)^{α_i} y_i`` and velocity ``jω y_i`` the time-averaged power into
    the structure is ``½ |y_i|² g_i ω^{α_i + 1} sin(α_i π/2)``.

    Parameters
    ----------
    gains, exponents : array_like, shape (p,)
        ``g_i`` and ``α_i``.

    Returns
    -------
    ndarray, shape (p,)
        ``g_i sin(α_i π/2)``; all negative means a passive (absorbing) compensator.

    Examples
    --------
    >>> import wavenb as wn
    >>> print(wn.control.channel_power_sign([-2.0], [1.5]).round(4).tolist())
    [-1.4142]
    """
    g = np.asarray(gains, dtype=float)
    a = np.asarray(exponents, dtype=float)
    return g * np.sin(a * np.pi / 2)


@dataclass(frozen=True)
class DiagonalDesign:
    """The result of :func:`design_diagonal_hinf`.

    Parameters
    ----------
    gains : ndarray, shape (p,)
        ``g_i`` (negative).
    exponents : ndarray, shape (p,)
        ``α_i`` in ``(0, 2)``.
    hinf : float
        ``max_k σ̄(D(jω_k))`` of the optimum on the grid.
    open_loop : float
        The same for ``P = 0``.
    evaluations : int
        Objective evaluations of the search.

    Attributes
    ----------
    compensator : Compensator
        ``P(s) = diag(g_i s^{α_i})``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> d = wn.control.DiagonalDesign(np.array([-1.0]), np.array([1.0]), 0.1, 1.0, 10)
    >>> d.compensator(np.array([2j])).shape
    (1, 1, 1)
    """

    gains: NDArray[np.float64]
    exponents: NDArray[np.float64]
    hinf: float
    open_loop: float
    evaluations: int

    @property
    def compensator(self) -> Compensator:
        """``P(s) = diag(g_i s^{α_i})``."""
        return diagonal_fractional(self.gains, self.exponents)


def design_diagonal_hinf(s: ArrayLike, S_tilde: ArrayLike, V: ArrayLike, J: ArrayLike,
                         G: ArrayLike, gains0: ArrayLike, exponents0: ArrayLike,
                         W_out: ArrayLike | None = None, W_in: ArrayLike | None = None,
                         order: float = 32.0, maxiter: int = 4000) -> DiagonalDesign:
    """Numeric H∞ design of ``P = diag(g_i s^{α_i})`` on a frequency grid (criterion above).

    The search (Nelder–Mead, ``scipy.optimize``) runs over ``log(−g_i)`` and
    ``α_i = 2/(1 + e^{−x_i})`` so that ``g_i < 0`` and ``0 < α_i < 2`` hold throughout;
    the objective is ``(mean_k σ̄_k^r)^{1/r}``, a smooth stand-in for ``max_k σ̄_k``.

    Parameters
    ----------
    s : array_like, shape (nf,)
        Laplace variable ``jω`` of the design grid.
    S_tilde, V, J, G : array_like
        The boundary's wave relations on the grid (eqs. 21–23), ``p`` actuators and ``q``
        sensors with ``p = q``.
    gains0 : array_like, shape (p,)
        Starting gains, negative.
    exponents0 : array_like, shape (p,)
        Starting exponents in ``(0, 2)``.
    W_out, W_in : array_like, shape (nf, n, n), optional
        Weights of the reflected-wave map, as in :func:`reflection_norm`.
    order : float, optional
        ``r`` of the smooth maximum (default 32).
    maxiter : int, optional
        Iteration limit of the search.

    Returns
    -------
    DiagonalDesign
        The optimum, its grid H∞ norm and the open-loop norm.

    Raises
    ------
    ValueError
        If a starting gain is not negative or an exponent not in ``(0, 2)``.

    Examples
    --------
    A scalar boundary that reflects 90 % of an incident wave, ``S̃ = 0.9``, with ``V = 1/s``,
    ``J = 1`` and ``G = 0``: ``D = 0.9 + g s^{α−1}`` vanishes for ``g = −0.9`` and ``α = 1``,
    and the search finds that compensator:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> s = 1j * np.geomspace(1.0, 10.0, 5)
    >>> one = np.ones((5, 1, 1))
    >>> d = wn.control.design_diagonal_hinf(s, 0.9 * one, one / s[:, None, None], one, 0 * one,
    ...                             [-0.1], [0.5])
    >>> print(np.round(d.gains, 4).tolist(), np.round(d.exponents, 4).tolist())
    [-0.9] [1.0]
    >>> print(f"{d.open_loop:.2f}", bool(d.hinf < 1e-6))
    0.90 True
    """
    from scipy.optimize import minimize

    s = np.atleast_1d(np.asarray(s, dtype=complex))
    S_tilde, V, J, G = (np.asarray(check_finite_array(n, a), dtype=complex)
                        for n, a in (("S_tilde", S_tilde), ("V", V), ("J", J), ("G", G)))
    g0 = np.asarray(check_finite_array("gains0", gains0), dtype=float)
    a0 = np.asarray(check_finite_array("exponents0", exponents0), dtype=float)
    if np.any(g0 >= 0):
        raise ValueError(f"gains0 must be negative (absorbing channels), got {g0.tolist()}")
    if np.any((a0 <= 0) | (a0 >= 2)):
        raise ValueError(f"exponents0 must lie in (0, 2), got {a0.tolist()}")
    p = g0.size

    def unpack(x):
        x = np.clip(x, -200.0, 200.0)       # |g| within e^±200, α within 2·(e^±200 …) of 0, 2
        return -np.exp(x[:p]), 2.0 / (1.0 + np.exp(-x[p:]))

    def norms(x):
        g, a = unpack(x)
        return reflection_norm(S_tilde, V, J, G, diagonal_fractional(g, a)(s), W_out, W_in)

    def objective(x):
        sig = norms(x)
        top = sig.max()
        if not (np.isfinite(top) and top > 0):
            return float(top) if np.isfinite(top) else np.inf
        return float(top * np.mean((sig / top) ** order) ** (1 / order))

    x0 = np.r_[np.log(-g0), np.log(a0 / (2 - a0))]
    res = minimize(objective, x0, method="Nelder-Mead",
                   options={"maxiter": maxiter, "xatol": 1e-6, "fatol": 1e-9})
    g, a = unpack(res.x)
    zero = np.zeros((s.size, V.shape[-1], J.shape[-2]))
    open_loop = float(reflection_norm(S_tilde, V, J, G, zero, W_out, W_in).max())
    return DiagonalDesign(g, a, float(norms(res.x).max()), open_loop, int(res.nfev))


def closed_loop_face_receptance(H: ArrayLike, P: ArrayLike) -> NDArray[np.complex128]:
    """``(I − H P)⁻¹ H``: the face receptance with ``u = P q + f`` on every face DOF.

    Parameters
    ----------
    H : array_like, shape (..., n, n)
        Open-loop face receptance (``q = H f``).
    P : array_like, shape (..., n, n)
        Compensator response (``u = P q``).

    Returns
    -------
    ndarray, shape (..., n, n)
        Closed-loop receptance ``q = H_cl f``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> h = wn.control.closed_loop_face_receptance(np.array([[2.0]]), np.array([[-1.0]]))
    >>> print(f"{h[0, 0].real:.6f}")
    0.666667
    """
    H = np.asarray(H, dtype=complex)
    P = np.asarray(P, dtype=complex)
    return np.linalg.solve(np.eye(H.shape[-1]) - H @ P, H)
