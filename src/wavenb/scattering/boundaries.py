"""Scattering and sensor relations in the real-Jordan wave basis (eqs. 16–22, 32–36).

All functions work on ``Ỹ`` (the real-Jordan eigenvector matrix of one cell, eq. 13) and
``Ẽ`` (its propagation matrix, eq. 10), batched over leading axes ``(..., 2p, 2p)``.
Partition ``Ỹ`` as in eq. (16)::

    [q]   [M_b  M_a] [b̃]
    [f] = [N_b  N_a] [ã]

with ``b̃`` the right-going and ``ã`` the left-going wave amplitudes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies, check_finite_array, check_nonnegative_int
from ..model.parameters import BeamParameters
from ..waves import element_waves, transition

__all__ = [
    "SHEAR",
    "MOMENT",
    "WaveBlocks",
    "blocks",
    "BoundaryScattering",
    "force_boundary",
    "free_left_end",
    "clamped_left_end",
    "free_right_end",
    "clamped_right_end",
    "SensorRelation",
    "sensor_relation",
    "FreeEndRelations",
    "free_end_relations",
]

SHEAR = np.array([[1.0], [0.0]])
"""Input matrix of a shear-force actuator: ``f = SHEAR · u`` (state ordering ``[y, θ, V, M]``).

The paper's eq. (34) writes ``[0 1]ᵀ`` because it orders the forces ``[m, f]``.
"""

MOMENT = np.array([[0.0], [1.0]])
"""Input matrix of a moment actuator."""


@dataclass(frozen=True)
class WaveBlocks:
    """The four ``p × p`` blocks of ``Ỹ`` (eq. 16): ``q = M_b b̃ + M_a ã``, ``f = N_b b̃ + N_a ã``.

    Returned by :func:`blocks`.

    Parameters
    ----------
    M_b : ndarray, shape (..., p, p)
        Displacements per right-going amplitude ``b̃``.
    M_a : ndarray, shape (..., p, p)
        Displacements per left-going amplitude ``ã``.
    N_b : ndarray, shape (..., p, p)
        Forces per right-going amplitude ``b̃``.
    N_a : ndarray, shape (..., p, p)
        Forces per left-going amplitude ``ã``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> blk = wn.scattering.blocks(waves.Y_tilde)
    >>> blk.M_b.shape
    (3, 2, 2)
    >>> top = np.concatenate([blk.M_b, blk.M_a], axis=-1)
    >>> bool(np.array_equal(top, waves.Y_tilde[:, :2, :]))
    True
    """

    M_b: NDArray[np.complex128]
    M_a: NDArray[np.complex128]
    N_b: NDArray[np.complex128]
    N_a: NDArray[np.complex128]


def blocks(Y_tilde: ArrayLike) -> WaveBlocks:
    """Partition ``Ỹ`` into ``M_b, M_a, N_b, N_a`` (eq. 16).

    Parameters
    ----------
    Y_tilde : array_like, shape (..., 2p, 2p)
        Real-Jordan eigenvector matrix ``Ỹ`` of one cell (eq. 13).

    Returns
    -------
    WaveBlocks
        The four ``(..., p, p)`` blocks (views of ``Y_tilde`` when it is a complex array).

    Examples
    --------
    The displacement rows of a right-going wave are ``M_b``; each eigenvector has ``y = 1``,
    so in the real-Jordan basis the first row of ``M_b`` is ``[1 + 1, j − j] = [2, 0]``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> blk = wn.scattering.blocks(waves.Y_tilde)
    >>> print(np.round(blk.M_b[0, 0], 12).tolist())
    [(2+0j), 0j]
    """
    y = np.asarray(Y_tilde, dtype=complex)
    p = y.shape[-1] // 2
    return WaveBlocks(y[..., :p, :p], y[..., :p, p:], y[..., p:, :p], y[..., p:, p:])


@dataclass(frozen=True)
class BoundaryScattering:
    """``b̃ = S ã + V u`` at a left boundary (eq. 17), or ``ã = S b̃ + V u`` at a right one.

    Returned by :func:`force_boundary`.

    Parameters
    ----------
    S : ndarray, shape (..., p, p)
        Scattering (reflection) matrix ``S_n`` of eq. (18).
    V : ndarray, shape (..., p, m)
        Input matrix ``V_n`` of eq. (18): waves generated per unit input ``u`` (``m`` inputs).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> end = wn.force_boundary(waves.Y_tilde, wn.scattering.SHEAR)
    >>> end.S.shape, end.V.shape
    ((3, 2, 2), (3, 2, 1))
    """

    S: NDArray[np.complex128]
    V: NDArray[np.complex128]


def force_boundary(Y_tilde: ArrayLike, input_matrix: ArrayLike) -> BoundaryScattering:
    """Scattering at a left boundary node driven by forces, eqs. (16)–(18) and (34).

    The node's force vector is ``f_n = B u`` where ``B = input_matrix`` (shape ``(p, m)``)
    selects the actuated components; the unactuated components are zero (free).  From
    ``f_n = N_b b̃ + N_a ã``::

        S = −N_b⁻¹ N_a,    V = N_b⁻¹ B.

    With ``B = I`` this is exactly eq. (18) (``u = f_n``).  A free end is ``B`` with no
    columns.

    Parameters
    ----------
    Y_tilde : array_like, shape (..., 2p, 2p)
        Real-Jordan eigenvector matrix ``Ỹ`` of the cell at the boundary (eq. 13).
    input_matrix : array_like, shape (p, m)
        ``B`` in ``f_n = B u``; :data:`SHEAR` for a shear-force actuator (eq. 34),
        :data:`MOMENT` for a moment actuator.

    Returns
    -------
    BoundaryScattering
        ``S`` of shape ``(..., p, p)`` and ``V`` of shape ``(..., p, m)``.

    Raises
    ------
    ValueError
        If ``input_matrix`` does not have ``p`` rows.

    Examples
    --------
    Whatever waves arrive, the waves ``b̃ = S ã + V u`` make the node's force
    ``f = [V, M] = [u, 0]`` for a shear actuator:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> end = wn.force_boundary(waves.Y_tilde, wn.scattering.SHEAR)
    >>> a = np.array([0.3, -0.2])                     # arriving (left-going) waves
    >>> u = 2.0                                       # shear force in N
    >>> b = end.S @ a + end.V[..., 0] * u
    >>> state = waves.to_state(np.concatenate([b, np.broadcast_to(a, b.shape)], axis=-1))
    >>> bool(np.allclose(state[:, 2:], [u, 0.0], rtol=0, atol=1e-6))
    True
    """
    blk = blocks(check_finite_array("Y_tilde", Y_tilde))
    b_in = check_finite_array("input_matrix", input_matrix).astype(complex)
    p = blk.N_b.shape[-1]
    if b_in.ndim != 2 or b_in.shape[0] != p:
        raise ValueError(f"input_matrix must have shape ({p}, m), got {b_in.shape}")
    S = -np.linalg.solve(blk.N_b, blk.N_a)
    V = np.linalg.solve(blk.N_b, np.broadcast_to(b_in, blk.N_b.shape[:-2] + b_in.shape))
    return BoundaryScattering(S=S, V=V)


def free_left_end(Y_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Reflection ``b̃ = S ã`` at a free left end (``f = 0``), eq. (18) without input.

    Parameters
    ----------
    Y_tilde : array_like, shape (..., 2p, 2p)
        Real-Jordan eigenvector matrix ``Ỹ`` of the cell at the end (eq. 13).

    Returns
    -------
    ndarray, shape (..., p, p)
        ``S = −N_b⁻¹ N_a``.

    Examples
    --------
    A free end reflects the whole propagating wave (``|r| = 1``, in the complex basis):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> S = wn.scattering.free_left_end(waves.Y_tilde)
    >>> bool(np.allclose(S, wn.force_boundary(waves.Y_tilde, wn.scattering.SHEAR).S,
    ...                  rtol=1e-15, atol=0))
    True
    >>> print(np.round(np.abs(wn.scattering.to_complex_waves(S)[:, 0, 0]), 6))
    [1. 1. 1.]
    """
    return force_boundary(Y_tilde, np.zeros((np.shape(Y_tilde)[-1] // 2, 0))).S


def clamped_left_end(Y_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Reflection ``b̃ = S ã`` at a clamped left end (``q = 0``): ``S = −M_b⁻¹ M_a``.

    Parameters
    ----------
    Y_tilde : array_like, shape (..., 2p, 2p)
        Real-Jordan eigenvector matrix ``Ỹ`` of the cell at the end (eq. 13).

    Returns
    -------
    ndarray, shape (..., p, p)
        ``S``, complex.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> S = wn.scattering.clamped_left_end(waves.Y_tilde)
    >>> blk = wn.scattering.blocks(waves.Y_tilde)
    >>> a = np.array([[1.0], [0.5]])                  # arriving waves, a column
    >>> q = blk.M_b @ (S @ a) + blk.M_a @ a            # displacement at the end
    >>> bool(np.allclose(q, 0, atol=1e-12))
    True
    """
    blk = blocks(Y_tilde)
    return -np.linalg.solve(blk.M_b, blk.M_a)


def free_right_end(Y_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Reflection ``ã = R b̃`` at a free right end (``f = 0``): ``R = −N_a⁻¹ N_b``.

    Parameters
    ----------
    Y_tilde : array_like, shape (..., 2p, 2p)
        Real-Jordan eigenvector matrix ``Ỹ`` of the cell at the end (eq. 13).

    Returns
    -------
    ndarray, shape (..., p, p)
        ``R``, complex.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> R = wn.scattering.free_right_end(waves.Y_tilde)
    >>> blk = wn.scattering.blocks(waves.Y_tilde)
    >>> b = np.array([[1.0], [0.5]])                  # arriving waves, a column
    >>> f = blk.N_b @ b + blk.N_a @ (R @ b)            # force at the end
    >>> bool(np.allclose(f, 0, atol=1e-6))
    True
    """
    blk = blocks(Y_tilde)
    return -np.linalg.solve(blk.N_a, blk.N_b)


def clamped_right_end(Y_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Reflection ``ã = R b̃`` at a clamped right end (``q = 0``): ``R = −M_a⁻¹ M_b``.

    Parameters
    ----------
    Y_tilde : array_like, shape (..., 2p, 2p)
        Real-Jordan eigenvector matrix ``Ỹ`` of the cell at the end (eq. 13).

    Returns
    -------
    ndarray, shape (..., p, p)
        ``R``, complex.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> R = wn.scattering.clamped_right_end(waves.Y_tilde)
    >>> blk = wn.scattering.blocks(waves.Y_tilde)
    >>> b = np.array([[1.0], [0.5]])                  # arriving waves, a column
    >>> q = blk.M_b @ b + blk.M_a @ (R @ b)            # displacement at the end
    >>> bool(np.allclose(q, 0, atol=1e-12))
    True
    """
    blk = blocks(Y_tilde)
    return -np.linalg.solve(blk.M_a, blk.M_b)


@dataclass(frozen=True)
class SensorRelation:
    """``y = J ã_s + G u`` (eq. 21), with the scattering ``b̃_n = S̃ ã_s + V u`` of eq. (23).

    Returned by :func:`sensor_relation`; ``r`` sensor outputs, ``m`` inputs.

    Parameters
    ----------
    J : ndarray, shape (..., r, p)
        Output per wave ``ã_s`` arriving at the sensor (eq. 22).
    G : ndarray, shape (..., r, m)
        Output per input ``u`` (eq. 22), the receptance with no wave arriving.
    S_tilde : ndarray, shape (..., p, p)
        ``S̃_n = S_n Ẽ^{s−n}`` of eq. (23).
    V : ndarray, shape (..., p, m)
        ``V_n`` of eq. (18).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> end = wn.force_boundary(waves.Y_tilde, wn.scattering.SHEAR)
    >>> rel = wn.sensor_relation(waves.Y_tilde, waves.E_tilde, end, cells=2)
    >>> rel.J.shape, rel.G.shape, rel.S_tilde.shape, rel.V.shape
    ((3, 2, 2), (3, 2, 1), (3, 2, 2), (3, 2, 1))
    """

    J: NDArray[np.complex128]
    G: NDArray[np.complex128]
    S_tilde: NDArray[np.complex128]
    V: NDArray[np.complex128]


def sensor_relation(Y_tilde: ArrayLike, E_tilde: ArrayLike, boundary: BoundaryScattering,
                    cells: int = 0, output_matrix: ArrayLike | None = None) -> SensorRelation:
    """Sensor relation for a sensor ``cells = s − n`` identical cells from the boundary.

    Eq. (22): ``J = C (M_b Ẽ^{s−n} S_n Ẽ^{s−n} + M_a)`` and ``G = C M_b Ẽ^{s−n} V_n``,
    where ``y = C q_s`` (``C = output_matrix``, default all displacements).  Also returns
    ``S̃_n = S_n Ẽ^{s−n}`` of eq. (23).  With ``cells = 0`` and ``C = [1 0]`` this is eq. (36).
    The sensor is assumed to lie in a stretch of identical cells between the boundary and
    node ``s``, with the waves ``ã_s`` arriving at it from the right.

    Parameters
    ----------
    Y_tilde : array_like, shape (..., 2p, 2p)
        Real-Jordan eigenvector matrix ``Ỹ`` of the cells (eq. 13).
    E_tilde : array_like, shape (..., p, p)
        Real-Jordan propagation matrix ``Ẽ`` of one cell (eq. 10).
    boundary : BoundaryScattering
        ``S_n`` and ``V_n`` of the boundary at node ``n`` (:func:`force_boundary`).
    cells : int, optional
        ``s − n ≥ 0``, the number of cells between the boundary and the sensor (default 0,
        collocated).
    output_matrix : array_like, shape (r, p), optional
        ``C`` in ``y = C q_s``; default the identity (every displacement component).

    Returns
    -------
    SensorRelation
        ``J``, ``G``, ``S̃_n`` and ``V_n``.

    Raises
    ------
    ValueError
        If ``cells`` is not a non-negative integer or ``output_matrix`` has not ``p`` columns.

    Examples
    --------
    With a sensor two cells away, the relation agrees with walking the waves there:
    ``b̃_s = Ẽ² b̃_n``, ``ã_n = Ẽ² ã_s`` and ``y = M_b b̃_s + M_a ã_s`` (eq. 20):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> waves = wn.element_waves(omega, beam)
    >>> end = wn.force_boundary(waves.Y_tilde, wn.scattering.SHEAR)
    >>> rel = wn.sensor_relation(waves.Y_tilde, waves.E_tilde, end, cells=2)
    >>> a_s, u = np.array([[0.3], [-0.2]]), 1.0          # waves arriving at the sensor
    >>> E2 = wn.transition(waves.E_tilde, 2)
    >>> b_s = E2 @ (end.S @ (E2 @ a_s) + end.V * u)
    >>> blk = wn.scattering.blocks(waves.Y_tilde)
    >>> y = blk.M_b @ b_s + blk.M_a @ a_s
    >>> bool(np.allclose(rel.J @ a_s + rel.G * u, y, rtol=1e-10, atol=0))
    True
    """
    cells = check_nonnegative_int("cells", cells)  # s − n: the sensor at a node s ≥ n
    blk = blocks(Y_tilde)
    p = blk.M_b.shape[-1]
    c = np.eye(p) if output_matrix is None else np.asarray(output_matrix, dtype=complex)
    if c.ndim != 2 or c.shape[1] != p:
        raise ValueError(f"output_matrix must have shape (r, {p}), got {c.shape}")
    e_n = transition(E_tilde, cells)
    s_tilde = boundary.S @ e_n
    J = c @ (blk.M_b @ e_n @ s_tilde + blk.M_a)
    G = c @ blk.M_b @ e_n @ boundary.V
    return SensorRelation(J=J, G=G, S_tilde=s_tilde, V=boundary.V)


# ----------------------------------------------------------------------------------------------
# The free end of section 4 and its comparison with the continuous beam
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FreeEndRelations:
    """The free-end relations of eqs. (33)–(36) as frequency-response data.

    ``b̃_0 = S ã_0 + V u`` and ``y_0 = J ã_0 + G u`` with ``u`` a shear force at node 0 (the
    paper's ``[0 1]ᵀ`` of eq. 34 is :data:`SHEAR` in the package ordering ``[V, M]``), all in
    the real-Jordan basis with eigenvectors scaled to ``y = 1``.

    Parameters
    ----------
    omega : ndarray, shape (nf,)
        Angular frequencies [rad/s].
    S : ndarray, shape (nf, 2, 2)
        ``S0`` of eq. (34), dimensionless.
    V : ndarray, shape (nf, 2)
        ``V0`` of eq. (34) [m/N]: with eigenvectors scaled to ``y = 1`` the wave amplitudes
        carry the unit of ``y`` (m).
    J : ndarray, shape (nf, 2)
        ``J`` of eq. (36), dimensionless (m of ``y`` per m of amplitude).
    G : ndarray, shape (nf,)
        ``G`` of eq. (36) [m/N], the end receptance of the semi-infinite element chain.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> rel = wn.free_end_relations(2 * np.pi * np.array([10.0, 100.0]), beam)
    >>> rel.S.shape, rel.V.shape, rel.J.shape, rel.G.shape
    ((2, 2, 2), (2, 2), (2, 2), (2,))
    >>> sorted(rel.columns())
    ['G', 'J1', 'J2', 'S11', 'S12', 'S21', 'S22', 'V1', 'V2']
    """

    omega: NDArray[np.float64]
    S: NDArray[np.complex128]
    V: NDArray[np.complex128]
    J: NDArray[np.complex128]
    G: NDArray[np.complex128]

    def columns(self) -> dict[str, NDArray[np.complex128]]:
        """The nine entries by name, the columns of ``data/fig5_scattering.csv`` (eqs. 33–36).

        Returns
        -------
        dict of str to ndarray
            ``S11``, ``S12``, ``S21``, ``S22``, ``V1``, ``V2``, ``J1``, ``J2``, ``G``, each
            complex of shape ``(nf,)``.
        """
        return {
            "S11": self.S[:, 0, 0], "S12": self.S[:, 0, 1],
            "S21": self.S[:, 1, 0], "S22": self.S[:, 1, 1],
            "V1": self.V[:, 0], "V2": self.V[:, 1],
            "J1": self.J[:, 0], "J2": self.J[:, 1],
            "G": self.G,
        }


def free_end_relations(omega: ArrayLike, beam: BeamParameters) -> FreeEndRelations:
    """``S0, V0`` (eqs. 33–34) and ``J, G`` (eqs. 35–36) of a free end driven by a shear force.

    The end node is the left node of an element of ``beam`` (the paper models the free end as
    a beam element); the sensor is the collocated displacement ``y_0`` (``s = n``,
    ``C = [1 0]``).

    Parameters
    ----------
    omega : array_like, shape (nf,)
        Angular frequencies [rad/s], positive.
    beam : BeamParameters
        The element.

    Returns
    -------
    FreeEndRelations
        ``S``, ``V``, ``J`` and ``G`` over the frequencies.

    Raises
    ------
    ValueError
        If ``omega`` is not one-dimensional or not valid frequencies.

    Examples
    --------
    At low frequency the element chain behaves like the continuous semi-infinite beam, whose
    end receptance is ``−(1 + j)/(EI k³)``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> omega = 2 * np.pi * np.array([10.0, 100.0])
    >>> rel = wn.free_end_relations(omega, beam)
    >>> continuous = -(1 + 1j) / (beam.EI * beam.wavenumber(omega) ** 3)
    >>> print(np.round(np.abs(rel.G / continuous - 1), 4))
    [0.     0.0005]
    """
    omega = as_frequencies(omega)
    if omega.ndim != 1:
        raise ValueError(f"omega must be one-dimensional, got shape {omega.shape}")
    dec = element_waves(omega, beam)
    end = force_boundary(dec.Y_tilde, SHEAR)
    rel = sensor_relation(dec.Y_tilde, dec.E_tilde, end, 0, np.array([[1.0, 0.0]]))
    return FreeEndRelations(omega=omega, S=end.S, V=end.V[..., 0], J=rel.J[..., 0, :],
                            G=rel.G[..., 0, 0])
