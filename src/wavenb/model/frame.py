"""A planar frame element (axial rod + Euler–Bernoulli bending) and the zigzag frame cell.

Evaluates the closed forms derived in :mod:`wavenb.symbolic.frame` (printed into
:mod:`wavenb.model._generated`).  Each node has the global DOFs ``[X, Y, θ]``.  The zigzag
cell is two elements of length ``l``, the first rising at angle ``+φ`` and the second
falling at ``−φ``: its faces are the two base nodes (3 DOFs each), the apex is interior, so a
chain of such cells carries 3 wave pairs (axial, propagating bending, evanescent bending at
``φ = 0``), coupled for ``φ ≠ 0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite, check_nonnegative, check_positive
from . import _generated as gen
from .fe_cell import FECell

__all__ = ["FrameParameters", "frame_element_matrices", "zigzag_cell"]


@dataclass(frozen=True)
class FrameParameters:
    """Section and material of a planar frame element.

    Parameters
    ----------
    EA : float
        Axial stiffness in N.
    EI : float
        Bending stiffness in N m².
    rhoA : float
        Mass per unit length in kg/m.
    length : float
        Element length in m.
    eps : float, optional
        Hysteretic loss factor on both stiffnesses (default 0).

    Raises
    ------
    ValueError
        If a stiffness, the mass or the length is not positive and finite, or ``eps < 0``.

    Examples
    --------
    >>> import wavenb as wn
    >>> frame = wn.FrameParameters(EA=4.0e8, EI=2.0e6, rhoA=89.0, length=0.2)
    >>> print(f"{frame.EA:.1e} N")
    4.0e+08 N
    """

    EA: float
    EI: float
    rhoA: float
    length: float
    eps: float = 0.0

    def __post_init__(self) -> None:
        for name in ("EA", "EI", "rhoA", "length"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        object.__setattr__(self, "eps", check_nonnegative("eps", self.eps))


def frame_element_matrices(frame: FrameParameters, angle: float
                           ) -> tuple[NDArray[np.complex128], NDArray[np.float64]]:
    """Stiffness and mass of one frame element inclined at ``angle`` (global axes).

    Parameters
    ----------
    frame : FrameParameters
        The element.
    angle : float
        Inclination ``φ`` in rad from the global ``X`` axis.

    Returns
    -------
    K, M : ndarray, shape (6, 6)
        Complex stiffness (``(1 + jε)`` included) and real mass on
        ``[X1, Y1, θ1, X2, Y2, θ2]``.

    Raises
    ------
    ValueError
        If ``angle`` is not finite.

    Examples
    --------
    A rigid translation costs no force, at any angle:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> frame = wn.FrameParameters(EA=4.0e8, EI=2.0e6, rhoA=89.0, length=0.2)
    >>> K, M = wn.model.frame_element_matrices(frame, 0.3)
    >>> bool(np.allclose(K @ [1, 2, 0, 1, 2, 0], 0, atol=1e-6))
    True
    """
    phi = check_finite("angle", angle)
    c, s = np.cos(phi), np.sin(phi)
    K = gen.frame_stiffness_matrix(frame.length, frame.EA, frame.EI, frame.eps, c, s)
    M = gen.frame_mass_matrix(frame.length, frame.rhoA, c, s)
    return K, M


def zigzag_cell(frame: FrameParameters, angle: float, support: ArrayLike | None = None
                ) -> FECell:
    """The zigzag cell: up at ``+φ`` to an interior apex, down at ``−φ`` (3 DOFs per face).

    Nodes: base ``A`` (left face, DOFs 0–2), apex ``B`` (interior, 3–5), base ``C`` (right
    face, 6–8); the cell is ``2 l cos φ`` long.  ``φ = 0`` is a straight two-element frame.

    Parameters
    ----------
    frame : FrameParameters
        Each of the two elements.
    angle : float
        ``φ`` in rad, ``|φ| < π/2``.
    support : array_like, shape (3, 3), optional
        Stiffness at every interior junction of a chain (e.g. ``diag(kX, kY, kθ)``).

    Returns
    -------
    FECell
        The cell, ``left = [0, 1, 2]``, ``right = [6, 7, 8]``.

    Raises
    ------
    ValueError
        If ``angle`` is not in ``(−π/2, π/2)``.

    Examples
    --------
    >>> import numpy as np
    >>> import wavenb as wn
    >>> frame = wn.FrameParameters(EA=4.0e8, EI=2.0e6, rhoA=89.0, length=0.2)
    >>> cell = wn.zigzag_cell(frame, np.deg2rad(20.0))
    >>> cell.n, cell.interior.tolist()
    (3, [3, 4, 5])
    """
    phi = check_finite("angle", angle)
    if not abs(phi) < np.pi / 2:
        raise ValueError(f"angle must lie in (−π/2, π/2) rad, got {phi!r}")
    K = np.zeros((9, 9), complex)
    M = np.zeros((9, 9))
    for start, a in ((0, phi), (3, -phi)):
        k, m = frame_element_matrices(frame, a)
        K[start:start + 6, start:start + 6] += k
        M[start:start + 6, start:start + 6] += m
    return FECell(K, M, left=[0, 1, 2], right=[6, 7, 8], support=support)
