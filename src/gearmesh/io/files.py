"""Atomic file output: every file gearmesh writes appears complete or not at all.

A regular file is written to a temporary ``.NAME.XXXXXXXX.part`` beside its target and renamed
onto the target only after the write and its ``fsync`` succeeded; on any exception,
KeyboardInterrupt included, the temporary file is removed and the target keeps its old content
(or stays absent). A symbolic link is followed: the file it points to is replaced, the link
kept. A special file that exists (a FIFO, a character device such as ``/dev/null``) is written
directly and never replaced. SIGKILL cannot be caught: a killed process may leave its ``.part``
file, never a half-written target.
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import os
import signal
import stat
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO

from ..errors import InputError, shown

__all__ = [
    "FIGURE_FORMATS",
    "atomic_path",
    "check_output_path",
    "figure_format",
    "fill_stream",
    "fill_text",
    "shown",
    "write_bytes",
    "write_text",
]

FIGURE_FORMATS = ("png", "svg", "pdf")

NAME_MAX = 255  # bytes of a file name on the usual file systems


def figure_format(path: str | os.PathLike[str], fmt: str | None = None) -> str:
    """The figure format from ``fmt`` or the file suffix; one of png, svg, pdf (no suffix: png)."""
    f = (fmt or Path(path).suffix.lstrip(".") or "png").lower()
    if f not in FIGURE_FORMATS:
        raise InputError(
            f"figure format {f!r} (from {shown(path)}) is not one of {', '.join(FIGURE_FORMATS)}"
        )
    return f


def _temp_prefix(name: str) -> str:
    """``.NAME.`` if the temporary name fits in NAME_MAX bytes, else a shortened, hashed form."""
    prefix = f".{name}."
    if len(os.fsencode(prefix)) + 8 + len(".part") <= NAME_MAX:
        return prefix
    digest = hashlib.sha1(os.fsencode(name)).hexdigest()[:12]
    return f".gearmesh-{digest}."


def check_output_path(path: str | os.PathLike[str]) -> Path:
    """Raise :class:`InputError` unless ``path`` can be written: its directory exists, it is not a
    directory, a name ending in ``/`` names an existing directory's file, and the name fits.

    Returns the path to write to (a symbolic link resolved to its target).
    """
    text = os.fspath(path)
    if isinstance(text, bytes):  # pragma: no cover - the CLI passes str
        text = os.fsdecode(text)
    if "\x00" in text:
        raise InputError(f"output path {shown(text)} contains a NUL character")
    if not text:
        raise InputError("output path is empty")
    if text.endswith(os.sep):
        raise InputError(f"output path {shown(text)} ends in {os.sep!r}: give a file name, not a directory")
    target = Path(text)
    if len(os.fsencode(target.name)) > NAME_MAX:
        raise InputError(f"output path {shown(text)}: the file name is longer than {NAME_MAX} bytes")
    if os.path.islink(target):
        target = Path(os.path.realpath(target))
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"output path {shown(text)}: directory {shown(parent)} does not exist")
    if target.is_dir():
        raise InputError(f"output path {shown(text)} is a directory")
    if len(os.fsencode(target.name)) > NAME_MAX:
        raise InputError(f"output path {shown(text)}: the file name is longer than {NAME_MAX} bytes")
    return target


def _special(target: Path) -> bool:
    try:
        mode = os.stat(target).st_mode
    except OSError:
        return False
    return not stat.S_ISREG(mode) and not stat.S_ISDIR(mode)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a path to write ``path``'s new content to; it becomes ``path`` only on success.

    On any exception (including KeyboardInterrupt) the temporary file is removed and ``path``
    keeps its old content, or stays absent. An existing FIFO or device is yielded itself.
    """
    target = check_output_path(path)
    if _special(target):
        yield target  # written directly, never replaced
        return
    parent = target.parent if str(target.parent) else Path(".")
    tmp_path: Path | None = None
    try:
        with _sigint_deferred():  # a Ctrl-C between creating the file and naming it would leak it
            fd, tmp = tempfile.mkstemp(prefix=_temp_prefix(target.name), suffix=".part", dir=parent)
            tmp_path = Path(tmp)
        os.close(fd)
        # mkstemp makes the file 0600; give it the mode a plain open() would (or the replaced file's)
        try:
            mode = target.stat().st_mode & 0o7777
        except OSError:
            mask = os.umask(0)
            os.umask(mask)
            mode = 0o666 & ~mask
        os.chmod(tmp_path, mode)
        yield tmp_path
        os.replace(tmp_path, target)
        tmp_path = None
    except OSError as exc:
        # name the target, never the temporary file
        raise OSError(exc.errno, exc.strerror or str(exc), os.fsdecode(os.fspath(path))) from None
    finally:
        if tmp_path is not None:
            with contextlib.suppress(FileNotFoundError):
                tmp_path.unlink()


@contextlib.contextmanager
def _sigint_deferred() -> Iterator[None]:
    """SIGINT held back in the block (delivered right after it), where the platform allows it."""
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _fsync(fd: int) -> None:
    """fsync, except where the file cannot be synced (a FIFO or a device: EINVAL)."""
    try:
        os.fsync(fd)
    except OSError as exc:
        if exc.errno not in (errno.EINVAL, errno.ENOTSUP, errno.EROFS):
            raise


def fill_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8) into ``path`` and flush it to disk (used on the temporary of
    :func:`atomic_path`)."""
    with open(path, "w", encoding="utf-8", newline="") as fh:
        fh.write(text)
        fh.flush()
        _fsync(fh.fileno())


def fill_stream(path: str | os.PathLike[str], writer: Callable[[IO[str]], object]) -> None:
    """Let ``writer(file)`` write text (UTF-8) into ``path`` a piece at a time, then flush it to disk
    (used on the temporary of :func:`atomic_path`; the whole text is never held)."""
    with open(path, "w", encoding="utf-8", newline="") as fh:
        writer(fh)
        fh.flush()
        _fsync(fh.fileno())


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically and return the path."""
    with atomic_path(path) as tmp:
        fill_text(tmp, text)
    return Path(path)


def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically and return the path."""
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        _fsync(fh.fileno())
    return Path(path)
