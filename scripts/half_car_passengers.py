"""Half car: the driver against the rear passenger over a bump at two speeds, and their ride
comfort (ISO 2631-1) on a class B road.

    python scripts/half_car_passengers.py --out results/half_car [--samples 10] [--workers N]

Writes bump_<v>kmh.png (wheels, pitch, pelvis and head of both passengers), bump_summary.csv
(peak pelvis acceleration and load, HIC15 per passenger and speed), comfort.json (the
ensemble's ISO 2631-1 values per passenger, its RMS pelvis accelerations against eq. (11)
with the rear axle's delay, and the run settings) and the ensemble's samples under
comfort_samples/ (resumable). About 30 s on 2 cores for 10 samples.
"""
import argparse
import csv
import json
from pathlib import Path

from ridebio import (
    IsolatedIrregularity,
    ensemble_cases,
    ensemble_summary,
    half_car_model,
    plot_passenger_histories,
    run_case,
    run_study,
    run_transient,
    transient_summary,
)

BUMP_AMPLITUDE_M, BUMP_LENGTH_M = 0.05, 0.5
SPEEDS_KMH = (20.0, 40.0)
ROAD = {"road_class": "B", "speed_kmh": 80.0, "length_m": 1000.0, "f_max_hz": 25.0}

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--samples", type=int, default=10, help="class B road samples (default 10)")
    parser.add_argument("--workers", type=int, help="dask workers (default: all cores); 1 runs serially")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    model = half_car_model()
    rows = []
    for v in SPEEDS_KMH:
        road = IsolatedIrregularity.from_speed(BUMP_AMPLITUDE_M, v / 3.6, BUMP_LENGTH_M)
        result = run_transient(model, road, 3.0)
        summary = transient_summary(result)
        plot_passenger_histories([(result, "", {})], args.out / f"bump_{v:g}kmh.png",
                                 f"half car, {BUMP_AMPLITUDE_M * 100:g} cm bump of {BUMP_LENGTH_M} m at {v:g} km/h")
        for name, q in summary["passengers"].items():
            rows.append({"speed_kmh": v, "passenger": name, "peak_pelvis_m_s2": q["peak_abs_acceleration_m_s2"]["pelvis"],
                         "peak_load_pelvis_N": q["peak_load_N"]["pelvis"], "hic15": q["hic15"],
                         "seat_separation_s": q["seat_separation_s"]})
            print(f"{v:5.0f} km/h {name:>7}: pelvis {rows[-1]['peak_pelvis_m_s2']:6.2f} m/s^2, "
                  f"HIC15 {q['hic15']:.4g}, seat separation {q['seat_separation_s'] * 1e3:.1f} ms")
    with open(args.out / "bump_summary.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    cases = ensemble_cases("half-car", ROAD, args.samples, seed=0)
    folder = args.out / "comfort_samples"
    run_study(cases, folder, run_case, workers=args.workers, name="class B road, half car")
    ensemble = ensemble_summary(cases, folder, model, ROAD).as_dict()
    comfort = {name: {k.removeprefix(f"{name}_"): v for k, v in ensemble["iso2631"].items() if k.startswith(f"{name}_")}
               for name in model.passenger_names()}
    for name, c in comfort.items():
        pelvis = model.passenger_coordinate(name, "pelvis")
        c["pelvis_rms_m_s2"] = ensemble["rms_acceleration_m_s2"][pelvis]
        c["pelvis_rms_eq11_m_s2"] = ensemble["linear_rms_acceleration_m_s2"][pelvis]
    (args.out / "comfort.json").write_text(json.dumps({"road": ROAD, "samples": ensemble["samples"],
                                                       "damper": ensemble["damper"], "iso2631": comfort,
                                                       "bump": rows}, indent=1))
    for name, c in comfort.items():
        print(f"class B at {ROAD['speed_kmh']:g} km/h, {name:>7}: seat weighted RMS {c['seat_weighted_rms_m_s2']:.3f} m/s^2, "
              f"VDV {c['seat_vdv_m_s1_75']:.3f} m/s^1.75, SEAT {c['seat_percent']:.1f} %; pelvis RMS "
              f"{c['pelvis_rms_m_s2']:.3f} (eq. (11) {c['pelvis_rms_eq11_m_s2']:.3f}) m/s^2")
    print("wrote", args.out)
