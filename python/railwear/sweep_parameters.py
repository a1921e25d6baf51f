"""What a sweep sets and runs: its parameters, distributions and runs, and their checks.

A sweep (:mod:`railwear.sweep_spec`) sets fields of the :class:`railwear.config.Cycle`
and car parameters (:class:`Parameter`), listed or sampled from stated distributions
(:class:`Distribution`, :class:`MonteCarlo`), and expands into runs (:class:`Run`), each
identified by a hash of its resolved configuration (:func:`identity`, :func:`run_id`).
The checks of single values are :mod:`railwear.sweep_checks`. Apart from the spec's
reading and expansion, so that the sweep's store and backends use these types without
the parser.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from railwear import car_model
from railwear.config import Cycle
from railwear.profiles import Profile

__all__ = [
    "CAR_PREFIXES",
    "DISTRIBUTIONS",
    "PROFILE_FIELDS",
    "Distribution",
    "MonteCarlo",
    "Parameter",
    "Run",
    "config_from_json",
    "config_to_json",
    "identity",
    "profile_digest",
    "run_id",
]

FloatArray = npt.NDArray[np.float64]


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


_HINTS = Cycle.fields()


@functools.cache
def _preset_parameters() -> dict[str, tuple[str, ...]]:
    """Return the parameter names of each built-in car's file."""
    return {c: tuple(car_model.Car.preset(c).parameters()) for c in car_model.PRESETS}


def car_parameter_names() -> tuple[str, ...]:
    """Return every parameter name of the built-in cars (each once, in file order).

    Returns
    -------
    tuple of str

    """
    return tuple(dict.fromkeys(n for names in _preset_parameters().values() for n in names))


def cars_with_parameter(name: str, cars: Sequence[str]) -> tuple[str, ...]:
    """Return the cars among ``cars`` that have the parameter ``name``.

    Built-in cars are looked up in their files; cars from other files are assumed to
    have it (their run checks).

    Parameters
    ----------
    name
        A car parameter's name.
    cars
        The cars' labels, or car files' paths.

    Returns
    -------
    tuple of str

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
            return cars_with_parameter(self.name, run_cars)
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


def config_to_json(config: Cycle) -> dict[str, Any]:
    """Return the cycle as JSON-ready data as a run writes it (:meth:`Cycle.written`)."""
    return json.loads(json.dumps(config.written()))


def config_from_json(data: Mapping[str, Any]) -> Cycle:
    """Rebuild a Cycle from :func:`config_to_json`'s data as a store wrote it.

    Through :meth:`Cycle.from_written`: data without ``contact_model`` was a Hertz run.
    """
    return Cycle.from_written(data)


def profile_digest(profile: Profile) -> str:
    """Return ``sha256:<hex>`` of a profile's kind and points."""
    h = hashlib.sha256(profile.kind.encode())
    h.update(np.ascontiguousarray(profile.y, dtype="<f8").tobytes())
    h.update(np.ascontiguousarray(profile.z, dtype="<f8").tobytes())
    return "sha256:" + h.hexdigest()


def identity(config: Cycle, profs: Mapping[str, Profile]) -> dict[str, Any]:
    """Return the data a run's id hashes: the configuration, profiles by their points.

    ``contact_model`` joined the cycle later; at ``"hertz"``, the model of every run before
    it, it is left out, so that the runs of stores written before it keep their ids.
    """
    data = config_to_json(config)
    if data.get("contact_model") == "hertz":
        del data["contact_model"]
    for name, prof in profs.items():
        data[name] = profile_digest(prof)
    return data


def run_id(ident: Mapping[str, Any]) -> str:
    """Return the stable id of a run from its :func:`identity`."""
    text = json.dumps(ident, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]
