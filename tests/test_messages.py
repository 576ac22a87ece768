"""Messages a user can act on: an error names what the user wrote (the option, the segment's key),
says it once, and a dry run refuses what the run would refuse."""
from __future__ import annotations

import pytest

from ridebio.cli.program import main


def _error(capsys, argv) -> tuple[int, str]:
    try:
        status = main(argv)
    except SystemExit as stop:                     # argparse's own refusals
        status = stop.code
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    return status, err


def test_a_negative_number_in_exponent_form_is_a_value(capsys):
    """``--right-delay-s -1e6`` gave "expected one argument"; it is read, and the range it breaks is
    named with the option the user can change."""
    status, err = _error(capsys, ["bump", "--model", "full-car", "--amplitude", "0.1", "--speed-kmh", "40",
                                  "--length", "0.5", "--right-delay-s", "-1e6", "--dry-run"])
    assert status == 2 and "expected one argument" not in err
    assert "--duration: duration_s = 3.0 is out of range: allowed >= 1e+06 s" in err


def test_an_error_on_a_field_names_its_option(capsys):
    status, err = _error(capsys, ["random", "--road-class", "C", "--speed-kmh", "60", "--length", "100", "--dry-run"])
    assert status == 2 and err.startswith("ridebio: error: --length: length_m = 100.0 is out of range")


def test_a_left_right_phase_is_an_angle_of_at_most_a_turn(capsys):
    status, err = _error(capsys, ["sweep", "--model", "full-car", "--amplitude", "0.01", "--fmin", "3", "--fmax",
                                  "3.2", "--df", "0.1", "--speed-kmh", "40", "--left-right-phase", "1e308", "--dry-run"])
    assert status == 2 and "allowed in, anti or a number of degrees from -360 to 360" in err


@pytest.mark.parametrize("option, values", [("--lengths", ["1000", "1000"]), ("--dampers", ["constant", "constant"])])
def test_road_start_refuses_a_repeated_value_in_its_dry_run(capsys, tmp_path, option, values):
    """``--lengths 1000 1000`` passed --dry-run, then the run failed "two cases have the same case_id"."""
    status, err = _error(capsys, ["road-start", "--out", str(tmp_path), option, *values, "--samples", "2",
                                  "--dry-run"])
    assert status == 2 and f"{option} {' '.join(values)}: {values[0]} repeats" in err


JOURNEY = """[study]
analysis = "journey"
{exposure}
[[segment]]
name = "road"
type = "random"
road_class = "B"
speed_kmh = 60
duration_s = 600
record_s = {record_s}
[[segment]]
name = "bump"
type = "bump"
amplitude_m = 0.05
frequency_hz = 10
{run}
"""


def _journey(tmp_path, exposure="", record_s=25, run=""):
    path = tmp_path / "j.toml"
    path.write_text(JOURNEY.format(exposure=exposure, record_s=record_s, run=run))
    return str(path)


def test_a_journey_error_is_said_once(capsys, tmp_path):
    """"journeys_per_day = nan" and the "hours_per_day: unknown key" list were each printed twice."""
    status, err = _error(capsys, ["journey", _journey(tmp_path, "[exposure]\njourneys_per_day = nan\nhours_per_day = 3"),
                                  "--out", str(tmp_path / "out"), "--dry-run"])
    assert status == 2 and err.count("journeys_per_day = nan") == 1 and err.count("hours_per_day: unknown key") == 1


@pytest.mark.parametrize("change, words", [
    ({"record_s": 9}, "segment[0].record_s = 9 s (150 m at 60 km/h): length_m = 150.0 is out of range"),
    ({"run": "run_s = 300000"}, "segment[1].run_s = 300000 is out of range: allowed <= 86400 s"),
])
def test_a_journey_error_names_the_segments_key(capsys, tmp_path, change, words):
    """Errors named keys the user never wrote: "length_m = 138.9" for record_s, "duration_s" for run_s."""
    status, err = _error(capsys, ["journey", _journey(tmp_path, **change), "--out", str(tmp_path / "out"), "--dry-run"])
    assert status == 2 and words in err


@pytest.mark.parametrize("argv", [["bump", "--out", "{out}", "--amplitude", "-1", "--frequency", "5"],
                                  ["bump", "--out", "{out}", "--amplitude", "0.1", "--frequency", "5",
                                   "--duration", "1e9"]])
def test_a_refused_input_leaves_no_new_output_folder(capsys, tmp_path, argv):
    """``--out`` was created when the input was refused, by argparse or by the command's checks."""
    out = tmp_path / "new" / "deeper"
    status, _ = _error(capsys, [a.format(out=out) for a in argv])
    assert status == 2 and not (tmp_path / "new").exists()
