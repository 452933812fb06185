"""Command line: ``python -m wavenb frf`` (console script ``wavenb frf``).

Prints or writes the free-end receptance ``y_0/f`` (m/N) of the N-span beam of
the README (free at node 0, elastic supports at nodes ``1 … N−1``, clamped at node ``N``),
open loop or in closed loop with ``u = g s^{3/2} y_0 + f`` (Figure 6), on a log-spaced grid
that includes both ends.  The response comes from the wave model
(:meth:`wavenb.structures.MultiSpanBeam.receptance`), batched over frequency in chunks.

Output: CSV with the header ``freq_hz,receptance_re,receptance_im`` and one row per
frequency in ascending order, every number written with ``%.17g`` (the format of
:func:`wavenb.io.write_csv`).  The rows are computed and written a chunk of ``CHUNK``
frequencies at a time, so memory does not grow with ``--points``.  ``--out PATH`` writes
atomically (:func:`wavenb.io.atomic_open`: a temporary file renamed over the target at the end;
a symbolic link is written through); standard output (no ``--out``, or ``--out -``) gets the
text only once the whole response is known, spooled meanwhile in a temporary file.

Failures end with one line on standard error, no traceback, and no output:

* exit status 2 for bad input (a malformed or non-finite number, a rule of the model broken,
  parameters the model cannot evaluate, an unstable loop with ``--require-stable``); the
  message names the flag;
* exit status 1 for the environment (an unwritable or full output, a closed standard output,
  no memory, an interrupt).

With ``--gain`` the stability of the closed loop is decided before anything is computed, with
the exact fractional-root test of :func:`wavenb.analysis.fractional_roots` (Matignon) on the
FE model of the same beam (with ``--cell``, of the chain of cells), and an unstable loop is
reported on standard error with the word "unstable" (an error with ``--require-stable``).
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
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from . import __version__
from ._validation import check_int

__all__ = ["main", "build_parser", "frequency_grid", "frequency_chunk", "iter_frf",
           "compute_frf", "format_csv", "closed_loop_stability", "StabilityVerdict"]

PROG = "wavenb"
CHUNK = 1024
"""Frequencies per batch: memory stays ``O(CHUNK)`` whatever ``--points`` is."""

COLUMNS = ("freq_hz", "receptance_re", "receptance_im")

STABILITY_MAX_SPANS = 20
"""Largest ``--spans`` for the exact fractional-root test (its cost grows as ``N³``: about
5 ms at 10 spans, 0.5 s at 20, 1.3 s at 30 on the workbook's machine)."""

SPOOL_BYTES = 8 * 2**20
"""Standard output is held in memory up to this size, beyond it in a temporary file."""

FLAGS = {"EI": "--EI", "rhoA": "--rhoA", "length": "--span-length", "eps": "--eps",
         "k1": "--k1", "k2": "--k2"}
"""Library parameter name → command-line flag, for messages."""


class CliError(Exception):
    """Bad input: reported as one line on standard error, exit status 2."""


class EnvironmentFailure(Exception):
    """A failure of the environment (output, memory): one line on standard error, status 1."""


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
            value = _integral_float(text)
            if value is None:
                raise argparse.ArgumentTypeError(
                    f"expected an integer ≥ {minimum}, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be an integer ≥ {minimum}, got {text!r}")
        return value

    parse.__name__ = f"integer ≥ {minimum}"
    return parse


def _integral_float(text: str) -> int | None:
    """``1e7`` → ``10000000``: a number in exponent notation that is an exact integer."""
    if not re.fullmatch(r"\+?\d+(\.\d*)?[eE]\+?\d+", text.strip()):
        return None
    value = float(text)
    if not math.isfinite(value) or not value.is_integer() or value > 2.0**53:
        return None
    return int(value)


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
                          "N s^1.5/m, any sign (e.g. --gain -2300); omitted: open loop. "
                          "Its stability is decided first (exact fractional roots of the FE "
                          f"model, up to {STABILITY_MAX_SPANS} spans; g < 0 is stable by "
                          "passivity at any size) and an unstable loop is reported on stderr")
    frf.add_argument("--require-stable", dest="require_stable", action="store_true",
                     help="make an unstable (or undecided) closed loop an error: exit status "
                          "2, nothing written")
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
                     help="write the CSV to PATH (atomically; parent folders are created; a "
                          "symbolic link is written through) instead of standard output; "
                          "'-' means standard output")
    from .cli_cell import add_cell_arguments  # general cells: `waves`, `frf --cell`

    add_cell_arguments(sub, frf)
    return parser


# --------------------------------------------------------------------------------------
# Computation and output
# --------------------------------------------------------------------------------------


def frequency_grid(fmin: float, fmax: float, points: int) -> NDArray[np.float64]:
    """``points`` log-spaced frequencies (Hz) from ``fmin`` to ``fmax``, both ends exact.

    The same numbers as :func:`numpy.geomspace`, built by :func:`frequency_chunk`.

    Raises
    ------
    ValueError
        Unless ``0 < fmin < fmax`` are finite and ``points ≥ 2``.
    """
    _check_grid(fmin, fmax, points)
    return frequency_chunk(fmin, fmax, int(points), 0, int(points))


def _check_grid(fmin: float, fmax: float, points: int) -> None:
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


def _parameters(args: argparse.Namespace):
    """Beam and support from the flags; a library refusal is re-worded with the flag."""
    from .model.parameters import BeamParameters, SupportParameters

    try:
        beam = BeamParameters(EI=args.EI, rhoA=args.rhoA, length=args.span_length,
                              eps=args.eps)
        support = SupportParameters(k1=args.k1, k2=args.k2)
    except ValueError as exc:
        text = _one_line(exc)
        named = [flag for name, flag in FLAGS.items() if re.match(rf"{name}\b", text)]
        flag = named[0] if named else "--EI, --rhoA, --eps"
        raise CliError(f"{PROG} frf: error: argument {flag}: {text}") from None
    return beam, support


def _context(args: argparse.Namespace) -> str:
    """The flags that define the model, for messages about computations that failed."""
    return (f"--spans {args.spans} --EI {args.EI:.6g} --rhoA {args.rhoA:.6g} "
            f"--span-length {args.span_length:.6g} --eps {args.eps:.6g} --k1 {args.k1:.6g} "
            f"--k2 {args.k2:.6g}" + ("" if args.gain is None else f" --gain {args.gain:.6g}"))


def _computation_error(args, exc: BaseException, freq: NDArray) -> CliError:
    """A library failure inside a chunk, as one line that names the flags and frequencies."""
    text = _one_line(exc)
    index = re.search(r"\(first index (\d+)\)", text)
    if index is not None and int(index.group(1)) < freq.size:
        text = text.replace(index.group(0), f"(first at f = {freq[int(index.group(1))]:.6g} Hz)")
    where = (f"f = {freq[0]:.6g} Hz" if freq.size == 1
             else f"f = {freq[0]:.6g} … {freq[-1]:.6g} Hz")
    return CliError(f"{PROG} frf: error: the model cannot be evaluated at {where} "
                    f"(--fmin/--fmax) with {_context(args)}: {text}")


def iter_frf(args: argparse.Namespace, progress: bool = False
             ) -> Iterator[tuple[NDArray[np.float64], NDArray[np.complex128]]]:
    """Frequencies (Hz) and receptance ``y_0/f`` (m/N), ``CHUNK`` rows at a time.

    Parameters
    ----------
    args
        Parsed ``frf`` arguments (:func:`build_parser`).
    progress
        Show a progress line on a terminal.

    Yields
    ------
    (ndarray, ndarray)
        One chunk of frequencies and the receptance there, ascending.

    Raises
    ------
    CliError
        Bad parameters (naming the flag), a library failure, or a receptance that is not
        finite (naming the flags that define the model and the frequency).
    """
    if getattr(args, "cell", None) is not None:  # a chain of general cells: one batch
        from .cli_cell import compute_cell_frf

        yield compute_cell_frf(args)
        return
    from .control.compensators import fractional_compensator
    from .paper.example import COMPENSATOR_EXPONENT
    from .structures.chain import MultiSpanBeam

    try:
        _check_grid(args.fmin, args.fmax, args.points)
    except ValueError as exc:
        raise CliError(f"{PROG} frf: error: {_one_line(exc)}") from None
    beam, support = _parameters(args)
    structure = MultiSpanBeam(args.spans, beam, support)
    compensator = (None if args.gain is None
                   else fractional_compensator(args.gain, COMPENSATOR_EXPONENT))
    bar = _Progress(args.points, enabled=progress)
    for start in range(0, args.points, CHUNK):
        stop = min(start + CHUNK, args.points)
        freq = frequency_chunk(args.fmin, args.fmax, args.points, start, stop)
        try:
            h = structure.receptance(2.0 * np.pi * freq, compensator)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            raise _computation_error(args, exc, freq) from None
        finite = np.isfinite(h)
        if not np.all(finite):  # the non-finite guard: never write inf or nan
            bad = freq[~finite]
            raise CliError(f"{PROG} frf: error: the receptance is not finite at f = "
                           f"{bad[0]:.6g} Hz (--fmin/--fmax) with {_context(args)}: the "
                           "model overflows there")
        bar.update(stop)
        yield freq, h
    bar.close()


def compute_frf(args: argparse.Namespace, progress: bool = False) -> tuple[NDArray, NDArray]:
    """Frequencies (Hz) and receptance ``y_0/f`` (m/N) for parsed ``frf`` arguments, in memory.

    :func:`iter_frf` put together; the command line itself streams instead.
    """
    chunks = list(iter_frf(args, progress))
    return (np.concatenate([f for f, _ in chunks]), np.concatenate([h for _, h in chunks]))


@dataclass(frozen=True)
class StabilityVerdict:
    """Outcome of :func:`closed_loop_stability`.

    Attributes
    ----------
    stable : bool or None
        ``True`` stable, ``False`` unstable, ``None`` not decided.
    unstable_roots : int or None
        Closed-loop roots in the closed right half plane (exact test only).
    method : str
        How it was decided, for the message.
    """

    stable: bool | None
    unstable_roots: int | None
    method: str


def closed_loop_stability(args: argparse.Namespace) -> StabilityVerdict:
    """Decide the stability of ``u = g s^{3/2} y_0 + f`` on the beam of the flags.

    * ``g ≤ 0``: stable whatever the size, by the passivity bound of
      :mod:`wavenb.analysis.stability` (a passive structure, ``|arg Z_c| ≤ π/4``,
      ``|arg L| ≤ 3π/4``).
    * ``g > 0``, up to :data:`STABILITY_MAX_SPANS` spans: the exact fractional roots of
      :func:`wavenb.analysis.fractional_roots` (Matignon) of the FE model of the same beam, the
      hysteretic damping replaced by Rayleigh damping matched to ``ε/2`` at ``--fmin`` and
      ``--fmax`` (zero for ``ε = 0``);
    * ``g > 0`` on a chain of general cells (``--cell``): the same exact test on the chain's
      global FE, :func:`wavenb.cli_cell.cell_closed_loop_stability`;
    * ``g > 0`` on more spans (or DOFs): not decided.

    Parameters
    ----------
    args
        Parsed ``frf`` arguments with ``args.gain`` set.

    Returns
    -------
    StabilityVerdict
        The verdict and how it was reached.
    """
    gain = float(args.gain)
    if gain <= 0.0:
        return StabilityVerdict(True, None, "passivity bound for g ≤ 0")
    if getattr(args, "cell", None) is not None:
        from .cli_cell import cell_closed_loop_stability

        return StabilityVerdict(*cell_closed_loop_stability(args))
    if args.spans > STABILITY_MAX_SPANS:
        return StabilityVerdict(None, None, f"the exact root test is limited to "
                                            f"{STABILITY_MAX_SPANS} spans")
    from .analysis.beam_model import viscous_damping
    from .analysis.stability import fractional_roots
    from .paper.example import COMPENSATOR_EXPONENT
    from .structures.chain import MultiSpanBeam
    from .structures.fe import fe_matrices

    beam, support = _parameters(args)
    try:
        fe = fe_matrices(MultiSpanBeam(args.spans, beam, support))
        band = (2.0 * np.pi * args.fmin, 2.0 * np.pi * args.fmax)
        damping = (viscous_damping(fe, band, kind="rayleigh") if fe.eps > 0
                   else np.zeros_like(fe.mass))
        roots = fractional_roots(fe, damping, gain, COMPENSATOR_EXPONENT)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
        raise CliError(f"{PROG} frf: error: the stability of the closed loop cannot be "
                       f"decided with {_context(args)}: {_one_line(exc)}") from None
    return StabilityVerdict(roots.unstable == 0, roots.unstable,
                            "exact fractional roots of the FE model, Matignon")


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
    return ",".join(COLUMNS) + "\n" + _rows(freq, h)


def _rows(freq: NDArray, h: NDArray) -> str:
    from .io import complex_columns, csv_text

    return csv_text({"freq_hz": freq, **complex_columns("receptance", h)}, header=False)


@contextlib.contextmanager
def _sink(out: str | None, command: str = "frf") -> Iterator:
    """A binary handle for the CSV: an atomic file, or a spool copied to stdout at the end.

    A failure raises :class:`EnvironmentFailure`, one line naming ``wavenb <command>``.
    """
    from .io import atomic_open

    if out is not None and out != "-":
        try:
            with atomic_open(out) as handle:
                yield handle
        except OSError as exc:
            raise EnvironmentFailure(
                f"{PROG} {command}: error: cannot write --out {out!r}: "
                f"{_os_reason(exc)}") from None
        return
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
    try:
        with tempfile.SpooledTemporaryFile(max_size=SPOOL_BYTES, mode="w+b") as spool:
            yield spool
            spool.seek(0)
            if target is stdout:  # a text stream (no buffer): decode
                for block in iter(lambda: spool.read(2**20), b""):
                    target.write(block.decode("ascii"))
            else:
                shutil.copyfileobj(spool, target, 2**20)
            target.flush()
    except BrokenPipeError:
        with contextlib.suppress(OSError, ValueError):
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        raise EnvironmentFailure(f"{PROG} {command}: error: standard output was closed by the "
                                 "reader (broken pipe)") from None
    except OSError as exc:
        raise EnvironmentFailure(f"{PROG} {command}: error: cannot write to standard output: "
                                 f"{_os_reason(exc)}") from None


def _os_reason(exc: OSError) -> str:
    return exc.strerror or _one_line(exc)


def _frf(args: argparse.Namespace) -> int:
    notes: list[str] = []
    if args.gain is not None:
        verdict = closed_loop_stability(args)
        if verdict.stable is False:
            text = (f"the closed loop with --gain {args.gain:.6g} is unstable: "
                    f"{verdict.unstable_roots} closed-loop roots in the right half plane "
                    f"({verdict.method}); the receptance is not a steady-state response")
            if args.require_stable:
                raise CliError(f"{PROG} frf: error: --require-stable: {text}")
            notes.append(f"{PROG} frf: warning: {text}")
        elif verdict.stable is None:
            text = (f"the stability of the closed loop with --gain {args.gain:.6g} is not "
                    f"decided ({verdict.method})")
            if args.require_stable:
                raise CliError(f"{PROG} frf: error: --require-stable: {text}")
            notes.append(f"{PROG} frf: warning: {text}")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with _sink(args.out) as sink:
            sink.write((",".join(COLUMNS) + "\n").encode("ascii"))
            for freq, h in iter_frf(args, progress=True):
                sink.write(_rows(freq, h).encode("ascii"))
    for w in caught:  # one line each (e.g. ill-conditioned wave splits, naming frequencies)
        line = f"{PROG} frf: warning: {str(w.message).splitlines()[0]}"
        if line not in notes:
            notes.append(line)
    for line in notes:
        _say(line)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status.

    Parameters
    ----------
    argv
        Arguments without the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        0 on success; 2 for bad input; 1 for a failure of the environment (output, memory,
        interrupt). A failure prints exactly one line on standard error and writes no output.
    """
    try:
        parser = build_parser()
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
        return _fail(str(exc), 2)
    except EnvironmentFailure as exc:
        return _fail(str(exc), 1)
    except MemoryError as exc:
        detail = _one_line(exc) if str(exc) else ""
        return _fail(f"{PROG}: error: out of memory" + (f": {detail}" if detail else ""), 1)
    except KeyboardInterrupt:
        return _fail(f"{PROG}: error: interrupted", 1)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
        return _fail(f"{PROG} frf: error: {_one_line(exc)}", 2)


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def _say(line: str) -> None:
    """One line on standard error, or nothing if standard error is closed."""
    with contextlib.suppress(AttributeError, OSError, ValueError):
        sys.stderr.write(" ".join(line.split()) + "\n")
        sys.stderr.flush()


def _fail(message: str, status: int) -> int:
    _say(message)
    return status
