"""Typed cases: one frozen dataclass per analysis, serialising to the case specs (and so the case
ids) the study store already holds.

The reference ids in ``tests/data/shipped_case_ids.json`` were written by the loader before the
typed cases existed (commit e4569a1), so they do not come from the code under test. Since then
the default step of a transient case of a model with a passenger became 0.5 ms (it was 1 ms for
every model): those cases' ids changed with their resolved step, and with the old default
written out (``run.step_s = 1e-3``) they are e4569a1's again.
"""
from __future__ import annotations

import json
from dataclasses import FrozenInstanceError
from pathlib import Path

import pytest

from exudyn_models.model.parameters import ParameterError
from exudyn_models.studies.analysis_types.harmonic_sweep import HarmonicSweepCase
from exudyn_models.studies.analysis_types.random_road import RandomRoadCase, ensemble_cases
from exudyn_models.studies.analysis_types.transient import TransientCase, transient_case
from exudyn_models.studies.cases import case_from_dict, case_key, run_case
from exudyn_models.studies.engine import make_case
from exudyn_models.studies.study_file import StudyFileError, load_study

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = json.loads((ROOT / "tests" / "data" / "shipped_case_ids.json").read_text())["case_ids"]


OLD_DEFAULT_STEP_S = 1e-3
"""The default step of every transient case at commit e4569a1."""

RECORDED_TRANSIENT_FORMAT = 6
"""The transient case format of the recorded ids (tests/data/shipped_case_ids.json); format 7
(peaks refined at switches) changes every transient id through its version alone."""


@pytest.fixture
def recorded_formats(monkeypatch):
    """The case formats of the recorded ids, for the tests that compare ids with them."""
    from exudyn_models.studies.registry import CASE_FORMAT_VERSIONS

    assert CASE_FORMAT_VERSIONS["transient"] == RECORDED_TRANSIENT_FORMAT + 1
    monkeypatch.setitem(CASE_FORMAT_VERSIONS, "transient", RECORDED_TRANSIENT_FORMAT)


def _with_old_default_step(case):
    """The case's id with the default step of e4569a1 written out (a step it gave stays), and a
    harmonic sweep's without its settling (which e4569a1 did not write: it integrated)."""
    if case.spec["analysis"] == "harmonic-sweep":
        spec = {**case.spec, "run": {k: v for k, v in case.spec["run"].items() if k != "settling"}}
        return make_case(spec, key=case_key(spec)).case_id
    if case.spec["analysis"] != "transient" or case.spec.get("run", {}).get("step_s"):
        return case.case_id
    spec = {**case.spec, "run": {**case.spec.get("run", {}), "step_s": OLD_DEFAULT_STEP_S}}
    return transient_case(spec).case_id


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_the_shipped_studies_keep_their_case_ids(name, recorded_formats):
    """Every id is e4569a1's but for the default step and the settling: the random studies' ids
    are unchanged, a transient case's id with 1 ms written out is its old id, and a harmonic
    sweep's without its settling."""
    study = load_study(ROOT / "studies" / name)
    assert [_with_old_default_step(c) for c in study.cases] == SHIPPED[name]


def test_only_cases_whose_default_step_or_settling_changed_have_new_ids(recorded_formats):
    """A transient case of a model with a passenger runs at 0.5 ms by default, and a harmonic
    sweep settles by extrapolation, so their ids are new; every other case keeps its e4569a1 id
    as it is."""
    changed = unchanged = 0
    for name, ids in SHIPPED.items():
        for case, old in zip(load_study(ROOT / "studies" / name).cases, ids):
            step = case_from_dict(case.spec).key().get("run", {}).get("step_s") if case.spec["analysis"] == "transient" \
                else None
            if case.spec["analysis"] == "harmonic-sweep" or (
                    step is not None and step != OLD_DEFAULT_STEP_S and not case.spec.get("run", {}).get("step_s")):
                assert case.case_id != old
                changed += 1
            else:
                assert case.case_id == old, (name, case.spec)
                unchanged += 1
    assert changed and unchanged


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_every_shipped_case_round_trips_through_its_type(name):
    for case in load_study(ROOT / "studies" / name).cases:
        typed = case_from_dict(case.spec)
        assert typed.to_dict() == case.spec
        assert type(typed).from_dict(typed.to_dict()) == typed
        assert typed.study_case(case.coordinates) == case


def test_a_typed_case_is_frozen_and_refuses_unknown_keys():
    case = TransientCase(parameters={"k3": 2e5})
    with pytest.raises(FrozenInstanceError):
        case.duration_s = 1.0
    spec = case.to_dict()
    spec["run"]["duraton_s"] = 1.0
    with pytest.raises(ParameterError, match=r"run\.duraton_s: unknown key"):
        TransientCase.from_dict(spec)
    with pytest.raises(ParameterError, match=r"analysis = 'modal' is unknown"):
        case_from_dict({**spec, "analysis": "modal"})
    sweep = HarmonicSweepCase(0.01, 3.0, 4.0, 0.5).to_dict()
    sweep["sweep"]["f_min"] = 1.0
    with pytest.raises(ParameterError, match=r"sweep\.f_min: unknown key"):
        HarmonicSweepCase.from_dict(sweep)


def test_the_case_id_follows_what_decides_the_result_not_how_it_is_written():
    written = TransientCase(parameters={"k3": 200000})
    resolved = TransientCase(parameters={"k3": 2e5})
    assert written.study_case().case_id == resolved.study_case().case_id
    assert TransientCase().study_case().case_id == transient_case(TransientCase().to_dict()).case_id
    # the paper's default k3 written out is the default case (the key resolves every parameter)
    from exudyn_models.model.parameters import PAPER_DEFAULTS
    assert TransientCase(parameters={"k3": PAPER_DEFAULTS.k3}).key() == TransientCase().key()
    assert TransientCase(duration_s=2.0).key() != TransientCase().key()
    one = HarmonicSweepCase(0.01, 3.0, 4.0, 0.5, "up")
    assert one.study_case().case_id != HarmonicSweepCase(0.01, 3.0, 4.0, 0.5, "down").study_case().case_id
    # the settling decides the result and is always written: a sweep stored before it existed
    # (its spec without the key) has another id than either
    plain = HarmonicSweepCase(0.01, 3.0, 4.0, 0.5, "up", settling="integrated")
    assert plain.to_dict()["run"]["settling"] == "integrated" and one.to_dict()["run"]["settling"] == "extrapolated"
    assert plain.study_case().case_id != one.study_case().case_id
    assert HarmonicSweepCase.from_dict(plain.to_dict()) == plain


def test_ensemble_members_differ_only_in_their_seed():
    road = {"road_class": "B", "speed_kmh": 60.0, "length_m": 400.0, "f_max_hz": 20.0}
    members = [RandomRoadCase.from_dict(c.spec) for c in ensemble_cases("quarter-car", road, 3, seed=7)]
    assert [m.sample_index for m in members] == [0, 1, 2]
    assert len({m.seed for m in members}) == 3
    assert {(m.model_name, json.dumps(m.road, sort_keys=True)) for m in members} == \
        {("quarter-car", json.dumps(road, sort_keys=True))}


def test_run_is_the_engine_runner_of_the_dict_form():
    case = TransientCase(model_name="biodynamic", duration_s=0.5,
                         road={"type": "bump", "amplitude_m": 0.02, "frequency_hz": 10.0})
    direct, engine = case.run(), run_case(case.to_dict())
    assert direct["scalars"] == engine["scalars"] and direct["scalars"]["hic15"] > 0


def test_a_profile_case_carries_its_points(tmp_path):
    profile = tmp_path / "road.txt"
    profile.write_text("".join(f"{0.1 * i:.1f} {0.001 * (i % 7):.4f}\n" for i in range(400)))
    case = TransientCase.over_profile(profile, speed_kmh=36.0)
    assert case.road["type"] == "profile" and len(case.road["distance_m"]) == 400 and case.duration_s is None
    assert TransientCase.from_dict(case.to_dict()) == case


def test_one_loader_expands_the_sweeps_of_every_analysis(tmp_path):
    """The same [sweep.parameters] list gives one grid point per value in all three analyses."""
    sweep = "[sweep.parameters]\nzeta3 = [0.2, 0.4]\n"
    files = {
        "transient": '[study]\nanalysis = "transient"\n[run]\nduration_s = 1.0\n',
        "harmonic-sweep": ('[study]\nanalysis = "harmonic-sweep"\n[road]\namplitude_m = 0.01\n'
                           '[frequencies]\nfmin_hz = 3.0\nfmax_hz = 4.0\ndf_hz = 0.5\n'),
        "random-road": ('[study]\nanalysis = "random-road"\n[ensemble]\nsamples = 3\n'
                        '[road]\nroad_class = "A"\nspeed_kmh = 60.0\nlength_m = 400.0\nf_max_hz = 20.0\n'),
    }
    per_point = {"transient": 1, "harmonic-sweep": 2, "random-road": 3}
    for analysis, text in files.items():
        path = tmp_path / f"{analysis}.toml"
        path.write_text(text + sweep)
        study = load_study(path)
        assert len(study.cases) == 2 * per_point[analysis]
        assert [c.coordinates["zeta3"] for c in study.cases] == [0.2] * per_point[analysis] + [0.4] * per_point[analysis]
        assert {type(case_from_dict(c.spec)).analysis for c in study.cases} == {analysis}
        assert study.grid_axes[0] == "zeta3"
        path.write_text(text + "[sweep.parameters]\nzeta3 = [0.2, -0.4]\n")
        with pytest.raises(ValueError, match=r"sweep\.parameters\.zeta3\[1\]: zeta3 = -0.4 is out of range"):
            load_study(path)


def test_a_study_file_chooses_the_settling_of_its_sweeps(tmp_path):
    base = ('[study]\nanalysis = "harmonic-sweep"\n[road]\namplitude_m = 0.01\n'
            '[frequencies]\nfmin_hz = 3.0\nfmax_hz = 4.0\ndf_hz = 0.5\ndirection = "up"\n')
    for written, settling in (("", "extrapolated"), ('[run]\nsettling = "integrated"\n', "integrated")):
        path = tmp_path / "s.toml"
        path.write_text(base + written)
        (case,) = load_study(path).cases
        assert case.spec["run"]["settling"] == settling
    path.write_text(base + '[run]\nsettling = "quick"\n')
    with pytest.raises(StudyFileError, match=r"run\.settling = .quick. is not allowed: allowed extrapolated, integrated"):
        load_study(path)
