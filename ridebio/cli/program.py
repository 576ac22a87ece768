"""``ridebio``: parse, run the command, print its result or one line of error, and exit with its status."""
from __future__ import annotations

import errno
import os
import re
import sys
import warnings

from exudyn_models.core import interrupts, json_output
from exudyn_models.core.errors import RidebioError
from exudyn_models.studies.engine import CasesFailed
from ridebio.cli.options import CREATED_FOLDERS, build_parser, remove_unused_folders
from ridebio.cli.render import plan_text
from ridebio.cli.status import (
    EXIT_BAD_INPUT,
    EXIT_CASES_FAILED,
    EXIT_ENVIRONMENT,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_OK,
)


def _one_line(err: BaseException) -> str:
    """An error message on one line (a study file's list of problems joined by '; ')."""
    parts = [part.strip() for part in str(err).splitlines() if part.strip()]
    text = "".join(p + (" " if p.endswith(":") else "; ") for p in parts[:-1]) + (parts[-1] if parts else "")
    return text or type(err).__name__


_ENVIRONMENT_HINTS = {errno.ENOSPC: ": the disk is full", errno.EDQUOT: ": the disk quota is used up",
                      errno.EFBIG: ": a file size limit", errno.EACCES: ": permissions", errno.EPERM: ": permissions",
                      errno.EROFS: ": a read-only file system", errno.EIO: ": the disk or file system failed"}
"""What an environment failure's errno points at."""

_NAMED_VALUE = re.compile(r"^(?:(\w+)\.)?(\w+) = ")


def _with_option(text: str, fields: tuple) -> str:
    """An error that names a case field by its key (``duration_s = 3.0 ...``, ``road.length_m =
    ...``) also names the command's option for it (``--duration``), which is what the user wrote."""
    match = _NAMED_VALUE.match(text)
    if match is None:
        return text
    table, key = match.groups()
    declared = next((f for f in fields if f.key == key and f.option and table in (None, f.table)), None)
    return text if declared is None else f"{declared.option}: {text}"


def _interrupted() -> int:
    """The run stopped by Ctrl-C or SIGTERM: one line, exit 130."""
    print("ridebio: interrupted; finished cases are kept: rerun the same command to resume", file=sys.stderr)
    return EXIT_INTERRUPTED


def main(argv=None) -> int:
    CREATED_FOLDERS.clear()
    parser = build_parser()
    args = parser.parse_args(argv)
    interrupts.install()                          # Ctrl-C and a scheduler's kill stop the run (again, if main is called)
    args.exit_status = EXIT_OK
    try:
        with warnings.catch_warnings(record=True) as caught:   # numpy's overflow notes on absurd input
            warnings.simplefilter("always")
            for category in (DeprecationWarning, PendingDeprecationWarning, FutureWarning):   # libraries' notes
                warnings.simplefilter("ignore", category)
            result = args.run(args)
        text = json_output.dumps(result) if args.json else None
        if isinstance(result, dict) and result.get("dry_run"):
            remove_unused_folders()               # a plan writes nothing: no new --out folder either
            if text is None:
                text = plan_text(result)
        for message in dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught):
            print(f"warning: {message}", file=sys.stderr)     # one line each, after a successful run
    except KeyboardInterrupt:
        return _interrupted()
    except CasesFailed as err:
        if interrupts.stop_requested():
            return _interrupted()
        print(f"ridebio: error: {_one_line(err)}", file=sys.stderr)
        return EXIT_CASES_FAILED
    except (RidebioError, ValueError, RuntimeError, MemoryError) as err:   # bad input, input files, a model's limits
        if interrupts.stop_requested():           # the signal, caught on its way up as another error
            return _interrupted()
        print(f"ridebio: error: {_with_option(_one_line(err), getattr(args, 'fields', ()))}", file=sys.stderr)
        remove_unused_folders()                   # refused input leaves no new folder behind
        return EXIT_BAD_INPUT
    except OSError as err:                        # not the input: the disk, the folder, the file system, the network
        if interrupts.stop_requested():
            return _interrupted()
        hint = _ENVIRONMENT_HINTS.get(err.errno, "")
        print(f"ridebio: error: {_one_line(err)} (the environment, not the input{hint})", file=sys.stderr)
        return EXIT_ENVIRONMENT
    except Exception as err:  # noqa: BLE001 - a bug: one line for the user, the traceback on request
        if interrupts.stop_requested():
            return _interrupted()
        if os.environ.get("RIDEBIO_DEBUG"):
            raise
        print(f"ridebio: internal error: {type(err).__name__}: {_one_line(err)} (a bug: please report it; "
              "RIDEBIO_DEBUG=1 shows the traceback)", file=sys.stderr)
        return EXIT_INTERNAL
    if interrupts.stop_requested():               # a signal some library swallowed: the run did not end as it says
        return _interrupted()
    if text is not None:
        print(text)
    return args.exit_status


def run() -> None:
    """The ``ridebio`` command: :func:`main` on the process's arguments, ending the process with its
    exit status (130 at once after a stop signal, :func:`~exudyn_models.core.interrupts.exit_if_stopped`)."""
    status = interrupts.exit_if_stopped(main())
    interrupts.finished()                         # a signal now, while the interpreter exits, changes nothing
    sys.exit(status)
