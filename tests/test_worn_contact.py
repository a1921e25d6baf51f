"""Hertz and the non-Hertzian contact against CONTACT's exact solution on worn LMA wheels.

Reference: tests/data/worn/contact_worn.csv (per patch) and contact_worn_load_lines.csv (the
normal force per 0.2 mm strip across the rail); their README says how they were produced.
The wheels are the default cycle's LMA treads, new and worn, on 60E1 at 1:40; the shifts
0 to 8 mm cover where the cars run (99 % of their load lies within 3 mm, VALIDATION.md).
The tolerances are the models' measured errors; the oracle's own grid error at 0.2 mm is
below 1.6 % in pmax and 6 % in area.
"""

import csv
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from railwear import contact, geometry, nonhertzian, profiles
from railwear.profiles import Profile

DATA = Path(__file__).parent / "data" / "worn"
WHEELS = ("lma_new_grid", "lma_motor_105000km", "lma_motor_210000km", "lma_unpowered_210000km")


def read(name):
    with open(DATA / name, newline="") as f:
        return [
            {k: (v if k in ("profile", "side") else float(v)) for k, v in r.items()}
            for r in csv.DictReader(f)
        ]


PATCHES = read("contact_worn.csv")
LINES = read("contact_worn_load_lines.csv")
CASES = sorted({(r["profile"], r["y_ws_mm"], r["side"]) for r in PATCHES})


def wheel(name):
    y, z = np.loadtxt(DATA / f"{name}.csv", delimiter=",", skiprows=1).T
    return Profile(y, z, "wheel", name)


def inclined_rail():
    """60E1 turned 1:40 with the top of the inclined head at the origin, as CONTACT read it."""
    rail = profiles.load("60E1")
    a = math.atan(1 / 40)
    y = rail.y * math.cos(a) - rail.z * math.sin(a)
    z = rail.y * math.sin(a) + rail.z * math.cos(a)
    k = int(np.argmax(z))
    return Profile(y - y[k], z - z[k], "rail", "60E1 1:40", y_towards=rail.y_towards)


RAIL = inclined_rail()
EDGES = np.arange(-50.0, 40.0, 0.1)


def spread(lo, hi, force):
    """A force spread uniformly over [lo, hi] mm, binned on EDGES."""
    lo, hi = min(lo, hi), max(lo, hi) + 1e-12
    overlap = np.clip(np.minimum(EDGES[1:], hi) - np.maximum(EDGES[:-1], lo), 0.0, None)
    return force * overlap / (hi - lo)


def distance(q, ref):
    """L1 distance of two load lines normalised by their loads: 0 alike, 2 disjoint."""
    return float(np.abs(q / q.sum() - ref / ref.sum()).sum())


@pytest.fixture(scope="module")
def solved():
    """Per wheel case: the exact load line, our patches and our Hertz contacts."""
    out = {}
    wheels = {n: wheel(n) for n in WHEELS}
    for case in CASES:
        name, y, side = case
        rows = [r for r in PATCHES if (r["profile"], r["y_ws_mm"], r["side"]) == case]
        load = rows[0]["vertical_N"]
        sd = 0 if side == "left" else 1
        w = wheels[name]
        # CONTACT's shift is towards the right rail; railwear's y is positive to the left.
        kp = nonhertzian.patches(
            w, RAIL, -y * 1e-3, vertical_force=load, rail_inclination=0.0, samples=400
        ).of_side(sd)
        exact = sum(
            spread(r["y_rail_lo_mm"], r["y_rail_hi_mm"], r["force_N"])
            for r in LINES
            if (r["profile"], r["y_ws_mm"], r["side"]) == case
        )
        out[case] = (rows, kp, hertz(w, y, sd, load), exact)
    return out


def hertz(w, y, side, load):
    """Hertz ellipses at the rigid contact points, the load shared by their gaps as in the
    dynamics' contact table: (normal force, a, b, rail position m, contact angle)."""
    t = geometry.contact_table(w, RAIL, y=np.array([-y * 1e-3]), rail_inclination=0.0)
    points = []
    for pts in (t.primary, t.second):
        if not np.isnan(pts.gap[0, side]):
            shape = contact.hertz_shape(pts.curvature_a[0, side], pts.curvature_b[0, side])
            points.append((pts, shape, math.cos(pts.contact_angle[0, side]), pts.gap[0, side]))

    def forces(dz):
        return [float(s.normal_force(max(dz - gap, 0.0) * c)) for _, s, c, gap in points]

    dz = brentq(
        lambda d: sum(f * p[2] for f, p in zip(forces(d), points, strict=True)) - load,
        0.0,
        1e-3,
        xtol=1e-13,
    )
    out = []
    for n, (pts, s, _, _) in zip(forces(dz), points, strict=True):
        if n > 0:
            k = n ** (1 / 3)
            out.append(
                (n, s.a_coef * k, s.b_coef * k, pts.rail_y[0, side], pts.contact_angle[0, side])
            )
    return out


def kp_line(patches):
    q = np.zeros(EDGES.size - 1)
    for p in patches:
        ry = p.rail_y * 1e3
        width = np.gradient(ry) if ry.size > 1 else np.array([p.ds * 1e3])
        for j in range(ry.size):
            force = 0.5 * math.pi * p.half_length[j] * p.peak_pressure[j] * p.ds
            q += spread(ry[j] - width[j] / 2, ry[j] + width[j] / 2, force)
    return q


def hertz_line(contacts):
    q = np.zeros(EDGES.size - 1)
    for n, _, b, rail_y, angle in contacts:
        s = np.linspace(-b, b, 401) * 1e3
        ds = s[1] - s[0]
        share = 1 - (s / (b * 1e3)) ** 2
        share *= n / share.sum()
        y0, c = rail_y * 1e3, math.cos(angle)
        for sk, fk in zip(s, share, strict=True):
            q += spread(y0 + (sk - ds / 2) * c, y0 + (sk + ds / 2) * c, fk)
    return q


def rail_position(p):
    return float(np.interp(p.centre, p.s, p.rail_y)) * 1e3


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[1]:.0f}-{c[2]}")
def test_patches_on_worn_wheels_against_the_exact_solution(solved, case):
    rows, kp, _, _ = solved[case]
    assert len(kp) == rows[0]["npatch"]
    for row in rows:
        p = min(kp, key=lambda q: abs(rail_position(q) - row["y_rail_field_pcen_mm"]))
        # Each patch's force within 1 % (measured 0.4 %); the pressure maximum 35 % (the
        # method's is flatter on worn conformal treads: median 15 % low, worst -34 %);
        # area 20 % (median 2.5 %, worst 19 %); width 6.5 mm (median 0.25 mm; worst 6.2 mm,
        # the 16 mm wide patch of the motor car's tread at 105,000 km, 3 mm); pressure centre
        # 1.0 mm (median 0.22 mm).
        assert p.normal_force == pytest.approx(row["Fn_N"], rel=0.01)
        assert p.max_pressure / 1e6 == pytest.approx(row["pmax_MPa"], rel=0.35)
        assert p.area * 1e6 == pytest.approx(row["area_mm2"], rel=0.20)
        assert abs(p.width * 1e3 - row["width_s_mm"]) <= 6.5
        assert abs(rail_position(p) - row["y_rail_field_pcen_mm"]) <= 1.0


@pytest.mark.parametrize("name", WHEELS)
def test_where_the_load_lies_the_non_hertzian_patches_follow_the_exact_solution(solved, name):
    # The load line q(y), the normal force per unit of rail lateral position: where the
    # wear lands. Over the shifts where the cars run (|y| <= 3 mm), the non-Hertzian
    # patches' mean distance from the exact line is below 0.35 and below half of the Hertz
    # ellipses' (measured 0.075 against 0.58 on the new tread, 0.26 to 0.33 against 0.93 to
    # 0.94 on the worn ones); every case within 0.6 (worst 0.53, a narrow patch at 4 mm).
    kp, hz = [], []
    for case, (_, patches, contacts, exact) in solved.items():
        if case[0] != name:
            continue
        d = distance(kp_line(patches), exact)
        assert d < 0.6, case
        if case[1] <= 3.0:
            kp.append(d)
            hz.append(distance(hertz_line(contacts), exact))
    assert np.mean(kp) < 0.35
    assert np.mean(kp) < 0.5 * np.mean(hz)
