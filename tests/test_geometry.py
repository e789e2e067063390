"""Gear and pair geometry: ISO 21771 relations, the generated root, feasibility checks."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from gearmesh import Gear, GearmeshWarning, GearPair, InputError, Material, preset
from gearmesh.geometry import inverse_involute, involute

MM = 1e-3
M1 = preset("chen-shao-2013-model-1").pair


def gear(**kw):
    base = dict(n_teeth=30, module=2 * MM, face_width=20 * MM, bore_radius=10 * MM)
    base.update(kw)
    return Gear(**base)


def test_circles_of_model_1():
    g = M1.pinion
    assert g.pitch_radius == pytest.approx(30 * MM)
    assert g.base_radius == pytest.approx(30 * MM * math.cos(math.radians(20)))
    assert g.tip_radius == pytest.approx(32 * MM)
    assert g.root_radius == pytest.approx(27.5 * MM)
    assert g.base_pitch == pytest.approx(math.pi * 2 * MM * math.cos(math.radians(20)))


def test_form_radius_from_rack_formula():
    """Form circle: the rack flank ends (hf* - x) m - rho (1 - sin a) below the rolling line."""
    for x in (-0.2, 0.0, 0.3):
        g = gear(profile_shift_coefficient=x, n_teeth=40)
        a = g.pressure_angle
        depth = (g.dedendum_coefficient - x) * g.module - g.root_radius_coefficient * g.module * (
            1 - math.sin(a)
        )
        s_form = g.pitch_radius * math.sin(a) - depth / math.sin(a)
        assert g.form_radius == pytest.approx(math.hypot(g.base_radius, s_form), rel=1e-12)


def test_root_half_angle_closed_form():
    """The fillet meets the root circle where the rack tip land ends: theta_f = pi/z - u_c / r."""
    g = M1.pinion
    m, a, rho = g.module, g.pressure_angle, g.root_radius_coefficient * g.module
    v_c = g.dedendum_coefficient * m - rho
    u_c = m * math.pi / 4 - v_c * math.tan(a) - rho / math.cos(a)
    assert g.fillet.root_half_angle == pytest.approx(math.pi / 30 - u_c / g.pitch_radius, rel=1e-12)


def test_tooth_thickness_iso_21771():
    for x in (-0.3, 0.0, 0.5):
        g = gear(profile_shift_coefficient=x, n_teeth=25)
        m, a = g.module, g.pressure_angle
        assert float(g.tooth_thickness(g.pitch_radius)) == pytest.approx(
            m * (math.pi / 2 + 2 * x * math.tan(a))
        )
        # base circle thickness sb = 2 rb alpha_2
        assert float(g.tooth_thickness(g.base_radius)) == pytest.approx(2 * g.base_radius * g.base_half_angle)
    with pytest.raises(InputError, match="below the base circle"):
        g.tooth_thickness(g.base_radius * 0.99)


def test_inverse_involute_roundtrip():
    for a in (0.01, 0.2, 0.35, 0.7, 1.2):
        assert inverse_involute(float(involute(a))) == pytest.approx(a, rel=1e-12)


def test_shifted_pair_operating_geometry():
    """ISO 21771: inv a_w = inv a + 2 tan a (x1 + x2)/(z1 + z2), a_w = a cos a / cos a_w."""
    p = GearPair(
        pinion=gear(n_teeth=20, profile_shift_coefficient=0.4),
        gear=gear(n_teeth=45, profile_shift_coefficient=0.1),
    )
    a = math.radians(20)
    inv_w = float(involute(a)) + 2 * math.tan(a) * 0.5 / 65
    assert float(involute(p.operating_pressure_angle)) == pytest.approx(inv_w, rel=1e-12)
    assert p.centre_distance == pytest.approx(65 * MM * math.cos(a) / math.cos(p.operating_pressure_angle))
    assert p.centre_distance > p.reference_centre_distance


def test_path_points_high_contact_ratio():
    m2 = preset("chen-shao-2013-model-2").pair
    path = m2.path
    pb = path.base_pitch
    expected = sorted(
        s for k in (1, 2) for s in (path.start + k * pb, path.end - k * pb) if path.start < s < path.end
    )
    assert list(path.transitions) == pytest.approx(expected)
    assert len(path.transitions) == 4  # 2 < eps < 3: two changes per period, four points on the path
    assert path.points[0] == path.start and path.points[-1] == path.end


def _simulated_profile(g: Gear, radii: np.ndarray) -> np.ndarray:
    """Half tooth angle at ``radii`` from a brute-force simulation of the rack cutting the gear.

    The whole right half of a cutter tooth (tip land, tip rounding, straight flank) is placed at
    many rolling positions; the tooth boundary at each radius is the furthest the cutter
    reaches. Independent of the trochoid formula in the code.
    """
    m, a = g.module, g.transverse_pressure_angle  # a helical gear: its transverse section
    r, x = g.pitch_radius, g.profile_shift_coefficient
    rho = g.root_radius_coefficient * m
    ra, rb_ = rho / math.cos(g.helix_angle), rho  # the tip cylinder's section: an ellipse
    v_tip = (g.dedendum_coefficient - x) * m
    w0 = g.transverse_module * math.pi / 4 - x * m * math.tan(a)
    v_c = v_tip - rb_
    h = math.sqrt(ra**2 * math.cos(a) ** 2 + rb_**2 * math.sin(a) ** 2)  # distance centre-flank
    u_c = w0 - v_c * math.tan(a) - h / math.cos(a)
    # outline of the right half of the cutter tooth, from the tip centre upwards: (u, depth v)
    land = np.stack([np.linspace(0, u_c, 50), np.full(50, v_tip)], axis=1)
    t_flank = -math.atan(rb_ / ra * math.tan(a))  # where the ellipse's normal is the flank's
    ang = np.linspace(-math.pi / 2, t_flank, 400)  # from straight down to the flank normal
    arc = np.stack([u_c + ra * np.cos(ang), v_c - rb_ * np.sin(ang)], axis=1)
    v_fl = np.linspace(v_c - rb_ * math.sin(t_flank), -1.5 * m, 400)
    flank = np.stack([w0 - v_fl * math.tan(a), v_fl], axis=1)
    outline = np.concatenate([land, arc, flank])
    best = np.full(radii.shape, -np.inf)
    for phi in np.linspace(-0.6, 0.6, 24001):
        xf = outline[:, 0] + r * phi
        yf = r - outline[:, 1]
        gx = xf * math.cos(phi) - yf * math.sin(phi)
        gy = xf * math.sin(phi) + yf * math.cos(phi)
        rad = np.hypot(gx, gy)
        beta = np.arctan2(gx, gy)
        order = np.argsort(rad)
        inside = (radii >= rad.min()) & (radii <= rad.max())
        best[inside] = np.maximum(best[inside], np.interp(radii[inside], rad[order], beta[order]))
    return math.pi / g.n_teeth - best


@pytest.mark.parametrize(
    ("shift", "helix_deg"), [(0.0, 0.0), (0.4, 0.0), (0.0, 15.8), (0.3, 30.0), (-0.2, 40.0)]
)
@pytest.mark.slow
def test_generated_fillet_matches_cutting_simulation(shift, helix_deg):
    """Spur and helical (transverse section) fillets against a brute-force cutting simulation."""
    g = gear(n_teeth=30, profile_shift_coefficient=shift, helix_angle=math.radians(helix_deg))
    fil = g.fillet
    radii = np.linspace(g.root_radius * 1.0005, g.tip_radius * 0.999, 120)
    psi_sim = _simulated_profile(g, radii)
    # code: involute above the form circle, fillet below
    above = radii >= fil.form_radius
    psi_inv = g.half_angle(radii[above])
    np.testing.assert_allclose(psi_sim[above], psi_inv, atol=2e-5)
    below = ~above & (radii * np.cos(psi_sim) >= fil.axial_start)
    xs, ys = radii[below] * np.cos(psi_sim[below]), radii[below] * np.sin(psi_sim[below])
    np.testing.assert_allclose(fil.half_thickness(xs), ys, atol=2e-3 * MM)


def test_fillet_meets_involute_at_form_point():
    for g in (M1.pinion, preset("chen-shao-2013-model-2").pair.pinion):
        fil = g.fillet
        psi = float(g.half_angle(fil.form_radius))
        assert fil.form_axial == pytest.approx(fil.form_radius * math.cos(psi), rel=1e-9)
        assert float(fil.half_thickness(fil.form_axial)) == pytest.approx(
            fil.form_radius * math.sin(psi), rel=1e-6
        )


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"n_teeth": 0}, "n_teeth"),
        ({"n_teeth": -3}, "n_teeth"),
        ({"n_teeth": 30.5}, "n_teeth"),
        ({"module": 0.0}, "module"),
        ({"module": -1e-3}, "module"),
        ({"module": float("nan")}, "module"),
        ({"face_width": 0.0}, "face_width"),
        ({"face_width": float("inf")}, "face_width"),
        ({"bore_radius": 40 * MM}, "bore_radius"),
        ({"root_radius_coefficient": 0.6}, "root_radius_coefficient"),
        ({"pressure_angle": 0.0}, "pressure_angle"),
        ({"material": Material(youngs_modulus=206e9)} | {"profile_shift_coefficient": 5.0}, "profile_shift"),
    ],
)
def test_gear_rejects_bad_input(kw, match):
    with pytest.raises(InputError, match=match):
        gear(**kw)


def test_material_validation():
    with pytest.raises(InputError, match="poisson_ratio"):
        Material(poisson_ratio=0.5)
    with pytest.raises(InputError, match="youngs_modulus"):
        Material(youngs_modulus=-1.0)


def test_pointed_tip_is_an_error():
    with pytest.raises(InputError, match="pointed"):
        GearPair(
            pinion=gear(n_teeth=12, addendum_coefficient=1.6, profile_shift_coefficient=0.8), gear=gear()
        )


def test_contact_ratio_below_one_is_an_error():
    with pytest.raises(InputError, match="contact ratio"):
        GearPair(pinion=gear(addendum_coefficient=0.3), gear=gear(addendum_coefficient=0.3))


def test_interference_is_an_error():
    """A long-addendum gear reaching below the form circle of a small pinion."""
    with pytest.raises(InputError, match="interference"):
        GearPair(
            pinion=gear(n_teeth=14, profile_shift_coefficient=0.2),
            gear=gear(n_teeth=80, addendum_coefficient=1.5),
        )


def test_undercut_warns():
    with pytest.warns(GearmeshWarning, match="undercut"):
        GearPair(pinion=gear(n_teeth=15, bore_radius=4 * MM), gear=gear(n_teeth=20, bore_radius=4 * MM))


def test_thin_tip_warns_for_model_2_geometry():
    p = preset("chen-shao-2013-model-2").pair
    assert any("tip thickness" in w for w in p.design_warnings())
    with pytest.warns(GearmeshWarning, match="tip thickness"):
        GearPair(pinion=p.pinion, gear=p.gear)


def test_model_1_has_no_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        GearPair(pinion=M1.pinion, gear=M1.gear)


def test_module_mismatch():
    with pytest.raises(InputError, match="module"):
        GearPair(pinion=gear(), gear=gear(module=3 * MM))
