"""Bounded memory of ``gearmesh sweep`` (issue 16, class 9): designs evaluated a chunk at a time,
outputs streamed into the atomic temporary file, a cost model that refuses up front.

The streamed bytes are compared with the whole-table functions (``design_csv``,
``dumps(design_record(...), indent=None)``, ``design_text``) that produced the output before; the
chunk size is made small (7 designs) so that every output crosses many chunk boundaries.
"""

from __future__ import annotations

import glob
import importlib
import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import M1, default_sigint, quiet_preset
from gearmesh.cli import main
from gearmesh.cli.common import Outputs
from gearmesh.errors import InputError
from gearmesh.io.export import design_csv, design_record, dumps
from gearmesh.io.stream import Spill, write_design_csv, write_design_json
from gearmesh.io.text import DesignText, design_text
from gearmesh.studies import SweepSpec, memory, plan_sweep, sweep, sweep_chunks

MESH_MEMORY = importlib.import_module("gearmesh.mesh.memory")
SWEEP = importlib.import_module("gearmesh.studies.sweep")  # the module (gearmesh.studies.sweep is the function)
PAIR = quiet_preset(M1)

CASES = {
    "grid": (["--set", "cn=0:1.8:9", "--set", "ln=0.2,0.6,1.0", "--set", "torque_Nm=50,150"], {}),
    "crack": (["--set", "crack_q0_mm=0,1,2", "--set", "cn=0,0.5,0.8", "--set", "ln=0.4,0.6,0.8"], {}),
    "list": (["--mode", "list", "--set", "cn=0:1.5:23", "--set", "ln=0.2:1.2:23"], {"mode": "list"}),
}


def _values(argv: list[str]) -> dict[str, tuple[float, ...]]:
    from gearmesh.cli.common import value_range

    sets = [argv[i + 1] for i, a in enumerate(argv) if a == "--set"]
    return {s.split("=")[0]: tuple(value_range("--set", s.split("=")[1])) for s in sets}


def _whole_table(argv: list[str], mode: str = "grid", curves: bool = False):
    spec = SweepSpec(values=_values(argv), mode=mode)
    return sweep(PAIR, spec.designs(), torque=150.0, n_positions=20, curves=curves)


@pytest.fixture
def small_chunks(monkeypatch):
    monkeypatch.setattr(SWEEP, "SWEEP_CHUNK", 7)


# --- the same bytes as the whole table gave -----------------------------------------------------


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("fmt", ["csv", "json", "table"])
def test_streamed_output_is_the_whole_tables_bytes(tmp_path, monkeypatch, case, fmt):
    argv, kw = CASES[case]
    curves = fmt == "json"
    table = _whole_table(argv, kw.get("mode", "grid"), curves=curves)  # one chunk
    assert SWEEP.SWEEP_CHUNK > table.n_designs > 7 * 3
    monkeypatch.setattr(SWEEP, "SWEEP_CHUNK", 7)  # the command streams several
    expected = {
        "csv": lambda: design_csv(table),
        "json": lambda: dumps(design_record(table), indent=None),
        "table": lambda: design_text(table),
    }[fmt]()
    out = tmp_path / f"s.{fmt}"
    extra = ["--curves"] if curves else []
    assert main(["sweep", M1, *argv, "--positions", "20", "--format", fmt, "--output", str(out), "--quiet", *extra]) == 0
    assert out.read_text(encoding="utf-8") == expected
    if fmt == "json":
        assert json.loads(expected)["curves"]  # the curves are in it


def test_stdout_stream_equals_the_file(tmp_path, capsys, small_chunks):
    argv = [*CASES["grid"][0], "--positions", "20", "--format", "csv", "--quiet"]
    out = tmp_path / "s.csv"
    assert main(["sweep", M1, *argv, "--output", str(out)]) == 0
    capsys.readouterr()
    assert main(["sweep", M1, *argv]) == 0
    assert capsys.readouterr().out == out.read_text(encoding="utf-8")


@pytest.mark.parametrize("fmt", ["csv", "json", "table"])
@pytest.mark.slow
def test_chunk_boundaries_are_invisible(tmp_path, monkeypatch, fmt):
    argv = ["sweep", M1, "--set", "cn=0:1.8:13", "--set", "ln=0:1.4:11", "--positions", "20", "--format", fmt, "--quiet"]
    texts = []
    for chunk in (7, 1_000_000):
        monkeypatch.setattr(SWEEP, "SWEEP_CHUNK", chunk)
        out = tmp_path / f"{chunk}.{fmt}"
        assert main([*argv, "--output", str(out), "--plot", str(tmp_path / f"{chunk}.svg")]) == 0
        texts.append(out.read_bytes())
    assert texts[0] == texts[1]


def test_library_sweep_is_the_chunks_joined(monkeypatch):
    spec = SweepSpec(values={"cn": tuple(np.linspace(0, 1.8, 11)), "crack_q0_mm": (0.0, 1.5), "ln": (0.3, 0.9)})
    whole = sweep(PAIR, spec, torque=120.0, n_positions=20, curves=True)
    plan = plan_sweep(PAIR, spec, torque=120.0, n_positions=20)
    chunks = list(sweep_chunks(plan, curves=True, chunk_size=5))
    assert [t.n_designs for t in chunks] == [5] * 8 + [4]
    for name, arr in whole.columns.items():
        np.testing.assert_array_equal(np.concatenate([t.columns[name] for t in chunks]), arr)
    for name, arr in whole.curves.items():
        np.testing.assert_array_equal(np.concatenate([t.curves[name] for t in chunks]), arr)
    # a dict of arrays and the spec give the same designs, a grid chunk is its slice of designs()
    np.testing.assert_array_equal(sweep(PAIR, spec.designs(), torque=120.0, n_positions=20).columns["lste_ptp"], whole.columns["lste_ptp"])
    full = spec.designs()
    for name, arr in spec.chunk(13, 31).items():
        np.testing.assert_array_equal(arr, full[name][13:31])


def test_writers_take_any_chunking():
    spec = SweepSpec(values={"cn": tuple(np.linspace(0, 1.8, 17)), "ln": (0.2, 0.6, 1.0)})
    plan = plan_sweep(PAIR, spec, torque=150.0, n_positions=20)
    whole = sweep(PAIR, spec, torque=150.0, n_positions=20, curves=True)
    for size in (1, 4, 51):
        f, g = io.StringIO(), io.StringIO()
        assert write_design_csv(f, sweep_chunks(plan, chunk_size=size)) == 51
        assert write_design_json(g, sweep_chunks(plan, curves=True, chunk_size=size)) == 51
        text = DesignText(plan.n_designs, plan.inputs)
        for t in sweep_chunks(plan, chunk_size=size):
            text.add(t)
        assert f.getvalue() == design_csv(whole)
        assert g.getvalue() == dumps(design_record(whole), indent=None)
        assert text.text() == design_text(sweep(PAIR, spec, torque=150.0, n_positions=20))


def test_json_writer_cleans_non_finite_values_like_dumps():
    from gearmesh.studies import DesignTable

    cols = {"cn": np.array([0.0, 1.0, 2.0]), "lste_ptp": np.array([1e-6, np.nan, np.inf]), "corner_recess": np.array([True, False, True])}
    t = DesignTable(columns=cols, inputs=("cn",))
    halves = [DesignTable(columns={k: v[s] for k, v in cols.items()}, inputs=("cn",)) for s in (slice(0, 1), slice(1, 3))]
    g = io.StringIO()
    write_design_json(g, halves)
    assert g.getvalue() == dumps(design_record(t), indent=None)
    assert "null" in g.getvalue() and "NaN" not in g.getvalue()


def test_spill_round_trip(tmp_path):
    s = Spill(tmp_path)
    try:
        keys = [s.put(np.arange(5.0)), s.put(np.array([[True, False]])), s.put(np.arange(3, dtype=np.int64))]
        assert list(tmp_path.iterdir()) == []  # an unnamed file
        np.testing.assert_array_equal(s.get(keys[1]), [[True, False]])
        np.testing.assert_array_equal(s.get(keys[0]), np.arange(5.0))
        assert s.get(keys[2]).dtype == np.int64
    finally:
        s.close()


def test_design_text_picks_the_first_smallest_and_every_kth_row():
    from gearmesh.studies import DesignTable

    ptp = np.array([3.0, 1.0, 2.0, 1.0, 5.0, 0.5, 0.5, 4.0]) * 1e-6
    cols = {"cn": np.arange(8.0), "lste_ptp": ptp, "rp": np.zeros(8), "mesh_stiffness_mean": np.ones(8)}
    whole = DesignTable(columns=cols, inputs=("cn",))
    expected = design_text(whole, max_rows=3)
    assert "cn = 5" in expected.splitlines()[-1]
    for size in (1, 3, 5):
        acc = DesignText(8, ("cn",), max_rows=3)
        for lo in range(0, 8, size):
            acc.add(DesignTable(columns={k: v[lo : lo + size] for k, v in cols.items()}, inputs=("cn",)))
        assert acc.text() == expected


# --- the budget, refused before any work ---------------------------------------------------------


def _no_work(monkeypatch):
    def fail(*a, **k):
        raise AssertionError("a stiffness model was built")

    monkeypatch.setattr(SWEEP, "evaluator", fail)


def test_estimate_above_the_budget_is_refused_before_any_work(tmp_path, capsys, monkeypatch):
    _no_work(monkeypatch)
    out = tmp_path / "s.json"
    code = main(["sweep", M1, "--set", "cn=0:1.8:100", "--set", "ln=0:1.4:100", "--format", "json", "--output", str(out), "--memory-budget-GiB", "0.01"])
    err = capsys.readouterr().err
    assert code == 2 and not out.exists() and not list(tmp_path.iterdir())
    assert err.count("\n") == 1 and err.startswith("gearmesh: error: ")
    for part in ("10,000 designs", "GiB of memory", "budget is 0.01 GiB", "--format csv", "--memory-budget-GiB"):
        assert part in err, part


def test_default_budget_is_refused_up_front(tmp_path, capsys, monkeypatch):
    _no_work(monkeypatch)
    monkeypatch.setattr(MESH_MEMORY, "DEFAULT_MEMORY_BUDGET", 64 * 2**20)
    code = main(["sweep", M1, "--set", "cn=0:1.8:1000", "--set", "ln=0:1.4:1000", "--plot", str(tmp_path / "f.png")])
    err = capsys.readouterr().err
    assert code == 2 and "1,000,000 designs" in err and "budget is 0.0625 GiB" in err
    assert not list(tmp_path.iterdir())


def test_memory_budget_is_2_gib_or_half_the_physical_memory(monkeypatch):
    pages = {"SC_PAGE_SIZE": 4096}
    monkeypatch.setattr(MESH_MEMORY.os, "sysconf", lambda name: pages.get(name, 0) or pages["phys"])
    pages["phys"] = 24 * 2**30 // 4096
    assert memory.memory_budget() == 2 * 2**30
    pages["phys"] = 2 * 2**30 // 4096
    assert memory.memory_budget() == 2**30
    assert memory.memory_budget(5e9) == 5_000_000_000


def test_model_grows_with_what_a_run_keeps():
    grid = plan_sweep(PAIR, SweepSpec(values={"cn": tuple(np.linspace(0, 1.8, 3163)), "ln": tuple(np.linspace(0, 1.4, 3163))}), torque=150.0, n_positions=20)
    csv_est = memory.sweep_memory(grid, "csv")
    assert csv_est < 2**30  # 10^7 designs to CSV: the chunk's memory, not the designs'
    assert memory.sweep_memory(grid, "csv", plot=True) > 10 * csv_est  # the figure keeps every design
    small = plan_sweep(PAIR, SweepSpec(values={"cn": (0.0, 1.0)}), torque=150.0, n_positions=20)
    assert memory.sweep_memory(small, "csv") < csv_est
    with pytest.raises(InputError, match="not one of"):
        memory.sweep_features(small, "xml")


def test_curves_are_bounded_for_the_whole_sweep_up_front(monkeypatch):
    _no_work(monkeypatch)
    plan = plan_sweep(PAIR, SweepSpec(values={"cn": tuple(np.linspace(0, 1.8, 3000)), "ln": tuple(np.linspace(0, 1.4, 3000))}), torque=150.0, n_positions=200)
    with pytest.raises(InputError, match="per-position curves for 9000000 designs"):
        sweep_chunks(plan, curves=True)


def test_bad_values_are_refused_before_any_work(monkeypatch):
    _no_work(monkeypatch)
    spec = SweepSpec(values={"cn": tuple(np.linspace(0, 1.8, 1000)), "ln": (0.5, 3.0)})
    with pytest.raises(InputError, match="longer than the active profile"):
        plan_sweep(PAIR, spec, torque=150.0)


# --- no partial output ---------------------------------------------------------------------------


@pytest.mark.parametrize("fmt", ["csv", "json"])
@pytest.mark.parametrize("exc", [KeyboardInterrupt, MemoryError])
def test_failure_mid_stream_leaves_the_old_file(tmp_path, capsys, monkeypatch, small_chunks, fmt, exc):
    out = tmp_path / f"s.{fmt}"
    out.write_text("old\n", encoding="utf-8")
    real = SWEEP._evaluate
    calls = []

    def failing(*a, **k):
        calls.append(1)
        if len(calls) == 4:
            raise exc()
        return real(*a, **k)

    monkeypatch.setattr(SWEEP, "_evaluate", failing)
    code = main(["sweep", M1, "--set", "cn=0:1.8:9", "--set", "ln=0.2,0.6,1.0", "--positions", "20", "--format", fmt, "--output", str(out), "--quiet"])
    assert code == (130 if exc is KeyboardInterrupt else 2)
    assert len(calls) == 4  # three chunks were written before
    assert out.read_text(encoding="utf-8") == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == [out.name]
    assert capsys.readouterr().err.count("\n") == 1


def test_outputs_stream_is_all_or_nothing(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.txt"
    b.write_text("old b\n", encoding="utf-8")

    def writer(fh):
        for i in range(3):
            fh.write(f"row {i}\n")
        raise RuntimeError("failed after three rows")

    out = Outputs()
    out.text(str(b), "new b\n")
    out.stream(str(a), writer)
    with pytest.raises(RuntimeError):
        out.commit()
    assert not a.exists() and b.read_text(encoding="utf-8") == "old b\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.txt"]


def test_outputs_stream_then_figure_made_later(tmp_path, capsys):
    import matplotlib.pyplot as plt

    seen = []

    def writer(fh):
        fh.write("x\n")
        seen.append("stream")

    def make():
        seen.append("figure")
        fig, _ = plt.subplots()
        return fig

    out = Outputs()
    out.stream(str(tmp_path / "s.txt"), writer)
    out.figure_later(str(tmp_path / "f.svg"), make)
    out.figure_later(None, make)  # no path: never drawn
    out.stream(None, writer)  # standard output
    out.commit()
    assert seen == ["stream", "figure", "stream"]
    assert (tmp_path / "s.txt").read_text() == "x\n" and (tmp_path / "f.svg").stat().st_size > 0
    cap = capsys.readouterr()
    assert cap.out == "x\n" and cap.err.count("wrote") == 2
    assert plt.get_fignums() == []


@pytest.mark.slow
def test_sigint_while_streaming_leaves_no_output(tmp_path):
    """A real Ctrl-C while the CSV is being streamed: exit 130, one line, no target, no temporary file."""
    out = tmp_path / "big.csv"
    cmd = [sys.executable, "-m", "gearmesh.cli", "sweep", M1, "--set", "cn=0:1.8:1000", "--set", "ln=0:1.4:1000",
           "--positions", "20", "--format", "csv", "--output", str(out), "--quiet"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=default_sigint)
    t0 = time.monotonic()
    part = None
    while p.poll() is None and part is None and time.monotonic() - t0 < 60:
        found = glob.glob(str(tmp_path / ".big.csv.*.part"))
        if found and os.path.getsize(found[0]) > 0:  # rows are being written
            part = found[0]
        time.sleep(0.01)
    assert part is not None, "the stream was never caught"
    os.kill(p.pid, signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert err.strip().splitlines() == ["gearmesh: interrupted; no partial output was left"]
    assert list(tmp_path.iterdir()) == []


# --- the measured model ---------------------------------------------------------------------------


@pytest.mark.slow
def test_peak_memory_does_not_grow_with_the_designs():
    """Peak resident memory of two sweeps of 2 x 10^4 and 10^5 designs (chunks of 1024): the second
    may not take more than 40 bytes per extra design (the old code took 700-1400), and each stays
    below the model's estimate."""
    from gearmesh.verify.memory import measure, sweep_argv

    prelude = "import importlib; importlib.import_module('gearmesh.studies.sweep').SWEEP_CHUNK = 1024"
    points = [measure(sweep_argv(side, "csv", "--positions", "10"), timeout=60, prelude=prelude) for side in (141, 316)]
    small, large = points
    growth = (large["peak_rss_bytes"] - small["peak_rss_bytes"]) / (large["n_designs"] - small["n_designs"])
    assert growth < 40, f"{growth:.0f} B per design"
    for p in points:
        assert p["peak_rss_bytes"] < p["estimate_bytes"]


@pytest.mark.slow
@pytest.mark.parametrize(
    "extra",
    [
        ("csv", "--positions", "20"),
        ("json", "--positions", "20", "--curves"),
        ("table", "--positions", "200"),
        ("csv", "--positions", "20", "--plot", "f.png"),
    ],
)
def test_model_bounds_measured_peaks(extra):
    """The estimate is above the measured peak and within a factor 2 of it (10^5 designs; the
    campaign of docs/limits.md puts the estimate at 1.12-1.79 times the peak, the most with --plot,
    whose figure the model charges for every design)."""
    from gearmesh.verify.memory import measure, sweep_argv

    p = measure(sweep_argv(316, *extra), timeout=120)
    assert p["peak_rss_bytes"] < p["estimate_bytes"] < 2.0 * p["peak_rss_bytes"], p


def test_inputs_doc_states_the_budget():
    text = (Path(__file__).resolve().parents[1] / "docs" / "inputs.md").read_text(encoding="utf-8")
    assert "--memory-budget-GiB" in text and "half the physical memory" in text


# --- map and compare ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "what"),
    [
        (["map", M1, "--rp", "--cn", "0:1.8:5000", "--ln", "0:1.4:5000", "--positions", "20"], "the Rp map of 25,000,000 designs"),
        (["map", M1, "--harris", "--torques", "1:200:100000", "--positions", "200"], "the Harris map of 100,000 loads x 200 positions"),
        (["compare", M1, *[a for i in range(30) for a in ("--tip-relief", f"0.{i},0.6")], "--positions", "1000000"], "the comparison of 30 designs"),
    ],
)
def test_map_and_compare_are_refused_before_any_work(tmp_path, capsys, monkeypatch, argv, what):
    import gearmesh.studies as studies
    import gearmesh.studies.maps as maps_module

    def fail(*a, **k):
        raise AssertionError("work was done")

    for name in ("evaluator", "harris_map", "rp_map", "compare"):
        monkeypatch.setattr(studies, name, fail)
    monkeypatch.setattr(maps_module, "MeshModel", None)
    out = tmp_path / "o.json"
    code = main([*argv, "--format", "json", "--output", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and not out.exists()
    assert err.count("\n") == 1 and what in err and "GiB of memory (estimated); the budget is 2 GiB" in err


def test_small_map_and_compare_run_with_the_model(tmp_path, capsys):
    for argv in (
        ["map", M1, "--rp", "--cn", "0:1.8:5", "--ln", "0:1.4:4", "--positions", "20"],
        ["map", M1, "--harris", "--torques", "50,150", "--positions", "40"],
        ["compare", M1, "--tip-relief", "0,0", "--tip-relief", "0.8,0.6", "--positions", "40"],
    ):
        assert main([*argv, "--format", "csv", "--output", str(tmp_path / "o.csv"), "--memory-budget-GiB", "0.5"]) == 0
    assert main(["map", M1, "--rp", "--cn", "0:1.8:5", "--ln", "0:1.4:4", "--memory-budget-GiB", "0.001"]) == 2
    assert "budget is 0.001 GiB" in capsys.readouterr().err


# --- mesh -------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "what"),
    [
        (["--positions", "2000000", "--format", "json"], "the mesh analysis of 2,000,000 positions x 1 mesh periods"),
        (["--positions", "60000", "--revolution", "--format", "json"], "the mesh analysis of 60,000 positions x 30 mesh periods"),
    ],
)
def test_mesh_is_refused_before_any_work(tmp_path, capsys, monkeypatch, argv, what):
    import gearmesh.mesh as mesh_package

    def fail(*a, **k):
        raise AssertionError("work was done")

    monkeypatch.setattr(mesh_package, "analyse", fail)
    out = tmp_path / "o.json"
    code = main(["mesh", M1, *argv, "--output", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and not out.exists() and not list(tmp_path.iterdir())
    assert err.count("\n") == 1 and what in err and "GiB of memory (estimated); the budget is 2 GiB" in err


def test_mesh_positions_limit_comes_before_the_budget(capsys):
    assert main(["mesh", M1, "--positions", "100000", "--revolution", "--memory-budget-GiB", "0.001"]) == 2
    err = capsys.readouterr().err
    assert "3,000,000 positions; the limit is 2,000,000" in err and "GiB" not in err


def test_mesh_estimate_grows_with_positions_slices_and_cracks():
    from gearmesh.mesh.memory import MESH_COEFFICIENTS, estimate, mesh_features
    helical = quiet_preset("iso-tr-6336-30-example-1")
    base = estimate(mesh_features(PAIR, 1000, 1, 1, "csv"), MESH_COEFFICIENTS)
    assert estimate(mesh_features(PAIR, 100_000, 1, 1, "csv"), MESH_COEFFICIENTS) > base
    assert estimate(mesh_features(PAIR, 1000, 1, 1, "json", cracked=True), MESH_COEFFICIENTS) > estimate(
        mesh_features(PAIR, 1000, 1, 1, "json"), MESH_COEFFICIENTS
    )
    assert estimate(mesh_features(helical, 1000, 1, 100, "csv"), MESH_COEFFICIENTS) > estimate(
        mesh_features(helical, 1000, 1, 30, "csv"), MESH_COEFFICIENTS
    )


@pytest.mark.slow
@pytest.mark.parametrize(
    "argv",
    [
        ["mesh", M1, "--positions", "300000", "--format", "json", "--output", "o.json"],
        ["mesh", M1, "--positions", "10000", "--revolution", "--format", "csv", "--output", "o.csv", "--plot", "f.png"],
        ["mesh", "iso-tr-6336-30-example-1", "--positions", "10000", "--format", "json", "--output", "o.json"],
    ],
)
def test_mesh_model_bounds_measured_peaks(argv):
    """The estimate is above the measured peak and within a factor 1.6 of it."""
    from gearmesh.verify.memory import measure

    p = measure(argv, timeout=300)
    assert p["peak_rss_bytes"] < p["estimate_bytes"] < 1.6 * p["peak_rss_bytes"], p


@pytest.mark.slow
def test_interrupted_stream_to_stdout_says_it_is_incomplete(tmp_path):
    """A sweep streamed to standard output writes chunk by chunk, so Ctrl-C leaves part of it there:
    the message says so instead of claiming that no partial output was left."""
    out = tmp_path / "part.csv"
    cmd = [sys.executable, "-c", "import sys; from _gearmesh_cli import main; sys.exit(main())"]
    argv = ["sweep", M1, "--set", "cn=0:1.8:3000", "--set", "ln=0:1.4:3000", "--positions", "20", "--format", "csv", "--quiet"]
    with open(out, "w") as fh:
        p = subprocess.Popen([*cmd, *argv], stdout=fh, stderr=subprocess.PIPE, text=True, preexec_fn=default_sigint)
        deadline = time.monotonic() + 60
        while out.stat().st_size == 0 and time.monotonic() < deadline:  # the first chunk is out
            time.sleep(0.05)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
    assert p.returncode == 130
    assert err.strip() == "gearmesh: interrupted; standard output is incomplete, no output file was left", err
    assert out.stat().st_size > 0


def test_error_mid_stream_to_stdout_says_it_is_incomplete(capsys):
    """Bad input found while a stream to standard output is being written: the line says that what
    standard output got is incomplete."""

    def writer(fh):
        fh.write("a,b\n1,2\n")
        raise InputError("crack_q0_mm = 50 mm leaves no load-bearing section")

    out = Outputs()
    out.stream(None, writer)
    with pytest.raises(InputError, match=r"load-bearing section; standard output is incomplete$"):
        out.commit()
    assert capsys.readouterr().out == "a,b\n1,2\n"


def test_every_swept_crack_is_checked_before_the_first_chunk(capsys, small_chunks):
    """A crack of the sweep that leaves no load-bearing section is refused before any design is
    written (it used to fail at its chunk, after the earlier chunks had gone to standard output)."""
    # 2 x 16 designs in chunks of 7: the sound crack's 16 designs fill the first chunks
    code = main(["sweep", M1, "--set", "crack_q0_mm=0.5,50", "--set", "cn=0:1:16", "--positions", "20", "--format", "csv", "--quiet"])
    cap = capsys.readouterr()
    assert code == 2 and cap.out == "" and cap.err.count("\n") == 1, cap.err
    assert "standard output is incomplete" not in cap.err


def test_list_sweep_of_cracks_builds_each_distinct_crack_once(monkeypatch):
    spec = SweepSpec(values={"crack_q0_mm": (0.0, 1.0, 0.0, 1.0), "cn": (0.0, 0.5, 1.0, 1.5)}, mode="list")
    plan = plan_sweep(PAIR, spec, torque=150.0, n_positions=20)
    keys = SWEEP._crack_keys(plan)
    assert len(keys) == 2 and [k[0] for k in keys] == [0.0, 1.0]
    built = []
    real = SWEEP._evaluator
    monkeypatch.setattr(SWEEP, "_evaluator", lambda plan, key: built.append(key) or real(plan, key))
    joined = list(sweep_chunks(plan, chunk_size=3))
    assert sorted(built) == sorted(keys)  # up front, once each, none rebuilt per chunk
    whole = sweep(PAIR, spec.designs(), torque=150.0, n_positions=20)
    np.testing.assert_array_equal(np.concatenate([t.columns["lste_ptp"] for t in joined]), whole.columns["lste_ptp"])
