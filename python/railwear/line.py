"""A line as data: its tangent track and curves, each with its share of the running.

A :class:`Line` is what a cycle runs on: a share of tangent track and sections, each a
design curve (:class:`Curve`: radius, cant, transition, share, hand) or a measured
stretch (:class:`MeasuredSection`, a :class:`railwear.measured.MeasuredCase` with its
share). It makes the track cases the runs simulate (:meth:`Line.cases`) and combines
their wear into the line's (:meth:`Line.rate`). :meth:`Line.paper` is the paper's
Table 1; :meth:`Line.read` reads a line a user writes.

The paper's rule, generalised (:func:`railwear.track.paper_cases` for Table 1): a design
curve's case is a lead-in tangent, its transition and its circular curve of ``share *
unit_length``; the tangent share holds the tangents and every transition, and what it
leaves after the transitions (and any lead-in a curve gives) is split equally among the
curves' lead-ins. The line's wear per metre is ::

    tangent_share * mean(tangent rates) + sum(share_i * curve rate_i)

the tangent rate of each case with a lead-in averaged, each section's transition and
curve (or a measured section's whole record) weighted by its share.

Files
-----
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

import math
import numbers
import os
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from railwear import _tables
from railwear.errors import InputFileError, InvalidArgumentError
from railwear.measured import DEFAULT_CUTOFF, MeasuredCase, read_geometry
from railwear.track import (
    PAPER_TABLE_1,
    PAPER_TANGENT_SHARE,
    PAPER_UNIT_LENGTH,
    RAIL_SPACING,
    TrackCase,
)

__all__ = [
    "MIN_CASE_CURVE",
    "SHARE_TOLERANCE",
    "Case",
    "Curve",
    "Line",
    "MeasuredSection",
    "case_data",
    "case_from_data",
]

FloatArray = npt.NDArray[np.float64]
#: A track case a line makes: a design case or a measured one.
Case = TrackCase | MeasuredCase

#: How far the shares of a line may sum from 1 (assumption: 1e-6, rounding of shares
#: written to six decimals; a table that does not add up is refused, not rescaled).
SHARE_TOLERANCE = 1e-6
#: Least circular curve a shortened design case keeps, m (the cycle's quick runs: a case
#: is never shortened below its transitions plus this).
MIN_CASE_CURVE = 100.0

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


def _positive(
    name: str, value: object, *, strict: bool = False, maximum: float = math.inf
) -> float:
    """Return a finite real number >= 0 (> 0 with ``strict``, < ``maximum``), or raise."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidArgumentError(f"`{name}` must be a number, not {value!r}", argument=name)
    x = float(value)
    if not math.isfinite(x) or x < 0 or (strict and x == 0) or x >= maximum:
        rule = "> 0" if strict else ">= 0"
        if maximum < math.inf:
            rule += f" and below {maximum:g}"
        raise InvalidArgumentError(f"`{name}` = {x} must be finite, {rule}", argument=name, value=x)
    return x


@dataclass(frozen=True)
class Curve:
    """A design curve of a line, simulated as one case (lead-in, transition, curve).

    Attributes
    ----------
    radius
        Radius of the circular curve, m (> 0, finite).
    cant
        Superelevation on the circular curve, m, below the rail spacing (1.5 m).
    transition
        Length of the transition, m (clothoid and linear cant ramp).
    share
        Share of the line's running on curves of this kind (its transitions included),
        fraction.
    direction
        +1 left, -1 right, or None: alternate along the line's curves, left first.
    curve_length
        Simulated length of the circular curve, m; None: ``share * unit_length``.
    lead_in
        Simulated lead-in tangent, m; None: the paper's rule (see the module notes).
    name
        Label; None: ``R<radius>``.

    """

    radius: float
    cant: float
    transition: float
    share: float
    direction: int | None = None
    curve_length: float | None = None
    lead_in: float | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "radius", _positive("radius", self.radius, strict=True))
        c = self.cant
        if isinstance(c, numbers.Real) and not isinstance(c, bool) and c >= RAIL_SPACING:
            raise InvalidArgumentError(
                f"`cant` = {c} m must be below the rail spacing {RAIL_SPACING} m (in metres: "
                "150 mm is 0.15)",
                argument="cant",
                value=float(c),
            )
        set_(self, "cant", _positive("cant", self.cant, maximum=RAIL_SPACING))
        set_(self, "transition", _positive("transition", self.transition))
        set_(self, "share", _positive("share", self.share, maximum=1.0 + SHARE_TOLERANCE))
        d = self.direction
        if d is not None and (isinstance(d, bool) or d not in (1, -1)):
            raise InvalidArgumentError(
                f"`direction` must be +1 (left), -1 (right) or None, not {d!r}",
                argument="direction",
            )
        if self.curve_length is not None:
            set_(self, "curve_length", _positive("curve_length", self.curve_length))
        if self.lead_in is not None:
            set_(self, "lead_in", _positive("lead_in", self.lead_in))
        if self.name is not None and not isinstance(self.name, str):
            raise InvalidArgumentError("`name` must be a string", argument="name")


@dataclass(frozen=True)
class MeasuredSection:
    """A measured stretch of a line with its share: simulated as its record.

    Attributes
    ----------
    case
        The measured geometry (:func:`railwear.measured.read_geometry`).
    share
        Share of the line's running it stands for, fraction.

    """

    case: MeasuredCase
    share: float

    def __post_init__(self) -> None:
        if not isinstance(self.case, MeasuredCase):
            raise InvalidArgumentError("`case` must be a MeasuredCase", argument="case")
        object.__setattr__(self, "share", _positive("share", self.share, maximum=1.0 + 1e-6))


@dataclass(frozen=True)
class Line:
    """A line: a tangent share and sections (design curves, measured stretches).

    See the module notes for the files, the rule that sizes the cases and the line rate.

    Attributes
    ----------
    tangent_share
        Share of the running on tangent track (with the design curves' transitions in
        their own shares), fraction.
    sections
        The curves and measured stretches, in order.
    unit_length
        Length the shares are of, m (the paper's 5 km): sizes the design cases.
    name
        Label.
    source
        The file it was read from ("" if built in code).

    """

    tangent_share: float
    sections: tuple[Curve | MeasuredSection, ...]
    unit_length: float = PAPER_UNIT_LENGTH
    name: str = "line"
    source: str = ""

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "tangent_share", _positive("tangent_share", self.tangent_share, maximum=1.5))
        if self.tangent_share > 1.0 + SHARE_TOLERANCE:
            raise InvalidArgumentError(
                f"`tangent_share` = {self.tangent_share} must be <= 1", argument="tangent_share"
            )
        set_(self, "unit_length", _positive("unit_length", self.unit_length, strict=True))
        sections = tuple(self.sections)
        for k, sec in enumerate(sections):
            if not isinstance(sec, Curve | MeasuredSection):
                raise InvalidArgumentError(
                    f"`sections[{k}]` must be a Curve or a MeasuredSection", argument="sections"
                )
        set_(self, "sections", sections)
        total = self.tangent_share + sum(sec.share for sec in sections)
        if abs(total - 1.0) > SHARE_TOLERANCE:
            raise InvalidArgumentError(
                f"the shares sum to {total:.9g}, not 1 (tangent {self.tangent_share:g}, "
                f"sections {', '.join(f'{sec.share:g}' for sec in sections) or 'none'}; "
                f"tolerance {SHARE_TOLERANCE:g})",
                argument="shares",
                value=total,
            )
        if not sections and self.tangent_share == 0:
            raise InvalidArgumentError("a line needs a section or tangent track", argument="share")
        if self.tangent_share > 0 and self._designed() and not self._lead_in_cases():
            raise InvalidArgumentError(
                "the tangent share needs a curve with a lead-in tangent (every `lead_in` is "
                "0): give one a lead-in",
                argument="lead_in",
            )
        names = [self._name(k) for k in range(len(sections))]
        explicit = [n for n, sec in zip(names, sections, strict=True) if _given_name(sec)]
        dup = sorted({n for n in explicit if explicit.count(n) > 1})
        if dup:
            raise InvalidArgumentError(
                f"two sections are named {dup[0]!r}: names must be unique", argument="name"
            )
        self._lead_in_lengths()  # refuses a unit too short for the transitions

    # -- constructors -----------------------------------------------------------------

    @classmethod
    def paper(cls) -> Line:
        """Return the paper's Table 1: six curves and 71.9 % tangent track of a 5 km unit.

        Its cases are exactly :func:`railwear.track.paper_cases`, and its rate the
        cycle's former ``_line_rate`` (the same operations in the same order).
        """
        curves = tuple(
            Curve(radius=r, cant=h, transition=lt, share=sh) for r, sh, h, lt in PAPER_TABLE_1
        )
        return cls(
            PAPER_TANGENT_SHARE,
            curves,
            PAPER_UNIT_LENGTH,
            name="paper Table 1 (a Chinese high-speed main line)",
        )

    @classmethod
    def measured(
        cls,
        path: str | os.PathLike[str],
        *,
        cutoff: float = DEFAULT_CUTOFF,
    ) -> Line:
        """Return the line of one measured geometry record, counted whole (share 1).

        Parameters
        ----------
        path
            A measured geometry CSV (:func:`railwear.measured.read_geometry`).
        cutoff
            Its low-pass cut-off wavelength, m.

        Returns
        -------
        Line

        """
        case = read_geometry(path, cutoff=cutoff, share=1.0)
        return cls(0.0, (MeasuredSection(case, 1.0),), name=case.name, source=str(path))

    @classmethod
    def read(cls, path: str | os.PathLike[str]) -> Line:
        """Read a line file: TOML, a CSV of curves, or a CSV measured geometry record.

        Parameters
        ----------
        path
            ``.toml`` or ``.csv`` (see the module notes).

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
                return cls.measured(p)
            return _from_csv(p)
        raise _tables.file_error(p, "a line file is .toml or .csv")

    # -- cases and rate ---------------------------------------------------------------

    def _designed(self) -> list[int]:
        return [k for k, sec in enumerate(self.sections) if isinstance(sec, Curve)]

    def _lead_in_cases(self) -> list[int]:
        """Return the indices of the cases with a lead-in (whose tangent rates count)."""
        ks = self._designed()
        if not ks:
            return [len(self.sections)] if self.tangent_share > 0 else []
        lead = self._lead_in_lengths()
        return [k for k in ks if lead[k] > 0.0]

    def _lead_in_lengths(self) -> dict[int, float]:
        """Lead-in of each design curve, m (the paper's rule where none is given)."""
        u = self.unit_length
        curves = {k: sec for k, sec in enumerate(self.sections) if isinstance(sec, Curve)}
        given = [c.lead_in for c in curves.values() if c.lead_in is not None]
        free = [k for k, c in curves.items() if c.lead_in is None]
        # The same operations as track.paper_cases when no lead-in is given (x - 0 is x).
        transitions = sum(c.transition for c in curves.values())
        tangent_total = self.tangent_share * u - transitions - sum(given)
        if free and tangent_total < 0.0:
            raise InvalidArgumentError(
                f"`unit_length` = {u:g} m leaves no lead-in tangent: the tangent share "
                f"{self.tangent_share:g} of it is {self.tangent_share * u:g} m, the "
                f"transitions and lead-ins given {transitions + sum(given):g} m (lengthen "
                "the unit or give the curves a lead_in)",
                argument="unit_length",
                value=u,
            )
        tangent = tangent_total / len(free) if free else 0.0
        return {k: (tangent if c.lead_in is None else c.lead_in) for k, c in curves.items()}

    def _name(self, k: int) -> str:
        sec = self.sections[k]
        if isinstance(sec, MeasuredSection):
            return sec.case.name
        return sec.name if sec.name is not None else f"R{sec.radius:.0f}"

    def cases(self, case_length: float | None = None) -> tuple[Case, ...]:
        """Return the track cases to simulate, one per section (and a tangent if none).

        Parameters
        ----------
        case_length
            If set, a shorter case for quick runs, m: a design case keeps its
            transitions and at least :data:`MIN_CASE_CURVE` of curve
            (:meth:`railwear.track.TrackCase.shortened`), a measured one its first
            ``case_length`` metres. Shares are kept.

        Returns
        -------
        tuple of TrackCase or MeasuredCase
            In the order of :attr:`sections`; a line without design curves and with a
            tangent share ends with a tangent case of ``tangent_share * unit_length``.

        """
        lead = self._lead_in_lengths()
        u = self.unit_length
        names = _unique([self._name(k) for k in range(len(self.sections))])
        out: list[Case] = []
        turn = 0
        for k, sec in enumerate(self.sections):
            if isinstance(sec, MeasuredSection):
                case = sec.case
                if case.share != sec.share or case.name != names[k]:
                    case = MeasuredCase(
                        names[k], case.kappa, case.phi, case.step, sec.share, case.source
                    )
                out.append(case)
                continue
            direction = sec.direction
            if direction is None:
                direction = 1 if turn % 2 == 0 else -1
            turn += 1
            out.append(
                TrackCase(
                    name=names[k],
                    radius=sec.radius,
                    superelevation=sec.cant,
                    transition_length=sec.transition,
                    curve_length=sec.share * u if sec.curve_length is None else sec.curve_length,
                    tangent_length=lead[k],
                    direction=direction,
                    share=sec.share,
                )
            )
        if not self._designed() and self.tangent_share > 0:
            out.append(TrackCase.tangent(self.tangent_share * u, name="tangent"))
        if case_length is None:
            return tuple(out)
        ell = _positive("case_length", case_length, strict=True)
        short: list[Case] = []
        for c in out:
            if isinstance(c, MeasuredCase):
                short.append(c.shortened(ell) if c.length > ell else c)
                continue
            floor = c.transition_length + c.exit_transition_length + MIN_CASE_CURVE
            length = max(ell, floor)
            short.append(c.shortened(length) if c.length > length else c)
        return tuple(short)

    @property
    def shares(self) -> tuple[float, ...]:
        """Share of each case's transition and curve (a measured case's record), in order.

        A trailing tangent case (a line without design curves) has share 0.
        """
        out = tuple(sec.share for sec in self.sections)
        if not self._designed() and self.tangent_share > 0:
            out += (0.0,)
        return out

    def rate(self, tangent: Sequence[npt.ArrayLike], curve: Sequence[npt.ArrayLike]) -> FloatArray:
        """Combine the cases' section wear rates into the line's, per metre of line.

        ``tangent_share * mean(tangent rates of the cases with a lead-in) + sum(share_k *
        curve rate_k)``; for :meth:`paper` the same operations in the same order as the
        cycle's former ``_line_rate`` (bit for bit).

        Parameters
        ----------
        tangent
            Per case of :meth:`cases`, in order: the wear rate on its lead-in tangent
            (any array shape, the same for all).
        curve
            Per case: the rate on its transition and curve (a measured case: its record).

        Returns
        -------
        ndarray

        """
        shares = self.shares
        if len(tangent) != len(shares) or len(curve) != len(shares):
            raise InvalidArgumentError(
                f"give one tangent and one curve rate per case ({len(shares)}), got "
                f"{len(tangent)} and {len(curve)}",
                argument="curve",
            )
        curves = sum(s * np.asarray(d) for s, d in zip(shares, curve, strict=True))
        with_tangent = self._lead_in_cases()
        if not with_tangent:
            return np.asarray(curves, dtype=np.float64)
        mean = np.mean([np.asarray(tangent[k]) for k in with_tangent], axis=0)
        return self.tangent_share * mean + curves


def _given_name(sec: Curve | MeasuredSection) -> bool:
    return isinstance(sec, MeasuredSection) or sec.name is not None


def _unique(names: list[str]) -> list[str]:
    """Return the names with repeated defaults numbered: ``R7000``, ``R7000 (2)``."""
    seen: dict[str, int] = {}
    out = []
    for n in names:
        seen[n] = seen.get(n, 0) + 1
        out.append(n if seen[n] == 1 else f"{n} ({seen[n]})")
    return out


# -- plain data for workers --------------------------------------------------------------


def case_data(case: Case) -> dict[str, object]:
    """Return a case as plain data (a worker rebuilds it with :func:`case_from_data`)."""
    if isinstance(case, MeasuredCase):
        return {"measured": case.data()}
    return asdict(case)


def case_from_data(data: Mapping[str, object]) -> Case:
    """Rebuild a case from :func:`case_data`."""
    if "measured" in data:
        return MeasuredCase.from_data(cast(Mapping[str, object], data["measured"]))
    return TrackCase(**cast(Mapping[str, Any], data))


# -- files -----------------------------------------------------------------------------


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
        _positive("share", share)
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
        share = _positive("share", item["share"], maximum=1.0 + SHARE_TOLERANCE)
        cutoff = _positive("cutoff", item.get("cutoff", DEFAULT_CUTOFF))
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
