"""Two correlated road tracks (full car): the left-right coherence of an isotropic road and the
two-track synthesis of eq. (12), checked against independent computations."""
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy import integrate, special
from scipy.signal import csd, welch

from exudyn_models.model.parameters import ParameterError
from exudyn_models.roads.coherence import isotropic_cross_spectral_ratio, power_law_cross_spectral_ratio
from exudyn_models.roads.random import (
    N1,
    N2,
    OMEGA_REF_RAD_M,
    cross_spectral_ratio,
    spectral_density,
    synthesise_profile,
    synthesise_two_tracks,
    track_cross_density,
)

B = 1.5      # a car's track width [m]


def test_left_track_is_the_single_track_sample_bit_for_bit():
    for seed in (0, 7, 12345):
        t, x, phi = synthesise_profile(4e-6, 25.0, 800.0, 25.0, 0.002, seed=seed)
        t2, left, right, phases = synthesise_two_tracks(4e-6, 25.0, 800.0, 25.0, 0.002, B, seed=seed)
        np.testing.assert_array_equal(t2, t)
        np.testing.assert_array_equal(left, x)
        np.testing.assert_array_equal(phases[0], phi)
        assert phases.shape == (2, len(phi)) and not np.allclose(right, left)
        again = synthesise_two_tracks(4e-6, 25.0, 800.0, 25.0, 0.002, B, phases=phases)
        np.testing.assert_array_equal(again[2], right)
    # rho = 1 gives two identical tracks, rho = 0 a right track with the phases phi2 alone
    _, left, right, phases = synthesise_two_tracks(4e-6, 25.0, 800.0, 25.0, 0.002, B, seed=3,
                                                   coherence=lambda w, b: np.ones_like(w))
    np.testing.assert_allclose(right, left, atol=1e-15)
    _, _, right0, _ = synthesise_two_tracks(4e-6, 25.0, 800.0, 25.0, 0.002, B, phases=phases,
                                            coherence=lambda w, b: np.zeros_like(w))
    np.testing.assert_array_equal(right0, synthesise_profile(4e-6, 25.0, 800.0, 25.0, 0.002, phases=phases[1])[1])


def _welch_ensemble(coherence, seeds):
    """Welch auto- and cross-spectra of x_L, x_R summed over independent samples (one-sided, per Hz)."""
    sg, v0, L, fmax, dt = 16e-6, 20.0, 4000.0, 20.0, 0.01
    pll = prr = plr = 0.0
    for seed in seeds:
        _, left, right, _ = synthesise_two_tracks(sg, v0, L, fmax, dt, B, coherence=coherence, seed=seed)
        f, p = welch(left, fs=1 / dt, nperseg=1024)
        pll = pll + p
        prr = prr + welch(right, fs=1 / dt, nperseg=1024)[1]
        plr = plr + csd(left, right, fs=1 / dt, nperseg=1024)[1]
    n = len(seeds)
    band = (f > 0.5) & (f < 15.0)
    auto = 2 * np.pi * spectral_density(2 * np.pi * f[band] / v0, sg) / v0
    cross = track_cross_density(f[band], sg, v0, B, coherence)
    return f[band], pll[band] / n, prr[band] / n, plr[band] / n, auto, cross


def _bands(x, width=8):
    m = len(x) // width * width
    return x[:m].reshape(-1, width).mean(axis=1)


def test_generated_tracks_reproduce_the_model_auto_and_cross_spectra_and_coherence():
    # 64 samples of 200 s, Welch segments of 10.24 s with half overlap: 64 x 38 segments, about
    # 2300 independent averages per bin (Hann, 50 % overlap: factor 1.06); a band of 8 adjacent
    # Hann bins (correlation 0.44 between neighbours) is worth about 4.4 bins, so about 10000
    # averages. The scatter of a band's normalised cross-spectrum (Re C - rho G) / G is then
    # sqrt((1 + rho^2) / (2 x 10000)) <= 0.010, of its quadrature part <= 0.007 and of an
    # auto-spectrum ratio sqrt(1 / 10000) = 0.010 (for 16 samples the measured cross scatter was
    # 0.015 against 0.014 predicted); the bounds are 3.5 of these. Over 0.5..15 Hz Omega B runs
    # 0.24..7 and the model rho from 0.86 to 0.002.
    f, pll, prr, plr, auto, cross = _welch_ensemble("isotropic", range(64))
    rho_model = cross / auto
    assert rho_model.max() > 0.8 and rho_model.min() < 0.01
    assert np.all(np.abs(_bands(pll / auto) - 1) < 0.035) and np.all(np.abs(_bands(prr / auto) - 1) < 0.035)
    norm = np.sqrt(pll * prr)
    estimate = _bands(plr.real / norm)
    assert np.max(np.abs(_bands((plr.real - cross) / norm))) < 0.035
    assert np.max(np.abs(_bands(plr.imag / norm))) < 0.035          # G_LR is real: no quadrature spectrum
    # ordinary coherence |G_LR|^2 / (G_L G_R) of the ensemble-averaged spectra against rho^2; its
    # bias (1 - rho^2)^2 / (number of averages) is below 1e-3
    coherence = _bands(np.abs(plr) ** 2 / (pll * prr))
    assert np.max(np.abs(coherence - _bands(rho_model**2))) < 0.035
    # the estimate resolves the model: where the single-slope w = 2 form differs from the
    # isotropic rho of eq. (10) by more than 0.05 (2.5..7 Hz, up to 0.085), it is closer to eq. (10)
    alt = _bands(cross_spectral_ratio(2 * np.pi * f / 20.0, B, "power-law"))
    iso = _bands(rho_model)
    gap = np.abs(alt - iso) > 0.05
    assert gap.sum() >= 3 and np.all(np.abs(estimate - iso)[gap] < np.abs(estimate - alt)[gap])


def test_a_negative_constant_cross_spectral_ratio_is_reproduced():
    f, pll, prr, plr, auto, cross = _welch_ensemble(lambda w, b: np.full_like(w, -0.6), range(4))
    np.testing.assert_allclose(cross, -0.6 * auto)
    # 4 samples: about 500 averages per band, scatter sqrt((1 + 0.36) / 1000) = 0.037
    assert np.max(np.abs(_bands(plr.real / np.sqrt(pll * prr)) + 0.6)) < 0.12


def test_power_law_form_matches_the_bessel_closed_forms():
    x = np.array([1e-3, 0.1, 0.5, 1.0, 2.0, 5.0, 20.0])
    # w = 2 (ISO 8608 waviness): rho = x K1(x); w = 1: e^-x; w = 3: (1 + x) e^-x
    np.testing.assert_allclose(power_law_cross_spectral_ratio(x / B, B), x * special.k1(x), rtol=1e-12, atol=1e-300)
    np.testing.assert_allclose(power_law_cross_spectral_ratio(x / B, B, 1.0), np.exp(-x), rtol=1e-12)
    np.testing.assert_allclose(power_law_cross_spectral_ratio(x / B, B, 3.0), (1 + x) * np.exp(-x), rtol=1e-12)
    # the two-slope form with equal slopes is the single law, and above Omega_ref it is the n2 law
    np.testing.assert_allclose(isotropic_cross_spectral_ratio(x / B, B, 2.0, 2.0, 1.0), x * special.k1(x), rtol=1e-9)
    omega = np.array([1.0, 1.5, 4.0, 30.0])
    np.testing.assert_allclose(cross_spectral_ratio(omega, B), power_law_cross_spectral_ratio(omega, B, N2), rtol=1e-14)


def _two_d_spectrum(k):
    """S2(k) of an isotropic surface whose tracks have eq. (10) with G(Omega_ref = 1) = 1, by the
    inverse Abel transform S2 = -(1/pi) int_k^inf S'(u) / sqrt(u^2 - k^2) du of the two-sided
    S = G / 2, in closed form with incomplete beta functions (u = k / sqrt(s))."""
    total = 0.0
    for n, below in ((N1, True), (N2, False)):
        a = (n + 1) / 2
        full = n / (2 * np.pi) * k ** (-n - 1) * 0.5 * special.beta(a, 0.5)
        part = special.betainc(a, 0.5, min(k * k, 1.0))           # the share of u > Omega_ref
        total += full * ((1 - part) if below else part)
    return total


@pytest.mark.parametrize("width", [B, 10.0])
def test_isotropic_ratio_against_the_two_dimensional_spectrum(width):
    # Independent route (Dodds and Robson): the 2-D spectrum S2 from the track spectrum, then the
    # track spectrum S = 2 int S2(sqrt(Omega^2 + kappa^2)) dkappa (closing the loop) and the
    # cross-spectrum S_LR = 2 int S2(...) cos(kappa B) dkappa, by quadrature (QAWF for the cosine).
    assert OMEGA_REF_RAD_M == 1.0
    for omega in (0.02, 0.2, 0.5, 0.9, 1.0, 1.5, 4.0):
        s2 = lambda kappa: _two_d_spectrum(math.hypot(omega, kappa))   # noqa: E731
        track = 2 * integrate.quad(s2, 0, np.inf, limit=500)[0]
        assert track == pytest.approx(spectral_density(omega, 1.0) / 2, rel=1e-7)
        cross = 2 * integrate.quad(s2, 0, np.inf, weight="cos", wvar=width, limlst=200)[0]
        assert cross / track == pytest.approx(float(cross_spectral_ratio(omega, width)), abs=1e-7)


def _correlation_route(length_m, width, omega_max=200.0, nfft=2**21, ns=2**15):
    """rho at the harmonics k 2 pi / L from R_LR(s) = R(sqrt(s^2 + B^2)) (the isotropic 2-D
    correlation), with R(r) of the track whose spectrum eq. (10) is cut off below the fundamental
    2 pi / L (and above omega_max): R by one inverse FFT, R_LR on one period by interpolation,
    its cosine coefficients by one FFT."""
    d = 2 * np.pi / length_m
    k = np.arange(1, int(omega_max / d) + 1)
    variance = spectral_density(k * d, 1.0) * d
    lines = np.zeros(nfft // 2 + 1)
    lines[k] = variance
    r_grid = np.arange(nfft + 1) * (length_m / nfft)
    corr = np.fft.irfft(lines, nfft) * nfft / 2
    s = (np.arange(ns) - ns // 2) * (length_m / ns)
    cross = np.interp(np.hypot(s, width), r_grid, np.append(corr, corr[0]))
    coeff = np.fft.rfft(np.fft.ifftshift(cross)).real * 2 / ns
    return k[: len(coeff) - 1] * d, coeff[1: len(k) + 1] / variance[: len(coeff) - 1]


def test_isotropic_ratio_is_insensitive_to_the_low_frequency_cutoff():
    # eq. (10) with n1 = 2 has no correlation function without a cutoff; cut off at the
    # fundamental of two synthesis lengths, the correlation route gives the same rho as the
    # cutoff-free spectral route (C1) at every harmonic from 0.05 to 3 rad/m
    for length in (250.0, 1000.0):
        omega, rho = _correlation_route(length, B)
        keep = (omega >= 0.05) & (omega <= 3.0)
        assert np.max(np.abs(rho[keep] - cross_spectral_ratio(omega[keep], B))) < 1e-3


def test_limits_of_the_cross_spectral_ratio():
    omega = np.geomspace(1e-6, 50.0, 400)
    for model in ("isotropic", "power-law"):
        rho = cross_spectral_ratio(omega, B, model)
        assert np.all(np.diff(rho) <= 1e-12) and rho[0] > 1 - 1e-8 and rho[-1] < 1e-20   # 1 at Omega B -> 0, 0 far above
        assert float(cross_spectral_ratio(5.0, 1e-9, model)) > 1 - 1e-8                    # B -> 0 at fixed Omega
        assert float(cross_spectral_ratio(0.0, B, model)) == 1.0
    # the smoother single-slope w = 2 road stays more coherent above Omega_ref (eq. (10): w = 1.5 there)
    assert float(cross_spectral_ratio(2.0, B, "power-law")) > float(cross_spectral_ratio(2.0, B))


@settings(max_examples=40, deadline=None)
@example(omega=5e-324, width=1.0)                 # the smallest Omega: no overflow in the quadrature
@given(omega=st.floats(0.0, 100.0), width=st.floats(0.05, 20.0))
def test_cross_spectral_ratio_stays_in_range(omega, width):
    rho = float(cross_spectral_ratio(omega, width))
    assert -6e-3 <= rho <= 1.0
    assert 0.0 <= float(cross_spectral_ratio(omega, width, "power-law")) <= 1.0


@settings(max_examples=30, deadline=None)
@given(width=st.one_of(st.floats(max_value=0.0), st.sampled_from([math.nan, math.inf, -math.inf]),
                       st.booleans(), st.text(max_size=3), st.none()))
def test_bad_track_widths_are_rejected_with_the_name(width):
    for call in (lambda: cross_spectral_ratio([1.0], width),
                 lambda: power_law_cross_spectral_ratio([1.0], width),
                 lambda: track_cross_density([1.0], 4e-6, 20.0, width),
                 lambda: synthesise_two_tracks(4e-6, 20.0, 400.0, 10.0, 0.01, width, seed=1)):
        with pytest.raises(ParameterError, match=r"track_width_m = .* is out of range: allowed a finite number > 0"):
            call()


@pytest.mark.parametrize("call, message", [
    (lambda: cross_spectral_ratio([1.0, -0.5], B), "omega_rad_m = -0.5 is out of range"),
    (lambda: cross_spectral_ratio([np.nan], B), "omega_rad_m = nan is out of range"),
    (lambda: cross_spectral_ratio([1.0], B, "ammon"), "coherence = 'ammon' is out of range: allowed isotropic, power-law"),
    (lambda: cross_spectral_ratio([1.0], B, lambda w, b: 2 * np.ones_like(w)), "allowed a callable returning finite values in [-1, 1]"),
    (lambda: cross_spectral_ratio([1.0], B, lambda w, b: np.full_like(w, np.nan)), "coherence = "),
    (lambda: power_law_cross_spectral_ratio([1.0], B, waviness=0.0), "waviness = 0.0 is out of range"),
    (lambda: isotropic_cross_spectral_ratio([1.0], B, 2.0, -1.5, 1.0), "n_high = -1.5 is out of range"),
    (lambda: isotropic_cross_spectral_ratio([1.0], B, 1.5, 2.0, 1.0), "n_low = 1.5 is out of range: allowed >= n_high = 2.0"),
    (lambda: track_cross_density([0.0, 1.0], 4e-6, 20.0, B), "frequency_hz = [0.0, 1.0] is out of range"),
    (lambda: track_cross_density([1.0], 4e-6, 0.0, B), "speed_m_s = 0.0 is out of range"),
    (lambda: synthesise_two_tracks(4e-6, 20.0, 400.0, 10.0, 0.01, B, phases=np.zeros((2, 3))),
     "phases of shape (2, 3) is out of range: allowed shape (2, 200)"),
])
def test_hostile_inputs_give_clear_errors(call, message):
    with pytest.raises(ParameterError) as err:
        call()
    assert message in str(err.value)
