"""Reliability round 2 (issue 16): hostile input, class by class, through the command line.

Each test names its class. Every case is checked for the command-line contract: exit 2 (bad input)
with exactly one line on stderr that names the key or flag, no traceback, no output file left
behind, no inf or NaN in any output. The tests were run against the main branch before the fixes
(commit 6149799) and fail there; the file is self-contained so that it can be.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import signal
import stat
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import pytest

from conftest import default_sigint
from gearmesh.cli import main

M1 = "chen-shao-2013-model-1"
M2 = "chen-shao-2013-model-2"


def cli(argv, capsys):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def one_error(code, err, *words):
    """Exit 2 and one line on stderr that is an error naming every word."""
    lines = err.strip().splitlines()
    assert code == 2, err
    assert len(lines) == 1, err
    assert lines[0].startswith("gearmesh: error:"), err
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], (w, lines[0])


def toml(tmp_path, text, name="case.toml"):
    path = tmp_path / name
    path.write_text(f'preset = "{M1}"\n' + textwrap.dedent(text), encoding="utf-8")
    return path


def finite_csv(text):
    """Every cell of a CSV text is a finite number or a word (no inf, no nan)."""
    rows = list(csv.reader(io.StringIO(text)))
    assert len(rows) > 1
    for row in rows[1:]:
        for cell in row:
            try:
                v = float(cell)
            except ValueError:
                continue
            assert math.isfinite(v), (row, cell)


# --- 1. TOML that parses but breaks Python -----------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("[load]\ntorque_Nm = " + "9" * 400 + "\n", ("torque_Nm",)),
        ("[load]\ntorque_Nm = 100000000000000000000000\n", ("torque_Nm",)),
        ("[pinion]\nteeth = " + "9" * 5000 + "\n", ("teeth",)),
        ("x = " + "[" * 5000 + "]" * 5000 + "\n", ("x", "nested")),
        ("x = " + "{a = " * 3000 + "1" + "}" * 3000 + "\n", ("x", "nested")),
        ("[sweep]\ncn = " + "[" * 3000 + "]" * 3000 + "\n", ("cn", "nested")),
    ],
)
def test_1_toml_that_breaks_python(tmp_path, capsys, text, words):
    code, out, err = cli(["mesh", toml(tmp_path, text), "--format", "json"], capsys)
    one_error(code, err, *words)
    assert out == ""


# --- 2. [sweep] and [optimize] contents ----------------------------------------------------------------

OPT = "[optimize]\nloads = [{torque_Nm = 150.0, weight = 1.0}]\ngrid = 3\n"


@pytest.mark.parametrize(
    ("command", "text", "words"),
    [
        ("optimize", OPT + 'per_member = "false"\n', ("per_member", "'false'")),
        ("optimize", OPT + "cn_bounds = [0, 1, 2]\n", ("cn_bounds",)),
        ("optimize", OPT + "cn_bounds = 1.0\n", ("cn_bounds",)),
        ("optimize", "[optimize]\nloads = 5\n", ("loads",)),
        ("optimize", "[optimize]\nloads = {torque_Nm = 150.0}\n", ("loads",)),
        ("optimize", OPT + "speed = 3\n", ("speed",)),
        ("optimize", OPT.replace("grid = 3", 'grid = "3"'), ("grid",)),
        ("sweep", "[sweep]\ncn = {start = 0, stop = 1, num = 1e12}\n", ("cn", "num")),
        ("sweep", "[sweep]\ncn = {start = 0, stop = 1, num = 1000000000000}\n", ("cn", "num")),
        ("sweep", "[sweep]\ncn = {start = 0, stop = 1, step = 1e-300}\n", ("cn", "step")),
        ("sweep", "[sweep]\ncn = {start = 0, stop = 1}\n", ("cn",)),
        ("sweep", "[sweep]\ncn = {start = 1, stop = 0, num = 3}\n", ("cn", "inverted")),
        ("sweep", "[sweep]\ncn = true\n", ("cn",)),
        ("sweep", '[sweep]\ncn = ["0.5"]\n', ("cn",)),
        ("sweep", "[sweep]\nbogus = [1, 2]\n", ("bogus",)),
        ("sweep", '[sweep]\nmode = "zip"\ncn = [0, 1]\n', ("mode", "zip")),
        ("sweep", "sweep = 5\n", ("sweep",)),
    ],
)
def test_2_study_tables_validated(tmp_path, capsys, command, text, words):
    code, out, err = cli([command, toml(tmp_path, text)], capsys)
    one_error(code, err, *words)
    assert out == ""


def test_2_per_member_false_means_false(tmp_path, capsys):
    code, out, err = cli([command := "optimize", toml(tmp_path, OPT + "per_member = false\n"), "--format", "json"], capsys)
    assert code in (0, 3), (command, err)
    assert json.loads(out)["parameters"] == ["cn", "ln"]  # one relief for both members


# --- 3. the same bounds in every study -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["sweep", M1, "--set", "torque_Nm=1e13"], ("torque_Nm",)),
        (["sweep", M1, "--set", "cn=0,1e6"], ("cn",)),
        (["sweep", M1, "--set", "crowning_um=0,1e9"], ("crowning_um",)),
        (["map", M1, "--rp", "--cn", "0:1e308:3", "--ln", "0.2:1:3"], ("--cn",)),
        (["map", M1, "--harris", "--torques", "100,1e13"], ("--torques",)),
        (["optimize", M1, "--loads", "1e13"], ("torque",)),
        (["compare", M1, "--torque", "1e13"], ("torque",)),
    ],
)
def test_3_studies_apply_the_mesh_bounds(capsys, argv, words):
    code, out, err = cli(argv, capsys)
    one_error(code, err, *words)
    assert out == ""


def test_3_optimize_bounds_from_a_file(tmp_path, capsys):
    code, _, err = cli(["optimize", toml(tmp_path, OPT + "cn_bounds = [0, 1e308]\n")], capsys)
    one_error(code, err, "cn_bounds")


@pytest.mark.parametrize("torque", ["1e-9", "1e12"])
def test_3_extreme_allowed_loads_give_finite_outputs(capsys, torque):
    code, out, err = cli(["sweep", M1, "--set", f"torque_Nm={torque}", "--set", "cn=0,0.8", "--positions", "40", "--format", "csv"], capsys)
    assert code == 0, err
    finite_csv(out)
    code, out, err = cli(["sweep", M1, "--set", f"torque_Nm={torque}", "--positions", "40", "--format", "json"], capsys)
    assert code == 0, err
    json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in the JSON output"))


# --- 4. meaningless studies ------------------------------------------------------------------------------


def test_4_unresolvable_harmonic_is_refused(tmp_path, capsys):
    text = OPT + 'objective = "harmonic"\nharmonic = 3\n'
    code, _, err = cli(["optimize", toml(tmp_path, text), "--positions", "4"], capsys)
    one_error(code, err, "harmonic")
    # the file's [analysis] positions count as well (the study once ignored them)
    code, _, err = cli(["optimize", toml(tmp_path, text + "[analysis]\npositions = 4\n")], capsys)
    one_error(code, err, "harmonic")


def test_4_no_feasible_design_says_so_in_status_and_output(tmp_path, capsys):
    text = OPT + "cn_bounds = [0, 0.01]\nln_bounds = [0, 0.01]\n"
    code, out, err = cli(["optimize", toml(tmp_path, text), "--format", "json", "--positions", "60"], capsys)
    assert code == 3, err
    assert "no feasible design" in err and len(err.strip().splitlines()) == 1
    d = json.loads(out)
    assert d["feasible"] is False and d["corner_contact_free"] is False
    code, out, err = cli(["optimize", toml(tmp_path, text), "--positions", "60"], capsys)
    assert code == 3 and out.startswith("NO FEASIBLE DESIGN")


# --- 5. silent drops -------------------------------------------------------------------------------------

CRACK = "[[crack]]\nmember = 'pinion'\ntooth = {tooth}\nq0_mm = 0.5\nwidth_fraction = 1.0\nq2_mm = 0.5\nangle_deg = 45\n"


def test_5_two_cracks_on_one_tooth_refused(tmp_path, capsys):
    code, _, err = cli(["mesh", toml(tmp_path, CRACK.format(tooth=1) * 2)], capsys)
    one_error(code, err, "tooth 1")


def test_5_crack_flag_adds_to_the_files_cracks(tmp_path, capsys):
    file_only = toml(tmp_path, CRACK.format(tooth=3), "f.toml")
    code, _, err = cli(["mesh", file_only, "--crack", "0.5,1,0.5,45", "--positions", "40", "--format", "json", "--output", tmp_path / "both.json"], capsys)
    assert code == 0, err
    code, _, err = cli(["mesh", file_only, "--positions", "40", "--format", "json", "--output", tmp_path / "file.json"], capsys)
    assert code == 0, err
    code, _, err = cli(["mesh", M1, "--crack", "0.5,1,0.5,45", "--positions", "40", "--format", "json", "--output", tmp_path / "flag.json"], capsys)
    assert code == 0, err
    k = {n: json.loads((tmp_path / f"{n}.json").read_text())["mesh_stiffness_N_per_m"] for n in ("both", "file", "flag")}
    assert k["both"] != k["file"] and k["both"] != k["flag"]  # neither replaces the other
    assert sum(k["both"]) < min(sum(k["file"]), sum(k["flag"]))  # two cracked teeth: softer than either
    # the flag on a tooth the file already cracks is refused, not applied twice or dropped
    code, _, err = cli(["mesh", toml(tmp_path, CRACK.format(tooth=1)), "--crack", "0.5,1,0.5,45"], capsys)
    one_error(code, err, "--crack", "tooth 1")


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["sweep", M1, "--set", "cn=0,1", "--set", "cn=0.5"], ("--set cn", "twice")),
        (["optimize", M1, "--loads", ""], ("--loads",)),
        (["optimize", M1, "--loads", " "], ("--loads",)),
    ],
)
def test_5_repeated_or_empty_flags_refused(capsys, argv, words):
    code, _, err = cli(argv, capsys)
    one_error(code, err, *words)


def test_5_relief_of_zero_length_refused(tmp_path, capsys):
    code, _, err = cli(["mesh", toml(tmp_path, "[modification.pinion.tip]\namount_um = 10\nlength_mm = 0\n")], capsys)
    one_error(code, err, "length")


def test_5_weights_not_summing_to_one_are_named(tmp_path, capsys):
    text = "[optimize]\nloads = [{torque_Nm = 150.0, weight = 0.3}, {torque_Nm = 100.0, weight = 0.3}]\ngrid = 3\n"
    code, _, err = cli(["optimize", toml(tmp_path, text), "--positions", "60"], capsys)
    assert code in (0, 3)
    assert "weights sum to 0.6" in err and "normalised" in err


# --- 6. output paths -------------------------------------------------------------------------------------


def test_6_same_path_twice_refused_and_nothing_written(tmp_path, capsys):
    target = tmp_path / "x.png"
    code, _, err = cli(["mesh", M1, "--output", target, "--plot", target], capsys)
    one_error(code, err, "x.png", "twice")
    assert not target.exists()


def test_6_trailing_slash_creates_nothing(tmp_path, capsys):
    code, _, err = cli(["mesh", M1, "--output", f"{tmp_path}/nodir/"], capsys)
    one_error(code, err, "nodir/")
    assert list(tmp_path.iterdir()) == []


def test_6_fifo_is_written_in_place_not_replaced(tmp_path, capsys):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    reader.start()
    code, _, err = cli(["mesh", M1, "--positions", "20", "--format", "csv", "--output", fifo], capsys)
    reader.join(timeout=30)
    assert code == 0, err
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)  # still the FIFO, not a regular file in its place
    assert got and got[0].startswith(b"pinion_angle_deg")


def test_6_device_node_is_not_replaced(tmp_path, capsys):
    """As root, an output replaced by a regular file would replace the system's /dev/null: the test
    uses a private null device (made with mknod) when it can, so a regression harms only tmp_path."""
    dev = Path(os.devnull)
    if os.geteuid() == 0:
        dev = tmp_path / "null"
        os.mknod(dev, stat.S_IFCHR | 0o666, os.makedev(1, 3))
    before = os.stat(dev)
    code, _, err = cli(["mesh", M1, "--positions", "20", "--output", dev], capsys)
    assert code == 0, err
    after = os.stat(dev)
    assert stat.S_ISCHR(after.st_mode) and after.st_ino == before.st_ino


def test_6_names_near_the_length_limit(tmp_path, capsys):
    ok = tmp_path / ("b" * 250 + ".json")  # 255 bytes: the temporary name must not be longer
    code, _, err = cli(["mesh", M1, "--positions", "20", "--format", "json", "--output", ok], capsys)
    assert code == 0, err
    assert [p.name for p in tmp_path.iterdir()] == [ok.name]  # no temporary file left
    long = tmp_path / ("a" * 252 + ".json")
    code, _, err = cli(["mesh", M1, "--output", long], capsys)
    one_error(code, err, "longer than 255 bytes")
    assert ".part" not in err


def test_6_figure_suffix_checked_before_any_work(capsys, monkeypatch):
    import gearmesh.studies as studies

    def fail(*a, **k):
        raise AssertionError("the sweep ran before the figure name was checked")

    monkeypatch.setattr(studies, "sweep", fail)
    monkeypatch.setattr(studies, "evaluator", fail)
    code, _, err = cli(["sweep", M1, "--set", "cn=0:1:3", "--plot", "fig.xyz"], capsys)
    one_error(code, err, "xyz")


def test_6_file_names_that_are_not_utf8(tmp_path, capsys):
    name = os.fsdecode(b"bad\xff.json")
    code, _, err = cli(["mesh", M1, "--positions", "20", "--format", "json", "--output", tmp_path / name], capsys)
    assert code == 0, err
    assert os.listdir(os.fsencode(tmp_path)) == [b"bad\xff.json"]
    assert "bad\\xff.json" in err and "\udcff" not in err
    src = tmp_path / os.fsdecode(b"in\xfe.toml")
    src.write_text(f'preset = "{M1}"\n', encoding="utf-8")
    code, out, err = cli(["info", src], capsys)
    assert code == 0, err
    assert "in\\xfe.toml" in out and "\udcfe" not in out
    code, _, err = cli(["mesh", tmp_path / os.fsdecode(b"none\xfd.toml")], capsys)
    one_error(code, err, "none\\xfd.toml")


# --- 7. exactly one line on bad input ------------------------------------------------------------------------


def test_7_design_warnings_not_printed_after_the_error(capsys):
    # Model II warns about its thin tip; with a bad torque the error line is the only line
    code, _, err = cli(["mesh", M2, "--torque", "-5"], capsys)
    one_error(code, err, "torque")


# --- 8. input tables -----------------------------------------------------------------------------------------


def table_case(tmp_path, file):
    return toml(tmp_path, f"[[errors.pinion.table]]\ntooth = 1\nfile = '{file}'\n")


@pytest.mark.parametrize("kind", ["fifo", "directory", "device"])
def test_8_tables_must_be_regular_files(tmp_path, capsys, kind):
    path = {"fifo": tmp_path / "t.csv", "directory": tmp_path / "d", "device": Path("/dev/zero")}[kind]
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "directory":
        path.mkdir()
    code, _, err = cli(["mesh", table_case(tmp_path, path)], capsys)  # returns: nothing is read
    one_error(code, err, "not a regular file")


def test_8_tables_have_a_size_limit(tmp_path, capsys):
    big = tmp_path / "big.csv"
    with open(big, "wb") as f:
        f.truncate(17 * 2**20)  # sparse: 17 MiB of zeros without using the disk
    code, _, err = cli(["mesh", table_case(tmp_path, big)], capsys)
    one_error(code, err, "big.csv", "limit")


def test_8_a_byte_order_mark_is_accepted(tmp_path, capsys):
    rows = "roll_length_mm,deviation_um\n4.5,0\n10,1\n15.1,0\n"
    (tmp_path / "t.csv").write_bytes(b"\xef\xbb\xbf" + rows.encode())
    case = table_case(tmp_path, tmp_path / "t.csv")
    case.write_bytes(b"\xef\xbb\xbf" + case.read_bytes())
    code, out, err = cli(["mesh", case, "--positions", "20", "--format", "json"], capsys)
    assert code == 0, err
    assert json.loads(out)["n_positions"] == 20


# --- 10. Ctrl-C at any moment ----------------------------------------------------------------------------------

_INJECT = """
import importlib.abc, importlib.metadata, os, signal, sys, time
target, convert = sys.argv[1], sys.argv[2] == "convert"
class Interrupt(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target_=None):
        if name == target:
            sys.meta_path.remove(self)
            if not convert:
                raise KeyboardInterrupt
            try:  # a real SIGINT whose KeyboardInterrupt an extension turns into an ImportError
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(1.0)
            except KeyboardInterrupt:
                raise ImportError("PyCapsule_Import could not import module") from None
        return None
sys.meta_path.insert(0, Interrupt())
ep = importlib.metadata.entry_points(group="console_scripts")["gearmesh"]
sys.argv = ["gearmesh", "mesh", "chen-shao-2013-model-1", "--positions", "20", "--format", "json", "--output", sys.argv[3]]
sys.exit(ep.load()())
"""


@pytest.mark.parametrize(
    ("module", "how"),
    [
        ("gearmesh", "raise"),
        ("gearmesh.cli", "raise"),
        ("gearmesh.cli.run", "raise"),
        ("gearmesh.errors", "raise"),
        ("numpy", "raise"),
        ("gearmesh.mesh", "raise"),
        ("numpy", "convert"),
        ("gearmesh.geometry.gear", "convert"),
    ],
)
@pytest.mark.slow
def test_10_interrupt_while_importing(tmp_path, module, how):
    """An interrupt inside any import, of the package or of NumPy, as the console script runs:
    exit 130, one line, no traceback, the old output kept."""
    old = tmp_path / "out.json"
    old.write_text("old")
    p = subprocess.run(
        [sys.executable, "-c", _INJECT, module, how, str(old)],
        capture_output=True,
        text=True,
        timeout=120,
        preexec_fn=default_sigint,
    )
    assert p.returncode in (130, -signal.SIGINT), p.stderr
    assert "Traceback" not in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) <= 1, p.stderr
    assert old.read_text() == "old"


@pytest.mark.slow
def test_10_interrupt_while_computing(tmp_path):
    """A real Ctrl-C once the command runs (after Python's own start-up): one line, exit 130."""
    old = tmp_path / "out.csv"
    old.write_text("old")
    exe = Path(sys.executable).with_name("gearmesh")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-c", "import sys; from _gearmesh_cli import main; sys.exit(main())"]
    p = subprocess.Popen(
        [*cmd, "sweep", M1, "--set", "cn=0:1.8:300", "--set", "ln=0.2:1.4:300", "--format", "csv", "--output", str(old), "--quiet"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=default_sigint,
    )
    import time

    time.sleep(1.5)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode in (130, -signal.SIGINT), err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert old.read_text() == "old"


# --- 11. far outside a fitted formula ------------------------------------------------------------------------


def gear_case(tmp_path, teeth):
    return toml(tmp_path, f"[gear]\nteeth = {teeth}\nbore_radius_mm = {teeth * 0.5}\n", f"z{teeth}.toml")


def test_11_hundred_thousand_teeth(tmp_path, capsys):
    k = {}
    for z in (300, 100_000):
        code, out, err = cli(["mesh", gear_case(tmp_path, z), "--positions", "40", "--format", "json"], capsys)
        assert code == 0, err
        k[z] = json.loads(out)["summary"]["mesh_stiffness_N_per_m"]["mean"]
        if z == 100_000:
            assert "Sainsot" in err and "held at theta_f" in err  # says what it does
    # a rack-like gear is about as stiff as a large one, not nine orders softer (1.7 N/m before)
    assert 0.8 < k[100_000] / k[300] < 1.25


def test_11_non_positive_foundation_compliance_refused(capsys, monkeypatch):
    from gearmesh.stiffness import foundation

    def negative(hf, theta):
        return {"L": -1.0, "M": -1.0, "P": -1.0, "Q": 0.0}

    monkeypatch.setattr(foundation, "sainsot_coefficients", negative)
    from gearmesh.stiffness import clear_caches

    clear_caches()
    try:
        code, _, err = cli(["mesh", M1, "--positions", "20"], capsys)
    finally:
        monkeypatch.undo()
        clear_caches()
    one_error(code, err, "fillet_foundation")
