"""pytest-benchmark of the cars from Python: real-time factors at 300 km/h with irregularities."""

import pytest

from railwear import car_model, config, track, vehicle
from railwear.irregularities import generate_irregularities, german_high_speed


@pytest.fixture(scope="module")
def irregularities():
    return generate_irregularities(german_high_speed("low"), 2000.0, seed=1)


@pytest.fixture(scope="module")
def curve():
    return track.TrackCase(
        "R7000", radius=7000.0, superelevation=0.15, transition_length=540.0, curve_length=300.0
    )


def test_unpowered_car_curve_with_irregularities(benchmark, irregularities, curve):
    # 840 m, 10.1 s of running: real-time factor = 10.1 s over the measured time.
    car = car_model.Car.preset("unpowered")
    vehicle.simulate(car, length=10.0)  # build the process-wide creep table first
    r = benchmark(vehicle.simulate, car, curve, irregularities=irregularities)
    assert r.time[-1] > 10.0


def test_motor_car_tangent_with_irregularities(benchmark, irregularities):
    # 300 m, 3.6 s of running, drives resolved at 2e-5 s.
    car = car_model.Car.preset("motor")
    r = benchmark(vehicle.simulate, car, length=300.0, irregularities=irregularities)
    assert r.time[-1] > 3.5


@pytest.fixture(scope="module")
def as_the_cycle_runs():
    """The default cycle's R 7000 m case, its wheel and rail."""
    from railwear import profiles

    cfg = config.Cycle.paper()
    case = next(c for c in cfg.cases() if c.name == "R7000")
    return cfg, case, profiles.load(cfg.wheel_profile), profiles.load(cfg.track.rail_profile)


@pytest.mark.parametrize("contact_model", ["hertz", "kik-piotrowski"])
@pytest.mark.parametrize("kind", ["motor", "unpowered"])
def test_a_cycle_run_of_each_car(benchmark, as_the_cycle_runs, kind, contact_model):
    # A run as a cycle step runs it (irregularities, sampling, drive step); the
    # real-time factor per core is its simulated time over the measured time. The contact
    # table is built before (a cycle step builds it once for all its cases), so this is
    # the time loop alone; with either contact model it costs the same.
    from railwear import cycle

    cfg, case, wheel, rail = as_the_cycle_runs
    cfg = cfg.updated({"contact_model": contact_model})
    car = car_model.Car.preset(kind)
    vehicle.simulate(car, length=10.0)  # build the process-wide creep table first
    cycle.simulate_case(cfg, car, case, wheel, rail)  # and this run's contact table
    r = benchmark(cycle.simulate_case, cfg, car, case, wheel, rail)
    benchmark.extra_info["simulated_s"] = float(r.time[-1])
    assert r.time[-1] > 12.0


@pytest.mark.parametrize("contact_model", ["hertz", "kik-piotrowski"])
def test_contact_table_build(benchmark, contact_model):
    # The contact table of LMA on 60E1 (561 lateral positions, both wheels), built anew
    # each round (a new profile each time: the table memo would return it otherwise), as
    # a cycle step builds one per car.
    from railwear import profiles

    car = car_model.Car.preset("unpowered")
    wheel = profiles.load("LMA")
    rounds = iter(range(1, 1_000_000))  # never the unworn profile, which others build

    def build():
        k = next(rounds)
        worn = profiles.Profile(wheel.y, wheel.z - 1e-9 * k, "wheel", "LMA")
        vehicle.simulate(car, None, worn, length=1.0, contact_model=contact_model)

    benchmark.pedantic(build, rounds=3, iterations=1)
