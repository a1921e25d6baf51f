"""The re-profiling cycle: wear the wheels of both cars over the line, step by step.

Each mileage step (1500 km by default) runs every car on every track case of the line
(:class:`railwear.line.Line`; by default the paper's Table 1: six cases, each a tangent,
a transition and a curve, weighted by its share of the line) with the current wheel
profile and the line's irregularities (generated, or a measured record), computes the wear
of every recorded contact (Archard with Jendel's map, Rust), averages it over the car's
wheels (left and right curves are equally frequent, so both wheels of an axle wear
alike), scales it from the simulated distance to the step's mileage with the line's
shares, removes it from the profile along its normal, smooths the result and checks the
flange. The steps repeat until the re-profiling mileage (210,000 km) or an invalid
profile.

The (car, case) runs of a step are independent and go through a standard
:class:`concurrent.futures.Executor`: a thread pool on the local cores by default (the
Rust core releases the GIL for the whole simulation and the wear batch, so threads run
in parallel and a script needs no ``__main__`` guard); any executor with the same
interface, e.g. a process pool or a distributed one, can be passed in. Every step is
appended to the checkpoint; a run started again with the same configuration and output
folder resumes from its last step and ends with the same result.
"""

from __future__ import annotations

import json
import math
import os
import zipfile
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import BrokenExecutor, Executor, ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import numpy.typing as npt

from railwear import (
    calibrate,
    geometry,
    irregularities,
    irregularity_records,
    profiles,
    vehicle,
    wear,
)
from railwear.errors import InvalidArgumentError, ProfileError, RailwearError, WorkerError
from railwear.line import Case, Line, case_data, case_from_data
from railwear.profiles import Profile
from railwear.progress import ProgressBar

__all__ = [
    "CycleConfig",
    "CycleResult",
    "StepResult",
    "run_bounds",
    "run_cycle",
    "simulate_case",
]

FloatArray = npt.NDArray[np.float64]

#: EN 15313 limits of the flange for running above 200 km/h (m): Sd between 22 and 33 mm
#: (new S1002: 32.5), Sh at most 36 mm, qR at least 6.5 mm.
FLANGE_LIMITS = {"sd_min": 0.022, "sh_max": 0.036, "qr_min": 0.0065}
#: Most profile updates a cycle takes (a guard when ``max_step_depth`` shortens steps).
MAX_STEPS = 10_000
#: Shortest step ``max_step_depth`` may take, m (a guard against a pathological rate).
MIN_STEP = 10e3
#: The checkpoint's folder inside the output folder: the configuration, then one file per
#: mileage step, each written once (a step is appended, the history never rewritten).
CHECKPOINT = "checkpoint"


@dataclass(frozen=True)
class CycleConfig:
    """Configuration of a re-profiling cycle (SI units; distances in m).

    Attributes
    ----------
    cars
        Cars to wear: preset names (``"motor"``, ``"unpowered"``) or car file paths
        (``.toml``, :meth:`railwear.vehicle.Car.from_file`); each is the car's key in the
        results.
    total_distance
        Re-profiling mileage, m (paper: about 210,000 km).
    step_distance
        Mileage between profile updates, m (paper: 1500 km; the update is first order in
        it: 750 km deepens the default cycle's final depths by 1 to 2 %, VALIDATION.md).
    max_step_depth
        If set, a step is shortened so that no point of either car's profile wears deeper
        than this, m (both cars take the same, the faster-wearing car's, distance). Not
        the default: at 40 um (half the steps) the final profiles are 4.3 % off the 1500-km
        steps' in L2 (VALIDATION.md, "Mileage step and sampling rate").
    speed
        Running speed, m/s (paper: 300 km/h).
    spectrum
        Irregularity spectrum: ``"china"`` (the default: the Chinese ballastless spectrum,
        TB/T 3352, for the paper's Chinese high-speed main line; with it the tangent
        track's largest longitudinal creep forces are 7.5 kN (motor car) and 3.5 kN
        (unpowered car) against the paper's 13.2 and 9.2 kN, with the German
        low-interference spectrum 17.1 and 15.8 kN), ``"german-low"`` or
        ``"german-high"``.
    irregularity_scale
        Amplitude factor on the irregularities drawn from ``spectrum`` (PSD times its
        square). FITTED, not from a source: the paper's line is "a typical Chinese
        high-speed main line" with measured irregularities it does not give; it states
        the largest longitudinal creep forces on tangent track at 300 km/h, 13.2 kN
        (motor car) and 9.2 kN (unpowered car). With TB/T 3352 and LMA wheels on 60E1 the
        largest force on any wheel of the unpowered car over 2 km of tangent (seed 1) is
        3.5 kN as published and 9.2 kN at 2.07 times its amplitude, the value fitted; the
        motor car's on the same statistic is then 14.0 kN, a check (+6 %; VALIDATION.md).
    seed
        Seed of the irregularities. Every case draws its series with this seed, but the
        series' lengths differ with the cases', so the realisations differ from case to
        case (the paper ran one measured set); every step repeats the same ones.
    line
        The line: None or ``"paper"`` for the paper's Table 1 (:meth:`Line.paper`), or a
        line file, TOML or CSV, or a measured geometry record (:meth:`Line.read`; the
        format in :mod:`railwear.line`).
    irregularity_record
        A measured irregularity record (CSV,
        :func:`railwear.irregularity_records.read_irregularities`)
        to run instead of the irregularities drawn from ``spectrum``: every case runs on
        it from its start, as measured (``spectrum``, ``seed`` and ``irregularity_scale``
        then do not apply; the scale must stay at its default). It must span the longest
        case and 25 m more. Each run reads it (once per process): a pool on other
        machines needs the path there.
    friction
        Wheel-rail coefficient of friction, for the dynamics and the wear model (default
        :data:`railwear.vehicle.FRICTION`).
    wheel_profile, rail_profile
        The new wheel profile and the rail profile: a built-in name or a profile file
        (:func:`railwear.profiles.resolve`). Default: the paper's LMA wheel on 60E1, which
        stands in for the paper's CHN60 rail (no published definition of CHN60 was found;
        60E1's head is 72 mm wide against 73, the inclination the same). ``"S1002"`` is
        the European alternative (designed for 1360 mm flange back: see
        ``flange_back``).
    rail_inclination
        Rail inclination, rad (default 1:40, the paper's).
    flange_back
        Flange-back spacing of the wheelsets, m (default
        :data:`railwear.geometry.FLANGE_BACK_CRH380A`, the car's 1353 mm;
        :data:`railwear.geometry.FLANGE_BACK_S1002`, 1360 mm, is the mounting S1002 is
        designed for, with which the preset hunts: VALIDATION.md).
    car_parameters
        Per car, parameters of its car file changed from their values there, e.g.
        ``{"motor": {"yaw_damper_c1": 1.2e6}}`` (names, units and sources:
        :meth:`railwear.vehicle.Car.parameter_table`).
    case_length
        If set, each track case is shortened to this length, m (for quick runs); the
        line's shares are kept.
    wear_law
        ``"archard"`` (the paper's: Archard with Jendel's map) or ``"t-gamma"`` (the USFD
        wear function of the contact patch energy per area; no band).
    wear_map
        Jendel coefficients: ``"paper"`` (the medians), ``"lower"`` or ``"upper"``.
    wear_scale
        Factor on the wear law's coefficients (on every region of the map, or on the
        T-gamma rate): the calibration of laboratory coefficients to a fleet's measured
        wear (:mod:`railwear.calibrate`; ``railwear calibrate``). 1 is the law as
        published. Default :data:`railwear.calibrate.FIELD_WEAR_SCALE`, FITTED to the
        tread wear rate of Chinese EMUs (Hou, Liu, Hu 2022), not to the paper.
    hardness
        Hardness of the wheel, Pa, for Archard's law and the map's K1 threshold
        ``p > 0.8 H`` (default :data:`railwear.wear.HARDNESS`, 300 HB, an assumption; the
        depth scales as 1/H where no contact reaches K1).
    slip_model
        How the wear model reads the patch's slip (:func:`railwear.wear.patch_wear`):
        ``"carter"`` (the default: each strip's frictional work from the creep forces, at
        the slip velocities of its exact 2-D solution; within 25 % of Kalker's exact
        theory, VALIDATION.md), or for comparison ``"rigid"``, ``"local"`` or
        ``"rigid-sliding"`` (FASTSIM's slip field read three ways).
    smoothing
        Cut-off wavelength of the Gaussian filter applied to each step's wear depth, m
        (assumption: a few millimetres removes the sampling noise of the contact
        positions without flattening the wear band).
    output_rate
        Contact samples per second for the wear model, Hz (250: a sample every 0.33 m at
        300 km/h, against the 1 m shortest wavelength of the generated irregularities).
    drive_step
        The motor car's drive step, s (10 steps per mesh period at 300 km/h, the low end
        of the 10 to 20 a time-varying mesh stiffness needs: against the single-rate
        solution at 1e-5 s the mesh-force std agrees to 1.3 %, the DTE std to 3.1 %, the
        contact-stress std to 4.9 %, against 0.7, 2.6 and 4.3 % at 2e-5 s, and the motor
        car runs 27 % faster).
    grid_step
        Spacing of the wear-depth grid along the wheel profile's arc length, m.

    """

    cars: tuple[str, ...] = ("motor", "unpowered")
    total_distance: float = 210_000e3
    step_distance: float = 1500e3
    max_step_depth: float | None = None
    speed: float = 300 / 3.6
    spectrum: str = "china"
    irregularity_scale: float = 2.07
    seed: int = 1
    line: str | None = None
    irregularity_record: str | None = None
    friction: float = vehicle.FRICTION
    wheel_profile: str = "LMA"
    rail_profile: str = "60E1"
    rail_inclination: float = geometry.INCLINATION_1_40
    flange_back: float = geometry.FLANGE_BACK_CRH380A
    car_parameters: dict[str, dict[str, float]] = field(default_factory=dict)
    case_length: float | None = None
    wear_law: str = "archard"
    wear_map: str = "paper"
    wear_scale: float = calibrate.FIELD_WEAR_SCALE
    hardness: float = wear.HARDNESS
    slip_model: str = "carter"
    smoothing: float = 0.004
    output_rate: float = 250.0
    drive_step: float = 4e-5
    grid_step: float = 2.5e-4

    @classmethod
    def paper(cls) -> CycleConfig:
        """Return the paper's cycle: both cars, 210,000 km in steps of 1500 km, 300 km/h."""
        return cls()

    @classmethod
    def quick(cls) -> CycleConfig:
        """Return a smoke test: three steps of 1500 km on cases shortened to 400 m."""
        return cls(total_distance=3 * 1500e3, case_length=400.0)

    def step_rule(self) -> str:
        """Say in words how the mileage steps are chosen (for summaries)."""
        km = f"{self.step_distance / 1e3:.0f} km"
        if self.max_step_depth is None:
            return f"steps of {km}"
        return (
            f"steps of up to {km}, each cut so that the faster-wearing car's deepest point "
            f"wears {self.max_step_depth * 1e6:g} um"
        )

    def validate(self) -> None:
        """Raise :class:`InvalidArgumentError` naming the first bad field."""
        for name in (
            "total_distance",
            "step_distance",
            "speed",
            "smoothing",
            "output_rate",
            "drive_step",
            "friction",
            "flange_back",
            "wear_scale",
            "hardness",
        ):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise InvalidArgumentError(f"`{name}` must be > 0, got {v!r}", argument=name)
        # Wheelsets of standard gauge have flange backs of 1.353 to 1.360 m; a value in
        # the thousands is one in millimetres.
        fb = self.flange_back
        if 1200.0 <= fb <= 1500.0:
            raise InvalidArgumentError(
                f"`flange_back` = {fb:g} looks like millimetres: give it in metres, e.g. "
                f"{fb / 1e3:g}",
                argument="flange_back",
            )
        if not 1.2 <= fb <= 1.5:
            raise InvalidArgumentError(
                f"`flange_back` must be a standard-gauge flange-back spacing in metres, "
                f"1.2 to 1.5 m (the car's 1.353), got {fb:g}",
                argument="flange_back",
            )
        hb = self.hardness
        if not 1e8 <= hb <= 2e10:
            brinell = " (looks like Brinell)" if 100.0 <= hb <= 800.0 else ""
            raise InvalidArgumentError(
                f"`hardness` = {hb:g}{brinell} must be in Pa, 1e8 to 2e10 (300 HB is 2.94e9)",
                argument="hardness",
            )
        tilt = self.rail_inclination
        if not (isinstance(tilt, int | float) and 0 <= tilt < 0.2):
            raise InvalidArgumentError(
                f"`rail_inclination` must be in [0, 0.2) rad, got {tilt!r}",
                argument="rail_inclination",
            )
        for name in ("wheel_profile", "rail_profile"):
            if not isinstance(getattr(self, name), str):
                raise InvalidArgumentError(
                    f"`{name}` must be a profile name or file path (a string)", argument=name
                )
        scale = self.irregularity_scale
        if not (isinstance(scale, int | float) and math.isfinite(scale) and scale >= 0):
            raise InvalidArgumentError(
                f"`irregularity_scale` must be >= 0, got {scale!r}", argument="irregularity_scale"
            )
        if not self.cars or len(set(self.cars)) != len(self.cars):
            raise InvalidArgumentError(
                f"`cars` must name one car or more, each once: {self.cars!r}", argument="cars"
            )
        for c in self.cars:
            try:
                vehicle.Car.load(c)
            except InvalidArgumentError as exc:
                raise InvalidArgumentError(f"`cars`: {exc}", argument="cars") from exc
        if self.spectrum not in _SPECTRA:
            raise InvalidArgumentError(
                f"`spectrum` must be one of {sorted(_SPECTRA)}", argument="spectrum"
            )
        if self.slip_model not in ("carter", "rigid", "local", "rigid-sliding"):
            raise InvalidArgumentError(
                "`slip_model` must be carter, rigid, local or rigid-sliding",
                argument="slip_model",
            )
        if not isinstance(self.car_parameters, Mapping):
            raise InvalidArgumentError(
                "`car_parameters` must map car names to {parameter: value}",
                argument="car_parameters",
            )
        for car, overrides in self.car_parameters.items():
            if not isinstance(overrides, Mapping):
                raise InvalidArgumentError(
                    f"`car_parameters` of the {car} car must be a {{parameter: value}} map",
                    argument="car_parameters",
                )
            if car not in self.cars:
                raise InvalidArgumentError(
                    f"`car_parameters` names the car {car!r}, which is not in `cars`",
                    argument="car_parameters",
                )
            try:
                vehicle.Car.load(car, overrides)
            except InvalidArgumentError as exc:
                raise InvalidArgumentError(
                    f"`car_parameters` of the {car} car: {exc}", argument="car_parameters"
                ) from exc
        if self.wear_law not in ("archard", "t-gamma"):
            raise InvalidArgumentError("`wear_law` must be archard or t-gamma", argument="wear_law")
        if self.wear_map not in ("paper", "lower", "upper"):
            raise InvalidArgumentError(
                "`wear_map` must be paper, lower or upper", argument="wear_map"
            )
        msd = self.max_step_depth
        if msd is not None and not (
            isinstance(msd, int | float) and math.isfinite(msd) and 0 < msd < 1e-3
        ):
            raise InvalidArgumentError(
                f"`max_step_depth` must be a depth in metres above 0 and below 1 mm, or None, "
                f"got {msd!r}",
                argument="max_step_depth",
            )
        if self.case_length is not None and not self.case_length > 100.0:
            raise InvalidArgumentError("`case_length` must be > 100 m", argument="case_length")
        for name in ("line", "irregularity_record"):
            if not isinstance(getattr(self, name), str | None):
                raise InvalidArgumentError(f"`{name}` must be a file path or None", argument=name)
        cases = _cases(self)  # reads the line: a bad file is named with its row and key
        record = self.irregularity_record
        if record is not None:
            if self.irregularity_scale != CycleConfig.irregularity_scale:
                raise InvalidArgumentError(
                    "`irregularity_scale` scales the generated irregularities; a measured "
                    "`irregularity_record` runs as measured (scale it in its file)",
                    argument="irregularity_scale",
                )
            longest = max(cases, key=lambda c: c.length)
            irregularity_records.covering(
                irregularity_records.load_record(record), longest.length, source=record
            )


_SPECTRA: dict[str, Callable[[], irregularities.IrregularitySpectrum]] = {
    "german-low": lambda: irregularities.german_high_speed("low"),
    "german-high": lambda: irregularities.german_high_speed("high"),
    "china": irregularities.china_ballastless,
}


@dataclass(frozen=True)
class StepResult:
    """What one mileage step produced for one car.

    Attributes
    ----------
    mileage
        Mileage at the end of the step, m.
    depth
        Wear depth of the step over the arc-length grid, m (smoothed, as applied).
    energy
        Mean contact patch energy per wheel of the leading wheelset, per case, N (Eq. 4),
        over the samples in contact.
    gear
        Motor car: per-case gear statistics averaged over the drives (mesh force std,
        DTE std, contact-stress std, max contact stress); empty for the unpowered car.
    case_depth
        Wear depth per metre of running on each case's transition and curve (shape
        (cases, grid)), m/m, before weighting and smoothing.
    region_depth
        Archard: the step's wear depth per region of the map (K1 to K4) with K = 1 and
        without ``wear_scale`` (shape (4, grid)), m, on the same contacts as ``depth``:
        any map with the same boundaries, and any scale, follows from it linearly (the
        band of the coefficients, the calibration per region). None for T-gamma.

    """

    mileage: float
    depth: FloatArray
    energy: FloatArray
    gear: dict[str, FloatArray] = field(default_factory=dict)
    case_depth: FloatArray | None = None
    region_depth: FloatArray | None = None

    def depth_with(self, law: wear.JendelMap, scale: float = 1.0) -> FloatArray:
        """Return the step's depth on the same contacts with the map ``law``, times ``scale``.

        Raises
        ------
        InvalidArgumentError
            The step has no region depths (T-gamma law).

        """
        if self.region_depth is None:
            raise InvalidArgumentError("the T-gamma law has no wear-map regions", argument="law")
        k, _, _, _ = law._args()
        return scale * (np.asarray(k) @ self.region_depth)


@dataclass
class CycleResult:
    """A cycle's results: profiles, wear and indices per step, per car."""

    config: CycleConfig
    grid: FloatArray
    cases: tuple[str, ...]
    mileage: dict[str, list[float]]
    profiles: dict[str, list[Profile]]
    steps: dict[str, list[StepResult]]
    stopped: str = ""

    @property
    def status(self) -> str:
        """Return how the cycle ended: why it stopped, ``"completed"``, or how far it got."""
        if self.stopped:
            return self.stopped
        reached = min(self.mileage[c][-1] for c in self.config.cars)
        total = self.config.total_distance
        if reached >= total - 1e-6:
            return "completed"
        return (
            f"incomplete: {reached / 1e3:.0f} of {total / 1e3:.0f} km (run again with the "
            "same configuration and folder to go on)"
        )

    def total_depth(self, car: str) -> FloatArray:
        """Accumulated wear depth of ``car`` after each step (shape (steps, grid)), m."""
        d = np.array([s.depth for s in self.steps[car]])
        return np.cumsum(d, axis=0) if d.size else np.zeros((0, self.grid.size))

    def total_band(self, car: str) -> FloatArray:
        """Return the band of :meth:`total_depth` (shape (steps, 2, grid): lower, upper), m.

        Each step's lower and upper depth comes from the contacts of the profile worn with
        the median coefficients: a first-order band, which leaves out how a shallower or
        deeper wear would have changed the contact on later steps.
        """
        steps = self.steps[car]
        if not steps or any(s.region_depth is None for s in steps):
            return np.zeros((0, 2, self.grid.size))
        bounds = (wear.JendelMap.lower(), wear.JendelMap.upper())
        scale = self.config.wear_scale
        band = [[s.depth_with(m, scale) for m in bounds] for s in steps]
        return np.cumsum(np.array(band), axis=0)


def simulate_case(
    cfg: CycleConfig,
    car: vehicle.Car,
    case: Case,
    wheel: Profile,
    rail: Profile,
) -> vehicle.VehicleResult:
    """Run ``car`` on ``case`` as a step of the cycle ``cfg`` runs it.

    The line's irregularities (the configuration's spectrum, seed and scale, over the
    case's length and 200 m more; or its measured record from the case's start), its
    speed, sampling, drive step, friction and mounting.
    """
    if cfg.irregularity_record is None:
        spectrum = _SPECTRA[cfg.spectrum]()
        irr = irregularities.generate_irregularities(spectrum, case.length + 200.0, seed=cfg.seed)
        irr = irr.scaled(cfg.irregularity_scale)
    else:
        record = irregularity_records.load_record(cfg.irregularity_record)
        irr = irregularity_records.covering(record, case.length, source=cfg.irregularity_record)
    return vehicle.simulate(
        car,
        case,
        wheel,
        rail,
        speed=cfg.speed,
        irregularities=irr,
        output_rate=cfg.output_rate,
        drive_step=cfg.drive_step,
        mu=cfg.friction,
        flange_back=cfg.flange_back,
        inclination=cfg.rail_inclination,
    )


def _case_run(task: dict[str, object]) -> dict[str, object]:
    """Run one (car, case) and compute its wear.

    A top-level function, so that a process pool can send it elsewhere; everything in
    and out is plain data.
    """
    cfg = CycleConfig(**task["config"])  # type: ignore[arg-type]
    car = vehicle.Car.load(str(task["car"]), cfg.car_parameters.get(str(task["car"])))
    case = case_from_data(task["case"])  # type: ignore[arg-type]
    wheel = Profile(np.asarray(task["wheel_y"]), np.asarray(task["wheel_z"]), "wheel", "worn")
    rail = Profile(
        np.asarray(task["rail_y"]),
        np.asarray(task["rail_z"]),
        "rail",
        str(task["rail_name"]),
        y_towards=str(task["rail_y_towards"]),  # type: ignore[arg-type]
    )
    r = simulate_case(cfg, car, case, wheel, rail)
    # Wear counts over the run after the irregularities have faded in, and separately
    # for the lead-in tangent and the rest (transition and curve): the line is weighted
    # by section (see `_line_rate`).
    settle = car.lead + vehicle.IRREGULARITY_FADE
    keep = r.position > settle
    grid = np.asarray(task["grid"])
    # The patch's lateral axis lies along the profile's tangent: contacts and strips are
    # placed by arc length along the current profile.
    s_contact = np.interp(r.wheel_y, wheel.y, wheel.arc_length)
    dt_sample = float(r.time[1] - r.time[0])
    wheels = r.normal.shape[1]
    # The car centre is past the tangent once its front wheelset is (just ahead of it).
    on_tangent = keep & (r.position + car.lead < case.tangent_length)
    on_curve = keep & ~on_tangent

    law: wear.Law = (
        getattr(wear.JendelMap, cfg.wear_map)() if cfg.wear_law == "archard" else "t-gamma"
    )
    regions = 4 if cfg.wear_law == "archard" else 0

    def rate(mask: npt.NDArray[np.bool_]) -> FloatArray:
        """Wear per metre of running on the samples of ``mask``, averaged over the wheels.

        Row 0 is the law's depth times ``wear_scale``; rows 1 to 4 (Archard) the depth per
        region of the map with K = 1 and no scale (the dynamics do not depend on K, so
        any map with the same boundaries, and any scale, follows from them linearly).
        """
        if mask.sum() < 2:
            return np.zeros((1 + regions, grid.size))
        distance = float(r.position[mask][-1] - r.position[mask][0]) + r.speed * dt_sample
        w = wear.accumulate(
            r.normal[mask],
            r.a[mask],
            r.b[mask],
            r.xi[mask],
            r.eta[mask],
            r.phi[mask],
            s_contact[mask],
            r.radius[mask],
            r.speed,
            dt=dt_sample,
            grid=(float(grid[0]), float(grid[1] - grid[0]), grid.size),
            lateral_sign=wear.wheel_lateral_sign(wheels),
            law=law,
            hardness=cfg.hardness,
            mu=cfg.friction,
            slip_model=cfg.slip_model,  # type: ignore[arg-type]
        )
        depths = np.vstack([cfg.wear_scale * np.asarray(w.depth), w.region_depth[:regions]])
        return depths / (distance * wheels)

    # Contact patch energy (Eq. 4) of each wheel of the leading wheelset (its contacts
    # summed), averaged over the samples in which the wheel touches the rail.
    e = np.abs(r.fx * r.xi) + np.abs(r.fy * r.eta) + np.abs(r.mz * r.phi)
    wheel_e = e[keep][:, :2, :].sum(axis=2)
    touching = r.normal[keep][:, :2, :].sum(axis=2) > 0
    lead = wheel_e[touching]
    gear: dict[str, float] = {}
    if r.gear_statistics["mesh_force_std"].size:
        g = r.gear_statistics
        gear = {
            "mesh_force_std": float(g["mesh_force_std"].mean()),
            "dte_std": float(g["dte_std"].mean()),
            "stress_std": float(g["stress_hertz_std"].mean()),
            "stress_max": float(g["stress_hertz_max"].max()),
        }
    tangent, curve = rate(on_tangent), rate(on_curve)
    return {
        "tangent_per_m": tangent[0],
        "depth_per_m": curve[0],
        "regions_tangent_per_m": tangent[1:],
        "regions_depth_per_m": curve[1:],
        "energy_leading": float(lead.mean()),
        "gear": gear,
    }


def _profile(cfg: CycleConfig, kind: str) -> Profile:
    """Return the configuration's ``kind`` ("wheel" or "rail") profile, checked."""
    spec = getattr(cfg, f"{kind}_profile")
    try:
        prof = profiles.resolve(spec)
    except ProfileError as exc:
        raise ProfileError(f"`{kind}_profile` {spec!r}: {exc}") from exc
    if prof.kind != kind:
        raise InvalidArgumentError(
            f"`{kind}_profile` {spec!r} is a {prof.kind} profile", argument=f"{kind}_profile"
        )
    return prof


def _line(cfg: CycleConfig) -> Line:
    """Return the configuration's line (the paper's Table 1 for None or "paper")."""
    return Line.paper() if cfg.line in (None, "paper") else Line.read(cfg.line)


def _cases(cfg: CycleConfig) -> tuple[Case, ...]:
    """Return the line's cases, shortened to ``case_length`` when set.

    A design case is never shortened below its transitions plus 100 m of curve
    (:meth:`Line.cases`).
    """
    return _line(cfg).cases(cfg.case_length)


def _grid(profile: Profile, step: float) -> FloatArray:
    total = float(profile.arc_length[-1])
    n = int(total / step) + 1
    return np.arange(n) * step


def _line_rate(
    line: Line, outputs: Sequence[dict[str, object]], regions: bool = False
) -> FloatArray:
    """Return the line's wear per metre from the cases' section rates (:meth:`Line.rate`).

    The line gives its share of each curve and of tangent track (Table 1: 71.9 %). Each
    curve's share takes the wear rate of its case's transition and curve, the tangent
    share the mean rate over the cases' tangent sections (assumption: a curve's
    transitions belong to its share; the case lengths, which keep whole transitions,
    are only what is simulated). With ``regions``, the rates per region of the map with
    K = 1 (shape (4, grid); (0, grid) for the T-gamma law).
    """
    pre = "regions_" if regions else ""
    return line.rate(
        [o[pre + "tangent_per_m"] for o in outputs],  # type: ignore[misc]
        [o[pre + "depth_per_m"] for o in outputs],  # type: ignore[misc]
    )


def _smoothed(depth: FloatArray, ds: float, length: float) -> FloatArray:
    """Return the depth filtered by the ISO 16610-21 Gaussian of cut-off ``length``.

    The wear, not the profile, is smoothed: filtering the profile itself at every step
    would shift its curved parts, the flange root most, step after step.
    """
    alpha = math.sqrt(math.log(2.0) / math.pi)
    m = max(1, math.ceil(length / ds))
    x = np.arange(-m, m + 1) * ds
    w = np.exp(-np.pi * (x / (alpha * length)) ** 2)
    w /= w.sum()
    out = np.convolve(depth, w, mode="same")
    return np.maximum(out, 0.0)


def _flange_check(profile: Profile) -> str:
    """Empty if the flange is within the EN 15313 limits, else what is beyond."""
    try:
        sh, sd, qr = profile.flange_dimensions()
    except ProfileError as exc:
        return str(exc)
    problems = []
    if sd < FLANGE_LIMITS["sd_min"]:
        problems.append(f"flange thickness Sd = {sd * 1e3:.2f} mm below 22 mm")
    if sh > FLANGE_LIMITS["sh_max"]:
        problems.append(f"flange height Sh = {sh * 1e3:.2f} mm above 36 mm")
    if qr < FLANGE_LIMITS["qr_min"]:
        problems.append(f"flange slope qR = {qr * 1e3:.2f} mm below 6.5 mm")
    return "; ".join(problems)


def run_cycle(
    config: CycleConfig | None = None,
    out: str | os.PathLike[str] | None = None,
    *,
    wheel: Profile | None = None,
    rail: Profile | None = None,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: bool = True,
    max_new_steps: int | None = None,
) -> CycleResult:
    """Run the re-profiling cycle, checkpointing every step into ``out``.

    Parameters
    ----------
    config
        The cycle; :meth:`CycleConfig.paper` by default.
    out
        Folder for the checkpoint and results (``cycle.nc``); none when None (no
        checkpoint, no file).
    wheel, rail
        New wheel profile and rail profile, instead of the configuration's
        ``wheel_profile`` and ``rail_profile`` (read here when None).
    executor
        Where the (car, case) runs of a step go; a thread pool of ``workers`` threads
        when None (the Rust core releases the GIL, so they run in parallel and a script
        needs no ``if __name__ == "__main__":`` guard). A process pool passed in must
        spawn its workers (a forked child inherits the parent's Rust thread pool without
        its threads and hangs), and then needs the guard.
    workers
        Threads of the default pool (default: the number of cores).
    progress
        Show a progress bar on stderr.
    max_new_steps
        Stop after this many steps in this call (the checkpoint lets a later call go on).

    Returns
    -------
    CycleResult

    Raises
    ------
    InvalidArgumentError
        A bad configuration field, named.
    SimulationError
        A run failed (with the car, case and mileage added to the message).
    WorkerError
        A worker process of a process pool passed in died (an unguarded script, or out
        of memory).

    """
    cfg = CycleConfig.paper() if config is None else config
    cfg.validate()
    bad_workers = isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    if workers is not None and bad_workers:
        raise InvalidArgumentError(
            f"`workers` must be a whole number >= 1, got {workers!r}", argument="workers"
        )
    new = _profile(cfg, "wheel") if wheel is None else wheel
    # Read once and sent with every task as points: workers need no access to the file.
    rail = _profile(cfg, "rail") if rail is None else rail
    line = _line(cfg)
    cases = line.cases(cfg.case_length)
    grid = _grid(new, cfg.grid_step)
    result = CycleResult(
        config=cfg,
        grid=grid,
        cases=tuple(c.name for c in cases),
        mileage={car: [0.0] for car in cfg.cars},
        profiles={car: [new] for car in cfg.cars},
        steps={car: [] for car in cfg.cars},
    )
    folder = None if out is None else Path(out)
    if folder is not None:
        if folder.exists() and not folder.is_dir():
            raise InvalidArgumentError(
                f"{folder} exists and is not a folder: give a folder for the results",
                argument="out",
            )
        # The folder is made by the first checkpoint: a run refused or interrupted before
        # its first step leaves nothing behind.
        _resume(folder, result)
    own = executor is None
    pool = ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) if own else executor
    km = round(cfg.total_distance / 1e3)

    def reached() -> int:
        return round(min(result.mileage[c][-1] for c in cfg.cars) / 1e3)

    bar = ProgressBar(km, "railwear cycle (km)", progress, done=reached())

    new_steps = 0
    try:
        bar.update(reached())
        while not result.stopped and reached() < km:
            if max_new_steps is not None and new_steps >= max_new_steps:
                break
            new_steps += 1
            if len(result.steps[cfg.cars[0]]) >= MAX_STEPS:
                result.stopped = f"stopped after {MAX_STEPS} steps"
                break
            _one_step(cfg, line, cases, grid, rail, result, pool)
            if folder is not None:
                _checkpoint_step(folder, result)
            worst = max(float(result.total_depth(c)[-1].max()) for c in cfg.cars)
            bar.update(reached(), f"max depth {worst * 1e3:.3f} mm")
    finally:
        bar.close()
        if own:
            # On an interruption the runs not yet started are dropped; those running end
            # (the Rust calls cannot be cut short), which takes a few seconds.
            pool.shutdown(wait=True, cancel_futures=True)
    if folder is not None:
        from railwear import results

        folder.mkdir(parents=True, exist_ok=True)
        results.write(result, folder / "cycle.nc")
    return result


def run_bounds(
    config: CycleConfig | None = None,
    out: str | os.PathLike[str] | None = None,
    **kwargs: object,
) -> dict[str, CycleResult]:
    """Run the cycle again with every region of the map at its lower and its upper K.

    The band of a single run (:meth:`CycleResult.total_band`) wears the median run's
    contacts with the bound coefficients; these runs let the profile evolve with them,
    which matters where less wear keeps the contact where it was (measured on the
    default cycle: the motor car's lower edge is 0.22 mm, against 0.43 mm first-order).

    Parameters
    ----------
    config
        The cycle (its ``wear_map`` is replaced); :meth:`CycleConfig.paper` by default.
    out
        Folder; the runs checkpoint and write their results into ``out/lower`` and
        ``out/upper``.
    **kwargs
        As for :func:`run_cycle`.

    Returns
    -------
    dict
        ``{"lower": CycleResult, "upper": CycleResult}``.

    """
    from dataclasses import replace

    base = CycleConfig.paper() if config is None else config
    runs = {}
    for name in ("lower", "upper"):
        folder = None if out is None else Path(out) / name
        runs[name] = run_cycle(replace(base, wear_map=name), folder, **kwargs)  # type: ignore[arg-type]
    return runs


def _one_step(
    cfg: CycleConfig,
    line: Line,
    cases: Sequence[Case],
    grid: FloatArray,
    rail: Profile,
    result: CycleResult,
    pool: Executor,
) -> None:
    conf = asdict(cfg)
    conf["cars"] = list(cfg.cars)
    jobs = {}
    # Longest runs first, so that no core waits at the end of the step for one long run
    # started last (the motor car's runs, with their drives, take about 1.4 times as long
    # as the unpowered car's on the same case, BENCHMARKS.md "Speed of a cycle step"; a
    # run's time grows with its length).
    order = sorted(
        ((car, case) for car in cfg.cars for case in cases),
        key=lambda cc: -cc[1].length * (1.4 if cc[0] == "motor" else 1.0),
    )
    for car, case in order:
        prof = result.profiles[car][-1]
        task = {
            "config": conf,
            "car": car,
            "case": case_data(case),
            "wheel_y": np.asarray(prof.y),
            "wheel_z": np.asarray(prof.z),
            "rail_y": np.asarray(rail.y),
            "rail_z": np.asarray(rail.z),
            "rail_name": rail.name,
            "rail_y_towards": rail.y_towards,
            "grid": grid,
        }
        jobs[(car, case.name)] = pool.submit(_case_run, task)
    outputs = {}
    for key, fut in jobs.items():
        try:
            outputs[key] = fut.result()
        except RailwearError as exc:
            car, name = key
            mileage = result.mileage[car][-1]
            raise type(exc)(
                f"{car} car on {name} at {mileage / 1e3:.0f} km: {exc}", **_error_attrs(exc)
            ) from exc
        except BrokenExecutor as exc:
            car, name = key
            raise WorkerError(
                f"a worker process died running the {car} car on {name} ({exc}). A process "
                "pool that spawns its workers imports the calling script again: a script "
                'that passes one must call run_cycle under `if __name__ == "__main__":`; '
                "otherwise check the memory (the kernel may have killed it). The "
                "checkpoint keeps the finished steps."
            ) from exc
    ds = float(grid[1] - grid[0])
    # Each car's wear per metre of line, smoothed as applied (the filter is linear and its
    # clamp at zero commutes with a positive distance).
    per_car = {car: [outputs[(car, c.name)] for c in cases] for car in cfg.cars}
    rates = {car: _smoothed(_line_rate(line, per_car[car]), ds, cfg.smoothing) for car in cfg.cars}
    # One distance for both cars, so that their steps stay at the same mileages: the
    # longest step, cut to the end of the cycle and, with `max_step_depth`, to where the
    # faster-wearing car's deepest point reaches it.
    start = result.mileage[cfg.cars[0]][-1]
    distance = min(cfg.step_distance, cfg.total_distance - start)
    if cfg.max_step_depth is not None:
        deepest = max(float(rates[car].max()) for car in cfg.cars)
        if deepest > 0:
            distance = min(distance, max(cfg.max_step_depth / deepest, MIN_STEP))
    for car in cfg.cars:
        depth = rates[car] * distance
        regions_per_m = _line_rate(line, per_car[car], regions=True)
        regions = np.array([_smoothed(d, ds, cfg.smoothing) * distance for d in regions_per_m])
        regions = regions if regions.size else None
        prof = result.profiles[car][-1]
        try:
            worn = prof.worn(grid, depth)
        except ProfileError as exc:
            result.stopped = (
                f"{car} car at {(start + distance) / 1e3:.0f} km: the worn profile is invalid "
                f"({exc})"
            )
            return
        outs = per_car[car]
        energy = np.array([o["energy_leading"] for o in outs])
        gear = {k: np.array([o["gear"][k] for o in outs]) for k in outs[0]["gear"]}
        case_depth = np.array([o["depth_per_m"] for o in outs])
        result.steps[car].append(
            StepResult(start + distance, depth, energy, gear, case_depth, regions)
        )
        result.mileage[car].append(start + distance)
        result.profiles[car].append(worn)
        problem = _flange_check(worn)
        if problem and not result.stopped:
            result.stopped = f"{car} car at {(start + distance) / 1e3:.0f} km: {problem}"


def _error_attrs(exc: RailwearError) -> dict[str, object]:
    return {k: getattr(exc, k) for k in ("time", "index") if hasattr(exc, k)}


def checkpoint_steps(folder: str | os.PathLike[str]) -> int:
    """Return how many mileage steps the checkpoint in ``folder`` holds (0 if none)."""
    return sum(1 for _ in (Path(folder) / CHECKPOINT).glob("step-*.npz"))


def _config_json(cfg: CycleConfig) -> str:
    return json.dumps(asdict(cfg), sort_keys=True)


def _checkpoint_step(folder: Path, result: CycleResult) -> None:
    """Append the last step to the checkpoint; each file is written once, atomically."""
    where = folder / CHECKPOINT
    where.mkdir(parents=True, exist_ok=True)
    config = where / "config.json"
    if not config.exists():
        _atomic(config, lambda tmp: tmp.write_text(_config_json(result.config)))
    k = max(len(result.steps[c]) for c in result.config.cars)
    data: dict[str, np.ndarray] = {"stopped": np.array(result.stopped)}
    for car in result.config.cars:
        if len(result.steps[car]) != k:
            continue  # a car whose profile failed in this step has no step k
        st, p = result.steps[car][-1], result.profiles[car][-1]
        data[f"{car}/mileage"] = np.array(result.mileage[car][-1])
        data[f"{car}/profile_y"], data[f"{car}/profile_z"] = np.asarray(p.y), np.asarray(p.z)
        data[f"{car}/depth"], data[f"{car}/energy"] = st.depth, st.energy
        if st.case_depth is not None:
            data[f"{car}/case_depth"] = st.case_depth
        if st.region_depth is not None:
            data[f"{car}/region_depth"] = st.region_depth
        for name, v in st.gear.items():
            data[f"{car}/gear/{name}"] = np.asarray(v)

    def save(tmp: Path) -> None:
        with open(tmp, "wb") as f:
            np.savez(f, **data)

    _atomic(where / f"step-{k:05d}.npz", save)


def _atomic(path: Path, write: Callable[[Path], object]) -> None:
    """Write ``path`` through a temporary file and a rename (never half a file)."""
    tmp = path.with_name(path.name + ".tmp")
    write(tmp)
    os.replace(tmp, path)


def _resume(folder: Path, result: CycleResult) -> None:
    """Load the checkpoint in ``folder`` if it belongs to the same configuration."""
    if (folder / "checkpoint.npz").exists():
        raise InvalidArgumentError(
            f"{folder / 'checkpoint.npz'} is the checkpoint of an earlier railwear version, "
            "which cannot resume here: use another --out or delete it",
            argument="out",
        )
    where = folder / CHECKPOINT
    config = where / "config.json"
    if not config.exists():
        return
    try:
        written = json.loads(config.read_text())
        # A checkpoint from before lines were data ran what these fields' None runs.
        for key in ("line", "irregularity_record"):
            written.setdefault(key, None)
        same = written == json.loads(_config_json(result.config))
    except (OSError, ValueError, AttributeError) as exc:
        raise InvalidArgumentError(
            f"{config} is not a readable railwear checkpoint ({type(exc).__name__}): use "
            "another --out or delete the folder",
            argument="out",
        ) from exc
    if not same:
        raise InvalidArgumentError(
            f"{where} belongs to another configuration: use another --out or delete it",
            argument="out",
        )
    files = sorted(where.glob("step-*.npz"))
    for k, path in enumerate(files, start=1):
        if path.name != f"step-{k:05d}.npz":
            raise InvalidArgumentError(
                f"{where} lacks step {k} (found {path.name}): use another --out or delete it",
                argument="out",
            )
        try:
            _load_step(path, result)
        except (OSError, ValueError, KeyError, zipfile.BadZipFile) as exc:
            raise InvalidArgumentError(
                f"{path} is not a readable railwear checkpoint step ({type(exc).__name__}): "
                "delete it and the steps after it to resume from the step before, or use "
                "another --out",
                argument="out",
            ) from exc


def _load_step(path: Path, result: CycleResult) -> None:
    new = result.profiles[result.config.cars[0]][0]
    with np.load(path, allow_pickle=False) as d:
        for car in result.config.cars:
            if f"{car}/mileage" not in d.files:
                continue
            gear_keys = [k.split("/")[-1] for k in d.files if k.startswith(f"{car}/gear/")]
            mileage = float(d[f"{car}/mileage"])
            result.steps[car].append(
                StepResult(
                    mileage,
                    d[f"{car}/depth"],
                    d[f"{car}/energy"],
                    {k: d[f"{car}/gear/{k}"] for k in gear_keys},
                    d[f"{car}/case_depth"] if f"{car}/case_depth" in d.files else None,
                    d[f"{car}/region_depth"] if f"{car}/region_depth" in d.files else None,
                )
            )
            result.mileage[car].append(mileage)
            result.profiles[car].append(
                Profile(
                    d[f"{car}/profile_y"],
                    d[f"{car}/profile_z"],
                    "wheel",
                    new.name,
                    "worn (from the checkpoint)",
                )
            )
        result.stopped = str(d["stopped"])
