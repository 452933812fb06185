"""The wave engine on cells that nobody here wrote: scikit-fem's hexahedra (a solid bar with
108 DOFs per face) and the axisymmetric water-filled pipe in u–p form (47 DOFs per face,
unsymmetric K and M; the same matrices as pywfe's published pipe, see test_skfem_cells.py).

References, independent of :mod:`wavenb.waves`: QZ on the condensed and scaled pencil
(:func:`test_skfem_cells.cell_eigenvalues`, the pressure rows made symmetric by ``−1/(ω²ρ_f)``),
and the global FE of the chain with every DOF kept, refined in double-double.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

pytest.importorskip("skfem", reason="the FE cells need scikit-fem (pip install wavenb[fe])")

from test_skfem_cells import BAR, PIPE, STEEL, cell_eigenvalues  # noqa: E402

import wavenb as wn  # noqa: E402
from wavenb.model.skfem_cells import solid_bar_cell, water_pipe_cell  # noqa: E402
from wavenb.structures.fe import fe_receptance  # noqa: E402

FREQUENCIES = (100.0, 1000.0, 5000.0)


@pytest.fixture(scope="module")
def bar():
    export = solid_bar_cell(**BAR, **STEEL, eta=1e-3)
    return export, wn.FECell(**export)


@pytest.fixture(scope="module")
def pipe():
    export = water_pipe_cell(**PIPE)
    return export, wn.FECell(**export)


CHAIN_OMEGA = 2 * np.pi * np.geomspace(10.0, 1e4, 4)  # one frequency a decade, 10 Hz … 10 kHz


def _ten_cell_chain(cell):
    """The ten-cell chain's receptance by waves and by the global FE, at :data:`CHAIN_OMEGA`."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wn.waves.WaveConditioningWarning)
        h = wn.FECellChain(cell, 10).receptance(CHAIN_OMEGA)
    return h, fe_receptance(wn.FECellChain(cell, 10), CHAIN_OMEGA)


@pytest.fixture(scope="module")
def bar_chain(bar):
    return _ten_cell_chain(bar[1])


@pytest.fixture(scope="module")
def pipe_chain(pipe):
    return _ten_cell_chain(pipe[1])


def gap(ours, reference, floor=1e-2):
    """Largest relative distance of our ``|λ| ≥ floor`` eigenvalues to the reference's."""
    ours = ours[np.abs(ours) >= floor]
    reference = reference[np.isfinite(reference)]
    return max(np.min(np.abs(reference - lam)) / abs(lam) for lam in ours)


def test_bar_waves_agree_with_qz_within_1e_8(bar):
    export, cell = bar
    assert cell.n == 108 and cell.symmetric
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wn.waves.WaveConditioningWarning)
        lam = wn.fe_cell_waves(cell, 2 * np.pi * np.array(FREQUENCIES)).eigenvalues
    for k, f in enumerate(FREQUENCIES):
        assert gap(lam[k], cell_eigenvalues(export, f)) <= 1e-8, f


def test_pipe_waves_agree_with_qz_within_1e_8(pipe):
    export, cell = pipe
    assert cell.n == 47 and not cell.symmetric
    rows = np.flatnonzero(export.dof_fields == "p")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wn.waves.WaveConditioningWarning)
        lam = wn.fe_cell_waves(cell, 2 * np.pi * np.array(FREQUENCIES)).eigenvalues
    np.testing.assert_allclose(lam[:, :47] * lam[:, 47:], 1, rtol=0, atol=1e-6)
    for k, f in enumerate(FREQUENCIES):
        reference = cell_eigenvalues(export, f, pressure_rows=rows,
                                     fluid_density=PIPE["fluid_density"])
        assert gap(lam[k], reference) <= 1e-8, f


@pytest.mark.parametrize("which", ["bar", "pipe"])
def test_ten_cell_chain_agrees_with_the_global_fe_within_1e_8(which, request):
    h, h_fe = request.getfixturevalue(f"{which}_chain")
    assert h.shape == h_fe.shape and h.shape[0] == CHAIN_OMEGA.size
    np.testing.assert_allclose(h, h_fe, rtol=1e-8, atol=0)


@pytest.mark.parametrize("which, command", [("pipe", "waves"), ("bar", "frf")])
def test_the_command_line_runs_the_fe_library_cells(which, command, request, tmp_path, capsys):
    # through cli.main: the commands with a cell run as processes in test_cli_cell
    from wavenb import cli

    _, cell = request.getfixturevalue(which)
    path, out = tmp_path / f"{which}.npz", tmp_path / "out.csv"
    cell.save_npz(path)
    extra = ["--spans", "3"] if command == "frf" else []
    code = cli.main([command, "--cell", str(path), "--points", "4", "--out", str(out), *extra])
    err = capsys.readouterr().err
    assert code == 0, err
    header, *rows = out.read_text().splitlines()
    assert len(rows) == 4
    assert len(header.split(",")) == (1 + 2 * cell.n if command == "waves" else 3)


def test_a_reduced_wave_basis_keeps_the_chain_within_1e_8_of_the_global_fe(bar, bar_chain):
    """``keep = 0.1`` carries 60 of the bar's 108 wave pairs between junctions (10 Hz …
    10 kHz); the dropped ones decay by more than 10 over one 1 cm cell."""
    _, cell = bar
    full, h_fe = bar_chain
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wn.waves.WaveConditioningWarning)
        lam = wn.fe_cell_waves(cell, CHAIN_OMEGA).right_eigenvalues
        reduced = wn.FECellChain(cell, 10, keep=0.1).receptance(CHAIN_OMEGA)
    kept = np.max(np.sum(np.abs(lam) >= 0.1, axis=-1))
    assert 40 <= kept <= 80
    np.testing.assert_allclose(reduced, h_fe, rtol=1e-8, atol=0)
    assert np.max(np.abs(reduced - full) / np.abs(full)) > 0      # the basis was reduced


@pytest.mark.parametrize("keep", [-0.1, 1.0, float("nan")])
def test_keep_must_be_a_modulus_below_one(keep, bar):
    with pytest.raises(ValueError, match=r"keep must be a modulus \|λ\| in \[0, 1\)"):
        wn.FECellChain(bar[1], 3, keep=keep)
