"""Scattering for ``n`` wave pairs: junctions, ends, and the star product on ``n × n`` blocks.

:mod:`wavenb.scattering.twoport` holds the beam's ``2 × 2`` two-ports, multiplied entry by
entry for speed.  Here the same algebra acts on batched ``(..., n, n)`` matrices
(``np.matmul``/``np.linalg.solve``), for cells with any number of DOFs per face:

- :func:`junction_two_port` — a junction whose state jumps by ``[q; f]⁺ = W [q; f]⁻``
  (a support ``f⁺ = f⁻ − K_s q``, eq. 30 for ``n`` DOFs), in the wave basis of the cells;
- :func:`cell_two_port` — one cell: no reflection, ``E`` both ways (eq. 14);
- :func:`star_general`, :func:`star_power_general` — the Redheffer star product and its
  repeated squaring, so a chain of ``N`` cells costs ``log N`` products;
- :func:`clamped_load` — the reflection ``ã = L b̃`` of a clamped right end.

The scattering and sensor relations at an actuated boundary (eqs. 16–22) for ``p``
actuators and ``q`` sensors are :func:`wavenb.force_boundary` and
:func:`wavenb.sensor_relation`, which are general in their shapes already.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_nonnegative_int
from .twoport import redheffer, repeat_product

__all__ = ["GeneralTwoPort", "cell_two_port", "junction_two_port", "star_general",
           "star_power_general", "clamped_load", "terminate_general"]


class GeneralTwoPort(NamedTuple):
    """``ã_L = r_l b̃_L + t_rl ã_R``, ``b̃_R = t_lr b̃_L + r_r ã_R`` on ``(..., n, n)`` arrays.

    Attributes
    ----------
    r_l : ndarray, shape (..., n, n)
        Reflection of waves arriving from the left.
    t_lr : ndarray, shape (..., n, n)
        Transmission left to right.
    r_r : ndarray, shape (..., n, n)
        Reflection of waves arriving from the right.
    t_rl : ndarray, shape (..., n, n)
        Transmission right to left.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> port = wn.scattering.cell_two_port(np.array([[0.5, 0.25j]]))
    >>> port.t_lr.shape
    (1, 2, 2)
    """

    r_l: NDArray[np.complex128]
    t_lr: NDArray[np.complex128]
    r_r: NDArray[np.complex128]
    t_rl: NDArray[np.complex128]


def cell_two_port(right_eigenvalues: ArrayLike) -> GeneralTwoPort:
    """One cell in its own wave basis: ``b̃_{i+1} = E b̃_i``, ``ã_i = E ã_{i+1}`` (eq. 14).

    Parameters
    ----------
    right_eigenvalues : array_like, shape (..., n)
        ``[λ1, …, λn]`` (right-going, ``|λ| ≤ 1``).

    Returns
    -------
    GeneralTwoPort
        ``r = 0``, ``t = diag(λ)`` both ways.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> print(wn.scattering.cell_two_port(np.array([0.5, 0.1])).t_rl.real.tolist())
    [[0.5, 0.0], [0.0, 0.1]]
    """
    lam = np.asarray(right_eigenvalues, dtype=complex)
    e = lam[..., :, None] * np.eye(lam.shape[-1])
    zero = np.zeros_like(e)
    return GeneralTwoPort(zero, e, zero, e)


def junction_two_port(Y: ArrayLike, jump: ArrayLike) -> GeneralTwoPort:
    """A junction ``[q; f]⁺ = W [q; f]⁻`` between two cells, in their wave basis.

    With ``[q; f] = Y [b; a]`` on both sides, the wave transfer is ``X = Y⁻¹ W Y``,
    ``[b; a]⁺ = X [b; a]⁻``, and its causal form is::

        r_l = −X_aa⁻¹ X_ab,  t_rl = X_aa⁻¹,  t_lr = X_bb − X_ba X_aa⁻¹ X_ab,  r_r = X_ba X_aa⁻¹.

    Parameters
    ----------
    Y : array_like, shape (..., 2n, 2n)
        Eigenvector matrix of the cells (any wave basis, e.g. ``Ỹ``).
    jump : array_like, shape (..., 2n, 2n)
        State transfer ``W`` across the junction; a support of stiffness ``K_s`` is
        ``[[I, 0], [−K_s, I]]`` (the springs take ``K_s q`` out of the internal force).

    Returns
    -------
    GeneralTwoPort
        The junction's reflections and transmissions.

    Examples
    --------
    A junction with no jump transmits everything and reflects nothing:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> Y = np.array([[1.0, 1.0], [-1j, 1j]])
    >>> port = wn.scattering.junction_two_port(Y, np.eye(2))
    >>> print(abs(port.r_l[0, 0]), port.t_lr[0, 0].real)
    0.0 1.0
    """
    Y = np.asarray(Y, dtype=complex)
    n = Y.shape[-1] // 2
    X = np.linalg.solve(Y, np.asarray(jump, dtype=complex) @ Y)
    x_bb, x_ba = X[..., :n, :n], X[..., :n, n:]
    x_ab, x_aa = X[..., n:, :n], X[..., n:, n:]
    t_rl = np.linalg.inv(x_aa)
    r_l = -t_rl @ x_ab
    return GeneralTwoPort(r_l, x_bb + x_ba @ r_l, x_ba @ t_rl, t_rl)


def star_general(left: GeneralTwoPort, right: GeneralTwoPort) -> GeneralTwoPort:
    """Redheffer star product ``left ⋆ right`` of ``(..., n, n)`` two-ports.

    The same formula as :func:`wavenb.star` (multiple reflections summed by
    ``(I − r_r^L r_l^R)⁻¹``), batched with ``np.linalg.solve``.

    Parameters
    ----------
    left : GeneralTwoPort
        The two-port on the left.
    right : GeneralTwoPort
        The two-port on the right.

    Returns
    -------
    GeneralTwoPort
        The combined two-port.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> e = wn.scattering.cell_two_port(np.array([0.5, 0.25, 0.1]))
    >>> print(np.diag(wn.scattering.star_general(e, e).t_lr).real.round(4).tolist())
    [0.25, 0.0625, 0.01]
    """
    def bounce(ra_r: NDArray, rb_l: NDArray):
        m = np.eye(ra_r.shape[-1]) - ra_r @ rb_l
        return lambda rhs: np.linalg.solve(m, rhs)

    return GeneralTwoPort(*redheffer(left, right, np.matmul, bounce))


def star_power_general(cell: GeneralTwoPort, n: int, first: GeneralTwoPort) -> GeneralTwoPort:
    """``first ⋆ cell^{⋆n}`` by repeated squaring (``O(log n)`` star products).

    Parameters
    ----------
    cell : GeneralTwoPort
        The repeating two-port.
    n : int
        Number of repetitions ``n ≥ 0``.
    first : GeneralTwoPort
        The two-port on the far left.

    Returns
    -------
    GeneralTwoPort
        ``first`` followed by ``n`` copies of ``cell``.

    Raises
    ------
    ValueError
        If ``n`` is not a non-negative integer.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> e = wn.scattering.cell_two_port(np.array([0.5]))
    >>> print(wn.scattering.star_power_general(e, 3, e).t_lr[0, 0].real)
    0.0625
    """
    return repeat_product(star_general, first, cell, check_nonnegative_int("n", n))


def clamped_load(Y: ArrayLike) -> NDArray[np.complex128]:
    """Reflection ``ã = L b̃`` at a clamped right end (``q = 0``): ``L = −M_a⁻¹ M_b``.

    Parameters
    ----------
    Y : array_like, shape (..., 2n, 2n)
        Eigenvector matrix of the last cell.

    Returns
    -------
    ndarray, shape (..., n, n)
        The clamped-end reflection.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> print(wn.scattering.clamped_load(np.array([[1.0, 1.0], [-1j, 1j]])).real.tolist())
    [[-1.0]]
    """
    Y = np.asarray(Y, dtype=complex)
    n = Y.shape[-1] // 2
    return -np.linalg.solve(Y[..., :n, n:], Y[..., :n, :n])


def terminate_general(chain: GeneralTwoPort, load: ArrayLike) -> NDArray[np.complex128]:
    """Reflection seen from the left of ``chain`` closed on the right by ``ã = load b̃``.

    ``R = r_l + t_rl load (I − r_r load)⁻¹ t_lr``.

    Parameters
    ----------
    chain : GeneralTwoPort
        The chain.
    load : array_like, shape (..., n, n)
        Reflection of the right termination.

    Returns
    -------
    ndarray, shape (..., n, n)
        ``ã_L = R b̃_L``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> e = wn.scattering.cell_two_port(np.array([0.5]))
    >>> print(wn.scattering.terminate_general(e, np.array([[-1.0]]))[0, 0].real)
    -0.25
    """
    r_l, t_lr, r_r, t_rl = chain
    load = np.asarray(load, dtype=complex)
    eye = np.eye(r_r.shape[-1])
    return r_l + t_rl @ load @ np.linalg.solve(eye - r_r @ load, t_lr)
