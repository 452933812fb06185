"""The generalized plant and the closed-loop scattering of eqs. (24)–(27).

Plant in the real-Jordan wave basis (eqs. 23 and 21)::

    b̃ = S̃ ã + V u,        y = J ã + G u,

with ``ã`` the incident (left-going) waves at the sensor, ``b̃`` the reflected waves at the
actuator, ``u`` the actuator force and ``y`` the sensor output.  The controlled output of
eq. (24) is ``v = [W1 b̃; W2 u]``; with ``u = P y`` (``y = (I − G P)⁻¹ J ã``)::

    D = [W1 S̃; O] + [W1 V; W2] P (I − G P)⁻¹ J                                    (26)

Eq. (26) as printed omits the ``P`` between ``[W1 V; W2]`` and ``(I − G P)⁻¹``: without it
the product ``V (I − G P)⁻¹ J`` has the units of ``V J`` (m/N, not a reflection
coefficient) and ``P = 0`` would not give the open-loop scattering.  :func:`closed_loop_map`
is the corrected form and the only implementation of eq. (26) in the package.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite, check_finite_array
from ..conventions import Q_TILDE, Q_TILDE_INV
from .compensators import CompensatorLike, Weight, as_matrix_response, evaluate_compensator
from .powerlaw import FittedModel

__all__ = ["closed_loop_map", "GeneralizedPlant", "sigma_max", "hinf_norm_on_grid",
           "scan_gain", "propagating_reflection", "actuator_power"]


def closed_loop_map(S_tilde: ArrayLike, V: ArrayLike, J: ArrayLike, G: ArrayLike,
                    P: ArrayLike, W1: ArrayLike | None = None, W2: ArrayLike | None = None
                    ) -> NDArray[np.complex128]:
    """``D = [W1 S̃; O] + [W1 V; W2] P (I − G P)⁻¹ J`` of eq. (26) (``P`` restored), batched.

    The closed-loop map from the incident waves ``ã`` to the controlled output ``v`` of
    eq. (24) when the plant of eq. (27) is closed by ``u = P y``.  The printed eq. (26) lacks
    the ``P`` (see the module notes); with it, ``P = 0`` gives back the open-loop scattering
    ``[W1 S̃; O]``.  All arrays are batched over the leading frequency axis.

    Parameters
    ----------
    S_tilde : array_like, shape (n_freq, p, p)
        Scattering matrix ``S̃`` of eq. (23), dimensionless.
    V : array_like, shape (n_freq, p, m)
        Actuator-to-wave map of eq. (23) [1/N].
    J : array_like, shape (n_freq, r, p)
        Wave-to-sensor map of eq. (21) [m].
    G : array_like, shape (n_freq, r, m)
        Actuator-to-sensor receptance of eq. (21) [m/N].
    P : array_like, shape (n_freq, m, r)
        Compensator response, ``u = P y`` [N/m].
    W1 : array_like, shape (n_freq, k1, p) or (k1, p), optional
        Weight on the reflected waves; default the identity.
    W2 : array_like, shape (n_freq, k2, m) or (k2, m), optional
        Weight on the control effort; default ``O`` (m × m zeros).

    Returns
    -------
    ndarray, shape (n_freq, k1 + k2, p)
        ``D``, complex; the first ``k1`` rows are ``W1`` times the closed-loop scattering.

    Raises
    ------
    ValueError
        Inconsistent shapes or non-finite values, naming the argument.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> from wavenb.control import closed_loop_map, evaluate_compensator, fractional_compensator
    >>> reduced = model.without(paper.structural_zeros())  # eq. (37) without its small terms
    >>> S, V, J, G = reduced.evaluate(1j * omega)
    >>> D0 = closed_loop_map(S, V, J, G, np.zeros((61, 1, 1)))  # P = 0: open loop
    >>> D0.shape, np.array_equal(D0[:, :2], S)
    ((61, 3, 2), True)
    >>> P = evaluate_compensator(fractional_compensator(-2.3e3, 1.5), 1j * omega)
    >>> D = closed_loop_map(S, V, J, G, P)
    >>> np.allclose(D, D[0], rtol=1e-9, atol=0)  # with P = g s^{3/2}, D is frequency independent
    True
    >>> D[0, :2].real.round(3).tolist()  # the closed-loop scattering
    [[-0.5, 0.5], [0.0, -1.0]]
    """
    S_t = np.asarray(check_finite_array("S_tilde", S_tilde), dtype=complex)
    V = np.asarray(check_finite_array("V", V), dtype=complex)
    J = np.asarray(check_finite_array("J", J), dtype=complex)
    G = np.asarray(check_finite_array("G", G), dtype=complex)
    P = np.asarray(check_finite_array("P", P), dtype=complex)
    p, m, r = S_t.shape[-1], V.shape[-1], J.shape[-2]
    if (S_t.shape[-2:] != (p, p) or V.shape[-2] != p or J.shape[-1] != p
            or G.shape[-2:] != (r, m) or P.shape[-2:] != (m, r)):
        raise ValueError("inconsistent shapes: need S̃ (p,p), V (p,m), J (r,p), G (r,m), P (m,r); "
                         f"got {S_t.shape}, {V.shape}, {J.shape}, {G.shape}, {P.shape}")
    W1 = np.eye(p) if W1 is None else np.asarray(check_finite_array("W1", W1), dtype=complex)
    W2 = np.zeros((m, m)) if W2 is None else np.asarray(check_finite_array("W2", W2), dtype=complex)
    if W1.shape[-1] != p or W2.shape[-1] != m:
        raise ValueError(f"W1 must have {p} columns and W2 {m}; got {W1.shape}, {W2.shape}")
    return _closed_loop_map(S_t, V, J, G, P, W1, W2)


def _closed_loop_map(S_t: NDArray, V: NDArray, J: NDArray, G: NDArray, P: NDArray, W1: NDArray,
                     W2: NDArray) -> NDArray[np.complex128]:
    """:func:`closed_loop_map` on complex arrays already checked, ``W1`` and ``W2`` given:
    the arithmetic of every evaluation of a design's search, which validates once."""
    r = J.shape[-2]
    loop = np.linalg.solve(np.eye(r) - G @ P, J)  # y per unit ã
    u = P @ loop  # u per unit ã
    top = W1 @ (S_t + V @ u)
    bottom = W2 @ u
    lead = np.broadcast_shapes(top.shape[:-2], bottom.shape[:-2])
    return np.concatenate([np.broadcast_to(top, lead + top.shape[-2:]),
                           np.broadcast_to(bottom, lead + bottom.shape[-2:])], axis=-2)


@dataclass(frozen=True)
class GeneralizedPlant:
    """The generalized plant of eq. (27) on a frequency grid, with explicit weights.

    ``[v; y] = [[W1 S̃, W1 V], [O, W2], [J, G]] [ã; u]``.  Construct from frequency-response
    data (``S̃, V, J, G`` of eqs. 23, 21) or from a :class:`FittedModel`
    (:meth:`from_model`).  Two-dimensional blocks are broadcast to every frequency; the
    weights are evaluated like compensators (constants, matrices, callables of ``s``).

    Parameters
    ----------
    s : array_like, shape (n_freq,)
        Laplace variable ``jω``.
    S_tilde : array_like, shape (n_freq, p, p)
        Scattering matrix ``S̃`` of eq. (23).
    V : array_like, shape (n_freq, p, m)
        ``V`` of eq. (23) [1/N].
    J : array_like, shape (n_freq, r, p)
        ``J`` of eq. (21) [m].
    G : array_like, shape (n_freq, r, m)
        ``G`` of eq. (21) [m/N].
    W1 : Weight, optional
        Weight on ``b̃``, stored as ``(n_freq, k1, p)``; default the identity.
    W2 : Weight, optional
        Weight on ``u``, stored as ``(n_freq, k2, m)``; default ``O`` (m × m zeros).

    Raises
    ------
    ValueError
        Inconsistent shapes or non-finite values.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> from wavenb.control import GeneralizedPlant, fractional_compensator, sigma_max
    >>> plant = GeneralizedPlant.from_model(model, 1j * omega)
    >>> plant.matrix().shape
    (61, 4, 3)
    >>> open_loop = sigma_max(plant.closed_loop(0.0))
    >>> closed = sigma_max(plant.closed_loop(fractional_compensator(-2.3e3, 1.5)))
    >>> print(f"{open_loop.max():.4f} -> {closed.max():.4f}")
    2.4141 -> 1.1445
    """

    s: NDArray[np.complex128]
    S_tilde: NDArray[np.complex128]
    V: NDArray[np.complex128]
    J: NDArray[np.complex128]
    G: NDArray[np.complex128]
    W1: NDArray[np.complex128] = field(default=None)  # type: ignore[assignment]
    W2: NDArray[np.complex128] = field(default=None)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        s = np.atleast_1d(np.asarray(check_finite_array("s", self.s), dtype=complex))
        if s.ndim != 1:
            raise ValueError("s must be one-dimensional")
        nf = s.shape[0]
        arrays = {}
        for name in ("S_tilde", "V", "J", "G"):
            arr = np.asarray(check_finite_array(name, getattr(self, name)), dtype=complex)
            if arr.ndim == 2:
                arr = np.broadcast_to(arr, (nf,) + arr.shape)
            if arr.ndim != 3 or arr.shape[0] != nf:
                raise ValueError(f"{name} must be (n_freq, ., .) with n_freq = {nf}, "
                                 f"got {arr.shape}")
            arrays[name] = arr
        p, m, r = arrays["S_tilde"].shape[-1], arrays["V"].shape[-1], arrays["J"].shape[-2]
        w1 = np.eye(p) if self.W1 is None else self.W1
        w2 = np.zeros((m, m)) if self.W2 is None else self.W2
        W1 = as_matrix_response("W1", w1, s, None, p)
        W2 = as_matrix_response("W2", w2, s, None, m)
        object.__setattr__(self, "s", s)
        for name, arr in arrays.items():
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "W1", W1)
        object.__setattr__(self, "W2", W2)
        closed_loop_map(arrays["S_tilde"][:1], arrays["V"][:1], arrays["J"][:1],
                        arrays["G"][:1], np.zeros((1, m, r)), W1[:1], W2[:1])  # shape check

    @classmethod
    def from_model(cls, model: FittedModel, s: ArrayLike, W1: Weight = None,
                   W2: Weight = None) -> GeneralizedPlant:
        """The plant of the fitted power laws (eqs. 37–38) at ``s``.

        Parameters
        ----------
        model : FittedModel
            The fitted model.
        s : array_like, shape (n_freq,)
            Laplace variable ``jω``.
        W1 : Weight, optional
            Weight on ``b̃`` (default the identity).
        W2 : Weight, optional
            Weight on ``u`` (default zero).

        Returns
        -------
        GeneralizedPlant
        """
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        S, V, J, G = model.evaluate(s)
        return cls(s, S, V, J, G, W1, W2)  # type: ignore[arg-type]

    def matrix(self) -> NDArray[np.complex128]:
        """The block matrix of eq. (27).

        Returns
        -------
        ndarray, shape (n_freq, k1 + k2 + r, p + m)
            ``[[W1 S̃, W1 V], [O, W2], [J, G]]``.
        """
        nf, p = self.S_tilde.shape[0], self.S_tilde.shape[-1]
        k2 = self.W2.shape[-2]
        top = np.concatenate([self.W1 @ self.S_tilde, self.W1 @ self.V], -1)
        mid = np.concatenate([np.zeros((nf, k2, p)), self.W2], -1)
        bot = np.concatenate([self.J, self.G], -1)
        return np.concatenate([top, mid, bot], -2)

    def closed_loop(self, P: CompensatorLike) -> NDArray[np.complex128]:
        """``D`` of eq. (26) for ``u = P y``.

        Parameters
        ----------
        P : CompensatorLike
            A callable of ``s``, a constant or matrix gain, or response data (see
            :func:`evaluate_compensator`).

        Returns
        -------
        ndarray, shape (n_freq, k1 + k2, p)
            The closed-loop map (:func:`closed_loop_map`).
        """
        m, r = self.V.shape[-1], self.J.shape[-2]
        Pm = evaluate_compensator(P, self.s, m, r)
        return closed_loop_map(self.S_tilde, self.V, self.J, self.G, Pm, self.W1, self.W2)


def sigma_max(D: ArrayLike) -> NDArray[np.float64]:
    """Largest singular value ``σ̄(D(jω))`` per frequency, the quantity of eq. (25).

    Parameters
    ----------
    D : array_like, shape (n_freq, k, p)
        Frequency response of a closed-loop map (e.g. :func:`closed_loop_map`); any leading
        shape.

    Returns
    -------
    ndarray, shape (n_freq,)
        ``σ̄`` at each frequency.

    Examples
    --------
    >>> from wavenb.control import sigma_max
    >>> S0 = np.array([[1.0, 2.0], [0.0, -1.0]])  # the free end of eq. (37)
    >>> print(f"{sigma_max(S0[None])[0]:.4f} = 1 + sqrt(2)")
    2.4142 = 1 + sqrt(2)
    """
    return _largest_singular_value(np.asarray(check_finite_array("D", D)))


def _largest_singular_value(D: NDArray) -> NDArray[np.float64]:
    """``σ̄`` of each matrix of a batch ``(..., k, p)``, without checking the input.

    A row or a column is its 2-norm.  A matrix with two columns takes the largest eigenvalue
    of the 2 × 2 Gram matrix ``DᴴD = [[α, β], [β̄, γ]]``, ``(α + γ)/2 + hypot((α − γ)/2, |β|)``
    (two rows: the same with ``DDᴴ``), a sum of squares that loses nothing where the two
    singular values meet (as the free end's, both 1); larger matrices take LAPACK's SVD.  The
    closed forms run on ``D`` divided by its largest entry (no overflow) and agree with the
    SVD to a few units in the last place, several times faster on the batches of
    ``scan_gain``.
    """
    D = np.asarray(D)
    k, p = D.shape[-2:]
    if min(k, p) == 0:
        return np.zeros(D.shape[:-2])
    if min(k, p) > 2:
        return np.linalg.svd(D, compute_uv=False)[..., 0]
    scale = np.max(np.abs(D), axis=(-2, -1), keepdims=True)
    X = D / np.where(scale > 0, scale, 1.0)
    scale = scale[..., 0, 0]
    if min(k, p) == 1:
        return scale * np.sqrt(np.sum(X.real**2 + X.imag**2, axis=(-2, -1)))
    if p != 2:
        X = np.swapaxes(X, -1, -2)          # two rows: the Gram matrix of the rows, DDᴴ
    u, v = X[..., 0], X[..., 1]             # the two columns
    alpha = np.sum(u.real**2 + u.imag**2, axis=-1)
    gamma = np.sum(v.real**2 + v.imag**2, axis=-1)
    beta = np.abs(np.sum(np.conj(u) * v, axis=-1))
    return scale * np.sqrt((alpha + gamma) / 2 + np.hypot((alpha - gamma) / 2, beta))


def hinf_norm_on_grid(D: ArrayLike) -> float:
    """``‖D‖∞ ≈ max_ω σ̄(D(jω))`` over the sampled frequencies (eqs. 25, A1).

    A lower bound of the true norm, exact when the grid holds the worst frequency (a
    frequency-independent ``D``, as with the design of eq. 39).

    Parameters
    ----------
    D : array_like, shape (n_freq, k, p)
        Frequency response of the closed-loop map.

    Returns
    -------
    float
        The largest ``σ̄`` on the grid.

    Examples
    --------
    >>> from wavenb.control import hinf_norm_on_grid
    >>> D = np.zeros((3, 2, 2))
    >>> D[:, 0, 0] = [0.5, 2.0, 1.0]
    >>> hinf_norm_on_grid(D)
    2.0
    """
    return float(np.max(sigma_max(D)))



def propagating_reflection(S_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Reflection of the propagating wave into itself, ``r11`` of ``r = Q̃ S̃ Q̃⁻¹``.

    ``Q̃`` takes the real-Jordan waves of eqs. (11)–(13) back to the complex wave basis.
    Batched over leading axes.  ``|r11|²`` is the fraction of the power of an incident
    propagating wave that is reflected as a propagating wave.

    Parameters
    ----------
    S_tilde : array_like, shape (..., 2, 2)
        Scattering matrix in the real-Jordan basis (e.g. the closed-loop rows of ``D``).

    Returns
    -------
    ndarray, shape (...)
        Complex ``r11``.

    Examples
    --------
    An uncontrolled free end reflects all the power of a propagating wave (``|r11| = 1``):

    >>> from wavenb.control import propagating_reflection
    >>> r = propagating_reflection(np.array([[1.0, 2.0], [0.0, -1.0]]))
    >>> print(f"|r11| = {abs(r):.4f}")
    |r11| = 1.0000
    """
    S = np.asarray(check_finite_array("S_tilde", S_tilde), dtype=complex)
    return (Q_TILDE @ S @ Q_TILDE_INV)[..., 0, 0]


def actuator_power(P: CompensatorLike, omega: ArrayLike) -> NDArray[np.float64]:
    """Time-averaged power the actuator delivers to the beam per unit ``|y|²``.

    With ``u = P y`` the external force along ``+y`` and the velocity ``jω y``:
    ``Π = ½ Re(u · conj(jω y)) = ½ |y|² Re(P(jω) · (−jω))``.  For ``P = g s^{3/2}``
    (eq. 39), ``Π / |y|² = g ω^{5/2} / (2√2)``: ``g < 0`` extracts power from the beam.

    Parameters
    ----------
    P : CompensatorLike
        The compensator (callable of ``s``, constant, or response data).
    omega : array_like
        Angular frequencies [rad/s].

    Returns
    -------
    ndarray
        ``Π / |y|²`` [W/m²], the shape of ``omega``; negative where the actuator absorbs.

    Examples
    --------
    >>> from wavenb.control import actuator_power, fractional_compensator
    >>> pw = actuator_power(fractional_compensator(-1.0, 1.5), np.array([1.0, 4.0]))
    >>> print(np.round(pw * 2 * np.sqrt(2), 10))  # −ω^{5/2}
    [ -1. -32.]
    """
    omega = np.asarray(check_finite_array("omega", omega), dtype=float)
    s = 1j * omega.ravel()
    p = evaluate_compensator(P, s)[:, 0, 0].reshape(omega.shape)
    return 0.5 * np.real(p * np.conj(1j * omega))


def scan_gain(plant: GeneralizedPlant, gains: ArrayLike, exponent: float,
              rows: slice | Sequence[int] | None = None) -> NDArray[np.float64]:
    """``‖D‖∞`` on the plant's grid for ``P = g s^exponent``, for each ``g`` in ``gains``.

    A brute-force view of the H∞ problem of eqs. (25)–(27) restricted to the compensators of
    eq. (39).  Batched over gains and frequencies.

    Parameters
    ----------
    plant : GeneralizedPlant
        The plant of eq. (27) on a frequency grid.
    gains : array_like, shape (n_gains,)
        Gains ``g`` to try.
    exponent : float
        Exponent of the compensator.
    rows : slice or sequence of int, optional
        Rows of ``D`` to keep (e.g. ``[0]`` for the reflected ``b̃₁`` only, the same as
        ``W1 = diag(1, 0)``); default all.

    Returns
    -------
    ndarray, shape (n_gains,)
        ``max_ω σ̄(D)`` for each gain.

    Examples
    --------
    >>> import wavenb as wn
    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> omega = 2 * np.pi * np.logspace(0, 3, 61)
    >>> rel = wn.free_end_relations(omega, paper.BEAM)
    >>> model = FittedModel.fit(omega, rel.S, rel.V, rel.J, rel.G, (1.0, 1.0e3))
    >>> from wavenb.control import GeneralizedPlant, scan_gain
    >>> plant = GeneralizedPlant.from_model(model, 1j * omega)
    >>> norms = scan_gain(plant, [-3000.0, -2300.0, -1500.0], 1.5, rows=[0])
    >>> print(np.round(norms, 4))  # the paper's g = −2.3e3 is near the best
    [0.7191 0.7071 0.7501]
    """
    g = np.atleast_1d(np.asarray(check_finite_array("gains", gains), dtype=float))
    exponent = check_finite("exponent", exponent)
    base = np.power(plant.s, exponent)
    P = g[:, None, None, None] * base[None, :, None, None]
    D = closed_loop_map(plant.S_tilde[None], plant.V[None], plant.J[None], plant.G[None], P,
                        plant.W1[None], plant.W2[None])
    if rows is not None:
        D = D[..., rows, :] if isinstance(rows, slice) else D[..., list(rows), :]
    return np.max(_largest_singular_value(D), axis=-1)
