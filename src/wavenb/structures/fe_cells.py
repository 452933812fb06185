"""The global FE model of a chain of general FE cells, every DOF kept (validation only).

Independent of the wave path: the ``N`` cells' full matrices (interior DOFs included) are
assembled over their shared faces, the junction ``support`` is added at faces ``1 … N−1``,
face ``N`` is clamped (its DOFs removed) and ``D(ω) q = F`` is solved, batched over
frequency.  Compare with :class:`wavenb.structures.cell_chain.FECellChain`.

A double-precision LU of ``D`` loses about ``log10 cond(D)`` digits, ~1e-8 relative at the
lightly damped resonances of notebook 12's zigzag chain: more than the wave model is checked
to.  So by default (``refine=True``) the solution is refined with residuals ``b − D x``
computed in double-double arithmetic from the exact ``D`` of the double ``K, M, C, ω``
(:func:`refined_solve`): the result is then the exact solution for the double data, rounded
(checked against 30-digit mpmath in ``tests/test_fe_cell.py``).
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _doubledouble as _dd
from .._validation import as_frequencies
from ..model.assembly import assemble_cells
from .cell_chain import FECellChain
from .chain import Compensator

__all__ = ["fe_cell_chain_matrices", "fe_cell_chain_receptance", "fe_cell_chain_poles",
           "fe_cell_chain_return_difference", "fe_cell_chain_face_receptance", "refined_solve",
           "REFINED_TOLERANCE"]

REFINED_TOLERANCE = 1e-20
"""Largest last correction ``max |Δx| / max |x|`` at which :func:`refined_solve` counts as
converged (far below the rounding of ``x`` to double, so the rounded ``x`` is exact)."""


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

    def assemble(matrix: NDArray, junction: NDArray | None = None) -> NDArray:
        return assemble_cells(np.asarray(matrix, dtype=complex), N, cell.left, cell.right,
                              junction)

    C = np.zeros_like(cell.K, dtype=complex) if cell.C is None else cell.C
    return assemble(cell.K, cell.support_matrix()), assemble(cell.M), assemble(C)


def fe_cell_chain_receptance(chain: FECellChain, omega: ArrayLike,
                             compensator: Compensator | None = None, refine: bool = True
                             ) -> NDArray[np.complex128]:
    """Receptance of DOF ``left[0]`` of face 0 from the global FE (every DOF kept).

    Parameters
    ----------
    chain : FECellChain
        The structure.
    omega : array_like
        Angular frequencies in rad/s, one-dimensional or scalar, ``ω ≥ 0``.
    compensator : Compensator, optional
        ``u = P(s) y + f`` on that DOF; ``None`` for the open loop.
    refine : bool, optional
        Iterative refinement in double-double (:func:`refined_solve`, default): the exact
        solution for the double data, rounded.  ``False``: one double-precision LU solve.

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
    return _solve_face0(chain, omega, compensator, 1, refine)[..., 0, 0]


def _solve_face0(chain: FECellChain, omega: ArrayLike, compensator: Compensator | None,
                 n_loaded: int, refine: bool) -> NDArray[np.complex128]:
    """``x`` of ``(D − E P Eᵀ) x = E`` with ``E`` the first ``n_loaded`` global DOFs."""
    om = as_frequencies(omega, allow_zero=True)
    K, M, C = fe_cell_chain_matrices(chain)
    size = K.shape[0]
    extra = None
    if compensator is not None:
        p = np.asarray(compensator(1j * om), dtype=complex)
        extra = np.zeros(om.shape + (size, size), complex)
        if n_loaded == 1:
            extra[..., 0, 0] = -p
        else:
            extra[..., :n_loaded, :n_loaded] = -p
    rhs = np.eye(size, n_loaded, dtype=complex)
    if refine:
        x, correction = refined_solve(K, M, C, om, rhs, extra)
        bad = np.ravel(~(correction <= REFINED_TOLERANCE))      # NaN counts as bad
        if np.any(bad):
            f_hz = np.ravel(np.broadcast_to(om, correction.shape))[bad][0] / (2 * np.pi)
            warnings.warn(f"refinement of the global FE did not converge at {bad.sum()} "
                          f"frequencies (first f = {f_hz:.6g} Hz, last correction "
                          f"{np.ravel(correction)[bad][0]:.1e}): D is too ill-conditioned "
                          f"for a double LU there", RuntimeWarning, stacklevel=3)
        return x
    w = om[..., None, None]
    D = K - w**2 * M + 1j * w * C
    if extra is not None:
        D = D + extra
    return np.linalg.solve(D, np.broadcast_to(rhs, D.shape[:-1] + (n_loaded,)))


def refined_solve(K: ArrayLike, M: ArrayLike, C: ArrayLike, omega: ArrayLike, rhs: ArrayLike,
                  extra: ArrayLike | None = None
                  ) -> tuple[NDArray[np.complex128], NDArray[np.float64]]:
    """Solve ``(K − ω²M + jωC + X) x = b`` to the exact solution for the double data, rounded.

    Iterative refinement: the double LU solution is corrected with residuals ``b − D x``
    computed in double-double arithmetic (error-free products and sums, Dekker; the ``Dot2``
    of Ogita, Rump & Oishi) from the exact ``D`` of the double inputs, ``x`` carried as a
    double-double.  Each sweep divides the error by about ``1/(cond(D) u)``; the sweeps stop
    when every correction is below :data:`REFINED_TOLERANCE` ``· ‖x‖`` (at most 8).  Plain
    numpy (no ``long double``), batched over frequency: the loop is over the DOFs of the
    residual's dot products.

    Parameters
    ----------
    K, M, C : array_like, shape (m, m)
        Stiffness, mass and viscous damping, real or complex.
    omega : array_like
        Angular frequencies in rad/s, any shape ``(*F,)``.
    rhs : array_like, shape (m, c)
        Right-hand sides ``b``, the same at every frequency.
    extra : array_like, shape (*F, m, m), optional
        A matrix added to ``D`` at each frequency and taken as exact (a compensator's
        ``−E P Eᵀ``).

    Returns
    -------
    x : ndarray, shape (*F, m, c)
        The solution, rounded to double.
    correction : ndarray, shape (*F,)
        ``max |Δx| / max |x|`` of the last sweep (≤ :data:`REFINED_TOLERANCE` when
        converged).

    Examples
    --------
    ``K − ω²M`` at ``ω = 1`` is the 2 × 2 matrix ``[[1, −1], [−1, 2]]``, whose inverse's
    first column is ``[2, 1]``:

    >>> import numpy as np
    >>> from wavenb.structures.fe_cells import refined_solve
    >>> K = np.array([[2.0, -1.0], [-1.0, 3.0]])
    >>> x, corr = refined_solve(K, np.eye(2), np.zeros((2, 2)), np.array([1.0]),
    ...                         np.array([[1.0], [0.0]]))
    >>> print(x[0, :, 0].real.tolist(), bool(corr[0] <= 1e-20))
    [2.0, 1.0] True
    """
    om = np.asarray(omega, dtype=float)
    d = _dd.dynamic_stiffness(np.asarray(K), np.asarray(M), np.asarray(C), om)
    if extra is not None:
        d = _dd.add(d, np.asarray(extra, dtype=complex))
    b = np.broadcast_to(np.asarray(rhs, dtype=complex), om.shape + np.shape(rhs))
    x, correction = _dd.refined_solve(d, (b, np.zeros_like(b)), tol=REFINED_TOLERANCE)
    return x[0], correction


def _laplace_matrices(chain: FECellChain) -> tuple[NDArray, NDArray, NDArray]:
    K, M, C = fe_cell_chain_matrices(chain)
    if np.any(K.imag) or np.any(M.imag) or np.any(C.imag):
        raise ValueError("the Laplace-domain model needs real K, M, C (a complex K, a "
                         "hysteretic loss factor, is defined only on s = jω; use a viscous C)")
    return K.real, M.real, C.real


def fe_cell_chain_poles(chain: FECellChain) -> NDArray[np.complex128]:
    """Open-loop poles: roots of ``det(K + sC + s²M) = 0`` (face ``N`` clamped).

    Parameters
    ----------
    chain : FECellChain
        The structure, with real ``K``, ``M``, ``C``.

    Returns
    -------
    ndarray
        The ``2 n_dof`` eigenvalues ``s`` (first-order companion form), sorted by imaginary
        part.

    Raises
    ------
    ValueError
        If a matrix is complex (hysteretic damping has no Laplace-domain model).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb.structures.fe_cells import fe_cell_chain_poles
    >>> cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(2), [0], [1])
    >>> print(np.round(fe_cell_chain_poles(wn.FECellChain(cell, 1)).imag, 6).tolist())
    [-1.0, 1.0]
    """
    import scipy.linalg

    K, M, C = _laplace_matrices(chain)
    n = K.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -C]])
    B = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    lam = scipy.linalg.eigvals(A, B)
    return lam[np.argsort(lam.imag)]


def fe_cell_chain_return_difference(chain: FECellChain, compensator: Compensator):
    """``F(s) = det(I − P(s) H(s))`` of the loop ``u = P(s) q_0`` on all face-0 DOFs.

    ``H(s) = Eᵀ (K + sC + s²M)⁻¹ E`` with ``E`` the face-0 DOFs (the first ``n`` global
    DOFs); the closed loop's poles in the right half plane are the zeros of ``F`` there
    (the open loop is stable when ``C`` damps every mode), counted by
    :func:`wavenb.analysis.stability.nyquist_count`.

    Parameters
    ----------
    chain : FECellChain
        The structure, with real ``K``, ``M``, ``C``.
    compensator : Compensator
        ``P(s)`` returning ``(*s.shape, n, n)``.

    Returns
    -------
    callable
        ``F(s)`` for an array ``s``.

    Raises
    ------
    ValueError
        If a matrix is complex.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb.structures.fe_cells import fe_cell_chain_return_difference
    >>> cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(2), [0], [1])
    >>> F = fe_cell_chain_return_difference(wn.FECellChain(cell, 1),
    ...                                     wn.control.diagonal_fractional([-0.5], [1.0]))
    >>> print(np.round(F(np.array([2j])), 6).tolist())   # 1 + 0.5·2j/(1 − 4)
    [(1-0.333333j)]
    """
    import scipy.linalg

    K, M, C = _laplace_matrices(chain)
    n, size = chain.cell.n, K.shape[0]
    # State space x = [q; q̇]: H(s) = Eᵀ [I 0] (sB − A)⁻¹ [0; M⁻¹] E, evaluated in modal form
    # H(s) = Σ_k c_k b_kᵀ / (s − λ_k), so each s costs O(n_dof n²) instead of a dense solve.
    A = np.block([[np.zeros((size, size)), np.eye(size)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam, V = scipy.linalg.eig(A)
    B = np.zeros((2 * size, n))
    B[size:] = np.linalg.solve(M, np.eye(size)[:, :n])
    left = V[:n, :]                               # Eᵀ [I 0] V
    right = np.linalg.solve(V, B)                 # V⁻¹ B

    def F(s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        s = np.asarray(s, dtype=complex)
        H = (left * (1 / (s[..., None] - lam))[..., None, :]) @ right
        return np.linalg.det(np.eye(n) - np.asarray(compensator(s), dtype=complex) @ H)

    return F


def fe_cell_chain_face_receptance(chain: FECellChain, omega: ArrayLike,
                                  compensator: Compensator | None = None, refine: bool = True
                                  ) -> NDArray[np.complex128]:
    """The ``n × n`` receptance of face 0 from the global FE, open or closed loop.

    With a compensator ``u = P(s) q_0 + f`` on every face-0 DOF (``P`` returns
    ``(*s.shape, n, n)``), ``(D − E P Eᵀ) q = E f``.

    Parameters
    ----------
    chain : FECellChain
        The structure.
    omega : array_like
        Angular frequencies in rad/s, one-dimensional or scalar, ``ω ≥ 0``.
    compensator : Compensator, optional
        ``P(s)``; ``None`` for the open loop.
    refine : bool, optional
        Iterative refinement in double-double (default), as in
        :func:`fe_cell_chain_receptance`.

    Returns
    -------
    ndarray, shape (*omega.shape, n, n)
        ``q_0 = H f``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb.structures.fe_cells import fe_cell_chain_face_receptance
    >>> cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]) * 1e6, np.eye(2), [0], [1])
    >>> chain = wn.FECellChain(cell, 3)
    >>> omega = np.array([100.0, 300.0])
    >>> H = chain.waves(omega).face_receptance()
    >>> bool(np.allclose(fe_cell_chain_face_receptance(chain, omega), H, rtol=1e-9, atol=0))
    True
    """
    return _solve_face0(chain, omega, compensator, chain.cell.n, refine)[..., :chain.cell.n, :]
