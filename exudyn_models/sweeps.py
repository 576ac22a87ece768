"""Harmonic-road frequency sweeps through the study engine (Section 3.2, eq. (11) for the linear curves).

Each (model, amplitude, direction) is one engine case: a sequential-continuation sweep
(:mod:`exudyn_models.harmonic`), stored as ``cases/<id>.nc``. :func:`harmonic_sweep` runs the
sweeps of one amplitude and writes their data files, figures and per-frequency list; the
suspension damper is the project's constant c2 by default, and every output names the damper.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from . import json_output
from .cases import case_key, run_case, spec_model
from .frequency_response import linear_harmonic_response
from .harmonic import sweep_frequencies
from .study import CasesFailed, StudySummary, make_case, run_study

DIRECTIONS = ("up", "down")


def sweep_cases(amplitudes, fmin_hz, fmax_hz, df_hz, directions=DIRECTIONS, model="coupled", damper="constant",
                speed_kmh=None, vehicle=None):
    """Engine cases, one per (amplitude [m], direction); frequencies [Hz]; ``speed_kmh`` (v0) is
    needed by the half car, ``vehicle`` changes its ``[vehicle]`` values."""
    spec_model({"model": {"name": model}, "parameters": {}, "vehicle": vehicle}).base_delays_s(
        None if speed_kmh is None else speed_kmh / 3.6)                                  # a missing speed fails here
    sweep_frequencies(fmin_hz, fmax_hz, df_hz, "up")                                  # ranges and size, before any run
    cases = []
    for amplitude in amplitudes:
        for direction in directions:
            spec = {"analysis": "harmonic-sweep", "model": {"name": model}, "parameters": {"damper": damper},
                    "sweep": {"amplitude_m": float(amplitude), "fmin_hz": float(fmin_hz), "fmax_hz": float(fmax_hz),
                              "df_hz": float(df_hz), "direction": direction},
                    "run": {"user_functions": "symbolic"}}
            if speed_kmh is not None:
                spec["sweep"]["speed_kmh"] = float(speed_kmh)
            if vehicle:
                spec["vehicle"] = dict(vehicle)
            cases.append(make_case(spec, {"amplitude_m": float(amplitude), "direction": direction}, key=case_key(spec)))
    return cases


def run_sweeps(out: Path, amplitudes, fmin_hz, fmax_hz, df_hz, directions=DIRECTIONS, model="coupled",
               damper="constant", workers=None, progress=True, speed_kmh=None, vehicle=None):
    """Run (or resume) the sweeps in ``out``; return ({(amplitude, direction): Dataset}, engine summary)."""
    cases = sweep_cases(amplitudes, fmin_hz, fmax_hz, df_hz, directions, model, damper, speed_kmh, vehicle)
    summary = run_study(cases, out, run_case, workers=workers, progress=progress, name=f"sweeps {model}")
    if summary.failed:
        raise CasesFailed(f"{len(summary.failed)} sweeps failed, first: {summary.failed[0]['error']} "
                          f"(records in {Path(out) / 'failures'})")
    sweeps = {}
    for case in cases:
        with xr.open_dataset(Path(out) / "cases" / f"{case.case_id}.nc") as ds:
            sweeps[case.coordinates["amplitude_m"], case.coordinates["direction"]] = ds.load()
    return sweeps, summary


def linear_curves(model, amplitudes, fmin_hz, fmax_hz, calibration="tangent", speed_kmh=None):
    """{amplitude [m]: (frequencies [Hz], {variable: values})} of the model's linearization
    (eqs. (1), (11)), the variables named as in the sweep Datasets."""
    f = np.linspace(fmin_hz, fmax_hz, 600)
    curves = {}
    for a in amplitudes:
        r = linear_harmonic_response(model, a, f, calibration, None if speed_kmh is None else speed_kmh / 3.6)
        curves[a] = (f, {**{f"rms_acceleration_{m}": v for m, v in r["rms_acceleration_m_s2"].items()},
                         **{f"transmissibility_{m}": v for m, v in r["transmissibility"].items()}})
    return curves


def sweep_points(sweeps: dict) -> list[dict]:
    """One object per (amplitude, direction, frequency) of the sweeps {(amplitude, direction):
    Dataset}: classification, period, RMS accelerations [m/s^2], transmissibilities, contact loss."""
    points = []
    for (amplitude, direction), ds in sorted(sweeps.items()):
        masses = [v.removeprefix("rms_acceleration_") for v in ds.data_vars if v.startswith("rms_acceleration_")]
        parts = [v.removeprefix("transmissibility_") for v in ds.data_vars if v.startswith("transmissibility_")]
        contacts = [v for v in ds.data_vars if v.endswith(("tyre_liftoff", "seat_separation"))]
        for i, f in enumerate(ds.frequency.values):
            period = ds.period.values[i]
            points.append({
                "frequency_hz": float(f), "amplitude_m": amplitude, "direction": direction,
                "damper": ds.attrs.get("damper"), "classification": str(ds.classification.values[i]),
                "period": None if np.isnan(period) else int(period),
                "zero_one_K": None if np.isnan(ds.zero_one_K.values[i]) else float(ds.zero_one_K.values[i]),
                "convergence_mismatch": float(ds.convergence_mismatch.values[i]),
                "periods_integrated": int(ds.periods_integrated.values[i]),
                "rms_acceleration_m_s2": {m: float(ds[f"rms_acceleration_{m}"].values[i]) for m in masses},
                "transmissibility": {m: float(ds[f"transmissibility_{m}"].values[i]) for m in parts},
                "contact_loss": {c: bool(ds[c].values[i]) for c in contacts},
            })
    return points


TRANSMISSIBILITY = (("transmissibility_pelvis", "(a) pelvis"), ("transmissibility_torso", "(b) upper torso"),
                    ("transmissibility_viscera", "(c) viscera"), ("transmissibility_head", "(d) head"))
"""Panels of Fig. 10 (one passenger)."""


def response_panels(model) -> tuple[list, list]:
    """(transmissibility panels, RMS panels) as (variable, title) pairs: Fig. 10's four for one
    passenger; pelvis and head of every passenger, and wheels and pelvises, with several."""
    named = [n for n in model.passenger_names() if n]
    if not named:
        rms = [("rms_acceleration_wheel", "(a) wheel"), ("rms_acceleration_pelvis", "(b) pelvis")]
        return list(TRANSMISSIBILITY), rms if "wheel" in model.mass_names else []
    letters = iter("abcdefghijklmnop")
    trans = [(f"transmissibility_{n}_{part}", f"({next(letters)}) {n} {part}") for n in named for part in ("pelvis", "head")]
    letters = iter("abcdefghijklmnop")
    wheels = [m for m in model.mass_names if m.endswith("wheel")]
    rms = [(f"rms_acceleration_{m}", f"({next(letters)}) {m.replace('_', ' ')}") for m in wheels + [f"{n}_pelvis" for n in named]]
    return trans, rms


def sweep_figures(out: Path, sweeps: dict, linear: dict, label: str, stem: str, model) -> list[Path]:
    """Transmissibility, RMS and bifurcation figures of a set of sweeps {(amplitude, direction):
    Dataset} of ``model``, against ``linear`` {calibration: :func:`linear_curves`}; returns the files."""
    from postprocess.plots import plot_bifurcation, plot_sweep_response  # matplotlib: only when figures are drawn

    trans, rms = response_panels(model)
    colors = {a: f"C{i}" for i, a in enumerate(sorted({a for a, _ in sweeps}))}
    curves = [(ds, f"{1e3 * a:g} mm, {d}", colors[a], "-" if d == "up" else "--") for (a, d), ds in sorted(sweeps.items())]
    lin = [(f, v, f"linear, {1e3 * a:g} mm, {cal}", colors[a]) for cal, per_amp in linear.items()
           for a, (f, v) in per_amp.items()]
    # a linear transmissibility does not depend on the amplitude: one curve per calibration
    lin_t = [(f, v, f"linear, {cal}", "k" if cal == "tangent" else "0.55")
             for cal, per_amp in linear.items() for f, v in [next(iter(per_amp.values()))]]
    files = [plot_sweep_response(curves, lin_t, [k for k, _ in trans], [t for _, t in trans],
                                 ["transmissibility [-]"] * len(trans), out / f"{stem}_transmissibility.png",
                                 f"{label}: seat transmissibility")]
    if rms:
        files.append(plot_sweep_response(curves, lin, [k for k, _ in rms], [t for _, t in rms],
                                         ["RMS acceleration [m/s$^2$]"] * len(rms),
                                         out / f"{stem}_rms_acceleration.png", f"{label}: RMS acceleration", log=True))
    strobe = next(iter(sweeps.values())).attrs.get("strobe_coordinate", "pelvis").replace("_", " ")
    files.append(plot_bifurcation(curves, out / f"{stem}_bifurcation.png", f"{label}: stroboscopic {strobe} displacement"))
    return files


def study_sweep_figures(study, out: Path) -> list[Path]:
    """Figures of a harmonic-sweep study (``ridebio run``): one set per grid point of the swept
    values other than the amplitude and the direction, with every amplitude's up and down
    sweeps against the tangent linearization of that point's model."""
    groups = {}
    for case in study.cases:
        point = tuple((k, v) for k, v in case.coordinates.items() if k not in ("amplitude_m", "direction"))
        groups.setdefault(point, []).append(case)
    files = []
    for point, cases in groups.items():
        sweeps = {}
        for case in cases:
            path = Path(out) / "cases" / f"{case.case_id}.nc"
            if path.exists():                     # a failed case has no sweep
                with xr.open_dataset(path) as ds:
                    sweeps[case.spec["sweep"]["amplitude_m"], case.spec["sweep"]["direction"]] = ds.load()
        if not sweeps:
            continue
        model, sw = spec_model(cases[0].spec), cases[0].spec["sweep"]
        linear = {"tangent": linear_curves(model, sorted({a for a, _ in sweeps}), sw["fmin_hz"], sw["fmax_hz"],
                                           "tangent", sw.get("speed_kmh"))}
        label = f"{study.name}: " + (", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
                                              for k, v in point) or model.name)
        files += sweep_figures(Path(out), sweeps, linear, label, "sweeps" + "".join(f"_{k}_{v}" for k, v in point),
                               model)
    return files


@dataclass(frozen=True)
class HarmonicSweep:
    """What :func:`harmonic_sweep` gives: the sweeps {(amplitude [m], direction): Dataset}, their
    per-frequency :func:`sweep_points`, the files written and the engine's summary."""
    sweeps: dict
    points: list
    files: list
    summary: StudySummary


def harmonic_sweep(out: Path, amplitude_m: float, fmin_hz: float, fmax_hz: float, df_hz: float,
                   directions=DIRECTIONS, model: str = "coupled", calibration: str = "tangent",
                   damper: str = "constant", workers: int | None = None, progress: bool = True,
                   speed_kmh: float | None = None, vehicle: dict | None = None) -> HarmonicSweep:
    """Sweep one road amplitude x_g [m] over fmin..fmax [Hz] in steps df [Hz] in each direction,
    and write into ``out``: ``sweep_<direction>.nc``, the figures against the ``calibration``
    linearization (eq. (11)) and ``sweep_points.json``. ``speed_kmh`` (v0) is needed by the half car."""
    out = Path(out)
    sweeps, summary = run_sweeps(out, [amplitude_m], fmin_hz, fmax_hz, df_hz, directions, model, damper, workers,
                                 progress, speed_kmh, vehicle)
    files = []
    for (_, direction), ds in sweeps.items():
        path = out / f"sweep_{direction}.nc"
        ds.to_netcdf(path, engine="scipy")
        files.append(path)
    built = spec_model({"model": {"name": model}, "parameters": {"damper": damper}, "vehicle": vehicle})
    linear = {calibration: linear_curves(built, [amplitude_m], fmin_hz, fmax_hz, calibration, speed_kmh)}
    at = "" if speed_kmh is None else f", {speed_kmh:g} km/h"
    files += sweep_figures(out, sweeps, linear, f"{model} model{at}, {damper} damper", "sweep", built)
    points = sweep_points(sweeps)
    (out / "sweep_points.json").write_text(json_output.dumps(points, indent=1))
    files.append(out / "sweep_points.json")
    return HarmonicSweep(sweeps, points, files, summary)
