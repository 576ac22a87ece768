"""The start of a random-road sample: the fade-in ``ramp_s`` and seat separation.

``ramp_s = 0`` applies eq. (12) abruptly at t = 0 to the model at static equilibrium and at
rest; the default (2 s) leaves the spec, and so every case id, as it was without the option.
"""
import json
import math

import numpy as np
import pytest

from exudyn_models.analyses.random_ensemble import (
    check_random_road,
    ensemble_summary,
    ramp_in,
    road_sg_ref,
    run_sample,
    sample_record,
    sample_road,
)
from exudyn_models.analyses.transient import run_transient
from exudyn_models.model.parameters import ParameterError
from exudyn_models.model.statics import static_equilibrium
from exudyn_models.roads.inputs import TabulatedRoad
from exudyn_models.roads.random import harmonic_amplitudes, synthesise_profile
from exudyn_models.studies.analysis_types.random_road import RandomRoadCase, ensemble_cases
from exudyn_models.studies.cases import run_case
from exudyn_models.studies.engine import run_study
from exudyn_models.studies.study_file import load_study
from ridebio.cli import main

ROAD = {"road_class": "C", "speed_kmh": 20.0, "length_m": 125.0, "f_max_hz": 25.0}
"""A short, rough sample: 22.5 s at 20 km/h, just long enough for the statistics."""


def test_abrupt_start_gives_the_series_value_at_t0_on_a_model_at_rest():
    road = {**ROAD, "ramp_s": 0}
    t, x, harmonics = sample_road(road, seed=7)
    x_g0 = float(np.sum(harmonics[:, 2] * np.sin(harmonics[:, 3])))      # sum s_n sin(phi_n), eq. (12) at t = 0
    assert t[0] == 0.0
    assert x[0] == pytest.approx(x_g0, rel=1e-12, abs=1e-15)
    assert abs(x_g0) > 1e-3
    model = RandomRoadCase(road, 0, 7).model()
    res, _ = run_sample(model, road, 7)
    assert res.x_base[0] == pytest.approx(x_g0, rel=1e-12, abs=1e-15)
    np.testing.assert_array_equal(res.x[0], static_equilibrium(model).x)
    np.testing.assert_array_equal(res.v[0], 0.0)


def test_default_ramp_starts_level_and_keeps_the_case_ids():
    t, x, _ = sample_road(ROAD, seed=7)
    assert x[0] == 0.0
    t2, x2, _ = sample_road({**ROAD, "ramp_s": 2.0}, seed=7)
    np.testing.assert_array_equal(x, x2)
    plain = ensemble_cases("coupled", ROAD, 3, 5)
    explicit = ensemble_cases("coupled", {**ROAD, "ramp_s": 2.0}, 3, 5)
    assert [c.case_id for c in plain] == [c.case_id for c in explicit]
    assert all("ramp_s" not in c.spec["road"] for c in explicit)
    assert RandomRoadCase({**ROAD, "ramp_s": 2.0}, 0, 1).to_dict() == RandomRoadCase(dict(ROAD), 0, 1).to_dict()
    abrupt = ensemble_cases("coupled", {**ROAD, "ramp_s": 0.0}, 3, 5)
    assert abrupt[0].spec["road"]["ramp_s"] == 0.0
    assert abrupt[0].case_id != plain[0].case_id


def test_ramp_s_a_parameter_between_zero_and_the_free_length():
    check_random_road({**ROAD, "ramp_s": 0})
    check_random_road({**ROAD, "ramp_s": 5.5, "discard_s": 5.5})      # the fade-in left out
    for bad in (-0.1, math.nan, math.inf, 10.0, "2"):
        with pytest.raises(ParameterError, match=r"road\.ramp_s = .* is out of range: allowed a finite number >= 0 "
                                                 r"and below 6\.116 s"):
            check_random_road({**ROAD, "ramp_s": bad})


def test_ramp_s_in_study_file_and_cli(tmp_path, capsys):
    study = tmp_path / "study.toml"
    study.write_text('[study]\nanalysis = "random-road"\n[road]\nroad_class = "C"\nspeed_kmh = 20.0\nlength_m = 125.0\n'
                     'f_max_hz = 25.0\nramp_s = -1.0\n[ensemble]\nsamples = 2\n')
    with pytest.raises(Exception, match=r"road\.ramp_s: ramp_s = -1\.0 is out of range: allowed a finite number >= 0"):
        load_study(study)
    with pytest.raises(SystemExit):
        main(["random", "--road-class", "C", "--speed-kmh", "20", "--length", "125", "--ramp-s", "-1"])
    assert "--ramp-s = -1 is out of range" in capsys.readouterr().err
    assert main(["random", "--road-class", "C", "--speed-kmh", "20", "--length", "125", "--ramp-s", "10"]) != 0
    assert "road.ramp_s = 10.0 is out of range" in capsys.readouterr().err


def _constructed_run(phases_of):
    """A class C sample at 20 km/h, L = 125 m, with phases chosen, started abruptly (ramp_s = 0)."""
    model = RandomRoadCase(ROAD, 0, 0).model()
    sg, v0 = road_sg_ref(ROAD), ROAD["speed_kmh"] / 3.6
    n, s, _ = harmonic_amplitudes(sg, ROAD["length_m"], v0, ROAD["f_max_hz"])
    t, x, _ = synthesise_profile(sg, v0, ROAD["length_m"], ROAD["f_max_hz"], 0.001, phases=phases_of(n))
    road = TabulatedRoad(tuple(t), tuple(ramp_in(t, x, 0.0)), "constructed sample", v0)
    seat = model.contact_elements()["seat_separation"]
    res = run_transient(model, road, 2.0, 0.001)
    return float(np.sum(s * np.sin(phases_of(n)))), x[0], res.contact_loss[seat]


def test_a_large_positive_start_throws_the_pelvis_off_its_seat():
    x_g0, x0, loss = _constructed_run(lambda n: np.full(len(n), np.pi / 2))     # every sin(phi_n) = 1
    assert x0 == pytest.approx(x_g0) and x_g0 > 0.15
    assert loss and loss[0][0] < 0.5                                          # separates within the first 0.5 s
    x_g0, x0, loss = _constructed_run(lambda n: np.zeros(len(n)))               # sum s_n sin(phi_n) = 0
    assert abs(x0) < 1e-12 and x_g0 == 0.0
    assert loss == []


def test_seat_separation_counted_in_the_ensemble_summary(tmp_path, capsys):
    road = {"road_class": "D", "speed_kmh": 20.0, "length_m": 125.0, "f_max_hz": 25.0, "ramp_s": 0}
    cases = ensemble_cases("coupled", road, 4, 0)
    run_study(cases, tmp_path, run_case, workers=1, progress=False)
    model = RandomRoadCase.from_dict(cases[0].spec).model()
    ensemble = ensemble_summary(cases, tmp_path, model, road)
    seat = model.contact_elements()["seat_separation"]
    expected = [c.spec["sample"]["index"] for c in cases
                if sample_record(model, run_sample(model, road, c.spec["sample"]["seed"])[0], 0)["scalars"][
                    f"contact_loss_{seat}_s"] > 0]
    counts = ensemble.seat_separation_counts()
    assert counts == {"seat_separation_samples": len(expected), "seat_separation_sample_indices": expected}
    assert counts["seat_separation_samples"] >= 1
    out = tmp_path / "cli"
    assert main(["random", "--road-class", "D", "--speed-kmh", "20", "--length", "125", "--samples", "4",
                 "--ramp-s", "0", "--workers", "1", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["road"]["ramp_s"] == 0
    assert {k: summary[k] for k in counts} == counts
    saved = json.loads((out / "ensemble.json").read_text())
    assert saved["seat_separation_sample_indices"] == expected
    assert "large_amplitude_samples" in saved


def test_a_fade_in_longer_than_the_discarded_start_is_refused(tmp_path, ridebio_cli):
    """``--ramp-s 12`` with the default ``--discard-s 5`` counted 7 s of fade-in into the
    statistics (seat RMS 0.769 against 0.815 m/s^2 with ``--discard-s 12``); now it is refused,
    and a discard of at least the ramp, or 0 (the whole record, asked for), is taken."""
    p = ridebio_cli("random", "--road-class", "C", "--speed-kmh", "60", "--dry-run", "--ramp-s", "12")
    assert p.returncode == 2
    assert "road.discard_s = 5 s (the default) is out of range: allowed >= ramp_s = 12 s, or 0" in p.stderr
    road = {"road_class": "C", "speed_kmh": 60.0, "length_m": 2000.0, "f_max_hz": 25.0, "ramp_s": 12.0}
    with pytest.raises(ParameterError, match="discard_s = 8 s is out of range"):
        check_random_road({**road, "discard_s": 8.0})
    for discard in (12.0, 0.0):
        check_random_road({**road, "discard_s": discard})
    study = tmp_path / "study.toml"
    study.write_text('[study]\nanalysis = "random-road"\n[road]\nroad_class = "C"\nspeed_kmh = 60.0\n'
                     'length_m = 1000.0\nf_max_hz = 25.0\nramp_s = 6.0\n[ensemble]\nsamples = 2\n')
    with pytest.raises(Exception, match=r"road.discard_s = 5 s \(the default\) is out of range"):
        load_study(study)
