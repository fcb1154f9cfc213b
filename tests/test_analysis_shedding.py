"""The Strouhal routine on synthetic lift histories with a known frequency."""

import numpy as np
import pytest
from throughflow.analysis.shedding import (
    crossing_frequency,
    shedding,
    spectral_frequency,
    upward_crossings,
)

F = 0.1813  # a St = 0.18-like frequency with D = U = 1


def noisy_lift(seed: int, periods: float = 10.0, noise: float = 0.15, step: float = 0.25):
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, periods / F, step)
    # a mean, a harmonic (as lift has) and white noise of 15% of the amplitude
    cl = (0.02 + 0.3 * np.sin(2 * np.pi * F * t + 0.7) + 0.04 * np.sin(4 * np.pi * F * t)
          + noise * 0.3 * rng.standard_normal(len(t)))
    return t, cl


@pytest.mark.parametrize("seed", range(5))
def test_a_noisy_periodic_lift_gives_its_frequency_within_half_a_percent(seed) -> None:
    t, cl = noisy_lift(seed)
    result = shedding(t, cl, diameter=1.0, velocity=1.0)
    assert result.strouhal == pytest.approx(F, rel=0.005)
    assert result.strouhal_crossings == pytest.approx(F, rel=0.005)
    assert result.n_periods in (9, 10)
    assert result.amplitude == pytest.approx(0.3, rel=0.15)


def test_the_strouhal_number_scales_with_diameter_over_velocity() -> None:
    t, cl = noisy_lift(0)
    # the same signal read as D = 2, U = 4: St = f D / U is half of f
    assert shedding(t, cl, 2.0, 4.0).strouhal == pytest.approx(0.5 * F, rel=0.005)


def test_uneven_output_times_are_resampled() -> None:
    t, cl = noisy_lift(1, noise=0.0)
    keep = np.sort(np.random.default_rng(3).choice(len(t), size=len(t) * 2 // 3, replace=False))
    assert spectral_frequency(t[keep], cl[keep]) == pytest.approx(F, rel=0.005)


def test_noise_near_the_mean_adds_no_crossings() -> None:
    # a fast ripple whose slope beats the signal's near zero: several raw crossings per rise
    t = np.linspace(0.0, 100.0, 8001)
    rippled = np.sin(2 * np.pi * 0.1 * t) + 0.1 * np.sin(2 * np.pi * 7.0 * t)
    raw = np.count_nonzero((rippled[:-1] < 0) & (rippled[1:] >= 0))
    assert raw > 20
    # one per period (the rise at t = 0 comes before any trough and is not counted)
    crossings = upward_crossings(t, rippled)
    assert len(crossings) == 10
    assert np.allclose(np.diff(crossings), 10.0)
    assert crossing_frequency(t, rippled) == pytest.approx(0.1, rel=0.01)


def test_a_constant_signal_has_no_crossings_and_bad_input_is_refused() -> None:
    t = np.linspace(0.0, 10.0, 50)
    assert np.isnan(crossing_frequency(t, np.ones_like(t)))
    with pytest.raises(ValueError, match="increase"):
        spectral_frequency(t[::-1], np.sin(t))
