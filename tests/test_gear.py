"""The traction gear's mesh element: properties (hypothesis) and ISO 6336 relations."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from railwear import gear
from railwear.errors import InvalidArgumentError

G = gear.GearPair.traction_300kmh()
M_E = gear.equivalent_mass(G, 0.05, 2.0)
GAP = gear.BACKLASH_HALF_GAP

phase = st.floats(-10.0, 10.0)
delta = st.floats(-5e-4, 5e-4)
rate = st.floats(-0.5, 0.5)


@given(d=st.floats(-GAP, GAP), dd=rate, p=phase)
def test_no_force_inside_the_backlash(d, dd, p):
    f = gear.mesh_force(G, d, dd, p, equivalent_mass=M_E)
    assert f.normal_force == 0.0 and f.friction_force == 0.0


@given(d=delta, p=phase)
def test_odd_in_transmission_error_without_damping_and_friction(d, p):
    kw = dict(equivalent_mass=M_E, damping_ratio=0.0, tooth_friction=0.0)
    a = gear.mesh_force(G, d, 0.0, p, **kw)
    b = gear.mesh_force(G, -d, 0.0, p, **kw)
    assert a.normal_force == -b.normal_force


@given(d1=delta, d2=delta, p=phase)
def test_monotone_in_transmission_error(d1, d2, p):
    lo, hi = sorted((d1, d2))
    f = gear.mesh_force(G, [lo, hi], 0.0, p, equivalent_mass=M_E, damping_ratio=0.0)
    assert f.normal_force[1] >= f.normal_force[0]


@given(d=st.floats(2 * GAP, 5e-4), p=phase)
def test_force_is_stiffness_times_overlap(d, p):
    f = gear.mesh_force(G, d, 0.0, p, equivalent_mass=M_E, damping_ratio=0.0)
    assert f.normal_force == pytest.approx(G.mesh_stiffness(p) * (d - GAP), rel=1e-12)


@given(d=st.floats(2 * GAP, 5e-4), p=phase, mu=st.floats(0.0, 0.2))
def test_friction_bounded_by_coulomb(d, p, mu):
    f = gear.mesh_force(G, d, 0.0, p, equivalent_mass=M_E, tooth_friction=mu)
    assert abs(f.friction_force) <= mu * abs(f.normal_force) * (1 + 1e-12)


@given(p=phase)
def test_stiffness_periodic_and_positive(p):
    k = G.mesh_stiffness([p, p + 1.0, p + 3.0])
    np.testing.assert_allclose(k, k[0], rtol=1e-9)
    assert k[0] > 0


def test_mean_stiffness_is_iso_value():
    ph = (np.arange(200_000) + 0.5) / 200_000
    assert G.mesh_stiffness(ph).mean() == pytest.approx(G.properties()["mesh_stiffness"], rel=1e-6)


def test_integer_overlap_ratio_gives_constant_stiffness():
    # Total contact-line length is constant when eps_beta is an integer (a classical
    # property of helical gears): choose the face width for eps_beta = 2.
    b = 2.0 * math.pi * G.mn / math.sin(G.beta)
    g2 = gear.GearPair(**{**G.__dict__, "b": b})
    k = g2.mesh_stiffness(np.linspace(0.0, 1.0, 101))
    assert k.std() / k.mean() < 1e-9


@given(f=st.floats(1e2, 1e6))
def test_contact_stress_grows_with_square_root_of_force(f):
    s = G.contact_stress([f, 4 * f])
    assert s[1] == pytest.approx(2 * s[0], rel=1e-12)


def test_equivalent_mass_from_base_radii():
    p = G.properties()
    want = 1 / (p["base_radius_pinion"] ** 2 / 0.05 + p["base_radius_gear"] ** 2 / 2.0)
    assert M_E == pytest.approx(want, rel=1e-14)
    with pytest.raises(InvalidArgumentError) as info:
        gear.equivalent_mass(G, 0.0, 2.0)
    assert info.value.argument == "inertia_pinion"


def test_bad_input():
    with pytest.raises(InvalidArgumentError) as info:
        gear.mesh_force(G, [0.0, float("nan")], 0.0, 0.0, equivalent_mass=M_E)
    assert (info.value.argument, info.value.index) == ("delta", 1)
    with pytest.raises(InvalidArgumentError) as info:
        gear.mesh_force(G, 0.0, 0.0, 0.0, equivalent_mass=-1.0)
    assert info.value.argument == "equivalent_mass"
    with pytest.raises(InvalidArgumentError) as info:
        gear.GearPair(**{**G.__dict__, "z1": 0}).properties()
    assert info.value.argument == "z1"
    with pytest.raises(InvalidArgumentError):
        G.contact_stress([-1.0])
    with pytest.raises(InvalidArgumentError):
        gear.GearPair(**{**G.__dict__, "mn": "x"}).properties()


@given(p=phase, side=st.sampled_from([-1.0, 1.0]), eps=st.floats(0.0, 1e-9))
def test_force_continuous_at_the_backlash_edges(p, side, eps):
    # Just outside the gap the force is k * eps: it vanishes continuously at the edge
    # (1e-19 m: the rounding of gap + eps).
    d = side * (GAP + eps)
    f = gear.mesh_force(G, d, 0.0, p, equivalent_mass=M_E, damping_ratio=0.0)
    assert abs(f.normal_force) <= G.mesh_stiffness(p) * (eps + 1e-19) * (1 + 1e-9)
    # In contact only when gap + eps rounds above the gap.
    assert f.contact_state == (side if abs(d) > GAP else 0.0)


@given(d=st.floats(GAP * 1.01, 5e-4), p=st.floats(0.001, 0.999), sign=st.sampled_from([-1, 1]))
def test_contact_state_and_stresses(d, p, sign):
    f = gear.mesh_force(G, sign * d, 0.0, p, equivalent_mass=M_E)
    assert f.contact_state == sign
    assert f.stress_nominal > 0 and f.stress_hertz > 0
    assert f.stress_nominal == pytest.approx(G.contact_stress(abs(f.normal_force)), rel=1e-12)
    inside = gear.mesh_force(G, 0.5 * GAP * sign, 0.0, p, equivalent_mass=M_E)
    assert inside.contact_state == 0 and inside.stress_hertz == 0.0


@given(
    tg=st.floats(0.0, 50.0),
    th=st.floats(-5e-3, 5e-3),
    over=st.floats(5e-6, 2e-4),
)
def test_torques_derive_from_the_mesh_energy(tg, th, over):
    # Undamped and frictionless, each torque is -dV/dq of V = k(phase) overlap^2 / 2 with
    # phase = z2 (theta_g - theta_h) / 2 pi (the phase follows the gear in the housing).
    rb1 = G.properties()["base_radius_pinion"]
    tp = (GAP + over - gear.transmission_error(G, 0.0, tg, th)) / rb1
    kw = dict(equivalent_mass=M_E, damping_ratio=0.0, tooth_friction=0.0)

    def state(q):
        dte = gear.transmission_error(G, q[0], q[1], q[2])
        return gear.mesh_force(G, dte, 0.0, G.z2 * (q[1] - q[2]) / (2 * math.pi), **kw)

    q0 = np.array([tp, tg, th])
    f = state(q0)
    h = 1e-9
    for k, torque in enumerate((f.torque_pinion, f.torque_gear, f.torque_housing)):
        dq = np.zeros(3)
        dq[k] = h
        grad = -(state(q0 + dq).energy - state(q0 - dq).energy) / (2 * h)
        # Central differences across a stiffness kink are off by the kink's one-sided
        # slopes: allow that small part.
        assert grad == pytest.approx(torque, rel=2e-3, abs=1.0)


def test_transmission_error_housing_term():
    p = G.properties()
    rb1, rb2 = p["base_radius_pinion"], p["base_radius_gear"]
    # A housing rotation with pinion and gear locked to it (theta_p = -theta_h in the
    # pinion's sense, theta_g = theta_h) leaves the mesh undeformed.
    assert gear.transmission_error(G, -1e-3, 1e-3, 1e-3) == pytest.approx(0.0, abs=1e-18)
    assert gear.transmission_error(G, 0.0, 0.0, 1e-3) == pytest.approx((rb1 + rb2) * 1e-3)
    assert gear.transmission_error(G, 1e-3, 0.0) == pytest.approx(rb1 * 1e-3)


def test_geometry_against_hand_calculation():
    # Base radii and contact ratios of the preset from the textbook formulas (ISO 21771).
    mt = G.mn / math.cos(G.beta)
    at = math.atan(math.tan(G.alpha_n) / math.cos(G.beta))
    rb1, rb2 = 0.5 * G.z1 * mt * math.cos(at), 0.5 * G.z2 * mt * math.cos(at)
    ra1, ra2 = 0.5 * G.z1 * mt + G.mn, 0.5 * G.z2 * mt + G.mn
    a = 0.5 * (G.z1 + G.z2) * mt
    g_alpha = math.sqrt(ra1**2 - rb1**2) + math.sqrt(ra2**2 - rb2**2) - a * math.sin(at)
    eps_alpha = g_alpha / (math.pi * mt * math.cos(at))
    eps_beta = G.b * math.sin(G.beta) / (math.pi * G.mn)
    p = G.properties()
    assert p["base_radius_pinion"] == pytest.approx(rb1, rel=1e-12)
    assert p["base_radius_gear"] == pytest.approx(rb2, rel=1e-12)
    assert p["eps_alpha"] == pytest.approx(eps_alpha, rel=1e-12)
    assert p["eps_beta"] == pytest.approx(eps_beta, rel=1e-12)
    assert p["centre_distance"] == pytest.approx(a, rel=1e-12)
    # Mesh period at 300 km/h on 0.43 m wheels: z2 axle revolutions, about 2.5 kHz.
    f_mesh = G.z2 * (300 / 3.6 / 0.43) / (2 * math.pi)
    assert 2400 < f_mesh < 2600


def test_stiffness_spectrum_at_mesh_harmonics_only():
    # Sampled over 8 mesh periods, k(t) has energy only in the bins of the mesh
    # frequency's harmonics (every 8th bin).
    n_per, periods = 256, 8
    ph = np.arange(n_per * periods) / n_per
    spec = np.abs(np.fft.rfft(G.mesh_stiffness(ph)))
    harmonic = np.arange(spec.size) % periods == 0
    assert spec[~harmonic].max() < 1e-9 * spec[0]
    assert spec[periods] > 1e-3 * spec[0]  # the fundamental is there


def test_refuses_non_physical_geometry():
    with pytest.raises(InvalidArgumentError, match="x1") as info:
        gear.GearPair(**{**G.__dict__, "z1": 10}).properties()  # undercut
    assert "undercut" in str(info.value)
    with pytest.raises(InvalidArgumentError, match="b"):
        gear.GearPair(**{**G.__dict__, "b": -0.07}).properties()
