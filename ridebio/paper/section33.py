"""Section 3.3: random roads. Monte Carlo ensembles through the study engine, Figs. 14-16.

Ensembles of 300 samples (roads of 1000 m) for class A at 120 km/h, the class B-C border
(S_g = 32e-6) at 60 and 120 km/h, and class C at 60 km/h; averages over the first 10, 100 and
300 samples, against eq. (11).
"""
from __future__ import annotations

import json
import time
from pathlib import Path

from exudyn_models.analyses.ensemble_bands import ensemble_band_ratios
from exudyn_models.analyses.random_ensemble import ensemble_summary, road_track_width_m
from exudyn_models.core.files import write_json, write_netcdf
from exudyn_models.model.registry import build_model
from exudyn_models.solver.integration import DEFAULT_STEP_S
from exudyn_models.studies.analysis_types.random_road import ensemble_cases
from exudyn_models.studies.cases import case_parameters, run_case
from exudyn_models.studies.engine import CasesFailed, run_study, shared_local_cluster
from ridebio.paper.statements import Statement, render

LENGTH_M = 1000.0
F_MAX_HZ = 25.0
SAMPLES = 300
ENSEMBLES = {"A_120": ({"road_class": "A"}, 120.0), "BC_60": ({"sg_ref": 32e-6}, 60.0),
             "BC_120": ({"sg_ref": 32e-6}, 120.0), "C_60": ({"road_class": "C"}, 60.0)}


def run_ensemble(out: Path, name: str, road: dict, samples=SAMPLES, seed=0, damper="constant", workers=None,
                 progress=True):
    """Run (or resume) one ensemble in ``out/data/ensemble_<name>``; return (cases, model)."""
    cases = ensemble_cases("coupled", road, samples, seed, {"damper": damper})
    summary = run_study(cases, out / "data" / f"ensemble_{name}", run_case, workers=workers,
                        progress=progress, name=f"random road {name}")
    if summary.failed:
        raise CasesFailed(f"{name}: {len(summary.failed)} samples failed, first: {summary.failed[0]['error']}")
    return cases, build_model("coupled", case_parameters({"damper": damper}))


def _band_ratios(ensemble, model, cases) -> dict:
    """Per mass (wheel, pelvis), per band of :data:`~exudyn_models.analyses.ensemble_bands.PSD_BANDS_HZ`:
    the mean PSD against eq. (11) (band power and median ratios) and against eq. (11) as the
    Welch estimate sees it (:mod:`exudyn_models.analyses.ensemble_bands`)."""
    step = cases[0].spec.get("run", {}).get("step_s") or DEFAULT_STEP_S
    ratios = ensemble_band_ratios(ensemble, model, step, road_track_width_m(model, ensemble.road))
    return {m: ratios[m] for m in ("wheel", "pelvis")}


def figures_14_16(out: Path, workers=None, progress=True, damper="constant", sg_unit="cycle"):
    """Figs. 14-16 and the numbers for the report. ``sg_unit = "rad"`` reads the paper's road
    values per rad/m instead of per cycle/m (see :mod:`exudyn_models.roads.random`)."""
    from postprocess.plots.figures import (  # matplotlib: only when figures are drawn
        plot_cumulative_rms,
        plot_psd_family,
    )

    out = Path(out)
    numbers, files, results = {"damper": damper, "sg_unit": sg_unit}, [], {}
    variant = damper + ("" if sg_unit == "cycle" else f"_sg_per_{sg_unit}")
    with shared_local_cluster(workers):          # one cluster for the four ensembles
        for name, (road_kind, speed) in ENSEMBLES.items():
            road = {**road_kind, "speed_kmh": speed, "length_m": LENGTH_M, "f_max_hz": F_MAX_HZ}
            if sg_unit != "cycle":
                road["sg_unit"] = sg_unit
            start = time.perf_counter()
            cases, model = run_ensemble(out, f"{name}_{variant}", road, damper=damper, workers=workers, progress=progress)
            folder = out / "data" / f"ensemble_{name}_{variant}"
            per_m, bands = {}, {}
            for m in (10, 100, 300):
                ensemble = ensemble_summary(cases[:m], folder, model, road)
                per_m[m] = (ensemble.as_dict(), ensemble.to_dataset())
                bands[str(m)] = _band_ratios(ensemble, model, cases)
            results[name] = per_m
            worker_time = sum(json.loads(p.read_text())["wall_time_s"] for p in (folder / "cases").glob("*.json"))
            s300, d300 = per_m[300]
            numbers[name] = {
                "wall_time_s": time.perf_counter() - start, "worker_time_s": worker_time,
                "large_amplitude_samples": s300["large_amplitude_samples"], "large_amplitude_seeds": s300["large_amplitude_seeds"],
                "psd_band_ratios": bands,
                "seat_separation_samples": s300["seat_separation_samples"],
                "rms": s300["rms_acceleration_m_s2"], "linear_rms": s300["linear_rms_acceleration_m_s2"],
                "rms_without_large": s300["rms_acceleration_without_large_m_s2"], "iso2631": s300["iso2631"],
            }
            write_netcdf(out / "data" / f"ensemble_{name}_{variant}.nc", d300)
    a = results["A_120"]
    unit = "" if sg_unit == "cycle" else f", S_g per {sg_unit}/m"
    files.append(plot_psd_family([(f"mean of m = {m} samples", ds) for m, (_, ds) in a.items()], ("wheel", "pelvis"),
                                 out / f"fig14_{variant}.png", f"Fig. 14: class A road, 120 km/h, {damper} damper{unit}"))
    files.append(plot_cumulative_rms([(f"mean of m = {m} samples", ds) for m, (_, ds) in a.items()], ("wheel", "pelvis"),
                                     out / f"fig15_{variant}.png",
                                     f"Fig. 15: cumulative RMS, class A road, 120 km/h, {damper} damper{unit}"))
    files.append(plot_psd_family([(f"{v} km/h, m = {m} samples", results[f"BC_{v}"][m][1],
                                   {"color": color, "ls": ls, "lw": 1.0})
                                  for v, color in ((60, "C0"), (120, "C3")) for m, ls in ((10, ":"), (100, "-."), (300, "-"))],
                                 ("wheel", "pelvis"), out / f"fig16_{variant}.png",
                                 f"Fig. 16: class B-C road (S_g = 32e-6 m^2/({sg_unit}/m)), 60 and 120 km/h, "
                                 f"{damper} damper"))
    write_json(out / "data" / f"figs14_16_numbers_{variant}.json", numbers, indent=1)
    return files, numbers


def _rms_ratios(entry, key="rms"):
    return {m: entry[key][m] / entry["linear_rms"][m] for m in ("wheel", "pelvis")}


def _ratios(n, name, m, entry=None):
    """The band power ratios to eq. (11), per mass and band."""
    r = (entry or n[name])["psd_band_ratios"][str(m)]
    return "; ".join(f"{k} " + ", ".join(f"{band} {v['power']:.3f}" for band, v in r[k].items()) for k in ("wheel", "pelvis"))


def _powers(n, name, m):
    r = n[name]["psd_band_ratios"][str(m)]
    return {(k, band): v["power"] for k in ("wheel", "pelvis") for band, v in r[k].items()}


def _rms(n, name):
    r = _rms_ratios(n[name])
    return f"RMS nonlinear / eq. (11): wheel {r['wheel']:.3f}, pelvis {r['pelvis']:.3f}"


def _close_to_linear(n, name, ms, tolerance):
    return all(abs(v - 1) < tolerance for m in ms for v in _powers(n, name, m).values())


def _converged(n):
    final = _powers(n, "A_120", 300)
    return all(abs(v - final[key]) < 0.1 for m in (10, 100) for key, v in _powers(n, "A_120", m).items())


def _class_c_text(n):
    c60 = n["C_60"]
    without = ""
    if c60["large_amplitude_samples"] and c60.get("rms_without_large"):
        r = _rms_ratios(c60, "rms_without_large")
        without = f"; without them: wheel {r['wheel']:.3f}, pelvis {r['pelvis']:.3f}"
    return (f"{c60['large_amplitude_samples']} of 300 by the RMS rule, {c60.get('seat_separation_samples', 0)} with the "
            "pelvis off the seat (road faded in over 2 s; the road-start study, `ridebio road-start`, applies it abruptly); "
            + _rms(n, "C_60") + without)


SECTION_33_STATEMENTS = (
    Statement("Fig. 14: class A at 120 km/h, the nonlinear spectra coincide with the linear theory of eq. (11)",
              lambda n: "band power of the mean PSD over eq. (11), m = 300: " + _ratios(n, "A_120", 300),
              lambda n: _close_to_linear(n, "A_120", (300,), 0.05)),
    Statement("Fig. 14: the averages converge rapidly: m = 10, 100, 300 virtually coincide",
              lambda n: "; ".join(f"m = {m}: {_ratios(n, 'A_120', m)}" for m in (10, 100, 300)),
              _converged),
    Statement("Fig. 16: class B-C at 60 km/h is very close to the linear model",
              lambda n: "m = 300: PSD " + _ratios(n, "BC_60", 300) + "; " + _rms(n, "BC_60"),
              lambda n: _close_to_linear(n, "BC_60", (300,), 0.1)),
    Statement("Fig. 16: class B-C at 120 km/h, m = 10 and 100 almost coincide with the linear model",
              lambda n: f"m = 10: {_ratios(n, 'BC_120', 10)}; m = 100: {_ratios(n, 'BC_120', 100)}",
              lambda n: _close_to_linear(n, "BC_120", (10, 100), 0.1)),
    Statement("Fig. 16: class B-C at 120 km/h: one of 300 samples has excessive amplitude and spoils the average",
              lambda n: (f"{n['BC_120']['large_amplitude_samples']} large-amplitude samples (wheel RMS above median + "
                         "5 x 1.4826 MAD); m = 300: PSD " + _ratios(n, "BC_120", 300) + "; " + _rms(n, "BC_120")),
              lambda n: n["BC_120"]["large_amplitude_samples"] >= 1),
    Statement("class C at 60 km/h: 22 of the first 300 samples have excessive amplitude, the main reason for the "
              "deviation from the linear model", _class_c_text, lambda n: n["C_60"]["large_amplitude_samples"] > 0),
    Statement("the larger the speed, the larger the spectral density",
              lambda n: ("pelvis RMS at 60 / 120 km/h (B-C): "
                         f"{n['BC_60']['rms']['pelvis']:.3f} / {n['BC_120']['rms']['pelvis']:.3f} m/s^2"),
              lambda n: n["BC_120"]["rms"]["pelvis"] > n["BC_60"]["rms"]["pelvis"]),
)
"""Section 3.3's statements, over the numbers of :func:`figures_14_16`."""


def statements_section33(n: dict, other: dict | None = None) -> str:
    """The report's table of Section 3.3's statements against our numbers ``n`` (from
    :func:`figures_14_16`); ``other``: the same ensembles with another damper law or road-value
    unit, for a closing row on how far that moves the spectra."""
    table = render(SECTION_33_STATEMENTS, [n], "3.3")
    if not other:
        return table
    label = f"{other['damper']} damper" if other["damper"] != n["damper"] else f"S_g read per {other['sg_unit']}/m"
    moved = "; ".join(f"{name}: {_ratios(n, name, 300, other[name])}" for name in ENSEMBLES)
    return (f"{table}\n| (not in the paper) the same ensembles with the {label}: band power ratio to "
            f"eq. (11), m = 300 | {moved} | - |")
