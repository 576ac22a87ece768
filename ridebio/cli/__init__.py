"""``ridebio`` command line: it parses (:mod:`~ridebio.cli.options`), runs a command
(:mod:`~ridebio.cli.commands`, which builds a request and calls the library) and prints
(:mod:`~ridebio.cli.render`); :mod:`~ridebio.cli.program` ties them together.

Each command imports what it runs inside its own function, so that ``ridebio --help``, a
``--dry-run`` and every refused input answer without loading Exudyn, xarray, matplotlib or
dask (about 2 s of imports); ``tests/test_public_api.py`` checks that the start loads none.
"""
import os
import sys

from exudyn_models.core import interrupts

interrupts.install()            # before the imports below: a signal during them stops the run too
# A run stopped while its cluster starts leaves semaphores to multiprocessing's resource tracker,
# a process of its own that frees them and warns; the stop is already said in one line.
os.environ["PYTHONWARNINGS"] = ",".join(filter(None, [os.environ.get("PYTHONWARNINGS"),
                                                      "ignore::UserWarning:multiprocessing.resource_tracker"]))
try:
    from ridebio.cli.program import main, run  # noqa: E402 - after the signal handler
except BaseException:          # noqa: BLE001 - Ctrl-C or SIGTERM while the command line loads
    # The interrupt may arrive as another error: inside a compiled module's initialisation
    # (scipy's, Exudyn's) Python reports it as "ImportError: initialization failed".
    if not interrupts.stop_requested():
        raise
    sys.stderr.write("ridebio: interrupted while starting; nothing was run\n")
    interrupts.exit_if_stopped(interrupts.INTERRUPTED)

__all__ = ["main", "run"]
