"""Measured track: a recording car's exports of track geometry, and what their spectra are.

Two kinds of record, each a CSV file with units in its header (the format of every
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

Irregularities (:func:`read_irregularities` -> :class:`railwear.irregularities.Irregularities`)
    ``distance`` [m, km]; ``level`` (longitudinal level, aliases ``longitudinal level``,
    ``vertical``), ``alignment`` (alias ``lateral``), ``cross level`` (alias
    ``crosslevel``), ``gauge`` (the gauge **deviation** from nominal, alias ``gauge
    deviation``), each [mm, m]. Signs and meaning those of :class:`Irregularities`:
    level and alignment are the vertical (up) and lateral (left) position of the track
    centre, cross level the rail height difference ``z_left - z_right`` (an
    irregularity, without the design cant), gauge ``y_left - y_right`` less nominal,
    positive when wider. So the rails are at::

        z_left  = level + cross_level / 2     y_left  = alignment + gauge / 2
        z_right = level - cross_level / 2     y_right = alignment - gauge / 2

    A record with other signs must be converted before (recording cars differ).

One file may hold both kinds (a combined export): each reader skips the other's columns.

:func:`estimate_spectra` estimates a record's PSDs (Welch) in the units and wavenumber
convention of :meth:`railwear.irregularities.IrregularitySpectrum.psd`, to set against the
built-in spectra (:func:`railwear.plots.irregularity_spectra`).
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import numpy.typing as npt
from scipy.signal import welch

from railwear import _tables
from railwear._args import finite_array
from railwear.errors import InvalidArgumentError
from railwear.irregularities import COMPONENTS, DEFAULT_DX, Irregularities
from railwear.track import (
    RAIL_SPACING,
    TrackSample,
    _check_entries,
    _linear_sample,
)

__all__ = [
    "DEFAULT_CUTOFF",
    "DEFAULT_SEGMENT_LENGTH",
    "GEOMETRY_STEP",
    "IRREGULARITY_LIMIT",
    "RUN_MARGIN",
    "MeasuredCase",
    "SpectrumEstimate",
    "covering",
    "estimate_spectra",
    "load_record",
    "read_geometry",
    "read_irregularities",
    "write_irregularities",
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
#: Largest magnitude of a measured irregularity, m. Assumption: 100 mm is far beyond the
#: immediate-action limits of track geometry (tens of millimetres, EN 13848-5); a larger
#: value is a unit mix-up, a cross level with the design cant in it, or the gauge itself
#: instead of its deviation.
IRREGULARITY_LIMIT = 0.1
#: Largest gap between two points of a record, in multiples of its median step
#: (assumption: a longer gap is missing data, which interpolation would fill with a
#: straight line).
MAX_GAP = 10.0
#: Length of record a run needs beyond the end of its case, and the padding laid before
#: and after a record by :func:`covering`, m: a run's car reaches its lead
#: (:attr:`railwear.vehicle.Car.lead`, 11 m for the presets, 11.78 m for the Manchester
#: vehicle) past the case's end and
#: samples the irregularities 22 m beyond both ends (20 m of geometry, 2 m of spline).
RUN_MARGIN = 25.0
#: Default Welch segment length, m (assumption: resolves wavelengths up to a quarter of
#: it, 250 m, beyond the Chinese spectrum's 200 m; shortened to a quarter of a shorter
#: record so that it averages at least seven half-overlapping segments).
DEFAULT_SEGMENT_LENGTH = 1000.0

_DISTANCE = _tables.Column("distance", _tables.LENGTH)
_GEOMETRY_COLUMNS = (
    _DISTANCE,
    _tables.Column("curvature", _tables.CURVATURE, required=False),
    _tables.Column("radius", _tables.LENGTH, required=False, infinite=True),
    _tables.Column("cant", _tables.HEIGHT, aliases=("superelevation",)),
)
_IRREGULARITY_COLUMNS = (
    _DISTANCE,
    _tables.Column("level", _tables.HEIGHT, aliases=("longitudinal level", "vertical")),
    _tables.Column("alignment", _tables.HEIGHT, aliases=("lateral",)),
    _tables.Column("cross level", _tables.HEIGHT, aliases=("crosslevel",)),
    _tables.Column("gauge", _tables.HEIGHT, aliases=("gauge deviation",)),
)
_NAMES = tuple(
    n for c in (*_GEOMETRY_COLUMNS, *_IRREGULARITY_COLUMNS) for n in (c.name, *c.aliases)
)
#: Record column of each Irregularities component.
_COLUMN_OF = {
    "vertical": "level",
    "alignment": "alignment",
    "cross_level": "cross level",
    "gauge": "gauge",
}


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
        _check_entries("phi", phi, ok, "below pi/2 in magnitude (a rail below the other)")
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
        _check_entries("cant", h_raw, ok, f"below the rail spacing {RAIL_SPACING} m")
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
        return _linear_sample(sq, sc, t, kap[i], dk, ph[i], dp, self._psi[i])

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
        return cls(**data)  # type: ignore[arg-type]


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


def _increasing(table: _tables.Table) -> FloatArray:
    """Return the distance column, checked strictly increasing and without long gaps."""
    d = table.number("distance")
    steps = np.diff(d)
    bad = np.flatnonzero(steps <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise table.error(
            f"distance {d[i] / table.factor('distance'):g} does not increase on the row before",
            index=i,
            column="distance",
        )
    median = float(np.median(steps))
    gap = np.flatnonzero(steps > MAX_GAP * median)
    if gap.size:
        i = int(gap[0]) + 1
        raise table.error(
            f"a gap of {steps[i - 1]:g} m before this row, more than {MAX_GAP:g} times the "
            f"record's step of {median:g} m (missing data: split the record)",
            index=i,
            column="distance",
        )
    return d


# ---------------------------------------------------------------------------------------
# Measured irregularities
# ---------------------------------------------------------------------------------------


def read_irregularities(path: str | os.PathLike[str], *, dx: float = DEFAULT_DX) -> Irregularities:
    """Read a measured irregularity record as rail irregularities on a grid of ``dx``.

    The format, signs and the rail-by-rail conversion are in the module notes. The
    record is interpolated linearly onto ``s = k dx`` (``s = 0`` at its first distance,
    up to its last); it is not detrended or filtered (a record finer than ``dx`` keeps
    its waves shorter than ``2 dx`` aliased: give ``dx`` its own step to keep them).

    Parameters
    ----------
    path
        The CSV file.
    dx
        Grid step, m (default :data:`railwear.irregularities.DEFAULT_DX`, the step of generated
        irregularities).

    Returns
    -------
    Irregularities
        Without a period.

    Raises
    ------
    InputFileError
        Naming the file, row and column: a bad header or unit, a malformed row, a
        distance that does not increase or leaves a gap, a value beyond
        :data:`IRREGULARITY_LIMIT`.

    """
    p = str(path)
    ignored = tuple(n for c in _GEOMETRY_COLUMNS for n in (c.name, *c.aliases))
    table = _tables.read(p, _IRREGULARITY_COLUMNS, ignored=ignored, what="irregularity record")
    step = float(dx)
    if not (math.isfinite(step) and step > 0):
        raise InvalidArgumentError("`dx` must be > 0", argument="dx", value=step)
    if len(table) < 2:
        raise _tables.file_error(p, "an irregularity record needs at least two rows")
    distance = _increasing(table)
    for col in _COLUMN_OF.values():
        lim = IRREGULARITY_LIMIT / table.factor(col)
        table.check(
            col,
            np.abs(table.number(col)) <= IRREGULARITY_LIMIT,
            f"at most {lim:g} in magnitude (an irregularity: is the unit right, the design "
            "cant or the nominal gauge left in?)",
        )
    rel = distance - distance[0]
    span = float(rel[-1])
    if span < step:
        raise _tables.file_error(p, f"the record spans {span:g} m, less than `dx` = {step:g} m")
    n = int(math.floor(span / step * (1.0 + 1e-12))) + 1
    s = np.arange(n) * step
    parts = [np.interp(s, rel, table.number(_COLUMN_OF[c])) for c in COMPONENTS]
    return Irregularities(s, *parts)


def write_irregularities(
    path: str | os.PathLike[str],
    irregularities: Irregularities,
    *,
    unit: str = "mm",
    decimals: int | None = None,
    comment: str = "",
) -> Path:
    """Write irregularities as a record :func:`read_irregularities` reads.

    Parameters
    ----------
    path
        The CSV file.
    irregularities
        Series on a 1-D grid.
    unit
        ``"mm"`` or ``"m"``.
    decimals
        Decimals written (default 6 in mm, 12 in m: 1 nm, 1e-12 m).
    comment
        Lines written before the header, each prefixed ``# ``.

    Returns
    -------
    Path

    """
    if unit not in ("mm", "m"):
        raise InvalidArgumentError("`unit` must be 'mm' or 'm'", argument="unit")
    f = 1e3 if unit == "mm" else 1.0
    digits = (6 if unit == "mm" else 12) if decimals is None else int(decimals)
    irr = irregularities
    cols = [irr.s] + [np.asarray(getattr(irr, c)) * f for c in COMPONENTS]
    head = f"distance [m],level [{unit}],alignment [{unit}],cross level [{unit}],gauge [{unit}]"
    out = Path(path)
    np.savetxt(
        out,
        np.column_stack(cols),
        delimiter=",",
        header="".join(f"# {line}\n" for line in comment.splitlines()) + head,
        comments="",
        fmt=["%.6f"] + [f"%.{digits}f"] * 4,
    )
    return out


def covering(
    record: Irregularities, length: float, *, source: str = "the record"
) -> Irregularities:
    """Return a record laid along a run of ``length`` m from the record's start.

    The record's ``s = 0`` is the case's start; its end values are held for
    :data:`RUN_MARGIN` beyond both ends on its own grid (the run samples there, before
    its irregularities fade in and past its last wheel).

    Parameters
    ----------
    record
        From :func:`read_irregularities` (a uniform grid from 0).
    length
        Length of the case, m.
    source
        The record's file, for the message.

    Returns
    -------
    Irregularities

    Raises
    ------
    InvalidArgumentError
        The record is shorter than ``length + RUN_MARGIN``.

    """
    s = record.s
    ds = float(s[1] - s[0])
    need = float(length) + RUN_MARGIN
    if s[-1] < need:
        raise InvalidArgumentError(
            f"{source} spans {s[-1]:g} m; a run of {float(length):g} m needs {need:g} m "
            f"({RUN_MARGIN:g} m past the case's end)",
            argument="irregularity_record",
        )
    pad = math.ceil(RUN_MARGIN / ds)
    grid = np.arange(-pad, s.size + pad) * ds + s[0]
    parts = [np.pad(np.asarray(getattr(record, c)), pad, mode="edge") for c in COMPONENTS]
    return Irregularities(grid, *parts)


@functools.lru_cache(maxsize=4)
def _cached(path: str, stamp: tuple[int, int], dx: float) -> Irregularities:
    return read_irregularities(path, dx=dx)


def load_record(path: str | os.PathLike[str], dx: float = DEFAULT_DX) -> Irregularities:
    """Return :func:`read_irregularities`, read once per file version (size, mtime).

    The cycle's runs share it: every (car, case) of every step uses the same record.
    """
    p = os.path.abspath(os.fspath(path))
    try:
        st = os.stat(p)
    except OSError as exc:
        raise _tables.file_error(str(path), f"cannot be read ({exc.strerror or exc})") from exc
    return _cached(p, (st.st_mtime_ns, st.st_size), float(dx))


# ---------------------------------------------------------------------------------------
# Spectra of a record
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SpectrumEstimate:
    """PSDs estimated from a record (:func:`estimate_spectra`).

    Same convention as :meth:`railwear.irregularities.IrregularitySpectrum.psd`: one-sided in
    angular wavenumber, m^2/(rad/m), cross level as the rail height difference.

    Attributes
    ----------
    wavenumber
        Angular wavenumbers of the estimate, rad/m (> 0).
    psd
        Component -> PSD at :attr:`wavenumber`, m^2/(rad/m).
    wavelength_range
        The band the estimate is good for, m (shortest, longest): from 4 grid steps (the
        top octave below the grid's Nyquist wavenumber is bent by the interpolation and
        aliasing of the grid) to a quarter of a segment (below the 4th bin the Hann
        window's main lobe mixes in the removed mean).
    segment_length
        Welch segment length, m.
    segments
        Number of (half-overlapping) segments averaged.
    source
        Where the record came from.

    """

    wavenumber: FloatArray
    psd: Mapping[str, FloatArray]
    wavelength_range: tuple[float, float]
    segment_length: float
    segments: int
    source: str = ""

    def band_means(self, component: str, edges: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Return the band centres and the mean estimate over each band of wavenumbers.

        Parameters
        ----------
        component
            As :meth:`railwear.irregularities.IrregularitySpectrum.psd`.
        edges
            Increasing band edges, rad/m; a bin belongs to the band its wavenumber falls
            in (left edge included).

        Returns
        -------
        centres, means
            Geometric band centres (rad/m) and the mean PSD of the bins in each band
            (NaN for a band without a bin).

        """
        if component not in self.psd:
            raise InvalidArgumentError(
                f"`component` must be one of {', '.join(COMPONENTS)}", argument="component"
            )
        e = finite_array("edges", edges)
        if e.ndim != 1 or e.size < 2 or not np.all(np.diff(e) > 0) or e[0] <= 0:
            raise InvalidArgumentError(
                "`edges` must be increasing positive wavenumbers", argument="edges"
            )
        which = np.searchsorted(e, self.wavenumber, side="right") - 1
        psd = self.psd[component]
        means = np.full(e.size - 1, np.nan)
        for b in range(e.size - 1):
            sel = which == b
            if sel.any():
                means[b] = float(psd[sel].mean())
        return np.sqrt(e[:-1] * e[1:]), means


def estimate_spectra(
    record: Irregularities,
    *,
    segment_length: float | None = None,
    source: str = "",
) -> SpectrumEstimate:
    """Estimate the four PSDs of a record by Welch's method.

    Hann-windowed segments, half overlapping, each with its mean removed, averaged
    (:func:`scipy.signal.welch`, density scaling); the one-sided PSD in cyclic
    wavenumber ``f`` (m^2/(1/m)) is converted to angular wavenumber, ``Omega = 2 pi f``,
    ``S(Omega) = S_f / (2 pi)``, so that its integral over a band is the band's variance.

    Parameters
    ----------
    record
        Irregularities on a uniform grid (:func:`read_irregularities`, or generated).
    segment_length
        Welch segment length, m (default :data:`DEFAULT_SEGMENT_LENGTH`, or a quarter of
        a shorter record).
    source
        Where the record came from, kept with the estimate.

    Returns
    -------
    SpectrumEstimate

    """
    s = record.s
    if s.ndim != 1 or s.size < 16:
        raise InvalidArgumentError("the record needs a 1-D grid of >= 16 points", argument="s")
    steps = np.diff(s)
    ds = float(steps.mean())
    if not np.allclose(steps, ds, rtol=1e-6, atol=0.0):
        raise InvalidArgumentError("the record's grid must be uniform", argument="s")
    span = s.size * ds
    if segment_length is None:
        seg = min(DEFAULT_SEGMENT_LENGTH, span / 4.0)
    else:
        seg = float(segment_length)
        if not (math.isfinite(seg) and 8 * ds <= seg <= span):
            raise InvalidArgumentError(
                f"`segment_length` must lie between 8 grid steps and the record's {span:g} m",
                argument="segment_length",
                value=seg,
            )
    nper = max(8, int(round(seg / ds)))
    nover = nper // 2
    segments = 1 + (s.size - nper) // (nper - nover)
    psd = {}
    f = np.zeros(0)
    for c in COMPONENTS:
        f, pxx = welch(
            np.asarray(getattr(record, c)),
            fs=1.0 / ds,
            window="hann",
            nperseg=nper,
            noverlap=nover,
            detrend="constant",
            scaling="density",
        )
        psd[c] = np.ascontiguousarray(pxx[1:] / (2.0 * math.pi))
    omega = 2.0 * math.pi * f[1:]
    seg_m = nper * ds
    return SpectrumEstimate(
        wavenumber=np.ascontiguousarray(omega),
        psd=psd,
        wavelength_range=(4.0 * ds, seg_m / 4.0),
        segment_length=seg_m,
        segments=segments,
        source=source,
    )
