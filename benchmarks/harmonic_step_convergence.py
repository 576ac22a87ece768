"""Convergence study behind the step of the harmonic sweeps (Figs. 10-13, Section 3.2).

What a sweep reports per forcing frequency: the classification (periodic with its period n,
quasi-periodic, chaotic), the RMS absolute acceleration of every mass over the settled window,
the seat-to-mass transmissibilities and whether each tyre lifts off and each pelvis separates.
Each sweep (sequential continuation, up, 0.5 Hz apart) is run with a largest step of 2, 1 (the
sweeps' default, ``DEFAULT_STEP_S``) and 0.5 ms and compared, frequency by frequency, with the
same sweep at 0.25 ms. Cases: the coupled model at x_g = 5 and 20 mm (0.5-15 Hz), the half car
at 20 mm and 40 km/h and the full car at 10 mm and 40 km/h with the right track a quarter turn
ahead (0.5-12 Hz). Writes harmonic_step_convergence.json to --out, progress to stderr.

    python benchmarks/harmonic_step_convergence.py --out results/harmonic_steps [--models coupled]
"""
import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from ridebio import build_model, frequency_sweep

STEPS_S = (2e-3, 1e-3, 0.5e-3)
REFERENCE_STEP_S = 0.25e-3
CASES = {  # model: [(x_g [m], speed [km/h] or None, left-right phase [rad] or None, fmax [Hz])]
    "coupled": [(0.005, None, None, 15.0), (0.02, None, None, 15.0)],
    "half-car": [(0.02, 40.0, None, 12.0)],
    "full-car": [(0.01, 40.0, math.pi / 2, 12.0)],
}


def sweep(model, amplitude_m, speed_kmh, phase_rad, fmax_hz, step_s):
    frequencies = np.arange(0.5, fmax_hz + 1e-9, 0.5)
    start = time.perf_counter()
    points = frequency_sweep(model, amplitude_m, frequencies, max_step_s=step_s,
                             speed_m_s=None if speed_kmh is None else speed_kmh / 3.6, left_right_phase_rad=phase_rad)
    return points, time.perf_counter() - start


def compare(points, reference) -> dict:
    """Per sweep: the frequencies classified differently (or with another period), the contact
    flags that differ, and the worst relative RMS and transmissibility errors over the
    frequencies periodic in both (a quasi-periodic or chaotic window's RMS depends on where the
    window falls) and over all."""
    def worst(key, sel):
        return max((abs(p[key][m] - r[key][m]) / abs(r[key][m]) for p, r in sel for m in r[key] if r[key][m]),
                   default=0.0)
    pairs = list(zip(points, reference))
    periodic = [(p, r) for p, r in pairs if p["classification"] == r["classification"] == "periodic"
                and p["period"] == r["period"]]
    differ = [r["frequency_hz"] for p, r in pairs
              if (p["classification"], p["period"]) != (r["classification"], r["period"])]
    contacts = [r["frequency_hz"] for p, r in pairs if p["contact_loss"] != r["contact_loss"]]
    return {"frequencies": len(pairs), "periodic_in_both": len(periodic), "classified_differently_hz": differ,
            "contact_flags_differ_hz": contacts, "rms_rel_periodic": worst("rms_acceleration_m_s2", periodic),
            "transmissibility_rel_periodic": worst("transmissibility", periodic),
            "rms_rel_all": worst("rms_acceleration_m_s2", pairs)}


def main(out: Path, models) -> None:
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name in models:
        model = build_model(name)
        for amplitude, speed, phase, fmax in CASES[name]:
            label = f"{name}, x_g = {amplitude * 1e3:g} mm" + ("" if speed is None else f", {speed:g} km/h")
            print(f"{label}: reference at {REFERENCE_STEP_S * 1e3:g} ms", file=sys.stderr, flush=True)
            reference, ref_wall = sweep(model, amplitude, speed, phase, fmax, REFERENCE_STEP_S)
            for h in STEPS_S:
                print(f"{label}: {h * 1e3:g} ms", file=sys.stderr, flush=True)
                points, wall = sweep(model, amplitude, speed, phase, fmax, h)
                rows.append({"model": name, "amplitude_m": amplitude, "speed_kmh": speed, "left_right_phase_rad": phase,
                             "step_s": h, "wall_s": wall, "reference_wall_s": ref_wall, **compare(points, reference)})
                (out / "harmonic_step_convergence.json").write_text(json.dumps(rows, indent=1))   # so far
    print(f"{'case':<32} {'step':>7} {'RMS (periodic)':>15} {'transm.':>9} {'RMS (all)':>10} {'classified differently':<34} "
          f"{'contacts differ':<16} {'wall':>7}")
    for r in rows:
        label = f"{r['model']}, {r['amplitude_m'] * 1e3:g} mm" + ("" if r["speed_kmh"] is None else f", {r['speed_kmh']:g} km/h")
        differ = ", ".join(f"{f:g}" for f in r["classified_differently_hz"]) or "none"
        print(f"{label:<32} {r['step_s'] * 1e3:5.3g} ms {r['rms_rel_periodic'] * 100:13.3f} % "
              f"{r['transmissibility_rel_periodic'] * 100:7.3f} % {r['rms_rel_all'] * 100:8.2f} % "
              f"{differ + ' Hz (of ' + str(r['frequencies']) + ')':<34} {len(r['contact_flags_differ_hz']):<16d} "
              f"{r['wall_s']:6.1f} s")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--models", nargs="+", default=list(CASES), choices=list(CASES))
    args = parser.parse_args()
    main(args.out, args.models)
