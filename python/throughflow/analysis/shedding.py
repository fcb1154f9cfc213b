"""The shedding frequency of a periodic wake from a lift-coefficient history (issue 6).

Two independent estimates, so that a disagreement flags a signal that is not yet periodic:

* :func:`spectral_frequency`: the peak of the Hann-windowed, zero-padded FFT of the
  resampled signal, refined by a parabola through the log-magnitudes of the peak bin and its
  neighbours (scipy.fft);
* :func:`crossing_frequency`: upward crossings of the mean, located by linear interpolation
  and counted with a hysteresis of a fraction of the amplitude, so that noise near zero adds
  no crossings; the frequency is (crossings - 1) over the time between the first and the last.

:func:`shedding` combines them into St = f D / U with the number of whole periods and the
mean half peak-to-peak amplitude per period.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import fft

# Hysteresis of the crossing count, as a fraction of the signal's RMS about its mean.
HYSTERESIS = 0.5
# Zero padding of the FFT (the parabolic refinement does the rest).
PAD_FACTOR = 8


def _uniform(t: np.ndarray, signal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The signal resampled on a uniform grid of the median spacing (outputs may be uneven)."""
    t = np.asarray(t, dtype=float)
    signal = np.asarray(signal, dtype=float)
    if t.ndim != 1 or t.shape != signal.shape or len(t) < 8:
        raise ValueError("t and signal must be 1-D arrays of the same length, at least 8")
    if np.any(np.diff(t) <= 0):
        raise ValueError("t must increase strictly")
    step = float(np.median(np.diff(t)))
    grid = np.arange(t[0], t[-1] + 0.5 * step, step)
    return grid, np.interp(grid, t, signal)


def spectral_frequency(t: np.ndarray, signal: np.ndarray) -> float:
    """The dominant frequency of ``signal(t)`` (mean removed), in 1 / units of t."""
    grid, values = _uniform(t, signal)
    step = grid[1] - grid[0]
    values = (values - values.mean()) * np.hanning(len(values))
    n = PAD_FACTOR * len(values)
    magnitude = np.abs(fft.rfft(values, n))
    k = int(np.argmax(magnitude[1:])) + 1  # skip the zero frequency
    if 1 <= k < len(magnitude) - 1:
        a, b, c = np.log(magnitude[k - 1:k + 2] + 1e-300)
        offset = 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c != 0 else 0.0
    else:
        offset = 0.0
    return (k + offset) / (n * step)


def upward_crossings(t: np.ndarray, signal: np.ndarray) -> np.ndarray:
    """Times at which ``signal`` rises through its mean, one per period (with hysteresis)."""
    t = np.asarray(t, dtype=float)
    centred = np.asarray(signal, dtype=float) - np.mean(signal)
    band = HYSTERESIS * float(np.sqrt(np.mean(centred ** 2)))
    times = []
    armed = False  # set once the signal has been below -band since the last crossing
    for i in range(1, len(t)):
        if centred[i - 1] < -band:
            armed = True
        if armed and centred[i - 1] < 0.0 <= centred[i]:
            fraction = -centred[i - 1] / (centred[i] - centred[i - 1])
            times.append(t[i - 1] + fraction * (t[i] - t[i - 1]))
            armed = False
    return np.array(times)


def crossing_frequency(t: np.ndarray, signal: np.ndarray) -> float:
    crossings = upward_crossings(t, signal)
    if len(crossings) < 2:
        return float("nan")
    return (len(crossings) - 1) / (crossings[-1] - crossings[0])


@dataclass(frozen=True)
class Shedding:
    strouhal: float  # from the spectral peak
    strouhal_crossings: float  # from the mean crossings (a check on periodicity)
    n_periods: int  # whole periods between the first and the last upward crossing
    amplitude: float  # mean over those periods of (max - min) / 2


def shedding(t: np.ndarray, cl: np.ndarray, diameter: float, velocity: float) -> Shedding:
    """St = f D / U of the lift history ``cl(t)`` (pass the periodic part only)."""
    crossings = upward_crossings(t, cl)
    t = np.asarray(t, dtype=float)
    cl = np.asarray(cl, dtype=float)
    amplitudes = [0.5 * (cl[(t >= a) & (t < b)].max() - cl[(t >= a) & (t < b)].min())
                  for a, b in zip(crossings[:-1], crossings[1:], strict=True)]
    scale = diameter / velocity
    return Shedding(
        strouhal=spectral_frequency(t, cl) * scale,
        strouhal_crossings=crossing_frequency(t, cl) * scale,
        n_periods=max(0, len(crossings) - 1),
        amplitude=float(np.mean(amplitudes)) if amplitudes else float("nan"),
    )
