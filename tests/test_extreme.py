"""Extreme but valid inputs run and give finite, continuous results.

* gears of 12 to 200 teeth, addendum 0.8 to 1.6, profile shift -0.5 to +0.8 (the rack's bottom
  clearance 0.25 m, the largest ISO-like cutter tip radius that fits, bore at half the root
  radius); pairs the package refuses (InputError: interference, pointed teeth) are skipped, but a
  reasonable share of the grid must be accepted;
* contact ratios from just above 1 to above 3;
* torques from 0.1 N m to 1e5 N m (far beyond corner contact), with and without tip relief;
* 10 to 10^6 positions per mesh period (10^6 once, Model I);
* spacing errors far larger than the static deflection, so that one pair carries everything.

"Finite": no NaN or inf in any result array or in the JSON. "Continuous": the stiffness of a
tooth pair is a smooth function of the contact position, so between consecutive positions its
relative change is small (< 2 % at 400 positions per period; near a pointed tip, where it falls
steeply, the change must at least halve when the positions are doubled), and the mesh stiffness
(no errors) jumps only where the theoretical path points (start, transitions, end) are crossed.

The package's design and fitted-range warnings (undercut, thin tip, Sainsot range, ISO 6336
range) are expected for such gears; they are recorded, not raised.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from gearmesh import Gear, GearPair, InputError, MeshModel, MeshResult, preset
from gearmesh.cli import main
from gearmesh.deviations import MemberDeviations, PairDeviations, ProfileModification, paper_relief
from gearmesh.geometry import max_root_radius_coefficient

M1 = "chen-shao-2013-model-1"
M2 = "chen-shao-2013-model-2"
MODULE = 2e-3
WIDTH = 20e-3


@contextmanager
def recorded() -> Iterator[list[warnings.WarningMessage]]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        yield caught


def make_gear(z: int, ha: float, x: float, alpha_deg: float = 20.0) -> Gear:
    alpha = math.radians(alpha_deg)
    hf = ha + 0.25
    rho = min(0.38, 0.9 * max_root_radius_coefficient(hf, x, alpha))
    if rho <= 0.0:
        raise InputError(f"no cutter tip radius fits ha = {ha}, x = {x}")
    rf = MODULE * z / 2 - (hf - x) * MODULE
    return Gear(
        n_teeth=z,
        module=MODULE,
        pressure_angle=alpha,
        face_width=WIDTH,
        addendum_coefficient=ha,
        dedendum_coefficient=hf,
        root_radius_coefficient=rho,
        profile_shift_coefficient=x,
        bore_radius=0.5 * rf,
    )


def make_pair(z1: int, z2: int, ha: float, x1: float, x2: float, alpha_deg: float = 20.0) -> GearPair:
    with recorded():
        return GearPair(pinion=make_gear(z1, ha, x1, alpha_deg), gear=make_gear(z2, ha, x2, alpha_deg))


def solve(pair: GearPair, n: int = 400, torque: float = 100.0, **kw) -> MeshResult:
    n_periods = kw.pop("n_periods", 1)
    deviations = kw.pop("deviations", None)
    with recorded():
        model = MeshModel.build(pair, n, n_periods=n_periods, **kw)
        return model.solve(torque, deviations=deviations)


RESULT_ARRAYS = (
    "pinion_angle",
    "contact_position",
    "pair_stiffness",
    "errors",
    "lste",
    "deflection",
    "load_sharing",
    "mesh_stiffness",
    "tangent_stiffness",
)


def _no_constant(name: str) -> float:
    raise ValueError(f"non-finite JSON constant {name}")


def _finite_float(text: str) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise ValueError(f"JSON number {text} is not finite")
    return v


def assert_finite(res: MeshResult) -> dict:
    for name in RESULT_ARRAYS:
        arr = np.asarray(getattr(res, name), dtype=float)
        assert np.all(np.isfinite(arr)), name
    assert np.all(res.mesh_stiffness > 0)
    assert np.all(res.pair_stiffness >= 0)
    if np.all(res.errors >= 0):  # material removed only: the approach is positive
        assert np.all(res.lste > 0)
    np.testing.assert_allclose(res.load_sharing.sum(axis=1), 1.0, atol=1e-9)
    assert np.all(res.load_sharing >= -1e-9) and np.all(res.load_sharing <= 1 + 1e-9)
    assert np.all(res.pairs_in_contact >= 1)
    assert np.all(np.isfinite(res.harmonics(5)))
    return json.loads(res.to_json(), parse_constant=_no_constant, parse_float=_finite_float)


def max_pair_step(res: MeshResult) -> float:
    """Largest relative change of a pair's stiffness between consecutive positions in the path."""
    k = res.pair_stiffness
    both = (k[1:] > 0) & (k[:-1] > 0)
    if not both.any():
        return 0.0
    rel = np.abs(np.diff(k, axis=0)) / np.where(both, np.maximum(k[1:], k[:-1]), 1.0)
    return float(rel[both].max())


def straddles(pair: GearPair, res: MeshResult) -> np.ndarray:
    """For each step i -> i+1: does it cross a theoretical path point (start, transition, end)?

    Slot 0 runs over u = s - s_A in [0, pb) in every mesh period; every path point maps to
    u = 0 (s_A + k pb: a pair enters) or u = frac(eps) pb (s_E - k pb: a pair leaves). A step
    that wraps from the end of a period to the next crosses u = 0. Inclusive, so a sample on
    a point counts on both sides.
    """
    path = pair.path
    pb = path.base_pitch
    u = res.contact_position[:, 0] - path.start
    a, b = u[:-1], u[1:]
    tol = 1e-9 * pb
    wrap = b < a
    out = wrap.copy()
    for e in {(p - path.start) % pb for p in path.points}:
        inside = (a - tol <= e) & (e <= b + tol)
        across = (a - tol <= e) | (e <= b + tol)
        out |= np.where(wrap, across, inside)
    return out


def check_continuity(pair: GearPair, res: MeshResult, thin_tip: bool) -> None:
    step = max_pair_step(res)
    if thin_tip:
        fine = solve(pair, 2 * res.n_positions // res.n_periods)
        assert max_pair_step(fine) < 0.7 * step + 1e-12, (step, max_pair_step(fine))
    else:
        assert step < 0.02, step
    # without errors: pairs in contact change exactly at the theoretical points, and the mesh
    # stiffness changes little between them
    cross = straddles(pair, res)
    n = res.pairs_in_contact
    changed = n[1:] != n[:-1]
    assert not np.any(changed & ~cross), np.nonzero(changed & ~cross)
    k = res.mesh_stiffness
    rel = np.abs(np.diff(k)) / np.maximum(k[1:], k[:-1])
    limit = 0.5 if thin_tip else 0.02
    assert np.all(rel[~cross] < limit), rel[~cross].max()
    frac = pair.contact_ratio % 1.0
    if min(frac, 1.0 - frac) > 2.0 * res.n_periods / res.n_positions:  # both zones hold samples
        assert changed.any()


# --- the grid of tooth counts, addenda and shifts ----------------------------------------------

TEETH = [(12, 12), (12, 40), (13, 200), (17, 17), (20, 60), (30, 30), (50, 120), (100, 100), (200, 200)]
ADDENDA = [0.8, 1.0, 1.3, 1.6]
SHIFTS = [-0.5, 0.0, 0.4, 0.8]


@pytest.mark.slow
def test_grid_of_extreme_gears_runs_finite_and_continuous():
    accepted, refused, failures = [], [], []
    small_teeth_accepted = 0
    for z1, z2 in TEETH:
        for ha in ADDENDA:
            for x in SHIFTS:
                x2 = 0.0 if z2 >= 40 else x  # small pinions need the shift, large gears do not
                try:
                    pair = make_pair(z1, z2, ha, x, x2)
                    res = solve(pair)
                except InputError as exc:
                    refused.append(((z1, z2, ha, x), str(exc)))
                    continue
                accepted.append((z1, z2, ha, x, pair.contact_ratio))
                small_teeth_accepted += z1 <= 13
                thin = any(m.tip_thickness < 0.2 * m.module for m in (pair.pinion, pair.gear))
                try:
                    assert_finite(res)
                    check_continuity(pair, res, thin)
                except AssertionError as exc:
                    failures.append(((z1, z2, ha, x), str(exc)[:200]))
    total = len(accepted) + len(refused)
    assert not failures, failures
    assert len(accepted) >= 0.35 * total, (len(accepted), total, refused[:5])
    assert small_teeth_accepted >= 4  # 12 and 13 teeth run with positive profile shift
    eps = [a[-1] for a in accepted]
    assert min(eps) < 1.2 and max(eps) > 2.9
    # refusals are one-line messages naming the cause
    for _, message in refused:
        assert "\n" not in message and len(message) > 10


def test_positive_shift_rescues_small_pinion():
    """12 teeth interfere (or undercut) unshifted and run with x = +0.4 and +0.8."""
    outcomes = {}
    for x in (0.0, 0.4, 0.8):
        try:
            pair = make_pair(12, 12, 1.0, x, x)
            outcomes[x] = pair.contact_ratio
            assert_finite(solve(pair))
        except InputError:
            outcomes[x] = None
    assert outcomes[0.4] is not None and outcomes[0.8] is not None
    assert outcomes[0.0] is None or make_pair(12, 12, 1.0, 0.0, 0.0).pinion.undercut


@settings(
    max_examples=int(os.environ.get("GEARMESH_EXTREME_EXAMPLES", "60")),
    deadline=None,
    database=None,
    derandomize=not os.environ.get("GEARMESH_FUZZ_RANDOM"),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(
    z1=st.integers(12, 200),
    z2=st.integers(12, 200),
    ha=st.floats(0.8, 1.6),
    x1=st.floats(-0.5, 0.8),
    x2=st.floats(-0.5, 0.8),
    alpha=st.sampled_from([14.5, 15.0, 20.0, 25.0]),
)
@pytest.mark.slow
def test_random_extreme_gears(z1, z2, ha, x1, x2, alpha):
    try:
        pair = make_pair(z1, z2, ha, x1, x2, alpha)
        res = solve(pair)
    except InputError:
        assume(False)
        return
    thin = any(m.tip_thickness < 0.2 * m.module for m in (pair.pinion, pair.gear))
    assert_finite(res)
    check_continuity(pair, res, thin)


# --- contact ratios -----------------------------------------------------------------------------


def test_contact_ratio_above_three():
    pair = make_pair(200, 200, 1.6, 0.0, 0.0, alpha_deg=14.5)
    eps = pair.contact_ratio
    assert eps > 3.0
    res = solve(pair)
    assert_finite(res)
    check_continuity(pair, res, thin_tip=False)
    # between floor(eps) and ceil(eps) pairs carry, in the shares of the fractional part
    n = res.pairs_in_contact
    lo = math.floor(eps)
    assert set(np.unique(n)) == {lo, lo + 1}
    assert np.mean(n == lo + 1) == pytest.approx(eps - lo, abs=2 / res.n_positions)
    assert res.n_slots == lo + 1


def test_contact_ratio_just_above_one():
    # the addendum is lowered until the contact ratio is just above 1
    best = None
    for ha in np.linspace(0.6, 1.0, 81):
        try:
            pair = make_pair(20, 20, float(ha), 0.0, 0.0, alpha_deg=25.0)
        except InputError:
            continue
        if pair.contact_ratio > 1.0:
            best = pair
            break
    assert best is not None
    eps = best.contact_ratio
    assert 1.0 < eps < 1.03
    res = solve(best)
    assert_finite(res)
    check_continuity(best, res, thin_tip=False)
    n = res.pairs_in_contact
    assert np.mean(n == 2) == pytest.approx(eps - 1, abs=2 / res.n_positions)


def test_contact_ratio_below_one_is_refused():
    with pytest.raises(InputError, match="contact ratio"), recorded():
        make_pair(20, 20, 0.6, 0.0, 0.0, alpha_deg=25.0)


def test_contact_ratio_above_three_through_the_cli(tmp_path, capsys):
    text = f"""
name = "eps-above-3"
[pair]
module_mm = 2.0
pressure_angle_deg = 14.5
face_width_mm = 20.0
[pinion]
teeth = 200
addendum_coefficient = 1.6
dedendum_coefficient = 1.85
root_radius_coefficient = {make_gear(200, 1.6, 0.0, 14.5).root_radius_coefficient!r}
bore_radius_mm = 100.0
[gear]
teeth = 200
addendum_coefficient = 1.6
dedendum_coefficient = 1.85
root_radius_coefficient = {make_gear(200, 1.6, 0.0, 14.5).root_radius_coefficient!r}
bore_radius_mm = 100.0
[load]
torque_Nm = 1000.0
"""
    path = tmp_path / "eps3.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "eps3.json"
    assert main(["mesh", str(path), "--positions", "64", "--format", "json", "--output", str(out)]) == 0
    err = capsys.readouterr().err
    assert f"gearmesh: wrote {out}" in err
    d = json.loads(out.read_text(), parse_constant=_no_constant, parse_float=_finite_float)
    assert max(d["pairs_in_contact"]) == 4 and min(d["pairs_in_contact"]) == 3
    assert main(["info", str(path), "--json"]) == 0
    info = json.loads(capsys.readouterr().out, parse_constant=_no_constant, parse_float=_finite_float)
    assert info["contact_ratio"] > 3.0


# --- torques --------------------------------------------------------------------------------------

TORQUES = [0.1, 1.0, 10.0, 150.0, 1e3, 1e4, 1e5]


def relief_devs(pair: GearPair, cn: float = 0.8, ln: float = 0.6) -> PairDeviations:
    member = MemberDeviations(modification=ProfileModification(tip=paper_relief(pair.module, cn, ln)))
    return PairDeviations(pinion=member, gear=member)


@pytest.mark.parametrize("name", [M1, M2])
def test_torque_range_ideal_teeth_is_linear(name):
    pair = preset(name).pair
    with recorded():
        model = MeshModel.build(pair, 200)
    results = [model.solve(t) for t in TORQUES]
    for t, res in zip(TORQUES, results, strict=True):
        assert_finite(res)
        # ideal teeth: stiffness independent of load, LSTE proportional to it
        np.testing.assert_allclose(res.mesh_stiffness, results[0].mesh_stiffness, rtol=1e-12)
        np.testing.assert_allclose(res.lste, results[0].lste * t / TORQUES[0], rtol=1e-12)


@pytest.mark.parametrize("name", [M1, M2])
def test_torque_range_with_tip_relief(name):
    pair = preset(name).pair
    devs = relief_devs(pair)
    with recorded():
        model = MeshModel.build(pair, 200)
        ideal = model.solve(150.0)
        results = [model.solve(t, deviations=devs) for t in TORQUES]
    for res in results:
        assert_finite(res)
    # the approach rises with the load at every position; the secant mesh stiffness never falls
    for a, b in itertools.pairwise(results):
        assert np.all(b.lste > a.lste)
        assert np.all(b.mesh_stiffness >= a.mesh_stiffness * (1 - 1e-12))
    light, heavy = results[0], results[-1]
    # light load: the relieved teeth do not touch, so fewer pairs share than in the ideal mesh
    assert light.pairs_in_contact.mean() < ideal.pairs_in_contact.mean()
    assert not light.corner_contact.approach and not light.corner_contact.recess
    # far beyond corner contact: every pair in the path is loaded and the mesh approaches the ideal
    np.testing.assert_array_equal(heavy.pairs_in_contact, ideal.pairs_in_contact)
    assert heavy.corner_contact.approach or heavy.corner_contact.recess
    np.testing.assert_allclose(heavy.tangent_stiffness, ideal.mesh_stiffness, rtol=1e-12)
    assert np.all(heavy.mesh_stiffness <= ideal.mesh_stiffness * (1 + 1e-12))
    assert heavy.mesh_stiffness.mean() > 0.95 * ideal.mesh_stiffness.mean()


def test_torque_extremes_through_the_cli(capsys):
    for t in ("0.1", "1e5"):
        for relief in ([], ["--tip-relief", "0.8,0.6"]):
            assert main(["mesh", M1, "--positions", "50", "--torque-Nm", t, "--format", "json", *relief]) == 0
            out, err = capsys.readouterr()
            d = json.loads(out, parse_constant=_no_constant, parse_float=_finite_float)
            assert d["torque_Nm"] == float(t)
            assert all(line.startswith("gearmesh: warning: ") for line in err.splitlines())


# --- positions --------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", [M1, M2])
@pytest.mark.parametrize("n", [10, 11, 37, 400, 4096])
def test_positions_converge(name, n):
    pair = preset(name).pair
    res = solve(pair, n, 150.0)
    assert_finite(res)
    assert res.n_positions == n
    eps = pair.contact_ratio
    lo = math.floor(eps)
    # the share of positions with floor(eps) + 1 pairs is the fractional contact ratio
    assert np.mean(res.pairs_in_contact == lo + 1) == pytest.approx(eps - lo, abs=1.0 / n + 1e-12)
    ref = solve(pair, 32 * n, 150.0)  # nested samples: every coarse position is among them
    assert res.mesh_stiffness.mean() == pytest.approx(ref.mesh_stiffness.mean(), rel=2.0 / n)
    assert ref.mesh_stiffness.min() <= res.mesh_stiffness.min() * (1 + 1e-9)
    assert ref.mesh_stiffness.max() >= res.mesh_stiffness.max() * (1 - 1e-9)


@pytest.mark.slow
def test_one_million_positions():
    pair = preset(M1).pair
    res = solve(pair, 1_000_000, 150.0)
    assert res.n_positions == 1_000_000
    for name in RESULT_ARRAYS:
        assert np.all(np.isfinite(getattr(res, name))), name
    eps = pair.contact_ratio
    assert np.mean(res.pairs_in_contact == 2) == pytest.approx(eps - 1, abs=2e-6)
    assert max_pair_step(res) < 1e-5
    check_continuity(pair, res, thin_tip=False)
    h = res.harmonics(10)
    assert np.all(np.isfinite(h)) and h[0] > 0
    coarse = solve(pair, 400, 150.0)
    assert res.mesh_stiffness.mean() == pytest.approx(coarse.mesh_stiffness.mean(), rel=5e-3)


# --- spacing errors that leave one pair carrying ------------------------------------------------------


@pytest.mark.parametrize("name", [M1, M2])
@pytest.mark.parametrize("torque", [1.0, 150.0, 1e3])  # 10x the deflection stays within the +-10 mm bound
def test_protruding_tooth_carries_everything(name, torque):
    pair = preset(name).pair
    z1 = pair.pinion.n_teeth
    ideal = solve(pair, 40, torque, n_periods=z1)
    single = ideal.force / ideal.pair_stiffness[ideal.in_path].min()  # deflection of one pair alone
    proud = 10.0 * single  # tooth 5 stands proud by ten times that
    pos = np.zeros(z1)
    pos[4] = -proud
    devs = PairDeviations(pinion=MemberDeviations(position=pos))
    res = solve(pair, 40, torque, n_periods=z1, deviations=devs)
    assert_finite(res)
    carrying = (res.pinion_tooth == 5) & res.in_path
    rows = carrying.any(axis=1)
    assert rows.sum() > 0
    np.testing.assert_allclose(res.load_sharing[carrying], 1.0, atol=1e-12)
    assert np.all(res.pairs_in_contact[rows] == 1)
    # mesh stiffness there is the stiffness of that one pair; LSTE = F/K - proud
    k = np.where(carrying, res.pair_stiffness, 0.0).sum(axis=1)
    np.testing.assert_allclose(res.mesh_stiffness[rows], k[rows], rtol=1e-9)
    np.testing.assert_allclose(res.lste[rows], res.force / k[rows] - proud, rtol=1e-9, atol=1e-15)
    # elsewhere the ideal mesh
    np.testing.assert_allclose(res.mesh_stiffness[~rows], ideal.mesh_stiffness[~rows], rtol=1e-9)


@pytest.mark.parametrize("name", [M1, M2])
def test_retracted_tooth_carries_only_alone(name):
    pair = preset(name).pair
    z1 = pair.pinion.n_teeth
    pos = np.zeros(z1)
    pos[9] = 200e-6  # tooth 10 retracted by 200 um
    devs = PairDeviations(pinion=MemberDeviations(position=pos))
    res = solve(pair, 40, 150.0, n_periods=z1, deviations=devs)
    assert_finite(res)
    mine = (res.pinion_tooth == 10) & res.in_path
    others = res.in_path & ~mine
    alone = mine.any(axis=1) & ~others.any(axis=1)
    shared = mine.any(axis=1) & others.any(axis=1)
    assert shared.any()
    np.testing.assert_allclose(res.load_sharing[mine & shared[:, None]], 0.0, atol=1e-15)
    if alone.any():  # single contact (Model I): the retracted pair must take the whole load
        np.testing.assert_allclose(res.load_sharing[mine & alone[:, None]], 1.0, atol=1e-12)
        assert np.all(res.lste[alone] > 200e-6)
    else:  # Model II always has another pair in the path: the LSTE never sees the 200 um
        assert np.all(res.lste < 200e-6)


def test_light_load_one_pair_of_many():
    """Random spacing errors of +-20 um and 0.1 N m: at every position exactly one pair carries."""
    pair = preset(M2).pair
    z1 = pair.pinion.n_teeth
    rng = np.random.default_rng(7)
    pos = rng.uniform(-20e-6, 20e-6, z1)
    devs = PairDeviations(pinion=MemberDeviations(position=pos))
    res = solve(pair, 40, 0.1, n_periods=z1, deviations=devs)
    assert_finite(res)
    assert np.all(res.pairs_in_contact == 1)
    assert np.all(res.load_sharing.max(axis=1) == pytest.approx(1.0, abs=1e-12))
    heavy = solve(pair, 40, 1e5, n_periods=z1, deviations=devs)
    assert_finite(heavy)
    assert heavy.pairs_in_contact.mean() > 2.0


def test_large_errors_through_the_cli(tmp_path, capsys):
    pos = ", ".join(["0.0"] * 4 + ["-1000.0"] + ["0.0"] * 25)
    path = tmp_path / "proud.toml"
    path.write_text(f'preset = "{M1}"\n[errors.pinion]\nposition_um = [{pos}]\n', encoding="utf-8")
    out = tmp_path / "proud.json"
    code = main(
        ["mesh", str(path), "--revolution", "--positions", "20", "--format", "json", "--output", str(out)]
    )
    assert code == 0
    capsys.readouterr()
    d = json.loads(Path(out).read_text(), parse_constant=_no_constant, parse_float=_finite_float)
    assert d["n_positions"] == 20 * 30
    assert min(d["lste_um"]) < -900.0  # the proud tooth: LSTE = F/K - 1000 um


# --- legal but flagged designs: a warning, and the result is still computed ------------------------


def _bore_pair(bore_mm: float, z: int = 30, x: float = 0.0) -> GearPair:
    g = Gear(
        n_teeth=z, module=MODULE, face_width=WIDTH, bore_radius=bore_mm * 1e-3, profile_shift_coefficient=x
    )
    return GearPair(pinion=g, gear=g)


WARNING_CASES = {
    "undercut": (lambda: GearPair(pinion=make_gear(16, 1.0, 0.0), gear=make_gear(16, 0.8, 0.0)), "undercut"),
    "thin-tip": (lambda: GearPair(pinion=preset(M2).pair.pinion, gear=preset(M2).pair.gear), "tip thickness"),
    "sainsot-hf-high": (lambda: _bore_pair(2.0), "hf = root_radius / bore_radius"),
    "sainsot-hf-low": (lambda: _bore_pair(26.0), "hf = root_radius / bore_radius"),
    "sainsot-theta": (lambda: _bore_pair(5.0, z=12, x=0.5), "theta_f"),
    "iso6336-shift": (
        lambda: GearPair(pinion=make_gear(100, 1.0, -0.3), gear=make_gear(100, 1.0, -0.3)),
        "x1 + x2",
    ),
}


@pytest.mark.parametrize("case", sorted(WARNING_CASES))
def test_flagged_designs_warn_and_compute(case):
    from gearmesh import GearmeshWarning, iso6336_stiffness

    build, fragment = WARNING_CASES[case]
    with recorded() as caught:
        pair = build()
        res = MeshModel.build(pair, 100).solve(150.0)
        iso = iso6336_stiffness(pair, 150.0)
    messages = [str(w.message) for w in caught if issubclass(w.category, GearmeshWarning)]
    assert any(fragment in m for m in messages), messages
    assert_finite(res)
    assert math.isfinite(iso.c_prime_N_per_mm_um) and iso.c_prime_N_per_mm_um > 0
    # fitted-range warnings are RangeWarnings, design warnings plain GearmeshWarnings
    from gearmesh import RangeWarning

    kinds = {w.category for w in caught if fragment in str(w.message)}
    assert kinds == ({RangeWarning} if case.startswith(("sainsot", "iso")) else {GearmeshWarning})


def test_flagged_design_through_the_cli(tmp_path, capsys):
    path = tmp_path / "bore.toml"
    path.write_text(f'preset = "{M1}"\n[pinion]\nbore_radius_mm = 2.0\n', encoding="utf-8")
    assert main(["info", str(path), "--json"]) == 0
    out, err = capsys.readouterr()
    json.loads(out, parse_constant=_no_constant, parse_float=_finite_float)
    lines = err.splitlines()
    assert any(line.startswith("gearmesh: warning: pinion: hf = root_radius / bore_radius") for line in lines)
    assert all(line.startswith("gearmesh: warning: ") for line in lines)


def test_continuity_check_detects_a_jump():
    """The continuity check can fail: a 5 % step in one pair's stiffness mid-path is caught."""
    import dataclasses

    pair = preset(M1).pair
    res = solve(pair)
    check_continuity(pair, res, thin_tip=False)
    k = np.array(res.pair_stiffness)
    rows = np.nonzero(k[:, 0] > 0)[0]
    k[rows[len(rows) // 2] :, 0] *= 1.05
    bad = dataclasses.replace(res, pair_stiffness=k, mesh_stiffness=k.sum(axis=1))
    with pytest.raises(AssertionError):
        check_continuity(pair, bad, thin_tip=False)
    # a change in the number of pairs away from the path points is caught too
    n = np.array(res.pairs_in_contact)
    n[5] += 1
    with pytest.raises(AssertionError):
        check_continuity(pair, dataclasses.replace(res, pairs_in_contact=n), thin_tip=False)
