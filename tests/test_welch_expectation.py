"""The expected Welch estimate of a random-phase line spectrum, against scipy's own Welch
estimate averaged over many phase draws, and against Parseval."""
import numpy as np
from scipy.signal import get_window, welch

from exudyn_models.analyses.welch_expectation import expected_welch_psd, hann_kernel


def test_kernel_is_the_hann_window_transform_and_integrates_to_one():
    points, fs = 256, 100.0
    w = get_window("hann", points)
    offsets = np.array([0.0, 0.1, 0.39, 1.7, 12.0])
    direct = np.abs(np.exp(-2j * np.pi * np.outer(offsets, np.arange(points)) / fs) @ w) ** 2 / (fs * np.sum(w ** 2))
    np.testing.assert_allclose(hann_kernel(offsets, points, fs), direct, rtol=1e-10, atol=1e-14)
    grid = np.linspace(-fs / 2, fs / 2, 200001)
    np.testing.assert_allclose(np.trapezoid(hann_kernel(grid, points, fs), grid), 1.0, rtol=1e-6)


def test_mean_of_welch_over_phase_draws_matches_the_expectation():
    rng = np.random.default_rng(3)
    fs, record_s, points = 64.0, 30.0, 128             # lines 1/30 Hz apart, segments of 2 s
    t = np.arange(int(record_s * fs)) / fs
    fn = np.arange(1, 400) / record_s
    amplitude = 1.0 / (1.0 + (fn - 3.0) ** 2)          # a resonance-like line spectrum at 3 Hz
    draws = []
    for _ in range(400):
        phases = rng.uniform(0, 2 * np.pi, fn.size)
        x = (amplitude[:, None] * np.sin(2 * np.pi * fn[:, None] * t + phases[:, None])).sum(axis=0)
        f, p = welch(x, fs=fs, nperseg=points)
        draws.append(p)
    mean = np.mean(draws, axis=0)
    band = (f >= 0.5) & (f <= 10.0)
    expected = expected_welch_psd(f[band], fn, amplitude ** 2 / 2, points, fs)
    # 400 draws of 28 segments: the estimate's relative standard error is about 1 / sqrt(400 x 14)
    np.testing.assert_allclose(mean[band], expected, rtol=0.06)
    assert abs(np.median(mean[band] / expected) - 1) < 0.01
