"""Typeset numbers and matrices in the notebooks: complex matrices as LaTeX, hand results
against library results.

The notebooks compute each step of the paper by hand at one frequency and display the
matrices; these helpers render them with a fixed number of significant digits, so that the
stored outputs are stable, and print how far a library result is from the hand result.
Nothing here needs sympy (symbolic results are typeset with ``sympy.latex`` in the
notebooks themselves); IPython is imported only when something is displayed.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from .._validation import check_positive_int

__all__ = ["latex_number", "latex_matrix", "show_matrix", "max_difference"]


def _latex_real(x: float, digits: int) -> str:
    if x == 0.0 or not math.isfinite(x):
        return "0" if x == 0.0 else str(x)
    text = f"{x:.{digits}g}"
    mant, _, exp = text.partition("e")
    if not exp:
        return mant
    return rf"{mant}\times 10^{{{int(exp)}}}"


def _shown_digits(x: float, digits: int, resolution: float) -> int:
    # Significant digits of x that lie at or above the decade of ``resolution`` (at least 1).
    if resolution <= 0.0 or x == 0.0 or not math.isfinite(x):
        return digits
    above = math.floor(math.log10(abs(x))) - math.floor(math.log10(resolution)) + 1
    return int(min(digits, max(1, above)))


def latex_number(z: complex, digits: int = 4, chop: float = 1e-12,
                 resolution: float = 0.0) -> str:
    """LaTeX of a real or complex number with ``digits`` significant digits.

    A real or imaginary part smaller than ``chop`` times the modulus is left out (round-off
    of an entry that is real or imaginary in exact arithmetic); the imaginary unit is ``j``.
    With a ``resolution`` (the size of the round-off in the number, for instance of an entry
    computed by cancellation in a row of much larger entries), each part keeps only the
    digits at or above the decade of ``resolution``, so that the digits shown are the same on
    any CPU.

    Parameters
    ----------
    z : complex
        The number.
    digits : int, optional
        Significant digits of each part.
    chop : float, optional
        Relative size below which a part is not shown.
    resolution : float, optional
        Absolute size of the round-off in each part; 0 (default) keeps ``digits``.

    Returns
    -------
    str
        LaTeX text, without math delimiters.

    Raises
    ------
    ValueError
        If ``digits`` is not a positive integer or ``resolution`` is negative.

    Examples
    --------
    >>> latex_number(1.5 - 2.0e-9j)
    '1.5 - 2\\\\times 10^{-9}\\\\,j'
    >>> latex_number(0.25 + 1e-20j)
    '0.25'
    >>> latex_number(266.9 - 2.6634e-5j, resolution=1.7e-6)
    '266.9 - 2.7\\\\times 10^{-5}\\\\,j'
    """
    z = complex(z)
    digits = check_positive_int("digits", digits)
    size = abs(z)
    re = z.real if abs(z.real) > chop * size else 0.0
    im = z.imag if abs(z.imag) > chop * size else 0.0
    if not resolution >= 0.0:
        raise ValueError(f"resolution must be a non-negative number, got {resolution!r}")
    re_text = _latex_real(re, _shown_digits(re, digits, resolution))
    if im == 0.0:
        return re_text
    im_text = _latex_real(abs(im), _shown_digits(im, digits, resolution))
    im_text = "j" if im_text == "1" else rf"{im_text}\,j"
    if re == 0.0:
        return im_text if im > 0 else "-" + im_text
    return f"{re_text} {'+' if im > 0 else '-'} {im_text}"


def latex_matrix(a: ArrayLike, digits: int = 4, chop: float = 1e-12,
                 atol: float | ArrayLike = 0.0, resolution: float | ArrayLike = 0.0) -> str:
    """LaTeX ``bmatrix`` of a vector or matrix, entries as in :func:`latex_number`.

    Parameters
    ----------
    a : array_like
        Scalar, vector (shown as a column) or 2-D array, real or complex.
    digits : int, optional
        Significant digits of each real and imaginary part.
    chop : float, optional
        Relative size (to the entry's modulus) below which a real or imaginary part is not
        shown.
    atol : float or array_like, optional
        Entries of modulus at most ``atol`` are shown as 0 (use it for entries that vanish in
        exact arithmetic, such as the off-diagonal entries of a diagonalised matrix); an array
        is broadcast against the matrix (e.g. one tolerance per row, for rows with units).
    resolution : float or array_like, optional
        Round-off size of the entries, broadcast like ``atol``: each part shows only its digits
        at or above it (:func:`latex_number`).

    Returns
    -------
    str
        LaTeX text, without math delimiters.

    Examples
    --------
    >>> latex_matrix([[1, 2j], [1e-30, -1]], atol=1e-20)
    '\\\\begin{bmatrix} 1 & 2\\\\,j \\\\\\\\ 0 & -1 \\\\end{bmatrix}'
    """
    m = np.asarray(a, dtype=complex)
    if m.ndim == 0:
        m = m.reshape(1, 1)
    elif m.ndim == 1:
        m = m[:, None]
    elif m.ndim != 2:
        raise ValueError(f"a must be a scalar, a vector or a matrix, got shape {m.shape}")
    tol = np.broadcast_to(np.asarray(atol, dtype=float), m.shape)
    res = np.broadcast_to(np.asarray(resolution, dtype=float), m.shape)
    rows = [" & ".join("0" if abs(z) <= t else latex_number(z, digits, chop, float(r))
                       for z, t, r in zip(row, trow, rrow, strict=True))
            for row, trow, rrow in zip(m, tol, res, strict=True)]
    return r"\begin{bmatrix} " + r" \\ ".join(rows) + r" \end{bmatrix}"


def show_matrix(lhs: str, a: ArrayLike, digits: int = 4, chop: float = 1e-12,
                atol: float | ArrayLike = 0.0, rhs: str = "",
                resolution: float | ArrayLike = 0.0) -> None:
    """Display ``lhs = [matrix] rhs`` as typeset maths in a notebook.

    Parameters
    ----------
    lhs : str
        LaTeX of the left-hand side, e.g. ``r"\\mathbf{T}"``.
    a : array_like
        The matrix, as for :func:`latex_matrix`.
    digits, chop, atol, resolution : optional
        As for :func:`latex_matrix`.
    rhs : str, optional
        LaTeX appended after the matrix (units, a remark).

    Examples
    --------
    >>> show_matrix(r"\\mathbf{I}", [[1, 0], [0, 1]])
    <IPython.core.display.Math object>
    """
    from IPython.display import Math, display

    display(Math(f"{lhs} = {latex_matrix(a, digits, chop, atol, resolution)}{rhs}"))


def max_difference(hand: ArrayLike, library: ArrayLike, relative: bool = True) -> float:
    """Largest entrywise difference between a hand result and a library result.

    Parameters
    ----------
    hand, library : array_like
        Arrays of the same shape.
    relative : bool, optional
        Divide by the largest modulus of ``hand`` (a scale-free measure for matrices whose
        entries carry units).

    Returns
    -------
    float
        ``max |hand − library|``, divided by ``max |hand|`` if ``relative``.

    Examples
    --------
    >>> max_difference([1.0, 4.0], [1.0, 3.0])
    0.25
    """
    h = np.asarray(hand, dtype=complex)
    lib = np.asarray(library, dtype=complex)
    if h.shape != lib.shape:
        raise ValueError(f"hand and library must have the same shape, got {h.shape} and "
                         f"{lib.shape}")
    diff = float(np.max(np.abs(h - lib))) if h.size else 0.0
    if relative:
        scale = float(np.max(np.abs(h))) if h.size else 0.0
        return diff / scale if scale > 0 else diff
    return diff

