"""The columns of a recording car's CSV exports, shared by the readers of its two kinds.

A geometry record (:func:`railwear.measured.read_geometry`) and an irregularity record
(:func:`railwear.irregularity_records.read_irregularities`) share the distance column and
its check (increasing, without long gaps), and one file may hold both (a combined
export), so each reader skips the other's columns: the columns of both live here, once,
and neither reader's module imports the other.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from railwear import _tables

FloatArray = npt.NDArray[np.float64]

#: Largest gap between two points of a record, in multiples of its median step
#: (assumption: a longer gap is missing data, which interpolation would fill with a
#: straight line).
MAX_GAP = 10.0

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
