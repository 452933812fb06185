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

from .waves import transition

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
