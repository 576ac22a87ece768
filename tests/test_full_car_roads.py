"""Harmonic and random roads on two tracks under the full car.

References, each independent of the code under test:
- symmetry: a symmetric full car (two half cars side by side) on antiphase tracks rolls and
  neither heaves nor pitches; on in-phase tracks it moves as the half car;
- the one-input form of eq. (11), written out here from the matrices of the linearization and
  eq. (10) typed in again;
- a time-domain simulation of the linear model (scipy.signal.lsim, no receptance) under the two
  correlated tracks of eq. (12), and a Monte Carlo over the random phases of eq. (12);
- (slow) a long nonlinear run of the full car on class A against eq. (11) on two tracks.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from exudyn_models.analyses.frequency_response import (
    contact_receptance,
    contact_spectral_matrix,
    linear_harmonic_response,
    model_track_width_m,
    receptance,
    response_psd,
    road_contacts,
)
from exudyn_models.analyses.harmonic import (
    PERIOD_TOLERANCE,
    steady_state,
    sweep_frequencies,
    sweep_record,
    track_attributes,
)
from exudyn_models.analyses.harmonic_results import Sweep
from exudyn_models.analyses.random_ensemble import (
    check_random_road,
    check_road_tracks,
    road_track_width_m,
    sample_road,
    sample_road_input,
)
from exudyn_models.model.compositions import coupled_model, full_car_model, half_car_model
from exudyn_models.model.linearization import tangent_matrices
from exudyn_models.model.parameters import HALF_CAR_DEFAULTS, PAPER_DEFAULTS, FullCarParameters, ParameterError
from exudyn_models.roads.harmonic import harmonic_road
from exudyn_models.roads.inputs import HarmonicRoad, TabulatedRoad, TwoTrackRoad
from exudyn_models.roads.random import cross_spectral_ratio, ramp_in, synthesise_profile, synthesise_two_tracks

SPEED = 15.0
"""Vehicle speed v0 [m/s] of the harmonic tests."""
HALF_TRACK_M = 0.75


@pytest.fixture(scope="module")
def symmetric():
    """(half car, the full car of two of them side by side, 1.5 m track, seats at +-0.4 m)."""
    car = FullCarParameters.from_half_car(HALF_CAR_DEFAULTS, 2 * HALF_TRACK_M, 0.4)
    return half_car_model(), full_car_model(PAPER_DEFAULTS, car)


def _sides(full, half_name):
    """The full car's coordinates that a half-car coordinate becomes (its left and right copies)."""
    names = full.mass_names
    if half_name in names:
        return [half_name]
    if half_name.endswith("_wheel"):
        axle = half_name.removesuffix("_wheel")
        return [f"{axle}_left_wheel", f"{axle}_right_wheel"]
    return [f"left_{half_name}", f"right_{half_name}"]


# --- harmonic road on two tracks -------------------------------------------------------------

def test_harmonic_road_is_one_track_unless_a_phase_is_given(coupled, symmetric):
    half, full = symmetric
    plain = HarmonicRoad(0.01, 3.0, speed_m_s=SPEED)
    for model in (coupled, half, full):
        assert harmonic_road(model, 0.01, 3.0, SPEED) == plain
        assert harmonic_road(model, 0.01, 3.0, SPEED, 0.0) == plain
    road = harmonic_road(full, 0.01, 3.0, SPEED, math.pi)
    assert isinstance(road, TwoTrackRoad)
    assert road.left == plain and road.right == HarmonicRoad(0.01, 3.0, math.pi, SPEED)
    for model in (coupled, half):
        with pytest.raises(ParameterError, match="left_right_phase_rad = 3.14.* one track"):
            harmonic_road(model, 0.01, 3.0, SPEED, math.pi)
        with pytest.raises(ParameterError, match="left_right_phase_rad = 3.14"):
            receptance(model, [1.0], speed_m_s=SPEED, left_right_phase_rad=math.pi)
    with pytest.raises(ParameterError, match="left_right_phase_rad = nan"):
        harmonic_road(full, 0.01, 3.0, SPEED, float("nan"))
    assert track_attributes(coupled, None) == {} and track_attributes(half, None) == {}
    assert track_attributes(full, None) == {"left_right_phase_rad": 0.0}


def test_linear_antiphase_rolls_without_heave_or_pitch(symmetric):
    """Antiphase tracks under a symmetric car: the roll receptance is of order 1 rad/m, the
    heave and pitch ones vanish to round-off, and the left and right halves move opposite."""
    _, full = symmetric
    f = np.linspace(0.5, 20.0, 40)
    X = receptance(full, f, speed_m_s=SPEED, left_right_phase_rad=math.pi)
    n = full.mass_names
    roll = np.abs(X[:, n.index("body_roll")])
    assert roll.max() > 0.5
    assert np.abs(X[:, n.index("body")]).max() < 1e-8 and np.abs(X[:, n.index("body_pitch")]).max() < 1e-8
    for part in ("driver_pelvis", "rear_head"):
        left, right = X[:, n.index(f"left_{part}")], X[:, n.index(f"right_{part}")]
        assert np.abs(left + right).max() < 1e-8 * np.abs(left).max()


def test_linear_in_phase_full_car_equals_half_car(symmetric):
    """Phase None and 2 pi (two tracks, the same sine): each coordinate as the half car's to
    1e-8 (the static equilibria differ at Newton's tolerance)."""
    half, full = symmetric
    f = np.linspace(0.5, 20.0, 40)
    Xh = receptance(half, f, speed_m_s=SPEED)
    for phase in (None, 2 * math.pi):
        X = receptance(full, f, speed_m_s=SPEED, left_right_phase_rad=phase)
        for i, name in enumerate(half.mass_names):
            for twin in _sides(full, name):
                assert np.abs(X[:, full.mass_index(twin)] - Xh[:, i]).max() < 1e-8 * np.abs(Xh[:, i]).max(), twin


def test_nonlinear_antiphase_matches_linear_roll(symmetric):
    """The nonlinear steady state on 1 mm antiphase tracks (Exudyn, exact rotation): roll and
    seat responses within 0.5 % of the linear frequency response; heave and pitch are second
    order in the roll angle, below 1e-3 of the roll's acceleration at the wheels."""
    _, full = symmetric
    for f in (1.5, 4.0):
        ss = steady_state(full, harmonic_road(full, 0.001, f, SPEED, math.pi))
        lin = linear_harmonic_response(full, 0.001, [f], speed_m_s=SPEED,
                                       left_right_phase_rad=math.pi)["rms_acceleration_m_s2"]
        assert ss.classification == "periodic" and ss.left_right_phase_rad == math.pi
        assert not any(ss.contact_loss.values())
        for name in ("body_roll", "left_driver_pelvis", "right_rear_head", "front_left_wheel"):
            assert ss.rms_acceleration[name] == pytest.approx(float(lin[name][0]), rel=5e-3), name
        wheel_roll = HALF_TRACK_M * ss.rms_acceleration["body_roll"]
        assert ss.rms_acceleration["body"] < 1e-3 * wheel_roll
        assert HALF_TRACK_M * ss.rms_acceleration["body_pitch"] < 1e-3 * wheel_roll


def test_nonlinear_in_phase_two_tracks_equal_one_track_and_half_car(symmetric):
    """Two identical tracks (phase 2 pi: a TwoTrackRoad) under the symmetric car at 2 mm, 4 Hz:
    the steady state of the one-track road and the half car's, each RMS acceleration within the
    settling test's own mismatch (the stroboscopic samples' convergence_mismatch, below
    PERIOD_TOLERANCE): the roads are the same numbers by different code paths, whose roundoff can
    end the settling at another period (on one machine the one-track road settled after 28
    periods, the others after 26, and the RMS differed by 1.5e-6; elsewhere all three were within
    1e-8). (Before both bodies' Exudyn frames sat at their static attitude, the half car's
    unpitched frame put them 4.6e-4 apart on the pitch: cos(theta_0) of the exact lever.)"""
    half, full = symmetric
    ref = steady_state(half, harmonic_road(half, 0.002, 4.0, SPEED))
    one = steady_state(full, harmonic_road(full, 0.002, 4.0, SPEED))
    two = steady_state(full, harmonic_road(full, 0.002, 4.0, SPEED, 2 * math.pi))
    assert two.period == one.period == ref.period == 1
    assert max(s.convergence_mismatch for s in (ref, one, two)) < PERIOD_TOLERANCE
    settled = max(one.convergence_mismatch, two.convergence_mismatch)
    for name, value in one.rms_acceleration.items():
        assert two.rms_acceleration[name] == pytest.approx(value, rel=settled, abs=1e-12), name
    settled = max(ref.convergence_mismatch, two.convergence_mismatch)
    for name, value in ref.rms_acceleration.items():
        for twin in _sides(full, name):
            assert two.rms_acceleration[twin] == pytest.approx(value, rel=settled, abs=1e-9), twin


def test_full_car_sweep_record_carries_phase_and_passengers(symmetric):
    _, full = symmetric
    record = sweep_record(full, 0.001, sweep_frequencies(3.0, 3.0, 0.1, "up"), "up", speed_kmh=3.6 * SPEED,
                          left_right_phase_rad=math.pi)
    ds = record["dataset"]
    assert ds.attrs["left_right_phase_rad"] == math.pi
    assert ds.attrs["strobe_coordinate"] == "left_driver_pelvis"
    assert ds["rms_acceleration_body_roll"].attrs["units"] == "rad/s^2"
    assert ds["rms_acceleration_body"].attrs["units"] == "m/s^2"
    sweep = Sweep.from_stored(ds)
    assert sweep.attributes["left_right_phase_rad"] == math.pi
    passengers = [full.passenger_coordinate(p, part) for p in full.passenger_names()
                  for part in ("pelvis", "torso", "viscera", "head")]
    assert sorted(sweep.passenger_masses) == sorted(passengers)
    assert len(sweep.contacts) == 4 + len(full.passenger_names())
    assert "rad/s^2 for a body angle" in sweep.to_dataset()["rms_acceleration"].attrs["units"]


# --- eq. (11) ---------------------------------------------------------------------------------

def _eq10(omega_rad_m, g_ref):
    """Eq. (10) per rad/m, typed in again: slopes 2 below 1 rad/m, 1.5 above."""
    return g_ref * np.where(omega_rad_m <= 1.0, omega_rad_m ** -2.0, omega_rad_m ** -1.5)


def _one_input_psd(model, f, g_ref, v0):
    """Eq. (11) with one road input reaching each contact its distance behind the front one / v0:
    (2 pi f)^4 abs(H)^2 2 pi G(2 pi f / v0) / v0, H from the linearization's matrices."""
    s = tangent_matrices(model)
    x = np.array([e.lower_x_m if e.lower == "base" else np.nan for e in model.elements])
    delay = np.where(np.isnan(x), 0.0, (np.nanmax(x) - x) / v0)
    out = []
    for fk in f:
        w = 2 * np.pi * fk
        H = np.linalg.solve(s.K - w**2 * s.M + 1j * w * s.C,
                            (s.base_stiffness_by_element + 1j * w * s.base_damping_by_element) @ np.exp(-1j * w * delay))
        out.append(w**4 * np.abs(H) ** 2 * 2 * np.pi * _eq10(w / v0, g_ref) / v0)
    return np.array(out)


@pytest.mark.parametrize("model", [coupled_model(), half_car_model()], ids=["quarter-car", "half-car"])
def test_eq11_one_track_is_the_one_input_formula(model):
    f = np.linspace(0.3, 30.0, 60)
    psd = response_psd(model, f, 2e-6, 20.0)
    ref = _one_input_psd(model, f, 2e-6, 20.0)
    for i, name in enumerate(model.mass_names):
        assert np.abs(psd[name] - ref[:, i]).max() <= 1e-12 * ref[:, i].max(), name
    assert road_track_width_m(model, {}) is None and model_track_width_m(model) is None


def test_contact_spectral_matrix_and_receptance_compose_to_response_psd(full_car):
    """H S_gg H^* from the two functions (diagonal) equals response_psd; S_gg is Hermitian, its
    diagonal the track density, its left-right entries rho times it with the delay factor."""
    model = full_car
    f = np.linspace(0.5, 20.0, 30)
    v0 = 20.0
    H, S = contact_receptance(model, f), contact_spectral_matrix(model, f, 1e-6, v0)
    assert H.shape == (30, model.dofs, 4) and S.shape == (30, 4, 4)
    w = 2 * np.pi * f
    direct = np.einsum("fjc,fcd,fjd->fj", H, S, np.conj(H)).real * w[:, None] ** 4
    psd = response_psd(model, f, 1e-6, v0)
    for i, name in enumerate(model.mass_names):
        assert np.abs(direct[:, i] - psd[name]).max() <= 1e-10 * psd[name].max(), name
    density = 2 * np.pi * _eq10(w / v0, 1e-6) / v0
    assert np.allclose(S, np.conj(np.swapaxes(S, 1, 2)), rtol=0, atol=1e-15 * density.max())
    assert np.allclose(np.diagonal(S, axis1=1, axis2=2).real, density[:, None], rtol=1e-13, atol=0)
    contacts = road_contacts(model)
    fl, fr, rl = (contacts.index(model.element_of("tyre", c)) for c in ("front_left", "front_right", "rear_left"))
    rho = cross_spectral_ratio(w / v0, 1.45, "isotropic")
    assert np.allclose(S[:, fl, fr], rho * density, rtol=1e-12, atol=0)
    delay = 2.87 / v0
    assert np.allclose(S[:, rl, fr], rho * density * np.exp(-1j * w * delay), rtol=1e-12, atol=1e-30)


@pytest.fixture(scope="module")
def two_track_run():
    """A full car under two correlated eq. (12) tracks (class-A level, 10 s period), simulated in
    the time domain as a linear system (scipy.signal.lsim, 3 periods, the last one kept)."""
    model = full_car_model()
    dt, length, v0 = 1e-3, 205.0, 2.87 / 0.14          # wheelbase delay 0.14 s = 140 steps, period 10 s
    t, left, right, phases = synthesise_two_tracks(1e-6, v0, length, 15.0, dt, 1.45, seed=3)
    period = len(t)
    omega = 2 * np.pi * np.fft.rfftfreq(period, dt)

    def rate(x):                                      # exact derivative of a band-limited periodic signal
        return np.fft.irfft(1j * omega * np.fft.rfft(x), period)

    tracks = {"left": left, "right": right}
    s = tangent_matrices(model)
    contacts = road_contacts(model)
    front = max(e.lower_x_m for e in contacts)
    shifts = [int(round((front - e.lower_x_m) / v0 / dt)) for e in contacts]
    assert shifts == [0, 0, 140, 140]
    road = [np.roll(tracks[e.track], k) for e, k in zip(contacts, shifts)]       # x(t - delay), periodic
    u = np.tile(np.column_stack(road + [rate(x) for x in road]), (3, 1))
    columns = [model.elements.index(e) for e in contacts]
    n = model.dofs
    Minv = np.linalg.inv(s.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ s.K, -Minv @ s.C]])
    B = np.vstack([np.zeros((n, 8)), Minv @ np.hstack([s.base_stiffness_by_element[:, columns],
                                                         s.base_damping_by_element[:, columns]])])
    system = signal.StateSpace(A, B, np.hstack([np.eye(n), np.zeros((n, n))]), np.zeros((n, 8)))
    _, y, _ = signal.lsim(system, u, np.arange(3 * period) * dt)
    return model, v0, length, phases, y[-period:]


def test_receptance_per_contact_reproduces_time_domain_response(two_track_run):
    """Per harmonic n of the last period: the lsim response's Fourier coefficient equals
    sum_e H_e(omega_n) e^{-i omega_n Delta_e} A_track(e),n with the tracks' eq. (12) amplitudes
    (A_L = s_n e^{i(phi1 - pi/2)}, A_R = s_n (rho e^{i(phi1 - pi/2)} + sqrt(1 - rho^2) e^{i(phi2 - pi/2)})),
    to 2e-4 of each coordinate's largest coefficient (measured 1.9e-5: lsim's first-order hold at 1 ms)."""
    model, v0, length, phases, y = two_track_run
    omega0 = 2 * np.pi * v0 / length
    harmonics = np.arange(1, phases.shape[1] + 1)
    f = harmonics * omega0 / (2 * np.pi)
    coefficients = (2 / len(y)) * np.fft.rfft(y, axis=0)[harmonics]                       # (harmonic, coordinate)
    amplitude = np.sqrt(2 * _eq10(harmonics * omega0 / v0, 1e-6) * omega0 / v0)
    rho = cross_spectral_ratio(harmonics * omega0 / v0, 1.45)
    a_left = amplitude * np.exp(1j * (phases[0] - np.pi / 2))
    a_right = amplitude * (rho * np.exp(1j * (phases[0] - np.pi / 2))
                           + np.sqrt(1 - rho**2) * np.exp(1j * (phases[1] - np.pi / 2)))
    contacts = road_contacts(model)
    delay = np.array([(1.4 - e.lower_x_m) / v0 for e in contacts])
    inputs = np.column_stack([a_left if e.track == "left" else a_right for e in contacts])
    inputs = inputs * np.exp(-1j * 2 * np.pi * f[:, None] * delay[None, :])
    predicted = np.einsum("fjc,fc->fj", contact_receptance(model, f), inputs)
    for j, name in enumerate(model.mass_names):
        scale = np.abs(coefficients[:, j]).max()
        assert np.abs(predicted[:, j] - coefficients[:, j]).max() < 2e-4 * scale, name


def test_eq11_two_tracks_against_random_phase_ensemble(full_car):
    """Eq. (11) on two tracks against the mean power of the exact linear response (receptance
    per contact) to 4000 random-phase samples of the two correlated eq. (12) tracks, harmonic by
    harmonic: |X_n|^2 / 2 per frequency step, times omega^4. Within 6 % (Monte Carlo scatter of
    about 1.5 %); one track (rho = 1) or independent ones (rho = 0) are further off for the roll."""
    model = full_car
    v0, length = 20.0, 100.0
    omega0 = 2 * np.pi * v0 / length
    harmonics = np.arange(1, 101)                       # to 20 Hz
    f = harmonics * omega0 / (2 * np.pi)
    w = 2 * np.pi * f
    rng = np.random.default_rng(11)
    phi1, phi2 = rng.uniform(0, 2 * np.pi, (2, 4000, len(f)))
    amplitude = np.sqrt(2 * _eq10(w / v0, 1e-6) * omega0 / v0)
    rho = cross_spectral_ratio(w / v0, model_track_width_m(model))
    a_left = amplitude * np.exp(1j * phi1)
    a_right = amplitude * (rho * np.exp(1j * phi1) + np.sqrt(1 - rho**2) * np.exp(1j * phi2))
    contacts = road_contacts(model)
    delay = np.array([(1.4 - e.lower_x_m) / v0 for e in contacts])
    H = contact_receptance(model, f) * np.exp(-1j * w[:, None, None] * delay[None, None, :])
    left = np.array([e.track == "left" for e in contacts])
    X = np.einsum("fj,sf->sfj", H[:, :, left].sum(axis=2), a_left) + \
        np.einsum("fj,sf->sfj", H[:, :, ~left].sum(axis=2), a_right)
    estimate = w[:, None] ** 4 * np.mean(np.abs(X) ** 2, axis=0) / 2 / (omega0 / (2 * np.pi))
    psd = response_psd(model, f, 1e-6, v0)
    for j, name in enumerate(model.mass_names):
        assert np.abs(estimate[:, j] / psd[name] - 1).max() < 0.06, name
    roll = model.mass_index("body_roll")
    for other in (lambda o, b: np.ones_like(o), lambda o, b: np.zeros_like(o)):
        wrong = response_psd(model, f, 1e-6, v0, coherence=other)["body_roll"]
        assert np.abs(estimate[:, roll] / wrong - 1).max() > 0.15


# --- random roads on two tracks -----------------------------------------------------------------

ROAD = {"road_class": "A", "speed_kmh": 72.0, "length_m": 430.0, "f_max_hz": 30.0}


def test_one_track_sample_unchanged_and_two_track_keys_refused(coupled, half_car):
    t, x, table = sample_road(ROAD, 42)
    t0, x0, phases = synthesise_profile(4e-6 / (2 * np.pi), 20.0, 430.0, 30.0, 1e-3, seed=42)
    assert np.array_equal(t, t0) and np.array_equal(x, ramp_in(t0, x0)) and np.array_equal(table[:, 3], phases)
    base, same = sample_road_input(half_car, ROAD, 42)
    assert isinstance(base, TabulatedRoad) and np.array_equal(base.x_m, x) and np.array_equal(same, table)
    for model in (coupled, half_car):
        for extra in ({"coherence": "isotropic"}, {"track_width_m": 1.5}):
            check_random_road({**ROAD, **extra})
            with pytest.raises(ParameterError, match=f"road.{next(iter(extra))} = .* two road tracks"):
                check_road_tracks(model, {**ROAD, **extra})
    with pytest.raises(ParameterError, match="road.coherence = 'cosine' is out of range"):
        check_random_road({**ROAD, "coherence": "cosine"})
    with pytest.raises(ParameterError, match="road.track_width_m"):
        check_random_road({**ROAD, "track_width_m": -1.0})


def test_full_car_sample_is_two_correlated_tabulated_tracks(full_car):
    model = full_car
    assert road_track_width_m(model, ROAD) == pytest.approx(1.45)
    assert road_track_width_m(model, {**ROAD, "track_width_m": 2.0}) == 2.0
    base, table = sample_road_input(model, ROAD, 42)
    assert isinstance(base, TwoTrackRoad)
    assert isinstance(base.left, TabulatedRoad) and isinstance(base.right, TabulatedRoad)
    t, x, _ = sample_road(ROAD, 42)
    assert np.array_equal(base.left.x_m, x)                  # the left track is the one-track sample
    t2, left, right, phases = synthesise_two_tracks(4e-6 / (2 * np.pi), 20.0, 430.0, 30.0, 1e-3, 1.45, seed=42)
    assert np.array_equal(base.right.x_m, ramp_in(t2, right))
    assert table.shape[1] == 6 and np.array_equal(table[:, 3:5].T, phases)
    assert np.array_equal(table[:, 5], cross_spectral_ratio(table[:, 1] / 20.0, 1.45))
    _, power_law = sample_road_input(model, {**ROAD, "coherence": "power-law"}, 42)
    assert not np.array_equal(power_law[:, 5], table[:, 5])


@pytest.mark.slow
def test_eq11_two_tracks_against_long_nonlinear_run_class_a(full_car, tmp_path):
    """The nonlinear full car (Exudyn) on 8 samples x 120 s of class A at 72 km/h, two tracks of
    isotropic coherence: the ensemble's mean Welch PSD over eq. (11) on two tracks, per seat and
    pelvis, median over 1..20 Hz within 10 % of 1, and the body roll's too."""
    from exudyn_models.analyses.random_ensemble import ensemble_summary
    from exudyn_models.studies.analysis_types.random_road import ensemble_cases
    from exudyn_models.studies.cases import run_case
    from exudyn_models.studies.engine import run_study

    road = {**ROAD, "length_m": 2400.0}
    cases = ensemble_cases("full-car", road, 8, 5)
    summary = run_study(cases, tmp_path, run_case, progress=False)
    assert not summary.failed
    ensemble = ensemble_summary(cases, tmp_path, full_car, road)
    band = (ensemble.frequency_hz >= 1.0) & (ensemble.frequency_hz <= 20.0)
    model = full_car
    names = [model.passenger_coordinate(p, part) for p in model.passenger_names() for part in ("seat", "pelvis")]
    ratios = {}
    for name in names + ["body_roll", "body"]:
        i = ensemble.mass.index(name)
        ratios[name] = float(np.median(ensemble.psd_mean[i, band] / ensemble.psd_linear[i, band]))
    print("median PSD ratio nonlinear / eq. (11), 1..20 Hz:", ratios)
    for name, ratio in ratios.items():
        assert abs(ratio - 1) < 0.10, (name, ratio)
    ds = ensemble.to_dataset()
    assert set(names) <= set(ds.mass.values) and np.isfinite(ds.linear_rms_acceleration.values).all()
