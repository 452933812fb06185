"""Compensators ``u = P(s) y``: the fractional law of eq. (39), weights, and their responses.

A compensator is a :data:`Compensator`, a callable of the Laplace variable.
Where a frequency response is wanted, :func:`evaluate_compensator` also accepts constants,
matrices and per-frequency data.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite, check_finite_array

__all__ = ["Compensator", "CompensatorLike", "Weight", "fractional_compensator",
           "power_weight", "evaluate_compensator", "as_matrix_response"]

class Compensator(Protocol):
    """A compensator ``u = P(s) y``: a function of the Laplace variable (array in, array out).

    The one compensator type of the package: :func:`fractional_compensator` returns one, and
    every closed-loop function accepts one (any callable of that shape is one; the structures
    below control annotate with a ``Callable`` of their own, since they may not import control).

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.control import Compensator, fractional_compensator
    >>> P: Compensator = fractional_compensator(-2.0, 1.5)
    >>> s = 1j * np.array([4.0])
    >>> bool(np.allclose(P(s), -2.0 * s**1.5, rtol=1e-15, atol=0))
    True
    """

    def __call__(self, s: NDArray[np.complex128], /) -> NDArray[np.complex128]:
        """``P(s)`` at the Laplace variable ``s``, the shape of ``s``."""


CompensatorLike = Compensator | ArrayLike
"""A compensator or its frequency response: a callable of ``s``, a constant, a matrix, or
per-frequency data ``(n_freq,)`` / ``(n_freq, m, r)``."""

Weight = ArrayLike | Callable[[NDArray[np.complex128]], ArrayLike] | None
"""A weight of eq. (24): ``None`` (the default), a constant or matrix, or a callable of ``s``."""


def fractional_compensator(gain: float, exponent: float) -> Compensator:
    """The fractional compensator ``P(s) = g s^α`` with the principal branch (eq. 39, ``α = 3/2``).

    With the power-law model of eqs. (37)–(38) this ``P`` makes ``G P`` and ``V P`` constant, so
    the closed loop of eq. (26) does not depend on frequency.  The loop is ``u = P y``.

    Parameters
    ----------
    gain : float
        ``g`` [N/m · s^{−α}]; the paper's design is ``g = −2.3e3`` (eq. 39).
    exponent : float
        ``α``; the paper's is 3/2 (``paper.COMPENSATOR_EXPONENT``).  No default: the library
        takes no number from the paper's example.

    Returns
    -------
    Compensator
        A callable of the Laplace variable ``s`` (any shape) returning complex ``P(s)``.

    Raises
    ------
    ValueError
        If ``gain`` or ``exponent`` is not finite.

    Examples
    --------
    >>> from wavenb.control import fractional_compensator
    >>> P = fractional_compensator(-2.0e3, 1.5)
    >>> p = P(1j * 100.0)  # |P| = 2e3 · 100^1.5 = 2e6, phase −180° + 135° = −45°
    >>> print(f"{abs(p):.3e} {np.degrees(np.angle(p)):.1f}")
    2.000e+06 -45.0
    """
    gain = check_finite("gain", gain)
    check_finite("exponent", exponent)

    def P(s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        return gain * np.asarray(s, dtype=complex) ** exponent

    return P


def power_weight(w: float, exponent: float) -> Callable[[NDArray[np.complex128]], NDArray]:
    """A scalar weight ``W(s) = w s^exponent`` (e.g. ``W2 = w s^{−3/2}``), principal branch.

    The control-effort weight ``W2`` of eq. (24) in the form the analytic design of eq. (39)
    can handle: with ``P = g s^{3/2}``, ``W2 P`` is a constant.

    Parameters
    ----------
    w : float
        Coefficient ``w``.
    exponent : float
        Exponent of ``s``.

    Returns
    -------
    callable
        ``W(s)``, complex, the shape of ``s``.

    Raises
    ------
    ValueError
        If ``w`` or ``exponent`` is not finite.

    Examples
    --------
    >>> from wavenb.control import fractional_compensator, power_weight
    >>> W2 = power_weight(1.0e-3, -1.5)
    >>> P = fractional_compensator(-2.0e3, 1.5)
    >>> s = 1j * np.array([10.0, 1000.0])
    >>> np.allclose(W2(s) * P(s), -2.0, rtol=1e-12, atol=0)  # W2 P = −2 at every frequency
    True
    """
    w = check_finite("w", w)
    exponent = check_finite("exponent", exponent)

    def W(s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        return w * np.power(np.asarray(s, dtype=complex), exponent)

    return W


def as_matrix_response(name: str, value: Any, s: NDArray, rows: int | None, cols: int | None
                        ) -> NDArray[np.complex128]:
    """Evaluate a weight/compensator (callable of s, scalar, matrix or per-frequency array)."""
    if callable(value):
        value = value(s)
    arr = np.asarray(check_finite_array(name, value), dtype=complex)
    nf = s.shape[0]
    if arr.ndim == 0:
        arr = arr * np.ones((nf, 1, 1))
    elif arr.ndim == 1:
        if arr.shape[0] != nf:
            raise ValueError(f"{name}: a 1-D response must have one value per frequency "
                             f"({nf}), got {arr.shape[0]}")
        arr = arr[:, None, None]
    elif arr.ndim == 2:
        arr = np.broadcast_to(arr, (nf,) + arr.shape)
    elif arr.ndim != 3 or arr.shape[0] != nf:
        raise ValueError(f"{name} must be a scalar, a matrix, or (n_freq, r, c); got {arr.shape}")
    if rows is not None and arr.shape[1] != rows:
        if arr.shape[1:] == (1, 1) and cols is not None and rows == cols:
            arr = arr * np.eye(rows)
        else:
            raise ValueError(f"{name} must have {rows} rows, got shape {arr.shape[1:]}")
    if cols is not None and arr.shape[2] != cols:
        raise ValueError(f"{name} must have {cols} columns, got shape {arr.shape[1:]}")
    return arr


def evaluate_compensator(P: CompensatorLike, s: ArrayLike, inputs: int = 1, outputs: int = 1
                         ) -> NDArray[np.complex128]:
    """Frequency response ``P(s)``, shape ``(n_freq, inputs, outputs)`` (``u = P y``).

    One place turns every form of compensator into the batched matrices that the closed loop
    of eq. (26) (:func:`~wavenb.control.closed_loop_map`) takes.

    Parameters
    ----------
    P : CompensatorLike
        A callable of ``s`` (e.g. :func:`fractional_compensator`), a scalar or matrix gain, or
        frequency-response data (``(n_freq,)`` or ``(n_freq, m, r)``).
    s : array_like, shape (n_freq,)
        Laplace variable, e.g. ``1j * omega``.
    inputs : int
        ``m``, the number of actuator forces (rows of ``P``).
    outputs : int
        ``r``, the number of sensor signals (columns of ``P``).

    Returns
    -------
    ndarray, shape (n_freq, inputs, outputs)
        Complex response; a scalar is broadcast to every frequency (and to ``c I`` when
        ``inputs == outputs``).

    Raises
    ------
    ValueError
        If ``s`` is not one-dimensional or ``P`` has the wrong shape or non-finite values.

    Examples
    --------
    >>> from wavenb.control import evaluate_compensator, fractional_compensator
    >>> s = 1j * np.array([1.0, 4.0])
    >>> evaluate_compensator(fractional_compensator(1.0, 1.5), s).shape
    (2, 1, 1)
    >>> evaluate_compensator(-3.0, s)[:, 0, 0].tolist()
    [(-3+0j), (-3+0j)]
    """
    s = np.atleast_1d(np.asarray(s, dtype=complex))
    if s.ndim != 1:
        raise ValueError("s must be one-dimensional")
    return as_matrix_response("P", P, s, inputs, outputs)
