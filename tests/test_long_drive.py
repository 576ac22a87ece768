"""Long drives in bounded memory: a run integrated and reduced piece by piece
(:func:`~exudyn_models.analyses.transient.transient_pieces`) reports what the whole history gives.

The references are independent of the streaming code: the whole history of the same integration,
joined, reduced by the whole-record functions (and those are checked against the implementations
before pieces existed, byte for byte, by tests/test_reduction_versions.py)."""
from __future__ import annotations

import re

import numpy as np
import pytest

import exudyn_models.analyses.transient as transient
import exudyn_models.roads.sampled as sampled
from exudyn_models.analyses.profile_run import RAMP_S, linear_comparison, plan_profile_run, run_profile
from exudyn_models.analyses.transient import run_transient, transient_pieces
from exudyn_models.model.registry import build_model
from exudyn_models.roads.inputs import IsolatedIrregularity
from exudyn_models.roads.profile import profile_road
from exudyn_models.roads.random import density_per_rad, synthesise_profile
from postprocess.iso2631.part1 import comfort_scalars
from postprocess.measures.summary import transient_summary

V0 = 60 / 3.6


def _rough_profile(length_m: float, two_tracks: bool, seed: int = 3):
    """A class D road (eq. (12)), rough enough to lift the tyres and reach the stoppers."""
    z, left, _ = synthesise_profile(density_per_rad(256e-6), 1.0, length_m, 5.0, 0.05, seed=seed)
    if not two_tracks:
        return z, left
    _, right, _ = synthesise_profile(density_per_rad(256e-6), 1.0, length_m, 5.0, 0.05, seed=seed + 1)
    return z, np.column_stack([left, right])


def _assert_same(streamed, whole, path="", rel=1e-9):
    """Every number of ``streamed`` equals ``whole`` to ``rel`` (lists, dicts, strings exactly)."""
    if isinstance(whole, dict):
        assert set(streamed) == set(whole), path
        for key in whole:
            _assert_same(streamed[key], whole[key], f"{path}.{key}", rel)
    elif isinstance(whole, (list, tuple)):
        assert len(streamed) == len(whole), path
        for i, (s, w) in enumerate(zip(streamed, whole)):
            _assert_same(s, w, f"{path}[{i}]", rel)
    elif isinstance(whole, float):
        assert streamed == pytest.approx(whole, rel=rel, abs=1e-12), path
    else:
        assert streamed == whole, path


@pytest.mark.parametrize("name", ["coupled", "full-car"])
def test_a_drive_read_in_pieces_reports_the_numbers_of_its_whole_history(name, monkeypatch):
    """12 s of a class D road in pieces of 2.5 s: the summary (peaks, HIC15, contact-loss intervals,
    stopper times, warnings), ISO 2631-1 at every seat and the RMS against the linearized model,
    all read piece by piece, equal the whole-history reductions of the same integration to 1e-9.
    Both integrate the drive again with the peaks at a switch refined, in pieces."""
    model = build_model(name)
    distance, elevation = _rough_profile(200.0, name == "full-car")
    monkeypatch.setattr(transient, "PIECE_STEPS", 5000)
    plan = plan_profile_run((distance, elevation), 60.0, model)
    assert plan.steps > 4 * transient.PIECE_STEPS
    streamed = run_profile(plan)
    whole = run_transient(model, plan.road, plan.duration_s, plan.step_s, comfort=True, refine_peaks=True)
    assert whole.settings["pieces"] == streamed.summary["settings"]["pieces"] == 5
    # on this road a full-car peak sits at a switch (refined: 4 steps), none of the coupled model's does
    assert whole.settings.get("refined_steps", 0) > 0 if name == "full-car" else "refined_steps" not in whole.settings
    np.testing.assert_array_equal(streamed.result.a, whole.a)          # every sample kept: the same samples
    reference = transient_summary(whole)
    assert reference["tyre_liftoff_s" if name == "coupled" else "axles"]      # the contacts do switch
    own = ("road", "warnings", "settings")            # a profile run's own road, its profile's warnings first
    _assert_same({k: v for k, v in streamed.summary.items() if k in reference and k not in own},
                 {k: v for k, v in reference.items() if k not in own})
    assert streamed.summary["warnings"][-len(reference["warnings"]) or len(streamed.summary["warnings"]):] == \
        reference["warnings"]
    no_wall = lambda settings: {k: v for k, v in settings.items() if k != "wall_time_s"}     # noqa: E731
    assert no_wall(streamed.summary["settings"]) == no_wall(reference["settings"])
    _assert_same(streamed.summary["iso2631"], {k.removeprefix("iso2631_"): v
                                               for k, v in comfort_scalars(model, whole, RAMP_S).items()})
    monkeypatch.setattr(transient, "PIECE_STEPS", 10 ** 9)              # the linearized run whole, in one piece
    linear = linear_comparison(model, whole)
    assert streamed.summary["linear"]["rms_acceleration_m_s2"] == pytest.approx(linear["rms_acceleration_m_s2"],
                                                                                 rel=1e-9)
    assert streamed.summary["linear"]["linear_rms_acceleration_m_s2"] == pytest.approx(
        linear["linear_rms_acceleration_m_s2"], rel=1e-6)               # one integration in pieces, one through


@pytest.mark.parametrize("name", ["coupled", "full-car"])
def test_pieces_are_one_integration_through(name, monkeypatch):
    """The pieces continue one solver (its sensors emptied between them), not a restart: against
    the run in one piece, every peak within 1e-5 and every history within 1e-3 of its largest value.
    The two differ at Newton's tolerance (1e-6 of the residual; a piece starts with a fresh
    Jacobian): measured on this class D road, peaks 3.1e-6 (coupled); a restart from the end state
    instead moved the full car's seats by 0.4 m/s^2 (Exudyn's initial accelerations of a moving
    3D body)."""
    model = build_model(name)
    distance, elevation = _rough_profile(120.0, name == "full-car")
    road = profile_road(distance, elevation, V0)
    one = run_transient(model, road, 6.0)
    monkeypatch.setattr(transient, "PIECE_STEPS", 2500)
    pieces = run_transient(model, road, 6.0)
    assert pieces.settings["pieces"] == 5 and np.array_equal(one.t, pieces.t)
    np.testing.assert_allclose(np.abs(pieces.a).max(axis=0), np.abs(one.a).max(axis=0), rtol=1e-5)
    for q in ("x", "v", "a", "F"):
        scale = np.abs(getattr(one, q)).max(axis=0)
        assert np.all(np.abs(getattr(pieces, q) - getattr(one, q)).max(axis=0) <= 1e-3 * scale + 1e-12), q


def test_the_road_sampled_a_block_at_a_time_is_the_road_sampled_at_once(coupled, monkeypatch):
    """The base motion of a tabulated road is interpolated in blocks of grid points: blocks of 777
    points give the very same run as one block."""
    distance, elevation = _rough_profile(100.0, False)
    road = profile_road(distance, elevation, V0)
    once = run_transient(coupled, road, 3.0)
    monkeypatch.setattr(sampled, "BLOCK_POINTS", 777)
    blocks = run_transient(coupled, road, 3.0)
    np.testing.assert_array_equal(blocks.a, once.a)


def test_histories_kept_every_n_steps_change_no_reported_number(coupled):
    """``output_step_s`` thins what is kept, never what is computed: the summary of a run that
    keeps every 4th step equals the one that keeps them all."""
    distance, elevation = _rough_profile(100.0, False)
    every = run_profile(plan_profile_run((distance, elevation), 60.0, coupled))
    thinned = run_profile(plan_profile_run((distance, elevation), 60.0, coupled, output_step_s=0.002))
    assert len(thinned.result.t) == (len(every.result.t) - 1) // 4 + 1
    np.testing.assert_array_equal(thinned.result.a, every.result.a[::4])
    for summary in (thinned.summary, every.summary):
        summary.pop("histories" if summary is every.summary else "nothing", None)
        summary["settings"].pop("wall_time_s")
    assert thinned.summary.pop("histories")["output_step_s"] == pytest.approx(0.002)
    _assert_same(thinned.summary, every.summary, rel=0.0)


@pytest.mark.parametrize("duration_s", [2.0, 6.0])
def test_a_run_that_keeps_every_4th_step_reports_the_peaks_of_every_step(coupled, duration_s, monkeypatch):
    """``output_every`` thins the histories, not the peaks: one piece (2 s) or three (6 s)."""
    monkeypatch.setattr(transient, "PIECE_STEPS", 5000)
    road = IsolatedIrregularity(0.10, 10.0)
    every, thinned = (run_transient(coupled, road, duration_s, output_every=k) for k in (1, 4))
    np.testing.assert_array_equal(thinned.a, every.a[::4])
    assert not np.array_equal(np.abs(thinned.a).max(axis=0), np.abs(every.a).max(axis=0))   # a peak was skipped
    np.testing.assert_array_equal(thinned.peak_abs_a, np.abs(every.a).max(axis=0))
    assert transient_summary(thinned)["peak_abs_acceleration_m_s2"] == \
        transient_summary(every)["peak_abs_acceleration_m_s2"]


@pytest.mark.parametrize("output_step_s", [0.0007, -1.0, 0.0, float("nan"), 1e-4, float("inf"), 1e300, 6.5])
def test_an_output_step_that_is_not_a_whole_multiple_of_the_step_within_the_run_is_refused(coupled, output_step_s):
    distance, elevation = _rough_profile(100.0, False)          # 6.0 s
    with pytest.raises(ValueError, match=rf"output_step_s = {re.escape(repr(output_step_s))} is out of range: "
                                         r"allowed a whole multiple of the step, 0.0005 s, from one step to the run's 5.997 s"):
        plan_profile_run((distance, elevation), 60.0, coupled, output_step_s=output_step_s)


def test_pieces_need_a_whole_number_of_steps(coupled):
    road = profile_road(*_rough_profile(100.0, False), V0)
    with pytest.raises(ValueError, match="piece_steps = 0 is out of range"):
        transient_pieces(coupled, road, 1.0, piece_steps=0)


def test_a_refinement_flag_and_a_piece_that_are_not_what_they_say_are_refused(coupled):
    road = profile_road(*_rough_profile(100.0, False), V0)
    with pytest.raises(TypeError, match="refine_peaks: expected True or False, got str"):
        run_transient(coupled, road, 1.0, refine_peaks="yes")
    from postprocess.measures.summary import RunSummary
    with pytest.raises(TypeError, match="piece: expected a transient result"):
        RunSummary(coupled, road).add("x")
    with pytest.raises(TypeError, match="refine_peaks: expected True or False, got int"):
        plan_profile_run(_rough_profile(100.0, False), 60.0, coupled, refine_peaks=1)


def test_a_drive_not_refined_says_so_and_runs_once(monkeypatch):
    """``refine_peaks=False`` (``--no-peak-refinement``): the full car's drive over the class D
    road, whose peaks the default refines, integrated once and the settings saying so."""
    model = build_model("full-car")
    distance, elevation = _rough_profile(200.0, True)
    monkeypatch.setattr(transient, "PIECE_STEPS", 5000)
    once = run_profile(plan_profile_run((distance, elevation), 60.0, model, refine_peaks=False))
    assert once.summary["settings"]["refine_peaks"] is False
    assert "refinement_passes" not in once.summary["settings"] and "refined_steps" not in once.summary["settings"]
    assert once.result.settings["refine_peaks"] is False


@pytest.mark.parametrize("refined", ["abc", ((5, 2),), ((0.5, 3),), ((-1, 3),), ((True, 3),), 7])
def test_refined_windows_that_are_not_step_pairs_are_refused(coupled, refined):
    road = profile_road(*_rough_profile(100.0, False), V0)
    with pytest.raises(ValueError, match=r"refined = .* is out of range: allowed \(first step, last step\) pairs"):
        transient_pieces(coupled, road, 1.0, refined=refined)


def test_the_refinement_s_pieces_refuse_what_they_are_not_given(coupled):
    from exudyn_models.analyses.transient import PeakSwitchScan, refined_passes
    with pytest.raises(TypeError, match="piece: expected a transient result"):
        PeakSwitchScan().add("x")
    with pytest.raises(TypeError, match="integrate: expected a function of the windows, got str"):
        refined_passes("x", 10)
