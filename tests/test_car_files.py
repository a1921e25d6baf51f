"""Cars as data: the built-in cars' files, reading and writing car files, their errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from railwear import car_model, config, cycle, geometry, track, vehicle
from railwear.errors import CarFileError, InvalidArgumentError

DATA = Path(__file__).parent / "data"


def test_preset_files_reproduce_the_former_cars_cycle_bit_for_bit() -> None:
    # Reference: the same cycle computed when the cars were Rust code (tests/data/README.md).
    ref = np.load(DATA / "preset_cycle_golden.npz")
    # Hertz contact and its field scale, as the reference was computed.
    cfg = config.Cycle(
        total_distance=2 * 1500e3,
        numerics=config.Numerics(case_length=400.0),
        contact_model="hertz",
    )
    res = cycle.run_cycle(cfg, progress=False, workers=2)
    for car in ("motor", "unpowered"):
        assert np.array_equal(res.profiles[car][-1].y, ref[f"{car}_y"])
        assert np.array_equal(res.profiles[car][-1].z, ref[f"{car}_z"])
        assert np.array_equal(np.array([s.depth for s in res.steps[car]]), ref[f"{car}_depth"])


def test_presets_are_files_with_every_number_sourced() -> None:
    for label, dof, drives in (("unpowered", 50, 0), ("motor", 86, 4)):
        car = car_model.Car.preset(label)
        assert (car.label, car.dof, car.drives) == (label, dof, drives)
        assert Path(car.source).name == f"{label}.toml" and Path(car.source).is_file()
        assert car.wheelset_positions == (10.0, 7.5, -7.5, -10.0)
        assert car.lead == 11.0
        rows = car.parameter_table()
        assert rows and all(len(r.source) > 10 and r.unit is not None for r in rows)
        for r in rows:
            assert np.isfinite(r.value)
            assert r.value > 0 if r.range == "positive" else r.value >= 0, r.name
    # The motor car's drive parameters are not the unpowered car's.
    assert "motor_mass" in car_model.Car.preset("motor").parameters()
    assert "motor_mass" not in car_model.Car.preset("unpowered").parameters()
    with pytest.raises(InvalidArgumentError, match="presets are"):
        car_model.Car.preset("tram")


def test_a_car_written_to_a_file_reads_back_the_same(tmp_path: Path) -> None:
    car = car_model.Car.preset("motor", {"primary_kz": 1.3e6, "carbody_mass": 44e3})
    path = car.to_file(tmp_path / "my-motor-car.toml")
    back = car_model.Car.from_file(path)
    assert back.label == "my-motor-car" and back.overrides == ()
    assert back.parameters() == car.parameters()
    assert back.static_wheel_load == car.static_wheel_load
    runs = [vehicle.simulate(c, length=20.0, output_rate=250.0) for c in (car, back)]
    assert np.array_equal(runs[0].normal_force, runs[1].normal_force)
    assert np.array_equal(runs[0].coordinates, runs[1].coordinates)
    assert car_model.Car.load(path) == back
    assert car_model.Car.load("unpowered") == car_model.Car.preset("unpowered")


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "bad-car.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    ("old", "new", "entry", "field", "message"),
    [
        (
            'kind = "rigid"\nmass = "carbody_mass"',
            'kind = "rigid"\nmas = 3\nmass = "carbody_mass"',
            'body "carbody"',
            "mas",
            "unknown field",
        ),
        (
            'stiffness = "track_stiffness"',
            'stiffness = "84 MN/inch"',
            "track",
            "stiffness",
            "not a unit",
        ),
        ('mass = "carbody_mass"', 'mass = "-carbody_mass"', 'body "carbody"', "mass", "> 0"),
        (
            'k = [0.0, 0.0, "primary_kz"]',
            'k = [0.0, 0.0, "carbody_mass"]',
            'element "primary spring 1 left"',
            "k[2]",
            "the field takes N/m",
        ),
        (
            'wheelset = "wheelset 3"\nrotor',
            'wheelset = "wheelset 9"\nrotor',
            "traction.drives[2]",
            "wheelset",
            "no body `wheelset 9`",
        ),
    ],
)
def test_bad_car_files_name_the_file_entry_and_field(
    tmp_path: Path, old: str, new: str, entry: str, field: str, message: str
) -> None:
    text = car_model.Car.preset("motor").text
    assert old in text
    path = _write(tmp_path, text.replace(old, new, 1))
    with pytest.raises(CarFileError, match=message) as info:
        car_model.Car.from_file(path)
    e = info.value
    assert (e.file, e.entry, e.field) == (str(path), entry, field)
    assert str(path) in str(e) and entry in str(e)


def test_unreadable_files_and_bad_overrides(tmp_path: Path) -> None:
    with pytest.raises(CarFileError, match="cannot read") as info:
        car_model.Car.from_file(tmp_path / "missing.toml")
    assert info.value.entry == "document"
    with pytest.raises(CarFileError, match="not valid TOML"):
        car_model.Car.from_file(_write(tmp_path, "format = 1\nname = [\n"))
    with pytest.raises(CarFileError, match="unknown parameter"):
        car_model.Car.preset("unpowered", {"motor_mass": 600.0})
    with pytest.raises(CarFileError, match="> 0") as info:
        car_model.Car.preset("unpowered", {"wheel_radius": float("nan")})
    assert info.value.entry == 'parameter "wheel_radius"'
    with pytest.raises(InvalidArgumentError, match="must be a number"):
        car_model.Car.preset("unpowered", {"wheel_radius": "big"})  # type: ignore[dict-item]


def test_a_car_file_runs_in_the_cycle(tmp_path: Path) -> None:
    path = car_model.Car.preset("unpowered", {"primary_kz": 1.3e6}).to_file(tmp_path / "mine.toml")
    cfg = config.Cycle(
        cars=(str(path),), total_distance=1500e3, numerics=config.Numerics(case_length=300.0)
    )
    cfg.validate()
    res = cycle.run_cycle(cfg, progress=False, workers=2)
    steps = res.steps[str(path)]
    assert len(steps) == 1 and steps[0].depth.max() > 0
    with pytest.raises(InvalidArgumentError, match="cars"):
        config.Cycle(cars=(str(tmp_path / "nothing.toml"),)).validate()


MANCHESTER = Path(__file__).parent.parent / "examples" / "cars" / "manchester-vehicle-1.toml"


def test_the_manchester_vehicle_of_another_topology_runs_a_curve() -> None:
    car = car_model.Car.from_file(MANCHESTER)
    assert (car.dof, car.drives, car.body_kinds.count("axle_box")) == (42, 0, 0)
    # 44,482 kg over 8 wheels: the benchmark's masses (its source S1).
    assert car.static_wheel_load == pytest.approx(44_482 * 9.81 / 8, rel=1e-12)
    case = track.TrackCase("R1200", 1200.0, 0.150, 100.0, 300.0, tangent_length=100.0)
    r = vehicle.simulate(car, case, speed=160 / 3.6, flange_back=geometry.FLANGE_BACK_S1002)
    late = r.position > case.length - 150.0
    q = r.track_fz[late].sum(axis=2).mean(axis=0)
    y = r.track_fy[late].sum(axis=2).mean(axis=0)
    # Steady curving, in the canted track plane: the wheel loads carry gravity's and the
    # centripetal acceleration's normal parts, the lateral forces their in-plane balance
    # (160 km/h on R 1200 m with 150 mm cant over the 1.5 m rail spacing).
    total, sin = 44_482.0, 0.150 / 1.5
    cos, centripetal = np.sqrt(1 - sin**2), (160 / 3.6) ** 2 / 1200.0
    assert q.sum() == pytest.approx(total * (9.81 * cos + centripetal * sin), rel=0.01)
    assert y.sum() == pytest.approx(total * (centripetal * cos - 9.81 * sin), rel=0.03)
    # Outer (right, a left curve) wheels loaded more than the inner ones.
    assert (q[1::2] > q[0::2]).all()


def test_the_manchester_vehicle_runs_a_cycle() -> None:
    cfg = config.Cycle(
        cars=(str(MANCHESTER),),
        speed=160 / 3.6,
        flange_back=geometry.FLANGE_BACK_S1002,
        total_distance=1500e3,
        numerics=config.Numerics(case_length=300.0),
    )
    res = cycle.run_cycle(cfg, progress=False, workers=2)
    depth = res.steps[str(MANCHESTER)][0].depth
    assert np.isfinite(depth).all() and depth.max() > 0


def test_car_show_and_write_on_the_command_line(tmp_path: Path, capsys) -> None:
    from railwear.__main__ import main

    assert main(["car", "write", "unpowered", str(tmp_path / "mine.toml")]) == 0
    assert main(["car", "show", str(tmp_path / "mine.toml"), "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "50 degrees of freedom" in out and "carbody_mass" in out
    assert (tmp_path / "car-mine.png").stat().st_size > 10_000
    assert main(["car", "show", "tram"]) == 2
    assert "unknown car 'tram'" in capsys.readouterr().err
    assert main(["car", "write", "motor", str(tmp_path / "mine.txt")]) == 2
