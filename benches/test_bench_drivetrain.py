"""pytest-benchmark of the standalone drive train from Python (one call, GIL released)."""

from railwear import gear


def test_drivetrain_one_second_at_300kmh(benchmark):
    # 100,000 RK4 steps of 1e-5 s, recording every 10th: the real-time factor is
    # 1 s over the measured time.
    result = benchmark(gear.simulate_drivetrain, duration=1.0, output_every=10)
    assert result.time[-1] == 1.0
