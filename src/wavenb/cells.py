"""General cells: a span of ``m`` beam elements condensed to one 4×4 cell (beyond the paper).

The paper's method needs only the impedance of one *cell* between two boundary nodes
(eq. 1): any substructure whose interior nodes carry no external force can be reduced to
such a cell by dynamic condensation.  Here a span of length ``L`` is built from ``m``
Hermite elements of length ``L/m``; its global impedance

.. math:: Z_{\\text{chain}} = \\begin{bmatrix} Z_{bb} & Z_{bi} \\\\ Z_{ib} & Z_{ii} \\end{bmatrix}

(``b``: the two end nodes, ``i``: the ``m − 1`` interior nodes) is condensed to

.. math:: Z_{\\text{cell}} = Z_{bb} - Z_{bi} Z_{ii}^{-1} Z_{ib},

exactly the relation eq. (1) between the end displacements and end forces when the interior
nodes are force free.  The cell's transfer matrix (eqs. 3–4) then comes from the *symbolic*
solution of eq. (1) (:func:`wavenb.symbolic.transfer_matrix_from_impedance` applied to a
generic symmetric 4×4 matrix, lambdified once), so there is a single source of truth for
the impedance → transfer step, and the wave decomposition, scattering and multispan wave
model of :mod:`wavenb.waves`, :mod:`wavenb.scattering` and :mod:`wavenb.structures` are
reused unchanged (:class:`CellChain`).

With ``m = 1`` the cell is the paper's element; as ``m`` grows the cell converges to the
continuous Euler–Bernoulli span (:mod:`wavenb.continuous`).

State ordering ``[y, θ, V, M]`` throughout (see :mod:`wavenb.symbolic`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache, cached_property

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

from . import symbolic as sym
from ._validation import check_instance, check_positive_int
from .element import (
    PAPER_BEAM,
    PAPER_SUPPORT,
    BeamParameters,
    SupportParameters,
    as_frequencies,
    impedance,
    lambdify_matrix,
)
from .structures import Compensator, WaveModel, assemble_chain
from .waves import WaveDecomposition, decompose

__all__ = [
    "transfer_from_impedance",
    "chain_impedance",
    "condensed_impedance",
    "CondensedCell",
    "CellChain",
    "CellWaveModel",
    "cell_scaling",
    "lambda1_error",
    "AttenuationStudy",
    "peak_attenuation_study",
]


@cache
def _transfer_from_impedance_numeric():
    """Lambdify eq. (1) solved for ``T`` on a generic symmetric 4×4 impedance (cached)."""
    names = [[f"z{min(i, j)}{max(i, j)}" for j in range(4)] for i in range(4)]
    symbols = {n: sp.Symbol(n) for row in names for n in row}
    z = sp.Matrix(4, 4, lambda i, j: symbols[names[i][j]])
    t = sym.transfer_matrix_from_impedance(z)
    args = tuple(symbols[f"z{i}{j}"] for i in range(4) for j in range(i, 4))
    return lambdify_matrix(t, args)


def transfer_from_impedance(Z: ArrayLike) -> NDArray[np.complex128]:
    """Transfer matrix ``T`` of a cell from its symmetric impedance ``Z`` (eqs. 1, 3).

    ``[q_{i+1}; f_{i+1}] = T [q_i; f_i]`` where ``Z [q_i; q_{i+1}] = [f_i; −f_{i+1}]``.
    Evaluates the lambdified symbolic solution of eq. (1)
    (:func:`wavenb.symbolic.transfer_matrix_from_impedance`) for a generic symmetric
    matrix; only the upper triangle of ``Z`` is read.

    Parameters
    ----------
    Z : array_like, shape (..., 4, 4)
        Symmetric (reciprocal) cell impedance, ``z12`` invertible.

    Returns
    -------
    ndarray, shape (..., 4, 4)
    """
    z = np.asarray(Z, dtype=complex)
    if z.ndim < 2 or z.shape[-2:] != (4, 4):
        raise ValueError(f"Z must have shape (..., 4, 4), got {z.shape}")
    args = [z[..., i, j] for i in range(4) for j in range(i, 4)]
    return _transfer_from_impedance_numeric()(*args)


def _check_elements(m: object) -> int:
    return check_positive_int("the number of elements per cell", m)


def _sub_element(span: BeamParameters, m: int) -> BeamParameters:
    return BeamParameters(span.EI, span.rhoA, span.length / m, span.eps)


def chain_impedance(omega: ArrayLike, span: BeamParameters, elements: int
                    ) -> NDArray[np.complex128]:
    """Assembled impedance of ``elements`` equal elements spanning ``span.length``.

    Dofs ``[y_0, θ_0, y_1, θ_1, …, y_m, θ_m]``; shape ``(..., 2m + 2, 2m + 2)``.  Every
    element is eq. (2) with length ``span.length / elements``.
    """
    m = _check_elements(elements)
    omega = as_frequencies(omega, allow_zero=True)
    return assemble_chain(impedance(omega, _sub_element(span, m)), m, clamp_end=False)


def condensed_impedance(omega: ArrayLike, span: BeamParameters, elements: int
                        ) -> NDArray[np.complex128]:
    """Cell impedance of a span of ``elements`` elements by dynamic condensation.

    ``Z_cell = Z_bb − Z_bi Z_ii⁻¹ Z_ib`` (interior nodes force free), batched over the
    frequency axes; shape ``(..., 4, 4)`` with dofs ``[y_0, θ_0, y_m, θ_m]``, i.e. eq. (1)
    for the whole span.  Singular only at the natural frequencies of the span with both
    ends clamped (the poles of a dynamic stiffness).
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


def cell_scaling(omega: ArrayLike, span: BeamParameters) -> NDArray[np.float64]:
    """State balance ``D = diag(1, k, EI k³, EI k²)`` for the eigen-solve of a span's ``T``.

    The same balancing as :func:`wavenb.waves.element_waves` (``k`` the continuous
    wavenumber); it changes nothing but rounding.
    """
    k = span.wavenumber(omega)
    return np.stack([np.ones_like(k), k, span.EI * k**3, span.EI * k**2], axis=-1)


@dataclass(frozen=True)
class CondensedCell:
    """A span of length ``span.length`` discretised by ``elements`` Hermite elements.

    Parameters
    ----------
    span : BeamParameters
        Material and length of the whole cell (span).
    elements : int
        Number of elements ``m ≥ 1``; ``m = 1`` is the paper's element.
    """

    span: BeamParameters = field(default=PAPER_BEAM)
    elements: int = 1

    def __post_init__(self) -> None:
        check_instance("span", self.span, BeamParameters)
        object.__setattr__(self, "elements", _check_elements(self.elements))

    @property
    def element(self) -> BeamParameters:
        """One of the ``m`` elements (length ``span.length / m``)."""
        return _sub_element(self.span, self.elements)

    def impedance(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """Condensed cell impedance (eq. 1 for the span), ``(..., 4, 4)``."""
        return condensed_impedance(omega, self.span, self.elements)

    def transfer_matrix(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """Cell transfer matrix (eqs. 3–4) from the condensed impedance, ``(..., 4, 4)``."""
        return transfer_from_impedance(self.impedance(omega))

    def waves(self, omega: ArrayLike, warn: bool = True) -> WaveDecomposition:
        """Wave decomposition of the cell (eqs. 5–13)."""
        omega = as_frequencies(omega)
        return decompose(self.transfer_matrix(omega), omega=omega,
                         scale=cell_scaling(omega, self.span), warn=warn)


@dataclass(frozen=True)
class CellChain:
    """The multispan beam of section 4 with every span a :class:`CondensedCell`.

    Free at node 0 (actuator, sensor, disturbance), elastic supports at span nodes
    ``1 … N−1``, clamped at node ``N`` (CONVENTIONS.md).  The wave model is
    :class:`wavenb.structures.WaveModel` with the cell's waves in place of the element's;
    :meth:`fe_receptance` solves the fully assembled mesh of ``N m`` elements instead
    (independent of condensation, transfer matrices and waves).

    Parameters
    ----------
    n_spans : int
        Number of spans ``N ≥ 1``.
    cell : CondensedCell
        The span model (``m`` elements).
    support : SupportParameters
        Springs at every interior span node.
    """

    n_spans: int = 10
    cell: CondensedCell = field(default_factory=CondensedCell)
    support: SupportParameters = field(default=PAPER_SUPPORT)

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
        """Wave model at ``omega`` (rad/s)."""
        return CellWaveModel(self, as_frequencies(omega))

    def receptance(self, omega: ArrayLike, compensator: Compensator | None = None
                   ) -> NDArray[np.complex128]:
        """Free-end receptance ``y_0/f`` from the wave model; closed loop ``u = P y_0 + f``."""
        return self.waves(omega).receptance(compensator)

    # -- independent global FE mesh (validation) -------------------------------------------
    def fe_dynamic_stiffness(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """Assembled dynamic stiffness of the whole mesh, node ``N m`` clamped and removed.

        Dofs ``[y_0, θ_0, …, y_{Nm−1}, θ_{Nm−1}]``; springs at mesh nodes ``m, 2m, …``.
        Shape ``(..., 2Nm, 2Nm)`` (dense).
        """
        m = self.cell.elements
        omega = as_frequencies(omega, allow_zero=True)
        return assemble_chain(impedance(omega, self.cell.element), self.n_spans * m,
                              (self.support.k1, self.support.k2), spring_stride=m)

    def fe_receptance(self, omega: ArrayLike, compensator: Compensator | None = None,
                      sensor_node: int = 0, node: int = 0) -> NDArray[np.complex128]:
        """Receptance ``y_node/f`` (force at node 0) of the FE mesh, for validation.

        ``node`` and ``sensor_node`` are *span* nodes (0 … N).  The feedback
        ``u = P y_{sensor}`` acts at node 0: ``−P(jω)`` enters the dynamic stiffness in row
        ``y_0``, column ``y_{sensor}`` (an off-diagonal term when the sensor is not
        collocated).
        """
        n, m = self.n_spans, self.cell.elements
        for name, k in (("node", node), ("sensor_node", sensor_node)):
            if not 0 <= int(k) <= n:
                raise ValueError(f"{name} {k} is outside the structure (0 … {n})")
        omega = as_frequencies(omega, allow_zero=True)
        kglob = self.fe_dynamic_stiffness(omega)
        if compensator is not None and int(sensor_node) < n:
            kglob[..., 0, 2 * m * int(sensor_node)] -= np.asarray(
                compensator(1j * omega), dtype=complex)
        if int(node) == n:
            return np.zeros(omega.shape, dtype=complex)
        rhs = np.zeros(omega.shape + (kglob.shape[-1], 1), dtype=complex)
        rhs[..., 0, 0] = 1.0
        return np.linalg.solve(kglob, rhs)[..., 2 * m * int(node), 0]

    def natural_frequencies(self, count: int | None = None) -> NDArray[np.float64]:
        """Undamped natural frequencies (Hz) of the FE mesh of ``N m`` elements, ascending.

        ``K φ = ω² M φ`` with ``K`` and ``M`` assembled directly from eqs. (28)–(29) (``ε``
        ignored) — not as a difference of dynamic stiffnesses, which would lose
        ``~EI/(h³ ρA h)`` of relative precision on the mass for short elements.
        """
        from scipy.linalg import eigh

        from .element import mass_matrix, stiffness_matrix

        m = self.cell.elements
        n_el = self.n_spans * m
        el = self.cell.element
        k = assemble_chain(stiffness_matrix(el, eps=0.0).real, n_el,
                           (self.support.k1, self.support.k2), spring_stride=m)
        mass = assemble_chain(mass_matrix(el), n_el)
        w2 = eigh(0.5 * (k + k.T), 0.5 * (mass + mass.T), eigvals_only=True)
        f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
        return f if count is None else f[:count]


class CellWaveModel(WaveModel):
    """:class:`wavenb.structures.WaveModel` with the waves of a :class:`CondensedCell`."""

    structure: CellChain

    @cached_property
    def decomposition(self) -> WaveDecomposition:
        """Waves of one condensed cell (eqs. 5–13)."""
        return self.structure.cell.waves(self.omega)


# ----------------------------------------------------------------------------------------------
# Convergence towards the continuous beam and the parameter study
# ----------------------------------------------------------------------------------------------


def lambda1_error(omega: ArrayLike, span: BeamParameters, elements: int
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Error of the cell's propagating eigenvalue against the continuous ``e^{−jkl}``.

    Returns ``(|λ1 − e^{−jkL}|, −arg λ1 / Re(kL) − 1)``: the absolute eigenvalue error and
    the relative phase (wavenumber) error, ``k`` the damped continuous wavenumber
    (:func:`wavenb.continuous.wave_eigenvalues`).  The phase error is meaningful while
    ``kL < π`` for the element (below its first stop band).
    """
    from .continuous import wave_eigenvalues, wavenumber

    omega = as_frequencies(omega)
    lam1 = CondensedCell(span, elements).waves(omega, warn=False).lam1
    ref, _ = wave_eigenvalues(omega, span.complex_rigidity, span.rhoA, span.length)
    kl = wavenumber(omega, span.complex_rigidity, span.rhoA) * span.length
    return np.abs(lam1 - ref), -np.angle(lam1) / kl.real - 1.0


@dataclass(frozen=True)
class AttenuationStudy:
    """Result of :func:`peak_attenuation_study`, arrays indexed ``[k_index, n_index]``.

    Attributes
    ----------
    k_values, n_values : ndarray
        Support stiffnesses (``k1 = k2``) and span counts swept.
    open_peak, closed_peak : ndarray
        ``max |y₀/f|`` over the band, open loop (at the natural frequencies) and closed
        loop (on a log grid plus the natural frequencies) [m/N].
    attenuation_db : ndarray
        ``20 log10(open_peak / closed_peak)``.
    mode_attenuation_min_db, mode_attenuation_median_db : ndarray
        Per-mode attenuation ``20 log10 |H_open(f_r)| / |H_closed(f_r)|`` at each open-loop
        natural frequency ``f_r`` in the band: the smallest and the median over the modes.
    modes : ndarray of int
        Number of natural frequencies in the band.
    """

    k_values: NDArray[np.float64]
    n_values: NDArray[np.int64]
    open_peak: NDArray[np.float64]
    closed_peak: NDArray[np.float64]
    attenuation_db: NDArray[np.float64]
    mode_attenuation_min_db: NDArray[np.float64]
    mode_attenuation_median_db: NDArray[np.float64]
    modes: NDArray[np.int64]


def peak_attenuation_study(k_values: ArrayLike, n_values: ArrayLike, compensator: Compensator,
                           band_hz: tuple[float, float] = (1.0, 1e3),
                           beam: BeamParameters = PAPER_BEAM, grid_points: int = 400
                           ) -> AttenuationStudy:
    """Closed-loop peak attenuation of the free-end receptance over a parameter grid.

    For every support stiffness ``k1 = k2 = k`` and span count ``N`` the multispan beam of
    section 4 (:class:`wavenb.structures.MultiSpanBeam`) is evaluated, open loop at its FE
    natural frequencies in ``band_hz`` (the open-loop peaks of a lightly damped structure)
    and closed loop (``u = P y₀ + f``) on ``grid_points`` log-spaced frequencies plus the
    natural frequencies.  Each structure is one batched wave-model evaluation over all its
    frequencies; the compensator is the same for every structure (the wave design depends
    only on the actuated end cell).
    """
    from .structures import MultiSpanBeam, natural_frequencies

    ks = np.atleast_1d(np.asarray(k_values, dtype=float))
    ns = np.atleast_1d(np.asarray(n_values, dtype=int))
    lo, hi = band_hz
    grid = 2 * np.pi * np.logspace(np.log10(lo), np.log10(hi), int(grid_points))
    shape = (ks.size, ns.size)
    out = {name: np.zeros(shape) for name in ("op", "cp", "mmin", "mmed")}
    modes = np.zeros(shape, dtype=int)
    for i, k in enumerate(ks):
        for j, n in enumerate(ns):
            structure = MultiSpanBeam(int(n), beam, SupportParameters(k, k))
            fn = natural_frequencies(structure)
            fn = fn[(fn >= lo) & (fn <= hi)]
            w_modes = 2 * np.pi * fn
            omega = np.concatenate([w_modes, grid])
            wm = structure.waves(omega)
            h_open = np.abs(wm.receptance())
            h_closed = np.abs(wm.receptance(compensator))
            nm = fn.size
            modes[i, j] = nm
            out["op"][i, j] = np.max(h_open[:nm]) if nm else np.max(h_open)
            out["cp"][i, j] = np.max(h_closed)
            if nm:
                per_mode = 20 * np.log10(h_open[:nm] / h_closed[:nm])
                out["mmin"][i, j] = np.min(per_mode)
                out["mmed"][i, j] = np.median(per_mode)
            else:
                out["mmin"][i, j] = out["mmed"][i, j] = np.nan
    return AttenuationStudy(k_values=ks, n_values=ns, open_peak=out["op"], closed_peak=out["cp"],
                            attenuation_db=20 * np.log10(out["op"] / out["cp"]),
                            mode_attenuation_min_db=out["mmin"],
                            mode_attenuation_median_db=out["mmed"], modes=modes)
