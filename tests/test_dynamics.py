"""Period detection, the 0-1 test and the extrapolation of a settling sequence, on constructed sequences."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from postprocess.measures.dynamics import detect_period, extrapolate_fixed_point, zero_one_test


@pytest.mark.parametrize("n", [1, 3, 17])
def test_period_of_constructed_cycles(n):
    rng = np.random.default_rng(1)
    cycle = rng.normal(size=(n, 2))
    samples = np.tile(cycle, (200 // n + 3, 1))[:200]
    period, mismatch = detect_period(samples)
    assert period == n and mismatch < 1e-12


def test_no_period_for_a_two_tone_signal_and_its_measure():
    k = np.arange(400)
    samples = np.column_stack([np.sin(2 * np.pi * 0.1234 * k), np.cos(2 * np.pi * 0.1234 * np.sqrt(2) * k)])
    period, mismatch = detect_period(samples)
    assert period is None and mismatch > 1e-3


def test_zero_one_test_separates_chaos_from_quasi_periodicity():
    x = np.empty(3000)
    x[0] = 0.3
    for i in range(1, len(x)):
        x[i] = 3.97 * x[i - 1] * (1 - x[i - 1])           # logistic map, chaotic
    k = np.arange(3000)
    quasi = np.sin(2 * np.pi * k * (np.sqrt(5) - 1) / 2) + 0.5 * np.sin(2 * np.pi * k * np.sqrt(2) / 7)
    periodic = np.tile([0.1, 0.7, 0.4], 1000)
    assert zero_one_test(x[500:]) > 0.9
    assert zero_one_test(quasi) < 0.2
    assert zero_one_test(periodic) < 0.2


def test_extrapolation_finds_the_fixed_point_and_the_multipliers_of_a_linear_map():
    """s_{k+1} - s* = M (s_k - s*) with a slow complex pair (|mu| = 0.97) and a real multiplier:
    order 3 removes the whole transient from 5 samples, far from the limit (1e-2 away)."""
    rng = np.random.default_rng(2)
    mu = np.array([0.97 * np.exp(0.4j), 0.97 * np.exp(-0.4j), 0.5])
    V = rng.normal(size=(3, 3))
    real = np.array([[mu[0].real, mu[0].imag, 0], [-mu[0].imag, mu[0].real, 0], [0, 0, 0.5]])
    M = V @ real @ np.linalg.inv(V)
    fixed = np.array([1.0, -2.0, 0.5])
    s = [fixed + rng.normal(size=3)]
    for _ in range(4):
        s.append(fixed + M @ (s[-1] - fixed))
    limit, multipliers = extrapolate_fixed_point(np.array(s))
    assert np.max(np.abs(s[-1] - fixed)) > 1e-2
    np.testing.assert_allclose(limit, fixed, atol=1e-10)
    np.testing.assert_allclose(np.sort_complex(multipliers), np.sort_complex(mu), atol=1e-10)


def test_no_extrapolated_limit_with_a_multiplier_one():
    """A drift along a constant direction (multiplier 1) has no limit."""
    s = np.outer(np.arange(4.0), [1.0, 2.0])
    limit, multipliers = extrapolate_fixed_point(s[:3])
    assert limit is None and np.allclose(multipliers, 1.0)


def _detect_period_by_loop(samples, max_period, tolerance, scale):
    """The definition of detect_period, one n after the other."""
    z = samples / np.maximum(scale, 1e-9 * np.maximum(np.abs(samples).max(axis=0), 1e-12))
    best = np.inf
    for n in range(1, max_period + 1):
        if len(z) < 3 * n:
            break
        mismatch = float(np.max(np.abs(z[-2 * n:] - z[-3 * n:-n])))
        if mismatch < tolerance:
            return (None if best < 10 * tolerance else n), mismatch
        best = min(best, mismatch)
    return None, best


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 95), st.integers(1, 9), st.integers(1, 30), st.floats(1e-8, 1e-1),
       st.integers(0, 2**32 - 1), st.sampled_from(["noise", "periodic", "settling"]))
def test_detect_period_is_its_definition(count, dim, max_period, tolerance, seed, kind):
    """Every n at once gives what checking n = 1, 2, ... in turn gives, bit for bit: periodic
    sequences, sequences settling onto one (the ambiguity rule) and noise."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 12))
    base = rng.normal(size=(n, dim))
    s = base[np.arange(count) % n]
    if kind == "settling":
        s = s + rng.normal(size=dim) * 0.7 ** np.arange(count)[:, None]
    elif kind == "noise":
        s = rng.normal(size=(count, dim))
    scale = np.ptp(s, axis=0) * rng.uniform(0.5, 2.0, dim)
    assert detect_period(s, max_period, tolerance, scale) == _detect_period_by_loop(s, max_period, tolerance, scale)
