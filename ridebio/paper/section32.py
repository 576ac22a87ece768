"""Section 3.2: harmonic roads, Figs. 10-13 and their statements.

The sweeps run through the study engine (:mod:`ridebio.designs.sweeps`), the shooting branch by
:func:`ridebio.designs.branches.follow_branch`. The suspension damper is the project's constant
c2 by default, as Section 3.2 chose it; every output names the damper.
"""
from __future__ import annotations

import concurrent.futures
import json
import multiprocessing
import time
from pathlib import Path

import numpy as np

from exudyn_models.analyses.frequency_response import linear_harmonic_response
from exudyn_models.analyses.harmonic import frequency_sweep, poincare_section, strobe_coordinate, sweep_frequencies
from exudyn_models.analyses.harmonic_results import Sweep
from exudyn_models.core.files import write_json, write_netcdf
from exudyn_models.model.registry import build_model
from exudyn_models.model.statics import static_equilibrium
from exudyn_models.studies.cases import case_parameters
from exudyn_models.studies.engine import shared_local_cluster
from ridebio.designs.branches import follow_branch
from ridebio.designs.sweeps import DIRECTIONS, linear_curves, run_sweeps, sweep_cases, sweep_figures
from ridebio.paper.statements import Statement, render

AMPLITUDES_M = (0.005, 0.01, 0.02)
"""The paper's amplitudes of Figs. 10-12 (at least these three)."""
POINCARE_HZ = (6.95, 6.97, 7.00, 7.10, 7.28, 9.0, 10.0)
"""Fig. 13's frequencies at x_g = 0.02 m."""
SWEEP_RANGE = (0.5, 15.0, 0.05)


def figures_10_13(out: Path, workers=None, progress=True, damper="constant", settling="extrapolated"):
    """Figs. 10-13, a shooting branch through the 7 Hz region, and the numbers for the report;
    ``settling`` as in :func:`~exudyn_models.analyses.harmonic.frequency_sweep` ("integrated": the paper's)."""
    out = Path(out)
    # the shooting branch and the brute-force sweep need no sweep: with several workers they run in
    # a process of their own beside the sweeps, whose last cases leave a core idle otherwise
    beside = None if workers == 1 else concurrent.futures.ProcessPoolExecutor(
        1, mp_context=multiprocessing.get_context("spawn"))
    try:
        branch_job = beside.submit(branch_and_brute_force, damper, settling) if beside else None
        with shared_local_cluster(workers):      # one cluster for the two models' sweeps
            return _figures_10_13(out, workers, progress, damper, settling, branch_job)
    finally:
        if beside:
            beside.shutdown(cancel_futures=True)


def _figures_10_13(out, workers, progress, damper, settling, branch_job):
    from postprocess.plots.figures import plot_branch, plot_poincare  # matplotlib: only when figures are drawn

    fmin, fmax, df = SWEEP_RANGE
    files, numbers, sweeps = [], {"damper": damper, "settling": settling}, {}
    for model_name, figure in (("coupled", "fig10"), ("biodynamic", "fig11")):
        start = time.perf_counter()
        folder = out / "data" / f"sweeps_{model_name}_{damper}"
        stored, summary = run_sweeps(folder, AMPLITUDES_M, fmin, fmax, df, DIRECTIONS, model_name, damper, workers,
                                     progress, settling=settling)
        sweeps[model_name] = {key: Sweep.from_stored(ds) for key, ds in stored.items()}
        numbers[f"{model_name}_sweep_wall_time_s"] = time.perf_counter() - start
        ids = [c.case_id for c in sweep_cases(AMPLITUDES_M, fmin, fmax, df, DIRECTIONS, model_name, damper,
                                              settling=settling)]        # this run's, not others in the folder
        numbers[f"{model_name}_sweep_worker_time_s"] = float(sum(
            json.loads((folder / "cases" / f"{i}.json").read_text())["wall_time_s"] for i in ids))
        numbers[f"{model_name}_periods_integrated"] = int(sum(int(sw.periods_integrated.sum())
                                                               for sw in sweeps[model_name].values()))
        numbers[f"{model_name}_step_retries"] = [
            {"amplitude_m": a, "direction": d, "frequency_hz": float(f), "retries": int(r)}
            for (a, d), sw in sweeps[model_name].items() for f, r in zip(sw.frequency_hz, sw.step_retries) if r]
        built = build_model(model_name, case_parameters({"damper": damper}))
        linear = {cal: linear_curves(built, AMPLITUDES_M, fmin, fmax, cal) for cal in ("tangent", "paper")}
        files += sweep_figures(out, sweeps[model_name], linear, f"Fig. {figure[-2:]}: {model_name} model, {damper} damper",
                               f"{figure}_{model_name}_{damper}", built)
    coupled = sweeps["coupled"]
    up, down = coupled[0.02, "up"], coupled[0.02, "down"]
    model = build_model("coupled", case_parameters({"damper": damper}))
    pelvis = strobe_coordinate(model)       # x4
    sections = []
    for f in POINCARE_HZ:
        # 6.95-7.28 Hz: the down sweep, on the upper branch where the paper's torus is; 9-10 Hz: the up sweep
        source = down if f < 8.0 else up
        strobe = poincare_section(model, 0.02, f, source.final_state(f), samples=300)
        sections.append((f"{f:g} Hz", strobe.position(pelvis), strobe.velocity(pelvis)))
    static = float(static_equilibrium(model).x[model.mass_index(pelvis)])
    files.append(plot_poincare(sections[:5], out / f"fig13a_{damper}.png",
                               f"Fig. 13a: Poincare sections, x_g = 0.02 m, {damper} damper", static))
    files.append(plot_poincare(sections[5:], out / f"fig13b_{damper}.png",
                               f"Fig. 13b: Poincare sections, x_g = 0.02 m, {damper} damper", static))
    ds_branch, branch_numbers, brute_numbers = (branch_job.result() if branch_job else
                                                branch_and_brute_force(damper, settling))
    write_netcdf(out / "data" / f"branch_0.02_{damper}.nc", ds_branch)
    files.append(plot_branch(ds_branch, out / f"fig12_branch_{damper}.png",
                             f"Period-1 branch by shooting, x_g = 0.02 m, {damper} damper",
                             sweeps=[(up.to_dataset(), "sequential sweep up", "C0"),
                                     (down.to_dataset(), "sequential sweep down", "C1")]))
    numbers["branch"], numbers["brute_force_6.5_8"] = branch_numbers, brute_numbers
    numbers["poincare"] = {f"{f:g}": {"spread_x4_mm": float(1e3 * np.ptp(s[1])), "points": len(s[1])}
                           for f, s in zip(POINCARE_HZ, sections)}
    numbers["summary"] = summarise_sweeps(sweeps)
    small = coupled[min(AMPLITUDES_M), "up"].to_dataset()
    regular = ((small.classification == "periodic") & ~small.contact_loss.any("contact")).values  # no lift-off, no separation
    for calibration in ("tangent", "paper"):
        theory = linear_harmonic_response(model, min(AMPLITUDES_M), small.frequency.values, calibration)
        rel = np.abs(small.transmissibility.sel(mass="pelvis").values / theory["transmissibility"]["pelvis"] - 1)
        numbers[f"small_amplitude_vs_linear_{calibration}"] = {
            "amplitude_m": min(AMPLITUDES_M), "max_rel_difference_pelvis_transmissibility": float(rel[regular].max()),
            "points_compared": int(regular.sum()), "points": int(len(rel))}
    write_json(out / "data" / f"figs10_13_numbers_{damper}.json", numbers, indent=1)
    return files, numbers


def branch_and_brute_force(damper: str, settling: str):
    """The period-1 branch at x_g = 0.02 m over 6.5-8 Hz by shooting, and the sequential sweep over
    the same range (its cost beside the branch's): (the branch's Dataset, its numbers, the sweep's
    numbers). Both start from static equilibrium, so they can run beside the sweeps of Figs. 10-11."""
    model = build_model("coupled", case_parameters({"damper": damper}))
    branch = follow_branch(None, 0.02, 6.5, 8.0, 1, 0.05, "coupled", damper, progress=False)
    branch_numbers = {"wall_time_s": branch.wall_time_s, "orbits": len(branch.frequency_hz),
                      "bifurcations": [{"frequency_hz": b["frequency_hz"], "kind": b["kind"],
                                        "multiplier": [b["crossing_multiplier"].real, b["crossing_multiplier"].imag]}
                                       for b in branch.bifurcations]}
    start = time.perf_counter()       # timed the same way as the branch
    brute = frequency_sweep(model, 0.02, sweep_frequencies(6.5, 8.0, SWEEP_RANGE[2], "up"), settling=settling)
    brute_numbers = {"wall_time_s": time.perf_counter() - start, "frequencies": len(brute),
                     "periods_integrated": int(sum(p["periods_integrated"] for p in brute)),
                     "non_periodic": int(sum(p["classification"] != "periodic" for p in brute))}
    return branch.to_dataset(), branch_numbers, brute_numbers


def _intervals(frequencies, mask):
    out, start, prev = [], None, None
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
    """Per model, amplitude and direction of ``sweeps`` {model: {(amplitude, direction): Sweep}}:
    the pelvis resonance, the 1 Hz peak, the non-periodic intervals."""
    out = {}
    for model_name, per in sweeps.items():
        for (a, d), sweep in per.items():
            ds = sweep.to_dataset()
            order = np.argsort(ds.frequency.values)
            f = ds.frequency.values[order]
            tp = ds.transmissibility.sel(mass="pelvis").values[order]
            low = f <= 1.5
            peak_low = (float(np.max(ds.rms_acceleration.sel(mass="pelvis").values[order][low]) / a)
                        if low.any() else None)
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


def _spans(intervals, empty=""):
    return ", ".join(f"{i[0]:.2f}-{i[1]:.2f}" for i in intervals) or empty


def _section32_data(n: dict) -> dict:
    """What Section 3.2's statements read from the numbers of :func:`figures_10_13`."""
    s = n["summary"]
    a = [f"{x:g}" for x in AMPLITUDES_M]
    gaps = {x: s[f"coupled {x} up"]["non_periodic_intervals_hz"] for x in a}
    sub = s["coupled 0.02 up"]["subharmonics"] + s["coupled 0.02 down"]["subharmonics"]
    return {
        "a": a, "gaps": gaps, "small": n["small_amplitude_vs_linear_tangent"],
        "resonance": [s[f"coupled {x} up"]["pelvis_resonance_hz"] for x in a],
        "low": [s[f"coupled {x} up"]["pelvis_rms_per_amplitude_below_1.5_hz"] for x in a],
        "ns": [b for b in n["branch"]["bifurcations"] if b["kind"] == "Neimark-Sacker"],
        "sn": [b for b in n["branch"]["bifurcations"] if b["kind"] == "saddle-node"],
        "near7": [x for x in sub if 6.9 <= x[0] <= 7.1],
        "last": max([i[1] for i in gaps[a[-1]]] or [0.0]),
        "down_gaps": s[f"coupled {a[-1]} down"]["non_periodic_intervals_hz"],
        "shift": {m: s[f"{m} {a[0]} up"]["pelvis_resonance_hz"] - s[f"{m} {a[-1]} up"]["pelvis_resonance_hz"]
                  for m in ("coupled", "biodynamic")},
        "gaps_bio": sum(i[1] - i[0] for i in s[f"biodynamic {a[-1]} up"]["non_periodic_intervals_hz"]),
        "gaps_car": sum(i[1] - i[0] for i in gaps[a[-1]]),
        "sub_bio": s[f"biodynamic {a[-1]} up"]["subharmonics"],
        "big": {f: v["spread_x4_mm"] for f, v in n["poincare"].items()},
    }


def _small_text(d):
    small = d["small"]
    return (f"x_g = {small['amplitude_m']} m: largest difference in pelvis transmissibility from the tangent linearization "
            f"{100 * small['max_rel_difference_pelvis_transmissibility']:.2f} % over {small['points_compared']} of "
            f"{small['points']} frequencies without contact loss (the paper calibration's linear curves describe another "
            f"linear model: our nonlinear model's tangent is the tangent calibration)")


def _sub_bio_text(d):
    sub_bio = d["sub_bio"]
    return (f"non-periodic width at {d['a'][-1]} m: biodynamic {d['gaps_bio']:.2f} Hz, coupled {d['gaps_car']:.2f} Hz; "
            f"the biodynamic model shows period-{sub_bio[0][1] if sub_bio else '-'} motion at "
            + (f"{sub_bio[0][0]:.2f}-{sub_bio[-1][0]:.2f} Hz" if sub_bio else "no frequency"))


SECTION_32_STATEMENTS = (
    Statement("Fig. 10: at small amplitude the nonlinear transmissibility coincides with the linear one", _small_text,
              lambda d: d["small"]["max_rel_difference_pelvis_transmissibility"] < 0.02),
    Statement("the main (pelvis) resonance, near 5 Hz, shifts to lower frequencies as x_g grows",
              lambda d: ("pelvis transmissibility peak at " + ", ".join(f"{r:.2f} Hz" for r in d["resonance"])
                         + f" for x_g = {', '.join(d['a'])} m (our tangent model puts this resonance near 3 Hz, "
                         "the paper's calibration near 5 Hz)"),
              lambda d: (all(b <= c for b, c in zip(d["resonance"][1:], d["resonance"][:-1]))
                         and d["resonance"][-1] < d["resonance"][0])),
    Statement("a resonance near 1 Hz (car body and human) becomes gradually more noticeable",
              lambda d: ("largest pelvis RMS acceleration below 1.5 Hz per metre of x_g (up sweeps): "
                         + ", ".join(f"{v:.0f}" for v in d["low"])
                         + " 1/s^2: flat from 5 to 10 mm, then a jump with tyre lift-off at 20 mm"),
              lambda d: all(b > 1.1 * c for b, c in zip(d["low"][1:], d["low"][:-1]))),
    Statement("for large amplitudes there are frequency intervals with no periodic motion",
              lambda d: "; ".join(f"{x} m: " + (", ".join(f"{i[0]:.2f}-{i[1]:.2f} Hz" for i in d["gaps"][x]) or "none")
                                  for x in d["a"]) + " (up sweeps)",
              lambda d: bool(d["gaps"][d["a"][-1]]) and len(d["gaps"][d["a"][0]]) <= len(d["gaps"][d["a"][-1]])),
    Statement("x_g = 0.02 m: the upper branch loses stability near 6.95 Hz by a (Hopf) Neimark-Sacker bifurcation",
              lambda d: ("shooting finds Neimark-Sacker points at "
                         + ", ".join(f"{b['frequency_hz']:.3f} Hz (|mu| = {abs(complex(*b['multiplier'])):.3f})"
                                     for b in d["ns"])
                         + "; saddle-nodes at " + ", ".join(f"{b['frequency_hz']:.3f} Hz" for b in d["sn"])),
              lambda d: any(6.85 <= b["frequency_hz"] <= 7.05 for b in d["ns"])),
    Statement("... and the upper branch ending near 7.17 Hz loses stability through a subcritical Hopf bifurcation",
              lambda d: "second Neimark-Sacker point: " + (", ".join(f"{b['frequency_hz']:.3f} Hz" for b in d["ns"][1:])
                                                           or "none"),
              lambda d: any(abs(b["frequency_hz"] - 7.17) <= 0.1 for b in d["ns"][1:])),
    Statement("a period-17 subharmonic near 7.00 Hz",
              lambda d: "subharmonics at 6.9-7.1 Hz: " + (", ".join(f"n = {x[1]} at {x[0]:.2f} Hz" for x in d["near7"])
                                                         or "none"),
              lambda d: any(x[1] == 17 for x in d["near7"])),
    Statement("the quasi-periodic / chaotic branch born at the Hopf point extends up to at least 10.45 Hz",
              lambda d: ("the torus after the Neimark-Sacker point spans only " + _spans(d["down_gaps"], "no")
                         + f" Hz (down sweep); the up sweep's irregular motion up to {d['last']:.2f} Hz lies on a "
                         "separate large-amplitude branch, reached by the jump off the 7.44 Hz fold"),
              lambda d: bool(d["down_gaps"]) and max(i[1] for i in d["down_gaps"]) >= 10.4),
    Statement("coexisting motions and hysteresis: the motion reached depends on the initial conditions",
              lambda d: ("0.02 m, non-periodic intervals up: " + _spans(d["gaps"][d["a"][-1]])
                         + " Hz; down: " + _spans(d["down_gaps"], "none") + " Hz"),
              lambda d: d["gaps"][d["a"][-1]] != d["down_gaps"]),
    Statement("Fig. 11: the response curves of the biodynamic model alone bend more strongly",
              lambda d: (f"pelvis resonance shift from {d['a'][0]} to {d['a'][-1]} m (up sweeps): biodynamic "
                         f"{d['shift']['biodynamic']:.2f} Hz, coupled {d['shift']['coupled']:.2f} Hz "
                         "(at the 0.05 Hz resolution)"),
              lambda d: d["shift"]["biodynamic"] > d["shift"]["coupled"]),
    Statement("Fig. 11: ... and has larger frequency intervals without stable periodic motion", _sub_bio_text,
              lambda d: d["gaps_bio"] > d["gaps_car"]),
    Statement("Fig. 13: at 9 and 10 Hz the attractors are much bigger than at 6.95-7.28 Hz",
              lambda d: "spread of x4 over 300 stroboscopic points: " + ", ".join(f"{f} Hz {v:.3g} mm"
                                                                                 for f, v in d["big"].items()),
              lambda d: min(d["big"]["9"], d["big"]["10"]) > 10 * max(d["big"][f] for f in ("6.95", "6.97", "7", "7.1",
                                                                                            "7.28"))),
)
"""Section 3.2's statements (coupled model unless said otherwise), over :func:`_section32_data`."""


def statements_section32(n: dict) -> str:
    """Section 3.2's statements next to our numbers (coupled model unless said otherwise)."""
    return render(SECTION_32_STATEMENTS, [_section32_data(n)], "3.2")
