"""Calibration of the wear scale: readers, the fit against known factors, the held-out check."""

from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace

import numpy as np
import pytest

from railwear import calibrate, config, cycle, profiles, results, wear, wear_measurements
from railwear.__main__ import main
from railwear.errors import InvalidArgumentError, ProfileError
from railwear.wear_measurements import Measurement

# Both cars, two steps of 1500 km on the paper's cases cut to their transitions plus 100 m.
TWO_CARS = config.Cycle(total_distance=2 * 1500e3, numerics=config.Numerics(case_length=200.0))


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("calibrate")
    with ThreadPoolExecutor(2) as pool:
        r = cycle.run_cycle(TWO_CARS, out, executor=pool, progress=False)
    return r, out


def _max_depth(r: results.CycleResult, car: str) -> np.ndarray:
    # The law's depth as published: the run's own (field) wear scale taken out.
    return r.total_depth(car).max(axis=1) / r.config.wear_scale()


def test_the_wear_scale_and_the_hardness_scale_the_first_step_exactly():
    # Archard is linear in K and the first step's contacts do not depend on it; where no
    # contact reaches the map's K1 region (p > 0.8 H) the depth goes as 1/H.
    one = config.Cycle(
        cars=("unpowered",),
        total_distance=1500e3,
        numerics=config.Numerics(case_length=200.0),
        wear=config.WearModel(scale=1.0),
    )
    with ThreadPoolExecutor(2) as pool:
        base = cycle.run_cycle(one, None, executor=pool, progress=False)
        half = cycle.run_cycle(
            one.updated({"wear.scale": 0.5}), None, executor=pool, progress=False
        )
        hard = cycle.run_cycle(
            one.updated({"wear.hardness": 2 * wear.HARDNESS}), None, executor=pool, progress=False
        )
    d = base.total_depth("unpowered")[0]
    np.testing.assert_allclose(half.total_depth("unpowered")[0], 0.5 * d, rtol=1e-12, atol=0)
    k1 = base.steps["unpowered"][0].region_depth[0]
    assert np.all(k1 == 0.0)
    np.testing.assert_allclose(hard.total_depth("unpowered")[0], 0.5 * d, rtol=1e-9, atol=0)
    # The region depths are the law's physics: without the scale.
    np.testing.assert_array_equal(
        half.steps["unpowered"][0].region_depth, base.steps["unpowered"][0].region_depth
    )


def test_a_known_factor_is_recovered_from_depths_with_its_uncertainty(run, tmp_path):
    r, out = run
    sim = calibrate.Simulated.from_result(r)
    again = calibrate.Simulated.from_file(out / "cycle.nc")
    for car in r.config.cars:
        np.testing.assert_allclose(again.depth[car], sim.depth[car], rtol=1e-12)
    rng = np.random.default_rng(3)
    lines = ["mileage_km,max_depth_mm,uncertainty_mm,car"]
    for car in ("motor", "unpowered"):
        for km, d in zip(r.mileage[car][1:], _max_depth(r, car), strict=True):
            noisy = 0.4 * d * (1 + 0.02 * rng.standard_normal())
            lines.append(f"{km / 1e3:.0f},{noisy * 1e3:.6f},{0.02 * 0.4 * d * 1e3:.6f},{car}")
    csv = tmp_path / "depths.csv"
    csv.write_text("\n".join(lines) + "\n")
    measured = wear_measurements.read_measurements(csv)
    assert [m.kind for m in measured] == ["depth"] * 4
    cal = calibrate.fit(sim, measured)
    # 2 % noise on four points: the factor within three standard errors of 0.4, and the
    # standard error about 2 % / sqrt(4) of it.
    assert abs(cal.wear_scale - 0.4) < 3 * cal.uncertainty
    assert 0.002 < cal.uncertainty / 0.4 < 0.03
    assert len(cal.residuals) == 4 and max(abs(x) for x in cal.relative_residuals) < 0.1
    # The check: fitted on the earlier half, the later half predicted within the noise.
    assert cal.holdout["fit_on"] == 2 and cal.holdout["predicted"] == 2
    assert max(abs(e) for e in cal.holdout["errors"]) < 0.1
    # Exact data give the factor exactly.
    exact = [replace(m, value=0.4 * m.value / (1 + 0.0)) for m in measured]
    sims = [float(sim.rows(m)[1][0]) for m in exact]
    exact = [replace(m, value=0.4 * s) for m, s in zip(exact, sims, strict=True)]
    assert calibrate.fit(sim, exact).wear_scale == pytest.approx(0.4, rel=1e-12)
    # Written and read back, and read by the cycle's command line.
    path = cal.to_file(tmp_path / "cal.json")
    back = calibrate.Calibration.from_file(path)
    assert back.wear_scale == cal.wear_scale and back.holdout == cal.holdout
    assert "wear scale" in back.report()


def test_a_fleet_rate_is_compared_with_the_mean_of_the_cars(run):
    r, _ = run
    sim = calibrate.Simulated.from_result(r)
    rates = [float(_max_depth(r, c)[-1] / r.mileage[c][-1]) for c in r.config.cars]
    fleet = Measurement(kind="rate", value=0.25 * np.mean(rates), uncertainty=None)
    cal = calibrate.fit(sim, [fleet])
    assert cal.wear_scale == pytest.approx(0.25, rel=1e-12)
    assert np.isnan(cal.uncertainty) and cal.holdout is None
    assert any("unknown" in n for n in cal.notes) and any(
        "two observations" in n for n in cal.notes
    )
    field = calibrate.fit(sim, wear_measurements.CHINESE_EMU_FIELD)
    assert field.uncertainty / field.wear_scale == pytest.approx(0.0025 / 0.0325, rel=1e-9)
    assert "Hou" in field.fitted_to


def test_worn_profiles_give_the_factor(run, tmp_path):
    # Two short steps wear a few micrometres; stretched to 0.3 mm, as measured profiles
    # are: the run's profiles are the new LMA worn with the stretched depths, the
    # "measured" ones with 0.4 times those, written as MiniProf files. The fit reads the
    # radial depth over the worn tread.
    r, _ = run
    new = profiles.load(r.config.wheel_profile)
    sim = calibrate.Simulated.from_result(r)
    stretch = 3e-4 / max(float(sim.depth[c].max()) for c in sim.cars)
    depth = {c: stretch * sim.depth[c] for c in sim.cars}
    prof = {
        c: np.array([np.interp(sim.y, *_yz(new.worn(r.grid, d))) for d in depth[c]])
        for c in sim.cars
    }
    sim = replace(sim, depth=depth, profile_z=prof)
    lines = ["mileage_km,profile,car"]
    for k, km in enumerate(r.mileage["unpowered"][1:]):
        name = f"worn_{k}.whl"
        profiles.write(new.worn(r.grid, 0.4 * depth["unpowered"][k + 1]), tmp_path / name)
        lines.append(f"{km / 1e3:.0f},{name},unpowered")
    manifest = tmp_path / "profiles.csv"
    manifest.write_text("\n".join(lines) + "\n")
    measured = wear_measurements.read_measurements(manifest)
    cal = calibrate.fit(sim, measured)
    # Radial against normal removal on the 1:40 to 1:15 tread (1 - cos of the slope, 0.2 %)
    # and the profiles' resampling: within 1 %.
    assert cal.wear_scale == pytest.approx(0.4, rel=0.01)
    assert max(cal.relative_residuals) < 0.02
    with pytest.raises(InvalidArgumentError, match="per profile point"):
        calibrate.fit(sim, measured, per_region=True)


def _yz(p: profiles.Profile) -> tuple[np.ndarray, np.ndarray]:
    return np.asarray(p.y), np.asarray(p.z)


def test_regions_are_fitted_only_where_the_data_separate_them():
    # Two cars whose wear mixes the map's K2 and K3 regions differently, three mileages
    # each: the factors of both regions come back, the unreached ones are NaN.
    grid = np.linspace(0.0, 0.1, 11)
    mix = {"motor": (0.3, 0.7), "unpowered": (0.8, 0.2)}
    km = np.array([0.0, 1e6, 2e6, 3e6])
    regions = {}
    for car, (k2, k3) in mix.items():
        per_km = np.zeros((4, grid.size))
        per_km[1, 5], per_km[2, 5] = k2 / 5.5e-4, k3 / 35e-4  # K = 1 depths, K2 and K3
        regions[car] = km[:, None, None] * 1e-10 * per_km[None]
    k = wear.JendelMap.paper().k
    synthetic = calibrate.Simulated(
        cars=("motor", "unpowered"),
        mileage={c: km for c in mix},
        depth={c: np.tensordot(regions[c], np.asarray(k), axes=([1], [0])) for c in mix},
        regions=regions,
        map_k=k,
        y=grid,
        profile_z={c: np.zeros((4, grid.size)) for c in mix},
        wear_scale=1.0,
    )
    truth = np.array([np.nan, 0.25, 0.6, np.nan])
    obs = []
    for car in mix:
        for m in km[1:]:
            reg = synthetic.rows(Measurement(kind="depth", mileage=m, car=car))[2][0]
            value = float(np.nansum(truth * reg))
            obs.append(Measurement(kind="depth", value=value, mileage=m, car=car))
    cal = calibrate.fit(synthetic, obs, per_region=True)
    np.testing.assert_allclose(cal.region_scale[0], truth, rtol=1e-9)
    # One car: its regions grow in proportion with the mileage, nothing separates them.
    with pytest.raises(InvalidArgumentError, match="do not separate"):
        calibrate.fit(synthetic, [o for o in obs if o.car == "motor"], per_region=True)


def test_bad_measurement_files_are_named(tmp_path, run):
    r, _ = run
    cases = {
        "x,y\n1,2\n": "none of the layouts",
        "mileage_km,max_depth_mm\n100,abc\n": "line 2: max_depth_mm 'abc' is not a number",
        "mileage_km,max_depth_mm\n100,-0.1\n": "line 2: max_depth_mm must be finite and >= 0",
        "mileage_km,max_depth_mm,car\n100,0.1,tram\n": "line 2: car 'tram'",
        "mileage_km,max_depth_mm\n": "no measurements",
        "": "no header",
    }
    for i, (text, message) in enumerate(cases.items()):
        path = tmp_path / f"bad{i}.csv"
        path.write_text(text)
        with pytest.raises(InvalidArgumentError, match=message):
            wear_measurements.read_measurements(path)
    (tmp_path / "p.csv").write_text("mileage_km,profile\n1500,missing.whl\n")
    with pytest.raises(ProfileError, match="line 2.*missing.whl"):
        wear_measurements.read_measurements(tmp_path / "p.csv")
    with pytest.raises(InvalidArgumentError, match="cannot read"):
        wear_measurements.read_measurements(tmp_path / "nothing.csv")
    sim = calibrate.Simulated.from_result(r)
    far = Measurement(kind="depth", value=1e-4, mileage=1e8, car="motor")
    with pytest.raises(InvalidArgumentError, match="beyond the run"):
        calibrate.fit(sim, [far])
    with pytest.raises(InvalidArgumentError, match="no measurements"):
        calibrate.fit(sim, [])


def test_the_command_line_fits_and_the_cycle_reads_the_file(run, tmp_path, capsys):
    _, out = run
    cal_file = tmp_path / "cal.json"
    assert (
        main(["calibrate", "field", "--results", str(out / "cycle.nc"), "--out", str(cal_file)])
        == 0
    )
    printed = capsys.readouterr().out
    assert "wear scale" in printed and "Hou" in printed and str(cal_file) in printed
    scale = calibrate.Calibration.from_file(cal_file).wear_scale
    assert scale > 0
    assert main(["calibrate", "field", "--results", str(tmp_path / "none.nc")]) == 2
    assert "not a readable railwear results file" in capsys.readouterr().err
    bad = tmp_path / "bad.json"
    bad.write_text('{"wear_scale": -1}')
    assert main(["cycle", "--quick", "--calibration", str(bad), "--out", str(tmp_path / "q")]) == 2
    assert "--calibration" in (err := capsys.readouterr().err) and "wear_scale" in err
    assert not (tmp_path / "q").exists()


def test_a_calibration_holds_for_the_contact_model_it_was_fitted_on(run, tmp_path, capsys):
    # The module's run has the default, non-Hertzian contact; its calibration names the
    # model, and a cycle with another contact model refuses it before any work (the same
    # field rate asks another scale of another contact).
    _, out = run
    cal_file = tmp_path / "cal.json"
    main(["calibrate", "field", "--results", str(out / "cycle.nc"), "--out", str(cal_file)])
    cal = calibrate.Calibration.from_file(cal_file)
    assert cal.contact_model == "kik-piotrowski"
    args = ["cycle", "--quick", "--calibration", str(cal_file), "--out", str(tmp_path / "q")]
    assert main([*args, "--contact-model", "hertz"]) == 2
    err = capsys.readouterr().err
    assert "--calibration" in err and "hertz" in err and "kik-piotrowski" in err
    assert not (tmp_path / "q").exists()
    # A file written before the model was recorded was fitted on a Hertz run.
    old = tmp_path / "old.json"
    old.write_text('{"wear_scale": 0.04}')
    assert calibrate.Calibration.from_file(old).contact_model == "hertz"
