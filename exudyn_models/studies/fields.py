"""The inputs of a case, declared once: where a study file gives each one, its type, unit,
allowed range, default, help and command-line option.

Each analysis lists its inputs as a tuple of :class:`CaseField`
(:mod:`exudyn_models.studies.case_fields`). From that one declaration come the study file's
tables and their single-value checks (:mod:`exudyn_models.studies.study_file`), the command
line's options, their checks and their help (:mod:`ridebio.cli.options`), and the case spec a
command's options describe (:func:`option_tables`): the same value is refused with the same
range by a study file, by the command line and by the library.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from exudyn_models.core.checks import ParameterError, is_finite_number


@dataclass(frozen=True)
class CaseField:
    """One input of a case.

    ``table``, ``key``: where a study file and a case spec hold it (``road.amplitude_m``);
    ``kind``: float, int, bool, str or list, or a tuple of the allowed values; ``low`` with
    ``strict``: the range of a number (> low, or >= low; None: any finite number); ``whole``: a
    float that must be a whole number (limits such as ``max_steps``, which TOML may write 1e7);
    ``unit``: its SI unit, for the help; ``default``: the value without it (None: not given);
    ``option``: its command-line option, or None; ``note``: what the help says after the unit.
    """

    table: str
    key: str
    kind: object = float
    help: str = ""
    unit: str = ""
    low: float | None = None
    strict: bool = False
    whole: bool = False
    default: object = None
    option: str | None = None
    note: str = ""

    @property
    def path(self) -> str:
        """``table.key``, as errors name it."""
        return f"{self.table}.{self.key}"

    def allowed(self) -> str:
        """The allowed values, as an error message says them."""
        if isinstance(self.kind, tuple):
            return ", ".join(map(str, self.kind))
        if self.kind is int or self.whole:
            return f"{'an integer' if self.kind is int else 'a whole number'} >= {self.low:g}"
        if self.kind is float:
            return "a finite number" if self.low is None else f"a finite number {'>' if self.strict else '>='} {self.low:g}"
        return f"a {self.kind.__name__}"

    def _in_range(self, value) -> bool:
        if isinstance(self.kind, tuple):
            return isinstance(value, (str, bool, int, float)) and value in self.kind
        if self.kind is int:
            return isinstance(value, int) and not isinstance(value, bool) and (self.low is None or value >= self.low)
        if self.kind is float:
            if not is_finite_number(value) or (self.whole and not float(value).is_integer()):
                return False
            return self.low is None or (value > self.low if self.strict else value >= self.low)
        return isinstance(value, self.kind)

    def range_error(self, value, name: str | None = None) -> str | None:
        """Why ``value`` is out of this field's range (the message names ``name``, default the
        key), or None."""
        if self._in_range(value):
            return None
        return f"{name or self.key} = {value!r} is out of range: allowed {self.allowed()}"

    def check(self, value, name: str | None = None):
        """``value`` if it is in range, else ParameterError naming ``name`` (default the key)."""
        problem = self.range_error(value, name)
        if problem:
            raise ParameterError(problem)
        return value

    def parse(self, text: str):
        """The value of the command-line text ``text`` of :attr:`option`: ParameterError
        naming the option, its text and the allowed range otherwise."""
        name = self.option or self.key
        if self.kind is int or self.whole:
            value = _whole_number(text)
            if value is None:
                raise ParameterError(f"{name} must be an integer, got {text!r}")
        elif self.kind is float:
            try:
                value = float(text)
            except ValueError:
                raise ParameterError(f"{name} must be a number, got {text!r}") from None
        else:
            value = text
        if not self._in_range(value):
            raise ParameterError(f"{name} = {text} is out of range: allowed {self.allowed()}")
        return value

    def help_text(self) -> str:
        """The option's help: what it is, its unit and its default."""
        unit = f" [{self.unit}]" if self.unit else ""
        default = "" if self.default is None or self.kind is bool else f" (default {self.default:g})" \
            if isinstance(self.default, float) else f" (default {self.default})"
        note = f"; {self.note}" if self.note else ""
        return f"{self.help}{unit}{default}{note}"


def _whole_number(text: str) -> int | None:
    """An integer written 12 or 1e6, or None."""
    try:
        return int(text)
    except ValueError:
        try:
            number = float(text)
        except ValueError:
            return None
        return int(number) if math.isfinite(number) and number.is_integer() else None


def schema(fields, table: str) -> dict:
    """{key: kind} of ``table``'s fields: a study file's table, as its type check reads it."""
    return {f.key: f.kind for f in fields if f.table == table}


def tables(fields) -> tuple[str, ...]:
    """The tables the fields are in, in declaration order."""
    return tuple(dict.fromkeys(f.table for f in fields))


def field(fields, table: str, key: str) -> CaseField | None:
    """The field at ``table.key``, or None."""
    return next((f for f in fields if f.table == table and f.key == key), None)


def by_option(fields, option: str) -> CaseField:
    """The field of command-line ``option``."""
    for f in fields:
        if f.option == option:
            return f
    raise KeyError(option)


def option_dest(option: str) -> str:
    """The attribute a parsed command line stores ``option`` under (``--speed-kmh``: ``speed_kmh``)."""
    return option.lstrip("-").replace("-", "_")


def option_values(args, fields) -> dict:
    """{option: value} of the parsed command line ``args`` for every field with an option."""
    return {f.option: getattr(args, option_dest(f.option), None) for f in fields if f.option}


def option_tables(fields, values: dict) -> dict:
    """The case spec's tables {table: {key: value}} that command-line ``values`` (by option,
    ``{"--amplitude": 0.1}``) give: options left out (None, or a flag not set) are not given."""
    out: dict = {}
    for f in fields:
        if f.option is not None and values.get(f.option) is not None and values[f.option] is not False:
            out.setdefault(f.table, {})[f.key] = values[f.option]
    return out
