"""Random road spectra: eq. (10), the synthesis of eq. (12) (Parseval), and eq. (11)."""
import numpy as np
import pytest
from scipy.signal import welch

from exudyn_models.analyses.frequency_response import response_psd
from exudyn_models.model.compositions import quarter_car_model
from exudyn_models.roads.random import (
    harmonic_amplitudes,
    ramp_in,
    road_class_sg_ref,
    spectral_density,
    synthesise_profile,
)


def test_road_classes_and_eq10():
    assert road_class_sg_ref("A") == 4e-6 and road_class_sg_ref("c") == pytest.approx(64e-6)
    np.testing.assert_allclose(spectral_density([0.5, 1.0, 4.0], 16e-6), [16e-6 * 4, 16e-6, 16e-6 / 8])
    with pytest.raises(ValueError, match="road class"):
        road_class_sg_ref("Z")


def test_profile_variance_matches_the_spectrum_parseval():
    sg, v0, L, fmax = 16e-6, 120 / 3.6, 2000.0, 30.0
    n, s, w0 = harmonic_amplitudes(sg, L, v0, fmax)
    t, x, phases = synthesise_profile(sg, v0, L, fmax, dt_s=0.005, seed=3)
    # the time average of x^2 equals sum s_n^2 / 2 exactly (whole periods), for any phases
    assert np.mean(x**2) == pytest.approx(np.sum(s**2) / 2, rel=1e-10)
    # each harmonic carries S_g dOmega of variance (dOmega = 2 pi / L, Omega in rad/m): over
    # 0.1..10 rad/m the harmonics' variance equals the integral of S_g over their cells; a
    # cycles/radians slip would be off by 2 pi
    d = 2 * np.pi / L
    band = (n * d >= 0.1) & (n * d <= 10.0)
    omega = np.linspace((n[band][0] - 0.5) * d, (n[band][-1] + 0.5) * d, 400001)
    assert np.sum(s[band] ** 2) / 2 == pytest.approx(np.trapezoid(spectral_density(omega, sg), omega), rel=1e-3)
    # the sample reproduces from its phases, and matches the direct sum of eq. (12)
    k = slice(0, len(t), 997)
    direct = np.array([np.sum(s * np.sin(n * w0 * tt + phases)) for tt in t[k]])
    np.testing.assert_allclose(x[k], direct, atol=1e-12 * np.max(np.abs(x)) + 1e-15)


def test_estimated_psd_matches_the_target():
    sg, v0, L, fmax, dt = 16e-6, 20.0, 4000.0, 20.0, 0.01
    t, x, _ = synthesise_profile(sg, v0, L, fmax, dt, seed=1)
    f, p = welch(x, fs=1 / dt, nperseg=2048)
    band = (f > 0.5) & (f < 15)
    target = 2 * np.pi * spectral_density(2 * np.pi * f[band] / v0, sg) / v0
    ratio = p[band] / target
    # Welch averages about 2 x 195 segments: the sampling scatter of the ratio is about 7 %
    assert abs(np.median(ratio) - 1) < 0.05 and np.percentile(np.abs(np.log(ratio)), 90) < 0.4


def test_linear_response_psd_at_low_frequency_follows_the_road():
    # far below the body mode, the body follows the road: S_aa(body) -> (2 pi f)^4 S_xg
    model = quarter_car_model()
    f = np.array([0.05])
    v0, sg = 20.0, 16e-6
    s = response_psd(model, f, sg, v0)
    expected = (2 * np.pi * f) ** 4 * 2 * np.pi * spectral_density(2 * np.pi * f / v0, sg) / v0
    assert s["body"][0] == pytest.approx(expected[0], rel=1e-2)


def test_random_road_run_of_the_linear_model_matches_eq11():
    # a class-A road at 120 km/h under the linearized quarter car: the Welch PSD of the body
    # acceleration of one long Exudyn run against eq. (11)
    from exudyn_models.analyses.transient import run_transient
    from exudyn_models.model.linearization import linearized
    from exudyn_models.roads.inputs import TabulatedRoad

    model = quarter_car_model()
    sg, v0 = 4e-6, 120 / 3.6
    t, x, _ = synthesise_profile(sg, v0, 200 * v0, 25.0, 1e-3, seed=7)
    res = run_transient(linearized(model), TabulatedRoad(tuple(t), tuple(x), "class A"), float(t[-1]), 1e-3)
    f, p = welch(res.of_mass("a", "body")[5000:], fs=1000.0, nperseg=8192)
    band = (f > 0.5) & (f < 15)
    theory = response_psd(model, f[band], sg, v0)["body"]
    ratio = p[band] / theory
    # about 2 x 23 Welch segments give a scatter of about 20 % per bin; the median ratio over the
    # band was measured at 1.005
    assert abs(np.median(ratio) - 1) < 0.05


def test_nonlinear_coupled_model_on_a_class_a_road_follows_linear_theory(coupled):
    # the paper's Fig. 14 statement: for class A at 120 km/h the nonlinear model and eq. (11)
    # coincide (pelvis PSD median ratio measured at 1.0003 for this 200-s sample)
    from exudyn_models.analyses.transient import run_transient
    from exudyn_models.roads.inputs import TabulatedRoad

    model = coupled
    sg, v0 = 4e-6, 120 / 3.6
    t, x, _ = synthesise_profile(sg, v0, 200 * v0, 25.0, 1e-3, seed=7)
    res = run_transient(model, TabulatedRoad(tuple(t), tuple(ramp_in(t, x)), "class A"), float(t[-1]), 1e-3)
    assert not res.contact_loss[1] and not res.contact_loss[4]      # class A: no lift-off, no separation
    f, p = welch(res.of_mass("a", "pelvis")[5000:], fs=1000.0, nperseg=8192)
    band = (f > 0.5) & (f < 15)
    assert abs(np.median(p[band] / response_psd(model, f[band], sg, v0)["pelvis"]) - 1) < 0.05


def test_ensemble_is_deterministic_and_flags_outliers(tmp_path):
    from exudyn_models.analyses.random_ensemble import large_amplitude_samples, sample_seeds
    from exudyn_models.studies.analysis_types.random_road import ensemble_cases
    from exudyn_models.studies.cases import run_case
    from exudyn_models.studies.engine import run_study

    assert sample_seeds(5, 3) == sample_seeds(5, 4)[:3]           # a sample's seed depends on its index only
    road = {"road_class": "A", "speed_kmh": 120.0, "length_m": 800.0, "f_max_hz": 25.0}
    cases = ensemble_cases("quarter-car", road, 3, seed=11)
    a = run_study(cases, tmp_path / "a", run_case, workers=1, progress=False)
    b = run_study(cases[::-1], tmp_path / "b", run_case, workers=1, progress=False)   # another order
    import xarray as xr

    ra = xr.open_dataset(a.results_file).sortby("sample")
    rb = xr.open_dataset(b.results_file).sortby("sample")
    np.testing.assert_array_equal(ra.rms_acceleration_body_m_s2.values, rb.rms_acceleration_body_m_s2.values)
    psd = xr.open_dataset(tmp_path / "a" / "cases" / f"{cases[0].case_id}.nc").psd
    assert psd.sizes["mass"] == 2 and float(psd.frequency[1]) == pytest.approx(1 / 8.192, rel=1e-3)
    flags = large_amplitude_samples(np.array([1.0, 1.1, 0.9, 1.05, 0.95, 9.0]))
    assert list(flags) == [False] * 5 + [True]


def test_section33_statement_rules():
    from ridebio.paper.section33 import statements_section33

    def entry(ratio, large=0, rms=1.0):
        bands = {b: {"power": ratio, "median": ratio, "power_welch": ratio, "median_welch": ratio}
                 for b in ("0.5-2 Hz", "2-8 Hz", "8-25 Hz")}
        return {"psd_band_ratios": {m: {"wheel": bands, "pelvis": bands} for m in ("10", "100", "300")},
                "large_amplitude_samples": large, "rms": {"wheel": 10.0, "pelvis": rms},
                "linear_rms": {"wheel": 10.0, "pelvis": 1.0}, "rms_without_large": {"wheel": 10.0, "pelvis": 1.0}}

    good = {"damper": "constant", "A_120": entry(1.0), "BC_60": entry(1.02), "BC_120": entry(1.05, large=1, rms=2.0),
            "C_60": entry(1.5, large=22)}
    assert all(r.endswith("| yes |") for r in statements_section33(good).splitlines()[2:])
    bad = dict(good, A_120=entry(1.3), C_60=entry(1.0, large=0))
    verdicts = [r.endswith("| yes |") for r in statements_section33(bad).splitlines()[2:]]
    assert verdicts[0] is False and verdicts[5] is False
    other = dict(good, damper="bilinear")
    assert "bilinear damper" in statements_section33(good, other).splitlines()[-1]


def test_road_values_are_read_per_cycle_per_metre():
    """The paper's S_g(Omega_ref) is per cycle/m: G = S_g / (2 pi) per rad/m. Independent check
    against ISO 8608, whose class A has G_d(n0 = 0.1 cycle/m) < 32e-6 m^3 with waviness 2 below
    n = 1/(2 pi) cycle/m: the paper's class A (4e-6 at 1/(2 pi)) must fall inside it."""
    from exudyn_models.analyses.random_ensemble import road_sg_ref, sample_road

    road = {"road_class": "A", "speed_kmh": 72.0, "length_m": 2000.0, "f_max_hz": 20.0}
    assert road_sg_ref(road) == pytest.approx(4e-6 / (2 * np.pi))
    assert road_sg_ref({**road, "sg_unit": "rad"}) == pytest.approx(4e-6)
    iso_gd_n0 = 4e-6 * ((1 / (2 * np.pi)) / 0.1) ** 2          # per cycle/m at n0 = 0.1 cycle/m
    assert iso_gd_n0 < 32e-6 and 4 * iso_gd_n0 > 32e-6       # class A, and class B one step up
    # the sample's variance: sum over the harmonics of G(Omega) dOmega with G per rad/m
    t, x, h = sample_road(road, seed=2)
    omega_space = h[:, 1] / (72.0 / 3.6)
    expected = np.sum(spectral_density(omega_space, 4e-6 / (2 * np.pi)) * (2 * np.pi / 2000.0))
    assert np.mean(x[t > 2.0] ** 2) == pytest.approx(expected, rel=0.05)
    with pytest.raises(ValueError, match="sg_unit = 'deg' is unknown"):
        road_sg_ref({**road, "sg_unit": "deg"})


def test_saved_harmonics_rebuild_the_sample_road():
    """The harmonics table written for a flagged sample, summed directly as eq. (12), gives the
    FFT-synthesised road the sample ran on (after the ramp-in)."""
    from exudyn_models.analyses.random_ensemble import sample_road

    road = {"road_class": "C", "speed_kmh": 60.0, "length_m": 400.0, "f_max_hz": 25.0}
    t, x, h = sample_road(road, seed=123)
    n, omega, amplitude, phase = h.T
    assert np.all(np.diff(n) == 1) and omega[0] == pytest.approx(2 * np.pi * (60 / 3.6) / 400.0)
    later = t > 2.0
    direct = (amplitude[None, :] * np.sin(np.outer(t[later], omega) + phase[None, :])).sum(axis=1)
    np.testing.assert_allclose(x[later], direct, atol=1e-9 * np.abs(direct).max())


@pytest.mark.parametrize("road, message", [
    ({"road_class": "Z", "speed_kmh": 60.0, "length_m": 1000.0, "f_max_hz": 25.0}, "road class = 'Z' is unknown"),
    ({"sg_ref": -1e-6, "speed_kmh": 60.0, "length_m": 1000.0, "f_max_hz": 25.0}, "sg_ref = -1e-06 is out of range"),
    ({"road_class": "A", "sg_ref": 4e-6, "speed_kmh": 60.0, "length_m": 1000.0, "f_max_hz": 25.0}, "exactly one"),
    ({"road_class": "A", "speed_kmh": 120.0, "length_m": 300.0, "f_max_hz": 25.0}, "length_m = 300.0 is out of range"),
    ({"road_class": "A", "speed_kmh": 120.0, "length_m": 1000.0}, "road.f_max_hz: missing"),
    ({"road_class": "A", "speed_kmh": 120.0, "length_m": 1000.0, "f_max_hz": 600.0}, "road.f_max_hz = 600.0 is out of range"),
])
def test_bad_ensemble_roads_are_rejected_before_running(road, message):
    from exudyn_models.studies.analysis_types.random_road import ensemble_cases

    with pytest.raises(ValueError) as err:
        ensemble_cases("coupled", road, 3, seed=0)
    assert message in str(err.value)


def test_half_car_on_a_class_a_road_follows_eq11_with_the_axle_delay(half_car):
    # one 200-s run of the nonlinear half car at 80 km/h (the rear axle meets the road 0.126 s
    # later); eq. (11) with e^{-i omega Delta} on the rear contact against the Welch PSDs. The
    # same eq. (11) without the delay misses the pitch PSD by a factor of 45 (measured: 1.007 with it).
    from exudyn_models.analyses.transient import run_transient
    from exudyn_models.roads.inputs import TabulatedRoad

    model = half_car
    sg, v0 = 4e-6, 80 / 3.6
    t, x, _ = synthesise_profile(sg, v0, 200 * v0, 25.0, 1e-3, seed=3)
    res = run_transient(model, TabulatedRoad(tuple(t), tuple(ramp_in(t, x)), "class A", v0), float(t[-1]), 1e-3)
    assert not any(res.contact_loss.values())
    band = None
    for name in ("body_pitch", "driver_pelvis", "rear_pelvis", "rear_wheel"):
        f, p = welch(res.of_mass("a", name)[5000:], fs=1000.0, nperseg=8192)
        band = (f > 0.5) & (f < 15)
        ratio = np.median(p[band] / response_psd(model, f[band], sg, v0)[name])
        assert abs(ratio - 1) < 0.05, (name, ratio)
    from exudyn_models.analyses.frequency_response import receptance

    f, p = welch(res.of_mass("a", "body_pitch")[5000:], fs=1000.0, nperseg=8192)
    i = model.mass_index("body_pitch")
    no_delay = np.abs(receptance(model, f[band], speed_m_s=1e12)[:, i] / receptance(model, f[band], speed_m_s=v0)[:, i]) ** 2
    assert np.median(p[band] / (response_psd(model, f[band], sg, v0)["body_pitch"] * no_delay)) > 3


def test_a_sample_whose_length_is_no_whole_number_of_steps_runs():
    """21 km/h over 130 m lasts 22.2857 s: the table has round(T / dt) points, a spacing 2e-5
    below the step, which must not be refused as "step_s > the road's point spacing" at the worker."""
    from exudyn_models.studies.analysis_types.random_road import ensemble_cases
    from exudyn_models.studies.cases import run_case

    road = {"road_class": "A", "speed_kmh": 21.0, "length_m": 130.0, "f_max_hz": 25.0}
    out = run_case(ensemble_cases("quarter-car", road, 1, seed=0)[0].spec)
    duration = road["length_m"] / (road["speed_kmh"] / 3.6)
    settings = out["settings"]
    assert abs(settings["steps"] * settings["step_s"] - duration) <= settings["step_s"]      # the whole sample run
    assert settings["solver_reduced_steps"] == 0 and out["warnings"] == []
    assert all(np.isfinite(v) for v in out["scalars"].values()) and out["scalars"]["rms_acceleration_wheel_m_s2"] > 0
