"""The example cell file ``examples/zigzag_frame.npz`` for ``wavenb waves --cell``.

It must be what ``examples/write_zigzag_frame.py`` writes (byte for byte: a stale or edited
file fails), and the command line, run on it as a user would, must give the eigenvalues that
notebook 12 wrote for the same cell (``data/general_cells_waves.csv``).
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np

from wavenb import io as wio
from wavenb.model import FECell
from wavenb.paper import data_path, repo_root

ROOT = repo_root()
EXAMPLE = ROOT / "examples" / "zigzag_frame.npz"
sys.path.insert(0, str(ROOT / "examples"))

import write_zigzag_frame  # noqa: E402


def test_the_example_is_what_its_script_writes() -> None:
    assert EXAMPLE.is_file(), "examples/zigzag_frame.npz is missing: run its script"
    assert EXAMPLE.read_bytes() == write_zigzag_frame.npz_bytes(write_zigzag_frame.cell()), (
        "examples/zigzag_frame.npz is stale: run python examples/write_zigzag_frame.py")


def test_the_example_loads_as_a_cell_with_three_dofs_per_face() -> None:
    cell = FECell.from_npz(EXAMPLE)
    assert cell.n == 3 and cell.support is not None
    assert np.array_equal(cell.K, write_zigzag_frame.cell().K)


def test_wavenb_waves_runs_on_the_example_and_gives_notebook_12s_eigenvalues(tmp_path) -> None:
    stored = wio.read_csv(data_path("general_cells_waves.csv"))
    f = stored["freq_hz"]
    out = tmp_path / "waves.csv"
    run = subprocess.run(
        [sys.executable, "-m", "wavenb", "waves", "--cell", str(EXAMPLE),
         "--fmin", repr(float(f[0])), "--fmax", repr(float(f[-1])), "--points", str(f.size),
         "--out", str(out)],
        capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    got = wio.read_csv(out)
    assert list(got) == list(stored)
    np.testing.assert_allclose(got["freq_hz"], f, rtol=1e-13, atol=0)
    # |λ| ≤ 1: an absolute tolerance far above the round-off of one CPU against another
    for name in list(stored)[1:]:
        np.testing.assert_allclose(got[name], stored[name], rtol=0, atol=1e-10, err_msg=name)
