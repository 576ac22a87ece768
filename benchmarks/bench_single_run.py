"""One 3-s bump run (x_g = 0.10 m, 10 Hz, coupled model): the four ways of integrating it.

Measured side by side in this process (best of --repeats), each with its accuracy: the error of
the peak pelvis acceleration against scipy LSODA at rtol 1e-10 on the same 1 ms grid.
- Exudyn, symbolic (compiled) user functions: the default path.
- Exudyn, Python user functions.
- scipy solve_ivp LSODA on the same model, at the loosest rtol (decades from 1e-3) whose
  error is within 1 %.
- Exudyn's floor: the same seven masses with only built-in linear connectors (the linearized
  model on a resting road, so no user function at all), same step and sensors.
- The half car (a rigid body, two wheels, two passengers: 14 coordinates, 16 elements) over the
  same bump profile (0.10 m, 0.5 m long at 36 km/h: 10 Hz), its peak driver pelvis against
  LSODA at rtol 1e-10 on its small-angle equations.
- The full car (a 3D body, four wheels, a front anti-roll bar, the default driver and rear-left
  passenger: 17 coordinates, 19 elements) over the same bump under its left wheels only, its
  time against the half car and the quarter car (coupled model) of this process, and its peak
  driver pelvis and worst peak of any mass against LSODA at rtol 1e-10 (small-angle equations).

    python benchmarks/bench_single_run.py [--repeats 5]
"""
import argparse
import platform
import time

import numpy as np

from exudyn_models.analyses.accuracy import errors_against, worst_peak_error
from exudyn_models.analyses.scipy_reference import integrate_with_scipy
from exudyn_models.analyses.transient import default_step_s, run_transient
from exudyn_models.model.compositions import coupled_model, full_car_model, half_car_model
from exudyn_models.model.linearization import linearized
from exudyn_models.roads.inputs import IsolatedIrregularity, Stationary, TwoTrackRoad

DURATION_S = 3.0


def best_time(fn, repeats):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return min(times), result


def peak(result):
    name = "pelvis" if "pelvis" in result.mass_names else "driver_pelvis"
    return float(np.max(np.abs(result.of_mass("a", name))))


def main(repeats: int) -> None:
    model, road = coupled_model(), IsolatedIrregularity.bump(0.10, 10.0)
    step = default_step_s(road, model)             # the runs' own default: every row at the same step
    reference = peak(integrate_with_scipy(model, road, DURATION_S, step, rtol=1e-10, atol=1e-13))
    print(f"machine: {platform.machine()}, {platform.system()}, python {platform.python_version()}; "
          f"3-s bump, step {step * 1e3:g} ms; reference peak pelvis {reference:.4f} m/s^2")
    rows = {}
    for uf in ("symbolic", "python"):
        rows[f"Exudyn, {uf} user functions"] = best_time(
            lambda: run_transient(model, road, DURATION_S, user_functions=uf), repeats)
    for rtol in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8):
        trial = integrate_with_scipy(model, road, DURATION_S, step, rtol=rtol, atol=rtol * 1e-3)
        if abs(peak(trial) - reference) / reference <= 0.01:
            break
    rows[f"scipy LSODA, rtol {rtol:g}"] = best_time(
        lambda: integrate_with_scipy(model, road, DURATION_S, step, rtol=rtol, atol=rtol * 1e-3),
        max(1, repeats // 2))
    floor_model = linearized(model)
    rows["Exudyn floor (built-in linear connectors)"] = best_time(
        lambda: run_transient(floor_model, Stationary(), DURATION_S, step), repeats)
    half, half_road = half_car_model(), IsolatedIrregularity.from_speed(0.10, 10.0, 0.5)
    half_reference = peak(integrate_with_scipy(half, half_road, DURATION_S, step, rtol=1e-10, atol=1e-13))
    rows["Exudyn, half car, symbolic"] = best_time(lambda: run_transient(half, half_road, DURATION_S), repeats)
    full, full_road = full_car_model(), TwoTrackRoad.one_sided(half_road, "left")
    full_reference = integrate_with_scipy(full, full_road, DURATION_S, step, rtol=1e-10, atol=1e-13)
    rows["Exudyn, full car, symbolic, one-sided bump"] = best_time(lambda: run_transient(full, full_road, DURATION_S),
                                                                    repeats)
    base = rows["Exudyn, symbolic user functions"][0]
    print(f"{'method':<44} {'time/run':>10} {'vs symbolic':>12} {'peak pelvis error':>18}")
    for name, (wall, result) in rows.items():
        ref = half_reference if "half car" in name else peak(full_reference) if "full car" in name else reference
        error = "n/a (no bump)" if "floor" in name else f"{abs(peak(result) - ref) / ref * 100:.3f} %"
        print(f"{name:<44} {wall * 1e3:8.1f} ms {wall / base:11.2f}x {error:>18}")
    full_wall, full_result = rows["Exudyn, full car, symbolic, one-sided bump"]
    worst = worst_peak_error(errors_against(full_result, full_reference))
    print(f"full car: {full_wall / rows['Exudyn, half car, symbolic'][0]:.2f}x the half car, {full_wall / base:.2f}x the "
          f"quarter car (coupled); worst peak of any mass against LSODA {worst[0] * 100:.3f} % ({worst[1]})")
    print("targets: python >= 2x symbolic, scipy >= 5x symbolic, symbolic <= 2x floor")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    main(parser.parse_args().repeats)
