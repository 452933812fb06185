"""Every public function and class has a numpydoc docstring that documents every parameter.

Modelled on python-control's docstring test: the public objects are those in the ``__all__``
of the package's modules (the same lists the curated namespace is built from), and for each

- the docstring has a one-line summary;
- its ``Parameters`` section names exactly the parameters of the signature, no more and no
  fewer (``self`` and ``cls`` excepted; ``*args`` and ``**kwargs`` are written with their stars);
- a function has a ``Returns`` (or ``Yields``) section unless it is annotated ``-> None``;
- a public function or class has an ``Examples`` section with at least one ``>>>`` line, which
  ``make test`` runs as a doctest;
- the public methods a class defines itself document their parameters too.

The sections are read by :func:`numpydoc_sections` below, a small reader of the numpydoc
layout (a title line underlined with dashes).
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import re

import pytest

import wavenb
from wavenb._names import NAMES

# Modules whose ``__all__`` is the public API.  The pipeline subpackages come from the curated
# namespace; the rest are the layers beside them.
_EXTRA_MODULES = (
    "wavenb.io",
    "wavenb.plotting",
    "wavenb.reference",
    "wavenb.analysis",
    "wavenb.symbolic",
    "wavenb.control.statespace",
    "wavenb.control.synthesis",
    "wavenb.paper",
    "wavenb.paper.example",
    "wavenb.paper.printed",
    "wavenb.paper.report",
    "wavenb.paper.figures",
    "wavenb.paper.paths",
    "wavenb.paper.datafiles",
)

_SECTION = re.compile(r"^(?P<title>[A-Z][A-Za-z ]+)\n-{3,}\s*$", re.MULTILINE)
_PARAM = re.compile(r"^(?P<names>\*{0,2}[A-Za-z_][\w]*(?:\s*,\s*\*{0,2}[A-Za-z_][\w]*)*)"
                    r"\s*(?::.*)?$")


def numpydoc_sections(doc: str) -> dict[str, str]:
    """Split a cleaned docstring into ``{title: body}`` by its underlined section titles."""
    out: dict[str, str] = {"Summary": doc.split("\n\n", 1)[0]}
    matches = list(_SECTION.finditer(doc))
    for i, m in enumerate(matches):
        end = matches[i + 1].start() if i + 1 < len(matches) else len(doc)
        out[m.group("title").strip()] = doc[m.end():end].strip("\n")
    return out


def documented_parameters(body: str) -> list[str]:
    """Names in a ``Parameters`` body: the unindented ``name : type`` (or ``a, b : type``) lines."""
    names = []
    for line in body.splitlines():
        if not line or line[0].isspace():
            continue
        m = _PARAM.match(line.strip())
        if m:
            names += [n.strip() for n in m.group("names").split(",")]
    return names


def _signature_parameters(func) -> list[str]:
    try:
        sig = inspect.signature(func)
    except (TypeError, ValueError):  # pragma: no cover - builtins
        return []
    names = []
    for p in sig.parameters.values():
        if p.name in ("self", "cls"):
            continue
        star = {p.VAR_POSITIONAL: "*", p.VAR_KEYWORD: "**"}.get(p.kind, "")
        names.append(star + p.name)
    return names


def _public_objects() -> dict[str, object]:
    modules = {f"wavenb.{where}" for where in NAMES.values()} | set(_EXTRA_MODULES)
    found: dict[int, tuple[str, object]] = {}
    for modname in sorted(modules):
        module = importlib.import_module(modname)
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            if not getattr(obj, "__module__", "").startswith("wavenb"):
                continue
            qual = f"{obj.__module__}.{obj.__qualname__}"
            found.setdefault(id(obj), (qual, obj))
    return dict(sorted(found.values()))


PUBLIC = _public_objects()


def _is_exception(obj) -> bool:
    return inspect.isclass(obj) and issubclass(obj, BaseException)


def _constructor_parameters(cls) -> list[str]:
    if getattr(cls, "_is_protocol", False):
        return []  # a typing.Protocol (Compensator) is a type, never constructed
    if dataclasses.is_dataclass(cls):
        return [f.name for f in dataclasses.fields(cls) if f.init]
    init = cls.__dict__.get("__init__")
    if init is None:
        for base in cls.__mro__[1:]:
            if base is object or not base.__module__.startswith("wavenb"):
                break
            if "__init__" in base.__dict__:
                init = base.__dict__["__init__"]
                break
    return _signature_parameters(init) if init is not None else []


def _own_public_methods(cls):
    for name, attr in vars(cls).items():
        if name.startswith("_"):
            continue
        func = attr.__func__ if isinstance(attr, (staticmethod, classmethod)) else attr
        if inspect.isfunction(func):
            yield name, func


def _problems_of_function(func, *, require_examples: bool) -> list[str]:
    doc = inspect.getdoc(func)
    if not doc:
        return ["no docstring"]
    sections = numpydoc_sections(doc)
    problems = []
    wanted = _signature_parameters(func)
    documented = documented_parameters(sections.get("Parameters", ""))
    missing = [n for n in wanted if n not in documented]
    extra = [n for n in documented if n not in wanted]
    if missing:
        problems.append(f"parameters not documented: {missing}")
    if extra:
        problems.append(f"documented parameters not in the signature: {extra}")
    returns = inspect.signature(func).return_annotation
    if returns not in (None, "None") and not ("Returns" in sections or "Yields" in sections):
        problems.append("no Returns section (annotate -> None if nothing is returned)")
    if require_examples and ">>>" not in sections.get("Examples", ""):
        problems.append("no Examples section with a doctest")
    return problems


def _problems_of_class(cls) -> list[str]:
    doc = inspect.getdoc(cls)
    if not doc or cls.__doc__ is None:
        return ["no docstring"]
    sections = numpydoc_sections(doc)
    problems = []
    wanted = [] if _is_exception(cls) else _constructor_parameters(cls)
    documented = documented_parameters(sections.get("Parameters", ""))
    missing = [n for n in wanted if n not in documented]
    extra = [n for n in documented if n not in wanted]
    if missing:
        problems.append(f"constructor parameters not documented: {missing}")
    if extra:
        problems.append(f"documented parameters not in the constructor: {extra}")
    if not _is_exception(cls) and ">>>" not in sections.get("Examples", ""):
        problems.append("no Examples section with a doctest")
    for name, method in _own_public_methods(cls):
        if isinstance(inspect.getattr_static(cls, name), property):
            continue
        for p in _problems_of_function(method, require_examples=False):
            problems.append(f"method {name}: {p}")
    return problems


def problems_of(obj) -> list[str]:
    """What the docstring of a public function or class lacks (empty when it is complete)."""
    if inspect.isclass(obj):
        return _problems_of_class(obj)
    return _problems_of_function(obj, require_examples=True)


def test_the_public_objects_were_found():
    assert len(PUBLIC) > 150
    assert "wavenb.waves.decomposition.decompose" in PUBLIC
    assert "wavenb.structures.chain.MultiSpanBeam" in PUBLIC
    assert wavenb.decompose is PUBLIC["wavenb.waves.decomposition.decompose"]


@pytest.mark.parametrize("qualname", sorted(PUBLIC))
def test_public_docstring_is_complete(qualname):
    problems = problems_of(PUBLIC[qualname])
    assert not problems, f"{qualname}: " + "; ".join(problems)


# --- the checker itself must be able to fail ------------------------------------------------


def _good(a, b=1, *rest, c: float = 2.0, **options) -> float:
    """Add things.

    Parameters
    ----------
    a, b : float
        Two numbers.
    *rest : float
        More.
    c : float, optional
        Another.
    **options
        Ignored.

    Returns
    -------
    float
        The sum.

    Examples
    --------
    >>> _good(1)
    4.0
    """
    return float(a + b + c + sum(rest))


def _undocumented_c(a, c=2):
    """Add things.

    Parameters
    ----------
    a : float
        A number.
    d : float
        A stale name.

    Returns
    -------
    float
    """
    return a + c


def _no_examples(a) -> float:
    """Return ``a``.

    Parameters
    ----------
    a : float
        A number.

    Returns
    -------
    float
    """
    return a


def _no_returns(a) -> float:
    """Return ``a``.

    Parameters
    ----------
    a : float
        A number.

    Examples
    --------
    >>> _no_returns(1.0)
    1.0
    """
    return a


@dataclasses.dataclass
class _Point:
    """A point.

    Parameters
    ----------
    x : float
        Abscissa.

    Examples
    --------
    >>> _Point(1.0, 2.0).x
    1.0
    """

    x: float
    y: float

    def shifted(self, dx: float) -> _Point:
        """Shift the point."""
        return _Point(self.x + dx, self.y)


def test_checker_accepts_a_complete_docstring():
    assert problems_of(_good) == []


def test_checker_finds_missing_and_stale_parameters():
    assert problems_of(_undocumented_c) == [
        "parameters not documented: ['c']",
        "documented parameters not in the signature: ['d']",
        "no Examples section with a doctest",
    ]


def test_checker_requires_examples_and_returns():
    assert problems_of(_no_examples) == ["no Examples section with a doctest"]
    assert problems_of(_no_returns) == [
        "no Returns section (annotate -> None if nothing is returned)"]


def test_checker_reads_dataclass_fields_and_methods():
    assert problems_of(_Point) == [
        "constructor parameters not documented: ['y']",
        "method shifted: parameters not documented: ['dx']",
        "method shifted: no Returns section (annotate -> None if nothing is returned)",
    ]
