"""The study engine and study files: resumable, fault-tolerant, deterministic, validated."""
import copy
import json
import os
import signal
import textwrap
import time

import numpy as np
import pytest
import xarray as xr

from exudyn_models.studies.analysis_types.transient import transient_case
from exudyn_models.studies.cases import DEFAULT_SPEC, run_case
from exudyn_models.studies.engine import make_case, run_study
from exudyn_models.studies.study_file import StudyFileError, load_study


def small_cases(n=6, duration=0.4):
    cases = []
    for k3, zeta3 in ((k, z) for k in (1e5, 5e5, 2e6) for z in (0.25, 1.0)):
        spec = copy.deepcopy(DEFAULT_SPEC)
        spec["parameters"].update(k3=k3, zeta3=zeta3)
        spec["run"]["duration_s"] = duration
        cases.append(transient_case(spec, {"k3": k3, "zeta3": zeta3}))
    return cases[:n]


def test_dask_cluster_equals_serial_and_the_grid_is_labelled(tmp_path):
    cases = small_cases()
    serial = run_study(cases, tmp_path / "serial", run_case, workers=1, progress=False, grid_axes=["k3", "zeta3"])
    dask = run_study(cases, tmp_path / "dask", run_case, workers=2, progress=False, grid_axes=["k3", "zeta3"])
    assert serial.computed == dask.computed == 6 and not serial.failed and not dask.failed
    a, b = xr.open_dataset(serial.results_file), xr.open_dataset(dask.results_file)
    assert dict(a.sizes) == {"k3": 3, "zeta3": 2}
    for name in a.data_vars:
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    # the labelled grid holds the case that was run with those parameters
    direct = run_case(cases[3].spec)["scalars"]["peak_load_pelvis_N"]
    assert float(a.peak_load_pelvis_N.sel(k3=5e5, zeta3=1.0)) == pytest.approx(direct, rel=1e-12)


def test_a_failing_case_is_recorded_and_retried(tmp_path):
    cases = small_cases(3)
    bad = copy.deepcopy(cases[1].spec)
    bad["parameters"]["k3"] = -1.0               # bypasses study-file validation: fails on the worker
    cases[1] = make_case(bad, {"k3": -1.0, "zeta3": 1.0})
    first = run_study(cases, tmp_path, run_case, workers=2, progress=False)
    ds = xr.open_dataset(first.results_file)
    assert list(ds.status.values) == ["done", "failed", "done"] and np.isnan(ds.peak_load_pelvis_N.values[1])
    assert first.computed == 2 and len(first.failed) == 1
    assert "k3 = -1.0 is out of range" in first.failed[0]["error"]
    record = json.loads((tmp_path / "failures" / f"{cases[1].case_id}.json").read_text())
    assert record["spec"]["parameters"]["k3"] == -1.0 and "Traceback" in record["traceback"]
    again = run_study(cases, tmp_path, run_case, workers=1, progress=False)
    assert again.skipped == 2 and again.computed == 0 and len(again.failed) == 1   # retried, fails again
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["failed"][0]["case_id"] == cases[1].case_id


STUDY = """
[study]
name = "kill-test"
[road]
type = "bump"
amplitude_m = 0.1
frequency_hz = 10.0
[run]
duration_s = 3.0
step_s = 0.00025
[sweep.parameters]
k3 = [1e5, 2e5, 3e5, 4e5, 5e5, 6e5, 7e5, 8e5, 9e5, 1e6, 1.1e6, 1.2e6, 1.3e6, 1.4e6, 1.5e6, 1.6e6]
zeta3 = [0.25, 0.5]
"""


@pytest.mark.slow
def test_killed_study_resumes_without_losing_or_repeating_a_case(tmp_path, ridebio_cli):
    """Slow: test_study_store.py's killed-and-damaged study asserts the same of a SIGKILLed
    ``ridebio run`` (total, skipped and computed, the written cases unchanged, no stray files,
    all cases finished) in the default run; this one is the undamaged two-axis grid."""
    study = tmp_path / "study.toml"
    study.write_text(STUDY)
    out = tmp_path / "out"
    args = ["run", study, "--out", out, "--workers", "1", "--quiet"]
    proc = ridebio_cli.popen(*args)
    deadline = time.time() + 60
    while time.time() < deadline and len(list((out / "cases").glob("*.json"))) < 4:
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    first = {p.name: p.read_text() for p in (out / "cases").glob("*.json")}
    assert 4 <= len(first) < 32, "the kill should land part-way"
    summary = ridebio_cli.json(*args, "--json", timeout=300)
    assert summary["total"] == 32 and summary["skipped"] == len(first) and summary["computed"] == 32 - len(first)
    after = {p.name: p.read_text() for p in (out / "cases").glob("*.json")}
    assert len(after) == 32 and all(after[name] == text for name, text in first.items())   # none recomputed
    assert not list((out / "cases").glob("*.tmp*"))
    results = xr.open_dataset(out / "results.nc")
    assert np.all(np.isfinite(results.peak_load_pelvis_N.values)) and results.attrs["finished_cases"] == 32


def write(tmp_path, text):
    path = tmp_path / "s.toml"
    path.write_text(textwrap.dedent(text))
    return path


def test_example_study_files_are_valid():
    for path in sorted(p for p in os.listdir("studies") if p.endswith(".toml")):
        study = load_study(os.path.join("studies", path))
        assert study.cases and len({c.case_id for c in study.cases}) == len(study.cases)


def test_valid_study_file_runs(tmp_path):
    path = write(tmp_path, """
        [road]
        type = "pothole"
        amplitude_m = 0.05
        frequency_hz = 5.0
        [run]
        duration_s = 0.5
        [sweep.parameters]
        damper = ["constant", "bilinear"]
        """)
    study = load_study(path)
    summary = run_study(study.cases, tmp_path / "out", run_case, workers=1, progress=False,
                        attributes=study.attributes, grid_axes=study.grid_axes)
    ds = xr.open_dataset(summary.results_file)
    assert list(ds.damper.values) == ["constant", "bilinear"] and ds.attrs["study_name"] == "s"
    assert json.loads(ds.attrs["base_case"])["road"]["type"] == "pothole"


@pytest.mark.parametrize("text, message", [
    ('[road]\namplitud = 0.1\n', "road.amplitud: unknown key"),
    ('[run]\nduration_s = "3"\n', "run.duration_s: expected a number, got str"),
    ('[parameters]\nk3 = -1.0\n', "k3 = -1.0 is out of range"),
    ('[parameters]\nk99 = 1.0\n', "parameters.k99: unknown key"),
    ('[model]\nname = "bus"\n', "model.name = 'bus' is not allowed"),
    ('[sweep.parameters]\nzeta3 = [0.5, -1.0]\n', "sweep.parameters.zeta3[1]: zeta3 = -1.0 is out of range"),
    ('[sweep.parameters]\nzeta3 = 0.5\n', "sweep.parameters.zeta3: expected a non-empty list"),
    ('[sweep.road]\nfrequency_hz = [10.0, "x"]\n', "sweep.road.frequency_hz[1]: expected a number"),
    ('[run]\nstep_s = 0.01\n', "base case: step_s = 0.01 is out of range"),
    ('[roads]\n', "roads: unknown table"),
    ('[parameters]\nd2e = 0.5\n', "parameters: d2e = 0.5 is out of range"),
    ('[parameters]\nk3 = 0.0\n', "parameters.k3: k3 = 0.0 is out of range"),
    ('[road]\namplitude_m = 0.1\nspeed_kmh = -5.0\nlength_m = 1.0\n', "road.speed_kmh: speed_kmh = -5.0 is out of range"),
    ('[run]\nduration_s = 0.0002\n', "base case: step_s = 0.0005 is out of range"),
    ('[sweep.parameters]\nk3 = [1e5, 100000]\n', "sweep.parameters.k3[1]: 100000 repeats [0]"),
    ('[road\n', "not valid TOML"),
    ('[output]\nquantities = ["hic15", "hic36"]\n', "output.quantities[1] = 'hic36' is unknown"),
])
def test_invalid_study_files_name_the_key(tmp_path, text, message):
    with pytest.raises(StudyFileError) as err:
        load_study(write(tmp_path, text))
    assert message in str(err.value)


def test_cli_rejects_an_invalid_study_before_running(tmp_path, ridebio_cli):
    path = write(tmp_path, '[parameters]\nk3 = -1.0\n')
    p = ridebio_cli("run", path, "--out", tmp_path / "o", timeout=60)
    assert p.returncode == 2 and "k3 = -1.0" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "o" / "cases").exists()


def crash_the_worker(spec):
    """A runner whose case with zeta3 = 1 kills its worker process (a segfault, say)."""
    if spec["parameters"]["zeta3"] == 1.0:
        os._exit(3)
    return run_case(spec)


def check_a_case_that_kills_its_worker_harms_no_other_case(tmp_path):
    cases = small_cases(6)
    summary = run_study(cases, tmp_path, crash_the_worker, workers=2, progress=False)
    failed = {f["case_id"] for f in summary.failed}
    assert failed == {c.case_id for c in cases if c.coordinates["zeta3"] == 1.0}
    assert summary.computed == 3


def test_a_case_that_kills_its_worker_harms_no_other_case(tmp_path):
    """Once in the default run; the hang it once caught (a replacement worker under the name of
    one its nanny was restarting, refused by the scheduler: "name taken") came in one run of a
    few, so the slow run repeats it 20 times (below)."""
    check_a_case_that_kills_its_worker_harms_no_other_case(tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("repeat", range(20))
def test_a_case_that_kills_its_worker_harms_no_other_case_many_times(tmp_path, repeat):
    check_a_case_that_kills_its_worker_harms_no_other_case(tmp_path)


def _pid(spec):
    return {"scalars": {"pid": float(os.getpid())}, "dataset": None}


def test_studies_inside_a_shared_cluster_run_on_one_that_survives_a_dead_worker(tmp_path, monkeypatch):
    import exudyn_models.studies.engine as study

    started = []
    monkeypatch.setattr(study, "start_local_cluster", lambda n, start=study.start_local_cluster: started.append(n) or start(n))
    cases = small_cases(3)                       # the second one kills its worker
    with study.shared_local_cluster(2):
        cluster = study._shared_clusters[2]
        first = run_study(cases, tmp_path / "crash", crash_the_worker, workers=2, progress=False)
        second = run_study(cases, tmp_path / "after", run_case, workers=2, progress=False)
        from distributed import Client

        with Client(cluster) as client:
            client.wait_for_workers(2, timeout=60)          # the nannies restart the killed workers
            worker_pids = set(client.run(os.getpid).values())
        pids = run_study(small_cases(6, 0.05), tmp_path / "pids", _pid, workers=2, progress=False)
    assert started == [2] and not study._shared_clusters and cluster.status.name == "closed"
    assert {f["case_id"] for f in first.failed} == {c.case_id for c in cases if c.coordinates["zeta3"] == 1.0}
    assert second.computed == 3 and not second.failed and len(worker_pids) == 2   # the dead worker replaced
    assert set(xr.open_dataset(pids.results_file).pid.values.astype(int)) <= worker_pids   # ran on the shared one
    serial = run_study(cases, tmp_path / "serial", run_case, workers=1, progress=False)
    a, b = xr.open_dataset(serial.results_file), xr.open_dataset(second.results_file)
    for name in a.data_vars:
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)


@pytest.mark.parametrize("workers", [0, -2, 100000, 2.5, True, "2"])
def test_a_shared_cluster_checks_its_size_before_starting(workers, monkeypatch):
    import exudyn_models.studies.engine as study

    monkeypatch.setattr(study, "start_local_cluster", lambda n: pytest.fail("a cluster was started"))
    with pytest.raises(ValueError, match=rf"workers = {workers!r} is out of range: allowed"):
        with study.shared_local_cluster(workers):
            pytest.fail("entered")


def test_a_cluster_without_workers_fails_the_cases_instead_of_waiting(tmp_path, monkeypatch):
    from distributed import Client, LocalCluster

    import exudyn_models.studies.engine as study

    monkeypatch.setattr(study, "NO_WORKER_TIMEOUT_S", 1.0)
    cases = small_cases(2)
    with LocalCluster(n_workers=0, processes=False, dashboard_address=None) as cluster, Client(cluster) as client:
        summary = run_study(cases, tmp_path, run_case, scheduler=client, progress=False)
    assert summary.computed == 0 and len(summary.failed) == 2
    assert all(f["error"] == "RuntimeError: no live dask worker for 1 s; the case was not run" for f in summary.failed)


def sleep_on_the_stiff_seat(spec):
    """A runner whose case with zeta3 = 1 hangs (a solver that never converges, say)."""
    if spec["parameters"]["zeta3"] == 1.0:
        time.sleep(600)
    return run_case(spec)


@pytest.mark.parametrize("workers", [1, 2])
def test_a_case_past_its_timeout_is_recorded_and_the_others_carry_on(tmp_path, workers):
    cases = small_cases(3)                       # zeta3 = 0.25, 1.0, 0.25: a case after the hung one
    summary = run_study(cases, tmp_path, sleep_on_the_stiff_seat, workers=workers, progress=False, case_timeout_s=2)
    hung = [c for c in cases if c.coordinates["zeta3"] == 1.0]
    assert summary.computed == 2 and {f["case_id"] for f in summary.failed} == {c.case_id for c in hung}
    assert all(f["error"] == "TimeoutError: case exceeded case_timeout_s = 2 s" for f in summary.failed)
    record = json.loads((tmp_path / "failures" / f"{hung[0].case_id}.json").read_text())
    assert record["spec"] == hung[0].spec and record["wall_time_s"] >= 2
    ds = xr.open_dataset(summary.results_file)
    assert list(ds.status.values) == ["done", "failed", "done"]


@pytest.mark.parametrize("value", [0, -1.0, float("nan"), float("inf"), "5", True])
def test_case_timeout_is_validated(tmp_path, value):
    with pytest.raises(ValueError, match=r"case_timeout_s = .* is out of range: allowed a finite number > 0"):
        run_study(small_cases(1), tmp_path / "o", run_case, workers=1, progress=False, case_timeout_s=value)
    assert not (tmp_path / "o").exists()


def test_a_local_cluster_has_a_sane_size(tmp_path):
    with pytest.raises(ValueError, match=r"workers = 100000 is out of range: allowed 1 \.\. \d+ on a local cluster"):
        run_study(small_cases(1), tmp_path / "o", run_case, workers=100000, progress=False)
    assert not (tmp_path / "o").exists()


def _environment(names):
    return {name: os.environ.get(name) for name in names}


def test_local_workers_start_without_dasks_malloc_trim_threshold(monkeypatch):
    """dask puts MALLOC_TRIM_THRESHOLD_ into each worker's environment; it freezes glibc's mmap
    threshold: a 60-s random-road sample took 0.80 s on a worker with it, 0.67 s without."""
    from distributed import Client

    from exudyn_models.studies.engine import TRIM_VARIABLE, start_local_cluster

    monkeypatch.delenv(TRIM_VARIABLE, raising=False)
    cluster = start_local_cluster(1)
    try:
        with Client(cluster) as client:
            (seen,) = client.run(_environment, [TRIM_VARIABLE, "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS"]).values()
    finally:
        cluster.close()
    assert seen == {TRIM_VARIABLE: None, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def test_grid_keeps_the_study_order_and_a_failed_case_keeps_its_place(tmp_path):
    path = write(tmp_path, """
        [run]
        duration_s = 0.3
        [sweep.model]
        variant = ["nonlinear", "linearized"]
        [sweep.parameters]
        k3 = [5e5, 1e5]
        """)
    study = load_study(path)
    summary = run_study(study.cases, tmp_path / "out", run_case, workers=1, progress=False, grid_axes=study.grid_axes)
    ds = xr.open_dataset(summary.results_file)
    assert list(ds.variant.values) == ["nonlinear", "linearized"] and list(ds.k3.values) == [5e5, 1e5]
    direct = run_case(study.cases[1].spec)["scalars"]["peak_load_pelvis_N"]   # nonlinear, k3 = 1e5
    assert float(ds.peak_load_pelvis_N.sel(variant="nonlinear", k3=1e5)) == pytest.approx(direct, rel=1e-12)


def test_a_sweep_over_the_time_step_gathers(tmp_path):
    path = write(tmp_path, "[run]\nduration_s = 0.3\n[sweep.run]\nstep_s = [1e-3, 5e-4]\n")
    study = load_study(path)
    summary = run_study(study.cases, tmp_path / "out", run_case, workers=1, progress=False, grid_axes=study.grid_axes)
    assert list(xr.open_dataset(summary.results_file).step_s.values) == [1e-3, 5e-4]


def test_case_ids_follow_the_resolved_spec():
    explicit = copy.deepcopy(DEFAULT_SPEC)
    explicit["parameters"]["k3"] = 500000          # the default, written out (as an integer)
    explicit["run"]["step_s"] = 5e-4               # the default step of the coupled model, written out
    assert transient_case(explicit).case_id == transient_case(copy.deepcopy(DEFAULT_SPEC)).case_id
    other = copy.deepcopy(DEFAULT_SPEC)
    other["parameters"]["k3"] = 4e5
    assert transient_case(other).case_id != transient_case(copy.deepcopy(DEFAULT_SPEC)).case_id


def test_output_quantities_and_accuracy_check(tmp_path):
    path = write(tmp_path, """
        [run]
        duration_s = 1.0
        check_accuracy = true
        [output]
        quantities = ["peak_load_pelvis_N", "hic15"]
        """)
    study = load_study(path)
    scalars = run_case(study.cases[0].spec)["scalars"]
    estimates = {k for k in scalars if k.startswith("estimated_error_")}
    assert set(scalars) - estimates == {"peak_load_pelvis_N", "hic15"}
    assert {"estimated_error_peak_pelvis_rel", "estimated_error_seat_separation_time_s"} <= estimates
    assert 0 < scalars["estimated_error_peak_pelvis_rel"] < 0.01


def test_harmonic_sweep_study_file(tmp_path):
    path = write(tmp_path, """
        [study]
        analysis = "harmonic-sweep"
        [road]
        amplitude_m = 0.001
        [frequencies]
        fmin_hz = 3.0
        fmax_hz = 3.1
        df_hz = 0.1
        direction = "both"
        """)
    study = load_study(path)
    assert [c.coordinates["direction"] for c in study.cases] == ["up", "down"]
    summary = run_study(study.cases, tmp_path / "out", run_case, workers=1, progress=False, grid_axes=study.grid_axes)
    ds = xr.open_dataset(summary.results_file)
    assert list(ds.periodic_points.values) == [2, 2]
    bad = write(tmp_path, '[study]\nanalysis = "harmonic-sweep"\n[road]\namplitude_m = 0.01\n[frequencies]\nfmin_hz = 5.0\nfmax_hz = 2.0\ndf_hz = 0.1\n')
    with pytest.raises(StudyFileError, match="fmax_hz = 2.0 is out of range"):
        load_study(bad)


HALF_CAR_BUMP = """
        [model]
        name = "half-car"
        [road]
        type = "bump"
        amplitude_m = 0.05
        speed_kmh = 20.0
        length_m = 0.5
        [run]
        duration_s = 2.0"""
"""The half car over a 5 cm bump of 0.5 m at 20 km/h (indented like the texts it starts)."""


def test_half_car_transient_study_gives_scalars_per_axle_and_passenger(tmp_path):
    text = HALF_CAR_BUMP + """
        [output]
        quantities = [%s]
        [sweep.parameters]
        k3 = [5e4, 1.25e5]
        """
    wanted = ["driver_hic15", "rear_hic15", "rear_peak_load_pelvis_N", "front_tyre_liftoff_s", "rear_d2_max_m",
              "peak_abs_acceleration_rear_pelvis_m_s2"]
    study = load_study(write(tmp_path, text % ", ".join(f'"{q}"' for q in wanted)))
    summary = run_study(study.cases, tmp_path / "out", run_case, workers=1, progress=False, grid_axes=study.grid_axes)
    ds = xr.open_dataset(summary.results_file)
    assert set(wanted) <= set(ds.data_vars)
    # the rear passenger, 0.75 m behind the centre of mass, is shaken harder (README: HIC15
    # 0.0024 against 0.0009 at the default seat)
    assert (ds.rear_hic15.values > 1.5 * ds.driver_hic15.values).all()
    with pytest.raises(StudyFileError, match="output.quantities\\[0\\] = 'hic15' is unknown for model half-car"):
        load_study(write(tmp_path, text % '"hic15"'))


def test_half_car_harmonic_study_needs_the_speed_and_sweeps_over_it(tmp_path):
    base = ('[study]\nanalysis = "harmonic-sweep"\n[model]\nname = "half-car"\n[frequencies]\nfmin_hz = 3.0\n'
            'fmax_hz = 3.1\ndf_hz = 0.1\ndirection = "up"\n')
    with pytest.raises(StudyFileError, match="road: model half-car has road contacts at different places"):
        load_study(write(tmp_path, base + "[road]\namplitude_m = 0.001\n"))
    with pytest.raises(StudyFileError, match="road.speed_kmh: speed_kmh = -40.0 is out of range: allowed a finite number > 0"):
        load_study(write(tmp_path, base + "[road]\namplitude_m = 0.001\nspeed_kmh = -40.0\n"))
    study = load_study(write(tmp_path, base + "[road]\namplitude_m = 0.001\n[sweep.road]\nspeed_kmh = [40.0, 80.0]\n"))
    assert [c.spec["sweep"]["speed_kmh"] for c in study.cases] == [40.0, 80.0]
    assert study.grid_axes == ["speed_kmh", "direction"]
    summary = run_study(study.cases, tmp_path / "out", run_case, workers=1, progress=False, grid_axes=study.grid_axes)
    assert not summary.failed
    sweeps = [xr.open_dataset(tmp_path / "out" / "cases" / f"{c.case_id}.nc") for c in study.cases]
    # the same sine road at another speed: another phase between the axles, another pitch response
    pitch = [float(ds.rms_acceleration_body_pitch.values[0]) for ds in sweeps]
    assert abs(pitch[0] / pitch[1] - 1) > 0.05
    assert {"front_tyre_liftoff", "rear_seat_separation", "transmissibility_driver_pelvis"} <= set(sweeps[0].data_vars)


def test_random_road_study_file_runs_each_ensemble_and_a_sample_reruns(tmp_path, ridebio_cli):
    """`ridebio run` on a random-road study: one ensemble per swept speed, reduced to its files;
    `ridebio random --sample K` with the same seed rebuilds sample K exactly."""
    path = write(tmp_path, """
        [study]
        analysis = "random-road"
        [model]
        name = "quarter-car"
        [road]
        road_class = "B"
        length_m = 800.0
        f_max_hz = 25.0
        [ensemble]
        samples = 2
        seed = 4
        [sweep.road]
        speed_kmh = [100.0, 120.0]
        """)
    out = tmp_path / "o"
    report = ridebio_cli.json("run", path, "--out", out, "--workers", "1", "--json", timeout=240)
    assert [e["coordinates"]["speed_kmh"] for e in report["ensembles"]] == [100.0, 120.0]
    assert all(e["samples"] == 2 and e["damper"] == "constant" for e in report["ensembles"])
    assert (out / "ensemble_speed_kmh_120.0.nc").exists() and (out / "ensemble_speed_kmh_120.0_psd.png").exists()
    ds = xr.open_dataset(out / "results.nc")
    assert dict(ds.sizes) == {"speed_kmh": 2, "sample": 2}
    rerun = ridebio_cli.json("random", "--road-class", "B", "--speed-kmh", "120", "--length", "800", "--samples", "2",
                             "--seed", "4", "--model", "quarter-car", "--sample", "1", "--out", tmp_path / "s", "--json")
    rms = rerun["rms_acceleration_m_s2"]["body"]
    assert rms == pytest.approx(float(ds.rms_acceleration_body_m_s2.sel(speed_kmh=120.0, sample=1)), rel=1e-12)


@pytest.mark.parametrize("text, message", [
    ('[road]\nroad_class = "B"\nspeed_kmh = 60.0\nlength_m = 1000.0\nf_max_hz = 25.0\n', "ensemble.samples: missing"),
    ('[ensemble]\nsamples = 0\n[road]\nroad_class = "B"\nspeed_kmh = 60.0\nlength_m = 1000.0\nf_max_hz = 25.0\n',
     "ensemble.samples: samples = 0 is out of range: allowed an integer >= 1"),
    ('[ensemble]\nsamples = 2\n[road]\nroad_class = "B"\nspeed = 60.0\n', "road.speed: unknown key"),
    ('[ensemble]\nsamples = 2\n[road]\nroad_class = "B"\nlength_m = 1000.0\nf_max_hz = 25.0\n'
     '[sweep.road]\nspeed_kmh = [60.0, 200.0]\n', "sweep.road.speed_kmh[1]: length_m = 1000.0 is out of range"),
    ('[ensemble]\nsamples = 2\n[road]\nroad_class = "Q"\nspeed_kmh = 60.0\nlength_m = 1000.0\nf_max_hz = 25.0\n',
     "road class = 'Q' is unknown"),
    ('[ensemble]\nsamples = 2\n[model]\nname = "biodynamic"\n', "model.name = 'biodynamic' is not allowed"),
])
def test_invalid_random_road_study_files_name_the_key(tmp_path, text, message):
    with pytest.raises(StudyFileError) as err:
        load_study(write(tmp_path, '[study]\nanalysis = "random-road"\n' + text))
    assert message in str(err.value)


def test_vehicle_table_moves_seats_and_is_validated(tmp_path):
    text = HALF_CAR_BUMP + """
        [output]
        quantities = ["driver_hic15", "rear_hic15"]
        [sweep.vehicle]
        rear_x_m = [-1.2, -0.75, -0.3, 0.0]
        """
    study = load_study(write(tmp_path, text))
    summary = run_study(study.cases, tmp_path / "out", run_case, workers=1, progress=False, grid_axes=study.grid_axes)
    ds = xr.open_dataset(summary.results_file)
    hic = ds.rear_hic15.values
    # the further the seat from the centre of mass, the more pitch it feels: HIC falls towards x = 0
    assert list(ds.rear_x_m.values) == [-1.2, -0.75, -0.3, 0.0] and (np.diff(hic) < 0).all() and hic[0] > 3 * hic[-1]
    # the driver sits where he was: his HIC changes only through the coupling (a few %)
    assert np.ptp(ds.driver_hic15.values) < 0.1 * ds.driver_hic15.values.mean()
    bad = text.replace("rear_x_m = [-1.2, -0.75, -0.3, 0.0]",
                       "rear_x_m = [-1.6]\nback_x_m = [0.1]\npassengers = [1]") + "[vehicle]\nbody_mass_kg = -5.0\n"
    with pytest.raises(StudyFileError) as err:
        load_study(write(tmp_path, bad))
    for message in ("sweep.vehicle.passengers: cannot be swept", "vehicle.body_mass_kg: body_mass_kg = -5.0 is out of range",
                    "sweep.vehicle.rear_x_m[0]: passengers['rear'] x = -1.6 is out of range: allowed -1.5 .. 1.3 m",
                    "sweep.vehicle.back_x_m[0]: back_x_m: no passenger 'back'; passengers: driver, rear"):
        assert message in str(err.value)
    with pytest.raises(StudyFileError, match="the coupled model takes no vehicle parameters"):
        load_study(write(tmp_path, '[vehicle]\nbody_mass_kg = 700.0\n'))


def test_vehicle_table_in_harmonic_and_random_road_studies(tmp_path):
    vehicle = '[vehicle]\npassengers = [["solo", 0.2]]\n'
    harmonic = load_study(write(tmp_path, '[study]\nanalysis = "harmonic-sweep"\n[model]\nname = "half-car"\n' + vehicle +
                                '[road]\namplitude_m = 0.001\nspeed_kmh = 50.0\n[frequencies]\nfmin_hz = 2.0\n'
                                'fmax_hz = 2.0\ndf_hz = 0.1\ndirection = "up"\n'))
    out = run_case(harmonic.cases[0].spec)["dataset"]
    assert "transmissibility_solo_pelvis" in out and "transmissibility_driver_pelvis" not in out
    assert "solo at x = +0.20 m" in out.attrs["model_notes"]
    random = load_study(write(tmp_path, '[study]\nanalysis = "random-road"\n[model]\nname = "half-car"\n' + vehicle +
                              '[road]\nroad_class = "A"\nspeed_kmh = 60.0\nlength_m = 400.0\nf_max_hz = 20.0\n'
                              '[ensemble]\nsamples = 1\n'))
    assert random.ensembles[0]["vehicle"] == {"passengers": [["solo", 0.2]]}
    default = load_study(write(tmp_path, '[study]\nanalysis = "random-road"\n[model]\nname = "half-car"\n'
                               '[road]\nroad_class = "A"\nspeed_kmh = 60.0\nlength_m = 400.0\nf_max_hz = 20.0\n'
                               '[ensemble]\nsamples = 1\n'))
    assert random.cases[0].case_id != default.cases[0].case_id
