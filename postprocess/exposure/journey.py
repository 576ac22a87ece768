"""A journey's exposure per seat, composed from its segments' records, and the verdicts on it.

Each segment contributes its records' sums (:class:`~postprocess.exposure.seat.SeatRecord`),
counted ``weight`` times: a random road's records stand for the time driven on it (weight =
driven time / simulated-and-counted time, so a missing record only thins the statistics); an
event or a profile's one record counts once per event or crossing. Energies, fourth powers and
sixth powers of the ISO 2631-5 peaks add; peaks and MTVV take the largest.

The day is ``journeys_per_day`` journeys. The verdicts (each with its method, inputs and what
it leaves out):

- ISO 2631-1:1997 (Wk, z, seat surface): A(8), VDV over the journey, the day and scaled to 8 h,
  the Annex B health guidance caution zone on both lines, the Annex C comfort reactions, the
  EU directive 2002/44/EC action and limit values, the 6.3.3 rule for when RMS is not enough;
- BS 6841 (Wb): the weighted RMS, A(8) and VDV beside Wk's;
- ISO 2631-5:2004 (z only): D_z, the daily dose D_zd, S_ed and the risk factor R;
- the model's own spine (paper element 5): the same dose from its peaks, and its peak force.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from postprocess.exposure import daily as exposure
from postprocess.iso2631 import part5 as iso2631_5

EIGHT_HOURS_S = 28800.0
"""The reference duration of A(8) and VDV(8) [s]."""
PEAK_PERCENTILES = (50.0, 90.0, 99.0)
"""Percentiles of the per-shock peaks reported (weighted by how often each record counts)."""
EXCEEDANCE_POINTS = 400
"""Points kept of each exceedance curve (peaks per journey above a level) in the report."""
LEFT_OUT = ("seat-back (x axis)", "feet on the floor", "x and y axes at the seat surface (vertical model)",
            "rotational axes")
"""What a vertical model's seat-surface z verdicts cannot include."""


@dataclass(frozen=True)
class SegmentRecords:
    """One segment's finished records for one seat: ``duration_s`` [s] the time it adds to the
    journey (0 during another segment), ``count`` its events or crossings (None: a random road
    driven for ``driven_s``), ``records`` its :class:`~postprocess.exposure.seat.SeatRecord` s."""

    name: str
    kind: str
    duration_s: float
    driven_s: float
    count: int | None
    during: str | None
    records: tuple

    @property
    def weight(self) -> float:
        """How many times each record counts."""
        if self.count is not None:
            return float(self.count)
        return self.driven_s / sum(r.duration_s for r in self.records)

    @property
    def exposed_s(self) -> float:
        """The time [s] of vibration the segment stands for (an event's simulated time counts)."""
        return self.weight * sum(r.duration_s for r in self.records)


def _sum(segment: SegmentRecords, weighting: str, key: str) -> float:
    return segment.weight * sum(r.weighted[weighting][key] for r in segment.records)


def _largest(segment: SegmentRecords, weighting: str, key: str) -> float:
    return max(r.weighted[weighting][key] for r in segment.records)


def _dose(segments, kind: str) -> float:
    """(sum of weight x D_record^6)^(1/6): the dose of ISO 2631-5 eq. (2) over all counted peaks."""
    sixth = sum(s.weight * iso2631_5.acceleration_dose_z(getattr(r, f"{kind}_peaks_m_s2")) ** 6
                for s in segments for r in s.records)
    return float(sixth ** (1 / 6))


def _weighted_percentiles(values: np.ndarray, weights: np.ndarray, percentiles) -> list[float]:
    """Percentiles of ``values`` each counted ``weights`` times (the empirical distribution)."""
    if not len(values):
        return [0.0 for _ in percentiles]
    order = np.argsort(values)
    cumulative = np.cumsum(weights[order]) / np.sum(weights)
    return [float(values[order][min(np.searchsorted(cumulative, p / 100.0), len(values) - 1)]) for p in percentiles]


def _peak_distribution(segments, kind: str) -> dict:
    values = np.concatenate([getattr(r, f"{kind}_peaks_m_s2") for s in segments for r in s.records] or [np.zeros(0)])
    weights = np.concatenate([np.full(len(getattr(r, f"{kind}_peaks_m_s2")), s.weight)
                              for s in segments for r in s.records] or [np.zeros(0)])
    order = np.argsort(values)[::-1]
    above = np.cumsum(weights[order])                      # peaks per journey at or above each level
    keep = np.unique(np.linspace(0, len(order) - 1, min(len(order), EXCEEDANCE_POINTS)).astype(int))
    return {"peaks_per_journey": float(np.sum(weights)), "largest_m_s2": float(values.max()) if len(values) else 0.0,
            **{f"p{p:g}_m_s2": v for p, v in zip(PEAK_PERCENTILES, _weighted_percentiles(values, weights,
                                                                                         PEAK_PERCENTILES))},
            "exceedance": {"level_m_s2": values[order][keep].tolist(), "per_journey": above[keep].tolist()}}


def segment_summary(segment: SegmentRecords) -> dict:
    """A segment's own ISO 2631-1 measures (Wk and Wb), the 6.3.3 rule and its ISO 2631-5 dose."""
    out = {"name": segment.name, "type": segment.kind, "duration_s": segment.duration_s,
           "exposed_s": segment.exposed_s, "records": len(segment.records), "record_weight": segment.weight,
           "during": segment.during}
    for w in ("Wk", "Wb"):
        rms = float(np.sqrt(_sum(segment, w, "energy_m2_s3") / segment.exposed_s))
        vdv = float(_sum(segment, w, "fourth_power_m4_s7") ** 0.25)
        out[w] = {"weighted_rms_m_s2": rms, "vdv_m_s1_75": vdv, "mtvv_m_s2": _largest(segment, w, "mtvv_m_s2"),
                  "peak_m_s2": _largest(segment, w, "peak_m_s2")}
    wk = out["Wk"]
    out["Wk"]["crest_factor"] = wk["peak_m_s2"] / wk["weighted_rms_m_s2"] if wk["weighted_rms_m_s2"] > 0 else float("inf")
    out["rms_method"] = exposure.rms_method_adequacy(wk["crest_factor"], wk["mtvv_m_s2"], wk["weighted_rms_m_s2"],
                                                     wk["vdv_m_s1_75"], segment.exposed_s)
    out["comfort"] = exposure.comfort_reaction(wk["weighted_rms_m_s2"])
    out["iso2631_5_dose_m_s2"] = _dose([segment], "lumbar")
    out["spine_dose_m_s2"] = _dose([segment], "spine")
    return out


def seat_journey(passenger: str, segments: list[SegmentRecords], journey_s: float, pattern: dict,
                 missing: list | None = None) -> dict:
    """Every verdict of one seat over the journey, driven ``pattern["journeys_per_day"]`` times a
    day (``pattern``: :class:`~exudyn_models.studies.analysis_types.journey.ExposurePattern` as a dict). ``missing``:
    the records that failed or did not run; with any, the verdicts are marked incomplete."""
    per_day = float(pattern["journeys_per_day"])
    day_s = per_day * journey_s
    weighted = {}
    for w in ("Wk", "Wb"):
        a8 = exposure.daily_exposure_a8([(float(np.sqrt(_sum(s, w, "energy_m2_s3") / s.exposed_s)),
                                          per_day * s.exposed_s) for s in segments])
        vdv_journey = exposure.total_vdv([_sum(s, w, "fourth_power_m4_s7") ** 0.25 for s in segments])
        vdv_day = exposure.scaled_vdv(vdv_journey, journey_s, day_s)
        weighted[w] = {"equivalent_rms_m_s2": a8 * float(np.sqrt(EIGHT_HOURS_S / day_s)), "a8_m_s2": a8,
                       "vdv_journey_m_s1_75": vdv_journey, "vdv_day_m_s1_75": vdv_day,
                       "vdv8_m_s1_75": exposure.scaled_vdv(vdv_day, day_s, EIGHT_HOURS_S),
                       "mtvv_m_s2": max(_largest(s, w, "mtvv_m_s2") for s in segments),
                       "peak_m_s2": max(_largest(s, w, "peak_m_s2") for s in segments)}
    wk = weighted["Wk"]
    crest = wk["peak_m_s2"] / wk["equivalent_rms_m_s2"]
    inputs = {"journey_s": journey_s, "journeys_per_day": per_day, "daily_exposure_s": day_s,
              "segments": [s.name for s in segments]}
    iso1 = {**wk, "crest_factor": crest,
            "rms_method": exposure.rms_method_adequacy(crest, wk["mtvv_m_s2"], wk["equivalent_rms_m_s2"],
                                                       wk["vdv_journey_m_s1_75"], journey_s),
            "health_guidance": exposure.health_guidance_zone(wk["equivalent_rms_m_s2"], day_s,
                                                             vdv=wk["vdv_day_m_s1_75"]),
            "comfort": exposure.comfort_reaction(wk["equivalent_rms_m_s2"]),
            "eu_directive": exposure.eu_directive_2002_44(wk["a8_m_s2"], wk["vdv_day_m_s1_75"]),
            "method": "ISO 2631-1:1997, z axis at the seat surface, Wk weighting, factor k = 1: A(8) from the "
                      "segments' weighted RMS and durations (Annex B), VDV by the fourth-power sum (eq. (6)) scaled "
                      "by (T_day / T)^(1/4), Annex B.3 caution zone on eqs. (B.1) and (B.2), Annex C comfort, "
                      "EU directive 2002/44/EC, the basic method's limits of 6.3.3",
            "inputs": inputs, "left_out": list(LEFT_OUT)}
    d_z = _dose(segments, "lumbar")
    d_zd = iso2631_5.daily_dose(d_z, journey_s, day_s)
    s_ed = iso2631_5.compression_dose_mpa(d_zd)
    r = iso2631_5.risk_factor(s_ed, pattern["start_age_years"], pattern["exposure_years"], pattern["days_per_year"])
    iso5 = {"acceleration_dose_m_s2": d_z, "daily_dose_m_s2": d_zd, "compression_dose_mpa": s_ed, "risk_factor": r,
            "assessment": iso2631_5.health_assessment(s_ed, r), "peaks": _peak_distribution(segments, "lumbar"),
            "method": "ISO 2631-5:2004, multiple shocks, z axis only: the lumbar response by the standard's "
                      "recurrent neural network at 160 Hz, peaks A_z,i, D_z = (sum A_z,i^6)^(1/6), "
                      "D_zd = D_z (t_d / t_m)^(1/6), S_ed = m_z D_zd (m_z = 0.032 MPa per m/s^2), R over the "
                      "exposure years (Annex B)",
            "inputs": {**inputs, **{k: pattern[k] for k in ("days_per_year", "exposure_years", "start_age_years")}},
            "left_out": ["the x and y doses D_x, D_y (m_x = 0.015, m_y = 0.035 MPa per m/s^2): the model is vertical, "
                         "so S_ed holds the z term only", *LEFT_OUT[:2]]}
    d_spine = _dose(segments, "spine")
    spine = {"acceleration_dose_m_s2": d_spine, "daily_dose_m_s2": iso2631_5.daily_dose(d_spine, journey_s, day_s),
             "dose_over_iso2631_5": d_spine / d_z if d_z > 0 else float("nan"),
             "peak_force_N": max(r.spine_peak_force_N for s in segments for r in s.records),
             "peaks": _peak_distribution(segments, "spine"),
             "method": "the paper's element 5 (pelvis-torso, eqs. (6)-(7)): its compressive force above the static "
                       "load over the mass it carries (torso, viscera, head), peaks by ISO 2631-5's rule, the same "
                       "sixth-power dose",
             "inputs": inputs, "left_out": ["the spine's own bending and shear (a vertical chain)"]}
    return {"passenger": passenger, "complete": not missing, "missing_records": list(missing or []),
            "iso2631_1": iso1, "bs6841_wb": {**weighted["Wb"], "method": "BS 6841:1987 Wb weighting beside Wk; "
                                             "the same composition, no verdict", "inputs": inputs,
                                             "left_out": list(LEFT_OUT)},
            "iso2631_5": iso5, "model_spine": spine, "segments": [segment_summary(s) for s in segments]}
