"""A study's per-passenger and per-axle results carry a dimension: ``hic15`` over ``passenger``,
``d2_max_m`` over ``axle``, each member the very value of its flattened scalar (which stays)."""
from __future__ import annotations

import numpy as np
import xarray as xr

from exudyn_models.analyses.transient_scalars import scalar_dimensions
from exudyn_models.studies.cases import run_case
from exudyn_models.studies.engine import run_study
from exudyn_models.studies.study_file import load_study
from postprocess.datasets.described import undescribed

HALF_CAR_STUDY = """
[study]
name = "dims"
[model]
name = "half-car"
[road]
type = "bump"
amplitude_m = 0.08
speed_kmh = 36.0
length_m = 0.5
[run]
duration_s = 1.2
[sweep.road]
speed_kmh = [36.0, 54.0]
"""


def _results(tmp_path, text):
    path = tmp_path / "study.toml"
    path.write_text(text)
    study = load_study(path)
    summary = run_study(study.cases, tmp_path / "out", run_case, workers=1, progress=False,
                        attributes=study.attributes, grid_axes=study.grid_axes, dimensions=study.dimensions)
    return xr.open_dataset(summary.results_file)


def test_the_half_cars_passengers_and_axles_are_dimensions_of_its_results(tmp_path):
    ds = _results(tmp_path, HALF_CAR_STUDY)
    assert list(ds.passenger.values) == ["driver", "rear"] and list(ds.axle.values) == ["front", "rear"]
    assert ds.hic15.dims == ("passenger", "speed_kmh") and ds.d2_max_m.dims == ("axle", "speed_kmh")
    for passenger in ("driver", "rear"):
        np.testing.assert_array_equal(ds.hic15.sel(passenger=passenger).values, ds[f"{passenger}_hic15"].values)
        np.testing.assert_array_equal(ds.peak_abs_acceleration_pelvis_m_s2.sel(passenger=passenger).values,
                                      ds[f"peak_abs_acceleration_{passenger}_pelvis_m_s2"].values)
    for axle in ("front", "rear"):
        np.testing.assert_array_equal(ds.tyre_liftoff_s.sel(axle=axle).values, ds[f"{axle}_tyre_liftoff_s"].values)
        np.testing.assert_array_equal(ds.peak_abs_acceleration_wheel_m_s2.sel(axle=axle).values,
                                      ds[f"peak_abs_acceleration_{axle}_wheel_m_s2"].values)
    assert np.all(ds.hic15.values > 0)
    assert ds.hic15.attrs["long_name"].startswith("head injury criterion") and undescribed(ds) == []


def test_the_quarter_car_models_results_keep_their_plain_names(tmp_path):
    ds = _results(tmp_path, HALF_CAR_STUDY.replace('name = "half-car"', 'name = "coupled"')
                  .replace("speed_kmh = 36.0\nlength_m = 0.5", "frequency_hz = 10.0").replace(
                      "[sweep.road]\nspeed_kmh = [36.0, 54.0]", "[sweep.parameters]\nkappa3 = [0.5, 1.0]"))
    assert "passenger" not in ds.dims and "axle" not in ds.dims
    assert ds.hic15.dims == ("kappa3",)


def test_a_full_cars_corners_and_passengers_come_from_the_model(full_car):
    dimensions = scalar_dimensions(full_car)
    dimension, members = dimensions["d2_max_m"]
    assert dimension == "axle" and list(members) == ["front_left", "front_right", "rear_left", "rear_right"]
    assert members["rear_right"] == "rear_right_d2_max_m"
    dimension, members = dimensions["hic15"]
    assert dimension == "passenger" and list(members) == list(full_car.passenger_names())
    assert "iso2631_seat_vdv_m_s1_75" not in dimensions
    assert scalar_dimensions(full_car, "profile")["iso2631_seat_vdv_m_s1_75"][1]["driver"] == \
        "iso2631_driver_seat_vdv_m_s1_75"


FULL_CAR_RANDOM_STUDY = """
[study]
name = "random dims"
analysis = "random-road"
[model]
name = "full-car"
[road]
road_class = "C"
speed_kmh = 60.0
length_m = 400.0
f_max_hz = 10.0
[ensemble]
samples = 2
"""


def test_a_random_road_studys_passengers_and_corners_are_dimensions_of_its_results(tmp_path):
    """The ensemble's RMS accelerations and ISO 2631-1 values over ``passenger`` (the full car's
    driver and rear-left passenger) and the wheels over ``axle`` (its four corners), each member
    the flattened scalar of that seat or corner."""
    ds = _results(tmp_path, FULL_CAR_RANDOM_STUDY)
    assert list(ds.passenger.values) == ["driver", "rear_left_passenger"]
    assert list(ds.axle.values) == ["front_left", "front_right", "rear_left", "rear_right"]
    assert ds.rms_acceleration_head_m_s2.dims[0] == "passenger" and ds.rms_acceleration_head_m_s2.shape[1:] == (2,)
    for passenger in ("driver", "rear_left_passenger"):
        np.testing.assert_array_equal(ds.rms_acceleration_pelvis_m_s2.sel(passenger=passenger).values,
                                      ds[f"rms_acceleration_{passenger}_pelvis_m_s2"].values)
        np.testing.assert_array_equal(ds.iso2631_seat_weighted_rms_m_s2.sel(passenger=passenger).values,
                                      ds[f"iso2631_{passenger}_seat_weighted_rms_m_s2"].values)
    for corner in ("front_left", "rear_right"):
        np.testing.assert_array_equal(ds.rms_acceleration_wheel_m_s2.sel(axle=corner).values,
                                      ds[f"rms_acceleration_{corner}_wheel_m_s2"].values)
    # the wheels shake far more than the passengers' heads on a class C road (a physical check of the order)
    assert np.all(ds.rms_acceleration_wheel_m_s2.values.min() > 5 * ds.rms_acceleration_head_m_s2.values.max())
    assert undescribed(ds) == []
