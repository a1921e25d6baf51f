"""The one exception hierarchy of railwear.

Every error railwear raises on purpose derives from :class:`RailwearError`. Errors in
the Rust core reach Python as these classes (the binding layer instantiates them), with
the offending argument, batch index and value attached.
"""

from __future__ import annotations

__all__ = [
    "RailwearError",
    "InvalidArgumentError",
    "InputFileError",
    "CarFileError",
    "MissingDependencyError",
    "ProfileError",
    "SimulationError",
    "SpecError",
    "WorkerError",
]


class RailwearError(Exception):
    """Base class of all railwear errors."""


class InvalidArgumentError(RailwearError, ValueError):
    """An argument is NaN, infinite, out of range or of the wrong shape.

    Parameters
    ----------
    message
        What is wrong, naming the argument.
    argument
        Name of the offending argument, as in the public API.
    index
        For array (batch) arguments, the index of the first offending entry.
    value
        The offending value, where it is a number.

    """

    def __init__(
        self,
        message: str,
        *,
        argument: str | None = None,
        index: int | None = None,
        value: float | None = None,
    ) -> None:
        super().__init__(message)
        self.argument = argument
        self.index = index
        self.value = value


class SpecError(InvalidArgumentError):
    """A sweep specification is invalid (:mod:`railwear.sweep_spec`).

    The message starts with the offending entry as written in the spec, e.g.
    ``vary.motor.yaw_damper_c1: unknown parameter``.

    Parameters
    ----------
    message
        What is wrong, starting with the field.
    field
        The offending entry (``"base.total_distance"``, ``"vary.speed[2]"``,
        ``"monte_carlo.friction.std"``); None when the spec as a whole is unreadable.
        Also set as ``argument``.

    """

    def __init__(self, message: str, *, field: str | None = None) -> None:
        super().__init__(message, argument=field)
        self.field = field


class InputFileError(InvalidArgumentError):
    """A data file (a line, a measured geometry or irregularity record) cannot be used.

    Raised by the readers of :mod:`railwear.line_files`, :mod:`railwear.measured` and
    :mod:`railwear.irregularity_records`. The message starts with where the problem is:
    the file, then the row (CSV: the 1-based line of the file, the header being row 1)
    and the column or key, e.g.
    ``line.csv, row 4, column "cant [mm]": ...`` or ``line.toml, key curve[2].radius: ...``.

    Parameters
    ----------
    message
        What is wrong, starting with where.
    path
        The file.
    row
        1-based line of the file, where the problem is at a row (CSV).
    column
        The column as written in the header (CSV) or the key (TOML, e.g.
        ``curve[2].radius``), where the problem is at one; also set as ``argument``.
    value
        The offending value, where it is a number.

    """

    def __init__(
        self,
        message: str,
        *,
        path: str,
        row: int | None = None,
        column: str | None = None,
        value: float | None = None,
    ) -> None:
        super().__init__(message, argument=column, value=value)
        self.path = path
        self.row = row
        self.column = column


class CarFileError(InputFileError):
    """A car file (:meth:`railwear.car_model.Car.from_file`) is invalid.

    The message names the file, the entry and the field, e.g. ``my-car.toml: element
    "primary spring 1 left", field `k[2]`: `carbody_mass` is in kg, the field takes N/m``.
    ``path`` is the file and ``column`` the field, as for the other data files.

    Parameters
    ----------
    message
        What is wrong and where.
    file
        The file (or the name a text was given under).
    entry
        The entry: ``body "carbody"``, ``element "..."``, ``parameter "..."``,
        ``traction.motor``, ``traction.drives[2]``, or ``document``.
    field
        The field to blame (``k[2]``, ``a.body``), if one is.

    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        entry: str | None = None,
        field: str | None = None,
    ) -> None:
        super().__init__(message, path=file or "", column=field)
        # A parameter's error is about that parameter, whichever of its fields.
        if entry and entry.startswith('parameter "'):
            self.argument = entry[len('parameter "') : -1]
        self.file = file
        self.entry = entry
        self.field = field


class MissingDependencyError(RailwearError, ImportError):
    """An optional dependency is not installed; the message names the extra to install.

    For example the Dask backend of :mod:`railwear.sweep` needs ``railwear[dask]``.
    """


class ProfileError(RailwearError, ValueError):
    """A wheel or rail profile is invalid, or a profile file cannot be read.

    Raised on construction of a :class:`railwear.profiles.Profile` (non-finite values, too
    few points, a lateral coordinate that is not strictly increasing, i.e. a fold or loop),
    by the readers (malformed or unsupported files) and by :func:`railwear.profiles.load`
    (unknown or unavailable built-in profile). The message says what is wrong and where:
    the file, its line and the point.

    Parameters
    ----------
    message
        What is wrong and where.
    path
        The file concerned, if any.
    line
        1-based line number in that file, if the problem is at a line.
    index
        0-based index of the offending point in the profile (in order of increasing y),
        if the problem is at a point.

    """

    def __init__(
        self,
        message: str,
        *,
        path: str | None = None,
        line: int | None = None,
        index: int | None = None,
    ) -> None:
        super().__init__(message)
        self.path = path
        self.line = line
        self.index = index


class SimulationError(RailwearError):
    """A time integration failed.

    A state became non-finite (unstable integration), the adaptive step fell below its
    minimum, or the model met a state it cannot handle (for example a non-positive
    running speed, wheel lift-off or derailment).

    Parameters
    ----------
    message
        What failed, with the time.
    time
        Simulated time of the failure, s.
    index
        Index of the first non-finite state, where that is the failure.

    """

    def __init__(
        self, message: str, *, time: float | None = None, index: int | None = None
    ) -> None:
        super().__init__(message)
        self.time = time
        self.index = index


class WorkerError(RailwearError):
    """A worker process of a parallel run died before it returned its result.

    The run's checkpoint keeps every finished step; the message says what to check.
    """
