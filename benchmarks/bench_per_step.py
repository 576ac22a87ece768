"""Per-step cost of the long paths against a bump run of the same model, duration and step.

Measured side by side in this process (best of --repeats, the runs interleaved), symbolic user
functions unless stated:
- a random-road sample (eq. (12), class C at 60 km/h, 30 s, 1 ms): the road as a sampled input
  of the compiled elements (:mod:`exudyn_models.roads.sampled`), and for reference the same road
  through Python user functions everywhere;
- the bump run (0.10 m at 10 Hz, then the road at rest) over the same 30 s: the floor a road
  input can reach, since its elements are compiled closed forms.
Per model: the coupled quarter car, the half car (two contacts, the rear delayed) and the full
car (four contacts on two tracks). Target: random / bump <= 1.3.

Then a harmonic sweep of the coupled model (Section 3.2's sequential continuation, x_g = 10 mm,
2.5-12 Hz in 0.5 Hz steps, up, from the settled 2 Hz orbit), with each settling: its time per
integrated step (the stroboscopic monitor, the period checks, the jumps and each frequency's
system build included; steps = periods integrated x steps per period) against the bump run's,
and the forcing periods per frequency.

    python benchmarks/bench_per_step.py [--repeats 3] [--part all|random|harmonic]
"""
import argparse
import time

from exudyn_models.analyses.harmonic import steady_state, sweep_frequencies
from exudyn_models.analyses.random_ensemble import sample_road_input
from exudyn_models.analyses.transient import run_transient
from exudyn_models.core.limits import SETTLING
from exudyn_models.model.compositions import coupled_model, full_car_model, half_car_model
from exudyn_models.roads.inputs import HarmonicRoad, IsolatedIrregularity, TwoTrackRoad
from exudyn_models.solver.integration import steps_per_period

STEP_S = 1e-3
ROAD = {"road_class": "C", "speed_kmh": 60.0, "length_m": 500.0, "f_max_hz": 25.0}
"""30 s at 60 km/h."""


def best_times(runs: dict, repeats: int) -> dict:
    """The best wall time [s] of each run, the runs interleaved (one of each per repeat), so
    that a slow spell of the machine does not fall on one row only."""
    times = {name: [] for name in runs}
    for _ in range(repeats):
        for name, fn in runs.items():
            start = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - start)
    return {name: min(t) for name, t in times.items()}


def main(repeats: int, part: str = "all") -> None:
    if part in ("all", "random"):
        random_roads(repeats)
    if part in ("all", "harmonic"):
        harmonic(repeats)


def random_roads(repeats: int) -> None:
    """Random-road samples against the bump run, per model."""
    print(f"{'model':<10} {'path':<46} {'us/step':>8} {'vs bump':>8}")
    for build in (coupled_model, half_car_model, full_car_model):
        model = build()
        base, _ = sample_road_input(model, ROAD, 3, STEP_S)
        duration = float((base.left if isinstance(base, TwoTrackRoad) else base).t_s[-1])
        steps = round(duration / STEP_S)
        bump = IsolatedIrregularity.from_speed(0.10, 10.0, 0.5)
        if model.name == "full-car":
            bump = TwoTrackRoad.one_sided(bump, "left")
        rows = best_times({
            "bump run, compiled closed form": lambda: run_transient(model, bump, duration, STEP_S),
            "random road, sampled input of compiled elements":
                lambda: run_transient(model, base, duration, STEP_S, comfort=True),
            "random road, Python user functions":
                lambda: run_transient(model, base, duration, STEP_S, comfort=True, user_functions="python")}, repeats)
        floor = rows["bump run, compiled closed form"]
        for name, wall in rows.items():
            print(f"{model.name:<10} {name:<46} {wall / steps * 1e6:8.2f} {wall / floor:7.2f}x")
    print("target: random road, sampled input <= 1.3x the bump run")


def harmonic(repeats: int) -> None:
    """The harmonic sweep's time per integrated step against a bump run of the same model."""
    model = coupled_model()
    frequencies = sweep_frequencies(2.0, 12.0, 0.5, "up")
    start = steady_state(model, HarmonicRoad(0.01, frequencies[0]))      # the sweep's start, not timed
    sweeps = {}

    def sweep(settling):        # frequency_sweep's continuation, from the settled first frequency
        settled, points = start, []
        for f in frequencies[1:]:
            settled = steady_state(model, HarmonicRoad(0.01, float(f)), (settled.position, settled.velocity),
                                   settling=settling)
            points.append(settled)
        sweeps[settling] = points

    bump = IsolatedIrregularity.from_speed(0.10, 10.0, 0.5)
    rows = best_times({**{s: (lambda s=s: sweep(s)) for s in SETTLING},
                       "bump run, 30 s": lambda: run_transient(model, bump, 30.0, STEP_S)}, repeats)
    floor = rows["bump run, 30 s"] / round(30.0 / STEP_S) * 1e6
    print("\nharmonic sweep, coupled, 10 mm, 2.5-12 Hz / 0.5 Hz, from the settled 2 Hz orbit:")
    print(f"{'settling':<13} {'periods':>8} {'per freq.':>9} {'steps':>8} {'sweep [s]':>9} {'us/step':>8} {'vs bump':>8}")
    for settling in SETTLING:
        points = sweeps[settling]
        steps = sum(p.periods_integrated * steps_per_period(p.frequency_hz) for p in points)
        periods = sum(p.periods_integrated for p in points)
        per_step = rows[settling] / steps * 1e6
        print(f"{settling:<13} {periods:8d} {periods / len(points):9.1f} {steps:8d} {rows[settling]:9.2f} "
              f"{per_step:8.2f} {per_step / floor:7.2f}x")
    print(f"{'bump run':<13} {'':>8} {'':>9} {'':>8} {'':>9} {floor:8.2f} {1:7.2f}x")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--part", choices=("all", "random", "harmonic"), default="all")
    args = parser.parse_args()
    main(args.repeats, args.part)
