"""HIC against closed forms: constant acceleration and a half-sine pulse."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from postprocess.measures.injury import head_injury_criterion

G = 9.81


def test_constant_acceleration():
    # a = A g for 100 ms: every 15-ms window gives 0.015 A^2.5, the maximum
    t = np.arange(0, 0.1 + 1e-12, 1e-4)
    hic, (t1, t2) = head_injury_criterion(t, np.full_like(t, 40 * G))
    assert hic == pytest.approx(0.015 * 40**2.5, rel=1e-9)
    assert t2 - t1 == pytest.approx(0.015)


@pytest.mark.parametrize("duration_s", [0.010, 0.030])
def test_half_sine_pulse(duration_s):
    # a = A g sin(pi t / T) on [0, T]; the best window is centred, w = 2 T x / pi, where
    # tan x = 5 x / 3 (dHIC/dx = 0); HIC = (2 T / pi) A^2.5 sin(x)^2.5 / x^1.5. A window limited
    # to 15 ms takes x = pi w / (2 T) with w = 15 ms when the optimum is longer.
    A, T = 60.0, duration_s
    x = brentq(lambda x: math.tan(x) - 5 * x / 3, 0.5, 1.5)
    if 2 * T * x / math.pi > 0.015:
        x = math.pi * 0.015 / (2 * T)
    expected = 2 * T / math.pi * A**2.5 * math.sin(x) ** 2.5 / x**1.5
    dt = 1e-5
    t = np.arange(0, 0.08, dt)
    a = np.where(t <= T, A * G * np.sin(np.pi * np.clip(t, 0, T) / T), 0.0)
    hic, (t1, t2) = head_injury_criterion(t, a)
    assert hic == pytest.approx(expected, rel=2e-4)
    assert (t1 + t2) / 2 == pytest.approx(T / 2, abs=2 * dt)


def test_sign_and_validation():
    t = np.linspace(0, 0.05, 501)
    hic_up, _ = head_injury_criterion(t, 30 * G * np.sin(np.pi * t / 0.05))
    hic_down, _ = head_injury_criterion(t, -30 * G * np.sin(np.pi * t / 0.05))
    assert hic_up == pytest.approx(hic_down)
    with pytest.raises(ValueError, match="uniform"):
        head_injury_criterion(np.array([0.0, 0.1, 0.3]), np.ones(3))


def test_ramp_is_asymmetric_and_late():
    # a = A g t / T on [0, T], zero after, record starting at t0 = 100 s. The best window ends at
    # T: mean = A (1 - w / 2T), HIC(w) = w [A (1 - w / 2T)]^2.5, maximal at w = 4 T / 7.
    # The jump to zero at T costs about 2.5 dt / (2 w) in the trapezoidal integral (4e-4 here).
    A, T, t0, dt = 80.0, 0.010, 100.0, 2e-6
    t = t0 + np.arange(0, 0.012, dt)
    a = np.where(t - t0 <= T, A * G * (t - t0) / T, 0.0)
    w = 4 * T / 7
    expected = w * (A * (1 - w / (2 * T))) ** 2.5
    hic, (t1, t2) = head_injury_criterion(t, a)
    assert hic == pytest.approx(expected, rel=1.5e-3)
    assert t2 == pytest.approx(t0 + T, abs=2 * dt) and t2 - t1 == pytest.approx(w, abs=2 * dt)


def test_magnitude_not_signed_mean():
    # a 50 Hz sine: the signed mean over any 15-ms window is small, but HIC uses |a|. The best
    # window spans 3/4 of a period centred on a zero crossing: it holds two three-quarter humps,
    # int |sin| = 2 (1 + cos(pi/4)) / (2 pi) periods, so the mean is 50 g (1 + sqrt(2)/2) / (0.75 pi)
    t = np.linspace(0, 0.05, 5001)
    a = 50 * G * np.sin(2 * np.pi * 50 * t)
    hic, (t1, t2) = head_injury_criterion(t, a)
    mean = 50 * (1 + np.sqrt(2) / 2) / (0.75 * np.pi)
    assert hic == pytest.approx(0.015 * mean**2.5, rel=1e-4)
    assert hic == pytest.approx(head_injury_criterion(t, np.abs(a))[0])
