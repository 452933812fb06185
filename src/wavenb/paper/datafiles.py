"""The workbook's data files: what each holds, in which units, which notebook writes it and
which notebooks read it, and the provenance every file carries.

:data:`DATA_FILES` is the one registry.  From it

- :func:`save_data` writes a data file with its provenance (the notebook that made it, the
  package version and a hash of the lock ``environment.txt``), its units and its stated error
  bounds: a CSV gets a sidecar ``<name>.meta.json`` (the CSV itself keeps its single header
  line), a JSON file a ``"provenance"`` key, a Markdown file a closing comment;
- every number is written with the digits its error bound leaves (:class:`Tolerance`,
  :func:`wavenb.io.format_within`): the bound is stated once here, per column of a CSV or
  per key of a JSON file, and ``tools/check_outputs.py`` (``make check-outputs``) compares a
  regenerated file with the committed one within it;
- ``python -m wavenb.paper.datafiles --make`` prints the Makefile fragment
  ``notebooks/deps.mk`` that orders the notebooks by the files they read, so that
  ``make workbook`` runs independent notebooks in parallel;
- ``python -m wavenb.paper.datafiles --map`` prints the README's table of the files.

Nothing here is a timestamp, so rewriting a file with the same content gives the same bytes.
"""

from __future__ import annotations

import argparse
import fnmatch
import hashlib
import json
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from .. import io as wio
from .paths import data_path, repo_root

__all__ = [
    "DATA_FILES",
    "DataFile",
    "Tolerance",
    "deps_makefile",
    "lock_hash",
    "notebook_order",
    "csv_bounds",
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
class Tolerance:
    """The stated error bound of the values of a data-file column or JSON key.

    A value ``x`` is accurate to ``abs + rel * scale``, ``scale`` being ``|x|``, or the
    modulus ``|z|`` for the two columns ``<name>_re``, ``<name>_im`` of a complex quantity
    (the error of a complex number is relative to its modulus, not to each part).  The file
    writes the value with the digits this bound leaves (:func:`wavenb.io.format_within`:
    half a unit of the last digit is at most a tenth of the bound), and ``make
    check-outputs`` accepts a regenerated value that differs from the committed one by at
    most the bound.

    Parameters
    ----------
    rel : float
        Relative part of the bound.
    abs : float
        Absolute part, in the column's unit.
    basis : str
        Where the bound comes from: the notebook's check it rests on, or the round-off
        estimate, and the largest move measured between two CPUs.
    exact : bool
        The values are where the others were evaluated (a frequency grid): they are written
        in full (the shortest text that gives the float back), and ``rel``/``abs`` only say
        how far a regenerated grid may move (a located peak moves with round-off).

    Examples
    --------
    >>> Tolerance(rel=1e-8, abs=1e-12).bound(-2.0) == 1e-12 + 2e-8
    True
    """

    rel: float = 0.0
    abs: float = 0.0
    basis: str = ""
    exact: bool = False

    def __post_init__(self) -> None:
        for name in ("rel", "abs"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and np.isfinite(value) and value >= 0):
                raise ValueError(f"{name} must be a finite non-negative number, got {value!r}")
        if not self.exact and self.rel == 0 and self.abs == 0:
            raise ValueError("rel and abs must not both be 0 (use exact=True for a grid)")

    def bound(self, scale: Any) -> Any:
        """The bound ``abs + rel * |scale|`` (elementwise for an array).

        Parameters
        ----------
        scale : float, complex or array_like
            The value, or its magnitude: its modulus is taken (for a complex quantity the
            error is relative to the modulus).

        Returns
        -------
        float or numpy.ndarray
            The absolute error bound.
        """
        out = self.abs + self.rel * np.abs(np.asarray(scale)).astype(np.float64)
        return float(out) if out.ndim == 0 else out

    def as_dict(self) -> dict[str, Any]:
        """The bound as the data files' provenance states it.

        Returns
        -------
        dict
            ``rel``, ``abs``, ``basis`` and, for an exact column, ``exact``.
        """
        out: dict[str, Any] = {"rel": self.rel, "abs": self.abs, "basis": self.basis}
        if self.exact:
            out["exact"] = True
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
    tolerances : dict of str to Tolerance
        The stated error bound of its values.  CSV: by column, a complex quantity by the
        prefix of its two columns (``"open"`` for ``open_re``, ``open_im``); every column has
        one.  JSON: by pattern (:mod:`fnmatch`) over the dotted path of a number
        (``"fit.S.1.0.coefficient"``), the first match applying; ``"*"`` matches all.  A
        Markdown file's numbers are printed text, compared to their last digit.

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
    tolerances: dict[str, Tolerance] = field(default_factory=dict)

    @property
    def path(self) -> Path:
        """Absolute path of the file in the repository's ``data/``."""
        return data_path(self.name)

    @property
    def meta_path(self) -> Path | None:
        """Path of the sidecar provenance file of a CSV, ``None`` for other kinds."""
        return data_path(self.name + ".meta.json") if self.name.endswith(".csv") else None

    def column_tolerance(self, column: str) -> Tolerance:
        """The bound of CSV column ``column`` (of its complex quantity for ``_re``/``_im``).

        Parameters
        ----------
        column : str
            A column of the file, e.g. ``"open_re"``.

        Returns
        -------
        Tolerance
            The stated bound.

        Raises
        ------
        ValueError
            If the column has no stated bound.
        """
        for key in (column, column.removesuffix("_re").removesuffix("_im")):
            if key in self.tolerances:
                return self.tolerances[key]
        raise ValueError(f"column must have a stated tolerance in {self.name}, got {column!r}")

    def key_tolerance(self, path: str) -> Tolerance:
        """The bound of the JSON number at dotted ``path`` (the first matching pattern).

        Parameters
        ----------
        path : str
            Dotted path of the number, list indices included (``"controller.gain"``).

        Returns
        -------
        Tolerance
            The bound of the first pattern that matches.

        Raises
        ------
        ValueError
            If no pattern matches.
        """
        for pattern, tol in self.tolerances.items():
            if fnmatch.fnmatchcase(path, pattern):
                return tol
        raise ValueError(f"path must match a tolerance pattern of {self.name}, got {path!r}")


# --- the stated error bounds (Tolerance): one home, used by save_data and make check-outputs ---
# Each rests on a check its notebook makes, or on the round-off estimate ε·cond (ε the machine
# epsilon) where the notebook checks a different quantity; each is at least ten times the
# largest move measured between this machine's CPU and the emulated older one (make workbook
# against make workbook CPU=other; docs/cross-cpu.md has the table).
_LOG_GRID = Tolerance(rel=1e-14, exact=True, basis=(
    "the log-spaced frequency grid, where the other columns were evaluated: written in full; "
    "numpy.logspace may differ by a few units of the last place between CPUs (moved: 0)"))
_S_LIKE = Tolerance(rel=1e-10, abs=1e-14, basis=(
    "round-off: relative 1e-10 for entries of order 1 that grow to 1.6e3 in the stop bands "
    "(notebook 05a's hand computation agrees to < 1e-12 at 100 Hz; moved: 6.2e-13 relative), "
    "and absolute ε·cond of the eigenvector matrix, at most 8.3e-15 on the grid (cond <= "
    "37.4, notebook 02), for their small parts"))
_BY_CANCELLATION = Tolerance(rel=3e-5, basis=(
    "S21 and V2 are computed by cancellation: their error is the round-off floor ε·cond "
    "(cond = 1 at 1 Hz, <= 37.4 on the grid) times the entries of order 1 (S) or |V1| (V2), "
    "largest relative to themselves at 1 Hz, where notebook 05b states their margins above "
    "the floor, 1.4e5 and 7.2e4 (relative error 7e-6 and 1.4e-5); both grow with frequency "
    "faster than the floor (moved: 5.1e-6 relative at 1 Hz, 4e-8 at 8 Hz)"))
_V_LIKE = Tolerance(rel=1e-10, abs=1e-19, basis=(
    "round-off as for S: relative 1e-10, and absolute ε·cond·|V1| <= 9.1e-21 m/N on the "
    "grid for the small parts (moved: 2.1e-13 relative)"))
_LAMBDA = Tolerance(abs=4e-9, basis=(
    "notebook 02 checks max |Y^-1 T Y - diag(λ)| < 1e-9 on the whole grid; by Gershgorin "
    "every eigenvalue of T then lies within 4 × 1e-9 (a row of four entries) of the computed "
    "one (|λ| <= 1; moved: 5.9e-16)"))
_DERIVED = Tolerance(rel=1e-6, basis=(
    "results derived from the data files above (a fit, an optimum, a root): they move with "
    "their inputs' bounds and round-off; moved at most 1.7e-7 relative (the fits of S21 and "
    "V2, whose entries lie nearest their round-off floor), far below the fits' own standard "
    "errors"))

_FIT_FLOOR = Tolerance(rel=1e-4, basis=(
    "the fits of S21 and V2, whose entries lie nearest their round-off floor: fig5 states "
    "them to 3e-5 relative, and their fits' small parts (the imaginary part of the "
    "coefficient, the phase error, the residuals) moved by up to 1.8e-5 relative when fig5 "
    "was rounded to its bounds, by 1.7e-7 between CPUs"))
_FIT = Tolerance(rel=1e-8, basis=(
    "the other fits, from fig5 data accurate to 1e-10 relative: the fitted quantities moved "
    "by up to 3e-9 relative (a free exponent near 0 is a difference) when fig5 was rounded "
    "to its bounds, by 3.5e-13 between CPUs"))
_FIT_DIMENSIONLESS = Tolerance(rel=1e-8, abs=1e-10, basis=(
    "exponents, phase errors and residuals of the fits are dimensionless and some are near "
    "0 (S11's free exponent, -1e-5): absolute 1e-10 besides the fits' relative 1e-8"))
_GAIN = Tolerance(rel=1e-9, basis=(
    "the designed compensator: notebook 06's hand computation of the gain agrees with the "
    "library to 1.7e-13; the gain moved by 2.2e-11 relative when fig5 was rounded to its "
    "bounds, by 0 between CPUs; Figure 6's closed loop (relative 1e-7) needs it to better "
    "than 1e-8"))
_MODEL = {
    "fit.S.1.0.*": _FIT_FLOOR, "fit.V.1.*": _FIT_FLOOR,
    "fit.departure_above_band.S21.*": _FIT_FLOOR, "fit.departure_above_band.V2.*": _FIT_FLOOR,
    "fit.*.exponent*": _FIT_DIMENSIONLESS, "fit.*.phase_error": _FIT_DIMENSIONLESS,
    "fit.*.residual_*": _FIT_DIMENSIONLESS,
    "controller.criteria.*": _DERIVED, "controller.*": _GAIN, "*": _FIT,
}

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
            tolerances={"freq_hz": _LOG_GRID, "lambda1": _LAMBDA, "lambda2": _LAMBDA},
        ),
        DataFile(
            "fig5_scattering.csv",
            writers=("05a_scattering_figure5",),
            readers=("05b_fit_reproduction", "06_hinf_compensator", "07_closed_loop_figure6"),
            units=_FIG5_UNITS,
            description="Free-end scattering S, actuation V, sensor J and G of eqs. (33)–(36) "
                        "in the real-Jordan basis, for a unit shear force at node 0 "
                        "(Figure 5).",
            tolerances={"freq_hz": _LOG_GRID,
                        **{n: _S_LIKE for n in ("S11", "S12", "S22", "J1", "J2")},
                        **{n: _V_LIKE for n in ("V1", "G")},
                        "S21": _BY_CANCELLATION, "V2": _BY_CANCELLATION},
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
            tolerances=_MODEL,
        ),
        DataFile(
            "fig6_frf.csv",
            writers=("07_closed_loop_figure6",),
            readers=(),
            units={"freq_hz": "Hz", **_columns({"open": "m/N", "closed": "m/N"})},
            description="Free-end receptance y0/f without and with the compensator "
                        "(Figure 6).",
            tolerances={
                "freq_hz": Tolerance(rel=1e-7, exact=True, basis=(
                    "the data grid: log-spaced points, the located peaks and f_p(1 ± kε) "
                    "around the open-loop ones, written in full; a broad closed-loop maximum "
                    "is located only to about √u of its width (moved: 1.25e-8 relative)")),
                "open": Tolerance(rel=1e-3, basis=(
                    "notebook 07 checks the wave model against the global FE assembly: "
                    "relative difference < 1e-3 within 1e4·ε of an open-loop peak, where the "
                    "FE solve is singular up to ε, and < 1e-8 elsewhere; the bound is the "
                    "larger (moved: 6.5e-5 relative, on the flank of a peak whose located "
                    "frequency moved by 4e-12)")),
                "closed": Tolerance(rel=1e-7, basis=(
                    "notebook 07 checks the closed loop's wave model against the global FE "
                    "assembly: relative difference < 1e-8 everywhere; widened to 1e-7 because "
                    "a closed-loop peak, a grid point, is located only to about 1e-8 relative, "
                    "which moves the value on that row by up to 1.2e-7 relative between CPUs "
                    "(make check-outputs allows for the grid's move by the local slope; what "
                    "is left reached 0.88 of the 1e-8 bound under the emulated CPU)")),
            },
        ),
        DataFile(
            "reproduction_report.md",
            writers=("07_closed_loop_figure6",),
            readers=(),
            units={"table": "each row states its own unit"},
            description="The reproduction report: the paper's numbers against ours, with a "
                        "verdict each; the README carries it verbatim.",
            tolerances={"*": Tolerance(rel=1e-4, basis=(
                "printed text: its numbers are compared to one unit of their last printed "
                "digit; rel is the bound of the values of reproduction_report.json"))},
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
            tolerances={
                "rows.*.value": Tolerance(rel=1e-4, basis=(
                    "the report prints four significant digits; the values are derived "
                    "results, one of them a difference of two natural frequencies (0.000323 "
                    "%) that moved 2.8e-6 relative")),
                "*": _DERIVED},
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
            tolerances={"*": _DERIVED},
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
            tolerances={"*": _DERIVED},
        ),
        DataFile(
            "general_cells_waves.csv",
            writers=("12_general_cells",),
            readers=(),
            units={"freq_hz": "Hz",
                   **_columns({"lambda1": "1", "lambda2": "1", "lambda3": "1"})},
            description="The three right-going wave eigenvalues of the zigzag frame cell, by "
                        "decreasing modulus (what 'wavenb waves --cell' writes).",
            tolerances={"freq_hz": _LOG_GRID, **{f"lambda{i}": Tolerance(abs=1e-10, basis=(
                "notebook 12: the library agrees with the hand computation to 2e-15, "
                "λ·(1/λ) - 1 to 2.2e-16, eigenvector condition number 44.3, so ε·cond is "
                "1e-14; 1e-10 is the bound the CLI's test holds 'wavenb waves' to (|λ| <= 1; "
                "moved: 0)")) for i in (1, 2, 3)}},
        ),
        DataFile(
            "general_cells_frf.csv",
            writers=("12_general_cells",),
            readers=(),
            units={"freq_hz": "Hz", **_columns({"open": "m/N", "closed": "m/N"})},
            description="Receptance X0/F_X at the free face of the ten-cell zigzag frame, "
                        "without and with the diagonal fractional compensator.",
            tolerances={
                "freq_hz": _LOG_GRID,
                "open": Tolerance(rel=1e-9, abs=2e-15, basis=(
                    "notebook 12 checks the wave model against the refined global FE: "
                    "<= 1e-9 relative away from antiresonances, 3.0e-10 of the peak "
                    "(1.1e-6 m/N) everywhere (moved: 4.6e-12 relative)")),
                "closed": Tolerance(rel=1e-9, abs=3e-18, basis=(
                    "notebook 12 checks the closed loop's wave model against the global FE: "
                    "largest difference 6.4e-13 of max |H| (2.8e-9 m/N); bounded here by "
                    "1e-9 of the value plus 1e-9 of max |H| (moved: 1.9e-13 relative)")),
            },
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
        paths), ``wavenb_version``, ``lock`` (:func:`lock_hash`), ``units`` and
        ``tolerances`` (the stated error bounds, :class:`Tolerance`).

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
        "tolerances": {key: tol.as_dict() for key, tol in entry.tolerances.items()},
    }


def csv_bounds(name: str, columns: Mapping[str, Any]) -> dict[str, Any]:
    """The error bound of every value of CSV data file ``name``, column by column.

    Parameters
    ----------
    name : str
        A CSV key of :data:`DATA_FILES`.
    columns : mapping of str to array_like
        Its columns, as for :func:`save_data`.

    Returns
    -------
    dict of str to numpy.ndarray or None
        Per column, the absolute bound of each row (``abs + rel * scale``, ``scale`` the
        modulus for the two columns of a complex quantity), or ``None`` for an exact column.

    Examples
    --------
    >>> b = csv_bounds("fig6_frf.csv", {"freq_hz": [1.0], "open_re": [3.0], "open_im": [4.0],
    ...                                 "closed_re": [0.0], "closed_im": [1.0]})
    >>> b["freq_hz"], float(b["open_im"][0]), float(b["closed_re"][0])
    (None, 0.005, 1e-07)
    """
    entry = _entry(name)
    out: dict[str, Any] = {}
    for column, values in columns.items():
        tol = entry.column_tolerance(column)
        if tol.exact:
            out[column] = None
            continue
        scale = np.abs(np.asarray(values, dtype=np.float64))
        if column.endswith(_PAIR):
            stem = column[:-3]
            pair = [np.asarray(columns[stem + sfx], dtype=np.float64) for sfx in _PAIR
                    if stem + sfx in columns]
            if len(pair) == 2:
                scale = np.hypot(*pair)
        out[column] = tol.bound(scale)
    return out


def _round_json(entry: DataFile, obj: Any, path: str = "") -> Any:
    """``obj`` with every float rounded to the digits of its bound (bools and ints kept)."""
    if isinstance(obj, Mapping):
        return {k: _round_json(entry, v, f"{path}.{k}" if path else str(k))
                for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_round_json(entry, v, f"{path}.{i}" if path else str(i))
                for i, v in enumerate(obj)]
    if isinstance(obj, float | np.floating) and not isinstance(obj, bool):
        tol = entry.key_tolerance(path)
        return float(obj) if tol.exact else wio.round_within(float(obj), tol.bound(obj))
    return obj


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
        Every number is written with the digits of its stated bound
        (:attr:`DataFile.tolerances`, :func:`wavenb.io.format_within`), an exact column in
        full.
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
        text = wio.csv_text(content, bounds=csv_bounds(name, content))
        files = {entry.path: text.encode("ascii"),
                 entry.meta_path: wio.json_text(record).encode("utf-8")}
    elif name.endswith(".json"):
        if not isinstance(content, Mapping):
            raise ValueError(f"content of {name} must be a mapping, got {type(content).__name__}")
        body = _round_json(entry, {k: v for k, v in content.items() if k != "provenance"})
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

    ``make workbook`` lists these first in the sub-make of the notebooks that data files tie
    together, which holds a job slot of its own, so that the chain every later notebook waits
    for (05a, 05b, 06) begins at once and goes on without waiting for a free slot, while the
    free notebooks run in the other slot.  Each one comes after every notebook it waits for (a
    test checks it).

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
        (:func:`start_order`) and ``NB_WAITING = <stem> ...`` (the notebooks with a rule), with
        a header saying they are generated.  The Makefile sets ``NB`` to the folder of its
        notebook stamps before it includes the fragment; ``make workbook`` runs the notebooks
        in these two lists as one group and all others as another (see the Makefile).

    Examples
    --------
    >>> print(deps_makefile().splitlines()[4])
    $(NB)05b_fit_reproduction: $(NB)05a_scattering_figure5
    >>> print(deps_makefile().splitlines()[-2].split()[:3])
    ['NB_FIRST', '=', '05a_scattering_figure5']
    """
    lines = ["# Generated by 'python -m wavenb.paper.datafiles --make' from",
             "# wavenb.paper.datafiles.DATA_FILES; do not edit.  A notebook runs after the",
             "# notebooks that write the data files it reads (the Makefile sets NB to the",
             "# folder of its notebook stamps)."]
    for nb, deps in notebook_order().items():
        lines.append(f"$(NB){nb}: " + " ".join(f"$(NB){d}" for d in deps))
    lines.append("# The notebooks others wait for, most waited-for first, and those that wait.")
    lines.append("NB_FIRST = " + " ".join(start_order()))
    lines.append("NB_WAITING = " + " ".join(notebook_order()))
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
