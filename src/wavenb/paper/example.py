"""The paper's example (section 4): a 10-span elastically supported beam.

Ten elements of 0.4 m (a 4.0 m beam) with ``EI = 2.0e6 N m²``, ``ρA = 89 kg/m`` and a loss
factor ``ε = 1.0e-7``; springs ``k1 = 1.0e5 N/m`` and ``k2 = 1.0e5 N m/rad`` at the nine
interior nodes; node 0 free (actuator, sensor, disturbance), node 10 clamped.  These are the
only places where the example's numbers are written; the library takes them as arguments.
"""

from __future__ import annotations

from ..model.parameters import BeamParameters, SupportParameters
from ..structures import MultiSpanBeam

__all__ = ["BEAM", "SUPPORT", "N_SPANS", "COMPENSATOR_EXPONENT", "FIT_BAND_HZ", "beam",
           "structural_zeros"]

BEAM = BeamParameters(EI=2.0e6, rhoA=89.0, length=0.4, eps=1.0e-7)
"""One element (one span) of the example."""

SUPPORT = SupportParameters(k1=1.0e5, k2=1.0e5)
"""The springs at every interior node."""

N_SPANS = 10
"""Spans (elements) of the example beam."""

COMPENSATOR_EXPONENT = 1.5
"""The exponent of ``P = g s^{3/2}`` (eq. 39)."""

FIT_BAND_HZ = (1.0, 1.0e3)
"""The band below which the paper says its model is reliable ("below 10³ Hz")."""


def beam(n_spans: int = N_SPANS) -> MultiSpanBeam:
    """The example's multispan beam (section 4); ``n_spans`` gives the N-span variant.

    Spans of :data:`BEAM` (length, ``EI``, ``ρA``, ``ε``) with the springs :data:`SUPPORT` at
    the interior nodes: node 0 free (actuator ``u``, sensor ``y = y_0``, disturbance ``f``),
    nodes ``1 … N−1`` supported, node ``N`` clamped, as in Figure 3.

    Parameters
    ----------
    n_spans : int, optional
        Number of spans ``N`` (default :data:`N_SPANS`, the paper's ten elements).

    Returns
    -------
    wavenb.structures.MultiSpanBeam
        The beam, ``n_spans · BEAM.length`` long.

    Examples
    --------
    >>> from wavenb import paper
    >>> b = paper.beam()
    >>> b.n_spans, b.length
    (10, 4.0)
    >>> paper.beam(3).n_spans
    3
    """
    return MultiSpanBeam(n_spans, BEAM, SUPPORT)


def structural_zeros() -> dict[str, bool]:
    """The entries of eqs. (33)–(36) that vanish for the uniform continuous beam.

    Section 4 sets the small terms of eq. (37) to zero because the continuous beam has exact
    zeros there; this computes the mask from the reference (at ``ω = 1``; the zeros hold at
    every frequency) instead of typing it.

    Returns
    -------
    dict of str to bool
        ``True`` for each of ``"S11" … "S22"``, ``"V1"``, ``"V2"``, ``"J1"``, ``"J2"``, ``"G"``
        that vanishes for the continuous Euler–Bernoulli beam of :data:`BEAM` (below 1e-12
        of the largest entry of its group, i.e. zero up to rounding).

    Examples
    --------
    >>> from wavenb import paper
    >>> sorted(name for name, zero in paper.structural_zeros().items() if zero)
    ['S21', 'V2']
    """
    import numpy as np

    from ..reference import free_end_scattering

    ref = free_end_scattering(1.0, BEAM.EI, BEAM.rhoA)
    S, V, J = np.asarray(ref.S), np.asarray(ref.V), np.asarray(ref.J)
    scale_s = max(float(np.max(np.abs(S))), 1.0)
    out = {f"S{i + 1}{k + 1}": bool(abs(S[i, k]) < 1e-12 * scale_s)
           for i in range(2) for k in range(2)}
    out.update({f"V{i + 1}": bool(abs(V[i]) < 1e-12 * np.max(np.abs(V))) for i in range(2)})
    out.update({f"J{i + 1}": bool(abs(J[i]) < 1e-12 * np.max(np.abs(J))) for i in range(2)})
    out["G"] = False
    return out
