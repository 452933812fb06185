"""The beam's receptance to the last digits: the banded global FE refined in double-double.

Near a lightly damped resonance the dynamic stiffness ``D = K − ω²M + jεK_e`` of the beam is
singular to within its round-off, and the wave model (:meth:`MultiSpanBeam.receptance`)
loses digits with it: at the top mode of 1000 m spans it is off by a tenth, where a plain
double FE solve of the same matrices is off by ``2e-4``.  And the dissipative part
``Im(y/f)``, which is ``ε`` times smaller than ``y/f`` away from the resonances, comes out of
any double computation with the round-off of ``y/f`` itself, so it is good to only
``u/ε ≈ 1e-9/ε`` of itself.

Here the receptance is recomputed, where the wave model's own value says it may miss
``1e-8`` (:func:`needs_refinement`), from the global FE of the same discretisation
(:func:`~wavenb.model.fe_matrices`, every node kept): ``D`` is block tridiagonal in
the ``2 × 2`` blocks of the nodes, it is factored once in double (block LU, batched over the
frequencies), and the solution is refined with residuals ``b − D x`` computed in double-double
from the exact ``D`` of the double data (:mod:`wavenb._doubledouble`: error-free products and
sums), ``x`` kept as a double-double.  Each sweep divides the error by about
``1/(cond(D) u)``, so a few sweeps give ``y/f`` — real and imaginary parts each — to the
last bit of the exact solution for the double data wherever ``cond(D) u ≲ 0.1``.  Where the
sweeps do not converge, the row is flagged with the size of the last correction (its
estimated error); where ``D`` is singular in double-double (an exact pole of an undamped
beam), it is flagged as a pole.

The cost is linear in the spans and bounded: rows are refined in batches of at most
:data:`BATCH_NODES` node-rows (memory), and only up to :data:`REFINE_MAX_SPANS` spans; beyond
it the rows that need it are flagged, not refined.

The independent check is an mpmath solve of the same FE data (the tests), which shares no
code with this module.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _doubledouble as _dd
from .._validation import as_frequencies, check_instance
from ..model.global_fe import fe_matrices
from .cell_chain import Compensator, _compensator_values
from .chain import MultiSpanBeam

__all__ = ["ResonanceAccuracyWarning", "RefinedReceptance", "needs_refinement",
           "refined_receptance", "TARGET", "WAVE_GROWTH", "REFINE_MAX_SPANS", "BATCH_NODES",
           "SWEEPS", "REFINE_BUDGET"]

TARGET = 1e-9
"""Relative accuracy aimed at (a tenth of the ``1e-8`` promised), of ``y/f`` and of each of
its parts."""

WAVE_GROWTH = 1e4
"""Error of the wave model in units of ``u κ |y/f|`` (``u`` the unit round-off, ``κ`` the
resonance amplification): measured up to about 500 (the top mode of 1000 m spans, supports
of ``1e12``), taken with a margin."""

REFINE_MAX_SPANS = 2000
"""Largest ``n_spans`` refined (the block LU is a loop over the nodes); beyond, flagged."""

REFINE_BUDGET = 2**24
"""Frequencies × spans checked on the FE in one command-line run (about 10 µs each on the
workbook's machine, so at most a few minutes): every row of a 10-span beam up to the largest
``--points``; beyond it, rows that need the refinement are flagged."""

BATCH_NODES = 2**14
"""Node-rows (frequencies × nodes) refined at once: about 60 MB of work arrays (measured
peak of a run, less the wave model's: 4 kB a node-row)."""

LAPACK_SPANS = 48
"""From this many spans on, ``D`` is factored by LAPACK's band LU frequency by frequency
rather than by the block LU batched over the frequencies (whose loop over the nodes costs
more than LAPACK's call per frequency beyond a few dozen nodes)."""

SWEEPS = 200
"""Largest number of refinement sweeps: a few where ``cond(D) u ≪ 1``; within a relative
``1e-13`` of an undamped pole each sweep gains only a fraction of a digit (the double LU is
then barely a preconditioner), and a row stops as soon as its correction stops shrinking."""



class ResonanceAccuracyWarning(UserWarning):
    """Rows of ``y/f`` that miss :data:`TARGET` (named, with their estimated error)."""


_U = 2.0**-53
_CONVERGED = 2.0**-56   # an error this small (relative) is below an eighth of a double's last bit


@dataclass(frozen=True)
class RefinedReceptance:
    """Outcome of :func:`refined_receptance`.

    Attributes
    ----------
    receptance : ndarray, complex
        ``y_0/f`` (m/N), the shape of ``omega``: refined where ``refined``, the wave model's
        value elsewhere (its real part for an undamped beam, whose ``y/f`` is real).
    refined : ndarray of bool
        Where the banded FE solve was refined.
    error : ndarray of float
        Estimated relative error of ``receptance`` (of ``|y/f|``).
    flagged : ndarray of bool
        Where the target :data:`TARGET` is not met (not converged, not refined, or a pole).
    pole : ndarray of bool
        Where ``D`` is singular to working precision (an exact pole of an undamped beam).
    """

    receptance: NDArray[np.complex128]
    refined: NDArray[np.bool_]
    error: NDArray[np.float64]
    flagged: NDArray[np.bool_]
    pole: NDArray[np.bool_]

    def warnings(self, freq_hz: ArrayLike) -> list[str]:
        """One line per kind of flag, naming the first frequencies and the estimated error."""
        freq = np.asarray(freq_hz, dtype=float).reshape(self.flagged.shape)
        lines = []
        for mask, what in ((self.pole, "at a pole of the undamped beam (the dynamic stiffness "
                                       "is singular to working precision): y/f is unbounded "
                                       "there"),
                           (self.flagged & ~self.pole, "not certified within 1e-8 of the "
                                                       "exact FE solve")):
            if not np.any(mask):
                continue
            f, err = freq[mask], self.error[mask]
            h = np.abs(self.receptance[mask])
            im = np.abs(self.receptance[mask].imag)
            im_err = np.where(im > 0, err * h / np.where(im > 0, im, 1.0), 0.0)
            shown = ", ".join(f"{x:.17g}" for x in f[:5]) + (" …" if f.size > 5 else "")
            finite = np.isfinite(err)
            bound = "" if not np.any(finite) else (
                f" (estimated relative error up to {np.max(err[finite]):.1e}, of the "
                f"imaginary part up to {np.max(im_err[finite]):.1e} of itself)")
            if np.any(mask & ~self.refined):
                bound += (f"; not refined: the refinement is limited to {REFINE_MAX_SPANS} "
                          f"spans and, on the command line, {REFINE_BUDGET:.3g} "
                          "frequencies × spans a run")
            lines.append(f"y/f at {f.size} frequencies is {what}{bound}: f = {shown} Hz")
        return lines


def needs_refinement(h_wave: ArrayLike, eps: float, sensitivity: ArrayLike | None = None
                     ) -> NDArray[np.bool_]:
    """Where the wave model's ``y/f`` may miss :data:`TARGET`, judged from its own values.

    The wave model's error is about :data:`WAVE_GROWTH` ``· u κ |y/f|``, with ``κ`` the
    resonance amplification: the sensitivity of ``y/f`` to a relative change of the stiffness
    or the mass.  It is estimated twice: with hysteretic loss ``ε > 0`` by
    ``κ ≈ |Im(y/f)| / (ε |y/f|)`` (``Im(y/f) = −ε xᴴ K_e x``, ``x`` the nodal
    displacements), and by ``sensitivity``, the measured ``|d ln(y/f) / d ln ω²|`` (which
    sees a resonance whatever carries its damping).  Both ``y/f`` and, for ``ε > 0``, its
    dissipative part ``Im(y/f)`` are checked against that error.  For an undamped beam
    (``ε = 0``) ``y/f`` is real and the wave model's imaginary part is part of its error.

    Parameters
    ----------
    h_wave : array_like
        The wave model's ``y_0/f``.
    eps : float
        The loss factor ``ε ≥ 0``.
    sensitivity : array_like, optional
        ``|d ln(y/f) / d ln ω²|`` at the same frequencies (default: not used).

    Returns
    -------
    ndarray of bool
        ``True`` where :func:`refined_receptance` should refine.

    Examples
    --------
    With ``ε = 1e-7`` the dissipative part is ``1e-7`` of ``y/f``: no double computation
    gives it to ``1e-8`` of itself, so every row is refined; an undamped row is refined where
    it is sensitive or the wave model's imaginary part (its error) is not negligible:

    >>> import numpy as np
    >>> from wavenb.structures.refine import needs_refinement
    >>> needs_refinement(np.array([1.0 - 1e-7j]), 1e-7).tolist()
    [True]
    >>> needs_refinement(np.array([1.0 + 0j, 1.0 + 0j, 1.0 + 1e-6j]), 0.0,
    ...                  sensitivity=[1.0, 1e6, 1.0]).tolist()
    [False, True, True]
    """
    h = np.asarray(h_wave, dtype=complex)
    size = np.abs(h)
    kappa = np.ones(h.shape) if sensitivity is None else np.maximum(
        1.0, np.asarray(sensitivity, dtype=float))
    if eps > 0:
        kappa = np.maximum(kappa, np.abs(h.imag) / (eps * np.where(size > 0, size, 1.0)))
    error = WAVE_GROWTH * _U * kappa * size
    if eps > 0:
        return (error > TARGET * size) | (error > TARGET * np.abs(h.imag))
    return np.maximum(error, 10.0 * np.abs(h.imag)) > TARGET * size


@dataclass(frozen=True)
class _Blocks:
    """The ``2 × 2`` node blocks of ``K``, ``M`` and ``K_e`` of a uniform beam chain.

    ``D`` is block tridiagonal: ``first`` at node 0 (free), ``inner`` at nodes ``1 … N−1``
    (two half-spans and the support), ``upper`` above the diagonal, its transpose below.
    """

    first: tuple[NDArray, NDArray, NDArray]
    inner: tuple[NDArray, NDArray, NDArray]
    upper: tuple[NDArray, NDArray, NDArray]
    eps: float


def _blocks(structure: MultiSpanBeam) -> _Blocks:
    """The node blocks from :func:`fe_matrices` of two spans (every inner node of a longer
    chain is assembled alike: the same sums, so the same doubles)."""
    fe = fe_matrices(MultiSpanBeam(min(structure.n_spans, 2), structure.beam,
                                   structure.support))
    mats = (fe.stiffness, fe.mass, fe.element_stiffness)

    def block(i: int, j: int) -> tuple[NDArray, NDArray, NDArray]:
        return tuple(np.array(m[2 * i:2 * i + 2, 2 * j:2 * j + 2]) for m in mats)

    if structure.n_spans == 1:
        zero = tuple(np.zeros((2, 2)) for _ in mats)
        return _Blocks(block(0, 0), zero, zero, fe.eps)
    return _Blocks(block(0, 0), block(1, 1), block(0, 1), fe.eps)


def _dd_block(parts: tuple[NDArray, NDArray, NDArray], eps: float, omega: NDArray
              ) -> _dd.Pair:
    """``K − ω²M + jεK_e`` of one block, ``(nf, 2, 2)``, as a complex double-double.

    Every product is exact, ``εK_e`` included: rounding it would perturb the modal damping of
    a smooth mode by far more than ``u`` (its strain energy is a small difference of the
    entries of ``K_e``), ``2e-14`` of ``y/f`` at the paper's first mode.
    """
    k, m, ke = parts
    hi, lo = _dd.dynamic_stiffness(k, m, None, omega)
    loss, loss_lo = _dd.two_prod(np.full(ke.shape, float(eps)), ke)
    return hi.real + 1j * loss, lo.real + 1j * loss_lo


def _inv2(a: NDArray) -> NDArray:
    """Inverses of ``(..., 2, 2)`` matrices (explicit; a zero determinant gives inf)."""
    det = a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
    out = np.empty_like(a)
    out[..., 0, 0], out[..., 1, 1] = a[..., 1, 1], a[..., 0, 0]
    out[..., 0, 1], out[..., 1, 0] = -a[..., 0, 1], -a[..., 1, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        return out / det[..., None, None]


class _Chain:
    """``D`` of a block-tridiagonal chain at a batch of frequencies, with its block LU.

    The residual's coefficients (each node's three blocks, in real form, split for the
    error-free products) are formed once, for every sweep.
    """

    def __init__(self, blocks: _Blocks, omega: NDArray, n: int) -> None:
        self.n = n
        first = _dd_block(blocks.first, blocks.eps, omega)
        inner = _dd_block(blocks.inner, blocks.eps, omega)
        upper = _dd_block(blocks.upper, blocks.eps, omega)
        lower = tuple(np.swapaxes(p, -1, -2) for p in upper)
        rows = omega.shape[0]
        self.rows = rows
        self.upper = upper[0]
        self.banded = n >= LAPACK_SPANS
        if self.banded:
            self._factor_banded(first[0], inner[0], upper[0], lower[0])
        else:
            # block LU in double: W_0 = D_00, W_i = D_ii − L W_{i−1}⁻¹ U, G_i = L W_{i−1}⁻¹
            self.w_inv = np.empty((rows, n, 2, 2), dtype=complex)
            self.g = np.zeros((rows, n, 2, 2), dtype=complex)
            w_inv = _inv2(first[0])
            self.w_inv[:, 0] = w_inv
            for i in range(1, n):
                g = lower[0] @ w_inv
                self.g[:, i] = g
                w_inv = _inv2(inner[0] - g @ upper[0])
                self.w_inv[:, i] = w_inv
        # coefficients (rows, n, 2 out, 3 neighbours x_{i−1}, x_i, x_{i+1}, 2 in)
        coef = []
        for part in (0, 1):
            diag = np.broadcast_to(inner[part][:, None], (rows, n, 2, 2)).copy()
            diag[:, 0] = first[part]
            low = np.broadcast_to(lower[part][:, None], (rows, n, 2, 2))
            up = np.broadcast_to(upper[part][:, None], (rows, n, 2, 2))
            coef.append(np.stack([low, diag, up], axis=3).reshape(rows, n, 2, 6))
        self.a_hi, self.a_lo = coef
        ar, ai = self.a_hi.real, self.a_hi.imag
        # Re(Dx) = Σ_j ar_j vr_j − ai_j vi_j,  Im(Dx) = Σ_j ar_j vi_j + ai_j vr_j: the
        # coefficient of each of the 12 products, for the outputs [Re_0, Re_1, Im_0, Im_1]
        self.coef = np.concatenate([np.concatenate([ar, ar], 2)[None],
                                    np.concatenate([-ai, ai], 2)[None]])
        self.coef = np.moveaxis(self.coef, -1, 0).reshape(12, rows, n, 4)  # [2 j + kind]
        self.norm = np.abs(self.a_hi).sum(axis=-1).max(axis=(1, 2))     # ‖D‖∞

    def _factor_banded(self, first: NDArray, inner: NDArray, upper: NDArray,
                       lower: NDArray) -> None:
        """LAPACK's pivoted band LU (``zgbtrf``) of ``D_hi``, row by row (a long chain: the
        loop over the nodes runs in LAPACK, the one over the frequencies here)."""
        from scipy.linalg import lapack

        rows, n = self.rows, self.n
        m = 2 * n
        ab = np.zeros((rows, 10, m), dtype=complex)   # kl = ku = 3: entry (i, j) at 6 + i − j
        for a in range(2):
            for b in range(2):
                ab[:, 6 + a - b, b::2] = inner[:, a, b, None]
                ab[:, 6 + a - b, b] = first[:, a, b]
                ab[:, 4 + a - b, 2 + b::2] = upper[:, a, b, None]
                ab[:, 8 + a - b, b:m - 2:2] = lower[:, a, b, None]
        self.lu = np.empty_like(ab)
        self.piv = np.empty((rows, m), dtype=np.int32)
        self.singular = np.zeros(rows, dtype=bool)
        for r in range(rows):
            self.lu[r], self.piv[r], info = lapack.zgbtrf(ab[r], 3, 3)
            self.singular[r] = info != 0

    def condition(self) -> NDArray[np.float64]:
        """An estimate of ``cond(D) = ‖D‖ ‖D⁻¹‖`` (∞-norms) per row, from two solves.

        ``‖D⁻¹‖`` is bounded below by ``‖D⁻¹ r‖ / ‖r‖`` for the right-hand sides ``e_0`` and
        a fixed pseudo-random ``r`` (which excites every mode, so it sees an ill-conditioned
        ``D`` even when node 0 does not move in the offending mode); the one-step estimate
        of the classical condition estimators.
        """
        rows, n = self.rows, self.n
        rng = np.random.default_rng(20261224)
        r = np.broadcast_to(rng.standard_normal((n, 2)) + 1j * rng.standard_normal((n, 2)),
                            (rows, n, 2))
        e0 = np.zeros((rows, n, 2), dtype=complex)
        e0[:, 0, 0] = 1.0
        with np.errstate(all="ignore"):
            inv = np.maximum(np.abs(self.solve(r)).max(axis=(1, 2)) / np.abs(r).max(),
                             np.abs(self.solve(e0)).max(axis=(1, 2)))
        return np.where(np.isfinite(inv), self.norm * inv, np.inf)

    def take(self, idx: NDArray) -> _Chain:
        """The same chain at the rows ``idx`` only."""
        out = object.__new__(_Chain)
        out.n, out.upper, out.banded, out.rows = self.n, self.upper[idx], self.banded, idx.size
        for name in (("lu", "piv", "singular") if self.banded else ("w_inv", "g")) + (
                "a_hi", "a_lo", "norm"):
            setattr(out, name, getattr(self, name)[idx])
        out.coef = self.coef[:, idx]
        return out

    def solve(self, r: NDArray) -> NDArray:
        """``x`` with ``D_hi x = r`` (double), ``r`` of shape ``(rows, n, 2)``."""
        if self.banded:
            from scipy.linalg import lapack

            rows, n = r.shape[:2]
            x = np.empty((rows, 2 * n), dtype=complex)
            flat = r.reshape(rows, 2 * n)
            for k in range(rows):
                x[k] = lapack.zgbtrs(self.lu[k], 3, 3, flat[k], self.piv[k])[0]
            x[self.singular] = np.inf
            return x.reshape(rows, n, 2)
        y = np.empty_like(r)
        y[:, 0] = r[:, 0]
        for i in range(1, self.n):
            y[:, i] = r[:, i] - (self.g[:, i] @ y[:, i - 1, :, None])[..., 0]
        x = np.empty_like(r)
        x[:, -1] = (self.w_inv[:, -1] @ y[:, -1, :, None])[..., 0]
        for i in range(self.n - 2, -1, -1):
            rhs = y[:, i] - (self.upper @ x[:, i + 1, :, None])[..., 0]
            x[:, i] = (self.w_inv[:, i] @ rhs[..., None])[..., 0]
        return x

    def residual(self, x: _dd.Pair) -> _dd.Pair:
        """``e_0 − D x`` in double-double, ``x = (hi, lo)`` of shape ``(rows, n, 2)``.

        The 12 products ``D_hi x_hi`` of each output are exact (:func:`_dd.two_prod`) and
        summed by cascaded :func:`_dd.two_sum` (Ogita, Rump & Oishi's ``Sum2``), their
        errors collected in double; the terms of order ``u`` (``D_lo x_hi``, ``D_hi x_lo``)
        in double: as accurate as if computed in twice the working precision.
        """
        x_hi, x_lo = x
        rows, n = x_hi.shape[:2]

        def neighbours(v: NDArray) -> NDArray:  # (rows, n, 1, 6): x_{i−1}, x_i, x_{i+1}
            out = np.zeros((rows, n, 3, 2), dtype=complex)
            out[:, 1:, 0], out[:, :, 1], out[:, :-1, 2] = v[:, :-1], v, v[:, 1:]
            return out.reshape(rows, n, 1, 6)

        nb_hi = neighbours(x_hi)
        small = (self.a_lo * nb_hi + self.a_hi * neighbours(x_lo)).sum(axis=-1)
        s = np.zeros((rows, n, 4))
        s[:, 0, 0] = 1.0
        e = np.concatenate([-small.real, -small.imag], -1)
        vr, vi = nb_hi.real[:, :, 0], nb_hi.imag[:, :, 0]        # (rows, n, 6)
        for j in range(6):
            re, im = vr[..., j, None], vi[..., j, None]
            for kind, v in ((0, np.concatenate([re, re, im, im], -1)),
                            (1, np.concatenate([im, im, re, re], -1))):
                p, p_err = _dd.two_prod(self.coef[2 * j + kind], v)
                s, t = _dd.two_sum(s, -p)
                e = e + (t - p_err)
        return _dd._complex((s[..., :2], e[..., :2]), (s[..., 2:], e[..., 2:]))


def _refine(chain: _Chain) -> tuple[NDArray, NDArray, NDArray]:
    """Refined ``y_0/f``, its estimated relative error, and the singular rows, of a batch.

    Each row is swept until the error its last correction leaves (the correction times the
    contraction of the sweeps) is below the last bit of a double in ``y_0/f`` and in its
    imaginary part, at most :data:`SWEEPS` times; the rows still sweeping are taken apart,
    so a converged row costs nothing more.
    """
    rows, n = chain.rows, chain.n
    b = np.zeros((rows, n, 2), dtype=complex)
    b[:, 0, 0] = 1.0
    correction = np.full(rows, np.inf)
    with np.errstate(all="ignore"):
        x_hi = chain.solve(b)
        x_lo = np.zeros_like(x_hi)
        singular = ~np.all(np.isfinite(x_hi), axis=(1, 2))
        x_hi[singular] = 0.0
        active = np.flatnonzero(~singular)
        part = chain if active.size == rows else chain.take(active)
        stalled = np.zeros(active.size, dtype=int)
        last = np.abs(x_hi[active]).max(axis=(1, 2), initial=0.0)  # ‖x_0‖, then ‖Δx‖
        for _ in range(SWEEPS if active.size else 0):
            xa = (x_hi[active], x_lo[active])
            r = part.residual(xa)
            dx = part.solve(r[0] + r[1])
            bad = ~np.all(np.isfinite(dx), axis=(1, 2))
            dx[bad] = 0.0
            xa = _dd.add(xa, dx)
            x_hi[active], x_lo[active] = xa
            h = np.abs(xa[0][:, 0, 0])
            # the error left after this sweep: its correction times the contraction of the
            # sweeps (‖Δx‖ over the ‖Δx‖ before it; the first over ‖x_0‖), with a margin
            size = np.abs(dx).max(axis=(1, 2))
            rate = np.minimum(1.0, 4.0 * size / np.where(last > 0, last, 1.0))
            last = size
            left = rate * np.abs(dx[:, 0, 0])
            corr = left / np.where(h > 0, h, 1.0)
            corr[bad | ~(h > 0)] = np.inf
            # a row whose correction stops shrinking is as close as it gets (D singular to
            # within cond(D) u ≥ 1 of the double LU: near a pole of an undamped beam)
            stalled = np.where(corr < 0.9 * correction[active], 0, stalled + 1)
            correction[active] = corr
            im_ok = (left <= _CONVERGED * np.abs(xa[0][:, 0, 0].imag)) | (left <= _U**2 * h)
            going = ~((corr <= _CONVERGED) & im_ok | bad | (stalled >= 3))
            if not np.any(going):
                break
            if not np.all(going):
                keep = np.flatnonzero(going)
                active, part, stalled = active[keep], part.take(keep), stalled[keep]
                last = last[keep]
    h = x_hi[:, 0, 0] + x_lo[:, 0, 0]
    return h, correction, singular


def refined_receptance(structure: MultiSpanBeam, omega: ArrayLike,
                       h_wave: ArrayLike | None = None,
                       compensator: Compensator | None = None,
                       max_node_rows: int | None = None) -> RefinedReceptance:
    """``y_0/f`` to :data:`TARGET`: the wave model, refined where it needs it.

    Parameters
    ----------
    structure : MultiSpanBeam
        The beam.
    omega : array_like
        Angular frequencies in rad/s, any shape, ``ω ≥ 0``.
    h_wave : array_like, optional
        The wave model's open-loop ``y_0/f`` at ``omega`` (computed if not given).
    compensator : Compensator, optional
        ``P(s)``: the loop ``u = P y_0 + f`` is closed on the refined open loop,
        ``y/f = H / (1 − H P)``; ``None`` (default) for the open loop.
    max_node_rows : int, optional
        At most this many frequencies × spans are checked on the FE (a time bound; the rows
        the wave model's own values send first); beyond it, rows that need the refinement
        are flagged, not refined.  Default: no bound.  Nothing is refined beyond
        :data:`REFINE_MAX_SPANS` spans.

    Returns
    -------
    RefinedReceptance
        The receptance, where it was refined, its estimated error and the flagged rows.

    Raises
    ------
    ValueError
        If ``structure`` is not a :class:`MultiSpanBeam` or ``omega`` is invalid.

    Examples
    --------
    At the paper's beam's first mode the refined ``y/f`` has both parts to the last digits:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.structures.refine import refined_receptance
    >>> structure = paper.beam()
    >>> f1 = wn.natural_frequencies(structure, count=1)[0]
    >>> out = refined_receptance(structure, 2 * np.pi * np.array([f1, 2 * f1]))
    >>> out.refined.tolist(), out.flagged.tolist(), bool(np.all(out.error < 1e-15))
    ([True, True], [False, False], True)
    """
    check_instance("structure", structure, MultiSpanBeam)
    omega = as_frequencies(omega, allow_zero=True)
    shape = omega.shape
    w = omega.reshape(-1)
    h = (structure.receptance(w) if h_wave is None
         else np.array(h_wave, dtype=complex).reshape(-1))
    eps = structure.beam.eps
    need = needs_refinement(h, eps)
    if eps == 0:
        h = h.real + 0j  # an undamped beam's y/f is real: its imaginary part is round-off
    size = np.abs(h)
    kappa = (np.maximum(1.0, np.abs(h.imag) / (eps * np.where(size > 0, size, 1)))
             if eps > 0 else 1.0)
    error = WAVE_GROWTH * _U * kappa * np.ones(w.shape)   # the wave model's, estimated
    pole = np.zeros(w.shape, dtype=bool)
    refined = np.zeros(w.shape, dtype=bool)
    n = structure.n_spans
    allowed = 0 if n > REFINE_MAX_SPANS else (
        w.size if max_node_rows is None else max(0, int(max_node_rows) // n))
    # the FE check (condition estimate, and refinement where asked): rows the wave model's
    # own values already send first, then the others, as far as the allowance goes
    order = np.concatenate([np.flatnonzero(need), np.flatnonzero(~need)])
    checked = np.sort(order[:allowed])
    flagged = need.copy()
    flagged[checked] = False
    if checked.size:
        blocks = _blocks(structure)
        batch = max(1, BATCH_NODES // n)
        for start in range(0, checked.size, batch):
            idx = checked[start:start + batch]
            chain = _Chain(blocks, w[idx], n)
            open_ = np.flatnonzero(~need[idx])    # the condition decides these
            if open_.size:
                cond = chain.take(open_).condition()
                error[idx[open_]] = np.maximum(error[idx[open_]], WAVE_GROWTH * _U * cond)
                need[idx[open_]] = WAVE_GROWTH * _U * cond > TARGET
            sel = np.flatnonzero(need[idx])
            if not sel.size:
                continue
            h_ref, correction, singular = _refine(chain if sel.size == idx.size
                                                  else chain.take(sel))
            rows = idx[sel]
            ok = np.isfinite(correction) & ~singular
            h[rows[ok]] = h_ref[ok]
            refined[rows] = True
            error[rows] = np.where(ok, np.maximum(correction, _U * _U), np.inf)
            # a row whose sweeps stalled with a correction of order 1: D is singular to
            # working precision there (an undamped pole)
            pole[rows] = singular | (correction >= 0.5)
            flagged[rows] = ~ok | (correction > TARGET)
    if compensator is not None:
        p = _compensator_values(compensator, w)
        h = h * (1.0 / (1.0 - h * p))
    return RefinedReceptance(h.reshape(shape), refined.reshape(shape), error.reshape(shape),
                             flagged.reshape(shape), pole.reshape(shape))
