"""A chain of ``N`` identical general FE cells, solved by waves alone (eqs. 5–22, any ``n``).

The structure: ``N`` copies of an :class:`~wavenb.model.FECell`; the left face of the first
cell (face 0) is free and carries the actuators and sensors, the cell's ``support`` acts at
the interior junctions (faces ``1 … N−1``), and the right face of the last cell (face ``N``)
is clamped.  The waves of one cell (:func:`wavenb.fe_cell_waves`) propagate by ``E``
(eq. 14), scatter at each junction (:func:`wavenb.scattering.junction_two_port`) and reflect at the
clamped end; the chain ``cell ⋆ (junction ⋆ cell)^{⋆(N−1)}`` is formed by repeated squaring
of the Redheffer star product, so the cost grows like ``log N``.  At face 0 the reflection
``ã_0 = R_0 b̃_0`` closes the wave relations: with ``[q; f] = Y [b; a]`` (blocks
``M_b, M_a, N_b, N_a`` of eq. 16),

.. math:: q_0 = (M_b + M_a R_0)(N_b + N_a R_0)^{-1} f_0 = H f_0,

the ``n × n`` receptance of the free face.  The independent global FE of the same chain, every
node kept, is :mod:`wavenb.structures.fe`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._memory import map_chunks
from .._validation import (
    as_frequencies,
    check_finite_array,
    check_instance,
    check_nonnegative_int,
    check_positive_int,
)
from ..conventions import time_averaged_power
from ..model.fe_cell import FECell
from ..model.parameters import BeamParameters
from ..scattering.boundaries import (
    SensorRelation,
    clamped_right_end,
    force_boundary,
    sensor_relation,
)
from ..scattering.twoport import (
    TwoPort,
    cell_two_port,
    junction_two_port,
    repeat_product,
    star,
    terminate,
)
from ..waves.decomposition import WaveDecomposition, warn_ill_conditioned
from ..waves.general import fe_cell_balance, fe_cell_waves, frequency_plan, split_waves

__all__ = ["FECellChain", "FECellChainWaves", "KL_SWITCH", "low_frequency_mask"]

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
"""Smallest ``|log λ|`` over a cell (``kl`` of a beam span) at which a chain is solved by
waves; below it the chain is condensed face by face (:func:`condensed_face_receptance`).

For the beam (:func:`low_frequency_mask`, which raises it for stiff supports), measured
against a 30-digit FE reference (10 spans, spans of 1e-4 m … 1e3 m, loss factor 1e-7,
supports from none to ``k1 = 1e12 N/m`` or ``k2 = 1e12 N m/rad``): the wave model's relative
error first exceeds 1e-8 at ``kl ≈ 3e-3`` without supports, and at about ``0.045 κ1^{1/4}``
and ``0.013 κ2^{1/3}`` with stiff ones; the switch sits a factor 2–20 above those.  For
large or unsymmetric cells (one pencil solve) the same threshold on ``min |log λ|`` keeps the
u–p pipe's 10-cell chain within 1e-14 of the global FE at 10 Hz (1.8e-7 by waves alone).
"""


def low_frequency_mask(omega: ArrayLike, beam: BeamParameters, support: ArrayLike
                       ) -> NDArray[np.bool_]:
    """Where a chain of beam spans is condensed rather than solved by waves.

    The wave split degenerates as ``kl → 0`` (its four eigenvalues merge at 1), and the
    support matrix of eq. (30) in balanced wave coordinates grows like ``κ1/(kl)³`` and
    ``κ2/(kl)``, with ``κ1 = k1 l³/EI`` and ``κ2 = k2 l/EI``.  The waves are used where

    .. math:: kl \\ge \\mathrm{KL\\_SWITCH} \\cdot \\max(1,\\ 2 κ_1^{1/4},\\ 2 κ_2^{1/3}),

    with ``k`` the continuous wavenumber of the (undamped) span and ``l`` its length; below
    it (and at ``ω = 0``) the exact FE condensation is used.

    Parameters
    ----------
    omega : array_like
        Angular frequencies (rad/s), ``ω ≥ 0``.
    beam : BeamParameters
        The span (its length is ``l``).
    support : array_like, shape (2, 2)
        The junction springs ``diag(k1, k2)`` (:meth:`FECell.support_matrix`).

    Returns
    -------
    ndarray of bool, shape of ``omega``
        ``True`` where the condensation is used.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb.structures.cell_chain import low_frequency_mask
    >>> beam = wn.BeamParameters(EI=1.0, rhoA=1.0, length=1.0)
    >>> low_frequency_mask(np.array([0.0, 1e-4, 1.0]), beam, np.zeros((2, 2)))
    array([ True,  True, False])
    """
    omega = as_frequencies(omega, allow_zero=True)
    check_instance("beam", beam, BeamParameters)
    k1, k2 = (float(np.real(v)) for v in np.diagonal(np.asarray(support)))
    kappa1 = k1 * beam.length**3 / beam.EI
    kappa2 = k2 * beam.length / beam.EI
    threshold = KL_SWITCH * max(1.0, 2.0 * kappa1**0.25, 2.0 * kappa2 ** (1.0 / 3.0))
    return beam.wavenumber(omega) * beam.length < threshold


@dataclass(frozen=True, eq=False)
class FECellChain:
    """``n_spans`` identical FE cells: face 0 free, supports at faces ``1 … N−1``, face ``N``
    clamped.

    Parameters
    ----------
    cell : FECell
        The repeating cell (its ``support`` acts at every interior junction).
    n_spans : int
        Number of cells ``N ≥ 1``.
    keep : float, optional
        Reduced wave basis: only the right-going waves with ``|λ| ≥ keep`` (and their
        partners) carry amplitude from one junction to the next; the others, which decay by
        more than ``1/keep`` over one cell, are taken to vanish before they reach it
        (``λ = 0``).  Each junction still scatters into every wave, but the ``log N`` star
        products act on ``m × m`` blocks, ``m`` the number kept (the most kept at any
        frequency of a chunk, the least attenuated first).  The error this makes is of the
        order of the largest ``|λ|`` dropped; ``0`` (default) keeps every wave.

    Raises
    ------
    ValueError
        If ``cell`` is not an :class:`FECell`, ``n_spans`` not a positive integer or
        ``keep`` not in ``[0, 1)``.

    Examples
    --------
    The beam element as a general cell gives the multispan beam's receptance:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> cell = wn.FECell(wn.stiffness_matrix(beam), wn.mass_matrix(beam), [0, 1], [2, 3],
    ...                  support=np.diag([1.0e5, 1.0e5]))
    >>> omega = 2 * np.pi * np.array([5.0, 50.0, 500.0])
    >>> h = wn.FECellChain(cell, 10).receptance(omega)
    >>> support = wn.SupportParameters(k1=1.0e5, k2=1.0e5)
    >>> h_beam = wn.MultiSpanBeam(10, beam, support).receptance(omega)
    >>> bool(np.allclose(h, h_beam, rtol=1e-9, atol=0))
    True
    """

    cell: FECell
    n_spans: int
    keep: float = 0.0

    def __post_init__(self) -> None:
        check_instance("cell", self.cell, FECell)
        object.__setattr__(self, "n_spans", check_positive_int("n_spans", self.n_spans))
        keep = float(self.keep)
        if not 0.0 <= keep < 1.0:
            raise ValueError(f"keep must be a modulus |λ| in [0, 1), got {self.keep!r}")
        object.__setattr__(self, "keep", keep)

    def waves(self, omega: ArrayLike) -> FECellChainWaves:
        """The wave relations of the chain at ``omega``.

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω > 0``.

        Returns
        -------
        FECellChainWaves
            Waves, reflection at face 0 and the face receptance.
        """
        return FECellChainWaves(self, omega)

    def receptance(self, omega: ArrayLike, compensator: Compensator | None = None,
                   executor=None) -> NDArray[np.complex128]:
        """Receptance ``q/f`` of DOF ``left[0]`` of face 0, open or closed loop.

        With a compensator the force on that DOF is ``u = P(s) y + f``, ``y`` its
        displacement (the beam's Figure 6 loop).  Frequencies are taken in chunks within
        the memory budget (:mod:`wavenb._memory`), so the peak memory does not grow with
        the number of frequencies.

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω > 0``.
        compensator : Compensator, optional
            ``P(s)``, called with ``s = jω``, returning values of the shape of ``omega``;
            ``None`` for the open loop.
        executor : concurrent.futures.Executor, optional
            Where the frequency chunks are computed (anything with ``submit`` returning
            futures, a ``dask.distributed.Client`` among them); default in this process.
            The numbers do not depend on it: the chunks are the same.

        Returns
        -------
        ndarray
            Complex receptance in the units of the cell (m/N for a displacement DOF).

        Raises
        ------
        ValueError
            If ``omega`` is not positive and finite, or the compensator's values are not
            finite or not of the shape of ``omega``.
        """
        omega = as_frequencies(omega, allow_zero=True)
        p = None if compensator is None else _compensator_values(compensator, omega)
        flat = omega.reshape(-1)
        parts = frequency_plan(self.cell, flat.size)
        done = map_chunks(_chunk_receptance, [(self, flat[part]) for part in parts], executor)
        h = np.concatenate([chunk[0] for chunk in done])
        _check_finite_receptance(h, flat)
        warn_ill_conditioned(np.concatenate([chunk[1] for chunk in done]), flat)
        h = h.reshape(omega.shape)
        return h if p is None else h * (1.0 / (1.0 - h * p))


def _check_finite_receptance(h: NDArray[np.complex128], omega: NDArray[np.float64]) -> None:
    if not np.all(np.isfinite(h)):
        bad = omega[~np.isfinite(h)] / (2 * np.pi)
        raise ValueError(f"omega: the receptance is not finite at f = {bad[0]:.6g} Hz "
                         f"({bad.size} frequencies): omega or the structure's parameters "
                         "(EI, rhoA, length, k1, k2) are beyond what float64 represents")


class FECellChainWaves:
    """Wave relations of an :class:`FECellChain` at a set of frequencies.

    Parameters
    ----------
    chain : FECellChain
        The structure.
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω > 0``.

    Attributes
    ----------
    decomposition : WaveDecomposition
        The ``n`` wave pairs of one cell.
    reflection : ndarray, shape (..., n, n)
        ``R_0`` with ``ã_0 = R_0 b̃_0`` at face 0 (the rest of the chain seen from it), in
        the amplitudes of ``decomposition.Y``.

    Examples
    --------
    At the free face the waves leaving the chain are ``ã = R_0 b̃``, and the face
    receptance is symmetric (reciprocity):

    >>> import numpy as np
    >>> import wavenb as wn
    >>> frame = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2, eps=1e-3)
    >>> cell = wn.zigzag_cell(frame, np.deg2rad(20.0), support=np.diag([1e6, 1e5, 1e5]))
    >>> waves = wn.FECellChain(cell, 10).waves(2 * np.pi * np.array([50.0, 500.0]))
    >>> waves.reflection.shape
    (2, 3, 3)
    >>> H = waves.face_receptance()
    >>> bool(np.allclose(H, H.swapaxes(-1, -2), rtol=0, atol=1e-9 * np.abs(H).max()))
    True
    """

    def __init__(self, chain: FECellChain, omega: ArrayLike) -> None:
        check_instance("chain", chain, FECellChain)
        self.chain = chain
        omega = as_frequencies(omega, allow_zero=True)
        self._shape = omega.shape  # a scalar ω is computed as a 1-element array
        self.omega = omega.reshape(-1) if omega.ndim == 0 else omega

    def _check_waves(self, what: str) -> None:
        if np.any(self.omega == 0):
            raise ValueError(f"omega: {what} needs ω > 0 (the wave basis has no static "
                             "limit); receptance() handles ω = 0 by condensation")

    @cached_property
    def decomposition(self) -> WaveDecomposition:
        """The ``n`` wave pairs of one cell (eqs. 5–13)."""
        self._check_waves("the wave decomposition")
        return fe_cell_waves(self.chain.cell, self.omega)

    @cached_property
    def _balanced(self) -> tuple[NDArray, NDArray, NDArray]:
        return _balanced_reflection(self.chain, self.omega, self.decomposition)

    @cached_property
    def reflection(self) -> NDArray[np.complex128]:
        """``R_0`` with ``ã_0 = R_0 b̃_0`` at face 0, in the amplitudes of ``decomposition.Y``."""
        d, y_bal, r_hat = self._balanced
        n = self.chain.cell.n
        norm = np.linalg.norm(self.decomposition.Y / d[..., :, None], axis=-2)
        # Back to the amplitudes of ``decomposition.Y``: a = R b with R = N_a⁻¹ R̂ N_b.
        return r_hat * norm[..., None, :n] / norm[..., n:, None]

    @cached_property
    def _a_priori(self) -> NDArray[np.bool_]:
        """Where the chain is condensed before any wave split (:func:`_condensed_a_priori`)."""
        return _condensed_a_priori(self.chain.cell, self.omega)

    @cached_property
    def _split(self) -> FECellChainWaves:
        """The wave relations at the frequencies split into waves: this object itself where
        none is condensed a priori, so that its split is made once."""
        low = self._a_priori
        return self if not np.any(low) else type(self)(self.chain, self.omega[~low])

    @cached_property
    def _condensed(self) -> NDArray[np.bool_]:
        """Where the chain is condensed instead of solved by waves (:attr:`method`)."""
        low = self._a_priori.copy()
        if _condenses_late(self.chain.cell) and not np.all(low):
            low[~low] = _coalescing(self._split.decomposition)
        return low

    @property
    def method(self) -> NDArray[np.str_]:
        """The method :meth:`receptance` uses at each frequency, shape of ``omega``:
        ``"waves"`` (eqs. 14–34) or ``"condensation"`` (the exact FE of the chain by faces,
        where the wave basis is not trusted: :data:`KL_SWITCH`)."""
        return np.where(self._condensed, "condensation", "waves").reshape(self._shape)

    def receptance(self, compensator: Compensator | None = None) -> NDArray[np.complex128]:
        """Receptance ``q/f`` of DOF ``left[0]`` of face 0; closed loop ``u = P y + f``.

        As :meth:`FECellChain.receptance` (waves where trusted, condensation elsewhere,
        ``ω = 0`` the static compliance), at this object's frequencies.

        Parameters
        ----------
        compensator : Compensator, optional
            ``P(s)``, called with ``s = jω``; ``None`` (default) for the open loop.

        Returns
        -------
        ndarray
            Complex receptance in the units of the cell, the shape of ``omega``.
        """
        return self.chain.receptance(self.omega.reshape(self._shape), compensator)

    def reflections(self) -> tuple[list, list]:
        """The reflection just right of every face and the transmission of every junction.

        Walks the chain face by face from the clamped end (a Riccati recursion, cost linear
        in ``N``): ``ã_i = R_i b̃_i`` just right of face ``i`` (``i = 0 … N−1``) and
        ``b̃_i = X_i b̃_i⁻`` across junction ``i`` (``i = 1 … N−1``, ``b̃_i⁻`` just left of
        it), in the balanced unit-amplitude basis of :meth:`face_receptance`.

        Returns
        -------
        R, X : list of ndarray, shape (..., n, n)
            ``[R_0, …, R_{N−1}]`` and ``[X_1, …, X_{N−1}]``.
        """
        d, y_bal, _ = self._balanced
        junction = _junction(self.chain, self.omega, d, y_bal)
        lam = self.decomposition.right_eigenvalues
        r = clamped_right_end(y_bal)
        kept, transmissions = [], []
        for face in range(self.chain.n_spans - 1, -1, -1):
            r = lam[..., :, None] * r * lam[..., None, :]  # across cell face+1, right to left
            kept.append(r)
            if face == 0:
                break
            x = np.linalg.solve(np.eye(r.shape[-1]) - junction.r_r @ r, junction.t_lr)
            transmissions.append(x)
            r = junction.r_l + junction.t_rl @ r @ x
        return kept[::-1], transmissions[::-1]

    def node_displacements(self, nodes: Sequence[int] | None = None,
                           compensator: Compensator | None = None) -> NDArray[np.complex128]:
        """Face DOFs ``q_i`` at ``nodes`` per unit force on DOF ``left[0]`` of face 0.

        Walks the right-going waves from face 0 through every cell and junction with the
        reflections of :meth:`reflections`; where the chain is condensed (:attr:`method`),
        the same walk on the condensed face stiffnesses.  Memory ``O(nf · N)``.

        Parameters
        ----------
        nodes : sequence of int, optional
            Faces ``0 … N`` (default: all of them).
        compensator : Compensator, optional
            ``P(s)`` acting on that DOF (``u = P y + f``); ``None`` (default) for the open
            loop.

        Returns
        -------
        ndarray, shape (*omega.shape, len(nodes), n)
            Complex face displacements per unit disturbance force.

        Raises
        ------
        ValueError
            If a node lies outside ``0 … N`` or the list is empty.
        """
        n_spans, n = self.chain.n_spans, self.chain.cell.n
        nodes = (list(range(n_spans + 1)) if nodes is None
                 else [check_nonnegative_int("nodes", k) for k in np.ravel(nodes).tolist()])
        if not nodes:
            raise ValueError("nodes must not be empty")
        for k in nodes:
            if not 0 <= k <= n_spans:
                raise ValueError(f"node {k} is outside the structure (0 … {n_spans})")
        low = self._condensed
        out = np.empty(self.omega.shape + (len(nodes), n), dtype=complex)
        if np.any(low):
            out[low] = _condensed_node_displacements(self.chain, self.omega[low], nodes)
        if not np.all(low):
            waves = (self._split if np.array_equal(low, self._a_priori)
                     else type(self)(self.chain, self.omega[~low]))
            out[~low] = waves._wave_node_displacements(nodes)
        if compensator is not None:
            h = out[..., nodes.index(0), 0] if 0 in nodes else self.receptance().reshape(-1)
            p = _compensator_values(compensator, self.omega)
            out = out * (1.0 / (1.0 - h * p))[..., None, None]
        return out.reshape(self._shape + out.shape[-2:])

    def _wave_node_displacements(self, nodes: list[int]) -> NDArray[np.complex128]:
        d, y_bal, _ = self._balanced
        n, n_spans = self.chain.cell.n, self.chain.n_spans
        reflections, transmissions = self.reflections()
        lam = self.decomposition.right_eigenvalues
        f0 = np.zeros(self.omega.shape + (n, 1), complex)
        f0[..., 0, 0] = 1.0 / d[..., n]
        m_b, m_a = y_bal[..., :n, :n], y_bal[..., :n, n:]
        n_b, n_a = y_bal[..., n:, :n], y_bal[..., n:, n:]
        b = np.linalg.solve(n_b + n_a @ reflections[0], f0)
        out = np.zeros(self.omega.shape + (len(nodes), n), dtype=complex)
        for face in range(max(nodes) + 1):
            if face < n_spans:
                q = d[..., :n] * ((m_b + m_a @ reflections[face]) @ b)[..., 0]
                for j, k in enumerate(nodes):
                    if k == face:
                        out[..., j, :] = q
            if face < n_spans - 1:
                b = transmissions[face] @ (lam[..., :, None] * b)
        return out

    def face_receptance(self) -> NDArray[np.complex128]:
        """``H`` with ``q_0 = H f_0`` at the free face: ``(M_b + M_a R_0)(N_b + N_a R_0)⁻¹``.

        Evaluated in the balanced, unit-amplitude basis of the chain computation and scaled
        back to the units of the cell.

        Returns
        -------
        ndarray, shape (..., n, n)
            Complex receptance matrix in face order (symmetric for a symmetric cell).
        """
        return _face_receptance(self.chain.cell.n, *self._balanced)

    def boundary(self, input_matrix: ArrayLike, output_matrix: ArrayLike,
                 basis: ArrayLike | None = None) -> SensorRelation:
        """Scattering and sensor relations at face 0 for ``p`` actuators, ``q`` sensors.

        ``b̃ = S ã + V u`` and ``y = J ã + G u`` (eqs. 16–22, collocated sensors) with
        ``f_0 = B u`` and ``y = C q_0``, from :func:`wavenb.force_boundary` and
        :func:`wavenb.sensor_relation` in the basis ``Ỹ = Y Q``.

        Parameters
        ----------
        input_matrix : array_like, shape (n, p)
            ``B``.
        output_matrix : array_like, shape (q, n)
            ``C``.
        basis : array_like, shape (2n, 2n), optional
            ``Q`` (e.g. :func:`wavenb.real_jordan_pairs`); default the identity (complex
            waves).

        Returns
        -------
        SensorRelation
            ``J``, ``G``, ``S̃`` and ``V``.
        """
        Y = self.decomposition.Y
        if basis is not None:
            Y = Y @ np.asarray(basis, dtype=complex)
        bnd = force_boundary(Y, input_matrix)
        n = self.chain.cell.n
        E = np.eye(n) * np.ones(Y.shape[:-2] + (1, 1))
        return sensor_relation(Y, E, bnd, 0, output_matrix)

    def power_weights(self, ratio: float = 0.1) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Weights that turn the complex-wave reflection into a power-normalised one.

        A wave counts as propagating where its attenuation per cell is small against its
        phase, ``|log|λ|| < ratio · |arg λ|``; its amplitude is rescaled to carry unit
        time-averaged power (:func:`wavenb.conventions.time_averaged_power`), and evanescent
        waves get weight 0.  With ``W_out = diag(√|P_b|)`` and ``W_in = diag(1/√|P_a|)``
        (propagating waves only), ``W_out D W_in`` maps unit-power incident propagating
        waves to reflected ones: ``σ̄ ≤ 1`` for a passive boundary, ``σ̄²`` the largest
        fraction of incident propagating power reflected as propagating power.

        Parameters
        ----------
        ratio : float, optional
            Attenuation-to-phase ratio below which a wave is propagating (default 0.1).

        Returns
        -------
        W_out, W_in : ndarray, shape (..., n, n)
            Diagonal weights for reflected (``b``) and incident (``a``) waves.

        Raises
        ------
        ValueError
            If the cell is not symmetric (its power flow is not defined on its DOFs).
        """
        if not self.chain.cell.symmetric:
            raise ValueError("power weights need a symmetric cell: the time-averaged power "
                             "½ Re(f · conj(jω q)) is the power only where each face force is "
                             "work-conjugate to its DOF, which a cell with unsymmetric K, M or "
                             "C (a u–p fluid–structure cell) does not guarantee")
        dec, n = self.decomposition, self.chain.cell.n
        lam = dec.right_eigenvalues
        prop = np.abs(np.log(np.abs(lam))) < ratio * np.abs(np.angle(lam))
        om = self.omega[..., None]
        power = np.abs(time_averaged_power(om, dec.Y, axis=-2))
        p_b, p_a = power[..., :n], power[..., n:]
        w_out = np.where(prop, np.sqrt(p_b), 0.0)
        w_in = np.where(prop, 1 / np.sqrt(np.where(p_a > 0, p_a, 1.0)), 0.0)
        eye = np.eye(n)
        return w_out[..., :, None] * eye, w_in[..., :, None] * eye


def _balanced_reflection(chain: FECellChain, omega: NDArray[np.float64],
                         waves: WaveDecomposition) -> tuple[NDArray, NDArray, NDArray]:
    """``(d, Ŷ, R̂)``: the balance, the unit balanced eigenvectors and the reflection
    ``ã_0 = R̂ b̃_0`` at face 0 in their amplitudes.

    In balanced coordinates (``D⁻¹ [q; f]``, :func:`fe_cell_balance`) with every wave
    amplitude normalised to a unit balanced eigenvector, no unit of the FE model and no
    wave type dominates the solves of the junction, the star products and the clamp.
    """
    cell = chain.cell
    n = cell.n
    d = fe_cell_balance(cell, omega)
    y_bal = waves.Y / d[..., :, None]
    y_bal = y_bal / np.linalg.norm(y_bal, axis=-2)[..., None, :]
    junction = _junction(chain, omega, d, y_bal)
    lam = waves.right_eigenvalues
    m = n if chain.keep == 0 else max(1, int(np.max(np.sum(np.abs(lam) >= chain.keep, -1))))
    # R_0 = cell ⋆ (junction ⋆ cell)^{⋆(N−1)} closed by the clamp.  The power is never formed:
    # each power of two of the repeating part closes the reflection so far (terminate, one in
    # place of each star product into the result), and the first cell, which reflects
    # nothing, carries it across as Λ R Λ.
    if m == n:
        repeat = star(junction, cell_two_port(lam))
        right = repeat_product(star, clamped_right_end(y_bal), repeat, chain.n_spans - 1,
                               apply=terminate)
        return d, y_bal, lam[..., :, None] * right * lam[..., None, :]
    # The kept waves are the first m (decreasing |λ|).  Between two junctions only they
    # travel, so every star product but the junction's own acts on m × m blocks, and the
    # reflection at face 0 is zero outside them.
    kept = slice(0, m)
    lam_k = lam[..., kept]
    repeat = star(TwoPort(*(block[..., kept, kept] for block in junction)),
                  cell_two_port(lam_k))
    right = repeat_product(star, clamped_right_end(y_bal)[..., kept, kept], repeat,
                           chain.n_spans - 1, apply=terminate)
    r_hat = np.zeros(lam.shape + (n,), complex)
    r_hat[..., kept, kept] = lam_k[..., :, None] * right * lam_k[..., None, :]
    return d, y_bal, r_hat


def _face_receptance(n: int, d: NDArray, y_bal: NDArray, r: NDArray) -> NDArray:
    """``H = (M_b + M_a R̂)(N_b + N_a R̂)⁻¹`` in balanced coordinates, scaled back."""
    q = y_bal[..., :n, :n] + y_bal[..., :n, n:] @ r
    f = y_bal[..., n:, :n] + y_bal[..., n:, n:] @ r
    h_bal = np.linalg.solve(f.swapaxes(-1, -2), q.swapaxes(-1, -2)).swapaxes(-1, -2)
    return d[..., :n, None] * h_bal / d[..., None, n:]


def condensed_face_receptance(chain: FECellChain, omega: ArrayLike) -> NDArray[np.complex128]:
    """``H`` with ``q_0 = H f_0`` at the free face by condensing the chain (no waves).

    A segment of cells is held as the impedance of its two end faces,
    ``[[A, B], [B̄, C]]``; two segments joined at an interior face with the support ``K_s``
    condense that face out (Schur complement, ``S = C_1 + A_2 + K_s``)::

        A = A_1 − B_1 S⁻¹ B̄_1,  B = −B_1 S⁻¹ B_2,  B̄ = −B̄_2 S⁻¹ B̄_1,  C = C_2 − B̄_2 S⁻¹ B_2,

    so ``N`` cells take ``O(log N)`` joins.  Clamping face ``N`` leaves ``f_0 = A q_0``.
    This is the exact FE of the chain organised by faces; :meth:`FECellChain.receptance`
    uses it where the wave basis is not trusted (:data:`KL_SWITCH`).

    Parameters
    ----------
    chain : FECellChain
        The structure.
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω ≥ 0``.

    Returns
    -------
    ndarray, shape (..., n, n)
        The face receptance in the units of the cell.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb.structures.cell_chain import condensed_face_receptance
    >>> cell = wn.FECell(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.zeros((2, 2)), [0], [1])
    >>> print(condensed_face_receptance(wn.FECellChain(cell, 3), np.array([0.0]))[0].real)
    [[3.]]
    """
    cell, n = chain.cell, chain.cell.n
    Z = cell.impedance(as_frequencies(omega, allow_zero=True))
    # Equilibrated: face DOF k scaled by s_k = 1/√|Z_kk + Z_n+k,n+k| (both faces alike), so
    # DOFs of different units (a translation against a rotation of a 1e-5 m span, 1e10
    # apart) do not cost the pivoted solves their digits; H = S (S A S)⁻¹ S.
    s = 1 / np.sqrt(np.abs(np.diagonal(Z[..., :n, :n], axis1=-2, axis2=-1)
                           + np.diagonal(Z[..., n:, n:], axis1=-2, axis2=-1)))
    s2 = np.concatenate([s, s], axis=-1)
    Z = s2[..., :, None] * Z * s2[..., None, :]
    support = s[..., :, None] * cell.support_matrix() * s[..., None, :]
    segment = (Z[..., :n, :n], Z[..., :n, n:], Z[..., n:, :n], Z[..., n:, n:])

    def join(left, right):
        a1, b1, bt1, c1 = left
        a2, b2, bt2, c2 = right
        s = c1 + a2 + support
        x = np.linalg.solve(s, np.concatenate([bt1, b2], axis=-1))
        x1, x2 = x[..., :n], x[..., n:]
        return a1 - b1 @ x1, -b1 @ x2, -bt2 @ x1, c2 - bt2 @ x2

    a = repeat_product(join, segment, segment, chain.n_spans - 1)[0]
    t = s / np.sqrt(np.abs(np.diagonal(a, axis1=-2, axis2=-1)))  # the whole chain's own scale
    a = (t / s)[..., :, None] * a * (t / s)[..., None, :]
    return t[..., :, None] * np.linalg.inv(a) * t[..., None, :]


def _condensed_a_priori(cell: FECell, omega: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Where a chain of ``cell`` is condensed before any wave split: ``ω = 0``, and for a
    beam span where it is short against the wavelength (:func:`low_frequency_mask`)."""
    low = omega == 0
    if cell.beam is not None:
        low |= low_frequency_mask(omega, cell.beam, cell.support_matrix())
    return low


def _condenses_late(cell: FECell) -> bool:
    """Whether a chain of ``cell`` is also condensed where its split shows coalescing waves
    (:func:`_coalescing`): a cell on the pencil route, not a beam span (whose criterion is
    known a priori) nor a small symmetric cell (whose Newton-refined waves are kept)."""
    return not cell.small and cell.beam is None


def _coalescing(waves: WaveDecomposition) -> NDArray[np.bool_]:
    """Where some wave barely changes over a cell (``|log λ| < KL_SWITCH``).

    Cells short against a wave's wavelength and decay length bring ``λ`` and ``1/λ``
    together, and the one-solve pencil split loses digits there (1.8e-7 at 10 Hz on the u–p
    pipe); such chains are condensed.  Small symmetric cells, split with a Newton step per
    eigenpair, keep their waves (the condensation in double is less accurate there: 1.4e-9
    against 1e-9 on 64 zigzag cells).
    """
    return np.min(np.abs(np.log(waves.right_eigenvalues)), axis=-1) < KL_SWITCH


def _wave_receptance(chain: FECellChain, omega: NDArray[np.float64],
                     waves: WaveDecomposition | None = None) -> NDArray[np.complex128]:
    """Receptance of DOF ``left[0]`` by waves alone at validated ``ω > 0`` (no condensation,
    no warnings; ``waves`` split here if not given): what :func:`_chunk_receptance` uses
    where the waves are trusted."""
    waves = split_waves(chain.cell, omega) if waves is None else waves
    return _face_receptance(chain.cell.n, *_balanced_reflection(chain, omega, waves))[..., 0, 0]


def _chunk_receptance(chain: FECellChain, omega: NDArray[np.float64]
                      ) -> tuple[NDArray[np.complex128], NDArray[np.bool_]]:
    """Receptance of DOF ``left[0]`` at one chunk of frequencies, and the flags of
    ill-conditioned splits (module level, so that an executor can pickle it)."""
    cell = chain.cell
    low = _condensed_a_priori(cell, omega)
    h = np.empty(omega.shape, dtype=complex)
    flagged = np.zeros(omega.shape, bool)
    if not np.all(low):
        at = np.flatnonzero(~low)
        waves = split_waves(cell, omega[at])
        h[at] = _wave_receptance(chain, omega[at], waves)
        late = _coalescing(waves) if _condenses_late(cell) else np.zeros(at.shape, bool)
        flagged[at] = waves.ill_conditioned & ~late
        low[at[late]] = True
    if np.any(low):
        h[low] = condensed_face_receptance(chain, omega[low])[..., 0, 0]
    return h, flagged


def _junction(chain: FECellChain, omega: NDArray, d: NDArray, y_bal: NDArray) -> TwoPort:
    """The support junction in the balanced unit-amplitude basis of the chain."""
    n = chain.cell.n
    jump = np.broadcast_to(np.eye(2 * n, dtype=complex), y_bal.shape).copy()
    jump[..., n:, :n] = -chain.cell.support_matrix() * d[..., None, :n] / d[..., n:, None]
    return junction_two_port(y_bal, jump)


def _condensed_node_displacements(chain: FECellChain, omega: NDArray[np.float64],
                                  nodes: Sequence[int]) -> NDArray[np.complex128]:
    """``q_i`` at faces ``nodes`` per unit force on DOF ``left[0]`` of face 0, exact FE.

    Face-by-face condensation from the clamped face ``N`` (cost linear in ``N``): with
    ``W_i`` the stiffness at face ``i`` of everything right of it (its support included,
    none at face 0), ``W_i = K_s + A − B (C + W_{i+1})⁻¹ B̄``, ``q_0 = W_0⁻¹ e_0`` and
    ``q_{i+1} = −(C + W_{i+1})⁻¹ B̄ q_i``, with the blocks ``[[A, B], [B̄, C]]`` of the cell
    impedance (:func:`condensed_face_receptance`).
    """
    cell, n_spans, n = chain.cell, chain.n_spans, chain.cell.n
    Z = cell.impedance(omega)
    a, b, bt, c = Z[..., :n, :n], Z[..., :n, n:], Z[..., n:, :n], Z[..., n:, n:]
    springs = cell.support_matrix()
    w = a + springs if n_spans > 1 else a  # W_{N−1}: no support at face 0
    steps = [None] * n_spans  # steps[i]: q_{i+1} = steps[i] q_i
    steps[n_spans - 1] = np.zeros_like(a)
    for face in range(n_spans - 2, -1, -1):
        x = -np.linalg.solve(c + w, bt)
        steps[face] = x
        w = a + b @ x + (springs if face > 0 else 0.0)
    e0 = np.zeros(omega.shape + (n, 1), complex)
    e0[..., 0, 0] = 1.0
    q = np.linalg.solve(w, e0)
    out = np.zeros(omega.shape + (len(nodes), n), dtype=complex)
    for face in range(max(nodes) + 1):
        for j, k in enumerate(nodes):
            if k == face:
                out[..., j, :] = q[..., 0]
        if face < n_spans:
            q = steps[face] @ q
    return out
