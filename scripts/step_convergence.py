"""Convergence study behind the default time step (DEFAULT_STEP_S).

For the bump cases of Figs. 3-5 (x_g = 0.02 and 0.10 m at 1, 5, 10, 20 Hz; x_g = 0.14 m at
10 Hz, bump and pothole), both suspension dampers, runs Exudyn at several fixed steps and
compares with a tight reference (scipy LSODA, rtol 1e-10, the same force laws): the relative
error of the peak pelvis acceleration, the worst relative peak error of any mass, and the
largest error of the tyre lift-off and pelvis-seat separation times. Writes
step_convergence.csv, .json and .png to --out.

    python scripts/step_convergence.py --out results/step_convergence
"""
import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from exudyn_models.accuracy import errors_against
from exudyn_models.models import coupled_model
from exudyn_models.parameters import ModelParameters
from exudyn_models.road import IsolatedIrregularity
from exudyn_models.scipy_integrator import integrate_with_scipy
from exudyn_models.transient import run_transient

CASES = [(xg, f, 0.0) for xg in (0.02, 0.10) for f in (1.0, 5.0, 10.0, 20.0)] + [(0.14, 10.0, 0.0), (0.14, 10.0, math.pi)]
STEPS_S = (1e-3, 5e-4, 2.5e-4)
DURATION_S = 3.0
REFERENCE_GRID_S = 6.25e-5


def main(out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    rows = []
    total = 2 * len(CASES)
    for k, (damper, (xg, f, phi)) in enumerate((d, c) for d in ("constant", "bilinear") for c in CASES):
        model = coupled_model(ModelParameters(damper=damper))
        road = IsolatedIrregularity(xg, f, phi)
        print(f"[{k + 1}/{total}] x_g = {xg} m, {f:g} Hz, phi = {phi:.3g}, {damper}: reference", file=sys.stderr, flush=True)
        ref = integrate_with_scipy(model, road, DURATION_S, REFERENCE_GRID_S, rtol=1e-10, atol=1e-13)
        for h in STEPS_S:
            start = time.perf_counter()
            res = run_transient(model, road, DURATION_S, h)
            wall = time.perf_counter() - start
            err = errors_against(res, ref)
            peaks = {k.removeprefix("peak_").removesuffix("_rel"): v for k, v in err.items() if k.startswith("peak_")}
            worst = max(peaks, key=peaks.get)
            rows.append({"damper": damper, "amplitude_m": xg, "frequency_hz": f, "phase_rad": phi, "step_s": h,
                         "wall_time_s": wall, "peak_pelvis_rel": err["peak_pelvis_rel"],
                         "peak_any_rel": peaks[worst], "peak_any_mass": worst,
                         "tyre_liftoff_time_s": err["tyre_liftoff_time_s"],
                         "seat_separation_time_s": err["seat_separation_time_s"]})
    (out / "step_convergence.json").write_text(json.dumps(rows, indent=1))
    keys = [k for k in rows[0] if k != "peak_any_mass"]
    np.savetxt(out / "step_convergence.csv", np.array([[r[k] if not isinstance(r[k], str) else float(r[k] == "bilinear")
                                                        for k in keys] for r in rows]),
               delimiter=",", header=",".join(keys).replace("damper", "bilinear_damper"), comments="", fmt="%.6g")
    print(f"{'step [ms]':>9} {'worst peak pelvis err':>22} {'worst peak err, any mass':>34} "
          f"{'worst lift-off time err':>24} {'worst separation time err':>26} {'mean wall [ms]':>15}")
    for h in STEPS_S:
        sel = [r for r in rows if r["step_s"] == h]
        any_mass = max(sel, key=lambda r: r["peak_any_rel"])
        print(f"{h * 1e3:9.3g} {max(r['peak_pelvis_rel'] for r in sel) * 100:21.3f}% "
              f"{any_mass['peak_any_rel'] * 100:10.3f}% ({any_mass['peak_any_mass']}, x_g {any_mass['amplitude_m']:g}) "
              f"{max(r['tyre_liftoff_time_s'] for r in sel) * 1e3:21.3f} ms {max(r['seat_separation_time_s'] for r in sel) * 1e3:23.3f} ms "
              f"{np.mean([r['wall_time_s'] for r in sel]) * 1e3:15.1f}")
    fig, axes = plt.subplots(1, 3, figsize=(10, 3.4))
    for ax, key, label, scale in zip(axes, ("peak_pelvis_rel", "tyre_liftoff_time_s", "seat_separation_time_s"),
                                     ("peak pelvis acceleration error [%]", "lift-off time error [ms]",
                                      "separation time error [ms]"), (100, 1e3, 1e3)):
        for damper, marker in (("constant", "o"), ("bilinear", "s")):
            for xg, f, phi in CASES:
                sel = [r for r in rows if r["damper"] == damper and r["amplitude_m"] == xg and r["frequency_hz"] == f and r["phase_rad"] == phi]
                ax.loglog([r["step_s"] * 1e3 for r in sel], [max(r[key] * scale, 1e-6) for r in sel], marker + "-", lw=0.6, ms=3)
        ax.axhline(1.0, color="k", ls=":", lw=0.8)
        ax.set_xlabel("time step [ms]")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("Exudyn generalized-alpha against scipy LSODA (rtol 1e-10), bump cases of Figs. 3-5")
    fig.tight_layout()
    fig.savefig(out / "step_convergence.png", dpi=160)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True)
    main(parser.parse_args().out)
