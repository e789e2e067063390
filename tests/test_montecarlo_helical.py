"""Monte Carlo tolerance studies of helical pairs (face slices): helix slope and form deviations
drawn per tooth beside the profile and pitch ones, evaluated at every face slice, against the
single-sample path (:func:`gearmesh.analyse` of the sample's deviations), determinism, class 0,
and the CLI.

The studies here span one pinion revolution at 16 positions per mesh period on 10 face slices,
so that each test runs in seconds; the default settings (hunting period, 64 positions, 30
slices) differ only in size.
"""

from __future__ import annotations

import dataclasses
import json
import warnings

import numpy as np
import pytest

from conftest import run_cli
from gearmesh import InputError, preset
from gearmesh.deviations import (
    LeadModification,
    MemberDeviations,
    PairDeviations,
    ProfileModification,
    iso1328_tolerances,
    paper_relief,
    random_deviations,
)
from gearmesh.deviations.iso1328 import helix_from_uniforms, sample_deviations
from gearmesh.errors import GearmeshWarning
from gearmesh.mesh import analyse
from gearmesh.studies.montecarlo import (
    SAMPLE_COLUMNS,
    MonteCarloSpec,
    RobustEvaluator,
    _fold,
    summaries,
    tolerance_study,
)

HELICAL = "iso-tr-6336-30-example-1"
PAIR = preset(HELICAL).pair
TORQUE = preset(HELICAL).torque
POSITIONS, SLICES, SPAN = 16, 10, "revolution"


def _study(tolerance_class=6, seed=3, **kw):
    spec = MonteCarloSpec(tolerance_class=tolerance_class, positions=POSITIONS, span=SPAN, seed=seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GearmeshWarning)  # the pinion's fillet is outside Sainsot's fit
        return tolerance_study(PAIR, TORQUE, spec, n_face_slices=SLICES, **kw)


@pytest.fixture(scope="module")
def study():
    return _study()


def _reference(deviations):
    """The single-sample path: a mesh model of its own and the full solve of the sample's deviations."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GearmeshWarning)
        return analyse(PAIR, TORQUE, POSITIONS, span=SPAN, deviations=deviations, n_face_slices=SLICES).result


# --- the sampler ----------------------------------------------------------------------------------


def test_helix_draws_come_after_and_leave_the_profile_and_pitch_draws_alone():
    a = sample_deviations(PAIR, 6, 5, 3, 9)
    b = sample_deviations(PAIR, 6, 5, 0, 12, helix=True)
    for m in ("pinion", "gear"):
        for k in ("position", "profile_slope", "profile_form", "form_phase"):
            assert np.array_equal(getattr(a, m)[k], getattr(b, m)[k][3:9]), (m, k)
        assert "helix_slope" not in getattr(a, m)
    c = sample_deviations(PAIR, 6, 5, 7, 8, helix=True)  # a sample's helix does not depend on the range
    for k in ("helix_slope", "helix_form", "helix_form_phase"):
        assert np.array_equal(c.gear[k][0], b.gear[k][7])


@pytest.mark.parametrize("distribution", ["uniform", "normal"])
def test_helix_draws_stay_within_the_class_and_fill_it(distribution):
    devs = sample_deviations(PAIR, 7, 1, 0, 300, distribution, helix=True)
    for g, d in ((PAIR.pinion, devs.pinion), (PAIR.gear, devs.gear)):
        tol = iso1328_tolerances(g, 7)
        assert tol["helix_slope"] > 0 and tol["helix_form"] > 0
        assert np.all(np.abs(d["helix_slope"]) <= tol["helix_slope"])
        assert np.abs(d["helix_slope"]).max() > 0.8 * tol["helix_slope"]
        assert np.all((d["helix_form"] >= 0) & (d["helix_form"] <= tol["helix_form"]))
        assert d["helix_form"].max() > 0.8 * tol["helix_form"]
        assert np.all((d["helix_form_phase"] >= 0) & (d["helix_form_phase"] < 2 * np.pi))
        # uniform on [-T, T]: sigma = T / sqrt(3); normal: T = 3 sigma (truncation removes 0.3 %)
        sigma = tol["helix_slope"] / (np.sqrt(3) if distribution == "uniform" else 3.0)
        assert np.std(d["helix_slope"]) == pytest.approx(sigma, rel=0.07)


def test_helix_model_is_the_one_of_random_deviations():
    """Fed the same uniform draws, the study's helix model gives random_deviations(helix=True)'s values."""
    g = PAIR.gear
    one = random_deviations(g, 8, seed=21, helix=True)
    rng = np.random.default_rng(21)
    rng.random((1, 4, g.n_teeth))  # the profile and pitch draws come first
    u = rng.random((3, g.n_teeth))
    got = helix_from_uniforms(iso1328_tolerances(g, 8), u[None])
    for k in ("helix_slope", "helix_form", "helix_form_phase"):
        assert np.array_equal(got[k][0], getattr(one, k)), k


# --- class 0 and the single-sample path -------------------------------------------------------------


def test_class_0_gives_the_nominal_result_for_every_sample():
    st = _study(tolerance_class=0, seed=8)
    assert st.draws_helix and st.model.grid.n_slices == SLICES
    cols = st.evaluate(0, 70)
    ref = _reference(None)  # nominal: no deviations at all, its own model
    assert cols["lste_ptp"][0] == pytest.approx(np.ptp(ref.lste), rel=1e-12)
    assert cols["lste_mean"][0] == pytest.approx(ref.lste.mean(), rel=1e-12)
    assert cols["mesh_stiffness_min"][0] == pytest.approx(ref.mesh_stiffness.min(), rel=1e-12)
    assert cols["mesh_stiffness_mean"][0] == pytest.approx(ref.mesh_stiffness.mean(), rel=1e-12)
    assert cols["corner_margin"][0] == pytest.approx(ref.corner_contact.min_margin, rel=1e-12)
    nominal = st.nominal()
    for key in SAMPLE_COLUMNS:
        assert np.all(cols[key] == cols[key][0]), key
        assert np.all(cols[key] == nominal[key]), key


CASE = PairDeviations(
    pinion=MemberDeviations(
        modification=ProfileModification(tip=paper_relief(PAIR.module, 0.6, 0.5)),
        lead=LeadModification(crowning=12e-6),
    ),
    gear=MemberDeviations(lead=LeadModification(end_relief_b=15e-6, end_relief_b_length=0.02)),
    mesh_misalignment=8e-6,
)


@pytest.mark.parametrize("case", [None, CASE], ids=["plain", "lead-misalignment"])
def test_sample_results_equal_the_single_sample_analysis(case):
    """Every column of a sample equals analyse() of that sample's PairDeviations (its own model,
    ResolvedDeviations.errors and MeshModel.solve: not the study's code)."""
    st = _study(deviations=case)
    cols = st.evaluate(0, 3)
    for i in range(3):
        devs = st.sample(i)
        assert devs.pinion is not None and devs.pinion.helix_slope is not None
        assert np.any(devs.gear.helix_form != 0)
        if case is not None:
            assert devs.pinion.lead == case.pinion.lead and devs.misalignment == case.misalignment
        res = _reference(devs)
        assert cols["lste_ptp"][i] == pytest.approx(np.ptp(res.lste), rel=1e-9)
        assert cols["lste_mean"][i] == pytest.approx(res.lste.mean(), rel=1e-9)
        assert cols["mesh_stiffness_min"][i] == pytest.approx(res.mesh_stiffness.min(), rel=1e-9)
        assert cols["mesh_stiffness_mean"][i] == pytest.approx(res.mesh_stiffness.mean(), rel=1e-9)
        assert cols["corner_margin"][i] == pytest.approx(res.corner_contact.min_margin, rel=1e-9)
        assert bool(cols["corner_approach"][i]) == res.corner_contact.approach
        assert bool(cols["corner_recess"][i]) == res.corner_contact.recess
        amp = np.abs(np.fft.rfft(res.lste - res.lste.mean())) * 2 / res.n_positions
        n = res.n_periods
        assert cols["lste_rev1"][i] == pytest.approx(amp[1], rel=1e-9)
        for h in (1, 2, 3):
            assert cols[f"lste_h{h}"][i] == pytest.approx(amp[h * n], rel=1e-9)
        # sidebands: one pinion revolution is 17 mesh periods; only pinion orders divide it
        assert cols["lste_sb1"][i] == pytest.approx(max(amp[n + j] for j in (-3, -2, -1, 1, 2, 3)), rel=1e-9)


def test_face_ends_enter_the_mesh_stiffness(study):
    """The check above would pass without the face-end deflections only if they never governed:
    they do here (uneven face loads), so leaving them out changes the stiffness."""
    devs = study.draw(0, 8)
    e_grid, e_arr, e_a, e_r, e_end = study.sample_errors(devs)
    args = (study.model, study.events, study.bins, np.full(8, study.force), e_grid, e_arr, e_a, e_r)
    with_ends = summaries(*args, ends=(study.points.inside_ends, e_end))
    without = summaries(*args)
    assert np.all(with_ends["mesh_stiffness_min"] <= without["mesh_stiffness_min"])
    assert np.any(with_ends["mesh_stiffness_min"] < without["mesh_stiffness_min"] * (1 - 1e-6))
    assert np.array_equal(with_ends["lste_ptp"], without["lste_ptp"])


def test_folded_periods_equal_the_general_path(study):
    """The per-period evaluation (positions repeat every mesh period) against every spring evaluated."""
    pts = study.points
    assert pts.periodic and all(fs.s.shape[0] == 1 for fs in pts.face if fs.s.ndim == 4)
    devs = study.draw(0, 4)
    folded = study.own_errors(devs)
    ev, z, n_s = study.events, pts.z, study.model.grid.n_slices
    general = (
        devs.face_errors(PAIR, pts.s_grid, pts.i_grid, z, np.arange(n_s)),
        devs.face_errors(
            PAIR, pts.s_arrive, pts.i_arrive, z, np.tile(np.arange(n_s), len(pts.i_arrive) // n_s)
        ),
        devs.face_errors(PAIR, ev.s_approach, ev.index_approach, z, np.arange(ev.s_approach.shape[1]) % n_s),
        devs.face_errors(PAIR, ev.s_recess, ev.index_recess, z, np.arange(ev.s_recess.shape[1]) % n_s),
        devs.face_errors(PAIR, pts.s_ends, pts.i_grid, z, np.array([n_s, n_s + 1])),
    )
    for f, g in zip(folded, general, strict=True):
        assert f.shape == g.shape
        np.testing.assert_allclose(f, g, rtol=0, atol=1e-14 * np.abs(g).max())
    # and the general path against the single-sample one, slice by slice
    one = devs.deviations(2).resolve(PAIR)
    single = one.errors(pts.s_grid, pts.i_grid, study.model.grid.slice_z)
    np.testing.assert_allclose(general[0][2], single, rtol=0, atol=1e-14 * np.abs(single).max())


def test_fold_refuses_positions_that_do_not_repeat():
    s = np.tile(np.linspace(0.0, 1.0, 5), 3).reshape(15, 1)
    assert _fold(s, 3, 1e-12).shape == (1, 5, 1)
    s[7, 0] += 1e-9
    assert _fold(s, 3, 1e-12).shape == (3, 5, 1)


# --- determinism and the effect of the helix ---------------------------------------------------------


@pytest.mark.slow
def test_results_do_not_depend_on_the_range(study):
    """Bitwise the same per sample whatever the chunk boundaries (blocks are aligned on the index)."""
    assert study.block == 64
    whole = study.evaluate(0, 150)
    parts = [study.evaluate(lo, hi) for lo, hi in ((0, 7), (7, 64), (64, 65), (65, 150))]
    for key in (*SAMPLE_COLUMNS, "sample"):
        assert np.array_equal(whole[key], np.concatenate([p[key] for p in parts])), key


def test_helix_deviations_change_the_results(study):
    """The same samples (same profile and pitch draws) with and without their helix deviations:
    uneven contact across the face lowers every sample's mean mesh stiffness and spreads the
    mesh-order harmonic wider."""
    flat = dataclasses.replace(study, helix=False)
    assert not flat.draws_helix
    a, b = study.evaluate(0, 64), flat.evaluate(0, 64)
    assert np.all(a["mesh_stiffness_mean"] < b["mesh_stiffness_mean"])
    assert np.mean(a["mesh_stiffness_min"] < b["mesh_stiffness_min"]) > 0.75
    assert np.std(a["lste_h1"]) > 1.1 * np.std(b["lste_h1"])
    assert np.all(a["lste_ptp"] != b["lste_ptp"])


@pytest.mark.slow  # a cluster of two workers takes a few seconds to start
def test_two_workers_give_the_in_process_result(study):
    """The study pickled to worker processes (with its cached path-end springs) gives bitwise
    the samples of one in-process range."""
    pytest.importorskip("distributed")
    from gearmesh.studies.distributed import run_study

    got = {}

    def sink(index, start, stop, cols):
        got[index] = cols

    run_study(study, 128, sink, chunk_size=64, workers=2, progress=False)
    reference = study.evaluate(0, 128)
    for key in (*SAMPLE_COLUMNS, "sample"):
        cols = np.concatenate([got[i][key] for i in sorted(got)])
        assert cols.tobytes() == reference[key].tobytes(), key


# --- inputs -------------------------------------------------------------------------------------------


def test_case_helix_errors_are_refused_but_lead_modifications_kept():
    case = PairDeviations(pinion=MemberDeviations(helix_slope=np.full(PAIR.pinion.n_teeth, 2e-6)))
    with pytest.raises(InputError, match=r"remove the case's \[errors.pinion\] \(helix_slope\)"):
        _study(deviations=case)
    st = _study(tolerance_class=0, deviations=CASE)
    assert st.evaluate(0, 1)["lste_ptp"][0] == pytest.approx(np.ptp(_reference(CASE).lste), rel=1e-9)
    assert st.inputs()["face"]["misalignment_um"] == pytest.approx(8.0)


def test_coupled_slices_lead_on_one_slice_and_robust_design_are_refused():
    with pytest.raises(
        InputError, match="coupling_length_mm = 2: a tolerance study solves the face slices uncoupled"
    ):
        _study(coupling_length=2e-3)
    spur = preset("chen-shao-2013-model-1").pair
    tilted = PairDeviations(mesh_misalignment=5e-6)
    with pytest.raises(
        InputError, match="face_slices = 1: the case's lead modifications or misalignment need"
    ):
        tolerance_study(spur, 150.0, MonteCarloSpec(tolerance_class=6), deviations=tilted, n_face_slices=1)
    with pytest.raises(InputError, match="robust relief design is implemented for spur pairs") as exc:
        RobustEvaluator(study=_study(), n_samples=4)
    assert "\n" not in str(exc.value)


def test_cli_optimize_robust_refuses_helical_pairs_at_once(capsys):
    code, out, err = run_cli(
        ["optimize", HELICAL, "--robust", "--tolerance-class", "6", "--samples", "4"], capsys
    )
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "robust relief design is implemented for spur pairs" in err


@pytest.mark.slow
def test_cli_helical_run(tmp_path, capsys):
    pytest.importorskip("distributed")
    pq = pytest.importorskip("pyarrow.parquet")
    out_dir = tmp_path / "mc"
    argv = [
        "montecarlo",
        HELICAL,
        "--samples",
        "8",
        "--tolerance-class",
        "6",
        "--workers",
        "1",
        "--span",
        SPAN,
        "--positions",
        str(POSITIONS),
        "--quiet",
        "--format",
        "json",
        "--output",
        str(out_dir),
    ]
    code, out, err = run_cli(argv, capsys)
    assert code == 0, err
    record = json.loads(out)
    assert record == json.loads((out_dir / "summary.json").read_text())
    table = pq.read_table(out_dir / "samples")
    assert table.num_rows == 8
    manifest = json.loads((out_dir / "manifest.json").read_text())
    assert manifest["inputs"]["n_face_slices"] == 30  # the default for helical pairs
    assert manifest["inputs"]["face"]["helix_drawn"] is True
    q = record["quantities"]["lste_ptp_um"]
    assert q["n"] == 8 and q["nominal"] < q["min"]
    assert (out_dir / "summary.csv").exists()
    from gearmesh.io.export_montecarlo import summary_text

    head = summary_text(record).splitlines()[:2]
    assert head[0].endswith("17 mesh periods x 16 positions x 30 face slices")
    assert " samples/s (" in head[1] and " 0 samples/s" not in head[1]  # below 10 a second: two digits
