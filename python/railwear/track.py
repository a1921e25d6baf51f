"""Track: design geometry of the track cases.

Frames and signs (the same as :mod:`railwear.geometry`): arc length ``s`` along the track
centreline in the running direction; lateral ``y`` **positive to the left**; vertical
``z`` **positive up**; angles about the forward axis (roll, cant) positive when the
**left** side rises; heading positive turning to the left.

Design geometry
    A :class:`TrackCase` is a lead-in tangent, a clothoid transition, a circular curve of
    one radius and optionally an exit transition and tangent. :meth:`TrackCase.sample`
    gives, exactly and vectorised, the curvature ``kappa(s)`` (positive for a left curve),
    the cant angle ``phi(s)`` (a left curve is banked to the left: its outer, right rail is
    raised and ``phi < 0``), their derivatives and the heading ``psi(s)``.
    :func:`paper_cases` builds the six cases of the paper's Table 1.

The random track irregularities a run adds to a case (their spectra and generated
series) are in :mod:`railwear.irregularities`, in the same frames.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from railwear._args import arrays, check_entries, finite_array, number, shaped
from railwear.errors import InvalidArgumentError

__all__ = [
    "GRAVITY",
    "PAPER_SPEED",
    "PAPER_TABLE_1",
    "PAPER_TANGENT_SHARE",
    "PAPER_UNIT_LENGTH",
    "RAIL_SPACING",
    "Section",
    "TrackCase",
    "TrackSample",
    "balance_speed",
    "paper_cases",
    "unbalanced_lateral_acceleration",
]

FloatArray = npt.NDArray[np.float64]

# ---------------------------------------------------------------------------------------
# Constants
# ---------------------------------------------------------------------------------------

#: Distance between the rail centres (nominal rolling circles) over which cant is
#: measured, m: the usual 1500 mm for standard gauge (the base of the design formula
#: h = 11.8 v^2 / R, h in mm, v in km/h, of European and Chinese cant design).
RAIL_SPACING = 1.5
#: Gravitational acceleration, m/s^2: the railway design value (the 11.8 of the cant
#: formula rests on it; standard gravity is 9.80665).
GRAVITY = 9.81
#: Length of the track unit the paper's shares refer to, m (the paper's six cases, each a
#: tangent, a transition and a curve, sized by these shares of a 5 km unit).
PAPER_UNIT_LENGTH = 5000.0
#: Running speed of the paper's simulations, m/s (300 km/h).
PAPER_SPEED = 300.0 / 3.6
#: The paper's Table 1 (a main high-speed line in China): rows of
#: (radius m, share of the line, superelevation m, transition length m).
PAPER_TABLE_1: tuple[tuple[float, float, float, float], ...] = (
    (3000.0, 0.020, 0.150, 380.0),
    (7000.0, 0.067, 0.150, 540.0),
    (8000.0, 0.053, 0.135, 500.0),
    (9000.0, 0.075, 0.125, 490.0),
    (10000.0, 0.043, 0.115, 430.0),
    (12000.0, 0.023, 0.100, 370.0),
)
#: Share of tangent track in paper Table 1.
PAPER_TANGENT_SHARE = 0.719


# ---------------------------------------------------------------------------------------
# Design geometry
# ---------------------------------------------------------------------------------------


class Section(NamedTuple):
    """One section of a :class:`TrackCase`, from ``start`` to ``end`` (m of arc length).

    ``kind`` is one of ``"tangent"``, ``"transition"``, ``"curve"``,
    ``"exit transition"``, ``"exit tangent"``.
    """

    kind: str
    start: float
    end: float


@dataclass(frozen=True, eq=False)
class TrackSample:
    """Design geometry of a track case at given arc lengths (arrays of the shape of ``s``).

    Attributes
    ----------
    s
        Arc length along the centreline, m.
    kappa
        Curvature of the centreline, 1/m, positive for a left curve.
    dkappa_ds
        Its derivative, 1/m^2 (constant on each transition, zero elsewhere; the value
        right of a section boundary at the boundary).
    phi
        Cant angle, rad: roll of the track plane about the forward axis, positive when the
        left rail is higher (the roll convention of :mod:`railwear.geometry`), so negative
        on a left curve. ``RAIL_SPACING * sin(|phi|)`` is the superelevation.
    dphi_ds
        Its derivative, rad/m.
    psi
        Heading, rad, the integral of ``kappa`` from ``s = 0`` (positive turning left).
    superelevation
        Height of the outer rail above the inner, m (``>= 0``).

    """

    s: FloatArray
    kappa: FloatArray
    dkappa_ds: FloatArray
    phi: FloatArray
    dphi_ds: FloatArray
    psi: FloatArray
    superelevation: FloatArray


@dataclass(frozen=True)
class TrackCase:
    """A track case: tangent, transition, circular curve (and optionally exit sections).

    Curvature and cant both ramp linearly over a transition (a clothoid with a linear cant
    ramp in the cant angle; the rail height difference ``1.5 sin(phi)`` then departs from
    a straight ramp by less than 0.2 % at 150 mm). Before ``s = 0`` the track keeps the
    curvature and cant it has at ``s = 0`` (straight, for a lead-in tangent), beyond the
    end those it has at the end (the circular curve when there is no exit transition).

    Attributes
    ----------
    name
        Label, e.g. ``"R7000"``.
    radius
        Radius of the circular curve, m, ``math.inf`` for a tangent case.
    superelevation
        Superelevation (cant) of the circular curve, m, over :data:`RAIL_SPACING`.
    transition_length
        Length of the entry transition, m.
    curve_length
        Length of the circular curve, m.
    tangent_length
        Length of the lead-in tangent, m.
    exit_transition_length, exit_tangent_length
        Lengths of the optional exit transition and tangent, m (0 for none).
    direction
        +1 for a left curve, -1 for a right curve.
    share
        Share of the line of curves of this radius, fraction (paper Table 1; 0 where not
        applicable): the weight of the case's transition and curve in the line's wear
        rate (the cycle's ``_line_rate``).

    """

    name: str
    radius: float
    superelevation: float
    transition_length: float
    curve_length: float
    tangent_length: float = 0.0
    exit_transition_length: float = 0.0
    exit_tangent_length: float = 0.0
    direction: int = 1
    share: float = 0.0

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(
            self, "radius", number("radius", self.radius, minimum=0.0, strict=True, allow_inf=True)
        )
        set_(self, "superelevation", number("superelevation", self.superelevation, minimum=0.0))
        if self.superelevation >= RAIL_SPACING:
            raise InvalidArgumentError(
                f"`superelevation` = {self.superelevation} m must be below the rail spacing "
                f"{RAIL_SPACING} m",
                argument="superelevation",
                value=self.superelevation,
            )
        for name in (
            "transition_length",
            "curve_length",
            "tangent_length",
            "exit_transition_length",
            "exit_tangent_length",
        ):
            set_(self, name, number(name, getattr(self, name), minimum=0.0))
        if self.length <= 0.0:
            raise InvalidArgumentError(
                "a track case needs a positive total length (all of `tangent_length`, "
                "`transition_length`, `curve_length`, ... are zero)",
                argument="curve_length",
            )
        d = self.direction
        if isinstance(d, bool) or d not in (1, -1):
            raise InvalidArgumentError(
                f"`direction` must be +1 (left curve) or -1 (right curve), not {d!r}",
                argument="direction",
            )
        set_(self, "direction", int(d))
        set_(self, "share", number("share", self.share, minimum=0.0, maximum=1.0))

    # -- constructors -----------------------------------------------------------------

    @classmethod
    def tangent(cls, length: float, *, name: str = "tangent") -> TrackCase:
        """Return a straight track case of ``length`` m.

        Parameters
        ----------
        length
            Length, m.
        name
            Label.

        Returns
        -------
        TrackCase

        """
        length = number("length", length, minimum=0.0, strict=True)
        return cls(name, math.inf, 0.0, 0.0, 0.0, tangent_length=length)

    def mirrored(self) -> TrackCase:
        """Return the same case curving the other way (``direction`` negated).

        Returns
        -------
        TrackCase

        """
        return replace(self, direction=-self.direction)

    def shortened(self, length: float) -> TrackCase:
        """Return a shorter copy of this case for quick runs.

        The transitions keep their lengths (so curvature and cant gradients, which drive
        the transient curving, are unchanged); the remaining ``length - transitions`` is
        shared among the lead-in tangent, the circular curve and the exit tangent in
        proportion to their present lengths. Radius, cant, direction and share are kept
        (the share is of the line the case stands for, not of the run).

        Parameters
        ----------
        length
            Total length of the shortened case, m: at least the transitions' length and
            at most the present length.

        Returns
        -------
        TrackCase

        """
        length = number("length", length, minimum=0.0, strict=True)
        fixed = self.transition_length + self.exit_transition_length
        free = self.tangent_length + self.curve_length + self.exit_tangent_length
        if length > self.length * (1.0 + 1e-12):
            raise InvalidArgumentError(
                f"`length` = {length} m exceeds the case's length {self.length} m",
                argument="length",
                value=length,
            )
        if length < fixed or (free == 0.0 and length > fixed):
            raise InvalidArgumentError(
                f"`length` = {length} m cannot hold the transitions ({fixed} m)",
                argument="length",
                value=length,
            )
        f = (length - fixed) / free if free > 0.0 else 0.0
        return replace(
            self,
            name=f"{self.name} ({length:g} m)",
            tangent_length=self.tangent_length * f,
            curve_length=self.curve_length * f,
            exit_tangent_length=self.exit_tangent_length * f,
        )

    # -- geometry ---------------------------------------------------------------------

    @property
    def length(self) -> float:
        """Total length of the case, m."""
        return (
            self.tangent_length
            + self.transition_length
            + self.curve_length
            + self.exit_transition_length
            + self.exit_tangent_length
        )

    @property
    def curvature(self) -> float:
        """Signed curvature of the circular curve, 1/m (``direction / radius``)."""
        return self.direction / self.radius

    @property
    def cant_angle(self) -> float:
        """Signed cant angle on the circular curve, rad (negative for a left curve).

        ``-direction * asin(superelevation / RAIL_SPACING)``: positive when the left rail
        is higher, as in :class:`TrackSample`.
        """
        return -self.direction * math.asin(self.superelevation / RAIL_SPACING)

    def sections(self) -> tuple[Section, ...]:
        """Return the sections of non-zero length in order along the track.

        Returns
        -------
        tuple of Section

        """
        out = []
        start = 0.0
        for kind, ell in (
            ("tangent", self.tangent_length),
            ("transition", self.transition_length),
            ("curve", self.curve_length),
            ("exit transition", self.exit_transition_length),
            ("exit tangent", self.exit_tangent_length),
        ):
            if ell > 0.0:
                out.append(Section(kind, start, start + ell))
                start += ell
        return tuple(out)

    @cached_property
    def _segments(self) -> tuple[FloatArray, ...]:
        """Per section: start, length, kappa and phi at both ends, heading at the start."""
        k, p = self.curvature, self.cant_angle
        ends = {
            "tangent": (0.0, 0.0, 0.0, 0.0),
            "transition": (0.0, k, 0.0, p),
            "curve": (k, k, p, p),
            "exit transition": (k, 0.0, p, 0.0),
            "exit tangent": (0.0, 0.0, 0.0, 0.0),
        }
        secs = self.sections()
        start = np.array([sec.start for sec in secs])
        ell = np.array([sec.end - sec.start for sec in secs])
        k0, k1, p0, p1 = (np.array(v) for v in zip(*(ends[sec.kind] for sec in secs), strict=True))
        # Exact heading at each section start: trapezoid of a linear kappa.
        psi0 = np.concatenate(([0.0], np.cumsum(0.5 * (k0 + k1) * ell)[:-1]))
        return start, ell, k0, k1, p0, p1, psi0

    def sample(self, s: npt.ArrayLike) -> TrackSample:
        """Return the design geometry at arc lengths ``s`` (exact, vectorised).

        On each section kappa and phi are linear in ``s`` and the heading is their exact
        integral ``psi0 + k0 t + (k1 - k0) t^2 / (2 L)``.

        Parameters
        ----------
        s
            Arc lengths, m, any shape; values outside ``[0, length]`` continue the end
            sections (see the class notes).

        Returns
        -------
        TrackSample

        """
        sq = finite_array("s", s)
        start, ell, k0, k1, p0, p1, psi0 = self._segments
        sc = np.clip(sq, 0.0, self.length)
        i = np.clip(np.searchsorted(start, sc, side="right") - 1, 0, start.size - 1)
        t = sc - start[i]
        dk = (k1[i] - k0[i]) / ell[i]
        dp = (p1[i] - p0[i]) / ell[i]
        return linear_sample(sq, sc, t, k0[i], dk, p0[i], dp, psi0[i])


def linear_sample(
    s: FloatArray,
    s_clipped: FloatArray,
    t: FloatArray,
    kappa0: FloatArray,
    dkappa: FloatArray,
    phi0: FloatArray,
    dphi: FloatArray,
    psi0: FloatArray,
) -> TrackSample:
    """Return the sample of a track whose curvature and cant are linear on each piece.

    Per point: ``t`` from the start of its piece (of the clipped arc length), the
    curvature, cant angle and heading at that start and the slopes of the piece; beyond
    the track's ends (``s != s_clipped``) curvature and cant hold, the heading goes on at
    that curvature and the slopes are zero. For :class:`TrackCase` and measured cases
    (:class:`railwear.measured.MeasuredCase`).

    Parameters
    ----------
    s, s_clipped
        Arc length of each point, m, and the same clipped to the track's ends.
    t
        Distance of each point from the start of its piece, m (of ``s_clipped``).
    kappa0, dkappa
        Curvature at the start of the piece, 1/m, and its slope, 1/m^2.
    phi0, dphi
        Cant angle at the start of the piece, rad, and its slope, rad/m.
    psi0
        Heading at the start of the piece, rad.

    Returns
    -------
    TrackSample

    """
    kappa = kappa0 + dkappa * t
    phi = phi0 + dphi * t
    psi = psi0 + kappa0 * t + 0.5 * dkappa * t * t
    outside = s != s_clipped
    psi = psi + kappa * (s - s_clipped)  # constant curvature beyond the ends
    dk = np.where(outside, 0.0, dkappa)
    dp = np.where(outside, 0.0, dphi)
    sup = RAIL_SPACING * np.sin(np.abs(phi))

    def c(a: FloatArray) -> FloatArray:
        return np.ascontiguousarray(a, dtype=np.float64)

    return TrackSample(c(s), c(kappa), c(dk), c(phi), c(dp), c(psi), c(sup))


def paper_cases(unit_length: float = PAPER_UNIT_LENGTH) -> tuple[TrackCase, ...]:
    """Return the six track cases of the paper's Table 1, sized to one ``unit_length``.

    The paper sizes its six cases (each tangent + transition + curve of one radius) by the
    Table 1 shares of a 5 km unit. Reading (assumption, the only one that fits a 5 km
    unit): the radius shares are the shares of the **circular curves**, and the 71.9 %
    tangent share holds everything else, i.e. the pure tangent **and the transitions**
    (were transitions counted in the curve shares, R = 3000 m's 2.0 % of 5 km would be
    100 m, shorter than its 380 m transition). So, with ``U = unit_length``:

    - circular curve of case i: ``share_i * U`` (R 3000: 100 m, ..., R 9000: 375 m);
    - transition: Table 1's length;
    - lead-in tangent: the tangent share less all six transitions, **split equally**
      (assumption; it gives every case the same run-in before its transition):
      ``(0.719 U - sum of transitions) / 6``, 147.5 m for U = 5 km;
    - no exit sections. The six cases together are exactly ``U`` long.

    ``share`` is Table 1's radius share.
    Directions alternate, left (+1) first: three left and three right curves, so the two
    hands come equally often when the cases are visited in turn (for an equal share of
    the *line* per hand, run each case's :meth:`TrackCase.mirrored` on alternate visits).

    Parameters
    ----------
    unit_length
        Length of the unit, m (paper: 5000 m). Must leave a non-negative tangent:
        ``0.719 unit_length >= 2710 m``.

    Returns
    -------
    tuple of TrackCase
        R 3000, 7000, 8000, 9000, 10000, 12000 m, in Table 1's order.

    """
    u = number("unit_length", unit_length, minimum=0.0, strict=True)
    transitions = sum(row[3] for row in PAPER_TABLE_1)
    tangent_total = PAPER_TANGENT_SHARE * u - transitions
    if tangent_total < 0.0:
        need = transitions / PAPER_TANGENT_SHARE
        raise InvalidArgumentError(
            f"`unit_length` = {u} m is too short for Table 1's transitions (needs >= {need:.1f} m)",
            argument="unit_length",
            value=u,
        )
    tangent = tangent_total / len(PAPER_TABLE_1)
    cases = []
    for i, (radius, share, cant, transition) in enumerate(PAPER_TABLE_1):
        curve = share * u
        cases.append(
            TrackCase(
                name=f"R{radius:.0f}",
                radius=radius,
                superelevation=cant,
                transition_length=transition,
                curve_length=curve,
                tangent_length=tangent,
                direction=1 if i % 2 == 0 else -1,
                share=share,
            )
        )
    return tuple(cases)


def balance_speed(radius: npt.ArrayLike, cant: npt.ArrayLike) -> FloatArray | float:
    """Speed at which cant balances the centripetal acceleration, m/s.

    From the design relation ``v^2 / (R g) = h / s`` (small-angle form,
    ``s = RAIL_SPACING`` = 1.5 m, ``g = GRAVITY``): ``v = sqrt(g R h / s)``.

    Parameters
    ----------
    radius
        Curve radius, m, finite and positive.
    cant
        Superelevation h, m, in ``[0, 1.5)``.

    Returns
    -------
    float or ndarray
        Broadcast shape of the inputs (a float for scalars).

    """
    shape, (r, h) = arrays(radius=radius, cant=cant)
    check_entries("radius", r, np.isfinite(r) & (r > 0.0), "finite and > 0")
    check_entries(
        "cant", h, np.isfinite(h) & (h >= 0.0) & (h < RAIL_SPACING), f"in [0, {RAIL_SPACING})"
    )
    return shaped(shape, np.sqrt(GRAVITY * r * h / RAIL_SPACING))


def unbalanced_lateral_acceleration(
    v: npt.ArrayLike, radius: npt.ArrayLike, cant: npt.ArrayLike
) -> FloatArray | float:
    """Unbalanced (cant-deficiency) lateral acceleration ``v^2 / R - g h / s``, m/s^2.

    Positive towards the outside of the curve (cant deficiency), negative for cant excess;
    same small-angle design form and constants as :func:`balance_speed`.

    Parameters
    ----------
    v
        Speed, m/s.
    radius
        Curve radius, m, positive (``math.inf`` for tangent track).
    cant
        Superelevation h, m, in ``[0, 1.5)``.

    Returns
    -------
    float or ndarray
        Broadcast shape of the inputs (a float for scalars).

    """
    shape, (vv, r, h) = arrays(v=v, radius=radius, cant=cant)
    check_entries("v", vv, np.isfinite(vv), "finite")
    check_entries("radius", r, ~np.isnan(r) & (r > 0.0), "> 0 (inf for tangent)")
    check_entries(
        "cant", h, np.isfinite(h) & (h >= 0.0) & (h < RAIL_SPACING), f"in [0, {RAIL_SPACING})"
    )
    return shaped(shape, vv * vv / r - GRAVITY * h / RAIL_SPACING)
