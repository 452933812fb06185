"""Keep jsonschema from building its IRI grammar in the workbook's own tooling processes.

``nbformat`` imports ``jsonschema``, whose format checkers import ``rfc3987-syntax`` when it is
installed (JupyterLab's ``jupyter-events`` installs it); that module compiles a Lark grammar at
import, 1.5–1.7 s on the 2-core machine, in every process that reads a notebook: each
notebook runner of ``make workbook``, the site builder, and each pytest process of ``make test``
(nbval reads notebooks).  None of them checks an IRI: nbformat's schema has no such format, and
jsonschema guards that import and only leaves the two IRI formats unchecked without it.

Import this module before ``nbformat``: ``tools/execute_notebook.py`` and
``tools/build_site.py`` do, and ``make test`` loads it as a pytest plugin (``-p
tools.fast_imports``, which pytest imports before the installed plugins, nbval among them,
in the main process and in every xdist worker).  Nothing else changes: the module is not
part of the package, and a notebook kernel never imports it.
"""

from __future__ import annotations

import sys

#: The module not imported (``sys.modules[name] = None`` makes ``import name`` raise ImportError).
SKIPPED = "rfc3987_syntax"

sys.modules.setdefault(SKIPPED, None)
