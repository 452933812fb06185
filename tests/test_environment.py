"""The locks: environment.txt (make test, make workbook) and environment-lab.txt (JupyterLab).

Every requirement is one exact ``==`` pin, in alphabetical order, none repeated; the lab lock
adds to the test lock and repeats none of its pins; the test lock installs no JupyterLab or
Jupyter server (whose ``jupyter-events`` makes every process that reads a notebook compile an
IRI grammar at import); and the environment these tests run in is the lock.
"""

from __future__ import annotations

import re
import subprocess
import sys
from importlib import metadata

import pytest

from wavenb.paper.paths import repo_root

ROOT = repo_root()
_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([0-9][0-9A-Za-z.+!-]*)$")


def _normal(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _pins(name: str) -> tuple[dict[str, str], list[str]]:
    """The pins of a lock file (normalised name -> version) and its other requirement lines."""
    pins, other = {}, []
    for line in (ROOT / name).read_text(encoding="utf-8").splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        match = _PIN.match(line)
        if match is None:
            other.append(line)
            continue
        key = _normal(match.group(1))
        assert key not in pins, f"{name}: {match.group(1)} is pinned twice"
        pins[key] = match.group(2)
    return pins, other


@pytest.mark.parametrize("name", ["environment.txt", "environment-lab.txt"])
def test_every_requirement_is_an_exact_pin_in_order(name: str) -> None:
    pins, other = _pins(name)
    allowed = ["-r environment.txt"] if name == "environment-lab.txt" else []
    assert other == allowed, f"{name}: lines that are not 'name==version': {other}"
    assert list(pins) == sorted(pins), f"{name}: pins out of alphabetical order"
    assert pins, name


def test_the_lab_lock_adds_to_the_test_lock_and_repeats_none_of_it() -> None:
    test, _ = _pins("environment.txt")
    lab, _ = _pins("environment-lab.txt")
    assert "jupyterlab" in lab
    assert not set(lab) & set(test), f"pinned in both locks: {sorted(set(lab) & set(test))}"


@pytest.mark.parametrize("package", ["jupyterlab", "jupyter-server", "jupyter-events",
                                     "notebook", "rfc3987-syntax", "lark"])
def test_the_test_lock_installs_no_jupyterlab(package: str) -> None:
    test, _ = _pins("environment.txt")
    assert package not in test


def test_the_running_environment_is_the_lock() -> None:
    test, _ = _pins("environment.txt")
    moved = {}
    for name, version in test.items():
        try:
            installed = metadata.version(name)
        except metadata.PackageNotFoundError:
            installed = None
        if installed != version:
            moved[name] = (version, installed)
    assert not moved, f"packages that differ from environment.txt (pinned, installed): {moved}"


def test_reading_a_notebook_imports_no_iri_grammar() -> None:
    # nbformat validates with jsonschema, whose format checkers import rfc3987_syntax when it
    # is installed (1.7 s of Lark grammar at import): the test lock keeps it out.
    script = ("import sys, nbformat; nbformat.validate(nbformat.read(sys.argv[1], 4)); "
              "print(sorted(m for m in sys.modules if m.startswith(('rfc3987', 'lark'))))")
    nb = next((ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))
    out = subprocess.run([sys.executable, "-c", script, str(nb)], capture_output=True,
                         text=True, check=True).stdout
    assert out.strip() == "[]", (
        f"reading a notebook imported {out.strip()}: this venv has packages the lock does not "
        "(JupyterLab's?); rebuild it from the lock with 'make clean-venv .venv'")
