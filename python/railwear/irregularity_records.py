"""Measured irregularity records: a recording car's track irregularities, and their spectra.

An irregularity record is a CSV file with units in its header (the format of every
railwear CSV: comma-separated, ``#`` comments, ``name [unit]`` headers, see
:mod:`railwear._tables`), one row per measuring point in order of distance:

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

One file may hold both kinds, the irregularities and the geometry of
:mod:`railwear.measured` (a combined export): each reader skips the other's columns.

:func:`estimate_spectra` estimates a record's PSDs (Welch) in the units and wavenumber
convention of :meth:`railwear.irregularities.IrregularitySpectrum.psd`, to set against the
built-in spectra (:func:`railwear.plots.irregularity_spectra`).

:func:`covering` lays a record along a run and :func:`load_record` reads it once per file
version for the cycle's runs. Separate from :mod:`railwear.irregularities` (the spectra and
generated series it builds on) because files of measurements, and estimates from them, are
another concern than the model of the irregularities; and from :mod:`railwear.measured`,
whose geometry records are track cases.
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np
import numpy.typing as npt
from scipy.signal import welch

from railwear import _tables
from railwear._args import finite_array
from railwear._track_records import _GEOMETRY_COLUMNS, _IRREGULARITY_COLUMNS, _increasing
from railwear.errors import InvalidArgumentError
from railwear.irregularities import COMPONENTS, DEFAULT_DX, Irregularities

__all__ = [
    "DEFAULT_SEGMENT_LENGTH",
    "IRREGULARITY_LIMIT",
    "RUN_MARGIN",
    "SpectrumEstimate",
    "covering",
    "estimate_spectra",
    "load_record",
    "read_irregularities",
    "write_irregularities",
]

FloatArray = npt.NDArray[np.float64]

#: Largest magnitude of a measured irregularity, m. Assumption: 100 mm is far beyond the
#: immediate-action limits of track geometry (tens of millimetres, EN 13848-5); a larger
#: value is a unit mix-up, a cross level with the design cant in it, or the gauge itself
#: instead of its deviation.
IRREGULARITY_LIMIT = 0.1
#: Length of record a run needs beyond the end of its case, and the padding laid before
#: and after a record by :func:`covering`, m: a run's car reaches its lead
#: (:attr:`railwear.car_model.Car.lead`, 11 m for the presets, 11.78 m for the Manchester
#: vehicle) past the case's end and
#: samples the irregularities 22 m beyond both ends (20 m of geometry, 2 m of spline).
RUN_MARGIN = 25.0
#: Default Welch segment length, m (assumption: resolves wavelengths up to a quarter of
#: it, 250 m, beyond the Chinese spectrum's 200 m; shortened to a quarter of a shorter
#: record so that it averages at least seven half-overlapping segments).
DEFAULT_SEGMENT_LENGTH = 1000.0
#: Record column of each Irregularities component.
_COLUMN_OF = {
    "vertical": "level",
    "alignment": "alignment",
    "cross_level": "cross level",
    "gauge": "gauge",
}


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
    s = cast(FloatArray, np.arange(n) * step)
    vertical, alignment, cross_level, gauge = (
        np.interp(s, rel, table.number(_COLUMN_OF[c])) for c in COMPONENTS
    )
    return Irregularities(s, vertical, alignment, cross_level, gauge)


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
    vertical, alignment, cross_level, gauge = (
        np.pad(np.asarray(getattr(record, c)), pad, mode="edge") for c in COMPONENTS
    )
    return Irregularities(grid, vertical, alignment, cross_level, gauge)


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
