"""``docs/inputs.md``: the input reference, generated from the schema and the command-line parser.

Regenerate with ``python -m gearmesh.cli.reference > docs/inputs.md``; ``tests/test_reference_docs.py``
checks that the committed file is current.
"""

from __future__ import annotations

import argparse
import math
import sys

from .. import schema
from ..io.docs import table_markdown

__all__ = ["inputs_markdown"]

INTRO = """\
# gearmesh inputs: meaning, units, ranges, defaults

This page is generated from the declarations in `gearmesh.schema` and from the command-line
parser (`python -m gearmesh.cli.reference > docs/inputs.md`; a test checks that it is current).
Every input is declared there once, with its name as written, its unit, its SI factor, its bounds,
its default and its meaning; the library dataclasses validate with the same declarations, the
TOML reader and the flags convert with them, and `gearmesh example-config` is generated from them.

## How a bad input is reported

| Situation | Library (Python) | Command line |
|---|---|---|
| Invalid input: wrong type, outside the allowed range, inconsistent combination | `gearmesh.InputError` (a `ValueError`); the message names the field, its value and what is allowed | exit code **2** and exactly one line `gearmesh: error: MESSAGE` on stderr (no warning lines); nothing on stdout, no output file written. In a file the message starts with the file and the table, e.g. `pair.toml: [pinion] teeth = 4 is outside the allowed range [5, 100000]` |
| Usage error (unknown flag, a non-number for a number flag, a bad choice) | – | exit 2, one line `gearmesh: error: ... (see 'gearmesh mesh --help')` |
| Valid input outside the range a fitted formula or a standard was made for | `gearmesh.RangeWarning` (a `GearmeshWarning`); the result is computed | `gearmesh: warning: MESSAGE` on stderr, each message once; the exit code is unaffected |
| Legal design worth flagging (undercut, thin tip) | `GearmeshWarning` | `gearmesh: warning: ...` |
| File system error | `OSError` | exit 2, `gearmesh: error: cannot write 'PATH': REASON` naming the target (never a temporary file); no output file of the command is left |
| Out of memory | `MemoryError` | exit 2, `gearmesh: error: out of memory; ask for fewer positions or designs` |
| Ctrl-C (SIGINT) | `KeyboardInterrupt` | exit **130**, `gearmesh: interrupted; no partial output was left`; existing outputs keep their content (a sweep streamed to standard output: `standard output is incomplete, no output file was left`) |
| Any other exception (a bug) | the exception | exit **70**, one line `gearmesh: internal error: TYPE: MESSAGE (please report it with the command line)` |

Types in TOML files: an *int* key also accepts a float without fractional part (`teeth = 30.0`);
a *float* key accepts integers; booleans are never numbers and strings never booleans
(`plane_strain = "false"` is an error). `nan` and `inf` are refused ("is not finite"); integers
beyond 2^53 and values nested more than 20 levels deep are refused naming the key. A key the
table does not know is an error that names the closest valid key. Intervals: `[a, b]` is closed,
`(a, b]` leaves `a` out.

## 1. The TOML file

`gearmesh example-config` prints a complete commented file. A file describes a pair from scratch
or starts from a built-in pair (`preset = "..."`) and overrides only what differs. The `PAIR`
argument of the commands is a preset name (`gearmesh presets`) or a file: a name that is neither
a preset nor an existing path and does not end in `.toml` is an error naming the closest preset;
a file must be a regular file of at most 16 MiB, UTF-8 (a byte-order mark is accepted), valid TOML.
"""

CROSS = """\
### Conditions across keys (checked when the pair is built; all are errors)

| Condition | Message starts with |
|---|---|
| hf\\* − x > 0 (root circle below the pitch circle) | `dedendum_coefficient - profile_shift_coefficient = ... must be > 0` |
| rho_f\\* ≤ rho_max = (π/4 − x tan α0 − (hf\\* − x) tan α0) / (1/cos α0 − tan α0): the two tip roundings of a cutter tooth must not overlap (hf\\* = 1.25, x = 0, 20°: 0.472; Model II's 1.78: 0.196) | `root_radius_coefficient = ... is too large for this rack` |
| r_f/1000 ≤ bore radius < root radius r_f | `bore_radius_mm = ... mm must lie in [root radius / 1000, root radius)` |
| inv α_w = inv α0 + 2 tan α0 (x1 + x2)/(z1 + z2) > 0 | `pinion.profile_shift_coefficient + gear.profile_shift_coefficient = ... is too negative` |
| the tooth is not pointed below its tip circle | `pinion: the tooth is pointed below its tip circle` |
| the generated fillet is a simple curve, and some involute is left after undercut | `the generated fillet ... is not a simple curve` / `... undercut so deeply that no involute is left` |
| no interference: the mate's tip contacts above each member's form circle | `interference: ...` |
| contact ratio ≥ 1 | `contact ratio = ... is below 1` |
| a relief fits the active profile; a root relief ends below the start of the tip relief | `... tip relief length ... is longer than the active profile; allowed up to ...` |
| a crack leaves a load-bearing section below the highest contact (hx + hq > 0) | `... reaches ... mm past the tooth axis ...` |
| one crack per tooth, one measured table per tooth | `... puts a second crack on ...` |

Warnings (the result is still computed): undercut; tip thickness below 0.2 m; outside the
fitted range of Sainsot et al. (2004), h_f = r_f / r_bore in [1.4, 7] and θ_f in [0.01, 0.12] rad
(only with `fillet_foundation = "sainsot2004"`); x1 + x2 outside [−0.5, 2] of ISO 6336-1 method
B (`info`); a measured table that does not cover the active profile (its end values are held).
"""


def _presets() -> str:
    from ..presets import PRESETS

    lines = [
        "### The presets",
        "",
        "With a preset, every key the file leaves out keeps the preset's value.",
        "",
        "| Preset | z1/z2 | m | α0 | b | ha\\* | hf\\* | ρf\\* | x | bore | E, ν | torque |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, p in sorted(PRESETS.items()):
        g1, g2 = p.pair.pinion, p.pair.gear
        lines.append(
            f"| `{name}` | {g1.n_teeth}/{g2.n_teeth} | {g1.module * 1e3:g} mm | {math.degrees(g1.pressure_angle):g}° "
            f"| {p.pair.face_width * 1e3:g} mm | {g1.addendum_coefficient:g} | {g1.dedendum_coefficient:g} "
            f"| {g1.root_radius_coefficient:g} | {g1.profile_shift_coefficient:g}/{g2.profile_shift_coefficient:g} "
            f"| {g1.bore_radius * 1e3:g} mm | {g1.material.youngs_modulus * 1e-9:g} GPa, {g1.material.poisson_ratio:g} "
            f"| {p.torque:g} N m |"
        )
    lines += [
        "",
        "`gearmesh info PRESET` lists the inputs the source does not state and why they were chosen.",
        "",
    ]
    return "\n".join(lines)


def _fixed_width(prog: str) -> argparse.HelpFormatter:
    return argparse.RawDescriptionHelpFormatter(prog, width=100)


def _flags(parser: argparse.ArgumentParser) -> str:
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    out = [
        "## 2. Command line",
        "",
        "`gearmesh [--version] [-h] COMMAND ...`; `--help` after a command shows its flags. A flag that sets",
        "an input declared in the schema takes that input's range (and its message names the flag).",
        "",
    ]
    for name, sp in sub.choices.items():
        sp.formatter_class = _fixed_width  # the same text whatever the terminal
        usage = " ".join(sp.format_usage().replace("usage: ", "").split())
        out += [f"### `gearmesh {name}`", "", sp.description or "", "", f"`{usage}`", ""]
        rows = [a for a in sp._actions if not isinstance(a, argparse._HelpAction)]
        if not rows:
            continue
        out += ["| Argument | Meaning | Default |", "|---|---|---|"]
        for a in rows:
            flag = ", ".join(a.option_strings) or (a.metavar or a.dest)
            if a.option_strings and a.nargs != 0 and a.metavar:
                flag += f" {a.metavar}"
            help_text = (a.help or "").replace("|", "\\|")
            if a.choices and not isinstance(a.choices, dict):
                help_text += " (" + ", ".join(str(c) for c in a.choices) + ")"
            default = "" if a.default in (None, False, [], argparse.SUPPRESS) else f"`{a.default}`"
            out.append(f"| `{flag}` | {help_text} | {default or '–'} |")
        out.append("")
    return "\n".join(out)


def _library() -> str:
    from ..geometry.gear import _GEAR_FIELDS
    from ..stiffness.options import _FIELDS as OPTION_FIELDS

    s = schema
    groups = (
        ("`gearmesh.Material`", (s.pair.YOUNGS_MODULUS, s.pair.POISSON_RATIO)),
        (
            "`gearmesh.Gear` (also `material`; `GearPair(pinion=, gear=)` adds the cross-key checks)",
            _GEAR_FIELDS,
        ),
        ("`gearmesh.StiffnessOptions`", OPTION_FIELDS),
        (
            "`gearmesh.deviations.Relief`",
            tuple(s.RELIEF[k] for k in ("amount_um", "length_mm", "convention", "shape")),
        ),
        (
            "`gearmesh.stiffness.Crack`",
            tuple(s.CRACK[k] for k in ("q0_mm", "width_fraction", "q2_mm", "angle_deg")),
        ),
        (
            "`MeshModel.build` and `MeshModel.solve`",
            (s.pair.POSITIONS, s.pair.PERIODS, s.pair.FACE_SLICES, s.pair.TORQUE),
        ),
    )
    out = [
        "## 3. Library arguments (SI)",
        "",
        "The dataclasses are frozen and keyword-only, and check their fields in `__post_init__` with the",
        "declarations above (the same bounds in SI units); a message names the attribute.",
        "",
    ]
    from ..io.docs import field_row

    for title, fields in groups:
        out += [f"### {title}", "", "| Field | Meaning | Unit | Allowed | Default |", "|---|---|---|---|---|"]
        out += [field_row(f, si=True) for f in fields]
        out.append("")
    from ..mesh.analysis import MESH_POSITIONS_LIMIT
    from ..schema.limits import DEFAULT_MEMORY_BUDGET
    from ..studies.batch import CURVE_LIMIT
    from ..studies.memory import SWEEP_COEFFICIENTS as c
    from ..studies.sweep import SWEEP_CHUNK

    out += [
        "## 4. Size limits",
        "",
        f"* One mesh analysis (`gearmesh mesh`, `gearmesh.mesh.analyse`): at most {MESH_POSITIONS_LIMIT:,} positions over",
        "  its span (positions per period times periods); a result written as JSON takes about 2.5 kB of memory per position.",
        f"* A sweep: at most {s.studies.SWEEP_VALUES_LIMIT:,} values per parameter and {s.studies.SWEEP_DESIGNS_LIMIT:,}",
        f"  designs per grid; per-position curves (`--curves`) at most {CURVE_LIMIT / 2**30:g} GiB over the whole sweep",
        "  (refused up front with the estimate).",
        f"* Memory of `gearmesh sweep`: the designs are evaluated {SWEEP_CHUNK:,} at a time and the output (CSV, JSON",
        "  or table) is written as they come, straight into the temporary file of the output (the JSON's",
        "  columns, listed one after another, wait in an unnamed temporary file beside the output: 8 bytes a",
        "  number). The memory therefore does not grow with the number of designs, except for what a run",
        f"  keeps: `--plot` (the figure holds every design, about {c['plot_designs'] + 2 * c['plot_inputs']:.0f} bytes each",
        f"  with two parameters), a `list` sweep's values (about {c['list_values']:.0f} bytes a value) and one stiffness",
        "  model per distinct crack. Before any work the command estimates its peak resident memory from a model",
        "  fitted to measured runs (`gearmesh.studies.memory`; the figures in `docs/limits.md`) and refuses,",
        "  in one line naming the designs, the estimate and the budget, a run estimated above the **memory",
        f"  budget: {DEFAULT_MEMORY_BUDGET / 2**30:g} GiB or half the physical memory, whichever is smaller**, or",
        "  `--memory-budget-GiB`. In Python, `gearmesh.studies.sweep` returns the whole table (8 bytes per",
        "  column and design); `sweep_chunks` yields it a chunk at a time.",
        "* `gearmesh mesh`, `gearmesh map` (the Rp map, the Harris map) and `gearmesh compare` hold their",
        "  whole result and its text: their memory grows with the designs, loads, positions and face slices",
        "  (a mesh analysis to JSON about 2.5 kB per position, to CSV 1.8 kB). They are refused up front",
        "  by the same budget, from models of their own fitted the same way.",
        "",
    ]
    return "\n".join(out)


def inputs_markdown() -> str:
    """The whole input reference (markdown)."""
    from .run import build_parser

    s = schema
    parts = [INTRO]
    n = 1
    for table in s.TABLES:
        title = "Top-level keys" if not table.name else None
        parts.append(table_markdown(table, title=f"1.{n} " + (title or f"`{table.heading}`")))
        n += 1
        if table is s.MEMBER:
            parts.append(CROSS)
            parts.append(_presets())
    parts.append(_flags(build_parser()))
    parts.append(_library())
    return "\n".join(p.rstrip() + "\n" for p in parts)


if __name__ == "__main__":  # pragma: no cover
    sys.stdout.write(inputs_markdown())
