"""What Welch's method returns, on average, for a line spectrum with random phases.

An eq. (12) road is a sum of sines at the lines f_n = n v0 / L with uniform random phases; so is
a linear model's response to it, with line powers P_n = S(f_n) df from eq. (11) (df = v0 / L).
Averaged over the phases, the cross terms of the periodogram vanish and a Welch estimate with
window w of N points at sampling rate fs has the expectation

    E[P(f)] = sum_n P_n K(f - f_n),   K(d) = abs(W(d))^2 / (fs sum w_j^2),

W the window's discrete-time Fourier transform (scipy's one-sided density scaling; K integrates
to 1 over one period of d, the images at -f_n left out). This is eq. (11) as the ensembles'
Welch estimate sees it: the same theory, smoothed by the window's main lobe (about +-2 / (N / fs)
for the Hann window). Comparing an ensemble's mean PSD with it instead of with eq. (11) at the
Welch frequencies separates the estimate's resolution from the model's nonlinearity.
"""
from __future__ import annotations

import numpy as np


def _dirichlet(theta: np.ndarray, points: int) -> np.ndarray:
    """sum_{j < points} exp(-i theta j), in closed form (theta = 0 mod 2 pi: ``points``)."""
    half = np.sin(theta / 2)
    small = np.abs(half) < 1e-12
    safe = np.where(small, 1.0, half)
    value = np.where(small, float(points), np.sin(points * theta / 2) / safe)
    return np.exp(-1j * theta * (points - 1) / 2) * value


def hann_kernel(offset_hz, points: int, fs_hz: float) -> np.ndarray:
    """K(d) of the periodic Hann window of ``points`` samples at ``fs_hz`` (scipy's
    ``get_window("hann", points)``, Welch's default): the expected Welch density [1/Hz] of a unit
    power line at frequency offset ``offset_hz`` [Hz]."""
    theta = 2 * np.pi * np.asarray(offset_hz, dtype=float) / fs_hz
    step = 2 * np.pi / points
    w = 0.5 * _dirichlet(theta, points) - 0.25 * _dirichlet(theta - step, points) - 0.25 * _dirichlet(theta + step, points)
    power = np.sum((0.5 - 0.5 * np.cos(step * np.arange(points))) ** 2)     # the window's sum of squares
    return np.abs(w) ** 2 / (fs_hz * power)


def expected_welch_psd(frequencies_hz, line_frequencies_hz, line_powers, points: int, fs_hz: float) -> np.ndarray:
    """E[P(f)] at ``frequencies_hz`` [Hz] of Welch's estimate (Hann, ``points`` per segment, rate
    ``fs_hz``) of a sum of sines with random phases at ``line_frequencies_hz`` with mean powers
    ``line_powers`` (amplitude^2 / 2 each, in the signal's unit squared): shape (lines,), or
    (signals, lines) for several signals on the same lines (then (signals, frequencies))."""
    f = np.asarray(frequencies_hz, dtype=float)
    fn = np.asarray(line_frequencies_hz, dtype=float)
    kernel = hann_kernel(f[:, None] - fn[None, :], points, fs_hz)          # frequencies x lines
    return np.asarray(line_powers, dtype=float) @ kernel.T
