"""Command line: ``python -m wavenb frf`` (console script ``wavenb frf``).

Prints or writes the free-end receptance ``y_0/f`` (m/N) of the N-span beam of
the README (free at node 0, elastic supports at nodes ``1 … N−1``, clamped at node ``N``),
open loop or in closed loop with ``u = g s^{3/2} y_0 + f`` (Figure 6), on a log-spaced grid
that includes both ends.  The response comes from the wave model
(:meth:`wavenb.structures.MultiSpanBeam.receptance`), batched over frequency in chunks, and is
recomputed where its condition asks for it (resonances of extreme configurations, and the
dissipative part ``Im(y/f)`` of a lightly damped beam) from the banded global FE of the same
beam, refined in double-double (:func:`wavenb.structures.refine.refined_receptance`), so every
row is within ``1e-8`` of the exact solve of the FE data, each of its parts too; a row that is
not (or that sits at a pole of an undamped beam) is named in a warning on standard error with
its estimated error.

Output: CSV with the header ``freq_hz,receptance_re,receptance_im`` and one row per
frequency in ascending order, every number written with ``%.17g`` (the format of
:func:`wavenb.io.write_csv`).  The rows are computed and written a chunk of ``CHUNK``
frequencies at a time, so memory does not grow with ``--points``.  ``--out PATH`` writes
atomically (:func:`wavenb.io.atomic_open`: a temporary file renamed over the target at the end;
a symbolic link is written through; on failure the parent folders it created are removed);
standard output (no ``--out``, or ``--out -``) and a non-regular ``--out`` (a named pipe,
``/dev/stdout``, a device) get the text only once the whole response is known, spooled
meanwhile in a temporary file.  Every argument that can be checked without computing is
checked before anything is opened.  ``--points`` is at most :data:`MAX_POINTS`.

Failures end with one line on standard error, no traceback, and no output:

* exit status 2 for bad input (a malformed or non-finite number, a rule of the model broken,
  parameters the model cannot evaluate, an unstable loop with ``--require-stable``); the
  message names the flag;
* exit status 1 for the environment (an unwritable, read-only or full output, a closed
  standard output, no memory, an interrupt or SIGTERM; the temporary file is removed).

With ``--gain`` the stability of the closed loop is decided before anything is computed, from
the structure and the gain only (:func:`closed_loop_stability`: passivity, checked, for
``g ≤ 0``; the exact fractional-root test of :func:`wavenb.analysis.fractional_roots`
(Matignon) on the FE model of the same beam, or of the chain of cells with ``--cell``, the
hysteretic loss as modal viscous damping), and an unstable or undecided loop is reported on
standard error with the word "unstable" or "not decided" (an error with ``--require-stable``).
"""

from __future__ import annotations

import argparse
import contextlib
import math
import re
import sys
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from . import __version__
from ._cli_args import (
    MAX_POINTS,
    PROG,
    CliError,
    EnvironmentFailure,
    check_grid,
    check_out,
    count,
    finite_number,
    frequency_chunk,
    frequency_grid,
    nonnegative_number,
    one_line,
    open_sink,
    positive_number,
    regular_input,
)

__all__ = ["main", "build_parser", "frequency_grid", "frequency_chunk", "iter_frf",
           "compute_frf", "format_csv", "closed_loop_stability", "StabilityVerdict"]

CHUNK = 1024
"""Frequencies per batch: memory stays ``O(CHUNK)`` whatever ``--points`` is."""

COLUMNS = ("freq_hz", "receptance_re", "receptance_im")

STABILITY_MAX_SPANS = 20
"""Largest ``--spans`` for the exact fractional-root test (its cost grows as ``N³``: about
5 ms at 10 spans, 0.5 s at 20, 1.3 s at 30 on the workbook's machine)."""


SUPPORT_PRODUCT_MAX = 1e307
"""Largest ``(k1 + t)(k2 + r)`` the wave model's junctions carry in float64 (``t``, ``r``: the
translational and rotational dynamic stiffness of the two spans at a support, at ``--fmax``);
the junction's determinant overflows near ``1.8e308``."""

SUPPORT_RATIO_MAX = 1e100
"""A support stiffer than this many times the spans it joins is named as the cause of an
overflow in the wave model (the junctions' entries grow near the spans' resonances, so the
up-front bound of :data:`SUPPORT_PRODUCT_MAX` does not catch every case)."""


FLAGS = {"EI": "--EI", "rhoA": "--rhoA", "length": "--span-length", "eps": "--eps",
         "k1": "--k1", "k2": "--k2"}
"""Library parameter name → command-line flag, for messages."""


class _Given(argparse.Action):
    """``store``, and remember that the flag was given (beam flags are refused with --cell)."""

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        setattr(namespace, self.dest, values)
        given = set(getattr(namespace, "given_beam_flags", ()))
        given.add(self.option_strings[0])
        namespace.given_beam_flags = sorted(given)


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
            "refined on the global FE in double-double where its condition asks for it, "
            "open loop, or closed loop u = g s^(3/2) y_0 + f with --gain. Output: CSV "
            "'freq_hz,receptance_re,receptance_im', one row per frequency, ascending, "
            "%.17g. Bad input: one line on stderr, exit status 2, no output file."),
    )
    frf.add_argument("--spans", type=count(1), default=10, metavar="N",
                     help="number of spans N ≥ 1 (default: %(default)s)")
    frf.add_argument("--fmin", type=positive_number, default=1.0, metavar="HZ",
                     help="lowest frequency in Hz, > 0 (default: %(default)g)")
    frf.add_argument("--fmax", type=positive_number, default=1.0e4, metavar="HZ",
                     help="highest frequency in Hz, > fmin (default: %(default)g)")
    frf.add_argument("--points", type=count(2, MAX_POINTS), default=2000, metavar="COUNT",
                     help=f"number of log-spaced frequencies, both ends included, 2 … "
                          f"{MAX_POINTS} (default: %(default)s)")
    frf.add_argument("--gain", type=finite_number, default=None, metavar="G",
                     help="closed loop with the compensator u = G s^(3/2) y_0 + f, G in "
                          "N s^1.5/m, any sign (e.g. --gain -2300); omitted: open loop. "
                          "Its stability is decided first (exact fractional roots of the FE "
                          f"model, up to {STABILITY_MAX_SPANS} spans, the hysteretic loss as modal "
                          "viscous damping; g ≤ 0 is stable by passivity at any size, a --cell "
                          "once it is checked passive) and an unstable or undecided loop is "
                          "reported on stderr")
    frf.add_argument("--require-stable", dest="require_stable", action="store_true",
                     help="make an unstable (or undecided) closed loop an error: exit status "
                          "2, nothing written")
    frf.add_argument("--k1", type=nonnegative_number, action=_Given,
                     default=PAPER_SUPPORT.k1, metavar="N/M",
                     help="deflection spring of every support in N/m, ≥ 0 "
                          "(default: %(default)g)")
    frf.add_argument("--k2", type=nonnegative_number, action=_Given,
                     default=PAPER_SUPPORT.k2, metavar="NM/RAD",
                     help="rotational spring of every support in N m/rad, ≥ 0 "
                          "(default: %(default)g)")
    frf.add_argument("--EI", type=positive_number, action=_Given,
                     default=PAPER_BEAM.EI, metavar="NM2",
                     help="bending rigidity in N m², > 0 (default: %(default)g)")
    frf.add_argument("--rhoA", type=positive_number, action=_Given,
                     default=PAPER_BEAM.rhoA, metavar="KG/M",
                     help="mass per unit length in kg/m, > 0 (default: %(default)g)")
    frf.add_argument("--eps", type=nonnegative_number, action=_Given,
                     default=PAPER_BEAM.eps, metavar="ETA",
                     help="hysteretic loss factor (stiffness times 1 + j eps), "
                          "dimensionless, ≥ 0 (default: %(default)g)")
    frf.add_argument("--span-length", dest="span_length", type=positive_number, action=_Given,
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


def _parameters(args: argparse.Namespace):
    """Beam and support from the flags; a library refusal is re-worded with the flag."""
    from .model.parameters import BeamParameters, SupportParameters

    try:
        beam = BeamParameters(EI=args.EI, rhoA=args.rhoA, length=args.span_length,
                              eps=args.eps)
        support = SupportParameters(k1=args.k1, k2=args.k2)
    except ValueError as exc:
        text = one_line(exc)
        named = [flag for name, flag in FLAGS.items() if re.match(rf"{name}\b", text)]
        flag = named[0] if named else "--EI, --rhoA, --eps"
        raise CliError(f"{PROG} frf: error: argument {flag}: {text}") from None
    return beam, support


BEAM_FLAGS = ("--EI", "--rhoA", "--span-length", "--eps", "--k1", "--k2")
"""The flags of the beam; refused with ``--cell`` (the cell file is the structure)."""


def _check_support_range(args: argparse.Namespace) -> None:
    """Refuse supports so stiff that the wave model's junctions overflow float64.

    At a support the junction's dynamic stiffness has the translational entry ``k1 + t`` and
    the rotational ``k2 + r``, ``t = 2(12 EI/L³ + 13/35 ρA L ω²)``,
    ``r = 2(4 EI/L + ρA L³ ω²/105)`` (two Hermite spans, ``ω`` at ``--fmax``); their product
    must stay below :data:`SUPPORT_PRODUCT_MAX`.  Near the spans' resonances the entries grow
    beyond these, so an overflow that still happens in the chunk loop is refused there too
    (:func:`_overflow_error`).
    """
    t, r = _span_stiffness(args)
    if not (t > 0 and r > 0):
        return  # underflow to zero: the beam is out of range (the library names the flag)
    log_limit = math.log10(SUPPORT_PRODUCT_MAX)
    if (math.log10(args.k1 + t) + math.log10(args.k2 + r) <= log_limit
            or math.log10(t) + math.log10(r) > log_limit):
        return  # fits, or the beam itself is out of range (the library names that flag)
    flag, value, own, other = (("--k2", args.k2, r, args.k1 + t)
                               if math.log10(args.k2 + r) - math.log10(r)
                               >= math.log10(args.k1 + t) - math.log10(t)
                               else ("--k1", args.k1, t, args.k2 + r))
    fits = 10.0 ** (log_limit - math.log10(other)) - own
    hint = (f"with the other flags it overflows beyond about {fits:.3g}, and may below that "
            "near the spans' resonances" if fits > 0 else "lower both --k1 and --k2")
    raise CliError(f"{PROG} frf: error: argument {flag}: {value:.6g} is too stiff for float64: "
                   f"the support's junction in the wave model would overflow up to --fmax "
                   f"{args.fmax:.6g} Hz ({hint}; a support this stiff is a clamp)")


def _overflow_error(args: argparse.Namespace, freq: NDArray) -> CliError:
    """A float64 overflow inside the wave model, naming the support flag when a support is
    what is out of scale (far stiffer than the spans it joins), else the model's flags."""
    t, r = _span_stiffness(args)
    ratios = {"--k1": args.k1 / t if t > 0 else math.inf,
              "--k2": args.k2 / r if r > 0 else math.inf}
    flag = max(ratios, key=ratios.get)
    where = f"f = {freq[0]:.6g} … {freq[-1]:.6g} Hz (--fmin/--fmax)"
    if ratios[flag] > SUPPORT_RATIO_MAX:
        value = args.k1 if flag == "--k1" else args.k2
        return CliError(f"{PROG} frf: error: argument {flag}: {value:.6g} is too stiff for "
                        f"float64: the wave model overflows at {where} (a support this stiff "
                        f"is a clamp; lower {flag})")
    return CliError(f"{PROG} frf: error: the model overflows float64 at {where} with "
                    f"{_context(args)}")


def _span_stiffness(args: argparse.Namespace) -> tuple[float, float]:
    """The largest translational and rotational stiffness of two spans at a support, up to
    ``--fmax``: ``t = 2(12 EI/L³ + 13/35 ρA L ω²)``, ``r = 2(4 EI/L + ρA L³ ω²/105)``.

    Float products saturate at inf (never OverflowError); inf means out of range.
    """
    w = 2.0 * math.pi * args.fmax
    w2 = w * w
    length = args.span_length
    cube = length * length * length
    t = 2.0 * (12.0 * args.EI / cube + 13.0 / 35.0 * args.rhoA * length * w2)
    r = 2.0 * (4.0 * args.EI / length + args.rhoA * cube * w2 / 105.0)
    return t, r


def _validate_frf(args: argparse.Namespace) -> None:
    """Every check of the ``frf`` arguments that needs no computation, before anything opens.

    Raises
    ------
    CliError
        Bad input, naming the flag.
    EnvironmentFailure
        An ``--out`` that cannot be written (read-only).
    """
    try:
        check_grid(args.fmin, args.fmax, args.points)
    except ValueError as exc:
        raise CliError(f"{PROG} frf: error: {one_line(exc)}") from None
    inputs: list[tuple[str, str]] = []
    if getattr(args, "cell", None) is not None:
        given = getattr(args, "given_beam_flags", [])
        if given:
            raise CliError(f"{PROG} frf: error: argument {given[0]}: not allowed with --cell "
                           f"(the cell file is the structure; its support is the file's "
                           f"'support' entry), given: {' '.join(given)}")
        inputs.append(("--cell", regular_input("--cell", args.cell, "frf")))
    else:
        _parameters(args)
        _check_support_range(args)
    check_out(args.out, inputs, "frf")


def _context(args: argparse.Namespace) -> str:
    """The flags that define the model, for messages about computations that failed."""
    return (f"--spans {args.spans} --EI {args.EI:.6g} --rhoA {args.rhoA:.6g} "
            f"--span-length {args.span_length:.6g} --eps {args.eps:.6g} --k1 {args.k1:.6g} "
            f"--k2 {args.k2:.6g}" + ("" if args.gain is None else f" --gain {args.gain:.6g}"))


def _computation_error(args, exc: BaseException, freq: NDArray) -> CliError:
    """A library failure inside a chunk, as one line that names the flags and frequencies."""
    text = one_line(exc)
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
        from .cli_cell import compute_cell_frf, singular_cell_message

        try:
            result = compute_cell_frf(args)
        except np.linalg.LinAlgError as exc:
            raise CliError(f"{PROG} frf: error: {singular_cell_message(exc)}") from None
        yield result
        return
    from .control.compensators import fractional_compensator
    from .paper.example import COMPENSATOR_EXPONENT
    from .structures.chain import MultiSpanBeam

    try:
        check_grid(args.fmin, args.fmax, args.points)
    except ValueError as exc:
        raise CliError(f"{PROG} frf: error: {one_line(exc)}") from None
    beam, support = _parameters(args)
    structure = MultiSpanBeam(args.spans, beam, support)
    compensator = (None if args.gain is None
                   else fractional_compensator(args.gain, COMPENSATOR_EXPONENT))
    bar = _Progress(args.points, enabled=progress)
    for start in range(0, args.points, CHUNK):
        stop = min(start + CHUNK, args.points)
        freq = frequency_chunk(args.fmin, args.fmax, args.points, start, stop)
        try:
            with np.errstate(over="raise"):  # an overflow means wrong rows, not a warning
                h = _refined(structure, 2.0 * np.pi * freq, compensator, freq, args.points)
        except FloatingPointError:
            raise _overflow_error(args, freq) from None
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


def _refined(structure, omega: NDArray, compensator, freq: NDArray, points: int) -> NDArray:
    """The wave model's ``y_0/f``, refined where its condition asks for it (issue 28 items
    3–4, :func:`wavenb.structures.refine.refined_receptance`), within the run's share of
    :data:`~wavenb.structures.refine.REFINE_BUDGET`; rows that miss ``1e-8`` (or sit at an
    undamped pole) are named in a warning with their estimated error."""
    from .structures.refine import REFINE_BUDGET, ResonanceAccuracyWarning, refined_receptance

    share = REFINE_BUDGET * omega.size // points
    out = refined_receptance(structure, omega, structure.receptance(omega), compensator,
                             max_node_rows=share)
    for line in out.warnings(freq):
        warnings.warn(line, ResonanceAccuracyWarning, stacklevel=2)
    return out.receptance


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

    The verdict depends on the structure and the gain only, never on ``--fmin``/``--fmax``.

    * ``g ≤ 0``: stable whatever the size, by the passivity bound of
      :mod:`wavenb.analysis.stability` (a passive structure, ``|arg Z_c| ≤ π/4``,
      ``|arg L| ≤ 3π/4``).  The beam's premises hold by the parameter rules, which are
      checked (``EI, ρA > 0`` and ``ε, k1, k2 ≥ 0``: ``K`` and ``M`` positive definite, the
      loss ``ε K_e`` positive semi-definite); a ``--cell`` is checked matrix by matrix
      (:func:`wavenb.cli_cell.cell_closed_loop_stability`).
    * ``g > 0``, up to :data:`STABILITY_MAX_SPANS` spans: the exact fractional roots of the FE
      model of the same beam, the hysteretic loss ``ε K_e`` replaced by the viscous damping
      that equals it at every undamped mode's own frequency, and the verdict confirmed with
      half and twice that damping (:func:`wavenb.analysis.loss_bracketed_roots`); if they
      disagree, not decided;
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
    if getattr(args, "cell", None) is not None:
        from .cli_cell import cell_closed_loop_stability

        return StabilityVerdict(*cell_closed_loop_stability(args))
    if gain <= 0.0:
        return StabilityVerdict(True, None, "passivity bound for g ≤ 0: the beam's EI, rhoA > 0 "
                                            "and eps, k1, k2 ≥ 0 make it passive")
    if args.spans > STABILITY_MAX_SPANS:
        return StabilityVerdict(None, None, f"the exact root test is limited to "
                                            f"{STABILITY_MAX_SPANS} spans")
    from .analysis.stability import loss_bracketed_roots
    from .model.global_fe import fe_matrices
    from .paper.example import COMPENSATOR_EXPONENT
    from .structures.chain import MultiSpanBeam

    beam, support = _parameters(args)
    try:
        fe = fe_matrices(MultiSpanBeam(args.spans, beam, support))
        roots = loss_bracketed_roots(fe, np.zeros_like(fe.mass), fe.eps * fe.element_stiffness,
                                     gain, COMPENSATOR_EXPONENT)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
        raise CliError(f"{PROG} frf: error: the stability of the closed loop cannot be "
                       f"decided with {_context(args)}: {one_line(exc)}") from None
    return StabilityVerdict(roots.stable, roots.unstable_roots, f"{roots.method}, FE model")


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


def _frf(args: argparse.Namespace) -> int:
    _validate_frf(args)  # everything checkable, before the stability test and the output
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
        with open_sink(args.out) as sink:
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
    with _terminate_on_sigterm():
        return _main(argv)


class _Terminated(BaseException):
    """SIGTERM, raised where the program is (like ``KeyboardInterrupt``), so every ``finally``
    and ``except BaseException`` cleanup runs (the temporary file of ``--out``, the spool)."""


@contextlib.contextmanager
def _terminate_on_sigterm() -> Iterator[None]:
    """Turn SIGTERM into :class:`_Terminated` while the command runs (main thread only)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        raise _Terminated

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _main(argv: Sequence[str] | None) -> int:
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
        detail = one_line(exc) if str(exc) else ""
        return _fail(f"{PROG}: error: out of memory" + (f": {detail}" if detail else ""), 1)
    except KeyboardInterrupt:
        return _fail(f"{PROG}: error: interrupted", 1)
    except _Terminated:
        return _fail(f"{PROG}: error: terminated (SIGTERM); nothing written", 1)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
        return _fail(f"{PROG} frf: error: {one_line(exc)}", 2)


def _say(line: str) -> None:
    """One line on standard error, or nothing if standard error is closed."""
    with contextlib.suppress(AttributeError, OSError, ValueError):
        sys.stderr.write(" ".join(line.split()) + "\n")
        sys.stderr.flush()


def _fail(message: str, status: int) -> int:
    _say(message)
    return status
