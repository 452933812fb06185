"""Sweeps and parameter studies on a dask.distributed cluster give the in-process numbers.

A ``dask.distributed.Client`` has ``submit`` returning futures with ``result()``, which is all
``executor=`` asks for (:func:`wavenb._memory.map_chunks`); ``Client.get_executor()`` wraps
it as a :class:`concurrent.futures.Executor`.  The cluster's workers are separate processes
(spawned: they inherit this process's environment, ``OPENBLAS_NUM_THREADS=1`` from the
Makefile among it), so "identical" is ``np.array_equal``, not a tolerance: every chunk is the
same computation on the same inputs wherever it runs.
"""

from __future__ import annotations

import warnings
from concurrent.futures import Executor

import numpy as np
import pytest

import wavenb as wn
from wavenb.analysis import peak_attenuation_study, undamped_frequencies, viscous_damping
from wavenb.analysis.design_space import best_damping_gain, fractional_root_locus
from wavenb.control import fractional_compensator
from wavenb.structures import FECellChain
from wavenb.waves.general import frequency_plan


@pytest.fixture(scope="module")
def client():
    # Imported here, not at collection: every xdist worker collects this module, one runs it
    # (0.5 s of imports saved in each of the others).
    distributed = pytest.importorskip(
        "distributed", reason="the dask cluster test needs dask[distributed] (pip install "
                              "wavenb[parallel]; environment.txt pins it)")
    # Two worker processes, one thread each; no dashboard (no port to bind, nothing to serve).
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as c:
        yield c


def _zigzag_chain(n_spans: int) -> FECellChain:
    frame = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2, eps=1e-3)
    return FECellChain(wn.zigzag_cell(frame, np.deg2rad(20.0),
                                      support=np.diag([1e6, 1e5, 1e5])), n_spans)


def test_the_client_and_its_executor_are_executors(client):
    assert callable(client.submit)
    assert isinstance(client.get_executor(), Executor)


@pytest.mark.parametrize("how", ["client", "get_executor"])
def test_a_frequency_sweep_on_a_local_cluster_is_bit_identical(client, how, monkeypatch):
    monkeypatch.setenv("WAVENB_MEMORY", "500K")                # chunks of ten frequencies
    chain = _zigzag_chain(10)
    omega = 2 * np.pi * np.geomspace(1.0, 1e4, 40)
    assert len(frequency_plan(chain.cell, omega.size)) == 4
    executor = client if how == "client" else client.get_executor()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wn.waves.WaveConditioningWarning)
        here = chain.receptance(omega)
        there = chain.receptance(omega, executor=executor)
        waves_here = wn.fe_cell_waves(chain.cell, omega)
        waves_there = wn.fe_cell_waves(chain.cell, omega, executor=executor)
    assert np.array_equal(there, here)
    assert np.array_equal(waves_there.eigenvalues, waves_here.eigenvalues)
    assert np.array_equal(waves_there.Y, waves_here.Y)


def test_a_parameter_study_on_a_local_cluster_is_bit_identical(client):
    from wavenb import paper

    P = fractional_compensator(-2.3e3, 1.5)          # a closure: dask pickles it
    args = ([1.0e4, 1.0e5], [2, 3], P, (1.0, 1.0e3))
    here = peak_attenuation_study(*args, beam=paper.BEAM, grid_points=60)
    there = peak_attenuation_study(*args, beam=paper.BEAM, grid_points=60, executor=client)
    for field in ("open_peak", "closed_peak", "attenuation_db", "mode_attenuation_min_db",
                  "mode_attenuation_median_db", "modes"):
        assert np.array_equal(getattr(there, field), getattr(here, field), equal_nan=True), field
    assert here.modes.min() > 0 and np.all(np.isfinite(here.attenuation_db))


def test_a_root_locus_over_gains_on_a_local_cluster_is_bit_identical(client):
    from wavenb import paper

    fe = wn.fe_matrices(paper.beam())
    C = viscous_damping(fe, undamped_frequencies(fe)[0])
    gains = -np.geomspace(1e2, 1e4, 7)
    here = fractional_root_locus(fe, C, gains, 1.5, modes=4)
    there = fractional_root_locus(fe, C, gains, 1.5, modes=4, executor=client, chunk=3)
    assert np.array_equal(there.s, here.s) and np.array_equal(there.unstable, here.unstable)
    best_here = best_damping_gain(fe, C, (-1e2, -1e4), exponent=1.5, points=21)
    best_there = best_damping_gain(fe, C, (-1e2, -1e4), exponent=1.5, points=21,
                                   executor=client)
    assert best_there == best_here


def test_a_study_refuses_an_executor_without_submit():
    from wavenb import paper

    with pytest.raises(ValueError, match="executor must have a submit method"):
        peak_attenuation_study([1e5], [2], fractional_compensator(-2.3e3, 1.5), (1.0, 1e3),
                               beam=paper.BEAM, grid_points=10, executor=object())


def test_a_locus_refuses_a_bad_chunk():
    from wavenb import paper

    fe = wn.fe_matrices(paper.beam())
    with pytest.raises(ValueError, match="chunk"):
        fractional_root_locus(fe, np.zeros_like(fe.mass), [-1e3], 1.5, modes=2,
                              executor=object(), chunk=0)
