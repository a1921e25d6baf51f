"""Measured track geometry: a recording car's curvature and cant, read as a track case.

A geometry record is a CSV file with units in its header (the format of every
railwear CSV: comma-separated, ``#`` comments, ``name [unit]`` headers, see
:mod:`railwear._tables`), one row per measuring point in order of distance:

Geometry (:func:`read_geometry` -> :class:`MeasuredCase`)
    ``distance`` [m, km]; ``curvature`` [1/m, 1/km, rad/m] **or** ``radius`` [m, km];
    ``cant`` [mm, m]. Signs (those of :mod:`railwear.track`): curvature and radius
    positive for a **left** curve (``inf`` radius on tangent track); cant is
    ``z_right - z_left``, the height of the right rail over the left, so that on a
    canted curve it has the sign of the curvature (a left curve raises its outer, right
    rail). The record is resampled to :data:`GEOMETRY_STEP` and low-passed (Gaussian,
    cut-off :data:`DEFAULT_CUTOFF`): a recording car's curvature holds the alignment's
    long waves, which the runs add as irregularities.

One file may hold the geometry and the irregularities (a combined export): each reader
skips the other's columns (:mod:`railwear._track_records`). The irregularity records,
their reader and their spectra are in :mod:`railwear.irregularity_records`: apart from
the geometry because a measured geometry is a track case, while a record is the
irregularities a run adds to a case (:class:`railwear.irregularities.Irregularities`).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from railwear import _tables
from railwear._args import check_entries, finite_array
from railwear._track_records import _GEOMETRY_COLUMNS, _IRREGULARITY_COLUMNS, _increasing
from railwear.errors import InvalidArgumentError
from railwear.track import (
    RAIL_SPACING,
    TrackSample,
    linear_sample,
)

__all__ = [
    "DEFAULT_CUTOFF",
    "GEOMETRY_STEP",
    "MeasuredCase",
    "read_geometry",
]

FloatArray = npt.NDArray[np.float64]

#: Step of a measured case's geometry, m: the step at which a run samples the track's
#: curvature and cant (:data:`railwear.vehicle.TRACK_DS`, 0.5 m; a test checks they agree).
GEOMETRY_STEP = 0.5
#: Cut-off wavelength of the Gaussian low-pass (ISO 16610-21 weighting) applied to a
#: measured curvature and cant, m. Assumption: it passes 84 % of an 80 m wave and 6 % of a
#: 20 m one (``exp(-pi (alpha lc / lambda)^2)``, alpha = 0.4697) and rounds a corner of
#: the design geometry over about +-15 m (two standard deviations of the weighting,
#: 0.187 lc each), small beside transitions of hundreds of metres; shorter waves of a
#: record's curvature are alignment irregularities, which a run adds separately.
DEFAULT_CUTOFF = 40.0


# ---------------------------------------------------------------------------------------
# Measured geometry
# ---------------------------------------------------------------------------------------


def _lowpass(x: FloatArray, ds: float, cutoff: float) -> FloatArray:
    """Gaussian low-pass (ISO 16610-21 weighting) of a uniform series, ends held."""
    alpha = math.sqrt(math.log(2.0) / math.pi)
    m = max(1, math.ceil(cutoff / ds))
    u = np.arange(-m, m + 1) * ds
    w = np.exp(-np.pi * (u / (alpha * cutoff)) ** 2)
    w /= w.sum()
    # Beyond its ends the track keeps its end values (as a TrackCase does).
    return np.convolve(np.pad(x, m, mode="edge"), w, mode="valid")


@dataclass(frozen=True, eq=False)
class MeasuredCase:
    """A track case of measured geometry: curvature and cant on a uniform grid.

    The interface a run needs of a case (:func:`railwear.vehicle.simulate`, the cycle):
    :attr:`name`, :attr:`length`, :meth:`sample`, :attr:`tangent_length` (0: the whole
    record counts as one section), :attr:`share`, :meth:`shortened`. Between grid points
    curvature and cant angle are linear, the heading their exact integral; beyond the
    ends the track keeps its end values (as :class:`railwear.track.TrackCase`).

    Build with :func:`read_geometry` or :meth:`from_record`.

    Attributes
    ----------
    name
        Label.
    kappa
        Curvature at ``s = k step``, 1/m, positive for a left curve.
    phi
        Cant angle there, rad, positive when the left rail is higher (negative on a
        canted left curve), as :class:`railwear.track.TrackSample`.
    step
        Grid step, m.
    share
        Share of the line this record stands for (1: the whole line).
    source
        Where it came from (the file).

    """

    name: str
    kappa: FloatArray
    phi: FloatArray
    step: float = GEOMETRY_STEP
    share: float = 1.0
    source: str = ""
    _psi: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        kappa = np.array(finite_array("kappa", self.kappa), dtype=np.float64, copy=True)
        phi = np.array(finite_array("phi", self.phi), dtype=np.float64, copy=True)
        if kappa.ndim != 1 or kappa.size < 2 or phi.shape != kappa.shape:
            raise InvalidArgumentError(
                "`kappa` and `phi` must be 1-D of one length, at least 2 points",
                argument="kappa",
            )
        ok = np.abs(phi) < 0.5 * math.pi
        check_entries("phi", phi, ok, "below pi/2 in magnitude (a rail below the other)")
        step = float(self.step)
        if not (math.isfinite(step) and step > 0):
            raise InvalidArgumentError("`step` must be > 0", argument="step", value=step)
        share = float(self.share)
        if not 0.0 <= share <= 1.0:
            raise InvalidArgumentError("`share` must be in [0, 1]", argument="share", value=share)
        for arr in (kappa, phi):
            arr.flags.writeable = False
        psi = np.concatenate(([0.0], np.cumsum(0.5 * (kappa[:-1] + kappa[1:]) * step)))
        psi.flags.writeable = False
        set_(self, "kappa", kappa)
        set_(self, "phi", phi)
        set_(self, "step", step)
        set_(self, "share", share)
        set_(self, "_psi", psi)

    @classmethod
    def from_record(
        cls,
        name: str,
        distance: npt.ArrayLike,
        curvature: npt.ArrayLike,
        cant: npt.ArrayLike,
        *,
        cutoff: float = DEFAULT_CUTOFF,
        step: float = GEOMETRY_STEP,
        share: float = 1.0,
        source: str = "",
    ) -> MeasuredCase:
        """Resample and low-pass a measured curvature and cant.

        The record is interpolated linearly onto a grid of ``step / k`` (``k`` the
        smallest whole number making it no coarser than the record's median step, so
        that nothing aliases), low-passed there with a Gaussian of cut-off ``cutoff``,
        and every ``k``-th point kept; ``s = 0`` is the record's first distance.

        Parameters
        ----------
        name
            Label.
        distance
            Distances, m, strictly increasing.
        curvature
            Curvature, 1/m, positive for a left curve.
        cant
            ``z_right - z_left``, m (the sign of the curvature on a canted curve).
        cutoff
            Cut-off wavelength of the low-pass, m (default :data:`DEFAULT_CUTOFF`); 0
            for none.
        step
            Step of the result, m (default :data:`GEOMETRY_STEP`).
        share
            Share of the line the record stands for.
        source
            Where it came from.

        Returns
        -------
        MeasuredCase

        """
        d = finite_array("distance", distance)
        k_raw = finite_array("curvature", curvature)
        h_raw = finite_array("cant", cant)
        if d.ndim != 1 or d.size < 2 or k_raw.shape != d.shape or h_raw.shape != d.shape:
            raise InvalidArgumentError(
                "`distance`, `curvature` and `cant` must be 1-D of one length, >= 2 points",
                argument="distance",
            )
        if not np.all(np.diff(d) > 0):
            raise InvalidArgumentError(
                "`distance` must be strictly increasing", argument="distance"
            )
        step = float(step)
        cutoff = float(cutoff)
        if not (math.isfinite(step) and step > 0):
            raise InvalidArgumentError("`step` must be > 0", argument="step", value=step)
        if not (math.isfinite(cutoff) and cutoff >= 0):
            raise InvalidArgumentError("`cutoff` must be >= 0", argument="cutoff", value=cutoff)
        span = float(d[-1] - d[0])
        if span < step:
            raise InvalidArgumentError(
                f"the record spans {span} m, less than one step of {step} m",
                argument="distance",
            )
        ok = np.abs(h_raw) < RAIL_SPACING
        check_entries("cant", h_raw, ok, f"below the rail spacing {RAIL_SPACING} m")
        k = max(1, math.ceil(step / float(np.median(np.diff(d))) - 1e-9))
        n = int(math.floor(span / step * (1.0 + 1e-12))) + 1
        fine = np.arange((n - 1) * k + 1) * (step / k)
        rel = d - d[0]
        kappa = np.interp(fine, rel, k_raw)
        phi = -np.arcsin(np.interp(fine, rel, h_raw) / RAIL_SPACING)
        if cutoff > 0:
            kappa = _lowpass(kappa, step / k, cutoff)
            phi = _lowpass(phi, step / k, cutoff)
        return cls(name, kappa[::k], phi[::k], step, share, source)

    # -- the interface of a case -----------------------------------------------------

    @property
    def length(self) -> float:
        """Length of the record, m."""
        return (self.kappa.size - 1) * self.step

    @property
    def tangent_length(self) -> float:
        """Length of a lead-in tangent, m: 0 (the whole record is one section)."""
        return 0.0

    @property
    def superelevation(self) -> FloatArray:
        """Superelevation on the grid, m (``RAIL_SPACING * sin |phi|``)."""
        return RAIL_SPACING * np.sin(np.abs(self.phi))

    def shortened(self, length: float) -> MeasuredCase:
        """Return the first ``length`` metres of the record (for quick runs).

        Parameters
        ----------
        length
            m, at least one step and at most the present length.

        Returns
        -------
        MeasuredCase

        """
        ell = float(length)
        if not (math.isfinite(ell) and self.step <= ell <= self.length * (1.0 + 1e-12)):
            raise InvalidArgumentError(
                f"`length` = {ell} m must lie between one step and the record's {self.length} m",
                argument="length",
                value=ell,
            )
        n = int(math.floor(ell / self.step * (1.0 + 1e-12))) + 1
        return MeasuredCase(
            f"{self.name} ({ell:g} m)",
            self.kappa[:n],
            self.phi[:n],
            self.step,
            self.share,
            self.source,
        )

    def sample(self, s: npt.ArrayLike) -> TrackSample:
        """Return the geometry at arc lengths ``s`` (vectorised).

        Parameters
        ----------
        s
            Arc lengths from the record's start, m, any shape; beyond the ends the end
            values hold.

        Returns
        -------
        TrackSample

        """
        sq = finite_array("s", s)
        kap, ph, ds = self.kappa, self.phi, self.step
        sc = np.clip(sq, 0.0, self.length)
        i = np.clip(np.floor(sc / ds).astype(np.int64), 0, kap.size - 2)
        t = sc - i * ds
        dk = (kap[i + 1] - kap[i]) / ds
        dp = (ph[i + 1] - ph[i]) / ds
        return linear_sample(sq, sc, t, kap[i], dk, ph[i], dp, self._psi[i])

    def data(self) -> dict[str, object]:
        """Return the case as plain data (for a worker); :meth:`from_data` rebuilds it."""
        return {
            "name": self.name,
            "kappa": np.asarray(self.kappa),
            "phi": np.asarray(self.phi),
            "step": self.step,
            "share": self.share,
            "source": self.source,
        }

    @classmethod
    def from_data(cls, data: Mapping[str, object]) -> MeasuredCase:
        """Rebuild a case from :meth:`data`."""
        return cls(**cast(Mapping[str, Any], data))


def read_geometry(
    path: str | os.PathLike[str],
    *,
    cutoff: float = DEFAULT_CUTOFF,
    share: float = 1.0,
    name: str | None = None,
) -> MeasuredCase:
    """Read a measured curvature (or radius) and cant against distance.

    The format and signs are in the module notes.

    Parameters
    ----------
    path
        The CSV file.
    cutoff
        Cut-off wavelength of the low-pass, m (default :data:`DEFAULT_CUTOFF`).
    share
        Share of the line the record stands for (default 1, the whole line).
    name
        Label (default: the file's name without its suffix).

    Returns
    -------
    MeasuredCase

    Raises
    ------
    InputFileError
        Naming the file, row and column: a bad header or unit, a malformed row,
        distances not increasing, a radius of 0, a cant not below the rail spacing.

    """
    p = str(path)
    ignored = tuple(n for c in _IRREGULARITY_COLUMNS for n in (c.name, *c.aliases))
    table = _tables.read(p, _GEOMETRY_COLUMNS, ignored=ignored, what="measured geometry")
    has_k, has_r = "curvature" in table.values, "radius" in table.values
    if has_k == has_r:
        raise _tables.file_error(
            p,
            "give one of the columns curvature [1/m] or radius [m]"
            + (", not both" if has_k else ""),
            row=table.lines[0] - 1 if table.lines else None,
        )
    if len(table) < 2:
        raise _tables.file_error(p, "a geometry record needs at least two rows")
    distance = _increasing(table)
    if has_r:
        radius = table.number("radius")
        table.check("radius", radius != 0.0, "non-zero (inf for tangent track)")
        curvature = 1.0 / radius
    else:
        curvature = table.number("curvature")
    cant = table.number("cant")
    table.check(
        "cant",
        np.abs(cant) < RAIL_SPACING,
        f"below the rail spacing {RAIL_SPACING / table.factor('cant'):g} in magnitude",
    )
    return MeasuredCase.from_record(
        Path(p).stem if name is None else name,
        distance,
        curvature,
        cant,
        cutoff=cutoff,
        share=share,
        source=p,
    )
