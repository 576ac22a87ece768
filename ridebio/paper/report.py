"""The reproduction report (``report.md``): the template, filled from a finished
:class:`~ridebio.paper.reproduction.Reproduction`, with each section's statements of the paper beside our numbers."""
from __future__ import annotations

import fnmatch
import os
import shutil
from pathlib import Path

from exudyn_models.core.errors import InputError
from exudyn_models.core.files import write_text
from ridebio.paper.reproduction import Reproduction, log_progress, run_reproduction, section_31_statements
from ridebio.paper.road_start_report import section33_road_start
from ridebio.paper.section31 import statements_5_9
from ridebio.paper.section32 import AMPLITUDES_M, statements_section32
from ridebio.paper.section33 import ENSEMBLES, LENGTH_M, SAMPLES, statements_section33


def reproduce(out: Path, progress: bool = True, workers: int | None = None, harmonic: bool = True,
              random: bool = True, road_start: bool = False, settling: str = "extrapolated") -> dict:
    """Write Fig. 2, Figs. 3-16 (Figs. 10-13 unless ``harmonic`` is False, Figs. 14-16 unless
    ``random`` is False; the sweeps settled as ``settling`` says), the seat map, the road-start study
    with ``road_start``, their data and report.md into ``out``; return the file list
    (:func:`~ridebio.paper.reproduction.run_reproduction` computes, :func:`reproduction_report` writes)."""
    out = Path(out)
    run = run_reproduction(out, progress, workers, harmonic, random, road_start, settling)
    write_text(out / "report.md", reproduction_report(run, out))
    files = run.files + [out / "report.md"]
    log_progress(progress, f"wrote {len(files)} files to {out} in {run.elapsed_s:.1f} s: " + ", ".join(
        f"{name} {t['wall_s']:.0f} s ({100 * t['busy_fraction']:.0f} % busy)" for name, t in run.sections.items()))
    return {"files": [str(f) for f in files], "elapsed_s": run.elapsed_s, "sections": run.sections}


HEADLINE_FIGURES = {
    "frequencies": ("fig02a_k3_tangent.png",),
    "figs34": ("fig04_xg0.1_constant.png",),
    "figs59": ("fig05_constant.png", "fig07_constant.png", "fig09_constant.png"),
    "harmonic": ("fig10_coupled_constant_bifurcation.png", "fig11_biodynamic_constant_transmissibility.png",
                 "fig12_branch_constant.png", "fig13a_constant.png"),
    "random": ("fig14_*.png", "fig16_*.png"),
    "seat_map": ("seat_map/seat_map.png",),
}
"""The figures shown in the report, by section (file names, or patterns, relative to the output
folder; constant damper); the others are listed by name beside them."""


def timing_table(run: Reproduction) -> str:
    """The time of each part of the run: wall, CPU of this process and its workers, and the
    cores' busy fraction (:func:`~ridebio.paper.reproduction.section_clock`); '' for a run without the split."""
    if not run.sections:
        return ""
    rows = "\n".join(f"| {name} | {t['wall_s']:.1f} | {t['cpu_s']:.1f} | {100 * t['busy_fraction']:.0f} % |"
                      for name, t in run.sections.items())
    return (f"Time per part (busy: CPU time of this process and its workers / (wall time x {os.cpu_count()} cores)):\n\n"
            f"| part | wall [s] | CPU [s] | cores busy |\n|---|---|---|---|\n{rows}")


def figures(run: Reproduction, out: Path, section: str) -> str:
    """Markdown images of a section's :data:`HEADLINE_FIGURES` that the run wrote."""
    names = sorted({Path(f).relative_to(out).as_posix() for f in run.files if Path(f).suffix == ".png"
                    and Path(f).is_relative_to(out)})
    shown = [n for pattern in HEADLINE_FIGURES[section] for n in names if fnmatch.fnmatch(n, pattern)]
    return "\n\n".join(f"![{n}]({n})" for n in dict.fromkeys(shown))


def _shown_figures(report: str) -> list[str]:
    """The file names of the images a report shows (``![name](name)`` lines)."""
    return [line[line.index("](") + 2:-1] for line in report.splitlines() if line.startswith("![") and "](" in line]


def write_docs_page(report_dir: Path, docs_dir: Path) -> list[Path]:
    """Copy a run's ``report.md`` and the figures it shows into ``docs_dir`` (the documentation's
    page of the generated report, ``docs/report``). The figures an earlier page there showed are
    removed first; nothing else in ``docs_dir`` is touched."""
    report_dir, docs_dir = Path(report_dir), Path(docs_dir)
    if report_dir.resolve() == docs_dir.resolve():
        raise InputError(f"docs page folder {docs_dir} is the run's own folder: allowed another folder")
    text = (report_dir / "report.md").read_text()
    earlier = docs_dir / "report.md"
    if earlier.is_file():
        for name in _shown_figures(earlier.read_text()):
            (docs_dir / name).unlink(missing_ok=True)
    docs_dir.mkdir(parents=True, exist_ok=True)
    written = [earlier]
    for name in _shown_figures(text):
        target = docs_dir / name
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(report_dir / name, target)
        written.append(target)
    write_text(earlier, text)
    return written


def reproduction_report(run: Reproduction, out: Path) -> str:
    """report.md of a :class:`~ridebio.paper.reproduction.Reproduction` written into ``out``: every statement
    of Sections 3.1-3.3 beside our numbers, and the headline figures of each section."""
    design = run.seat_map
    best = design.best
    return f"""# ridebio reproduction report

Generated by `ridebio reproduce` in {run.elapsed_s:.1f} s. Figures are PNG files beside this report;
their data are in `data/` (CSV, NetCDF histories with units and parameters, JSON summaries).

{timing_table(run)}

## Natural frequencies (Section 3)

`tangent`: every element at its tangent at static equilibrium (our default). `paper`: the
seat-pelvis stiffness set to 58.3 kN/m, the one value that reproduces the paper's table (no
reading of eqs. (5)-(7) gives it; the static tangent is 28.6 kN/m).

{run.frequency_table}

Fig. 2: `fig02a_k3_tangent.png`, `fig02a_k3_paper.png`, `fig02b_kc_tangent.png` (the paper
calibration fixes the seat-pelvis stiffness, so it cannot respond to k_c).

{figures(run, out, "frequencies")}

## Figs. 3 and 4: bump x_g = 0.02 m and 0.10 m at 1, 5, 10, 20 Hz

The paper does not say which suspension damper Section 3.1 used; both are shown
(`fig03_*_constant.png`, `fig03_*_bilinear.png`, and the same for Fig. 4).

{figures(run, out, "figs34")}

{section_31_statements(run.bump_summaries)}

## Figs. 5-9: large bumps, linearized models, seat stiffness and damping

- Fig. 5 (`fig05_*.png`): x_g = 0.14 m at 10 Hz, bump and pothole, nonlinear against the
  linearized model of eq. (1).
- Fig. 6 (`fig06_*.png`): the same bump against the model whose biodynamic part alone is
  linearized. Its seat contact still separates, because the paper linearizes eqs. (5)-(6)
  and their damping, not the loss of contact.
- Figs. 7-8 (`fig07_*.png`, `fig08_*.png`): x_g = 0.10 m at 10 Hz and at 1 Hz, over kappa3 =
  0.10 .. 2.00 (step 0.05), for zeta3 = 0.1, 0.3, 0.5 and 1.0.
- Fig. 9 (`fig09_*.png`): 10 Hz, over zeta3 = 0.02 .. 2 (31 values, logarithmic), for kappa3 =
  0.25, 0.5 and 1.
- The paper does not give its kappa3 and zeta3 values; these are ours.
- The seat sweeps ({sum(v["cases"] for v in run.fig79.values())} runs, both dampers) took {run.seat_sweep_wall_s:.1f} s
  through the study engine.

{figures(run, out, "figs59")}

{statements_5_9(run.fig56, run.fig79)}

## Figs. 10-13: harmonic roads (Section 3.2)

{harmonic_text(run.harmonic)}

{figures(run, out, "harmonic")}

## Figs. 14-16: random roads (Section 3.3)

{random_text(run.random, run.road_start)}

{figures(run, out, "random")}

## Seat map (beyond the paper)

`seat_map/seat_map.png`: HIC15 and the pelvis peak load over (kappa3, zeta3) for the 10 cm bump
at 10 Hz (constant damper). The example limits are HIC15 <= 0.10, pelvis peak load <= 550 N and
seat suspension travel <= 100 mm. {int(design.feasible.sum())} of {design.feasible.size} grid
points meet all three.
Best point (the smallest pelvis load within the limits): {"none" if best is None else
f"kappa3 = {best['kappa3']:.3g} (k3 = {best['k3_N_m']:.4g} N/m), zeta3 = {best['zeta3']:.3g}: pelvis {best['peak_load_pelvis_N']:.0f} N, HIC15 {best['hic15']:.3g}, seat travel {1e3 * best['seat_travel_m']:.0f} mm"}.
{"The best point lies on the edge of the grid, so the optimum may lie beyond it." if best and best["on_grid_edge"] else ""}
Try other limits with `ridebio seat-map --hic-limit H --pelvis-load-limit N --seat-travel-limit M --out DIR`.

{figures(run, out, "seat_map")}

"""


SETTLING_TEXT = {
    "extrapolated": "Settling: `extrapolated` (ours, the default): once the samples settle geometrically, "
                    "the run jumps to the limit they extrapolate to. Against the paper's plain integration "
                    "(`--settling integrated`) it needs about a quarter of the forcing periods and classifies a few "
                    "frequencies differently, each explained in docs/harmonic.md (\"Settling\").",
    "integrated": "Settling: `integrated` (the paper's method, `--settling integrated`): every frequency is "
                  "integrated until its samples repeat.",
}
"""How the report describes each settling of the sweeps (:data:`~exudyn_models.core.limits.SETTLING`)."""


def harmonic_text(h: dict | None) -> str:
    """The Section 3.2 part: method, cost and statements (or that it was not run)."""
    if h is None:
        return "Not run (`--no-harmonic`)."
    return f"""Sequential continuation (the paper's method) from 0.5 to 15 Hz in 0.05 Hz steps, up and down, for
x_g = {", ".join(f"{a:g}" for a in AMPLITUDES_M)} m, coupled (`fig10_*`, `fig12_*`) and biodynamic (`fig11_*`)
models, constant suspension damper (Section 3.2). Each frequency settles until the stroboscopic
samples repeat (period n <= 30) or 400 periods pass; non-periodic motion is split into
quasi-periodic and chaotic by the 0-1 test (K > 0.5 chaotic); a motion still creeping towards a
stable orbit after 400 periods is settled by shooting. {SETTLING_TEXT[h.get("settling", "integrated")]} Sweeps (worker time, summed over the six
cases of each model): coupled {h['coupled_sweep_worker_time_s']:.0f} s ({h['coupled_periods_integrated']} forcing periods),
biodynamic {h['biodynamic_sweep_worker_time_s']:.0f} s ({h['biodynamic_periods_integrated']} periods). {_retries_text(h)} Shooting with
pseudo-arclength continuation of the period-1 branch at 0.02 m over 6.5-8 Hz: {h['branch']['orbits']} orbits in
{h['branch']['wall_time_s']:.0f} s; the sequential sweep over the same range: {h['brute_force_6.5_8']['frequencies']}
frequencies in {h['brute_force_6.5_8']['wall_time_s']:.0f} s (`fig12_branch_*.png`: stable and unstable parts,
bifurcations). Poincare sections: `fig13a_*` (from the down sweep, upper branch), `fig13b_*` (up sweep).

{statements_section32(h)}"""


def _retries_text(h: dict) -> str:
    """Which sweep frequencies were rerun at half the step after a Newton failure."""
    retried = [f"{m} {1e3 * r['amplitude_m']:g} mm {r['direction']} {r['frequency_hz']:g} Hz"
               + (f" ({r['retries']}x)" if r["retries"] > 1 else "")
               for m in ("coupled", "biodynamic") for r in h.get(f"{m}_step_retries", [])]
    return (("Rerun at half the step after Exudyn's Newton iteration failed: " + ", ".join(retried) + ".")
            if retried else "No frequency needed a rerun at half the step.")


def random_text(r: dict | None, road_start: dict | None = None) -> str:
    """The Section 3.3 part: ensembles, cost and statements (or that they were not run), and the
    road-start study's counts (:func:`~ridebio.paper.road_start_report.section33_road_start`)."""
    if r is None:
        return "Not run (`--no-random`)."
    cost = ", ".join(f"{k}: {r[k]['worker_time_s']:.0f} s" for k in ENSEMBLES)
    return f"""Ensembles of {SAMPLES} samples (roads of {LENGTH_M:g} m, harmonics up to 25 Hz, seeds from the
ensemble seed 0) through the study engine, each sample reduced to Welch PSDs (8.192-s segments
after a 5-s run-in), RMS values and ISO 2631-1 measures; constant damper. `fig14_*` (class A,
120 km/h, m = 10/100/300), `fig15_*` (cumulative RMS), `fig16_*` (S_g = 32e-6 at 60 and 120 km/h).
Worker time per ensemble: {cost}. Large-amplitude samples: wheel RMS above median + 5 x 1.4826 MAD.

{statements_section33(r)}

### How a sample starts: the paper's excessive-amplitude samples

{section33_road_start(road_start)}"""
