"""The motor car's traction transmission: helical gear pair, mesh force element, drive train.

The pair's geometry, ISO 6336-1 (method B) mesh stiffness and its variation over the mesh
cycle (slices across the face, each with the single-pair stiffness varying along the path
of contact), the mesh force element (backlash dead zone, viscous damping, Coulomb tooth
friction, the moments on pinion, gear and gearbox housing), the contact stresses (ISO
6336-2 nominal and Hertzian) and the standalone drive train (traction motor with its
torque-speed envelope and PI speed control, flexible coupling, pinion, mesh, gear wheel on
the wheelset, creep forces against the rail) are computed in Rust (crates
``railwear-gear`` and ``railwear-vehicle``).

Conventions: the mesh phase is in mesh periods (one base pitch of travel along the line of
action); the dynamic transmission error ``delta`` is measured along the line of action,
positive when the pinion drives. Pinion angles are in the pinion's forward (driving) sense,
gear and housing angles in the gear's (the wheelset's forward rolling).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

import numpy as np
import numpy.typing as npt

from railwear import _core
from railwear._args import arrays, scalar, shaped
from railwear.errors import InvalidArgumentError

__all__ = [
    "BACKLASH_HALF_GAP",
    "DAMPING_RATIO",
    "TOOTH_FRICTION",
    "Drivetrain",
    "DrivetrainResult",
    "GearPair",
    "MeshForces",
    "equivalent_mass",
    "mesh_force",
    "simulate_drivetrain",
    "transmission_error",
]

FloatArray = npt.NDArray[np.float64]

#: Half the backlash along the line of action, m. Assumption: 0.1 mm, within the
#: 0.1-0.3 mm total backlash usual for module 5-8 traction gears (no maker's figure found).
BACKLASH_HALF_GAP = 1e-4
#: Mesh damping ratio. Assumption: 0.05, mid-range of the 0.02-0.1 of the gear-dynamics
#: literature.
DAMPING_RATIO = 0.05
#: Tooth friction coefficient. Assumption: 0.05 for oil-lubricated case-hardened gears
#: (literature range 0.03-0.08).
TOOTH_FRICTION = 0.05


@dataclass(frozen=True)
class GearPair:
    """An external helical gear pair (ISO 21771 notation; SI units, angles in radians).

    Attributes
    ----------
    z1, z2
        Teeth of the pinion (motor side) and of the gear wheel (axle).
    mn
        Normal module, m.
    alpha_n
        Normal pressure angle of the basic rack, rad.
    beta
        Helix angle, rad.
    b
        Face width, m.
    x1, x2
        Profile shift coefficients.
    hfp
        Dedendum of the basic rack, m.
    youngs_modulus, poisson
        Elastic constants of both gears.

    """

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

    @classmethod
    def traction_300kmh(cls) -> GearPair:
        """Return the built-in 300 km/h traction gear.

        Ratio 81/29 from Toyo Denki's 300 km/h Shinkansen drive (the maker's product page);
        module 6 mm, helix 20 deg and face width 70 mm are assumptions that fit an 860 mm
        wheel; ISO 53 basic rack; ISO 6336 reference steel. The sources are stated in the
        Rust preset, ``GearPair::traction_300kmh``.
        """
        return cls(**_core.gear_preset_traction_300kmh())

    def _spec(self) -> dict[str, float | int]:
        spec = asdict(self)
        for key in ("z1", "z2"):
            v = spec[key]
            if isinstance(v, bool) or not isinstance(v, int | np.integer):
                raise InvalidArgumentError(f"`{key}` must be an integer, not {v!r}", argument=key)
            spec[key] = int(v)
        for key, v in spec.items():
            if key not in ("z1", "z2"):
                spec[key] = scalar(key, v)
        return spec

    def properties(self) -> dict[str, float]:
        """Return the derived geometry and stiffness.

        Keys: ``ratio``, ``centre_distance`` (m), reference diameters and base radii of
        pinion and gear (m), ``base_pitch`` (m), the contact ratios ``eps_alpha`` and
        ``eps_beta``, ``single_stiffness`` (ISO c', N/(mm um)) and the mean
        ``mesh_stiffness`` (N/m).
        """
        return dict(_core.gear_properties(self._spec()))

    def mesh_stiffness(self, phase: npt.ArrayLike) -> FloatArray | float:
        """Return the mesh stiffness, N/m, at the mesh phase(s) (mesh periods).

        Periodic, its mean the ISO 6336-1 value ``c_gamma_alpha b``: the sum over the
        contact lines of the slice stiffness, which peaks (ISO's c') mid-path and falls
        parabolically to ``0.25 + 0.75 / eps_alpha`` of the peak at tip and root.
        """
        shape, (ph,) = arrays(phase=phase)
        return shaped(shape, _core.gear_mesh_stiffness(self._spec(), ph))

    def contact_stress(self, normal_force: npt.ArrayLike) -> FloatArray | float:
        """Return the ISO 6336-2 nominal contact stress sigma_H0, Pa, for normal forces (N)."""
        shape, (f,) = arrays(normal_force=normal_force)
        return shaped(shape, _core.gear_contact_stress(self._spec(), f))


@dataclass(frozen=True)
class MeshForces:
    """Mesh force element output per sample.

    Attributes
    ----------
    normal_force
        Normal tooth force along the line of action, N (positive on the drive flank).
    friction_force
        Tooth friction force on the pinion, perpendicular to the line of action, N.
    stiffness
        Mesh stiffness at the sample's phase, N/m.
    stiffness_slope
        Its derivative with respect to the phase, N/m per mesh period.
    torque_pinion, torque_gear, torque_housing
        The element's torques on pinion (its forward sense), gear and gearbox housing
        (the gear's forward sense), N m: normal force, friction and the
        stiffness-variation term, so that undamped and frictionless they derive from
        the mesh energy.
    energy
        Elastic energy of the mesh, J.
    stress_nominal
        ISO 6336-2 nominal contact stress sigma_H0 from the normal force, Pa.
    stress_hertz
        Hertzian line-contact stress at the pitch point from the instantaneous load
        sharing, Pa.
    contact_state
        1 drive flank, 0 separated (inside the backlash), -1 back (coast) flank.

    """

    normal_force: FloatArray | float
    friction_force: FloatArray | float
    stiffness: FloatArray | float
    stiffness_slope: FloatArray | float
    torque_pinion: FloatArray | float
    torque_gear: FloatArray | float
    torque_housing: FloatArray | float
    energy: FloatArray | float
    stress_nominal: FloatArray | float
    stress_hertz: FloatArray | float
    contact_state: FloatArray | float


def mesh_force(
    gear: GearPair,
    delta: npt.ArrayLike,
    delta_dot: npt.ArrayLike,
    phase: npt.ArrayLike,
    *,
    equivalent_mass: float,
    backlash_half_gap: float = BACKLASH_HALF_GAP,
    damping_ratio: float = DAMPING_RATIO,
    tooth_friction: float = TOOTH_FRICTION,
) -> MeshForces:
    """Evaluate the gear mesh force element (arrays broadcast together).

    ``normal_force = k(phase) (delta -+ gap) + c delta_dot`` outside the backlash dead zone
    ``|delta| <= gap`` (zero inside), ``c = 2 damping_ratio sqrt(k_mean m_e)``; Coulomb
    tooth friction changes sign at the pitch point. Returns every output of the element
    (see :class:`MeshForces`).

    Parameters
    ----------
    gear
        The gear pair.
    delta, delta_dot
        Dynamic transmission error along the line of action (m) and its rate (m/s).
    phase
        Mesh phase, mesh periods.
    equivalent_mass
        Equivalent mass of the pair on the line of action, kg:
        ``1 / (rb1**2 / I1 + rb2**2 / I2)``.
    backlash_half_gap, damping_ratio, tooth_friction
        Backlash half-gap (m), damping ratio and friction coefficient.

    """
    shape, (d, dd, ph) = arrays(delta=delta, delta_dot=delta_dot, phase=phase)
    out = _core.gear_mesh_force(
        gear._spec(),
        d,
        dd,
        ph,
        scalar("backlash_half_gap", backlash_half_gap),
        scalar("damping_ratio", damping_ratio),
        scalar("equivalent_mass", equivalent_mass),
        scalar("tooth_friction", tooth_friction),
    )
    return MeshForces(**{name: shaped(shape, v) for name, v in out.items()})


def transmission_error(
    gear: GearPair,
    theta_pinion: npt.ArrayLike,
    theta_gear: npt.ArrayLike,
    theta_housing: npt.ArrayLike = 0.0,
) -> FloatArray | float:
    """Dynamic transmission error, m, from the rotations (rad), the paper's Eq. 3.

    ``DTE = rb1 (theta_p + theta_h) - rb2 (theta_g - theta_h)``: the mesh seen from the
    gearbox housing, which turns by ``theta_h`` about the axle; the housing term
    ``(rb1 + rb2) theta_h`` is the paper's ``l1 theta_gb``.

    Parameters
    ----------
    gear
        The gear pair (its base radii).
    theta_pinion
        Pinion rotation in its forward (driving) sense, rad.
    theta_gear, theta_housing
        Gear and housing rotations in the gear's forward sense, rad.

    """
    shape, (tp, tg, th) = arrays(
        theta_pinion=theta_pinion, theta_gear=theta_gear, theta_housing=theta_housing
    )
    return shaped(shape, _core.gear_transmission_error(gear._spec(), tp, tg, th))


def equivalent_mass(gear: GearPair, inertia_pinion: float, inertia_gear: float) -> float:
    """Equivalent mass on the line of action, kg: ``1 / (rb1**2 / I1 + rb2**2 / I2)``.

    Parameters
    ----------
    gear
        The gear pair (its base radii rb1, rb2).
    inertia_pinion, inertia_gear
        Polar moments of inertia of pinion and gear wheel, kg m**2.

    """
    return _core.gear_equivalent_mass(
        gear._spec(), scalar("inertia_pinion", inertia_pinion), scalar("inertia_gear", inertia_gear)
    )


@dataclass(frozen=True)
class Drivetrain:
    """Parameters of the standalone drive train of one motored axle (SI units).

    Motor rotor - flexible coupling - pinion - gear mesh - gear wheel on the wheelset -
    creep forces of two equal wheels against the rail; the gearbox housing turns about
    the axle on a torsional link to the frame; the axle carries its share of the car's
    mass and running resistance ``r0 + r1 v + r2 v**2``. Exactly one of ``set_speed``
    (PI control of the train speed, m/s) and ``torque`` (constant command, N m) is set.
    :meth:`preset` gives the CRH380A-type values; their sources are stated in the Rust
    presets (``DrivetrainParams::crh380a``, ``TractionMotor::crh380a``,
    ``Coupling::crh380a``, ``GearPair::traction_300kmh``).
    """

    gear: GearPair
    backlash_half_gap: float
    mesh_damping_ratio: float
    tooth_friction: float
    motor_max_torque: float
    motor_rated_power: float
    motor_max_speed: float
    rotor_inertia: float
    controller_kp: float
    controller_ki: float
    controller_t_track: float
    coupling_stiffness: float
    coupling_damping: float
    pinion_inertia: float
    wheelset_inertia: float
    housing_inertia: float
    housing_stiffness: float
    housing_damping: float
    wheel_radius: float
    wheel_load: float
    rail_friction: float
    contact_curvature_a: float
    contact_curvature_b: float
    axle_mass: float
    resistance: tuple[float, float, float]
    set_speed: float | None = None
    torque: float | None = None
    rail_contact: bool = True

    @classmethod
    def preset(cls) -> Drivetrain:
        """Return one motored axle of a CRH380A-type motor car at 300 km/h."""
        d = dict(_core.drivetrain_preset_crh380a())
        d["gear"] = GearPair(**d["gear"])
        d["resistance"] = tuple(d["resistance"])
        return cls(**d)

    def _params(self) -> dict[str, object]:
        d: dict[str, object] = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "gear":
                if not isinstance(v, GearPair):
                    raise InvalidArgumentError("`gear` must be a GearPair", argument="gear")
                d["gear"] = v._spec()
            elif f.name == "resistance":
                if len(v) != 3:
                    raise InvalidArgumentError(
                        "`resistance` must have three coefficients (r0, r1, r2)",
                        argument="resistance",
                    )
                d["resistance"] = [scalar(f"resistance[{i}]", c) for i, c in enumerate(v)]
            elif f.name == "rail_contact":
                d["rail_contact"] = bool(v)
            elif v is not None:
                d[f.name] = scalar(f.name, v)
        if ("set_speed" in d) == ("torque" in d):
            raise InvalidArgumentError(
                "give exactly one of `set_speed` and `torque`", argument="set_speed"
            )
        return d


@dataclass(frozen=True)
class DrivetrainResult:
    """Time series of a drive-train run (one entry per output sample).

    Attributes
    ----------
    time
        s.
    speed
        Train speed, m/s.
    omega_motor, omega_pinion, omega_wheel
        Rotor, pinion and wheelset speeds, rad/s.
    housing_angle
        Gearbox housing rotation about the axle, rad.
    motor_torque, coupling_torque
        N m.
    mesh_force, friction_force
        Mesh force along the line of action and tooth friction force, N.
    mesh_stiffness
        N/m.
    dte
        Dynamic transmission error (Eq. 3, housing included), m.
    contact_state
        1 drive flank, 0 separated, -1 back flank.
    stress_nominal, stress_hertz
        ISO 6336-2 nominal and Hertzian pitch-point contact stress, Pa.
    creepage, creep_force
        Longitudinal creepage and creep force (forward positive, N) of each wheel.
    energy
        Mechanical energy of the drive train and the axle's mass, J.
    contact_a, contact_b
        Semi-axes of the wheel-rail contact ellipse, m.

    """

    time: FloatArray
    speed: FloatArray
    omega_motor: FloatArray
    omega_pinion: FloatArray
    omega_wheel: FloatArray
    housing_angle: FloatArray
    motor_torque: FloatArray
    coupling_torque: FloatArray
    mesh_force: FloatArray
    friction_force: FloatArray
    mesh_stiffness: FloatArray
    dte: FloatArray
    contact_state: FloatArray
    stress_nominal: FloatArray
    stress_hertz: FloatArray
    creepage: FloatArray
    creep_force: FloatArray
    energy: FloatArray
    contact_a: float
    contact_b: float


#: Default time step of :func:`simulate_drivetrain`, s: about 40 steps per mesh period at
#: 300 km/h (mesh frequency about 2.5 kHz; a time-varying mesh stiffness needs 10 to 20).
DRIVETRAIN_DT = 1e-5


def simulate_drivetrain(
    drivetrain: Drivetrain | None = None,
    *,
    speed: float = 300 / 3.6,
    duration: float = 1.0,
    dt: float = DRIVETRAIN_DT,
    output_every: int = 1,
) -> DrivetrainResult:
    """Integrate the drive train (RK4 in Rust, GIL released) from its steady state.

    Parameters
    ----------
    drivetrain
        Parameters; the CRH380A-type :meth:`Drivetrain.preset` by default.
    speed
        Initial train speed, m/s: every rotation synchronous with it, the motor torque
        balancing the resistance, coupling and mesh statically deflected.
    duration, dt
        Simulated time and fixed step, s.
    output_every
        Record every this many steps.

    Raises
    ------
    InvalidArgumentError
        For invalid parameters, naming the parameter.
    SimulationError
        If the integration fails (a non-finite state, a non-positive train speed), with
        the time.

    """
    d = Drivetrain.preset() if drivetrain is None else drivetrain
    if isinstance(output_every, bool) or not isinstance(output_every, int | np.integer):
        raise InvalidArgumentError(
            f"`output_every` must be an integer, not {output_every!r}", argument="output_every"
        )
    if output_every < 1:
        raise InvalidArgumentError("`output_every` must be >= 1", argument="output_every")
    out = _core.drivetrain_simulate(
        d._params(),
        scalar("speed", speed),
        scalar("duration", duration),
        scalar("dt", dt),
        int(output_every),
    )
    return DrivetrainResult(**out)
