"""Assembly of a chain of equal elements into global matrices (the one FE assembly).

Every global matrix of the workbook — the dynamic stiffness of the multispan beam, its mass
and stiffness for the state-space model, the mesh of a condensed cell — is built here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["assemble_chain"]


def assemble_chain(element: NDArray, n_elements: int,
                   springs: tuple[float, float] | None = None, spring_stride: int = 1,
                   clamp_end: bool = True) -> NDArray:
    """Add a ``(..., 4, 4)`` element matrix over a chain of ``n_elements`` equal elements.

    Dofs ``[y_0, θ_0, …, y_n, θ_n]``.  ``springs = (k1, k2)`` are added at every
    ``spring_stride``-th interior node (``spring_stride``, ``2·spring_stride``, … ``< n``);
    with ``clamp_end`` the last node's dofs are removed (clamped).  Shape
    ``(..., 2n + 2, 2n + 2)``, or ``(..., 2n, 2n)`` when clamped.
    """
    n = int(n_elements)
    glob = np.zeros(element.shape[:-2] + (2 * n + 2, 2 * n + 2), dtype=element.dtype)
    for e in range(n):
        glob[..., 2 * e: 2 * e + 4, 2 * e: 2 * e + 4] += element
    if springs is not None:
        values = np.array(springs, dtype=float)
        for node in range(spring_stride, n, spring_stride):
            idx = np.arange(2 * node, 2 * node + 2)
            glob[..., idx, idx] += values
    return glob[..., : 2 * n, : 2 * n] if clamp_end else glob
