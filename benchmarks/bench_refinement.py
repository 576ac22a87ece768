"""Cost of refining the peaks next to a contact switch or a stopper impact
(``run_transient(refine_peaks=True)``, the default of every transient case and of ``ridebio
bump``): each case's run with and without, in one process, best of 5 with the two interleaved;
the ratio is what compares (the machine's speed varies by up to 1.5x).

    python benchmarks/bench_refinement.py
"""
import time

import numpy as np

from exudyn_models.analyses.transient import run_transient
from exudyn_models.model.parameters import FULL_CAR_DEFAULTS, HALF_CAR_DEFAULTS, PAPER_DEFAULTS
from exudyn_models.model.registry import coupled_model, full_car_model, half_car_model
from exudyn_models.roads.inputs import IsolatedIrregularity, TwoTrackRoad

BILINEAR = PAPER_DEFAULTS.replace(damper="bilinear")
BUMP_40 = IsolatedIrregularity.from_speed(0.1, 40 / 3.6, 0.5)
CASES = {
    "full car, 10 cm x 0.5 m bump at 40 km/h, both tracks (body roll on a stopper kink)":
        (full_car_model(BILINEAR, FULL_CAR_DEFAULTS), TwoTrackRoad(BUMP_40, BUMP_40)),
    "half car, 10 cm x 0.5 m bump at 40 km/h": (half_car_model(BILINEAR, HALF_CAR_DEFAULTS), BUMP_40),
    "coupled, 14 cm pothole at 10 Hz": (coupled_model(BILINEAR), IsolatedIrregularity(0.14, 10.0, np.pi)),
    "coupled, 10 cm bump at 10 Hz": (coupled_model(PAPER_DEFAULTS), IsolatedIrregularity(0.1, 10.0)),
}


def best_of(runs: int, call) -> tuple[float, object]:
    best, result = np.inf, None
    for _ in range(runs):
        start = time.perf_counter()
        result = call()
        best = min(best, time.perf_counter() - start)
    return best, result


def main() -> None:
    print("| case | plain | refined | ratio | refined grid steps | passes |")
    print("|---|---|---|---|---|---|")
    for name, (model, road) in CASES.items():
        plain = refined = np.inf
        for _ in range(5):
            plain = min(plain, best_of(1, lambda: run_transient(model, road, 3.0))[0])
            wall, result = best_of(1, lambda: run_transient(model, road, 3.0, refine_peaks=True))
            refined = min(refined, wall)
        s = result.settings
        print(f"| {name} | {plain * 1e3:.0f} ms | {refined * 1e3:.0f} ms | {refined / plain:.2f} | "
              f"{s.get('refined_steps', 0)} | {s.get('refinement_passes', 0)} |")


if __name__ == "__main__":
    main()
