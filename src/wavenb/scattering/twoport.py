"""Wave two-ports and the Redheffer star product, on stacks of 2 × 2 matrices.

A two-port relates the waves on its two sides by reflections and transmissions::

    ã_L = r_l b̃_L + t_rl ã_R,        b̃_R = t_lr b̃_L + r_r ã_R,

the convention of :class:`wavenb.scattering.SupportScattering`.  Two two-ports in a row
combine by the star product :func:`star`; every entry stays bounded for passive parts, so
cascades of many cells do not overflow the way a product of transfer matrices does.

Stacks are held as ``(2, 2, nf)`` arrays (frequency last, contiguous) and multiplied entry by
entry: for such small matrices this is much faster than ``np.matmul`` on ``(nf, 2, 2)``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_nonnegative_int

T = TypeVar("T")

__all__ = ["TwoPort", "stack", "unstack", "mm2", "inv2", "one_minus", "redheffer", "star",
           "star_power", "repeat_product", "terminate"]


class TwoPort(NamedTuple):
    """Reflections and transmissions ``(r_l, t_lr, r_r, t_rl)`` as ``(2, 2, ...)`` stacks.

    ``ã_L = r_l b̃_L + t_rl ã_R`` and ``b̃_R = t_lr b̃_L + r_r ã_R``: a named tuple, so it
    unpacks in this order.

    Attributes
    ----------
    r_l : ndarray, shape (2, 2, ...)
        Reflection of waves arriving from the left.
    t_lr : ndarray, shape (2, 2, ...)
        Transmission left to right.
    r_r : ndarray, shape (2, 2, ...)
        Reflection of waves arriving from the right.
    t_rl : ndarray, shape (2, 2, ...)
        Transmission right to left.

    Examples
    --------
    One element as a two-port: no reflection, ``Ẽ`` both ways (eq. 14):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb.scattering.twoport import stack
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> E = stack(wn.element_waves(2 * np.pi * np.array([10.0, 100.0]), beam).E_tilde)
    >>> element = wn.TwoPort(np.zeros_like(E), E, np.zeros_like(E), E)
    >>> element.t_lr.shape
    (2, 2, 2)
    """

    r_l: NDArray[np.complex128]
    t_lr: NDArray[np.complex128]
    r_r: NDArray[np.complex128]
    t_rl: NDArray[np.complex128]


def stack(m: ArrayLike) -> NDArray[np.complex128]:
    """``(..., r, c)`` matrices as a contiguous ``(r, c, ...)`` stack.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.scattering.twoport import stack
    >>> stack(np.zeros((5, 2, 2))).shape
    (2, 2, 5)
    """
    return np.ascontiguousarray(np.moveaxis(np.asarray(m, dtype=complex), (-2, -1), (0, 1)))


def unstack(m: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """A ``(r, c, ...)`` stack back as ``(..., r, c)`` matrices (inverse of :func:`stack`)."""
    return np.moveaxis(m, (0, 1), (-2, -1))


def mm2(a: NDArray[np.complex128], b: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """``a @ b`` for ``(r, 2, ...)`` and ``(2, m, ...)`` stacks (inner dimension 2).

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.scattering.twoport import mm2, stack, unstack
    >>> a = np.array([[1, 2], [3, 4]])
    >>> np.allclose(unstack(mm2(stack(a[None]), stack(a[None])))[0], a @ a)
    True
    """
    batch = a.shape[2:] if a.shape[2:] == b.shape[2:] else np.broadcast_shapes(a.shape[2:],
                                                                               b.shape[2:])
    out = np.empty((a.shape[0], b.shape[1]) + batch, dtype=complex)
    for i in range(a.shape[0]):
        for k in range(b.shape[1]):
            np.multiply(a[i, 0], b[0, k], out=out[i, k])
            out[i, k] += a[i, 1] * b[1, k]
    return out


def inv2(a: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Inverse of a ``(2, 2, ...)`` stack by the adjugate.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.scattering.twoport import inv2, stack, unstack
    >>> a = np.array([[2.0, 1.0], [1.0, 3.0]])
    >>> np.allclose(unstack(inv2(stack(a[None])))[0], np.linalg.inv(a))
    True
    """
    out = np.empty_like(a)
    inv_det = 1.0 / (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0])
    np.multiply(a[1, 1], inv_det, out=out[0, 0])
    np.multiply(a[0, 0], inv_det, out=out[1, 1])
    np.multiply(a[0, 1], -inv_det, out=out[0, 1])
    np.multiply(a[1, 0], -inv_det, out=out[1, 0])
    return out


def one_minus(a: NDArray[np.complex128], b: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """``(I − a b)⁻¹`` for ``(2, 2, ...)`` stacks (the multiple-reflection factor)."""
    m = mm2(a, b)
    np.negative(m, out=m)
    m[0, 0] += 1.0
    m[1, 1] += 1.0
    return inv2(m)


def star(left: TwoPort, right: TwoPort) -> TwoPort:
    """Redheffer star product of two two-ports, ``left`` to the left of ``right``.

    The waves bouncing between the two are summed in closed form,
    ``(I − r_r^L r_l^R)⁻¹``; every entry stays bounded for passive two-ports.

    Parameters
    ----------
    left : TwoPort
        The two-port on the left, ``(2, 2, ...)`` stacks.
    right : TwoPort
        The two-port on the right, stacks broadcastable with ``left``'s.

    Returns
    -------
    TwoPort
        The combined two-port.

    Examples
    --------
    A two-port that only transmits (``r = 0``) composes by multiplying transmissions:

    >>> import numpy as np
    >>> from wavenb.scattering.twoport import TwoPort, star, stack
    >>> e = stack(np.diag([0.5, 0.25])[None])
    >>> zero = np.zeros_like(e)
    >>> chain = star(TwoPort(zero, e, zero, e), TwoPort(zero, e, zero, e))
    >>> np.diag(chain.t_lr[:, :, 0]).real.tolist()
    [0.25, 0.0625]
    """
    def bounce(ra_r: NDArray, rb_l: NDArray) -> Callable[[NDArray], NDArray]:
        factor = one_minus(ra_r, rb_l)
        return lambda rhs: mm2(factor, rhs)

    return TwoPort(*redheffer(left, right, mm2, bounce))


def redheffer(left: tuple, right: tuple, mul: Callable[[NDArray, NDArray], NDArray],
              bounce: Callable[[NDArray, NDArray], Callable[[NDArray], NDArray]]) -> tuple:
    """The Redheffer star product (eq. 15) for any layout of the four blocks.

    ``mul(a, b)`` is the matrix product of the layout and ``bounce(r_r^L, r_l^R)`` returns
    the map ``b ↦ (I − r_r^L r_l^R)⁻¹ b`` (the waves bouncing between the two, summed):
    :func:`star` on ``(2, 2, …)`` stacks and :func:`wavenb.scattering.general.star_general`
    on ``(…, n, n)`` arrays are this with their own ``mul`` and ``bounce``.

    Parameters
    ----------
    left, right : tuple of four arrays
        ``(r_l, t_lr, r_r, t_rl)`` of the two-ports, ``left`` to the left of ``right``.
    mul : callable
        Matrix product of two blocks.
    bounce : callable
        ``bounce(r_r^L, r_l^R)``: the multiple-reflection factor, as a map on blocks.

    Returns
    -------
    tuple of four arrays
        ``(r_l, t_lr, r_r, t_rl)`` of the combined two-port.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.scattering.twoport import redheffer
    >>> half = (np.zeros((1, 1)), np.full((1, 1), 0.5), np.zeros((1, 1)), np.full((1, 1), 0.5))
    >>> inv = lambda ra_r, rb_l: (lambda b: np.linalg.solve(np.eye(1) - ra_r @ rb_l, b))
    >>> [float(x[0, 0]) for x in redheffer(half, half, np.matmul, inv)]
    [0.0, 0.25, 0.0, 0.25]
    """
    ra_l, ta_lr, ra_r, ta_rl = left
    rb_l, tb_lr, rb_r, tb_rl = right
    # r_l = ra_l + ta_rl rb_l x, …, each temporary freed once used (fewer fresh pages per
    # call: the allocator hands big freed blocks back to the system)
    apply = bounce(ra_r, rb_l)
    x = apply(ta_lr)
    y = apply(mul(ra_r, tb_rl))
    del apply
    r_l = _plus(mul(ta_rl, mul(rb_l, x)), ra_l)
    t_lr = mul(tb_lr, x)
    del x
    r_r = _plus(mul(tb_lr, y), rb_r)
    back = _plus(mul(rb_l, y), tb_rl)
    del y
    return r_l, t_lr, r_r, mul(ta_rl, back)


def _plus(a: NDArray, b: NDArray) -> NDArray:
    """``a + b``, in place in the fresh product ``a`` where the shapes allow it."""
    if a.shape == np.broadcast_shapes(a.shape, np.shape(b)) and a.dtype == np.result_type(a, b):
        a += b
        return a
    return a + b


def star_power(cell: TwoPort, n: int, first: TwoPort) -> TwoPort:
    """``first ⋆ cell^{⋆n}`` by repeated squaring (cost ``log n`` star products).

    Parameters
    ----------
    cell : TwoPort
        The repeating two-port.
    n : int
        Number of repetitions ``n ≥ 0``.
    first : TwoPort
        The two-port on the far left of the chain.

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
    >>> from wavenb.scattering.twoport import TwoPort, star_power, stack
    >>> e = stack(np.diag([0.5, 0.5])[None]); zero = np.zeros_like(e)
    >>> through = TwoPort(zero, e, zero, e)
    >>> float(star_power(through, 3, through).t_lr[0, 0, 0].real)
    0.0625
    """
    return repeat_product(star, first, cell, check_nonnegative_int("n", n))


def repeat_product(product: Callable[[T, T], T], first, element: T, n: int,
                   apply: Callable | None = None):
    """``first ∘ element ∘ … ∘ element`` (``n`` copies) for an associative ``product``.

    Repeated squaring: ``O(log n)`` products, whatever ``product`` is (the Redheffer star
    product of eq. (15)'s chain, its n-wave form, or the condensation of two spans' dynamic
    stiffness).  The caller validates ``n``.

    With ``apply``, ``first`` is acted on instead: ``apply(element^k, first)`` for each
    power of two ``k`` in ``n`` (smallest first), so ``element^n`` itself is never formed;
    the powers of one element commute, so the order does not matter.  For the star product
    and :func:`terminate` this is the reflection of ``element^{⋆n}`` closed by ``first``,
    at one :func:`terminate` in place of each star product of a power into the result.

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


def terminate(chain: TwoPort, load: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Reflection seen from the left of ``chain`` closed on the right by ``ã = load b̃``.

    ``R = r_l + t_rl load (I − r_r load)⁻¹ t_lr``.
    """
    r_l, t_lr, r_r, t_rl = chain
    return r_l + mm2(t_rl, mm2(load, mm2(one_minus(r_r, load), t_lr)))
