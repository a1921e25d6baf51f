"""The re-profiling cycle's mechanics: steps, checkpoint and resume, results file."""

import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from railwear import config, cycle, irregularities, results, store, track
from railwear.errors import InvalidArgumentError

# One car, two steps of 1500 km on the paper's cases cut to their transitions plus 100 m;
# Hertz contact (the cycle's mechanics do not depend on the contact model, and a checkpoint
# written before the model was a choice is a Hertz run).
SMALL = config.Cycle(
    cars=("unpowered",),
    total_distance=2 * 1500e3,
    numerics=config.Numerics(case_length=200.0),
    contact_model="hertz",
)


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("full")
    with ThreadPoolExecutor(2) as pool:
        r = cycle.run_cycle(SMALL, out, executor=pool, progress=False)
    return r, out


def test_steps_wear_the_profile_and_wear_grows(uninterrupted):
    r, _ = uninterrupted
    assert r.mileage["unpowered"] == [0.0, 1500e3, 3000e3]
    total = r.total_depth("unpowered")
    assert total.shape == (2, r.grid.size) and total[0].max() > 0
    # The wear sits on the tread (arc length of S1002 from its flange back: the taping
    # line is about 104 mm along).
    peak = r.grid[np.argmax(total[0])]
    assert 0.07 < peak < 0.13
    p0, p1 = r.profiles["unpowered"][:2]
    assert p1.z_at(0.0) < p0.z_at(0.0)


def test_results_file_holds_the_cycle(uninterrupted):
    r, out = uninterrupted
    f = results.read(out / "cycle.nc")
    assert f["cars"] == ["unpowered"]
    assert len(f["cases"]) == 6
    np.testing.assert_allclose(f["wear_depth"][0, 1:], r.total_depth("unpowered"))
    np.testing.assert_allclose(f["mileage"][0], r.mileage["unpowered"])
    assert f["configuration"]["numerics"]["step_distance"] == SMALL.numerics.step_distance
    assert "railwear" in f["software"]
    assert np.isfinite(f["contact_energy"][0, 1:]).all()
    assert f["car_parameters"]["unpowered"]["carbody_mass"] == 43_862.5


def test_resume_after_an_interruption_equals_the_uninterrupted_run(uninterrupted, tmp_path):
    full, _ = uninterrupted
    with ThreadPoolExecutor(2) as pool:
        cycle.run_cycle(SMALL, tmp_path, executor=pool, progress=False, max_new_steps=1)
        resumed = cycle.run_cycle(SMALL, tmp_path, executor=pool, progress=False)
    np.testing.assert_array_equal(resumed.total_depth("unpowered"), full.total_depth("unpowered"))
    np.testing.assert_array_equal(
        resumed.profiles["unpowered"][-1].z, full.profiles["unpowered"][-1].z
    )


def test_resume_after_a_kill(uninterrupted, tmp_path):
    full, _ = uninterrupted
    script = (
        "from railwear import config, cycle\n"
        f"cfg = config.Cycle(cars=('unpowered',), total_distance={SMALL.total_distance},"
        f" numerics=config.Numerics(case_length={SMALL.numerics.case_length}),"
        f" contact_model={SMALL.contact_model!r})\n"
        f"cycle.run_cycle(cfg, r'{tmp_path}', progress=False)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", script])
    deadline = time.monotonic() + 300
    while store.Store(tmp_path).steps() < 1:
        assert proc.poll() is None, "the run ended before its first checkpoint"
        assert time.monotonic() < deadline
        time.sleep(0.2)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    with ThreadPoolExecutor(2) as pool:
        resumed = cycle.run_cycle(SMALL, tmp_path, executor=pool, progress=False)
    np.testing.assert_array_equal(resumed.total_depth("unpowered"), full.total_depth("unpowered"))


def test_a_depth_limited_step_keeps_both_cars_at_one_mileage():
    # Steps of at most 6000 km, cut so that the faster-wearing car's deepest point wears
    # 10 um a step: both cars take the same, shorter steps.
    cfg = config.Cycle(
        total_distance=6000e3,
        numerics=config.Numerics(step_distance=6000e3, max_step_depth=10e-6, case_length=200.0),
    )
    r = cycle.run_cycle(cfg, progress=False, max_new_steps=2)
    assert r.mileage["motor"] == r.mileage["unpowered"]
    steps = np.diff(r.mileage["motor"])
    assert len(steps) == 2 and (steps < 6000e3).all() and (steps > cycle.MIN_STEP).all()
    for k in range(2):
        deepest = max(float(r.steps[car][k].depth.max()) for car in cfg.cars)
        assert deepest == pytest.approx(10e-6, rel=1e-9)
    # The motor car wears faster: its depth sets the step, the unpowered car's is smaller.
    assert r.steps["unpowered"][0].depth.max() < r.steps["motor"][0].depth.max()


def test_the_checkpoint_appends_each_step_and_never_rewrites_one(tmp_path):
    with ThreadPoolExecutor(2) as pool:
        cycle.run_cycle(SMALL, tmp_path, executor=pool, progress=False, max_new_steps=1)
        first = tmp_path / store.CHECKPOINT / "step-00001.npz"
        stamp = first.stat()
        partial = results.read(tmp_path / "cycle.nc")
        assert partial["stopped"].startswith("incomplete: 1500 of 3000 km")
        r = cycle.run_cycle(SMALL, tmp_path, executor=pool, progress=False)
    assert r.status == "completed"
    assert sorted(p.name for p in (tmp_path / store.CHECKPOINT).iterdir()) == [
        "config.json",
        "step-00001.npz",
        "step-00002.npz",
    ]
    again = first.stat()
    assert (again.st_ino, again.st_mtime_ns, again.st_size) == (
        stamp.st_ino,
        stamp.st_mtime_ns,
        stamp.st_size,
    )
    assert results.read(tmp_path / "cycle.nc")["stopped"] == "completed"


def test_the_results_file_opens_in_xarray_by_car_and_case(uninterrupted):
    xr = pytest.importorskip("xarray")
    r, out = uninterrupted
    with xr.open_dataset(out / "cycle.nc") as ds:
        assert ds.attrs["Conventions"].startswith("CF-")
        # Shortened cases carry their length in the name: "R3000 (480 m)".
        name = next(c for c in r.cases if c.startswith("R3000"))
        energy = ds["contact_energy"].sel(car="unpowered", case=name)
        assert energy.dims == ("step",)
        assert float(energy.isel(step=-1)) == pytest.approx(
            r.steps["unpowered"][-1].energy[r.cases.index(name)]
        )
        assert list(ds["bound"].values) == ["lower", "upper"]
        assert list(ds["region"].values) == ["K1", "K2", "K3", "K4"]
        assert list(ds["step"].values) == [0, 1, 2]
        for dim in ds.dims:
            if not str(dim).endswith("_strlen"):
                assert dim in ds.coords, dim
        for name, v in ds.data_vars.items():
            assert v.attrs.get("units"), name
            assert v.attrs.get("long_name") and "_" not in v.attrs["long_name"], name
        depth = ds["max_depth"].sel(car="unpowered")
        assert float(depth[-1]) == pytest.approx(float(r.total_depth("unpowered")[-1].max()))


def test_a_checkpoint_of_another_configuration_is_refused(uninterrupted):
    _, out = uninterrupted
    other = config.Cycle(
        cars=("unpowered",), total_distance=3 * 1500e3, numerics=config.Numerics(case_length=200.0)
    )
    with pytest.raises(InvalidArgumentError) as info:
        cycle.run_cycle(other, out, executor=ThreadPoolExecutor(1), progress=False)
    assert info.value.argument == "out"


def test_bad_configuration_names_the_field():
    for bad, name in [
        (config.Cycle(numerics=config.Numerics(step_distance=-1.0)), "numerics.step_distance"),
        (config.Cycle(numerics=config.Numerics(max_step_depth=0.04)), "numerics.max_step_depth"),
        (config.Cycle(numerics=config.Numerics(max_step_depth=-1e-6)), "numerics.max_step_depth"),
        (config.Cycle(cars=("tram",)), "cars"),
        (config.Cycle(track=config.Track(spectrum="moon")), "track.spectrum"),
        (config.Cycle(wear=config.WearModel(coefficients="guess")), "wear.coefficients"),
        (config.Cycle(track=config.Track(irregularity_scale=-1.0)), "track.irregularity_scale"),
        (
            config.Cycle(track=config.Track(irregularity_scale=float("nan"))),
            "track.irregularity_scale",
        ),
        (config.Cycle(track=config.Track(friction=0.0)), "track.friction"),
        (config.Cycle(wear=config.WearModel(law="guess")), "wear.law"),
        (config.Cycle(car_parameters={"motor": {"yaw_damper": 1.0}}), "car_parameters"),
        (config.Cycle(car_parameters={"motor": {"wheel_radius": -1.0}}), "car_parameters"),
        (config.Cycle(car_parameters={"tram": {}}), "car_parameters"),
        (config.Cycle(car_parameters={"motor": 3.0}), "car_parameters"),  # type: ignore[dict-item]
    ]:
        with pytest.raises(InvalidArgumentError) as info:
            bad.validate()
        assert info.value.argument == name


def test_the_band_is_written_to_the_results_file(uninterrupted):
    r, out = uninterrupted
    band = r.total_band("unpowered")
    assert band.shape == (2, 2, r.grid.size)
    f = results.read(out / "cycle.nc")
    np.testing.assert_allclose(f["max_depth_band"][0, 1:], band.max(axis=2))
    np.testing.assert_allclose(
        f["region_depth"][0, 1:], np.cumsum([s.region_depth for s in r.steps["unpowered"]], 0)
    )


def test_first_step_band_equals_a_run_with_the_bound_coefficients(uninterrupted):
    r, _ = uninterrupted
    with ThreadPoolExecutor(2) as pool:
        for i, name in enumerate(("lower", "upper")):
            cfg = config.Cycle(
                cars=("unpowered",),
                total_distance=1500e3,
                numerics=config.Numerics(case_length=200.0),
                wear=config.WearModel(coefficients=name),
                contact_model=SMALL.contact_model,
            )
            other = cycle.run_cycle(cfg, None, executor=pool, progress=False)
            np.testing.assert_allclose(
                other.total_depth("unpowered")[0], r.total_band("unpowered")[0, i], rtol=1e-9
            )


def test_the_motor_car_wears_deeper_than_the_unpowered_car():
    # The paper's preset on cases cut to 400 m, one step: the traction creepage adds to
    # the curving and irregularity creepages of the motor car (paper Sec. 3.1).
    cfg = config.Cycle(total_distance=1500e3, numerics=config.Numerics(case_length=400.0))
    with ThreadPoolExecutor(2) as pool:
        r = cycle.run_cycle(cfg, None, executor=pool, progress=False)
    motor, unpowered = (float(r.total_depth(c)[-1].max()) for c in ("motor", "unpowered"))
    assert motor > 1.1 * unpowered > 0
    # The paper's Fig. 8: the contact patch energy of the leading wheelset highest on the
    # R 3000 m case, and higher for the motor car on every case.
    e = {c: r.steps[c][0].energy for c in ("motor", "unpowered")}
    for c in e:
        assert np.argmax(e[c]) == 0 and r.cases[0].startswith("R3000")
    assert np.all(e["motor"] > e["unpowered"])


def test_the_t_gamma_law_runs_the_cycle_without_a_band(tmp_path):
    cfg = config.Cycle(
        cars=("unpowered",),
        total_distance=1500e3,
        numerics=config.Numerics(case_length=200.0),
        wear=config.WearModel(law="t-gamma"),
    )
    with ThreadPoolExecutor(2) as pool:
        r = cycle.run_cycle(cfg, tmp_path, executor=pool, progress=False)
        again = cycle.run_cycle(cfg, tmp_path, executor=pool, progress=False)
    depth = r.total_depth("unpowered")
    assert depth.shape == (1, r.grid.size) and depth.max() > 0
    assert r.total_band("unpowered").size == 0
    np.testing.assert_array_equal(again.total_depth("unpowered"), depth)


def test_a_cycle_stops_with_a_report_when_the_flange_leaves_its_limits():
    # Jendel's coefficients as published wear the tread about 40 times faster than the
    # field calibration; in steps of 100,000 km the tread sinks by centimetres and the
    # flange height passes EN 15313's 36 mm.
    cfg = config.Cycle(
        cars=("unpowered",),
        total_distance=1e9,
        numerics=config.Numerics(step_distance=1e8, case_length=200.0),
        wear=config.WearModel(scale=1.0),
    )
    with ThreadPoolExecutor(2) as pool:
        r = cycle.run_cycle(cfg, None, executor=pool, progress=False)
    assert r.stopped.startswith("unpowered car at ")
    assert "Sh" in r.stopped or "invalid" in r.stopped
    assert r.mileage["unpowered"][-1] < cfg.total_distance


def test_an_unguarded_script_runs_and_a_spawned_pool_says_why_it_fails(tmp_path):
    # The default pool is threads: a script without a main guard just runs. A spawning
    # process pool passed in imports the script again in each worker, which then fails
    # before it starts; the run says why instead of a bare BrokenProcessPool.
    head = (
        "import multiprocessing\n"
        "from concurrent.futures import ProcessPoolExecutor\n"
        "from railwear import config, cycle\n"
        "from railwear.errors import WorkerError\n"
        "cfg = config.Cycle(cars=('unpowered',), total_distance=1500e3,"
        " numerics=config.Numerics(case_length=200.0))\n"
    )
    runs = {
        "threads": "r = cycle.run_cycle(cfg, None, progress=False)\nprint(r.status)\n",
        "spawn": (
            "pool = ProcessPoolExecutor(1, mp_context=multiprocessing.get_context('spawn'))\n"
            "try:\n"
            "    cycle.run_cycle(cfg, None, executor=pool, progress=False)\n"
            "except WorkerError as exc:\n"
            "    print('WorkerError:', exc)\n"
        ),
    }
    printed = {}
    for name, body in runs.items():
        script = tmp_path / f"unguarded_{name}.py"
        script.write_text(head + body)
        printed[name] = subprocess.run(
            [sys.executable, str(script)], capture_output=True, text=True, timeout=300
        ).stdout
    assert printed["threads"].strip() == "completed"
    assert "WorkerError:" in printed["spawn"] and "__main__" in printed["spawn"]


def test_runs_with_the_bound_coefficients_bracket_the_median(uninterrupted, tmp_path):
    r, _ = uninterrupted
    with ThreadPoolExecutor(2) as pool:
        runs = cycle.run_bounds(SMALL, tmp_path, executor=pool, progress=False)
    lo, hi = (float(runs[n].total_depth("unpowered")[-1].max()) for n in ("lower", "upper"))
    assert lo < float(r.total_depth("unpowered")[-1].max()) < hi
    # The first step is the single run's band: the same profile, the same contacts.
    np.testing.assert_allclose(
        runs["upper"].total_depth("unpowered")[0], r.total_band("unpowered")[0, 1], rtol=1e-9
    )
    assert (tmp_path / "lower" / "cycle.nc").exists() and (tmp_path / "upper" / "cycle.nc").exists()
    text = results.summary_markdown(r, runs)
    assert "runs " in text


def test_the_irregularity_level_gives_the_papers_tangent_creep_forces():
    # The paper: largest longitudinal creep force on tangent track at 300 km/h, 9.2 kN on
    # the unpowered car and 13.2 kN on the motor car. The cycle's irregularity_scale is
    # fitted to the first (largest force on any wheel over 2 km, its seed): this checks
    # the fit holds (5 %); the motor car's, on the same statistic, is the check of the
    # dynamics (within 15 %; measured 14.0 kN, +6 %).
    from railwear import car_model, irregularities, profiles, track, vehicle

    cfg = config.Cycle()
    irr = irregularities.generate_irregularities(
        irregularities.china_ballastless(), 2200.0, seed=cfg.track.seed
    )
    largest = {}
    for car in ("unpowered", "motor"):
        model = car_model.Car.preset(car)
        r = vehicle.simulate(
            model,
            track.TrackCase.tangent(2000.0),
            profiles.load(cfg.wheel_profile),
            profiles.load(cfg.track.rail_profile),
            speed=cfg.speed,
            irregularities=irr.scaled(cfg.track.irregularity_scale),
            output_rate=500.0,
            flange_back=cfg.flange_back,
            drive_step=cfg.numerics.drive_step,
        )
        keep = r.position > model.lead + vehicle.IRREGULARITY_FADE
        largest[car] = np.abs(r.fx[keep].sum(axis=2)).max()
    assert largest["unpowered"] == pytest.approx(9.2e3, rel=0.05)
    assert largest["motor"] == pytest.approx(13.2e3, rel=0.15)


def test_profiles_from_files_run_as_the_built_ins_and_bad_ones_are_named(tmp_path):
    # A measured or licensed pair (LMA on CHN60, say) comes in as files: written from the
    # built-ins with an exact round trip, they give the built-ins' cycle to the last bit.
    from dataclasses import replace

    from railwear import profiles
    from railwear.errors import ProfileError

    one = replace(SMALL, total_distance=1500e3)
    wheel, rail = tmp_path / "wheel.csv", tmp_path / "rail.csv"
    profiles.write(profiles.load(one.wheel_profile), wheel)
    profiles.write(profiles.load(one.track.rail_profile), rail)
    with ThreadPoolExecutor(2) as pool:
        a = cycle.run_cycle(one, None, executor=pool, progress=False)
        files = one.updated({"wheel_profile": str(wheel), "track.rail_profile": str(rail)})
        b = cycle.run_cycle(files, None, executor=pool, progress=False)
    np.testing.assert_array_equal(a.total_depth("unpowered"), b.total_depth("unpowered"))
    with pytest.raises(InvalidArgumentError, match="wheel_profile") as info:
        cycle.run_cycle(replace(one, wheel_profile=str(rail)), None, progress=False)
    assert info.value.argument == "wheel_profile"
    with pytest.raises(ProfileError, match="rail_profile.*missing.ban"):
        cycle.run_cycle(
            one.updated({"track.rail_profile": str(tmp_path / "missing.ban")}), progress=False
        )
    with pytest.raises(InvalidArgumentError, match="rail_inclination"):
        cycle.run_cycle(one.updated({"track.rail_inclination": -0.1}), progress=False)


# -- lines as data --------------------------------------------------------------------

PAPER_TOML = "[tangent]\nshare = 0.719\n" + "".join(
    f"[[curve]]\nradius = {r}\nshare = {s}\ncant = {h}\ntransition = {t}\n"
    for r, s, h, t in track.PAPER_TABLE_1
)


def test_the_default_line_is_the_papers_cases_and_rate_bit_for_bit():
    assert config.Cycle().cases() == track.paper_cases()
    assert config.Cycle(line="paper").cases() == track.paper_cases()
    # Quick runs: shortened as before lines were data (transitions plus 100 m at least).
    for c, p in zip(config.Cycle.quick().cases(), track.paper_cases(), strict=True):
        length = max(400.0, p.transition_length + 100.0)
        assert c == (p.shortened(length) if p.length > length else p)
    rng = np.random.default_rng(2)
    outs = [
        {
            "tangent_per_m": rng.random(50),
            "depth_per_m": rng.random(50),
            "regions_tangent_per_m": rng.random((4, 50)),
            "regions_depth_per_m": rng.random((4, 50)),
        }
        for _ in range(6)
    ]
    line = config.Cycle().line_data()
    for pre in ("", "regions_"):
        tangent = np.mean([np.asarray(o[pre + "tangent_per_m"]) for o in outs], axis=0)
        pairs = zip(track.paper_cases(), outs, strict=True)
        curves = sum(c.share * np.asarray(o[pre + "depth_per_m"]) for c, o in pairs)
        old = track.PAPER_TANGENT_SHARE * tangent + curves
        np.testing.assert_array_equal(cycle._line_rate(line, outs, regions=bool(pre)), old)


def test_table_1_written_as_a_line_file_gives_the_default_cycle_to_the_last_bit(
    uninterrupted, tmp_path
):
    from dataclasses import replace

    path = tmp_path / "table-1.toml"
    path.write_text(PAPER_TOML)
    one = replace(SMALL, total_distance=1500e3, line=str(path))
    with ThreadPoolExecutor(2) as pool:
        r = cycle.run_cycle(one, None, executor=pool, progress=False)
    full, _ = uninterrupted
    np.testing.assert_array_equal(r.steps["unpowered"][0].depth, full.steps["unpowered"][0].depth)
    assert r.cases == full.cases


def test_a_user_line_and_a_measured_irregularity_record_run_a_short_cycle(tmp_path, monkeypatch):
    from railwear import irregularity_records

    line = tmp_path / "line.toml"
    line.write_text(
        'name = "two curves"\n[tangent]\nshare = 0.85\n'
        '[[curve]]\nradius = 4000.0\ncant = 0.13\ntransition = 250.0\nshare = 0.1\nhand = "right"\n'
        "[[curve]]\nradius = 9000.0\ncant = 0.1\ntransition = 200.0\nshare = 0.05\nname = 'wide'\n"
    )
    spectrum = irregularities.china_ballastless()
    gen = irregularities.generate_irregularities(spectrum, 1000.0, seed=4).scaled(2.07)
    record = irregularity_records.write_irregularities(tmp_path / "record.csv", gen)
    cfg = config.Cycle(
        cars=("unpowered",),
        total_distance=1500e3,
        line=str(line),
        numerics=config.Numerics(case_length=200.0),
        track=config.Track(irregularity_record=str(record)),
    )
    with ThreadPoolExecutor(2) as pool:
        r = cycle.run_cycle(cfg, tmp_path / "out", executor=pool, progress=False)
    # Shortened to their transitions plus 100 m.
    assert r.cases == ("R4000 (350 m)", "wide (300 m)")
    depth = r.total_depth("unpowered")[-1]
    assert np.isfinite(depth).all() and depth.max() > 0
    assert results.read(tmp_path / "out" / "cycle.nc")["configuration"]["line"] == str(line)
    # Each run takes the record from its start, as measured (what simulate_case hands
    # the vehicle run, caught).
    from railwear import vehicle

    seen = {}

    def catch(car, case, *args, irregularities=None, **kwargs):
        seen["irr"] = irregularities

    case = cfg.cases()[1]
    monkeypatch.setattr(vehicle, "simulate", catch)
    cycle.simulate_case(cfg, None, case, None, None)
    s = np.arange(-22.0, case.length + 22.0, 0.1)
    laid = seen["irr"].at(s)
    inside = (s >= 0) & (s <= gen.s[-1])
    np.testing.assert_allclose(
        laid.left_vertical[inside], gen.at(s[inside]).left_vertical, atol=1e-9
    )
    np.testing.assert_allclose(
        laid.right_lateral[inside], gen.at(s[inside]).right_lateral, atol=1e-9
    )


def test_a_measured_geometry_is_the_track_it_records(tmp_path):
    # The R 7000 m case recorded on the run's 0.5 m grid and read without the low-pass:
    # the car meets the same curvature and cant (to the rounding of the cant angle's
    # sine and arcsine), so the run is the same to rounding.
    from railwear import car_model, measured, profiles

    cfg = config.Cycle(
        cars=("unpowered",), total_distance=1500e3, numerics=config.Numerics(case_length=200.0)
    )
    design = cfg.cases()[1]
    s = np.arange(0.0, design.length + 1e-9, 0.5)
    g = design.sample(s)
    m = measured.MeasuredCase.from_record(
        "rec", s, g.kappa, -track.RAIL_SPACING * np.sin(g.phi), cutoff=0.0
    )
    wheel, rail = profiles.load(cfg.wheel_profile), profiles.load(cfg.track.rail_profile)
    car = car_model.Car.preset("unpowered")
    a = cycle.simulate_case(cfg, car, design, wheel, rail)
    b = cycle.simulate_case(cfg, car, m, wheel, rail)
    np.testing.assert_allclose(b.normal_force, a.normal_force, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(b.wheel_y, a.wheel_y, rtol=0, atol=1e-12)


def test_a_measured_geometry_file_runs_the_cycle_as_a_line(tmp_path):
    design = track.paper_cases()[0].shortened(600.0)
    s = np.arange(0.0, design.length + 1e-9, 0.25)
    g = design.sample(s)
    path = tmp_path / "curve.csv"
    np.savetxt(
        path,
        np.column_stack([s, 1e3 * g.kappa, -1.5e3 * np.sin(g.phi)]),
        delimiter=",",
        header="distance [m],curvature [1/km],cant [mm]",
        comments="",
    )
    cfg = config.Cycle(cars=("unpowered",), total_distance=1500e3, line=str(path))
    with ThreadPoolExecutor(2) as pool:
        r = cycle.run_cycle(cfg, None, executor=pool, progress=False)
    assert r.cases == ("curve",)
    step = r.steps["unpowered"][0]
    # The whole record counts (share 1): the line's rate is the record's.
    np.testing.assert_allclose(
        step.depth,
        cycle._smoothed(step.case_depth[0], float(r.grid[1] - r.grid[0]), cfg.numerics.smoothing)
        * 1500e3,
        rtol=1e-12,
        atol=1e-18,
    )
    assert step.depth.max() > 0


def test_a_bad_line_or_record_is_named_by_validate(tmp_path):

    from railwear import irregularity_records
    from railwear.errors import InputFileError

    bad = tmp_path / "bad.toml"
    bad.write_text(PAPER_TOML.replace("radius = 7000.0", "radius = -7000.0"))
    with pytest.raises(InputFileError, match="curve.2..radius") as info:
        config.Cycle(line=str(bad)).validate()
    assert info.value.path == str(bad) and info.value.column == "curve[2].radius"
    with pytest.raises(InvalidArgumentError) as info:
        config.Cycle(line=3.0).validate()  # type: ignore[arg-type]
    assert info.value.argument == "line"
    short = irregularity_records.write_irregularities(
        tmp_path / "short.csv",
        irregularities.generate_irregularities(irregularities.china_ballastless(), 700.0, seed=1),
    )
    base = config.Cycle(track=config.Track(irregularity_record=str(short)))
    with pytest.raises(InvalidArgumentError, match="needs 1047.5 m") as info:
        base.validate()  # the longest paper case, R 7000 m, is 1022.5 m
    assert info.value.argument == "track.irregularity_record"
    base.updated({"numerics.case_length": 200.0}).validate()  # 640 m cases fit in 699.75 m
    with pytest.raises(InvalidArgumentError) as info:
        base.updated({"numerics.case_length": 200.0, "track.irregularity_scale": 1.0}).validate()
    assert info.value.argument == "track.irregularity_scale"


def test_a_checkpoint_of_the_flat_configuration_resumes(uninterrupted, tmp_path):
    import json
    import shutil

    full, out = uninterrupted
    old = tmp_path / "old"
    shutil.copytree(out / store.CHECKPOINT, old / store.CHECKPOINT)
    conf = old / store.CHECKPOINT / "config.json"
    # As an earlier version wrote it: the flat CycleConfig's fields, and from before
    # lines were data and the contact model a choice, without line, irregularity_record
    # and contact_model.
    data = json.loads(conf.read_text())
    for part in ("track", "wear", "numerics"):
        data.update(data.pop(part))
    data["wear_map"] = data.pop("coefficients")
    for old_name in ("law", "scale"):
        data[f"wear_{old_name}"] = data.pop(old_name)
    del data["line"], data["irregularity_record"], data["contact_model"]
    assert set(data) == set(  # the CycleConfig of d323175, typed in again
        "cars total_distance step_distance max_step_depth speed spectrum irregularity_scale "
        "seed friction wheel_profile rail_profile rail_inclination flange_back car_parameters "
        "case_length wear_law wear_map wear_scale hardness slip_model smoothing output_rate "
        "drive_step grid_step".split()
    )
    conf.write_text(json.dumps(data, sort_keys=True))
    r = cycle.run_cycle(SMALL, old, executor=ThreadPoolExecutor(1), progress=False)
    np.testing.assert_array_equal(r.total_depth("unpowered"), full.total_depth("unpowered"))
    # Another line is another configuration.
    with pytest.raises(InvalidArgumentError) as info:
        from dataclasses import replace

        line = tmp_path / "l.toml"
        line.write_text(PAPER_TOML)
        cycle.run_cycle(replace(SMALL, line=str(line)), old, progress=False)
    assert info.value.argument == "out"


def test_the_summary_names_the_line_and_the_irregularities(uninterrupted):
    full, _ = uninterrupted
    text = results.summary_markdown(full)
    assert "line: the paper's Table 1 (R3000 (480 m), R7000 (640 m)" in text
    assert "china irregularities x 2.07 (seed 1)" in text


def test_the_wear_scale_follows_the_contact_model_unless_set():
    c = config.Cycle()
    assert c.wear.scale is None
    assert c.wear_scale() == config.FIELD_WEAR_SCALES["kik-piotrowski"]
    hertz = c.updated({"contact_model": "hertz"})
    assert hertz.wear_scale() == config.FIELD_WEAR_SCALES["hertz"]
    assert c.updated({"wear.scale": 0.05}).wear_scale() == 0.05
    assert config.Cycle.from_dict(c.to_dict()) == c
    assert c.resolved().to_dict()["wear"]["scale"] == c.wear_scale()
    # A configuration written before the contact model was a choice was a Hertz run.
    old = hertz.resolved().to_dict()
    del old["contact_model"]
    assert config.Cycle.from_written(old).resolved() == hertz.resolved()
    with pytest.raises(InvalidArgumentError, match="wear.scale"):
        c.updated({"wear.scale": -1.0}).validate()


def test_a_non_hertzian_run_resumes_and_an_older_one_is_refused(tmp_path):
    # The default contact with its default (None) scale: a finished run resumes from its
    # checkpoint as it was; a non-Hertzian checkpoint written before the wear ran on
    # each patch (without the mark) is refused, not mixed into this version's steps.
    import json

    cfg = config.Cycle(
        cars=("unpowered",), total_distance=1500e3, numerics=config.Numerics(case_length=200.0)
    )
    with ThreadPoolExecutor(2) as pool:
        first = cycle.run_cycle(cfg, tmp_path, executor=pool, progress=False)
        again = cycle.run_cycle(cfg, tmp_path, executor=pool, progress=False)
    np.testing.assert_array_equal(again.total_depth("unpowered"), first.total_depth("unpowered"))
    conf = tmp_path / store.CHECKPOINT / "config.json"
    data = json.loads(conf.read_text())
    assert data[config.WEAR_ON_PATCH] is True and data["wear"]["scale"] == cfg.wear_scale()
    del data[config.WEAR_ON_PATCH]
    conf.write_text(json.dumps(data))
    with pytest.raises(InvalidArgumentError, match="equivalent ellipse"):
        cycle.run_cycle(cfg, tmp_path, progress=False)
