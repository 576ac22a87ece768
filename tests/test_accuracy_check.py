"""``--check-accuracy``: every reported number gets its step-halving estimate, and one beyond its
target (1 % on peaks, loads, HIC15, deformations and travel; 1 ms on contact times; counts
unchanged) is a warning that names it and the step to rerun with."""
from __future__ import annotations

import pytest

from exudyn_models.analyses.accuracy import (
    HALVING_FACTOR,
    Errors,
    accuracy_warnings,
    errors_against,
    step_halving_estimate,
)
from exudyn_models.analyses.transient import run_transient
from exudyn_models.analyses.transient_scalars import transient_scalars
from exudyn_models.roads.inputs import IsolatedIrregularity
from postprocess.measures.summary import transient_summary

STOPPER_CASE = ("bump", "--model", "full-car", "--damper", "bilinear", "--amplitude", "0.1", "--length", "0.5",
                "--speed-kmh", "40", "--check-accuracy")
"""The bilinear full car over a 10 cm, 0.5 m bump at 40 km/h on both tracks: the body's roll
acceleration peaks where the rear-right suspension hits its compression stopper, between two
samples; against an event-located reference (rtol 1e-10) the grid of the default 0.5 ms missed it
by 1.56 %, and the check estimated 2.14 % (tests/test_peak_refinement.py: refined, -0.27 %)."""

POTHOLE_AT_1_MS = ("bump", "--amplitude", "0.14", "--frequency", "10", "--pothole", "--damper", "bilinear",
                   "--step", "0.001", "--check-accuracy")
"""The coupled model in the 14 cm pothole at 10 Hz at 1 ms, twice the default step: its seat's peak
misses 1 % (1.68 % against a 0.05 ms reference, docs/accuracy-performance.md)."""


def test_the_stopper_impact_of_the_default_step_is_within_its_target_now(ridebio_main):
    """The peak on the stopper's kink is refined: its estimate is within 1 % and nothing warns."""
    s = ridebio_main.json(*STOPPER_CASE, "--json")
    a = s["accuracy"]
    assert a["step_s"] == 5e-4 and a["peak_body_roll_rel"] < 0.01
    assert a.keys() >= {"driver_hic15_rel", "rear_right_d2_max_m_rel", "front_left_tyre_liftoff_s",
                        "driver_seat_separation_count", "driver_peak_load_pelvis_N_rel"}
    assert not [w for w in s["warnings"] if "estimated error" in w]


def test_a_peak_beyond_its_target_is_named_with_the_step_to_rerun(ridebio_main):
    """At 1 ms the seat's peak in the 14 cm pothole is estimated beyond 1 %: a warning in the JSON
    with the step to rerun with, at which the estimate is within the target."""
    s = ridebio_main.json(*POTHOLE_AT_1_MS, "--json")
    ours = [w for w in s["warnings"] if "peak_seat_rel" in w]
    assert s["accuracy"]["peak_seat_rel"] > 0.01 and len(ours) == 1
    assert "at step_s = 0.001 s (step halving), beyond the 1% promised: rerun with step_s = 0.00025 s" in ours[0]
    finer = ridebio_main.json(*POTHOLE_AT_1_MS[:-3], "--step", "0.00025", "--check-accuracy", "--json")
    assert finer["accuracy"]["peak_seat_rel"] < 0.01
    assert not [w for w in finer["warnings"] if "peak_seat_rel" in w]


def test_every_estimate_is_printed_and_the_ones_beyond_the_target_are_marked(ridebio_main):
    p = ridebio_main(*POTHOLE_AT_1_MS)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("estimated errors (step halving"))
    printed = [line for line in lines[start + 1:] if line.startswith("    ") or line.startswith("  ! ")]
    assert printed[0].startswith("  ! peak_seat: 2.")
    marked = {line.split(":")[0].removeprefix("  ! ") for line in printed if line.startswith("  ! ")}
    s = ridebio_main.json(*POTHOLE_AT_1_MS, "--json")
    beyond = {k.removesuffix("_rel") for k, v in s["accuracy"].items()
              if k != "step_s" and v > (0.0 if k.endswith("_count") else 1e-3 if k.endswith("_s") else 0.01)}
    assert marked == beyond and len(printed) == len(s["accuracy"]) - 1          # every estimate, step_s aside
    assert "warning: the estimated error of peak_seat_rel" in p.stderr


def test_the_estimates_are_the_halving_factor_times_the_difference_of_two_runs(coupled):
    """Independent of the estimate's code: the two runs made here, their summaries compared."""
    road = IsolatedIrregularity(0.1, 10.0)
    coarse, estimate = step_halving_estimate(coupled, road, 1.0, 1e-3)
    fine = run_transient(coupled, road, 1.0, 5e-4)
    a, b = transient_scalars(transient_summary(coarse)), transient_scalars(transient_summary(fine))
    assert estimate["hic15_rel"] == pytest.approx(HALVING_FACTOR * abs(a["hic15"] - b["hic15"]) / b["hic15"])
    assert estimate["tyre_liftoff_s"] == pytest.approx(HALVING_FACTOR * abs(a["tyre_liftoff_s"] - b["tyre_liftoff_s"]))
    assert estimate["tyre_liftoff_count"] == abs(a["tyre_liftoff_count"] - b["tyre_liftoff_count"])
    assert errors_against(fine, fine) == {k: 0.0 for k in errors_against(fine, fine)}


def test_warnings_name_each_quantity_beyond_its_target_and_a_halved_step():
    estimate = Errors()
    for name, value, kind in (("step_s", 1e-3, "step"), ("peak_seat_rel", 0.035, "relative"),
                              ("hic15_rel", 0.009, "relative"), ("tyre_liftoff_time_s", 2.5e-3, "time"),
                              ("seat_separation_count", 1.0, "count"), ("tyre_liftoff_count", 0.0, "count")):
        estimate.add(name, value, kind)
    warnings = accuracy_warnings(estimate)
    assert len(warnings) == 3
    assert "peak_seat_rel is 3.50% at step_s = 0.001 s" in warnings[0] and "step_s = 0.00025 s" in warnings[0]
    assert "tyre_liftoff_time_s is 2.5 ms" in warnings[1] and "step_s = 0.00025 s" in warnings[1]
    assert "seat_separation_count changes by 1" in warnings[2]
