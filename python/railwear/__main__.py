"""railwear (or python -m railwear): wheel-wear prediction for high-speed trains.

railwear cycle (the default) wears the wheels of the motor car and the unpowered car over
the paper's re-profiling cycle (210,000 km in steps of 1500 km on the six track cases at
300 km/h) and writes cycle.nc, the figures and summary.md; --quick runs three short
steps. railwear demo runs the demos of the pipeline's stages: a tread contact (Hertz,
FASTSIM, the fast law, Kalker's linear theory), the contact geometry of S1002 wheels on
60E1 rails at 1:40 with its equivalent conicity, the motor car's drive train at 300 km/h
with its gear indices, and both cars on the paper's R 7000 m case with irregularities,
each with a PNG. railwear calibrate fits the wear scale to measured wear; railwear sweep
runs parameter studies and Monte Carlo sets of cycles.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import numpy.typing as npt

from railwear import (
    _cli,
    car_model,
    contact,
    cycle_plots,
    gear,
    geometry,
    irregularities,
    plots,
    profiles,
    track,
    vehicle,
)
from railwear.errors import InvalidArgumentError, RailwearError
from railwear.materials import DRY_FRICTION, STEEL_POISSON, STEEL_SHEAR_MODULUS

#: Nominal rolling radius, m (CRH380A-type wheel, 860 mm new; the CRH380A parameter file,
#: grade C).
WHEEL_RADIUS = 0.43
#: Rail head crown radius, m (60E1, EN 13674-1: R300 crown).
RAIL_CROWN_RADIUS = 0.30
#: Static wheel load, N. Assumption: 14 t axle load (about a CRH380A motor car's), halved.
WHEEL_LOAD = 14e3 * 9.81 / 2.0


#: Wall time of the default cycle on 2 cores, minutes (measured: BENCHMARKS.md).
CYCLE_MINUTES = 24
#: The cycle's options by the API field each sets (to name the option in an error).
CYCLE_OPTIONS = {
    "wheel_profile": "--wheel",
    "track.rail_profile": "--rail",
    "flange_back": "--flange-back",
    "contact_model": "--contact-model",
    "wear.scale": "--wear-scale",
    "calibration": "--calibration",
    "wear.hardness": "--hardness",
    "line": "--line",
    "track.irregularity_record": "--irregularities",
    "workers": "--workers",
    "out": "--out",
}

_CYCLE_HELP = f"""Wear the wheels of the motor car and the unpowered car over a re-profiling cycle.

Both cars run the paper's six track cases at 300 km/h with irregularities, on
non-Hertzian wheel-rail contact patches; the wear (Archard with Jendel's map on each
patch, scaled to the field) is removed from the profiles every
1500 km, up to 210,000 km: about {CYCLE_MINUTES} minutes on 2 cores. Written to --out:
cycle.nc (NetCDF), five PNG figures, summary.md, and a checkpoint from which the same
command resumes. Profiles: a built-in name ({", ".join(profiles.available())}) or a file
whose suffix gives its format ({", ".join(profiles.SUFFIXES)}).
"""


def main(argv: list[str] | None = None) -> int:
    """Run ``railwear [cycle|demo|calibrate|sweep] ...``; return the process exit code."""
    try:
        return _main(argv)
    except KeyboardInterrupt:
        print("\nrailwear: interrupted", file=sys.stderr)
        return 130


def _main(argv: list[str] | None) -> int:
    parser = _cli.Parser(prog="railwear", description=__doc__, formatter_class=_cli.HelpFormatter)
    sub = parser.add_subparsers(dest="command", metavar="{cycle,demo,car,calibrate,sweep}")
    cyc = sub.add_parser(
        "cycle",
        help="wear both cars over a re-profiling cycle (the default)",
        description=_CYCLE_HELP,
        formatter_class=_cli.HelpFormatter,
    )
    cyc.add_argument("--preset", choices=["paper"], default="paper", help="cycle preset (paper)")
    cyc.add_argument(
        "--quick", action="store_true", help="three short steps, a smoke test (about a minute)"
    )
    cyc.add_argument(
        "--workers", type=_cli.positive_int, help="threads running the cases (default: cores)"
    )
    cyc.add_argument(
        "--band",
        action="store_true",
        help="also run the cycle with the wear map's lower and upper coefficients (3x time)",
    )
    cyc.add_argument(
        "--wheel",
        help="new wheel profile: a built-in name or a profile file (default: LMA)",
    )
    cyc.add_argument(
        "--rail",
        help="rail profile: a built-in name or a profile file (default: 60E1)",
    )
    cyc.add_argument(
        "--line",
        metavar="FILE",
        help="the line: a TOML or CSV line file, or a measured geometry CSV (default: the "
        "paper's Table 1; formats: docs/your-own-line.md)",
    )
    cyc.add_argument(
        "--irregularities",
        metavar="FILE",
        help="a measured irregularity record (CSV) to run instead of the generated irregularities",
    )
    cyc.add_argument(
        "--flange-back",
        type=float,
        metavar="M",
        help="flange-back spacing of the wheelsets, m (default: 1.353, the car's)",
    )
    cyc.add_argument(
        "--contact-model",
        choices=("hertz", "kik-piotrowski"),
        help="wheel-rail normal contact of the dynamics and the wear (default: "
        "kik-piotrowski, the non-Hertzian patches of the profiles' overlap; hertz: an "
        "ellipse at each rigid contact point)",
    )
    scale = cyc.add_mutually_exclusive_group()
    scale.add_argument(
        "--wear-scale",
        type=float,
        metavar="K",
        help="factor on the wear coefficients (default: the field calibration of the "
        f"contact model, {_default_scale()})",
    )
    scale.add_argument(
        "--calibration", type=Path, help="a calibration file from `railwear calibrate`"
    )
    cyc.add_argument(
        "--hardness",
        type=float,
        metavar="PA",
        help="wheel hardness, Pa (default: 2.94e9, 300 HB)",
    )
    cal = sub.add_parser(
        "calibrate",
        help="fit the wear scale to measured wear",
        description="Fit the wear scale (the factor on the wear law's coefficients) of a "
        "cycle run to measured wheel wear, with its uncertainty, residuals and a held-out "
        "check, and write it where `railwear cycle --calibration` reads it.",
    )
    cal.add_argument(
        "measured",
        help="a CSV of measurements (mileage_km,max_depth_mm[,uncertainty_mm][,car]; "
        "rate_mm_per_10000km[,uncertainty_mm_per_10000km][,car]; or mileage_km,profile[,car] "
        "naming worn profile files), or 'field' for the built-in Chinese EMU wear rates",
    )
    cal.add_argument(
        "--results",
        type=Path,
        default=Path("railwear-out") / "cycle.nc",
        help="the cycle run to calibrate (default: railwear-out/cycle.nc)",
    )
    cal.add_argument(
        "--out",
        type=Path,
        default=Path("calibration.json"),
        help="where to write the calibration (default: calibration.json)",
    )
    cal.add_argument(
        "--per-region", action="store_true", help="also fit one factor per region of the map"
    )
    cal.add_argument(
        "--holdout",
        type=float,
        default=0.5,
        help="fraction of the observations (earliest first) fitted for the check (0.5)",
    )
    demo = sub.add_parser(
        "demo",
        help="the demos of the pipeline's stages",
        description="The demos of the pipeline's stages, each with a PNG (a minute).",
    )
    car = sub.add_parser(
        "car",
        help="show a car file, or write a built-in car as a file to edit",
        description="railwear car show CAR: a summary of the car (bodies, elements, degrees "
        "of freedom, wheel load, drives, parameters with units and sources) and a sketch "
        "of its topology (PNG). railwear car write CAR FILE: the car as a car file to edit. "
        f"CAR is a built-in car ({', '.join(car_model.PRESETS)}) or a car file (.toml).",
    )
    car_sub = car.add_subparsers(dest="car_command", metavar="{show,write}", required=True)
    show = car_sub.add_parser("show", help="summary and sketch of a car")
    show.add_argument("car", help="a built-in car or a car file")
    show.add_argument(
        "--out", type=Path, default=Path("railwear-out"), help="folder of the sketch (railwear-out)"
    )
    write = car_sub.add_parser("write", help="write a car as a car file")
    write.add_argument("car", help="a built-in car or a car file")
    write.add_argument("file", type=Path, help="the car file to write (.toml)")
    from railwear import sweep

    sweep.add_arguments(sub.add_parser("sweep", help="parameter studies and Monte Carlo (Dask)"))
    for p in (cyc, demo):
        p.add_argument(
            "--out", type=Path, default=Path("railwear-out"), help="output folder (railwear-out)"
        )
    if argv is None:
        argv = sys.argv[1:]
    if not argv:
        print(
            f"railwear: no command given: running the main job, `railwear cycle` (the "
            f"paper's re-profiling cycle, both cars, 210,000 km; about {CYCLE_MINUTES} "
            "minutes on 2 cores; results in railwear-out/; Ctrl-C stops it, the same "
            "command resumes). `railwear --help` lists the commands.",
            file=sys.stderr,
        )
        argv = ["cycle"]
    args = parser.parse_args(argv)
    if args.command == "sweep":
        return sweep.main(args)
    if args.command == "calibrate":
        return _calibrate(args)
    if args.command == "car":
        try:
            return _car(args)
        except (RailwearError, OSError) as exc:
            return _cli.fail(f"railwear car {args.car_command}", str(exc))
    if args.command == "demo":
        try:
            _contact_demo(args.out)
            _geometry_demo(args.out)
            _drivetrain_demo(args.out)
            _vehicle_demo(args.out)
            return 0
        except RailwearError as exc:
            return _cli.fail("railwear demo", _cli.error_line(exc, {"out": "--out"}))
    return _cycle(args)


def _car(args: argparse.Namespace) -> int:
    """Run ``railwear car show|write``."""
    car = car_model.Car.load(args.car)
    if args.car_command == "write":
        if args.file.suffix != ".toml":
            raise RailwearError(f"{args.file}: a car file ends in .toml")
        print(f"wrote {car.to_file(args.file)}")
        return 0
    lay = car.layout()
    kinds = {k: lay.body_kinds.count(k) for k in dict.fromkeys(lay.body_kinds)}
    types = {t: lay.element_types.count(t) for t in dict.fromkeys(lay.element_types)}
    print(f"{car.name} ({car.source})")
    print(
        f"  {car.dof} degrees of freedom; bodies: "
        + ", ".join(f"{n} {k}" for k, n in kinds.items())
        + "; elements: "
        + ", ".join(f"{n} {t}" for t, n in types.items())
    )
    print(
        f"  mass {sum(lay.body_masses) / 1e3:.2f} t, static wheel load "
        f"{car.static_wheel_load / 1e3:.2f} kN, wheel radius {car.wheel_radius * 1e3:.0f} mm, "
        f"wheelsets at {', '.join(f'{x:+.2f}' for x in car.wheelset_positions)} m, "
        f"{car.drives} drives"
    )
    rows = car.parameter_table()
    print(f"  {len(rows)} parameters:")
    width = max((len(r.name) for r in rows), default=0)
    for r in rows:
        print(f"    {r.name:<{width}} {r.value:<12.6g} {r.unit:<8} {r.source}")
    png = plots.car_layout(car, args.out / f"car-{car.label}.png")
    print(f"  wrote {png}")
    return 0


def _default_scale() -> str:
    """Return the default wear scales as the help shows them."""
    from railwear.config import FIELD_WEAR_SCALES

    return ", ".join(f"{v:g} with {k}" for k, v in FIELD_WEAR_SCALES.items())


def _array(values: npt.NDArray[np.float64] | float) -> npt.NDArray[np.float64]:
    """Return a result of array input, which is an array (not the float of scalar input)."""
    assert isinstance(values, np.ndarray)
    return values


def _contact_demo(out: Path) -> None:
    # Tread contact: the wheel's profile is nearly straight across, so the relative
    # curvatures come from the wheel radius (x) and the rail crown (y).
    A = 1.0 / (2.0 * WHEEL_RADIUS)
    B = 1.0 / (2.0 * RAIL_CROWN_RADIUS)
    h = contact.hertz(A, B, WHEEL_LOAD)
    print(
        "railwear contact demo: wheel r0 = 0.43 m on a 60E1 crown (R300), N = "
        f"{WHEEL_LOAD / 1e3:.1f} kN, mu = {DRY_FRICTION}"
    )
    print(
        f"  Hertz: a = {h.a * 1e3:.3f} mm, b = {h.b * 1e3:.3f} mm, "
        f"p0 = {h.p0 / 1e6:.0f} MPa, approach = {h.approach * 1e6:.1f} um, "
        f"stiffness = {h.stiffness / 1e6:.0f} MN/m"
    )
    k = contact.kalker_coefficients(h.a, h.b)
    print(f"  Kalker: C11 = {k.c11:.3f}, C22 = {k.c22:.3f}, C23 = {k.c23:.3f}")
    print(
        f"  {'xi':>9} {'eta':>9} {'phi 1/m':>8} | {'Fx kN':>8} {'Fy kN':>8} {'Mz N m':>8}"
        f" | fast law Fx, Fy kN"
    )
    for xi, eta, phi in [
        (1e-4, 0, 0),
        (5e-4, 0, 0),
        (2e-3, 0, 0),
        (0, 1e-3, 0),
        (5e-4, 5e-4, 0.1),
        (0, 0, 1.0),
    ]:
        r = contact.fastsim(float(h.a), float(h.b), WHEEL_LOAD, (xi, eta, phi))
        f = contact.creep_forces_fast(h.a, h.b, WHEEL_LOAD, xi, eta, phi)
        print(
            f"  {xi:9.1e} {eta:9.1e} {phi:8.2f} | {r.fx / 1e3:8.2f} {r.fy / 1e3:8.2f} "
            f"{r.mz:8.1f} | {f.fx / 1e3:7.2f} {f.fy / 1e3:7.2f}"
        )

    xis = np.linspace(0.0, 4e-3, 201)
    mu_n = DRY_FRICTION * WHEEL_LOAD
    zeros = np.zeros_like(xis)
    curves = {
        "FASTSIM 40x40, parabolic bound": _array(
            contact.fastsim_batch(h.a, h.b, WHEEL_LOAD, xis, zeros, zeros, nx=40, ny=40).fx
        ),
        "FASTSIM 40x40, elliptic bound": _array(
            contact.fastsim_batch(
                h.a, h.b, WHEEL_LOAD, xis, zeros, zeros, nx=40, ny=40, traction_bound="elliptic"
            ).fx
        ),
        "fast law (FASTSIM table)": _array(
            contact.creep_forces_fast(h.a, h.b, WHEEL_LOAD, xis, zeros, zeros).fx
        ),
        "with spin 0.5 rad/m (FASTSIM)": _array(
            contact.fastsim_batch(h.a, h.b, WHEEL_LOAD, xis, zeros, zeros + 0.5, nx=40, ny=40).fx
        ),
        "Kalker linear theory": _array(-STEEL_SHEAR_MODULUS * h.a * h.b * k.c11 * xis),
    }
    png = plots.creep_force_curves(
        xis,
        curves,
        mu_n,
        out / "creep_force_curves.png",
        title=f"Longitudinal creep force, a/b = {h.a / h.b:.2f}, nu = {STEEL_POISSON}",
    )
    print(f"  wrote {png}")


def _geometry_demo(out: Path) -> None:
    wheel, rail = profiles.load("S1002"), profiles.load("60E1")
    table = geometry.contact_table(wheel, rail)
    print(
        f"contact geometry: {wheel.name} on {rail.name} at 1:40, r0 = "
        f"{geometry.NOMINAL_RADIUS} m, flange back {geometry.FLANGE_BACK_CRH380A} m, gauge "
        f"{geometry.GAUGE} m"
    )
    amps = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]) * 1e-3
    conicity = geometry.equivalent_conicity(table, amps)
    print(
        "  equivalent conicity (EN 15302, Klingel):  "
        + "  ".join(f"{a * 1e3:.0f} mm: {c:.3f}" for a, c in zip(amps, conicity, strict=True))
    )
    flange = np.degrees(table.primary.contact_angle[:, 0]) > 60.0
    if flange.any():
        print(f"  flange contact from y = {table.y[np.argmax(flange)] * 1e3:.2f} mm")
    png = plots.contact_geometry(
        table.y,
        table.rolling_radius_difference,
        table.primary.contact_angle[:, 0],
        table.primary.wheel_y[:, 0],
        out / "contact_geometry.png",
        title=f"{wheel.name} on {rail.name} 1:40",
    )
    print(f"  wrote {png}")


def _drivetrain_demo(out: Path) -> None:
    d = gear.Drivetrain.preset()
    r = gear.simulate_drivetrain(d, duration=0.5)
    tail = r.time >= 0.25
    f_mesh = d.gear.z2 * float(r.omega_wheel[tail].mean()) / (2 * math.pi)
    print(
        f"drive train at 300 km/h: gear {d.gear.z2}/{d.gear.z1}, mesh frequency "
        f"{f_mesh:.0f} Hz, contact ellipse {r.contact_a * 1e3:.2f} x {r.contact_b * 1e3:.2f} mm"
    )
    print(
        f"  mean creep force per wheel {r.creep_force[tail].mean() / 1e3:.2f} kN "
        f"(creepage {r.creepage[tail].mean():.2e}), motor torque "
        f"{r.motor_torque[tail].mean():.0f} N m"
    )
    print(
        f"  gear indices: mesh force {r.mesh_force[tail].mean() / 1e3:.2f} kN, std "
        f"{r.mesh_force[tail].std() / 1e3:.2f} kN; DTE std {r.dte[tail].std() * 1e6:.3f} um; "
        f"contact stress std {r.stress_hertz[tail].std() / 1e6:.1f} MPa, max "
        f"{r.stress_hertz[tail].max() / 1e6:.0f} MPa"
    )
    png = plots.drivetrain_response(
        r.time,
        r.mesh_force,
        r.dte,
        r.stress_hertz,
        f_mesh,
        out / "drivetrain_response.png",
        title="Motor-car drive train at 300 km/h (tangent, no irregularities)",
    )
    print(f"  wrote {png}")


def _cycle(args: argparse.Namespace) -> int:
    from railwear import cycle, results
    from railwear.config import Cycle
    from railwear.store import Store

    prog = "railwear cycle"
    config = Cycle.quick() if args.quick else Cycle.paper()
    mounting = {
        "wheel_profile": args.wheel,
        "track.rail_profile": args.rail,
        "flange_back": args.flange_back,
        "contact_model": args.contact_model,
        "wear.hardness": args.hardness,
        "wear.scale": args.wear_scale,
        "line": args.line,
        "track.irregularity_record": args.irregularities,
    }
    out: Path = args.out
    try:
        calibration = None
        if args.calibration is not None:
            from railwear.calibrate import Calibration

            calibration = Calibration.from_file(args.calibration)
            mounting["wear.scale"] = calibration.wear_scale
        config = config.updated({k: v for k, v in mounting.items() if v is not None})
        config.validate()
        if calibration is not None and calibration.contact_model != config.contact_model:
            raise InvalidArgumentError(
                f"{args.calibration} was fitted on a {calibration.contact_model} run; this "
                f"cycle runs {config.contact_model} contact, which wears its own way: fit "
                "one on such a run (railwear calibrate) or pass --contact-model "
                f"{calibration.contact_model}",
                argument="calibration",
            )
        r = cycle.run_cycle(config, Store(out), workers=args.workers)
        bounds = cycle.run_bounds(config, out, workers=args.workers) if args.band else {}
    except RailwearError as exc:
        return _cli.fail(prog, _cli.error_line(exc, CYCLE_OPTIONS))
    except KeyboardInterrupt:
        store = Store(out)
        steps = store.steps()
        if steps:
            print(
                f"\nrailwear: interrupted after {steps} steps, kept in {store.checkpoint}"
                ": the same command resumes from there",
                file=sys.stderr,
            )
        else:
            print(
                "\nrailwear: interrupted before the first step ended; nothing kept", file=sys.stderr
            )
        return 130
    for png in cycle_plots.cycle_figures(r, out, bounds):
        print(f"wrote {png}")
    summary = results.summary_markdown(r, bounds)
    (out / "summary.md").write_text(summary)
    print(summary)
    print(f"wrote {out / 'cycle.nc'} and {out / 'summary.md'}")
    return 0


def _calibrate(args: argparse.Namespace) -> int:
    from railwear import calibrate, wear_measurements

    try:
        if args.measured == "field":
            measured = wear_measurements.CHINESE_EMU_FIELD
        else:
            measured = wear_measurements.read_measurements(args.measured)
        sim = calibrate.Simulated.from_file(args.results)
        cal = calibrate.fit(sim, measured, per_region=args.per_region, holdout=args.holdout)
    except RailwearError as exc:
        options = {"results": "--results", "per_region": "--per-region", "holdout": "--holdout"}
        return _cli.fail("railwear calibrate", _cli.error_line(exc, options))
    print(cal.report())
    print(f"wrote {cal.to_file(args.out)} (use it with: railwear cycle --calibration {args.out})")
    return 0


def _vehicle_demo(out: Path) -> None:
    case = track.paper_cases()[1].shortened(900.0)
    irr = irregularities.generate_irregularities(
        irregularities.german_high_speed("low"), 2000.0, seed=1
    )
    print(
        f"cars on {case.name}, {case.superelevation * 1e3:.0f} mm cant, "
        "at 300 km/h, German low-interference irregularities:"
    )
    runs = {}
    for kind in ("motor", "unpowered"):
        car = car_model.Car.preset(kind)
        r = vehicle.simulate(car, case, irregularities=irr)
        late = r.position > case.length - 300.0
        fx = r.fx[late][:, :, 0].mean()
        q = r.track_fz.sum(axis=2)
        line = (
            f"  {kind} car ({car.dof} DOF): mean creep force per wheel {fx / 1e3:.2f} kN, "
            f"|creepage| {abs(r.xi[late][:, :, 0]).mean():.1e}, wheel-load std "
            f"{q[late].std(axis=0).mean() / 1e3:.1f} kN"
        )
        if r.gear_statistics["mesh_force_std"].size:
            g = r.gear_statistics
            line += (
                f"; gear: mesh force std {g['mesh_force_std'].mean() / 1e3:.2f} kN, DTE std "
                f"{g['dte_std'].mean() * 1e6:.2f} um, max contact stress "
                f"{g['stress_hertz_max'].max() / 1e6:.0f} MPa"
            )
        print(line)
        outer = 1 if case.direction > 0 else 0
        runs[kind] = (r.position, r.wheelset_lateral()[:, 0], q[:, outer], r.fx[:, outer, 0])
    png = plots.vehicle_runs(runs, out / "vehicle_runs.png", title=f"{case.name}, 300 km/h")
    print(f"  wrote {png}")


if __name__ == "__main__":
    raise SystemExit(main())
