"""The checks of a sweep spec's single values, each failure a SpecError naming the field.

A TOML value converted to a Cycle field's type (:func:`convert_value`), a table
(:func:`check_table`), a profile (:func:`profile_value`), a car parameter in range
(:func:`check_car_value`), a distribution (:func:`parse_distribution`), a key classified
as the parameter it names (:func:`classify_key`); each failure is a
:class:`railwear.errors.SpecError` whose message starts with the spec's field
(:func:`spec_error`). What :mod:`railwear.sweep_spec` reads a spec with; the types they
return are :mod:`railwear.sweep_parameters`.
"""

from __future__ import annotations

import difflib
import functools
import math
import types
import typing
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any, cast

from railwear import car_model, profiles
from railwear.config import FLAT_FIELDS, GROUPS, Cycle
from railwear.errors import InvalidArgumentError, ProfileError, SpecError
from railwear.profiles import Profile
from railwear.sweep_parameters import (
    CAR_PREFIXES,
    DISTRIBUTIONS,
    Distribution,
    Parameter,
    car_parameter_names,
    cars_with_parameter,
)

#: The Cycle's fields by their paths (``speed``, ``wear.scale``).
_FIELDS = tuple(Cycle.fields())


def spec_error(path: str, message: str) -> SpecError:
    """Return the SpecError of the spec's field ``path``: ``"path: message"``.

    Parameters
    ----------
    path
        The spec's field.
    message
        What is wrong with it.

    Returns
    -------
    SpecError

    """
    return SpecError(f"{path}: {message}", field=path)


def is_float_hint(hint: object) -> bool:
    """Return whether a field's type ``hint`` is float (or float or None).

    Parameters
    ----------
    hint
        The field's annotation.

    Returns
    -------
    bool

    """
    if hint is float:
        return True
    args = typing.get_args(hint)
    return _is_union(hint) and float in args and all(a in (float, type(None)) for a in args)


def _is_union(hint: object) -> bool:
    return isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union


def message_text(value: object) -> str:
    """Return a value as the spec's messages print it (``0.3``, ``a+b``, ``none``).

    Parameters
    ----------
    value
        A parameter's value.

    Returns
    -------
    str

    """
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, tuple):
        return "+".join(str(v) for v in value)
    return "none" if value is None else str(value)


def type_name(value: object) -> str:
    """Return a TOML value with its type, for a message: ``'x'`` or ``3 (int)``.

    Parameters
    ----------
    value
        The TOML value.

    Returns
    -------
    str

    """
    return f"{value!r}" if isinstance(value, str) else f"{value!r} ({type(value).__name__})"


def convert_value(path: str, hint: object, value: object) -> object:
    """Return a TOML value as the type ``hint``, or raise SpecError naming ``path``.

    Parameters
    ----------
    path
        The spec's field, for the error.
    hint
        The field's type (a Cycle field's annotation).
    value
        The TOML value.

    Returns
    -------
    object

    """
    if _is_union(hint):
        args = typing.get_args(hint)
        if type(None) in args and isinstance(value, str) and value.lower() == "none":
            return None
        others = [a for a in args if a is not type(None)]
        if len(others) == 1:
            return convert_value(path, others[0], value)
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            return _raise(path, f"must be a number, not {type_name(value)}")
        if not math.isfinite(value):
            return _raise(path, f"must be a finite number, not {value!r}")
        return float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            return _raise(path, f"must be an integer, not {type_name(value)}")
        return value
    if hint is bool:
        if not isinstance(value, bool):
            return _raise(path, f"must be true or false, not {type_name(value)}")
        return value
    if hint is str:
        if not isinstance(value, str):
            return _raise(path, f"must be a string, not {type_name(value)}")
        return value
    origin = typing.get_origin(hint)
    if origin is tuple:
        args = typing.get_args(hint)
        item = args[0] if args else object
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list):
            return _raise(path, f"must be a list, not {type_name(value)}")
        return tuple(convert_value(f"{path}[{i}]", item, v) for i, v in enumerate(value))
    return value


def _raise(path: str, message: str) -> typing.NoReturn:
    raise spec_error(path, message)


def did_you_mean(name: str, choices: Sequence[str], prefix: str = "") -> str:
    """Return `` (did you mean X?)`` for the closest of ``choices`` to ``name``, or "".

    Parameters
    ----------
    name
        The name written.
    choices
        The known names.
    prefix
        Put before the suggestion (``"motor."``).

    Returns
    -------
    str

    """
    close = difflib.get_close_matches(name, choices, n=1)
    return f" (did you mean {prefix}{close[0]}?)" if close else ""


def check_table(path: str, value: object) -> Mapping[str, Any]:
    """Return ``value`` if it is a TOML table, else raise SpecError naming ``path``.

    Parameters
    ----------
    path
        The spec's field.
    value
        The TOML value.

    Returns
    -------
    Mapping

    """
    if not isinstance(value, Mapping):
        raise spec_error(path, f"must be a table, not {type_name(value)}")
    return value


def check_car_value(path: str, name: str, value: float, car: str = "car") -> None:
    """Check ``value`` of the car parameter ``name`` in the built-in car ``car``.

    For ``"car"``, in every built-in car that has it.

    Parameters
    ----------
    path
        The spec's field, for the error.
    name
        The car parameter.
    value
        Its value, SI units.
    car
        ``"motor"``, ``"unpowered"`` or ``"car"`` (every built-in car).

    Raises
    ------
    SpecError
        Naming ``path``: the value is out of the parameter's range.

    """
    cars = cars_with_parameter(name, car_model.PRESETS) if car == "car" else (car,)
    try:
        for c in cars:
            if c in car_model.PRESETS:
                car_model.Car.preset(c, {name: value})
    except InvalidArgumentError as exc:
        raise spec_error(path, str(exc)) from exc


def profile_value(path: str, value: str, kind: str, base_dir: Path) -> tuple[str, Profile]:
    """Return a profile field's value for the cycle, and the profile; or raise SpecError.

    A file (a profile suffix or a folder in the value, as for
    :func:`railwear.profiles.resolve`) relative to the spec becomes an absolute path.

    Parameters
    ----------
    path
        The spec's field.
    value
        A built-in profile's name or a file.
    kind
        ``"wheel"`` or ``"rail"``.
    base_dir
        The spec's folder.

    Returns
    -------
    tuple of (str, Profile)

    """
    text = value
    if profiles.names_a_file(value):
        file = Path(value)
        text = str(file if file.is_absolute() else (base_dir / file).resolve())
        if not Path(text).is_file():
            raise spec_error(path, f"no profile file {text}")
    try:
        prof = _resolve_profile(text)
    except ProfileError as exc:
        raise spec_error(path, str(exc)) from exc
    if prof.kind != kind:
        raise spec_error(path, f"{value!r} is a {prof.kind} profile, not a {kind}")
    return text, prof


@functools.lru_cache(maxsize=64)
def _resolve_profile(text: str) -> Profile:
    return profiles.resolve(text)


def parse_distribution(path: str, value: object) -> Distribution:
    """Return the distribution a ``[monte_carlo]`` table gives, or raise SpecError.

    Parameters
    ----------
    path
        The spec's field.
    value
        Its TOML value (``{dist = "normal", mean = ..., std = ...}``).

    Returns
    -------
    Distribution

    """
    if not isinstance(value, Mapping):
        raise spec_error(
            path,
            f'must be a distribution such as {{dist = "normal", mean = ..., std = ...}}, not '
            f"{type_name(value)}",
        )
    if "dist" not in value:
        raise spec_error(f"{path}.dist", f"missing ({', '.join(DISTRIBUTIONS)})")
    dist = convert_value(f"{path}.dist", str, value["dist"])
    if dist not in DISTRIBUTIONS:
        raise spec_error(
            f"{path}.dist", f"unknown distribution {dist!r} ({', '.join(DISTRIBUTIONS)})"
        )
    keys = DISTRIBUTIONS[dist]
    params: dict[str, float] = {}
    for k, v in value.items():
        if k == "dist":
            continue
        if k not in keys:
            raise spec_error(
                f"{path}.{k}", f"unknown key for a {dist} distribution ({', '.join(keys)})"
            )
        params[k] = float(cast(float, convert_value(f"{path}.{k}", float, v)))
    required = ("mean", "std") if dist == "truncnormal" else keys
    for k in required:
        if k not in params:
            raise spec_error(
                f"{path}.{k}", f"missing (a {dist} distribution needs {' and '.join(required)})"
            )
    for k in ("std", "sigma", "median"):
        if k in params and not params[k] > 0:
            raise spec_error(f"{path}.{k}", f"must be > 0, got {params[k]:g}")
    if dist == "truncnormal" and "low" not in params and "high" not in params:
        raise spec_error(path, "a truncnormal distribution needs low, high or both")
    if "low" in params and "high" in params and not params["high"] > params["low"]:
        raise spec_error(
            f"{path}.high", f"must be > low ({params['low']:g}), got {params['high']:g}"
        )
    d = Distribution(dist, params)
    if dist == "truncnormal":
        from scipy.special import ndtr

        lo = (params.get("low", -math.inf) - params["mean"]) / params["std"]
        hi = (params.get("high", math.inf) - params["mean"]) / params["std"]
        if min(ndtr(hi) - ndtr(lo), ndtr(-lo) - ndtr(-hi)) < 1e-9:
            raise spec_error(
                path, "the interval low..high holds almost none of the normal distribution"
            )
    return d


def classify_key(path: str, parts: Sequence[str], where: str) -> Parameter:
    """Return the parameter a (dotted) key names, or raise SpecError naming ``path``.

    Parameters
    ----------
    path
        The spec's field, for the error.
    parts
        The key split at its dots (``["motor", "yaw_damper_c1"]``, ``["wear", "scale"]``).
    where
        The table the key is in, for the error.

    Returns
    -------
    Parameter

    """
    if len(parts) == 2 and parts[0] in CAR_PREFIXES:
        car, name = parts
        names = car_parameter_names()
        if name not in names:
            hint = did_you_mean(name, names, f"{car}.")
            raise spec_error(
                path,
                f"unknown parameter{hint}; the car parameters are listed by "
                "railwear.car_model.Car.preset(name).parameter_table()",
            )
        return Parameter(".".join(parts), "car", name, car)
    if len(parts) == 1:
        name = parts[0]
        if name == "car_parameters":
            raise spec_error(path, "set car parameters as motor.NAME, unpowered.NAME or car.NAME")
        if name in car_parameter_names():
            raise spec_error(
                path,
                f"unknown parameter: {name} is a car parameter, write motor.{name}, "
                f"unpowered.{name} or car.{name} (both cars)",
            )
        if name in FLAT_FIELDS:
            raise spec_error(path, f"unknown parameter: {name} is now {FLAT_FIELDS[name]}")
    dotted = ".".join(parts)
    if dotted in _FIELDS:
        return Parameter(dotted, "field", dotted)
    if parts[0] in GROUPS:
        hint = did_you_mean(dotted, _FIELDS)
        raise spec_error(path, f"unknown field{hint}; {parts[0]} has {_part_fields(parts[0])}")
    if len(parts) == 1:
        hint = did_you_mean(dotted, _FIELDS)
        raise spec_error(
            path,
            f"unknown parameter{hint}; {where} takes the Cycle's fields (track., wear. and "
            "numerics. for its parts) and car parameters as motor.NAME, unpowered.NAME or "
            "car.NAME",
        )
    raise spec_error(
        path, "unknown parameter; car parameters are written motor.NAME, unpowered.NAME or car.NAME"
    )


def _part_fields(part: str) -> str:
    return ", ".join(k.split(".", 1)[1] for k in _FIELDS if k.startswith(part + "."))


def flatten_table(
    table: Mapping[str, Any], prefix: str, leaf: Callable[[Mapping[str, Any]], bool]
) -> Iterator[tuple[str, list[str], Any]]:
    """Yield ``(path, parts, value)`` for the entries of a table, car tables opened.

    Parameters
    ----------
    table
        A table of the spec (``[vary]``, ``[base]``, ``[monte_carlo]``).
    prefix
        Its name, the start of each path.
    leaf
        Whether a table value is a value itself (a distribution), not a table to open.

    Yields
    ------
    tuple of (str, list of str, object)

    """
    for key, value in table.items():
        parts = key.split(".")
        # A car's table or a part's ([vary.wear] or wear = {...}); a part's field given as
        # a dotted key holds its value (a distribution table in [monte_carlo]).
        opens = parts[0] in CAR_PREFIXES or (parts[0] in GROUPS and len(parts) == 1)
        if isinstance(value, Mapping) and not leaf(value) and opens:
            if len(parts) != 1:
                raise spec_error(f"{prefix}.{key}", "unknown parameter")
            for sub, v in value.items():
                yield f"{prefix}.{key}.{sub}", [key, *sub.split(".")], v
        else:
            yield f"{prefix}.{key}", parts, value


def values_text(values: Mapping[str, object]) -> str:
    """Return a run's values as its messages print them (``speed = 83.3, ...``).

    Parameters
    ----------
    values
        Parameter key -> value.

    Returns
    -------
    str
        ``"the base"`` for none.

    """
    return ", ".join(f"{k} = {message_text(v)}" for k, v in values.items()) or "the base"


def parameters_overlap(p: Parameter, q: Parameter, cars: Sequence[str]) -> bool:
    """Return whether ``p`` and ``q`` set the same thing for some car of ``cars``.

    Parameters
    ----------
    p, q
        Two parameters of a sweep.
    cars
        The sweep's cars.

    Returns
    -------
    bool

    """
    if p.kind != q.kind or p.name != q.name:
        return False
    if p.kind != "car":
        return True
    return bool(set(p.cars(cars)) & set(q.cars(cars))) or "car" in (p.car, q.car)
