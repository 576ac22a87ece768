"""Harmonic steady state against the linear frequency response, weak nonlinearity, and the jump
that cuts a slow transient short."""
import numpy as np
import pytest

from exudyn_models.analyses.frequency_response import linear_harmonic_response
from exudyn_models.analyses.harmonic import frequency_sweep, steady_state
from exudyn_models.analyses.shooting import orbit_response, shoot
from exudyn_models.model.compositions import biodynamic_model, coupled_model
from exudyn_models.model.linearization import linearized
from exudyn_models.roads.inputs import HarmonicRoad


@pytest.mark.parametrize("builder, f", [(coupled_model, 3.0), (coupled_model, 9.0), (biodynamic_model, 4.5)])
def test_linearized_steady_state_against_its_frequency_response(builder, f):
    model = builder()
    lin = linearized(model)
    theory = linear_harmonic_response(model, 0.01, [f])
    errors = []
    for step in (1e-3, 2.5e-4):
        steady = steady_state(lin, HarmonicRoad(0.01, f), max_step_s=step)
        assert steady.classification == "periodic" and steady.period == 1
        errors.append(max(abs(steady.rms_acceleration[n] / theory["rms_acceleration_m_s2"][n][0] - 1)
                          for n in ("seat", "pelvis", "head")))
    # the RMS converges to the closed form at second order: measured 1.8e-3 at 1 ms (9 Hz,
    # beside the wheel resonance), 1.2e-4 at 0.25 ms; 1.4e-4 and 8e-6 at 4.5 Hz
    assert errors[0] < 2.5e-3 and errors[1] < max(1e-5, errors[0] / 8)


def test_weakly_excited_nonlinear_model_follows_the_linear_one(coupled):
    model = coupled
    points = frequency_sweep(model, 0.0005, [2.0, 4.0, 8.0])
    theory = linear_harmonic_response(model, 0.0005, [2.0, 4.0, 8.0])
    for i, p in enumerate(points):
        assert p["classification"] == "periodic" and p["period"] == 1
        assert not any(p["contact_loss"].values()) and set(p["contact_loss"]) == {"tyre_liftoff", "seat_separation"}
        assert p["rms_acceleration_m_s2"]["pelvis"] == pytest.approx(theory["rms_acceleration_m_s2"]["pelvis"][i], rel=0.02)


def test_sweep_dataset_holds_every_point(tmp_path):
    from exudyn_models.studies.cases import run_case

    spec = {"analysis": "harmonic-sweep", "model": {"name": "coupled"}, "parameters": {},
            "sweep": {"amplitude_m": 0.001, "fmin_hz": 3.0, "fmax_hz": 3.2, "df_hz": 0.1, "direction": "down"},
            "run": {"user_functions": "symbolic"}}
    out = run_case(spec)
    ds = out["dataset"]
    assert list(ds.frequency.values) == [3.2, 3.1, 3.0] and ds.strobe_x4.shape[0] == 3
    assert out["scalars"]["periodic_points"] == 3 and ds.attrs["damper"] == "constant"
    ds.to_netcdf(tmp_path / "s.nc", engine="scipy")


def test_a_step_equal_to_the_range_gives_both_ends():
    """4.1 - 4.0 is 0.0999... in floating point: df = 0.1 must not be refused as wider than the range."""
    from exudyn_models.analyses.harmonic import sweep_frequencies

    assert list(sweep_frequencies(4.0, 4.1, 0.1, "up")) == [4.0, 4.1]
    with pytest.raises(ValueError, match="df_hz = 0.2 is out of range"):
        sweep_frequencies(4.0, 4.1, 0.2, "up")


def test_a_slow_transient_is_cut_short_by_the_jump_to_its_extrapolated_limit(coupled):
    """12 Hz from the 11.75 Hz steady state (10 mm): the body mode's multiplier is 0.96 per
    period, and the integration alone took 267 periods to settle to the tolerance; the jump to
    the samples' extrapolated limit (then some ten periods for the restart's own disturbance to
    settle) takes 46, and lands on the orbit that shooting finds, its RMS accelerations too."""
    model = coupled
    start = steady_state(model, HarmonicRoad(0.01, 11.75))
    steady = steady_state(model, HarmonicRoad(0.01, 12.0), (start.position, start.velocity))
    assert steady.classification == "periodic" and steady.period == 1 and steady.periods_integrated < 60
    orbit = shoot(model, 0.01, 12.0, steady.state)
    assert np.max(np.abs(steady.state - orbit.state)) < 1e-5
    response = orbit_response(model, 0.01, 12.0, orbit.state)["rms_acceleration_m_s2"]
    for mass, rms in steady.rms_acceleration.items():       # measured 2.7e-5
        assert rms == pytest.approx(response[mass], rel=1e-4)


def test_integrated_settling_reaches_the_same_orbit_the_long_way(coupled):
    """The paper's settling (integration until the samples repeat) from the same start: the orbit
    shooting finds, after the body mode's slow decay (0.96 per period: some 270 periods where the
    jump takes under 60), and the same RMS accelerations as the jump's."""
    model = coupled
    start = steady_state(model, HarmonicRoad(0.01, 11.75), settling="integrated")
    plain = steady_state(model, HarmonicRoad(0.01, 12.0), (start.position, start.velocity), settling="integrated")
    assert plain.classification == "periodic" and plain.period == 1 and plain.periods_integrated > 200
    orbit = shoot(model, 0.01, 12.0, plain.state)
    assert np.max(np.abs(plain.state - orbit.state)) < 1e-5          # measured 1.5e-6 (m, m/s)
    jumped = steady_state(model, HarmonicRoad(0.01, 12.0), (start.position, start.velocity))
    for mass, rms in plain.rms_acceleration.items():
        assert jumped.rms_acceleration[mass] == pytest.approx(rms, rel=1e-3)


def test_an_unknown_settling_is_refused_before_any_run(coupled):
    from exudyn_models.model.parameters import ParameterError
    from ridebio.designs.sweeps import sweep_cases

    with pytest.raises(ParameterError, match="settling = 'shooting' is unknown: allowed extrapolated, integrated"):
        steady_state(coupled, HarmonicRoad(0.01, 3.0), settling="shooting")
    with pytest.raises(ParameterError, match="settling = 'fast' is unknown"):
        sweep_cases([0.01], 3.0, 4.0, 0.5, settling="fast")


def test_a_rerun_at_half_the_step_is_reported_in_the_result(coupled, monkeypatch):
    """A Newton failure reruns the frequency at half the step; the result counts the rerun, the
    sweep's dataset keeps it per frequency and its scalars in all."""
    import exudyn_models.analyses.harmonic as harmonic
    from exudyn_models.solver.integration import SolverFailed

    run, steps = harmonic._steady_state, []

    def failing_once(model, road, state, user_functions, max_step_s, settling):
        steps.append(max_step_s)
        if len(steps) == 1:
            raise SolverFailed("Newton did not converge (as at a hard contact switch)")
        return run(model, road, state, user_functions, max_step_s, settling)

    monkeypatch.setattr(harmonic, "_steady_state", failing_once)
    model = coupled
    steady = steady_state(model, HarmonicRoad(0.001, 3.0))
    assert steady.step_retries == 1 and steps == [1e-3, 5e-4]
    steps.clear()
    record = harmonic.sweep_record(model, 0.001, [3.0, 3.1], "up")
    assert record["scalars"]["step_retries"] == 1 and list(record["dataset"].step_retries.values) == [1, 0]
