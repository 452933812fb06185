"""Write ``examples/zigzag_frame.npz``: an FE cell file for ``wavenb waves --cell`` (and frf).

    python examples/write_zigzag_frame.py [PATH]

The cell is notebook 12's zigzag frame: two planar frame members (axial rod + Euler–Bernoulli
bending, :func:`wavenb.zigzag_cell`) up at +20° to an apex and down again, three DOFs
``[X, Y, θ]`` per face, with the springs of its supports at each junction.  The file has the
keys of :meth:`wavenb.model.FECell.from_npz` (``K``, ``M``, ``left``, ``right``, ``support``;
docs/general-cells.md).  It is written with fixed zip timestamps, so the same cell gives the
same bytes on every run (``np.savez`` stamps each member with the time of writing);
``tests/test_examples.py`` checks that the committed file is what this script writes and
that the command line reproduces notebook 12's eigenvalues from it.

Try it::

    .venv/bin/wavenb waves --cell examples/zigzag_frame.npz --points 200 --out build/waves.csv
    .venv/bin/wavenb frf --cell examples/zigzag_frame.npz --spans 10 --out build/frf_cell.csv
"""

from __future__ import annotations

import io
import sys
import zipfile
from pathlib import Path

import numpy as np

import wavenb as wn

HERE = Path(__file__).resolve().parent
PATH = HERE / "zigzag_frame.npz"

# Notebook 12's frame: steel-like members of 0.2 m, a loss factor of 1e-3, and at each
# junction springs kX [N/m], kY [N/m], kθ [N m/rad].
FRAME = wn.FrameParameters(EA=2.4e9, EI=2.0e6, rhoA=89.0, length=0.2, eps=1e-3)
ANGLE_DEG = 20.0
SUPPORT = np.diag([1.0e6, 1.0e5, 1.0e5])


def cell() -> wn.FECell:
    """The zigzag frame cell of notebook 12, with its supports."""
    return wn.zigzag_cell(FRAME, np.deg2rad(ANGLE_DEG), support=SUPPORT)


def npz_bytes(c: wn.FECell) -> bytes:
    """The cell as ``.npz`` bytes (``np.load`` reads them), with fixed member timestamps."""
    arrays = {"K": c.K, "M": c.M, "left": c.left, "right": c.right}
    if c.C is not None:
        arrays["C"] = c.C
    if c.support is not None:
        arrays["support"] = c.support
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", compression=zipfile.ZIP_STORED) as archive:
        for name, array in arrays.items():
            member = io.BytesIO()
            np.lib.format.write_array(member, np.ascontiguousarray(array), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o644 << 16
            archive.writestr(info, member.getvalue())
    return out.getvalue()


def main(argv: list[str]) -> int:
    from wavenb.io import atomic_write_bytes

    path = Path(argv[0]) if argv else PATH
    atomic_write_bytes(path, npz_bytes(cell()))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
