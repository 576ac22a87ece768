"""What a user reads on the console: help texts with units, rounded values with their units,
per-frequency progress of a sweep, and a profile in the wrong unit refused with a hint."""
import argparse
import json
import re

import numpy as np
import pytest

from exudyn_models.model.registry import build_model
from ridebio.cli.commands import dry_run_plan as _plan
from ridebio.cli.options import build_parser
from ridebio.cli.render import per_unit as _per_unit
from ridebio.cli.render import plan_text as _plan_text
from ridebio.cli.render import plural as _plural
from ridebio.cli.render import sweep_table as _sweep_table


@pytest.fixture
def run(ridebio_cli):
    """``run(*args)``: ``ridebio ARGS`` in a subprocess (conftest's runner), allowed 300 s."""
    return lambda *args: ridebio_cli(*args, timeout=300)


# ---------------------------------------------------------------------------------------------
# help texts

UNITS = {"--amplitude": "[m]", "--frequency": "[Hz]", "--fmin": "[Hz]", "--fmax": "[Hz]", "--df": "[Hz]",
         "--fstart": "[Hz]", "--fstop": "[Hz]", "--speed-kmh": "[km/h]", "--length": "[m]", "--phase": "[rad]",
         "--duration": "[s]", "--step": "[s]", "--sg-ref": "[m^2/(cycle/m)]", "--road-class": "[m^2/(cycle/m)]",
         "--pelvis-load-limit": "[N]", "--seat-travel-limit": "[m]", "--case-timeout": "[s]", "--ds": "[-]",
         "--kappa3": "[-]", "--zeta3": "[-]", "--hic-limit": "[-]"}
"""Options whose help must name this unit."""


def _subcommands():
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return parser, sub.choices


def _takes_a_number(action) -> bool:
    """An option whose value is a real number (a count of cases, steps or samples has no unit)."""
    kind = action.type
    return kind is float or getattr(kind, "__qualname__", "").startswith(("_number.", "_finite."))


def test_every_option_of_every_command_has_help_with_its_unit():
    parser, commands = _subcommands()
    assert "passenger-seat-quarter-car" not in parser.description
    assert all(car in parser.description for car in ("quarter", "half", "full car"))
    assert set(commands) >= {"modes", "bump", "run", "reproduce", "sweep", "branch", "random", "profile", "seat-map"}
    for name, command in commands.items():
        assert command.description, name
        for action in command._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            label = f"{name} {'/'.join(action.option_strings) or action.dest}"
            assert action.help and action.help.strip(), f"{label}: no help text"
            if _takes_a_number(action):
                assert re.search(r"\[[^\]]+\]", action.help), f"{label}: a number without a unit in {action.help!r}"
            for option in action.option_strings:
                if option in UNITS:
                    assert UNITS[option] in action.help, f"{label}: expected {UNITS[option]} in {action.help!r}"


def test_bump_describes_any_model():
    _, commands = _subcommands()
    assert "coupled model" not in commands["bump"].description and "half car" in commands["bump"].description


# ---------------------------------------------------------------------------------------------
# the printing helpers

def test_plural():
    assert [_plural(n, "interval") for n in (0, 1, 2)] == ["0 intervals", "1 interval", "2 intervals"]


def test_a_pitch_acceleration_is_listed_in_rad_s2():
    lines = _per_unit("peak |acceleration|", {"body": 3.6012, "body_pitch": 3.2841, "rear_head": 5.0})
    assert lines == ["peak |acceleration| [m/s^2]: body 3.60, rear_head 5.00",
                     "peak |acceleration| [rad/s^2]: body_pitch 3.28"]


def _point(direction, f, masses, wheels, period=1, lost=False):
    return {"direction": direction, "frequency_hz": f, "classification": "periodic" if period else "chaotic",
            "period": period, "zero_one_K": None if period else 0.91234,
            "transmissibility": {m: 1.23456 for m in masses},
            "rms_acceleration_m_s2": {**{w: 10.0744 for w in wheels}, "body": 1.0, "body_pitch": 2.0},
            "contact_loss": {"tyre_liftoff": lost, "seat_separation": False}}


def test_the_sweep_table_has_a_header_with_units_and_fixed_decimals():
    points = [_point("up", 4.0, ["driver_pelvis", "driver_head", "rear_pelvis"], ["front_wheel", "rear_wheel"]),
              _point("up", 4.05, ["driver_pelvis", "driver_head", "rear_pelvis"], ["front_wheel", "rear_wheel"],
                     period=None, lost=True)]
    head, first, second = _sweep_table(points, build_model("half-car"))
    for column in ("f [Hz]", "T driver_pelvis [-]", "T rear_pelvis [-]", "RMS front_wheel [m/s^2]",
                   "RMS rear_wheel [m/s^2]", "contact loss"):
        assert column in head
    assert "head" not in head and "body" not in head             # pelvises and wheels only
    assert first.split()[:5] == ["up", "4.000", "periodic", "(n", "="] and "1.235" in first and "10.074" in first
    assert "chaotic (K = 0.91)" in second and second.endswith("tyre liftoff")
    assert _sweep_table([], build_model("half-car")) == []


def test_a_dry_run_plan_reads_on_one_line():
    text = _plan_text(_plan("bump", model="coupled", road={"amplitude_m": 0.1, "tau_s": 1 / 30}, steps=3000,
                            directions=["up", "down"]))
    assert text == ("bump, dry run (nothing run): model = coupled, road = {amplitude_m = 0.1, tau_s = 0.03333}, "
                    "steps = 3000, directions = [up, down]")


# ---------------------------------------------------------------------------------------------
# command output

def test_bump_output_is_rounded_and_counts_intervals_in_the_singular_or_plural(run):
    p = run("bump", "--amplitude", "0.05", "--frequency", "8.333333333333334", "--pothole", "--duration", "1")
    assert p.returncode == 0, p.stderr
    assert "pothole x_g = 0.05 m at 8.333 Hz, phi = 3.14 rad" in p.stdout
    assert "3.14159" not in p.stdout and "8.33333" not in p.stdout
    counts = re.findall(r"in (\d+) (intervals?)\b", p.stdout)
    assert len(counts) == 2 and all((n == "1") == (word == "interval") for n, word in counts), counts


def test_half_car_pitch_is_not_listed_under_m_s2(run):
    p = run("bump", "--model", "half-car", "--amplitude", "0.05", "--speed-kmh", "30", "--length", "1",
            "--duration", "1.5")
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    metres = next(line for line in lines if line.startswith("peak |acceleration| [m/s^2]"))
    assert "body_pitch" not in metres and "front_wheel" in metres
    assert any(line.startswith("peak |acceleration| [rad/s^2]: body_pitch") for line in lines)


def test_a_dry_run_without_json_says_what_would_run(run, tmp_path):
    p = run("bump", "--amplitude", "0.1", "--frequency", "10", "--out", tmp_path / "o", "--dry-run")
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("bump, dry run (nothing run): ") and "steps = 6000" in p.stdout
    assert not (tmp_path / "o").exists()                 # a plan leaves no new --out folder


def test_the_sweep_shows_progress_per_frequency_and_a_table_with_units(run, tmp_path):
    """Two directions of 3 frequencies: one bar over the 6 frequencies (the engine's bar would
    count the 2 sweeps), its progress files gone at the end, the files written; the JSON run
    prints the same points, each with its classification, transmissibility and RMS."""
    args = ["sweep", "--amplitude", "0.001", "--fmin", "3.0", "--fmax", "3.2", "--df", "0.1", "--workers", "1"]
    p = run(*args, "--out", tmp_path / "text")
    assert p.returncode == 0, p.stderr
    bar = p.stderr.replace("\r", "\n")
    assert "6/6" in bar and "frequency" in bar and "/2 [" not in bar
    assert not (tmp_path / "text" / "progress").exists()
    lines = p.stdout.splitlines()
    assert "f [Hz]" in lines[0] and "T pelvis [-]" in lines[0] and "RMS wheel [m/s^2]" in lines[0]
    assert len([line for line in lines if re.match(r"\s*(up|down)\s+3\.\d{3}\s", line)]) == 6
    assert "6 points" in p.stdout
    for name in ("sweep_up.nc", "sweep_down.nc", "sweep_transmissibility.png", "sweep_points.json"):
        assert (tmp_path / "text" / name).stat().st_size > 0
    p = run(*args, "--json")
    assert p.returncode == 0, p.stderr
    points = json.loads(p.stdout)
    assert points == json.loads((tmp_path / "text" / "sweep_points.json").read_text())
    assert len(points) == 6 and {q["direction"] for q in points} == {"up", "down"}
    for q in points:
        assert q["classification"] == "periodic" and q["period"] == 1 and q["damper"] == "constant"
        assert set(q["transmissibility"]) == {"pelvis", "torso", "viscera", "head"}
        assert q["contact_loss"] == {"tyre_liftoff": False, "seat_separation": False}
        assert set(q["rms_acceleration_m_s2"]) == {"wheel", "body", "seat", "pelvis", "torso", "viscera", "head"}


# ---------------------------------------------------------------------------------------------
# progress files

def test_progress_files_count_the_steps_of_every_case(tmp_path, monkeypatch):
    from exudyn_models.studies import progress_files
    from exudyn_models.studies.progress_files import PROGRESS_DIR_ENV, ProgressFiles, progress_writer, steps_done

    monkeypatch.delenv(PROGRESS_DIR_ENV, raising=False)
    assert progress_writer("a", 3) is None                     # nobody asked: nothing written
    monkeypatch.setattr(progress_files, "POLL_S", 0.01)
    (tmp_path / "cases").mkdir()
    (tmp_path / "cases" / "done.json").write_text("{}")         # finished by an earlier run
    (tmp_path / "progress").mkdir()
    (tmp_path / "progress" / "a.txt").write_text("3/3\n")       # left by an interrupted run
    with ProgressFiles(tmp_path, {"a": 3, "b": 2, "done": 4}, "test") as bar:
        assert bar.done() == 4
        step = progress_writer("a", 3)
        step({"frequency_hz": 1.0})
        step()
        assert steps_done(tmp_path / "progress" / "a.txt") == 2 and bar.done() == 6
        progress_writer("b", 2)()
        assert bar.done() == 7
    assert PROGRESS_DIR_ENV not in __import__("os").environ
    assert bar.bar.n == 7 and not (tmp_path / "progress").exists()
    assert steps_done(tmp_path / "nowhere.txt") == 0


def test_a_sweep_case_writes_its_progress_under_its_case_id(tmp_path, monkeypatch):
    from exudyn_models.studies.analysis_types.harmonic_sweep import HarmonicSweepCase
    from exudyn_models.studies.cases import run_case
    from exudyn_models.studies.progress_files import PROGRESS_DIR_ENV

    case = HarmonicSweepCase(0.001, 3.0, 3.1, 0.1, "up", "biodynamic").study_case()
    monkeypatch.setenv(PROGRESS_DIR_ENV, str(tmp_path))
    with_files = run_case(case.spec)
    assert (tmp_path / f"{case.case_id}.txt").read_text() == "2/2\n"
    monkeypatch.delenv(PROGRESS_DIR_ENV)
    without = run_case(case.spec)
    assert with_files["scalars"] == without["scalars"]         # the files change no result


# ---------------------------------------------------------------------------------------------
# a profile in mm

@pytest.fixture(scope="module")
def profiles(tmp_path_factory):
    from exudyn_models.roads.random import density_per_rad, synthesise_profile

    d = tmp_path_factory.mktemp("profiles")
    z, e, _ = synthesise_profile(density_per_rad(16e-6), 1.0, 100.0, 5.0, 0.05, seed=3)
    np.savetxt(d / "road_m.csv", np.column_stack([z, e]), delimiter=",", header="distance_m,elevation_m")
    np.savetxt(d / "road_mm.csv", np.column_stack([z, 1e3 * e]), delimiter=",", header="distance_m,elevation_mm")
    return d


def test_a_profile_in_mm_is_refused_with_a_hint_also_with_json(run, profiles):
    for extra in ([], ["--json"], ["--json", "--dry-run"]):
        p = run("profile", profiles / "road_mm.csv", "--speed-kmh", "40", *extra)
        assert p.returncode == 2, p.stdout
        line, = p.stderr.strip().splitlines()
        for words in ("road_mm.csv", "elevation range", "m over 99.95 m of road", "expected metres",
                      "millimetres", "--elevation-scale 0.001"):
            assert words in line, (words, line)
        assert p.stdout == ""


def test_the_elevation_scale_reads_a_profile_in_mm(run, profiles):
    mm = json.loads(run("profile", profiles / "road_mm.csv", "--speed-kmh", "40", "--elevation-scale", "0.001",
                        "--json").stdout)
    m = json.loads(run("profile", profiles / "road_m.csv", "--speed-kmh", "40", "--json").stdout)
    assert mm["road"]["elevation_scale"] == 0.001 and "elevation_scale" not in m["road"]
    assert mm["peak_abs_acceleration_m_s2"]["pelvis"] == pytest.approx(m["peak_abs_acceleration_m_s2"]["pelvis"],
                                                                       rel=1e-6)
    assert mm["warnings"] == m["warnings"] == []
    accepted = run("profile", profiles / "road_mm.csv", "--speed-kmh", "40", "--elevation-scale", "1", "--dry-run")
    assert accepted.returncode == 0, accepted.stderr


def test_a_study_file_takes_an_elevation_scale_and_keeps_its_case_ids(profiles):
    from exudyn_models.studies.study_file import StudyFileError, load_study

    text = '[road]\ntype = "profile"\nfile = "{}"\nspeed_kmh = 40.0\n'
    (profiles / "m.toml").write_text(text.format("road_m.csv"))
    (profiles / "mm.toml").write_text(text.format("road_mm.csv") + "elevation_scale = 0.001\n")
    (profiles / "bad.toml").write_text(text.format("road_mm.csv"))
    metres, scaled = load_study(profiles / "m.toml").cases[0], load_study(profiles / "mm.toml").cases[0]
    assert "elevation_scale" not in metres.spec["road"] and scaled.spec["road"]["elevation_scale"] == 0.001
    np.testing.assert_allclose(scaled.spec["road"]["elevation_m"], metres.spec["road"]["elevation_m"], rtol=1e-9,
                               atol=1e-15)
    with pytest.raises(StudyFileError, match=r"road\.file: profile file .*road_mm\.csv: elevation range .*"
                                             r"elevation_scale = 0\.001"):
        load_study(profiles / "bad.toml")
    for value, words in (("-1.0", "road.elevation_scale"), ("[0.001, 0.01]", "expected a number")):
        (profiles / "bad.toml").write_text(text.format("road_mm.csv") + f"elevation_scale = {value}\n")
        with pytest.raises(StudyFileError, match=re.escape(words)):
            load_study(profiles / "bad.toml")
