"""The measurements behind VALIDATION.md's "What differs and why" for the default cycle.

Run after ``railwear cycle`` (it reads ``railwear-out/cycle.nc`` for the worn profiles):

    python docs/cycle_reasons.py [railwear-out/cycle.nc]

1. The first step's wear with parts of the excitation switched off: the traction, the
   irregularities, both.
2. The gear indices of the motor car on tangent track with the new and the worn wheel,
   with and without irregularities.
3. The make-up of the contact patch energy on the R 3000 m case, new against worn.
4. The ripple of the accumulated tread wear (tread_wear.png): its size, whether the first
   step's ripple follows the irregularity realisation (sampling noise) or stays with
   another seed, and how it follows where the new profiles' contact dwells.

About five minutes on 2 cores.
"""

from __future__ import annotations

import sys
from dataclasses import replace

import numpy as np

from railwear import (
    car_model,
    config,
    cycle,
    geometry,
    irregularities,
    profiles,
    results,
    track,
    vehicle,
)

CFG = config.Cycle()


def worn_wheel(path: str, car: str) -> profiles.Profile:
    """Return the car's wheel profile at the end of the cycle in ``path``."""
    d = results.read(path)
    i = d["cars"].index(car)
    done = np.isfinite(d["mileage"][i])
    z = d["profile_z"][i][done][-1]
    ok = np.isfinite(z)
    return profiles.Profile(d["y"][ok], z[ok], "wheel", f"{car} worn")


def first_step() -> None:
    """Print the first step's largest depth with parts of the excitation off."""
    no_traction = {"motor": {"running_resistance_300": 1.0}}
    base = replace(CFG, total_distance=CFG.numerics.step_distance)
    variants = {
        "default": base,
        "motor car without traction": replace(base, cars=("motor",), car_parameters=no_traction),
        "without irregularities": base.updated({"track.irregularity_scale": 0.0}),
        "motor car without either": base.updated(
            {"cars": ("motor",), "track.irregularity_scale": 0.0, "car_parameters": no_traction}
        ),
    }
    print("1. The first step's largest depth (um):")
    for name, cfg in variants.items():
        r = cycle.run_cycle(cfg, None, progress=False)
        depths = ", ".join(f"{c} {r.steps[c][0].depth.max() * 1e6:.1f}" for c in cfg.cars)
        print(f"   {name}: {depths}")


def _drive(wheel: profiles.Profile, case: track.TrackCase, scale: float) -> vehicle.VehicleResult:
    spectrum = config.SPECTRA[CFG.track.spectrum]()
    irr = irregularities.generate_irregularities(spectrum, case.length + 200.0, seed=CFG.track.seed)
    return vehicle.simulate(
        car_model.Car.preset("motor"),
        case,
        wheel,
        profiles.load(CFG.track.rail_profile),
        speed=CFG.speed,
        irregularities=irr.scaled(scale),
        output_rate=500.0,
        flange_back=CFG.flange_back,
        drive_step=CFG.numerics.drive_step,
        contact_model=CFG.contact_model,  # type: ignore[arg-type]  # a valid name
    )


def gear(path: str) -> None:
    """Print the motor car's gear indices on tangent, new and worn, with and without track."""
    print("2. The motor car on 2 km of tangent: mesh-force std, DTE std, creep-force std")
    tangent = track.TrackCase.tangent(2000.0)
    for name, wheel in (
        ("new", profiles.load(CFG.wheel_profile)),
        ("worn", worn_wheel(path, "motor")),
    ):
        for scale in (CFG.track.irregularity_scale, 0.0):
            r = _drive(wheel, tangent, scale)
            keep = r.position > car_model.Car.preset("motor").lead + vehicle.IRREGULARITY_FADE
            g = r.gear_statistics
            fx = r.fx[keep].sum(axis=2).std(axis=0).mean()
            print(
                f"   {name}, irregularities x {scale:g}: {g['mesh_force_std'].mean():.0f} N, "
                f"{g['dte_std'].mean() * 1e6:.3f} um, {fx:.0f} N"
            )


def r3000(path: str) -> None:
    """Print the leading wheelset's creep work on the R 3000 m curve, new and worn."""
    print("3. R 3000 m, motor car, leading wheelset on the curve (N per wheelset)")
    case = CFG.cases()[0]
    for name, wheel in (
        ("new", profiles.load(CFG.wheel_profile)),
        ("worn", worn_wheel(path, "motor")),
    ):
        r = _drive(wheel, case, CFG.track.irregularity_scale)
        curve = r.position > case.tangent_length + case.transition_length + 50.0
        lead = slice(0, 2)
        parts = [
            np.abs(f * c)[curve][:, lead].sum(axis=(1, 2)).mean()
            for f, c in ((r.fx, r.xi), (r.fy, r.eta), (r.mz, r.phi))
        ]
        y = r.wheelset_lateral()[curve][:, 0].mean()
        t = geometry.contact_table(
            wheel, profiles.load(CFG.track.rail_profile), flange_back=CFG.flange_back
        )
        drr = np.interp(y, t.y, t.rolling_radius_difference)
        print(
            f"   {name}: longitudinal {parts[0]:.1f}, lateral {parts[1]:.1f}, spin {parts[2]:.1f}; "
            f"wheelset {y * 1e3:.2f} mm, rolling-radius difference {drr * 1e3:.3f} mm"
        )


def _ripple(depth: np.ndarray, ds: float) -> np.ndarray:
    """Return the part of ``depth`` below 5 mm wavelength, on the core of the wear band.

    The core (depth above half its largest) leaves out the band's steep flanks, where
    any high-pass filter leaves a residual that is not a ripple.
    """
    core = depth > 0.5 * depth.max()
    return (depth - cycle._smoothed(depth, ds, 0.005))[core]


def _contact_density(grid: np.ndarray) -> np.ndarray:
    """Return where the new profile pair's rigid contact dwells on the wheel (per cell)."""
    wheel = profiles.load(CFG.wheel_profile)
    t = geometry.contact_table(
        wheel, profiles.load(CFG.track.rail_profile), flange_back=CFG.flange_back
    )
    s = np.interp(t.primary.wheel_y[:, 0], wheel.y, wheel.arc_length)
    ds = grid[1] - grid[0]
    counts, _ = np.histogram(s, bins=np.append(grid, grid[-1] + ds) - ds / 2)
    counts = counts.astype(float)
    return counts - np.convolve(counts, np.ones(21) / 21, "same")


def ripple(path: str) -> None:
    """Print the ripple of the tread wear, its seed dependence and where it comes from."""
    print("4. Ripple of the tread wear (below 5 mm wavelength, on the core of the band)")
    d = results.read(path)
    s = d["s"]
    ds = float(s[1] - s[0])
    for i, car in enumerate(d["cars"]):
        for step in (20, int(np.isfinite(d["mileage"][i]).sum()) - 1):
            depth = d["wear_depth"][i][step]
            rip = _ripple(depth, ds)
            print(
                f"   {car}, {d['mileage'][i][step] / 1e6:.0f}e3 km: rms {rip.std() * 1e6:.1f} um, "
                f"range {np.ptp(rip) * 1e6:.1f} um on a depth of {depth.max() * 1e6:.0f} um"
            )
    one = replace(CFG, total_distance=CFG.numerics.step_distance)
    seeds = (1, 2, 3)
    steps = {
        k: cycle.run_cycle(one.updated({"track.seed": k}), None, progress=False) for k in seeds
    }
    density = _contact_density(s)
    for car in CFG.cars:
        depths = [steps[k].steps[car][0].depth for k in seeds]
        rips = [_ripple(x, ds) for x in depths]
        n = min(r.size for r in rips)
        corr = [float(np.corrcoef(rips[0][:n], r[:n])[0, 1]) for r in rips[1:]]
        core = depths[0] > 0.5 * depths[0].max()
        geo = float(np.corrcoef(rips[0], density[core])[0, 1])
        print(
            f"   {car}, first step: rms {rips[0].std() / depths[0].max() * 100:.1f} % of the "
            f"step's depth; correlation with seeds 2 and 3: "
            + ", ".join(f"{c:+.2f}" for c in corr)
            + f"; with the new pair's contact density: {geo:+.2f}"
        )


if __name__ == "__main__":
    results_file = sys.argv[1] if len(sys.argv) > 1 else "railwear-out/cycle.nc"
    first_step()
    gear(results_file)
    r3000(results_file)
    ripple(results_file)
