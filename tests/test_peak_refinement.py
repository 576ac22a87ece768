"""Peaks next to a contact switch or a stopper impact, refined (``run_transient(refine_peaks=True)``,
the path of every transient case and of ``ridebio bump``): the grid intervals around such a peak
are integrated again at a finer step, so that the 1 % promised on peaks holds at the default step.

The reference is independent of Exudyn: scipy's LSODA at rtol 1e-10 on the model's equations,
its dense output evaluated every 25 us (the kink is found to within 12.5 us). It uses the
small-angle kinematics of the car body where Exudyn rotates it exactly, a step-independent
difference of at most 0.26 % on the sprung masses' peaks (docs/accuracy-performance.md)."""
from __future__ import annotations

import numpy as np
import pytest

import exudyn_models.analyses.transient as transient
from exudyn_models.analyses.accuracy import errors_against
from exudyn_models.analyses.scipy_reference import integrate_with_scipy
from exudyn_models.analyses.transient import REFINED_SUBSTEPS, run_transient
from exudyn_models.model.parameters import FULL_CAR_DEFAULTS, HALF_CAR_DEFAULTS, PAPER_DEFAULTS
from exudyn_models.model.registry import coupled_model, full_car_model, half_car_model
from exudyn_models.roads.inputs import IsolatedIrregularity, TwoTrackRoad
from postprocess.measures.summary import transient_summary


@pytest.fixture(scope="module")
def stopper_case():
    """The bilinear full car over a 10 cm, 0.5 m bump at 40 km/h on both tracks: its body's roll
    acceleration peaks on the kink where the rear-right suspension meets its compression stopper."""
    model = full_car_model(PAPER_DEFAULTS.replace(damper="bilinear"), FULL_CAR_DEFAULTS)
    bump = IsolatedIrregularity.from_speed(0.1, 40 / 3.6, 0.5)
    road = TwoTrackRoad(bump, bump)
    reference = integrate_with_scipy(model, road, 1.5, 2.5e-5, rtol=1e-10, atol=1e-13)
    return model, road, np.abs(reference.a).max(axis=0)


def test_a_peak_on_a_stopper_kink_is_within_1_percent_at_the_default_step(stopper_case):
    model, road, reference = stopper_case
    plain = run_transient(model, road, 1.5)
    refined = run_transient(model, road, 1.5, refine_peaks=True)
    roll = model.mass_index("body_roll")
    sprung = [i for i, m in enumerate(model.mass_names) if not m.endswith("wheel")]
    assert plain.settings["step_s"] == refined.settings["step_s"] == 5e-4
    assert np.abs(plain.a[:, roll]).max() / reference[roll] - 1 < -0.01           # the grid misses it: -1.5 %
    error = refined.peak_abs_a / reference - 1
    assert np.all(np.abs(error[sprung]) < 0.01), dict(zip(model.mass_names, error))
    assert abs(error[roll]) < 0.005                                                  # measured -0.27 %
    summary = transient_summary(refined)
    assert summary["peak_abs_acceleration_m_s2"]["body_roll"] == refined.peak_abs_a[roll]
    assert summary["warnings"] == [] and refined.settings["solver_reduced_steps"] == 0
    assert 0 < refined.settings["refined_steps"] <= 20
    np.testing.assert_allclose(np.diff(refined.t), 5e-4, rtol=1e-9)                # the grid stays uniform


def test_the_refined_run_keeps_the_grid_s_samples_and_finds_the_peak_between_them(stopper_case):
    """The refined peak lies between the grid's samples, above the grid's largest."""
    model, road, _ = stopper_case
    refined = run_transient(model, road, 1.5, refine_peaks=True)
    roll = model.mass_index("body_roll")
    assert refined.peak_abs_a[roll] > np.abs(refined.a[:, roll]).max()
    assert np.all(refined.peak_abs_a >= np.abs(refined.a).max(axis=0))
    assert REFINED_SUBSTEPS == 8


def test_a_run_without_a_switch_at_a_peak_is_not_run_again(coupled):
    """A 2 cm, 1 Hz bump: no contact opens and no stopper is reached; nothing is refined."""
    result = run_transient(coupled, IsolatedIrregularity(0.02, 1.0), 2.0, refine_peaks=True)
    assert "refined_steps" not in result.settings and result.peak_abs_a is None


def test_a_run_read_in_pieces_is_refined_as_the_whole_run_is(stopper_case, monkeypatch):
    """The same run in pieces of 700 steps (a long drive's path): the same windows refined, the
    same peaks and histories as the run in one piece (one integration through either way)."""
    model, road, _ = stopper_case
    whole = run_transient(model, road, 1.5, refine_peaks=True)
    monkeypatch.setattr(transient, "PIECE_STEPS", 700)
    pieces = run_transient(model, road, 1.5, refine_peaks=True)
    assert pieces.settings["pieces"] == 5 and "pieces" not in whole.settings
    assert pieces.settings["refined_steps"] == whole.settings["refined_steps"] > 0
    assert pieces.settings["integrated_steps"] == whole.settings["integrated_steps"]
    np.testing.assert_allclose(pieces.peak_abs_a, whole.peak_abs_a, rtol=1e-5)
    scale = np.abs(whole.a).max(axis=0)
    assert np.all(np.abs(pieces.a - whole.a).max(axis=0) <= 1e-3 * scale)


def _worst_cases():
    """The worst case of each model in the step-convergence study (docs/accuracy-performance.md),
    3 s as there: (model, road)."""
    constant, bilinear = PAPER_DEFAULTS, PAPER_DEFAULTS.replace(damper="bilinear")
    pothole_60 = IsolatedIrregularity.from_speed(0.1, 60 / 3.6, 0.5, np.pi)
    yield "coupled, 14 cm pothole at 10 Hz, bilinear", coupled_model(bilinear), IsolatedIrregularity(0.14, 10.0, np.pi)
    yield ("half car, 10 cm bump at 40 km/h, bilinear", half_car_model(bilinear, HALF_CAR_DEFAULTS),
           IsolatedIrregularity.from_speed(0.1, 40 / 3.6, 0.5))
    yield ("full car, 10 cm pothole at 60 km/h, both tracks, constant", full_car_model(constant, FULL_CAR_DEFAULTS),
           TwoTrackRoad(pothole_60, pothole_60))


@pytest.mark.parametrize("label, model, road", list(_worst_cases()), ids=lambda v: v if isinstance(v, str) else "")
def test_every_sprung_peak_and_contact_edge_holds_against_scipy_at_the_default_step(label, model, road):
    """At the default step, refined, against LSODA (rtol 1e-10, small-angle kinematics): every
    peak but the wheels' within 1 % (measured worst 0.44, 0.32, 0.51 %) and every contact-loss
    interval edge within 1 ms."""
    result = run_transient(model, road, 3.0, refine_peaks=True)
    reference = integrate_with_scipy(model, road, 3.0, 6.25e-5, rtol=1e-10, atol=1e-13)
    err = errors_against(result, reference)
    assert result.settings["step_s"] == 5e-4
    sprung = {n: err[f"peak_{n}_rel"] for n in model.mass_names if n not in model.wheel_coordinates()}
    assert max(sprung.values()) < 0.01, sprung
    edges = {k: v for k, v in err.items() if k.endswith("_time_s")}
    assert edges and max(edges.values()) < 1e-3, edges
