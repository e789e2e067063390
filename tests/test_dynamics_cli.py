"""The gearmesh dynamics command: outputs with units, and bad input as one error line with exit 2."""

from __future__ import annotations

import json

import pytest

pytest.importorskip("numba", reason="the dynamics extra (numba) runs the integrator fast enough for these tests")
from conftest import M1, run_cli


def test_one_speed_table_json_csv(capsys, tmp_path):
    code, out, _err = run_cli(["dynamics", M1, "--speed-rpm", "3000", "--periods", "40"], capsys)
    assert code == 0 and "Kv =" in out and "FM4" in out
    code, out, _ = run_cli(["dynamics", M1, "--speed-rpm", "3000", "--format", "json", "--periods", "40"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["speed_rpm"] == 3000.0 and d["dynamic_factor"] > 1.0
    assert len(d["samples"]["dte_um"]) == d["recorded_periods"] * d["samples_per_period"]
    assert "dte" in d["indicators"] and d["iso6336"]["regime"] == ["subcritical"]
    path = tmp_path / "r.csv"
    code, _, _ = run_cli(["dynamics", M1, "--speed-rpm", "3000", "--format", "csv", "--output", str(path)], capsys)
    assert code == 0
    header = path.read_text().splitlines()[0].split(",")
    assert "dte_um" in header and "mesh_force_N" in header and "pinion_acceleration_m_per_s2" in header


def test_sweep_with_plot_and_cracked_json(capsys, tmp_path):
    png = tmp_path / "kv.png"
    code, out, err = run_cli(
        ["dynamics", M1, "--speed-sweep", "5000:25000:5", "--sweep-direction", "both", "--format", "csv",
         "--plot", str(png), "--periods", "60"],
        capsys,
    )
    assert code == 0, err
    rows = out.splitlines()
    assert rows[0].startswith("speed_rpm,") and "iso_dynamic_factor" in rows[0] and len(rows) == 6
    assert png.stat().st_size > 1000
    code, out, err = run_cli(
        ["dynamics", M1, "--speed-rpm", "3000", "--crack", "2,1,2,60", "--format", "json", "--periods", "60"], capsys
    )
    assert code == 0, err
    d = json.loads(out)
    assert d["healthy"]["indicators"]["acceleration"]["fm4"] < d["indicators"]["acceleration"]["fm4"]


def test_run_up(capsys):
    code, out, err = run_cli(["dynamics", M1, "--run-up", "2000:20000", "--ramp-time-s", "0.05"], capsys)
    assert code == 0, err
    assert "run-up" in out


@pytest.mark.parametrize(
    ("flags", "toml", "key"),
    [
        (["--speed-rpm", "0"], "", "--speed-rpm"),
        (["--speed-rpm", "-100"], "", "--speed-rpm"),
        (["--speed-sweep", "0:100:3"], "", "--speed-sweep"),
        (["--speed-rpm", "3000", "--damping-ratio", "1"], "", "--damping-ratio"),
        (["--speed-rpm", "3000", "--damping-ratio", "0"], "", "--damping-ratio"),
        (["--speed-rpm", "3000"], "density_kg_m3 = 0\n", "density_kg_m3"),
        (["--speed-rpm", "3000"], "density_kg_m3 = -7850\n", "density_kg_m3"),
        (["--speed-rpm", "3000"], "pinion_inertia_kg_m2 = 0\n", "pinion_inertia_kg_m2"),
        (["--speed-rpm", "3000"], "gear_inertia_kg_m2 = -1e-4\n", "gear_inertia_kg_m2"),
        (["--speed-rpm", "3000"], "bearing_damping_N_s_per_m = 0\n", "bearing_damping_N_s_per_m"),
        (["--speed-rpm", "3000"], "damping_ratio = 1.5\n", "damping_ratio"),
        (["--speed-rpm", "3000"], "bearing_damping_ratio = 1.0\n", "bearing_damping_ratio"),
        (["--speed-rpm", "3000"], "speed_rpm = 0\n", "speed_rpm"),
        (["--speed-rpm", "3000", "--samples-per-period", "10"], "", "samples_per_period"),
        (["--speed-rpm", "3000"], "mesh_harmonics = 40\n", "samples_per_period"),
        (["--speed-rpm", "3000", "--backlash-um", "20", "--tip-relief", "0.8,0.6"], "", "backlash_um"),
        (["--speed-rpm", "3000"], "unknown_key = 1\n", "unknown_key"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, tmp_path, flags, toml, key):
    pair = M1
    if toml:
        f = tmp_path / "case.toml"
        f.write_text(f'preset = "{M1}"\n[dynamics]\n{toml}')
        pair = str(f)
    code, out, err = run_cli(["dynamics", pair, *flags], capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("gearmesh: error:"), err
    assert key in lines[0]
    assert "Traceback" not in err and out == ""


def test_a_speed_too_low_to_integrate_is_refused(capsys):
    """1e-300 rpm once wrapped the sub-step count to a negative integer (LinAlgError, exit 70)."""
    code, _, err = run_cli(["dynamics", M1, "--speed-rpm", "1e-300"], capsys)
    assert code == 2 and err.count("\n") == 1 and "time steps (limit 2e+10)" in err, err
