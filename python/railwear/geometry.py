"""Wheelset-track contact geometry and equivalent conicity.

Frames (see the Rust crate ``railwear-contact``, module ``geometry``, for the full
statement): the track frame has Y lateral **positive to the left** and Z up, the rail
tops at Z = 0; the wheelset's lateral displacement ``y`` is positive to the left and its
roll positive when the left wheel rises. Per-side arrays have shape ``(n, 2)``: column 0
is the left wheel and rail, column 1 the right. Contact angles are positive towards the
flange on both sides. Wheel and rail profiles follow :mod:`railwear.profiles`' conventions
(lateral coordinate positive to the field side; wheel height radial, rail height up, the
rail not inclined); the same profiles serve both sides, the right side mirrored.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import numpy.typing as npt
from scipy.integrate import solve_ivp

from railwear import _core
from railwear._args import finite_array, scalar
from railwear.contact import HertzShape, hertz_shape
from railwear.errors import InvalidArgumentError
from railwear.materials import STEEL_POISSON, STEEL_YOUNG

if TYPE_CHECKING:
    from railwear.profiles import Profile

__all__ = [
    "CONTACT_HALF_DISTANCE",
    "FLANGE_BACK_CRH380A",
    "FLANGE_BACK_S1002",
    "GAUGE",
    "GAUGE_DEPTH",
    "INCLINATION_1_40",
    "NOMINAL_RADIUS",
    "TAPING_LINE_OFFSET",
    "ContactTable",
    "contact_table",
    "equivalent_conicity",
    "profile_pair",
]

FloatArray = npt.NDArray[np.float64]

#: Nominal rolling radius, m: the 860 mm wheel of a CRH380A-type car
#: (a public CRH2A/CRH380A parameter file said to come from a SIMPACK model; grade C, no
#: primary paper cited).
NOMINAL_RADIUS = 0.43
#: Flange-back spacing of the CRH380A-type car, m (the same parameter file, grade C; Chinese
#: wheelsets are mounted at 1353 +- 1 mm):
#: 1353 mm, for its LMA wheels; the default mounting. With S1002 wheels (the substitute
#: for LMA) the centred contact lies 11 mm field-side of the taping line and the
#: equivalent conicity at 3 mm is 0.018 (VALIDATION.md).
FLANGE_BACK_CRH380A = 1.353
#: Flange-back spacing S1002 is designed for, m: 1360 mm, the nominal of EN 13260 for
#: standard gauge, with S1002's taping line 70 mm from the flange back (EN 13715); the
#: centred contact on 60E1 at 1:40 is then 3 mm from the taping line and the conicity at
#: 3 mm 0.177. Not the default: the CRH380A-type suspension, matched to low-conicity
#: wheels, hunts with it from below 250 km/h (VALIDATION.md).
FLANGE_BACK_S1002 = 1.360
#: Standard track gauge, m (EN 13848-1).
GAUGE = 1.435
#: Depth below the rail top at which the gauge is measured, m (EN 13848-1: 14 mm).
GAUGE_DEPTH = 0.014
#: Rail inclination 1:40, rad: the usual Chinese and European main-line cant.
INCLINATION_1_40 = math.atan(1.0 / 40.0)
#: Lateral distance from the flange back to the taping line, m (EN 13715: 70 mm).
TAPING_LINE_OFFSET = 0.070
#: Half the lateral distance between the contact points of a centred wheelset, m, for
#: conicity from a bare delta_r function. Assumption: 0.75 m, half the nominal 1500 mm
#: between the taping lines on standard gauge (a table gives its own value).
CONTACT_HALF_DISTANCE = 0.75

_FIELDS = (
    "wheel_y",
    "rail_y",
    "track_x",
    "track_y",
    "track_z",
    "rolling_radius",
    "contact_angle",
    "curvature_a",
    "curvature_b",
)


@dataclass(frozen=True)
class ContactPoints:
    """Contact quantities per lateral displacement and side, arrays of shape ``(n, 2)``.

    Attributes
    ----------
    wheel_y, rail_y
        Contact position on the wheel and on the rail profile (their own lateral
        coordinates), m.
    track_x
        Longitudinal position of the contact relative to the wheelset centre, m (zero
        without yaw; with yaw the wheel's centre moves to ``-+(lateral distance) sin(yaw)``
        and the contact leads or lags it, most in flange contact).
    track_y, track_z
        Contact point in the track frame, m.
    rolling_radius
        Rolling radius, m.
    contact_angle
        Contact angle, rad, positive towards the flange.
    curvature_a, curvature_b
        Relative curvatures along the rolling direction and across the profiles, 1/m: the
        ``A`` and ``B`` of :func:`railwear.contact.hertz`.
    gap
        Vertical clearance at the solved pose, m: zero for the primary contacts; for second
        contacts the distance still to close (NaN where a wheel has no second contact).

    """

    wheel_y: FloatArray
    rail_y: FloatArray
    track_x: FloatArray
    track_y: FloatArray
    track_z: FloatArray
    rolling_radius: FloatArray
    contact_angle: FloatArray
    curvature_a: FloatArray
    curvature_b: FloatArray
    gap: FloatArray


@dataclass(frozen=True)
class ContactTable:
    """Rigid contact geometry of a wheelset over a range of lateral displacements.

    Attributes
    ----------
    y
        Lateral displacements of the wheelset, m, shape ``(n,)``.
    yaw
        Yaw angle of the wheelset, rad (one per table).
    roll
        Wheelset roll angle, rad.
    z
        Vertical displacement of the axle from its nominal height r0, m.
    primary
        The contact of each wheel.
    second
        A second contact of each wheel (the flange while the tread is in contact, or the
        reverse) where the gap has a second local minimum; NaN where there is none.
    nominal_radius
        r0 of the table, m.

    """

    y: FloatArray
    yaw: float
    roll: FloatArray
    z: FloatArray
    primary: ContactPoints
    second: ContactPoints
    nominal_radius: float

    @property
    def rolling_radius_difference(self) -> FloatArray:
        """Left minus right rolling radius, m (positive for a wheelset moved left)."""
        r = self.primary.rolling_radius
        return r[:, 0] - r[:, 1]

    @property
    def has_second(self) -> npt.NDArray[np.bool_]:
        """Where a second contact exists, shape ``(n, 2)``."""
        return np.isfinite(self.second.gap)

    def hertz_shape(
        self, *, young: float = STEEL_YOUNG, poisson: float = STEEL_POISSON
    ) -> HertzShape:
        """Load-independent Hertz shape of every primary contact, arrays of shape ``(n, 2)``.

        ``a = a_coef N**(1/3)``, ``b = b_coef N**(1/3)``, ``N = force_coef approach**1.5``:
        the dynamics evaluates Hertz from these without elliptic integrals in its time loop.
        """
        return hertz_shape(
            self.primary.curvature_a, self.primary.curvature_b, young=young, poisson=poisson
        )

    @property
    def contact_half_distance(self) -> float:
        """Half the lateral distance between the two contact points at y = 0, m."""
        if not self.y[0] <= 0.0 <= self.y[-1]:
            raise InvalidArgumentError(
                "the table does not span y = 0: give contact_half_distance", argument="table"
            )
        ty = self.primary.track_y
        half = 0.5 * (ty[:, 0] - ty[:, 1])
        return float(np.interp(0.0, self.y, half))


def profile_pair(wheel: Profile, rail: Profile) -> tuple[Profile, Profile]:
    """Return ``wheel`` and ``rail`` checked for their kinds, both oriented to the field side.

    The contact geometry works in the field-positive orientation of the profile
    conventions; a profile given towards the gauge side is mirrored.

    Raises
    ------
    InvalidArgumentError
        A profile of the wrong kind (or not a profile).

    """
    for p, kind in ((wheel, "wheel"), (rail, "rail")):
        if getattr(p, "kind", None) != kind:
            raise InvalidArgumentError(
                f"`{kind}` must be a {kind} profile, got {getattr(p, 'kind', type(p))!r}",
                argument=kind,
            )
    w, r = (p.mirrored() if p.y_towards == "gauge" else p for p in (wheel, rail))
    return w, r


def contact_table(
    wheel: Profile,
    rail: Profile,
    *,
    nominal_radius: float = NOMINAL_RADIUS,
    flange_back: float = FLANGE_BACK_CRH380A,
    gauge: float = GAUGE,
    rail_inclination: float = INCLINATION_1_40,
    gauge_depth: float = GAUGE_DEPTH,
    taping_line_offset: float = TAPING_LINE_OFFSET,
    y: npt.ArrayLike | None = None,
    yaw: float = 0.0,
) -> ContactTable:
    """Contact geometry of a wheelset with ``wheel`` profiles on ``rail`` profiles.

    For each lateral displacement the roll and height that put both wheels on both rails,
    the contact points (parallel surface normals, zero gap), rolling radii, contact angles,
    the Hertz curvatures and any second contact. Computed in Rust, in parallel.

    Parameters
    ----------
    wheel, rail
        Profiles (:class:`railwear.profiles.Profile`) of kind ``"wheel"`` and ``"rail"``.
    nominal_radius
        Rolling radius at the taping line, m.
    flange_back
        Flange-back spacing, m.
    gauge
        Track gauge, m, measured ``gauge_depth`` below the rail top.
    rail_inclination
        Rail inclination, rad (``math.atan(1/40)`` for 1:40).
    gauge_depth
        Depth of the gauge measuring point below the rail top, m.
    taping_line_offset
        Lateral distance from the flange back to the taping line, m.
    y
        Lateral displacements, m (default 301 positions over +-12 mm).
    yaw
        Yaw angle, rad (right-handed about the vertical: positive turns the left wheel
        backwards). Yaw moves the contacts off the axle plane (``track_x``), most in flange
        contact; tables over yaw are a set of calls.

    Returns
    -------
    ContactTable

    """
    wheel, rail = profile_pair(wheel, rail)
    ys = np.linspace(-0.012, 0.012, 301) if y is None else finite_array("y", y)
    if ys.ndim != 1 or ys.size == 0:
        raise InvalidArgumentError("`y` must be a non-empty 1-D array", argument="y")
    d = _core.contact_table(
        np.ascontiguousarray(wheel.y, dtype=np.float64),
        np.ascontiguousarray(wheel.z, dtype=np.float64),
        np.ascontiguousarray(rail.y, dtype=np.float64),
        np.ascontiguousarray(rail.z, dtype=np.float64),
        np.ascontiguousarray(ys),
        scalar("yaw", yaw),
        scalar("nominal_radius", nominal_radius),
        scalar("flange_back", flange_back),
        scalar("taping_line_offset", taping_line_offset),
        scalar("gauge", gauge),
        scalar("gauge_depth", gauge_depth),
        scalar("rail_inclination", rail_inclination),
    )
    primary = ContactPoints(**{f: d[f] for f in (*_FIELDS, "gap")})
    second = ContactPoints(**{f: d[f"second_{f}"] for f in (*_FIELDS, "gap")})
    return ContactTable(
        y=d["y"],
        yaw=float(yaw),
        roll=d["roll"],
        z=d["z"],
        primary=primary,
        second=second,
        nominal_radius=float(nominal_radius),
    )


ConicityMethod = Literal["klingel", "harmonic", "regression"]


def equivalent_conicity(
    table: ContactTable | None = None,
    amplitudes: npt.ArrayLike = (0.003,),
    *,
    y: npt.ArrayLike | None = None,
    delta_r: npt.ArrayLike | None = None,
    method: ConicityMethod = "klingel",
    nominal_radius: float | None = None,
    contact_half_distance: float | None = None,
) -> FloatArray:
    """Equivalent conicity per EN 15302 over a sweep of amplitudes.

    The rolling-radius difference comes from ``table`` or is given as a function by its
    samples ``y``, ``delta_r`` (left minus right rolling radius, m). Methods:

    - ``"klingel"``: EN 15302's principle (its Annex B): integrate the wheelset's
      kinematic oscillation ``y'' = -delta_r(y) / (2 r0 e0)`` from amplitude ``y_hat`` and
      return the conicity of the cone whose Klingel wavelength is the same,
      ``gamma_e = r0 e0 (2 pi / wavelength)**2``.
    - ``"harmonic"``: the first-harmonic (describing-function) linearisation
      ``gamma_e = 1/(2 pi y_hat) * integral delta_r(y_hat sin t) sin t dt`` over a cycle.
    - ``"regression"``: half the slope of the least-squares line through ``delta_r`` over
      ``-y_hat <= y <= y_hat`` (EN 15302 Annex C's linear regression).

    Parameters
    ----------
    table
        A contact table (its ``rolling_radius_difference``, ``nominal_radius`` and
        ``contact_half_distance`` are used).
    amplitudes
        Lateral amplitudes ``y_hat``, m, positive and within the sampled range.
    y, delta_r
        The rolling-radius-difference function, instead of ``table``.
    method
        ``"klingel"``, ``"harmonic"`` or ``"regression"``.
    nominal_radius, contact_half_distance
        r0 and e0 for ``"klingel"``: by default from ``table``; else
        :data:`NOMINAL_RADIUS` and :data:`CONTACT_HALF_DISTANCE`.

    Returns
    -------
    numpy.ndarray
        Equivalent conicity for each amplitude.

    """
    if table is not None:
        ys, dr = table.y, table.rolling_radius_difference
        r0 = table.nominal_radius if nominal_radius is None else nominal_radius
        e0 = table.contact_half_distance if contact_half_distance is None else contact_half_distance
    elif y is not None and delta_r is not None:
        ys, dr = finite_array("y", y), finite_array("delta_r", delta_r)
        r0 = NOMINAL_RADIUS if nominal_radius is None else nominal_radius
        e0 = CONTACT_HALF_DISTANCE if contact_half_distance is None else contact_half_distance
    else:
        raise InvalidArgumentError("give a `table`, or both `y` and `delta_r`", argument="table")
    if ys.shape != dr.shape or ys.ndim != 1 or ys.size < 3:
        raise InvalidArgumentError(
            "`y` and `delta_r` must be 1-D of equal length >= 3", argument="delta_r"
        )
    if not np.all(np.diff(ys) > 0):
        raise InvalidArgumentError("`y` must increase strictly", argument="y")
    r0, e0 = scalar("nominal_radius", r0), scalar("contact_half_distance", e0)
    amps = np.atleast_1d(finite_array("amplitudes", amplitudes))
    lo, hi = float(ys[0]), float(ys[-1])
    for a in amps:
        if not 0.0 < a <= min(-lo, hi):
            raise InvalidArgumentError(
                f"amplitude {a!r} m must be positive and within the sampled range "
                f"[{lo:.4g}, {hi:.4g}] m",
                argument="amplitudes",
                value=float(a),
            )

    def drf(v: FloatArray) -> FloatArray:
        return np.interp(v, ys, dr)

    if method == "harmonic":
        t = (np.arange(1024) + 0.5) * (2 * np.pi / 1024)
        s = np.sin(t)
        return np.array([np.mean(drf(a * s) * s) / a for a in amps])
    if method == "regression":
        out = []
        for a in amps:
            sel = np.abs(ys) <= a + 1e-15
            if sel.sum() < 3:
                raise InvalidArgumentError(
                    f"too few samples within +-{a} m for a regression",
                    argument="amplitudes",
                    value=float(a),
                )
            slope = np.polyfit(ys[sel], dr[sel], 1)[0]
            out.append(0.5 * slope)
        return np.array(out)
    if method == "klingel":
        if not (r0 > 0 and e0 > 0):
            raise InvalidArgumentError("r0 and e0 must be positive", argument="nominal_radius")
        k = 1.0 / (2.0 * r0 * e0)
        return np.array([_klingel(drf, k, float(a), r0, e0, (lo, hi)) for a in amps])
    raise InvalidArgumentError(
        f"method must be 'klingel', 'harmonic' or 'regression', not {method!r}", argument="method"
    )


def _klingel(drf, k: float, amp: float, r0: float, e0: float, span: tuple[float, float]) -> float:
    """Conicity of the cone with the same kinematic wavelength as the oscillation from amp.

    The oscillation is conservative, so the way back from the far turning point takes as
    long as the way there: the wavelength is twice the distance to the first turning point.
    """

    def rhs(_x: float, s: FloatArray) -> list[float]:
        return [s[1], -k * float(drf(np.array(s[0])))]

    def far_turning_point(_x: float, s: FloatArray) -> float:
        return s[1]

    # solve_ivp reads an event's settings from attributes of the function, which the type
    # of a function does not declare.
    event: Any = far_turning_point
    event.direction = 1.0  # the lateral velocity rises through zero there
    event.terminal = True
    # Released at amp, the wheelset must first move back towards the centre: where
    # delta_r has the wrong sign (a hollow worn tread) it drifts outwards instead.
    if float(drf(np.array(amp))) * amp <= 0.0:
        raise InvalidArgumentError(
            f"no kinematic oscillation from amplitude {amp} m (delta_r does not restore "
            "there: negative conicity)",
            argument="amplitudes",
            value=amp,
        )
    # Kinematic wavelengths of real wheelsets are 10 m to a few km; 1e5 m bounds the search.
    sol = solve_ivp(
        rhs, (0.0, 1e5), [amp, 0.0], events=far_turning_point, rtol=1e-10, atol=1e-14, max_step=0.5
    )
    times = sol.t_events[0]
    if times.size == 0 or not times[0] > 0.0:
        raise InvalidArgumentError(
            f"no kinematic oscillation from amplitude {amp} m (delta_r does not restore)",
            argument="amplitudes",
            value=amp,
        )
    far = float(sol.y_events[0][0][0])
    if not span[0] <= far <= span[1]:
        raise InvalidArgumentError(
            f"the oscillation from {amp} m swings to {far:.4g} m, beyond the sampled delta_r: "
            "extend the table",
            argument="amplitudes",
            value=amp,
        )
    wavelength = 2.0 * float(times[0])
    return r0 * e0 * (2.0 * np.pi / wavelength) ** 2
