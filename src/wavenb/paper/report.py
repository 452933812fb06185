"""The reproduction report: every number the paper prints beside ours, with a verdict.

Two tables: :func:`reproduction_table` compares the printed coefficients of eqs. (37)–(38)
with ours like for like, and :func:`reproduction_report` adds the designed gain of eq. (39)
and the claims of section 4.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..control.model import FittedModel
from ..control.powerlaw import PowerLaw, round_exponent
from .printed import PAPER_VALUES

__all__ = ["ReportRow", "reproduction_report", "format_report", "markdown_report",
           "ReproductionRow", "reproduction_table", "format_reproduction_table"]

@dataclass(frozen=True)
class ReportRow:
    """One line of the reproduction report: a number the paper prints, ours, and a verdict.

    All fields are preformatted text, so that :func:`format_report` and
    :func:`markdown_report` only lay them out.

    Parameters
    ----------
    item : str
        What is compared, e.g. ``"eq. (38) G"`` or ``"natural frequencies below 1 kHz"``.
    paper : str
        The paper's value as text, e.g. ``"0.001 s^-1.5"``.
    ours : str
        Our value as text.
    ratio : str
        ``ours/paper`` as text, or ``"—"`` where a ratio means nothing.
    verdict : str
        ``"agrees"``, ``"same order, differs"``, ``"differs"``, ``"exponent differs"``,
        ``"confirmed"``, ``"weak"``, or a sentence on a margin.

    Examples
    --------
    >>> from wavenb.paper import ReportRow
    >>> row = ReportRow("eq. (38) J1", "0.4 s^0", "4 s^0", "10", "differs")
    >>> row.verdict
    'differs'
    """

    item: str
    paper: str
    ours: str
    ratio: str
    verdict: str


def _ratio_verdict(ours: float, paper: float, rel: float) -> tuple[str, str]:
    if paper == 0:
        return "—", "agrees" if ours == 0 else "differs"
    r = ours / paper
    if abs(r - 1) <= rel:
        return f"{r:.3f}", "agrees"
    if abs(r - 1) <= 0.5 and r > 0:
        return f"{r:.3f}", "same order, differs"
    return f"{r:.3g}", "differs"


def reproduction_report(fit: FittedModel, gain: float, exponent: float,
                        small_term_db: Mapping[str, float], modes_below_1khz: int,
                        deviations_percent: Mapping[str, float],
                        reductions_db: Sequence[float], zetas: Sequence[float],
                        zeta_open: float, rel: float = 0.05,
                        paper: Mapping[str, Any] = PAPER_VALUES) -> list[ReportRow]:
    """Rows comparing every number the paper prints with ours (eqs. 37–39, section 4).

    One row per coefficient of eqs. (37)–(38) (ratio and verdict; ``"exponent differs"`` when
    the exponents differ by more than 0.05), one for the gain of eq. (39), then the claims of
    section 4: the level of the dropped terms at 1 kHz (about 40 dB), the number of natural
    frequencies below 1 kHz, the deviation of the first natural frequency from uniform beams,
    and the damping improvement (peak reductions and closed-loop damping ratios).

    Parameters
    ----------
    fit : FittedModel
        Our fitted model (``data/model.json["fit"]``).
    gain : float
        Our compensator gain ``g`` of ``P = g s^α`` [N/m s^α] (``data/model.json["controller"]``).
    exponent : float
        Our compensator exponent ``α`` (dimensionless).
    small_term_db : mapping
        Level of each dropped term relative to the kept ones at 1 kHz (dB, negative).
    modes_below_1khz : int
        Our count of natural frequencies below 1 kHz.
    deviations_percent : mapping
        First natural frequency relative to various "uniform beams", ``100 (f/f_ref − 1)`` [%].
    reductions_db : sequence of float
        Peak reductions [dB] of the resonances below 1 kHz.
    zetas : sequence of float
        Closed-loop damping ratios (dimensionless) of the resonances below 1 kHz.
    zeta_open : float
        Open-loop damping ratio (for the "damping improvement" factor).
    rel : float
        Relative tolerance for "agrees" on coefficients.
    paper : mapping, optional
        The printed values (default :data:`wavenb.paper.PAPER_VALUES`).

    Returns
    -------
    list of ReportRow
        Nine coefficient rows, the gain, then the claims (one row per deviation).

    Examples
    --------
    The exact continuous beam's power laws (:func:`wavenb.reference.free_end_power_laws`)
    against the printed eqs. (37)–(38): ``S̃`` agrees, ``G`` comes out above the printed value
    (the ratio is printed) and ``J`` an order of magnitude above it. The claims of section 4
    get illustrative numbers here:

    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> from wavenb.reference import free_end_power_laws
    >>> fit = FittedModel.from_power_laws(free_end_power_laws(paper.BEAM.EI, paper.BEAM.rhoA))
    >>> rows = paper.reproduction_report(
    ...     fit, -2.3e3, 1.5, {"S21": -41.0, "V2": -39.0}, 8, {"clamped–free beam": 16.5},
    ...     [30.0, 25.0], [0.01, 0.02], 1e-7)
    >>> [(r.item, r.ratio, r.verdict) for r in rows if r.item in ("eq. (37) S12", "eq. (38) G")]
    [('eq. (37) S12', '1.000', 'agrees'), ('eq. (38) G', '1.298', 'same order, differs')]
    >>> rows[-2].ours, rows[-2].verdict
    ('25–30 dB', 'confirmed')
    """
    rows: list[ReportRow] = []
    terms = {"S11": fit.S[0][0], "S12": fit.S[0][1], "S21": fit.S[1][0], "S22": fit.S[1][1],
             "V1": fit.V[0], "V2": fit.V[1], "G": fit.G, "J1": fit.J[0], "J2": fit.J[1]}
    for name, term in terms.items():
        c_p, e_p = paper[name]
        ratio, verdict = _ratio_verdict(term.coefficient, c_p, rel)
        if abs(term.exponent - e_p) > 0.05:
            verdict = "exponent differs"
        eq = "38" if name in ("G", "J1", "J2") else "37"
        rows.append(ReportRow(f"eq. ({eq}) {name}", f"{c_p:.2g} s^{e_p:g}",
                              f"{term.coefficient:.4g} s^{term.exponent:.4g}", ratio, verdict))
    c_p, e_p = paper["P"]
    ratio, verdict = _ratio_verdict(gain, c_p, rel)
    rows.append(ReportRow("eq. (39) P", f"{c_p:.2g} s^{e_p:g}",
                          f"{gain:.5g} s^{exponent:g}", ratio, verdict))
    worst = max(small_term_db.values())
    best = min(small_term_db.values())
    claim = float(paper["small_terms_db"])
    rows.append(ReportRow(
        "dropped terms below the kept ones at 1 kHz", f"about {claim:.0f} dB",
        ", ".join(f"{k} {-v:.1f} dB" for k, v in small_term_db.items()), "—",
        "agrees" if abs(-worst - claim) <= 6 and abs(-best - claim) <= 6 else
        "smaller margin than claimed" if -worst < claim else "larger margin than claimed"))
    n_p = int(paper["modes_below_1khz"])
    rows.append(ReportRow("natural frequencies below 1 kHz", f"{n_p}", f"{modes_below_1khz}",
                          "—", "agrees" if modes_below_1khz == n_p else "differs"))
    dev_p = float(paper["first_frequency_deviation_percent"])
    for name, dev in deviations_percent.items():
        rows.append(ReportRow(f"1st frequency vs {name}", f"{dev_p:.0f} %", f"{dev:+.3g} %",
                              "—", "agrees" if abs(abs(dev) - dev_p) <= 2 else "differs"))
    red = np.asarray(reductions_db, dtype=float)
    z = np.asarray(zetas, dtype=float)
    rows.append(ReportRow("peak reduction below 1 kHz", str(paper["damping"]),
                          f"{red.min():.0f}–{red.max():.0f} dB", "—",
                          "confirmed" if red.min() > 20 else "weak"))
    rows.append(ReportRow("closed-loop damping ratios below 1 kHz", str(paper["damping"]),
                          f"ζ = {z.min():.3g}–{z.max():.3g} (open loop {zeta_open:.1g})", "—",
                          "confirmed" if z.min() > 100 * zeta_open else "weak"))
    return rows


def format_report(rows: Sequence[ReportRow]) -> str:
    """The report as a fixed-width text table.

    Parameters
    ----------
    rows : sequence of ReportRow
        Rows of :func:`reproduction_report`.

    Returns
    -------
    str
        A header line, a dashed rule and one line per row, columns separated by two spaces,
        no trailing whitespace.

    Examples
    --------
    >>> from wavenb.paper import ReportRow, format_report
    >>> print(format_report([ReportRow("eq. (38) J1", "0.4 s^0", "4 s^0", "10", "differs")]))
    item         paper    ours   ratio  verdict
    -----------  -------  -----  -----  -------
    eq. (38) J1  0.4 s^0  4 s^0  10     differs
    """
    head = ReportRow("item", "paper", "ours", "ratio", "verdict")
    allrows = [head, *rows]
    widths = [max(len(getattr(r, k)) for r in allrows)
              for k in ("item", "paper", "ours", "ratio", "verdict")]

    def line(r: ReportRow) -> str:
        return "  ".join(getattr(r, k).ljust(w) for k, w in
                         zip(("item", "paper", "ours", "ratio", "verdict"), widths, strict=True)
                         ).rstrip()

    sep = "  ".join("-" * w for w in widths)
    return "\n".join([line(head), sep, *(line(r) for r in rows)])


def markdown_report(rows: Sequence[ReportRow]) -> str:
    """The report as a Markdown table (for the README).

    Parameters
    ----------
    rows : sequence of ReportRow
        Rows of :func:`reproduction_report`.

    Returns
    -------
    str
        A Markdown table with the columns item, paper, ours, ratio, verdict.

    Examples
    --------
    >>> from wavenb.paper import ReportRow, markdown_report
    >>> print(markdown_report([ReportRow("eq. (38) J1", "0.4 s^0", "4 s^0", "10", "differs")]))
    | item | paper | ours | ratio | verdict |
    |---|---|---|---|---|
    | eq. (38) J1 | 0.4 s^0 | 4 s^0 | 10 | differs |
    """
    out = ["| item | paper | ours | ratio | verdict |", "|---|---|---|---|---|"]
    out += [f"| {r.item} | {r.paper} | {r.ours} | {r.ratio} | {r.verdict} |" for r in rows]
    return "\n".join(out)


@dataclass(frozen=True)
class ReproductionRow:
    """One printed coefficient of the paper next to ours (see :func:`reproduction_table`).

    Parameters
    ----------
    name : str
        Entry name, ``"S11"`` … ``"G"`` (eqs. 37–38).
    paper_text : str
        The coefficient as printed, e.g. ``"1.0e-3"`` (it carries the printed precision).
    paper : PowerLaw
        The printed term ``c s^α``.
    ours : PowerLaw
        Our term.
    ratio : float
        ``ours.coefficient / paper.coefficient``.
    verdict : str
        ``"agrees"``, ``"close"``, ``"opposite sign"``, ``"differs"`` or ``"exponent differs"``.

    Examples
    --------
    >>> from wavenb.control import PowerLaw
    >>> from wavenb.paper import reproduction_table
    >>> row = reproduction_table({"J1": PowerLaw(4.0, 0.0)}, {"J1": ("0.4", 0.0)})[0]
    >>> row.name, row.paper, round(row.ratio, 6), row.verdict
    ('J1', PowerLaw(coefficient=0.4, exponent=0.0), 10.0, 'differs')
    """

    name: str
    paper_text: str
    paper: PowerLaw
    ours: PowerLaw
    ratio: float
    verdict: str


def _printed_half_unit(text: str) -> float:
    """Half a unit in the last printed digit of a number such as ``"5.0e-4"`` or ``"1e-13"``."""
    mant, _, exp = text.strip().lower().lstrip("+-").partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return 0.5 * 10.0 ** (-decimals) * 10.0 ** (int(exp) if exp else 0)


def reproduction_table(
    ours: dict[str, PowerLaw], quoted: dict[str, tuple[str, float]]
) -> list[ReproductionRow]:
    """Compare printed power laws ``{name: (coefficient as printed, exponent)}`` with ours.

    Verdicts, in this order:

    - ``"exponent differs"`` if our exponent rounded to the nearest half is not the paper's;
    - ``"agrees"`` if our coefficient rounds to the printed one (within half a unit of its
      last printed digit);
    - ``"opposite sign"`` if the signs differ;
    - ``"close"`` if the ratio ours/paper lies within 10 % of 1;
    - ``"differs"`` otherwise.

    Parameters
    ----------
    ours : dict of str to PowerLaw
        Our identified terms, by entry name (at least those in ``quoted``).
    quoted : dict of str to (str, float)
        The paper's printed coefficient (as a string, to know its printed precision) and
        exponent, by entry name.

    Returns
    -------
    list of ReproductionRow
        One row per entry of ``quoted``, in its order.

    Examples
    --------
    The exact continuous beam of the paper's example against the printed eqs. (37)–(38):

    >>> from wavenb import paper
    >>> from wavenb.control import FittedModel
    >>> from wavenb.reference import free_end_power_laws
    >>> laws = free_end_power_laws(paper.BEAM.EI, paper.BEAM.rhoA)
    >>> ours = FittedModel.from_power_laws(laws).entries()
    >>> rows = paper.reproduction_table(
    ...     ours, {"S12": ("2.0", 0.0), "G": ("1.0e-3", -1.5), "J1": ("0.4", 0.0)})
    >>> [(r.name, r.verdict, round(r.ratio, 3)) for r in rows]
    [('S12', 'agrees', 1.0), ('G', 'differs', 1.298), ('J1', 'differs', 10.0)]
    """
    rows = []
    for name, (text, exponent) in quoted.items():
        paper = PowerLaw(float(text), float(exponent))
        mine = ours[name]
        ratio = mine.coefficient / paper.coefficient
        if round_exponent(mine.exponent)[0] != paper.exponent:
            verdict = "exponent differs"
        elif abs(mine.coefficient - paper.coefficient) <= _printed_half_unit(text) * (1 + 1e-12):
            verdict = "agrees"
        elif ratio < 0:
            verdict = "opposite sign"
        elif abs(ratio - 1) <= 0.1:
            verdict = "close"
        else:
            verdict = "differs"
        rows.append(ReproductionRow(name, text, paper, mine, float(ratio), verdict))
    return rows


def format_reproduction_table(rows: list[ReproductionRow]) -> str:
    """Plain-text table of :func:`reproduction_table` rows (4 significant digits).

    Parameters
    ----------
    rows : list of ReproductionRow
        Rows of :func:`reproduction_table`.

    Returns
    -------
    str
        A header line and one line per row: entry, printed term, our term, ratio, verdict.

    Examples
    --------
    >>> from wavenb.control import PowerLaw
    >>> from wavenb.paper import format_reproduction_table, reproduction_table
    >>> rows = reproduction_table({"G": PowerLaw(1.2978e-3, -1.5)}, {"G": ("1.0e-3", -1.5)})
    >>> print(format_reproduction_table(rows))
    entry              paper                    ours  ours/paper  verdict
    G          1.0e-3 s^-1.5      0.001298 s^-1.5000      1.2978  differs
    """
    lines = [f"{'entry':<6}{'paper':>18}{'ours':>24}{'ours/paper':>12}  verdict"]
    for r in rows:
        paper = f"{r.paper_text} s^{r.paper.exponent:g}"
        mine = f"{r.ours.coefficient:.4g} s^{r.ours.exponent:.4f}"
        lines.append(f"{r.name:<6}{paper:>18}{mine:>24}{r.ratio:>12.4f}  {r.verdict}")
    return "\n".join(lines)
