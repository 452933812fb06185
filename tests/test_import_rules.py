"""The package's import rules, and a deliberate violation of each that must be caught.

Two kinds of rule:

- the import contracts of ``[tool.importlinter]`` in pyproject.toml, checked by
  ``lint-imports`` (``make lint``, ``make test``): the pipeline's layers, the reference's fence,
  the independent sources of the element, and no cycle between siblings (grimp reads imports
  inside functions and under ``TYPE_CHECKING`` as well);
- three rules import-linter cannot see, read here from the source with :mod:`ast`: no private
  name imported across subpackages, no module of the package using the lazy top-level
  namespace (``import wavenb as wn; wn.x``), and no import by a string (``import_module``,
  ``__import__``) outside the lazy loader.

Every rule is shown to fail: each case of :data:`VIOLATIONS` writes one violation into a
copy of the package and checks that the rule meant to catch it does (and, for the three
source rules, that ``lint-imports`` alone does not).
"""

from __future__ import annotations

import ast
import functools
import json
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

import wavenb

SRC = Path(wavenb.__file__).resolve().parent
ROOT = SRC.parent.parent
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


# --- the three rules read from the source ---------------------------------------------------

def _module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


@functools.cache
def _import_nodes(source: str) -> tuple[ast.AST, ...]:
    """The import and call nodes of one module's source (parsed once per distinct source)."""
    return tuple(node for node in ast.walk(ast.parse(source))
                 if isinstance(node, (ast.Import, ast.ImportFrom, ast.Call)))


def _walk_imports(root: Path, files: list[Path] | None = None):
    """``(path, module, node, package)`` for every import or call of the package's modules (or
    ``files``): the only nodes the three rules read."""
    for path in sorted(root.rglob("*.py")) if files is None else files:
        module = _module_name(path, root)
        package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
        for node in _import_nodes(path.read_text(encoding="utf-8")):
            yield path, module, node, package


def _resolve(node: ast.ImportFrom, package: list[str]) -> str:
    if node.level:
        base = package[: len(package) - node.level + 1]
        return ".".join(base + ([node.module] if node.module else []))
    return node.module or ""


def _unit(module: str) -> str:
    """The subpackage (or top-level module) a module belongs to: ``wavenb.waves.x`` → waves."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def private_crossings(root: Path = SRC, files: list[Path] | None = None) -> set[str]:
    """``importer imports target`` for each private name taken across subpackages.

    A name is private when a component of its dotted path after ``wavenb`` starts with ``_``
    (a ``_function``, or anything from a ``_module``).  The private modules directly under the
    package (``wavenb._validation``, ``wavenb._doubledouble``, …) are its shared internals: their
    public names may be imported anywhere.
    """
    out = set()
    for _path, module, node, package in _walk_imports(root, files):
        if not isinstance(node, ast.ImportFrom):
            continue
        source = _resolve(node, package)
        if source.split(".")[0] != "wavenb":
            continue
        for alias in node.names:
            target = f"{source}.{alias.name}"
            parts = target.split(".")[1:]
            private = [i for i, p in enumerate(parts) if p.startswith("_")
                       and not p.startswith("__")]
            if not private or private == [0] and (len(parts) == 1 or source != "wavenb"):
                continue  # public, or a public name of a shared private top-level module
            if _unit(target) != _unit(module):
                out.add(f"{module} imports {target}")
    return out


def lazy_namespace_uses(root: Path = SRC, files: list[Path] | None = None) -> set[str]:
    """Modules of the package that reach the top-level ``wavenb`` namespace.

    ``import wavenb`` (or ``import wavenb.x``, which binds ``wavenb``) and ``from wavenb import
    name`` / ``from .. import name`` for a name that is not a submodule: each goes through the
    lazy ``__getattr__`` of ``wavenb/__init__.py``, which import-linter does not see, so a
    stage could reach a later one unnoticed.  ``__version__`` (defined there eagerly) is the
    one name allowed.
    """
    top = root.name
    out = set()
    for path, module, node, package in _walk_imports(root, files):
        where = f"{path.name}:{getattr(node, 'lineno', 0)}: {module}"
        if isinstance(node, ast.Import):
            out.update(f"{where} imports {a.name}" for a in node.names
                       if a.name.split(".")[0] == top)
        elif isinstance(node, ast.ImportFrom) and _resolve(node, package) == top:
            for alias in node.names:
                submodule = (root / f"{alias.name}.py").exists() or (root / alias.name).is_dir()
                if not submodule and alias.name != "__version__":
                    out.add(f"{where} takes {alias.name} from the top-level namespace")
    return out


_LOADER = "_lazy.py"  # the lazy loader: import_module on names of its own tables


def string_imports(root: Path = SRC, files: list[Path] | None = None) -> set[str]:
    """Calls of ``import_module`` or ``__import__`` anywhere but the lazy loader.

    An import by a string (``importlib.import_module("wavenb.reference.continuous")``) is
    invisible to import-linter; the package needs none outside :mod:`wavenb._lazy`, whose
    tables can only name submodules of the package that attaches them.
    """
    out = set()
    for path, module, node, _ in _walk_imports(root, files):
        if path.name == _LOADER and path.parent == root or not isinstance(node, ast.Call):
            continue
        func = node.func
        name = func.id if isinstance(func, ast.Name) else getattr(func, "attr", None)
        if name in ("import_module", "__import__"):
            arg = ast.unparse(node.args[0]) if node.args else ""
            out.add(f"{path.name}:{node.lineno}: {module} calls {name}({arg})")
    return out


# Private names that cross subpackages: none is left (the list may only stay empty; a new
# crossing fails the test).
_PRIVATE_DEBT: set[str] = set()


def test_no_private_name_crosses_subpackages_beyond_the_known_debt():
    assert private_crossings() == _PRIVATE_DEBT


def test_no_module_uses_the_lazy_top_level_namespace():
    assert lazy_namespace_uses() == set()


def test_no_import_by_a_string_outside_the_lazy_loader():
    assert string_imports() == set()


# --- lint-imports on the package, and on copies with one violation each ----------------------

def _lint_imports(src_parent: Path, *contracts: str) -> subprocess.CompletedProcess:
    args = [str(LINT_IMPORTS), "--config", str(ROOT / "pyproject.toml"), "--no-cache",
            "--no-logo", *(f"--contract={c}" for c in contracts)]
    env = {**os.environ, "PYTHONPATH": str(src_parent), "COLUMNS": "200"}
    return subprocess.run(args, cwd=src_parent, env=env, capture_output=True, text=True)


# lint-imports on every violation in one process (a process each cost 0.35 s, 0.2 s of it
# starting Python and importing import-linter): import-linter's own entry point, the function
# the lint-imports command calls, once per case with the case's violation written into the
# copy and taken out again.  The process imports no wavenb: grimp finds the copy on sys.path.
_LINT_EACH = """
import contextlib, io, json, sys
from pathlib import Path
from importlinter.cli import lint_imports
config, parent = sys.argv[1], Path(sys.argv[2])
results = {}
for case, (file, code, contracts) in json.loads(sys.stdin.read()).items():
    target = parent / "wavenb" / file
    original = target.read_text(encoding="utf-8")
    target.write_text(original + "\\n\\n" + code, encoding="utf-8")
    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out):
            code = lint_imports(config_filename=config, limit_to_contracts=tuple(contracts),
                                no_cache=True, no_logo=True)
    finally:
        target.write_text(original, encoding="utf-8")
    results[case] = [code, out.getvalue()]
json.dump(results, sys.stdout)
"""


def _lint_imports_each(src_parent: Path, cases: dict) -> dict[str, tuple[int, str]]:
    """``{case: (exit status, report)}`` of lint-imports on ``src_parent`` with each case's
    ``(file, code, contracts)`` appended in turn."""
    env = {**os.environ, "PYTHONPATH": str(src_parent), "COLUMNS": "200"}
    done = subprocess.run([sys.executable, "-c", _LINT_EACH, str(ROOT / "pyproject.toml"),
                           str(src_parent)], input=json.dumps(cases), cwd=src_parent, env=env,
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return {case: (code, report) for case, (code, report) in json.loads(done.stdout).items()}


def test_the_import_contracts_hold():
    out = _lint_imports(SRC.parent)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "0 broken" in out.stdout


@dataclass(frozen=True)
class Violation:
    """One deliberate violation: ``code`` appended to ``file`` of a copy of the package."""

    file: str
    code: str
    contract: str | None  # the import contract that must break; None: lint-imports passes
    rule: str | None = None  # the source rule that must catch it (a function of this module)
    shows: str = ""  # text the report must contain (the offending import)


VIOLATIONS = {
    # the three that passed the old test: (a) an early stage importing later ones …
    "model imports control and scattering": Violation(
        "model/cells.py", "from ..control import fractional_compensator\n"
        "from ..scattering import star\n", "layers", shows="wavenb.model.cells -> wavenb.control"),
    # … (b) waves reaching analysis through the lazy namespace …
    "waves uses wn.analysis.peak_reductions": Violation(
        "waves/dispersion.py", "def _violation():\n    import wavenb as wn\n\n"
        "    return wn.analysis.peak_reductions\n", None, "lazy_namespace_uses", "imports wavenb"),
    "waves takes a name from the top level": Violation(
        "waves/dispersion.py", "from .. import peak_reductions\n", None, "lazy_namespace_uses",
        "takes peak_reductions"),
    # … (c) the reference imported by a string
    "import_module of the reference": Violation(
        "structures/chain.py", "def _violation():\n    import importlib\n\n    return "
        "importlib.import_module('wavenb.reference.continuous')\n", None, "string_imports",
        "import_module('wavenb.reference.continuous')"),
    "__import__ of analysis": Violation(
        "waves/pencil.py", "_a = __import__('wavenb.analysis')\n", None, "string_imports",
        "__import__('wavenb.analysis')"),
    # the layers, inside functions too
    "structures imports the Compensator of control": Violation(
        "structures/chain.py", "from ..control.compensators import Compensator as _C\n",
        "layers", shows="wavenb.structures.chain -> wavenb.control.compensators"),
    "control imports analysis in a function": Violation(
        "control/plant.py", "def _violation():\n    from ..analysis import stability\n",
        "layers", shows="wavenb.control.plant -> wavenb.analysis"),
    "paper imports the cli": Violation(
        "paper/example.py", "from .. import cli_cell\n", "layers",
        shows="wavenb.paper.example -> wavenb.cli_cell"),
    # the reference's fence
    "waves imports the reference": Violation(
        "waves/dispersion.py", "from ..reference import continuous\n", "reference",
        shows="wavenb.waves.dispersion -> wavenb.reference"),
    "analysis/studies imports the reference": Violation(
        "analysis/studies.py", "from ..reference import wavenumber\n", "reference",
        shows="wavenb.analysis.studies -> wavenb.reference"),
    "analysis/studies imports the validation module": Violation(
        "analysis/studies.py", "from .validation import lambda1_error\n",
        "reference-importers", shows="wavenb.analysis.studies -> wavenb.analysis.validation"),
    "the reference imports the model": Violation(
        "reference/continuous.py", "from ..model.parameters import BeamParameters\n",
        "reference-alone", shows="wavenb.reference.continuous -> wavenb.model.parameters"),
    "io imports the paper": Violation(
        "io.py", "def _violation():\n    from .paper import BEAM\n", "no-paper-below",
        shows="wavenb.io -> wavenb.paper"),
    "symbolic imports the model": Violation(
        "symbolic/codegen.py", "from ..model import element\n", "independent-sources",
        shows="wavenb.symbolic.codegen -> wavenb.model.element"),
    # cycles hidden in functions and under TYPE_CHECKING
    "powerlaw imports plant in a function": Violation(
        "control/powerlaw.py", "def _violation():\n    from .plant import closed_loop_map\n",
        "acyclic", shows=".powerlaw -> .plant"),
    "compensators imports plant for typing": Violation(
        "control/compensators.py", "from typing import TYPE_CHECKING\n\nif TYPE_CHECKING:\n"
        "    from .plant import GeneralizedPlant\n", "acyclic", shows="wavenb.control"),
    "the shared cli helpers import cli_cell": Violation(
        "_cli_args.py", "def _violation():\n    from .cli_cell import compute_waves\n",
        "acyclic", shows="._cli_args"),
    # a private name across subpackages
    "analysis imports a private helper of control": Violation(
        "analysis/frf.py", "from ..control.powerlaw import _fit_one\n", None,
        "private_crossings", "wavenb.control.powerlaw._fit_one"),
}


@pytest.fixture(scope="module")
def violated_copy(tmp_path_factory) -> Path:
    """A copy of the package (its parent folder is returned), without bytecode, into which
    each case writes its violation and then takes it out again."""
    parent = tmp_path_factory.mktemp("violated") / "src"
    shutil.copytree(SRC, parent / "wavenb", ignore=shutil.ignore_patterns("__pycache__"))
    return parent


@pytest.fixture(scope="module")
def lint_reports(violated_copy) -> dict[str, tuple[int, str]]:
    """lint-imports on the copy with each violation alone: ``{case: (status, report)}``."""
    return _lint_imports_each(violated_copy, {
        case: (v.file, v.code, [v.contract] if v.contract else [])
        for case, v in VIOLATIONS.items()})


@pytest.mark.parametrize("case", list(VIOLATIONS))
def test_a_deliberate_violation_is_caught(case, violated_copy, lint_reports):
    v = VIOLATIONS[case]
    parent = violated_copy
    target = parent / "wavenb" / v.file
    original = target.read_text(encoding="utf-8")
    target.write_text(original + "\n\n" + v.code, encoding="utf-8")
    try:
        checkers = (private_crossings, lazy_namespace_uses, string_imports)
        found = {check: check(parent / "wavenb", [target]) for check in checkers}
    finally:
        target.write_text(original, encoding="utf-8")
    # a contract case: that contract alone breaks, on this import; otherwise no contract does
    status, report = lint_reports[case]
    if v.contract is None:
        assert status == 0, f"lint-imports was expected to miss {case!r}:\n{report}"
    else:
        assert status == 1 and "1 broken" in report, f"missed {case!r}:\n{report}"
        assert v.shows in report, report
    for check in checkers:  # on the file changed, against the same file unchanged (the source's)
        clean = check(SRC, [SRC / v.file])
        if check.__name__ == v.rule:
            new = found[check] - clean
            assert new and all(v.shows in f for f in new), (case, new)
        else:
            assert found[check] == clean, (case, check.__name__, found[check] - clean)
