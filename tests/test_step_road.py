"""The step road (a kerb): a road type added as one module and one registry entry.

Checked against what does not share its code: the half-cosine ramp's closed form (its
velocity is the derivative of its position, it reaches the height at tau and stays), and the
physics of the model after it: every mass ends at its static equilibrium raised by the step
height, and the tyre carries the car's weight again (static equilibrium from the load path).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from exudyn_models.analyses.transient import run_transient
from exudyn_models.core.checks import ParameterError
from exudyn_models.core.mathops import NUMPY, SCALAR
from exudyn_models.model.registry import build_model
from exudyn_models.model.statics import static_equilibrium
from exudyn_models.roads.registry import ROADS
from exudyn_models.roads.step import StepRoad
from exudyn_models.studies.analysis_types.transient import TransientCase
from exudyn_models.studies.case_spec import build_road
from exudyn_models.studies.cases import run_case

HEIGHT_M = 0.05


def test_the_ramp_is_its_closed_form_and_its_velocity_its_derivative():
    road = StepRoad.from_speed(HEIGHT_M, 36 / 3.6, 0.5)              # 0.5 m ramp at 36 km/h: tau = 50 ms
    assert road.tau_s == pytest.approx(0.05, rel=1e-12)
    t = np.linspace(-0.02, 0.1, 2401)
    x = road.position(t)
    assert x[t < 0] == pytest.approx(0.0, abs=0.0)
    assert x[t > road.tau_s] == pytest.approx(HEIGHT_M, abs=1e-15)
    inside = (t >= 0) & (t <= road.tau_s)
    assert x[inside] == pytest.approx(HEIGHT_M / 2 * (1 - np.cos(np.pi * t[inside] / 0.05)), abs=1e-15)
    dt = t[1] - t[0]
    derivative = np.gradient(x, dt)
    smooth = np.abs(t - 0.0) > 2 * dt
    smooth &= np.abs(t - road.tau_s) > 2 * dt
    assert road.velocity(t)[smooth] == pytest.approx(derivative[smooth], abs=1e-3 * np.pi * HEIGHT_M / 0.1)
    assert road.position(0.03, SCALAR) == pytest.approx(float(road.position(np.array(0.03), NUMPY)), abs=1e-15)


def test_the_coupled_model_ends_raised_by_the_step_and_the_tyre_carries_the_weight_again():
    model = build_model("coupled")
    road = StepRoad(HEIGHT_M, 10.0)
    result = run_transient(model, road, duration_s=15.0)
    static = static_equilibrium(model)
    end = result.x[-1]
    assert end - static.x == pytest.approx(np.full(model.dofs, HEIGHT_M), abs=2e-5)   # 0.04 % of the height
    assert np.max(np.abs(result.v[-1])) < 1e-3
    tyre = model.element_of("tyre").number
    weight = float(np.sum(model.mass_vector_kg)) * model.parameters.g
    assert result.of_element("F", tyre)[-1] == pytest.approx(weight, rel=2e-4)


def test_the_compiled_and_the_python_road_agree():
    model = build_model("quarter-car")
    road = StepRoad(HEIGHT_M, 10.0)
    compiled = run_transient(model, road, duration_s=0.5)
    python = run_transient(model, road, duration_s=0.5, user_functions="python")
    assert compiled.a == pytest.approx(python.a, rel=1e-9, abs=1e-9)


def test_a_study_case_names_the_step_and_refuses_a_bad_table():
    assert "step" in ROADS
    case = TransientCase("half-car", road={"type": "step", "amplitude_m": HEIGHT_M, "speed_kmh": 36.0,
                                           "length_m": 0.5}, duration_s=1.5)
    out = run_case(case.to_dict())
    assert out["warnings"] == []
    rise = build_road(case.road)
    assert rise.position(1.0) == pytest.approx(HEIGHT_M)
    assert out["scalars"]["front_tyre_liftoff_count"] == 0
    with pytest.raises(ParameterError, match="road.amplitude_m: missing"):
        build_road({"type": "step", "frequency_hz": 10.0})
    with pytest.raises(ParameterError, match="road.phase_rad is not used by a step road"):
        build_road({"type": "step", "amplitude_m": 0.05, "frequency_hz": 10.0, "phase_rad": math.pi})
    with pytest.raises(ParameterError, match="height_m = -0.05 is out of range: allowed a finite number >= 0"):
        StepRoad(-0.05, 10.0)
    with pytest.raises(ParameterError, match="road.type = 'kerb' is out of range: allowed bump, pothole"):
        build_road({"type": "kerb", "amplitude_m": 0.05, "frequency_hz": 10.0})
