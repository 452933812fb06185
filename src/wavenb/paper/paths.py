"""Where the workbook keeps its files: the repository root, ``data/`` and ``figures/``."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["repo_root", "data_path", "figure_path"]


def _is_repo_root(directory: Path) -> bool:
    return (directory / "pyproject.toml").is_file() and (directory / "src" / "wavenb").is_dir()


def repo_root() -> Path:
    """Locate the wavenb repository root.

    The root is the first directory, searching upwards from the current working directory,
    that holds both ``pyproject.toml`` and ``src/wavenb``. If there is none (e.g. when run
    from elsewhere), the search is repeated upwards from this module's own location, which
    finds the checkout of an editable install.

    Returns
    -------
    pathlib.Path
        Absolute path of the repository root.

    Raises
    ------
    FileNotFoundError
        If neither search finds a repository root (e.g. a non-editable install run outside
        a checkout).

    Examples
    --------
    >>> from wavenb import paper
    >>> root = paper.repo_root()
    >>> root.is_absolute(), (root / "pyproject.toml").is_file(), (root / "src" / "wavenb").is_dir()
    (True, True, True)
    """
    starts = (Path.cwd().resolve(), Path(__file__).resolve().parent)
    for start in starts:
        for candidate in (start, *start.parents):
            if _is_repo_root(candidate):
                return candidate
    raise FileNotFoundError(
        "cannot locate the wavenb repository root (a directory with pyproject.toml and "
        "src/wavenb) above the working directory or the package"
    )


def data_path(name: str | os.PathLike[str]) -> Path:
    """Return ``<repo root>/data/<name>``, where the notebooks write the data files.

    Parameters
    ----------
    name : str or os.PathLike
        File name relative to the data folder, e.g. ``"fig6_frf.csv"``.

    Returns
    -------
    pathlib.Path
        Absolute path (the file and folder need not exist yet).

    Raises
    ------
    FileNotFoundError
        If the repository root cannot be located (see :func:`repo_root`).

    Examples
    --------
    >>> from wavenb import paper
    >>> path = paper.data_path("fig6_frf.csv")
    >>> path.name, path.parent.name, path.parent.parent == paper.repo_root()
    ('fig6_frf.csv', 'data', True)
    """
    return repo_root() / "data" / name


def figure_path(name: str | os.PathLike[str]) -> Path:
    """Return ``<repo root>/figures/<name>``, where the figures are saved.

    Parameters
    ----------
    name : str or os.PathLike
        File name relative to the figures folder, e.g. ``"fig6_frf.png"``.

    Returns
    -------
    pathlib.Path
        Absolute path (the file and folder need not exist yet).

    Raises
    ------
    FileNotFoundError
        If the repository root cannot be located (see :func:`repo_root`).

    Examples
    --------
    >>> from wavenb import paper
    >>> path = paper.figure_path("fig6_frf.png")
    >>> path.name, path.parent.name
    ('fig6_frf.png', 'figures')
    """
    return repo_root() / "figures" / name
