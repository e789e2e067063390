"""Helical gears: ISO 21771 geometry, the ISO/TR 6336-30 example, slicing with staggered contact
lines, lead deviations, misalignment and the face load factor."""

from __future__ import annotations

import dataclasses
import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from gearmesh import GearPair, InputError, MeshModel, preset
from gearmesh.cli import main
from gearmesh.deviations import (
    LeadModification,
    MemberDeviations,
    PairDeviations,
    ProfileModification,
    paper_relief,
)
from gearmesh.mesh import analyse
from gearmesh.stiffness import face_load_factor_method_c, iso6336_stiffness

GOLDEN = Path(__file__).parent / "golden"
# the ISO/TR pinion's root half angle lies outside the Sainsot fit: that warning is expected here
pytestmark = pytest.mark.filterwarnings("ignore:.*Sainsot.*")
M1 = "chen-shao-2013-model-1"


def iso_tr():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the pinion's root angle lies outside the Sainsot fit
        return preset("iso-tr-6336-30-example-1").pair


def quiet(fn, *a, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fn(*a, **kw)


def test_zero_helix_angle_is_the_spur_pair_exactly(tmp_path):
    """helix_angle_deg = 0 with any number of face slices reproduces the golden spur files."""
    for slices in (1, 7, 30):
        cfg = tmp_path / f"spur{slices}.toml"
        cfg.write_text(
            f'preset = "{M1}"\n[pair]\nhelix_angle_deg = 0.0\n[analysis]\nface_slices = {slices}\n'
        )
        out = tmp_path / f"spur{slices}.json"
        argv = ["mesh", str(cfg), "--torque-Nm", "150", "--tip-relief", "0.8,0.6", "--positions", "60"]
        assert main([*argv, "--format", "json", "--output", str(out)]) == 0
        new = json.loads(out.read_text())
        old = json.loads((GOLDEN / "model1_150Nm_cn08_ln06.json").read_text())
        for key in ("mesh_stiffness_N_per_m", "tangent_stiffness_N_per_m", "lste_um", "load_sharing"):
            np.testing.assert_allclose(np.array(new[key], float), np.array(old[key], float), rtol=1e-12)
        assert new["pairs_in_contact"] == old["pairs_in_contact"]


def test_iso_tr_6336_30_example_1_stiffness():
    """ISO/TR 6336-30:2017 example 1: c'_th 17.856, c' 12.370, c_gamma_alpha 17.465, c_gamma_beta
    14.845 N/(mm um) (the report's values), to 0.5 %."""
    iso = iso6336_stiffness(iso_tr())
    assert iso.c_prime_theoretical_N_per_mm_um == pytest.approx(17.856, rel=5e-3)
    assert iso.c_prime_N_per_mm_um == pytest.approx(12.370, rel=5e-3)
    assert iso.c_gamma_alpha_N_per_mm_um == pytest.approx(17.465, rel=5e-3)
    assert iso.c_gamma_beta_N_per_mm_um == pytest.approx(14.845, rel=5e-3)


def test_helical_geometry_iso_21771():
    pair = iso_tr()
    beta, an = math.radians(15.8), math.radians(20.0)
    at = math.atan(math.tan(an) / math.cos(beta))
    assert pair.transverse_pressure_angle == pytest.approx(at, rel=1e-14)
    assert pair.base_helix_angle == pytest.approx(math.atan(math.tan(beta) * math.cos(at)), rel=1e-14)
    assert pair.pinion.pitch_radius == pytest.approx(8e-3 / math.cos(beta) * 17 / 2, rel=1e-14)
    assert pair.overlap_ratio == pytest.approx(0.1 * math.sin(beta) / (math.pi * 8e-3), rel=1e-14)
    # the overlap ratio is also b tan(beta_b) / p_bt, the stagger of a contact line over the face
    assert pair.overlap_ratio == pytest.approx(0.1 * pair.stagger / pair.base_pitch, rel=1e-12)
    assert pair.centre_distance == pytest.approx(0.5, abs=5e-6)  # the report's 500 mm (x1 rounded)
    with pytest.raises(InputError, match="opposite hands"):
        GearPair(pinion=pair.pinion, gear=dataclasses.replace(pair.gear, hand="right"))
    with pytest.raises(InputError, match="helix_angle"):
        dataclasses.replace(pair.pinion, helix_angle=math.radians(45.0))


def test_contact_lines_and_slice_loads():
    pair = iso_tr()
    model = MeshModel.build(pair, 120)
    crown = LeadModification(crowning=8e-6)
    devs = PairDeviations(
        pinion=MemberDeviations(lead=crown, modification=ProfileModification(tip=paper_relief(pair.module, 0.5, 0.5))),
        gear=MemberDeviations(lead=crown),
        mesh_misalignment=12e-6,
    )
    res = model.solve(3000.0, deviations=devs)
    # every position: the slice loads sum to the transmitted force
    np.testing.assert_allclose(res.spring_load.sum(axis=(1, 2)), res.force, rtol=1e-12)
    # the contact lines: their total length over a mesh period averages eps_alpha b / cos(beta_b)
    mean_length = res.contact_line_length.mean()
    expect = pair.contact_ratio * pair.face_width / math.cos(pair.base_helix_angle)
    assert mean_length == pytest.approx(expect, rel=1e-3)


def test_symmetric_crowning_gives_a_symmetric_face_load():
    crown = LeadModification(crowning=10e-6)
    devs = PairDeviations(pinion=MemberDeviations(lead=crown), gear=MemberDeviations(lead=crown))
    spur = MeshModel.build(preset(M1).pair, 60, n_face_slices=20).solve(150.0, deviations=devs)
    w = spur.face_load_distribution
    np.testing.assert_allclose(w, w[::-1], rtol=1e-12)
    assert w[10] > w[0]  # the crowned face is loaded in its middle
    hel = MeshModel.build(iso_tr(), 200).solve(3000.0, deviations=devs)
    w = hel.face_load_distribution
    np.testing.assert_allclose(w, w[::-1], rtol=2e-3)  # over a mesh period, for the staggered lines


def test_misalignment_moves_the_load_and_raises_khb_monotonically():
    pair = iso_tr()
    model = MeshModel.build(pair, 120)
    khb = []
    for mis in (0.0, 5e-6, 10e-6, 20e-6, 40e-6, 80e-6):
        res = model.solve(3000.0, deviations=PairDeviations(mesh_misalignment=mis))
        w = res.face_load_distribution
        khb.append(res.face_load_factor)
        if mis > 0:
            assert w[0] > w[-1]  # + misalignment separates the flanks at face B
        # beside ISO 6336-1 method C (a linear load distribution on c_gamma_beta): within 3 %
        assert res.face_load_factor == pytest.approx(face_load_factor_method_c(pair, 3000.0, mis), rel=3e-2)
    assert np.all(np.diff(khb) > 0) and khb[0] == pytest.approx(1.0, abs=0.01)


def test_lste_ripple_vanishes_at_whole_overlap_ratios():
    """Unmodified teeth, light load: the LSTE peak-to-peak is smallest at whole overlap ratios.

    Measured here (ISO/TR pair, 300 N m per 100 mm of face): 1.69 um at eps_beta = 0.375, 0.45 at
    1.5, 0.27 at 2.5, and below 1e-5 um at 1, 2 and 3, where the contact lines cover every
    position of the path alike at every instant."""
    base = iso_tr()
    px = base.pinion.axial_pitch
    ptp = {}
    for eb in (0.5, 0.875, 1.0, 1.125, 1.5, 2.0, 2.5, 3.0):
        b = eb * px
        pair = GearPair(pinion=dataclasses.replace(base.pinion, face_width=b), gear=dataclasses.replace(base.gear, face_width=b))
        res = quiet(MeshModel.build, pair, 120, n_face_slices=max(30, int(30 * eb))).solve(300.0 * b / 0.1)
        ptp[eb] = np.ptp(res.lste)
    for whole in (1.0, 2.0, 3.0):
        assert ptp[whole] < 1e-11  # 1e-5 um, against 0.1-1.7 um elsewhere
    assert ptp[0.875] > ptp[1.0] < ptp[1.125]
    assert ptp[1.5] > ptp[2.0] < ptp[2.5] and ptp[2.5] > ptp[3.0]


@pytest.mark.parametrize("misalignment", [0.0, 20e-6])
def test_converged_in_face_slices(misalignment):
    """At the default of 30 face slices, 60 change the results by less than 0.1 %."""
    pair = iso_tr()
    devs = PairDeviations(mesh_misalignment=misalignment)
    a = MeshModel.build(pair, 200, n_face_slices=30).solve(3000.0, deviations=devs)
    b = MeshModel.build(pair, 200, n_face_slices=60).solve(3000.0, deviations=devs)
    for fa, fb in (
        (a.lste.mean(), b.lste.mean()),
        (a.mesh_stiffness.mean(), b.mesh_stiffness.mean()),
        (np.ptp(a.lste), np.ptp(b.lste)),
        (a.face_load_factor, b.face_load_factor),
    ):
        assert fa == pytest.approx(fb, rel=1e-3)


def test_stiffness_reused_for_lead_and_load():
    """Lead modifications and load change only the solve: the springs are those of the model."""
    model = MeshModel.build(iso_tr(), 60)
    r1 = model.solve(2000.0, deviations=PairDeviations(mesh_misalignment=10e-6))
    r2 = model.solve(3000.0, deviations=PairDeviations(pinion=MemberDeviations(lead=LeadModification(crowning=5e-6))))
    assert r1.spring_stiffness is model.spring_stiffness and r2.spring_stiffness is model.spring_stiffness


def test_coupled_face_slices():
    """The shear-coupled face slices: uncoupled at length 0, a uniformly loaded face unchanged, and
    (as elasticity demands, see docs/helical.md) a stiffer resistance to uneven deflection."""
    pair = preset(M1).pair
    plain = MeshModel.build(pair, 40, n_face_slices=16)
    coupled = MeshModel.build(pair, 40, n_face_slices=16, coupling_length=3e-3)
    a, b = plain.solve(150.0), coupled.solve(150.0)
    np.testing.assert_allclose(b.spring_load, a.spring_load, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(b.lste, a.lste, rtol=1e-12)
    devs = PairDeviations(mesh_misalignment=10e-6)
    a, b = plain.solve(150.0, deviations=devs), coupled.solve(150.0, deviations=devs)
    np.testing.assert_allclose(b.spring_load.sum(axis=(1, 2)), b.force, rtol=1e-10)
    assert b.face_load_factor > a.face_load_factor  # the coupled teeth resist the tilt: more edge load
    # in full contact the shear forces of a linear tilt cancel: the same total load, the same approach
    np.testing.assert_allclose(b.lste, a.lste, rtol=1e-9)
    from gearmesh.mesh.kernel import coupled_stiffness

    k = np.full(9, 1e7)
    c = np.linalg.inv(coupled_stiffness(k, 2e-3, 1e-3))
    w = c[:, 4] * 1.0  # a unit load on the middle slice
    assert w[4] < 1.0 / k[4] and np.all(w > 0) and w[3] == pytest.approx(w[5], rel=1e-12)  # spread, symmetric
    np.testing.assert_allclose(c, c.T, rtol=1e-12)  # reciprocity


def test_coupling_length_reaches_the_model_from_analyse_and_the_file(tmp_path):
    """analyse(coupling_length=...) and [analysis] coupling_length_mm change the face load of a
    misaligned pair (they once stopped short of the model)."""
    pair = preset(M1).pair
    devs = PairDeviations(mesh_misalignment=10e-6)
    plain = analyse(pair, 150.0, 40, deviations=devs, n_face_slices=16).result
    coupled = analyse(pair, 150.0, 40, deviations=devs, n_face_slices=16, coupling_length=3e-3).result
    assert coupled.face_load_factor > plain.face_load_factor + 1e-3
    out = []
    for extra in ("", "coupling_length_mm = 3.0\n"):
        f = tmp_path / f"c{len(extra)}.toml"
        f.write_text(
            f'preset = "{M1}"\n[analysis]\npositions = 40\nface_slices = 16\n{extra}'
            "[load]\ntorque_Nm = 150\nmesh_misalignment_um = 10\n"
        )
        assert main(["mesh", str(f), "--format", "json", "--output", str(tmp_path / f"o{len(extra)}.json")]) == 0
        out.append(json.loads((tmp_path / f"o{len(extra)}.json").read_text())["summary"]["face_load_factor"])
    assert out[0] == pytest.approx(plain.face_load_factor, rel=1e-9)
    assert out[1] == pytest.approx(coupled.face_load_factor, rel=1e-9)


def test_contact_pattern_map():
    """The drawn pattern holds the largest line load per cell: the loads of the springs, the load
    moved to face A by a + misalignment, no cell without loaded contact filled."""
    pair = iso_tr()
    model = MeshModel.build(pair, 60, n_face_slices=20)
    even = model.solve(3000.0)
    tilted = model.solve(3000.0, deviations=PairDeviations(mesh_misalignment=20e-6))
    for res in (even, tilted):
        p = res.plot_contact_pattern(bins=40)
        cells = np.asarray(p.lines("pattern")[0].get_array()).reshape(20, 40)
        assert np.nanmax(cells) == pytest.approx(res.line_load.max() * 1e-3, rel=1e-12)
        assert np.all(np.isfinite(cells[:, 1:-1]))  # every slice is loaded along the inner path
    rows = np.nanmax(np.asarray(tilted.plot_contact_pattern(bins=40).lines("pattern")[0].get_array()).reshape(20, 40), axis=1)
    assert rows[0] > 1.2 * rows[-1]  # + misalignment loads face A
    with pytest.raises(InputError, match="bins"):
        even.plot_contact_pattern(bins=1)


def test_helical_cli_and_toml(tmp_path):
    cfg = tmp_path / "hel.toml"
    cfg.write_text(
        "[pair]\nmodule_mm = 3\nface_width_mm = 30\nhelix_angle_deg = 20\nhand = 'left'\n"
        "[pinion]\nteeth = 23\nbore_radius_mm = 12\n[gear]\nteeth = 47\nbore_radius_mm = 20\n"
        "[load]\ntorque_Nm = 200\nmesh_misalignment_um = 8\n"
        "[modification.pinion.lead]\ncrowning_um = 6\nend_relief_b_um = 5\nend_relief_b_length_mm = 4\n"
        "[errors.gear]\nhelix_slope_um = 2.0\n"
    )
    out, pic = tmp_path / "h.json", tmp_path / "cp.png"
    assert main(["mesh", str(cfg), "--positions", "40", "--format", "json", "--output", str(out), "--contact-pattern", str(pic)]) == 0
    d = json.loads(out.read_text())
    from gearmesh.io.toml import load_case

    pair = quiet(load_case, str(cfg)).pair
    rb1 = pair.pinion.base_radius
    assert d["transverse_force_N"] == pytest.approx(d["torque_Nm"] / rb1, rel=1e-12)
    assert d["normal_force_N"] == pytest.approx(d["transverse_force_N"] / math.cos(pair.base_helix_angle), rel=1e-12)
    assert d["misalignment_um"] == pytest.approx(8.0)
    assert d["face_load_factor_iso6336_method_c"] == pytest.approx(face_load_factor_method_c(pair, 200.0, 8e-6), rel=1e-12)
    assert len(d["face_end_load_N_per_mm"]) == 2
    assert d["face_slices"] == 30 and d["face_load_factor"] > 1.0 and len(d["face_load_N_per_mm"][0]) == 30
    assert pic.read_bytes()[:4] == b"\x89PNG"
    assert main(["info", str(cfg), "--json"]) == 0


@pytest.mark.parametrize(
    ("toml", "words"),
    [
        ("[pair]\nhelix_angle_deg = 45\n", ["helix_angle_deg", "45"]),
        ("[pair]\nhelix_angle_deg = -3\n", ["helix_angle_deg"]),
        ("[pair]\nhand = 'up'\n", ["hand", "right, left"]),
        ("[modification.pinion.lead]\nend_relief_a_um = 5\nend_relief_a_length_mm = 80\nend_relief_b_um = 5\n"
         "end_relief_b_length_mm = 30\n", ["end relief lengths", "face width"]),
        ("[modification.pinion.lead]\nend_relief_a_um = 5\n", ["end_relief_a", "length"]),
        ("[modification.pinion.lead]\ncrowning_um = 5000\n", ["crowning_um", "1000"]),
        ("[load]\nmesh_misalignment_um = 20000\n", ["mesh_misalignment_um"]),
        ("[analysis]\nface_slices = 0\n", ["face_slices"]),
    ],
)
def test_bad_helical_input(tmp_path, capsys, toml, words):
    cfg = tmp_path / "bad.toml"
    cfg.write_text('preset = "iso-tr-6336-30-example-1"\n' + toml)
    assert main(["mesh", str(cfg), "--positions", "20"]) == 2
    err = [x for x in capsys.readouterr().err.splitlines() if x]
    assert len(err) == 1 and err[0].startswith("gearmesh: error: "), err
    for w in words:
        assert w in err[0], err[0]


def test_misalignment_that_leaves_one_slice_loaded_is_refused(capsys):
    pair = iso_tr()
    with pytest.raises(InputError, match="mesh_misalignment"):
        quiet(analyse, pair, 300.0, 40, deviations=PairDeviations(mesh_misalignment=5e-3))


def test_montecarlo_analyses_helical_pairs_and_lead_deviations_on_face_slices():
    """The tolerance study of a helical pair, or of a spur pair with lead deviations, runs on the
    face slices analyse() would use (it refused both before) and draws the helix deviations; a
    spur pair without them keeps one slice and draws none (its samples are what they were).
    The results themselves are checked in test_montecarlo_helical.py."""
    from gearmesh.studies.montecarlo import MonteCarloSpec, tolerance_study

    spec = MonteCarloSpec(tolerance_class=6, positions=16)
    helical = quiet(tolerance_study, iso_tr(), 3000.0, dataclasses.replace(spec, span="revolution"))
    assert helical.model.grid.n_slices == 30 and helical.draws_helix
    spur = preset(M1).pair
    tilted = tolerance_study(spur, 150.0, spec, deviations=PairDeviations(mesh_misalignment=5e-6))
    assert tilted.model.grid.n_slices == 30 and tilted.draws_helix
    plain = tolerance_study(spur, 150.0, spec)
    assert plain.model.grid.n_slices == 1 and not plain.draws_helix
    cols = tilted.evaluate(0, 2)
    assert np.all(np.isfinite(cols["lste_ptp"]))


def test_random_iso1328_helix_deviations(tmp_path):
    """[errors] tolerance_class also draws helix slope and form deviations for helical pairs
    (ISO 1328-1:2013 fHbetaT, fFbetaT), within the tolerances, after the profile and pitch draws:
    those stay what they were; spur pairs draw them only when asked."""
    from gearmesh.deviations import iso1328_tolerances, random_deviations
    from gearmesh.io.toml import load_case

    gear = iso_tr().pinion
    tol = iso1328_tolerances(gear, 6)
    # d = 141.1 mm, b = 100 mm, class 6: (0.05 sqrt(d) + 0.35 sqrt(b) + 4) sqrt(2) = 14.14 -> 14 um
    d, b = 2e3 * gear.pitch_radius, 100.0
    assert tol["helix_slope"] == pytest.approx(round((0.05 * d**0.5 + 0.35 * b**0.5 + 4) * 2**0.5) * 1e-6)
    assert tol["helix_form"] == pytest.approx(round((0.07 * d**0.5 + 0.45 * b**0.5 + 4) * 2**0.5) * 1e-6)
    plain = random_deviations(gear, 6, 3)
    with_helix = random_deviations(gear, 6, 3, helix=True)
    for name in ("position", "profile_slope", "profile_form", "form_phase"):
        np.testing.assert_array_equal(getattr(plain, name), getattr(with_helix, name))
    assert plain.helix_slope is None and with_helix.helix_slope is not None
    assert np.abs(with_helix.helix_slope).max() <= tol["helix_slope"]
    assert with_helix.helix_form.min() >= 0 and with_helix.helix_form.max() <= tol["helix_form"]
    assert np.ptp(with_helix.helix_slope) > 0.2 * tol["helix_slope"]  # drawn, not constant
    f = tmp_path / "h.toml"
    f.write_text('preset = "iso-tr-6336-30-example-1"\n[errors.pinion]\ntolerance_class = 6\nseed = 3\n')
    case = quiet(load_case, str(f))
    np.testing.assert_array_equal(case.deviations.pinion.helix_slope, with_helix.helix_slope)
    f.write_text(f'preset = "{M1}"\n[errors.pinion]\ntolerance_class = 6\n')
    assert quiet(load_case, str(f)).deviations.pinion.helix_slope is None  # spur: as before
    f.write_text(f'preset = "{M1}"\n[errors.pinion]\ntolerance_class = 6\nhelix_tolerances = true\n')
    spur = quiet(load_case, str(f))
    assert spur.deviations.pinion.helix_slope is not None and spur.deviations.has_lead
    res = analyse(spur.pair, 150.0, 40, deviations=spur.deviations, span="revolution").result
    assert res.n_slices == 30 and res.face_load_factor > 1.0
    f.write_text(f'preset = "{M1}"\n[errors.pinion]\nhelix_tolerances = true\nprofile_slope_um = 1\n')
    with pytest.raises(InputError, match="helix_tolerances goes with tolerance_class"):
        load_case(str(f))


def test_face_width_too_small_for_its_slices(capsys):
    """A face narrower than 1 um per slice is refused, naming the slices and the face width."""
    pair = iso_tr()
    narrow = GearPair(
        pinion=dataclasses.replace(pair.pinion, face_width=20e-6), gear=dataclasses.replace(pair.gear, face_width=20e-6)
    )
    with pytest.raises(InputError, match="too small for 30 face slices"):
        MeshModel.build(narrow, 20)
    assert MeshModel.build(narrow, 20, n_face_slices=10).grid.n_slices == 10  # 2 um each: allowed
