"""plotting.figure_digest: the same on any CPU for what looks the same, changed by what is seen.

The digest printed under every figure is compared by nbval on the user's machine, so it must
not depend on round-off (which differs between CPUs), while a visible change must change it.
"""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

from wavenb.plotting import COARSE_GID, ROUNDOFF_GID, figure_digest

RNG = np.random.default_rng(7)
F = np.geomspace(1.0, 1e4, 2000)
H = 1.0 / np.abs(1.0 - (F / 300.0) ** 2 + 0.01j * F / 300.0)


def _curve(y, *, gid=None, yscale="log", ylim=None):
    fig = Figure()
    ax = fig.subplots()
    ax.plot(F, y, gid=gid)
    ax.set_xscale("log")
    ax.set_yscale(yscale)
    if ylim is not None:
        ax.set_ylim(*ylim)
    return figure_digest(fig)


def _noisy(y, rel):
    return y * (1 + rel * RNG.standard_normal(y.shape))


def test_round_off_in_many_points_leaves_the_digest_unchanged() -> None:
    # 2000 points with relative noise 1e-13, the round-off of a well-conditioned response.
    ref = _curve(H)
    assert all(_curve(_noisy(H, 1e-13)) == ref for _ in range(5))


def test_a_visible_change_changes_the_digest() -> None:
    ref = _curve(H)
    assert _curve(H * 1.05) != ref  # a 5 % change on a log axis of six decades: 1/200 decade
    moved = H.copy()
    moved[1000] *= 10
    assert _curve(moved) != ref
    assert _curve(H, yscale="linear") != ref


def test_positions_on_a_regular_grid_do_not_sit_on_a_rounding_boundary() -> None:
    # A colour bar's edges at k/256 of the axes: 1 ulp of round-off must not move a point
    # to the next grid step (it did before the grid was offset).
    def bars(edges):
        fig = Figure()
        ax = fig.subplots()
        ax.plot(edges, edges)
        ax.set_xlim(0.0, 1.0)
        ax.set_ylim(0.0, 1.0)
        return figure_digest(fig)

    edges = np.arange(257) / 256
    assert bars(np.nextafter(edges, 2.0)) == bars(edges) == bars(np.nextafter(edges, -1.0))


def test_round_off_curves_are_left_out_and_coarse_curves_reduced_to_their_extent() -> None:
    floor = np.full(F.shape, 1e-16)
    limits = (1e-17, 1e-10)
    assert _curve(_noisy(floor, 0.5), ylim=limits) != _curve(floor, ylim=limits)
    assert (_curve(_noisy(floor, 0.5), gid=ROUNDOFF_GID, ylim=limits)
            == _curve(floor, gid=ROUNDOFF_GID, ylim=limits))
    assert _curve(_noisy(H, 1e-4), ylim=(1e-3, 1e3)) != _curve(H, ylim=(1e-3, 1e3))
    assert (_curve(_noisy(H, 1e-4), gid=COARSE_GID, ylim=(1e-3, 1e3))
            == _curve(H, gid=COARSE_GID, ylim=(1e-3, 1e3)))
    assert (_curve(H * 3, gid=COARSE_GID, ylim=(1e-3, 1e3))
            != _curve(H, gid=COARSE_GID, ylim=(1e-3, 1e3)))


def test_nan_inf_and_log_of_zero_are_hashed_without_warnings() -> None:
    y = H.copy()
    y[:3] = [np.nan, np.inf, 0.0]
    with np.errstate(all="raise"):
        assert _curve(y) != _curve(H)


@pytest.mark.parametrize("bad", [0.0, -1e-3, 0.5, True, "1e-3"])
def test_resolution_must_be_a_small_positive_number(bad) -> None:
    with pytest.raises(ValueError, match=r"resolution must be a number in \(0, 0.1\]"):
        figure_digest(Figure(), resolution=bad)


def _mesh_figure(shading: str = "auto", log: bool = False) -> Figure:
    fig = Figure()
    ax = fig.subplots()
    x = np.linspace(0.0, 4.0, 9)
    t = np.geomspace(1.0, 20.0, 6) if log else np.linspace(0.0, 20.0, 6)
    xc, tc = (x, t) if shading == "auto" else (x[:-1], t[:-1])  # flat: one value per cell
    z = np.sin(xc)[None, :] * np.cos(tc)[:, None]
    z = np.ma.masked_where(z > 0.9, z)
    ax.pcolormesh(x, t, z, shading=shading)
    ax.fill_between(x, 0.0, x + 1.0)  # a PolyCollection: the generic path-by-path route
    if log:
        ax.set_yscale("log")
    return fig


@pytest.mark.parametrize("shading, log", [("auto", False), ("flat", True)])
def test_meshes_are_hashed_as_their_paths_would_be(monkeypatch, shading, log) -> None:
    # The mesh's quadrilaterals are formed from its coordinates and hashed in one update; the
    # digest must be that of hashing QuadMesh.get_paths() one path at a time.
    from matplotlib.collections import QuadMesh

    from wavenb import plotting

    fig = _mesh_figure(shading, log)
    mesh = next(c for c in fig.axes[0].collections if isinstance(c, QuadMesh))
    quads = plotting._path_vertices(mesh)
    paths = mesh.get_paths()
    assert quads.shape == (len(paths), 5, 2)
    np.testing.assert_array_equal(quads, np.stack([p.vertices for p in paths]))
    fast = figure_digest(fig)
    monkeypatch.setattr(plotting, "_path_vertices",
                        lambda coll: [p.vertices for p in coll.get_paths()])
    assert figure_digest(fig) == fast
    # and the mesh is seen: another colour value or another coordinate changes the digest
    monkeypatch.undo()
    mesh.set_array(mesh.get_array() * 1.5)
    assert figure_digest(fig) != fast
