"""A 40-case batch through the study engine: a dask LocalCluster of 2 workers against 1 worker.

The cases are a Fig. 7-style seat map (10 cm bump at 10 Hz, 3 s, default step) over 8 seat
stiffnesses x 5 damping ratios. Each cluster is started and warmed up (every worker imports the
model and runs a case) before the clock starts, so the ratio measures the batch, not the
start-up, which is printed separately; best of REPEATS batches. The serial in-process run is
shown for reference.

``--part ensemble``: 12 random-road samples (class C at 60 km/h, 1000 m: 60 s at 1 ms each) on
2 workers, against the same on 2 workers started with dask's own MALLOC_TRIM_THRESHOLD_ (the
baseline, set in their environment as dask does) and serially in-process: the median time of a
sample's runner (on the worker) and the batch's wall time.

``--part studies``: six such 40-case seat maps one after the other (as the six studies of
Figs. 7-9 in ``ridebio reproduce``), each on a 2-worker cluster of its own (the baseline), against
all six on one cluster (:func:`~exudyn_models.studies.engine.shared_local_cluster`, as the reproduction
runs them), clusters started on the clock, best of STUDY_REPEATS interleaved.

    python benchmarks/bench_batch.py [--out DIR] [--part seat-map|ensemble|studies|all]
"""
import argparse
import contextlib
import copy
import json
import os
import statistics
import tempfile
import time
from pathlib import Path

from exudyn_models.studies.analysis_types.random_road import ensemble_cases
from exudyn_models.studies.analysis_types.transient import transient_case
from exudyn_models.studies.cases import DEFAULT_SPEC, run_case
from exudyn_models.studies.engine import TRIM_VARIABLE, run_study, shared_local_cluster, start_local_cluster

REPEATS = 3
"""Each batch is run this many times (fresh case ids) and the best time is kept."""


def seat_map_cases():
    cases = []
    for k3, zeta3 in ((k, z) for k in (2e4, 5e4, 1e5, 2e5, 5e5, 1e6, 2e6, 4e6) for z in (0.1, 0.25, 0.5, 1.0, 2.0)):
        spec = copy.deepcopy(DEFAULT_SPEC)
        spec["parameters"].update(k3=k3, zeta3=zeta3)
        cases.append(transient_case(spec, {"k3": k3, "zeta3": zeta3}))
    return cases


def timed_on_cluster(workers: int, out: Path) -> tuple[float, float]:
    from distributed import Client

    start = time.perf_counter()
    cluster = start_local_cluster(workers)
    with Client(cluster) as client:
        client.run(lambda: run_case(copy.deepcopy(DEFAULT_SPEC)))   # warm every worker
        startup = time.perf_counter() - start
        walls = []
        for repeat in range(REPEATS):
            begin = time.perf_counter()
            summary = run_study(seat_map_cases(), out / f"w{workers}-{repeat}", run_case,
                                scheduler=client, progress=False)
            walls.append(time.perf_counter() - begin)
            assert summary.computed == 40 and not summary.failed
        wall = min(walls)
    cluster.close()
    return wall, startup


def seat_map(out: Path) -> None:
    run_case(copy.deepcopy(DEFAULT_SPEC))
    serial = float("inf")
    for repeat in range(REPEATS):
        begin = time.perf_counter()
        run_study(seat_map_cases(), out / f"serial-{repeat}", run_case, workers=1, progress=False)
        serial = min(serial, time.perf_counter() - begin)
    one, start1 = timed_on_cluster(1, out)
    two, start2 = timed_on_cluster(2, out)
    print(f"40 cases on {os.cpu_count()} cores:")
    print(f"  serial, in-process : {serial:6.2f} s")
    print(f"  dask, 1 worker     : {one:6.2f} s (cluster start-up {start1:.1f} s)")
    print(f"  dask, 2 workers    : {two:6.2f} s (cluster start-up {start2:.1f} s)")
    print(f"ratio 1 worker / 2 workers: {one / two:.2f}x (target >= 1.8x)")


ENSEMBLE_ROAD = {"road_class": "C", "speed_kmh": 60.0, "length_m": 1000.0, "f_max_hz": 25.0}
ENSEMBLE_SAMPLES = 12


def ensemble_batch(out: Path, workers: int, trim: int | None, seed: int) -> tuple[float, float]:
    """(wall [s], median runner time per sample [s]) of one ensemble batch; ``trim`` set as the
    workers' MALLOC_TRIM_THRESHOLD_ (the parent's environment is theirs) or None (our default)."""
    from distributed import Client

    cases = ensemble_cases("coupled", ENSEMBLE_ROAD, ENSEMBLE_SAMPLES, seed, {"damper": "constant"})
    folder = out / f"ensemble-w{workers}-trim{trim}-{seed}"
    if workers == 1:
        begin = time.perf_counter()
        run_study(cases, folder, run_case, workers=1, progress=False)
    else:
        saved = os.environ.get(TRIM_VARIABLE)
        if trim is not None:
            os.environ[TRIM_VARIABLE] = str(trim)
        try:
            cluster = start_local_cluster(workers)
        finally:
            os.environ.pop(TRIM_VARIABLE, None)
            if saved is not None:
                os.environ[TRIM_VARIABLE] = saved
        with Client(cluster) as client:
            client.run(lambda: run_case(cases[0].spec))                   # warm every worker
            begin = time.perf_counter()
            run_study(cases, folder, run_case, scheduler=client, progress=False)
        cluster.close()
    wall = time.perf_counter() - begin
    runner = [json.loads(p.read_text())["wall_time_s"] for p in (folder / "cases").glob("*.json")]
    assert len(runner) == ENSEMBLE_SAMPLES
    return wall, statistics.median(runner)


def ensemble(out: Path) -> None:
    run_case(ensemble_cases("coupled", ENSEMBLE_ROAD, 1, 99, {"damper": "constant"})[0].spec)   # warm this process
    rows = {"2 workers, dask's MALLOC_TRIM_THRESHOLD_ (before)": (2, 65536),
            "2 workers, without it (now)": (2, None), "serial, in-process": (1, None)}
    best = {name: (float("inf"), float("inf")) for name in rows}
    for repeat in range(REPEATS):                                              # interleaved
        for name, (workers, trim) in rows.items():
            wall, median = ensemble_batch(out, workers, trim, repeat)
            best[name] = (min(best[name][0], wall), min(best[name][1], median))
    base_wall, base_case = best["2 workers, dask's MALLOC_TRIM_THRESHOLD_ (before)"]
    print(f"{ENSEMBLE_SAMPLES} random-road samples (class C, 60 km/h, 60 s at 1 ms), best of {REPEATS}:")
    print(f"  {'run':<50} {'wall [s]':>8} {'per sample on the worker [s]':>29} {'vs before':>9}")
    for name, (wall, median) in best.items():
        print(f"  {name:<50} {wall:8.2f} {median:29.3f} {base_case / median:8.2f}x")


STUDIES = 6
STUDY_REPEATS = 2


def studies_in_a_row(out: Path, shared: bool) -> float:
    """Wall time [s] of STUDIES seat maps run one after the other, cluster start-ups included."""
    begin = time.perf_counter()
    with shared_local_cluster(2) if shared else contextlib.nullcontext():
        for study in range(STUDIES):
            summary = run_study(seat_map_cases(), out / f"study-{study}", run_case, workers=2, progress=False)
            assert summary.computed == 40 and not summary.failed
    return time.perf_counter() - begin


def studies(out: Path) -> None:
    best = {"a cluster per study (before)": float("inf"), "one shared cluster (now)": float("inf")}
    for repeat in range(STUDY_REPEATS):                                         # interleaved
        for name, shared in zip(best, (False, True)):
            best[name] = min(best[name], studies_in_a_row(out / f"{'shared' if shared else 'own'}-{repeat}", shared))
    base = best["a cluster per study (before)"]
    print(f"{STUDIES} studies of 40 seat-map cases in a row on 2 workers, best of {STUDY_REPEATS}:")
    for name, wall in best.items():
        print(f"  {name:<30} {wall:7.2f} s  {base / wall:5.2f}x")
    print(f"  saved per study: {(base - best['one shared cluster (now)']) / STUDIES:.2f} s")


def main(out: Path, part: str) -> None:
    if part in ("seat-map", "all"):
        seat_map(out)
    if part in ("ensemble", "all"):
        ensemble(out)
    if part in ("studies", "all"):
        studies(out)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, help="folder for the case files (default: a temporary folder)")
    parser.add_argument("--part", choices=("seat-map", "ensemble", "studies", "all"), default="all")
    args = parser.parse_args()
    if args.out:
        main(args.out, args.part)
    else:
        with tempfile.TemporaryDirectory() as tmp:
            main(Path(tmp), args.part)
