"""The machinery of the input schema: a :class:`Field` per input, a :class:`Table` per TOML table.

A field is declared once, with the key as written (``module_mm``), the attribute it fills in
the library (``module``), its edge unit and the SI factor, its bounds, its default and its
meaning. Every consumer reads the same declaration:

* the library dataclasses validate their SI attributes with :meth:`Field.check`;
* the TOML reader and the command-line flags convert and validate edge values with
  :meth:`Field.parse`, so a message names the key or flag as written, in its unit;
* ``gearmesh example-config`` and ``docs/inputs.md`` are generated from the declarations.

This module imports nothing of gearmesh but :mod:`gearmesh.errors`.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

if TYPE_CHECKING:
    import numpy as np

from ..errors import InputError

__all__ = ["REQUIRED", "UNITS", "Field", "Table", "closest", "fmt_value", "python_value"]

Kind = Literal["float", "int", "bool", "str", "choice", "per_tooth", "float_pair", "tables", "values"]


class _Required:
    """Sentinel default of a field that must be given."""

    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()

# edge unit -> (SI factor, SI unit)
UNITS: dict[str, tuple[float, str]] = {
    "": (1.0, ""),
    "mm": (1e-3, "m"),
    "um": (1e-6, "m"),
    "deg": (math.pi / 180.0, "rad"),
    "GPa": (1e9, "Pa"),
    "N m": (1.0, "N m"),
    "rpm": (math.pi / 30.0, "rad/s"),
    "kg m^2": (1.0, "kg m^2"),
    "kg": (1.0, "kg"),
    "kg/m^3": (1.0, "kg/m^3"),
    "N/m": (1.0, "N/m"),
    "N s/m": (1.0, "N s/m"),
    "s": (1.0, "s"),
    "N/(mm um)": (1e9, "N/m^2"),
    "GiB": (float(2**30), "B"),
}

# integers beyond this are refused before any float conversion (TOML allows 64-bit integers;
# Python's int() any length)
_MAX_INT = 2**53


def fmt_value(value: Any) -> str:
    """A value as it appears in a message: floats with 6 significant digits, others by repr."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, int):
        text = str(value) if abs(value) < 10**30 else f"an integer of {len(str(abs(value)))} digits"
        return text
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def python_value(value: Any, depth: int = 0) -> None:
    """Refuse values nested too deeply to be handled (arrays of arrays of ... from TOML)."""
    if depth > 20:
        raise InputError("a value is nested more than 20 levels deep")
    if isinstance(value, Mapping):
        for v in value.values():
            python_value(v, depth + 1)
    elif isinstance(value, list):
        for v in value:
            python_value(v, depth + 1)


def closest(key: str, valid: Iterable[str]) -> str:
    """'; did you mean X?' for the closest valid key, else the list of valid keys."""
    valid = list(valid)
    close = difflib.get_close_matches(key, valid, n=1, cutoff=0.5)
    return f"; did you mean {close[0]!r}?" if close else f"; valid keys: {', '.join(sorted(valid))}"


def _number(name: str, raw: Any) -> float:
    """A finite float from a TOML/flag value, refusing bools, strings and huge integers."""
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise InputError(f"{name} = {fmt_value(raw)} is not a number; expected a finite real number")
    if isinstance(raw, int) and abs(raw) > _MAX_INT:
        raise InputError(
            f"{name} = {fmt_value(raw)} is too large an integer; expected a finite real number "
            f"of magnitude below {_MAX_INT:.3g}"
        )
    v = float(raw)
    if not math.isfinite(v):
        raise InputError(f"{name} = {fmt_value(raw)} is not finite; expected a finite real number")
    return v


@dataclass(frozen=True, slots=True)
class Field:
    """One input: how it is written, its unit, bounds, default and meaning.

    Bounds and default are in the edge unit ``unit``; the SI value is the edge value times
    ``factor`` (from :data:`UNITS`). ``attr`` is the name of the library attribute (SI) that the
    field fills; messages from the library name it, messages from files and flags name ``key``.
    """

    key: str
    meaning: str
    kind: Kind = "float"
    unit: str = ""
    attr: str | None = None
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    default: Any = None
    choices: tuple[str, ...] = ()
    flag: str | None = None
    note: str = ""
    item: Table | None = None  # the sub-table of a "tables" field
    example: Any = None  # a value for the example file where the default is none or required

    def __post_init__(self) -> None:
        if self.unit not in UNITS:
            raise ValueError(f"field {self.key}: unknown unit {self.unit!r}")

    # --- units ----------------------------------------------------------------------------
    @property
    def factor(self) -> float:
        """SI value per edge unit."""
        return UNITS[self.unit][0]

    @property
    def si_unit(self) -> str:
        """The SI unit of the library attribute."""
        return UNITS[self.unit][1]

    @property
    def name(self) -> str:
        """The library name (``attr``), else the key."""
        return self.attr or self.key

    def si_default(self) -> Any:
        """The default in SI (None if the field has none or is required)."""
        if self.default is None or self.default is REQUIRED:
            return None
        if self.kind in ("float", "float_pair") and not isinstance(self.default, str):
            if isinstance(self.default, tuple):
                return tuple(v * self.factor for v in self.default)
            return self.default * self.factor
        return self.default

    # --- ranges ---------------------------------------------------------------------------
    def _bounds_text(self, scale: float, unit: str) -> str:
        def num(v: float) -> str:
            return f"{v * scale:g}"

        lo = "(-inf" if self.low is None else ("(" if self.low_open else "[") + num(self.low)
        hi = "inf)" if self.high is None else num(self.high) + (")" if self.high_open else "]")
        return f"{lo}, {hi}" + (f" {unit}" if unit else "")

    def allowed(self, si: bool = False) -> str:
        """What is allowed, in words: a range with its unit, or the choices."""
        if self.kind == "choice":
            return "one of " + ", ".join(self.choices)
        if self.kind == "bool":
            return "true or false"
        if self.kind == "str":
            return "a string"
        if self.kind == "tables":
            return f"an array of tables [[{self.key}]]"
        if self.kind in ("float", "int", "per_tooth", "float_pair", "values"):
            scale, unit = (self.factor, self.si_unit) if si else (1.0, self.unit)
            u = f" {unit}" if unit else ""
            if self.low is None and self.high is None:
                return "any finite number"
            if self.high is None:
                return f"{'>' if self.low_open else '>='} {self.low * scale:g}{u}"  # type: ignore[operator]
            if self.low is None:
                return f"{'<' if self.high_open else '<='} {self.high * scale:g}{u}"
            return self._bounds_text(scale, unit)
        return ""

    def _outside(self, v: float, scale: float) -> bool:
        lo = None if self.low is None else self.low * scale
        hi = None if self.high is None else self.high * scale
        return bool(
            (lo is not None and (v < lo or (self.low_open and v == lo)))
            or (hi is not None and (v > hi or (self.high_open and v == hi)))
        )

    def _range_error(self, name: str, raw: Any, si: bool) -> InputError:
        unit = self.si_unit if si else self.unit
        return InputError(
            f"{name} = {fmt_value(raw)}{' ' + unit if unit else ''} is outside the allowed range "
            f"{self.allowed(si)}"
        )

    # --- validation -----------------------------------------------------------------------
    def check(self, value: Any, name: str | None = None) -> Any:
        """Validate an SI value of the library attribute; return it (ints as int)."""
        name = name or self.name
        if self.kind == "int":
            return self._int(name, value, si=True)
        if self.kind == "bool":
            if not isinstance(value, bool):
                raise InputError(f"{name} = {fmt_value(value)} must be true or false")
            return value
        if self.kind == "choice":
            if value not in self.choices:
                raise InputError(f"{name} = {fmt_value(value)} is not one of {', '.join(self.choices)}")
            return value
        if self.kind == "str":
            if not isinstance(value, str):
                raise InputError(f"{name} = {fmt_value(value)} must be a string")
            return value
        v = _number(name, value)
        if self._outside(v, self.factor):
            raise self._range_error(name, v, si=True)
        return v

    def check_array(self, values: Any, name: str | None = None, si: bool = False) -> np.ndarray:
        """Validate every value of an array (edge units, or SI with ``si``); the message names the first bad one."""
        import numpy as np

        name = name or self.name
        arr = np.asarray(values, dtype=float)
        scale = self.factor if si else 1.0
        bad = ~np.isfinite(arr)
        if self.low is not None:
            lo = self.low * scale
            bad |= (arr <= lo) if self.low_open else (arr < lo)
        if self.high is not None:
            hi = self.high * scale
            bad |= (arr >= hi) if self.high_open else (arr > hi)
        if bad.any():
            v = float(arr[np.argmax(bad)])
            if not math.isfinite(v):
                raise InputError(f"{name} = {fmt_value(v)} is not finite; expected a finite real number")
            raise self._range_error(name, v, si=si)
        return arr

    def _int(self, name: str, raw: Any, si: bool) -> int:
        if isinstance(raw, bool):
            raise InputError(f"{name} = {fmt_value(raw)} is not a whole number")
        if isinstance(raw, float):
            if not math.isfinite(raw) or not raw.is_integer():
                raise InputError(f"{name} = {fmt_value(raw)} is not a whole number")
            raw = int(raw)
        if not isinstance(raw, int):
            raise InputError(f"{name} = {fmt_value(raw)} is not a whole number")
        if self._outside(float(raw) if abs(raw) < 1e300 else math.copysign(math.inf, raw), 1.0):
            raise InputError(
                f"{name} = {fmt_value(raw)} is outside the allowed range "
                f"[{'-inf' if self.low is None else int(self.low)}, {'inf' if self.high is None else int(self.high)}]"
            )
        return raw

    def parse(self, raw: Any, where: str = "", name: str | None = None) -> Any:
        """Convert an edge value (TOML or flag) to SI after checking it; messages say ``where`` + key.

        ``name`` replaces the key in messages (a flag such as ``--torque-Nm``).
        """
        label = f"{where}{name or self.key}"
        kind = self.kind
        if kind == "int":
            return self._int(label, raw, si=False)
        if kind == "bool":
            if not isinstance(raw, bool):
                raise InputError(f"{label} = {fmt_value(raw)} must be true or false")
            return raw
        if kind == "choice":
            if not isinstance(raw, str) or raw not in self.choices:
                raise InputError(f"{label} = {fmt_value(raw)} is not one of {', '.join(self.choices)}")
            return raw
        if kind == "str":
            if not isinstance(raw, str):
                raise InputError(f"{label} = {fmt_value(raw)} must be a string")
            if "\x00" in raw:
                raise InputError(f"{label} contains a NUL character")
            return raw
        if kind == "float":
            return self.parse_number(raw, label)
        if kind == "float_pair":
            if not isinstance(raw, (list, tuple)) or len(raw) != 2:
                raise InputError(f"{label} = {fmt_value(raw)} must be two numbers [low, high]")
            lo, hi = (self.parse_number(v, f"{label}[{i + 1}]") for i, v in enumerate(raw))
            if not lo < hi:
                raise InputError(f"{label} = {fmt_value(list(raw))}: low must be below high")
            return (lo, hi)
        raise InputError(f"{label}: a {kind} value is read by its table")  # pragma: no cover

    def parse_number(self, raw: Any, label: str) -> float:
        """One number in edge units -> SI, checked against the bounds."""
        v = _number(label, raw)
        if self._outside(v, 1.0):
            raise self._range_error(label, raw if isinstance(raw, float) else v, si=False)
        return v * self.factor

    def parse_per_tooth(self, raw: Any, n: int, where: str = "") -> list[float]:
        """A number (every tooth) or a list of ``n`` numbers, edge units -> SI list."""
        label = f"{where}{self.key}"
        if isinstance(raw, (int, float)) and not isinstance(raw, bool):
            return [self.parse_number(raw, label)] * n
        if not isinstance(raw, list):
            raise InputError(f"{label} must be a number or a list of {n} numbers")
        if len(raw) != n:
            raise InputError(f"{label} has {len(raw)} entries; expected one per tooth ({n})")
        return [self.parse_number(v, f"{label}[{i + 1}]") for i, v in enumerate(raw)]

    # --- documentation ----------------------------------------------------------------------
    def default_text(self) -> str:
        """The default as the docs show it."""
        if self.default is REQUIRED:
            return "required"
        if self.default is None:
            return "none"
        if isinstance(self.default, bool):
            return "true" if self.default else "false"
        if isinstance(self.default, str):
            return f'"{self.default}"'
        if isinstance(self.default, tuple):
            return "[" + ", ".join(f"{v:g}" for v in self.default) + "]"
        return f"{self.default:g}"

    def toml_value(self) -> str:
        """The default as TOML text (for the example file)."""
        d = self.default
        if isinstance(d, bool):
            return "true" if d else "false"
        if isinstance(d, str):
            return f'"{d}"'
        if isinstance(d, tuple):
            return "[" + ", ".join(_toml_number(v) for v in d) + "]"
        if isinstance(d, (int, float)):
            return _toml_number(d)
        return '""'


def _toml_number(v: float) -> str:
    if isinstance(v, int) and not isinstance(v, bool):
        return str(v)
    text = repr(float(v))
    return text


@dataclass(frozen=True, slots=True)
class Table:
    """A TOML table (or array of tables) and its fields, in document order.

    ``name`` is the table path as written (``pair``, ``modification.pinion.tip``); ``pattern``
    the path shown in the docs (``modification.<member>.tip``). ``open_keys`` names the
    :class:`Field` that describes keys not listed (the parameters of ``[sweep]``).
    """

    name: str
    meaning: str
    fields: tuple[Field, ...]
    array: bool = False
    pattern: str = ""
    notes: str = ""
    open_keys: Field | None = None
    keys: dict[str, Field] = field(init=False, repr=False, compare=False, default_factory=dict)

    def __post_init__(self) -> None:
        self.keys.update({f.key: f for f in self.fields})
        if len(self.keys) != len(self.fields):
            raise ValueError(f"table {self.name}: duplicate keys")

    def __getitem__(self, key: str) -> Field:
        return self.keys[key]

    def by_attr(self, attr: str) -> Field:
        """The field that fills library attribute ``attr``."""
        for f in self.fields:
            if f.attr == attr:
                return f
        raise KeyError(attr)

    @property
    def heading(self) -> str:
        """How the table is written: ``[name]`` or ``[[name]]``."""
        path = self.pattern or self.name
        return f"[[{path}]]" if self.array else f"[{path}]"

    def check_keys(self, raw: Any, where: str, label: str | None = None) -> Mapping[str, Any]:
        """Raise unless ``raw`` is a table whose keys are all declared; return it."""
        label = label or self.heading
        if not isinstance(raw, Mapping):
            raise InputError(f"{where}{label} must be a table, got {_type_name(raw)}")
        for key in raw:
            if key not in self.keys and self.open_keys is None:
                raise InputError(f"{where}{label} unknown key {key!r}{closest(key, self.keys)}")
        return raw

    def read(self, raw: Any, where: str = "", label: str | None = None) -> dict[str, Any]:
        """Check and convert every scalar key of ``raw`` (edge units) -> {key: SI value}.

        Keys of kind ``per_tooth``, ``tables`` and ``values`` are returned as written, for the
        caller who knows their context (the number of teeth, the sub-table).
        """
        label = label or self.heading
        table = self.check_keys(raw, where, label)
        out: dict[str, Any] = {}
        for key, value in table.items():
            f = self.keys.get(key)
            if f is None or f.kind in ("per_tooth", "tables", "values"):
                out[key] = value
            else:
                out[key] = f.parse(value, f"{where}{label} ")
        return out


def _type_name(v: Any) -> str:
    return {bool: "a boolean", int: "an integer", float: "a number", str: "a string", list: "an array"}.get(
        type(v), type(v).__name__
    )


def flag_name(f: Field) -> str:
    """The command-line flag of a field (declared, else --key with dashes)."""
    return f.flag or "--" + f.key.replace("_", "-")


def iter_fields(tables: Sequence[Table]) -> Iterable[tuple[Table, Field]]:
    """Every (table, field) pair, sub-tables of ``tables`` fields included."""
    for t in tables:
        for f in t.fields:
            yield t, f
            if f.item is not None:
                yield from iter_fields([f.item])
