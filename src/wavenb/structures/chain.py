"""The multispan beam of section 4: a chain of beam cells, solved by the one wave engine.

The structure (see the README, "Conventions"): ``N`` identical spans of length ``l``, each
``m`` Hermite elements (the paper: ``m = 1``); node 0 is free and carries the force actuator
``u``, the displacement sensor ``y = y_0`` and the disturbance force; nodes ``1 … N−1`` are
elastic supports (``k1``, ``k2``); node ``N`` is clamped.

:class:`MultiSpanBeam` is a convenience: its span is the FE cell
:func:`wavenb.model.beam_cell` and the structure is the :class:`FECellChain` of ``N`` of
them, which does every computation (waves, junction scattering, the star products, the
clamped end, the free face, and the condensation where the span is short against the
wavelength: :func:`~wavenb.structures.cell_chain.low_frequency_mask`).  The independent
global FE model that validates it is :mod:`wavenb.structures.fe`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import check_instance, check_positive_int
from ..model.fe_cell import FECell, beam_cell
from ..model.parameters import BeamParameters, SupportParameters
from .cell_chain import Compensator, FECellChain, FECellChainWaves

__all__ = ["MultiSpanBeam"]


@dataclass(frozen=True)
class MultiSpanBeam:
    """``n_spans`` identical spans, free at node 0, supports at 1…N−1, clamped at node N.

    Parameters
    ----------
    n_spans : int
        Number of spans ``N ≥ 1``.
    beam : BeamParameters
        The span.
    support : SupportParameters
        The springs at every interior node.
    elements : int, optional
        Hermite elements per span ``m ≥ 1`` (default 1: one span is one element).

    Attributes
    ----------
    length : float
        Total length ``N l`` in m.
    cell : FECell
        The span as an FE cell (:func:`wavenb.model.beam_cell`).
    chain : FECellChain
        The structure as a chain of that cell, which computes everything.
    mesh_element : BeamParameters
        The element of the global FE mesh (``l / m``).
    elements_per_span : int
        Elements of the FE mesh per span, ``m``.

    Raises
    ------
    ValueError
        If ``n_spans`` or ``elements`` is not a positive integer, or ``beam`` / ``support``
        have the wrong type.

    Examples
    --------
    The free-end receptance from waves alone agrees with the global FE model with every node
    kept (:func:`wavenb.fe_receptance`), open loop and with a compensator ``u = P y_0``:

    >>> import numpy as np
    >>> import wavenb as wn
    >>> beam = wn.BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1e-7)
    >>> support = wn.SupportParameters(k1=1.0e5, k2=1.0e5)
    >>> structure = wn.MultiSpanBeam(n_spans=10, beam=beam, support=support)
    >>> print(f"{structure.length:.1f} m")
    4.0 m
    >>> omega = 2 * np.pi * np.array([5.0, 50.0, 500.0])
    >>> h = structure.receptance(omega)
    >>> bool(np.allclose(h, wn.fe_receptance(structure, omega), rtol=1e-9, atol=0))
    True
    >>> P = lambda s: -2.3e3 * s**1.5                   # u = P(s) y_0
    >>> h_closed = structure.receptance(omega, P)
    >>> bool(np.allclose(h_closed, wn.fe_receptance(structure, omega, P), rtol=1e-9, atol=0))
    True

    Each span of three elements, against the global FE mesh of thirty:

    >>> fine = wn.MultiSpanBeam(10, beam, support, elements=3)
    >>> fine.elements_per_span, f"{fine.mesh_element.length:.4f} m"
    (3, '0.1333 m')
    >>> bool(np.allclose(fine.receptance(omega), wn.fe_receptance(fine, omega),
    ...                  rtol=1e-9, atol=0))
    True
    """

    n_spans: int
    beam: BeamParameters
    support: SupportParameters
    elements: int = 1

    def __post_init__(self) -> None:
        object.__setattr__(self, "n_spans", check_positive_int("n_spans", self.n_spans))
        check_instance("beam", self.beam, BeamParameters)
        check_instance("support", self.support, SupportParameters)
        object.__setattr__(self, "elements", check_positive_int("elements", self.elements))

    @property
    def length(self) -> float:
        """Total length ``N l`` in m."""
        return self.n_spans * self.beam.length

    @cached_property
    def cell(self) -> FECell:
        """The span as an FE cell (:func:`wavenb.model.beam_cell`)."""
        return beam_cell(self.beam, self.elements, self.support)

    @cached_property
    def chain(self) -> FECellChain:
        """The structure as an :class:`FECellChain` of :attr:`cell`."""
        return FECellChain(self.cell, self.n_spans)

    @property
    def mesh_element(self) -> BeamParameters:
        """The element of the global FE mesh (``l / m``)."""
        b = self.beam
        return BeamParameters(b.EI, b.rhoA, b.length / self.elements, b.eps)

    @property
    def elements_per_span(self) -> int:
        """Elements of the FE mesh per span, ``m``."""
        return self.elements

    def waves(self, omega: ArrayLike) -> FECellChainWaves:
        """The wave relations at the frequencies ``omega`` (:meth:`FECellChain.waves`).

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω ≥ 0``.

        Returns
        -------
        FECellChainWaves
            The wave relations of this structure at ``omega`` (computed on first use).
        """
        return self.chain.waves(omega)

    def receptance(self, omega: ArrayLike, compensator: Compensator | None = None
                   ) -> NDArray[np.complex128]:
        """Free-end receptance ``y_0/f`` (m/N), open or closed loop (by :attr:`chain`).

        With a compensator ``P``, the force at node 0 is ``u = P y_0 + f`` (Figure 6).

        Parameters
        ----------
        omega : array_like
            Angular frequencies in rad/s, any shape, ``ω ≥ 0`` (``ω = 0``: the static
            compliance).
        compensator : Compensator, optional
            ``P(s)``, called with ``s = jω``; ``None`` (default) for the open loop.

        Returns
        -------
        ndarray
            Complex receptance in m/N, the shape of ``omega``.
        """
        return self.chain.receptance(omega, compensator)
