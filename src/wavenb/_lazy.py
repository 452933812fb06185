"""Names of a package loaded on first use: one mechanism for ``wavenb``, ``wavenb.paper`` and
``wavenb.control``.

:func:`attach` returns the module-level ``__getattr__`` and ``__dir__`` (PEP 562) of a
package whose public names live in its submodules: a name is imported from its submodule the
first time it is asked for and then cached in the package, and the listed submodules are
imported when they are first used as attributes.  So ``import wavenb`` costs almost nothing,
and the command line, which needs a handful of names, never imports what it does not use.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable, Mapping
from importlib import import_module
from typing import Any

__all__ = ["attach"]


def attach(package: str, names: Mapping[str, str], submodules: Iterable[str] = ()
           ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for ``package``, loading ``names`` on first use.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    names : mapping of str to str
        Public name to the submodule (relative to ``package``) that defines it.
    submodules : iterable of str, optional
        Submodules that are themselves attributes of the package, imported on first use.

    Returns
    -------
    getattr, dir : callable
        To be bound as the package's module-level ``__getattr__`` and ``__dir__``.

    Examples
    --------
    >>> getattr_, dir_ = attach("json", {"JSONDecoder": "decoder"}, ["tool"])
    >>> getattr_("JSONDecoder").__name__, getattr_("tool").__name__
    ('JSONDecoder', 'json.tool')
    >>> "JSONDecoder" in dir_()
    True
    """
    subs = frozenset(submodules)
    table = dict(names)

    def __getattr__(name: str) -> Any:
        if name in subs:
            return import_module(f"{package}.{name}")
        where = table.get(name)
        if where is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(f"{package}.{where}"), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | subs | set(table))

    return __getattr__, __dir__
