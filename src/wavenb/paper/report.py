"""The one reproduction report: every number the paper prints beside ours, with one verdict.

Everything that compares the paper with the workbook goes through this module, so that a
quantity has the same number and the same verdict word in every notebook and in the README:

- coefficients are compared **like for like**: the printed ``c s^α`` of eqs. (37)–(38)
  against our coefficient refitted on the computed data with the exponent *fixed* at the
  printed ``α`` (:func:`fixed_exponent_fit`); our freely identified exponent is shown beside
  it;
- the terms the paper sets to zero are measured by **one metric**
  (:func:`dropped_term_levels`): on a fitted model at 1 kHz,
  ``20 log10(|largest kept entry of its matrix| / |dropped entry|)``, one number per entry;
- every row carries **one verdict** of :data:`VERDICTS`, decided by the rule stated there.

:func:`reproduction_report` builds the rows, :func:`format_report` and
:func:`markdown_report` print them (the README quotes the Markdown form verbatim).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..control.powerlaw import PowerLaw, fit_coefficient, fit_power_law
from .printed import PAPER_VALUES, printed_law

__all__ = ["VERDICTS", "COEFFICIENTS", "DROPPED", "DROPPED_REFERENCE", "ReproductionRow",
           "FirstFrequencyClaims", "half_unit", "verdict_for_number", "fixed_exponent_fit",
           "dropped_term_levels", "first_frequency_claims", "reproduction_report",
           "format_report", "markdown_report", "README_BLOCKS", "readme_blocks",
           "readme_with_blocks", "update_readme"]

#: The verdict words of the reproduction report and the rule that assigns each one.
#: "Rounds to the printed value" means: within half a unit of the last significant digit the
#: paper prints (``"5.0e-4"`` → ±0.05e-4; ``"1e-13"`` → ±0.5e-13; an integer's trailing zeros
#: are not significant, so ``"40"`` → ±5 and ``"8"`` → ±0.5), see :func:`half_unit`.
VERDICTS: dict[str, str] = {
    "agrees": "computed like for like, our value rounds to the printed value (or, for a "
              "statement without a number, the quantitative test named in the row holds)",
    "opposite sign": "computed like for like, our value has the opposite sign of the printed "
                     "one (whatever the magnitudes)",
    "differs": "computed like for like, same sign, but our value does not round to the "
               "printed value (or the row's quantitative test fails)",
    "not reproduced": "the paper does not define the quantity well enough to compute it like "
                      "for like, and none of the candidates we computed rounds to the "
                      "printed value (each candidate is listed with its number)",
}

#: The printed coefficients of eqs. (37)–(38), in the order of the report.
COEFFICIENTS: tuple[str, ...] = ("S11", "S12", "S21", "S22", "V1", "V2", "G", "J1", "J2")

#: The entries the paper sets to zero ("smaller than the other terms by about 40 dB").
DROPPED: tuple[str, ...] = ("S21", "V2")

#: The kept entries each dropped entry is measured against, by one rule: the kept entries of
#: its own matrix of eq. (37), ``S0`` for ``S21`` and ``V0`` for ``V2``; the level is taken
#: against the largest of them (``S12 = 2`` and ``V1``). The free end is a reflection,
#: ``S0 + I = 2 V0 nᵀ`` (:mod:`wavenb.analysis.free_end`), so ``S21/(S11 + 1) = V2/V1``
#: exactly and, where the element propagates, ``|S21/S12| = |V2/V1|``: by this rule the two
#: dropped terms lie the same number of dB below their matrices.
DROPPED_REFERENCE: dict[str, tuple[str, ...]] = {"S21": ("S11", "S12", "S22"), "V2": ("V1",)}

_EQUATION = {**{n: "37" for n in ("S11", "S12", "S21", "S22", "V1", "V2")},
             **{n: "38" for n in ("G", "J1", "J2")}, "P": "39"}


@dataclass(frozen=True)
class ReproductionRow:
    """One line of the reproduction report.

    Parameters
    ----------
    item : str
        What is compared, with the equation or section it comes from.
    paper : str
        The paper's value as printed.
    ours : str
        Our value, formatted.
    free : str
        For a coefficient, our freely identified exponent; otherwise ``"—"``.
    ratio : str
        ours / paper where that is meaningful, otherwise ``"—"``.
    verdict : str
        One key of :data:`VERDICTS`.
    value : float
        Our number (``nan`` for a row without one), for tests and prose.

    Examples
    --------
    >>> ReproductionRow("x", "1.0", "1.001", "—", "1.001", "agrees", 1.001).verdict
    'agrees'
    """

    item: str
    paper: str
    ours: str
    free: str
    ratio: str
    verdict: str
    value: float

    def __post_init__(self) -> None:
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict must be one of {sorted(VERDICTS)}, got {self.verdict!r}")


@dataclass(frozen=True)
class FirstFrequencyClaims:
    """The FE beam's natural frequencies and the "uniform beams" they may be compared with.

    Parameters
    ----------
    fe_hz : ndarray
        Natural frequencies of the FE model [Hz], ascending.
    below_1khz : int
        How many of them lie below 1 kHz.
    candidates_hz : dict of str to float
        First natural frequency of each candidate uniform beam [Hz].
    deviations_percent : dict of str to float
        ``100 (f_1 / f_candidate − 1)`` for each candidate.

    Examples
    --------
    >>> import numpy as np
    >>> c = FirstFrequencyClaims(np.array([10.0]), 1, {"x": 8.0}, {"x": 25.0})
    >>> c.deviations_percent["x"]
    25.0
    """

    fe_hz: np.ndarray
    below_1khz: int
    candidates_hz: dict[str, float]
    deviations_percent: dict[str, float]


def half_unit(text: str) -> float:
    """Half a unit in the last significant digit of a number as printed.

    Parameters
    ----------
    text : str
        The number as the paper prints it, e.g. ``"5.0e-4"``, ``"1e-13"``, ``"-2.3e3"``,
        ``"40"``. Trailing zeros of an integer are not significant.

    Returns
    -------
    float
        The rounding half-width: a value agrees with ``text`` if it lies within it.

    Examples
    --------
    >>> half_unit("5.0e-4"), half_unit("1e-13"), half_unit("-2.3e3"), half_unit("40")
    (5e-06, 5e-14, 50.0, 5.0)
    """
    mant, _, exp = text.strip().lower().lstrip("+-").partition("e")
    scale = 10.0 ** int(exp) if exp else 1.0
    if "." in mant:
        decimals = len(mant.split(".")[1])
        return float(0.5 * 10.0 ** (-decimals) * scale)
    digits = mant.lstrip("0") or "0"
    trailing = len(digits) - len(digits.rstrip("0")) if digits != "0" else 0
    return float(0.5 * 10.0 ** trailing * scale)


def verdict_for_number(ours: float, printed: str) -> str:
    """The verdict for a number computed like for like with a printed one (:data:`VERDICTS`).

    Parameters
    ----------
    ours : float
        Our value.
    printed : str
        The paper's value as printed.

    Returns
    -------
    str
        ``"agrees"`` if ``ours`` rounds to ``printed`` (:func:`half_unit`), ``"opposite sign"``
        if the signs differ, ``"differs"`` otherwise.

    Examples
    --------
    >>> verdict_for_number(0.99998, "1.0"), verdict_for_number(-1.3e-13, "1e-13")
    ('agrees', 'opposite sign')
    >>> verdict_for_number(6.5e-4, "5.0e-4")
    'differs'
    """
    p = float(printed)
    if abs(ours - p) <= half_unit(printed) * (1 + 1e-12):
        return "agrees"
    if ours * p < 0:
        return "opposite sign"
    return "differs"


def fixed_exponent_fit(freq_hz: npt.ArrayLike, entries: Mapping[str, npt.ArrayLike],
                       band_hz: tuple[float, float], paper: Mapping[str, Any] = PAPER_VALUES
                       ) -> dict[str, tuple[PowerLaw, float]]:
    """Our coefficients refitted with the exponents fixed at the printed ones (like for like).

    For each entry of :data:`COEFFICIENTS` the least-squares coefficient of
    ``H ≈ c s^α`` in ``band_hz`` with ``α`` the paper's printed exponent (relative weighting,
    as the model fit of eqs. 37–38), and our freely identified exponent beside it.

    Parameters
    ----------
    freq_hz : array_like
        Frequencies of the data [Hz], ascending.
    entries : mapping of str to array_like
        The complex frequency responses by entry name (``S11`` … ``G``), e.g. read from
        ``data/fig5_scattering.csv``.
    band_hz : tuple of float
        The fit band [Hz] (``data/model.json["fit"]["band_hz"]``).
    paper : mapping
        The printed values (:data:`wavenb.paper.PAPER_VALUES`).

    Returns
    -------
    dict of str to (PowerLaw, float)
        ``(c s^α_printed, α_free)`` by entry name; ``c`` is the real part of the
        least-squares complex coefficient.

    Examples
    --------
    >>> import numpy as np
    >>> f = np.geomspace(1.0, 100.0, 50)
    >>> h = 6.5e-4 * (2j * np.pi * f) ** -1.5
    >>> law, free = fixed_exponent_fit(f, {"V1": h}, (1.0, 100.0),
    ...                                {"V1": ("5.0e-4", -1.5)})["V1"]
    >>> f"{law.coefficient:.3g} s^{law.exponent:g}, free exponent {free:.3f}"
    '0.00065 s^-1.5, free exponent -1.500'
    """
    f = np.asarray(freq_hz, dtype=float)
    omega = 2 * np.pi * f
    out: dict[str, tuple[PowerLaw, float]] = {}
    for name, h in entries.items():
        if name not in paper:
            raise ValueError(f"entries: {name!r} is not a printed coefficient")
        exponent = float(paper[name][1])
        c = fit_coefficient(omega, h, exponent, band_hz)
        free = fit_power_law(omega, h, band_hz).power_law.exponent
        out[name] = (PowerLaw(float(c.real), exponent), float(free))
    return out


def dropped_term_levels(laws: Mapping[str, PowerLaw], f_ref_hz: float = 1e3) -> dict[str, float]:
    """How far each dropped term lies below the kept ones: the report's one metric [dB].

    ``20 log10(|largest kept entry of its matrix| / |dropped entry|)`` of the model ``laws``
    evaluated at ``s = j 2π f_ref_hz``, with the kept entries of :data:`DROPPED_REFERENCE`.
    Positive means the dropped term is smaller (the paper's "about 40 dB").

    Parameters
    ----------
    laws : mapping of str to PowerLaw
        A model of eq. (37) by entry name; it must contain the names of :data:`DROPPED`
        and of their references.
    f_ref_hz : float
        Where the levels are compared [Hz] (the paper's 10³ Hz).

    Returns
    -------
    dict of str to float
        dB below the kept entries, by dropped entry name.

    Examples
    --------
    >>> laws = {"S11": PowerLaw(1.0, 0.0), "S12": PowerLaw(2.0, 0.0),
    ...         "S21": PowerLaw(2e-2, 0.0), "S22": PowerLaw(-1.0, 0.0),
    ...         "V2": PowerLaw(1e-3, 0.0), "V1": PowerLaw(1.0, 0.0)}
    >>> {k: round(v, 6) for k, v in dropped_term_levels(laws).items()}
    {'S21': 40.0, 'V2': 60.0}
    """
    if not np.isfinite(f_ref_hz) or f_ref_hz <= 0:
        raise ValueError(f"f_ref_hz must be a positive frequency, got {f_ref_hz!r}")
    s = 2j * np.pi * float(f_ref_hz)
    out = {}
    for name in DROPPED:
        ref = max(abs(laws[k](s)) for k in DROPPED_REFERENCE[name])
        out[name] = float(20 * np.log10(ref / abs(laws[name](s))))
    return out


def first_frequency_claims(beam: Any) -> FirstFrequencyClaims:
    """The numbers behind section 4's two statements about natural frequencies.

    "The first eight natural frequencies are below" 1 kHz, and the first one "deviates by
    16 % from that of a uniform flexible beam". The paper does not say which uniform beam;
    the candidates are the continuous Euler–Bernoulli beam with the same supports, the
    clamped–free beam of the same length without supports, and that beam on a Winkler
    foundation that smears the deflection springs (``k_f = k1 / l``). Notebook 05b derives
    and discusses them; the report only collects the numbers.

    Parameters
    ----------
    beam : wavenb.MultiSpanBeam
        The multispan beam (:func:`wavenb.paper.beam`).

    Returns
    -------
    FirstFrequencyClaims

    Examples
    --------
    >>> from wavenb import paper
    >>> claims = first_frequency_claims(paper.beam())
    >>> claims.below_1khz, sorted(claims.deviations_percent)[0]
    (8, 'clamped-free beam, Winkler supports')
    """
    from .. import reference as cont
    from ..structures.fe import natural_frequencies

    fe_hz = np.asarray(natural_frequencies(beam), dtype=float)
    b, sp = beam.beam, beam.support
    f_ms = cont.multispan_natural_frequencies(b.EI, b.rhoA, b.length, beam.n_spans,
                                              sp.k1, sp.k2, 1)
    f_cf = cont.clamped_free_natural_frequencies(b.EI, b.rhoA, beam.length, 1)
    f_wk = cont.winkler_clamped_free_natural_frequencies(b.EI, b.rhoA, beam.length,
                                                         sp.k1 / b.length, 1)
    cand = {"continuous beam, same supports": float(f_ms[0]),
            "clamped-free beam, no supports": float(f_cf[0]),
            "clamped-free beam, Winkler supports": float(f_wk[0])}
    dev = {k: float(100 * (fe_hz[0] / v - 1)) for k, v in cand.items()}
    return FirstFrequencyClaims(fe_hz, int(np.sum(fe_hz < 1e3)), cand, dev)


def _coefficient_row(name: str, law: PowerLaw, free: float,
                     paper: Mapping[str, Any]) -> ReproductionRow:
    text, exponent = paper[name]
    p = float(text)
    return ReproductionRow(
        f"eq. ({_EQUATION[name]}) {name}", f"{text} s^{float(exponent):g}",
        f"{law.coefficient:.4g} s^{law.exponent:g}", f"{free:.4g}",
        f"{law.coefficient / p:.4g}", verdict_for_number(law.coefficient, text),
        float(law.coefficient))


def reproduction_report(coefficients: Mapping[str, tuple[PowerLaw, float]], gain: float,
                        claims: FirstFrequencyClaims, reductions_db: Sequence[float],
                        zetas_closed: Sequence[float], zeta_open: float,
                        paper: Mapping[str, Any] = PAPER_VALUES,
                        peak_to_peak_db: Sequence[float] | None = None) -> list[ReproductionRow]:
    """Every number the paper prints in eqs. (37)–(39) and section 4, beside ours.

    Rows, each with one verdict of :data:`VERDICTS`:

    - the coefficients of eqs. (37)–(38), like for like (:func:`fixed_exponent_fit`);
    - the gain of eq. (39);
    - each dropped term's level below the kept ones at 1 kHz (:func:`dropped_term_levels`
      on the like-for-like model), against "about 40 dB"; the paper column adds the same
      metric on the paper's own printed coefficients;
    - the count of natural frequencies below 1 kHz, and the "16 %" of the first one against
      each candidate uniform beam (:func:`first_frequency_claims`): "not reproduced" unless
      a candidate rounds to 16;
    - "good damping improvement", with two tests: at every open-loop resonance frequency below
      1 kHz the receptance falls by more than 20 dB, and every closed-loop damping ratio there
      exceeds 100 times the open-loop one.

    Parameters
    ----------
    coefficients : mapping
        :func:`fixed_exponent_fit` of the computed free-end data.
    gain : float
        Our designed ``g`` (``data/model.json["controller"]["gain"]``).
    claims : FirstFrequencyClaims
        :func:`first_frequency_claims` of the beam.
    reductions_db : sequence of float
        Reductions of ``|y0/f|`` at the open-loop resonance frequencies below 1 kHz [dB].
    zetas_closed : sequence of float
        Closed-loop damping ratios of the modes below 1 kHz.
    zeta_open : float
        The largest open-loop damping ratio of those modes.
    paper : mapping
        The printed values (:data:`wavenb.paper.PAPER_VALUES`).
    peak_to_peak_db : sequence of float, optional
        Open-loop peak over the largest closed-loop value near it [dB], shown beside the
        reductions (the test uses ``reductions_db``).

    Returns
    -------
    list of ReproductionRow

    Examples
    --------
    >>> import numpy as np
    >>> laws = {n: (printed_law(n), printed_law(n).exponent) for n in COEFFICIENTS}
    >>> claims = FirstFrequencyClaims(np.array([10.0]), 8, {"x": 8.6}, {"x": 16.3})
    >>> rows = reproduction_report(laws, -2300.0, claims, [60.0], [0.1], 1e-8)
    >>> sorted({r.verdict for r in rows})
    ['agrees', 'differs']
    """
    rows = [_coefficient_row(n, *coefficients[n], paper) for n in COEFFICIENTS]
    p_text, p_exp = paper["P"]
    rows.append(ReproductionRow(
        "eq. (39) P", f"{p_text} s^{float(p_exp):g}", f"{gain:.5g} s^{float(p_exp):g}", "—",
        f"{gain / float(p_text):.4g}", verdict_for_number(gain, p_text), float(gain)))
    ours_db = dropped_term_levels({n: law for n, (law, _) in coefficients.items()})
    paper_db = dropped_term_levels({n: printed_law(n, paper) for n in COEFFICIENTS})
    claim_db = str(paper["small_terms_db"])
    matrix = {"S21": "S0", "V2": "V0"}
    for name in DROPPED:
        rows.append(ReproductionRow(
            f"dropped {name}: dB below the largest kept entry of {matrix[name]} at 1 kHz",
            f"about {claim_db} dB (its coefficients: {paper_db[name]:.1f} dB)",
            f"{ours_db[name]:.1f} dB", "—", "—", verdict_for_number(ours_db[name], claim_db),
            ours_db[name]))
    n_text = str(paper["modes_below_1khz"])
    rows.append(ReproductionRow(
        "natural frequencies below 1 kHz", n_text, f"{claims.below_1khz}", "—", "—",
        verdict_for_number(claims.below_1khz, n_text), float(claims.below_1khz)))
    dev_text = str(paper["first_frequency_deviation_percent"])
    any_agrees = any(verdict_for_number(abs(d), dev_text) == "agrees"
                     for d in claims.deviations_percent.values())
    for name, dev in claims.deviations_percent.items():
        verdict = verdict_for_number(abs(dev), dev_text) if any_agrees else "not reproduced"
        rows.append(ReproductionRow(f"1st natural frequency vs {name}", f"{dev_text} %",
                                    f"{dev:+.3g} %", "—", "—", verdict, dev))
    red = np.asarray(reductions_db, dtype=float)
    z = np.asarray(zetas_closed, dtype=float)
    text = str(paper["damping"])
    ours = f"{red.min():.0f}–{red.max():.0f} dB"
    if peak_to_peak_db is not None:
        p2p = np.asarray(peak_to_peak_db, dtype=float)
        ours += f" (peak to peak {p2p.min():.0f}–{p2p.max():.0f} dB)"
    rows.append(ReproductionRow(
        "reduction at the open-loop peak frequencies below 1 kHz (test: all > 20 dB)", text,
        ours, "—", "—",
        "agrees" if red.min() > 20 else "differs", float(red.min())))
    rows.append(ReproductionRow(
        "closed-loop ζ below 1 kHz (test: all > 100 × open-loop ζ)", text,
        f"{z.min():.3g}–{z.max():.3g} (open loop ≤ {zeta_open:.2g})", "—", "—",
        "agrees" if z.min() > 100 * zeta_open else "differs", float(z.min())))
    return rows


_FIELDS = ("item", "paper", "ours", "free", "ratio", "verdict")
_HEAD = ("item", "paper", "ours (exponent as printed)", "our free exponent", "ours/paper",
         "verdict")


def format_report(rows: Sequence[ReproductionRow]) -> str:
    """The report as a fixed-width text table.

    Parameters
    ----------
    rows : sequence of ReproductionRow
        The rows of :func:`reproduction_report`.

    Returns
    -------
    str

    Examples
    --------
    >>> print(format_report([ReproductionRow("x", "1.0", "1", "—", "1", "agrees", 1.0)]))
    item  paper  ours (exponent as printed)  our free exponent  ours/paper  verdict
    ----  -----  --------------------------  -----------------  ----------  -------
    x     1.0    1                           —                  1           agrees
    """
    table = [_HEAD, *([getattr(r, k) for k in _FIELDS] for r in rows)]
    widths = [max(len(line[i]) for line in table) for i in range(len(_FIELDS))]

    def line(cells: Sequence[str]) -> str:
        return "  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True)).rstrip()

    return "\n".join([line(_HEAD), "  ".join("-" * w for w in widths),
                      *(line(cells) for cells in table[1:])])


def markdown_report(rows: Sequence[ReproductionRow]) -> str:
    """The report as a Markdown table (``data/reproduction_report.md``, quoted by the README).

    Parameters
    ----------
    rows : sequence of ReproductionRow
        The rows of :func:`reproduction_report`.

    Returns
    -------
    str

    Examples
    --------
    >>> print(markdown_report([ReproductionRow("x", "1.0", "1", "—", "1", "agrees", 1.0)]))
    | item | paper | ours (exponent as printed) | our free exponent | ours/paper | verdict |
    |---|---|---|---|---|---|
    | x | 1.0 | 1 | — | 1 | agrees |
    """
    out = ["| " + " | ".join(_HEAD) + " |", "|" + "---|" * len(_HEAD)]
    out += ["| " + " | ".join(getattr(r, k) for k in _FIELDS) + " |" for r in rows]
    return "\n".join(out)


# ----------------------------------------------------------------------------------------------
# The README's generated text
# ----------------------------------------------------------------------------------------------

#: Marked blocks of README.md that :func:`readme_blocks` generates from the data files.
README_BLOCKS: tuple[str, ...] = ("reproduction-report", "reproduction-summary",
                                  "beyond-the-paper", "design-space", "data-files",
                                  "benchmarks")


def _rows_by_item(report: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    return {r["item"]: r for r in report["rows"]}


def _row(rows: Mapping[str, Mapping[str, Any]], prefix: str) -> Mapping[str, Any]:
    found = [r for item, r in rows.items() if item.startswith(prefix)]
    if len(found) != 1:
        raise ValueError(f"data/reproduction_report.json: no single row starts with {prefix!r}")
    return found[0]


def readme_blocks(data_dir: Any = None) -> dict[str, str]:
    """The README's generated blocks, each computed from the committed data files.

    ``reproduction-report`` is ``data/reproduction_report.md`` verbatim;
    ``reproduction-summary`` reads ``data/reproduction_report.json``, ``data/model.json`` and
    ``data/fig5_scattering.csv``; ``beyond-the-paper`` reads ``data/stability_summary.json``
    and ``data/model.json``; ``design-space`` reads ``data/design_space.json``;
    ``data-files`` is the table of :func:`wavenb.paper.datafiles.readme_map`; ``benchmarks``
    is ``benchmarks/RESULTS.md`` verbatim, as ``make bench`` last wrote it. A changed data
    value changes the text, so ``tests/test_readme.py`` fails until the README is regenerated
    (:func:`update_readme`).

    Parameters
    ----------
    data_dir : path-like, optional
        Folder of the data files; defaults to the repository's ``data/``.

    Returns
    -------
    dict of str to str
        Block text by name (:data:`README_BLOCKS`), each ending with a newline.

    Examples
    --------
    >>> sorted(readme_blocks())  # doctest: +NORMALIZE_WHITESPACE
    ['benchmarks', 'beyond-the-paper', 'data-files', 'design-space', 'reproduction-report',
     'reproduction-summary']
    """
    from pathlib import Path

    from .. import io as wio
    from .. import reference as cont
    from .example import BEAM
    from .paths import data_path

    def path(name: str) -> Path:
        return Path(data_dir) / name if data_dir is not None else data_path(name)

    table = path("reproduction_report.md").read_text(encoding="utf-8")
    rows = _rows_by_item(wio.read_json(path("reproduction_report.json")))
    model = wio.read_json(path("model.json"))
    stab = wio.read_json(path("stability_summary.json"))
    data5 = wio.read_csv(path("fig5_scattering.csv"))
    ctl = model["controller"]

    s_agree = [n for n in ("S11", "S12", "S22") if rows[f"eq. (37) {n}"]["verdict"] == "agrees"]
    s21, v1, g_row = rows["eq. (37) S21"], rows["eq. (37) V1"], rows["eq. (38) G"]
    j1, p_row = rows["eq. (38) J1"], rows["eq. (39) P"]
    printed_ratio = (printed_law("J1").coefficient * printed_law("V1").coefficient
                     / printed_law("G").coefficient)
    ours_ratio = j1["value"] * v1["value"] / g_row["value"]
    laws = cont.free_end_power_laws(BEAM.EI, BEAM.rhoA)
    s1 = 2j * np.pi * data5["freq_hz"][0]
    g_cont = laws["G"]["coefficient"] * s1 ** laws["G"]["exponent"]
    g_data = data5["G_re"][0] + 1j * data5["G_im"][0]
    printed_gains = ctl["gain_with_printed_coefficients"]
    dropped = [_row(rows, f"dropped {n}") for n in DROPPED]
    s21_implied = ((printed_law("S11").coefficient + 1) * printed_law("V2").coefficient
                   / printed_law("V1").coefficient)
    n_row = rows["natural frequencies below 1 kHz"]
    firsts = [r for item, r in rows.items() if item.startswith("1st natural frequency vs ")]
    red = _row(rows, "reduction at the open-loop peak frequencies below 1 kHz")
    zeta = _row(rows, "closed-loop ζ below 1 kHz")
    summary = "\n".join([
        f"- `S0`: {', '.join(s_agree)} agree. The small `S21` term is {s21['ours']} against the "
        f"printed {s21['paper']} ({s21['verdict']}). The actuated free end is a reflection, "
        f"`S0 + I = 2 V0 nᵀ` (`n` the shear row of `Ñ_b`; so `S0² = I`, `tr S0 = 0`), which "
        f"forces `S21 = (S11 + 1) V2/V1`: the paper's own `S11`, `V1`, `V2` give "
        f"{s21_implied:.2g} s^3, so its printed sign contradicts its other coefficients in "
        f"any convention that keeps its `S0` (notebook 05b).",
        f"- `J`: ours {j1['ours']} against the printed {j1['paper']} ({j1['verdict']}). For "
        f"displacement-scaled waves `J = 2·S0[0,:] + [2, 0]` exactly, and `J1·V1/G` is "
        f"{printed_ratio:.2g} with the printed coefficients but {ours_ratio:.4g} with ours, as "
        f"any scaling gives: we read a misprint.",
        f"- `V1` and `G` are {v1['ratio']} and {g_row['ratio']} times the printed values "
        f"({v1['verdict']}), and our `G` agrees with the continuous Euler–Bernoulli beam "
        f"(`G = 2/(EI k³ (−1 + j))`) to {abs(g_data / g_cont - 1):.1g} at "
        f"{data5['freq_hz'][0]:g} Hz. We found no normalisation, rounding or parameter "
        f"misreading that explains the printed ones.",
        f"- The compensator `g = {ctl['gain']:.6g}` against eq. (39)'s {p_row['paper']} "
        f"({p_row['verdict']}). It minimises the H∞ norm of `W1 b̃0` with `W1 = diag(1, 0)`, "
        f"`W2 = 0`: it weights `b̃1 = (b1 + b2)/2`, the mean of the reflected propagating and "
        f"evanescent amplitudes (real-Jordan basis), not the propagating wave alone. With the "
        f"paper's printed coefficients the same criterion gives "
        f"{printed_gains['paper, J=4']:.4g} (with `J` = 4) or {printed_gains['paper, J=0.4']:.4g} "
        f"(`J` as printed), so the paper's gain seems computed from accurate coefficients. The "
        f"unweighted problem (`W1 = I`) has "
        f"{'a' if ctl['unweighted_attained'] else 'no'} finite minimiser. Eq. (26) as printed "
        f"lacks the factor `P` before `(I − GP)⁻¹`.",
        "- Dropped terms, one metric (at 1 kHz, the largest kept entry of its matrix, `S12` "
        "or `V1`, over the dropped entry; the free end's identity `S0 + I = 2 V0 nᵀ` makes "
        "`|S21/S12| = |V2/V1|` wherever the element propagates): " + "; ".join(
            f"{r['item'].split(':')[0].removeprefix('dropped ')} {r['ours']} ({r['verdict']})"
            for r in dropped) + f", against the paper's \"about {PAPER_VALUES['small_terms_db']} "
        f"dB\".",
        f"- {n_row['ours']} natural frequencies lie below 1 kHz ({n_row['verdict']}). The "
        f"\"{firsts[0]['paper']}\" deviation of the first one from a uniform beam is "
        f"{firsts[0]['verdict']}: " + ", ".join(
            f"{r['item'].removeprefix('1st natural frequency vs ')} {r['ours']}" for r in firsts)
        + ".",
        f"- \"Good damping improvement\" ({red['verdict']}, {zeta['verdict']}): at the open-loop "
        f"peak frequencies below 1 kHz the receptance falls "
        f"by {red['ours']}, and the closed-loop damping ratios are {zeta['ours']}.",
    ]) + "\n"
    band = model["fit"]["band_hz"]
    beyond = "\n".join([
        "- **Stable forced responses.** The free-end receptance of an N-span chain is computed "
        "from the wave relations alone: a span's scattering matrix is squared repeatedly with "
        "the Redheffer star product (bounded reflections and transmissions only), so the cost "
        "grows like log N and nothing overflows, where the plain transfer-matrix product does "
        "(notebook 04 measures where `Tⁿ` fails; the errors against the global FE are printed "
        "in notebooks 04, 05 and 07).",
        f"- **Closed-loop stability** (notebook 08), which the paper leaves open, shown with a "
        f"causal damping model (stiffness-proportional viscous damping on the elements, matched "
        f"to `ε` at {stab['f_ref_hz']:g} Hz; it changes the closed-loop FRF by a median "
        f"{stab['closed_loop_frf_median_difference']:.0e}): a Nyquist count on the fractional "
        f"loop gain with the principal branch ({stab['nyquist_count']} encirclements, closest "
        f"approach {stab['nyquist_min_distance']:.3f}); the exact fractional closed-loop roots "
        f"through `w = s^{{1/2}}` ({stab['exact_unstable']} of {stab['exact_roots']} unstable); "
        f"the eigenvalues of a {stab['statespace_states']}-state model with an Oustaloup "
        f"approximation of `s^{{1/2}}` (all in the open left half plane: "
        f"{'yes' if stab['statespace_stable'] else 'no'}); and a passivity argument: for every "
        f"`g < 0` the compensator is a fractional damper `−u = |g| s^{{1/2}} v_0`, positive real, "
        f"so the loop keeps a {stab['phase_margin_deg']:.0f}° phase margin. With `g > 0` the "
        f"exact roots include {stab['positive_gain_unstable_roots']} unstable ones.",
        f"- **Why the open loop has less than `ε/2` of damping.** The support springs are "
        f"undamped, so a mode's damping ratio is `η ε/2`, `η` the share of its strain energy in "
        f"the beam: {stab['eta_below_1khz'][0]:.3f}–{stab['eta_below_1khz'][1]:.3f} below "
        f"1 kHz (notebooks 07 and 08).",
        "- **Time domain** (notebook 09). A force pulse at the free end: in open loop the energy "
        "stays in the beam; with the compensator most of the pulse's work is absorbed at the "
        "actuator (the notebook prints how much, and how fast), and the space–time plot shows "
        "the reflections from the supports dying out.",
        "- **State-space H∞ synthesis** (notebook 10). On a rational approximation of the "
        "fitted plant, a γ-bisection around SLICOT's `sb10ad` reaches the analytic optimum, and "
        "the synthesized controller is compared with `g s^{3/2}` over the model band.",
        f"- **Generality** (notebook 11). A non-collocated sensor, general cells, convergence "
        f"of spans built of several condensed elements to the continuous beam, and a parameter "
        f"study. With one element per span the element's propagation phase departs from the "
        f"continuous beam's by {100 * model['fit']['phase_error_tolerance']:g} % at "
        f"{band[1]:.4g} Hz, the upper edge of the fit band (`data/model.json`).",
    ]) + "\n"
    from .datafiles import readme_map
    from .paths import repo_root

    ds = wio.read_json(path("design_space.json"))
    nb06 = next(r for r in ds["gains"] if "nb 06" in r["criterion"])
    pulse = ds["pulse"]
    p06 = next(v for k, v in pulse.items() if k.startswith("notebook 06"))
    pmatch = next(v for k, v in pulse.items() if k.startswith("matched"))
    cm_law = ds["conjugate_matched_law"]
    second = [r for r in ds["realisable"] if r["rolloff_order"] == 2]
    first = [r for r in ds["realisable"] if r["rolloff_order"] == 1]
    design = "\n".join([
        f"- **Beyond the paper's gain** (notebook 13, `data/design_space.json`). At the gain of "
        f"notebook 06, g = {nb06['gain']:.1f}, the controlled end absorbs "
        f"{nb06['absorbed_share']:.3f} of an incident propagating wave's power and reflects "
        f"{nb06['reflected_share']:.3f}. The matched gain −1/γ = {ds['matched_gain_fitted']:.1f} "
        f"({ds['matched_gain_continuous']:.1f} for the continuous beam) absorbs one half, the "
        f"most any law `g s^{{3/2}}` can (its loop gain is real); over 1 Hz–1 kHz the wave "
        f"model's best mean share is {ds['max_mean_absorption_wave_model']['share']:.4f}, at "
        f"g = {ds['max_mean_absorption_wave_model']['gain']:.1f}.",
        f"- The half-power bound holds for that family only. The conjugate-matched law "
        f"`u/y = −EI k³ (1 + j)/2` (loop gain `j`) absorbs "
        f"{cm_law['absorbed_at_design_frequency_wave_model']:.4f} of the wave at "
        f"{cm_law['design_frequency_hz']:g} Hz and {cm_law['ideal_absorbed_mean']:.4f} on average "
        f"over 1 Hz–1 kHz, but it is not causal; the causal, passive law `−c s^{{1/2}}` matched at "
        f"{cm_law['design_frequency_hz']:g} Hz absorbs "
        f"{cm_law['causal_absorbed_at_design_frequency']:.4f} there and "
        f"{cm_law['causal_absorbed_mean']:.4f} on average over the band.",
        f"- The smallest damping ratio of modes 2–8 is largest, "
        f"{ds['best_damping_min_zeta_modes_2_8']:.4f}, and flat: every g from "
        f"{ds['best_damping_flat_range'][0]:.0f} to {ds['best_damping_flat_range'][1]:.0f} reaches "
        f"it to four decimals, against {nb06['min_zeta_modes_2_8']:.4f} at notebook 06's gain "
        f"(exact fractional roots). For the 1 ms pulse of notebook 09 the actuator's peak force "
        f"and stroke are "
        f"{p06['peak_force_N']:.0f} N and {1e6 * p06['peak_stroke_m']:.1f} µm at notebook 06's "
        f"gain, {pmatch['peak_force_N']:.0f} N and {1e6 * pmatch['peak_stroke_m']:.1f} µm at the "
        f"matched gain.",
        f"- A realisable controller (Oustaloup approximation of s^(1/2) and an actuator roll-off): "
        f"with a second-order roll-off every case tried is unstable (largest growth rate "
        f"{min(r['max_real_eigenvalue'] for r in second):.0f}–"
        f"{max(r['max_real_eigenvalue'] for r in second):.0f} 1/s, poles at "
        f"{ds['realisable_unstable_poles_hz'][0]:.0f}–"
        f"{ds['realisable_unstable_poles_hz'][1]:.0f} Hz, "
        f"above the {ds['model_valid_below_hz']:.1f} Hz up to which the ten-element model is "
        f"valid: properties of the FE model); with a first-order roll-off "
        f"every case is stable (largest real part "
        f"{max(r['max_real_eigenvalue'] for r in first):.3g} 1/s).",
    ]) + "\n"

    results = repo_root() / "benchmarks" / "RESULTS.md"
    return {"reproduction-report": table, "reproduction-summary": summary,
            "beyond-the-paper": beyond, "design-space": design, "data-files": readme_map(),
            "benchmarks": results.read_text(encoding="utf-8")}


def _block_pattern(name: str) -> Any:
    import re

    return re.compile(rf"(<!-- {re.escape(name)}:start -->\n)(.*?)(<!-- {re.escape(name)}:end -->)",
                      flags=re.S)


def readme_with_blocks(text: str, blocks: Mapping[str, str]) -> str:
    """``text`` with each marked block replaced by its generated content.

    Parameters
    ----------
    text : str
        README text with ``<!-- name:start -->`` / ``<!-- name:end -->`` markers.
    blocks : mapping of str to str
        Generated content by block name (:func:`readme_blocks`).

    Returns
    -------
    str

    Examples
    --------
    >>> readme_with_blocks("a\\n<!-- x:start -->\\nold\\n<!-- x:end -->\\n", {"x": "new\\n"})
    'a\\n<!-- x:start -->\\nnew\\n<!-- x:end -->\\n'
    """
    for name, content in blocks.items():
        pattern = _block_pattern(name)
        if len(pattern.findall(text)) != 1:
            raise ValueError(f"text must contain exactly one block {name!r}")
        text = pattern.sub(lambda m, c=content: m.group(1) + c + m.group(3), text)
    return text


def update_readme(path: Any = None) -> bool:
    """Regenerate the README's marked blocks from the data files (:func:`readme_blocks`).

    Parameters
    ----------
    path : path-like, optional
        The README; defaults to the repository's ``README.md``.

    Returns
    -------
    bool
        Whether the file changed.

    Examples
    --------
    >>> import shutil, tempfile, pathlib
    >>> from wavenb.paper import repo_root
    >>> tmp = pathlib.Path(tempfile.mkdtemp()) / "README.md"
    >>> _ = shutil.copy(repo_root() / "README.md", tmp)
    >>> update_readme(tmp)
    False
    """
    from pathlib import Path

    from .. import io as wio
    from .paths import repo_root

    target = Path(path) if path is not None else repo_root() / "README.md"
    old = target.read_text(encoding="utf-8")
    new = readme_with_blocks(old, readme_blocks())
    if new != old:
        wio.atomic_write_text(target, new)
    return new != old
