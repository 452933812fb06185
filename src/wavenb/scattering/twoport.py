"""Wave two-ports and the Redheffer star product, for any number ``n`` of wave pairs.

A two-port relates the waves on its two sides by reflections and transmissions::

    ã_L = r_l b̃_L + t_rl ã_R,        b̃_R = t_lr b̃_L + r_r ã_R,

each block ``(..., n, n)``, batched over the leading (frequency) axes.  Two two-ports in a
row combine by the star product :func:`star`; every block stays bounded for passive parts,
so cascades of many cells do not overflow the way a product of transfer matrices does.

- :func:`cell_two_port` — one cell: no reflection, ``E`` both ways (eq. 14);
- :func:`junction_two_port` — a junction whose state jumps by ``[q; f]⁺ = W [q; f]⁻``
  (a support, eqs. 30 and 32 for ``n`` DOFs), in the wave basis of the cells;
- :func:`star`, :func:`star_power`, :func:`terminate` — the star product, its repeated
  squaring (a chain of ``N`` cells costs ``log N`` products) and the closing of a chain by
  the reflection of what lies beyond it (:func:`wavenb.scattering.clamped_right_end`, say).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite_array, check_nonnegative_int

T = TypeVar("T")

__all__ = ["TwoPort", "cell_two_port", "junction_two_port", "star", "star_power",
           "repeat_product", "terminate"]


class TwoPort(NamedTuple):
    """``ã_L = r_l b̃_L + t_rl ã_R``, ``b̃_R = t_lr b̃_L + r_r ã_R`` on ``(..., n, n)`` blocks.

    A named tuple, so it unpacks in this order.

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
    A support of the paper's beam backed by a clamped end: the waves it sends on and back
    satisfy the support's transfer relation ``[b̃⁺; ã⁺] = R [b̃⁻; ã⁻]`` (eq. 32):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> F = wn.support_transfer_matrix(wn.SupportParameters(k1=1.0e5, k2=1.0e5))
    >>> waves = wn.element_waves(2 * np.pi * np.array([10.0, 100.0, 1000.0]), beam)
    >>> port = wn.junction_two_port(waves.Y_tilde, F)
    >>> r_c = wn.scattering.clamped_right_end(waves.Y_tilde)
    >>> b_minus = np.array([[1.0], [0.3]])
    >>> b_plus = port.transmission(r_c) @ b_minus
    >>> a_minus = port.reflection(r_c) @ b_minus
    >>> right = np.concatenate([b_plus, r_c @ b_plus], axis=-2)
    >>> left = np.concatenate([np.broadcast_to(b_minus, a_minus.shape), a_minus], axis=-2)
    >>> R = wn.scattering.support_in_waves(waves.Y_tilde, F)
    >>> bool(np.allclose(right, R @ left, rtol=1e-9, atol=1e-12))
    True
    """

    r_l: NDArray[np.complex128]
    t_lr: NDArray[np.complex128]
    r_r: NDArray[np.complex128]
    t_rl: NDArray[np.complex128]

    def reflection(self, load: ArrayLike) -> NDArray[np.complex128]:
        """``ã_L = R b̃_L`` with the right side closed by ``ã_R = load b̃_R``
        (:func:`terminate`).

        Parameters
        ----------
        load : array_like, shape (..., n, n)
            Reflection of everything right of the two-port, seen just right of it.

        Returns
        -------
        ndarray, shape (..., n, n)
            ``R = r_l + t_rl load (I − r_r load)⁻¹ t_lr``.
        """
        return terminate(self, load)

    def transmission(self, load: ArrayLike) -> NDArray[np.complex128]:
        """``b̃_R = X b̃_L`` with the right side closed by ``load``:
        ``X = (I − r_r load)⁻¹ t_lr``.

        Parameters
        ----------
        load : array_like, shape (..., n, n)
            Reflection of everything right of the two-port, seen just right of it.

        Returns
        -------
        ndarray, shape (..., n, n)
            ``X``.
        """
        load = np.asarray(load, dtype=complex)
        return np.linalg.solve(np.eye(load.shape[-1]) - self.r_r @ load, self.t_lr)


def cell_two_port(right_eigenvalues: ArrayLike) -> TwoPort:
    """One cell in its own wave basis: ``b̃_{i+1} = E b̃_i``, ``ã_i = E ã_{i+1}`` (eq. 14).

    Parameters
    ----------
    right_eigenvalues : array_like, shape (..., n)
        ``[λ1, …, λn]`` (right-going, ``|λ| ≤ 1``).

    Returns
    -------
    TwoPort
        ``r = 0``, ``t = diag(λ)`` both ways.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> print(wn.cell_two_port(np.array([0.5, 0.1])).t_rl.real.tolist())
    [[0.5, 0.0], [0.0, 0.1]]
    """
    lam = np.asarray(right_eigenvalues, dtype=complex)
    e = lam[..., :, None] * np.eye(lam.shape[-1])
    zero = np.zeros_like(e)
    return TwoPort(zero, e, zero, e)


def junction_two_port(Y: ArrayLike, jump: ArrayLike) -> TwoPort:
    """A junction ``[q; f]⁺ = W [q; f]⁻`` between two cells, in their wave basis.

    With ``[q; f] = Y [b; a]`` on both sides, the wave transfer is ``X = Y⁻¹ W Y``
    (eq. 32 for a support: :func:`wavenb.scattering.support_in_waves`),
    ``[b; a]⁺ = X [b; a]⁻``, and its causal form is::

        r_l = −X_aa⁻¹ X_ab,  t_rl = X_aa⁻¹,  t_lr = X_bb − X_ba X_aa⁻¹ X_ab,  r_r = X_ba X_aa⁻¹.

    Parameters
    ----------
    Y : array_like, shape (..., 2n, 2n)
        Eigenvector matrix of the cells (any wave basis, e.g. ``Ỹ``).
    jump : array_like, shape (..., 2n, 2n)
        State transfer ``W`` across the junction; a support of stiffness ``K_s`` is
        ``[[I, 0], [−K_s, I]]`` (eq. 30: the springs take ``K_s q`` out of the internal
        force).

    Returns
    -------
    TwoPort
        The junction's reflections and transmissions.

    Examples
    --------
    A junction with no jump transmits everything and reflects nothing:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> Y = np.array([[1.0, 1.0], [-1j, 1j]])
    >>> port = wn.junction_two_port(Y, np.eye(2))
    >>> print(abs(port.r_l[0, 0]), port.t_lr[0, 0].real)
    0.0 1.0
    """
    X = wave_transfer(Y, jump)
    n = X.shape[-1] // 2
    x_bb, x_ba = X[..., :n, :n], X[..., :n, n:]
    x_ab, x_aa = X[..., n:, :n], X[..., n:, n:]
    t_rl = np.linalg.inv(x_aa)
    r_l = -t_rl @ x_ab
    return TwoPort(r_l, x_bb + x_ba @ r_l, x_ba @ t_rl, t_rl)


def wave_transfer(Y: ArrayLike, jump: ArrayLike, names: tuple[str, str] = ("Y", "jump")
                  ) -> NDArray[np.complex128]:
    """``X = Y⁻¹ W Y``, validated: both finite and square of one size (eq. 32's ``R``)."""
    y = check_finite_array(names[0], Y).astype(complex)
    w = check_finite_array(names[1], jump).astype(complex)
    if y.ndim < 2 or y.shape[-1] != y.shape[-2] or w.shape[-2:] != y.shape[-2:]:
        raise ValueError(f"{names[0]} and {names[1]} must be square matrices of one size, got "
                         f"shapes {y.shape} and {w.shape}")
    return np.linalg.solve(y, w @ y)


def star(left: TwoPort, right: TwoPort) -> TwoPort:
    """Redheffer star product ``left ⋆ right`` (eq. 15), ``left`` to the left of ``right``.

    The waves bouncing between the two are summed in closed form, ``(I − r_r^L r_l^R)⁻¹``;
    every block stays bounded for passive two-ports.

    Parameters
    ----------
    left : TwoPort
        The two-port on the left.
    right : TwoPort
        The two-port on the right, blocks broadcastable with ``left``'s.

    Returns
    -------
    TwoPort
        The combined two-port.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> e = wn.cell_two_port(np.array([0.5, 0.25, 0.1]))
    >>> print(np.diag(wn.star(e, e).t_lr).real.round(4).tolist())
    [0.25, 0.0625, 0.01]
    """
    ra_l, ta_lr, ra_r, ta_rl = left
    rb_l, tb_lr, rb_r, tb_rl = right
    bounce = np.eye(ra_r.shape[-1]) - _mul(ra_r, rb_l)
    x = _solve(bounce, ta_lr)
    y = _solve(bounce, _mul(ra_r, tb_rl))
    del bounce
    r_l = _plus(_mul(ta_rl, _mul(rb_l, x)), ra_l)
    t_lr = _mul(tb_lr, x)
    del x
    r_r = _plus(_mul(tb_lr, y), rb_r)
    back = _plus(_mul(rb_l, y), tb_rl)
    del y
    return TwoPort(r_l, t_lr, r_r, _mul(ta_rl, back))


# The 2 × 2 kernel: for two wave pairs (the beam) numpy's batched matmul and solve cost more
# per tiny matrix than the arithmetic (2.5× and 5× the entry-wise forms on 2000 frequencies);
# the entry-wise product and Cramer's inverse are the same algebra.  The bounce matrices
# I − r r' of passive two-ports are well conditioned, so the unpivoted inverse loses nothing.

def _mul(a: NDArray, b: NDArray) -> NDArray:
    """``a @ b``, entry by entry for ``2 × 2`` blocks."""
    if a.shape[-2:] != (2, 2) or b.shape[-2:] != (2, 2):
        return a @ b
    a00, a01, a10, a11 = a[..., 0, 0], a[..., 0, 1], a[..., 1, 0], a[..., 1, 1]
    b00, b01, b10, b11 = b[..., 0, 0], b[..., 0, 1], b[..., 1, 0], b[..., 1, 1]
    return _stacked(a00 * b00 + a01 * b10, a00 * b01 + a01 * b11,
                    a10 * b00 + a11 * b10, a10 * b01 + a11 * b11)


def _stacked(m00: NDArray, m01: NDArray, m10: NDArray, m11: NDArray) -> NDArray:
    """The ``(..., 2, 2)`` matrix of four entries, stored entry-major (each entry contiguous
    over the batch), so that the next entry-wise product reads contiguous memory."""
    m00, m01, m10, m11 = np.broadcast_arrays(m00, m01, m10, m11)
    out = np.empty((2, 2) + m00.shape, dtype=np.result_type(m00, m01, m10, m11))
    out[0, 0], out[0, 1], out[1, 0], out[1, 1] = m00, m01, m10, m11
    return np.moveaxis(out, (0, 1), (-2, -1))


def _solve(a: NDArray, b: NDArray) -> NDArray:
    """``a⁻¹ b``; Cramer's inverse for ``2 × 2`` blocks, LAPACK otherwise."""
    if a.shape[-2:] != (2, 2) or b.shape[-2:] != (2, 2):
        return np.linalg.solve(a, b)
    a00, a01, a10, a11 = a[..., 0, 0], a[..., 0, 1], a[..., 1, 0], a[..., 1, 1]
    det = a00 * a11 - a01 * a10
    return _mul(_stacked(a11 / det, -a01 / det, -a10 / det, a00 / det), b)


def _plus(a: NDArray, b: NDArray) -> NDArray:
    """``a + b``, in place in the fresh product ``a`` where the shapes allow it."""
    if a.shape == np.broadcast_shapes(a.shape, np.shape(b)) and a.dtype == np.result_type(a, b):
        a += b
        return a
    return a + b


def star_power(cell: TwoPort, n: int, first: TwoPort) -> TwoPort:
    """``first ⋆ cell^{⋆n}`` by repeated squaring (``O(log n)`` star products).

    Parameters
    ----------
    cell : TwoPort
        The repeating two-port.
    n : int
        Number of repetitions ``n ≥ 0``.
    first : TwoPort
        The two-port on the far left.

    Returns
    -------
    TwoPort
        ``first`` followed by ``n`` copies of ``cell``.

    Raises
    ------
    ValueError
        If ``n`` is not a non-negative integer.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> e = wn.cell_two_port(np.array([0.5]))
    >>> print(wn.star_power(e, 3, e).t_lr[0, 0].real)
    0.0625
    """
    return repeat_product(star, first, cell, check_nonnegative_int("n", n))


def repeat_product(product: Callable[[T, T], T], first, element: T, n: int,
                   apply: Callable | None = None):
    """``first ∘ element ∘ … ∘ element`` (``n`` copies) for an associative ``product``.

    Repeated squaring: ``O(log n)`` products, whatever ``product`` is (the star product of
    eq. (15)'s chain, or the condensation of two segments' face stiffnesses).  The caller
    validates ``n``.

    With ``apply``, ``first`` is acted on instead: ``apply(element^k, first)`` for each
    power of two ``k`` in ``n`` (smallest first), so ``element^n`` itself is never formed;
    the powers of one element commute, so the order does not matter.

    Parameters
    ----------
    product : callable
        ``product(a, b)``, associative.
    first : object
        The left-most factor (with ``apply``: what the powers act on).
    element : object
        The factor repeated ``n`` times after ``first``.
    n : int
        Number of copies of ``element``, ``n ≥ 0``.
    apply : callable, optional
        ``apply(power, acted)``, the action of a power of ``element`` on ``first``.

    Returns
    -------
    object
        ``first`` when ``n = 0``, else the product (or the acted-on ``first``).

    Examples
    --------
    >>> from wavenb.scattering.twoport import repeat_product
    >>> repeat_product(lambda a, b: a + b, "x", "ab", 3)
    'xababab'
    >>> repeat_product(lambda a, b: a * b, 1.5, 2, 5, apply=lambda p, x: p * x)
    48.0
    """
    result, k = first, n
    while k:
        if k & 1:
            result = product(result, element) if apply is None else apply(element, result)
        k >>= 1
        if k:
            element = product(element, element)
    return result


def terminate(chain: TwoPort, load: ArrayLike) -> NDArray[np.complex128]:
    """Reflection seen from the left of ``chain`` closed on the right by ``ã = load b̃``.

    ``R = r_l + t_rl load (I − r_r load)⁻¹ t_lr``.

    Parameters
    ----------
    chain : TwoPort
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
    >>> e = wn.cell_two_port(np.array([0.5]))
    >>> print(wn.scattering.terminate(e, np.array([[-1.0]]))[0, 0].real)
    -0.25
    """
    r_l, t_lr, r_r, t_rl = chain
    load = np.asarray(load, dtype=complex)
    eye = np.eye(r_r.shape[-1])
    return r_l + _mul(_mul(t_rl, load), _solve(eye - _mul(r_r, load), t_lr))
