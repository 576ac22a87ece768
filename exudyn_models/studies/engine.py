"""The study engine: run a list of cases on dask.distributed, resumably, one file per case.

- ``workers=1`` runs serially in this process (for debugging); otherwise the cases go to a
  ``distributed.LocalCluster`` with that many single-threaded worker processes (default: all
  cores), or to an existing scheduler given by address (``scheduler="tcp://host:port"``, e.g.
  one started by dask-jobqueue on SLURM/PBS). Inside ``with shared_local_cluster(workers):``
  every study of that many local workers runs on one cluster, started once (a reproduction's
  thirteen studies would otherwise start thirteen, each costing about 4.7 s: the start and the
  new workers' imports and caches).
- Each finished case is written at once to ``OUT/cases/<case_id>.json`` (spec and scalar
  results; histories, if asked for, to ``<case_id>.nc``), atomically. A rerun skips every case
  whose record checks out (:meth:`_Store.problem`), so a killed study resumes losing nothing
  finished; a damaged, stale or foreign record is moved to ``OUT/quarantine/`` with a warning,
  and its case is computed again.
- A case that raises, kills its worker or outlasts ``case_timeout_s`` is written to
  ``OUT/failures/<case_id>.json`` (spec, error, traceback); the rest carry on, and a rerun
  retries it.
- Results depend only on each case's spec, never on the worker or the order: the same study
  gives the same numbers with any number of workers.
- At the end ``OUT/results.nc`` (xarray, NetCDF) gathers every finished case, on the grid of
  the sweep axes where the cases form one, with the study's description in its attributes;
  ``OUT/summary.json`` lists counts, failures and timings.
"""
from __future__ import annotations

import contextlib
import dataclasses
import errno
import hashlib
import itertools
import json
import logging
import math
import multiprocessing
import os
import re
import shutil
import signal
import sys
import time
import traceback
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from exudyn_models.core import interrupts, json_output
from exudyn_models.core.errors import InputError, RidebioError
from exudyn_models.core.files import write_json, write_netcdf
from exudyn_models.core.interrupts import stop_requested
from exudyn_models.core.progress import ProgressFactory, progress_factory
from exudyn_models.model.parameters import HalfCarParameters, ModelParameters
from exudyn_models.studies.registry import CASE_FORMAT_VERSIONS
from postprocess.datasets.described import describe, scalar_attributes

CHUNKS_PER_WORKER = 4
MAX_CHUNK = 8
"""Cases are sent to the workers in chunks of up to MAX_CHUNK: a 20-ms case costs a few ms of
dask scheduling on its own (benchmarks/bench_batch.py). Chunks take every k-th case, so each
mixes the sweep's cheap and costly corners. A chunk's cases are written as soon as the chunk
returns, so a killed study loses at most the chunks in flight."""


@dataclass(frozen=True)
class Case:
    """One case: its id (a hash of what determines its result), the spec, and its sweep coordinates."""

    case_id: str
    spec: dict
    coordinates: dict = field(default_factory=dict)


def _normalised(value):
    """Numbers as floats, so 1e5 and 100000 give the same case id."""
    if isinstance(value, dict):
        return {k: _normalised(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_normalised(v) for v in value]
    if isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value


def make_case(spec: dict, coordinates: dict | None = None, key: dict | None = None) -> Case:
    """A case whose id is a hash of ``key`` (default: the spec), independent of its place in the study.

    Give as ``key`` everything that determines the result (for transient cases
    :func:`exudyn_models.studies.cases.case_key`: the fully resolved spec and a results version), so a
    rerun after a change of defaults or of the code's results computes anew instead of reusing
    stale files.
    """
    digest = hashlib.sha1(json.dumps(_normalised(spec if key is None else key), sort_keys=True).encode())
    return Case(digest.hexdigest()[:16], spec, dict(coordinates or {}))


class CasesFailed(RidebioError, RuntimeError):
    """Some cases of a study failed, and what needs all of them (a sweep's figures) cannot go on;
    the finished cases are kept."""


@dataclass
class StudySummary:
    """What a study run did: counts, failures [{case_id, coordinates, error}], wall time [s]."""

    total: int
    skipped: int
    computed: int
    failed: list
    wall_time_s: float
    workers: str
    results_file: str | None
    quarantined: list = field(default_factory=list)
    """Records moved to quarantine/ [{file, moved_to, reason}]."""
    warned: list = field(default_factory=list)
    """Finished cases whose results left the model's meaningful range [{case_id, coordinates, warnings}]."""

    def as_dict(self) -> dict:
        return dict(self.__dict__)


START_TOPIC = "ridebio-case-start"
"""Dask event topic on which a task with a deadline reports that it starts, where and in which process."""


def _guarded_chunk(runner: Callable, specs: list, announce: bool = False) -> list:
    """Run a few cases in one task (less scheduling per case); each one guarded.

    With ``announce`` the task first tells the client (a dask event) that it starts: the
    scheduler knows a task is assigned to a worker, not when it begins to run there."""
    if announce:
        from distributed import get_worker  # dask is imported where it runs: the command line imports this module

        worker = get_worker()
        worker.log_event(START_TOPIC, {"key": worker.get_current_task(), "worker": worker.address,
                                       "pid": os.getpid()})
    return [_guarded(runner, spec) for spec in specs]


def chunk_size(cases: int, workers: int) -> int:
    """Cases per dask task: about CHUNKS_PER_WORKER tasks per worker, at most MAX_CHUNK cases each."""
    return max(1, min(MAX_CHUNK, cases // (CHUNKS_PER_WORKER * workers)))


def _guarded(runner: Callable, spec: dict) -> dict:
    """Run one case on a worker; an exception becomes a failure record instead of propagating."""
    start = time.perf_counter()
    try:
        out = runner(spec)
        out["ok"] = True
    except KeyboardInterrupt:                     # a stop signal: the run stops, the case is not a failure
        out = {"ok": False, "interrupted": True}
    except Exception as err:  # noqa: BLE001 - every failure of a case is recorded, none stops the study
        if stop_requested():                      # the signal, caught below as another error (an import's)
            out = {"ok": False, "interrupted": True}
        else:
            out = {"ok": False, "error": f"{type(err).__name__}: {err}", "traceback": traceback.format_exc()}
    out["case_wall_time_s"] = time.perf_counter() - start
    out["pid"] = os.getpid()
    return out


STORE_FORMAT = 2
"""Version of the case and failure records; a record without it (or of another) is not trusted.
Format 2 added the content checksums (``checksum``, ``dataset_sha256``) and ``format_version``:
records of format 1 cannot be verified and are computed again."""


def record_checksum(record: dict) -> str:
    """SHA-256 of a record's content as stored (its JSON, keys sorted, without ``checksum``):
    what :meth:`_Store.problem` recomputes to find an edited or damaged record."""
    stored = json.loads(json_output.dumps({k: v for k, v in record.items() if k != "checksum"}))   # NaN as null
    return hashlib.sha256(json.dumps(stored, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def file_sha256(path: Path) -> str:
    """SHA-256 of a file's bytes (a record's dataset)."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _format_version(spec: dict) -> int | None:
    """The case format version of a spec's analysis (:data:`~exudyn_models.studies.registry.CASE_FORMAT_VERSIONS`)."""
    return CASE_FORMAT_VERSIONS.get(spec.get("analysis", "transient")) if isinstance(spec, dict) else None


def _canonical(spec) -> str:
    """A spec as the text two equal specs share (numbers as floats, keys sorted)."""
    return json.dumps(_normalised(spec), sort_keys=True)


def _move(source: Path, target: Path) -> None:
    """Move a file, also to another file system (a rename there fails with EXDEV: copy, then delete)."""
    try:
        os.replace(source, target)
    except OSError as err:
        if err.errno != errno.EXDEV:
            raise
        shutil.copy2(source, target)
        source.unlink()


def _stale_tmp(path: Path) -> bool:
    """Whether ``path`` is a ``*.json.tmp<pid>`` or ``*.nc.tmp<pid>`` file of an atomic write whose process is gone."""
    match = re.fullmatch(r".+\.(json|nc)\.tmp(\d+)", path.name)
    if match is None:
        return False
    pid = int(match.group(2))
    if pid == os.getpid():
        return True                      # this process completes every write it starts
    try:
        os.kill(pid, 0)
    except (ProcessLookupError, OverflowError):
        return True
    except OSError:
        return False                     # alive under another user
    return False                         # alive: maybe a second run writing here


class _Store:
    """The output folder: which cases are finished, and writing a finished or failed case.

    The records of the study's cases are read and checked once, when the store is opened; from
    then on the store knows what it wrote itself, so a study is not slowed by rereading."""

    def __init__(self, out: Path, cases: list[Case]):
        self.out = out
        self.cases = out / "cases"
        self.failures = out / "failures"
        self.quarantine = out / "quarantine"
        self.cases.mkdir(parents=True, exist_ok=True)
        self.failures.mkdir(parents=True, exist_ok=True)
        self.quarantined: list[dict] = []
        self._done: dict[str, dict] = {}
        self._failed: dict[str, dict] = {}
        for folder in (out, self.cases, self.failures):   # left by a killed write: never read, only in the way
            for tmp in folder.glob("*.tmp*"):
                if _stale_tmp(tmp):
                    tmp.unlink(missing_ok=True)
        for case in cases:
            self._admit(case)

    def _admit(self, case: Case) -> None:
        """Trust a case's record and failure record if they check out, else quarantine them."""
        path = self.cases / f"{case.case_id}.json"
        record, reason = self.problem(path, case, failure=False)
        if reason:
            self._move_aside(path, self.cases / f"{case.case_id}.nc", reason)
        elif record is not None:
            self._done[case.case_id] = record
        path = self.failures / f"{case.case_id}.json"
        if case.case_id in self._done:
            path.unlink(missing_ok=True)         # left by a kill between the case's write and this cleanup
            return
        record, reason = self.problem(path, case, failure=True)
        if reason:
            self._move_aside(path, None, reason)
        elif record is not None:
            self._failed[case.case_id] = record

    def problem(self, path: Path, case: Case, failure: bool) -> tuple[dict | None, str | None]:
        """(record, None) if the record at ``path`` can be trusted as ``case``'s, (None, None) if
        there is none, (None, reason) if it is bad: not a JSON object, of another store format,
        another case's or another spec's, of another case format version (a changed reduction),
        scalars that are not numbers, content that does not match its checksum (an edited
        value, a null, NaN or missing scalar, a changed ``dataset_file``), or a dataset that is
        missing or whose bytes do not match the record's ``dataset_sha256`` (replaced, edited,
        truncated)."""
        try:
            text = path.read_text()
        except FileNotFoundError:
            return None, None
        except (OSError, UnicodeDecodeError) as err:
            return None, f"unreadable ({type(err).__name__}: {err})"
        try:
            record = json.loads(text)
        except ValueError as err:
            return None, f"not valid JSON ({err}){' - an empty file' if not text.strip() else ''}"
        if not isinstance(record, dict):
            return None, f"not a JSON object but {type(record).__name__}"
        if record.get("store_format") != STORE_FORMAT:
            return None, f"store_format = {record.get('store_format')!r}: allowed {STORE_FORMAT} (written by another version)"
        if record.get("case_id") != case.case_id:
            return None, f"case_id = {record.get('case_id')!r} is not the file's {case.case_id!r} (a copy?)"
        if _canonical(record.get("spec")) != _canonical(case.spec):
            return None, "its spec is not the case's spec (edited, or from another study?)"
        if record.get("format_version") != _format_version(case.spec):
            return None, (f"format_version = {record.get('format_version')!r}: allowed {_format_version(case.spec)} "
                          "(reduced by another version of the code)")
        if failure and not isinstance(record.get("error"), str):
            return None, "error: expected a string"
        scalars = record.get("scalars") if not failure else {}
        if not isinstance(scalars, dict):
            return None, "scalars: expected an object"
        for name, value in scalars.items():
            if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))):
                return None, f"scalars.{name} = {value!r}: expected a number or null"
        if record.get("checksum") != record_checksum(record):
            return None, "its content does not match its checksum (edited or damaged)"
        if failure:
            return record, None
        nc = path.with_suffix(".nc")
        if record.get("dataset_file") is not None:
            if not nc.exists():
                return None, f"{nc.name}, its dataset, is missing"
            if file_sha256(nc) != record.get("dataset_sha256"):
                return None, f"{nc.name}, its dataset, does not match the record's dataset_sha256 (replaced or damaged)"
        elif case.spec.get("output", {}).get("histories"):
            return None, f"{nc.name}, its dataset (histories), is missing"
        return record, None

    def _move_aside(self, path: Path, companion: Path | None, reason: str) -> None:
        """Move a bad record (and its dataset) to quarantine/ under a new name, and say so on stderr."""
        self.quarantine.mkdir(exist_ok=True)
        stamp = time.strftime("%Y%m%dT%H%M%S")
        files = [p for p in (path, companion) if p is not None and p.exists()]
        for n in itertools.count():
            suffix = f".{stamp}" + (f"-{n}" if n else "")
            if not any((self.quarantine / (p.name + suffix)).exists() for p in files):
                break
        for p in files:
            target = self.quarantine / (p.name + suffix)
            _move(p, target)
            why = reason if p == path else f"belongs to {path.name}: {reason}"
            self.quarantined.append({"file": str(p), "moved_to": str(target), "reason": why})
            print(f"warning: {p}: {why}; moved to {target}, the case will be run again", file=sys.stderr)

    def finished(self, case: Case) -> bool:
        return case.case_id in self._done

    def write(self, case: Case, out: dict) -> None:
        if out.get("interrupted"):                 # stopped by a signal where it ran: nothing recorded, the run stops
            raise KeyboardInterrupt
        record = {"store_format": STORE_FORMAT, "case_id": case.case_id, "format_version": _format_version(case.spec),
                  "coordinates": case.coordinates, "spec": case.spec, "settings": out.get("settings", {}),
                  "wall_time_s": out["case_wall_time_s"], "pid": out["pid"], "finished_at": time.time(),
                  "warnings": out.get("warnings", [])}
        failure = self.failures / f"{case.case_id}.json"
        if not out["ok"]:
            record.update(error=out["error"], traceback=out["traceback"])
            record["checksum"] = record_checksum(record)
            write_json(failure, record)
            self._failed[case.case_id] = record
            return
        record["dataset_file"] = None
        if out.get("dataset") is not None:
            nc = write_netcdf(self.cases / f"{case.case_id}.nc", out["dataset"])
            record.update(dataset_file=nc.name, dataset_sha256=file_sha256(nc))
        record["scalars"] = out["scalars"]
        record["checksum"] = record_checksum(record)
        write_json(self.cases / f"{case.case_id}.json", record)  # marks it done
        self._done[case.case_id] = record
        failure.unlink(missing_ok=True)
        self._failed.pop(case.case_id, None)

    def load(self, case: Case) -> dict | None:
        return self._done.get(case.case_id)

    def failure(self, case: Case) -> dict | None:
        return self._failed.get(case.case_id)


def _timeout_record(case_timeout_s: float, wall_time_s: float, pid: int) -> dict:
    """The failure of a case ended at its deadline (in the form of :func:`_guarded`'s result)."""
    return {"ok": False, "error": f"TimeoutError: case exceeded case_timeout_s = {case_timeout_s:g} s",
            "traceback": "", "case_wall_time_s": wall_time_s, "pid": pid}


def _child_main(conn, runner: Callable) -> None:
    """The loop of a :class:`_CaseProcess`: a spec in, its guarded result out, until None."""
    interrupts.ignore()                            # Ctrl-C is the parent's to act on; it ends this process
    conn.send("ready")
    while (spec := conn.recv()) is not None:
        conn.send(_guarded(runner, spec))


CHILD_START_TIMEOUT_S = 120.0
"""Longest wait for a case process to start and import the runner."""


class _CaseProcess:
    """One child process that runs the serial cases one by one, so that a case past its deadline
    (or one that kills its process) can be ended without ending the study; replaced when it is."""

    def __init__(self, runner: Callable):
        self.runner = runner
        self.process = None

    def _start(self) -> None:
        context = multiprocessing.get_context("spawn")   # no fork of a process with threads (tqdm's)
        self.conn, child = context.Pipe()
        self.process = context.Process(target=_child_main, args=(child, self.runner), daemon=True)
        self.process.start()
        child.close()
        if not self.conn.poll(CHILD_START_TIMEOUT_S):
            self.close()
            raise RuntimeError(f"the case process did not start within {CHILD_START_TIMEOUT_S:g} s")
        self.conn.recv()

    def run(self, spec: dict, case_timeout_s: float) -> dict:
        """The case's guarded result, or a failure if it outlasts its deadline or kills the process."""
        if self.process is None:
            self._start()
        start = time.perf_counter()
        pid = self.process.pid
        self.conn.send(spec)
        if self.conn.poll(case_timeout_s):
            try:
                return self.conn.recv()
            except EOFError:                        # the process died on the case
                self.process.join()
                code = self.process.exitcode
                self.process = None
                return {"ok": False, "error": f"RuntimeError: the case's process died (exit code {code})",
                        "traceback": "", "case_wall_time_s": time.perf_counter() - start, "pid": pid}
        self.close()
        return _timeout_record(case_timeout_s, time.perf_counter() - start, pid)

    def close(self) -> None:
        if self.process is not None:
            self.process.kill()
            self.process.join()
            self.process = None


def _run_serial(todo, runner, store, bar, case_timeout_s):
    """In this process (a debugger sees the case), or with a deadline in a child process."""
    child = _CaseProcess(runner) if case_timeout_s is not None else None
    try:
        for case in todo:
            store.write(case, _guarded(runner, case.spec) if child is None else child.run(case.spec, case_timeout_s))
            bar.update(1)
    finally:
        if child is not None:
            child.close()


TRIM_VARIABLE = "MALLOC_TRIM_THRESHOLD_"
"""The glibc variable dask sets in every worker's environment (64 KiB) so that freed memory goes
back to the system at once. Setting it also freezes glibc's mmap threshold at 128 KiB, so every
array above it (a 60-s history of 60,000 samples is 480 KB) is mapped and unmapped again, page
by page: a 60-s random-road sample took 0.80 s on a worker with it, 0.67 s without and 0.63 s
in-process (benchmarks/bench_batch.py --part ensemble); its Welch PSDs alone took 3.2x as long."""

LEAN_WORKER_CONFIG = {"distributed.worker.profile.enabled": False,
                      "distributed.admin.system-monitor.gil.enabled": False,
                      f"distributed.nanny.pre-spawn-environ.{TRIM_VARIABLE}": None,
                      "distributed.scheduler.worker-saturation": 1.0,
                      "distributed.scheduler.allowed-failures": 0}
"""Settings of the embedded cluster: no statistical profiler or GIL monitor, which take CPU from
the cases on a small machine; no :data:`TRIM_VARIABLE` in the workers' environment (None: dask's
nanny leaves it out; its other variables, one thread for OpenMP, MKL and OpenBLAS, stay), so a
worker allocates as this process does and keeps its largest case's memory for the next; one
task per single-threaded worker at a time (dask's default saturation 1.1 queues a second one),
so that a case that kills its worker takes no innocent task queued behind it down with it; and
no reruns by the scheduler of a task whose worker died (its default: three), which would kill
three more workers: the engine reruns such a case once, alone."""


_fresh_names = itertools.count(1)


def start_local_cluster(workers: int):
    """A LocalCluster of single-threaded worker processes, configured for short CPU-bound tasks."""
    import dask  # here, not at the top: importing the engine must start (and load) no dask
    from distributed import LocalCluster

    class Cluster(LocalCluster):
        """Workers added by ``scale`` get names never used before: a worker's name is its nanny's,
        and a new nanny under the name of one still restarting its dead worker would clash with it
        (the scheduler refuses the second: "name taken") and leave the cluster short of a worker."""

        def _new_worker_name(self, worker_number):
            return f"replacement-{next(_fresh_names)}"

    with dask.config.set(LEAN_WORKER_CONFIG), warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*already in use.*")   # another cluster holds the default port
        return Cluster(n_workers=workers, threads_per_worker=1, processes=True,
                       dashboard_address=None, silence_logs=logging.CRITICAL)   # a worker at a closed cluster: no tracebacks


_shared_clusters: dict[int, object] = {}
"""Local clusters of :func:`shared_local_cluster` by their number of workers."""


@contextlib.contextmanager
def shared_local_cluster(workers: int | None = None):
    """Within it, every study on a local cluster of ``workers`` (default: all cores) worker
    processes runs on this one cluster, started on entering and closed on leaving, instead of
    starting and closing its own. A study that loses workers still has them replaced
    (:class:`_WorkerWatch`); the workers keep the modules they imported between studies. With
    ``workers = 1`` (serial studies) or one such cluster already open it does nothing."""
    check_workers(workers)
    n = workers or os.cpu_count() or 1
    if n == 1 or n in _shared_clusters:
        yield
        return
    cluster = _shared_clusters[n] = start_local_cluster(n)
    try:
        yield
    finally:
        del _shared_clusters[n]
        cluster.close()


MAX_WORKERS_PER_CORE = 4
"""A local cluster has at most this many workers per core: the cases are CPU-bound and
single-threaded, so more than one per core gains nothing, and each worker process takes some
100 MB; the margin is for a machine that reports fewer cores than it lends. An external
scheduler is not limited."""


def max_local_workers() -> int:
    return MAX_WORKERS_PER_CORE * (os.cpu_count() or 1)


def check_workers(workers: int | None, local: bool = True) -> None:
    """ValueError unless ``workers`` is None (all cores) or an integer >= 1, on a ``local``
    cluster at most :func:`max_local_workers`."""
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InputError(f"workers = {workers!r} is out of range: allowed an integer >= 1")
    if workers is not None and local and workers > max_local_workers():
        raise InputError(f"workers = {workers} is out of range: allowed 1 .. {max_local_workers()} on a local cluster "
                         f"({MAX_WORKERS_PER_CORE} per core, {os.cpu_count()} cores); more on an external scheduler")


RESULT_TIMEOUT_S = 60.0
"""Longest wait for the result of a task dask reported finished; past it the task counts as lost."""

EXTERNAL_PARALLELISM = 16
"""Workers assumed for chunking on an external scheduler, whose workers may still be starting."""

POLL_S = 0.05
"""Pause of the client's loop when no task has finished. The workers do not wait for it: every
task is submitted at the start."""

WORKER_CHECK_S = 1.0
"""Interval of the checks of the workers alive."""

WORKER_GRACE_S = 20.0
"""Time a local cluster may lack a worker (a nanny restarts a dead one in a few seconds) before
the missing ones are replaced by new workers."""

NO_WORKER_TIMEOUT_S = 300.0
"""Time without any live worker after which the cases left are recorded as failed (a rerun
retries them) instead of waiting for ever: workers that die on starting, or an external
scheduler whose workers are gone."""


class _WorkerWatch:
    """Notices a cluster short of workers: on a local cluster replaces the missing ones after
    WORKER_GRACE_S, and gives up after NO_WORKER_TIMEOUT_S without a single live worker."""

    def __init__(self, client, cluster, workers: int):
        self.client, self.cluster, self.workers = client, cluster, workers
        self.short_since = self.none_since = None
        self.next_check = time.monotonic() + WORKER_CHECK_S

    def hopeless(self) -> bool:
        """Whether the cluster has had no live worker for NO_WORKER_TIMEOUT_S (checked at most every WORKER_CHECK_S)."""
        now = time.monotonic()
        if now < self.next_check:
            return False
        self.next_check = now + WORKER_CHECK_S
        live = len(self.client.nthreads())
        self.none_since = (self.none_since or now) if live == 0 else None
        if self.cluster is not None:
            self.short_since = (self.short_since or now) if live < self.workers else None
            if self.short_since is not None and now - self.short_since > WORKER_GRACE_S:
                self.short_since = now                   # and again after another grace period
                self._replace_missing()
        return self.none_since is not None and now - self.none_since > NO_WORKER_TIMEOUT_S

    def _replace_missing(self) -> None:
        """Drop the workers whose nanny gave up (closing it), then add new ones under new names."""
        live = {w.get("name") for w in self.cluster.scheduler_info["workers"].values()}
        self.cluster.scale(len(live & set(self.cluster.worker_spec)))  # drops the specs not running first
        self.cluster.scale(self.workers)


def _end_worker(client, cluster, address: str, pid: int) -> None:
    """End a worker stuck in a case: its process killed (on a local cluster, even in C code
    holding the GIL; its nanny starts a new one), or restarted by its nanny elsewhere."""
    if cluster is not None:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass                                    # it has died on its own meanwhile
    else:
        client.restart_workers([address], raise_for_error=False)


def _run_dask(todo, runner, store, bar, workers, scheduler, case_timeout_s):
    from distributed import Client, as_completed  # as in start_local_cluster: dask only when a study runs on it

    own_client = not isinstance(scheduler, Client)
    if isinstance(scheduler, Client):
        cluster, client = None, scheduler
    elif scheduler:
        cluster, client = None, Client(scheduler)
    else:
        cluster = _shared_clusters.get(workers) or start_local_cluster(workers)
        client = Client(cluster)
        from exudyn_models.studies import worker_signals  # it imports dask: only for a study on a local cluster

        worker_signals.register(client)
    try:
        parallel = workers if cluster is not None else max(EXTERNAL_PARALLELISM, len(client.scheduler_info()["workers"]))
        n = chunk_size(len(todo), parallel) if case_timeout_s is None else 1   # a deadline per case
        count = -(-len(todo) // n)
        chunks = [todo[i::count] for i in range(count)]   # interleaved: neighbours in a sweep cost alike
        started = {}                                       # task key -> (time it started, worker, pid)
        if case_timeout_s is not None:
            client.subscribe_topic(START_TOPIC, lambda event: started.__setitem__(
                event[1]["key"], (time.monotonic(), event[1]["worker"], event[1]["pid"])))

        def submit(chunk):
            future = client.submit(_guarded_chunk, runner, [c.spec for c in chunk], case_timeout_s is not None,
                                   key=f"cases-{chunk[0].case_id}-{len(chunk)}-{time.monotonic_ns()}", pure=False)
            futures[future.key] = (future, chunk)
            return future

        futures = {}                                       # task key -> (future, its cases)
        pending = as_completed([submit(chunk) for chunk in chunks])
        retried = set()
        watch = _WorkerWatch(client, cluster, workers)
        while futures:
            ready = pending.next_batch(block=False)
            for future in ready:
                if future.key not in futures:
                    continue                               # timed out and recorded already
                _, chunk = futures.pop(future.key)
                started.pop(future.key, None)
                try:
                    outs = future.result(timeout=RESULT_TIMEOUT_S)   # reported done: a wait means it was lost
                except Exception as err:  # noqa: BLE001 - a worker died (KilledWorker) or the task was lost
                    # Run the cases again alone (each once more): a healthy case that only shared a dying
                    # worker then succeeds, and only the case that kills workers is recorded as failed.
                    # The nannies restart dead workers; the watch replaces those they give up on.
                    again = [c for c in chunk if len(chunk) > 1 or c.case_id not in retried]
                    if again:
                        for case in again:
                            retried.add(case.case_id)
                            pending.add(submit([case]))
                        continue
                    outs = [{"ok": False, "error": f"{type(err).__name__}: {err}", "traceback": traceback.format_exc(),
                             "case_wall_time_s": float("nan"), "pid": -1}]
                for case, out in zip(chunk, outs):
                    store.write(case, out)
                bar.update(len(chunk))
            now = time.monotonic()
            for key, (t0, address, pid) in list(started.items()):
                if key not in futures:
                    del started[key]                       # its start was reported after its result
                elif now - t0 > case_timeout_s:
                    future, chunk = futures.pop(key)
                    del started[key]
                    future.cancel()                        # first, so that the scheduler does not rerun it
                    _end_worker(client, cluster, address, pid)
                    store.write(chunk[0], _timeout_record(case_timeout_s, now - t0, pid))
                    bar.update(1)
            if watch.hopeless():
                for future, chunk in futures.values():
                    future.cancel()
                    for case in chunk:
                        store.write(case, {"ok": False, "error": f"RuntimeError: no live dask worker for "
                                           f"{NO_WORKER_TIMEOUT_S:g} s; the case was not run", "traceback": "",
                                           "case_wall_time_s": float("nan"), "pid": -1})
                    bar.update(len(chunk))
                break
            if not ready:
                time.sleep(POLL_S)
    finally:
        if case_timeout_s is not None:
            client.unsubscribe_topic(START_TOPIC)          # a client given to us outlives the study
        if own_client:
            client.close()
        if cluster is not None and _shared_clusters.get(workers) is not cluster:
            cluster.close()


def _check_case_timeout(case_timeout_s) -> None:
    if case_timeout_s is None:
        return
    if (isinstance(case_timeout_s, bool) or not isinstance(case_timeout_s, (int, float))
            or not math.isfinite(case_timeout_s) or case_timeout_s <= 0):
        raise InputError(f"case_timeout_s = {case_timeout_s!r} is out of range: allowed a finite number > 0 "
                         f"(seconds) or None (no limit)")


def run_study(cases: list[Case], out: Path, runner: Callable[[dict], dict], workers: int | None = None,
              scheduler=None, progress: bool | ProgressFactory = True, name: str = "study",
              attributes: dict | None = None, grid_axes: list | None = None,
              case_timeout_s: float | None = None, dimensions: dict | None = None) -> StudySummary:
    """Run every case not yet finished in ``out``, then gather the results (module docstring).

    ``runner(spec)`` returns {"scalars": {name: number}, "dataset": xarray.Dataset or None}; it must
    be importable by the workers. ``scheduler`` is an address or a ``distributed.Client``. ``grid_axes`` names the coordinates that span a full grid.
    A case running longer than ``case_timeout_s`` [s] is ended (its worker, or with ``workers=1``
    its child process, is replaced) and recorded as a failure with a TimeoutError. ``progress``:
    True a bar over the cases, False none, or a factory of :mod:`exudyn_models.core.progress`.
    ``dimensions`` ({name: (dimension, {coordinate: scalar})}, e.g.
    :func:`~exudyn_models.analyses.transient_scalars.scalar_dimensions`) adds to results.nc each
    named group of scalars as one variable over its dimension (``hic15`` over ``passenger``).
    """
    out = Path(out)
    if len({c.case_id for c in cases}) != len(cases):
        raise InputError("two cases have the same case_id")
    check_workers(workers, local=not scheduler)
    _check_case_timeout(case_timeout_s)
    store = _Store(out, cases)
    todo = [c for c in cases if not store.finished(c)]
    n_workers = workers or os.cpu_count() or 1
    where = f"scheduler {getattr(scheduler, 'scheduler', scheduler)}" if scheduler else ("serial, in-process" if n_workers == 1 else
                                                         f"LocalCluster, {n_workers} workers")
    start = time.perf_counter()
    with progress_factory(progress)(len(cases), len(cases) - len(todo), "case", name) as bar:
        if todo and (n_workers == 1 and not scheduler):
            _run_serial(todo, runner, store, bar, case_timeout_s)
        elif todo:
            _run_dask(todo, runner, store, bar, n_workers, scheduler, case_timeout_s)
    wall = time.perf_counter() - start
    failed = [{"case_id": c.case_id, "coordinates": c.coordinates, "error": f["error"]}
              for c in cases if (f := store.failure(c)) is not None]
    results = gather_results(cases, store, attributes or {}, grid_axes or [], dimensions or {})
    results_file = None
    if results is not None:
        results_file = out / "results.nc"
        write_netcdf(results_file, results)
    computed = sum(store.finished(c) for c in todo)
    warned = [{"case_id": c.case_id, "coordinates": c.coordinates, "warnings": r["warnings"]}
              for c in cases if (r := store.load(c)) is not None and r.get("warnings")]
    summary = StudySummary(len(cases), len(cases) - len(todo), computed, failed, wall, where,
                           str(results_file) if results_file else None, store.quarantined, warned)
    write_json(out / "summary.json", summary.as_dict())
    return summary


def gather_results(cases: list[Case], store: _Store, attributes: dict, grid_axes: list, dimensions: dict | None = None):
    """xarray Dataset of the cases' scalars, on the sweep grid when the cases span one.

    Every case has a place: a case that failed or has not run yet has NaN scalars, and the
    ``status`` variable says which ("done", "failed", "missing"). Grid coordinates keep the
    order of the study. Without a full grid the dimension is ``case``. Each entry of
    ``dimensions`` whose scalars are all there is also one variable over its dimension (the
    scalars stay too, under their own names). Every variable and coordinate has units and a long
    name (:func:`_described`).
    """
    import xarray as xr  # here: the command line imports this module at start, and starts without xarray

    records = [store.load(c) for c in cases]
    if not any(records):
        return None
    names = sorted({k for r in records if r for k in r["scalars"]})
    axes = list(dict.fromkeys(k for c in cases for k in c.coordinates))
    clash = set(names) & set(axes)
    data = {k: ("case", np.array([r["scalars"].get(k, np.nan) if r else np.nan for r in records], dtype=float))
            for k in names if k not in clash}
    status = ["done" if r else ("failed" if store.failure(c) else "missing") for c, r in zip(cases, records)]
    data["status"] = ("case", np.array(status))
    data["case_id"] = ("case", np.array([c.case_id for c in cases]))
    coords = {"case": np.arange(len(cases))}
    for axis in axes:
        coords[axis] = ("case", np.array([c.coordinates.get(axis) for c in cases]))
    ds = xr.Dataset(data, coords=coords)
    for name, (dimension, members) in (dimensions or {}).items():
        if name not in ds and all(scalar in ds for scalar in members.values()):
            ds[name] = xr.concat([ds[scalar] for scalar in members.values()], dim=dimension).assign_coords(
                {dimension: list(members)})
            ds[name].attrs["members"] = json.dumps(members)     # which variable each member is (figures)
    ds.attrs.update({k: json.dumps(v) if not isinstance(v, str) else v for k, v in attributes.items()})
    ds.attrs["finished_cases"] = int(sum(s == "done" for s in status))
    ds.attrs["failed_cases"] = int(sum(s == "failed" for s in status))
    ds.attrs["total_cases"] = len(cases)
    if grid_axes:
        order = {a: list(dict.fromkeys(ds[a].values.tolist())) for a in grid_axes}
        if int(np.prod([len(v) for v in order.values()])) == len(cases):
            if len(grid_axes) == 1:
                ds = ds.swap_dims(case=grid_axes[0]).drop_vars("case")
            else:
                ds = ds.set_index(case=list(grid_axes)).unstack("case").reindex(order)
    return _described(ds, axes)


def _described(ds, axes: list):
    """``ds`` with units and long names on every variable and coordinate: a scalar's and a
    sweep coordinate's from its name (:func:`postprocess.datasets.described.scalar_attributes`), a swept
    model or vehicle parameter's from its field (:mod:`exudyn_models.model.parameters`)."""
    fields = {f.name: (f.metadata["unit"] or "1", f.metadata["doc"])
              for kind in (ModelParameters, HalfCarParameters) for f in dataclasses.fields(kind)}
    attributes = {}
    for name, variable in ds.variables.items():
        units, long_name = fields[name] if name in axes and name in fields else scalar_attributes(name)
        attributes[name] = (None if variable.dtype.kind in "USO" else units, long_name)
    attributes["status"] = (None, "state of the case: done, failed (failures/<case_id>.json) or missing (not run)")
    for dimension, long_name in (("passenger", "seated passenger"), ("axle", "axle (a full car: corner)")):
        if dimension in ds.coords:
            attributes[dimension] = (None, long_name)
    attributes["case_id"] = (None, "case id: cases/<case_id>.json holds its spec and results")
    return describe(ds, attributes)
