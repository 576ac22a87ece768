"""Outputs and the environment: a full disk ends with the environment's exit status (4, not 2,
the bad-input status) and leaves no half-written file; an empty --out is refused, not taken for
the current folder; an output file that is a symlink is replaced, never written through."""
from __future__ import annotations

import json
import resource
import signal
import subprocess

from conftest import RidebioCli

BUMP = ("bump", "--amplitude", "0.05", "--frequency", "5", "--duration", "1")


def _small_disk(limit_bytes: int):
    """preexec_fn: files of the process may not grow past ``limit_bytes`` (writes fail with EFBIG,
    as on a full disk; the signal that would kill the process is ignored)."""
    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))
    return limit


def test_a_full_disk_exits_with_the_environment_status_and_leaves_no_half_written_file(tmp_path):
    out = tmp_path / "out"
    p = subprocess.run(RidebioCli.argv(*BUMP, "--out", out), capture_output=True, text=True, timeout=120,
                       preexec_fn=_small_disk(40_000))
    assert p.returncode == 4, p.stderr
    [line] = p.stderr.strip().splitlines()
    assert line.startswith("ridebio: error: ") and "the environment, not the input" in line
    assert f"cannot write {out}" in line and ".tmp" not in line          # the file the user knows
    assert not [f for f in out.iterdir() if ".tmp" in f.name]
    for f in out.iterdir():                      # what was written is whole
        if f.suffix == ".json":
            json.loads(f.read_text())


def test_an_empty_out_is_refused_before_anything_is_written(tmp_path, ridebio_cli):
    (tmp_path / "summary.json").write_text('{"mine": true}')
    p = ridebio_cli(*BUMP, "--out", "", cwd=tmp_path)
    assert p.returncode == 2 and "folder '' is empty" in p.stderr
    assert json.loads((tmp_path / "summary.json").read_text()) == {"mine": True}
    assert sorted(f.name for f in tmp_path.iterdir()) == ["summary.json"]


def test_an_output_file_that_is_a_symlink_is_replaced_not_written_through(tmp_path, ridebio_main):
    outside = tmp_path / "elsewhere.json"
    outside.write_text('{"keep": 1}')
    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.json").symlink_to(outside)
    assert ridebio_main(*BUMP, "--out", out).returncode == 0
    assert json.loads(outside.read_text()) == {"keep": 1}
    assert not (out / "summary.json").is_symlink() and "peak_abs_acceleration_m_s2" in json.loads(
        (out / "summary.json").read_text())


def _journey(tmp_path, name):
    path = tmp_path / f"{name}.toml"
    path.write_text(f'[study]\nname = "{name}"\nanalysis = "journey"\n[model]\nname = "coupled"\n'
                    '[[segment]]\nname = "bumps"\ntype = "bump"\namplitude_m = 0.04\nfrequency_hz = 10.0\n'
                    'count = 20\n')
    return path


def test_another_studys_folder_is_refused_or_its_reports_moved_aside(tmp_path, ridebio_main):
    """A second study run into the folder of a first one left the first one's journey_* reports
    beside the new ones; now it is refused naming both studies, and with --overwrite the first
    one's reports move to replaced-<time>/ (the verified case records stay)."""
    out = tmp_path / "out"
    ridebio_main.json("journey", _journey(tmp_path, "monday"), "--out", out, "--workers", "1", "--json")
    before = sorted(f.name for f in out.iterdir())
    p = ridebio_main("journey", _journey(tmp_path, "tuesday"), "--out", out, "--workers", "1")
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
    assert "holds the results of another study (journey-record study 'monday'" in p.stderr and "--overwrite" in p.stderr
    assert sorted(f.name for f in out.iterdir()) == before                     # nothing touched
    again = ridebio_main.json("journey", _journey(tmp_path, "monday"), "--out", out, "--workers", "1", "--json")
    assert again["skipped"] == 1 and again["computed"] == 0                     # the same study resumes
    second = ridebio_main("journey", _journey(tmp_path, "tuesday"), "--out", out, "--workers", "1", "--overwrite")
    assert second.returncode == 0, second.stderr
    [aside] = out.glob("replaced-*")
    assert "summary.json" in {f.name for f in aside.iterdir()} and "cases" not in {f.name for f in aside.iterdir()}
    assert json.loads((out / ".ridebio-study.json").read_text())["name"] == "tuesday"
    assert "tuesday" in (out / "study.toml").read_text() and "monday" in (aside / "study.toml").read_text()
    assert {f.name for f in out.glob("journey*")} == {f.name for f in aside.glob("journey*")} != set()
