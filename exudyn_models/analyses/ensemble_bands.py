"""An ensemble's mean PSD against linear theory per frequency band (Section 3.3).

Per band (:data:`PSD_BANDS_HZ`) and mass, four numbers: the band power of the ensemble's mean PSD
over that of eq. (11) on the same Welch frequencies (``power``), the median over the band's
frequencies of the ratio (``median``), and both again against eq. (11) as the ensemble's Welch
estimate sees it (``power_welch``, ``median_welch``: :func:`~exudyn_models.analyses.welch_expectation.expected_welch_psd`
of eq. (11)'s lines). A ratio that differs from 1 against eq. (11) but not against its Welch
expectation is the estimate's resolution (the window's main lobe over a resonance), not the model.
"""
from __future__ import annotations

import numpy as np

from exudyn_models.analyses.frequency_response import response_psd
from exudyn_models.analyses.random_ensemble import WELCH_SEGMENT_S, road_sg_ref
from exudyn_models.analyses.welch_expectation import expected_welch_psd
from exudyn_models.roads.random import harmonic_amplitudes

PSD_BANDS_HZ = ((0.5, 2.0), (2.0, 8.0), (8.0, 25.0))
"""The bands [Hz]: the body and pelvis modes, the human body's vertical resonances, the wheel hop."""


def band_label(band) -> str:
    return f"{band[0]:g}-{band[1]:g} Hz"


def welch_expected_linear(model, road: dict, sg_ref: float, frequencies_hz, fs_hz: float, points: int,
                          track_width_m=None) -> dict:
    """Per mass, eq. (11)'s line spectrum (the road's lines n v0 / L up to f_max, powers S(f_n) v0 / L)
    through Welch's estimate (Hann, ``points`` per segment at ``fs_hz``): its expectation at
    ``frequencies_hz`` up to f_max (NaN above)."""
    v0 = road["speed_kmh"] / 3.6
    n, _, omega0 = harmonic_amplitudes(sg_ref, road["length_m"], v0, road["f_max_hz"])
    lines = n * omega0 / (2 * np.pi)
    linear = response_psd(model, lines, sg_ref, v0, coherence=road.get("coherence", "isotropic"),
                          track_width_m=track_width_m)
    f = np.asarray(frequencies_hz, dtype=float)
    inside = f <= road["f_max_hz"]
    expected = np.full((len(model.mass_names), f.size), np.nan)
    expected[:, inside] = expected_welch_psd(f[inside], lines, np.array([linear[m] for m in model.mass_names]) * lines[0],
                                             points, fs_hz)
    return dict(zip(model.mass_names, expected))


def band_ratios(frequencies_hz, psd_mean: dict, psd_linear: dict, psd_welch: dict, bands=PSD_BANDS_HZ) -> dict:
    """{mass: {band label: {"power", "median", "power_welch", "median_welch"}}} of the mean PSD
    against eq. (11) (``psd_linear``) and its Welch expectation (``psd_welch``), each a dict of
    arrays on ``frequencies_hz``; a band beyond the road's f_max is cut there."""
    f = np.asarray(frequencies_hz, dtype=float)
    out = {}
    for m, mean in psd_mean.items():
        lin, welch = np.asarray(psd_linear[m]), np.asarray(psd_welch[m])
        per = {}
        for band in bands:
            sel = (f >= band[0]) & (f <= band[1]) & np.isfinite(lin) & np.isfinite(welch)
            if not sel.any():
                continue
            per[band_label(band)] = {
                "power": float(np.sum(mean[sel]) / np.sum(lin[sel])),
                "median": float(np.median(mean[sel] / lin[sel])),
                "power_welch": float(np.sum(mean[sel]) / np.sum(welch[sel])),
                "median_welch": float(np.median(mean[sel] / welch[sel])),
            }
        out[m] = per
    return out


def ensemble_band_ratios(ensemble, model, step_s: float, track_width_m=None, without_large=False) -> dict:
    """:func:`band_ratios` of an :class:`~exudyn_models.analyses.random_ensemble.Ensemble` (its mean PSD, or
    without its large-amplitude samples) at the Welch settings its samples used (``step_s`` [s]:
    their time step; segments of WELCH_SEGMENT_S)."""
    fs_hz = 1.0 / step_s
    points = int(round(WELCH_SEGMENT_S * fs_hz))
    f = ensemble.frequency_hz
    mean = ensemble.psd_mean_without_large if without_large else ensemble.psd_mean
    welch = welch_expected_linear(model, ensemble.road, road_sg_ref(ensemble.road), f, fs_hz, points, track_width_m)
    return band_ratios(f, {m: mean[i] for i, m in enumerate(ensemble.mass)},
                       {m: ensemble.psd_linear[i] for i, m in enumerate(ensemble.mass)}, welch)
