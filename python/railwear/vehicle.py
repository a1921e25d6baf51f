"""Vehicle dynamics: the multibody cars on a track, and their wheel-rail contact histories.

The cars (their car files, presets and parameters) are :class:`railwear.car_model.Car`;
:func:`simulate` runs one along a track case.

The models are built and integrated in Rust (crate ``railwear-vehicle``): bodies in
track-following frames, suspension force elements (linear springs and bushings, dampers
with series stiffness and blow-off, bump stops, anti-roll bars, traction rods), elastic
wheel-rail normal contact on a contact table built from the profiles, Hertz ellipses and
the fast creep law, fixed-step RK4. Python prepares the track (design geometry from
:mod:`railwear.track`, irregularities from :mod:`railwear.irregularities`) and passes it
in bulk.

Conventions: x forward, y left, z up; per wheel arrays have the wheel axis ordered front
wheelset first, left then right (wheel ``2 w`` is the left wheel of wheelset ``w``); each
wheel has two contact slots (0 primary, 1 second contact: its normal force is 0 when
there is none).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import numpy.typing as npt
from scipy.interpolate import CubicSpline

from railwear import _core, geometry, profiles
from railwear._args import scalar
from railwear.car_model import Car
from railwear.errors import InvalidArgumentError, SimulationError
from railwear.irregularities import Irregularities
from railwear.materials import DRY_FRICTION
from railwear.profiles import Profile
from railwear.track import TrackCase

if TYPE_CHECKING:
    from railwear.measured import MeasuredCase

__all__ = [
    "DEFAULT_OUTPUT_RATE",
    "FRICTION",
    "PatchShapes",
    "VehicleResult",
    "simulate",
]

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
#: The contact models of the contact table (see :func:`simulate`).
ContactModel = Literal["hertz", "kik-piotrowski"]
CONTACT_MODELS: tuple[ContactModel, ...] = ("hertz", "kik-piotrowski")

#: Step of the motor car's drives inside each car step, s: 20 steps per gear-mesh period
#: at 300 km/h (mesh frequency about 2.5 kHz; the pinion's mode on the mesh stiffness
#: about 1.7 kHz); a time-varying mesh stiffness needs 10 to 20.
DRIVE_STEP = 2e-5
#: Output sampling rate of the contact histories, Hz (one sample per 0.17 m at 300 km/h:
#: the wear model resolves the 1 m shortest irregularity wavelength).
DEFAULT_OUTPUT_RATE = 500.0
#: Wheel-rail friction coefficient of the runs: the dry value of
#: :data:`railwear.materials.DRY_FRICTION` (the paper gives none).
FRICTION = DRY_FRICTION
#: Lateral range of the contact table, m, and its step (the flange of S1002 on 60E1 is
#: reached near 10 mm; beyond 14 mm the wheelset counts as derailed).
TABLE_Y_MAX = 0.014
TABLE_DY = 5e-5
#: Track sampling step for curvature and cant, m.
TRACK_DS = 0.5
#: Distance over which irregularities fade in from the start of a run, m (assumption:
#: long against the 1 m shortest wavelength, short against a track case).
IRREGULARITY_FADE = 30.0
#: Step of the irregularities passed to the time loop, m.
IRREGULARITY_DS = 0.05
#: EN 14363 derailment quotient limit (Y/Q 0.8 as a 2 m sliding mean).
QUOTIENT_LIMIT = 0.8


@dataclass(frozen=True)
class PatchShapes:
    """The non-Hertzian patches of a run's contact table, as the wear reads them.

    The table holds, for each of its rows (lateral displacements of the wheelset from
    its rail), each side and each contact slot, the patch solved under the car's static
    wheel load; :func:`railwear.wear.accumulate` scales a sample's patch to its normal
    force as a Hertz patch scales (lengths and pressure as N^(1/3)).

    Attributes
    ----------
    y0, dy, rows
        The table's first lateral displacement (m), its step (m) and its number of rows.
    table
        Shape ``(rows * 4, 4 + 2 * SHAPE_NODES)``, ordered ``[row][side][slot]``: the
        patch's load (N; 0 where the row has no such contact), its lateral extent ``lo``,
        ``hi`` from its pressure centre along the wheel profile (m, positive to the field
        side), its area (m**2), then its strips' half-lengths (m) and peak pressures (Pa)
        at ``SHAPE_NODES`` equally spaced nodes from ``lo`` to ``hi``.

    """

    y0: float
    dy: float
    rows: int
    table: FloatArray

    def index(self, table_y: FloatArray, normal_force: FloatArray) -> IntArray:
        """Return the row of ``table`` of each contact sample, -1 where out of contact.

        Parameters
        ----------
        table_y, normal_force
            :attr:`VehicleResult.table_y` and :attr:`VehicleResult.normal_force`, shape
            ``(n, wheels, 2)`` (wheel ``2 w`` left, ``2 w + 1`` right).

        Returns
        -------
        numpy.ndarray
            int64, the shape of ``normal_force``: the nearest table row's patch of the
            sample's side and slot.

        """
        _, wheels, slots = normal_force.shape
        row = np.clip(np.rint((table_y - self.y0) / self.dy), 0, self.rows - 1).astype(np.int64)
        side = (np.arange(wheels) % 2).reshape(1, wheels, 1)
        slot = np.arange(slots).reshape(1, 1, slots)
        return np.where(normal_force > 0, (row * 2 + side) * 2 + slot, -1)


@dataclass(frozen=True)
class VehicleResult:
    """Histories of a run, one entry per output sample.

    Attributes
    ----------
    time
        s.
    position
        Arc length of the car centre, m.
    speed
        Running speed, m/s.
    time_step
        The time step the run took, s (half the car's default where the default
        diverged; :func:`simulate`).
    normal_force, a, b, xi, eta, phi, fx, fy, mz, wheel_y, radius, angle
        Per sample, wheel and contact slot (shape (n, wheels, 2)): normal force (N),
        contact semi-axes along and across the rolling direction (m), creepages
        (longitudinal, lateral, spin 1/m), creep forces on the wheel in the contact frame
        (N) and spin moment (N m), contact position on the wheel profile (m, from the
        taping line, positive to the field side), rolling radius (m), contact angle (rad).
    track_fx, track_fy, track_fz
        The whole contact force on the wheel (creep forces and normal force) in track
        axes, N: the lateral and vertical forces Y and Q of the derailment quotient.
    table_y
        Lateral displacement of the wheelset from the wheel's rail at which the contact
        table was read, m (0 out of contact).
    patch_shapes
        The contact table's non-Hertzian patches (:class:`PatchShapes`); None for
        ``contact_model="hertz"``.
    coordinates
        Generalised positions of all bodies (shape (n, dof)).
    bodies, body_kinds
        Body names and kinds (:attr:`~railwear.car_model.Car.body_kinds`), in the order of
        the coordinates (6 per rigid body and wheelset: x, y, z, roll, pitch, yaw; 1 per
        axle box and spin body: rotor, pinion, gearbox housing).
    mesh_force, dte, stress_nominal, stress_hertz, contact_state, motor_torque, coupling_torque
        Per sample and drive (shape (n, drives); 0 drives on the unpowered car): gear mesh
        force (N), dynamic transmission error (m, Eq. 3), ISO 6336-2 nominal and Hertzian
        contact stress (Pa), contact state (1 drive flank, 0 separated, -1 back flank),
        motor and coupling torque (N m).
    gear_statistics
        Per drive (arrays of length drives), over every drive step of the run rather than
        the output samples (which alias at the mesh frequency): ``mesh_force_mean``,
        ``mesh_force_std``, ``mesh_force_max`` (N), ``dte_mean``, ``dte_std`` (m),
        ``stress_hertz_mean``, ``stress_hertz_std``, ``stress_hertz_max``,
        ``stress_nominal_mean``, ``stress_nominal_std`` (Pa).

    """

    time: FloatArray
    position: FloatArray
    speed: float
    time_step: float
    normal_force: FloatArray
    a: FloatArray
    b: FloatArray
    xi: FloatArray
    eta: FloatArray
    phi: FloatArray
    fx: FloatArray
    fy: FloatArray
    mz: FloatArray
    wheel_y: FloatArray
    radius: FloatArray
    angle: FloatArray
    track_fx: FloatArray
    track_fy: FloatArray
    track_fz: FloatArray
    table_y: FloatArray
    patch_shapes: PatchShapes | None
    coordinates: FloatArray
    bodies: tuple[str, ...]
    body_kinds: tuple[str, ...]
    mesh_force: FloatArray
    dte: FloatArray
    stress_nominal: FloatArray
    stress_hertz: FloatArray
    contact_state: FloatArray
    motor_torque: FloatArray
    coupling_torque: FloatArray
    gear_statistics: dict[str, FloatArray]

    def wheelset_lateral(self) -> FloatArray:
        """Lateral displacement of each wheelset, m (shape (n, wheelsets))."""
        start, idx = 0, []
        for kind in self.body_kinds:
            if kind == "wheelset":
                idx.append(start + 1)
            start += 1 if kind in ("axle_box", "spin") else 6
        return self.coordinates[:, idx]


def _profiles(wheel: Profile | None, rail: Profile | None) -> tuple[Profile, Profile]:
    w = profiles.load("S1002") if wheel is None else wheel
    r = profiles.load("60E1") if rail is None else rail
    for p, kind in ((w, "wheel"), (r, "rail")):
        if getattr(p, "kind", None) != kind:
            raise InvalidArgumentError(f"`{kind}_profile` must be a {kind} profile", argument=kind)
    w, r = (p.mirrored() if p.y_towards == "gauge" else p for p in (w, r))
    return w, r


def _c(a: npt.ArrayLike) -> FloatArray:
    return np.ascontiguousarray(a, dtype=np.float64)


def simulate(
    car: Car,
    track_case: TrackCase | MeasuredCase | None = None,
    wheel_profile: Profile | None = None,
    rail_profile: Profile | None = None,
    *,
    speed: float = 300 / 3.6,
    length: float | None = None,
    irregularities: Irregularities | None = None,
    dt: float | None = None,
    output_rate: float = DEFAULT_OUTPUT_RATE,
    start: float = 0.0,
    friction: float = FRICTION,
    flange_back: float = geometry.FLANGE_BACK_CRH380A,
    rail_inclination: float = geometry.INCLINATION_1_40,
    initial_lateral: float = 0.0,
    drive_step: float | None = DRIVE_STEP,
    integrator: str = "rk4",
    rtol: float = 1e-6,
    atol: float = 1e-8,
    contact_model: ContactModel = "hertz",
) -> VehicleResult:
    """Run ``car`` along a track case at a constant speed (Rust, GIL released).

    Parameters
    ----------
    car
        The car (:meth:`~railwear.car_model.Car.preset`, :meth:`~railwear.car_model.Car.from_file`).
    track_case
        Design geometry (or a measured case,
        :class:`~railwear.measured.MeasuredCase`); a tangent when None.
    wheel_profile, rail_profile
        Profiles; S1002 and 60E1 (inclined 1:40) by default.
    speed
        Running speed, m/s.
    length
        Distance the car runs, m; the whole case (from ``start``) when None.
    irregularities
        Rail irregularities; a perfect track when None.
    dt
        RK4 step, s. None: the car's :attr:`~railwear.car_model.Car.time_step`, shortened
        where needed to a whole number of steps per output sample.
    output_rate
        Samples per second of the recorded histories (rounded to a whole number of steps
        of a ``dt`` given).
    start
        Arc length of the car centre at t = 0, m.
    friction
        Wheel-rail friction coefficient.
    flange_back
        Flange-back spacing of the wheelsets, m: the mounting of the wheel profiles
        (:data:`railwear.geometry.FLANGE_BACK_CRH380A`, the car's, by default).
    rail_inclination
        Rail inclination, rad (1:40 by default).
    initial_lateral
        Lateral displacement of every wheelset at t = 0, m (for stability runs).
    drive_step
        Motor car: the step of the multi-rate drive integration, s (rotors and pinions
        resolve the gear mesh at this step inside each step ``dt`` of the car); None
        integrates everything at ``dt`` (then ``dt`` must resolve the mesh itself).
    integrator
        ``"rk4"`` (fixed step ``dt``, multi-rate drives) or ``"dopri5"`` (adaptive
        Dormand-Prince 5(4) for everything, ``dt`` its first step, outputs from its dense
        output; gear statistics then from the output samples).
    rtol, atol
        Tolerances of ``"dopri5"``.
    contact_model
        ``"hertz"`` (the default here, the cheaper table for single runs): a Hertz
        ellipse at each rigid contact point. ``"kik-piotrowski"`` (the cycle's default,
        :attr:`railwear.config.Cycle.contact_model`): the non-Hertzian patches of the
        profiles' overlap (:mod:`railwear.nonhertzian`) under the car's static wheel load,
        tabulated with the contact table, each as its equivalent contact (pressure centre,
        tangent plane, ellipse of its area and width, force-approach law through its
        solution); their shapes come back as :attr:`VehicleResult.patch_shapes` for the
        wear.

    Raises
    ------
    InvalidArgumentError
        Bad arguments, naming the argument.
    SimulationError
        The run failed: unstable integration, derailment, wheel lift-off or a derailment
        quotient beyond its limit; with the time and the position in the message.

    """
    v = scalar("speed", speed)
    rate = scalar("output_rate", output_rate)
    if not (math.isfinite(rate) and rate > 0):
        raise InvalidArgumentError("`output_rate` must be > 0", argument="output_rate")
    if dt is None:
        # The longest step within the car's that divides the sampling interval.
        step = 1.0 / (rate * math.ceil(1.0 / (rate * car.time_step) - 1e-9))
    else:
        step = scalar("dt", dt)
    if not (math.isfinite(v) and v > 0):
        raise InvalidArgumentError("`speed` must be > 0", argument="speed", value=v)
    if not (math.isfinite(step) and step > 0):
        raise InvalidArgumentError("`dt` must be > 0", argument="dt", value=step)
    s0 = scalar("start", start)
    if track_case is None:
        if length is None:
            raise InvalidArgumentError("give `length` for a tangent", argument="length")
        end = s0 + scalar("length", length)
        s_grid = np.array([min(s0, 0.0) - 50.0, end + 50.0])
        kappa = np.zeros(2)
        cant = np.zeros(2)
    else:
        span = track_case.length - s0 if length is None else scalar("length", length)
        end = s0 + span
        # The car spans +-11 m around its centre: sample the geometry beyond both ends.
        s_grid = np.arange(min(s0, 0.0) - 20.0, end + 20.0 + TRACK_DS, TRACK_DS)
        sample = track_case.sample(s_grid)
        kappa, cant = sample.kappa, sample.phi
    run_length = end - s0
    if not (math.isfinite(run_length) and run_length > 0):
        raise InvalidArgumentError("the run must have a positive length", argument="length")
    if irregularities is None:
        irr_s0, irr_ds = float(s_grid[0]), float(s_grid[-1] - s_grid[0])
        irr = [np.zeros(2)] * 4
    else:
        # Sampled over the run on the irregularities' own step, faded in over
        # IRREGULARITY_FADE metres from the car's lead ahead of its starting centre
        # (just past its leading wheelset: the run starts on a perfect track, where the
        # initial state is in equilibrium).
        # Resampled by cubic splines through the series' own points onto a fine grid: the
        # Rust side interpolates linearly, and on the coarse grid the slope kinks at every
        # node would hit the wheels as impulses at V / dx (333 Hz at 0.25 m).
        ds_own = float(irregularities.s[1] - irregularities.s[0])
        own = np.arange(s_grid[0] - 2.0, s_grid[-1] + 2.0 + ds_own, ds_own)
        coarse = irregularities.at(own)
        s_irr = np.arange(s_grid[0], s_grid[-1] + IRREGULARITY_DS, IRREGULARITY_DS)
        irr_s0, irr_ds = float(s_irr[0]), IRREGULARITY_DS
        u = np.clip((s_irr - (s0 + car.lead)) / IRREGULARITY_FADE, 0.0, 1.0)
        fade = u * u * (3.0 - 2.0 * u)
        irr = [
            CubicSpline(own, getattr(coarse, name))(s_irr) * fade
            for name in ("left_lateral", "left_vertical", "right_lateral", "right_vertical")
        ]
    w, r = _profiles(wheel_profile, rail_profile)
    mounting = {
        "nominal_radius": car.wheel_radius,
        "flange_back": scalar("flange_back", flange_back),
        "taping_line_offset": geometry.TAPING_LINE_OFFSET,
        "gauge": geometry.GAUGE,
        "gauge_depth": geometry.GAUGE_DEPTH,
        "inclination": scalar("rail_inclination", rail_inclination),
    }
    h = None if drive_step is None else scalar("drive_step", drive_step)
    if h is not None and not (math.isfinite(h) and 0 < h <= step):
        raise InvalidArgumentError(
            "`drive_step` must be > 0 and <= dt", argument="drive_step", value=h
        )

    def run(step: float) -> dict[str, Any]:
        output_every = max(1, round(1.0 / (rate * step)))
        substeps = 1 if h is None else max(1, round(step / h))
        return _core.car_simulate(
            car.text,
            car.source,
            dict(car.overrides),
            _c(w.y),
            _c(w.z),
            _c(r.y),
            _c(r.z),
            mounting,
            float(s_grid[0]),
            float(s_grid[1] - s_grid[0]) if s_grid.size == 2 else TRACK_DS,
            _c(kappa),
            _c(cant),
            irr_s0,
            irr_ds,
            [_c(a) for a in irr],
            v,
            s0,
            run_length / v,
            step,
            int(output_every),
            scalar("friction", friction),
            TABLE_Y_MAX,
            TABLE_DY,
            QUOTIENT_LIMIT,
            scalar("initial_lateral", initial_lateral),
            int(substeps),
            str(integrator),
            scalar("rtol", rtol),
            scalar("atol", atol),
            str(contact_model),
        )

    try:
        d = run(step)
    except SimulationError as exc:
        # Only RK4's fixed default step: dopri5 chooses its own steps.
        if dt is not None or integrator != "rk4":
            raise
        # The default step is near the stability limit of the stiffest mode for some
        # parameters or worn profiles: once more at half the step, said aloud.
        warnings.warn(
            f"{car.label} car at the default step {step:.3g} s: {exc}; running again at "
            f"{step / 2:.3g} s",
            RuntimeWarning,
            stacklevel=2,
        )
        step /= 2
        d = run(step)
    contacts = d["contacts"]
    per = {
        name: np.ascontiguousarray(contacts[..., k]) for k, name in enumerate(_core.CONTACT_FIELDS)
    }
    gear = d["gear"]
    per.update(
        {name: np.ascontiguousarray(gear[..., k]) for k, name in enumerate(_core.GEAR_FIELDS)}
    )
    y0, dy, rows = d["table_rows"]
    shapes = d["shapes"]
    return VehicleResult(
        time=d["time"],
        position=d["position"],
        patch_shapes=PatchShapes(float(y0), float(dy), int(rows), shapes) if shapes.size else None,
        speed=v,
        time_step=step,
        coordinates=d["coordinates"],
        bodies=car.bodies,
        body_kinds=car.body_kinds,
        gear_statistics=dict(d["gear_statistics"]),
        **per,
    )
