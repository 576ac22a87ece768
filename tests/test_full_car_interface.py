"""The full car through the interface: ``--model full-car`` on every command, the study files'
``[vehicle]`` table, ``road.side`` and ``road.right_delay_s``, three-column profiles, the
per-corner and per-passenger scalars, and clear errors for hostile input.

References are physical laws, not numbers from the code: a car symmetric about its centre line
does not roll over a bump under both sides and mirrors its left and right corners when the bump
moves to the other side; a profile file with the same elevation in both columns is the
two-column file; a delay of zero is no delay.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from exudyn_models.studies.analysis_types.harmonic_sweep import HarmonicSweepCase
from exudyn_models.studies.analysis_types.transient import TransientCase
from exudyn_models.studies.cases import case_from_dict
from exudyn_models.studies.study_file import StudyFileError, load_study
from ridebio.cli import main

ROOT = Path(__file__).resolve().parent.parent
BUMP = ["bump", "--model", "full-car", "--amplitude", "0.1", "--speed-kmh", "40", "--length", "0.5", "--duration", "1"]
SYMMETRIC = ["--vehicle", "centre_of_mass_left_m=0", "--vehicle",
             'passengers=[["left", 0.35, 0.37], ["right", 0.35, -0.37]]']
"""A car symmetric about its centre line: the centre of mass on it, one passenger each side."""


def cli(capsys, *args) -> tuple[int, str, str]:
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def cli_json(capsys, *args) -> dict:
    status, out, err = cli(capsys, *args, "--json")
    assert status == 0, err
    return json.loads(out)


def test_modes_of_the_full_car_include_the_body_roll(capsys):
    out = cli_json(capsys, "modes", "--model", "full-car")
    assert len(out["frequencies_hz"]) == 4 + 3 + 2 * 5          # wheels, heave/pitch/roll, two passengers
    assert "body_roll" in out["dominant_mass"] and "body_roll" in out["mode_shapes"]
    np.testing.assert_allclose(out["exudyn_frequencies_hz"], out["frequencies_hz"], rtol=1e-3)
    status, text, _ = cli(capsys, "modes", "--model", "full-car")
    assert status == 0 and "body_roll" in text


def test_bump_json_prints_the_per_corner_and_per_passenger_scalars(capsys):
    s = cli_json(capsys, *BUMP, "--side", "left", "--pothole")
    scalars = s["scalars"]
    for corner in ("front_left", "front_right", "rear_left", "rear_right"):
        for key in ("tyre_liftoff_s", "tyre_liftoff_count", "compression_stop_s", "extension_stop_s", "d2_max_m",
                    "d2_min_m"):
            assert f"{corner}_{key}" in scalars
    for name in ("driver", "rear_left_passenger"):
        for key in ("hic15", "peak_load_pelvis_N", "seat_separation_s"):
            assert f"{name}_{key}" in scalars
        assert f"peak_abs_acceleration_{name}_head_m_s2" in scalars
    # the body's angles have angular accelerations, named in rad/s^2
    assert {"peak_abs_acceleration_body_roll_rad_s2", "peak_abs_acceleration_body_pitch_rad_s2"} <= set(scalars)
    assert not any(k.endswith(("_pitch_m_s2", "_roll_m_s2")) for k in scalars)
    # a pothole under the left wheels: the left tyres lift off, the right ones do not, the body rolls
    assert scalars["front_left_tyre_liftoff_s"] > 0 and scalars["front_right_tyre_liftoff_s"] == 0
    assert scalars["peak_abs_acceleration_body_roll_rad_s2"] > 0.1


def test_a_symmetric_car_does_not_roll_over_both_sides_and_mirrors_one_side(capsys):
    both = cli_json(capsys, *BUMP, *SYMMETRIC)["scalars"]
    rms_roll = both["peak_abs_acceleration_body_roll_rad_s2"]
    assert rms_roll < 1e-6 * both["peak_abs_acceleration_body_pitch_rad_s2"]
    left = cli_json(capsys, *BUMP, *SYMMETRIC, "--side", "left")["scalars"]
    right = cli_json(capsys, *BUMP, *SYMMETRIC, "--side", "right")["scalars"]
    for axle in ("front", "rear"):
        for key in ("tyre_liftoff_s", "d2_max_m", "d2_min_m"):
            assert right[f"{axle}_right_{key}"] == pytest.approx(left[f"{axle}_left_{key}"], rel=1e-6, abs=1e-9)
    assert right["right_hic15"] == pytest.approx(left["left_hic15"], rel=1e-5)
    assert right["peak_abs_acceleration_body_roll_rad_s2"] == pytest.approx(
        left["peak_abs_acceleration_body_roll_rad_s2"], rel=1e-6)


def test_a_zero_right_delay_is_the_bump_under_both_sides(capsys):
    both = cli_json(capsys, *BUMP)["scalars"]
    delayed = cli_json(capsys, *BUMP, "--right-delay-s", "0")["scalars"]
    assert delayed == both
    later = cli_json(capsys, *BUMP, "--right-delay-s", "0.05")["scalars"]
    assert later["peak_abs_acceleration_body_roll_rad_s2"] > both["peak_abs_acceleration_body_roll_rad_s2"]


def test_the_half_car_names_its_pitch_acceleration_in_rad_s2(capsys):
    s = cli_json(capsys, "bump", "--model", "half-car", "--amplitude", "0.05", "--speed-kmh", "20", "--length", "0.5",
                 "--duration", "1")
    assert "peak_abs_acceleration_body_pitch_rad_s2" in s["scalars"]
    assert "peak_abs_acceleration_body_pitch_m_s2" not in s["scalars"]


def _profile(path: Path, columns: int, n: int = 1201) -> Path:
    z = np.arange(n) * 0.1
    e = 0.005 * np.sin(2 * np.pi * z / 3.0) + 0.003 * np.sin(2 * np.pi * z / 0.7)
    data = np.column_stack([z] + [e] * (columns - 1))
    np.savetxt(path, data, delimiter=",", header="distance_m," + ",".join(["elevation_m"] * (columns - 1)),
               comments="")
    return path


def test_a_three_column_profile_with_equal_tracks_is_the_two_column_profile(tmp_path, capsys):
    two = cli_json(capsys, "profile", str(_profile(tmp_path / "two.csv", 2)), "--speed-kmh", "60",
                   "--model", "full-car")
    three = cli_json(capsys, "profile", str(_profile(tmp_path / "three.csv", 3)), "--speed-kmh", "60",
                     "--model", "full-car")
    assert three["peak_abs_acceleration_m_s2"] == pytest.approx(two["peak_abs_acceleration_m_s2"], rel=1e-9)
    assert three["iso2631"] == pytest.approx(two["iso2631"], rel=1e-9)
    assert three["road"]["tracks"] == ["left", "right"] and "right_track_roughness" in three
    for name in ("driver", "rear_left_passenger"):         # ISO 2631-1 at each seat
        assert f"{name}_seat_weighted_rms_m_s2" in three["iso2631"]
        assert f"{name}_floor_vdv_m_s1_75" in three["iso2631"]


@pytest.mark.parametrize("text, message", [
    ("0 0 0\n1 0\n2 0 0\n", "line 2: '1 0': expected three finite numbers"),
    ("0 0 0\n1 0 nan\n2 0 0\n", "line 2: '1 0 nan': expected three finite numbers"),
    ("0 0\n1 0 0\n2 0\n", "line 2: '1 0 0': expected two finite numbers"),
    ("0 0 0 0\n1 0 0 0\n", "line 1: '0 0 0 0': expected two or three finite numbers"),
    ("0;0,1\n1;0,2\n", "decimal commas"),
])
def test_bad_profile_files_give_one_clear_line(tmp_path, capsys, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    status, _, err = cli(capsys, "profile", str(path), "--speed-kmh", "60", "--model", "full-car")
    assert status == 2 and message in err and str(path) in err


def test_two_tracks_on_a_one_track_model_are_refused(tmp_path, capsys):
    status, _, err = cli(capsys, "profile", str(_profile(tmp_path / "three.csv", 3)), "--speed-kmh", "60",
                         "--model", "half-car")
    assert status == 2 and "needs the full-car model" in err
    status, _, err = cli(capsys, "bump", "--model", "half-car", "--amplitude", "0.1", "--speed-kmh", "40",
                         "--length", "0.5", "--side", "left")
    assert status == 2 and "needs the full-car model" in err


@pytest.mark.parametrize("extra, message", [
    (["--vehicle", "driver_y_m=1.0"], "passengers['driver'] y = 1.0 is out of range: allowed -0.75 .. 0.7 m"),
    (["--vehicle", "wheel_kg=40"], "unknown full-car parameter(s) wheel_kg"),
    (["--vehicle", 'passengers=[["driver", 0.35]]'], "allowed a list of [name, x, y]"),
    (["--vehicle", "bob_y_m=0.1"], "bob_y_m: no passenger 'bob'"),
    (["--side", "left", "--right-delay-s", "0.1"], "road.right_delay_s = 0.1 needs road.side = 'both'"),
])
def test_hostile_full_car_inputs_name_the_key_and_range(capsys, extra, message):
    status, out, err = cli(capsys, *BUMP, *extra)
    assert status == 2 and out == "" and message in err


def test_a_bad_side_and_a_full_car_key_on_the_half_car(capsys):
    with pytest.raises(SystemExit) as exit_:
        main([*BUMP, "--side", "top"])
    assert exit_.value.code == 2 and "invalid choice: 'top'" in capsys.readouterr().err
    status, _, err = cli(capsys, "bump", "--model", "half-car", "--amplitude", "0.1", "--speed-kmh", "40",
                         "--length", "0.5", "--vehicle", "front_track_m=1.5")
    assert status == 2 and "unknown half-car parameter(s) front_track_m" in err
    with pytest.raises(SystemExit):
        main(["sweep", "--model", "full-car", "--amplitude", "0.01", "--fmin", "1", "--fmax", "2", "--df", "0.5",
              "--left-right-phase", "sideways"])
    assert "--left-right-phase must be in, anti or a number of degrees" in capsys.readouterr().err


def test_sweep_branch_and_random_take_the_full_car(capsys):
    plan = cli_json(capsys, "sweep", "--model", "full-car", "--amplitude", "0.01", "--fmin", "1", "--fmax", "2",
                    "--df", "0.5", "--speed-kmh", "40", "--left-right-phase", "anti", "--dry-run")
    assert plan["cases"] == 2 and plan["frequencies_per_direction"] == 3
    plan = cli_json(capsys, "branch", "--model", "full-car", "--amplitude", "0.01", "--fstart", "1", "--fstop", "1.5",
                    "--speed-kmh", "40", "--left-right-phase", "90", "--dry-run")
    assert plan["fstop_hz"] == 1.5
    plan = cli_json(capsys, "random", "--model", "full-car", "--road-class", "B", "--speed-kmh", "60",
                    "--samples", "2", "--coherence", "power-law", "--track-width", "1.4", "--dry-run")
    assert plan["road"]["coherence"] == "power-law" and plan["road"]["track_width_m"] == 1.4
    status, _, err = cli(capsys, "sweep", "--model", "half-car", "--amplitude", "0.01", "--fmin", "1", "--fmax", "2",
                         "--df", "0.5", "--speed-kmh", "40", "--left-right-phase", "anti", "--dry-run")
    assert status == 2 and "left_right_phase_rad" in err and "one track" in err
    status, _, err = cli(capsys, "random", "--model", "half-car", "--road-class", "B", "--speed-kmh", "60",
                         "--coherence", "isotropic", "--dry-run")
    assert status == 2 and "road.coherence" in err


def test_the_left_right_phase_is_left_out_of_a_sweep_case_by_default():
    one_track = HarmonicSweepCase(0.01, 1.0, 2.0, 0.5, model_name="full-car", speed_kmh=40.0)
    assert "left_right_phase_rad" not in one_track.to_dict()["sweep"]
    anti = HarmonicSweepCase(0.01, 1.0, 2.0, 0.5, model_name="full-car", speed_kmh=40.0, left_right_phase_rad=math.pi)
    assert case_from_dict(anti.to_dict()) == anti
    assert anti.study_case().case_id != one_track.study_case().case_id


def test_the_example_study_round_trips_and_runs_quickly(tmp_path, capsys):
    study = load_study(ROOT / "studies" / "full_car_pothole.toml")
    assert study.grid_axes == ["side", "speed_kmh", "front_anti_roll_N_m_rad"] and len(study.cases) == 8
    assert len({c.case_id for c in study.cases}) == 8
    for case in study.cases:
        typed = case_from_dict(case.spec)
        assert typed.to_dict() == case.spec and typed.study_case(case.coordinates) == case
        assert len(typed.model().passenger_names()) == 4
    result = cli_json(capsys, "run", str(ROOT / "studies" / "full_car_pothole.toml"), "--out", str(tmp_path),
                      "--workers", "1", "--quiet")
    assert result["computed"] == 8 and not result["failed"]


def test_a_transient_side_at_its_default_keeps_the_case_id():
    road = {"type": "bump", "amplitude_m": 0.1, "speed_kmh": 40.0, "length_m": 0.5}
    plain = TransientCase(model_name="full-car", road=road)
    written = TransientCase(model_name="full-car", road={**road, "side": "both"})
    assert plain.study_case().case_id == written.study_case().case_id
    assert TransientCase(model_name="full-car", road={**road, "side": "left"}).study_case().case_id != \
        plain.study_case().case_id


def _study(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "study.toml"
    path.write_text(text)
    return path


FULL_CAR_BUMP = """
[model]
name = "full-car"
[road]
type = "bump"
amplitude_m = 0.05
speed_kmh = 30.0
length_m = 0.5
[run]
duration_s = 0.5
"""


def test_a_study_sweeps_seats_sideways_and_the_right_delay(tmp_path):
    study = load_study(_study(tmp_path, FULL_CAR_BUMP + """
[vehicle]
passengers = [["driver", 0.35, 0.37], ["front_passenger", 0.35, -0.37]]
[sweep.vehicle]
front_passenger_y_m = [-0.37, 0.0]
[sweep.road]
right_delay_s = [0.0, 0.02]
"""))
    assert len(study.cases) == 4
    assert {c.spec["vehicle"]["front_passenger_y_m"] for c in study.cases} == {-0.37, 0.0}


@pytest.mark.parametrize("extra, message", [
    ('[vehicle]\nfront_track_m = -1.0\n', "vehicle.front_track_m: front_track_m = -1.0 is out of range"),
    ('[vehicle]\npassengers = [["driver", 0.35]]\n', "allowed a list of [name, x, y]"),
    ('[vehicle]\ndriver_y_m = 0.9\n', "passengers['driver'] y = 0.9 is out of range"),
    ('[vehicle]\nhead_room_m = 1.0\n', "vehicle.head_room_m: unknown key; allowed"),
    ('[sweep.road]\nside = ["left", "up"]\n', "sweep.road.side[1] = 'up' is not allowed: allowed left, right, both"),
    ('[sweep.vehicle]\npassengers = [[["a", 0.1, 0.0]]]\n', "<passenger>_y_m to move it sideways"),
])
def test_study_file_errors_name_the_key_value_and_range(tmp_path, extra, message):
    with pytest.raises(StudyFileError) as err:
        load_study(_study(tmp_path, FULL_CAR_BUMP + extra))
    assert message in str(err.value)


def test_a_side_on_the_half_car_study_is_refused(tmp_path):
    text = FULL_CAR_BUMP.replace('"full-car"', '"half-car"').replace("length_m = 0.5", 'length_m = 0.5\nside = "left"')
    with pytest.raises(StudyFileError, match="needs the full-car model"):
        load_study(_study(tmp_path, text))


def test_harmonic_and_random_studies_take_the_full_car(tmp_path):
    harmonic = load_study(_study(tmp_path, """
[study]
analysis = "harmonic-sweep"
[model]
name = "full-car"
[road]
amplitude_m = 0.01
speed_kmh = 40.0
[frequencies]
fmin_hz = 1.0
fmax_hz = 2.0
df_hz = 0.5
direction = "up"
[sweep.road]
left_right_phase_rad = [0.0, 3.141592653589793]
"""))
    assert [c.spec["sweep"]["left_right_phase_rad"] for c in harmonic.cases] == [0.0, math.pi]
    random = load_study(_study(tmp_path, """
[study]
analysis = "random-road"
[model]
name = "full-car"
[road]
road_class = "B"
speed_kmh = 60.0
length_m = 400.0
f_max_hz = 20.0
coherence = "power-law"
[ensemble]
samples = 2
"""))
    assert len(random.cases) == 2 and random.cases[0].spec["road"]["coherence"] == "power-law"


def test_a_three_column_profile_study(tmp_path):
    _profile(tmp_path / "three.csv", 3)
    study = load_study(_study(tmp_path, """
[model]
name = "full-car"
[road]
type = "profile"
file = "three.csv"
speed_kmh = 60.0
"""))
    road = study.cases[0].spec["road"]
    assert len(road["right_elevation_m"]) == len(road["elevation_m"]) == 1201
    assert case_from_dict(study.cases[0].spec).to_dict() == study.cases[0].spec


@pytest.mark.slow
def test_a_full_car_sweep_runs(capsys):
    points = cli_json(capsys, "sweep", "--model", "full-car", "--amplitude", "0.01", "--fmin", "1", "--fmax", "1.5",
                      "--df", "0.5", "--direction", "up", "--speed-kmh", "40", "--left-right-phase", "anti",
                      "--workers", "1")
    assert len(points) == 2 and "driver_pelvis" in points[0]["transmissibility"]
