"""Non-Hertzian contact: the Hertz limit, invariants, the load balance and bad input."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railwear import contact, geometry, nonhertzian, profiles
from railwear.errors import InvalidArgumentError
from railwear.materials import STEEL_POISSON, STEEL_SHEAR_MODULUS
from railwear.profiles import Profile

ALPHA = math.atan(1 / 40)


def hertzian_overlap(a_curv, b_curv, approach, samples):
    """The overlap of the gap A x^2 + B s^2 at ``approach``, over 1.5 overlap widths."""
    half = 1.5 * math.sqrt(approach / b_curv)
    s = np.linspace(-half, half, samples)
    return s, approach - b_curv * s * s


@settings(max_examples=60, deadline=None)
@given(
    a_curv=st.floats(0.3, 5.0),
    log_ratio=st.floats(math.log(0.05), math.log(20.0)),
    load=st.floats(5e3, 2e5),
)
def test_a_hertzian_gap_gives_the_hertz_solution(a_curv, log_ratio, load):
    # The claim of nonhertzian.DEFAULT_SAMPLES: with 400 samples across the region the
    # force and the pressure maximum are within 0.5 % of Hertz, the extents within 1 %.
    b_curv = a_curv * math.exp(log_ratio)
    hz = contact.hertz(a_curv, b_curv, load)
    s, depth = hertzian_overlap(a_curv, b_curv, float(hz.approach), nonhertzian.DEFAULT_SAMPLES)
    (p,) = nonhertzian.normal_patch(s, depth, a_curv)
    assert p.normal_force == pytest.approx(load, rel=5e-3)
    assert p.max_pressure == pytest.approx(float(hz.p0), rel=5e-3)
    assert p.half_length.max() == pytest.approx(float(hz.a), rel=1e-2)
    assert 0.5 * p.width == pytest.approx(float(hz.b), rel=1e-2)
    assert p.area == pytest.approx(math.pi * float(hz.a * hz.b), rel=1e-2)


@settings(max_examples=40, deadline=None)
@given(
    approach=st.floats(1e-6, 2e-4),
    factor=st.floats(1.05, 3.0),
    skew=st.floats(-0.5, 0.5),
)
def test_the_force_grows_with_the_approach(approach, factor, skew):
    # A non-Hertzian gap (a cubic term makes the region lopsided): a deeper overlap of the
    # same surfaces never carries less.
    def solve(d):
        s = np.linspace(-0.02, 0.02, 801)
        gap = 2.0 * s * s + skew * 60.0 * s**3 + 400.0 * s**4
        return nonhertzian.normal_patch(s, d - gap, 1.1)

    (lo,), (hi,) = solve(approach), solve(approach * factor)
    assert hi.normal_force > lo.normal_force
    assert hi.area > lo.area


def circle_rail(radius=0.3):
    """A rail head of one crown radius, its sides falling away steeply beyond 25 mm."""
    y = np.linspace(-0.036, 0.036, 1441)
    z = -(radius - np.sqrt(radius**2 - np.minimum(np.abs(y), 0.025) ** 2))
    z -= 17.0 * np.maximum(np.abs(y) - 0.025, 0.0) ** 1.5
    return Profile(y, z, "rail", name="R300 crown")


def cone_wheel(slope=1 / 40):
    y = np.linspace(-0.070, 0.060, 1301)
    return Profile(y, -slope * y, "wheel", name="cone 1:40")


def test_a_cone_on_a_crown_gives_hertz_with_the_geometrys_curvatures():
    # The whole chain: the geometry's overlap of a 1:40 cone on a 300 mm crown (inclined
    # 1:40) is Hertzian; its patches carry the Hertz force of their normal approach.
    wheel, rail = cone_wheel(), circle_rail()
    table = geometry.contact_table(wheel, rail, y=np.array([0.0]), rail_inclination=ALPHA)
    shape = contact.hertz_shape(table.primary.curvature_a[0, 0], table.primary.curvature_b[0, 0])
    c = nonhertzian.patches(wheel, rail, 0.0, vertical_approach=6e-5, rail_inclination=ALPHA)
    for p in c.patches:
        normal_approach = 6e-5 * math.cos(p.contact_angle)
        assert p.approach == pytest.approx(normal_approach, rel=1e-3)
        n_hertz = float(shape.normal_force(normal_approach))
        assert p.normal_force == pytest.approx(n_hertz, rel=5e-3)
    assert len(c.of_side(0)) == len(c.of_side(1)) == 1


@pytest.fixture(scope="module")
def s1002():
    return profiles.load("S1002"), profiles.load("60E1")


def test_a_centred_wheelset_has_equal_patches_and_a_shift_mirrors_them(s1002):
    wheel, rail = s1002
    c = nonhertzian.patches(wheel, rail, 0.0, vertical_force=60e3, flange_back=1.360)
    (left,), (right,) = c.of_side(0), c.of_side(1)
    assert left.normal_force == pytest.approx(right.normal_force, rel=1e-9)
    assert left.max_pressure == pytest.approx(right.max_pressure, rel=1e-9)
    np.testing.assert_allclose(left.half_length, right.half_length, rtol=1e-9, atol=1e-12)
    plus = nonhertzian.patches(wheel, rail, 0.003, vertical_force=60e3, flange_back=1.360)
    minus = nonhertzian.patches(wheel, rail, -0.003, vertical_force=60e3, flange_back=1.360)
    for a, b in ((plus.of_side(0), minus.of_side(1)), (plus.of_side(1), minus.of_side(0))):
        assert [p.normal_force for p in a] == pytest.approx([p.normal_force for p in b], 1e-9)
        assert [p.wheel_position for p in a] == pytest.approx(
            [p.wheel_position for p in b], abs=1e-9
        )


@pytest.mark.parametrize("y", [0.0, 0.004, 0.0055, 0.007])
def test_the_patches_carry_the_vertical_load(s1002, y):
    wheel, rail = s1002
    loads = (70e3, 55e3)
    c = nonhertzian.patches(wheel, rail, y, vertical_force=loads, flange_back=1.360)
    for side, q in enumerate(loads):
        carried = sum(p.normal_force * math.cos(p.contact_angle) for p in c.of_side(side))
        assert carried == pytest.approx(q, rel=1e-6)
    # Flange contact on the left wheel beyond the flange's onset: a steep, narrow patch.
    if y >= 0.007:
        (flange,) = c.of_side(0)
        assert math.degrees(flange.contact_angle) > 50.0
        assert flange.width < 0.2 * 2 * flange.half_length.max()


def test_creep_forces_have_their_limits(s1002):
    wheel, rail = s1002
    c = nonhertzian.patches(wheel, rail, 0.0, vertical_force=60e3, flange_back=1.360)
    p = c.patches[0]
    mu, n = 0.3, p.normal_force
    # Small creepage, all stick: each strip carries the traction rate xi / L1 over its
    # length, Fx = -(xi / L1) sum 2 x_l^2 ds, with L1 = 8 a / (3 C11 G) of the patch's
    # flexibility ellipse (on an ellipse this is Kalker's linear theory).
    a_e, b_e = p.area / (math.pi * 0.5 * p.width), 0.5 * p.width
    k = contact.kalker_coefficients(a_e, b_e, STEEL_POISSON)
    l1 = 8 * a_e / (3 * float(k.c11) * STEEL_SHEAR_MODULUS)
    xi = 1e-6
    f = p.creep_forces(xi, 0.0, 0.0, friction=mu, cells=80)
    linear = -xi / l1 * 2 * np.sum(p.half_length**2) * p.ds
    assert float(f.fx) == pytest.approx(linear, rel=1e-3)
    # Large creepage: full sliding at mu N, opposite to the creepage.
    f = p.creep_forces(-0.05, 0.0, 0.0, friction=mu, cells=80)
    assert float(f.fx) == pytest.approx(mu * n, rel=1e-6)
    # Odd in the creepages.
    a, b = p.creep_forces(1e-3, -5e-4, 0.2), p.creep_forces(-1e-3, 5e-4, -0.2)
    assert float(a.fx) == pytest.approx(-float(b.fx), rel=1e-9)
    assert float(a.fy) == pytest.approx(-float(b.fy), rel=1e-9)


@settings(max_examples=40, deadline=None)
@given(
    xi=st.floats(-0.02, 0.02),
    eta=st.floats(-0.02, 0.02),
    phi=st.floats(-3.0, 3.0),
)
def test_creep_forces_never_exceed_friction(xi, eta, phi):
    s, depth = hertzian_overlap(1.1, 0.4, 8e-5, 301)
    (p,) = nonhertzian.normal_patch(s, depth, 1.1)
    f = p.creep_forces(xi, eta, phi, friction=0.35)
    assert math.hypot(float(f.fx), float(f.fy)) <= 0.35 * p.normal_force * (1 + 1e-9)


def test_bad_input_is_refused_by_name(s1002):
    wheel, rail = s1002
    s, depth = hertzian_overlap(1.0, 1.0, 5e-5, 101)
    bad = depth.copy()
    bad[50] = np.nan
    with pytest.raises(InvalidArgumentError, match="depth"):
        nonhertzian.normal_patch(s, bad, 1.0)
    with pytest.raises(InvalidArgumentError, match="curvature"):
        nonhertzian.normal_patch(s, depth, -1.0)
    with pytest.raises(InvalidArgumentError, match="end of the sampled section"):
        nonhertzian.normal_patch(s, depth + 1.0, 1.0)
    with pytest.raises(InvalidArgumentError, match="equal steps"):
        nonhertzian.normal_patch(s**3, depth, 1.0)
    assert nonhertzian.normal_patch(s, depth - 1.0, 1.0) == ()
    with pytest.raises(InvalidArgumentError, match="vertical_force"):
        nonhertzian.patches(wheel, rail, 0.0, vertical_force=-1.0)
    with pytest.raises(InvalidArgumentError, match="exactly one"):
        nonhertzian.patches(wheel, rail, 0.0)
    with pytest.raises(InvalidArgumentError, match="wheel"):
        nonhertzian.patches(rail, rail, 0.0, vertical_force=1e4)
    with pytest.raises(InvalidArgumentError, match="cells"):
        nonhertzian.normal_patch(s, depth, 1.0)[0].creep_forces(0.0, 0.0, 0.0, cells=1)


@pytest.fixture(scope="module")
def hertzian_runs():
    """The unpowered car on a disturbed tangent with a 1:40 cone on a 300 mm crown, by
    both contact models: every patch of the table is a Hertz ellipse."""
    from railwear import car_model, vehicle

    car = car_model.Car.preset("unpowered")
    runs = {
        model: vehicle.simulate(
            car,
            None,
            cone_wheel(),
            circle_rail(),
            length=120.0,
            initial_lateral=2e-3,
            contact_model=model,
        )
        for model in ("hertz", "kik-piotrowski")
    }
    return car, runs["hertz"], runs["kik-piotrowski"]


def test_on_hertzian_profiles_the_dynamics_run_as_with_hertz(hertzian_runs):
    # The non-Hertzian table must give the Hertz run (all wheels).
    car, hz, kp = hertzian_runs
    scale = float(car.static_wheel_load)
    for name in ("normal_force", "fx", "fy"):
        a, b = getattr(hz, name)[:, :, 0], getattr(kp, name)[:, :, 0]
        assert np.max(np.abs(a - b)) < 5e-3 * scale, name
    for name in ("a", "b"):
        a, b = getattr(hz, name)[:, :, 0], getattr(kp, name)[:, :, 0]
        np.testing.assert_allclose(b, a, rtol=5e-3)
    lateral = [r.coordinates[:, 1] for r in (hz, kp)]
    assert np.max(np.abs(lateral[0] - lateral[1])) < 0.02 * 2e-3
    assert hz.patch_shapes is None and kp.patch_shapes is not None


@pytest.mark.parametrize("bound", ["parabolic", "elliptic"])
def test_on_hertzian_profiles_the_wear_on_the_patches_is_the_hertz_wear(hertzian_runs, bound):
    # The same runs' wear: the Hertz run's on its ellipses, the non-Hertzian run's on its
    # patches' own strips (each sample's table patch scaled to its load). Claimed: the
    # volume within 0.5 % and the worn depth within 1 % of its peak (measured 0.05 % and
    # 0.27 %, both bounds).
    from railwear import wear

    _, hz, kp = hertzian_runs
    wheel = cone_wheel()

    def accumulate(r, shapes):
        keep = r.position > 40.0
        s = np.interp(r.wheel_y, wheel.y, wheel.arc_length)
        return wear.accumulate(
            *(getattr(r, n)[keep] for n in ("normal_force", "a", "b", "xi", "eta", "phi")),
            s[keep],
            r.radius[keep],
            r.speed,
            dt=float(r.time[1] - r.time[0]),
            grid=(0.0, 2e-4, 700),
            lateral_sign=wear.wheel_lateral_sign(8),
            traction_bound=bound,
            shapes=r.patch_shapes.table if shapes else None,
            shape_index=r.patch_shapes.index(r.table_y, r.normal_force)[keep] if shapes else None,
        )

    e, p = accumulate(hz, False), accumulate(kp, True)
    assert p.volume == pytest.approx(e.volume, rel=5e-3)
    assert np.max(np.abs(p.depth - e.depth)) < 1e-2 * e.depth.max()
    # Without the shapes the same samples wear differently (the patches are used).
    assert accumulate(kp, False).volume != p.volume


def test_bad_patch_shapes_are_refused_by_name(hertzian_runs):
    from railwear import wear

    _, _, kp = hertzian_runs
    args = (kp.normal_force[:5], kp.a[:5], kp.b[:5], 0.0, 0.0, 0.0, 0.0, 0.46, 83.3)
    index = kp.patch_shapes.index(kp.table_y, kp.normal_force)[:5]
    kw = {"dt": 1e-3, "grid": (-0.02, 2e-4, 200), "shapes": kp.patch_shapes.table}
    with pytest.raises(InvalidArgumentError, match="shape_index"):
        wear.accumulate(*args, **kw)
    with pytest.raises(InvalidArgumentError, match="shape"):
        wear.accumulate(*args, **kw, shape_index=np.full(index.shape, 10**7))
    with pytest.raises(InvalidArgumentError, match="integers"):
        wear.accumulate(*args, **kw, shape_index=index + 0.5)
    broken = kp.patch_shapes.table.copy()
    broken[0, 1] = 1.0  # the pressure centre outside its patch
    with pytest.raises(InvalidArgumentError, match="shape lo"):
        wear.accumulate(*args, **{**kw, "shapes": broken}, shape_index=index)
    with pytest.raises(InvalidArgumentError, match="carter"):
        wear.accumulate(*args, **kw, shape_index=index, slip_model="rigid")


def test_on_worn_like_s1002_the_patches_carry_the_car(s1002):
    # On S1002 / 60E1 at 1360 mm the centred contact is conformal: Hertz finds a tread
    # contact and a second one beside it, the non-Hertzian table one wide patch; both
    # carry the car's weight.
    from railwear import car_model, vehicle

    wheel, rail = s1002
    car = car_model.Car.preset("unpowered")
    r = vehicle.simulate(
        car, None, wheel, rail, length=60.0, flange_back=1.360, contact_model="kik-piotrowski"
    )
    total = r.track_fz[-50:].sum(axis=(1, 2)).mean()
    assert abs(total) == pytest.approx(8 * float(car.static_wheel_load), rel=2e-3)
    assert np.all(r.normal_force[-50:, :, 1] == 0.0)
    with pytest.raises(InvalidArgumentError, match="contact model"):
        vehicle.simulate(car, None, wheel, rail, length=10.0, contact_model="winkler")


def test_a_hollow_worn_tread_has_its_patches_everywhere():
    # The unpowered car's LMA wheel worn 49,500 km (tests/data/README.md): around
    # y = -1.1 mm a neighbouring lens reached into a section's margin and made it look
    # open; every shift must solve and carry the wheel load. At -1.1 mm a third, small
    # lens appears under the load: the carried load jumps there, by 8 N (the nearer side
    # of the jump is taken), hence 1e-3 rather than the solver's 1e-7.
    from pathlib import Path

    data = np.loadtxt(
        Path(__file__).parent / "data" / "worn" / "lma_unpowered_49500km.csv",
        delimiter=",",
        skiprows=1,
    )
    wheel = Profile(data[:, 0], data[:, 1], "wheel", "worn LMA")
    rail = profiles.load("60E1")
    for y in np.arange(-1.3, -0.9, 0.05) * 1e-3:
        c = nonhertzian.patches(wheel, rail, y, vertical_force=68.75e3, samples=200)
        for side in (0, 1):
            carried = sum(p.normal_force * math.cos(p.contact_angle) for p in c.of_side(side))
            assert carried == pytest.approx(68.75e3, rel=1e-3)


def test_a_non_hertzian_cycle_step_runs_and_refuses_other_slip_models():
    # Wiring: one step of the unpowered car on the cases cut to 200 m with the
    # non-Hertzian contact, its wear on the patches (a smoke test of the chain; the
    # physics is checked above and measured over the full cycle in VALIDATION.md).
    from concurrent.futures import ThreadPoolExecutor

    from railwear import config, cycle

    cfg = config.Cycle(
        cars=("unpowered",),
        total_distance=1500e3,
        numerics=config.Numerics(case_length=200.0),
        contact_model="kik-piotrowski",
    )
    with ThreadPoolExecutor(2) as pool:
        r = cycle.run_cycle(cfg, None, executor=pool, progress=False)
    depth = r.total_depth("unpowered")
    assert np.all(np.isfinite(depth)) and depth.max() > 0
    rigid = cfg.updated({"wear.slip_model": "rigid"})
    with pytest.raises(InvalidArgumentError, match="wear.slip_model"):
        rigid.validate()
