"""Command line: ``python -m wavenb frf`` (console script ``wavenb frf``).

Prints or writes the free-end receptance ``y_0/f`` (m/N) of the N-span beam of
the README (free at node 0, elastic supports at nodes ``1 … N−1``, clamped at node ``N``),
open loop or in closed loop with ``u = g s^{3/2} y_0 + f`` (Figure 6), on a log-spaced grid
that includes both ends.  The response comes from the wave model
(:meth:`wavenb.structures.MultiSpanBeam.receptance`), batched over frequency in chunks.

Output: CSV with the header ``freq_hz,receptance_re,receptance_im`` and one row per
frequency in ascending order, every number written with ``%.17g`` (the format of
:func:`wavenb.io.write_csv`).  With ``--out`` the file is written atomically and only after
the whole response has been computed.

Bad input (a malformed or non-finite number, a rule of the model broken) ends with a single
line on standard error and exit status 2; no output file is written and an existing one is
left untouched.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
import warnings
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from . import __version__

__all__ = ["main", "build_parser", "frequency_grid", "compute_frf", "format_csv"]

PROG = "wavenb"
CHUNK = 1024
"""Frequencies per batch: memory stays ``O(CHUNK)`` whatever ``--points`` is."""

COLUMNS = ("freq_hz", "receptance_re", "receptance_im")


class CliError(Exception):
    """Bad input: reported as one line on standard error, exit status 2."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr and exit status 2."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        # Let values such as ``--gain -2.3e3`` through as numbers, not as options (the
        # stock pattern only knows ``-12`` and ``-1.5``).
        if hasattr(self, "_negative_number_matcher"):
            self._negative_number_matcher = re.compile(
                r"^-(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")

    def error(self, message: str) -> None:  # noqa: D102 (argparse API)
        raise CliError(f"{self.prog}: error: {message}")


# --------------------------------------------------------------------------------------
# Argument types (each names the rule; argparse adds the flag)
# --------------------------------------------------------------------------------------


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return value


def _positive(text: str) -> float:
    value = _finite(text)
    if value <= 0.0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text!r}")
    return value


def _nonnegative(text: str) -> float:
    value = _finite(text)
    if value < 0.0:
        raise argparse.ArgumentTypeError(f"must be non-negative, got {text!r}")
    return value


def _count(minimum: int):
    def parse(text: str) -> int:
        try:
            value = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected an integer ≥ {minimum}, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be an integer ≥ {minimum}, got {text!r}")
        return value

    parse.__name__ = f"integer ≥ {minimum}"
    return parse


# --------------------------------------------------------------------------------------
# Parser
# --------------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The ``wavenb`` argument parser (sub-command ``frf``)."""
    from .paper.example import BEAM as PAPER_BEAM
    from .paper.example import SUPPORT as PAPER_SUPPORT

    parser = _Parser(
        prog=PROG, allow_abbrev=False,
        description="Wave-based models of flexible structures (wavenb workbook).")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    frf = sub.add_parser(
        "frf", allow_abbrev=False,
        help="free-end receptance y_0/f of the N-span beam (CSV)",
        description=(
            "Free-end receptance y_0/f (m/N) of an N-span Euler-Bernoulli beam: node 0 free "
            "(force actuator, disturbance force and displacement sensor), elastic supports "
            "k1, k2 at nodes 1..N-1, node N clamped; every span one Hermite element. "
            "Computed with the wave model (reflections combined from the clamped end), "
            "open loop, or closed loop u = g s^(3/2) y_0 + f with --gain. Output: CSV "
            "'freq_hz,receptance_re,receptance_im', one row per frequency, ascending, "
            "%.17g. Bad input: one line on stderr, exit status 2, no output file."),
    )
    frf.add_argument("--spans", type=_count(1), default=10, metavar="N",
                     help="number of spans N ≥ 1 (default: %(default)s)")
    frf.add_argument("--fmin", type=_positive, default=1.0, metavar="HZ",
                     help="lowest frequency in Hz, > 0 (default: %(default)g)")
    frf.add_argument("--fmax", type=_positive, default=1.0e4, metavar="HZ",
                     help="highest frequency in Hz, > fmin (default: %(default)g)")
    frf.add_argument("--points", type=_count(2), default=2000, metavar="COUNT",
                     help="number of log-spaced frequencies, both ends included, ≥ 2 "
                          "(default: %(default)s)")
    frf.add_argument("--gain", type=_finite, default=None, metavar="G",
                     help="closed loop with the compensator u = G s^(3/2) y_0 + f, G in "
                          "N s^1.5/m, any sign (e.g. --gain -2300); omitted: open loop")
    frf.add_argument("--k1", type=_nonnegative, default=PAPER_SUPPORT.k1, metavar="N/M",
                     help="deflection spring of every support in N/m, ≥ 0 "
                          "(default: %(default)g)")
    frf.add_argument("--k2", type=_nonnegative, default=PAPER_SUPPORT.k2, metavar="NM/RAD",
                     help="rotational spring of every support in N m/rad, ≥ 0 "
                          "(default: %(default)g)")
    frf.add_argument("--EI", type=_positive, default=PAPER_BEAM.EI, metavar="NM2",
                     help="bending rigidity in N m², > 0 (default: %(default)g)")
    frf.add_argument("--rhoA", type=_positive, default=PAPER_BEAM.rhoA, metavar="KG/M",
                     help="mass per unit length in kg/m, > 0 (default: %(default)g)")
    frf.add_argument("--eps", type=_nonnegative, default=PAPER_BEAM.eps, metavar="ETA",
                     help="hysteretic loss factor (stiffness times 1 + j eps), "
                          "dimensionless, ≥ 0 (default: %(default)g)")
    frf.add_argument("--span-length", dest="span_length", type=_positive,
                     default=PAPER_BEAM.length, metavar="M",
                     help="length of one span in m, > 0 (default: %(default)g)")
    frf.add_argument("--out", default=None, metavar="PATH",
                     help="write the CSV to PATH (atomically; parent folders are created) "
                          "instead of standard output")
    from .cli_cell import add_cell_arguments  # general cells: `waves`, `frf --cell`

    add_cell_arguments(sub, frf)
    return parser


# --------------------------------------------------------------------------------------
# Computation and output
# --------------------------------------------------------------------------------------


def frequency_grid(fmin: float, fmax: float, points: int) -> NDArray[np.float64]:
    """``points`` log-spaced frequencies (Hz) from ``fmin`` to ``fmax``, both ends exact.

    Raises
    ------
    ValueError
        Unless ``0 < fmin < fmax`` are finite and ``points ≥ 2``.
    """
    if not (math.isfinite(fmin) and math.isfinite(fmax)):
        raise ValueError(f"fmin and fmax must be finite, got {fmin!r}, {fmax!r}")
    if fmin <= 0.0:
        raise ValueError(f"fmin must be positive, got {fmin!r}")
    if not fmax > fmin:
        raise ValueError(f"fmax must be greater than fmin, got fmin={fmin!r}, fmax={fmax!r}")
    if isinstance(points, bool) or int(points) != points or points < 2:
        raise ValueError(f"points must be an integer ≥ 2 (both ends included), got {points!r}")
    freq = np.geomspace(fmin, fmax, int(points))
    freq[0], freq[-1] = fmin, fmax
    return freq


def compute_frf(args: argparse.Namespace, progress: bool = True) -> tuple[NDArray, NDArray]:
    """Frequencies (Hz) and receptance ``y_0/f`` (m/N) for parsed ``frf`` arguments.

    Library ``ValueError``\\ s propagate (the caller turns them into one-line messages).
    """
    if getattr(args, "cell", None) is not None:
        from .cli_cell import compute_cell_frf

        return compute_cell_frf(args)
    from .control.compensators import fractional_compensator
    from .model.parameters import BeamParameters, SupportParameters
    from .structures.chain import MultiSpanBeam

    freq = frequency_grid(args.fmin, args.fmax, args.points)
    beam = BeamParameters(EI=args.EI, rhoA=args.rhoA, length=args.span_length, eps=args.eps)
    structure = MultiSpanBeam(args.spans, beam, SupportParameters(k1=args.k1, k2=args.k2))
    compensator = None if args.gain is None else fractional_compensator(args.gain, 1.5)
    omega = 2.0 * np.pi * freq
    h = np.empty(freq.shape, dtype=complex)
    bar = _Progress(freq.size, enabled=progress)
    for start in range(0, freq.size, CHUNK):
        stop = min(start + CHUNK, freq.size)
        h[start:stop] = structure.receptance(omega[start:stop], compensator)
        bar.update(stop)
    bar.close()
    if not np.all(np.isfinite(h)):
        bad = freq[~np.isfinite(h)]
        raise ValueError(f"the receptance is not finite at f = {bad[0]:.6g} Hz "
                         f"({bad.size} frequencies)")
    return freq, h


class _Progress:
    """A one-line progress indicator on standard error, on a terminal only and after 2 s.

    Logs and pipes get nothing (no carriage returns); the line is erased when done.
    """

    def __init__(self, total: int, enabled: bool = True, delay: float = 2.0) -> None:
        import time

        self._time = time.monotonic
        self.total, self.start, self.delay = total, self._time(), delay
        self.enabled = enabled and sys.stderr.isatty()
        self.shown = False

    def update(self, done: int) -> None:
        if self.enabled and self._time() - self.start >= self.delay:
            sys.stderr.write(f"\r{PROG} frf: {100 * done // self.total:3d} %")
            sys.stderr.flush()
            self.shown = True

    def close(self) -> None:
        if self.shown:
            sys.stderr.write("\r" + " " * 20 + "\r")
            sys.stderr.flush()


def format_csv(freq: NDArray, h: NDArray) -> str:
    """The CSV text exactly as :func:`wavenb.io.write_csv` writes it (``%.17g``, ``\\n``)."""
    fmt = "%.17g".__mod__
    rows = zip(freq.tolist(), h.real.tolist(), h.imag.tolist(), strict=True)
    return "\n".join([",".join(COLUMNS), *(",".join(map(fmt, row)) for row in rows)]) + "\n"


def _frf(args: argparse.Namespace) -> int:
    from .io import write_csv

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        freq, h = compute_frf(args)
    seen = set()
    for w in caught:  # one line each (e.g. ill-conditioned wave splits, naming frequencies)
        line = f"{PROG} frf: warning: {str(w.message).splitlines()[0]}"
        if line not in seen:
            seen.add(line)
            print(line, file=sys.stderr)
    if args.out is None:
        sys.stdout.write(format_csv(freq, h))
        sys.stdout.flush()
    else:
        write_csv(args.out, {"freq_hz": freq, "receptance_re": h.real,
                             "receptance_im": h.imag})
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0, or 2 for bad input).

    Parameters
    ----------
    argv
        Arguments without the program name (default: ``sys.argv[1:]``).
    """
    parser = build_parser()
    try:
        try:
            args = parser.parse_args(argv)
        except SystemExit as stop:  # --help, --version
            return int(stop.code or 0)
        if args.command == "frf":
            return _frf(args)
        if args.command == "waves":
            from .cli_cell import run_waves

            return run_waves(args)
        raise CliError(f"{PROG}: error: unknown command {args.command!r}")  # pragma: no cover
    except CliError as exc:
        return _fail(str(exc))
    except ValueError as exc:
        return _fail(f"{PROG} frf: error: {_one_line(exc)}")
    except BrokenPipeError:  # pragma: no cover - output piped into e.g. `head`
        # Point stdout at devnull so that the interpreter's final flush does not fail again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except OSError as exc:
        return _fail(f"{PROG} frf: error: cannot write {args.out!r}: {_one_line(exc)}")


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def _fail(message: str) -> int:
    print(" ".join(message.split()), file=sys.stderr)
    return 2
