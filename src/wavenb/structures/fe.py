"""The independent global finite-element model of a chain, every DOF kept (validation).

The ``N`` cells' full matrices (interior DOFs included) are assembled over their shared
faces, the junction support is added at faces ``1 … N−1``, face ``N`` is clamped (its DOFs
removed) and ``D(ω) q = F`` is solved as one linear system, batched over frequency: no
transfer matrix, wave, condensation or scattering relation is involved.  It is the reference
the wave model is checked against, and the wave model never imports it.  One code serves any
chain: an :class:`~wavenb.structures.FECellChain`, or a
:class:`~wavenb.structures.MultiSpanBeam` through its chain of beam cells.

A double-precision LU of ``D`` loses about ``log10 cond(D)`` digits, ~1e-8 relative at the
lightly damped resonances of the chains in the workbook: more than the wave model is checked
to.  So by default (``refine=True``) the solution is refined with residuals ``b − D x``
computed in double-double arithmetic from the exact ``D`` of the double ``K, M, C, ω``
(:func:`refined_solve`): the result is then the exact solution for the double data, rounded
(checked against 30-digit mpmath in ``tests/test_fe_cell.py``).

The beam's own assembled matrices with the loss factor kept apart (:func:`fe_matrices`,
:func:`fe_dynamic_stiffness`, for the state-space and stability models) are built from its
mesh element: ``n_spans``, ``support``, ``mesh_element`` and ``elements_per_span``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _doubledouble as _dd
from .._validation import as_frequencies, check_nonnegative_int
from ..model.assembly import assemble_cells
from ..model.global_fe import Meshed, fe_matrices
from .cell_chain import Compensator, FECellChain, _compensator_values

__all__ = ["fe_receptance", "natural_frequencies", "fe_chain_matrices", "fe_face_receptance",
           "fe_poles", "fe_return_difference", "refined_solve", "REFINED_TOLERANCE"]


def fe_receptance(structure: Meshed | FECellChain, omega: ArrayLike,
                  compensator: Compensator | None = None, node: int | Sequence[int] = 0,
                  sensor_node: int = 0, refine: bool = True) -> NDArray[np.complex128]:
    """Receptance of the global FE model with every DOF kept, for validation.

    The displacement of DOF 0 of face ``node`` (a beam: ``y`` at span node ``node``) per
    unit force on DOF 0 of face 0.  The feedback ``u = P y_sensor`` acts there too: ``−P(jω)``
    enters the dynamic stiffness in row 0, column ``y_sensor`` (off the diagonal when the
    sensor is not collocated).  The chain's cells are assembled over their shared faces
    (:func:`fe_chain_matrices`) and solved densely; ``refine=True`` (default) refines the
    solution with residuals in double-double (:func:`refined_solve`), so that it is the exact
    solution for the double data, rounded.

    Parameters
    ----------
    structure : MultiSpanBeam or FECellChain
        The structure (a :class:`MultiSpanBeam` is solved as its :attr:`~MultiSpanBeam.chain`).
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω ≥ 0``.
    compensator : Compensator, optional
        ``P(s)``, called with ``s = jω``, closing ``u = P y_sensor`` on face 0; ``None``
        (default) for the open loop.
    node : int or sequence of int, optional
        Face (span node) ``0 … N`` whose displacement is returned (default 0), or several
        faces, all from the one solve.
    sensor_node : int, optional
        Face ``0 … N`` of the feedback sensor (default 0, collocated).
    refine : bool, optional
        Iterative refinement in double-double (default); ``False``: one double LU.

    Returns
    -------
    ndarray
        Complex receptance in the units of the cell (m/N for the beam), the shape of
        ``omega`` (zero at the clamped face ``N``); for a sequence of ``k`` faces,
        ``omega.shape + (k,)``, face by face.

    Raises
    ------
    ValueError
        If ``node`` or ``sensor_node`` is not an integer in ``0 … N``, or ``omega`` is invalid.

    Examples
    --------
    At ``ω = 0`` the receptance is the static compliance, a column of ``K⁻¹``; by
    reciprocity ``y_3`` per unit force at node 0 equals ``y_0`` per unit force at node 3:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> structure = paper.beam()
    >>> h0 = wn.fe_receptance(structure, 0.0)
    >>> print(f"{h0.real:.6e} m/N")
    2.952849e-06 m/N
    >>> compliance = np.linalg.inv(wn.model.fe_dynamic_stiffness(structure, 0.0))
    >>> h3 = wn.fe_receptance(structure, 0.0, node=3)
    >>> bool(np.isclose(h3, compliance[6, 0], rtol=1e-12, atol=0))
    True
    >>> bool(np.isclose(compliance[6, 0], compliance[0, 6], rtol=1e-12, atol=0))
    True
    >>> bool(np.all(wn.fe_receptance(structure, 0.0, node=[0, 3]) == [h0, h3]))
    True
    >>> wn.fe_receptance(structure, 1.0, node=11)
    Traceback (most recent call last):
    ...
    ValueError: node 11 is outside the structure (0 … 10)
    """
    chain = _chain(structure)
    n, n_face = chain.n_spans, chain.cell.n
    several = np.ndim(node) > 0
    named = [(f"node[{i}]", k) for i, k in enumerate(node)] if several else [("node", node)]
    named.append(("sensor_node", sensor_node))
    checked = [check_nonnegative_int(name, k) for name, k in named]
    for (name, _), k in zip(named, checked, strict=True):
        if k > n:
            raise ValueError(f"{name} {k} is outside the structure (0 … {n})")
    *nodes, sensor_node = checked
    omega = as_frequencies(omega, allow_zero=True)
    if all(k == n for k in nodes):
        out = np.zeros(omega.shape + (len(nodes),), dtype=complex)
        return out if several else out[..., 0]
    K, M, C = fe_chain_matrices(chain)
    extra = None
    if compensator is not None and sensor_node < n:
        extra = np.zeros(omega.shape + K.shape, complex)
        extra[..., 0, n_face * sensor_node] = -_compensator_values(compensator, omega)
    rhs = np.eye(K.shape[0], 1, dtype=complex)
    x = _solve(K, M, C, omega, rhs, extra, refine)
    # the clamped face N has no DOF: its displacement is zero
    out = np.stack([x[..., n_face * k, 0] if k < n else np.zeros(omega.shape, complex)
                    for k in nodes], axis=-1)
    return out if several else out[..., 0]


def _chain(structure) -> FECellChain:
    """The chain a structure is solved as (a :class:`FECellChain` is its own)."""
    if isinstance(structure, FECellChain):
        return structure
    chain = getattr(structure, "chain", None)
    if not isinstance(chain, FECellChain):
        raise ValueError(f"structure must be an FECellChain or a MultiSpanBeam, got "
                         f"{type(structure).__name__}")
    return chain


def natural_frequencies(structure: Meshed, count: int | None = None) -> NDArray[np.float64]:
    """Undamped natural frequencies (Hz) of the global FE model, ascending.

    Generalised eigenproblem ``K φ = ω² M φ`` of the assembled model (``ε`` ignored).

    Parameters
    ----------
    structure : MultiSpanBeam
        The structure.
    count : int, optional
        Return only the lowest ``count`` (``count ≥ 1``); default all of them.

    Returns
    -------
    ndarray, shape (count,) or (2Nm,)
        Natural frequencies in Hz, ascending.

    Raises
    ------
    ValueError
        If ``count`` is not an integer in ``1 … 2Nm``.

    Examples
    --------
    The receptance peaks at the natural frequencies (here ``|y_0/f|`` at the first one
    against 1 % below it):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> structure = paper.beam()
    >>> f = wn.natural_frequencies(structure, count=3)
    >>> print([f"{x:.4f}" for x in f])
    ['10.1900', '35.5271', '93.9002']
    >>> h = wn.fe_receptance(structure, 2 * np.pi * np.array([f[0], 0.99 * f[0]]))
    >>> bool(abs(h[0]) > 1e3 * abs(h[1]))
    True
    """
    from scipy.linalg import eigh

    fe = fe_matrices(structure)
    if count is not None:
        count = check_nonnegative_int("count", count)
        if count < 1 or count > fe.n_dofs:
            raise ValueError(f"count must lie in 1 … {fe.n_dofs}, got {count}")
    w2 = eigh(0.5 * (fe.stiffness + fe.stiffness.T), 0.5 * (fe.mass + fe.mass.T),
              eigvals_only=True)
    f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    return f if count is None else f[:count]


REFINED_TOLERANCE = 1e-20
"""Largest last correction ``max |Δx| / max |x|`` at which :func:`refined_solve` counts as
converged (far below the rounding of ``x`` to double, so the rounded ``x`` is exact)."""


def fe_chain_matrices(chain: FECellChain) -> tuple[NDArray, NDArray, NDArray]:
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
    >>> from wavenb.structures.fe import fe_chain_matrices
    >>> cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(2), [0], [1])
    >>> K, M, C = fe_chain_matrices(wn.FECellChain(cell, 3))
    >>> print(K.real.astype(int).tolist())
    [[1, -1, 0], [-1, 2, -1], [0, -1, 2]]
    """
    cell, N = chain.cell, chain.n_spans

    def assemble(matrix: NDArray, junction: NDArray | None = None) -> NDArray:
        return assemble_cells(np.asarray(matrix, dtype=complex), N, cell.left, cell.right,
                              junction)

    C = np.zeros_like(cell.K, dtype=complex) if cell.C is None else cell.C
    return assemble(cell.K, cell.support_matrix()), assemble(cell.M), assemble(C)


def _solve(K: NDArray, M: NDArray, C: NDArray, om: NDArray, rhs: NDArray,
           extra: NDArray | None, refine: bool) -> NDArray[np.complex128]:
    """``x`` of ``(K − ω²M + jωC + X) x = b``: refined in double-double, or one double LU."""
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
    return np.linalg.solve(D, np.broadcast_to(rhs, D.shape[:-1] + rhs.shape[-1:]))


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
    >>> from wavenb.structures.fe import refined_solve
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
    K, M, C = fe_chain_matrices(chain)
    if np.any(K.imag) or np.any(M.imag) or np.any(C.imag):
        raise ValueError("the Laplace-domain model needs real K, M, C (a complex K, a "
                         "hysteretic loss factor, is defined only on s = jω; use a viscous C)")
    return K.real, M.real, C.real


def fe_poles(structure: FECellChain | Meshed) -> NDArray[np.complex128]:
    """Open-loop poles: roots of ``det(K + sC + s²M) = 0`` (face ``N`` clamped).

    Parameters
    ----------
    structure : FECellChain or MultiSpanBeam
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
    >>> from wavenb.structures.fe import fe_poles
    >>> cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(2), [0], [1])
    >>> print(np.round(fe_poles(wn.FECellChain(cell, 1)).imag, 6).tolist())
    [-1.0, 1.0]
    """
    import scipy.linalg

    K, M, C = _laplace_matrices(_chain(structure))
    n = K.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -C]])
    B = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    lam = scipy.linalg.eigvals(A, B)
    return lam[np.argsort(lam.imag)]


def fe_return_difference(structure: FECellChain | Meshed, compensator: Compensator):
    """``F(s) = det(I − P(s) H(s))`` of the loop ``u = P(s) q_0`` on all face-0 DOFs.

    ``H(s) = Eᵀ (K + sC + s²M)⁻¹ E`` with ``E`` the face-0 DOFs (the first ``n`` global
    DOFs); the closed loop's poles in the right half plane are the zeros of ``F`` there
    (the open loop is stable when ``C`` damps every mode), counted by
    :func:`wavenb.analysis.stability.nyquist_count`.

    Parameters
    ----------
    structure : FECellChain or MultiSpanBeam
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
    >>> from wavenb.structures.fe import fe_return_difference
    >>> cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(2), [0], [1])
    >>> F = fe_return_difference(wn.FECellChain(cell, 1),
    ...                                     wn.control.diagonal_fractional([-0.5], [1.0]))
    >>> print(np.round(F(np.array([2j])), 6).tolist())   # 1 + 0.5·2j/(1 − 4)
    [(1-0.333333j)]
    """
    import scipy.linalg

    chain = _chain(structure)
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


def fe_face_receptance(chain: FECellChain, omega: ArrayLike,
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
        :func:`fe_receptance`.

    Returns
    -------
    ndarray, shape (*omega.shape, n, n)
        ``q_0 = H f``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb.structures.fe import fe_face_receptance
    >>> cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]) * 1e6, np.eye(2), [0], [1])
    >>> chain = wn.FECellChain(cell, 3)
    >>> omega = np.array([100.0, 300.0])
    >>> H = chain.waves(omega).face_receptance()
    >>> bool(np.allclose(fe_face_receptance(chain, omega), H, rtol=1e-9, atol=0))
    True
    """
    om = as_frequencies(omega, allow_zero=True)
    K, M, C = fe_chain_matrices(chain)
    n = chain.cell.n
    extra = None
    if compensator is not None:
        extra = np.zeros(om.shape + K.shape, complex)
        extra[..., :n, :n] = -np.asarray(compensator(1j * om), dtype=complex)
    return _solve(K, M, C, om, np.eye(K.shape[0], n, dtype=complex), extra, refine)[..., :n, :]
