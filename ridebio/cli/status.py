"""The command line's exit statuses."""
from __future__ import annotations

EXIT_OK, EXIT_CASES_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_ENVIRONMENT, EXIT_INTERRUPTED = 0, 1, 2, 3, 4, 130
"""Exit statuses: all done; done, but some cases failed (their records are in failures/); bad
input (one line on stderr, nothing run); an internal error (a bug: please report it); the
environment failed (a full disk, an unwritable folder: an OSError that no input explains);
interrupted (Ctrl-C or SIGTERM: finished cases are kept)."""
