"""Sweeps: spec parsing and refusal, expansion, Monte Carlo, and runs on Dask and serially."""

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from railwear import analysis, results, store, sweep, sweep_backends
from railwear.__main__ import main
from railwear.errors import InvalidArgumentError, MissingDependencyError, SpecError
from railwear.sweep_parameters import config_from_json, config_to_json
from railwear.sweep_spec import SweepSpec

EXAMPLES = Path(__file__).parent.parent / "examples"
WHEEL_FILE = Path(__file__).parent / "data" / "profiles" / "MBench_S1002_v3.prw"

# One car, one step of 1500 km on the cases cut to their transitions plus 100 m: about
# 3 s a run.
TINY_BASE = {
    "preset": "quick",
    "cars": ["unpowered"],
    "total_distance": 1500e3,
    "numerics.case_length": 200.0,
}
TINY = {"base": TINY_BASE, "vary": {"unpowered": {"primary_kx": [1.2e7, 1.468e7]}}, "seeds": 2}
TINY_TOML = """
[base]
preset = "quick"
cars = ["unpowered"]
total_distance = 1500e3
numerics.case_length = 200.0

[vary]
unpowered.primary_kx = [1.2e7, 1.468e7]
seeds = 2
"""


def spec(data, **kw):
    return SweepSpec.from_dict(data, **kw)


# -- spec: refusal per field ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("data", "field", "words"),
    [
        (
            {"vary": {"motor": {"yaw_damper_c9": [1e6]}}},
            "vary.motor.yaw_damper_c9",
            "unknown parameter",
        ),
        ({"vary": {"motor.yaw_damper_c9": [1e6]}}, "vary.motor.yaw_damper_c9", "unknown parameter"),
        ({"vary": {"speed": []}}, "vary.speed", "empty list"),
        ({"base": {"total_distance": "x"}}, "base.total_distance", "must be a number, not 'x'"),
        ({"base": {"total_distance": -1.0}}, "base.total_distance", "must be > 0"),
        ({"base": {"preset": "fast"}}, "base.preset", "unknown preset"),
        ({"base": {"sped": 80.0}}, "base.sped", "did you mean speed"),
        ({"base": {"track.seed": 1.5}}, "base.track.seed", "must be an integer"),
        ({"base": {"cars": ["motor", "tram"]}}, "base.cars", "unknown car"),
        ({"base": {"motor": {"primary_kz": -1.0}}}, "base.motor.primary_kz", "> 0"),
        (
            {"base": {"cars": ["unpowered"], "motor": {"primary_kz": 1e6}}},
            "base.motor.primary_kz",
            "not in base.cars",
        ),
        ({"bse": {}}, "bse", "unknown table"),
        ({"sweep": {"tasks": "steps"}}, "sweep.tasks", "cycles or cases"),
        ({"sweep": {"retries": -1}}, "sweep.retries", ">= 0"),
        ({"vary": {"speed": 80.0}}, "vary.speed", "must be a list"),
        ({"vary": {"speed": [80.0, "fast"]}}, "vary.speed[1]", "must be a number, not 'fast'"),
        ({"vary": {"speed": [80.0, -1.0]}}, "vary.speed[1]", "must be > 0"),
        ({"vary": {"speed": [80.0, 80.0]}}, "vary.speed[1]", "repeats"),
        (
            {"vary": {"wear.coefficients": ["paper", "median"]}},
            "vary.wear.coefficients[1]",
            "paper, lower or upper",
        ),
        ({"vary": {"numerics.case_length": [50.0]}}, "vary.numerics.case_length[0]", "> 100 m"),
        ({"vary": {"primary_kx": [1e7]}}, "vary.primary_kx", "car.primary_kx"),
        ({"vary": {"car_parameters": [{}]}}, "vary.car_parameters", "motor.NAME"),
        (
            {"vary": {"unpowered": {"primary_kz": [1e6, 0.0]}}},
            "vary.unpowered.primary_kz[1]",
            "> 0",
        ),
        (
            {"vary": {"car.primary_kx": [1e7], "motor.primary_kx": [2e7]}},
            "vary.motor.primary_kx",
            "also varied",
        ),
        ({"vary": {"mode": "grid"}}, "vary.mode", "product or zip"),
        (
            {"vary": {"mode": "zip", "speed": [70.0, 80.0], "track.friction": [0.3]}},
            "vary.mode",
            "one length",
        ),
        (
            {"vary": {"wheel_profile": ["S1002", "missing.prw"]}},
            "vary.wheel_profile[1]",
            "no profile file",
        ),
        ({"vary": {"wheel_profile": ["60E1"]}}, "vary.wheel_profile[0]", "not a wheel"),
        ({"vary": {"track.rail_profile": ["S1002"]}}, "vary.track.rail_profile[0]", "not a rail"),
        ({"base": {"wheel_profile": "CHN60"}}, "base.wheel_profile", "CHN60"),
        ({"base": {"track.rail_profile": 60}}, "base.track.rail_profile", "must be a string"),
        ({"seeds": 0}, "seeds", ">= 1"),
        ({"seeds": [1, 1]}, "seeds[1]", "repeats"),
        ({"seeds": [1, -2]}, "seeds[1]", ">= 0"),
        ({"seeds": "three"}, "seeds", "count or a list"),
        ({"seeds": 2, "vary": {"track.seed": [1, 2]}}, "seeds", "twice"),
        (
            {"monte_carlo": {"track.friction": {"dist": "uniform", "low": 0.2, "high": 0.4}}},
            "monte_carlo.samples",
            "missing",
        ),
        (
            {
                "monte_carlo": {
                    "samples": 0,
                    "track.friction": {"dist": "normal", "mean": 0.3, "std": 0.01},
                }
            },
            "monte_carlo.samples",
            ">= 1",
        ),
        ({"monte_carlo": {"samples": 4}}, "monte_carlo", "no parameter"),
        (
            {"monte_carlo": {"samples": 4, "track.friction": {"mean": 0.3}}},
            "monte_carlo.track.friction.dist",
            "missing",
        ),
        (
            {"monte_carlo": {"samples": 4, "track.friction": {"dist": "gauss"}}},
            "monte_carlo.track.friction.dist",
            "unknown distribution",
        ),
        (
            {"monte_carlo": {"samples": 4, "track.friction": {"dist": "normal", "mean": 0.3}}},
            "monte_carlo.track.friction.std",
            "missing",
        ),
        (
            {
                "monte_carlo": {
                    "samples": 4,
                    "track.friction": {"dist": "normal", "mean": 0.3, "sd": 0.1},
                }
            },
            "monte_carlo.track.friction.sd",
            "unknown key",
        ),
        (
            {
                "monte_carlo": {
                    "samples": 4,
                    "track.friction": {"dist": "normal", "mean": 0.3, "std": 0.0},
                }
            },
            "monte_carlo.track.friction.std",
            "> 0",
        ),
        (
            {
                "monte_carlo": {
                    "samples": 4,
                    "track.friction": {"dist": "uniform", "low": 0.4, "high": 0.3},
                }
            },
            "monte_carlo.track.friction.high",
            "> low",
        ),
        (
            {
                "monte_carlo": {
                    "samples": 4,
                    "track.friction": {"dist": "normal", "mean": "a", "std": 1.0},
                }
            },
            "monte_carlo.track.friction.mean",
            "must be a number",
        ),
        (
            {
                "monte_carlo": {
                    "samples": 4,
                    "track.friction": {"dist": "truncnormal", "mean": 0.3, "std": 0.1},
                }
            },
            "monte_carlo.track.friction",
            "low, high or both",
        ),
        # A normal distribution on a positive quantity: a negative sample is refused.
        (
            {
                "monte_carlo": {
                    "samples": 200,
                    "track.friction": {"dist": "normal", "mean": 0.3, "std": 0.2},
                }
            },
            "monte_carlo.track.friction",
            "bound the distribution",
        ),
        (
            {
                "monte_carlo": {
                    "samples": 4,
                    "track.spectrum": {"dist": "uniform", "low": 0, "high": 1},
                }
            },
            "monte_carlo.track.spectrum",
            "only numeric",
        ),
        (
            {
                "vary": {"track.friction": [0.3, 0.4]},
                "monte_carlo": {
                    "samples": 4,
                    "track.friction": {"dist": "uniform", "low": 0.2, "high": 0.4},
                },
            },
            "monte_carlo.track.friction",
            "also varied",
        ),
    ],
)
def test_a_bad_spec_is_refused_naming_the_field(data, field, words):
    with pytest.raises(SpecError) as info:
        spec(data)
    assert info.value.field == field
    assert str(info.value).startswith(f"{field}: ")
    assert words in str(info.value)
    assert isinstance(info.value, InvalidArgumentError) and isinstance(info.value, ValueError)


def test_a_spec_file_that_is_not_toml_or_has_a_wrong_type_is_refused(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[base\n")
    with pytest.raises(SpecError, match="not valid TOML"):
        SweepSpec.read(bad)
    bad.write_text('[base]\ntotal_distance = "x"\n')
    with pytest.raises(SpecError, match=r"^base.total_distance: must be a number, not 'x'"):
        SweepSpec.read(bad)


def test_a_combination_that_is_invalid_is_refused_naming_its_run():
    # Each listed value is valid alone; a motor car parameter with the unpowered car only
    # is not.
    data = {"vary": {"cars": [["motor", "unpowered"], ["unpowered"]], "motor.primary_kx": [1e7]}}
    with pytest.raises(SpecError) as info:
        spec(data)
    assert info.value.field == "vary.motor.primary_kx"
    assert "not in `cars`" in str(info.value) and "in the run with cars = unpowered" in str(
        info.value
    )


# -- spec: expansion -----------------------------------------------------------------------


def test_cartesian_product_seeds_and_samples_make_the_runs():
    s = spec(
        {
            "base": {"preset": "quick"},
            "vary": {"speed": [70.0, 80.0, 83.0], "motor": {"yaw_damper_c1": [1e6, 2e6]}},
            "seeds": 2,
            "monte_carlo": {
                "samples": 5,
                "track.friction": {"dist": "uniform", "low": 0.3, "high": 0.4},
            },
        }
    )
    runs = s.runs()
    assert len(runs) == 3 * 2 * 2 * 5
    assert [r.index for r in runs] == list(range(60))
    assert len({r.id for r in runs}) == 60
    first = runs[0]
    assert first.values["speed"] == 70.0 and first.values["track.seed"] == 1 and first.sample == 0
    assert first.config.speed == 70.0 and first.config.track.seed == 1
    assert first.config.car_parameters == {"motor": {"yaw_damper_c1": 1e6}}
    assert first.config.total_distance == 3 * 1500e3  # the preset
    assert {r.values["track.seed"] for r in runs} == {1, 2}
    # Sample k has the same values in every combination (common random numbers).
    f = {(r.values["speed"], r.sample): r.values["track.friction"] for r in runs}
    assert all(f[(70.0, k)] == f[(83.0, k)] for k in range(5))
    assert [p.key for p in s.parameters] == [
        "speed",
        "motor.yaw_damper_c1",
        "track.seed",
        "track.friction",
    ]


def test_zip_mode_car_prefix_wheel_and_seed_list():
    s = spec(
        {
            "base": {"cars": ["motor", "unpowered"], "car": {"primary_kz": 1.1e6}},
            "vary": {
                "mode": "zip",
                "speed": [70.0, 80.0],
                "car.primary_kx": [1.2e7, 1.4e7],
                "wheel_profile": ["S1002", str(WHEEL_FILE)],
            },
            "seeds": [5, 9],
        }
    )
    runs = s.runs()
    assert len(runs) == 2 * 2
    assert [(r.values["speed"], r.values["track.seed"]) for r in runs] == [
        (70.0, 5),
        (70.0, 9),
        (80.0, 5),
        (80.0, 9),
    ]
    cp = runs[2].config.car_parameters
    assert cp == {c: {"primary_kz": 1.1e6, "primary_kx": 1.4e7} for c in ("motor", "unpowered")}
    assert runs[0].values["wheel_profile"] == "S1002" and runs[0].config.wheel_profile == "S1002"
    assert runs[2].config.wheel_profile == str(WHEEL_FILE.resolve())
    assert runs[0].wheel_profile.name == "S1002" and runs[2].wheel_profile != runs[0].wheel_profile


def test_relative_wheel_files_start_from_the_spec_folder(tmp_path):
    (tmp_path / "w.prw").write_bytes(WHEEL_FILE.read_bytes())
    f = tmp_path / "s.toml"
    f.write_text('[vary]\nwheel_profile = ["S1002", "w.prw"]\n')
    runs = SweepSpec.read(f).runs()
    assert runs[1].values["wheel_profile"] == "w.prw" and len(runs[1].wheel_profile) > 10
    # The cycle gets the file's absolute path (its workers may run elsewhere); the id
    # hangs on the profile's points, not on where the file is.
    assert runs[1].config.wheel_profile == str((tmp_path / "w.prw").resolve())
    assert runs[1].id == spec({"vary": {"wheel_profile": [str(WHEEL_FILE)]}}).runs()[0].id


def test_run_ids_are_stable_and_depend_on_the_configuration_only():
    a = {r.values["speed"]: r.id for r in spec({"vary": {"speed": [70.0, 80.0]}}).runs()}
    b = {r.values["speed"]: r.id for r in spec({"vary": {"speed": [80.0, 75.0, 70.0]}}).runs()}
    assert a[70.0] == b[70.0] and a[80.0] == b[80.0] and len(set(b.values())) == 3
    # The same configuration written differently has the same id; a change changes it.
    c = spec({"base": {"speed": 70.0}, "vary": {"track.friction": [0.3]}}).runs()[0]
    d = spec({"base": {"speed": 70.0, "track.friction": 0.3}, "vary": {"track.seed": [1]}}).runs()[
        0
    ]
    assert c.id == d.id
    e = spec({"base": {"speed": 70.0, "track.friction": 0.3}, "vary": {"track.seed": [2]}}).runs()[
        0
    ]
    assert e.id != d.id
    # A different wheel is a different run.
    w = spec({"vary": {"wheel_profile": ["LMA", str(WHEEL_FILE)]}}).runs()
    assert w[0].id != w[1].id
    assert w[0].id == spec({"vary": {"track.seed": [1]}}).runs()[0].id  # LMA is the default


def test_config_round_trip_through_json():
    r = spec({"base": {"cars": ["unpowered"], "unpowered": {"primary_kx": 1e7}}}).runs()[0]
    # As a run writes it: the wear scale it applies written out (the same run).
    back = config_from_json(json.loads(json.dumps(config_to_json(r.config))))
    assert back == r.config.resolved()


def test_monte_carlo_is_reproducible_and_parameters_are_independent_streams():
    def samples(seed, extra=False):
        mc = {
            "samples": 50,
            "seed": seed,
            "track.friction": {"dist": "uniform", "low": 0.2, "high": 0.5},
        }
        if extra:
            mc["track.irregularity_scale"] = {"dist": "lognormal", "median": 1.0, "sigma": 0.3}
        return [r.values["track.friction"] for r in spec({"monte_carlo": mc}).runs()]

    assert samples(3) == samples(3)
    assert samples(3) != samples(4)
    assert samples(3) == samples(3, extra=True)


@pytest.mark.parametrize(
    ("dist", "frozen"),
    [
        ({"dist": "normal", "mean": 6.47e6, "std": 5e5}, stats.norm(6.47e6, 5e5)),
        ({"dist": "uniform", "low": 0.25, "high": 0.45}, stats.uniform(0.25, 0.2)),
        ({"dist": "lognormal", "median": 1.2, "sigma": 0.3}, stats.lognorm(0.3, scale=1.2)),
        (
            {"dist": "truncnormal", "mean": 1.468e7, "std": 4e6, "low": 1.2e7},
            stats.truncnorm((1.2e7 - 1.468e7) / 4e6, np.inf, 1.468e7, 4e6),
        ),
    ],
)
@pytest.mark.parametrize("method", ["random", "latin-hypercube"])
def test_monte_carlo_samples_have_the_stated_distribution(dist, frozen, method):
    n = 2000
    key = (
        "car.primary_kx"
        if dist["dist"] in ("normal", "truncnormal")
        else "track.irregularity_scale"
    )
    if dist["dist"] == "uniform":
        key = "track.friction"
    car, _, name = key.partition(".")
    mc = {"samples": n, "seed": 11, "method": method}
    mc.update({car: {name: dist}} if name else {key: dist})
    x = np.array([r.values[key] for r in spec({"monte_carlo": mc}).runs()])
    mean, std = frozen.mean(), frozen.std()
    assert abs(x.mean() - mean) < 4 * std / np.sqrt(n)
    assert abs(x.std() / std - 1) < 0.08
    assert stats.kstest(x, frozen.cdf).pvalue > 1e-3
    if dist["dist"] == "truncnormal":
        assert x.min() >= 1.2e7
    if method == "latin-hypercube":
        # One sample in each of the n equal-probability strata.
        strata = np.floor(frozen.cdf(x) * n).astype(int)
        assert sorted(strata) == list(range(n))


def test_example_specs_are_valid():
    quick = SweepSpec.read(EXAMPLES / "sweep-quick.toml")
    assert len(quick.runs()) == 8
    assert len(SweepSpec.read(EXAMPLES / "sweep-study.toml").runs()) == 54
    mc = SweepSpec.read(EXAMPLES / "sweep-monte-carlo.toml")
    assert len(mc.runs()) == 32 and mc.monte_carlo.method == "latin-hypercube"


# -- sensitivity (synthetic results) ---------------------------------------------------------


def test_sensitivities_rank_the_parameters():
    s = spec(
        {
            "vary": {
                "speed": [60.0, 70.0, 80.0],
                "wear.coefficients": ["lower", "upper"],
                "track.friction": [0.3, 0.4],
            },
            "seeds": 2,
        }
    )
    runs = s.runs()
    recs = []
    for r in runs:
        v = r.values
        # Depth proportional to speed; the map doubles it; friction and seed do nothing
        # much.
        d = 1e-4 * v["speed"] / 70 * (2.0 if v["wear.coefficients"] == "upper" else 1.0)
        d *= 1 + 1e-3 * (v["track.seed"] - 1.5) + 1e-4 * (v["track.friction"] - 0.35)
        recs.append(
            sweep.RunRecord(
                r.index, r.id, dict(v), None, "done", max_depth={"motor": d, "unpowered": d / 2}
            )
        )
    res = sweep.SweepResult(s, Path("."), recs)
    sens = {(x.parameter, x.car): x for x in sweep.sensitivities(res)}
    sp = sens[("speed", "motor")]
    assert sp.numeric and sp.spearman > 0.4 and sp.src > 0.3 and res.r2["motor"] > 0.95
    assert sp.elasticity == pytest.approx(1.0, rel=1e-2)  # D proportional to speed
    wm = sens[("wear.coefficients", "unpowered")]
    assert not wm.numeric and wm.correlation_ratio > 0.8
    assert abs(sens[("track.friction", "motor")].spearman) < 0.1
    order = [k for k, _ in sweep.ranking(list(sens.values()))]
    assert order[:2] == ["wear.coefficients", "speed"] and set(order[2:]) == {
        "track.friction",
        "track.seed",
    }
    text = sweep.summary_markdown(res)
    assert "| 1 | wear.coefficients | eta |" in text and "Irregularity seeds" in text


# -- runs ----------------------------------------------------------------------------------


def depths(out, run_id):
    f = results.read(Path(out) / "runs" / run_id / "cycle.nc")
    return f["wear_depth"], f["profile_z"]


def assert_same_results(a, b):
    """The two sweeps' runs are bit-identical."""
    assert [r.id for r in a.records] == [r.id for r in b.records]
    for ra, rb in zip(a.records, b.records, strict=True):
        assert ra.status == rb.status == "done"
        assert ra.max_depth == rb.max_depth and ra.mileage == rb.mileage
        da, pa = depths(a.out, ra.id)
        db, pb = depths(b.out, rb.id)
        np.testing.assert_array_equal(da, db)
        np.testing.assert_array_equal(pa, pb)


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    return sweep.run_sweep(spec(TINY), out, backend="serial", progress=False)


@pytest.fixture(scope="module")
def client():
    from distributed import Client

    with sweep.local_cluster(2, 1) as cluster, Client(cluster) as c:
        yield c


def test_serial_sweep_writes_the_store(serial):
    out = serial.out
    assert serial.executed == 4 and serial.skipped == 0 and serial.complete
    table = pd.read_parquet(out / "summary.parquet")
    assert list(table["run_id"]) == [r.id for r in serial.records]
    assert list(table["status"]) == ["done"] * 4
    assert set(table.columns) >= {
        "unpowered.primary_kx",
        "track.seed",
        "max_depth_motor",
        "max_depth_unpowered",
        "mileage_unpowered",
        "wall_time",
    }
    assert table["max_depth_motor"].isna().all() and (table["max_depth_unpowered"] > 0).all()
    assert (table["mileage_unpowered"] == 1500e3).all()
    csv = pd.read_csv(out / "summary.csv")
    np.testing.assert_array_equal(csv["max_depth_unpowered"], table["max_depth_unpowered"])
    for r in serial.records:
        info = json.loads((out / "runs" / r.id / "run.json").read_text())
        assert info["status"] == "done" and info["config"]["cars"] == ["unpowered"]
        assert info["values"]["track.seed"] in (1, 2) and info["wall_time"] > 0
        d, _ = depths(out, r.id)
        assert np.nanmax(d) == pytest.approx(r.max_depth["unpowered"])
        assert not (out / "runs" / r.id / store.CHECKPOINT).exists()
    md = (out / "summary.md").read_text()
    assert "Sensitivity ranking" in md and "unpowered.primary_kx" in md
    for png in ("depth_vs_unpowered_primary_kx.png", "depth_vs_track_seed.png", "sensitivity.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    sweep_json = json.loads((out / "sweep.json").read_text())
    assert [r["run_id"] for r in sweep_json["runs"]] == [r.id for r in serial.records]


def rayon_probe():
    """Threads this process starts on its first rayon batch, and RAYON_NUM_THREADS."""
    from railwear import contact

    before = len(os.listdir("/proc/self/task"))
    n = np.full(20_000, 1.0)
    contact.fastsim_batch(6e-3 * n, 4e-3 * n, 7e4 * n, 5e-4 * n, 0 * n, 0 * n)
    return os.environ.get("RAYON_NUM_THREADS"), len(os.listdir("/proc/self/task")) - before


def test_workers_have_one_rayon_thread(client):
    env = client.run(lambda: os.environ.get("RAYON_NUM_THREADS"))
    assert len(env) == 2 and set(env.values()) == {"1"}
    if sys.platform.startswith("linux"):
        # A fresh worker's rayon pool really has one thread (on 2 cores it would have 2).
        from distributed import Client

        with sweep.local_cluster(1, 1) as cluster, Client(cluster) as c:
            assert list(c.run(rayon_probe).values()) == [("1", 1)]


def test_dask_sweep_on_two_workers_equals_the_serial_sweep(serial, client, tmp_path):
    r = sweep.run_sweep(spec(TINY), tmp_path, client=client, progress=False, figures=False)
    assert_same_results(r, serial)
    pids = {rec.pid for rec in r.records}
    assert os.getpid() not in pids and {rec.rayon_threads for rec in r.records} == {"1"}


def test_case_tasks_equal_the_serial_sweep(serial, client, tmp_path):
    # The (car, case) simulations as tasks, the steps in the client: the first two runs.
    data = {**TINY, "sweep": {"tasks": "cases"}, "vary": {"unpowered": {"primary_kx": [1.2e7]}}}
    r = sweep.run_sweep(spec(data), tmp_path, client=client, progress=False, figures=False)
    serial_part = sweep.SweepResult(serial.spec, serial.out, serial.records[:2])
    assert_same_results(r, serial_part)


def test_killing_a_worker_mid_sweep_still_completes_with_identical_results(
    serial, client, tmp_path
):
    done = {}

    def go():
        done["result"] = sweep.run_sweep(
            spec(TINY), tmp_path, client=client, progress=False, figures=False
        )

    thread = threading.Thread(target=go)
    thread.start()
    deadline = time.monotonic() + 120
    victim = None
    while victim is None:
        assert time.monotonic() < deadline and thread.is_alive()
        busy = {w: ks for w, ks in client.processing().items() if ks}
        if busy:
            time.sleep(1.0)  # well into the run (a run takes about 3 s)
            busy = {w: ks for w, ks in client.processing().items() if ks}
            if busy:
                victim = next(iter(busy.items()))
        time.sleep(0.05)
    addr, keys = victim
    pid = client.run(os.getpid, workers=[addr])[addr]
    os.kill(pid, signal.SIGKILL)
    thread.join(timeout=300)
    assert not thread.is_alive()
    r = done["result"]
    assert_same_results(r, serial)
    killed = {k.split("-")[2] for k in keys}
    for rec in r.records:
        if rec.id in killed:
            assert rec.pid != pid  # run again on another (or the restarted) worker


def test_an_interrupted_sweep_resumes_and_skips_finished_runs(serial, client, tmp_path):
    f = tmp_path / "tiny.toml"
    f.write_text(TINY_TOML)
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "railwear",
        "sweep",
        str(f),
        "--serial",
        "--no-figures",
        "--out",
        str(out),
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while not list(out.glob("runs/*/run.json")):
        assert proc.poll() is None, "the sweep ended before its first run"
        assert time.monotonic() < deadline
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    finished = {p.parent.name: p.read_bytes() for p in out.glob("runs/*/run.json")}
    assert 1 <= len(finished) < 4
    # The rest on Dask, the workers sending the results file back (as on a cluster that
    # does not share this folder).
    r = sweep.run_sweep(f, out, client=client, shared_storage=False, progress=False, figures=False)
    assert r.skipped == len(finished) and r.executed == 4 - len(finished)
    for run_id, data in finished.items():  # not run again
        assert (out / "runs" / run_id / "run.json").read_bytes() == data
    assert_same_results(r, serial)
    again = sweep.run_sweep(f, out, backend="serial", progress=False, figures=False)
    assert again.executed == 0 and again.skipped == 4


def test_a_failed_run_is_recorded_and_the_others_go_on(tmp_path):
    # At 250 m/s the unpowered car derails or lifts a wheel within a second of running.
    data = {"base": TINY_BASE, "vary": {"speed": [250.0, 300 / 3.6]}}
    seen = []
    r = sweep.run_sweep(
        spec(data), tmp_path, backend="serial", progress=lambda rec, n, t: seen.append((n, t))
    )
    bad, good = r.records
    assert bad.status == "failed" and bad.error_type == "SimulationError"
    assert "model error" in bad.message and not bad.max_depth
    assert good.status == "done" and good.max_depth["unpowered"] > 0
    assert seen == [(1, 2), (2, 2)] and r.complete
    info = json.loads((tmp_path / "runs" / bad.id / "run.json").read_text())
    assert info["status"] == "failed" and info["message"] == bad.message
    table = pd.read_parquet(tmp_path / "summary.parquet")
    assert list(table["status"]) == ["failed", "done"]
    assert "SimulationError" in (tmp_path / "summary.md").read_text()
    # A restart keeps the failed run; asked to, it runs it (only it) again.
    assert sweep.run_sweep(spec(data), tmp_path, backend="serial", progress=False).executed == 0
    retry = sweep.run_sweep(
        spec(data), tmp_path, backend="serial", progress=False, retry_failed=True, figures=False
    )
    assert retry.executed == 1 and retry.records[0].status == "failed"


def test_dask_backend_without_dask_names_the_extra(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(MissingDependencyError, match=r"railwear\[dask\]"):
        sweep.run_sweep(spec(TINY), tmp_path, backend="dask")
    with pytest.raises(MissingDependencyError, match=r"railwear\[dask\]"):
        sweep.local_cluster(2)


def test_cli_refuses_a_bad_spec_naming_the_field(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text("[vary]\nspeed = []\n")
    assert main(["sweep", str(f), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "vary.speed: empty list" in err and err.count("\n") == 1


def test_cli_dry_run_lists_the_runs(serial, capsys):
    f = serial.out / "tiny.toml"
    f.write_text(TINY_TOML)
    assert main(["sweep", str(f), "--dry-run", "--out", str(serial.out)]) == 0
    out = capsys.readouterr().out
    assert "4 runs" in out and out.count(" done ") == 4
    assert all(r.id in out for r in serial.records)


def test_an_error_other_than_a_model_error_is_recorded_and_run_again_on_restart(
    monkeypatch, tmp_path
):
    # A bug or a lost worker (no run is simulated here: the task is replaced).
    calls = []

    def task(payload):
        calls.append(payload["run_id"])
        if payload["config"]["speed"] == 70.0 and len(calls) == 1:
            raise RuntimeError("something broke")
        return {"status": "done", "max_depth": {"unpowered": 1e-5}, "mileage": {"unpowered": 1e6}}

    monkeypatch.setattr(sweep_backends, "_run_task", task)
    s = spec({"base": TINY_BASE, "vary": {"speed": [70.0, 80.0]}})
    r = sweep.run_sweep(s, tmp_path, backend="serial", progress=False, figures=False)
    assert [x.status for x in r.records] == ["error", "done"] and not r.complete
    assert r.records[0].error_type == "RuntimeError" and "something broke" in r.records[0].traceback
    again = sweep.run_sweep(s, tmp_path, backend="serial", progress=False, figures=False)
    assert again.executed == 1 and again.complete and calls[-1] == r.records[0].id


def test_the_module_docstring_example_is_a_valid_spec():
    import textwrap
    import tomllib

    from railwear import sweep_spec

    doc = sweep_spec.__doc__
    text = textwrap.dedent(doc[doc.index("    [sweep]") : doc.index("Everything is checked")])
    s = SweepSpec.from_dict(tomllib.loads(text))
    assert len(s.runs()) == 2 * 2 * 3 * 3 * 16
    cp = s.runs()[0].config.car_parameters
    assert cp["motor"]["primary_ky"] == 6.0e6 and cp["unpowered"]["yaw_damper_c1"] == 2.0e6


def test_the_readme_example_is_a_valid_spec():
    import tomllib
    from pathlib import Path

    readme = (Path(__file__).parents[1] / "README.md").read_text()
    blocks = re.findall(r"```toml\n(.*?)```", readme, flags=re.S)
    s = SweepSpec.from_dict(tomllib.loads(next(b for b in blocks if "[vary" in b)))
    assert len(s.runs()) == 2 * 2 * 2 * 16


def test_the_sensitivity_analysis_and_the_figures_do_not_import_the_sweep():
    # sweep_plots -> analysis and sweep -> (analysis, sweep_plots): no import cycle.
    code = (
        "import sys, railwear.sweep_plots, railwear.analysis; "
        "print('railwear.sweep' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
    assert sweep.sensitivities is analysis.sensitivities and sweep.CARS == analysis.CARS
