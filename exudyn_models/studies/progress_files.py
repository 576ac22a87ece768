"""Progress of long study cases as small files, for a client that cannot see into its workers.

A case that knows how far it is (a harmonic sweep: frequencies done of all) writes
``<folder>/<case_id>.txt`` holding ``done/total`` after each step, atomically, when the
environment variable PROGRESS_DIR_ENV names a folder; the client polls the folder and draws one
bar over the steps of all its cases (:class:`ProgressFiles`).

The folder travels in the environment because a case's runner gets nothing but its spec, and
the spec decides the case id and what the store keeps: a progress path in it would change both.
The environment reaches every process the study engine starts for the client (the serial case
process, a local cluster's workers), none of them is waited for, and a write that fails is
skipped: the files change no result, and a case that dies leaves only its last count behind.
"""
from __future__ import annotations

import os
import threading
from pathlib import Path

from exudyn_models.core.files import write_text
from exudyn_models.core.progress import progress_factory

PROGRESS_DIR_ENV = "RIDEBIO_PROGRESS_DIR"
"""Environment variable naming the folder of the progress files (unset: no files written)."""
POLL_S = 0.5
"""Interval of the client's reads of the progress files [s]."""


def progress_writer(case_id: str, total: int):
    """A callback for a case of ``total`` steps that writes ``done/total`` to its progress file
    each time it is called (any arguments are ignored), or None when no folder is set."""
    folder = os.environ.get(PROGRESS_DIR_ENV)
    if not folder:
        return None
    path = Path(folder) / f"{case_id}.txt"
    done = 0

    def step(*_):
        nonlocal done
        done += 1
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            write_text(path, f"{done}/{total}\n")
        except OSError:
            pass                          # progress is a courtesy: it never fails the case
    return step


def steps_done(path: Path) -> int:
    """The ``done`` of a progress file; 0 if it is missing or unreadable."""
    try:
        return max(0, int(path.read_text().split("/", 1)[0]))
    except (OSError, ValueError):
        return 0


class ProgressFiles:
    """One progress bar (``progress``: :func:`~exudyn_models.core.progress.progress_factory`; a
    tqdm bar on stderr by default) over the steps of the study cases ``totals`` {case_id: steps},
    redrawn every POLL_S by a daemon thread from their progress files in ``out/progress/``; a
    case whose record ``out/cases/<case_id>.json`` exists (finished now or by an earlier run)
    counts whole. Use as a context manager around the study: it sets PROGRESS_DIR_ENV for the
    processes started inside, and on leaving restores it, draws the last count and removes the
    folder."""

    def __init__(self, out: Path, totals: dict, desc: str, unit: str = "step", progress=True):
        self.out, self.totals, self.desc, self.unit = Path(out), dict(totals), desc, unit
        self.progress = progress_factory(progress)
        self.folder = self.out / "progress"
        self._stop = threading.Event()

    def done(self) -> int:
        """Steps done over all cases."""
        return sum(total if (self.out / "cases" / f"{case_id}.json").exists()
                   else min(total, steps_done(self.folder / f"{case_id}.txt"))
                   for case_id, total in self.totals.items())

    def __enter__(self):
        for case_id in self.totals:           # counts left by an interrupted run would show too much
            (self.folder / f"{case_id}.txt").unlink(missing_ok=True)
        self._previous = os.environ.get(PROGRESS_DIR_ENV)
        os.environ[PROGRESS_DIR_ENV] = str(self.folder)
        self.bar = self.progress(sum(self.totals.values()), self.done(), self.unit, self.desc)
        self.thread = threading.Thread(target=self._poll, daemon=True)
        self.thread.start()
        return self

    def _poll(self) -> None:
        while not self._stop.wait(POLL_S):
            self._draw()

    def _draw(self) -> None:
        self.bar.update(max(0, self.done() - self.bar.n))

    def __exit__(self, *exc):
        if self._previous is None:
            os.environ.pop(PROGRESS_DIR_ENV, None)
        else:
            os.environ[PROGRESS_DIR_ENV] = self._previous
        self._stop.set()
        self.thread.join(timeout=5 * POLL_S)
        self._draw()
        self.bar.close()
        for case_id in self.totals:
            for path in self.folder.glob(f"{case_id}.txt*"):
                path.unlink(missing_ok=True)
        try:
            self.folder.rmdir()
        except OSError:
            pass                              # not empty (another run's files) or not there
        return False
