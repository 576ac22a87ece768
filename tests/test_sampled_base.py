"""A tabulated road read by compiled elements (:mod:`exudyn_models.roads.sampled`) against the
same road through Python user functions, which interpolate the table at every call."""
import numpy as np
import pytest

from exudyn_models.analyses.random_ensemble import sample_record, sample_road_input
from exudyn_models.analyses.transient import run_transient
from exudyn_models.core.mathops import SCALAR
from exudyn_models.model.compositions import coupled_model, full_car_model, half_car_model
from exudyn_models.roads.inputs import TabulatedRoad
from exudyn_models.roads.sampled import SampledBase, sampled_bases_update

ROAD = {"road_class": "C", "speed_kmh": 60.0, "length_m": 360.0, "f_max_hz": 25.0}


@pytest.mark.parametrize("build", [coupled_model, half_car_model, full_car_model], ids=["coupled", "half car",
                                                                                         "full car"])
def test_a_random_road_sample_is_the_python_paths_to_round_off(build):
    """Every RMS and PSD value of a sample (the rear axle delayed on the cars, two tracks on the
    full car), compiled elements on the sampled road against Python user functions throughout,
    within the promised 1e-6 over the road's band (measured: RMS 1e-12, PSD bins 1e-8 where they
    are 1e-7 of the peak: the Newton iterates of the two paths differ by round-off)."""
    model = build()
    base, _ = sample_road_input(model, ROAD, 11, 1e-3)
    end = float((base.left if hasattr(base, "left") else base).t_s[-1])
    compiled = run_transient(model, base, end, 1e-3, comfort=True)
    python = run_transient(model, base, end, 1e-3, comfort=True, user_functions="python")
    assert compiled.settings["solver_reduced_steps"] == python.settings["solver_reduced_steps"] == 0
    a, b = sample_record(model, compiled, 11), sample_record(model, python, 11)
    for key, value in b["scalars"].items():
        assert a["scalars"][key] == pytest.approx(value, rel=1e-6, abs=1e-12), key
    psd_a, psd_b, f = a["dataset"].psd.values, b["dataset"].psd.values, a["dataset"].frequency.values
    band = f <= ROAD["f_max_hz"]                  # above it the PSD is the integrator's noise floor, 1e-16
    np.testing.assert_allclose(psd_a[:, band], psd_b[:, band], rtol=1e-6, atol=0)
    np.testing.assert_allclose(psd_a, psd_b, rtol=0, atol=1e-9 * psd_b.max())
    np.testing.assert_allclose(compiled.x, python.x, rtol=0, atol=1e-11)


def test_off_the_grid_the_table_is_interpolated_as_the_python_path_does():
    t = np.linspace(0.0, 1.0, 101)
    road = TabulatedRoad(tuple(t), tuple(np.sin(3 * t)))
    base = SampledBase(road, 0.01, 100)
    before_step = sampled_bases_update([base])
    for time in (0.0, 0.37, 0.371234, 0.999, 1.0, 1.5):          # on the grid, between, its end, after it
        assert before_step(None, time) is True
        assert base.position(time, _symbolic()).Evaluate() == road.position(time, SCALAR)
        assert base.velocity(time, _symbolic()).Evaluate() == road.velocity(time, SCALAR)


def test_a_time_is_on_the_grid_within_its_summation_round_off():
    """Exudyn's time is a sum of steps: 30000 steps of 1 ms end 1.4e-11 s after 30 s, and the
    pre-step reads grid point 30000 there, half a step later the table between the points."""
    table = np.linspace(0.0, 30.001, 3001)
    road = TabulatedRoad(tuple(table), tuple(np.cos(table) + table**2))
    base = SampledBase(road, 1e-3, 30001)
    before_step = sampled_bases_update([base])
    on_grid = np.arange(30002) * 1e-3                             # the grid points k step_s
    t = sum([1e-3] * 30000)
    assert t != on_grid[30000]
    before_step(None, t)
    assert base.position(t, _symbolic()).Evaluate() == road.position(on_grid[30000], SCALAR)
    assert base.velocity(t, _symbolic()).Evaluate() == road.velocity(on_grid[30000], SCALAR)
    half = 30.0 + 0.5e-3
    before_step(None, half)
    assert base.position(half, _symbolic()).Evaluate() == road.position(half, SCALAR)
    assert road.position(half, SCALAR) != road.position(on_grid[30000], SCALAR)


def _symbolic():
    from exudyn_models.core.mathops import symbolic_ops

    return symbolic_ops()
