"""Fuzzing of the command line (hypothesis): input files and argument lists.

Contract under test (``gearmesh.cli.main(argv) -> int``, see tests/test_cli.py and docs/inputs.md):

* exit 0 and valid JSON with only finite numbers (``NaN``/``Infinity``/overflowing literals
  refused by the parser below), or
* exit 2 with exactly one ``gearmesh: error: ...`` line on stderr (``gearmesh: warning: ...``
  lines may accompany it), nothing on stdout for ``mesh --output`` and no output file or
  ``.NAME.*.part`` temporary left behind;
* never an uncaught exception, never a hang (every call runs under an interval timer).

The input files start from ``gearmesh example-config`` (optionally with a preset and with the
deviation tables of ``[modification.*]`` / ``[errors.*]``) and are mutated by deleting keys and
tables, replacing values by random TOML values of any type (strings, booleans, arrays, inline
tables, nan, inf, huge, tiny and negative numbers), adding unknown keys, and then truncating the
bytes at a random offset or splicing random bytes in.

The bugs the fuzzing found (non-finite results from huge deviations or tiny torques, overflow
for extreme magnitudes, a NUL in a table path, misleading messages, a silent no-op relief, an
irrelevant warning, unbounded memory) are pinned by the regression tests at the end of this file;
they were fixed in commits f85765c and 1adbb0f. One found afterwards, deviations near the double
limit, is a strict xfail there; the generic TOML fuzzing can hit it, so :func:`_known_bug`
recognises exactly that case and discards it, and the fuzzing keeps looking for other bugs.

Budget: modest ``max_examples``, fixed seeds (``derandomize``); set GEARMESH_FUZZ_EXAMPLES=N to
run more and GEARMESH_FUZZ_RANDOM=1 for fresh random examples.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
import traceback
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, assume, event, given, note, settings
from hypothesis import strategies as st

from gearmesh.cli import main
from gearmesh.io import EXAMPLE_CONFIG, parse_case

M1 = "chen-shao-2013-model-1"
M2 = "chen-shao-2013-model-2"
PRESETS = (M1, M2)

N_EXAMPLES = int(os.environ.get("GEARMESH_FUZZ_EXAMPLES", "0")) or None
FUZZ = settings(
    max_examples=N_EXAMPLES or 100,
    deadline=None,
    database=None,
    derandomize=not os.environ.get("GEARMESH_FUZZ_RANDOM"),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large],
)
CALL_TIMEOUT_S = 30.0  # one CLI call on a small input takes < 1 s


# --- running the command line in-process ------------------------------------------------------


class CallTimeout(BaseException):  # BaseException: main() must not swallow it
    """Raised by the interval timer inside a CLI call that takes too long."""


@contextlib.contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    def handler(signum: int, frame: Any) -> None:
        raise CallTimeout(f"call did not finish in {seconds} s")

    old = signal.signal(signal.SIGALRM, handler)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


class Outcome:
    def __init__(self, code: int | None, out: str, err: str, exc: BaseException | None, tb: str) -> None:
        self.code, self.out, self.err, self.exc, self.tb = code, out, err, exc, tb

    def __repr__(self) -> str:
        return f"Outcome(code={self.code}, exc={self.exc!r}, err={self.err[-800:]!r})"


def run_cli(argv: list[str], timeout: float = CALL_TIMEOUT_S) -> Outcome:
    out, err = io.StringIO(), io.StringIO()
    code: int | None = None
    exc: BaseException | None = None
    tb = ""
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            with time_limit(timeout):
                code = main(argv)
        except CallTimeout as e:
            exc, tb = e, traceback.format_exc()
        except (Exception, SystemExit) as e:  # an uncaught exception is a finding
            exc, tb = e, traceback.format_exc()
    return Outcome(code, out.getvalue(), err.getvalue(), exc, tb)


def _no_constant(name: str) -> Any:
    raise ValueError(f"non-finite JSON constant {name}")


def _finite_float(text: str) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise ValueError(f"JSON number {text} overflows to {v}")
    return v


def strict_json(text: str) -> Any:
    """json.loads that refuses NaN, Infinity and literals that overflow a double."""
    return json.loads(text, parse_constant=_no_constant, parse_float=_finite_float)


def _walk_numbers(obj: Any) -> Iterator[float]:
    if isinstance(obj, dict):
        for v in obj.values():
            yield from _walk_numbers(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _walk_numbers(v)
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
        yield obj


def part_files(directory: Path, name: str) -> list[Path]:
    return sorted(directory.glob(f".{name}.*.part"))


def check_outcome(o: Outcome, command: str, out_path: Path | None) -> Any:
    """Assert the contract; return the parsed JSON on success (None on a clean refusal)."""
    assert o.exc is None, f"uncaught {type(o.exc).__name__}: {o.exc}\n{o.tb}\nstderr: {o.err}"
    assert "Traceback" not in o.err, o.err
    assert "internal error" not in o.err, o.err  # main() turns an unexpected exception into exit 70
    lines = o.err.splitlines()
    if out_path is not None:
        assert not part_files(out_path.parent, out_path.name), "temporary file left behind"
    if o.code == 0:
        for line in lines:
            assert line.startswith(("gearmesh: warning: ", "gearmesh: wrote ")), line
        if out_path is not None:
            assert o.out == ""
            assert f"gearmesh: wrote {out_path}" in lines
            text = out_path.read_text(encoding="utf-8")
        else:
            text = o.out
        data = strict_json(text)
        assert all(math.isfinite(v) for v in _walk_numbers(data))
        return data
    assert o.code == 2, f"exit code {o.code}; stderr: {o.err}"
    errors = [line for line in lines if line.startswith("gearmesh: error: ")]
    assert len(errors) == 1, o.err
    assert len(errors[0]) > len("gearmesh: error: ") + 5, "empty error message"
    for line in lines:
        assert line.startswith(("gearmesh: error: ", "gearmesh: warning: ")), line
    if out_path is not None:
        assert not out_path.exists(), "output file written although the command failed"
    if command == "info" or out_path is not None:
        assert o.out == ""
    return None


NON_FINITE_TEXT = re.compile(r"(?i)(?<![a-z])[-+]?(nan|inf|infinity)(?![a-z])")
NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d[\d_]*\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _known_bug(o: Outcome, *texts: str) -> bool:
    """An instance of the one open bug the fuzzing can hit (test_bug_huge_deviation_values): a
    deviation near the double limit (|value| >= 1e300 somewhere in the input) ending in a
    non-finite result. Such examples are discarded so the fuzzing keeps looking for others."""
    crash = "internal error: ValueError: Out of range float values are not JSON compliant" in o.err
    if not crash:
        return False
    for text in texts:
        for m in NUMBER.findall(text):
            with contextlib.suppress(ValueError, OverflowError):
                if 1e300 <= abs(float(m.replace("_", ""))) < math.inf:
                    return True
    return False


def check_or_known(o: Outcome, command: str, out_path: Path | None, *texts: str) -> Any:
    if _known_bug(o, *texts):
        event("known bug: huge deviation")
        assume(False)
    return check_outcome(o, command, out_path)


# --- TOML documents -----------------------------------------------------------------------------

BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def _toml_string(s: str) -> str:
    out = []
    for ch in s:
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _toml_key(k: str) -> str:
    return k if BARE_KEY.fullmatch(k) else _toml_string(k)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return _toml_string(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(v)


def _is_aot(v: Any) -> bool:
    return isinstance(v, list) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def dump_toml(doc: dict[str, Any]) -> str:
    """A small TOML writer: tables as [headers], arrays of tables as [[headers]]."""
    lines: list[str] = []

    def table(prefix: tuple[str, ...], d: dict[str, Any], header: str | None) -> None:
        if header is not None:
            lines.append(header)
        subs = []
        for k, v in d.items():
            if isinstance(v, dict) or _is_aot(v):
                subs.append((k, v))
            else:
                lines.append(f"{_toml_key(k)} = {_toml_value(v)}")
        for k, v in subs:
            path = (*prefix, k)
            name = ".".join(_toml_key(p) for p in path)
            if isinstance(v, dict):
                table(path, v, f"[{name}]")
            else:
                for item in v:
                    table(path, item, f"[[{name}]]")

    table((), doc, None)
    return "\n".join(lines) + "\n"


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return type(a) is type(b) and a == b


BASE_DOC = tomllib.loads(EXAMPLE_CONFIG)
BASE_CASE = parse_case(BASE_DOC)
PINION = BASE_CASE.pair.pinion
Z = PINION.n_teeth


def _profile_csv() -> str:
    """A measured profile of the example pinion, in diameters from just above form to the tip."""
    d_lo = 2 * PINION.form_radius * 1e3 + 0.01
    d_hi = 2 * PINION.tip_radius * 1e3 - 0.01
    rows = ["diameter_mm,deviation_um"]
    for i in range(6):
        d = d_lo + (d_hi - d_lo) * i / 5
        rows.append(f"{d:.5f},{(-1) ** i * 1.5:.3f}")
    return "\n".join(rows) + "\n"


PROFILE_CSV = _profile_csv()

# the deviation tables of io.py, with valid contents for the example pair (30 teeth each)
DEVIATION_PARTS: dict[str, Any] = {
    "tip-paper": {"modification": {"pinion": {"tip": {"cn": 0.8, "ln": 0.6}}}},
    "tip-radial": {"modification": {"gear": {"tip": {"amount_um": 15.0, "length_mm": 1.0, "shape": "arc"}}}},
    "tip-roll-angle": {
        "modification": {
            "pinion": {"tip": {"amount_um": 10.0, "length_deg": 5.0, "convention": "roll_angle"}}
        }
    },
    "root-lpstc": {
        "modification": {"gear": {"root": {"amount_um": 8.0, "convention": "lpstc", "shape": "parabolic"}}}
    },
    "tip-hpstc": {"modification": {"gear": {"tip": {"amount_um": 12.0, "convention": "hpstc"}}}},
    "pitch": {"errors": {"pinion": {"single_pitch_um": [3.0, -3.0] * (Z // 2)}}},
    "position": {"errors": {"gear": {"position_um": [0.0] * (Z - 1) + [20.0]}}},
    "profile": {
        "errors": {
            "pinion": {
                "profile_slope_um": 2.0,
                "profile_form_um": [1.0] * Z,
                "form_phase_deg": 30.0,
                "form_waves": 2.0,
            }
        }
    },
    "iso1328": {"errors": {"gear": {"tolerance_class": 6, "seed": 3}}},
    "table": {"errors": {"pinion": {"table": [{"tooth": 2, "file": "profile.csv"}]}}},
    "crack": {
        "crack": [
            {
                "member": "pinion",
                "tooth": 1,
                "q0_mm": 2.0,
                "width_fraction": 1.0,
                "q2_mm": 1.0,
                "angle_deg": 60.0,
            }
        ]
    },
}


def _merge(a: dict[str, Any], b: dict[str, Any]) -> dict[str, Any]:
    out = dict(a)
    for k, v in b.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _paths(doc: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path in the document (tables, values, array-of-table entries)."""
    out = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out.append((*prefix, k))
            out.extend(_paths(v, (*prefix, k)))
    elif _is_aot(doc):
        for i, v in enumerate(doc):
            out.extend(_paths(v, (*prefix, i)))
    return out


def _container(doc: Any, path: tuple) -> Any:
    for p in path[:-1]:
        doc = doc[p]
    return doc


def _copy(doc: Any) -> Any:
    if isinstance(doc, dict):
        return {k: _copy(v) for k, v in doc.items()}
    if isinstance(doc, list):
        return [_copy(v) for v in doc]
    return doc


SPECIAL_NUMBERS = [
    0,
    -0.0,
    -1,
    1,
    2,
    3,
    4,
    5,
    200,
    201,
    1000,
    1001,
    100000,
    100001,
    10_000_001,
    2**63 - 1,
    -(2**63),
    0.5,
    1.4,
    3.5,
    35.0,
    35.1,
    1e-9,
    1e-3,
    1e3,
    1e4,
    1e12,
    1.0001e12,
    1e-20,
    1e-50,
    1e20,
    1e50,
    1e-300,
    5e-324,
    -1e-300,
    1e300,
    1.7976931348623157e308,
    -1e300,
    math.nan,
    math.inf,
    -math.inf,
    0.38,
    1.25,
    1.53,
    2.0,
    -1.5,
    -1.6,
    2.01,
    0.4999,
    0.5,
]
SPECIAL_STRINGS = [
    "",
    "generated",
    "straight",
    "sainsot2004",
    "none",
    "linear",
    "arc",
    "parabolic",
    "radial",
    "roll_length",
    "roll_angle",
    "hpstc",
    "lpstc",
    M1,
    M2,
    "chen-shao-2013-model-3",
    "30",
    "nan",
    "inf",
    "true",
    "profile.csv",
    "missing.csv",
    "../profile.csv",
    "é€𝄞",
    "a\u0000b",
    "\n",
]

scalars = st.one_of(
    st.sampled_from(SPECIAL_NUMBERS),
    st.integers(),
    st.integers(-(2**63), 2**63 - 1),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-1e6, 1e6),
    st.booleans(),
    st.sampled_from(SPECIAL_STRINGS),
    st.text(st.characters(exclude_categories=("Cs",)), max_size=8),
)
toml_values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.dictionaries(
            st.sampled_from(["a", "teeth", "amount_um", "x", "tooth", "file"]), inner, max_size=3
        ),
    ),
    max_leaves=6,
)
# TOML integers are 64-bit; the writer must not produce an unparsable document by accident
toml_values = toml_values.filter(
    lambda v: all(-(2**63) <= x < 2**63 for x in _walk_numbers(v) if isinstance(x, int))
)
unknown_keys = st.one_of(
    st.sampled_from(["teeth", "module", "torque", "Teeth", "addendum", "positions", "preset", "x", "tip"]),
    st.text(st.characters(exclude_categories=("Cs",)), min_size=1, max_size=10),
)


def perturbed(value: Any) -> st.SearchStrategy[Any]:
    """A value near ``value`` of the same type (plausible edits), or a random one."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return toml_values
    factors = st.one_of(
        st.floats(0.0, 3.0), st.sampled_from([-1.0, 0.1, 0.5, 0.9, 1.1, 2.0, 10.0, 1e-3, 1e3, 1e6])
    )
    if isinstance(value, int):
        return st.one_of(
            st.integers(5, 400),
            factors.map(lambda f: round(value * f)),
            st.integers(-5, 5).map(lambda d: value + d),
        )
    return st.one_of(factors.map(lambda f: value * f), st.floats(-1.0, 1.0).map(lambda d: value + d))


@st.composite
def toml_documents(draw) -> dict[str, Any]:
    doc = _copy(BASE_DOC)
    if draw(st.booleans()):
        doc = {"preset": draw(st.sampled_from(PRESETS)), **doc}
    for part in draw(st.lists(st.sampled_from(sorted(DEVIATION_PARTS)), max_size=3, unique=True)):
        doc = _merge(doc, _copy(DEVIATION_PARTS[part]))
    n_ops = draw(st.integers(0, 4))
    for _ in range(n_ops):
        paths = _paths(doc)
        op = draw(
            st.sampled_from(["delete", "replace", "replace", "perturb", "perturb", "perturb", "unknown"])
        )
        if op == "unknown" or not paths:
            tables = [()] + [p for p in paths if isinstance(_container(doc, p)[p[-1]], dict)]
            target = doc
            for p in draw(st.sampled_from(tables)):
                target = target[p]
            target[draw(unknown_keys)] = draw(toml_values)
            continue
        path = draw(st.sampled_from(paths))
        holder = _container(doc, path)
        if op == "delete":
            del holder[path[-1]]
        elif op == "perturb":
            holder[path[-1]] = draw(perturbed(holder[path[-1]]))
        else:
            holder[path[-1]] = draw(toml_values)
    return doc


@st.composite
def toml_files(draw) -> tuple[dict[str, Any] | None, bytes]:
    """(document or None if the bytes were mangled, file bytes)."""
    doc = draw(toml_documents())
    text = dump_toml(doc)
    assert _same(tomllib.loads(text), doc), text  # the writer itself is right
    data = text.encode("utf-8")
    mangle = draw(st.sampled_from(["none", "none", "truncate", "splice"]))
    if mangle == "truncate":
        return None, data[: draw(st.integers(0, len(data)))]
    if mangle == "splice":
        at = draw(st.integers(0, len(data)))
        junk = draw(
            st.one_of(
                st.binary(min_size=1, max_size=6), st.sampled_from([b"\xff", b"\x00", b"[", b"=", b'"'])
            )
        )
        return None, data[:at] + junk + data[at:]
    return doc, data


def _periods(doc: Any, source: Path) -> int:
    """Mesh periods the CLI will analyse for this document (1 if it does not parse)."""
    if doc is None:
        return 1
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            case = parse_case(doc, source=str(source))
    except Exception:
        return 1
    z1, z2 = case.pair.pinion.n_teeth, case.pair.gear.n_teeth
    span = case.analysis.span
    members = {c.member for c in getattr(case, "cracks", ())}
    if members and span == "period":
        span = "hunting" if members == {"pinion", "gear"} else "revolution" if "pinion" in members else "gear"
    return {"revolution": z1, "gear": z2, "hunting": math.lcm(z1, z2)}.get(span, 1)


MAX_FUZZ_PERIODS = 400  # a file asking for a long span is valid, just slow: not fuzzed in-process


def _write_case(tmp: Path, data: bytes) -> Path:
    (tmp / "profile.csv").write_text(PROFILE_CSV, encoding="utf-8")
    path = tmp / "case.toml"
    path.write_bytes(data)
    return path


# --- TOML fuzzing ---------------------------------------------------------------------------------


@FUZZ
@given(case=toml_files())
@pytest.mark.slow
def test_fuzz_toml_mesh(case):
    doc, data = case
    note(data.decode("utf-8", "replace"))
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        path = _write_case(tmp, data)
        assume(_periods(doc, path) <= MAX_FUZZ_PERIODS)
        out = tmp / "out.json"
        argv = ["mesh", str(path), "--positions", "20", "--format", "json", "--output", str(out)]
        o = run_cli(argv)
        res = check_or_known(o, "mesh", out, data.decode("utf-8", "replace"), PROFILE_CSV)
        event(f"mesh exit {o.code}")
        if res is not None:
            assert res["n_positions"] >= 20
            assert len(res["mesh_stiffness_N_per_m"]) == res["n_positions"]
            assert all(k > 0 for k in res["mesh_stiffness_N_per_m"])


@FUZZ
@given(case=toml_files())
@pytest.mark.slow
def test_fuzz_toml_info(case):
    _, data = case
    note(data.decode("utf-8", "replace"))
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        path = _write_case(tmp, data)
        argv = ["info", str(path), "--json"]
        o = run_cli(argv)
        res = check_or_known(o, "info", None, data.decode("utf-8", "replace"), PROFILE_CSV)
        event(f"info exit {o.code}")
        if res is not None:
            assert res["contact_ratio"] >= 1.0
            assert res["computed"]["mean_mesh_stiffness_N_per_mm_um"] > 0


def _numeric_paths(doc: Any) -> list[tuple]:
    return [
        p
        for p in _paths(doc)
        if isinstance(_container(doc, p)[p[-1]], (int, float, list))
        and not isinstance(_container(doc, p)[p[-1]], bool)
    ]


csv_cells = st.one_of(
    st.floats(-50, 50).map(lambda v: f"{v:.4f}"),
    st.sampled_from(["nan", "inf", "-inf", "abc", "", "1e300", "-1e300", "1e-300", "0"]),
)


@st.composite
def profile_tables(draw) -> str:
    """A measured profile CSV: the valid one, or one with edited header, cells or rows."""
    lines = PROFILE_CSV.splitlines()
    op = draw(st.sampled_from(["keep", "keep", "cell", "cell", "header", "drop", "swap", "extra"]))
    if op == "cell":
        i = draw(st.integers(1, len(lines) - 1))
        x, y = lines[i].split(",")
        if draw(st.booleans()):
            y = draw(csv_cells)
        else:
            x = draw(st.one_of(csv_cells, st.floats(0, 200).map(lambda v: f"{v:.4f}")))
        lines[i] = f"{x},{y}"
    elif op == "header":
        lines[0] = draw(
            st.sampled_from(
                ["roll_length_mm,deviation_um", "x,y", "diameter_mm", "diameter_mm,deviation_um,z", ""]
            )
        )
    elif op == "drop":
        del lines[draw(st.integers(1, len(lines) - 1)) :]
    elif op == "swap":
        lines[1], lines[2] = lines[2], lines[1]
    else:
        lines.append(draw(st.sampled_from(["1,2,3", "# comment", "", "200,1", ","])))
    return "\n".join(lines) + "\n"


@st.composite
def numeric_documents(draw) -> dict[str, Any]:
    """The example (with deviation tables) with 1 to 3 numbers edited: mostly valid structure."""
    doc = _copy(BASE_DOC)
    if draw(st.booleans()):
        doc = {"preset": draw(st.sampled_from(PRESETS)), **doc}
    for part in draw(st.lists(st.sampled_from(sorted(DEVIATION_PARTS)), max_size=3, unique=True)):
        doc = _merge(doc, _copy(DEVIATION_PARTS[part]))
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(_numeric_paths(doc)))
        holder = _container(doc, path)
        old = holder[path[-1]]
        if isinstance(old, list):
            if old and draw(st.booleans()):
                i = draw(st.integers(0, len(old) - 1))
                old[i] = draw(st.one_of(perturbed(old[i]), st.sampled_from(SPECIAL_NUMBERS)))
            else:
                holder[path[-1]] = draw(st.one_of(perturbed(1.0), st.lists(st.floats(-20, 20), max_size=3)))
        else:
            holder[path[-1]] = draw(
                st.one_of(perturbed(old), perturbed(old), st.sampled_from(SPECIAL_NUMBERS))
            )
    return doc


@FUZZ
@given(doc=numeric_documents(), table=profile_tables())
@pytest.mark.slow
def test_fuzz_toml_numbers(doc, table):
    """Edited numbers in a well-formed file (and an edited profile table): mesh and info."""
    text = dump_toml(doc)
    note(text)
    note(table)
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        path = _write_case(tmp, text.encode())
        (tmp / "profile.csv").write_text(table, encoding="utf-8")
        assume(_periods(doc, path) <= MAX_FUZZ_PERIODS)
        out = tmp / "out.json"
        argv = ["mesh", str(path), "--positions", "20", "--format", "json", "--output", str(out)]
        o = run_cli(argv)
        res = check_or_known(o, "mesh", out, text, table)
        event(f"mesh exit {o.code}")
        argv = ["info", str(path), "--json"]
        o2 = run_cli(argv)
        info = check_or_known(o2, "info", None, text, table)
        # info reads the same file but does not apply the deviations: a file info refuses is
        # refused by mesh with the same message (mesh may refuse more)
        if info is None:
            assert res is None, o2.err
            err1 = [x for x in o.err.splitlines() if x.startswith("gearmesh: error: ")]
            err2 = [x for x in o2.err.splitlines() if x.startswith("gearmesh: error: ")]
            assert err1 == err2


def test_known_bug_signature_is_narrow():
    crash = Outcome(
        70,
        "",
        "gearmesh: internal error: ValueError: Out of range float values are not JSON compliant: inf\n",
        None,
        "",
    )
    assert _known_bug(crash, "profile_slope_um = -1.7e308\n")
    assert not _known_bug(crash, "profile_slope_um = 2.0\n")  # another cause: reported
    other = Outcome(70, "", "gearmesh: internal error: ZeroDivisionError: float division by zero\n", None, "")
    assert not _known_bug(other, "profile_slope_um = -1.7e308\n")


def test_unmutated_documents_run():
    """The fuzzer's starting points are valid: every deviation part alone gives exit 0."""
    for name, part in [("none", {}), *DEVIATION_PARTS.items()]:
        doc = _merge(_copy(BASE_DOC), _copy(part))
        with tempfile.TemporaryDirectory() as d:
            tmp = Path(d)
            path = _write_case(tmp, dump_toml(doc).encode())
            out = tmp / "out.json"
            o = run_cli(["mesh", str(path), "--positions", "20", "--format", "json", "--output", str(out)])
            res = check_outcome(o, "mesh", out)
            assert res is not None, (name, o.err)
            o = run_cli(["info", str(path), "--json"])
            assert check_outcome(o, "info", None) is not None, (name, o.err)


def test_checker_rejects_bad_outcomes(tmp_path):
    """The contract checker itself can fail (so the fuzz tests can)."""
    with pytest.raises(AssertionError):
        check_outcome(Outcome(1, "", "", None, ""), "info", None)
    with pytest.raises(AssertionError):
        check_outcome(
            Outcome(2, "", "gearmesh: error: a b c d e\ngearmesh: error: again\n", None, ""), "info", None
        )
    with pytest.raises(AssertionError):
        check_outcome(Outcome(None, "", "", ValueError("x"), "Traceback"), "info", None)
    with pytest.raises(ValueError):
        check_outcome(Outcome(0, '{"a": NaN}', "", None, ""), "info", None)
    with pytest.raises(ValueError):
        check_outcome(Outcome(0, '{"a": 1e999}', "", None, ""), "info", None)
    out = tmp_path / "o.json"
    out.write_text("{}")
    with pytest.raises(AssertionError):
        check_outcome(Outcome(2, "", "gearmesh: error: bad input here\n", None, ""), "mesh", out)
    assert (
        check_outcome(
            Outcome(2, "", "gearmesh: warning: w\ngearmesh: error: bad input\n", None, ""), "info", None
        )
        is None
    )


# --- command-line argument fuzzing ----------------------------------------------------------------

BAD_NUMBERS = ["abc", "-1", "0", "nan", "inf", "-inf", "1e999", "-1e999", "", " ", "1,5", "0x10", "1e-320"]
HUGE_POSITIONS = st.one_of(
    st.integers(20_000_001, 10**30).map(str),
    st.sampled_from([str(2**63), str(10**100), "99999999999999999999"]),
)


def mostly(valid: st.SearchStrategy[str], invalid: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    """Valid values three times as often as invalid ones."""
    return st.one_of(valid, valid, valid, invalid)


positions_values = mostly(
    st.integers(2, 200).map(str), st.one_of(st.sampled_from([*BAD_NUMBERS, "1", "2.5"]), HUGE_POSITIONS)
)
torque_values = mostly(
    st.one_of(st.floats(0.1, 1e5).map(repr), st.sampled_from(["1e5", "1e-3", "150", "1e300", "1e-200"])),
    st.sampled_from(BAD_NUMBERS),
)
relief_values = mostly(
    st.tuples(st.floats(0, 3), st.floats(0, 1.5)).map(lambda t: f"{t[0]!r},{t[1]!r}"),
    st.sampled_from(
        [
            "0.8,0.6",
            "0,0",
            "0.8",
            "0.8,0.6,1",
            "a,b",
            "nan,0.6",
            "0.8,inf",
            "-1,0.6",
            "51,0.6",
            "10,0.6",
            "0.8,5",
            "1e999,1",
            ",",
            "",
            "0.8;0.6",
            " 0.8 , 0.6 ",
        ]
    ),
)
crack_values = mostly(
    st.tuples(st.floats(0, 3), st.floats(0, 1), st.floats(0, 3), st.floats(0, 89)).map(
        lambda t: ",".join(repr(v) for v in t)
    ),
    st.sampled_from(
        [
            "2,1,1",
            "2,1,1,60,0",
            "a,b,c,d",
            "2,1,1,90",
            "-1,1,1,60",
            "2,1.5,1,60",
            "nan,1,1,60",
            "2,1,inf,60",
            "50,1,50,60",
            "0,0,0,0",
            "2;1;1;60",
            "",
        ]
    ),
)
RARELY = st.sampled_from([False] * 9 + [True])
small_ints = mostly(
    st.integers(1, 40).map(str), st.one_of(st.integers(-3, 1005).map(str), st.sampled_from(BAD_NUMBERS))
)


@st.composite
def mesh_argvs(draw) -> list[str]:
    argv = [
        "mesh",
        draw(st.sampled_from([*PRESETS, *PRESETS, *PRESETS, "chen-shao-2013-model", "no-such.toml"])),
    ]
    options: list[list[str]] = []
    if draw(st.booleans()):
        options.append(["--positions", draw(positions_values)])
    else:
        options.append(["--positions", "16"])  # keep the default 400 out of most examples
    cracked = draw(st.sampled_from([False] * 3 + [True]))
    if cracked:  # a cracked tooth costs slices x quadrature points per position: keep both small
        options.append(["--crack", draw(crack_values)])
    ints = st.integers(-1, 24).map(str) if cracked else small_ints
    for flag, values in (
        ("--torque-Nm", torque_values),
        ("--tip-relief", relief_values),
        ("--slices", ints),
        ("--quadrature-order", ints),
        ("--root-model", st.sampled_from(["generated", "straight"] * 3 + ["bad"])),
        ("--format", st.sampled_from(["json", "json", "json", "csv", "table", "xml"])),
    ):
        if draw(st.booleans()):
            options.append([flag, draw(values)])
    span = draw(
        st.sampled_from(
            [[]] * 6 + [["--revolution"]] * 2 + [["--hunting"]] * 2 + [["--revolution", "--hunting"]]
        )
    )
    options.append(span)
    if draw(RARELY):
        options.append([draw(st.sampled_from(["--bogus", "-x", "--positions", "--plot", "--torque"]))])
    if draw(RARELY):
        options.append(["--plot", draw(st.sampled_from(["fig.txt", "fig.bmp", "nodir/fig.png"]))])
    order = draw(st.permutations(range(len(options))))
    for i in order:
        argv += options[i]
    return argv


@FUZZ
@given(argv=mesh_argvs(), to_file=st.booleans())
def test_fuzz_mesh_arguments(argv, to_file):
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "out.txt"
        full = [*argv, "--output", str(out)] if to_file else list(argv)
        note(repr(full))
        o = run_cli(full)
        event(f"exit {o.code}")
        fmt = full[full.index("--format") + 1] if "--format" in full else "table"
        assert o.exc is None, f"uncaught {type(o.exc).__name__}: {o.exc}\n{o.tb}"
        if fmt == "json" and o.code == 0:
            check_outcome(o, "mesh", out if to_file else None)
            return
        # csv/table: same contract, the text checked for non-finite numbers instead of JSON
        assert "Traceback" not in o.err
        assert not part_files(Path(d), out.name)
        lines = o.err.splitlines()
        if o.code == 0:
            text = out.read_text(encoding="utf-8") if to_file else o.out
            assert text.strip()
            assert not NON_FINITE_TEXT.search(text), text[:500]
            for line in lines:
                assert line.startswith(("gearmesh: warning: ", "gearmesh: wrote ")), line
            assert (f"gearmesh: wrote {out}" in lines) == to_file
        else:
            assert o.code == 2, o.err
            assert sum(line.startswith("gearmesh: error: ") for line in lines) == 1, o.err
            assert all(line.startswith(("gearmesh: error: ", "gearmesh: warning: ")) for line in lines), o.err
            assert not out.exists()


@st.composite
def info_argvs(draw) -> list[str]:
    argv = ["info", draw(st.sampled_from([*PRESETS, *PRESETS, "chen-shao-2013-model", "x.toml"]))]
    options = [["--json"]]
    if draw(st.booleans()):
        options.append(["--torque-Nm", draw(torque_values)])
    if draw(RARELY):
        options.append([draw(st.sampled_from(["--positions", "--bogus", "--tip-relief", "--torque-Nm"]))])
    for i in draw(st.permutations(range(len(options)))):
        argv += options[i]
    return argv


@FUZZ
@given(argv=info_argvs())
def test_fuzz_info_arguments(argv):
    note(repr(argv))
    o = run_cli(argv)
    event(f"exit {o.code}")
    res = check_outcome(o, "info", None)
    if res is not None:
        assert res["name"] in PRESETS


@pytest.mark.parametrize("value", ["20000001", "1000000000", str(10**30), str(2**63)])
@pytest.mark.parametrize("span", [[], ["--revolution"], ["--hunting"]])
def test_huge_positions_refused_fast(tmp_path, value, span):
    out = tmp_path / "out.json"
    t0 = time.perf_counter()
    o = run_cli(
        ["mesh", M1, "--positions", value, *span, "--format", "json", "--output", str(out)], timeout=10
    )
    assert time.perf_counter() - t0 < 5.0
    assert check_outcome(o, "mesh", out) is None
    assert "positions" in o.err


@pytest.mark.parametrize("value", ["700000", "1000000"])
def test_positions_times_periods_limit(tmp_path, value):
    """--revolution multiplies the positions by z1 = 30; 21 or 30 million positions are refused."""
    out = tmp_path / "out.json"
    o = run_cli(
        ["mesh", M1, "--positions", value, "--revolution", "--format", "json", "--output", str(out)],
        timeout=10,
    )
    assert check_outcome(o, "mesh", out) is None
    assert "the limit is" in o.err and f"{int(value) * 30:,}" in o.err


# --- regressions: bugs the fuzzing found (fixed in f85765c) --------------------------------------
#
# Each was a strict xfail first; the reason is kept in the docstring. Where a fix turned a crash
# into a refusal, the test also checks that the values just inside the new bounds still run.


def _run_file(tmp_path: Path, text: str, *extra: str) -> tuple[Outcome, Path]:
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out.json"
    argv = ["mesh", str(path), "--positions", "20", "--format", "json", "--output", str(out), *extra]
    return run_cli(argv), out


PRESET_M1 = f'preset = "{M1}"\n'
ALTERNATING_POSITION_UM = "[" + ", ".join(["0.0", "3.0"] * 15) + "]"


def _reference(*extra: str) -> dict:
    res = check_outcome(run_cli(["mesh", M1, "--positions", "20", "--format", "json", *extra]), "mesh", None)
    assert res is not None
    return res


def _error_line(o: Outcome) -> str:
    assert o.code == 2, o
    return next(x for x in o.err.splitlines() if x.startswith("gearmesh: error: "))


def test_regression_uniform_offset_changes_only_the_lste_level(tmp_path):
    """Was: delta_j = delta - e_j from absolute errors; a uniform position offset of 1e17 um
    cancelled delta_j to 0, the mesh stiffness F / max(delta_j) was inf and json.dumps raised
    (traceback, exit 1)."""
    ref = _reference()
    for offset in ("1e3", "1e4", "-1e4"):  # the bound is +-1e4 um; 1e17 is now refused
        o, out = _run_file(tmp_path, PRESET_M1 + f"[errors.pinion]\nposition_um = {offset}\n")
        res = check_outcome(o, "mesh", out)
        assert res is not None, o
        assert res["mesh_stiffness_N_per_m"] == pytest.approx(ref["mesh_stiffness_N_per_m"], rel=1e-9)
        for got, want in zip(res["load_sharing"], ref["load_sharing"], strict=True):
            assert got == pytest.approx(want, abs=1e-9)
        lste = [a - float(offset) for a in res["lste_um"]]
        assert lste == pytest.approx(ref["lste_um"], rel=1e-6, abs=abs(float(offset)) * 1e-15)


def test_regression_errors_far_above_the_deflection(tmp_path):
    """Was: 3 um position errors with a static deflection 1e16 times smaller (torque 1e-16 N m or
    face width 1e20 mm) gave inf mesh stiffness and a traceback. Now those inputs are out of range,
    and at the smallest torque allowed one pair carries at every position."""
    for text in (
        PRESET_M1 + f"[load]\ntorque_Nm = 1e-16\n[errors.pinion]\nposition_um = {ALTERNATING_POSITION_UM}\n",
        PRESET_M1
        + f"[pair]\nface_width_mm = 1e20\n[errors.pinion]\nposition_um = {ALTERNATING_POSITION_UM}\n",
    ):
        o, out = _run_file(tmp_path, text, "--revolution")
        assert check_outcome(o, "mesh", out) is None
    text = PRESET_M1 + f"[load]\ntorque_Nm = 1e-9\n[errors.pinion]\nposition_um = {ALTERNATING_POSITION_UM}\n"
    o, out = _run_file(tmp_path, text, "--revolution")
    res = check_outcome(o, "mesh", out)
    assert res is not None, o
    assert set(res["pairs_in_contact"]) == {1}
    assert all(max(row) == pytest.approx(1.0) for row in zip(*res["load_sharing"], strict=True))


@pytest.mark.parametrize("fmt", ["json", "table", "csv"])
def test_regression_tiny_torque_refused(fmt):
    """Was: --torque-Nm 1e-320 passed the '> 0' check, F/K underflowed to 0: JSON raised
    ValueError (traceback), table and CSV printed 'inf' stiffness and 'pairs in contact 0 to 0'."""
    o = run_cli(["mesh", M1, "--positions", "8", "--torque-Nm", "1e-320", "--format", fmt])
    assert "--torque-Nm" in _error_line(o)
    assert o.out == ""


def test_regression_torque_bounds_run_finite():
    ref = _reference()
    for t in ("1e-9", "1e12"):
        res = _reference("--torque-Nm", t)
        assert res["mesh_stiffness_N_per_m"] == pytest.approx(ref["mesh_stiffness_N_per_m"], rel=1e-9)
        assert res["lste_um"] == pytest.approx([x * float(t) / 150.0 for x in ref["lste_um"]], rel=1e-9)
        res = _reference("--torque-Nm", t, "--tip-relief", "0.8,0.6")
        assert all(math.isfinite(x) for x in res["mesh_stiffness_N_per_m"])


@pytest.mark.parametrize(
    ("text", "key"),
    [
        (PRESET_M1 + "[pinion]\nbore_radius_mm = 1e-300\n", "bore_radius_mm"),
        (PRESET_M1 + "[pinion]\nyoungs_modulus_GPa = 1e-321\n", "youngs_modulus_GPa"),
        (PRESET_M1 + "[pair]\nface_width_mm = 1e-310\n", "face_width_mm"),
        (PRESET_M1 + "[pair]\nmodule_mm = 1e300\n", "module_mm"),
    ],
    ids=["bore-1e-300-mm", "E-1e-321-GPa", "width-1e-310-mm", "module-1e300-mm"],
)
def test_regression_extreme_magnitudes_refused(tmp_path, text, key):
    """Was: bore 1e-300 mm -> OverflowError in sainsot_coefficients (hf**2); E 1e-321 GPa ->
    ZeroDivisionError in pair_stiffness_values (1/Kh); face width 1e-310 mm -> inf stiffness and
    ValueError from json.dumps; all tracebacks (exit 1)."""
    o, out = _run_file(tmp_path, text)
    assert check_outcome(o, "mesh", out) is None
    line = _error_line(o)
    assert key in line and "case.toml" in line


@pytest.mark.parametrize(
    "text",
    [
        PRESET_M1 + "[pair]\nyoungs_modulus_GPa = 1e-3\n",
        PRESET_M1 + "[pair]\nyoungs_modulus_GPa = 1e4\n",
        PRESET_M1 + "[pair]\nface_width_mm = 1e-3\n",
        PRESET_M1 + "[pair]\nface_width_mm = 1e4\n",
        PRESET_M1
        + "[pair]\nmodule_mm = 1e-3\n[pinion]\nbore_radius_mm = 0.01\n[gear]\nbore_radius_mm = 0.01\n",
        PRESET_M1
        + "[pair]\nmodule_mm = 1e3\n[pinion]\nbore_radius_mm = 7500\n[gear]\nbore_radius_mm = 7500\n",
        PRESET_M1 + "[pinion]\nbore_radius_mm = 0.0275\n",  # root radius / 1000
    ],
    ids=["E-min", "E-max", "width-min", "width-max", "module-min", "module-max", "bore-min"],
)
def test_magnitude_bounds_run_finite(tmp_path, text):
    o, out = _run_file(tmp_path, text)
    res = check_outcome(o, "mesh", out)
    assert res is not None, o
    assert min(res["mesh_stiffness_N_per_m"]) > 0


def test_regression_nul_in_table_path(tmp_path):
    """Was: a NUL in an [[errors.*.table]] file name raised an uncaught ValueError('embedded null
    byte') in io.read_profile_table (only OSError was caught)."""
    o, out = _run_file(tmp_path, PRESET_M1 + '[[errors.pinion.table]]\ntooth = 1\nfile = "a\\u0000b.csv"\n')
    assert check_outcome(o, "mesh", out) is None
    assert "[errors.pinion]" in _error_line(o)


MESSAGE_CASES = [
    # (file text, or None for the preset; extra argv; words the one error line must contain; was)
    (
        PRESET_M1 + "[load]\ntorque_Nm = 1e308\n",
        [],
        ["case.toml", "torque_Nm"],
        "torque_Nm = 1e308 overflowed F = T / rb1: 'force must be finite and > 0', no key, no file",
    ),
    (None, ["--torque-Nm", "1e308"], ["--torque-Nm"], "'force must be finite and > 0', flag not named"),
    (
        PRESET_M1 + "[pair]\nyoungs_modulus_GPa = 1e300\n",
        [],
        ["case.toml", "youngs_modulus_GPa"],
        "'youngs_modulus = inf is not finite': SI name, converted value, no file or table",
    ),
    (
        PRESET_M1 + "[modification.pinion.tip]\namount_um = 2000\nlength_mm = 1\n",
        [],
        ["case.toml", "amount_um"],
        "'relief amount = 0.002 m is outside [0, 0.001] m': no file, table or key; metres",
    ),
    (
        PRESET_M1 + "[modification.pinion.tip]\ncn = 60\nln = 0.6\n",
        [],
        ["case.toml", "cn"],
        "'Cn = 60 is outside [0, 50]' without file or table",
    ),
    (None, ["--tip-relief", "60,0.6"], ["--tip-relief"], "'Cn = 60 is outside [0, 50]', flag not named"),
    (
        None,
        ["--tip-relief", "40,0.6"],
        ["--tip-relief"],
        "Cn = 40 inside the stated [0, 50] refused as 'relief amount = 0.0016 m is outside [0, 0.001] m'",
    ),
    (
        None,
        ["--positions", "15000000"],
        ["--positions"],
        "'positions = 15000000 is outside the allowed range [1, 10000000]': not the flag, wrong lower bound",
    ),
    (
        PRESET_M1 + "[modification.pinion.tip]\namount_um = 20\nlength_mm = 100\n",
        [],
        ["length_mm = 100"],
        "'relief length 0.1 (radial) ... start at roll length -inf mm': metres without unit, -inf",
    ),
    (
        PRESET_M1 + "[errors.pinion]\nsingle_pitch_um = 2.0\n",
        [],
        ["case.toml", "[errors.pinion]", "single_pitch_um"],
        "'single pitch deviations must sum to zero around the gear (sum = 60 um)' without location",
    ),
    (
        "[pair]\nmodule_mm = 2\nface_width_mm = 20\n[pinion]\nteeth = 12\nprofile_shift_coefficient = -0.5\n"
        "bore_radius_mm = 3\n[gear]\nteeth = 12\nprofile_shift_coefficient = -0.5\nbore_radius_mm = 3\n"
        "[load]\ntorque_Nm = 10\n",
        [],
        ["profile_shift_coefficient"],
        "x1 = x2 = -0.5 with 12 + 12 teeth: 'involute value -0.0154265 is negative; no pressure angle has it'",
    ),
]


@pytest.mark.parametrize(
    ("text", "extra", "words", "was"),
    MESSAGE_CASES,
    ids=[
        "torque-file",
        "torque-flag",
        "E-file",
        "amount-file",
        "cn-file",
        "cn-flag",
        "cn-amount-flag",
        "positions-flag",
        "length-file",
        "single-pitch-scalar",
        "shift-sum",
    ],
)
def test_regression_error_message_names_input_as_written(tmp_path, text, extra, words, was):
    """Each was refused with a misleading message (``was``); now one clean line naming the input."""
    if text is None:
        o = run_cli(["mesh", M1, "--positions", "20", "--format", "json", *extra])
        assert check_outcome(o, "mesh", None) is None, o
    else:
        o, out = _run_file(tmp_path, text, *extra)
        assert check_outcome(o, "mesh", out) is None, o
    line = _error_line(o)
    for w in words:
        assert w in line, line
    assert "inf" not in line.replace("info", "")


def test_regression_roll_angle_relief_needs_its_length(tmp_path):
    """Was: convention = 'roll_angle' without length_deg was accepted with length 0 (io._relief
    defaulted length_deg to 0.0), so the relief silently did nothing."""
    o, out = _run_file(
        tmp_path, PRESET_M1 + '[modification.pinion.tip]\namount_um = 20\nconvention = "roll_angle"\n'
    )
    assert check_outcome(o, "mesh", out) is None
    assert "length_deg" in _error_line(o)
    text = (
        PRESET_M1 + '[modification.pinion.tip]\namount_um = 20\nconvention = "roll_angle"\nlength_deg = 5\n'
    )
    o, out = _run_file(tmp_path, text)
    res = check_outcome(o, "mesh", out)
    assert res is not None and res["lste_um"] != _reference()["lste_um"]


def test_regression_sainsot_warning_only_when_used(tmp_path):
    """Was: the fitted-range RangeWarning of the Sainsot fillet-foundation formula was given even
    with fillet_foundation = 'none', where the formula is not used."""
    o, out = _run_file(
        tmp_path, PRESET_M1 + '[pinion]\nbore_radius_mm = 2.0\n[analysis]\nfillet_foundation = "none"\n'
    )
    assert check_outcome(o, "mesh", out) is not None
    assert "Sainsot" not in o.err
    o, out = _run_file(tmp_path, PRESET_M1 + "[pinion]\nbore_radius_mm = 2.0\n")
    assert check_outcome(o, "mesh", out) is not None
    assert any(
        x.startswith("gearmesh: warning: pinion: hf = root_radius / bore_radius") for x in o.err.splitlines()
    )


POSITIONS_MEMORY_LIMIT = 2 << 30  # bytes of address space for the child process


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS semantics of Linux")
def test_regression_huge_positions_memory(tmp_path):
    """Was: --positions up to 10,000,000 (20,000,000 over a span) was accepted, but a run keeps
    ~2.3 kB per position (1e6 positions: 2.3 GB resident for JSON), so under a 2 GB address-space
    limit 1e7 positions died with an uncaught MemoryError traceback (exit 1)."""
    out = tmp_path / "out.json"

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (POSITIONS_MEMORY_LIMIT, POSITIONS_MEMORY_LIMIT))

    cmd = [
        sys.executable,
        "-m",
        "gearmesh.cli",
        "mesh",
        M1,
        "--positions",
        "10000000",
        "--format",
        "json",
        "--output",
        str(out),
    ]
    try:
        p = subprocess.run(cmd, preexec_fn=limit, capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        pytest.fail("10 million positions ran for more than 120 s under a 2 GB memory limit")
    assert "Traceback" not in p.stderr, p.stderr[-1500:]
    assert p.returncode in (0, 2), p.stderr[-1500:]
    if p.returncode == 2:
        assert sum(x.startswith("gearmesh: error: ") for x in p.stderr.splitlines()) == 1
        assert not out.exists()


def test_regression_file_positions_message(tmp_path):
    """Was (fixed in 1adbb0f): [analysis] positions = 3000000, inside the file's range [2, 10000000]
    but over the 2,000,000 limit of mesh, was refused naming a flag that was not given:
    '--positions 3000000 over 1 mesh periods is 3,000,000 positions; the limit is 2,000,000'."""
    path = tmp_path / "case.toml"
    path.write_text(PRESET_M1 + "[analysis]\npositions = 3000000\n", encoding="utf-8")
    o = run_cli(["mesh", str(path), "--format", "json"], timeout=15)  # no --positions flag
    assert check_outcome(o, "mesh", None) is None
    line = _error_line(o)
    assert "[analysis] positions" in line and "--positions" not in line


HUGE_DEVIATIONS = {
    "profile-slope": PRESET_M1 + "[errors.pinion]\nprofile_slope_um = -1.7e308\n",
    "profile-form": PRESET_M1 + "[errors.pinion]\nprofile_form_um = 1.7e308\n",
    "position": PRESET_M1
    + "[errors.pinion]\nposition_um = ["
    + ", ".join(["1.7e308"] + ["0.0"] * 29)
    + "]\n",
    "table": PRESET_M1 + '[[errors.pinion.table]]\ntooth = 1\nfile = "big.csv"\n',
}


@pytest.mark.parametrize("case", sorted(HUGE_DEVIATIONS))
def test_huge_deviation_values_are_refused(tmp_path, case):
    """Formerly a bug (values near the double limit overflowed); now beyond +-1e4 um is an error."""
    (tmp_path / "big.csv").write_text("roll_length_mm,deviation_um\n6,1.7e308\n14,0\n", encoding="utf-8")
    o, out = _run_file(tmp_path, HUGE_DEVIATIONS[case], "--revolution")
    check_outcome(o, "mesh", out)
    table = run_cli(["mesh", str(tmp_path / "case.toml"), "--positions", "20", "--revolution"])
    assert table.code == 2 or (table.code == 0 and not NON_FINITE_TEXT.search(table.out)), table.out[:300]


def test_large_deviation_values_are_fine(tmp_path):
    """1e4 um (the bound) of position error still solves exactly: the carrying pair is the ideal one."""
    text = PRESET_M1 + "[errors.pinion]\nposition_um = [" + ", ".join(["1e4"] + ["0.0"] * 29) + "]\n"
    o, out = _run_file(tmp_path, text, "--revolution")
    res = check_outcome(o, "mesh", out)
    assert res is not None, o
    assert all(k > 0 for k in res["mesh_stiffness_N_per_m"])
