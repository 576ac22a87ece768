"""Section 3.2: harmonic roads. Frequency sweeps through the study engine, Figs. 10-13.

Each (model, amplitude, direction) is one engine case: a sequential-continuation sweep
(:mod:`exudyn_models.harmonic`), stored as ``cases/<id>.nc``. The suspension damper is the
project's constant c2 by default, as Section 3.2 chose it; every output names the damper.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import xarray as xr

from exudyn_models import json_output
from exudyn_models.cases import case_key, case_parameters, run_case, spec_model
from exudyn_models.frequency_response import linear_harmonic_response
from exudyn_models.harmonic import frequency_sweep, poincare_section, steady_state, sweep_frequencies
from exudyn_models.models import build_model
from exudyn_models.road import HarmonicRoad
from exudyn_models.shooting import branch_dataset, continue_branch
from exudyn_models.study import CasesFailed, make_case, run_study

DIRECTIONS = ("up", "down")


def sweep_cases(amplitudes, fmin_hz, fmax_hz, df_hz, directions=DIRECTIONS, model="coupled", damper="constant",
                speed_kmh=None, vehicle=None):
    """Engine cases, one per (amplitude, direction); ``speed_kmh`` (v0) is needed by the half car,
    ``vehicle`` changes its ``[vehicle]`` values."""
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
    """Run (or resume) the sweeps; return ({(amplitude, direction): Dataset}, engine summary)."""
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
    """{amplitude: (frequencies, {variable: values})} of the model's linearization (eq. (1)),
    the variables named as in the sweep Datasets."""
    f = np.linspace(fmin_hz, fmax_hz, 600)
    curves = {}
    for a in amplitudes:
        r = linear_harmonic_response(model, a, f, calibration, None if speed_kmh is None else speed_kmh / 3.6)
        curves[a] = (f, {**{f"rms_acceleration_{m}": v for m, v in r["rms_acceleration_m_s2"].items()},
                         **{f"transmissibility_{m}": v for m, v in r["transmissibility"].items()}})
    return curves


TRANSMISSIBILITY = (("transmissibility_pelvis", "(a) pelvis"), ("transmissibility_torso", "(b) upper torso"),
                    ("transmissibility_viscera", "(c) viscera"), ("transmissibility_head", "(d) head"))
"""Panels of Fig. 10 (one passenger)."""


def _panels(model) -> tuple[list, list]:
    """(transmissibility panels, RMS panels) as (variable, title) pairs: Fig. 10's four for one
    passenger; pelvis and head of every passenger, and wheels and pelvises, with several."""
    named = [n for n, _ in model.passengers if n]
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

    trans, rms = _panels(model)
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


def sweep_points_json(sweeps: dict) -> list[dict]:
    """One object per (amplitude, direction, frequency), as ``ridebio sweep --json`` prints them."""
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


def sweep_command(out: Path, amplitude, fmin, fmax, df, directions, model, calibration, damper, workers, progress,
                  speed_kmh=None, vehicle=None):
    """``ridebio sweep``: the sweeps, their data files, figures, and the per-frequency list."""
    sweeps, summary = run_sweeps(out, [amplitude], fmin, fmax, df, directions, model, damper, workers, progress,
                                 speed_kmh, vehicle)
    files = []
    for (a, d), ds in sweeps.items():
        path = Path(out) / f"sweep_{d}.nc"
        ds.to_netcdf(path, engine="scipy")
        files.append(path)
    built = spec_model({"model": {"name": model}, "parameters": {"damper": damper}, "vehicle": vehicle})
    linear = {calibration: linear_curves(built, [amplitude], fmin, fmax, calibration, speed_kmh)}
    at = "" if speed_kmh is None else f", {speed_kmh:g} km/h"
    files += sweep_figures(Path(out), sweeps, linear, f"{model} model{at}, {damper} damper", "sweep", built)
    points = sweep_points_json(sweeps)
    (Path(out) / "sweep_points.json").write_text(json_output.dumps(points, indent=1))
    files.append(Path(out) / "sweep_points.json")
    return points, files, summary


def branch_command(out, amplitude, f_start, f_stop, period, ds_step, model_name, damper, progress=True,
                   speed_kmh=None, vehicle=None):
    """``ridebio branch``: shooting + continuation of one branch from the steady state at f_start
    (``speed_kmh``: v0, needed by the half car)."""
    from postprocess.plots import BRANCH_PANELS, plot_branch  # matplotlib: only when figures are drawn

    model = spec_model({"model": {"name": model_name}, "parameters": {"damper": damper}, "vehicle": vehicle})
    start = time.perf_counter()
    speed = None if speed_kmh is None else speed_kmh / 3.6
    point, state = steady_state(model, HarmonicRoad(amplitude, f_start, speed_m_s=speed))
    guess = np.concatenate(state)

    def report(p):
        if progress:
            print(f"  {p['frequency_hz']:.4f} Hz  max |mu| = {np.max(np.abs(p['multipliers'])):.4f}"
                  + (f"  {p['bifurcation']}" if p.get("bifurcation") else ""), flush=True)

    points = continue_branch(model, amplitude, f_start, f_stop, guess, period, ds_step, progress=report, speed_m_s=speed)
    ds = branch_dataset(model, amplitude, points, period, {"model": model_name, "damper": damper,
                                                           "speed_kmh": "none" if speed_kmh is None else speed_kmh},
                        speed_m_s=speed)
    wall = time.perf_counter() - start
    ds.attrs["wall_time_s"] = wall
    files = []
    if out is not None:
        out = Path(out)
        ds.to_netcdf(out / "branch.nc", engine="scipy")
        at = "" if speed_kmh is None else f", {speed_kmh:g} km/h"
        files = [out / "branch.nc", plot_branch(ds, out / "branch.png",
                                                f"{model_name} model{at}, {1e3 * amplitude:g} mm, period {period} T_E, "
                                                f"{damper} damper", panels=_panels(model)[1] or BRANCH_PANELS)]
    bifurcations = [{"frequency_hz": float(f), "kind": str(k),
                     "crossing_multiplier": complex(ds.crossing_multiplier_real.values[j], ds.crossing_multiplier_imag.values[j]),
                     "multipliers": [complex(r, i) for r, i in zip(ds.multiplier_real.values[j], ds.multiplier_imag.values[j])]}
                    for j, (f, k) in enumerate(zip(ds.frequency.values, ds.bifurcation.values)) if k]
    return ds, bifurcations, files, wall


AMPLITUDES_M = (0.005, 0.01, 0.02)
"""The paper's amplitudes of Figs. 10-12 (at least these three)."""
POINCARE_HZ = (6.95, 6.97, 7.00, 7.10, 7.28, 9.0, 10.0)
"""Fig. 13's frequencies at x_g = 0.02 m."""
SWEEP_RANGE = (0.5, 15.0, 0.05)


def _nearest(ds, f):
    return int(np.argmin(np.abs(ds.frequency.values - f)))


def figures_10_13(out: Path, workers=None, progress=True, damper="constant"):
    """Figs. 10-13, a shooting branch through the 7 Hz region, and the numbers for the report."""
    from postprocess.plots import plot_branch, plot_poincare  # matplotlib: only when figures are drawn

    out = Path(out)
    fmin, fmax, df = SWEEP_RANGE
    files, numbers, sweeps = [], {"damper": damper}, {}
    for model_name, figure in (("coupled", "fig10"), ("biodynamic", "fig11")):
        start = time.perf_counter()
        folder = out / "data" / f"sweeps_{model_name}_{damper}"
        sweeps[model_name], summary = run_sweeps(folder, AMPLITUDES_M, fmin, fmax, df, DIRECTIONS, model_name, damper,
                                                 workers, progress)
        numbers[f"{model_name}_sweep_wall_time_s"] = time.perf_counter() - start
        numbers[f"{model_name}_sweep_worker_time_s"] = float(sum(json.loads(p.read_text())["wall_time_s"]
                                                                 for p in (folder / "cases").glob("*.json")))
        numbers[f"{model_name}_periods_integrated"] = int(sum(int(ds.periods_integrated.sum())
                                                               for ds in sweeps[model_name].values()))
        built = build_model(model_name, case_parameters({"damper": damper}))
        linear = {cal: linear_curves(built, AMPLITUDES_M, fmin, fmax, cal) for cal in ("tangent", "paper")}
        files += sweep_figures(out, sweeps[model_name], linear, f"Fig. {figure[-2:]}: {model_name} model, {damper} damper",
                               f"{figure}_{model_name}_{damper}", built)
    coupled = sweeps["coupled"]
    up, down = coupled[0.02, "up"], coupled[0.02, "down"]
    model = build_model("coupled", case_parameters({"damper": damper}))
    sections = []
    for f in POINCARE_HZ:
        # 6.95-7.28 Hz: the down sweep, on the upper branch where the paper's torus is; 9-10 Hz: the up sweep
        source = down if f < 8.0 else up
        strobe = poincare_section(model, 0.02, f, source.final_state.values[_nearest(source, f)], samples=300)
        sections.append((f"{f:g} Hz", strobe[:, 3], strobe[:, 7 + 3]))
    files.append(plot_poincare(sections[:5], out / f"fig13a_{damper}.png", "Fig. 13a: Poincare sections, 0.02 m"))
    files.append(plot_poincare(sections[5:], out / f"fig13b_{damper}.png", "Fig. 13b: Poincare sections, 0.02 m"))
    start = time.perf_counter()
    ds_branch, bifurcations, _, wall = branch_command(None, 0.02, 6.5, 8.0, 1, 0.05, "coupled", damper, progress=False)
    ds_branch.to_netcdf(out / "data" / f"branch_0.02_{damper}.nc", engine="scipy")
    files.append(plot_branch(ds_branch, out / f"fig12_branch_{damper}.png",
                             f"Period-1 branch by shooting, 0.02 m, {damper} damper",
                             sweeps=[(up, "sweep up", "C0"), (down, "sweep down", "C1")]))
    numbers["branch"] = {"wall_time_s": wall, "orbits": int(ds_branch.sizes["point"]),
                         "bifurcations": [{"frequency_hz": b["frequency_hz"], "kind": b["kind"],
                                           "multiplier": [b["crossing_multiplier"].real, b["crossing_multiplier"].imag]}
                                          for b in bifurcations]}
    start = time.perf_counter()       # the brute-force sweep over the branch's range, timed the same way
    brute = frequency_sweep(model, 0.02, sweep_frequencies(6.5, 8.0, df, "up"))
    numbers["brute_force_6.5_8"] = {"wall_time_s": time.perf_counter() - start, "frequencies": len(brute),
                                    "periods_integrated": int(sum(p["periods_integrated"] for p in brute)),
                                    "non_periodic": int(sum(p["classification"] != "periodic" for p in brute))}
    numbers["poincare"] = {f"{f:g}": {"spread_x4_mm": float(1e3 * np.ptp(s[1])), "points": len(s[1])}
                           for f, s in zip(POINCARE_HZ, sections)}
    numbers["summary"] = summarise_sweeps(sweeps)
    small = coupled[min(AMPLITUDES_M), "up"]
    regular = (small.classification.values == "periodic") & (small.tyre_liftoff.values == 0) & \
        (small.seat_separation.values == 0)
    for calibration in ("tangent", "paper"):
        theory = linear_harmonic_response(model, min(AMPLITUDES_M), small.frequency.values, calibration)
        rel = np.abs(small.transmissibility_pelvis.values / theory["transmissibility"]["pelvis"] - 1)
        numbers[f"small_amplitude_vs_linear_{calibration}"] = {
            "amplitude_m": min(AMPLITUDES_M), "max_rel_difference_pelvis_transmissibility": float(rel[regular].max()),
            "points_compared": int(regular.sum()), "points": int(len(rel))}
    (out / "data" / f"figs10_13_numbers_{damper}.json").write_text(json_output.dumps(numbers, indent=1))
    return files, numbers


def _intervals(frequencies, mask):
    out, start = [], None
    for f, m in zip(frequencies, mask):
        if m and start is None:
            start = f
        if not m and start is not None:
            out.append([float(start), float(prev)])
            start = None
        prev = f
    if start is not None:
        out.append([float(start), float(prev)])
    return out


def summarise_sweeps(sweeps) -> dict:
    """Per model, amplitude and direction: the pelvis resonance, the 1 Hz peak, the non-periodic intervals."""
    out = {}
    for model_name, per in sweeps.items():
        for (a, d), ds in per.items():
            order = np.argsort(ds.frequency.values)
            f = ds.frequency.values[order]
            tp = ds.transmissibility_pelvis.values[order]
            low = f <= 1.5
            peak_low = float(np.max(ds.rms_acceleration_pelvis.values[order][low]) / a) if low.any() else None
            band = (f >= 2.0) & (f <= 8.0)
            out[f"{model_name} {a:g} {d}"] = {
                "pelvis_resonance_hz": float(f[band][np.argmax(tp[band])]),
                "pelvis_peak_transmissibility": float(tp[band].max()),
                "pelvis_rms_per_amplitude_below_1.5_hz": peak_low,
                "non_periodic_intervals_hz": _intervals(f, ds.classification.values[order] != "periodic"),
                "subharmonics": [[float(x), int(n)] for x, n in zip(f, ds.period.values[order]) if n > 1],
                "chaotic_hz": [float(x) for x, c in zip(f, ds.classification.values[order]) if c == "chaotic"],
            }
    return out


def statements_section32(n: dict) -> str:
    """Section 3.2's statements next to our numbers (coupled model unless said otherwise)."""
    s = n["summary"]
    rows = ["| statement (paper, Section 3.2) | ours | agrees |", "|---|---|---|"]

    def add(text, ours, ok):
        rows.append(f"| {text} | {ours} | {'yes' if ok else '**no**'} |")

    a = [f"{x:g}" for x in AMPLITUDES_M]
    res = [s[f"coupled {x} up"]["pelvis_resonance_hz"] for x in a]
    small = n["small_amplitude_vs_linear_tangent"]
    add("Fig. 10: at small amplitude the nonlinear transmissibility coincides with the linear one",
        f"x_g = {small['amplitude_m']} m: largest difference in pelvis transmissibility from the tangent linearization "
        f"{100 * small['max_rel_difference_pelvis_transmissibility']:.2f} % over {small['points_compared']} of "
        f"{small['points']} frequencies without contact loss (the paper calibration's linear curves describe another "
        f"linear model: our nonlinear model's tangent is the tangent calibration)",
        small["max_rel_difference_pelvis_transmissibility"] < 0.02)
    add("the main (pelvis) resonance, near 5 Hz, shifts to lower frequencies as x_g grows",
        "pelvis transmissibility peak at " + ", ".join(f"{r:.2f} Hz" for r in res) + f" for x_g = {', '.join(a)} m "
        "(our tangent model puts this resonance near 3 Hz, the paper's calibration near 5 Hz)",
        all(b <= c for b, c in zip(res[1:], res[:-1])) and res[-1] < res[0])
    low = [s[f"coupled {x} up"]["pelvis_rms_per_amplitude_below_1.5_hz"] for x in a]
    add("a resonance near 1 Hz (car body and human) becomes gradually more noticeable",
        "largest pelvis RMS acceleration below 1.5 Hz per metre of x_g (up sweeps): " + ", ".join(f"{v:.0f}" for v in low)
        + " 1/s^2: flat from 5 to 10 mm, then a jump with tyre lift-off at 20 mm",
        all(b > 1.1 * c for b, c in zip(low[1:], low[:-1])))
    gaps = {x: s[f"coupled {x} up"]["non_periodic_intervals_hz"] for x in a}
    add("for large amplitudes there are frequency intervals with no periodic motion",
        "; ".join(f"{x} m: " + (", ".join(f"{i[0]:.2f}-{i[1]:.2f} Hz" for i in gaps[x]) or "none") for x in a) + " (up sweeps)",
        bool(gaps[a[-1]]) and len(gaps[a[0]]) <= len(gaps[a[-1]]))
    ns = [b for b in n["branch"]["bifurcations"] if b["kind"] == "Neimark-Sacker"]
    sn = [b for b in n["branch"]["bifurcations"] if b["kind"] == "saddle-node"]
    add("x_g = 0.02 m: the upper branch loses stability near 6.95 Hz by a (Hopf) Neimark-Sacker bifurcation",
        "shooting finds Neimark-Sacker points at " + ", ".join(f"{b['frequency_hz']:.3f} Hz (|mu| = {abs(complex(*b['multiplier'])):.3f})" for b in ns)
        + "; saddle-nodes at " + ", ".join(f"{b['frequency_hz']:.3f} Hz" for b in sn),
        any(6.85 <= b["frequency_hz"] <= 7.05 for b in ns))
    add("... and the upper branch ending near 7.17 Hz loses stability through a subcritical Hopf bifurcation",
        "second Neimark-Sacker point: " + (", ".join(f"{b['frequency_hz']:.3f} Hz" for b in ns[1:]) or "none"),
        any(abs(b["frequency_hz"] - 7.17) <= 0.1 for b in ns[1:]))
    sub = s["coupled 0.02 up"]["subharmonics"] + s["coupled 0.02 down"]["subharmonics"]
    near7 = [x for x in sub if 6.9 <= x[0] <= 7.1]
    add("a period-17 subharmonic near 7.00 Hz",
        "subharmonics at 6.9-7.1 Hz: " + (", ".join(f"n = {x[1]} at {x[0]:.2f} Hz" for x in near7) or "none"),
        any(x[1] == 17 for x in near7))
    last = max([i[1] for i in gaps[a[-1]]] or [0.0])
    torus = s[f"coupled {a[-1]} down"]["non_periodic_intervals_hz"]
    add("the quasi-periodic / chaotic branch born at the Hopf point extends up to at least 10.45 Hz",
        "the torus after the Neimark-Sacker point spans only " + (", ".join(f"{i[0]:.2f}-{i[1]:.2f}" for i in torus) or "no")
        + f" Hz (down sweep); the up sweep's irregular motion up to {last:.2f} Hz lies on a separate large-amplitude "
        "branch, reached by the jump off the 7.44 Hz fold",
        bool(torus) and max(i[1] for i in torus) >= 10.4)
    up_gaps, down_gaps = gaps[a[-1]], s[f"coupled {a[-1]} down"]["non_periodic_intervals_hz"]
    add("coexisting motions and hysteresis: the motion reached depends on the initial conditions",
        "0.02 m, non-periodic intervals up: " + ", ".join(f"{i[0]:.2f}-{i[1]:.2f}" for i in up_gaps)
        + " Hz; down: " + (", ".join(f"{i[0]:.2f}-{i[1]:.2f}" for i in down_gaps) or "none") + " Hz",
        up_gaps != down_gaps)
    shift = {m: s[f"{m} {a[0]} up"]["pelvis_resonance_hz"] - s[f"{m} {a[-1]} up"]["pelvis_resonance_hz"] for m in ("coupled", "biodynamic")}
    gaps_bio = sum(i[1] - i[0] for i in s[f"biodynamic {a[-1]} up"]["non_periodic_intervals_hz"])
    gaps_car = sum(i[1] - i[0] for i in up_gaps)
    add("Fig. 11: the response curves of the biodynamic model alone bend more strongly",
        f"pelvis resonance shift from {a[0]} to {a[-1]} m (up sweeps): biodynamic {shift['biodynamic']:.2f} Hz, "
        f"coupled {shift['coupled']:.2f} Hz (at the 0.05 Hz resolution)", shift["biodynamic"] > shift["coupled"])
    sub_bio = s[f"biodynamic {a[-1]} up"]["subharmonics"]
    add("Fig. 11: ... and has larger frequency intervals without stable periodic motion",
        f"non-periodic width at {a[-1]} m: biodynamic {gaps_bio:.2f} Hz, coupled {gaps_car:.2f} Hz; the biodynamic model "
        f"shows period-{sub_bio[0][1] if sub_bio else '-'} motion at "
        + (f"{sub_bio[0][0]:.2f}-{sub_bio[-1][0]:.2f} Hz" if sub_bio else "no frequency"), gaps_bio > gaps_car)
    big = {f: v["spread_x4_mm"] for f, v in n["poincare"].items()}
    add("Fig. 13: at 9 and 10 Hz the attractors are much bigger than at 6.95-7.28 Hz",
        "spread of x4 over 300 stroboscopic points: " + ", ".join(f"{f} Hz {v:.3g} mm" for f, v in big.items()),
        min(big["9"], big["10"]) > 10 * max(big[f] for f in ("6.95", "6.97", "7", "7.1", "7.28")))
    return "\n".join(rows)
