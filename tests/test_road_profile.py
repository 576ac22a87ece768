"""Measured road profiles: reading the file, the roughness class, and a run over a profile
against the same road given analytically."""
import copy

import numpy as np
import pytest

from exudyn_models.analyses.transient import default_step_s, run_transient
from exudyn_models.core.errors import FileError, InputError
from exudyn_models.roads.inputs import Delayed, IsolatedIrregularity
from exudyn_models.roads.profile import elevation_in_metres, prepared_elevation, profile_road, read_profile, roughness
from exudyn_models.roads.random import density_per_rad, synthesise_profile


def test_profile_file_is_read_with_header_comments_and_any_separator(tmp_path):
    path = tmp_path / "p.csv"
    path.write_text("# measured 2026\ndistance_m;elevation_m\n0.0;0.001\n0.5 ; 0.002\n1.0\t-0.001\n\n1.5,0.0\n")
    z, e = read_profile(path)
    np.testing.assert_array_equal(z, [0.0, 0.5, 1.0, 1.5])
    np.testing.assert_array_equal(e, [0.001, 0.002, -0.001, 0.0])


@pytest.mark.parametrize("text, message", [
    ("0 0\n1 0\n1 0.1\n", "the distance must increase: 1 m is followed by 1 m (data line 3)"),
    ("0 0\n1 x\n", "line 2: '1 x' is not two numbers"),
    ("0 0 0 0\n1 0 0 0\n", "line 1: '0 0 0 0': expected two or three finite numbers"),
    ("d e\n0 0\n", "1 data lines, allowed at least 2"),
    ("0 0\n1 nan\n", "line 2: '1 nan': expected two finite numbers"),
])
def test_bad_profile_files_name_the_line(tmp_path, text, message):
    path = tmp_path / "p.txt"
    path.write_text(text)
    with pytest.raises(ValueError, match="profile file .*p.txt") as err:
        read_profile(path)
    assert message in str(err.value)


def independent_profile(density_cycle, length_m=1000.0, dz=0.05, seed=0):
    """A profile of a given one-sided density per cycle/m, by random phases and one inverse FFT,
    written here without the project's spectra or synthesis."""
    count = int(round(length_m / dz))
    n = np.arange(1, count // 2) / length_m
    amplitude = np.sqrt(2 * density_cycle(n) / length_m)
    spectrum = np.zeros(count // 2 + 1, dtype=complex)
    spectrum[1:count // 2] = amplitude * np.exp(1j * np.random.default_rng(seed).uniform(0, 2 * np.pi, len(n))) * count / 2
    return np.arange(count) * dz, np.fft.irfft(spectrum, count)


@pytest.mark.parametrize("level, paper, iso", [(4e-6, "A", "A"), (16e-6, "B", "B"), (64e-6, "C", "C")])
def test_roughness_of_roads_of_known_spectrum(level, paper, iso):
    """Two families, each from its own formula written in the test:
    - the paper's eq. (10): S_g(Omega_ref) per cycle/m at n = 1/(2 pi) cycle/m, waviness 2 below
      and 1.5 above;
    - ISO 8608's G_d(n) = G_d(0.1) (n / 0.1)^-2, at G_d(0.1) = 4 x level (the classes' centres).
    The fits find the level within 5 % (measured within 2 %), the class and the waviness, with a
    2 % grade removed first."""
    n_ref = 1 / (2 * np.pi)
    eq10 = lambda n: level * np.where(n <= n_ref, (n / n_ref) ** -2.0, (n / n_ref) ** -1.5)
    z, e = independent_profile(eq10, seed=1)
    r = roughness(z, e + 0.02 * z)
    assert r["sg_ref_m2_per_cycle_m"] == pytest.approx(level, rel=0.05) and r["paper_class"] == paper
    gd0 = 4 * level                                     # 16e-6, 64e-6, 256e-6: ISO's class centres
    z, e = independent_profile(lambda n: gd0 * (n / 0.1) ** -2.0, seed=2)
    r = roughness(z, e + 0.02 * z)
    assert r["gd_n0_m3"] == pytest.approx(gd0, rel=0.05) and r["iso_8608_class"] == iso
    assert r["waviness"] == pytest.approx(2.0, abs=0.05)


def test_roughness_class_bounds():
    from exudyn_models.roads.profile import iso_8608_class, paper_class

    assert [paper_class(v) for v in (7.9e-6, 8.1e-6, 31e-6, 33e-6)] == ["A", "B", "B", "C"]
    assert [iso_8608_class(v) for v in (31e-6, 33e-6, 127e-6, 129e-6, 1.4e-1)] == ["A", "B", "B", "C", "H"]


def test_profile_warnings():
    from exudyn_models.roads.profile import profile_warnings

    z = np.arange(0.0, 300.0, 0.1)
    assert profile_warnings(z, 0.01 * np.sin(z), 60 / 3.6) == []
    assert "are the values in mm?" in profile_warnings(z, 10 * np.sin(z))[0]
    assert "up to v0 / (2 dz) = 16.7 Hz" in profile_warnings(z[::5], 0.01 * np.sin(z[::5]), 60 / 3.6)[0]
    uneven = np.concatenate([z[:100], z[100:] + 50.0])
    assert "the spacing varies" in profile_warnings(uneven, 0.01 * np.sin(uneven))[0]


def test_the_run_may_end_between_table_points(coupled):
    """A step that does not divide the crossing time: the run ends a fraction of a step after
    the profile's last point, where the road holds its last value instead of dropping to 0."""
    z = np.arange(0.0, 100.0, 0.1)
    e = 0.02 * np.sin(2 * np.pi * z / 7.3)
    road = profile_road(z, e, 37 / 3.6, detrend="none")
    res = run_transient(coupled, road, road.t_s[-1] + 4e-4, step_s=1e-3)
    assert res.x_base[-1] == pytest.approx(road.x_m[-1]) and np.abs(res.of_mass("a", "wheel")).max() < 40


def test_run_over_a_profile_equals_the_analytic_road(coupled):
    """A flat profile with the eq. (8) bump 25 m in, sampled every 2 mm and crossed at 30 km/h,
    against the analytic bump delayed by 25 m / v0 (3 s, after the 2-s fade-in), both at the
    step the profile needs (its point spacing in time). Measured at 1 ms: peaks within 1.5e-4,
    lift-off times within 1 us."""
    v0, z0 = 30 / 3.6, 25.0
    bump = IsolatedIrregularity.from_speed(0.05, v0, 0.5)
    z = np.arange(0.0, 60.0, 0.002)
    road = profile_road(z, bump.position((z - z0) / v0), v0, detrend="none")
    model = coupled
    step = default_step_s(road, model)              # the 0.24 ms point spacing: one step per point
    assert step == pytest.approx(0.002 / v0, rel=1e-6)
    ours, reference = run_transient(model, road, 6.0), run_transient(model, Delayed(bump, z0 / v0), 6.0, step)
    for name in ("wheel", "pelvis", "head"):
        peak = np.abs(reference.of_mass("a", name)).max()
        assert np.abs(ours.of_mass("a", name)).max() == pytest.approx(peak, rel=1e-3), name
    assert len(ours.contact_loss[1]) == len(reference.contact_loss[1]) == 2
    np.testing.assert_allclose(ours.contact_loss[1], reference.contact_loss[1], atol=1e-5)


def test_elevation_is_relative_to_the_start_and_detrended():
    z = np.linspace(0, 100, 101)
    e = 3.0 + 0.05 * z + 0.01 * np.sin(z)
    np.testing.assert_allclose(prepared_elevation(z, e, "none"), e - 3.0)
    flat = prepared_elevation(z, e)
    assert flat[0] == 0 and abs(np.polyfit(z, flat, 1)[0]) < 1e-12
    with pytest.raises(ValueError, match="detrend = 'quadratic' is unknown"):
        prepared_elevation(z, e, "quadratic")


def test_profile_command(tmp_path, ridebio_cli):
    z, e, _ = synthesise_profile(density_per_rad(16e-6), 1.0, 300.0, 5.0, 0.05, seed=3)
    path = tmp_path / "road.csv"
    np.savetxt(path, np.column_stack([z, e]), delimiter=",", header="distance_m,elevation_m")
    s = ridebio_cli.json("profile", path, "--speed-kmh", "60", "--model", "half-car", "--out", tmp_path / "out", "--json",
                         timeout=300)
    assert s["roughness"]["paper_class"] == "B" and s["road"]["points"] == len(z)
    assert s["linear"]["rms_acceleration_m_s2"]["rear_pelvis"] == pytest.approx(
        s["linear"]["linear_rms_acceleration_m_s2"]["rear_pelvis"], rel=0.01)         # class B: nearly linear
    assert s["iso2631"]["rear_seat_weighted_rms_m_s2"] > s["iso2631"]["driver_seat_weighted_rms_m_s2"] > 0
    for name in ("histories.nc", "histories.csv", "profile_run.png", "summary.json"):
        assert (tmp_path / "out" / name).stat().st_size > 0
    short = tmp_path / "short.csv"
    short.write_text("0 0\n10 0.01\n")
    p = ridebio_cli("profile", short, "--speed-kmh", "60", timeout=300)
    assert p.returncode == 2 and "allowed more than 4 s" in p.stderr


def test_profile_road_in_a_study_file(tmp_path):
    from exudyn_models.studies.cases import run_case
    from exudyn_models.studies.study_file import StudyFileError, load_study

    z, e, _ = synthesise_profile(density_per_rad(16e-6), 1.0, 200.0, 4.0, 0.1, seed=5)
    np.savetxt(tmp_path / "road.csv", np.column_stack([z, e]), delimiter=",")
    text = ('[model]\nname = "half-car"\n[road]\ntype = "profile"\nfile = "road.csv"\nspeed_kmh = 60.0\n'
            '[output]\nquantities = ["iso2631_rear_seat_weighted_rms_m_s2", "rear_hic15"]\n'
            '[sweep.parameters]\nzeta3 = [0.2, 0.8]\n')
    (tmp_path / "s.toml").write_text(text)
    study = load_study(tmp_path / "s.toml")
    spec = study.cases[0].spec
    assert spec["road"]["elevation_m"] == pytest.approx(list(e)) and spec["run"]["duration_s"] is None
    out = run_case(spec)["scalars"]
    assert set(out) == {"iso2631_rear_seat_weighted_rms_m_s2", "rear_hic15"}
    assert 0.1 < out["iso2631_rear_seat_weighted_rms_m_s2"] < 2.0
    # another profile in the same file is another case
    np.savetxt(tmp_path / "road.csv", np.column_stack([z, 2 * e]), delimiter=",")
    assert load_study(tmp_path / "s.toml").cases[0].case_id != study.cases[0].case_id
    bad = [(text.replace('file = "road.csv"', 'file = "nowhere.csv"'), "road.file: profile file"),
           (text.replace("speed_kmh = 60.0", "speed_kmh = 60.0\nlength_m = 1.0"), "road.length_m is not used by a profile"),
           (text + "[run]\nduration_s = 20.0\n", "run.duration_s = 20.0 is out of range: allowed 4 .. 11.99 s"),
           (text + "[run]\nduration_s = 1.0\n", "run.duration_s = 1.0 is out of range: allowed 4 .. 11.99 s"),
           (text + '[sweep.road]\nfile = ["road.csv", "other.csv"]\n', "sweep.road.file: cannot be swept"),
           (text.replace('"rear_hic15"', '"hic15"'), "output.quantities[1] = 'hic15' is unknown")]
    for variant, message in bad:
        (tmp_path / "s.toml").write_text(variant)
        with pytest.raises(StudyFileError) as err:
            load_study(tmp_path / "s.toml")
        assert message in str(err.value), str(err.value)


def test_linear_comparison_on_a_profile(coupled):
    """The nonlinear run against the linearized model on the same road: on a class A road the
    nonlinearities stay idle (RMS within 1 %); a class D road lifts the tyre off and hits the
    stoppers, and the pelvis RMS departs from linear theory (measured +31 % at 60 km/h, 600 m)."""
    from exudyn_models.analyses.profile_run import linear_comparison
    from exudyn_models.model.linearization import linearized

    v0 = 60 / 3.6
    for level, low, high in ((4e-6, 0.99, 1.01), (256e-6, 1.1, 2.0)):
        z, e, _ = synthesise_profile(density_per_rad(level), 1.0, 600.0, 5.0, 0.05, seed=2)
        road = profile_road(z, e, v0)
        model = coupled
        c = linear_comparison(model, run_transient(model, road, float(road.t_s[-1])))
        ratio = c["rms_acceleration_m_s2"]["pelvis"] / c["linear_rms_acceleration_m_s2"]["pelvis"]
        assert low < ratio < high, (level, ratio)
    # the linear model against its own linearization: the same run
    lin = linearized(model)
    c = linear_comparison(lin, run_transient(lin, road, float(road.t_s[-1])))
    assert c["rms_acceleration_m_s2"]["pelvis"] == pytest.approx(c["linear_rms_acceleration_m_s2"]["pelvis"], rel=1e-6)


def test_a_bom_and_inline_comments_keep_every_row(tmp_path):
    path = tmp_path / "bom.csv"
    path.write_bytes("\ufeff0.0, 0.001  # start\n0.5,0.002 # second\n# a comment line\n1.0,0.0\n".encode("utf-8"))
    z, e = read_profile(path)
    np.testing.assert_array_equal(z, [0.0, 0.5, 1.0])
    np.testing.assert_array_equal(e, [0.001, 0.002, 0.0])
    path.write_bytes("\ufeffdistance_m,elevation_m # header\n0 0 # start\n1 0.5\n".encode("utf-8"))
    z, e = read_profile(path)                                  # the one header line is still allowed
    np.testing.assert_array_equal(z, [0.0, 1.0])


def test_only_regular_files_of_limited_size_are_read(tmp_path, monkeypatch):
    import os

    import exudyn_models.roads.profile as rp

    with pytest.raises(ValueError, match="a directory: allowed a regular text file"):
        read_profile(tmp_path)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="not a regular file"):          # must not block on open()
        read_profile(fifo)
    with pytest.raises(ValueError, match="not a regular file"):
        read_profile("/dev/zero")
    path = tmp_path / "big.csv"
    path.write_text("0 0\n1 0\n2 0\n")
    monkeypatch.setattr(rp, "MAX_PROFILE_BYTES", 8)
    with pytest.raises(ValueError, match=r"12 bytes is out of range: allowed <= 8 bytes \(MAX_PROFILE_BYTES\)"):
        read_profile(path)


def test_a_profile_run_from_arrays_or_a_file_is_the_same_run(coupled, tmp_path):
    """:func:`run_profile` takes a file or its arrays; its ISO 2631-1 values are those a study
    case over the same profile gives (one reduction, :func:`profile_comfort`)."""
    from exudyn_models.analyses.profile_run import plan_profile_run, run_profile
    from exudyn_models.studies.cases import DEFAULT_SPEC, run_case

    z, e, _ = synthesise_profile(density_per_rad(16e-6), 1.0, 150.0, 4.0, 0.1, seed=7)
    path = tmp_path / "road.csv"
    np.savetxt(path, np.column_stack([z, e]), delimiter=",")
    model = coupled
    from_file = plan_profile_run(path, 60.0, model)
    from_arrays = plan_profile_run(read_profile(path), 60.0, model)
    assert from_arrays.file is None and from_file.file == path
    assert from_arrays.road.x_m == from_file.road.x_m and from_arrays.steps == from_file.steps
    run = run_profile(from_file)
    assert run.summary["road"]["points"] == len(z) and run.summary["roughness"]["paper_class"] in "ABC"
    spec = copy.deepcopy(DEFAULT_SPEC)
    spec["road"] = {"type": "profile", "distance_m": list(z), "elevation_m": list(e), "speed_kmh": 60.0}
    spec["run"]["duration_s"] = None
    case = run_case(spec)
    assert case["scalars"]["iso2631_seat_weighted_rms_m_s2"] == pytest.approx(
        run.summary["iso2631"]["seat_weighted_rms_m_s2"], rel=1e-9)


def test_elevations_evidently_not_in_metres_are_refused():
    """A class B road in mm or cm is 1000 or 100 times steeper than any street: refused with the
    factor to give; a long hilly road (30 m over 5 km) and short steep cobbles stay metres."""
    from exudyn_models.roads.profile import elevation_in_metres

    z, e, _ = synthesise_profile(density_per_rad(16e-6), 1.0, 300.0, 5.0, 0.05, seed=3)
    np.testing.assert_array_equal(elevation_in_metres(z, e), e)
    for factor in (1e3, 1e2):
        with pytest.raises(ValueError, match=r"^road\.csv: elevation range .* m over 299.9 m of road.*millimetres.*"
                                             r"--elevation-scale 0\.001"):
            elevation_in_metres(z, factor * e, source="road.csv")
    np.testing.assert_allclose(elevation_in_metres(z, 1e3 * e, 0.001), e, rtol=1e-12)
    np.testing.assert_array_equal(elevation_in_metres(z, 1e3 * e, 1), 1e3 * e)       # taken as metres anyway
    hill = np.linspace(0.0, 5000.0, 5001)
    assert elevation_in_metres(hill, 30.0 * np.sin(np.pi * hill / 5000.0) + e[0]).max() == pytest.approx(30.0 + e[0])
    cobbles = np.arange(0.0, 20.0, 0.002)
    elevation_in_metres(cobbles, 0.01 * np.abs(np.sin(np.pi * cobbles / 0.02)))
    with pytest.raises(ValueError, match="elevation_scale = -1 is out of range"):
        elevation_in_metres(z, e, -1)


def test_a_scale_that_makes_elevations_impossible_is_refused():
    """--elevation-scale 1e308 overflowed to inf elevations and ran on; 1e6 made a 7500-km road."""
    import numpy as np

    from exudyn_models.roads.profile import MAX_ELEVATION_M, elevation_in_metres

    z = np.arange(0.0, 100.0, 0.1)
    e = 0.01 * np.sin(z)
    for scale in (1e308, 1e7):
        with pytest.raises(ValueError, match=r"elevation_scale = .* makes elevations up to .*allowed a scale"):
            elevation_in_metres(z, e, scale)
    assert np.max(np.abs(elevation_in_metres(z, 1e3 * e, 0.001))) < MAX_ELEVATION_M


def test_heights_no_road_can_have_are_refused_with_their_line(tmp_path):
    """A damaged file's 1e41 m (which ran into a solver failure blamed on the step) is refused
    when read, naming its line; a smooth file whose values are no metres (20 km) is refused too."""
    damaged = tmp_path / "damaged.csv"
    damaged.write_text("distance,elevation\n0,0\n1,0.01\n2,1e41\n3,0\n")
    with pytest.raises(FileError, match=r"damaged.csv, line 4: '2,1e41': an elevation of 1e\+41 is out of range"):
        read_profile(damaged)
    high = tmp_path / "high.csv"
    high.write_text("".join(f"{0.5 * i} {20000 + 1e-3 * (i % 7)}\n" for i in range(400)))
    distance, elevation = read_profile(high)
    with pytest.raises(InputError, match=r"elevations up to 2e\+04 m: allowed within \+-10000 m as metres"):
        elevation_in_metres(distance, elevation, source=str(high))
    assert np.ptp(elevation_in_metres(distance, elevation, elevation_scale=0.001)) < 1e-5
