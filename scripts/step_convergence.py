"""Convergence study behind the default time step, for every vehicle model.

Runs Exudyn at fixed steps of 2, 1, 0.5 and 0.25 ms (and at the step of a candidate rule,
1 / (N f_max), N = --steps-per-mode-period, f_max the model's highest natural frequency) over
a set of bumps and potholes, both suspension dampers, and compares each run with two
references:

- ``fine``: Exudyn itself at 0.05 ms. The same equations, the exact rotation of the half and
  full cars' bodies included, so the difference is the step's error alone. This is the
  reference of the table for every model.
- ``scipy``: LSODA at rtol 1e-10 on the model's equations (the same force laws, no Exudyn).
  It is independent, but it uses the small-angle kinematics z + x theta + y phi of a rigid
  body where Exudyn rotates exactly: on the half and full cars the two differ by a
  step-independent amount (the kinematic difference, reported as ``fine`` against ``scipy``),
  which would otherwise be counted as a step error. On the coupled quarter car (no rigid body)
  the two references agree, which checks the ``fine`` one.

Cases:
- coupled (quarter car + passenger): the 20 bump cases of Figs. 3-5 (x_g = 0.02 and 0.10 m at
  1, 5, 10, 20 Hz; 0.14 m at 10 Hz, bump and pothole).
- half car and full car: bumps and potholes of 0.5 m, x_g = 0.05 and 0.10 m, at 20, 40 and
  60 km/h (12 roads); the full car's under the left wheels only (one-sided) and under both
  tracks (24 roads: with both tracks the body's roll peaks at a stopper impact).
Each case also records whether a stopper engaged and whether a tyre lifted off (in the fine
reference). Measures: the relative error of every mass's peak absolute acceleration (worst
mass; worst seat or pelvis), and the largest error of the tyre lift-off and seat separation
times. A step that the model refuses (its highest mode needs 8 steps per period) is recorded
as refused. Writes step_convergence.csv, .json and .png to --out, progress to stderr.

    python scripts/step_convergence.py --out results/step_convergence [--models coupled half-car full-car] [--refine]
        [--steps 2 1 0.5 0.25]

With ``--refine`` the runs refine their peaks next to a contact switch or a stopper impact, as
every transient case does (``run_transient(refine_peaks=True)``).
"""
import argparse
import csv
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from ridebio import (
    FULL_CAR_DEFAULTS,
    HALF_CAR_DEFAULTS,
    IsolatedIrregularity,
    ModelParameters,
    ParameterError,
    TwoTrackRoad,
    coupled_model,
    errors_against,
    full_car_model,
    half_car_model,
    highest_frequency_hz,
    integrate_with_scipy,
    run_transient,
    stoppers_engaged,
    worst_peak_error,
)

QUARTER_CAR_CASES = ([(xg, f, 0.0) for xg in (0.02, 0.10) for f in (1.0, 5.0, 10.0, 20.0)]
                     + [(0.14, 10.0, 0.0), (0.14, 10.0, math.pi)])
"""(x_g [m], frequency [Hz], phase [rad]) of eq. (8): the bump cases of Figs. 3-5."""

VEHICLE_CASES = [(xg, kmh, phase) for xg in (0.05, 0.10) for kmh in (20.0, 40.0, 60.0) for phase in (0.0, math.pi)]
"""(x_g [m], speed [km/h], phase [rad]) of the 0.5 m bumps and potholes of the half and full cars."""

LENGTH_M = 0.5
STEPS_S = (2e-3, 1e-3, 5e-4, 2.5e-4)
FINE_STEP_S = 5e-5
DURATION_S = 3.0
REFERENCE_GRID_S = 6.25e-5
PASSENGER_PARTS = ("seat", "pelvis")


def cases(models):
    """(model name, damper, road label, model, road) of every case."""
    for damper in ("constant", "bilinear"):
        p = ModelParameters(damper=damper)
        if "coupled" in models:
            model = coupled_model(p)
            for xg, f, phi in QUARTER_CAR_CASES:
                kind = "pothole" if phi else "bump"
                yield "coupled", damper, f"{xg:g} m {kind}, {f:g} Hz", model, IsolatedIrregularity(xg, f, phi)
        for name, build, car in (("half-car", half_car_model, HALF_CAR_DEFAULTS),
                                 ("full-car", full_car_model, FULL_CAR_DEFAULTS)):
            if name not in models:
                continue
            model = build(p, car)
            for xg, kmh, phi in VEHICLE_CASES:
                road = IsolatedIrregularity.from_speed(xg, kmh / 3.6, LENGTH_M, phi)
                kind = "pothole" if phi else "bump"
                label = f"{xg:g} m x {LENGTH_M:g} m {kind}, {kmh:g} km/h"
                if name == "full-car":
                    yield name, damper, f"{label}, left", model, TwoTrackRoad.one_sided(road, "left")
                    yield name, damper, f"{label}, both tracks", model, TwoTrackRoad(road, road)
                else:
                    yield name, damper, label, model, road


def peak_on_grid_error(result, reference) -> tuple[float, str]:
    """(worst relative peak error, its mass) against the reference's peaks taken only at the
    run's own grid times (the reference's grid must contain them): the integration error
    without the sampling error of a peak that sits at a jump of the acceleration (the tyre's
    damping force jumps with the road's slope at the ends of eq. (8), and a rear wheel meets
    them between grid points)."""
    on_grid = np.searchsorted(reference.t, result.t - 1e-9)
    worst = {}
    for n in result.mass_names:
        expected = np.abs(reference.of_mass("a", n)[on_grid]).max()
        worst[n] = abs(np.abs(result.of_mass("a", n)).max() - expected) / expected
    mass = max(worst, key=worst.get)
    return worst[mass], mass


def measures(result, reference) -> dict:
    """Worst peak errors (any mass; any but the wheels; seats and pelvises) and contact-time
    errors [s] of a run."""
    err = errors_against(result, reference)
    worst, mass = worst_peak_error(err)
    sprung, sprung_mass = worst_peak_error(err, [n for n in result.mass_names if not n.endswith("wheel")])
    seat = worst_peak_error(err, [n for n in result.mass_names if n.endswith(PASSENGER_PARTS)])[0]
    times = lambda suffix: max((v for k, v in err.items() if k.endswith(suffix)), default=0.0)
    return {"peak_any_rel": worst, "peak_any_mass": mass, "peak_not_wheel_rel": sprung, "peak_not_wheel_mass": sprung_mass,
            "peak_seat_pelvis_rel": seat,
            "liftoff_time_s": times("tyre_liftoff_time_s"), "separation_time_s": times("seat_separation_time_s")}


def run_case(model_name, damper, label, model, road, rule_steps_per_period, refine=False, steps_s=STEPS_S):
    fine = run_transient(model, road, DURATION_S, FINE_STEP_S)
    scipy = integrate_with_scipy(model, road, DURATION_S, REFERENCE_GRID_S, rtol=1e-10, atol=1e-13)
    base = {"model": model_name, "damper": damper, "road": label, "stopper": stoppers_engaged(fine),
            "liftoff": any(fine.contact_loss[e.number] for e in model.elements_with("tyre"))}
    rows = [{**base, "step_s": FINE_STEP_S, "kind": "fine vs scipy", "wall_time_s": fine.settings["wall_time_s"],
             **measures(fine, scipy)}]
    rule_step = 1.0 / (rule_steps_per_period * highest_frequency_hz(model))
    for kind, h in [("fixed", h) for h in steps_s] + [("rule", rule_step)]:
        row = {**base, "step_s": h, "kind": kind}
        try:
            start = time.perf_counter()
            res = run_transient(model, road, DURATION_S, h, refine_peaks=refine)
            row["wall_time_s"] = time.perf_counter() - start
            row["refined_steps"] = res.settings.get("refined_steps", 0)
        except ParameterError as err:
            rows.append({**row, "refused": str(err)})
            continue
        row.update(measures(res, fine))
        row["peak_on_grid_rel"], row["peak_on_grid_mass"] = peak_on_grid_error(res, fine)
        row.update({f"scipy_{k}": v for k, v in measures(res, scipy).items()})
        rows.append(row)
    return rows


def write_csv(rows, path: Path) -> None:
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, keys)
        writer.writeheader()
        writer.writerows(rows)


def print_table(rows) -> None:
    """Per model and step: the worst case of each measure (on-grid: see :func:`peak_on_grid_error`)."""
    print(f"{'model':<9} {'step':>15}  {'worst peak, any mass':<58} {'not wheels':>10} {'seat/pelvis':>11} "
          f"{'on grid':>9} {'lift-off':>9} {'separation':>10} {'wall':>8} {'> 1 %':>6}")
    percent = lambda sel, key: f"{max(r.get(key, 0.0) for r in sel) * 100:7.3f} %"
    for model in dict.fromkeys(r["model"] for r in rows):
        for kind in ("fine vs scipy", "fixed", "rule"):
            for h in dict.fromkeys(r["step_s"] for r in rows if r["model"] == model and r["kind"] == kind):
                sel = [r for r in rows if r["model"] == model and r["kind"] == kind and r["step_s"] == h]
                label = f"{h * 1e3:.3g} ms" + {"rule": " (rule)", "fine vs scipy": " (vs scipy)"}.get(kind, "")
                if any("refused" in r for r in sel):
                    print(f"{model:<9} {label:>15}  refused: {sel[0]['refused'][:100]}")
                    continue
                worst = max(sel, key=lambda r: r["peak_any_rel"])
                where = f"({worst['peak_any_mass']}, {worst['road']}, {worst['damper'][:5]})"
                print(f"{model:<9} {label:>15} {percent(sel, 'peak_any_rel')} {where[:48]:<48} "
                      f"{percent(sel, 'peak_not_wheel_rel'):>10} {percent(sel, 'peak_seat_pelvis_rel'):>11} "
                      f"{percent(sel, 'peak_on_grid_rel'):>9} {max(r['liftoff_time_s'] for r in sel) * 1e3:6.3f} ms "
                      f"{max(r['separation_time_s'] for r in sel) * 1e3:7.3f} ms "
                      f"{np.mean([r['wall_time_s'] for r in sel]) * 1e3:6.1f} ms "
                      f"{sum(r['peak_any_rel'] > 0.01 for r in sel):3d}/{len(sel)}")


def plot(rows, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    models = list(dict.fromkeys(r["model"] for r in rows))
    fig, axes = plt.subplots(1, len(models), figsize=(3.6 * len(models), 3.4), squeeze=False)
    for ax, model in zip(axes[0], models):
        for (damper, road) in dict.fromkeys((r["damper"], r["road"]) for r in rows if r["model"] == model):
            sel = sorted((r for r in rows if r["model"] == model and r["damper"] == damper and r["road"] == road
                          and r["kind"] == "fixed" and "refused" not in r), key=lambda r: r["step_s"])
            ax.loglog([r["step_s"] * 1e3 for r in sel], [max(r["peak_any_rel"] * 100, 1e-5) for r in sel],
                      ("s" if damper == "bilinear" else "o") + "-", lw=0.6, ms=3)
        ax.axhline(1.0, color="k", ls=":", lw=0.8)
        ax.set_title(model)
        ax.set_xlabel("time step [ms]")
        ax.set_ylabel("worst peak error, any mass [%]")
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"Exudyn generalized-alpha against Exudyn at {FINE_STEP_S * 1e3:g} ms")
    fig.tight_layout()
    fig.savefig(path, dpi=160)


def main(out: Path, models, rule_steps_per_period: float, refine: bool = False, steps_s=STEPS_S) -> None:
    out.mkdir(parents=True, exist_ok=True)
    all_cases = list(cases(models))
    rows = []
    start = time.perf_counter()
    for k, case in enumerate(all_cases):
        print(f"[{k + 1}/{len(all_cases)}, {time.perf_counter() - start:.0f} s] {case[0]}, {case[2]}, {case[1]}",
              file=sys.stderr, flush=True)
        rows += run_case(*case, rule_steps_per_period, refine, steps_s)
        (out / "step_convergence.json").write_text(json.dumps(rows, indent=1))      # so far: a long run can be read
    write_csv(rows, out / "step_convergence.csv")
    print_table(rows)
    plot(rows, out / "step_convergence.png")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--models", nargs="+", default=["coupled", "half-car", "full-car"],
                        choices=["coupled", "half-car", "full-car"])
    parser.add_argument("--steps-per-mode-period", type=float, default=20.0,
                        help="N of the candidate rule step 1 / (N f_max)")
    parser.add_argument("--refine", action="store_true",
                        help="refine the peaks next to a contact switch or a stopper impact (refine_peaks, the default "
                             "of every transient case and of ridebio bump)")
    parser.add_argument("--steps", type=float, nargs="+", default=[h * 1e3 for h in STEPS_S], metavar="MS",
                        help="the fixed steps [ms] (default: 2 1 0.5 0.25)")
    args = parser.parse_args()
    main(args.out, args.models, args.steps_per_mode_period, args.refine, tuple(h * 1e-3 for h in args.steps))
