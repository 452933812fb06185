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
node kept, is :mod:`wavenb.structures.fe_cells`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._memory import map_chunks
from .._validation import as_frequencies, check_instance, check_positive_int
from ..conventions import time_averaged_power
from ..model.fe_cell import FECell
from ..scattering.boundaries import SensorRelation, force_boundary, sensor_relation
from ..scattering.general import (
    GeneralTwoPort,
    cell_two_port,
    clamped_load,
    junction_two_port,
    star_general,
    star_power_general,
    terminate_general,
)
from ..scattering.twoport import repeat_product
from ..waves.decomposition import WaveDecomposition, warn_ill_conditioned
from ..waves.general import fe_cell_balance, fe_cell_waves, frequency_plan, split_waves
from .chain import KL_SWITCH, Compensator, _compensator_values

__all__ = ["FECellChain", "FECellChainWaves"]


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
        omega = as_frequencies(omega)
        p = None if compensator is None else _compensator_values(compensator, omega)
        flat = omega.reshape(-1)
        parts = frequency_plan(self.cell, flat.size)
        done = map_chunks(_chunk_receptance, [(self, flat[part]) for part in parts], executor)
        h = np.concatenate([chunk[0] for chunk in done])
        warn_ill_conditioned(np.concatenate([chunk[1] for chunk in done]), flat)
        h = h.reshape(omega.shape)
        return h if p is None else h / (1 - p * h)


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
        self.omega = as_frequencies(omega)
        self.decomposition: WaveDecomposition = fe_cell_waves(chain.cell, self.omega)
        self._balanced = _balanced_reflection(chain, self.omega, self.decomposition)
        d, y_bal, r_hat = self._balanced
        n = chain.cell.n
        norm = np.linalg.norm(self.decomposition.Y / d[..., :, None], axis=-2)
        # Back to the amplitudes of ``decomposition.Y``: a = R b with R = N_a⁻¹ R̂ N_b.
        self.reflection = r_hat * norm[..., None, :n] / norm[..., n:, None]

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
    jump = np.broadcast_to(np.eye(2 * n, dtype=complex), y_bal.shape).copy()
    jump[..., n:, :n] = -cell.support_matrix() * d[..., None, :n] / d[..., n:, None]
    lam = waves.right_eigenvalues
    m = n if chain.keep == 0 else max(1, int(np.max(np.sum(np.abs(lam) >= chain.keep, -1))))
    if m == n:
        prop = cell_two_port(lam)
        repeat = star_general(junction_two_port(y_bal, jump), prop)
        whole = star_power_general(repeat, chain.n_spans - 1, prop)
        return d, y_bal, terminate_general(whole, clamped_load(y_bal))
    # The kept waves are the first m (decreasing |λ|).  Between two junctions only they
    # travel, so every star product but the junction's own acts on m × m blocks, and the
    # reflection at face 0 is zero outside them.
    kept = slice(0, m)
    prop = cell_two_port(lam[..., kept])
    junction = junction_two_port(y_bal, jump)
    repeat = star_general(GeneralTwoPort(*(block[..., kept, kept] for block in junction)), prop)
    whole = star_power_general(repeat, chain.n_spans - 1, prop)
    r_hat = np.zeros(lam.shape + (n,), complex)
    r_hat[..., kept, kept] = terminate_general(whole, clamped_load(y_bal)[..., kept, kept])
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
    uses it where the wave basis is not trusted (:data:`wavenb.structures.chain.KL_SWITCH`).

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
    support = cell.support_matrix()
    segment = (Z[..., :n, :n], Z[..., :n, n:], Z[..., n:, :n], Z[..., n:, n:])

    def join(left, right):
        a1, b1, bt1, c1 = left
        a2, b2, bt2, c2 = right
        s = c1 + a2 + support
        x = np.linalg.solve(s, np.concatenate([bt1, b2], axis=-1))
        x1, x2 = x[..., :n], x[..., n:]
        return a1 - b1 @ x1, -b1 @ x2, -bt2 @ x1, c2 - bt2 @ x2

    a = repeat_product(join, segment, segment, chain.n_spans - 1)[0]
    return np.linalg.inv(a)


def _chunk_receptance(chain: FECellChain, omega: NDArray[np.float64]
                      ) -> tuple[NDArray[np.complex128], NDArray[np.bool_]]:
    """Receptance of DOF ``left[0]`` at one chunk of frequencies, and the flags of
    ill-conditioned splits (module level, so that an executor can pickle it)."""
    waves = split_waves(chain.cell, omega)
    h = _face_receptance(chain.cell.n, *_balanced_reflection(chain, omega, waves))[..., 0, 0]
    # Where some wave barely changes over a cell (|log λ| < KL_SWITCH: cells short against
    # its wavelength and decay length) a pair λ, 1/λ nearly coalesces and the one-solve
    # pencil split loses digits (1.8e-7 at 10 Hz on the u–p pipe); there the chain is
    # condensed instead.  Small symmetric cells, split with a Newton step per eigenpair,
    # keep their waves (the condensation in double is less accurate there: 1.4e-9 against
    # 1e-9 on 64 zigzag cells).
    low = np.zeros(omega.shape, bool)
    if not chain.cell.small:
        low = np.min(np.abs(np.log(waves.right_eigenvalues)), axis=-1) < KL_SWITCH
    if np.any(low):
        h[low] = condensed_face_receptance(chain, omega[low])[..., 0, 0]
    return h, waves.ill_conditioned & ~low
