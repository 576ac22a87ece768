"""Statement tables: each statement of the paper with what our numbers say about it.

A section's statements are a tuple of :class:`Statement`; :func:`render` turns the tuple and
the section's data into the report's Markdown table, one column of our numbers per view of the
data (one view, or one per damper).
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Statement:
    """One statement of the paper: ``ours(data)`` is our numbers as a table cell,
    ``holds(data)`` whether they agree with it."""

    text: str
    ours: Callable[[Any], str]
    holds: Callable[[Any], bool]


def verdict(ok: bool) -> str:
    """The "agrees" cell for one verdict."""
    return "yes" if ok else "**no**"


def header(section: str, dampers: Sequence[str] = ()) -> str:
    """The table's two header lines: one "ours" column, or one per damper."""
    columns = [f"ours, {d} damper" for d in dampers] or ["ours"]
    agrees = f"agrees ({' / '.join(dampers)})" if dampers else "agrees"
    return (f"| statement (paper, Section {section}) | {' | '.join(columns)} | {agrees} |\n"
            + "|---" * (len(columns) + 2) + "|")


def render(statements: Sequence[Statement], views: Sequence[Any], section: str,
           dampers: Sequence[str] = ()) -> str:
    """The Markdown table of ``statements`` over ``views`` (one data per column, in the order of
    ``dampers`` when there is one column per damper)."""
    rows = [header(section, dampers)]
    for st in statements:
        cells = " | ".join(st.ours(v) for v in views)
        rows.append(f"| {st.text} | {cells} | {' / '.join(verdict(st.holds(v)) for v in views)} |")
    return "\n".join(rows)
