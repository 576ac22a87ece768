"""ISO 2631-5:2004 z axis (postprocess.iso2631.part5): the network against a naive scalar evaluation
of the standard's equations, its physics, the resampling, the peak rule and the dose algebra
against hand calculation, and the input errors."""
import math

import numpy as np
import pytest
from scipy.signal import butter, resample_poly, sosfilt

from postprocess.iso2631.part5 import (
    LUMBAR_SAMPLING_HZ,
    acceleration_dose_z,
    compression_dose_mpa,
    daily_dose,
    health_assessment,
    lumbar_response_z,
    response_peaks_z,
    risk_factor,
)

# ISO 2631-5:2004 Annex A, z axis, as published in Project Chrono src/chrono/utils/ChFilters.cpp
# (ChISO2631_5_Wz::m_w, m_W), typed here separately from the module's copy. W_IN[k-1][j-1] = w_kj.
W_IN = [[0.00130, 0.01841, -0.00336, 0.01471, 0.00174, 0.00137, 0.00145],
        [-0.00646, -0.00565, -0.00539, 0.01544, -0.00542, 0.00381, 0.00497],
        [-0.00091, -0.02073, 0.00708, -0.00091, 0.00255, -0.00216, 0.01001],
        [0.00898, -0.02626, 0.00438, -0.00595, -0.00774, -0.00034, 0.0128],
        [0.00201, 0.00579, 0.00330, -0.00065, -0.00459, -0.00417, -0.00468],
        [0.00158, 0.00859, 0.00166, 0.00490, -0.00546, 0.00057, -0.00797],
        [0.00361, 0.00490, 0.00452, 0.00079, -0.00604, -0.00638, -0.00529],
        [0.00167, -0.00098, 0.00743, 0.00795, -0.01095, 0.00627, -0.00341],
        [-0.00078, -0.00261, 0.00771, 0.00600, -0.00908, 0.00504, 0.00135],
        [-0.00405, -0.00210, 0.00520, 0.00176, -0.00465, -0.00198, 0.00451],
        [-0.00563, 0.00218, -0.00105, 0.00195, 0.00296, -0.00190, 0.00306],
        [-0.00372, 0.00037, -0.00045, -0.00197, 0.00289, -0.00448, 0.00216],
        [-0.31088, -0.95883, -0.67105, 0.14423, 0.04063, 0.07029, 1.03300]]
W_OUT = [57.96539, 52.32773, 49.78227, 53.16885, 56.02619, -27.79550, 72.34446, 21.51959]


def naive_network(a_sz):
    """a_lz(t) = sum_{j=1..7} W_j u_j(t) + W_8,
    u_j(t) = tanh( sum_{k=1..4} w_kj a_lz(t-k) + sum_{k=5..12} w_kj a_sz(t-k+4) + w_13j ),
    one scalar term at a time, with a_sz = a_lz = 0 before t = 0 (the seat at rest)."""
    a_lz = []

    def past(series, i):
        return series[i] if i >= 0 else 0.0

    for t in range(len(a_sz)):
        out = W_OUT[7]
        for j in range(7):
            s = W_IN[12][j]
            for k in range(1, 5):
                s += W_IN[k - 1][j] * past(a_lz, t - k)
            for k in range(5, 13):
                s += W_IN[k - 1][j] * past(a_sz, t - k + 4)
            out += W_OUT[j] * math.tanh(s)
        a_lz.append(out)
    return np.array(a_lz)


FS = LUMBAR_SAMPLING_HZ
T = np.arange(0.0, 10.0, 1.0 / FS)


def sine(t, amplitude=2.0, f=4.0):
    return amplitude * np.sin(2 * np.pi * f * t)


def shock_train(t, amplitude=10.0, width_s=0.02, period_s=1.0):
    """Half-sine pulses of ``amplitude`` [m/s^2] and ``width_s``, one every ``period_s``."""
    phase = t % period_s
    return np.where(phase < width_s, amplitude * np.sin(np.pi * phase / width_s), 0.0)


def band_limited_noise(n, fs, rms=1.5, corner_hz=20.0, seed=0):
    x = sosfilt(butter(4, corner_hz, fs=fs, output="sos"), np.random.default_rng(seed).normal(size=n))
    return rms * x / np.sqrt(np.mean(x**2))


@pytest.mark.parametrize("signal", [sine(T), shock_train(T), band_limited_noise(T.size, FS)],
                         ids=["sine 2 m/s2 4 Hz", "half-sine shocks 10 m/s2 20 ms", "band-limited noise"])
def test_network_matches_naive_evaluation_of_the_standard_equations(signal):
    t, a_lz = lumbar_response_z(signal, FS)
    assert a_lz.shape == signal.shape
    np.testing.assert_allclose(t, np.arange(signal.size) / FS, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a_lz, naive_network(signal), rtol=1e-12, atol=1e-10)


def test_first_samples_by_hand():
    """At rest the first output is sum W_j tanh(w_13j) + W_8; an input is seen one sample later."""
    at_rest = sum(W_OUT[j] * math.tanh(W_IN[12][j]) for j in range(7)) + W_OUT[7]
    assert at_rest == pytest.approx(-0.0015430, abs=1e-7)
    impulse = np.zeros(8)
    impulse[3] = 5.0
    _, quiet = lumbar_response_z(np.zeros(8), FS)
    _, kicked = lumbar_response_z(impulse, FS)
    assert quiet[0] == pytest.approx(at_rest, abs=1e-12)
    np.testing.assert_array_equal(kicked[:4], quiet[:4])                 # a_sz(3) not yet seen at t = 3
    y3 = quiet[3]
    by_hand = sum(W_OUT[j] * math.tanh(W_IN[12][j] + W_IN[0][j] * y3 + W_IN[1][j] * quiet[2] + W_IN[2][j] * quiet[1]
                                       + W_IN[3][j] * quiet[0] + W_IN[4][j] * 5.0) for j in range(7)) + W_OUT[7]
    assert kicked[4] == pytest.approx(by_hand, abs=1e-12)


def test_zero_input_settles_near_zero_without_peaks():
    """Zero in: the network's bias terms leave it a little below zero (at most 0.034 m/s^2, on
    its way to its fixed point, -0.0216 m/s^2), so it gives no peak."""
    _, a_lz = lumbar_response_z(np.zeros(1600), FS)
    assert a_lz[-1] == pytest.approx(-0.02159, abs=1e-4)
    assert np.all(a_lz < 0) and np.min(a_lz) > -0.035
    assert response_peaks_z(a_lz).size == 0


def test_output_is_bounded_by_the_output_weights():
    """|a_lz| <= sum |W_j| + |W_8| (tanh is bounded), even for a 1000 m/s^2 input."""
    seat = np.zeros(800)
    seat[100:120] = 1000.0
    _, a_lz = lumbar_response_z(seat, FS)
    assert np.all(np.abs(a_lz) <= sum(abs(w) for w in W_OUT))


def _amplitude(f_hz, a_m_s2):
    t = np.arange(0.0, 12.0, 1.0 / FS)
    _, a_lz = lumbar_response_z(sine(t, a_m_s2, f_hz), FS)
    steady = a_lz[t >= 4.0]
    return (steady.max() - steady.min()) / 2


def test_small_signal_linear_and_large_signal_nonlinear():
    """Small seat accelerations scale the response in proportion; at 1 g they do not."""
    small, double = _amplitude(2.0, 0.1), _amplitude(2.0, 0.2)
    assert double / small == pytest.approx(2.0, rel=0.01)
    assert _amplitude(2.0, 10.0) / 10.0 > 1.5 * small / 0.1


@pytest.mark.parametrize("f_hz, low, high", [(1.0, 0.60, 0.75), (5.0, 1.0, 1.2), (16.0, 0.4, 0.6)])
def test_small_signal_gain(f_hz, low, high):
    """The network's small-signal transmissibility (1 m/s^2): 0.68 at low frequency, a resonance
    of 1.09 near 5 Hz, falling above. A property of the published weights as recorded here (the
    standard gives no figure to compare with); a mistyped or permuted table changes it."""
    assert low < _amplitude(f_hz, 1.0) < high


def _peaks_of(fs_hz):
    """Peaks of the lumbar response to one seat signal (smooth shocks on 3 and 11 Hz sines, all
    below 30 Hz) sampled at ``fs_hz``."""
    t = np.arange(0.0, 8.0, 1.0 / fs_hz)
    seat = 1.5 * np.sin(2 * np.pi * 3.0 * t) + 0.8 * np.sin(2 * np.pi * 11.0 * t + 1.0)
    for centre in (1.0, 3.3, 5.9):
        seat += 12.0 * np.exp(-0.5 * ((t - centre) / 0.012) ** 2)
    seat *= np.clip(t / 0.5, 0.0, 1.0)                                   # from rest
    return response_peaks_z(lumbar_response_z(seat, fs_hz)[1])


@pytest.mark.parametrize("fs_hz", [1000.0, 500.0, 1024.0])
def test_resampling_invariance(fs_hz):
    """The same seat signal given at 1000, 500 or 1024 Hz, or sampled at 160 Hz itself, gives the
    same peaks within 1 % (the anti-alias filter leaves the content below 30 Hz alone)."""
    reference = _peaks_of(FS)
    peaks = _peaks_of(fs_hz)
    big = reference > 0.5
    assert peaks.size == reference.size
    np.testing.assert_allclose(peaks[big], reference[big], rtol=0.01)
    assert acceleration_dose_z(peaks) == pytest.approx(acceleration_dose_z(reference), rel=0.005)


def test_content_above_80_hz_is_not_aliased():
    """A 150 Hz component in a 1 kHz record would fold to 10 Hz on the 160 Hz grid; the
    anti-alias filter removes it, so the response is that of the 4 Hz sine alone."""
    t = np.arange(0.0, 6.0, 1e-3)
    clean = sine(t, 1.0, 4.0)
    high = 2.0 * np.sin(2 * np.pi * 150.0 * t) * np.clip(t / 0.5, 0.0, 1.0)          # faded in from rest
    _, alone = lumbar_response_z(clean, 1000.0)
    _, with_high = lumbar_response_z(clean + high, 1000.0)
    assert np.max(np.abs(with_high - alone)) < 0.005


def test_time_axis_after_resampling():
    t, a_lz = lumbar_response_z(np.zeros(1000), 1000.0)
    assert t[0] == 0.0 and a_lz.size == 160
    np.testing.assert_allclose(np.diff(t), 1.0 / FS, rtol=1e-12)


def test_shock_train_gives_one_dominant_peak_per_shock():
    """Half-sine shocks of 10 m/s^2 and 20 ms once a second at 1 kHz: each gives one compressive
    peak of the same size (4.9 m/s^2, the 25 Hz pulse attenuated), the small ones are the ringing."""
    t = np.arange(0.0, 10.0, 1e-3)
    peaks = response_peaks_z(lumbar_response_z(shock_train(t), 1000.0)[1])
    dominant = peaks[peaks > 1.0]
    assert dominant.size == 10
    np.testing.assert_allclose(dominant, 4.88, rtol=0.01)


@pytest.mark.parametrize("response, expected", [
    ([0.0, 1.0, 3.0, 2.0, -1.0, -2.0, 0.0, 0.5, 0.0, 4.0], [3.0, 0.5, 4.0]),   # last run cut by the end counts
    ([2.0, 1.0, -1.0, -3.0], [2.0]),                                          # first run cut by the start counts
    ([-1.0, -5.0, 0.0, -2.0], []),                                            # no compression, no peak
    ([1.0, -1.0, 1.0, -1.0, 1.0], [1.0, 1.0, 1.0]),
])
def test_peaks_between_zero_crossings_positive_only(response, expected):
    np.testing.assert_array_equal(response_peaks_z(np.array(response)), expected)


def test_dose_algebra_by_hand():
    """64 peaks of 3 m/s^2: D_z = 3 x 64^(1/6) = 6; 64 times the measured time a day: D_zd = 12;
    S_ed = 0.032 x 12 = 0.384 MPa; one year of N = 64 days from age 20:
    R = 0.384 x 2 / (6.75 - 0.066 x 21 - 0.25) = 0.768 / 5.114."""
    assert acceleration_dose_z(np.full(64, 3.0)) == pytest.approx(6.0, rel=1e-14)
    assert acceleration_dose_z([1.0, 2.0]) == pytest.approx(65.0 ** (1 / 6), rel=1e-14)
    assert acceleration_dose_z([]) == 0.0
    assert daily_dose(6.0, 600.0, 600.0 * 64) == pytest.approx(12.0, rel=1e-14)
    assert compression_dose_mpa(12.0) == pytest.approx(0.384, rel=1e-14)
    assert compression_dose_mpa(12.0, m_z=0.015) == pytest.approx(0.18, rel=1e-14)
    assert risk_factor(0.384, 20, 1, days_per_year=64) == pytest.approx(0.768 / 5.114, rel=1e-12)
    by_hand = (sum((0.5 * 240 ** (1 / 6) / (6.75 - 0.066 * (30 + i) - 0.25)) ** 6 for i in (1, 2, 3))) ** (1 / 6)
    assert risk_factor(0.5, 30, 3) == pytest.approx(by_hand, rel=1e-12)


def test_dose_of_large_peaks_does_not_overflow():
    assert acceleration_dose_z([1e60, 1e60]) == pytest.approx(1e60 * 2 ** (1 / 6), rel=1e-12)


def test_risk_factor_grows_with_years_and_age():
    by_years = [risk_factor(0.5, 20, n) for n in (1, 5, 10, 20, 40)]
    by_age = [risk_factor(0.5, b, 10) for b in (18, 30, 45, 60)]
    assert np.all(np.diff(by_years) > 0) and np.all(np.diff(by_age) > 0)


@pytest.mark.parametrize("s_ed, r, zones", [(0.3, 0.5, ("low", "low")), (0.6, 1.0, ("moderate", "moderate")),
                                            (0.9, 1.3, ("high", "high")), (0.5, 1.2, ("moderate", "moderate"))])
def test_health_assessment_zones(s_ed, r, zones):
    result = health_assessment(s_ed, r)
    assert (result["compression_dose_zone"], result["risk_factor_zone"]) == zones
    assert "x and y" in result["left_out"] and "z" in result["left_out"]
    assert "ISO 2631-5:2004" in result["method"]


@pytest.mark.parametrize("fs_hz", [100.0, 159.9, float("nan"), float("inf"), True])
def test_rate_out_of_range_is_named(fs_hz):
    with pytest.raises(ValueError, match=r"fs_hz = .* allowed a finite sampling rate >= 160 Hz"):
        lumbar_response_z(np.zeros(10), fs_hz)


@pytest.mark.parametrize("bad", [[0.0, float("nan"), 1.0], [float("inf")], [], [[0.0, 1.0]]])
def test_bad_samples_are_named(bad):
    with pytest.raises(ValueError, match="acceleration_m_s2"):
        lumbar_response_z(np.array(bad), 1000.0)
    with pytest.raises(ValueError, match="a_lz_m_s2"):
        response_peaks_z(np.array(bad))


@pytest.mark.parametrize("kwargs, name", [
    ({"S_ed_mpa": -0.1}, "S_ed_mpa"), ({"S_ed_mpa": float("nan")}, "S_ed_mpa"),
    ({"start_age_years": 10}, "start_age_years"), ({"start_age_years": 85}, "start_age_years"),
    ({"exposure_years": 0}, "exposure_years"), ({"exposure_years": -3}, "exposure_years"),
    ({"exposure_years": 2.5}, "exposure_years"), ({"exposure_years": 61}, "exposure_years"),
    ({"days_per_year": 0}, "days_per_year"), ({"days_per_year": 400}, "days_per_year"),
    ({"c_mpa": -0.1}, "c_mpa"), ({"c_mpa": 5.0}, "c_mpa"),
])
def test_risk_factor_bad_inputs_are_named(kwargs, name):
    args = {"S_ed_mpa": 0.5, "start_age_years": 20, "exposure_years": 10} | kwargs
    with pytest.raises(ValueError, match=rf"{name} = .* out of range: allowed"):
        risk_factor(**args)


def test_dose_bad_inputs_are_named():
    for call, name in [(lambda: acceleration_dose_z([1.0, -2.0]), "peaks"),
                       (lambda: daily_dose(-1.0, 10.0, 100.0), "D"),
                       (lambda: daily_dose(1.0, 0.0, 100.0), "measured_s"),
                       (lambda: daily_dose(1.0, 10.0, -5.0), "daily_s"),
                       (lambda: compression_dose_mpa(float("inf")), "D_zd"),
                       (lambda: compression_dose_mpa(1.0, m_z=0.0), "m_z"),
                       (lambda: health_assessment(-1.0, 0.5), "S_ed_mpa"),
                       (lambda: health_assessment(0.5, float("nan")), "R")]:
        with pytest.raises(ValueError, match=rf"^{name}\b"):
            call()


def test_network_matches_naive_evaluation_on_a_ridebio_random_road_seat_record():
    """The third signal: the seat of the coupled model on class C at 60 km/h (a 25-s sample, 1 kHz),
    brought to 160 Hz by the same polyphase filter, then through the naive evaluation."""
    from exudyn_models.studies.analysis_types.random_road import RandomRoadCase

    case = RandomRoadCase({"road_class": "C", "speed_kmh": 60.0, "length_m": 420.0, "f_max_hz": 25.0}, 0, 7)
    model, result, _ = case.simulate()
    seat = result.of_mass("a", "seat")
    t, a_lz = lumbar_response_z(seat, 1000.0)
    reference = naive_network(resample_poly(seat, 4, 25, padtype="edge"))
    np.testing.assert_allclose(a_lz, reference, rtol=1e-12, atol=1e-10)
    assert np.std(seat) > 0.5 and len(response_peaks_z(a_lz)) > 50        # a real ride, many peaks
