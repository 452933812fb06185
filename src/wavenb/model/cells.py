"""General cells: a span of ``m`` beam elements condensed to one 4×4 cell (beyond the paper).

The paper's method needs only the impedance of one *cell* between two boundary nodes
(eq. 1): any substructure whose interior nodes carry no external force can be reduced to
such a cell by dynamic condensation.  Here a span of length ``L`` is built from ``m``
Hermite elements of length ``L/m``; its global impedance

.. math:: Z_{\\text{chain}} = \\begin{bmatrix} Z_{bb} & Z_{bi} \\\\ Z_{ib} & Z_{ii} \\end{bmatrix}

(``b``: the two end nodes, ``i``: the ``m − 1`` interior nodes) is condensed to

.. math:: Z_{\\text{cell}} = Z_{bb} - Z_{bi} Z_{ii}^{-1} Z_{ib},

exactly the relation eq. (1) between the end displacements and end forces when the interior
nodes are force free.  The cell's transfer matrix (eqs. 3–4) then comes from the symbolic
solution of eq. (1) for a generic symmetric 4×4 matrix, printed into
:mod:`wavenb.model._generated`, so there is a single source of truth for the
impedance → transfer step, and the wave decomposition, scattering and multispan wave model
are reused unchanged (:func:`wavenb.model.beam_cell` with ``elements = m``).

With ``m = 1`` the cell is the paper's element; as ``m`` grows the cell converges to the
continuous Euler–Bernoulli span (:mod:`wavenb.reference`).

State ordering ``[y, θ, V, M]`` throughout (see :mod:`wavenb.conventions`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies, check_positive_int
from . import _generated as gen
from .assembly import assemble_chain
from .element import impedance
from .parameters import BeamParameters

__all__ = [
    "transfer_from_impedance",
    "chain_impedance",
    "condensed_impedance",
]


def _block_transfer(z: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """``T`` of eq. (3) from the ``n × n`` blocks of ``Z``, any ``n`` (for
    :func:`wavenb.model.transfer_from_impedance`; ``Z`` already validated as ``(..., 2n, 2n)``).

    ``T = [[−Z_lr⁻¹ Z_ll, Z_lr⁻¹], [Z_rr Z_lr⁻¹ Z_ll − Z_rl, −Z_rr Z_lr⁻¹]]``.
    """
    n = z.shape[-1] // 2
    z_ll, z_lr = z[..., :n, :n], z[..., :n, n:]
    z_rl, z_rr = z[..., n:, :n], z[..., n:, n:]
    inv_lr = np.linalg.inv(z_lr)
    a = -inv_lr @ z_ll
    out = np.empty_like(z)
    out[..., :n, :n] = a
    out[..., :n, n:] = inv_lr
    out[..., n:, :n] = -z_rl - z_rr @ a
    out[..., n:, n:] = -z_rr @ inv_lr
    return out


def transfer_from_impedance(Z: ArrayLike) -> NDArray[np.complex128]:
    """Transfer matrix ``T`` of a cell from its impedance ``Z`` between two faces (eqs. 1, 3).

    ``[q_{i+1}; f_{i+1}] = T [q_i; f_i]`` where ``Z [q_i; q_{i+1}] = [f_i; −f_{i+1}]``.  With
    ``n × n`` blocks ``Z = [[Z_ll, Z_lr], [Z_rl, Z_rr]]``::

        T = [[−Z_lr⁻¹ Z_ll,               Z_lr⁻¹       ],
             [ Z_rr Z_lr⁻¹ Z_ll − Z_rl,   −Z_rr Z_lr⁻¹ ]].

    For ``n = 2`` (the beam) it evaluates the closed-form solution of eq. (1) for a generic
    symmetric matrix, derived by
    :func:`wavenb.symbolic.derivation.transfer_matrix_from_impedance` and printed into
    :mod:`wavenb.model._generated` (only the upper triangle of ``Z`` is read); for any other
    ``n`` (a general FE cell, :class:`wavenb.FECell`) the block formula.

    Parameters
    ----------
    Z : array_like, shape (..., 2n, 2n)
        Reciprocal cell impedance on ``[left; right]``; ``Z_lr`` invertible (the faces are
        coupled through every DOF).

    Returns
    -------
    ndarray, shape (..., 2n, 2n)
        Complex transfer matrices (eq. 4 for the beam, state ordering ``[y, θ, V, M]``).

    Raises
    ------
    ValueError
        If ``Z`` is not ``(..., 2n, 2n)``.

    Examples
    --------
    From the element impedance it gives the element transfer matrix:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> T = wn.model.transfer_from_impedance(wn.model.impedance(omega, beam))
    >>> bool(np.allclose(T, wn.transfer_matrix(omega, beam), rtol=1e-10, atol=0))
    True

    A rod cell (one DOF per face): ``Z = k [[1, −1], [−1, 1]]`` gives ``q_1 = q_0 − f_0/k``:

    >>> T = wn.model.transfer_from_impedance(4.0 * np.array([[1.0, -1.0], [-1.0, 1.0]]))
    >>> print((T.real + 0.0).tolist(), bool(np.all(T.imag == 0)))
    [[1.0, -0.25], [0.0, 1.0]] True
    """
    z = np.asarray(Z, dtype=complex)
    if z.ndim < 2 or z.shape[-1] != z.shape[-2] or z.shape[-1] % 2 or not z.shape[-1]:
        raise ValueError(f"Z must have shape (..., 2n, 2n), got {z.shape}")
    if z.shape[-1] != 4:
        return _block_transfer(z)
    args = [z[..., i, j] for i in range(4) for j in range(i, 4)]
    return gen.transfer_from_impedance(*args)


def _check_elements(m: object) -> int:
    return check_positive_int("the number of elements per cell", m)


def _sub_element(span: BeamParameters, m: int) -> BeamParameters:
    return BeamParameters(span.EI, span.rhoA, span.length / m, span.eps)


def chain_impedance(omega: ArrayLike, span: BeamParameters, elements: int
                    ) -> NDArray[np.complex128]:
    """Assembled impedance of ``elements`` equal elements spanning ``span.length``.

    Every element is eq. (2) with length ``span.length / elements``; the element matrices
    are added over the shared nodes, with no boundary condition applied.

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω ≥ 0``.
    span : BeamParameters
        Material and length of the whole span; ``span.length`` is divided among the elements.
    elements : int
        Number of elements ``m ≥ 1``.

    Returns
    -------
    ndarray, shape (*omega.shape, 2m + 2, 2m + 2)
        Complex symmetric impedance on the dofs ``[y_0, θ_0, y_1, θ_1, …, y_m, θ_m]``.

    Raises
    ------
    ValueError
        If ``elements`` is not a positive integer or ``omega`` is invalid.

    Examples
    --------
    A rigid translation of the free chain at ``ω = 0`` costs no force:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> span = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> Z = wn.model.chain_impedance(2 * np.pi * np.array([0.0, 50.0]), span, 3)
    >>> Z.shape
    (2, 8, 8)
    >>> translation = np.tile([1.0, 0.0], 4)
    >>> bool(np.allclose(Z[0] @ translation, 0, atol=1e-6 * np.abs(Z[0]).max()))
    True
    """
    m = _check_elements(elements)
    omega = as_frequencies(omega, allow_zero=True)
    return assemble_chain(impedance(omega, _sub_element(span, m)), m, clamp_end=False)


def condensed_impedance(omega: ArrayLike, span: BeamParameters, elements: int
                        ) -> NDArray[np.complex128]:
    """Cell impedance of a span of ``elements`` elements by dynamic condensation.

    ``Z_cell = Z_bb − Z_bi Z_ii⁻¹ Z_ib`` (interior nodes force free), batched over the
    frequency axes: eq. (1) for the whole span.  Singular only at the natural frequencies of
    the span with both ends clamped (the poles of a dynamic stiffness).

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω ≥ 0``.
    span : BeamParameters
        Material and length of the whole span.
    elements : int
        Number of elements ``m ≥ 1``; ``m = 1`` returns the element impedance of eq. (2).

    Returns
    -------
    ndarray, shape (*omega.shape, 4, 4)
        Complex symmetric cell impedance on the dofs ``[y_0, θ_0, y_m, θ_m]``.

    Raises
    ------
    ValueError
        If ``elements`` is not a positive integer or ``omega`` is invalid.

    Examples
    --------
    Hermite cubics are exact for a statically loaded beam, so at ``ω = 0`` the condensed
    span of four elements is the one-element stiffness:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> span = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> Z4 = wn.model.condensed_impedance(0.0, span, 4)
    >>> bool(np.allclose(Z4, wn.model.impedance(0.0, span), rtol=1e-10, atol=0))
    True
    """
    m = _check_elements(elements)
    z = chain_impedance(omega, span, m)
    if m == 1:
        return z
    n = 2 * m + 2
    b = np.r_[0, 1, n - 2, n - 1]
    i = np.arange(2, n - 2)
    z_bb = z[..., b[:, None], b]
    z_bi = z[..., b[:, None], i]
    z_ib = z[..., i[:, None], b]
    z_ii = z[..., i[:, None], i]
    return z_bb - z_bi @ np.linalg.solve(z_ii, z_ib)
