"""Ctrl-C and SIGTERM stop the run, never a case: a signal sets one flag of the process and raises
KeyboardInterrupt; wherever that interrupt is caught on its way up (inside an Exudyn step, where
Exudyn turns it into a solver error; inside an import; inside a case's guard), the code that
catches it asks :func:`stop_requested` and raises KeyboardInterrupt again instead of recording a
failure. The command line installs the handler first thing (:func:`install`), before its imports.
"""
from __future__ import annotations

import logging
import os
import signal
import sys
import threading

_requested = threading.Event()
_saved: dict = {}

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
"""The signals that stop a run: Ctrl-C, and a scheduler's or a user's kill."""


def request_stop(signum=None, frame=None) -> None:
    """The signal handler: note the stop, and interrupt what runs (KeyboardInterrupt). Only the
    first signal interrupts: a second one (Ctrl-C pressed again, a scheduler's repeated kill)
    would break the orderly stop of the first (the cluster's shutdown, the last atomic write)."""
    if _requested.is_set():
        return
    _requested.set()
    _quiet()
    raise KeyboardInterrupt


def _quiet() -> None:
    """Once the run stops, the libraries' threads and loggers (dask's cluster shutting down half
    started, its connections closing) print no tracebacks: the stop is the one line the command
    line prints."""
    _saved.setdefault("hooks", (threading.excepthook, sys.unraisablehook))
    logging.disable(logging.CRITICAL)
    threading.excepthook = lambda args: None
    sys.unraisablehook = lambda unraisable: None


def exit_if_stopped(status: int) -> int:
    """``status``, or, after a stop signal, end the process at once with ``INTERRUPTED`` (130):
    everything of the run is closed by then, and an interrupt a library raised again in its own
    exit handlers would otherwise end the process by the signal instead of with the status."""
    if _requested.is_set():
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(INTERRUPTED)
    return status


INTERRUPTED = 130
"""The exit status of a run stopped by a signal (128 + SIGINT's 2, as a shell reports Ctrl-C)."""


def install() -> None:
    """Make SIGINT and SIGTERM stop the run (:func:`request_stop`); only in the main thread."""
    if threading.current_thread() is threading.main_thread():
        for number in STOP_SIGNALS:
            signal.signal(number, request_stop)


def ignore() -> None:
    """A helper process of a run (a case's child process) leaves the stop to the run's own
    process, which ends it: it ignores SIGINT (Ctrl-C reaches the whole process group)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def finished() -> None:
    """The run has ended and said so: a stop signal from now on (while the interpreter exits) is
    ignored, so that the process ends with the run's status, not killed by the signal."""
    if threading.current_thread() is threading.main_thread():
        for number in STOP_SIGNALS:
            signal.signal(number, signal.SIG_IGN)


def stop_requested() -> bool:
    """Whether a stop signal has arrived in this process."""
    return _requested.is_set()


def raise_if_requested() -> None:
    """KeyboardInterrupt if a stop signal has arrived (for code that caught it as something else)."""
    if _requested.is_set():
        raise KeyboardInterrupt


def reset() -> None:
    """Forget an earlier stop (a new run in the same process, e.g. a test): the loggers and hooks
    speak again."""
    _requested.clear()
    if "hooks" in _saved:
        threading.excepthook, sys.unraisablehook = _saved.pop("hooks")
        logging.disable(logging.NOTSET)
