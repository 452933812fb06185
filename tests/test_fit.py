"""Tests of the power-law fits (wavenb.fit, eqs. 37–38)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wavenb import PowerLaw, fit_power_law
from wavenb.control import PowerLawFit, fit_power_law_array, round_exponent

OMEGA = 2 * np.pi * np.logspace(0, 4, 500)


def synth(c: float, alpha: float, w: np.ndarray = OMEGA) -> np.ndarray:
    return c * (1j * w) ** alpha


@pytest.mark.parametrize(
    ("c", "alpha"),
    [
        (5.0e-4, -1.5),
        (1.0e-3, -1.5),
        (-2.3e3, 1.5),
        (1.0e-13, 3.0),
        (-4.0e-17, 1.5),
        (0.4, 0.0),
        (-1.0, 0.0),
        (2.0, 0.5),
        (-7.5, -2.0),
    ],
)
@pytest.mark.parametrize("weighting", ["relative", "absolute"])
def test_exact_power_law_recovered(c: float, alpha: float, weighting: str) -> None:
    fit = fit_power_law(OMEGA, synth(c, alpha), (1.0, 1e3), weighting=weighting)  # type: ignore[arg-type]
    assert isinstance(fit, PowerLawFit)
    assert fit.power_law.exponent == pytest.approx(alpha, abs=1e-10)
    assert fit.power_law.coefficient == pytest.approx(c, rel=1e-10)
    assert abs(fit.phase_error) < 1e-10
    assert fit.residual_rms < 1e-10 and fit.residual_max < 1e-10
    assert fit.exponent_stderr < 1e-10
    assert not fit.is_zero
    assert fit.band_hz == (1.0, 1e3)
    f = OMEGA / (2 * np.pi)
    assert fit.n_points == np.count_nonzero((f >= 1.0 * (1 - 1e-12)) & (f <= 1e3 * (1 + 1e-12)))


def test_noisy_power_law() -> None:
    rng = np.random.default_rng(0)
    c, alpha = 1.0e-3, -1.5
    noise = 1 + 0.01 * (rng.normal(size=OMEGA.size) + 1j * rng.normal(size=OMEGA.size))
    fit = fit_power_law(OMEGA, synth(c, alpha) * noise, (1.0, 1e4))
    assert fit.power_law.exponent == pytest.approx(alpha, abs=3e-3)
    assert fit.power_law.coefficient == pytest.approx(c, rel=3e-2)
    assert 0.005 < fit.residual_rms < 0.03
    assert fit.residual_max < 0.06
    assert 0 < fit.exponent_stderr < 1e-3
    # log|H| scatters with σ ≈ 0.01: se ≈ σ / (√n · std(log ω))
    expected = 0.01 / (np.sqrt(OMEGA.size) * np.std(np.log(OMEGA)))
    assert fit.exponent_stderr == pytest.approx(expected, rel=0.2)


def test_complex_coefficient_and_phase_error() -> None:
    c = -2.0 * np.exp(0.1j)
    fit = fit_power_law(OMEGA, c * (1j * OMEGA) ** 1.5, (10.0, 100.0))
    assert fit.complex_coefficient == pytest.approx(c, rel=1e-10)
    assert fit.power_law.coefficient == pytest.approx(c.real, rel=1e-10)
    assert fit.phase_error == pytest.approx(0.1, abs=1e-10)
    assert fit.residual_rms == pytest.approx(abs(1j * np.sin(0.1)) / 1.0, rel=1e-6)


def test_band_restricts_fit() -> None:
    # two regimes: s^-1.5 below 100 Hz, s^0 above
    f = OMEGA / (2 * np.pi)
    H = np.where(f < 100, synth(1.0, -1.5), synth(1.0, 0.0))
    lo = fit_power_law(OMEGA, H, (1.0, 99.0))
    hi = fit_power_law(OMEGA, H, (101.0, 1e4))
    assert lo.power_law.exponent == pytest.approx(-1.5, abs=1e-10)
    assert hi.power_law.exponent == pytest.approx(0.0, abs=1e-10)


def test_zero_entry_flagged() -> None:
    fit = fit_power_law(OMEGA, np.zeros(OMEGA.size), (1.0, 1e3))
    assert fit.is_zero
    assert fit.power_law == PowerLaw(0.0, 0.0)
    assert fit.residual_rms == 0.0
    # an isolated exact zero is left out of the regression
    H = synth(1.0, 1.0)
    H[10] = 0.0
    fit = fit_power_law(OMEGA, H, (1.0, 1e3))
    assert fit.power_law.exponent == pytest.approx(1.0, abs=1e-10)
    assert fit.power_law.coefficient == pytest.approx(1.0, rel=1e-10)
    assert fit.residual_rms > 0
    # fewer than 3 non-zero samples
    H = np.zeros(OMEGA.size, dtype=complex)
    H[[5, 6]] = 1.0
    with pytest.raises(ValueError, match=r"H has fewer than"):
        fit_power_law(OMEGA, H, (1.0, 1e3))
    # rounding residue of an analytically zero entry, flagged with zero_atol
    tiny = 1e-20 * np.cos(OMEGA)
    assert not fit_power_law(OMEGA, tiny, (1.0, 1e3)).is_zero
    assert fit_power_law(OMEGA, tiny, (1.0, 1e3), zero_atol=1e-18).is_zero
    with pytest.raises(ValueError, match=r"zero_atol must be non-negative"):
        fit_power_law(OMEGA, tiny, (1.0, 1e3), zero_atol=-1.0)


# Each bad input is refused by a message that names the argument at fault.
_BAD_INPUT = r"^(H contains|H has|H must be|band|omega contains|omega must be)"


@pytest.mark.parametrize(
    ("omega", "H", "band"),
    [
        (np.array([]), np.array([]), (1.0, 2.0)),
        (OMEGA, synth(1.0, 1.0)[:-1], (1.0, 10.0)),
        (np.where(OMEGA > 100, np.nan, OMEGA), synth(1.0, 1.0), (1.0, 10.0)),
        (OMEGA, np.where(OMEGA > 100, np.inf, synth(1.0, 1.0)), (1.0, 10.0)),
        (-OMEGA, synth(1.0, 1.0), (1.0, 10.0)),
        (OMEGA, synth(1.0, 1.0), (0.5, 10.0)),
        (OMEGA, synth(1.0, 1.0), (1.0, 2e4)),
        (OMEGA, synth(1.0, 1.0), (10.0, 1.0)),
        (OMEGA, synth(1.0, 1.0), (10.0, 10.0)),
        (OMEGA, synth(1.0, 1.0), (10.0, 10.02)),
        (OMEGA, synth(1.0, 1.0), (np.nan, 10.0)),
        (OMEGA, synth(1.0, 1.0), (1.0,)),
        (OMEGA, np.ones((OMEGA.size, 2)), (1.0, 10.0)),
    ],
)
def test_validation_errors(omega: np.ndarray, H: np.ndarray, band: tuple[float, float]) -> None:
    with pytest.raises(ValueError, match=_BAD_INPUT):
        fit_power_law(omega, H, band)


def test_weighting_validation() -> None:
    with pytest.raises(ValueError, match=r"weighting must be"):
        fit_power_law(OMEGA, synth(1.0, 1.0), (1.0, 10.0), weighting="l1")  # type: ignore[arg-type]


def test_band_edges_are_inclusive() -> None:
    w = 2 * np.pi * np.array([1.0, 2.0, 3.0])
    fit = fit_power_law(w, synth(3.0, 2.0, w), (1.0, 3.0))
    assert fit.n_points == 3
    assert fit.power_law.coefficient == pytest.approx(3.0, rel=1e-12)


def test_power_law_evaluation_principal_branch() -> None:
    w = np.array([0.5, 1.0, 10.0])
    p = PowerLaw(2.0, 1.5)
    np.testing.assert_allclose(p(1j * w), 2.0 * w**1.5 * np.exp(1j * 0.75 * np.pi), rtol=1e-14)
    np.testing.assert_allclose(PowerLaw(1.0, -1.5)(1j * w), w**-1.5 * np.exp(-0.75j * np.pi))
    np.testing.assert_array_equal(PowerLaw(0.0, 0.0)(1j * w), 0)
    assert p(1j * np.ones((2, 3))).shape == (2, 3)
    # real s > 0: real result
    assert PowerLaw(3.0, 0.5)(4.0) == pytest.approx(6.0)


def test_json_round_trip() -> None:
    p = PowerLaw(-2.3e3, 1.5)
    text = json.dumps(p.to_json())
    assert json.loads(text) == {"coefficient": -2.3e3, "exponent": 1.5}
    assert PowerLaw.from_json(json.loads(text)) == p
    with pytest.raises(ValueError, match=r"not a power-law entry"):
        PowerLaw.from_json({"coefficient": 1.0})
    fit = fit_power_law(OMEGA, synth(5e-4, -1.5), (1.0, 1e3))
    d = json.loads(json.dumps(fit.to_json()))
    assert PowerLaw.from_json(d) == fit.power_law
    assert d["band_hz"] == [1.0, 1e3] and d["is_zero"] is False


def test_fit_power_law_array_layout() -> None:
    H = np.stack(
        [
            np.stack([synth(1.0, 0.0), synth(2.0, 0.0)], -1),
            np.stack([np.zeros(OMEGA.size), synth(-1.0, 0.0)], -1),
        ],
        -2,
    )
    fits = fit_power_law_array(OMEGA, H, (1.0, 1e3))
    assert len(fits) == 2 and len(fits[0]) == 2
    assert fits[1][0].is_zero
    coeffs = np.array([[f.power_law.coefficient for f in row] for row in fits])
    np.testing.assert_allclose(coeffs, [[1.0, 2.0], [0.0, -1.0]], atol=1e-12)
    single = fit_power_law_array(OMEGA, synth(5e-4, -1.5), (1.0, 1e3))
    assert isinstance(single, PowerLawFit)


def test_round_exponent() -> None:
    n, d = round_exponent(1.4998)
    assert n == 1.5 and d == pytest.approx(2e-4)
    assert round_exponent(-1.52) == (-1.5, pytest.approx(0.02))
    assert round_exponent(2.9, denominator=1) == (3.0, pytest.approx(0.1))
    with pytest.raises(ValueError, match=r"denominator must be a positive integer"):
        round_exponent(1.0, denominator=0)
    with pytest.raises(ValueError, match=r"alpha must be finite"):
        round_exponent(float("nan"))


@settings(max_examples=50, deadline=None)
@given(
    st.floats(min_value=-6, max_value=6),
    st.booleans(),
    st.floats(min_value=-3.0, max_value=3.0),
)
def test_recovery_property(log_c: float, negative: bool, alpha: float) -> None:
    c = (-1.0 if negative else 1.0) * 10.0**log_c
    fit = fit_power_law(OMEGA, synth(c, alpha), (2.0, 5e3))
    assert fit.power_law.exponent == pytest.approx(alpha, abs=1e-10)
    assert fit.power_law.coefficient == pytest.approx(c, rel=1e-9)
