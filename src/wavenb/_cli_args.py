"""The command line's shared pieces: argument types, the frequency grid, the errors, and the
output sink, used by :mod:`wavenb.cli` (the beam) and :mod:`wavenb.cli_cell` (general cells).

Their own home, so that neither command module imports the other's helpers (and
:mod:`wavenb.cli_cell` never imports :mod:`wavenb.cli`, which imports it).
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import re
import shutil
import sys
import tempfile
from collections.abc import Iterator, Sequence

import numpy as np
from numpy.typing import NDArray

from ._validation import check_int

__all__ = ["PROG", "MAX_POINTS", "SPOOL_BYTES", "CliError", "EnvironmentFailure",
           "finite_number", "positive_number", "nonnegative_number", "count",
           "frequency_grid", "frequency_chunk", "check_grid", "regular_input", "check_out",
           "open_sink", "one_line"]

PROG = "wavenb"

MAX_POINTS = 10**6
"""Largest ``--points``: the whole output is held (in a temporary file beyond
:data:`SPOOL_BYTES`) until it is known to be complete, about 60 bytes a row, so at most about
60 MB."""

SPOOL_BYTES = 8 * 2**20
"""Standard output is held in memory up to this size, beyond it in a temporary file."""

class CliError(Exception):
    """Bad input: reported as one line on standard error, exit status 2."""


class EnvironmentFailure(Exception):
    """A failure of the environment (output, memory): one line on standard error, status 1."""


def finite_number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return value


def positive_number(text: str) -> float:
    value = finite_number(text)
    if value <= 0.0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text!r}")
    return value


def nonnegative_number(text: str) -> float:
    value = finite_number(text)
    if value < 0.0:
        raise argparse.ArgumentTypeError(f"must be non-negative, got {text!r}")
    return value


def count(minimum: int, maximum: int | None = None):
    def parse(text: str) -> int:
        try:
            value = int(text, 10)
        except ValueError:
            value = _integral_float(text)
            if value is None and maximum is not None and _beyond(text, maximum):
                raise argparse.ArgumentTypeError(
                    f"must be an integer ≤ {maximum}, got {text!r}") from None
            if value is None:
                raise argparse.ArgumentTypeError(
                    f"expected an integer ≥ {minimum}, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be an integer ≥ {minimum}, got {text!r}")
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError(f"must be an integer ≤ {maximum}, got {text!r}")
        return value

    parse.__name__ = f"integer ≥ {minimum}"
    return parse


def _beyond(text: str, maximum: int) -> bool:
    """``text`` is a number above ``maximum`` (``1e22``, ``inf``): the bound is the message."""
    try:
        return float(text) > maximum
    except ValueError:
        return False


def _integral_float(text: str) -> int | None:
    """``1e7`` → ``10000000``: a number in exponent notation that is an exact integer."""
    if not re.fullmatch(r"\+?\d+(\.\d*)?[eE]\+?\d+", text.strip()):
        return None
    value = float(text)
    if not math.isfinite(value) or not value.is_integer() or value > 2.0**53:
        return None
    return int(value)


def frequency_grid(fmin: float, fmax: float, points: int) -> NDArray[np.float64]:
    """``points`` log-spaced frequencies (Hz) from ``fmin`` to ``fmax``, both ends exact.

    The same numbers as :func:`numpy.geomspace`, built by :func:`frequency_chunk`.

    Raises
    ------
    ValueError
        Unless ``0 < fmin < fmax`` are finite and ``points ≥ 2``.
    """
    check_grid(fmin, fmax, points)
    return frequency_chunk(fmin, fmax, int(points), 0, int(points))


def check_grid(fmin: float, fmax: float, points: int) -> None:
    if not (math.isfinite(fmin) and math.isfinite(fmax)):
        raise ValueError(f"fmin and fmax must be finite, got {fmin!r}, {fmax!r}")
    if fmin <= 0.0:
        raise ValueError(f"fmin must be positive, got {fmin!r}")
    if not fmax > fmin:
        raise ValueError(f"fmax must be greater than fmin, got fmin={fmin!r}, fmax={fmax!r}")
    check_int("points", points, minimum=2)  # both ends included


def frequency_chunk(fmin: float, fmax: float, points: int, start: int,
                    stop: int) -> NDArray[np.float64]:
    """Rows ``start … stop−1`` of the log-spaced grid of :func:`frequency_grid`.

    Computed as :func:`numpy.geomspace` computes them (``10**(log10 fmin + k·step)``, the ends
    set exactly), so chunks put together equal the whole grid bit for bit, and a chunk costs
    memory for its own rows only.
    """
    log_start, log_stop = np.log10(fmin), np.log10(fmax)
    step = (log_stop - log_start) / (points - 1)
    k = np.arange(start, stop, dtype=float)
    freq = np.power(10.0, k * step + log_start)
    if stop == points and stop > start:
        freq[-1] = fmax
    if start == 0 and stop > 0:
        freq[0] = fmin
    return freq


def regular_input(flag: str, path: str, command: str) -> str:
    """``path`` for ``--cell``: an existing regular file (a FIFO would block the reader)."""
    import stat

    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise CliError(f"{PROG} {command}: error: argument {flag}: {path!r} does not "
                       "exist") from None
    except OSError as exc:
        raise CliError(f"{PROG} {command}: error: argument {flag}: cannot read {path!r}: "
                       f"{_os_reason(exc)}") from None
    if not stat.S_ISREG(info.st_mode):
        raise CliError(f"{PROG} {command}: error: argument {flag}: {path!r} is not a regular "
                       "file (a named pipe, device or folder); give a .npz file")
    return path


def check_out(out: str | None, inputs: Sequence[tuple[str, str]], command: str) -> None:
    """Refuse an ``--out`` that is an input (exit 2) or a read-only file (exit 1), up front."""
    import stat

    if out is None or out == "-":
        return
    try:
        info = os.stat(out)
    except FileNotFoundError:
        return  # a new file (parent folders are made, and removed again on failure)
    except OSError as exc:
        raise EnvironmentFailure(f"{PROG} {command}: error: cannot write --out {out!r}: "
                                 f"{_os_reason(exc)}") from None
    for flag, path in inputs:
        with contextlib.suppress(OSError):
            if os.path.samefile(out, path):
                raise CliError(f"{PROG} {command}: error: argument --out: {out!r} is the {flag} "
                               "input "
                               "file; write the output elsewhere")
    mode = stat.S_IMODE(info.st_mode)
    if stat.S_ISREG(info.st_mode) and (not mode & 0o222 or not os.access(out, os.W_OK)):
        # no write bit at all counts even for root, who may write anything: the file is meant
        # to stay as it is, and the atomic rename would replace it silently
        raise EnvironmentFailure(f"{PROG} {command}: error: cannot write --out {out!r}: the "
                                 f"file is read-only (mode {mode:04o}); remove it or make it "
                                 "writable first")


def _is_stream(out: str) -> bool:
    """An existing target that is neither a regular file nor a folder: a pipe, a device."""
    import stat

    try:
        mode = os.stat(out).st_mode
    except OSError:
        return False
    return not (stat.S_ISREG(mode) or stat.S_ISDIR(mode))


@contextlib.contextmanager
def open_sink(out: str | None, command: str = "frf") -> Iterator:
    """A binary handle for the CSV: an atomic file, or a spool copied out at the end.

    A regular ``--out`` file is written atomically.  Standard output and a non-regular
    ``--out`` (a named pipe, ``/dev/stdout``, a device) get nothing until the whole result is
    known: it is spooled meanwhile, and the target is opened only then (so bad input or a
    failed computation never blocks on a pipe or sends it part of the rows).  A failure raises
    :class:`EnvironmentFailure`, one line naming ``wavenb <command>``.
    """
    from .io import atomic_open

    named = out is not None and out != "-"
    if named and not _is_stream(out):
        try:
            with atomic_open(out) as handle:
                yield handle
        except OSError as exc:
            raise EnvironmentFailure(
                f"{PROG} {command}: error: cannot write --out {out!r}: "
                f"{_os_reason(exc)}") from None
        return
    target = None if named else _stdout_target(command)
    where = f"--out {out!r}" if named else "standard output"
    try:
        with tempfile.SpooledTemporaryFile(max_size=SPOOL_BYTES, mode="w+b") as spool:
            yield spool
            spool.seek(0)
            if named:
                with open(out, "wb") as stream:
                    shutil.copyfileobj(spool, stream, 2**20)
                return
            if target is sys.stdout:  # a text stream (no buffer): decode
                for block in iter(lambda: spool.read(2**20), b""):
                    target.write(block.decode("ascii"))
            else:
                shutil.copyfileobj(spool, target, 2**20)
            target.flush()
    except BrokenPipeError:
        if not named:
            with contextlib.suppress(OSError, ValueError):
                devnull = os.open(os.devnull, os.O_WRONLY)
                os.dup2(devnull, sys.stdout.fileno())
        raise EnvironmentFailure(f"{PROG} {command}: error: {where} was closed by the "
                                 "reader (broken pipe)") from None
    except OSError as exc:
        raise EnvironmentFailure(f"{PROG} {command}: error: cannot write to {where}: "
                                 f"{_os_reason(exc)}") from None


def _stdout_target(command: str):
    """Standard output's binary buffer (or the text stream itself), checked to be open."""
    stdout = sys.stdout
    try:
        target = stdout.buffer if hasattr(stdout, "buffer") else None
        if stdout is None or stdout.closed:
            raise ValueError
        if target is None:
            target = stdout
        else:
            stdout.flush()
        if hasattr(target, "fileno"):
            with contextlib.suppress(OSError, ValueError, AttributeError):
                os.fstat(target.fileno())  # a closed descriptor 1 fails here
    except (AttributeError, ValueError, OSError):
        raise EnvironmentFailure(f"{PROG} {command}: error: cannot write to standard output: it "
                                 "is closed") from None
    return target


def _os_reason(exc: OSError) -> str:
    return exc.strerror or one_line(exc)


def one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__
