"""Wall time and peak memory of the 300-sample class A ensemble at 120 km/h (Figs. 14-15)
through the study engine on 2 workers, with the ensemble reduction (mean PSDs, eq. (11)).

Each sample keeps only its reductions (Welch PSDs, RMS, ISO 2631-1 values), never its
histories. Peak resident memory of the client process and of each worker is read from the
operating system.

    python benchmarks/bench_memory.py [--samples 300] [--workers 2]
"""
import argparse
import resource
import tempfile
import time
from pathlib import Path

from distributed import Client

from exudyn_models.analyses.random_ensemble import ensemble_summary
from exudyn_models.model.registry import build_model
from exudyn_models.studies.analysis_types.random_road import ensemble_cases
from exudyn_models.studies.cases import case_parameters, run_case
from exudyn_models.studies.engine import run_study, start_local_cluster

ROAD = {"road_class": "A", "speed_kmh": 120.0, "length_m": 1000.0, "f_max_hz": 25.0}


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--samples", type=int, default=300)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    cases = ensemble_cases("coupled", ROAD, args.samples, seed=0)
    cluster = start_local_cluster(args.workers)
    with Client(cluster) as client, tempfile.TemporaryDirectory() as tmp:
        summary = run_study(cases, Path(tmp), run_case, scheduler=client, progress=True, name="class A, 120 km/h")
        start = time.perf_counter()
        ensemble = ensemble_summary(cases, Path(tmp), build_model("coupled", case_parameters({})), ROAD).as_dict()
        reduce_s = time.perf_counter() - start
        workers = client.run(peak_rss_mb)
    cluster.close()
    print(f"{args.samples} samples of {ROAD['length_m']:g} m ({ROAD['length_m'] / (ROAD['speed_kmh'] / 3.6):.0f} s each) "
          f"in {summary.wall_time_s:.1f} s on {args.workers} workers, {len(summary.failed)} failed; "
          f"ensemble reduction {reduce_s:.1f} s")
    print(f"pelvis RMS {ensemble['rms_acceleration_m_s2']['pelvis']:.4f} m/s^2 "
          f"(eq. (11): {ensemble['linear_rms_acceleration_m_s2']['pelvis']:.4f})")
    total = peak_rss_mb() + sum(workers.values())
    print(f"peak resident memory: client {peak_rss_mb():.0f} MB; workers "
          + ", ".join(f"{v:.0f} MB" for v in workers.values()) + f"; total {total:.0f} MB (target < 1024 MB)")


if __name__ == "__main__":
    main()
