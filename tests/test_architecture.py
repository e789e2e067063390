"""The extension points of the architecture: a tooth model plugged in through the protocol, a mesh
model from a user's stiffness, the contact grid with face slices, the one load-sharing kernel."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest

from gearmesh import InputError, MeshModel, StiffnessOptions, preset
from gearmesh.deviations import MemberDeviations, PairDeviations, ProfileModification, paper_relief
from gearmesh.mesh import kernel, solve_batch, solve_load_sharing
from gearmesh.stiffness import (
    TOOTH_MODELS,
    ToothCompliance,
    hertz_stiffness,
    pair_stiffness_values,
    register_tooth_model,
    tooth_model,
)

PAIR = preset("chen-shao-2013-model-1").pair


@dataclasses.dataclass(frozen=True)
class UniformTooth:
    """A test model: every tooth has the same compliance per unit width, wherever it is loaded."""

    options: StiffnessOptions
    name: str = "uniform_test"
    per_width: float = 4e-11  # [m^2/N]

    def compliance(self, gear, roll, width, *, crack=None, face=(0.0, 1.0)):
        c = np.full(np.shape(roll), self.per_width / width)
        return ToothCompliance(tooth=c, foundation=np.zeros_like(c), terms={"uniform": c})

    def total_compliance(self, gear, roll, width, *, crack=None, face=(0.0, 1.0)):
        return self.compliance(gear, roll, width).total

    def check(self, gear, name, crack=None, max_roll=None):
        if crack is not None:
            raise InputError(f"{name}: the uniform test model has no cracks")


@pytest.fixture
def uniform():
    register_tooth_model("uniform_test", UniformTooth, replace=True)
    yield StiffnessOptions(tooth_model="uniform_test")
    TOOTH_MODELS.pop("uniform_test", None)


def test_a_plugged_in_tooth_model_solves_a_mesh_cycle(uniform):
    model = MeshModel.build(PAIR, 120, uniform)
    res = model.solve(150.0)
    w = PAIR.face_width
    k_pair = 1.0 / (2 * 4e-11 / w + 1.0 / hertz_stiffness(PAIR))  # Eq. 24 with two equal uniform teeth
    np.testing.assert_allclose(res.pair_stiffness[res.in_path], k_pair, rtol=1e-14)
    np.testing.assert_allclose(res.mesh_stiffness, k_pair * res.pairs_in_contact, rtol=1e-13)
    np.testing.assert_allclose(res.lste, res.force / (k_pair * res.pairs_in_contact), rtol=1e-13)
    assert isinstance(tooth_model(uniform), UniformTooth)
    # reliefs and the batched studies run on it too
    relief = MemberDeviations(modification=ProfileModification(tip=paper_relief(PAIR.module, 0.8, 0.6)))
    r2 = model.solve(150.0, deviations=PairDeviations(pinion=relief, gear=relief))
    assert r2.lste.mean() > res.lste.mean() and r2.pairs_in_contact.mean() < res.pairs_in_contact.mean()


def test_registry_refuses_unknown_and_non_conforming_models():
    with pytest.raises(InputError, match="tooth_model = 'nope' is not one of"):
        StiffnessOptions(tooth_model="nope")
    register_tooth_model("broken_test", lambda options: object(), replace=True)
    try:
        with pytest.raises(InputError, match="does not implement the ToothModel protocol"):
            MeshModel.build(PAIR, 10, StiffnessOptions(tooth_model="broken_test"))
    finally:
        TOOTH_MODELS.pop("broken_test", None)
    register_tooth_model("missing_test", "gearmesh_no_such_package.module:Model", replace=True)
    try:
        with pytest.raises(InputError, match="needs a package that is not installed"):
            MeshModel.build(PAIR, 10, StiffnessOptions(tooth_model="missing_test"))
    finally:
        TOOTH_MODELS.pop("missing_test", None)


def test_from_stiffness_with_the_models_own_curve_equals_build():
    built = MeshModel.build(PAIR, 80)
    given = MeshModel.from_stiffness(PAIR, lambda s: pair_stiffness_values(PAIR, s), 80)
    relief = MemberDeviations(modification=ProfileModification(tip=paper_relief(PAIR.module, 0.8, 0.6)))
    devs = PairDeviations(pinion=relief, gear=relief)
    a, b = built.solve(120.0, deviations=devs), given.solve(120.0, deviations=devs)
    for name in ("lste", "mesh_stiffness", "load_sharing", "pair_stiffness"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(a.corner_contact.approach_margin, b.corner_contact.approach_margin)


def test_from_stiffness_table_interpolates_and_checks_coverage():
    path = PAIR.path
    s = np.linspace(path.start, path.end, 5)
    k = np.array([2.0, 3.0, 3.5, 3.0, 2.0]) * 1e8
    model = MeshModel.from_stiffness(PAIR, (s, k), 200)
    res = model.solve(100.0)
    inside = model.in_path
    np.testing.assert_allclose(res.pair_stiffness[inside], np.interp(model.contact_position[inside], s, k), rtol=1e-12)
    with pytest.raises(InputError, match="covers"):
        MeshModel.from_stiffness(PAIR, (s[1:], k[1:]), 50)
    with pytest.raises(InputError, match="finite and > 0"):
        MeshModel.from_stiffness(PAIR, (s, -k), 50)


@pytest.mark.parametrize("n_slices", [2, 5, 16])
def test_spur_face_slices_change_nothing(n_slices):
    """Slices of a spur pair sit at one position with their share of the stiffness: the result is that of one spring."""
    relief = MemberDeviations(modification=ProfileModification(tip=paper_relief(PAIR.module, 0.8, 0.6)))
    devs = PairDeviations(pinion=relief, gear=relief)
    one = MeshModel.build(PAIR, 60).solve(150.0, deviations=devs)
    many = MeshModel.build(PAIR, 60, n_face_slices=n_slices).solve(150.0, deviations=devs)
    for name in ("lste", "mesh_stiffness", "tangent_stiffness", "load_sharing", "pair_stiffness"):
        np.testing.assert_allclose(getattr(many, name), getattr(one, name), rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(many.pairs_in_contact, one.pairs_in_contact)
    assert many.spring_load.shape == (60, one.n_slots, n_slices)
    np.testing.assert_allclose(many.spring_load.sum(axis=(1, 2)), many.force, rtol=1e-12)


def test_sorted_kernel_equals_pairwise_kernel(monkeypatch):
    rng = np.random.default_rng(7)
    k = rng.uniform(0, 5e8, (300, 24)) * (rng.uniform(size=(300, 24)) > 0.2)
    k[:, 0] = 3e8  # every row has a spring in the path
    e = rng.normal(0, 5e-6, (300, 24))
    f = rng.uniform(10, 5e4, 300)
    sorted_ls = solve_load_sharing(k, e, f)  # 24 springs: Newton on the breakpoints
    monkeypatch.setattr(kernel, "PAIRWISE_LIMIT", 100)
    pairwise_ls = solve_load_sharing(k, e, f)
    np.testing.assert_allclose(sorted_ls.approach, pairwise_ls.approach, rtol=1e-12)
    np.testing.assert_array_equal(sorted_ls.in_contact, pairwise_ls.in_contact)
    np.testing.assert_allclose(sorted_ls.load.sum(axis=1), f, rtol=1e-11)
    # Newton's method and the sort agree
    from gearmesh.mesh.kernel import _newton, _sorted

    act = k > 0
    e0 = e - np.min(np.where(act, e, np.inf), axis=-1, keepdims=True)
    d_newton, c_newton = _newton(k, e0, f, act)
    d_sorted, c_sorted = _sorted(k, e0, f, act)
    np.testing.assert_allclose(d_newton, d_sorted, rtol=1e-12)
    np.testing.assert_array_equal(c_newton, c_sorted)
    # the batch entry point is the same kernel
    delta, _, n = solve_batch(k, e, f)
    np.testing.assert_allclose(delta, pairwise_ls.approach, rtol=1e-12)
    np.testing.assert_array_equal(n, pairwise_ls.in_contact.sum(axis=1))


def test_fillet_spline_equals_scipys():
    from scipy.interpolate import CubicSpline as Reference

    for name in ("chen-shao-2013-model-1", "chen-shao-2013-model-2"):
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            gear = preset(name).pair.pinion
        sp = gear.fillet.spline
        x = sp.x
        y = sp(x)
        ref = Reference(x, y)
        xq = np.linspace(x[0], x[-1], 5001)
        np.testing.assert_allclose(sp(xq), ref(xq), rtol=0, atol=1e-12 * np.max(np.abs(y)))


def test_startup_imports_only_what_a_command_uses():
    """--help imports neither numpy nor matplotlib; info and mesh without --plot no matplotlib, no scipy,
    and mesh none of the studies (its memory estimate lives in gearmesh.mesh.memory)."""
    code = (
        "import sys, io, contextlib\n"
        "from gearmesh.cli import main\n"
        "argv = sys.argv[1:]\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    rc = main(argv)\n"
        "mods = sorted(m for m in ('numpy', 'matplotlib', 'scipy', 'gearmesh.studies') if m in sys.modules)\n"
        "print(rc, ','.join(mods))\n"
    )

    def imported(*argv: str) -> tuple[str, set[str]]:
        out = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, timeout=60)
        rc, _, mods = out.stdout.strip().partition(" ")
        return rc, set(filter(None, mods.split(",")))

    assert imported("--help") == ("0", set())
    rc, mods = imported("mesh", "chen-shao-2013-model-1", "--format", "json", "--positions", "40")
    assert rc == "0" and not mods & {"matplotlib", "scipy", "gearmesh.studies"}, mods
    rc, mods = imported("info", "chen-shao-2013-model-1")
    assert rc == "0" and "matplotlib" not in mods, mods
