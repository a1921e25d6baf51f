"""The standalone drive train: traction balance, mesh-frequency response, energy, errors."""

import dataclasses
import math

import numpy as np
import pytest

from railwear import gear
from railwear.errors import InvalidArgumentError, SimulationError

V300 = 300 / 3.6
PRESET = gear.Drivetrain.preset()


@pytest.fixture(scope="module")
def run():
    return gear.simulate_drivetrain(duration=0.3)


def test_preset_names_the_paper_calibration():
    # 3.3 kN per wheel at 300 km/h is the paper's mean longitudinal creep force.
    r0, r1, r2 = PRESET.resistance
    assert r0 + r1 * V300 + r2 * V300**2 == pytest.approx(2 * 3.3e3, rel=1e-12)
    assert PRESET.set_speed == pytest.approx(V300)
    # The motor can deliver that at 300 km/h.
    omega = V300 / PRESET.wheel_radius * PRESET.gear.z2 / PRESET.gear.z1
    available = min(PRESET.motor_max_torque, PRESET.motor_rated_power / omega)
    assert available * omega > 2 * 3.3e3 * V300


def test_traction_balances_the_running_resistance(run):
    tail = slice(len(run.time) // 2, None)
    assert run.creep_force[tail].mean() == pytest.approx(3.3e3, rel=0.02)
    assert abs(run.speed[tail].mean() - V300) < 5e-3
    assert np.all(run.contact_state[tail] == 1.0)
    assert -1e-3 < run.creepage[tail].mean() < 0  # driven: wheel faster than the train


def test_mesh_force_spectrum_peaks_at_mesh_frequency(run):
    tail = slice(len(run.time) // 4, None)
    t, f = run.time[tail], run.mesh_force[tail]
    dt = t[1] - t[0]
    spec = np.abs(np.fft.rfft(f - f.mean()))
    freq = np.fft.rfftfreq(f.size, dt)
    f_mesh = PRESET.gear.z2 * run.omega_wheel[tail].mean() / (2 * math.pi)
    band = freq > 50.0
    peak = freq[band][np.argmax(spec[band])]
    assert abs(peak - f_mesh) <= 2 * (freq[1] - freq[0]), (peak, f_mesh)


def test_static_transmission_error_is_force_over_mean_stiffness(run):
    tail = slice(len(run.time) // 2, None)
    k_mean = PRESET.gear.properties()["mesh_stiffness"]
    te = run.dte[tail].mean() - PRESET.backlash_half_gap
    assert te == pytest.approx(run.mesh_force[tail].mean() / k_mean, rel=0.02)


def test_energy_conserved_without_damping_friction_and_rail():
    d = dataclasses.replace(
        PRESET,
        mesh_damping_ratio=0.0,
        tooth_friction=0.0,
        coupling_damping=0.0,
        housing_damping=0.0,
        backlash_half_gap=0.0,
        rail_contact=False,
        resistance=(0.0, 0.0, 0.0),
        set_speed=None,
        torque=800.0,
    )
    r = gear.simulate_drivetrain(d, duration=1.0, dt=5e-6, output_every=100)
    # The motor torque does work: subtract it, W = integral of T omega_motor dt.
    assert np.all(r.motor_torque == 800.0)
    e = r.energy - r.energy[0]
    dt = r.time[1] - r.time[0]
    # Rotor angle from its speed (trapezoid on the 100-step samples is exact enough for
    # a nearly constant acceleration).
    mean_speed = 0.5 * (r.omega_motor[1:] + r.omega_motor[:-1])
    work = 800.0 * np.concatenate([[0.0], np.cumsum(mean_speed * dt)])
    drift = np.abs(e - work).max() / r.energy[0]
    assert drift < 1e-6, drift


def test_bad_input_names_the_parameter():
    with pytest.raises(InvalidArgumentError) as info:
        gear.simulate_drivetrain(dataclasses.replace(PRESET, wheel_load=-1.0), duration=1e-3)
    assert info.value.argument == "wheel_load"
    with pytest.raises(InvalidArgumentError) as info:
        gear.simulate_drivetrain(dataclasses.replace(PRESET, torque=100.0), duration=1e-3)
    assert info.value.argument == "set_speed"
    with pytest.raises(InvalidArgumentError) as info:
        gear.simulate_drivetrain(dataclasses.replace(PRESET, coupling_stiffness=float("nan")))
    assert info.value.argument == "coupling stiffness"
    with pytest.raises(InvalidArgumentError) as info:
        gear.simulate_drivetrain(duration=1.0, dt=0.0)
    assert info.value.argument == "dt"


def test_braking_to_standstill_is_a_simulation_error():
    d = dataclasses.replace(PRESET, set_speed=None, torque=-1300.0)
    with pytest.raises(SimulationError) as info:
        gear.simulate_drivetrain(d, speed=0.5, duration=2.0, dt=2e-5, output_every=50)
    assert info.value.time is not None and 0 < info.value.time < 2.0
