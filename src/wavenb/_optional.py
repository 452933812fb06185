"""Optional dependencies: an import that names the extra which installs it.

The runtime needs only numpy and scipy; plotting, the symbolic derivation, python-control and
scikit-fem come with the extras of pyproject.toml (``plot``, ``derive``, ``control``, ``fe``).
An import of one of them sits in ``with needs(...)``, so that a missing one says what to
install instead of a bare ``ModuleNotFoundError`` (the ``import`` statement stays visible to
the import rules).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

__all__ = ["needs"]


@contextlib.contextmanager
def needs(feature: str, package: str, extra: str) -> Iterator[None]:
    """Turn an ``ImportError`` inside the block into one that names ``wavenb[extra]``.

    Parameters
    ----------
    feature : str
        What needs the package, the subject of the message (``"plotting"``).
    package : str
        The distribution's name as pip knows it (``"matplotlib"``, ``"python-control"``).
    extra : str
        The extra of wavenb that installs it (``"plot"``).

    Raises
    ------
    ImportError
        ``"<feature> needs <package>: pip install wavenb[<extra>]"``, from the original error.

    Examples
    --------
    >>> try:
    ...     with needs("plotting", "matplotlib", "plot"):
    ...         import no_such_module_here  # noqa: F401
    ... except ImportError as exc:
    ...     print(exc)
    plotting needs matplotlib: pip install wavenb[plot]
    """
    try:
        yield
    except ImportError as exc:
        raise ImportError(f"{feature} needs {package}: pip install wavenb[{extra}]") from exc
