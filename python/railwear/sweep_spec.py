# Over 600 lines, one concept: a sweep spec read and expanded into its runs.
"""Sweep specifications: a base cycle, varied parameters, seeds and Monte Carlo samples.

A sweep is written in TOML (read with the standard library's :mod:`tomllib`)::

    [sweep]
    name = "yaw dampers"            # optional: title of the summary
    tasks = "cycles"                # or "cases": the (car, case) runs inside a cycle
    retries = 2                     # Dask retries of a task that raised (not a model error)

    [base]                          # one cycle: a preset, then any field of the Cycle
    preset = "quick"                # "quick" or "paper" (the default)
    cars = ["motor", "unpowered"]
    total_distance = 4500e3
    numerics.step_distance = 750e3  # a field of a part: track., wear. or numerics.
    motor.primary_ky = 6.0e6        # a car parameter (Car.preset("motor").parameter_table()) ...
    car.yaw_damper_c1 = 2.0e6       # ... of one car, or of every car in `cars`
    wheel_profile = "S1002"         # a built-in profile (LMA by default) or a profile file

    [vary]                          # listed values; every combination (or mode = "zip")
    speed = [69.4, 83.3]
    motor.yaw_damper_c1 = [1.2e6, 2.45e6]
    wear.coefficients = ["lower", "paper", "upper"]
    seeds = 3                       # irregularity seeds base track.seed, +1, +2 (or a list)

    [monte_carlo]                   # each combination again with each sample
    samples = 16
    seed = 7
    method = "random"               # or "latin-hypercube"
    track.friction = {dist = "uniform", low = 0.3, high = 0.45}
    unpowered.primary_kx = {dist = "normal", mean = 1.468e7, std = 1e6}
    track.irregularity_scale = {dist = "lognormal", median = 1.0, sigma = 0.2}
    car.primary_kz = {dist = "truncnormal", mean = 1.176e6, std = 2e5, low = 8e5}

Everything is checked before a run starts: an unknown table, field or car parameter, a
value of the wrong type, an empty list, a value out of range (through
:meth:`railwear.config.Cycle.validate` and the car files' own checks,
for every listed value, every Monte Carlo sample and every combination) is refused with
a :class:`railwear.errors.SpecError` whose message starts with the field, e.g.
``vary.motor.yaw_damper_c1: unknown parameter``; a field of the former flat configuration
(``wear_map``) is named with its path now (``wear.coefficients``).

:meth:`SweepSpec.runs` expands the spec into runs: the combinations of ``[vary]`` (in
the order written; the last one varies fastest), crossed with the seeds, crossed with the
Monte Carlo samples. Sample ``k`` has the same values in every combination (common random
numbers), and each parameter's samples depend only on the Monte Carlo seed and the
parameter's name (a numpy Generator seeded by both; inverse-CDF sampling), so adding a
parameter does not change the others'. Each run's id is a hash of its fully resolved
configuration (every field of the Cycle, with the wheel and rail profiles by their points
rather than their names or files): the same run in another sweep, or the same sweep
started again, has the same id. Profile files given relative to the spec are passed to
the cycle as absolute paths.
"""

from __future__ import annotations

import functools
import itertools
import math
import os
import tomllib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, cast

from railwear import car_model
from railwear.config import Cycle
from railwear.errors import InvalidArgumentError, SpecError
from railwear.profiles import Profile
from railwear.sweep_checks import (
    check_car_value,
    check_table,
    classify_key,
    convert_value,
    did_you_mean,
    flatten_table,
    is_float_hint,
    message_text,
    parameters_overlap,
    parse_distribution,
    profile_value,
    spec_error,
    type_name,
    values_text,
)
from railwear.sweep_parameters import (
    PROFILE_FIELDS,
    Distribution,
    MonteCarlo,
    Parameter,
    Run,
    cars_with_parameter,
    identity,
    run_id,
)

__all__ = ["PRESETS", "SWEEP_KEYS", "TABLES", "SweepSpec", "load_spec"]


#: Presets a ``[base]`` table starts from (``preset = ...``).
PRESETS = {"paper": Cycle.paper, "quick": Cycle.quick}
#: Keys of the ``[sweep]`` table.
SWEEP_KEYS = ("name", "description", "tasks", "retries")
TABLES = ("sweep", "base", "vary", "seeds", "monte_carlo")


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep specification (see the module docstring for the TOML form).

    Attributes
    ----------
    name
        Title of the sweep.
    description
        Free text.
    base
        The base cycle (a preset with the ``[base]`` fields and car parameters).
    vary
        Listed values per parameter, in the spec's order.
    mode
        ``"product"`` (every combination) or ``"zip"`` (the lists side by side).
    seeds
        Irregularity seeds crossed with the combinations, or None.
    monte_carlo
        The Monte Carlo table, or None.
    tasks
        Dask tasks: ``"cycles"`` (a whole cycle per task) or ``"cases"`` (the (car, case)
        simulations of each step; the cycles' steps run in the client).
    retries
        How often Dask retries a task that raised an error other than a model error.
    source
        The spec file, if read from one.
    base_dir
        Folder that relative profile paths start from.
    base_all_cars
        The base's car parameters given for every car (``car.NAME``).
    origins
        Where in the spec each base field was set (for messages).
    profile_paths
        Profile values as written (a relative file) and as passed to the cycle.

    """

    name: str
    base: Cycle
    vary: Mapping[Parameter, tuple[object, ...]] = field(default_factory=dict)
    mode: str = "product"
    seeds: tuple[int, ...] | None = None
    monte_carlo: MonteCarlo | None = None
    tasks: str = "cycles"
    retries: int = 2
    description: str = ""
    source: Path | None = None
    base_dir: Path = field(default_factory=Path.cwd)
    base_all_cars: Mapping[str, float] = field(default_factory=dict, repr=False)
    origins: Mapping[str, str] = field(default_factory=dict, repr=False)
    profile_paths: Mapping[str, str] = field(default_factory=dict, repr=False)

    @classmethod
    def read(cls, path: str | os.PathLike[str]) -> SweepSpec:
        """Read and validate a TOML sweep spec (relative profile files: from its folder)."""
        path = Path(path)
        try:
            text = path.read_text()
        except OSError as exc:
            raise SpecError(f"{path}: cannot read the sweep spec ({exc})", field=None) from exc
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise SpecError(f"{path}: not valid TOML ({exc})", field=None) from exc
        return cls.from_dict(data, name=path.stem, source=path, base_dir=path.parent)

    @classmethod
    def from_dict(
        cls,
        data: Mapping[str, Any],
        *,
        name: str = "sweep",
        source: Path | None = None,
        base_dir: str | os.PathLike[str] | None = None,
    ) -> SweepSpec:
        """Validate a spec given as the dict TOML would give; see :meth:`read`."""
        return _parse(data, name, source, Path.cwd() if base_dir is None else Path(base_dir))

    @property
    def parameters(self) -> tuple[Parameter, ...]:
        """Every varied parameter: ``[vary]``, the seeds (key ``seed``), ``[monte_carlo]``."""
        out = list(self.vary)
        if self.seeds is not None:
            out.append(_SEED)
        if self.monte_carlo is not None:
            out += list(self.monte_carlo.distributions)
        return tuple(out)

    def is_numeric(self, key: str) -> bool:
        """Whether the parameter ``key`` takes numbers with a meaningful order.

        Float fields and car parameters do (unless a listed value is ``none``); seeds,
        names and lists do not.
        """
        for p in self.parameters:
            if p.key != key:
                continue
            if p.key == _SEED.key:
                return False
            if self.monte_carlo is not None and p in self.monte_carlo.distributions:
                return True
            if p.kind == "car":
                return True
            values = self.vary.get(p, ())
            return is_float_hint(p.hint) and all(
                isinstance(v, int | float) and not isinstance(v, bool) for v in values
            )
        raise KeyError(key)

    def runs(self) -> list[Run]:
        """Expand the spec into its runs (validated when the spec was made)."""
        return list(self._runs)

    @functools.cached_property
    def _runs(self) -> tuple[Run, ...]:
        return tuple(_expand(self))

    def describe(self) -> list[str]:
        """Return one line per varied parameter: its values or distribution."""
        lines = []
        for p, values in self.vary.items():
            lines.append(f"{p.key}: {', '.join(message_text(v) for v in values)}")
        if self.seeds is not None:
            lines.append(f"seeds: {', '.join(str(s) for s in self.seeds)}")
        if self.monte_carlo is not None:
            mc = self.monte_carlo
            for p, d in mc.distributions.items():
                lines.append(
                    f"{p.key}: {d.describe()}, {mc.samples} {mc.method} samples (seed {mc.seed})"
                )
        return lines


_SEED = Parameter("track.seed", "field", "track.seed")


def load_spec(spec: SweepSpec | str | os.PathLike[str]) -> SweepSpec:
    """Return ``spec`` if it is a :class:`SweepSpec`, else read it from its TOML file."""
    return spec if isinstance(spec, SweepSpec) else SweepSpec.read(spec)


# -- parsing -------------------------------------------------------------------------------


def _parse(data: Mapping[str, Any], name: str, source: Path | None, base_dir: Path) -> SweepSpec:
    if not isinstance(data, Mapping):
        raise SpecError("the sweep spec must be a table", field=None)
    for key in data:
        if key not in TABLES:
            hint = did_you_mean(key, TABLES)
            raise spec_error(key, f"unknown table{hint}; a sweep spec has {', '.join(TABLES)}")
    sweep = check_table("sweep", data.get("sweep", {}))
    for key in sweep:
        if key not in SWEEP_KEYS:
            raise spec_error(f"sweep.{key}", f"unknown key; [sweep] takes {', '.join(SWEEP_KEYS)}")
    title = str(convert_value("sweep.name", str, sweep.get("name", name)))
    description = str(convert_value("sweep.description", str, sweep.get("description", "")))
    tasks = convert_value("sweep.tasks", str, sweep.get("tasks", "cycles"))
    if tasks not in ("cycles", "cases"):
        raise spec_error("sweep.tasks", f"must be cycles or cases, not {tasks!r}")
    retries = cast(int, convert_value("sweep.retries", int, sweep.get("retries", 2)))
    if retries < 0:
        raise spec_error("sweep.retries", f"must be >= 0, got {retries}")

    paths: dict[str, str] = {}
    base, all_cars, origins = _parse_base(check_table("base", data.get("base", {})), base_dir)
    vary_table = dict(check_table("vary", data.get("vary", {})))
    mode = convert_value("vary.mode", str, vary_table.pop("mode", "product"))
    if mode not in ("product", "zip"):
        raise spec_error("vary.mode", f"must be product or zip, not {mode!r}")
    seeds_value = data.get("seeds")
    seeds_path = "seeds"
    if "seeds" in vary_table:
        if seeds_value is not None:
            raise spec_error("vary.seeds", "the seeds are given twice (seeds and vary.seeds)")
        seeds_value, seeds_path = vary_table.pop("seeds"), "vary.seeds"
    vary = _parse_vary(vary_table, base, mode, base_dir, paths)
    seeds = None if seeds_value is None else _parse_seeds(seeds_path, seeds_value, base)
    if seeds is not None and _SEED in vary:
        raise spec_error(seeds_path, "the seeds are given twice (vary.seed and seeds)")
    mc = None
    if "monte_carlo" in data:
        mc = _parse_monte_carlo(check_table("monte_carlo", data["monte_carlo"]), base)
        for p in mc.distributions:
            clash = next((q for q in vary if parameters_overlap(p, q, base.cars)), None)
            if clash is not None:
                raise spec_error(f"monte_carlo.{p.key}", f"also varied as vary.{clash.key}")
            if p == _SEED and seeds is not None:
                raise spec_error("monte_carlo.seed", "the seeds are set by seeds")
    spec = SweepSpec(
        name=title,
        description=description,
        base=base,
        vary=vary,
        mode=mode,
        seeds=seeds,
        monte_carlo=mc,
        tasks=tasks,
        retries=retries,
        source=source,
        base_dir=base_dir,
        base_all_cars=all_cars,
        origins=origins,
        profile_paths=paths,
    )
    runs = spec.runs()  # every combination is valid, and distinct
    seen: dict[str, int] = {}
    for r in runs:
        if r.id in seen:
            raise spec_error(
                "vary",
                f"runs {seen[r.id]} and {r.index} resolve to the same configuration "
                f"({values_text(r.values)})",
            )
        seen[r.id] = r.index
    return spec


def _parse_base(
    table: Mapping[str, Any], base_dir: Path
) -> tuple[Cycle, dict[str, float], dict[str, str]]:
    table = dict(table)
    preset = convert_value("base.preset", str, table.pop("preset", "paper"))
    if preset not in PRESETS:
        raise spec_error("base.preset", f"unknown preset {preset!r} ({', '.join(PRESETS)})")
    config = PRESETS[preset]()
    fields: dict[str, object] = {}
    cars: dict[str, dict[str, float]] = {}
    origins: dict[str, str] = {}
    given = table.pop("car_parameters", None)
    if given is not None:
        for car, ov in check_table("base.car_parameters", given).items():
            for k, v in check_table(f"base.car_parameters.{car}", ov).items():
                table[f"{car}.{k}"] = v
    for path, parts, value in flatten_table(table, "base", lambda v: False):
        p = classify_key(path, parts, "[base]")
        if p.kind == "field":
            v = convert_value(path, p.hint, value)
            if p.name in PROFILE_FIELDS:
                v = profile_value(path, str(v), PROFILE_FIELDS[p.name], base_dir)[0]
            fields[p.name] = v
            origins[p.name] = path
        else:
            v = float(cast(float, convert_value(path, float, value)))
            assert p.car is not None  # a car parameter names its car (classify_key)
            check_car_value(path, p.name, v, p.car)
            cars.setdefault(p.car or "car", {})[p.name] = v
            origins[p.key] = path
    config = config.updated(fields)
    both = cars.pop("car", {})
    for car in cars:
        if car not in config.cars:
            raise spec_error(
                origins[f"{car}.{next(iter(cars[car]))}"],
                f"the {car} car is not in base.cars {list(config.cars)}",
            )
        for k in cars[car]:
            if k in both:
                raise spec_error(f"base.{car}.{k}", f"also set for both cars by base.car.{k}")
    overrides: dict[str, dict[str, float]] = {
        car: dict(config.car_parameters.get(car, {})) for car in config.car_parameters
    }
    for car in config.cars:
        merged = {**overrides.get(car, {}), **both, **cars.get(car, {})}
        if merged:
            overrides[car] = merged
    config = replace(config, car_parameters=overrides)
    _validate(config, lambda arg: origins.get(arg or "", f"base.{arg}" if arg else "base"))
    for name, kind in PROFILE_FIELDS.items():
        if name not in fields:  # the preset's, checked too
            profile_value(origins.get(name, f"base.{name}"), config.value(name), kind, base_dir)
    return config, both, origins


def _validate(config: Cycle, origin: Callable[[str | None], str]) -> None:
    try:
        config.validate()
    except InvalidArgumentError as exc:
        raise spec_error(origin(exc.argument), str(exc)) from exc


def _parse_vary(
    table: Mapping[str, Any], base: Cycle, mode: str, base_dir: Path, paths: dict[str, str]
) -> dict[Parameter, tuple[object, ...]]:
    vary: dict[Parameter, tuple[object, ...]] = {}
    for path, parts, value in flatten_table(table, "vary", lambda v: False):
        p = classify_key(path, parts, "[vary]")
        if p in vary:
            raise spec_error(path, "given twice")
        clash = next((q for q in vary if parameters_overlap(p, q, base.cars)), None)
        if clash is not None:
            raise spec_error(path, f"also varied as vary.{clash.key}")
        if not isinstance(value, list):
            raise spec_error(
                path,
                f"must be a list of values, not {type_name(value)} (a single value goes in [base])",
            )
        if not value:
            raise spec_error(path, "empty list")
        values: list[object] = []
        for i, v in enumerate(value):
            item = f"{path}[{i}]"
            if p.kind == "car":
                fv = float(cast(float, convert_value(item, float, v)))
                assert p.car is not None  # a car parameter names its car (classify_key)
                check_car_value(item, p.name, fv, p.car)
                if p.car in ("motor", "unpowered") and p.car not in base.cars:
                    raise spec_error(path, f"the {p.car} car is not in base.cars {list(base.cars)}")
                values.append(fv)
            else:
                cv = convert_value(item, p.hint, v)
                if p.name in PROFILE_FIELDS:
                    paths[str(cv)] = profile_value(item, str(cv), PROFILE_FIELDS[p.name], base_dir)[
                        0
                    ]
                run_value = paths.get(cv, cv) if isinstance(cv, str) else cv
                cand = base.updated({p.name: run_value})
                try:
                    cand.validate()
                except InvalidArgumentError as exc:
                    if exc.argument == p.name:
                        raise spec_error(item, str(exc)) from exc
                values.append(cv)
        for i, v in enumerate(values):
            if v in values[:i]:
                raise spec_error(f"{path}[{i}]", f"repeats the value {message_text(v)}")
        vary[p] = tuple(values)
    if mode == "zip" and vary:
        lengths = {p.key: len(v) for p, v in vary.items()}
        if len(set(lengths.values())) > 1:
            raise spec_error(
                "vary.mode",
                "zip needs lists of one length: "
                + ", ".join(f"{k} has {n}" for k, n in lengths.items()),
            )
    return vary


def _parse_seeds(path: str, value: object, base: Cycle) -> tuple[int, ...]:
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 1:
            raise spec_error(path, f"a count of seeds must be >= 1, got {value}")
        return tuple(base.track.seed + k for k in range(value))
    if not isinstance(value, list):
        raise spec_error(
            path, f"must be a count or a list of integer seeds, not {type_name(value)}"
        )
    if not value:
        raise spec_error(path, "empty list")
    seeds = []
    for i, s in enumerate(value):
        s = cast(int, convert_value(f"{path}[{i}]", int, s))
        if s < 0:
            raise spec_error(f"{path}[{i}]", f"must be >= 0, got {s}")
        if s in seeds:
            raise spec_error(f"{path}[{i}]", f"repeats the seed {s}")
        seeds.append(s)
    return tuple(seeds)


def _parse_monte_carlo(table: Mapping[str, Any], base: Cycle) -> MonteCarlo:
    table = dict(table)
    if "samples" not in table:
        raise spec_error("monte_carlo.samples", "missing (the number of samples)")
    samples = cast(int, convert_value("monte_carlo.samples", int, table.pop("samples")))
    if samples < 1:
        raise spec_error("monte_carlo.samples", f"must be >= 1, got {samples}")
    seed = cast(int, convert_value("monte_carlo.seed", int, table.pop("seed", 0)))
    if seed < 0:
        raise spec_error("monte_carlo.seed", f"must be >= 0, got {seed}")
    method = convert_value("monte_carlo.method", str, table.pop("method", "random"))
    if method not in ("random", "latin-hypercube"):
        raise spec_error("monte_carlo.method", f"must be random or latin-hypercube, not {method!r}")
    dists: dict[Parameter, Distribution] = {}
    for path, parts, value in flatten_table(table, "monte_carlo", lambda v: "dist" in v):
        p = classify_key(path, parts, "[monte_carlo]")
        if p.kind == "field" and not is_float_hint(p.hint):
            raise spec_error(
                path,
                f"only numeric parameters can be sampled ({p.key} is {p.hint}); list its values "
                "in [vary]" + (" or use seeds" if p == _SEED else ""),
            )
        if p.kind == "car" and p.car in ("motor", "unpowered") and p.car not in base.cars:
            raise spec_error(path, f"the {p.car} car is not in base.cars {list(base.cars)}")
        clash = next((q for q in dists if parameters_overlap(p, q, base.cars)), None)
        if clash is not None:
            raise spec_error(path, f"also sampled as monte_carlo.{clash.key}")
        dists[p] = parse_distribution(path, value)
    if not dists:
        raise spec_error(
            "monte_carlo", "no parameter to sample (e.g. track.friction = {dist = ...})"
        )
    mc = MonteCarlo(samples, seed, method, dists)
    for p, values in mc.sample().items():
        for k, v in enumerate(values):
            path = f"monte_carlo.{p.key}"
            fix = "; bound the distribution (uniform, or truncnormal with low and high)"
            if not math.isfinite(v):
                raise spec_error(path, f"sample {k} is not finite ({v}){fix}")
            if p.kind == "car":
                try:
                    for car in cars_with_parameter(p.name, car_model.PRESETS):
                        car_model.Car.preset(car, {p.name: float(v)})
                except InvalidArgumentError as exc:
                    raise spec_error(
                        path, f"sample {k} = {v:g} is out of range ({exc}){fix}"
                    ) from exc
            else:
                try:
                    base.updated({p.name: float(v)}).validate()
                except InvalidArgumentError as exc:
                    if exc.argument == p.name:
                        raise spec_error(path, f"sample {k} = {v:g}: {exc}{fix}") from exc
    return mc


# -- expansion -----------------------------------------------------------------------------


def _expand(spec: SweepSpec) -> list[Run]:
    origins = spec.origins
    keys = list(spec.vary)
    lists = [spec.vary[p] for p in keys]
    if not keys:
        combos: list[tuple[object, ...]] = [()]
    elif spec.mode == "zip":
        combos = list(zip(*lists, strict=True))
    else:
        combos = list(itertools.product(*lists))
    seeds: Sequence[int | None] = spec.seeds if spec.seeds is not None else (None,)
    mc = spec.monte_carlo
    samples = mc.sample() if mc is not None else {}
    n_samples = mc.samples if mc is not None else 0
    sample_ids: Sequence[int | None] = range(n_samples) if mc is not None else (None,)
    profs: dict[str, Profile] = {}
    runs: list[Run] = []
    for combo in combos:
        for seed in seeds:
            for k in sample_ids:
                assign: list[tuple[Parameter, object, str]] = [
                    (p, v, f"vary.{p.key}") for p, v in zip(keys, combo, strict=True)
                ]
                if seed is not None:
                    assign.append((_SEED, seed, "seeds"))
                if k is not None:
                    assign += [(p, float(s[k]), f"monte_carlo.{p.key}") for p, s in samples.items()]
                config, src = _resolve(spec, assign)

                def origin(arg: str | None, src: dict[str, str] = src) -> str:
                    if arg is None:
                        return "base"
                    return src.get(arg, origins.get(arg, f"base.{arg}"))

                where = values_text({p.key: v for p, v, _ in assign})
                try:
                    config.validate()
                except InvalidArgumentError as exc:
                    raise spec_error(
                        origin(exc.argument), f"{exc} (in the run with {where})"
                    ) from exc
                used = {}
                for name, kind in PROFILE_FIELDS.items():
                    text = config.value(name)
                    if text not in profs:
                        profs[text] = profile_value(origin(name), text, kind, spec.base_dir)[1]
                    used[name] = profs[text]
                ident = identity(config, used)
                runs.append(
                    Run(
                        index=len(runs),
                        id=run_id(ident),
                        config=config,
                        identity=ident,
                        wheel_profile=used.get("wheel_profile"),
                        rail_profile=used.get("rail_profile"),
                        values={p.key: v for p, v, _ in assign},
                        sample=k,
                    )
                )
    return runs


def _resolve(
    spec: SweepSpec, assign: Sequence[tuple[Parameter, object, str]]
) -> tuple[Cycle, dict[str, str]]:
    """Apply the assignments to the base: fields first, then car parameters."""
    base = spec.base
    fields: dict[str, object] = {}
    src: dict[str, str] = {}
    for p, v, where in assign:
        if p.kind == "field":
            if p.name in PROFILE_FIELDS and isinstance(v, str):
                v = spec.profile_paths.get(v, v)
            fields[p.name] = v
            src[p.name] = where
    config = base.updated(fields) if fields else base
    overrides = {
        c: {**spec.base_all_cars, **config.car_parameters.get(c, {})}
        for c in config.cars
        if spec.base_all_cars or config.car_parameters.get(c)
    }
    for p, v, where in assign:
        if p.kind == "car":
            for car in p.cars(config.cars):
                overrides.setdefault(car, {})[p.name] = float(cast(float, v))
            src["car_parameters"] = where
    return replace(config, car_parameters=overrides), src
