"""ISO 2631-1 weighting and comfort measures against the standard's table and closed forms."""
import numpy as np
import pytest

from postprocess.iso2631.part1 import comfort_measures, seat, weighted, wk_weighting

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

    from postprocess.iso2631.part1 import _bilinear_prewarped_sos, _wk_polynomials

    f = np.geomspace(*band_hz, 400)
    _, h = sosfreqz(_bilinear_prewarped_sos(*_wk_polynomials(), fs, 6.3), worN=2 * np.pi * f / fs)
    return float(np.max(np.abs(np.abs(h) / wk_weighting(f) - 1)))


def test_the_lowest_sampling_rate_keeps_wk_within_its_tolerance_up_to_the_band_edge():
    from postprocess.iso2631.part1 import WK_BAND_EDGE_HZ, WK_MAX_ERROR, WK_MIN_SAMPLING_HZ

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


# ISO 8041-1:2017 Annex B, Table B.1: the Wb design-goal weighting factors (4 significant figures)
# at the true one-third-octave centres 10^(n/10) Hz, band numbers n = -10 .. 26 (0.1 Hz .. 398 Hz);
# transcribed as in jmrplens/phonometry, tests/reference_data (ISO8041_1_ANNEX_B_FACTORS["Wb"]).
TABLE_B1_N = list(range(-10, 27))
TABLE_B1_WB = [0.02494, 0.03941, 0.06198, 0.09645, 0.1464, 0.2113, 0.28, 0.3347, 0.3666, 0.3808,
               0.3853, 0.3864, 0.3916, 0.4168, 0.496, 0.6653, 0.885, 1.026, 1.054, 1.026, 0.9745, 0.9042,
               0.8144, 0.7088, 0.5973, 0.4906, 0.395, 0.3118, 0.2389, 0.1734, 0.1154, 0.06929,
               0.03818, 0.01999, 0.0102, 0.005154, 0.002591]


def _table_b1_hz():
    return 10.0 ** (np.array(TABLE_B1_N) / 10.0)


def test_wb_magnitude_reproduces_iso_8041_table_b1():
    # within the table's 4-figure rounding (measured: 0.047 % at worst, at 6.31 Hz)
    from postprocess.iso2631.part1 import weighting_magnitude

    np.testing.assert_allclose(weighting_magnitude(_table_b1_hz(), "Wb"), TABLE_B1_WB, rtol=1e-3)


def test_wb_needs_its_gain_k_and_its_own_parameters():
    """Without K = 1.024 the Wb magnitude is 2.4 % short of the table; Wk is not Wb."""
    from postprocess.iso2631.part1 import WB, WEIGHTINGS, _polynomials, weighting_magnitude

    f = _table_b1_hz()
    num, den = _polynomials({**WB, "k": 1.0})
    s = 2j * np.pi * f
    without_k = np.abs(np.polyval(num, s) / np.polyval(den, s))
    assert np.max(np.abs(without_k / TABLE_B1_WB - 1)) > 0.02
    assert np.max(np.abs(weighting_magnitude(f, "Wk") / TABLE_B1_WB - 1)) > 0.1
    assert set(WEIGHTINGS) == {"Wk", "Wb"}


def test_wb_asymptotes_and_wk_unchanged():
    """Closed forms of the analog filter far outside its band: K (f5/f6)^2 (f/f1)^2 well below f1
    (high pass times the step's low-frequency gain) and K (f4^2/f3) f2^2 / f^3 well above f2;
    Wk through the generic builder is the old wk_weighting."""
    from postprocess.iso2631.part1 import WB, weighting_magnitude

    k = WB["k"]
    assert weighting_magnitude(0.004, "Wb") == pytest.approx(k * (2.5 / 4.0) ** 2 * (0.004 / 0.4) ** 2, rel=1e-3)
    assert weighting_magnitude(20000.0, "Wb") == pytest.approx(k * 16.0 * 100.0**2 / 20000.0**3, rel=1e-3)
    assert weighting_magnitude(0.004, "Wk") == pytest.approx((2.37 / 3.35) ** 2 * (0.004 / 0.4) ** 2, rel=1e-3)
    np.testing.assert_array_equal(weighting_magnitude(TABLE3_HZ), wk_weighting(TABLE3_HZ))


@pytest.mark.parametrize("f", [1.0, 6.3, 16.0])
def test_wb_weighted_rms_of_a_sine(f):
    fs, T = 1000.0, 60.0
    t = np.arange(0, T, 1 / fs)
    a = 2.0 * np.sin(2 * np.pi * f * t)
    aw = weighted(a, fs, weighting="Wb")[int(10 * fs):]
    from postprocess.iso2631.part1 import weighting_magnitude

    assert np.sqrt(np.mean(aw**2)) == pytest.approx(weighting_magnitude(f, "Wb") * 2.0 / np.sqrt(2), rel=3e-3)
    np.testing.assert_array_equal(weighted(a, fs), weighted(a, fs, weighting="Wk"))       # default unchanged


def test_the_sampling_floor_holds_for_wb():
    from scipy.signal import sosfreqz

    from postprocess.iso2631.part1 import (
        WB,
        WK_BAND_EDGE_HZ,
        WK_MAX_ERROR,
        WK_MIN_SAMPLING_HZ,
        _bilinear_prewarped_sos,
        _polynomials,
        weighting_magnitude,
    )

    f = np.geomspace(0.5, WK_BAND_EDGE_HZ, 400)
    for fs, bound in ((WK_MIN_SAMPLING_HZ, WK_MAX_ERROR), (1000.0, 0.002)):
        _, h = sosfreqz(_bilinear_prewarped_sos(*_polynomials(WB), fs, 6.3), worN=2 * np.pi * f / fs)
        assert np.max(np.abs(np.abs(h) / weighting_magnitude(f, "Wb") - 1)) <= bound, fs
    a = np.sin(2 * np.pi * 0.7 * np.arange(0, 60, 1 / 100.0))
    with pytest.raises(ValueError, match=r"fs_hz = 100.0 Hz .* out of range for the BS 6841 / ISO 2631-4 Wb filter"):
        weighted(a, 100.0, weighting="Wb")


@pytest.mark.parametrize("bad", ["wk", "Wd", "", None])
def test_an_unknown_weighting_is_refused(bad):
    from postprocess.iso2631.part1 import weighting_magnitude

    with pytest.raises(ValueError, match=r"weighting = .* is not a known frequency weighting: allowed 'Wk' or 'Wb'"):
        weighted(np.zeros(1000), 1000.0, weighting=bad)
    with pytest.raises(ValueError, match="weighting"):
        weighting_magnitude(5.0, bad)
