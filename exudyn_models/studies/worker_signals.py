"""A local cluster's processes leave Ctrl-C to the run: Ctrl-C reaches the whole process group,
and a worker or nanny process would otherwise print its own KeyboardInterrupt traceback while
the run's process stops and ends them (:mod:`exudyn_models.core.interrupts`). Registered on local
clusters only: an external scheduler's workers belong to whoever runs them. Imported only when a
study runs on dask."""
from __future__ import annotations

from distributed.diagnostics.plugin import NannyPlugin, WorkerPlugin

from exudyn_models.core import interrupts


class WorkerIgnoresCtrlC(WorkerPlugin):
    """A worker process ignores SIGINT (set in its main thread, where its event loop runs)."""

    name = "ridebio-worker-ignores-ctrl-c"

    def setup(self, worker) -> None:
        interrupts.ignore()


class NannyIgnoresCtrlC(NannyPlugin):
    """A nanny process ignores SIGINT; the worker processes it starts then inherit the ignoring."""

    name = "ridebio-nanny-ignores-ctrl-c"

    def setup(self, nanny) -> None:
        interrupts.ignore()


def register(client) -> None:
    """Make the local cluster of ``client`` leave Ctrl-C to the run."""
    client.register_plugin(NannyIgnoresCtrlC())
    client.register_plugin(WorkerIgnoresCtrlC())
