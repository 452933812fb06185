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

from .._validation import as_frequencies, check_finite_array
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
    """The four ``p × p`` blocks of ``Ỹ`` (eq. 16)."""

    M_b: NDArray[np.complex128]
    M_a: NDArray[np.complex128]
    N_b: NDArray[np.complex128]
    N_a: NDArray[np.complex128]


def blocks(Y_tilde: ArrayLike) -> WaveBlocks:
    """Partition ``Ỹ`` into ``M_b, M_a, N_b, N_a`` (eq. 16)."""
    y = np.asarray(Y_tilde, dtype=complex)
    p = y.shape[-1] // 2
    return WaveBlocks(y[..., :p, :p], y[..., :p, p:], y[..., p:, :p], y[..., p:, p:])


@dataclass(frozen=True)
class BoundaryScattering:
    """``b̃ = S ã + V u`` at a left boundary (eq. 17), or ``ã = S b̃ + V u`` at a right one."""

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
    """Reflection ``b̃ = S ã`` at a free left end (``f = 0``)."""
    return force_boundary(Y_tilde, np.zeros((np.shape(Y_tilde)[-1] // 2, 0))).S


def clamped_left_end(Y_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Reflection ``b̃ = S ã`` at a clamped left end (``q = 0``): ``S = −M_b⁻¹ M_a``."""
    blk = blocks(Y_tilde)
    return -np.linalg.solve(blk.M_b, blk.M_a)


def free_right_end(Y_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Reflection ``ã = R b̃`` at a free right end (``f = 0``): ``R = −N_a⁻¹ N_b``."""
    blk = blocks(Y_tilde)
    return -np.linalg.solve(blk.N_a, blk.N_b)


def clamped_right_end(Y_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Reflection ``ã = R b̃`` at a clamped right end (``q = 0``): ``R = −M_a⁻¹ M_b``."""
    blk = blocks(Y_tilde)
    return -np.linalg.solve(blk.M_a, blk.M_b)


@dataclass(frozen=True)
class SensorRelation:
    """``y = J ã_s + G u`` (eq. 21), with the scattering ``b̃_n = S̃ ã_s + V u`` of eq. (23)."""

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
    """
    if int(cells) != cells or cells < 0:
        raise ValueError(f"the sensor must be at a node s ≥ n, got s − n = {cells!r}")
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

    Attributes
    ----------
    omega : ndarray, shape (nf,)
        Angular frequencies [rad/s].
    S : ndarray, shape (nf, 2, 2)
        ``S0`` of eq. (34).
    V : ndarray, shape (nf, 2)
        ``V0`` of eq. (34) [1/N].
    J : ndarray, shape (nf, 2)
        ``J`` of eq. (36) [m].
    G : ndarray, shape (nf,)
        ``G`` of eq. (36) [m/N], the end receptance of the semi-infinite element chain.
    """

    omega: NDArray[np.float64]
    S: NDArray[np.complex128]
    V: NDArray[np.complex128]
    J: NDArray[np.complex128]
    G: NDArray[np.complex128]

    def columns(self) -> dict[str, NDArray[np.complex128]]:
        """The nine entries by name (``S11 … S22, V1, V2, J1, J2, G``), each shape ``(nf,)``."""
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
    """
    omega = as_frequencies(omega)
    if omega.ndim != 1:
        raise ValueError(f"omega must be one-dimensional, got shape {omega.shape}")
    dec = element_waves(omega, beam)
    end = force_boundary(dec.Y_tilde, SHEAR)
    rel = sensor_relation(dec.Y_tilde, dec.E_tilde, end, 0, np.array([[1.0, 0.0]]))
    return FreeEndRelations(omega=omega, S=end.S, V=end.V[..., 0], J=rel.J[..., 0, :],
                            G=rel.G[..., 0, 0])
