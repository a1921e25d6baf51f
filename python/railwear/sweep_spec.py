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

import difflib
import functools
import hashlib
import itertools
import json
import math
import os
import tomllib
import types
import typing
import zlib
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from railwear import profiles, vehicle
from railwear.config import FLAT_FIELDS, GROUPS, Cycle
from railwear.errors import InvalidArgumentError, ProfileError, SpecError
from railwear.profiles import Profile

__all__ = [
    "CAR_PREFIXES",
    "DISTRIBUTIONS",
    "PRESETS",
    "Distribution",
    "MonteCarlo",
    "Parameter",
    "Run",
    "SweepSpec",
    "config_from_json",
    "config_to_json",
    "load_spec",
]

FloatArray = npt.NDArray[np.float64]

#: Presets a ``[base]`` table starts from (``preset = ...``).
PRESETS = {"paper": Cycle.paper, "quick": Cycle.quick}
#: Prefixes of car parameters: one car, or ``car`` for every car of the run's ``cars``.
CAR_PREFIXES = ("motor", "unpowered", "car")
#: Distributions of ``[monte_carlo]`` and their keys (truncnormal: ``low`` and/or ``high``).
DISTRIBUTIONS = {
    "normal": ("mean", "std"),
    "uniform": ("low", "high"),
    "lognormal": ("median", "sigma"),
    "truncnormal": ("mean", "std", "low", "high"),
}
#: Fields of the Cycle that name a profile (a built-in or a file), and the profile's kind.
PROFILE_FIELDS = {"wheel_profile": "wheel", "track.rail_profile": "rail"}
#: Keys of the ``[sweep]`` table.
SWEEP_KEYS = ("name", "description", "tasks", "retries")
TABLES = ("sweep", "base", "vary", "seeds", "monte_carlo")
_HINTS = Cycle.fields()
_FIELDS = tuple(_HINTS)


@functools.cache
def _preset_parameters() -> dict[str, tuple[str, ...]]:
    """Return the parameter names of each built-in car's file."""
    return {c: tuple(vehicle.Car.preset(c).parameters()) for c in vehicle.PRESETS}


def _car_parameter_names() -> tuple[str, ...]:
    """Every parameter name of the built-in cars (each once, in file order)."""
    return tuple(dict.fromkeys(n for names in _preset_parameters().values() for n in names))


def _cars_with(name: str, cars: Sequence[str]) -> tuple[str, ...]:
    """Return the cars among ``cars`` that have the parameter ``name``.

    Built-in cars are looked up in their files; cars from other files are assumed to
    have it (their run checks).
    """
    table = _preset_parameters()
    return tuple(c for c in cars if c not in table or name in table[c])


@dataclass(frozen=True)
class Parameter:
    """A parameter a sweep sets: a field of the Cycle or a car parameter.

    Attributes
    ----------
    key
        Its name in the spec and the results: ``"speed"``, ``"wear.scale"``,
        ``"motor.yaw_damper_c1"``, ``"car.primary_kx"`` (every car); ``"track.seed"`` for
        the seeds.
    kind
        ``"field"`` or ``"car"``.
    name
        The field's dotted path, or the car parameter.
    car
        For a car parameter: ``"motor"``, ``"unpowered"`` or ``"car"``.

    """

    key: str
    kind: Literal["field", "car"]
    name: str
    car: str | None = None

    @property
    def hint(self) -> object:
        """The type the parameter's values have (car parameters: float)."""
        return _HINTS[self.name] if self.kind == "field" else float

    def cars(self, run_cars: Sequence[str]) -> tuple[str, ...]:
        """Return the cars a car parameter applies to in a run with ``run_cars``."""
        if self.car == "car":
            # Every car of the run whose file has the parameter (a motor car's drive
            # parameters do not apply to an unpowered car).
            return _cars_with(self.name, run_cars)
        return (self.car,) if self.car else ()


@dataclass(frozen=True)
class Distribution:
    """A stated distribution of a Monte Carlo parameter.

    Attributes
    ----------
    dist
        ``"normal"`` (``mean``, ``std``), ``"uniform"`` (``low``, ``high``),
        ``"lognormal"`` (``median``, ``sigma``: the standard deviation of the logarithm)
        or ``"truncnormal"`` (``mean``, ``std`` of the normal before truncation, and
        ``low`` and/or ``high``).
    params
        The distribution's numbers by key.

    """

    dist: str
    params: Mapping[str, float]

    def frozen(self) -> Any:
        """Return the distribution as a frozen :mod:`scipy.stats` distribution."""
        from scipy import stats

        p = self.params
        if self.dist == "normal":
            return stats.norm(loc=p["mean"], scale=p["std"])
        if self.dist == "uniform":
            return stats.uniform(loc=p["low"], scale=p["high"] - p["low"])
        if self.dist == "lognormal":
            return stats.lognorm(s=p["sigma"], scale=p["median"])
        lo = (p.get("low", -math.inf) - p["mean"]) / p["std"]
        hi = (p.get("high", math.inf) - p["mean"]) / p["std"]
        return stats.truncnorm(lo, hi, loc=p["mean"], scale=p["std"])

    def ppf(self, u: npt.ArrayLike) -> FloatArray:
        """Return the quantiles at probabilities ``u`` (inverse-CDF sampling)."""
        return np.asarray(self.frozen().ppf(u), dtype=np.float64)

    def describe(self) -> str:
        """Return the distribution as text, e.g. ``normal(mean=1, std=0.1)``."""
        return f"{self.dist}(" + ", ".join(f"{k}={v:g}" for k, v in self.params.items()) + ")"


@dataclass(frozen=True)
class MonteCarlo:
    """The ``[monte_carlo]`` table: how many samples of which distributions.

    Attributes
    ----------
    samples
        Number of samples.
    seed
        Seed of the sampling (numpy Generator).
    method
        ``"random"`` (independent draws) or ``"latin-hypercube"`` (one draw in each of
        ``samples`` equal-probability strata per parameter, strata paired at random).
    distributions
        By parameter.

    """

    samples: int
    seed: int
    method: str
    distributions: Mapping[Parameter, Distribution]

    def sample(self) -> dict[Parameter, FloatArray]:
        """Return ``samples`` values per parameter, reproducibly.

        Each parameter has its own Generator, seeded by ``seed`` and the CRC-32 of its
        key: its samples do not depend on which other parameters are sampled.
        """
        out = {}
        n = self.samples
        for p, d in self.distributions.items():
            rng = np.random.default_rng([self.seed, zlib.crc32(p.key.encode())])
            if self.method == "latin-hypercube":
                u = (rng.permutation(n) + rng.random(n)) / n
            else:
                u = rng.random(n)
            # random() lies in [0, 1): keep the quantile finite at 0.
            u = np.where(u > 0.0, u, np.nextafter(0.0, 1.0))
            out[p] = d.ppf(u)
        return out


@dataclass(frozen=True)
class Run:
    """One run of a sweep: a fully resolved cycle.

    Attributes
    ----------
    index
        Position in the sweep (0-based).
    id
        Stable id: a hash of ``identity``.
    config
        The cycle (profile files as absolute paths).
    identity
        The configuration as JSON data, the profiles by the SHA-256 of their points.
    wheel_profile, rail_profile
        The new wheel profile and the rail profile, read once (their points go with the
        tasks).
    values
        The varied parameters' values by key (``[vary]``, ``"track.seed"`` from the seeds,
        ``[monte_carlo]``), in the spec's order.
    sample
        Monte Carlo sample index, or None.

    """

    index: int
    id: str
    config: Cycle
    identity: Mapping[str, Any] = field(repr=False, compare=False)
    wheel_profile: Profile | None = field(repr=False, compare=False)
    rail_profile: Profile | None = field(default=None, repr=False, compare=False)
    values: Mapping[str, object] = field(default_factory=dict)
    sample: int | None = None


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
            return _is_float_hint(p.hint) and all(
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
            lines.append(f"{p.key}: {', '.join(_text(v) for v in values)}")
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


def config_to_json(config: Cycle) -> dict[str, Any]:
    """Return the cycle as JSON-ready data (:meth:`Cycle.to_dict`)."""
    return json.loads(json.dumps(config.to_dict()))


def config_from_json(data: Mapping[str, Any]) -> Cycle:
    """Rebuild a Cycle from :func:`config_to_json`'s data (:meth:`Cycle.from_dict`)."""
    return Cycle.from_dict(data)


def profile_digest(profile: Profile) -> str:
    """Return ``sha256:<hex>`` of a profile's kind and points."""
    h = hashlib.sha256(profile.kind.encode())
    h.update(np.ascontiguousarray(profile.y, dtype="<f8").tobytes())
    h.update(np.ascontiguousarray(profile.z, dtype="<f8").tobytes())
    return "sha256:" + h.hexdigest()


def identity(config: Cycle, profs: Mapping[str, Profile]) -> dict[str, Any]:
    """Return the data a run's id hashes: the configuration, profiles by their points."""
    data = config_to_json(config)
    for name, prof in profs.items():
        data[name] = profile_digest(prof)
    return data


def run_id(ident: Mapping[str, Any]) -> str:
    """Return the stable id of a run from its :func:`identity`."""
    text = json.dumps(ident, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


# -- parsing -------------------------------------------------------------------------------


def _fail(path: str, message: str) -> SpecError:
    return SpecError(f"{path}: {message}", field=path)


def _is_float_hint(hint: object) -> bool:
    if hint is float:
        return True
    args = typing.get_args(hint)
    return _is_union(hint) and float in args and all(a in (float, type(None)) for a in args)


def _is_union(hint: object) -> bool:
    return isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union


def _text(value: object) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, tuple):
        return "+".join(str(v) for v in value)
    return "none" if value is None else str(value)


def _type_name(value: object) -> str:
    return f"{value!r}" if isinstance(value, str) else f"{value!r} ({type(value).__name__})"


def _convert(path: str, hint: object, value: object) -> object:
    """Return a TOML value as the type ``hint``, or raise SpecError naming ``path``."""
    if _is_union(hint):
        args = typing.get_args(hint)
        if type(None) in args and isinstance(value, str) and value.lower() == "none":
            return None
        others = [a for a in args if a is not type(None)]
        if len(others) == 1:
            return _convert(path, others[0], value)
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            return _raise(path, f"must be a number, not {_type_name(value)}")
        if not math.isfinite(value):
            return _raise(path, f"must be a finite number, not {value!r}")
        return float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            return _raise(path, f"must be an integer, not {_type_name(value)}")
        return value
    if hint is bool:
        if not isinstance(value, bool):
            return _raise(path, f"must be true or false, not {_type_name(value)}")
        return value
    if hint is str:
        if not isinstance(value, str):
            return _raise(path, f"must be a string, not {_type_name(value)}")
        return value
    origin = typing.get_origin(hint)
    if origin is tuple:
        args = typing.get_args(hint)
        item = args[0] if args else object
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list):
            return _raise(path, f"must be a list, not {_type_name(value)}")
        return tuple(_convert(f"{path}[{i}]", item, v) for i, v in enumerate(value))
    return value


def _raise(path: str, message: str) -> typing.NoReturn:
    raise _fail(path, message)


def _did_you_mean(name: str, choices: Sequence[str], prefix: str = "") -> str:
    close = difflib.get_close_matches(name, choices, n=1)
    return f" (did you mean {prefix}{close[0]}?)" if close else ""


def _classify(path: str, parts: Sequence[str], where: str) -> Parameter:
    """Return the parameter a (dotted) key names, or raise SpecError naming ``path``."""
    if len(parts) == 2 and parts[0] in CAR_PREFIXES:
        car, name = parts
        names = _car_parameter_names()
        if name not in names:
            hint = _did_you_mean(name, names, f"{car}.")
            raise _fail(
                path,
                f"unknown parameter{hint}; the car parameters are listed by "
                "railwear.vehicle.Car.preset(name).parameter_table()",
            )
        return Parameter(".".join(parts), "car", name, car)
    if len(parts) == 1:
        name = parts[0]
        if name == "car_parameters":
            raise _fail(path, "set car parameters as motor.NAME, unpowered.NAME or car.NAME")
        if name in _car_parameter_names():
            raise _fail(
                path,
                f"unknown parameter: {name} is a car parameter, write motor.{name}, "
                f"unpowered.{name} or car.{name} (both cars)",
            )
        if name in FLAT_FIELDS:
            raise _fail(path, f"unknown parameter: {name} is now {FLAT_FIELDS[name]}")
    dotted = ".".join(parts)
    if dotted in _FIELDS:
        return Parameter(dotted, "field", dotted)
    if parts[0] in GROUPS:
        hint = _did_you_mean(dotted, _FIELDS)
        raise _fail(path, f"unknown field{hint}; {parts[0]} has {_part_fields(parts[0])}")
    if len(parts) == 1:
        hint = _did_you_mean(dotted, _FIELDS)
        raise _fail(
            path,
            f"unknown parameter{hint}; {where} takes the Cycle's fields (track., wear. and "
            "numerics. for its parts) and car parameters as motor.NAME, unpowered.NAME or "
            "car.NAME",
        )
    raise _fail(
        path, "unknown parameter; car parameters are written motor.NAME, unpowered.NAME or car.NAME"
    )


def _part_fields(part: str) -> str:
    return ", ".join(k.split(".", 1)[1] for k in _FIELDS if k.startswith(part + "."))


def _flatten(
    table: Mapping[str, Any], prefix: str, leaf: Callable[[Mapping[str, Any]], bool]
) -> Iterator[tuple[str, list[str], Any]]:
    """Yield ``(path, parts, value)`` for the entries of a table, car tables opened."""
    for key, value in table.items():
        parts = key.split(".")
        # A car's table or a part's ([vary.wear] or wear = {...}); a part's field given as
        # a dotted key holds its value (a distribution table in [monte_carlo]).
        opens = parts[0] in CAR_PREFIXES or (parts[0] in GROUPS and len(parts) == 1)
        if isinstance(value, Mapping) and not leaf(value) and opens:
            if len(parts) != 1:
                raise _fail(f"{prefix}.{key}", "unknown parameter")
            for sub, v in value.items():
                yield f"{prefix}.{key}.{sub}", [key, *sub.split(".")], v
        else:
            yield f"{prefix}.{key}", parts, value


def _check_table(path: str, value: object) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise _fail(path, f"must be a table, not {_type_name(value)}")
    return value


def _parse(data: Mapping[str, Any], name: str, source: Path | None, base_dir: Path) -> SweepSpec:
    if not isinstance(data, Mapping):
        raise SpecError("the sweep spec must be a table", field=None)
    for key in data:
        if key not in TABLES:
            hint = _did_you_mean(key, TABLES)
            raise _fail(key, f"unknown table{hint}; a sweep spec has {', '.join(TABLES)}")
    sweep = _check_table("sweep", data.get("sweep", {}))
    for key in sweep:
        if key not in SWEEP_KEYS:
            raise _fail(f"sweep.{key}", f"unknown key; [sweep] takes {', '.join(SWEEP_KEYS)}")
    title = str(_convert("sweep.name", str, sweep.get("name", name)))
    description = str(_convert("sweep.description", str, sweep.get("description", "")))
    tasks = _convert("sweep.tasks", str, sweep.get("tasks", "cycles"))
    if tasks not in ("cycles", "cases"):
        raise _fail("sweep.tasks", f"must be cycles or cases, not {tasks!r}")
    retries = _convert("sweep.retries", int, sweep.get("retries", 2))
    if retries < 0:  # type: ignore[operator]
        raise _fail("sweep.retries", f"must be >= 0, got {retries}")

    paths: dict[str, str] = {}
    base, all_cars, origins = _parse_base(_check_table("base", data.get("base", {})), base_dir)
    vary_table = dict(_check_table("vary", data.get("vary", {})))
    mode = _convert("vary.mode", str, vary_table.pop("mode", "product"))
    if mode not in ("product", "zip"):
        raise _fail("vary.mode", f"must be product or zip, not {mode!r}")
    seeds_value = data.get("seeds")
    seeds_path = "seeds"
    if "seeds" in vary_table:
        if seeds_value is not None:
            raise _fail("vary.seeds", "the seeds are given twice (seeds and vary.seeds)")
        seeds_value, seeds_path = vary_table.pop("seeds"), "vary.seeds"
    vary = _parse_vary(vary_table, base, mode, base_dir, paths)  # type: ignore[arg-type]
    seeds = None if seeds_value is None else _parse_seeds(seeds_path, seeds_value, base)
    if seeds is not None and _SEED in vary:
        raise _fail(seeds_path, "the seeds are given twice (vary.seed and seeds)")
    mc = None
    if "monte_carlo" in data:
        mc = _parse_monte_carlo(_check_table("monte_carlo", data["monte_carlo"]), base)
        for p in mc.distributions:
            clash = next((q for q in vary if _overlaps(p, q, base.cars)), None)
            if clash is not None:
                raise _fail(f"monte_carlo.{p.key}", f"also varied as vary.{clash.key}")
            if p == _SEED and seeds is not None:
                raise _fail("monte_carlo.seed", "the seeds are set by seeds")
    spec = SweepSpec(
        name=title,
        description=description,
        base=base,
        vary=vary,
        mode=mode,  # type: ignore[arg-type]
        seeds=seeds,
        monte_carlo=mc,
        tasks=tasks,  # type: ignore[arg-type]
        retries=retries,  # type: ignore[arg-type]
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
            raise _fail(
                "vary",
                f"runs {seen[r.id]} and {r.index} resolve to the same configuration "
                f"({_values_text(r.values)})",
            )
        seen[r.id] = r.index
    return spec


def _values_text(values: Mapping[str, object]) -> str:
    return ", ".join(f"{k} = {_text(v)}" for k, v in values.items()) or "the base"


def _overlaps(p: Parameter, q: Parameter, cars: Sequence[str]) -> bool:
    if p.kind != q.kind or p.name != q.name:
        return False
    if p.kind != "car":
        return True
    return bool(set(p.cars(cars)) & set(q.cars(cars))) or "car" in (p.car, q.car)


def _parse_base(
    table: Mapping[str, Any], base_dir: Path
) -> tuple[Cycle, dict[str, float], dict[str, str]]:
    table = dict(table)
    preset = _convert("base.preset", str, table.pop("preset", "paper"))
    if preset not in PRESETS:
        raise _fail("base.preset", f"unknown preset {preset!r} ({', '.join(PRESETS)})")
    config = PRESETS[preset]()  # type: ignore[index]
    fields: dict[str, object] = {}
    cars: dict[str, dict[str, float]] = {}
    origins: dict[str, str] = {}
    given = table.pop("car_parameters", None)
    if given is not None:
        for car, ov in _check_table("base.car_parameters", given).items():
            for k, v in _check_table(f"base.car_parameters.{car}", ov).items():
                table[f"{car}.{k}"] = v
    for path, parts, value in _flatten(table, "base", lambda v: False):
        p = _classify(path, parts, "[base]")
        if p.kind == "field":
            v = _convert(path, p.hint, value)
            if p.name in PROFILE_FIELDS:
                v = _profile_value(path, str(v), PROFILE_FIELDS[p.name], base_dir)[0]
            fields[p.name] = v
            origins[p.name] = path
        else:
            v = float(_convert(path, float, value))  # type: ignore[arg-type]
            _check_car_value(path, p.name, v, p.car)
            cars.setdefault(p.car or "car", {})[p.name] = v
            origins[p.key] = path
    config = config.updated(fields)
    both = cars.pop("car", {})
    for car in cars:
        if car not in config.cars:
            raise _fail(
                origins[f"{car}.{next(iter(cars[car]))}"],
                f"the {car} car is not in base.cars {list(config.cars)}",
            )
        for k in cars[car]:
            if k in both:
                raise _fail(f"base.{car}.{k}", f"also set for both cars by base.car.{k}")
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
            _profile_value(origins.get(name, f"base.{name}"), config.value(name), kind, base_dir)
    return config, both, origins


def _validate(config: Cycle, origin: Callable[[str | None], str]) -> None:
    try:
        config.validate()
    except InvalidArgumentError as exc:
        raise _fail(origin(exc.argument), str(exc)) from exc


def _check_car_value(path: str, name: str, value: float, car: str = "car") -> None:
    """Check ``value`` of the car parameter ``name`` in the built-in car ``car``.

    For ``"car"``, in every built-in car that has it.
    """
    cars = _cars_with(name, vehicle.PRESETS) if car == "car" else (car,)
    try:
        for c in cars:
            if c in vehicle.PRESETS:
                vehicle.Car.preset(c, {name: value})
    except InvalidArgumentError as exc:
        raise _fail(path, str(exc)) from exc


def _profile_value(path: str, value: str, kind: str, base_dir: Path) -> tuple[str, Profile]:
    """Return a profile field's value for the cycle, and the profile; or raise SpecError.

    A file (a profile suffix or a folder in the value, as for
    :func:`railwear.profiles.resolve`) relative to the spec becomes an absolute path.
    """
    text = value
    if profiles.names_a_file(value):
        file = Path(value)
        text = str(file if file.is_absolute() else (base_dir / file).resolve())
        if not Path(text).is_file():
            raise _fail(path, f"no profile file {text}")
    try:
        prof = _resolve_profile(text)
    except ProfileError as exc:
        raise _fail(path, str(exc)) from exc
    if prof.kind != kind:
        raise _fail(path, f"{value!r} is a {prof.kind} profile, not a {kind}")
    return text, prof


@functools.lru_cache(maxsize=64)
def _resolve_profile(text: str) -> Profile:
    return profiles.resolve(text)


def _parse_vary(
    table: Mapping[str, Any], base: Cycle, mode: str, base_dir: Path, paths: dict[str, str]
) -> dict[Parameter, tuple[object, ...]]:
    vary: dict[Parameter, tuple[object, ...]] = {}
    for path, parts, value in _flatten(table, "vary", lambda v: False):
        p = _classify(path, parts, "[vary]")
        if p in vary:
            raise _fail(path, "given twice")
        clash = next((q for q in vary if _overlaps(p, q, base.cars)), None)
        if clash is not None:
            raise _fail(path, f"also varied as vary.{clash.key}")
        if not isinstance(value, list):
            raise _fail(
                path,
                f"must be a list of values, not {_type_name(value)} (a single value goes in "
                "[base])",
            )
        if not value:
            raise _fail(path, "empty list")
        values = []
        for i, v in enumerate(value):
            item = f"{path}[{i}]"
            if p.kind == "car":
                fv = float(_convert(item, float, v))  # type: ignore[arg-type]
                _check_car_value(item, p.name, fv, p.car)
                if p.car in ("motor", "unpowered") and p.car not in base.cars:
                    raise _fail(path, f"the {p.car} car is not in base.cars {list(base.cars)}")
                values.append(fv)
            else:
                cv = _convert(item, p.hint, v)
                if p.name in PROFILE_FIELDS:
                    paths[str(cv)] = _profile_value(
                        item, str(cv), PROFILE_FIELDS[p.name], base_dir
                    )[0]
                run_value = paths.get(cv, cv) if isinstance(cv, str) else cv
                cand = base.updated({p.name: run_value})
                try:
                    cand.validate()
                except InvalidArgumentError as exc:
                    if exc.argument == p.name:
                        raise _fail(item, str(exc)) from exc
                values.append(cv)
        for i, v in enumerate(values):
            if v in values[:i]:
                raise _fail(f"{path}[{i}]", f"repeats the value {_text(v)}")
        vary[p] = tuple(values)
    if mode == "zip" and vary:
        lengths = {p.key: len(v) for p, v in vary.items()}
        if len(set(lengths.values())) > 1:
            raise _fail(
                "vary.mode",
                "zip needs lists of one length: "
                + ", ".join(f"{k} has {n}" for k, n in lengths.items()),
            )
    return vary


def _parse_seeds(path: str, value: object, base: Cycle) -> tuple[int, ...]:
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 1:
            raise _fail(path, f"a count of seeds must be >= 1, got {value}")
        return tuple(base.track.seed + k for k in range(value))
    if not isinstance(value, list):
        raise _fail(path, f"must be a count or a list of integer seeds, not {_type_name(value)}")
    if not value:
        raise _fail(path, "empty list")
    seeds = []
    for i, s in enumerate(value):
        s = _convert(f"{path}[{i}]", int, s)
        if s < 0:  # type: ignore[operator]
            raise _fail(f"{path}[{i}]", f"must be >= 0, got {s}")
        if s in seeds:
            raise _fail(f"{path}[{i}]", f"repeats the seed {s}")
        seeds.append(s)
    return tuple(seeds)  # type: ignore[arg-type]


def _parse_monte_carlo(table: Mapping[str, Any], base: Cycle) -> MonteCarlo:
    table = dict(table)
    if "samples" not in table:
        raise _fail("monte_carlo.samples", "missing (the number of samples)")
    samples = _convert("monte_carlo.samples", int, table.pop("samples"))
    if samples < 1:  # type: ignore[operator]
        raise _fail("monte_carlo.samples", f"must be >= 1, got {samples}")
    seed = _convert("monte_carlo.seed", int, table.pop("seed", 0))
    if seed < 0:  # type: ignore[operator]
        raise _fail("monte_carlo.seed", f"must be >= 0, got {seed}")
    method = _convert("monte_carlo.method", str, table.pop("method", "random"))
    if method not in ("random", "latin-hypercube"):
        raise _fail("monte_carlo.method", f"must be random or latin-hypercube, not {method!r}")
    dists: dict[Parameter, Distribution] = {}
    for path, parts, value in _flatten(table, "monte_carlo", lambda v: "dist" in v):
        p = _classify(path, parts, "[monte_carlo]")
        if p.kind == "field" and not _is_float_hint(p.hint):
            raise _fail(
                path,
                f"only numeric parameters can be sampled ({p.key} is {p.hint}); list its values "
                "in [vary]" + (" or use seeds" if p == _SEED else ""),
            )
        if p.kind == "car" and p.car in ("motor", "unpowered") and p.car not in base.cars:
            raise _fail(path, f"the {p.car} car is not in base.cars {list(base.cars)}")
        clash = next((q for q in dists if _overlaps(p, q, base.cars)), None)
        if clash is not None:
            raise _fail(path, f"also sampled as monte_carlo.{clash.key}")
        dists[p] = _parse_distribution(path, value)
    if not dists:
        raise _fail("monte_carlo", "no parameter to sample (e.g. track.friction = {dist = ...})")
    mc = MonteCarlo(samples, seed, method, dists)  # type: ignore[arg-type]
    for p, values in mc.sample().items():
        for k, v in enumerate(values):
            path = f"monte_carlo.{p.key}"
            fix = "; bound the distribution (uniform, or truncnormal with low and high)"
            if not math.isfinite(v):
                raise _fail(path, f"sample {k} is not finite ({v}){fix}")
            if p.kind == "car":
                try:
                    for car in _cars_with(p.name, vehicle.PRESETS):
                        vehicle.Car.preset(car, {p.name: float(v)})
                except InvalidArgumentError as exc:
                    raise _fail(path, f"sample {k} = {v:g} is out of range ({exc}){fix}") from exc
            else:
                try:
                    base.updated({p.name: float(v)}).validate()
                except InvalidArgumentError as exc:
                    if exc.argument == p.name:
                        raise _fail(path, f"sample {k} = {v:g}: {exc}{fix}") from exc
    return mc


def _parse_distribution(path: str, value: object) -> Distribution:
    if not isinstance(value, Mapping):
        raise _fail(
            path,
            f'must be a distribution such as {{dist = "normal", mean = ..., std = ...}}, not '
            f"{_type_name(value)}",
        )
    if "dist" not in value:
        raise _fail(f"{path}.dist", f"missing ({', '.join(DISTRIBUTIONS)})")
    dist = _convert(f"{path}.dist", str, value["dist"])
    if dist not in DISTRIBUTIONS:
        raise _fail(f"{path}.dist", f"unknown distribution {dist!r} ({', '.join(DISTRIBUTIONS)})")
    keys = DISTRIBUTIONS[dist]  # type: ignore[index]
    params: dict[str, float] = {}
    for k, v in value.items():
        if k == "dist":
            continue
        if k not in keys:
            raise _fail(f"{path}.{k}", f"unknown key for a {dist} distribution ({', '.join(keys)})")
        params[k] = float(_convert(f"{path}.{k}", float, v))  # type: ignore[arg-type]
    required = ("mean", "std") if dist == "truncnormal" else keys
    for k in required:
        if k not in params:
            raise _fail(
                f"{path}.{k}", f"missing (a {dist} distribution needs {' and '.join(required)})"
            )
    for k in ("std", "sigma", "median"):
        if k in params and not params[k] > 0:
            raise _fail(f"{path}.{k}", f"must be > 0, got {params[k]:g}")
    if dist == "truncnormal" and "low" not in params and "high" not in params:
        raise _fail(path, "a truncnormal distribution needs low, high or both")
    if "low" in params and "high" in params and not params["high"] > params["low"]:
        raise _fail(f"{path}.high", f"must be > low ({params['low']:g}), got {params['high']:g}")
    d = Distribution(dist, params)  # type: ignore[arg-type]
    if dist == "truncnormal":
        from scipy.special import ndtr

        lo = (params.get("low", -math.inf) - params["mean"]) / params["std"]
        hi = (params.get("high", math.inf) - params["mean"]) / params["std"]
        if min(ndtr(hi) - ndtr(lo), ndtr(-lo) - ndtr(-hi)) < 1e-9:
            raise _fail(path, "the interval low..high holds almost none of the normal distribution")
    return d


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
    runs = []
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

                where = _values_text({p.key: v for p, v, _ in assign})
                try:
                    config.validate()
                except InvalidArgumentError as exc:
                    raise _fail(origin(exc.argument), f"{exc} (in the run with {where})") from exc
                used = {}
                for name, kind in PROFILE_FIELDS.items():
                    text = config.value(name)
                    if text not in profs:
                        profs[text] = _profile_value(origin(name), text, kind, spec.base_dir)[1]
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
                overrides.setdefault(car, {})[p.name] = float(v)  # type: ignore[arg-type]
            src["car_parameters"] = where
    return replace(config, car_parameters=overrides), src
