"""Profile files: SIMPACK ``.prw``/``.prr``, MiniProf ``.whl``/``.ban`` and railwear CSV.

:func:`read` and :func:`write` choose the format from the file suffix. Every reader returns
a :class:`~railwear.profiles.Profile` in railwear's conventions (metres; ``y`` positive
towards the field side; wheel ``z`` radial, positive away from the axle; rail ``z`` up),
validated like any profile; a malformed file raises :class:`~railwear.errors.ProfileError`
naming the file and line.

Round trips are exact: ``read(write(p))`` has arrays bit-identical to ``p``'s, and
``write(read(f))`` then reads back bit-identically. Writers put lengths in millimetres as
decimal strings obtained by shifting the decimal point of ``repr`` of the value in metres,
and readers convert with exact rational arithmetic (one rounding, at the end), so the
millimetre scaling costs nothing.

SIMPACK (``.prw`` wheel, ``.prr`` rail)
    ``header.begin``/``header.end`` with ``type`` (0 rail, 1 wheel; it must agree with the
    suffix), then ``spline.begin``/``spline.end`` holding processing flags and the
    ``point.begin``/``point.end`` block of ``y z [weight]`` lines. ``!`` starts a comment
    (outside quoted strings); a commented-out point is ignored. The flags are applied in
    the order the files' own comments number them (1 to 7), as eve70a/CONTACT's reader
    (``matlab/read_simpack.m``) does:

    1. ``point.dist.min``: drop a point whose ``y`` is within this of the last kept one;
    2. ``shift.y``, ``shift.z``: add (file length unit);
    3. ``rotate``: rotate ``(y, z) -> (y cos a - z sin a, y sin a + z cos a)``, ``a`` in
       the file's angle unit (``units.ang.f`` = unit per radian);
    4. ``bound.y.min/max``: drop points outside, if min < max; ``bound.z.min/max``: clip
       ``z``, if min < max;
    5. ``mirror.y``, ``mirror.z`` (1 = negate);
    6. ``inversion`` (1 = reverse the point order);
    7. ``units.len.f``: the file unit per metre (1000 for mm): metres = value / factor.

    The result is in SIMPACK's profile axes: ``y`` lateral, positive towards the field
    side, ``z`` positive **downwards**; wheel points run from the field side to the flange
    (``y`` decreasing), rail points from the gauge side to the field side (``y``
    increasing). railwear then takes wheel ``z`` as is (down at the contact is radially
    outwards) and negates rail ``z`` (to up); point order is made increasing in ``y``.
    ``approx.smooth`` (SIMPACK's smoothing spline) is not applied. Evidence, from the
    Manchester benchmark fixtures: the S1002 file lists ``(-S, F)`` of EN 13715 (its first
    point is ``(70, 9.519)``, commented out, the flange back at S = -70) with
    ``mirror.y = 1``, ``inversion = 1``, ``units.len.f = 1000``; applying the flags gives
    ``y = S`` (field side positive) in mm, ``z = F`` (the flange at positive z, i.e. SIMPACK z
    points away from the wheel's axle at the contact: downwards), wheel points from S = +60
    to S = -69.6; the flags reproduce EN 13715 to 2e-6 mm. The UIC60 file (no flags) has its
    top at z = 0 and the sides at z = +36.6 to +38.5 mm: rail z is downwards. Rotated back
    by -atan(1/40) (the inclination towards the track centre, i.e. negative y) it matches
    60E1 to 0.016 mm rms (the other sense leaves 0.63 mm), and its highest point then lies
    7.49 mm to the positive side of the head centreline, as the 1:40 inclination of the R300
    crown puts it (300 mm / 40 = 7.5 mm): so positive y is the field side. Its comment says
    it is already inclined and its reference point is not SIMPACK's standard one; it is read
    as given, no correction.
    The writer uses ``units.len.f = 1000`` (mm), no other flags, wheel points ordered from
    the field side to the flange and rail points from the gauge to the field side, as both
    fixtures end up.

MiniProf (``.whl`` wheel, ``.ban`` rail)
    ``key=value`` header lines, e.g. ``XOffset``, ``YOffset`` and ``ColumnDef=X,Y`` (columns
    X, Y and others: A angle, C curvature, N, K; only X and Y are used), then a blank line
    and one point per line, values separated by blanks, tabs or commas. The old style
    (``MINIPROF`` in the first three lines, free-text header) is read too: data start after
    the first blank line. ``"`` at the start of a line, and ``"``, ``!`` or ``%`` within a
    data line, start a comment: the Manchester fixture ``MBench_UIC60_v3.ban`` comments out
    19 of its 495 points that way (the near-duplicates at the ends, spaced 2e-5 to 3e-3
    mm), as MiniProf headers comment out keys (``"RefPoint1="`` in CONTACT's testbank
    ``avg_HR.BAN``) and CONTACT's reader treats them; ``XYPoints`` (495 there) is therefore
    not checked against the number read. ``XOffset``/``YOffset`` (mm) are added to X, Y.

    Axes, in mm. Rail: X lateral, positive towards the gauge side (track centre), Y height,
    positive up, so ``y = -X``, ``z = Y`` (CONTACT's user guide: MiniProf rails need y and z
    mirrored to reach its field-side-positive, z-down form). Wheel: X from the back of the
    flange, positive towards the field side, Y radial, positive away from the axle, zero at
    the taping line, 70 mm from the flange back, so ``y = X - 70``, ``z = Y`` (CONTACT's
    testbank wheels ``avg_wheel.whl`` and ``Car7216_0001r.whl``: Y = 0.0 and 0.09 mm at
    X = 70, the flange tip, Y = 28 mm, at X = 15, i.e. S1002's S = -55). Files differ in
    the sign of Y (the Manchester ``.ban`` is the ``.prr`` with X = -y and Y = the SIMPACK
    z, downwards), so the reader detects it, as CONTACT does, unless told (``y_up``) or
    the file carries railwear's marker comment (written by :func:`write_miniprof`): a rail
    read Y-up whose highest point lies in the first or last 10 % of the points, with its
    lowest point inside, is upside down; a wheel likewise with 5 %. The profile's source
    says when Y was taken as downwards.

railwear CSV (``.csv``)
    A header of ``# key: value`` comment lines, then the line ``y,z`` and ``y,z`` data::

        # railwear profile v1
        # kind: wheel
        # units: m
        # y_positive: field_side
        # z_positive: away_from_axle
        # y: lateral from the taping line, positive towards the field side (flange at y < 0)
        # z: radial height above the taping-line radius, positive away from the axle
        # name: "S1002"
        # source: "EN 13715 ..."
        y,z
        -0.07,0.009519259302

    Required: the first line, ``kind`` (``wheel`` or ``rail``) and ``units`` (``m`` or
    ``mm``). ``y_positive`` (``field_side`` or ``gauge_side``) and ``z_positive`` (rail:
    ``up`` or ``down``; wheel: ``away_from_axle`` or ``towards_axle``) default to the
    conventions and are applied on reading; ``name`` and ``source`` are JSON strings; the
    ``y:`` and ``z:`` lines are for people. The writer writes metres with ``repr``
    precision; ``read_csv(write_csv(p)) == p`` in full (name and source too).
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Mapping, Sequence
from decimal import Decimal, localcontext
from fractions import Fraction
from pathlib import Path
from typing import Any, Literal, cast

import numpy as np

from railwear.errors import ProfileError
from railwear.profiles.profile import MIN_POINTS, Kind, Profile, validate_points

__all__ = [
    "SUFFIXES",
    "read",
    "read_csv",
    "read_miniprof",
    "read_simpack",
    "write",
    "write_csv",
    "write_miniprof",
    "write_simpack",
]

PathLike = str | os.PathLike[str]
Number = Fraction | float

#: File suffix -> (format, kind); ``None`` kind: stated in the file.
SUFFIXES: dict[str, tuple[str, str | None]] = {
    ".prw": ("simpack", "wheel"),
    ".prr": ("simpack", "rail"),
    ".whl": ("miniprof", "wheel"),
    ".ban": ("miniprof", "rail"),
    ".csv": ("csv", None),
}

#: MiniProf wheels: lateral distance of the taping line from the flange back, mm.
MINIPROF_TAPING_LINE_X = 70.0

_CSV_MAGIC = "# railwear profile v1"
_MINIPROF_MARK = '"railwear:'
_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


# -- helpers ------------------------------------------------------------------------------


def _fail(path: str, line: int | None, message: str, index: int | None = None) -> ProfileError:
    where = f"{path}, line {line}: " if line is not None else f"{path}: "
    return ProfileError(where + message, path=path, line=line, index=index)


def _lines(path: PathLike) -> tuple[str, list[str]]:
    name = os.fspath(path)
    try:
        raw = Path(name).read_bytes()
    except OSError as exc:
        raise ProfileError(f"{name}: cannot read file ({exc.strerror})", path=name) from exc
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    lines = text.splitlines()
    if not any(line.strip() for line in lines):
        raise _fail(name, 1, "file is empty")
    return name, lines


def _number(token: str, path: str, line: int, what: str) -> Fraction:
    """Parse a decimal number exactly; refuse non-numbers and non-finite values."""
    text = token.strip().replace("d", "e").replace("D", "e")
    if not _NUMBER.fullmatch(text):
        bare = text.lower().lstrip("+-")
        if bare in ("nan", "inf", "infinity"):
            raise _fail(path, line, f"{what} is not finite ({token.strip()})")
        raise _fail(path, line, f"{what} {token.strip()!r} is not a number")
    value = Fraction(text)
    if not math.isfinite(float(text)):
        raise _fail(path, line, f"{what} is not finite ({token.strip()})")
    return value


def _to_float(value: Number) -> float:
    return float(value)


def _mm(value: float) -> Decimal:
    """Exact decimal of a value in metres, in mm (decimal point of ``repr`` shifted)."""
    return Decimal(repr(float(value))).scaleb(3)


def _text(d: Decimal) -> str:
    d = d.normalize() if d != 0 else Decimal(0)
    if -12 <= d.adjusted() <= 12:
        return format(d, "f")
    return format(d, "E")


def _finish(
    path: str,
    kind: str,
    ys: Sequence[Number],
    zs: Sequence[Number],
    lines: list[int],
    end_line: int,
    name: str,
    source: str,
) -> Profile:
    """Order by increasing y, validate with file lines, build the profile."""
    if len(ys) < MIN_POINTS:
        raise _fail(
            path, end_line, f"a profile needs at least {MIN_POINTS} points, found {len(ys)}"
        )
    y = np.array([_to_float(v) for v in ys])
    z = np.array([_to_float(v) for v in zs])
    n = y.size
    decreasing = bool(y[-1] < y[0])
    # a fold, found in file order: the first point that does not continue the direction
    step = np.diff(y) * (-1.0 if decreasing else 1.0)
    bad = np.flatnonzero(~(step > 0.0))
    if bad.size and np.all(np.isfinite(y)):
        k = int(bad[0]) + 1
        index = n - 1 - k if decreasing else k
        how = "repeats" if step[k - 1] == 0.0 else "goes back past"
        raise _fail(
            path,
            lines[k],
            f"point {index} (y = {y[k]:.9g} m, z = {z[k]:.9g} m) {how} the lateral "
            f"coordinate of the point before it in the file (line {lines[k - 1]}, y = "
            f"{y[k - 1]:.9g} m): y must be strictly monotone (a repeated or reversing y is "
            "a fold or loop of the profile)",
            index=index,
        )
    if decreasing:
        y, z, lines = y[::-1], z[::-1], lines[::-1]
    y, z = validate_points(y, z, path=path, lines=list(lines))
    return Profile(y, z, cast(Kind, kind), name, source)  # kind: the caller's wheel or rail


def _suffix(path: PathLike) -> str:
    return Path(os.fspath(path)).suffix.lower()


# -- dispatch -------------------------------------------------------------------------------


def read(path: PathLike, **options: object) -> Profile:
    """Read a profile file, choosing the format from its suffix.

    Parameters
    ----------
    path
        A ``.prw``/``.prr`` (SIMPACK), ``.whl``/``.ban`` (MiniProf) or ``.csv`` (railwear)
        file; the suffix is case-insensitive.
    **options
        Passed to the format's reader (:func:`read_miniprof`: ``y_up``, ``taping_line_x``).

    Returns
    -------
    Profile
        In railwear's conventions (see :mod:`railwear.profiles.profile`).

    Raises
    ------
    ProfileError
        For an unknown suffix and for a malformed file (naming the file and line).

    """
    fmt = _format_of(path)
    if fmt[0] == "simpack":
        return read_simpack(path, **options)
    if fmt[0] == "miniprof":
        return read_miniprof(path, **cast(dict[str, Any], options))  # the caller's keywords
    return read_csv(path, **options)


def _format_of(path: PathLike) -> tuple[str, str | None]:
    """Return the ``SUFFIXES`` entry for the suffix of ``path``; raise ProfileError if none."""
    fmt = SUFFIXES.get(_suffix(path))
    if fmt is None:
        raise _fail(
            os.fspath(path),
            None,
            f"unknown profile file suffix {_suffix(path)!r}; known: {', '.join(SUFFIXES)}",
        )
    return fmt


def write(profile: Profile, path: PathLike, **options: object) -> None:
    """Write a profile, choosing the format from the suffix of ``path`` (as :func:`read`).

    A profile from :meth:`Profile.mirrored` is mirrored back first: files always follow
    the conventions. SIMPACK and MiniProf suffixes must agree with the profile's kind.
    """
    fmt = _format_of(path)
    if fmt[0] == "simpack":
        write_simpack(profile, path, **options)
    elif fmt[0] == "miniprof":
        write_miniprof(profile, path, **cast(dict[str, Any], options))
    else:
        write_csv(profile, path, **options)


def _canonical(profile: Profile, path: PathLike) -> Profile:
    if not isinstance(profile, Profile):
        raise ProfileError(f"{os.fspath(path)}: expected a Profile, not {type(profile).__name__}")
    return profile.mirrored() if profile.y_towards == "gauge" else profile


def _check_kind(profile: Profile, path: PathLike) -> None:
    expected = SUFFIXES[_suffix(path)][1]
    if expected is not None and profile.kind != expected:
        raise _fail(
            os.fspath(path),
            None,
            f"a {profile.kind} profile cannot be written to a {_suffix(path)} file "
            f"({expected} profiles)",
        )


def _version() -> str:
    try:
        from railwear import __version__

        return str(__version__)
    except ImportError:  # pragma: no cover - the core extension is missing
        return "unknown"


def _oneline(text: str) -> str:
    return " ".join(text.split())


# -- SIMPACK --------------------------------------------------------------------------------

_SIMPACK_NUMERIC = {
    "approx.smooth",
    "point.dist.min",
    "shift.y",
    "shift.z",
    "rotate",
    "bound.y.min",
    "bound.y.max",
    "bound.z.min",
    "bound.z.max",
    "mirror.y",
    "mirror.z",
    "inversion",
    "units.len.f",
    "units.ang.f",
    "type",
    "version",
    "file.mtime",
}
_SIMPACK_FLAGS = ("mirror.y", "mirror.z", "inversion")


def _strip_bang(text: str) -> str:
    """Remove a ``!`` comment that is outside single-quoted strings."""
    quoted = False
    for i, ch in enumerate(text):
        if ch == "'":
            quoted = not quoted
        elif ch == "!" and not quoted:
            return text[:i]
    return text


def read_simpack(path: PathLike) -> Profile:
    """Read a SIMPACK wheel (``.prw``) or rail (``.prr``) profile.

    The processing flags of the ``spline`` block are applied (see the module docstring for
    their meaning and order); the kind comes from the header ``type`` and must agree with
    the suffix.

    Raises
    ------
    ProfileError
        For a missing or unclosed block, an unknown section, a non-numeric or non-finite
        value, a point line without 2 or 3 numbers, a ``type`` contradicting the suffix,
        too few points or a fold of the lateral coordinate; naming the file and line.

    """
    name, lines = _lines(path)
    suffix_kind = SUFFIXES.get(_suffix(path), ("simpack", None))[1]
    sections: list[tuple[str, int]] = []
    header: dict[str, tuple[Fraction, int]] = {}
    spline: dict[str, tuple[Fraction | str, int]] = {}
    points: list[tuple[Fraction, Fraction, int]] = []
    seen: dict[str, int] = {}
    point_end = None
    for number, raw in enumerate(lines, start=1):
        text = _strip_bang(raw).strip()
        if not text:
            continue
        current = sections[-1][0] if sections else None
        low = text.lower()
        if low.endswith(".begin") and "=" not in text:
            section = low[: -len(".begin")].strip()
            allowed = {None: ("header", "spline"), "spline": ("point",)}.get(current, ())
            if section not in ("header", "spline", "point"):
                raise _fail(name, number, f"unknown section {section!r}")
            if section not in allowed:
                where = f"inside {current!r}" if current else "at the top level"
                raise _fail(name, number, f"section {section!r} may not begin {where}")
            if section in seen:
                raise _fail(
                    name, number, f"second {section!r} section (first at line {seen[section]})"
                )
            seen[section] = number
            sections.append((section, number))
            continue
        if low.endswith(".end") and "=" not in text:
            section = low[: -len(".end")].strip()
            if current != section:
                raise _fail(
                    name,
                    number,
                    f"'{section}.end' does not close the open section {current!r}"
                    if current
                    else f"'{section}.end' without '{section}.begin'",
                )
            sections.pop()
            if section == "point":
                point_end = number
            continue
        if current == "point":
            if "=" in text:
                raise _fail(name, number, "a 'key = value' line inside the point block")
            tokens = text.replace(",", " ").split()
            if len(tokens) not in (2, 3):
                raise _fail(
                    name,
                    number,
                    f"a point line needs 2 numbers (y z) or 3 (y z weight), found "
                    f"{len(tokens)}: {text!r}",
                )
            y = _number(tokens[0], name, number, "y value")
            z = _number(tokens[1], name, number, "z value")
            if len(tokens) == 3:
                _number(tokens[2], name, number, "weight")
            points.append((y, z, number))
            continue
        if "=" not in text:
            raise _fail(name, number, f"cannot read {text!r} (neither a section nor key = value)")
        if current is None:
            raise _fail(name, number, f"'{text}' outside the header and spline sections")
        key, value = (part.strip() for part in text.split("=", 1))
        key = key.lower()
        if key in _SIMPACK_NUMERIC:
            parsed: Fraction | str = _number(value, name, number, f"value of {key}")
        else:
            parsed = value.strip("'")
        if current == "header":
            if isinstance(parsed, Fraction):
                header[key] = (parsed, number)
        else:
            spline[key] = (parsed, number)
    if sections:
        section, opened = sections[-1]
        raise _fail(
            name,
            len(lines),
            f"end of file inside the {section!r} section opened at line {opened}",
        )
    if "point" not in seen:
        spline_line = seen.get("spline")
        raise _fail(
            name,
            len(lines) if spline_line is None else spline_line,
            "no point block (point.begin ... point.end)"
            + ("" if spline_line else " and no spline block (spline.begin ... spline.end)"),
        )

    kind = suffix_kind
    if "type" in header:
        code, line = header["type"]
        if code not in (0, 1):
            raise _fail(name, line, f"header type must be 0 (rail) or 1 (wheel), not {code}")
        file_kind = "wheel" if code == 1 else "rail"
        if suffix_kind is not None and file_kind != suffix_kind:
            raise _fail(
                name,
                line,
                f"header type {code} ({file_kind}) contradicts the {_suffix(path)} suffix "
                f"({suffix_kind})",
            )
        kind = file_kind
    if kind is None:
        raise _fail(name, None, "no header type (0 = rail, 1 = wheel) and no known suffix")

    def flag(key: str, default: Fraction) -> Fraction:
        value, line = spline.get(key, (default, None))
        if not isinstance(value, Fraction):  # pragma: no cover - numeric keys are parsed
            raise _fail(name, line, f"{key} must be a number")
        return value

    for key in _SIMPACK_FLAGS:
        flag_value = flag(key, Fraction(0))
        if flag_value not in (0, 1):
            raise _fail(name, spline[key][1], f"{key} must be 0 or 1, not {flag_value}")
    len_factor = flag("units.len.f", Fraction(1))
    ang_factor = flag("units.ang.f", Fraction(1))
    for key, factor in (("units.len.f", len_factor), ("units.ang.f", ang_factor)):
        if factor <= 0:
            raise _fail(name, spline[key][1], f"{key} must be positive, not {float(factor)}")

    # 1. minimum point distance
    dist = flag("point.dist.min", Fraction(0))
    if dist >= Fraction(1, 10**12) and points:
        kept = [points[0]]
        for p in points[1:]:
            if abs(p[0] - kept[-1][0]) > dist:
                kept.append(p)
        points = kept
    ys: list[Number] = [p[0] for p in points]
    zs: list[Number] = [p[1] for p in points]
    rows = [p[2] for p in points]
    # 2. shifts
    shift_y, shift_z = flag("shift.y", Fraction(0)), flag("shift.z", Fraction(0))
    ys = [v + shift_y for v in ys]
    zs = [v + shift_z for v in zs]
    # 3. rotation about the profile origin (only now does rounding enter)
    angle = float(flag("rotate", Fraction(0)) / ang_factor)
    if angle != 0.0:
        c, s = math.cos(angle), math.sin(angle)
        ys, zs = (
            [c * float(a) - s * float(b) for a, b in zip(ys, zs, strict=True)],
            [s * float(a) + c * float(b) for a, b in zip(ys, zs, strict=True)],
        )
    # 4. bounds
    y_lo, y_hi = flag("bound.y.min", Fraction(1)), flag("bound.y.max", Fraction(0))
    if y_lo < y_hi:
        keep = [i for i, v in enumerate(ys) if y_lo <= v <= y_hi]
        ys, zs, rows = [ys[i] for i in keep], [zs[i] for i in keep], [rows[i] for i in keep]
    z_lo, z_hi = flag("bound.z.min", Fraction(1)), flag("bound.z.max", Fraction(0))
    if z_lo < z_hi:
        zs = [min(max(v, z_lo), z_hi) for v in zs]
    # 5. mirroring
    if flag("mirror.y", Fraction(0)) == 1:
        ys = [-v for v in ys]
    if flag("mirror.z", Fraction(0)) == 1:
        zs = [-v for v in zs]
    # 6. inversion of the order
    if flag("inversion", Fraction(0)) == 1:
        ys, zs, rows = ys[::-1], zs[::-1], rows[::-1]
    # 7. units, and SIMPACK's downward z to railwear's (wheel: radial out; rail: up)
    sign = 1 if kind == "wheel" else -1
    ys = [v / len_factor for v in ys]
    zs = [sign * v / len_factor for v in zs]

    comment = spline.get("comment", ("", None))[0]
    source = f"SIMPACK {kind} profile file {name}"
    if comment:
        source += f" ({comment})"
    if flag("approx.smooth", Fraction(0)) != 0:
        source += "; its approx.smooth value was not applied"
    end = point_end if point_end is not None else len(lines)
    return _finish(name, kind, ys, zs, rows, end, Path(name).stem, source)


def write_simpack(profile: Profile, path: PathLike) -> None:
    """Write a SIMPACK ``.prw`` (wheel) or ``.prr`` (rail) profile, in mm, no flags set.

    Wheel points are written from the field side to the flange, rail points from the gauge
    side to the field side, ``z`` positive downwards (SIMPACK's axes; see the module
    docstring).
    """
    name = os.fspath(path)
    if _suffix(path) not in (".prw", ".prr"):
        raise _fail(name, None, "a SIMPACK profile file must end in .prw or .prr")
    _check_kind(profile, path)
    p = _canonical(profile, path)
    wheel = p.kind == "wheel"
    order = range(len(p) - 1, -1, -1) if wheel else range(len(p))
    sign = 1 if wheel else -1
    rows = [f"{_text(_mm(p.y[i]))}\t{_text(sign * _mm(p.z[i]))}" for i in order]
    comment = _oneline(p.name).replace("'", "")
    zero = "+0.000000000000000e+00"
    lines = [
        "! *************************************************",
        "! ***        SIMPACK Rail-Wheel Profile         ***",
        "! *************************************************",
        f"! File Name      : {Path(name).name}",
        f"! Written by     : railwear {_version()}",
        f"! Profile        : {_oneline(p.name)}",
        f"! Source         : {_oneline(p.source)}",
        "! Axes           : y lateral, positive towards the field side; z positive downwards",
        "",
        "  header.begin",
        "    version       =  1                       ! Version flag",
        f"    type          =  {1 if wheel else 0}                       "
        "! 0=rail profile, 1=wheel profile",
        "  header.end",
        "",
        "  spline.begin",
        f"    approx.smooth  = {zero}   ! Approximation smoothing value",
        f"    comment        = '{comment}'   ! Comment",
        "    type           =  0                       ! Original data file type",
        f"    point.dist.min = {zero}   ! 1: Minimum point distance",
        f"    shift.y        = {zero}   ! 2: y shift of data",
        f"    shift.z        = {zero}   ! 2: z shift of data",
        f"    rotate         = {zero}   ! 3: Rotation angle about x",
        "    bound.y.min    = +1.000000000000000e+00   ! 4: y boundary min",
        f"    bound.y.max    = {zero}   ! 4: y boundary max",
        "    bound.z.min    = +1.000000000000000e+00   ! 4: z boundary min",
        f"    bound.z.max    = {zero}   ! 4: z boundary max",
        "    mirror.y       =  0                       ! 5: y mirror mode",
        "    mirror.z       =  0                       ! 5: z mirror mode",
        "    inversion      =  0                       ! 6: Inversion of data order",
        "    units.len.f    = +1.000000000000000e+03   ! 7: Unit factor for lengths (mm)",
        "    units.ang.f    = +1.000000000000000e+00   ! 7: Unit factor for angles (rad)",
        "    point.begin",
        "    ! y value (mm)  z value (mm)",
        *rows,
        "    point.end",
        "  spline.end",
        "",
    ]
    Path(name).write_text("\n".join(lines), encoding="utf-8")


# -- MiniProf -------------------------------------------------------------------------------


def _miniprof_data(text: str) -> str:
    for mark in ('"', "!", "%"):
        cut = text.find(mark)
        if cut >= 0:
            text = text[:cut]
    return text.strip()


def read_miniprof(
    path: PathLike,
    *,
    kind: Literal["wheel", "rail"] | None = None,
    y_up: bool | None = None,
    taping_line_x: float = MINIPROF_TAPING_LINE_X,
) -> Profile:
    """Read a MiniProf wheel (``.whl``) or rail (``.ban``) profile.

    Parameters
    ----------
    path
        The file.
    kind
        ``"wheel"`` or ``"rail"``; default from the suffix.
    y_up
        Whether the file's Y is positive up (rail) / away from the axle (wheel), MiniProf's
        own orientation. Default: trust railwear's marker comment if present, else detect
        (see the module docstring).
    taping_line_x
        Wheels: X of the taping line, mm from the flange back.

    Raises
    ------
    ProfileError
        For a bad ``ColumnDef``, a non-numeric or non-finite value, a wrong number of
        columns, a header key after the data, no data, too few points or a fold of the
        lateral coordinate; naming the file and line.

    """
    name, lines = _lines(path)
    if kind is None:
        kind = cast(Kind | None, SUFFIXES.get(_suffix(path), ("", None))[1])
    if kind not in ("wheel", "rail"):
        raise _fail(name, None, "give kind='wheel' or 'rail' for a file without .whl or .ban")
    old_style = any("MINIPROF" in line for line in lines[:3])
    keys: dict[str, tuple[str, int]] = {}
    marked = False
    columns = ["X", "Y"]
    explicit_columns = False
    xs: list[Fraction] = []
    ys_: list[Fraction] = []
    rows: list[int] = []
    in_header = True
    for number, raw in enumerate(lines, start=1):
        stripped = raw.strip()
        if in_header:
            if not stripped:
                if keys or old_style or number > 1:
                    in_header = False
                continue
            if stripped.startswith('"'):
                marked = marked or stripped.startswith(_MINIPROF_MARK)
                continue
            if "=" in stripped:
                key, value = (part.strip() for part in stripped.split("=", 1))
                keys[key.lower()] = (value, number)
                if key.lower() == "columndef":
                    columns = [c.strip().upper() for c in value.split(",")]
                    explicit_columns = True
                    if "X" not in columns or "Y" not in columns or "" in columns:
                        raise _fail(
                            name, number, f"ColumnDef={value} must name the columns X and Y"
                        )
                continue
            if old_style:
                continue
            in_header = False  # data without the blank line before it
        text = _miniprof_data(raw)
        if not text:
            continue
        if "=" in text:
            raise _fail(name, number, f"header line {text!r} after the data")
        tokens = text.replace(",", " ").split()
        need = max(columns.index("X"), columns.index("Y")) + 1
        if len(tokens) < need or (explicit_columns and len(tokens) != len(columns)):
            raise _fail(
                name,
                number,
                f"a data line needs {len(columns)} values (ColumnDef={','.join(columns)}), "
                f"found {len(tokens)}: {text!r}",
            )
        xs.append(_number(tokens[columns.index("X")], name, number, "X value"))
        ys_.append(_number(tokens[columns.index("Y")], name, number, "Y value"))
        rows.append(number)
    if not xs:
        raise _fail(name, len(lines), "no data points (expected after the header's blank line)")

    def offset(key: str) -> Fraction:
        value, line = keys.get(key, ("", 0))
        return _number(value, name, line, key) if value else Fraction(0)

    x_off, y_off = offset("xoffset"), offset("yoffset")
    xs = [v + x_off for v in xs]
    ys_ = [v + y_off for v in ys_]

    source = f"MiniProf {kind} profile file {name}"
    if y_up is None:
        y_up = True
        if not marked:
            n = len(ys_)
            edge = 0.10 if kind == "rail" else 0.05
            hi = max(range(n), key=ys_.__getitem__)
            lo = min(range(n), key=ys_.__getitem__)

            def at_end(i: int) -> bool:
                return i < edge * n or i > (1.0 - edge) * n - 1

            if at_end(hi) and not at_end(lo):
                y_up = False
                source += "; Y detected as positive downwards and negated"
    elif not y_up:
        source += "; Y taken as positive downwards (y_up=False) and negated"
    sign = 1 if y_up else -1
    tape = Fraction(repr(float(taping_line_x)))
    if kind == "rail":
        y = [-v / 1000 for v in xs]
    else:
        y = [(v - tape) / 1000 for v in xs]
    z = [sign * v / 1000 for v in ys_]
    return _finish(name, kind, y, z, rows, len(lines), Path(name).stem, source)


def write_miniprof(
    profile: Profile, path: PathLike, *, taping_line_x: float = MINIPROF_TAPING_LINE_X
) -> None:
    """Write a MiniProf ``.whl`` (wheel) or ``.ban`` (rail) profile in MiniProf's axes.

    Rail: X = -y, Y = z; wheel: X = y + ``taping_line_x``, Y = z; in mm, X increasing. A
    marker comment line tells :func:`read_miniprof` that Y is positive up.
    """
    name = os.fspath(path)
    if _suffix(path) not in (".whl", ".ban"):
        raise _fail(name, None, "a MiniProf profile file must end in .whl or .ban")
    _check_kind(profile, path)
    p = _canonical(profile, path)
    rail = p.kind == "rail"
    tape = Decimal(repr(float(taping_line_x)))
    x_mm = [_mm(v) for v in p.y]
    with localcontext() as ctx:
        # enough digits for y + taping_line_x to be exact, however small y is
        smallest = min((d.adjusted() for d in x_mm if d != 0), default=0)
        ctx.prec = max(40, 24 + max(tape.adjusted(), 0) - min(smallest, 0))
        x = [-d if rail else d + tape for d in x_mm]
        yv = [_mm(v) for v in p.z]
        order = range(len(p) - 1, -1, -1) if rail else range(len(p))
        rows = [f"{_text(x[i])}\t{_text(yv[i])}" for i in order]
    axes = (
        "rail, X lateral positive towards the gauge side, Y height positive up, mm"
        if rail
        else f"wheel, X from the flange back (taping line at X = {taping_line_x:g}), "
        "Y radial positive away from the axle, mm"
    )
    lines = [
        f"Filename={Path(name).name}",
        "ProgramName=railwear",
        f"ProgramVer={_version()}",
        f"XYPoints={len(p)}",
        "XOffset=0.0000",
        "YOffset=0.0000",
        f"Comment={_oneline(p.name)}; {_oneline(p.source)}",
        f"{_MINIPROF_MARK} {axes}",
        "ColumnDef=X,Y",
        "",
        *rows,
        "",
    ]
    Path(name).write_text("\n".join(lines), encoding="utf-8")


# -- CSV ----------------------------------------------------------------------------------

_Y_POSITIVE = {"field_side": 1, "gauge_side": -1}
_Z_POSITIVE = {
    "rail": {"up": 1, "down": -1},
    "wheel": {"away_from_axle": 1, "towards_axle": -1},
}
_CSV_AXES = {
    "wheel": (
        "lateral from the taping line, positive towards the field side (flange at y < 0)",
        "radial height above the taping-line radius, positive away from the axle",
    ),
    "rail": (
        "lateral from the head centreline, positive towards the field side, not inclined",
        "height, positive up, crown top at 0",
    ),
}


def read_csv(path: PathLike) -> Profile:
    """Read a railwear CSV profile (format in the module docstring).

    Raises
    ------
    ProfileError
        Without the ``# railwear profile v1`` first line, ``kind`` or ``units``, for an
        unknown value of them, a data line without exactly two numbers, a non-finite value,
        too few points or a fold of the lateral coordinate; naming the file and line.

    """
    name, lines = _lines(path)
    first = next(i for i, line in enumerate(lines) if line.strip())
    if lines[first].strip().lower() != _CSV_MAGIC:
        raise _fail(
            name,
            first + 1,
            f"not a railwear profile CSV: the first line must be {_CSV_MAGIC!r} (its header "
            "states kind, units and orientation)",
        )
    meta: dict[str, tuple[str, int]] = {}
    ys: list[Fraction] = []
    zs: list[Fraction] = []
    rows: list[int] = []
    for number, raw in enumerate(lines[first + 1 :], start=first + 2):
        text = raw.strip()
        if not text:
            continue
        if text.startswith("#"):
            if ys:
                raise _fail(name, number, "header comment after the data")
            body = text[1:].strip()
            if ":" in body:
                key, value = (part.strip() for part in body.split(":", 1))
                meta[key.lower()] = (value, number)
            continue
        if not ys and text.replace(" ", "").lower() == "y,z":
            continue
        tokens = text.split(",")
        if len(tokens) != 2:
            raise _fail(name, number, f"a data line needs two values 'y,z', found {text!r}")
        ys.append(_number(tokens[0], name, number, "y value"))
        zs.append(_number(tokens[1], name, number, "z value"))
        rows.append(number)

    def need(key: str, choices: Mapping[str, object]) -> tuple[str, int]:
        if key not in meta:
            raise _fail(name, first + 1, f"the header does not state '{key}'")
        value, line = meta[key]
        if value.lower() not in choices:
            raise _fail(name, line, f"{key} must be one of {', '.join(choices)}, not {value!r}")
        return value.lower(), line

    kind, _ = need("kind", _Z_POSITIVE)
    units, _ = need("units", {"m": 1, "mm": 1000})
    scale = 1 if units == "m" else 1000
    y_sign = _Y_POSITIVE[need("y_positive", _Y_POSITIVE)[0]] if "y_positive" in meta else 1
    z_sign = 1
    if "z_positive" in meta:
        z_sign = _Z_POSITIVE[kind][need("z_positive", _Z_POSITIVE[kind])[0]]

    def text_value(key: str, default: str) -> str:
        if key not in meta:
            return default
        value = meta[key][0]
        try:
            decoded = json.loads(value)
        except json.JSONDecodeError:
            return value
        return decoded if isinstance(decoded, str) else value

    if not ys:
        raise _fail(name, len(lines), "no data lines")
    y = [y_sign * v / scale for v in ys]
    z = [z_sign * v / scale for v in zs]
    profile_name = text_value("name", Path(name).stem)
    source = text_value("source", f"railwear CSV file {name}")
    return _finish(name, kind, y, z, rows, len(lines), profile_name, source)


def write_csv(profile: Profile, path: PathLike) -> None:
    """Write a railwear CSV profile in metres with ``repr`` precision (exact round trip)."""
    name = os.fspath(path)
    p = _canonical(profile, path)
    y_axis, z_axis = _CSV_AXES[p.kind]
    lines = [
        _CSV_MAGIC,
        f"# kind: {p.kind}",
        "# units: m",
        "# y_positive: field_side",
        f"# z_positive: {'up' if p.kind == 'rail' else 'away_from_axle'}",
        f"# y: {y_axis}",
        f"# z: {z_axis}",
        f"# name: {json.dumps(p.name)}",
        f"# source: {json.dumps(p.source)}",
        "y,z",
        *(f"{a!r},{b!r}" for a, b in zip(p.y.tolist(), p.z.tolist(), strict=True)),
        "",
    ]
    Path(name).write_text("\n".join(lines), encoding="utf-8")
