"""Atomic output: a file gearmesh writes appears complete or not at all.

``gearmesh.io.files.atomic_path`` writes to a temporary ``.NAME.XXXX.part`` beside the target and
renames it onto the target only when the write (and its fsync) succeeded; on any exception,
KeyboardInterrupt included, the temporary file is removed. What this can and cannot promise:

* SIGKILL cannot be caught (and SIGTERM is not handled): a process killed while writing leaves
  its ``.NAME.*.part`` file behind, but the target is never half-written: it is absent, or keeps
  its old content.
* SIGINT becomes KeyboardInterrupt: the temporary file is removed, the target is absent or
  unchanged (or complete, if the rename had already happened), and the command exits 130 with
  "gearmesh: interrupted; no partial output was left".
* Every file written is announced on stderr as "gearmesh: wrote PATH", after it is complete.

The subprocess tests run ``python -m gearmesh.cli mesh ... --positions 300000 --format csv``
(about 4 s, 37 MB of CSV): the result is computed first and the text built in memory, then
written, so the temporary file exists only in the last fraction of a second; the tests poll
for it every millisecond and kill the process as soon as it appears.
"""

from __future__ import annotations

import glob
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

import gearmesh.io.files as files
from conftest import default_sigint
from gearmesh.cli import main

M1 = "chen-shao-2013-model-1"
LONG_POSITIONS = "300000"
OLD = "old content, must survive\n"


def parts(directory: Path, name: str) -> list[Path]:
    return sorted(directory.glob(f".{name}.*.part"))


def start_long_write(out: Path, positions: str = LONG_POSITIONS) -> subprocess.Popen:
    cmd = [
        sys.executable,
        "-m",
        "gearmesh.cli",
        "mesh",
        M1,
        "--positions",
        positions,
        "--format",
        "csv",
        "--output",
        str(out),
    ]
    return subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=default_sigint
    )


def wait_for_part(p: subprocess.Popen, out: Path, timeout: float = 120.0) -> Path | None:
    """Poll until the temporary file appears (the write phase); None if the run ended first."""
    t0 = time.monotonic()
    pattern = str(out.parent / f".{out.name}.*.part")
    while p.poll() is None:
        found = glob.glob(pattern)
        if found:
            return Path(found[0])
        if time.monotonic() - t0 > timeout:
            p.kill()
            pytest.fail(f"no write phase within {timeout} s")
        time.sleep(0.001)
    return None


def kill_in_write_phase(out: Path, sig: int, old: str | None) -> tuple[int, str, Path]:
    """Start a long write to ``out`` (holding ``old`` or absent) and send ``sig`` in its write phase."""
    for positions in (LONG_POSITIONS, "1000000"):  # a longer write if the first was too quick to catch
        if old is None:
            out.unlink(missing_ok=True)
        else:
            out.write_text(old, encoding="utf-8")
        for stale in parts(out.parent, out.name):
            stale.unlink()
        p = start_long_write(out, positions)
        part = wait_for_part(p, out)
        if part is not None:
            os.kill(p.pid, sig)
            _, err = p.communicate(timeout=120)
            return p.returncode, err, part
        p.communicate()
    pytest.fail("the write phase was never caught")


def assert_complete_csv(out: Path) -> None:
    text = out.read_text(encoding="utf-8")
    lines = text.split("\n")
    assert text.endswith("\n") and lines[0].startswith("pinion_angle_deg,")
    assert len({line.count(",") for line in lines[:-1]}) == 1


def assert_target_intact(out: Path, old: str | None) -> None:
    if old is None:
        assert not out.exists(), "a partial target file was left"
    else:
        assert out.read_text(encoding="utf-8") == old


# --- SIGKILL and SIGINT of a real run ------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize(
    ("sig", "old"),
    [(signal.SIGKILL, None), (signal.SIGKILL, OLD), (signal.SIGTERM, OLD)],
    ids=["sigkill-absent", "sigkill-pre-existing", "sigterm-pre-existing"],
)
def test_kill_during_write_leaves_no_partial_target(tmp_path, sig, old):
    out = tmp_path / "mesh.csv"
    code, err, part = kill_in_write_phase(out, sig, old)
    assert code == -sig
    assert_target_intact(out, old)
    # SIGKILL (and SIGTERM, which gearmesh does not handle) cannot clean up: the temporary file may
    # stay behind, never under the target's name
    left = parts(tmp_path, out.name)
    assert left in ([], [part])
    assert "gearmesh: wrote" not in err


@pytest.mark.slow
@pytest.mark.parametrize("delay", [0.3, 1.5])
def test_sigkill_during_compute_leaves_nothing(tmp_path, delay):
    out = tmp_path / "mesh.csv"
    out.write_text(OLD, encoding="utf-8")
    p = start_long_write(out)
    time.sleep(delay)
    assert p.poll() is None, "the run ended before the kill"
    assert not parts(tmp_path, out.name)  # nothing is opened before the result exists
    p.kill()
    p.communicate(timeout=60)
    assert_target_intact(out, OLD)
    assert not parts(tmp_path, out.name)


@pytest.mark.slow
@pytest.mark.parametrize("old", [None, OLD], ids=["absent", "pre-existing"])
def test_sigint_during_write_cleans_up(tmp_path, old):
    out = tmp_path / "mesh.csv"
    code, err, _ = kill_in_write_phase(out, signal.SIGINT, old)
    assert code == 130, err
    assert "gearmesh: interrupted; no partial output was left" in err
    assert "Traceback" not in err
    assert not parts(tmp_path, out.name)
    if out.exists() and out.read_text(encoding="utf-8") != old:  # renamed just before the signal
        assert_complete_csv(out)
    else:
        assert_target_intact(out, old)


def test_complete_run_announces_and_leaves_no_temporary(tmp_path):
    out = tmp_path / "mesh.csv"
    out.write_text(OLD, encoding="utf-8")
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "gearmesh.cli",
            "mesh",
            M1,
            "--positions",
            "50",
            "--format",
            "csv",
            "--output",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    assert p.stdout == ""
    assert p.stderr.splitlines() == [f"gearmesh: wrote {out}"]
    lines = out.read_text(encoding="utf-8").splitlines()
    assert len(lines) == 51 and lines[0].startswith("pinion_angle_deg,")
    assert not parts(tmp_path, out.name)


# --- KeyboardInterrupt inside the writer (in-process) ---------------------------------------------


class _HalfWriter:
    """A real file whose write() writes half of the data, then raises ``exc``."""

    def __init__(self, fh, exc: BaseException) -> None:
        self._fh, self._exc = fh, exc

    def write(self, data):
        self._fh.write(data[: len(data) // 2])
        self._fh.flush()
        raise self._exc

    def __getattr__(self, name):
        return getattr(self._fh, name)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._fh.close()
        return False


def _interrupting_open(exc: BaseException):
    real_open = open

    def fake_open(path, mode="r", *args, **kwargs):
        fh = real_open(path, mode, *args, **kwargs)
        return _HalfWriter(fh, exc) if "w" in mode else fh

    return fake_open


@pytest.mark.parametrize("old", [None, OLD], ids=["absent", "pre-existing"])
def test_keyboard_interrupt_in_write_text_keeps_old_file(tmp_path, monkeypatch, old):
    target = tmp_path / "out.txt"
    if old is not None:
        target.write_text(old, encoding="utf-8")
    monkeypatch.setattr(files, "open", _interrupting_open(KeyboardInterrupt()), raising=False)
    with pytest.raises(KeyboardInterrupt):
        files.write_text(target, "new content " * 1000)
    assert_target_intact(target, old)
    assert not parts(tmp_path, target.name)
    monkeypatch.undo()
    files.write_text(target, "new content\n")  # the writer works again afterwards
    assert target.read_text(encoding="utf-8") == "new content\n"


def test_keyboard_interrupt_in_write_bytes_keeps_old_file(tmp_path, monkeypatch):
    target = tmp_path / "out.bin"
    target.write_bytes(b"old")
    monkeypatch.setattr(files, "open", _interrupting_open(KeyboardInterrupt()), raising=False)
    with pytest.raises(KeyboardInterrupt):
        files.write_bytes(target, b"x" * 10_000)
    assert target.read_bytes() == b"old"
    assert not parts(tmp_path, target.name)


def test_keyboard_interrupt_at_fsync_keeps_old_file(tmp_path, monkeypatch):
    """Everything written, interrupted before the rename: still the old content."""
    target = tmp_path / "out.txt"
    target.write_text(OLD, encoding="utf-8")

    def fsync(fd):
        raise KeyboardInterrupt

    monkeypatch.setattr(files.os, "fsync", fsync)
    with pytest.raises(KeyboardInterrupt):
        files.write_text(target, "new\n")
    assert target.read_text(encoding="utf-8") == OLD
    assert not parts(tmp_path, target.name)


def test_disk_full_keeps_old_file(tmp_path, monkeypatch):
    target = tmp_path / "out.txt"
    target.write_text(OLD, encoding="utf-8")
    monkeypatch.setattr(
        files, "open", _interrupting_open(OSError(28, "No space left on device")), raising=False
    )
    with pytest.raises(OSError):
        files.write_text(target, "new " * 100)
    assert target.read_text(encoding="utf-8") == OLD
    assert not parts(tmp_path, target.name)


@pytest.mark.parametrize("fmt", ["csv", "json", "table"])
def test_cli_interrupted_mid_write_exits_130_and_keeps_old_file(tmp_path, monkeypatch, capsys, fmt):
    out = tmp_path / f"mesh.{fmt}"
    out.write_text(OLD, encoding="utf-8")
    monkeypatch.setattr(files, "open", _interrupting_open(KeyboardInterrupt()), raising=False)
    code = main(["mesh", M1, "--positions", "40", "--format", fmt, "--output", str(out)])
    captured = capsys.readouterr()
    assert code == 130
    assert captured.err.splitlines() == ["gearmesh: interrupted; no partial output was left"]
    assert captured.out == ""
    assert out.read_text(encoding="utf-8") == OLD
    assert not parts(tmp_path, out.name)


def test_cli_disk_full_mid_write_is_one_error_line(tmp_path, monkeypatch, capsys):
    out = tmp_path / "mesh.json"
    monkeypatch.setattr(
        files, "open", _interrupting_open(OSError(28, "No space left on device")), raising=False
    )
    code = main(["mesh", M1, "--positions", "40", "--format", "json", "--output", str(out)])
    err = capsys.readouterr().err.splitlines()
    assert code == 2
    assert len(err) == 1 and err[0].startswith("gearmesh: error: ") and "No space left" in err[0]
    assert not out.exists()
    assert not parts(tmp_path, out.name)


# --- "gearmesh: wrote PATH" ---------------------------------------------------------------------


@pytest.mark.parametrize("fmt", ["csv", "json", "table"])
def test_cli_says_what_it_wrote(tmp_path, capsys, fmt):
    out = tmp_path / f"mesh.{fmt}"
    assert main(["mesh", M1, "--positions", "40", "--format", fmt, "--output", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.splitlines() == [f"gearmesh: wrote {out}"]
    assert out.stat().st_size > 0
    # to standard output: nothing is announced
    assert main(["mesh", M1, "--positions", "40", "--format", fmt]) == 0
    captured = capsys.readouterr()
    assert captured.out.strip() and "wrote" not in captured.err


def test_cli_says_what_it_wrote_with_plot(tmp_path, capsys):
    out, fig = tmp_path / "mesh.json", tmp_path / "mesh.png"
    assert (
        main(["mesh", M1, "--positions", "40", "--format", "json", "--output", str(out), "--plot", str(fig)])
        == 0
    )
    err = capsys.readouterr().err.splitlines()
    assert err == [f"gearmesh: wrote {out}", f"gearmesh: wrote {fig}"]
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not parts(tmp_path, out.name) and not parts(tmp_path, fig.name)


def test_cli_failure_writes_nothing_and_announces_nothing(tmp_path, capsys):
    out = tmp_path / "mesh.json"
    code = main(
        [
            "mesh",
            M1,
            "--positions",
            "40",
            "--format",
            "json",
            "--output",
            str(out),
            "--plot",
            str(tmp_path / "f.bmp"),
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "wrote" not in err
    assert not out.exists()


# --- regressions: bugs found here (fixed in 1adbb0f) ----------------------------------------------


@pytest.mark.skipif(os.name != "posix", reason="POSIX file modes")
def test_regression_output_file_mode_follows_umask(tmp_path):
    """Was: atomic_path created the temporary with tempfile.mkstemp (mode 0600) and renamed it, so
    every output file was -rw------- whatever the umask, and replacing an existing 0644 file made
    it 0600."""
    old_umask = os.umask(0o022)
    try:
        fresh = tmp_path / "fresh.txt"
        files.write_text(fresh, "x")
        existing = tmp_path / "existing.txt"
        existing.write_text("old")
        existing.chmod(0o640)
        files.write_text(existing, "new")
        out = tmp_path / "mesh.json"
        assert main(["mesh", M1, "--positions", "10", "--format", "json", "--output", str(out)]) == 0
    finally:
        os.umask(old_umask)
    assert stat.S_IMODE(fresh.stat().st_mode) == 0o644
    assert stat.S_IMODE(existing.stat().st_mode) == 0o640  # the replaced file's mode is kept
    assert stat.S_IMODE(out.stat().st_mode) == 0o644


def test_regression_plot_failure_after_output(tmp_path, monkeypatch, capsys):
    """Was: mesh wrote --output before the figure; when the figure then failed (a simulated ENOSPC
    in savefig) the command exited 2 but left the complete --output file behind, unannounced."""
    import matplotlib.figure

    def savefig(self, *args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    out, fig = tmp_path / "mesh.json", tmp_path / "mesh.png"
    out.write_text(OLD, encoding="utf-8")
    code = main(
        ["mesh", M1, "--positions", "40", "--format", "json", "--output", str(out), "--plot", str(fig)]
    )
    err = capsys.readouterr().err
    assert code == 2
    assert not fig.exists() and not parts(tmp_path, fig.name) and not parts(tmp_path, out.name)
    # either nothing is left (here: the old content), or what is left is announced
    assert out.read_text(encoding="utf-8") == OLD or f"gearmesh: wrote {out}" in err
    assert "wrote" not in err


def test_regression_disk_full_message_names_the_file(tmp_path, monkeypatch, capsys):
    """Was: an OSError without a file name (what write() raises on a full disk) was printed as
    'gearmesh: error: : No space left on device', without the output path."""
    out = tmp_path / "mesh.json"
    monkeypatch.setattr(
        files, "open", _interrupting_open(OSError(28, "No space left on device")), raising=False
    )
    assert main(["mesh", M1, "--positions", "40", "--format", "json", "--output", str(out)]) == 2
    line = capsys.readouterr().err.strip()
    assert str(out) in line and ": : " not in line
    assert not out.exists() and not parts(tmp_path, out.name)


@pytest.mark.slow
def test_regression_sigint_test_works_when_sigint_is_ignored(tmp_path):
    """Was: run in the background, the children inherited an ignored SIGINT, and the SIGINT tests failed."""
    old_handler = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        out = tmp_path / "mesh.csv"
        code, err, _ = kill_in_write_phase(out, signal.SIGINT, None)
    finally:
        signal.signal(signal.SIGINT, old_handler)
    assert code == 130, err
    assert not parts(tmp_path, out.name)


@pytest.mark.parametrize("where", ["close", "chmod", "umask"])
def test_regression_interrupt_right_after_mkstemp_leaves_no_part(tmp_path, monkeypatch, where):
    """Was: an interrupt between mkstemp and the try block left the .part file behind."""
    target = tmp_path / "out.csv"
    real = getattr(files.os, where)

    def interrupted(*a, **kw):
        if where == "umask":
            raise KeyboardInterrupt
        real(*a, **kw)
        raise KeyboardInterrupt

    monkeypatch.setattr(files.os, where, interrupted)
    with pytest.raises(KeyboardInterrupt):
        files.write_text(target, "data\n")
    monkeypatch.setattr(files.os, where, real)
    assert not target.exists()
    assert not parts(tmp_path, target.name)


def test_special_files_are_written_in_place_and_symlinks_followed(tmp_path):
    """A FIFO or device is written directly (never replaced by a file); a symlink keeps pointing at its target."""
    real = tmp_path / "real.csv"
    real.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    files.write_text(link, "new\n")
    assert link.is_symlink() and real.read_text() == "new\n"
    files.write_text("/dev/null", "discarded\n")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
