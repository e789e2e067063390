"""Shared test set-up: figures off-screen, warnings as errors (pyproject), helpers used by several files."""

from __future__ import annotations

import os
import signal
import warnings

os.environ.setdefault("MPLBACKEND", "Agg")

import pytest

M1 = "chen-shao-2013-model-1"
M2 = "chen-shao-2013-model-2"


def quiet_preset(name: str):
    """A preset's pair without its design warnings (Model II's thin tip is expected)."""
    from gearmesh import preset

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return preset(name).pair


@pytest.fixture(autouse=True)
def _close_figures():
    """Every figure a test opened is closed after it."""
    yield
    import sys

    if "matplotlib.pyplot" in sys.modules:
        import matplotlib.pyplot as plt

        plt.close("all")


def run_cli(argv, capsys):
    """``gearmesh.cli.main(argv)`` with its exit code, stdout and stderr."""
    from gearmesh.cli import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


BENCHMARKS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "benchmarks")


def pytest_collection_modifyitems(config, items):
    """The benchmarks are also ``slow``: the fast tier (``pytest -m "not slow"``, whose ``-m``
    replaces the ``-m 'not benchmark'`` of the configured options) leaves them out, as the full
    run does."""
    for item in items:
        if os.path.abspath(str(item.fspath)).startswith(BENCHMARKS + os.sep):
            item.add_marker(pytest.mark.slow)


def default_sigint() -> None:
    """``preexec_fn`` of a child that must see Ctrl-C: SIGINT back to its default, so that Python
    turns it into KeyboardInterrupt even when the parent ignores it (a shell's background job, such
    as a CI run under nohup, inherits an ignored SIGINT)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
