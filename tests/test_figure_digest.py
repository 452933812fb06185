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
