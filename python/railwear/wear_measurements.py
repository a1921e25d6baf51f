"""Measured wheel wear: the field observations a calibration is fitted to, and their files.

A :class:`Measurement` is a maximum tread depth at a mileage, a tread wear rate or a worn
profile at a mileage, per car or for the fleet; :func:`read_measurements` reads them from a
CSV file, and :data:`CHINESE_EMU_FIELD` is the field rate the default cycle's wear scale
is fitted to (:func:`railwear.calibrate.fit`).
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from railwear import profiles
from railwear.errors import InvalidArgumentError, ProfileError
from railwear.profiles import Profile

__all__ = ["CHINESE_EMU_FIELD", "Measurement", "read_measurements"]

#: 10,000 km in m, the distance of a wear rate in mm per 10,000 km.
PER_10000_KM = 1e7


@dataclass(frozen=True)
class Measurement:
    """One field observation of wheel wear.

    Attributes
    ----------
    kind
        ``"depth"`` (maximum tread depth at a mileage), ``"rate"`` (mean tread wear rate,
        m per m run) or ``"profile"`` (a measured worn profile at a mileage).
    value
        The depth (m) or the rate (m/m); NaN for a profile.
    mileage
        Mileage of the depth or profile, m; NaN for a rate.
    uncertainty
        Standard uncertainty of ``value`` (same units), or None if not stated.
    car
        The car it belongs to, or None for the fleet (the mean of the simulated cars).
    profile
        The measured worn profile (``kind == "profile"``).
    label
        Where it comes from.

    """

    kind: Literal["depth", "rate", "profile"]
    value: float = math.nan
    mileage: float = math.nan
    uncertainty: float | None = None
    car: str | None = None
    profile: Profile | None = None
    label: str = ""


#: The measured tread wear rate of Chinese high-speed EMUs on the lines of the paper's kind
#: (Hou, Liu, Hu, Railway Sciences 1 (2022), doi 10.1108/RS-04-2022-0019: 384 wheels of 6
#: EMUs on 6 lines over two years): about 0.03 to 0.035 mm per 10,000 km on Beijing-Shanghai,
#: Wuhan-Guangzhou and Guiyang-Guangzhou (ballastless, large radii, 300 km/h), taken as
#: 0.0325 +- 0.0025 mm (the middle and half the range). The fleet's wheels, motor and
#: trailer cars together: compared with the mean of the cycle's cars (assumption: equal
#: weights), and the tread wear with the largest depth on the tread (assumption: the
#: study reports tread wear, the usual measure is the depth at the rolling circle, where
#: the cycle's largest depth lies). The paper's line and cars are of this kind; its
#: measured depths are not used.
#: The same study's 0.05 to 0.06 mm on Harbin-Dalian, Lanzhou-Xinjiang and Dandong-Dalian
#: (cold, sandy or curved lines) are not the paper's line and are not used.
CHINESE_EMU_FIELD: tuple[Measurement, ...] = (
    Measurement(
        kind="rate",
        value=0.0325e-3 / PER_10000_KM,
        uncertainty=0.0025e-3 / PER_10000_KM,
        label="Hou, Liu, Hu 2022 (Railway Sciences, doi 10.1108/RS-04-2022-0019): tread wear "
        "of Chinese EMUs, 0.03-0.035 mm per 10,000 km on Beijing-Shanghai, Wuhan-Guangzhou "
        "and Guiyang-Guangzhou",
    ),
)


_DEPTH = ("mileage_km", "max_depth_mm")
_RATE = ("rate_mm_per_10000km",)
_PROFILE = ("mileage_km", "profile")


def read_measurements(path: str | os.PathLike[str]) -> tuple[Measurement, ...]:
    """Read field measurements from a CSV file with a header row.

    One of three layouts, by the header:

    - ``mileage_km, max_depth_mm`` (optional ``uncertainty_mm``, ``car``): the maximum
      tread depth at each mileage;
    - ``rate_mm_per_10000km`` (optional ``uncertainty_mm_per_10000km``, ``car``): mean
      tread wear rates;
    - ``mileage_km, profile`` (optional ``car``): measured worn profiles, each a file in
      any supported format (``.prw``, ``.whl``, ``.csv``, ...), relative to the CSV's
      folder, in the new profile's coordinates (taping line at y = 0, field side
      positive); compared as radial depth on the tread (slopes below
      :data:`railwear.calibrate.TREAD_SLOPE`).

    ``car`` is ``motor``, ``unpowered`` or empty (the fleet: the mean of the simulated
    cars). Lines starting with ``#`` are comments.

    Raises
    ------
    InvalidArgumentError
        A missing file, an unknown layout, a bad number, naming the file and line.
    ProfileError
        A profile file that cannot be read, naming it.

    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise InvalidArgumentError(
            f"cannot read the measurements file {path}: {exc.strerror or exc}",
            argument="measured",
        ) from exc
    rows = [r for r in csv.reader(line for line in text.splitlines() if line.strip())]
    rows = [r for r in rows if not r[0].lstrip().startswith("#")]
    if not rows:
        raise InvalidArgumentError(f"{path}: no header row", argument="measured")
    header = [h.strip().lower() for h in rows[0]]

    def fail(line: int, message: str) -> InvalidArgumentError:
        return InvalidArgumentError(f"{path}, line {line}: {message}", argument="measured")

    if all(h in header for h in _PROFILE):
        kind = "profile"
    elif all(h in header for h in _DEPTH):
        kind = "depth"
    elif all(h in header for h in _RATE):
        kind = "rate"
    else:
        raise InvalidArgumentError(
            f"{path}: the header {', '.join(header)} is none of the layouts: "
            "'mileage_km,max_depth_mm[,uncertainty_mm][,car]', "
            "'rate_mm_per_10000km[,uncertainty_mm_per_10000km][,car]' or "
            "'mileage_km,profile[,car]'",
            argument="measured",
        )
    col = {h: i for i, h in enumerate(header)}
    out = []
    for n, row in enumerate(rows[1:], start=2):
        cells = {h: (row[i].strip() if i < len(row) else "") for h, i in col.items()}

        def number(name: str, cells: dict[str, str] = cells, n: int = n) -> float:
            try:
                v = float(cells[name])
            except ValueError:
                raise fail(n, f"{name} {cells[name]!r} is not a number") from None
            if not (math.isfinite(v) and v >= 0):
                raise fail(n, f"{name} must be finite and >= 0, not {v!r}")
            return v

        car = cells.get("car") or None
        if car is not None and car not in ("motor", "unpowered"):
            raise fail(n, f"car {car!r} must be motor, unpowered or empty (the fleet)")
        label = f"{path.name}, line {n}"
        if kind == "depth":
            u = number("uncertainty_mm") * 1e-3 if cells.get("uncertainty_mm") else None
            out.append(
                Measurement(
                    "depth",
                    value=number("max_depth_mm") * 1e-3,
                    mileage=number("mileage_km") * 1e3,
                    uncertainty=u,
                    car=car,
                    label=label,
                )
            )
        elif kind == "rate":
            key = "uncertainty_mm_per_10000km"
            u = number(key) * 1e-3 / PER_10000_KM if cells.get(key) else None
            out.append(
                Measurement(
                    "rate",
                    value=number("rate_mm_per_10000km") * 1e-3 / PER_10000_KM,
                    uncertainty=u,
                    car=car,
                    label=label,
                )
            )
        else:
            file = path.parent / cells["profile"]
            try:
                worn = profiles.read(file)
            except ProfileError as exc:
                raise ProfileError(f"{path}, line {n}: {exc}") from exc
            if worn.kind != "wheel":
                raise fail(n, f"{cells['profile']} is a {worn.kind} profile, not a wheel")
            out.append(
                Measurement(
                    "profile",
                    mileage=number("mileage_km") * 1e3,
                    car=car,
                    profile=worn,
                    label=f"{label} ({cells['profile']})",
                )
            )
    if not out:
        raise InvalidArgumentError(f"{path}: no measurements after the header", argument="measured")
    return tuple(out)
