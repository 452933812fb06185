"""The workbook's data files: what each holds, in which units, which notebook writes it and
which notebooks read it, and the provenance every file carries.

:data:`DATA_FILES` is the one registry.  From it

- :func:`save_data` writes a data file with its provenance (the notebook that made it, the
  package version and a hash of the lock ``environment.txt``) and its units: a CSV gets a
  sidecar ``<name>.meta.json`` (the CSV itself keeps its single header line), a JSON file a
  ``"provenance"`` key, a Markdown file a closing comment;
- ``python -m wavenb.paper.datafiles --make`` prints the Makefile fragment
  ``notebooks/deps.mk`` that orders the notebooks by the files they read, so that
  ``make workbook`` runs independent notebooks in parallel;
- ``python -m wavenb.paper.datafiles --map`` prints the README's table of the files.

Nothing here is a timestamp, so rewriting a file with the same content gives the same bytes.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import __version__
from .. import io as wio
from .paths import data_path, repo_root

__all__ = [
    "DATA_FILES",
    "DataFile",
    "deps_makefile",
    "lock_hash",
    "notebook_order",
    "provenance",
    "readme_map",
    "save_data",
]

#: The suffixes of the two real columns a complex quantity is split into (io.complex_columns).
_PAIR = ("_re", "_im")


def _columns(prefixes: Mapping[str, str]) -> dict[str, str]:
    out = {}
    for prefix, unit in prefixes.items():
        for suffix in _PAIR:
            out[prefix + suffix] = unit
    return out


@dataclass(frozen=True)
class DataFile:
    """One data file of the workbook.

    Parameters
    ----------
    name : str
        File name inside ``data/``.
    writers : tuple of str
        Stems of the notebooks that write it, in the order they run (a later writer reads the
        file and adds to it).
    readers : tuple of str
        Stems of the notebooks that read it (its writers excepted).
    units : dict of str to str
        Unit of every column (CSV) or of every top-level quantity (JSON); ``"1"`` means
        dimensionless.
    description : str
        One sentence on what the file holds.

    Examples
    --------
    >>> from wavenb.paper.datafiles import DATA_FILES
    >>> f = DATA_FILES["fig6_frf.csv"]
    >>> f.writers, f.units["open_re"]
    (('07_closed_loop_figure6',), 'm/N')
    """

    name: str
    writers: tuple[str, ...]
    readers: tuple[str, ...]
    units: dict[str, str] = field(default_factory=dict)
    description: str = ""

    @property
    def path(self) -> Path:
        """Absolute path of the file in the repository's ``data/``."""
        return data_path(self.name)

    @property
    def meta_path(self) -> Path | None:
        """Path of the sidecar provenance file of a CSV, ``None`` for other kinds."""
        return data_path(self.name + ".meta.json") if self.name.endswith(".csv") else None


_FIG5_UNITS = {"freq_hz": "Hz",
               **_columns({f"S{i}{j}": "1" for i in (1, 2) for j in (1, 2)}),
               **_columns({"V1": "m/N", "V2": "m/N", "J1": "1", "J2": "1", "G": "m/N"})}

#: Every data file of the workbook, by name.
DATA_FILES: dict[str, DataFile] = {
    f.name: f
    for f in (
        DataFile(
            "fig4_eigenvalues.csv",
            writers=("02_waves_figure4",),
            readers=(),
            units={"freq_hz": "Hz", **_columns({"lambda1": "1", "lambda2": "1"})},
            description="Right-going eigenvalues λ1, λ2 of one element's transfer matrix "
                        "(Figure 4).",
        ),
        DataFile(
            "fig5_scattering.csv",
            writers=("05a_scattering_figure5",),
            readers=("05b_fit_reproduction", "06_hinf_compensator", "07_closed_loop_figure6"),
            units=_FIG5_UNITS,
            description="Free-end scattering S, actuation V, sensor J and G of eqs. (33)–(36) "
                        "in the real-Jordan basis, for a unit shear force at node 0 "
                        "(Figure 5).",
        ),
        DataFile(
            "model.json",
            writers=("05b_fit_reproduction", "06_hinf_compensator"),
            readers=("07_closed_loop_figure6", "08_closed_loop_stability", "09_time_domain",
                     "10_statespace_hinf", "11_generality", "13_design_space",
                     "14_frf_explorer"),
            units={
                "fit": "each entry is coefficient·s^exponent with s in rad/s; the entry's "
                       "unit is that of its column in fig5_scattering.csv, the coefficient's "
                       "that unit times (rad/s)^(−exponent)",
                "controller": "u = gain·s^exponent·y0, u in N and y0 in m: gain in "
                              "N/m·(rad/s)^(−exponent)",
            },
            description="The fitted power-law model of the free end and the designed "
                        "compensator gain.",
        ),
        DataFile(
            "fig6_frf.csv",
            writers=("07_closed_loop_figure6",),
            readers=(),
            units={"freq_hz": "Hz", **_columns({"open": "m/N", "closed": "m/N"})},
            description="Free-end receptance y0/f without and with the compensator "
                        "(Figure 6).",
        ),
        DataFile(
            "reproduction_report.md",
            writers=("07_closed_loop_figure6",),
            readers=(),
            units={"table": "each row states its own unit"},
            description="The reproduction report: the paper's numbers against ours, with a "
                        "verdict each; the README carries it verbatim.",
        ),
        DataFile(
            "reproduction_report.json",
            writers=("07_closed_loop_figure6",),
            readers=(),
            units={"verdicts": "words, each with the rule that assigns it",
                   "rows": "each row's paper and ours are in the unit of its item (the "
                           "coefficients as in model.json, levels in dB, frequencies in Hz)"},
            description="The rows of the reproduction report, from which the README's summary "
                        "is generated.",
        ),
        DataFile(
            "stability_summary.json",
            writers=("08_closed_loop_stability",),
            readers=(),
            units={"f_ref_hz": "Hz", "phase_margin_deg": "degree",
                   "closed_loop_frf_median_difference": "1 (relative)",
                   "nyquist_min_distance": "1", "zeta_closed_below_1khz": "1",
                   "eta_below_1khz": "1",
                   "counts": "nyquist_count, exact_roots, exact_unstable, statespace_states and "
                             "positive_gain_unstable_roots are counts"},
            description="The closed-loop stability verdicts of notebook 08, from which the "
                        "README's 'beyond the paper' block is generated.",
        ),
        DataFile(
            "design_space.json",
            writers=("13_design_space",),
            readers=(),
            units={"gains": "N/m·(rad/s)^(−1.5), as the controller gain of model.json; "
                            "shares and damping ratios are dimensionless",
                   "pulse": "peak force in N, peak stroke in m",
                   "realisable": "largest real part of a closed-loop eigenvalue in 1/s"},
            description="The design space of notebook 13: the best gains by each criterion, "
                        "absorbed and reflected power, effort, a realisable controller.",
        ),
        DataFile(
            "general_cells_waves.csv",
            writers=("12_general_cells",),
            readers=(),
            units={"freq_hz": "Hz",
                   **_columns({"lambda1": "1", "lambda2": "1", "lambda3": "1"})},
            description="The three right-going wave eigenvalues of the zigzag frame cell, by "
                        "decreasing modulus (what 'wavenb waves --cell' writes).",
        ),
        DataFile(
            "general_cells_frf.csv",
            writers=("12_general_cells",),
            readers=(),
            units={"freq_hz": "Hz", **_columns({"open": "m/N", "closed": "m/N"})},
            description="Receptance X0/F_X at the free face of the ten-cell zigzag frame, "
                        "without and with the diagonal fractional compensator.",
        ),
    )
}


def lock_hash() -> str:
    """SHA-256 of the pins of the lock file ``environment.txt`` at the repository root.

    Only the pins count (its ``name==version`` lines, one ``\\n`` after each, in the file's
    order): a changed comment leaves every data file's provenance as it was.

    Returns
    -------
    str
        ``"sha256:<hex digest>"``.

    Examples
    --------
    >>> lock_hash().startswith("sha256:")
    True
    """
    text = (repo_root() / "environment.txt").read_text(encoding="utf-8")
    pins = "".join(f"{line.strip()}\n" for line in text.splitlines()
                   if line.strip() and not line.lstrip().startswith(("#", "-")))
    digest = hashlib.sha256(pins.encode("utf-8")).hexdigest()
    return f"sha256:{digest}"


def _entry(name: str) -> DataFile:
    if not isinstance(name, str) or name not in DATA_FILES:
        known = ", ".join(sorted(DATA_FILES))
        raise ValueError(f"name must be one of the workbook's data files ({known}), got {name!r}")
    return DATA_FILES[name]


def provenance(name: str, notebook: str) -> dict[str, Any]:
    """The provenance record of data file ``name`` as written by ``notebook``.

    Parameters
    ----------
    name : str
        A key of :data:`DATA_FILES`.
    notebook : str
        Stem of the notebook that writes the file now; it must be one of the file's writers.

    Returns
    -------
    dict
        ``file``, ``description``, ``notebooks`` (every writer of the file, as repository
        paths), ``wavenb_version``, ``lock`` (:func:`lock_hash`) and ``units``.

    Raises
    ------
    ValueError
        If ``name`` is not a registered data file or ``notebook`` is not one of its writers.

    Examples
    --------
    >>> p = provenance("fig6_frf.csv", "07_closed_loop_figure6")
    >>> p["notebooks"], p["units"]["freq_hz"]
    (['notebooks/07_closed_loop_figure6.ipynb'], 'Hz')
    """
    entry = _entry(name)
    if notebook not in entry.writers:
        raise ValueError(
            f"notebook must be a writer of {name} ({', '.join(entry.writers)}), got {notebook!r}")
    # Every writer is listed, whichever writes now: a file that two notebooks write (each
    # keeping the other's part) then gets the same bytes from either, so the order in which
    # parallel runs finish does not change it.
    return {
        "file": f"data/{name}",
        "description": entry.description,
        "notebooks": [f"notebooks/{stem}.ipynb" for stem in entry.writers],
        "wavenb_version": __version__,
        "lock": lock_hash(),
        "units": dict(entry.units),
    }


def save_data(name: str, content: Any, *, notebook: str) -> Path:
    """Write data file ``name`` with its provenance and units, atomically.

    Parameters
    ----------
    name : str
        A key of :data:`DATA_FILES`; its suffix decides the format.
    content : mapping or str
        For ``.csv``: the columns, as for :func:`wavenb.io.write_csv`; their names must be
        exactly the registered ones.  For ``.json``: a mapping; a ``"provenance"`` key is
        added (replacing one read from an earlier writer).  For ``.md``: the text; a closing
        HTML comment carries the provenance.
    notebook : str
        Stem of the notebook writing the file, one of the file's registered writers.

    Returns
    -------
    pathlib.Path
        The data file written (for a CSV, its sidecar ``<name>.meta.json`` is written too).
        Under ``WAVENB_OUTPUTS=check`` (``make test``; :func:`wavenb.io.writes_outputs`) the
        content is checked the same way but nothing is written, and the path is returned.

    Raises
    ------
    ValueError
        If ``name`` or ``notebook`` is not registered, or a CSV's columns differ from the
        registered ones, or ``WAVENB_OUTPUTS`` has a value other than ``write`` or
        ``check``.  Nothing is written then.

    Examples
    --------
    >>> from wavenb.paper.datafiles import save_data
    >>> save_data("nothing.csv", {}, notebook="x")
    Traceback (most recent call last):
    ...
    ValueError: name must be one of the workbook's data files (...), got 'nothing.csv'
    """
    entry = _entry(name)
    record = provenance(name, notebook)
    if name.endswith(".csv"):
        if not isinstance(content, Mapping) or list(content) != list(entry.units):
            got = list(content) if isinstance(content, Mapping) else type(content).__name__
            raise ValueError(f"content of {name} must have the columns {list(entry.units)}, "
                             f"got {got}")
        # the bytes write_csv and write_json would write, the data file first
        files = {entry.path: wio.csv_text(content).encode("ascii"),
                 entry.meta_path: wio.json_text(record).encode("utf-8")}
    elif name.endswith(".json"):
        if not isinstance(content, Mapping):
            raise ValueError(f"content of {name} must be a mapping, got {type(content).__name__}")
        body = {k: v for k, v in content.items() if k != "provenance"}
        files = {entry.path: wio.json_text({**body, "provenance": record}).encode("utf-8")}
    else:
        if not isinstance(content, str):
            raise ValueError(f"content of {name} must be text, got {type(content).__name__}")
        comment = "<!-- provenance: " + json.dumps(record, sort_keys=True) + " -->\n"
        files = {entry.path: (content.rstrip("\n") + "\n\n" + comment).encode("utf-8")}
    if wio.writes_outputs():  # under make test the content is checked, nothing written
        for path, data in files.items():
            wio.atomic_write_bytes(path, data)
    return entry.path


def notebook_order() -> dict[str, tuple[str, ...]]:
    """Which notebooks each notebook must follow, from the files it reads and rewrites.

    A reader follows the last writer of each file it reads; a later writer of a file follows
    the earlier one.

    Returns
    -------
    dict of str to tuple of str
        Notebook stem to the stems it depends on (only notebooks with a dependency appear).

    Examples
    --------
    >>> notebook_order()["06_hinf_compensator"]
    ('05a_scattering_figure5', '05b_fit_reproduction')
    """
    after: dict[str, set[str]] = {}
    for entry in DATA_FILES.values():
        for earlier, later in zip(entry.writers, entry.writers[1:], strict=False):
            after.setdefault(later, set()).add(earlier)
        for reader in entry.readers:
            after.setdefault(reader, set()).add(entry.writers[-1])
    return {nb: tuple(sorted(deps)) for nb, deps in sorted(after.items())}


def start_order() -> tuple[str, ...]:
    """The notebooks that others wait for, those with the most waiting (directly or not) first.

    ``make workbook`` runs these first, one after another in this order as a single job, so
    that the chain every later notebook waits for (05a, 05b, 06) begins at once and goes on
    without waiting for a free slot, while the other notebooks fill the other slots.  Each one
    comes after every notebook it waits for (a test checks it).

    Returns
    -------
    tuple of str
        Notebook stems with at least one dependant, by decreasing number of dependants
        (then by name).

    Examples
    --------
    >>> start_order()[:3]
    ('05a_scattering_figure5', '05b_fit_reproduction', '06_hinf_compensator')
    """
    order = notebook_order()

    def ancestors(nb: str) -> set[str]:
        found: set[str] = set()
        for dep in order.get(nb, ()):
            found |= {dep} | ancestors(dep)
        return found

    waiting: dict[str, int] = {}
    for nb in order:
        for dep in ancestors(nb):
            waiting[dep] = waiting.get(dep, 0) + 1
    return tuple(sorted(waiting, key=lambda nb: (-waiting[nb], nb)))


def deps_makefile() -> str:
    """The Makefile fragment ``notebooks/deps.mk``: one ordering rule per dependent notebook,
    and the notebooks to start first.

    Returns
    -------
    str
        Lines ``$(NB)<stem>: $(NB)<dependency> ...``, sorted, then ``NB_FIRST = <stem> ...``
        (:func:`start_order`), with a header saying they are generated.  The Makefile sets
        ``NB`` to the folder of its notebook stamps before it includes the fragment.

    Examples
    --------
    >>> print(deps_makefile().splitlines()[4])
    $(NB)05b_fit_reproduction: $(NB)05a_scattering_figure5
    >>> print(deps_makefile().splitlines()[-1].split()[:3])
    ['NB_FIRST', '=', '05a_scattering_figure5']
    """
    lines = ["# Generated by 'python -m wavenb.paper.datafiles --make' from",
             "# wavenb.paper.datafiles.DATA_FILES; do not edit.  A notebook runs after the",
             "# notebooks that write the data files it reads (the Makefile sets NB to the",
             "# folder of its notebook stamps)."]
    for nb, deps in notebook_order().items():
        lines.append(f"$(NB){nb}: " + " ".join(f"$(NB){d}" for d in deps))
    lines.append("# Started first: the notebooks others wait for, most waited-for first.")
    lines.append("NB_FIRST = " + " ".join(start_order()))
    return "\n".join(lines) + "\n"


def readme_map() -> str:
    """The README's table of data files: writer, readers, units, description.

    Returns
    -------
    str
        A Markdown table, one row per data file.

    Examples
    --------
    >>> readme_map().splitlines()[0]
    '| file | written by | read by | what it holds |'
    """
    rows = ["| file | written by | read by | what it holds |", "|---|---|---|---|"]
    for entry in DATA_FILES.values():
        writers = ", then ".join(f"`{w}`" for w in entry.writers)
        readers = ", ".join(f"`{r}`" for r in entry.readers) or "—"
        rows.append(f"| `data/{entry.name}` | {writers} | {readers} | {entry.description} |")
    return "\n".join(rows) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Print the Makefile fragment (``--make``) or the README table (``--map``).

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status, 0.

    Examples
    --------
    >>> main(["--map"])  # doctest: +ELLIPSIS
    | file | written by | read by | what it holds |
    ...
    0
    """
    parser = argparse.ArgumentParser(prog="python -m wavenb.paper.datafiles")
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--make", action="store_true", help="print notebooks/deps.mk")
    group.add_argument("--map", action="store_true", help="print the README's data-file table")
    args = parser.parse_args(argv)
    sys.stdout.write(deps_makefile() if args.make else readme_map())
    sys.stdout.flush()
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
