"""A ``p × p`` wave-based compensator ``P = diag(g_i s^{α_i})``, designed numerically (eqs. 23–27).

With ``p`` actuators ``f_0 = B u`` and ``q`` sensors ``y = C q_0`` at a boundary, the wave
relations (eqs. 16–22) are ``b̃ = S̃ ã + V u`` and ``y = J ã + G u``
(:meth:`wavenb.structures.FECellChainWaves.boundary`).  With ``u = P y`` the reflected waves
per incident wave are eq. (26), :func:`wavenb.closed_loop_map` (shape-generic), by default
with ``W1 = I`` and ``W2 = O`` (``W_out`` is ``W1``; an effort weight ``W2`` of eq. 24 is
optional in :func:`reflection_norm` and the designs):

.. math:: D(jω) = S̃ + V P (I − G P)^{-1} J .

Criterion (stated once, used by :func:`design_diagonal_hinf`): over a frequency grid
``ω_1 … ω_K`` chosen by the user, minimise

.. math:: \\max_k \\bar σ\\big(W_{out} D(jω_k) W_{in}\\big)

with optional per-frequency weights (default ``I``); for a structure the natural choice is the
power normalisation of the propagating waves
(:meth:`wavenb.structures.FECellChainWaves.power_weights`), so that ``σ̄²`` is the largest
fraction of incident propagating power that is reflected as propagating power,
over ``g_i < 0`` and ``0 < α_i < 2`` (every channel then takes power out of the structure,
so with collocated sensors the loop is passive, see :func:`channel_power_sign`).  The grid
maximum is replaced during the search by a smooth upper bound (the ``L_r`` norm with a large
``r``, ``r = 32`` by default) and the true grid maximum of the optimum is reported.  A numeric
search, not a proof of optimality: the result is a local optimum from the given start.

:func:`design_diagonal_multistart` runs that search from several starts
(:func:`design_starts`: a given start and random ones around it) and keeps every local
optimum with its start (:class:`MultiStartDesign`); its best is the best of those starts, not
a proven global optimum.  The analytic route of eq. (39) (:func:`wavenb.analytic_design`)
applies where the fitted relations make ``D`` frequency independent (one channel, power-law
entries, :class:`wavenb.control.ConstantLoopModel`); a cell whose relations are not single
power laws (a coupled frame) has no such route, and the search is the design.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite_array
from .compensators import Compensator
from .plant import _closed_loop_map, _largest_singular_value, closed_loop_map

__all__ = ["diagonal_fractional", "DiagonalDesign", "design_diagonal_hinf",
           "reflection_norm", "channel_power_sign", "closed_loop_face_receptance",
           "LocalOptimum", "MultiStartDesign", "design_starts", "design_diagonal_multistart",
           "MatchedStart", "matched_start"]


def diagonal_fractional(gains: ArrayLike, exponents: ArrayLike) -> Compensator:
    """``P(s) = diag(g_1 s^{α_1}, …, g_p s^{α_p})`` (principal branch), batched over ``s``.

    Parameters
    ----------
    gains : array_like, shape (p,)
        ``g_i``, finite.
    exponents : array_like, shape (p,)
        ``α_i``, finite.

    Returns
    -------
    Compensator
        ``P(s)`` returning ``(*s.shape, p, p)``.

    Raises
    ------
    ValueError
        If the arrays are not finite, not 1-D, or of different lengths.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> P = wn.control.diagonal_fractional([-2.0, -3.0], [1.5, 0.5])
    >>> print(np.round(np.diag(P(np.array([4j]))[0]), 6).tolist())
    [(11.313708-11.313708j), (-4.242641-4.242641j)]
    """
    g = np.asarray(check_finite_array("gains", gains), dtype=float)
    a = np.asarray(check_finite_array("exponents", exponents), dtype=float)
    if g.ndim != 1 or a.shape != g.shape or g.size == 0:
        raise ValueError(f"gains and exponents must be 1-D of equal length, got {g.shape} and "
                         f"{a.shape}")

    def P(s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        return _diagonal(g, a, np.asarray(s, dtype=complex))

    return P


def _diagonal(g: NDArray, a: NDArray, s: NDArray) -> NDArray[np.complex128]:
    """``diag(g_i s^{α_i})`` at each ``s``, from arrays already checked."""
    return (g * s[..., None] ** a)[..., :, None] * np.eye(g.size)


def reflection_norm(S_tilde: ArrayLike, V: ArrayLike, J: ArrayLike, G: ArrayLike,
                    P: ArrayLike, W_out: ArrayLike | None = None,
                    W_in: ArrayLike | None = None, W2: ArrayLike | None = None
                    ) -> NDArray[np.float64]:
    """``σ̄(D(jω) W_in)`` per frequency with ``D`` of eq. (26), ``W1 = W_out`` (default ``I``)
    and ``W2`` (default ``O``).

    Parameters
    ----------
    S_tilde, V, J, G : array_like
        ``(nf, n, n)``, ``(nf, n, p)``, ``(nf, q, n)``, ``(nf, q, p)``.
    P : array_like, shape (nf, p, q)
        Compensator response.
    W_out, W_in : array_like, shape (nf, n, n), optional
        Output and input weights (default the identity), e.g. the power normalisation of
        :meth:`wavenb.structures.FECellChainWaves.power_weights`.
    W2 : array_like, shape (nf, k, p) or (k, p), optional
        Weight on the control effort ``u`` (eq. 24); default ``O``.

    Returns
    -------
    ndarray, shape (nf,)
        Largest singular value of the (weighted) map from ``ã`` to ``v = [W_out b̃; W2 u]``.

    Examples
    --------
    With ``P = 0`` it is the open-loop reflection:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> S = np.array([[[0.5, 0.0], [0.0, -1.0]]]); V = np.ones((1, 2, 1))
    >>> J = np.ones((1, 1, 2)); G = np.ones((1, 1, 1))
    >>> print(wn.control.reflection_norm(S, V, J, G, np.zeros((1, 1, 1))).tolist())
    [1.0]
    """
    if W2 is None:
        D = closed_loop_map(S_tilde, V, J, G, P)
    else:
        D = closed_loop_map(S_tilde, V, J, G, P, W1=W_out, W2=W2)
    W_out, W_in, _ = _checked_weights(W_out, W_in, None)
    return _weighted_norm(D, W_out, W_in, W2 is None)


def _checked_weights(W_out, W_in, W2) -> tuple[NDArray | None, NDArray | None, NDArray | None]:
    """The weights of :func:`reflection_norm` as complex arrays, each checked finite by name
    (``None`` stays ``None``)."""
    return tuple(None if W is None else np.asarray(check_finite_array(name, W), dtype=complex)
                 for name, W in (("W_out", W_out), ("W_in", W_in), ("W2", W2)))


def _weighted_norm(D: NDArray, W_out: NDArray | None, W_in: NDArray | None,
                   unweighted_rows: bool) -> NDArray[np.float64]:
    """``σ̄`` of :func:`reflection_norm` from its ``D`` (``W1 = I`` in it when
    ``unweighted_rows``, and ``W_out`` applied here), on arrays already checked."""
    if unweighted_rows:
        D = D[..., : D.shape[-1], :]       # the W1 rows (W2 = O adds zero rows)
        if W_out is not None:
            D = W_out @ D
    if W_in is not None:
        D = D @ W_in
    return _largest_singular_value(D)


def channel_power_sign(gains: ArrayLike, exponents: ArrayLike) -> NDArray[np.float64]:
    """Sign of the power each channel delivers, ``g_i sin(α_i π/2)`` (negative: absorbs).

    With ``u_i = g_i (jω)^{α_i} y_i`` and velocity ``jω y_i`` the time-averaged power into
    the structure is ``½ |y_i|² g_i ω^{α_i + 1} sin(α_i π/2)``.

    Parameters
    ----------
    gains, exponents : array_like, shape (p,)
        ``g_i`` and ``α_i``.

    Returns
    -------
    ndarray, shape (p,)
        ``g_i sin(α_i π/2)``; all negative means a passive (absorbing) compensator.

    Examples
    --------
    >>> import wavenb as wn
    >>> print(wn.control.channel_power_sign([-2.0], [1.5]).round(4).tolist())
    [-1.4142]
    """
    g = np.asarray(gains, dtype=float)
    a = np.asarray(exponents, dtype=float)
    return g * np.sin(a * np.pi / 2)


@dataclass(frozen=True)
class DiagonalDesign:
    """The result of :func:`design_diagonal_hinf`.

    Parameters
    ----------
    gains : ndarray, shape (p,)
        ``g_i`` (negative).
    exponents : ndarray, shape (p,)
        ``α_i`` in ``(0, 2)``.
    hinf : float
        ``max_k σ̄(D(jω_k))`` of the optimum on the grid.
    open_loop : float
        The same for ``P = 0``.
    evaluations : int
        Objective evaluations of the search.

    Attributes
    ----------
    compensator : Compensator
        ``P(s) = diag(g_i s^{α_i})``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> d = wn.control.DiagonalDesign(np.array([-1.0]), np.array([1.0]), 0.1, 1.0, 10)
    >>> d.compensator(np.array([2j])).shape
    (1, 1, 1)
    """

    gains: NDArray[np.float64]
    exponents: NDArray[np.float64]
    hinf: float
    open_loop: float
    evaluations: int

    @property
    def compensator(self) -> Compensator:
        """``P(s) = diag(g_i s^{α_i})``."""
        return diagonal_fractional(self.gains, self.exponents)


def design_diagonal_hinf(s: ArrayLike, S_tilde: ArrayLike, V: ArrayLike, J: ArrayLike,
                         G: ArrayLike, gains0: ArrayLike, exponents0: ArrayLike,
                         W_out: ArrayLike | None = None, W_in: ArrayLike | None = None,
                         order: float = 32.0, maxiter: int = 4000,
                         W2: ArrayLike | None = None) -> DiagonalDesign:
    """Numeric H∞ design of ``P = diag(g_i s^{α_i})`` on a frequency grid (criterion above).

    The search (Nelder–Mead, ``scipy.optimize``) runs over ``log(−g_i)`` and
    ``α_i = 2/(1 + e^{−x_i})`` so that ``g_i < 0`` and ``0 < α_i < 2`` hold throughout;
    the objective is ``(mean_k σ̄_k^r)^{1/r}``, a smooth stand-in for ``max_k σ̄_k``.

    Parameters
    ----------
    s : array_like, shape (nf,)
        Laplace variable ``jω`` of the design grid.
    S_tilde, V, J, G : array_like
        The boundary's wave relations on the grid (eqs. 21–23), ``p`` actuators and ``q``
        sensors with ``p = q``.
    gains0 : array_like, shape (p,)
        Starting gains, negative.
    exponents0 : array_like, shape (p,)
        Starting exponents in ``(0, 2)``.
    W_out, W_in : array_like, shape (nf, n, n), optional
        Weights of the reflected-wave map, as in :func:`reflection_norm`.
    order : float, optional
        ``r`` of the smooth maximum (default 32).
    maxiter : int, optional
        Iteration limit of the search.
    W2 : array_like, shape (nf, k, p) or (k, p), optional
        Weight on the control effort (eq. 24), as in :func:`reflection_norm`; default ``O``.

    Returns
    -------
    DiagonalDesign
        The optimum, its grid H∞ norm and the open-loop norm.

    Raises
    ------
    ValueError
        If a starting gain is not negative or an exponent not in ``(0, 2)``.

    Examples
    --------
    A scalar boundary that reflects 90 % of an incident wave, ``S̃ = 0.9``, with ``V = 1/s``,
    ``J = 1`` and ``G = 0``: ``D = 0.9 + g s^{α−1}`` vanishes for ``g = −0.9`` and ``α = 1``,
    and the search finds that compensator:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> s = 1j * np.geomspace(1.0, 10.0, 5)
    >>> one = np.ones((5, 1, 1))
    >>> d = wn.control.design_diagonal_hinf(s, 0.9 * one, one / s[:, None, None], one, 0 * one,
    ...                             [-0.1], [0.5])
    >>> print(np.round(d.gains, 4).tolist(), np.round(d.exponents, 4).tolist())
    [-0.9] [1.0]
    >>> print(f"{d.open_loop:.2f}", bool(d.hinf < 1e-6))
    0.90 True
    """
    from scipy.optimize import minimize

    s = np.atleast_1d(np.asarray(s, dtype=complex))
    S_tilde, V, J, G = (np.asarray(check_finite_array(n, a), dtype=complex)
                        for n, a in (("S_tilde", S_tilde), ("V", V), ("J", J), ("G", G)))
    g0 = np.asarray(check_finite_array("gains0", gains0), dtype=float)
    a0 = np.asarray(check_finite_array("exponents0", exponents0), dtype=float)
    if np.any(g0 >= 0):
        raise ValueError(f"gains0 must be negative (absorbing channels), got {g0.tolist()}")
    if np.any((a0 <= 0) | (a0 >= 2)):
        raise ValueError(f"exponents0 must lie in (0, 2), got {a0.tolist()}")
    p = g0.size

    def unpack(x):
        x = np.clip(x, -200.0, 200.0)       # |g| within e^±200, α within 2·(e^±200 …) of 0, 2
        return -np.exp(x[:p]), 2.0 / (1.0 + np.exp(-x[p:]))

    # the open loop checks every array and shape once; then every evaluation of the search
    # runs the same arithmetic as reflection_norm without checking them again
    m = V.shape[-1]
    zero = np.zeros((s.size, m, J.shape[-2]))
    open_loop = float(reflection_norm(S_tilde, V, J, G, zero, W_out, W_in, W2).max())
    W_o, W_i, W_2 = _checked_weights(W_out, W_in, W2)
    eye = np.eye(S_tilde.shape[-1])
    W1, W2_ = ((eye, np.zeros((m, m))) if W_2 is None else (eye if W_o is None else W_o, W_2))

    def norms(x):
        g, a = unpack(x)
        D = _closed_loop_map(S_tilde, V, J, G, _diagonal(g, a, s), W1, W2_)
        return _weighted_norm(D, W_o, W_i, W_2 is None)

    def objective(x):
        sig = norms(x)
        top = sig.max()
        if not (np.isfinite(top) and top > 0):
            return float(top) if np.isfinite(top) else np.inf
        return float(top * np.mean((sig / top) ** order) ** (1 / order))

    x0 = np.r_[np.log(-g0), np.log(a0 / (2 - a0))]
    res = minimize(objective, x0, method="Nelder-Mead",
                   options={"maxiter": maxiter, "xatol": 1e-6, "fatol": 1e-9})
    g, a = unpack(res.x)
    return DiagonalDesign(g, a, float(norms(res.x).max()), open_loop, int(res.nfev))


def closed_loop_face_receptance(H: ArrayLike, P: ArrayLike) -> NDArray[np.complex128]:
    """``(I − H P)⁻¹ H``: the face receptance with ``u = P q + f`` on every face DOF.

    Parameters
    ----------
    H : array_like, shape (..., n, n)
        Open-loop face receptance (``q = H f``).
    P : array_like, shape (..., n, n)
        Compensator response (``u = P q``).

    Returns
    -------
    ndarray, shape (..., n, n)
        Closed-loop receptance ``q = H_cl f``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> h = wn.control.closed_loop_face_receptance(np.array([[2.0]]), np.array([[-1.0]]))
    >>> print(f"{h[0, 0].real:.6f}")
    0.666667
    """
    H = np.asarray(H, dtype=complex)
    P = np.asarray(P, dtype=complex)
    return np.linalg.solve(np.eye(H.shape[-1]) - H @ P, H)


@dataclass(frozen=True)
class LocalOptimum:
    """One local search of :func:`design_diagonal_multistart`: its start and where it ended.

    Parameters
    ----------
    label : str
        Name of the start (e.g. ``"given"``, ``"random 3"``).
    start_gains, start_exponents : ndarray, shape (p,)
        The start.
    start_norm : float
        ``max_k σ̄`` at the start.
    design : DiagonalDesign
        The local optimum the search reached from it.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> d = wn.control.DiagonalDesign(np.array([-1.0]), np.array([1.0]), 0.1, 1.0, 10)
    >>> opt = wn.control.LocalOptimum("given", np.array([-2.0]), np.array([0.5]), 0.8, d)
    >>> print(f"{opt.label}: {opt.start_norm:.2f} -> {opt.hinf:.2f}")
    given: 0.80 -> 0.10
    """

    label: str
    start_gains: NDArray[np.float64]
    start_exponents: NDArray[np.float64]
    start_norm: float
    design: DiagonalDesign

    @property
    def hinf(self) -> float:
        """``max_k σ̄`` of the local optimum."""
        return self.design.hinf

    @property
    def gains(self) -> NDArray[np.float64]:
        """Its gains ``g_i``."""
        return self.design.gains

    @property
    def exponents(self) -> NDArray[np.float64]:
        """Its exponents ``α_i``."""
        return self.design.exponents


SAME_OPTIMUM = (1e-3, 0.02)
"""Two local optima are the same where their ``max σ̄`` differ by at most ``1e-3`` and every
``log10|g_i|`` and ``α_i`` by at most ``0.02`` (:attr:`MultiStartDesign.distinct`)."""


@dataclass(frozen=True)
class MultiStartDesign:
    """Every local optimum of a multi-start search, in the order of the starts.

    The result of :func:`design_diagonal_multistart`.  :attr:`best` is the best local optimum
    found, not a proven global optimum (:attr:`claim` says so in words).

    Parameters
    ----------
    optima : tuple of LocalOptimum
        One per start.
    open_loop : float
        ``max_k σ̄`` for ``P = 0``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> mk = lambda h, g: wn.control.LocalOptimum("s", np.array([-1.0]), np.array([1.0]), 1.0,
    ...                                   wn.control.DiagonalDesign(np.array([g]), np.array([1.0]),
    ...                                                     h, 1.0, 1))
    >>> res = wn.control.MultiStartDesign((mk(0.5, -1.0), mk(0.3, -10.0), mk(0.5, -1.0)), 1.0)
    >>> print(f"{res.best.hinf:.1f}", len(res.distinct), res.reaching_best)
    0.3 2 1
    >>> res.claim
    'the best of 3 local searches (2 distinct local optima); not shown to be global'
    """

    optima: tuple[LocalOptimum, ...]
    open_loop: float

    @property
    def best(self) -> LocalOptimum:
        """The local optimum of smallest ``max σ̄`` (the first such start on ties)."""
        return min(self.optima, key=lambda o: o.hinf)

    @property
    def design(self) -> DiagonalDesign:
        """:attr:`best`'s design."""
        return self.best.design

    @property
    def distinct(self) -> tuple[LocalOptimum, ...]:
        """One representative (the first start) of each distinct optimum (:data:`SAME_OPTIMUM`),
        by increasing ``max σ̄``."""
        out: list[LocalOptimum] = []
        for opt in sorted(self.optima, key=lambda o: o.hinf):
            if not any(_same(opt, o) for o in out):
                out.append(opt)
        return tuple(out)

    @property
    def reaching_best(self) -> int:
        """How many starts end at :attr:`best` (:data:`SAME_OPTIMUM`)."""
        return len(self.reaching(self.best))

    def reaching(self, optimum: LocalOptimum) -> tuple[str, ...]:
        """The labels of the starts that end at ``optimum`` (:data:`SAME_OPTIMUM`).

        Parameters
        ----------
        optimum : LocalOptimum
            One of :attr:`optima` (or of :attr:`distinct`).

        Returns
        -------
        tuple of str
        """
        return tuple(o.label for o in self.optima if _same(o, optimum))

    @property
    def spread(self) -> tuple[float, float]:
        """Smallest and largest ``max σ̄`` of the local optima."""
        values = [o.hinf for o in self.optima]
        return min(values), max(values)

    @property
    def claim(self) -> str:
        """What :attr:`best` is, in words."""
        k = len(self.distinct)
        return (f"the best of {len(self.optima)} local searches ({k} distinct local "
                f"{'optimum' if k == 1 else 'optima'}); not shown to be global")

    def table(self, names: list[str] | None = None) -> str:
        """A fixed-format table: each start, its norm, the optimum's norm, gains, exponents.

        Parameters
        ----------
        names : list of str, optional
            Channel names for the header (default ``1 … p``).

        Returns
        -------
        str
        """
        p = self.optima[0].gains.size
        names = names or [str(k + 1) for k in range(p)]
        head = (f"{'start':10s} {'at start':>9s} {'optimum':>8s}   "
                + " ".join(f"{'g ' + n:>10s}" for n in names) + "   "
                + " ".join(f"{'α ' + n:>6s}" for n in names))
        rows = [f"{o.label:10s} {o.start_norm:9.4f} {o.hinf:8.4f}   "
                + " ".join(f"{g:10.4g}" for g in o.gains) + "   "
                + " ".join(f"{a:6.3f}" for a in o.exponents) for o in self.optima]
        return "\n".join([head] + rows)


def _same(a: LocalOptimum, b: LocalOptimum) -> bool:
    value, params = SAME_OPTIMUM
    return bool(abs(a.hinf - b.hinf) <= value
                and np.all(np.abs(np.log10(-a.gains) - np.log10(-b.gains)) <= params)
                and np.all(np.abs(a.exponents - b.exponents) <= params))


def design_starts(gains0: ArrayLike, exponents0: ArrayLike, count: int = 7, seed: int = 0,
                  decades: float = 2.0, exponent_range: tuple[float, float] = (0.2, 1.8)
                  ) -> list[tuple[str, NDArray[np.float64], NDArray[np.float64]]]:
    """The given start and ``count`` random ones around it, for
    :func:`design_diagonal_multistart`.

    Random start ``k``: every gain ``g_i 10^{u}``, ``u`` uniform in ``[−decades, decades]``,
    every exponent uniform in ``exponent_range``; reproducible (``numpy.random.default_rng``
    with ``seed``).

    Parameters
    ----------
    gains0 : array_like, shape (p,)
        The given gains, negative.
    exponents0 : array_like, shape (p,)
        The given exponents, in ``(0, 2)``.
    count : int, optional
        Number of random starts (default 7; 0 for the given start alone).
    seed : int, optional
        Seed of the generator (default 0).
    decades : float, optional
        Half-width of the gain scatter in decades (default 2).
    exponent_range : (float, float), optional
        Range of the random exponents, inside ``(0, 2)`` (default ``(0.2, 1.8)``).

    Returns
    -------
    list of (str, ndarray, ndarray)
        ``("given", g0, α0)``, then ``("random k", g, α)``.

    Raises
    ------
    ValueError
        If a gain is not negative, an exponent or the range not inside ``(0, 2)``, or
        ``count`` negative.

    Examples
    --------
    >>> import wavenb as wn
    >>> starts = wn.control.design_starts([-1.0, -2.0], [1.0, 0.5], count=2, seed=1)
    >>> [label for label, _, _ in starts]
    ['given', 'random 1', 'random 2']
    """
    g0 = np.asarray(check_finite_array("gains0", gains0), dtype=float)
    a0 = np.asarray(check_finite_array("exponents0", exponents0), dtype=float)
    _check_start(g0, a0)
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
        raise ValueError(f"count must be a non-negative integer, got {count!r}")
    lo, hi = (float(x) for x in exponent_range)
    if not 0 < lo <= hi < 2:
        raise ValueError(f"exponent_range must lie inside (0, 2), got {exponent_range!r}")
    decades = float(decades)
    if not (np.isfinite(decades) and decades >= 0):
        raise ValueError(f"decades must be finite and non-negative, got {decades!r}")
    rng = np.random.default_rng(seed)
    out = [("given", g0, a0)]
    for k in range(count):
        out.append((f"random {k + 1}", g0 * 10.0 ** rng.uniform(-decades, decades, g0.size),
                    rng.uniform(lo, hi, g0.size)))
    return out


def _check_start(g0: NDArray, a0: NDArray) -> None:
    if g0.ndim != 1 or a0.shape != g0.shape or g0.size == 0:
        raise ValueError(f"gains0 and exponents0 must be 1-D of equal length, got {g0.shape} "
                         f"and {a0.shape}")
    if np.any(g0 >= 0):
        raise ValueError(f"gains0 must be negative (absorbing channels), got {g0.tolist()}")
    if np.any((a0 <= 0) | (a0 >= 2)):
        raise ValueError(f"exponents0 must lie in (0, 2), got {a0.tolist()}")


def design_diagonal_multistart(s: ArrayLike, S_tilde: ArrayLike, V: ArrayLike, J: ArrayLike,
                               G: ArrayLike, starts, W_out: ArrayLike | None = None,
                               W_in: ArrayLike | None = None, order: float = 32.0,
                               maxiter: int = 4000, W2: ArrayLike | None = None
                               ) -> MultiStartDesign:
    """:func:`design_diagonal_hinf` from several starts; every local optimum kept.

    The criterion and the search are those of :func:`design_diagonal_hinf` (Nelder–Mead on
    ``log(−g_i)`` and the logit of ``α_i / 2``, a smooth ``L_32`` stand-in for the grid
    maximum); each start is searched on its own.  The best of them is reported as such: a
    local search from a finite set of starts does not prove a global optimum.

    Parameters
    ----------
    s, S_tilde, V, J, G : array_like
        As for :func:`design_diagonal_hinf`.
    starts : sequence of (str, array_like, array_like)
        ``(label, gains0, exponents0)`` per start, e.g. :func:`design_starts`.
    W_out, W_in, order, maxiter, W2
        As for :func:`design_diagonal_hinf` (``W2``: the effort weight of eq. 24).

    Returns
    -------
    MultiStartDesign
        Every local optimum with its start, the best, the spread.

    Raises
    ------
    ValueError
        If ``starts`` is empty or a start is not ``(label, gains, exponents)`` with negative
        gains and exponents in ``(0, 2)``.

    Examples
    --------
    Two decoupled channels, each ``D_i = 0.9 + g_i s^{α_i − 1}``, optimal (``D = 0``) at
    ``g = −0.9``, ``α = 1`` on both: two of the three starts find it, the third stalls at
    another local optimum of the search.

    >>> import numpy as np
    >>> import wavenb as wn
    >>> s = 1j * np.geomspace(1.0, 10.0, 5)
    >>> eye = np.ones((5, 1, 1)) * np.eye(2)
    >>> res = wn.control.design_diagonal_multistart(s, 0.9 * eye, eye / s[:, None, None], eye,
    ...                                     0 * eye, wn.control.design_starts([-0.1, -0.2],
    ...                                                               [0.5, 1.5], count=2))
    >>> print(len(res.distinct), res.reaching_best, np.round(res.best.gains, 4).tolist(),
    ...       bool(res.best.hinf < 1e-6))
    2 2 [-0.9, -0.9] True
    """
    starts = list(starts)
    if not starts:
        raise ValueError("starts must hold at least one (label, gains0, exponents0)")
    s_arr = np.atleast_1d(np.asarray(s, dtype=complex))
    optima = []
    for start in starts:
        try:
            label, g0, a0 = start
        except (TypeError, ValueError):
            raise ValueError(f"each start must be (label, gains0, exponents0), got "
                             f"{start!r}") from None
        g0 = np.asarray(check_finite_array("gains0", g0), dtype=float)
        a0 = np.asarray(check_finite_array("exponents0", a0), dtype=float)
        _check_start(g0, a0)
        start_norm = float(reflection_norm(S_tilde, V, J, G, diagonal_fractional(g0, a0)(s_arr),
                                           W_out, W_in, W2).max())
        design = design_diagonal_hinf(s_arr, S_tilde, V, J, G, g0, a0, W_out, W_in,
                                      order=order, maxiter=maxiter, W2=W2)
        optima.append(LocalOptimum(str(label), g0, a0, start_norm, design))
    return MultiStartDesign(tuple(optima), optima[0].design.open_loop)


@dataclass(frozen=True)
class MatchedStart:
    """Each channel's own matched law ``u_i = −y_i / G_ii``, from power-law fits of ``G_ii``.

    The result of :func:`matched_start`.

    Parameters
    ----------
    gains : ndarray, shape (p,)
        ``g_i = −1/c_i`` with ``G_ii ≈ c_i s^{−α_i}`` (exponent rounded to a half-integer).
    exponents : ndarray, shape (p,)
        ``α_i``.
    fits : tuple of PowerLawFit
        The free fits of ``G_ii`` (exponent not rounded), with their diagnostics.
    coefficients : ndarray, shape (p,)
        ``c_i`` refitted with the rounded exponent (real part).

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> omega = 2 * np.pi * np.geomspace(1.0, 100.0, 21)
    >>> G = (2.0e-3 * (1j * omega) ** -1.5)[:, None, None] * np.ones((1, 1, 1))
    >>> start = wn.control.matched_start(omega, G, (1.0, 100.0))
    >>> print(np.round(start.gains, 3).tolist(), start.exponents.tolist())
    [-500.0] [1.5]
    """

    gains: NDArray[np.float64]
    exponents: NDArray[np.float64]
    fits: tuple
    coefficients: NDArray[np.float64]


def matched_start(omega: ArrayLike, G: ArrayLike, band_hz: tuple[float, float]) -> MatchedStart:
    """A physical start for :func:`design_diagonal_multistart`: each channel's matched law.

    ``G_ii`` (the collocated receptance of channel ``i`` with the incident waves off, eq. 21)
    is fitted as ``c_i s^{−α_i}`` in ``band_hz`` (:func:`wavenb.control.fit_power_law`), the
    exponent rounded to the nearest half (:func:`wavenb.control.round_exponent`) and ``c_i``
    refitted (:func:`wavenb.control.fit_coefficient`); the start is ``g_i = −1/c_i``,
    ``α_i``, the law ``u_i = −y_i / G_ii`` of that power law.  For a rod end it is the
    damper ``−√(EA ρA) s``, which absorbs an axial wave completely; for a beam end the force
    law ``−(EI ρA³)^{1/4}/√2 s^{3/2}`` and the moment law ``−(EI³ ρA)^{1/4}/√2 s^{1/2}``.

    Parameters
    ----------
    omega : array_like, shape (F,)
        Angular frequencies [rad/s].
    G : array_like, shape (F, p, p)
        ``G`` of eq. (21) on ``omega``.
    band_hz : (float, float)
        The fit band [Hz].

    Returns
    -------
    MatchedStart

    Raises
    ------
    ValueError
        If ``G`` is not ``(F, p, p)``, a fit fails (see :func:`wavenb.control.fit_power_law`),
        or a rounded exponent is outside ``(0, 2)`` or a coefficient not positive (no
        absorbing law of this form).

    Examples
    --------
    A rod end, ``G = 1/(√(EA ρA) s)``: the start is the damper ``−√(EA ρA) s``.

    >>> import numpy as np
    >>> import wavenb as wn
    >>> omega = 2 * np.pi * np.geomspace(1.0, 100.0, 21)
    >>> G = (1 / (4.0e4 * 1j * omega))[:, None, None]
    >>> start = wn.control.matched_start(omega, G, (1.0, 100.0))
    >>> print(f"{start.gains[0]:.6g} s^{start.exponents[0]:g}")
    -40000 s^1
    """
    from wavenb.control import fit_coefficient, fit_power_law, round_exponent

    G = np.asarray(check_finite_array("G", G), dtype=complex)
    if G.ndim != 3 or G.shape[1] != G.shape[2]:
        raise ValueError(f"G must have shape (F, p, p), got {G.shape}")
    fits, gains, exponents, coefs = [], [], [], []
    for i in range(G.shape[1]):
        fit = fit_power_law(omega, G[:, i, i], band_hz)
        alpha = -round_exponent(fit.power_law.exponent)[0]
        c = fit_coefficient(omega, G[:, i, i], -alpha, band_hz).real
        if not (0 < alpha < 2 and c > 0):
            raise ValueError(f"G[{i}, {i}] ≈ {c:.3g} s^{-alpha:g} has no absorbing law "
                             f"-s^α / c with 0 < α < 2")
        fits.append(fit)
        gains.append(-1.0 / c)
        exponents.append(alpha)
        coefs.append(c)
    return MatchedStart(np.array(gains), np.array(exponents), tuple(fits), np.array(coefs))
