"""Every input of gearmesh, declared once (name as written, unit, SI factor, bounds, default, meaning).

The library dataclasses validate with these declarations, the TOML reader and the command-line
flags convert with them, and ``gearmesh example-config`` and ``docs/inputs.md`` are generated
from them. This package sits at the base of the flow: it imports only :mod:`gearmesh.errors`.
"""

from . import limits
from .compare import VARIANT
from .core import REQUIRED, UNITS, Field, Table, closest, flag_name, fmt_value, iter_fields
from .deviations import CRACK, ERRORS, LEAD, RELIEF
from .dynamics import DYNAMICS
from .montecarlo import MONTECARLO
from .pair import ANALYSIS, LOAD, MEMBER, PAIR, TOP
from .studies import OPTIMIZE, SWEEP, SWEEP_PARAMETERS

# the tables of an input file, in the order of the docs and of the example file
TABLES: tuple[Table, ...] = (
    TOP,
    PAIR,
    MEMBER,
    LOAD,
    ANALYSIS,
    RELIEF,
    LEAD,
    ERRORS,
    CRACK,
    SWEEP,
    OPTIMIZE,
    DYNAMICS,
    VARIANT,
    MONTECARLO,
)

__all__ = [
    "ANALYSIS",
    "CRACK",
    "DYNAMICS",
    "ERRORS",
    "LEAD",
    "LOAD",
    "MEMBER",
    "MONTECARLO",
    "OPTIMIZE",
    "PAIR",
    "RELIEF",
    "REQUIRED",
    "SWEEP",
    "SWEEP_PARAMETERS",
    "TABLES",
    "TOP",
    "UNITS",
    "VARIANT",
    "Field",
    "Table",
    "closest",
    "flag_name",
    "fmt_value",
    "iter_fields",
    "limits",
]
