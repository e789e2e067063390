"""The fast path against the slow reference path (gearmesh.verify.reference), and a smoke test of gearmesh.verify.bench.

The reference integrates every term with adaptive ``quad`` (epsrel 1e-10) one position at a
time and solves the load sharing by a Python loop; the fast path uses fixed-order
Gauss-Legendre quadrature, Chebyshev tables and vectorised load sharing. They must agree to
1e-6 relative (in practice 1e-9 to 1e-12 where the Gauss rule is converged).

Finding recorded here: with ``quadrature_order=16`` (the first default) the fast path was NOT
converged for Model II at the ends of the path of contact (contact at a thin tip: 0.28 mm): the
pair stiffness there was 2.3e-4 too high relative to the reference. The default is now 48
(3.6e-12 there); the cases below use the default, and Model II is also checked at order 64.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from gearmesh import MeshModel, StiffnessOptions, pair_stiffness, preset
from gearmesh.verify.bench import CASES, format_report, run_benchmarks
from gearmesh.verify.reference import (
    reference_mesh_cycle,
    reference_pair_compliances,
    reference_pair_stiffness,
)

RTOL = 1e-6
N_POSITIONS = 40
TORQUE = 150.0


def _pair(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Model II: thin tip
        return preset(name).pair


MODEL_1 = "chen-shao-2013-model-1"
MODEL_2 = "chen-shao-2013-model-2"
DEFAULT = StiffnessOptions().quadrature_order
CASES_OPTS = [
    pytest.param(MODEL_1, "generated", DEFAULT, id="model1-generated"),
    pytest.param(MODEL_1, "straight", DEFAULT, id="model1-straight"),
    pytest.param(MODEL_2, "generated", 64, id="model2-generated-order64"),
    pytest.param(MODEL_2, "straight", 64, id="model2-straight-order64"),
    pytest.param(MODEL_2, "generated", DEFAULT, id="model2-generated-default"),
    pytest.param(MODEL_2, "straight", DEFAULT, id="model2-straight-default"),
]


def _rel(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@pytest.mark.parametrize(("name", "root_model", "order"), CASES_OPTS)
def test_pair_stiffness_matches_reference(name, root_model, order):
    pair = _pair(name)
    opts = StiffnessOptions(root_model=root_model, quadrature_order=order)
    s = np.linspace(pair.path.start, pair.path.end, N_POSITIONS)
    ref = reference_pair_stiffness(pair, s, opts)
    for method in ("table", "direct"):
        fast = pair_stiffness(pair, s, opts, method=method).stiffness
        np.testing.assert_allclose(fast, ref, rtol=RTOL, atol=0.0)


@pytest.mark.parametrize(("name", "root_model", "order"), CASES_OPTS[:4])
def test_every_compliance_term_matches_reference(name, root_model, order):
    pair = _pair(name)
    opts = StiffnessOptions(root_model=root_model, quadrature_order=order)
    s = np.linspace(pair.path.start, pair.path.end, 9)
    ref = reference_pair_compliances(pair, s, opts)
    fast = pair_stiffness(pair, s, opts).compliance_breakdown()
    assert set(ref) == set(fast)
    for key, value in ref.items():
        np.testing.assert_allclose(fast[key], value, rtol=RTOL, atol=0.0, err_msg=key)


@pytest.mark.parametrize(("name", "root_model", "order"), CASES_OPTS)
def test_mesh_cycle_matches_reference(name, root_model, order):
    pair = _pair(name)
    opts = StiffnessOptions(root_model=root_model, quadrature_order=order)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = MeshModel.build(pair, N_POSITIONS, opts).solve(TORQUE)
    ref = reference_mesh_cycle(pair, TORQUE, N_POSITIONS, opts)
    np.testing.assert_array_equal(ref["pinion_angle"], res.pinion_angle)
    np.testing.assert_array_equal(ref["in_path"], res.in_path)
    np.testing.assert_array_equal(ref["pairs_in_contact"], res.pairs_in_contact)
    for key in (
        "lste",
        "mesh_stiffness",
        "tangent_stiffness",
        "pair_stiffness",
        "deflection",
        "load_sharing",
    ):
        assert _rel(getattr(res, key), ref[key]) < RTOL, key


def test_load_sharing_with_errors_matches_reference():
    """Random composite errors of a few um: contact loss and uneven sharing in the Python loop."""
    pair = _pair(MODEL_1)
    model = MeshModel.build(pair, N_POSITIONS)
    rng = np.random.default_rng(7)
    errors = rng.uniform(0.0, 20e-6, size=model.pair_stiffness.shape)
    res = model.solve(TORQUE, errors=errors)
    ref = reference_mesh_cycle(pair, TORQUE, N_POSITIONS, errors=errors)
    assert res.pairs_in_contact.min() == 1 and res.pairs_in_contact.max() == 2
    np.testing.assert_array_equal(ref["pairs_in_contact"], res.pairs_in_contact)
    for key in ("lste", "mesh_stiffness", "tangent_stiffness", "deflection", "load_sharing"):
        assert _rel(getattr(res, key), ref[key]) < RTOL, key


def test_ideal_teeth_share_by_stiffness():
    """Eq. (11-12): with no errors, K = sum K_j and Lsf_j = K_j / sum K (the reference by itself)."""
    ref = reference_mesh_cycle(_pair(MODEL_1), TORQUE, 10)
    total = ref["pair_stiffness"].sum(axis=1)
    np.testing.assert_allclose(ref["mesh_stiffness"], total, rtol=1e-13)
    np.testing.assert_allclose(ref["load_sharing"], ref["pair_stiffness"] / total[:, None], rtol=1e-13)


FAST_CASES = ["mesh_cycle_cold", "mesh_cycle_warm", "mesh_cycle_build_warm", "cracked_revolution", "reference_per_position"]


@pytest.mark.slow
def test_benchmark_harness_smoke():
    """The harness on its fast cases; the study cases (maps, sweep, reproduction) are registered too."""
    assert set(CASES) >= {*FAST_CASES, "rp_map_model1", "rp_map_model2", "harris_map", "sweep_designs", "reproduce_chen_shao_2013"}
    result = run_benchmarks(FAST_CASES, quick=True, repeats=1)
    assert result["quick"] is True
    assert set(result["cases"]) == set(FAST_CASES)
    machine = result["machine"]
    for key in ("platform", "python", "numpy", "scipy", "cpu_count", "cpu_model"):
        assert key in machine
    for name, case in result["cases"].items():
        assert len(case["times_s"]) == 1, name
        for key in ("median_s", "min_s", "max_s", "iqr_s", "per_position_s", "per_design_s"):
            assert math.isfinite(case[key]), (name, key)
        for key in ("median_s", "min_s", "max_s", "per_position_s", "per_design_s"):
            assert case[key] > 0.0, (name, key)
        assert case["work"]["positions"] > 0 and case["work"]["designs"] == 1
    assert result["cases"]["cracked_revolution"]["work"]["positions"] == 30 * 40
    assert result["cases"]["reference_per_position"]["work"]["positions"] == 20
    speedup = result["derived"]["speedup_vs_reference"]
    assert math.isfinite(speedup) and speedup > 0.0
    assert result["cases"]["reference_per_position"]["speedup_vs_reference"] == speedup
    assert {t["label"] for t in result["targets"]} >= {"warm solve < 2 ms", "cold mesh cycle < 5 ms"}
    assert all(t["pass"] in (True, False) for t in result["targets"])
    text = format_report(result)
    for name in result["cases"]:
        assert name in text
    assert "speedup_vs_reference" in text and ("PASS" in text or "FAIL" in text)


def test_benchmark_case_without_its_extra_is_skipped_saying_which(monkeypatch):
    """A case whose modules are not installed is not run; the result and the report name the extra."""
    from gearmesh.verify.bench import BenchCase

    ran = []
    case = BenchCase(
        name="needs_nothing_installed",
        description="a case needing a module that does not exist",
        setup=lambda p: {},
        run=lambda state: ran.append(1),
        requires=(("gearmesh_no_such_module", "dask"),),
    )
    monkeypatch.setitem(CASES, case.name, case)
    result = run_benchmarks([case.name], quick=True, repeats=1)
    assert ran == [] and result["cases"] == {}
    why = result["skipped"][case.name]
    assert "gearmesh_no_such_module" in why and "gearmesh[dask]" in why
    assert f"{case.name}: skipped, {why}" in format_report(result)
    assert CASES["montecarlo_local_2workers"].requires == (("distributed", "dask"),)


def test_benchmark_report_header_names_cases_run_once_without_warm_up():
    """The header's "N repeats after 1 warm-up run" is not said of a case that ran otherwise."""
    times = {"median_s": 1.0, "min_s": 1.0, "max_s": 1.0, "iqr_s": 0.0, "work": {}}
    result = {
        "repeats": 5,
        "cases": {
            "usual": {**times, "repeats": 5, "warmup_runs": 1},
            "once": {**times, "repeats": 1, "warmup_runs": 0},
        },
    }
    header = format_report(result).splitlines()[0]
    assert "once: 1 run(s), no warm-up" in header and "usual:" not in header


def test_a_refused_memory_benchmark_does_not_pass_its_target(monkeypatch):
    """sweep_memory refused up front by the budget: no peak is reported, so its target is not met."""
    import gearmesh.verify.memory as vm

    def refused(argv, **kw):
        return {"exit": 2, "peak_rss_bytes": 40 * 2**20, "wall_s": 0.4, "n_designs": 10**7, "estimate_bytes": 3 * 2**30,
                "stderr": "gearmesh: error: the sweep needs about 3 GiB\n"}

    monkeypatch.setattr(vm, "measure", refused)
    result = run_benchmarks(["sweep_memory"], quick=True, repeats=1)
    case = result["cases"]["sweep_memory"]
    assert case["peak_rss_bytes"] is None and case["designs_per_s"] is None
    target = next(t for t in result["targets"] if t["case"] == "sweep_memory")
    assert target["pass"] is None
    assert "REFUSED up front: gearmesh: error: the sweep needs about 3 GiB" in format_report(result)
