"""pytest-benchmark of the Python API, with the plain-numpy FASTSIM as baseline.

Run: ``python -m pytest benches --benchmark-only`` (CI runs them once with
``--benchmark-disable`` to check that they work). Figures go to BENCHMARKS.md.
"""

import numpy as np
import pytest
from numpy_fastsim import fastsim_numpy

from railwear import contact

A, B, N = 6e-3, 4e-3, 7e4
CREEP = (5e-4, -3e-4, 0.2)
G, NU, MU = 8.2e10, 0.28, 0.35
M = 100_000


@pytest.fixture(scope="module")
def batch():
    rng = np.random.default_rng(1)
    return dict(
        a=rng.uniform(4e-3, 8e-3, M),
        b=rng.uniform(3e-3, 7e-3, M),
        normal_force=rng.uniform(5e4, 9e4, M),
        xi=rng.uniform(-2e-3, 2e-3, M),
        eta=rng.uniform(-1e-3, 1e-3, M),
        phi=rng.uniform(-0.5, 0.5, M),
    )


def test_numpy_baseline_matches_rust():
    ref = contact.fastsim(A, B, N, CREEP, friction=MU, shear_modulus=G, poisson=NU)
    fx, fy, mz = fastsim_numpy(A, B, N, *CREEP, MU, G, NU)
    assert fx == pytest.approx(ref.fx, rel=1e-10) and fy == pytest.approx(ref.fy, rel=1e-10)


def test_fastsim_single_rust(benchmark):
    benchmark(contact.fastsim, A, B, N, CREEP, friction=MU, shear_modulus=G, poisson=NU)


def test_fastsim_single_numpy(benchmark):
    benchmark(fastsim_numpy, A, B, N, *CREEP, MU, G, NU)


def test_fastsim_batch_rust_100k(benchmark, batch):
    benchmark.pedantic(
        contact.fastsim_batch, kwargs=dict(batch, friction=MU), rounds=5, iterations=1
    )


def test_fastsim_batch_numpy_1k(benchmark, batch):
    # The baseline is too slow for the full batch: 1000 contacts, one numpy call each.
    def run():
        for k in range(1000):
            fastsim_numpy(
                batch["a"][k],
                batch["b"][k],
                batch["normal_force"][k],
                batch["xi"][k],
                batch["eta"][k],
                batch["phi"][k],
                MU,
                G,
                NU,
            )

    benchmark.pedantic(run, rounds=3, iterations=1)


def test_creep_law_fast_100k(benchmark, batch):
    contact.creep_forces_fast(A, B, N, *CREEP)  # build the table outside the timing
    benchmark.pedantic(
        contact.creep_forces_fast, kwargs=dict(batch, friction=MU), rounds=5, iterations=1
    )


def test_hertz_100k(benchmark, batch):
    curv_a = np.full(M, 1.16)
    curv_b = np.linspace(1.0, 50.0, M)
    benchmark.pedantic(
        contact.hertz, args=(curv_a, curv_b, batch["normal_force"]), rounds=5, iterations=1
    )


def test_nonhertzian_patches_of_a_wheelset(benchmark):
    # Both wheels of S1002 on 60E1 at 1360 mm, 4 mm off centre, under 70 kN each: the
    # geometry, the overlap sections and the load solve (what a contact-table row costs).
    from railwear import nonhertzian, profiles

    wheel, rail = profiles.load("S1002"), profiles.load("60E1")
    c = benchmark(nonhertzian.patches, wheel, rail, 0.004, vertical_force=7e4, flange_back=1.360)
    assert len(c.patches) == 2
