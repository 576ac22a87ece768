"""ISO 2631-1 daily exposure, VDV algebra and guidance against hand calculations."""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from postprocess.exposure.daily import (
    comfort_reaction,
    daily_exposure_a8,
    equivalent_rms,
    estimated_vdv,
    eu_directive_2002_44,
    health_guidance_zone,
    rms_method_adequacy,
    scaled_vdv,
    total_vdv,
)
from postprocess.iso2631.part1 import comfort_measures, weighted

H = 3600.0
SINE_VDV_RATIO = math.sqrt(2) * (3 / 8) ** 0.25        # VDV / (a_w T^(1/4)) of a sine: 1.1067


def _sine_vdv(amplitude, duration_s):
    """VDV of a sine of ``amplitude`` over whole periods: (A^4 * 3T/8)^(1/4), as mean(sin^4) = 3/8."""
    return amplitude * (3 * duration_s / 8) ** 0.25


# ---- a sine: A(8), VDV composition, eVDV --------------------------------------------------------

def test_a8_of_two_hours_of_a_sine():
    a_w = 0.8 / math.sqrt(2)                                   # a sine of weighted amplitude 0.8 m/s^2
    assert daily_exposure_a8([(a_w, 2 * H)]) == pytest.approx(a_w * math.sqrt(2 / 8), rel=1e-12)
    assert daily_exposure_a8([(a_w, 8 * H)]) == pytest.approx(a_w, rel=1e-12)
    # two periods: sqrt((0.5^2 * 3 h + 1.0^2 * 1 h) / 8 h) = sqrt(1.75 / 8)
    assert daily_exposure_a8([(0.5, 3 * H), (1.0, 1 * H)]) == pytest.approx(math.sqrt(1.75 / 8), rel=1e-12)
    # a_w,e over the 4 h: sqrt(1.75 / 4); and A(8) = a_w,e sqrt(T / 8 h)
    assert equivalent_rms([(0.5, 3 * H), (1.0, 1 * H)]) == pytest.approx(math.sqrt(1.75 / 4), rel=1e-12)


def test_vdv_of_a_sampled_sine_composes_over_segments_and_scales_to_8_h():
    fs, amplitude, f = 1000.0, 1.5, 4.0
    t1, t2 = 30.0, 45.0                                        # whole periods of 4 Hz
    segments = [amplitude * np.sin(2 * np.pi * f * np.arange(0, T, 1 / fs)) for T in (t1, t2)]
    vdvs = [float((np.sum(s**4) / fs) ** 0.25) for s in segments]
    for v, T in zip(vdvs, (t1, t2)):
        assert v == pytest.approx(_sine_vdv(amplitude, T), rel=1e-9)
    assert total_vdv(vdvs) == pytest.approx(_sine_vdv(amplitude, t1 + t2), rel=1e-9)
    whole = float((np.sum(np.concatenate(segments) ** 4) / fs) ** 0.25)
    assert total_vdv(vdvs) == pytest.approx(whole, rel=1e-12)
    # 30 s repeated over 8 h: VDV(8) = VDV(30 s) (28800 / 30)^(1/4) = A (3 * 28800 / 8)^(1/4)
    assert scaled_vdv(vdvs[0], t1) == pytest.approx(_sine_vdv(amplitude, 8 * H), rel=1e-9)
    assert scaled_vdv(vdvs[0], t1, target_s=t1) == pytest.approx(vdvs[0], rel=1e-12)


def test_evdv_overestimates_a_sine_by_1_4_over_1_107():
    amplitude, T = 1.0, 2 * H
    a_w = amplitude / math.sqrt(2)
    assert estimated_vdv(a_w, T) == pytest.approx(1.4 * a_w * T**0.25, rel=1e-12)
    assert SINE_VDV_RATIO == pytest.approx(1.1067, abs=1e-4)
    assert estimated_vdv(a_w, T) / _sine_vdv(amplitude, T) == pytest.approx(1.4 / SINE_VDV_RATIO, rel=1e-12)


# ---- the basic method's applicability: a sine passes, rare shocks fail -----------------------------

def _measures_after_wk(a, fs, skip_s):
    m = comfort_measures(a, fs, skip_s=skip_s)
    return m, (len(a) / fs - skip_s)


def test_a_steady_sine_is_fit_for_the_basic_rms_method():
    fs = 1000.0
    a = 1.0 * np.sin(2 * np.pi * 4.0 * np.arange(0, 60, 1 / fs))
    m, T = _measures_after_wk(a, fs, 10.0)
    r = rms_method_adequacy(m["crest_factor"], m["mtvv_m_s2"], m["weighted_rms_m_s2"], m["vdv_m_s1_75"], T)
    assert r["checks"]["crest_factor"]["ratio"] == pytest.approx(math.sqrt(2), rel=5e-3)
    assert r["checks"]["mtvv_ratio"]["ratio"] == pytest.approx(1.0, rel=5e-3)
    assert r["checks"]["vdv_ratio"]["ratio"] == pytest.approx(SINE_VDV_RATIO, rel=5e-3)
    assert r["basic_rms_method_adequate"] is True
    assert "6.3.3" in r["method"]


def test_rare_shocks_on_a_sine_fail_the_crest_factor_rule():
    """A 0.5 m/s^2, 4 Hz sine with three 20 m/s^2, 50 ms half-sine shocks, Wk-weighted: the crest
    factor exceeds 9, so the RMS alone no longer describes the exposure."""
    fs, T, skip = 1000.0, 60.0, 10.0
    t = np.arange(0, T, 1 / fs)
    a = 0.5 * np.sin(2 * np.pi * 4.0 * t)
    for t0 in (20.0, 35.0, 50.0):
        inside = (t >= t0) & (t < t0 + 0.05)
        a[inside] += 20.0 * np.sin(np.pi * (t[inside] - t0) / 0.05)
    aw = weighted(a, fs)[int(skip * fs):]
    crest = float(np.max(np.abs(aw)) / np.sqrt(np.mean(aw**2)))
    assert crest > 9
    m, duration = _measures_after_wk(a, fs, skip)
    assert m["crest_factor"] == pytest.approx(crest, rel=1e-12)
    r = rms_method_adequacy(m["crest_factor"], m["mtvv_m_s2"], m["weighted_rms_m_s2"], m["vdv_m_s1_75"], duration)
    assert r["checks"]["crest_factor"] == {"ratio": crest, "threshold": 9.0, "exceeded": True, "clause": "6.2.1"}
    assert r["checks"]["vdv_ratio"]["ratio"] == pytest.approx(
        m["vdv_m_s1_75"] / (m["weighted_rms_m_s2"] * duration**0.25), rel=1e-12)
    assert r["basic_rms_method_adequate"] is False


@pytest.mark.parametrize("key, args", [("mtvv_ratio", (3.0, 1.51, 1.0, 1.0, 1.0)),
                                       ("vdv_ratio", (3.0, 1.0, 1.0, 1.76 * 16**0.25, 16.0))])
def test_each_ratio_rule_fires_alone(key, args):
    r = rms_method_adequacy(*args)
    assert [k for k, c in r["checks"].items() if c["exceeded"]] == [key]
    assert r["basic_rms_method_adequate"] is False
    at_threshold = rms_method_adequacy(9.0, 1.5, 1.0, 1.75 * 16**0.25, 16.0)
    assert at_threshold["basic_rms_method_adequate"] is True        # "exceeded" is strictly above


# ---- the health guidance caution zone --------------------------------------------------------------

def test_zone_lines_at_8_h_and_at_10_min():
    z = health_guidance_zone(0.6, 8 * H)
    assert (z["B.1"]["lower_m_s2"], z["B.1"]["upper_m_s2"]) == pytest.approx((0.45, 0.9), rel=1e-12)
    # (B.2): VDV 8.5 and 17 m/s^1.75 as weighted RMS by eVDV: 8.5 / (1.4 * 28800^(1/4)) = 0.4661
    assert z["B.2"]["lower_m_s2"] == pytest.approx(8.5 / (1.4 * 28800**0.25), rel=1e-12)
    assert z["B.2"]["lower_m_s2"] == pytest.approx(0.4661, abs=1e-4)
    assert z["B.2"]["upper_m_s2"] == pytest.approx(0.9321, abs=1e-4)
    assert z["B.1"]["zone"] == z["B.2"]["zone"] == "within"
    assert z["extrapolated"] is False
    ten = health_guidance_zone(1.0, 600.0)
    # (B.1) at 10 min: 0.45 sqrt(48) = 3.118 and 0.9 sqrt(48) = 6.235; (B.2): 8.5 / (1.4 * 600^(1/4)) = 1.227
    assert (ten["B.1"]["lower_m_s2"], ten["B.1"]["upper_m_s2"]) == pytest.approx((3.1177, 6.2354), abs=1e-4)
    assert (ten["B.2"]["lower_m_s2"], ten["B.2"]["upper_m_s2"]) == pytest.approx((1.2267, 2.4534), abs=1e-4)
    assert ten["B.1"]["zone"] == "below" and ten["B.2"]["zone"] == "below"


def test_the_two_lines_cross_inside_4_to_8_h():
    """0.45 sqrt(28800 / T) = 8.5 / (1.4 T^(1/4))  =>  T = (0.45 * 1.4 * sqrt(28800) / 8.5)^4 = 7.0 h."""
    crossing = (0.45 * 1.4 * math.sqrt(28800) / 8.5) ** 4
    assert 4 * H < crossing < 8 * H
    z = health_guidance_zone(0.5, crossing)
    assert z["B.1"]["lower_m_s2"] == pytest.approx(z["B.2"]["lower_m_s2"], rel=1e-12)
    assert z["B.1"]["upper_m_s2"] == pytest.approx(z["B.2"]["upper_m_s2"], rel=1e-12)


@pytest.mark.parametrize("a_w, zone", [(0.44, "below"), (0.45, "within"), (0.9, "within"), (0.91, "above")])
def test_b1_zone_edges_at_8_h(a_w, zone):
    assert health_guidance_zone(a_w, 8 * H)["B.1"]["zone"] == zone


def test_b2_zone_by_measured_vdv_or_by_evdv():
    z = health_guidance_zone(0.2, 8 * H, vdv=17.5)              # low RMS but a shocky dose
    assert z["B.2"]["compared"] == "vdv" and z["B.2"]["compared_vdv_m_s1_75"] == 17.5
    assert z["B.2"]["zone"] == "above" and z["B.1"]["zone"] == "below"
    assert health_guidance_zone(0.2, 8 * H, vdv=8.5)["B.2"]["zone"] == "within"
    e = health_guidance_zone(0.46, 8 * H)                       # eVDV = 1.4 * 0.46 * 28800^(1/4) = 8.39
    assert e["B.2"]["compared_vdv_m_s1_75"] == pytest.approx(1.4 * 0.46 * 28800**0.25, rel=1e-12)
    assert e["B.2"]["zone"] == "below" and e["B.1"]["zone"] == "within"


@pytest.mark.parametrize("duration_s, extrapolated", [(599.0, True), (600.0, False), (86400.0, False),
                                                      (86401.0, True)])
def test_durations_outside_figure_b1_are_flagged(duration_s, extrapolated):
    z = health_guidance_zone(0.5, duration_s)
    assert z["extrapolated"] is extrapolated
    assert z["B.1"]["lower_m_s2"] == pytest.approx(0.45 * math.sqrt(28800 / duration_s), rel=1e-12)


# ---- comfort reactions and the EU Directive ----------------------------------------------------------

@pytest.mark.parametrize("a_w, reactions", [
    (0.0, ["not uncomfortable"]),
    (0.314, ["not uncomfortable"]),
    (0.315, ["a little uncomfortable"]),
    (0.5, ["a little uncomfortable", "fairly uncomfortable"]),
    (0.63, ["a little uncomfortable", "fairly uncomfortable"]),
    (0.64, ["fairly uncomfortable"]),
    (0.9, ["fairly uncomfortable", "uncomfortable"]),
    (1.25, ["uncomfortable", "very uncomfortable"]),
    (2.0, ["very uncomfortable"]),
    (2.01, ["very uncomfortable", "extremely uncomfortable"]),
    (2.5, ["very uncomfortable", "extremely uncomfortable"]),
    (3.0, ["extremely uncomfortable"]),
])
def test_comfort_bands_at_their_edges(a_w, reactions):
    r = comfort_reaction(a_w)
    assert r["reactions"] == reactions
    assert "Annex C" in r["method"] and r["inputs"] == {"a_w_rms_m_s2": a_w}


@pytest.mark.parametrize("a8, status", [(0.49, "below action"), (0.5, "below action"), (0.51, "above action"),
                                        (1.15, "above action"), (1.16, "above limit")])
def test_eu_a8_action_and_limit(a8, status):
    r = eu_directive_2002_44(a8=a8)
    assert r["a8"]["status"] == status and (r["a8"]["action_value"], r["a8"]["limit_value"]) == (0.5, 1.15)
    assert "vdv8" not in r and "2002/44/EC" in r["method"]


@pytest.mark.parametrize("vdv8, status", [(9.1, "below action"), (9.2, "above action"), (21.0, "above action"),
                                          (21.1, "above limit")])
def test_eu_vdv_action_and_limit(vdv8, status):
    r = eu_directive_2002_44(a8=0.3, vdv8=vdv8)
    assert r["vdv8"]["status"] == status and (r["vdv8"]["action_value"], r["vdv8"]["limit_value"]) == (9.1, 21.0)
    assert r["a8"]["status"] == "below action"


# ---- bad input ----------------------------------------------------------------------------------

@pytest.mark.parametrize("call, match", [
    (lambda: daily_exposure_a8([]), r"rms_and_durations = \[\] is out of range: allowed a non-empty list"),
    (lambda: daily_exposure_a8([(0.5, -10.0)]),
     r"rms_and_durations\[0\] duration = -10.0 s is out of range: allowed a finite number >= 0 s"),
    (lambda: daily_exposure_a8([(0.5, 10.0), (float("nan"), 1.0)]),
     r"rms_and_durations\[1\] a_w = nan m/s\^2 is out of range"),
    (lambda: daily_exposure_a8([(0.5,)]), r"rms_and_durations\[0\] = \(0.5,\) is out of range: allowed a pair"),
    (lambda: equivalent_rms([(0.5, 0.0)]), (r"sum of the durations of rms_and_durations = 0.0 s is out of range: "
                                           r"allowed a finite number > 0 s")),
    (lambda: total_vdv([]), r"vdvs = \[\] is out of range"),
    (lambda: total_vdv([1.0, -2.0]), r"vdvs\[1\] = -2.0 m/s\^1.75 is out of range"),
    (lambda: scaled_vdv(5.0, 0.0), r"measured_s = 0.0 s is out of range: allowed a finite number > 0 s"),
    (lambda: estimated_vdv(float("inf"), 10.0), r"a_w = inf m/s\^2 is out of range"),
    (lambda: health_guidance_zone(0.5, -1.0), r"duration_s = -1.0 s is out of range: allowed a finite number > 0 s"),
    (lambda: health_guidance_zone(0.5, 3600.0, vdv=float("nan")), r"vdv = nan m/s\^1.75 is out of range"),
    (lambda: comfort_reaction(-0.1), r"a_w_rms = -0.1 m/s\^2 is out of range"),
    (lambda: eu_directive_2002_44(), r"a8 = None and vdv8 = None"),
    (lambda: eu_directive_2002_44(a8="high"), r"a8 = 'high' m/s\^2 is out of range"),
    (lambda: rms_method_adequacy(3.0, 1.0, 0.0, 1.0, 10.0), (r"a_w = 0.0 m/s\^2 is out of range: allowed a finite "
                                                            r"number > 0 m/s\^2")),
])
def test_bad_input_names_the_parameter_its_value_and_range(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# ---- properties ---------------------------------------------------------------------------------

_rms = st.floats(0.0, 10.0, allow_nan=False)
_duration = st.floats(0.0, 24 * H, allow_nan=False)


@given(st.lists(st.tuples(_rms, _duration), min_size=1, max_size=6), st.integers(0, 5), st.floats(0.0, 1.0))
def test_splitting_a_period_in_two_leaves_a8_unchanged(periods, index, fraction):
    i = index % len(periods)
    a, T = periods[i]
    split = periods[:i] + [(a, fraction * T), (a, (1 - fraction) * T)] + periods[i + 1:]
    assert daily_exposure_a8(split) == pytest.approx(daily_exposure_a8(periods), rel=1e-9, abs=1e-12)
    assert daily_exposure_a8(periods[::-1]) == pytest.approx(daily_exposure_a8(periods), rel=1e-9, abs=1e-12)


@given(st.lists(st.tuples(_rms, st.floats(1.0, 24 * H)), min_size=1, max_size=6))
def test_a8_is_the_equivalent_rms_referred_to_8_h(periods):
    total = sum(T for _, T in periods)
    assert daily_exposure_a8(periods) == pytest.approx(equivalent_rms(periods) * math.sqrt(total / 28800),
                                                       rel=1e-9, abs=1e-12)


@given(st.floats(0.0, 50.0), st.floats(1.0, 1e5), st.integers(1, 50))
def test_scaled_vdv_is_the_total_of_identical_repeats(vdv, measured_s, repeats):
    assert scaled_vdv(vdv, measured_s, repeats * measured_s) == pytest.approx(total_vdv([vdv] * repeats),
                                                                              rel=1e-9, abs=1e-12)
