"""Assembly of a chain of equal cells into global matrices (the one FE assembly).

Every global matrix of the workbook — the dynamic stiffness of the multispan beam, its mass
and stiffness for the state-space model, the mesh of a condensed cell, the global FE of a
chain of general FE cells — is built here, by :func:`assemble_cells`; :func:`assemble_chain`
is its form for the beam element.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["assemble_cells", "assemble_chain"]


def assemble_cells(matrix: NDArray, n_cells: int, left: ArrayLike, right: ArrayLike,
                   junction: ArrayLike | None = None, junction_stride: int = 1,
                   clamp_end: bool = True) -> NDArray:
    """Add a ``(..., d, d)`` cell matrix over a chain of ``n_cells`` cells sharing faces.

    Global DOFs: faces ``0 … N`` (``n = len(left)`` DOFs each, in the order of ``left`` and
    ``right``), then the interior DOFs of cells ``1 … N`` in turn (the cell DOFs in neither
    ``left`` nor ``right``, in increasing order).  Cell ``c`` joins faces ``c`` (its
    ``left``) and ``c + 1`` (its ``right``); the cells are added in order.  The ``n × n``
    ``junction`` (a support's stiffness) is added at faces ``junction_stride``,
    ``2·junction_stride``, … ``< N``, its non-zero entries only.  With ``clamp_end`` the DOFs
    of face ``N`` are removed.

    Parameters
    ----------
    matrix : ndarray, shape (..., d, d)
        The cell matrix (leading axes, e.g. frequency, are carried along).
    n_cells : int
        ``N ≥ 1``.
    left, right : array_like of int
        The cell DOFs of its left and right face, ``n`` each.
    junction : array_like, shape (n, n), optional
        Added at the interior faces (none by default).
    junction_stride : int, optional
        Every how many faces the junction sits (the elements per span of a meshed span).
    clamp_end : bool, optional
        Remove face ``N`` (default).

    Returns
    -------
    ndarray, shape (..., D, D)
        ``D = N n + N n_int``, or ``(N + 1) n + N n_int`` without the clamp.

    Examples
    --------
    Two springs of stiffness 1 in a row, free at face 0 and clamped at face 2:

    >>> import numpy as np
    >>> from wavenb.model.assembly import assemble_cells
    >>> spring = np.array([[1.0, -1.0], [-1.0, 1.0]])
    >>> assemble_cells(spring, 2, [0], [1]).tolist()
    [[1.0, -1.0], [-1.0, 2.0]]
    """
    left, right = np.asarray(left, dtype=np.intp), np.asarray(right, dtype=np.intp)
    n, d, count = left.size, matrix.shape[-1], int(n_cells)
    interior = np.setdiff1d(np.arange(d), np.r_[left, right])
    n_int = interior.size
    base = (count + 1) * n
    size = base + count * n_int
    glob = np.zeros(matrix.shape[:-2] + (size, size), dtype=matrix.dtype)
    contiguous = n_int == 0 and np.array_equal(np.r_[left, right], np.arange(2 * n))
    for c in range(count):
        if contiguous:  # the beam: the cell's DOFs are the consecutive faces c and c + 1
            glob[..., c * n: (c + 2) * n, c * n: (c + 2) * n] += matrix
            continue
        g = np.empty(d, dtype=np.intp)
        g[left] = c * n + np.arange(n)
        g[right] = (c + 1) * n + np.arange(n)
        g[interior] = base + c * n_int + np.arange(n_int)
        glob[(Ellipsis,) + np.ix_(g, g)] += matrix
    if junction is not None:
        junction = np.asarray(junction)
        rows, cols = np.nonzero(junction)
        for face in range(junction_stride, count, junction_stride):
            glob[..., face * n + rows, face * n + cols] += junction[rows, cols]
    if not clamp_end:
        return glob
    keep = np.r_[np.arange(count * n), np.arange(base, size)]
    return glob[(Ellipsis,) + np.ix_(keep, keep)] if n_int else glob[..., : count * n,
                                                                       : count * n]


def assemble_chain(element: NDArray, n_elements: int,
                   springs: tuple[float, float] | None = None, spring_stride: int = 1,
                   clamp_end: bool = True) -> NDArray:
    """Add a ``(..., 4, 4)`` beam element matrix over a chain of ``n_elements`` equal elements.

    :func:`assemble_cells` with the faces ``[y, θ]`` of the element.  Dofs
    ``[y_0, θ_0, …, y_n, θ_n]``.  ``springs = (k1, k2)`` are added at every
    ``spring_stride``-th interior node (``spring_stride``, ``2·spring_stride``, … ``< n``);
    with ``clamp_end`` the last node's dofs are removed (clamped).  Shape
    ``(..., 2n + 2, 2n + 2)``, or ``(..., 2n, 2n)`` when clamped.
    """
    junction = None if springs is None else np.diag(np.array(springs, dtype=float))
    return assemble_cells(element, n_elements, [0, 1], [2, 3], junction, spring_stride,
                          clamp_end)
