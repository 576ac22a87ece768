"""Progress of long work: one protocol, one rendering.

A long job reports to a :class:`Progress` (``n``, ``update(k)``, ``close()``; a context manager),
made by a factory ``(total, initial, unit, desc) -> Progress``. The library never decides how
progress looks: it calls the factory it is given. :func:`progress_bar` (a tqdm bar on stderr,
where it never mixes with ``--json``) is the one the command line uses, :func:`no_progress` the
silent one; a ``progress`` argument of True or False stands for these two
(:func:`progress_factory`), and any callable of the factory's signature may take their place
(a GUI, a log, a cluster's dashboard).
"""
from __future__ import annotations

import sys
from typing import Callable, Protocol


class Progress(Protocol):
    """What a long job reports to."""

    n: int
    """Units done so far."""

    def update(self, k: int = 1) -> None: ...

    def close(self) -> None: ...

    def __enter__(self): ...

    def __exit__(self, *exc): ...


ProgressFactory = Callable[[int, int, str, str], Progress]
"""(total, initial, unit, desc) -> a :class:`Progress`."""


def progress_bar(total: int, initial: int = 0, unit: str = "case", desc: str = "") -> Progress:
    """A tqdm bar on stderr over ``total`` units, ``initial`` of them done already."""
    from tqdm import tqdm  # noqa: PLC0415 - only a drawn bar needs tqdm

    return tqdm(total=total, initial=initial, unit=unit, desc=desc, file=sys.stderr, dynamic_ncols=True,
                smoothing=0.1)


class _Silent:
    """A :class:`Progress` that counts and shows nothing."""

    def __init__(self, initial: int = 0):
        self.n = initial

    def update(self, k: int = 1) -> None:
        self.n += k

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def no_progress(total: int, initial: int = 0, unit: str = "case", desc: str = "") -> Progress:
    """A :class:`Progress` that shows nothing."""
    return _Silent(initial)


def progress_factory(progress: bool | ProgressFactory | None) -> ProgressFactory:
    """The factory a ``progress`` argument stands for: True the bar, False or None nothing, a
    callable itself."""
    if callable(progress):
        return progress
    return progress_bar if progress else no_progress
