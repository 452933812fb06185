"""The one reproduction report: like-for-like coefficients, one dB metric, four verdicts."""

from __future__ import annotations

import re

import numpy as np
import pytest

from wavenb import io as wio
from wavenb import paper
from wavenb.control.powerlaw import PowerLaw

PRINTED = {n: (paper.printed_law(n), paper.printed_law(n).exponent) for n in paper.COEFFICIENTS}
CLAIMS = paper.FirstFrequencyClaims(np.array([10.0, 900.0]), 8, {"a": 9.0, "b": 5.0},
                                    {"a": 11.1, "b": 100.0})


def report(coefficients=PRINTED, gain=-2300.0, claims=CLAIMS, red=(60.0,), zc=(0.1,), zo=1e-8):
    return {r.item: r for r in paper.reproduction_report(coefficients, gain, claims, red, zc, zo)}


def test_verdict_vocabulary_is_exactly_four_words() -> None:
    assert set(paper.VERDICTS) == {"agrees", "differs", "opposite sign", "not reproduced"}
    assert all(len(rule) > 40 for rule in paper.VERDICTS.values())
    with pytest.raises(ValueError, match="verdict must be one of"):
        paper.ReproductionRow("x", "1", "1", "—", "1", "close", 1.0)


@pytest.mark.parametrize(("text", "half"), [("1.0", 0.05), ("1e-13", 0.5e-13), ("5.0e-4", 0.5e-5),
                                            ("-2.3e3", 50.0), ("40", 5.0), ("8", 0.5),
                                            ("16", 0.5), ("0.4", 0.05)])
def test_half_unit_of_the_printed_digit(text, half) -> None:
    assert paper.half_unit(text) == pytest.approx(half, rel=1e-12, abs=0)


def test_verdict_for_number_rules() -> None:
    assert paper.verdict_for_number(1.04, "1.0") == "agrees"
    assert paper.verdict_for_number(1.06, "1.0") == "differs"
    assert paper.verdict_for_number(-1.0e-13, "1e-13") == "opposite sign"
    assert paper.verdict_for_number(1.4e-13, "1e-13") == "agrees"
    assert paper.verdict_for_number(-2305.2, "-2.3e3") == "agrees"
    assert paper.verdict_for_number(-2351.0, "-2.3e3") == "differs"


def test_printed_coefficients_agree_with_themselves() -> None:
    rows = report()
    for name in paper.COEFFICIENTS:
        assert any(item.endswith(f" {name}") and r.verdict == "agrees" for item, r in rows.items())
    assert rows["eq. (39) P"].verdict == "agrees"


@pytest.mark.parametrize(("name", "coefficient", "verdict"),
                         [("V1", 6.5e-4, "differs"), ("S21", -1.0e-13, "opposite sign"),
                          ("J1", 4.0, "differs"), ("S11", 1.049, "agrees")])
def test_a_changed_coefficient_flips_its_verdict(name, coefficient, verdict) -> None:
    changed = dict(PRINTED)
    changed[name] = (PowerLaw(coefficient, PRINTED[name][0].exponent), PRINTED[name][1])
    eq = "38" if name in ("G", "J1", "J2") else "37"
    row = report(changed)[f"eq. ({eq}) {name}"]
    assert row.verdict == verdict
    assert row.value == coefficient
    assert float(row.ratio) == pytest.approx(coefficient / PRINTED[name][0].coefficient, rel=1e-3)


def test_changed_gain_flips_eq39() -> None:
    assert report(gain=-2400.0)["eq. (39) P"].verdict == "differs"
    assert report(gain=2300.0)["eq. (39) P"].verdict == "opposite sign"


def test_dropped_term_metric_by_hand() -> None:
    s = 2j * np.pi * 1e3
    laws = {n: law for n, (law, _) in PRINTED.items()}
    levels = paper.dropped_term_levels(laws)
    # S21 against the largest kept entry of S0, |S12| = 2
    assert levels["S21"] == pytest.approx(20 * np.log10(2.0 / abs(1e-13 * s**3)), rel=1e-12)
    assert levels["V2"] == pytest.approx(
        20 * np.log10(abs(5.0e-4 * s**-1.5) / abs(4.0e-17 * s**1.5)), rel=1e-12)
    with pytest.raises(ValueError, match="f_ref_hz"):
        paper.dropped_term_levels(laws, f_ref_hz=0.0)


def test_dropped_rows_use_the_metric_and_the_40_db_claim() -> None:
    rows = report()
    levels = paper.dropped_term_levels({n: law for n, (law, _) in PRINTED.items()})
    for name in paper.DROPPED:
        row = next(r for item, r in rows.items() if item.startswith(f"dropped {name}"))
        assert row.value == levels[name]
        assert row.verdict == ("agrees" if abs(levels[name] - 40) <= 5 else "differs")
    quiet = dict(PRINTED)
    quiet["S21"] = (PowerLaw(1e-15, 3.0), 3.0)  # 40 dB further down: 78 dB, outside "about 40"
    row = next(r for item, r in report(quiet).items() if item.startswith("dropped S21"))
    assert row.verdict == "differs" and row.value == pytest.approx(78.1, abs=0.1)


def test_first_frequency_not_reproduced_unless_a_candidate_rounds_to_16() -> None:
    rows = report()
    assert {r.verdict for item, r in rows.items() if item.startswith("1st")} == {"not reproduced"}
    hit = paper.FirstFrequencyClaims(CLAIMS.fe_hz, 8, CLAIMS.candidates_hz, {"a": 16.3, "b": 100.0})
    verdicts = {item: r.verdict for item, r in report(claims=hit).items() if item.startswith("1st")}
    assert verdicts == {"1st natural frequency vs a": "agrees",
                        "1st natural frequency vs b": "differs"}
    assert report(claims=paper.FirstFrequencyClaims(CLAIMS.fe_hz, 7, {}, {}))[
        "natural frequencies below 1 kHz"].verdict == "differs"


def test_damping_tests() -> None:
    rows = report(red=(15.0, 60.0), zc=(1e-7,), zo=1e-8)
    key = "reduction at the open-loop peak frequencies below 1 kHz (test: all > 20 dB)"
    assert rows[key].verdict == "differs"
    both = {r.item: r for r in paper.reproduction_report(
        PRINTED, -2300.0, CLAIMS, (30.0, 60.0), (0.1,), 1e-8, peak_to_peak_db=(25.0, 50.0))}
    assert both[key].ours == "30–60 dB (peak to peak 25–50 dB)" and both[key].verdict == "agrees"
    assert rows["closed-loop ζ below 1 kHz (test: all > 100 × open-loop ζ)"].verdict == "differs"


def test_fixed_exponent_fit_is_like_for_like() -> None:
    f = np.geomspace(1.0, 900.0, 400)
    s = 2j * np.pi * f
    h = 6.5e-4 * s**-1.49  # a slightly different exponent than printed
    law, free = paper.fixed_exponent_fit(f, {"V1": h}, (1.0, 900.0))["V1"]
    assert law.exponent == -1.5 and free == pytest.approx(-1.49, abs=1e-9)
    expected = np.sum(np.conj(s**-1.5) * h / abs(h) ** 2) / np.sum(abs(s**-1.5) ** 2 / abs(h) ** 2)
    assert law.coefficient == pytest.approx(expected.real, rel=1e-12)
    with pytest.raises(ValueError, match="not a printed coefficient"):
        paper.fixed_exponent_fit(f, {"X": h}, (1.0, 900.0))


def test_stored_report_matches_the_data() -> None:
    """data/reproduction_report.md carries the like-for-like coefficients of the stored data."""
    data = wio.read_csv(paper.data_path("fig5_scattering.csv"))
    band = tuple(wio.read_json(paper.data_path("model.json"))["fit"]["band_hz"])
    entries = {n: data[f"{n}_re"] + 1j * data[f"{n}_im"] for n in paper.COEFFICIENTS}
    fitted = paper.fixed_exponent_fit(data["freq_hz"], entries, band)
    table = paper.data_path("reproduction_report.md").read_text(encoding="utf-8")
    stored = {m.group(1): m.group(2) for m in
              re.finditer(r"^\| eq\. \(3[78]\) (\w+) \| [^|]+ \| ([^|]+) \|", table, flags=re.M)}
    assert set(stored) == set(paper.COEFFICIENTS)
    for name, (law, _) in fitted.items():
        assert stored[name].strip() == f"{law.coefficient:.4g} s^{law.exponent:g}"
    levels = paper.dropped_term_levels({n: law for n, (law, _) in fitted.items()})
    for name, db in levels.items():
        assert re.search(rf"^\| dropped {name}: .*\| {db:.1f} dB \|", table, flags=re.M)
