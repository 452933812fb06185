"""Validation of the model against the exact continuous beam: the one analysis module that
imports :mod:`wavenb.reference` (the import contract ``reference`` in pyproject.toml allows
this module alone).  The reference only measures the model here; nothing it returns feeds a
model, a design or another module.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import as_frequencies
from ..model.fe_cell import beam_cell
from ..model.parameters import BeamParameters
from ..reference import wave_eigenvalues, wavenumber
from ..waves import fe_cell_waves

__all__ = ["lambda1_error"]


def lambda1_error(omega: ArrayLike, span: BeamParameters, elements: int
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Error of the cell's propagating eigenvalue against the continuous ``e^{−jkl}``.

    Returns ``(|λ1 − e^{−jkL}|, −arg λ1 / Re(kL) − 1)``: the absolute eigenvalue error and
    the relative phase (wavenumber) error, ``k`` the damped continuous wavenumber
    (:func:`wavenb.reference.wave_eigenvalues`).  The phase error is meaningful while
    ``kL < π`` for the element (below its first stop band).  ``λ1`` is the eigenvalue of the
    transfer matrix of eqs. (2)–(8) built from the elements of eqs. (28)–(29).

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], positive.
    span : BeamParameters
        The span (its length ``L`` is the cell length).
    elements : int
        Hermite elements per span, condensed into one cell.

    Returns
    -------
    abs_error, phase_error : ndarray
        Both the shape of ``omega``.

    Examples
    --------
    The error falls as the fourth power of the element length (16 times per halving):

    >>> from wavenb import paper
    >>> from wavenb.analysis import lambda1_error
    >>> omega = 2 * np.pi * np.array([100.0])
    >>> e1, _ = lambda1_error(omega, paper.BEAM, 1)
    >>> e2, _ = lambda1_error(omega, paper.BEAM, 2)
    >>> print(f"{e1[0]:.2e} {e1[0] / e2[0]:.1f}")
    1.25e-04 15.8
    """
    omega = as_frequencies(omega)
    lam1 = fe_cell_waves(beam_cell(span, elements), omega, warn=False).lam1
    ref, _ = wave_eigenvalues(omega, span.complex_rigidity, span.rhoA, span.length)
    kl = wavenumber(omega, span.complex_rigidity, span.rhoA) * span.length
    return np.abs(lam1 - ref), -np.angle(lam1) / kl.real - 1.0
