"""A line as data: its tangent track and curves, each with its share of the running.

A :class:`Line` is what a cycle runs on: a share of tangent track and sections, each a
design curve (:class:`Curve`: radius, cant, transition, share, hand) or a measured
stretch (:class:`MeasuredSection`, a :class:`railwear.measured.MeasuredCase` with its
share). It makes the track cases the runs simulate (:meth:`Line.cases`) and combines
their wear into the line's (:meth:`Line.rate`). :meth:`Line.paper` is the paper's
Table 1; :func:`railwear.line_files.read_line` reads a line a user writes.

The paper's rule, generalised (:func:`railwear.track.paper_cases` for Table 1): a design
curve's case is a lead-in tangent, its transition and its circular curve of ``share *
unit_length``; the tangent share holds the tangents and every transition, and what it
leaves after the transitions (and any lead-in a curve gives) is split equally among the
curves' lead-ins. The line's wear per metre is ::

    tangent_share * mean(tangent rates) + sum(share_i * curve rate_i)

the tangent rate of each case with a lead-in averaged, each section's transition and
curve (or a measured section's whole record) weighted by its share.

The files a user writes (TOML or CSV) are read by :mod:`railwear.line_files`.
"""

from __future__ import annotations

import numbers
import os
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from railwear._args import nonnegative
from railwear.errors import InvalidArgumentError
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
        set_(self, "radius", nonnegative("radius", self.radius, strict=True))
        c = self.cant
        if isinstance(c, numbers.Real) and not isinstance(c, bool) and c >= RAIL_SPACING:
            raise InvalidArgumentError(
                f"`cant` = {c} m must be below the rail spacing {RAIL_SPACING} m (in metres: "
                "150 mm is 0.15)",
                argument="cant",
                value=float(c),
            )
        set_(self, "cant", nonnegative("cant", self.cant, maximum=RAIL_SPACING))
        set_(self, "transition", nonnegative("transition", self.transition))
        set_(self, "share", nonnegative("share", self.share, maximum=1.0 + SHARE_TOLERANCE))
        d = self.direction
        if d is not None and (isinstance(d, bool) or d not in (1, -1)):
            raise InvalidArgumentError(
                f"`direction` must be +1 (left), -1 (right) or None, not {d!r}",
                argument="direction",
            )
        if self.curve_length is not None:
            set_(self, "curve_length", nonnegative("curve_length", self.curve_length))
        if self.lead_in is not None:
            set_(self, "lead_in", nonnegative("lead_in", self.lead_in))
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
        object.__setattr__(self, "share", nonnegative("share", self.share, maximum=1.0 + 1e-6))


@dataclass(frozen=True)
class Line:
    """A line: a tangent share and sections (design curves, measured stretches).

    See the module notes for the rule that sizes the cases and the line rate, and
    :mod:`railwear.line_files` for the files.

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
        set_(self, "tangent_share", nonnegative("tangent_share", self.tangent_share, maximum=1.5))
        if self.tangent_share > 1.0 + SHARE_TOLERANCE:
            raise InvalidArgumentError(
                f"`tangent_share` = {self.tangent_share} must be <= 1", argument="tangent_share"
            )
        set_(self, "unit_length", nonnegative("unit_length", self.unit_length, strict=True))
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
        ell = nonnegative("case_length", case_length, strict=True)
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
