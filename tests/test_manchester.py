"""The non-Hertzian contact against CONTACT's exact solution of the Manchester benchmark.

Reference: tests/data/manchester/contact_y0.csv (zero yaw) and contact_a22.csv (yawed, case
A-2.2); their README says how they were produced. The tolerances are the model's, measured
on the 63 patches of the zero-yaw set, and they exceed the oracle's own grid error (0.6 % on
pmax, 3.4 % on flange areas, 0.1 mm on extents) by far: the difference is the method's
(planar patches, virtual penetration, FASTSIM), not CONTACT's discretisation. The yawed set
checks the contact table's zero-yaw patches against the exact solution under yaw.
"""

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from railwear import nonhertzian
from railwear.profiles import formats

DATA = Path(__file__).parent / "data"
WHEEL_LOAD = 10e3
MU = 0.3


def reference_rows(name):
    with open(DATA / "manchester" / name, newline="") as f:
        return [
            {k: (v if k == "side" else float(v)) for k, v in r.items()} for r in csv.DictReader(f)
        ]


ROWS = reference_rows("contact_y0.csv")
SHIFTS = sorted({r["y_ws_mm"] for r in ROWS})
YAWED = reference_rows("contact_a22.csv")


def solve(y, vertical_force):
    wheel = formats.read(DATA / "profiles" / "MBench_S1002_v3.prw")
    rail = formats.read(DATA / "profiles" / "MBench_UIC60_v3.prr")
    return nonhertzian.patches(
        wheel,
        rail,
        -y * 1e-3,  # CONTACT's shift is towards the right rail
        vertical_force=vertical_force,
        nominal_radius=0.46,
        flange_back=1.360,
        rail_inclination=0.0,  # the rail file is already inclined 1:40
        samples=400,
    )


@pytest.fixture(scope="module")
def solved():
    return {y: solve(y, WHEEL_LOAD) for y in SHIFTS}


@pytest.fixture(scope="module")
def solved_yawed():
    # At zero yaw, as the contact table is, under the vertical share of the exact
    # solution's normal forces: the yawed benchmark fixes each wheel's whole vertical
    # force, whose creep-force part grows with the yaw on the flange (up to 40 % of the
    # normal force at 24 mrad), so the same normal loads compare the patches themselves.
    def vertical(y, side):
        return sum(
            r["Fn_N"] * math.cos(math.radians(r["gamma_deg"]))
            for r in YAWED
            if r["y_ws_mm"] == y and r["side"] == side
        )

    return {
        y: solve(y, (vertical(y, "left"), vertical(y, "right")))
        for y in sorted({r["y_ws_mm"] for r in YAWED})
    }


def matched(solved, row):
    """Our patch whose pressure centre lies nearest the reference's on the rail."""
    side = 0 if row["side"] == "left" else 1
    ours = solved[row["y_ws_mm"]].of_side(side)
    assert ours, f"no patch at y = {row['y_ws_mm']} mm, {row['side']}"

    def rail_position(p):
        return float(np.interp(p.centre, p.s, p.rail_y)) * 1e3

    p = min(ours, key=lambda q: abs(rail_position(q) - row["y_rail_field_pcen_mm"]))
    return p, rail_position(p)


# The two cases outside the general tolerances, with what they measured: 6.3 mm, the first
# flange contact after the jump (the patch 1.1 mm wide: Fn +14 %, area -24 %); 5.0 mm's
# 486 N tread patch beside the 9.8 kN root patch (Fn -15 %, 74 N).
JUMP = 6.3


def test_the_patches_and_their_count_match_the_exact_solution(solved):
    for row in ROWS:
        side = 0 if row["side"] == "left" else 1
        assert len(solved[row["y_ws_mm"]].of_side(side)) == row["npatch"], row


@pytest.mark.parametrize(
    "row", ROWS, ids=lambda r: f"{r['y_ws_mm']:.1f}-{r['side']}-{r['ipatch']:.0f}"
)
def test_normal_contact_against_contact(solved, row):
    p, position = matched(solved, row)
    fn = row["Fn_N"]
    # Normal force: 10 % of the patch's or 1 % of the wheel load (small patches beside a
    # large one); 15 % at the jump onto the flange.
    tol = 0.15 if row["y_ws_mm"] == JUMP else 0.10
    assert abs(p.normal_force - fn) <= max(tol * fn, 0.01 * WHEEL_LOAD)
    # Pressure maximum: 15 % (measured up to 14 %, at the jump; 9 % elsewhere).
    assert p.max_pressure / 1e6 == pytest.approx(row["pmax_MPa"], rel=0.15)
    # Area: 25 % at the jump, 13 % elsewhere (measured 24 % and 12.6 %).
    assert p.area * 1e6 == pytest.approx(
        row["area_mm2"], rel=0.25 if row["y_ws_mm"] == JUMP else 0.13
    )
    # Extents: 1.5 mm in width and length (measured 1.0 and 1.4 mm, on the 15.8 mm wide
    # centred patch and at the jump; 0.8 mm elsewhere).
    assert abs(p.width * 1e3 - row["width_s_mm"]) <= 1.5
    assert abs(2 * p.half_length.max() * 1e3 - row["length_max_mm"]) <= 1.5
    # Pressure centre on the rail: 0.25 mm, 1.3 mm on the wide centred patch (measured 1.2).
    assert abs(position - row["y_rail_field_pcen_mm"]) <= (1.3 if row["y_ws_mm"] == 0 else 0.25)
    assert math.degrees(p.contact_angle) == pytest.approx(row["gamma_deg"], abs=2.0)


@pytest.mark.parametrize(
    "row", ROWS, ids=lambda r: f"{r['y_ws_mm']:.1f}-{r['side']}-{r['ipatch']:.0f}"
)
def test_creep_forces_against_contact(solved, row):
    dx, ds = creep_deviation(solved, row)
    # 6 % of mu N (measured 5.6 %), except the centred conformal patch's longitudinal
    # force: FASTSIM's -410 N where the exact spin-dominated solution has 0 (14 % of mu N;
    # CONTACT's own KPEC with FASTSIM gives -335 N).
    assert dx <= (0.15 if row["y_ws_mm"] == 0 else 0.06)
    assert ds <= 0.06


def creep_deviation(solved, row):
    """Our creep forces' deviations from the reference's, in units of mu N (x, s).

    CONTACT's creepages (rail relative to the wheel, s to the gauge side on the left rail)
    are prescribed on our patch; its forces act on the rail.
    """
    p, _ = matched(solved, row)
    lateral = -1.0 if row["side"] == "left" else 1.0
    f = p.creep_forces(
        -row["cksi"],
        -row["ceta"] * lateral,
        -row["cphi_rad_per_mm"] * 1e3 * lateral,
        friction=MU,
        shear_modulus=82e9,
        poisson=0.28,
        cells=60,
    )
    mu_n = MU * row["Fn_N"]
    return abs(float(f.fx) + row["Fx_N"]) / mu_n, abs(float(f.fy) + row["Fs_N"] * lateral) / mu_n


# The yawed set's cases outside the general tolerances, with what they measured: 5.0 mm
# right, the tread/root split, where under 12 mrad the exact solution carries 1476 N on the
# tread patch and ours 175 N (the root patch +17 %; their sum the same); 0.5 mm right, the
# conformal patch beside the centre, 14.1 mm wide in the exact solution and 6.0 mm in ours
# (area -39 %; its force, pressure maximum and creep forces within the tolerances); 6.5 mm
# right, the first flange contact after the jump, 1.50 mm longer.
YAWED_SPLIT = (5.0, "right")
YAWED_CONFORMAL = (0.5, "right")
YAWED_JUMP = (6.5, "right")


def yawed_id(r):
    return f"{r['y_ws_mm']:.1f}-{r['yaw_ws_mrad']:.1f}mrad-{r['side']}-{r['ipatch']:.0f}"


@pytest.mark.parametrize("row", YAWED, ids=yawed_id)
def test_zero_yaw_patches_against_the_exact_yawed_solution(solved_yawed, row):
    case = (row["y_ws_mm"], row["side"])
    side = 0 if row["side"] == "left" else 1
    ours = solved_yawed[row["y_ws_mm"]].of_side(side)
    assert len(ours) == row["npatch"]
    if case == YAWED_SPLIT:
        total = sum(r["Fn_N"] for r in YAWED if (r["y_ws_mm"], r["side"]) == case)
        assert sum(p.normal_force for p in ours) == pytest.approx(total, rel=0.01)
        return
    p, position = matched(solved_yawed, row)
    fn = row["Fn_N"]
    assert abs(p.normal_force - fn) <= max(0.10 * fn, 0.01 * WHEEL_LOAD)
    # Measured within 6.8 % (0.5 mm right).
    assert p.max_pressure / 1e6 == pytest.approx(row["pmax_MPa"], rel=0.15)
    if case != YAWED_CONFORMAL:
        # Measured within 9.8 %; widths 1.45 mm, pressure centres 1.2 mm (the centred
        # patch, as at zero yaw), 0.27 mm (0.5 mm left) and 0.2 mm elsewhere.
        assert p.area * 1e6 == pytest.approx(row["area_mm2"], rel=0.13)
        assert abs(p.width * 1e3 - row["width_s_mm"]) <= 1.5
        assert abs(position - row["y_rail_field_pcen_mm"]) <= (1.3 if row["y_ws_mm"] == 0 else 0.3)
    length = 2 * p.half_length.max() * 1e3
    assert abs(length - row["length_max_mm"]) <= (2.0 if case == YAWED_JUMP else 1.5)
    assert math.degrees(p.contact_angle) == pytest.approx(row["gamma_deg"], abs=2.0)


@pytest.mark.parametrize(
    "row", [r for r in YAWED if (r["y_ws_mm"], r["side"]) != YAWED_SPLIT], ids=yawed_id
)
def test_creep_forces_under_yaw_against_contact(solved_yawed, row):
    # The exact solution's creepages, which carry the yaw (its lateral creepage), on our
    # zero-yaw patch: 6 % of mu N (measured 5.2 % in Fx, 6.0 % in Fs), 7 % at the jump
    # (its lateral force 6.3 %, the patch carrying 4.5 % more), the centred patch's Fx as
    # at zero yaw. (Not at YAWED_SPLIT, whose patches carry their load differently.)
    dx, ds = creep_deviation(solved_yawed, row)
    assert dx <= (0.15 if row["y_ws_mm"] == 0 else 0.06)
    assert ds <= (0.07 if (row["y_ws_mm"], row["side"]) == YAWED_JUMP else 0.06)
