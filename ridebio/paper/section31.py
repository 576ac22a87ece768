"""Section 3.1 beyond Figs. 3-4: Figs. 5-9.

- Figs. 5-6: x_g = 0.14 m at 10 Hz; nonlinear against linearized (bump and pothole), and
  against the model whose biodynamic part alone is linearized (Fig. 6).
- Figs. 7-9: peak loads and HIC15 versus kappa3 = sqrt(k3 / k_s) for four zeta3 (10 Hz and
  1 Hz), and versus zeta3 for three kappa3, x_g = 0.10 m, through the study engine
  (:func:`ridebio.designs.seat_map.run_seat_grid`).

The seat designer's map is :func:`ridebio.designs.seat_map.seat_map`.
The paper does not list its kappa3 and zeta3 values; ours are in the constants below.
"""
from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from exudyn_models.analyses.transient import run_transient
from exudyn_models.core.files import write_json
from exudyn_models.model.compositions import coupled_model
from exudyn_models.model.linearization import linearized
from exudyn_models.model.parameters import ModelParameters
from exudyn_models.roads.inputs import IsolatedIrregularity
from exudyn_models.studies.engine import shared_local_cluster
from postprocess.datasets.histories import write_histories
from ridebio.designs.seat_map import run_seat_grid
from ridebio.paper.statements import Statement, render

KAPPA3 = tuple(np.round(np.arange(0.10, 2.0001, 0.05), 4))
"""kappa3 of Figs. 7-8: 0.10 to 2.00 in steps of 0.05."""
ZETA3_CURVES = (0.1, 0.3, 0.5, 1.0)
"""The four seat damping ratios of Figs. 7-8 (the paper's "four widely different values")."""
ZETA3 = tuple(np.round(np.geomspace(0.02, 2.0, 31), 5))
"""zeta3 of Fig. 9, 0.02 to 2.0, log-spaced."""
KAPPA3_CURVES = (0.25, 0.5, 1.0)
"""The three kappa3 of Fig. 9."""
SWEEP_QUANTITIES = ("peak_load_pelvis_N", "peak_load_torso_N", "peak_load_viscera_N", "hic15")
FLAT_SPREAD = 0.05
"""A curve family counts as insensitive to zeta3 where the spread (max - min) / max is below this."""


def spread_over(values: np.ndarray, axis: int) -> np.ndarray:
    """(max - min) / max along an axis: how much a quantity depends on that parameter."""
    return (values.max(axis=axis) - values.min(axis=axis)) / values.max(axis=axis)


def critical_kappa3(kappa3: np.ndarray, spread: np.ndarray, threshold: float = FLAT_SPREAD) -> float | None:
    """Smallest kappa3 from which the zeta3 spread stays below ``threshold`` (None if never)."""
    below = spread < threshold
    for i in range(len(kappa3)):
        if below[i:].all():
            return float(kappa3[i])
    return None


def figures_7_8_9(out: Path, workers=None, progress=True, dampers=("constant", "bilinear")):
    """Figs. 7-9 for each damper: plots, grids (NetCDF) and the numbers for the report."""
    from postprocess.plots.figures import plot_seat_sweep  # matplotlib: only when figures are drawn

    files, numbers = [], {}
    with shared_local_cluster(workers):          # one cluster for the figures' studies
        for damper in dampers:
            for figure, frequency in (("fig07", 10.0), ("fig08", 1.0)):
                start = time.perf_counter()
                ds, _ = run_seat_grid(out / "data" / f"{figure}_{damper}", 0.10, frequency, KAPPA3, ZETA3_CURVES,
                                      damper, workers, progress, f"{figure} {damper}")
                curves = {f"$\\zeta_3$ = {z:g}": {q: ds[q].sel(zeta3=z).values for q in SWEEP_QUANTITIES}
                          for z in ZETA3_CURVES}
                files.append(plot_seat_sweep(ds.kappa3.values, curves, out / f"{figure}_{damper}.png",
                                             r"$\kappa_3 = \sqrt{k_3/k_s}$ [-]",
                                             f"Fig. {figure[-1]}: bump x_g = 0.10 m at {frequency:g} Hz, {damper} damper",
                                             marker_x=1.0, marker_label=r"default seat, $\kappa_3$ = 1"))
                spreads = {q: spread_over(ds[q].values, axis=1) for q in SWEEP_QUANTITIES}
                numbers[f"{figure}_{damper}"] = {
                    "wall_time_s": time.perf_counter() - start, "cases": int(ds.kappa3.size * ds.zeta3.size),
                    "critical_kappa3": {q: critical_kappa3(ds.kappa3.values, s) for q, s in spreads.items()},
                    "critical_kappa3_by_threshold": {str(th): {q: critical_kappa3(ds.kappa3.values, s, th)
                                                               for q, s in spreads.items()} for th in (0.02, 0.05, 0.10)},
                    "spread_at_smallest_kappa3": {q: float(s[0]) for q, s in spreads.items()},
                    "spread_at_kappa3_1": {q: float(s[np.argmin(abs(ds.kappa3.values - 1.0))]) for q, s in spreads.items()},
                    "max_hic15": float(ds.hic15.max()), "max_peak_load_pelvis_N": float(ds.peak_load_pelvis_N.max()),
                }
            start = time.perf_counter()
            ds, _ = run_seat_grid(out / "data" / f"fig09_{damper}", 0.10, 10.0, KAPPA3_CURVES, ZETA3, damper, workers,
                                  progress, f"fig09 {damper}")
            curves = {f"$\\kappa_3$ = {k:g}": {q: ds[q].sel(kappa3=k).values for q in SWEEP_QUANTITIES}
                      for k in KAPPA3_CURVES}
            files.append(plot_seat_sweep(ds.zeta3.values, curves, out / f"fig09_{damper}.png",
                                         r"seat damping ratio $\zeta_3$ [-]",
                                         f"Fig. 9: bump x_g = 0.10 m at 10 Hz, {damper} damper", marker_x=0.5,
                                         marker_label=r"default seat, $\zeta_3$ = 0.5", xscale="log"))
            spreads = {q: spread_over(ds[q].values, axis=1) for q in SWEEP_QUANTITIES}
            z = ds.zeta3.values
            low, high = z <= 0.2 + 1e-12, z >= 0.2 - 1e-12

            def change(values, mask):
                v = values[mask]
                return float((v.max() - v.min()) / v.max())
            numbers[f"fig09_{damper}"] = {
                "wall_time_s": time.perf_counter() - start, "cases": int(ds.kappa3.size * ds.zeta3.size),
                "spread_over_zeta3": {q: dict(zip(map(str, KAPPA3_CURVES), map(float, s))) for q, s in spreads.items()},
                "change_zeta3_0.02_to_0.2": {q: {str(k): change(ds[q].sel(kappa3=k).values, low) for k in KAPPA3_CURVES}
                                             for q in SWEEP_QUANTITIES},
                "change_zeta3_0.2_to_2": {q: {str(k): change(ds[q].sel(kappa3=k).values, high) for k in KAPPA3_CURVES}
                                          for q in SWEEP_QUANTITIES},
            }
        write_json(out / "data" / "figs07_09_numbers.json", numbers, indent=1)
    return files, numbers


def figures_5_6(out: Path, dampers=("constant", "bilinear")):
    """Figs. 5-6: histories of the 0.14 m / 10 Hz case, nonlinear against linearized models."""
    from postprocess.plots.figures import plot_history_comparison  # matplotlib: only when figures are drawn

    def deviation(a, b):
        pa, pb = (float(np.max(np.abs(r.of_mass("a", "pelvis")))) for r in (a, b))
        f4 = float(np.max(np.abs(a.of_element("F", 4) - b.of_element("F", 4))) / np.max(np.abs(a.of_element("F", 4))))
        return {"peak_pelvis_nonlinear_m_s2": pa, "peak_pelvis_other_m_s2": pb,
                "peak_pelvis_rel_difference": abs(pa - pb) / pa, "F4_max_difference_rel": f4}

    files, numbers = [], {}
    for damper in dampers:
        model = coupled_model(ModelParameters(damper=damper))
        lin, bio = linearized(model), linearized(model, elements={4, 5, 6, 7}, keep_contacts=True)
        lin_paper = linearized(model, "paper")
        runs = {}
        for kind, phase in (("bump", 0.0), ("pothole", math.pi)):
            road = IsolatedIrregularity(0.14, 10.0, phase)
            for variant, m in (("nonlinear", model), ("linearized", lin), ("biodynamic-linearized", bio)):
                runs[kind, variant] = run_transient(m, road, 2.0)
                write_histories(runs[kind, variant], out / "data", f"fig05_06_{kind}_{variant}_{damper}")
        files.append(plot_history_comparison(
            [(runs["bump", "nonlinear"], r"nonlinear, bump ($\varphi$ = 0)", {"color": "C0", "lw": 1.6}),
             (runs["bump", "linearized"], "linearized, bump", {"color": "C0", "lw": 0.7}),
             (runs["pothole", "nonlinear"], r"nonlinear, pothole ($\varphi = \pi$)", {"color": "C3", "lw": 1.6, "ls": "--"}),
             (runs["pothole", "linearized"], "linearized, pothole", {"color": "C3", "lw": 0.7, "ls": "--"})],
            out / f"fig05_{damper}.png",
            rf"Fig. 5: $\hat{{x}}_g$ = 0.14 m, 10 Hz, {damper} damper (linear: tangent calibration)", 1.0))
        files.append(plot_history_comparison(
            [(runs["bump", "biodynamic-linearized"], "biodynamic part linearized", {"color": "C2", "lw": 0.8}),
             (runs["bump", "nonlinear"], "fully nonlinear", {"color": "C0", "lw": 1.4, "ls": "--"})],
            out / f"fig06_{damper}.png", rf"Fig. 6: $\hat{{x}}_g$ = 0.14 m, 10 Hz, bump, {damper} damper", 1.0))
        small = IsolatedIrregularity(0.02, 10.0, 0.0)
        bump_paper = run_transient(lin_paper, IsolatedIrregularity(0.14, 10.0, 0.0), 2.0)
        numbers[damper] = {
            "bump_linearized": deviation(runs["bump", "nonlinear"], runs["bump", "linearized"]),
            "bump_linearized_paper_calibration": deviation(runs["bump", "nonlinear"], bump_paper),
            "pothole_linearized": deviation(runs["pothole", "nonlinear"], runs["pothole", "linearized"]),
            "bump_biodynamic_linearized": deviation(runs["bump", "nonlinear"], runs["bump", "biodynamic-linearized"]),
            "small_bump_biodynamic_linearized": deviation(run_transient(model, small, 2.0),
                                                          run_transient(bio, small, 2.0)),
        }
    write_json(out / "data" / "figs05_06_numbers.json", numbers, indent=1)
    return files, numbers


def _pct(x):
    return f"{100 * x:.1f} %"


def _bump_vs_linear(v):
    b, bp = v["fig56"]["bump_linearized"], v["fig56"]["bump_linearized_paper_calibration"]
    return (f"peak pelvis: nonlinear {b['peak_pelvis_nonlinear_m_s2']:.1f} vs linearized "
            f"{b['peak_pelvis_other_m_s2']:.1f} m/s^2 ({_pct(b['peak_pelvis_rel_difference'])}; paper calibration "
            f"{bp['peak_pelvis_other_m_s2']:.1f}, {_pct(bp['peak_pelvis_rel_difference'])}); "
            f"max F4 difference {_pct(b['F4_max_difference_rel'])} of peak")


def _large_deviation(v):
    return all(v["fig56"][k]["peak_pelvis_rel_difference"] > 0.25
               for k in ("bump_linearized", "bump_linearized_paper_calibration"))


def _pothole_smaller(v):
    b, p = v["fig56"]["bump_linearized"], v["fig56"]["pothole_linearized"]
    return (0.0 < p["peak_pelvis_rel_difference"] < b["peak_pelvis_rel_difference"]
            and p["F4_max_difference_rel"] < b["F4_max_difference_rel"])


def _pothole_text(v):
    b, p = v["fig56"]["bump_linearized"], v["fig56"]["pothole_linearized"]
    return (f"pothole: peak pelvis difference {_pct(p['peak_pelvis_rel_difference'])}, F4 "
            f"{_pct(p['F4_max_difference_rel'])} (bump: {_pct(b['peak_pelvis_rel_difference'])}, "
            f"{_pct(b['F4_max_difference_rel'])})")


def _biodynamic_text(v):
    x, full = v["fig56"]["bump_biodynamic_linearized"], v["fig56"]["bump_linearized"]
    return (f"peak pelvis {x['peak_pelvis_nonlinear_m_s2']:.1f} vs {x['peak_pelvis_other_m_s2']:.1f} m/s^2 "
            f"({_pct(x['peak_pelvis_rel_difference'])}; full linearization {_pct(full['peak_pelvis_rel_difference'])}); "
            f"max F4 difference {_pct(x['F4_max_difference_rel'])}")


def _small_amplitude_text(v):
    x = v["fig56"]["small_bump_biodynamic_linearized"]
    return (f"x_g = 0.02 m: peak pelvis difference {_pct(x['peak_pelvis_rel_difference'])}, "
            f"max F4 difference {_pct(x['F4_max_difference_rel'])}")


def _critical_text(n):
    c, s0, s1 = n["critical_kappa3"], n["spread_at_smallest_kappa3"], n["spread_at_kappa3_1"]
    th = n["critical_kappa3_by_threshold"]
    return (f"spread over the four zeta3 at kappa3 = 0.1: pelvis {_pct(s0['peak_load_pelvis_N'])}, HIC "
            f"{_pct(s0['hic15'])}; at kappa3 = 1: {_pct(s1['peak_load_pelvis_N'])}, {_pct(s1['hic15'])}; "
            f"below {_pct(FLAT_SPREAD)} from kappa3 = {c['peak_load_pelvis_N']} (pelvis), "
            f"{c['peak_load_torso_N']} (torso), {c['peak_load_viscera_N']} (viscera), {c['hic15']} (HIC); "
            f"with 2 % / 10 % thresholds, pelvis {th['0.02']['peak_load_pelvis_N']} / "
            f"{th['0.1']['peak_load_pelvis_N']}, HIC {th['0.02']['hic15']} / {th['0.1']['hic15']}")


def _critical_holds(n):
    # "negligible after a critical kappa3": below 5 % for all four at the paper's default seat, kappa3 = 1
    return n["spread_at_smallest_kappa3"]["peak_load_pelvis_N"] > 0.2 and \
        all(x < FLAT_SPREAD for x in n["spread_at_kappa3_1"].values())


def _largest(v, key):
    return max(v["fig07"][key], v["fig08"][key])


def _fig9_stiffness_text(v):
    s = v["fig09"]["spread_over_zeta3"]
    return "spread over zeta3 = 0.02..2 at kappa3 = 0.25 / 0.5 / 1: pelvis " + " / ".join(
        _pct(s["peak_load_pelvis_N"][k]) for k in ("0.25", "0.5", "1.0")) + "; HIC " + " / ".join(
        _pct(s["hic15"][k]) for k in ("0.25", "0.5", "1.0"))


def _stiffer_less_sensitive(v):
    s = v["fig09"]["spread_over_zeta3"]
    return all(s[q]["0.25"] > s[q]["0.5"] > s[q]["1.0"] for q in ("peak_load_pelvis_N", "hic15"))


def _fig9_damping_text(v):
    lo, hi = v["fig09"]["change_zeta3_0.02_to_0.2"], v["fig09"]["change_zeta3_0.2_to_2"]
    return ("change at kappa3 = 0.25 over zeta3 = 0.02..0.2 / 0.2..2: pelvis "
            f"{_pct(lo['peak_load_pelvis_N']['0.25'])} / {_pct(hi['peak_load_pelvis_N']['0.25'])}, HIC "
            f"{_pct(lo['hic15']['0.25'])} / {_pct(hi['hic15']['0.25'])}")


FIGS_5_9_STATEMENTS = (
    Statement("Fig. 5 (x_g = 0.14 m, 10 Hz, bump): large deviations between nonlinear and linearized models",
              _bump_vs_linear, _large_deviation),
    Statement("Fig. 5, pothole: differences still noticeable but not as substantial as for the bump",
              _pothole_text, _pothole_smaller),
    Statement("Fig. 6: the effect of the biodynamic nonlinearities alone is quite small, even at 0.14 m",
              _biodynamic_text, lambda v: v["fig56"]["bump_biodynamic_linearized"]["peak_pelvis_rel_difference"] < 0.1),
    Statement("Fig. 6: for smaller x_g the two models are practically indistinguishable", _small_amplitude_text,
              lambda v: v["fig56"]["small_bump_biodynamic_linearized"]["peak_pelvis_rel_difference"] < 0.02),
    Statement("Fig. 7 (10 Hz): seat stiffness and damping matter only for small kappa3; beyond a critical kappa3 their "
              "effect is negligible", lambda v: _critical_text(v["fig07"]), lambda v: _critical_holds(v["fig07"])),
    Statement("Fig. 8 (1 Hz): the same picture", lambda v: _critical_text(v["fig08"]), lambda v: _critical_holds(v["fig08"])),
    Statement("Figs. 7-8: the values are quite small compared with the critical (injury) values",
              lambda v: (f"largest HIC15 of Figs. 7-8: {_largest(v, 'max_hic15'):.3f} (FMVSS 208 limit for HIC15: 700); "
                         f"largest pelvis peak load {_largest(v, 'max_peak_load_pelvis_N'):.0f} N"),
              lambda v: _largest(v, "max_hic15") < 70.0),   # a tenth of the limit
    Statement("Fig. 9: peak loads and HIC are more sensitive for small seat stiffness", _fig9_stiffness_text,
              _stiffer_less_sensitive),
    Statement("Fig. 9: ... and for small seat damping", _fig9_damping_text,
              lambda v: (v["fig09"]["change_zeta3_0.02_to_0.2"]["peak_load_pelvis_N"]["0.25"]
                         > v["fig09"]["change_zeta3_0.2_to_2"]["peak_load_pelvis_N"]["0.25"])),
)
"""Section 3.1's statements about Figs. 5-9, over one damper's numbers: ``fig56`` and ``fig07``-``fig09``."""


def statements_5_9(fig56: dict, fig79: dict, dampers=("constant", "bilinear")) -> str:
    """Section 3.1's statements about Figs. 5-9 next to our numbers, for both dampers."""
    views = [{"fig56": fig56[d], **{f: fig79[f"{f}_{d}"] for f in ("fig07", "fig08", "fig09")}} for d in dampers]
    return render(FIGS_5_9_STATEMENTS, views, "3.1", dampers)
