"""Full car: how much worse is the rear-left seat than the driver's, over a one-sided pothole
and over a class B road at 80 km/h, and what does a front anti-roll bar change?

    python scripts/full_car_seats.py --out results/full_car [--samples 4] [--length-m 500]

The car is Jazar's (``FullCarParameters`` defaults) with four occupants: the driver at (0.35,
+0.37) m, a front passenger at (0.35, -0.37) m and two rear passengers at (-0.75, +-0.37) m from
the centre of mass. Three front anti-roll bars are compared: none, the default 10 kN m/rad,
and 30 kN m/rad.

- **Pothole**: 8 cm deep and 0.5 m long under the left wheels only, at 40 km/h (eq. (8) with
  phi = pi on the left track, the right track level). Per seat it gives the peak seat, pelvis
  and head accelerations, the pelvis peak load, HIC15 (eq. (9)) and seat separation.
- **Class B road** at 80 km/h: two correlated tracks (the isotropic coherence) of
  ``--length-m`` each, ``--samples`` samples, the same seeds for every bar. Per seat it gives
  the ISO 2631-1 Wk-weighted RMS and VDV at the seat, averaged over the samples.

It writes these files:
- ``pothole.csv`` and ``class_b.csv``: one row per bar and seat;
- ``full_car_seats.json``: the same rows, with the car, the roads and the settings;
- ``full_car_seats.png``: the pothole's pelvis peaks and the road's weighted RMS per seat and bar.

About 50 s on 2 cores with the defaults.
"""
import argparse
import csv
import json
import math
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ridebio import (  # noqa: E402
    DISCARD_S,
    FULL_CAR_DEFAULTS,
    InputError,
    IsolatedIrregularity,
    TwoTrackRoad,
    check_random_road,
    comfort_measures,
    full_car_model,
    run_transient,
    sample_road_input,
    transient_summary,
)

SEATS = (("driver", 0.35, 0.37), ("front_passenger", 0.35, -0.37),
         ("rear_left_passenger", -0.75, 0.37), ("rear_right_passenger", -0.75, -0.37))
BARS_N_M_RAD = (0.0, 10e3, 30e3)
POTHOLE = {"depth_m": 0.08, "length_m": 0.5, "speed_kmh": 40.0, "side": "left"}
ROAD = {"road_class": "B", "speed_kmh": 80.0, "f_max_hz": 25.0}


def pothole_rows(model, bar: float) -> list[dict]:
    """Peaks per seat over the one-sided pothole."""
    pothole = IsolatedIrregularity.from_speed(POTHOLE["depth_m"], POTHOLE["speed_kmh"] / 3.6, POTHOLE["length_m"],
                                              phase_rad=math.pi)
    result = run_transient(model, TwoTrackRoad.one_sided(pothole, POTHOLE["side"]), 3.0)
    rows = []
    for name, p in transient_summary(result)["passengers"].items():
        peaks = p["peak_abs_acceleration_m_s2"]
        rows.append({"front_anti_roll_N_m_rad": bar, "seat": name, "peak_seat_m_s2": peaks["seat"],
                     "peak_pelvis_m_s2": peaks["pelvis"], "peak_head_m_s2": peaks["head"],
                     "peak_load_pelvis_N": p["peak_load_N"]["pelvis"], "hic15": p["hic15"],
                     "seat_separation_s": p["seat_separation_s"]})
    return rows


def class_b_rows(model, bar: float, samples: int, length_m: float) -> list[dict]:
    """ISO 2631-1 at each seat on the class B road, averaged over the samples (the first
    DISCARD_S of each, the ramp-in and its transient, left out)."""
    road = {**ROAD, "length_m": length_m}
    per_seat = {name: [] for name in model.passenger_names()}
    for seed in range(samples):
        road_input, _ = sample_road_input(model, road, seed)
        result = run_transient(model, road_input, road_input.end_s)
        fs = 1.0 / (result.t[1] - result.t[0])
        for name in per_seat:
            seat = result.of_mass("a", model.passenger_coordinate(name, "seat"))
            per_seat[name].append(comfort_measures(seat, fs, skip_s=DISCARD_S))
    return [{"front_anti_roll_N_m_rad": bar, "seat": name, "samples": samples,
             "seat_weighted_rms_m_s2": float(np.mean([m["weighted_rms_m_s2"] for m in measures])),
             "seat_vdv_m_s1_75": float(np.mean([m["vdv_m_s1_75"] for m in measures]))}
            for name, measures in per_seat.items()]


def write_csv(path: Path, rows: list[dict]) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def plot(path: Path, pothole: list[dict], road: list[dict]) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), layout="constrained")
    seats = [name for name, *_ in SEATS]
    width = 0.8 / len(BARS_N_M_RAD)
    for panel, rows, key, label in ((axes[0], pothole, "peak_pelvis_m_s2", "peak pelvis acceleration [m/s$^2$]"),
                                    (axes[1], road, "seat_weighted_rms_m_s2", "seat $W_k$-weighted RMS [m/s$^2$]")):
        for k, bar in enumerate(BARS_N_M_RAD):
            values = [next(r[key] for r in rows if r["seat"] == s and r["front_anti_roll_N_m_rad"] == bar) for s in seats]
            panel.bar(np.arange(len(seats)) + (k - 1) * width, values, width,
                      label=f"front bar {bar / 1e3:g} kN m/rad" if bar else "no front bar")
        panel.set_xticks(np.arange(len(seats)), [s.replace("_passenger", "\npassenger").replace("_", " ") for s in seats])
        panel.set_ylabel(label)
        panel.grid(axis="y", alpha=0.3)
    axes[0].set_title(f"{POTHOLE['depth_m'] * 100:g} cm pothole under the left wheels, {POTHOLE['speed_kmh']:g} km/h")
    axes[1].set_title(f"class {ROAD['road_class']} road, two correlated tracks, {ROAD['speed_kmh']:g} km/h")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=len(BARS_N_M_RAD), fontsize=9)
    fig.savefig(path, dpi=150)
    plt.close(fig)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--samples", type=int, default=4, help="class B road samples per bar (default 4)")
    parser.add_argument("--length-m", type=float, default=500.0, help="length of each road sample [m] (default 500)")
    args = parser.parse_args()
    if args.samples < 1:
        parser.error(f"--samples = {args.samples} is out of range: allowed an integer >= 1")
    try:
        check_random_road({**ROAD, "length_m": args.length_m})      # before any work: a sample outlasts DISCARD_S
    except InputError as err:
        parser.error(f"--length-m: {err}")
    args.out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    pothole, road = [], []
    for i, bar in enumerate(BARS_N_M_RAD):
        car = FULL_CAR_DEFAULTS.replace(passengers=SEATS, front_anti_roll_N_m_rad=bar)
        model = full_car_model(car=car)
        print(f"[{i + 1}/{len(BARS_N_M_RAD)}] front anti-roll bar {bar:g} N m/rad: pothole, then "
              f"{args.samples} class B samples of {args.length_m:g} m", flush=True)
        pothole += pothole_rows(model, bar)
        road += class_b_rows(model, bar, args.samples, args.length_m)
    write_csv(args.out / "pothole.csv", pothole)
    write_csv(args.out / "class_b.csv", road)
    plot(args.out / "full_car_seats.png", pothole, road)
    settings = {"car": FULL_CAR_DEFAULTS.replace(passengers=SEATS).as_dict(), "bars_N_m_rad": list(BARS_N_M_RAD),
                "pothole": POTHOLE, "road": {**ROAD, "length_m": args.length_m, "samples": args.samples,
                                             "coherence": "isotropic", "discarded_s": DISCARD_S},
                "wall_time_s": time.perf_counter() - start}
    (args.out / "full_car_seats.json").write_text(json.dumps({"settings": settings, "pothole": pothole,
                                                              "class_b": road}, indent=1))
    for bar in BARS_N_M_RAD:
        p = {r["seat"]: r for r in pothole if r["front_anti_roll_N_m_rad"] == bar}
        c = {r["seat"]: r for r in road if r["front_anti_roll_N_m_rad"] == bar}
        print(f"front bar {bar / 1e3:4g} kN m/rad: pothole pelvis peak rear-left {p['rear_left_passenger']['peak_pelvis_m_s2']:.2f}"
              f" / driver {p['driver']['peak_pelvis_m_s2']:.2f} m/s^2 "
              f"({p['rear_left_passenger']['peak_pelvis_m_s2'] / p['driver']['peak_pelvis_m_s2']:.2f}x); class B seat "
              f"Wk RMS rear-left {c['rear_left_passenger']['seat_weighted_rms_m_s2']:.3f} / driver "
              f"{c['driver']['seat_weighted_rms_m_s2']:.3f} m/s^2 "
              f"({c['rear_left_passenger']['seat_weighted_rms_m_s2'] / c['driver']['seat_weighted_rms_m_s2']:.2f}x)")
    print(f"wrote {args.out} in {settings['wall_time_s']:.0f} s")
