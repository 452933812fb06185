"""Deterministic, atomic file input/output for the workbook's data files.

Every writer here goes through :func:`atomic_open` (directly, or through
:func:`atomic_write_bytes`): the content is written to a temporary file in the target's
directory, flushed and fsynced, then moved over the target with :func:`os.replace`. A failure
at any point leaves the old file (if any) untouched and removes the temporary file. A target
that is a symbolic link is written through the link (the file it points to is replaced, the
link stays); a target that exists and is neither a regular file nor a directory (a device, a
named pipe) is written in place, since atomicity has no meaning there.

CSV files follow the README's data-file conventions: one header line, comma separated, one
row per entry, floats written with ``%.17g`` (exact round trip for float64) or, given the
error bound of each value, with the digits that bound leaves (:func:`format_within`), ``\\n``
line endings, no complex values (split them with :func:`complex_columns`).
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import stat
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "atomic_open",
    "atomic_write_bytes",
    "atomic_write_text",
    "figure_directory",
    "set_figure_directory",
    "OUTPUTS_VARIABLE",
    "writes_outputs",
    "complex_columns",
    "csv_text",
    "format_within",
    "round_within",
    "read_csv",
    "read_json",
    "write_csv",
    "write_json",
    "json_text",
]

_FLOAT_FORMAT = "%.17g"


# --------------------------------------------------------------------------------------
# Atomic writes
# --------------------------------------------------------------------------------------


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str]) -> Iterator[IO[bytes]]:
    r"""Open ``path`` for writing bytes, atomically: the file appears only when the block ends.

    Parameters
    ----------
    path
        Target file. Missing parent directories are created. A symbolic link is followed:
        the file it points to is replaced and the link is kept.

    Returns
    -------
    contextlib.AbstractContextManager
        A context manager whose value is a binary file handle; write any number of pieces to
        it (memory stays bounded by what the caller holds).

    Raises
    ------
    IsADirectoryError
        If ``path`` (after following links) is a directory.
    OSError
        If the directory cannot be written, the disk fills up, etc.; an existing target is
        then left unchanged and the temporary file removed.

    Notes
    -----
    The data go to a temporary file in the target's directory, which is flushed, fsynced and
    renamed over the target with :func:`os.replace` when the ``with`` block ends without an
    exception. On any exception (``KeyboardInterrupt`` included) the temporary file is removed,
    and so are the parent folders this call created (if still empty), and the exception
    propagates. The new file keeps the permission bits of the file it
    replaces, or gets ``0o666 & ~umask``. A target that exists and is not a regular file (a
    character device such as ``/dev/null``, a named pipe) is opened and written in place.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_open(folder / "rows.csv") as handle:
    ...     _ = handle.write(b"a,b\n")
    ...     _ = handle.write(b"1,2\n")
    >>> (folder / "rows.csv").read_bytes()
    b'a,b\n1,2\n'
    """
    given = os.fspath(path)
    try:
        info = os.stat(given)  # through links: /dev/stdout into a pipe is the pipe
    except FileNotFoundError:
        info = None
    if info is not None and stat.S_ISDIR(info.st_mode):
        raise IsADirectoryError(errno.EISDIR, "is a directory", given)
    if info is not None and not stat.S_ISREG(info.st_mode):
        with open(given, "wb") as handle:  # a device or a pipe: nothing to replace
            yield handle
        return
    target = Path(os.path.realpath(os.fspath(path)))
    created = _make_parents(target.parent)
    mode = 0o666 & ~_current_umask() if info is None else info.st_mode & 0o777

    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp",
                                        dir=target.parent)
    except BaseException:
        _remove_folders(created)
        raise
    try:
        with os.fdopen(fd, "wb") as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp_name, mode)
        os.replace(tmp_name, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp_name)
        _remove_folders(created)
        raise
    _fsync_directory(target.parent)


def _holds(path: str | os.PathLike[str], data: bytes | bytearray | memoryview) -> bool:
    """Whether ``path`` (through links) is a regular file whose bytes are exactly ``data``."""
    try:
        info = os.stat(path)
    except OSError:
        return False
    if not stat.S_ISREG(info.st_mode) or info.st_size != memoryview(data).nbytes:
        return False
    with open(path, "rb") as handle:
        return handle.read() == data


def _make_parents(folder: Path) -> list[Path]:
    """Create ``folder`` and its missing parents; the ones created, innermost first."""
    missing = []
    probe = folder
    while not probe.exists() and probe != probe.parent:
        missing.append(probe)
        probe = probe.parent
    folder.mkdir(parents=True, exist_ok=True)
    return missing


def _remove_folders(created: list[Path]) -> None:
    """Remove the folders :func:`_make_parents` created (innermost first), if still empty."""
    for folder in created:
        try:
            folder.rmdir()
        except OSError:
            return  # not empty (someone else wrote there) or gone: leave it and its parents


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    r"""Write ``data`` to ``path`` atomically.

    Every writer of :mod:`wavenb.io` ends here or in :func:`atomic_open`, so a data file or
    figure is either the old one or the complete new one, never half written.

    Parameters
    ----------
    path : str or os.PathLike
        Target file. Missing parent directories are created. A symbolic link is written
        through (see :func:`atomic_open`).
    data : bytes, bytearray or memoryview
        The complete new content of the file.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    TypeError
        If ``data`` is not bytes-like (e.g. a ``str``: use :func:`atomic_write_text`).

    Notes
    -----
    The data go to a temporary file in the same directory, which is flushed, fsynced and
    then renamed over the target with :func:`os.replace`. On any error the temporary file is
    removed, the exception propagates, and an existing target is left unchanged. The new file
    keeps the permission bits of the file it replaces, or gets ``0o666 & ~umask``.

    A regular file that already holds exactly ``data`` is left as it is, modification time
    included: ``make`` compares times, so a rerun that reproduces a data file does not make
    the checks that read it look out of date (see the Makefile's ``make test``).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from wavenb import io as wio
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = wio.atomic_write_bytes(Path(tmp) / "sub" / "blob.bin", b"\x00\x01")
    ...     print(path.name, path.read_bytes(), sorted(p.name for p in path.parent.iterdir()))
    blob.bin b'\x00\x01' ['blob.bin']
    """
    if not isinstance(data, bytes | bytearray | memoryview):
        raise TypeError(f"data must be bytes, not {type(data).__name__}")
    if _holds(path, data):
        return Path(path)
    with atomic_open(path) as handle:
        handle.write(data)
    return Path(path)


def _fsync_directory(directory: Path) -> None:
    """Best-effort fsync of a directory so that a rename is durable."""
    try:
        dir_fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass
    finally:
        os.close(dir_fd)


def atomic_write_text(path: str | os.PathLike[str], text: str, encoding: str = "utf-8") -> Path:
    r"""Write ``text`` to ``path`` atomically, without newline translation.

    Parameters
    ----------
    path : str or os.PathLike
        Target file. Missing parent directories are created.
    text : str
        The complete new content; line endings are written exactly as given.
    encoding : str, optional
        Text encoding, UTF-8 by default.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    TypeError
        If ``text`` is not a ``str``.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from wavenb import io as wio
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = wio.atomic_write_text(Path(tmp) / "note.txt", "a\r\nb\n")
    ...     print(path.read_bytes())
    b'a\r\nb\n'
    """
    if not isinstance(text, str):
        raise TypeError(f"text must be str, not {type(text).__name__}")
    return atomic_write_bytes(path, text.encode(encoding))


# --------------------------------------------------------------------------------------
# CSV
# --------------------------------------------------------------------------------------


def complex_columns(name: str, z: ArrayLike) -> dict[str, np.ndarray]:
    """Split a complex column into its real and imaginary parts.

    The data files hold no complex numbers: a complex response ``H`` becomes the two columns
    ``H_re`` and ``H_im`` (e.g. ``open_re``, ``open_im`` of ``fig6_frf.csv``).

    Parameters
    ----------
    name : str
        Base column name, e.g. ``"S11"``.
    z : array_like
        Complex (or real) one-dimensional data.

    Returns
    -------
    dict
        ``{name + "_re": z.real, name + "_im": z.imag}`` as float64 arrays.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb import io as wio
    >>> cols = wio.complex_columns("open", np.array([1 + 2j, 3 - 0.5j]))
    >>> {name: values.tolist() for name, values in cols.items()}
    {'open_re': [1.0, 3.0], 'open_im': [2.0, -0.5]}
    """
    arr = np.asarray(z)
    return {
        f"{name}_re": np.real(arr).astype(np.float64),
        f"{name}_im": np.imag(arr).astype(np.float64),
    }


def _check_name(name: object) -> str:
    if not isinstance(name, str) or not name:
        raise ValueError(f"column name must be a non-empty string, got {name!r}")
    if any(ch in name for ch in ',"\r\n') or name != name.strip():
        raise ValueError(
            f"column name {name!r} must not contain commas, quotes, line breaks, "
            "or leading/trailing whitespace"
        )
    return name


def _as_float_column(name: str, values: ArrayLike) -> np.ndarray:
    arr = np.asarray(values)
    if np.iscomplexobj(arr):
        raise ValueError(
            f"column {name!r} is complex; split it with complex_columns({name!r}, z) "
            f"into {name}_re/{name}_im"
        )
    if arr.dtype.kind not in "biuf":
        raise ValueError(f"column {name!r} has non-numeric dtype {arr.dtype}")
    if arr.ndim != 1:
        raise ValueError(f"column {name!r} must be one-dimensional, got shape {arr.shape}")
    arr = arr.astype(np.float64)
    finite = np.isfinite(arr)
    if not finite.all():
        bad = int(np.flatnonzero(~finite)[0])
        raise ValueError(f"column {name!r} has a non-finite value {arr[bad]!r} at row {bad}")
    return arr


#: A printed value's rounding may use at most this fraction of its error bound (half a unit
#: of its last digit <= ROUNDING_SHARE * bound), so that rounding keeps it within the bound.
ROUNDING_SHARE = 0.1


def format_within(x: float, bound: float) -> str:
    """``x`` with the decimal digits its error bound leaves, rounded so that the rounding
    itself stays within a tenth of the bound.

    The last digit kept is the decade ``10**q`` with ``q = floor(log10(2 * ROUNDING_SHARE *
    bound))``: half a unit of it is at most ``ROUNDING_SHARE * bound``.  A value smaller than
    half that unit is written ``0``.  A bound of 0 (or not finite) keeps every digit:
    ``repr(x)``, the shortest text that gives ``x`` back.

    Parameters
    ----------
    x : float
        The value (finite).
    bound : float
        Its error bound, in its own unit (absolute), non-negative.

    Returns
    -------
    str
        The value's text, as short as ``%g`` makes it.

    Examples
    --------
    >>> from wavenb.io import format_within
    >>> format_within(2.9790682099556685e-06, 1e-8 * 2.979e-06)   # relative 1e-8
    '2.97906821e-06'
    >>> format_within(4.7878743006296379e-18, 1e-14)              # below its bound's digits
    '0'
    >>> format_within(0.1 + 0.2, 0.0)
    '0.30000000000000004'
    """
    x = float(x)
    bound = float(bound)
    if not bound > 0.0 or not np.isfinite(bound) or x == 0.0:
        return repr(x + 0.0)
    q = int(np.floor(np.log10(2.0 * ROUNDING_SHARE * bound)))
    if abs(x) < 0.5 * 10.0**q:
        return "0"
    digits = int(np.floor(np.log10(abs(x)))) - q + 1
    if digits >= 17:
        return repr(x)
    return f"{x:.{max(digits, 1)}g}"


def round_within(x: float, bound: float) -> float:
    """The float that :func:`format_within` writes for ``x``: ``x`` rounded to its bound's digits.

    Parameters
    ----------
    x : float
        The value.
    bound : float
        Its error bound (absolute), non-negative.

    Returns
    -------
    float
        The rounded value; ``abs(result - x) <= ROUNDING_SHARE * bound`` (and one unit of the
        float's last place).

    Examples
    --------
    >>> from wavenb.io import round_within
    >>> round_within(-2305.1579604712438, 1e-6 * 2305.16)
    -2305.158
    """
    return float(format_within(x, bound))


def write_csv(path: str | os.PathLike[str], columns: Mapping[str, ArrayLike]) -> Path:
    r"""Write columns of real numbers to a CSV file, deterministically and atomically.

    Parameters
    ----------
    path : str or os.PathLike
        Target file. Missing parent directories are created.
    columns : mapping of str to array_like
        Ordered mapping from column name to one-dimensional real data. All columns must
        have the same length. The mapping's order is the column order in the file.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    ValueError
        If there are no columns, a name is invalid, a column is complex, non-numeric, not
        one-dimensional, contains NaN or infinity, or the lengths differ. The message names
        the offending column. Nothing is written in that case.

    Notes
    -----
    The file is ASCII: a header ``name1,name2,...`` followed by one line per row, each value
    formatted with ``%.17g`` (so that ``float(text)`` gives back the same float64), and
    every line ends with ``\n``. The same input always gives the same bytes.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> import numpy as np
    >>> from wavenb import io as wio
    >>> f = np.array([1.0, 10.0])
    >>> h = np.array([1e-6 - 2e-7j, 0.1 / 3])
    >>> columns = {"freq_hz": f, **wio.complex_columns("open", h)}
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = wio.write_csv(Path(tmp) / "frf.csv", columns)
    ...     print(path.read_text(), end="")
    freq_hz,open_re,open_im
    1,9.9999999999999995e-07,-1.9999999999999999e-07
    10,0.033333333333333333,0

    A complex column is refused by name:

    >>> with tempfile.TemporaryDirectory() as tmp:  # doctest: +ELLIPSIS
    ...     wio.write_csv(Path(tmp) / "bad.csv", {"open": h})
    Traceback (most recent call last):
        ...
    ValueError: column 'open' is complex; split it with complex_columns('open', z) ...
    """
    return atomic_write_bytes(path, csv_text(columns).encode("ascii"))


def csv_text(columns: Mapping[str, ArrayLike], header: bool = True,
             bounds: Mapping[str, ArrayLike | None] | None = None) -> str:
    r"""The text :func:`write_csv` writes for ``columns``: the one CSV format of the workbook.

    Parameters
    ----------
    columns : mapping of str to array_like
        Ordered mapping from column name to one-dimensional, finite, real data of equal
        length, as for :func:`write_csv`.
    header : bool, optional
        Start with the header line ``name1,name2,...`` (default).  Without it the text is
        rows only, for writing a long table chunk by chunk.
    bounds : mapping of str to array_like or None, optional
        The error bound of every value of a column (absolute, one per row, or one for the
        column): the value is written with the digits its bound leaves
        (:func:`format_within`).  ``None`` for a column (such as a frequency grid, exact by
        construction) writes its values in full, as the shortest text that gives them back.
        Without ``bounds`` every value is written with ``%.17g``.

    Returns
    -------
    str
        ASCII lines, each line ending with ``\n``.

    Raises
    ------
    ValueError
        As :func:`write_csv`, naming the offending column.

    Examples
    --------
    >>> from wavenb.io import csv_text
    >>> print(csv_text({"a": [1.0, 0.5], "b": [2, 3]}), end="")
    a,b
    1,2
    0.5,3
    >>> csv_text({"a": [1.0]}, header=False)
    '1\n'
    >>> print(csv_text({"f": [1.0, 2.5], "h": [1 / 3, 2 / 3]}, bounds={"f": None, "h": 1e-4}),
    ...       end="")
    f,h
    1.0,0.33333
    2.5,0.66667
    """
    if not isinstance(columns, Mapping) or len(columns) == 0:
        raise ValueError("write_csv needs a non-empty mapping of columns")
    names = [_check_name(name) for name in columns]
    arrays = [_as_float_column(name, columns[name]) for name in names]
    n_rows = arrays[0].shape[0]
    for name, arr in zip(names, arrays, strict=True):
        if arr.shape[0] != n_rows:
            raise ValueError(
                f"column {name!r} has {arr.shape[0]} rows but column {names[0]!r} has {n_rows}"
            )

    lines = [",".join(names)] if header else []
    if bounds is None:
        fmt = _FLOAT_FORMAT.__mod__
        texts = [map(fmt, arr.tolist()) for arr in arrays]
    else:
        unknown = set(bounds) - set(names)
        if unknown:
            raise ValueError(f"bounds name columns that are not given: {sorted(unknown)}")
        texts = []
        for name, arr in zip(names, arrays, strict=True):
            bound = bounds.get(name)
            if bound is None:
                texts.append([repr(v + 0.0) for v in arr.tolist()])
                continue
            per_row = np.broadcast_to(np.asarray(bound, dtype=np.float64), arr.shape)
            if np.any(per_row < 0) or not np.all(np.isfinite(per_row)):
                raise ValueError(f"bounds of column {name!r} must be finite and non-negative")
            texts.append([format_within(v, b) for v, b in zip(arr.tolist(), per_row.tolist(),
                                                               strict=True)])
    lines.extend(",".join(row) for row in zip(*texts, strict=True))
    return "".join(line + "\n" for line in lines)


def read_csv(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read a CSV file written by :func:`write_csv` (or of the same shape).

    Parameters
    ----------
    path : str or os.PathLike
        File to read.

    Returns
    -------
    dict of str to numpy.ndarray
        Column name to float64 array, in file order.

    Raises
    ------
    ValueError
        If the file is empty, the header has duplicate or empty names, a row has the wrong
        number of fields, or a field is not a number.

    Examples
    --------
    The ``%.17g`` format makes a write–read round trip exact:

    >>> import tempfile
    >>> from pathlib import Path
    >>> import numpy as np
    >>> from wavenb import io as wio
    >>> x = np.array([0.1, 1 / 3, np.pi])
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     table = wio.read_csv(wio.write_csv(Path(tmp) / "x.csv", {"x": x, "x2": x**2}))
    >>> list(table), bool(np.array_equal(table["x"], x) and np.array_equal(table["x2"], x**2))
    (['x', 'x2'], True)
    """
    text = Path(path).read_text(encoding="utf-8")
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise ValueError(f"{path}: empty CSV file (no header line)")
    names = [name.strip() for name in lines[0].split(",")]
    if any(not name for name in names):
        raise ValueError(f"{path}: empty column name in header {lines[0]!r}")
    if len(set(names)) != len(names):
        raise ValueError(f"{path}: duplicate column names in header {lines[0]!r}")

    rows: list[list[float]] = []
    for lineno, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        fields = line.split(",")
        if len(fields) != len(names):
            raise ValueError(f"{path}:{lineno}: expected {len(names)} fields, found {len(fields)}")
        try:
            rows.append([float(field) for field in fields])
        except ValueError as exc:
            raise ValueError(f"{path}:{lineno}: {exc}") from None

    table = np.array(rows, dtype=np.float64).reshape(len(rows), len(names))
    return {name: table[:, k].copy() for k, name in enumerate(names)}


# --------------------------------------------------------------------------------------
# JSON
# --------------------------------------------------------------------------------------


def _json_default(obj: Any) -> Any:
    """Convert numpy scalars and arrays to plain Python; refuse everything else."""
    if isinstance(obj, np.ndarray | np.generic) and not np.iscomplexobj(obj):
        if obj.dtype.kind in "biuf":
            return obj.tolist()
    raise TypeError(f"Object of type {type(obj).__name__} is not JSON serializable")


def _refuse_constant(name: str) -> float:
    raise ValueError(f"non-finite JSON constant {name} is not allowed")


def write_json(path: str | os.PathLike[str], obj: Any) -> Path:
    """Write ``obj`` as JSON, atomically and deterministically.

    Parameters
    ----------
    path : str or os.PathLike
        Target file. Missing parent directories are created.
    obj : object
        JSON-serialisable data. Real numpy scalars and arrays are converted to Python
        numbers and lists. Floats are written with :func:`repr`, so they round-trip.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    TypeError
        If ``obj`` contains something that cannot be serialised (complex numbers included).
    ValueError
        If ``obj`` contains NaN or infinity.

    Notes
    -----
    Output uses ``indent=2``, ``allow_nan=False`` and ends with a newline. Nothing is written
    if serialisation fails.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> import numpy as np
    >>> from wavenb import io as wio
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = wio.write_json(Path(tmp) / "model.json",
    ...                           {"controller": {"gain": np.float64(-2.5), "exponent": 1.5}})
    ...     print(path.read_text(), end="")
    {
      "controller": {
        "gain": -2.5,
        "exponent": 1.5
      }
    }
    """
    return atomic_write_bytes(path, json_text(obj).encode("utf-8"))


def json_text(obj: Any) -> str:
    """The text :func:`write_json` writes for ``obj``.

    Parameters
    ----------
    obj : object
        JSON-serialisable data, as for :func:`write_json`.

    Returns
    -------
    str
        Indented JSON with a final newline.

    Raises
    ------
    TypeError
        If ``obj`` contains something that cannot be serialised (complex numbers included).
    ValueError
        If ``obj`` contains NaN or infinity.

    Examples
    --------
    >>> import numpy as np
    >>> from wavenb.io import json_text
    >>> print(json_text({"gain": np.float64(-2.5)}), end="")
    {
      "gain": -2.5
    }
    """
    return json.dumps(obj, indent=2, allow_nan=False, default=_json_default) + "\n"


def read_json(path: str | os.PathLike[str]) -> Any:
    """Read a JSON file (e.g. ``data/model.json``), refusing ``NaN`` and ``Infinity``.

    Parameters
    ----------
    path : str or os.PathLike
        File to read.

    Returns
    -------
    object
        The decoded data.

    Raises
    ------
    ValueError
        If the file is not valid JSON or contains ``NaN``/``Infinity``.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from wavenb import io as wio
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     data = wio.read_json(wio.write_json(Path(tmp) / "m.json", {"g": [0.1, 1 / 3]}))
    >>> data["g"] == [0.1, 1 / 3]
    True
    """
    text = Path(path).read_text(encoding="utf-8")
    return json.loads(text, parse_constant=_refuse_constant)


_FIGURE_DIRECTORY: Path | Callable[[], Path] | None = None


def set_figure_directory(directory: str | os.PathLike[str] | Callable[[], Path] | None) -> None:
    """Set where :func:`wavenb.plotting.save_figure` writes when it is given no directory.

    The library knows no repository: the caller says where figures go.  ``from wavenb
    import paper`` sets the workbook's ``figures/`` folder (:func:`wavenb.paper.figure_path`).

    Parameters
    ----------
    directory : str, os.PathLike, callable or None
        A folder, a function returning one (looked up at each save), or ``None`` to unset.

    Examples
    --------
    >>> from pathlib import Path
    >>> from wavenb import io
    >>> before = io._FIGURE_DIRECTORY
    >>> io.set_figure_directory("out/figures")
    >>> io.figure_directory() == Path("out/figures")
    True
    >>> io.set_figure_directory(before)
    """
    global _FIGURE_DIRECTORY
    if directory is None or callable(directory):
        _FIGURE_DIRECTORY = directory
    elif isinstance(directory, (str, os.PathLike)):
        _FIGURE_DIRECTORY = Path(directory)
    else:
        raise ValueError(f"directory must be a path, a function returning one or None, got "
                         f"{directory!r}")


def figure_directory() -> Path:
    """The folder set by :func:`set_figure_directory`.

    Returns
    -------
    pathlib.Path
        The folder (it need not exist yet).

    Raises
    ------
    ValueError
        If none is set: pass ``directory`` to the saving function, or set one.

    Examples
    --------
    >>> from wavenb import io, paper
    >>> io.figure_directory() == paper.figure_path("")
    True
    """
    where = _FIGURE_DIRECTORY
    if where is None:
        raise ValueError("directory: none given and no figure directory set (pass directory=, "
                         "or call wavenb.io.set_figure_directory; importing wavenb.paper sets "
                         "the workbook's figures/)")
    return Path(where() if callable(where) else where)


#: Environment variable that, set to ``check``, makes the workbook's saving functions
#: (:func:`wavenb.plotting.show_figure`, :func:`wavenb.paper.save_data`) write nothing.
#: ``make test`` sets it for nbval; ``make workbook`` sets ``write``.
OUTPUTS_VARIABLE = "WAVENB_OUTPUTS"


def writes_outputs() -> bool:
    """Whether the workbook's figures and data files are to be written in this process.

    ``make workbook`` runs the notebooks with ``WAVENB_OUTPUTS=write`` (the default when the
    variable is unset) and they rewrite ``figures/`` and ``data/``.  ``make test`` runs nbval
    with ``WAVENB_OUTPUTS=check``: the notebooks compute and print everything as always, but
    leave the stored figures and data files as they are, so that a test run has no side
    effects (on a CPU whose round-off differs, the data files would otherwise change in
    their last digits), later notebooks read the files the workbook wrote, and no figure is
    rendered again (nbval compares text, not images).

    Returns
    -------
    bool
        ``False`` when ``WAVENB_OUTPUTS`` is ``check``, ``True`` when it is unset or
        ``write``.

    Raises
    ------
    ValueError
        If ``WAVENB_OUTPUTS`` has any other value.

    Examples
    --------
    >>> import os
    >>> from wavenb import io
    >>> os.environ.get(io.OUTPUTS_VARIABLE, "write") in ("write", "check")
    True
    >>> isinstance(io.writes_outputs(), bool)
    True
    """
    mode = os.environ.get(OUTPUTS_VARIABLE, "")
    if mode not in ("", "write", "check"):
        raise ValueError(f"{OUTPUTS_VARIABLE} must be 'write', 'check' or unset, got {mode!r}")
    return mode != "check"
