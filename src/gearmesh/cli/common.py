"""What every command shares: flags declared by the schema, the one range syntax, loading a case,
progress messages, and the outputs that are written together at the end.

Only the standard library and :mod:`gearmesh.schema` are imported here at module level, so that
``gearmesh --help`` starts fast; the library is imported by the commands when they run.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from typing import IO, TYPE_CHECKING, Any

from .. import schema
from ..errors import InputError, warn
from ..schema.core import Field, flag_name

if TYPE_CHECKING:
    from ..io import Case

PROG = "gearmesh"

__all__ = [
    "PROG",
    "Outputs",
    "Progress",
    "StdoutIncomplete",
    "add_field_flag",
    "add_memory_budget",
    "add_quiet",
    "field_value",
    "floats",
    "load",
    "memory_budget",
    "progress",
    "value_range",
    "warn_design",
]


EXIT_INFEASIBLE = 3  # a study ran but no design meets its constraint (its output says so)


def add_field_flag(
    parser: argparse.ArgumentParser | argparse._ArgumentGroup,
    f: Field,
    help_text: str | None = None,
    **kw: Any,
) -> None:
    """A flag for schema field ``f``: its declared name, unit and range in the help."""
    kind = {"int": int, "float": float}.get(f.kind, str)
    unit = f" [{f.unit}]" if f.unit else ""
    text = help_text or f.meaning
    allowed = f.allowed()
    extra: dict[str, Any] = {}
    if f.kind == "choice":
        extra["choices"] = f.choices
    parser.add_argument(
        flag_name(f),
        dest=kw.pop("dest", f.key),
        type=kind,
        metavar=kw.pop("metavar", f.key.split("_")[0].upper() if f.kind != "choice" else None),
        help=f"{text}{unit}; {allowed}"
        + (f" (default: {kw.pop('default_text')})" if "default_text" in kw else ""),
        **extra,
        **kw,
    )


def field_value(f: Field, value: Any) -> Any:
    """A flag's value checked and converted to SI by its schema field (message names the flag)."""
    if value is None:
        return None
    return f.parse(value, name=flag_name(f))


def floats(flag: str, text: str, n: int | None = None) -> list[float]:
    """Comma-separated finite numbers."""
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        raise InputError(f"{flag} = {text!r} must be comma-separated numbers") from None
    if n is not None and len(vals) != n:
        raise InputError(f"{flag} = {text!r} must have {n} numbers")
    for v in vals:
        if not math.isfinite(v):
            raise InputError(f"{flag} = {text!r} has a non-finite number")
    return vals


def value_range(flag: str, text: str, *, min_count: int = 1) -> list[float]:
    """The one range syntax of every command: ``START:STOP:NUM`` (NUM values) or a list ``A,B,...``.

    ``START,STOP,NUM`` (the older syntax of ``map``) is refused with the new one named.
    """
    text = text.strip()
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise InputError(f"{flag} = {text!r}: a range is START:STOP:NUM")
        try:
            start, stop, num = (float(p) for p in parts)
        except ValueError:
            raise InputError(f"{flag} = {text!r}: START:STOP:NUM must be numbers") from None
        if not all(math.isfinite(v) for v in (start, stop, num)):
            raise InputError(f"{flag} = {text!r} has a non-finite number")
        if not num.is_integer() or num < 1:
            raise InputError(f"{flag} = {text!r}: NUM must be a whole number >= 1")
        if num > schema.studies.SWEEP_VALUES_LIMIT:
            raise InputError(
                f"{flag} = {text!r}: {num:.0f} values; the limit is {schema.studies.SWEEP_VALUES_LIMIT:,}"
            )
        vals = schema.studies.range_values(f"{flag} = {text!r}", start, stop, int(num))
    else:
        if not text:
            raise InputError(f"{flag} is empty; give a list A,B,... or a range START:STOP:NUM")
        vals = floats(flag, text)
    if len(vals) < min_count:
        raise InputError(f"{flag} = {text!r} needs at least {min_count} values")
    return vals


def load(spec: str) -> Case:
    """The case of a preset name or a TOML file, with its design warnings issued."""
    from ..io import load_case

    case = load_case(spec)
    warn_design(case)
    if case.variants:
        warn(
            f"{spec} has {len(case.variants)} [[variant]] tables; this command analyses the base design "
            "(gearmesh compare analyses every variant)"
        )
    return case


def warn_design(case: Case) -> None:
    """The design warnings of a case's pair (presets are built once, silently)."""
    for message in case.pair.design_warnings():
        warn(message)


class Progress:
    """Progress of a long command on standard error, the one helper every command uses.

    Quiet for the first ``delay`` seconds (short runs print nothing); then on a terminal one
    line rewritten in place, elsewhere (logs, CI) a line at every 10 %, each with the elapsed
    time and an estimate of what remains. Call it as ``report(done, total)`` (the callback the
    library's studies take) or :meth:`step` for named steps; :meth:`close` ends the line.
    """

    def __init__(
        self,
        what: str = "designs",
        stream: Any = None,
        delay: float = 2.0,
        clock: Any = None,
    ) -> None:
        import time

        self.what = what
        self.stream = stream if stream is not None else sys.stderr
        self.delay = delay
        self.clock = clock or time.monotonic
        self.start = self.clock()
        self.last = -1
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.open_line = False

    def _emit(self, text: str) -> None:
        if self.tty:
            self.stream.write(f"\r{PROG}: {text}\033[K")
            self.open_line = True
        else:
            self.stream.write(f"{PROG}: {text}\n")
        self.stream.flush()

    def __call__(self, done: int, total: int) -> None:
        elapsed = self.clock() - self.start
        if total <= 0 or elapsed < self.delay:
            return
        pct = int(100 * done / total)
        if not self.tty:
            pct = pct // 10 * 10
        if pct == self.last:
            return
        self.last = pct
        eta = elapsed * (total - done) / done if done else math.inf
        rest = f", about {eta:.0f} s left" if math.isfinite(eta) and done < total else ""
        self._emit(f"{pct} % of {total:,} {self.what} ({elapsed:.0f} s{rest})")
        if done >= total:
            self.close()

    def step(self, label: str, i: int, n: int) -> None:
        """Step ``i`` of ``n`` named ``label`` begins (always shown: steps are long)."""
        elapsed = self.clock() - self.start
        self._emit(f"{self.what} {i}/{n}: {label} ({elapsed:.0f} s)")

    def close(self) -> None:
        """End an open terminal line."""
        if self.open_line:
            self.stream.write("\n")
            self.stream.flush()
            self.open_line = False


def progress(quiet: bool, what: str = "designs", **kw: Any) -> Progress | None:
    """A :class:`Progress` reporting to standard error, or None with ``--quiet``."""
    return None if quiet else Progress(what, **kw)


def add_memory_budget(p: argparse.ArgumentParser) -> None:
    """The ``--memory-budget-GiB`` flag of the commands whose memory is estimated before any work."""
    add_field_flag(
        p,
        schema.limits.MEMORY_BUDGET,
        dest="memory_budget",
        metavar="GIB",
        default_text="2 GiB or half the physical memory, whichever is smaller",
    )


def memory_budget(args: argparse.Namespace) -> int:
    """The memory budget [bytes] of a command: ``--memory-budget-GiB`` or the default."""
    from ..mesh.memory import memory_budget as budget

    return budget(field_value(schema.limits.MEMORY_BUDGET, args.memory_budget))


def add_quiet(p: argparse.ArgumentParser) -> None:
    """The ``--quiet`` flag of every command that reports progress."""
    p.add_argument("--quiet", action="store_true", help="no progress messages on standard error")


class Outputs:
    """Everything a command writes: files appear together at the end, or none of them.

    Text without a path goes to standard output at once. Files (text and figures) are first
    written to temporary names beside their targets; only when all are complete are they renamed
    into place, and the command says what it wrote. Paths are checked when they are added,
    before any work (:meth:`check`). A stream (:meth:`stream`) and a figure made later
    (:meth:`figure_later`) do their work when the outputs are committed, in the order added, so
    that a large output is written a piece at a time straight into its temporary file.
    """

    def __init__(self) -> None:
        self.items: list[tuple[str | None, Any]] = []

    @staticmethod
    def check(*paths: str | None, figures: Sequence[str | None] = ()) -> None:
        """Refuse unwritable paths, the same path twice and unknown figure formats, before any work."""
        from ..io.files import check_output_path

        seen: dict[str, str] = {}
        import os

        for p in (*paths, *figures):
            if p is None:
                continue
            target = str(check_output_path(p))
            key = os.path.realpath(target)
            if key in seen:
                raise InputError(
                    f"output path {p!r} is given twice (also as {seen[key]!r}); one file per output"
                )
            seen[key] = p
        for f in figures:
            if f is not None:
                _figure_format(f)

    def text(self, path: str | None, text: str) -> None:
        if path:
            self.items.append((path, text))
        else:
            sys.stdout.write(text)

    def stream(self, path: str | None, writer: Callable[[IO[str]], object]) -> None:
        """Text that ``writer(file)`` writes a piece at a time when the outputs are committed: into
        the temporary file of ``path`` (renamed into place with the others, removed if anything
        fails or is interrupted), or to standard output without a path."""
        self.items.append((path or None, _Stream(writer)))

    def figure(self, path: str | None, fig: Any) -> None:
        fig = getattr(fig, "figure", fig)  # a gearmesh.plot.Plot or a matplotlib figure
        if path:
            self.items.append((path, fig))
        else:
            _close(fig)

    def figure_later(self, path: str | None, make: Callable[[], Any]) -> None:
        """A figure that ``make()`` draws when the outputs are committed (after the streams added
        before it have run); nothing is drawn without a path."""
        if path:
            self.items.append((path, _Later(make)))

    def commit(self) -> None:
        import contextlib

        from ..io.files import atomic_path, fill_stream, fill_text, shown

        figures: list[Any] = []
        try:
            with contextlib.ExitStack() as stack:
                for path, obj in self.items:
                    if path is None:  # a stream to standard output: what it wrote stays written
                        try:
                            obj.writer(sys.stdout)
                            sys.stdout.flush()
                        except KeyboardInterrupt:
                            raise StdoutIncomplete from None
                        except InputError as exc:
                            raise InputError(f"{exc}; standard output is incomplete") from None
                        continue
                    tmp = stack.enter_context(atomic_path(path))
                    try:
                        if isinstance(obj, str):
                            fill_text(tmp, obj)
                        elif isinstance(obj, _Stream):
                            fill_stream(tmp, obj.writer)
                        else:
                            if isinstance(obj, _Later):
                                made = obj.make()
                                obj = getattr(made, "figure", made)
                                figures.append(obj)
                            obj.savefig(tmp, format=_figure_format(path), dpi=150, bbox_inches="tight")
                    except OSError as exc:
                        raise InputError(f"cannot write {shown(path)}: {exc.strerror or exc}") from None
        finally:
            for _, obj in self.items:
                if not isinstance(obj, (str, _Stream, _Later)):
                    figures.append(obj)
            for fig in figures:
                _close(fig)
        for path, _ in self.items:
            if path is not None:
                print(f"{PROG}: wrote {shown(path, quote=False)}", file=sys.stderr)


class StdoutIncomplete(KeyboardInterrupt):
    """Ctrl-C while a stream was being written to standard output: part of it is written there."""


class _Stream:
    """An output written by ``writer(file)`` at commit."""

    def __init__(self, writer: Callable[[IO[str]], object]) -> None:
        self.writer = writer


class _Later:
    """A figure drawn by ``make()`` at commit."""

    def __init__(self, make: Callable[[], Any]) -> None:
        self.make = make


def _figure_format(path: str) -> str:
    from ..io.files import figure_format

    return figure_format(path)


def _close(fig: Any) -> None:
    import matplotlib.pyplot as plt

    plt.close(fig)


def torque(case: Case, value: float | None) -> float:
    """``--torque-Nm`` if given (checked by its field), else the case's torque [N m]."""
    return case.torque if value is None else field_value(schema.pair.TORQUE, value)


def positions(value: int | None, case: Case | None = None, default: int = 200) -> int:
    """Positions per mesh period of a study: ``--positions`` if given (checked by its field), else the
    file's ``[analysis] positions``, else ``default``."""
    if value is not None:
        return int(field_value(schema.pair.POSITIONS, value))
    return default if case is None else case.analysis.positions_or(default)
