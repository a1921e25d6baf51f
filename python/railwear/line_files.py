"""Line files: the TOML and CSV files a user writes, read into a :class:`railwear.line.Line`.

TOML (``.toml``), plain SI numbers (m; shares as fractions of one)::

    name = "My line"              # optional
    unit_length = 5000.0          # m, optional: what the shares are of (default 5 km)

    [tangent]
    share = 0.75

    [[curve]]
    radius = 4000.0               # m
    cant = 0.12                   # m, superelevation over the 1.5 m rail spacing
    transition = 300.0            # m
    share = 0.15
    hand = "left"                 # optional: left or right; default alternating
    curve_length = 250.0          # m, optional: default share * unit_length
    lead_in = 150.0               # m, optional: default the paper's rule
    name = "R4000"                # optional: default R<radius>

    [[measured]]                  # optional: a measured stretch
    file = "curve-12.csv"         # relative to this file (railwear.measured format)
    share = 0.10
    cutoff = 40.0                 # m, optional: its low-pass
    name = "curve 12"             # optional: default the file's name

CSV (``.csv``), one row per curve and one tangent row (radius ``inf``), the units in the
header (railwear's CSV format, :mod:`railwear._tables`)::

    name,radius [m],cant [mm],transition [m],share [%],hand
    tangent,inf,0,0,75,
    R4000,4000,120,300,15,left
    R6000,6000,100,250,10,right

Columns: ``radius`` [m, km], ``cant`` [mm, m], ``transition`` [m, km], ``share`` [%, -,
1], optional ``name``, ``hand`` (left, right), ``curve length`` and ``lead in`` [m, km]
(empty for the default). A CSV that has a ``distance`` column is a measured geometry
record instead (:func:`railwear.measured.read_geometry`), read as a line of that one
record, share 1.

Checks: shares in [0, 1] summing to 1 within :data:`SHARE_TOLERANCE`, radii > 0, cant
in [0, 1.5 m), lengths >= 0, names unique, known keys and columns only; a bad file is
refused with :class:`railwear.errors.InputFileError` naming the file, the row and column
(CSV) or key (TOML).
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from railwear import _tables
from railwear._args import nonnegative
from railwear.errors import InputFileError, InvalidArgumentError
from railwear.line import SHARE_TOLERANCE, Curve, Line, MeasuredSection
from railwear.measured import DEFAULT_CUTOFF, read_geometry
from railwear.track import PAPER_UNIT_LENGTH

__all__ = ["read_line"]

_HANDS = {"left": 1, "right": -1}
_TOP_KEYS = ("name", "unit_length", "tangent", "curve", "measured")
_TANGENT_KEYS = ("share",)
_CURVE_KEYS = (
    "radius",
    "cant",
    "transition",
    "share",
    "hand",
    "curve_length",
    "lead_in",
    "name",
)
_MEASURED_KEYS = ("file", "share", "cutoff", "name")
_CSV_COLUMNS = (
    _tables.Column("name", None, required=False),
    _tables.Column("radius", _tables.LENGTH, infinite=True),
    _tables.Column("cant", _tables.HEIGHT, aliases=("superelevation",), blank=True),
    _tables.Column("transition", _tables.LENGTH, aliases=("transition length",), blank=True),
    _tables.Column("share", _tables.FRACTION),
    _tables.Column("hand", None, required=False, aliases=("direction",)),
    _tables.Column("curve length", _tables.LENGTH, required=False, blank=True),
    _tables.Column("lead in", _tables.LENGTH, required=False, blank=True),
)


def read_line(path: str | os.PathLike[str]) -> Line:
    """Read a line file: TOML, a CSV of curves, or a CSV measured geometry record.

    Parameters
    ----------
    path
        ``.toml`` or ``.csv`` (see the module notes); a CSV with a ``distance`` column is
        a measured geometry record (:meth:`railwear.line.Line.measured`).

    Returns
    -------
    Line

    Raises
    ------
    InputFileError
        Naming the file and the row and column or key.

    """
    p = str(path)
    suffix = Path(p).suffix.lower()
    if suffix == ".toml":
        return _from_toml(p)
    if suffix == ".csv":
        if "distance" in _tables.header_names(p):
            return Line.measured(p)
        return _from_csv(p)
    raise _tables.file_error(p, "a line file is .toml or .csv")


def _from_toml(path: str) -> Line:
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except OSError as exc:
        raise _tables.file_error(path, f"cannot be read ({exc.strerror or exc})") from exc
    except tomllib.TOMLDecodeError as exc:
        raise _tables.file_error(path, f"is not valid TOML ({exc})") from exc
    _known(path, doc, _TOP_KEYS, "")
    name = doc.get("name", Path(path).stem)
    if not isinstance(name, str):
        raise _tables.file_error(path, "must be a string", key="name")
    tangent = doc.get("tangent", {})
    if not isinstance(tangent, Mapping):
        raise _tables.file_error(path, "must be a table ([tangent] share = ...)", key="tangent")
    _known(path, tangent, _TANGENT_KEYS, "tangent.")
    sections: list[Curve | MeasuredSection] = []
    for kind, keys in (("curve", _CURVE_KEYS), ("measured", _MEASURED_KEYS)):
        items = doc.get(kind, [])
        if not isinstance(items, list) or not all(isinstance(t, Mapping) for t in items):
            raise _tables.file_error(path, f"must be an array of tables ([[{kind}]])", key=kind)
        for j, item in enumerate(items, start=1):
            prefix = f"{kind}[{j}]."
            _known(path, item, keys, prefix)
            needed = ("radius", "cant", "transition") if kind == "curve" else ("file",)
            for req in (*needed, "share"):
                if req not in item:
                    raise _tables.file_error(path, "is missing", key=prefix + req)
            if kind == "curve":
                sections.append(_toml_curve(path, item, prefix))
            else:
                sections.append(_toml_measured(path, item, prefix))
    with _keyed(path, "tangent.share"):
        share = tangent.get("share", 0.0)
        nonnegative("share", share)
    with _keyed(path, None):
        return Line(
            tangent_share=share,
            sections=tuple(sections),
            unit_length=doc.get("unit_length", PAPER_UNIT_LENGTH),
            name=name,
            source=path,
        )


def _toml_curve(path: str, item: Mapping[str, object], prefix: str) -> Curve:
    hand = item.get("hand")
    if hand is not None and hand not in _HANDS:
        raise _tables.file_error(path, f"must be left or right, not {hand!r}", key=prefix + "hand")
    # The values as the TOML file gives them: Curve checks them.
    kwargs: dict[str, Any] = {k: item[k] for k in ("radius", "cant", "transition", "share")}
    for k in ("curve_length", "lead_in", "name"):
        if k in item:
            kwargs[k] = item[k]
    with _keyed(path, None, prefix):
        return Curve(direction=None if hand is None else _HANDS[str(hand)], **kwargs)


def _toml_measured(path: str, item: Mapping[str, object], prefix: str) -> MeasuredSection:
    file = item["file"]
    if not isinstance(file, str):
        raise _tables.file_error(path, "must be a file name", key=prefix + "file")
    where = Path(file) if Path(file).is_absolute() else Path(path).parent / file
    with _keyed(path, None, prefix):
        share = nonnegative("share", item["share"], maximum=1.0 + SHARE_TOLERANCE)
        cutoff = nonnegative("cutoff", item.get("cutoff", DEFAULT_CUTOFF))
        name = item.get("name")
        if name is not None and not isinstance(name, str):
            raise InvalidArgumentError("`name` must be a string", argument="name")
    case = read_geometry(where, cutoff=cutoff, share=share, name=name)
    return MeasuredSection(case, share)


class _keyed:
    """Turn an InvalidArgumentError inside into an InputFileError at a TOML key."""

    def __init__(self, path: str, key: str | None, prefix: str = "") -> None:
        self.path, self.key, self.prefix = path, key, prefix

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind: object, exc: BaseException | None, tb: object) -> None:
        if isinstance(exc, InvalidArgumentError) and not isinstance(exc, InputFileError):
            key = self.key
            if key is None:
                arg = exc.argument or ""
                key = self.prefix + {"direction": "hand", "tangent_share": "tangent.share"}.get(
                    arg, arg
                )
            if key == "shares":
                key = None
            raise _tables.file_error(self.path, str(exc), key=key, value=exc.value) from exc


def _known(path: str, table: Mapping[str, object], keys: Sequence[str], prefix: str) -> None:
    for k in table:
        if k not in keys:
            raise _tables.file_error(
                path,
                f"unknown key; {prefix[:-1] or 'the top level'} takes {', '.join(keys)}",
                key=prefix + k,
            )


def _from_csv(path: str) -> Line:
    table = _tables.read(path, _CSV_COLUMNS, what="line")
    radius = table.number("radius")
    tangent_rows = np.flatnonzero(np.isinf(radius))
    if tangent_rows.size == 0:
        raise _tables.file_error(
            path, "has no tangent row: add one with radius inf and the tangent share"
        )
    if tangent_rows.size > 1:
        raise table.error(
            "a second tangent row (radius inf)", index=int(tangent_rows[1]), column="radius"
        )
    t_row = int(tangent_rows[0])
    if radius[t_row] < 0:
        raise table.error("a tangent is +inf", index=t_row, column="radius")
    names = table.text("name") if "name" in table.values else ("",) * len(table)
    hands = table.text("hand") if "hand" in table.values else ("",) * len(table)
    sections: list[Curve | MeasuredSection] = []
    for i in range(len(table)):
        if i == t_row:
            for col in ("cant", "transition", "curve length", "lead in"):
                if col in table.values and not table.blank[col][i] and table.number(col)[i] != 0:
                    raise table.error("must be empty or 0 on the tangent row", index=i, column=col)
            if hands[i]:
                raise table.error("must be empty on the tangent row", index=i, column="hand")
            continue
        for col in ("cant", "transition"):
            if table.blank[col][i]:
                raise table.error("is empty", index=i, column=col)
        hand = hands[i].lower()
        if hand and hand not in _HANDS:
            raise table.error(f"{hands[i]!r} must be left or right", index=i, column="hand")
        kwargs: dict[str, float] = {}
        for col, key in (("curve length", "curve_length"), ("lead in", "lead_in")):
            if col in table.values and not table.blank[col][i]:
                kwargs[key] = float(table.number(col)[i])
        fields = {
            "radius": "radius",
            "cant": "cant",
            "transition": "transition",
            "share": "share",
            "curve_length": "curve length",
            "lead_in": "lead in",
            "direction": "hand",
            "name": "name",
        }
        try:
            sections.append(
                Curve(
                    radius=float(radius[i]),
                    cant=float(table.number("cant")[i]),
                    transition=float(table.number("transition")[i]),
                    share=float(table.number("share")[i]),
                    direction=_HANDS[hand] if hand else None,
                    name=names[i] or None,
                    **kwargs,
                )
            )
        except InvalidArgumentError as exc:
            column = fields.get(exc.argument or "", exc.argument)
            raise table.error(_in_unit(table, column, exc), index=i, column=column) from exc
    share = float(table.number("share")[t_row])
    try:
        return Line(
            tangent_share=share,
            sections=tuple(sections),
            name=Path(path).stem,
            source=path,
        )
    except InvalidArgumentError as exc:
        column = "share" if exc.argument in ("shares", "tangent_share") else None
        raise table.error(str(exc), column=column) from exc


def _in_unit(table: _tables.Table, column: str | None, exc: InvalidArgumentError) -> str:
    """Return the message of a Curve's check with the value in the column's unit."""
    if column is None or exc.value is None or column not in table.factors:
        return str(exc)
    f = table.factor(column)
    return f"{exc.value / f:g} {table.units[column]} is out of range ({exc})"
