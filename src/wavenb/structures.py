"""The multispan beam of section 4: a wave model and an independent global FE model.

The structure (CONVENTIONS.md): ``N`` identical beam elements (spans) of length ``l``; node 0
is free and carries the force actuator ``u``, the displacement sensor ``y = y_0`` and the
disturbance force; nodes ``1 … N−1`` are elastic supports (``k1``, ``k2``); node ``N`` is
clamped.

:class:`MultiSpanBeam` computes forced responses from the wave relations only:

- propagation through an element by ``Ẽ`` (eq. 14),
- scattering at each support by the reflection/transmission matrices of ``R`` (eq. 32),
- reflection at the clamped end,
- the actuator end by ``S0``, ``V0`` (eqs. 33–34).

The free-end receptance needs only the reflection ``R_0`` seen at node 0.  One repeating
cell (a support followed by an element) is a wave two-port (reflections and transmissions
from both sides); the chain ``Ẽ ⋆ cell^{⋆(N−1)}`` is formed by repeated squaring with the
Redheffer star product ``⋆`` and closed by the clamped-end reflection, so the cost grows
like ``log N`` (:meth:`WaveModel.reflections`).  Every star product combines bounded
(passive) reflections and transmissions, so the result stays accurate for long chains and
high frequencies where the plain transfer-matrix product overflows.  Responses at interior
nodes (:meth:`WaveModel.node_displacements`) instead walk the chain node by node from the
clamped end towards node 0 (a Riccati recursion, cost linear in ``N``), keeping the
reflection and support transmission at every node; nothing ``(nf, N, …)``-sized is stored
otherwise.

:func:`fe_receptance` solves the assembled global FE model, used only to validate.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import check_finite, check_instance, check_positive_int
from .element import (
    PAPER_BEAM,
    PAPER_SUPPORT,
    BeamParameters,
    SupportParameters,
    as_frequencies,
    impedance,
    mass_matrix,
    stiffness_matrix,
    support_transfer_matrix,
)
from .scattering import SHEAR, blocks, clamped_right_end, force_boundary, support_scattering
from .waves import WaveDecomposition, element_waves

__all__ = [
    "MultiSpanBeam",
    "WaveModel",
    "Compensator",
    "fractional_compensator",
    "fe_receptance",
    "fe_dynamic_stiffness",
    "assemble_chain",
    "natural_frequencies",
]

Compensator = Callable[[NDArray[np.complex128]], NDArray[np.complex128]]
"""A compensator as a function of the Laplace variable ``s`` (array in, array out)."""


def fractional_compensator(gain: float, exponent: float = 1.5) -> Compensator:
    """``P(s) = g s^α`` with the principal branch (eq. 39 has ``α = 3/2``)."""
    gain = check_finite("gain", gain)
    check_finite("exponent", exponent)

    def P(s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        return gain * np.asarray(s, dtype=complex) ** exponent

    return P


@dataclass(frozen=True)
class MultiSpanBeam:
    """``n_spans`` identical elements, free at node 0, supports at 1…N−1, clamped at node N.

    Parameters
    ----------
    n_spans : int
        Number of spans ``N ≥ 1`` (the paper: 10).
    beam : BeamParameters
        The element (one span is one element).
    support : SupportParameters
        The springs at every interior node.
    """

    n_spans: int = 10
    beam: BeamParameters = field(default=PAPER_BEAM)
    support: SupportParameters = field(default=PAPER_SUPPORT)

    def __post_init__(self) -> None:
        object.__setattr__(self, "n_spans", check_positive_int("n_spans", self.n_spans))
        check_instance("beam", self.beam, BeamParameters)
        check_instance("support", self.support, SupportParameters)

    @property
    def length(self) -> float:
        """Total length ``N l`` in m."""
        return self.n_spans * self.beam.length

    def waves(self, omega: ArrayLike) -> WaveModel:
        """The wave model at the frequencies ``omega`` (rad/s)."""
        return WaveModel(self, as_frequencies(omega))

    def receptance(self, omega: ArrayLike, compensator: Compensator | None = None
                   ) -> NDArray[np.complex128]:
        """Free-end receptance ``y_0/f`` (m/N) from the wave model, open or closed loop.

        With a compensator ``P``, the force at node 0 is ``u = P y_0 + f`` (Figure 6).
        """
        return self.waves(omega).receptance(compensator)


class WaveModel:
    """Wave relations of a :class:`MultiSpanBeam` at a set of frequencies."""

    def __init__(self, structure: MultiSpanBeam, omega: NDArray[np.float64]) -> None:
        self.structure = structure
        self.omega = omega

    @cached_property
    def decomposition(self) -> WaveDecomposition:
        """Waves of one element (eqs. 5–13)."""
        return element_waves(self.omega, self.structure.beam)

    @cached_property
    def _y_tilde(self) -> NDArray[np.complex128]:
        """``Ỹ`` of the decomposition, formed once."""
        return self.decomposition.Y_tilde

    @cached_property
    def _support(self):
        """Reflection and transmission of one support in wave coordinates (eq. 32)."""
        return support_scattering(self._y_tilde, support_transfer_matrix(self.structure.support))

    @cached_property
    def actuator_end(self):
        """``S0``, ``V0`` at node 0 for a shear force (eqs. 33–34)."""
        return force_boundary(self._y_tilde, SHEAR)

    def reflections(self, keep: bool = False) -> NDArray[np.complex128] | list:
        """Reflection ``ã_i = R_i b̃_i`` just right of each node, from the clamped end back.

        Returns ``R_0`` (shape ``(..., 2, 2)``); with ``keep=True`` the list
        ``[R_0, …, R_{N−1}]`` together with the list of support transmissions.

        ``R_0`` alone is computed by repeated squaring of the wave scattering matrix of one
        repeating cell (support followed by an element) with the Redheffer star product, so
        its cost grows like ``log N``; every star product combines bounded (passive)
        reflections and transmissions, so nothing overflows.  ``keep=True`` walks the chain
        node by node (a Riccati recursion, cost linear in ``N``).
        """
        if not keep:
            return self._r0
        e_t = self.decomposition.E_tilde
        r = clamped_right_end(self._y_tilde)  # at node N, left side: ã_N = r b̃_N
        supp = self._support
        kept, transmissions = [], []
        n = self.structure.n_spans
        for node in range(n - 1, -1, -1):
            r = e_t @ r @ e_t  # across element `node`: from its right end to its left end
            kept.append(r)
            if node == 0:
                break
            transmissions.append(supp.transmitted(r))
            r = supp.reflection_seen_from_left(r)
        return kept[::-1], transmissions[::-1]

    # Stacks of 2 × 2 matrices are held as (2, 2, nf) arrays (frequency last, contiguous) and
    # multiplied entry by entry: for such tiny matrices this is ~30× faster than np.matmul
    # or np.linalg.solve on (nf, 2, 2) stacks.

    @staticmethod
    def _mm2(a: NDArray[np.complex128], b: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """``a @ b`` for ``(r, 2, ...)`` and ``(2, m, ...)`` stacks (inner dimension 2)."""
        out = np.empty((a.shape[0], b.shape[1]) + np.broadcast_shapes(a.shape[2:], b.shape[2:]),
                       dtype=complex)
        for i in range(a.shape[0]):
            for k in range(b.shape[1]):
                np.multiply(a[i, 0], b[0, k], out=out[i, k])
                out[i, k] += a[i, 1] * b[1, k]
        return out

    @staticmethod
    def _inv2(a: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """Inverse of ``(2, 2, ...)`` stacks of ``2 × 2`` matrices by the adjugate."""
        out = np.empty_like(a)
        inv_det = 1.0 / (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0])
        np.multiply(a[1, 1], inv_det, out=out[0, 0])
        np.multiply(a[0, 0], inv_det, out=out[1, 1])
        np.multiply(a[0, 1], -inv_det, out=out[0, 1])
        np.multiply(a[1, 0], -inv_det, out=out[1, 0])
        return out

    @classmethod
    def _one_minus(cls, a: NDArray[np.complex128], b: NDArray[np.complex128]
                   ) -> NDArray[np.complex128]:
        """``(I − a b)⁻¹`` for ``(2, 2, ...)`` stacks."""
        m = cls._mm2(a, b)
        np.negative(m, out=m)
        m[0, 0] += 1.0
        m[1, 1] += 1.0
        return cls._inv2(m)

    @classmethod
    def _star(cls, left: tuple, right: tuple) -> tuple:
        """Redheffer star product of two wave two-ports ``(r_l, t_lr, r_r, t_rl)``.

        Each two-port relates ``ã_L = r_l b̃_L + t_rl ã_R`` and ``b̃_R = t_lr b̃_L + r_r ã_R``
        (the convention of :class:`wavenb.scattering.SupportScattering`); ``left`` lies to
        the left of ``right``.  Entries are ``(2, 2, ...)`` stacks.
        """
        mm = cls._mm2
        ra_l, ta_lr, ra_r, ta_rl = left
        rb_l, tb_lr, rb_r, tb_rl = right
        m1 = cls._one_minus(ra_r, rb_l)
        x = mm(m1, ta_lr)
        y = mm(m1, mm(ra_r, tb_rl))
        return (ra_l + mm(ta_rl, mm(rb_l, x)), mm(tb_lr, x), rb_r + mm(tb_lr, y),
                mm(ta_rl, tb_rl + mm(rb_l, y)))

    @staticmethod
    def _stack(m: ArrayLike) -> NDArray[np.complex128]:
        """``(..., r, c)`` → contiguous ``(r, c, ...)``."""
        return np.ascontiguousarray(np.moveaxis(np.asarray(m, dtype=complex), (-2, -1), (0, 1)))

    @cached_property
    def _r0(self) -> NDArray[np.complex128]:
        """``R_0`` as ``(..., 2, 2)``."""
        return np.moveaxis(self._r0_stacked, (0, 1), (-2, -1))

    @cached_property
    def _r0_stacked(self) -> NDArray[np.complex128]:
        """``R_0 = Ẽ ⋆ (support ⋆ Ẽ)^{⋆(N−1)} ⋆ r_clamped``, by repeated squaring, ``(2, 2, ...)``.
        """
        stack, mm = self._stack, self._mm2
        dec = self.decomposition
        yt = self._y_tilde
        e_t = stack(dec.E_tilde)
        zero = np.zeros_like(e_t)
        element = (zero, e_t, zero, e_t)  # no reflection; Ẽ both ways (eq. 14)
        supp = self._support
        cell = self._star((stack(supp.r_left), stack(supp.t_left_to_right),
                           stack(supp.r_right), stack(supp.t_right_to_left)), element)
        chain = element
        k = self.structure.n_spans - 1
        while k:
            if k & 1:
                chain = self._star(chain, cell)
            k >>= 1
            if k:
                cell = self._star(cell, cell)
        r_l, t_lr, r_r, t_rl = chain
        # Clamped end (q = 0) at node N, left side: ã_N = r b̃_N with r = −M_a⁻¹ M_b.
        blk = blocks(yt)
        load = -mm(self._inv2(stack(blk.M_a)), stack(blk.M_b))
        return r_l + mm(t_rl, mm(load, mm(self._one_minus(r_r, load), t_lr)))

    @cached_property
    def _open_loop(self) -> tuple:
        """``b̃_0``, ``ã_0`` (shape ``(..., 2)``) and ``y_0`` per unit force ``u`` at node 0.

        ``b̃_0 = S0 ã_0 + V0 u`` (eq. 33) with ``ã_0 = R_0 b̃_0`` gives
        ``b̃_0 = (I − S0 R_0)⁻¹ V0 u``.
        """
        stack, mm = self._stack, self._mm2
        r0 = self._r0_stacked
        end = self.actuator_end
        blk = blocks(self._y_tilde)
        b_unit = mm(self._one_minus(stack(end.S), r0), stack(end.V))  # (2, 1, ...)
        a_unit = mm(r0, b_unit)
        h = (mm(stack(blk.M_b[..., :1, :]), b_unit) + mm(stack(blk.M_a[..., :1, :]), a_unit))
        return (np.moveaxis(b_unit[:, 0], 0, -1), np.moveaxis(a_unit[:, 0], 0, -1), h[0, 0])

    def _node0_waves(self, compensator: Compensator | None):
        """Waves at node 0 for a unit disturbance force, open or closed loop."""
        b_open, a_open, h = self._open_loop
        if compensator is None:
            scale = np.ones_like(h)
        else:
            p = np.asarray(compensator(1j * self.omega), dtype=complex)
            scale = 1.0 / (1.0 - h * p)  # u = f / (1 − H P)
        return b_open * scale[..., None], a_open * scale[..., None], h * scale

    def receptance(self, compensator: Compensator | None = None) -> NDArray[np.complex128]:
        """``y_0/f`` at node 0 (m/N); closed loop ``u = P y_0 + f`` if a compensator is given."""
        return self._node0_waves(compensator)[2]

    def node_displacements(self, nodes: Sequence[int] | None = None,
                           compensator: Compensator | None = None) -> NDArray[np.complex128]:
        """Displacements ``q = [y, θ]`` at ``nodes`` per unit force at node 0, ``(nf, len, 2)``.

        Walks the right-going waves from node 0 through every element and support with the
        stored reflections; memory ``O(nf · max(nodes))``.
        """
        n = self.structure.n_spans
        nodes = list(range(n + 1)) if nodes is None else [int(k) for k in nodes]
        for k in nodes:
            if not 0 <= k <= n:
                raise ValueError(f"node {k} is outside the structure (0 … {n})")
        blk = blocks(self._y_tilde)
        e_t = self.decomposition.E_tilde
        reflections, transmissions = self.reflections(keep=True)
        b, _, _ = self._node0_waves(compensator)
        out = np.zeros(self.omega.shape + (len(nodes), 2), dtype=complex)
        last = max(nodes)
        for node in range(last + 1):
            if node == n:
                q = np.zeros(self.omega.shape + (2,), dtype=complex)
            else:
                a = (reflections[node] @ b[..., None])[..., 0]
                q = (blk.M_b @ b[..., None] + blk.M_a @ a[..., None])[..., 0]
            for j, k in enumerate(nodes):
                if k == node:
                    out[..., j, :] = q
            if node < n - 1:
                b = (e_t @ b[..., None])[..., 0]  # to the left side of node+1
                b = (transmissions[node] @ b[..., None])[..., 0]  # across support node+1
        return out


def fe_dynamic_stiffness(structure: MultiSpanBeam, omega: ArrayLike) -> NDArray[np.complex128]:
    """Assembled global dynamic stiffness of the free dofs, ``(..., 2N, 2N)`` (dense).

    Dofs ``[y_0, θ_0, …, y_{N−1}, θ_{N−1}]`` (node N is clamped and removed).  The support
    springs add ``diag(k1, k2)`` at nodes ``1 … N−1``.  Built directly from the element
    impedance of eq. (2), independently of the transfer-matrix and wave machinery.
    """
    omega = as_frequencies(omega, allow_zero=True)
    return assemble_chain(impedance(omega, structure.beam), structure.n_spans,
                          (structure.support.k1, structure.support.k2))


def assemble_chain(element: NDArray, n_elements: int,
                   springs: tuple[float, float] | None = None, spring_stride: int = 1,
                   clamp_end: bool = True) -> NDArray:
    """Add a ``(..., 4, 4)`` element matrix over a chain of ``n_elements`` equal elements.

    Dofs ``[y_0, θ_0, …, y_n, θ_n]``.  ``springs = (k1, k2)`` are added at every
    ``spring_stride``-th interior node (``spring_stride``, ``2·spring_stride``, … ``< n``);
    with ``clamp_end`` the last node's dofs are removed (clamped).  Shape
    ``(..., 2n + 2, 2n + 2)``, or ``(..., 2n, 2n)`` when clamped.
    """
    n = int(n_elements)
    glob = np.zeros(element.shape[:-2] + (2 * n + 2, 2 * n + 2), dtype=element.dtype)
    for e in range(n):
        glob[..., 2 * e: 2 * e + 4, 2 * e: 2 * e + 4] += element
    if springs is not None:
        values = np.array(springs, dtype=float)
        for node in range(spring_stride, n, spring_stride):
            idx = np.arange(2 * node, 2 * node + 2)
            glob[..., idx, idx] += values
    return glob[..., : 2 * n, : 2 * n] if clamp_end else glob


def fe_receptance(structure: MultiSpanBeam, omega: ArrayLike,
                  compensator: Compensator | None = None, node: int = 0
                  ) -> NDArray[np.complex128]:
    """Receptance ``y_node/f`` (force at node 0) from the global FE model, for validation.

    The compensator ``u = P y_0`` enters as a boundary impedance: ``−P(jω)`` is added to
    the ``y_0`` diagonal of the dynamic stiffness.  Dense batched solve; intended for
    ``N`` up to a few hundred (memory ``nf · (2N)²``), use chunks of ``omega`` beyond.
    """
    n = structure.n_spans
    if not 0 <= int(node) < n + 1:
        raise ValueError(f"node {node} is outside the structure (0 … {n})")
    omega = as_frequencies(omega, allow_zero=True)
    kglob = fe_dynamic_stiffness(structure, omega)
    if compensator is not None:
        kglob[..., 0, 0] -= np.asarray(compensator(1j * omega), dtype=complex)
    rhs = np.zeros(omega.shape + (2 * n, 1), dtype=complex)
    rhs[..., 0, 0] = 1.0
    if node == n:
        return np.zeros(omega.shape, dtype=complex)
    return np.linalg.solve(kglob, rhs)[..., 2 * int(node), 0]


def natural_frequencies(structure: MultiSpanBeam, count: int | None = None) -> NDArray:
    """Undamped natural frequencies (Hz) of the global FE model, ascending.

    Generalised eigenproblem ``K φ = ω² M φ`` of the assembled model (``ε`` ignored).
    """
    from scipy.linalg import eigh

    k = assemble_chain(stiffness_matrix(structure.beam, eps=0.0).real, structure.n_spans,
                       (structure.support.k1, structure.support.k2))
    m = assemble_chain(mass_matrix(structure.beam), structure.n_spans)
    w2 = eigh(k, m, eigvals_only=True)
    f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    return f if count is None else f[:count]
