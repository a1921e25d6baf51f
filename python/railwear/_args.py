"""Conversion of user arguments to what the Rust core takes, with railwear errors."""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from railwear.errors import InvalidArgumentError

FloatArray = npt.NDArray[np.float64]

#: Largest grid dimension the core accepts (railwear-contact's MAX_GRID).
MAX_GRID = 10_000


def scalar(name: str, value: object) -> float:
    """Return ``value`` as a float, or raise InvalidArgumentError naming ``name``.

    Range checks (positive, finite, ...) stay with the core, which knows each argument's
    rule; this only refuses what is not a real number at all.
    """
    if type(value) is float:  # the common case, without the slower ABC check
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real | np.ndarray):
        raise InvalidArgumentError(f"`{name}` must be a number, not {value!r}", argument=name)
    try:
        return float(value)
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(
            f"`{name}` must be a number, not {value!r}", argument=name
        ) from exc


def nonnegative(
    name: str, value: object, *, strict: bool = False, maximum: float = math.inf
) -> float:
    """Return ``value`` as a finite real number >= 0, or raise naming ``name``.

    Parameters
    ----------
    name
        The argument's name, for the error.
    value
        A real number (not a bool).
    strict
        Refuse 0 as well (> 0).
    maximum
        Refuse this and above (< ``maximum``).

    Returns
    -------
    float

    Raises
    ------
    InvalidArgumentError
        Naming ``name`` (and the value, when it is a number out of range).

    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidArgumentError(f"`{name}` must be a number, not {value!r}", argument=name)
    x = float(value)
    if not math.isfinite(x) or x < 0 or (strict and x == 0) or x >= maximum:
        rule = "> 0" if strict else ">= 0"
        if maximum < math.inf:
            rule += f" and below {maximum:g}"
        raise InvalidArgumentError(f"`{name}` = {x} must be finite, {rule}", argument=name, value=x)
    return x


def grid_size(name: str, n: object) -> int:
    """Return a grid size as an int in 1..MAX_GRID, or raise InvalidArgumentError."""
    if isinstance(n, bool) or not isinstance(n, numbers.Integral):
        raise InvalidArgumentError(f"`{name}` must be an integer, not {n!r}", argument=name)
    if not 1 <= int(n) <= MAX_GRID:
        raise InvalidArgumentError(
            f"`{name}` = {n} must lie in 1..={MAX_GRID}", argument=name, value=float(n)
        )
    return int(n)


def creepages(value: object) -> tuple[float, float, float]:
    """Return ``(xi, eta, phi)`` as floats, or raise InvalidArgumentError naming them."""
    try:
        # A value that is not three numbers raises the TypeError or ValueError below.
        xi, eta, phi = (float(c) for c in cast(Iterable[Any], value))
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(
            "`creepages` must be three numbers (xi, eta, phi)", argument="creepages"
        ) from exc
    return xi, eta, phi


def finite_array(name: str, value: npt.ArrayLike) -> FloatArray:
    """Return ``value`` as a float64 array whose entries are all finite.

    Otherwise raise InvalidArgumentError naming ``name`` and the index of the first
    offending entry (in the flattened array).
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(
            f"`{name}` must be a number or an array of numbers", argument=name
        ) from exc
    bad = np.flatnonzero(~np.isfinite(arr.ravel()))
    if bad.size:
        i = int(bad[0])
        raise InvalidArgumentError(
            f"`{name}` is not finite at index {i}",
            argument=name,
            index=i,
            value=float(arr.ravel()[i]),
        )
    return arr


def arrays(**named: npt.ArrayLike) -> tuple[tuple[int, ...], list[FloatArray]]:
    """Broadcast the named inputs to one shape; return the shape and flat float64 copies."""
    converted = {}
    for name, value in named.items():
        try:
            converted[name] = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise InvalidArgumentError(
                f"`{name}` must be a number or an array of numbers", argument=name
            ) from exc
    try:
        views = np.broadcast_arrays(*converted.values())
    except ValueError as exc:
        shapes = ", ".join(f"{k}{v.shape}" for k, v in converted.items())
        raise InvalidArgumentError(f"arrays do not broadcast together: {shapes}") from exc
    shape = views[0].shape if views else ()
    return shape, [np.ascontiguousarray(v.ravel()) for v in views]


def shaped(shape: tuple[int, ...], arr: FloatArray) -> FloatArray | float:
    """Return a flat result in the broadcast ``shape`` (a float for scalar input)."""
    return float(arr[0]) if shape == () else arr.reshape(shape)


def number(
    name: str,
    value: object,
    *,
    minimum: float | None = None,
    strict: bool = False,
    maximum: float | None = None,
    allow_inf: bool = False,
) -> float:
    """Return ``value`` as a float checked against a range, or raise naming ``name``.

    Parameters
    ----------
    name
        The argument's name, for the error.
    value
        A real number.
    minimum, strict
        Refuse below ``minimum`` (and ``minimum`` itself with ``strict``); None: no bound.
    maximum
        Refuse above; None: no bound.
    allow_inf
        Accept an infinite value (NaN never).

    Returns
    -------
    float

    Raises
    ------
    InvalidArgumentError
        Naming ``name`` and the value.

    """
    x = scalar(name, value)
    if math.isnan(x) or (math.isinf(x) and not allow_inf):
        raise InvalidArgumentError(f"`{name}` must be finite, not {x}", argument=name, value=x)
    if minimum is not None and (x < minimum or (strict and x == minimum)):
        rel = ">" if strict else ">="
        raise InvalidArgumentError(
            f"`{name}` = {x} must be {rel} {minimum}", argument=name, value=x
        )
    if maximum is not None and x > maximum:
        raise InvalidArgumentError(f"`{name}` = {x} must be <= {maximum}", argument=name, value=x)
    return x


def check_entries(name: str, arr: FloatArray, ok: npt.NDArray[np.bool_], rule: str) -> None:
    """Raise InvalidArgumentError at the first entry of ``arr`` where ``ok`` is False.

    Parameters
    ----------
    name
        The argument's name, for the error.
    arr
        The values (flat).
    ok
        Which entries pass, same shape.
    rule
        What the entries must be, for the message (``"> 0"``).

    Raises
    ------
    InvalidArgumentError
        Naming ``name``, the index and the value of the first entry that fails.

    """
    bad = np.flatnonzero(~ok)
    if bad.size:
        i = int(bad[0])
        v = float(arr[i])
        raise InvalidArgumentError(
            f"`{name}` must be {rule}, got {v} at index {i}", argument=name, index=i, value=v
        )
