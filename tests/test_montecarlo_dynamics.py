"""Monte Carlo with the dynamic factor of every sample (``gearmesh montecarlo --speed-rpm``).

The reference is always the independent path: :func:`gearmesh.dynamics.respond` run on the pair
with the sample's deviations (it builds its own stiffness model, law and structure), never a
number copied from this code's output.
"""

from __future__ import annotations

import json
import math
import pickle

import numpy as np
import pytest

pytest.importorskip(
    "numba", reason="the dynamics extra (numba) runs the integrator fast enough for these tests"
)

from conftest import M1, run_cli
from gearmesh.dynamics import DynamicsSpec, respond
from gearmesh.dynamics.tolerance import dynamic_tolerance_study
from gearmesh.presets import preset
from gearmesh.studies.montecarlo import DYNAMIC_COLUMNS, SAMPLE_COLUMNS, MonteCarloSpec, tolerance_study

SPEED = 3000.0 * math.pi / 30.0  # [rad/s]
# a short integration: few positions per mesh period, few settling periods, one recorded span
SPEC = DynamicsSpec(samples_per_period=16, periods=20, record_spans=1)
FAST_DYNAMICS = "[dynamics]\nsamples_per_period = 16\nperiods = 20\nrecord_spans = 1\n"


def _study(tolerance_class: int):
    case = preset(M1)
    mc = MonteCarloSpec(tolerance_class=tolerance_class, positions=16, span="revolution")
    return case, tolerance_study(case.pair, case.torque, mc)


def _respond_kv(case, study, deviations):
    an = respond(case.pair, SPEC, speed=SPEED, torque=case.torque, deviations=deviations, span=study.span)
    return an.result.dynamic_factor, an.result.contact_loss


def test_class_0_every_sample_is_the_nominal_pair_of_respond():
    case, st = _study(0)
    dyn = dynamic_tolerance_study(st, SPEC, SPEED)
    cols = dyn.evaluate(0, 3)
    kv_nominal, loss_nominal = _respond_kv(case, st, None)  # no deviations at all
    np.testing.assert_allclose(cols["dynamic_factor"], kv_nominal, rtol=1e-9, atol=0)
    np.testing.assert_allclose(cols["contact_loss_fraction"], loss_nominal, rtol=1e-9, atol=1e-12)
    assert dyn.nominal()["dynamic_factor"] == pytest.approx(kv_nominal, rel=1e-9)


def test_each_sample_is_respond_with_that_samples_deviations():
    case, st = _study(6)
    dyn = dynamic_tolerance_study(st, SPEC, SPEED)
    cols = dyn.evaluate(0, 3)
    for i in range(3):
        kv, loss = _respond_kv(case, st, st.sample(i))
        assert cols["dynamic_factor"][i] == pytest.approx(kv, rel=1e-9)
        assert cols["contact_loss_fraction"][i] == pytest.approx(loss, rel=1e-9, abs=1e-12)
    # the drawn deviations change Kv (a wrapper that ignored them would give the nominal value)
    assert abs(cols["dynamic_factor"][0] - dyn.nominal()["dynamic_factor"]) > 1e-3
    # the mean mesh force of a periodic steady state is the static one, so its maximum is >= F0
    assert np.all(cols["dynamic_factor"] >= 1.0 - 1e-6)


def test_chunks_and_a_pickled_copy_give_the_same_bits():
    _, st = _study(6)
    dyn = dynamic_tolerance_study(st, SPEC, SPEED)
    whole = dyn.evaluate(0, 4)
    pieces = [dyn.evaluate(0, 1), dyn.evaluate(1, 3), pickle.loads(pickle.dumps(dyn)).evaluate(3, 4)]
    assert set(whole) == {*SAMPLE_COLUMNS, *DYNAMIC_COLUMNS, "sample"}
    for key in whole:
        np.testing.assert_array_equal(np.concatenate([p[key] for p in pieces]), whole[key], err_msg=key)
    # the static columns are those of the study alone
    static = st.evaluate(0, 4)
    for key in (*SAMPLE_COLUMNS, "sample"):
        np.testing.assert_array_equal(whole[key], static[key], err_msg=key)


@pytest.mark.slow
def test_cli_writes_the_dynamic_factor_column(tmp_path, capsys):
    pytest.importorskip("distributed", reason="needs the dask extra (pip install gearmesh[dask])")
    pytest.importorskip("pyarrow", reason="needs the dask extra (pip install gearmesh[dask])")
    import pyarrow.parquet as pq

    cfg = tmp_path / "m1.toml"
    cfg.write_text(f'preset = "{M1}"\n{FAST_DYNAMICS}')
    out_dir = tmp_path / "run"
    argv = [
        "montecarlo",
        str(cfg),
        "--samples",
        "4",
        "--tolerance-class",
        "6",
        "--speed-rpm",
        "3000",
        "--workers",
        "1",
        "--span",
        "revolution",
        "--positions",
        "16",
        "--quiet",
        "--output",
        str(out_dir),
    ]
    code, out, err = run_cli([*argv, "--format", "json"], capsys)
    assert code == 0, err
    record = json.loads(out)
    q = record["quantities"]["dynamic_factor"]
    assert record["inputs"]["dynamics"]["speed_rpm"] == 3000.0
    assert q["n"] == 4 and math.isfinite(q["p50"]) and q["min"] >= 1.0 - 1e-6
    table = pq.read_table(out_dir / "samples")
    kv = table.column("dynamic_factor").to_numpy()
    assert kv.shape == (4,) and np.all(np.isfinite(kv)) and np.all(kv >= 1.0 - 1e-6)
    header = (out_dir / "summary.csv").read_text().splitlines()
    assert any(line.startswith("dynamic_factor,") for line in header)
    # the same numbers as the library path with the same settings
    _, st = _study(6)
    ref = dynamic_tolerance_study(st, SPEC, SPEED).evaluate(0, 4)["dynamic_factor"]
    order = np.argsort(table.column("sample").to_numpy())
    np.testing.assert_array_equal(kv[order], ref)
    assert "did not reach" not in err  # every sample settled, so no warning
    assert np.all(table.column("dynamic_unsteady").to_numpy() == 0.0)
    # a resume at another speed is refused
    code, _, err = run_cli([*argv[:7], "2000", *argv[8:]], capsys)
    assert code == 2 and "speed_rpm" in err


@pytest.mark.slow
def test_without_speed_there_are_no_dynamic_columns(tmp_path, capsys):
    pytest.importorskip("distributed", reason="needs the dask extra (pip install gearmesh[dask])")
    code, out, err = run_cli(
        [
            "montecarlo",
            M1,
            "--samples",
            "2",
            "--tolerance-class",
            "6",
            "--workers",
            "1",
            "--span",
            "revolution",
            "--positions",
            "16",
            "--quiet",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    record = json.loads(out)
    assert "dynamic_factor" not in record["quantities"] and "dynamics" not in record["inputs"]


@pytest.mark.parametrize("value", ["-5", "0", "1e7"])
def test_bad_speed_flag_is_one_line(value, capsys):
    code, _, err = run_cli(
        ["montecarlo", M1, "--samples", "2", "--tolerance-class", "6", "--speed-rpm", value], capsys
    )
    lines = [x for x in err.splitlines() if x.strip()]
    assert code == 2 and len(lines) == 1 and "--speed-rpm" in lines[0] and "(0, 1e+06] rpm" in lines[0]


def test_bad_speed_in_the_table_is_one_line(tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(f'preset = "{M1}"\n[montecarlo]\ntolerance_class = 6\nspeed_rpm = 0\n')
    code, _, err = run_cli(["montecarlo", str(cfg), "--samples", "2"], capsys)
    lines = [x for x in err.splitlines() if x.strip()]
    assert code == 2 and len(lines) == 1 and "[montecarlo] speed_rpm" in lines[0] and "(0, 1e+06]" in lines[0]


def test_speed_in_the_table_turns_the_dynamics_on():
    from gearmesh.io.toml_montecarlo import read_montecarlo

    spec = read_montecarlo({"tolerance_class": 6, "speed_rpm": 3000.0})
    assert spec is not None and spec.speed == pytest.approx(SPEED, rel=1e-15)
    assert read_montecarlo({"tolerance_class": 6}).speed is None


@pytest.mark.filterwarnings(
    "ignore::gearmesh.errors.RangeWarning"
)  # the pinion's fillet is outside Sainsot's fit
def test_helical_sample_is_respond_on_the_same_face_slices():
    case = preset("iso-tr-6336-30-example-1")
    mc = MonteCarloSpec(tolerance_class=6, positions=16, span="revolution")
    st = tolerance_study(case.pair, case.torque, mc, n_face_slices=4)
    speed = 1000.0 * math.pi / 30.0
    kv = dynamic_tolerance_study(st, SPEC, speed).evaluate(1, 2)["dynamic_factor"][0]
    an = respond(
        case.pair,
        SPEC,
        speed=speed,
        torque=case.torque,
        deviations=st.sample(1),
        span=st.span,
        n_face_slices=4,
    )
    assert kv == pytest.approx(an.result.dynamic_factor, rel=1e-9)


def test_a_sample_that_does_not_settle_is_flagged_as_respond_warns():
    """``dynamic_unsteady`` is 1 exactly where :func:`respond` warns that the response did not become
    periodic (a steady-state tolerance no response meets), 0 where it settles (the default); the
    samples do not warn themselves (their warnings would come from the workers)."""
    from gearmesh.errors import GearmeshWarning

    case, st = _study(6)
    never = DynamicsSpec(samples_per_period=16, periods=20, record_spans=1, steady_tolerance=1e-300)
    with pytest.warns(GearmeshWarning, match="no periodic steady state"):
        respond(case.pair, never, speed=SPEED, torque=case.torque, deviations=st.sample(0), span=st.span)
    cols = dynamic_tolerance_study(st, never, SPEED).evaluate(0, 2)  # flagged, not warned (warnings are errors)
    assert np.all(cols["dynamic_unsteady"] == 1.0)
    settled = dynamic_tolerance_study(st, SPEC, SPEED).evaluate(0, 2)  # warnings are errors here
    assert np.all(settled["dynamic_unsteady"] == 0.0)


@pytest.mark.slow
def test_cli_says_how_many_samples_did_not_settle(tmp_path, capsys):
    pytest.importorskip("distributed", reason="needs the dask extra (pip install gearmesh[dask])")
    pytest.importorskip("pyarrow", reason="needs the dask extra (pip install gearmesh[dask])")
    cfg = tmp_path / "m1.toml"
    cfg.write_text(f'preset = "{M1}"\n{FAST_DYNAMICS}steady_tolerance = 1e-300\n')
    argv = ["montecarlo", str(cfg), "--samples", "3", "--tolerance-class", "6", "--speed-rpm", "3000"]
    argv += ["--workers", "1", "--span", "revolution", "--positions", "16", "--quiet", "--format", "json"]
    code, out, err = run_cli(argv, capsys)
    assert code == 0, err
    assert "3 of 3 samples did not reach their periodic steady state" in err
    assert json.loads(out)["quantities"]["dynamic_unsteady"]["mean"] == 1.0


@pytest.mark.parametrize(
    ("speed", "samples", "what"),
    [("1e-300", "2", "one sample at 1e-300 rpm needs about"), ("30", "100000", "100,000 samples at 30 rpm need about")],
)
def test_runs_beyond_the_step_bound_are_refused_up_front(capsys, speed, samples, what):
    """A speed so low that one integration (or all the samples' together) exceeds the step bound
    of a dynamics run: one line, exit 2, before any sample (1e-300 rpm once wrapped the step count
    to a negative integer and failed with a singular matrix)."""
    argv = ["montecarlo", M1, "--samples", samples, "--tolerance-class", "6", "--speed-rpm", speed]
    code, _, err = run_cli([*argv, "--workers", "1", "--span", "revolution", "--positions", "16", "--quiet"], capsys)
    assert code == 2 and err.count("\n") == 1 and what in err and "time steps (limit 2e+10)" in err, err
