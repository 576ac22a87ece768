"""Convergence study behind the step of the random-road ensembles (Figs. 14-16, eq. (12)).

What an ensemble reports, per sample and as ensemble means: the RMS absolute acceleration of
every mass after the discarded start, the ISO 2631-1 values at every seat (Wk-weighted RMS,
MTVV, VDV, crest factor, SEAT), the Welch PSD of every mass's acceleration (compared here in
one-third-octave band powers from 0.5 to 25 Hz, the road's f_max) and the contact-loss times
and counts. Each is compared at steps of 0.5, 1, 1.4 and 2 ms with the same sample (the same
phases: the road table is the same sum of harmonics, sampled on each step's grid) at 0.25 ms.

Steps beyond the transients' rule (8 steps per period of the 88.7 Hz torso mode: 1.41 ms) are
run with that rule set aside here (``STEPS_PER_MODE_PERIOD`` lowered for this script only): the
question is whether what an ensemble reports needs the mode resolved. Writes
ensemble_step_convergence.csv and .json to --out, progress to stderr.

    python benchmarks/ensemble_step_convergence.py --out results/ensemble_steps [--seeds 3]
"""
import argparse
import csv
import json
import sys
import time
from pathlib import Path

import numpy as np

import exudyn_models.analyses.transient as transient
from exudyn_models.analyses.random_ensemble import run_sample, sample_record
from exudyn_models.model.registry import build_model

STEPS_S = (0.5e-3, 1e-3, 1.4e-3, 2e-3)
REFERENCE_STEP_S = 0.25e-3
ROADS = {  # the paper's four ensembles (coupled model), and class C at 60 km/h for the half and full cars
    "A_120": {"road_class": "A", "speed_kmh": 120.0},
    "BC_60": {"sg_ref": 32e-6, "speed_kmh": 60.0},
    "BC_120": {"sg_ref": 32e-6, "speed_kmh": 120.0},
    "C_60": {"road_class": "C", "speed_kmh": 60.0},
}
MODEL_ROADS = {"coupled": tuple(ROADS), "half-car": ("C_60",), "full-car": ("C_60",)}
BANDS_HZ = 0.5 * 2.0 ** (np.arange(0, 17) / 3)          # one-third octaves, 0.5 .. 25.4 Hz


def band_powers(record) -> np.ndarray:
    """(mass, band) power [(m/s^2)^2] of each mass's Welch PSD in one-third-octave bands."""
    ds = record["dataset"]
    f, psd = ds.frequency.values, ds.psd.values
    df = f[1] - f[0]
    return np.array([[psd[i, (f >= lo) & (f < hi)].sum() * df for lo, hi in zip(BANDS_HZ[:-1], BANDS_HZ[1:])]
                     for i in range(psd.shape[0])])


def compare(record, reference) -> dict:
    """Worst relative errors of the RMS and ISO values and of the band powers above 1 % of the
    largest band of their mass; worst contact-time difference [s]; whether the counts agree."""
    s, r = record["scalars"], reference["scalars"]
    rel = lambda keys: max((abs(s[k] - r[k]) / abs(r[k]) for k in keys if r[k]), default=0.0)  # noqa: E731
    bands, bands_ref = band_powers(record), band_powers(reference)
    significant = bands_ref > 0.01 * bands_ref.max(axis=1, keepdims=True)
    return {"rms_rel": rel([k for k in r if k.startswith("rms_acceleration_")]),
            "iso_rel": rel([k for k in r if k.startswith("iso2631_")]),
            "band_rel": float(np.max(np.abs(bands - bands_ref)[significant] / bands_ref[significant])),
            "contact_s": max((abs(s[k] - r[k]) for k in r if k.startswith("contact_loss_")), default=0.0),
            "contact_loss_s": sum(r[k] for k in r if k.startswith("contact_loss_"))}


def main(out: Path, seeds: int) -> None:
    transient.STEPS_PER_MODE_PERIOD = 4        # this study only: see the module docstring
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name, roads in MODEL_ROADS.items():
        model = build_model(name)
        for road_name in roads:
            road = {**ROADS[road_name], "length_m": 1000.0, "f_max_hz": 25.0}
            for seed in range(seeds):
                start = time.perf_counter()
                reference = sample_record(model, run_sample(model, road, seed, REFERENCE_STEP_S)[0], seed)
                for step in STEPS_S:
                    res = run_sample(model, road, seed, step)[0]
                    row = {"model": name, "road": road_name, "seed": seed, "step_ms": step * 1e3,
                           "wall_s": res.settings["wall_time_s"], **compare(sample_record(model, res, seed), reference)}
                    rows.append(row)
                print(f"{name} {road_name} seed {seed}: {time.perf_counter() - start:.1f} s", file=sys.stderr)
    with open(out / "ensemble_step_convergence.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    (out / "ensemble_step_convergence.json").write_text(json.dumps(
        {"reference_step_s": REFERENCE_STEP_S, "roads": ROADS, "rows": rows}, indent=2))
    print("| model | road | step | RMS (worst) | ISO 2631-1 (worst) | band powers (worst) | contact times | "
          "wall per sample |")
    print("|---|---|---|---|---|---|---|---|")
    for name, roads in MODEL_ROADS.items():
        for road_name in roads:
            for step in STEPS_S:
                sel = [r for r in rows if r["model"] == name and r["road"] == road_name and r["step_ms"] == step * 1e3]
                worst = {k: max(r[k] for r in sel) for k in ("rms_rel", "iso_rel", "band_rel", "contact_s")}
                print(f"| {name} | {road_name} | {step * 1e3:g} ms | {worst['rms_rel']:.3%} | {worst['iso_rel']:.3%} | "
                      f"{worst['band_rel']:.3%} | {worst['contact_s'] * 1e3:.2f} ms | "
                      f"{np.mean([r['wall_s'] for r in sel]):.2f} s |")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    main(args.out, args.seeds)
