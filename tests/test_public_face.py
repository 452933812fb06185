"""The public face of ``import wavenb as wn``: small, documented, with examples; and a missing
optional dependency that names its extra."""

from __future__ import annotations

import importlib
import inspect
import sys

import pytest

import wavenb
from wavenb._names import NAMES

LIMIT = 80


def _every_module_imported() -> None:
    """Import every module of the package, so that ``dir(wn)`` shows every submodule."""
    import pkgutil

    for info in pkgutil.walk_packages(wavenb.__path__, "wavenb."):
        if info.name.endswith("__main__"):
            continue
        importlib.import_module(info.name)


def _public(names) -> list[str]:
    return sorted(n for n in names if not n.startswith("_"))


def test_the_face_has_at_most_80_public_names():
    _every_module_imported()
    public = _public(dir(wavenb))
    assert len(public) <= LIMIT, f"{len(public)} public names: {public}"
    assert set(NAMES) <= set(public)


def test_every_public_name_has_a_docstring_and_the_face_has_examples():
    _every_module_imported()
    missing_doc, missing_example = [], []
    for name in _public(dir(wavenb)):
        obj = getattr(wavenb, name)
        doc = obj.__doc__ if inspect.ismodule(obj) else inspect.getdoc(obj)
        if not doc or not doc.strip():
            missing_doc.append(name)
        elif name in NAMES and "Examples\n--------" not in doc:
            missing_example.append(name)
    assert missing_doc == [] and missing_example == []


def test_a_name_off_the_face_stays_in_its_subpackage():
    from wavenb import waves

    assert "stop_bands" not in dir(wavenb)
    assert callable(waves.stop_bands) and "stop_bands" in waves.__all__
    with pytest.raises(AttributeError, match="no attribute 'stop_bands'"):
        _ = getattr(wavenb, "stop_bands")  # noqa: B009 (a name off the face)


def _import(module: str):
    return lambda: importlib.import_module(module)


def _hinf_norm():
    from wavenb.control import synthesis

    return synthesis.hinf_norm(None)


def _state_space_beam():
    from wavenb import paper
    from wavenb.analysis import beam_state_space
    from wavenb.model import fe_matrices

    fe = fe_matrices(paper.beam(2))
    return beam_state_space(fe, 0.0 * fe.mass)


@pytest.mark.parametrize(("fresh", "action", "missing", "message"), [
    ("wavenb.plotting", _import("wavenb.plotting"), "matplotlib",
     r"^plotting needs matplotlib: pip install wavenb\[plot\]$"),
    ("wavenb.symbolic.derivation", _import("wavenb.symbolic.derivation"), "sympy",
     r"^the symbolic derivation needs sympy: pip install wavenb\[derive\]$"),
    ("wavenb.control.statespace", _import("wavenb.control.statespace"), "control",
     r"^state-space modelling needs python-control: pip install wavenb\[control\]$"),
    (None, _hinf_norm, "control",
     r"^H∞ synthesis needs python-control: pip install wavenb\[control\]$"),
    (None, _state_space_beam, "control",
     r"^the state-space beam needs python-control: pip install wavenb\[control\]$"),
])
def test_a_missing_optional_dependency_names_its_extra(monkeypatch, fresh, action, missing,
                                                       message):
    """The dependency is made missing as Python sees a module that is not installed
    (scikit-fem: tests/test_skfem_cells.py)."""
    for name in [m for m in sys.modules if m == missing or m.startswith(missing + ".")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, missing, None)
    if fresh is not None:  # imported again, its top-level import now failing
        monkeypatch.delitem(sys.modules, fresh, raising=False)
    with pytest.raises(ImportError, match=message) as info:
        action()
    assert isinstance(info.value.__cause__, ImportError)  # the original error is kept
