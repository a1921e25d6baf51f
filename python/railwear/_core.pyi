"""Type stubs of the Rust extension module ``railwear._core`` (checked by tests/test_package.py)."""

from typing import Any, TypedDict

import numpy as np
import numpy.typing as npt

__version__: str
STEEL_YOUNG: float
STEEL_POISSON: float

_F = npt.NDArray[np.float64]

class _GearSpec(TypedDict):
    """The gear spec dict of crates/railwear-py/src/gear.rs ``spec_dict`` (stub only)."""

    z1: int
    z2: int
    mn: float
    alpha_n: float
    beta: float
    b: float
    x1: float
    x2: float
    hfp: float
    youngs_modulus: float
    poisson: float

class _FastsimFields(TypedDict):
    """The per-cell fields of ``fastsim`` (contact.rs), each (ny, nx)."""

    x: _F
    y: _F
    area: _F
    px: _F
    py: _F
    sx: _F
    sy: _F
    slip: npt.NDArray[np.bool_]

class _WearTotals(TypedDict):
    """The totals of ``wear_accumulate`` (wear.rs)."""

    volume: float
    off_grid_volume: float
    work: float
    energy_time: float
    contact_time: float
    contacts: int
    region_depth: _F

def hertz(
    a_curv: _F, b_curv: _F, normal_force: _F, young: float, poisson: float
) -> tuple[_F, _F, _F, _F, _F]: ...
def hertz_shape(a_curv: _F, b_curv: _F, young: float, poisson: float) -> tuple[_F, _F, _F, _F]: ...
def kalker(a: _F, b: _F, poisson: float) -> tuple[_F, _F, _F]: ...
def fastsim(
    a: float,
    b: float,
    normal_force: float,
    xi: float,
    eta: float,
    phi: float,
    mu: float,
    shear_modulus: float,
    poisson: float,
    nx: int,
    ny: int,
    traction_bound: str,
) -> tuple[float, float, float, _FastsimFields]: ...
def fastsim_many(
    a: _F,
    b: _F,
    normal_force: _F,
    xi: _F,
    eta: _F,
    phi: _F,
    mu: _F,
    shear_modulus: float,
    poisson: float,
    nx: int,
    ny: int,
    traction_bound: str,
) -> tuple[_F, _F, _F]: ...
def creep_table_many(
    a: _F,
    b: _F,
    normal_force: _F,
    xi: _F,
    eta: _F,
    phi: _F,
    mu: _F,
    shear_modulus: float,
    poisson: float,
) -> tuple[_F, _F, _F]: ...
def creep_table_tolerance() -> float: ...
def contact_table(
    wheel_y: _F,
    wheel_z: _F,
    rail_y: _F,
    rail_z: _F,
    y: _F,
    yaw: float,
    nominal_radius: float,
    flange_back: float,
    taping_line_offset: float,
    gauge: float,
    gauge_depth: float,
    inclination: float,
) -> dict[str, _F]: ...
def nonhertz_patches(
    wheel_y: _F,
    wheel_z: _F,
    rail_y: _F,
    rail_z: _F,
    y: float,
    nominal_radius: float,
    flange_back: float,
    taping_line_offset: float,
    gauge: float,
    gauge_depth: float,
    inclination: float,
    vertical_force: tuple[float, float] | None,
    vertical_approach: tuple[float, float] | None,
    samples: int,
    young: float,
    poisson: float,
) -> dict[str, Any]: ...
def nonhertz_normal(
    s0: float, ds: float, depth: _F, curvature: _F, young: float, poisson: float
) -> list[dict[str, Any]]: ...
def nonhertz_creep(
    s: _F,
    ds: float,
    half_length: _F,
    peak_pressure: _F,
    normal_force: float,
    area: float,
    width: float,
    centre: float,
    xi: float,
    eta: float,
    phi: float,
    friction: float,
    shear_modulus: float,
    poisson: float,
    nx: int,
) -> tuple[float, float, float]: ...
def gear_preset_traction_300kmh() -> _GearSpec: ...
def gear_properties(spec: dict[str, float | int]) -> dict[str, float]: ...
def gear_mesh_stiffness(spec: dict[str, float | int], phase: _F) -> _F: ...
def gear_mesh_force(
    spec: dict[str, float | int],
    delta: _F,
    delta_dot: _F,
    phase: _F,
    backlash_half_gap: float,
    damping_ratio: float,
    equivalent_mass: float,
    mu: float,
) -> dict[str, _F]: ...
def gear_transmission_error(
    spec: dict[str, float | int], theta_pinion: _F, theta_gear: _F, theta_housing: _F
) -> _F: ...
def gear_equivalent_mass(
    spec: dict[str, float | int], inertia_pinion: float, inertia_gear: float
) -> float: ...
def gear_contact_stress(spec: dict[str, float | int], normal_force: _F) -> _F: ...
def drivetrain_preset_crh380a() -> dict[str, Any]: ...
def drivetrain_simulate(
    params_dict: dict[str, Any], speed: float, duration: float, dt: float, output_every: int
) -> dict[str, Any]: ...

CONTACT_FIELDS: list[str]
GEAR_FIELDS: list[str]

def car_build(text: str, file: str, parameters: dict[str, float]) -> dict[str, Any]: ...
def car_render(text: str, file: str, parameters: dict[str, float]) -> str: ...
def car_simulate(
    text: str,
    file: str,
    parameters: dict[str, float],
    wheel_y: _F,
    wheel_z: _F,
    rail_y: _F,
    rail_z: _F,
    mounting: dict[str, float],
    track_s0: float,
    track_ds: float,
    curvature: _F,
    cant: _F,
    irr_s0: float,
    irr_ds: float,
    irregularity: list[_F] | tuple[_F, _F, _F, _F],
    speed: float,
    s_start: float,
    duration: float,
    dt: float,
    output_every: int,
    mu: float,
    table_y_max: float,
    table_dy: float,
    quotient_limit: float,
    initial_lateral: float,
    drive_substeps: int,
    integrator: str,
    rtol: float,
    atol: float,
    contact_model: str = "hertz",
) -> dict[str, Any]: ...

# Wear (crates/railwear-py/src/wear.rs)
WHEEL_HARDNESS: float
STEEL_DENSITY: float
SHAPE_NODES: int

def wear_patch(
    a: float,
    b: float,
    normal_force: float,
    xi: float,
    eta: float,
    phi: float,
    speed: float,
    mu: float,
    shear_modulus: float,
    poisson: float,
    nx: int,
    ny: int,
    traction_bound: str,
    hardness: float,
    slip_model: str,
    law: str,
    k: list[float] | tuple[float, float, float, float],
    pressure_ratio: float,
    v1: float,
    v2: float,
) -> tuple[_F, _F, float, float, float, float, float, float]: ...
def wear_accumulate(
    normal_force: _F,
    a: _F,
    b: _F,
    xi: _F,
    eta: _F,
    phi: _F,
    speed: _F,
    position: _F,
    radius: _F,
    duration: _F,
    lateral_sign: _F,
    mu: float,
    shear_modulus: float,
    poisson: float,
    nx: int,
    ny: int,
    traction_bound: str,
    hardness: float,
    slip_model: str,
    law: str,
    k: list[float] | tuple[float, float, float, float],
    pressure_ratio: float,
    v1: float,
    v2: float,
    s0: float,
    ds: float,
    n: int,
    shapes: _F | None = None,
    shape_index: npt.NDArray[np.int64] | None = None,
) -> tuple[_F, _WearTotals]: ...
def wear_coefficient(
    pressure: _F,
    slip_velocity: _F,
    hardness: float,
    k: list[float] | tuple[float, float, float, float],
    pressure_ratio: float,
    v1: float,
    v2: float,
) -> _F: ...
def usfd_wear_rate(t_gamma_per_area: _F) -> _F: ...
def wear_map_preset(name: str) -> tuple[list[float], float, float, float]: ...
