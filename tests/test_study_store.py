"""The study store trusts no file it finds: a damaged, copied, edited or stale record is moved to
quarantine/ with a warning and its case computed again, and a killed study still finishes."""
import copy
import json
import shutil
import signal
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from exudyn_models.studies.analysis_types.journey import journey_verdicts
from exudyn_models.studies.analysis_types.transient import transient_case
from exudyn_models.studies.cases import DEFAULT_SPEC, run_case
from exudyn_models.studies.engine import STORE_FORMAT, make_case, run_study
from exudyn_models.studies.study_file import load_study


def cheap_cases(n=3, histories=False):
    cases = []
    for k3 in (1e5, 5e5, 2e6)[:n]:
        spec = copy.deepcopy(DEFAULT_SPEC)
        spec["parameters"]["k3"] = k3
        spec["run"]["duration_s"] = 0.3
        spec["output"] = {"histories": histories}
        cases.append(transient_case(spec, {"k3": k3}))
    return cases


def scalars(path):
    with xr.open_dataset(path) as ds:
        return {name: ds[name].values.copy() for name in ds.data_vars if ds[name].dtype.kind == "f"}


def truncate(path):
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


def edit(path, change):
    record = json.loads(path.read_text())
    change(record)
    path.write_text(json.dumps(record))


DAMAGE = {
    "truncated": (truncate, "not valid JSON"),
    "empty": (lambda p: p.write_text(""), "an empty file"),
    "another case's": (lambda p: shutil.copy(p.with_name(sorted(q.name for q in p.parent.glob("*.json") if q != p)[0]), p),
                       "is not the file's"),
    "spec edited": (lambda p: edit(p, lambda r: r["spec"]["parameters"].update(k3=3e5)), "its spec is not the case's"),
    "scalar edited": (lambda p: edit(p, lambda r: r["scalars"].update(hic15="0.1")), "scalars.hic15 = '0.1'"),
    "older format": (lambda p: edit(p, lambda r: r.pop("store_format")), "store_format = None"),
    "format 1, no checksum": (lambda p: edit(p, lambda r: r.update(store_format=1) or r.pop("checksum")),
                              "store_format = 1"),
    "not an object": (lambda p: p.write_text("[1, 2]"), "not a JSON object"),
    "scalar x10": (lambda p: edit(p, lambda r: r["scalars"].update(hic15=10 * r["scalars"]["hic15"])),
                   "does not match its checksum"),
    "scalar null": (lambda p: edit(p, lambda r: r["scalars"].update(hic15=None)), "does not match its checksum"),
    "scalar NaN": (lambda p: edit(p, lambda r: r["scalars"].update(hic15=float("nan"))), "does not match its checksum"),
    "scalar missing": (lambda p: edit(p, lambda r: r["scalars"].pop("hic15")), "does not match its checksum"),
    "stale reduction": (lambda p: edit(p, lambda r: r.update(format_version=r["format_version"] - 1)),
                        "format_version = "),
    "checksum edited too": (lambda p: edit(p, lambda r: r["scalars"].update(hic15=0.0) or r.update(checksum="0" * 64)),
                            "does not match its checksum"),
}


@pytest.mark.parametrize("kind", DAMAGE)
def test_a_bad_case_record_is_quarantined_and_its_case_recomputed(tmp_path, capsys, kind):
    cases = cheap_cases()
    first = run_study(cases, tmp_path, run_case, workers=1, progress=False)
    expected = scalars(first.results_file)
    damage, reason = DAMAGE[kind]
    bad = tmp_path / "cases" / f"{cases[1].case_id}.json"
    damage(bad)
    capsys.readouterr()
    again = run_study(cases, tmp_path, run_case, workers=1, progress=False)
    assert again.skipped == 2 and again.computed == 1 and not again.failed
    [entry] = again.quarantined
    assert entry["file"] == str(bad) and reason in entry["reason"]
    assert (tmp_path / "quarantine").is_dir() and len(list((tmp_path / "quarantine").iterdir())) == 1
    assert f"warning: {bad}: " in capsys.readouterr().err
    assert json.loads((tmp_path / "summary.json").read_text())["quarantined"] == [entry]
    got = scalars(again.results_file)
    assert got.keys() == expected.keys() and all(np.array_equal(got[k], expected[k], equal_nan=True) for k in got)
    assert run_study(cases, tmp_path, run_case, workers=1, progress=False).quarantined == []   # the new one holds


def test_missing_or_damaged_histories_make_the_record_incomplete(tmp_path, capsys):
    cases = cheap_cases(2, histories=True)
    run_study(cases, tmp_path, run_case, workers=1, progress=False)
    gone, cut = (tmp_path / "cases" / f"{c.case_id}.nc" for c in cases)
    gone.unlink()
    truncate(cut)
    again = run_study(cases, tmp_path, run_case, workers=1, progress=False)
    assert again.computed == 2 and not again.failed
    reasons = {e["file"]: e["reason"] for e in again.quarantined}
    assert f"{gone.name}, its dataset, is missing" in reasons[str(gone.with_suffix(".json"))]
    assert "does not match the record's dataset_sha256" in reasons[str(cut.with_suffix(".json"))]
    assert "belongs to" in reasons[str(cut)]                 # the damaged .nc goes with its record
    assert "does not match the record's dataset_sha256" in capsys.readouterr().err
    with xr.open_dataset(cut) as ds:
        assert ds.sizes["time"] > 0


def test_a_bad_failure_record_is_quarantined_and_the_case_retried(tmp_path):
    bad = copy.deepcopy(cheap_cases(1)[0].spec)
    bad["parameters"]["k3"] = -1.0                # fails on the worker
    cases = [make_case(bad, {"k3": -1.0})] + cheap_cases(1)
    run_study(cases, tmp_path, run_case, workers=1, progress=False)
    failure = tmp_path / "failures" / f"{cases[0].case_id}.json"
    truncate(failure)
    again = run_study(cases, tmp_path, run_case, workers=1, progress=False)
    assert [e["file"] for e in again.quarantined] == [str(failure)]
    assert again.computed == 0 and len(again.failed) == 1 and "k3 = -1.0 is out of range" in again.failed[0]["error"]
    assert json.loads(failure.read_text())["store_format"] == STORE_FORMAT


def test_stray_files_of_a_killed_write_do_not_stop_a_rerun(tmp_path):
    cases = cheap_cases(2)
    run_study(cases, tmp_path, run_case, workers=1, progress=False)
    dead = tmp_path / "cases" / f"{cases[0].case_id}.json.tmp999999999"   # no such process
    dead.write_text('{"case_')
    (tmp_path / "cases" / "notes.txt").write_text("mine")                 # not the store's: left alone
    again = run_study(cases, tmp_path, run_case, workers=1, progress=False)
    assert again.skipped == 2 and not again.quarantined and not dead.exists()
    assert (tmp_path / "cases" / "notes.txt").read_text() == "mine"


STUDY = """
[study]
name = "fault-injection"
[road]
type = "bump"
amplitude_m = 0.05
frequency_hz = 10.0
[run]
duration_s = 2.0
step_s = 0.0001
[sweep.parameters]
k3 = [1e5, 3e5, 5e5, 7e5, 9e5, 1.1e6, 1.3e6, 1.5e6]
"""
"""8 cases of 20,000 steps each: the kill (once 4 are written) lands part-way."""


@pytest.mark.slow        # a killed run: the default suite's damage and signal tests cover its parts
def test_a_killed_and_damaged_study_reruns_to_the_uninterrupted_results(tmp_path, ridebio_cli):
    """SIGKILL part-way, one case file truncated and another case's file copied over a third's
    name: the rerun quarantines both, recomputes them and the cases the kill lost, keeps every
    other case as it was written (none lost, none repeated), and gives the uninterrupted numbers."""
    study = tmp_path / "study.toml"
    study.write_text(STUDY)
    ids = {c.case_id for c in load_study(study).cases}

    def command(out):
        return ["run", study, "--out", out, "--workers", "1", "--quiet"]

    out = tmp_path / "out"
    proc = ridebio_cli.popen(*command(out))
    deadline = time.time() + 60
    while time.time() < deadline and len(list((out / "cases").glob("*.json"))) < 4:
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    written = sorted((out / "cases").glob("*.json"))
    assert 4 <= len(written) < 8, "the kill should land part-way"
    truncate(written[0])
    shutil.copy(written[1], written[2])
    kept = {path: path.read_text() for path in written if path not in (written[0], written[2])}
    done = ridebio_cli(*command(out))
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["total"] == 8 and summary["skipped"] == len(kept) and summary["computed"] == 8 - len(kept)
    assert all(path.read_text() == text for path, text in kept.items())            # none recomputed
    assert len(list((out / "cases").glob("*.json"))) == 8 and not list((out / "cases").glob("*.tmp*"))
    reasons = {e["file"]: e["reason"] for e in summary["quarantined"]}
    assert reasons.keys() == {str(written[0]), str(written[2])}
    assert "not valid JSON" in reasons[str(written[0])] and "is not the file's" in reasons[str(written[2])]
    for path in (written[0], written[2]):
        assert f"warning: {path}: " in done.stderr
    with xr.open_dataset(out / "results.nc") as ds:
        assert sorted(ds.case_id.values.tolist()) == sorted(ids) and set(ds.status.values) == {"done"}
        assert ds.attrs["finished_cases"] == 8
    # the uninterrupted run: what `ridebio run --workers 1` runs, without a second interpreter
    study_cases = load_study(study)
    reference = run_study(study_cases.cases, tmp_path / "reference", run_case, workers=1, progress=False,
                          name=study_cases.name, attributes=study_cases.attributes, grid_axes=study_cases.grid_axes)
    assert reference.computed == 8 and not reference.failed
    got, expected = scalars(out / "results.nc"), scalars(reference.results_file)
    assert got.keys() == expected.keys() and len(got) > 5
    for name in got:
        np.testing.assert_array_equal(got[name], expected[name], err_msg=name)


def _scale_netcdf_peaks(path, factor):
    """Rewrite a record's dataset with every float variable scaled: still a valid NetCDF file."""
    with xr.open_dataset(path) as ds:
        scaled = ds.load()
    for name in scaled.data_vars:
        if scaled[name].dtype.kind == "f":
            scaled[name] = scaled[name] * factor
    path.unlink()
    scaled.to_netcdf(path, engine="scipy")


@pytest.mark.parametrize("kind", ["another record's dataset", "peaks x3 in a valid file", "dataset_file null, deleted"])
def test_a_replaced_or_edited_dataset_is_quarantined_with_its_record(tmp_path, kind):
    """What the store reuses is what it wrote: a dataset swapped for another case's, a dataset
    edited into another valid NetCDF file, or a record pointing nowhere are caught by the
    dataset's SHA-256 in the (checksummed) record, and the case is computed again to the same values."""
    cases = cheap_cases(2, histories=True)
    run_study(cases, tmp_path, run_case, workers=1, progress=False)
    first = {c.case_id: scalars(tmp_path / "cases" / f"{c.case_id}.nc") for c in cases}
    own, other = (tmp_path / "cases" / f"{c.case_id}.nc" for c in cases)
    if kind == "another record's dataset":
        shutil.copy(other, own)
        expected = "does not match the record's dataset_sha256"
    elif kind == "peaks x3 in a valid file":
        _scale_netcdf_peaks(own, 3.0)
        expected = "does not match the record's dataset_sha256"
    else:
        edit(own.with_suffix(".json"), lambda r: r.update(dataset_file=None))
        own.unlink()
        expected = "does not match its checksum"
    again = run_study(cases, tmp_path, run_case, workers=1, progress=False)
    assert again.computed == 1 and again.skipped == 1 and not again.failed
    assert expected in {e["file"]: e["reason"] for e in again.quarantined}[str(own.with_suffix(".json"))]
    got = scalars(own)
    assert all(np.array_equal(got[k], first[cases[0].case_id][k], equal_nan=True) for k in got)


def test_a_record_of_a_journey_edited_by_hand_does_not_move_its_verdicts(tmp_path):
    """A reported case: one seat's stored Wk energy x10 moved A(8) from 0.164 to 0.380 m/s^2 on
    the rerun ("2 already done, 0 computed"); now the record is quarantined, recomputed, and the
    verdicts are those of the first run."""
    path = tmp_path / "journey.toml"
    path.write_text('[study]\nname = "edited"\nanalysis = "journey"\n[model]\nname = "half-car"\n'
                    '[[segment]]\nname = "bumps"\ntype = "bump"\namplitude_m = 0.04\nlength_m = 0.5\n'
                    'speed_kmh = 30.0\ncount = 20\n[exposure]\njourneys_per_day = 2\n')
    study, out = load_study(path), tmp_path / "out"
    run_study(study.cases, out, run_case, workers=1, progress=False)
    first = journey_verdicts(study.journeys[0], study.cases, out)
    record = next((out / "cases").glob("*.json"))
    edit(record, lambda r: r["scalars"].update({k: 10 * v for k, v in r["scalars"].items()
                                                if k.endswith("wk_energy_m2_s3")}))
    again = run_study(study.cases, out, run_case, workers=1, progress=False)
    assert again.computed == 1 and str(record) in [q["file"] for q in again.quarantined]
    verdicts = journey_verdicts(study.journeys[0], study.cases, out)
    a8 = [seat["iso2631_1"]["a8_m_s2"] for seat in verdicts["seats"]]
    assert a8 == [seat["iso2631_1"]["a8_m_s2"] for seat in first["seats"]] and min(a8) > 0


def test_quarantine_moves_across_file_systems(tmp_path):
    """With ``cases/`` on another file system (a symlink into /dev/shm), a damaged record is
    moved to quarantine/ by copy and delete (a rename fails there with EXDEV) and the rerun ends."""
    shm = Path("/dev/shm")
    if not shm.is_dir() or shm.stat().st_dev == tmp_path.stat().st_dev:
        pytest.skip("no second file system here")
    elsewhere = Path(tempfile.mkdtemp(dir=shm))
    try:
        (tmp_path / "cases").symlink_to(elsewhere, target_is_directory=True)
        cases = cheap_cases(2)
        run_study(cases, tmp_path, run_case, workers=1, progress=False)
        edit(elsewhere / f"{cases[0].case_id}.json", lambda r: r["scalars"].update(hic15=1.0))
        again = run_study(cases, tmp_path, run_case, workers=1, progress=False)
        assert again.computed == 1 and len(again.quarantined) == 1
        assert not (elsewhere / f"{cases[0].case_id}.json.tmp").exists()
        assert len(list((tmp_path / "quarantine").iterdir())) == 1
    finally:
        shutil.rmtree(elsewhere, ignore_errors=True)
