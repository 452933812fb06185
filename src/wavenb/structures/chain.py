"""The multispan beam of section 4 and chains of condensed cells, solved by waves alone.

The structure (see the README, "Conventions"): ``N`` identical beam elements (spans) of
length ``l``; node 0 is free and carries the force actuator ``u``, the displacement sensor
``y = y_0`` and the disturbance force; nodes ``1 … N−1`` are elastic supports (``k1``,
``k2``); node ``N`` is clamped.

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

Near the static limit the wave basis degenerates: as ``kl → 0`` the four eigenvalues of
``T`` (eq. 8) merge at 1 and the split into waves loses every significant digit (the
relative error of ``y_0/f`` grows roughly like ``(kl)⁻⁵``, faster with stiff supports).
There :meth:`WaveModel.receptance` switches, frequency by frequency, to the exact FE
dynamic stiffness of the chain, condensed by recursive doubling (:func:`_condensed_receptance`,
eqs. 1–2 and 28–30 only, cost ``log N``), which is stable down to and including ``ω = 0``.
The one switch criterion is :func:`low_frequency_mask`; :attr:`WaveModel.method` tells which
method each frequency used.

The independent global FE model that validates it is :mod:`wavenb.structures.fe`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import (
    as_frequencies,
    check_finite_array,
    check_instance,
    check_nonnegative_int,
    check_positive_int,
)
from ..model.cells import CondensedCell
from ..model.element import impedance
from ..model.parameters import BeamParameters, SupportParameters
from ..scattering.boundaries import BoundaryScattering, blocks, clamped_right_end
from ..scattering.supports import SupportScattering, _spring_two_port
from ..scattering.twoport import (
    TwoPort,
    inv2,
    mm2,
    one_minus,
    repeat_product,
    stack,
    star,
    terminate,
    unstack,
)
from ..waves import WaveDecomposition, cell_waves
from ..waves.decomposition import _element_waves, real_jordan_columns

__all__ = ["MultiSpanBeam", "WaveModel", "CellChain", "CellWaveModel",
           "KL_SWITCH", "low_frequency_mask"]

# The compensator u = P(s) y as this layer's annotations spell it: the public type is
# wavenb.control.Compensator, and control sits above structures (structures never imports it).
Compensator = Callable[[NDArray[np.complex128]], NDArray[np.complex128]]


def _compensator_values(compensator: Compensator, omega: NDArray[np.float64]
                        ) -> NDArray[np.complex128]:
    """``P(jω)``, checked: a callable returning finite values of the shape of ``omega``."""
    if not callable(compensator):
        raise ValueError(f"compensator must be a function of s, got {compensator!r}")
    p = check_finite_array("compensator(s)", compensator(1j * omega)).astype(complex)
    try:
        return np.broadcast_to(p, omega.shape)
    except ValueError:
        raise ValueError(f"compensator(s) must return one value per frequency, of the shape "
                         f"of omega {omega.shape}, got shape {p.shape}") from None


KL_SWITCH = 0.05
"""Span ``kl`` below which the wave basis is not trusted (with soft supports; see
:func:`low_frequency_mask`, which raises it for stiff supports).

Measured against a 30-digit FE reference (10 spans, spans of 1e-4 m … 1e3 m, loss factor
1e-7, supports from none to ``k1 = 1e12 N/m`` or ``k2 = 1e12 N m/rad``): the wave model's
relative error first exceeds 1e-8 at ``kl ≈ 3e-3`` without supports, and at about
``0.045 κ1^{1/4}`` and ``0.013 κ2^{1/3}`` with stiff ones; the switch sits a factor 2–20
above those.  (Those stiff-support figures were measured with the support scattering by a
``4 × 4`` solve; the entry-wise two-port used now keeps ``R = I − X K [M_b, M_a]`` exact in
its identity part and is more accurate there, so the switch is conservative.)
"""


def low_frequency_mask(omega: ArrayLike, beam: BeamParameters, support: SupportParameters
                       ) -> NDArray[np.bool_]:
    """Where the free-end receptance is computed by condensation rather than by waves.

    The wave split of eq. (8) degenerates as ``kl → 0`` (its four eigenvalues merge at 1),
    and the support matrix of eq. (30) in balanced wave coordinates grows like
    ``κ1/(kl)³`` and ``κ2/(kl)``, with ``κ1 = k1 l³/EI`` and ``κ2 = k2 l/EI``.  The waves
    are used where

    .. math:: kl \\ge \\mathrm{KL\\_SWITCH} \\cdot \\max(1,\\ 2 κ_1^{1/4},\\ 2 κ_2^{1/3}),

    with ``k`` the continuous wavenumber of the (undamped) span and ``l`` its length; below
    it (and at ``ω = 0``) :meth:`WaveModel.receptance` uses the exact FE condensation.

    Parameters
    ----------
    omega : array_like
        Angular frequencies (rad/s), ``ω ≥ 0``.
    beam : BeamParameters
        The span (its length is ``l``).
    support : SupportParameters
        The springs at the interior nodes.

    Returns
    -------
    ndarray of bool, shape of ``omega``
        ``True`` where the condensation is used.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import BeamParameters, SupportParameters
    >>> from wavenb.structures.chain import low_frequency_mask
    >>> beam = BeamParameters(EI=1.0, rhoA=1.0, length=1.0)
    >>> low_frequency_mask(np.array([0.0, 1e-4, 1.0]), beam, SupportParameters(0.0, 0.0))
    array([ True,  True, False])
    """
    omega = as_frequencies(omega, allow_zero=True)
    check_instance("beam", beam, BeamParameters)
    check_instance("support", support, SupportParameters)
    kappa1 = support.k1 * beam.length**3 / beam.EI
    kappa2 = support.k2 * beam.length / beam.EI
    threshold = KL_SWITCH * max(1.0, 2.0 * kappa1**0.25, 2.0 * kappa2 ** (1.0 / 3.0))
    return beam.wavenumber(omega) * beam.length < threshold


def _condensed_receptance(z: NDArray[np.complex128], support: SupportParameters,
                          n_spans: int) -> NDArray[np.complex128]:
    """``y_0/f`` of ``n_spans`` spans of impedance ``z`` by recursive doubling (exact FE).

    ``z`` (shape ``(nf, 4, 4)``, dofs ``[y, θ]`` of the span's left and right nodes) is the
    span's dynamic stiffness, eq. (2) (or the condensed cell, eq. 1).  A segment is held as
    the blocks ``[[A, B], [Bᵀ, C]]`` of its end-node dynamic stiffness; two segments joined
    at a support node with springs ``K_s = diag(k1, k2)`` condense that node out
    (Schur complement, ``S = C_1 + A_2 + K_s``)::

        A = A_1 − B_1 S⁻¹ B_1ᵀ,  B = −B_1 S⁻¹ B_2,  Bᵀ = −B_2ᵀ S⁻¹ B_1ᵀ,  C = C_2 − B_2ᵀ S⁻¹ B_2,

    so ``N`` spans take ``O(log N)`` joins, batched over frequency.  Clamping node ``N``
    leaves ``f_0 = A q_0`` and ``y_0/f = (A⁻¹)₀₀``.  Every ``S`` is the dynamic stiffness of
    a node of the structure with other nodes clamped: below the structure's first natural
    frequency it has a positive definite real part (so it is stable down to ``ω = 0``).
    """
    zs = stack(z)
    span = (zs[:2, :2], zs[:2, 2:], zs[2:, :2], zs[2:, 2:])
    k1, k2 = support.k1, support.k2

    def join(left, right):
        a1, b1, bt1, c1 = left
        a2, b2, bt2, c2 = right
        s = c1 + a2
        s[0, 0] += k1
        s[1, 1] += k2
        s_inv = inv2(s)
        x, y = mm2(s_inv, bt1), mm2(s_inv, b2)
        return a1 - mm2(b1, x), -mm2(b1, y), -mm2(bt2, x), c2 - mm2(bt2, y)

    a = repeat_product(join, span, span, n_spans - 1)[0]
    return a[1, 1] / (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0])


def _condensed_node_displacements(z: NDArray[np.complex128], support: SupportParameters,
                                  n_spans: int, nodes: Sequence[int]) -> NDArray[np.complex128]:
    """``q = [y, θ]`` at span ``nodes`` per unit force at node 0, exact FE, ``(nf, len, 2)``.

    Node-by-node condensation from the clamped node ``N`` (cost linear in ``N``): with
    ``W_i`` the stiffness at node ``i`` of everything right of it (its spring included,
    ``W_N = ∞``), ``W_i = K_s + A − B (C + W_{i+1})⁻¹ Bᵀ`` (no spring at node 0),
    ``q_0 = W_0⁻¹ [1, 0]ᵀ`` and ``q_{i+1} = −(C + W_{i+1})⁻¹ Bᵀ q_i``; the blocks are those
    of :func:`_condensed_receptance`.
    """
    zs = stack(z)
    a, b, bt, c = zs[:2, :2], zs[:2, 2:], zs[2:, :2], zs[2:, 2:]
    springs = np.zeros_like(a)
    springs[0, 0], springs[1, 1] = support.k1, support.k2
    w = a + springs if n_spans > 1 else a  # W_{N−1}: no spring at node 0
    steps = [None] * n_spans  # steps[i]: q_{i+1} = steps[i] q_i
    steps[n_spans - 1] = np.zeros_like(a)
    for node in range(n_spans - 2, -1, -1):
        x = -mm2(inv2(c + w), bt)
        steps[node] = x
        w = a + mm2(b, x) + (springs if node > 0 else 0.0)
    w_inv = inv2(w)
    q = w_inv[:, :1]  # (2, 1, nf): q_0 for f_0 = [1, 0]
    out = np.zeros(z.shape[:-2] + (len(nodes), 2), dtype=complex)
    for node in range(max(nodes) + 1):
        for j, k in enumerate(nodes):
            if k == node:
                out[..., j, :] = np.moveaxis(q[:, 0], 0, -1)
        if node < n_spans:
            q = mm2(steps[node], q)
    return out


@dataclass(frozen=True)
class MultiSpanBeam:
    """``n_spans`` identical elements, free at node 0, supports at 1…N−1, clamped at node N.

    Parameters
    ----------
    n_spans : int
        Number of spans ``N ≥ 1``.
    beam : BeamParameters
        The element (one span is one element).
    support : SupportParameters
        The springs at every interior node.

    Attributes
    ----------
    length : float
        Total length ``N l`` in m.
    mesh_element : BeamParameters
        The element of the global FE mesh (one span is one element).
    elements_per_span : int
        Elements of the FE mesh per span (1).

    Raises
    ------
    ValueError
        If ``n_spans`` is not a positive integer, or ``beam`` / ``support`` have the wrong
        type.

    Examples
    --------
    The free-end receptance from waves alone agrees with the global FE model with every node
    kept (:func:`wavenb.fe_receptance`), open loop and with a compensator ``u = P y_0``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> support = wn.SupportParameters(k1=1.0e5, k2=1.0e5)
    >>> structure = wn.MultiSpanBeam(n_spans=10, beam=beam, support=support)
    >>> print(f"{structure.length:.1f} m")
    4.0 m
    >>> omega = 2 * np.pi * np.array([5.0, 50.0, 500.0])
    >>> h = structure.receptance(omega)
    >>> bool(np.allclose(h, wn.fe_receptance(structure, omega), rtol=1e-9, atol=0))
    True
    >>> P = lambda s: -2.3e3 * s**1.5                   # u = P(s) y_0
    >>> h_closed = structure.receptance(omega, P)
    >>> bool(np.allclose(h_closed, wn.fe_receptance(structure, omega, P), rtol=1e-9, atol=0))
    True
    """

    n_spans: int
    beam: BeamParameters
    support: SupportParameters

    def __post_init__(self) -> None:
        object.__setattr__(self, "n_spans", check_positive_int("n_spans", self.n_spans))
        check_instance("beam", self.beam, BeamParameters)
        check_instance("support", self.support, SupportParameters)

    @property
    def length(self) -> float:
        """Total length ``N l`` in m."""
        return self.n_spans * self.beam.length

    @property
    def mesh_element(self) -> BeamParameters:
        """The element of the global FE mesh (one span is one element)."""
        return self.beam

    @property
    def elements_per_span(self) -> int:
        """Elements of the FE mesh per span (1)."""
        return 1

    def waves(self, omega: ArrayLike) -> WaveModel:
        """The wave model at the frequencies ``omega``.

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω > 0``.

        Returns
        -------
        WaveModel
            The wave relations of this structure at ``omega`` (computed on first use).
        """
        return WaveModel(self, omega)

    def receptance(self, omega: ArrayLike, compensator: Compensator | None = None
                   ) -> NDArray[np.complex128]:
        """Free-end receptance ``y_0/f`` (m/N) from the wave model, open or closed loop.

        With a compensator ``P``, the force at node 0 is ``u = P y_0 + f`` (Figure 6).

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω > 0``.
        compensator : Compensator, optional
            ``P(s)``, called with ``s = jω``; ``None`` (default) for the open loop.

        Returns
        -------
        ndarray
            Complex receptance in m/N, the shape of ``omega``.
        """
        return self.waves(omega).receptance(compensator)


class WaveModel:
    """Wave relations of a :class:`MultiSpanBeam` at a set of frequencies.

    The element's waves (eqs. 5–13), the support scattering (eq. 32), the clamped-end
    reflection and the actuator end (eqs. 33–34) are computed once, on first use, and
    combined with the Redheffer star product.

    Parameters
    ----------
    structure : MultiSpanBeam
        The structure.
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω > 0`` (validated here, once, for the
        whole wave path).

    Attributes
    ----------
    decomposition : WaveDecomposition
        Waves of one element.
    actuator_end : BoundaryScattering
        ``S0`` and ``V0`` at node 0 for a shear force (eqs. 33–34).

    Raises
    ------
    ValueError
        If ``omega`` is empty, complex, not finite or not positive.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> omega = 2 * np.pi * np.array([5.0, 50.0, 500.0])
    >>> model = paper.beam().waves(omega)
    >>> model.actuator_end.S.shape, model.reflections().shape
    ((3, 2, 2), (3, 2, 2))
    >>> y = model.node_displacements([0, 3])[..., 0]      # y_0 and y_3 per unit force
    >>> bool(np.allclose(y[:, 0], model.receptance(), rtol=1e-12, atol=0))
    True
    >>> fe = wn.fe_receptance(paper.beam(), omega, node=3)
    >>> bool(np.allclose(y[:, 1], fe, rtol=1e-9, atol=0))
    True
    """

    def __init__(self, structure: MultiSpanBeam, omega: ArrayLike) -> None:
        self.structure = structure
        omega = as_frequencies(omega, allow_zero=True)  # the one check of ω on the wave path
        self._shape = omega.shape  # a scalar ω is computed as a 1-element array
        self.omega = omega.reshape(-1) if omega.ndim == 0 else omega

    @cached_property
    def _low_frequency(self) -> NDArray[np.bool_]:
        """:func:`low_frequency_mask` at ``omega``: where the condensation is used."""
        return low_frequency_mask(self.omega, self.structure.beam, self.structure.support)

    @property
    def method(self) -> NDArray[np.str_]:
        """The method :meth:`receptance` uses at each frequency, shape of ``omega``.

        ``"waves"`` (eqs. 14–34) or ``"condensation"`` (the exact FE dynamic stiffness by
        recursive doubling, where the wave basis degenerates; :func:`low_frequency_mask`).
        """
        return np.where(self._low_frequency, "condensation", "waves").reshape(self._shape)

    def _span_impedance(self, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
        """Dynamic stiffness of one span (eq. 2) at validated ``omega``."""
        return impedance(omega, self.structure.beam)

    def _check_waves(self, what: str) -> None:
        if np.any(self.omega == 0):
            raise ValueError(f"omega: {what} needs ω > 0 (the wave basis has no static "
                             "limit); receptance() handles ω = 0 by condensation")

    @cached_property
    def decomposition(self) -> WaveDecomposition:
        """Waves of one element (eqs. 5–13)."""
        self._check_waves("the wave decomposition")
        return _element_waves(self.omega, self.structure.beam)

    @cached_property
    def _y_tilde(self) -> NDArray[np.complex128]:
        """``Ỹ`` of the decomposition, formed once."""
        return self.decomposition.Y_tilde

    @cached_property
    def _y_stacked(self) -> NDArray[np.complex128]:
        """``Ỹ`` as a ``(4, 4, nf)`` stack (:func:`~wavenb.scattering.twoport.stack`), formed
        straight from ``Y`` (the ``(nf, 4, 4)`` :attr:`_y_tilde` is only formed if needed)."""
        return real_jordan_columns(self.decomposition.Y, stacked=True)

    @cached_property
    def _clamped_load(self) -> NDArray[np.complex128]:
        """Clamped end (``q = 0``) at node N, left side: ``ã_N = L b̃_N``, ``L = −M_a⁻¹ M_b``,
        stacked."""
        y = self._y_stacked
        load = mm2(inv2(y[:2, 2:]), y[:2, :2])
        return np.negative(load, out=load)

    @cached_property
    def _support_stacked(self) -> TwoPort:
        """Reflection and transmission of one support in wave coordinates (eq. 32), stacked."""
        support = self.structure.support
        return _spring_two_port(self._y_stacked, self._clamped_load, support.k1, support.k2)

    @cached_property
    def _support(self) -> SupportScattering:
        """Reflection and transmission of one support in wave coordinates (eq. 32)."""
        return SupportScattering(*(unstack(m) for m in self._support_stacked))

    @cached_property
    def _actuator_end_stacked(self) -> tuple:
        """``S0 = −N_b⁻¹ N_a`` and ``V0 = N_b⁻¹ [1, 0]ᵀ`` for a shear force (eqs. 33–34),
        stacked ``(2, 2, nf)`` and ``(2, 1, nf)``."""
        y = self._y_stacked
        n_b_inv = inv2(y[2:, :2])
        s0 = mm2(n_b_inv, y[2:, 2:])
        return np.negative(s0, out=s0), n_b_inv[:, :1]  # SHEAR = [1, 0]ᵀ selects column 0

    @cached_property
    def actuator_end(self) -> BoundaryScattering:
        """``S0``, ``V0`` at node 0 for a shear force (eqs. 33–34)."""
        s0, v0 = self._actuator_end_stacked
        return BoundaryScattering(S=unstack(s0), V=unstack(v0))

    def reflections(self, keep: bool = False) -> NDArray[np.complex128] | list:
        """Reflection ``ã_i = R_i b̃_i`` just right of each node, from the clamped end back.

        ``R_0`` alone is computed by repeated squaring of the wave scattering matrix of one
        repeating cell (support followed by an element) with the Redheffer star product, so
        its cost grows like ``log N``; every star product combines bounded (passive)
        reflections and transmissions, so nothing overflows.  ``keep=True`` walks the chain
        node by node (a Riccati recursion, cost linear in ``N``).

        Parameters
        ----------
        keep : bool, optional
            ``False`` (default): only ``R_0``; ``True``: the reflection at every node and the
            transmission of every support.

        Returns
        -------
        ndarray or tuple of two lists
            ``R_0`` of shape ``(..., 2, 2)``; with ``keep=True`` the list
            ``[R_0, …, R_{N−1}]`` and the list of the ``N − 1`` support transmissions
            ``b̃`` just right of support ``i`` per ``b̃`` just left of it, each ``(..., 2, 2)``.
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

    @cached_property
    def _r0(self) -> NDArray[np.complex128]:
        """``R_0`` as ``(..., 2, 2)``."""
        return unstack(self._r0_stacked)

    @cached_property
    def _r0_stacked(self) -> NDArray[np.complex128]:
        """``R_0 = Ẽ ⋆ (support ⋆ Ẽ)^{⋆(N−1)} ⋆ r_clamped``, by repeated squaring, ``(2, 2, ...)``.
        """
        e_t = stack(self.decomposition.E_tilde)
        # An element reflects nothing and transmits Ẽ both ways (eq. 14), so a star product
        # with it needs no multiple-reflection factor: the cell (support ⋆ element) is
        # (r_l, Ẽ t_lr, Ẽ r_r Ẽ, t_rl Ẽ), and the first element maps a reflection R seen
        # at its right end to Ẽ R Ẽ at its left end.
        supp = self._support_stacked
        cell = TwoPort(supp.r_l, mm2(e_t, supp.t_lr), mm2(e_t, mm2(supp.r_r, e_t)),
                       mm2(supp.t_rl, e_t))
        # cell^{⋆(N−1)} is never formed: each power of two in it closes the reflection so far
        # (terminate), one terminate in place of each star product into the result
        right = repeat_product(star, self._clamped_load, cell, self.structure.n_spans - 1,
                               apply=terminate)
        return mm2(e_t, mm2(right, e_t))

    @cached_property
    def _open_loop(self) -> tuple:
        """``b̃_0``, ``ã_0`` (shape ``(..., 2)``) and ``y_0`` per unit force ``u`` at node 0.

        ``b̃_0 = S0 ã_0 + V0 u`` (eq. 33) with ``ã_0 = R_0 b̃_0`` gives
        ``b̃_0 = (I − S0 R_0)⁻¹ V0 u``.
        """
        r0 = self._r0_stacked
        s0, v0 = self._actuator_end_stacked
        y = self._y_stacked
        b_unit = mm2(one_minus(s0, r0), v0)  # (2, 1, ...)
        a_unit = mm2(r0, b_unit)
        h = mm2(y[:1, :2], b_unit) + mm2(y[:1, 2:], a_unit)
        return (np.moveaxis(b_unit[:, 0], 0, -1), np.moveaxis(a_unit[:, 0], 0, -1), h[0, 0])

    def _node0_waves(self, compensator: Compensator | None):
        """Waves at node 0 for a unit disturbance force, open or closed loop."""
        b_open, a_open, h = self._open_loop
        if compensator is None:
            scale = np.ones_like(h)
        else:
            p = _compensator_values(compensator, self.omega)
            scale = 1.0 / (1.0 - h * p)  # u = f / (1 − H P)
        return b_open * scale[..., None], a_open * scale[..., None], h * scale

    @cached_property
    def _open_receptance(self) -> NDArray[np.complex128]:
        """Open-loop ``y_0/f``: waves where trusted, condensation elsewhere (one mask)."""
        low = self._low_frequency
        if not np.any(low):
            h = self._open_loop[2]
        else:
            h = np.empty(self.omega.shape, dtype=complex)
            if not np.all(low):
                h[~low] = type(self)(self.structure, self.omega[~low])._open_loop[2]
            h[low] = _condensed_receptance(self._span_impedance(self.omega[low]),
                                           self.structure.support, self.structure.n_spans)
        if not np.all(np.isfinite(h)):
            bad = self.omega[~np.isfinite(h)] / (2 * np.pi)
            raise ValueError(f"omega: the receptance is not finite at f = {bad[0]:.6g} Hz "
                             f"({bad.size} frequencies): omega or the structure's parameters "
                             "(EI, rhoA, length, k1, k2) are beyond what float64 represents")
        return h

    def receptance(self, compensator: Compensator | None = None) -> NDArray[np.complex128]:
        """``y_0/f`` at node 0; closed loop ``u = P y_0 + f`` if a compensator is given.

        Computed from the waves, or by the exact FE condensation where the wave basis
        degenerates (:attr:`method`, :func:`low_frequency_mask`); ``ω = 0`` gives the static
        compliance.

        Parameters
        ----------
        compensator : Compensator, optional
            ``P(s)``, called with ``s = jω``; ``None`` (default) for the open loop.

        Returns
        -------
        ndarray
            Complex receptance in m/N, the shape of ``omega``.
        """
        h = self._open_receptance
        if compensator is not None:
            p = _compensator_values(compensator, self.omega)
            h = h * (1.0 / (1.0 - h * p))  # u = f / (1 − H P), as in _node0_waves
        return h.reshape(self._shape)

    def node_displacements(self, nodes: Sequence[int] | None = None,
                           compensator: Compensator | None = None) -> NDArray[np.complex128]:
        """Displacements ``q = [y, θ]`` at ``nodes`` per unit force at node 0, ``(nf, len, 2)``.

        Walks the right-going waves from node 0 through every element and support with the
        stored reflections; memory ``O(nf · max(nodes))``.

        Parameters
        ----------
        nodes : sequence of int, optional
            Span nodes ``0 … N`` (default: all of them).
        compensator : Compensator, optional
            ``P(s)`` acting at node 0 (``u = P y_0 + f``); ``None`` (default) for the open
            loop.

        Returns
        -------
        ndarray, shape (*omega.shape, len(nodes), 2)
            Complex ``[y, θ]`` in m/N and rad/N per unit disturbance force at node 0.

        Raises
        ------
        ValueError
            If a node lies outside ``0 … N``.
        """
        n = self.structure.n_spans
        nodes = (list(range(n + 1)) if nodes is None
                 else [check_nonnegative_int("nodes", k) for k in np.ravel(nodes).tolist()])
        if not nodes:
            raise ValueError("nodes must not be empty")
        for k in nodes:
            if not 0 <= k <= n:
                raise ValueError(f"node {k} is outside the structure (0 … {n})")
        low = self._low_frequency
        if np.any(low):  # condensation where the wave basis degenerates (low_frequency_mask)
            out = np.empty(self.omega.shape + (len(nodes), 2), dtype=complex)
            if not np.all(low):
                out[~low] = type(self)(self.structure, self.omega[~low]).node_displacements(
                    nodes, compensator)
            q = _condensed_node_displacements(self._span_impedance(self.omega[low]),
                                              self.structure.support, n, nodes)
            if compensator is not None:
                p = _compensator_values(compensator, self.omega[low])
                q = q / (1.0 - self._open_receptance[low] * p)[..., None, None]
            out[low] = q
            return out.reshape(self._shape + out.shape[-2:])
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
        return out.reshape(self._shape + out.shape[-2:])


@dataclass(frozen=True)
class CellChain:
    """The multispan beam of section 4 with every span a :class:`CondensedCell`.

    Free at node 0 (actuator, sensor, disturbance), elastic supports at span nodes
    ``1 … N−1``, clamped at node ``N``.  The wave model is :class:`WaveModel` with the
    cell's waves in place of the element's; :func:`wavenb.structures.fe.fe_receptance`
    solves the fully assembled mesh of ``N m`` elements instead (independent of
    condensation, transfer matrices and waves).

    Parameters
    ----------
    n_spans : int
        Number of spans ``N ≥ 1``.
    cell : CondensedCell
        The span model (``m`` elements).
    support : SupportParameters
        Springs at every interior span node.

    Attributes
    ----------
    beam : BeamParameters
        The span (``cell.span``).
    length : float
        Total length ``N L`` in m.
    mesh_element : BeamParameters
        The element of the global FE mesh (``span.length / m``).
    elements_per_span : int
        Elements of the FE mesh per span, ``m``.

    Raises
    ------
    ValueError
        If ``n_spans`` is not a positive integer, or ``cell`` / ``support`` have the wrong
        type.

    Examples
    --------
    Each span condensed from three elements, against the global FE mesh of thirty:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> span = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> support = wn.SupportParameters(k1=1.0e5, k2=1.0e5)
    >>> chain = wn.CellChain(10, wn.CondensedCell(span, 3), support)
    >>> chain.elements_per_span, f"{chain.mesh_element.length:.4f} m"
    (3, '0.1333 m')
    >>> omega = 2 * np.pi * np.array([5.0, 50.0, 500.0])
    >>> bool(np.allclose(chain.receptance(omega), wn.fe_receptance(chain, omega),
    ...                  rtol=1e-9, atol=0))
    True
    """

    n_spans: int
    cell: CondensedCell
    support: SupportParameters

    def __post_init__(self) -> None:
        object.__setattr__(self, "n_spans", check_positive_int("n_spans", self.n_spans))
        check_instance("cell", self.cell, CondensedCell)
        check_instance("support", self.support, SupportParameters)

    @property
    def beam(self) -> BeamParameters:
        """The span (for :class:`~wavenb.structures.WaveModel`, which reads ``.beam``)."""
        return self.cell.span

    @property
    def length(self) -> float:
        """Total length ``N L`` in m."""
        return self.n_spans * self.cell.span.length

    def waves(self, omega: ArrayLike) -> CellWaveModel:
        """The wave model at the frequencies ``omega``.

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω > 0``.

        Returns
        -------
        CellWaveModel
            The wave relations of this chain at ``omega`` (computed on first use).
        """
        return CellWaveModel(self, omega)

    def receptance(self, omega: ArrayLike, compensator: Compensator | None = None
                   ) -> NDArray[np.complex128]:
        """Free-end receptance ``y_0/f`` from the wave model; closed loop ``u = P y_0 + f``.

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω > 0``.
        compensator : Compensator, optional
            ``P(s)``, called with ``s = jω``; ``None`` (default) for the open loop.

        Returns
        -------
        ndarray
            Complex receptance in m/N, the shape of ``omega``.
        """
        return self.waves(omega).receptance(compensator)

    @property
    def mesh_element(self) -> BeamParameters:
        """The element of the global FE mesh (``span.length / m``)."""
        return self.cell.element

    @property
    def elements_per_span(self) -> int:
        """Elements of the FE mesh per span, ``m``."""
        return self.cell.elements


class CellWaveModel(WaveModel):
    """:class:`wavenb.structures.WaveModel` with the waves of a :class:`CondensedCell`.

    Parameters
    ----------
    structure : CellChain
        The chain.
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω > 0``.

    Attributes
    ----------
    decomposition : WaveDecomposition
        Waves of one condensed cell (:func:`wavenb.waves.cell_waves`).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> span = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> chain = wn.CellChain(4, wn.CondensedCell(span, 2), wn.SupportParameters(1.0e5, 1.0e5))
    >>> model = chain.waves(2 * np.pi * np.array([20.0, 200.0]))
    >>> type(model).__name__, model.decomposition.Y.shape
    ('CellWaveModel', (2, 4, 4))
    """

    structure: CellChain

    @cached_property
    def decomposition(self) -> WaveDecomposition:
        """Waves of one condensed cell (eqs. 5–13)."""
        self._check_waves("the wave decomposition")
        return cell_waves(self.structure.cell, self.omega)

    def _span_impedance(self, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
        """Condensed dynamic stiffness of one cell (eq. 1) at validated ``omega``."""
        return self.structure.cell.impedance(omega)
