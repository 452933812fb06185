"""The eigenvalue-only path of ``wavenb waves`` (wavenb.waves.spectrum) against the library's
full decomposition and against an independent QZ solve, on the scikit-fem bar (108 DOFs per
face, complex K) and the u–p pipe (47 DOFs per face, unsymmetric K and M), with both of its
routes (standard eigenvalues of T̃, Cayley transform of the pencil) and its direction test
for undamped waves (inverse iteration) exercised on both sides."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

pytest.importorskip("skfem", reason="the FE cells need scikit-fem (pip install wavenb[fe])")

from test_engine_fe_cells import gap  # noqa: E402
from test_engine_scale import lattice_cell, up_cell  # noqa: E402
from test_skfem_cells import BAR, PIPE, STEEL, cell_eigenvalues  # noqa: E402

import wavenb as wn  # noqa: E402
from wavenb.model.skfem_cells import solid_bar_cell, water_pipe_cell  # noqa: E402
from wavenb.waves import spectrum  # noqa: E402
from wavenb.waves.spectrum import cell_spectrum  # noqa: E402

# 10 Hz and 50 Hz have undamped waves (|log|λ|| ≤ 1e-6, directed by inverse iteration); the
# pipe's κ₁(Z̃_lr) passes TRANSFER_CONDITION_LIMIT between 1 and 2 kHz
BAR_HZ = (10.0, 50.0, 1000.0, 1e4)
PIPE_HZ = (10.0, 50.0, 500.0, 3000.0, 1e4)


@pytest.fixture(scope="module")
def bar():
    export = solid_bar_cell(**BAR, **STEEL, eta=1e-3)
    return export, wn.FECell(**export), {}


@pytest.fixture(scope="module")
def pipe():
    export = water_pipe_cell(**PIPE)
    rows = np.flatnonzero(export.dof_fields == "p")
    return export, wn.FECell(**export), {"pressure_rows": rows,
                                          "fluid_density": PIPE["fluid_density"]}


_QZ: dict[tuple[int, float], tuple[object, np.ndarray]] = {}


def qz(export, frequency, **kwargs):
    """:func:`test_skfem_cells.cell_eigenvalues`, once per cell and frequency in this module
    (the same frequencies recur across the routes below; one QZ of the bar is 0.15 s)."""
    key = (id(export), float(frequency))
    if key not in _QZ or _QZ[key][0] is not export:   # the export is kept: its id stays its
        _QZ[key] = export, cell_eigenvalues(export, frequency, **kwargs)
    return _QZ[key][1]


def full_split(cell, omega):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wn.waves.WaveConditioningWarning)
        return wn.fe_cell_waves(cell, omega)


def assert_matches(fast, full, atol=1e-8):
    """Same order (directions, pairing), every |λ| ≥ 1e-2 within ``atol`` relative."""
    big = np.abs(full.eigenvalues) >= 1e-2
    error = np.abs(fast.eigenvalues - full.eigenvalues) / np.abs(full.eigenvalues)
    assert np.max(np.where(big, error, 0.0)) <= atol


@pytest.mark.parametrize("which, frequencies", [("bar", BAR_HZ), ("pipe", PIPE_HZ)])
def test_the_eigenvalues_agree_with_qz_and_the_full_split_within_1e_8(which, frequencies,
                                                                        request):
    export, cell, kwargs = request.getfixturevalue(which)
    omega = 2 * np.pi * np.array(frequencies)
    fast = cell_spectrum(cell, omega)
    assert_matches(fast, full_split(cell, omega))
    for k, f in enumerate(frequencies):
        assert gap(fast.eigenvalues[k], qz(export, f, **kwargs)) <= 1e-8, f
    assert "full" not in fast.route               # undamped waves directed here, not redone
    assert not np.any(fast.flagged)
    assert np.max(fast.pair_error) <= spectrum.PAIR_ERROR_LIMIT


def test_the_pipe_takes_both_routes_by_the_condition_of_z_lr(pipe):
    _, cell, _ = pipe
    route = cell_spectrum(cell, 2 * np.pi * np.array(PIPE_HZ)).route
    assert route.tolist() == ["transfer"] * 3 + ["pencil"] * 2


def test_a_coalescing_quartet_sends_the_bar_to_the_pencil(bar, pipe):
    """Below about 100 Hz the bar's bending near field e^{±kL} lies within 0.03 of λ = 1
    (T̃ would lose digits there); the pipe's coalescing pairs e^{±jkL} do not count."""
    assert cell_spectrum(bar[1], 2 * np.pi * np.array([10.0, 50.0, 1000.0])
                         ).route.tolist() == ["pencil", "pencil", "transfer"]
    assert cell_spectrum(pipe[1], 2 * np.pi * np.array([10.0])).route.tolist() == ["transfer"]


def test_the_quartet_keeps_the_pencils_digits_at_low_frequency(bar):
    """At 3.3 Hz the pencil is within 2.6e-10 of QZ, T̃ only within 3.4e-9 (measured)."""
    export, cell, _ = bar
    omega = 2 * np.pi * np.array([3.31, 1000.0, 2.0])    # unsorted: probed in order of ω
    fast = cell_spectrum(cell, omega)
    assert fast.route.tolist() == ["pencil", "transfer", "pencil"]
    assert gap(fast.eigenvalues[0], qz(export, 3.31)) <= 1e-9


@pytest.mark.parametrize("limit, route", [(0.0, "pencil"), (np.inf, "transfer")])
@pytest.mark.parametrize("which", ["bar", "pipe"])
def test_either_route_alone_agrees_with_qz_within_1e_8(limit, route, which, request,
                                                       monkeypatch):
    export, cell, kwargs = request.getfixturevalue(which)
    monkeypatch.setattr(spectrum, "TRANSFER_CONDITION_LIMIT", limit)
    monkeypatch.setattr(spectrum, "QUARTET_RADIUS", 0.0)
    frequencies = (10.0, 3000.0, 1e4)
    fast = cell_spectrum(cell, 2 * np.pi * np.array(frequencies))
    assert set(fast.route) == {route}
    for k, f in enumerate(frequencies):
        assert gap(fast.eigenvalues[k], qz(export, f, **kwargs)) <= 1e-8, f


@pytest.mark.parametrize("which", ["bar", "pipe"])
def test_an_unclear_direction_is_left_to_the_full_split(which, request, monkeypatch):
    _, cell, _ = request.getfixturevalue(which)
    monkeypatch.setattr(spectrum, "CLEAR_MARGIN", 1e12)   # no power flow clears this
    omega = 2 * np.pi * np.array([10.0, 1000.0])
    fast = cell_spectrum(cell, omega)
    assert fast.route.tolist() == ["full", "transfer"]
    np.testing.assert_array_equal(fast.eigenvalues[0], full_split(cell, omega[:1]).eigenvalues[0])
    assert_matches(fast, full_split(cell, omega))


@pytest.mark.parametrize("make", [lambda: lattice_cell(12, loss=0.0), lambda: up_cell()],
                         ids=["lossless lattice (power flow)", "lossless u-p (causality)"])
def test_undamped_waves_are_directed_as_the_library_directs_them(make):
    cell = make()
    assert not cell.small
    omega = 2 * np.pi * np.geomspace(10.0, 3e3, 40)
    full = full_split(cell, omega)
    fast = cell_spectrum(cell, omega)
    undamped = np.abs(np.abs(full.eigenvalues) - 1) <= 1e-9
    assert np.sum(np.any(undamped, axis=-1) & (fast.route != "full")) >= 20
    assert_matches(fast, full, atol=1e-9)
    assert np.array_equal(fast.flagged, full.undecided)


def doubled(cell: wn.FECell) -> wn.FECell:
    """Two uncoupled copies of ``cell`` side by side: every wave twice, exactly."""
    size = cell.K.shape[0]

    def two(a):
        out = np.zeros((2 * size, 2 * size), complex)
        out[:size, :size] = out[size:, size:] = a
        return out

    return wn.FECell(two(cell.K), two(cell.M), np.r_[cell.left, cell.left + size],
                     np.r_[cell.right, cell.right + size])


@pytest.mark.parametrize("make", [lambda: lattice_cell(6, loss=0.0), lambda: up_cell()],
                         ids=["power flow", "causality"])
def test_a_repeated_undamped_wave_is_directed_by_its_invariant_subspace(make, monkeypatch):
    cell = doubled(make())
    assert not cell.small
    calls = []
    cluster = spectrum._cluster_direction

    def spy(mu, k, *args):
        calls.append(k)
        return cluster(mu, k, *args)

    monkeypatch.setattr(spectrum, "_cluster_direction", spy)
    omega = 2 * np.pi * np.geomspace(10.0, 3e3, 20)
    fast = cell_spectrum(cell, omega)
    full = full_split(cell, omega)
    assert len(calls) >= 20 and set(calls) == {2}
    assert np.sum(fast.route == "full") <= 2
    assert_matches(fast, full, atol=1e-9)


def test_the_flag_marks_a_pair_that_misses_reciprocity(bar, monkeypatch):
    _, cell, _ = bar
    omega = 2 * np.pi * np.array([100.0, 1000.0])
    error = cell_spectrum(cell, omega).pair_error
    assert np.all((error > 0) & (error <= 1e-10))
    monkeypatch.setattr(spectrum, "PAIR_ERROR_LIMIT", float(np.min(error)) / 2)
    assert cell_spectrum(cell, omega).flagged.tolist() == [True, True]


def test_the_command_line_warns_by_the_eigenvalue_flag(bar, tmp_path, monkeypatch, capsys):
    # (``wavenb waves --cell`` as a process of its own: test_cli_cell, test_engine_fe_cells)
    from wavenb import cli
    from wavenb.cli_cell import compute_waves

    _, cell, _ = bar
    path = tmp_path / "bar.npz"
    cell.save_npz(path)
    assert cli.main(["waves", "--cell", str(path), "--fmin", "100", "--fmax", "1000",
                     "--points", "3", "--out", str(tmp_path / "w.csv")]) == 0
    assert capsys.readouterr().err == ""

    monkeypatch.setattr(spectrum, "PAIR_ERROR_LIMIT", 0.0)
    with pytest.warns(wn.waves.WaveConditioningWarning,
                      match=r"wave eigenvalues in doubt .* at f = 100, 316\.228, 1000 Hz "
                            r"\(3 frequencies\)"):
        freq, lam = compute_waves(str(path), 100.0, 1000.0, 3)
    assert lam.shape == (3, 108)
