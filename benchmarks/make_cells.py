"""Write FE cells of real size, built with scikit-fem, as .npz files for the engine's benchmarks.

Run with ``.venv/bin/python benchmarks/make_cells.py [--out build/cells]`` (needs scikit-fem:
``pip install wavenb[fe]``).  Each cell is written twice:

- ``NAME.npz`` with the keys ``K``, ``M``, ``left``, ``right`` (and ``C``, ``support`` where
  given), the layout ``wavenb waves --cell`` and ``FECell.from_npz`` read;
- ``NAME.dof.npz`` with pywfe's ``dof`` layout (``coord`` (ndim, N), ``fieldvar``, ``node``,
  ``index``) for the comparison with pywfe on the same cell.

The cells (``wavenb.model.skfem_cells``):

- ``bar_5x5``: a 50 mm × 50 mm steel bar slice, 10 mm long, 5 × 5 trilinear hexahedra
  (108 DOFs per face), loss factor 0.001;
- ``bar_10x10``: the same with 10 × 10 hexahedra (363 DOFs per face);
- ``pipe``: pywfe's published water-filled steel pipe (inner radius 0.2 m, outer 0.21 m,
  1 cm elements, steel loss 0.001), axisymmetric u–p (47 DOFs per face; K and M
  unsymmetric, which ``FECell`` refuses until the engine accepts such cells).

The folder is git-ignored (``build/``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from wavenb.model.skfem_cells import solid_bar_cell, water_pipe_cell

STEEL = {"E": 2.1e11, "nu": 0.3, "rho": 7850.0, "eta": 0.001}


def cells() -> dict:
    """The cells to write, by name."""
    return {
        "bar_5x5": solid_bar_cell(0.05, 0.05, 0.01, 5, 5, **STEEL),
        "bar_10x10": solid_bar_cell(0.05, 0.05, 0.01, 10, 10, **STEEL),
        "pipe": water_pipe_cell(0.2, 0.21, 0.01, 20, 1, E=19.2e10, nu=0.3, rho=7850.0,
                                bulk_modulus=2.1e9, fluid_density=1000.0, eta=0.001),
    }


def write(name: str, cell, folder: Path) -> tuple[Path, Path]:
    """Write ``cell`` as ``folder/name.npz`` and its pywfe layout as ``folder/name.dof.npz``."""
    arrays = {key: cell[key] for key in cell.keys() if cell[key] is not None}
    path = folder / f"{name}.npz"
    np.savez(path, **arrays)
    _, node = np.unique(np.round(cell.coords / (1e-9 * np.ptp(cell.coords, axis=1).max()), 0).T,
                        axis=0, return_inverse=True)
    dof_path = folder / f"{name}.dof.npz"
    np.savez(dof_path, coord=cell.coords, fieldvar=cell.dof_fields.astype(str),
             node=node.reshape(-1), index=np.arange(cell.coords.shape[1]))
    return path, dof_path


def main(argv: list[str] | None = None) -> None:
    """Write the cells and print what was written."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("build/cells"),
                        help="folder for the .npz files (default build/cells)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for name, cell in cells().items():
        path, dof_path = write(name, cell, args.out)
        symmetric = all(np.abs(a - a.T).max() <= 1e-10 * np.abs(a).max()
                        for a in (cell.K, cell.M))
        print(f"{path}: {cell.K.shape[0]} DOFs, {cell.left.size} per face, length "
              f"{cell.length:.3g} m, {'symmetric' if symmetric else 'unsymmetric'} K and M; "
              f"{dof_path.name}")


if __name__ == "__main__":
    main()
