"""``gearmesh validate`` and the FE models from the command line: files, report, JSON, bad input."""

from __future__ import annotations

import csv
import io
import json
import os

import numpy as np
import pytest

from conftest import M1, M2, run_cli

FE_MISSING = any(__import__("importlib").util.find_spec(m) is None for m in ("skfem", "triangle"))
needs_fe = pytest.mark.skipif(FE_MISSING, reason="needs the optional extra gearmesh[fe]")


@pytest.fixture(autouse=True, scope="module")
def _fe_cache(tmp_path_factory):
    old = os.environ.get("GEARMESH_CACHE")
    os.environ["GEARMESH_CACHE"] = str(tmp_path_factory.getbasetemp() / "fe-cache")
    yield
    if old is None:
        os.environ.pop("GEARMESH_CACHE", None)
    else:
        os.environ["GEARMESH_CACHE"] = old


def test_validate_without_fe_needs_no_extra(capsys):
    """The potential energy terms and ISO 6336-1 alone: a short report on standard output."""
    code, out, err = run_cli(["validate", M1], capsys)
    assert code == 0, err
    assert "c' = 12.834" in out and "c_gamma_alpha = 19.125" in out
    assert "| largest single-pair stiffness | 15.672 | - |" in out


@needs_fe
@pytest.mark.slow
def test_validate_with_fe_writes_every_file(tmp_path, capsys):
    out_dir = tmp_path / "val"
    code, _, err = run_cli(["validate", M1, "--fe", "--output", str(out_dir), "--quiet"], capsys)
    assert code == 0, err
    names = sorted(p.name for p in out_dir.iterdir())
    assert names == sorted(
        ["validate.md", "validate_path.csv", "validate_period.csv", "validate.json", "validate.png"]
    )
    rows = list(csv.DictReader(io.StringIO((out_dir / "validate_path.csv").read_text())))
    assert len(rows) == 41
    first, header = rows[0], list(rows[0])
    for col in (
        "s_mm",
        "pe_pinion_bending_mm_um_per_N",
        "pe_pinion_foundation_mm_um_per_N",
        "pe_hertz_mm_um_per_N",
        "fe_pinion_weber_mm_um_per_N",
        "fe_pinion_tooth_mm_um_per_N",
        "fe_pinion_foundation_mm_um_per_N",
        "fe_pinion_contact_point_mm_um_per_N",
        "fe_contact_weber_banaschek_mm_um_per_N",
        "ratio_pe_fe_pinion_total",
        "ratio_pe_fe_pair_stiffness",
        "pe_pair_stiffness_N_per_mm_um",
        "fe_pair_stiffness_N_per_mm_um",
    ):
        assert col in header
    # the columns are what they say: the PE total is the sum of its terms, the ratio their quotient
    pe_sum = sum(
        float(first[f"pe_pinion_{t}_mm_um_per_N"]) for t in ("bending", "shear", "axial", "foundation")
    )
    assert float(first["pe_pinion_total_mm_um_per_N"]) == pytest.approx(pe_sum, rel=1e-9)
    assert float(first["ratio_pe_fe_pinion_total"]) == pytest.approx(
        pe_sum / float(first["fe_pinion_weber_mm_um_per_N"]), rel=1e-8
    )
    # every cell is a finite number, except the half-plane flattening where the strip has shrunk to
    # nothing (at the tip): an empty cell, never inf or NaN
    for row in rows:
        for key, v in row.items():
            if v == "":
                assert (
                    key.startswith("half_plane_")
                    and float(
                        row[
                            key.replace("half_plane_", "fe_").replace(
                                "_flattening_mm_um_per_N", "_strip_half_width_mm"
                            )
                        ]
                    )
                    == 0.0
                )
            else:
                assert np.isfinite(float(v))
    record = json.loads((out_dir / "validate.json").read_text())
    assert record["iso6336"]["c_prime_N_per_mm_um"] == pytest.approx(12.834, abs=1e-3)
    assert record["fe"]["convergence"]["max_change_percent"] < 0.1
    report = (out_dir / "validate.md").read_text()
    assert "Mesh convergence: level 2" in report and "at level 3" in report
    period = list(csv.DictReader(io.StringIO((out_dir / "validate_period.csv").read_text())))
    assert len(period) == 200 and "fe_lste_coupled_um" in period[0]


@needs_fe
def test_validate_json_to_stdout(capsys):
    code, out, err = run_cli(["validate", M2, "--fe", "--json", "--no-convergence", "--quiet"], capsys)
    assert code == 0, err
    rec = json.loads(out)
    assert set(rec["ratio_pe_fe"]) >= {"pair_stiffness", "pinion_total", "gear_foundation"}
    assert rec["fe"]["convergence"]["max_change_percent"] is None


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["validate", M1, "--mesh-level", "3"], "--mesh-level needs --fe"),
        (["validate", M1, "--fe", "--mesh-level", "9"], "--mesh-level = 9 is outside"),
        (["validate", M1, "--path-positions", "1"], "--path-positions = 1 is outside"),
        (["validate", M1, "--torque-Nm", "-5"], "torque"),
    ],
)
def test_validate_bad_input(argv, needle, capsys):
    code, _, err = run_cli(argv, capsys)
    assert code == 2
    assert needle in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_validate_output_is_a_file(tmp_path, capsys):
    target = tmp_path / "file"
    target.write_text("x")
    code, _, err = run_cli(["validate", M1, "--output", str(target)], capsys)
    assert code == 2 and "exists and is not a directory" in err
    assert target.read_text() == "x"


@needs_fe
def test_mesh_with_the_fe_tooth_model(capsys):
    code, out, err = run_cli(
        ["mesh", M1, "--tooth-model", "fe", "--positions", "50", "--format", "json"], capsys
    )
    assert code == 0, err
    rec = json.loads(out)
    assert rec["summary"]["mesh_stiffness_N_per_m"]["max"] > 1e8


@needs_fe
def test_fe_refuses_a_crack_on_the_command_line(capsys):
    code, _, err = run_cli(["mesh", M1, "--tooth-model", "fe", "--crack", "2,1,1,60"], capsys)
    assert code == 2 and "does not model root cracks" in err


def test_missing_extra_is_a_clear_error(monkeypatch):
    """Without scikit-fem or triangle, building FE tables says which extra to install."""
    import importlib.util

    from gearmesh import InputError
    from gearmesh.stiffness.fe import solver

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "skfem" else real(name, *a)
    )
    with pytest.raises(InputError, match=r"pip install 'gearmesh\[fe\]'"):
        solver.require()
