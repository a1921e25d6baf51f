"""CSV tables whose header gives each column's unit (private to the file readers).

One format for every CSV that :mod:`railwear.line_files`, :mod:`railwear.measured` and
:mod:`railwear.irregularity_records` read:

- comma-separated; lines that are empty or start with ``#`` are skipped (comments);
- the first other line is the header: one name per column, a quantity's name followed
  by its unit in square brackets, e.g. ``radius [m]``, ``cant [mm]``, ``share [%]``;
  names are read case-blind, with ``_`` and ``-`` as spaces (``Cross_level [mm]`` is
  ``cross level [mm]``); a text column (``name``, ``hand``) has no unit;
- then one row per line, as many cells as header names; numbers as Python's ``float``
  writes them (a decimal point, no thousands separator).

A quantity without a unit, a unit the column does not know, an unknown or repeated column,
a short or long row, a cell that is not a number, NaN, or an infinity where none is allowed
is refused with :class:`railwear.errors.InputFileError` naming the file, the row (the
1-based line of the file) and the column as written.
"""

from __future__ import annotations

import csv
import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from railwear.errors import InputFileError

FloatArray = npt.NDArray[np.float64]

#: Units of a length along the track, and their factor to metres.
LENGTH: Mapping[str, float] = {"m": 1.0, "km": 1e3}
#: Units of a height or a small offset (cant, irregularities), and their factor to metres.
HEIGHT: Mapping[str, float] = {"mm": 1e-3, "m": 1.0}
#: Units of a curvature, and their factor to 1/m.
CURVATURE: Mapping[str, float] = {"1/m": 1.0, "1/km": 1e-3, "rad/m": 1.0}
#: Units of a fraction (a share), and their factor to a fraction of one.
FRACTION: Mapping[str, float] = {"-": 1.0, "1": 1.0, "%": 1e-2}

_HEADER = re.compile(r"^\s*(?P<name>[^\[\]]*?)\s*(?:\[\s*(?P<unit>[^\[\]]*?)\s*\])?\s*$")


@dataclass(frozen=True)
class Column:
    """A column a reader knows.

    Attributes
    ----------
    name
        Canonical name (lower case, words separated by single spaces).
    units
        Unit -> factor to SI; None for a text column (no unit allowed).
    required
        Whether the column must be present.
    aliases
        Other names read as this column.
    blank
        Whether a cell may be empty (then NaN in :attr:`Table.values`, True in
        :attr:`Table.blank`; the reader must decide what it means).
    infinite
        Whether ``inf``/``-inf`` is allowed (a tangent's radius).

    """

    name: str
    units: Mapping[str, float] | None
    required: bool = True
    aliases: tuple[str, ...] = ()
    blank: bool = False
    infinite: bool = False


@dataclass(frozen=True, eq=False)
class Table:
    """A table read by :func:`read`: values in SI, and where each came from.

    Attributes
    ----------
    path
        The file, as given.
    header
        Canonical name -> the column's header as written.
    units
        Canonical name -> the unit as written (None for text columns).
    lines
        1-based line of the file of each data row.
    values
        Canonical name -> float64 array in SI units (numbers) or tuple of stripped
        strings (text).
    blank
        Canonical name -> where a cell was empty (columns that allow it).
    factors
        Canonical name -> factor from the unit as written to SI (numeric columns).

    """

    path: str
    header: dict[str, str]
    units: dict[str, str | None]
    lines: tuple[int, ...]
    values: dict[str, FloatArray | tuple[str, ...]] = field(repr=False)
    blank: dict[str, npt.NDArray[np.bool_]] = field(repr=False)
    factors: dict[str, float] = field(repr=False)

    def __len__(self) -> int:
        return len(self.lines)

    def number(self, name: str) -> FloatArray:
        """Return a numeric column (SI units)."""
        v = self.values[name]
        assert isinstance(v, np.ndarray)
        return v

    def text(self, name: str) -> tuple[str, ...]:
        """Return a text column (empty strings where blank)."""
        v = self.values[name]
        assert isinstance(v, tuple)
        return v

    def error(
        self,
        message: str,
        *,
        index: int | None = None,
        column: str | None = None,
        value: float | None = None,
    ) -> InputFileError:
        """Return an InputFileError at data row ``index`` and ``column`` (canonical name)."""
        return file_error(
            self.path,
            message,
            row=None if index is None else self.lines[index],
            column=None if column is None else self.header.get(column, column),
            value=value,
        )

    def check(
        self, column: str, ok: npt.NDArray[np.bool_], rule: str, *, si_unit: str = ""
    ) -> None:
        """Raise :meth:`error` at the first row where ``ok`` is False."""
        bad = np.flatnonzero(~ok)
        if bad.size:
            i = int(bad[0])
            v = float(self.number(column)[i])
            scale = self.factor(column)
            shown = f"{v / scale:g}" if scale else f"{v:g}"
            raise self.error(
                f"{shown} must be {rule}{si_unit}", index=i, column=column, value=v / scale
            )

    def factor(self, column: str) -> float:
        """Return the factor from the column's unit as written to SI (1 for text)."""
        return self.factors.get(column, 1.0)


def file_error(
    path: str,
    message: str,
    *,
    row: int | None = None,
    column: str | None = None,
    key: str | None = None,
    value: float | None = None,
) -> InputFileError:
    """Return an InputFileError whose message starts with where: file, row, column or key.

    ``column`` is a CSV column as written in its header, ``key`` a TOML key (e.g.
    ``curve[2].radius``); either is the error's ``column``.
    """
    where = [str(path)]
    if row is not None:
        where.append(f"row {row}")
    if column is not None:
        where.append(f'column "{column}"')
    if key is not None:
        where.append(f"key {key}")
    return InputFileError(
        f"{', '.join(where)}: {message}",
        path=str(path),
        row=row,
        column=column if key is None else key,
        value=value,
    )


def canonical(name: str) -> str:
    """Return a header name read case-blind, ``_`` and ``-`` as spaces, spaces collapsed."""
    return " ".join(re.sub(r"[_\-]", " ", name).lower().split())


def header_names(path: str | os.PathLike[str]) -> tuple[str, ...]:
    """Return the canonical names of a CSV file's header (without units)."""
    p = str(path)
    for _, cells in _rows(p):
        out = []
        for cell in cells:
            m = _HEADER.match(cell)
            out.append(canonical(m.group("name")) if m else canonical(cell))
        return tuple(out)
    raise file_error(p, "the file holds no header line")


def _rows(path: str) -> list[tuple[int, list[str]]]:
    """Return (1-based line, cells) of every line that is not empty or a comment."""
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            lines = f.read().splitlines()
    except OSError as exc:
        raise file_error(path, f"cannot be read ({exc.strerror or exc})") from exc
    except UnicodeDecodeError as exc:
        raise file_error(path, f"is not UTF-8 text ({exc.reason})") from exc
    out = []
    for k, text in enumerate(lines, start=1):
        stripped = text.strip()
        if not stripped or stripped.startswith("#"):
            continue
        out.append((k, next(csv.reader([text]))))
    return out


def read(
    path: str | os.PathLike[str],
    columns: Sequence[Column],
    *,
    ignored: Sequence[str] = (),
    what: str = "table",
) -> Table:
    """Read a CSV table of the known ``columns``; see the module notes for the format.

    Parameters
    ----------
    path
        The CSV file.
    columns
        The columns the reader knows.
    ignored
        Canonical names of columns that may be present and are skipped (another reader's
        columns in a combined export).
    what
        What the file is, for the messages (e.g. ``"line"``).

    Returns
    -------
    Table

    Raises
    ------
    InputFileError
        Naming the file, and the row and column where the problem is at one.

    """
    p = str(path)
    rows = _rows(p)
    if not rows:
        raise file_error(p, f"the {what} file holds no header line")
    header_line, header = rows[0]
    by_name: dict[str, Column] = {}
    for column in columns:
        for n in (column.name, *column.aliases):
            by_name[n] = column
    known = ", ".join(f"{c.name} [{'|'.join(c.units)}]" if c.units else c.name for c in columns)
    index: dict[str, int] = {}
    heads: dict[str, str] = {}
    units: dict[str, str | None] = {}
    factors: dict[str, float] = {}
    skip = {canonical(n) for n in ignored}
    for j, cell in enumerate(header):
        m = _HEADER.match(cell)
        name = canonical(m.group("name")) if m else ""
        unit = m.group("unit") if m else None
        shown = cell.strip()
        if not name:
            raise file_error(p, "an empty column name in the header", row=header_line)
        col = by_name.get(name)
        if col is None:
            if name in skip:
                continue
            raise file_error(
                p,
                f"unknown column for a {what} file; the columns are: {known}",
                row=header_line,
                column=shown,
            )
        if col.name in index:
            raise file_error(
                p,
                f'repeats the column "{heads[col.name]}"',
                row=header_line,
                column=shown,
            )
        if col.units is None:
            if unit is not None:
                raise file_error(p, "a text column takes no unit", row=header_line, column=shown)
        elif unit is None:
            raise file_error(
                p,
                f"needs its unit in brackets, one of {', '.join(col.units)} "
                f'(e.g. "{col.name} [{next(iter(col.units))}]")',
                row=header_line,
                column=shown,
            )
        elif unit not in col.units:
            raise file_error(
                p,
                f"unknown unit [{unit}]; {col.name} takes {', '.join(col.units)}",
                row=header_line,
                column=shown,
            )
        index[col.name] = j
        heads[col.name] = shown
        units[col.name] = unit
        if col.units is not None and unit is not None:
            factors[col.name] = col.units[unit]
    for col in columns:
        if col.required and col.name not in index:
            unit_hint = f" [{next(iter(col.units))}]" if col.units else ""
            raise file_error(
                p,
                f'lacks the column "{col.name}{unit_hint}" (the header is: {", ".join(header)})',
                row=header_line,
            )
    data = rows[1:]
    width = len(header)
    numbers: dict[str, list[float]] = {c: [] for c in index if factors.get(c) is not None}
    texts: dict[str, list[str]] = {c: [] for c in index if c not in numbers}
    blanks: dict[str, list[bool]] = {c: [] for c in index}
    spec = {c.name: c for c in columns}
    for line, cells in data:
        if len(cells) != width:
            raise file_error(
                p,
                f"has {len(cells)} cells, the header {width}",
                row=line,
            )
        for name, j in index.items():
            raw = cells[j].strip()
            col = spec[name]
            blanks[name].append(raw == "")
            if name in texts:
                texts[name].append(raw)
                continue
            if raw == "":
                if not col.blank:
                    raise file_error(p, "is empty", row=line, column=heads[name])
                numbers[name].append(math.nan)
                continue
            try:
                x = float(raw)
            except ValueError:
                raise file_error(
                    p, f"{raw!r} is not a number", row=line, column=heads[name]
                ) from None
            if math.isnan(x) or (math.isinf(x) and not col.infinite):
                raise file_error(p, f"{raw!r} is not a finite number", row=line, column=heads[name])
            numbers[name].append(x * factors[name])
    values: dict[str, FloatArray | tuple[str, ...]] = {
        n: np.array(v, dtype=np.float64) for n, v in numbers.items()
    }
    values.update({n: tuple(v) for n, v in texts.items()})
    return Table(
        path=p,
        header=heads,
        units=units,
        lines=tuple(line for line, _ in data),
        values=values,
        blank={n: np.array(v, dtype=bool) for n, v in blanks.items()},
        factors=factors,
    )
