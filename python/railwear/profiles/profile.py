"""The profile type: a wheel or rail cross-section as a C2 curve ``z(y)``.

Conventions (binding: the contact geometry depends on them). Lengths are in metres.

Wheel (``kind="wheel"``)
    ``y`` is the lateral coordinate from the taping line (EN 13715's S), **positive towards
    the field side**, away from the flange: the flange lies at negative ``y`` (S1002's flange
    back at ``y = -0.070``). ``z`` is the radial height above the taping-line radius (EN
    13715's F), **positive away from the axle**: the flange has ``z > 0`` and ``z(0) = 0``.
    The rolling radius at ``y`` is ``r0 + z(y)``.
Rail (``kind="rail"``)
    ``y`` is the lateral coordinate from the centreline of the rail head, **positive towards
    the field side** (the gauge corner at negative ``y``); ``z`` is the height, **positive
    up**, with the crown top at ``(0, 0)``. The rail is described in its own axes, *not*
    inclined: the geometry applies the 1:40 inclination.

``y`` is strictly increasing: a repeated or decreasing ``y`` would be a fold or loop of the
profile, which ``z(y)`` cannot describe, and is refused. :meth:`Profile.mirrored` gives the
profile in the mirror-image frame (``y`` positive towards the gauge side); such a profile says
so in :attr:`Profile.y_towards`.

Interpolation is a C2 cubic spline ``z(y)`` (:class:`scipy.interpolate.CubicSpline`) with
*not-a-knot* end conditions: a profile's ends are arbitrary cut points, not free ends, so the
natural condition (zero curvature at the ends) would invent a flat end where the rail may be
cut in the middle of its R13 gauge corner, and a clamped condition needs end slopes that
measured data do not have. Not-a-knot takes the end curvature from the data next to it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np
import numpy.typing as npt
from scipy.interpolate import CubicSpline
from scipy.signal import fftconvolve

from railwear._args import finite_array
from railwear.errors import InvalidArgumentError, ProfileError

__all__ = ["GAUSS_ALPHA", "MIN_POINTS", "Kind", "Profile", "Side", "validate_points"]

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
Kind = Literal["wheel", "rail"]
Side = Literal["field", "gauge"]

#: Fewest points a profile may have (a cubic spline needs four).
MIN_POINTS = 4

#: ISO 16610-21 Gaussian filter constant, ``sqrt(ln 2 / pi)``: 50 % transmission at the
#: cut-off wavelength.
GAUSS_ALPHA = math.sqrt(math.log(2.0) / math.pi)

#: EN 15313 flange measuring heights: Sd at 10 mm above the taping line, qR between it
#: and 2 mm below the flange tip, m.
FLANGE_SD_HEIGHT = 0.010
FLANGE_QR_DEPTH = 0.002
#: Lateral position of the flange back in wheel coordinates, m (S1002's, EN 13715: 70 mm
#: from the taping line).
FLANGE_BACK = -0.070

# Points outside the profile by less than this (m) count as on its end (rounding).
_EDGE_TOLERANCE = 1e-9

# Gauss-Legendre rule for the arc-length integrals over one spline interval.
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)


def _where(path: str | None, line: int | None) -> str:
    if path is None:
        return ""
    return f"{path}, line {line}: " if line is not None else f"{path}: "


def _point(i: int, y: float, z: float) -> str:
    return f"point {i} (y = {y:.9g} m, z = {z:.9g} m)"


def validate_points(
    y: ArrayLike,
    z: ArrayLike,
    *,
    path: str | None = None,
    lines: list[int] | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Check profile points and return them as new float64 arrays.

    Parameters
    ----------
    y, z
        Lateral coordinates and heights, m, in order of increasing ``y``.
    path
        File the points come from, named in error messages.
    lines
        For each point, the 1-based line of ``path`` it was read from.

    Returns
    -------
    tuple of numpy.ndarray
        Copies of ``y`` and ``z`` (float64, negative zeros made positive).

    Raises
    ------
    ProfileError
        If the arrays are not one-dimensional of equal length, have fewer than
        :data:`MIN_POINTS` points, hold a value that is not finite, or if ``y`` is not
        strictly increasing (a repeated or decreasing ``y`` is a fold or loop); the message
        names the offending point, by index and coordinates, and its file and line.

    """
    try:
        ya = np.array(y, dtype=np.float64)
        za = np.array(z, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ProfileError(
            f"{_where(path, None)}profile coordinates must be numbers", path=path
        ) from exc
    if ya.ndim != 1 or za.ndim != 1:
        raise ProfileError(
            f"{_where(path, None)}y and z must be one-dimensional, not of shapes "
            f"{ya.shape} and {za.shape}",
            path=path,
        )
    if ya.size != za.size:
        raise ProfileError(
            f"{_where(path, None)}y and z have different lengths ({ya.size} and {za.size})",
            path=path,
        )
    if ya.size < MIN_POINTS:
        raise ProfileError(
            f"{_where(path, None)}a profile needs at least {MIN_POINTS} points, got {ya.size}",
            path=path,
        )

    def line_of(i: int) -> int | None:
        return lines[i] if lines is not None else None

    bad = np.flatnonzero(~(np.isfinite(ya) & np.isfinite(za)))
    if bad.size:
        i = int(bad[0])
        raise ProfileError(
            f"{_where(path, line_of(i))}{_point(i, ya[i], za[i])} is not finite",
            path=path,
            line=line_of(i),
            index=i,
        )
    step = np.diff(ya)
    bad = np.flatnonzero(step <= 0.0)
    if bad.size:
        i = int(bad[0]) + 1
        how = "repeats" if step[i - 1] == 0.0 else "lies before"
        raise ProfileError(
            f"{_where(path, line_of(i))}{_point(i, ya[i], za[i])} {how} the lateral "
            f"coordinate of {_point(i - 1, ya[i - 1], za[i - 1])}: y must be strictly "
            "increasing (a repeated or decreasing y is a fold or loop of the profile)",
            path=path,
            line=line_of(i),
            index=i,
        )
    # +0.0 turns -0.0 into 0.0, so that equal profiles are bit-identical.
    return ya + 0.0, za + 0.0


def _append(source: str, note: str) -> str:
    return f"{source}; {note}" if source else note


@dataclass(frozen=True, eq=False, repr=False)
class Profile:
    """A wheel or rail profile: points ``(y, z)`` and a C2 cubic spline through them.

    Immutable: the arrays are read-only copies, and every method returns a new profile.
    Equality (``==``) means the same kind, orientation, name, source and bit-identical
    arrays.

    Parameters
    ----------
    y
        Lateral coordinates, m, strictly increasing; positive towards the field side (see
        the module docstring for the origin of wheels and rails).
    z
        Heights, m: for a wheel the radial height above the taping-line radius, positive
        away from the axle; for a rail the height above the crown top, positive up.
    kind
        ``"wheel"`` or ``"rail"``.
    name
        Short name, e.g. ``"S1002"``.
    source
        Citation or provenance (standard, file, processing applied).
    y_towards
        ``"field"`` (the convention; every built-in and every reader gives this) or
        ``"gauge"`` for a profile from :meth:`mirrored`.

    Raises
    ------
    ProfileError
        If the points are invalid (see :func:`validate_points`) or ``kind`` or
        ``y_towards`` is unknown.

    """

    y: FloatArray
    z: FloatArray
    kind: Kind
    name: str = ""
    source: str = ""
    y_towards: Side = "field"

    def __post_init__(self) -> None:
        if self.kind not in ("wheel", "rail"):
            raise ProfileError(f"kind must be 'wheel' or 'rail', not {self.kind!r}")
        if self.y_towards not in ("field", "gauge"):
            raise ProfileError(f"y_towards must be 'field' or 'gauge', not {self.y_towards!r}")
        if not isinstance(self.name, str) or not isinstance(self.source, str):
            raise ProfileError("name and source must be strings")
        y, z = validate_points(self.y, self.z)
        y.flags.writeable = False
        z.flags.writeable = False
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)

    # -- basics ------------------------------------------------------------------------

    def __len__(self) -> int:
        return int(self.y.size)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Profile):
            return NotImplemented
        return (
            self.kind == other.kind
            and self.y_towards == other.y_towards
            and self.name == other.name
            and self.source == other.source
            and self.y.shape == other.y.shape
            and self.y.tobytes() == other.y.tobytes()
            and self.z.tobytes() == other.z.tobytes()
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"Profile(kind={self.kind!r}, name={self.name!r}, points={len(self)}, "
            f"y=[{self.y[0]:.6g}, {self.y[-1]:.6g}] m, y_towards={self.y_towards!r})"
        )

    # -- interpolation -----------------------------------------------------------------

    @cached_property
    def spline(self) -> CubicSpline:
        """The C2 cubic spline ``z(y)`` through the points (not-a-knot ends)."""
        return CubicSpline(self.y, self.z, bc_type="not-a-knot", extrapolate=True)

    def _lateral(self, y: ArrayLike, extrapolate: bool) -> tuple[bool, FloatArray]:
        arr = finite_array("y", y)
        flat = arr.ravel()
        if not extrapolate:
            lo, hi = self.y[0] - _EDGE_TOLERANCE, self.y[-1] + _EDGE_TOLERANCE
            bad = np.flatnonzero((flat < lo) | (flat > hi))
            if bad.size:
                i = int(bad[0])
                raise InvalidArgumentError(
                    f"`y` = {flat[i]:.9g} m (index {i}) is outside the profile "
                    f"[{self.y[0]:.9g}, {self.y[-1]:.9g}] m; pass extrapolate=True to "
                    "extend the end polynomials",
                    argument="y",
                    index=i,
                    value=float(flat[i]),
                )
        return arr.ndim == 0, arr

    @staticmethod
    def _out(scalar: bool, values: FloatArray) -> FloatArray | float:
        return float(values) if scalar else values

    def z_at(self, y: ArrayLike, *, extrapolate: bool = False) -> FloatArray | float:
        """Height ``z(y)`` on the spline, m.

        Parameters
        ----------
        y
            Lateral coordinates, m (scalar or array).
        extrapolate
            Allow ``y`` outside the profile (the end cubics are extended); otherwise such a
            ``y`` raises :class:`~railwear.errors.InvalidArgumentError`.

        Returns
        -------
        float or numpy.ndarray
            A float for scalar input, otherwise an array of the shape of ``y``.

        """
        scalar, arr = self._lateral(y, extrapolate)
        return self._out(scalar, self.spline(arr))

    def slope(self, y: ArrayLike, *, extrapolate: bool = False) -> FloatArray | float:
        """Slope ``dz/dy`` of the spline (dimensionless); arguments as :meth:`z_at`."""
        scalar, arr = self._lateral(y, extrapolate)
        return self._out(scalar, self.spline(arr, 1))

    def curvature(self, y: ArrayLike, *, extrapolate: bool = False) -> FloatArray | float:
        """Signed curvature of the curve ``z(y)``, ``z'' / (1 + z'**2)**1.5``, 1/m.

        Positive where the curve turns towards ``+z`` (``z'' > 0``). For a rail (z up) a
        convex crown is negative: the 60E1 crown is ``-1/0.300``. For a wheel (z radial,
        away from the axle) the concave flange root (throat) is positive and the flange tip
        negative. The magnitude is the reciprocal of the radius of curvature in the profile
        plane, as Hertz needs it. Arguments as :meth:`z_at`.
        """
        scalar, arr = self._lateral(y, extrapolate)
        d1 = self.spline(arr, 1)
        d2 = self.spline(arr, 2)
        return self._out(scalar, d2 / (1.0 + d1 * d1) ** 1.5)

    # -- arc length --------------------------------------------------------------------

    def _arc_integral(self, a: FloatArray, b: FloatArray) -> FloatArray:
        """Arc length of the spline between ``a`` and ``b`` (same shapes), signed."""
        half = 0.5 * (b - a)
        mid = 0.5 * (a + b)
        x = mid[..., None] + half[..., None] * _GL_X
        d = self.spline(x, 1)
        return half * (np.sqrt(1.0 + d * d) @ _GL_W)

    @cached_property
    def arc_length(self) -> FloatArray:
        """Cumulative arc length along the spline at the points, m (0 at the first point)."""
        s = np.empty_like(self.y)
        s[0] = 0.0
        np.cumsum(self._arc_integral(self.y[:-1], self.y[1:]), out=s[1:])
        s.flags.writeable = False
        return s

    @property
    def total_arc_length(self) -> float:
        """Arc length of the whole profile, m."""
        return float(self.arc_length[-1])

    def _interval(self, y: FloatArray) -> npt.NDArray[np.intp]:
        return np.clip(np.searchsorted(self.y, y, side="right") - 1, 0, len(self) - 2)

    def s_at_y(self, y: ArrayLike, *, extrapolate: bool = False) -> FloatArray | float:
        """Arc length ``s`` at lateral coordinate ``y``, m; arguments as :meth:`z_at`."""
        scalar, arr = self._lateral(y, extrapolate)
        i = self._interval(arr)
        s = self.arc_length[i] + self._arc_integral(self.y[i], arr)
        return self._out(scalar, s)

    def y_at_arc(self, s: ArrayLike) -> FloatArray | float:
        """Lateral coordinate ``y`` at arc length ``s`` (m, within the profile), m.

        Solved per spline interval by a safeguarded Newton iteration on the arc-length
        integral, to rounding accuracy.
        """
        arr = finite_array("s", s)
        total = self.total_arc_length
        flat = arr.ravel()
        tol = _EDGE_TOLERANCE + 1e-12 * total
        bad = np.flatnonzero((flat < -tol) | (flat > total + tol))
        if bad.size:
            first = int(bad[0])
            raise InvalidArgumentError(
                f"`s` = {flat[first]:.9g} m (index {first}) is not within the profile's arc "
                f"length [0, {total:.9g}] m",
                argument="s",
                index=first,
                value=float(flat[first]),
            )
        target = np.clip(flat, 0.0, total)
        s_knots = self.arc_length
        i = np.clip(np.searchsorted(s_knots, target, side="right") - 1, 0, len(self) - 2)
        y0, y1 = self.y[i], self.y[i + 1]
        s0, s1 = s_knots[i], s_knots[i + 1]
        lo, hi = y0.copy(), y1.copy()
        y = y0 + (target - s0) / (s1 - s0) * (y1 - y0)
        y = np.clip(y, lo, hi)
        eps = 4.0 * np.finfo(np.float64).eps * max(total, 1e-300)
        for _ in range(100):
            f = s0 + self._arc_integral(y0, y) - target
            todo = np.abs(f) > eps
            if not todo.any():
                break
            hi = np.where(f > 0.0, y, hi)
            lo = np.where(f < 0.0, y, lo)
            d = self.spline(y, 1)
            newton = y - f / np.sqrt(1.0 + d * d)
            inside = (newton > lo) & (newton < hi)
            step = np.where(inside, newton, 0.5 * (lo + hi))
            y = np.where(todo, step, y)
        return self._out(arr.ndim == 0, y.reshape(arr.shape))

    # -- derived profiles --------------------------------------------------------------

    def resample(
        self,
        n: int | None = None,
        spacing: float | None = None,
        *,
        along: Literal["arc", "y"] = "arc",
    ) -> Profile:
        """Return the profile resampled at evenly spaced points of the spline.

        Parameters
        ----------
        n
            Number of points (at least :data:`MIN_POINTS`).
        spacing
            Largest spacing, m; the points are then evenly spaced with at most this spacing.
            Give exactly one of ``n`` and ``spacing``.
        along
            ``"arc"`` (default): even in arc length, which keeps steep parts (flange, rail
            side) resolved; ``"y"``: even in the lateral coordinate.

        Returns
        -------
        Profile
            The end points are kept exactly.

        """
        if along not in ("arc", "y"):
            raise InvalidArgumentError(
                f"`along` must be 'arc' or 'y', not {along!r}", argument="along"
            )
        extent = self.total_arc_length if along == "arc" else float(self.y[-1] - self.y[0])
        if (n is None) == (spacing is None):
            raise InvalidArgumentError("give exactly one of `n` and `spacing`", argument="n")
        if spacing is not None:
            if not (isinstance(spacing, int | float | np.floating) and spacing > 0.0):
                raise InvalidArgumentError(
                    f"`spacing` must be a positive number of metres, not {spacing!r}",
                    argument="spacing",
                )
            if not math.isfinite(spacing):
                raise InvalidArgumentError("`spacing` must be finite", argument="spacing")
            n = max(MIN_POINTS, math.ceil(extent / float(spacing) * (1.0 - 1e-12)) + 1)
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < MIN_POINTS:
            raise InvalidArgumentError(
                f"`n` must be an integer >= {MIN_POINTS}, not {n!r}", argument="n"
            )
        n = int(n)
        if along == "arc":
            y = np.asarray(self.y_at_arc(np.linspace(0.0, extent, n)))
        else:
            y = np.linspace(self.y[0], self.y[-1], n)
        y[0], y[-1] = self.y[0], self.y[-1]
        z = self.spline(y)
        z[0], z[-1] = self.z[0], self.z[-1]
        note = f"resampled to {n} points evenly spaced in {'arc length' if along == 'arc' else 'y'}"
        return Profile(y, z, self.kind, self.name, _append(self.source, note), self.y_towards)

    def smooth(self, length: float, *, spacing: float | None = None) -> Profile:
        """Return the profile smoothed by a Gaussian profile filter along the arc length.

        The filter of ISO 16610-21 with cut-off wavelength ``lc = length``: weights
        ``exp(-pi (x / (alpha lc))**2)``, ``alpha = sqrt(ln 2 / pi)`` (:data:`GAUSS_ALPHA`),
        normalised to unit sum and truncated at ``|x| = lc`` (where they are below 1e-6 of
        the peak). It transmits a sine of wavelength ``w`` with amplitude factor
        ``exp(-ln 2 (lc / w)**2)``: 50 % at ``w = lc``, below 1 % for ``w < lc / 2.6``, above
        90 % for ``w > 2.6 lc``. It is applied to both coordinates ``y(s)`` and ``z(s)`` of
        the profile resampled evenly in arc length ``s``, so that steep parts (flange, rail
        side) are filtered over their length, not their narrow lateral extent. Long
        wavelengths pass almost unchanged: a curve of curvature ``k`` moves by about
        ``0.0175 k lc**2`` towards its centre of curvature.

        End effects: both coordinates are extended past each end by point reflection about
        the end point (``2 p_end - p``), which keeps straight ends straight and the end
        points fixed, and does not fold the lateral coordinate. Within about ``lc`` of an
        end, curvature is biased towards zero.

        Parameters
        ----------
        length
            Cut-off wavelength ``lc``, m.
        spacing
            Arc-length spacing of the result, m; default ``min(lc / 20, mean spacing)``.

        Returns
        -------
        Profile
            Evenly spaced in arc length, validated like any profile.

        """
        if not (isinstance(length, int | float | np.floating) and math.isfinite(length)):
            raise InvalidArgumentError(
                f"`length` must be a finite number of metres, not {length!r}",
                argument="length",
            )
        if length <= 0.0:
            raise InvalidArgumentError(
                f"`length` must be positive, not {length!r}", argument="length"
            )
        lc = float(length)
        total = self.total_arc_length
        if spacing is None:
            ds = min(lc / 20.0, total / (len(self) - 1))
        else:
            if not (
                isinstance(spacing, int | float | np.floating)
                and math.isfinite(spacing)
                and spacing > 0.0
            ):
                raise InvalidArgumentError(
                    f"`spacing` must be a positive finite number, not {spacing!r}",
                    argument="spacing",
                )
            ds = float(spacing)
        n = max(MIN_POINTS, math.ceil(total / ds * (1.0 - 1e-12)) + 1)
        if n > 5_000_000:
            raise InvalidArgumentError(
                f"smoothing at spacing {ds:.3g} m would need {n} points; give a larger `spacing`",
                argument="spacing",
            )
        s = np.linspace(0.0, total, n)
        ys = np.asarray(self.y_at_arc(s))
        ys[0], ys[-1] = self.y[0], self.y[-1]
        zs = self.spline(ys)
        zs[0], zs[-1] = self.z[0], self.z[-1]
        ds = total / (n - 1)
        m = math.ceil(lc / ds)
        x = np.arange(-m, m + 1) * ds
        w = np.exp(-np.pi * (x / (GAUSS_ALPHA * lc)) ** 2)
        w /= w.sum()

        def filt(v: FloatArray) -> FloatArray:
            ext = np.pad(v, m, mode="reflect", reflect_type="odd")
            if ext.size * w.size <= 20_000_000:
                out = np.convolve(ext, w, mode="valid")
            else:
                out = fftconvolve(ext, w, mode="valid")
            out[0], out[-1] = v[0], v[-1]
            return out

        note = f"smoothed: ISO 16610-21 Gaussian filter along arc length, cut-off {lc:.6g} m"
        return Profile(
            filt(ys), filt(zs), self.kind, self.name, _append(self.source, note), self.y_towards
        )

    def worn(self, s: ArrayLike, depth: ArrayLike) -> Profile:
        """Return the profile with material removed along its normal.

        Each point moves into the material (for a wheel: towards the axle, for a rail:
        into the head) along the profile's normal by the depth at its arc length,
        interpolated from ``(s, depth)`` by a cubic spline (C2, so that the worn profile
        keeps a continuous curvature) and zero outside that range.

        Parameters
        ----------
        s
            Arc lengths along the profile from its first point (as :attr:`arc_length`), m,
            increasing.
        depth
            Depth removed there, m, >= 0.

        Raises
        ------
        ProfileError
            If the worn points fold over (the lateral coordinate no longer increases),
            naming the point.
        InvalidArgumentError
            For non-finite, negative or mismatched arrays.

        """
        sa = finite_array("s", s)
        d = finite_array("depth", depth)
        if sa.shape != d.shape or sa.ndim != 1 or sa.size < 2:
            raise InvalidArgumentError(
                "`s` and `depth` must be 1-D arrays of equal length (>= 2)", argument="depth"
            )
        if np.any(np.diff(sa) <= 0):
            raise InvalidArgumentError("`s` must be increasing", argument="s")
        if np.any(d < 0):
            i = int(np.argmax(d < 0))
            raise InvalidArgumentError(
                f"`depth` must be >= 0, got {d[i]!r} at index {i}",
                argument="depth",
                index=i,
                value=float(d[i]),
            )
        # A C2 interpolant: linear interpolation would put a slope kink into the worn
        # profile at every depth node, i.e. curvature spikes the contact geometry sees.
        arc = self.arc_length
        inside = (arc >= sa[0]) & (arc <= sa[-1])
        at = np.zeros_like(arc)
        at[inside] = np.maximum(CubicSpline(sa, d)(arc[inside]), 0.0)
        slope = np.asarray(self.slope(self.y), dtype=np.float64)
        norm = np.sqrt(1.0 + slope * slope)
        # The outward normal of z(y) is (-z', 1)/|.|: material lies below the curve.
        y = self.y + at * slope / norm
        z = self.z - at / norm
        note = f"worn: up to {d.max() * 1e3:.4g} mm removed along the normal"
        return Profile(y, z, self.kind, self.name, _append(self.source, note), self.y_towards)

    def flange_dimensions(self) -> tuple[float, float, float]:
        """Flange height Sh, flange thickness Sd and flange slope qR of a wheel (EN 15313).

        In the profile's own coordinates (taping line at ``y = 0``, flange back at
        ``y = -0.070`` for the built-ins): Sh is the flange tip's height above the taping
        line (the tread there as it is, worn or not); Sd the distance from the flange back
        to the flange face at 10 mm above the taping line; qR the lateral distance between
        that point and the flange face 2 mm below the tip. New S1002: Sh 28 mm, Sd
        32.5 mm, qR about 10.8 mm.

        Returns
        -------
        tuple of float
            (Sh, Sd, qR), m.

        Raises
        ------
        ProfileError
            If the profile is not a wheel in the field-positive orientation, or has no
            flange face reaching 10 mm.

        """
        if self.kind != "wheel" or self.y_towards != "field":
            raise ProfileError("flange dimensions need a wheel profile, y towards the field")
        tip = int(np.argmax(self.z))
        # Heights from the tread at the taping line as it is now (worn or not).
        tread = float(self.z_at(0.0))
        sh = float(self.z[tip]) - tread
        y_face, z_face = self.y[tip:], self.z[tip:]
        # The flange face falls monotonically from the tip towards the tread.

        def face_at(height: float) -> float:
            below = np.nonzero(z_face <= height)[0]
            if below.size == 0 or below[0] == 0:
                raise ProfileError(f"{self.name}: no flange face at {height * 1e3:.1f} mm")
            i = int(below[0])
            y0, y1, z0, z1 = y_face[i - 1], y_face[i], z_face[i - 1], z_face[i]
            return float(y0 + (height - z0) * (y1 - y0) / (z1 - z0))

        y_sd = face_at(tread + FLANGE_SD_HEIGHT)
        y_qr = face_at(tread + sh - FLANGE_QR_DEPTH)
        return sh, y_sd - FLANGE_BACK, y_sd - y_qr

    def mirrored(self) -> Profile:
        """Return the mirror image ``y -> -y`` (points reversed to keep ``y`` increasing).

        The result has ``y`` positive towards the other side (:attr:`y_towards` flips), e.g.
        to express a profile in a frame whose lateral axis points to the gauge side.
        ``mirrored().mirrored()`` equals the original. Heights and curvatures are unchanged.
        """
        side: Side = "gauge" if self.y_towards == "field" else "field"
        return Profile(-self.y[::-1], self.z[::-1].copy(), self.kind, self.name, self.source, side)
