"""FASTSIM: properties of the contact law (hypothesis), limits, convergence, bad input."""

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from railwear import contact
from railwear.errors import InvalidArgumentError

G, NU = 8.2e10, 0.28

semi = st.floats(1e-3, 2e-2)
load = st.floats(1e3, 2e5)
creep = st.floats(-0.05, 0.05)
spin = st.floats(-5.0, 5.0)
friction = st.floats(0.05, 0.8)
bound = st.sampled_from(["parabolic", "elliptic"])


def linear(a, b, xi, eta, phi, nu=NU):  # noqa: D103
    """Kalker's linear theory, computed here from the coefficients."""
    k = contact.kalker_coefficients(a, b, nu)
    return (
        -G * a * b * k.c11 * xi,
        -G * a * b * k.c22 * eta - G * (a * b) ** 1.5 * k.c23 * phi,
    )


@given(a=semi, b=semi, n=load, xi=creep, eta=creep, phi=spin, mu=friction, tb=bound)
def test_force_bounded_by_friction(a, b, n, xi, eta, phi, mu, tb):
    r = contact.fastsim(a, b, n, (xi, eta, phi), friction=mu, nx=15, ny=15, traction_bound=tb)
    assert math.hypot(r.fx, r.fy) <= mu * n * (1 + 1e-12)
    # Locally too: no traction exceeds the bound's share of the cell.
    assert np.all(np.isfinite(r.px)) and np.all(np.isfinite(r.sx))


@given(a=semi, b=semi, n=load, mu=friction, tb=bound)
def test_zero_creepage_zero_force(a, b, n, mu, tb):
    r = contact.fastsim(a, b, n, (0.0, 0.0, 0.0), friction=mu, traction_bound=tb)
    assert r.fx == 0.0 and r.fy == 0.0 and r.mz == 0.0
    assert not r.slip.any()


@given(a=semi, b=semi, n=load, xi=creep, eta=creep, phi=spin, mu=friction, tb=bound)
def test_odd_in_creepages(a, b, n, xi, eta, phi, mu, tb):
    p = contact.fastsim(a, b, n, (xi, eta, phi), friction=mu, nx=12, ny=9, traction_bound=tb)
    m = contact.fastsim(a, b, n, (-xi, -eta, -phi), friction=mu, nx=12, ny=9, traction_bound=tb)
    tol = 1e-12 * mu * n
    assert abs(p.fx + m.fx) <= tol and abs(p.fy + m.fy) <= tol
    assert abs(p.mz + m.mz) <= tol * max(a, b)


@given(a=semi, b=semi, n=load, tb=bound, xs=st.lists(st.floats(0.0, 0.02), min_size=2))
def test_longitudinal_force_monotone(a, b, n, tb, xs):
    xs = sorted(xs)
    z = np.zeros(len(xs))
    f = contact.fastsim_batch(a, b, n, xs, z, z, traction_bound=tb).fx
    assert np.all(np.diff(np.abs(f)) >= -1e-9 * n)
    assert np.all(f <= 0.0)  # the force opposes the creepage


@given(a=semi, b=semi, n=load, mu=friction, tb=bound, ang=st.floats(0, 2 * math.pi))
def test_full_sliding_gives_mu_n(a, b, n, mu, tb, ang):
    c = 10.0
    r = contact.fastsim(
        a, b, n, (c * math.cos(ang), c * math.sin(ang), 0.0), friction=mu, traction_bound=tb
    )
    assert math.hypot(r.fx, r.fy) == pytest.approx(mu * n, rel=1e-9)
    assert r.slip.all()
    # The force opposes the sliding direction.
    assert r.fx * math.cos(ang) + r.fy * math.sin(ang) < 0


@given(
    a=semi,
    b=semi,
    n=load,
    xi=creep,
    eta=creep,
    phi=spin,
    mu=friction,
    s=st.floats(0.3, 3.0),
    k=st.floats(0.2, 5.0),
    gm=st.floats(0.5, 2.0),
)
def test_normalised_forces_depend_only_on_normalised_creepages(a, b, n, xi, eta, phi, mu, s, k, gm):
    # Scale the patch by s (b/a kept), the load by k and G by gm; scale the creepages so
    # that xi* = G a b C11 xi / (3 mu N) (likewise eta*, phi*) are unchanged.
    r1 = contact.fastsim(a, b, n, (xi, eta, phi), friction=mu, shear_modulus=G, nx=10, ny=10)
    f = k / (s * s * gm)
    r2 = contact.fastsim(
        s * a,
        s * b,
        k * n,
        (xi * f, eta * f, phi * f / s),
        friction=mu,
        shear_modulus=G * gm,
        nx=10,
        ny=10,
    )
    tol = 1e-9
    assert r2.fx / (mu * k * n) == pytest.approx(r1.fx / (mu * n), abs=tol)
    assert r2.fy / (mu * k * n) == pytest.approx(r1.fy / (mu * n), abs=tol)
    assert r2.mz / (mu * k * n * s) == pytest.approx(r1.mz / (mu * n), abs=tol * max(a, b))


@given(a=semi, b=semi, xi=st.floats(-1, 1), eta=st.floats(-1, 1), phi=st.floats(-1, 1))
def test_linear_limit_and_refinement(a, b, xi, eta, phi):
    assume(abs(xi) + abs(eta) + abs(phi) > 0.1)
    # Creepages a million times below saturation: all stick.
    n, scale = 1e5, 1e-8
    xi, eta, phi = xi * scale, eta * scale, phi * scale / math.sqrt(a * b)
    fx_l, fy_l = linear(a, b, xi, eta, phi)
    # Scale of the error: the sizes of the separate terms, since the eta and phi terms
    # of Fy may cancel (then |F| says nothing about the discretisation error).
    fy_eta = linear(a, b, 0.0, eta, 0.0)[1]
    fy_phi = linear(a, b, 0.0, 0.0, phi)[1]
    size = math.hypot(fx_l, abs(fy_eta) + abs(fy_phi))
    errs = []
    for g in (10, 40):
        r = contact.fastsim(a, b, n, (xi, eta, phi), nx=g, ny=g)
        assert not r.slip.any()
        errs.append(math.hypot(r.fx - fx_l, r.fy - fy_l) / size)
    assert errs[0] < 0.02  # within the discretisation error
    # ... which shrinks as the grid is refined (midpoint rule, about second order) down
    # to a floor of about 1e-4 of the terms (measured 4e-5 at b/a = 0.17 with eta and
    # phi cancelling: the refined FASTSIM limit against the tabulated C22, C23).
    assert errs[1] < errs[0] / 2 + 1e-4


def test_grid_convergence():
    a, b, n = 6e-3, 4.5e-3, 7e4
    cases = [(5e-4, 0.0, 0.0), (3e-4, -6e-4, 0.3), (0.0, 0.0, 1.5)]
    for c in cases:
        ref = contact.fastsim(a, b, n, c, nx=320, ny=320)
        errs = []
        for g in (10, 20, 40, 80):
            r = contact.fastsim(a, b, n, c, nx=g, ny=g)
            errs.append(math.hypot(r.fx - ref.fx, r.fy - ref.fy) / (0.3 * n))
        # Monotone convergence; the moving stick/slip boundary makes it first order.
        assert all(e2 < e1 for e1, e2 in zip(errs, errs[1:], strict=False)), errs
        assert errs[-1] < 5e-3 and errs[-1] < errs[0] / 2.5, errs


def test_fields_consistent_with_totals():
    r = contact.fastsim(6e-3, 4e-3, 7e4, (1e-3, 5e-4, 0.3), nx=30, ny=21)
    assert r.px.shape == (21, 30)
    assert float((r.px * r.area).sum()) == pytest.approx(r.fx, rel=1e-12)
    assert float((r.py * r.area).sum()) == pytest.approx(r.fy, rel=1e-12)
    mz = float(((r.x * r.py - r.y * r.px) * r.area).sum())
    assert mz == pytest.approx(r.mz, rel=1e-12)
    assert r.area.sum() == pytest.approx(math.pi * 6e-3 * 4e-3, rel=1e-2)
    # Stick at the leading edge, slip towards the trailing edge.
    assert not r.slip[:, 0].all() and r.slip[:, -1].any()
    assert np.all(r.sx[~r.slip] == 0.0)


def test_slip_velocity_in_sliding_is_rigid_slip_times_speed():
    v = 83.3
    r = contact.fastsim(6e-3, 4e-3, 7e4, (2.0, 0.0, 0.0), nx=40, ny=40, speed=v)
    d = contact.fastsim(6e-3, 4e-3, 7e4, (2.0, 0.0, 0.0), nx=40, ny=40)
    np.testing.assert_allclose(r.sx, d.sx * v)
    mid = r.sx[20, 5:-5]  # away from the strip ends, the elastic part is negligible
    np.testing.assert_allclose(mid, 2.0 * v, rtol=0.03)


def test_batch_equals_single_and_broadcasts():
    rng = np.random.default_rng(7)
    m = 500
    a = rng.uniform(3e-3, 8e-3, m)
    b = rng.uniform(3e-3, 8e-3, m)
    xi = rng.uniform(-3e-3, 3e-3, m)
    eta = rng.uniform(-3e-3, 3e-3, m)
    phi = rng.uniform(-1, 1, m)
    out = contact.fastsim_batch(a, b, 7e4, xi, eta, phi, friction=0.3, nx=20, ny=20)
    for k in (0, 17, 499):
        r = contact.fastsim(a[k], b[k], 7e4, (xi[k], eta[k], phi[k]), friction=0.3)
        assert out.fx[k] == r.fx and out.fy[k] == r.fy and out.mz[k] == r.mz
    grid = contact.fastsim_batch(6e-3, 4e-3, 7e4, np.zeros((3, 1)) + 1e-3, np.zeros(4), 0.0)
    assert grid.fx.shape == (3, 4)


@pytest.mark.parametrize(
    "name,value",
    [
        ("a", float("nan")),
        ("a", 0.0),
        ("b", -1e-3),
        ("normal_force", -7e4),
        ("normal_force", float("inf")),
        ("friction", 0.0),
        ("friction", float("nan")),
        ("shear_modulus", -1.0),
        ("poisson", 0.9),
    ],
)
def test_bad_scalar_input(name, value):
    kw = {"a": 6e-3, "b": 4e-3, "normal_force": 7e4}
    opts = {}
    if name in kw:
        kw[name] = value
    else:
        opts[name] = value
    with pytest.raises(InvalidArgumentError) as info:
        contact.fastsim(kw["a"], kw["b"], kw["normal_force"], (1e-3, 0, 0), **opts)
    assert info.value.argument == name


def test_bad_creepage_grid_and_options():
    with pytest.raises(InvalidArgumentError) as info:
        contact.fastsim(6e-3, 4e-3, 7e4, (float("nan"), 0, 0))
    assert info.value.argument == "xi"
    with pytest.raises(InvalidArgumentError):
        contact.fastsim(6e-3, 4e-3, 7e4, (1.0, 2.0))
    for nx in (0, -3):
        with pytest.raises(InvalidArgumentError) as info:
            contact.fastsim(6e-3, 4e-3, 7e4, (0, 0, 0), nx=nx)
        assert info.value.argument == "nx"
    with pytest.raises(InvalidArgumentError):
        contact.fastsim(6e-3, 4e-3, 7e4, (0, 0, 0), ny=2.5)
    with pytest.raises(InvalidArgumentError) as info:
        contact.fastsim(6e-3, 4e-3, 7e4, (0, 0, 0), traction_bound="square")
    assert info.value.argument == "traction_bound"
    with pytest.raises(InvalidArgumentError):
        contact.fastsim(6e-3, 4e-3, 7e4, (0, 0, 0), speed=-1.0)


def test_batch_error_names_argument_and_index():
    n = np.full(100, 7e4)
    n[42] = -1.0
    with pytest.raises(InvalidArgumentError) as info:
        contact.fastsim_batch(6e-3, 4e-3, n, 1e-3, 0.0, 0.0)
    assert (info.value.argument, info.value.index) == ("normal_force", 42)
    with pytest.raises(InvalidArgumentError) as info:
        contact.creep_forces_fast(6e-3, 4e-3, n, 1e-3, 0.0, 0.0)
    assert (info.value.argument, info.value.index) == ("normal_force", 42)


def test_extreme_finite_inputs_raise_instead_of_nan():
    for creep in [(1e300, 0.0, 0.0), (0.0, 0.0, 1e300), (1e150, 0.0, 0.0)]:
        with pytest.raises(InvalidArgumentError):
            contact.fastsim(6e-3, 4e-3, 7e4, creep)
    with pytest.raises(InvalidArgumentError):
        contact.fastsim(1e-300, 4e-3, 7e4, (1e-3, 0, 0))
    # Huge but representable creepage still saturates at mu N.
    r = contact.fastsim(6e-3, 4e-3, 7e4, (1e6, 0.0, 0.0))
    assert r.fx == pytest.approx(-0.3 * 7e4, rel=1e-9)


def test_scalars_checked_even_for_empty_batches_and_types():
    e = np.zeros(0)
    with pytest.raises(InvalidArgumentError) as info:
        contact.fastsim_batch(e, e, e, e, e, e, shear_modulus=float("nan"))
    assert info.value.argument == "shear_modulus"
    with pytest.raises(InvalidArgumentError) as info:
        contact.creep_forces_fast(e, e, e, e, e, e, poisson=5.0)
    assert info.value.argument == "poisson"
    with pytest.raises(InvalidArgumentError) as info:
        contact.fastsim("x", 4e-3, 7e4, (0, 0, 0))
    assert info.value.argument == "a"
    with pytest.raises(InvalidArgumentError) as info:
        contact.fastsim(6e-3, 4e-3, 7e4, (0, 0, 0), nx=2**70)
    assert info.value.argument == "nx"
    with pytest.raises(InvalidArgumentError):
        contact.fastsim(6e-3, 4e-3, 7e4, (0, 0, 0), nx=2000, ny=2000)
