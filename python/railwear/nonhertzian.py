"""Non-Hertzian wheel-rail contact: patches of any shape from the profiles' overlap.

For worn, conformal profiles the relative curvatures change across a patch and a Hertz
ellipse misplaces the pressure and the slip. This module solves the normal problem of
each contact region from the profiles' overlap after Kik and Piotrowski, with the
virtual-penetration share varying across the patch so that a Hertzian gap gives Hertz
exactly, and the tangential problem by FASTSIM strip by strip (the Rust crate
``railwear-contact``, module ``nonhertz``, states the method in full).

Frames: as :mod:`railwear.geometry` (track Y positive to the left, Z up; wheel and rail
profile coordinates positive to the field side). Each patch lies in the tangent plane of
its region (at the region's deepest point): ``s`` runs along it from that plane's
origin, positive to the field
side; ``x`` is the rolling direction; the contact angle is positive towards the flange.
Creep forces follow :mod:`railwear.contact` (Kalker's frame, forces on the wheel).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import numpy.typing as npt

from railwear import _core
from railwear._args import scalar
from railwear.contact import CreepForces
from railwear.errors import InvalidArgumentError
from railwear.geometry import (
    FLANGE_BACK_CRH380A,
    GAUGE,
    GAUGE_DEPTH,
    INCLINATION_1_40,
    NOMINAL_RADIUS,
    TAPING_LINE_OFFSET,
    profile_pair,
)
from railwear.materials import DRY_FRICTION, STEEL_POISSON, STEEL_SHEAR_MODULUS, STEEL_YOUNG

if TYPE_CHECKING:
    from railwear.profiles import Profile

__all__ = [
    "DEFAULT_CELLS",
    "DEFAULT_SAMPLES",
    "NonHertzianContact",
    "NormalPatch",
    "Patch",
    "normal_patch",
    "patches",
]

FloatArray = npt.NDArray[np.float64]

#: Samples across each overlap region. At 400 the Hertz limit is within 0.5 % in force and
#: pressure maximum (tests/test_nonhertzian.py; measured 0.005 %, VALIDATION.md).
DEFAULT_SAMPLES = 400
#: FASTSIM cells per strip of a non-Hertzian patch.
DEFAULT_CELLS = 40

_TOTALS = ("normal_force", "max_pressure", "area", "approach", "centre", "width")


@dataclass(frozen=True)
class NormalPatch:
    """The normal solution of one non-Hertzian region, strip by strip.

    Attributes
    ----------
    s, ds
        Strip centres along the region's tangent plane (m) and their width.
    half_length, peak_pressure
        Each strip's half-length along the rolling direction (m) and its pressure at
        x = 0 (Pa); the pressure is semi-elliptic along the strip.
    normal_force, max_pressure, area, approach
        N, Pa, m², and the region's largest rigid overlap (m).
    centre, width
        Pressure-weighted strip position (the patch's reference point) and lateral
        extent, m.

    """

    s: FloatArray
    ds: float
    half_length: FloatArray
    peak_pressure: FloatArray
    normal_force: float
    max_pressure: float
    area: float
    approach: float
    centre: float
    width: float

    @classmethod
    def _from_core(cls, q: dict[str, Any]) -> dict[str, Any]:
        return {
            "s": q["s"],
            "ds": float(q["ds"]),
            "half_length": q["half_length"],
            "peak_pressure": q["peak_pressure"],
            **{k: float(q[k]) for k in _TOTALS},
        }

    def creep_forces(
        self,
        xi: float,
        eta: float,
        phi: float,
        *,
        friction: float = DRY_FRICTION,
        shear_modulus: float = STEEL_SHEAR_MODULUS,
        poisson: float = STEEL_POISSON,
        cells: int = DEFAULT_CELLS,
    ) -> CreepForces:
        """Return the creep forces on the wheel by FASTSIM strip by strip.

        ``xi``, ``eta`` and ``phi`` (rad/m) are the creepages at the patch's reference
        point, in its frame. The flexibilities are those of the ellipse of the patch's
        area and lateral extent; the traction bound is ``friction`` times its pressure.

        Raises
        ------
        InvalidArgumentError
            A creepage that is not finite, a non-positive friction or modulus, or fewer
            than 2 cells.

        """
        if isinstance(cells, bool) or not isinstance(cells, int | np.integer) or cells < 2:
            raise InvalidArgumentError(
                f"`cells` must be an integer >= 2, got {cells!r}", argument="cells"
            )
        fx, fy, mz = _core.nonhertz_creep(
            self.s,
            self.ds,
            self.half_length,
            self.peak_pressure,
            self.normal_force,
            self.area,
            self.width,
            self.centre,
            scalar("xi", xi),
            scalar("eta", eta),
            scalar("phi", phi),
            scalar("friction", friction),
            scalar("shear_modulus", shear_modulus),
            scalar("poisson", poisson),
            int(cells),
        )
        return CreepForces(np.float64(fx), np.float64(fy), np.float64(mz))


@dataclass(frozen=True)
class Patch(NormalPatch):
    """One non-Hertzian contact patch of a wheel: its normal solution and where it lies.

    Attributes
    ----------
    side
        0 for the left wheel, 1 for the right.
    wheel_y, rail_y, rolling_radius
        Wheel- and rail-profile positions (m, their own coordinates) and the rolling
        radius (m) under each strip.
    contact_angle
        Angle of the patch's tangent plane, rad, positive towards the flange.
    origin
        The tangent plane's origin in the track frame (Y, Z), m, midway between wheel and
        rail at the region's deepest point; ``s`` runs from it.

    """

    side: int = 0
    wheel_y: FloatArray = field(default_factory=lambda: np.zeros(0))
    rail_y: FloatArray = field(default_factory=lambda: np.zeros(0))
    rolling_radius: FloatArray = field(default_factory=lambda: np.zeros(0))
    contact_angle: float = 0.0
    origin: tuple[float, float] = (0.0, 0.0)

    @property
    def wheel_position(self) -> float:
        """Wheel-profile position of the patch's reference point, m."""
        return float(np.interp(self.centre, self.s, self.wheel_y))


@dataclass(frozen=True)
class NonHertzianContact:
    """The non-Hertzian patches of a wheelset at one lateral displacement.

    Attributes
    ----------
    y
        Lateral displacement of the wheelset, m (positive to the left).
    roll, z
        The rigid pose that puts both wheels on their rails (rad, m).
    vertical_approach
        How far each wheel (left, right) is pressed into its rail below that pose, m.
    patches
        All patches, left wheel first, each wheel's in order of the wheel profile.

    """

    y: float
    roll: float
    z: float
    vertical_approach: tuple[float, float]
    patches: tuple[Patch, ...]

    def of_side(self, side: int) -> tuple[Patch, ...]:
        """Return the patches of wheel ``side`` (0 left, 1 right)."""
        return tuple(p for p in self.patches if p.side == side)


def patches(
    wheel: Profile,
    rail: Profile,
    y: float,
    *,
    vertical_force: tuple[float, float] | float | None = None,
    vertical_approach: tuple[float, float] | float | None = None,
    nominal_radius: float = NOMINAL_RADIUS,
    flange_back: float = FLANGE_BACK_CRH380A,
    gauge: float = GAUGE,
    rail_inclination: float = INCLINATION_1_40,
    gauge_depth: float = GAUGE_DEPTH,
    taping_line_offset: float = TAPING_LINE_OFFSET,
    samples: int = DEFAULT_SAMPLES,
    young: float = STEEL_YOUNG,
    poisson: float = STEEL_POISSON,
) -> NonHertzianContact:
    """Solve the non-Hertzian normal contact of a wheelset at lateral displacement ``y``.

    The rigid pose is that of :func:`railwear.geometry.contact_table` (zero yaw); each
    wheel is then pressed into its rail, either until its patches carry
    ``vertical_force`` (N, the vertical components of their normal forces) or by
    ``vertical_approach`` (m). Give exactly one; a single number applies to both wheels.

    Parameters
    ----------
    wheel, rail
        Profiles of kind ``"wheel"`` and ``"rail"``.
    y
        Lateral displacement, m.
    vertical_force, vertical_approach
        Load per wheel (N), or approach per wheel (m); left then right.
    samples
        Samples across each overlap region.
    nominal_radius, flange_back, gauge, rail_inclination, gauge_depth, taping_line_offset
        The mounting, as :func:`railwear.geometry.contact_table`.
    young, poisson
        Elastic constants of both bodies.

    Returns
    -------
    NonHertzianContact

    Raises
    ------
    InvalidArgumentError
        Bad profiles or mounting, both or neither of the load and the approach, negative
        loads, no contact at ``y``.

    """
    wheel, rail = profile_pair(wheel, rail)
    if (vertical_force is None) == (vertical_approach is None):
        raise InvalidArgumentError(
            "give exactly one of `vertical_force` and `vertical_approach`",
            argument="vertical_force",
        )
    force = _pair("vertical_force", vertical_force, positive=True)
    approach = _pair("vertical_approach", vertical_approach, positive=False)
    if isinstance(samples, bool) or not isinstance(samples, int | np.integer):
        raise InvalidArgumentError(
            f"`samples` must be an integer, got {samples!r}", argument="samples"
        )
    d = _core.nonhertz_patches(
        np.ascontiguousarray(wheel.y, dtype=np.float64),
        np.ascontiguousarray(wheel.z, dtype=np.float64),
        np.ascontiguousarray(rail.y, dtype=np.float64),
        np.ascontiguousarray(rail.z, dtype=np.float64),
        scalar("y", y),
        scalar("nominal_radius", nominal_radius),
        scalar("flange_back", flange_back),
        scalar("taping_line_offset", taping_line_offset),
        scalar("gauge", gauge),
        scalar("gauge_depth", gauge_depth),
        scalar("rail_inclination", rail_inclination),
        force,
        approach,
        int(samples),
        scalar("young", young),
        scalar("poisson", poisson),
    )
    out = tuple(
        Patch(
            **NormalPatch._from_core(q),
            side=int(q["side"]),
            wheel_y=q["wheel_y"],
            rail_y=q["rail_y"],
            rolling_radius=q["rolling_radius"],
            contact_angle=float(q["contact_angle"]),
            origin=cast(tuple[float, float], tuple(q["origin"])),
        )
        for q in d["patches"]
    )
    va = d["vertical_approach"]
    return NonHertzianContact(
        y=float(y),
        roll=float(d["roll"]),
        z=float(d["z"]),
        vertical_approach=(float(va[0]), float(va[1])),
        patches=out,
    )


def _pair(
    name: str, value: tuple[float, float] | float | None, *, positive: bool
) -> tuple[float, float] | None:
    if value is None:
        return None
    pair = (value, value) if np.ndim(value) == 0 else tuple(np.asarray(value).ravel())
    if len(pair) != 2:
        raise InvalidArgumentError(f"`{name}` must be one number or (left, right)", argument=name)
    out = (scalar(name, pair[0]), scalar(name, pair[1]))
    if positive and min(out) <= 0:
        raise InvalidArgumentError(f"`{name}` must be > 0 N, got {out}", argument=name)
    return out


def normal_patch(
    s: npt.ArrayLike,
    depth: npt.ArrayLike,
    curvature: npt.ArrayLike | float,
    *,
    young: float = STEEL_YOUNG,
    poisson: float = STEEL_POISSON,
) -> tuple[NormalPatch, ...]:
    """Solve the normal problem of one region from its sampled overlap.

    Parameters
    ----------
    s
        Lateral positions across the region's tangent plane, m, equally spaced.
    depth
        Overlap of the undeformed surfaces along the normal at ``s``, m (positive inside;
        both ends outside the region).
    curvature
        Longitudinal relative curvature A at ``s`` (the gap grows as A x²), 1/m.
    young, poisson
        Elastic constants of both bodies.

    Returns
    -------
    tuple of NormalPatch
        One patch per hump of the overlap around its deepest point (a valley deeper than
        half the lower hump's depth separates two), none where nothing overlaps.

    Raises
    ------
    InvalidArgumentError
        Unequal lengths, unevenly spaced ``s``, non-finite depths, non-positive
        curvatures, a region open at an end of the samples.

    """
    sv = np.ascontiguousarray(s, dtype=np.float64)
    h = np.ascontiguousarray(depth, dtype=np.float64)
    a = np.ascontiguousarray(np.broadcast_to(curvature, h.shape), dtype=np.float64)
    if sv.ndim != 1 or sv.shape != h.shape or sv.size < 3:
        raise InvalidArgumentError(
            "`s` and `depth` must be 1-D arrays of the same length (3 or more)", argument="s"
        )
    step = np.diff(sv)
    if not (np.all(np.isfinite(sv)) and np.all(step > 0)) or np.ptp(step) > 1e-9 * step.mean():
        raise InvalidArgumentError("`s` must increase in equal steps", argument="s")
    q = _core.nonhertz_normal(
        float(sv[0]),
        float(step.mean()),
        h,
        a,
        scalar("young", young),
        scalar("poisson", poisson),
    )
    return tuple(NormalPatch(**NormalPatch._from_core(d)) for d in q)
