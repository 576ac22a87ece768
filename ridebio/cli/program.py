"""``ridebio``: parse, run the command, print its result or one line of error, and exit with its status."""
from __future__ import annotations

import os
import signal
import sys
import warnings

from exudyn_models.core import json_output
from exudyn_models.core.errors import RidebioError
from exudyn_models.studies.engine import CasesFailed
from ridebio.cli.options import build_parser
from ridebio.cli.render import plan_text
from ridebio.cli.status import (
    EXIT_BAD_INPUT,
    EXIT_CASES_FAILED,
    EXIT_ENVIRONMENT,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_OK,
)


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def _one_line(err: BaseException) -> str:
    """An error message on one line (a study file's list of problems joined by '; ')."""
    parts = [part.strip() for part in str(err).splitlines() if part.strip()]
    text = "".join(p + (" " if p.endswith(":") else "; ") for p in parts[:-1]) + (parts[-1] if parts else "")
    return text or type(err).__name__


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    signal.signal(signal.SIGTERM, _interrupt)     # a scheduler's kill ends like Ctrl-C
    args.exit_status = EXIT_OK
    try:
        with warnings.catch_warnings(record=True) as caught:   # numpy's overflow notes on absurd input
            warnings.simplefilter("always")
            for category in (DeprecationWarning, PendingDeprecationWarning, FutureWarning):   # libraries' notes
                warnings.simplefilter("ignore", category)
            result = args.run(args)
        text = json_output.dumps(result) if args.json else None
        if text is None and isinstance(result, dict) and result.get("dry_run"):
            text = plan_text(result)
        for message in dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught):
            print(f"warning: {message}", file=sys.stderr)     # one line each, after a successful run
    except KeyboardInterrupt:
        print("ridebio: interrupted; finished cases are kept: rerun the same command to resume", file=sys.stderr)
        return EXIT_INTERRUPTED
    except CasesFailed as err:
        print(f"ridebio: error: {_one_line(err)}", file=sys.stderr)
        return EXIT_CASES_FAILED
    except (RidebioError, ValueError, RuntimeError, MemoryError) as err:   # bad input, input files, a model's limits
        print(f"ridebio: error: {_one_line(err)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as err:                        # not the input: the disk, the folder, the file system
        print(f"ridebio: error: {_one_line(err)} (the environment, not the input: free space, permissions)",
              file=sys.stderr)
        return EXIT_ENVIRONMENT
    except Exception as err:  # noqa: BLE001 - a bug: one line for the user, the traceback on request
        if os.environ.get("RIDEBIO_DEBUG"):
            raise
        print(f"ridebio: internal error: {type(err).__name__}: {_one_line(err)} (a bug: please report it; "
              "RIDEBIO_DEBUG=1 shows the traceback)", file=sys.stderr)
        return EXIT_INTERNAL
    if text is not None:
        print(text)
    return args.exit_status


