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

import math
import os
from collections.abc import Sequence
from concurrent.futures import BrokenExecutor, Executor, ThreadPoolExecutor
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from railwear import car_model, profiles, vehicle, wear
from railwear.config import Cycle
from railwear.errors import InvalidArgumentError, ProfileError, RailwearError, WorkerError
from railwear.line import Case, Line, case_data, case_from_data
from railwear.profiles import Profile
from railwear.profiles.profile import Side
from railwear.progress import ProgressBar
from railwear.results import CycleResult, StepResult
from railwear.store import Store

__all__ = [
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


def simulate_case(
    cfg: Cycle,
    car: car_model.Car,
    case: Case,
    wheel: Profile,
    rail: Profile,
) -> vehicle.VehicleResult:
    """Run ``car`` on ``case`` as a step of the cycle ``cfg`` runs it.

    The track's irregularities (:meth:`railwear.config.Track.irregularities`), the
    cycle's speed, sampling, drive step, friction and mounting.
    """
    return vehicle.simulate(
        car,
        case,
        wheel,
        rail,
        speed=cfg.speed,
        irregularities=cfg.track.irregularities(case.length),
        output_rate=cfg.numerics.output_rate,
        drive_step=cfg.numerics.drive_step,
        friction=cfg.track.friction,
        flange_back=cfg.flange_back,
        rail_inclination=cfg.track.rail_inclination,
        contact_model=cast(vehicle.ContactModel, cfg.contact_model),  # checked by validate
    )


def _case_run(task: dict[str, object]) -> dict[str, object]:
    """Run one (car, case) and compute its wear.

    A top-level function, so that a process pool can send it elsewhere; everything in
    and out is plain data.
    """
    cfg = Cycle.from_dict(cast(dict[str, Any], task["config"]))
    car = car_model.Car.load(str(task["car"]), cfg.car_parameters.get(str(task["car"])))
    case = case_from_data(cast(dict[str, object], task["case"]))
    wheel = Profile(np.asarray(task["wheel_y"]), np.asarray(task["wheel_z"]), "wheel", "worn")
    rail = Profile(
        np.asarray(task["rail_y"]),
        np.asarray(task["rail_z"]),
        "rail",
        str(task["rail_name"]),
        y_towards=cast(Side, str(task["rail_y_towards"])),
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
    wheels = r.normal_force.shape[1]
    # The car centre is past the tangent once its front wheelset is (just ahead of it).
    on_tangent = keep & (r.position + car.lead < case.tangent_length)
    on_curve = keep & ~on_tangent

    law = cfg.wear.wear_law()
    regions = 4 if cfg.wear.law == "archard" else 0
    # Non-Hertzian contact: each sample wears on its own patch (the table's, scaled).
    shape_index = (
        None if r.patch_shapes is None else r.patch_shapes.index(r.table_y, r.normal_force)
    )

    def rate(mask: npt.NDArray[np.bool_]) -> FloatArray:
        """Wear per metre of running on the samples of ``mask``, averaged over the wheels.

        Row 0 is the law's depth times the wear scale; rows 1 to 4 (Archard) the depth per
        region of the map with K = 1 and no scale (the dynamics do not depend on K, so
        any map with the same boundaries, and any scale, follows from them linearly).
        """
        if mask.sum() < 2:
            return np.zeros((1 + regions, grid.size))
        distance = float(r.position[mask][-1] - r.position[mask][0]) + r.speed * dt_sample
        w = wear.accumulate(
            r.normal_force[mask],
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
            hardness=cfg.wear.hardness,
            friction=cfg.track.friction,
            slip_model=cast(wear.SlipModel, cfg.wear.slip_model),  # checked by validate
            shapes=None if r.patch_shapes is None else r.patch_shapes.table,
            shape_index=None if shape_index is None else shape_index[mask],
        )
        depths = np.vstack([cfg.wear_scale() * np.asarray(w.depth), w.region_depth[:regions]])
        return depths / (distance * wheels)

    # Contact patch energy (Eq. 4) of each wheel of the leading wheelset (its contacts
    # summed), averaged over the samples in which the wheel touches the rail.
    e = np.abs(r.fx * r.xi) + np.abs(r.fy * r.eta) + np.abs(r.mz * r.phi)
    wheel_e = e[keep][:, :2, :].sum(axis=2)
    touching = r.normal_force[keep][:, :2, :].sum(axis=2) > 0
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


def _profile(cfg: Cycle, kind: str) -> Profile:
    """Return the cycle's ``kind`` ("wheel" or "rail") profile, checked."""
    path = "wheel_profile" if kind == "wheel" else "track.rail_profile"
    spec = cfg.value(path)
    try:
        prof = profiles.resolve(spec)
    except ProfileError as exc:
        raise ProfileError(f"`{path}` {spec!r}: {exc}") from exc
    if prof.kind != kind:
        raise InvalidArgumentError(f"`{path}` {spec!r} is a {prof.kind} profile", argument=path)
    return prof


def _grid(profile: Profile, step: float) -> FloatArray:
    total = float(profile.arc_length[-1])
    n = int(total / step) + 1
    return cast(FloatArray, np.arange(n) * step)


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
        [cast(FloatArray, o[pre + "tangent_per_m"]) for o in outputs],
        [cast(FloatArray, o[pre + "depth_per_m"]) for o in outputs],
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
    config: Cycle | None = None,
    out: Store | str | os.PathLike[str] | None = None,
    *,
    wheel: Profile | None = None,
    rail: Profile | None = None,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: bool = True,
    max_new_steps: int | None = None,
) -> CycleResult:
    """Run the re-profiling cycle, checkpointing every step into the store ``out``.

    Parameters
    ----------
    config
        The cycle; :meth:`Cycle.paper` by default.
    out
        The :class:`railwear.store.Store` (or its folder) for the checkpoint and the
        results file (``cycle.nc``); none when None (no checkpoint, no file).
    wheel, rail
        New wheel profile and rail profile, instead of the cycle's ``wheel_profile`` and
        ``track.rail_profile`` (read here when None).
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
    cfg = Cycle.paper() if config is None else config
    if not isinstance(cfg, Cycle):
        raise InvalidArgumentError(
            f"the cycle must be a railwear.config.Cycle, got {type(cfg).__name__} (a former "
            "CycleConfig's fields map to Cycle's: Cycle.from_flat)",
            argument="config",
        )
    cfg.validate()
    bad_workers = isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    if workers is not None and bad_workers:
        raise InvalidArgumentError(
            f"`workers` must be a whole number >= 1, got {workers!r}", argument="workers"
        )
    new = _profile(cfg, "wheel") if wheel is None else wheel
    # Read once and sent with every task as points: workers need no access to the file.
    rail = _profile(cfg, "rail") if rail is None else rail
    line = cfg.line_data()
    cases = line.cases(cfg.numerics.case_length)
    grid = _grid(new, cfg.numerics.grid_step)
    result = CycleResult(
        config=cfg,
        grid=grid,
        cases=tuple(c.name for c in cases),
        mileage={car: [0.0] for car in cfg.cars},
        profiles={car: [new] for car in cfg.cars},
        steps={car: [] for car in cfg.cars},
    )
    store = out if isinstance(out, Store) or out is None else Store(out)
    if store is not None:
        store.resume(result)
    own = executor is None
    pool: Executor = (
        ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1)
        if executor is None
        else executor
    )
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
            if store is not None:
                store.append(result)
            worst = max(float(result.total_depth(c)[-1].max()) for c in cfg.cars)
            bar.update(reached(), f"max depth {worst * 1e3:.3f} mm")
    finally:
        bar.close()
        if own:
            # On an interruption the runs not yet started are dropped; those running end
            # (the Rust calls cannot be cut short), which takes a few seconds.
            pool.shutdown(wait=True, cancel_futures=True)
    if store is not None:
        store.write(result)
    return result


def run_bounds(
    config: Cycle | None = None,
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
        The cycle (its ``wear.coefficients`` replaced); :meth:`Cycle.paper` by default.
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
    base = Cycle.paper() if config is None else config
    runs = {}
    for name in ("lower", "upper"):
        folder = None if out is None else Store(os.path.join(out, name))
        bound = base.updated({"wear.coefficients": name})
        runs[name] = run_cycle(bound, folder, **cast(dict[str, Any], kwargs))
    return runs


def _one_step(
    cfg: Cycle,
    line: Line,
    cases: Sequence[Case],
    grid: FloatArray,
    rail: Profile,
    result: CycleResult,
    pool: Executor,
) -> None:
    conf = cfg.to_dict()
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
        task: dict[str, object] = {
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
    rates = {
        car: _smoothed(_line_rate(line, per_car[car]), ds, cfg.numerics.smoothing)
        for car in cfg.cars
    }
    # One distance for both cars, so that their steps stay at the same mileages: the
    # longest step, cut to the end of the cycle and, with `max_step_depth`, to where the
    # faster-wearing car's deepest point reaches it.
    start = result.mileage[cfg.cars[0]][-1]
    distance = min(cfg.numerics.step_distance, cfg.total_distance - start)
    if cfg.numerics.max_step_depth is not None:
        deepest = max(float(rates[car].max()) for car in cfg.cars)
        if deepest > 0:
            distance = min(distance, max(cfg.numerics.max_step_depth / deepest, MIN_STEP))
    for car in cfg.cars:
        depth = rates[car] * distance
        regions_per_m = _line_rate(line, per_car[car], regions=True)
        regions = np.array(
            [_smoothed(d, ds, cfg.numerics.smoothing) * distance for d in regions_per_m]
        )
        region_depth = regions if regions.size else None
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
        # Each case's "gear" is the dict[str, float] of `_case_run`.
        gears = [cast(dict[str, float], o["gear"]) for o in outs]
        gear = {k: np.array([g[k] for g in gears]) for k in gears[0]}
        case_depth = np.array([o["depth_per_m"] for o in outs])
        result.steps[car].append(
            StepResult(start + distance, depth, energy, gear, case_depth, region_depth)
        )
        result.mileage[car].append(start + distance)
        result.profiles[car].append(worn)
        problem = _flange_check(worn)
        if problem and not result.stopped:
            result.stopped = f"{car} car at {(start + distance) / 1e3:.0f} km: {problem}"


def _error_attrs(exc: RailwearError) -> dict[str, object]:
    return {k: getattr(exc, k) for k in ("time", "index") if hasattr(exc, k)}


def __getattr__(name: str) -> object:
    # The flat configuration of earlier versions: say where its fields went.
    if name == "CycleConfig":
        raise AttributeError(
            "railwear.cycle.CycleConfig is now railwear.config.Cycle, its fields grouped in "
            "Track, WearModel and Numerics (e.g. wear_scale is Cycle.wear.scale; "
            "railwear.config.FLAT_FIELDS lists them; Cycle.from_flat(fields) converts)"
        )
    raise AttributeError(f"module 'railwear.cycle' has no attribute {name!r}")
