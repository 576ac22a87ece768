"""What several test files share: the ``ridebio`` command line run as a user runs it (a fresh
Python process, ``python -m ridebio.cli``), and the three vehicle models built with their defaults.

The command line::

    def test_x(ridebio_cli, tmp_path):
        p = ridebio_cli("bump", "--amplitude", "0.1", "--frequency", "10")     # a CompletedProcess
        assert p.returncode == 0, p.stderr
        out = ridebio_cli.json("modes", "--json")      # exit 0 asserted, stdout parsed as JSON
        proc = ridebio_cli.popen("run", study, ...)    # a running process (to kill part-way)

``ridebio_main`` runs the same command in the test's own process (no new interpreter).

The models are frozen dataclasses, so one instance per session serves every test.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from exudyn_models.model.compositions import coupled_model, full_car_model, half_car_model

ROOT = Path(__file__).resolve().parent.parent
"""The repository (where the study files and the docs are)."""

RIDEBIO = (sys.executable, "-m", "ridebio.cli")
"""The command line as a subprocess: the interpreter of the test run, so the same installation."""

CLI_TIMEOUT_S = 120.0
"""How long one command may run before the test fails (a hang, not a slow machine) [s]."""


class RidebioCli:
    """Runs ``ridebio`` in a subprocess; arguments may be paths or numbers (made strings)."""

    @staticmethod
    def argv(*args) -> list[str]:
        """The command line ``ridebio ARGS...`` as a list for ``subprocess``."""
        return [*RIDEBIO, *(str(a) for a in args)]

    def __call__(self, *args, cwd=None, timeout: float = CLI_TIMEOUT_S) -> subprocess.CompletedProcess:
        """Run ``ridebio ARGS...`` to its end: its exit status, stdout and stderr (text)."""
        return subprocess.run(self.argv(*args), capture_output=True, text=True, cwd=cwd, timeout=timeout)

    def json(self, *args, cwd=None, timeout: float = CLI_TIMEOUT_S):
        """Run ``ridebio ARGS...`` (ARGS include ``--json``), assert it exits 0 and return its JSON output."""
        p = self(*args, cwd=cwd, timeout=timeout)
        assert p.returncode == 0, p.stderr
        return json.loads(p.stdout)

    def popen(self, *args, cwd=None) -> subprocess.Popen:
        """Start ``ridebio ARGS...`` without waiting (its output discarded), e.g. to kill it part-way."""
        return subprocess.Popen(self.argv(*args), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=cwd)


@pytest.fixture(scope="session")
def ridebio_cli() -> RidebioCli:
    """The ``ridebio`` command line in a subprocess (see the module's docstring)."""
    return RidebioCli()


class RidebioMain(RidebioCli):
    """Runs ``ridebio`` in the test's own process (``ridebio.cli.program.main``): the same
    command, its output captured, without a new interpreter's 2 s of imports; for runs whose
    process boundary is not what the test is about (signals, imports and exit codes of a real
    process need :class:`RidebioCli`)."""

    def __init__(self, capsys):
        self.capsys = capsys

    def __call__(self, *args, cwd=None, timeout: float = CLI_TIMEOUT_S) -> subprocess.CompletedProcess:
        from ridebio.cli.program import main

        assert cwd is None, "an in-process run has the test's working folder"
        self.capsys.readouterr()
        try:
            status = main([str(a) for a in args])
        except SystemExit as stop:               # argparse's refusals
            status = stop.code
        out = self.capsys.readouterr()
        return subprocess.CompletedProcess(list(args), status, out.out, out.err)


@pytest.fixture
def ridebio_main(capsys) -> RidebioMain:
    """The ``ridebio`` command line run in-process (:class:`RidebioMain`), with ``.json`` as :class:`RidebioCli`'s."""
    return RidebioMain(capsys)


@pytest.fixture(scope="session")
def coupled():
    """The coupled model (quarter car and seated passenger) with the paper's parameters."""
    return coupled_model()


@pytest.fixture(scope="session")
def half_car():
    """The half car with its default vehicle and passengers (driver and rear)."""
    return half_car_model()


@pytest.fixture(scope="session")
def full_car():
    """The full car with its default vehicle and passengers."""
    return full_car_model()
