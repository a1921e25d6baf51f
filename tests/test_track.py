"""Track design geometry and random track irregularities."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import cumulative_trapezoid, quad
from scipy.signal import welch

from railwear import irregularities, track
from railwear.errors import InvalidArgumentError
from railwear.irregularities import Irregularities
from railwear.track import TrackCase

TWO_PI = 2.0 * math.pi

# The paper's Table 1, typed in again: radius, share %, cant mm, transition m.
TABLE_1 = [
    (3000, 2.0, 150, 380),
    (7000, 6.7, 150, 540),
    (8000, 5.3, 135, 500),
    (9000, 7.5, 125, 490),
    (10000, 4.3, 115, 430),
    (12000, 2.3, 100, 370),
]


def german_reference(component, w, level="low"):
    """The README formulas, written out independently of the module."""
    av, aa, ag = {"low": (4.032e-7, 2.119e-7, 5.32e-8), "high": (1.080e-6, 6.125e-7, 1.032e-7)}[
        level
    ]
    wc, wr, ws, b = 0.8246, 0.0206, 0.4380, 0.75
    base = wc**2 / ((w**2 + wr**2) * (w**2 + wc**2))
    hp = w**2 / (w**2 + ws**2)
    if component == "vertical":
        return av * base
    if component == "alignment":
        return aa * base
    if component == "cross_level_angle":
        return (av / b**2) * base * hp
    if component == "gauge":
        return ag * base * hp
    raise AssertionError(component)


# ------------------------------------------------------------------------------------
# Design geometry
# ------------------------------------------------------------------------------------


def test_paper_cases_match_table_1():
    cases = track.paper_cases()
    assert len(cases) == 6
    for case, (radius, share, cant, transition) in zip(cases, TABLE_1, strict=True):
        assert case.radius == radius
        assert case.share == pytest.approx(share / 100, abs=1e-15)
        assert case.superelevation == pytest.approx(cant / 1000, abs=1e-15)
        assert case.transition_length == transition
        # Circular curve = its share of the 5 km unit.
        assert case.curve_length == pytest.approx(share / 100 * 5000, rel=1e-12)
        assert case.exit_transition_length == 0 and case.exit_tangent_length == 0
    assert sum(c.share for c in cases) + track.PAPER_TANGENT_SHARE == pytest.approx(1.0)
    # Tangent share holds the pure tangents and the transitions; tangent split equally.
    tangent = (0.719 * 5000 - sum(r[3] for r in TABLE_1)) / 6
    assert tangent == pytest.approx(147.5)
    for c in cases:
        assert c.tangent_length == pytest.approx(tangent)
    assert sum(c.length for c in cases) == pytest.approx(5000.0, rel=1e-12)
    assert sum(c.tangent_length + c.transition_length for c in cases) == pytest.approx(0.719 * 5000)
    assert [c.direction for c in cases] == [1, -1, 1, -1, 1, -1]


@pytest.mark.parametrize("unit", [3800.0, 10000.0])
def test_paper_cases_other_units(unit):
    cases = track.paper_cases(unit)
    assert sum(c.length for c in cases) == pytest.approx(unit, rel=1e-12)
    assert min(c.tangent_length for c in cases) >= 0


def test_paper_cases_unit_too_short():
    with pytest.raises(InvalidArgumentError, match="unit_length") as e:
        track.paper_cases(3000.0)
    assert e.value.argument == "unit_length"


@pytest.mark.parametrize("flip", [False, True])
@pytest.mark.parametrize("idx", range(6))
def test_curvature_and_cant_profile(idx, flip):
    case = track.paper_cases()[idx]
    if flip:
        case = case.mirrored()
    d, r, h = case.direction, case.radius, case.superelevation
    t0 = case.tangent_length
    t1 = t0 + case.transition_length
    end = case.length
    # Tangent, curve.
    tan = case.sample(np.linspace(0, t0, 50))
    np.testing.assert_array_equal(tan.kappa, 0.0)
    np.testing.assert_array_equal(tan.phi, 0.0)
    np.testing.assert_array_equal(tan.psi, 0.0)
    cur = case.sample(np.linspace(t1, end, 50))
    np.testing.assert_allclose(cur.kappa, d / r, rtol=1e-14)
    np.testing.assert_array_equal(cur.dkappa_ds, 0.0)
    np.testing.assert_allclose(cur.superelevation, h, rtol=1e-13)
    np.testing.assert_allclose(cur.phi, -d * math.asin(h / 1.5), rtol=1e-14)
    # Continuity at both ends of the transition.
    eps = 1e-7
    for node in (t0, t1):
        a, b = case.sample([node - eps, node + eps]).kappa
        assert abs(a - b) < 1e-12
        a, b = case.sample([node - eps, node + eps]).phi
        assert abs(a - b) < 1e-9
    # Linear ramps over the transition, slope = value / length.
    s = np.linspace(t0, t1, 101)
    tr = case.sample(s)
    frac = (s - t0) / case.transition_length
    np.testing.assert_allclose(tr.kappa, d / r * frac, atol=1e-16)
    np.testing.assert_allclose(tr.phi, -d * math.asin(h / 1.5) * frac, atol=1e-15)
    np.testing.assert_allclose(tr.superelevation, 1.5 * np.sin(np.abs(tr.phi)), rtol=1e-14)
    # The rail height difference is a straight ramp to within 0.2 %.
    np.testing.assert_allclose(tr.superelevation, h * frac, rtol=2e-3, atol=1e-15)
    inner = case.sample(s[1:-1])
    np.testing.assert_allclose(inner.dkappa_ds, d / (r * case.transition_length), rtol=1e-12)
    np.testing.assert_allclose(
        inner.dphi_ds, -d * math.asin(h / 1.5) / case.transition_length, rtol=1e-12
    )
    # Left curve banks to the left: the outer (right) rail is raised, phi < 0.
    assert np.sign(cur.phi[0]) == -d and np.sign(cur.kappa[0]) == d


def test_cant_on_the_curve_is_h_over_rail_spacing():
    case = track.paper_cases()[1]  # R 7000, 150 mm
    phi = case.sample([case.length]).phi[0]
    assert abs(phi) == pytest.approx(math.asin(0.15 / 1.5), rel=1e-15)
    assert abs(phi) == pytest.approx(0.15 / 1.5, rel=2e-3)  # small-angle form
    assert 1.5 * math.sin(abs(phi)) == pytest.approx(0.15, rel=1e-15)


def full_case():
    return TrackCase(
        "full",
        radius=5000.0,
        superelevation=0.12,
        transition_length=300.0,
        curve_length=400.0,
        tangent_length=100.0,
        exit_transition_length=250.0,
        exit_tangent_length=150.0,
        direction=-1,
    )


@pytest.mark.parametrize("case", [*track.paper_cases(), full_case()], ids=lambda c: c.name)
def test_heading_matches_numerical_integration(case):
    s = np.linspace(-50.0, case.length + 50.0, 400_001)
    smp = case.sample(s)
    psi_num = cumulative_trapezoid(smp.kappa, s, initial=0.0)
    np.testing.assert_allclose(smp.psi, psi_num + smp.psi[0], atol=1e-9, rtol=0)
    # And the derivatives match finite differences away from the section ends.
    nodes = np.array([sec.start for sec in case.sections()] + [case.length])
    far = np.min(np.abs(s[:, None] - nodes[None, :]), axis=1) > 1.0
    np.testing.assert_allclose(
        np.gradient(smp.kappa, s)[far], smp.dkappa_ds[far], atol=1e-12, rtol=1e-6
    )
    np.testing.assert_allclose(
        np.gradient(smp.phi, s)[far], smp.dphi_ds[far], atol=1e-12, rtol=1e-6
    )
    np.testing.assert_allclose(np.gradient(smp.psi, s)[far], smp.kappa[far], atol=1e-12)


def test_full_case_exit_and_extension():
    case = full_case()
    k = -1 / 5000
    end = case.sample([case.length, case.length + 100.0, -10.0])
    np.testing.assert_array_equal(end.kappa, 0.0)
    np.testing.assert_array_equal(end.phi, 0.0)
    total = k * (300 / 2 + 400 + 250 / 2)
    np.testing.assert_allclose(end.psi, [total, total, 0.0], rtol=1e-14)
    # A case ending on its curve continues on it.
    c = track.paper_cases()[0]
    beyond = c.sample([c.length, c.length + 10.0])
    np.testing.assert_array_equal(beyond.kappa, 1 / 3000)
    assert beyond.psi[1] - beyond.psi[0] == pytest.approx(10.0 / 3000, rel=1e-12)
    np.testing.assert_array_equal(beyond.dkappa_ds, 0.0)
    # Shape is kept.
    assert c.sample(np.zeros((3, 4))).kappa.shape == (3, 4)


LENGTH = st.one_of(st.just(0.0), st.floats(1.0, 800.0))


@given(
    radius=st.floats(500.0, 50_000.0),
    cant=st.floats(0.0, 0.18),
    lengths=st.lists(LENGTH, min_size=5, max_size=5),
    direction=st.sampled_from([1, -1]),
)
def test_random_cases_are_continuous(radius, cant, lengths, direction):
    tangent, transition, curve, exit_tr, exit_tan = lengths
    if transition == 0 or exit_tr == 0:
        return
    case = TrackCase(
        "x",
        radius,
        cant,
        transition,
        curve,
        tangent_length=tangent,
        exit_transition_length=exit_tr,
        exit_tangent_length=exit_tan,
        direction=direction,
    )
    nodes = np.array([sec.start for sec in case.sections()][1:])
    eps = 1e-7
    lo, hi = case.sample(nodes - eps), case.sample(nodes + eps)
    # Across a node the values may only move by the slope times 2 eps.
    ramp = min(transition, exit_tr)
    np.testing.assert_allclose(lo.kappa, hi.kappa, rtol=0, atol=3 * eps / (radius * ramp))
    np.testing.assert_allclose(lo.phi, hi.phi, rtol=0, atol=3 * eps * 0.13 / ramp)
    np.testing.assert_allclose(lo.psi, hi.psi, rtol=0, atol=3 * eps / radius)
    k = direction / radius
    assert case.sample([case.length]).psi[0] == pytest.approx(
        k * (transition / 2 + curve + exit_tr / 2), rel=1e-12
    )


def test_shortened_keeps_transition_and_curve():
    case = track.paper_cases()[1]  # R 7000: 147.5 + 540 + 335
    short = case.shortened(700.0)
    assert short.length == pytest.approx(700.0)
    assert short.transition_length == case.transition_length
    assert short.curve_length == pytest.approx(335 * 160 / 482.5)
    assert short.tangent_length == pytest.approx(147.5 * 160 / 482.5)
    assert short.share == case.share and short.radius == case.radius
    assert short.sample([700.0]).kappa[0] == pytest.approx(case.curvature)
    assert case.shortened(case.length).length == pytest.approx(case.length)
    for bad in (500.0, 2000.0, -1.0, math.nan):
        with pytest.raises(InvalidArgumentError) as e:
            case.shortened(bad)
        assert e.value.argument == "length"


def test_tangent_case():
    c = TrackCase.tangent(300.0)
    smp = c.sample(np.linspace(-10, 310, 33))
    for a in (smp.kappa, smp.phi, smp.psi, smp.dkappa_ds, smp.dphi_ds):
        np.testing.assert_array_equal(a, 0.0)
    assert c.length == 300.0 and c.sections() == (track.Section("tangent", 0.0, 300.0),)


def test_balance_speed():
    v = track.balance_speed(7000.0, 0.150)
    assert v == pytest.approx(math.sqrt(9.81 * 7000 * 0.15 / 1.5), rel=1e-15)
    assert v == pytest.approx(82.8, abs=0.1)
    # v^2 / (R g) = h / s at the balance speed, and no unbalanced acceleration there.
    assert v**2 / (7000 * 9.81) == pytest.approx(0.150 / 1.5, rel=1e-14)
    assert track.unbalanced_lateral_acceleration(v, 7000.0, 0.150) == pytest.approx(0.0, abs=1e-12)
    # At 300 km/h on R 3000 m with 150 mm: 83.33^2/3000 - 0.981.
    a = track.unbalanced_lateral_acceleration(300 / 3.6, [3000.0, math.inf], 0.150)
    np.testing.assert_allclose(a, [(300 / 3.6) ** 2 / 3000 - 0.981, -0.981], rtol=1e-14)
    vs = track.balance_speed([3000.0, 7000.0], [[0.1], [0.15]])
    assert vs.shape == (2, 2)


@pytest.mark.parametrize(
    ("call", "argument"),
    [
        (lambda: track.balance_speed(-1.0, 0.1), "radius"),
        (lambda: track.balance_speed(math.inf, 0.1), "radius"),
        (lambda: track.balance_speed(7000.0, 1.6), "cant"),
        (lambda: track.balance_speed(7000.0, math.nan), "cant"),
        (lambda: track.unbalanced_lateral_acceleration(math.nan, 7000.0, 0.1), "v"),
        (lambda: track.unbalanced_lateral_acceleration(80.0, 0.0, 0.1), "radius"),
    ],
)
def test_speed_functions_refuse_bad_input(call, argument):
    with pytest.raises(InvalidArgumentError, match=argument) as e:
        call()
    assert e.value.argument == argument


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"radius": -100.0}, "radius"),
        ({"radius": math.nan}, "radius"),
        ({"superelevation": -0.01}, "superelevation"),
        ({"superelevation": 1.5}, "superelevation"),
        ({"transition_length": -1.0}, "transition_length"),
        ({"curve_length": math.nan}, "curve_length"),
        ({"tangent_length": math.inf}, "tangent_length"),
        ({"exit_tangent_length": -5.0}, "exit_tangent_length"),
        ({"direction": 0}, "direction"),
        ({"direction": True}, "direction"),
        ({"share": 1.5}, "share"),
        ({"transition_length": 0.0, "curve_length": 0.0}, "curve_length"),
        ({"radius": "big"}, "radius"),
    ],
)
def test_track_case_refuses_bad_input(kwargs, argument):
    base = {
        "name": "x",
        "radius": 7000.0,
        "superelevation": 0.15,
        "transition_length": 540.0,
        "curve_length": 300.0,
    }
    with pytest.raises(InvalidArgumentError, match=argument) as e:
        TrackCase(**{**base, **kwargs})
    assert e.value.argument == argument


def test_sample_refuses_nan():
    with pytest.raises(InvalidArgumentError) as e:
        track.paper_cases()[0].sample([0.0, math.nan])
    assert e.value.argument == "s" and e.value.index == 1


# ------------------------------------------------------------------------------------
# Spectra
# ------------------------------------------------------------------------------------


@pytest.mark.parametrize("level", ["low", "high"])
def test_german_psd_formulas(level):
    spec = irregularities.german_high_speed(level)
    w = np.geomspace(0.01, 10.0, 200)
    for comp in ("vertical", "alignment", "gauge"):
        np.testing.assert_allclose(spec.psd(comp, w), german_reference(comp, w, level), rtol=1e-14)
    # Cross-level is returned as the rail height difference: (2b)^2 times the angle PSD.
    np.testing.assert_allclose(
        spec.psd("cross_level", w),
        1.5**2 * german_reference("cross_level_angle", w, level),
        rtol=1e-14,
    )
    assert isinstance(spec.psd("vertical", 1.0), float)
    assert spec.psd("vertical", np.ones((2, 3))).shape == (2, 3)


def test_german_low_vertical_rms_is_about_2_mm():
    # Independent integral of the README formula, one-sided, over 1-80 m.
    var, _ = quad(lambda w: german_reference("vertical", w), TWO_PI / 80, TWO_PI / 1, limit=200)
    rms = math.sqrt(var)
    assert rms == pytest.approx(2.074e-3, rel=1e-3)  # "about 2 mm" (README)
    assert irregularities.german_high_speed("low").rms("vertical") == pytest.approx(rms, rel=1e-8)


def test_china_units_against_integral_in_mm():
    spec = irregularities.china_ballastless()
    assert spec.wavelength_range == (2.0, 200.0)
    table = {  # README, typed in again: breakpoints, A, n
        "vertical": (
            [0.0187, 0.0474, 0.1533],
            [1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4],
            [3.3891, 1.9271, 1.3643, 3.4516],
        ),
        "alignment": (
            [0.0450, 0.1234],
            [3.9513e-3, 1.1047e-2, 7.5633e-4],
            [1.8670, 1.5354, 2.8171],
        ),
        "cross_level": (
            [0.0258, 0.1163],
            [3.6148e-3, 4.3685e-2, 4.5867e-3],
            [1.7278, 1.0461, 2.0939],
        ),
        "gauge": ([0.1090, 0.2938], [5.4978e-2, 5.0701e-3, 1.8778e-4], [0.8282, 1.9037, 4.5948]),
    }
    band = (2.0, 80.0)
    for comp, (bp, a, n) in table.items():
        edges = [1 / band[1], *[b for b in bp if 1 / band[1] < b < 1 / band[0]], 1 / band[0]]
        var_mm2 = 0.0
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            seg = int(np.searchsorted(bp, 0.5 * (lo + hi)))
            var_mm2 += quad(lambda f, aa=a[seg], nn=n[seg]: aa / f**nn, lo, hi)[0]  # mm^2
        assert spec.variance(comp, band) * 1e6 == pytest.approx(var_mm2, rel=1e-7), comp
        # Point values: S_Omega = S_f(Omega / 2 pi) / (2 pi), mm^2 -> m^2.
        f = np.array([0.01, 0.03, 0.1, 0.2, 0.4])
        seg = np.searchsorted(bp, f, side="right")
        s_f_mm = np.array(a)[seg] / f ** np.array(n)[seg]
        np.testing.assert_allclose(spec.psd(comp, TWO_PI * f), s_f_mm * 1e-6 / TWO_PI, rtol=1e-13)


@pytest.mark.parametrize(
    ("call", "argument"),
    [
        (lambda: irregularities.german_high_speed("medium"), "level"),
        (lambda: irregularities.german_high_speed("low").psd("twist", 1.0), "component"),
        (lambda: irregularities.german_high_speed("low").psd("vertical", [1.0, 0.0]), "wavenumber"),
        (lambda: irregularities.china_ballastless().psd("gauge", math.nan), "wavenumber"),
        (
            lambda: irregularities.german_high_speed().rms("vertical", (80.0, 1.0)),
            "wavelength_range",
        ),
    ],
)
def test_spectra_refuse_bad_input(call, argument):
    with pytest.raises(InvalidArgumentError, match=argument) as e:
        call()
    assert e.value.argument == argument


# ------------------------------------------------------------------------------------
# Generated series
# ------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def german_long():
    return irregularities.generate_irregularities(
        irregularities.german_high_speed("low"), 20_000.0, seed=7
    )


def test_reproducible_with_seed():
    spec = irregularities.german_high_speed("low")
    a = irregularities.generate_irregularities(spec, 2000.0, seed=3)
    b = irregularities.generate_irregularities(spec, 2000.0, seed=3)
    c = irregularities.generate_irregularities(spec, 2000.0, seed=4)
    d = irregularities.generate_irregularities(spec, 2000.0, seed=np.random.SeedSequence(3))
    for comp in irregularities.COMPONENTS:
        np.testing.assert_array_equal(getattr(a, comp), getattr(b, comp))
        np.testing.assert_array_equal(getattr(a, comp), getattr(d, comp))
        assert np.max(np.abs(getattr(a, comp) - getattr(c, comp))) > 0.1 * np.std(getattr(a, comp))
    # The four components are independent draws.
    r = np.corrcoef([a.vertical, a.alignment, a.cross_level, a.gauge])
    assert np.max(np.abs(r - np.eye(4))) < 0.15


def test_grid_and_arrays():
    ir = irregularities.generate_irregularities(
        irregularities.china_ballastless(), 1000.0, 0.5, seed=1
    )
    assert ir.s.size == 2001 and ir.s[-1] == 1000.0 and ir.period == 2001 * 0.5
    for name in (*irregularities.COMPONENTS, "s", "left_vertical", "right_lateral"):
        arr = getattr(ir, name)
        assert arr.dtype == np.float64 and arr.flags.c_contiguous and not arr.flags.writeable
    np.testing.assert_allclose(ir.cross_level_angle, ir.cross_level / 1.5)


@pytest.mark.parametrize(
    "spec",
    [
        irregularities.german_high_speed("low"),
        irregularities.german_high_speed("high"),
        irregularities.china_ballastless(),
    ],
)
def test_variance_equals_band_integral(spec):
    band = (2.0, 80.0)
    variances = {c: [] for c in irregularities.COMPONENTS}
    for seed in range(3):
        ir = irregularities.generate_irregularities(spec, 6000.0, seed=seed, wavelength_range=band)
        for c in irregularities.COMPONENTS:
            x = getattr(ir, c)
            assert abs(np.mean(x)) < 1e-12
            variances[c].append(np.var(x))
    for c in irregularities.COMPONENTS:
        target = spec.variance(c, band)
        assert np.mean(variances[c]) == pytest.approx(target, rel=2e-3), c


def test_german_low_generated_vertical_rms(german_long):
    rms = np.std(german_long.vertical)
    assert rms == pytest.approx(2.074e-3, rel=0.01)


def test_welch_matches_target_psd(german_long):
    spec = irregularities.german_high_speed("low")
    dx = 0.25
    for comp in irregularities.COMPONENTS:
        f, p = welch(getattr(german_long, comp), fs=1 / dx, nperseg=4096)
        w = TWO_PI * f[1:]
        p_omega = p[1:] / TWO_PI  # one-sided per (1/m) -> per (rad/m)
        target = spec.psd(comp, w)
        # Compare in the band interior (wavelengths 1.5 to 40 m), in 12 log bands.
        edges = np.geomspace(TWO_PI / 40, TWO_PI / 1.5, 13)
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            m = (w >= lo) & (w < hi)
            ratio = np.mean(p_omega[m]) / np.mean(target[m])
            assert ratio == pytest.approx(1.0, abs=0.06), (comp, lo, ratio)


def test_no_energy_outside_band():
    spec = irregularities.german_high_speed("high")
    ir = irregularities.generate_irregularities(
        spec, 3000.0, 0.1, seed=11, wavelength_range=(3.0, 50.0)
    )
    n = ir.s.size
    w = TWO_PI * np.fft.rfftfreq(n, d=0.1)
    for comp in irregularities.COMPONENTS:
        power = np.abs(np.fft.rfft(getattr(ir, comp))) ** 2
        inside = (w >= TWO_PI / 50) & (w <= TWO_PI / 3)
        assert power[~inside].max() < 1e-20 * power[inside].max()
        assert power[inside].sum() > 0


def test_close_to_gaussian(german_long):
    for comp in irregularities.COMPONENTS:
        x = getattr(german_long, comp)
        z = (x - x.mean()) / x.std()
        assert abs(np.mean(z**3)) < 0.2
        assert np.mean(z**4) == pytest.approx(3.0, abs=0.3)


def test_rails_from_components():
    ir = irregularities.generate_irregularities(
        irregularities.german_high_speed("low"), 500.0, seed=5
    )
    np.testing.assert_allclose(ir.left_vertical - ir.right_vertical, ir.cross_level, atol=1e-18)
    np.testing.assert_allclose(0.5 * (ir.left_vertical + ir.right_vertical), ir.vertical)
    np.testing.assert_allclose(ir.left_lateral - ir.right_lateral, ir.gauge, atol=1e-18)
    np.testing.assert_allclose(0.5 * (ir.left_lateral + ir.right_lateral), ir.alignment)
    # Signs: a wider gauge moves the left rail left (+y) and the right rail right (-y);
    # a positive cross-level raises the left rail.
    one = Irregularities(np.array([0.0, 1.0]), [0, 0], [0, 0], [0.01, 0.01], [0.004, 0.004])
    np.testing.assert_allclose(one.left_lateral, 0.002)
    np.testing.assert_allclose(one.right_lateral, -0.002)
    np.testing.assert_allclose(one.left_vertical, 0.005)
    np.testing.assert_allclose(one.right_vertical, -0.005)


def test_at_interpolates_and_wraps():
    ir = irregularities.generate_irregularities(
        irregularities.german_high_speed("low"), 400.0, seed=2
    )
    np.testing.assert_allclose(ir.at(ir.s[10:20]).vertical, ir.vertical[10:20], rtol=1e-14)
    mid = ir.at([0.5 * (ir.s[3] + ir.s[4])])
    assert mid.gauge[0] == pytest.approx(0.5 * (ir.gauge[3] + ir.gauge[4]))
    # Periodic: one period on is the same track.
    q = np.array([[1.3, 77.7], [250.1, 399.9]])
    shifted = ir.at(q + ir.period)
    np.testing.assert_allclose(shifted.alignment, ir.at(q).alignment, atol=1e-15)
    assert shifted.s.shape == (2, 2)
    # Wrap across the end: the series is exactly periodic, so the seam is smooth.
    seam = ir.at(np.array([ir.s[-1], ir.period, ir.period + ir.s[1]]))
    np.testing.assert_allclose(seam.vertical[1:], ir.vertical[:2], atol=1e-15)
    # Without a period, positions must lie within s.
    plain = Irregularities(ir.s, ir.vertical, ir.alignment, ir.cross_level, ir.gauge)
    with pytest.raises(InvalidArgumentError) as e:
        plain.at([10.0, 401.0])
    assert e.value.argument == "s_query" and e.value.index == 1


def test_zero_track():
    z = Irregularities.zero(100.0, 0.5)
    assert z.s.size == 201 and z.s[-1] == 100.0
    for name in (*irregularities.COMPONENTS, "left_vertical", "right_vertical", "left_lateral"):
        np.testing.assert_array_equal(getattr(z, name), 0.0)
    np.testing.assert_array_equal(z.at([3.2, 250.0]).vertical, 0.0)
    assert Irregularities.zero(10.0).s.size == 41


def test_scaled_multiplies_every_component_and_the_psd_by_its_square(german_long):
    half = german_long.scaled(0.5)
    for name in (*irregularities.COMPONENTS, "left_vertical", "right_lateral"):
        np.testing.assert_allclose(getattr(half, name), 0.5 * getattr(german_long, name))
    assert half.period == german_long.period
    ratio = np.var(half.vertical) / np.var(german_long.vertical)
    assert ratio == pytest.approx(0.25, rel=1e-12)
    with pytest.raises(InvalidArgumentError) as info:
        german_long.scaled(-1.0)
    assert info.value.argument == "factor"


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"length": -10.0}, "length"),
        ({"length": math.nan}, "length"),
        ({"length": 0.1}, "length"),  # shorter than dx
        ({"length": 50.0}, "length"),  # shorter than the longest wavelength
        ({"dx": 0.0}, "dx"),
        ({"dx": -0.25}, "dx"),
        ({"dx": math.inf}, "dx"),
        ({"dx": 0.6}, "dx"),  # cannot resolve 1 m
        ({"wavelength_range": (80.0, 1.0)}, "wavelength_range"),
        ({"wavelength_range": (0.0, 80.0)}, "wavelength_range"),
        ({"wavelength_range": (1.0, math.nan)}, "wavelength_range"),
        ({"wavelength_range": 5.0}, "wavelength_range"),
        ({"wavelength_range": (79.9, 80.0)}, "wavelength_range"),  # no FFT bin in it
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
        ({"seed": None}, "seed"),
        ({"spectrum": "german"}, "spectrum"),
    ],
)
def test_generate_refuses_bad_input(kwargs, argument):
    args = {
        "spectrum": irregularities.german_high_speed("low"),
        "length": 500.0,
        "dx": 0.25,
        "seed": 1,
        "wavelength_range": (1.0, 80.0),
        **kwargs,
    }
    with pytest.raises(InvalidArgumentError, match=argument) as e:
        irregularities.generate_irregularities(
            args["spectrum"],
            args["length"],
            args["dx"],
            seed=args["seed"],
            wavelength_range=args["wavelength_range"],
        )
    assert e.value.argument == argument


@pytest.mark.parametrize(
    ("call", "argument"),
    [
        (lambda: Irregularities.zero(-1.0), "length"),
        (lambda: Irregularities.zero(10.0, 0.0), "dx"),
        (lambda: Irregularities.zero(0.1, 0.25), "length"),
        (lambda: Irregularities([0.0, 1.0], [0, 0], [0, 0], [0, 0], [0, 0, 0]), "gauge"),
        (lambda: Irregularities([0.0, 1.0], [0, math.nan], [0, 0], [0, 0], [0, 0]), "vertical"),
        (lambda: Irregularities([0.0, 1.0], [0, 0], [0, 0], [0, 0], [0, 0], period=1.0), "period"),
    ],
)
def test_irregularities_refuse_bad_input(call, argument):
    with pytest.raises(InvalidArgumentError, match=argument) as e:
        call()
    assert e.value.argument == argument
