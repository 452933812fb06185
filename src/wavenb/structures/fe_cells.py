"""The global FE model of a chain of general FE cells, every DOF kept (validation only).

Independent of the wave path: the ``N`` cells' full matrices (interior DOFs included) are
assembled over their shared faces, the junction ``support`` is added at faces ``1 … N−1``,
face ``N`` is clamped (its DOFs removed) and ``D(ω) q = F`` is solved, batched over
frequency.  Compare with :class:`wavenb.structures.cell_chain.FECellChain`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies
from .cell_chain import FECellChain
from .chain import Compensator

__all__ = ["fe_cell_chain_matrices", "fe_cell_chain_receptance"]


def fe_cell_chain_matrices(chain: FECellChain) -> tuple[NDArray, NDArray, NDArray]:
    """Assembled ``K``, ``M``, ``C`` of the chain, face ``N`` clamped (removed).

    Global DOFs: faces ``0 … N−1`` (``n`` each, face order), then the interior DOFs of
    cells ``1 … N`` in turn; DOF 0 is ``left[0]`` of face 0.

    Parameters
    ----------
    chain : FECellChain
        The structure.

    Returns
    -------
    K, M, C : ndarray
        Complex square matrices of size ``N n + N n_int`` (``C`` zero without damping).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb.structures.fe_cells import fe_cell_chain_matrices
    >>> cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(2), [0], [1])
    >>> K, M, C = fe_cell_chain_matrices(wn.FECellChain(cell, 3))
    >>> print(K.real.astype(int).tolist())
    [[1, -1, 0], [-1, 2, -1], [0, -1, 2]]
    """
    cell, N = chain.cell, chain.n_spans
    n, interior = cell.n, cell.interior
    n_int = interior.size
    size = (N + 1) * n + N * n_int
    K, M, C = (np.zeros((size, size), complex) for _ in range(3))
    base = (N + 1) * n
    for c in range(N):
        glob = np.empty(cell.K.shape[0], dtype=np.intp)
        glob[cell.left] = c * n + np.arange(n)
        glob[cell.right] = (c + 1) * n + np.arange(n)
        glob[interior] = base + c * n_int + np.arange(n_int)
        ix = np.ix_(glob, glob)
        K[ix] += cell.K
        M[ix] += cell.M
        if cell.C is not None:
            C[ix] += cell.C
    ks = cell.support_matrix()
    for face in range(1, N):
        sl = slice(face * n, (face + 1) * n)
        K[sl, sl] += ks
    keep = np.r_[np.arange(N * n), np.arange(base, size)]
    ix = np.ix_(keep, keep)
    return K[ix], M[ix], C[ix]


def fe_cell_chain_receptance(chain: FECellChain, omega: ArrayLike,
                             compensator: Compensator | None = None) -> NDArray[np.complex128]:
    """Receptance of DOF ``left[0]`` of face 0 from the global FE (every DOF kept).

    Parameters
    ----------
    chain : FECellChain
        The structure.
    omega : array_like
        Angular frequencies in rad/s, one-dimensional or scalar, ``ω ≥ 0``.
    compensator : Compensator, optional
        ``u = P(s) y + f`` on that DOF; ``None`` for the open loop.

    Returns
    -------
    ndarray
        Complex receptance, the shape of ``omega``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb.structures.fe_cells import fe_cell_chain_receptance
    >>> cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]) * 1e6, np.eye(2), [0], [1])
    >>> chain = wn.FECellChain(cell, 4)
    >>> omega = np.array([100.0, 300.0])
    >>> bool(np.allclose(fe_cell_chain_receptance(chain, omega), chain.receptance(omega),
    ...                  rtol=1e-9, atol=0))
    True
    """
    om = as_frequencies(omega, allow_zero=True)
    K, M, C = fe_cell_chain_matrices(chain)
    w = om[..., None, None]
    D = K - w**2 * M + 1j * w * C
    if compensator is not None:
        D = D.copy()
        D[..., 0, 0] -= np.asarray(compensator(1j * om), dtype=complex)
    rhs = np.zeros(D.shape[:-1], complex)
    rhs[..., 0] = 1.0
    return np.linalg.solve(D, rhs[..., None])[..., 0, 0]
