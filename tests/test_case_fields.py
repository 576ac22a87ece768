"""One declaration per analysis: the study file and the command line take their inputs from the
same case fields (exudyn_models/studies/case_fields.py), so a value one refuses the other refuses
too, with the same allowed range, and a command's options build the case a study file does."""
from __future__ import annotations

import argparse
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from exudyn_models.studies.case_fields import RANDOM_ROAD_FIELDS, TRANSIENT_FIELDS
from exudyn_models.studies.fields import CaseField, by_option, option_tables
from exudyn_models.studies.registry import ANALYSES
from exudyn_models.studies.study_file import STUDY_FORMS, StudyFileError, load_study
from ridebio.cli.options import build_parser

FIELDS = {name: form.fields for name, form in STUDY_FORMS.items()}
"""The case fields of every registered analysis, as its study-file form declares them."""

COMMAND_FIELDS = {"bump": FIELDS["transient"], "profile": FIELDS["transient"], "sweep": FIELDS["harmonic-sweep"],
                  "branch": FIELDS["harmonic-sweep"], "random": FIELDS["random-road"]}
"""Each command whose options are case fields, and the fields of its analysis."""


def _subparsers() -> dict:
    action = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return action.choices


def test_every_registered_analysis_declares_its_fields_and_its_study_file_takes_them(tmp_path):
    assert set(ANALYSES) == set(STUDY_FORMS)
    for name, fields in FIELDS.items():
        form = STUDY_FORMS[name](tmp_path / "s.toml", {})
        for f in fields:
            assert form.tables[f.table][f.key] == f.kind, f.path
        declared = {(f.table, f.key) for f in fields}
        own = set(form.own_tables)
        assert {(t, k) for t, keys in form.tables.items() if t not in own for k in keys} == declared, name


@pytest.mark.parametrize("command", sorted(COMMAND_FIELDS))
def test_each_option_of_a_field_refuses_what_its_field_refuses(command):
    """Every option of a case field parses through the field: the values a field allows are the
    values the option allows (the refusal names the option and the same range)."""
    parser = _subparsers()[command]
    texts = ["-1", "0", "1e-300", "0.5", "3", "12", "1e6", "1e308", "nan", "inf", "-inf", "abc", "2.5e1"]
    options = [a for a in parser._actions if a.option_strings and a.option_strings[0] in
               {f.option for f in COMMAND_FIELDS[command]}]
    assert options, command
    for action in options:
        declared = by_option(COMMAND_FIELDS[command], action.option_strings[0])
        if declared.kind is bool or isinstance(declared.kind, tuple):
            continue
        for text in texts:
            try:
                expected = declared.parse(text)
            except ValueError as err:
                expected = err
            try:
                got = action.type(text)
            except argparse.ArgumentTypeError as err:
                got = err
            if isinstance(expected, Exception):
                assert isinstance(got, Exception) and str(got) == str(expected), (command, action.option_strings, text)
                assert action.option_strings[0] in str(got)
            else:
                assert got == expected, (command, action.option_strings, text)


def test_a_field_states_its_range_in_words():
    assert by_option(TRANSIENT_FIELDS, "--amplitude").range_error(-0.1) == \
        "amplitude_m = -0.1 is out of range: allowed a finite number >= 0"
    assert by_option(RANDOM_ROAD_FIELDS, "--samples").range_error(0) == \
        "samples = 0 is out of range: allowed an integer >= 1"
    assert by_option(TRANSIENT_FIELDS, "--max-steps").range_error(2.5) == \
        "max_steps = 2.5 is out of range: allowed a whole number >= 1"
    assert CaseField("road", "side", ("left", "right")).range_error("up") == \
        "side = 'up' is out of range: allowed left, right"
    with pytest.raises(ValueError, match="--amplitude must be a number, got 'x'"):
        by_option(TRANSIENT_FIELDS, "--amplitude").parse("x")


def _bump_study(tmp_path, amplitude) -> str | None:
    path = tmp_path / "bump.toml"
    value = repr(amplitude) if math.isfinite(amplitude) else str(amplitude)      # TOML: nan, inf, -inf
    path.write_text(f"[road]\ntype = \"bump\"\namplitude_m = {value}\nfrequency_hz = 10.0\n[run]\nduration_s = 0.2\n")
    try:
        load_study(path)
    except StudyFileError as err:
        return str(err)
    return None


@settings(max_examples=25, deadline=None, derandomize=True, database=None)
@given(amplitude=st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64),
                           st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 0.05])))
def test_the_study_file_and_the_command_line_refuse_the_same_heights(tmp_path_factory, amplitude):
    """``[road] amplitude_m`` and ``ridebio bump --amplitude`` agree on every height (the range
    of the value alone: a height the run cannot take is refused by both later, per case)."""
    tmp_path = tmp_path_factory.mktemp("bump")
    text = repr(amplitude) if math.isfinite(amplitude) else ("nan" if math.isnan(amplitude) else
                                                             ("inf" if amplitude > 0 else "-inf"))
    action = next(a for a in _subparsers()["bump"]._actions if "--amplitude" in a.option_strings)
    try:
        action.type(text)
        cli_refuses = False
    except argparse.ArgumentTypeError:
        cli_refuses = True
    problem = _bump_study(tmp_path, amplitude)
    refused_alone = problem is not None and any(line.strip().startswith("road.amplitude_m") and "out of range" in line
                                                for line in problem.splitlines())
    assert refused_alone == cli_refuses == (not amplitude >= 0 or not math.isfinite(amplitude)), problem


def test_bump_options_give_the_case_a_study_file_gives(tmp_path):
    """``ridebio bump``'s options and a study file with the same values build the same case (the
    same case id)."""
    args = build_parser().parse_args(["bump", "--amplitude", "0.08", "--speed-kmh", "30", "--length", "1.5",
                                      "--model", "half-car", "--duration", "1.5", "--pothole"])
    from ridebio.cli.commands import _bump_case

    case = _bump_case(args)
    study = tmp_path / "s.toml"
    study.write_text('[model]\nname = "half-car"\n[parameters]\ndamper = "constant"\n'
                     '[road]\ntype = "pothole"\namplitude_m = 0.08\nspeed_kmh = 30.0\nlength_m = 1.5\n'
                     '[run]\nduration_s = 1.5\n')
    (from_file,) = load_study(study).cases
    assert case.study_case().case_id == from_file.case_id


def test_option_tables_leave_out_what_was_not_given():
    fields = (CaseField("road", "a_m", float, option="--a"), CaseField("run", "flag", bool, option="--flag"),
              CaseField("road", "b_m", float, option="--b"), CaseField("road", "c_m", float))
    assert option_tables(fields, {"--a": 0.0, "--flag": False, "--b": None}) == {"road": {"a_m": 0.0}}
    assert option_tables(fields, {"--a": 1.0, "--flag": True}) == {"road": {"a_m": 1.0}, "run": {"flag": True}}
