"""ISO 2631-1 weighting and comfort measures against the standard's table and closed forms."""
import numpy as np
import pytest

from postprocess.comfort import comfort_measures, seat, wk_weighting, weighted

# ISO 2631-1:1997, Table 3, Wk weighting factors (x 1000) at the one-third-octave frequencies
TABLE3_HZ = [0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80]
TABLE3_WK = [418, 459, 477, 482, 484, 494, 531, 631, 804, 967, 1039, 1054, 1036, 988, 902, 768, 636, 513, 405, 314,
             246, 186, 132]


def test_wk_magnitude_reproduces_table3():
    np.testing.assert_allclose(1000 * wk_weighting(TABLE3_HZ), TABLE3_WK, rtol=4e-3)


@pytest.mark.parametrize("f", [1.0, 5.0, 16.0])
def test_weighted_rms_of_a_sine_and_closed_forms(f):
    fs, T = 1000.0, 60.0
    t = np.arange(0, T, 1 / fs)
    a = 2.0 * np.sin(2 * np.pi * f * t)
    aw = weighted(a, fs)[int(10 * fs):]            # past the filter's start transient
    rms = np.sqrt(np.mean(aw**2))
    assert rms == pytest.approx(wk_weighting(f) * 2.0 / np.sqrt(2), rel=3e-3)
    measures = comfort_measures(a, fs, skip_s=10.0)
    # a steady sine: crest factor sqrt(2), MTVV = RMS, VDV = A_w (3 T' / 8)^(1/4) over T' = 50 s
    assert measures["crest_factor"] == pytest.approx(np.sqrt(2), rel=5e-3)
    assert measures["mtvv_m_s2"] == pytest.approx(measures["weighted_rms_m_s2"], rel=5e-3)
    amp = wk_weighting(f) * 2.0
    assert measures["vdv_m_s1_75"] == pytest.approx(amp * (3 * (T - 10) / 8) ** 0.25, rel=5e-3)


def test_seat_of_identical_signals_is_100_percent():
    rng = np.random.default_rng(0)
    a = rng.normal(size=20000)
    assert seat(a, a, 1000.0) == pytest.approx(100.0)
    assert seat(0.5 * a, a, 1000.0) == pytest.approx(50.0)


@pytest.mark.parametrize("fs", [200.0, 1000.0, 4000.0, 10000.0])
def test_wk_filter_is_stable_and_exact_at_any_sampling_rate(fs):
    # the steady RMS of a weighted sine against |Wk| (the analog weighting); an 8th-order
    # polynomial discretisation went unstable above about 3 kHz (RMS 1e16)
    t = np.arange(0, 20, 1 / fs)
    for f, tolerance in ((1.0, 1e-3), (6.3, 1e-3), (16.0, 0.03 if fs < 500 else 2e-3)):
        aw = weighted(np.sin(2 * np.pi * f * t), fs)[int(5 * fs):]
        assert np.sqrt(2 * np.mean(aw**2)) == pytest.approx(float(wk_weighting(f)), rel=tolerance), f


def _digital_over_analog_error(fs, band_hz=(0.5, 20.0)):
    """Largest |(|H_d| / |Wk|) - 1| over the band: the filter's frequency response at fs against
    the analog Wk magnitude (which test_wk_weighting_matches_the_standard_table ties to ISO's table)."""
    from scipy.signal import sosfreqz

    from postprocess.comfort import _bilinear_prewarped_sos, _wk_polynomials

    f = np.geomspace(*band_hz, 400)
    _, h = sosfreqz(_bilinear_prewarped_sos(*_wk_polynomials(), fs, 6.3), worN=2 * np.pi * f / fs)
    return float(np.max(np.abs(np.abs(h) / wk_weighting(f) - 1)))


def test_the_lowest_sampling_rate_keeps_wk_within_its_tolerance_up_to_the_band_edge():
    from postprocess.comfort import WK_BAND_EDGE_HZ, WK_MAX_ERROR, WK_MIN_SAMPLING_HZ

    assert _digital_over_analog_error(WK_MIN_SAMPLING_HZ, (0.5, WK_BAND_EDGE_HZ)) <= WK_MAX_ERROR
    assert _digital_over_analog_error(0.9 * WK_MIN_SAMPLING_HZ, (0.5, WK_BAND_EDGE_HZ)) > WK_MAX_ERROR
    assert _digital_over_analog_error(1000.0) < 0.002                # the default 1 ms step


@pytest.mark.parametrize("fs", [10.0, 2.0, 100.0])
def test_a_sampling_rate_that_cannot_represent_wk_is_refused(fs):
    """At 10 Hz (a 0.1 s step) the filter returned a weighted RMS of 1e26 m/s^2; at 2 Hz peaks 10x wrong."""
    a = np.sin(2 * np.pi * 0.7 * np.arange(0, 60, 1 / fs))
    with pytest.raises(ValueError, match=rf"fs_hz = {fs} Hz \(a time step of {1 / fs:.4g} s\) is out of range .*"
                                         r"allowed a sampling rate >= 160 Hz, a step <= 0.00625 s"):
        comfort_measures(a, fs)
    with pytest.raises(ValueError, match="fs_hz"):
        seat(a, a, fs)
