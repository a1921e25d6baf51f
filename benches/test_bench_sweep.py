"""pytest-benchmark of a sweep's bookkeeping: spec expansion, the summary and sensitivities.

Run: ``python -m pytest benches/test_bench_sweep.py --benchmark-only``. The sweep's
speed-up on Dask workers (8 quick cycles, minutes) is measured by
``python benches/sweep_speedup.py``; figures in BENCHMARKS.md.
"""

from pathlib import Path

import numpy as np
import pytest

from railwear import sweep
from railwear.sweep_spec import SweepSpec

# 3 x 2 x 3 seeds x 100 Monte Carlo samples of three parameters: 1800 runs.
LARGE = {
    "base": {"preset": "quick"},
    "vary": {"speed": [69.4, 76.4, 83.3], "motor": {"yaw_damper_c1": [1.2e6, 2.45e6]}},
    "seeds": 3,
    "monte_carlo": {
        "samples": 100,
        "seed": 1,
        "method": "latin-hypercube",
        "track.friction": {"dist": "uniform", "low": 0.25, "high": 0.45},
        "car": {"primary_kx": {"dist": "truncnormal", "mean": 1.468e7, "std": 2e6, "low": 8e6}},
        "track.irregularity_scale": {"dist": "lognormal", "median": 1.0, "sigma": 0.25},
    },
}


def test_expand_and_validate_1800_runs(benchmark):
    spec = benchmark.pedantic(SweepSpec.from_dict, args=(LARGE,), rounds=3, iterations=1)
    assert len(spec.runs()) == 1800


@pytest.fixture(scope="module")
def finished():
    spec = SweepSpec.from_dict(LARGE)
    rng = np.random.default_rng(0)
    records = []
    for r in spec.runs():
        v = r.values
        d = (
            1e-4
            * v["speed"]
            / 80
            * v["track.irregularity_scale"]
            * (1 + 0.02 * rng.standard_normal())
        )
        records.append(
            sweep.RunRecord(
                r.index,
                r.id,
                dict(v),
                r.sample,
                "done",
                max_depth={"motor": 1.3 * d, "unpowered": d},
                mileage={"motor": 4500e3, "unpowered": 4500e3},
                wall_time=20.0,
            )
        )
    return sweep.SweepResult(spec, Path("."), records)


def test_summary_and_sensitivities_of_1800_runs(benchmark, finished):
    text = benchmark.pedantic(sweep.summary_markdown, args=(finished,), rounds=3, iterations=1)
    assert "| 1 | track.irregularity_scale |" in text or "| 1 | speed |" in text
