"""The road-start study: start variables, the deciding threshold, the
statistics' start ``discard_s``, per-band ratios, and the study end to end on a few samples."""
import json
import math

import numpy as np
import pytest

from exudyn_models.analyses.ensemble_bands import band_ratios
from exudyn_models.analyses.random_ensemble import (
    DISCARD_S,
    check_random_road,
    road_sg_ref,
    run_sample,
    sample_record,
    sample_road,
    sample_seeds,
)
from exudyn_models.analyses.road_start import (
    best_threshold,
    best_two_sided,
    separation_details,
    start_conditions,
    start_spread,
    tyre_force_jump_N,
)
from exudyn_models.model.parameters import PAPER_DEFAULTS, ParameterError
from exudyn_models.model.statics import static_equilibrium
from exudyn_models.studies.analysis_types.random_road import RandomRoadCase, ensemble_cases
from ridebio.cli import main

ROAD = {"road_class": "C", "speed_kmh": 60.0, "length_m": 400.0, "f_max_hz": 25.0}
"""The shortest class C sample at 60 km/h the statistics allow (24 s)."""


def test_tyre_force_jump_is_eq_2_at_the_jumped_road():
    """Eq. (2) by hand: in contact the jump is k1 x_g(0) + c1 x_g'(0); a road dropping by more than
    the tyre's static deflection leaves it with no force (the jump is minus the static force)."""
    model = RandomRoadCase(ROAD, 0, 0).model()
    k1, c1 = PAPER_DEFAULTS.k1, PAPER_DEFAULTS.c1
    for x0, v0 in ((0.05, 0.3), (0.01, -0.2), (-0.005, 0.1)):
        assert tyre_force_jump_N(model, x0, v0) == pytest.approx(k1 * x0 + c1 * v0, rel=1e-9)
    tyre = next(i for i, e in enumerate(model.elements) if e.role == "tyre")
    static = abs(static_equilibrium(model).F[tyre])              # the car's weight on the tyre
    assert static == pytest.approx(abs(np.sum(model.weights_N)), rel=1e-9)
    drop = tyre_force_jump_N(model, -1.0, 0.0)
    assert drop == pytest.approx(-static, rel=1e-12)
    assert tyre_force_jump_N(model, -2.0, 0.0) == pytest.approx(drop, rel=1e-12)


def test_start_spread_is_the_spread_over_the_phases():
    """x_g(0) and x_g'(0) over 400 seeds against sqrt(sum s_n^2 / 2) and sqrt(sum (s_n omega_n)^2 / 2):
    the sample standard deviation of 400 Gaussian draws is within 10 % (7 standard errors)."""
    seeds = sample_seeds(11, 400)
    starts = np.array([start_conditions(sample_road({**ROAD, "ramp_s": 0.0}, s)[2]) for s in seeds])
    sx, sv = start_spread(road_sg_ref(ROAD), ROAD["length_m"], ROAD["speed_kmh"] / 3.6, ROAD["f_max_hz"])
    assert np.std(starts[:, 0]) == pytest.approx(sx, rel=0.1)
    assert np.std(starts[:, 1]) == pytest.approx(sv, rel=0.1)
    assert abs(np.mean(starts[:, 0])) < 4 * sx / math.sqrt(400)
    # x_g(0) is the road table's first value under an abrupt start
    t, x, h = sample_road({**ROAD, "ramp_s": 0.0}, seeds[0])
    assert start_conditions(h)[0] == pytest.approx(x[0], rel=1e-12)
    assert start_conditions(h)[1] == pytest.approx((x[1] - x[-1]) / (2 * (t[1] - t[0])), rel=2e-2)  # periodic road


def test_best_threshold_finds_the_cut_with_fewest_errors():
    values = [0.01, 0.02, 0.05, 0.08, 0.09, 0.12]
    assert best_threshold(values, [0, 0, 0, 1, 1, 1]) == {"threshold": pytest.approx(0.065), "direction": ">",
                                                          "errors": 0, "samples": 6, "thrown": 3}
    r = best_threshold(values, [1, 1, 0, 0, 0, 0])
    assert r["direction"] == "<" and r["errors"] == 0 and r["threshold"] == pytest.approx(0.035)
    assert best_threshold(values, [0, 0, 1, 0, 1, 1])["errors"] == 1


def test_two_sided_rule_by_hand():
    values = [-0.2, -0.15, -0.05, 0.0, 0.03, 0.08, 0.1]
    r = best_two_sided(values, [1, 1, 0, 0, 0, 1, 1])
    assert (r["lower"], r["upper"], r["errors"]) == (pytest.approx(-0.1), pytest.approx(0.055), 0)
    r = best_two_sided(values, [0, 0, 0, 0, 0, 1, 1])              # one side only: the lower limit below all
    assert r["errors"] == 0 and r["lower"] < -0.2 and r["upper"] == pytest.approx(0.055)
    assert best_two_sided(values, [0, 1, 0, 0, 0, 1, 0])["errors"] == 2


def test_band_ratios_by_hand():
    f = np.linspace(0, 30, 301)
    linear = {"pelvis": 1.0 + f}
    mean = {"pelvis": np.where(f < 2, 1.1, 1.0) * linear["pelvis"]}
    r = band_ratios(f, mean, linear, {"pelvis": mean["pelvis"]})["pelvis"]
    assert r["0.5-2 Hz"]["median"] == pytest.approx(1.1)
    assert 1.0 < r["0.5-2 Hz"]["power"] <= 1.1 and r["2-8 Hz"]["power"] == pytest.approx(1.0)
    assert r["0.5-2 Hz"]["power_welch"] == pytest.approx(1.0) and r["8-25 Hz"]["median"] == pytest.approx(1.0)


def test_discard_s_default_keeps_case_ids_and_zero_keeps_the_whole_record():
    plain = ensemble_cases("coupled", ROAD, 2, 3)
    assert [c.case_id for c in plain] == [c.case_id for c in ensemble_cases("coupled", {**ROAD, "discard_s": DISCARD_S}, 2, 3)]
    whole = ensemble_cases("coupled", {**ROAD, "discard_s": 0.0}, 2, 3)
    assert whole[0].spec["road"]["discard_s"] == 0.0 and whole[0].case_id != plain[0].case_id
    for bad in (-1.0, math.nan, math.inf, "5"):
        with pytest.raises(ParameterError, match=r"road\.discard_s = .* is out of range"):
            check_random_road({**ROAD, "discard_s": bad})
    with pytest.raises(ValueError, match="discard_s = 9 s and two Welch segments"):
        check_random_road({**ROAD, "discard_s": 9.0})
    road = {**ROAD, "ramp_s": 0.0}
    model = RandomRoadCase(road, 0, 0).model()
    res, _ = run_sample(model, road, sample_seeds(3, 1)[0])
    i = model.mass_names.index("pelvis")
    for discard in (0.0, DISCARD_S):
        rms = sample_record(model, res, 0, discard)["scalars"]["rms_acceleration_pelvis_m_s2"]
        assert rms == pytest.approx(np.sqrt(np.mean(res.a[res.t >= discard, i] ** 2)), rel=1e-12)


def test_separation_details_of_a_thrown_sample():
    """The seed with the largest x_g(0) of 100 (about 2.5 standard deviations, 1000-m samples) throws
    the pelvis at the start; the same road faded in does not."""
    road = {**ROAD, "length_m": 1000.0}
    seeds = sample_seeds(5, 100)
    x0 = [start_conditions(sample_road({**road, "ramp_s": 0.0}, s)[2])[0] for s in seeds]
    seed = seeds[int(np.argmax(x0))]
    assert max(x0) > 0.1
    model = RandomRoadCase(road, 0, 0).model()
    thrown, _ = run_sample(model, {**road, "ramp_s": 0.0}, seed)
    faded, _ = run_sample(model, road, seed)
    assert math.isnan(separation_details(model, thrown).excessive_until_s)
    d = separation_details(model, thrown, faded)
    assert d.separations >= 1 and 0 < d.first_separation_s < 1.0 and d.separation_total_s > 0
    assert d.first_separation_s < d.last_separation_end_s < d.excessive_until_s < 40.0
    calm = separation_details(model, faded, faded)
    assert calm.separations == 0 and math.isnan(calm.first_separation_s) and calm.excessive_until_s == 0.0


def test_road_start_cli_plan_and_refusals(capsys, tmp_path):
    x = str(tmp_path / "x")
    assert main(["road-start", "--out", x, "--dry-run", "--json", "--samples", "5"]) == 0
    plan = json.loads(capsys.readouterr().out)
    assert plan["ensembles"] == 17 and plan["cases"] == 85 and "C_60_abrupt_constant_L2000" in plan["labels"]
    assert main(["road-start", "--out", x, "--dry-run", "--json", "--dampers", "constant", "--lengths",
                 "--no-whole-record"]) == 0
    assert json.loads(capsys.readouterr().out)["ensembles"] == 6
    with pytest.raises(SystemExit):
        main(["road-start", "--out", x, "--samples", "0"])
    with pytest.raises(SystemExit):
        main(["road-start", "--out", x, "--lengths", "-5"])
    assert main(["road-start", "--out", x, "--dry-run", "--lengths", "100"]) != 0
    assert "length_m = 100.0 is out of range" in capsys.readouterr().err
    # the samples per ensemble are bounded, and the message's option exists
    assert main(["road-start", "--out", x, "--dry-run", "--samples", "12", "--max-cases", "10"]) != 0
    err = capsys.readouterr().err
    assert "samples = 12 (cases of the ensemble) is out of range: allowed <= 10; set --max-cases" in err
    assert main(["road-start", "--out", x, "--dry-run", "--json", "--samples", "12", "--max-cases", "12",
                 "--dampers", "constant", "--lengths", "--no-whole-record"]) == 0
    assert json.loads(capsys.readouterr().out)["cases"] == 6 * 12


def test_road_start_study_end_to_end(tmp_path):
    from ridebio.paper.road_start import run_road_start
    from ridebio.paper.road_start_report import section33_road_start

    n = run_road_start(tmp_path, samples=2, dampers=("constant",), lengths=(), whole_record=False, workers=1,
                       progress=False)
    assert set(n["ensembles"]) == {f"{r}_{s}_constant" for r in ("C_60", "BC_120", "A_120") for s in ("ramp", "abrupt")}
    for name in ("road_start.json", "road_start.md", "road_start_samples.csv", "road_start_scatter.png"):
        assert (tmp_path / name).stat().st_size > 0
    e = n["ensembles"]["C_60_abrupt_constant"]
    assert e["samples"] == 2 and set(e["band_ratios"]["pelvis"]) == {"0.5-2 Hz", "2-8 Hz", "8-25 Hz"}
    assert "| class C, 60 km/h | 22 of 300 |" in (tmp_path / "road_start.md").read_text()
    assert "22 of 300" in section33_road_start(n) and "not run" in section33_road_start(None)
    rows = (tmp_path / "road_start_samples.csv").read_text().splitlines()
    assert len(rows) == 1 + 12 and rows[0].startswith("ensemble,sample,seed,x_g0_m,v_g0_m_s")
