"""Numeric beam element and support matrices (eqs. 2–4, 28–30).

Every matrix here is evaluated by :mod:`wavenb.model._generated`, the closed-form code that
:mod:`wavenb.symbolic.codegen` prints from the sympy derivation; there is no hand-typed copy
and no sympy at run time.  Functions take an array ``omega`` of any shape (rad/s) and return
arrays of shape ``(*omega.shape, 4, 4)``.

The state ordering is ``[y, θ, V, M]`` (see :mod:`wavenb.conventions`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as _v
from . import _generated as gen
from .parameters import BeamParameters, SupportParameters

__all__ = [
    "mass_matrix",
    "stiffness_matrix",
    "impedance",
    "frequency_parameter",
    "state_scaling",
    "dimensionless_transfer_matrix",
    "transfer_matrix",
    "transfer_matrix_laplace",
    "support_transfer_matrix",
    "shape_functions",
]


# The generated inputs of the element's closed-form wave split (wavenb.waves): T̂(μ) as rows
# of entries, and the dispersion relation's two quadratics in m = μ/420.
dimensionless_transfer_entries = gen.dimensionless_transfer_entries
element_split_quadratics = gen.element_split_quadratics
element_split_eigenvectors = gen.element_split_eigenvectors


def mass_matrix(beam: BeamParameters) -> NDArray[np.float64]:
    """Consistent mass matrix ``M`` of one Hermite cubic element, eq. (28).

    ``M = (ρA l / 420) [[156, 22l, 54, −13l], …]`` on the element's nodal displacements
    ``[y_i, θ_i, y_{i+1}, θ_{i+1}]``; the damping matrix ``C`` of eq. (2) is zero.

    Parameters
    ----------
    beam : BeamParameters
        The element: ``rhoA`` (kg/m) and ``length`` (m) are used.

    Returns
    -------
    ndarray, shape (4, 4)
        Real symmetric mass matrix in kg (translational) and kg m, kg m² (rotational entries).

    Examples
    --------
    A rigid translation ``y = 1`` carries the element's whole mass ``ρA l``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> M = wn.mass_matrix(beam)
    >>> v = np.array([1.0, 0.0, 1.0, 0.0])
    >>> print(f"{v @ M @ v:.6f} kg = {beam.rhoA * beam.length:.6f} kg")
    35.600000 kg = 35.600000 kg
    """
    return gen.mass_matrix(beam.length, beam.rhoA)


def stiffness_matrix(beam: BeamParameters, eps: float | None = None) -> NDArray[np.complex128]:
    """Hysteretic stiffness ``K (1 + jε)`` of one Hermite cubic element, eq. (29).

    ``K = (2 EI (1 + jε) / l³) [[6, 3l, −6, 3l], …]`` on ``[y_i, θ_i, y_{i+1}, θ_{i+1}]``.

    Parameters
    ----------
    beam : BeamParameters
        The element: ``EI`` (N m²), ``length`` (m) and, unless ``eps`` is given, ``eps``.
    eps : float, optional
        Loss factor to use instead of ``beam.eps`` (non-negative); ``eps=0.0`` gives the real
        elastic stiffness.

    Returns
    -------
    ndarray, shape (4, 4)
        Complex symmetric stiffness matrix in N/m, N, N m (by entry).

    Raises
    ------
    ValueError
        If ``eps`` is negative or not finite.

    Examples
    --------
    Rigid translation and rigid rotation cost no strain energy, and the loss factor scales
    the imaginary part:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> K = wn.stiffness_matrix(beam)
    >>> K0 = wn.stiffness_matrix(beam, eps=0.0)
    >>> translation = np.array([1.0, 0.0, 1.0, 0.0])
    >>> rotation = np.array([0.0, 1.0, beam.length, 1.0])
    >>> bool(np.allclose(K0 @ translation, 0, atol=1e-6 * np.abs(K0).max()))
    True
    >>> bool(np.allclose(K0 @ rotation, 0, atol=1e-6 * np.abs(K0).max()))
    True
    >>> bool(np.allclose(K, K0 * (1 + 1e-7j), rtol=1e-15, atol=0))
    True
    """
    eps = beam.eps if eps is None else _v.check_nonnegative("eps", eps)
    return gen.stiffness_matrix(beam.length, beam.EI, eps)


def impedance(omega: ArrayLike, beam: BeamParameters) -> NDArray[np.complex128]:
    """Impedance (dynamic stiffness) ``Z(ω) = −ω² M + K (1 + jε)`` of one element, eq. (2).

    ``Z [q_i; q_{i+1}] = [f_i; −f_{i+1}]`` (eq. 1) with ``M`` of eq. (28) and ``K`` of
    eq. (29); the damping matrix ``C`` is zero (hysteretic damping only).

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω ≥ 0``; ``ω = 0`` gives the static
        stiffness.
    beam : BeamParameters
        The element.

    Returns
    -------
    ndarray, shape (*omega.shape, 4, 4)
        Complex symmetric impedance over the leading frequency axes.

    Raises
    ------
    ValueError
        If ``omega`` is empty, complex, not finite or negative (the message names ``omega``).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> Z = wn.model.impedance(omega, beam)
    >>> Z.shape
    (3, 4, 4)
    >>> expected = -omega[1]**2 * wn.mass_matrix(beam) + wn.stiffness_matrix(beam)
    >>> bool(np.allclose(Z[1], expected, rtol=1e-14, atol=0))
    True
    """
    omega = _v.as_frequencies(omega, allow_zero=True)
    return -(omega**2)[..., None, None] * mass_matrix(beam) + stiffness_matrix(beam)


def frequency_parameter(omega: ArrayLike, beam: BeamParameters) -> NDArray[np.complex128]:
    """Dimensionless frequency ``μ = ω² ρA l⁴ / (EI (1 + jε))`` of one element.

    ``μ`` is the only way the frequency enters the dimensionless transfer matrix ``T̂(μ)``
    (:func:`dimensionless_transfer_matrix`); ``T = S T̂(μ) S⁻¹`` (eqs. 3–4, 28–29).  For the
    continuous beam ``μ = (k l)⁴`` with ``k`` the wavenumber.

    Parameters
    ----------
    omega : array_like
        Angular frequency in rad/s, any shape; not validated, so a complex ``ω = −js`` is
        accepted for the analytic continuation.
    beam : BeamParameters
        The element.

    Returns
    -------
    ndarray
        Complex ``μ``, the shape of ``omega``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> omega = 2 * np.pi * 100.0
    >>> mu = wn.model.frequency_parameter(omega, beam)
    >>> kl = beam.wavenumber(omega) * beam.length
    >>> print(f"mu = {mu.real:.6f}, (k l)^4 = {kl**4:.6f}")
    mu = 0.449738, (k l)^4 = 0.449738
    """
    omega = np.asarray(omega)
    return omega**2 * beam.rhoA * beam.length**4 / beam.complex_rigidity


def state_scaling(beam: BeamParameters) -> NDArray[np.complex128]:
    """Diagonal of the state scaling ``S``: ``[1, 1/l, EI'/l³, EI'/l²]``, ``EI' = EI (1 + jε)``.

    ``T = S T̂(μ) S⁻¹`` relates the element transfer matrix of eqs. (3)–(4) in the state
    ``[y, θ, V, M]`` to the dimensionless :func:`dimensionless_transfer_matrix`.

    Parameters
    ----------
    beam : BeamParameters
        The element.

    Returns
    -------
    ndarray, shape (4,)
        Complex diagonal of ``S`` in units 1, 1/m, N/m, N (per m of displacement).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> print(np.round(wn.model.state_scaling(beam).real, 6).tolist())
    [1.0, 2.5, 31250000.0, 12500000.0]
    """
    ei, length = beam.complex_rigidity, beam.length
    return np.array([1.0, 1.0 / length, ei / length**3, ei / length**2], dtype=complex)


def dimensionless_transfer_matrix(mu: ArrayLike) -> NDArray[np.complex128]:
    """Dimensionless element transfer matrix ``T̂(μ)`` (eqs. 3–4 with ``l = EI' = 1``).

    The closed form of :func:`wavenb.symbolic.dimensionless_transfer_matrix`, evaluated by
    generated code; ``T = S T̂(μ) S⁻¹`` with ``S`` of :func:`state_scaling`.  ``μ`` may be
    complex; this is what the analytic continuation to complex ``s`` uses (eq. 9).

    Parameters
    ----------
    mu : array_like
        Dimensionless frequency ``μ`` of :func:`frequency_parameter`, any shape, real or
        complex.

    Returns
    -------
    ndarray, shape (*mu.shape, 4, 4)
        Complex ``T̂``; ``det T̂ = 1`` at every ``μ``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> T_hat = wn.model.dimensionless_transfer_matrix(np.array([0.1, 10.0, 2.0 + 1.0j]))
    >>> T_hat.shape
    (3, 4, 4)
    >>> bool(np.allclose(np.linalg.det(T_hat), 1.0, rtol=0, atol=1e-12))
    True
    """
    mu = np.asarray(mu, dtype=complex)
    out = np.empty(mu.shape + (4, 4), dtype=complex)
    for i, row in enumerate(gen.dimensionless_transfer_entries(mu)):
        for j, entry in enumerate(row):
            out[..., i, j] = entry
    return out


def transfer_matrix(omega: ArrayLike, beam: BeamParameters) -> NDArray[np.complex128]:
    """Element transfer matrix ``T(ω)`` of eqs. (3)–(4).

    ``[y, θ, V, M]_{i+1} = T [y, θ, V, M]_i``: eq. (1) with the impedance of eqs. (2),
    (28)–(29) solved for the right node.  Evaluated as ``S T̂(μ) S⁻¹``
    (:func:`state_scaling`, :func:`dimensionless_transfer_matrix`).  ``det T = 1`` and the
    eigenvalues come in reciprocal pairs ``λ, 1/λ`` (eq. 8).

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω ≥ 0``.
    beam : BeamParameters
        The element.

    Returns
    -------
    ndarray, shape (*omega.shape, 4, 4)
        Complex transfer matrices over the leading frequency axes.

    Raises
    ------
    ValueError
        If ``omega`` is empty, complex, not finite or negative (the message names ``omega``).

    Examples
    --------
    The transfer matrix maps the state of the left node to that of the right node of the
    same element as the impedance does (eq. 1), and ``det T = 1``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> T = wn.transfer_matrix(omega, beam)
    >>> T.shape
    (3, 4, 4)
    >>> bool(np.allclose(np.linalg.det(T), 1.0, rtol=0, atol=1e-9))
    True
    >>> q = np.array([1e-3, 2e-3, -1e-3, 5e-4])        # [y_i, θ_i, y_{i+1}, θ_{i+1}]
    >>> f = wn.model.impedance(omega[1], beam) @ q           # [f_i; −f_{i+1}], eq. (1)
    >>> right = T[1] @ np.r_[q[:2], f[:2]]
    >>> bool(np.allclose(right, np.r_[q[2:], -f[2:]], rtol=1e-9, atol=0))
    True
    """
    return validated_transfer_matrix(_v.as_frequencies(omega, allow_zero=True), beam)


def validated_transfer_matrix(omega: NDArray, beam: BeamParameters) -> NDArray[np.complex128]:
    """``S T̂(μ) S⁻¹`` at ``omega`` already validated by the caller (real, or complex ``−js``)."""
    scale = state_scaling(beam)
    t_hat = dimensionless_transfer_matrix(frequency_parameter(omega, beam))
    # scale[:, None] * t_hat / scale[None, :] with the same operands entry by entry (so the
    # same numbers), on rows of 16 against the repeated and tiled diagonal: broadcasting the
    # (4, 1) and (1, 4) factors runs numpy's inner loop over 4 entries at a time, 5× slower
    out = np.repeat(scale, 4) * t_hat.reshape(t_hat.shape[:-2] + (16,))
    out /= np.tile(scale, 4)
    return out.reshape(t_hat.shape)


def transfer_matrix_laplace(s: ArrayLike, beam: BeamParameters) -> NDArray[np.complex128]:
    """Element transfer matrix ``T(s)`` at a complex Laplace variable ``s`` (``ω = −js``).

    The same closed form as :func:`transfer_matrix` (eqs. 3–4), continued analytically off
    the imaginary axis; this is what eq. (9) and :mod:`wavenb.waves.continuation` need.  The
    loss factor enters as the constant factor ``1 + jε``, which is not analytic in ``s``; for
    an analytic continuation use ``eps = 0``.

    Parameters
    ----------
    s : array_like
        Laplace variable in rad/s, any shape, complex, finite; ``s = jω`` gives
        :func:`transfer_matrix` at ``ω``.
    beam : BeamParameters
        The element.

    Returns
    -------
    ndarray, shape (*s.shape, 4, 4)
        Complex transfer matrices.

    Raises
    ------
    ValueError
        If ``s`` is empty or not finite.

    Examples
    --------
    On the imaginary axis it is :func:`transfer_matrix`; for ``ε = 0`` it is real on the
    real axis, so ``T(s̄) = conj(T(s))`` as eq. (9) asks:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0])
    >>> bool(np.allclose(wn.model.transfer_matrix_laplace(1j * omega, beam),
    ...                  wn.transfer_matrix(omega, beam), rtol=1e-14, atol=0))
    True
    >>> s = np.array([50.0 + 300.0j])
    >>> bool(np.allclose(wn.model.transfer_matrix_laplace(s.conj(), beam),
    ...                  wn.model.transfer_matrix_laplace(s, beam).conj(), rtol=1e-12, atol=0))
    True
    """
    s = np.asarray(s, dtype=complex)
    if s.size == 0 or not np.all(np.isfinite(s)):
        raise ValueError("s must be a non-empty array of finite numbers")
    return validated_transfer_matrix(-1j * s, beam)


def support_transfer_matrix(support: SupportParameters) -> NDArray[np.float64]:
    """Transfer matrix ``F`` across an elastic support, eq. (30).

    ``[y, θ, V, M]⁺ = F [y, θ, V, M]⁻``: displacement and slope are continuous, the shear
    force changes by ``−k1 y`` and the bending moment by ``−k2 θ``.  The paper writes eq. (30)
    in the force ordering ``[m, f]``; in the package ordering ``[V, M]`` the two spring rows
    trade places (see :mod:`wavenb.conventions`).

    Parameters
    ----------
    support : SupportParameters
        The springs ``k1`` (N/m) and ``k2`` (N m/rad).

    Returns
    -------
    ndarray, shape (4, 4)
        Real transfer matrix, ``det F = 1``.

    Examples
    --------
    >>> import wavenb as wn
    >>> F = wn.support_transfer_matrix(wn.SupportParameters(k1=3.0e5, k2=2.0e4))
    >>> F
    array([[ 1.e+00,  0.e+00,  0.e+00,  0.e+00],
           [ 0.e+00,  1.e+00,  0.e+00,  0.e+00],
           [-3.e+05,  0.e+00,  1.e+00,  0.e+00],
           [ 0.e+00, -2.e+04,  0.e+00,  1.e+00]])
    """
    return gen.support_transfer_matrix(support.k1, support.k2)


def shape_functions(xi: ArrayLike) -> NDArray[np.float64]:
    """The element's Hermite shape functions at ``ξ = x/l``, shape ``(4, *xi.shape)``.

    The closed form of the sympy derivation (generated code), for the nodal values
    ``[y_1, l θ_1, y_2, l θ_2]`` (rotations scaled by ``l``).

    Examples
    --------
    >>> from wavenb.model.element import shape_functions
    >>> shape_functions([0.0, 1.0])[[0, 2]].tolist()  # y_1 at the left node, y_2 at the right
    [[1.0, 0.0], [0.0, 1.0]]
    """
    return gen.shape_functions(xi)

