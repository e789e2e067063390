"""Property tests (hypothesis) of load sharing, mesh stiffness and LSTE over many valid gear pairs.

The references are the closed forms of Chen & Shao (2013): Eq. 11-12 without errors, Eq. 21-22
and 26 with errors, and the physics of the problem (force balance, complementarity of contact,
periodicity of one mesh period, symmetry of identical members, linearity in the load).
Gears: 17..120 teeth, module 1..6 mm, 20 or 25 deg, addendum 0.8..1.3 with the rack's bottom
clearance 0.25 m, profile shift -0.3..0.6, face width 5..60 mm, bore 0.2..0.6 of the root
radius. Pairs the package refuses (interference, pointed teeth) are skipped with ``assume``;
its design and fitted-range warnings are silenced during construction and analysis.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from gearmesh import Gear, GearPair, InputError, MeshModel, pair_stiffness, solve_load_sharing
from gearmesh.geometry import max_root_radius_coefficient

SETTINGS = settings(
    max_examples=150,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
N_POS = 48  # positions per mesh period


# --- strategies --------------------------------------------------------------------------------


@st.composite
def gear_params(draw, module: float, pressure_angle: float) -> dict:
    z = draw(st.integers(17, 120))
    ha = draw(st.floats(0.8, 1.3))
    x = draw(st.floats(-0.3, 0.6))
    hf = ha + 0.25
    rho = min(0.38, 0.9 * max_root_radius_coefficient(hf, x, pressure_angle))
    assume(rho > 0.05)
    root_radius = module * z / 2 - (hf - x) * module
    return {
        "n_teeth": z,
        "module": module,
        "pressure_angle": pressure_angle,
        "face_width": draw(st.floats(5.0, 60.0)) * 1e-3,
        "addendum_coefficient": ha,
        "dedendum_coefficient": hf,
        "root_radius_coefficient": rho,
        "profile_shift_coefficient": x,
        "bore_radius": draw(st.floats(0.2, 0.6)) * root_radius,
    }


def _quiet_pair(p1: dict, p2: dict | None) -> GearPair:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            g1 = Gear(**p1)
            g2 = g1 if p2 is None else Gear(**p2)
            return GearPair(pinion=g1, gear=g2)
        except InputError:
            assume(False)
            raise  # unreachable


@st.composite
def gear_pairs(draw, identical: bool = False) -> GearPair:
    module = draw(st.floats(1.0, 6.0)) * 1e-3
    alpha = math.radians(draw(st.sampled_from([20.0, 25.0])))
    p1 = draw(gear_params(module, alpha))
    p2 = None if identical else draw(gear_params(module, alpha))
    return _quiet_pair(p1, p2)


torques = st.floats(1.0, 2000.0)  # [N m]
seeds = st.integers(0, 2**32 - 1)


def quiet_build(pair: GearPair, n_positions: int = N_POS, **kw) -> MeshModel:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return MeshModel.build(pair, n_positions, **kw)


def random_errors(model: MeshModel, torque: float, seed: int, scale: float) -> np.ndarray:
    """Errors per pair and position up to ``scale`` times the static deflection, [m]."""
    rng = np.random.default_rng(seed)
    force = torque / model.pair.pinion.base_radius
    k = model.pair_stiffness
    delta0 = force / k.sum(axis=1).min()
    return rng.uniform(0.0, scale * delta0, size=k.shape)


# --- without errors: Eq. 11-12 -----------------------------------------------------------------


@SETTINGS
@given(pair=gear_pairs(), torque=torques)
@pytest.mark.slow
def test_no_errors_closed_forms(pair, torque):
    res = quiet_build(pair).solve(torque)
    k = res.pair_stiffness
    in_path = res.in_path
    assert np.all(k[in_path] > 0) and np.all(k[~in_path] == 0)
    total = np.where(in_path, k, 0.0).sum(axis=1)
    # Eq. 11 and the tangent stiffness coincide
    np.testing.assert_allclose(res.mesh_stiffness, total, rtol=1e-12)
    np.testing.assert_allclose(res.tangent_stiffness, total, rtol=1e-12)
    # Eq. 12
    np.testing.assert_allclose(
        res.load_sharing, np.where(in_path, k, 0.0) / total[:, None], rtol=1e-12, atol=1e-15
    )
    np.testing.assert_allclose(res.load_sharing.sum(axis=1), 1.0, rtol=0, atol=1e-12)
    # force balance, equal deflection of every pair in contact, LSTE = F / K
    assert res.force == pytest.approx(torque / pair.pinion.base_radius, rel=1e-15)
    np.testing.assert_allclose((k * res.deflection).sum(axis=1), res.force, rtol=1e-12)
    np.testing.assert_allclose(res.lste, res.force / total, rtol=1e-12)
    np.testing.assert_allclose(
        np.where(in_path, res.deflection, res.lste[:, None]), res.lste[:, None] * np.ones_like(k), rtol=1e-12
    )
    assert np.all(res.deflection[~in_path] == 0)
    assert np.array_equal(res.in_contact, in_path)


@SETTINGS
@given(pair=gear_pairs(), torque=torques)
@pytest.mark.slow
def test_contact_ratio_and_pairs_in_contact(pair, torque):
    path = pair.path
    eps = pair.contact_ratio
    assert eps > 1.0
    assert eps == pytest.approx((path.end - path.start) / pair.base_pitch, rel=1e-12)
    assert path.start < path.end <= pair.line_of_action_length
    assert path.start >= 0.0
    res = quiet_build(pair).solve(torque)
    assert res.n_slots == math.floor(eps) + 1
    n = res.pairs_in_contact
    assert set(np.unique(n)) <= {math.floor(eps), math.ceil(eps)}
    # over a period the count is floor(eps) + 1 for a fraction (eps - floor(eps)) of the time
    frac_high = np.mean(n == math.ceil(eps))
    assert frac_high == pytest.approx(eps - math.floor(eps), abs=1.0 / N_POS + 1e-9)
    # every contact point lies on the path
    s = res.contact_position[res.in_path]
    assert np.all(s >= path.start - 1e-12) and np.all(s <= path.end + 1e-12)


# --- with errors: Eq. 21, 22, 26 ---------------------------------------------------------------


@SETTINGS
@given(pair=gear_pairs(), torque=torques, seed=seeds, scale=st.floats(0.0, 3.0))
@pytest.mark.slow
def test_errors_closed_forms(pair, torque, seed, scale):
    model = quiet_build(pair)
    e = random_errors(model, torque, seed, scale)
    res = model.solve(torque, errors=e)
    k, f = res.pair_stiffness, res.force
    np.testing.assert_array_equal(res.errors, e)
    np.testing.assert_allclose(res.load_sharing.sum(axis=1), 1.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose((k * res.deflection).sum(axis=1), f, rtol=1e-12)
    for p in range(res.n_positions):
        c = res.in_contact[p]
        assert c.any()
        ec = e[p, c]
        kc = k[p, c]
        i = np.flatnonzero(c)[np.argmin(ec)]  # most deflected pair: smallest error in contact
        ei = e[p, i]
        assert res.deflection[p, i] == pytest.approx(res.deflection[p].max(), rel=1e-14)
        corr = 1.0 + np.sum(kc * (ec - ei)) / f
        # Eq. 21
        assert res.mesh_stiffness[p] == pytest.approx(kc.sum() / corr, rel=1e-9)
        # Eq. 22
        assert res.load_sharing[p, i] == pytest.approx(k[p, i] / kc.sum() * corr, rel=1e-9)
        # Eq. 26
        assert res.lste[p] == pytest.approx(f / res.mesh_stiffness[p] + ei, rel=1e-9)
        # tangent stiffness: sum over the pairs in contact only
        assert res.tangent_stiffness[p] == pytest.approx(kc.sum(), rel=1e-12)
        assert res.pairs_in_contact[p] == c.sum()


@SETTINGS
@given(pair=gear_pairs(), torque=torques, seed=seeds, scale=st.floats(0.0, 3.0))
@pytest.mark.slow
def test_errors_complementarity_and_bounds(pair, torque, seed, scale):
    model = quiet_build(pair)
    e = random_errors(model, torque, seed, scale)
    res = model.solve(torque, errors=e)
    ref = model.solve(torque)
    k = res.pair_stiffness
    gap = res.lste[:, None] - e  # approach minus error: > 0 loads the pair
    active = res.in_path
    out = active & ~res.in_contact
    assert np.all(res.deflection[out] == 0)
    assert np.all(gap[out] <= 0)
    assert np.all(gap[res.in_contact] > 0)
    assert not np.any(res.in_contact & ~active)
    # the deflections are the gaps where positive: Sum K_j max(delta - e_j, 0) = F
    np.testing.assert_allclose(
        res.deflection, np.where(active, np.maximum(gap, 0.0), 0.0), rtol=1e-12, atol=1e-20
    )
    np.testing.assert_allclose(
        (k * np.where(active, np.maximum(gap, 0.0), 0.0)).sum(axis=1), res.force, rtol=1e-10
    )
    # load sharing factors are in [0, 1]; the secant stiffness never exceeds the tangent one,
    # and errors never stiffen the mesh
    assert np.all(res.load_sharing >= 0) and np.all(res.load_sharing <= 1 + 1e-12)
    assert np.all(res.mesh_stiffness <= res.tangent_stiffness * (1 + 1e-12))
    assert np.all(res.mesh_stiffness <= ref.mesh_stiffness * (1 + 1e-12))
    assert np.all(res.pairs_in_contact >= 1)
    assert np.all(res.pairs_in_contact <= ref.pairs_in_contact)


@SETTINGS
@given(
    pair=gear_pairs(), torque=torques, seed=seeds, scale=st.floats(0.0, 3.0), offset=st.floats(-50e-6, 50e-6)
)
@pytest.mark.slow
def test_only_error_differences_matter(pair, torque, seed, scale, offset):
    model = quiet_build(pair, 16)
    e = random_errors(model, torque, seed, scale)
    a = model.solve(torque, errors=e)
    b = model.solve(torque, errors=e + offset)
    np.testing.assert_allclose(b.load_sharing, a.load_sharing, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(b.mesh_stiffness, a.mesh_stiffness, rtol=1e-7)
    np.testing.assert_allclose(b.lste - offset, a.lste, rtol=0, atol=1e-9 * np.abs(a.lste).max() + 1e-15)
    np.testing.assert_array_equal(b.in_contact, a.in_contact)


# --- the solver on its own ---------------------------------------------------------------------


@st.composite
def load_sharing_problems(draw):
    rows = draw(st.integers(1, 30))
    cols = draw(st.integers(1, 5))
    rng = np.random.default_rng(draw(seeds))
    k = rng.uniform(1e8, 1e9, size=(rows, cols))
    k[rng.random((rows, cols)) < 0.3] = 0.0
    k[np.arange(rows), rng.integers(0, cols, rows)] = rng.uniform(1e8, 1e9, rows)  # one pair at least
    e = rng.uniform(-1, 1, size=(rows, cols)) * draw(st.floats(0.0, 1e-4))
    f = rng.uniform(10.0, 1e5, size=rows)
    return k, e, f


def _bisect_approach(k: np.ndarray, e: np.ndarray, f: float) -> float:
    """Independent root of Sum_j K_j max(delta - e_j, 0) = F by bisection."""
    on = k > 0
    lo = e[on].min()  # no load at all
    hi = e[on].max() + f / k[on].sum()  # every pair loaded, carrying at least F
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if np.sum(k[on] * np.maximum(mid - e[on], 0.0)) < f:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@SETTINGS
@given(problem=load_sharing_problems())
@pytest.mark.slow
def test_solve_load_sharing_against_bisection(problem):
    k, e, f = problem
    ls = solve_load_sharing(k, e, f)
    for r in range(k.shape[0]):
        ref = _bisect_approach(k[r], e[r], f[r])
        assert ls.approach[r] == pytest.approx(ref, rel=1e-9, abs=1e-15)
    np.testing.assert_allclose(ls.load.sum(axis=1), f, rtol=1e-10)
    np.testing.assert_allclose((ls.load / f[:, None]).sum(axis=1), 1.0, rtol=0, atol=1e-10)
    assert np.all(ls.deflection[k == 0] == 0) and not np.any(ls.in_contact[k == 0])
    np.testing.assert_array_equal(ls.in_contact, ls.deflection > 0)
    # scalar force broadcasts like a constant array
    ls1 = solve_load_sharing(k, e, float(f[0]))
    ls2 = solve_load_sharing(k, e, np.full(k.shape[0], f[0]))
    np.testing.assert_array_equal(ls1.approach, ls2.approach)


# --- periodicity and symmetry ------------------------------------------------------------------


@SETTINGS
@given(pair=gear_pairs(), torque=torques, seed=seeds, scale=st.floats(0.0, 2.0))
@pytest.mark.slow
def test_periodic_over_mesh_period(pair, torque, seed, scale):
    n = 32
    model = quiet_build(pair, n, n_periods=2)
    assert model.pinion_angle.shape == (2 * n,)
    np.testing.assert_allclose(model.pinion_angle[n:] - model.pinion_angle[:n], pair.mesh_period, rtol=1e-12)
    first = quiet_build(pair, n)
    np.testing.assert_allclose(model.pair_stiffness[:n], first.pair_stiffness, rtol=1e-13)
    half = random_errors(first, torque, seed, scale)
    for errors in (None, np.concatenate([half, half])):
        res = model.solve(torque, errors=errors)
        a, b = slice(0, n), slice(n, 2 * n)
        np.testing.assert_array_equal(res.in_path[a], res.in_path[b])
        np.testing.assert_allclose(res.contact_position[a], res.contact_position[b], rtol=1e-9)
        np.testing.assert_allclose(res.pair_stiffness[a], res.pair_stiffness[b], rtol=1e-9)
        np.testing.assert_allclose(res.mesh_stiffness[a], res.mesh_stiffness[b], rtol=1e-9)
        np.testing.assert_allclose(res.lste[a], res.lste[b], rtol=1e-9)
        np.testing.assert_allclose(res.load_sharing[a], res.load_sharing[b], rtol=1e-9, atol=1e-12)
        np.testing.assert_array_equal(res.pairs_in_contact[a], res.pairs_in_contact[b])


@SETTINGS
@given(pair=gear_pairs(identical=True), u=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20))
def test_identical_members_symmetric_pair_stiffness(pair, u):
    assert pair.pinion == pair.gear
    path = pair.path
    t1t2 = pair.line_of_action_length
    # identical members: the path is centred on the line of action
    assert path.start + path.end == pytest.approx(t1t2, rel=1e-12)
    s = path.start + np.asarray(u) * (path.end - path.start)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        k = pair_stiffness(pair, s).stiffness
        k_mirror = pair_stiffness(pair, t1t2 - s).stiffness
        k_direct = pair_stiffness(pair, t1t2 - s, method="direct").stiffness
        mid = pair_stiffness(pair, t1t2 / 2 + np.array([-1e-4, 1e-4]) * pair.base_pitch).stiffness
    assert np.all(k > 0)
    np.testing.assert_allclose(k_mirror, k, rtol=1e-10)
    np.testing.assert_allclose(k_direct, k, rtol=1e-9)
    assert mid[0] == pytest.approx(mid[1], rel=1e-10)


# --- load dependence ---------------------------------------------------------------------------


@SETTINGS
@given(
    pair=gear_pairs(),
    torque=torques,
    factor=st.floats(1.01, 10.0),
    seed=seeds,
    scale=st.floats(0.0, 3.0),
)
@pytest.mark.slow
def test_load_dependence(pair, torque, factor, seed, scale):
    model = quiet_build(pair, 32)
    low, high = model.solve(torque), model.solve(torque * factor)
    # without errors: stiffness independent of the load, LSTE proportional to it
    np.testing.assert_allclose(high.mesh_stiffness, low.mesh_stiffness, rtol=1e-12)
    np.testing.assert_allclose(high.load_sharing, low.load_sharing, rtol=1e-12, atol=1e-15)
    assert np.all(high.lste > low.lste)
    np.testing.assert_allclose(high.lste, factor * low.lste, rtol=1e-12)
    # with errors: LSTE still grows strictly, contacts only close, the mesh stiffens or stays
    e = random_errors(model, torque, seed, scale)
    low_e, high_e = model.solve(torque, errors=e), model.solve(torque * factor, errors=e)
    assert np.all(high_e.lste > low_e.lste)
    assert np.all(high_e.in_contact >= low_e.in_contact)
    assert np.all(high_e.mesh_stiffness >= low_e.mesh_stiffness * (1 - 1e-12))
