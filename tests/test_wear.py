"""Wear: Archard against Eq. 1, Jendel's map, the T-gamma law, accumulation on the profile."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from railwear import contact, wear
from railwear.errors import InvalidArgumentError
from railwear.materials import STEEL_POISSON, STEEL_SHEAR_MODULUS

H = wear.HARDNESS
V = 83.3  # 300 km/h, m/s
# The typical tread contact of the brief: 6 x 4 mm, 70 kN, xi = 1e-3.
A, B, N, XI = 6e-3, 4e-3, 7e4, 1e-3

semi = st.floats(3e-3, 1e-2)
load = st.floats(1e4, 1.5e5)
bound = st.sampled_from(["parabolic", "elliptic"])


def saturation(a, b, n, mu=0.3):
    """Creepage at which the linear theory reaches mu N: 3 mu N / (G a b C11)."""
    c11 = contact.kalker_coefficients(a, b, STEEL_POISSON).c11
    return 3 * mu * n / (STEEL_SHEAR_MODULUS * a * b * c11)


# (a) Archard's Eq. 1 in full sliding ------------------------------------------------------
#
# In full sliding every point of the patch slides with the rigid slip w = (xi, eta) (no
# spin), at the slip velocity |w| V. A point crossing the patch along the strip at y takes
# 2 a(y) / V and slides |w| 2 a(y). While the wheel rolls the patch length 2a (one passage)
# the whole load N slides the distance D = |w| 2a relative to the rail: Eq. 1 gives the
# volume K N D / H. FASTSIM's slip is the rigid slip plus an elastic part (the traction
# following its bound); over a strip the elastic part integrates to zero against the
# pressure by symmetry, so the check holds to round-off, on every grid.
#
# With both creepages at once FASTSIM's traction leans off the slip by its two
# flexibilities (L1 != L2) near the leading edge, and does up to 0.1 % less work.


@given(
    a=semi,
    b=semi,
    n=load,
    mag=st.floats(0.2, 1.0),
    ang=st.floats(0.0, 2 * math.pi),
    k=st.floats(1e-5, 1e-2),
    g=st.integers(5, 40),
    tb=bound,
)
def test_archard_volume_in_full_sliding(a, b, n, mag, ang, k, g, tb):
    assert mag > 3 * saturation(a, b, n)  # full sliding
    xi, eta = mag * math.cos(ang), mag * math.sin(ang)
    w = wear.patch_wear(
        a, b, n, (xi, eta, 0.0), V, law=wear.JendelMap.constant(k), nx=g, ny=g, traction_bound=tb
    )
    d = mag * 2 * a  # sliding distance of one passage, m
    assert w.volume == pytest.approx(k * n * d / H, rel=0.01)
    assert w.volume_rate * 2 * a == pytest.approx(w.volume, rel=1e-12)
    assert float(np.sum(w.depth)) * (2 * b / g) == pytest.approx(w.volume_rate, rel=1e-12)


def test_full_sliding_slip_is_the_rigid_slip_for_combined_creepage():
    xi, eta = math.cos(1.0), math.sin(1.0)
    r = contact.fastsim(A, A, N, (xi, eta, 0.0))
    np.testing.assert_allclose(np.hypot(r.sx, r.sy), 1.0, rtol=0.02)
    w = wear.patch_wear(A, A, N, (xi, eta, 0.0), V, law=wear.JendelMap.constant(1e-3))
    assert w.volume == pytest.approx(1e-3 * N * 2 * A / H, rel=0.01)


def test_archard_numbers_of_the_typical_contact():
    # Full sliding at xi = 0.1: K N D / H with K = 1e-3, D = 0.1 x 12 mm, H = 2.94 GPa.
    k = 1e-3
    expected = k * N * 0.1 * 2 * A / H
    assert expected == pytest.approx(2.8552e-11, rel=1e-4)  # m^3
    for g in (10, 20, 40):
        w = wear.patch_wear(A, B, N, (0.1, 0.0, 0.0), V, law=wear.JendelMap.constant(k), nx=g, ny=g)
        assert w.volume == pytest.approx(expected, rel=1e-9)
        # Eq. 4: |Fx xi| = mu N |xi| in full sliding.
        assert w.energy == pytest.approx(0.3 * N * 0.1, rel=1e-9)


def test_paper_map_in_full_sliding_uses_k3_or_k4():
    # xi = 0.1 (full sliding) at rolling speeds giving slip velocities of 0.3 m/s (K3) and
    # 2 m/s (K4); the peak pressure 1.39 GPa is below 0.8 H = 2.35 GPa.
    xi = 0.1
    for v_slip, k in ((0.3, 35e-4), (2.0, 5.5e-4)):
        w = wear.patch_wear(A, B, N, (xi, 0.0, 0.0), v_slip / xi)
        assert w.volume == pytest.approx(k * N * xi * 2 * A / H, rel=1e-9)
    # Above 0.8 H, K1: a load of 5 MN on the same ellipse (p0 = 99 GPa, nonsense but a
    # clean check of the region: p > 0.8 H on all but the rim, which carries < 1e-4 of N).
    # At xi = 5 it slides fully (saturation near xi = 0.5 at this load).
    w = wear.patch_wear(A, B, 5e6, (5.0, 0.0, 0.0), 3.0)
    assert w.volume == pytest.approx(350e-4 * 5e6 * 5.0 * 2 * A / H, rel=0.01)


@pytest.mark.parametrize("xi,regime", [(0.1, "mild"), (0.5, "severe")])
def test_t_gamma_in_full_sliding(xi, regime):
    w = wear.patch_wear(A, B, N, (xi, 0.0, 0.0), V, law="t-gamma")
    area_mm2 = math.pi * A * B * 1e6  # A = pi a b, mm^2
    t_gamma = 0.3 * N * xi  # |Fx xi| = mu N |xi|, N
    x = t_gamma / area_mm2  # N/mm^2
    rate = wear.usfd_wear_rate(x)  # ug/(m mm^2)
    if regime == "mild":
        assert 10.4 <= x <= 77.2 and rate == 55.0
    else:
        assert x > 77.2 and rate == pytest.approx(61.9 * x - 4778.7)
    assert w.energy == pytest.approx(t_gamma, rel=1e-9)
    # ug/m = 1e-9 kg/m, / density -> m^3 per metre rolled.
    assert w.volume_rate == pytest.approx(rate * area_mm2 * 1e-9 / wear.STEEL_DENSITY, rel=1e-9)
    assert float(np.sum(w.depth)) * 2 * B / 20 == pytest.approx(w.volume_rate, rel=1e-12)


def test_usfd_function():
    x = np.array([0.0, 5.0, 10.39, 10.4, 50.0, 77.2, 77.3, 100.0])
    expect = [0.0, 26.5, 5.3 * 10.39, 55.0, 55.0, 55.0, 61.9 * 77.3 - 4778.7, 1411.3]
    np.testing.assert_allclose(wear.usfd_wear_rate(x), expect, rtol=1e-12, atol=1e-9)
    assert wear.usfd_wear_rate(20.0) == 55.0
    with pytest.raises(InvalidArgumentError) as info:
        wear.usfd_wear_rate([1.0, float("nan")])
    assert (info.value.argument, info.value.index) == ("t_gamma_per_area", 1)


# (b) zero creepage, zero wear ---------------------------------------------------------


@given(a=semi, b=semi, n=load, tb=bound, law=st.sampled_from(["t-gamma", None]))
def test_zero_creepage_gives_zero_wear(a, b, n, tb, law):
    w = wear.patch_wear(a, b, n, (0.0, 0.0, 0.0), V, law=law, traction_bound=tb)
    assert w.volume == 0.0 and w.energy == 0.0
    assert not np.any(w.depth)


def test_zero_creepage_accumulates_nothing():
    r = wear.accumulate(N, A, B, 0.0, 0.0, 0.0, 0.0, 0.43, V, dt=0.01, grid=(-0.01, 1e-4, 201))
    assert r.volume == 0.0 and not np.any(r.depth) and r.energy == 0.0
    assert r.contacts == 1 and r.contact_time == 0.01


# (c) monotone in creepage in partial slip -----------------------------------------------


@given(
    a=semi,
    b=semi,
    n=load,
    tb=bound,
    fr=st.lists(st.floats(0.0, 0.9), min_size=2, max_size=8),
    ang=st.floats(0.0, 2 * math.pi),
)
def test_wear_grows_with_creepage_in_partial_slip(a, b, n, tb, fr, ang):
    # Constant K (plain Archard): the wear map's K4 < K3 makes the paper's wear fall when
    # the slip velocity passes 0.7 m/s, which is physics, not a defect.
    sat = saturation(a, b, n)
    cs = sorted(fr)
    vols = [
        wear.patch_wear(
            a,
            b,
            n,
            (c * sat * math.cos(ang), c * sat * math.sin(ang), 0.0),
            V,
            law=wear.JendelMap.constant(1e-3),
            traction_bound=tb,
        ).volume
        for c in cs
    ]
    assert np.all(np.diff(vols) >= -1e-12 * max(vols[-1], 1e-300))


def test_paper_map_wear_grows_with_creepage_below_v2():
    # At 40 m/s every cell's slip velocity stays below v2 = 0.7 m/s up to xi = 4e-3.
    xs = np.linspace(0.0, 4e-3, 41)
    vols = [wear.patch_wear(A, B, N, (x, 0.0, 0.0), 40.0).volume for x in xs]
    assert vols[0] == 0.0 and np.all(np.diff(vols) > 0)


# (d) Jendel's map -----------------------------------------------------------------------


def expected_region(p, v, h, m):
    if p > m.pressure_ratio * h:
        return 0
    v = abs(v)
    if v < m.v1:
        return 1
    return 2 if v <= m.v2 else 3


@given(
    p=st.floats(0.0, 5e9),
    v=st.floats(-3.0, 3.0),
    h=st.floats(1e9, 4e9),
    preset=st.sampled_from(["paper", "lower", "upper"]),
)
def test_map_selects_the_region(p, v, h, preset):
    m = getattr(wear.JendelMap, preset)()
    assert m.coefficient(p, v, h) == m.k[expected_region(p, v, h, m)]


@given(
    k=st.lists(st.floats(0.0, 1e-1), min_size=4, max_size=4),
    ratio=st.floats(0.1, 2.0),
    v1=st.floats(0.0, 1.0),
    dv=st.floats(0.0, 1.0),
    p=st.lists(st.floats(0.0, 8e9), min_size=1, max_size=20),
    v=st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=20),
)
def test_map_is_piecewise_constant(k, ratio, v1, dv, p, v):
    m = wear.JendelMap(k=tuple(k), pressure_ratio=ratio, v1=v1, v2=v1 + dv)
    pp, vv = np.meshgrid(p, v)
    out = m.coefficient(pp, vv)
    assert out.shape == pp.shape
    for pi, vi, ki in zip(pp.ravel(), vv.ravel(), out.ravel(), strict=True):
        assert ki == m.k[expected_region(pi, vi, H, m)]


def test_map_boundaries_and_presets():
    m = wear.JendelMap.paper()
    assert m.k == pytest.approx((350e-4, 5.5e-4, 35e-4, 5.5e-4))
    assert (m.pressure_ratio, m.v1, m.v2) == (0.8, 0.2, 0.7)
    assert wear.JendelMap.lower().k == pytest.approx((300e-4, 1e-4, 30e-4, 1e-4))
    assert wear.JendelMap.upper().k == pytest.approx((400e-4, 10e-4, 40e-4, 10e-4))
    p_k1 = np.nextafter(0.8 * H, np.inf)
    cases = [
        (0.8 * H, 0.0, 5.5e-4),  # p = 0.8 H is not K1
        (p_k1, 0.0, 350e-4),
        (p_k1, 5.0, 350e-4),  # K1 at any sliding velocity
        (1e9, np.nextafter(0.2, 0.0), 5.5e-4),
        (1e9, 0.2, 35e-4),  # 0.2 <= v <= 0.7 is K3
        (1e9, 0.7, 35e-4),
        (1e9, np.nextafter(0.7, 1.0), 5.5e-4),
        (1e9, -0.5, 35e-4),  # the magnitude counts
    ]
    for p, v, k in cases:
        assert m.coefficient(p, v) == k, (p, v)
    assert isinstance(m.coefficient(1e9, 0.3), float)
    assert wear.JendelMap.constant(2e-3).k == (2e-3,) * 4


def test_bounds_bracket_the_paper_wear():
    lo, mid, hi = (
        wear.patch_wear(A, B, N, (XI, 2e-4, 0.2), V, law=m).volume
        for m in (wear.JendelMap.lower(), wear.JendelMap.paper(), wear.JendelMap.upper())
    )
    assert 0 < lo < mid < hi


# (e) accumulation on the wheel profile ----------------------------------------------------

GRID = wear.ProfileGrid.spanning(-0.02, 0.02, 2.5e-4)


def random_samples(m, seed=5):
    rng = np.random.default_rng(seed)
    normal = rng.uniform(4e4, 9e4, m)
    normal[::7] = 0.0  # absent second contacts
    return dict(
        normal_force=normal,
        a=np.where(normal > 0, rng.uniform(4e-3, 8e-3, m), 0.0),
        b=np.where(normal > 0, rng.uniform(3e-3, 6e-3, m), 0.0),
        xi=rng.uniform(-2e-3, 2e-3, m),
        eta=rng.uniform(-1e-3, 1e-3, m),
        phi=rng.uniform(-0.5, 0.5, m),
        profile_position=rng.uniform(-8e-3, 8e-3, m),
        radius=np.full(m, 0.43),
        speed=V,
    )


def test_deposit_conserves_volume():
    s = random_samples(5000)
    r = wear.accumulate(**s, dt=2e-3, grid=GRID)
    assert r.off_grid_volume == 0.0 and r.volume > 0
    deposited = float(r.depth.sum()) * GRID.ds * 2 * math.pi * 0.43
    assert deposited == pytest.approx(r.volume, rel=1e-9)
    # The total is the sum of the patches' volumes per metre rolled times V dt.
    k = 1
    assert s["normal_force"][k] > 0
    one = wear.accumulate(
        **{key: (v[k] if np.ndim(v) else v) for key, v in s.items()}, dt=2e-3, grid=GRID
    )
    w = wear.patch_wear(
        s["a"][k], s["b"][k], s["normal_force"][k], (s["xi"][k], s["eta"][k], s["phi"][k]), V
    )
    assert one.volume == pytest.approx(w.volume_rate * V * 2e-3, rel=1e-12)
    assert one.mean_energy == pytest.approx(w.energy, rel=1e-12)
    assert one.energy == pytest.approx(w.energy * V * 2e-3, rel=1e-12)
    assert r.contacts == 5000 - len(range(0, 5000, 7))


def test_single_sample_deposit_is_the_strip_depth_spread_over_the_circumference():
    dt, r0 = 1e-3, 0.43
    w = wear.patch_wear(A, B, N, (XI, 0.0, 0.0), V)
    grid = wear.ProfileGrid(-B + 0.5 * (2 * B / 20), 2 * B / 20, 20)  # bins = strips
    r = wear.accumulate(N, A, B, XI, 0.0, 0.0, 0.0, r0, V, dt=dt, grid=grid)
    np.testing.assert_allclose(r.s, w.y, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.depth, w.depth * V * dt / (2 * math.pi * r0), rtol=1e-9)


def test_symmetric_input_gives_symmetric_deposit():
    # Mirror pairs: (xi, eta, phi) at s_c and (xi, -eta, -phi) at -s_c, on a grid
    # symmetric about 0.
    rng = np.random.default_rng(2)
    m = 200
    xi = rng.uniform(-2e-3, 2e-3, m)
    eta = rng.uniform(-1e-3, 1e-3, m)
    phi = rng.uniform(-0.5, 0.5, m)
    sc = rng.uniform(-6e-3, 6e-3, m)
    a, b = rng.uniform(4e-3, 8e-3, m), rng.uniform(3e-3, 6e-3, m)
    both = lambda x, sign=1.0: np.concatenate([x, sign * x])  # noqa: E731
    grid = wear.ProfileGrid(-0.02, 2.5e-4, 161)
    r = wear.accumulate(
        7e4, both(a), both(b), both(xi), both(eta, -1), both(phi, -1), both(sc, -1), 0.43, V,
        dt=2e-3, grid=grid,
    )  # fmt: skip
    assert r.depth.max() > 0
    np.testing.assert_allclose(r.depth, r.depth[::-1], rtol=0, atol=1e-9 * r.depth.max())
    # And a single contact without spin and lateral creepage is symmetric by itself.
    one = wear.accumulate(N, A, B, XI, 0.0, 0.0, 0.0, 0.43, V, dt=2e-3, grid=grid)
    np.testing.assert_allclose(one.depth, one.depth[::-1], rtol=0, atol=1e-12 * one.depth.max())


def test_lateral_sign_mirrors_the_deposit():
    grid = wear.ProfileGrid(-0.02, 2.5e-4, 161)
    kw = dict(dt=2e-3, grid=grid)
    plus = wear.accumulate(N, A, B, XI, 3e-4, 0.4, 4e-3, 0.43, V, **kw)
    minus = wear.accumulate(N, A, B, XI, 3e-4, 0.4, -4e-3, 0.43, V, lateral_sign=-1.0, **kw)
    assert plus.depth.max() > 0
    np.testing.assert_allclose(minus.depth, plus.depth[::-1], rtol=0, atol=1e-9 * plus.depth.max())
    # ... a real test: spin and lateral creepage make the patch's wear asymmetric.
    w = wear.patch_wear(A, B, N, (XI, 3e-4, 0.4), V)
    assert not np.allclose(w.depth, w.depth[::-1], rtol=0.05, atol=0)
    sign = wear.wheel_lateral_sign(4)
    assert sign.shape == (4, 1) and list(sign.ravel()) == [1.0, -1.0, 1.0, -1.0]


def test_accumulate_is_deterministic():
    s = random_samples(20_000, seed=11)
    r1 = wear.accumulate(**s, dt=2e-3, grid=GRID)
    r2 = wear.accumulate(**s, dt=2e-3, grid=GRID)
    assert r1.depth.tobytes() == r2.depth.tobytes()
    assert (r1.volume, r1.energy, r1.mean_energy) == (r2.volume, r2.energy, r2.mean_energy)


def test_grid_refinement_changes_the_depth_little():
    # The typical contact, spread over contact positions so that the deposit is a band.
    sc = np.linspace(-3e-3, 3e-3, 61)
    grid = wear.ProfileGrid.spanning(-0.012, 0.012, 2.5e-4)
    res = {
        g: wear.accumulate(N, A, B, XI, 0.0, 0.0, sc, 0.43, V, dt=2e-3, grid=grid, nx=g, ny=g)
        for g in (20, 40)
    }
    d20, d40 = res[20].depth, res[40].depth
    assert d40.max() > 0
    assert abs(d20.max() / d40.max() - 1) < 0.05
    assert abs(res[20].volume / res[40].volume - 1) < 0.05
    assert np.abs(d20 - d40).sum() / d40.sum() < 0.05
    # The passage volume of the single patch as well (it converges fast: under 1 %).
    v = [wear.patch_wear(A, B, N, (XI, 0, 0), V, nx=g, ny=g).volume for g in (20, 40, 160)]
    assert abs(v[0] / v[2] - 1) < 0.01 and abs(v[1] / v[2] - 1) < 0.01


def test_vehicle_shaped_arrays_and_absent_contacts():
    # (samples, wheels, contact slots) with the second slot absent (all zero).
    n, wheels = 50, 4
    rng = np.random.default_rng(4)
    shape = (n, wheels, 2)
    normal = np.zeros(shape)
    normal[..., 0] = rng.uniform(5e4, 8e4, (n, wheels))
    a = np.where(normal > 0, 6e-3, 0.0)
    b = np.where(normal > 0, 4e-3, 0.0)
    xi = np.where(normal > 0, rng.uniform(-1e-3, 1e-3, shape), 0.0)
    wy = np.where(normal > 0, rng.uniform(-3e-3, 3e-3, shape), 0.0)
    radius = np.where(normal > 0, 0.43, 0.0)
    kw = dict(dt=2e-3, grid=GRID, lateral_sign=wear.wheel_lateral_sign(wheels))
    r = wear.accumulate(normal, a, b, xi, 0.0, 0.1, wy, radius, V, **kw)
    assert r.contacts == n * wheels and r.volume > 0
    first = (slice(None), slice(None), 0)
    r0 = wear.accumulate(
        normal[first], a[first], b[first], xi[first], 0.0, 0.1, wy[first], radius[first], V,
        dt=2e-3, grid=GRID, lateral_sign=wear.wheel_lateral_sign(wheels).ravel(),
    )  # fmt: skip
    np.testing.assert_allclose(r.depth, r0.depth, rtol=1e-12, atol=0)
    assert r.volume == pytest.approx(r0.volume, rel=1e-12)
    # Twice the duration, twice the wear.
    r2 = wear.accumulate(normal, a, b, xi, 0.0, 0.1, wy, radius, V, **{**kw, "dt": 4e-3})
    np.testing.assert_allclose(r2.depth, 2 * r.depth, rtol=1e-12)


def test_off_grid_wear_is_reported():
    grid = wear.ProfileGrid(0.0, 2.5e-4, 20)  # covers -0.125 .. 4.875 mm
    r = wear.accumulate(N, A, B, XI, 0.0, 0.0, 0.0, 0.43, V, dt=2e-3, grid=grid)
    total = float(r.depth.sum()) * grid.ds * 2 * math.pi * 0.43 + r.off_grid_volume
    assert 0.3 * r.volume < r.off_grid_volume < 0.7 * r.volume
    assert total == pytest.approx(r.volume, rel=1e-9)


def test_t_gamma_accumulates_too():
    s = random_samples(2000)
    r = wear.accumulate(**s, dt=2e-3, grid=GRID, law="t-gamma")
    deposited = float(r.depth.sum()) * GRID.ds * 2 * math.pi * 0.43
    assert r.volume > 0 and deposited == pytest.approx(r.volume, rel=1e-9)


def test_region_depths_give_any_map_with_the_same_boundaries():
    s = random_samples(5000, seed=3)
    paper = wear.accumulate(**s, dt=2e-3, grid=GRID)
    assert paper.region_depth.shape == (4, GRID.n)
    assert (paper.region_depth.max(axis=1) > 0).sum() >= 2
    scale = paper.depth.max()
    np.testing.assert_allclose(
        paper.depth_with(wear.JendelMap.paper()), paper.depth, atol=1e-12 * scale
    )
    for name in ("lower", "upper"):
        law = getattr(wear.JendelMap, name)()
        direct = wear.accumulate(**s, dt=2e-3, grid=GRID, law=law)
        np.testing.assert_allclose(paper.depth_with(law), direct.depth, atol=1e-12 * scale)
    lo, hi = (paper.depth_with(getattr(wear.JendelMap, n)()) for n in ("lower", "upper"))
    assert np.all(lo <= paper.depth) and np.all(paper.depth <= hi)
    other = wear.JendelMap(k=(1e-2, 1e-4, 1e-3, 1e-4), v1=0.3)
    with pytest.raises(InvalidArgumentError) as info:
        paper.depth_with(other)
    assert info.value.argument == "law"
    tg = wear.accumulate(**s, dt=2e-3, grid=GRID, law="t-gamma")
    assert tg.region_depth.shape[0] == 0
    with pytest.raises(InvalidArgumentError):
        tg.depth_with(wear.JendelMap.paper())


# (f) bad input ----------------------------------------------------------------------------


def good():
    m = 30
    return dict(
        normal_force=np.full(m, N),
        a=np.full(m, A),
        b=np.full(m, B),
        xi=np.full(m, XI),
        eta=np.zeros(m),
        phi=np.zeros(m),
        profile_position=np.zeros(m),
        radius=np.full(m, 0.43),
        speed=np.full(m, V),
    )


@pytest.mark.parametrize(
    "name,value",
    [
        ("normal_force", -1.0),
        ("normal_force", float("nan")),
        ("a", 0.0),
        ("b", float("inf")),
        ("xi", float("nan")),
        ("eta", float("inf")),
        ("phi", float("nan")),
        ("profile_position", float("nan")),
        ("radius", 0.0),
        ("speed", -83.0),
        ("speed", 0.0),
    ],
)
def test_bad_entry_names_argument_and_index(name, value):
    kw = good()
    kw[name][17] = value
    with pytest.raises(InvalidArgumentError) as info:
        wear.accumulate(**kw, dt=2e-3, grid=GRID)
    assert (info.value.argument, info.value.index) == (name, 17)
    assert f"`{name}`" in str(info.value)


def test_bad_dt_sign_and_absent_contacts():
    kw = good()
    dt = np.full(30, 2e-3)
    dt[3] = -1.0
    with pytest.raises(InvalidArgumentError) as info:
        wear.accumulate(**kw, dt=dt, grid=GRID)
    assert (info.value.argument, info.value.index) == ("dt", 3)
    sign = np.ones(30)
    sign[5] = 0.5
    with pytest.raises(InvalidArgumentError) as info:
        wear.accumulate(**kw, dt=2e-3, grid=GRID, lateral_sign=sign)
    assert (info.value.argument, info.value.index) == ("lateral_sign", 5)
    # Absent contacts may carry zero ellipses and radii, but no NaN.
    kw["normal_force"][8] = 0.0
    kw["a"][8] = kw["radius"][8] = 0.0
    wear.accumulate(**kw, dt=2e-3, grid=GRID)
    kw["xi"][8] = float("nan")
    with pytest.raises(InvalidArgumentError) as info:
        wear.accumulate(**kw, dt=2e-3, grid=GRID)
    assert (info.value.argument, info.value.index) == ("xi", 8)


@pytest.mark.parametrize(
    "opts,name",
    [
        (dict(hardness=0.0), "hardness"),
        (dict(hardness=float("nan")), "hardness"),
        (dict(friction=-0.3), "friction"),
        (dict(poisson=0.7), "poisson"),
        (dict(nx=0), "nx"),
        (dict(traction_bound="square"), "traction_bound"),
        (dict(law="usfd"), "law"),
        (dict(law=wear.JendelMap(k=(1e-3, -1e-3, 1e-3, 1e-3))), "k2"),
        (dict(law=wear.JendelMap(k=(1e-3,) * 4, v1=0.7, v2=0.2)), "v2"),
        (dict(law=wear.JendelMap(k=(1e-3,) * 4, pressure_ratio=0.0)), "pressure_ratio"),
        (dict(grid=(0.0, 0.0, 10)), "ds"),
        (dict(grid=(float("nan"), 1e-4, 10)), "s0"),
        (dict(grid=(0.0, 1e-4, 0)), "n"),
        (dict(grid=(0.0, 1e-4, 2.5)), "n"),
        (dict(grid="fine"), "grid"),
    ],
)
def test_bad_settings(opts, name):
    kw = dict(dt=2e-3, grid=GRID) | opts
    with pytest.raises(InvalidArgumentError) as info:
        wear.accumulate(**good(), **kw)
    assert info.value.argument == name


def test_bad_patch_input_and_shapes():
    for args, name in [
        ((0.0, B, N), "a"),
        ((A, B, 0.0), "normal_force"),
        ((A, B, float("nan")), "normal_force"),
    ]:
        with pytest.raises(InvalidArgumentError) as info:
            wear.patch_wear(*args, (XI, 0, 0), V)
        assert info.value.argument == name
    with pytest.raises(InvalidArgumentError) as info:
        wear.patch_wear(A, B, N, (XI, 0, 0), -V)
    assert info.value.argument == "speed"
    with pytest.raises(InvalidArgumentError) as info:
        wear.patch_wear(A, B, N, (XI, 0), V)
    assert info.value.argument == "creepages"
    with pytest.raises(InvalidArgumentError):
        wear.accumulate(np.ones(3), A, B, np.ones(4), 0, 0, 0, 0.43, V, dt=1e-3, grid=GRID)
    with pytest.raises(InvalidArgumentError) as info:
        wear.JendelMap.paper().coefficient([1e9, float("nan")], 0.1)
    assert (info.value.argument, info.value.index) == ("pressure", 1)


def test_empty_batch_still_checks_settings():
    e = np.zeros(0)
    r = wear.accumulate(e, e, e, e, e, e, e, e, V, dt=1e-3, grid=GRID)
    assert r.volume == 0.0 and r.depth.shape == (GRID.n,) and r.mean_energy == 0.0
    with pytest.raises(InvalidArgumentError) as info:
        wear.accumulate(e, e, e, e, e, e, e, e, V, dt=1e-3, grid=GRID, hardness=-1.0)
    assert info.value.argument == "hardness"


def test_rigid_sliding_model_matches_full_sliding_and_drops_the_release_slip():
    k = wear.JendelMap.constant(1e-3)

    def vol(xi, model):
        return wear.patch_wear(
            6e-3, 4.8e-3, 7e4, (xi, 0.0, 0.0), 83.3, law=k, slip_model=model
        ).volume

    # Full sliding: the slip is the rigid slip, both models agree.
    assert vol(0.1, "rigid-sliding") == pytest.approx(vol(0.1, "rigid"), rel=1e-9)
    # Small creepage: FASTSIM's sliding distance is dominated by the release slip (wear
    # about linear in xi); without it the wear grows much faster (slip zone and slip
    # both grow with xi).
    f1, f2 = vol(1e-4, "rigid"), vol(2e-4, "rigid")
    r1, r2 = vol(1e-4, "rigid-sliding"), vol(2e-4, "rigid-sliding")
    assert r1 < 0.05 * f1
    assert r2 / r1 > 3.0 > f2 / f1
    with pytest.raises(InvalidArgumentError):
        wear.patch_wear(6e-3, 4.8e-3, 7e4, (1e-3, 0, 0), 83.3, slip_model="exact")
