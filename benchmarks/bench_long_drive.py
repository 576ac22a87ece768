"""Peak memory and wall time of a long measured drive through ``ridebio profile``'s path
(:func:`exudyn_models.analyses.profile_run.run_profile`): a synthesised class B road (eq. (12),
0.05 m spacing; two correlated tracks for the full car) at 60 km/h, at the default step, with the
linearized comparison run. The drive is integrated and reduced piece by piece, so its peak
resident memory should not grow with its length; the script prints it against a 1 km drive
run first in the same process (the baseline).

    python benchmarks/bench_long_drive.py [--model coupled] [--km 60] [--no-peak-refinement]

A drive whose peaks sit next to a contact switch or a stopper impact is integrated twice (the
peaks refined, as ``ridebio profile`` does by default); the lines say how many passes ran.
"""
import argparse
import resource
import time

import numpy as np

from exudyn_models.analyses.profile_run import plan_profile_run, run_profile
from exudyn_models.model.registry import build_model
from exudyn_models.roads.random import density_per_rad, synthesise_profile, synthesise_two_tracks


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def profile(length_m: float, tracks: int):
    """Distance [m] and elevation [m] every 5 cm; two tracks 1.5 m apart correlated as eq. (12)
    with the isotropic coherence (two independent tracks would differ by metres at the longest
    wavelengths of an hour's road and roll the car over)."""
    if tracks == 1:
        z, left, _ = synthesise_profile(density_per_rad(16e-6), 1.0, length_m, 5.0, 0.05, seed=7)
        return z, left
    z, left, right, _ = synthesise_two_tracks(density_per_rad(16e-6), 1.0, length_m, 5.0, 0.05, 1.5, seed=7)
    return z, np.column_stack([left, right])


def drive(model, length_m: float, tracks: int, refine: bool) -> tuple[float, dict]:
    plan = plan_profile_run(profile(length_m, tracks), 60.0, model, refine_peaks=refine)
    start = time.perf_counter()
    run = run_profile(plan, progress=lambda done, total: print(f"\r  {done:7.0f} / {total:.0f} s", end="", flush=True))
    print()
    return time.perf_counter() - start, run.summary


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default="coupled")
    parser.add_argument("--km", type=float, default=60.0)
    parser.add_argument("--no-peak-refinement", action="store_true", help="integrate each drive once")
    args = parser.parse_args()
    refine = not args.no_peak_refinement
    model = build_model(args.model)
    tracks = 2 if args.model == "full-car" else 1
    passes = lambda settings: f"{1 + settings.get('refinement_passes', 0)} pass(es)"     # noqa: E731
    wall, summary = drive(model, 1e3, tracks, refine)
    base = peak_rss_mb()
    print(f"1 km (baseline): {summary['settings']['steps']} steps, {passes(summary['settings'])}, {wall:.1f} s, "
          f"peak RSS {base:.0f} MB")
    wall, summary = drive(model, args.km * 1e3, tracks, refine)
    peak = peak_rss_mb()
    print(f"{args.km:g} km: {summary['settings']['steps']} steps in {summary['settings']['pieces']} pieces, "
          f"{passes(summary['settings'])}, {wall:.1f} s "
          f"({wall / summary['settings']['steps'] * 1e6:.1f} us per step: every pass and the linearized run), "
          f"peak RSS {peak:.0f} MB "
          f"({peak / base:.2f}x the 1 km drive); histories kept every "
          f"{summary['histories']['output_step_s'] * 1e3:g} ms ({summary['histories']['samples']} samples)")
    first = next(iter(summary["iso2631"]))
    print(f"  {first} = {summary['iso2631'][first]:.4g}, warnings: {len(summary['warnings'])}")


if __name__ == "__main__":
    main()
