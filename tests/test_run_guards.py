"""Guards of a transient run: the largest step (road, highest mode, Wk band), the cost limit,
a uniform output grid at any length, clear solver errors, and the summary's physics warnings."""
import math

import numpy as np
import pytest

from exudyn_models.analyses.transient import (
    MAX_STEPS,
    STEPS_PER_MODE_PERIOD,
    check_finite_states,
    check_kept_memory,
    check_run_grid,
    default_step_s,
    grid_indices,
    highest_frequency_hz,
    max_step_s,
    run_transient,
)
from exudyn_models.model.compositions import coupled_model, quarter_car_model
from exudyn_models.model.parameters import PAPER_DEFAULTS, ParameterError
from exudyn_models.model.registry import build_model
from exudyn_models.roads.inputs import IsolatedIrregularity, Stationary, TabulatedRoad
from exudyn_models.solver.integration import SolverFailed
from postprocess.measures.injury import head_injury_criterion
from postprocess.measures.summary import transient_summary


def quarter_car_frequencies_hz(p=PAPER_DEFAULTS):
    """The 2-DOF quarter car's undamped frequencies in closed form: the roots in omega^2 of
    m1 m2 w^4 - (k1 m2 + k2 m2 + k2 m1) w^2 + k1 k2 = 0 (tyre k1, spring k2 between the stoppers)."""
    a, b, c = p.m1 * p.m2, -(p.k1 * p.m2 + p.k2 * p.m2 + p.k2 * p.m1), p.k1 * p.k2
    roots = np.roots([a, b, c])
    return np.sqrt(np.sort(roots.real)) / (2 * np.pi)


def test_highest_frequency_is_the_closed_form_of_the_quarter_car():
    assert highest_frequency_hz(quarter_car_model()) == pytest.approx(quarter_car_frequencies_hz()[-1], rel=1e-9)


def test_a_step_that_cannot_resolve_the_highest_mode_is_refused_before_the_run():
    f = quarter_car_frequencies_hz()[-1]                 # 9.53 Hz: allowed 13.1 ms
    allowed = 1 / (STEPS_PER_MODE_PERIOD * f)
    road = IsolatedIrregularity(0.05, 1.0)               # tau = 0.5 s: the road allows 25 ms
    limit, reason = max_step_s(quarter_car_model(), road)
    assert limit == pytest.approx(allowed, rel=1e-9) and "highest natural frequency" in reason
    with pytest.raises(ParameterError, match=rf"step_s = 0.02 is out of range: allowed <= {allowed:.3g} s \(the "
                                             f"model's highest natural frequency, {f:.4g} Hz"):
        run_transient(quarter_car_model(), road, 3.0, 0.02)
    run_transient(quarter_car_model(), road, 1.0, 0.9 * allowed)          # just inside: runs


def test_the_default_step_and_the_paper_models_pass():
    """The paper's 88.7 Hz pelvis mode allows 1 / (8 x 88.7 Hz) = 1.41 ms > the default 1 ms."""
    for name in ("coupled", "biodynamic", "half-car"):
        limit, _ = max_step_s(build_model(name), IsolatedIrregularity(0.1, 10.0))
        assert 1e-3 < limit < 2e-3, name


def test_the_road_limits_the_step():
    """A tabulated road: one step per point (dz / v0); a bump: tau / 20."""
    v0, dz = 60 / 3.6, 0.05
    t = np.arange(0, 10, dz / v0)
    road = TabulatedRoad(tuple(t), tuple(0.01 * np.sin(t)), "test", v0)
    limit, reason = max_step_s(None, road)
    assert limit == pytest.approx(dz / v0, rel=1e-5) and "point spacing" in reason
    check_run_grid(road, 9.0, dz / v0)                    # a step equal to the spacing passes
    with pytest.raises(ParameterError, match="point spacing"):
        check_run_grid(road, 9.0, 1.1 * dz / v0)
    bump = IsolatedIrregularity(0.1, 10.0)
    assert max_step_s(None, bump)[0] == pytest.approx(math.pi / (2 * math.pi * 10.0) / 20)


def test_comfort_adds_the_wk_band():
    from postprocess.iso2631.part1 import WK_MAX_STEP_S

    road = IsolatedIrregularity(0.05, 0.2)                # tau = 2.5 s: the road and the car allow >= 13 ms
    assert max_step_s(quarter_car_model(), road, comfort=True)[0] == WK_MAX_STEP_S
    with pytest.raises(ParameterError, match="Wk"):
        run_transient(quarter_car_model(), road, 5.0, 0.01, comfort=True)


@pytest.mark.parametrize("parameter, value", [("k3", 1e15), ("m3", 1e-9), ("k7", 1e14)])
def test_absurd_parameters_are_refused_at_once_instead_of_hanging(parameter, value):
    model = coupled_model(PAPER_DEFAULTS.replace(**{parameter: value}))
    assert highest_frequency_hz(model) > 1e5              # sqrt(k / m) / 2 pi: enormous
    with pytest.raises(ParameterError, match=r"step_s = 0.001 is out of range: allowed <= .* highest natural"):
        run_transient(model, IsolatedIrregularity(0.1, 10.0), 3.0, 1e-3)
    with pytest.raises(ParameterError, match=rf"would take .* steps: allowed max_steps = {MAX_STEPS}; raise max_steps"):
        run_transient(model, IsolatedIrregularity(0.1, 10.0), 3.0)          # the default step shrinks with the mode


@pytest.mark.parametrize("step, count", [(1e-320, "more than 1e\\+308"), (3e-9, "1e\\+09")])
def test_the_cost_limit_refuses_before_any_work(coupled, step, count):
    with pytest.raises(ParameterError, match=rf"step_s = {step} for duration_s = 3.0 would take {count} steps"):
        run_transient(coupled, IsolatedIrregularity(0.1, 10.0), 3.0, step)


def test_the_cost_limit_takes_max_steps_and_the_kept_histories_are_bounded(coupled):
    """max_steps guards the cost; what a run returns whole is bounded by MAX_KEPT_BYTES."""
    with pytest.raises(ParameterError, match=r"would take 3e\+07 steps: allowed max_steps = 20000000"):
        check_run_grid(IsolatedIrregularity(0.1, 10.0), 30000.0, 1e-3, model=coupled)
    steps = 30_000_000 // 2
    with pytest.raises(ParameterError, match=r"output_every = 1 keeps 15000001 samples .*about ([0-9.]+) GB\): "
                                             r"allowed <= 4 GB; keep every 2th step or fewer") as err:
        check_kept_memory(coupled, steps, 1)
    per_sample = 8 * (1 + 3 * 7 + 3 * 7 + 2)                # t, (x, v, a) x 7 masses, (d, d', F) x 7 elements, base
    assert float(err.value.args[0].split("about ")[1].split(" GB")[0]) == pytest.approx((steps + 1) * per_sample / 1e9,
                                                                                          rel=1e-3)
    check_kept_memory(coupled, steps, 2)
    with pytest.raises(ParameterError, match="allowed max_steps = 100;"):
        run_transient(coupled, IsolatedIrregularity(0.1, 10.0), 1.0, 1e-3, max_steps=100)
    assert run_transient(quarter_car_model(), Stationary(), 0.1, 1e-3, max_steps=100).t.size == 101
    with pytest.raises(ParameterError, match="max_steps = 0 is out of range"):
        check_run_grid(Stationary(), 1.0, 1e-3, max_steps=0)


def test_an_hour_of_profile_at_60_kmh_fits_the_cost_limit_at_the_default_step(coupled):
    v0 = 60 / 3.6
    t = np.arange(0, 60e3 / v0, 0.05 / v0)
    road = TabulatedRoad(tuple(t), tuple(np.zeros_like(t)), "60 km", v0)
    assert default_step_s(road, coupled) == 5e-4 and 60e3 / v0 / 5e-4 <= MAX_STEPS
    check_run_grid(road, float(t[-1]), 5e-4, model=coupled, comfort=True)


def test_grid_indices_drop_the_duplicate_end_sample_and_off_grid_samples():
    h, steps = 1e-3, 10
    t = np.concatenate([np.arange(steps + 1) * h, [steps * h + 4e-10]])             # Exudyn's end sample again
    indices, off = grid_indices(t, h, steps)
    np.testing.assert_array_equal(indices, np.arange(steps + 1)) and off == 0
    t = np.sort(np.concatenate([np.arange(steps + 1) * h, [3.5 * h]]))              # a halved step
    indices, off = grid_indices(t, h, steps)
    assert len(indices) == steps + 1 and off == 1 and np.allclose(np.diff(t[indices]), h)
    assert len(grid_indices(np.arange(steps + 1) * h, h, steps, 5)[0]) == 3
    with pytest.raises(RuntimeError, match="no sample at t = 0.004 s"):
        grid_indices(np.delete(np.arange(steps + 1) * h, 4), h, steps)


def test_a_run_longer_than_300_s_keeps_a_uniform_grid():
    """The write period of (1 - 1e-9) steps let Exudyn's end sample through as a duplicate from
    about 300 s on; HIC (eq. (9)) then refused the grid."""
    result = run_transient(quarter_car_model(), Stationary(), 310.0, 1e-3)
    assert result.t.size == 310001 and np.allclose(np.diff(result.t), 1e-3, rtol=1e-9, atol=0)
    assert result.t[-1] == pytest.approx(310.0)
    assert head_injury_criterion(result.t, result.of_mass("a", "body"))[0] >= 0.0


def test_divergence_is_reported_as_such(coupled):
    t = np.arange(10) * 1e-3
    x = np.zeros((10, 7))
    x[6, 2] = np.nan
    with pytest.raises(RuntimeError, match=r"solver diverged at t = 0.006 s .*step_s = 0.001"):
        check_finite_states(coupled, Stationary(), t, x, x * 0, x * 0, 1e-3)
    x[6, 2] = 5e3                                          # absurd: 5 km
    with pytest.raises(RuntimeError, match="diverged at t = 0.006 s"):
        check_finite_states(coupled, Stationary(), t, x, np.zeros_like(x), np.zeros_like(x), 1e-3)


def test_the_summary_warns_of_flight_and_of_an_overloaded_car(coupled):
    """A 1 m bump throws the car: the tyre is off the road most of the run and the body rises by
    metres; under g = 1e4 the car rests on its compression stopper. The paper's harshest case
    (14 cm at 10 Hz) warns of nothing."""
    assert transient_summary(run_transient(coupled, IsolatedIrregularity(0.14, 10.0), 3.0))["warnings"] == []
    thrown = run_transient(coupled, IsolatedIrregularity(1.0, 10.0), 3.0)
    warnings = transient_summary(thrown)["warnings"]
    x = thrown.of_mass("x", "body")
    rise = x.max() - x[0]
    assert rise > 1.0 and any(f"the body rises {rise:.3g} m" in w for w in warnings)
    assert any(w.startswith("the tyre is off the road") for w in warnings)
    assert any("off the seat" in w for w in warnings)
    assert any("compression stopper is driven" in w for w in warnings)
    heavy = run_transient(coupled_model(PAPER_DEFAULTS.replace(g=1e4)), IsolatedIrregularity(0.1, 10.0), 1.0)
    assert any("at static equilibrium the suspension deflects" in w for w in transient_summary(heavy)["warnings"])


def test_half_car_warnings_name_the_axle_and_the_passenger():
    result = run_transient(build_model("half-car"), IsolatedIrregularity.from_speed(1.0, 20 / 3.6, 1.0), 3.0)
    warnings = transient_summary(result)["warnings"]
    assert any(w.startswith("the front tyre is off the road") for w in warnings)
    assert any(w.startswith("the rear tyre is off the road") for w in warnings)
    assert any(w.startswith("passenger 'driver' is off the seat") for w in warnings)


@pytest.mark.slow
def test_a_10_km_profile_at_60_kmh_runs_with_default_options(tmp_path, ridebio_cli):
    """10 km of a class B road (eq. (12), 0.05 m spacing) at 60 km/h: 600 s, 1.2 million steps at the
    default 0.5 ms, through ``ridebio profile`` with no option but the speed (it was refused by the
    step limit before long drives were read piece by piece). The histories are kept every 3 ms
    (200,000 samples at most); the comfort values are checked against the run's own kept
    histories (the Wk RMS of the seat lies between 0.3 and 1.1 of its unweighted RMS: |Wk| <= 1.05)."""
    import json

    import xarray as xr

    from exudyn_models.roads.random import density_per_rad, synthesise_profile

    z, e, _ = synthesise_profile(density_per_rad(16e-6), 1.0, 10e3, 5.0, 0.05, seed=7)
    path = tmp_path / "road_10km.csv"
    np.savetxt(path, np.column_stack([z, e]), delimiter=",", header="distance_m,elevation_m")
    p = ridebio_cli("profile", path, "--speed-kmh", 60, "--out", tmp_path / "out", "--json", timeout=900)
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout)
    steps = round(float(z[-1]) / (60 / 3.6) / 5e-4)           # the profile's length at 0.5 ms: 1,199,994
    assert summary["settings"]["steps"] == steps and summary["settings"]["pieces"] == 12
    assert summary["histories"]["output_step_s"] == pytest.approx(3e-3) and summary["warnings"] == []
    assert summary["hic15"] >= 0
    with xr.open_dataset(tmp_path / "out" / "histories.nc") as ds:
        seat = ds["a"].sel(mass="seat").values
        t = ds["time"].values
    assert t[-1] > 599.0 and np.allclose(np.diff(t), 3e-3, rtol=1e-9, atol=0)
    rms = np.sqrt(np.mean(seat[t >= 2.0] ** 2))
    assert 0.3 * rms < summary["iso2631"]["seat_weighted_rms_m_s2"] < 1.1 * rms


def test_a_failed_solver_names_the_time_and_the_step(monkeypatch):
    """Exudyn prints DYNAMIC SOLVER FAILED and raises SolverError: the error says so, with the step."""
    import exudyn as exu

    def fail(*args, **kwargs):
        raise exu.exudynCPP.SolverError("SolveDynamic terminated")

    monkeypatch.setattr(exu.MainSolverImplicitSecondOrder, "SolveSystem", fail)
    with pytest.raises(SolverFailed, match=r"solver failed \(DYNAMIC SOLVER FAILED\) at t = .* for quarter-car "
                                           r"\(nonlinear\) with .* \(highest natural frequency 9.531 Hz\) at "
                                           r"step_s = 0.001: Newton did not converge even with reduced steps"):
        run_transient(quarter_car_model(), IsolatedIrregularity(0.05, 2.0), 1.0, 1e-3)
