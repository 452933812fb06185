"""The exact structure of the actuated free end: ``S0 + I = 2 V0 nᵀ``.

The beam element is mirror-symmetric, and the workbook pairs every left-going wave with the
mirror image of a right-going one (scaled to the same displacement ``y = 1``): under
``x → −x`` the state ``[y, θ, V, M]`` becomes ``[y, −θ, −V, M]``. In the real-Jordan basis,
with the same ``Q̃`` for both halves, the force rows of ``Ỹ`` therefore satisfy

    ``Ñ_a = diag(−1, 1) Ñ_b``       (shear row negated, moment row kept).

The free end driven by a shear force gives ``S0 = −Ñ_b⁻¹ Ñ_a`` and ``V0 = Ñ_b⁻¹ e1``
(eqs. 16–18 with ``u`` the shear), so

    ``S0 = Ñ_b⁻¹ diag(1, −1) Ñ_b = 2 V0 nᵀ − I``,  ``n`` the first (shear) row of ``Ñ_b``,

a reflection: ``S0² = I``, ``tr S0 = 0``, ``det S0 = −1`` and ``nᵀ V0 = 1``, at every
frequency, in pass and stop bands alike. Column by column, ``S11 + 1 = 2 n1 V1`` and
``S21 = 2 n1 V2``, so ``S21 = (S11 + 1) V2 / V1`` exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

__all__ = ["FreeEndIdentity", "free_end_identity", "s21_from_identity"]


@dataclass(frozen=True)
class FreeEndIdentity:
    """Residuals of the free-end identities over a frequency grid, each scaled and maximised.

    Parameters
    ----------
    rank_one : float
        ``max_ω ‖S0 + I − 2 V0 nᵀ‖ / (1 + ‖S0‖)``.
    involution : float
        ``max_ω ‖S0² − I‖ / (1 + ‖S0‖²)``.
    trace : float
        ``max_ω |tr S0| / (1 + ‖S0‖)``.
    n_dot_v : float
        ``max_ω |nᵀ V0 − 1|``.

    Examples
    --------
    >>> FreeEndIdentity(1e-16, 2e-16, 0.0, 1e-15).holds(1e-13)
    True
    >>> FreeEndIdentity(1e-9, 2e-16, 0.0, 1e-15).holds(1e-13)
    False
    """

    rank_one: float
    involution: float
    trace: float
    n_dot_v: float

    def holds(self, tol: float) -> bool:
        """Whether every residual is below ``tol``.

        Parameters
        ----------
        tol : float
            The bound each scaled residual must stay below.

        Returns
        -------
        bool
        """
        return max(self.rank_one, self.involution, self.trace, self.n_dot_v) < tol


def free_end_identity(S: npt.ArrayLike, V: npt.ArrayLike, n: npt.ArrayLike) -> FreeEndIdentity:
    """How well ``S0 + I = 2 V0 nᵀ`` and its consequences hold on computed free-end data.

    Parameters
    ----------
    S : array_like, shape (F, 2, 2)
        The free-end scattering matrix ``S0`` at ``F`` frequencies.
    V : array_like, shape (F, 2)
        The actuation vector ``V0`` (unit shear force).
    n : array_like, shape (F, 2)
        The shear row of ``Ñ_b`` (row 2 of ``Ỹ``, columns 0–1).

    Returns
    -------
    FreeEndIdentity
        The scaled residuals (``‖·‖`` is the largest absolute entry).

    Examples
    --------
    >>> import numpy as np
    >>> nb = np.array([[[2.0, 1.0], [1.0, 3.0]]])
    >>> S = np.linalg.inv(nb) @ np.diag([1.0, -1.0]) @ nb
    >>> V = np.linalg.solve(nb, np.array([[1.0], [0.0]]))[..., 0]
    >>> free_end_identity(S, V, nb[:, 0, :]).holds(1e-14)
    True
    """
    S = np.asarray(S, dtype=complex)
    V = np.asarray(V, dtype=complex)
    n = np.asarray(n, dtype=complex)
    if S.ndim != 3 or S.shape[1:] != (2, 2):
        raise ValueError(f"S must have shape (F, 2, 2), got {S.shape}")
    if V.shape != S.shape[:2] or n.shape != S.shape[:2]:
        raise ValueError(f"V and n must have shape {S.shape[:2]}, got {V.shape} and {n.shape}")
    eye = np.eye(2)
    size = np.max(np.abs(S), axis=(1, 2))

    def worst(a: np.ndarray, scale: np.ndarray) -> float:
        return float(np.max(np.max(np.abs(a).reshape(a.shape[0], -1), axis=1) / scale))

    return FreeEndIdentity(
        rank_one=worst(S + eye - 2 * V[:, :, None] * n[:, None, :], 1 + size),
        involution=worst(S @ S - eye, 1 + size ** 2),
        trace=worst(np.trace(S, axis1=1, axis2=2)[:, None], 1 + size),
        n_dot_v=float(np.max(np.abs(np.sum(n * V, axis=1) - 1))),
    )


def s21_from_identity(s11: complex, v1: complex, v2: complex) -> complex:
    """``S21 = (S11 + 1) V2 / V1``, the value the identity forces from the other entries.

    Parameters
    ----------
    s11, v1, v2 : complex
        ``S11``, ``V1`` and ``V2`` at one frequency (or their real power-law coefficients,
        the exponents then adding: ``s^0 · s^{3/2} / s^{−3/2} = s^3``).

    Returns
    -------
    complex

    Examples
    --------
    >>> s21_from_identity(1.0, 5.0e-4, -4.0e-17)
    -1.6e-13
    """
    if v1 == 0:
        raise ValueError("v1 must be nonzero")
    return (s11 + 1) * v2 / v1
