"""pytest-benchmark of the wear model: accumulation of 100,000 contact samples.

Run: ``python -m pytest benches/test_bench_wear.py --benchmark-only``. Figures go to
BENCHMARKS.md.
"""

import numpy as np
import pytest

from railwear import wear

M = 100_000


@pytest.fixture(scope="module")
def samples():
    # Tread contacts of a 300 km/h run: 4 to 8 mm ellipses, 50 to 90 kN, partial slip
    # with spin, contact positions over +-10 mm of the profile; every tenth sample is an
    # absent second contact (N = 0).
    rng = np.random.default_rng(3)
    normal = rng.uniform(5e4, 9e4, M)
    normal[::10] = 0.0
    return dict(
        normal_force=normal,
        a=rng.uniform(4e-3, 8e-3, M),
        b=rng.uniform(3e-3, 7e-3, M),
        xi=rng.uniform(-2e-3, 2e-3, M),
        eta=rng.uniform(-1e-3, 1e-3, M),
        phi=rng.uniform(-0.5, 0.5, M),
        profile_position=rng.uniform(-1e-2, 1e-2, M),
        radius=np.full(M, 0.43),
        speed=300 / 3.6,
    )


GRID = wear.ProfileGrid.spanning(-0.03, 0.03, 2.5e-4)


def test_accumulate_100k_20x20(benchmark, samples):
    res = benchmark.pedantic(
        wear.accumulate,
        kwargs=dict(samples, dt=2e-3, grid=GRID, nx=20, ny=20),
        rounds=5,
        iterations=1,
    )
    assert res.volume > 0 and res.contacts == M - M // 10


def test_accumulate_100k_t_gamma(benchmark, samples):
    benchmark.pedantic(
        wear.accumulate,
        kwargs=dict(samples, dt=2e-3, grid=GRID, nx=20, ny=20, law="t-gamma"),
        rounds=5,
        iterations=1,
    )


def test_patch_wear_single(benchmark):
    benchmark(wear.patch_wear, 6e-3, 4e-3, 7e4, (5e-4, -3e-4, 0.2), 300 / 3.6)
