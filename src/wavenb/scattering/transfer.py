"""Chains of identical cells: the plain transfer-matrix product against the causal wave form.

A chain of ``n`` identical cells maps the state at its left end to the state at its right end
by ``Tⁿ`` (eq. 3 applied ``n`` times).  In wave coordinates ``Ỹ⁻¹ Tⁿ Ỹ = diag(Ẽⁿ, Ẽ⁻ⁿ)``
(eqs. 8, 10–13): the product carries the growing powers ``Ẽ⁻ⁿ`` of the left-going waves,
``|λ2|⁻ⁿ = e^{n k l}`` for the evanescent one, and in floating point it loses everything
smaller than ``u ‖Tⁿ‖`` (``u ≈ 1.1e-16``).  The causal transitional relation (eqs. 14–15)
expresses the waves leaving the chain by those entering it through ``Ẽⁿ`` only, whose entries
are bounded by 1.

This module holds the plain product and the helpers that compare the two forms:

- :func:`chain_product` — ``Tⁿ`` (batched);
- :func:`product_growth` — ``log10 |λ2|⁻ⁿ``, the growth carried by ``Tⁿ``;
- :func:`wave_transfer` — ``Ỹ⁻¹ M Ỹ`` of any state transfer matrix ``M``;
- :func:`transfer_to_scattering` — the causal (scattering) form of a wave transfer matrix;
- :func:`clamped_free_receptance_product` and :func:`clamped_free_receptance_waves` — a
  boundary-value problem on the chain (shear force at the free node 0, node ``n`` clamped)
  solved through ``Tⁿ`` and through eq. (15).

The state ordering is ``[y, θ, V, M]``; the paper's force ordering ``[m, f]`` would permute the
force rows (its ``[0 1]ᵀ`` of eq. 34 is our shear input ``[1 0]ᵀ``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_nonnegative_int
from ..waves import WaveDecomposition, transition
from .boundaries import SHEAR, blocks, clamped_right_end, force_boundary

__all__ = [
    "chain_product",
    "product_growth",
    "wave_transfer",
    "transfer_to_scattering",
    "clamped_free_receptance_product",
    "clamped_free_receptance_waves",
]


def chain_product(T: ArrayLike, n: int) -> NDArray[np.complex128]:
    """Plain product ``Tⁿ`` of ``n`` identical cells (eq. 3 repeated), shape ``(..., 2p, 2p)``.

    Computed by repeated squaring (``numpy.linalg.matrix_power``), batched over leading axes.

    Parameters
    ----------
    T : array_like, shape (..., 2p, 2p)
        Transfer matrix of one cell (eqs. 3–4).
    n : int
        Number of cells ``n ≥ 0``.

    Returns
    -------
    ndarray, shape (..., 2p, 2p)
        ``Tⁿ``, complex; may overflow for long chains (see :func:`product_growth`).

    Raises
    ------
    ValueError
        If ``n`` is not a non-negative integer.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> T = wn.transfer_matrix(omega, beam)
    >>> bool(np.allclose(wn.scattering.chain_product(T, 3), T @ T @ T, rtol=1e-12, atol=0))
    True
    """
    return np.linalg.matrix_power(np.asarray(T, dtype=complex), check_nonnegative_int("n", n))


def product_growth(waves: WaveDecomposition, n: int) -> NDArray[np.float64]:
    """``log10`` of the growth ``|λ2|⁻ⁿ = e^{n k_e l}`` that ``Tⁿ`` carries (eqs. 8, 15).

    In the wave basis ``Tⁿ`` is ``diag(Ẽⁿ, Ẽ⁻ⁿ)``; its largest entries grow like
    ``|λ2|⁻ⁿ`` and its 2-norm condition number like ``|λ2|⁻²ⁿ``.  Anything the product has to
    resolve below ``u |λ2|⁻ⁿ`` (``u ≈ 1.1e-16``) relative to its entries is lost.  Returned
    as a logarithm so that it stays finite where ``Tⁿ`` itself overflows.

    Parameters
    ----------
    waves : WaveDecomposition
        The waves of one cell (``lam2`` is used).
    n : int
        Number of cells ``n ≥ 0``.

    Returns
    -------
    ndarray
        ``−n log10 |λ2|`` (decades), the shape of the frequency axes of ``waves``.

    Raises
    ------
    ValueError
        If ``n`` is not a non-negative integer.

    Examples
    --------
    Ten elements at 1 kHz already carry eleven decades; two hundred carry over two hundred:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> print(np.round(wn.scattering.product_growth(waves, 10), 2),
    ...       np.round(wn.scattering.product_growth(waves, 200), 1))
    [ 1.12  3.56 11.05] [ 22.5  71.1 221. ]
    """
    return -check_nonnegative_int("n", n) * np.log10(np.abs(waves.lam2))


def wave_transfer(M: ArrayLike, waves: WaveDecomposition) -> NDArray[np.complex128]:
    """``Ỹ⁻¹ M Ỹ``: a state transfer matrix ``M`` in the real-Jordan wave basis (eq. 13).

    For ``M = T`` this is ``diag(Ẽ, Ẽ⁻¹)`` (eq. 31's ``L``); for ``M = Tⁿ`` it is
    ``diag(Ẽⁿ, Ẽ⁻ⁿ)``; for the support matrix ``F`` it is ``R`` of eq. (32).

    Parameters
    ----------
    M : array_like, shape (..., 2p, 2p)
        A state transfer matrix (e.g. ``T``, ``Tⁿ``, ``F``).
    waves : WaveDecomposition
        The waves whose ``Ỹ`` defines the basis.

    Returns
    -------
    ndarray, shape (..., 2p, 2p)
        ``Ỹ⁻¹ M Ỹ``, complex.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> L = wn.scattering.wave_transfer(wn.transfer_matrix(omega, beam), waves)
    >>> bool(np.allclose(L[:, :2, :2], waves.E_tilde, rtol=0, atol=1e-12))
    True
    >>> bool(np.allclose(L[:, :2, 2:], 0, atol=1e-12) and np.allclose(L[:, 2:, :2], 0, atol=1e-12))
    True
    """
    y = waves.Y_tilde
    return np.linalg.solve(y, np.asarray(M, dtype=complex) @ y)


def transfer_to_scattering(W: ArrayLike) -> NDArray[np.complex128]:
    """Causal form of a wave transfer matrix ``[b̃_out; ã_out] = W [b̃_in; ã_in]``.

    With ``W = [[A, B], [C, D]]`` (``p × p`` blocks) mapping the left-end waves to the
    right-end waves, returns ``X`` with ``[b̃_right; ã_left] = X [b̃_left; ã_right]``::

        X = [[A − B D⁻¹ C, B D⁻¹],
             [−D⁻¹ C,      D⁻¹  ]].

    For ``W = diag(Ẽⁿ, Ẽ⁻ⁿ)`` this is ``diag(Ẽⁿ, Ẽⁿ)``, eq. (15).  Used only to compare the
    plain product with eq. (15); the wave form itself never inverts anything.

    Parameters
    ----------
    W : array_like, shape (..., 2p, 2p)
        Wave transfer matrix (e.g. from :func:`wave_transfer`), ``D`` invertible.

    Returns
    -------
    ndarray, shape (..., 2p, 2p)
        The scattering form ``X``.

    Examples
    --------
    From the plain product of five elements, the causal relation of eq. (15) is recovered
    (to the round-off that ``Tⁿ`` carries):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> W = wn.scattering.wave_transfer(
    ...     wn.scattering.chain_product(wn.transfer_matrix(omega, beam), 5), waves)
    >>> X = wn.scattering.transfer_to_scattering(W)
    >>> bool(np.allclose(X, wn.waves.chain_relation(waves.E_tilde, 5), rtol=0, atol=1e-9))
    True
    """
    w = np.asarray(W, dtype=complex)
    p = w.shape[-1] // 2
    a, b, c, d = w[..., :p, :p], w[..., :p, p:], w[..., p:, :p], w[..., p:, p:]
    d_inv = np.linalg.inv(d)
    out = np.empty_like(w)
    out[..., :p, :p] = a - b @ d_inv @ c
    out[..., :p, p:] = b @ d_inv
    out[..., p:, :p] = -d_inv @ c
    out[..., p:, p:] = d_inv
    return out


def clamped_free_receptance_product(T: ArrayLike, n: int) -> NDArray[np.complex128]:
    """``y_0/u`` via ``Tⁿ``: ``n`` cells, shear force ``u`` at free node 0, node ``n`` clamped.

    ``[q_n; f_n] = Tⁿ [q_0; f_0]`` with ``f_0 = [u, 0]`` and ``q_n = 0``: with the blocks
    ``Tⁿ = [[A, B], [·, ·]]``, ``q_0 = −A⁻¹ B [1, 0]ᵀ u``.  No supports between the cells
    (a uniform clamped–free beam of ``n`` elements).  ``T`` must be ``4 × 4`` (``p = 2``).

    This is the baseline that fails: where ``Tⁿ`` is dominated by the growing evanescent
    wave, ``A`` is singular to working precision and the result is meaningless; where
    ``A`` is exactly singular in floating point or ``Tⁿ`` overflows, the value is not finite
    (``nan``/``inf``) rather than an exception, so that a whole frequency batch is returned.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Transfer matrix of one cell (eqs. 3–4).
    n : int
        Number of cells ``n ≥ 1``.

    Returns
    -------
    ndarray
        Receptance ``y_0/u`` in m/N, complex, the shape of the leading axes of ``T``; not
        finite where the product broke down.

    Raises
    ------
    ValueError
        If ``n`` is not a positive integer or ``T`` is not ``4 × 4``.

    Examples
    --------
    For a short chain at low frequency it agrees with the wave form; for forty elements at
    5 kHz (a growth of some seventy decades) it does not, while the wave form still agrees
    with the global FE model:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> T = wn.transfer_matrix(omega, beam)
    >>> waves = wn.element_waves(omega, beam)
    >>> short = wn.scattering.clamped_free_receptance_product(T, 5)
    >>> bool(np.allclose(short, wn.scattering.clamped_free_receptance_waves(waves, 5),
    ...                  rtol=1e-9, atol=0))
    True
    >>> high = 2 * np.pi * np.array([5000.0])
    >>> chain = wn.MultiSpanBeam(40, beam, wn.SupportParameters(k1=0.0, k2=0.0))
    >>> fe = wn.fe_receptance(chain, high)
    >>> long = wn.scattering.clamped_free_receptance_product(wn.transfer_matrix(high, beam), 40)
    >>> bool(np.allclose(long, fe, rtol=1e-6, atol=0))
    False
    """
    n = check_nonnegative_int("n", n)
    if n == 0:
        raise ValueError("the clamped–free chain needs at least one cell")
    if np.shape(T)[-2:] != (4, 4):
        raise ValueError(f"T must be 4 × 4, got {np.shape(T)}")
    with np.errstate(all="ignore"):
        tn = chain_product(T, n)
        a, b = tn[..., :2, :2], tn[..., :2, 2:]
        rhs = (b @ SHEAR)[..., 0]
        det = a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
        y0 = -(a[..., 1, 1] * rhs[..., 0] - a[..., 0, 1] * rhs[..., 1]) / det
    return y0


def clamped_free_receptance_waves(waves: WaveDecomposition, n: int) -> NDArray[np.complex128]:
    """The same ``y_0/u`` from the causal wave relations, powers of ``Ẽ`` only (eqs. 14–18).

    At node 0 ``b̃_0 = S_0 ã_0 + V_0 u`` (eqs. 17–18, 34), at the clamped node ``n``
    ``ã_n = R_c b̃_n`` (``q_n = 0``), and across the chain (eq. 15) ``b̃_n = Ẽⁿ b̃_0``,
    ``ã_0 = Ẽⁿ ã_n``.  Hence ``b̃_0 = (I − S_0 Ẽⁿ R_c Ẽⁿ)⁻¹ V_0 u`` and
    ``y_0 = [1 0] (M_b b̃_0 + M_a ã_0)``.  Every matrix involved is bounded; ``Ẽ⁻¹`` is never
    formed.

    Parameters
    ----------
    waves : WaveDecomposition
        The waves of one cell, ``p = 2``.
    n : int
        Number of cells ``n ≥ 1``.

    Returns
    -------
    ndarray
        Receptance ``y_0/u`` in m/N, complex, the shape of the frequency axes of ``waves``.

    Raises
    ------
    ValueError
        If ``n`` is not a positive integer.

    Examples
    --------
    Forty elements at 5 kHz, where ``Tⁿ`` carries some seventy decades, against the global
    FE model with every node kept:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([100.0, 5000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> print(np.round(wn.scattering.product_growth(waves, 40)[1], 1))
    72.1
    >>> chain = wn.MultiSpanBeam(40, beam, wn.SupportParameters(k1=0.0, k2=0.0))
    >>> bool(np.allclose(wn.scattering.clamped_free_receptance_waves(waves, 40),
    ...                  wn.fe_receptance(chain, omega), rtol=1e-9, atol=0))
    True
    """
    n = check_nonnegative_int("n", n)
    if n == 0:
        raise ValueError("the clamped–free chain needs at least one cell")
    y_t = waves.Y_tilde
    en = transition(waves.E_tilde, n)
    left = force_boundary(y_t, SHEAR)
    r_c = clamped_right_end(y_t)
    round_trip = en @ r_c @ en  # ã_0 = round_trip b̃_0
    p = en.shape[-1]
    b0 = np.linalg.solve(np.eye(p) - left.S @ round_trip, left.V)
    a0 = round_trip @ b0
    blk = blocks(y_t)
    q0 = blk.M_b @ b0 + blk.M_a @ a0
    return q0[..., 0, 0]
