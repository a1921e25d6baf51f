"""The fast creep-force law against FASTSIM over the creepage range a vehicle sees."""

import numpy as np
import pytest

from railwear import contact
from railwear.materials import STEEL_SHEAR_MODULUS


def test_fast_law_within_stated_tolerance():
    # Tread and flange contacts of a high-speed wheelset: ellipses from 2 to 12 mm,
    # loads 20 to 150 kN, |xi|, |eta| up to 1 %, spin up to 3 rad/m.
    rng = np.random.default_rng(2026)
    m = 20000
    a = rng.uniform(2e-3, 12e-3, m)
    b = a * np.exp(rng.uniform(np.log(0.25), np.log(4.0), m))
    n = rng.uniform(2e4, 1.5e5, m)
    xi = rng.uniform(-1e-2, 1e-2, m) * rng.uniform(0, 1, m) ** 2
    eta = rng.uniform(-1e-2, 1e-2, m) * rng.uniform(0, 1, m) ** 2
    phi = rng.uniform(-3.0, 3.0, m) * rng.uniform(0, 1, m)
    mu = rng.uniform(0.15, 0.5, m)
    ref = contact.fastsim_batch(a, b, n, xi, eta, phi, friction=mu, nx=25, ny=25)
    fast = contact.creep_forces_fast(a, b, n, xi, eta, phi, friction=mu)
    err = np.hypot(fast.fx - ref.fx, fast.fy - ref.fy) / (mu * n)
    # Normalised creepages, computed here from Kalker's coefficients.
    k = contact.kalker_coefficients(a, b)
    g = STEEL_SHEAR_MODULUS
    norm = np.maximum.reduce(
        [
            np.abs(g * a * b * k.c11 * xi),
            np.abs(g * a * b * k.c22 * eta),
            np.abs(g * (a * b) ** 1.5 * k.c23 * phi),
        ]
    ) / (3 * mu * n)
    assert err.max() < contact.FAST_LAW_TOLERANCE, err.max()
    assert np.sqrt(np.mean(err**2)) < contact.FAST_LAW_TOLERANCE / 5
    # The table answers partial slip (normalised creepages up to 3, the documented range);
    # deeper sliding is FASTSIM itself.
    inside = norm <= 3.0
    assert inside.mean() > 0.8  # the sample is mostly the table's range
    assert err[~inside].max() < 1e-12


def test_fast_law_symmetry_and_zero():
    f = contact.creep_forces_fast(
        6e-3, 4e-3, 7e4, [0.0, 1e-3, -1e-3], [0.0, 2e-4, -2e-4], [0.0, 0.5, -0.5]
    )
    assert abs(f.fx[0]) < 1e-12 * 7e4 and abs(f.fy[0]) < 1e-12 * 7e4
    assert f.fx[1] == -f.fx[2] and f.fy[1] == -f.fy[2]


def test_fast_law_beyond_the_table_ratio_is_fastsim():
    # b/a outside Kalker's table range [0.1, 10]: the law runs FASTSIM on its grid.
    for a, b in [(1e-3, 2e-2), (2e-2, 1e-3)]:
        f = contact.creep_forces_fast(a, b, 5e4, 1e-3, -5e-4, 0.3)
        r = contact.fastsim(a, b, 5e4, (1e-3, -5e-4, 0.3), nx=25, ny=25)
        assert f.fx == pytest.approx(r.fx, rel=1e-12) and f.fy == pytest.approx(r.fy, rel=1e-12)
