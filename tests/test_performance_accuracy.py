"""Accuracy of the fast wave model at scale (issue 7), against independent global FE solves.

The reference is the global FE model assembled here directly from the element impedance
(eq. 2) and the support springs, in LAPACK band storage, and solved at every frequency with
``scipy.linalg.solve_banded`` (partial pivoting).  It shares nothing with the wave machinery
(no transfer matrix, no eigen-decomposition, no scattering).  It is itself checked against
the dense :func:`wavenb.structures.fe_receptance`.
"""

from __future__ import annotations

import time
import tracemalloc

import numpy as np
import pytest
import scipy.linalg

from wavenb import (
    BeamParameters,
    MultiSpanBeam,
    SupportParameters,
    fe_receptance,
    fractional_compensator,
    paper,
)
from wavenb.model import impedance

GAIN = -2300.0
F_MIN, F_MAX = 1.0, 1.0e4


def banded_fe_receptance(structure: MultiSpanBeam, omega: np.ndarray, compensator=None
                         ) -> np.ndarray:
    """``y_0/f`` from the banded global FE matrix, one ``solve_banded`` per frequency."""
    n = structure.n_spans
    u = 3  # dof 2i couples with 2i + 3
    z = impedance(omega, structure.beam)
    ab = np.zeros((omega.size, 2 * u + 1, 2 * n + 2), dtype=complex)
    for a in range(4):
        for b in range(4):
            # entry (2e + a, 2e + b) sits at ab[u + a − b, 2e + b]
            ab[:, u + a - b, b: b + 2 * n: 2] += z[:, a, b][:, None]
    ab[:, u, 2: 2 * n: 2] += structure.support.k1  # y of nodes 1 … N−1
    ab[:, u, 3: 2 * n: 2] += structure.support.k2  # θ of nodes 1 … N−1
    if compensator is not None:
        ab[:, u, 0] -= compensator(1j * omega)
    ab = ab[:, :, : 2 * n]  # node N clamped: drop its dofs (corner entries are not referenced)
    rhs = np.zeros(2 * n, dtype=complex)
    rhs[0] = 1.0
    return np.array([scipy.linalg.solve_banded((u, u), ab[k], rhs, check_finite=False)[0]
                     for k in range(omega.size)])


def _grid(points: int) -> np.ndarray:
    f = np.geomspace(F_MIN, F_MAX, points)
    f[0], f[-1] = F_MIN, F_MAX
    return 2 * np.pi * f


def _rel(h: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(h - ref) / np.abs(ref)))


def test_banded_reference_matches_dense_fe():
    structure = MultiSpanBeam(7, paper.BEAM, SupportParameters(3e4, 2e5))
    omega = _grid(60)
    comp = fractional_compensator(GAIN, 1.5)
    for c in (None, comp):
        assert _rel(banded_fe_receptance(structure, omega, c),
                    fe_receptance(structure, omega, c)) < 1e-9


@pytest.mark.parametrize("n_spans", [1, 2, 3, 10, 64, 65, 200])
@pytest.mark.parametrize("closed", [False, True])
def test_wave_model_matches_fe_across_the_range(n_spans, closed):
    structure = paper.beam(n_spans)
    omega = _grid(120 if n_spans <= 65 else 60)
    comp = fractional_compensator(GAIN, 1.5) if closed else None
    h = structure.receptance(omega, comp)
    ref = (fe_receptance(structure, omega, comp) if n_spans <= 10
           else banded_fe_receptance(structure, omega, comp))
    assert np.all(np.isfinite(h))
    assert _rel(h, ref) < 1e-9


@pytest.mark.parametrize("closed", [False, True])
def test_wave_model_at_1000_spans_up_to_10khz(closed):
    """Issue 7 target: relative error ≤ 1e-8 at 1000 spans, 1 Hz … 10 kHz."""
    structure = paper.beam(1000)
    omega = _grid(50)
    assert omega[-1] == 2 * np.pi * F_MAX
    comp = fractional_compensator(GAIN, 1.5) if closed else None
    h = structure.receptance(omega, comp)
    ref = banded_fe_receptance(structure, omega, comp)
    assert _rel(h, ref) <= 1e-8


def test_other_parameters_at_scale():
    beam = BeamParameters(EI=5.0e5, rhoA=30.0, length=0.25, eps=1e-4)
    structure = MultiSpanBeam(333, beam, SupportParameters(k1=2e6, k2=0.0))
    omega = _grid(40)
    comp = fractional_compensator(-50.0, 1.5)
    for c in (None, comp):
        assert _rel(structure.receptance(omega, c), banded_fe_receptance(structure, omega, c)
                    ) <= 1e-8


def test_doubling_equals_node_by_node_recursion():
    """``R_0`` by repeated squaring equals the face-by-face Riccati recursion: the free-end
    receptance from the one (:meth:`receptance`) and from the other
    (:meth:`node_displacements`, which walks the reflections of :meth:`reflections`)."""
    model = paper.beam(1000).waves(_grid(40))
    assert np.all(model.method == "waves")
    by_doubling = model.receptance()
    by_walk = model.node_displacements([0])[..., 0, 0]
    assert np.max(np.abs(by_walk / by_doubling - 1)) < 1e-9


def test_memory_and_time_do_not_grow_with_the_chain():
    """No ``(nf, N, …)`` storage: peak memory for 10⁵ spans is that of 10 spans."""
    omega = _grid(500)
    peaks, times = [], []
    for n in (10, 100_000):
        structure = paper.beam(n)
        structure.receptance(omega[:3])  # warm caches (lambdified element matrices)
        tracemalloc.start()
        start = time.perf_counter()
        h = structure.receptance(omega)
        times.append(time.perf_counter() - start)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
        assert np.all(np.isfinite(h))
    assert peaks[1] < 2 * peaks[0]
    assert times[1] < 20 * times[0] + 0.5
