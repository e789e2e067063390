"""Parsing and running a command, with the one-line error policy of the command line."""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings
from collections.abc import Sequence
from typing import Any, NoReturn

from ..errors import InputError, printable, shown
from . import COMMANDS
from .common import PROG

__all__ = ["build_parser", "run"]


class UsageError(Exception):
    """A command-line usage error (reported in one line, exit 2)."""


class Parser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line instead of exiting."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{message} (see '{self.prog} --help')")


def _version() -> str:
    from .. import __version__

    return __version__


def build_parser() -> Parser:
    """The parser of every command (each command module adds its own)."""
    modules = {name: importlib.import_module(f".{mod}", __package__) for name, mod in COMMANDS.items()}
    parser = Parser(
        prog=PROG,
        description="Mesh stiffness, load sharing and loaded static transmission error of gear pairs "
        "(Chen & Shao 2013 and beyond).",
        epilog="Examples:\n  " + "\n  ".join(m.EXAMPLE for m in modules.values()),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"gearmesh {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for name, module in modules.items():
        p = sub.add_parser(
            name,
            help=module.HELP,
            description=module.HELP,
            epilog=f"Example:\n  {module.EXAMPLE}",
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


class _InterruptWatch:
    """Notes a Ctrl-C (SIGINT) while the command runs and raises KeyboardInterrupt as Python does.

    An interrupt that lands inside an import or a C extension can surface as another exception
    (an ImportError of NumPy, a RuntimeError of ``__set_name__``); with the note the command still
    reports the interrupt, not an internal error. Installed only over Python's default handler and
    in the main thread; an ignored SIGINT stays ignored.
    """

    def __init__(self) -> None:
        self.seen = False
        self._old: Any = None

    def __enter__(self) -> _InterruptWatch:
        import signal

        try:
            if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
                self._old = signal.signal(signal.SIGINT, self._handle)
        except ValueError:  # not the main thread
            self._old = None
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        self.seen = True
        raise KeyboardInterrupt

    def __exit__(self, *exc: object) -> None:
        if self._old is not None:
            import signal

            signal.signal(signal.SIGINT, self._old)


def _interrupted(exc: BaseException | None = None) -> int:
    # cli.common.StdoutIncomplete, by name: an interrupt may come before that module is imported
    if type(exc).__name__ == "StdoutIncomplete":  # files are all or nothing; a stream to stdout is not
        print(f"{PROG}: interrupted; standard output is incomplete, no output file was left", file=sys.stderr)
    else:
        print(f"{PROG}: interrupted; no partial output was left", file=sys.stderr)
    return 130


def run(argv: Sequence[str]) -> int:
    """Parse ``argv``, run the command; every failure is one line on stderr."""
    with warnings.catch_warnings(record=True) as caught, _InterruptWatch() as watch:
        warnings.simplefilter("always")
        code = 2
        failed = False
        try:
            parser = build_parser()
            try:
                args = parser.parse_args(list(argv))
            except SystemExit as exc:  # --help and --version print and exit; return their code instead
                return int(exc.code or 0) if not isinstance(exc.code, str) else 2
            except UsageError as exc:
                failed = True
                print(f"{PROG}: error: {printable(exc)}", file=sys.stderr)
                return 2
            if args.command is None:
                parser.print_help()
                return 2
            code = int(args._run(args))
        except KeyboardInterrupt as exc:
            failed = True
            return _interrupted(exc)
        except Exception as exc:
            failed = True
            if watch.seen:  # an interrupt that surfaced as another exception
                return _interrupted()
            return _report(exc, caught)
        finally:
            if not failed:  # on bad input the error line is the only line
                _print_warnings(caught)
    return code


def _report(exc: Exception, caught: Any) -> int:
    """One line for a failure; the exit status (2 bad input or resources, 70 a bug)."""
    if isinstance(exc, InputError):
        hints = _unit_hints(caught)
        note = f" (a unit slip? {hints[0]})" if hints else ""
        print(f"{PROG}: error: {printable(exc)}{note}", file=sys.stderr)
        return 2
    if isinstance(exc, OSError):
        where = f"{shown(exc.filename, quote=False)}: " if exc.filename else ""
        print(f"{PROG}: error: {where}{printable(exc.strerror or exc)}", file=sys.stderr)
        return 2
    if isinstance(exc, MemoryError):
        print(f"{PROG}: error: out of memory; ask for fewer positions or designs", file=sys.stderr)
        return 2
    if isinstance(exc, RecursionError):
        print(f"{PROG}: error: an input is nested too deeply", file=sys.stderr)
        return 2
    print(  # a bug: one line, not a traceback
        f"{PROG}: internal error: {type(exc).__name__}: {printable(exc)} (please report it with the command line)",
        file=sys.stderr,
    )
    return 70


def _unit_hints(caught: Any) -> list[str]:
    """Messages of the unit-plausibility warnings issued before an error (they name its likely cause)."""
    module = sys.modules.get("gearmesh.geometry.plausibility")  # not imported: no such warning was issued
    if module is None:
        return []
    return [str(w.message) for w in caught if issubclass(w.category, module.UnitWarning)]


def _print_warnings(caught: Any) -> None:
    seen = set()
    for w in caught:
        msg = str(w.message)
        if msg not in seen:
            seen.add(msg)
            print(f"{PROG}: warning: {printable(msg)}", file=sys.stderr)
