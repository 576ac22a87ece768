"""ISO 2631-5:2004 for the vertical (z) axis: the lumbar response to the seat's acceleration,
its peaks, the acceleration dose, the equivalent static compression dose and the risk factor.

Method (ISO 2631-5:2004, Annex A and Annex B):

1. The seat acceleration a_sz(t) [m/s^2] (about static equilibrium, i.e. without gravity, the
   seat starting at rest) is brought to the network's 160 Hz (:data:`LUMBAR_SAMPLING_HZ`).
2. Annex A's recurrent neural network for the z axis predicts the lumbar (L4) acceleration
   a_lz(t) from the last 4 responses and the last 8 seat accelerations, through 7 tanh neurons:

       u_j(t) = tanh( sum_{k=1..4} w_kj a_lz(t - k) + sum_{k=5..12} w_kj a_sz(t - k + 4) + w_13j )
       a_lz(t) = sum_{j=1..7} W_j u_j(t) + W_8

   t counts 160 Hz samples; a_sz and a_lz are zero before the record (the seat at rest). The
   network was fitted to measured seat-to-spine responses (Nicol et al., Simon Fraser
   University, 1996) and is nonlinear: proportional for small accelerations (transmissibility
   0.68 at low frequency, 1.09 near 5 Hz, falling above), not at about 1 g.
3. The peaks A_z,i of a_lz are taken between zero crossings, positive (compressive) only
   (:func:`response_peaks_z`), and give D_z = (sum A_z,i^6)^(1/6) (:func:`acceleration_dose_z`),
   D_zd = D_z (t_d / t_m)^(1/6) over a day (:func:`daily_dose`), S_ed = m_z D_zd
   (:func:`compression_dose_mpa`) and the risk factor R over the years of exposure
   (:func:`risk_factor`), read by Annex B's guidance (:func:`health_assessment`).

The weights w (13 x 7) and W (8) are the standard's Annex A table, as also published in Project
Chrono, ``src/chrono/utils/ChFilters.cpp`` (class ``ChISO2631_5_Wz``, arrays ``m_w`` and
``m_W``); they are taken as given (5 decimals, as published). The dose constants (m_z = 0.032
MPa/(m/s^2), S_ui = 6.75 - 0.066 (b + i) MPa, c = 0.25 MPa) are the 2004 edition's, as in
Chrono's ``ChISO2631_Shock_SeatCushionLogger`` (m_mz) and independent public implementations;
the 2018 edition replaced the network by a linear transfer function and changed m_z and S_ui,
and is not what this module computes. Clause and equation numbers below follow the 2004 text
as we know it; a copy of the standard was not at hand to check the numbering.

Only the z axis is modelled: the x and y responses (Annex A's linear filters) and their doses
(m_x, m_y) are left out, so S_ed here is the z term m_z D_zd of the standard's combination over
the axes.
"""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy.signal import resample_poly

from exudyn_models.core.errors import InputError

LUMBAR_SAMPLING_HZ = 160.0
"""Sampling rate [Hz] at which ISO 2631-5's z network runs (Annex A); its weights hold at it only."""

_NETWORK_WEIGHTS = np.array([
    # hidden neurons j = 1 .. 7; rows k = 1..4: past responses a_lz(t-k), rows 5..12: past seat
    # accelerations a_sz(t-k+4), row 13: bias (ISO 2631-5:2004 Annex A; Chrono ChISO2631_5_Wz::m_w)
    [0.00130, 0.01841, -0.00336, 0.01471, 0.00174, 0.00137, 0.00145],
    [-0.00646, -0.00565, -0.00539, 0.01544, -0.00542, 0.00381, 0.00497],
    [-0.00091, -0.02073, 0.00708, -0.00091, 0.00255, -0.00216, 0.01001],
    [0.00898, -0.02626, 0.00438, -0.00595, -0.00774, -0.00034, 0.01280],
    [0.00201, 0.00579, 0.00330, -0.00065, -0.00459, -0.00417, -0.00468],
    [0.00158, 0.00859, 0.00166, 0.00490, -0.00546, 0.00057, -0.00797],
    [0.00361, 0.00490, 0.00452, 0.00079, -0.00604, -0.00638, -0.00529],
    [0.00167, -0.00098, 0.00743, 0.00795, -0.01095, 0.00627, -0.00341],
    [-0.00078, -0.00261, 0.00771, 0.00600, -0.00908, 0.00504, 0.00135],
    [-0.00405, -0.00210, 0.00520, 0.00176, -0.00465, -0.00198, 0.00451],
    [-0.00563, 0.00218, -0.00105, 0.00195, 0.00296, -0.00190, 0.00306],
    [-0.00372, 0.00037, -0.00045, -0.00197, 0.00289, -0.00448, 0.00216],
    [-0.31088, -0.95883, -0.67105, 0.14423, 0.04063, 0.07029, 1.03300],
])
_OUTPUT_WEIGHTS = np.array([57.96539, 52.32773, 49.78227, 53.16885, 56.02619, -27.79550, 72.34446])
"""W_1 .. W_7 of the output neuron [m/s^2] (Chrono ChISO2631_5_Wz::m_W[0..6])."""
_OUTPUT_BIAS = 21.51959
"""W_8 [m/s^2] (Chrono ChISO2631_5_Wz::m_W[7])."""
_RESPONSE_DELAYS = 4
_INPUT_DELAYS = 8
_RATE_DENOMINATOR_LIMIT = 1000
"""Largest up/down factor of the rational resampling ratio: keeps the polyphase filter short and
the rate within 0.1 % of 160 Hz for any fs_hz (exact for the usual 200, 500, 1000, 1024, 2000 Hz)."""

M_Z_MPA_PER_M_S2 = 0.032
"""m_z [MPa/(m/s^2)]: compressive stress on the lumbar end plates per unit z acceleration dose
(ISO 2631-5:2004, Annex B; Chrono ChISO2631_Shock_SeatCushionLogger::m_mz)."""
ULTIMATE_STRENGTH_MPA = (6.75, 0.066)
"""S_ui = 6.75 - 0.066 (b + i) [MPa]: the ultimate strength of the lumbar spine at age b + i
(ISO 2631-5:2004, Annex B)."""
STATIC_STRESS_MPA = 0.25
"""c [MPa]: the static compressive stress of the body's own weight (ISO 2631-5:2004, Annex B)."""
AGE_RANGE_YEARS = (14, 80)
"""Ages [years] over which :func:`risk_factor` accepts an exposure, from its start b to its end
b + n: working ages, and far inside the age (98 years) at which S_ui - c of Annex B vanishes."""
S_ED_ZONES_MPA = (0.5, 0.8)
"""S_ed [MPa] below which an adverse health effect is of low probability, above which it is of
high probability (ISO 2631-5:2004, Annex B guidance)."""
R_ZONES = (0.8, 1.2)
"""The same limits for the risk factor R (ISO 2631-5:2004, Annex B guidance)."""


def lumbar_response_z(acceleration_m_s2, fs_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """(t_s, a_lz_m_s2): ISO 2631-5's lumbar response (Annex A, z-axis network) to the seat's
    vertical acceleration ``acceleration_m_s2`` [m/s^2], sampled uniformly at ``fs_hz`` [Hz] from
    rest (gravity removed).

    The signal is first brought to 160 Hz by :func:`scipy.signal.resample_poly`: a linear-phase
    Kaiser-windowed FIR anti-alias filter at the new Nyquist frequency (80 Hz) applied by the
    polyphase method for the rational ratio up/down nearest fs_hz / 160 (denominator <= 1000), the
    record extended by its end values. Linear phase keeps the shape and timing of shock pulses,
    which a recursive anti-alias filter (Chrono uses a causal 4-pole 75 Hz Butterworth and linear
    interpolation) would delay and distort, and the filter suppresses everything the 160 Hz grid
    would fold back. The network then runs on that grid as if at exactly 160 Hz (the grid's rate,
    fs_hz x up / down, is within 0.1 %; exact for the usual rates). ``t_s`` is that grid from 0;
    the response lags the seat by one sample (6.25 ms), as the network sees past inputs only.

    ValueError for a rate below 160 Hz (the network cannot be fed by upsampling information that
    is not there) or not finite, and for an empty, multi-dimensional or non-finite signal."""
    fs = _checked_rate(fs_hz)
    a = _checked_signal(acceleration_m_s2, "acceleration_m_s2")
    ratio = Fraction(fs / LUMBAR_SAMPLING_HZ).limit_denominator(_RATE_DENOMINATOR_LIMIT)
    up, down = ratio.denominator, ratio.numerator
    seat = a if up == down else resample_poly(a, up, down, padtype="edge")
    lumbar = _z_network(seat)
    return np.arange(lumbar.size) * down / (fs * up), lumbar


def _z_network(seat_m_s2: np.ndarray) -> np.ndarray:
    """a_lz of the z network (module docstring) for the 160 Hz seat acceleration, from rest."""
    n = seat_m_s2.size
    padded = np.concatenate([np.zeros(_INPUT_DELAYS), seat_m_s2])
    past_seat = sliding_window_view(padded, _INPUT_DELAYS)[:n, ::-1]          # row t: a_sz(t-1) .. a_sz(t-8)
    drive = past_seat @ _NETWORK_WEIGHTS[_RESPONSE_DELAYS:-1] + _NETWORK_WEIGHTS[-1]
    feedback = _NETWORK_WEIGHTS[:_RESPONSE_DELAYS]
    past_response = np.zeros(_RESPONSE_DELAYS)                                # a_lz(t-1) .. a_lz(t-4)
    lumbar = np.empty(n)
    for t in range(n):
        lumbar[t] = np.tanh(drive[t] + past_response @ feedback) @ _OUTPUT_WEIGHTS + _OUTPUT_BIAS
        past_response[1:] = past_response[:-1]
        past_response[0] = lumbar[t]
    return lumbar


def response_peaks_z(a_lz_m_s2) -> np.ndarray:
    """The peaks A_z,i [m/s^2] of the lumbar response ``a_lz_m_s2``, in time order: as ISO
    2631-5:2004 defines them for eq. (1), the peak values of the response between two consecutive
    zero crossings, for z the positive ones only (compression of the spine); as Chrono's
    ``ChISO2631_Shock_SeatCushionLogger::CalcPeaks`` takes them with ``vertical = true``.

    Each run of positive samples between non-positive ones gives one peak, its largest value.
    A run cut by the start or end of the record counts too (its largest value so far), so that a
    shock at the end of a record is not lost; Chrono's ``CalcPeaks`` drops the last one. Negative
    half-waves (the spine unloading) give no peak."""
    a = _checked_signal(a_lz_m_s2, "a_lz_m_s2")
    rises = np.diff(np.concatenate([[0], (a > 0).astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(rises == 1), np.flatnonzero(rises == -1)
    if starts.size == 0:
        return np.empty(0)
    bounds = np.column_stack([starts, ends]).ravel()
    return np.maximum.reduceat(np.append(a, 0.0), bounds)[::2]


def acceleration_dose_z(peaks) -> float:
    """D_z = (sum_i A_z,i^6)^(1/6) [m/s^2] of the peaks (ISO 2631-5:2004, eq. (1)); 0 for none.
    The sum is scaled by the largest peak, so that no sixth power overflows."""
    a = np.asarray(peaks, dtype=float).ravel()
    if not np.all(np.isfinite(a)) or np.any(a < 0):
        raise InputError(f"peaks: allowed finite values >= 0 [m/s^2] (the positive peaks A_z,i), got "
                         f"min {a.min() if a.size else 'n/a'}")
    largest = float(a.max()) if a.size else 0.0
    if largest == 0.0:
        return 0.0
    return largest * float(np.sum((a / largest) ** 6)) ** (1.0 / 6.0)


def daily_dose(D: float, measured_s: float, daily_s: float) -> float:
    """D_zd = D (t_d / t_m)^(1/6) [m/s^2]: the dose D [m/s^2] measured over ``measured_s`` [s]
    extended to a daily exposure of ``daily_s`` [s] (ISO 2631-5:2004, eq. (2))."""
    _check_number("D", D, low=0.0, text="a finite dose >= 0 [m/s^2]")
    _check_number("measured_s", measured_s, low=0.0, open_low=True, text="a finite duration > 0 [s]")
    _check_number("daily_s", daily_s, low=0.0, text="a finite duration >= 0 [s]")
    return float(D) * (float(daily_s) / float(measured_s)) ** (1.0 / 6.0)


def compression_dose_mpa(D_zd: float, m_z: float = M_Z_MPA_PER_M_S2) -> float:
    """S_ed = m_z D_zd [MPa]: the daily equivalent static compression dose of the z axis
    (ISO 2631-5:2004, Annex B, eq. (B.1) with the z term only), m_z in MPa/(m/s^2)."""
    _check_number("D_zd", D_zd, low=0.0, text="a finite daily dose >= 0 [m/s^2]")
    _check_number("m_z", m_z, low=0.0, open_low=True, text="a finite factor > 0 [MPa/(m/s^2)]")
    return float(m_z) * float(D_zd)


def risk_factor(S_ed_mpa: float, start_age_years: float, exposure_years: int, days_per_year: float = 240,
                c_mpa: float = STATIC_STRESS_MPA) -> float:
    """R = ( sum_{i=1..n} ( S_ed N^(1/6) / (S_ui - c) )^6 )^(1/6) (ISO 2631-5:2004, Annex B,
    eqs. (B.2) and (B.3)), with S_ui = 6.75 - 0.066 (b + i) MPa the spine's ultimate strength in
    the i-th year of exposure, b = ``start_age_years``, n = ``exposure_years`` (an integer >= 1),
    N = ``days_per_year`` of exposure at the daily dose S_ed = ``S_ed_mpa`` [MPa] and c the static
    stress [MPa]. The ages b .. b + n must lie in :data:`AGE_RANGE_YEARS`."""
    _check_number("S_ed_mpa", S_ed_mpa, low=0.0, text="a finite stress >= 0 [MPa]")
    low_age, high_age = AGE_RANGE_YEARS
    _check_number("start_age_years", start_age_years, low=low_age, high=high_age - 1,
                  text=f"an age in [{low_age}, {high_age - 1}] years")
    _check_number("exposure_years", exposure_years, low=1, text="an integer >= 1 [years]")
    if not float(exposure_years).is_integer():
        raise InputError(f"exposure_years = {exposure_years!r} is out of range: allowed an integer >= 1 [years]")
    if start_age_years + exposure_years > high_age:
        raise InputError(f"exposure_years = {exposure_years!r} is out of range: allowed <= "
                         f"{high_age - start_age_years:g} with start_age_years = {start_age_years!r} (the exposure "
                         f"must end by age {high_age})")
    _check_number("days_per_year", days_per_year, low=0.0, high=366.0, open_low=True,
                  text="a number of days in (0, 366]")
    intercept, slope = ULTIMATE_STRENGTH_MPA
    weakest_mpa = intercept - slope * (start_age_years + exposure_years)
    _check_number("c_mpa", c_mpa, low=0.0, high=weakest_mpa, open_high=True,
                  text=f"a finite stress >= 0 and below S_ui = {weakest_mpa:.3f} MPa at the end of the exposure")
    years = np.arange(1, int(exposure_years) + 1)
    margin_mpa = intercept - slope * (start_age_years + years) - c_mpa
    yearly = float(S_ed_mpa) * float(days_per_year) ** (1.0 / 6.0) / margin_mpa
    return float(np.sum(yearly ** 6)) ** (1.0 / 6.0)


def health_assessment(S_ed_mpa: float, R: float) -> dict:
    """ISO 2631-5:2004 Annex B's reading of S_ed [MPa] and R: each "low" (S_ed < 0.5 MPa, R < 0.8:
    low probability of an adverse health effect), "high" (S_ed > 0.8 MPa, R > 1.2: high
    probability) or "moderate" between. Keys ``compression_dose_zone``, ``risk_factor_zone``,
    ``method`` and ``left_out``."""
    _check_number("S_ed_mpa", S_ed_mpa, low=0.0, text="a finite stress >= 0 [MPa]")
    _check_number("R", R, low=0.0, text="a finite risk factor >= 0")
    return {"compression_dose_zone": _zone(S_ed_mpa, S_ED_ZONES_MPA),
            "risk_factor_zone": _zone(R, R_ZONES),
            "method": "ISO 2631-5:2004: Annex A z-axis recurrent neural network of the seat's vertical acceleration "
                      "at 160 Hz, positive peaks between zero crossings, D_z = (sum A_z,i^6)^(1/6), "
                      "D_zd = D_z (t_d/t_m)^(1/6), S_ed = m_z D_zd (m_z = 0.032 MPa/(m/s^2)), Annex B risk factor R",
            "left_out": "the x and y axes are not modelled (vertical model): S_ed is the z dose's m_z D_zd alone, "
                        "without the standard's m_x D_xd and m_y D_yd terms"}


def _zone(value: float, limits: tuple[float, float]) -> str:
    low, high = limits
    return "low" if value < low else "high" if value > high else "moderate"


def _checked_rate(fs_hz) -> float:
    if isinstance(fs_hz, bool) or not isinstance(fs_hz, (int, float, np.number)) or not math.isfinite(fs_hz) \
            or fs_hz < LUMBAR_SAMPLING_HZ:
        raise InputError(f"fs_hz = {fs_hz!r} is out of range: allowed a finite sampling rate >= "
                         f"{LUMBAR_SAMPLING_HZ:g} Hz (the ISO 2631-5 network runs at {LUMBAR_SAMPLING_HZ:g} Hz)")
    return float(fs_hz)


def _checked_signal(values, name: str) -> np.ndarray:
    a = np.asarray(values, dtype=float)
    if a.ndim != 1 or a.size == 0:
        raise InputError(f"{name}: allowed a non-empty 1-D array, got shape {a.shape}")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise InputError(f"{name} has {bad.size} non-finite samples (NaN or inf), the first at index {bad[0]}")
    return a


def _check_number(name: str, value, low: float, text: str, high: float = math.inf, open_low: bool = False,
                  open_high: bool = False) -> None:
    """ValueError naming ``name``, its value and the allowed range ``text`` unless ``value`` is a
    finite real number within [low, high] (ends open as told)."""
    ok = not isinstance(value, bool) and isinstance(value, (int, float, np.number)) and math.isfinite(value) \
        and (value > low if open_low else value >= low) and (value < high if open_high else value <= high)
    if not ok:
        raise InputError(f"{name} = {value!r} is out of range: allowed {text}")
