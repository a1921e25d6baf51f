"""The cars: car files (TOML), the built-in presets, their parameters and layout.

A :class:`Car` is a car file's text with the parameters changed, and a summary of the
model the Rust core builds from it (bodies, degrees of freedom, wheelsets, drives); the
README's "Your own car and line" describes the format. :func:`railwear.vehicle.simulate`
runs a car along a track.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from railwear import _core
from railwear.errors import CarFileError, InvalidArgumentError

__all__ = [
    "DEFAULT_DT",
    "DRIVEN_DT",
    "IRREGULARITY_LEAD",
    "PRESETS",
    "Car",
    "CarLayout",
    "CarParameter",
]

FloatArray = npt.NDArray[np.float64]

#: Time step of a car without drives (the unpowered car), s: a third of the 500 Hz
#: sampling interval (and a sixth of the cycle's 250 Hz one). Its stiffest mode, the
#: rail mass on the wheel's Hertz contact (about 445 to 555 Hz, 1.08e9 to 1.76e9 N/m),
#: keeps omega dt at 1.9 to 2.3, inside RK4's stability limit 2.8: every case runs on the
#: new and on the worn (210,000 km) LMA profiles, where at 8e-4 s two worn cases diverge.
#: On the default cycle's first step it gives the wear depth of 1e-4 s to 0.30 % (L2) and
#: the contact energy to 0.18 % (BENCHMARKS.md, "The unpowered car at 6.7e-4 s").
DEFAULT_DT = 2e-3 / 3
#: Time step of a car with drives (the motor car), s: the multi-rate coupling of the
#: drives (their mean torques held over a car step) keeps the gear statistics within
#: 1 to 2.5 % of 1e-4 s at 4e-4 s, not at 6e-4 or 8e-4 s (BENCHMARKS.md, "Longer car
#: steps").
DRIVEN_DT = 4e-4
#: The irregularities fade in from this far ahead of the leading wheelset, m (so a run
#: starts on a perfect track, where the initial state is in equilibrium).
IRREGULARITY_LEAD = 1.0


#: The built-in cars, shipped as car files (``railwear/cars/<name>.toml``).
PRESETS = ("unpowered", "motor")


@functools.cache
def _preset_text(name: str) -> tuple[str, str]:
    """Return the text and path of the preset car file ``name``."""
    if name not in PRESETS:
        raise InvalidArgumentError(
            f"unknown car {name!r}: the presets are {', '.join(map(repr, PRESETS))}, "
            "or give a car file's path",
            argument="car",
        )
    path = resources.files("railwear") / "cars" / f"{name}.toml"
    return path.read_text(encoding="utf-8"), str(path)


class CarParameter(NamedTuple):
    """One named number of a car file."""

    name: str
    value: float
    unit: str
    range: str
    source: str


class CarLayout(NamedTuple):
    """Where a car's bodies and elements sit, for sketches.

    In m: x forward of the car centre, y left, z above the rail tops.

    ``body_positions`` has shape (bodies, 3), ``element_ends`` (elements, 2, 3);
    ``element_bodies`` are the indices of the two bodies each element connects.
    """

    bodies: tuple[str, ...]
    body_kinds: tuple[str, ...]
    body_positions: FloatArray
    body_masses: tuple[float, ...]
    elements: tuple[str, ...]
    element_types: tuple[str, ...]
    element_bodies: tuple[tuple[int, int], ...]
    element_ends: FloatArray


def _overrides(parameters: Mapping[str, float] | None) -> tuple[tuple[str, float], ...]:
    if parameters is not None and not isinstance(parameters, Mapping):
        raise InvalidArgumentError(
            "car parameters must be a {name: value} mapping", argument="parameters"
        )
    out = []
    for k, v in (parameters or {}).items():
        try:
            out.append((str(k), float(v)))
        except (TypeError, ValueError):
            raise InvalidArgumentError(
                f"car parameter `{k}` must be a number, not {v!r}", argument="parameters"
            ) from None
    return tuple(sorted(out))


@functools.lru_cache(maxsize=512)
def _built(text: str, label: str, source: str, overrides: tuple[tuple[str, float], ...]) -> Car:
    # Cars are immutable and their builds cost milliseconds (a sweep validates every run's
    # cars): the same file text, label, source and overrides give the same car object.
    # Failed builds raise and are not cached.
    d = _core.car_build(text, source, dict(overrides))
    kinds = tuple(d["body_kinds"])
    positions = np.asarray(d["body_positions"])
    return Car(
        label=label,
        name=d["name"],
        source=source,
        dof=int(d["dof"]),
        bodies=tuple(d["bodies"]),
        body_kinds=kinds,
        elements=tuple(d["elements"]),
        static_wheel_load=float(d["static_wheel_load"]),
        wheel_radius=float(d["wheel_radius"]),
        wheelset_positions=tuple(
            float(positions[i, 0]) for i, k in enumerate(kinds) if k == "wheelset"
        ),
        drives=int(d["drives"]),
        overrides=overrides,
        text=text,
    )


@dataclass(frozen=True)
class Car:
    """A car model: its car file, the parameters changed, and a summary of what it built.

    The model itself is built and run in Rust from the file's text. A car file (TOML)
    lists named parameters (value, unit, source), the bodies (rigid, wheelset, axle box,
    spin), the force elements (springs, dampers with series stiffness and blow-off, bump
    stops) and, for a motor car, the traction and its drives; the README's "Your own car
    and line" describes the format.

    Attributes
    ----------
    label
        Short name, the key of the car in results: the preset's name or the file's stem.
    name
        The car type's name from the file.
    source
        The file read (for a preset, the file shipped with the package).
    dof
        Degrees of freedom.
    bodies, body_kinds
        Names of the bodies, and their kinds (``"rigid"``, ``"wheelset"``,
        ``"axle_box"``, ``"spin"``).
    elements
        Names of the force elements.
    static_wheel_load
        Weight per wheel, N.
    wheel_radius
        Nominal rolling radius, m.
    wheelset_positions
        Longitudinal positions of the wheelsets, front first, m from the car centre.
    drives
        Number of motored axles with their drives (0 for an unpowered car).
    overrides
        The file's parameters changed, ``(name, value)`` pairs (SI units).
    text
        The car file's text.

    """

    label: str
    name: str
    source: str
    dof: int
    bodies: tuple[str, ...]
    body_kinds: tuple[str, ...]
    elements: tuple[str, ...]
    static_wheel_load: float
    wheel_radius: float
    wheelset_positions: tuple[float, ...]
    drives: int = 0
    overrides: tuple[tuple[str, float], ...] = ()
    text: str = field(default="", repr=False)

    @classmethod
    def from_text(
        cls,
        text: str,
        *,
        label: str,
        source: str = "<text>",
        parameters: Mapping[str, float] | None = None,
    ) -> Car:
        """Return the car of a car file's ``text`` (``source`` names it in errors).

        Raises
        ------
        CarFileError
            The file is invalid; the message names the file, the entry and the field.
        InvalidArgumentError
            ``parameters`` is not a mapping of numbers.

        """
        return _built(str(text), str(label), str(source), _overrides(parameters))

    @classmethod
    def preset(cls, kind: str, parameters: Mapping[str, float] | None = None) -> Car:
        """Return the built-in car ``kind``, with some of its parameters changed.

        ``"unpowered"``: the CRH380A-type trailer car, 15 bodies, 50 DOF; ``"motor"``: the
        motor car, 31 bodies, 86 DOF (traction motor housing, rotor, pinion and gearbox
        housing per axle). Both are car files shipped with the package; every number of
        them, with its unit and source, is in :meth:`parameter_table`, and
        ``parameters`` overrides any of them by name (SI units).

        Raises
        ------
        InvalidArgumentError
            An unknown car; :class:`~railwear.errors.CarFileError` for an unknown
            parameter or a value out of its range (named).

        """
        text, path = _preset_text(kind)
        return cls.from_text(text, label=kind, source=path, parameters=parameters)

    @classmethod
    def from_file(
        cls,
        path: str | os.PathLike[str],
        parameters: Mapping[str, float] | None = None,
        *,
        label: str | None = None,
    ) -> Car:
        """Return the car of the car file ``path`` (TOML).

        ``parameters`` override some of its parameters; its label is the file's stem
        unless given.

        Raises
        ------
        CarFileError
            The file cannot be read or is invalid (naming the file, entry and field).

        """
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise CarFileError(
                f"{p}: cannot read the car file: {exc}", file=str(p), entry="document"
            ) from None
        return cls.from_text(
            text, label=p.stem if label is None else label, source=str(p), parameters=parameters
        )

    @classmethod
    def load(
        cls, car: str | os.PathLike[str] | Car, parameters: Mapping[str, float] | None = None
    ) -> Car:
        """Return a preset by name, the car of a file path (``.toml``), or ``car`` itself.

        ``parameters`` apply on top of the car's own overrides.
        """
        if isinstance(car, Car):
            return car.with_parameters(parameters) if parameters else car
        if isinstance(car, str) and car in PRESETS:
            return cls.preset(car, parameters)
        if isinstance(car, os.PathLike) or str(car).endswith(".toml"):
            return cls.from_file(car, parameters)
        return cls.preset(str(car), parameters)  # refuses the name, listing the presets

    def with_parameters(self, parameters: Mapping[str, float] | None) -> Car:
        """Return this car with ``parameters`` changed as well."""
        merged = dict(self.overrides)
        merged.update(dict(_overrides(parameters)))
        return Car.from_text(self.text, label=self.label, source=self.source, parameters=merged)

    def to_file(self, path: str | os.PathLike[str]) -> Path:
        """Write this car as a car file to ``path`` and return the path.

        Its overrides are written into the parameters; :meth:`from_file` of the file
        gives the same car.
        """
        p = Path(path)
        p.write_text(
            _core.car_render(self.text, self.source, dict(self.overrides)), encoding="utf-8"
        )
        return p

    @property
    def time_step(self) -> float:
        """The car's default time step, s.

        :data:`DRIVEN_DT` with drives, else :data:`DEFAULT_DT`.
        """
        return DRIVEN_DT if self.drives else DEFAULT_DT

    @property
    def lead(self) -> float:
        """Return how far ahead of the car centre the car meets the track, m.

        The leading wheelset's position plus :data:`IRREGULARITY_LEAD`.
        """
        return self.wheelset_positions[0] + IRREGULARITY_LEAD

    def parameter_table(self) -> list[CarParameter]:
        """Return every parameter of the car file with its value, unit, range and source.

        Values with the overrides applied, in SI units; ranges ``"positive"``,
        ``"non-negative"`` or ``"any"``.
        """
        d = _core.car_build(self.text, self.source, dict(self.overrides))
        return [CarParameter(*row) for row in d["parameters"]]

    def parameters(self) -> dict[str, float]:
        """Return every parameter of this car by name (SI units)."""
        return {row.name: row.value for row in self.parameter_table()}

    def layout(self) -> CarLayout:
        """Return where the bodies and element ends sit (for sketches)."""
        d = _core.car_build(self.text, self.source, dict(self.overrides))
        return CarLayout(
            bodies=tuple(d["bodies"]),
            body_kinds=tuple(d["body_kinds"]),
            body_positions=np.asarray(d["body_positions"]),
            body_masses=tuple(float(m) for m in d["body_masses"]),
            elements=tuple(d["elements"]),
            element_types=tuple(d["element_types"]),
            element_bodies=tuple((int(a), int(b)) for a, b in d["element_bodies"]),
            element_ends=np.asarray(d["element_ends"]),
        )
