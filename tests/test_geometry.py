"""Wheelset-track contact geometry and equivalent conicity."""

import math

import numpy as np
import pytest

from railwear import geometry, profiles
from railwear.errors import InvalidArgumentError
from railwear.profiles import Profile

ALPHA = math.atan(1 / 40)


def cone(gamma):
    y = np.linspace(-0.070, 0.060, 1301)
    return Profile(y, -gamma * y, "wheel", name=f"cone 1:{1 / gamma:.0f}")


def knife_edge():
    # Hyperbola of tip radius 2.5 um and flank slope 10: a knife edge a spline can carry.
    y = np.linspace(-0.004, 0.004, 4001)
    eps, k = 2.5e-4, 10.0
    return Profile(y, -(np.sqrt(eps**2 + (k * y) ** 2) - eps), "rail", name="knife edge")


@pytest.fixture(scope="module")
def s1002_60e1():
    return geometry.contact_table(
        profiles.load("S1002"),
        profiles.load("60E1"),
        nominal_radius=0.46,
        flange_back=1.360,
        rail_inclination=ALPHA,
        y=np.linspace(-0.010, 0.010, 401),
    )


@pytest.mark.parametrize("gamma", [0.025, 0.05, 0.1])
def test_cone_on_knife_edge(gamma):
    t = geometry.contact_table(
        cone(gamma), knife_edge(), rail_inclination=0.0, y=np.linspace(-0.008, 0.008, 81)
    )
    dr = t.rolling_radius_difference
    # Exact for a rolled cone on knife edges at +-e: dr = 2 e sin(roll) and
    # dr = 2 gamma (y cos(roll) + h sin(roll)), h the axle height.
    e = t.primary.track_y[:, 0]
    h = t.nominal_radius + t.z
    np.testing.assert_allclose(dr, 2 * e * np.sin(t.roll), atol=1e-9)
    np.testing.assert_allclose(
        dr, 2 * gamma * (t.y * np.cos(t.roll) + h * np.sin(t.roll)), atol=1e-9
    )
    # Linear in y: every method gives half its slope, at every amplitude.
    slope = np.polyfit(t.y, dr, 1)[0]
    for method in ("klingel", "harmonic", "regression"):
        c = geometry.equivalent_conicity(t, [0.002, 0.004, 0.008], method=method)
        np.testing.assert_allclose(c, slope / 2, rtol=2e-5)
    # The cone's own slope is the limit without the roll coupling gamma r0 / e.
    assert slope / 2 == pytest.approx(gamma / (1 - gamma * t.nominal_radius / e[40]), rel=1e-3)
    small = geometry.contact_table(
        cone(gamma),
        knife_edge(),
        rail_inclination=0.0,
        nominal_radius=1e-3,
        y=np.linspace(-0.008, 0.008, 81),
    )
    c = geometry.equivalent_conicity(small, [0.004], method="harmonic")
    assert c[0] == pytest.approx(gamma, rel=2e-3)


def test_left_right_symmetry(s1002_60e1):
    t = s1002_60e1
    rev = slice(None, None, -1)
    np.testing.assert_allclose(t.roll, -t.roll[rev], atol=1e-12)
    np.testing.assert_allclose(t.z, t.z[rev], atol=1e-12)
    p = t.primary
    np.testing.assert_allclose(p.rolling_radius[:, 0], p.rolling_radius[rev, 1], atol=1e-11)
    np.testing.assert_allclose(p.contact_angle[:, 0], p.contact_angle[rev, 1], atol=1e-9)
    np.testing.assert_allclose(p.track_y[:, 0], -p.track_y[rev, 1], atol=1e-11)
    np.testing.assert_allclose(p.wheel_y[:, 0], p.wheel_y[rev, 1], atol=1e-10)
    np.testing.assert_allclose(
        t.rolling_radius_difference, -t.rolling_radius_difference[rev], atol=1e-11
    )


def test_contact_points_coincide_with_parallel_normals(s1002_60e1):
    t = s1002_60e1
    wheel, rail = profiles.load("S1002"), profiles.load("60E1")
    taping = 1.360 / 2 + 0.070
    for side, sign in ((0, 1.0), (1, -1.0)):
        yw = t.primary.wheel_y[:, side]
        yr = t.primary.rail_y[:, side]
        # Wheel point from the wheel profile and the wheelset pose (mirrored for the
        # right side), computed here independently of the Rust search.
        th = sign * t.roll
        wy = taping + yw
        wz = -(0.46 + wheel.z_at(yw))
        ty = sign * (sign * t.y + wy * np.cos(th) - wz * np.sin(th))
        tz = 0.46 + t.z + wy * np.sin(th) + wz * np.cos(th)
        dist = np.hypot(ty - t.primary.track_y[:, side], tz - t.primary.track_z[:, side])
        assert dist.max() < 1e-9
        # Tangent slopes (in the side's own mirror frame) of the wheel and of the rail.
        dw = wheel.slope(yw)
        sw = (np.sin(th) - dw * np.cos(th)) / (np.cos(th) + dw * np.sin(th))
        dr = rail.slope(yr)
        sr = (np.sin(ALPHA) + dr * np.cos(ALPHA)) / (np.cos(ALPHA) - dr * np.sin(ALPHA))
        angle = np.abs(np.arctan(sw) - np.arctan(sr))
        assert angle.max() < 1e-9
        np.testing.assert_allclose(np.arctan(sr), t.primary.contact_angle[:, side], atol=1e-9)


def test_flange_contact_jump_s1002_60e1(s1002_60e1):
    t = s1002_60e1
    pos = t.y >= 0
    y = t.y[pos]
    yw, delta = t.primary.wheel_y[pos, 0], np.degrees(t.primary.contact_angle[pos, 0])
    dr = t.rolling_radius_difference[pos]
    # Flange contact sets in where the flangeway clearance is used up (1435 mm gauge,
    # 1360 mm flange back, S1002's 32.5 mm flange: about 5 to 7 mm): within one 0.05 mm
    # step the contact leaves the flange root for the flange flank.
    k = int(np.argmax(delta > 60.0))
    assert 0.005 < y[k] < 0.007
    assert delta[k - 1] < 40.0
    assert yw[k - 1] - yw[k] > 0.005
    assert dr[k] - dr[k - 1] > 0.005
    # On the flank the contact angle is S1002's flange angle of 70 degrees.
    assert 68.0 < delta.max() < 70.5
    # Before it, on the tread, the rolling-radius difference stays at millimetres.
    assert np.all(dr[:k] < 0.0065)


def test_centred_wheelset_and_second_contact(s1002_60e1):
    t = s1002_60e1
    k = int(np.argmin(np.abs(t.y)))
    assert abs(t.roll[k]) < 1e-12
    assert np.all(np.abs(t.primary.gap[k]) < 1e-12)
    assert np.all(t.primary.curvature_a[k] == pytest.approx(0.5 / 0.46, rel=0.02))
    assert np.all(t.primary.curvature_b > 0)
    # S1002 on 60E1 at 1:40 is nearly in two-point contact when centred: a second local
    # minimum of the gap lies a few millimetres towards the flange, a hair above the rail.
    assert t.has_second[k].all()
    assert np.all(t.second.gap[k] < 1e-4)
    assert np.all(t.second.wheel_y[k] < t.primary.wheel_y[k] - 0.003)


def test_hertz_shape_per_table_entry(s1002_60e1):
    from railwear import contact

    t = s1002_60e1
    shape = t.hertz_shape()
    assert shape.a_coef.shape == (t.y.size, 2)
    k = int(np.argmin(np.abs(t.y)))
    h = contact.hertz(t.primary.curvature_a[k, 0], t.primary.curvature_b[k, 0], 7e4)
    assert shape.a_coef[k, 0] * 7e4 ** (1 / 3) == pytest.approx(h.a, rel=1e-12)
    assert shape.normal_force(h.approach)[k, 0] == pytest.approx(7e4, rel=1e-12)


def test_conicity_methods_agree_on_s1002_60e1(s1002_60e1):
    amps = [0.002, 0.003, 0.004]
    k = geometry.equivalent_conicity(s1002_60e1, amps, method="klingel")
    h = geometry.equivalent_conicity(s1002_60e1, amps, method="harmonic")
    assert np.all(k > 0.05) and np.all(k < 0.5)
    np.testing.assert_allclose(k, h, rtol=0.05)


def test_s1002_at_its_design_mounting_touches_near_its_taping_line():
    # EN 13715 places S1002's taping line 70 mm from the flange back for 1360 mm
    # wheelsets: centred on 60E1 at 1:40 the contact is a few mm from it. The car's
    # 1353 mm (the default, for its LMA wheels) moves it 11 mm to the field side.
    wheel, rail = profiles.load("S1002"), profiles.load("60E1")
    y = np.array([0.0])
    own = geometry.contact_table(wheel, rail, y=y, flange_back=geometry.FLANGE_BACK_S1002)
    assert abs(own.primary.wheel_y[0, 0]) < 0.005
    car = geometry.contact_table(wheel, rail, y=y)
    assert car.primary.wheel_y[0, 0] > 0.008


def test_lma_on_60e1_has_the_low_conicity_published_for_lma_on_chn60():
    # Published: the nominal equivalent conicity of LMA on CHN60 (1:40) is 0.04 (J. Mech.
    # Eng. 61(24):180, 2025). 60E1 stands in for CHN60 (no open definition), whose head is
    # 1 mm wider: the check is the class, within a factor 1.5 of 0.04 at 3 mm amplitude
    # (measured 0.028), and contact points spread evenly over the tread (Lin et al.,
    # Civil-Comp 2014): over +-6 mm of shift they cover more than 15 mm of tread with no
    # gap over 1.5 mm (measured 20 mm, largest gap 1.34 mm: the 1:40 cone's points).
    wheel, rail = profiles.load("LMA"), profiles.load("60E1")
    t = geometry.contact_table(wheel, rail, flange_back=geometry.FLANGE_BACK_CRH380A)
    k = geometry.equivalent_conicity(t, [0.003])[0]
    assert 0.04 / 1.5 < k < 0.04 * 1.5
    spots = np.sort(t.primary.wheel_y[np.abs(t.y) <= 0.006, 0])
    assert spots[-1] - spots[0] > 0.015
    assert np.diff(spots).max() < 0.0015


def test_conicity_from_a_function():
    y = np.linspace(-0.01, 0.01, 201)
    c = geometry.equivalent_conicity(y=y, delta_r=2 * 0.2 * y, amplitudes=[0.003])
    assert c[0] == pytest.approx(0.2, rel=1e-6)


def test_bad_input():
    w, r = profiles.load("S1002"), profiles.load("60E1")
    with pytest.raises(InvalidArgumentError) as info:
        geometry.contact_table(r, w)
    assert info.value.argument == "wheel"
    with pytest.raises(InvalidArgumentError) as info:
        geometry.contact_table(w, r, y=[0.0, float("nan")])
    assert info.value.argument == "y"
    with pytest.raises(InvalidArgumentError) as info:
        geometry.contact_table(w, r, gauge=-1.0)
    assert info.value.argument == "gauge"
    with pytest.raises(InvalidArgumentError) as info:
        geometry.contact_table(w, r, y=[0.2])
    assert info.value.argument == "y"
    y = np.linspace(-0.01, 0.01, 21)
    with pytest.raises(InvalidArgumentError) as info:
        geometry.equivalent_conicity(y=y, delta_r=y, amplitudes=[0.02])
    assert info.value.argument == "amplitudes"
    with pytest.raises(InvalidArgumentError):
        geometry.equivalent_conicity(y=y, delta_r=y, method="sine")


def test_yaw_moves_the_contact_off_the_axle_plane():
    wheel, rail = profiles.load("S1002"), profiles.load("60E1")
    y = np.array([0.0, 0.002, 0.0064, 0.008])
    kw = dict(nominal_radius=0.46, flange_back=1.360, y=y)
    straight = geometry.contact_table(wheel, rail, **kw)
    assert np.all(straight.primary.track_x == 0.0)
    yaw = 0.005
    t = geometry.contact_table(wheel, rail, yaw=yaw, **kw)
    # The yawed axle carries each wheel's centre to x = -+(its lateral distance) sin(yaw);
    # to first order the contact leads that centre by r tan(delta) sin(yaw) on the left
    # wheel and lags it by as much on the right one (which sees the mirrored yaw).
    p = t.primary
    for side, sign in ((0, 1.0), (1, -1.0)):
        centre = -sign * (1.360 / 2 + 0.070 + p.wheel_y[:, side]) * np.sin(yaw) * np.cos(t.roll)
        lead = sign * p.rolling_radius[:, side] * np.tan(p.contact_angle[:, side]) * np.sin(yaw)
        # (second order: r yaw roll, 25 um at the 10 mrad roll of flange contact)
        np.testing.assert_allclose(p.track_x[:, side] - centre, lead, rtol=0.03, atol=4e-5)
    # In flange contact the lead is millimetres; the rest of the geometry barely moves.
    assert p.track_x[2, 0] + 0.75 * np.sin(yaw) > 0.005
    # (tread contacts barely move; at the onset of flange contact yaw shifts it slightly)
    np.testing.assert_allclose(
        t.primary.rolling_radius[:2], straight.primary.rolling_radius[:2], atol=2e-5
    )
    np.testing.assert_allclose(t.primary.rolling_radius, straight.primary.rolling_radius, atol=1e-3)
    np.testing.assert_allclose(t.primary.gap, 0.0, atol=1e-12)
    # Mirror symmetry: (y, yaw) -> (-y, -yaw) swaps the wheels.
    m = geometry.contact_table(wheel, rail, yaw=-yaw, **(kw | {"y": -y}))
    np.testing.assert_allclose(m.roll, -t.roll, atol=1e-12)
    np.testing.assert_allclose(m.primary.track_x[:, ::-1], t.primary.track_x, atol=1e-12)
    np.testing.assert_allclose(
        m.primary.rolling_radius[:, ::-1], t.primary.rolling_radius, atol=1e-12
    )
    with pytest.raises(InvalidArgumentError) as info:
        geometry.contact_table(wheel, rail, yaw=float("nan"), **kw)
    assert info.value.argument == "yaw"


def test_rail_placement_independent(s1002_60e1):
    # Place the left rail here from the mounting rules (inclined towards the track centre,
    # highest point at Z = 0, the gauge point 14 mm below it at Y = 1.435/2) and check the
    # reported contact points lie on it.
    rail = profiles.load("60E1")
    u = np.linspace(rail.y[0], rail.y[-1], 200001)
    zr = rail.z_at(u)
    ry = u * np.cos(ALPHA) - zr * np.sin(ALPHA)
    rz = u * np.sin(ALPHA) + zr * np.cos(ALPHA)
    top = rz.max()
    gauge_side = (u < u[np.argmax(rz)]) & (rz <= top - 0.014)
    k = np.nonzero(gauge_side)[0][-1]
    shift_y = 1.435 / 2 - ry[k]
    t = s1002_60e1
    yr = t.primary.rail_y[:, 0]
    z = rail.z_at(yr)
    y_pred = shift_y + yr * np.cos(ALPHA) - z * np.sin(ALPHA)
    z_pred = -top + yr * np.sin(ALPHA) + z * np.cos(ALPHA)
    np.testing.assert_allclose(t.primary.track_y[:, 0], y_pred, atol=2e-6)
    np.testing.assert_allclose(t.primary.track_z[:, 0], z_pred, atol=1e-9)
    # The crown of a 1:40 rail faces the track centre: at y = 0 the left contact lies on
    # the gauge side of the head's top.
    centred = int(np.argmin(np.abs(t.y)))
    assert t.primary.rail_y[centred, 0] < rail.y[np.argmax(rail.z)] + 0.0075


def test_rail_inclination_1_20():
    # At 1:20 the 60E1's 1:20 side stands vertical: that part is out of reach, the rest works.
    t = geometry.contact_table(
        profiles.load("S1002"),
        profiles.load("60E1"),
        rail_inclination=math.atan(1 / 20),
        nominal_radius=0.46,
        flange_back=1.360,
        y=np.linspace(-0.006, 0.006, 121),
    )
    assert np.all(np.abs(t.primary.gap) < 1e-12)
    c = geometry.equivalent_conicity(t, [0.003])
    assert 0.001 < c[0] < 0.5


def test_refuses_unphysical_mountings_and_units():
    w, r = profiles.load("S1002"), profiles.load("60E1")
    with pytest.raises(InvalidArgumentError) as info:
        geometry.contact_table(w, r, gauge=1.3)
    assert info.value.argument == "gauge"
    in_mm = Profile(r.y * 1000, r.z * 1000, "rail")
    with pytest.raises(InvalidArgumentError) as info:
        geometry.contact_table(w, in_mm)
    assert info.value.argument == "rail" and "metres" in str(info.value)
    with pytest.raises(InvalidArgumentError) as info:
        geometry.contact_table(w, r, y=[0.0, 0.050])
    assert "derailed" in str(info.value)
    for name in ("yaw", "flange_back", "gauge"):
        with pytest.raises(InvalidArgumentError) as info:
            geometry.contact_table(w, r, **{name: "x"})
        assert info.value.argument == name


def test_klingel_refuses_a_delta_r_that_does_not_restore():
    # A hollow worn tread can have delta_r of the wrong sign near the centre (negative
    # conicity): there is no kinematic oscillation, which must be said, not divided by 0.
    from railwear.geometry import _klingel

    def outward(y):
        return -0.1 * np.asarray(y)

    with pytest.raises(InvalidArgumentError) as info:
        _klingel(outward, 1.0 / (0.75 * 0.46), 0.002, 0.46, 0.75, (-0.01, 0.01))
    assert info.value.argument == "amplitudes" and "restore" in str(info.value)
