"""The step-size measurements behind issue 15's figures (BENCHMARKS.md, VALIDATION.md).

``python docs/convergence.py car-step [DT ...]``: the first mileage step of the default
cycle with the cars' RK4 step changed (default 1e-4 2e-4 4e-4 6e-4 8e-4 s), each car's
step depth, contact energy and gear indices against the first DT; about a minute per DT
on 2 cores.

``python docs/convergence.py car-step --car unpowered [DT ...]``: the same for one car,
the other at its default step.

``python docs/convergence.py statistics CAR [DT ...]``: CAR on the cycle's R 7000 m case at
each DT (default 1e-4 4e-4 6.7e-4 8e-4 s): the largest change of each wheel's load and
lateral-force standard deviation, mean creepages and each wheelset's lateral
displacement against the first DT.

``python docs/convergence.py stability CAR CYCLE_NC [DT ...]``: CAR (motor or unpowered)
on every case with the new wheel and with the wheel worn to the end of the cycle in
CYCLE_NC, at each DT (default 8e-4 9e-4 1e-3 s): which runs diverge.

``python docs/convergence.py cycle OUT [--step-km KM] [--max-step-um UM] [--rate HZ]
[--car CAR] [--dt DT]``: a full cycle with the mileage step, a depth limit per step, the
sampling rate, the cars (one only) or the car step changed, into the folder OUT (the
default cycle takes about 13 minutes).

``python docs/convergence.py compare REF_NC NC [NC ...]``: each cycle's final depth profile
against REF_NC's (L2 and largest difference relative to the reference, the largest
depth), the motor car's excess, and the last step's gear indices and contact energy.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from railwear import car_model, config, cycle, profiles, results, vehicle
from railwear.errors import RailwearError

GEAR = ("mesh_force_std", "dte_std", "stress_std", "stress_max")


def _with_dt(dt: float, kind: str | None = None) -> None:
    """Make the ``vehicle.simulate`` calls of this process use the car step ``dt``.

    Every car's, or only the car ``kind``'s (the other at its default).
    """

    def simulate(car: car_model.Car, *args: object, **kwargs: object) -> vehicle.VehicleResult:
        if kind is None or car.label == kind:
            kwargs["dt"] = dt
        return _SIMULATE(car, *args, **kwargs)  # type: ignore[arg-type]

    vehicle.simulate = simulate


_SIMULATE = vehicle.simulate


def car_step(dts: list[float], kind: str | None) -> None:
    """Print the first step's results at each car step against the first."""
    first: dict[str, results.StepResult] = {}
    cars = ("motor", "unpowered") if kind is None else (kind,)
    for dt in dts:
        _with_dt(dt, kind)
        r = cycle.run_cycle(config.Cycle(total_distance=1500e3, cars=cars), None, progress=False)
        for car in r.config.cars:
            s = r.steps[car][0]
            ref = first.setdefault(car, s)
            l2 = np.linalg.norm(s.depth - ref.depth) / np.linalg.norm(ref.depth)
            deepest = s.depth.max() / ref.depth.max() - 1
            energy = s.energy.mean() / ref.energy.mean() - 1
            gear = " ".join(
                f"{k} {100 * (np.mean(v) / np.mean(ref.gear[k]) - 1):+.2f} %"
                for k, v in s.gear.items()
            )
            print(
                f"dt {dt:g} s, {car}: depth L2 {100 * l2:.2f} %, largest {100 * deepest:+.2f} %, "
                f"energy {100 * energy:+.2f} % {gear}",
                flush=True,
            )


def statistics(kind: str, dts: list[float]) -> None:
    """Print the run statistics of the cycle's R 7000 m case at each car step.

    Against the first step: wheel-load and lateral-force standard deviations, mean
    creepages, wheelset lateral displacement (the worst wheel or wheelset of each).
    """
    cfg = config.Cycle()
    case = next(c for c in cfg.cases() if c.name == "R7000")
    wheel, rail = profiles.load(cfg.wheel_profile), profiles.load(cfg.track.rail_profile)
    first: dict[str, np.ndarray] = {}
    for dt in dts:
        _with_dt(dt)
        r = cycle.simulate_case(cfg, car_model.Car.preset(kind), case, wheel, rail)
        late = r.position > 100.0
        stats = {
            "wheel-load std": r.track_fz.sum(axis=2)[late].std(axis=0),
            "lateral-force std": r.track_fy.sum(axis=2)[late].std(axis=0),
            "mean |xi|": np.abs(r.xi[late][:, :, 0]).mean(axis=0),
            "mean |eta|": np.abs(r.eta[late][:, :, 0]).mean(axis=0),
            "wheelset y std": r.wheelset_lateral()[late].std(axis=0),
        }
        parts = []
        for name, v in stats.items():
            ref = first.setdefault(name, v)
            parts.append(f"{name} {100 * np.abs(v / ref - 1).max():.2f} %")
        print(f"dt {dt:g} s ({r.time_step:g} taken), {kind}: " + ", ".join(parts), flush=True)


def stability(car: str, path: str, dts: list[float]) -> None:
    """Print which cases diverge at each car step, new and worn wheel."""
    d = results.read(path)
    i = d["cars"].index(car)
    z = d["profile_z"][i][np.isfinite(d["mileage"][i])][-1]
    ok = np.isfinite(z)
    wheels = {
        "new": profiles.load("LMA"),
        "worn": profiles.Profile(d["y"][ok], z[ok], "wheel", "worn"),
    }
    cfg = config.Cycle()
    rail = profiles.load("60E1")
    for dt in dts:
        _with_dt(dt)
        for name, wheel in wheels.items():
            for case in cfg.cases():
                try:
                    cycle.simulate_case(cfg, car_model.Car.preset(car), case, wheel, rail)
                    verdict = "runs"
                except RailwearError as exc:
                    verdict = f"diverges: {str(exc)[:100]}"
                print(f"dt {dt:g} s, {name} wheel, {case.name}: {verdict}", flush=True)


def full_cycle(
    out: str,
    step_km: float,
    max_step_um: float | None,
    rate: float,
    kind: str | None,
    dt: float | None,
) -> None:
    """Run a full cycle with the step rule, sampling rate, cars and car step given."""
    if dt is not None:
        _with_dt(dt, kind)
    cfg = config.Cycle(
        cars=("motor", "unpowered") if kind is None else (kind,),
        numerics=config.Numerics(
            step_distance=step_km * 1e3,
            max_step_depth=None if max_step_um is None else max_step_um * 1e-6,
            output_rate=rate,
        ),
    )
    t = time.perf_counter()
    r = cycle.run_cycle(cfg, out)
    steps = len(next(iter(r.steps.values())))
    print(f"{out}: {steps} steps, {time.perf_counter() - t:.0f} s, {r.status}")


def compare(ref_path: str, paths: list[str]) -> None:
    """Print each result file's final depths and indices against the reference's."""
    ref = results.read(ref_path)

    def excess(r: dict[str, np.ndarray]) -> float:
        return 100 * (r["wear_depth"][0, -1].max() / r["wear_depth"][1, -1].max() - 1)

    for path in paths:
        c = results.read(path)
        print(f"{path} ({c['mileage'].shape[1] - 1} steps) against {ref_path}:")
        for i, car in enumerate(c["car"]):
            if car not in list(ref["car"]):
                continue
            j = list(ref["car"]).index(car)
            dr, dc = ref["wear_depth"][j, -1], c["wear_depth"][i, -1]
            l2 = np.linalg.norm(dc - dr) / np.linalg.norm(dr)
            worst = np.abs(dc - dr).max() / dr.max()
            energy = c["contact_energy"][i, -1].mean() / ref["contact_energy"][j, -1].mean() - 1
            print(
                f"  {car}: L2 {100 * l2:.2f} %, largest difference {100 * worst:.2f} %, largest "
                f"depth {dc.max() * 1e3:.4f} mm ({100 * (dc.max() / dr.max() - 1):+.2f} %), "
                f"last contact energy {100 * energy:+.2f} %"
            )
        if len(c["car"]) < 2 or len(ref["car"]) < 2:
            continue
        gear = ", ".join(
            f"{k} {100 * (c['gear_' + k][-1].mean() / ref['gear_' + k][-1].mean() - 1):+.2f} %"
            for k in GEAR
        )
        print(f"  motor car deeper by {excess(c):.1f} % ({excess(ref):.1f} %); last gear: {gear}")


def main() -> None:
    """Parse the command line and run the measurement it names."""
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = p.add_subparsers(dest="what", required=True)
    a = sub.add_parser("car-step")
    a.add_argument("dt", nargs="*", type=float, default=[1e-4, 2e-4, 4e-4, 6e-4, 8e-4])
    a.add_argument("--car", choices=["motor", "unpowered"])
    a = sub.add_parser("statistics")
    a.add_argument("car", choices=["motor", "unpowered"])
    a.add_argument("dt", nargs="*", type=float, default=[1e-4, 4e-4, 2e-3 / 3, 8e-4])
    a = sub.add_parser("stability")
    a.add_argument("car", choices=["motor", "unpowered"])
    a.add_argument("cycle_nc")
    a.add_argument("dt", nargs="*", type=float, default=[8e-4, 9e-4, 1e-3])
    a = sub.add_parser("cycle")
    a.add_argument("out")
    a.add_argument("--step-km", type=float, default=1500.0)
    a.add_argument("--max-step-um", type=float)
    a.add_argument("--rate", type=float, default=250.0)
    a.add_argument("--car", choices=["motor", "unpowered"], help="this car only")
    a.add_argument("--dt", type=float, help="the car step (of --car's car if given)")
    a = sub.add_parser("compare")
    a.add_argument("ref")
    a.add_argument("others", nargs="+")
    args = p.parse_args()
    if args.what == "car-step":
        car_step(args.dt, args.car)
    elif args.what == "statistics":
        statistics(args.car, args.dt)
    elif args.what == "stability":
        stability(args.car, args.cycle_nc, args.dt)
    elif args.what == "cycle":
        full_cycle(args.out, args.step_km, args.max_step_um, args.rate, args.car, args.dt)
    else:
        compare(args.ref, args.others)


if __name__ == "__main__":
    main()
