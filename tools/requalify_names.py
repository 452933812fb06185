"""Rewrite uses of names that left ``import wavenb as wn`` to their subpackage.

The top-level namespace keeps the pipeline's verbs and value types (``wavenb._names.NAMES``);
every other public name of a pipeline subpackage stays reachable there.  This rewrites
``wn.<name>`` to ``wn.<subpackage>.<name>`` and ``wavenb.<name>`` (prose, cross-references) to
``wavenb.<subpackage>.<name>`` in Python files, Markdown and the cells of notebooks (through
nbformat, so a notebook stays valid JSON), for the names that are not in ``NAMES``.  It is
idempotent: run it again after merging a branch that still uses the old spelling.

    python tools/requalify_names.py FILE_OR_FOLDER ...      (prints the files it changed)
"""

from __future__ import annotations

import importlib
import re
import sys
from pathlib import Path

from wavenb._names import NAMES

SUBPACKAGES = ("conventions", "model", "waves", "scattering", "structures", "control",
               "analysis")


def moved_names() -> dict[str, str]:
    """Public name of a pipeline subpackage, not on the top level → its subpackage."""
    out: dict[str, str] = {}
    for sub in SUBPACKAGES:
        for name in importlib.import_module(f"wavenb.{sub}").__all__:
            if name not in NAMES:
                out.setdefault(name, sub)
    return out


def rewrite(text: str, moved: dict[str, str]) -> str:
    """``text`` with ``wn.<name>`` and ``wavenb.<name>`` of the moved names requalified."""
    if not moved:
        return text
    names = "|".join(sorted(map(re.escape, moved), key=len, reverse=True))
    pattern = re.compile(rf"(?<![\w.])(wn|wavenb)\.({names})\b")
    text = pattern.sub(lambda m: f"{m.group(1)}.{moved[m.group(2)]}.{m.group(2)}", text)

    def from_import(m: re.Match) -> str:  # from wavenb import a, b (all moved, one subpackage)
        items = [x.strip() for x in m.group(1).split(",")]
        subs = {moved.get(x.split(" as ")[0].strip()) for x in items}
        if len(subs) == 1 and None not in subs:
            return f"from wavenb.{subs.pop()} import {m.group(1)}"
        return m.group(0)

    return re.sub(r"from wavenb import ([\w ,]+)$", from_import, text, flags=re.M)


def split_from_imports(source: str, moved: dict[str, str]) -> str:
    """Python ``source`` with each ``from wavenb import …`` of moved names split by subpackage.

    ``from wavenb import A, b, paper`` (``b`` moved to waves) becomes ``from wavenb import A,
    paper`` and ``from wavenb.waves import b``, at the same indentation (run ``ruff --fix``
    afterwards to sort and wrap them).
    """
    import ast

    lines = source.splitlines(keepends=True)
    edits = []
    for node in ast.walk(ast.parse(source)):
        if not (isinstance(node, ast.ImportFrom) and node.module == "wavenb" and not node.level):
            continue
        if not any(a.name in moved for a in node.names):
            continue
        groups: dict[str, list[str]] = {}
        for a in node.names:
            spelled = a.name if a.asname is None else f"{a.name} as {a.asname}"
            where = f"wavenb.{moved[a.name]}" if a.name in moved else "wavenb"
            groups.setdefault(where, []).append(spelled)
        indent = " " * node.col_offset
        text = "".join(f"{indent}from {where} import {', '.join(names)}\n"
                       for where, names in sorted(groups.items()))
        edits.append((node.lineno - 1, node.end_lineno, text))
    for start, end, text in sorted(edits, reverse=True):
        lines[start:end] = [text]
    return "".join(lines)


def rewrite_file(path: Path, moved: dict[str, str]) -> bool:
    """Rewrite one file in place; ``True`` if it changed."""
    if path.suffix == ".ipynb":
        import nbformat

        nb = nbformat.read(path, as_version=4)
        changed = False
        for cell in nb.cells:
            new = rewrite(cell.source, moved)
            if new != cell.source:
                cell.source, changed = new, True
        if changed:
            nbformat.write(nb, path)
        return changed
    text = path.read_text(encoding="utf-8")
    new = rewrite(text, moved)
    if path.suffix == ".py":
        new = split_from_imports(new, moved)
    if new != text:
        path.write_text(new, encoding="utf-8")
    return new != text


def main(argv: list[str]) -> int:
    moved = moved_names()
    for arg in argv:
        root = Path(arg)
        files = [root] if root.is_file() else sorted(
            p for p in root.rglob("*") if p.suffix in (".py", ".md", ".ipynb")
            and ".venv" not in p.parts and ".ipynb_checkpoints" not in p.parts)
        for path in files:
            if path.name != "requalify_names.py" and rewrite_file(path, moved):
                print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
