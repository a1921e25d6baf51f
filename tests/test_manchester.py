"""The non-Hertzian contact against CONTACT's exact solution of the Manchester benchmark.

Reference: tests/data/manchester/contact_y0.csv (its README says how it was produced). The
tolerances are the model's, measured on the 63 patches of the zero-yaw set, and they exceed
the oracle's own grid error (0.6 % on pmax, 3.4 % on flange areas, 0.1 mm on extents) by far:
the difference is the method's (planar patches, virtual penetration, FASTSIM), not CONTACT's
discretisation.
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


def reference_rows():
    with open(DATA / "manchester" / "contact_y0.csv", newline="") as f:
        return [
            {k: (v if k == "side" else float(v)) for k, v in r.items()} for r in csv.DictReader(f)
        ]


ROWS = reference_rows()
SHIFTS = sorted({r["y_ws_mm"] for r in ROWS})


@pytest.fixture(scope="module")
def solved():
    wheel = formats.read(DATA / "profiles" / "MBench_S1002_v3.prw")
    rail = formats.read(DATA / "profiles" / "MBench_UIC60_v3.prr")
    return {
        y: nonhertzian.patches(
            wheel,
            rail,
            -y * 1e-3,  # CONTACT's shift is towards the right rail
            vertical_force=WHEEL_LOAD,
            nominal_radius=0.46,
            flange_back=1.360,
            rail_inclination=0.0,  # the rail file is already inclined 1:40
            samples=400,
        )
        for y in SHIFTS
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
    # CONTACT's creepages (rail relative to the wheel, s to the gauge side on the left
    # rail) prescribed on our patch; its forces act on the rail.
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
    # 6 % of mu N (measured 5.6 %), except the centred conformal patch's longitudinal
    # force: FASTSIM's -410 N where the exact spin-dominated solution has 0 (14 % of mu N;
    # CONTACT's own KPEC with FASTSIM gives -335 N).
    tol_x = 0.15 if row["y_ws_mm"] == 0 else 0.06
    assert abs(float(f.fx) + row["Fx_N"]) <= tol_x * mu_n
    assert abs(float(f.fy) + row["Fs_N"] * lateral) <= 0.06 * mu_n
