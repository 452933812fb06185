"""The package's boundaries, read from the source: import rules, generated code, no paper defaults.

- The import contracts (layers, the reference's fence, independence, no cycle) and the rules
  import-linter cannot see are in tests/test_import_rules.py.
- The wave model, scattering, the chain and control never import the global FE.
- sympy is imported only by :mod:`wavenb.symbolic`; matplotlib only by the plotting layer;
  python-control only where a state-space feature needs it.
- :mod:`wavenb.model._generated` is exactly what the derivation prints today.
- No library function or parameter class defaults to a number of the paper's example.
"""

from __future__ import annotations

import ast
import dataclasses
import functools
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

import wavenb
from wavenb.paper import BEAM, COMPENSATOR_EXPONENT, SUPPORT

SRC = Path(wavenb.__file__).resolve().parent


def _module_name(path: Path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _imports(path: Path) -> set[str]:
    """Absolute names of every module ``path`` imports (top level and inside functions)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    here = _module_name(path).split(".")
    package = here if path.name == "__init__.py" else here[:-1]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.add(mod)
            out.update(f"{mod}.{alias.name}" for alias in node.names)
    return out


@functools.cache
def modules() -> dict[str, set[str]]:
    """Every module of the package and what it imports, read at the first test that asks (not
    at collection, which every pytest worker does)."""
    return {_module_name(p): _imports(p) for p in sorted(SRC.rglob("*.py"))}

PIPELINE = ("wavenb.model", "wavenb.waves", "wavenb.scattering", "wavenb.structures.chain",
            "wavenb.structures.cell_chain", "wavenb.structures.refine", "wavenb.control")
FORBIDDEN_FOR_PIPELINE = ("wavenb.reference", "wavenb.paper", "wavenb.structures.fe",
                          "wavenb.analysis")


def _in(module: str, prefixes: tuple[str, ...]) -> bool:
    return any(module == p or module.startswith(p + ".") for p in prefixes)


def _violations(rule_modules: tuple[str, ...], forbidden: tuple[str, ...]) -> list[str]:
    bad = []
    for mod, imports in modules().items():
        if _in(mod, rule_modules):
            bad += [f"{mod} imports {imp}" for imp in sorted(imports) if _in(imp, forbidden)]
    return bad


def test_the_modules_were_found():
    assert "wavenb.waves.decomposition" in modules() and "wavenb.reference.continuous" in modules()
    assert "wavenb.model.parameters" in modules()["wavenb.waves.decomposition"]


def test_pipeline_never_imports_reference_paper_or_global_fe():
    assert _violations(PIPELINE, FORBIDDEN_FOR_PIPELINE) == []


# Nothing outside the paper layer and the CLI imports the paper layer, and the reference
# imports nothing of the model: the import contracts "layers", "no-paper-below" and
# "reference-alone" of pyproject.toml (tests/test_import_rules.py checks them, with a deliberate
# violation of each).


@pytest.mark.parametrize(("library", "owners"), [
    ("sympy", ("wavenb.symbolic",)),
    ("matplotlib", ("wavenb.plotting", "wavenb.paper.figures", "wavenb.paper.explorer")),
    ("ipywidgets", ("wavenb.paper.explorer",)),
    ("control", ("wavenb.control.statespace", "wavenb.control.synthesis",
                 "wavenb.control.rational", "wavenb.analysis.beam_model")),
    ("slycot", ("wavenb.control.synthesis",)),
])
def test_heavy_libraries_are_imported_only_by_their_owners(library, owners):
    bad = [f"{mod} imports {imp}" for mod, imports in modules().items() if not _in(mod, owners)
           for imp in sorted(imports) if imp == library or imp.startswith(library + ".")]
    assert bad == []


def test_runtime_paths_import_no_heavy_library(tmp_path):
    """The CLI, the wave model and the FE, as run, load neither sympy, matplotlib nor control.

    Nor the optimiser and the reference beam: the command line's stability check (--gain)
    needs two names of :mod:`wavenb.analysis`, which loads its submodules on first use.
    """
    code = ("import sys, numpy as np; from wavenb import cli; import wavenb as wn; "
            "from wavenb import paper; w = 2*np.pi*np.array([1.0, 10.0]); "
            "paper.beam().receptance(w); wn.fe_receptance(paper.beam(), w); "
            "cli.main(['frf', '--points', '3', '--out', sys.argv[1]]); "
            "cli.main(['frf', '--points', '3', '--gain', '2300', '--out', sys.argv[1]]); "
            "print(sorted(m for m in ('sympy', 'matplotlib', 'control', 'tqdm', "
            "'scipy.optimize', 'wavenb.reference') if m in sys.modules))")
    # a file of our own, not /dev/null: an atomic write must never get to replace a device
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path / "frf.csv")],
                         capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_generated_module_is_what_the_derivation_prints():
    from wavenb.symbolic import codegen

    assert codegen.TARGET.read_text(encoding="utf-8") == codegen.generated_source(), \
        "src/wavenb/model/_generated.py is stale: run 'make generate'"


def test_generated_code_check_detects_a_stale_file(tmp_path, monkeypatch):
    from wavenb.symbolic import codegen

    stale = tmp_path / "_generated.py"
    stale.write_text(codegen.generated_source().replace("13/35", "13/36"), encoding="utf-8")
    monkeypatch.setattr(codegen, "TARGET", stale)
    assert codegen.main(["--check"]) == 1


# --- no library default is the paper's number ----------------------------------------------

_PAPER_NUMBERS = {BEAM.EI, BEAM.rhoA, BEAM.length, BEAM.eps, SUPPORT.k1, SUPPORT.k2, 10,
                  -2300.0, -2.3e3, COMPENSATOR_EXPONENT}


def _library_callables():
    for mod, _ in modules().items():
        if _in(mod, ("wavenb.paper", "wavenb.cli", "wavenb.symbolic")) or mod.endswith("_names"):
            continue
        if _in(mod, ("wavenb.control.statespace", "wavenb.control.synthesis")):
            pytest.importorskip("control")
        module = __import__(mod, fromlist=["_"])
        for name, obj in vars(module).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod:
                continue
            if inspect.isclass(obj) or inspect.isfunction(obj):
                yield f"{mod}.{name}", obj


def test_no_library_default_is_a_paper_value():
    bad = []
    for qual, obj in _library_callables():
        if dataclasses.is_dataclass(obj):
            defaults = {f.name: f.default for f in dataclasses.fields(obj)
                        if f.default is not dataclasses.MISSING}
        else:
            try:
                sig = inspect.signature(obj)
            except (TypeError, ValueError):
                continue
            defaults = {p.name: p.default for p in sig.parameters.values()
                        if p.default is not inspect.Parameter.empty}
        for name, value in defaults.items():
            if f"{qual}({name}={value!r})" in _EXPONENT_DEFAULT_DEBT:
                continue
            if isinstance(value, (BEAM.__class__, SUPPORT.__class__)):
                bad.append(f"{qual}({name}=<{type(value).__name__}>)")
            elif (isinstance(value, (int, float)) and not isinstance(value, bool)
                  and value in _PAPER_NUMBERS and name not in _NEUTRAL):
                bad.append(f"{qual}({name}={value!r})")
    assert bad == []


# Defaults that coincide with a paper number but mean something else (counts, exponents of a
# grid): named here so that any new coincidence is looked at.
_NEUTRAL: set[str] = {"gamma_start",    # the first γ of synthesize()'s bisection
                      "margin_decades"}  # rational_plant(): decades of band beyond the data

# Known debt: functions whose compensator exponent still defaults to the paper's 3/2.  The
# list may only shrink, and it is empty: every function that takes an exponent (the
# fractional compensator, the root scans and loci, the state-space approximation, the gain
# scan, the end absorption) needs it from the caller, who passes
# wavenb.paper.COMPENSATOR_EXPONENT or a value of its own.
_EXPONENT_DEFAULT_DEBT: set[str] = set()


def test_parameter_classes_have_no_paper_defaults():
    with pytest.raises(TypeError, match="required positional"):
        wavenb.BeamParameters()
    with pytest.raises(TypeError, match="required positional"):
        wavenb.SupportParameters()
    with pytest.raises(TypeError, match="required positional"):
        wavenb.MultiSpanBeam()


# --- the curated namespace -----------------------------------------------------------------

def test_curated_names_are_public_names_of_their_subpackages():
    """Each top-level name is the object its subpackage exports (the face is a subset of the
    subpackages' ``__all__``, which keep every other public name)."""
    import importlib

    from wavenb._names import NAMES

    for name, sub in NAMES.items():
        module = importlib.import_module(f"wavenb.{sub}")
        assert name in module.__all__, f"{name} is not public in wavenb.{sub}"
        assert getattr(wavenb, name) is getattr(module, name)


def test_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        _ = wavenb.no_such_name
