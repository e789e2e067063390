"""Monte Carlo tolerance studies without the dask extra: the ISO 1328-1 sampler, the batched kernel
against the single-sample path, determinism, class 0, robust relief design, inputs and bad input.

The engine (dask.distributed, Parquet) is tested in ``test_montecarlo_distributed.py``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from conftest import M1, run_cli
from gearmesh import InputError, preset
from gearmesh.deviations import iso1328_tolerances, random_deviations
from gearmesh.deviations.iso1328 import draw_member, sample_deviations, sample_seed
from gearmesh.io import parse_case
from gearmesh.studies import ReliefEvaluator, optimise_relief
from gearmesh.studies.montecarlo import (
    SAMPLE_COLUMNS,
    MonteCarloSpec,
    RobustEvaluator,
    percentile_summary,
    tolerance_study,
)

PAIR = preset(M1).pair
TORQUE = 150.0


@pytest.fixture(scope="module")
def study():
    """Model I over one revolution (= the hunting period, 30/30 teeth), 20 positions per mesh period."""
    return tolerance_study(PAIR, TORQUE, MonteCarloSpec(tolerance_class=6, positions=20, seed=11))


# --- the sampler ----------------------------------------------------------------------------------


def test_sample_seed_is_the_spawned_child():
    children = np.random.SeedSequence(123).spawn(10)
    for i in (0, 3, 9):
        a = np.random.default_rng(sample_seed(123, i)).random(5)
        b = np.random.default_rng(children[i]).random(5)
        assert np.array_equal(a, b)


def test_random_deviations_is_draw_member_of_the_seeded_stream():
    """The single-gear sampler of [errors] tolerance_class kept its draws (same numbers as before)."""
    g = PAIR.pinion
    m = random_deviations(g, 7, seed=5)
    d = draw_member(iso1328_tolerances(g, 7), g.n_teeth, np.random.default_rng(5))
    for k in ("position", "profile_slope", "profile_form", "form_phase"):
        assert np.array_equal(getattr(m, k), d[k])


@pytest.mark.parametrize("distribution", ["uniform", "normal"])
@pytest.mark.parametrize("flank_class", [1, 6, 11])
def test_samples_stay_within_the_class(distribution, flank_class):
    n = 200
    devs = sample_deviations(PAIR, flank_class, 3, 0, n, distribution)
    tol = iso1328_tolerances(PAIR.pinion, flank_class)
    eps = 1e-15
    for member in (devs.pinion, devs.gear):
        pos = member["position"]
        single = np.diff(np.concatenate([pos, pos[:, :1]], axis=1), axis=1)  # closes around the gear
        assert np.all(np.abs(single) <= tol["single_pitch"] * (1 + 1e-12) + eps)
        assert np.all(np.ptp(pos, axis=1) <= tol["cumulative_pitch"] * (1 + 1e-12) + eps)
        assert np.all(np.abs(member["profile_slope"]) <= tol["profile_slope"])
        assert np.all((member["profile_form"] >= 0) & (member["profile_form"] <= tol["profile_form"]))
        assert np.all((member["form_phase"] >= 0) & (member["form_phase"] < 2 * np.pi))
        # the draws fill the tolerance (not all scaled to nothing) and differ between samples
        assert np.abs(member["profile_slope"]).max() > 0.5 * tol["profile_slope"]
        assert len(np.unique(member["profile_slope"][:, 0])) == n


def test_normal_is_narrower_than_uniform():
    u = sample_deviations(PAIR, 6, 1, 0, 500, "uniform").pinion["profile_slope"]
    g = sample_deviations(PAIR, 6, 1, 0, 500, "normal").pinion["profile_slope"]
    tol = iso1328_tolerances(PAIR.pinion, 6)["profile_slope"]
    assert np.std(u) == pytest.approx(tol / np.sqrt(3), rel=0.05)  # uniform on [-T, T]
    assert np.std(g) == pytest.approx(tol / 3, rel=0.07)  # T = 3 sigma (truncation removes 0.3 %)


def test_class_0_has_no_deviations():
    assert all(v == 0.0 for v in iso1328_tolerances(PAIR.gear, 0).values())
    devs = sample_deviations(PAIR, 0, 9, 0, 5)
    for member in (devs.pinion, devs.gear):
        for k in ("position", "profile_slope", "profile_form"):
            assert not np.any(member[k])


def test_sample_range_does_not_change_a_sample():
    a = sample_deviations(PAIR, 5, 2, 0, 40)
    b = sample_deviations(PAIR, 5, 2, 17, 23)
    for m in ("pinion", "gear"):
        for k in ("position", "profile_slope", "profile_form", "form_phase"):
            assert np.array_equal(getattr(a, m)[k][17:23], getattr(b, m)[k])


# --- the batched kernel ---------------------------------------------------------------------------


def test_batched_errors_equal_the_single_sample_path(study):
    devs = study.draw(0, 4)
    s = study.model.grid.clipped_position(PAIR)[..., 0]
    idx = study.model.pair_index
    batched = devs.errors(PAIR, s, idx)
    for i in range(4):
        single = devs.deviations(i).resolve(PAIR).errors(s, idx)
        assert np.array_equal(batched[i], single)


def test_periodic_errors_equal_the_general_ones(study):
    devs = study.draw(0, 5)
    q = study.model.n_positions // study.model.n_periods
    s = study.model.grid.clipped_position(PAIR)[..., 0]
    idx = study.model.pair_index
    general = devs.errors(PAIR, s, idx)
    periodic = devs.periodic_errors(PAIR, s[:q], idx[::q]).reshape(general.shape)
    assert study.points.periodic
    np.testing.assert_allclose(periodic, general, rtol=0, atol=1e-14 * np.abs(general).max())


def test_sample_results_equal_mesh_model_solve(study):
    """Every quantity of a sample equals what MeshModel.solve gives for its deviations (the reference path)."""
    cols = study.evaluate(0, 3)
    for i in range(3):
        res = study.model.solve(TORQUE, deviations=study.sample(i))
        assert cols["lste_ptp"][i] == pytest.approx(np.ptp(res.lste), rel=1e-12)
        assert cols["lste_mean"][i] == pytest.approx(res.lste.mean(), rel=1e-12)
        assert cols["mesh_stiffness_min"][i] == pytest.approx(res.mesh_stiffness.min(), rel=1e-12)
        assert cols["mesh_stiffness_mean"][i] == pytest.approx(res.mesh_stiffness.mean(), rel=1e-12)
        assert cols["corner_margin"][i] == pytest.approx(res.corner_contact.min_margin, rel=1e-9)
        assert bool(cols["corner_approach"][i]) == res.corner_contact.approach
        assert bool(cols["corner_recess"][i]) == res.corner_contact.recess
        amp = np.abs(np.fft.rfft(res.lste - res.lste.mean())) * 2 / res.n_positions
        n = res.n_periods
        assert cols["lste_h1"][i] == pytest.approx(amp[n], rel=1e-9)
        assert cols["lste_rev1"][i] == pytest.approx(amp[1], rel=1e-9)  # one pinion revolution
        assert cols["lste_sb1"][i] == pytest.approx(max(amp[n + j] for j in (-3, -2, -1, 1, 2, 3)), rel=1e-9)


def test_results_do_not_depend_on_the_range(study):
    """Bitwise the same per sample whatever the chunk boundaries (blocks are aligned on the index)."""
    whole = study.evaluate(0, 150)
    parts = [study.evaluate(lo, hi) for lo, hi in ((0, 7), (7, 64), (64, 65), (65, 150))]
    for key in (*SAMPLE_COLUMNS, "sample"):
        assert np.array_equal(whole[key], np.concatenate([p[key] for p in parts])), key


def test_class_0_gives_the_nominal_result_for_every_sample():
    st = tolerance_study(PAIR, TORQUE, MonteCarloSpec(tolerance_class=0, positions=20, seed=4))
    cols = st.evaluate(0, 70)
    ref = st.model.solve(TORQUE)
    assert np.all(cols["lste_ptp"] == cols["lste_ptp"][0])
    assert cols["lste_ptp"][0] == pytest.approx(np.ptp(ref.lste), rel=1e-12)
    assert np.all(cols["mesh_stiffness_min"] == ref.mesh_stiffness.min())
    assert np.all(cols["corner_margin"] == pytest.approx(ref.corner_contact.min_margin, rel=1e-12))
    nominal = st.nominal()
    for key in SAMPLE_COLUMNS:
        assert np.all(cols[key] == nominal[key]), key


def test_scatter_raises_the_peak_to_peak(study):
    cols = study.evaluate(0, 64)
    assert np.all(cols["lste_ptp"] > study.nominal()["lste_ptp"])
    assert np.all(cols["lste_rev1"] > 1e-9)  # cumulative pitch shows once per revolution


def test_relief_of_the_case_is_kept():
    case = parse_case({"preset": M1, "modification": {"pinion": {"tip": {"cn": 0.8, "ln": 0.6}}}})
    spec = MonteCarloSpec(tolerance_class=0, positions=20)
    st = tolerance_study(PAIR, TORQUE, spec, deviations=case.deviations)
    res = st.model.solve(TORQUE, deviations=case.deviations)
    assert st.evaluate(0, 1)["lste_ptp"][0] == pytest.approx(np.ptp(res.lste), rel=1e-12)


def test_case_errors_are_refused():
    case = parse_case({"preset": M1, "errors": {"gear": {"profile_slope_um": 2.0}}})
    with pytest.raises(InputError, match=r"remove the case's \[errors.gear\]"):
        tolerance_study(PAIR, TORQUE, MonteCarloSpec(tolerance_class=5), deviations=case.deviations)


def test_unresolvable_harmonics_are_refused():
    from gearmesh.studies.montecarlo import _harmonic_bins

    bins = _harmonic_bins(PAIR, 30, 30 * 8, 10)  # 8 positions per period resolve order 3 + 10 shaft orders
    assert bins["h"] == [30, 60, 90] and bins["sb"][3].max() == 100
    with pytest.raises(InputError, match="cannot resolve mesh order 3 and its 10 sidebands"):
        _harmonic_bins(PAIR, 30, 30 * 6, 10)


def test_percentile_summary():
    v = np.random.default_rng(0).normal(size=10_001)
    s = percentile_summary(v)
    assert s["p50"] == pytest.approx(np.median(v))
    assert s["p1"] < s["p5"] < s["p25"] < s["p50"] < s["p75"] < s["p95"] < s["p99"]
    assert sum(s["counts"]) == v.size and len(s["edges"]) == len(s["counts"]) + 1


# --- robust relief design -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def robust():
    st = tolerance_study(PAIR, TORQUE, MonteCarloSpec(tolerance_class=6, positions=20, seed=2))
    return RobustEvaluator(study=st, n_samples=24, percentile=90.0)


def test_robust_evaluator_equals_the_study_with_that_relief(robust):
    """A design under the robust evaluator's samples gives what the tolerance study of that relief gives."""
    case = parse_case(
        {
            "preset": M1,
            "modification": {
                "pinion": {"tip": {"cn": 0.9, "ln": 0.7}},
                "gear": {"tip": {"cn": 0.9, "ln": 0.7}},
            },
        }
    )
    st = dataclasses.replace(robust.study, deviations=case.deviations)
    direct = st.evaluate(0, robust.n_samples)
    via = robust.evaluate(np.array([TORQUE]), np.array([0.9]), np.array([0.7]))
    for key in ("lste_ptp", "lste_h1", "mesh_stiffness_mean", "corner_margin"):
        np.testing.assert_allclose(via[key][0], direct[key], rtol=1e-10, atol=1e-16)


def test_robust_chunks_do_not_change_results(robust, monkeypatch):
    import gearmesh.studies.montecarlo as mc

    args = (np.array([150.0, 100.0]), np.array([0.5, 0.9]), np.array([0.4, 0.7]))
    whole = robust.evaluate(*args)
    p, n, nf = robust.model.spring_stiffness.shape
    monkeypatch.setattr(mc, "ROBUST_BUDGET", p * n * nf * 8 * 12 * 5)  # five (design, sample) rows a chunk
    chunked = robust.evaluate(*args)
    assert all(np.array_equal(whole[k], chunked[k]) for k in whole)


@pytest.mark.parametrize("objective", ["harmonic", "peak_to_peak"])
@pytest.mark.slow
def test_robust_optimum_no_worse_than_nominal_under_the_same_samples(robust, objective):
    ev = ReliefEvaluator(model=robust.model)
    kw = dict(objective=objective, harmonic=1, grid=9, avoid_corner_contact=False)
    res = optimise_relief(ev, [(TORQUE, 1.0)], robust=robust, **kw)
    rb = res.robust
    nominal = optimise_relief(ev, [(TORQUE, 1.0)], **kw)
    assert rb.nominal_optimum == nominal.optimum
    # re-evaluate both designs independently under the same samples
    key = "lste_h1" if objective == "harmonic" else "lste_ptp"

    def p90(design):
        cols = robust.evaluate(np.array([TORQUE]), np.array([design["cn"]]), np.array([design["ln"]]))
        return float(np.percentile(cols[key][0], 90.0))

    assert p90(res.optimum) == pytest.approx(rb.robust_percentile, rel=1e-12)
    assert p90(nominal.optimum) == pytest.approx(rb.nominal_percentile, rel=1e-12)
    assert rb.robust_percentile <= rb.nominal_percentile
    assert res.objective == pytest.approx(rb.robust_percentile, rel=1e-12)
    if objective == "harmonic":  # relief controls the mesh harmonic: the scatter moves its optimum
        assert res.optimum != nominal.optimum


def test_robust_feasibility_is_a_share_of_the_samples(robust):
    ev = ReliefEvaluator(model=robust.model)
    res = optimise_relief(ev, [(TORQUE, 1.0)], objective="harmonic", grid=9, robust=robust)
    assert res.feasible
    assert res.robust.robust_free_share >= 0.9


# --- inputs ---------------------------------------------------------------------------------------


def test_montecarlo_table_is_read():
    case = parse_case(
        {"preset": M1, "montecarlo": {"tolerance_class": 4, "samples": 12, "distribution": "normal"}}
    )
    assert case.montecarlo == MonteCarloSpec(tolerance_class=4, samples=12, distribution="normal")


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ({"samples": 0}, "samples = 0 is outside"),
        ({"samples": -5}, "samples = -5 is outside"),
        ({"tolerance_class": 12}, "tolerance_class = 12 is outside"),
        ({"distribution": "gauss"}, "distribution = 'gauss' is not one of"),
        ({"span": "period"}, "span = 'period' is not one of"),
        ({"sample": 3}, "did you mean 'samples'"),
    ],
)
def test_montecarlo_table_errors(table, message):
    with pytest.raises(InputError, match=message) as exc:
        parse_case({"preset": M1, "montecarlo": table}, source="case.toml")
    assert str(exc.value).startswith("case.toml: [montecarlo]")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--samples", "0", "--tolerance-class", "5"], "--samples = 0 is outside the allowed range [1, "),
        (["--samples", "-3", "--tolerance-class", "5"], "--samples = -3 is outside"),
        (
            ["--samples", "10", "--tolerance-class", "12"],
            "--tolerance-class = 12 is outside the allowed range [0, 11]",
        ),
        (["--samples", "10", "--tolerance-class", "-1"], "--tolerance-class = -1 is outside"),
        (["--samples", "10"], "a tolerance class is required"),
        (["--samples", "10", "--tolerance-class", "5", "--workers", "0"], "--workers = 0 is outside"),
        (["--samples", "ten", "--tolerance-class", "5"], "invalid int value"),
        (
            ["--samples", "20000000", "--tolerance-class", "5"],
            "without --output: a run of more than 10,000,000",
        ),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(capsys, argv, message):
    code, out, err = run_cli(["montecarlo", M1, *argv], capsys)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and message in err


def test_cli_optimize_robust_flags_need_robust(capsys):
    code, _, err = run_cli(["optimize", M1, "--tolerance-class", "5"], capsys)
    assert code == 2 and "--tolerance-class goes with --robust" in err
    code, _, err = run_cli(["optimize", M1, "--robust"], capsys)
    assert code == 2 and "a tolerance class is required" in err


def test_cli_optimize_robust_json(capsys):
    import json

    code, out, _ = run_cli(
        [
            "optimize",
            M1,
            "--robust",
            "--tolerance-class",
            "6",
            "--samples",
            "8",
            "--positions",
            "20",
            "--grid",
            "5",
            "--objective",
            "harmonic",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0
    d = json.loads(out)["robust"]
    assert d["samples"] == 8 and len(d["robust_objective_samples_um"]) == 8
    # the guarantee holds among designs free of corner contact in 90 % of the samples
    assert d["robust_corner_free_share"] >= 0.9
    if d["nominal_corner_free_share"] >= 0.9:
        assert d["robust_objective_percentile_um"] <= d["nominal_objective_percentile_um"]


def test_cli_without_the_extra_says_so(capsys, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if dask.distributed were not installed
    code, out, err = run_cli(["montecarlo", M1, "--samples", "10", "--tolerance-class", "5"], capsys)
    assert code == 2 and out == ""
    assert (
        err.count("\n") == 1
        and "needs the dask extra (distributed is missing): pip install 'gearmesh[dask]'" in err
    )


def test_cli_optimize_robust_says_it_ignores_the_tables_speed(tmp_path, capsys):
    """[montecarlo] speed_rpm (for gearmesh montecarlo) in the file of optimize --robust: a warning
    that it is not used, not a silent drop."""
    code, text, _ = run_cli(["example-config"], capsys)
    assert code == 0
    assert "\n[montecarlo]" not in text  # the example's table is commented out: add one
    text += "\n[montecarlo]\nspeed_rpm = 3000\n"
    f = tmp_path / "pair.toml"
    f.write_text(text, encoding="utf-8")
    argv = ["optimize", str(f), "--robust", "--tolerance-class", "6", "--samples", "4", "--positions", "20", "--grid", "3"]
    code, _, err = run_cli([*argv, "--format", "json"], capsys)
    assert code == 0, err
    assert "speed_rpm is not used by optimize --robust" in err
