"""The Manchester benchmark vehicle 1 (examples/cars) on two curves.

Wheelset lateral displacements and wheel forces in steady curving (VALIDATION.md, "The
Manchester vehicle").

Run: python docs/manchester_curves.py (about 20 s).
"""

from pathlib import Path

from railwear import car_model, geometry, track, vehicle

car = car_model.Car.from_file(
    Path(__file__).parents[1] / "examples" / "cars" / "manchester-vehicle-1.toml"
)
for R, h, v_kmh, trans in ((1200.0, 0.150, 160, 100.0), (400.0, 0.100, 60, 60.0)):
    case = track.TrackCase(f"R{R:.0f}", R, h, trans, 250.0, tangent_length=80.0)
    r = vehicle.simulate(car, case, speed=v_kmh / 3.6, flange_back=geometry.FLANGE_BACK_S1002)
    late = r.position > case.length - 100
    y = r.wheelset_lateral()[late].mean(axis=0) * 1e3
    fx = r.track_fx[late].sum(axis=2).mean(axis=0) / 1e3
    fy = r.track_fy[late].sum(axis=2).mean(axis=0) / 1e3
    fz = r.track_fz[late].sum(axis=2).mean(axis=0) / 1e3
    print(
        f"R {R:.0f} m, {h * 1e3:.0f} mm cant, {v_kmh} km/h, left curve, S1002/60E1 1:40, "
        "flange back 1360 mm"
    )
    print("  wheelset lateral mm:", " ".join(f"{v:+.1f}" for v in y))
    for name, a in (("X", fx), ("Y", fy), ("Q", fz)):
        print(
            f"  {name} kN (L,R per wheelset):",
            " ".join(f"{a[2 * i]:+.1f}/{a[2 * i + 1]:+.1f}" for i in range(4)),
        )
