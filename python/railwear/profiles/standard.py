"""Built-in standard profiles, generated from their published geometric definitions.

Available (:func:`available`):

``S1002`` (wheel)
    EN 13715's S1002 tread, sections A to H (polynomials, a line and circular arcs) over
    ``S = -70 .. +60 mm``; see :func:`s1002_height`.
``60E1`` (rail; alias ``UIC60``)
    The head of EN 13674-1's 60E1 rail: crown R300, shoulders R80, gauge corners R13 and the
    1:20 sides, symmetric; see :func:`rail_60e1_height`.

S1002 and 60E1 are sampled densely (at most 0.1 mm of arc between points, and exactly at the section
ends) and carry their citation in :attr:`Profile.source`. The spline through the points
reproduces the definitions to 5e-5 mm in z, except within 0.5 mm of S1002's flange back
(S = -70), where the profile turns vertical and z(y) errs by up to 0.015 mm. Where the
standard's curvature jumps at a section end (R300 to R80, R80 to R13, the S1002 joints),
the C2 spline blends from one curvature to the other over about +-0.3 mm, overshooting by up
to about 10 % of the jump: evaluate Hertz curvatures away from the joints or after
:meth:`Profile.smooth`.

``LMA`` (wheel)
    The LMA tread of Chinese high-speed EMUs (CRH2/CRH380A family; a tread type of TB/T
    449-2016), the paper's wheel: 282 points from the public repository zjjlovezll/- (MIT
    licence; file portable/validation/crh380a_m/profiles/LMA.prw), shipped unchanged with
    their licence notice (``profiles/data/LICENSE-LMA``). Their origin is not documented
    there, so they are checked against what is published: flange height 28.0 mm, a 1:40
    tread from about +3 to +30 mm and 1:15 beyond, and on 60E1 at 1:40 and 1353 mm flange
    back an equivalent conicity of 0.028 at 3 mm against the published 0.04 for LMA on
    CHN60 (J. Mech. Eng. 61(24):180-189, 2025; another rail, see VALIDATION.md).

CHN60 rail (the LMA wheel's usual partner): **no published geometric definition is
available to railwear.** It is the Chinese 60 kg/m rail (TB/T 2344, GB/T 2585); the
standards are not openly published and no open transcription with arc centres and limits
or point coordinates was found (searched: standards vendors' excerpts, rail suppliers'
pages, public code). ``load("CHN60")`` raises :class:`~railwear.errors.ProfileError` saying
so; 60E1 (head width 72 mm against CHN60's 73 mm, the same 1:40 inclination) stands in for
it. A measured or licensed CHN60 profile can be read from a file with
:func:`railwear.profiles.read`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import cache
from importlib import resources

import numpy as np
import numpy.typing as npt

from railwear.errors import InvalidArgumentError, ProfileError
from railwear.profiles.formats import read_simpack
from railwear.profiles.profile import Profile

__all__ = [
    "DEFAULT_RAIL",
    "DEFAULT_WHEEL",
    "available",
    "known",
    "load",
    "rail_60e1_height",
    "s1002_height",
]

FloatArray = npt.NDArray[np.float64]

#: Names of the default pairing (used where a wheel or rail is not given).
DEFAULT_WHEEL, DEFAULT_RAIL = "S1002", "60E1"

# Largest arc length between generated points, mm.
_STEP_MM = 0.1

# ---------------------------------------------------------------------------------------
# S1002 (EN 13715). Source: EN 13715 S1002 section definitions A-H, coefficients credited
# to H. Netter (DLR), as transcribed in the project's reference README (section "Profiles",
# grade B: they reproduce the Manchester contact benchmark's S1002 file, carried in
# eve70a/CONTACT, to 2e-6 mm). S is lateral from the taping line in mm, positive towards
# the field side (flange back at S = -70), F the radial height in mm, positive away from
# the axle. The published coefficients leave jumps of -1.18e-4 mm at S = -35 (C/D) and
# +3.65e-5 mm at S = -26 (B/C); at every section end the generated point takes the mean of
# the two sections' values there.
# ---------------------------------------------------------------------------------------

_AA, _BA = 1.364323640, 0.066666667
_B_COEF = (  # F = AB - BB S + CB S^2 - DB S^3 + EB S^4 - FB S^5 + GB S^6 - HB S^7 + IB S^8
    0.0,
    -3.358537058e-02,
    1.565681624e-03,
    -2.810427944e-05,
    5.844240864e-08,
    -1.562379023e-08,
    5.309217349e-15,
    -5.957839843e-12,
    2.646656573e-13,
)
_C_COEF = (  # F = -AC - BC S - CC S^2 - DC S^3 - EC S^4 - FC S^5 - GC S^6 - HC S^7
    -4.320221063e03,
    -1.038384026e03,
    -1.065501873e02,
    -6.051367875,
    -2.054332446e-01,
    -4.169739389e-03,
    -4.687195829e-05,
    -2.252755540e-07,
)
_AD, _BD, _CD = 16.446, 13.0, 26.210665  # F = AD - sqrt(BD^2 - (S + CD)^2)
_AE, _BE = 93.576667419, 2.747477419  # F = -AE - BE S
_AF, _BF, _CF = 8.834924130, 20.0, 58.558326413  # F = AF + sqrt(BF^2 - (S + CF)^2)
_AG, _BG, _CG = 16.0, 12.0, 55.0  # F = AG + sqrt(BG^2 - (S + CG)^2)
_AH, _BH, _CH = 9.519259302, 20.5, 49.5  # F = AH + sqrt(BH^2 - (S + CH)^2)

# Section ends, mm, from the field side (A) to the flange back (H).
_S_ENDS = (
    60.0,
    32.15796,
    -26.0,
    -35.0,
    -38.426669071,
    -39.764473993,
    -49.662510381,
    -62.764705882,
    -70.0,
)


def _horner(coef: tuple[float, ...], s: FloatArray) -> FloatArray:
    out = np.zeros_like(s)
    for c in reversed(coef):
        out = out * s + c
    return out


def _circle(a: float, sign: float, b: float, c: float) -> Callable[[FloatArray], FloatArray]:
    def f(s: FloatArray) -> FloatArray:
        return a + sign * np.sqrt(np.maximum(b * b - (s + c) ** 2, 0.0))

    return f


# (formula, circle (radius, centre S) or None) per section, A..H
_S1002_SECTIONS: tuple[
    tuple[Callable[[FloatArray], FloatArray], tuple[float, float] | None], ...
] = (
    (lambda s: _AA - _BA * s, None),
    (lambda s: _horner(_B_COEF, s), None),
    (lambda s: _horner(_C_COEF, s), None),
    (_circle(_AD, -1.0, _BD, _CD), (_BD, -_CD)),
    (lambda s: -_AE - _BE * s, None),
    (_circle(_AF, 1.0, _BF, _CF), (_BF, -_CF)),
    (_circle(_AG, 1.0, _BG, _CG), (_BG, -_CG)),
    (_circle(_AH, 1.0, _BH, _CH), (_BH, -_CH)),
)


def _section_of(s: FloatArray) -> npt.NDArray[np.intp]:
    # section k covers [_S_ENDS[k + 1], _S_ENDS[k]]; a shared end goes to the field side one
    ends = np.asarray(_S_ENDS)
    return np.clip(np.searchsorted(-ends, -s, side="left") - 1, 0, len(_S1002_SECTIONS) - 1)


def s1002_height(y: npt.ArrayLike) -> FloatArray:
    """S1002 height evaluated directly from the EN 13715 sections (no spline).

    Parameters
    ----------
    y
        Lateral coordinate from the taping line, m, positive towards the field side, within
        ``[-0.070, 0.060]``.

    Returns
    -------
    numpy.ndarray
        Radial height above the taping line ``F``, m. At a section end, the section on the
        field side of it.

    """
    s_mm = np.atleast_1d(np.asarray(y, dtype=np.float64)) * 1e3
    if np.any(~np.isfinite(s_mm)) or np.any((s_mm < -70.0 - 1e-9) | (s_mm > 60.0 + 1e-9)):
        raise InvalidArgumentError("S1002 is defined for y in [-0.070, 0.060] m only", argument="y")
    out = np.empty_like(s_mm)
    sec = _section_of(s_mm)
    for k, (formula, _) in enumerate(_S1002_SECTIONS):
        mask = sec == k
        out[mask] = formula(s_mm[mask])
    return out * 1e-3


def _section_samples(
    lo: float, hi: float, formula: Callable[[FloatArray], FloatArray], circle: tuple | None
) -> FloatArray:
    """Interior sample abscissae (mm) of a section on (lo, hi), at most _STEP_MM of arc."""
    if circle is not None:
        radius, centre = circle
        t0 = math.asin(max(-1.0, min(1.0, (lo - centre) / radius)))
        t1 = math.asin(max(-1.0, min(1.0, (hi - centre) / radius)))
        n = max(2, math.ceil(radius * abs(t1 - t0) / _STEP_MM))
        return centre + radius * np.sin(np.linspace(t0, t1, n + 1)[1:-1])
    # even in arc length, through a fine polyline (its chords are shorter than the arc)
    fine = np.linspace(lo, hi, 4001)
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(fine), np.diff(formula(fine))))])
    n = max(2, math.ceil(cum[-1] * 1.001 / _STEP_MM))
    return np.interp(np.linspace(0.0, cum[-1], n + 1)[1:-1], cum, fine)


def _s1002() -> Profile:
    s_parts, f_parts = [], []
    ends = _S_ENDS[::-1]  # -70 .. 60
    sections = _S1002_SECTIONS[::-1]  # H .. A
    for k, (formula, circle) in enumerate(sections):
        lo, hi = ends[k], ends[k + 1]
        # the section end at lo: the mean of this section and the one before (flange side)
        here = formula(np.array([lo]))[0]
        if k > 0:
            here = 0.5 * (here + sections[k - 1][0](np.array([lo]))[0])
        s_parts.append(np.array([lo]))
        f_parts.append(np.array([here]))
        inner = _section_samples(lo, hi, formula, circle)
        s_parts.append(inner)
        f_parts.append(formula(inner))
    s_parts.append(np.array([ends[-1]]))
    f_parts.append(sections[-1][0](np.array([ends[-1]])))
    s = np.concatenate(s_parts)
    f = np.concatenate(f_parts)
    return Profile(
        s / 1e3,
        f / 1e3,
        "wheel",
        "S1002",
        "EN 13715 S1002 wheel tread, sections A-H (coefficients credited to H. Netter, "
        "DLR; railwear reference README, grade B), generated at <= 0.1 mm of arc",
    )


# ---------------------------------------------------------------------------------------
# 60E1 (UIC60) rail head. Source: EN 13674-1 60E1 head arcs as transcribed in the project's
# reference README (section "Profiles", grade B): crown R300, centre (0, -300), |y| <=
# 10.228; shoulder R80, centre (+-7.5005, -80.1279), 10.228 <= |y| <= 26.0265; gauge corner
# R13, centre (+-23.016, -14.9491), to the tangent point of the 1:20 side at |y| = 36.000,
# z = -14.300 (computed here from the R13 circle); then the 1:20 side. Head width 72.0 mm.
# EN 13674-1 continues the 1:20 side down to an R3 fillet into the 1:2.75 underside of the
# head; that fillet starts at about z = -35.3 mm (computed from a third-party transcription
# of the drawing, repository rohrbecka/EN13674, file P60E1.swift, grade C, used only for
# where to stop). The built-in stops the side at z = -35.0 mm, above the fillet and below
# any wheel flange. At the arc ends (10.228, 26.0265) the published centres leave steps of
# 5e-6 mm and 5e-5 mm; the point there takes the mean of the two arcs.
# ---------------------------------------------------------------------------------------

_CROWN_R = 300.0
_SHOULDER_R, _SHOULDER_C = 80.0, (7.5005, -80.1279)
_CORNER_R, _CORNER_C = 13.0, (23.016, -14.9491)
_Y_CROWN, _Y_SHOULDER = 10.228, 26.0265
_SIDE_SLOPE = 20.0  # the side falls 20 mm per mm of width (1:20 from the vertical)
_SIDE_BOTTOM = -35.0
# tangent point of the 1:20 side on the R13 circle
_T_SIDE = math.atan(1.0 / _SIDE_SLOPE)
_Y_SIDE = _CORNER_C[0] + _CORNER_R * math.cos(_T_SIDE)
_Z_SIDE = _CORNER_C[1] + _CORNER_R * math.sin(_T_SIDE)
_Y_BOTTOM = _Y_SIDE + (_Z_SIDE - _SIDE_BOTTOM) / _SIDE_SLOPE


def _crown(a: FloatArray) -> FloatArray:
    return -_CROWN_R + np.sqrt(_CROWN_R**2 - a**2)


def _shoulder(a: FloatArray) -> FloatArray:
    return _SHOULDER_C[1] + np.sqrt(np.maximum(_SHOULDER_R**2 - (a - _SHOULDER_C[0]) ** 2, 0.0))


def _corner(a: FloatArray) -> FloatArray:
    return _CORNER_C[1] + np.sqrt(np.maximum(_CORNER_R**2 - (a - _CORNER_C[0]) ** 2, 0.0))


def _side(a: FloatArray) -> FloatArray:
    return _Z_SIDE - _SIDE_SLOPE * (a - _Y_SIDE)


def rail_60e1_height(y: npt.ArrayLike) -> FloatArray:
    """60E1 head height evaluated directly from its arcs and 1:20 sides (no spline).

    Parameters
    ----------
    y
        Lateral coordinate from the head centreline, m, within the built-in's extent
        ``|y| <= 0.037035`` (to z = -35 mm).

    Returns
    -------
    numpy.ndarray
        Height, m, positive up, crown top at 0.

    """
    a = np.abs(np.atleast_1d(np.asarray(y, dtype=np.float64))) * 1e3
    if np.any(~np.isfinite(a)) or np.any(a > _Y_BOTTOM + 1e-9):
        raise InvalidArgumentError(
            f"the 60E1 head is built for |y| <= {_Y_BOTTOM / 1e3:.6f} m only", argument="y"
        )
    out = np.select(
        [a <= _Y_CROWN, a <= _Y_SHOULDER, a <= _Y_SIDE],
        [_crown(a), _shoulder(a), _corner(a)],
        _side(a),
    )
    return out * 1e-3


def _arc_samples(radius: float, centre_y: float, lo: float, hi: float) -> FloatArray:
    t0 = math.asin((lo - centre_y) / radius)
    t1 = math.asin((hi - centre_y) / radius)
    n = max(2, math.ceil(radius * abs(t1 - t0) / _STEP_MM))
    return centre_y + radius * np.sin(np.linspace(t0, t1, n + 1)[1:-1])


def _60e1() -> Profile:
    joint_crown = 0.5 * (_crown(np.array([_Y_CROWN])) + _shoulder(np.array([_Y_CROWN])))
    joint_shoulder = 0.5 * (_shoulder(np.array([_Y_SHOULDER])) + _corner(np.array([_Y_SHOULDER])))
    crown = _arc_samples(_CROWN_R, 0.0, 0.0, _Y_CROWN)
    shoulder = _arc_samples(_SHOULDER_R, _SHOULDER_C[0], _Y_CROWN, _Y_SHOULDER)
    corner = _arc_samples(_CORNER_R, _CORNER_C[0], _Y_SHOULDER, _Y_SIDE)
    n_side = max(2, math.ceil((_Z_SIDE - _SIDE_BOTTOM) * math.hypot(1.0, 1.0 / 20.0) / _STEP_MM))
    side_z = np.linspace(_Z_SIDE, _SIDE_BOTTOM, n_side + 1)[1:]
    side_y = _Y_SIDE + (_Z_SIDE - side_z) / _SIDE_SLOPE
    side_y[-1] = _Y_BOTTOM
    side_z[-1] = _SIDE_BOTTOM
    half_y = np.concatenate(
        [[0.0], crown, [_Y_CROWN], shoulder, [_Y_SHOULDER], corner, [_Y_SIDE], side_y]
    )
    half_z = np.concatenate(
        [
            [0.0],
            _crown(crown),
            joint_crown,
            _shoulder(shoulder),
            joint_shoulder,
            _corner(corner),
            [_Z_SIDE],
            side_z,
        ]
    )
    y = np.concatenate([-half_y[:0:-1], half_y])
    z = np.concatenate([half_z[:0:-1], half_z])
    return Profile(
        y / 1e3,
        z / 1e3,
        "rail",
        "60E1",
        "EN 13674-1 60E1 (UIC60) rail head: crown R300, shoulders R80, gauge corners R13, "
        "1:20 sides to z = -35 mm (railwear reference README, grade B), not inclined, "
        "generated at <= 0.1 mm of arc",
    )


# ---------------------------------------------------------------------------------------


def _lma() -> Profile:
    with resources.as_file(resources.files("railwear.profiles") / "data" / "LMA.prw") as path:
        points = read_simpack(path)
    return Profile(
        points.y,
        points.z,
        "wheel",
        "LMA",
        "LMA wheel tread (CRH2/CRH380A family, TB/T 449 tread type), 282 points from the "
        "public repository zjjlovezll/- (MIT licence, notice in profiles/data/LICENSE-LMA), "
        "file portable/validation/crh380a_m/profiles/LMA.prw; origin undocumented there, "
        "checked against published LMA figures (VALIDATION.md)",
    )


_BUILDERS: dict[str, Callable[[], Profile]] = {"S1002": _s1002, "60E1": _60e1, "LMA": _lma}
_ALIASES = {"UIC60": "60E1", "S1002": "S1002", "60E1": "60E1", "LMA": "LMA"}
_UNAVAILABLE = {
    "CHN60": "the CHN60 rail (Chinese 60 kg/m rail, TB/T 2344, GB/T 2585)",
    "CN60": "the CHN60 rail (Chinese 60 kg/m rail, TB/T 2344, GB/T 2585)",
}


def _key(name: str) -> str:
    return "".join(ch for ch in name.upper() if ch not in " -_")


def known(name: str) -> bool:
    """Whether ``name`` names a profile :func:`load` knows: built in, or known unavailable."""
    key = _key(name)
    return key in _ALIASES or key in _UNAVAILABLE


def available() -> list[str]:
    """Names of the built-in profiles (``UIC60`` is accepted as an alias of ``60E1``)."""
    return list(_BUILDERS)


@cache
def _build(canonical: str) -> Profile:
    return _BUILDERS[canonical]()


def load(name: str) -> Profile:
    """Return a built-in standard profile.

    Parameters
    ----------
    name
        One of :func:`available` or an alias (``"UIC60"``); case, spaces, hyphens and
        underscores are ignored.

    Returns
    -------
    Profile
        The profile, generated once and shared (profiles are immutable).

    Raises
    ------
    ProfileError
        For an unknown name, and for ``"CHN60"``, for which no published geometric
        definition is available (see the module docstring).

    """
    if not isinstance(name, str):
        raise ProfileError(f"a profile name must be a string, not {name!r}")
    key = _key(name)
    if key in _ALIASES:
        return _build(_ALIASES[key])
    if key in _UNAVAILABLE:
        raise ProfileError(
            f"no published geometric definition of {_UNAVAILABLE[key]} is available to "
            "railwear, so it is not built in; 60E1 stands in for it (load('60E1')); read a "
            "measured or licensed profile with railwear.profiles.read()"
        )
    raise ProfileError(
        f"unknown profile {name!r}; available: {', '.join(available())} (alias UIC60)"
    )
