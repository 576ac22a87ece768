"""Result objects as self-describing xarray Datasets: the random-road ensemble, a profile run, the
seat map, a transient's histories and a study's results.nc carry real dimensions and units and
long names on every variable and coordinate, and hold the numbers of their older forms."""
import json
import textwrap

import numpy as np
import pytest
import xarray as xr

from exudyn_models.studies.cases import run_case, scalar_names, spec_model
from exudyn_models.studies.engine import run_study
from postprocess.datasets.described import scalar_attributes, scalar_units, undescribed

ROAD = {"road_class": "B", "speed_kmh": 20.0, "length_m": 130.0, "f_max_hz": 20.0}
"""The shortest ensemble road at 20 km/h: 23.4 s per sample, DISCARD_S + 2 Welch segments."""


@pytest.mark.parametrize("name, units", [
    ("peak_abs_acceleration_seat_m_s2", "m/s^2"), ("peak_abs_acceleration_body_pitch_m_s2", "rad/s^2"),
    ("rms_acceleration_body_pitch_m_s2", "rad/s^2"), ("driver_peak_load_pelvis_N", "N"), ("hic15", "1"),
    ("rear_hic15", "1"), ("front_d2_max_m", "m"), ("tyre_liftoff_s", "s"), ("seat_separation_count", "1"),
    ("iso2631_driver_seat_vdv_m_s1_75", "m/s^1.75"), ("iso2631_seat_percent", "%"),
    ("iso2631_floor_crest_factor", "1"), ("quasi-periodic_points", "1"), ("periods_integrated", "1"),
    ("estimated_error_peak_body_pitch_rel", "1"), ("estimated_error_front_tyre_liftoff_time_s", "s"),
    ("speed_kmh", "km/h"), ("frequency_hz", "Hz"), ("rear_x_m", "m"), ("kappa3", "1"), ("direction", None)])
def test_a_scalar_name_says_its_units(name, units):
    assert scalar_units(name) == units
    assert scalar_attributes(name)[1]


def test_every_scalar_the_models_give_has_units():
    for model in (spec_model({"model": {"name": "coupled"}}), spec_model({"model": {"name": "half-car"}})):
        names = list(scalar_names(model, "profile"))
        names += [f"rms_acceleration_{m}_m_s2" for m in model.mass_names]
        names += [f"contact_loss_{n}_s" for n in model.contact_elements().values()]
        assert [n for n in names if scalar_units(n) is None] == []
    assert scalar_attributes("driver_peak_load_pelvis_N")[1].endswith("driver pelvis")


def test_ensemble_dataset_holds_the_samples_statistics(tmp_path):
    from exudyn_models.analyses.random_ensemble import ensemble_summary
    from exudyn_models.studies.analysis_types.random_road import ensemble_cases

    cases = ensemble_cases("coupled", ROAD, 3, seed=0)
    run_study(cases, tmp_path, run_case, workers=1, progress=False)
    model = spec_model({"model": {"name": "coupled"}})
    ensemble = ensemble_summary(cases, tmp_path, model, ROAD)
    ds = ensemble.to_dataset()
    assert undescribed(ds) == []
    assert dict(ds.sizes) == {"mass": 7, "frequency": ensemble.frequency_hz.size, "sample": 3}
    assert ds.rms_acceleration.dims == ("sample", "mass")
    psds, records = [], []
    for c in cases:                      # the samples as the engine stored them
        with xr.open_dataset(tmp_path / "cases" / f"{c.case_id}.nc") as sample:
            psds.append(sample.psd.values)
        records.append(json.loads((tmp_path / "cases" / f"{c.case_id}.json").read_text())["scalars"])
    np.testing.assert_allclose(ds.psd_mean.values, np.mean(psds, axis=0), rtol=1e-12)
    np.testing.assert_allclose(ds.psd_standard_error.values, np.std(psds, axis=0, ddof=1) / np.sqrt(3),
                               rtol=1e-12)
    rms = np.array([[r[f"rms_acceleration_{m}_m_s2"] for m in model.mass_names] for r in records])
    np.testing.assert_array_equal(ds.rms_acceleration.values, rms)
    np.testing.assert_array_equal(ds.iso2631_seat_weighted_rms_m_s2.values,
                                  [r["iso2631_seat_weighted_rms_m_s2"] for r in records])
    summary = ensemble.as_dict()
    assert list(summary) == ["samples", "road", "model", "damper", "rms_acceleration_m_s2",
                             "linear_rms_acceleration_m_s2", "large_amplitude_samples", "iso2631",
                             "large_amplitude_indices", "large_amplitude_seeds", "rms_acceleration_without_large_m_s2",
                             "seat_separation_samples", "seat_separation_sample_indices"]
    assert summary["rms_acceleration_m_s2"]["pelvis"] == pytest.approx(np.sqrt(np.mean(rms[:, 3] ** 2)), rel=1e-14)
    assert float(ds.ensemble_rms_acceleration.sel(mass="pelvis")) == summary["rms_acceleration_m_s2"]["pelvis"]
    assert json.loads(ds.attrs["seeds"]) == [c.spec["sample"]["seed"] for c in cases]
    assert ds.psd_mean.attrs["units"] == "(m/s^2)^2/Hz; (rad/s^2)^2/Hz for a pitch or roll coordinate (*_pitch, *_roll)"


def test_profile_run_dataset_has_histories_road_and_comfort():
    from exudyn_models.analyses.profile_run import plan_profile_run, run_profile
    from exudyn_models.roads.profile import read_profile

    distance, elevation = read_profile("studies/data/class_b_profile.csv")
    keep = distance <= 60.0
    model = spec_model({"model": {"name": "coupled"}})
    run = run_profile(plan_profile_run((distance[keep], elevation[keep]), 36.0, model))
    ds = run.to_dataset()
    assert undescribed(ds) == []
    assert {"time", "mass", "element", "distance", "wavenumber"} <= set(ds.sizes)
    np.testing.assert_array_equal(ds.a.values, run.result.a)
    np.testing.assert_array_equal(ds.profile_elevation.values, elevation[keep])
    s = run.summary
    np.testing.assert_array_equal(ds.peak_abs_acceleration.values,
                                  [s["peak_abs_acceleration_m_s2"][m] for m in model.mass_names])
    assert float(ds.hic15) == s["hic15"] and ds.hic15.attrs["units"] == "1"
    assert float(ds.iso2631_seat_vdv_m_s1_75) == s["iso2631"]["seat_vdv_m_s1_75"]
    assert ds.iso2631_seat_vdv_m_s1_75.attrs["units"] == "m/s^1.75"
    assert json.loads(ds.attrs["roughness"]) == json.loads(json.dumps(s["roughness"]))


def test_seat_map_dataset_is_on_the_grid(tmp_path):
    from ridebio.designs.seat_map import SeatMap, seat_map

    result = seat_map(tmp_path, 0.10, 10.0, (0.5, 1.0, 2), (0.2, 0.5, 2), pelvis_load_limit_N=600.0, workers=1,
                      progress=False)
    assert isinstance(result, SeatMap)
    ds = result.to_dataset()
    assert undescribed(ds) == [] and dict(ds.sizes) == {"kappa3": 2, "zeta3": 2}
    np.testing.assert_array_equal(ds.feasible.values, ds.peak_load_pelvis_N.values <= 600.0)
    assert ds.k3.attrs["units"] == "N/m" and float(ds.k3[1]) == pytest.approx(500e3)
    report = json.loads((tmp_path / "seat_map.json").read_text())
    assert report == json.loads(json.dumps(result.as_dict()))
    if result.best is not None:
        assert ds.attrs["best_kappa3"] == result.best["kappa3"]
    with xr.open_dataset(tmp_path / "seat_map.nc") as stored:
        assert undescribed(stored) == []


def test_transient_histories_are_described(coupled):
    from exudyn_models.analyses.transient import run_transient
    from exudyn_models.roads.inputs import IsolatedIrregularity

    result = run_transient(coupled, IsolatedIrregularity.bump(0.10, 10.0), duration_s=0.5)
    ds = result.to_dataset()
    assert undescribed(ds) == []
    assert ds.a.dims == ("time", "mass") and ds.F.dims == ("time", "element")
    np.testing.assert_array_equal(ds.F.values, result.F)
    assert ds.time.attrs["units"] == "s" and ds.a.attrs["units"] == "m/s^2"


def test_study_results_and_histories_are_described(tmp_path):
    from exudyn_models.studies.study_file import load_study

    path = tmp_path / "study.toml"
    path.write_text(textwrap.dedent("""
        [study]
        name = "tiny-half-car"
        [model]
        name = "half-car"
        [road]
        type = "bump"
        amplitude_m = 0.05
        speed_kmh = 20.0
        length_m = 0.5
        [run]
        duration_s = 0.6
        [output]
        histories = true
        [sweep.parameters]
        k3 = [2.5e5, 5e5]
        [sweep.vehicle]
        rear_x_m = [-0.9, -0.6]
        """))
    study = load_study(path)
    summary = run_study(study.cases, tmp_path / "out", run_case, workers=1, progress=False, name=study.name,
                        attributes=study.attributes, grid_axes=study.grid_axes)
    with xr.open_dataset(summary.results_file) as ds:
        assert undescribed(ds) == [] and dict(ds.sizes) == {"k3": 2, "rear_x_m": 2}
        expected = {"k3": "N/m", "rear_x_m": "m", "peak_abs_acceleration_body_pitch_rad_s2": "rad/s^2",
                         "driver_hic15": "1", "front_tyre_liftoff_s": "s", "rear_peak_load_pelvis_N": "N",
                         "driver_seat_separation_count": "1", "status": None}
        assert {n: ds[n].attrs.get("units") for n in expected} == expected
        assert ds.status.attrs["long_name"] and ds.case_id.attrs["long_name"]
    with xr.open_dataset(tmp_path / "out" / "cases" / f"{study.cases[0].case_id}.nc") as histories:
        assert undescribed(histories) == []
        assert histories.a.attrs["units"] == "m/s^2; rad/s^2 for a pitch coordinate (*_pitch)"
