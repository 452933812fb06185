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

from .element import BeamParameters, as_frequencies, transfer_matrix
from .waves import Q_TILDE, Q_TILDE_INV, element_waves, transition

__all__ = [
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
    "SupportScattering",
    "support_in_waves",
    "support_scattering",
    "SHEAR",
    "MOMENT",
    "FreeEndRelations",
    "free_end_relations",
    "to_complex_waves",
    "support_propagating_coefficients",
    "propagating_band",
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
    blk = blocks(Y_tilde)
    b_in = np.asarray(input_matrix, dtype=complex)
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


def support_in_waves(Y_tilde: ArrayLike, F: ArrayLike) -> NDArray[np.complex128]:
    """``R = Ỹ⁻¹ F Ỹ`` of eq. (32): ``[b̃⁺; ã⁺] = R [b̃⁻; ã⁻]`` across a support."""
    y = np.asarray(Y_tilde, dtype=complex)
    return np.linalg.solve(y, np.asarray(F, dtype=complex) @ y)


@dataclass(frozen=True)
class SupportScattering:
    """Reflection and transmission of a support for waves arriving from either side.

    ``ã⁻ = r_left b̃⁻ + t_right_to_left ã⁺`` and ``b̃⁺ = t_left_to_right b̃⁻ + r_right ã⁺``:
    ``r_left`` reflects waves arriving from the left, ``r_right`` those from the right.
    """

    r_left: NDArray[np.complex128]
    t_left_to_right: NDArray[np.complex128]
    r_right: NDArray[np.complex128]
    t_right_to_left: NDArray[np.complex128]

    def reflection_seen_from_left(self, r_beyond: ArrayLike) -> NDArray[np.complex128]:
        """Reflection ``ã⁻ = R b̃⁻`` of the support backed by ``ã⁺ = r_beyond b̃⁺``.

        Redheffer star product: ``R = r_left + t_rl r_beyond (I − r_right r_beyond)⁻¹ t_lr``.
        """
        r_b = np.asarray(r_beyond, dtype=complex)
        p = r_b.shape[-1]
        inner = np.linalg.solve(np.eye(p) - self.r_right @ r_b, self.t_left_to_right)
        return self.r_left + self.t_right_to_left @ r_b @ inner

    def transmitted(self, r_beyond: ArrayLike) -> NDArray[np.complex128]:
        """``b̃⁺ = X b̃⁻`` for the support backed by ``r_beyond``: ``X = (I − r_r r_b)⁻¹ t_lr``."""
        r_b = np.asarray(r_beyond, dtype=complex)
        p = r_b.shape[-1]
        return np.linalg.solve(np.eye(p) - self.r_right @ r_b, self.t_left_to_right)


def support_scattering(Y_tilde: ArrayLike, F: ArrayLike) -> SupportScattering:
    """Reflection and transmission matrices of one support from ``R`` (eq. 32)."""
    R = support_in_waves(Y_tilde, F)
    p = R.shape[-1] // 2
    r11, r12, r21, r22 = R[..., :p, :p], R[..., :p, p:], R[..., p:, :p], R[..., p:, p:]
    t_rl = np.linalg.inv(r22)
    r_left = -t_rl @ r21
    return SupportScattering(r_left=r_left, t_left_to_right=r11 + r12 @ r_left,
                             r_right=r12 @ t_rl, t_right_to_left=t_rl)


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


def to_complex_waves(M_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Move a ``(..., 2, 2)`` wave relation from the real-Jordan to the complex basis.

    ``b = Q̃ b̃`` (eq. 12), so a relation ``b̃_out = M̃ b̃_in`` becomes ``M = Q̃ M̃ Q̃⁻¹``; index
    0 is then the propagating wave (``λ1``), index 1 the evanescent one (``λ2``).
    """
    return Q_TILDE @ np.asarray(M_tilde, dtype=complex) @ Q_TILDE_INV


def support_propagating_coefficients(Y_tilde: ArrayLike, F: ArrayLike
                                     ) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Reflection ``r`` and transmission ``t`` of the propagating wave at a support (eq. 32).

    A unit propagating wave ``b_1 = 1`` arriving from the left (no evanescent part) leaves
    the support as ``a_1 = r`` (reflected, propagating) and ``b_1⁺ = t`` (transmitted,
    propagating); the evanescent waves it also excites carry no power.  Both are the
    ``(0, 0)`` entries of :func:`to_complex_waves` applied to ``r_left`` and
    ``t_left_to_right`` of :func:`support_scattering`.  The support is symmetric, so waves
    arriving from the right see the same coefficients.

    Returns
    -------
    r, t : ndarray, shape (...)
    """
    sc = support_scattering(Y_tilde, F)
    return to_complex_waves(sc.r_left)[..., 0, 0], to_complex_waves(sc.t_left_to_right)[..., 0, 0]


def propagating_band(omega: ArrayLike, beam: BeamParameters, tolerance: float = 1e-6
                     ) -> NDArray[np.bool_]:
    """``True`` where the undamped element carries a propagating wave (``|λ1| = 1``).

    Evaluated on the element with ``ε = 0``: outside this band (the element's stop bands,
    where ``λ1`` and ``λ2`` are both evanescent) a "propagating-wave" reflection or
    transmission coefficient has no meaning.
    """
    omega = as_frequencies(omega)
    undamped = BeamParameters(beam.EI, beam.rhoA, beam.length, 0.0)
    lam = np.linalg.eigvals(transfer_matrix(omega, undamped))
    return np.any(np.abs(np.abs(lam) - 1.0) < tolerance, axis=-1)
