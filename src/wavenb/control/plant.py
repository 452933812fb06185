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
from .model import FittedModel

__all__ = ["closed_loop_map", "GeneralizedPlant", "sigma_max", "hinf_norm_on_grid",
           "scan_gain", "propagating_reflection", "actuator_power"]


def closed_loop_map(S_tilde: ArrayLike, V: ArrayLike, J: ArrayLike, G: ArrayLike,
                    P: ArrayLike, W1: ArrayLike | None = None, W2: ArrayLike | None = None
                    ) -> NDArray[np.complex128]:
    """``D = [W1 S̃; O] + [W1 V; W2] P (I − G P)⁻¹ J`` of eq. (26) (``P`` restored), batched.

    Parameters
    ----------
    S_tilde : array, (n_freq, p, p)
    V : array, (n_freq, p, m)
    J : array, (n_freq, r, p)
    G : array, (n_freq, r, m)
    P : array, (n_freq, m, r)
        Compensator response, ``u = P y``.
    W1 : array, (n_freq, k1, p) or (k1, p), optional
        Default the identity.
    W2 : array, (n_freq, k2, m) or (k2, m), optional
        Default ``O`` (m × m zeros).

    Returns
    -------
    ndarray, (n_freq, k1 + k2, p)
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
    data (``S̃, V, J, G`` of eqs. 23, 21) or from a :class:`FittedModel`.

    Attributes
    ----------
    s : ndarray, (n_freq,)
        Laplace variable ``jω``.
    S_tilde, V, J, G : ndarray
        Shapes ``(n_freq, p, p)``, ``(n_freq, p, m)``, ``(n_freq, r, p)``, ``(n_freq, r, m)``.
    W1, W2 : ndarray
        ``(n_freq, k1, p)`` and ``(n_freq, k2, m)``.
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
        """The plant of the fitted power laws (eqs. 37–38) at ``s``."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        S, V, J, G = model.evaluate(s)
        return cls(s, S, V, J, G, W1, W2)  # type: ignore[arg-type]

    def matrix(self) -> NDArray[np.complex128]:
        """The block matrix of eq. (27), ``(n_freq, k1 + k2 + r, p + m)``."""
        nf, p = self.S_tilde.shape[0], self.S_tilde.shape[-1]
        k2 = self.W2.shape[-2]
        top = np.concatenate([self.W1 @ self.S_tilde, self.W1 @ self.V], -1)
        mid = np.concatenate([np.zeros((nf, k2, p)), self.W2], -1)
        bot = np.concatenate([self.J, self.G], -1)
        return np.concatenate([top, mid, bot], -2)

    def closed_loop(self, P: CompensatorLike) -> NDArray[np.complex128]:
        """``D`` of eq. (26) for ``u = P y``; ``P`` a callable of ``s`` or response data."""
        m, r = self.V.shape[-1], self.J.shape[-2]
        Pm = evaluate_compensator(P, self.s, m, r)
        return closed_loop_map(self.S_tilde, self.V, self.J, self.G, Pm, self.W1, self.W2)


def sigma_max(D: ArrayLike) -> NDArray[np.float64]:
    """Largest singular value ``σ̄(D(jω))`` per frequency, shape ``(n_freq,)``."""
    D = np.asarray(check_finite_array("D", D))
    return np.linalg.svd(D, compute_uv=False)[..., 0]


def hinf_norm_on_grid(D: ArrayLike) -> float:
    """``‖D‖∞ ≈ max_ω σ̄(D(jω))`` over the sampled frequencies (eq. A1)."""
    return float(np.max(sigma_max(D)))



def propagating_reflection(S_tilde: ArrayLike) -> NDArray[np.complex128]:
    """Reflection of the propagating wave into itself, ``r11`` of ``r = Q̃ S̃ Q̃⁻¹``.

    Batched over leading axes.  ``|r11|²`` is the fraction of the power of an incident
    propagating wave that is reflected as a propagating wave.
    """
    S = np.asarray(check_finite_array("S_tilde", S_tilde), dtype=complex)
    return (Q_TILDE @ S @ Q_TILDE_INV)[..., 0, 0]


def actuator_power(P: CompensatorLike, omega: ArrayLike) -> NDArray[np.float64]:
    """Time-averaged power the actuator delivers to the beam per unit ``|y|²``.

    With ``u = P y`` the external force along ``+y`` and the velocity ``jω y``:
    ``Π = ½ Re(u · conj(jω y)) = ½ |y|² Re(P(jω) · (−jω))``.  For ``P = g s^{3/2}``,
    ``Π / |y|² = g ω^{5/2} / (2√2)``: ``g < 0`` extracts power from the beam.
    """
    omega = np.asarray(check_finite_array("omega", omega), dtype=float)
    s = 1j * omega.ravel()
    p = evaluate_compensator(P, s)[:, 0, 0].reshape(omega.shape)
    return 0.5 * np.real(p * np.conj(1j * omega))


def scan_gain(plant: GeneralizedPlant, gains: ArrayLike, exponent: float = 1.5,
              rows: slice | Sequence[int] | None = None) -> NDArray[np.float64]:
    """``‖D‖∞`` on the plant's grid for ``P = g s^exponent``, for each ``g`` in ``gains``.

    ``rows`` selects rows of ``D`` (e.g. ``[0]`` for the reflected ``b̃₁`` only, the same as
    ``W1 = diag(1, 0)``).  Batched over gains and frequencies.
    """
    g = np.atleast_1d(np.asarray(check_finite_array("gains", gains), dtype=float))
    exponent = check_finite("exponent", exponent)
    base = np.power(plant.s, exponent)
    P = g[:, None, None, None] * base[None, :, None, None]
    D = closed_loop_map(plant.S_tilde[None], plant.V[None], plant.J[None], plant.G[None], P,
                        plant.W1[None], plant.W2[None])
    if rows is not None:
        D = D[..., rows, :] if isinstance(rows, slice) else D[..., list(rows), :]
    return np.max(np.linalg.svd(D, compute_uv=False)[..., 0], axis=-1)
