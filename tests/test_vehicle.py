"""The unpowered car on the track: equilibrium, stability, curving, errors."""

import functools
import math

import numpy as np
import pytest

from railwear import car_model, config, irregularities, track, vehicle
from railwear.errors import InvalidArgumentError, SimulationError

CAR = car_model.Car.preset("unpowered")
V300 = 300 / 3.6


def test_bodies_and_degrees_of_freedom():
    assert CAR.dof == 50
    assert len(CAR.bodies) == 15
    assert sum(b.startswith("wheelset") for b in CAR.bodies) == 4
    assert sum(b.startswith("axle box") for b in CAR.bodies) == 8


def test_static_equilibrium_wheel_loads_share_the_weight():
    r = vehicle.simulate(CAR, length=150.0)
    late = r.position > 75.0
    q = r.track_fz.sum(axis=2)[late].mean(axis=0)
    # The car's weight over its eight wheels (carbody 43 862.5 kg, frames 2 x 2400 kg,
    # wheelsets 4 x 1850 kg: the preset's masses).
    share = (43_862.5 + 2 * 2400 + 4 * 1850) * 9.81 / 8
    np.testing.assert_allclose(q, share, rtol=5e-3)
    assert CAR.static_wheel_load == pytest.approx(share, rel=1e-12)


def test_tangent_at_300_kmh_is_stable_and_lateral_motion_decays():
    r = vehicle.simulate(CAR, length=400.0, initial_lateral=0.003)
    y = np.abs(r.wheelset_lateral())
    assert y[0].max() == pytest.approx(0.003)
    assert y[r.time > r.time[-1] - 0.5].max() < 0.1 * 0.003


def test_balance_speed_gives_no_unbalanced_lateral_force():
    # R = 7000 m with 150 mm cant: in the circular curve, the sum of the track-plane
    # lateral wheel forces is the car's mass times the unbalanced acceleration.
    case = track.TrackCase(
        "R7000", radius=7000.0, superelevation=0.15, transition_length=540.0, curve_length=250.0
    )
    mass = (43_862.5 + 2 * 2400 + 4 * 1850) * 1.0
    v_bal = track.balance_speed(7000.0, 0.15)
    sums = {}
    for v in (v_bal, V300):
        r = vehicle.simulate(CAR, case, speed=v, output_rate=200)
        inside = r.position > 540.0 + 100.0
        sums[v] = r.track_fy.sum(axis=(1, 2))[inside].mean()
    weight = mass * 9.81
    assert abs(sums[v_bal]) < 1e-3 * weight
    # 300 km/h is a little above the balance speed: the difference matches m * delta a
    # (the track frame's cant rotates the lateral axis; sign: outwards, to the right).
    a = track.unbalanced_lateral_acceleration(V300, 7000.0, 0.15)
    # (measured 618 N against 620 N)
    assert sums[V300] - sums[v_bal] == pytest.approx(mass * a * math.cos(0.1), rel=0.01)


def test_unpowered_car_has_no_mean_longitudinal_creep_force():
    r = vehicle.simulate(CAR, length=200.0)
    late = r.position > 100.0
    assert np.abs(r.fx[late][:, :, 0].mean(axis=0)).max() < 50.0


def test_irregular_track_is_reproducible_and_loads_vary():
    irr = irregularities.generate_irregularities(
        irregularities.german_high_speed("low"), 1000.0, seed=7
    )
    a = vehicle.simulate(CAR, length=150.0, irregularities=irr)
    b = vehicle.simulate(CAR, length=150.0, irregularities=irr)
    np.testing.assert_array_equal(a.normal_force, b.normal_force)
    late = a.position > 60.0
    q = a.track_fz.sum(axis=2)[late]
    # Wheel loads vary about their static value, by several per cent at 300 km/h.
    assert 0.02 < q.std(axis=0).mean() / CAR.static_wheel_load < 0.4
    assert abs(q.mean() / CAR.static_wheel_load - 1) < 0.02


def test_bad_input_is_refused():
    with pytest.raises(InvalidArgumentError) as info:
        vehicle.simulate(CAR, length=10.0, speed=-1.0)
    assert info.value.argument == "speed"
    with pytest.raises(InvalidArgumentError):
        car_model.Car.preset("tram")
    with pytest.raises(InvalidArgumentError) as info:
        vehicle.simulate(CAR)
    assert info.value.argument == "length"
    with pytest.raises(InvalidArgumentError) as info:
        vehicle.simulate(CAR, length=10.0, dt=float("nan"))
    assert info.value.argument == "dt"


def test_unstable_integration_is_a_simulation_error():
    with pytest.raises(SimulationError) as info:
        vehicle.simulate(CAR, length=50.0, dt=5e-3, initial_lateral=0.002)
    assert info.value.time is not None


MOTOR = car_model.Car.preset("motor")


@pytest.fixture(scope="module")
def motor_run():
    return vehicle.simulate(MOTOR, length=120.0)


def test_motor_car_bodies_and_degrees_of_freedom():
    assert MOTOR.dof == 86
    assert len(MOTOR.bodies) == 31
    for part in ("motor housing", "motor rotor", "pinion", "gearbox housing"):
        assert sum(b.startswith(part) for b in MOTOR.bodies) == 4
    # The motors' and gearboxes' weight is carried: the wheel loads sum to the car's
    # weight (motor housings 635 kg, gearboxes 400 kg each: the preset's masses).
    assert MOTOR.static_wheel_load == pytest.approx(
        (43_862.5 + 2 * 2400 + 4 * 1850 + 4 * 635 + 4 * 400) * 9.81 / 8, rel=1e-12
    )


def test_motor_car_wheel_loads_carry_its_weight(motor_run):
    late = motor_run.position > 60.0
    q = motor_run.track_fz.sum(axis=2)[late].mean(axis=0)
    assert q.sum() == pytest.approx(8 * MOTOR.static_wheel_load, rel=5e-3)


def test_traction_balances_running_resistance(motor_run):
    # The paper: about 3.3 kN mean longitudinal creep force per motor-car wheel at
    # 300 km/h (the preset's running resistance is calibrated to it); the unpowered car
    # none.
    late = motor_run.position > 60.0
    fx = motor_run.fx[late][:, :, 0].mean(axis=0)
    np.testing.assert_allclose(fx, 3.3e3, rtol=0.05)
    # The motor car's longitudinal creepage exceeds the unpowered car's.
    t = vehicle.simulate(CAR, length=120.0)
    xi_m = np.abs(motor_run.xi[late][:, :, 0]).mean()
    xi_t = np.abs(t.xi[t.position > 60.0][:, :, 0]).mean()
    assert xi_m > 100 * xi_t
    # Drive flank in contact, motors inside their envelope.
    assert np.all(motor_run.contact_state[late] == 1.0)
    assert np.all(motor_run.motor_torque[late] > 0)


def test_multirate_drive_integration_matches_single_rate():
    irr = irregularities.generate_irregularities(
        irregularities.german_high_speed("low"), 1000.0, seed=3
    )
    kw = dict(length=60.0, irregularities=irr, output_rate=500)
    single = vehicle.simulate(MOTOR, dt=1e-5, drive_step=None, **kw)
    # At the cycle's drive step (measured: 1.3, 3.1, 4.9 and 2.0 %; VALIDATION.md).

    multi = vehicle.simulate(MOTOR, drive_step=config.Cycle().numerics.drive_step, **kw)
    for key, tol in (
        ("mesh_force_mean", 1e-3),
        ("mesh_force_std", 0.02),
        ("dte_std", 0.04),
        ("stress_hertz_std", 0.05),
        ("stress_hertz_max", 0.03),
    ):
        np.testing.assert_allclose(
            multi.gear_statistics[key], single.gear_statistics[key], rtol=tol, err_msg=key
        )
    late = single.position > 40.0
    np.testing.assert_allclose(
        multi.fx[late][:, :, 0].mean(axis=0), single.fx[late][:, :, 0].mean(axis=0), rtol=0.02
    )


def test_gear_statistics_are_physical(motor_run):
    g = motor_run.gear_statistics
    # Mean mesh force: the motor torque over the pinion's base radius (statics).
    rb1 = (
        29
        * 0.006
        / math.cos(math.radians(20))
        * math.cos(math.atan(math.tan(math.radians(20)) / math.cos(math.radians(20))))
        / 2
    )
    torque = motor_run.motor_torque[motor_run.position > 60.0].mean()
    np.testing.assert_allclose(g["mesh_force_mean"], torque / rb1, rtol=0.01)
    assert np.all(g["mesh_force_std"] > 0) and np.all(g["stress_hertz_max"] > 0)
    assert np.all(g["stress_hertz_max"] >= g["stress_hertz_mean"])


def test_critical_speed_is_above_300_kmh():
    # A 4 mm lateral kick at 400 km/h on nominal profiles dies out: the hunting (critical)
    # speed of the preset is above the 300 km/h of operation (measured: stable to
    # 700 km/h, flange climbing at 800 km/h after a 7 mm kick; VALIDATION.md).
    v = 400 / 3.6
    r = vehicle.simulate(CAR, length=v * 3.0, speed=v, initial_lateral=0.004, output_rate=200)
    y = np.abs(r.wheelset_lateral())
    assert y[r.time > r.time[-1] - 0.5].max() < 0.25 * 0.004


def test_adaptive_integrator_agrees_with_rk4():
    irr = irregularities.generate_irregularities(
        irregularities.german_high_speed("low"), 1000.0, seed=3
    )
    # RK4 at 4e-4 s (wheel-load std 4.3 % from 1e-4 s on the worst wheel of this short
    # window; 5.0 % at the default 6.7e-4 s).
    a = vehicle.simulate(CAR, length=120.0, irregularities=irr, dt=4e-4)
    b = vehicle.simulate(CAR, length=120.0, irregularities=irr, integrator="dopri5")
    late = a.position > 60.0
    np.testing.assert_allclose(
        b.track_fz.sum(axis=2)[late].std(axis=0),
        a.track_fz.sum(axis=2)[late].std(axis=0),
        rtol=0.05,
    )
    np.testing.assert_allclose(b.wheelset_lateral(), a.wheelset_lateral(), atol=2e-4)
    with pytest.raises(InvalidArgumentError):
        vehicle.simulate(CAR, length=10.0, integrator="euler")


@pytest.mark.parametrize("kind", ["unpowered", "motor"])
def test_tightest_paper_curve_with_irregularities(kind):
    # R 3000 m, 150 mm cant at 300 km/h (1.3 m/s2 unbalanced): flange-side two-point
    # contact on the outer wheels, the run completes and the outer rail carries the load.
    case = next(c for c in track.paper_cases() if c.name == "R3000")
    irr = irregularities.generate_irregularities(
        irregularities.german_high_speed("low"), 2000.0, seed=2
    )
    car = car_model.Car.preset(kind)
    r = vehicle.simulate(car, case.shortened(600.0), irregularities=irr, output_rate=200)
    curve = r.position > case.shortened(600.0).length - 150.0
    q = r.track_fz.sum(axis=2)[curve].mean(axis=0)
    outer = 1 if case.direction > 0 else 0  # right wheels are outer in a left curve
    assert q[outer::2].mean() > q[1 - outer :: 2].mean()
    assert np.all(np.isfinite(r.normal_force))


def test_flange_climbing_stops_the_run_naming_time_and_place():
    v = 800 / 3.6
    # At the default step it is run once more at half the step, with a warning.
    with (
        pytest.warns(RuntimeWarning, match="running again at"),
        pytest.raises(SimulationError, match="derailment quotient") as info,
    ):
        vehicle.simulate(CAR, length=v * 2.0, speed=v, initial_lateral=0.007, output_rate=200)
    assert "s = " in str(info.value) and info.value.time > 0


def test_a_changed_parameter_changes_the_car_and_bad_ones_are_named():
    heavier = car_model.Car.preset("unpowered", {"carbody_mass": 45_862.5})
    extra = 2000.0 * 9.81 / 8  # the preset's g (m/s**2)
    assert heavier.static_wheel_load - CAR.static_wheel_load == pytest.approx(extra, rel=1e-9)
    assert heavier.parameters()["carbody_mass"] == 45_862.5
    assert heavier.overrides == (("carbody_mass", 45_862.5),)
    # The wheels carry the extra weight in a run as well.
    r = vehicle.simulate(heavier, length=150.0)
    q = r.track_fz.sum(axis=2)[r.position > 75.0].mean()
    assert q == pytest.approx(heavier.static_wheel_load, rel=5e-3)
    for bad, name in [
        ({"carbody_mas": 1.0}, "carbody_mas"),
        ({"wheel_radius": -0.4}, "wheel_radius"),
        ({"yaw_damper_knee": 0.0}, "yaw_damper_knee"),
        ({"primary_ky": float("nan")}, "primary_ky"),
    ]:
        with pytest.raises(InvalidArgumentError) as info:
            car_model.Car.preset("motor", bad)
        assert info.value.argument == name


def test_a_remembered_contact_table_is_the_one_of_its_profiles():
    # The time loop reuses the contact table of a profile pair it built before (a cycle
    # step runs every case on one pair): switching pairs must switch tables.
    from railwear import profiles

    car = car_model.Car.preset("unpowered")
    runs = [
        vehicle.simulate(car, length=40.0, wheel_profile=profiles.load(name))
        for name in ("S1002", "LMA", "S1002")
    ]
    np.testing.assert_array_equal(runs[0].radius, runs[2].radius)
    assert not np.array_equal(runs[0].radius, runs[1].radius)


def test_the_default_step_is_the_cars_and_divides_the_sampling_interval():
    assert MOTOR.time_step == car_model.DRIVEN_DT and CAR.time_step == car_model.DEFAULT_DT
    assert MOTOR.drives == 4 and CAR.drives == 0
    r = vehicle.simulate(CAR, length=20.0, output_rate=200.0)
    # 6.7e-4 s does not divide 5 ms: the longest step below it that does, 5 ms / 8.
    assert r.time_step == pytest.approx(5e-3 / 8, rel=1e-12)
    np.testing.assert_allclose(np.diff(r.time), 5e-3, rtol=1e-9)


def test_a_default_step_that_diverges_runs_again_at_half_the_step():
    # A 40 kg rail mass puts the rail on the Hertz contact near 860 Hz: omega dt = 3.6 at
    # the default step (RK4's limit 2.8), 1.8 at half of it.
    light = car_model.Car.preset("unpowered", {"track_mass": 40.0})
    with pytest.warns(RuntimeWarning, match="running again at"):
        r = vehicle.simulate(light, length=30.0)
    assert r.time_step == pytest.approx(car_model.DEFAULT_DT / 2)
    assert np.all(np.isfinite(r.normal_force)) and r.position[-1] >= 29.9
    with pytest.raises(SimulationError):
        vehicle.simulate(light, length=30.0, dt=car_model.DEFAULT_DT)


def test_the_unpowered_cars_default_step_gives_the_run_statistics_of_1e_4_s(monkeypatch):
    # The cycle's R 7000 m case (LMA, TB/T 3352 x 2.07) at the default 6.7e-4 s and at
    # 1e-4 s: wheel-load and lateral-force standard deviations and the mean lateral
    # creepage of every wheel within 1 % (measured 0.58, 0.18 and 0.13 %, BENCHMARKS.md).
    from railwear import cycle, profiles

    cfg = config.Cycle()
    case = next(c for c in cfg.cases() if c.name == "R7000")
    wheel, rail = profiles.load(cfg.wheel_profile), profiles.load(cfg.track.rail_profile)
    default = cycle.simulate_case(cfg, CAR, case, wheel, rail)
    assert default.time_step == car_model.DEFAULT_DT
    monkeypatch.setattr(vehicle, "simulate", functools.partial(vehicle.simulate, dt=1e-4))
    fine = cycle.simulate_case(cfg, CAR, case, wheel, rail)

    def stats(r):
        late = r.position > 100.0
        return [
            r.track_fz.sum(axis=2)[late].std(axis=0),
            r.track_fy.sum(axis=2)[late].std(axis=0),
            np.abs(r.eta[late][:, :, 0]).mean(axis=0),
        ]

    for got, ref in zip(stats(default), stats(fine), strict=True):
        np.testing.assert_allclose(got, ref, rtol=0.01)
