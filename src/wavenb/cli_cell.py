"""The general-cell part of the command line: ``wavenb waves`` and ``wavenb frf --cell``.

:mod:`wavenb.cli` only dispatches here.  A cell file is an ``.npz`` with the keys of
:meth:`wavenb.model.FECell.from_npz`; a bad file ends in one line on standard error naming
what is wrong, exit status 2.
"""

from __future__ import annotations

import argparse
import sys
import warnings

import numpy as np
from numpy.typing import NDArray

from ._cli_args import (
    MAX_POINTS,
    check_out,
    count,
    frequency_grid,
    open_sink,
    positive_number,
    regular_input,
)

__all__ = ["add_cell_arguments", "compute_cell_frf", "compute_waves", "run_waves",
           "cell_closed_loop_stability", "singular_cell_message", "STABILITY_MAX_DOFS"]

PROG = "wavenb"

STABILITY_MAX_DOFS = 120
"""Largest number of global FE DOFs for the exact fractional-root test of ``--cell`` (its
pencil has 4 × DOFs rows for ``α = 3/2``; about 1.5 s at 120 DOFs on the workbook's
machine)."""


def add_cell_arguments(sub: argparse._SubParsersAction, frf: argparse.ArgumentParser) -> None:
    """Add ``--cell`` to the ``frf`` parser and the ``waves`` subcommand.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand collection of :func:`wavenb.cli.build_parser`.
    frf : argparse.ArgumentParser
        The ``frf`` subparser.

    Examples
    --------
    >>> from wavenb.cli import build_parser
    >>> args = build_parser().parse_args(["waves", "--cell", "c.npz", "--points", "3"])
    >>> args.command, args.cell, args.points
    ('waves', 'c.npz', 3)
    """

    frf.add_argument("--cell", default=None, metavar="CELL.npz",
                     help="replace the beam element by a general FE cell (.npz with K, M, "
                          "optional C, left, right, optional support); the force and the "
                          "output are DOF left[0] of the free face, the last face is clamped, "
                          "support acts at every interior junction, --gain acts on left[0] (its "
                          "stability decided on the chain's global FE)")
    waves = sub.add_parser(
        "waves", help="right-going wave eigenvalues of a general FE cell",
        description="Write the n right-going eigenvalues of a cell's transfer matrix, by "
                    "decreasing modulus, as CSV: freq_hz, lambda1_re, lambda1_im, …, "
                    "lambdan_re, lambdan_im.")
    waves.add_argument("--cell", required=True, metavar="CELL.npz", help="the cell file")
    waves.add_argument("--fmin", type=positive_number, default=1.0, metavar="HZ",
                       help="lowest frequency in Hz, > 0 (default: %(default)g)")
    waves.add_argument("--fmax", type=positive_number, default=1.0e4, metavar="HZ",
                       help="highest frequency in Hz, > fmin (default: %(default)g)")
    waves.add_argument("--points", type=count(2, MAX_POINTS), default=2000, metavar="COUNT",
                       help=f"number of log-spaced frequencies, 2 … {MAX_POINTS} "
                            "(default: %(default)d)")
    waves.add_argument("--out", default=None, metavar="PATH",
                       help="write the CSV to PATH instead of standard output ('-': stdout)")


def singular_cell_message(exc: BaseException) -> str:
    """The message for a singular matrix met while evaluating a cell: what is singular, and
    what to do.

    Parameters
    ----------
    exc : BaseException
        The :class:`numpy.linalg.LinAlgError` (or other) raised.

    Returns
    -------
    str
        One line.

    Examples
    --------
    >>> import numpy as np
    >>> singular_cell_message(np.linalg.LinAlgError("Singular matrix"))[:40]
    "the cell's coupling block Z_lr (the dyna"
    """
    text = " ".join(str(exc).split()) or type(exc).__name__
    if "singular" not in text.lower():
        return text
    return ("the cell's coupling block Z_lr (the dynamic stiffness K − ω² M + jω C between "
            "its left and right faces) is singular at a frequency of --fmin/--fmax, so its "
            "transfer matrix does not exist: the faces are not coupled through the cell. "
            "Check that 'left' and 'right' name the faces and that K or M couples them, or "
            f"change --fmin/--fmax ({text})")


def _cell(path: str):
    from .model.fe_cell import FECell

    return FECell.from_npz(path)


def compute_cell_frf(args: argparse.Namespace) -> tuple[NDArray, NDArray]:
    """Frequencies (Hz) and receptance of DOF ``left[0]`` of an ``N``-cell chain.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed ``frf`` arguments with ``cell`` set.

    Returns
    -------
    freq, h : ndarray
        Frequencies in Hz and the complex receptance.

    Raises
    ------
    ValueError
        If the cell file is bad or the response is not finite.

    Examples
    --------
    >>> import numpy as np, tempfile, os
    >>> from wavenb.cli import build_parser
    >>> from wavenb.cli_cell import compute_cell_frf
    >>> path = os.path.join(tempfile.mkdtemp(), "rod.npz")
    >>> np.savez(path, K=1e6 * np.array([[1, -1], [-1, 1.0]]), M=np.eye(2), left=[0], right=[1])
    >>> args = build_parser().parse_args(["frf", "--cell", path, "--spans", "1", "--points", "2"])
    >>> freq, h = compute_cell_frf(args)
    >>> print(f"{h[0].real:.4e}")
    1.0000e-06
    """
    from .control.compensators import fractional_compensator
    from .paper.example import COMPENSATOR_EXPONENT
    from .structures.cell_chain import FECellChain

    cell = _cell(args.cell)
    freq = frequency_grid(args.fmin, args.fmax, args.points)
    compensator = (None if args.gain is None
                   else fractional_compensator(args.gain, COMPENSATOR_EXPONENT))
    h = FECellChain(cell, args.spans).receptance(2 * np.pi * freq, compensator)
    if not np.all(np.isfinite(h)):
        bad = freq[~np.isfinite(h)]
        raise ValueError(f"the receptance is not finite at f = {bad[0]:.6g} Hz "
                         f"({bad.size} frequencies)")
    return freq, h


def cell_closed_loop_stability(args: argparse.Namespace) -> tuple[bool | None, int | None, str]:
    """Decide the stability of ``u = g s^{3/2} y + f`` on DOF ``left[0]`` of a cell chain.

    The chain's global FE, every DOF kept
    (:func:`wavenb.structures.fe.fe_chain_matrices`; DOF 0 is ``left[0]`` of the
    free face), with ``K = K' + j L`` (``L``: the hysteretic loss).  The verdict depends on
    the cell and the gain only, never on ``--fmin``/``--fmax``:

    * ``g ≤ 0``: stable by passivity if the cell is checked passive
      (:func:`wavenb.analysis.structure_passivity`: ``K'``, ``M``, ``C``, ``L`` symmetric,
      ``M`` and ``K'`` positive definite, ``C`` and ``L`` positive semi-definite).  A cell
      that fails a premise goes to the exact test below; a non-symmetric (e.g. u–p
      fluid–structure) or complex-mass cell is not decided.
    * otherwise the exact fractional-root test (:func:`wavenb.analysis.fractional_roots`,
      Matignon), ``L`` replaced by the viscous damping equal to it at every undamped mode's
      frequency and confirmed with half and twice that
      (:func:`wavenb.analysis.loss_bracketed_roots`).  Not decided, with the reason in the
      message, for a complex ``M`` or ``C``, a non-symmetric ``K'`` or ``M``, a loss that has
      no modal substitute (``M`` or ``K'`` not positive definite), a verdict that depends on
      the damping model, or more than :data:`STABILITY_MAX_DOFS` DOFs.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed ``frf`` arguments with ``cell`` and ``gain`` set.

    Returns
    -------
    stable, unstable_roots, method
        ``True``/``False`` (or ``None``: not decided), the number of closed-loop roots in the
        closed right half plane, and how it was decided (or why not), for the message.

    Raises
    ------
    ValueError
        If the cell file is bad.

    Examples
    --------
    >>> import numpy as np, tempfile, os
    >>> from wavenb.cli import build_parser
    >>> from wavenb.cli_cell import cell_closed_loop_stability
    >>> path = os.path.join(tempfile.mkdtemp(), "rod.npz")
    >>> np.savez(path, K=1e6 * np.array([[1, -1], [-1, 1.0]]) * (1 + 1e-3j), M=np.eye(2),
    ...          left=[0], right=[1])
    >>> args = build_parser().parse_args(["frf", "--cell", path, "--spans", "3",
    ...                                   "--gain", "10"])
    >>> stable, roots, _ = cell_closed_loop_stability(args)
    >>> stable, roots            # g > 0 drives each of the 3 modes: a pair of roots each
    (False, 6)
    >>> args.gain = -10.0
    >>> cell_closed_loop_stability(args)[:2]
    (True, None)
    """
    from .analysis.stability import loss_bracketed_roots, structure_passivity
    from .model.global_fe import FEMatrices
    from .paper.example import COMPENSATOR_EXPONENT
    from .structures.cell_chain import FECellChain
    from .structures.fe import fe_chain_matrices

    cell = _cell(args.cell)
    gain = float(args.gain)
    dofs = args.spans * (cell.K.shape[0] - cell.n)  # the last face is clamped
    small = dofs <= STABILITY_MAX_DOFS
    check = _cell_passivity(cell)
    if gain <= 0.0 and check.passive:
        return True, None, f"passivity bound for g ≤ 0, the cell checked: {check.reason}"
    if check.passive is None:  # not symmetric: neither test applies
        return None, None, f"{check.reason}, nor does the modal damping of the exact root test"
    if not small:
        return None, None, (f"the exact root test is limited to {STABILITY_MAX_DOFS} DOFs, "
                            f"this chain has {dofs}"
                            + ("" if check.passive else f"; {check.reason}"))
    K, M, C = fe_chain_matrices(FECellChain(cell, args.spans))
    chain_check = structure_passivity(M, K.real, C, K.imag)
    if gain <= 0.0 and chain_check.passive:
        return True, None, f"passivity bound for g ≤ 0, the chain checked: {chain_check.reason}"
    why = "" if chain_check.passive else f"; the chain is not passive: {chain_check.reason}"
    if np.any(M.imag) or np.any(C.imag):
        return None, None, ("a complex M or C has no Laplace-domain model, so the exact root "
                            "test does not apply" + why)
    fe = FEMatrices(M.real, K.real, np.zeros_like(K.real), 0.0)
    try:
        roots = loss_bracketed_roots(fe, C.real, K.imag, gain, COMPENSATOR_EXPONENT)
    except ValueError as exc:
        return None, None, f"the exact root test does not apply: {exc}{why}"
    return roots.stable, roots.unstable_roots, f"{roots.method}, the chain's global FE{why}"


def _cell_passivity(cell):
    """The passivity premises of every chain of ``cell``, checked on the cell alone.

    The chain's ``M``, ``C``, loss and ``Re K`` are sums of the cell's (and the supports') over
    the cells, so they are symmetric and (semi-)definite when the cell's are (``M``: positive
    definite; ``C``, the loss, ``Re K`` and the support: semi-definite).  ``Re K`` of the chain
    is positive definite when the cell clamped at its right face is: a displacement of no
    strain energy vanishes cell by cell from the clamped end.  Sufficient, not necessary: a cell
    that fails is tested again on its chain where that is small enough.
    """
    from .analysis.stability import StructurePassivity, structure_passivity

    loss = cell.K.imag if np.iscomplexobj(cell.K) else None
    free = np.setdiff1d(np.arange(cell.K.shape[0]), cell.right)
    support = cell.support_matrix()
    checks = (
        ("the cell", structure_passivity(cell.M, cell.K.real, cell.C, loss,
                                         definite_stiffness=False)),
        ("the cell clamped at its right face",
         structure_passivity(cell.M[np.ix_(free, free)], cell.K.real[np.ix_(free, free)])),
        ("the support", structure_passivity(np.eye(cell.n), support.real, None, support.imag,
                                            definite_stiffness=False)),
    )
    for name, result in checks:
        if not result.passive:
            return StructurePassivity(result.passive, f"{name}: {result.reason}")
    return StructurePassivity(True, "the cell's M positive definite, its K, C, loss and "
                                    "support symmetric positive semi-definite, and its K "
                                    "positive definite with the right face clamped")


def compute_waves(path: str, fmin: float, fmax: float, points: int
                  ) -> tuple[NDArray, NDArray]:
    """Frequencies (Hz) and the right-going eigenvalues ``(points, n)`` of a cell file.

    A small symmetric cell (or a beam span) is split by the library
    (:func:`wavenb.waves.general.cell_wave_chunks`), with its warning where the eigenvector
    matrix is ill-conditioned; any other cell by the eigenvalue path
    (:func:`wavenb.waves.spectrum.cell_spectrum`, no eigenvectors), with its warning where the
    eigenvalues are in doubt (:attr:`~wavenb.waves.spectrum.CellSpectrum.flagged`).

    Parameters
    ----------
    path : str
        The ``.npz`` cell file.
    fmin, fmax : float
        Frequency range in Hz.
    points : int
        Number of log-spaced frequencies.

    Returns
    -------
    freq, lam : ndarray
        Frequencies and eigenvalues by decreasing modulus.

    Raises
    ------
    ValueError
        If the cell file or the range is bad.

    Examples
    --------
    >>> import numpy as np, tempfile, os
    >>> from wavenb.cli_cell import compute_waves
    >>> path = os.path.join(tempfile.mkdtemp(), "rod.npz")
    >>> np.savez(path, K=1e6 * np.array([[1, -1], [-1, 1.0]]), M=np.eye(2), left=[0], right=[1])
    >>> freq, lam = compute_waves(path, 1.0, 10.0, 3)
    >>> lam.shape
    (3, 1)
    """
    from .waves.decomposition import warn_ill_conditioned
    from .waves.general import cell_wave_chunks, frequency_plan
    from .waves.spectrum import cell_spectrum, warn_inaccurate

    cell = _cell(path)
    freq = frequency_grid(fmin, fmax, points)
    omega = 2 * np.pi * freq
    lam = np.empty((freq.size, cell.n), complex)
    flagged = np.zeros(freq.size, bool)
    if cell.small or cell.beam is not None:
        # the library's split (refined eigenpairs), and its eigenvector-condition flag
        for part, waves in cell_wave_chunks(cell, omega):   # memory bounded by the chunk
            lam[part] = waves.right_eigenvalues
            flagged[part] = waves.ill_conditioned
        warn_ill_conditioned(flagged, omega)
        return freq, lam
    # eigenvalues only (wavenb.waves.spectrum), flagged where they are in doubt
    for part in frequency_plan(cell, omega.size):
        spectrum = cell_spectrum(cell, omega[part])
        lam[part] = spectrum.right_eigenvalues
        flagged[part] = spectrum.flagged
    warn_inaccurate(flagged, omega)
    return freq, lam


def run_waves(args: argparse.Namespace) -> int:
    """The ``waves`` subcommand: write the CSV; one-line errors, exit 2 on bad input.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed ``waves`` arguments.

    Returns
    -------
    int
        Exit status.
    """
    from .io import complex_columns, csv_text

    check_out(args.out, [("--cell", regular_input("--cell", args.cell, "waves"))], "waves")
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            freq, lam = compute_waves(args.cell, args.fmin, args.fmax, args.points)
        columns = {"freq_hz": freq}
        for k in range(lam.shape[1]):
            columns.update(complex_columns(f"lambda{k + 1}", lam[:, k]))
        text = csv_text(columns)
    except np.linalg.LinAlgError as exc:
        print(f"{PROG} waves: error: {singular_cell_message(exc)}", file=sys.stderr)
        return 2
    except ValueError as exc:
        print(f"{PROG} waves: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    seen = set()
    for w in caught:
        line = f"{PROG} waves: warning: {str(w.message).splitlines()[0]}"
        if line not in seen:
            seen.add(line)
            print(line, file=sys.stderr)
    with open_sink(args.out, "waves") as sink:  # atomic, through symlinks, '-' is stdout
        sink.write(text.encode("ascii"))
    return 0
